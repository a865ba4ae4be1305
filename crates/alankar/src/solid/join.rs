//! A body joined to a solid where it meets only one end of it — a loop on a jhumka's
//! crown, a bail on a pendant's top edge, a stud's post on its back — by the kernel on
//! that end alone. The solid is cut by a plane across it short of the body; the end is
//! closed by a lid on the plane, unioned with the body, and its lid taken off again; the
//! joined end goes back on the rest along the cut, vertex for vertex (the kernel keeps
//! the vertices of facets it does not cut). The kernel's time goes with its operands'
//! size: a jhumka of 47,000 triangles took 50 ms to import; its crown, a few hundred.

use crate::hash::HashMap;

use glam::{DVec2, DVec3};
use spade::{Point2, Triangulation};

use super::draft::parity_fill;
use super::relief::{pt, Cdt};
use super::Kernel;
use crate::mesh::Mesh;

/// How far short of the body the plane cuts, mm: clear of every facet the union makes.
const CLEAR_MM: f64 = 0.1;

/// How near the plane a vertex may lie, mm, before the plane is moved off it (a cut there
/// would make an edge too short to keep).
const OFF_MM: f64 = 1e-5;

/// How near the plane a vertex of the kernel's solid is taken to be on it, mm.
const ON_MM: f64 = 1e-9;

/// `mesh` ∪ `body`, where `body` lies wholly beyond a plane across `mesh` (along the axis
/// from `mesh`'s middle to `body`'s): the kernel unions `body` with `mesh`'s end past that
/// plane only. None where it cannot (no such plane, the kernel refuses, or its solid
/// along the cut is not the end's own): the caller unions the whole.
pub(crate) fn union_at_end(mesh: &Mesh, body: &Mesh) -> Option<Mesh> {
    let (dir, at) = cutting_plane(mesh, body)?;
    let cut = Cut::of(mesh, dir, at);
    let end = Mesh {
        vertices: cut.vertices.clone(),
        triangles: [cut.end.as_slice(), &cut.lid()?].concat(),
    }
    .compacted();
    let joined = Kernel::import(&end, "the piece's end")
        .ok()?
        .union(&Kernel::import(body, "the joined body").ok()?)
        .ok()?
        .mesh();
    // A pocket sealed under the body would be a second shell: the whole is unioned then.
    if crate::check::shell_bounds(&joined).len() != 1 {
        return None;
    }
    cut.put_back(&joined)
}

/// The plane: a unit axis pointing to `body` and the offset along it, clear of `body`
/// by [`CLEAR_MM`] and of every vertex of `mesh` by [`OFF_MM`]; None where it would miss
/// `mesh`.
fn cutting_plane(mesh: &Mesh, body: &Mesh) -> Option<(DVec3, f64)> {
    let (lo, hi) = mesh.bounds()?;
    let (blo, bhi) = body.bounds()?;
    let toward = (blo + bhi - lo - hi) / 2.0;
    let a = toward.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        DVec3::X
    } else if a.y >= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let dir = axis * toward.dot(axis).signum();
    let nearest = body
        .vertices
        .iter()
        .map(|v| v.dot(dir))
        .fold(f64::INFINITY, f64::min);
    let along: Vec<f64> = mesh.vertices.iter().map(|v| v.dot(dir)).collect();
    let mut at = nearest - CLEAR_MM;
    for _ in 0..64 {
        if !along.iter().any(|&d| (d - at).abs() < OFF_MM) {
            let past = along.iter().filter(|&&d| d > at).count();
            return (past > 0 && past < along.len()).then_some((dir, at));
        }
        at -= 3.0 * OFF_MM;
    }
    None
}

/// A mesh cut in two by a plane: its vertices with the points where edges cross the
/// plane after them, and its triangles (split along the plane) on each side.
struct Cut {
    vertices: Vec<DVec3>,
    /// Triangles past the plane (toward the body).
    end: Vec<[u32; 3]>,
    /// Triangles short of it.
    rest: Vec<[u32; 3]>,
    /// The cut's edges (the end's open boundary), by vertex.
    rim: Vec<(u32, u32)>,
    /// Each crossing point by its position in the plane's two other coordinates.
    on_plane: HashMap<(u64, u64), u32>,
    /// The axis the plane is across, and where along it.
    dir: DVec3,
    at: f64,
}

impl Cut {
    fn of(mesh: &Mesh, dir: DVec3, at: f64) -> Cut {
        let d: Vec<f64> = mesh.vertices.iter().map(|v| v.dot(dir) - at).collect();
        let mut cut = Cut {
            vertices: mesh.vertices.clone(),
            end: Vec::new(),
            rest: Vec::new(),
            rim: Vec::new(),
            on_plane: HashMap::default(),
            dir,
            at,
        };
        let mut crossings: HashMap<(u32, u32), u32> = HashMap::default();
        let mut crossing = |cut: &mut Cut, a: u32, b: u32| -> u32 {
            let edge = (a.min(b), a.max(b));
            *crossings.entry(edge).or_insert_with(|| {
                let (p, q) = (cut.vertices[edge.0 as usize], cut.vertices[edge.1 as usize]);
                let (dp, dq) = (d[edge.0 as usize], d[edge.1 as usize]);
                let x = p + (q - p) * (dp / (dp - dq));
                cut.vertices.push(x);
                let i = cut.vertices.len() as u32 - 1;
                cut.on_plane.insert(key(dir, x), i);
                i
            })
        };
        for t in &mesh.triangles {
            let past = t.map(|i| d[i as usize] > 0.0);
            let n = past.iter().filter(|&&p| p).count();
            if n == 3 {
                cut.end.push(*t);
            } else if n == 0 {
                cut.rest.push(*t);
            } else {
                // The corner alone on its side, and the two edges from it that cross.
                let k = (0..3).find(|&k| past[k] == (n == 1)).unwrap_or(0);
                let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let (ab, ac) = (crossing(&mut cut, a, b), crossing(&mut cut, a, c));
                let corner = [a, ab, ac];
                let quad = [[ab, b, c], [ab, c, ac]];
                if n == 1 {
                    cut.end.push(corner);
                    cut.rest.extend(quad);
                } else {
                    cut.rest.push(corner);
                    cut.end.extend(quad);
                }
                cut.rim.push((ab, ac));
            }
        }
        cut
    }

    /// The lid closing the end: the cut's outlines triangulated on the plane, facing
    /// away from the end. None where the outlines cross or meet (a solid cut by a plane
    /// never does so; rounding could).
    fn lid(&self) -> Option<Vec<[u32; 3]>> {
        let mut local: HashMap<u32, usize> = HashMap::default();
        let mut points = Vec::new();
        let mut edges = Vec::new();
        let mut index = |v: u32, points: &mut Vec<_>| {
            *local.entry(v).or_insert_with(|| {
                points.push(v);
                points.len() - 1
            })
        };
        for &(a, b) in &self.rim {
            let e = [index(a, &mut points), index(b, &mut points)];
            edges.push(e);
        }
        let flat: Vec<_> = points
            .iter()
            .map(|&v| pt(flat(self.dir, self.vertices[v as usize])))
            .collect();
        let mut conflicts = 0usize;
        let cdt = Cdt::try_bulk_load_cdt(flat, edges, |_| conflicts += 1).ok()?;
        if conflicts > 0 || cdt.num_vertices() != points.len() {
            return None;
        }
        let mut constraint = vec![false; cdt.num_undirected_edges()];
        for e in cdt.undirected_edges() {
            constraint[e.fix().index()] = cdt.is_constraint_edge(e.fix());
        }
        let inside = parity_fill(&cdt, |k| constraint[k]);
        let mut lid = Vec::new();
        for f in cdt.inner_faces() {
            if !inside[f.fix().index()] {
                continue;
            }
            let mut t = [0u32; 3];
            for (slot, v) in t.iter_mut().zip(f.vertices()) {
                *slot = *self.on_plane.get(&bits(v.position()))?;
            }
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            if (b - a).cross(c - a).dot(self.dir) > 0.0 {
                t.swap(1, 2);
            }
            lid.push(t);
        }
        Some(lid)
    }

    /// The rest with `joined` (the end with its lid, unioned) put back on it: the lid's
    /// triangles dropped, every vertex of `joined` on the plane taken as the crossing
    /// point there. None where one is not a crossing point.
    fn put_back(self, joined: &Mesh) -> Option<Mesh> {
        let (dir, at) = (self.dir, self.at);
        let on = |p: DVec3| (p.dot(dir) - at).abs() < ON_MM;
        let mut vertices = self.vertices;
        let mut at_index = vec![u32::MAX; joined.vertices.len()];
        let mut triangles = self.rest;
        for t in &joined.triangles {
            if t.iter().all(|&i| on(joined.vertices[i as usize])) {
                continue;
            }
            let mut out = [0u32; 3];
            for (slot, &i) in out.iter_mut().zip(t) {
                if at_index[i as usize] == u32::MAX {
                    let p = joined.vertices[i as usize];
                    at_index[i as usize] = if on(p) {
                        *self.on_plane.get(&key(dir, p))?
                    } else {
                        vertices.push(p);
                        vertices.len() as u32 - 1
                    };
                }
                *slot = at_index[i as usize];
            }
            triangles.push(out);
        }
        Some(
            Mesh {
                vertices,
                triangles,
            }
            .compacted(),
        )
    }
}

/// A point on the plane across `dir` (an axis) in its two other coordinates.
fn flat(dir: DVec3, p: DVec3) -> DVec2 {
    if dir.x != 0.0 {
        DVec2::new(p.y, p.z)
    } else if dir.y != 0.0 {
        DVec2::new(p.z, p.x)
    } else {
        DVec2::new(p.x, p.y)
    }
}

/// A point on the plane across `dir`, as its triangulation holds it, to look it up by.
fn key(dir: DVec3, p: DVec3) -> (u64, u64) {
    bits(pt(flat(dir, p)))
}

/// A point of the lid's triangulation, to look it up by.
fn bits(q: Point2<f64>) -> (u64, u64) {
    (q.x.to_bits(), q.y.to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Tolerance;
    use crate::mesh::tests::cuboid;
    use crate::piece::torus;

    /// A loop standing on a block's top, sunk 0.5 mm into it.
    fn block_and_loop() -> (Mesh, Mesh) {
        let block = cuboid(DVec3::new(-5.0, -4.0, 0.0), DVec3::new(5.0, 4.0, 4.0));
        let tol = Tolerance::new(0.01).unwrap();
        let ring = torus(DVec3::new(0.0, 0.0, 6.0), DVec3::X, 2.0, 0.5, tol);
        (block, ring)
    }

    #[test]
    fn a_loop_joined_at_the_end_is_the_whole_union() {
        let (block, ring) = block_and_loop();
        let at_end = union_at_end(&block, &ring).expect("joined at the top");
        let c = crate::check::check(&at_end);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 1);
        let whole = Kernel::import(&block, "block")
            .unwrap()
            .union(&Kernel::import(&ring, "loop").unwrap())
            .unwrap()
            .mesh();
        let (a, b) = (at_end.volume(), whole.volume());
        assert!((a - b).abs() < 1e-9 * b, "{a} against {b}");
        // The block's own volume and the loop's part above its top, more than the block.
        assert!(a > 320.0 && a < 320.0 + ring.volume());
        // The bottom, far from the cut, is the block's own two triangles.
        let bottom = at_end
            .triangles
            .iter()
            .filter(|t| t.iter().all(|&i| at_end.vertices[i as usize].z == 0.0))
            .count();
        assert_eq!(bottom, 2);
    }

    #[test]
    fn the_plane_steps_off_a_row_of_vertices() {
        // The plane would fall on the block's top edge row (z = 4): it moves off it.
        let (block, _) = block_and_loop();
        let tol = Tolerance::new(0.01).unwrap();
        let ring = torus(DVec3::new(0.0, 0.0, 4.1 + 2.5), DVec3::X, 2.0, 0.5, tol);
        let (dir, at) = cutting_plane(&block, &ring).unwrap();
        assert_eq!(dir, DVec3::Z);
        let lowest = ring
            .vertices
            .iter()
            .map(|v| v.z)
            .fold(f64::INFINITY, f64::min);
        assert!(at < lowest - CLEAR_MM + 1e-12);
        assert!(block.vertices.iter().all(|v| (v.z - at).abs() >= OFF_MM));
        // Nothing of the block is past a plane above it: the caller unions the whole.
        let above = torus(DVec3::new(0.0, 0.0, 9.0), DVec3::X, 2.0, 0.5, tol);
        assert!(cutting_plane(&block, &above).is_none());
    }
}
