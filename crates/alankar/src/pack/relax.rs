//! The relaxation: bubbles moved by the forces between neighbours (found on a grid of
//! cells) until they balance, and the population controlled — bubbles added where the
//! packing is sparse, removed where it is crowded.

use glam::DVec3;
use rayon::prelude::*;

use super::*;

/// A dense grid over points (cells `cell` mm wide) by counting sort, for neighbour
/// candidates.
pub(super) struct Grid {
    lo: DVec3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    pub(super) fn new(points: &[DVec3], cell: f64) -> Self {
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
    pub(super) fn near(&self, p: DVec3, radius: f64, mut visit: impl FnMut(usize)) {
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
pub(super) fn neighbour_lists(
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
pub(super) fn relax(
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
pub(super) fn control(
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
