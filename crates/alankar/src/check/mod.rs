//! The mesh checker: the promise that every mesh handed out is a closed, oriented,
//! 2-manifold solid with no degenerate triangles and no self-intersections.
//!
//! Decisions on geometry use exact orientation predicates (`robust`), so "touching" is
//! decided exactly on the coordinates given; run it on [`Mesh::as_written`] to check
//! what a file will hold.

use crate::hash::HashMap;

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use self::clash::{clashes_with, fans, Fan};

pub(crate) mod apart;
pub(crate) mod bvh;
pub(crate) mod clash;

use crate::geom::orient2d;
use crate::mesh::Mesh;
pub use clash::{clashes, first_clash};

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
    let mut count: HashMap<(u32, u32), (u32, (u32, u32))> = HashMap::default();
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
    checked(mesh, None)
}

/// [`check`] of a mesh whose clashing pairs are known to be `clashes` (a search near
/// every place it changed since a search of the whole: [`clash::clashes_near`]), so its
/// triangles are not searched for them again.
pub(crate) fn check_with_clashes(mesh: &Mesh, clashes: usize) -> MeshChecks {
    checked(mesh, Some(clashes)).0
}

/// [`check`], with the clashing pairs found; `known`, how many clash where that is known
/// (no pair is then given).
fn checked(mesh: &Mesh, known: Option<usize>) -> (MeshChecks, Vec<(u32, u32)>) {
    let mut r = MeshChecks {
        triangles: mesh.triangles.len(),
        non_finite_vertices: mesh.vertices.par_iter().filter(|p| !p.is_finite()).count(),
        volume_mm3: mesh.volume(),
        ..Default::default()
    };
    let nv = mesh.vertices.len() as u32;
    if mesh.triangles.iter().flatten().any(|&i| i >= nv) {
        r.degenerate_triangles = mesh.triangles.len();
        return (r, Vec::new());
    }
    let (fans, degenerate) = rayon::join(
        || fans(mesh),
        || {
            (0..mesh.triangles.len())
                .into_par_iter()
                .with_min_len(1 << 12)
                .filter(|&t| is_degenerate(mesh, t))
                .count()
        },
    );
    r.non_manifold_vertices = fans.par_iter().filter(|f| **f == Fan::Pinched).count();
    r.degenerate_triangles = degenerate;
    // Where every vertex's triangles make one cycle round it, each edge at it is used
    // once each way ([`clash::fan_kind`] walks every corner once), so the mesh is closed
    // and oriented: the edges are counted only where they are not, or where a triangle
    // is degenerate (a repeated corner's edge the fans do not see).
    if r.non_manifold_vertices > 0 || r.degenerate_triangles > 0 {
        edge_checks(mesh, &mut r);
    } else {
        (r.closed, r.oriented) = (true, true);
    }
    r.manifold = r.closed && r.oriented && r.non_manifold_vertices == 0;
    // The shells (a sequential walk) while the intersection search runs.
    let (shells, pairs) = rayon::join(
        || shells(mesh),
        || {
            if r.non_finite_vertices == 0 && known.is_none() {
                clashes_with(mesh, &fans)
            } else {
                Vec::new()
            }
        },
    );
    r.shells = shells;
    r.self_intersections = known.unwrap_or(pairs.len());
    (r, pairs)
}

fn edge_checks(mesh: &Mesh, r: &mut MeshChecks) {
    // undirected edge → (forward uses, backward uses), forward meaning low → high index.
    let mut edges: HashMap<(u32, u32), (u32, u32)> =
        HashMap::with_capacity_and_hasher(mesh.triangles.len() * 3 / 2, Default::default());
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
pub(crate) fn pieces(mesh: &Mesh) -> Vec<u32> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::cuboid;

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
