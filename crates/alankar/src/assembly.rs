//! Pieces of many parts: an assembly file (its own `[assembly]` table) and what it builds.
//! So far its chains: cable or round links of a wire, by length or count, laid straight
//! as they hang, each link a part apart from the others, passing through its neighbours
//! with a clearance so a chain printed in place moves. Each distinct part is built and
//! checked once and placed as often as the assembly has it (a 3MF's build items place one
//! object many times).
//!
//! ```toml
//! [assembly]
//! metal = "silver-925"
//! clearance_mm = 0.25      # the least gap between two parts (the default)
//!
//! [[chain]]
//! link = "cable"           # or "round" (inner_mm one number)
//! wire_mm = 0.8
//! inner_mm = [4.0, 2.4]    # inside length × width
//! length_mm = 250          # or count = 61
//! ```
//!
//! Uses `wire` (through [`chain`]), `check`, `stone` (the gap between two bodies),
//! `metal`, `mesh`, `geom` and `input`.

use glam::{DAffine3, DVec3};
use rayon::prelude::*;
use serde::Deserialize;

use crate::geom::Tolerance;
use crate::input::InputError;
use crate::mesh::Mesh;
use crate::metal::Metal;

pub mod chain;

pub use chain::{Chain, Link, LinkKind};

/// The least gap between two parts when the file names none, mm: links printed in place
/// move free of one another.
pub const DEFAULT_CLEARANCE_MM: f64 = 0.25;
/// Allowed clearance, mm.
pub const CLEARANCE_RANGE_MM: (f64, f64) = (0.05, 2.0);
/// Allowed link wire, mm.
pub const WIRE_RANGE_MM: (f64, f64) = (0.3, 4.0);
/// The largest inside length or width of a link, mm.
pub const MAX_INSIDE_MM: f64 = 40.0;
/// The most links one assembly may have.
pub const MAX_LINKS: usize = 20_000;
/// The longest chain, mm.
pub const MAX_LENGTH_MM: f64 = 5_000.0;

/// Whether `text` is an assembly file (it has an `[assembly]` table), not a design.
pub fn is_assembly(text: &str) -> bool {
    text.parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("assembly"))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AssemblyFile {
    assembly: AssemblyTable,
    #[serde(default)]
    chain: Vec<ChainFile>,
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

/// A validated assembly.
#[derive(Clone, Debug)]
pub struct Assembly {
    /// Its name (the file's, unless it gives one).
    pub name: String,
    /// Its metal.
    pub metal: Metal,
    /// The least gap between two parts, mm.
    pub clearance_mm: f64,
    /// The chordal tolerance.
    pub tolerance: Tolerance,
    /// Its chains, in file order.
    pub chains: Vec<Chain>,
}

/// Parses and validates assembly text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Assembly, InputError> {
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
    if raw.chain.is_empty() {
        return Err(bad(
            "chain",
            "none".into(),
            "at least one [[chain]] (link, wire_mm, inner_mm, and length_mm or count)".into(),
        ));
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
    let name = a.name.clone().unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .map_or("assembly".into(), |s| s.to_string_lossy().into_owned())
    });
    Ok(Assembly {
        name,
        metal,
        clearance_mm,
        tolerance,
        chains,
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

/// `Ok` where `v` lies in `range`, else what is allowed.
fn in_range(v: f64, (lo, hi): (f64, f64)) -> Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("a number from {} to {} mm", shown(lo), shown(hi)))
    }
}

/// A value as a message shows it: a few decimals, no trailing zeros.
fn shown(v: f64) -> String {
    if v.is_finite() {
        crate::stone::shown(v)
    } else {
        format!("{v}")
    }
}

/// A distinct part of an assembly, built and checked once.
#[derive(Clone, Debug)]
pub struct Part {
    /// Its name ("cable link 0.8 mm wire, 4 × 2.4 mm inside").
    pub name: String,
    /// Its closed mesh about its own middle, mm.
    pub mesh: Mesh,
    /// The checker's verdict on it as a file holds it.
    pub checks: crate::check::MeshChecks,
}

/// A part where the assembly has it.
#[derive(Clone, Copy, Debug)]
pub struct Placed {
    /// Which part ([`Built::parts`]).
    pub part: usize,
    /// Where: the part's own frame to the assembly's.
    pub pose: DAffine3,
}

/// An assembly built: its distinct parts, where each is placed, and the report.
#[derive(Clone, Debug)]
pub struct Built {
    /// Each distinct part once.
    pub parts: Vec<Part>,
    /// Every part placed.
    pub placed: Vec<Placed>,
    /// What was built, counted and measured.
    pub report: Report,
}

/// One line of the bill of parts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BillLine {
    /// The part's name.
    pub name: String,
    /// How many the assembly has.
    pub count: usize,
    /// One's volume, mm³.
    pub volume_mm3: f64,
    /// One's weight, g.
    pub weight_g_each: f64,
    /// All of them, g.
    pub weight_g: f64,
    /// Its triangles.
    pub triangles: usize,
}

/// What an assembly built into.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// Its name.
    pub name: String,
    /// Its metal's key.
    pub metal: &'static str,
    /// The least gap asked between two parts, mm.
    pub clearance_mm: f64,
    /// The bill: each distinct part, its count and weight.
    pub bill: Vec<BillLine>,
    /// Parts in all.
    pub parts: usize,
    /// Each chain's length end to end, pulled straight, mm.
    pub chain_lengths_mm: Vec<f64>,
    /// The whole's weight, g.
    pub weight_g: f64,
    /// The heaviest part's name.
    pub heaviest: String,
    /// The least gap measured between two parts that come near each other, mm (each
    /// vertex of one to the nearest triangle of the other, both ways).
    pub least_gap_mm: f64,
    /// Pairs of parts measured.
    pub pairs_measured: usize,
    /// Whether every link passes through each of its neighbours.
    pub linked: bool,
    /// The whole's bounds, mm.
    pub size_mm: [f64; 3],
    /// How long the build took, ms.
    pub total_ms: f64,
}

/// Why an assembly was not built.
#[derive(Debug, thiserror::Error)]
pub enum AssemblyError {
    /// A part could not be made.
    #[error("{0}")]
    Part(String),
    /// Two parts touch, come closer than the clearance, or are not linked.
    #[error("{0}")]
    Parts(String),
}

/// Builds `assembly`: each distinct link once, checked, placed along its chain; refused
/// where two parts come closer than the clearance or a link does not pass through its
/// neighbour (measured on the meshes).
pub fn build(assembly: &Assembly) -> Result<Built, AssemblyError> {
    let t0 = std::time::Instant::now();
    let tol = assembly.tolerance;
    let c = assembly.clearance_mm;
    let mut parts: Vec<Part> = Vec::new();
    let mut placed = Vec::new();
    let mut lengths = Vec::new();
    // Side by side across y, a link's width and a clearance apart.
    let mut across = 0.0;
    for (i, chain) in assembly.chains.iter().enumerate() {
        let link = &chain.link;
        let name = link_name(link);
        let part = match parts.iter().position(|p| p.name == name) {
            Some(k) => k,
            None => {
                let mesh = link.mesh(tol).ok_or_else(|| {
                    AssemblyError::Part(format!("chain[{i}]: its link could not be swept"))
                })?;
                let checks = crate::check::check(&mesh.as_written());
                if !checks.is_valid() || checks.shells != 1 {
                    return Err(AssemblyError::Part(format!(
                        "chain[{i}]: its link is not a valid solid: {}",
                        checks.problems()
                    )));
                }
                parts.push(Part { name, mesh, checks });
                parts.len() - 1
            }
        };
        let width = link.inner_width_mm + 2.0 * link.wire_mm;
        let shift = DAffine3::from_translation(DVec3::new(0.0, across, 0.0));
        placed.extend(chain.poses(c).into_iter().map(|pose| Placed {
            part,
            pose: shift * pose,
        }));
        across += width + 2.0 * c + link.wire_mm;
        lengths.push(chain.length_mm(c));
    }
    let (least_gap_mm, pairs_measured, linked) = neighbours(assembly, &parts, &placed)?;
    Ok(Built {
        report: report(
            assembly,
            &parts,
            &placed,
            lengths,
            (least_gap_mm, pairs_measured, linked),
            t0,
        ),
        parts,
        placed,
    })
}

/// A link's name in the bill.
fn link_name(link: &Link) -> String {
    let wire = shown(link.wire_mm);
    match link.kind {
        LinkKind::Round => format!(
            "round link, {wire} mm wire, {} mm inside",
            shown(link.inner_length_mm)
        ),
        LinkKind::Cable => format!(
            "cable link, {wire} mm wire, {} × {} mm inside",
            shown(link.inner_length_mm),
            shown(link.inner_width_mm)
        ),
    }
}

/// The least gap between the placed parts that come near one another (their boxes within
/// the clearance and a little), how many pairs were measured, and whether each link
/// passes through its neighbours in its chain; refused where two parts share a point,
/// come closer than the clearance, or neighbours are not linked.
fn neighbours(
    assembly: &Assembly,
    parts: &[Part],
    placed: &[Placed],
) -> Result<(f64, usize, bool), AssemblyError> {
    let c = assembly.clearance_mm;
    let meshes: Vec<Mesh> = placed
        .par_iter()
        .map(|p| moved(&parts[p.part].mesh, &p.pose))
        .collect();
    // Pairs whose boxes come within the clearance (and a margin): swept along x.
    let boxes: Vec<(DVec3, DVec3)> = meshes
        .iter()
        .map(|m| m.bounds().unwrap_or_default())
        .collect();
    let reach = c + 0.1;
    let mut order: Vec<usize> = (0..meshes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0.x > boxes[i].1.x + reach {
                break;
            }
            let near = (boxes[i].0 - boxes[j].1).max(boxes[j].0 - boxes[i].1);
            if near.max_element() <= reach {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    let gaps: Vec<(usize, usize, f64, bool)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (a, b) = (&meshes[i], &meshes[j]);
            let meet = crate::check::apart::meeting_groups(&[a, b]).len() == 1;
            (i, j, crate::stone::report::gap(a, b), meet)
        })
        .collect();
    let mut least = f64::INFINITY;
    for &(i, j, gap, meet) in &gaps {
        if meet || gap < c - 1e-9 {
            let at = 0.5 * (boxes[i].0 + boxes[i].1);
            return Err(AssemblyError::Parts(format!(
                "parts {} and {} {} near ({:.2}, {:.2}, {:.2}) mm; the clearance is {} mm",
                i + 1,
                j + 1,
                if meet {
                    "touch".to_string()
                } else {
                    format!("come {gap:.3} mm apart")
                },
                at.x,
                at.y,
                at.z,
                shown(c)
            )));
        }
        least = least.min(gap);
    }
    // Each link and the next in its chain (placed in chain order, chains one after
    // another).
    let tol = assembly.tolerance;
    let mut first = 0;
    for (i, chain) in assembly.chains.iter().enumerate() {
        let line = chain.link.centre_line(tol);
        for k in first..first + chain.count - 1 {
            let (a, b) = (&placed[k], &placed[k + 1]);
            if !chain::linked(&line, &a.pose, &line, &b.pose) {
                return Err(AssemblyError::Parts(format!(
                    "chain[{i}]: links {} and {} do not pass through each other",
                    k - first + 1,
                    k - first + 2
                )));
            }
        }
        first += chain.count;
    }
    Ok((least, pairs.len(), true))
}

/// `mesh` at `pose`.
pub fn moved(mesh: &Mesh, pose: &DAffine3) -> Mesh {
    Mesh {
        vertices: mesh
            .vertices
            .iter()
            .map(|&v| pose.transform_point3(v))
            .collect(),
        triangles: mesh.triangles.clone(),
    }
}

/// The report of an assembly built from `parts` at `placed`.
fn report(
    assembly: &Assembly,
    parts: &[Part],
    placed: &[Placed],
    chain_lengths_mm: Vec<f64>,
    (least_gap_mm, pairs_measured, linked): (f64, usize, bool),
    t0: std::time::Instant,
) -> Report {
    let density = assembly.metal.density_g_cm3 / 1000.0;
    let bill: Vec<BillLine> = parts
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let count = placed.iter().filter(|x| x.part == k).count();
            let volume = p.mesh.volume();
            BillLine {
                name: p.name.clone(),
                count,
                volume_mm3: volume,
                weight_g_each: volume * density,
                weight_g: volume * density * count as f64,
                triangles: p.mesh.triangles.len(),
            }
        })
        .collect();
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for p in placed {
        let m = &parts[p.part].mesh;
        let (a, b) = m.bounds().unwrap_or_default();
        for k in 0..8 {
            let corner = DVec3::new(
                if k & 1 == 0 { a.x } else { b.x },
                if k & 2 == 0 { a.y } else { b.y },
                if k & 4 == 0 { a.z } else { b.z },
            );
            let q = p.pose.transform_point3(corner);
            (lo, hi) = (lo.min(q), hi.max(q));
        }
    }
    let heaviest = bill
        .iter()
        .max_by(|a, b| a.weight_g_each.total_cmp(&b.weight_g_each))
        .map_or(String::new(), |b| b.name.clone());
    Report {
        name: assembly.name.clone(),
        metal: assembly.metal.key,
        clearance_mm: assembly.clearance_mm,
        weight_g: bill.iter().map(|b| b.weight_g).sum(),
        parts: placed.len(),
        bill,
        chain_lengths_mm,
        heaviest,
        least_gap_mm,
        pairs_measured,
        linked,
        size_mm: (hi - lo).to_array(),
        total_ms: t0.elapsed().as_secs_f64() * 1e3,
    }
}

#[cfg(test)]
mod tests;
