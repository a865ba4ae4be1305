//! Variations of a design that stay traditional: units swapped only within their symmetry
//! class (a one-axis heart for a one-axis kamal, never for a round dot), counts, sizes and
//! radii moved within a band of their own value, operations, layouts (grid ↔ bubbles) and
//! arrangements (stagger, clusters facing out or upright) changed, the metal changed — each variation a design file that validates, builds into a valid solid with
//! no manufacturing warnings beyond the original's, and differs in shape from every other.
//!
//! Each variation draws its changes from its own seeded stream, so the same seed gives
//! the same gallery whatever the number of threads; variations build in parallel.

use rayon::prelude::*;
use toml::{Table, Value};

use crate::design;
use crate::pack::Rng;
use crate::pipeline::{self, Built};
use crate::units::{self, UnitSpec};

/// The most variations one gallery makes.
pub const MAX_COUNT: usize = 1000;

/// Draws tried for one variation before it is given up.
const ATTEMPTS: usize = 40;

/// One variation.
pub struct Variation {
    /// Its number, from 1.
    pub index: usize,
    /// What was changed, in words.
    pub changes: Vec<String>,
    /// The design file.
    pub text: String,
    /// The design.
    pub design: design::Design,
    /// The solid and its report.
    pub built: Built,
}

/// A draw that made a variation: which draw, and what it made.
struct Found {
    draw: usize,
    changes: Vec<String>,
    text: String,
    design: design::Design,
    built: Built,
}

/// Why a gallery could not be made.
#[derive(Debug, thiserror::Error)]
pub enum GalleryError {
    /// The original design is not valid.
    #[error("{0}")]
    Design(#[from] design::DesignError),
    /// The original design does not build.
    #[error("the design does not build: {0}")]
    Build(String),
    /// A count out of range.
    #[error("count {0}: allowed 1 to {MAX_COUNT}")]
    Count(usize),
    /// Some variation found no valid draw.
    #[error(
        "variation {0}: no change of this design among {ATTEMPTS} tried gave a new valid solid"
    )]
    Exhausted(usize),
    /// Stopped on request ([`pipeline::Cancel`]).
    #[error("the gallery was stopped before it was done")]
    Cancelled,
}

/// What a gallery's designs are read and built within: where their sketches come from,
/// how much work each may ask for, and the request to stop.
pub struct Within<'a> {
    /// The sketches the design may name.
    pub files: &'a design::SketchFiles,
    /// The work each variation may ask for.
    pub limits: design::Limits,
    /// Stops the gallery early when asked.
    pub cancel: &'a pipeline::Cancel,
}

/// A step along a path into a TOML document.
#[derive(Clone, Debug, PartialEq)]
enum Key {
    Name(String),
    Index(usize),
}

fn get_mut<'a>(doc: &'a mut Value, path: &[Key]) -> Option<&'a mut Value> {
    path.iter().try_fold(doc, |v, k| match k {
        Key::Name(n) => v.as_table_mut()?.get_mut(n),
        Key::Index(i) => v.as_array_mut()?.get_mut(*i),
    })
}

/// Every table in `v` (with its path) that satisfies `want`.
fn tables(v: &Value, path: &mut Vec<Key>, want: &dyn Fn(&Table) -> bool, out: &mut Vec<Vec<Key>>) {
    match v {
        Value::Table(t) => {
            if want(t) {
                out.push(path.clone());
            }
            for (k, x) in t {
                path.push(Key::Name(k.clone()));
                tables(x, path, want, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Key::Index(i));
                tables(x, path, want, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn find(doc: &Value, want: &dyn Fn(&Table) -> bool) -> Vec<Vec<Key>> {
    let mut out = Vec::new();
    tables(doc, &mut Vec::new(), want, &mut out);
    out
}

fn number(t: &Table, key: &str) -> Option<f64> {
    match t.get(key)? {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    }
}

/// Rounds to a tenth (sizes a jeweller would write).
fn tenth(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// The units of the library in the same symmetry class as `name` (at `size`), itself
/// left out.
fn same_class(name: &str, size: f64) -> Vec<&'static str> {
    let Ok(p) = units::profile(&UnitSpec::new(name, size)) else {
        return Vec::new();
    };
    let own = units::lookup(name).map(|d| d.name);
    units::LIBRARY
        .iter()
        .filter(|d| Some(d.name) != own)
        .filter(|d| {
            units::profile(&UnitSpec::new(d.name, size)).is_ok_and(|q| q.symmetry == p.symmetry)
        })
        .map(|d| d.name)
        .collect()
}

const METALS: &[&str] = &[
    "22k",
    "18k-yellow",
    "18k-rose",
    "14k-white",
    "silver-925",
    "24k",
];

/// A change to a design's document: what it did, and whether the solid changes with it.
type Change = fn(&mut Value, &mut Rng, glam::DVec2) -> Option<(String, bool)>;

/// The kinds of change a variation makes, each drawn as often as it stands here.
const CHANGES: [Change; 10] = [
    |d, r, _| swap_unit(d, r),
    |d, r, _| swap_unit(d, r),
    |d, r, _| resize_unit(d, r),
    |d, r, _| recount(d, r),
    |d, r, _| recount(d, r),
    |d, r, _| re_radius(d, r),
    |d, r, _| reoperate(d, r),
    |d, r, _| remetal(d, r),
    relayout,
    |d, r, _| reface(d, r),
];

/// A whole number below `n` drawn from `rng` (0 when `n` is 0).
fn pick(rng: &mut Rng, n: usize) -> usize {
    ((rng.next_f64() * n as f64) as usize).min(n.saturating_sub(1))
}

/// One change drawn at random that applies to `doc`, applied; its description, or None
/// when the drawn kind does not apply.
fn change(doc: &mut Value, sheet: glam::DVec2, rng: &mut Rng) -> Option<(String, bool)> {
    let kind = CHANGES[pick(rng, CHANGES.len())];
    kind(doc, rng, sheet)
}

/// A unit for another of its symmetry class.
fn swap_unit(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let is_unit = |t: &Table| t.get("name").is_some_and(Value::is_str) && t.contains_key("size_mm");

    let spots = find(doc, &is_unit);
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let name = t.get("name")?.as_str()?.to_string();
    let size = number(t, "size_mm")?;
    let class = same_class(&name, size);
    let other = *class.get(pick(rng, class.len()))?;
    // Parameters belong to the unit swapped out.
    t.retain(|k, _| k == "name" || k == "size_mm");
    t.insert("name".into(), Value::String(other.into()));
    Some((format!("{other} for {name}"), true))
}

/// A unit's size, by 0.8 to 1.25.
fn resize_unit(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let is_unit = |t: &Table| t.get("name").is_some_and(Value::is_str) && t.contains_key("size_mm");

    let spots = find(doc, &is_unit);
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let size = number(t, "size_mm")?;
    let new = tenth(size * (0.8 + 0.45 * rng.next_f64()));
    (new != size).then(|| {
        t.insert("size_mm".into(), Value::Float(new));
        (
            format!(
                "{} {new} mm",
                t.get("name").and_then(Value::as_str).unwrap_or("unit")
            ),
            true,
        )
    })
}

/// A count: copies round a grid, rows across, motifs in a cluster or ring.
fn recount(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let keys = ["around", "across", "count", "rows", "columns"];
    let spots = find(doc, &|t: &Table| {
        keys.iter()
            .any(|k| t.get(*k).is_some_and(Value::is_integer))
    });
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let present: Vec<&str> = keys
        .iter()
        .copied()
        .filter(|k| t.get(*k).is_some_and(Value::is_integer))
        .collect();
    let key = present[pick(rng, present.len())];
    let n = t.get(key)?.as_integer()?;
    let step = if n >= 12 { 1 + (n / 6) } else { 1 };
    let new = if rng.next_f64() < 0.5 {
        n - step
    } else {
        n + step
    };
    let low = if key == "across" || key == "rows" || key == "columns" {
        1
    } else {
        3
    };
    (new >= low && new != n).then(|| {
        t.insert(key.into(), Value::Integer(new));
        (format!("{new} {key}"), true)
    })
}

/// A cluster's or ring's radius, by 0.85 to 1.2.
fn re_radius(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let spots = find(doc, &|t: &Table| number(t, "radius_mm").is_some());
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let r = number(t, "radius_mm")?;
    let new = tenth(r * (0.85 + 0.35 * rng.next_f64()));
    (new != r && new > 0.0).then(|| {
        t.insert("radius_mm".into(), Value::Float(new));
        (format!("radius {new} mm"), true)
    })
}

/// The operation, or a grid's stagger.
fn reoperate(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let spots = find(doc, &|t: &Table| {
        t.get("operation").is_some_and(Value::is_str)
    });
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let op = t.get("operation")?.as_str()?.to_string();
    let grid = t.get("layout").and_then(Value::as_str) == Some("grid");
    if grid && rng.next_f64() < 0.3 {
        let on = !t.get("stagger").and_then(Value::as_bool).unwrap_or(false);
        t.insert("stagger".into(), Value::Boolean(on));
        return Some((if on { "staggered" } else { "in line" }.to_string(), true));
    }
    let choices: Vec<&str> = ["emboss", "engrave", "pierce"]
        .into_iter()
        .filter(|o| *o != op)
        .collect();
    let new = choices[pick(rng, choices.len())];
    t.remove("height_mm");
    t.remove("depth_mm");
    t.remove("taper_deg");
    match new {
        "emboss" => {
            t.insert(
                "height_mm".into(),
                Value::Float(tenth(0.3 + 0.2 * rng.next_f64())),
            );
        }
        "engrave" => {
            t.insert(
                "depth_mm".into(),
                Value::Float(tenth(0.3 + 0.2 * rng.next_f64())),
            );
        }
        _ => {}
    }
    t.insert("operation".into(), Value::String(new.into()));
    Some((new.to_string(), true))
}

/// The layout: a grid's motifs bubble-packed at the grid's pitch, or bubbles laid in
/// a grid of their spacing.
fn relayout(doc: &mut Value, rng: &mut Rng, sheet: glam::DVec2) -> Option<(String, bool)> {
    let spots = find(doc, &|t: &Table| {
        matches!(
            t.get("layout").and_then(Value::as_str),
            Some("grid" | "bubbles")
        )
    });
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let (length, width) = (sheet.x, sheet.y);
    if t.get("layout").and_then(Value::as_str) == Some("grid") {
        let around = match number(t, "around") {
            Some(n) => n,
            None => length / number(t, "pitch_around_mm")?,
        };
        let across = number(t, "across").unwrap_or(1.0).max(1.0);
        let spacing = tenth(0.95 * (length / around).min(width / (across + 1.0)));
        for k in [
            "around",
            "across",
            "pitch_around_mm",
            "pitch_across_mm",
            "stagger",
            "shift_around",
            "margin_mm",
        ] {
            t.remove(k);
        }
        t.insert("layout".into(), Value::String("bubbles".into()));
        t.insert("spacing_mm".into(), Value::Float(spacing.max(0.3)));
        Some((format!("bubbles {spacing} mm"), true))
    } else {
        let spacing = number(t, "spacing_mm")?;
        let around = (length / spacing).round().max(3.0) as i64;
        let across = ((width / spacing).floor() as i64 - 1).max(1);
        for k in [
            "spacing_mm",
            "bubble_field",
            "min_mm",
            "seed",
            "orient",
            "centre_mm",
            "margin_mm",
        ] {
            t.remove(k);
        }
        t.insert("layout".into(), Value::String("grid".into()));
        t.insert("around".into(), Value::Integer(around));
        t.insert("across".into(), Value::Integer(across));
        Some((format!("grid {around} × {across}"), true))
    }
}

/// A circular cluster's motifs facing out, or upright.
fn reface(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let spots = find(doc, &|t: &Table| {
        t.get("arrangement").and_then(Value::as_str) == Some("circular")
    });
    let at = spots.get(pick(rng, spots.len()))?.clone();
    let t = get_mut(doc, &at)?.as_table_mut()?;
    let up = t.get("face").and_then(Value::as_str) == Some("up");
    let new = if up { "out" } else { "up" };
    t.insert("face".into(), Value::String(new.into()));
    Some((format!("facing {new}"), true))
}

/// The metal (never the only change: the solid would be the same).
fn remetal(doc: &mut Value, rng: &mut Rng) -> Option<(String, bool)> {
    let piece = doc.as_table_mut()?.get_mut("piece")?.as_table_mut()?;
    let now = piece
        .get("metal")
        .and_then(Value::as_str)
        .unwrap_or("22k")
        .to_string();
    let choices: Vec<&str> = METALS.iter().copied().filter(|m| *m != now).collect();
    let new = choices[pick(rng, choices.len())];
    piece.insert("metal".into(), Value::String(new.into()));
    Some((new.to_string(), false))
}

/// The solid's fingerprint: triangles and volume (to a nanolitre).
fn shape(b: &Built) -> (usize, i64) {
    (
        b.report.triangles,
        (b.report.volume_mm3 * 1e6).round() as i64,
    )
}

/// `count` variations of the design in `text` (named `file` in messages, its sketches
/// read beside it), from `seed`; `done` is called as each is finished.
pub fn variations(
    text: &str,
    file: &str,
    count: usize,
    seed: u64,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Variation>, GalleryError> {
    let within = Within {
        files: &design::SketchFiles::beside(std::path::Path::new(file)),
        limits: design::Limits::default(),
        cancel: &pipeline::Cancel::new(),
    };
    variations_within(text, file, count, seed, done, &within)
}

/// [`variations`], the designs read and built `within` the given sources, limits and
/// request to stop.
pub fn variations_within(
    text: &str,
    file: &str,
    count: usize,
    seed: u64,
    done: &(dyn Fn() + Sync),
    within: &Within,
) -> Result<Vec<Variation>, GalleryError> {
    if !(1..=MAX_COUNT).contains(&count) {
        return Err(GalleryError::Count(count));
    }
    let parse = |text: &str| design::parse_with(text, file, within.limits, within.files);
    let build = |d: &design::Design| pipeline::build_until(d, within.cancel);
    let original = parse(text)?;
    let base = build(&original).map_err(|e| match e {
        pipeline::BuildError::Cancelled => GalleryError::Cancelled,
        other => GalleryError::Build(other.to_string()),
    })?;
    let doc: Value =
        Value::Table(
            text.parse::<Table>()
                .map_err(|e| design::DesignError::Parse {
                    file: file.to_string(),
                    message: e.to_string(),
                })?,
        );
    let allowed_warnings = base.report.warnings.len();
    let sheet = original.sheet().size;
    // The k-th draw of variation i: one to three changes, at least one of shape.
    let draw = |i: usize, k: usize| -> Option<(Vec<String>, String)> {
        let mut rng = Rng::new(seed ^ (i as u64).wrapping_mul(0x9E37_79B9) ^ ((k as u64) << 40));
        let mut d = doc.clone();
        let mut changes = Vec::new();
        let mut shaped = false;
        let wanted = 1 + (rng.next_f64() * 3.0) as usize;
        for _ in 0..4 * wanted {
            if changes.len() >= wanted {
                break;
            }
            if let Some((what, shapes)) = change(&mut d, sheet, &mut rng) {
                changes.push(what);
                shaped |= shapes;
            }
        }
        if !shaped {
            return None;
        }
        let text = toml::to_string(&d).ok()?;
        Some((changes, text))
    };
    // The first draw of variation i from draw `from` on that validates, builds, keeps
    // within the original's warnings and differs in shape from the original.
    let first_good = |i: usize, from: usize| -> Option<Found> {
        (from..ATTEMPTS).find_map(|k| {
            if within.cancel.is_cancelled() {
                return None;
            }
            let (changes, text) = draw(i, k)?;
            let design = parse(&text).ok()?;
            let built = build(&design).ok()?;
            (built.report.checks.is_valid()
                && built.report.warnings.len() <= allowed_warnings
                && shape(&built) != shape(&base))
            .then_some(Found {
                draw: k,
                changes,
                text,
                design,
                built,
            })
        })
    };
    let mut found: Vec<Option<Found>> = (1..=count)
        .into_par_iter()
        .map(|i| {
            let r = first_good(i, 0);
            done();
            r
        })
        .collect();
    within.cancel.check().map_err(|_| GalleryError::Cancelled)?;
    // No two alike: a later variation that repeats an earlier one's shape draws again.
    let mut seen = crate::hash::HashSet::default();
    seen.insert(shape(&base));
    for (i, slot) in found.iter_mut().enumerate() {
        loop {
            let Some(f) = slot else {
                within.cancel.check().map_err(|_| GalleryError::Cancelled)?;
                return Err(GalleryError::Exhausted(i + 1));
            };
            if seen.insert(shape(&f.built)) {
                break;
            }
            let next = f.draw + 1;
            *slot = first_good(i + 1, next);
        }
    }
    Ok(found
        .into_iter()
        .enumerate()
        .filter_map(|(i, f)| {
            f.map(|f| Variation {
                index: i + 1,
                changes: f.changes,
                text: f.text,
                design: f.design,
                built: f.built,
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swaps_keep_the_symmetry_class_and_every_variation_is_a_new_valid_solid() {
        let text = include_str!("../../../designs/bangle-hearts.toml");
        let v = variations(text, "t.toml", 8, 11, &|| {}).unwrap();
        assert_eq!(v.len(), 8);
        let class = |name: &str| units::profile(&UnitSpec::new(name, 2.0)).unwrap().symmetry;
        let mut shapes = crate::hash::HashSet::default();
        let mut swaps = 0;
        for x in &v {
            assert!(x.built.report.checks.is_valid());
            assert!(
                shapes.insert(shape(&x.built)),
                "variation {} repeats",
                x.index
            );
            assert!(design::parse(&x.text, "again.toml").is_ok());
            for c in &x.changes {
                if let Some((new, old)) = c.split_once(" for ") {
                    assert_eq!(class(new), class(old), "{c}");
                    swaps += 1;
                }
            }
        }
        assert!(swaps > 0, "no unit was swapped in 8 variations");
        assert!(
            same_class("circle", 2.0).is_empty(),
            "the only circular unit"
        );
        assert!(same_class("heart", 2.0).contains(&"kamal"));
        assert!(matches!(
            variations(text, "t.toml", 0, 1, &|| {}),
            Err(GalleryError::Count(0))
        ));
    }
}
