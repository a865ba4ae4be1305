//! A `[[pattern]]`'s layout validated: a grid, a circle, a curve or bubbles, each with
//! the keys it takes, and the off-edge policy its copies get.

use glam::DVec2;

use super::patterns::{
    degrees, face, point, whole, CurveFile, Direction, Layout, OffEdge, PatternFile,
};
use super::{Check, DesignError};
use crate::pattern::{self, Path, Sheet, Spacing};

/// The keys each layout takes.
pub(super) const LAYOUT_KEYS: [(&str, &[&str]); 4] = [
    (
        "grid",
        &[
            "around",
            "across",
            "margin_mm",
            "pitch_around_mm",
            "pitch_across_mm",
            "shift_around",
            "stagger",
        ],
    ),
    (
        "circular",
        &["centre_mm", "count", "radius_mm", "start_deg", "face"],
    ),
    ("curve", &["curve", "count", "spacing_mm", "orient"]),
    (
        "bubbles",
        &[
            "spacing_mm",
            "margin_mm",
            "bubble_field",
            "min_mm",
            "seed",
            "orient",
            "centre_mm",
        ],
    ),
];

/// Which of the layouts' keys pattern `pf` gives.
pub(super) fn given_keys(pf: &PatternFile) -> [(&'static str, bool); 18] {
    [
        ("around", pf.around.is_some()),
        ("across", pf.across.is_some()),
        ("margin_mm", pf.margin_mm.is_some()),
        ("pitch_around_mm", pf.pitch_around_mm.is_some()),
        ("pitch_across_mm", pf.pitch_across_mm.is_some()),
        ("stagger", pf.stagger.is_some()),
        ("shift_around", pf.shift_around.is_some()),
        ("centre_mm", pf.centre_mm.is_some()),
        ("count", pf.count.is_some()),
        ("radius_mm", pf.radius_mm.is_some()),
        ("start_deg", pf.start_deg.is_some()),
        ("face", pf.face.is_some()),
        ("curve", pf.curve.is_some()),
        ("spacing_mm", pf.spacing_mm.is_some()),
        ("orient", pf.orient.is_some()),
        ("bubble_field", pf.bubble_field.is_some()),
        ("min_mm", pf.min_mm.is_some()),
        ("seed", pf.seed.is_some()),
    ]
}

/// What pattern `i` does with copies off the piece: as given, or by default what
/// `layout` on `piece` calls for (a grid on a shaped outline keeps the cells that fit).
pub(super) fn off_edge_of(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    layout: &Layout,
    piece: &crate::piece::Piece,
) -> Result<OffEdge, DesignError> {
    Ok(match pf.off_edge.as_deref() {
        // A grid on a shaped outline keeps the cells that fit; so does a packing (the
        // bubbles' places are the packing's, not the user's, and a motif whose reach
        // from its bubble's middle passes the margin is left out, and said).
        None if matches!(layout, Layout::Grid { .. }) && piece.sheet_domain().is_some() => {
            OffEdge::Fit
        }
        None if matches!(layout, Layout::Bubbles { .. }) => OffEdge::Fit,
        None | Some("error") => OffEdge::Error,
        Some("clip") => OffEdge::Clip,
        Some("drop") => OffEdge::Drop,
        Some("fit") => OffEdge::Fit,
        Some(o) => {
            return Err(c.bad(
                &format!("pattern[{i}].off_edge"),
                format!("{o:?}"),
                "allowed: \"error\", \"clip\", \"drop\", \"fit\"",
            ))
        }
    })
}

/// A grid: `around` × `across` copies (or by pitch), with its margin, shift and stagger;
/// and how many copies it makes. The margin by default is the piece's `rim` (its cells
/// fill the face inside the rim motifs keep clear of).
pub(super) fn grid_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
    rim: f64,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let (length, width) = (sheet.size.x, sheet.size.y);
    let around = match (pf.around, pf.pitch_around_mm) {
        (_, None) => whole(c, &key("around"), pf.around, c.limits.motifs)?,
        (None, Some(p)) => {
            let p = c.in_range(&key("pitch_around_mm"), p, 0.05, length)?;
            ((length / p).round() as usize).clamp(1, c.limits.motifs)
        }
        (Some(_), Some(_)) => {
            return Err(c.bad(
                &key("around"),
                "given with pitch_around_mm",
                "give one of around or pitch_around_mm",
            ))
        }
    };
    let mut margin = c.in_range(
        &key("margin_mm"),
        pf.margin_mm.unwrap_or(rim.min(width / 4.0)),
        0.0,
        width / 2.0 - 0.01,
    )?;
    let across = match pf.pitch_across_mm {
        None => whole(c, &key("across"), pf.across, c.limits.motifs)?,
        Some(p) => {
            let p = c.in_range(&key("pitch_across_mm"), p, 0.05, width)?;
            let fit = (((width - 2.0 * margin) / p).floor() as usize).max(1);
            let n = match pf.across {
                None => fit,
                Some(_) => whole(c, &key("across"), pf.across, fit)?,
            };
            // Rows at exactly the pitch, centred: the margin that gives it.
            margin = (width - n as f64 * p) / 2.0;
            n
        }
    };
    let stagger = pf.stagger.unwrap_or(false);
    // A sheet with ends lays its staggered (odd) rows one copy short.
    let short_rows = if stagger && !sheet.periodic_x {
        across / 2
    } else {
        0
    };
    let copies = around.saturating_mul(across) - short_rows.min(around * across);
    Ok((
        Layout::Grid {
            around,
            across,
            margin_mm: margin,
            shift: c.fraction(&key("shift_around"), pf.shift_around.unwrap_or(0.0))?,
            stagger,
        },
        copies,
    ))
}

/// A circle of copies, by default round the piece's middle; and how many.
pub(super) fn circular_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    // By default round the piece's middle (any point round a band is as central).
    let centre = middle_or(c, &key("centre_mm"), pf.centre_mm, sheet)?;
    let count = whole(c, &key("count"), pf.count, c.limits.motifs)?;
    let radius = c.in_range(
        &key("radius_mm"),
        pf.radius_mm.unwrap_or(f64::NAN),
        0.0,
        1000.0,
    )?;
    Ok((
        Layout::Circular {
            centre,
            count,
            radius_mm: radius,
            start: degrees(c, &key("start_deg"), pf.start_deg, 90.0)?,
            face_out: face(c, &key("face"), &pf.face)?,
        },
        count,
    ))
}

/// Copies along a curve, by count or arc-length spacing; and how many.
pub(super) fn curve_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
    outline: Option<Vec<DVec2>>,
    runs_whole: bool,
    on_surface: &dyn Fn(DVec2, DVec2) -> f64,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let cf = pf.curve.as_ref().ok_or_else(|| {
        c.bad(
            &key("curve"),
            "missing",
            "curve = { kind = \"line\" | \"arc\" | \"wave\" | \"spline\" | \"border\" | \"outline\" | \"spiral\" | \"scroll\", … }",
        )
    })?;
    let path = curve(c, &key("curve"), cf, sheet, outline)?;
    let spacing = match (pf.count, pf.spacing_mm) {
        (None, None) if runs_whole => Spacing::Whole,
        (count, _) if runs_whole => {
            return Err(c.bad(
                &key(if count.is_some() { "count" } else { "spacing_mm" }),
                "given",
                "a wire runs the whole curve: leave count and spacing_mm out (or give it a figure to draw at copies along the curve)",
            ))
        }
        (Some(_), None) => Spacing::Count(whole(c, &key("count"), pf.count, c.limits.motifs)?),
        (None, Some(s)) => Spacing::Pitch(c.in_range(&key("spacing_mm"), s, 0.05, 10_000.0)?),
        _ => {
            return Err(c.bad(
                &key("count"),
                "count and spacing_mm",
                "give one of count or spacing_mm",
            ))
        }
    };
    let tangent = match pf.orient.as_deref() {
        None | Some("tangent") => true,
        Some("up") => false,
        Some(o) => {
            return Err(c.bad(
                &key("orient"),
                format!("{o:?}"),
                "allowed: \"tangent\", \"up\"",
            ))
        }
    };
    let copies = match spacing {
        Spacing::Count(n) => n,
        Spacing::Whole => 1,
        Spacing::Pitch(p) => {
            // Measured on the surface, as the layout spaces them.
            let length = pattern::path_length(&path, on_surface);
            let n = length / p;
            if n > c.limits.motifs as f64 {
                return Err(c.bad(
                    &key("spacing_mm"),
                    p,
                    &format!("the curve is {length:.1} mm long: that would be {n:.0} copies, more than the limit of {} (raise it with --max-motifs)", c.limits.motifs),
                ));
            }
            (if path.wraps() { n.round() } else { n.floor() }).max(1.0) as usize
        }
    };
    Ok((
        Layout::Curve {
            path,
            spacing,
            tangent,
        },
        copies,
    ))
}

/// Which way pattern `i`'s bubble-packed motifs face, and round which centre.
pub(super) fn bubble_direction(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<Direction, DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let direction = match pf.orient.as_deref() {
        None | Some("up") => Direction::Up,
        Some("along") => Direction::Along,
        Some(o @ ("out" | "around")) => {
            let centre = point(
                c,
                &key("centre_mm"),
                pf.centre_mm
                    .unwrap_or([sheet.size.x / 2.0, sheet.size.y / 2.0]),
                10_000.0,
            )?;
            if o == "out" {
                Direction::Out(centre)
            } else {
                Direction::Around(centre)
            }
        }
        Some(o) => {
            return Err(c.bad(
                &key("orient"),
                format!("{o:?}"),
                "allowed for bubbles: \"up\", \"along\", \"out\", \"around\"",
            ))
        }
    };
    if pf.centre_mm.is_some() && !matches!(direction, Direction::Out(_) | Direction::Around(_)) {
        return Err(c.bad(
            &key("centre_mm"),
            "given",
            "centre_mm is for orient = \"out\" or \"around\"",
        ));
    }
    Ok(direction)
}

/// Bubbles packed on the face (packed by the layout stage; here the ask is checked and its count estimated).
pub(super) fn bubbles_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
    piece: &crate::piece::Piece,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let short = sheet.size.x.min(sheet.size.y);
    let spacing = c.in_range(
        &key("spacing_mm"),
        pf.spacing_mm.ok_or_else(|| {
            c.bad(
                &key("spacing_mm"),
                "missing",
                "the bubbles' centre-to-centre spacing in mm",
            )
        })?,
        0.3,
        short / 2.0,
    )?;
    let adaptive = match pf.bubble_field.as_deref() {
        None | Some("uniform") => false,
        Some("curvature") => true,
        Some(other) => {
            return Err(c.bad(
                &key("bubble_field"),
                format!("{other:?}"),
                "allowed: \"uniform\", \"curvature\"",
            ))
        }
    };
    if pf.min_mm.is_some() && !adaptive {
        return Err(c.bad(
            &key("min_mm"),
            "given",
            "min_mm is for bubble_field = \"curvature\"",
        ));
    }
    // Only a curvature field has a smallest spacing; its default stays within
    // range for fine spacings (0.3 mm bubbles get 0.2, not an error about a key
    // never given).
    let min_mm = if adaptive {
        c.in_range(
            &key("min_mm"),
            pf.min_mm.unwrap_or((spacing / 2.0).max(0.2).min(spacing)),
            0.2,
            spacing,
        )?
    } else {
        spacing
    };
    let margin_mm = c.in_range(
        &key("margin_mm"),
        pf.margin_mm.unwrap_or(0.6 * spacing),
        0.0,
        short / 2.0 - 0.01,
    )?;
    let seed = match pf.seed {
        None => 1,
        Some(s) if s >= 0 => s as u64,
        Some(s) => return Err(c.bad(&key("seed"), s, "a whole number ≥ 0")),
    };
    // The count before the work: the face's area over a hexagon of the smallest
    // spacing.
    let estimate = crate::pack::expected_count(
        sheet.size.x * sheet.size.y,
        if adaptive { min_mm } else { spacing },
    );
    if estimate > c.limits.motifs as f64 {
        return Err(c.bad(
            &key("spacing_mm"),
            spacing,
            &format!("about {estimate:.0} bubbles, more than the limit of {} motifs: use a larger spacing (or raise the limit with --max-motifs)", c.limits.motifs),
        ));
    }
    let ask = crate::pack::piece::PieceBubbles {
        spacing_mm: spacing,
        adaptive,
        min_mm,
        margin_mm,
        seed,
        pave_depth_mm: None,
    };
    let direction = bubble_direction(c, i, pf, sheet)?;
    // The face as a packing domain (its margins checked); the packing itself is
    // the layout's work.
    crate::pack::piece::domain_of(piece, &ask).map_err(|why| match pf.margin_mm {
        Some(_) => c.bad(&key("margin_mm"), margin_mm, &why),
        // The margin by default is 0.6 × the spacing: the spacing moved it.
        None => c.bad(
            &key("spacing_mm"),
            spacing,
            &format!("{why} (the margin by default is 0.6 × spacing_mm)"),
        ),
    })?;
    Ok((
        Layout::Bubbles { ask, direction },
        estimate.round() as usize,
    ))
}

pub(super) fn curve(
    c: &Check,
    key: &str,
    cf: &CurveFile,
    sheet: &Sheet,
    outline: Option<Vec<DVec2>>,
) -> Result<Path, DesignError> {
    const FAR: f64 = 10_000.0;
    let width = sheet.size.y;
    Ok(match cf {
        CurveFile::Line { from_mm, to_mm } => {
            let (from, to) = (
                point(c, &format!("{key}.from_mm"), *from_mm, FAR)?,
                point(c, &format!("{key}.to_mm"), *to_mm, FAR)?,
            );
            if from.distance(to) < 0.01 {
                return Err(c.bad(
                    &format!("{key}.to_mm"),
                    format!("[{}, {}]", to.x, to.y),
                    "the line needs two distinct ends",
                ));
            }
            Path::Line { from, to }
        }
        CurveFile::Arc {
            centre_mm,
            radius_mm,
            start_deg,
            end_deg,
        } => Path::Arc {
            centre: point(c, &format!("{key}.centre_mm"), *centre_mm, FAR)?,
            radius: c.in_range(&format!("{key}.radius_mm"), *radius_mm, 0.01, FAR)?,
            start: degrees(c, &format!("{key}.start_deg"), Some(*start_deg), 0.0)?,
            end: degrees(c, &format!("{key}.end_deg"), Some(*end_deg), 0.0)?,
        },
        CurveFile::Wave {
            amplitude_mm,
            waves,
            phase_deg,
            y_mm,
        } => {
            if !sheet.periodic_x {
                return Err(c.bad(
                    key,
                    "\"wave\"",
                    "a wave runs round a piece that closes on itself (a bangle)",
                ));
            }
            Path::Wave {
                y: c.in_range(
                    &format!("{key}.y_mm"),
                    y_mm.unwrap_or(width / 2.0),
                    0.0,
                    width,
                )?,
                amplitude: c.in_range(&format!("{key}.amplitude_mm"), *amplitude_mm, 0.0, width)?,
                waves: whole(c, &format!("{key}.waves"), Some(*waves), 1000)? as u32,
                phase: degrees(c, &format!("{key}.phase_deg"), *phase_deg, 0.0)?,
                length: sheet.size.x,
            }
        }
        CurveFile::Spline { points_mm } => {
            if !(2..=1000).contains(&points_mm.len()) {
                return Err(c.bad(
                    &format!("{key}.points_mm"),
                    format!("{} points", points_mm.len()),
                    "from 2 to 1000 points",
                ));
            }
            let points = points_mm
                .iter()
                .enumerate()
                .map(|(j, p)| point(c, &format!("{key}.points_mm[{j}]"), *p, FAR))
                .collect::<Result<Vec<_>, _>>()?;
            Path::Spline { points }
        }
        CurveFile::Outline { .. } | CurveFile::Spiral { .. } | CurveFile::Scroll { .. } => {
            figure(c, key, cf, sheet)?
        }
        CurveFile::Border { edge, offset_mm } => {
            border(c, key, edge.as_deref(), *offset_mm, sheet, outline)?
        }
    })
}

/// A border `offset_mm` in from a band's lower or upper `edge`, or from the `outline` of a
/// piece that has one.
fn border(
    c: &Check,
    key: &str,
    edge: Option<&str>,
    offset_mm: f64,
    sheet: &Sheet,
    outline: Option<Vec<DVec2>>,
) -> Result<Path, DesignError> {
    let width = sheet.size.y;
    if let Some(outline) = outline {
        if let Some(e) = edge {
            return Err(c.bad(
                &format!("{key}.edge"),
                format!("{e:?}"),
                "a border on a piece with an outline follows the outline all round: leave edge out (it is for a band's \"lower\" or \"upper\" edge)",
            ));
        }
        let (lo, hi) = crate::geom::bounds(&outline);
        let reach = 0.5 * (hi - lo).min_element();
        let off = c.in_range(&format!("{key}.offset_mm"), offset_mm, 0.0, reach)?;
        let points = crate::geom::inset_largest(&outline, off);
        if points.len() < 3 {
            return Err(c.bad(
                &format!("{key}.offset_mm"),
                off,
                "the outline drawn in so far leaves nothing to run round: a smaller offset_mm",
            ));
        }
        return Ok(Path::Polyline {
            points,
            closed: true,
        });
    }
    if !sheet.periodic_x {
        return Err(c.bad(
            key,
            "\"border\"",
            "a border runs round a band's edge or a piece's outline, and this piece has neither",
        ));
    }
    let off = c.in_range(&format!("{key}.offset_mm"), offset_mm, 0.0, width)?;
    let y = match edge {
        Some("lower") => off,
        Some("upper") => width - off,
        Some(o) => {
            return Err(c.bad(
                &format!("{key}.edge"),
                format!("{o:?}"),
                "allowed: \"lower\", \"upper\"",
            ))
        }
        None => {
            return Err(c.bad(
                &format!("{key}.edge"),
                "missing",
                "a border on a piece that closes round on itself (a band, a ring, a jhumka's or a revolved piece's wall) runs along one of its edges: edge = \"lower\" or \"upper\"",
            ))
        }
    };
    Ok(Path::Border {
        y,
        length: sheet.size.x,
    })
}

/// The point `key` gives, or the sheet's middle (a band's: where its seam crosses its
/// middle line).
fn middle_or(
    c: &Check,
    key: &str,
    given: Option<[f64; 2]>,
    sheet: &Sheet,
) -> Result<DVec2, DesignError> {
    match given {
        Some(p) => point(c, key, p, 10_000.0),
        None if sheet.periodic_x => Ok(DVec2::new(0.0, 0.5 * sheet.size.y)),
        None => Ok(0.5 * sheet.size),
    }
}

/// A figure drawn as a curve: a unit's outline, a spiral or an S-scroll.
fn figure(c: &Check, key: &str, cf: &CurveFile, sheet: &Sheet) -> Result<Path, DesignError> {
    const FAR: f64 = 10_000.0;
    // Followed as closely as a unit's outline is for a stone cut to it.
    let tol = crate::geom::Tolerance::new(0.005).unwrap_or_default();
    Ok(match cf {
        CurveFile::Outline {
            unit,
            centre_mm,
            rotate_deg,
        } => {
            let profile = super::patterns::unit_profile(c, &format!("{key}.unit"), unit)?;
            let at = middle_or(c, &format!("{key}.centre_mm"), *centre_mm, sheet)?;
            let turn =
                DVec2::from_angle(degrees(c, &format!("{key}.rotate_deg"), *rotate_deg, 0.0)?);
            let points = profile
                .outline(tol)
                .points
                .iter()
                .map(|p| at + turn.rotate(*p))
                .collect();
            Path::Polyline {
                points,
                closed: true,
            }
        }
        CurveFile::Spiral {
            centre_mm,
            inner_mm,
            outer_mm,
            turns,
            start_deg,
            clockwise,
        } => {
            let at = middle_or(c, &format!("{key}.centre_mm"), *centre_mm, sheet)?;
            let inner = c.in_range(&format!("{key}.inner_mm"), *inner_mm, 0.0, FAR)?;
            let outer = c.in_range(&format!("{key}.outer_mm"), *outer_mm, 0.01, FAR)?;
            if (outer - inner).abs() < 0.01 {
                return Err(c.bad(
                    &format!("{key}.outer_mm"),
                    outer,
                    "a spiral's outer radius must differ from its inner_mm",
                ));
            }
            let turns = c.in_range(&format!("{key}.turns"), *turns, 0.1, 50.0)?;
            let start = degrees(c, &format!("{key}.start_deg"), *start_deg, 0.0)?;
            Path::Polyline {
                points: pattern::spiral(
                    at,
                    (inner, outer),
                    turns,
                    start,
                    clockwise.unwrap_or(false),
                    tol,
                ),
                closed: false,
            }
        }
        CurveFile::Scroll {
            centre_mm,
            size_mm,
            turns,
            rotate_deg,
        } => {
            let at = middle_or(c, &format!("{key}.centre_mm"), *centre_mm, sheet)?;
            let size = c.in_range(&format!("{key}.size_mm"), *size_mm, 0.5, FAR)?;
            let turns = c.in_range(&format!("{key}.turns"), *turns, 0.25, 10.0)?;
            let angle = degrees(c, &format!("{key}.rotate_deg"), *rotate_deg, 0.0)?;
            Path::Polyline {
                points: pattern::scroll(at, size, turns, angle, tol),
                closed: false,
            }
        }
        _ => unreachable!("figure() is called for outlines, spirals and scrolls"),
    })
}
