//! A stone's seat: the stone's convex hull grown by the clearance every way, each of its
//! faces moved out along its normal by exactly the clearance and the faces' planes
//! meeting again (a mitred offset, as a bur cuts a bearing), so the seat stands the
//! clearance off the girdle and every facet (a facet folded in along a diagonal, as the
//! kites of a brilliant built over a round girdle are, a little more).
//!
//! Uses `mesh` and `solid` (the kernel's convex hull).

use glam::DVec3;

use crate::mesh::Mesh;

/// The convex hull of `stone` (a closed mesh) with every face moved out by `by` mm: the
/// convex solid the moved planes bound. For a stone whose girdle is convex (a heart's is
/// not: its hull would fill the cleft, past its collar).
pub(super) fn grown_convex(stone: &Mesh, by: f64) -> Option<Mesh> {
    let stone = &hull(&stone.vertices)?;
    let size = stone
        .bounds()
        .map(|(lo, hi)| (hi - lo).max_element())
        .unwrap_or(1.0);
    let eps = 1e-9 * size.max(1.0);
    let (planes, at_vertex) = planes_of(stone, eps * size);
    // Each corner of the grown solid lies where three moved planes of one of the stone's
    // corners meet; kept if no other moved plane near that corner cuts it off.
    let mut points = Vec::new();
    for (v, incident) in stone.vertices.iter().zip(&at_vertex) {
        let near: Vec<(DVec3, f64)> = planes
            .iter()
            .filter(|&&(n, d)| n.dot(*v) > d - 4.0 * by - eps)
            .map(|&(n, d)| (n, d + by))
            .collect();
        for (a, &i) in incident.iter().enumerate() {
            for (b, &j) in incident.iter().enumerate().skip(a + 1) {
                for &k in &incident[b + 1..] {
                    let moved = |p: usize| (planes[p].0, planes[p].1 + by);
                    let Some(x) = meet([moved(i), moved(j), moved(k)]) else {
                        continue;
                    };
                    if near.iter().all(|&(n, d)| n.dot(x) <= d + 1e3 * eps) {
                        points.push(x);
                    }
                }
            }
        }
    }
    hull(&points)
}

/// The distinct planes of `mesh`'s triangles (unit normal, offset) larger than `least`
/// mm² twice over, and each vertex's planes (indices).
fn planes_of(mesh: &Mesh, least: f64) -> (Vec<(DVec3, f64)>, Vec<Vec<usize>>) {
    let mut planes: Vec<(DVec3, f64)> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut at_vertex = vec![Vec::new(); mesh.vertices.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let cross = (b - a).cross(c - a);
        if cross.length() <= least {
            continue;
        }
        let n = cross / cross.length();
        let d = n.dot(a);
        let key = [n.x, n.y, n.z, d].map(|x| (x * 1e8).round() as i64);
        let p = *index.entry(key).or_insert_with(|| {
            planes.push((n, d));
            planes.len() - 1
        });
        for &i in t {
            let list: &mut Vec<usize> = &mut at_vertex[i as usize];
            if !list.contains(&p) {
                list.push(p);
            }
        }
    }
    (planes, at_vertex)
}

/// The point where three planes meet (`n·x = d` each), unless two are near parallel.
fn meet(p: [(DVec3, f64); 3]) -> Option<DVec3> {
    let [(n1, d1), (n2, d2), (n3, d3)] = p;
    let det = n1.dot(n2.cross(n3));
    if det.abs() < 1e-6 {
        return None;
    }
    Some((d1 * n2.cross(n3) + d2 * n3.cross(n1) + d3 * n1.cross(n2)) / det)
}

/// The convex hull of `points` as a closed, outward mesh.
fn hull(points: &[DVec3]) -> Option<Mesh> {
    if points.len() < 4 {
        return None;
    }
    let mesh = crate::solid::Kernel::hull(points).ok()?.mesh();
    (!mesh.triangles.is_empty()).then_some(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Tolerance;

    #[test]
    fn a_grown_cube_is_the_cube_a_clearance_larger_every_way() {
        let cube = crate::stone::setting::prism(
            &[
                glam::DVec2::new(-1.0, -1.0),
                glam::DVec2::new(1.0, -1.0),
                glam::DVec2::new(1.0, 1.0),
                glam::DVec2::new(-1.0, 1.0),
            ],
            -1.0,
            1.0,
        );
        let g = grown_convex(&cube, 0.05).unwrap();
        assert!(crate::check(&g).is_valid());
        assert!((g.volume() - 2.1f64.powi(3)).abs() < 1e-9, "{}", g.volume());
    }

    #[test]
    fn a_seat_stands_the_clearance_off_every_face_and_the_girdle_of_each_convex_cut() {
        let tol = Tolerance::new(0.01).unwrap();
        for cut in [
            "round", "oval", "pear", "marquise", "princess", "emerald", "cushion", "baguette",
            "trillion", "cabochon", "rose",
        ] {
            let stone = crate::stone::Stone::new(cut, 4.0, None)
                .unwrap()
                .mesh(tol)
                .unwrap();
            let seat = grown_convex(&stone, 0.05).unwrap_or_else(|| panic!("{cut}: not convex"));
            let c = crate::check(&seat);
            assert!(c.is_valid() && c.shells == 1, "{cut}: {}", c.problems());
            // Every vertex of the stone 0.05 mm inside the seat at least, and the seat's
            // nearest 0.05 mm off: the gap between them measured both ways.
            let off = crate::stone::report::gap(&stone, &seat);
            assert!((off - 0.05).abs() < 1e-6, "{cut}: {off}");
            // Every point of its girdle 0.05 mm off the seat, measured to the seat's
            // nearest face.
            let half = 0.5
                * crate::stone::Stone::new(cut, 4.0, None)
                    .unwrap()
                    .girdle_mm();
            for v in stone.vertices.iter().filter(|v| v.z.abs() <= half + 1e-9) {
                let d = seat
                    .triangles
                    .iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|i| seat.vertices[i as usize]);
                        crate::stone::report::point_triangle(*v, a, b, c)
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!((d - 0.05).abs() < 1e-6, "{cut}: a girdle point {d} mm off");
            }
        }
    }
}
