//! A pendant's face height prepared for many queries: the dome's triangulation, its
//! lift, the packing and the normals ask it at tens of thousands of points, and the plain
//! [`Pendant::height_at`] walks the whole outline at each (for a pillow, the depth's
//! integral round every edge, with two square roots an edge).

use glam::DVec2;

use crate::geom::Inside;

use super::Pendant;

/// [`Pendant::height_at`] with what every query needs computed once: the same heights,
/// to rounding, and for a pillow face its gradient in closed form.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HeightField {
    thickness: f64,
    dome: f64,
    how: Rise,
}

/// How the face rises from its rim.
#[derive(Clone, Debug, PartialEq)]
enum Rise {
    /// Along rays from the centre of a star-shaped outline: its corners in order of angle
    /// from the one at the smallest, each with its angle, for a binary search.
    Rays { corners: Vec<(f64, DVec2)> },
    /// With the depth inside an outline that is not star-shaped ([`Pendant::depth_at`]):
    /// each edge's start, unit direction and end, the region for the inside test, and
    /// the deepest point's depth.
    Depth {
        edges: Vec<Edge>,
        inside: Inside,
        deepest: f64,
    },
}

/// One edge of a pillow's outline.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Edge {
    start: DVec2,
    end: DVec2,
    along: DVec2,
}

impl HeightField {
    /// The field of `pendant`'s face.
    pub(crate) fn of(pendant: &Pendant) -> Self {
        let q = &pendant.outline.points;
        let how = match pendant.pole {
            Some((_, deepest)) => depth_rise(q, deepest),
            None => {
                let first = (0..q.len())
                    .min_by(|&a, &b| angle(q[a]).total_cmp(&angle(q[b])))
                    .unwrap_or(0);
                Rise::Rays {
                    corners: (0..q.len())
                        .map(|k| q[(first + k) % q.len()])
                        .map(|c| (angle(c), c))
                        .collect(),
                }
            }
        };
        HeightField {
            thickness: pendant.thickness_mm,
            dome: pendant.dome_mm,
            how,
        }
    }

    /// The depth alone inside `outline` ([`Pendant::depth_at`]), its height the depth
    /// itself: for finding the deepest point.
    pub(crate) fn depth_of(outline: &[DVec2]) -> Self {
        HeightField {
            thickness: 0.0,
            dome: 0.0,
            how: depth_rise(outline, 1.0),
        }
    }

    /// The face's height at `p`, mm: [`Pendant::height_at`].
    pub(crate) fn height(&self, p: DVec2) -> f64 {
        match &self.how {
            Rise::Depth {
                edges,
                inside,
                deepest,
            } => {
                // Flat outside the outline (the face's chart is measured at the bounding
                // box's middle, which a crescent leaves outside).
                if !inside.contains(p) {
                    return self.thickness;
                }
                let s = (depth(edges, p, false).0 / deepest).min(1.0);
                self.thickness + self.dome * s * (2.0 - s)
            }
            Rise::Rays { corners } => {
                let r = p.length();
                if r == 0.0 {
                    return self.thickness + self.dome;
                }
                let rho = (r / radius_at(corners, angle(p))).min(1.0);
                self.thickness + self.dome * (1.0 - rho * rho)
            }
        }
    }

    /// The height and its gradient at `p` for a face that rises with the depth; `None`
    /// for one that rises along rays (its normals come from its smooth radius).
    pub(crate) fn height_and_slope(&self, p: DVec2) -> Option<(f64, DVec2)> {
        let Rise::Depth {
            edges,
            inside,
            deepest,
        } = &self.how
        else {
            return None;
        };
        if !inside.contains(p) {
            return Some((self.thickness, DVec2::ZERO));
        }
        let (d, grad) = depth(edges, p, true);
        let s = d / deepest;
        if s >= 1.0 {
            return Some((self.thickness + self.dome, DVec2::ZERO));
        }
        Some((
            self.thickness + self.dome * s * (2.0 - s),
            self.dome * (2.0 - 2.0 * s) / deepest * grad,
        ))
    }

    /// The depth at `p` ([`Pendant::depth_at`]) for a face that rises with it.
    pub(crate) fn depth(&self, p: DVec2) -> Option<f64> {
        match &self.how {
            Rise::Depth { edges, .. } => Some(depth(edges, p, false).0),
            Rise::Rays { .. } => None,
        }
    }

    /// The depth at `p` where `p` lies inside the outline of a face that rises with it.
    pub(crate) fn depth_inside(&self, p: DVec2) -> Option<f64> {
        match &self.how {
            Rise::Depth { edges, inside, .. } if inside.contains(p) => {
                Some(depth(edges, p, false).0)
            }
            _ => None,
        }
    }
}

/// A face rising with the depth inside the outline `q`, `deepest` its deepest point's.
fn depth_rise(q: &[DVec2], deepest: f64) -> Rise {
    Rise::Depth {
        edges: (0..q.len())
            .filter_map(|i| {
                let (start, end) = (q[i], q[(i + 1) % q.len()]);
                let len = start.distance(end);
                (len > 0.0).then(|| Edge {
                    start,
                    end,
                    along: (end - start) / len,
                })
            })
            .collect(),
        inside: Inside::new(&[q.to_vec()]),
        deepest,
    }
}

/// A point's angle about the origin, in (−π, π].
fn angle(p: DVec2) -> f64 {
    p.y.atan2(p.x)
}

/// Where the ray from the origin along `theta` meets a star-shaped outline (its corners by
/// angle): the edge whose corners' angles hold `theta`, found by bisection, and its
/// neighbours, so that a ray through a corner meets one of them.
fn radius_at(corners: &[(f64, DVec2)], theta: f64) -> f64 {
    let n = corners.len();
    let k = corners.partition_point(|&(a, _)| a <= theta);
    // The edge from corner k − 1 to corner k holds theta (k = 0 or n: the edge across the
    // angle's wrap, from the last corner to the first).
    let dir = DVec2::from_angle(theta);
    (0..3)
        .filter_map(|j| {
            let i = (k + n + j - 2) % n;
            super::ray_meets(dir, corners[i].1, corners[(i + 1) % n].1)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The depth at `p` inside a pillow's outline (√(2/F), F the integral of |p − q|⁻³ round
/// it, in closed form on each edge), and with `slope` its gradient.
fn depth(edges: &[Edge], p: DVec2, slope: bool) -> (f64, DVec2) {
    let mut f = 0.0;
    let mut grad = DVec2::ZERO;
    let side = |x: f64| if x >= 0.0 { 1.0 } else { -1.0 };
    for e in edges {
        let a = e.start - p;
        let t = e.along;
        let signed = a.perp_dot(t);
        let d = signed.abs();
        let (x0, x1) = (a.dot(t), (e.end - p).dot(t));
        if d < 1e-12 {
            if x0 <= 0.0 && x1 >= 0.0 {
                return (0.0, DVec2::ZERO);
            }
            f += (1.0 / (x0 * x0) - 1.0 / (x1 * x1)).abs() / 2.0;
            if slope {
                // ∂F/∂x₁ = 1/|x₁|³, ∂F/∂x₀ = −1/|x₀|³, both x moving as −t with p.
                let (r0, r1) = (x0.abs(), x1.abs());
                grad -= (1.0 / (r1 * r1 * r1) - 1.0 / (r0 * r0 * r0)) * t;
            }
            continue;
        }
        // ∫ dx/(d² + x²)^{3/2} = x/(d²r); x/(d²r) = sign(x)(1/d² − 1/(r(r + |x|))),
        // the 1/d² parts cancelling when both ends lie on one side of the foot.
        let (r0, r1) = ((d * d + x0 * x0).sqrt(), (d * d + x1 * x1).sqrt());
        let tail = |x: f64, r: f64| side(x) / (r * (r + x.abs()));
        let across = side(x0) != side(x1);
        let ends = if across { 2.0 / (d * d) } else { 0.0 };
        f += ends - tail(x1, r1) + tail(x0, r0);
        if slope {
            // ∂F/∂d = −[x(2x² + 3d²)/(d³r³)] from x₀ to x₁, written as sign(x)·2/d³ (the
            // ends' part) plus a remainder that stays finite as d → 0.
            let rest = |x: f64, r: f64| {
                let ax = x.abs();
                -side(x) * d * (3.0 * x * x + 4.0 * d * d)
                    / ((2.0 * ax * ax * ax + 3.0 * ax * d * d + 2.0 * r * r * r) * r * r * r)
            };
            let ends_d = if across { -4.0 / (d * d * d) } else { 0.0 };
            let df_dd = ends_d - (rest(x1, r1) - rest(x0, r0));
            let df_dx = 1.0 / (r1 * r1 * r1) - 1.0 / (r0 * r0 * r0);
            // x₀, x₁ move as −t with p, d as −sign·(t.y, −t.x).
            grad += -df_dx * t - df_dd * signed.signum() * DVec2::new(t.y, -t.x);
        }
    }
    if f <= 0.0 {
        return (0.0, DVec2::ZERO);
    }
    let depth = (2.0 / f).sqrt();
    (depth, -depth / (2.0 * f) * grad)
}
