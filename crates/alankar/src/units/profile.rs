//! The exact boundary of a unit: [`Segment`]s (lines, circular arcs, parametric curves)
//! joined end to start, its [`Symmetry`] class, and the exact measures on it: distance,
//! area, bounds and symmetry residuals. Polygons appear only when [`Profile::outline`]
//! tessellates to a [`Tolerance`].

use std::f64::consts::{PI, TAU};
use std::fmt;
use std::sync::Arc;

use glam::DVec2;

use crate::geom::{Outline, Tolerance};

/// A parametric curve of the plane, mm.
pub type CurveFn = Arc<dyn Fn(f64) -> DVec2 + Send + Sync>;

/// One primitive of a profile's boundary, traversed counter-clockwise.
#[derive(Clone)]
pub enum Segment {
    /// A straight line from `from` to `to`.
    Line {
        /// Start point, mm.
        from: DVec2,
        /// End point, mm.
        to: DVec2,
    },
    /// A circular arc: `centre + radius·(cos θ, sin θ)` for θ from `start` through `start + sweep`.
    Arc {
        /// Centre, mm.
        centre: DVec2,
        /// Radius, mm.
        radius: f64,
        /// Start angle, radians.
        start: f64,
        /// Signed sweep, radians (positive = counter-clockwise).
        sweep: f64,
    },
    /// A parametric curve `f(t)` for t over `t0..t1`.
    Curve {
        /// The curve, mm.
        f: CurveFn,
        /// Parameter start.
        t0: f64,
        /// Parameter end.
        t1: f64,
        /// Number of spans the parameter range must be cut into before adaptive
        /// refinement, so no lobe is stepped over (a property of the curve, not of the
        /// tolerance).
        spans: usize,
    },
}

impl fmt::Debug for Segment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Segment::Line { from, to } => write!(f, "Line({from} → {to})"),
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => write!(f, "Arc(c {centre}, r {radius}, {start} + {sweep})"),
            Segment::Curve { t0, t1, .. } => write!(f, "Curve({t0}..{t1})"),
        }
    }
}

/// A similarity of the plane: scale, then rotate, then translate.
#[derive(Clone, Copy, Debug)]
pub struct Similarity {
    /// Uniform scale, > 0.
    pub scale: f64,
    /// Rotation, radians counter-clockwise.
    pub angle: f64,
    /// Translation, mm.
    pub offset: DVec2,
}

impl Similarity {
    /// Applies the map to a point.
    pub fn apply(&self, p: DVec2) -> DVec2 {
        DVec2::from_angle(self.angle).rotate(p * self.scale) + self.offset
    }
}

impl Segment {
    /// The point at fraction `s` (0..=1) of the segment's parameter range.
    pub fn point_at(&self, s: f64) -> DVec2 {
        match self {
            Segment::Line { from, to } => from.lerp(*to, s),
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => *centre + *radius * DVec2::from_angle(start + sweep * s),
            Segment::Curve { f, t0, t1, .. } => f(t0 + (t1 - t0) * s),
        }
    }

    /// Where the segment starts.
    pub fn start_point(&self) -> DVec2 {
        self.point_at(0.0)
    }

    /// Where the segment ends.
    pub fn end_point(&self) -> DVec2 {
        self.point_at(1.0)
    }

    /// The unit direction of travel at fraction `s`.
    pub fn tangent_at(&self, s: f64) -> DVec2 {
        match self {
            Segment::Line { from, to } => (*to - *from).normalize_or_zero(),
            Segment::Arc { start, sweep, .. } => {
                let a = start + sweep * s;
                sweep.signum() * DVec2::new(-a.sin(), a.cos())
            }
            Segment::Curve { .. } => {
                let h = 1e-6;
                let (a, b) = ((s - h).max(0.0), (s + h).min(1.0));
                (self.point_at(b) - self.point_at(a)).normalize_or_zero()
            }
        }
    }

    /// The segment mapped by `m`.
    pub fn transformed(&self, m: Similarity) -> Segment {
        match self {
            Segment::Line { from, to } => Segment::Line {
                from: m.apply(*from),
                to: m.apply(*to),
            },
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => Segment::Arc {
                centre: m.apply(*centre),
                radius: radius * m.scale,
                start: start + m.angle,
                sweep: *sweep,
            },
            Segment::Curve { f, t0, t1, spans } => {
                let f = f.clone();
                Segment::Curve {
                    f: Arc::new(move |t| m.apply(f(t))),
                    t0: *t0,
                    t1: *t1,
                    spans: *spans,
                }
            }
        }
    }

    /// The segment traversed the other way: the same points, end to start.
    pub fn reversed(&self) -> Segment {
        match self {
            Segment::Line { from, to } => Segment::Line {
                from: *to,
                to: *from,
            },
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => Segment::Arc {
                centre: *centre,
                radius: *radius,
                start: start + sweep,
                sweep: -sweep,
            },
            Segment::Curve { f, t0, t1, spans } => {
                let f = f.clone();
                let (t0, t1) = (*t0, *t1);
                Segment::Curve {
                    f: Arc::new(move |t| f(t0 + t1 - t)),
                    t0,
                    t1,
                    spans: *spans,
                }
            }
        }
    }

    /// The mirror image in the y axis, traversed the other way, so a counter-clockwise
    /// outline's segments mirrored (in reverse order) run counter-clockwise still.
    pub fn mirrored(&self) -> Segment {
        let mirror = |p: DVec2| DVec2::new(-p.x, p.y);
        match self {
            Segment::Line { from, to } => Segment::Line {
                from: mirror(*to),
                to: mirror(*from),
            },
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => Segment::Arc {
                centre: mirror(*centre),
                radius: *radius,
                start: std::f64::consts::PI - (start + sweep),
                sweep: *sweep,
            },
            Segment::Curve { f, t0, t1, spans } => {
                let f = f.clone();
                let (t0, t1) = (*t0, *t1);
                Segment::Curve {
                    f: Arc::new(move |t| mirror(f(t0 + t1 - t))),
                    t0,
                    t1,
                    spans: *spans,
                }
            }
        }
    }

    /// Appends the points of this segment, without its end point, to `out`.
    fn tessellate_into(&self, tol: Tolerance, out: &mut Vec<DVec2>) {
        match self {
            Segment::Line { from, .. } => out.push(*from),
            Segment::Arc { radius, sweep, .. } => {
                let n = tol.arc_segments(*radius, *sweep);
                out.extend((0..n).map(|i| self.point_at(i as f64 / n as f64)));
            }
            Segment::Curve { f, t0, t1, spans } => {
                let spans = (*spans).max(1);
                for k in 0..spans {
                    let a = t0 + (t1 - t0) * k as f64 / spans as f64;
                    let b = t0 + (t1 - t0) * (k + 1) as f64 / spans as f64;
                    subdivide(f.as_ref(), a, f(a), b, f(b), tol.mm(), 0, out);
                }
            }
        }
    }

    /// The exact distance from `p` to the segment (to ~1e-12 mm on curves).
    pub fn distance_to(&self, p: DVec2) -> f64 {
        match self {
            Segment::Line { from, to } => distance_to_segment(p, *from, *to),
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let d = p - *centre;
                let along = ((d.y.atan2(d.x) - start) * sweep.signum()).rem_euclid(TAU);
                if d.length() > 0.0 && along <= sweep.abs() {
                    (d.length() - radius).abs()
                } else {
                    p.distance(self.start_point())
                        .min(p.distance(self.end_point()))
                }
            }
            Segment::Curve { f, t0, t1, spans } => {
                let n = 256 * (*spans).max(1);
                let t = |i: usize| t0 + (t1 - t0) * i as f64 / n as f64;
                let best = (0..=n)
                    .min_by(|&a, &b| p.distance(f(t(a))).total_cmp(&p.distance(f(t(b)))))
                    .unwrap_or(0);
                let (lo, hi) = (t(best.saturating_sub(1)), t((best + 1).min(n)));
                let (lo, hi) = (lo.min(hi), lo.max(hi));
                let tm = golden_min(|s| p.distance_squared(f(s)), lo, hi);
                p.distance(f(tm))
            }
        }
    }

    /// ½∫(x dy − y dx) along the segment: its share of the enclosed area.
    fn area_term(&self) -> f64 {
        match self {
            Segment::Line { from, to } => 0.5 * from.perp_dot(*to),
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let (a, b) = (*start, start + sweep);
                0.5 * (radius * (centre.x * (b.sin() - a.sin()) - centre.y * (b.cos() - a.cos()))
                    + radius * radius * sweep)
            }
            Segment::Curve { .. } => {
                // Gauss–Legendre, 5 points on each of many sub-spans of a smooth curve.
                const X: [f64; 5] = [
                    0.0,
                    -0.538_469_310_105_683,
                    0.538_469_310_105_683,
                    -0.906_179_845_938_664,
                    0.906_179_845_938_664,
                ];
                const W: [f64; 5] = [
                    0.568_888_888_888_889,
                    0.478_628_670_499_366,
                    0.478_628_670_499_366,
                    0.236_926_885_056_189,
                    0.236_926_885_056_189,
                ];
                // The sum is converged to rounding long before this many sub-spans; the
                // central difference's own error (~1e-9 of the area) dominates.
                let n = 1024;
                let mut sum = 0.0;
                for k in 0..n {
                    let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
                    for (x, w) in X.iter().zip(W) {
                        let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
                        let h = 1e-7;
                        let dp = (self.point_at(s + h) - self.point_at(s - h)) / (2.0 * h);
                        sum += w * 0.5 * (b - a) * self.point_at(s).perp_dot(dp);
                    }
                }
                0.5 * sum
            }
        }
    }

    /// Exact axis-aligned bounds of the segment.
    fn bounds(&self) -> (DVec2, DVec2) {
        let (a, b) = (self.start_point(), self.end_point());
        let (mut lo, mut hi) = (a.min(b), a.max(b));
        match self {
            Segment::Line { .. } => {}
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                for k in 0..4 {
                    let axis = k as f64 * PI / 2.0;
                    let along = ((axis - start) * sweep.signum()).rem_euclid(TAU);
                    if along <= sweep.abs() {
                        let p = *centre + *radius * DVec2::from_angle(axis);
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                }
            }
            Segment::Curve { spans, .. } => {
                let n = 512 * (*spans).max(1);
                let s = |i: usize| i as f64 / n as f64;
                let samples: Vec<DVec2> = (0..=n).map(|i| self.point_at(s(i))).collect();
                for dir in [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y] {
                    let best = (0..=n)
                        .max_by(|&i, &j| samples[i].dot(dir).total_cmp(&samples[j].dot(dir)))
                        .unwrap_or(0);
                    let (l, h) = (s(best.saturating_sub(1)), s((best + 1).min(n)));
                    let t = golden_min(|u| -self.point_at(u).dot(dir), l, h);
                    let p = self.point_at(t);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        (lo, hi)
    }
}

/// The minimiser of a unimodal `f` on `lo..=hi`, by golden section to ~1e-15 of the range.
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(a) < f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    0.5 * (lo + hi)
}

/// Adaptive chordal subdivision of a curve span: splits while a probe point strays from
/// the chord by more than `tol`. Pushes every point but the span's end.
#[allow(clippy::too_many_arguments)]
fn subdivide(
    f: &(dyn Fn(f64) -> DVec2 + Send + Sync),
    a: f64,
    pa: DVec2,
    b: f64,
    pb: DVec2,
    tol: f64,
    depth: u32,
    out: &mut Vec<DVec2>,
) {
    let m = 0.5 * (a + b);
    let pm = f(m);
    let far = |p: DVec2| distance_to_segment(p, pa, pb) > tol;
    if depth < 24 && (far(pm) || far(f(0.5 * (a + m))) || far(f(0.5 * (m + b)))) {
        subdivide(f, a, pa, m, pm, tol, depth + 1, out);
        subdivide(f, m, pm, b, pb, tol, depth + 1, out);
    } else {
        out.push(pa);
    }
}

pub use crate::geom::distance_to_segment;

/// The symmetry classes of the paper's Table 1, plus the circle and the free shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Symmetry {
    /// Mirror-symmetric about one axis: the unit's own up axis (x = 0).
    OneAxis,
    /// Mirror-symmetric about both axes.
    TwoAxes,
    /// n-fold rotational symmetry about the origin.
    Rotational(u32),
    /// C-shape sphenoid: a crescent, mirror-symmetric about the axis through its opening,
    /// at `axis` radians from +x (through the origin).
    CSphenoid {
        /// Direction of the mirror axis, radians.
        axis: f64,
    },
    /// N-shape sphenoid: unchanged by a half-turn about the origin, with no mirror axis.
    NSphenoid,
    /// Conjoined: several primitive shapes joined at concave necks, mirror-symmetric
    /// about the up axis.
    Conjoined,
    /// Every rotation and reflection (a circle).
    Circular,
    /// No symmetry (the paisley's curl).
    Asymmetric,
}

impl fmt::Display for Symmetry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Symmetry::OneAxis => write!(f, "one axis"),
            Symmetry::TwoAxes => write!(f, "two axes"),
            Symmetry::Rotational(n) => write!(f, "rotational {n}-fold"),
            Symmetry::CSphenoid { .. } => write!(f, "C-shape sphenoid"),
            Symmetry::NSphenoid => write!(f, "N-shape sphenoid"),
            Symmetry::Conjoined => write!(f, "conjoined"),
            Symmetry::Circular => write!(f, "circular"),
            Symmetry::Asymmetric => write!(f, "asymmetric"),
        }
    }
}

/// A map of the plane that a symmetry class promises leaves the profile unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Isometry {
    /// Reflection in the line through the origin at this angle, radians.
    Mirror(f64),
    /// Rotation about the origin by this angle, radians.
    Rotation(f64),
}

impl Isometry {
    /// Applies the map.
    pub fn apply(self, p: DVec2) -> DVec2 {
        match self {
            Isometry::Mirror(a) => {
                let d = DVec2::from_angle(a);
                2.0 * p.dot(d) * d - p
            }
            Isometry::Rotation(a) => DVec2::from_angle(a).rotate(p),
        }
    }
}

impl Symmetry {
    /// The maps this class promises to leave the profile unchanged.
    pub fn isometries(self) -> Vec<Isometry> {
        use Isometry::*;
        match self {
            Symmetry::OneAxis | Symmetry::Conjoined => vec![Mirror(PI / 2.0)],
            Symmetry::TwoAxes => vec![Mirror(0.0), Mirror(PI / 2.0)],
            Symmetry::Rotational(n) => vec![Rotation(TAU / f64::from(n.max(1)))],
            Symmetry::CSphenoid { axis } => vec![Mirror(axis)],
            Symmetry::NSphenoid => vec![Rotation(PI)],
            Symmetry::Circular => vec![Rotation(1.0), Mirror(0.3)],
            Symmetry::Asymmetric => vec![],
        }
    }
}

/// A closed profile: the exact boundary of one semantic unit, in mm.
#[derive(Clone, Debug)]
pub struct Profile {
    /// The unit's name, as written in a design (or the sketch's).
    pub name: String,
    /// The boundary, counter-clockwise, each segment starting where the previous ended.
    pub segments: Vec<Segment>,
    /// Its symmetry class.
    pub symmetry: Symmetry,
}

impl Profile {
    /// The boundary as a polygon whose edges stay within `tol` of the exact curve.
    pub fn outline(&self, tol: Tolerance) -> Outline {
        let mut pts = Vec::new();
        for s in &self.segments {
            s.tessellate_into(tol, &mut pts);
        }
        // Probe points can coincide at cusps; drop zero-length edges.
        pts.dedup_by(|a, b| a.distance(*b) < 1e-9);
        if pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) < 1e-9 {
            pts.pop();
        }
        Outline::new(pts)
    }

    /// The distance from each segment's end to the next one's start; zero for a closed
    /// profile.
    pub fn closure_gap(&self) -> f64 {
        let n = self.segments.len();
        (0..n)
            .map(|i| {
                self.segments[i]
                    .end_point()
                    .distance(self.segments[(i + 1) % n].start_point())
            })
            .fold(0.0, f64::max)
    }

    /// The exact enclosed area, mm² (positive for a counter-clockwise boundary).
    pub fn area(&self) -> f64 {
        self.segments.iter().map(Segment::area_term).sum()
    }

    /// The exact axis-aligned bounds, as (min, max).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        self.segments.iter().map(Segment::bounds).fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
        )
    }

    /// The exact distance from `p` to the boundary.
    pub fn distance_to(&self, p: DVec2) -> f64 {
        self.segments
            .iter()
            .map(|s| s.distance_to(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// `per_segment` points on each segment, evenly in its parameter, on the exact curve.
    pub fn samples(&self, per_segment: usize) -> Vec<DVec2> {
        let n = per_segment.max(1);
        self.segments
            .iter()
            .flat_map(|s| (0..n).map(move |i| s.point_at(i as f64 / n as f64)))
            .collect()
    }

    /// How far the boundary moves under `map`: the largest distance from a mapped
    /// boundary point to the exact boundary, mm. Zero for a symmetry of the profile.
    pub fn residual(&self, map: Isometry) -> f64 {
        self.samples(200)
            .into_iter()
            .map(|p| self.distance_to(map.apply(p)))
            .fold(0.0, f64::max)
    }

    /// The largest [`Self::residual`] over the maps its class promises, mm.
    pub fn symmetry_residual(&self) -> f64 {
        self.symmetry
            .isometries()
            .into_iter()
            .map(|m| self.residual(m))
            .fold(0.0, f64::max)
    }

    /// The joints where the boundary turns inward (a notch between two parts) plus the
    /// concave arcs: the necks of a conjoined shape.
    pub fn necks(&self) -> usize {
        let n = self.segments.len();
        let joints = (0..n)
            .filter(|&i| {
                let a = self.segments[i].tangent_at(1.0);
                let b = self.segments[(i + 1) % n].tangent_at(0.0);
                a.perp_dot(b) < -1e-9
            })
            .count();
        let concave = self
            .segments
            .iter()
            .filter(|s| matches!(s, Segment::Arc { sweep, .. } if *sweep < 0.0))
            .count();
        joints + concave
    }

    /// The profile mapped by `m` (its symmetry axis turns with it).
    pub fn transformed(&self, m: Similarity) -> Profile {
        let symmetry = match self.symmetry {
            Symmetry::CSphenoid { axis } => Symmetry::CSphenoid {
                axis: axis + m.angle,
            },
            s => s,
        };
        Profile {
            name: self.name.clone(),
            segments: self.segments.iter().map(|s| s.transformed(m)).collect(),
            symmetry,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every unit's outline (lines, arcs and curves) reversed has the opposite exact
    /// area and its points in the other order; mirrored, in reverse order, the same
    /// area and every point mirrored.
    #[test]
    fn segments_reversed_and_mirrored_keep_their_shape() {
        for name in ["heart", "keri", "kamal", "jau"] {
            let p = crate::units::profile(&crate::units::UnitSpec::new(name, 4.0)).unwrap();
            let with = |segments: Vec<Segment>| Profile {
                segments,
                ..p.clone()
            };
            let back = with(p.segments.iter().rev().map(Segment::reversed).collect());
            assert!((back.area() + p.area()).abs() < 1e-9 * p.area(), "{name}");
            let mirror = with(p.segments.iter().rev().map(Segment::mirrored).collect());
            assert!((mirror.area() - p.area()).abs() < 1e-9 * p.area(), "{name}");
            let (lo, hi) = p.bounds();
            let (mlo, mhi) = mirror.bounds();
            assert!(
                (mlo.x + hi.x).abs() < 1e-9 && (mhi.x + lo.x).abs() < 1e-9,
                "{name}"
            );
            for (s, r) in p
                .segments
                .iter()
                .zip(p.segments.iter().map(Segment::reversed))
            {
                for t in [0.0, 0.3, 1.0] {
                    assert!(
                        (s.point_at(t) - r.point_at(1.0 - t)).length() < 1e-9,
                        "{name}"
                    );
                }
            }
        }
    }
}
