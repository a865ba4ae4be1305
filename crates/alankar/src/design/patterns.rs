//! The `[[cluster]]` and `[[pattern]]` tables: their schema and their validation into
//! [`Cluster`]s and [`Pattern`]s, every key checked, every error naming it.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use glam::DVec2;
use serde::Deserialize;

use super::layouts::{
    bubbles_layout, circular_layout, curve_layout, given_keys, grid_layout, off_edge_of,
    LAYOUT_KEYS,
};
use super::{Check, DesignError, Operation};
use crate::cluster::{Cluster, Item};
use crate::element::{Bead, Element};
use crate::pattern::{Path, Spacing};
use crate::units::{self, Profile, UnitError, UnitSpec};

/// A curve of a `layout = "curve"` pattern, on the sheet (x around, y across, mm).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum CurveFile {
    /// A straight line.
    Line {
        /// Start, mm.
        from_mm: [f64; 2],
        /// End, mm.
        to_mm: [f64; 2],
    },
    /// A circular arc.
    Arc {
        /// Centre, mm.
        centre_mm: [f64; 2],
        /// Radius, mm.
        radius_mm: f64,
        /// Start angle, degrees.
        start_deg: f64,
        /// End angle, degrees.
        end_deg: f64,
    },
    /// A sine wave round the whole piece.
    Wave {
        /// Amplitude, mm.
        amplitude_mm: f64,
        /// Whole waves round the piece.
        waves: i64,
        /// Phase, degrees.
        phase_deg: Option<f64>,
        /// The centre line's distance from the lower edge, mm (default: the middle).
        y_mm: Option<f64>,
    },
    /// A smooth curve through points.
    Spline {
        /// The points, mm.
        points_mm: Vec<[f64; 2]>,
    },
    /// A unit's (or a sketch's) outline, closed, centred at `centre_mm` (the sheet's
    /// middle unless given), turned by `rotate_deg`.
    Outline {
        /// The unit and its size.
        unit: UnitSpec,
        /// Where its origin goes, mm.
        centre_mm: Option<[f64; 2]>,
        /// Its turn, degrees.
        rotate_deg: Option<f64>,
    },
    /// An Archimedean spiral about `centre_mm` (the sheet's middle unless given), from
    /// `inner_mm` out to `outer_mm` over `turns`, counter-clockwise outward unless
    /// `clockwise`.
    Spiral {
        /// Its centre, mm.
        centre_mm: Option<[f64; 2]>,
        /// Its radius at its start, mm.
        inner_mm: f64,
        /// Its radius at its end, mm.
        outer_mm: f64,
        /// Turns from start to end.
        turns: f64,
        /// The start's direction from the centre, degrees.
        start_deg: Option<f64>,
        /// Whether it winds clockwise on its way out.
        clockwise: Option<bool>,
    },
    /// An S-scroll `size_mm` long: two spirals of `turns` each, winding opposite ways,
    /// joined at the S's middle (`centre_mm`, the sheet's middle unless given), the S
    /// along x turned by `rotate_deg`.
    Scroll {
        /// Its middle, mm.
        centre_mm: Option<[f64; 2]>,
        /// From one spiral's outside to the other's, mm.
        size_mm: f64,
        /// Turns of each spiral.
        turns: f64,
        /// Its turn, degrees.
        rotate_deg: Option<f64>,
    },
    /// A border parallel to an edge, round the whole piece: a band's lower or upper edge,
    /// or the outline of a piece that has one (a pendant's, a plate's).
    Border {
        /// `"lower"` or `"upper"` on a band; none on a piece with an outline.
        edge: Option<String>,
        /// Distance from that edge, mm.
        offset_mm: f64,
    },
}

/// A pattern's element when it is not an outline.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ElementFile {
    /// A bead (a sphere) sunk into the face.
    Bead {
        /// Diameter, mm.
        diameter_mm: f64,
        /// How deep it sits in the face, a share of its diameter (0.2 to 0.5, default
        /// 0.3).
        seat: Option<f64>,
        /// How far it is raised off its seat, mm (0 to its diameter: a pyramid's top
        /// bead on the three under it).
        raised_mm: Option<f64>,
    },
    /// A wire laid on the face: along a curve layout's whole curve, or as a figure at
    /// each copy of any other layout.
    Wire(super::wires::WireFile),
}

/// One `[[pattern]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatternFile {
    /// The motif: a unit …
    pub unit: Option<UnitSpec>,
    /// … or a cluster, by name …
    pub cluster: Option<String>,
    /// … or an element that is not an outline: `{ bead = { diameter_mm, seat } }` …
    pub element: Option<ElementFile>,
    /// … or a stone, set (`operation = "set"`): `{ cut, size_mm, material, … }`.
    pub stone: Option<super::stones::StoneFile>,
    /// The stone's setting: `{ kind = "bezel", wall_mm, over_mm, clearance_mm, lift_mm,
    /// back }`.
    pub setting: Option<super::stones::SettingFile>,
    /// `"grid"`, `"circular"`, `"curve"` or `"bubbles"`.
    pub layout: String,
    /// Grid: copies around the piece (u).
    pub around: Option<i64>,
    /// Grid: rows across the piece (v).
    pub across: Option<i64>,
    /// Grid: distance kept from the long edges, mm.
    pub margin_mm: Option<f64>,
    /// Grid: pitch round the piece on the surface, mm (instead of `around`; the count is
    /// rounded so the copies close up evenly).
    pub pitch_around_mm: Option<f64>,
    /// Grid: pitch between rows, mm (rows centred across the piece at exactly this pitch;
    /// `across` defaults to as many as fit inside the margins).
    pub pitch_across_mm: Option<f64>,
    /// Grid: odd rows shifted half a pitch.
    pub stagger: Option<bool>,
    /// Grid: every copy moved this fraction of a pitch around (0..1).
    pub shift_around: Option<f64>,
    /// Circular: the centre on the sheet, mm (x around from the seam, y across). Bubbles:
    /// the centre of `orient = "out"` or `"around"` (default the sheet's middle).
    pub centre_mm: Option<[f64; 2]>,
    /// Circular or curve: how many copies.
    pub count: Option<i64>,
    /// Circular: radius, mm.
    pub radius_mm: Option<f64>,
    /// Circular: polar angle of the first copy, degrees.
    pub start_deg: Option<f64>,
    /// Circular: `"out"` or `"up"`.
    pub face: Option<String>,
    /// Curve: the curve.
    pub curve: Option<CurveFile>,
    /// Curve: arc-length pitch on the surface, mm (instead of count).
    pub spacing_mm: Option<f64>,
    /// Curve: `"tangent"` (default; each copy's up along the curve) or `"up"`. Bubbles:
    /// `"up"` (default), `"along"`, `"out"` from `centre_mm` or `"around"` it.
    pub orient: Option<String>,
    /// Bubbles: `"uniform"` (default) or `"curvature"` (smaller bubbles, and motifs, where
    /// the face bends most).
    pub bubble_field: Option<String>,
    /// Bubbles: the smallest spacing for `bubble_field = "curvature"`, mm (default half
    /// of spacing_mm).
    pub min_mm: Option<f64>,
    /// Bubbles: the seed (default 1).
    pub seed: Option<i64>,
    /// What to do with copies that run off the piece: `"error"`, `"clip"`, `"drop"` or
    /// `"fit"` (the default for a grid on a piece with an outline and for bubbles;
    /// `"error"` otherwise).
    pub off_edge: Option<String>,
    /// `"emboss"`, `"engrave"` or `"pierce"` (an outline's; a bead has none).
    pub operation: Option<String>,
    /// Emboss height, mm.
    pub height_mm: Option<f64>,
    /// Engrave depth, mm.
    pub depth_mm: Option<f64>,
    /// Rotation of every copy, degrees counter-clockwise.
    pub rotate_deg: Option<f64>,
    /// Draft of the motif walls, degrees (0 to 30): raised motifs narrow towards their
    /// top, recesses towards their floor.
    pub taper_deg: Option<f64>,
}

/// Which way bubble-packed motifs face: a direction field over the sheet, the motif's
/// up along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Direction {
    /// Upright on the face (its up across a band, up a pendant).
    Up,
    /// A quarter turn: up along the band.
    Along,
    /// Away from a point on the sheet, mm (a sunburst).
    Out(DVec2),
    /// Round a point, counter-clockwise (a wreath).
    Around(DVec2),
}

impl Direction {
    /// The motif's rotation at sheet point `at`, radians counter-clockwise from upright;
    /// on a closed band (`period` round it, mm) the point is taken the short way round.
    pub fn angle_at(self, at: DVec2, period: Option<f64>) -> f64 {
        let from = |centre: DVec2| {
            let mut d = at - centre;
            if let Some(p) = period {
                d.x -= p * (d.x / p).round();
            }
            d
        };
        match self {
            Direction::Up => 0.0,
            Direction::Along => -FRAC_PI_2,
            Direction::Out(c) | Direction::Around(c) => {
                let d = from(c);
                if d.length() < 1e-9 {
                    return 0.0;
                }
                let theta = d.y.atan2(d.x);
                if matches!(self, Direction::Out(_)) {
                    theta - FRAC_PI_2
                } else {
                    theta
                }
            }
        }
    }
}

/// How a pattern's copies are laid out on the sheet.
#[derive(Clone, Debug, PartialEq)]
pub enum Layout {
    /// `around` × `across` over the parametric bounding box.
    Grid {
        /// Copies in u.
        around: usize,
        /// Copies in v.
        across: usize,
        /// Kept from the long edges, mm.
        margin_mm: f64,
        /// Every copy moved this fraction of a pitch around.
        shift: f64,
        /// Odd rows shifted half a pitch.
        stagger: bool,
    },
    /// On a circle about a point.
    Circular {
        /// Centre on the sheet, mm.
        centre: DVec2,
        /// Copies.
        count: usize,
        /// Radius, mm.
        radius_mm: f64,
        /// First copy's polar angle, radians.
        start: f64,
        /// Facing out from the centre.
        face_out: bool,
    },
    /// Along a curve.
    Curve {
        /// The curve.
        path: Path,
        /// How many.
        spacing: Spacing,
        /// Turned to the tangent.
        tangent: bool,
    },
    /// At the centres of bubbles packed on the face, each motif scaled to its bubble:
    /// packed when the pattern is laid out ([`crate::layout::copies`]), not when the
    /// design is read (the design's `copies` is the count expected before).
    Bubbles {
        /// What was asked.
        ask: crate::pack::piece::PieceBubbles,
        /// Which way the motifs face.
        direction: Direction,
    },
}

/// What happens to copies that would run off the piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OffEdge {
    /// The design is refused, saying which copy.
    Error,
    /// The copy is cut to the piece.
    Clip,
    /// The copy is left out.
    Drop,
    /// The copy (all of a grid's cell, a whole cluster) is left out, and the report says
    /// how many: a grid on a shaped piece (a round pendant, a petalled tikka) fills its
    /// bounding box, so its corner cells fall off the outline. A grid's default there,
    /// and bubbles' (a motif that reaches past the packing's margin is left out).
    Fit,
}

/// A validated pattern.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// What it repeats: a unit or a cluster.
    pub item: Item,
    /// How it is named in messages: `heart 3 mm`, `cluster "rosette"`.
    pub what: String,
    /// The unit as written, when the item is a unit.
    pub unit: Option<UnitSpec>,
    /// The layout.
    pub layout: Layout,
    /// The operation.
    pub operation: Operation,
    /// Rotation of every copy, radians.
    pub angle: f64,
    /// Copies that run off the piece.
    pub off_edge: OffEdge,
    /// Draft of the walls, radians.
    pub taper: f64,
    /// How many copies the layout makes (each one item); for bubbles, the count
    /// expected before they are packed (the face's area over a bubble's hexagon).
    pub copies: usize,
    /// The pattern it was added for, when the design added it (a wire figure's
    /// openwork): messages name that one.
    pub added_for: Option<usize>,
}

impl Pattern {
    /// How many units the pattern places (copies × units per item); for bubbles, as
    /// many as expected.
    pub fn count(&self) -> usize {
        self.copies.saturating_mul(self.item.count())
    }
}

/// A user sketch solved with the unit's parameters, as a unit.
fn sketch_profile(
    c: &Check,
    key: &str,
    spec: &UnitSpec,
    sketch: &crate::sketch::Sketch,
) -> Result<Arc<Profile>, DesignError> {
    let size = spec.size_mm;
    if !(size.is_finite() && (units::SIZE_RANGE_MM.0..=units::SIZE_RANGE_MM.1).contains(&size)) {
        return Err(c.bad(
            &format!("{key}.size_mm"),
            size,
            &format!(
                "must be a number from {} to {} mm",
                units::SIZE_RANGE_MM.0,
                units::SIZE_RANGE_MM.1
            ),
        ));
    }
    let mut params = spec.params.clone();
    if sketch.parameters().contains_key("size_mm") {
        params.insert("size_mm".into(), size);
    }
    let solved = sketch.solve(&params).map_err(|e| {
        c.bad(
            key,
            format!("{:?}", spec.name),
            &format!("the sketch does not solve: {e}"),
        )
    })?;
    let mut profile = solved.profile;
    profile.name = spec.name.clone();
    Ok(Arc::new(profile))
}

/// Maps a unit's error to the key it came from.
pub(super) fn unit_error(c: &Check, key: &str, spec: &UnitSpec, e: UnitError) -> DesignError {
    match e {
        UnitError::Unknown(n) => c.bad(
            &format!("{key}.name"),
            format!("{n:?}"),
            &format!("known units: {}", units::names().join(", ")),
        ),
        UnitError::Size(s) => c.bad(
            &format!("{key}.size_mm"),
            s,
            &format!(
                "must be a number from {} to {} mm",
                units::SIZE_RANGE_MM.0,
                units::SIZE_RANGE_MM.1
            ),
        ),
        UnitError::UnknownParam {
            param,
            allowed,
            unit,
        } => c.bad(
            &format!("{key}.{param}"),
            spec.params.get(&param).copied().unwrap_or(f64::NAN),
            &format!("{unit} has no such parameter; {allowed}"),
        ),
        UnitError::Range {
            param,
            value,
            min,
            max,
            meaning,
            ..
        } => c.bad(
            &format!("{key}.{param}"),
            value,
            &format!("must be a number from {min} to {max} ({meaning})"),
        ),
        UnitError::Shape { unit, reason } => c.bad(key, &spec.name, &format!("{unit}: {reason}")),
    }
}

/// A unit of the library or of the design's sketches, by its spec.
pub(super) fn unit_profile(
    c: &Check,
    key: &str,
    spec: &UnitSpec,
) -> Result<Arc<Profile>, DesignError> {
    if let Some(sketch) = c.sketches.get(&spec.name) {
        return sketch_profile(c, key, spec, sketch);
    }
    let p = units::profile(spec).map_err(|e| unit_error(c, key, spec, e))?;
    Ok(Arc::new(p))
}

/// A unit of the library or of the design's sketches, by its spec, as a relief element.
pub(super) fn unit_item(c: &Check, key: &str, spec: &UnitSpec) -> Result<Item, DesignError> {
    Ok(Item::Element(Element::Relief(unit_profile(c, key, spec)?)))
}

pub(super) fn whole(
    c: &Check,
    key: &str,
    v: Option<i64>,
    max: usize,
) -> Result<usize, DesignError> {
    match v {
        None => Err(c.bad(key, "missing", &format!("a whole number from 1 to {max}"))),
        Some(n) if n < 1 || n as u64 > max as u64 => {
            Err(c.bad(key, n, &format!("a whole number from 1 to {max}")))
        }
        Some(n) => Ok(n as usize),
    }
}

pub(super) fn degrees(
    c: &Check,
    key: &str,
    v: Option<f64>,
    default: f64,
) -> Result<f64, DesignError> {
    let d = v.unwrap_or(default);
    if d.is_finite() && d.abs() <= 360.0 {
        Ok(d.to_radians())
    } else {
        Err(c.bad(key, d, "must be a number from -360 to 360 degrees"))
    }
}

pub(super) fn face(c: &Check, key: &str, v: &Option<String>) -> Result<bool, DesignError> {
    match v.as_deref() {
        None | Some("out") => Ok(true),
        Some("up") => Ok(false),
        Some(o) => Err(c.bad(key, format!("{o:?}"), "allowed: \"out\", \"up\"")),
    }
}

pub(super) fn point(c: &Check, key: &str, p: [f64; 2], limit: f64) -> Result<DVec2, DesignError> {
    if p.iter().all(|v| v.is_finite() && v.abs() <= limit) {
        Ok(DVec2::new(p[0], p[1]))
    } else {
        Err(c.bad(
            key,
            format!("[{}, {}]", p[0], p[1]),
            &format!("two numbers, each from -{limit} to {limit} mm"),
        ))
    }
}

/// Keys that only one layout or arrangement takes, refused elsewhere.
pub(super) fn only_for(
    c: &Check,
    prefix: &str,
    given: &[(&str, bool)],
    allowed: &[&str],
    what: &str,
) -> Result<(), DesignError> {
    for (k, is) in given {
        if *is && !allowed.contains(k) {
            return Err(c.bad(
                &format!("{prefix}.{k}"),
                "given",
                &format!("{what} takes {}", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}
/// What pattern `i` repeats: its unit, cluster or element, and how messages name it.
fn item_of(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    clusters: &BTreeMap<String, Arc<Cluster>>,
) -> Result<(Item, String), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    if let Some(sf) = &pf.stone {
        for (k, given) in [
            ("unit", pf.unit.is_some()),
            ("cluster", pf.cluster.is_some()),
            ("element", pf.element.is_some()),
        ] {
            if given {
                return Err(c.bad(
                    &key(k),
                    "given with stone",
                    "give one of unit, cluster, element or stone",
                ));
            }
        }
        let set = super::stones::set_of(c, &format!("pattern[{i}]"), sf, pf.setting.as_ref())?;
        let what = Element::Stone(set.clone()).name();
        return Ok((Item::Element(Element::Stone(set)), what));
    }
    if pf.setting.is_some() {
        return Err(c.bad(
            &key("setting"),
            "given without a stone",
            "a setting holds a stone: give stone = { cut = …, size_mm = … } with it",
        ));
    }
    match (&pf.unit, &pf.cluster, &pf.element) {
        (Some(u), None, None) => Ok((
            unit_item(c, &key("unit"), u)?,
            format!("{} {} mm", u.name, u.size_mm),
        )),
        (None, Some(name), None) => {
            let cl = clusters.get(name).ok_or_else(|| {
                c.bad(
                    &key("cluster"),
                    format!("{name:?}"),
                    &if clusters.is_empty() {
                        "no [[cluster]] is defined".to_string()
                    } else {
                        format!(
                            "known clusters: {}",
                            clusters.keys().cloned().collect::<Vec<_>>().join(", ")
                        )
                    },
                )
            })?;
            Ok((Item::Cluster(cl.clone()), format!("cluster {name:?}")))
        }
        (None, None, Some(e)) => {
            let e = element(c, &key("element"), e)?;
            let what = e.name();
            Ok((Item::Element(e), what))
        }
        (None, None, None) => Err(c.bad(
            &key("unit"),
            "missing",
            "give unit = { name = …, size_mm = … }, cluster = \"name\" or element = { bead = { diameter_mm = … } }",
        )),
        (u, cl, _) => {
            let given: Vec<&str> = [
                ("unit", u.is_some()),
                ("cluster", cl.is_some()),
                ("element", pf.element.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(k, _)| *k)
            .collect();
            Err(c.bad(
                &key(given[1]),
                format!("given with {}", given[0]),
                "give one of unit, cluster or element",
            ))
        }
    }
}

/// An element that is not an outline, validated (a wire with no line yet: its pattern's
/// layout gives it one, [`wire_laid`]).
pub(super) fn element(c: &Check, key: &str, e: &ElementFile) -> Result<Element, DesignError> {
    match e {
        ElementFile::Wire(w) => Ok(Element::Wire(Arc::new(super::wires::wire(
            c,
            &format!("{key}.wire"),
            w,
        )?))),
        ElementFile::Bead {
            diameter_mm,
            seat,
            raised_mm,
        } => {
            let (lo, hi) = Bead::DIAMETER_RANGE_MM;
            let d = c.in_range(&format!("{key}.bead.diameter_mm"), *diameter_mm, lo, hi)?;
            let (lo, hi) = Bead::SEAT_RANGE;
            let seat = seat.unwrap_or(Bead::DEFAULT_SEAT);
            if !(seat.is_finite() && (lo..=hi).contains(&seat)) {
                return Err(c.bad(
                    &format!("{key}.bead.seat"),
                    seat,
                    &format!("how deep the bead sits in the face, a share of its diameter from {lo} to {hi}"),
                ));
            }
            let raised_mm = c.in_range(
                &format!("{key}.bead.raised_mm"),
                raised_mm.unwrap_or(0.0),
                0.0,
                d,
            )?;
            Ok(Element::Bead(Bead {
                diameter_mm: d,
                seat,
                raised_mm,
            }))
        }
    }
}

/// A pavé's bubbles laid as their close packing, at its stones' depth: uniform only.
fn pave_laid(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    item: &Item,
    layout: Layout,
) -> Result<Layout, DesignError> {
    let Item::Element(crate::element::Element::Stone(s)) = item else {
        return Ok(layout);
    };
    if s.setting.kind != crate::stone::Kind::Pave {
        return Ok(layout);
    }
    match layout {
        Layout::Bubbles { mut ask, direction } => {
            if ask.adaptive {
                return Err(c.bad(
                    &format!("pattern[{i}].bubble_field"),
                    format!("{:?}", pf.bubble_field.as_deref().unwrap_or_default()),
                    "a pavé's stones are alike, packed at one spacing: \"uniform\"",
                ));
            }
            ask.pave_depth_mm = Some(s.setting.depth_mm(&s.stone) + s.stone.girdle_mm());
            Ok(Layout::Bubbles { ask, direction })
        }
        other => Ok(other),
    }
}

/// Validates one `[[pattern]]` (all but its operation) on `sheet`.
pub(super) fn pattern(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    clusters: &BTreeMap<String, Arc<Cluster>>,
    operation: Operation,
    piece: &crate::piece::Piece,
    tol: crate::geom::Tolerance,
) -> Result<Pattern, DesignError> {
    let sheet = &super::sheet_of(piece);
    let key = |k: &str| format!("pattern[{i}].{k}");
    let (item, what) = item_of(c, i, pf, clusters)?;
    let given = given_keys(pf);
    let Some((_, keys)) = LAYOUT_KEYS.iter().find(|(l, _)| *l == pf.layout) else {
        return Err(c.bad(
            &key("layout"),
            format!("{:?}", pf.layout),
            "allowed: \"grid\", \"circular\", \"curve\", \"bubbles\"",
        ));
    };
    only_for(
        c,
        &format!("pattern[{i}]"),
        &given,
        keys,
        &format!("layout = {:?}", pf.layout),
    )?;
    let (layout, copies) = match pf.layout.as_str() {
        "grid" => grid_layout(c, i, pf, sheet, piece.rim_mm())?,
        "circular" => circular_layout(c, i, pf, sheet)?,
        "curve" => {
            // A wire with no figure of its own runs the whole curve.
            let whole = matches!(&pf.element, Some(ElementFile::Wire(w)) if w.figure.is_none());
            let surface = piece.surface();
            let chart = crate::surface::SheetChart::of(&surface);
            let on_surface = |a: DVec2, b: DVec2| chart.distance(&surface, a, b);
            curve_layout(c, i, pf, sheet, piece.sheet_outline(), whole, &on_surface)?
        }
        _ => bubbles_layout(c, i, pf, sheet, piece)?,
    };
    let layout = pave_laid(c, i, pf, &item, layout)?;
    let (item, layout) = super::wires::wire_laid(c, i, pf, item, layout, tol)?;
    let off_edge = off_edge_of(c, i, pf, &layout, piece)?;
    Ok(Pattern {
        unit: pf.unit.clone(),
        item,
        what,
        layout,
        operation,
        angle: degrees(c, &key("rotate_deg"), pf.rotate_deg, 0.0)?,
        off_edge,
        copies,
        added_for: None,
        taper: match pf.taper_deg {
            None => 0.0,
            Some(t) if t.is_finite() && (0.0..=30.0).contains(&t) => t.to_radians(),
            Some(t) => return Err(c.bad(&key("taper_deg"), t, "a draft from 0 to 30 degrees")),
        },
    })
}
