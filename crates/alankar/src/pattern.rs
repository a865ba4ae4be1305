//! Patterns: where the copies of a motif (a unit or a cluster) go on a piece's sheet — its
//! surface unrolled, x along the surface's u (around a bangle), y along v (across it), in
//! mm. Layouts: the paper's rectangular `grid` over the parametric bounding box, `circular`
//! about a point, and `curve`-driven along a line, arc, wave, spline or border, spaced by
//! arc length measured on the surface.
//!
//! Uses `geom` only; the caller supplies the surface's metric as a function.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec2;

/// One motif's place on the sheet: its centre (mm) and its rotation (radians,
/// counter-clockwise, 0 = the motif's up along +y, across the band).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Centre on the sheet, mm.
    pub at: DVec2,
    /// Rotation in the tangent plane, radians.
    pub angle: f64,
    /// Scale of the motif (1 but for bubble packing, where each motif takes its bubble's
    /// size).
    pub scale: f64,
}

/// The sheet a pattern is laid on: `size` mm, closed on itself along x when `periodic_x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sheet {
    /// Length (x) and width (y), mm.
    pub size: DVec2,
    /// Whether x wraps (a bangle's circumference).
    pub periodic_x: bool,
}

/// An `around` × `across` grid, each copy in the middle of its cell, rows kept `margin_mm`
/// from the sheet's long edges, every copy moved `shift` of a cell around, odd rows a
/// further half cell when `stagger`. On a periodic sheet the cells tile the whole period,
/// so the spacing across the seam equals every other spacing; on a sheet with ends the
/// margin holds at the ends too and the staggered rows hold one copy fewer (a brick bond).
pub(crate) fn grid(
    sheet: &Sheet,
    around: usize,
    across: usize,
    margin_mm: f64,
    shift: f64,
    stagger: bool,
    angle: f64,
) -> Vec<Placement> {
    // A band closes on itself, so copies space evenly right round it; a sheet with
    // ends keeps the margin at them too, and its staggered rows (a brick bond) hold one
    // copy fewer, each between two of the row before.
    let (x0, pitch_x) = if sheet.periodic_x {
        (0.0, sheet.size.x / around as f64)
    } else {
        (margin_mm, (sheet.size.x - 2.0 * margin_mm) / around as f64)
    };
    let pitch_y = (sheet.size.y - 2.0 * margin_mm) / across as f64;
    let mut out = Vec::with_capacity(around * across);
    for j in 0..across {
        let y = margin_mm + (j as f64 + 0.5) * pitch_y;
        let staggered = stagger && j % 2 == 1;
        let shift = shift + if staggered { 0.5 } else { 0.0 };
        let count = if staggered && !sheet.periodic_x {
            around.saturating_sub(1)
        } else {
            around
        };
        for i in 0..count {
            out.push(Placement {
                at: DVec2::new(x0 + (i as f64 + 0.5 + shift) * pitch_x, y),
                angle,
                scale: 1.0,
            });
        }
    }
    out
}

/// `count` copies on a circle of `radius_mm` about `centre`, the first at polar angle
/// `start`; each turned to face out from the centre when `face_out`, then by `angle`.
pub(crate) fn circular(
    centre: DVec2,
    count: usize,
    radius_mm: f64,
    start: f64,
    face_out: bool,
    angle: f64,
) -> Vec<Placement> {
    (0..count)
        .map(|k| {
            let theta = start + TAU * k as f64 / count as f64;
            let facing = if face_out { theta - FRAC_PI_2 } else { 0.0 };
            Placement {
                at: centre + radius_mm * DVec2::from_angle(theta),
                angle: facing + angle,
                scale: 1.0,
            }
        })
        .collect()
}

/// A curve drawn on the sheet, mm.
#[derive(Clone, Debug, PartialEq)]
pub enum Path {
    /// A straight line.
    Line {
        /// Start.
        from: DVec2,
        /// End.
        to: DVec2,
    },
    /// A circular arc about `centre` from polar angle `start` to `end`, radians.
    Arc {
        /// Centre.
        centre: DVec2,
        /// Radius, mm.
        radius: f64,
        /// Start angle.
        start: f64,
        /// End angle (less than start runs clockwise).
        end: f64,
    },
    /// A sine wave round the whole sheet: `waves` whole periods about the line y = `y`.
    Wave {
        /// The centre line's y, mm.
        y: f64,
        /// Amplitude, mm.
        amplitude: f64,
        /// Whole periods over the sheet's length.
        waves: u32,
        /// Phase, radians.
        phase: f64,
        /// The sheet's length, mm.
        length: f64,
    },
    /// A smooth curve through points (Catmull–Rom, passing through every point).
    Spline {
        /// The points, at least two.
        points: Vec<DVec2>,
    },
    /// A line parallel to a long edge of the sheet, `y` mm from its lower edge, round the
    /// whole sheet.
    Border {
        /// Its y, mm.
        y: f64,
        /// The sheet's length, mm.
        length: f64,
    },
    /// A polyline parametrised by its length on the sheet: closed (a pendant's outline
    /// drawn in, its border; a unit's outline), from its first point round to it again, or
    /// open (a spiral, a scroll), from its first point to its last.
    Polyline {
        /// Its corners: at least three closed, two open.
        points: Vec<DVec2>,
        /// Whether its last point joins its first.
        closed: bool,
    },
}

impl Path {
    /// Whether the path closes round a periodic sheet (its end is its start, one period on).
    pub fn wraps(&self) -> bool {
        matches!(
            self,
            Path::Wave { .. } | Path::Border { .. } | Path::Polyline { closed: true, .. }
        )
    }

    /// The path as a polyline fine enough to follow (a polyline's own points), and where it
    /// closes: the point after its last is its first moved by this (zero where it closes
    /// on the sheet, a period along for a curve round a band); `None` for an open one.
    pub fn polyline(&self) -> (Vec<DVec2>, Option<DVec2>) {
        match self {
            Path::Polyline { points, closed } => (points.clone(), closed.then_some(DVec2::ZERO)),
            _ => {
                const STEPS: usize = 2048;
                let wraps = self.wraps();
                let n = if wraps { STEPS } else { STEPS + 1 };
                let points = (0..n)
                    .map(|k| self.point(k as f64 / STEPS as f64))
                    .collect();
                let closes = wraps.then(|| self.point(1.0) - self.point(0.0));
                (points, closes)
            }
        }
    }

    /// The point at parameter `t` in 0..=1.
    pub fn point(&self, t: f64) -> DVec2 {
        match self {
            Path::Line { from, to } => from.lerp(*to, t),
            Path::Arc {
                centre,
                radius,
                start,
                end,
            } => *centre + *radius * DVec2::from_angle(start + (end - start) * t),
            Path::Wave {
                y,
                amplitude,
                waves,
                phase,
                length,
            } => DVec2::new(
                t * length,
                y + amplitude * (TAU * f64::from(*waves) * t + phase).sin(),
            ),
            Path::Spline { points } => catmull_rom(points, None, t),
            Path::Border { y, length } => DVec2::new(t * length, *y),
            Path::Polyline { points, closed } => along_polyline(points, *closed, t),
        }
    }
}

/// The point `t` (0..=1) of the way along the polyline `points` (round it and back to
/// its first point when `closed`), by length.
fn along_polyline(points: &[DVec2], closed: bool, t: f64) -> DVec2 {
    let n = points.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    let edge = |i: usize| points[i].distance(points[(i + 1) % n]);
    let total: f64 = (0..edges).map(edge).sum();
    let mut left = t.clamp(0.0, 1.0) * total;
    for i in 0..edges {
        let e = edge(i);
        if left <= e || i + 1 == edges {
            return points[i].lerp(points[(i + 1) % n], (left / e.max(1e-300)).min(1.0));
        }
        left -= e;
    }
    points.first().copied().unwrap_or(DVec2::ZERO)
}

/// An Archimedean spiral about `centre` from radius `inner` at angle `start` out to
/// `outer` over `turns` (clockwise when `clockwise`), its chords within `tol` of it.
pub(crate) fn spiral(
    centre: DVec2,
    (inner, outer): (f64, f64),
    turns: f64,
    start: f64,
    clockwise: bool,
    tol: crate::geom::Tolerance,
) -> Vec<DVec2> {
    let sweep = TAU * turns;
    let n = tol.arc_segments(inner.max(outer), sweep).max(8);
    let sign = if clockwise { -1.0 } else { 1.0 };
    (0..=n)
        .map(|k| {
            let s = k as f64 / n as f64;
            centre + (inner + (outer - inner) * s) * DVec2::from_angle(start + sign * sweep * s)
        })
        .collect()
}

/// An S-scroll `size` long end to end about `middle`, along the direction `angle`: a
/// spiral of `turns` from the inside of its left eye out to the middle, then one winding
/// the other way from the middle in to the inside of its right eye (each eye's inside a
/// tenth of its outside), so the curve runs on through the middle without a corner.
pub(crate) fn scroll(
    middle: DVec2,
    size: f64,
    turns: f64,
    angle: f64,
    tol: crate::geom::Tolerance,
) -> Vec<DVec2> {
    let r = 0.25 * size;
    let (inner, sweep) = (0.1 * r, TAU * turns);
    // The left eye's spiral ends at the middle at angle 0 about its centre (−r, 0),
    // winding counter-clockwise; the right's starts there at angle π about (r, 0),
    // winding clockwise.
    let left = spiral(DVec2::new(-r, 0.0), (inner, r), turns, -sweep, false, tol);
    let right = spiral(DVec2::new(r, 0.0), (r, inner), turns, PI, true, tol);
    // Scaled so the S measures `size` end to end.
    let s: Vec<DVec2> = left.into_iter().chain(right.into_iter().skip(1)).collect();
    let (lo, hi) = crate::geom::bounds(&s);
    let k = size / (hi.x - lo.x).max(1e-12);
    let turn = DVec2::from_angle(angle);
    s.into_iter().map(|p| middle + turn.rotate(k * p)).collect()
}

/// Uniform Catmull–Rom through `points`, t over the whole chain. The ends are doubled,
/// unless `before` gives the point to lead in from ahead of the first.
pub(crate) fn catmull_rom(points: &[DVec2], before: Option<DVec2>, t: f64) -> DVec2 {
    let n = points.len();
    if n < 2 {
        return points.first().copied().unwrap_or(DVec2::ZERO);
    }
    let spans = (n - 1) as f64;
    let s = (t.clamp(0.0, 1.0) * spans).min(spans - 1e-12);
    let i = s.floor() as isize;
    let u = s - i as f64;
    let p = |k: isize| match before {
        Some(b) if k < 0 => b,
        _ => points[k.clamp(0, n as isize - 1) as usize],
    };
    let (p0, p1, p2, p3) = (p(i - 1), p(i), p(i + 1), p(i + 2));
    let (u2, u3) = (u * u, u * u * u);
    0.5 * ((2.0 * p1)
        + (p2 - p0) * u
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u2
        + (3.0 * p1 - p0 - 3.0 * p2 + p3) * u3)
}

/// How many copies go along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spacing {
    /// This many, evenly by arc length.
    Count(usize),
    /// As many as fit at this arc-length pitch, mm (on a wrapping curve, the pitch is
    /// adjusted so they close up evenly).
    Pitch(f64),
    /// One element that runs the whole curve (a wire), drawn on the sheet itself: placed
    /// at the sheet's origin, unturned.
    Whole,
}

/// The samples of a path with their arc length along it, measured by `metric` (the
/// distance on the surface between two nearby sheet points).
fn arc_table(path: &Path, metric: &dyn Fn(DVec2, DVec2) -> f64) -> Vec<(f64, f64)> {
    const N: usize = 4096;
    let mut table = Vec::with_capacity(N + 1);
    let mut s = 0.0;
    let mut prev = path.point(0.0);
    table.push((0.0, 0.0));
    for i in 1..=N {
        let t = i as f64 / N as f64;
        let p = path.point(t);
        s += metric(prev, p);
        table.push((t, s));
        prev = p;
    }
    table
}

/// The length of `path` on the surface, mm.
pub(crate) fn path_length(path: &Path, metric: &dyn Fn(DVec2, DVec2) -> f64) -> f64 {
    arc_table(path, metric).last().map_or(0.0, |&(_, s)| s)
}

/// Copies along `path`, spaced by arc length on the surface (each in the middle of its
/// share of the length); with `tangent`, each turned so its up follows the curve's
/// direction, then by `angle`.
pub(crate) fn along(
    path: &Path,
    spacing: Spacing,
    tangent: bool,
    angle: f64,
    metric: &dyn Fn(DVec2, DVec2) -> f64,
) -> Vec<Placement> {
    if spacing == Spacing::Whole {
        return vec![Placement {
            at: DVec2::ZERO,
            angle: 0.0,
            scale: 1.0,
        }];
    }
    let table = arc_table(path, metric);
    let length = table.last().map_or(0.0, |&(_, s)| s);
    let stations: Vec<f64> = match spacing {
        Spacing::Whole => Vec::new(),
        Spacing::Count(n) => (0..n)
            .map(|k| (k as f64 + 0.5) * length / n as f64)
            .collect(),
        Spacing::Pitch(p) if path.wraps() => {
            let n = ((length / p).round() as usize).max(1);
            (0..n)
                .map(|k| (k as f64 + 0.5) * length / n as f64)
                .collect()
        }
        Spacing::Pitch(p) => {
            let n = ((length / p).floor() as usize).max(1);
            (0..n)
                .map(|k| length / 2.0 + (k as f64 - (n as f64 - 1.0) / 2.0) * p)
                .collect()
        }
    };
    stations
        .into_iter()
        .map(|s| {
            let t = t_at(&table, s);
            let h = 1e-6;
            let dir = path.point((t + h).min(1.0)) - path.point((t - h).max(0.0));
            let facing = if tangent {
                dir.to_angle() - FRAC_PI_2
            } else {
                0.0
            };
            Placement {
                at: path.point(t),
                angle: facing + angle,
                scale: 1.0,
            }
        })
        .collect()
}

/// The parameter where the arc length reaches `s`, by interpolating the table.
fn t_at(table: &[(f64, f64)], s: f64) -> f64 {
    let k = table
        .partition_point(|&(_, len)| len < s)
        .clamp(1, table.len() - 1);
    let ((t0, s0), (t1, s1)) = (table[k - 1], table[k]);
    if s1 > s0 {
        t0 + (t1 - t0) * (s - s0) / (s1 - s0)
    } else {
        t0
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn flat(a: DVec2, b: DVec2) -> f64 {
        a.distance(b)
    }

    #[test]
    fn grid_is_even_including_across_the_seam() {
        let sheet = Sheet {
            size: DVec2::new(189.5, 12.0),
            periodic_x: true,
        };
        let g = grid(&sheet, 24, 2, 0.0, 0.0, false, 0.0);
        assert_eq!(g.len(), 48);
        let row: Vec<f64> = g.iter().filter(|p| p.at.y == 3.0).map(|p| p.at.x).collect();
        assert_eq!(row.len(), 24);
        for k in 0..24 {
            let next = if k + 1 < 24 {
                row[k + 1]
            } else {
                row[0] + 189.5
            };
            assert!((next - row[k] - 189.5 / 24.0).abs() < 1e-12);
        }
        assert!(g.iter().all(|p| p.at.y == 3.0 || p.at.y == 9.0));
        // Margins pull the rows in; stagger shifts odd rows half a pitch.
        let m = grid(&sheet, 4, 2, 2.0, 0.0, true, 0.0);
        assert_eq!((m[0].at.y, m[4].at.y), (4.0, 8.0));
        assert!((m[4].at.x - m[0].at.x - 189.5 / 8.0).abs() < 1e-12);
    }

    #[test]
    fn circular_copies_on_their_circle_facing_out() {
        let c = circular(DVec2::new(10.0, 6.0), 6, 3.0, FRAC_PI_2, true, 0.0);
        for (k, p) in c.iter().enumerate() {
            let d = p.at - DVec2::new(10.0, 6.0);
            assert!((d.length() - 3.0).abs() < 1e-12);
            let theta = FRAC_PI_2 + TAU * k as f64 / 6.0;
            assert!((d.normalize() - DVec2::from_angle(theta)).length() < 1e-12);
            let up = DVec2::from_angle(p.angle).rotate(DVec2::Y);
            assert!((up - d.normalize()).length() < 1e-12);
        }
    }

    #[test]
    fn curve_spacing_is_even_by_arc_length() {
        // A wave round a 200 mm sheet: 40 copies, equal arc-length steps.
        let wave = Path::Wave {
            y: 6.0,
            amplitude: 2.0,
            waves: 5,
            phase: 0.0,
            length: 200.0,
        };
        let p = along(&wave, Spacing::Count(40), true, 0.0, &flat);
        let len = path_length(&wave, &flat);
        // The arc length of a sine: more than its run.
        assert!(len > 200.0 + 1.0);
        let dense: Vec<DVec2> = (0..=200_000)
            .map(|i| wave.point(i as f64 / 200_000.0))
            .collect();
        let s_of = |q: DVec2| -> f64 {
            let mut s = 0.0;
            for w in dense.windows(2) {
                if w[0].distance(q) < 1e-3 && w[0].x <= q.x {
                    return s + w[0].distance(q);
                }
                s += w[0].distance(w[1]);
            }
            s
        };
        let s: Vec<f64> = p.iter().map(|q| s_of(q.at)).collect();
        for k in 1..40 {
            let step = s[k] - s[k - 1];
            assert!(
                (step - len / 40.0).abs() < 0.01 * len / 40.0,
                "step {k}: {step}"
            );
        }
        // Tangent-oriented: the copy's up is along the curve.
        let a = &p[3];
        let t = a.at.x / 200.0;
        let slope = 2.0 * TAU * 5.0 / 200.0 * (TAU * 5.0 * t).cos();
        let up = DVec2::from_angle(a.angle).rotate(DVec2::Y);
        assert!((up - DVec2::new(1.0, slope).normalize()).length() < 1e-4);
    }

    #[test]
    fn arc_line_spline_and_border() {
        let arc = Path::Arc {
            centre: DVec2::ZERO,
            radius: 10.0,
            start: 0.0,
            end: PI,
        };
        assert!((path_length(&arc, &flat) - 10.0 * PI).abs() < 1e-4);
        let line = Path::Line {
            from: DVec2::ZERO,
            to: DVec2::new(30.0, 0.0),
        };
        let p = along(&line, Spacing::Pitch(4.0), false, 0.0, &flat);
        assert_eq!(p.len(), 7);
        assert!((p[1].at.x - p[0].at.x - 4.0).abs() < 1e-9 && (p[3].at.x - 15.0).abs() < 1e-9);
        let spline = Path::Spline {
            points: vec![DVec2::ZERO, DVec2::new(5.0, 2.0), DVec2::new(10.0, 0.0)],
        };
        for (t, q) in [
            (0.0, DVec2::ZERO),
            (0.5, DVec2::new(5.0, 2.0)),
            (1.0, DVec2::new(10.0, 0.0)),
        ] {
            assert!(spline.point(t).distance(q) < 1e-9, "{t}");
        }
        let border = Path::Border {
            y: 1.5,
            length: 100.0,
        };
        let b = along(&border, Spacing::Pitch(3.0), true, 0.0, &flat);
        // 100/3 rounds to 33 copies that close up evenly round the period.
        assert_eq!(b.len(), 33);
        assert!((b[1].at.x - b[0].at.x - 100.0 / 33.0).abs() < 1e-6);
    }

    #[test]
    fn a_spiral_runs_from_its_inner_radius_out_to_its_outer_over_its_turns() {
        let tol = crate::geom::Tolerance::new(0.005).unwrap();
        let c = DVec2::new(3.0, 4.0);
        let pts = spiral(c, (0.5, 4.0), 2.5, 0.3, false, tol);
        assert!((pts[0].distance(c) - 0.5).abs() < 1e-12);
        assert!((pts.last().unwrap().distance(c) - 4.0).abs() < 1e-12);
        // Its radius grows with its angle, evenly: 3.5 mm over 2.5 turns, counter-clockwise.
        let mut turned = 0.0;
        for w in pts.windows(2) {
            let (a, b) = (w[0] - c, w[1] - c);
            let step = a.angle_to(b);
            assert!(step > 0.0, "it winds counter-clockwise");
            turned += step;
            let r = 0.5 + 3.5 * turned / (TAU * 2.5);
            assert!((b.length() - r).abs() < 1e-9, "{} against {r}", b.length());
        }
        assert!((turned - TAU * 2.5).abs() < 1e-9);
        // Its length on the sheet against the closed form of the Archimedean spiral
        // r = a + bθ, ∫ √(r² + b²) dθ: short of it by its chords' shortfall (θ²/24 for
        // chords of θ: 4e-4 at the outer turn).
        let b = 3.5 / (TAU * 2.5);
        let f = |r: f64| {
            0.5 / b * (r * (r * r + b * b).sqrt() + b * b * (r + (r * r + b * b).sqrt()).ln())
        };
        let want = f(4.0) - f(0.5);
        let path = Path::Polyline {
            points: pts,
            closed: false,
        };
        let got = path_length(&path, &|p, q| p.distance(q));
        assert!(
            got < want && got / want > 1.0 - 1e-3,
            "{got} against {want}"
        );
    }

    #[test]
    fn a_scroll_is_two_spirals_winding_opposite_ways_through_its_middle_without_a_corner() {
        let tol = crate::geom::Tolerance::new(0.005).unwrap();
        let m = DVec2::new(10.0, 5.0);
        let pts = scroll(m, 20.0, 1.5, 0.0, tol);
        // 20 mm end to end, the same turned a half turn about its middle, through which
        // it passes. Its eyes' centres R either side of the middle, their insides a tenth
        // of R: the start, 1.5 turns in, R + R/10 left of the middle.
        let (lo, hi) = crate::geom::bounds(&pts);
        assert!((hi.x - lo.x - 20.0).abs() < 1e-9, "{}", hi.x - lo.x);
        let n = pts.len();
        for i in 0..n {
            assert!(
                (pts[i] - m + (pts[n - 1 - i] - m)).length() < 1e-9,
                "not an S at {i}"
            );
        }
        let eye = (m.x - pts[0].x) / 1.1;
        assert!(
            (pts[0].y - m.y).abs() < 1e-9 && eye > 5.0 && eye < 6.0,
            "{eye}"
        );
        let (l, r) = (m - DVec2::new(eye, 0.0), m + DVec2::new(eye, 0.0));
        assert!(pts.iter().any(|p| p.distance(m) < 1e-9));
        // No corner anywhere: each chord turns from the last by a few degrees at most.
        for w in pts.windows(3) {
            let turn = (w[1] - w[0]).angle_to(w[2] - w[1]).abs();
            assert!(turn < 0.2, "a corner of {turn} rad at {}", w[1]);
        }
        // Winding opposite ways: the left eye counter-clockwise, the right clockwise.
        let k = pts.iter().position(|p| p.distance(m) < 1e-9).unwrap();
        let winding = |c: DVec2, s: &[DVec2]| -> f64 {
            s.windows(2).map(|w| (w[0] - c).angle_to(w[1] - c)).sum()
        };
        assert!((winding(l, &pts[..=k]) - TAU * 1.5).abs() < 1e-6);
        assert!((winding(r, &pts[k..]) + TAU * 1.5).abs() < 1e-6);
    }
}
