//! Drawing units as SVG at true scale: exact arcs as SVG arcs, lines as lines, and
//! parametric curves as polylines within a tolerance. Millimetre user units, y up.

use std::f64::consts::PI;
use std::fmt::Write;

use super::{Profile, Segment};
use crate::geom::Tolerance;

/// The SVG path data of `profile` moved by (`dx`, `dy`) mm, y flipped so up is up.
pub fn path_data(profile: &Profile, dx: f64, dy: f64, tol: Tolerance) -> String {
    let pt = |p: glam::DVec2| format!("{:.5} {:.5}", p.x + dx, -(p.y + dy));
    let mut d = String::new();
    let Some(first) = profile.segments.first() else {
        return d;
    };
    let _ = write!(d, "M {}", pt(first.start_point()));
    for s in &profile.segments {
        match s {
            Segment::Line { to, .. } => {
                let _ = write!(d, " L {}", pt(*to));
            }
            Segment::Arc { radius, sweep, .. } => {
                // SVG arcs are ambiguous at half a turn and beyond: draw in pieces < π.
                let pieces = (sweep.abs() / (0.9 * PI)).ceil().max(1.0) as usize;
                // y is flipped, so counter-clockwise here is SVG's negative sweep.
                let flag = u8::from(*sweep < 0.0);
                for i in 1..=pieces {
                    let p = s.point_at(i as f64 / pieces as f64);
                    let _ = write!(d, " A {radius:.5} {radius:.5} 0 0 {flag} {}", pt(p));
                }
            }
            Segment::Curve { .. } => {
                let one = Profile {
                    name: profile.name.clone(),
                    segments: vec![s.clone()],
                    symmetry: profile.symmetry,
                };
                for p in one.outline(tol).points.iter().skip(1) {
                    let _ = write!(d, " L {}", pt(*p));
                }
                let _ = write!(d, " L {}", pt(s.end_point()));
            }
        }
    }
    d.push_str(" Z");
    d
}

/// One labelled drawing of a profile.
pub struct Entry {
    /// The profile, centred where it should sit in its cell.
    pub profile: Profile,
    /// Lines of text under it.
    pub label: Vec<String>,
}

/// A new SVG document of `w` × `h` mm (user units are millimetres), on white.
pub fn document(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.3}mm\" height=\"{h:.3}mm\" viewBox=\"0 0 {w:.4} {h:.4}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    )
}

/// `s` with the characters XML gives meaning to escaped.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A sheet of `entries` in rows of `columns`, each in a square cell big enough for the
/// largest, labelled, with a 10 mm scale bar: true size when printed at 100%.
pub fn sheet(entries: &[Entry], columns: usize, title: &str) -> String {
    let columns = columns.max(1);
    let extent = entries
        .iter()
        .map(|e| {
            let (lo, hi) = e.profile.bounds();
            (hi - lo).max_element()
        })
        .fold(1.0f64, f64::max);
    let cell = extent * 1.35;
    let text = (extent * 0.11).max(1.2);
    let label_h = text * 3.4;
    let rows = entries.len().div_ceil(columns);
    let (width, top) = ((columns as f64 * cell).max(text * 18.0), text * 3.0);
    let height = top + rows as f64 * (cell + label_h) + text * 4.0;
    let tol = Tolerance::new((extent * 1e-4).clamp(Tolerance::MIN_MM, Tolerance::MAX_MM))
        .unwrap_or_default();
    let mut s = document(width, height);
    let _ = writeln!(
        s,
        r#"<text x="{:.3}" y="{:.3}" font-family="sans-serif" font-size="{:.3}" font-weight="bold">{}</text>"#,
        text,
        text * 1.8,
        text * 1.3,
        escape(title)
    );
    for (i, e) in entries.iter().enumerate() {
        let (col, row) = (i % columns, i / columns);
        let cx = (col as f64 + 0.5) * cell;
        let cy = top + row as f64 * (cell + label_h) + cell / 2.0;
        let (lo, hi) = e.profile.bounds();
        let mid = 0.5 * (lo + hi);
        let d = path_data(&e.profile, cx - mid.x, -cy - mid.y, tol);
        let _ = writeln!(
            s,
            r##"<path d="{d}" fill="#d9a520" fill-opacity="0.35" stroke="#5a3a00" stroke-width="{:.3}"/>"##,
            extent * 0.012
        );
        for (k, line) in e.label.iter().enumerate() {
            let size = if k == 0 { text } else { text * 0.72 };
            let y = cy + cell / 2.0 + text * (0.2 + k as f64 * 1.05);
            let weight = if k == 0 { "bold" } else { "normal" };
            let _ = writeln!(
                s,
                r#"<text x="{cx:.3}" y="{y:.3}" font-family="sans-serif" font-size="{size:.3}" font-weight="{weight}" text-anchor="middle">{}</text>"#,
                escape(line)
            );
        }
    }
    let bar_y = height - text * 1.5;
    let _ = writeln!(
        s,
        r#"<path d="M {x0:.3} {bar_y:.3} h 10" stroke="black" stroke-width="{w:.3}"/><text x="{xt:.3}" y="{yt:.3}" font-family="sans-serif" font-size="{text:.3}">10 mm</text>"#,
        x0 = text,
        w = text * 0.25,
        xt = text + 11.0,
        yt = bar_y + text * 0.35,
    );
    s.push_str("</svg>\n");
    s
}
