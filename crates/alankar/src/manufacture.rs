//! Manufacturing checks: the limits of the process that will make the piece (a resin
//! print for casting, casting in gold or in silver), and the warnings a design earns
//! against them, each with the measured value and the limit.
//!
//! Uses [`crate::design`], [`crate::piece`], `process` (the limits themselves,
//! which the design validates against) and `geom`.

use crate::design::{Design, Operation};
use crate::geom::{Outline, Tolerance};
pub(crate) use crate::process::Process;

/// The diameter of the largest circle inside `outline` (found on a grid of probes, then
/// refined about the best): how wide a pierced or engraved opening is where it is widest
/// — a casting closes an opening narrower than its process allows.
pub(crate) fn opening_mm(outline: &Outline) -> f64 {
    let pts = &outline.points;
    let n = pts.len();
    let (lo, hi) = outline.bounds();
    let clearance = |p: glam::DVec2| {
        if !crate::geom::inside_loops(p, std::slice::from_ref(pts)) {
            return 0.0;
        }
        (0..n)
            .map(|k| crate::units::distance_to_segment(p, pts[k], pts[(k + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    };
    let mut best = (0.0, 0.5 * (lo + hi));
    let mut step = (hi - lo) / 24.0;
    let mut centre = 0.5 * (lo + hi);
    let mut span = hi - lo;
    for _ in 0..4 {
        for i in 0..=24 {
            for j in 0..=24 {
                let p =
                    centre - 0.5 * span + glam::DVec2::new(i as f64 * step.x, j as f64 * step.y);
                let c = clearance(p);
                if c > best.0 {
                    best = (c, p);
                }
            }
        }
        centre = best.1;
        span = step * 4.0;
        step = span / 24.0;
    }
    2.0 * best.0
}

/// The warnings `design` earns against `process`.
pub(crate) fn warnings(design: &Design, process: &Process) -> Vec<String> {
    let mut out = Vec::new();
    let p = process.name;
    let wall = design.piece.wall_mm();
    if wall < process.min_wall_mm {
        out.push(format!(
            "the piece's thinnest wall is {wall:.2} mm; {p} needs at least {:.2} mm",
            process.min_wall_mm
        ));
    }
    let tol = Tolerance::default();
    for (i, pat) in design.patterns.iter().enumerate() {
        match pat.operation {
            Operation::Emboss { height_mm } if height_mm < process.min_relief_mm => {
                out.push(format!(
                    "pattern[{i}]: embossed detail {height_mm} mm high is below the {:.2} mm {p} holds",
                    process.min_relief_mm
                ));
            }
            Operation::Engrave { depth_mm } => {
                if wall - depth_mm < process.min_wall_mm {
                    out.push(format!(
                        "pattern[{i}]: engraving {depth_mm} mm deep leaves {:.2} mm of the {wall:.2} mm wall; {p} needs at least {:.2} mm",
                        wall - depth_mm,
                        process.min_wall_mm
                    ));
                }
                if depth_mm < process.min_engrave_depth_mm {
                    out.push(format!(
                        "pattern[{i}]: engraving {depth_mm} mm deep is shallower than the {:.2} mm that survives polishing after {p}",
                        process.min_engrave_depth_mm
                    ));
                }
            }
            _ => {}
        }
        if let Some(d) = pat.item.elements().iter().find_map(|(e, _)| match e {
            crate::element::Element::Bead(b) if b.diameter_mm < process.min_feature_mm => {
                Some(b.diameter_mm)
            }
            _ => None,
        }) {
            out.push(format!(
                "pattern[{i}].element.bead.diameter_mm = {}: beads that fine are below the {:.2} mm detail {p} fills; make them at least {:.2} mm, or set the granulation by hand after casting",
                crate::stone::shown(d),
                process.min_feature_mm,
                process.min_feature_mm
            ));
        }
        if let Some(w) = pat.item.elements().iter().find_map(|(e, _)| match e {
            crate::element::Element::Wire(w) if w.diameter_mm < process.min_feature_mm => {
                Some(w.clone())
            }
            _ => None,
        }) {
            out.push(format!(
                "pattern[{i}].element.wire.diameter_mm = {}: a {} is finer than the {:.2} mm detail {p} fills; make it at least {:.2} mm, or solder drawn wire on after casting",
                crate::stone::shown(w.diameter_mm),
                w.name(),
                process.min_feature_mm,
                process.min_feature_mm
            ));
        }
        if matches!(pat.operation, Operation::Emboss { .. }) {
            continue;
        }
        let mut seen: Vec<*const crate::units::Profile> = Vec::new();
        for (element, _) in pat.item.elements() {
            let Some(profile) = element.relief() else {
                continue;
            };
            let key = std::sync::Arc::as_ptr(profile);
            if seen.contains(&key) {
                continue;
            }
            seen.push(key);
            let w = opening_mm(&profile.outline(tol));
            if w < process.min_feature_mm {
                let what = if matches!(pat.operation, Operation::Pierce) {
                    "pierced"
                } else {
                    "engraved"
                };
                out.push(format!(
                    "pattern[{i}]: the {what} {} opens only {w:.2} mm across (its largest inscribed circle); {p} needs at least {:.2} mm",
                    profile.name, process.min_feature_mm
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::process::default_for;
    use crate::units::{profile, UnitSpec};

    #[test]
    fn openings_are_the_largest_inscribed_circles() {
        let tol = Tolerance::new(1e-3).unwrap_or_default();
        let disc = profile(&UnitSpec::new("circle", 2.0)).unwrap().outline(tol);
        assert!(
            (opening_mm(&disc) - 2.0).abs() < 0.01,
            "{}",
            opening_mm(&disc)
        );
        // A 4 × 1.8 lens: its inscribed circle is its width.
        let jau = profile(&UnitSpec::new("jau", 4.0)).unwrap().outline(tol);
        assert!(
            (opening_mm(&jau) - 1.8).abs() < 0.01,
            "{}",
            opening_mm(&jau)
        );
    }

    #[test]
    fn processes_follow_the_metal() {
        assert_eq!(default_for("22k").name, "gold-cast");
        assert_eq!(default_for("silver-925").name, "silver-cast");
        assert_eq!(default_for("wax").name, "resin");
        assert_eq!(default_for("platinum-950").min_wall_mm, 1.0);
    }
}
