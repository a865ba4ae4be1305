//! The build: a validated [`Design`] in, one checked solid and its report out.
//!
//! Uses every stage. Motifs that share an operation and a height are unioned in 2D on
//! the sheet (the unrolled surface) first, so each operation costs one 3D boolean.

use std::collections::BTreeMap;
use std::time::Instant;

use glam::DVec2;
use manifold_rust::cross_section::CrossSection;
use manifold_rust::linalg::Vec2 as MVec2;

use crate::design::{Design, Operation};
use crate::geom::Outline;
use crate::pattern;
use crate::report::{Report, Timings};
use crate::solid::{self, extrude_on_surface, Kernel, Mesh, Shape, SolidError};
use crate::surface::{SheetChart, Surface};

/// How deep a motif body reaches past the surface it joins or leaves, mm, so the boolean
/// never meets coplanar faces. Larger than any facet's sag.
pub const OVERLAP_MM: f64 = 0.05;

/// A built piece.
#[derive(Clone, Debug)]
pub struct Built {
    /// The checked solid.
    pub mesh: Mesh,
    /// What was built, measured.
    pub report: Report,
}

/// Why a build failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// The design asks for something that cannot be made (bad input).
    #[error("{0}")]
    Design(String),
    /// An internal failure.
    #[error(transparent)]
    Solid(#[from] SolidError),
}

/// A group of motif bodies built together: same operation, same offsets.
#[derive(Default)]
struct Group {
    outlines: Vec<Outline>,
}

/// Builds `design`.
pub fn build(design: &Design) -> Result<Built, BuildError> {
    let t0 = Instant::now();
    let mut timings = Timings::default();
    let tol = design.tolerance;
    let bangle = design.bangle;
    let surface = bangle.surface();
    let chart = SheetChart::of(&surface);
    let base = bangle.base_mesh(tol);
    let circumference = chart.mm_per_u;
    let width = bangle.width_mm;

    // Offsets: cutters rise above any embossing so they cut it too.
    let max_emboss = design
        .patterns
        .iter()
        .filter_map(|p| match p.operation {
            Operation::Emboss { height_mm } => Some(height_mm),
            _ => None,
        })
        .fold(0.0, f64::max);
    let top_cut = max_emboss + OVERLAP_MM;

    // Lay every motif on the sheet, grouped by operation and offsets (in µm, as keys).
    let mut groups: BTreeMap<(u8, i64, i64), Group> = BTreeMap::new();
    let mut features = 0;
    let mut warnings = Vec::new();
    for (i, p) in design.patterns.iter().enumerate() {
        let outline = p.profile.outline(tol);
        let (lo, hi) = outline.placed(p.angle, DVec2::ZERO).bounds();
        let crate::design::Layout::Grid { around, across } = p.layout;
        let placements = pattern::grid(&surface.domain(), around, across, p.angle);
        let (kind, h_low, h_high) = match p.operation {
            Operation::Emboss { height_mm } => (0u8, -OVERLAP_MM, height_mm),
            Operation::Engrave { depth_mm } => (1, -depth_mm, top_cut),
            Operation::Pierce => (1, -bangle.thickness_mm - OVERLAP_MM, top_cut),
        };
        let group = groups
            .entry((
                kind,
                (h_low * 1e6).round() as i64,
                (h_high * 1e6).round() as i64,
            ))
            .or_default();
        for pl in &placements {
            let centre = chart.to_sheet(pl.uv);
            let (y0, y1) = (centre.y + lo.y, centre.y + hi.y);
            if y0 <= 0.0 || y1 >= width {
                return Err(BuildError::Design(format!(
                    "pattern[{i}]: a {} {} mm tall placed {:.3} mm across the {width} mm band spans {y0:.3}..{y1:.3} mm and runs off its edge; use fewer rows (across), a smaller unit.size_mm or a wider band",
                    p.unit.name, p.unit.size_mm, centre.y
                )));
            }
            group.outlines.push(outline.placed(p.angle, centre));
        }
        if hi.x - lo.x >= circumference / around as f64 {
            warnings.push(format!(
                "pattern[{i}]: motifs {:.2} mm wide at a pitch of {:.2} mm overlap and merge",
                hi.x - lo.x,
                circumference / around as f64
            ));
        }
        if let Operation::Emboss { height_mm } = p.operation {
            if height_mm < 0.1 {
                warnings.push(format!(
                    "pattern[{i}]: embossed detail {height_mm} mm high is below the 0.1 mm a resin print resolves"
                ));
            }
        }
        features += placements.len();
    }
    if bangle.thickness_mm < 0.8 {
        warnings.push(format!(
            "piece.thickness_mm = {}: below the 0.8 mm silver and 1.0 mm gold casting walls",
            bangle.thickness_mm
        ));
    }
    timings.layout_ms = ms(t0);

    // Each group: 2D union on the sheet, extruded onto the surface.
    let t = Instant::now();
    let max_edge =
        |h_low: f64| tol.max_edge_on_curvature((surface.min_curvature_radius() + h_low).max(1.0));
    let mut embossed = Vec::new();
    let mut cutters = Vec::new();
    let mut union_2d_ms = 0.0;
    for ((kind, lo_um, hi_um), group) in &groups {
        let (h_low, h_high) = (*lo_um as f64 / 1e6, *hi_um as f64 / 1e6);
        let mut bodies = Vec::new();
        for batch in seam_batches(&group.outlines, circumference) {
            let t2 = Instant::now();
            let shapes = union_on_sheet(&batch);
            union_2d_ms += ms(t2);
            let body =
                extrude_on_surface(&shapes, &surface, chart, h_low, h_high, max_edge(h_low))?;
            bodies.push(Kernel::import(&body, "a motif body")?);
        }
        let body = Kernel::union_all(bodies)?;
        if let Some(b) = body {
            if *kind == 0 {
                embossed.push(b);
            } else {
                cutters.push(b);
            }
        }
    }
    timings.union_2d_ms = union_2d_ms;
    timings.relief_ms = ms(t) - union_2d_ms;

    let t = Instant::now();
    embossed.insert(0, Kernel::import(&base, "the plain band")?);
    let mut solid =
        Kernel::union_all(embossed)?.ok_or_else(|| SolidError::Internal("no base".into()))?;
    if let Some(c) = Kernel::union_all(cutters)? {
        solid = solid.difference(&c)?;
    }
    let mesh = solid.mesh();
    timings.boolean_ms = ms(t);

    let t = Instant::now();
    let written = mesh.as_written();
    let checks = solid::ensure_valid(&written)?;
    timings.check_ms = ms(t);
    if checks.shells != 1 {
        return Err(BuildError::Design(format!(
            "the solid falls apart into {} pieces (a pierced pattern cuts the band through); use smaller or fewer pierced motifs",
            checks.shells
        )));
    }
    timings.total_ms = ms(t0);
    let report = Report::new(design, &written, checks, features, warnings, timings);
    Ok(Built { mesh, report })
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Splits outlines on a periodic sheet of `period` mm into batches that can each be
/// unioned in one plane: every outline is moved by whole periods to lie in one window
/// that starts in a gap no outline covers. With no gap (a continuous border), the
/// outlines are split into two halves, each with a gap of its own, to be unioned in 3D.
fn seam_batches(outlines: &[Outline], period: f64) -> Vec<Vec<Outline>> {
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

/// A sheet x (mod `period`) that no outline's x-extent covers: the middle of the widest
/// gap, or `None`.
fn seam_gap(outlines: &[Outline], period: f64) -> Option<f64> {
    let mut spans: Vec<(f64, f64)> = Vec::new();
    for o in outlines {
        let (lo, hi) = o.bounds();
        if hi.x - lo.x >= period {
            return None;
        }
        let a = lo.x.rem_euclid(period);
        let b = a + (hi.x - lo.x);
        if b > period {
            spans.push((a, period));
            spans.push((0.0, b - period));
        } else {
            spans.push((a, b));
        }
    }
    spans.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut best: Option<(f64, f64)> = None;
    let mut reach = 0.0f64;
    let mut first = None;
    for &(a, b) in &spans {
        if first.is_none() {
            first = Some(a);
        } else if a > reach && best.is_none_or(|(g, _)| a - reach > g) {
            best = Some((a - reach, 0.5 * (a + reach)));
        }
        reach = reach.max(b);
    }
    let first = first?;
    // The gap that wraps from the last span's end round to the first span's start.
    let wrap = first + period - reach;
    if wrap > 0.0 && best.is_none_or(|(g, _)| wrap > g) {
        best = Some((wrap, (0.5 * (reach + first + period)).rem_euclid(period)));
    }
    best.filter(|(g, _)| *g > 1e-6).map(|(_, at)| at)
}

/// The union of `outlines` on the sheet, as separate shapes (outer loop, then holes).
fn union_on_sheet(outlines: &[Outline]) -> Vec<Shape> {
    let polys: Vec<Vec<MVec2>> = outlines
        .iter()
        .map(|o| o.points.iter().map(|p| MVec2::new(p.x, p.y)).collect())
        .collect();
    let union = CrossSection::new(polys);
    union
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
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_at(x: f64, w: f64) -> Outline {
        Outline::new(vec![
            DVec2::new(x, 0.0),
            DVec2::new(x + w, 0.0),
            DVec2::new(x + w, 1.0),
            DVec2::new(x, 1.0),
        ])
    }

    #[test]
    fn the_seam_goes_in_the_widest_gap() {
        let sq = vec![square_at(1.0, 1.0), square_at(5.0, 1.0)];
        // Gaps: 2..5 (3 wide) and 6..11 wrapping to 1 (5 wide): seam at 8.5.
        let at = seam_gap(&sq, 10.0).unwrap();
        assert!((at - 8.5).abs() < 1e-12, "{at}");
        // A square across the seam is moved whole into the window.
        let across = vec![square_at(-0.5, 1.0), square_at(4.0, 1.0)];
        let b = seam_batches(&across, 10.0);
        assert_eq!(b.len(), 1);
        let start = seam_gap(&across, 10.0).unwrap();
        for o in &b[0] {
            let (lo, hi) = o.bounds();
            assert!(lo.x >= start && hi.x <= start + 10.0, "{lo} {hi} {start}");
        }
    }

    #[test]
    fn a_continuous_border_is_split_in_two() {
        let ring: Vec<Outline> = (0..10).map(|i| square_at(i as f64, 1.5)).collect();
        assert!(seam_gap(&ring, 10.0).is_none());
        let b = seam_batches(&ring, 10.0);
        assert_eq!(b.len(), 2);
        assert_eq!(b.iter().map(Vec::len).sum::<usize>(), 10);
    }

    #[test]
    fn overlapping_squares_union_to_one_shape() {
        let shapes = union_on_sheet(&[
            square_at(0.0, 2.0),
            square_at(1.0, 2.0),
            square_at(5.0, 1.0),
        ]);
        assert_eq!(shapes.len(), 2);
        let areas: Vec<f64> = shapes
            .iter()
            .map(|s| crate::geom::signed_area(&s[0]))
            .collect();
        assert!(areas.iter().any(|a| (a - 3.0).abs() < 1e-6), "{areas:?}");
    }
}
