//! The mesh checker: the promise that every mesh handed out is a closed, oriented,
//! 2-manifold solid with no degenerate triangles and no self-intersections.
//!
//! Decisions on geometry use exact orientation predicates (`robust`), so "touching" is
//! decided exactly on the coordinates given; run it on [`Mesh::as_written`] to check
//! what a file will hold.

use std::collections::{HashMap, HashSet};

use glam::{DVec2, DVec3};
use rayon::prelude::*;
use robust::{orient3d, Coord3D};

use super::mesh::Mesh;
use crate::geom::{orient2d, segments_cross};

/// What the checker found; every count is zero for a valid solid.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct MeshChecks {
    /// Triangles checked.
    pub triangles: usize,
    /// Every edge has exactly two triangles.
    pub closed: bool,
    /// Every edge is traversed once in each direction.
    pub oriented: bool,
    /// Closed, oriented, and every vertex's triangles form one fan.
    pub manifold: bool,
    /// Edges with a single triangle.
    pub open_edges: usize,
    /// Edges with more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges whose two triangles run the same way along them.
    pub misoriented_edges: usize,
    /// Vertices whose triangles form more than one fan (pinched).
    pub non_manifold_vertices: usize,
    /// Triangles with a repeated vertex or zero area.
    pub degenerate_triangles: usize,
    /// Vertices with a NaN or infinite coordinate.
    pub non_finite_vertices: usize,
    /// Pairs of triangles that meet other than along their shared edges and vertices.
    pub self_intersections: usize,
    /// Connected pieces (shells).
    pub shells: usize,
    /// Enclosed volume, mm³.
    pub volume_mm3: f64,
}

impl MeshChecks {
    /// Whether the mesh is a valid solid: closed, oriented, manifold, no degenerate
    /// triangles, finite, free of self-intersections, with positive volume.
    pub fn is_valid(&self) -> bool {
        self.manifold
            && self.degenerate_triangles == 0
            && self.non_finite_vertices == 0
            && self.self_intersections == 0
            && self.volume_mm3 > 0.0
            && self.triangles > 0
    }

    /// A one-line account of what is wrong, for error messages.
    pub fn problems(&self) -> String {
        let mut p = Vec::new();
        let mut add = |n: usize, what: &str| {
            if n > 0 {
                p.push(format!("{n} {what}"));
            }
        };
        add(self.open_edges, "open edges");
        add(self.non_manifold_edges, "non-manifold edges");
        add(self.misoriented_edges, "misoriented edges");
        add(self.non_manifold_vertices, "pinched vertices");
        add(self.degenerate_triangles, "degenerate triangles");
        add(self.non_finite_vertices, "non-finite vertices");
        add(self.self_intersections, "self-intersecting triangle pairs");
        if self.triangles == 0 {
            p.push("no triangles".into());
        } else if self.volume_mm3 <= 0.0 {
            p.push(format!("volume {:.4} mm³ is not positive", self.volume_mm3));
        }
        if p.is_empty() {
            "none".into()
        } else {
            p.join(", ")
        }
    }
}

/// The edges of `mesh` with a single triangle (the rims of its holes), as vertex pairs.
pub fn open_edges(mesh: &Mesh) -> Vec<(u32, u32)> {
    let mut count: HashMap<(u32, u32), (u32, (u32, u32))> = HashMap::new();
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            count.entry((a.min(b), a.max(b))).or_insert((0, (a, b))).0 += 1;
        }
    }
    let mut open: Vec<(u32, u32)> = count
        .values()
        .filter(|(n, _)| *n == 1)
        .map(|(_, e)| *e)
        .collect();
    open.sort_unstable();
    open
}

/// `mesh` with every edge shorter than `min_mm` collapsed to its first end where that
/// keeps the surface a manifold (the two ends share no neighbour but the edge's two
/// opposite corners); the two triangles on the edge go. For needles a boolean left that
/// rounding to f32 would fold.
pub fn collapse_short_edges(mesh: Mesh, min_mm: f64) -> Mesh {
    let short: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|&(a, b)| {
            a < b && mesh.vertices[a as usize].distance(mesh.vertices[b as usize]) < min_mm
        })
        .collect();
    collapse_edges(mesh, short)
}

/// `mesh` with each of `edges` collapsed to its first end where that keeps the surface a
/// manifold, as [`collapse_short_edges`]; each vertex's triangles are kept in a list, so
/// the cost is the edges' neighbourhoods, not the mesh.
fn collapse_edges(mut mesh: Mesh, mut edges: Vec<(u32, u32)>) -> Mesh {
    edges.sort_unstable();
    edges.dedup();
    if edges.is_empty() {
        return mesh;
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
    mesh.triangles = mesh
        .triangles
        .iter()
        .map(|t| t.map(|x| find(&alias, x)))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
        .collect();
    mesh.compacted()
}

/// `mesh` (as written) with the slivers that cross others mended. Rounding to f32 can
/// tilt a sliver a few µm (or nm) thin through its neighbour: of the triangles in
/// self-intersecting pairs, a needle (an edge shorter than `max_mm`) has that edge
/// collapsed; failing any, a cap (a corner within `max_mm` of its long edge) has the
/// long edge flipped. Either moves the surface by less than `max_mm`; call again (and
/// check) until no pair is left.
pub fn mend_clashing_slivers(mesh: Mesh, max_mm: f64) -> Mesh {
    let mut needles = Vec::new();
    let mut caps = Vec::new();
    for t in clashes(&mesh).into_iter().flat_map(|(p, q)| [p, q]) {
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
    flip_long_edges(mesh, caps).0
}

/// The triangles of `mesh` whose corners are exactly collinear (or repeated).
fn flat_triangles(mesh: &Mesh) -> Vec<usize> {
    (0..mesh.triangles.len())
        .filter(|&t| {
            let [a, b, c] = mesh.corners(t);
            (b - a).cross(c - a) == DVec3::ZERO
        })
        .collect()
}

/// How many triangles of `mesh` are flat (exactly collinear or repeated corners).
pub fn flat_when_written(mesh: &Mesh) -> usize {
    flat_triangles(mesh).len()
}

/// `mesh` with each flat triangle whose corner lies on its longest edge flipped away
/// with the triangle across that edge: (a, b, c) with c on ab and (b, a, d) become
/// (a, d, c) and (d, b, c), the same surface without the flat one. Left as it is where the
/// flip would duplicate an edge or the corners coincide.
pub fn flip_flat_triangles(mut mesh: Mesh) -> Mesh {
    for _ in 0..4 {
        let flat = flat_triangles(&mesh);
        if flat.is_empty() {
            break;
        }
        let flipped;
        (mesh, flipped) = flip_long_edges(mesh, flat);
        if flipped == 0 {
            break;
        }
    }
    mesh
}

/// `mesh` with the longest edge of each of `triangles` flipped (to join the triangle's
/// third corner and the far corner of its neighbour across it), where the new edge is
/// not already one; returns the mesh and how many were flipped. Each triangle and its
/// neighbour are flipped at most once.
fn flip_long_edges(mut mesh: Mesh, triangles: Vec<usize>) -> (Mesh, usize) {
    let mut across: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, t) in mesh.triangles.iter().enumerate() {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            across.insert((a, b), k);
        }
    }
    let mut edges: HashSet<(u32, u32)> =
        across.keys().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    let mut touched = HashSet::new();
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
        let Some(&u) = across.get(&(b, a)) else {
            continue;
        };
        if touched.contains(&t) || touched.contains(&u) {
            continue;
        }
        let other = mesh.triangles[u];
        let Some(&d) = other.iter().find(|&&v| v != a && v != b) else {
            continue;
        };
        if edges.contains(&(c.min(d), c.max(d))) {
            continue;
        }
        mesh.triangles[t] = [a, d, c];
        mesh.triangles[u] = [d, b, c];
        edges.remove(&(a.min(b), a.max(b)));
        edges.insert((c.min(d), c.max(d)));
        touched.insert(t);
        touched.insert(u);
    }
    let flipped = touched.len() / 2;
    (mesh, flipped)
}

/// Whether every edge of `mesh` has exactly two triangles running opposite ways along
/// it (closed and oriented, the cheap part of [`check`]): a picture of such a mesh may
/// leave its back faces out.
pub fn edges_closed_and_oriented(mesh: &Mesh) -> bool {
    let mut directed: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    directed.par_sort_unstable();
    if directed.windows(2).any(|w| w[0] == w[1]) {
        return false;
    }
    directed
        .par_iter()
        .all(|&(a, b)| directed.binary_search(&(b, a)).is_ok())
}

/// Checks `mesh` as a solid. Linear in the triangles but for the self-intersection scan,
/// which tests only triangles whose boxes share a grid cell.
pub fn check(mesh: &Mesh) -> MeshChecks {
    let mut r = MeshChecks {
        triangles: mesh.triangles.len(),
        non_finite_vertices: mesh.vertices.iter().filter(|p| !p.is_finite()).count(),
        volume_mm3: mesh.volume(),
        ..Default::default()
    };
    let nv = mesh.vertices.len() as u32;
    if mesh.triangles.iter().flatten().any(|&i| i >= nv) {
        r.degenerate_triangles = mesh.triangles.len();
        return r;
    }
    edge_checks(mesh, &mut r);
    r.non_manifold_vertices = pinched_vertices(mesh);
    r.manifold = r.closed && r.oriented && r.non_manifold_vertices == 0;
    r.degenerate_triangles = (0..mesh.triangles.len())
        .filter(|&t| is_degenerate(mesh, t))
        .count();
    r.shells = shells(mesh);
    if r.non_finite_vertices == 0 {
        r.self_intersections = self_intersections(mesh);
    }
    r
}

fn edge_checks(mesh: &Mesh, r: &mut MeshChecks) {
    // undirected edge → (forward uses, backward uses), forward meaning low → high index.
    let mut edges: HashMap<(u32, u32), (u32, u32)> =
        HashMap::with_capacity(mesh.triangles.len() * 3 / 2);
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a == b {
                continue;
            }
            let e = edges.entry((a.min(b), a.max(b))).or_default();
            if a < b {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    for &(f, b) in edges.values() {
        match f + b {
            1 => r.open_edges += 1,
            2 if f != 1 => r.misoriented_edges += 1,
            2 => {}
            _ => r.non_manifold_edges += 1,
        }
    }
    r.closed = r.open_edges == 0 && r.non_manifold_edges == 0;
    r.oriented = r.misoriented_edges == 0;
}

/// Vertices whose incident triangles do not form a single cycle around them.
fn pinched_vertices(mesh: &Mesh) -> usize {
    // (vertex, next, after): the link edge opposite the vertex in each corner.
    let mut corners: Vec<(u32, u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|&[a, b, c]| [(a, b, c), (b, c, a), (c, a, b)])
        .collect();
    corners.sort_unstable();
    let mut pinched = 0;
    let mut start = 0;
    while start < corners.len() {
        let v = corners[start].0;
        let mut end = start;
        while end < corners.len() && corners[end].0 == v {
            end += 1;
        }
        let link = &corners[start..end];
        // Walk next → after; a single fan visits every corner once before returning.
        let find = |from: u32| link.binary_search_by(|c| c.1.cmp(&from)).ok();
        let mut steps = 0;
        let mut at = link[0].1;
        let first = at;
        while let Some(i) = find(at) {
            at = link[i].2;
            steps += 1;
            if at == first || steps > link.len() {
                break;
            }
        }
        if steps != link.len() || at != first {
            pinched += 1;
        }
        start = end;
    }
    pinched
}

fn is_degenerate(mesh: &Mesh, t: usize) -> bool {
    let [i, j, k] = mesh.triangles[t];
    if i == j || j == k || k == i {
        return true;
    }
    let [a, b, c] = mesh.corners(t);
    // Collinear corners, decided exactly: zero area in all three projections.
    let zero = |f: fn(DVec3) -> DVec2| orient2d(f(a), f(b), f(c)) == 0.0;
    zero(|p| DVec2::new(p.x, p.y))
        && zero(|p| DVec2::new(p.y, p.z))
        && zero(|p| DVec2::new(p.z, p.x))
}

fn shells(mesh: &Mesh) -> usize {
    shell_bounds(mesh).len()
}

/// Each connected piece of `mesh`: its triangles and bounding box, the largest first
/// (for saying where a loose piece is).
pub fn shell_bounds(mesh: &Mesh) -> Vec<(usize, glam::DVec3, glam::DVec3)> {
    let n = mesh.vertices.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn root(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    for t in &mesh.triangles {
        for k in 1..3 {
            let (a, b) = (root(&mut parent, t[0]), root(&mut parent, t[k]));
            if a != b {
                parent[a as usize] = b;
            }
        }
    }
    let mut parts: std::collections::BTreeMap<u32, (usize, glam::DVec3, glam::DVec3)> =
        Default::default();
    for t in 0..mesh.triangles.len() {
        let r = root(&mut parent, mesh.triangles[t][0]);
        let e = parts
            .entry(r)
            .or_insert((0, glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY));
        e.0 += 1;
        for p in mesh.corners(t) {
            e.1 = e.1.min(p);
            e.2 = e.2.max(p);
        }
    }
    let mut v: Vec<_> = parts.into_values().collect();
    v.sort_by_key(|p| std::cmp::Reverse(p.0));
    v
}

fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn o3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Counts pairs of triangles that intersect other than along shared edges and vertices.
fn self_intersections(mesh: &Mesh) -> usize {
    clashes(mesh).len()
}

/// The pairs of triangles of `mesh` that meet other than along shared edges and
/// vertices (for saying where a solid is broken).
pub fn clashes(mesh: &Mesh) -> Vec<(u32, u32)> {
    let n = mesh.triangles.len();
    if n < 2 {
        return Vec::new();
    }
    let boxes: Vec<(DVec3, DVec3)> = (0..n)
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (a.min(b).min(c), a.max(b).max(c))
        })
        .collect();
    let (lo, hi) = boxes.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(l, h), b| (l.min(b.0), h.max(b.1)),
    );
    // Cells about twice the median box size (long slivers then span several cells
    // rather than making every cell crowded), capped so the grid stays small.
    let mut sizes: Vec<f64> = boxes.iter().map(|b| (b.1 - b.0).max_element()).collect();
    let mid = sizes.len() / 2;
    let median = *sizes.select_nth_unstable_by(mid, f64::total_cmp).1;
    let extent = (hi - lo).max(DVec3::splat(1e-9));
    let max_cells_axis = (8.0 * (n as f64).cbrt()).max(1.0);
    let cell = (2.0 * median).max(extent.max_element() / max_cells_axis);
    let dims = (extent / cell).ceil().as_uvec3().max(glam::UVec3::ONE);
    let key = |p: DVec3| ((p - lo) / cell).floor().as_uvec3().min(dims - 1);
    let cell_id =
        |k: glam::UVec3| (k.z as u64 * dims.y as u64 + k.y as u64) * dims.x as u64 + k.x as u64;
    // (cell, triangle) for every cell a triangle's box covers, sorted by cell.
    let mut entries: Vec<(u64, u32)> = boxes
        .par_iter()
        .enumerate()
        .flat_map_iter(|(t, b)| {
            let (k0, k1) = (key(b.0), key(b.1));
            (k0.z..=k1.z).flat_map(move |z| {
                (k0.y..=k1.y).flat_map(move |y| {
                    (k0.x..=k1.x).map(move |x| (cell_id(glam::UVec3::new(x, y, z)), t as u32))
                })
            })
        })
        .collect();
    entries.par_sort_unstable();
    let mut cells: Vec<&[(u64, u32)]> = entries.chunk_by(|a, b| a.0 == b.0).collect();
    // Crowded cells first, so the threads finish together.
    cells.sort_unstable_by_key(|c| std::cmp::Reverse(c.len()));
    cells
        .par_iter()
        .flat_map_iter(|list| {
            let here = list[0].0;
            let mut found = Vec::new();
            for (i, &(_, s)) in list.iter().enumerate() {
                let bs = boxes[s as usize];
                for &(_, t) in &list[i + 1..] {
                    let bt = boxes[t as usize];
                    let ilo = bs.0.max(bt.0);
                    if ilo.cmpgt(bs.1.min(bt.1)).any() {
                        continue;
                    }
                    // Test each pair once: in the cell holding the low corner of the overlap.
                    if cell_id(key(ilo)) != here {
                        continue;
                    }
                    if triangles_clash(mesh, s as usize, t as usize) {
                        found.push((s, t));
                    }
                }
            }
            found
        })
        .collect()
}

/// Whether triangles s and t meet anywhere but their shared vertices and edge.
fn triangles_clash(mesh: &Mesh, s: usize, t: usize) -> bool {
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

/// Whether segment ab shares a point with triangle t (non-coplanar case, or touching).
fn segment_meets_triangle(a: DVec3, b: DVec3, t: [DVec3; 3]) -> bool {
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

fn triangles_meet(p: [DVec3; 3], q: [DVec3; 3]) -> bool {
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
fn coplanar_fans_overlap(p: [DVec3; 3], q: [DVec3; 3]) -> bool {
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

fn same_side_in_plane(a: DVec3, b: DVec3, p: DVec3, q: DVec3) -> bool {
    let (ax, ay) = drop_axis([a, b, p]);
    let f = |x: DVec3| DVec2::new(x[ax], x[ay]);
    let sp = orient2d(f(a), f(b), f(p));
    let sq = orient2d(f(a), f(b), f(q));
    sp * sq > 0.0
}

/// The two coordinates to keep when projecting triangle t to a plane without collapsing it.
fn drop_axis(t: [DVec3; 3]) -> (usize, usize) {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).abs();
    if n.x >= n.y && n.x >= n.z {
        (1, 2)
    } else if n.y >= n.z {
        (2, 0)
    } else {
        (0, 1)
    }
}

fn point_in_triangle_2d(x: DVec2, t: [DVec2; 3]) -> bool {
    let o = |u: DVec2, v: DVec2| orient2d(u, v, x);
    let (d0, d1, d2) = (o(t[0], t[1]), o(t[1], t[2]), o(t[2], t[0]));
    (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::super::mesh::tests::cuboid;
    use super::*;

    #[test]
    fn a_box_is_a_valid_solid() {
        let m = cuboid(DVec3::ZERO, DVec3::ONE);
        let c = check(&m);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 1);
        assert!((c.volume_mm3 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_missing_triangle_is_open() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.triangles.pop();
        let c = check(&m);
        assert!(!c.closed && !c.is_valid());
        assert_eq!(c.open_edges, 3);
    }

    #[test]
    fn a_flipped_triangle_is_misoriented() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.triangles[0].swap(1, 2);
        let c = check(&m);
        assert!(!c.oriented && !c.is_valid());
        assert_eq!(c.misoriented_edges, 3);
    }

    #[test]
    fn overlapping_boxes_self_intersect() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.append(&cuboid(DVec3::splat(0.5), DVec3::splat(1.5)));
        let c = check(&m);
        assert!(c.manifold, "each box alone is manifold");
        assert!(c.self_intersections > 0);
        assert!(!c.is_valid());
        // Apart, they are two valid shells.
        let mut apart = cuboid(DVec3::ZERO, DVec3::ONE);
        apart.append(&cuboid(DVec3::splat(2.0), DVec3::splat(3.0)));
        let c = check(&apart);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 2);
    }

    #[test]
    fn boxes_sharing_a_corner_vertex_are_pinched() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.append(&cuboid(DVec3::ONE, DVec3::splat(2.0)));
        let w = m.as_written();
        let c = check(&w);
        assert_eq!(c.non_manifold_vertices, 1);
        assert!(!c.is_valid());
    }

    #[test]
    fn nan_and_degenerate_are_caught() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.vertices[0].x = f64::NAN;
        assert_eq!(check(&m).non_finite_vertices, 1);
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.triangles[0] = [0, 0, 1];
        assert!(check(&m).degenerate_triangles >= 1);
    }
}
