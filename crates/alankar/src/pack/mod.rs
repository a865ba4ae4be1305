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
pub mod piece;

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
fn on_vertices_and_edges(domain: &Domain, size_on_face: &dyn Fn(DVec3) -> f64) -> Vec<Bubble> {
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
        let pts: Vec<DVec3> = (0..=n)
            .map(|k| face.point((edge.at)(k as f64 / n as f64)))
            .collect();
        let mut cum = vec![0.0];
        for k in 0..n {
            let st = (edge.at)((k as f64 + 0.5) / n as f64);
            let h = size_on_face(st);
            cum.push(cum[k] + pts[k].distance(pts[k + 1]) / h);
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

/// A dense grid over points (cells `cell` mm wide) by counting sort, for neighbour
/// candidates.
struct Grid {
    lo: DVec3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(points: &[DVec3], cell: f64) -> Self {
        let (lo, hi) = points
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| {
                (l.min(*p), h.max(*p))
            });
        let lo = if points.is_empty() { DVec3::ZERO } else { lo };
        let span = if points.is_empty() {
            DVec3::ZERO
        } else {
            hi - lo
        };
        let mut cell = cell.max(1e-12);
        // Keep the grid within a few million cells.
        while (span / cell).element_product() > 8e6 {
            cell *= 1.5;
        }
        let dims = [0, 1, 2].map(|k| ((span[k] / cell).floor() as usize + 1).max(1));
        let key = |p: DVec3| {
            let k = ((p - lo) / cell).floor();
            let c = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
            (c(k.z, dims[2]) * dims[1] + c(k.y, dims[1])) * dims[0] + c(k.x, dims[0])
        };
        let n_cells = dims[0] * dims[1] * dims[2];
        let mut start = vec![0u32; n_cells + 1];
        let keys: Vec<usize> = points.iter().map(|p| key(*p)).collect();
        for &k in &keys {
            start[k + 1] += 1;
        }
        for k in 0..n_cells {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; points.len()];
        for (i, &k) in keys.iter().enumerate() {
            items[fill[k] as usize] = i as u32;
            fill[k] += 1;
        }
        Self {
            lo,
            cell,
            dims,
            start,
            items,
        }
    }

    /// Every point in the cells within `radius` of `p`.
    fn near(&self, p: DVec3, radius: f64, mut visit: impl FnMut(usize)) {
        let a = ((p - radius - self.lo) / self.cell).floor();
        let b = ((p + radius - self.lo) / self.cell).floor();
        let clamp = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
        for z in clamp(a.z, self.dims[2])..=clamp(b.z, self.dims[2]) {
            for y in clamp(a.y, self.dims[1])..=clamp(b.y, self.dims[1]) {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let (x0, x1) = (clamp(a.x, self.dims[0]), clamp(b.x, self.dims[0]));
                let (s, e) = (
                    self.start[row + x0] as usize,
                    self.start[row + x1 + 1] as usize,
                );
                for &j in &self.items[s..e] {
                    visit(j as usize);
                }
            }
        }
    }
}

/// For each of the bubbles from `from` on, the bubbles within 1.5 stable distances plus a
/// skin of `skin` × the pair's mean diameter (a skin in proportion, so a graded packing's
/// large bubbles do not force rebuilds at the small ones' pace), as offsets into one flat
/// list. Each pair is found once, by the larger bubble's search (its reach covers every
/// smaller partner), on a grid sized by the small bubbles: a small bubble's search meets
/// few candidates however large the largest, a large one's crosses more cells, mostly
/// empty. Searched in chunks in parallel, then sorted into the lists by counting.
fn neighbour_lists(
    points: &[DVec3],
    diameters: &[f64],
    from: usize,
    skin: f64,
) -> (Vec<u32>, Vec<u32>) {
    let reach = 0.5 * (1.5 + skin);
    let mut sorted = diameters.to_vec();
    let low = if sorted.is_empty() {
        1.0
    } else {
        let k = sorted.len() / 10;
        *sorted.select_nth_unstable_by(k, f64::total_cmp).1
    };
    let grid = Grid::new(points, 2.0 * reach * low);
    let all: Vec<usize> = (0..points.len()).collect();
    let pairs: Vec<Vec<(u32, u32)>> = all
        .par_chunks(512)
        .map(|chunk| {
            let mut out = Vec::with_capacity(chunk.len() * 8);
            for &i in chunk {
                let (p, d) = (points[i], diameters[i]);
                grid.near(p, 2.0 * reach * d, |j| {
                    let smaller = diameters[j] < d || (diameters[j] == d && j < i);
                    let r = reach * (d + diameters[j]);
                    if smaller && (i >= from || j >= from) && p.distance_squared(points[j]) < r * r
                    {
                        out.push((i as u32, j as u32));
                    }
                });
            }
            out
        })
        .collect();
    let moving = points.len() - from;
    let mut offsets = vec![0u32; moving + 1];
    let slot = |i: u32| (i as usize).checked_sub(from);
    for &(i, j) in pairs.iter().flatten() {
        for k in [slot(i), slot(j)].into_iter().flatten() {
            offsets[k + 1] += 1;
        }
    }
    for k in 0..moving {
        offsets[k + 1] += offsets[k];
    }
    let mut fill = offsets.clone();
    let mut flat = vec![0u32; offsets[moving] as usize];
    for &(i, j) in pairs.iter().flatten() {
        for (at, other) in [(slot(i), j), (slot(j), i)] {
            if let Some(k) = at {
                flat[fill[k] as usize] = other;
                fill[k] += 1;
            }
        }
    }
    (offsets, flat)
}

/// Damped relaxation m·x'' + c·x' = Σ f of the face's bubbles (those from `fixed` on);
/// returns the steps taken, whether it converged and the last largest step / diameter.
/// Neighbours come from lists with a skin, rebuilt once any bubble has moved half of it.
/// Positions and sizes are kept in their own arrays, read from one and written to the
/// other each step (every bubble moves by the forces of the same instant).
fn relax(
    face: &dyn Face,
    bubbles: &mut [Bubble],
    fixed: usize,
    size: &(dyn Fn(DVec3) -> f64 + Sync),
    budget: usize,
    tolerance: f64,
) -> (usize, bool, f64) {
    // Unit mass and stiffness; damping a little under critical for a bubble among six
    // neighbours (the long, soft modes a curved face's start leaves settle sooner).
    let (dt, damping) = (0.7, 0.5);
    let n = bubbles.len();
    let moving = n - fixed;
    let mut points: Vec<DVec3> = bubbles.iter().map(|b| b.point).collect();
    let mut diameters: Vec<f64> = bubbles.iter().map(|b| b.diameter).collect();
    let (mut next_points, mut next_diameters) = (points.clone(), diameters.clone());
    let mut states: Vec<DVec3> = bubbles[fixed..].iter().map(|b| b.state).collect();
    let mut velocity = vec![DVec3::ZERO; moving];
    // Pairs listed out to 1.5 + 0.4 stable distances; rebuilt once any bubble has moved
    // half that skin of its own diameter (two such moves close the gap at most to 1.5,
    // where the force is nil).
    let skin = 0.4;
    let mut lists = neighbour_lists(&points, &diameters, fixed, skin);
    let mut since = points[fixed..].to_vec();
    let mut outcome = (budget, false, f64::INFINITY);
    for step in 0..budget {
        let (offsets, flat) = (&lists.0, &lists.1);
        let (p_old, d_old) = (&points, &diameters);
        let (largest, sum_sq) = states
            .par_iter_mut()
            .zip(velocity.par_iter_mut())
            .zip(next_points[fixed..].par_iter_mut())
            .zip(next_diameters[fixed..].par_iter_mut())
            .enumerate()
            .with_min_len(256)
            .map(|(k, (((state, vel), p_new), d_new))| {
                let i = fixed + k;
                let (p, d) = (p_old[i], d_old[i]);
                let mut f = DVec3::ZERO;
                for &j in &flat[offsets[k] as usize..offsets[k + 1] as usize] {
                    let j = j as usize;
                    let delta = p - p_old[j];
                    let len2 = delta.length_squared();
                    let l0 = 0.5 * (d + d_old[j]);
                    if len2 < 2.25 * l0 * l0 && len2 > 0.0 {
                        let len = len2.sqrt();
                        f += force(len / l0) * delta / len;
                    }
                }
                // Only the tangential parts act (a normal part carried into the next step
                // would turn into a push along the face: a spurious drift).
                let normal = face.normal(*state);
                let tangent = |x: DVec3| x - x.dot(normal) * normal;
                // Displacements in proportion to the bubble's own size.
                let mut v = (tangent(*vel) + dt * tangent(f) * d) / (1.0 + dt * damping);
                // No step longer than a tenth of the bubble: crowded bubbles (stiffer than
                // the step is stable for) settle instead of ringing.
                let cap = 0.1 * d / dt;
                if v.length() > cap {
                    v *= cap / v.length();
                }
                let dx = dt * v;
                match face.moved(*state, dx) {
                    Some(s) => {
                        *state = s;
                        *vel = v;
                        *p_new = face.point(s);
                        *d_new = size(s);
                        let r = dx.length() / d;
                        (r, r * r)
                    }
                    None => {
                        *vel = DVec3::ZERO;
                        (*p_new, *d_new) = (p, d);
                        (0.0, 0.0)
                    }
                }
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1 + b.1));
        std::mem::swap(&mut points, &mut next_points);
        std::mem::swap(&mut diameters, &mut next_diameters);
        let rms = (sum_sq / moving.max(1) as f64).sqrt();
        // Converged when the typical step is below the tolerance and none is ten times it.
        if rms < tolerance && largest < 10.0 * tolerance {
            outcome = (step + 1, true, largest);
            break;
        }
        outcome.2 = largest;
        let drift = points[fixed..]
            .par_iter()
            .zip(&since)
            .zip(&diameters[fixed..])
            .map(|((p, q), d)| p.distance(*q) / d)
            .reduce(|| 0.0, f64::max);
        if drift > 0.5 * skin {
            lists = neighbour_lists(&points, &diameters, fixed, skin);
            since.copy_from_slice(&points[fixed..]);
        }
    }
    for (k, b) in bubbles[fixed..].iter_mut().enumerate() {
        b.state = states[k];
        b.point = points[fixed + k];
        b.diameter = diameters[fixed + k];
    }
    outcome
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
                // One per gap: a vacancy's triangles share about one circumcentre.
                let taken = added.iter().any(|o: &Bubble| o.point.distance(p) < 0.5 * h);
                if p.distance(centre) < 0.25 * h && !taken {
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
    let mut arcs: std::collections::HashMap<u64, Vec<f64>> = std::collections::HashMap::new();
    let mut stack = vec![(lo, hi, 0u32)];
    while let Some((a, b, depth)) = stack.pop() {
        let mid = 0.5 * (a + b);
        let span = b - a;
        // The cell's size on the face, and the spacing wanted there (the smallest at its
        // centre and corners).
        let stretch = face.chart_stretch(mid);
        let h = [mid, a, b, DVec2::new(a.x, b.y), DVec2::new(b.x, a.y)]
            .iter()
            .filter_map(|&c| face.chart_to_state(c))
            .map(size)
            .fold(f64::INFINITY, f64::min);
        if !h.is_finite() && depth > 6 {
            continue;
        }
        let on_face = (span * stretch).max_element();
        if (h.is_finite() && on_face > 2.0 * h || !h.is_finite()) && depth < 20 {
            for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let c0 = a + span * DVec2::new(x, y) * 0.5;
                stack.push((c0, c0 + 0.5 * span, depth + 1));
            }
            continue;
        }
        // Rows of the lattice at whole multiples of (√3/2)·h of arc length up the chart
        // (at this leaf's middle x), so leaves of one spacing share their rows however
        // the chart stretches; along each row, steps of h over the stretch there, fitted
        // to a period. Rows start half a step in from the chart's edge (where the
        // sphere's chart meets a pole, a whole row would be one point).
        let samples = 256;
        let dy = (hi.y - lo.y) / samples as f64;
        // One table per column of leaves (they share their middle x).
        let arc = arcs.entry(mid.x.to_bits()).or_insert_with(|| {
            let mut arc = vec![0.0];
            for k in 0..samples {
                let y = lo.y + (k as f64 + 0.5) * dy;
                arc.push(arc[k] + dy * face.chart_stretch(DVec2::new(mid.x, y)).y);
            }
            arc
        });
        let arc = &*arc;
        let total = arc[samples];
        let rise = 0.5 * 3f64.sqrt() * h;
        // An even count of rows round a periodic axis so the stagger closes up.
        let row = match py {
            Some(_) => total / ((total / rise / 2.0).round().max(1.0) * 2.0),
            None => rise,
        };
        let y_at = |s: f64| {
            let k = arc.partition_point(|&x| x < s).clamp(1, samples);
            let f = (s - arc[k - 1]) / (arc[k] - arc[k - 1]).max(1e-300);
            lo.y + (k as f64 - 1.0 + f) * dy
        };
        let arc_at = |y: f64| {
            let t = ((y - lo.y) / dy).clamp(0.0, samples as f64);
            let k = (t.floor() as usize).min(samples - 1);
            arc[k] + (t - k as f64) * (arc[k + 1] - arc[k])
        };
        let (j0, j1) = (
            (arc_at(a.y) / row - 0.5).ceil() as i64,
            (arc_at(b.y) / row - 0.5).ceil() as i64,
        );
        let fit = |period: Option<f64>, s: f64| match period {
            Some(p) => p / (p / s).round().max(1.0),
            None => s,
        };
        for j in j0..j1 {
            let y = y_at((j as f64 + 0.5) * row);
            let sx = fit(
                px,
                h / face.chart_stretch(DVec2::new(mid.x, y)).x.max(1e-12),
            );
            let shift = if j.rem_euclid(2) == 1 { 0.5 * sx } else { 0.0 };
            let (i0, i1) = (
                ((a.x - lo.x - shift) / sx).ceil() as i64,
                ((b.x - lo.x - shift) / sx).ceil() as i64,
            );
            for i in i0..i1 {
                let c = DVec2::new(lo.x + shift + i as f64 * sx, y);
                if c.x >= a.x && c.x < b.x && c.y >= a.y && c.y < b.y {
                    if let Some(s) = face.chart_to_state(c) {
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
fn random_start(
    face: &dyn Face,
    size: &dyn Fn(DVec3) -> f64,
    area: f64,
    rng: &mut Rng,
) -> Vec<DVec3> {
    let (lo, hi) = face.chart_box();
    // The count: ∫ dA / (√3/2 h²), estimated on samples.
    let mut samples = Vec::new();
    let mut max_density: f64 = 0.0;
    let per_chart = |c: DVec2, s: DVec3| face.area_density(c) / size(s).powi(2);
    for _ in 0..4000 {
        let c = lo + (hi - lo) * DVec2::new(rng.next_f64(), rng.next_f64());
        if let Some(s) = face.chart_to_state(c) {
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
        if let Some(s) = face.chart_to_state(c) {
            // Area-weighted, and denser where the spacing is smaller.
            let accept = per_chart(c, s) / max_density.max(1e-300);
            if rng.next_f64() < accept {
                out.push(s);
            }
        }
    }
    out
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
        let mut uses: std::collections::HashMap<(u32, u32), i32> = Default::default();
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
