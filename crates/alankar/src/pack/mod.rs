//! Bubble packing (the paper's §2.2; Shimada & Gossard 1995, Shimada–Yamada–Itoh 2000, Kim
//! et al. 2003): bubbles sized by a size field are packed on a domain's vertices, then
//! relaxed along its boundary curves, then over its face, until the inter-bubble forces
//! balance; their centres, joined by a Delaunay triangulation, make a near-hexagonal mesh,
//! and motifs placed at them sit in a close, even packing.
//!
//! Uses [`crate::surface`] for parametric faces and `spade` for the triangulation.

use std::time::Instant;

use glam::{DVec2, DVec3};
use rayon::prelude::*;

pub mod domain;
pub mod field;
pub mod mesh;

pub use domain::{test_domain, Domain, Face, TEST_DOMAINS};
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
    /// Converged when no bubble moves more than this fraction of its diameter in a step.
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
            tolerance: 2e-4,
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
pub fn force(w: f64) -> f64 {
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
    if !(estimate <= MAX_BUBBLES as f64) {
        return Err(PackError::TooMany {
            estimate: estimate.min(1e18) as usize,
        });
    }
    let face = domain.face.as_ref();
    let field = options.field.prepare(face);
    let size_on_face = |s: DVec3| field.at(face.point(s), face.to_chart(s));
    let mut rng = Rng::new(options.seed);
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
        let pts: Vec<DVec3> = (0..=n).map(|k| face.point((edge.at)(k as f64 / n as f64))).collect();
        let mut cum = vec![0.0];
        for k in 0..n {
            let st = (edge.at)((k as f64 + 0.5) / n as f64);
            let h = size_on_face(st);
            cum.push(cum[k] + pts[k].distance(pts[k + 1]) / h);
        }
        let total = cum[n];
        let count = total.round().max(1.0) as usize;
        let (first, last) = if edge.closed {
            (0, count)
        } else {
            (1, count)
        };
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
    // Face bubbles too close to a fixed one go.
    let near_fixed = Neighbours::new(&bubbles[..fixed]);
    let mut keep: Vec<Bubble> = bubbles[..fixed].to_vec();
    for b in &bubbles[fixed..] {
        let crowded = near_fixed
            .within(&bubbles[..fixed], b.point, b.diameter)
            .any(|j| bubbles[j].point.distance(b.point) < 0.6 * 0.5 * (b.diameter + bubbles[j].diameter));
        if !crowded {
            keep.push(*b);
        }
    }
    let mut bubbles = keep;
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
    for round in 0..8 {
        let budget = options.max_iterations.saturating_sub(packing.iterations);
        if budget == 0 {
            break;
        }
        let (steps, converged, residual) =
            relax(face, &mut bubbles, fixed, &size_on_face, budget, options.tolerance);
        packing.iterations += steps;
        packing.converged = converged;
        packing.residual = residual;
        if round == 7 {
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

/// A uniform grid over the bubbles' centres for neighbour queries.
struct Neighbours {
    cell: f64,
    map: std::collections::HashMap<(i64, i64, i64), Vec<u32>>,
}

impl Neighbours {
    fn new(bubbles: &[Bubble]) -> Self {
        let cell = 1.5 * bubbles.iter().map(|b| b.diameter).fold(1e-12, f64::max);
        let mut map: std::collections::HashMap<(i64, i64, i64), Vec<u32>> =
            std::collections::HashMap::with_capacity(bubbles.len());
        for (i, b) in bubbles.iter().enumerate() {
            map.entry(Self::key(b.point, cell)).or_default().push(i as u32);
        }
        Self { cell, map }
    }

    fn key(p: DVec3, cell: f64) -> (i64, i64, i64) {
        let k = (p / cell).floor();
        (k.x as i64, k.y as i64, k.z as i64)
    }

    /// Bubbles whose centres may lie within 1.5 × the larger diameter of `p`.
    fn within<'a>(&'a self, _all: &'a [Bubble], p: DVec3, _d: f64) -> impl Iterator<Item = usize> + 'a {
        let (x, y, z) = Self::key(p, self.cell);
        (-1..=1).flat_map(move |dx| {
            (-1..=1).flat_map(move |dy| {
                (-1..=1).flat_map(move |dz| {
                    self.map
                        .get(&(x + dx, y + dy, z + dz))
                        .into_iter()
                        .flatten()
                        .map(|&j| j as usize)
                })
            })
        })
    }
}

/// Damped relaxation m·x'' + c·x' = Σ f of the face's bubbles (those from `fixed` on);
/// returns the steps taken, whether it converged and the last largest step / diameter.
fn relax(
    face: &dyn Face,
    bubbles: &mut [Bubble],
    fixed: usize,
    size: &(dyn Fn(DVec3) -> f64 + Sync),
    budget: usize,
    tolerance: f64,
) -> (usize, bool, f64) {
    // Unit mass and stiffness; near-critical damping for a bubble among six neighbours.
    let (dt, damping) = (0.3, 1.4);
    let mut velocity = vec![DVec3::ZERO; bubbles.len()];
    let mut residual = f64::INFINITY;
    for step in 0..budget {
        let grid = Neighbours::new(bubbles);
        let all: &[Bubble] = bubbles;
        let forces: Vec<DVec3> = (fixed..all.len())
            .into_par_iter()
            .map(|i| {
                let b = all[i];
                let mut f = DVec3::ZERO;
                for j in grid.within(all, b.point, b.diameter) {
                    if j == i {
                        continue;
                    }
                    let o = all[j];
                    let d = b.point - o.point;
                    let len = d.length();
                    let l0 = 0.5 * (b.diameter + o.diameter);
                    if len < 1.5 * l0 && len > 0.0 {
                        f += force(len / l0) * d / len;
                    }
                }
                // Displacements in proportion to the bubble's own size.
                f * b.diameter
            })
            .collect();
        let moved: Vec<(DVec3, DVec3, f64)> = (fixed..bubbles.len())
            .into_par_iter()
            .map(|i| {
                let v = (velocity[i] + dt * forces[i - fixed]) / (1.0 + dt * damping);
                let dx = dt * v;
                match face.moved(bubbles[i].state, dx) {
                    Some(s) => (s, v, dx.length() / bubbles[i].diameter),
                    None => (bubbles[i].state, DVec3::ZERO, 0.0),
                }
            })
            .collect();
        residual = 0.0;
        for (k, (s, v, r)) in moved.into_iter().enumerate() {
            let i = fixed + k;
            velocity[i] = v;
            bubbles[i].state = s;
            residual = f64::max(residual, r);
        }
        bubbles[fixed..].par_iter_mut().for_each(|b| {
            b.point = face.point(b.state);
            b.diameter = size(b.state);
        });
        if residual < tolerance {
            return (step + 1, true, residual);
        }
    }
    (budget, false, residual)
}

/// Population control on the triangulated packing: a bubble closer than 0.6 of the
/// stable distance to another is removed (the movable one, the more crowded), and one is
/// added at the circumcentre of each triangle wide enough to hold another.
fn control(
    face: &dyn Face,
    bubbles: &mut Vec<Bubble>,
    fixed: usize,
    tri: &Triangulation,
    size: &(dyn Fn(DVec3) -> f64 + Sync),
) -> (usize, usize) {
    let n = bubbles.len();
    let mut remove = vec![false; n];
    let mut crowding = vec![0.0f64; n];
    for &(a, b) in &tri.edges() {
        let (a, b) = (a as usize, b as usize);
        let l0 = 0.5 * (bubbles[a].diameter + bubbles[b].diameter);
        let w = bubbles[a].point.distance(bubbles[b].point) / l0;
        if w < 1.0 {
            crowding[a] += 1.0 - w;
            crowding[b] += 1.0 - w;
        }
    }
    for &(a, b) in &tri.edges() {
        let (a, b) = (a as usize, b as usize);
        let l0 = 0.5 * (bubbles[a].diameter + bubbles[b].diameter);
        if bubbles[a].point.distance(bubbles[b].point) < 0.6 * l0 && !remove[a] && !remove[b] {
            let victim = match (a >= fixed, b >= fixed) {
                (true, true) => {
                    if crowding[a] >= crowding[b] {
                        a
                    } else {
                        b
                    }
                }
                (true, false) => a,
                (false, true) => b,
                (false, false) => continue,
            };
            remove[victim] = true;
        }
    }
    let mut added = Vec::new();
    for t in &tri.triangles {
        if t.iter().any(|&i| remove[i as usize]) {
            continue;
        }
        let [a, b, c] = t.map(|i| bubbles[i as usize].point);
        let h = t.iter().map(|&i| bubbles[i as usize].diameter).sum::<f64>() / 3.0;
        let (centre, radius) = mesh::circumcircle(a, b, c);
        // A gap another bubble fits in: its centre a diameter from all three corners.
        if radius > 0.95 * h {
            let from = t[0] as usize;
            if let Some(s) = face.moved(bubbles[from].state, centre - a) {
                let p = face.point(s);
                if p.distance(centre) < 0.25 * h {
                    added.push(Bubble {
                        entity: Entity::Face,
                        state: s,
                        point: p,
                        diameter: size(s),
                    });
                }
            }
        }
    }
    let removed = remove.iter().filter(|&&r| r).count();
    let mut k = 0;
    bubbles.retain(|_| {
        let keep = !remove[k];
        k += 1;
        keep
    });
    let count = added.len();
    bubbles.extend(added);
    (count, removed)
}

/// The quadtree start: the chart's box split until each cell is about two spacings
/// across on the face, each leaf filled with the points of the hexagonal lattice of its
/// spacing (one lattice per spacing, anchored at the chart's corner, its step along a
/// periodic axis fitted to the period) that fall in it and on the face.
fn quadtree_start(face: &dyn Face, size: &dyn Fn(DVec3) -> f64) -> Vec<DVec3> {
    let (lo, hi) = face.chart_box();
    let (px, py) = face.periods();
    let mut out = Vec::new();
    let mut stack = vec![(lo, hi, 0u32)];
    while let Some((a, b, depth)) = stack.pop() {
        let mid = 0.5 * (a + b);
        let span = b - a;
        // The cell's size on the face, and the spacing wanted there (the smallest at its
        // centre and corners).
        let stretch = face.area_density(mid).sqrt();
        let h = [mid, a, b, DVec2::new(a.x, b.y), DVec2::new(b.x, a.y)]
            .iter()
            .filter_map(|&c| face.from_chart(c))
            .map(size)
            .fold(f64::INFINITY, f64::min);
        if !h.is_finite() && depth > 6 {
            continue;
        }
        let on_face = span.max_element() * stretch;
        if (h.is_finite() && on_face > 2.0 * h || !h.is_finite()) && depth < 20 {
            for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let c0 = a + span * DVec2::new(x, y) * 0.5;
                stack.push((c0, c0 + 0.5 * span, depth + 1));
            }
            continue;
        }
        // Lattice steps in the chart: the spacing over the stretch, fitted to periods.
        let step = h / stretch;
        let fit = |period: Option<f64>, s: f64| match period {
            Some(p) => p / (p / s).round().max(1.0),
            None => s,
        };
        let sx = fit(px, step);
        // Rows: an even count round a periodic axis so the stagger closes up.
        let sy = match py {
            Some(p) => {
                let rows = ((p / (step * 0.5 * 3f64.sqrt())) / 2.0).round().max(1.0) * 2.0;
                p / rows
            }
            None => step * 0.5 * 3f64.sqrt(),
        };
        let (j0, j1) = (((a.y - lo.y) / sy).ceil() as i64, ((b.y - lo.y) / sy).ceil() as i64);
        for j in j0..j1 {
            let y = lo.y + j as f64 * sy;
            let shift = if j.rem_euclid(2) == 1 { 0.5 * sx } else { 0.0 };
            let (i0, i1) = (
                ((a.x - lo.x - shift) / sx).ceil() as i64,
                ((b.x - lo.x - shift) / sx).ceil() as i64,
            );
            for i in i0..i1 {
                let c = DVec2::new(lo.x + shift + i as f64 * sx, y);
                if c.x >= a.x && c.x < b.x && c.y >= a.y && c.y < b.y {
                    if let Some(s) = face.from_chart(c) {
                        out.push(s);
                    }
                }
            }
        }
    }
    out
}

/// The random start: as many points as a hexagonal packing holds, placed uniformly by
/// area (rejection on the chart's area density).
fn random_start(face: &dyn Face, size: &dyn Fn(DVec3) -> f64, area: f64, rng: &mut Rng) -> Vec<DVec3> {
    let (lo, hi) = face.chart_box();
    // The count: ∫ dA / (√3/2 h²), estimated on samples.
    let mut samples = Vec::new();
    let mut max_density: f64 = 0.0;
    let per_chart = |c: DVec2, s: DVec3| face.area_density(c) / size(s).powi(2);
    for _ in 0..4000 {
        let c = lo + (hi - lo) * DVec2::new(rng.next_f64(), rng.next_f64());
        if let Some(s) = face.from_chart(c) {
            let dens = face.area_density(c);
            max_density = max_density.max(per_chart(c, s));
            samples.push((s, dens));
        }
    }
    let mean_inv: f64 = samples
        .iter()
        .map(|(s, d)| d / (0.5 * 3f64.sqrt() * size(*s).powi(2)))
        .sum::<f64>()
        / samples.iter().map(|(_, d)| d).sum::<f64>().max(1e-300);
    let count = (area * mean_inv).round() as usize;
    let mut out = Vec::with_capacity(count);
    let mut tries = 0;
    while out.len() < count && tries < 100 * count + 1000 {
        tries += 1;
        let c = lo + (hi - lo) * DVec2::new(rng.next_f64(), rng.next_f64());
        if let Some(s) = face.from_chart(c) {
            // Area-weighted, and denser where the spacing is smaller.
            let accept = per_chart(c, s) / max_density.max(1e-300);
            if rng.next_f64() < accept {
                out.push(s);
            }
        }
    }
    out
}
