//! Semantic units: the smallest named motifs (heart, circle, …) as exact closed profiles
//! made of their true primitives, tessellated only on request, to a [`Tolerance`].
//!
//! Uses [`crate::geom`] only. The full library of the paper's Table 1 grows here; each unit
//! is centred on its bounding box and sized by `size_mm`, its height along +y ("up").

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use glam::DVec2;

use crate::geom::{Outline, Tolerance};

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
        f: Arc<dyn Fn(f64) -> DVec2 + Send + Sync>,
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

impl std::fmt::Debug for Segment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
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

impl Segment {
    fn start_point(&self) -> DVec2 {
        match self {
            Segment::Line { from, .. } => *from,
            Segment::Arc {
                centre,
                radius,
                start,
                ..
            } => *centre + *radius * DVec2::from_angle(*start),
            Segment::Curve { f, t0, .. } => f(*t0),
        }
    }

    /// Appends the points of this segment, without its end point, to `out`.
    fn tessellate_into(&self, tol: Tolerance, out: &mut Vec<DVec2>) {
        match self {
            Segment::Line { from, .. } => out.push(*from),
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let n = tol.arc_segments(*radius, *sweep);
                out.extend((0..n).map(|i| {
                    *centre + *radius * DVec2::from_angle(start + sweep * i as f64 / n as f64)
                }));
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

fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + t * ab)
}

/// The symmetry classes of the paper's Table 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Symmetry {
    /// Mirror-symmetric about one axis (the y axis).
    OneAxis,
    /// Mirror-symmetric about both axes.
    TwoAxes,
    /// n-fold rotational symmetry.
    Rotational(u32),
    /// Every rotation and reflection (a circle).
    Circular,
}

/// A closed profile: the exact boundary of one semantic unit, in mm, centred on its
/// bounding box.
#[derive(Clone, Debug)]
pub struct Profile {
    /// The unit's name, as written in a design.
    pub name: &'static str,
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
                let end = end_point(&self.segments[i]);
                end.distance(self.segments[(i + 1) % n].start_point())
            })
            .fold(0.0, f64::max)
    }
}

fn end_point(s: &Segment) -> DVec2 {
    match s {
        Segment::Line { to, .. } => *to,
        Segment::Arc {
            centre,
            radius,
            start,
            sweep,
        } => *centre + *radius * DVec2::from_angle(start + sweep),
        Segment::Curve { f, t1, .. } => f(*t1),
    }
}

/// A unit's description in a design: its name and size.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSpec {
    /// One of [`KNOWN_UNITS`].
    pub name: String,
    /// The unit's overall height (along its own up axis), mm.
    pub size_mm: f64,
}

/// The names of the units this build knows, as written in a design.
pub const KNOWN_UNITS: &[&str] = &["heart", "circle"];

/// Smallest and largest `size_mm` of any unit.
pub const SIZE_RANGE_MM: (f64, f64) = (0.2, 100.0);

/// Why a unit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The name is not one of [`KNOWN_UNITS`].
    #[error("unknown unit {0:?}; known units: {known}", known = KNOWN_UNITS.join(", "))]
    Unknown(String),
    /// The size is outside [`SIZE_RANGE_MM`] or not a number.
    #[error("size_mm = {0} is outside {lo}..={hi} mm", lo = SIZE_RANGE_MM.0, hi = SIZE_RANGE_MM.1)]
    Size(f64),
}

/// Makes the profile named by `spec`.
///
/// ```
/// use alankar::units::{profile, UnitSpec};
/// use alankar::geom::Tolerance;
/// let heart = profile(&UnitSpec { name: "heart".into(), size_mm: 3.0 }).unwrap();
/// let (lo, hi) = heart.outline(Tolerance::default()).bounds();
/// assert!(((hi.y - lo.y) - 3.0).abs() < 0.01);
/// ```
pub fn profile(spec: &UnitSpec) -> Result<Profile, UnitError> {
    let size = spec.size_mm;
    if !(size.is_finite() && (SIZE_RANGE_MM.0..=SIZE_RANGE_MM.1).contains(&size)) {
        return Err(UnitError::Size(size));
    }
    match spec.name.as_str() {
        "heart" => Ok(heart(size)),
        "circle" => Ok(circle(size)),
        other => Err(UnitError::Unknown(other.to_string())),
    }
}

/// The paper's heart (pan): x = 16a·sin³θ, y = a(13cosθ − 5cos2θ − 2cos3θ − cos4θ),
/// θ over the whole turn, scaled so it stands `size` mm tall, centred on its bounds.
pub fn heart(size: f64) -> Profile {
    let unit = |t: f64| {
        DVec2::new(
            16.0 * t.sin().powi(3),
            13.0 * t.cos() - 5.0 * (2.0 * t).cos() - 2.0 * (3.0 * t).cos() - (4.0 * t).cos(),
        )
    };
    // The lobes' top is where dy/dθ = 0 between 0 and π/2; find it by golden section.
    let (mut lo, mut hi) = (0.05, PI / 2.0);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if unit(a).y > unit(b).y {
            hi = b;
        } else {
            lo = a;
        }
    }
    let y_top = unit(0.5 * (lo + hi)).y;
    let y_bottom = -17.0; // θ = π: 13·(−1) − 5 + 2 − 1
    let a = size / (y_top - y_bottom);
    let y_mid = 0.5 * (y_top + y_bottom);
    // θ runs clockwise from the notch; t = −θ makes the boundary counter-clockwise.
    let f = move |t: f64| {
        let p = unit(-t);
        DVec2::new(a * p.x, a * (p.y - y_mid))
    };
    Profile {
        name: "heart",
        segments: vec![Segment::Curve {
            f: Arc::new(f),
            t0: 0.0,
            t1: TAU,
            spans: 16,
        }],
        symmetry: Symmetry::OneAxis,
    }
}

/// A circle `size` mm across: one full arc.
pub fn circle(size: f64) -> Profile {
    Profile {
        name: "circle",
        segments: vec![Segment::Arc {
            centre: DVec2::ZERO,
            radius: size / 2.0,
            start: 0.0,
            sweep: TAU,
        }],
        symmetry: Symmetry::Circular,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(name: &str, size: f64) -> UnitSpec {
        UnitSpec {
            name: name.into(),
            size_mm: size,
        }
    }

    #[test]
    fn circle_area_matches_closed_form_within_tolerance() {
        let tol = Tolerance::default();
        let c = profile(&spec("circle", 4.0)).unwrap().outline(tol);
        let exact = PI * 4.0;
        // An inscribed polygon loses at most perimeter × sagitta of area.
        assert!(c.area() < exact);
        assert!(exact - c.area() < TAU * 2.0 * tol.mm(), "area {}", c.area());
        for p in &c.points {
            assert!((p.length() - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn heart_stands_its_size_and_matches_the_papers_area() {
        let tol = Tolerance::default();
        let h = profile(&spec("heart", 3.0)).unwrap();
        assert!(h.closure_gap() < 1e-12);
        let o = h.outline(tol);
        let (lo, hi) = o.bounds();
        assert!(
            ((hi.y - lo.y) - 3.0).abs() < tol.mm(),
            "height {}",
            hi.y - lo.y
        );
        // Centred on its bounds.
        assert!((hi.y + lo.y).abs() < tol.mm());
        assert!((hi.x + lo.x).abs() < 1e-9);
        // Area of the curve: ∮x dy = 180π a² for this heart (Green's theorem).
        let a = 3.0 / (17.0 + unit_top());
        let exact = 180.0 * PI * a * a;
        assert!(
            (o.area() - exact).abs() < exact * 0.005,
            "area {} vs {exact}",
            o.area()
        );
        assert!(o.is_simple());
        // Mirror symmetry about the y axis: every point's mirror lies on the outline.
        for p in &o.points {
            let m = DVec2::new(-p.x, p.y);
            let d = o
                .points
                .iter()
                .map(|q| q.distance(m))
                .fold(f64::INFINITY, f64::min);
            assert!(d < 0.05, "mirror of {p} is {d} away");
        }
    }

    fn unit_top() -> f64 {
        // max over θ of 13cosθ − 5cos2θ − 2cos3θ − cos4θ, sampled densely.
        (0..200_000)
            .map(|i| {
                let t = i as f64 / 200_000.0 * PI;
                13.0 * t.cos() - 5.0 * (2.0 * t).cos() - 2.0 * (3.0 * t).cos() - (4.0 * t).cos()
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn tessellation_stays_within_tolerance_of_the_curve() {
        let tol = Tolerance::new(0.005).unwrap();
        let h = profile(&spec("heart", 10.0)).unwrap();
        let o = h.outline(tol);
        let Segment::Curve { f, .. } = &h.segments[0] else {
            panic!("heart is one curve")
        };
        // Every densely sampled curve point lies within tol of the polygon.
        let n = o.points.len();
        for i in 0..20_000 {
            let p = f(i as f64 / 20_000.0 * TAU);
            let d = (0..n)
                .map(|k| distance_to_segment(p, o.points[k], o.points[(k + 1) % n]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= tol.mm() * 1.01,
                "curve point {p} is {d} from the polygon"
            );
        }
    }

    #[test]
    fn bad_units_are_refused_with_the_list() {
        let e = profile(&spec("lotus", 3.0)).unwrap_err();
        assert!(e.to_string().contains("heart, circle"), "{e}");
        assert_eq!(
            profile(&spec("heart", -1.0)).unwrap_err(),
            UnitError::Size(-1.0)
        );
        assert!(matches!(
            profile(&spec("heart", f64::NAN)),
            Err(UnitError::Size(_))
        ));
    }
}
