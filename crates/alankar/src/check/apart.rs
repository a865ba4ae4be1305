//! Which of several closed meshes share a point: exactly, by their triangles (the
//! checker's predicates), so those apart can be put together without a boolean.

use glam::DVec3;

use super::bvh::Bvh;
use super::clash::{triangles_meet, Box3};
use crate::mesh::{find, groups, near_pairs, Mesh};

/// `meshes` (each closed and outward) in groups by index: two in one group where they
/// share a point (a triangle of one meets a triangle of the other, or one holds the
/// other), or where each shares one with a chain between them. Meshes of different
/// groups are apart: their union is their triangles together.
pub(crate) fn meeting_groups(meshes: &[&Mesh]) -> Vec<Vec<usize>> {
    let boxes: Vec<Option<Box3>> = meshes.iter().map(|m| m.bounds()).collect();
    let mut root: Vec<usize> = (0..meshes.len()).collect();
    near_pairs(&boxes, 0.0, |i, j| {
        let (a, b) = (find(&mut root, i), find(&mut root, j));
        if let (true, Some(bi), Some(bj)) = (a != b, boxes[i], boxes[j]) {
            if meet_within(meshes[i], meshes[j], (bi, bj)) {
                root[a] = b;
            }
        }
    });
    groups(&mut root)
}

/// Whether closed meshes `a` and `b` share a point: a triangle of one meets a triangle of
/// the other, or one holds the other.
pub(crate) fn meet(a: &Mesh, b: &Mesh) -> bool {
    match (a.bounds(), b.bounds()) {
        (Some(ba), Some(bb)) if ba.0.cmple(bb.1).all() && bb.0.cmple(ba.1).all() => {
            meet_within(a, b, (ba, bb))
        }
        _ => false,
    }
}

/// Whether closed meshes `a` and `b` (their bounds `boxes`, which overlap) share a point.
fn meet_within(a: &Mesh, b: &Mesh, boxes: (Box3, Box3)) -> bool {
    let (lo, hi) = (boxes.0 .0.max(boxes.1 .0), boxes.0 .1.min(boxes.1 .1));
    // Only triangles reaching into the two bounds' overlap can meet one another.
    let near = |m: &Mesh| -> Vec<(usize, Box3)> {
        (0..m.triangles.len())
            .filter_map(|t| {
                let [p, q, r] = m.corners(t);
                let bx = (p.min(q).min(r), p.max(q).max(r));
                (bx.0.cmple(hi).all() && lo.cmple(bx.1).all()).then_some((t, bx))
            })
            .collect()
    };
    let (na, nb) = (near(a), near(b));
    if !na.is_empty() && !nb.is_empty() {
        let tree = Bvh::new(&nb.iter().map(|n| n.1).collect::<Vec<_>>());
        for (t, bx) in &na {
            let p = a.corners(*t);
            let mut hit = false;
            tree.overlapping(bx, &mut |k| {
                hit = hit || triangles_meet(p, b.corners(nb[k as usize].0));
            });
            if hit {
                return true;
            }
        }
    }
    // No surfaces meet: they share a point only where one holds the other whole.
    let holds = |outer: &Mesh, (ol, oh): Box3, inner: &Mesh| {
        let p: DVec3 = inner.vertices[inner.triangles[0][0] as usize];
        p.cmpge(ol).all() && p.cmple(oh).all() && outer.winding(p) > 0.5
    };
    holds(a, boxes.0, b) || holds(b, boxes.1, a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::cuboid;

    #[test]
    fn meshes_meet_where_they_cross_touch_or_hold_one_another_and_not_where_boxes_alone_do() {
        let unit = |lo: [f64; 3], side: f64| {
            let lo = DVec3::from(lo);
            cuboid(lo, lo + DVec3::splat(side))
        };
        // A tetrahedron leaning over a cube's corner: the bounds overlap, the solids not.
        let tet = Mesh {
            vertices: vec![
                DVec3::new(1.9, 0.0, 0.0),
                DVec3::new(0.0, 1.9, 0.0),
                DVec3::new(0.0, 0.0, 1.9),
                DVec3::new(2.0, 2.0, 2.0),
            ],
            triangles: vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]],
        }
        .outward();
        let meshes = [
            unit([-1.0, -1.0, -1.0], 1.5), // 0: its corner (0.5, 0.5, 0.5) is under tet's face
            tet,                           // 1
            unit([5.0, 0.0, 0.0], 1.0),    // 2: crosses 3
            unit([5.5, 0.5, 0.5], 1.0),    // 3
            unit([6.5, 0.0, 0.0], 1.0),    // 4: touches 3 on a face
            unit([10.0, 0.0, 0.0], 3.0),   // 5: holds 6
            unit([11.0, 1.0, 1.0], 1.0),   // 6
        ];
        let refs: Vec<&Mesh> = meshes.iter().collect();
        assert_eq!(
            meeting_groups(&refs),
            vec![vec![0], vec![1], vec![2, 3, 4], vec![5, 6]]
        );
    }
}
