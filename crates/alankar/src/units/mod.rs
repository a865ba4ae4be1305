//! Semantic units: the smallest named motifs (heart, jau, chand, khanch-koyali, …) as
//! exact closed profiles made of their true primitives — lines, circular arcs and the
//! paper's heart curve — tessellated only on request, to a [`Tolerance`].
//!
//! Uses `geom` only. Every unit is sized by `size_mm` (its height along +y, its
//! "up"), takes named parameters with ranges ([`ParamDef`]), and carries the symmetry
//! class of the paper's Table 1 ([`Symmetry`]), which [`Profile::symmetry_residual`]
//! measures on the exact curves.

mod library;
mod profile;
pub mod svg;

use std::collections::BTreeMap;

pub use library::{ParamDef, UnitDef, LIBRARY};
pub use profile::{distance_to_segment, CurveFn, Isometry, Profile, Segment, Similarity, Symmetry};

use crate::geom::Tolerance;

/// A unit's description in a design: its name, size and any of its named parameters
/// (`unit = { name = "jau", size_mm = 3, aspect = 0.4 }`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
pub struct UnitSpec {
    /// One of the names (or aliases) in [`LIBRARY`].
    pub name: String,
    /// The unit's overall height (along its own up axis), mm.
    pub size_mm: f64,
    /// Its named parameters; each must be one the unit declares.
    #[serde(flatten)]
    pub params: BTreeMap<String, f64>,
}

impl UnitSpec {
    /// A spec of `name` at `size_mm` with every parameter at its default.
    pub fn new(name: &str, size_mm: f64) -> Self {
        Self {
            name: name.into(),
            size_mm,
            params: BTreeMap::new(),
        }
    }

    /// The same spec with parameter `key` set to `value`.
    pub fn with(mut self, key: &str, value: f64) -> Self {
        self.params.insert(key.into(), value);
        self
    }
}

/// Smallest and largest `size_mm` of any unit.
pub const SIZE_RANGE_MM: (f64, f64) = (0.2, 100.0);

/// The canonical names of every unit, in catalogue order.
pub fn names() -> Vec<&'static str> {
    LIBRARY.iter().map(|u| u.name).collect()
}

/// Why a unit could not be made. Each message says what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The name is not in [`LIBRARY`].
    #[error("unknown unit {0:?}; known units: {known}", known = names().join(", "))]
    Unknown(String),
    /// The size is outside [`SIZE_RANGE_MM`] or not a number.
    #[error("size_mm = {0} is outside {lo}..={hi} mm", lo = SIZE_RANGE_MM.0, hi = SIZE_RANGE_MM.1)]
    Size(f64),
    /// The unit has no parameter of this name.
    #[error("{unit} has no parameter {param:?}; {allowed}")]
    UnknownParam {
        /// The unit.
        unit: &'static str,
        /// The key given.
        param: String,
        /// What the unit takes.
        allowed: String,
    },
    /// A parameter is outside its range or not a number.
    #[error("{unit}.{param} = {value} is outside {min}..={max} ({meaning})")]
    Range {
        /// The unit.
        unit: &'static str,
        /// The parameter.
        param: &'static str,
        /// The value given.
        value: f64,
        /// Smallest allowed.
        min: f64,
        /// Largest allowed.
        max: f64,
        /// What it controls.
        meaning: &'static str,
    },
    /// The parameters are each in range but do not make a simple closed outline together.
    #[error("{unit}: {reason}")]
    Shape {
        /// The unit.
        unit: &'static str,
        /// Why.
        reason: String,
    },
}

/// The library entry for `name`: its canonical name or an alias, ignoring case, `-`, `_`
/// and spaces (so `KhanchKoyali` and `khanch_koyali` both find `khanch-koyali`).
pub fn lookup(name: &str) -> Option<&'static UnitDef> {
    let key = |s: &str| -> String {
        s.chars()
            .filter(|c| !matches!(c, '-' | '_' | ' '))
            .flat_map(char::to_lowercase)
            .collect()
    };
    let want = key(name);
    LIBRARY
        .iter()
        .find(|u| key(u.name) == want || u.aliases.iter().any(|a| key(a) == want))
}

impl UnitDef {
    /// What this unit's parameters are, for messages: `aspect (0.1..=0.95, default 0.45), …`.
    pub fn params_summary(&self) -> String {
        if self.params.is_empty() {
            return format!("{} takes only size_mm", self.name);
        }
        let list: Vec<String> = self
            .params
            .iter()
            .map(|p| format!("{} ({}..={}, default {})", p.name, p.min, p.max, p.default))
            .collect();
        format!("its parameters: {}", list.join(", "))
    }
}

/// Makes the profile `spec` describes, checking its name, size and every parameter.
///
/// ```
/// use alankar::units::{profile, UnitSpec};
/// let jau = profile(&UnitSpec::new("jau", 3.0).with("aspect", 0.4)).unwrap();
/// let (lo, hi) = jau.bounds();
/// assert!(((hi.y - lo.y) - 3.0).abs() < 1e-9);
/// assert!(((hi.x - lo.x) - 1.2).abs() < 1e-9);
/// ```
pub fn profile(spec: &UnitSpec) -> Result<Profile, UnitError> {
    let def = lookup(&spec.name).ok_or_else(|| UnitError::Unknown(spec.name.clone()))?;
    let size = spec.size_mm;
    if !(size.is_finite() && (SIZE_RANGE_MM.0..=SIZE_RANGE_MM.1).contains(&size)) {
        return Err(UnitError::Size(size));
    }
    if let Some(k) = spec
        .params
        .keys()
        .find(|k| !def.params.iter().any(|p| p.name == k.as_str()))
    {
        return Err(UnitError::UnknownParam {
            unit: def.name,
            param: k.clone(),
            allowed: def.params_summary(),
        });
    }
    let mut values = Vec::with_capacity(def.params.len());
    for p in def.params {
        let value = spec.params.get(p.name).copied().unwrap_or(p.default);
        if !(value.is_finite() && (p.min..=p.max).contains(&value)) {
            return Err(UnitError::Range {
                unit: def.name,
                param: p.name,
                value,
                min: p.min,
                max: p.max,
                meaning: p.meaning,
            });
        }
        values.push(value);
    }
    let shape = |reason: String| UnitError::Shape {
        unit: def.name,
        reason,
    };
    let profile = (def.build)(size, &library::Values::new(def.params, values)).map_err(shape)?;
    // Every range is chosen to give a simple outline; check it, so no combination of
    // values can hand the pipeline a crossing one.
    let check = Tolerance::new((size * 1e-3).clamp(Tolerance::MIN_MM, Tolerance::MAX_MM))
        .unwrap_or_default();
    let outline = profile.outline(check);
    let area = profile.area();
    if profile.closure_gap() > 1e-9 * size || area.is_nan() || area <= 0.0 || !outline.is_simple() {
        return Err(shape(
            "these parameters make an outline that is open or crosses itself".into(),
        ));
    }
    Ok(profile)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_4, PI, TAU};

    use glam::DVec2;

    use super::*;

    fn make(name: &str, size: f64) -> Profile {
        profile(&UnitSpec::new(name, size)).unwrap()
    }

    /// The maps a unit's class says it must *not* be invariant under.
    fn absent(s: Symmetry) -> Vec<Isometry> {
        use Isometry::*;
        let every_mirror = || (0..180).map(|d| Mirror(f64::from(d).to_radians()));
        match s {
            Symmetry::OneAxis | Symmetry::Conjoined => vec![Mirror(0.0), Rotation(PI)],
            Symmetry::Rotational(_) => vec![Rotation(PI), Mirror(0.0)],
            Symmetry::CSphenoid { axis } => vec![Mirror(axis + PI / 2.0), Rotation(PI)],
            Symmetry::NSphenoid => every_mirror().collect(),
            Symmetry::Asymmetric => every_mirror().chain([Rotation(PI)]).collect(),
            Symmetry::TwoAxes | Symmetry::Circular => vec![],
        }
    }

    #[test]
    fn every_unit_is_closed_simple_sized_and_has_exactly_its_symmetry() {
        let size = 4.0;
        for def in LIBRARY {
            let p = make(def.name, size);
            let name = def.name;
            assert!(
                p.closure_gap() < 1e-12 * size,
                "{name}: gap {}",
                p.closure_gap()
            );
            assert!(p.area() > 0.0, "{name}: area {}", p.area());
            let o = p.outline(Tolerance::new(1e-3).unwrap());
            assert!(o.is_simple(), "{name} crosses itself");
            assert!(
                p.segments.iter().all(|s| s.start_point().is_finite()),
                "{name}"
            );
            // Exact bounds: the height is size_mm, before any tilt.
            if name != "teda-chand" {
                let (lo, hi) = p.bounds();
                assert!(
                    ((hi.y - lo.y) - size).abs() < 1e-9,
                    "{name}: height {}",
                    hi.y - lo.y
                );
            }
            let residual = p.symmetry_residual();
            assert!(
                residual < 1e-6,
                "{name}: {} residual {residual}",
                p.symmetry
            );
            for map in absent(p.symmetry) {
                let r = p.residual(map);
                assert!(
                    r > 0.02 * size,
                    "{name} is unchanged by {map:?} (residual {r}) but is classed {}",
                    p.symmetry
                );
            }
            if p.symmetry == Symmetry::Conjoined {
                assert!(p.necks() >= 2, "{name}: {} necks", p.necks());
            }
        }
    }

    #[test]
    fn units_centred_on_their_bounds_or_their_centre_of_symmetry() {
        for def in LIBRARY {
            let p = make(def.name, 4.0);
            let (lo, hi) = p.bounds();
            match def.name {
                // Centred on the point its rotations turn about.
                "gole-trikon" => assert!((lo.x + hi.x).abs() < 1e-12 && lo.y < -1.0),
                // Centred before the tilt, about the mirror axis.
                "teda-chand" => {}
                _ => assert!((lo + hi).length() < 1e-9, "{}: {lo} {hi}", def.name),
            }
        }
    }

    #[test]
    fn tessellation_error_against_the_exact_curve_is_within_tolerance() {
        let size = 10.0;
        for tol_mm in [0.1, 0.01, 0.001] {
            let tol = Tolerance::new(tol_mm).unwrap();
            for def in LIBRARY {
                let p = make(def.name, size);
                let o = p.outline(tol);
                let n = o.points.len();
                let mut worst = 0.0f64;
                for k in 0..n {
                    let (a, b) = (o.points[k], o.points[(k + 1) % n]);
                    assert!(
                        p.distance_to(a) < 1e-9,
                        "{}: vertex off the curve",
                        def.name
                    );
                    for i in 1..8 {
                        worst = worst.max(p.distance_to(a.lerp(b, i as f64 / 8.0)));
                    }
                }
                for q in p.samples(400) {
                    let d = (0..n)
                        .map(|k| distance_to_segment(q, o.points[k], o.points[(k + 1) % n]))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d);
                }
                assert!(
                    worst <= tol_mm * (1.0 + 1e-6),
                    "{} at {tol_mm} mm: deviation {worst}",
                    def.name
                );
            }
        }
    }

    #[test]
    fn exact_area_and_tessellated_area_agree_for_every_unit() {
        let tol = Tolerance::new(1e-4).unwrap();
        for def in LIBRARY {
            let p = make(def.name, 6.0);
            let o = p.outline(tol);
            let perimeter: f64 = (0..o.points.len())
                .map(|k| o.points[k].distance(o.points[(k + 1) % o.points.len()]))
                .sum();
            let (exact, poly) = (p.area(), o.area());
            assert!(poly <= exact + 1e-9 || def.name == "heart" || p.necks() > 0);
            assert!(
                (exact - poly).abs() <= perimeter * tol.mm(),
                "{}: exact {exact} vs polygon {poly}",
                def.name
            );
        }
    }

    fn close(got: f64, exact: f64) -> bool {
        (got - exact).abs() < 1e-9 * exact.max(1.0)
    }

    #[test]
    fn areas_equal_their_closed_forms() {
        // Heart: ∮x dy = 180π a² for the paper's curve (a the scale of both axes).
        let y_top = (0..400_000)
            .map(|i| {
                let t = i as f64 / 400_000.0 * PI;
                13.0 * t.cos() - 5.0 * (2.0 * t).cos() - 2.0 * (3.0 * t).cos() - (4.0 * t).cos()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let a = 3.0 / (17.0 + y_top);
        let heart = make("heart", 3.0).area();
        assert!(
            (heart - 180.0 * PI * a * a).abs() < 1e-6 * heart,
            "heart {heart}"
        );
        let wide = profile(&UnitSpec::new("heart", 3.0).with("width_scale", 1.3)).unwrap();
        assert!((wide.area() - 1.3 * heart).abs() < 1e-6 * heart);

        assert!(close(make("circle", 4.0).area(), 4.0 * PI));

        // Jau: a lens of two arcs of radius ρ and half-angle α: ρ²(2α − sin 2α).
        let (h, w) = (2.0f64, 0.45 * 2.0);
        let c = (h * h - w * w) / (2.0 * w);
        let (rho, alpha) = (c + w, h.atan2(c));
        assert!(close(
            make("jau", 4.0).area(),
            rho * rho * (2.0 * alpha - (2.0 * alpha).sin())
        ));

        // Bund: the sector of 2π − 2β and the kite of its two tangents, ρ²(π − β) + ρ·L.
        let rho = 0.32 * 4.0;
        let dist: f64 = 4.0 - rho;
        let beta = (rho / dist).acos();
        let drop = rho * rho * (PI - beta) + rho * (dist * dist - rho * rho).sqrt();
        assert!(close(make("bund", 4.0).area(), drop));

        // Chand: the disc less its overlap with the inner disc.
        let (big, small, d): (f64, f64, f64) = (2.0, 1.6, 0.9);
        let overlap = small
            * small
            * ((d * d + small * small - big * big) / (2.0 * d * small)).acos()
            + big * big * ((d * d + big * big - small * small) / (2.0 * d * big)).acos()
            - 0.5
                * ((-d + small + big) * (d + small - big) * (d - small + big) * (d + small + big))
                    .sqrt();
        assert!(close(make("chand", 4.0).area(), PI * big * big - overlap));

        // TikhiChoki of quarter arcs: the square less four quarter discs, (4 − π)h².
        let h = 2.0;
        assert!(close(make("tikhi-choki", 4.0).area(), (4.0 - PI) * h * h));

        // GoleTrikon: the centres' triangle, a strip of width r on each side, and one
        // whole disc from the three corners: A + r·P + πr².
        let g = make("gole-trikon", 4.0);
        let scale = 4.0 / (1.5 * 2.0 * 0.6 + 2.0 * 0.4); // height = 1.5 rc + 2r
        let (rc, r) = (1.2 * scale, 0.4 * scale);
        let side = rc * 3f64.sqrt();
        let rounded = 3f64.sqrt() / 4.0 * side * side + r * 3.0 * side + PI * r * r;
        assert!(close(g.area(), rounded), "{} vs {rounded}", g.area());

        // GoleChofuliya: the star polygon of centres and notches plus four sectors.
        let (p, d): (f64, f64) = (0.56 * 2.0, 0.44 * 2.0);
        let s = (d + (2.0 * p * p - d * d).sqrt()) / 2f64.sqrt();
        let n0 = s * DVec2::from_angle(FRAC_PI_4);
        let phi = n0.y.atan2(n0.x - d);
        let quatrefoil = 8.0 * 0.5 * s * d * FRAC_PI_4.sin() + 4.0 * phi * p * p;
        assert!(close(make("gole-chofuliya", 4.0).area(), quatrefoil));

        // Teda Chand: the half disc less the inner circle's segment beyond the chord.
        let (hollow, big) = (0.3, 2.0);
        let k = (1.0 - hollow * hollow) / (2.0 * hollow);
        let rho: f64 = k + hollow;
        let segment = rho * rho * (k / rho).acos() - k * (rho * rho - k * k).sqrt();
        let half_moon = big * big * (PI / 2.0 - segment);
        assert!(close(make("teda-chand", 4.0).area(), half_moon));

        // Keri (magatama): half disc R, plus half disc a, less half disc b: π(R² + a² − b²)/2.
        let (rr, b) = (2.0, 0.4 * 2.0);
        let a = rr - b;
        assert!(close(
            make("keri", 4.0).area(),
            PI * (rr * rr + a * a - b * b) / 2.0
        ));

        // Champakali: a half disc and the upper half of a two-circle lens.
        let bb = 0.17;
        let dd: f64 = 1.0 - bb;
        let rs = (bb * bb + dd * dd) / (2.0 * bb);
        let sep = 2.0 * (rs - bb);
        let lens = 2.0 * rs * rs * (sep / (2.0 * rs)).acos()
            - sep / 2.0 * (4.0 * rs * rs - sep * sep).sqrt();
        let bud = (PI * bb * bb / 2.0 + lens / 2.0) * 16.0;
        assert!(close(make("champakali", 4.0).area(), bud));
    }

    #[test]
    fn the_papers_arcs_sweep_what_the_paper_says() {
        let sweeps = |name: &str| -> Vec<f64> {
            make(name, 4.0)
                .segments
                .iter()
                .filter_map(|s| match s {
                    Segment::Arc { sweep, .. } => Some(sweep.abs()),
                    _ => None,
                })
                .collect()
        };
        let all_near = |v: &[f64], want: f64| v.iter().all(|s| (s - want).abs() < 1e-12);
        let trikon = sweeps("gole-trikon");
        assert!(
            trikon.len() == 3 && all_near(&trikon, TAU / 3.0),
            "{trikon:?}"
        );
        let choki = sweeps("tikhi-choki");
        assert!(choki.len() == 4 && all_near(&choki, PI / 2.0), "{choki:?}");
        let koyali = sweeps("khanch-koyali");
        assert!(
            koyali.len() == 4 && all_near(&koyali, PI / 2.0),
            "{koyali:?}"
        );
    }

    #[test]
    fn smooth_joints_are_tangent_continuous() {
        // Joints that must be smooth, by unit: the count of joints with no corner.
        for (name, smooth) in [
            ("gole-trikon", 6),
            ("khanch-koyali", 2),
            ("keri", 2),
            ("kamal", 2),
            ("pipal-patti", 2),
            ("champakali", 2),
        ] {
            let p = make(name, 4.0);
            let n = p.segments.len();
            let tangent = (0..n)
                .filter(|&i| {
                    let a = p.segments[i].tangent_at(1.0);
                    let b = p.segments[(i + 1) % n].tangent_at(0.0);
                    a.dot(b) > 1.0 - 1e-12
                })
                .count();
            assert_eq!(tangent, smooth, "{name}");
        }
    }

    #[test]
    fn every_corner_of_every_parameter_range_gives_a_valid_unit() {
        for def in LIBRARY {
            let levels: Vec<[f64; 3]> = def
                .params
                .iter()
                .map(|p| [p.min, p.default, p.max])
                .collect();
            let combos = 3usize.pow(levels.len() as u32);
            for c in 0..combos {
                let mut spec = UnitSpec::new(def.name, 5.0);
                let mut code = c;
                for (p, l) in def.params.iter().zip(&levels) {
                    spec = spec.with(p.name, l[code % 3]);
                    code /= 3;
                }
                let chand_invalid =
                    def.name == "chand" && spec.params["offset"] <= 1.0 - spec.params["inner"];
                match profile(&spec) {
                    Ok(p) => assert!(p.symmetry_residual() < 1e-6, "{spec:?}"),
                    Err(e) => assert!(chand_invalid, "{spec:?}: {e}"),
                }
            }
        }
    }

    #[test]
    fn names_aliases_and_spellings() {
        assert_eq!(make("KhanchKoyali", 2.0).name, "khanch-koyali");
        assert_eq!(make("khanch_koyali", 2.0).name, "khanch-koyali");
        assert_eq!(make("pan", 2.0).name, "heart");
        assert_eq!(make("ambi", 2.0).name, "keri");
        assert_eq!(LIBRARY.len(), 18);
    }

    #[test]
    fn bad_units_and_parameters_are_refused_saying_what_is_allowed() {
        let e = profile(&UnitSpec::new("rose", 3.0))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("known units: heart, tikha-pyala") && e.contains("champakali"),
            "{e}"
        );
        assert_eq!(
            profile(&UnitSpec::new("heart", -1.0)).unwrap_err(),
            UnitError::Size(-1.0)
        );
        assert!(matches!(
            profile(&UnitSpec::new("heart", f64::NAN)),
            Err(UnitError::Size(_))
        ));
        let e = profile(&UnitSpec::new("jau", 3.0).with("aspect", 0.0))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("jau.aspect = 0 is outside 0.1..=0.95 (width ÷ height)"),
            "{e}"
        );
        let e = profile(&UnitSpec::new("jau", 3.0).with("lobe", 1.0))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "jau has no parameter \"lobe\"; its parameters: aspect (0.1..=0.95, default 0.45)"
            ),
            "{e}"
        );
        let e = profile(&UnitSpec::new("circle", 3.0).with("aspect", 1.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("circle takes only size_mm"), "{e}");
        let e = profile(&UnitSpec::new("jau", 3.0).with("aspect", f64::NAN)).unwrap_err();
        assert!(matches!(e, UnitError::Range { .. }), "{e}");
        let e = profile(
            &UnitSpec::new("chand", 3.0)
                .with("inner", 0.3)
                .with("offset", 0.5),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("offset 0.5 must exceed 1 − inner"),
            "{e}"
        );
    }
}
