//! Size fields: the bubble diameter (the centre-to-centre spacing) wanted at each point.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use super::domain::Face;

/// How bubble sizes vary.
#[derive(Clone, Debug, PartialEq)]
pub enum SizeField {
    /// The same spacing everywhere, mm.
    Uniform(f64),
    /// Small near an attractor (a point, or a polyline of points), growing linearly with
    /// the distance from it: `near` at it, `far` from `falloff` mm away.
    Attractor {
        /// The attractor: one point, or a polyline.
        points: Vec<DVec3>,
        /// Spacing at the attractor, mm.
        near: f64,
        /// Spacing far from it, mm.
        far: f64,
        /// Distance over which the spacing grows, mm.
        falloff: f64,
    },
    /// Small where the face bends sharply: the spacing that subtends `angle` radians of
    /// the tightest normal curvature, between `min` and `max`, no two points' spacings
    /// differing by more than `gradation` times their distance.
    Curvature {
        /// Radians of arc per bubble where the face is curved.
        angle: f64,
        /// Smallest spacing, mm.
        min: f64,
        /// Largest spacing, mm.
        max: f64,
        /// Largest change of spacing per mm.
        gradation: f64,
    },
}

/// A size field made ready for one face (the curvature field sampled on a grid over
/// its chart and gradation-limited there).
pub(crate) struct Prepared {
    field: SizeField,
    grid: Option<Grid>,
}

struct Grid {
    lo: DVec2,
    cell: DVec2,
    n: (usize, usize),
    h: Vec<f64>,
}

impl SizeField {
    /// The graded field of the test disk: h·(0.2 + |x|), smallest along x = 0, reaching
    /// 1.2 h at |x| = 1 (the attractor the line x = 0, from y = −2 to 2).
    pub fn graded_across_x(h: f64) -> Self {
        SizeField::Attractor {
            points: vec![DVec3::new(0.0, -2.0, 0.0), DVec3::new(0.0, 2.0, 0.0)],
            near: 0.2 * h,
            far: 1.2 * h,
            falloff: 1.0,
        }
    }

    /// The field ready to evaluate on `face`.
    pub(crate) fn prepare(&self, face: &dyn Face) -> Prepared {
        let grid = match *self {
            SizeField::Curvature {
                angle,
                min,
                max,
                gradation,
            } => {
                let (lo, hi) = face.chart_box();
                let n = (96usize, 96usize);
                let cell = (hi - lo) / DVec2::new(n.0 as f64, n.1 as f64);
                let at =
                    |i: usize, j: usize| lo + cell * DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
                // Each cell's point and spacing (in parallel: the face's curvature, by
                // its points round each, is most of the work).
                let cells: Vec<(Option<DVec3>, f64)> = (0..n.0 * n.1)
                    .into_par_iter()
                    .with_min_len(96)
                    .map(|c| match face.chart_to_state(at(c % n.0, c / n.0)) {
                        Some(s) => {
                            let k = face.curvature(s);
                            (Some(face.point(s)), (angle / k.max(1e-12)).clamp(min, max))
                        }
                        None => (None, max),
                    })
                    .collect();
                let (pts, mut h): (Vec<_>, Vec<_>) = cells.into_iter().unzip();
                // Gradation: sweep until h(a) ≤ h(b) + g·|a − b| between neighbours.
                let (px, py) = face.periods();
                for _ in 0..4 * (n.0 + n.1) {
                    let mut changed = false;
                    for j in 0..n.1 {
                        for i in 0..n.0 {
                            let Some(p) = pts[j * n.0 + i] else { continue };
                            for (di, dj) in [
                                (-1i64, 0i64),
                                (1, 0),
                                (0, -1),
                                (0, 1),
                                (1, 1),
                                (-1, -1),
                                (1, -1),
                                (-1, 1),
                            ] {
                                let (mut a, mut b) = (i as i64 + di, j as i64 + dj);
                                if px.is_some() {
                                    a = a.rem_euclid(n.0 as i64);
                                }
                                if py.is_some() {
                                    b = b.rem_euclid(n.1 as i64);
                                }
                                if a < 0 || b < 0 || a >= n.0 as i64 || b >= n.1 as i64 {
                                    continue;
                                }
                                let k = b as usize * n.0 + a as usize;
                                let Some(q) = pts[k] else { continue };
                                let bound = h[k] + gradation * p.distance(q);
                                if h[j * n.0 + i] > bound + 1e-12 {
                                    h[j * n.0 + i] = bound;
                                    changed = true;
                                }
                            }
                        }
                    }
                    if !changed {
                        break;
                    }
                }
                Some(Grid { lo, cell, n, h })
            }
            _ => None,
        };
        Prepared {
            field: self.clone(),
            grid,
        }
    }

    /// The smallest spacing the field asks for anywhere, mm.
    pub fn min_spacing(&self) -> f64 {
        match self {
            SizeField::Uniform(h) => *h,
            SizeField::Attractor { near, far, .. } => near.min(*far),
            SizeField::Curvature { min, .. } => *min,
        }
    }

    /// The largest, mm.
    pub fn max_spacing(&self) -> f64 {
        match self {
            SizeField::Uniform(h) => *h,
            SizeField::Attractor { near, far, .. } => near.max(*far),
            SizeField::Curvature { max, .. } => *max,
        }
    }
}

impl Prepared {
    /// The spacing at a point `p` whose chart position is `c`, mm.
    pub(crate) fn at(&self, p: DVec3, c: DVec2) -> f64 {
        match &self.field {
            SizeField::Uniform(h) => *h,
            SizeField::Attractor {
                points,
                near,
                far,
                falloff,
            } => {
                let d = distance_to_polyline(p, points);
                near + (far - near) * (d / falloff.max(1e-12)).min(1.0)
            }
            SizeField::Curvature { max, .. } => {
                let Some(g) = &self.grid else { return *max };
                // Bilinear in the grid of cell centres.
                let x = ((c - g.lo) / g.cell) - DVec2::splat(0.5);
                let (i0, j0) = (x.x.floor(), x.y.floor());
                let (fx, fy) = (x.x - i0, x.y - j0);
                let idx = |i: f64, j: f64| {
                    let i = (i as i64).clamp(0, g.n.0 as i64 - 1) as usize;
                    let j = (j as i64).clamp(0, g.n.1 as i64 - 1) as usize;
                    g.h[j * g.n.0 + i]
                };
                let a = idx(i0, j0) * (1.0 - fx) + idx(i0 + 1.0, j0) * fx;
                let b = idx(i0, j0 + 1.0) * (1.0 - fx) + idx(i0 + 1.0, j0 + 1.0) * fx;
                a * (1.0 - fy) + b * fy
            }
        }
    }
}

fn distance_to_polyline(p: DVec3, pts: &[DVec3]) -> f64 {
    match pts.len() {
        0 => f64::INFINITY,
        1 => p.distance(pts[0]),
        _ => pts
            .windows(2)
            .map(|w| {
                let ab = w[1] - w[0];
                let t = ((p - w[0]).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
                p.distance(w[0] + t * ab)
            })
            .fold(f64::INFINITY, f64::min),
    }
}
