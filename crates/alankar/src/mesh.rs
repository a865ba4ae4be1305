//! The triangle mesh every solid is handed around as.

use crate::hash::HashMap;

use glam::DVec3;

/// An indexed triangle mesh in millimetres; triangles counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, mm.
    pub vertices: Vec<DVec3>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// The axis-aligned bounds of `points` as (min, max); `None` for none.
pub(crate) fn bounds_of(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    if points.is_empty() {
        return None;
    }
    Some(points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    ))
}

impl Mesh {
    /// The corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Enclosed volume, mm³ (divergence theorem; positive for an outward-oriented solid).
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.dot(b.cross(c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area, mm².
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// Axis-aligned bounds as (min, max); `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        bounds_of(&self.vertices)
    }

    /// The mesh with its triangles wound so its normals point out (positive volume): for
    /// builders whose winding depends on the way their profile runs.
    pub fn outward(mut self) -> Mesh {
        if self.volume() < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
        self
    }

    /// The generalised winding number of this mesh about `p`: 1 inside a closed outward
    /// solid, 0 outside (each triangle's solid angle, Van Oosterom and Strackee).
    pub(crate) fn winding(&self, p: DVec3) -> f64 {
        let mut sum = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t).map(|v| v - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let num = a.dot(b.cross(c));
            let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            sum += 2.0 * num.atan2(den);
        }
        sum / (4.0 * std::f64::consts::PI)
    }

    /// Appends `other`'s triangles and vertices (a disjoint union when they do not meet).
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// The mesh without the vertices no triangle uses, in first-use order.
    pub fn compacted(self) -> Mesh {
        let mut remap = vec![u32::MAX; self.vertices.len()];
        let mut vertices = Vec::with_capacity(self.vertices.len());
        let triangles = self
            .triangles
            .iter()
            .map(|t| {
                t.map(|i| {
                    if remap[i as usize] == u32::MAX {
                        remap[i as usize] = vertices.len() as u32;
                        vertices.push(self.vertices[i as usize]);
                    }
                    remap[i as usize]
                })
            })
            .collect();
        Mesh {
            vertices,
            triangles,
        }
    }

    /// The mesh as a file holds it: every coordinate rounded to f32, and vertices at the
    /// same rounded position merged (as STL readers do), unused vertices dropped.
    pub fn as_written(&self) -> Mesh {
        let mut index: HashMap<[u32; 3], u32> =
            HashMap::with_capacity_and_hasher(self.vertices.len(), Default::default());
        let mut vertices = Vec::with_capacity(self.vertices.len());
        let mut remap = vec![u32::MAX; self.vertices.len()];
        for t in &self.triangles {
            for &i in t {
                if remap[i as usize] != u32::MAX {
                    continue;
                }
                let p = self.vertices[i as usize];
                let q = [p.x as f32, p.y as f32, p.z as f32];
                let key = q.map(f32::to_bits);
                let next = vertices.len() as u32;
                let id = *index.entry(key).or_insert_with(|| {
                    vertices.push(DVec3::new(q[0] as f64, q[1] as f64, q[2] as f64));
                    next
                });
                remap[i as usize] = id;
            }
        }
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| remap[i as usize]))
            .collect();
        Mesh {
            vertices,
            triangles,
        }
    }
}

/// `meshes` in groups by index: two in one group where their bounding boxes meet, or
/// where each meets one of a chain between them.
pub(crate) fn touching(meshes: &[Mesh]) -> Vec<Vec<usize>> {
    let boxes: Vec<Option<(DVec3, DVec3)>> = meshes.iter().map(|m| m.bounds()).collect();
    let mut root: Vec<usize> = (0..meshes.len()).collect();
    near_pairs(&boxes, 0.0, |i, j| {
        let (a, b) = (find(&mut root, i), find(&mut root, j));
        root[a] = b;
    });
    groups(&mut root)
}

/// Calls `visit(i, j)` for every two of `boxes` (by index; `None` for an empty mesh,
/// never visited) that come within `reach` mm of each other along every axis (0: that
/// overlap or touch). Swept along x: only those whose x-spans come that near are
/// compared.
pub(crate) fn near_pairs(
    boxes: &[Option<(DVec3, DVec3)>],
    reach: f64,
    mut visit: impl FnMut(usize, usize),
) {
    let low_x = |i: usize| boxes[i].map_or(f64::INFINITY, |b| b.0.x);
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| low_x(a).total_cmp(&low_x(b)));
    let r = DVec3::splat(reach);
    for (k, &i) in order.iter().enumerate() {
        let Some((lo, hi)) = boxes[i] else { continue };
        for &j in &order[k + 1..] {
            let Some((lj, hj)) = boxes[j] else { break };
            if lj.x > hi.x + reach {
                break;
            }
            if lo.cmple(hj + r).all() && lj.cmple(hi + r).all() {
                visit(i, j);
            }
        }
    }
}

/// The root of `i` in the union-find forest `root` (each entry its parent, a root its
/// own), the path to it halved on the way.
pub(crate) fn find(root: &mut [usize], mut i: usize) -> usize {
    while root[i] != i {
        root[i] = root[root[i]];
        i = root[i];
    }
    i
}

/// The union-find forest `root`'s sets, each in order, in the order of their first.
pub(crate) fn groups(root: &mut [usize]) -> Vec<Vec<usize>> {
    let mut at: HashMap<usize, usize> = HashMap::default();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in 0..root.len() {
        let r = find(root, i);
        let g = *at.entry(r).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An axis-aligned box from `lo` to `hi`, outward-oriented.
    pub(crate) fn cuboid(lo: DVec3, hi: DVec3) -> Mesh {
        let v = (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles = quads
            .iter()
            .flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]])
            .collect();
        Mesh {
            vertices: v,
            triangles,
        }
    }

    #[test]
    fn cuboid_volume_area_bounds() {
        let m = cuboid(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
        assert!((m.volume() - 6.0).abs() < 1e-12);
        assert!((m.area() - 22.0).abs() < 1e-12);
        assert_eq!(m.bounds(), Some((DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0))));
        let mut two = m.clone();
        two.append(&cuboid(DVec3::splat(5.0), DVec3::splat(6.0)));
        assert!((two.volume() - 7.0).abs() < 1e-12);
        assert_eq!(two.as_written().vertices.len(), 16);
    }
}
