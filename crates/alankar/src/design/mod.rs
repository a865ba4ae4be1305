//! The design file: its TOML schema, and its validation into a [`Design`] whose every
//! value is known good, with errors that name the file, the key, the value and what is
//! allowed.
//!
//! Uses [`crate::units`], [`crate::piece`], [`crate::metal`] and `geom`.

use std::path::Path;

use serde::Deserialize;

use crate::geom::Tolerance;
use crate::metal::Metal;
use crate::piece::Piece;
use crate::surface::Surface;
mod clusters;
mod estimate;
mod files;
mod layouts;
mod patterns;
mod pieces;
mod stones;
mod validate;
mod wires;

use estimate::memory_mb;

pub use crate::process::Process;
pub use clusters::{ClusterFile, RingFile};
pub use files::{read_regular, SketchFiles, SketchText, MAX_DESIGN_BYTES, MAX_SKETCH_BYTES};
pub use patterns::{CurveFile, Layout, OffEdge, Pattern, PatternFile};
pub(crate) use validate::validate_with;

use crate::pattern::Sheet;
use crate::units::UnitSpec;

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
pub(crate) const BYTES_PER_TRIANGLE: usize = 2_500;
/// Memory any build needs, MB (the program, the plain piece's tables).
pub(crate) const BASE_MEMORY_MB: usize = 16;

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
pub(crate) struct DesignFile {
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
pub(crate) struct PieceFile {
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
pub(crate) struct SketchRef {
    /// The unit name it is used by.
    pub name: String,
    /// The sketch file, relative to the design file.
    pub file: String,
}

/// `[build]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BuildFile {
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
    /// The least gap a setter needs between two stones, mm (default 0.15).
    pub min_gap_mm: Option<f64>,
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
    /// The least gap between two stones a setter needs, mm: closer is warned of.
    pub min_gap_mm: f64,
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

/// Why a design file was refused: the one input-error type of design and sketch files.
pub type DesignError = crate::input::InputError;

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
        // A kind the pieces lack is named as such, before any key it does not take (a
        // stud's outline is not "a band's").
        let stud = "[piece]\nkind = \"stud\"\noutline = { name = \"circle\", size_mm = 9 }\nthickness_mm = 1\n";
        let e = err(stud);
        assert!(
            e.ends_with(
                "piece.kind = \"stud\": an earring: kind = \"earring\" with style = \"stud\""
            ),
            "{e}"
        );
        let e = err(&stud.replace("\"stud\"", "\"bangel\""));
        assert!(
            e.contains("piece.kind = \"bangel\": allowed: \"bangle\"") && !e.contains("band"),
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
