//! Bubble packing (the paper's §2.2; Shimada & Gossard 1995, Shimada–Yamada–Itoh 2000, Kim
//! et al. 2003): bubbles sized by a size field are packed on a domain's vertices, then
//! relaxed along its boundary curves, then over its face, until the inter-bubble forces
//! balance; their centres, joined by a Delaunay triangulation, make a near-hexagonal mesh,
//! and motifs placed at them sit in a close, even packing.
//!
//! Uses [`crate::surface`] for parametric faces and `spade` for the triangulation.

use std::time::Instant;

use glam::DVec3;
use rayon::prelude::*;

pub mod domain;
pub mod field;
pub mod mesh;
pub mod piece;
mod relax;
mod start;

use relax::{control, relax, Grid};
use start::{quadtree_start, random_start};

pub use domain::{reference_domain, Domain, Face, REFERENCE_DOMAINS};
pub use field::SizeField;
pub use mesh::{Metrics, Triangulation};

/// The most bubbles one packing may hold.
pub const MAX_BUBBLES: usize = 2_000_000;

/// Which entity a bubble lives on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Entity {
    /// A domain vertex (fixed).
    Vertex(usize),
    /// A boundary curve, at a parameter.
    Edge(usize),
    /// The face.
    Face,
}

/// One bubble.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bubble {
    /// Its entity.
    pub entity: Entity,
    /// Its state on the face (boundary bubbles too: edges are drawn on the face).
    pub state: DVec3,
    /// Its centre, mm.
    pub point: DVec3,
    /// Its diameter (the spacing it wants to its neighbours), mm.
    pub diameter: f64,
}

/// How the face's bubbles start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// A quadtree over the face's chart, refined until its cells match the size field,
    /// each leaf filled from a hexagonal lattice of its spacing.
    Quadtree,
    /// Uniformly at random over the face (area-weighted), as many as hexagonal packing
    /// would hold.
    Random,
}

/// What to pack with.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The size field.
    pub field: SizeField,
    /// The seed of every random choice.
    pub seed: u64,
    /// How the face starts.
    pub start: Start,
    /// The most relaxation steps in all.
    pub max_iterations: usize,
    /// Converged when the root-mean-square step is below this fraction of the bubbles'
    /// diameters, and no step ten times it.
    pub tolerance: f64,
}

impl Options {
    /// Uniform spacing `h`, quadtree start, seed 1.
    pub fn uniform(h: f64) -> Self {
        Self {
            field: SizeField::Uniform(h),
            seed: 1,
            start: Start::Quadtree,
            max_iterations: 2000,
            // A typical step of 0.2% of the diameter: the quality measures stop moving
            // well before (at 1e-3 the bench's figures agree within 0.1% after 50-100%
            // more steps).
            tolerance: 2e-3,
        }
    }
}

/// A finished packing.
#[derive(Clone, Debug)]
pub struct Packing {
    /// The bubbles: vertices', then edges', then the face's.
    pub bubbles: Vec<Bubble>,
    /// Relaxation steps taken over the face.
    pub iterations: usize,
    /// Whether the last relaxation met the tolerance before the cap.
    pub converged: bool,
    /// The largest step in the last relaxation step, as a fraction of the diameter.
    pub residual: f64,
    /// Bubbles population control added and removed.
    pub added: usize,
    /// Removed.
    pub removed: usize,
    /// Wall time, ms (packing and triangulation).
    pub wall_ms: f64,
}

/// A tiny deterministic generator (SplitMix64) for seeds and jitter.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// Seeded.
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x9E37_79B9_7F4A_7C15)
    }

    /// A number in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The inter-bubble force of the paper's references at w = d / l0: repulsive when
/// closer than the stable distance l0, weakly attractive out to 1.5 l0, nothing beyond.
pub(crate) fn force(w: f64) -> f64 {
    if w >= 1.5 {
        0.0
    } else {
        1.25 * w * w * w - 2.375 * w * w + 1.125
    }
}

/// Why a packing could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PackError {
    /// The spacing asks for more bubbles than allowed.
    #[error("the spacing would need about {estimate} bubbles, more than {MAX_BUBBLES}; use a larger spacing")]
    TooMany {
        /// The estimate.
        estimate: usize,
    },
    /// A spacing that is not a positive number.
    #[error("spacing {0} mm: must be a positive number")]
    Spacing(f64),
}

/// The expected number of face bubbles at uniform spacing `h`: the area over a
/// hexagonal cell's, √3/2·h².
pub fn expected_count(area: f64, h: f64) -> f64 {
    area / (0.5 * 3f64.sqrt() * h * h)
}

/// Packs bubbles on `domain`.
pub fn pack(domain: &Domain, options: &Options) -> Result<Packing, PackError> {
    let t0 = Instant::now();
    let hmin = options.field.min_spacing();
    if !(hmin > 0.0 && hmin.is_finite() && options.field.max_spacing().is_finite()) {
        return Err(PackError::Spacing(hmin));
    }
    let estimate = expected_count(domain.area, hmin);
    if estimate.is_nan() || estimate > MAX_BUBBLES as f64 {
        return Err(PackError::TooMany {
            estimate: estimate.min(1e18) as usize,
        });
    }
    let face = domain.face.as_ref();
    let field = options.field.prepare(face);
    // A uniform field needs no point or chart position (the sphere's chart costs an atan2).
    let uniform = match options.field {
        SizeField::Uniform(h) => Some(h),
        _ => None,
    };
    let size_on_face = |s: DVec3| match uniform {
        Some(h) => h,
        None => field.at(face.point(s), face.to_chart(s)),
    };
    let mut rng = Rng::new(options.seed);
    let mut bubbles = on_vertices_and_edges(domain, &size_on_face);
    let fixed = bubbles.len();
    // The face: initial placement.
    let starts = match options.start {
        Start::Quadtree => quadtree_start(face, &size_on_face),
        Start::Random => random_start(face, &size_on_face, domain.area, &mut rng),
    };
    for s in starts {
        let p = face.point(s);
        bubbles.push(Bubble {
            entity: Entity::Face,
            state: s,
            point: p,
            diameter: size_on_face(s),
        });
    }
    let mut bubbles = thinned(&bubbles, fixed);
    let mut packing = Packing {
        bubbles: Vec::new(),
        iterations: 0,
        converged: false,
        residual: f64::INFINITY,
        added: 0,
        removed: 0,
        wall_ms: 0.0,
    };
    // Relax, then control the population, until it settles.
    // The first relaxation may take three quarters of the steps; each after a change of
    // population a share of what is left, so every change is relaxed.
    const ROUNDS: usize = 6;
    for round in 0..ROUNDS {
        let left = options.max_iterations.saturating_sub(packing.iterations);
        let budget = if round == 0 {
            left * 3 / 4
        } else {
            left / (ROUNDS - round)
        };
        if budget == 0 {
            break;
        }
        let (steps, converged, residual) = relax(
            face,
            &mut bubbles,
            fixed,
            &size_on_face,
            budget,
            options.tolerance,
        );
        packing.iterations += steps;
        packing.converged = converged;
        packing.residual = residual;
        if round == ROUNDS - 1 {
            break;
        }
        let tri = mesh::triangulate(domain, &bubbles);
        let (added, removed) = control(face, &mut bubbles, fixed, &tri, &size_on_face);
        packing.added += added;
        packing.removed += removed;
        if added + removed == 0 {
            break;
        }
    }
    packing.bubbles = bubbles;
    packing.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
    Ok(packing)
}

/// The bubbles fixed on `domain`'s vertices and spaced along its edges (evenly in
/// ∫ ds / h, what relaxing along an edge with these forces converges to; the ends are
/// the vertices), sized by `size_on_face`.
fn on_vertices_and_edges(
    domain: &Domain,
    size_on_face: &(dyn Fn(DVec3) -> f64 + Sync),
) -> Vec<Bubble> {
    let face = domain.face.as_ref();
    let mut bubbles: Vec<Bubble> = domain
        .vertices
        .iter()
        .enumerate()
        .map(|(i, &s)| Bubble {
            entity: Entity::Vertex(i),
            state: s,
            point: face.point(s),
            diameter: size_on_face(s),
        })
        .collect();
    // Curves: bubbles spaced evenly in ∫ ds / h, which is what relaxing along the curve
    // with these forces converges to; the ends are the vertices.
    for (e, edge) in domain.edges.iter().enumerate() {
        let n = 2000;
        // The curve's points and the spacing between each two (in parallel: each a
        // point of the face).
        let pts: Vec<DVec3> = (0..=n)
            .into_par_iter()
            .map(|k| face.point((edge.at)(k as f64 / n as f64)))
            .collect();
        let sizes: Vec<f64> = (0..n)
            .into_par_iter()
            .map(|k| size_on_face((edge.at)((k as f64 + 0.5) / n as f64)))
            .collect();
        let mut cum = vec![0.0];
        for k in 0..n {
            cum.push(cum[k] + pts[k].distance(pts[k + 1]) / sizes[k]);
        }
        let total = cum[n];
        let count = total.round().max(1.0) as usize;
        let (first, last) = if edge.closed { (0, count) } else { (1, count) };
        for k in first..last {
            let target = total * k as f64 / count as f64;
            let j = cum.partition_point(|&c| c < target).clamp(1, n);
            let f = (target - cum[j - 1]) / (cum[j] - cum[j - 1]).max(1e-300);
            let t = (j as f64 - 1.0 + f) / n as f64;
            let st = (edge.at)(t);
            bubbles.push(Bubble {
                entity: Entity::Edge(e),
                state: st,
                point: face.point(st),
                diameter: size_on_face(st),
            });
        }
    }
    bubbles
}

/// `bubbles` less the face bubbles (after the first `fixed`) closer than 0.6 of the
/// stable distance to a fixed one, or to a face bubble kept before them (where two
/// leaves' lattices meet).
fn thinned(bubbles: &[Bubble], fixed: usize) -> Vec<Bubble> {
    // Face bubbles closer than 0.6 of the stable distance to a fixed one, or to a face
    // bubble kept before them (where two leaves' lattices meet), go.
    let points: Vec<DVec3> = bubbles.iter().map(|b| b.point).collect();
    let dmax = bubbles.iter().map(|b| b.diameter).fold(1e-12, f64::max);
    let grid = Grid::new(&points, dmax);
    let mut kept = vec![false; bubbles.len()];
    kept[..fixed].iter_mut().for_each(|k| *k = true);
    for i in fixed..bubbles.len() {
        let b = bubbles[i];
        let mut crowded = false;
        grid.near(b.point, dmax, |j| {
            let o = bubbles[j];
            crowded |= kept[j] && o.point.distance(b.point) < 0.6 * 0.5 * (b.diameter + o.diameter);
        });
        kept[i] = !crowded;
    }
    let keep: Vec<Bubble> = bubbles
        .iter()
        .zip(&kept)
        .filter_map(|(b, k)| k.then_some(*b))
        .collect();
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packed(name: &str, h: f64, start: Start) -> (Domain, Packing, Triangulation) {
        let d = reference_domain(name).unwrap();
        let o = Options {
            start,
            ..Options::uniform(h)
        };
        let p = pack(&d, &o).unwrap();
        let t = mesh::triangulate(&d, &p.bubbles);
        (d, p, t)
    }

    /// Every edge in one or two triangles (two unless on the boundary), each direction
    /// once, and the Euler characteristic of the surface: an oriented surface of the
    /// right topology.
    fn assert_surface(name: &str, p: &Packing, t: &Triangulation, euler: i64) {
        let mut uses: crate::hash::HashMap<(u32, u32), i32> = Default::default();
        for tr in &t.triangles {
            for (a, b) in [(tr[0], tr[1]), (tr[1], tr[2]), (tr[2], tr[0])] {
                *uses.entry((a, b)).or_default() += 1;
            }
        }
        assert!(
            uses.values().all(|&n| n == 1),
            "{name}: an edge used twice the same way"
        );
        for &(a, b) in uses.keys() {
            if !uses.contains_key(&(b, a)) {
                assert!(
                    t.boundary[a as usize] && t.boundary[b as usize],
                    "{name}: an open interior edge"
                );
            }
        }
        let (v, e, f) = (
            p.bubbles.len() as i64,
            t.edges().len() as i64,
            t.triangles.len() as i64,
        );
        assert_eq!(v - e + f, euler, "{name}: Euler characteristic");
    }

    /// How far a point is from the test surface it should lie on.
    fn off_surface(name: &str, p: DVec3) -> f64 {
        match name {
            "disk" | "square" => p.z.abs(),
            "cylinder" => (p.truncate().length() - 0.5).abs(),
            "sphere" => (p.length() - 1.0).abs(),
            "torus" => ((p.truncate().length() - 1.0).hypot(p.z) - 0.3).abs(),
            _ => f64::NAN,
        }
    }

    #[test]
    fn bubbles_stay_on_their_entity_inside_the_domain_and_apart() {
        for (name, h) in [
            ("disk", 0.06),
            ("square", 0.04),
            ("cylinder", 0.08),
            ("sphere", 0.12),
            ("torus", 0.07),
        ] {
            let (d, p, _) = packed(name, h, Start::Quadtree);
            for b in &p.bubbles {
                assert!(
                    off_surface(name, b.point) < 1e-9,
                    "{name}: {:?} off the surface",
                    b.point
                );
                assert!(b.point.distance(d.face.point(b.state)) < 1e-12);
                match (name, b.entity) {
                    ("disk", Entity::Face) => assert!(b.point.length() <= 1.0 + 1e-9),
                    ("disk", Entity::Edge(_)) => assert!((b.point.length() - 1.0).abs() < 1e-9),
                    ("square", Entity::Face) => {
                        assert!(
                            b.point.x >= 0.0
                                && b.point.x <= 1.0
                                && b.point.y >= 0.0
                                && b.point.y <= 1.0
                        )
                    }
                    ("square", _) => {
                        let q = b.point.truncate();
                        let edge = q.x.min(q.y).min(1.0 - q.x).min(1.0 - q.y);
                        assert!(edge.abs() < 1e-9, "{q} not on the square's boundary");
                    }
                    ("cylinder", Entity::Face) => assert!(b.point.z >= 0.0 && b.point.z <= 2.0),
                    ("cylinder", _) => {
                        assert!(b.point.z.abs() < 1e-12 || (b.point.z - 2.0).abs() < 1e-12)
                    }
                    _ => assert_eq!(b.entity, Entity::Face),
                }
            }
            // No two centres closer than half their stable distance.
            let pts: Vec<DVec3> = p.bubbles.iter().map(|b| b.point).collect();
            let grid = Grid::new(&pts, h);
            for (i, b) in p.bubbles.iter().enumerate() {
                grid.near(b.point, h, |j| {
                    if j != i {
                        let l0 = 0.5 * (b.diameter + p.bubbles[j].diameter);
                        let dist = b.point.distance(p.bubbles[j].point);
                        assert!(
                            dist >= 0.5 * l0,
                            "{name}: {i} and {j} {dist} apart, l0 {l0}"
                        );
                    }
                });
            }
        }
    }

    #[test]
    fn counts_match_hexagonal_packing_of_the_area() {
        for (name, h) in [
            ("disk", 0.04),
            ("square", 0.03),
            ("cylinder", 0.05),
            ("sphere", 0.08),
            ("torus", 0.05),
        ] {
            let (d, p, _) = packed(name, h, Start::Quadtree);
            let expect = expected_count(d.area, h);
            let got = p.bubbles.len() as f64;
            assert!(
                (got - expect).abs() < 0.05 * expect,
                "{name}: {got} bubbles, expected {expect:.0}"
            );
        }
    }

    #[test]
    fn the_triangulation_is_a_surface_of_the_right_topology_and_near_hexagonal() {
        for (name, h, euler, v6) in [
            ("disk", 0.04, 1, 94.0),
            ("square", 0.03, 1, 94.0),
            ("cylinder", 0.05, 0, 97.0),
            ("sphere", 0.08, 2, 88.0),
            ("torus", 0.05, 0, 90.0),
        ] {
            let (_, p, t) = packed(name, h, Start::Quadtree);
            assert_surface(name, &p, &t, euler);
            let m = t.metrics();
            assert!(
                m.valence6_percent >= v6,
                "{name}: {:.1}% valence 6",
                m.valence6_percent
            );
            assert!(
                m.min_angle_deg >= 25.0,
                "{name}: min angle {:.1}°",
                m.min_angle_deg
            );
            assert!(
                (m.edge_over_h_mean - 1.0).abs() < 0.03,
                "{name}: edge/h {}",
                m.edge_over_h_mean
            );
        }
    }

    #[test]
    fn seams_close_at_every_spacing() {
        // A regular packing across a seam is full of cocircular quads (the cylinder at
        // 0.05 once left a hole and an overlap there): a sweep of spacings on the
        // periodic surfaces.
        for k in 0..8 {
            let h = 0.045 + 0.0025 * k as f64;
            for (name, euler) in [("cylinder", 0), ("torus", 0)] {
                let (_, p, t) = packed(name, h, Start::Quadtree);
                assert_surface(&format!("{name} at {h}"), &p, &t, euler);
            }
        }
    }

    #[test]
    fn a_random_start_settles_near_hexagonal_and_a_graded_field_keeps_its_spacing() {
        let (_, _, t) = packed("disk", 0.04, Start::Random);
        let m = t.metrics();
        assert!(
            m.valence6_percent >= 82.0,
            "random start: {:.1}%",
            m.valence6_percent
        );
        let d = reference_domain("disk").unwrap();
        let o = Options {
            field: SizeField::graded_across_x(0.1),
            ..Options::uniform(0.1)
        };
        let p = pack(&d, &o).unwrap();
        let m = mesh::triangulate(&d, &p.bubbles).metrics();
        assert!(
            (m.edge_over_h_mean - 1.0).abs() < 0.05 && m.edge_over_h_cv < 0.08,
            "{m:?}"
        );
        assert!(
            m.valence6_percent >= 80.0,
            "graded: {:.1}%",
            m.valence6_percent
        );
        // Small bubbles near x = 0, large near the rim at x = ±1.
        let near: Vec<f64> = p
            .bubbles
            .iter()
            .filter(|b| b.point.x.abs() < 0.05)
            .map(|b| b.diameter)
            .collect();
        let far: Vec<f64> = p
            .bubbles
            .iter()
            .filter(|b| b.point.x.abs() > 0.9)
            .map(|b| b.diameter)
            .collect();
        assert!(near.iter().all(|&x| x < 0.03) && far.iter().all(|&x| x > 0.1));
    }

    #[test]
    fn too_many_bubbles_or_a_bad_spacing_are_refused() {
        let d = reference_domain("disk").unwrap();
        assert!(matches!(
            pack(&d, &Options::uniform(1e-5)),
            Err(PackError::TooMany { .. })
        ));
        assert!(matches!(
            pack(&d, &Options::uniform(-1.0)),
            Err(PackError::Spacing(_))
        ));
        assert!(matches!(
            pack(&d, &Options::uniform(f64::NAN)),
            Err(PackError::Spacing(_))
        ));
    }
}
