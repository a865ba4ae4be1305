//! Finishing a mesh for a file: needles collapsed, flat triangles flipped away, and the
//! slivers that rounding to f32 tilted through a neighbour mended, round by round, the
//! clashes sought again after each round only where that round changed the surface.
//!
//! Each operation here moves the surface by less than the edge or height it is given
//! and keeps it a closed, oriented manifold; what it hands back is checked by
//! [`super::check()`] like any other mesh.

use crate::hash::HashSet;

use glam::DVec3;
use rayon::prelude::*;

use crate::check::clash::{self, Box3};
use crate::check::{self, MeshChecks};
use crate::mesh::Mesh;

/// `mesh` with every edge shorter than `min_mm` collapsed to its first end where that
/// keeps the surface a manifold (the two ends share no neighbour but the edge's two
/// opposite corners); the two triangles on the edge go. For needles a boolean left that
/// rounding to f32 would fold.
pub(crate) fn collapse_short_edges(mesh: Mesh, min_mm: f64) -> Mesh {
    let short: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|&(a, b)| {
            a < b && mesh.vertices[a as usize].distance(mesh.vertices[b as usize]) < min_mm
        })
        .collect();
    collapse_edges(mesh, short).0
}

/// The box round some points.
fn bounds(points: impl IntoIterator<Item = DVec3>) -> Box3 {
    points
        .into_iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        })
}

/// `mesh` with each of `edges` collapsed to its first end where that keeps the surface a
/// manifold, as [`collapse_short_edges`], and the boxes where the surface changed (each
/// moved or removed triangle's box before and after); each vertex's triangles are kept
/// in a list, so the cost is the edges' neighbourhoods, not the mesh.
fn collapse_edges(mut mesh: Mesh, mut edges: Vec<(u32, u32)>) -> (Mesh, Vec<Box3>) {
    edges.sort_unstable();
    edges.dedup();
    if edges.is_empty() {
        return (mesh, Vec::new());
    }
    let n = mesh.vertices.len();
    let mut around: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            around[v as usize].push(t as u32);
        }
    }
    let mut alias: Vec<u32> = (0..n as u32).collect();
    let find = |alias: &[u32], mut v: u32| {
        while alias[v as usize] != v {
            v = alias[v as usize];
        }
        v
    };
    for (a, b) in edges {
        let (a, b) = (find(&alias, a), find(&alias, b));
        if a == b {
            continue;
        }
        let ring = |v: u32, alias: &[u32], around: &[Vec<u32>]| -> HashSet<u32> {
            around[v as usize]
                .iter()
                .map(|&t| mesh.triangles[t as usize].map(|x| find(alias, x)))
                .filter(|t| t.contains(&v) && t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
                .flat_map(|t| t.into_iter())
                .filter(|&x| x != v)
                .collect()
        };
        let (ra, rb) = (ring(a, &alias, &around), ring(b, &alias, &around));
        let shared = ra.intersection(&rb).filter(|&&x| x != a && x != b).count();
        if rb.contains(&a) && shared == 2 {
            alias[b as usize] = a;
            let moved = std::mem::take(&mut around[b as usize]);
            around[a as usize].extend(moved);
        }
    }
    let at = |i: u32| mesh.vertices[i as usize];
    let mut changed = Vec::new();
    let mut kept = Vec::with_capacity(mesh.triangles.len());
    for t in &mesh.triangles {
        let m = t.map(|x| find(&alias, x));
        if m != *t {
            changed.push(bounds(t.iter().chain(&m).map(|&i| at(i))));
        }
        if m[0] != m[1] && m[1] != m[2] && m[2] != m[0] {
            kept.push(m);
        }
    }
    mesh.triangles = kept;
    (mesh.compacted(), changed)
}

/// `mesh` (as written) with the slivers of the clashing pairs `clashes` mended, and the
/// boxes where the surface changed (none where nothing could be mended). Rounding to
/// f32 can tilt a sliver a few µm (or nm) thin through its neighbour: of the triangles
/// in the pairs, a needle (an edge shorter than `max_mm`) has that edge collapsed;
/// failing any, a cap (a corner within `max_mm` of its long edge) has the long edge
/// flipped. Either moves the surface by less than `max_mm`; [`check_mended`] calls it
/// round by round until no pair is left.
fn mend_slivers(mesh: Mesh, clashes: &[(u32, u32)], max_mm: f64) -> (Mesh, Vec<Box3>) {
    let mut needles = Vec::new();
    let mut caps = Vec::new();
    for &t in clashes.iter().flat_map(|(p, q)| [p, q]) {
        let tri = mesh.triangles[t as usize];
        let p = tri.map(|i| mesh.vertices[i as usize]);
        let mut longest: f64 = 0.0;
        for k in 0..3 {
            let e = p[k].distance(p[(k + 1) % 3]);
            longest = longest.max(e);
            if e < max_mm {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                needles.push((a.min(b), a.max(b)));
            }
        }
        let height = (p[1] - p[0]).cross(p[2] - p[0]).length() / longest.max(f64::MIN_POSITIVE);
        if height < max_mm {
            caps.push(t as usize);
        }
    }
    if !needles.is_empty() {
        return collapse_edges(mesh, needles);
    }
    caps.sort_unstable();
    caps.dedup();
    flip_long_edges(mesh, caps)
}

/// The checks of `mesh` (as written) and, where its slivers clash, the mesh with them
/// mended ([`mend_slivers`]) and its checks: at most `rounds` rounds — a flip can leave
/// its neighbour the next sliver to mend — stopping where no pair clashes, where a round
/// changes nothing (as every later one would change nothing too), or where the surface
/// stops being a manifold. The check's own clashes start the mending; after a round only
/// the triangles near what it changed are tested again ([`check::clashes_near`]: a pair
/// of triangles neither of which moved, nor clashed before, cannot clash now), and the
/// mesh handed back is checked whole but for its clashes, which that search near the
/// last changes has found (searched whole again where it met a pinched fan). The mesh is
/// `None` where nothing was mended.
pub(crate) fn check_mended(mesh: &Mesh, max_mm: f64, rounds: usize) -> (MeshChecks, Option<Mesh>) {
    let (checks, mut pairs) = check::check_and_clashes(mesh);
    if checks.self_intersections == 0 || !checks.manifold {
        return (checks, None);
    }
    let mut mesh = mesh.clone();
    let mut changed_any = false;
    // Whether `pairs` are all the pairs that clash in `mesh` as it is now.
    let mut current = true;
    for _ in 0..rounds {
        if pairs.is_empty() {
            break;
        }
        let mut near: Vec<Box3> = pairs
            .iter()
            .flat_map(|&(p, q)| [p, q])
            .map(|t| bounds(mesh.corners(t as usize)))
            .collect();
        let (mended, changed) = mend_slivers(mesh, &pairs, max_mm);
        mesh = mended;
        if changed.is_empty() {
            break;
        }
        changed_any = true;
        near.extend(changed);
        let (found, pinched) = clash::clashes_near(&mesh, &near);
        current = !pinched;
        if pinched {
            break;
        }
        pairs = found;
    }
    if !changed_any {
        return (checks, None);
    }
    let checks = if current {
        check::check_with_clashes(&mesh, pairs.len())
    } else {
        check::check(&mesh)
    };
    (checks, Some(mesh))
}

/// The triangles of `mesh` whose corners are exactly collinear (or repeated).
fn flat_triangles(mesh: &Mesh) -> Vec<usize> {
    (0..mesh.triangles.len())
        .into_par_iter()
        .filter(|&t| {
            let [a, b, c] = mesh.corners(t);
            (b - a).cross(c - a) == DVec3::ZERO
        })
        .collect()
}

/// How many triangles of `mesh` are flat (exactly collinear or repeated corners).
pub(crate) fn flat_when_written(mesh: &Mesh) -> usize {
    flat_triangles(mesh).len()
}

/// `mesh` with each flat triangle whose corner lies on its longest edge flipped away
/// with the triangle across that edge: (a, b, c) with c on ab and (b, a, d) become
/// (a, d, c) and (d, b, c), the same surface without the flat one. Left as it is where the
/// flip would duplicate an edge or the corners coincide.
pub(crate) fn flip_flat_triangles(mut mesh: Mesh) -> Mesh {
    for _ in 0..4 {
        let flat = flat_triangles(&mesh);
        if flat.is_empty() {
            break;
        }
        let changed;
        (mesh, changed) = flip_long_edges(mesh, flat);
        if changed.is_empty() {
            break;
        }
    }
    mesh
}

/// `mesh` with the longest edge of each of `triangles` flipped (to join the triangle's
/// third corner and the far corner of its neighbour across it), where the new edge is
/// not already one; returns the mesh and the box of each pair flipped. Each triangle and
/// its neighbour are flipped at most once. Only the triangles round the listed ones'
/// corners are looked at: the cost is theirs and one pass over the mesh.
fn flip_long_edges(mut mesh: Mesh, triangles: Vec<usize>) -> (Mesh, Vec<Box3>) {
    if triangles.is_empty() {
        return (mesh, Vec::new());
    }
    // Each listed triangle's corners, with every triangle round them (a flip adds its
    // new triangles to the lists of their corners; each use checks the triangle still
    // has the corner).
    let mut listed = vec![false; mesh.vertices.len()];
    for &t in &triangles {
        for v in mesh.triangles[t] {
            listed[v as usize] = true;
        }
    }
    let mut around: crate::hash::HashMap<u32, Vec<usize>> = Default::default();
    for (k, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            if listed[v as usize] {
                around.entry(v).or_default().push(k);
            }
        }
    }
    let mut touched = HashSet::default();
    let mut changed = Vec::new();
    for t in triangles {
        let tri = mesh.triangles[t];
        let p = tri.map(|i| mesh.vertices[i as usize]);
        if p[0] == p[1] || p[1] == p[2] || p[2] == p[0] {
            continue;
        }
        // The longest edge (a, b), and c the corner on it.
        let k = (0..3)
            .max_by(|&i, &j| {
                p[i].distance_squared(p[(i + 1) % 3])
                    .total_cmp(&p[j].distance_squared(p[(j + 1) % 3]))
            })
            .unwrap_or(0);
        let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let triangles = &mesh.triangles;
        let has_edge =
            |tri: &[u32; 3], x: u32, y: u32| (0..3).any(|i| tri[i] == x && tri[(i + 1) % 3] == y);
        let round = |v: u32| around.get(&v).into_iter().flatten().copied();
        let Some(u) = round(a).find(|&u| has_edge(&triangles[u], b, a)) else {
            continue;
        };
        if touched.contains(&t) || touched.contains(&u) {
            continue;
        }
        let other = triangles[u];
        let Some(&d) = other.iter().find(|&&v| v != a && v != b) else {
            continue;
        };
        if round(c).any(|s| triangles[s].contains(&c) && triangles[s].contains(&d)) {
            continue;
        }
        changed.push(bounds([a, b, c, d].map(|i| mesh.vertices[i as usize])));
        mesh.triangles[t] = [a, d, c];
        mesh.triangles[u] = [d, b, c];
        for (v, s) in [(d, t), (c, u)] {
            if let Some(list) = around.get_mut(&v) {
                list.push(s);
            }
        }
        touched.insert(t);
        touched.insert(u);
    }
    (mesh, changed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed grid-faceted box (n × n quads a side) of size `s`, at `at`.
    fn boxed(n: usize, s: f64, at: DVec3) -> Mesh {
        let mut m = Mesh::default();
        let mut index = crate::hash::HashMap::default();
        let mut vertex = |m: &mut Mesh, q: [i64; 3]| -> u32 {
            *index.entry(q).or_insert_with(|| {
                m.vertices
                    .push(at + DVec3::new(q[0] as f64, q[1] as f64, q[2] as f64) * s / n as f64);
                m.vertices.len() as u32 - 1
            })
        };
        let n = n as i64;
        for axis in 0..3 {
            for side in [0, n] {
                for i in 0..n {
                    for j in 0..n {
                        let q = |di: i64, dj: i64| {
                            let mut p = [0; 3];
                            p[axis] = side;
                            p[(axis + 1) % 3] = i + di;
                            p[(axis + 2) % 3] = j + dj;
                            p
                        };
                        let c = [q(0, 0), q(1, 0), q(1, 1), q(0, 1)].map(|p| vertex(&mut m, p));
                        let t = if side == 0 {
                            [[c[0], c[2], c[1]], [c[0], c[3], c[2]]]
                        } else {
                            [[c[0], c[1], c[2]], [c[0], c[2], c[3]]]
                        };
                        m.triangles.extend(t);
                    }
                }
            }
        }
        m
    }

    #[test]
    fn a_grid_box_is_valid() {
        let c = check::check(&boxed(4, 2.0, DVec3::ZERO));
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.triangles, 6 * 16 * 2);
        assert!((c.volume_mm3 - 8.0).abs() < 1e-12);
    }

    /// The clashes sought near what changed are the clashes sought over the whole mesh,
    /// for two overlapping boxes where one vertex is pushed into the other box.
    #[test]
    fn clashes_near_a_change_are_the_clashes_of_the_whole() {
        let mut m = boxed(4, 2.0, DVec3::ZERO);
        let other = boxed(4, 2.0, DVec3::new(3.0, 0.5, 0.5));
        let base = m.vertices.len() as u32;
        m.vertices.extend(other.vertices);
        m.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
        assert!(clash::clashes(&m).is_empty());
        // Push the first box's corner vertex at (2, 1, 1) face-centre out into the other.
        let v = m
            .vertices
            .iter()
            .position(|p| *p == DVec3::new(2.0, 1.0, 1.0))
            .expect("a face-centre vertex");
        let before = bounds([m.vertices[v]]);
        m.vertices[v].x = 3.6;
        let after = bounds([m.vertices[v]]);
        let whole = clash::clashes(&m);
        assert!(!whole.is_empty());
        let (near, pinched) = clash::clashes_near(&m, &[before, after]);
        assert!(!pinched);
        assert_eq!(near, whole);
        // Nothing near a far box.
        let far = bounds([DVec3::splat(-5.0)]);
        assert!(clash::clashes_near(&m, &[far]).0.is_empty());
        // Told the clashes found near the change, the check finds all else as a whole one.
        assert_eq!(check::check_with_clashes(&m, near.len()), check::check(&m));
    }

    #[test]
    fn a_needle_is_collapsed_and_the_box_stays_closed() {
        let mut m = boxed(4, 2.0, DVec3::ZERO);
        // Move one face vertex a micrometre from its neighbour: a needle edge.
        let v = m
            .vertices
            .iter()
            .position(|p| *p == DVec3::new(2.0, 1.0, 1.0))
            .expect("a face vertex");
        m.vertices[v] = DVec3::new(2.0, 1.5 - 1e-6, 1.0);
        let n = m.triangles.len();
        let (c, changed) = collapse_edges(m.clone(), {
            let w = m
                .vertices
                .iter()
                .position(|p| *p == DVec3::new(2.0, 1.5, 1.0))
                .expect("its neighbour") as u32;
            vec![((v as u32).min(w), (v as u32).max(w))]
        });
        assert_eq!(c.triangles.len(), n - 2);
        assert!(!changed.is_empty());
        let k = check::check(&c);
        assert!(k.is_valid(), "{}", k.problems());
        assert!((k.volume_mm3 - 8.0).abs() < 1e-9);
    }

    #[test]
    fn a_flat_triangle_is_flipped_away() {
        let mut m = boxed(2, 2.0, DVec3::ZERO);
        // Move the top's centre onto the middle of the chord between two of its
        // triangle's other corners: that triangle lies flat, the surface still on z = 2.
        let centre = m
            .vertices
            .iter()
            .position(|p| *p == DVec3::new(1.0, 1.0, 2.0))
            .expect("the top's centre");
        m.vertices[centre] = DVec3::new(0.5, 1.5, 2.0);
        let flats = flat_when_written(&m);
        assert!(flats > 0);
        let f = flip_flat_triangles(m);
        assert_eq!(flat_when_written(&f), 0);
        let k = check::check(&f);
        assert!(k.is_valid(), "{}", k.problems());
        assert!((k.volume_mm3 - 8.0).abs() < 1e-12);
    }
}
