//! A `[[pattern]]`'s wire: its schema (`element = { wire = { … } }`), its section and size
//! validated, its line given by its pattern's layout (a curve's whole length, or a figure
//! at each copy) and checked, and the openwork pierced under a closed figure.

use std::sync::Arc;

use glam::DVec2;
use serde::Deserialize;

use super::patterns::{CurveFile, ElementFile, Layout, Pattern, PatternFile};
use super::{Check, DesignError, Operation};
use crate::cluster::Item;
use crate::element::Element;
use crate::pattern::{Sheet, Spacing};
use crate::units::{self, Profile};

/// `element = { wire = { … } }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WireFile {
    /// `"round"` (default), `"half-round"`, `"square"` or `"rope"`.
    pub section: Option<String>,
    /// Its width across (a round wire's diameter, a square's side), mm.
    pub diameter_mm: f64,
    /// A rope's strands: 2 (default) or 3.
    pub strands: Option<i64>,
    /// A rope's lay: the length in which each strand makes one whole turn, mm (default
    /// three diameters).
    pub pitch_mm: Option<f64>,
    /// The figure it draws at each copy (a unit's outline, a spiral, a scroll, …) about
    /// the copy's place; none with `layout = "curve"`, whose whole curve it follows.
    pub figure: Option<CurveFile>,
    /// A closed figure's inside pierced, so the wire stands on the hole's rim and
    /// whatever else lies over the hole (filigree scrolls) stands over it, held where
    /// it meets the wire.
    pub openwork: Option<bool>,
}

/// A wire's section and size, validated.
pub(super) fn wire(c: &Check, key: &str, w: &WireFile) -> Result<crate::wire::Wire, DesignError> {
    use crate::wire::{Section, Wire};
    let name = w.section.as_deref().unwrap_or("round");
    let Some(&(_, section)) = Section::NAMES.iter().find(|(n, _)| *n == name) else {
        return Err(c.bad(
            &format!("{key}.section"),
            format!("{name:?}"),
            "allowed: \"round\", \"half-round\", \"square\", \"rope\"",
        ));
    };
    let (lo, hi) = Wire::DIAMETER_RANGE_MM;
    let d = c.in_range(&format!("{key}.diameter_mm"), w.diameter_mm, lo, hi)?;
    let rope = section == Section::Rope;
    for (k, given) in [
        ("strands", w.strands.is_some()),
        ("pitch_mm", w.pitch_mm.is_some()),
    ] {
        if given && !rope {
            return Err(c.bad(
                &format!("{key}.{k}"),
                "given",
                &format!(
                    "a {name} wire has no strands or lay: they are a rope's (section = \"rope\")"
                ),
            ));
        }
    }
    let strands = match w.strands {
        None => 2,
        Some(n @ 2..=3) => n as usize,
        Some(n) => return Err(c.bad(&format!("{key}.strands"), n, "a rope of 2 or 3 strands")),
    };
    let (plo, phi) = Wire::PITCH_RANGE;
    let pitch = match w.pitch_mm {
        None => Wire::DEFAULT_PITCH * d,
        Some(p) => c.in_range(&format!("{key}.pitch_mm"), p, plo * d, phi * d)?,
    };
    Ok(Wire {
        section,
        diameter_mm: d,
        strands,
        pitch_mm: pitch,
        line: Vec::new(),
        closes: None,
        along: false,
    })
}

/// Pattern `i`'s wire given its line: the whole of a curve layout's curve (laid on the
/// sheet itself, the layout then placing it once), or its figure about each copy.
pub(super) fn wire_laid(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    item: Item,
    layout: Layout,
    tol: crate::geom::Tolerance,
) -> Result<(Item, Layout), DesignError> {
    let Item::Element(Element::Wire(w)) = &item else {
        return Ok((item, layout));
    };
    let Some(ElementFile::Wire(wf)) = &pf.element else {
        return Ok((item, layout));
    };
    let key = format!("pattern[{i}].element.wire.figure");
    let (wire, line, closes, key, layout) = match (layout, &wf.figure) {
        (Layout::Curve { path, .. }, None) => {
            let (line, closes) = path.polyline();
            let mut wire = (**w).clone();
            wire.along = true;
            let layout = Layout::Curve {
                path,
                spacing: Spacing::Whole,
                tangent: false,
            };
            (wire, line, closes, format!("pattern[{i}].curve"), layout)
        }
        (layout, Some(cf)) => {
            let wire = figure(c, &key, (**w).clone(), cf, tol)?;
            return Ok((Item::Element(Element::Wire(Arc::new(wire))), layout));
        }
        (_, None) => {
            return Err(c.bad(
                &key,
                "missing",
                "a wire laid by a grid or a circle draws a figure at each copy: give figure = { kind = \"outline\" | \"spiral\" | \"scroll\", … }, or lay it along a curve (layout = \"curve\")",
            ))
        }
    };
    let name = wire.name();
    let half = wire.radius_mm();
    let drawn = wire
        .drawn(&line, closes, tol)
        .map_err(|m| misfit(c, &key, &name, half, m))?;
    Ok((Item::Element(Element::Wire(Arc::new(drawn))), layout))
}

/// The pattern that pierces what pattern `i`'s wire figure closes round (`openwork =
/// true`): the figure's inside, to its centre line, at the same copies; none without.
pub(super) fn openwork(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    pattern: &Pattern,
) -> Result<Option<Pattern>, DesignError> {
    let Some(ElementFile::Wire(WireFile {
        openwork: Some(true),
        ..
    })) = &pf.element
    else {
        return Ok(None);
    };
    let Item::Element(Element::Wire(w)) = &pattern.item else {
        return Ok(None);
    };
    if w.along || w.closes.is_none() {
        return Err(c.bad(
            &format!("pattern[{i}].element.wire.openwork"),
            "true",
            "openwork pierces what a wire figure closes round: give it a closed figure (kind = \"outline\") laid at copies",
        ));
    }
    let n = w.line.len();
    let segments = (0..n)
        .map(|k| units::Segment::Line {
            from: w.line[k],
            to: w.line[(k + 1) % n],
        })
        .collect();
    let hole = Profile {
        name: format!("openwork in {}", w.name()),
        segments,
        symmetry: units::Symmetry::Asymmetric,
    };
    Ok(Some(Pattern {
        item: Item::Element(Element::Relief(Arc::new(hole))),
        what: format!("the openwork of pattern[{i}]"),
        unit: None,
        operation: Operation::Pierce,
        added_for: Some(i),
        ..pattern.clone()
    }))
}

/// Wire `w` drawing the figure `cf` (at `key`) about its own place: a unit's outline, a
/// spiral, a scroll, a line, an arc or a spline; its line checked.
pub(super) fn figure(
    c: &Check,
    key: &str,
    w: crate::wire::Wire,
    cf: &CurveFile,
    tol: crate::geom::Tolerance,
) -> Result<crate::wire::Wire, DesignError> {
    if matches!(cf, CurveFile::Border { .. } | CurveFile::Wave { .. }) {
        return Err(c.bad(
            &format!("{key}.kind"),
            "a curve round the piece",
            "a figure is drawn about each copy's place: \"outline\", \"spiral\", \"scroll\", \"line\", \"arc\" or \"spline\" (to run a wire round the piece, lay it by layout = \"curve\" with no figure)",
        ));
    }
    // The figure about the copy's own place, not the sheet's middle.
    let own = Sheet {
        size: DVec2::ZERO,
        periodic_x: false,
    };
    let (line, closes) = super::layouts::curve(c, key, cf, &own, None)?.polyline();
    let (name, half) = (w.name(), w.radius_mm());
    w.drawn(&line, closes, tol)
        .map_err(|m| misfit(c, key, &name, half, m))
}

/// Why a wire cannot follow its line, as the refusal of `key`.
fn misfit(c: &Check, key: &str, name: &str, half: f64, m: crate::wire::Misfit) -> DesignError {
    use crate::wire::Misfit;
    match m {
        Misfit::TooTight { radius_mm } => c.bad(
            key,
            format!("a bend of {radius_mm:.2} mm radius"),
            &format!("a {name} bends no tighter than about its half-width, {half:.2} mm: a larger curve or a thinner wire"),
        ),
        Misfit::Bend { at, radius_mm } => c.bad(
            key,
            format!("a bend of {radius_mm:.2} mm radius at [{:.2}, {:.2}] mm", at.x, at.y),
            &format!("a {name} bends no tighter than about its half-width, {half:.2} mm: ease the curve there or use a thinner wire"),
        ),
        Misfit::Crowded { at, gap_mm } => c.bad(
            key,
            format!("turns {gap_mm:.2} mm apart at [{:.2}, {:.2}] mm", at.x, at.y),
            &format!("a {name} needs its turns at least {:.2} mm apart (a little over its width): fewer turns, more room between them, or a thinner wire", 2.0 * half + 0.01),
        ),
    }
}
