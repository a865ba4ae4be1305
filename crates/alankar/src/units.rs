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
    /// Mirror-symmetric about the x axis only: the C-shaped sphenoid (chand).
    MirrorX,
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
pub const KNOWN_UNITS: &[&str] = &["heart", "circle", "jau", "bund", "chand"];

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
        "jau" => Ok(jau(size, 0.45)),
        "bund" => Ok(bund(size, 0.32)),
        "chand" => Ok(chand(size, 0.8, 0.45)),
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

/// Jau, the barley grain: a pointed lens of two circular arcs meeting at its tips,
/// `size` mm tall and `aspect`·size wide (0 < aspect < 1). Symmetric about both axes.
pub fn jau(size: f64, aspect: f64) -> Profile {
    let (h, w) = (size / 2.0, aspect * size / 2.0);
    // Each arc passes through both tips (0, ±h) and the side (±w, 0): its centre sits
    // c = (h² − w²)/(2w) beyond the opposite side of the axis.
    let c = (h * h - w * w) / (2.0 * w);
    let radius = c + w;
    let half = h.atan2(c);
    Profile {
        name: "jau",
        segments: vec![
            Segment::Arc {
                centre: DVec2::new(-c, 0.0),
                radius,
                start: -half,
                sweep: 2.0 * half,
            },
            Segment::Arc {
                centre: DVec2::new(c, 0.0),
                radius,
                start: PI - half,
                sweep: 2.0 * half,
            },
        ],
        symmetry: Symmetry::TwoAxes,
    }
}

/// Bund, the drop: a round bottom of radius `round`·size and two straight sides tangent
/// to it meeting in a point at the top, `size` mm tall. Symmetric about its axis.
pub fn bund(size: f64, round: f64) -> Profile {
    let rho = round * size;
    let d = size - 2.0 * rho; // from the circle's centre to the tip
    let centre = DVec2::new(0.0, -size / 2.0 + rho);
    let tip = centre + DVec2::new(0.0, d + rho);
    let dist = d + rho;
    // The tangent points lie at angle β from the vertical, cos β = ρ / dist.
    let beta = (rho / dist).acos();
    let left = centre + rho * DVec2::new(-beta.sin(), beta.cos());
    let right = centre + rho * DVec2::new(beta.sin(), beta.cos());
    Profile {
        name: "bund",
        segments: vec![
            Segment::Line {
                from: tip,
                to: left,
            },
            Segment::Arc {
                centre,
                radius: rho,
                start: PI / 2.0 + beta,
                sweep: TAU - 2.0 * beta,
            },
            Segment::Line {
                from: right,
                to: tip,
            },
        ],
        symmetry: Symmetry::OneAxis,
    }
}

/// Chand, the crescent moon: a disc of diameter `size` less a disc of radius
/// `inner`·R shifted `offset`·R towards +x, R = size/2; the horns open to +x.
/// Its outline is two arcs; mirror-symmetric about the x axis (a C-shaped sphenoid).
pub fn chand(size: f64, inner: f64, offset: f64) -> Profile {
    let big = size / 2.0;
    let (small, delta) = (inner * big, offset * big);
    // Where the circles cross.
    let x = (big * big - small * small + delta * delta) / (2.0 * delta);
    let y = (big * big - x * x).sqrt();
    let outer_at = y.atan2(x);
    let inner_at = y.atan2(x - delta);
    // Centre the crescent on its bounds: x spans −R..x (the horn tips), y spans ±R.
    let shift = DVec2::new(-(x - big) / 2.0, 0.0);
    Profile {
        name: "chand",
        segments: vec![
            Segment::Arc {
                centre: shift,
                radius: big,
                start: outer_at,
                sweep: TAU - 2.0 * outer_at,
            },
            Segment::Arc {
                centre: shift + DVec2::new(delta, 0.0),
                radius: small,
                start: -inner_at,
                sweep: -(TAU - 2.0 * inner_at),
            },
        ],
        symmetry: Symmetry::MirrorX,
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
        assert!(
            e.to_string().contains("heart, circle, jau, bund, chand"),
            "{e}"
        );
        assert_eq!(
            profile(&spec("heart", -1.0)).unwrap_err(),
            UnitError::Size(-1.0)
        );
        assert!(matches!(
            profile(&spec("heart", f64::NAN)),
            Err(UnitError::Size(_))
        ));
    }

    /// Largest distance from a mirrored vertex of `o` to the outline `o`.
    fn mirror_residual(o: &Outline, mirror: impl Fn(DVec2) -> DVec2) -> f64 {
        let n = o.points.len();
        o.points
            .iter()
            .map(|p| {
                let m = mirror(*p);
                (0..n)
                    .map(|k| distance_to_segment(m, o.points[k], o.points[(k + 1) % n]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn every_unit_is_closed_simple_centred_sized_and_symmetric() {
        let tol = Tolerance::new(1e-4).unwrap();
        for name in KNOWN_UNITS {
            let p = profile(&spec(name, 4.0)).unwrap();
            assert!(p.closure_gap() < 1e-9, "{name}: gap {}", p.closure_gap());
            let o = p.outline(tol);
            assert!(o.is_simple(), "{name} crosses itself");
            assert!(crate::geom::signed_area(&o.points) > 0.0, "{name}");
            let (lo, hi) = o.bounds();
            assert!(
                ((hi.y - lo.y) - 4.0).abs() < 2.0 * tol.mm(),
                "{name}: height {}",
                hi.y - lo.y
            );
            assert!(
                (lo + hi).length() < 2.0 * tol.mm(),
                "{name}: not centred {lo} {hi}"
            );
            let about_y = mirror_residual(&o, |q| DVec2::new(-q.x, q.y));
            let about_x = mirror_residual(&o, |q| DVec2::new(q.x, -q.y));
            let (need_y, need_x) = match p.symmetry {
                Symmetry::OneAxis => (true, false),
                Symmetry::MirrorX => (false, true),
                Symmetry::TwoAxes | Symmetry::Circular => (true, true),
                Symmetry::Rotational(_) => (false, false),
            };
            if need_y {
                assert!(
                    about_y < 2.0 * tol.mm(),
                    "{name}: y-mirror residual {about_y}"
                );
            } else {
                assert!(
                    about_y > 0.05,
                    "{name} is symmetric about y but not classed so"
                );
            }
            if need_x {
                assert!(
                    about_x < 2.0 * tol.mm(),
                    "{name}: x-mirror residual {about_x}"
                );
            } else {
                assert!(
                    about_x > 0.05,
                    "{name} is symmetric about x but not classed so"
                );
            }
        }
    }

    #[test]
    fn arc_units_have_their_closed_form_areas() {
        let tol = Tolerance::new(1e-4).unwrap();
        let area = |name: &str| profile(&spec(name, 4.0)).unwrap().outline(tol).area();
        let close = |got: f64, exact: f64| (got - exact).abs() < 1e-3 * exact;
        // Jau: a lens of two arcs of radius ρ and half-angle α: ρ²(2α − sin 2α).
        let (h, w) = (2.0, 0.45 * 2.0);
        let c: f64 = (h * h - w * w) / (2.0 * w);
        let rho = c + w;
        let alpha = h.atan2(c);
        let lens = rho * rho * (2.0 * alpha - (2.0 * alpha).sin());
        assert!(close(area("jau"), lens), "jau {} vs {lens}", area("jau"));
        // Bund: sector of 2π − 2β plus the kite of its two tangents, ρ²(π − β) + ρ·L.
        let rho = 0.32 * 4.0;
        let dist: f64 = 4.0 - rho;
        let beta = (rho / dist).acos();
        let drop = rho * rho * (PI - beta) + rho * (dist * dist - rho * rho).sqrt();
        assert!(close(area("bund"), drop), "bund {} vs {drop}", area("bund"));
        // Chand: disc minus its overlap with the inner disc (the two-circle lens).
        let (big, small, d): (f64, f64, f64) = (2.0, 1.6, 0.9);
        let overlap = small
            * small
            * ((d * d + small * small - big * big) / (2.0 * d * small)).acos()
            + big * big * ((d * d + big * big - small * small) / (2.0 * d * big)).acos()
            - 0.5
                * ((-d + small + big) * (d + small - big) * (d - small + big) * (d + small + big))
                    .sqrt();
        let crescent = PI * big * big - overlap;
        assert!(
            close(area("chand"), crescent),
            "chand {} vs {crescent}",
            area("chand")
        );
    }
}
