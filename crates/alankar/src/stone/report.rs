//! What a report says of a piece's stones: each stone (cut, size, material, carats,
//! where it stands, its setting), the totals by material and in all, the piece's weight
//! with them, and the smallest gap between two stones.

use glam::DVec3;

use super::{carats, SetStone, CARAT_G};
use crate::mesh::Mesh;

/// One stone, as the report lists it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StoneEntry {
    /// Its number on the setter's map, from 1.
    pub number: usize,
    /// The pattern that set it.
    pub pattern: usize,
    /// Its cut.
    pub cut: &'static str,
    /// The unit whose outline a flat stone is cut to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outline: Option<String>,
    /// Its material's key, or `"own density"`.
    pub material: &'static str,
    /// Its density, g/cm³.
    pub density: f64,
    /// Its girdle's width and length, mm.
    pub size_mm: [f64; 2],
    /// Table to culet, mm.
    pub depth_mm: f64,
    /// Its volume, mm³ (measured on its body).
    pub volume_mm3: f64,
    /// Its weight, carats.
    pub carats: f64,
    /// Its girdle's middle, mm.
    pub centre_mm: [f64; 3],
    /// How it is set.
    pub setting: &'static str,
    /// The least gap between it and the metal, mm (none where no metal comes within
    /// [`METAL_NEAR_MM`] of it).
    pub metal_gap_mm: Option<f64>,
}

/// How far round a stone the metal is searched for its gap to it, mm.
pub const METAL_NEAR_MM: f64 = 2.0;

/// The stones of one material.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MaterialTotal {
    /// The material's key.
    pub material: &'static str,
    /// How many.
    pub count: usize,
    /// Their weight, carats.
    pub carats: f64,
}

/// A piece's stones.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StonesReport {
    /// Every stone.
    pub stones: Vec<StoneEntry>,
    /// Totals by material.
    pub by_material: Vec<MaterialTotal>,
    /// Stones in all.
    pub count: usize,
    /// Their weight, carats.
    pub carats: f64,
    /// Their weight, g.
    pub weight_g: f64,
    /// The metal's weight and the stones', g.
    pub with_stones_g: f64,
    /// The smallest gap between two stones, mm (none for one stone), and which two.
    pub min_gap_mm: Option<f64>,
    /// The two stones (their numbers) that gap lies between.
    pub min_gap_between: Option<[usize; 2]>,
    /// The smallest gap between a stone and the metal, mm.
    pub min_metal_gap_mm: Option<f64>,
    /// The stone (its number) that gap is of.
    pub min_metal_gap_stone: Option<usize>,
}

/// The report on `stones` in a piece of `metal_g` of metal, `metal` its mesh, its file
/// scaled by `shrinkage` (the stones are weighed and measured at their true size).
pub fn report(stones: &[SetStone], metal: &Mesh, metal_g: f64, shrinkage: f64) -> StonesReport {
    use rayon::prelude::*;
    let tree = MetalTree::of(metal);
    let metal_gaps: Vec<Option<f64>> = stones
        .par_iter()
        .map(|s| tree.gap(&s.mesh).map(|g| g / shrinkage))
        .collect();
    let entries: Vec<StoneEntry> = stones
        .iter()
        .zip(&metal_gaps)
        .enumerate()
        .map(|(k, (s, &metal_gap_mm))| {
            let st = &s.set.stone;
            let volume = s.mesh.volume() / shrinkage.powi(3);
            StoneEntry {
                number: k + 1,
                pattern: s.pattern,
                cut: st.cut.name,
                outline: st.outline.as_ref().map(|(name, _)| name.clone()),
                material: st.material.map_or("own density", |m| m.key),
                density: st.density,
                size_mm: [st.width_mm * s.scale, st.length_mm * s.scale],
                depth_mm: st.depth_mm() * s.scale,
                volume_mm3: volume,
                carats: carats(volume, st.density),
                centre_mm: s.centre.to_array(),
                setting: s.set.setting.kind.name(),
                metal_gap_mm,
            }
        })
        .collect();
    let mut by_material: Vec<MaterialTotal> = Vec::new();
    for e in &entries {
        match by_material.iter_mut().find(|t| t.material == e.material) {
            Some(t) => {
                t.count += 1;
                t.carats += e.carats;
            }
            None => by_material.push(MaterialTotal {
                material: e.material,
                count: 1,
                carats: e.carats,
            }),
        }
    }
    let total: f64 = entries.iter().map(|e| e.carats).sum();
    let (min_gap_mm, min_gap_between) = match closest_pair(stones) {
        Some((gap, a, b)) => (Some(gap / shrinkage), Some([a + 1, b + 1])),
        None => (None, None),
    };
    let nearest_metal = entries
        .iter()
        .filter_map(|e| e.metal_gap_mm.map(|g| (g, e.number)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    StonesReport {
        count: entries.len(),
        stones: entries,
        by_material,
        carats: total,
        weight_g: total * CARAT_G,
        with_stones_g: metal_g + total * CARAT_G,
        min_gap_mm,
        min_gap_between,
        min_metal_gap_mm: nearest_metal.map(|m| m.0),
        min_metal_gap_stone: nearest_metal.map(|m| m.1),
    }
}

/// The two stones closest together: their gap, mm, and their indices.
fn closest_pair(stones: &[SetStone]) -> Option<(f64, usize, usize)> {
    let spheres: Vec<(DVec3, f64)> = stones.iter().map(|s| bounding_sphere(&s.mesh)).collect();
    let mut best: Option<(f64, usize, usize)> = None;
    // Pairs by the gap between their bounding spheres, nearest first: a pair whose
    // spheres stand further apart than the best gap found cannot beat it.
    let mut pairs: Vec<(f64, usize, usize)> = (0..stones.len())
        .flat_map(|i| (i + 1..stones.len()).map(move |j| (i, j)))
        .map(|(i, j)| {
            let ((a, ra), (b, rb)) = (spheres[i], spheres[j]);
            (a.distance(b) - ra - rb, i, j)
        })
        .collect();
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    for (apart, i, j) in pairs {
        if best.is_some_and(|(g, _, _)| apart > g) {
            break;
        }
        let g = gap(&stones[i].mesh, &stones[j].mesh);
        if best.is_none_or(|(b, _, _)| g < b) {
            best = Some((g, i, j));
        }
    }
    best
}

/// A sphere holding every vertex of `m`: about its box's centre.
fn bounding_sphere(m: &Mesh) -> (DVec3, f64) {
    let (lo, hi) = m.bounds().unwrap_or_default();
    let c = 0.5 * (lo + hi);
    let r = m.vertices.iter().map(|v| v.distance(c)).fold(0.0, f64::max);
    (c, r)
}

/// The gap between two closed bodies apart, mm: the least distance from a vertex of
/// either to a triangle of the other (edge against edge is left out: between stones, whose
/// girdles are faceted finely, it lies within the tolerance of this).
pub fn gap(a: &Mesh, b: &Mesh) -> f64 {
    let (Some(ab), Some(bb)) = (a.bounds(), b.bounds()) else {
        return f64::INFINITY;
    };
    let best = one_way(&a.vertices, ab, &corners(b), f64::INFINITY);
    one_way(&b.vertices, bb, &corners(a), best)
}

/// The gap between `stone` and the metal round it, mm: as [`gap`], over the metal within
/// [`METAL_NEAR_MM`] of the stone's box; none where none is.
pub fn metal_gap(stone: &Mesh, metal: &Mesh) -> Option<f64> {
    MetalTree::of(metal).gap(stone)
}

/// A piece's metal with its triangles in a bounding-volume hierarchy, for the gap to each
/// of many stones ([`metal_gap`]) without a pass over all of them for each.
struct MetalTree<'a> {
    metal: &'a Mesh,
    tree: crate::check::bvh::Bvh,
}

impl<'a> MetalTree<'a> {
    fn of(metal: &'a Mesh) -> Self {
        let boxes = crate::check::clash::triangle_boxes(metal);
        MetalTree {
            metal,
            tree: crate::check::bvh::Bvh::new(&boxes),
        }
    }

    /// [`metal_gap`] of `stone`.
    fn gap(&self, stone: &Mesh) -> Option<f64> {
        let metal = self.metal;
        let (lo, hi) = stone.bounds()?;
        // Each of the stone's vertices to its nearest triangle of the metal (none beyond
        // METAL_NEAR_MM of the stone's box is nearer than that).
        let to = |v: DVec3| {
            move |t: u32| {
                let [a, b, c] = metal.triangles[t as usize].map(|i| metal.vertices[i as usize]);
                point_triangle(v, a, b, c)
            }
        };
        let reach = METAL_NEAR_MM * (1.0 + 1e-9);
        let best = stone
            .vertices
            .iter()
            .fold(reach, |best, &v| self.tree.nearest(v, best, &to(v)));
        // Then the metal's vertices to the stone's triangles: only those within the best
        // yet of the stone's box can come nearer.
        let within = (lo - best, hi + best);
        let mut found = Vec::new();
        self.tree.overlapping(&within, &mut |t| found.push(t));
        let mut points: Vec<u32> = found
            .iter()
            .flat_map(|&t| metal.triangles[t as usize])
            .filter(|&i| box_distance(metal.vertices[i as usize], (lo, hi)) < best)
            .collect();
        points.sort_unstable();
        points.dedup();
        let points: Vec<DVec3> = points.iter().map(|&i| metal.vertices[i as usize]).collect();
        let pb = points
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| {
                (l.min(*p), h.max(*p))
            });
        let best = match points.is_empty() {
            true => best,
            false => one_way(&points, pb, &corners(stone), best),
        };
        (best <= METAL_NEAR_MM).then_some(best)
    }
}

/// The box round a triangle's corners.
fn corner_box(c: &[DVec3; 3]) -> (DVec3, DVec3) {
    (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]))
}

/// The corners of each triangle of `m`.
fn corners(m: &Mesh) -> Vec<[DVec3; 3]> {
    m.triangles
        .iter()
        .map(|t| t.map(|i| m.vertices[i as usize]))
        .collect()
}

/// The least of `best` and the distances from one of the `points` (within the box `pb`)
/// to one of the `triangles`. The points are met nearest the triangles' box first and the
/// triangles nearest the points' box first: a point no nearer the triangles' box than the
/// best yet, or a triangle whose box is no nearer the point, cannot improve on it, so
/// most pairs are never measured.
fn one_way(points: &[DVec3], pb: (DVec3, DVec3), triangles: &[[DVec3; 3]], mut best: f64) -> f64 {
    let mut tris: Vec<(f64, (DVec3, DVec3), [DVec3; 3])> = triangles
        .iter()
        .map(|&c| {
            let tb = corner_box(&c);
            (boxes_distance(pb, tb), tb, c)
        })
        .collect();
    tris.sort_by(|x, y| x.0.total_cmp(&y.0));
    let Some(qb) = tris
        .iter()
        .map(|t| t.1)
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    else {
        return best;
    };
    let mut near: Vec<(f64, DVec3)> = points.iter().map(|&v| (box_distance(v, qb), v)).collect();
    near.sort_by(|x, y| x.0.total_cmp(&y.0));
    for &(d, v) in &near {
        if d >= best {
            break;
        }
        for &(apart, tb, [x, y, z]) in &tris {
            if apart >= best {
                break;
            }
            if box_distance(v, tb) < best {
                best = best.min(point_triangle(v, x, y, z));
            }
        }
    }
    best
}

/// The distance from `p` to the box `b` (nought inside it).
fn box_distance(p: DVec3, b: (DVec3, DVec3)) -> f64 {
    (b.0 - p).max(p - b.1).max(DVec3::ZERO).length()
}

/// The distance between two boxes (nought where they overlap).
fn boxes_distance(a: (DVec3, DVec3), b: (DVec3, DVec3)) -> f64 {
    (b.0 - a.1).max(a.0 - b.1).max(DVec3::ZERO).length()
}

/// The distance from `p` to the triangle (a, b, c).
pub(crate) fn point_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac) = (b - a, c - a);
    let n = ab.cross(ac);
    let nn = n.length_squared();
    if nn > 0.0 {
        // The foot of the perpendicular, if it lies inside (its barycentric weights all
        // non-negative).
        let foot = p - n * ((p - a).dot(n) / nn);
        let inside = [(a, b), (b, c), (c, a)]
            .iter()
            .all(|&(u, v)| (v - u).cross(foot - u).dot(n) >= 0.0);
        if inside {
            return p.distance(foot);
        }
    }
    // Else the nearest point is on an edge.
    [(a, b), (b, c), (c, a)]
        .iter()
        .map(|&(u, v)| {
            let d = v - u;
            let t = if d.length_squared() > 0.0 {
                ((p - u).dot(d) / d.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(u + d * t)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_s_distance_to_a_triangle_is_to_its_face_edge_or_corner() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        assert!((point_triangle(DVec3::new(0.2, 0.2, 0.5), a, b, c) - 0.5).abs() < 1e-12);
        assert!((point_triangle(DVec3::new(0.5, -1.0, 0.0), a, b, c) - 1.0).abs() < 1e-12);
        assert!((point_triangle(DVec3::new(2.0, 0.0, 0.0), a, b, c) - 1.0).abs() < 1e-12);
        let far = DVec3::new(1.0, 1.0, 0.0);
        assert!((point_triangle(far, a, b, c) - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_gap_between_stones_is_every_vertex_to_triangle_distance_s_least() {
        use crate::geom::Tolerance;
        let tol = Tolerance::new(0.01).unwrap();
        let round = super::super::Stone::new("round", 3.0, None).unwrap();
        let pear = super::super::Stone::new("pear", 2.5, Some(4.0)).unwrap();
        let a = round.mesh(tol).unwrap();
        let mut b = pear.mesh(tol).unwrap();
        // Beside it, a little over and turned, 0.2 mm or so apart.
        for v in &mut b.vertices {
            *v = DVec3::new(-v.y, v.x, v.z) + DVec3::new(2.95, 0.4, 0.1);
        }
        let every = |p: &Mesh, q: &Mesh| {
            let mut best = f64::INFINITY;
            for t in &q.triangles {
                let [x, y, z] = t.map(|i| q.vertices[i as usize]);
                for v in &p.vertices {
                    best = best.min(point_triangle(*v, x, y, z));
                }
            }
            best
        };
        let brute = every(&a, &b).min(every(&b, &a));
        assert!(brute > 0.01 && brute < 1.0, "{brute}");
        assert_eq!(gap(&a, &b), brute);
    }
}
