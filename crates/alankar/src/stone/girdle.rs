//! A stone's girdle: the outline it is seen in from above, about its own centre, its
//! width along x and its length along y (a pear's point, a heart's cleft, a marquise's
//! tips up, along +y), counter-clockwise, every ray from the centre meeting it once.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec2;

use crate::geom::Tolerance;

/// The shape of a girdle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A circle (its length is its width).
    Round,
    /// An ellipse.
    Oval,
    /// Two arcs meeting in a point at each end.
    Marquise,
    /// A round end below and a point above, its sides arcs tangent to the round.
    Pear,
    /// Two lobes and a point, its cleft above.
    Heart,
    /// A rectangle (a square for a princess).
    Rectangle,
    /// A rectangle its corners cut at 45° by `corner` of its width (an emerald's octagon).
    Octagon {
        /// The cut, a share of the width.
        corner: f64,
    },
    /// A square with rounded sides and corners (|x|⁴ + |y|⁴ = 1, scaled).
    Cushion,
    /// A triangle, point down, its corners cut by `corner` of its width.
    Trillion {
        /// The cut, a share of a side.
        corner: f64,
    },
}

impl Shape {
    /// The girdle of `width` × `length` mm, curves followed within `tol`: a closed
    /// polyline, counter-clockwise, its first point on +x.
    pub fn points(self, width: f64, length: f64, tol: Tolerance) -> Vec<DVec2> {
        let (a, b) = (0.5 * width, 0.5 * length);
        let n = |r: f64| tol.arc_segments(r, TAU).max(24);
        match self {
            Shape::Round | Shape::Oval => {
                let k = n(a.max(b));
                (0..k)
                    .map(|i| {
                        let t = TAU * i as f64 / k as f64;
                        DVec2::new(a * t.cos(), b * t.sin())
                    })
                    .collect()
            }
            Shape::Marquise => marquise(a, b, tol),
            Shape::Pear => pear(a, b, tol),
            Shape::Heart => heart(a, b, tol),
            Shape::Rectangle => vec![
                DVec2::new(a, 0.0),
                DVec2::new(a, b),
                DVec2::new(-a, b),
                DVec2::new(-a, -b),
                DVec2::new(a, -b),
            ],
            Shape::Octagon { corner } => {
                let c = corner * width;
                vec![
                    DVec2::new(a, 0.0),
                    DVec2::new(a, b - c),
                    DVec2::new(a - c, b),
                    DVec2::new(-a + c, b),
                    DVec2::new(-a, b - c),
                    DVec2::new(-a, -b + c),
                    DVec2::new(-a + c, -b),
                    DVec2::new(a - c, -b),
                    DVec2::new(a, -b + c),
                ]
            }
            Shape::Cushion => {
                let k = n(a.max(b)) * 2;
                (0..k)
                    .map(|i| {
                        let t = TAU * i as f64 / k as f64;
                        let (c, s) = (t.cos(), t.sin());
                        DVec2::new(
                            a * c.signum() * c.abs().sqrt(),
                            b * s.signum() * s.abs().sqrt(),
                        )
                    })
                    .collect()
            }
            Shape::Trillion { corner } => trillion(a, b, corner),
        }
    }
}

/// Points along the arc about `centre` of radius `r` from angle `from` to `to`, within
/// `tol`, the last left out (the next piece starts there).
fn arc(centre: DVec2, r: f64, from: f64, to: f64, tol: Tolerance) -> Vec<DVec2> {
    let k = tol.arc_segments(r, to - from).max(4);
    (0..k)
        .map(|i| centre + r * DVec2::from_angle(from + (to - from) * i as f64 / k as f64))
        .collect()
}

/// A marquise of half-width `a`, half-length `b`: each side an arc through its widest
/// point and both tips.
fn marquise(a: f64, b: f64, tol: Tolerance) -> Vec<DVec2> {
    if b <= a {
        // As wide as long: a circle.
        return Shape::Round.points(2.0 * a, 2.0 * a, tol);
    }
    // The right side's centre (−c, 0): (a + c)² = c² + b².
    let c = (b * b - a * a) / (2.0 * a);
    let r = a + c;
    let beta = b.atan2(c);
    let mut p = arc(DVec2::new(-c, 0.0), r, 0.0, beta, tol);
    p.extend(arc(DVec2::new(c, 0.0), r, PI - beta, PI + beta, tol));
    p.extend(arc(DVec2::new(-c, 0.0), r, -beta, 0.0, tol));
    p
}

/// A pear of half-width `a`, half-length `b`: a round of radius `a` at the bottom and two
/// arcs tangent to it meeting in the point at the top.
fn pear(a: f64, b: f64, tol: Tolerance) -> Vec<DVec2> {
    let yc = -b + a;
    let h = b - yc;
    if h <= a {
        return Shape::Round.points(2.0 * a, 2.0 * a, tol);
    }
    // The right side's centre (a − ρ, yc), its arc through (0, b): ρ = (a² + h²)/2a.
    let rho = (a * a + h * h) / (2.0 * a);
    let top = h.atan2(rho - a);
    let mut p = arc(DVec2::new(a - rho, yc), rho, 0.0, top, tol);
    p.extend(arc(DVec2::new(rho - a, yc), rho, PI - top, PI, tol));
    p.extend(arc(DVec2::new(0.0, yc), a, PI, TAU, tol));
    p
}

/// A heart of half-width `a`, half-length `b`: two round lobes overlapping at the
/// cleft above, and straight sides from them, each tangent to its lobe, to the point
/// below (a cutter's heart: its point sharp but not a cusp, so every ray from the centre
/// meets the girdle once and sees it from inside).
fn heart(a: f64, b: f64, tol: Tolerance) -> Vec<DVec2> {
    // The lobes: radius rho about (±c, y0), their tops on the box.
    let (rho, c) = (0.55 * a, 0.45 * a);
    let y0 = b - rho;
    let point = DVec2::new(0.0, -b);
    let centre = DVec2::new(c, y0);
    let d = centre - point;
    let reach = d.length();
    if reach <= rho {
        return Shape::Round.points(2.0 * a, 2.0 * b, tol);
    }
    // The right side's tangent point: the ray from the point to the lobe's centre turned
    // clockwise by asin(rho / reach), out along it by the tangent's length.
    let turn = -(rho / reach).asin();
    let along = DVec2::from_angle(d.y.atan2(d.x) + turn);
    let touch = point + along * (reach * reach - rho * rho).sqrt();
    let from = (touch - centre).y.atan2((touch - centre).x);
    let cleft = DVec2::new(0.0, y0 + (rho * rho - c * c).sqrt());
    let to = (cleft - centre).y.atan2((cleft - centre).x);
    let mut p = arc(centre, rho, from, to, tol);
    // The left lobe, mirrored: from the cleft round to its tangent point.
    let left = DVec2::new(-c, y0);
    let (l_from, l_to) = (PI - to, PI - from);
    p.extend(arc(left, rho, l_from, l_to, tol));
    p.push(left + rho * DVec2::from_angle(l_to));
    p.push(point);
    // Counter-clockwise from the right-most point, as every girdle starts.
    let first = (0..p.len())
        .min_by(|&i, &j| angle_from_x(p[i]).total_cmp(&angle_from_x(p[j])))
        .unwrap_or(0);
    p.rotate_left(first);
    p
}

/// A trillion of half-width `a`, half-length `b`, point down, its corners cut.
fn trillion(a: f64, b: f64, corner: f64) -> Vec<DVec2> {
    let tri = [DVec2::new(a, b), DVec2::new(-a, b), DVec2::new(0.0, -b)];
    let cut = corner.clamp(0.0, 0.3);
    let mut p = Vec::new();
    for k in 0..3 {
        let (prev, here, next) = (tri[(k + 2) % 3], tri[k], tri[(k + 1) % 3]);
        p.push(here + (prev - here) * cut);
        p.push(here + (next - here) * cut);
    }
    // Start on the right side, counter-clockwise: the right side's middle first.
    let right = 0.5 * (tri[2] + tri[0]);
    let mut out = vec![right];
    out.extend(p);
    // The cuts took the corners in: stretch it back to fill its box, a by b.
    let (lo, hi) = out.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &q| (lo.min(q), hi.max(q)),
    );
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    out.iter()
        .map(|&q| (q - mid) / half * DVec2::new(a, b))
        .collect()
}

/// The angle of `p` from +x, in [0, 2π).
pub(super) fn angle_from_x(p: DVec2) -> f64 {
    let t = p.y.atan2(p.x);
    if t < 0.0 {
        t + TAU
    } else {
        t
    }
}

/// The girdle `ring` with a point on each ray from the centre at `angles` (each in
/// [0, 2π), increasing) put in where it meets the ring, and where each ray's point is.
/// `None` where the ring is not met once by every ray (not star-shaped about its centre).
pub(super) fn with_rays(ring: &[DVec2], angles: &[f64]) -> Option<(Vec<DVec2>, Vec<usize>)> {
    let n = ring.len();
    let turn: Vec<f64> = ring.iter().map(|p| angle_from_x(*p)).collect();
    // The ring's angles must rise once round (star-shaped): unwrapped from its first.
    let mut unwrapped = Vec::with_capacity(n + 1);
    let mut last = turn[0];
    let mut total = turn[0];
    unwrapped.push(total);
    for &t in &turn[1..] {
        let mut d = t - last;
        if d <= -PI {
            d += TAU;
        }
        if d <= 0.0 {
            return None;
        }
        total += d;
        unwrapped.push(total);
        last = t;
    }
    let mut d = turn[0] - last;
    if d <= -PI {
        d += TAU;
    }
    if d <= 0.0 || (total + d - turn[0] - TAU).abs() > 1e-9 {
        return None;
    }
    unwrapped.push(turn[0] + TAU);
    let mut out = Vec::with_capacity(n + angles.len());
    let mut at = Vec::with_capacity(angles.len());
    let mut next_ray = 0;
    // Each ray's angle in the ring's unwrapped range.
    let rays: Vec<f64> = angles
        .iter()
        .map(|&a| if a < turn[0] { a + TAU } else { a })
        .collect();
    let mut order: Vec<usize> = (0..rays.len()).collect();
    order.sort_by(|&i, &j| rays[i].total_cmp(&rays[j]));
    let mut slot = vec![0; rays.len()];
    for i in 0..n {
        let (a0, a1) = (unwrapped[i], unwrapped[i + 1]);
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        out.push(p);
        while next_ray < order.len() && rays[order[next_ray]] < a1 {
            let r = order[next_ray];
            if rays[r] <= a0 + 1e-12 {
                slot[r] = out.len() - 1;
            } else {
                let dir = DVec2::from_angle(angles[r]);
                let x = ray_meets(dir, p, q)?;
                out.push(x);
                slot[r] = out.len() - 1;
            }
            next_ray += 1;
        }
    }
    at.extend(slot);
    Some((out, at))
}

/// Where the ray from the origin along `dir` meets segment `p`–`q`.
fn ray_meets(dir: DVec2, p: DVec2, q: DVec2) -> Option<DVec2> {
    let e = q - p;
    let den = dir.perp_dot(e);
    if den.abs() < 1e-300 {
        return None;
    }
    let t = p.perp_dot(e) / den;
    (t > 0.0).then(|| dir * t)
}

/// The angles of `count` rays from the top (+y) round, counter-clockwise, each in
/// [0, 2π), and of the rays halfway between them: a brilliant's mains and its halves.
pub(super) fn ray_angles(count: usize) -> (Vec<f64>, Vec<f64>) {
    let step = TAU / count as f64;
    let wrap = |t: f64| t.rem_euclid(TAU);
    (
        (0..count)
            .map(|k| wrap(FRAC_PI_2 + step * k as f64))
            .collect(),
        (0..count)
            .map(|k| wrap(FRAC_PI_2 + step * (k as f64 + 0.5)))
            .collect(),
    )
}
