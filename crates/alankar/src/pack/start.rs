//! Where the bubbles start on the face: the quadtree start (each leaf filled with the
//! hexagonal lattice of its spacing) or the random start (uniform by area).

use glam::{DVec2, DVec3};

use super::*;

/// The quadtree start: the chart's box split until each cell is about two spacings
/// across on the face, each leaf filled with the points of the hexagonal lattice of its
/// spacing (one lattice per spacing, anchored at the chart's corner, its step along a
/// periodic axis fitted to the period) that fall in it and on the face.
pub(super) fn quadtree_start(face: &dyn Face, size: &dyn Fn(DVec3) -> f64) -> Vec<DVec3> {
    let (lo, hi) = face.chart_box();
    let (px, py) = face.periods();
    let mut out = Vec::new();
    let mut arcs: crate::hash::HashMap<u64, Vec<f64>> = crate::hash::HashMap::default();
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
pub(super) fn random_start(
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
