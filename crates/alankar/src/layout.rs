//! The layout stage: every element of every pattern put on the piece's sheet (its
//! surface unrolled, mm) — the copies each layout makes (grid, circular, curve, bubbles:
//! packed here), each copy's elements by its cluster's poses, true size on the surface —
//! and judged against the piece's edges by its pattern's off-edge policy (refused,
//! clipped, dropped, or a grid's cell kept or left out whole). What each element then
//! becomes is not this stage's business: reliefs go to [`crate::sheet`], solids to
//! `bodies`.
//!
//! Uses [`crate::design`] (the validated patterns), [`crate::element`],
//! `pattern` (the layouts' placements) and [`crate::pack`] (bubbles).

use glam::DVec2;

use crate::cluster::{Item, Pose};
use crate::design::{Design, Layout, OffEdge, Operation, Pattern};
use crate::element::Element;
use crate::geom::{region, Outline, Tolerance};
use crate::pattern;
pub use crate::pattern::{Path, Placement, Sheet, Spacing};
use crate::piece::Piece;
use crate::surface::{SheetChart, Surface};

/// How far inside the piece's edge a clipped embossed motif stops, mm (so its wall never
/// lies in the plane of the piece's edge face).
pub(crate) const CLIP_INSET_MM: f64 = 0.01;

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn is_nothing(x: &f64) -> bool {
    *x == 0.0
}

/// What was placed: elements by what they are (reliefs by operation, beads), clusters,
/// and those clipped to the piece, dropped off it, or merged with others by the 2D union.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Features {
    /// Elements placed in all (clipped ones included, dropped ones not).
    pub placed: usize,
    /// Embossed motifs.
    pub emboss: usize,
    /// Engraved motifs.
    pub engrave: usize,
    /// Pierced motifs.
    pub pierce: usize,
    /// Beads.
    pub beads: usize,
    /// Stones set.
    #[serde(skip_serializing_if = "is_zero")]
    pub stones: usize,
    /// Wires laid (each a whole line of wire: a curve's, or one figure).
    #[serde(skip_serializing_if = "is_zero")]
    pub wires: usize,
    /// Their length in all, mm (along their centre lines on the sheet).
    #[serde(skip_serializing_if = "is_nothing")]
    pub wire_mm: f64,
    /// Their metal above the face, mm³ (each section's area above it times its length).
    #[serde(skip_serializing_if = "is_nothing")]
    pub wire_mm3: f64,
    /// Copies of clusters placed.
    pub clusters: usize,
    /// Motifs cut to the piece's edge.
    pub clipped: usize,
    /// Elements left out because they ran off the piece.
    pub dropped: usize,
    /// Motifs that merged into others (motif outlines less the shapes their union left).
    pub merged: usize,
}

/// One element put on the sheet.
#[derive(Clone, Debug)]
pub struct Put {
    /// The pattern it belongs to (its index in the design).
    pub pattern: usize,
    /// What it is.
    pub element: Element,
    /// Its footprint on the sheet, mm: whole, or the pieces a clip left of it.
    pub outlines: Vec<Outline>,
    /// Where its own origin lands on the sheet, mm.
    pub at: DVec2,
    /// Its turn on the face, radians counter-clockwise from upright.
    pub angle: f64,
    /// Its size on the face over its own (1 but for bubbles, each sized to its bubble).
    pub scale: f64,
    /// Whether it is mirrored left to right before it is turned (a cluster's mirrored
    /// column): what a figure of wire follows.
    pub mirror: bool,
}

/// Every element of a design on its sheet.
#[derive(Clone, Debug)]
pub struct Placed {
    /// The elements, pattern by pattern in file order.
    pub puts: Vec<Put>,
    /// What was placed, counted.
    pub features: Features,
    /// Warnings about the layout.
    pub warnings: Vec<String>,
    /// The sheet's length (its period) and width, mm.
    pub size: DVec2,
}

/// The copies' places on `sheet` of `piece` that `pattern`'s layout makes, arc lengths by
/// `metric`; bubbles are packed on the piece's face here. Why the packing failed, where
/// it did.
pub fn copies(
    pattern: &Pattern,
    piece: &Piece,
    sheet: &Sheet,
    metric: &dyn Fn(DVec2, DVec2) -> f64,
) -> Result<Vec<Placement>, String> {
    Ok(match &pattern.layout {
        Layout::Grid {
            around,
            across,
            margin_mm,
            shift,
            stagger,
        } => pattern::grid(
            sheet,
            *around,
            *across,
            *margin_mm,
            *shift,
            *stagger,
            pattern.angle,
        ),
        Layout::Circular {
            centre,
            count,
            radius_mm,
            start,
            face_out,
        } => pattern::circular(
            *centre,
            *count,
            *radius_mm,
            *start,
            *face_out,
            pattern.angle,
        ),
        Layout::Curve {
            path,
            spacing,
            tangent,
        } => pattern::along(path, *spacing, *tangent, pattern.angle, metric),
        Layout::Bubbles { ask, direction } => {
            let placements = match ask.pave_depth_mm {
                Some(depth) => crate::pack::piece::pave_on_piece(piece, ask, depth)?,
                None => crate::pack::piece::on_piece(piece, ask)?.0,
            };
            let period = piece.surface().domain().periodic_u.then_some(sheet.size.x);
            placements
                .into_iter()
                .map(|p| Placement {
                    angle: direction.angle_at(p.at, period) + pattern.angle,
                    ..p
                })
                .collect()
        }
    })
}

/// Puts every element of every pattern of `design` on its sheet, footprints at `tol`.
/// A copy off the piece under `off_edge = "error"` is a design error (the message).
pub fn place(design: &Design, tol: Tolerance) -> Result<Placed, String> {
    let sheet = design.sheet();
    let surface = design.piece.surface();
    let chart = SheetChart::of(&surface);
    let mut on = OnSheet {
        design,
        sheet,
        surface: &surface,
        chart,
        domain: design.piece.sheet_domain(),
        post: match &design.piece {
            crate::piece::Piece::Pendant(p) => p.post_on_sheet(),
            _ => None,
        },
        tol,
        footprints: Vec::new(),
        placed: Placed {
            puts: Vec::new(),
            features: Features::default(),
            warnings: Vec::new(),
            size: sheet.size,
        },
    };
    for (i, p) in design.patterns.iter().enumerate() {
        on.pattern(i, p)?;
    }
    Ok(on.placed)
}

/// The layout stage's state while it places a design's patterns.
struct OnSheet<'a> {
    design: &'a Design,
    sheet: Sheet,
    surface: &'a dyn Surface,
    chart: SheetChart,
    /// Where elements may lie, when the piece is not a band (a pendant's outline).
    domain: Option<Vec<DVec2>>,
    /// Where a stud's post stands behind the plate, and the radius round it that a
    /// piercing must keep clear of (sheet mm).
    post: Option<(DVec2, f64)>,
    tol: Tolerance,
    /// Each relief's footprint, tessellated once.
    footprints: Vec<(*const crate::units::Profile, Outline)>,
    placed: Placed,
}

/// How a copy's element fared against the piece's edges.
enum Fate {
    /// On the piece, whole.
    Fits(Outline),
    /// Off it: the copy (a grid's whole cell) is left out.
    CellOut,
    /// Off it, and dropped (or nothing was left of it once clipped).
    Dropped,
    /// Clipped to it: the pieces.
    Clipped(Vec<Outline>),
}

impl OnSheet<'_> {
    /// Places pattern `i`.
    fn pattern(&mut self, index: usize, p: &Pattern) -> Result<(), String> {
        // Messages name the pattern the user wrote (an openwork's, its wire's).
        let i = p.added_for.unwrap_or(index);
        let elements = p.item.elements();
        let (surface, chart) = (self.surface, self.chart);
        // Arc lengths along curves are measured on the surface itself.
        let on_surface = |a: DVec2, b: DVec2| chart.distance(surface, a, b);
        let placements = copies(p, &self.design.piece, &self.sheet, &on_surface)
            .map_err(|why| format!("pattern[{i}]: the bubbles cannot be packed: {why}"))?;
        if matches!(p.item, Item::Cluster(_)) {
            self.placed.features.clusters += placements.len();
        }
        let cells = placements.len();
        let mut cells_out = 0usize;
        let mut on_post = 0usize;
        let mut widest = 0.0f64;
        let mut too_small = 0usize;
        for pl in placements {
            let copy = Pose::at(pl.at, pl.angle);
            // True size on a surface whose metric varies (a ring's dome): the copy's
            // millimetres become sheet units by the surface's stretch at its centre.
            // A wire along a whole curve is drawn on the sheet itself.
            let stretch = if p.item.runs_along() {
                DVec2::ONE
            } else {
                chart.stretch(surface, pl.at)
            };
            let to_sheet =
                |pose: &Pose, q: DVec2| pl.at + stretch * pl.scale * (pose.apply(q) - pl.at);
            // A grid's cell on a shaped piece is placed whole, or left out whole.
            let mut cell = Vec::with_capacity(elements.len());
            let mut whole = true;
            for (element, pose) in &elements {
                let at = pose.then(&copy);
                let footprint = self.footprint(element);
                let o = Outline::new(footprint.points.iter().map(|q| to_sheet(&at, *q)).collect());
                let (lo, hi) = o.bounds();
                widest = widest.max(hi.x - lo.x);
                let put = |outlines| Put {
                    pattern: index,
                    element: element.clone(),
                    outlines,
                    at: to_sheet(&at, DVec2::ZERO),
                    angle: at.angle,
                    scale: pl.scale,
                    mirror: at.mirror,
                };
                // A wire's figure sized to a small bubble keeps its wire's width: left out
                // where its turns would then run into each other.
                if let Element::Wire(w) = element {
                    if pl.scale != 1.0 && !w.fits_at(pl.scale) {
                        self.placed.features.dropped += 1;
                        too_small += 1;
                        continue;
                    }
                }
                match self.fate(i, p, element, &pl, o)? {
                    Fate::Fits(o) => cell.push(put(vec![o])),
                    Fate::CellOut => {
                        whole = false;
                        break;
                    }
                    Fate::Dropped => self.placed.features.dropped += 1,
                    Fate::Clipped(pieces) => {
                        self.placed.features.clipped += 1;
                        self.count(p, element);
                        self.placed.puts.push(put(pieces));
                    }
                }
            }
            if whole && self.cuts_post(p, &cell) {
                if p.off_edge == OffEdge::Error {
                    return Err(format!(
                        "pattern[{i}]: the pierced {} {} cuts the stud's post off: it pierces the plate where the post stands (its middle); move the pattern off the middle, or leave the middle unpierced (off_edge = \"fit\" or \"drop\" leaves such copies out)",
                        p.what,
                        self.where_from_centre(&pl),
                    ));
                }
                whole = false;
                on_post += 1;
            }
            if whole {
                for put in cell {
                    self.count(p, &put.element);
                    self.placed.puts.push(put);
                }
            } else {
                cells_out += 1;
                self.placed.features.dropped += elements.len();
            }
        }
        if p.added_for.is_some() {
            // Its wire's pattern has told of the same copies.
            return Ok(());
        }
        self.cells_left_out(i, p, cells, cells_out, on_post)?;
        if too_small > 0 {
            self.placed.warnings.push(format!(
                "pattern[{i}]: {too_small} of the figures sized to the smallest bubbles would crowd their wire and are left out (a larger spacing_mm or min_mm, or a thinner wire)"
            ));
        }
        if let Layout::Grid { around, .. } = p.layout {
            let pitch = self.sheet.size.x / around as f64;
            if elements.len() == 1 && widest >= pitch {
                self.placed.warnings.push(format!(
                    "pattern[{i}]: motifs {widest:.2} mm wide at a pitch of {pitch:.2} mm overlap and merge"
                ));
            }
        }
        Ok(())
    }

    /// `element`'s footprint in its own frame (a relief's tessellated once).
    fn footprint(&mut self, element: &Element) -> std::borrow::Cow<'_, Outline> {
        let Some(key) = element.key() else {
            return std::borrow::Cow::Owned(element.footprint(self.tol));
        };
        let at = match self.footprints.iter().position(|(k, _)| *k == key) {
            Some(at) => at,
            None => {
                self.footprints.push((key, element.footprint(self.tol)));
                self.footprints.len() - 1
            }
        };
        std::borrow::Cow::Borrowed(&self.footprints[at].1)
    }

    /// Counts a placed element.
    fn count(&mut self, p: &Pattern, element: &Element) {
        let f = &mut self.placed.features;
        f.placed += 1;
        match (element, p.operation) {
            (Element::Bead(_), _) => f.beads += 1,
            (Element::Stone(_), _) => f.stones += 1,
            (Element::Wire(w), _) => {
                f.wires += 1;
                f.wire_mm += w.length_mm();
                f.wire_mm3 += w.length_mm() * w.area_above_mm2();
            }
            (Element::Relief(_), Operation::Emboss { .. }) => f.emboss += 1,
            (Element::Relief(_), Operation::Engrave { .. }) => f.engrave += 1,
            (Element::Relief(_), Operation::Pierce) => f.pierce += 1,
        }
    }

    /// Whether the footprint `o` (on the sheet) of `element`, in the copy at `pl`, lies
    /// on the piece, and if not what pattern `i`'s off-edge policy makes of it.
    fn fate(
        &self,
        i: usize,
        p: &Pattern,
        element: &Element,
        pl: &Placement,
        o: Outline,
    ) -> Result<Fate, String> {
        let width = self.sheet.size.y;
        let (lo, hi) = o.bounds();
        let fits = match &self.domain {
            Some(d) => {
                o.points
                    .iter()
                    .all(|q| crate::geom::inside_loops(*q, std::slice::from_ref(d)))
                    && !d
                        .iter()
                        .any(|q| crate::geom::inside_loops(*q, std::slice::from_ref(&o.points)))
            }
            None => lo.y > 0.0 && hi.y < width,
        };
        if fits {
            return Ok(Fate::Fits(o));
        }
        Ok(match p.off_edge {
            OffEdge::Fit => Fate::CellOut,
            OffEdge::Error => return Err(self.off_edge_error(i, p, element, pl, (lo, hi))),
            OffEdge::Drop => Fate::Dropped,
            // Only an outline can be cut to the edge; any other element is left out.
            OffEdge::Clip if element.relief().is_none() => Fate::Dropped,
            OffEdge::Clip => {
                // Clipped motifs stop just inside an edge when they add metal, and run
                // out past it when they cut (a notch in the edge).
                let cuts = !matches!(p.operation, Operation::Emboss { .. });
                let pieces = match &self.domain {
                    Some(d) => clip_to(&o, d),
                    None if cuts => clip_band(
                        &o,
                        -crate::element::OVERLAP_MM,
                        width + crate::element::OVERLAP_MM,
                    ),
                    None => clip_band(&o, CLIP_INSET_MM, width - CLIP_INSET_MM),
                };
                if pieces.is_empty() {
                    Fate::Dropped
                } else {
                    Fate::Clipped(pieces)
                }
            }
        })
    }

    /// Whether the copy `cell` of pattern `p` pierces the plate where a stud's post
    /// stands, leaving the post joined to it by less than a quarter of its section.
    fn cuts_post(&self, p: &Pattern, cell: &[Put]) -> bool {
        let Some((at, r)) = self.post else {
            return false;
        };
        if !matches!(p.operation, Operation::Pierce) {
            return false;
        }
        let near: Vec<&[DVec2]> = cell
            .iter()
            .flat_map(|put| &put.outlines)
            .filter(|o| {
                let (lo, hi) = o.bounds();
                lo.x < at.x + r && lo.y < at.y + r && hi.x > at.x - r && hi.y > at.y - r
            })
            .map(|o| o.points.as_slice())
            .collect();
        if near.is_empty() {
            return false;
        }
        let disc: Vec<DVec2> = (0..48)
            .map(|k| at + r * DVec2::from_angle(std::f64::consts::TAU * k as f64 / 48.0))
            .collect();
        let section = region(&[&disc]);
        let joined = section.difference(&region(&near)).area();
        joined < 0.25 * section.area()
    }

    /// Where the copy at `pl` is on a piece with an outline: "placed 1.20 mm left and
    /// 3.00 mm up from the piece's centre".
    fn where_from_centre(&self, pl: &Placement) -> String {
        format!("placed {}", from_the_centre(pl.at, self.sheet.size))
    }

    /// The refusal of an element off the piece under `off_edge = "error"`: where it is,
    /// from a plate's centre or along a band, and what would fit.
    fn off_edge_error(
        &self,
        i: usize,
        p: &Pattern,
        element: &Element,
        pl: &Placement,
        (lo, hi): (DVec2, DVec2),
    ) -> String {
        let grid = matches!(p.layout, Layout::Grid { .. });
        let name = element.name();
        if let Element::Stone(s) = element {
            let across = s.stone.width_mm.max(s.stone.length_mm);
            let (place, edge) = if self.domain.is_some() {
                (
                    self.where_from_centre(pl),
                    "the piece's outline".to_string(),
                )
            } else {
                (
                    format!(
                        "placed at {:.2} mm around, {:.2} mm across",
                        pl.at.x, pl.at.y
                    ),
                    format!("the {:.2} mm band's edge", self.sheet.size.y),
                )
            };
            return format!(
                "pattern[{i}]: a {name} ({across:.2} mm across) {place} runs off {edge}; set a smaller stone {}",
                if self.domain.is_some() { "or move it in" } else { "or a wider band" }
            );
        }
        if let Element::Wire(w) = element {
            if w.along {
                let edge = if self.domain.is_some() {
                    "the piece's outline".to_string()
                } else {
                    format!(
                        "the {:.2} mm band's edge ({:.2}..{:.2} mm across)",
                        self.sheet.size.y, lo.y, hi.y
                    )
                };
                return format!(
                    "pattern[{i}]: the {name} along the curve runs off {edge}: it is {:.2} mm wide, so its centre line must stay {:.2} mm in; draw the curve further in or use a thinner wire",
                    w.diameter_mm,
                    w.radius_mm()
                );
            }
        }
        // "a bead 0.6 mm", not "a bead 0.6 mm (bead 0.6 mm)".
        let what = if p.what == name {
            String::new()
        } else {
            format!(" ({})", p.what)
        };
        if self.domain.is_some() {
            return format!(
                "pattern[{i}]: a {name}{what} {} runs off its outline; use {}, a larger outline, or off_edge = \"clip\" or \"drop\"",
                self.where_from_centre(pl),
                match &p.layout {
                    Layout::Grid { .. } => "fewer or smaller motifs",
                    Layout::Curve { .. } => "a curve further in, or smaller motifs",
                    _ => "a smaller radius or spacing, or smaller motifs",
                }
            );
        }
        format!(
            "pattern[{i}]: a {name}{what} placed at {:.2} mm around, {:.2} mm across the {:.2} mm band spans {:.2}..{:.2} mm across and runs off its edge; use {}, a wider band, or off_edge = \"clip\" or \"drop\"",
            pl.at.x,
            pl.at.y,
            self.sheet.size.y,
            lo.y,
            hi.y,
            if grid {
                "fewer rows or a smaller motif"
            } else {
                "a smaller motif, or move the pattern"
            }
        )
    }

    /// Pattern `i`'s copies (of `cells`) left out whole, `on_post` of them because they
    /// would pierce the plate where a stud's post stands: refused when none is left, told
    /// in a warning otherwise.
    fn cells_left_out(
        &mut self,
        i: usize,
        p: &Pattern,
        cells: usize,
        cells_out: usize,
        on_post: usize,
    ) -> Result<(), String> {
        if cells_out == 0 {
            return Ok(());
        }
        let grid = matches!(p.layout, Layout::Grid { .. });
        if on_post > 0 {
            let of = if grid {
                format!("of the grid's {cells} cells")
            } else {
                format!("of the pattern's {cells} copies")
            };
            if on_post == cells {
                return Err(format!(
                    "pattern[{i}]: every one {of} would pierce the plate where the stud's post stands (its middle); move the pattern off the middle, or use smaller motifs"
                ));
            }
            let one = if on_post == 1 { "is" } else { "are" };
            self.placed.warnings.push(format!(
                "pattern[{i}]: {on_post} {of} would pierce the plate where the stud's post stands (its middle) and {one} left out"
            ));
        }
        let off = cells_out - on_post;
        if off == 0 {
            return Ok(());
        }
        if cells_out == cells {
            return Err(if grid {
                format!(
                    "pattern[{i}]: no cell of the grid of {} fits inside the piece's outline; use smaller motifs, fewer rows (across) or copies (around), or a margin_mm",
                    p.what
                )
            } else {
                format!(
                    "pattern[{i}]: no copy of {} fits on the piece; use smaller motifs, or move the pattern",
                    p.what
                )
            });
        }
        let what = if grid {
            format!("the grid's {cells} cells")
        } else {
            format!("the pattern's {cells} copies")
        };
        let edge = if self.domain.is_some() {
            "the piece's outline"
        } else {
            "the piece's edge"
        };
        let (falls, is) = if off == 1 {
            ("falls", "is")
        } else {
            ("fall", "are")
        };
        self.placed.warnings.push(format!(
            "pattern[{i}]: {off} of {what} {falls} off {edge} and {is} left out (off_edge = \"error\" refuses them instead, \"clip\" cuts them to it)"
        ));
        Ok(())
    }
}

/// Where the point `at` on a sheet of `size` (a piece with an outline) lies, in words:
/// "1.20 mm left and 3.00 mm up from the piece's centre".
pub(crate) fn from_the_centre(at: DVec2, size: DVec2) -> String {
    let from = at - 0.5 * size;
    let side = if from.x < 0.0 { "left" } else { "right" };
    let height = if from.y < 0.0 { "down" } else { "up" };
    format!(
        "{:.2} mm {side} and {:.2} mm {height} from the piece's centre",
        from.x.abs(),
        from.y.abs()
    )
}

/// `outline` cut to the polygon `domain`: the pieces inside it.
fn clip_to(outline: &Outline, domain: &[DVec2]) -> Vec<Outline> {
    region(&[&outline.points])
        .intersection(&region(&[domain]))
        .to_polygons()
        .into_iter()
        .map(|ring| Outline::new(ring.iter().map(|p| DVec2::new(p.x, p.y)).collect()))
        .filter(|o| o.points.len() >= 3 && o.area() > 1e-9)
        .collect()
}

/// `outline` cut to the strip `lo < y < hi` of the sheet: the pieces inside it.
fn clip_band(outline: &Outline, lo: f64, hi: f64) -> Vec<Outline> {
    let (a, b) = outline.bounds();
    let strip = [
        DVec2::new(a.x - 1.0, lo),
        DVec2::new(b.x + 1.0, lo),
        DVec2::new(b.x + 1.0, hi),
        DVec2::new(a.x - 1.0, hi),
    ];
    clip_to(outline, &strip)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_part_inside_the_band() {
        let sq = Outline::new(vec![
            DVec2::new(0.0, -1.0),
            DVec2::new(2.0, -1.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(0.0, 1.0),
        ]);
        let pieces = clip_band(&sq, 0.01, 10.0);
        assert_eq!(pieces.len(), 1);
        // Clipper rounds to its integer grid (~1e-8 mm).
        assert!(
            (pieces[0].area() - 2.0 * 0.99).abs() < 1e-7,
            "{:?}",
            pieces[0]
        );
    }
}
