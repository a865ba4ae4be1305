//! The flat pattern: a design's motifs laid flat at true scale on its sheet (a bangle's
//! outer face unrolled, cut at a seam no motif crosses where there is one), merged per
//! operation, for makers who saw-pierce, laser-cut or photo-etch, with the beads where the
//! goldsmith sets them. Drawn as SVG and as DXF (closed polylines on a layer per operation,
//! the beads as circles on `BEADS`, millimetres).
//!
//! Uses [`crate::sheet`] (the same layout the 3D build uses) and [`crate::design`].

use std::fmt::Write;

use glam::DVec2;

use crate::design::{Design, Operation};
use crate::geom::Outline;
use crate::sheet::{self, Shape};

mod map;
pub use map::stone_map;

/// One operation's shapes.
#[derive(Clone, Debug)]
pub struct Layer {
    /// `EMBOSS`, `ENGRAVE` or `PIERCE`.
    pub name: &'static str,
    /// The merged shapes, x measured from the seam, mm.
    pub shapes: Vec<Shape>,
}

/// A design laid flat.
#[derive(Clone, Debug)]
pub struct Flat {
    /// The unrolled sheet: length (round the piece) and width, mm.
    pub size: DVec2,
    /// Where the sheet is cut, mm round from the pattern's origin.
    pub seam: f64,
    /// The layers, emboss first.
    pub layers: Vec<Layer>,
    /// The piece's own outline on the sheet when it is not the whole sheet (a pendant).
    pub outline: Option<Vec<DVec2>>,
    /// The stones, in the order the build sets (and the report numbers) them.
    pub stones: Vec<FlatStone>,
    /// The beads: where each one's centre lands on the sheet and its diameter, mm (a
    /// granulation's or milgrain's grains, where the goldsmith sets them).
    pub beads: Vec<(DVec2, f64)>,
    /// The wires' centre lines on the sheet, each drawn as the goldsmith bends it: its
    /// points, whether it closes, and its width, mm (a line round a band is cut where the
    /// sheet is, into one open run).
    pub wires: Vec<FlatWire>,
}

/// A wire laid flat: its centre line.
#[derive(Clone, Debug)]
pub struct FlatWire {
    /// Its points on the sheet, x measured from the seam, mm.
    pub line: Vec<DVec2>,
    /// Whether its last point joins its first.
    pub closed: bool,
    /// Its width across, mm.
    pub width_mm: f64,
}

/// A stone laid flat: where its girdle's middle lands on the sheet, its turn and size.
#[derive(Clone, Debug)]
pub struct FlatStone {
    /// Its place, x measured from the seam, mm.
    pub at: DVec2,
    /// Its turn, radians counter-clockwise.
    pub angle: f64,
    /// Its size over its own (a bubble's stone is sized to its bubble).
    pub scale: f64,
    /// The stone and its setting.
    pub set: std::sync::Arc<crate::stone::Set>,
}

fn layer_name(op: Operation) -> &'static str {
    match op {
        Operation::Emboss { .. } => "EMBOSS",
        Operation::Engrave { .. } => "ENGRAVE",
        Operation::Pierce => "PIERCE",
    }
}

impl Flat {
    /// Lays `design` flat. A design error (a motif off the piece) is the message.
    pub fn of(design: &Design) -> Result<Flat, String> {
        let laid = sheet::lay_out(design, design.tolerance)?;
        let periodic = design.sheet().periodic_x;
        let period = if periodic { laid.size.x } else { f64::INFINITY };
        let all: Vec<Outline> = laid
            .groups
            .values()
            .flat_map(|g| g.outlines.iter().cloned())
            .collect();
        let seam = if periodic {
            sheet::seam_gap(&all, period).unwrap_or(0.0)
        } else {
            0.0
        };
        let mut layers: Vec<Layer> = Vec::new();
        for group in laid.groups.values() {
            let name = layer_name(group.operation);
            let shapes: Vec<Shape> =
                sheet::union_in_window(&group.outlines, period, seam, None, design.tolerance.mm())
                    .into_iter()
                    .map(|s| {
                        s.into_iter()
                            .map(|ring| {
                                ring.into_iter()
                                    .map(|p| p - DVec2::new(seam, 0.0))
                                    .collect()
                            })
                            .collect()
                    })
                    .collect();
            match layers.iter_mut().find(|l| l.name == name) {
                Some(l) => l.shapes.extend(shapes),
                None => layers.push(Layer { name, shapes }),
            }
        }
        let outline = match &design.piece {
            crate::piece::Piece::Pendant(p) => {
                let (lo, _) = p.bounds();
                Some(p.outline.points.iter().map(|q| *q - lo).collect())
            }
            _ => None,
        };
        let on_sheet = |at: DVec2| {
            let x = at.x - seam;
            DVec2::new(if periodic { x.rem_euclid(period) } else { x }, at.y)
        };
        let beads = laid
            .others
            .iter()
            .filter_map(|put| match &put.element {
                crate::element::Element::Bead(b) => {
                    Some((on_sheet(put.at), b.diameter_mm * put.scale))
                }
                _ => None,
            })
            .collect();
        let stones = laid
            .others
            .iter()
            .filter_map(|put| match &put.element {
                crate::element::Element::Stone(set) => Some(FlatStone {
                    at: on_sheet(put.at),
                    angle: put.angle,
                    scale: put.scale,
                    set: set.clone(),
                }),
                _ => None,
            })
            .collect();
        let surface = design.piece.surface();
        let on = (
            &surface as &dyn crate::surface::Surface,
            crate::surface::SheetChart::of(&surface),
        );
        let wires = laid
            .others
            .iter()
            .flat_map(|put| match &put.element {
                crate::element::Element::Wire(w) => {
                    flat_wire(w, put, on, on_sheet, periodic.then_some(period))
                }
                _ => Vec::new(),
            })
            .collect();
        Ok(Flat {
            size: laid.size,
            seam,
            layers,
            outline,
            stones,
            beads,
            wires,
        })
    }

    /// Wires drawn (a line cut at the seam counts once for each run).
    pub fn wire_runs(&self) -> usize {
        self.wires.len()
    }

    /// Closed loops in all layers (outer loops and holes).
    pub fn loops(&self) -> usize {
        self.layers
            .iter()
            .flat_map(|l| l.shapes.iter())
            .map(Vec::len)
            .sum()
    }

    /// The piece's outline on the sheet: its own (a pendant's), else the sheet's edges.
    pub fn sheet_outline(&self) -> Vec<DVec2> {
        let (l, w) = (self.size.x, self.size.y);
        self.outline.clone().unwrap_or_else(|| {
            vec![
                DVec2::ZERO,
                DVec2::new(l, 0.0),
                DVec2::new(l, w),
                DVec2::new(0.0, w),
            ]
        })
    }

    /// The drawing as SVG, true scale (mm), y up, the sheet's outline in grey.
    pub fn svg(&self) -> String {
        let margin = 2.0;
        let (w, h) = (self.size.x + 2.0 * margin, self.size.y + 2.0 * margin);
        let mut s = crate::units::svg::document(w, h);
        let pt = |p: DVec2| format!("{:.5} {:.5}", p.x + margin, margin + self.size.y - p.y);
        match &self.outline {
            Some(ring) => {
                let _ = writeln!(
                    s,
                    r##"<path class="sheet" d="{}" fill="none" stroke="#999" stroke-width="0.1"/>"##,
                    ring_path(ring, pt)
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    r##"<rect class="sheet" x="{margin}" y="{margin}" width="{:.4}" height="{:.4}" fill="none" stroke="#999" stroke-width="0.1"/>"##,
                    self.size.x, self.size.y
                );
            }
        }
        for layer in &self.layers {
            let colour = match layer.name {
                "EMBOSS" => "#c8961e",
                "ENGRAVE" => "#4a6fa5",
                _ => "#000000",
            };
            for shape in &layer.shapes {
                let _ = writeln!(
                    s,
                    r#"<path class="{}" d="{}" fill="{colour}" fill-rule="evenodd" stroke="none"/>"#,
                    layer.name.to_ascii_lowercase(),
                    shape_path(shape, pt)
                );
            }
        }
        for (at, d) in &self.beads {
            let c = DVec2::new(at.x + margin, margin + self.size.y - at.y);
            let _ = writeln!(
                s,
                r##"<circle class="bead" cx="{:.5}" cy="{:.5}" r="{:.5}" fill="#c8961e" stroke="#7a5a10" stroke-width="0.05"/>"##,
                c.x,
                c.y,
                0.5 * d
            );
        }
        for w in &self.wires {
            let mut d = String::new();
            for (k, p) in w.line.iter().enumerate() {
                let _ = write!(d, "{} {}", if k == 0 { "M" } else { " L" }, pt(*p));
            }
            if w.closed {
                d.push_str(" Z");
            }
            let _ = writeln!(
                s,
                r##"<path class="wire" d="{d}" fill="none" stroke="#a87d14" stroke-width="{:.4}" stroke-linejoin="round" stroke-linecap="round"/>"##,
                w.width_mm
            );
        }
        s.push_str("</svg>\n");
        s
    }

    /// The drawing as ASCII DXF (R12): a layer per operation plus `SHEET` for the sheet's
    /// outline, each loop a closed POLYLINE, millimetres.
    pub fn dxf(&self) -> String {
        let mut s = String::new();
        let mut pair = |code: i32, value: &str| {
            let _ = writeln!(s, "{code}\n{value}");
        };
        pair(0, "SECTION");
        pair(2, "HEADER");
        pair(9, "$ACADVER");
        pair(1, "AC1009");
        pair(9, "$INSUNITS");
        pair(70, "4");
        pair(0, "ENDSEC");
        pair(0, "SECTION");
        pair(2, "TABLES");
        pair(0, "TABLE");
        pair(2, "LTYPE");
        pair(70, "1");
        pair(0, "LTYPE");
        pair(2, "CONTINUOUS");
        pair(70, "0");
        pair(3, "Solid line");
        pair(72, "65");
        pair(73, "0");
        pair(40, "0.0");
        pair(0, "ENDTAB");
        pair(0, "TABLE");
        pair(2, "LAYER");
        let names: Vec<&str> = std::iter::once("SHEET")
            .chain(self.layers.iter().map(|l| l.name))
            .chain((!self.beads.is_empty()).then_some("BEADS"))
            .chain((!self.wires.is_empty()).then_some("WIRE"))
            .collect();
        pair(70, &names.len().to_string());
        for (k, name) in names.iter().enumerate() {
            pair(0, "LAYER");
            pair(2, name);
            pair(70, "0");
            pair(62, &(k + 1).to_string());
            pair(6, "CONTINUOUS");
        }
        pair(0, "ENDTAB");
        pair(0, "ENDSEC");
        pair(0, "SECTION");
        pair(2, "ENTITIES");
        let sheet = self.sheet_outline();
        let mut polyline = |layer: &str, ring: &[DVec2], closed: bool| {
            pair(0, "POLYLINE");
            pair(8, layer);
            pair(66, "1");
            pair(70, if closed { "1" } else { "0" });
            pair(10, "0.0");
            pair(20, "0.0");
            pair(30, "0.0");
            for p in ring {
                pair(0, "VERTEX");
                pair(8, layer);
                pair(10, &format!("{:.6}", p.x));
                pair(20, &format!("{:.6}", p.y));
                pair(30, "0.0");
            }
            pair(0, "SEQEND");
            pair(8, layer);
        };
        polyline("SHEET", &sheet, true);
        for layer in &self.layers {
            for shape in &layer.shapes {
                for ring in shape {
                    polyline(layer.name, ring, true);
                }
            }
        }
        for w in &self.wires {
            polyline("WIRE", &w.line, w.closed);
        }
        for (at, d) in &self.beads {
            pair(0, "CIRCLE");
            pair(8, "BEADS");
            pair(10, &format!("{:.6}", at.x));
            pair(20, &format!("{:.6}", at.y));
            pair(30, "0.0");
            pair(40, &format!("{:.6}", 0.5 * d));
        }
        pair(0, "ENDSEC");
        pair(0, "EOF");
        s
    }
}

/// A wire's centre line at `put` on the sheet of `surface`, where the build lays it
/// ([`crate::bodies::wire_to_sheet`]; `on_sheet` measuring from the seam, round a band of
/// `period`): one closed or open line, or the runs a seam cuts it into.
fn flat_wire(
    w: &crate::wire::Wire,
    put: &crate::layout::Put,
    (surface, chart): (&dyn crate::surface::Surface, crate::surface::SheetChart),
    on_sheet: impl Fn(DVec2) -> DVec2,
    period: Option<f64>,
) -> Vec<FlatWire> {
    // Where the build lays each point on the sheet.
    let to_sheet = crate::bodies::wire_to_sheet(w, put, surface, chart);
    if !w.along {
        // A figure is drawn whole about its place, where its place lands.
        let shift = on_sheet(put.at) - put.at;
        return vec![FlatWire {
            line: w.line.iter().map(|q| to_sheet(*q) + shift).collect(),
            closed: w.closes.is_some(),
            width_mm: w.diameter_mm,
        }];
    }
    let mut points: Vec<DVec2> = w.line.iter().map(|q| on_sheet(to_sheet(*q))).collect();
    let mut closed = w.closes.is_some();
    if let (Some(p), Some(first)) = (period, points.first().copied()) {
        if closed && w.closes.is_some_and(|s| s.x.abs() > 0.5 * p) {
            // Round the band: cut where it crosses the seam, so it runs end to end.
            points.push(first);
            closed = false;
        }
    }
    let mut runs = vec![Vec::new()];
    for q in points {
        let jump = match (period, runs.last().and_then(|r: &Vec<DVec2>| r.last())) {
            (Some(p), Some(prev)) => (q.x - prev.x).abs() > 0.5 * p,
            _ => false,
        };
        if jump {
            runs.push(Vec::new());
        }
        if let Some(r) = runs.last_mut() {
            r.push(q);
        }
    }
    let cut = runs.len() > 1;
    if cut && w.closes.is_some() {
        // A loop cut at the seam: its last run goes on into its first.
        let first = runs.remove(0);
        if let Some(last) = runs.last_mut() {
            last.extend(first.into_iter().skip(1));
        }
    }
    runs.into_iter()
        .filter(|r| r.len() >= 2)
        .map(|line| FlatWire {
            line,
            closed: closed && !cut,
            width_mm: w.diameter_mm,
        })
        .collect()
}

/// A closed ring as an SVG path's data, each point written by `pt`: `M a L b … Z`.
pub(crate) fn ring_path(ring: &[DVec2], pt: impl Fn(DVec2) -> String) -> String {
    let mut d = String::new();
    for (k, p) in ring.iter().enumerate() {
        let _ = write!(d, "{} {}", if k == 0 { "M" } else { " L" }, pt(*p));
    }
    d + " Z"
}

/// A shape's rings (outer and holes) as one SVG path's data ([`ring_path`] each).
pub(crate) fn shape_path(shape: &[Vec<DVec2>], pt: impl Fn(DVec2) -> String + Copy) -> String {
    shape
        .iter()
        .filter(|r| !r.is_empty())
        .map(|r| ring_path(r, pt))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_milgrain_pendant_s_beads_lie_flat_where_they_are_set_drawn_and_written() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../designs/pendant-milgrain.toml");
        let flat = Flat::of(&crate::design::load(&path).unwrap()).unwrap();
        // Round the 34 mm outline drawn in 1.2 mm: 15.8 mm about the sheet's middle.
        assert_eq!(flat.beads.len(), 90);
        for (at, d) in &flat.beads {
            assert!(
                (at.distance(DVec2::splat(17.0)) - 15.8).abs() < 0.01,
                "{at}"
            );
            assert!((d - 1.0).abs() < 1e-12);
        }
        let svg = flat.svg();
        assert_eq!(svg.matches(r#"<circle class="bead""#).count(), 90);
        let dxf = flat.dxf();
        assert_eq!(dxf.matches("\nCIRCLE\n").count(), 90);
        assert!(dxf.contains("\nLAYER\n2\nBEADS\n"));
    }
}
