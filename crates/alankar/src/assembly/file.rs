//! The assembly file: its schema and its validation into an [`Assembly`], with errors
//! that name the key, the value and what is allowed.

use serde::Deserialize;

use super::chain::{Chain, Link, LinkKind};
use super::row::{self, Row};
use super::{
    in_range, shown, Assembly, Pair, CLEARANCE_RANGE_MM, DEFAULT_APART_MM, DEFAULT_CLEARANCE_MM,
    MAX_INSIDE_MM, MAX_LENGTH_MM, MAX_LINKS, WIRE_RANGE_MM,
};
use crate::geom::Tolerance;
use crate::input::InputError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AssemblyFile {
    assembly: AssemblyTable,
    #[serde(default)]
    chain: Vec<ChainFile>,
    #[serde(default)]
    part: Vec<PartFile>,
    #[serde(default)]
    pair: Vec<PairFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PairFile {
    design: String,
    apart_mm: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartFile {
    design: String,
    count: usize,
    ring: RingFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RingFile {
    wire_mm: f64,
    inner_mm: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AssemblyTable {
    name: Option<String>,
    metal: Option<String>,
    clearance_mm: Option<f64>,
    tolerance_mm: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChainFile {
    link: String,
    wire_mm: f64,
    inner_mm: Inner,
    length_mm: Option<f64>,
    count: Option<usize>,
}

/// A link's inside: one number (a round link's diameter) or length × width.
#[derive(Deserialize)]
#[serde(untagged)]
enum Inner {
    One(f64),
    Two(Vec<f64>),
}

/// Parses and validates assembly text; `file` names it in errors, and the designs its
/// parts name are read beside it.
pub fn parse(text: &str, file: &str) -> Result<Assembly, InputError> {
    let dir = std::path::Path::new(file)
        .parent()
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let read = |name: &str| {
        let path = dir.join(name);
        crate::design::read_regular(&path, crate::design::MAX_DESIGN_BYTES)
            .map(|text| (path.display().to_string(), text))
    };
    parse_with(text, file, &read)
}

/// A design a part names, read: its path as errors name it, and its text.
pub type ReadDesign<'a> = dyn Fn(&str) -> Result<(String, String), String> + 'a;

/// Parses and validates assembly text, the designs its parts name read by `read`.
pub fn parse_with(text: &str, file: &str, read: &ReadDesign) -> Result<Assembly, InputError> {
    let raw: AssemblyFile = toml::from_str(text).map_err(|e| InputError::Parse {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let bad = |key: &str, value: String, allowed: String| InputError::Invalid {
        file: file.to_string(),
        key: key.to_string(),
        value,
        allowed,
    };
    let a = &raw.assembly;
    let metal_key = a.metal.as_deref().unwrap_or("22k");
    let metal = crate::metal::metal(metal_key).ok_or_else(|| {
        let keys: Vec<&str> = crate::metal::METALS.iter().map(|m| m.key).collect();
        bad(
            "assembly.metal",
            format!("{metal_key:?}"),
            format!("one of {}", keys.join(", ")),
        )
    })?;
    let clearance_mm = a.clearance_mm.unwrap_or(DEFAULT_CLEARANCE_MM);
    in_range(clearance_mm, CLEARANCE_RANGE_MM)
        .map_err(|allowed| bad("assembly.clearance_mm", shown(clearance_mm), allowed))?;
    let tol_mm = a.tolerance_mm.unwrap_or(Tolerance::DEFAULT_MM);
    let tolerance = Tolerance::new(tol_mm).ok_or_else(|| {
        bad(
            "assembly.tolerance_mm",
            shown(tol_mm),
            format!(
                "a number from {} to {} mm",
                Tolerance::MIN_MM,
                Tolerance::MAX_MM
            ),
        )
    })?;
    if raw.chain.is_empty() && raw.part.is_empty() && raw.pair.is_empty() {
        return Err(bad(
            "chain",
            "none".into(),
            "at least one [[chain]] (link, wire_mm, inner_mm, and length_mm or count), [[part]] (design, count, ring) or [[pair]] (design)".into(),
        ));
    }
    let mut pairs = Vec::new();
    for (i, p) in raw.pair.iter().enumerate() {
        let key = |k: &str| format!("pair[{i}].{k}");
        let design = design_at(&p.design, &key("design"), read, &bad)?;
        let apart_mm = p.apart_mm.unwrap_or(DEFAULT_APART_MM);
        in_range(apart_mm, (clearance_mm, MAX_INSIDE_MM * 5.0))
            .map_err(|allowed| bad(&key("apart_mm"), shown(apart_mm), allowed))?;
        pairs.push(Pair {
            name: stem(&p.design, "part"),
            design: Box::new(design),
            apart_mm,
        });
    }
    let mut rows = Vec::new();
    for (i, p) in raw.part.iter().enumerate() {
        rows.push(row_of(p, &format!("part[{i}]"), clearance_mm, read, &bad)?);
    }
    let mut chains = Vec::new();
    for (i, c) in raw.chain.iter().enumerate() {
        chains.push(chain_of(c, &format!("chain[{i}]"), clearance_mm, &bad)?);
    }
    let links: usize = chains.iter().map(|c| c.count).sum();
    if links > MAX_LINKS {
        return Err(bad(
            "chain",
            format!("{links} links in all"),
            format!("at most {MAX_LINKS}"),
        ));
    }
    let name = a.name.clone().unwrap_or_else(|| stem(file, "assembly"));
    Ok(Assembly {
        name,
        metal,
        clearance_mm,
        tolerance,
        chains,
        rows,
        pairs,
    })
}

/// A file's name without its folder and extension; `or` where it has none.
fn stem(file: &str, or: &str) -> String {
    std::path::Path::new(file)
        .file_stem()
        .map_or(or.into(), |s| s.to_string_lossy().into_owned())
}

/// The design a part names (`name`, at `key`), read by `read` and validated.
fn design_at(
    name: &str,
    key: &str,
    read: &ReadDesign,
    bad: &dyn Fn(&str, String, String) -> InputError,
) -> Result<crate::design::Design, InputError> {
    let (path, text) = read(name).map_err(|why| {
        bad(
            key,
            format!("{name:?}"),
            format!("a design file beside the assembly ({why})"),
        )
    })?;
    crate::design::parse_within(&text, &path, crate::design::Limits::default())
}

/// A `[[part]]` (at `at`) validated: its design read and validated, a plate with a loop
/// at each end, its rings passing through them with `clearance`.
fn row_of(
    p: &PartFile,
    at: &str,
    clearance: f64,
    read: &ReadDesign,
    bad: &dyn Fn(&str, String, String) -> InputError,
) -> Result<Row, InputError> {
    let key = |k: &str| format!("{at}.{k}");
    let design = design_at(&p.design, &key("design"), read, bad)?;
    let loops = match &design.piece {
        crate::piece::Piece::Pendant(pd) if pd.loops_at_ends => pd.loops(),
        _ => Vec::new(),
    };
    let [right, left] = loops[..] else {
        return Err(bad(
            &key("design"),
            format!("{:?}", p.design),
            "a plate with a loop at each end (kind = \"plate\", bail_mm above 0): its loops take the jump rings".into(),
        ));
    };
    if !(2..=1000).contains(&p.count) {
        return Err(bad(
            &key("count"),
            p.count.to_string(),
            "from 2 to 1000 parts".into(),
        ));
    }
    let r = &p.ring;
    in_range(r.wire_mm, WIRE_RANGE_MM)
        .map_err(|a| bad(&key("ring.wire_mm"), shown(r.wire_mm), a))?;
    if !(r.inner_mm.is_finite() && r.inner_mm > 0.0 && r.inner_mm <= MAX_INSIDE_MM) {
        return Err(bad(
            &key("ring.inner_mm"),
            shown(r.inner_mm),
            format!("an inside diameter above 0 and at most {MAX_INSIDE_MM} mm"),
        ));
    }
    let ring = Link {
        kind: LinkKind::Round,
        wire_mm: r.wire_mm,
        inner_length_mm: r.inner_mm,
        inner_width_mm: r.inner_mm,
    };
    if let Some(why) = row::ring_fits(&ring, &right, clearance) {
        return Err(bad(
            &key("ring"),
            format!(
                "{{ wire_mm = {}, inner_mm = {} }}",
                shown(r.wire_mm),
                shown(r.inner_mm)
            ),
            why,
        ));
    }
    Ok(Row {
        name: stem(&p.design, "part"),
        design: Box::new(design),
        loops: [right, left],
        count: p.count,
        ring,
    })
}

/// A `[[chain]]` (at `at`) validated, its links passing each other with `clearance`.
fn chain_of(
    c: &ChainFile,
    at: &str,
    clearance: f64,
    bad: &dyn Fn(&str, String, String) -> InputError,
) -> Result<Chain, InputError> {
    let key = |k: &str| format!("{at}.{k}");
    let kind = LinkKind::NAMES
        .iter()
        .find(|(n, _)| *n == c.link)
        .map(|&(_, k)| k)
        .ok_or_else(|| {
            bad(
                &key("link"),
                format!("{:?}", c.link),
                "\"cable\" (an oval link) or \"round\"".into(),
            )
        })?;
    in_range(c.wire_mm, WIRE_RANGE_MM).map_err(|a| bad(&key("wire_mm"), shown(c.wire_mm), a))?;
    let (length, width) = match (&c.inner_mm, kind) {
        (Inner::One(d), LinkKind::Round) => (*d, *d),
        (Inner::Two(v), LinkKind::Cable) if v.len() == 2 => (v[0], v[1]),
        (inner, _) => {
            let given = match inner {
                Inner::One(d) => shown(*d),
                Inner::Two(v) => format!(
                    "[{}]",
                    v.iter().map(|x| shown(*x)).collect::<Vec<_>>().join(", ")
                ),
            };
            let wanted = match kind {
                LinkKind::Round => "one number for a round link: its inside diameter in mm",
                LinkKind::Cable => "[length, width] for a cable link: its inside in mm",
            };
            return Err(bad(&key("inner_mm"), given, wanted.into()));
        }
    };
    let (least_w, least_l) = Link::least_inside_mm(c.wire_mm, clearance);
    let inner = || {
        if kind == LinkKind::Round {
            shown(length)
        } else {
            format!("[{}, {}]", shown(length), shown(width))
        }
    };
    for v in [length, width] {
        if !(v.is_finite() && v > 0.0 && v <= MAX_INSIDE_MM) {
            return Err(bad(
                &key("inner_mm"),
                inner(),
                format!("inside sizes above 0 and at most {MAX_INSIDE_MM} mm"),
            ));
        }
    }
    if width > length {
        return Err(bad(
            &key("inner_mm"),
            inner(),
            "the inside length (first) at least the width (second)".into(),
        ));
    }
    if width < least_w - 1e-9 || length < least_l - 1e-9 {
        let least = match kind {
            LinkKind::Round => shown(least_l.max(least_w)),
            LinkKind::Cable => format!("[{}, {}]", shown(least_l), shown(least_w)),
        };
        return Err(bad(
            &key("inner_mm"),
            inner(),
            format!(
                "at least {least} mm, for a {} mm wire to pass through its neighbour with the {} mm clearance (a larger inside, a finer wire or a smaller clearance_mm)",
                shown(c.wire_mm),
                shown(clearance)
            ),
        ));
    }
    let link = Link {
        kind,
        wire_mm: c.wire_mm,
        inner_length_mm: length,
        inner_width_mm: width,
    };
    let count = count_of(c, &link, (at, clearance), bad)?;
    Ok(Chain { link, count })
}

/// How many links the `[[chain]]` `c` (at `at`) has: its count, or as many as make its
/// length with `clearance` between neighbours.
fn count_of(
    c: &ChainFile,
    link: &Link,
    (at, clearance): (&str, f64),
    bad: &dyn Fn(&str, String, String) -> InputError,
) -> Result<usize, InputError> {
    let key = |k: &str| format!("{at}.{k}");
    Ok(match (c.length_mm, c.count) {
        (Some(_), Some(_)) => {
            return Err(bad(
                &key("count"),
                c.count.unwrap_or(0).to_string(),
                "either length_mm or count, not both".into(),
            ))
        }
        (None, None) => {
            return Err(bad(
                at,
                "no length".into(),
                "length_mm (end to end) or count (links)".into(),
            ))
        }
        (Some(l), None) => {
            let least = link.outer_length_mm() + link.pitch_mm(clearance);
            if !(l.is_finite() && (least..=MAX_LENGTH_MM).contains(&l)) {
                return Err(bad(
                    &key("length_mm"),
                    shown(l),
                    format!("from {} mm (two links) to {MAX_LENGTH_MM} mm", shown(least)),
                ));
            }
            Chain::count_for(link, l, clearance)
        }
        (None, Some(n)) => {
            if !(2..=MAX_LINKS).contains(&n) {
                return Err(bad(
                    &key("count"),
                    n.to_string(),
                    format!("from 2 to {MAX_LINKS} links"),
                ));
            }
            n
        }
    })
}
