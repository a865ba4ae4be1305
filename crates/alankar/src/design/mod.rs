//! The design file: its TOML schema, and its validation into a [`Design`] whose every
//! value is known good, with errors that name the file, the key, the value and what is
//! allowed.
//!
//! Uses [`crate::units`], [`crate::piece`], [`crate::metal`] and [`crate::geom`].

use std::path::Path;

use serde::Deserialize;

use crate::geom::Tolerance;
use crate::metal::{self, Metal};
use crate::piece::{self, Bangle, Piece};
use crate::surface::Surface;
mod files;
mod patterns;

pub use files::{read_regular, SketchFiles, SketchText, MAX_DESIGN_BYTES, MAX_SKETCH_BYTES};
pub use patterns::{ClusterFile, CurveFile, Layout, OffEdge, Pattern, PatternFile, RingFile};

use crate::cluster::Item;
use crate::pattern::Sheet;
use crate::units::{Profile, UnitSpec};

/// The most motifs one design may place, unless raised ([`Limits`]).
pub const MAX_FEATURES: usize = 100_000;
/// The most triangles a design may be estimated to need, unless raised ([`Limits`]).
pub const MAX_TRIANGLES: usize = 8_000_000;
/// The most memory a build may be estimated to need, MB, unless raised ([`Limits`]).
pub const MAX_MEMORY_MB: usize = 8_000;
/// Peak memory per estimated triangle, bytes, over a fixed [`BASE_MEMORY_MB`]: measured
/// with `/usr/bin/time -v` on the bundled designs (the 432-motif Fig. 3 bangle peaks at
/// 160 MB for 81 k estimated triangles, ~2 KB each; the 48-heart bangle 37 MB for 26 k;
/// the US 7 ring 65 MB for 74 k), rounded up.
pub const BYTES_PER_TRIANGLE: usize = 2_500;
/// Memory any build needs, MB (the program, the plain piece's tables).
pub const BASE_MEMORY_MB: usize = 16;

/// How much work a design may ask for, checked before any is done. The defaults keep a
/// build within a workstation's memory; a caller raises them deliberately (the CLI's
/// `--max-motifs`, `--max-triangles`, `--max-memory-mb`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Motifs placed in all, bubbles included.
    pub motifs: usize,
    /// Triangles the finished solid is estimated to need.
    pub triangles: usize,
    /// Memory the build is estimated to need, MB.
    pub memory_mb: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            motifs: MAX_FEATURES,
            triangles: MAX_TRIANGLES,
            memory_mb: MAX_MEMORY_MB,
        }
    }
}

/// What validation estimated a design will need, for the limits and the report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Estimate {
    /// Motifs placed.
    pub motifs: usize,
    /// Triangles of the motifs and the plain piece, roughly (the finished solid has up to
    /// ~2.5× as many, where booleans split them).
    pub triangles: usize,
    /// Peak memory of the build, MB.
    pub memory_mb: usize,
}

/// A design file as written. Unknown keys are refused.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// The piece.
    pub piece: PieceFile,
    /// Named clusters of units.
    #[serde(default)]
    pub cluster: Vec<ClusterFile>,
    /// Patterns of motifs on it.
    #[serde(default)]
    pub pattern: Vec<PatternFile>,
    /// Build settings.
    #[serde(default)]
    pub build: BuildFile,
    /// User sketches, each usable as a unit by its name.
    #[serde(default)]
    pub sketch: Vec<SketchRef>,
}

/// `[piece]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PieceFile {
    /// `"bangle"` (or `"kada"`) or `"ring"`.
    pub kind: String,
    /// An Indian bangle size, `"2-6"`; a ring size, `"US 7"`, `"UK N1/2"`, `"IN 14"`,
    /// `"ISO 54"`.
    pub size: Option<String>,
    /// Or the inner diameter directly, mm.
    pub inner_diameter_mm: Option<f64>,
    /// Band width, mm (bangles and rings).
    pub width_mm: Option<f64>,
    /// Wall thickness, mm.
    pub thickness_mm: f64,
    /// Metal key, `"22k"`; default 22k.
    pub metal: Option<String>,
    /// A bangle's cross-section: `"flat"` (default), `"comfort"`, `"d"` or `"round"`.
    pub section: Option<String>,
    /// Pendant: the plate's outline, a unit (`{ name = "bund", size_mm = 24 }`).
    pub outline: Option<UnitSpec>,
    /// Plate: its height, mm (its width is width_mm).
    pub height_mm: Option<f64>,
    /// Pendant: how far the face rises at its centre above the rim, mm.
    pub dome_mm: Option<f64>,
    /// Pendant: the bail's inner diameter, mm (0 for none; default 2.5); earring: its loop.
    pub bail_mm: Option<f64>,
    /// Earring: `"jhumka"` (the bell; default).
    pub style: Option<String>,
    /// Earring: the bell's outer profile, points [r, z] in mm from the top (r = 0) to the
    /// rim.
    pub profile_mm: Option<Vec<[f64; 2]>>,
    /// Ring: wall thickness at the edges, mm (default 0.6 × thickness).
    pub edge_mm: Option<f64>,
    /// Ring: how far the bore's edges stand off the finger, mm (default 0.15 × thickness).
    pub comfort_mm: Option<f64>,
    /// Ring: how far a raised top's crown stands above the band, mm (default none).
    pub top_mm: Option<f64>,
    /// Ring: the raised top's width round the band at half its rise, mm (default 8).
    pub top_width_mm: Option<f64>,
    /// NURBS patch: the control net, rows (along u) of points [x, y, z] in mm (along v).
    pub control_mm: Option<Vec<Vec<[f64; 3]>>>,
    /// NURBS patch: a weight per control point (default all 1).
    pub weights: Option<Vec<Vec<f64>>>,
    /// NURBS patch: the degree [u, v] (default 3, or one less than the points along it).
    pub degree: Option<[usize; 2]>,
}

/// One `[[sketch]]`: a sketch file that becomes a unit called `name`; its parameters
/// are the unit's (`size_mm` is passed to the sketch's own `size_mm` when it has one).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SketchRef {
    /// The unit name it is used by.
    pub name: String,
    /// The sketch file, relative to the design file.
    pub file: String,
}

/// `[build]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildFile {
    /// Chordal tolerance, mm (default 0.01).
    pub tolerance_mm: Option<f64>,
    /// How the piece will be made: `"resin"`, `"gold-cast"`, `"silver-cast"` (default:
    /// by the metal).
    pub process: Option<String>,
    /// Override the process's thinnest wall, mm.
    pub min_wall_mm: Option<f64>,
    /// Override the process's narrowest opening, mm.
    pub min_feature_mm: Option<f64>,
    /// Override the process's lowest embossed detail, mm.
    pub min_relief_mm: Option<f64>,
    /// Casting shrinkage allowance: the file is scaled up by this (1.00–1.03).
    pub shrinkage: Option<f64>,
}

/// What a motif does to the piece.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum Operation {
    /// Raise the motif `height_mm` above the surface (union).
    Emboss {
        /// mm.
        height_mm: f64,
    },
    /// Cut the motif `depth_mm` into the surface (difference).
    Engrave {
        /// mm.
        depth_mm: f64,
    },
    /// Cut the motif through the wall (jaali).
    Pierce,
}

/// A validated design: every value in range.
#[derive(Clone, Debug)]
pub struct Design {
    /// The piece.
    pub piece: Piece,
    /// Its metal.
    pub metal: Metal,
    /// The patterns, in file order.
    pub patterns: Vec<Pattern>,
    /// How many `[[cluster]]`s the file defines.
    pub clusters_defined: usize,
    /// The process the piece is checked against.
    pub process: crate::process::Process,
    /// The scale the written file gets for casting shrinkage (1 = none).
    pub shrinkage: f64,
    /// The chordal tolerance.
    pub tolerance: Tolerance,
    /// The work validation estimated, within the limits it was given.
    pub estimate: Estimate,
}

impl Design {
    /// The sheet patterns are laid on: the outer face unrolled, its circumference by its
    /// width, closed round the circumference.
    pub fn sheet(&self) -> Sheet {
        sheet_of(&self.piece)
    }
}

fn sheet_of(piece: &Piece) -> Sheet {
    let surface = piece.surface();
    let chart = crate::surface::SheetChart::of(&surface);
    Sheet {
        size: glam::DVec2::new(chart.mm_per_u, chart.mm_per_v),
        periodic_x: surface.domain().periodic_u,
    }
}

/// Bad input: the file could not be read, parsed or validated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The file could not be read.
    #[error("{file}: cannot read the design: {message}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
    /// Not TOML, or a key the schema does not have, or a value of the wrong type.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's account, with line and column.
        message: String,
    },
    /// A value out of range or not allowed.
    #[error("{file}: {key} = {value}: {allowed}")]
    Invalid {
        /// The file.
        file: String,
        /// The key, as a path (`pattern[0].unit.size_mm`).
        key: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

/// Reads and validates the design at `path`, within the default [`Limits`].
pub fn load(path: &Path) -> Result<Design, DesignError> {
    load_within(path, Limits::default())
}

/// Reads and validates the design at `path` within `limits`.
pub fn load_within(path: &Path, limits: Limits) -> Result<Design, DesignError> {
    let file = path.display().to_string();
    let text = read_regular(path, MAX_DESIGN_BYTES).map_err(|message| DesignError::Read {
        file: file.clone(),
        message,
    })?;
    parse_within(&text, &file, limits)
}

/// Parses and validates design text within the default [`Limits`]; `file` names it in
/// errors.
pub fn parse(text: &str, file: &str) -> Result<Design, DesignError> {
    parse_within(text, file, Limits::default())
}

/// Parses and validates design text within `limits`, its sketches read beside `file`.
pub fn parse_within(text: &str, file: &str, limits: Limits) -> Result<Design, DesignError> {
    parse_with(text, file, limits, &SketchFiles::beside(Path::new(file)))
}

/// Parses and validates design text within `limits`, its sketches taken from `files`
/// only (a server passes what came with the request, never the paths the text names).
pub fn parse_with(
    text: &str,
    file: &str,
    limits: Limits,
    files: &SketchFiles,
) -> Result<Design, DesignError> {
    let raw: DesignFile = toml::from_str(text).map_err(|e| DesignError::Parse {
        file: file.to_string(),
        message: one_line_each(&e.to_string()),
    })?;
    // Serde takes the first elements of a fixed-size array and drops the rest: refuse
    // them instead (`centre_mm = [12, 12, 99]` is a mistake, not a point).
    if let Ok(table) = text.parse::<toml::Table>() {
        fixed_lengths(&toml::Value::Table(table), "", file)?;
    }
    validate_with(&raw, file, limits, files)
}

/// A parser's message with each line cut to a readable length (a 10 MB key is quoted as
/// its first few words, not whole).
fn one_line_each(message: &str) -> String {
    const MOST: usize = 160;
    message
        .trim_end()
        .lines()
        .map(|l| quoted(l, MOST))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `text` cut to its first `most` characters, marked `…` where cut.
fn quoted(text: &str, most: usize) -> String {
    if text.chars().count() > most {
        format!("{}…", text.chars().take(most).collect::<String>())
    } else {
        text.to_string()
    }
}

/// The arrays whose length the schema fixes: the key, how deep in arrays its points lie,
/// how many numbers each point has, and what they are.
const FIXED_ARRAYS: &[(&str, usize, usize, &str)] = &[
    ("centre_mm", 0, 2, "[x, y] in mm"),
    ("pitch_mm", 0, 2, "[x, y] in mm"),
    ("from_mm", 0, 2, "[x, y] in mm"),
    ("to_mm", 0, 2, "[x, y] in mm"),
    ("degree", 0, 2, "[along u, along v]"),
    ("points_mm", 1, 2, "[x, y] in mm"),
    ("profile_mm", 1, 2, "[r, z] in mm"),
    ("control_mm", 2, 3, "[x, y, z] in mm"),
];

/// Refuses a fixed-size array of the wrong length anywhere in `v` (at `path`).
fn fixed_lengths(v: &toml::Value, path: &str, file: &str) -> Result<(), DesignError> {
    let at = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                match FIXED_ARRAYS.iter().find(|f| f.0 == k) {
                    Some(&(_, depth, n, what)) => points(x, &at(k), depth, n, what, file)?,
                    None => fixed_lengths(x, &at(k), file)?,
                }
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                fixed_lengths(x, &format!("{path}[{i}]"), file)?;
            }
        }
        _ => {}
    }
    Ok(())
}

/// Refuses a point of `x` (at `depth` arrays down) that has not `n` numbers.
fn points(
    x: &toml::Value,
    key: &str,
    depth: usize,
    n: usize,
    what: &str,
    file: &str,
) -> Result<(), DesignError> {
    let Some(a) = x.as_array() else {
        return Ok(()); // not an array at all: serde says so, with the line
    };
    if depth > 0 {
        for (i, y) in a.iter().enumerate() {
            points(y, &format!("{key}[{i}]"), depth - 1, n, what, file)?;
        }
        return Ok(());
    }
    if a.len() == n {
        return Ok(());
    }
    let shown = quoted(&x.to_string(), 60);
    let count = ["no", "one", "two", "three"]
        .get(n)
        .copied()
        .unwrap_or("several");
    Err(DesignError::Invalid {
        file: file.to_string(),
        key: key.to_string(),
        value: shown,
        allowed: format!("must be {count} numbers, {what} (it has {})", a.len()),
    })
}

struct Check<'a> {
    file: &'a str,
    limits: Limits,
    /// The design's own sketches, by unit name.
    sketches: std::collections::BTreeMap<String, crate::sketch::Sketch>,
}

impl Check<'_> {
    fn bad(&self, key: &str, value: impl std::fmt::Display, allowed: &str) -> DesignError {
        // A value is quoted, not echoed: a name of a million letters shows as its start.
        DesignError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value: quoted(&value.to_string(), 80),
            allowed: allowed.to_string(),
        }
    }

    fn fraction(&self, key: &str, v: f64) -> Result<f64, DesignError> {
        if v.is_finite() && (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(self.bad(
                key,
                v,
                "must be a number from 0 to 1 (a fraction of the pitch)",
            ))
        }
    }

    /// Refuses a design whose estimated triangles, or the memory they need, pass the
    /// limits; `key` and `value` name what brought it there.
    fn within_work(&self, key: &str, value: &str, triangles: usize) -> Result<(), DesignError> {
        let memory = memory_mb(triangles);
        if triangles > self.limits.triangles {
            return Err(self.bad(
                key,
                value,
                &format!(
                    "the design would need about {triangles} triangles (~{memory} MB); the limit is {} (raise it with --max-triangles): use fewer motifs or a coarser build.tolerance_mm",
                    self.limits.triangles
                ),
            ));
        }
        if memory > self.limits.memory_mb {
            return Err(self.bad(
                key,
                value,
                &format!(
                    "the build would need about {memory} MB of memory ({triangles} triangles); the limit is {} MB (raise it with --max-memory-mb): use fewer motifs or a coarser build.tolerance_mm",
                    self.limits.memory_mb
                ),
            ));
        }
        Ok(())
    }

    fn in_range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64, DesignError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.bad(
                key,
                shown(v),
                &format!("must be a number from {} to {} mm", shown(lo), shown(hi)),
            ))
        }
    }
}

/// A number as a message shows it: to a millionth, so a bound worked out as
/// 0.8999999999999999 reads 0.9 (a value the user wrote reads as written).
fn shown(x: f64) -> f64 {
    if x.is_finite() && x.abs() < 1e9 {
        (x * 1e6).round() / 1e6
    } else {
        x
    }
}

/// Validates a parsed design file within the default [`Limits`].
pub fn validate(raw: &DesignFile, file: &str) -> Result<Design, DesignError> {
    validate_within(raw, file, Limits::default())
}

/// Validates a parsed design file within `limits`, its sketches read beside `file`.
pub fn validate_within(
    raw: &DesignFile,
    file: &str,
    limits: Limits,
) -> Result<Design, DesignError> {
    validate_with(raw, file, limits, &SketchFiles::beside(Path::new(file)))
}

/// Validates a parsed design file within `limits`, its sketches taken from `files`.
pub fn validate_with(
    raw: &DesignFile,
    file: &str,
    limits: Limits,
    files: &SketchFiles,
) -> Result<Design, DesignError> {
    let mut c = Check {
        file,
        limits,
        sketches: Default::default(),
    };
    for (i, r) in raw.sketch.iter().enumerate() {
        let key = format!("sketch[{i}]");
        if crate::units::lookup(&r.name).is_some() {
            return Err(c.bad(
                &format!("{key}.name"),
                format!("{:?}", r.name),
                "is a library unit's name; give the sketch a name of its own",
            ));
        }
        let read = files
            .read(&r.file)
            .map_err(|why| c.bad(&format!("{key}.file"), format!("{:?}", r.file), &why))?;
        let sketch = crate::sketch::Sketch::parse(&read.text, &read.shown).map_err(|e| {
            c.bad(
                &format!("{key}.file"),
                format!("{:?}", r.file),
                &e.to_string(),
            )
        })?;
        if c.sketches.insert(r.name.clone(), sketch).is_some() {
            return Err(c.bad(
                &format!("{key}.name"),
                format!("{:?}", r.name),
                "each sketch needs its own name",
            ));
        }
    }
    let c = c;
    let p = &raw.piece;
    if matches!(p.kind.as_str(), "plate" | "necklace-segment") {
        return validate_rest(&c, raw, plate(&c, p)?);
    }
    if matches!(p.kind.as_str(), "pendant" | "tikka") {
        return validate_rest(&c, raw, pendant(&c, p)?);
    }
    if matches!(p.kind.as_str(), "earring" | "jhumka" | "revolved") {
        return validate_rest(&c, raw, earring(&c, p)?);
    }
    if p.kind == "nurbs" {
        return validate_rest(&c, raw, patch(&c, p)?);
    }
    takes_only(&c, p, &["size", "inner_diameter_mm", "width_mm", "section", "edge_mm", "comfort_mm", "top_mm", "top_width_mm"], "outline, dome_mm, bail_mm, profile_mm, style and height_mm shape pendants, plates and earrings, not bands")?;
    let is_ring = match p.kind.as_str() {
        "bangle" | "kada" => false,
        "ring" => true,
        other => {
            return Err(c.bad(
                "piece.kind",
                format!("{other:?}"),
                "allowed: \"bangle\", \"kada\", \"ring\", \"pendant\", \"tikka\", \"earring\", \"plate\", \"revolved\", \"nurbs\"",
            ))
        }
    };
    if !is_ring && (p.edge_mm.is_some() || p.comfort_mm.is_some()) {
        return Err(c.bad(
            if p.edge_mm.is_some() {
                "piece.edge_mm"
            } else {
                "piece.comfort_mm"
            },
            "given",
            "edge_mm and comfort_mm shape a ring's band; a bangle takes width_mm and thickness_mm",
        ));
    }
    if !is_ring && (p.top_mm.is_some() || p.top_width_mm.is_some()) {
        return Err(c.bad(
            "piece.top_mm",
            "given",
            "a raised top (top_mm, top_width_mm) is a ring's; a bangle's band is even all round",
        ));
    }
    let section = p.section.as_deref().unwrap_or("flat");
    if is_ring && p.section.is_some() {
        return Err(c.bad(
            "piece.section",
            format!("{section:?}"),
            "a ring's section is comfort-fit, shaped by edge_mm and comfort_mm",
        ));
    }
    if !["flat", "comfort", "d", "round"].contains(&section) {
        return Err(c.bad(
            "piece.section",
            format!("{section:?}"),
            "allowed: \"flat\", \"comfort\", \"d\", \"round\"",
        ));
    }
    let inner = match (&p.size, p.inner_diameter_mm) {
        (Some(_), Some(_)) => {
            return Err(c.bad(
                "piece.size",
                "given with inner_diameter_mm",
                "give one of size or inner_diameter_mm",
            ))
        }
        (None, None) => {
            return Err(c.bad(
                "piece.size",
                "missing",
                "give size (e.g. \"2-6\") or inner_diameter_mm",
            ))
        }
        (Some(s), None) if is_ring => piece::ring_size_mm(s)
            .ok_or_else(|| c.bad("piece.size", format!("{s:?}"), piece::RING_SIZES))?,
        (Some(s), None) => piece::bangle_size_mm(s)
            .ok_or_else(|| c.bad("piece.size", format!("{s:?}"), piece::BANGLE_SIZES))?,
        (None, Some(d)) if is_ring => c.in_range("piece.inner_diameter_mm", d, 10.0, 30.0)?,
        (None, Some(d)) => c.in_range("piece.inner_diameter_mm", d, 30.0, 120.0)?,
    };
    let (max_width, max_thickness) = if is_ring { (30.0, 5.0) } else { (80.0, 10.0) };
    let width = c.in_range(
        "piece.width_mm",
        p.width_mm
            .ok_or_else(|| c.bad("piece.width_mm", "missing", "the band's width in mm"))?,
        1.0,
        max_width,
    )?;
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, max_thickness)?;
    let piece = if is_ring || section == "comfort" || section == "d" {
        let default_comfort = if section == "d" {
            0.0
        } else {
            0.15 * thickness
        };
        let edge = c.in_range(
            "piece.edge_mm",
            // The default, 0.6 of the thickness, no less than the least allowed (a band
            // 0.3 mm thick gets 0.2 mm, not an error naming a key it never gave).
            p.edge_mm.unwrap_or((0.6 * thickness).max(0.2)),
            0.2,
            thickness,
        )?;
        // The default stays within what the band allows (a ring 1.2 mm wide and 2.5 mm
        // thick gets 0.3 mm, not an error naming a key it never gave).
        let most_comfort = (edge - 0.1).max(0.0).min(width / 4.0);
        let comfort = c.in_range(
            "piece.comfort_mm",
            p.comfort_mm.unwrap_or(default_comfort.min(most_comfort)),
            0.0,
            most_comfort,
        )?;
        let mut band = piece::Ring {
            inner_diameter_mm: inner,
            width_mm: width,
            thickness_mm: thickness,
            edge_mm: edge,
            comfort_mm: comfort,
            top: piece::RaisedTop::default(),
        };
        if let Some(rise) = p.top_mm {
            let rise = c.in_range("piece.top_mm", rise, 0.2, (2.0 * thickness).min(4.0))?;
            let outer = inner / 2.0 + thickness;
            let wide = c.in_range(
                "piece.top_width_mm",
                p.top_width_mm.unwrap_or(8.0),
                2.0,
                std::f64::consts::PI * outer,
            )?;
            band.top = piece::RaisedTop {
                rise_mm: rise,
                power: piece::RaisedTop::power_for_width(wide, outer),
            };
        } else if p.top_width_mm.is_some() {
            return Err(c.bad(
                "piece.top_width_mm",
                "given without top_mm",
                "a raised top needs top_mm, how far its crown rises",
            ));
        }
        if is_ring {
            Piece::Ring(band)
        } else {
            Piece::ShapedBangle(band)
        }
    } else if section == "round" {
        if (thickness - width).abs() > 1e-9 || p.edge_mm.is_some() || p.comfort_mm.is_some() {
            return Err(c.bad(
                "piece.thickness_mm",
                thickness,
                &format!("a round section is a circle: its thickness is its width ({width} mm), with no edge_mm or comfort_mm"),
            ));
        }
        Piece::ShapedBangle(piece::Ring {
            inner_diameter_mm: inner,
            width_mm: width,
            thickness_mm: thickness,
            edge_mm: thickness / 2.0,
            comfort_mm: thickness / 2.0,
            top: piece::RaisedTop::default(),
        })
    } else {
        Piece::Bangle(Bangle {
            inner_diameter_mm: inner,
            width_mm: width,
            thickness_mm: thickness,
        })
    };
    validate_rest(&c, raw, piece)
}

/// Refuses the first optional `[piece]` key given that is not in `takes`, with `what`
/// (the kind's own account of the keys it takes).
fn takes_only(c: &Check, p: &PieceFile, takes: &[&str], what: &str) -> Result<(), DesignError> {
    let given = [
        ("size", p.size.is_some()),
        ("inner_diameter_mm", p.inner_diameter_mm.is_some()),
        ("width_mm", p.width_mm.is_some()),
        ("height_mm", p.height_mm.is_some()),
        ("section", p.section.is_some()),
        ("edge_mm", p.edge_mm.is_some()),
        ("comfort_mm", p.comfort_mm.is_some()),
        ("outline", p.outline.is_some()),
        ("dome_mm", p.dome_mm.is_some()),
        ("bail_mm", p.bail_mm.is_some()),
        ("style", p.style.is_some()),
        ("profile_mm", p.profile_mm.is_some()),
        ("top_mm", p.top_mm.is_some()),
        ("top_width_mm", p.top_width_mm.is_some()),
        ("control_mm", p.control_mm.is_some()),
        ("weights", p.weights.is_some()),
        ("degree", p.degree.is_some()),
    ];
    match given.iter().find(|(k, g)| *g && !takes.contains(k)) {
        Some((key, _)) => Err(c.bad(&format!("piece.{key}"), "given", what)),
        None => Ok(()),
    }
}

/// A plate or necklace segment: a flat (or gently domed) panel with a loop at each end.
fn plate(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["width_mm", "height_mm", "dome_mm", "bail_mm"],
        "a plate takes width_mm, height_mm, thickness_mm, dome_mm and bail_mm (its end loops)",
    )?;
    let w = c.in_range(
        "piece.width_mm",
        p.width_mm
            .ok_or_else(|| c.bad("piece.width_mm", "missing", "the plate's width in mm"))?,
        5.0,
        150.0,
    )?;
    let h = c.in_range(
        "piece.height_mm",
        p.height_mm
            .ok_or_else(|| c.bad("piece.height_mm", "missing", "the plate's height in mm"))?,
        3.0,
        100.0,
    )?;
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    let dome = c.in_range("piece.dome_mm", p.dome_mm.unwrap_or(0.0), 0.0, h / 4.0)?;
    let bail = p.bail_mm.unwrap_or(2.0);
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no loops) or an inner diameter from 1 to 8 mm",
        ));
    }
    let (x, y) = (w / 2.0, h / 2.0);
    let outline = crate::geom::Outline::new(vec![
        glam::DVec2::new(-x, -y),
        glam::DVec2::new(x, -y),
        glam::DVec2::new(x, y),
        glam::DVec2::new(-x, y),
    ]);
    Ok(Piece::Pendant(piece::Pendant {
        outline,
        thickness_mm: thickness,
        dome_mm: dome,
        bail_mm: bail,
        bail_wire_mm: 0.9,
        loops_at_ends: true,
        post_mm: 0.0,
        pole: None,
    }))
}

/// An earring: the jhumka bell.
fn earring(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    match p.style.as_deref() {
        None | Some("jhumka") => {}
        Some("stud") => {
            // A stud: a small domed plate of any star-shaped outline, and a post behind.
            let mut stud = PieceFile {
                bail_mm: Some(p.bail_mm.unwrap_or(0.0)),
                style: None,
                ..p.clone()
            };
            stud.outline = Some(
                p.outline
                    .clone()
                    .unwrap_or_else(|| UnitSpec::new("circle", 8.0)),
            );
            let Piece::Pendant(mut plate) = pendant(c, &stud)? else {
                return Err(c.bad("piece.style", "\"stud\"", "internal: a stud is a plate"));
            };
            plate.post_mm = 10.0;
            return Ok(Piece::Pendant(plate));
        }
        Some(other) => {
            return Err(c.bad(
                "piece.style",
                format!("{other:?}"),
                "allowed: \"jhumka\", \"stud\"",
            ))
        }
    }
    takes_only(c, p, &["profile_mm", "style", "bail_mm"], "a jhumka takes profile_mm (its bell's outline), thickness_mm (its wall) and bail_mm (its loop)")?;
    let pts = p
        .profile_mm
        .clone()
        .unwrap_or_else(|| piece::Jhumka::DEFAULT_PROFILE.to_vec());
    let ok = (3..=200).contains(&pts.len())
        && pts.iter().all(|q| {
            q.iter().all(|v| v.is_finite()) && q[0] >= 0.0 && q[0] <= 60.0 && q[1].abs() <= 100.0
        })
        && pts[0][0] == 0.0
        && pts[1..].iter().all(|q| q[0] > 0.0);
    if !ok {
        return Err(c.bad(
            "piece.profile_mm",
            format!("{} points", pts.len()),
            "3 to 200 points [r, z] in mm, the first on the axis (r = 0), the rest off it (0 < r ≤ 60)",
        ));
    }
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    // A user's own surface of revolution has no loop unless asked; a jhumka has one.
    let bail = p
        .bail_mm
        .unwrap_or(if p.kind == "revolved" { 0.0 } else { 2.0 });
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no loop) or an inner diameter from 1 to 8 mm",
        ));
    }
    if p.kind == "revolved" && p.profile_mm.is_none() {
        return Err(c.bad(
            "piece.profile_mm",
            "missing",
            "a surface of revolution needs its profile: points [r, z] in mm from the axis outwards",
        ));
    }
    let bell = piece::Jhumka {
        profile: pts.iter().map(|q| glam::DVec2::new(q[0], q[1])).collect(),
        thickness_mm: thickness,
        loop_mm: bail,
        wire_mm: 0.9,
    };
    if bell.section(Tolerance::default()).is_none() {
        return Err(c.bad(
            "piece.thickness_mm",
            thickness,
            "the bell's wall folds over itself: the profile bends tighter than the wall is thick; use a thinner wall or a gentler profile",
        ));
    }
    Ok(Piece::Jhumka(bell))
}

/// A user's NURBS patch, thickened.
fn patch(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["control_mm", "weights", "degree"],
        "a NURBS patch takes control_mm (its net), weights, degree and thickness_mm",
    )?;
    let net: Vec<Vec<glam::DVec3>> = p
        .control_mm
        .as_ref()
        .ok_or_else(|| {
            c.bad(
                "piece.control_mm",
                "missing",
                "the control net: rows of points [x, y, z] in mm",
            )
        })?
        .iter()
        .map(|row| row.iter().map(|q| glam::DVec3::from_array(*q)).collect())
        .collect();
    let (rows, cols) = (net.len(), net.first().map_or(0, Vec::len));
    if net
        .iter()
        .flatten()
        .any(|q| !q.is_finite() || q.abs().max_element() > 500.0)
    {
        return Err(c.bad(
            "piece.control_mm",
            format!("{rows} × {cols} points"),
            "every coordinate a finite number within ±500 mm",
        ));
    }
    let [du, dv] = p
        .degree
        .unwrap_or([3.min(rows.max(2) - 1), 3.min(cols.max(2) - 1)]);
    let face = piece::PatchFace::new(&net, p.weights.as_deref(), (du, dv)).map_err(|why| {
        let key = if why.starts_with("degree") {
            "piece.degree"
        } else if why.contains("weight") {
            "piece.weights"
        } else {
            "piece.control_mm"
        };
        c.bad(key, format!("{rows} × {cols} points"), &why)
    })?;
    let max_wall = face.max_wall_mm().min(10.0);
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 10.0)?;
    if thickness > max_wall {
        return Err(c.bad(
            "piece.thickness_mm",
            thickness,
            &format!(
                "at most {max_wall:.2} mm: the patch bends to a {:.2} mm radius, and a thicker wall's back would fold over itself",
                face.min_convex_radius()
            ),
        ));
    }
    Ok(Piece::Patch(piece::Patch {
        face,
        thickness_mm: thickness,
    }))
}

/// A pendant's or tikka's piece.
fn pendant(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["outline", "dome_mm", "bail_mm"],
        "a pendant takes outline (a unit and its size_mm), thickness_mm, dome_mm and bail_mm",
    )?;
    let spec = p
        .outline
        .clone()
        .unwrap_or_else(|| UnitSpec::new("circle", 20.0));
    // A library unit or one of the design's own sketches.
    let profile = patterns::unit_profile(c, "piece.outline", &spec)?;
    let size = spec.size_mm;
    if size < 5.0 {
        return Err(c.bad("piece.outline.size_mm", size, "a pendant from 5 to 100 mm"));
    }
    // Centred on its bounding box (a sketch may be drawn anywhere).
    let drawn = profile.outline(Tolerance::default());
    let (lo, hi) = drawn.bounds();
    let outline =
        crate::geom::Outline::new(drawn.points.iter().map(|q| *q - 0.5 * (lo + hi)).collect());
    // Star-shaped outlines dome along rays; others (a crescent, a bird) by their depth
    // inside the outline.
    let pole =
        (!piece::Pendant::is_star_shaped(&outline)).then(|| piece::Pendant::pole_of(&outline));
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    let (default_dome, max_dome) = match pole {
        None => (0.08 * size, size / 3.0),
        Some((_, inradius)) => ((0.08 * size).min(0.5 * inradius), inradius),
    };
    let dome = c.in_range(
        "piece.dome_mm",
        p.dome_mm.unwrap_or(default_dome),
        0.0,
        max_dome,
    )?;
    let bail = p.bail_mm.unwrap_or(2.5);
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no bail) or an inner diameter from 1 to 8 mm",
        ));
    }
    Ok(Piece::Pendant(piece::Pendant {
        outline,
        thickness_mm: thickness,
        dome_mm: dome,
        bail_mm: bail,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 0.0,
        pole,
    }))
}

/// Validates everything after `[piece]`: metal, build settings, sketches' use, clusters
/// and patterns.
fn validate_rest(c: &Check, raw: &DesignFile, piece: Piece) -> Result<Design, DesignError> {
    let p = &raw.piece;
    // Engraving may go no deeper than the wall less 0.1 mm.
    let thickness = piece.wall_mm();
    let metal = match &p.metal {
        None => metal::metal("22k").ok_or_else(|| c.bad("piece.metal", "22k", "internal"))?,
        Some(m) => metal::metal(m).ok_or_else(|| {
            c.bad(
                "piece.metal",
                format!("{m:?}"),
                &format!("known metals: {}", metal::known_keys()),
            )
        })?,
    };
    let tolerance = match raw.build.tolerance_mm {
        None => Tolerance::default(),
        Some(t) => Tolerance::new(t).ok_or_else(|| {
            c.bad(
                "build.tolerance_mm",
                t,
                &format!(
                    "must be a number from {} to {} mm",
                    Tolerance::MIN_MM,
                    Tolerance::MAX_MM
                ),
            )
        })?,
    };
    let mut patterns = Vec::new();
    let mut features = 0usize;
    let mut triangles = piece.base_mesh_triangles(tolerance);
    c.within_work("build.tolerance_mm", &tolerance.mm().to_string(), triangles)?;
    let clusters = patterns::clusters(c, &raw.cluster)?;
    let sheet = sheet_of(&piece);
    let curvature = piece.surface().min_curvature_radius();
    for (i, pf) in raw.pattern.iter().enumerate() {
        let key = |k: &str| format!("pattern[{i}].{k}");
        // A bead (given alone: with a unit or a cluster it is refused below) adds metal
        // standing what its seat leaves above the face.
        let bead = matches!(pf.element, Some(patterns::ElementFile::Bead { .. }))
            && pf.unit.is_none()
            && pf.cluster.is_none();
        let operation = match (bead, pf.operation.as_deref()) {
            (true, op) => {
                for (k, given) in [
                    ("operation", op.is_some()),
                    ("height_mm", pf.height_mm.is_some()),
                    ("depth_mm", pf.depth_mm.is_some()),
                    ("taper_deg", pf.taper_deg.is_some()),
                ] {
                    if given {
                        return Err(c.bad(
                            &key(k),
                            "given",
                            "a bead is a ball set on the face: it takes no operation, height_mm, depth_mm or taper_deg (its diameter_mm and seat say how it stands)",
                        ));
                    }
                }
                Operation::Emboss { height_mm: 0.0 }
            }
            (false, None) => {
                return Err(c.bad(
                    &key("operation"),
                    "missing",
                    "give operation = \"emboss\", \"engrave\" or \"pierce\"",
                ))
            }
            (false, Some("emboss")) => {
                if pf.depth_mm.is_some() {
                    return Err(c.bad(
                        &key("depth_mm"),
                        "given",
                        "emboss takes height_mm, not depth_mm",
                    ));
                }
                let h = pf
                    .height_mm
                    .ok_or_else(|| c.bad(&key("height_mm"), "missing", "emboss needs height_mm"))?;
                Operation::Emboss {
                    height_mm: c.in_range(&key("height_mm"), h, 0.01, 10.0)?,
                }
            }
            (false, Some("engrave")) => {
                if pf.height_mm.is_some() {
                    return Err(c.bad(
                        &key("height_mm"),
                        "given",
                        "engrave takes depth_mm, not height_mm",
                    ));
                }
                let d = pf
                    .depth_mm
                    .ok_or_else(|| c.bad(&key("depth_mm"), "missing", "engrave needs depth_mm"))?;
                let d = c.in_range(&key("depth_mm"), d, 0.01, thickness)?;
                if d > thickness - 0.1 {
                    return Err(c.bad(
                        &key("depth_mm"),
                        d,
                        &format!(
                            "must leave at least 0.1 mm of the {thickness} mm wall (use operation = \"pierce\" to cut through)"
                        ),
                    ));
                }
                Operation::Engrave { depth_mm: d }
            }
            (false, Some("pierce")) => {
                if pf.height_mm.is_some() || pf.depth_mm.is_some() {
                    return Err(c.bad(
                        &key("operation"),
                        "\"pierce\"",
                        "pierce cuts through the wall and takes neither height_mm nor depth_mm",
                    ));
                }
                Operation::Pierce
            }
            (false, Some(other)) => {
                return Err(c.bad(
                    &key("operation"),
                    format!("{other:?}"),
                    "allowed: \"emboss\", \"engrave\", \"pierce\"",
                ))
            }
        };
        let mut pattern = patterns::pattern(c, i, pf, &clusters, &sheet, operation, &piece)?;
        if let crate::cluster::Item::Element(crate::element::Element::Bead(b)) = &pattern.item {
            pattern.operation = Operation::Emboss {
                height_mm: b.height_mm(),
            };
        }
        let n = pattern.count();
        features = features.saturating_add(n);
        if features > c.limits.motifs {
            return Err(c.bad(
                &format!("pattern[{i}]"),
                format!("{} × {} copies = {n} motifs", pattern.what, pattern.copies),
                &format!(
                    "the design would place {features} motifs in all; the limit is {} (raise it with --max-motifs)",
                    c.limits.motifs
                ),
            ));
        }
        let per_copy = item_triangles_estimate(&pattern.item, tolerance, curvature);
        triangles = triangles.saturating_add(pattern.copies.saturating_mul(per_copy));
        c.within_work(
            &format!("pattern[{i}]"),
            &format!("{} × {} copies = {n} motifs", pattern.what, pattern.copies),
            triangles,
        )?;
        patterns.push(pattern);
    }
    let b = &raw.build;
    let mut process = match &b.process {
        None => crate::process::default_for(metal.key),
        Some(name) => crate::process::PROCESSES
            .iter()
            .copied()
            .find(|p| p.name == name)
            .ok_or_else(|| {
                c.bad(
                    "build.process",
                    format!("{name:?}"),
                    "allowed: \"resin\", \"gold-cast\", \"silver-cast\"",
                )
            })?,
    };
    if let Some(v) = b.min_wall_mm {
        process.min_wall_mm = c.in_range("build.min_wall_mm", v, 0.05, 10.0)?;
    }
    if let Some(v) = b.min_feature_mm {
        process.min_feature_mm = c.in_range("build.min_feature_mm", v, 0.05, 10.0)?;
    }
    if let Some(v) = b.min_relief_mm {
        process.min_relief_mm = c.in_range("build.min_relief_mm", v, 0.01, 10.0)?;
    }
    let shrinkage = match b.shrinkage {
        None => 1.0,
        Some(v) if v.is_finite() && (1.0..=1.03).contains(&v) => v,
        Some(v) => {
            return Err(c.bad(
                "build.shrinkage",
                v,
                "a scale from 1.00 to 1.03 (1.015 adds 1.5% for the casting to shrink back)",
            ))
        }
    };
    Ok(Design {
        process,
        shrinkage,
        piece,
        metal,
        patterns,
        clusters_defined: raw.cluster.len(),
        tolerance,
        estimate: Estimate {
            motifs: features,
            triangles,
            memory_mb: memory_mb(triangles),
        },
    })
}

/// The peak memory, MB, of a build estimated to need `triangles`.
fn memory_mb(triangles: usize) -> usize {
    BASE_MEMORY_MB
        + triangles
            .saturating_mul(BYTES_PER_TRIANGLE)
            .div_ceil(1 << 20)
}

/// About how many triangles one copy of `item` adds.
fn item_triangles_estimate(item: &Item, tol: Tolerance, radius: f64) -> usize {
    let mut seen: Vec<(*const Profile, usize)> = Vec::new();
    item.elements()
        .iter()
        .map(|(e, _)| {
            let Some(p) = e.relief() else {
                return element_triangles_estimate(e, tol);
            };
            let key = std::sync::Arc::as_ptr(p);
            if let Some(&(_, n)) = seen.iter().find(|(k, _)| *k == key) {
                return n;
            }
            let n = motif_triangles_estimate(p, tol, radius);
            seen.push((key, n));
            n
        })
        .fold(0usize, usize::saturating_add)
}

/// About how many triangles an element that is not an outline adds (a bead: its sphere
/// faceted to the tolerance, and as much again where the kernel joins it).
fn element_triangles_estimate(e: &crate::element::Element, tol: Tolerance) -> usize {
    match e {
        crate::element::Element::Relief(p) => motif_triangles_estimate(p, tol, f64::INFINITY),
        crate::element::Element::Bead(b) => {
            let n = tol.arc_segments(0.5 * b.diameter_mm, std::f64::consts::TAU);
            2 * n * n
        }
    }
}

/// About how many triangles one motif adds: walls along its outline, and top and bottom
/// faces refined to the edge length the surface's curvature allows.
fn motif_triangles_estimate(profile: &Profile, tol: Tolerance, radius: f64) -> usize {
    let outline = profile.outline(tol);
    let edge = tol.max_edge_on_curvature(radius);
    let interior = outline.area() / (0.43 * edge * edge);
    // Walls 2 per outline edge, faces ≈ 2 per vertex; the boolean adds about as much.
    4 * (2 * outline.points.len() + 2 * interior.ceil() as usize)
}

#[cfg(test)]
mod tests {
    #[test]
    fn fixed_size_arrays_of_another_length_are_refused_naming_the_key() {
        let base = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 24 }\nthickness_mm = 1.2\n\n[[pattern]]\nunit = { name = \"circle\", size_mm = 1 }\nlayout = \"circular\"\ncount = 8\nradius_mm = 6\noperation = \"pierce\"\n";
        let with = |extra: &str| parse(&format!("{base}{extra}"), "d.toml");
        assert!(with("centre_mm = [12, 12]\n").is_ok());
        let e = with("centre_mm = [12, 12, \"junk\", 99]\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("pattern[0].centre_mm")
                && e.contains("must be two numbers")
                && e.contains("it has 4"),
            "{e}"
        );
        let jhumka = "[piece]\nkind = \"earring\"\nstyle = \"jhumka\"\nprofile_mm = [[0, 10], [2.5, 13, 1], [8, 0]]\nthickness_mm = 1\n";
        let e = parse(jhumka, "j.toml").unwrap_err().to_string();
        assert!(
            e.contains("piece.profile_mm[1]") && e.contains("[r, z]"),
            "{e}"
        );
    }

    #[test]
    fn a_circle_of_motifs_on_a_pendant_is_round_its_middle_by_default() {
        // 16 laung at radius 10 on a 34 mm disc: round (17, 17), not the sheet's edge.
        let text = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 34 }\nthickness_mm = 1.2\n\n[[pattern]]\nunit = { name = \"laung\", size_mm = 3 }\nlayout = \"circular\"\ncount = 16\nradius_mm = 10\noperation = \"emboss\"\nheight_mm = 0.3\n";
        let d = parse(text, "p.toml").unwrap();
        let Layout::Circular { centre, .. } = d.patterns[0].layout else {
            panic!("not circular");
        };
        let middle = 0.5 * d.sheet().size;
        assert!(
            (centre - middle).length() < 1e-9,
            "{centre} against {middle}"
        );
        assert!((middle.x - 17.0).abs() < 1e-6, "{middle}");
        // On a band, where the seam crosses the middle line, as before.
        let d = parse(
            &GOOD.replace(
                "layout = \"grid\"\naround = 24\nacross = 2",
                "layout = \"circular\"\ncount = 6\nradius_mm = 3",
            ),
            "b.toml",
        )
        .unwrap();
        let Layout::Circular { centre, .. } = d.patterns[0].layout else {
            panic!("not circular");
        };
        assert!(
            centre.x.abs() < 1e-12 && (centre.y - 6.0).abs() < 1e-9,
            "{centre}"
        );
    }

    #[test]
    fn defaults_stay_in_their_own_ranges_and_bounds_print_rounded() {
        // A ring 1.2 mm wide, 2.5 mm thick: its default comfort is held to what it allows.
        let ring =
            "[piece]\nkind = \"ring\"\nsize = \"US 7\"\nwidth_mm = 1.2\nthickness_mm = 2.5\n";
        assert!(
            parse(ring, "r.toml").is_ok(),
            "{:?}",
            parse(ring, "r.toml").err()
        );
        // Bubbles 0.35 mm apart in a uniform field: no smallest spacing to refuse.
        let fine = GOOD.replace(
            "unit = { name = \"heart\", size_mm = 3 }\nlayout = \"grid\"\naround = 24\nacross = 2",
            "unit = { name = \"bund\", size_mm = 0.3 }\nlayout = \"bubbles\"\nspacing_mm = 0.35",
        );
        assert!(fine.contains("bubbles"));
        assert!(
            parse(&fine, "b.toml").is_ok(),
            "{:?}",
            parse(&fine, "b.toml").err()
        );
        // A worked-out bound reads as a jeweller writes it.
        assert_eq!(shown(0.8999999999999999), 0.9);
        assert_eq!(shown(0.0001), 0.0001);
        let too = ring.replace("width_mm = 1.2", "width_mm = 1.2\ncomfort_mm = 5");
        let e = parse(&too, "r.toml").unwrap_err().to_string();
        assert!(
            e.contains("piece.comfort_mm = 5") && e.contains("from 0 to 0.3 mm"),
            "{e}"
        );
    }

    #[test]
    fn a_huge_unknown_key_is_quoted_as_a_line_not_whole() {
        let key = "k".repeat(1_000_000);
        let e = parse(&format!("{key} = 1\n"), "d.toml")
            .unwrap_err()
            .to_string();
        assert!(e.len() < 2_000, "{} bytes", e.len());
    }

    use super::*;

    const GOOD: &str = include_str!("../../../../designs/bangle-hearts.toml");

    fn err(text: &str) -> String {
        parse(text, "t.toml").unwrap_err().to_string()
    }

    #[test]
    fn the_reference_design_validates() {
        let d = parse(GOOD, "t.toml").unwrap();
        assert!((d.piece.inner_diameter_mm() - 60.325).abs() < 1e-9);
        assert_eq!(d.patterns[0].count(), 48);
        assert_eq!(d.metal.key, "22k");
    }

    #[test]
    fn limits_are_checked_before_work_and_can_be_raised() {
        let d = parse(GOOD, "t.toml").unwrap();
        // The estimate: 48 motifs, and the triangles and memory they need.
        assert_eq!(d.estimate.motifs, 48);
        assert!(d.estimate.triangles > 10_000, "{:?}", d.estimate);
        assert_eq!(
            d.estimate.memory_mb,
            BASE_MEMORY_MB + (d.estimate.triangles * BYTES_PER_TRIANGLE).div_ceil(1 << 20)
        );
        let tight = |f: fn(&mut Limits, &Estimate)| {
            let mut l = Limits::default();
            f(&mut l, &d.estimate);
            parse_within(GOOD, "t.toml", l)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        // Each limit one below the estimate refuses, naming the estimate, the limit and
        // the flag; at the estimate it passes.
        let e = tight(|l, e| l.motifs = e.motifs - 1).unwrap_err();
        assert!(
            e.contains("48 motifs") && e.contains("limit is 47") && e.contains("--max-motifs"),
            "{e}"
        );
        let e = tight(|l, e| l.triangles = e.triangles - 1).unwrap_err();
        assert!(
            e.contains(&format!("limit is {}", d.estimate.triangles - 1))
                && e.contains("--max-triangles"),
            "{e}"
        );
        let e = tight(|l, e| l.memory_mb = e.memory_mb - 1).unwrap_err();
        assert!(
            e.contains(&format!("about {} MB", d.estimate.memory_mb))
                && e.contains("--max-memory-mb"),
            "{e}"
        );
        tight(|l, e| {
            *l = Limits {
                motifs: e.motifs,
                triangles: e.triangles,
                memory_mb: e.memory_mb,
            }
        })
        .unwrap();
        // A design past the default limit builds once the limit is raised.
        let big = GOOD.replace("around = 24", "around = 60000");
        assert!(parse(&big, "t.toml").is_err());
        let raised = Limits {
            motifs: 200_000,
            triangles: usize::MAX,
            memory_mb: usize::MAX,
        };
        assert_eq!(
            parse_within(&big, "t.toml", raised)
                .unwrap()
                .estimate
                .motifs,
            120_000
        );
    }

    #[test]
    fn bad_values_name_file_key_value_and_what_is_allowed() {
        let e = err(&GOOD.replace("width_mm = 12", "widht_mm = 12"));
        assert!(e.contains("t.toml") && e.contains("widht_mm"), "{e}");
        let e = err(&GOOD.replace("\"heart\"", "\"lotus\""));
        assert!(
            e.contains("pattern[0].unit.name = \"lotus\"")
                && e.contains("heart, tikha-pyala, tikhi-choki"),
            "{e}"
        );
        let e = err(&GOOD.replace("thickness_mm = 1.6", "thickness_mm = -1.6"));
        assert!(
            e.contains("piece.thickness_mm = -1.6") && e.contains("0.3 to 10"),
            "{e}"
        );
        let e = err(&GOOD.replace("size_mm = 3", "size_mm = nan"));
        assert!(e.contains("pattern[0].unit.size_mm = NaN"), "{e}");
        let e = err(&GOOD.replace("around = 24", "around = 0"));
        assert!(e.contains("pattern[0].around = 0"), "{e}");
        let e = err(&GOOD.replace("around = 24", "around = 90000"));
        assert!(
            e.contains("180000 motifs")
                && e.contains("the limit is 100000")
                && e.contains("--max-motifs"),
            "{e}"
        );
        let e = err(&GOOD.replace("around = 24\nacross = 2", "around = 20000\nacross = 4"));
        assert!(
            e.contains("triangles") && e.contains("limit") && e.contains("MB"),
            "{e}"
        );
        let e = err(&GOOD.replace("\"2-6\"", "\"2-17\""));
        assert!(e.contains("piece.size = \"2-17\""), "{e}");
        let e = err(&GOOD.replace("metal = \"22k\"", "metal = \"brass\""));
        assert!(
            e.contains("known metals") && e.contains("silver-925"),
            "{e}"
        );
        let e = err("not toml at all [");
        assert!(e.starts_with("t.toml: "), "{e}");
        let e = err(&GOOD.replace("height_mm = 0.4", "depth_mm = 0.4"));
        assert!(e.contains("depth_mm"), "{e}");
    }

    #[test]
    fn a_nurbs_net_is_checked_for_shape_degree_and_a_wall_its_bend_allows() {
        // A quarter cylinder of radius 5 mm (rational quadratic by 1, √½, 1) 10 mm long.
        let net = "control_mm = [[[5, 0, 0], [5, 0, 10]], [[5, 5, 0], [5, 5, 10]], [[0, 5, 0], [0, 5, 10]]]\n\
                   weights = [[1, 1], [0.7071067811865476, 0.7071067811865476], [1, 1]]\n";
        let piece = |extra: &str| format!("[piece]\nkind = \"nurbs\"\n{net}{extra}");
        let d = parse(&piece("thickness_mm = 1\n"), "t.toml").unwrap();
        assert_eq!(d.piece.kind(), "nurbs");
        // Default degree: one less than the points along each direction (2, 1).
        let closed = std::f64::consts::PI / 4.0 * (25.0 - 16.0) * 10.0;
        assert!((d.piece.exact_volume() - closed).abs() < 1e-9 * closed);
        let e = err(&piece("thickness_mm = 4.5\n"));
        assert!(
            e.contains("piece.thickness_mm = 4.5")
                && e.contains("at most 4.00 mm")
                && e.contains("5.00 mm radius"),
            "{e}"
        );
        let e = err(&piece("thickness_mm = 1\ndegree = [3, 1]\n"));
        assert!(
            e.contains("piece.degree") && e.contains("from 1 to one less"),
            "{e}"
        );
        let e = err(&piece("thickness_mm = 1\nweights = [[1, 1]]\n").replace(
            "weights = [[1, 1], [0.7071067811865476, 0.7071067811865476], [1, 1]]\n",
            "",
        ));
        assert!(
            e.contains("piece.weights") && e.contains("match the net"),
            "{e}"
        );
        let e = err("[piece]\nkind = \"nurbs\"\nthickness_mm = 1\n");
        assert!(e.contains("piece.control_mm = missing"), "{e}");
        let e = err(&piece("thickness_mm = 1\nsize = \"2-6\"\n"));
        assert!(
            e.contains("piece.size = given") && e.contains("NURBS patch takes"),
            "{e}"
        );
        let e = err(&piece("thickness_mm = 1\n").replace("[5, 0, 0]", "[5, 0, 1e9]"));
        assert!(
            e.contains("piece.control_mm") && e.contains("500 mm"),
            "{e}"
        );
    }

    #[test]
    fn a_raised_top_is_a_rings_and_needs_its_rise() {
        let ring = "[piece]\nkind = \"ring\"\nsize = \"US 8\"\nwidth_mm = 6\nthickness_mm = 1.8\n";
        let d = parse(&format!("{ring}top_mm = 1.4\ntop_width_mm = 9\n"), "t.toml").unwrap();
        let r = d.piece.ring().copied().unwrap();
        assert!(r.top.rise_mm == 1.4 && r.top.power > 1);
        assert!((r.top.width_mm(r.inner_radius() + 1.8) - 9.0).abs() < 0.5);
        let e = err(&format!("{ring}top_width_mm = 9\n"));
        assert!(
            e.contains("piece.top_width_mm = given without top_mm"),
            "{e}"
        );
        let e = err(&format!("{ring}top_mm = 9\n"));
        assert!(e.contains("piece.top_mm = 9") && e.contains("3.6"), "{e}");
        let e = err("[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 8\nthickness_mm = 1.5\ntop_mm = 1\n");
        assert!(
            e.contains("piece.top_mm = given") && e.contains("a ring's"),
            "{e}"
        );
    }
}
