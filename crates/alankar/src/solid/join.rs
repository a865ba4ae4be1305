//! A body joined to a solid where it meets only one end of it — a loop on a jhumka's
//! crown, a bail on a pendant's top edge, a stud's post on its back, a setting on a
//! ring's top — or cut from it there (a stone's seat), by the kernel on that end alone.
//! The solid is cut by a plane across it short of the body; the end is closed by a lid
//! on the plane, unioned with the body (or cut by it), and its lid taken off again; the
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

/// `mesh` ∪ `body`, where `body` lies wholly beyond a plane across `mesh` (facing from
/// `mesh`'s middle toward `body`'s, or tilted from there so that the least of `mesh` lies
/// past it): the kernel unions `body` with `mesh`'s end past that plane only. None where
/// it cannot (no such plane, the kernel refuses, or its solid along the cut is not the
/// end's own): the caller unions the whole.
pub(crate) fn union_at_end(mesh: &Mesh, body: &Mesh) -> Option<Mesh> {
    let planes = cutting_planes(mesh, &body.vertices)?;
    let body = Kernel::import(body, "the joined body").ok()?;
    planes
        .iter()
        .find_map(|&plane| changed_past(mesh, (Some(&body), None), plane))
}

/// `mesh` ∪ `join` − `cut` (the settings joined, the stones' seats cut), as
/// [`union_at_end`] joins: by the kernel on the end of `mesh` past a plane short of the
/// two's bounding boxes alone (in one import of the end: cut apart, a kundan pendant's
/// settings and seats had each met a plane leaving two pieces of the end). None where it
/// cannot.
pub(crate) fn changed_at_end(
    mesh: &Mesh,
    join: Option<&Kernel>,
    cut: Option<&Kernel>,
) -> Option<Mesh> {
    let corners: Vec<DVec3> = join
        .iter()
        .chain(&cut)
        .flat_map(|k| k.box_corners())
        .collect();
    cutting_planes(mesh, &corners)?
        .iter()
        .find_map(|&plane| changed_past(mesh, (join, cut), plane))
}

/// `mesh` with `join` joined to its end past `plane` and `cut` cut from it, by the
/// kernel on that end alone.
fn changed_past(
    mesh: &Mesh,
    (join, cut): (Option<&Kernel>, Option<&Kernel>),
    plane: Plane,
) -> Option<Mesh> {
    let mesh_cut = Cut::of(mesh, plane);
    let end = Mesh {
        vertices: mesh_cut.vertices.clone(),
        triangles: [mesh_cut.end.as_slice(), &mesh_cut.lid()?].concat(),
    }
    .compacted();
    let mut end = Kernel::import(&end, "the piece's end").ok()?;
    if let Some(j) = join {
        end = end.union(j).ok()?;
    }
    if let Some(c) = cut {
        end = end.difference(c).ok()?;
    }
    let changed = end.mesh();
    // A pocket sealed under the body would be a second shell, as would a piece of the
    // end the body does not meet (or one a cut parts from it): the whole is done then.
    if crate::check::shell_bounds(&changed).len() != 1 {
        return None;
    }
    mesh_cut.put_back(&changed)
}

/// A plane across a mesh: its unit normal (toward the body), where along it, and two
/// unit axes in it, for the lid's triangulation.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Plane {
    dir: DVec3,
    at: f64,
    u: DVec3,
    v: DVec3,
}

impl Plane {
    /// A point on the plane in its own two coordinates.
    fn flat(&self, p: DVec3) -> DVec2 {
        DVec2::new(p.dot(self.u), p.dot(self.v))
    }

    /// A point on the plane, as its triangulation holds it, to look it up by.
    fn key(&self, p: DVec3) -> (u64, u64) {
        bits(pt(self.flat(p)))
    }
}

/// How far the planes tried are tilted from the axis toward the body, each way about
/// each of the two other axes, degrees.
const TILTS_DEG: [f64; 5] = [0.0, -20.0, 20.0, -40.0, 40.0];

/// The planes to cut `mesh` by, each clear of `body` (its points) by [`CLEAR_MM`] and of every vertex
/// of `mesh` by [`OFF_MM`], with some of `mesh` past it: of the one across the axis from
/// `mesh`'s middle to `body`'s and those tilted from it ([`TILTS_DEG`]), the one leaving
/// the fewest of `mesh`'s vertices past it (the kernel's time goes with them: a crescent
/// pendant's bail met 8,000 triangles past the plane across its axis), then the one
/// across the axis if that is another. None where no plane has any of `mesh` past it.
fn cutting_planes(mesh: &Mesh, body: &[DVec3]) -> Option<Vec<Plane>> {
    let (lo, hi) = mesh.bounds()?;
    let (blo, bhi) = crate::mesh::bounds_of(body)?;
    let toward = (blo + bhi - lo - hi) / 2.0;
    let a = toward.abs();
    let (axis, u, v) = if a.x >= a.y && a.x >= a.z {
        (DVec3::X, DVec3::Y, DVec3::Z)
    } else if a.y >= a.z {
        (DVec3::Y, DVec3::Z, DVec3::X)
    } else {
        (DVec3::Z, DVec3::X, DVec3::Y)
    };
    let dir = axis * toward.dot(axis).signum();
    let planes: Vec<(usize, Plane)> = TILTS_DEG
        .iter()
        .flat_map(|&s| TILTS_DEG.iter().map(move |&t| (s, t)))
        .filter_map(|(s, t)| {
            let n = (dir + s.to_radians().tan() * u + t.to_radians().tan() * v).normalize();
            // The plane's own axes: exactly the other two for the untilted plane.
            let (pu, pv) = if s == 0.0 && t == 0.0 {
                (u, v)
            } else {
                let pu = (u - n * u.dot(n)).normalize();
                (pu, n.cross(pu))
            };
            plane_short_of(mesh, body, n).map(|(past, at)| {
                (
                    past,
                    Plane {
                        dir: n,
                        at,
                        u: pu,
                        v: pv,
                    },
                )
            })
        })
        .collect();
    // The fewest past first (of as many, the least tilted: the order tried), then the
    // one across the axis where that is another.
    let best = planes.iter().min_by_key(|&&(past, _)| past)?.1;
    let across = planes.iter().map(|&(_, p)| p).find(|p| p.dir == dir);
    Some(match across {
        Some(p) if p != best => vec![best, p],
        _ => vec![best],
    })
}

/// Where along the unit normal `n` a plane clear of `body` (its points) by [`CLEAR_MM`] and of every
/// vertex of `mesh` by [`OFF_MM`] lies, and how many of `mesh`'s vertices lie past it;
/// None where none does, or all do.
fn plane_short_of(mesh: &Mesh, body: &[DVec3], n: DVec3) -> Option<(usize, f64)> {
    let nearest = body.iter().map(|v| v.dot(n)).fold(f64::INFINITY, f64::min);
    let along: Vec<f64> = mesh.vertices.iter().map(|v| v.dot(n)).collect();
    let mut at = nearest - CLEAR_MM;
    for _ in 0..64 {
        if !along.iter().any(|&d| (d - at).abs() < OFF_MM) {
            let past = along.iter().filter(|&&d| d > at).count();
            return (past > 0 && past < along.len()).then_some((past, at));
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
    /// The plane.
    plane: Plane,
}

impl Cut {
    fn of(mesh: &Mesh, plane: Plane) -> Cut {
        let d: Vec<f64> = mesh
            .vertices
            .iter()
            .map(|v| v.dot(plane.dir) - plane.at)
            .collect();
        let mut cut = Cut {
            vertices: mesh.vertices.clone(),
            end: Vec::new(),
            rest: Vec::new(),
            rim: Vec::new(),
            on_plane: HashMap::default(),
            plane,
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
                cut.on_plane.insert(plane.key(x), i);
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
            .map(|&v| pt(self.plane.flat(self.vertices[v as usize])))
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
            if (b - a).cross(c - a).dot(self.plane.dir) > 0.0 {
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
        let plane = self.plane;
        let on = |p: DVec3| (p.dot(plane.dir) - plane.at).abs() < ON_MM;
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
                        *self.on_plane.get(&plane.key(p))?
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
        let (a, b) = (at_end.volume(), whole(&block, &ring).volume());
        assert!((a - b).abs() < 1e-9 * b, "{a} against {b}");
        // The block's own volume and the loop's part above its top, more than the block.
        assert!(a > 320.0 && a < 320.0 + ring.volume());
        // The bottom, far from the cut, is the block's own two triangles.
        assert_eq!(on_the_bottom(&at_end), 2);
    }

    #[test]
    fn the_plane_steps_off_a_row_of_vertices() {
        // The plane would fall on the block's top edge row (z = 4): it moves off it.
        let (block, _) = block_and_loop();
        let tol = Tolerance::new(0.01).unwrap();
        let ring = torus(DVec3::new(0.0, 0.0, 4.1 + 2.5), DVec3::X, 2.0, 0.5, tol);
        let (past, at) = plane_short_of(&block, &ring.vertices, DVec3::Z).unwrap();
        assert_eq!(past, 4);
        let lowest = ring
            .vertices
            .iter()
            .map(|v| v.z)
            .fold(f64::INFINITY, f64::min);
        assert!(at < lowest - CLEAR_MM + 1e-12);
        assert!(block.vertices.iter().all(|v| (v.z - at).abs() >= OFF_MM));
        // Nothing of the block is past the plane across the axis under a loop above it;
        // past a tilted one, a corner the loop does not meet (two shells): the caller
        // unions the whole.
        let above = torus(DVec3::new(0.0, 0.0, 9.0), DVec3::X, 2.0, 0.5, tol);
        assert!(plane_short_of(&block, &above.vertices, DVec3::Z).is_none());
        assert!(union_at_end(&block, &above).is_none());
    }

    #[test]
    fn a_setting_joined_and_its_seat_cut_at_the_end_are_the_whole_changed() {
        // A collet standing on the block's top, sunk 0.5 mm, and a seat through it
        // reaching 1 mm into the block: both past a plane under the seat alone.
        let (block, _) = block_and_loop();
        let collet = cuboid(DVec3::new(-1.5, -1.5, 3.5), DVec3::new(1.5, 1.5, 5.0));
        let seat = cuboid(DVec3::new(-1.0, -1.0, 3.0), DVec3::new(1.0, 1.0, 6.0));
        let (j, c) = (
            Kernel::import(&collet, "collet").unwrap(),
            Kernel::import(&seat, "seat").unwrap(),
        );
        // 320 of block, the collet's 9 mm² × 1 mm above it, less the seat's 4 mm² ×
        // (1 mm in the block + 1 mm in the collet).
        let at_end = changed_to(&block, (&j, &c), 320.0 + 9.0 - 8.0);
        // The bottom, far from the cut, is the block's own two triangles.
        assert_eq!(on_the_bottom(&at_end), 2);
        // A seat through the block's bottom: no plane across the axis is short of it
        // with any of the block past; a tilted one is (a top corner of the block past
        // it, the seat's bottom short of it), and the end's change is exact.
        let through = cuboid(DVec3::new(-1.0, -1.0, -1.0), DVec3::new(1.0, 1.0, 6.0));
        let t = Kernel::import(&through, "through").unwrap();
        changed_to(&block, (&j, &t), 320.0 + 9.0 - 4.0 * 4.0 - 4.0 * 1.0);
    }

    /// How many of `mesh`'s triangles lie on z = 0.
    fn on_the_bottom(mesh: &Mesh) -> usize {
        let on = |i: &u32| mesh.vertices[*i as usize].z == 0.0;
        mesh.triangles.iter().filter(|t| t.iter().all(on)).count()
    }

    /// `block` ∪ `join` − `cut` changed at its end: one valid shell of `exact` mm³.
    fn changed_to(block: &Mesh, (join, cut): (&Kernel, &Kernel), exact: f64) -> Mesh {
        let m = changed_at_end(block, Some(join), Some(cut)).expect("changed at an end");
        let checks = crate::check::check(&m);
        assert!(
            checks.is_valid() && checks.shells == 1,
            "{}",
            checks.problems()
        );
        assert!(
            (m.volume() - exact).abs() < 1e-9,
            "{} against {exact}",
            m.volume()
        );
        m
    }

    /// A block with a tower at one corner as tall as the loop's foot, and the loop.
    fn block_with_a_tower() -> (Mesh, Mesh) {
        let (block, ring) = block_and_loop();
        let tower = cuboid(DVec3::new(3.5, -4.0, 2.0), DVec3::new(5.0, -2.5, 5.8));
        (whole(&block, &tower), ring)
    }

    /// The whole union of two meshes, by the kernel.
    fn whole(a: &Mesh, b: &Mesh) -> Mesh {
        Kernel::import(a, "a")
            .unwrap()
            .union(&Kernel::import(b, "b").unwrap())
            .unwrap()
            .mesh()
    }

    #[test]
    fn a_plane_tilted_off_a_tower_the_loop_does_not_meet_leaves_it_out() {
        let (mesh, ring) = block_with_a_tower();
        // Across the axis, the tower's top is past the plane with the block's; tilted,
        // the fewest of the mesh's corners are: not the tower's.
        let (across, _) = plane_short_of(&mesh, &ring.vertices, DVec3::Z).unwrap();
        let best = cutting_planes(&mesh, &ring.vertices).unwrap()[0];
        let past = |p: &Plane| mesh.vertices.iter().filter(|v| v.dot(p.dir) > p.at).count();
        assert!(past(&best) < across, "{} of {across}", past(&best));
        assert!(best.dir.z < 1.0 && best.dir.z > 0.7, "{}", best.dir);
        assert!(mesh
            .vertices
            .iter()
            .filter(|v| v.z > 5.0)
            .all(|v| v.dot(best.dir) < best.at));
        // The plane's own axes are unit and square to it and to each other.
        for (a, b) in [(best.u, best.dir), (best.v, best.dir), (best.u, best.v)] {
            assert!(a.dot(b).abs() < 1e-12 && (a.length() - 1.0).abs() < 1e-12);
        }
        let at_end = union_at_end(&mesh, &ring).expect("joined past the tilted plane");
        let c = crate::check::check(&at_end);
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        let (a, b) = (at_end.volume(), whole(&mesh, &ring).volume());
        assert!((a - b).abs() < 1e-9 * b, "{a} against {b}");
    }
}
