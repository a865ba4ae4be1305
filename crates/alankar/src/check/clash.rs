//! The checker's intersection search: which triangle pairs of a mesh cross. Candidate
//! pairs from a bounding-volume hierarchy of the triangles' boxes; pairs round an
//! embedded vertex fan passed; a conservative float test of the two triangles' shadows;
//! then exact predicates (`robust`) for what is left.

use glam::{DVec2, DVec3};
use rayon::prelude::*;
use robust::{orient3d, Coord3D};

use super::bvh::Bvh;
use crate::geom::{orient2d, segments_cross};
use crate::mesh::Mesh;

pub(crate) fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

pub(crate) fn o3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// The middle of the first triangle of `mesh` that meets another other than along
/// shared edges and vertices ([`clashes`]), for saying where a solid is broken.
pub fn first_clash(mesh: &Mesh) -> Option<DVec3> {
    let &(t, _) = clashes(mesh).first()?;
    Some(mesh.corners(t as usize).iter().sum::<DVec3>() / 3.0)
}

/// The pairs of triangles of `mesh` that meet other than along shared edges and
/// vertices (for saying where a solid is broken).
pub fn clashes(mesh: &Mesh) -> Vec<(u32, u32)> {
    clashes_with(mesh, &fans(mesh))
}

/// As [`clashes`], with each vertex's fan known.
pub(crate) fn clashes_with(mesh: &Mesh, fans: &[Fan]) -> Vec<(u32, u32)> {
    let n = mesh.triangles.len();
    if n < 2 {
        return Vec::new();
    }
    let boxes = triangle_boxes(mesh);
    let tree = Bvh::new(&boxes);
    // The pairs are met in leaf order: their corners, and which corners' fans lie flat,
    // at hand in that order.
    // Each triangle's corners with which of them are flat (bit k for corner k).
    let corners: Vec<([u32; 3], u8)> = tree
        .order
        .par_iter()
        .map(|&t| {
            let c = mesh.triangles[t as usize];
            let flat = (0..3).fold(0u8, |m, k| {
                m | u8::from(fans[c[k] as usize] == Fan::Embedded) << k
            });
            (c, flat)
        })
        .collect();
    let found = std::sync::Mutex::new(Vec::new());
    tree.pairs(&|i, j| {
        let ((p, flat), (q, _)) = (&corners[i as usize], &corners[j as usize]);
        if (0..3).any(|k| flat >> k & 1 == 1 && q.contains(&p[k])) {
            return;
        }
        let (s, t) = (tree.order[i as usize], tree.order[j as usize]);
        if triangles_clash(mesh, s as usize, t as usize) {
            if let Ok(mut f) = found.lock() {
                f.push((s.min(t), s.max(t)));
            }
        }
    });
    let mut found = found.into_inner().unwrap_or_default();
    found.sort_unstable();
    found
}

/// Whether triangles `s` and `t` clash: neighbours round a vertex whose fan lies flat,
/// each wedge in its place, meet only where they share; others as [`triangles_clash`].
pub(crate) fn pair_clashes(mesh: &Mesh, fans: &[Fan], s: u32, t: u32) -> bool {
    let (ts, tt) = (&mesh.triangles[s as usize], &mesh.triangles[t as usize]);
    if share_flat_corner(ts, tt, |v| fans[v as usize] == Fan::Embedded) {
        return false;
    }
    triangles_clash(mesh, s as usize, t as usize)
}

/// Whether triangles `p` and `q` (their corners) share a corner whose fan lies `flat`
/// ([`Fan::Embedded`]): neighbours there meet only where they share.
fn share_flat_corner(p: &[u32; 3], q: &[u32; 3], flat: impl Fn(u32) -> bool) -> bool {
    p.iter().any(|&v| flat(v) && q.contains(&v))
}

/// The pairs of triangles of `mesh` that clash ([`clashes`]) with at least one triangle
/// whose box meets one of `near`, and whether a vertex of those triangles is pinched (its
/// fan not one cycle). Where `near` covers every place the surface changed since a
/// search of the whole, with the triangles that clashed then, these are all the pairs
/// that clash now: a pair neither of which changed or clashed, and whose shared corners'
/// fans did not change (a changed fan has a changed triangle at its corner, so in `near`),
/// clashes no more than it did.
pub(crate) fn clashes_near(mesh: &Mesh, near: &[Box3]) -> (Vec<(u32, u32)>, bool) {
    let n = mesh.triangles.len();
    if near.is_empty() || n < 2 {
        return (Vec::new(), false);
    }
    let boxes = triangle_boxes(mesh);
    let places = Bvh::new(near);
    let close: Vec<u32> = (0..n as u32)
        .into_par_iter()
        .filter(|&t| places.meets(&boxes[t as usize]))
        .collect();
    if close.is_empty() {
        return (Vec::new(), false);
    }
    // Each close triangle's corners' fans, from every triangle round them.
    let mut corner = vec![false; mesh.vertices.len()];
    for &t in &close {
        for v in mesh.triangles[t as usize] {
            corner[v as usize] = true;
        }
    }
    let fans = fans_where(mesh, |v| corner[v as usize]);
    let pinched = fans.contains(&Fan::Pinched);
    let close_boxes: Vec<Box3> = close.iter().map(|&t| boxes[t as usize]).collect();
    let tree = Bvh::new(&close_boxes);
    let mut found: Vec<(u32, u32)> = (0..n as u32)
        .into_par_iter()
        .flat_map_iter(|t| {
            let mut hits = Vec::new();
            tree.overlapping(&boxes[t as usize], &mut |k| {
                let s = close[k as usize];
                if s != t && pair_clashes(mesh, &fans, s, t) {
                    hits.push((s.min(t), s.max(t)));
                }
            });
            hits
        })
        .collect();
    found.par_sort_unstable();
    found.dedup();
    (found, pinched)
}

/// The triangles round a vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Fan {
    /// No triangle uses the vertex.
    Unused,
    /// Not one cycle round it: the surface is pinched there.
    Pinched,
    /// One cycle, which may fold over itself.
    Cycle,
    /// One cycle, embedded: seen along the sum of its triangles' normals, every wedge at
    /// the vertex turns the same way by more than rounding could account for and the
    /// wedges add up to one turn, so they tile the plane once round the vertex and no two
    /// triangles of the fan meet but at the vertex and the edges they share.
    Embedded,
}

/// Each vertex's fan.
pub(crate) fn fans(mesh: &Mesh) -> Vec<Fan> {
    fans_where(mesh, |_| true)
}

/// The fans of the vertices `keep` names (the rest [`Fan::Unused`]).
pub(crate) fn fans_where(mesh: &Mesh, keep: impl Fn(u32) -> bool + Sync) -> Vec<Fan> {
    // Each vertex's corners (v, next, after), gathered by a count of each vertex's
    // corners (a bucket each) and each bucket sorted by `next`: a few corners apiece.
    let n = mesh.vertices.len();
    let mut start = vec![0u32; n + 1];
    for t in &mesh.triangles {
        for &v in t {
            if (v as usize) < n && keep(v) {
                start[v as usize + 1] += 1;
            }
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut corners = vec![(0u32, 0u32, 0u32); start[n] as usize];
    for &[a, b, c] in &mesh.triangles {
        for corner in [(a, b, c), (b, c, a), (c, a, b)] {
            let v = corner.0 as usize;
            if v < n && keep(corner.0) {
                corners[fill[v] as usize] = corner;
                fill[v] += 1;
            }
        }
    }
    for v in 0..n {
        corners[start[v] as usize..start[v + 1] as usize].sort_unstable();
    }
    (0..n)
        .into_par_iter()
        .with_min_len(1 << 10)
        .map(|v| {
            let (a, b) = (start[v] as usize, start[v + 1] as usize);
            if a == b {
                Fan::Unused
            } else {
                fan_kind(mesh, &corners[a..b])
            }
        })
        .collect()
}

pub(crate) fn fan_kind(mesh: &Mesh, fan: &[(u32, u32, u32)]) -> Fan {
    const M: f64 = 1e-9;
    let at = |i: u32| mesh.vertices[i as usize];
    let v = at(fan[0].0);
    // One cycle: next → after, round every corner once.
    let find = |from: u32| fan.binary_search_by(|c| c.1.cmp(&from)).ok();
    let (mut here, mut steps) = (fan[0].1, 0);
    while let Some(i) = find(here) {
        here = fan[i].2;
        steps += 1;
        if here == fan[0].1 || steps > fan.len() {
            break;
        }
    }
    if steps != fan.len() || here != fan[0].1 {
        return Fan::Pinched;
    }
    let view = fan
        .iter()
        .map(|c| (at(c.1) - v).cross(at(c.2) - v))
        .sum::<DVec3>()
        .try_normalize();
    let Some(view) = view else {
        return Fan::Cycle;
    };
    let (e1, e2) = view.any_orthonormal_pair();
    let f = |x: DVec3| DVec2::new((x - v).dot(e1), (x - v).dot(e2));
    // Every wedge turns counterclockwise by less than half a turn, and the cycle closes,
    // so the wedges add up to a whole number of turns: as many as the wedges that cross
    // the ray along e1 (from below it to on or above it; a wedge of less than half a turn
    // that does so passes through the ray, not its opposite). One crossing, one turn.
    let mut crossings = 0;
    for c in fan {
        let (a, b) = (f(at(c.1)), f(at(c.2)));
        if a.perp_dot(b) <= M * a.length() * b.length() {
            return Fan::Cycle;
        }
        crossings += usize::from(a.y < 0.0 && b.y >= 0.0);
    }
    if crossings == 1 {
        Fan::Embedded
    } else {
        Fan::Cycle
    }
}

/// Each triangle's box.
pub(crate) fn triangle_boxes(mesh: &Mesh) -> Vec<Box3> {
    (0..mesh.triangles.len())
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (a.min(b).min(c), a.max(b).max(c))
        })
        .collect()
}

/// An axis-aligned box: its low and high corners.
pub(crate) type Box3 = (DVec3, DVec3);

#[cfg(test)]
pub(crate) fn boxes_overlap(a: &Box3, b: &Box3) -> bool {
    a.0.cmple(b.1).all() && b.0.cmple(a.1).all()
}

/// Whether triangles s and t meet anywhere but their shared vertices and edge.
pub(crate) fn triangles_clash(mesh: &Mesh, s: usize, t: usize) -> bool {
    let (ts, tt) = (mesh.triangles[s], mesh.triangles[t]);
    let mut shared = [0u32; 3];
    let mut n_shared = 0;
    for i in ts {
        if tt.contains(&i) {
            shared[n_shared] = i;
            n_shared += 1;
        }
    }
    let p = mesh.corners(s);
    let q = mesh.corners(t);
    if apart_in_projection(p, q, &ts, &tt, n_shared) {
        return false;
    }
    match n_shared {
        0 => triangles_meet(p, q),
        1 => {
            // Rotate both so the shared vertex comes first.
            let v = shared[0];
            let rs = ts.iter().position(|&i| i == v).unwrap_or(0);
            let rt = tt.iter().position(|&i| i == v).unwrap_or(0);
            let p = [p[rs], p[(rs + 1) % 3], p[(rs + 2) % 3]];
            let q = [q[rt], q[(rt + 1) % 3], q[(rt + 2) % 3]];
            // q's far corners strictly on one side of p's plane (or the reverse): they
            // meet at the shared vertex alone.
            let (d1, d2) = (o3(p[0], p[1], p[2], q[1]), o3(p[0], p[1], p[2], q[2]));
            if d1 * d2 > 0.0 {
                return false;
            }
            let (e1, e2) = (o3(q[0], q[1], q[2], p[1]), o3(q[0], q[1], q[2], p[2]));
            if e1 * e2 > 0.0 {
                return false;
            }
            if d1 == 0.0 && d2 == 0.0 {
                coplanar_fans_overlap(p, q)
            } else {
                segment_meets_triangle(p[1], p[2], q) || segment_meets_triangle(q[1], q[2], p)
            }
        }
        2 => {
            // Sharing an edge: they clash only when folded onto each other.
            let a = mesh.vertices[shared[0] as usize];
            let b = mesh.vertices[shared[1] as usize];
            let ps = *p.iter().find(|x| **x != a && **x != b).unwrap_or(&p[0]);
            let qs = *q.iter().find(|x| **x != a && **x != b).unwrap_or(&q[0]);
            if o3(a, b, ps, qs) != 0.0 {
                return false;
            }
            same_side_in_plane(a, b, ps, qs)
        }
        _ => true, // the same three vertices twice
    }
}

/// A quick, conservative answer that triangles `p` and `q` (vertex indices `ip`, `iq`,
/// `shared` in common) meet only where they share: their shadows
/// on a plane are apart by more than rounding could account for — across a line through a shared
/// edge, on either side of a shared corner, or by a separating edge — so the triangles
/// are too. `false` means undecided (the exact tests decide). Most pairs a solid's
/// check meets are neighbours, nearly coplanar (one facet) or at an edge's angle, where
/// the exact predicates are slowest; this settles them.
pub(crate) fn apart_in_projection(
    p: [DVec3; 3],
    q: [DVec3; 3],
    ip: &[u32; 3],
    iq: &[u32; 3],
    shared: usize,
) -> bool {
    // Seen along the sum of their normals, both face the viewer: neither shadow is
    // edge-on, whatever the angle between them (short of folded back).
    let (np, nq) = (
        (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero(),
        (q[1] - q[0]).cross(q[2] - q[0]).normalize_or_zero(),
    );
    let view = (np + nq).try_normalize().unwrap_or(np);
    if view == DVec3::ZERO {
        return false;
    }
    let (e1, e2) = view.any_orthonormal_pair();
    let f = |x: DVec3| {
        let x = x - p[0];
        DVec2::new(x.dot(e1), x.dot(e2))
    };
    let (a, b) = (p.map(f), q.map(f));
    // Far below any sliver the checker passes (the margins are relative).
    const M: f64 = 1e-9;
    let cross = |u: DVec2, v: DVec2| u.perp_dot(v);
    let clear = |u: DVec2, v: DVec2, sign: f64| {
        let c = cross(u, v) * sign;
        c > M * u.length() * v.length()
    };
    match shared {
        0 => {
            // A separating edge of either triangle's shadow.
            let scale = a
                .iter()
                .chain(&b)
                .map(|x| x.abs().max_element())
                .fold(1.0, f64::max);
            let separates = |t: &[DVec2; 3], o: &[DVec2; 3]| {
                let sign = cross(t[1] - t[0], t[2] - t[0]).signum();
                (0..3).any(|k| {
                    let (e0, e1) = (t[k], t[(k + 1) % 3]);
                    let n = -(e1 - e0).perp() * sign; // points out of t
                    let margin = M * (e1 - e0).length() * scale;
                    let inner = n.dot(t[(k + 2) % 3] - e0);
                    inner < -margin && o.iter().all(|x| n.dot(*x - e0) > margin)
                })
            };
            separates(&a, &b) || separates(&b, &a)
        }
        1 => {
            let i = ip.iter().position(|v| iq.contains(v)).unwrap_or(0);
            let j = iq.iter().position(|v| *v == ip[i]).unwrap_or(0);
            let v = a[i];
            let (p1, p2) = (a[(i + 1) % 3] - v, a[(i + 2) % 3] - v);
            let (q1, q2) = (b[(j + 1) % 3] - v, b[(j + 2) % 3] - v);
            // Each shadow a wedge at the shared corner: apart if a line through the corner
            // along one of the four sides has one wedge on each side of it (and no side
            // of one runs along a side of the other).
            let (sp, sq) = (cross(p1, p2), cross(q1, q2));
            if !clear(p1, p2, sp.signum()) || !clear(q1, q2, sq.signum()) {
                return false;
            }
            let side = |d: DVec2, x: DVec2| {
                let c = cross(d, x);
                if c.abs() > M * d.length() * x.length() {
                    c.signum()
                } else if d.dot(x) > 0.0 {
                    0.0
                } else {
                    f64::NAN // on the line, the other way: either side will do
                }
            };
            [p1, p2, q1, q2].iter().any(|&d| {
                let (mine, theirs) = ([side(d, p1), side(d, p2)], [side(d, q1), side(d, q2)]);
                // Along d itself both ways is a shared ray: not apart.
                if mine.contains(&0.0) && theirs.contains(&0.0) {
                    return false;
                }
                if mine.iter().any(|x| x.is_nan()) && theirs.iter().any(|x| x.is_nan()) {
                    return false;
                }
                let Some(&s) = mine.iter().find(|x| x.abs() == 1.0) else {
                    return false;
                };
                mine.iter().all(|&x| x != -s) && theirs.iter().all(|&x| x != s)
            })
        }
        2 => {
            let far_p = (0..3).find(|&k| !iq.contains(&ip[k])).unwrap_or(0);
            let far_q = (0..3).find(|&k| !ip.contains(&iq[k])).unwrap_or(0);
            let (e0, e1) = (a[(far_p + 1) % 3], a[(far_p + 2) % 3]);
            let (u, x, y) = (e1 - e0, a[far_p] - e0, b[far_q] - e0);
            // The two far corners clearly on either side of the shared edge's line.
            let (cx, cy) = (cross(u, x), cross(u, y));
            cx * cy < 0.0
                && cx.abs() > M * u.length() * x.length()
                && cy.abs() > M * u.length() * y.length()
        }
        _ => false,
    }
}

/// Whether segment ab shares a point with triangle t (non-coplanar case, or touching).
pub(crate) fn segment_meets_triangle(a: DVec3, b: DVec3, t: [DVec3; 3]) -> bool {
    let da = o3(t[0], t[1], t[2], a);
    let db = o3(t[0], t[1], t[2], b);
    if (da > 0.0 && db > 0.0) || (da < 0.0 && db < 0.0) {
        return false;
    }
    if da == 0.0 && db == 0.0 {
        // In the plane: a 2D question.
        let (ax, ay) = drop_axis(t);
        let f = |p: DVec3| DVec2::new(p[ax], p[ay]);
        let tri = [f(t[0]), f(t[1]), f(t[2])];
        return (0..3).any(|k| segments_cross(f(a), f(b), tri[k], tri[(k + 1) % 3]))
            || point_in_triangle_2d(f(a), tri);
    }
    let s0 = o3(a, b, t[0], t[1]);
    let s1 = o3(a, b, t[1], t[2]);
    let s2 = o3(a, b, t[2], t[0]);
    (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0)
}

pub(crate) fn triangles_meet(p: [DVec3; 3], q: [DVec3; 3]) -> bool {
    // One triangle strictly on one side of the other's plane: apart.
    let side = |t: [DVec3; 3], x: [DVec3; 3]| x.map(|v| o3(t[0], t[1], t[2], v));
    let dq = side(p, q);
    if dq.iter().all(|&d| d > 0.0) || dq.iter().all(|&d| d < 0.0) {
        return false;
    }
    let dp = side(q, p);
    if dp.iter().all(|&d| d > 0.0) || dp.iter().all(|&d| d < 0.0) {
        return false;
    }
    if dq.iter().all(|&d| d == 0.0) {
        let (ax, ay) = drop_axis(p);
        let f = |x: DVec3| DVec2::new(x[ax], x[ay]);
        let a = p.map(f);
        let b = q.map(f);
        for i in 0..3 {
            for j in 0..3 {
                if segments_cross(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) {
                    return true;
                }
            }
        }
        return point_in_triangle_2d(a[0], b) || point_in_triangle_2d(b[0], a);
    }
    (0..3).any(|k| segment_meets_triangle(p[k], p[(k + 1) % 3], q))
        || (0..3).any(|k| segment_meets_triangle(q[k], q[(k + 1) % 3], p))
}

/// Two coplanar triangles sharing vertex 0: do they overlap beyond it?
pub(crate) fn coplanar_fans_overlap(p: [DVec3; 3], q: [DVec3; 3]) -> bool {
    let (ax, ay) = drop_axis(p);
    let f = |x: DVec3| DVec2::new(x[ax], x[ay]);
    let a = p.map(f);
    let b = q.map(f);
    // Overlap beyond the apex shows as an edge of one crossing the interior of the
    // other: test the far edges against each other and the spokes strictly.
    let o = orient2d;
    let strictly_inside = |x: DVec2, t: [DVec2; 3]| {
        let s = o(t[0], t[1], t[2]).signum();
        s != 0.0
            && o(t[0], t[1], x) * s > 0.0
            && o(t[1], t[2], x) * s > 0.0
            && o(t[2], t[0], x) * s > 0.0
    };
    // A spoke direction of one strictly inside the other's wedge means overlap.
    let in_wedge = |d: DVec2, t: [DVec2; 3]| {
        let s = o(t[0], t[1], t[2]).signum();
        s != 0.0 && o(t[0], t[1], d) * s > 0.0 && o(t[2], t[0], d) * s > 0.0
    };
    if in_wedge(b[1], a) || in_wedge(b[2], a) || in_wedge(a[1], b) || in_wedge(a[2], b) {
        return true;
    }
    // Identical wedges (spokes coincide) also overlap.
    let mid_b = (b[1] + b[2]) * 0.5;
    let mid_a = (a[1] + a[2]) * 0.5;
    strictly_inside(mid_b, a) || strictly_inside(mid_a, b) || segments_cross(a[1], a[2], b[1], b[2])
}

pub(crate) fn same_side_in_plane(a: DVec3, b: DVec3, p: DVec3, q: DVec3) -> bool {
    let (ax, ay) = drop_axis([a, b, p]);
    let f = |x: DVec3| DVec2::new(x[ax], x[ay]);
    let sp = orient2d(f(a), f(b), f(p));
    let sq = orient2d(f(a), f(b), f(q));
    sp * sq > 0.0
}

/// The two coordinates to keep when projecting triangle t to a plane without collapsing it.
pub(crate) fn drop_axis(t: [DVec3; 3]) -> (usize, usize) {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).abs();
    if n.x >= n.y && n.x >= n.z {
        (1, 2)
    } else if n.y >= n.z {
        (2, 0)
    } else {
        (0, 1)
    }
}

pub(crate) fn point_in_triangle_2d(x: DVec2, t: [DVec2; 3]) -> bool {
    let o = |u: DVec2, v: DVec2| orient2d(u, v, x);
    let (d0, d1, d2) = (o(t[0], t[1]), o(t[1], t[2]), o(t[2], t[0]));
    (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
}
