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
    refined(rings, |_| false)
}

/// The same, each triangle `split` asks to be split (a few rounds) split at its centroid,
/// a point of the triangulation's own.
fn refined(rings: &[Vec<DVec2>], split: impl Fn(&[DVec2; 3]) -> bool) -> Option<Vec<[DVec2; 3]>> {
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
    let triangles = |cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>| -> Vec<[DVec2; 3]> {
        cdt.inner_faces()
            .map(|f| {
                f.vertices().map(|v| {
                    let q = v.position();
                    DVec2::new(q.x, q.y)
                })
            })
            .filter(|[a, b, c]| inside((*a + *b + *c) / 3.0))
            .collect()
    };
    for _ in 0..3 {
        let centres: Vec<DVec2> = triangles(&cdt)
            .iter()
            .filter(|t| split(t))
            .map(|[a, b, c]| (*a + *b + *c) / 3.0)
            .collect();
        if centres.is_empty() {
            break;
        }
        for p in centres {
            cdt.insert(Point2::new(p.x, p.y)).ok()?;
        }
    }
    Some(triangles(&cdt))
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
    terraced(outline, &[(table.to_vec(), z2)], z0, z1, None)
}

/// The closed solid over `outline`: its back at `z0`, its wall up to `z1`, then rising
/// through each of `levels` (rings inside the rings before them, at a height) to the
/// last, flat on top. Between two levels each triangle's corners take their own ring's
/// height; where a ring holds none of the next level's (a lobe the drawing in left
/// behind), it is flat at its height. With `between` (a point's height off the rings),
/// a triangle whose corners all lie on one ring between two levels is split at points of
/// that height, so the surface rises across the band rather than standing flat on it.
/// `None` where rings cross.
pub(crate) fn terraced(
    outline: &[DVec2],
    levels: &[(Vec<Vec<DVec2>>, f64)],
    z0: f64,
    z1: f64,
    between: Option<&dyn Fn(DVec2) -> f64>,
) -> Option<Mesh> {
    let key = |p: &DVec2| [p.x.to_bits(), p.y.to_bits()];
    // Each ring's points: their height and the ring's number.
    let mut on: HashMap<[u64; 2], (f64, usize)> =
        outline.iter().map(|p| (key(p), (z1, 0))).collect();
    let mut w = Welded::default();
    w.face(&region(&[outline.to_vec()])?, z0, false);
    w.wall(outline, z0, z1);
    let (mut outer, mut top) = (vec![outline.to_vec()], z1);
    let mut number = 0;
    for (rings, z) in levels.iter().filter(|(rings, _)| !rings.is_empty()) {
        for ring in rings {
            number += 1;
            on.extend(ring.iter().map(|p| (key(p), (*z, number))));
        }
        let mut both = outer.clone();
        both.extend(rings.iter().cloned());
        let one_ring = |t: &[DVec2; 3]| {
            let ring = |p: &DVec2| on.get(&key(p)).map(|&(_, n)| n);
            between.is_some()
                && ring(&t[0]).is_some()
                && ring(&t[0]) == ring(&t[1])
                && ring(&t[1]) == ring(&t[2])
        };
        for [a, b, c] in refined(&both, one_ring)? {
            let lift = |p: DVec2| {
                p.extend(match (on.get(&key(&p)), between) {
                    (Some(&(z, _)), _) => z,
                    (None, Some(f)) => f(p),
                    (None, None) => top,
                })
            };
            w.triangle(lift(a), lift(b), lift(c));
        }
        (outer, top) = (rings.clone(), *z);
    }
    for ring in &outer {
        w.face(&region(std::slice::from_ref(ring))?, top, true);
    }
    Some(w.mesh)
}

/// The closed cabochon over `outline` (counter-clockwise, simple, of any shape): its flat
/// back at `z0`, its upright wall up to `z1`, then a dome whose section is a quarter
/// ellipse `crown` mm high across the outline's reach in (its inradius: a point of the
/// dome drawn in by a share of the reach stands as high as the ellipse there), its curve
/// followed within `tol`; the whole grown `grow` mm every way along the ellipse's normal
/// (a seat), its back and wall too. `None` where the outline encloses nothing.
pub(crate) fn domed(
    outline: &[DVec2],
    z0: f64,
    z1: f64,
    crown: f64,
    grow: f64,
    tol: Tolerance,
) -> Option<Mesh> {
    let reach = inradius(outline, tol);
    if reach <= 0.0 {
        return None;
    }
    let base = offset(outline, grow, tol).into_iter().next()?;
    let k = tol
        .arc_segments(reach.max(crown), std::f64::consts::FRAC_PI_2)
        .max(6);
    // The angles of the ellipse's points, the last just short of its top (where the
    // drawing in would leave nothing).
    let mut angles: Vec<f64> = (1..k)
        .map(|i| std::f64::consts::FRAC_PI_2 * i as f64 / k as f64)
        .collect();
    angles.push(0.02f64.acos());
    // The ellipse's point at angle `a`: how far it is drawn in from the outline, and its
    // height (both moved `grow` out along its normal).
    let at = |a: f64| {
        let (cos, sin) = (a.cos(), a.sin());
        let n = (crown * cos).hypot(reach * sin);
        (
            reach * (1.0 - cos) - grow * crown * cos / n,
            z1 + crown * sin + grow * reach * sin / n,
        )
    };
    let mut levels = Vec::new();
    for a in angles {
        let (inset, z) = at(a);
        let rings = offset(outline, -inset, tol);
        if rings.is_empty() {
            break;
        }
        levels.push((rings, z));
    }
    // A point between two rings: the ellipse's height where it is drawn in as far as
    // the point lies inside the outline (found along the ellipse by halving).
    let between = |p: DVec2| {
        let d = inside_by(outline, p);
        let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if at(mid).0 < d {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        at(0.5 * (lo + hi)).1
    };
    terraced(&base, &levels, z0 - grow, z1, Some(&between))
}

/// How far `p` lies inside `ring` (outside it, negative), mm.
fn inside_by(ring: &[DVec2], p: DVec2) -> f64 {
    let n = ring.len();
    let d = (0..n)
        .map(|i| crate::geom::distance_to_segment(p, ring[i], ring[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min);
    if crate::geom::inside_loops(p, &[ring.to_vec()]) {
        d
    } else {
        -d
    }
}

/// How far in from `ring` its farthest point lies, mm: the largest drawing in that leaves
/// something, to a thousandth of the ring's size.
pub(crate) fn inradius(ring: &[DVec2], tol: Tolerance) -> f64 {
    let (lo, hi) = crate::geom::bounds(ring);
    let (mut inside, mut outside) = (0.0, 0.5 * (hi - lo).min_element());
    while outside - inside > 1e-3 * outside.max(1e-9) {
        let mid = 0.5 * (inside + outside);
        if offset(ring, -mid, tol).is_empty() {
            outside = mid;
        } else {
            inside = mid;
        }
    }
    inside
}

pub(crate) use crate::geom::offset;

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
