//! Flat solids of any outline: a kundan or polki cut to a unit's outline (a jau, a chand),
//! and the slabs its setting is made of. Every face is a height over a region of the
//! plane — the back over the outline, the bevel over the outline less its table, the
//! table over itself — each triangulated by a constrained Delaunay triangulation of its
//! rings and nothing else, so the faces meet along the rings exactly and the solid is
//! closed and embedded by construction, whatever the outline's shape.

use glam::{DVec2, DVec3};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::geom::Tolerance;
use crate::hash::HashMap;
use crate::mesh::Mesh;

/// The triangles of the region the `rings` bound (inside an odd number of them), each
/// counter-clockwise; `None` where the rings cross.
fn region(rings: &[Vec<DVec2>]) -> Option<Vec<[DVec2; 3]>> {
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> = Default::default();
    for ring in rings {
        let n = ring.len();
        let handles: Vec<_> = ring
            .iter()
            .map(|p| cdt.insert(Point2::new(p.x, p.y)).ok())
            .collect::<Option<_>>()?;
        for i in 0..n {
            let (a, b) = (handles[i], handles[(i + 1) % n]);
            if a != b && !cdt.can_add_constraint(a, b) {
                return None;
            }
            cdt.add_constraint(a, b);
        }
    }
    let inside = |p: DVec2| crate::geom::inside_loops(p, rings);
    Some(
        cdt.inner_faces()
            .map(|f| {
                f.vertices().map(|v| {
                    let q = v.position();
                    DVec2::new(q.x, q.y)
                })
            })
            .filter(|[a, b, c]| inside((*a + *b + *c) / 3.0))
            .collect(),
    )
}

/// A mesh put together from triangles given by their corners, corners at the same place
/// made one vertex.
#[derive(Default)]
struct Welded {
    mesh: Mesh,
    at: HashMap<[u64; 3], u32>,
}

impl Welded {
    fn vertex(&mut self, p: DVec3) -> u32 {
        let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        let mesh = &mut self.mesh;
        *self.at.entry(key).or_insert_with(|| {
            mesh.vertices.push(p);
            (mesh.vertices.len() - 1) as u32
        })
    }

    fn triangle(&mut self, a: DVec3, b: DVec3, c: DVec3) {
        let t = [self.vertex(a), self.vertex(b), self.vertex(c)];
        self.mesh.triangles.push(t);
    }

    /// The wall under `ring` (counter-clockwise) from `z0` up to `z1`, facing out.
    fn wall(&mut self, ring: &[DVec2], z0: f64, z1: f64) {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            self.triangle(a.extend(z0), b.extend(z0), b.extend(z1));
            self.triangle(a.extend(z0), b.extend(z1), a.extend(z1));
        }
    }

    /// A flat face over `triangles` at `z`, facing up or down.
    fn face(&mut self, triangles: &[[DVec2; 3]], z: f64, up: bool) {
        for &[a, b, c] in triangles {
            if up {
                self.triangle(a.extend(z), b.extend(z), c.extend(z));
            } else {
                self.triangle(a.extend(z), c.extend(z), b.extend(z));
            }
        }
    }
}

/// The closed slab over `outline` (counter-clockwise, simple) from `z0` up to `z1`; `None`
/// where the outline crosses itself.
pub(crate) fn slab(outline: &[DVec2], z0: f64, z1: f64) -> Option<Mesh> {
    let tris = region(&[outline.to_vec()])?;
    let mut w = Welded::default();
    w.face(&tris, z0, false);
    w.wall(outline, z0, z1);
    w.face(&tris, z1, true);
    Some(w.mesh)
}

/// The closed band between `outer` and `inner` (both counter-clockwise, `inner` inside
/// `outer`) from `z0` up to `z1`; `None` where they cross.
pub(crate) fn band(outer: &[DVec2], inner: &[DVec2], z0: f64, z1: f64) -> Option<Mesh> {
    let tris = region(&[outer.to_vec(), inner.to_vec()])?;
    let hole: Vec<DVec2> = inner.iter().rev().copied().collect();
    let mut w = Welded::default();
    w.face(&tris, z0, false);
    w.wall(outer, z0, z1);
    w.wall(&hole, z0, z1);
    w.face(&tris, z1, true);
    Some(w.mesh)
}

/// The closed flat stone over `outline`: its back at `z0`, its wall up to `z1`, its bevel
/// rising from there to the `table` (rings inside the outline) at `z2`; `None` where the
/// rings cross.
pub(crate) fn bevelled(
    outline: &[DVec2],
    table: &[Vec<DVec2>],
    z0: f64,
    z1: f64,
    z2: f64,
) -> Option<Mesh> {
    let back = region(&[outline.to_vec()])?;
    let mut rings = vec![outline.to_vec()];
    rings.extend(table.iter().cloned());
    let bevel = region(&rings)?;
    let on_table: crate::hash::HashSet<[u64; 2]> = table
        .iter()
        .flatten()
        .map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect();
    let lift = |p: DVec2| {
        p.extend(if on_table.contains(&[p.x.to_bits(), p.y.to_bits()]) {
            z2
        } else {
            z1
        })
    };
    let mut w = Welded::default();
    w.face(&back, z0, false);
    w.wall(outline, z0, z1);
    for &[a, b, c] in &bevel {
        w.triangle(lift(a), lift(b), lift(c));
    }
    for ring in table {
        let top = region(std::slice::from_ref(ring))?;
        w.face(&top, z2, true);
    }
    Some(w.mesh)
}

/// `ring` (counter-clockwise) moved out by `by` mm (in, for a negative `by`), its corners
/// rounded to `tol`: the rings of what is left, counter-clockwise, the largest first
/// (drawn in, a narrow waist may part it in two; drawn in too far, nothing is left).
pub(crate) fn offset(ring: &[DVec2], by: f64, tol: Tolerance) -> Vec<Vec<DVec2>> {
    use manifold_rust::cross_section::CrossSection;
    use manifold_rust::linalg::Vec2 as MVec2;
    let region = CrossSection::new(vec![ring.iter().map(|p| MVec2::new(p.x, p.y)).collect()]);
    let turn = tol
        .arc_segments(by.abs().max(0.05), std::f64::consts::TAU)
        .clamp(16, 256) as i32;
    let mut rings: Vec<Vec<DVec2>> = region
        .offset_with_params(by, 1, 2.0, turn)
        .to_polygons()
        .into_iter()
        .map(|r| r.iter().map(|p| DVec2::new(p.x, p.y)).collect::<Vec<_>>())
        .filter(|r| crate::geom::signed_area(r) > 0.0)
        .collect();
    rings.sort_by(|a, b| crate::geom::signed_area(b).total_cmp(&crate::geom::signed_area(a)));
    rings
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crescent (chand): a disc less a disc beside it — not seen whole from any point.
    fn crescent() -> Vec<DVec2> {
        let n = 64;
        let circle = |c: DVec2, r: f64| -> Vec<DVec2> {
            (0..n)
                .map(|k| c + r * DVec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64))
                .collect()
        };
        use manifold_rust::cross_section::CrossSection;
        use manifold_rust::linalg::Vec2 as MVec2;
        let cs = |r: Vec<DVec2>| {
            CrossSection::new(vec![r.iter().map(|p| MVec2::new(p.x, p.y)).collect()])
        };
        let moon = cs(circle(DVec2::ZERO, 3.0)).difference(&cs(circle(DVec2::new(1.4, 0.6), 2.6)));
        moon.to_polygons()
            .into_iter()
            .map(|r| r.iter().map(|p| DVec2::new(p.x, p.y)).collect::<Vec<_>>())
            .max_by(|a, b| crate::geom::signed_area(a).total_cmp(&crate::geom::signed_area(b)))
            .unwrap()
    }

    #[test]
    fn a_slab_and_a_bevelled_stone_of_a_crescent_are_closed_of_their_volumes() {
        let tol = Tolerance::new(0.01).unwrap();
        let moon = crescent();
        let area = crate::geom::signed_area(&moon);
        let s = slab(&moon, -0.5, 1.0).unwrap();
        let c = crate::check(&s);
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        assert!(
            (s.volume() - 1.5 * area).abs() < 1e-9 * area,
            "{} against {}",
            s.volume(),
            1.5 * area
        );
        // Bevelled: the back and wall a prism, the bevel between the outline and its
        // table (the outline drawn in 0.3 mm), lifted 0.2 mm.
        let table = offset(&moon, -0.3, tol);
        assert!(!table.is_empty());
        let b = bevelled(&moon, &table, 0.0, 0.6, 0.8).unwrap();
        let c = crate::check(&b);
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        let table_area: f64 = table.iter().map(|r| crate::geom::signed_area(r)).sum();
        // Between the prism to the wall's top and the prism to the table's height.
        let v = b.volume();
        assert!(v > 0.6 * area + 0.2 * table_area && v < 0.8 * area, "{v}");
    }
}
