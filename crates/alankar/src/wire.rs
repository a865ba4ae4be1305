//! Wire: a section swept along a centre line on the face — round, half-round, square, or
//! a rope of two or three strands twisted at a pitch — closed where its line closes, with
//! round ends where it stops. A wire cannot bend tighter than its own half-width, nor
//! pass closer to itself than its width: a closed outline is rounded to the wire
//! ([`Wire::drawn`]: its corners eased to a radius a little over the half-width, as a
//! goldsmith's wire takes them), an open line's ends that wind tighter (a spiral's eye)
//! are left out, and a line whose turns crowd each other is refused ([`Wire::fits`]).
//!
//! The rope is one body: at each station along the wire its section is the union of its
//! strands' circles, turned by the twist, so the strands' grooves wind at the pitch and
//! the sweep is a single closed surface, no boolean between strands.
//!
//! Uses `geom` (offsets) and `mesh`.

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::{DVec2, DVec3};

use crate::geom::Tolerance;
use crate::mesh::Mesh;

/// A wire's section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// A round wire, sunk a tenth of its diameter into the face.
    Round,
    /// A half-round wire, flat side down.
    HalfRound,
    /// A square wire, a side down.
    Square,
    /// Strands twisted together, as round as a round wire overall.
    Rope,
}

impl Section {
    /// The sections by the names a design gives them.
    pub const NAMES: [(&'static str, Section); 4] = [
        ("round", Section::Round),
        ("half-round", Section::HalfRound),
        ("square", Section::Square),
        ("rope", Section::Rope),
    ];

    /// Its name in a design.
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, s)| *s == self)
            .map_or("round", |(n, _)| n)
    }
}

/// A wire: its section, its size and its centre line.
#[derive(Clone, Debug, PartialEq)]
pub struct Wire {
    /// Its section.
    pub section: Section,
    /// Its width across (a round wire's diameter, a square's side), mm.
    pub diameter_mm: f64,
    /// A rope's strands (2 or 3).
    pub strands: usize,
    /// A rope's lay: the length along it in which each strand makes one whole turn, mm.
    pub pitch_mm: f64,
    /// Its centre line, mm: on the sheet itself when `along` (a curve layout's whole
    /// curve), otherwise about its own origin (a figure each copy places). Rounded to the
    /// wire where it was closed with corners, its too-tight ends left out.
    pub line: Vec<DVec2>,
    /// Where the line closes: the point after its last is its first moved by this (zero
    /// on a plate; one period round a band); `None` for a line with two ends.
    pub closes: Option<DVec2>,
    /// Whether `line` is on the sheet itself.
    pub along: bool,
}

/// Why a wire cannot follow its line.
#[derive(Clone, Debug, PartialEq)]
pub enum Misfit {
    /// Nothing is left of the line once its too-tight ends are left out.
    TooTight {
        /// The tightest bend's radius, mm.
        radius_mm: f64,
    },
    /// The line bends tighter than the wire can somewhere between its ends.
    Bend {
        /// Where, on the line.
        at: DVec2,
        /// The bend's radius, mm.
        radius_mm: f64,
    },
    /// Two parts of the line pass closer than the wire's width.
    Crowded {
        /// Where, on the line.
        at: DVec2,
        /// How close, mm.
        gap_mm: f64,
    },
}

impl Wire {
    /// Allowed diameters, mm: the finest filigree wire to a heavy rope.
    pub const DIAMETER_RANGE_MM: (f64, f64) = (0.2, 5.0);
    /// Allowed pitch, in diameters.
    pub const PITCH_RANGE: (f64, f64) = (1.0, 20.0);
    /// The pitch when none is given, in diameters.
    pub const DEFAULT_PITCH: f64 = 3.0;
    /// A bend's least radius, in half-widths.
    const EASE: f64 = 1.15;

    /// Its half-width, mm.
    pub fn radius_mm(&self) -> f64 {
        0.5 * self.diameter_mm
    }

    /// How deep it is sunk into the face, mm: a round wire or a rope a tenth of its
    /// diameter (a solder's fillet holds it), a flat-bottomed one by the overlap.
    pub fn sunk_mm(&self) -> f64 {
        match self.section {
            Section::Round | Section::Rope => (0.1 * self.diameter_mm).max(crate::geom::OVERLAP_MM),
            Section::HalfRound | Section::Square => crate::geom::OVERLAP_MM,
        }
    }

    /// How far it stands above the face, mm.
    pub fn height_mm(&self) -> f64 {
        match self.section {
            Section::Round | Section::Rope => self.diameter_mm - self.sunk_mm(),
            Section::HalfRound => self.radius_mm(),
            Section::Square => self.diameter_mm,
        }
    }

    /// Its name in messages: `rope 1.2 mm`, `half-round wire 0.8 mm`.
    pub fn name(&self) -> String {
        let d = crate::stone::shown(self.diameter_mm);
        match self.section {
            Section::Rope => format!("rope {d} mm"),
            s => format!("{} wire {d} mm", s.name()),
        }
    }

    /// The length of its centre line on the sheet, mm.
    pub fn length_mm(&self) -> f64 {
        let open: f64 = self.line.windows(2).map(|w| w[0].distance(w[1])).sum();
        match (self.closes, self.line.first(), self.line.last()) {
            (Some(shift), Some(a), Some(b)) => open + b.distance(*a + shift),
            _ => open,
        }
    }

    /// The area of its section above the face, mm² (what it adds to the metal per mm of
    /// its length on a flat face).
    pub fn area_above_mm2(&self) -> f64 {
        let section = self.section_at(0.0, 256);
        let clipped: Vec<DVec2> = section
            .iter()
            .map(|p| DVec2::new(p.x, p.y.max(0.0)))
            .collect();
        crate::geom::signed_area(&clipped).abs()
    }

    /// `line` (closed by `closes`) as a wire of this section follows it: a closed line
    /// with corners rounded to a little over the half-width (the largest part left, as
    /// a wire cannot go into a point narrower than itself), resampled; an open one
    /// resampled with its ends left out where they bend tighter than that. Then checked:
    /// why it cannot be, where.
    pub fn drawn(
        mut self,
        line: &[DVec2],
        closes: Option<DVec2>,
        tol: Tolerance,
    ) -> Result<Self, Misfit> {
        let ease = Self::EASE * self.radius_mm();
        let step = self.step_mm();
        // The eased corners' arcs fine beside the steps along them, so a bend reads true.
        let tol = Tolerance::new(0.25 * tol.mm()).unwrap_or(tol);
        let eased = match closes {
            Some(shift) if shift == DVec2::ZERO => {
                let ring = counter_clockwise(line);
                let closed = crate::geom::offset(&ring, ease, tol)
                    .into_iter()
                    .next()
                    .unwrap_or(ring);
                crate::geom::offset(&closed, -2.0 * ease, tol)
                    .into_iter()
                    .next()
                    .and_then(|r| crate::geom::offset(&r, ease, tol).into_iter().next())
                    .ok_or(Misfit::TooTight { radius_mm: 0.0 })?
            }
            _ => line.to_vec(),
        };
        let mut points = resample(&eased, closes, step);
        if closes.is_none() {
            points = trimmed(&points, ease)?;
        }
        self.line = points;
        self.closes = closes;
        self.fits()?;
        Ok(self)
    }

    /// Whether the wire can follow its line: no bend tighter than it (an open line's ends
    /// are trimmed by [`Wire::drawn`]), no two parts closer than its width.
    pub fn fits(&self) -> Result<(), Misfit> {
        // Past the half-width, so the inside of the bend never folds.
        let least = 1.02 * self.radius_mm();
        let n = self.line.len();
        let closed = self.closes.is_some();
        for i in 0..n {
            if let Some(r) = bend_at(&self.line, self.closes, i) {
                if r < least {
                    return Err(Misfit::Bend {
                        at: self.line[i],
                        radius_mm: r,
                    });
                }
            }
        }
        crowded(&self.line, closed, self.length_mm(), self.diameter_mm)
    }

    /// Whether the wire can follow its line drawn `scale` times its size, the wire as
    /// thick (a figure sized to its bubble).
    pub fn fits_at(&self, scale: f64) -> bool {
        let line = self.line.iter().map(|p| scale * *p).collect();
        let closes = self.closes.map(|s| scale * s);
        Wire {
            line,
            closes,
            ..self.clone()
        }
        .fits()
        .is_ok()
    }

    /// The steps along it, mm: fine enough for its bends and a rope's twist.
    fn step_mm(&self) -> f64 {
        let by_size = 0.4 * self.radius_mm();
        let by_twist = match self.section {
            Section::Rope => self.pitch_mm / (8.0 * self.strands as f64),
            _ => f64::INFINITY,
        };
        by_size.min(by_twist).max(0.01)
    }

    /// Points round its section, counter-clockwise in (across, up from the face), mm, a
    /// rope's turned by `twist` radians; always `around` of them (a multiple of 4), so
    /// stations join point for point.
    fn section_at(&self, twist: f64, around: usize) -> Vec<DVec2> {
        let (r, sunk) = (self.radius_mm(), self.sunk_mm());
        match self.section {
            Section::Round => (0..around)
                .map(|j| DVec2::new(0.0, r - sunk) + r * DVec2::from_angle(angle(j, around)))
                .collect(),
            Section::Rope => {
                let (offset, strand) = self.strand_geometry();
                let centre = DVec2::new(0.0, r - sunk);
                let strands: Vec<DVec2> = (0..self.strands)
                    .map(|k| {
                        offset * DVec2::from_angle(twist + TAU * k as f64 / self.strands as f64)
                    })
                    .collect();
                (0..around)
                    .map(|j| {
                        let u = DVec2::from_angle(angle(j, around));
                        let reach = strands
                            .iter()
                            .map(|o| {
                                let b = u.dot(*o);
                                b + (strand * strand - o.length_squared() + b * b)
                                    .max(0.0)
                                    .sqrt()
                            })
                            .fold(0.0, f64::max);
                        centre + reach * u
                    })
                    .collect()
            }
            Section::Square => {
                let (lo, hi) = (-sunk, self.diameter_mm);
                let corners = [
                    DVec2::new(r, lo),
                    DVec2::new(r, hi),
                    DVec2::new(-r, hi),
                    DVec2::new(-r, lo),
                ];
                on_polygon(&corners, around)
            }
            Section::HalfRound => {
                // The arc over the top, then the flat foot sunk by the overlap.
                let arc = around - 4;
                let mut points: Vec<DVec2> = (0..=arc)
                    .map(|j| r * DVec2::from_angle(std::f64::consts::PI * j as f64 / arc as f64))
                    .collect();
                points.extend([
                    DVec2::new(-r, -sunk),
                    DVec2::new(0.0, -sunk),
                    DVec2::new(r, -sunk),
                ]);
                points
            }
        }
    }

    /// A rope's strands: how far each one's middle is from the rope's, and its radius,
    /// mm (they overlap, so the rope is one body, and reach the rope's half-width).
    fn strand_geometry(&self) -> (f64, f64) {
        let d = self.diameter_mm;
        if self.strands >= 3 {
            (0.21 * d, 0.29 * d)
        } else {
            (0.2 * d, 0.3 * d)
        }
    }

    /// How many triangles its sweep makes at `tol`, about.
    pub fn triangles_estimate(&self, tol: Tolerance) -> usize {
        let stations = (self.length_mm() / self.step_mm()).ceil() as usize + 2;
        2 * stations * self.around(tol)
    }

    /// How many points round its section at `tol`.
    fn around(&self, tol: Tolerance) -> usize {
        let least = match self.section {
            Section::Rope => 48,
            _ => 16,
        };
        tol.arc_segments(self.radius_mm(), TAU)
            .max(least)
            .div_ceil(4)
            * 4
    }

    /// The closed, outward mesh of the wire swept along its line mapped onto the face by
    /// `on_face` (a sheet point to its point and outward normal on the face), faceted to
    /// `tol`.
    pub(crate) fn sweep(&self, on_face: &dyn Fn(DVec2) -> (DVec3, DVec3), tol: Tolerance) -> Mesh {
        self.sweep_stations(on_face, tol).0
    }

    /// [`Wire::sweep`], with the point of its line each vertex was made at (its index in
    /// the line).
    pub(crate) fn sweep_stations(
        &self,
        on_face: &dyn Fn(DVec2) -> (DVec3, DVec3),
        tol: Tolerance,
    ) -> (Mesh, Vec<u32>) {
        let around = self.around(tol);
        let closed = self.closes.is_some();
        let mut line = self.line.clone();
        if let Some(shift) = self.closes {
            line.push(line[0] + shift);
        }
        let at: Vec<(DVec3, DVec3)> = line.iter().map(|q| on_face(*q)).collect();
        // The rope's lay, adjusted so a closed rope's strands meet themselves.
        let length = self.length_mm();
        let pitch = match (closed, self.section) {
            (true, Section::Rope) => {
                let n = self.strands as f64;
                length * n / (length * n / self.pitch_mm).round().max(1.0)
            }
            _ => self.pitch_mm,
        };
        let stations = if closed { line.len() - 1 } else { line.len() };
        let mut mesh = Mesh {
            vertices: Vec::with_capacity(stations * around + 2),
            triangles: Vec::new(),
        };
        // Only a rope's section turns along it; any other is the same at every station.
        let fixed = (self.section != Section::Rope).then(|| self.section_at(0.0, around));
        let mut s = 0.0;
        let mut frames = Vec::with_capacity(stations);
        for i in 0..stations {
            if i > 0 {
                s += line[i].distance(line[i - 1]);
            }
            let (p, n) = at[i];
            let (before, after) = match (i, closed) {
                (0, true) => (at[stations - 1].0, at[1].0),
                (0, false) => (p, at[1].0),
                (i, _) if i + 1 == at.len() => (at[i - 1].0, p),
                (i, _) => (at[i - 1].0, at[i + 1].0),
            };
            let d = after - before;
            let t = (d - d.dot(n) * n).normalize_or(n.any_orthonormal_vector());
            let across = t.cross(n);
            let twist = TAU * s / pitch;
            let section = match &fixed {
                Some(f) => std::borrow::Cow::Borrowed(f),
                None => std::borrow::Cow::Owned(self.section_at(twist, around)),
            };
            for q in section.iter() {
                mesh.vertices.push(p + q.x * across + q.y * n);
            }
            frames.push((p, n, t, across, twist));
        }
        let ring = |k: usize| (k * around) as u32;
        for k in 0..stations - usize::from(!closed) {
            tube(&mut mesh, ring(k), ring((k + 1) % stations), around);
        }
        let mut station: Vec<u32> = (0..stations * around)
            .map(|k| (k / around) as u32)
            .collect();
        if !closed {
            let (first, last) = (frames[0], frames[stations - 1]);
            self.end(&mut mesh, first, -1.0, ring(0), around, tol);
            station.resize(mesh.vertices.len(), 0);
            self.end(&mut mesh, last, 1.0, ring(stations - 1), around, tol);
            station.resize(mesh.vertices.len(), stations as u32 - 1);
        }
        if mesh.volume() < 0.0 {
            for t in &mut mesh.triangles {
                t.swap(1, 2);
            }
        }
        (mesh, station)
    }

    /// A round end on the ring starting at `start` (its frame `frame`, the wire leaving
    /// it along `way` times its tangent): rings shrinking over a quarter circle of the
    /// half-width to a point.
    fn end(
        &self,
        mesh: &mut Mesh,
        (p, n, t, across, twist): (DVec3, DVec3, DVec3, DVec3, f64),
        way: f64,
        start: u32,
        around: usize,
        tol: Tolerance,
    ) {
        let r = self.radius_mm();
        let centre = DVec2::new(0.0, r - self.sunk_mm());
        let steps = tol.arc_segments(r, FRAC_PI_2).max(3);
        let section = self.section_at(twist, around);
        let mut prev = start;
        for k in 1..steps {
            let a = FRAC_PI_2 * k as f64 / steps as f64;
            let at = p + way * r * a.sin() * t;
            let next = mesh.vertices.len() as u32;
            for q in &section {
                let q = centre + a.cos() * (*q - centre);
                mesh.vertices.push(at + q.x * across + q.y * n);
            }
            let (a, b) = if way > 0.0 {
                (prev, next)
            } else {
                (next, prev)
            };
            tube(mesh, a, b, around);
            prev = next;
        }
        let pole = mesh.vertices.len() as u32;
        mesh.vertices.push(p + way * r * t + centre.y * n);
        for j in 0..around as u32 {
            let (a, b) = (prev + j, prev + (j + 1) % around as u32);
            mesh.triangles.push(if way > 0.0 {
                [a, b, pole]
            } else {
                [b, a, pole]
            });
        }
    }

    /// Its outline on the sheet about its own origin: a closed line's outside drawn out
    /// by the half-width (what must lie on the piece), or an open line's both sides and
    /// its round ends.
    pub fn footprint(&self) -> Vec<DVec2> {
        let r = self.radius_mm();
        let n = self.line.len();
        if n < 2 {
            return self.line.clone();
        }
        let normal = |i: usize| {
            let (a, b) = match self.closes {
                Some(shift) => (
                    if i == 0 {
                        self.line[n - 1] - shift
                    } else {
                        self.line[i - 1]
                    },
                    if i + 1 == n {
                        self.line[0] + shift
                    } else {
                        self.line[i + 1]
                    },
                ),
                None => (
                    self.line[i.saturating_sub(1)],
                    self.line[(i + 1).min(n - 1)],
                ),
            };
            (b - a).normalize_or_zero().perp()
        };
        let side = |sign: f64| -> Vec<DVec2> {
            (0..n)
                .map(|i| self.line[i] + sign * r * normal(i))
                .collect()
        };
        match self.closes {
            // A loop on the sheet: its outside (the wider of its two sides).
            Some(shift) if shift == DVec2::ZERO => {
                let (left, right) = (side(1.0), side(-1.0));
                let spread = |ring: &[DVec2]| {
                    let (lo, hi) = crate::geom::bounds(ring);
                    (hi - lo).length()
                };
                if spread(&left) >= spread(&right) {
                    left
                } else {
                    right
                }
            }
            // Round a band: the strip between its two sides.
            Some(_) => {
                let mut out = side(1.0);
                out.extend(side(-1.0).into_iter().rev());
                out
            }
            None => {
                let mut out = side(1.0);
                let cap = |at: DVec2, from: DVec2| {
                    (1..8).map(move |k| {
                        at + r * from
                            .rotate(DVec2::from_angle(-std::f64::consts::PI * k as f64 / 8.0))
                    })
                };
                out.extend(cap(self.line[n - 1], normal(n - 1)));
                out.extend(side(-1.0).into_iter().rev());
                out.extend(cap(self.line[0], -normal(0)));
                out
            }
        }
    }
}

/// The `j`th of `around` directions, from +x counter-clockwise.
fn angle(j: usize, around: usize) -> f64 {
    TAU * j as f64 / around as f64
}

/// `around` points round the polygon `corners` (closed), from its first corner: each
/// corner one of them, the rest spread evenly along its sides.
fn on_polygon(corners: &[DVec2], around: usize) -> Vec<DVec2> {
    let k = corners.len();
    let per = around / k;
    (0..k)
        .flat_map(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % k]);
            (0..per).map(move |s| a.lerp(b, s as f64 / per as f64))
        })
        .collect()
}

/// Quads between the rings of `around` vertices starting at `a` and at `b`.
fn tube(mesh: &mut Mesh, a: u32, b: u32, around: usize) {
    let m = around as u32;
    for j in 0..m {
        let (j1, j2) = (j, (j + 1) % m);
        mesh.triangles.push([a + j1, a + j2, b + j2]);
        mesh.triangles.push([a + j1, b + j2, b + j1]);
    }
}

/// `ring` counter-clockwise.
fn counter_clockwise(ring: &[DVec2]) -> Vec<DVec2> {
    if crate::geom::signed_area(ring) < 0.0 {
        ring.iter().rev().copied().collect()
    } else {
        ring.to_vec()
    }
}

/// `line` (closed by `closes`) at even steps of about `step` mm by length: a closed
/// line's points round to just before its first again, an open one's from end to end.
fn resample(line: &[DVec2], closes: Option<DVec2>, step: f64) -> Vec<DVec2> {
    let mut pts = line.to_vec();
    if let Some(shift) = closes {
        pts.push(line[0] + shift);
    }
    let mut lengths = vec![0.0];
    for w in pts.windows(2) {
        lengths.push(lengths.last().copied().unwrap_or(0.0) + w[0].distance(w[1]));
    }
    let total = lengths.last().copied().unwrap_or(0.0);
    let steps = ((total / step).ceil() as usize).max(if closes.is_some() { 3 } else { 1 });
    let count = if closes.is_some() { steps } else { steps + 1 };
    let mut out = Vec::with_capacity(count);
    let mut edge = 0;
    for k in 0..count {
        let s = total * k as f64 / steps as f64;
        while edge + 2 < lengths.len() && lengths[edge + 1] < s {
            edge += 1;
        }
        let (s0, s1) = (lengths[edge], lengths[edge + 1]);
        let f = if s1 > s0 {
            ((s - s0) / (s1 - s0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(pts[edge].lerp(pts[edge + 1], f));
    }
    out
}

/// The radius of the bend at point `i` of `line` (the circle through it and its two
/// neighbours); `None` at an open line's ends or where it runs straight.
fn bend_at(line: &[DVec2], closes: Option<DVec2>, i: usize) -> Option<f64> {
    let n = line.len();
    let (a, b, c) = match closes {
        Some(shift) => (
            if i == 0 {
                line[n - 1] - shift
            } else {
                line[i - 1]
            },
            line[i],
            if i + 1 == n {
                line[0] + shift
            } else {
                line[i + 1]
            },
        ),
        None if i == 0 || i + 1 >= n => return None,
        None => (line[i - 1], line[i], line[i + 1]),
    };
    let cross = (b - a).perp_dot(c - b).abs();
    (cross > 1e-15).then(|| a.distance(b) * b.distance(c) * a.distance(c) / (2.0 * cross))
}

/// An open `line` with its ends left out up to the last bend tighter than `least` mm
/// from each end; refused where one is left between.
fn trimmed(line: &[DVec2], least: f64) -> Result<Vec<DVec2>, Misfit> {
    let tight: Vec<usize> = (0..line.len())
        .filter(|&i| bend_at(line, None, i).is_some_and(|r| r < least))
        .collect();
    if tight.is_empty() {
        return Ok(line.to_vec());
    }
    // Tight bends near an end are its eye: the line starts past them; any between two
    // easy stretches is a kink the wire cannot take.
    let n = line.len();
    let near_start = |i: usize| i < n / 2;
    let from = tight
        .iter()
        .filter(|&&i| near_start(i))
        .max()
        .map_or(0, |i| i + 1);
    let to = tight
        .iter()
        .filter(|&&i| !near_start(i))
        .min()
        .map_or(n, |&i| i);
    if to <= from + 1 {
        let radius_mm = tight
            .iter()
            .filter_map(|&i| bend_at(line, None, i))
            .fold(f64::INFINITY, f64::min);
        return Err(Misfit::TooTight { radius_mm });
    }
    Ok(line[from..to].to_vec())
}

/// Whether two parts of `line` (`length` mm long, closed or not) pass within `width` of
/// each other, other than neighbours along it: where, how close.
fn crowded(line: &[DVec2], closed: bool, length: f64, width: f64) -> Result<(), Misfit> {
    let n = line.len();
    if n < 3 {
        return Ok(());
    }
    // How far apart along the line two points must be to count as different parts of it:
    // past the half turn a bend of the least radius takes.
    let apart = std::f64::consts::PI * width;
    let mut along = vec![0.0];
    for w in line.windows(2) {
        along.push(along.last().copied().unwrap_or(0.0) + w[0].distance(w[1]));
    }
    let cell = width.max(1e-6);
    let key = |p: DVec2| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
    let mut grid: crate::hash::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, p) in line.iter().enumerate() {
        grid.entry(key(*p)).or_default().push(i);
    }
    let limit = width + 0.01;
    for (i, p) in line.iter().enumerate() {
        let (cx, cy) = key(*p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &j in grid.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                    if j <= i {
                        continue;
                    }
                    let mut gap_along = along[j] - along[i];
                    if closed {
                        gap_along = gap_along.min(length - gap_along);
                    }
                    let gap = p.distance(line[j]);
                    if gap_along > apart && gap < limit {
                        return Err(Misfit::Crowded {
                            at: *p,
                            gap_mm: gap,
                        });
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
