//! The jhumka: a bell-shaped earring drop, a thin shell of revolution whose outer profile
//! is a smooth curve through the jeweller's points (from the top, on the axis, down to
//! the rim), with a loop at the top for the ear-wire. Motifs lie on the bell's outside.
//! The same solid, from any profile, is the tool's user surface of revolution.

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::surface::{ArcMap, Domain, Surface};

/// A jhumka bell.
#[derive(Clone, Debug, PartialEq)]
pub struct Jhumka {
    /// The outer profile's points (r, z), mm, from the top (r = 0) to the rim.
    pub profile: Vec<DVec2>,
    /// Wall thickness, mm.
    pub thickness_mm: f64,
    /// The loop's inner diameter, mm (0 for none).
    pub loop_mm: f64,
    /// The loop's wire, mm.
    pub wire_mm: f64,
}

/// The profile curve through `points`, t over 0..=1: a cubic Hermite spline on
/// centripetal knots (spaced by the square root of the distance between points, so points
/// close together make no loop or cusp), at each point along the circle through it and its
/// neighbours, each coordinate's slope at a point limited so that
/// between two points neither r nor z leaves the range the two span (Hyman's filter:
/// zero where a coordinate turns back, at most three times its neighbouring steps). The
/// curve never overshoots a point: a flat crown stays below its top, points in a
/// straight line stay on it. A crown on the axis is smooth (the curve leads in from the
/// mirror of the second point, so it crosses the axis square), unless its first three
/// points lie in a line: then it is a cone's point, as drawn.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Spline {
    points: Vec<DVec2>,
    knots: Vec<f64>,
    /// Each point's slope (d/dt), filtered.
    slopes: Vec<DVec2>,
}

impl Spline {
    /// The curve through `points`, its knots and slopes found once for every point on it.
    pub(crate) fn through(points: &[DVec2]) -> Spline {
        let n = points.len();
        if n < 2 {
            return Spline {
                points: points.to_vec(),
                knots: vec![0.0; n],
                slopes: vec![DVec2::ZERO; n],
            };
        }
        let mirror = (points[0].x.abs() < 1e-12 && !pointed(points))
            .then(|| DVec2::new(-points[1].x, points[1].y));
        let step = |a: DVec2, b: DVec2| a.distance(b).sqrt();
        let mut knots = Vec::with_capacity(n);
        knots.push(0.0);
        for w in points.windows(2) {
            knots.push(knots[knots.len() - 1] + step(w[0], w[1]).max(1e-12));
        }
        // The point and knot before the first (the mirror, if any), and after the last: none.
        let point = |k: isize| match (k, mirror) {
            (-1, Some(m)) => Some(m),
            (k, _) if (0..n as isize).contains(&k) => Some(points[k as usize]),
            _ => None,
        };
        let knot = |k: isize| match (k, mirror) {
            (-1, Some(_)) => Some(-knots[1]),
            (k, _) if (0..n as isize).contains(&k) => Some(knots[k as usize]),
            _ => None,
        };
        // The slope (d/dt) of each coordinate at point k.
        let slope = |k: isize| -> DVec2 {
            let (p, tk) = (points[k as usize], knots[k as usize]);
            let before = point(k - 1)
                .zip(knot(k - 1))
                .map(|(q, tq)| (p - q) / (tk - tq));
            let after = point(k + 1)
                .zip(knot(k + 1))
                .map(|(q, tq)| (q - p) / (tq - tk));
            let raw = match (before, after) {
                (Some(d0), Some(d1)) => {
                    // Along the circle through the point and its neighbours (the chord between
                    // the neighbours where they are in line), as fast as the two chords' speeds'
                    // harmonic mean: the bend is spread over both spans, not gathered at the
                    // point.
                    let (a, c) = (point(k - 1).unwrap_or(p), point(k + 1).unwrap_or(p));
                    let (u, v) = (a - p, c - p);
                    let d = 2.0 * u.perp_dot(v);
                    let along = if d.abs() < 1e-12 * u.length() * v.length() {
                        c - a
                    } else {
                        // The centre, from p, and the tangent square to it, forwards.
                        let centre = (v * u.length_squared() - u * v.length_squared()).perp() / d;
                        let t = centre.perp();
                        if t.dot(c - a) < 0.0 {
                            -t
                        } else {
                            t
                        }
                    };
                    let (s0, s1) = (d0.length(), d1.length());
                    along.normalize_or_zero() * (2.0 * s0 * s1 / (s0 + s1).max(1e-300))
                }
                (Some(d), None) | (None, Some(d)) => d,
                (None, None) => DVec2::ZERO,
            };
            let limit = |m: f64, d0: Option<f64>, d1: Option<f64>| {
                let steps: Vec<f64> = d0.into_iter().chain(d1).collect();
                let turns = steps.windows(2).any(|w| w[0] * w[1] <= 0.0);
                if turns || steps.iter().any(|d| m * d <= 0.0) {
                    return 0.0;
                }
                let most = 3.0 * steps.iter().fold(f64::INFINITY, |a, d| a.min(d.abs()));
                m.signum() * m.abs().min(most)
            };
            DVec2::new(
                limit(raw.x, before.map(|d| d.x), after.map(|d| d.x)),
                limit(raw.y, before.map(|d| d.y), after.map(|d| d.y)),
            )
        };
        Spline {
            points: points.to_vec(),
            slopes: (0..n as isize).map(slope).collect(),
            knots,
        }
    }

    /// The unit normal at `t`, to the right of the way the curve runs (outward, for a
    /// profile running from the crown down to the rim).
    pub(crate) fn outward(&self, t: f64) -> DVec2 {
        let h = 1e-6;
        let d = self.at((t + h).min(1.0)) - self.at((t - h).max(0.0));
        DVec2::new(-d.y, d.x).normalize_or_zero()
    }

    /// The point at `t` (0 the first point, 1 the last).
    pub(crate) fn at(&self, t: f64) -> DVec2 {
        let (points, knots, n) = (&self.points, &self.knots, self.points.len());
        if n < 2 {
            return points.first().copied().unwrap_or(DVec2::ZERO);
        }
        let s = t.clamp(0.0, 1.0) * knots[n - 1];
        let i = knots[1..n - 1].partition_point(|&x| x < s);
        let h = knots[i + 1] - knots[i];
        let (p0, p1, m0, m1) = (points[i], points[i + 1], self.slopes[i], self.slopes[i + 1]);
        let u = ((s - knots[i]) / h).clamp(0.0, 1.0);
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * p0
            + (u3 - 2.0 * u2 + u) * h * m0
            + (-2.0 * u3 + 3.0 * u2) * p1
            + (u3 - u2) * h * m1
    }
}

/// Whether a profile's crown is a cone's point: its first three points in a line.
fn pointed(points: &[DVec2]) -> bool {
    let [a, b, c] = match points {
        [a, b, c, ..] => [*a, *b, *c],
        _ => return false,
    };
    let (u, v) = (b - a, c - b);
    u.perp_dot(v).abs() <= 1e-3 * u.length() * v.length() && u.dot(v) > 0.0
}

/// A closed mesh of `section` (a closed polygon in (r, z), r ≥ 0) revolved about z in `n`
/// steps; points on the axis (r = 0) become single poles.
pub(crate) fn revolve(section: &[DVec2], n: usize) -> Mesh {
    let m = section.len();
    let pole = |k: usize| section[k].x <= 1e-12;
    let mut vertices = Vec::new();
    let mut index = vec![0u32; m];
    for (k, p) in section.iter().enumerate() {
        index[k] = vertices.len() as u32;
        if pole(k) {
            vertices.push(DVec3::new(0.0, 0.0, p.y));
        } else {
            for i in 0..n {
                let (s, c) = (TAU * (i as f64 + super::FACET_PHASE) / n as f64).sin_cos();
                vertices.push(DVec3::new(p.x * c, p.x * s, p.y));
            }
        }
    }
    let at = |k: usize, i: usize| {
        if pole(k) {
            index[k]
        } else {
            index[k] + (i % n) as u32
        }
    };
    let mut triangles = Vec::new();
    for k in 0..m {
        let j = (k + 1) % m;
        match (pole(k), pole(j)) {
            (true, true) => {}
            (true, false) => {
                (0..n).for_each(|i| triangles.push([at(k, 0), at(j, i + 1), at(j, i)]))
            }
            (false, true) => {
                (0..n).for_each(|i| triangles.push([at(k, i), at(k, i + 1), at(j, 0)]))
            }
            (false, false) => (0..n).for_each(|i| {
                triangles.push([at(k, i), at(k, i + 1), at(j, i + 1)]);
                triangles.push([at(k, i), at(j, i + 1), at(j, i)]);
            }),
        }
    }
    Mesh {
        vertices,
        triangles,
    }
    .outward()
}

/// A torus (a jump ring) about `centre`, its hole along `axis` (a unit vector), ring
/// radius `major` to the wire's centre, wire radius `tube`. The wire's section polygon
/// has the circle's own area, so the ring weighs what it should.
pub fn torus(centre: DVec3, axis: DVec3, major: f64, tube: f64, tol: Tolerance) -> Mesh {
    let n = tol.arc_segments(major + tube, TAU).max(32).div_ceil(4) * 4;
    let m = tol.arc_segments(tube, TAU).max(8).div_ceil(4) * 4;
    let step = TAU / m as f64;
    let tube = tube * (step / step.sin()).sqrt();
    let e1 = axis.any_orthonormal_vector();
    let e2 = axis.cross(e1);
    let mut vertices = Vec::with_capacity(n * m);
    for i in 0..n {
        let a = TAU * (i as f64 + 0.25) / n as f64;
        let radial = a.cos() * e1 + a.sin() * e2;
        for j in 0..m {
            let b = TAU * (j as f64 + 0.25) / m as f64;
            vertices.push(centre + (major + tube * b.cos()) * radial + tube * b.sin() * axis);
        }
    }
    Mesh {
        vertices,
        triangles: super::closed_grid_triangles(n, m),
    }
    .outward()
}

impl Jhumka {
    /// The bell a jhumka takes when its design gives no profile: points [r, z] in mm from
    /// the top, on the axis, to the 8 mm rim.
    pub const DEFAULT_PROFILE: [[f64; 2]; 6] = [
        [0.0, 14.0],
        [2.5, 13.0],
        [4.0, 10.0],
        [5.5, 5.0],
        [7.5, 1.0],
        [8.0, 0.0],
    ];

    /// The outer profile at `t` (0 = the crown on the axis, 1 = the rim), (r, z) mm.
    pub fn outer(&self, t: f64) -> DVec2 {
        self.spline().at(t)
    }

    /// The outer profile prepared for many points ([`Jhumka::outer`] at each).
    fn spline(&self) -> Spline {
        Spline::through(&self.profile)
    }

    /// The profile's parameters at which the bell's section is sampled, crown (0) to rim
    /// (1), evenly and finely enough for the tolerance.
    fn samples(&self, tol: Tolerance) -> Vec<f64> {
        let length: f64 = self.profile.windows(2).map(|w| w[0].distance(w[1])).sum();
        let n = ((length / tol.max_edge_on_curvature(self.thickness_mm.max(0.5))).ceil() as usize)
            .clamp(64, 4000);
        (0..=n).map(|k| k as f64 / n as f64).collect()
    }

    /// The bell's two walls at the profile's parameters `ts` (increasing from 0): the outer
    /// profile's points, and the inner wall's (the outer offset inward by the wall) where
    /// it stands off the axis. None when the inner wall reaches the axis where it should
    /// not.
    fn walls(&self, ts: &[f64]) -> Option<Walls> {
        let spline = self.spline();
        let outer: Vec<DVec2> = ts.iter().map(|&t| spline.at(t)).collect();
        let inner: Vec<DVec2> = ts
            .iter()
            .map(|&t| spline.at(t) - self.thickness_mm * spline.outward(t))
            .collect();
        // The inner wall meets the axis: under a smooth crown where the outer does (its
        // normal there runs along the axis); under a cone's point lower down, where the
        // offset line crosses the axis (the part beyond is cut off).
        let (axis, from) = match inner.iter().position(|p| p.x > 1e-9) {
            Some(0 | 1) => (DVec2::new(0.0, inner[0].y), 1),
            Some(k) if self.profile.len() > 2 && pointed(&self.profile) => {
                let (a, b) = (inner[k - 1], inner[k]);
                let mut axis = a.lerp(b, a.x / (a.x - b.x));
                axis.x = 0.0;
                (axis, k)
            }
            _ => return None,
        };
        if inner[from..].iter().any(|p| p.x <= 0.0) {
            return None;
        }
        Some(Walls {
            outer,
            inner,
            from,
            axis,
        })
    }

    /// The bell's section: the outer profile down to the rim, the inner profile (the
    /// outer offset inward by the wall) back up to the axis. None when the wall folds
    /// over itself (a bend tighter than the wall).
    pub fn section(&self, tol: Tolerance) -> Option<Vec<DVec2>> {
        self.walls(&self.samples(tol))?.section()
    }

    /// The bell's two walls faceted for its relief built on its face
    /// ([`crate::solid::Faces`]): the rows of the sheet (from the rim up to where the
    /// sheet ends, the section's own samples with that end added), the crown above it
    /// revolved to the axis; `None` where the wall folds, or the inner wall meets the
    /// axis under the sheet.
    pub(crate) fn faces(&self, tol: Tolerance) -> Option<BellFaces> {
        let face = self.surface();
        let mut ts = self.samples(tol);
        let top = ts.partition_point(|&t| t < face.t0);
        if ts[top] != face.t0 {
            ts.insert(top, face.t0);
        }
        let walls = self.walls(&ts)?;
        let section = walls.section()?;
        if walls.from > top || walls.outer[0].x > 1e-9 {
            return None;
        }
        let r_max = section.iter().map(|p| p.x).fold(0.0, f64::max);
        let last = ts.len() - 1;
        let rows: Vec<usize> = (top..=last).rev().collect();
        let v = rows
            .iter()
            .map(|&k| match k {
                k if k == last => 0.0,
                k if k == top => 1.0,
                k => face.v_of(ts[k]),
            })
            .collect();
        let mut face_cap: Vec<DVec2> = walls.outer[..top].iter().rev().copied().collect();
        if let Some(pole) = face_cap.last_mut() {
            pole.x = 0.0;
        }
        let mut bore_cap: Vec<DVec2> = walls.inner[walls.from..top].iter().rev().copied().collect();
        bore_cap.push(walls.axis);
        Some(BellFaces {
            segments: tol.arc_segments(r_max, TAU).div_ceil(4) * 4,
            v,
            face: rows.iter().map(|&k| walls.outer[k]).collect(),
            bore: rows.iter().map(|&k| walls.inner[k]).collect(),
            face_cap,
            bore_cap,
        })
    }

    /// The exact (to the profile's own sampling) volume, π∮r² dz.
    pub fn volume_of(section: &[DVec2]) -> f64 {
        let n = section.len();
        (0..n)
            .map(|k| {
                let (a, b) = (section[k], section[(k + 1) % n]);
                PI * (b.y - a.y) * (a.x * a.x + a.x * b.x + b.x * b.x) / 3.0
            })
            .sum::<f64>()
            .abs()
    }

    /// The bell, revolved.
    pub fn bell_mesh(&self, tol: Tolerance) -> Option<Mesh> {
        let section = self.section(tol)?;
        let r_max = section.iter().map(|p| p.x).fold(0.0, f64::max);
        let n = tol.arc_segments(r_max, TAU).div_ceil(4) * 4;
        Some(revolve(&section, n))
    }

    /// The loop at the top, its hole along x, sunk a wire's width into the bell's crown.
    pub fn loop_mesh(&self, tol: Tolerance) -> Option<Mesh> {
        if self.loop_mm <= 0.0 {
            return None;
        }
        let top = self.outer(0.0).y;
        let tube = self.wire_mm / 2.0;
        let major = self.loop_mm / 2.0 + tube;
        Some(torus(
            DVec3::new(0.0, 0.0, top + major - tube),
            DVec3::X,
            major,
            tube,
            tol,
        ))
    }

    /// The bell's outside, from where it is a quarter of its widest out to the rim.
    pub fn surface(&self) -> BellFace {
        let r_max = self.profile.iter().map(|p| p.x).fold(0.0, f64::max);
        let spline = self.spline();
        let mut t0 = 0.0;
        while t0 < 0.5 && spline.at(t0).x < 0.25 * r_max {
            t0 += 1e-3;
        }
        // v by arc length up the profile from the rim: the profile's spline parameter
        // crowds near its control points (at the rim a sheet millimetre was a tenth of
        // one on the bell), so a motif sized at the middle would not fit at the rim.
        let span = 1.0 - t0;
        let arc = ArcMap::new(|x| {
            let t = 1.0 - x * span;
            let h = 1e-6;
            let (a, b) = ((t - h).max(0.0), (t + h).min(1.0));
            spline.at(b).distance(spline.at(a)) / (b - a) * span
        });
        let mut face = BellFace {
            bell: self.clone(),
            spline,
            t0,
            arc,
            min_radius: 0.0,
        };
        face.min_radius = face.tightest_bend();
        face
    }
}

/// The bell's walls sampled down its profile: the outer profile's points and, at the same
/// parameters, the inner wall's, of which those from `from` on stand off the axis and the
/// inner wall meets the axis at `axis` above them.
struct Walls {
    outer: Vec<DVec2>,
    inner: Vec<DVec2>,
    from: usize,
    axis: DVec2,
}

impl Walls {
    /// The closed section in (r, z): down the outer wall, up the inner to the axis; None
    /// where it crosses itself (the wall folds).
    fn section(&self) -> Option<Vec<DVec2>> {
        let mut section = self.outer.clone();
        section.extend(self.inner[self.from..].iter().rev());
        section.push(self.axis);
        let o = crate::geom::Outline {
            points: section.clone(),
        };
        o.is_simple().then_some(section)
    }
}

/// A bell's faces for its relief built on its face: the sheet's rows (rim first) on the
/// outer wall and, at the same parameters, the inner (a piercing runs along the normal,
/// from a point of the face to the inner wall's point at the same place of the sheet), and
/// the crown above the sheet as profile points to the axis.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BellFaces {
    segments: usize,
    /// The rows' fractions of the sheet's height, 0 (the rim) to 1.
    v: Vec<f64>,
    face: Vec<DVec2>,
    bore: Vec<DVec2>,
    face_cap: Vec<DVec2>,
    bore_cap: Vec<DVec2>,
}

/// `p` (r, z) turned by `u` turns round the axis.
fn turned(p: DVec2, u: f64) -> DVec3 {
    let (s, c) = (TAU * u).sin_cos();
    DVec3::new(p.x * c, p.x * s, p.y)
}

impl crate::solid::Faces for BellFaces {
    fn segments(&self) -> (usize, usize) {
        (self.segments, self.segments)
    }

    fn face_rows(&self, width: f64) -> Vec<f64> {
        self.v
            .iter()
            .map(|&v| if v == 1.0 { width } else { v * width })
            .collect()
    }

    fn bore_rows(&self, width: f64) -> Vec<f64> {
        self.face_rows(width)
    }

    fn face_corner(&self, u: f64, row: usize) -> DVec3 {
        turned(self.face[row], u)
    }

    fn bore_corner(&self, u: f64, row: usize) -> DVec3 {
        turned(self.bore[row], u)
    }

    fn crown(&self) -> Option<(&[DVec2], &[DVec2])> {
        Some((&self.face_cap, &self.bore_cap))
    }
}

/// The bell's outer face: S(u, v) = the outer profile at t(v) turned by 2πu, v the
/// arc fraction up the profile.
#[derive(Clone, Debug, PartialEq)]
pub struct BellFace {
    bell: Jhumka,
    /// The bell's outer profile, prepared.
    spline: Spline,
    t0: f64,
    arc: ArcMap,
    /// Its [`Surface::min_curvature_radius`], found once.
    min_radius: f64,
}

impl BellFace {
    fn t(&self, v: f64) -> f64 {
        // v runs from the rim (0) up to the crown (1), so "up" on a motif points up.
        1.0 - self.arc.at(v.clamp(0.0, 1.0)).0 * (1.0 - self.t0)
    }

    /// The tightest of the profile's bends and of the circles round the axis, mm (at
    /// least 0.5).
    fn tightest_bend(&self) -> f64 {
        let mut r = f64::INFINITY;
        let n = 200;
        for k in 1..n {
            let t = |j: usize| self.t(j as f64 / n as f64);
            let (a, b, c) = (
                self.spline.at(t(k - 1)),
                self.spline.at(t(k)),
                self.spline.at(t(k + 1)),
            );
            let cross = (b - a).perp_dot(c - b).abs();
            if cross > 1e-15 {
                r = r.min(a.distance(b) * b.distance(c) * a.distance(c) / (2.0 * cross));
            }
            r = r.min(b.x);
        }
        r.max(0.5)
    }

    /// The v at which the face reaches the profile's parameter `t` (t0 ..= 1).
    fn v_of(&self, t: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.t(mid) > t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

impl Surface for BellFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        let p = self.spline.at(self.t(uv.y));
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(p.x * c, p.x * s, p.y)
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let n = self.spline.outward(self.t(uv.y));
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(n.x * c, n.x * s, n.y)
    }

    fn axis_point(&self, uv: DVec2) -> Option<DVec3> {
        Some(DVec3::new(0.0, 0.0, self.point(uv).z))
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        // Central differences of the point; round the axis the profile's point is the
        // same either side (only the angle moves), up it the angle is (each found once).
        let h = 1e-6;
        let at = |p: DVec2, (s, c): (f64, f64)| DVec3::new(p.x * c, p.x * s, p.y);
        let p = self.spline.at(self.t(uv.y));
        let du =
            (at(p, (TAU * (uv.x + h)).sin_cos()) - at(p, (TAU * (uv.x - h)).sin_cos())) / (2.0 * h);
        let lo = (uv.y - h).max(0.0);
        let hi = (uv.y + h).min(1.0);
        let turn = (TAU * uv.x).sin_cos();
        let dv = (at(self.spline.at(self.t(hi)), turn) - at(self.spline.at(self.t(lo)), turn))
            / (hi - lo);
        (du, dv)
    }

    fn domain(&self) -> Domain {
        Domain {
            u: (0.0, 1.0),
            v: (0.0, 1.0),
            periodic_u: true,
            periodic_v: false,
        }
    }

    fn min_curvature_radius(&self) -> f64 {
        self.min_radius
    }
}

#[cfg(test)]
mod tests;
