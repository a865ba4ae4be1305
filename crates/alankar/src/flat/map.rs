//! The setter's map: a piece's stones laid flat on its sheet at true scale, each drawn as
//! its girdle in its colour and numbered as the report numbers it, with a list beside it
//! of what each is (cut, size, material, carats, setting) — what a setter works from.

use std::fmt::Write;

use glam::DVec2;

use super::{ring_path, shape_path, Flat};
use crate::geom::Tolerance;
use crate::stone::report::StonesReport;
use crate::units::svg::{document, escape};

/// The list's width beside the sheet, mm.
const LIST_MM: f64 = 70.0;
/// A line of the list, mm.
const LINE_MM: f64 = 2.4;

/// The setter's map of `flat`'s stones as SVG (millimetres, y up on the sheet), numbered
/// and listed as `report` lists them; `None` where the two do not hold the same stones.
pub fn stone_map(flat: &Flat, report: &StonesReport, tol: Tolerance) -> Option<String> {
    if flat.stones.len() != report.stones.len() || flat.stones.is_empty() {
        return None;
    }
    let margin = 3.0;
    let lines = report.stones.len() as f64 + 3.0;
    let (w, h) = (
        flat.size.x + 2.0 * margin + LIST_MM,
        (flat.size.y + 2.0 * margin).max(lines * LINE_MM + 2.0 * margin),
    );
    let mut s = document(w, h);
    let pt = |p: DVec2| format!("{:.4} {:.4}", p.x + margin, margin + flat.size.y - p.y);
    let _ = writeln!(
        s,
        r##"<path class="sheet" d="{}" fill="none" stroke="#999" stroke-width="0.1"/>"##,
        ring_path(&flat.sheet_outline(), pt)
    );
    // The relief faintly, so the stones read against it.
    for layer in &flat.layers {
        for shape in &layer.shapes {
            let _ = writeln!(
                s,
                r##"<path class="relief" d="{}" fill="#eadfc8" fill-rule="evenodd" stroke="none"/>"##,
                shape_path(shape, pt)
            );
        }
    }
    for (stone, entry) in flat.stones.iter().zip(&report.stones) {
        let (sin, cos) = stone.angle.sin_cos();
        let girdle: Vec<DVec2> = stone
            .set
            .stone
            .girdle(tol)
            .iter()
            .map(|q| {
                let q = *q * stone.scale;
                stone.at + DVec2::new(q.x * cos - q.y * sin, q.x * sin + q.y * cos)
            })
            .collect();
        let [r, g, b] = stone.set.stone.colour();
        let _ = writeln!(
            s,
            r##"<path class="stone" data-number="{}" d="{}" fill="rgb({r},{g},{b})" fill-opacity="0.6" stroke="#222" stroke-width="0.06"/>"##,
            entry.number,
            ring_path(&girdle, pt)
        );
        let size = (0.45 * entry.size_mm[0].min(entry.size_mm[1])).clamp(0.5, 1.6);
        let c = pt(stone.at);
        let (x, y) = c.split_once(' ').unwrap_or(("0", "0"));
        let _ = writeln!(
            s,
            r##"<text class="number" x="{x}" y="{y}" font-family="sans-serif" font-size="{size:.2}" text-anchor="middle" dominant-baseline="central">{}</text>"##,
            entry.number
        );
    }
    // The list.
    let x = flat.size.x + 2.0 * margin;
    let mut line = |k: f64, class: &str, text: &str| {
        let _ = writeln!(
            s,
            r##"<text class="{class}" x="{x:.3}" y="{:.3}" font-family="sans-serif" font-size="1.6">{}</text>"##,
            margin + k * LINE_MM,
            escape(text)
        );
    };
    line(
        1.0,
        "title",
        &format!(
            "{} stones, {:.3} ct ({:.3} g)",
            report.count, report.carats, report.weight_g
        ),
    );
    for (k, e) in report.stones.iter().enumerate() {
        let outline = e
            .outline
            .as_ref()
            .map_or(String::new(), |o| format!(" {o}"));
        line(
            k as f64 + 2.5,
            "row",
            &format!(
                "{}  {}{outline} {:.2} × {:.2} mm  {}  {:.3} ct  {}",
                e.number, e.cut, e.size_mm[0], e.size_mm[1], e.material, e.carats, e.setting
            ),
        );
    }
    s.push_str("</svg>\n");
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_navratna_s_map_numbers_each_stone_at_its_place_at_its_size() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../designs/pendant-navratna.toml");
        let design = crate::design::load(&path).unwrap();
        let built = crate::pipeline::build(&design).unwrap();
        let report = built.report.stones.as_ref().unwrap();
        let flat = Flat::of(&design).unwrap();
        let svg = stone_map(&flat, report, design.tolerance).unwrap();
        assert_eq!(svg.matches(r#"<path class="stone""#).count(), 9);
        assert_eq!(svg.matches(r#"<text class="number""#).count(), 9);
        assert_eq!(svg.matches(r#"<text class="row""#).count(), 9);
        // The total the report gives (2.078 ct: each stone's carats from its mesh).
        let total = format!("9 stones, {:.3} ct", report.carats);
        assert!(svg.contains(&total), "{total}: {svg}");
        let summed: f64 = report.stones.iter().map(|s| s.carats).sum();
        assert!((summed - report.carats).abs() < 1e-9 && (2.0..2.2).contains(&summed));
        // Each stone's girdle drawn round its place at its size, its place where the
        // layout put it: on a pendant's sheet, its plan less its box's corner. The built
        // girdle's middle stands off the face along the dome's normal, so in plan it
        // lies a little off its place but on the crown (the ruby, stone 1).
        let (lo, _) = match &design.piece {
            crate::piece::Piece::Pendant(p) => p.bounds(),
            _ => unreachable!(),
        };
        for (stone, e) in flat.stones.iter().zip(&report.stones) {
            let girdle: Vec<DVec2> = stone.set.stone.girdle(design.tolerance);
            let width = girdle.iter().map(|q| q.x).fold(f64::MIN, f64::max)
                - girdle.iter().map(|q| q.x).fold(f64::MAX, f64::min);
            assert!(
                (width * stone.scale - e.size_mm[0]).abs() < 0.02 * e.size_mm[0],
                "stone {}",
                e.number
            );
            let built_at = DVec2::new(e.centre_mm[0], e.centre_mm[1]) - lo;
            let off = if e.number == 1 { 1e-6 } else { 0.15 };
            assert!(
                stone.at.distance(built_at) < off,
                "stone {} at {} on the map, {} built",
                e.number,
                stone.at,
                built_at
            );
        }
        // A report of other stones is no map of these.
        let mut fewer = report.clone();
        fewer.stones.pop();
        assert!(stone_map(&flat, &fewer, design.tolerance).is_none());
    }
}
