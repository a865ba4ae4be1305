//! Pieces of many parts: an assembly file (its own `[assembly]` table) and what it builds.
//! So far its chains (cable or round links of a wire, by length or count, laid straight
//! as they hang, each link passing through its neighbours with a clearance so a chain
//! printed in place moves) and its rows of parts (a design with a loop at each end, a
//! plate or necklace segment, placed end to end, each joined to the next by a jump ring
//! through their loops). Each distinct part is built and checked once and placed as often
//! as the assembly has it (a 3MF's build items place one object many times).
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
//!
//! [[part]]
//! design = "../plate-necklace-segment.toml"   # beside the assembly file
//! count = 5
//! ring = { wire_mm = 0.8, inner_mm = 3.5 }     # a jump ring joining each to the next
//! ```
//!
//! Uses `wire` (through [`chain`]), `design` and `pipeline` (a row's part), `piece` (its
//! loops), `check`, `stone` (the gap between two bodies), `metal`, `mesh`, `geom` and
//! `input`.

use glam::{DAffine3, DVec3};
use rayon::prelude::*;

use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::metal::Metal;

pub mod chain;
mod file;
pub mod row;

pub use chain::{Chain, Link, LinkKind};
pub use file::{parse, parse_with, ReadDesign};
pub use row::Row;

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
    /// Its rows of parts joined by jump rings, in file order.
    pub rows: Vec<Row>,
    /// Its pairs (a design and its mirror image), in file order.
    pub pairs: Vec<Pair>,
}

/// A design and its mirror image side by side: a pair of earrings.
#[derive(Clone, Debug)]
pub struct Pair {
    /// The design's name (its file's).
    pub name: String,
    /// The design: the right one; the left is its mirror image.
    pub design: Box<crate::design::Design>,
    /// The gap between the two, mm.
    pub apart_mm: f64,
}

/// The gap between a pair's two when the file names none, mm.
pub const DEFAULT_APART_MM: f64 = 10.0;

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

impl Built {
    /// Each part placed as a file holds it ([`crate::export::write_parts`]): an item of its
    /// distinct part's object, named as the bill names it, of `material` and `colour`.
    pub fn file_parts<'a>(
        &'a self,
        material: &'a str,
        colour: [u8; 3],
    ) -> Vec<crate::export::Part<'a>> {
        self.placed
            .iter()
            .map(|p| crate::export::Part {
                name: &self.parts[p.part].name,
                mesh: &self.parts[p.part].mesh,
                material,
                colour,
                transform: Some(crate::export::row_affine(&p.pose)),
            })
            .collect()
    }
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
    /// Each row of parts' length, outside its first loop to outside its last, mm.
    pub row_lengths_mm: Vec<f64>,
    /// The whole's weight, g.
    pub weight_g: f64,
    /// The heaviest part's name.
    pub heaviest: String,
    /// The least gap measured between two parts that come near each other, mm (each
    /// vertex of one to the nearest triangle of the other, both ways); none where no two
    /// come within the clearance and 0.1 mm of each other's boxes.
    pub least_gap_mm: Option<f64>,
    /// Pairs of parts measured.
    pub pairs_measured: usize,
    /// Whether every link passes through each of its neighbours and every ring through
    /// the loops it joins: always, as an assembly where one does not is refused.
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

/// Builds `assembly`: each distinct part once (a link, a ring, a row's design), checked,
/// placed along its chain or row; refused where two parts come closer than the
/// clearance, a link does not pass through its neighbour or a ring through the loops it
/// joins (measured on the meshes).
pub fn build(assembly: &Assembly) -> Result<Built, AssemblyError> {
    let t0 = std::time::Instant::now();
    let c = assembly.clearance_mm;
    let mut parts: Vec<Part> = Vec::new();
    let mut placed = Vec::new();
    let (mut lengths, mut rows) = (Vec::new(), Vec::new());
    // Side by side across y, a clearance and a little apart.
    let mut across = 0.0;
    let place = |placed: &mut Vec<Placed>, part: usize, poses: Vec<DAffine3>, y: f64| {
        let shift = DAffine3::from_translation(DVec3::new(0.0, y, 0.0));
        placed.extend(poses.into_iter().map(|pose| Placed {
            part,
            pose: shift * pose,
        }));
    };
    for (i, chain) in assembly.chains.iter().enumerate() {
        let link = &chain.link;
        let part = link_part(&mut parts, link, &format!("chain[{i}]"), assembly.tolerance)?;
        place(&mut placed, part, chain.poses(c), across);
        across += link.inner_width_mm + 3.0 * link.wire_mm + 2.0 * c;
        lengths.push(chain.length_mm(c));
    }
    for (i, row) in assembly.rows.iter().enumerate() {
        let what = format!("part[{i}] ({})", row.name);
        let metal = metal_part(&row.design, &what, &row.name)?;
        let (lo, hi) = metal.mesh.bounds().unwrap_or_default();
        parts.push(metal);
        let part = parts.len() - 1;
        let ring = link_part(
            &mut parts,
            &row.ring,
            &format!("{what}'s ring"),
            assembly.tolerance,
        )?;
        let y = across - lo.y;
        place(&mut placed, part, row.part_poses(), y);
        place(&mut placed, ring, row.ring_poses(), y);
        across = y + hi.y + 2.0 * c + 1.0;
        rows.push(row.length_mm());
    }
    for (i, pair) in assembly.pairs.iter().enumerate() {
        let what = format!("pair[{i}] ({})", pair.name);
        let right = metal_part(&pair.design, &what, &format!("{} (right)", pair.name))?;
        let left = mirrored(&right.mesh);
        let checks = crate::check::check(&left.as_written());
        let (lo, hi) = right.mesh.bounds().unwrap_or_default();
        let y = across - lo.y;
        let half = 0.5 * pair.apart_mm;
        parts.push(Part {
            name: format!("{} (left, mirrored)", pair.name),
            mesh: left,
            checks,
        });
        let at = |x: f64| vec![DAffine3::from_translation(DVec3::new(x, 0.0, 0.0))];
        place(&mut placed, parts.len() - 1, at(lo.x - half), y);
        parts.push(right);
        place(&mut placed, parts.len() - 1, at(half - lo.x), y);
        across = y + hi.y + 2.0 * c + 1.0;
    }
    let (least_gap_mm, pairs_measured) = neighbours(assembly, &parts, &placed)?;
    Ok(Built {
        report: report(
            assembly,
            (&parts, &placed),
            (lengths, rows),
            (least_gap_mm, pairs_measured),
            t0,
        ),
        parts,
        placed,
    })
}

/// `design` built into a part named `name` (`what` it is, for a refusal): its metal.
fn metal_part(
    design: &crate::design::Design,
    what: &str,
    name: &str,
) -> Result<Part, AssemblyError> {
    let built =
        crate::pipeline::build(design).map_err(|e| AssemblyError::Part(format!("{what}: {e}")))?;
    if !built.stones.is_empty() {
        return Err(AssemblyError::Part(format!(
            "{what}: a part with stones is not yet placed in an assembly (its stones would be left out)"
        )));
    }
    Ok(Part {
        name: name.to_string(),
        checks: built.report.checks.clone(),
        mesh: built.mesh,
    })
}

/// `mesh`'s mirror image across x = 0, still outward.
fn mirrored(mesh: &Mesh) -> Mesh {
    Mesh {
        vertices: mesh
            .vertices
            .iter()
            .map(|v| DVec3::new(-v.x, v.y, v.z))
            .collect(),
        triangles: mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect(),
    }
}

/// The part that is `link` among `parts`, made and checked where it is not yet one
/// (`what` it is of, for a refusal).
fn link_part(
    parts: &mut Vec<Part>,
    link: &Link,
    what: &str,
    tol: Tolerance,
) -> Result<usize, AssemblyError> {
    let name = link_name(link);
    if let Some(k) = parts.iter().position(|p| p.name == name) {
        return Ok(k);
    }
    let mesh = link
        .mesh(tol)
        .ok_or_else(|| AssemblyError::Part(format!("{what}: its link could not be swept")))?;
    let checks = crate::check::check(&mesh.as_written());
    if !checks.is_valid() || checks.shells != 1 {
        return Err(AssemblyError::Part(format!(
            "{what}: its link is not a valid solid: {}",
            checks.problems()
        )));
    }
    parts.push(Part { name, mesh, checks });
    Ok(parts.len() - 1)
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
/// the clearance and a little) and how many pairs were measured; refused where two parts
/// share a point or come closer than the clearance, where a link does not pass through
/// its neighbour in its chain, or a ring through the loops it joins.
fn neighbours(
    assembly: &Assembly,
    parts: &[Part],
    placed: &[Placed],
) -> Result<(f64, usize), AssemblyError> {
    let c = assembly.clearance_mm;
    let meshes: Vec<Mesh> = placed
        .par_iter()
        .map(|p| moved(&parts[p.part].mesh, &p.pose))
        .collect();
    // Pairs whose boxes come within the clearance (and a margin).
    let boxes: Vec<Option<(DVec3, DVec3)>> = meshes.iter().map(Mesh::bounds).collect();
    let mut pairs = Vec::new();
    crate::mesh::near_pairs(&boxes, c + 0.1, |i, j| pairs.push((i.min(j), i.max(j))));
    let gaps: Vec<(usize, usize, f64, bool)> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (a, b) = (&meshes[i], &meshes[j]);
            let meet = crate::check::apart::meet(a, b);
            (i, j, crate::stone::report::gap(a, b), meet)
        })
        .collect();
    let mut least = f64::INFINITY;
    for &(i, j, gap, meet) in &gaps {
        if meet || gap < c - 1e-9 {
            let at = boxes[i].map_or(DVec3::ZERO, |(lo, hi)| 0.5 * (lo + hi));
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
    // Each row's rings, each through the right loop of one part and the left of the next.
    for (i, row) in assembly.rows.iter().enumerate() {
        let ring_line = row.ring.centre_line(tol);
        let rings = first + row.count;
        for k in 0..row.count - 1 {
            let ring = &placed[rings + k].pose;
            for (part, l) in [(first + k, &row.loops[0]), (first + k + 1, &row.loops[1])] {
                let (line, pose) = Row::loop_line(l, &placed[part].pose, tol);
                if !chain::linked(&ring_line, ring, &line, &pose) {
                    return Err(AssemblyError::Parts(format!(
                        "part[{i}]: ring {} does not pass through the loop of part {}",
                        k + 1,
                        part - first + 1
                    )));
                }
            }
        }
        first += 2 * row.count - 1;
    }
    Ok((least, pairs.len()))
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
    (parts, placed): (&[Part], &[Placed]),
    (chain_lengths_mm, row_lengths_mm): (Vec<f64>, Vec<f64>),
    (least_gap_mm, pairs_measured): (f64, usize),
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
        row_lengths_mm,
        heaviest,
        least_gap_mm: least_gap_mm.is_finite().then_some(least_gap_mm),
        pairs_measured,
        linked: true,
        size_mm: (hi - lo).to_array(),
        total_ms: t0.elapsed().as_secs_f64() * 1e3,
    }
}

#[cfg(test)]
mod tests;
