//! Drawing a solved sketch: its outline filled, construction geometry dashed, points as
//! dots with their names, and every constraint marked where it acts. Millimetres, y up.

use std::f64::consts::PI;
use std::fmt::Write;

use glam::DVec2;

use super::Solved;
use crate::geom::Tolerance;
use crate::units::svg::{document, escape, path_data};

/// The solved sketch as SVG, true scale, with a title line.
pub fn draw(solved: &Solved, title: &str) -> String {
    let (lo, hi) = solved.profile.bounds();
    let mut lo = lo - solved.offset;
    let mut hi = hi - solved.offset;
    for p in solved.points.values() {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let extent = (hi - lo).max_element().max(1.0);
    let margin = extent * 0.15;
    let text = extent * 0.03;
    let (w, h) = (
        hi.x - lo.x + 2.0 * margin,
        hi.y - lo.y + 2.0 * margin + text * 2.0,
    );
    let (dx, dy) = (margin - lo.x, -(hi.y + margin + text * 2.0));
    let pt = |p: DVec2| format!("{:.5} {:.5}", p.x + dx, -(p.y + dy));
    let stroke = extent * 0.004;
    let mut s = document(w, h);
    let _ = writeln!(
        s,
        r#"<text x="{:.3}" y="{:.3}" font-family="sans-serif" font-size="{:.3}" font-weight="bold">{}</text>"#,
        text,
        text * 1.6,
        text * 1.2,
        escape(title)
    );
    let tol = Tolerance::new((extent * 1e-4).clamp(Tolerance::MIN_MM, Tolerance::MAX_MM))
        .unwrap_or_default();
    // The profile is centred; draw it back where the sketch solved it.
    let d = path_data(
        &solved.profile,
        dx - solved.offset.x,
        dy - solved.offset.y,
        tol,
    );
    let _ = writeln!(
        s,
        r##"<path class="outline" d="{d}" fill="#d9a520" fill-opacity="0.3" stroke="#5a3a00" stroke-width="{stroke:.4}"/>"##
    );
    let dash = format!(
        r#"stroke-dasharray="{:.3} {:.3}""#,
        stroke * 4.0,
        stroke * 3.0
    );
    for (_, a, b, construction) in &solved.lines {
        if *construction {
            let _ = writeln!(
                s,
                r##"<path class="construction" d="M {} L {}" stroke="#3070c0" stroke-width="{:.4}" {dash} fill="none"/>"##,
                pt(*a),
                pt(*b),
                stroke * 0.7
            );
        }
    }
    for (_, c, r, start, sweep, construction) in &solved.arcs {
        if *construction {
            let n = ((sweep.abs() / (PI / 32.0)).ceil() as usize).max(2);
            let mut d = String::new();
            for i in 0..=n {
                let p = *c + *r * DVec2::from_angle(start + sweep * i as f64 / n as f64);
                let _ = write!(d, "{} {}", if i == 0 { "M" } else { " L" }, pt(p));
            }
            let _ = writeln!(
                s,
                r##"<path class="construction" d="{d}" stroke="#3070c0" stroke-width="{:.4}" {dash} fill="none"/>"##,
                stroke * 0.7
            );
        }
    }
    for (name, p) in &solved.points {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.5}" cy="{:.5}" r="{:.4}" fill="#222"/><text x="{:.5}" y="{:.5}" font-family="sans-serif" font-size="{:.3}" fill="#555">{}</text>"##,
            p.x + dx,
            -(p.y + dy),
            stroke * 1.5,
            p.x + dx + stroke * 3.0,
            -(p.y + dy) - stroke * 3.0,
            text * 0.7,
            escape(name)
        );
    }
    // Marks at one place are stacked, not overprinted.
    let mut placed: Vec<(DVec2, usize)> = Vec::new();
    for (at, label) in &solved.marks {
        let row = match placed.iter_mut().find(|(p, _)| p.distance(*at) < text) {
            Some((_, n)) => {
                *n += 1;
                *n
            }
            None => {
                placed.push((*at, 0));
                0
            }
        };
        let at = *at - DVec2::new(0.0, row as f64 * text * 0.85);
        let _ = writeln!(
            s,
            r##"<text class="constraint" x="{:.5}" y="{:.5}" font-family="sans-serif" font-size="{:.3}" fill="#b02020">{}</text>"##,
            at.x + dx + stroke * 3.0,
            -(at.y + dy) + text * 0.9,
            text * 0.75,
            escape(label)
        );
    }
    s.push_str("</svg>\n");
    s
}
