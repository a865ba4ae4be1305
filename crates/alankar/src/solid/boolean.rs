//! Mesh booleans through `manifold-rust`, and the balanced union tree for many operands.

use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error as ManifoldError, MeshGLP};

use super::SolidError;
use crate::mesh::Mesh;

/// A solid held by the boolean kernel.
#[derive(Clone)]
pub(crate) struct Kernel(Manifold);

impl Kernel {
    /// Imports `mesh`, which must be closed and manifold by index (the kernel's rule).
    pub(crate) fn import(mesh: &Mesh, what: &str) -> Result<Self, SolidError> {
        let gl = MeshGLP::<f64, u32> {
            num_prop: 3,
            vert_properties: mesh.vertices.iter().flat_map(|p| [p.x, p.y, p.z]).collect(),
            tri_verts: mesh.triangles.iter().flatten().copied().collect(),
            ..Default::default()
        };
        let m = Manifold::from_mesh_glp(&gl);
        status(&m, what)?;
        Ok(Self(m))
    }

    /// The convex hull of `points`.
    pub(crate) fn hull(points: &[glam::DVec3]) -> Result<Self, SolidError> {
        use manifold_rust::linalg::Vec3;
        let pts: Vec<Vec3> = points.iter().map(|p| Vec3::new(p.x, p.y, p.z)).collect();
        let m = Manifold::hull(&pts);
        status(&m, "hull")?;
        Ok(Self(m))
    }

    /// The corners of this solid's bounding box.
    pub(crate) fn box_corners(&self) -> Vec<glam::DVec3> {
        let b = self.0.bounding_box();
        let (lo, hi) = (
            glam::DVec3::new(b.min.x, b.min.y, b.min.z),
            glam::DVec3::new(b.max.x, b.max.y, b.max.z),
        );
        (0..8)
            .map(|k| {
                glam::DVec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect()
    }

    /// This solid's mesh.
    pub(crate) fn mesh(&self) -> Mesh {
        let gl: MeshGLP<f64, u32> = self.0.get_mesh_glp(-1);
        let np = gl.num_prop as usize;
        Mesh {
            vertices: gl
                .vert_properties
                .chunks_exact(np)
                .map(|p| glam::DVec3::new(p[0], p[1], p[2]))
                .collect(),
            triangles: gl
                .tri_verts
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
        }
    }

    /// self ∪ other.
    pub(crate) fn union(&self, other: &Self) -> Result<Self, SolidError> {
        let m = self.0.union(&other.0);
        status(&m, "union")?;
        Ok(Self(m))
    }

    /// self − other.
    pub(crate) fn difference(&self, other: &Self) -> Result<Self, SolidError> {
        let m = self.0.difference(&other.0);
        status(&m, "difference")?;
        Ok(Self(m))
    }

    /// This solid with edges shorter than `tolerance` mm collapsed and faces within it of
    /// coplanar merged, so no feature is finer than what a file's f32 coordinates hold.
    pub(crate) fn simplify(&self, tolerance: f64) -> Result<Self, SolidError> {
        let m = self.0.simplify(tolerance);
        status(&m, "simplify")?;
        Ok(Self(m))
    }

    /// The union of all `parts`: those whose bounding boxes meet no other's in a set are
    /// put together without a boolean (a milgrain's beads, each apart from the next, are
    /// one solid of many pieces), then the sets are unioned by a balanced binary tree:
    /// each level halves the count, so every boolean works on operands of similar size.
    pub(crate) fn union_all(parts: Vec<Self>) -> Result<Option<Self>, SolidError> {
        let mut parts = Self::apart(parts);
        while parts.len() > 1 {
            let mut next = Vec::with_capacity(parts.len().div_ceil(2));
            let mut it = parts.into_iter();
            while let Some(a) = it.next() {
                match it.next() {
                    Some(b) => next.push(a.union(&b)?),
                    None => next.push(a),
                }
            }
            parts = next;
        }
        Ok(parts.pop())
    }
}

impl Kernel {
    /// `parts` gathered greedily into sets whose members' bounding boxes meet no other's
    /// in the set, each set composed into one solid (no boolean: they do not touch), in
    /// chunks of at most [`APART_CHUNK`] parts so the comparisons stay few.
    fn apart(parts: Vec<Self>) -> Vec<Self> {
        if parts.len() < 3 {
            return parts;
        }
        let mut out = Vec::new();
        let mut parts = parts.into_iter().peekable();
        while parts.peek().is_some() {
            let chunk: Vec<Self> = parts.by_ref().take(APART_CHUNK).collect();
            let boxes: Vec<_> = chunk.iter().map(|p| p.0.bounding_box()).collect();
            let mut sets: Vec<Vec<usize>> = Vec::new();
            for i in 0..chunk.len() {
                let free = sets
                    .iter_mut()
                    .find(|set| set.iter().all(|&j| !boxes[i].does_overlap_box(&boxes[j])));
                match free {
                    Some(set) => set.push(i),
                    None => sets.push(vec![i]),
                }
            }
            let mut chunk: Vec<Option<Self>> = chunk.into_iter().map(Some).collect();
            for set in sets {
                let mut members: Vec<Self> = set.iter().filter_map(|&i| chunk[i].take()).collect();
                if members.len() == 1 {
                    out.extend(members.pop());
                } else {
                    let inner: Vec<Manifold> = members.into_iter().map(|k| k.0).collect();
                    out.push(Self(Manifold::compose(&inner)));
                }
            }
        }
        out
    }
}

/// How many parts [`Kernel::apart`] compares with each other at once.
const APART_CHUNK: usize = 1000;

fn status(m: &Manifold, what: &str) -> Result<(), SolidError> {
    match m.status() {
        ManifoldError::NoError => Ok(()),
        e => Err(SolidError::Kernel {
            what: what.to_string(),
            status: format!("{e:?}"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::cuboid;
    use glam::DVec3;

    #[test]
    fn union_and_difference_of_boxes_have_exact_volumes() {
        let a = Kernel::import(&cuboid(DVec3::ZERO, DVec3::splat(2.0)), "a").unwrap();
        let b = Kernel::import(&cuboid(DVec3::ONE, DVec3::splat(3.0)), "b").unwrap();
        let u = a.union(&b).unwrap().mesh();
        assert!((u.volume() - 15.0).abs() < 1e-9, "{}", u.volume());
        let d = a.difference(&b).unwrap().mesh();
        assert!((d.volume() - 7.0).abs() < 1e-9, "{}", d.volume());
        let tree = Kernel::union_all(
            (0..5)
                .map(|i| {
                    let lo = DVec3::new(i as f64 * 1.5, 0.0, 0.0);
                    Kernel::import(&cuboid(lo, lo + DVec3::splat(2.0)), "part").unwrap()
                })
                .collect(),
        )
        .unwrap()
        .unwrap()
        .mesh();
        // Five 2³ boxes overlapping by 0.5 × 2 × 2 four times.
        assert!(
            (tree.volume() - (40.0 - 8.0)).abs() < 1e-9,
            "{}",
            tree.volume()
        );
    }

    #[test]
    fn an_open_mesh_is_refused_by_the_kernel() {
        let mut m = cuboid(DVec3::ZERO, DVec3::ONE);
        m.triangles.pop();
        assert!(Kernel::import(&m, "open box").is_err());
    }
}
