//! The sheet stage: the reliefs the layout put on the piece's sheet (its surface
//! unrolled, mm) grouped by what they do to the solid, and unioned in 2D — seams,
//! hairlines, halves of a pattern all round a band, relief cut back short of a cutter.
//!
//! Uses [`crate::layout`] (the placed elements), [`crate::design`] and `geom`;
//! both the 3D build ([`crate::pipeline`]) and the flat drawings ([`crate::flat`]) start
//! here.

use std::collections::BTreeMap;

use glam::DVec2;
use manifold_rust::cross_section::CrossSection;

use crate::design::{Design, Operation};
use crate::geom::{region, Outline, Tolerance};
use crate::layout::{self, Features, Placed, Put};

pub use crate::element::OVERLAP_MM;

/// What a group of motifs does, and between which offsets from the surface its bodies
/// run (µm, as keys).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GroupKey {
    /// Cuts the solid (engrave, pierce) rather than adds to it.
    pub cuts: bool,
    /// Lower offset, µm.
    pub low_um: i64,
    /// Upper offset, µm.
    pub high_um: i64,
    /// Taper (draft) of the walls, micro-degrees.
    pub taper_udeg: i64,
}

impl GroupKey {
    /// The offsets, mm.
    pub fn offsets_mm(&self) -> (f64, f64) {
        (self.low_um as f64 / 1e6, self.high_um as f64 / 1e6)
    }

    /// How far the walls draw in at the body's top and bottom, mm: a raised motif
    /// narrows towards its top, a recess towards its floor (both draw out of a mould).
    pub fn insets_mm(&self) -> (f64, f64) {
        let t = (self.taper_udeg as f64 / 1e6).to_radians().tan();
        let (low, high) = self.offsets_mm();
        if self.cuts {
            (0.0, -low * t)
        } else {
            (high * t, 0.0)
        }
    }
}

/// Motifs that are built together: one operation, one pair of offsets.
#[derive(Clone, Debug)]
pub struct Group {
    /// The operation (of the first pattern in the group; all share its kind and depth).
    pub operation: Operation,
    /// The motifs' outlines on the sheet.
    pub outlines: Vec<Outline>,
}

/// Every motif on the sheet.
#[derive(Clone, Debug)]
pub struct Laid {
    /// The groups, emboss first.
    pub groups: BTreeMap<GroupKey, Group>,
    /// The elements that are not outlines on the sheet (beads), for `bodies`.
    pub others: Vec<Put>,
    /// Elements counted: placed, by what they are, clusters, clipped, dropped.
    pub features: Features,
    /// Warnings about the layout.
    pub warnings: Vec<String>,
    /// The sheet's length (its period) and width, mm.
    pub size: DVec2,
    /// Islands of metal too small to stand that pierced motifs enclosed, cut out with
    /// them: an outline each among the groups' (not a motif of the design's).
    pub filled: usize,
}

/// Lays out every pattern of `design` on its sheet ([`layout::place`], footprints at
/// `tol`) and groups the reliefs by what they do to the solid. A copy off the piece
/// under `off_edge = "error"` is a design error (the message).
pub fn lay_out(design: &Design, tol: Tolerance) -> Result<Laid, String> {
    let mut placed = layout::place(design, tol)?;
    let filled = islands(design, &mut placed)?;
    Ok(Laid {
        filled,
        ..grouped(design, placed)
    })
}

/// The islands of metal a pierced pattern's overlapping motifs enclose (holes in the
/// union of its outlines): each would fall out of the piece. One smaller every way than
/// the thinnest wall the process makes cannot stand anyway and is cut out with the holes
/// (its outline joins the pattern's), said in a warning; a larger one is refused, where
/// it is and what to change. An island round a
/// stud's post is left to the solid's check, which names the post. How many were cut out.
fn islands(design: &Design, placed: &mut Placed) -> Result<usize, String> {
    let post = match &design.piece {
        crate::piece::Piece::Pendant(p) => p.post_on_sheet(),
        _ => None,
    };
    let wall = design.process.min_wall_mm;
    let mut fills = Vec::new();
    for (i, p) in design.patterns.iter().enumerate() {
        if !matches!(p.operation, Operation::Pierce) {
            continue;
        }
        let puts: Vec<&Put> = placed.puts.iter().filter(|q| q.pattern == i).collect();
        let loops: Vec<&[DVec2]> = puts
            .iter()
            .flat_map(|q| &q.outlines)
            .map(|o| o.points.as_slice())
            .collect();
        if loops.len() < 2 {
            continue;
        }
        let holes: Vec<Vec<DVec2>> = region(&loops)
            .to_polygons()
            .iter()
            .map(|ring| {
                ring.iter()
                    .map(|q| DVec2::new(q.x, q.y))
                    .collect::<Vec<_>>()
            })
            .filter(|ring| crate::geom::signed_area(ring) < 0.0)
            .filter(|ring| {
                post.is_none_or(|(at, _)| {
                    !crate::geom::inside_loops(at, std::slice::from_ref(ring))
                })
            })
            .collect();
        let Some(first) = puts.first() else { continue };
        let mut small = 0;
        for ring in holes {
            let o = Outline::new(ring);
            let (lo, hi) = o.bounds();
            if (hi - lo).max_element() >= wall {
                return Err(format!(
                    "pattern[{i}]: its pierced motifs overlap round an island of metal {:.2} mm across {}, which would fall out; space them apart so metal joins it to the piece (fewer or smaller motifs, a cluster's units on a larger radius), or emboss or engrave them",
                    (hi - lo).max_element(),
                    where_on(design, placed.size, 0.5 * (lo + hi)),
                ));
            }
            let mut ring = o.points;
            ring.reverse();
            let mut fill = (*first).clone();
            fill.outlines = vec![Outline::new(ring)];
            fills.push(fill);
            small += 1;
        }
        if small > 0 {
            let (n, s) = if small == 1 {
                ("an island", "")
            } else {
                ("islands", "s")
            };
            let many = if small == 1 {
                String::new()
            } else {
                format!("{small} ")
            };
            placed.warnings.push(format!(
                "pattern[{i}]: its pierced motifs overlap round {many}{n} of metal smaller than the thinnest wall {} makes ({wall:.2} mm), which would fall out; the island{s} {} cut out with the holes",
                design.process.name,
                if small == 1 { "is" } else { "are" },
            ));
        }
    }
    let filled = fills.len();
    placed.puts.extend(fills);
    Ok(filled)
}

/// Where the sheet point `at` is, in words: from the centre of a piece with an outline,
/// along and across a band or a bell's sheet otherwise.
fn where_on(design: &Design, size: DVec2, at: DVec2) -> String {
    if design.piece.sheet_domain().is_some() {
        layout::from_the_centre(at, size)
    } else {
        format!("{:.2} mm round and {:.2} mm across its face", at.x, at.y)
    }
}

/// The reliefs of `placed` grouped by operation and offsets; everything else passed on.
pub fn grouped(design: &Design, placed: Placed) -> Laid {
    let depth = design.piece.pierce_depth_mm();
    let max_emboss = design
        .patterns
        .iter()
        .filter_map(|p| match p.operation {
            Operation::Emboss { height_mm } => Some(height_mm),
            _ => None,
        })
        .fold(0.0, f64::max);
    // Cutters rise above any embossing so they cut it too.
    let top_cut = max_emboss + OVERLAP_MM;
    let keys: Vec<GroupKey> = design
        .patterns
        .iter()
        .map(|p| {
            let (cuts, low, high) = match p.operation {
                Operation::Emboss { height_mm } => (false, -OVERLAP_MM, height_mm),
                Operation::Engrave { depth_mm } => (true, -depth_mm, top_cut),
                Operation::Pierce => (true, -depth - OVERLAP_MM, top_cut),
            };
            GroupKey {
                cuts,
                low_um: (low * 1e6).round() as i64,
                high_um: (high * 1e6).round() as i64,
                taper_udeg: (p.taper.to_degrees() * 1e6).round() as i64,
            }
        })
        .collect();
    let mut groups: BTreeMap<GroupKey, Group> = BTreeMap::new();
    let mut others = Vec::new();
    for put in placed.puts {
        if put.element.relief().is_none() {
            others.push(put);
            continue;
        }
        let p = &design.patterns[put.pattern];
        groups
            .entry(keys[put.pattern])
            .or_insert_with(|| Group {
                operation: p.operation,
                outlines: Vec::new(),
            })
            .outlines
            .extend(put.outlines);
    }
    Laid {
        groups,
        others,
        features: placed.features,
        warnings: placed.warnings,
        size: placed.size,
        filled: 0,
    }
}

/// A group's reliefs unioned on the sheet as the face construction takes them: every
/// group in one piece clear of the seam, its walls straight.
#[derive(Clone, Debug)]
pub(crate) struct FaceGroup {
    /// What the group does and between which offsets.
    pub key: GroupKey,
    /// Its operation.
    pub operation: Operation,
    /// Its outlines unioned, without hairlines finer than the tolerance.
    pub shapes: Vec<Shape>,
}

/// The groups of `laid` for the face construction, on a sheet closed round `period` mm
/// (a band) or open (`None`, a plate), each unioned without hairlines finer than `tol`
/// mm, relief cut back short of the cutters as the kernel's is; with the seam the sheet
/// must be cut at, where no gap between the groups' shapes runs across the sheet (a
/// pattern all round, or groups that between them leave none): then every group is cut
/// to the one window from the seam ([`cut_windows`]), its pieces across the seam meeting
/// point for point. `None` where the window's seam would pass within a hair of a corner
/// of a shape.
pub(crate) fn for_face(
    laid: &Laid,
    period: Option<f64>,
    tol: f64,
) -> Option<(Vec<FaceGroup>, Option<f64>)> {
    let face_group = |key: &GroupKey, group: &Group, shapes| FaceGroup {
        key: *key,
        operation: group.operation,
        shapes,
    };
    // Relief cut back short of where a cutter takes its wall away, as the kernel's is
    // ([`for_kernel`]): the two never touch on the face.
    let cut = relief_cut(laid, period);
    let less = |key: &GroupKey| if key.cuts { None } else { cut.as_ref() };
    let Some(p) = period else {
        let groups = laid.groups.iter();
        let out =
            groups.map(|(k, g)| face_group(k, g, union_on_sheet_less(&g.outlines, less(k), tol)));
        return Some((out.collect(), None));
    };
    let every: Vec<Outline> = laid
        .groups
        .values()
        .flat_map(|g| g.outlines.clone())
        .collect();
    if every.is_empty() || seam_gap(&every, p).is_some() {
        let mut out = Vec::with_capacity(laid.groups.len());
        for (key, group) in &laid.groups {
            let [batch] = seam_batches(&group.outlines, p).try_into().ok()?;
            out.push(face_group(
                key,
                group,
                union_on_sheet_less(&batch, less(key), tol),
            ));
        }
        return Some((out, None));
    }
    // The seam in the widest gap between the outlines' corners (the union's corners
    // where they cross are checked on the face: [`crate::solid::band_relief_from`]).
    let corners = every
        .iter()
        .flat_map(|o| o.points.iter().map(|q| (q.x, q.x)));
    let (width, at) = crate::geom::widest_periodic_gap(corners, p)?;
    if width < SEAM_CLEARANCE_MM {
        return None;
    }
    let start = at.rem_euclid(p);
    let out = laid
        .groups
        .iter()
        .map(|(k, g)| {
            let shapes = union_in_window(&g.outlines, p, start, less(k), tol);
            face_group(k, g, shapes)
        })
        .collect();
    Some((out, Some(start)))
}

/// The union of `outlines` on a sheet closed round `period` mm, in the one window
/// `start .. start + period`: each outline moved by whole periods to have its middle in
/// the window, and copied a period back or on where it runs over the window's end or
/// start, less `cut`; cut there point for point ([`cut_windows`]). This is the flat
/// pattern a maker cuts, and the face construction's sheet from a seam at `start`. On an
/// open sheet (`period` not finite), the union.
pub(crate) fn union_in_window(
    outlines: &[Outline],
    period: f64,
    start: f64,
    cut: Option<&CrossSection>,
    hair: f64,
) -> Vec<Shape> {
    if !period.is_finite() {
        return union_on_sheet_less(outlines, cut, hair);
    }
    let end = start + period;
    let mut copies = Vec::with_capacity(outlines.len() + outlines.len() / 8);
    for o in outlines {
        let (lo, hi) = o.bounds();
        let k = ((0.5 * (lo.x + hi.x) - start) / period).floor();
        let home = o.placed(0.0, DVec2::new(-k * period, 0.0));
        let (lo, hi) = home.bounds();
        if hi.x > end {
            copies.push(home.placed(0.0, DVec2::new(-period, 0.0)));
        }
        if lo.x < start {
            copies.push(home.placed(0.0, DVec2::new(period, 0.0)));
        }
        copies.push(home);
    }
    if copies.is_empty() {
        return Vec::new();
    }
    let all = union_less(&copies, cut, hair);
    cut_windows(&all, heights(&copies), &[start, end], &[0])
        .pop()
        .unwrap_or_default()
}

/// How wide a gap between the corners of the shapes the face construction's seam must
/// find, mm: well over the snap that moves a corner onto a facet line.
const SEAM_CLEARANCE_MM: f64 = 1e-3;

/// A group's reliefs unioned on the sheet as the boolean kernel takes them.
#[derive(Clone, Debug)]
pub(crate) struct KernelGroup {
    /// What the group does and between which offsets.
    pub key: GroupKey,
    /// Its operation.
    pub operation: Operation,
    /// Its shapes.
    pub shapes: KernelShapes,
    /// How long its 2D unions took, ms.
    pub union_ms: f64,
}

/// A group's shapes for the kernel.
#[derive(Clone, Debug)]
pub(crate) enum KernelShapes {
    /// A pattern all round a closed sheet with no gap for the seam: two halves that meet
    /// edge to edge ([`wrapped_halves`]), joined before the kernel sees them; with the
    /// same in batches where they were asked for, in case the joined halves cannot be
    /// built (their walls cross where the normals meet).
    Halves {
        /// The halves, in [0, period/2] and [−period/2, 0].
        halves: [Vec<Shape>; 2],
        /// The group in batches clear of the seam, where asked for.
        batches: Option<Vec<Vec<Shape>>>,
    },
    /// Batches that are each clear of the seam (one on an open sheet or with a gap).
    Batches(Vec<Vec<Shape>>),
}

/// The groups of `laid` for the kernel, one by one as they are wanted, on a sheet
/// closed round `period` mm or open: each unioned; relief (not drafted) cut back an
/// overlap short of where a cutter takes the wall away ([`cut_away`]: nothing to cut
/// back without relief); gaps and necks finer than `tol` mm closed or cut where the
/// walls are straight (a drafted wall insets its shape on its own terms, and the
/// offsets' corners made it pinch). A group all round the sheet comes in halves, also
/// in batches where `batches_too` says so.
pub(crate) fn for_kernel<'a>(
    laid: &'a Laid,
    period: Option<f64>,
    tol: f64,
    batches_too: impl Fn(&GroupKey) -> bool + 'a,
) -> impl Iterator<Item = KernelGroup> + 'a {
    let cut = relief_cut(laid, period);
    laid.groups.iter().map(move |(key, group)| {
        let t = std::time::Instant::now();
        let less = if key.cuts { None } else { cut.as_ref() };
        let straight = key.insets_mm() == (0.0, 0.0);
        let hair = if straight { tol } else { 0.0 };
        let in_batches = || {
            let batches = match period {
                Some(p) => seam_batches(&group.outlines, p),
                None => vec![group.outlines.clone()],
            };
            batches
                .iter()
                .map(|b| union_on_sheet_less(b, less, hair))
                .collect::<Vec<_>>()
        };
        let shapes = match period {
            Some(p) if straight && seam_gap(&group.outlines, p).is_none() => KernelShapes::Halves {
                halves: wrapped_halves(&group.outlines, p, less, tol),
                batches: batches_too(key).then(in_batches),
            },
            _ => KernelShapes::Batches(in_batches()),
        };
        KernelGroup {
            key: *key,
            operation: group.operation,
            shapes,
            union_ms: t.elapsed().as_secs_f64() * 1e3,
        }
    })
}

/// How far a corner may reach in a mitred offset ([`without_hairlines`]), in multiples
/// of the offset: tips finer than about 2° are squared off.
const MITER_LIMIT: f64 = 50.0;

/// `region` with every gap and every neck narrower than twice `hair` mm closed or cut
/// through: grown by `hair`, shrunk by twice that and grown back (a closing, then an
/// opening), with mitred corners, so every corner and every edge comes back where it
/// was. A slit a fraction of a µm wide between two motifs that nearly touch, or a neck
/// as thin, is finer than the build's tolerance (`hair`): on the surface the facets on
/// its two sides sag by up to that and would cross. A region with no such place
/// (`geom::has_hairline`) is returned as it is.
///
/// A hole narrower than twice `hair` (its area over half its perimeter) goes too: where
/// the facets of motifs that just overlap fail to cover each other, a sliver a few µm
/// wide is left between them, which a piercing would cut free as a loose piece the
/// design does not have.
pub(crate) fn without_hairlines(region: &CrossSection, hair: f64) -> CrossSection {
    if hair <= 0.0 {
        return region.clone();
    }
    let mut loops: Vec<Vec<DVec2>> = region
        .to_polygons()
        .iter()
        .map(|ring| ring.iter().map(|p| DVec2::new(p.x, p.y)).collect())
        .collect();
    let pinhole = |ring: &Vec<DVec2>| {
        let area = crate::geom::signed_area(ring);
        let perimeter: f64 = (0..ring.len())
            .map(|k| ring[k].distance(ring[(k + 1) % ring.len()]))
            .sum();
        area < 0.0 && -2.0 * area < 2.0 * hair * perimeter
    };
    let mut region = std::borrow::Cow::Borrowed(region);
    if loops.iter().any(pinhole) {
        loops.retain(|ring| !pinhole(ring));
        let rings: Vec<&[DVec2]> = loops.iter().map(|r| r.as_slice()).collect();
        region = std::borrow::Cow::Owned(crate::geom::region(&rings));
    }
    // Most regions have none: looking is far cheaper than the offsets.
    if !crate::geom::has_hairline(&loops, 2.0 * hair, MITER_LIMIT) {
        return region.into_owned();
    }
    let mitred = |r: &CrossSection, d: f64| r.offset_with_params(d, 2, MITER_LIMIT, 0);
    mitred(&mitred(&mitred(&region, hair), -2.0 * hair), hair)
}

/// A clipper region as separate shapes, each its outer loop first, then its holes.
fn shapes_of(region: &CrossSection) -> Vec<Shape> {
    region
        .decompose()
        .iter()
        .map(|part| {
            let mut loops: Vec<Vec<DVec2>> = part
                .to_polygons()
                .into_iter()
                .map(|ring| ring.iter().map(|p| DVec2::new(p.x, p.y)).collect())
                .collect();
            // Outer loop (positive area) first.
            loops.sort_by(|a, b| {
                crate::geom::signed_area(b).total_cmp(&crate::geom::signed_area(a))
            });
            loops
        })
        .filter(|loops| !loops.is_empty())
        .collect()
}

/// One shape on the sheet: its outer loop first, then its holes.
pub type Shape = Vec<Vec<DVec2>>;

/// Splits outlines on a periodic sheet of `period` mm into batches that can each be
/// unioned in one plane: every outline is moved by whole periods to lie in one window
/// that starts in a gap no outline covers. With no gap (a continuous border), the
/// outlines are split into two halves, each with a gap of its own, to be unioned in 3D.
pub(crate) fn seam_batches(outlines: &[Outline], period: f64) -> Vec<Vec<Outline>> {
    match seam_gap(outlines, period) {
        Some(start) => vec![outlines
            .iter()
            .map(|o| {
                let (lo, _) = o.bounds();
                let shift = ((lo.x - start) / period).floor() * period;
                o.placed(0.0, DVec2::new(-shift, 0.0))
            })
            .collect()],
        None if outlines.len() > 1 => {
            let mid = |o: &Outline| {
                let (lo, hi) = o.bounds();
                (0.5 * (lo.x + hi.x)).rem_euclid(period)
            };
            let (a, b): (Vec<Outline>, Vec<Outline>) = outlines
                .iter()
                .cloned()
                .partition(|o| mid(o) < period / 2.0);
            [a, b]
                .into_iter()
                .filter(|h| !h.is_empty())
                .flat_map(|h| seam_batches(&h, period))
                .collect()
        }
        None => vec![outlines.to_vec()],
    }
}

/// The union of `outlines` on a sheet closed round `period` mm that no gap crosses (a
/// border all round, an all-over packing), less `cut` (see [`union_on_sheet_less`]), as
/// two halves that meet edge to edge instead of overlapping: the region cut along
/// x = 0 and x = ±period/2, its pieces in [0, period/2] and in [−period/2, 0]. Every
/// point of a cut lies exactly on its line, at the same y on both sides of it (x = period/2
/// and x = −period/2 being one line round the piece), so the two halves' cut walls
/// coincide and the 3D union meets no overlapping faces.
pub(crate) fn wrapped_halves(
    outlines: &[Outline],
    period: f64,
    cut: Option<&CrossSection>,
    hair: f64,
) -> [Vec<Shape>; 2] {
    let half = 0.5 * period;
    let (all, span) = wrapped_union(outlines, period, cut, hair);
    let mut windows = cut_windows(&all, span, &[-half, 0.0, half], &[1, 0]).into_iter();
    let upper = windows.next().unwrap_or_default();
    [upper, windows.next().unwrap_or_default()]
}

/// The union of `outlines` on a sheet closed round `period` mm, less `cut`, without
/// hairlines finer than `hair` mm, each outline copied a period either way of where its
/// middle lies within half a period of 0 (so the union is whole over −period..period);
/// with the heights (y) it spans.
fn wrapped_union(
    outlines: &[Outline],
    period: f64,
    cut: Option<&CrossSection>,
    hair: f64,
) -> (CrossSection, (f64, f64)) {
    let copies: Vec<Outline> = outlines
        .iter()
        .flat_map(|o| {
            let (lo, hi) = o.bounds();
            let home = -(0.5 * (lo.x + hi.x) / period).round() * period;
            [-period, 0.0, period].map(|dx| o.placed(0.0, DVec2::new(home + dx, 0.0)))
        })
        .collect();
    (union_less(&copies, cut, hair), heights(&copies))
}

/// The heights (y) `outlines` span.
fn heights(outlines: &[Outline]) -> (f64, f64) {
    outlines
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), o| {
            let (l, h) = o.bounds();
            (a.min(l.y), b.max(h.y))
        })
}

/// `all` (a region on a sheet closed round a period, spanning heights `span`) cut along
/// the sorted `lines` — the last a period on from the first, one line round the piece —
/// into the windows between them, in the order `order` names them (k: the window from
/// `lines[k]` to `lines[k + 1]`). The clip rounds to its own grid: each cut point is put
/// back exactly on its line and, where the points on the line's two sides differ by that
/// rounding, at one y (the first window's), so pieces that meet across a line meet point
/// for point and their cut walls coincide.
fn cut_windows(
    all: &CrossSection,
    span: (f64, f64),
    lines: &[f64],
    order: &[usize],
) -> Vec<Vec<Shape>> {
    const SNAP: f64 = 1e-6;
    let m = lines.len() - 1;
    // Per line (mod the period): which side (0 left of it, 1 right) set its heights, and
    // them, sorted.
    let mut heights: Vec<Option<(usize, Vec<f64>)>> = vec![None; m];
    let mut out = Vec::with_capacity(order.len());
    for &k in order {
        let (x0, x1) = (lines[k], lines[k + 1]);
        let rect = [
            DVec2::new(x0, span.0 - 1.0),
            DVec2::new(x1, span.0 - 1.0),
            DVec2::new(x1, span.1 + 1.0),
            DVec2::new(x0, span.1 + 1.0),
        ];
        let mut shapes = shapes_of(&all.intersection(&region(&[&rect])));
        // Its left line, seen from its right (side 1), then its right line from its left.
        for (line, side) in [(k, 1), (k + 1, 0)] {
            let x = lines[line];
            let set = &mut heights[line % m];
            let known = set
                .as_ref()
                .filter(|(s, _)| *s != side)
                .map(|(_, ys)| ys.clone());
            let mut own = Vec::new();
            for p in shapes.iter_mut().flatten().flatten() {
                if (p.x - x).abs() >= SNAP {
                    continue;
                }
                p.x = x;
                match &known {
                    Some(ys) => {
                        let i = ys.partition_point(|&y| y < p.y);
                        let near = [i.saturating_sub(1), i.min(ys.len().saturating_sub(1))]
                            .into_iter()
                            .filter_map(|j| ys.get(j).copied())
                            .filter(|y| (y - p.y).abs() < SNAP)
                            .min_by(|a, b| (a - p.y).abs().total_cmp(&(b - p.y).abs()));
                        if let Some(y) = near {
                            p.y = y;
                        }
                    }
                    None => own.push(p.y),
                }
            }
            if known.is_none() {
                let entry = set.get_or_insert((side, Vec::new()));
                entry.1.extend(own);
                entry.1.sort_by(f64::total_cmp);
            }
        }
        // Points the snap made one: once; a spike the clip left along a cut, now flat: gone.
        for shape in shapes.iter_mut() {
            for ring in shape.iter_mut() {
                drop_spikes(ring);
            }
            shape.retain(|ring| ring.len() >= 3);
        }
        shapes.retain(|shape| !shape.is_empty());
        out.push(shapes);
    }
    out
}

/// `ring` without repeated points, and without any point where it turns straight back
/// along the line it came (a spike of no width), until none is left.
fn drop_spikes(ring: &mut Vec<DVec2>) {
    loop {
        ring.dedup();
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        let n = ring.len();
        if n < 3 {
            return;
        }
        let back = (0..n).find(|&i| {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            (b - a).perp_dot(c - b) == 0.0 && (b - a).dot(c - b) < 0.0
        });
        match back {
            Some(i) => {
                ring.remove(i);
            }
            None => return,
        }
    }
}

/// A sheet x (mod `period`) that no outline's x-extent covers: the middle of the widest
/// gap, or `None`.
pub(crate) fn seam_gap(outlines: &[Outline], period: f64) -> Option<f64> {
    crate::geom::periodic_gap(
        outlines.iter().map(|o| {
            let (lo, hi) = o.bounds();
            (lo.x, hi.x)
        }),
        period,
    )
}

/// The union of `outlines` on the sheet, as separate shapes (outer loop, then holes),
/// without gaps or necks finer than twice `hair` mm ([`without_hairlines`]).
#[cfg(test)]
pub(crate) fn union_on_sheet(outlines: &[Outline], hair: f64) -> Vec<Shape> {
    union_on_sheet_less(outlines, None, hair)
}

/// What relief is cut back by: the cutters of `laid` grown by the overlap
/// ([`cut_away`]), where there is relief to cut back.
fn relief_cut(laid: &Laid, period: Option<f64>) -> Option<CrossSection> {
    let relief = laid.groups.keys().any(|k| !k.cuts);
    relief
        .then(|| cut_away(&laid.groups, period, OVERLAP_MM))
        .flatten()
}

/// Where the cutting groups (engrave, pierce) of `groups` take the solid away, grown by
/// `margin` mm; on a sheet closed round `period` mm, with copies a period either way so
/// it covers any window. None when nothing cuts.
pub(crate) fn cut_away(
    groups: &BTreeMap<GroupKey, Group>,
    period: Option<f64>,
    margin: f64,
) -> Option<CrossSection> {
    let shifts: &[f64] = match period {
        Some(p) => &[-p, 0.0, p],
        None => &[0.0],
    };
    let copies: Vec<Outline> = groups
        .iter()
        .filter(|(k, _)| k.cuts)
        .flat_map(|(_, g)| g.outlines.iter())
        .flat_map(|o| shifts.iter().map(|&dx| o.placed(0.0, DVec2::new(dx, 0.0))))
        .collect();
    if copies.is_empty() {
        return None;
    }
    let loops: Vec<&[DVec2]> = copies.iter().map(|o| o.points.as_slice()).collect();
    Some(region(&loops).offset(margin))
}

/// The union of `outlines` on the sheet, as separate shapes (outer loop, then holes),
/// without gaps or necks finer than twice `hair` mm ([`without_hairlines`]), less `cut`
/// (see [`cut_away`]): the relief a cutter would take away anyway is left out in 2D, so
/// no relief wall runs along (or a hair from) a cutter's, the near-coincidence the 3D
/// boolean is weakest at, and on the face relief and cutter never touch.
pub(crate) fn union_on_sheet_less(
    outlines: &[Outline],
    cut: Option<&CrossSection>,
    hair: f64,
) -> Vec<Shape> {
    shapes_of(&union_less(outlines, cut, hair))
}

/// The union of `outlines` less `cut`, without hairlines finer than `hair` mm, as a
/// region.
fn union_less(outlines: &[Outline], cut: Option<&CrossSection>, hair: f64) -> CrossSection {
    let loops: Vec<&[DVec2]> = outlines.iter().map(|o| o.points.as_slice()).collect();
    let all = match cut {
        Some(c) => region(&loops).difference(c),
        None => region(&loops),
    };
    without_hairlines(&all, hair)
}

#[cfg(test)]
mod tests;
