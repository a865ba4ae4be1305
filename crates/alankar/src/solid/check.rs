//! The mesh checker: the promise that every mesh handed out is a closed, oriented,
//! 2-manifold solid with no degenerate triangles and no self-intersections.
//!
//! Decisions on geometry use exact orientation predicates (`robust`), so "touching" is
//! decided exactly on the coordinates given; run it on [`Mesh::as_written`] to check
//! what a file will hold.

use std::collections::HashMap;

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
    check_and_clashes(mesh).0
}

/// [`check`], with the clashing pairs its self-intersection scan found.
pub(super) fn check_and_clashes(mesh: &Mesh) -> (MeshChecks, Vec<(u32, u32)>) {
    let mut r = MeshChecks {
        triangles: mesh.triangles.len(),
        non_finite_vertices: mesh.vertices.iter().filter(|p| !p.is_finite()).count(),
        volume_mm3: mesh.volume(),
        ..Default::default()
    };
    let nv = mesh.vertices.len() as u32;
    if mesh.triangles.iter().flatten().any(|&i| i >= nv) {
        r.degenerate_triangles = mesh.triangles.len();
        return (r, Vec::new());
    }
    edge_checks(mesh, &mut r);
    let fans = fans(mesh);
    r.non_manifold_vertices = fans.iter().filter(|f| **f == Fan::Pinched).count();
    r.manifold = r.closed && r.oriented && r.non_manifold_vertices == 0;
    r.degenerate_triangles = (0..mesh.triangles.len())
        .filter(|&t| is_degenerate(mesh, t))
        .count();
    r.shells = shells(mesh);
    let mut pairs = Vec::new();
    if r.non_finite_vertices == 0 {
        pairs = clashes_with(mesh, &fans);
        r.self_intersections = pairs.len();
    }
    (r, pairs)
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

/// For each vertex of `mesh`, a label shared by every vertex of its connected piece
/// (triangles joined by a vertex).
fn pieces(mesh: &Mesh) -> Vec<u32> {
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
    (0..n as u32).map(|v| root(&mut parent, v)).collect()
}

/// `mesh` with every sealed cavity filled: a connected piece whose signed volume is
/// negative (turned inside out, so it bounds a void in the piece around it) is dropped,
/// with the vertices only it used. Returns the mesh and the volume filled, mm³. (Where a
/// motif's foot spans a valley of the face, the kernel can seal a pocket a few µm deep
/// under it; a cast cannot hold a sealed void, and the solid must be one shell.)
pub fn fill_cavities(mesh: Mesh) -> (Mesh, f64) {
    let n = mesh.vertices.len();
    let piece = pieces(&mesh);
    // Each piece's signed volume, under its label (a vertex index).
    let mut volume = vec![0.0; n];
    let mut seen = vec![false; n];
    let mut count = 0;
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t);
        let k = piece[mesh.triangles[t][0] as usize] as usize;
        count += usize::from(!std::mem::replace(&mut seen[k], true));
        volume[k] += a.dot(b.cross(c)) / 6.0;
    }
    let filled: f64 = volume.iter().filter(|&&v| v < 0.0).sum();
    if count < 2 || filled == 0.0 {
        return (mesh, 0.0);
    }
    let mut keep = vec![u32::MAX; n];
    let mut out = Mesh::default();
    for t in &mesh.triangles {
        if volume[piece[t[0] as usize] as usize] < 0.0 {
            continue;
        }
        let t = t.map(|i| {
            if keep[i as usize] == u32::MAX {
                keep[i as usize] = out.vertices.len() as u32;
                out.vertices.push(mesh.vertices[i as usize]);
            }
            keep[i as usize]
        });
        out.triangles.push(t);
    }
    (out, -filled)
}

/// Each connected piece of `mesh`: its triangles and bounding box, the largest first
/// (for saying where a loose piece is).
pub fn shell_bounds(mesh: &Mesh) -> Vec<(usize, glam::DVec3, glam::DVec3)> {
    let piece = pieces(mesh);
    let mut parts: std::collections::BTreeMap<u32, (usize, glam::DVec3, glam::DVec3)> =
        Default::default();
    for t in 0..mesh.triangles.len() {
        let r = piece[mesh.triangles[t][0] as usize];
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
fn clashes_with(mesh: &Mesh, fans: &[Fan]) -> Vec<(u32, u32)> {
    let n = mesh.triangles.len();
    if n < 2 {
        return Vec::new();
    }
    let boxes = triangle_boxes(mesh);
    let tree = Bvh::new(&boxes);
    let found = std::sync::Mutex::new(Vec::new());
    tree.pairs(&|s, t| {
        if pair_clashes(mesh, fans, s, t) {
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
fn pair_clashes(mesh: &Mesh, fans: &[Fan], s: u32, t: u32) -> bool {
    let (ts, tt) = (&mesh.triangles[s as usize], &mesh.triangles[t as usize]);
    if ts
        .iter()
        .any(|v| fans[*v as usize] == Fan::Embedded && tt.contains(v))
    {
        return false;
    }
    triangles_clash(mesh, s as usize, t as usize)
}

/// The pairs of triangles of `mesh` that clash ([`clashes`]) with at least one triangle
/// whose box meets one of `near`, and whether a vertex of those triangles is pinched (its
/// fan not one cycle). Where `near` covers every place the surface changed since a
/// search of the whole, with the triangles that clashed then, these are all the pairs
/// that clash now: a pair neither of which changed or clashed, and whose shared corners'
/// fans did not change (a changed fan has a changed triangle at its corner, so in `near`),
/// clashes no more than it did.
pub(super) fn clashes_near(mesh: &Mesh, near: &[Box3]) -> (Vec<(u32, u32)>, bool) {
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
enum Fan {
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
fn fans(mesh: &Mesh) -> Vec<Fan> {
    fans_where(mesh, |_| true)
}

/// The fans of the vertices `keep` names (the rest [`Fan::Unused`]).
fn fans_where(mesh: &Mesh, keep: impl Fn(u32) -> bool + Sync) -> Vec<Fan> {
    let mut corners: Vec<(u32, u32, u32)> = mesh
        .triangles
        .par_iter()
        .flat_map_iter(|&[a, b, c]| [(a, b, c), (b, c, a), (c, a, b)])
        .filter(|c| keep(c.0))
        .collect();
    corners.par_sort_unstable();
    let mut fans = vec![Fan::Unused; mesh.vertices.len()];
    let found: Vec<(u32, Fan)> = corners
        .par_chunk_by(|x, y| x.0 == y.0)
        .map(|fan| (fan[0].0, fan_kind(mesh, fan)))
        .collect();
    for (v, kind) in found {
        if let Some(f) = fans.get_mut(v as usize) {
            *f = kind;
        }
    }
    fans
}

fn fan_kind(mesh: &Mesh, fan: &[(u32, u32, u32)]) -> Fan {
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
    let mut turn = 0.0;
    for c in fan {
        let (a, b) = (f(at(c.1)), f(at(c.2)));
        let cross = a.perp_dot(b);
        if cross <= M * a.length() * b.length() {
            return Fan::Cycle;
        }
        turn += cross.atan2(a.dot(b));
    }
    if (turn - std::f64::consts::TAU).abs() < 1e-7 {
        Fan::Embedded
    } else {
        Fan::Cycle
    }
}

/// Each triangle's box.
fn triangle_boxes(mesh: &Mesh) -> Vec<Box3> {
    (0..mesh.triangles.len())
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (a.min(b).min(c), a.max(b).max(c))
        })
        .collect()
}

/// An axis-aligned box: its low and high corners.
pub(super) type Box3 = (DVec3, DVec3);

fn boxes_overlap(a: &Box3, b: &Box3) -> bool {
    a.0.cmple(b.1).all() && b.0.cmple(a.1).all()
}

/// A bounding-volume hierarchy over triangle boxes, for finding every pair whose boxes
/// overlap: nodes split at the median of their longest axis down to a few triangles.
struct Bvh {
    /// Triangles, in leaf order.
    order: Vec<u32>,
    /// Their boxes, in the same order.
    boxes: Vec<Box3>,
    nodes: Vec<BvhNode>,
}

struct BvhNode {
    bounds: Box3,
    /// Leaf: its range of `order`; inner: its two children.
    first: u32,
    count: u32,
    children: Option<(u32, u32)>,
}

/// Triangles in a leaf.
const LEAF: usize = 8;

impl Bvh {
    fn new(boxes: &[Box3]) -> Self {
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF + 1);
        let centres: Vec<DVec3> = boxes.iter().map(|b| b.0 + b.1).collect();
        Self::build(boxes, &centres, &mut order, 0, &mut nodes);
        let boxes = order.iter().map(|&t| boxes[t as usize]).collect();
        Bvh {
            order,
            boxes,
            nodes,
        }
    }

    fn build(
        boxes: &[Box3],
        centres: &[DVec3],
        items: &mut [u32],
        first: usize,
        nodes: &mut Vec<BvhNode>,
    ) -> u32 {
        let bounds = items
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &t| {
                (lo.min(boxes[t as usize].0), hi.max(boxes[t as usize].1))
            });
        let at = nodes.len() as u32;
        nodes.push(BvhNode {
            bounds,
            first: first as u32,
            count: items.len() as u32,
            children: None,
        });
        if items.len() > LEAF {
            let centre = |t: u32| centres[t as usize];
            let extent = bounds.1 - bounds.0;
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = items.len() / 2;
            items.select_nth_unstable_by(mid, |a, b| centre(*a)[axis].total_cmp(&centre(*b)[axis]));
            let (left, right) = items.split_at_mut(mid);
            let l = Self::build(boxes, centres, left, first, nodes);
            let r = Self::build(boxes, centres, right, first + mid, nodes);
            nodes[at as usize].children = Some((l, r));
        }
        at
    }

    /// Calls `f(k)` for every box `k` (its index as given) that overlaps `b`.
    fn overlapping(&self, b: &Box3, f: &mut dyn FnMut(u32)) {
        let mut stack = vec![0u32];
        while let Some(a) = stack.pop() {
            let node = &self.nodes[a as usize];
            if !boxes_overlap(&node.bounds, b) {
                continue;
            }
            match node.children {
                Some((l, r)) => stack.extend([l, r]),
                None => {
                    for i in self.leaf(node) {
                        if boxes_overlap(&self.boxes[i], b) {
                            f(self.order[i]);
                        }
                    }
                }
            }
        }
    }

    /// Whether any box overlaps `b`.
    fn meets(&self, b: &Box3) -> bool {
        let mut any = false;
        self.overlapping(b, &mut |_| any = true);
        any
    }

    /// Calls `f(s, t)` once for every pair of distinct triangles whose boxes overlap.
    fn pairs(&self, f: &(dyn Fn(u32, u32) + Sync)) {
        self.within(0, f, 0);
    }

    fn leaf(&self, n: &BvhNode) -> std::ops::Range<usize> {
        n.first as usize..(n.first + n.count) as usize
    }

    /// Pairs inside node `a`.
    fn within(&self, a: u32, f: &(dyn Fn(u32, u32) + Sync), depth: u32) {
        let node = &self.nodes[a as usize];
        let boxes = &self.boxes;
        match node.children {
            None => {
                let items = self.leaf(node);
                for i in items.clone() {
                    for j in i + 1..items.end {
                        if boxes_overlap(&boxes[i], &boxes[j]) {
                            f(self.order[i], self.order[j]);
                        }
                    }
                }
            }
            Some((l, r)) if depth < 8 => {
                rayon::join(
                    || {
                        rayon::join(
                            || self.within(l, f, depth + 1),
                            || self.within(r, f, depth + 1),
                        )
                    },
                    || self.across(l, r, f, depth + 1),
                );
            }
            Some((l, r)) => {
                self.within(l, f, depth + 1);
                self.within(r, f, depth + 1);
                self.across(l, r, f, depth + 1);
            }
        }
    }

    /// Pairs with one triangle under `a` and the other under `b`.
    fn across(&self, a: u32, b: u32, f: &(dyn Fn(u32, u32) + Sync), depth: u32) {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        if !boxes_overlap(&na.bounds, &nb.bounds) {
            return;
        }
        match (na.children, nb.children) {
            (None, None) => {
                let boxes = &self.boxes;
                for i in self.leaf(na) {
                    let bs = &boxes[i];
                    if !boxes_overlap(bs, &nb.bounds) {
                        continue;
                    }
                    for j in self.leaf(nb) {
                        if boxes_overlap(bs, &boxes[j]) {
                            f(self.order[i], self.order[j]);
                        }
                    }
                }
            }
            // Split the larger node (or the one that can be split).
            (ca, cb) => {
                let (keep, (l, r), split_first) = match (ca, cb) {
                    (Some(c), Some(_)) if na.count >= nb.count => (b, c, true),
                    (Some(c), None) => (b, c, true),
                    (_, Some(c)) => (a, c, false),
                    (None, None) => return,
                };
                let go = |child: u32| {
                    if split_first {
                        self.across(child, keep, f, depth + 1)
                    } else {
                        self.across(keep, child, f, depth + 1)
                    }
                };
                if depth < 8 {
                    rayon::join(|| go(l), || go(r));
                } else {
                    go(l);
                    go(r);
                }
            }
        }
    }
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
fn apart_in_projection(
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
    fn a_sealed_cavity_is_filled_and_a_loose_piece_kept() {
        // A 4 mm cube with a 1 mm void inside (the inner cube turned inside out).
        let mut m = cuboid(DVec3::ZERO, DVec3::splat(4.0));
        let mut void = cuboid(DVec3::splat(1.5), DVec3::splat(2.5));
        for t in &mut void.triangles {
            t.swap(1, 2);
        }
        m.append(&void);
        let c = check(&m);
        assert_eq!(c.shells, 2);
        assert!((c.volume_mm3 - 63.0).abs() < 1e-12);
        let (filled, volume) = fill_cavities(m);
        assert!((volume - 1.0).abs() < 1e-12, "{volume}");
        let c = check(&filled);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(
            (c.shells, filled.vertices.len(), filled.triangles.len()),
            (1, 8, 12)
        );
        assert!((c.volume_mm3 - 64.0).abs() < 1e-12);
        // A loose piece outside is the design's to answer for: kept.
        let mut apart = cuboid(DVec3::ZERO, DVec3::ONE);
        apart.append(&cuboid(DVec3::splat(2.0), DVec3::splat(3.0)));
        let (kept, volume) = fill_cavities(apart);
        assert_eq!((volume, check(&kept).shells), (0.0, 2));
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
