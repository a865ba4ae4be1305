//! Shaped bands: a cross-section of two circular arcs (a gently domed bore and a domed
//! outer face) joined by flat edges, revolved about the axis (z) — the comfort-fit finger
//! ring, and the comfort, D-shape and round sections of a bangle. Motifs lie on the outer
//! face, a doubly curved surface of revolution.

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::surface::{Domain, Surface};

use super::{BORE_MARGIN_MM, FACET_PHASE};

/// How far outside the nominal bore a ring's bore flats stand, mm: the charts print a US 7
/// (17.3196 mm by the formula) as 17.32 mm, and a ring must not measure under its chart.
pub(super) const RING_BORE_MARGIN_MM: f64 = 5e-4;

/// The relative volume error a ring's faceting may add (0.1%, half the 0.2% a caster's
/// weight estimate allows); finer than the bangle's, which has no curved section.
pub(super) const RING_VOLUME_REL_TOL: f64 = 1e-3;

/// How far a ring's face corners may stand proud of the true face, mm, at any tolerance:
/// under half the depth a raised motif's foot is sunk into the face (the sheet's
/// overlap, 0.05 mm), so every foot stays in the band.
pub(super) const MAX_PROUD_MM: f64 = 0.02;

/// A comfort-fit ring band.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Ring {
    /// Nominal inner diameter (at the bore's narrowest, mid-width), mm.
    pub inner_diameter_mm: f64,
    /// Width along the finger, mm.
    pub width_mm: f64,
    /// Wall thickness at mid-width, mm.
    pub thickness_mm: f64,
    /// Wall thickness at the edges (the outer face's dome), mm; ≤ thickness.
    pub edge_mm: f64,
    /// How far the bore's edges stand off the finger (the comfort fit), mm.
    pub comfort_mm: f64,
    /// A raised top (none when its rise is 0).
    pub top: RaisedTop,
}

/// A ring's raised top: the outer face lifted radially by rise · cos²ᵖ(φ/2), φ the angle
/// round the axis from the top (+y), so the band swells smoothly to a crown at the top
/// and is untouched opposite it.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct RaisedTop {
    /// How far the crown stands above the band's face, mm.
    pub rise_mm: f64,
    /// The exponent p: larger is narrower.
    pub power: u32,
}

/// ∫₀^{2π} cos²ᵏ(φ/2) dφ = 2π · (1·3·…·(2k−1)) / (2·4·…·2k).
fn cos_power_integral(k: u32) -> f64 {
    (1..=k).fold(TAU, |acc, j| acc * (2 * j - 1) as f64 / (2 * j) as f64)
}

impl RaisedTop {
    /// Where the crown is: the angle round the axis from +x.
    pub const AT: f64 = PI / 2.0;

    /// The exponent whose swell is `width_mm` across at half its rise on a face of
    /// `radius` mm (the nearest whole one, at least 1).
    pub fn power_for_width(width_mm: f64, radius: f64) -> u32 {
        let half_angle = (width_mm / (2.0 * radius)).min(PI * 0.999);
        let c = (half_angle / 2.0).cos().powi(2);
        ((0.5f64.ln() / c.ln()).round() as u32).max(1)
    }

    /// The swell's width at half its rise on a face of `radius` mm.
    pub fn width_mm(&self, radius: f64) -> f64 {
        let c = 0.5f64.powf(1.0 / self.power.max(1) as f64);
        2.0 * radius * 2.0 * c.sqrt().acos()
    }

    /// The lift at angle `theta` round the axis, and its first two derivatives in theta.
    pub fn lift(&self, theta: f64) -> (f64, f64, f64) {
        if self.rise_mm <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let phi = theta - Self::AT;
        let (p, a) = (self.power as f64, self.rise_mm);
        let c = 0.5 * (1.0 + phi.cos());
        let (dc, ddc) = (-0.5 * phi.sin(), -0.5 * phi.cos());
        let b = a * c.powf(p);
        let db = a * p * c.powf(p - 1.0) * dc;
        let bend = if self.power > 1 {
            (p - 1.0) * c.powf(p - 2.0) * dc * dc
        } else {
            0.0
        };
        let ddb = a * p * (bend + c.powf(p - 1.0) * ddc);
        (b, db, ddb)
    }

    /// ∫ lift dθ round the ring, and ∫ lift² dθ.
    fn integrals(&self) -> (f64, f64) {
        if self.rise_mm <= 0.0 {
            return (0.0, 0.0);
        }
        let a = self.rise_mm;
        (
            a * cos_power_integral(self.power),
            a * a * cos_power_integral(2 * self.power),
        )
    }
}

/// A circular arc in the (r, z) half-plane: centre, radius, angles from φ0 to φ1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileArc {
    /// Centre (r, z), mm.
    pub centre: DVec2,
    /// Radius, mm.
    pub radius: f64,
    /// Start angle, radians.
    pub from: f64,
    /// End angle, radians.
    pub to: f64,
}

impl ProfileArc {
    /// The arc through `a` and `b` bulging to `apex` (its middle point), as three points
    /// symmetric about the line z = (a.z + b.z)/2; a straight line when it does not bulge.
    fn through(a: DVec2, apex: DVec2, b: DVec2) -> Option<Self> {
        let half = 0.5 * (b.y - a.y);
        let sag = apex.x - a.x;
        if sag.abs() < 1e-12 {
            return None;
        }
        let radius = (half * half + sag * sag) / (2.0 * sag.abs());
        let centre = DVec2::new(apex.x - sag.signum() * radius, 0.5 * (a.y + b.y));
        let from = (a - centre).to_angle();
        // Through the apex, which lies midway (the arc is symmetric about its height).
        let to_apex = ((apex - centre).to_angle() - from + PI).rem_euclid(TAU) - PI;
        let sweep = 2.0 * to_apex;
        Some(Self {
            centre,
            radius,
            from,
            to: from + sweep,
        })
    }

    /// The point at fraction `s`.
    pub fn point(&self, s: f64) -> DVec2 {
        self.centre + self.radius * DVec2::from_angle(self.from + (self.to - self.from) * s)
    }

    /// π∫r² dz along the arc (its share of the revolved volume, by Green and Pappus).
    fn volume_term(&self) -> f64 {
        let (a, rho) = (self.centre.x, self.radius);
        let f = |p: f64| {
            rho * (a * a * p.sin()
                + a * rho * (p + p.sin() * p.cos())
                + rho * rho * (p.sin() - p.sin().powi(3) / 3.0))
        };
        PI * (f(self.to) - f(self.from))
    }
}

/// π∫r² dz along a polyline in (r, z).
fn polyline_volume(points: &[DVec2]) -> f64 {
    points.windows(2).map(|w| line_volume(w[0], w[1])).sum()
}

fn line_volume(a: DVec2, b: DVec2) -> f64 {
    PI * (b.y - a.y) * (a.x * a.x + a.x * b.x + b.x * b.x) / 3.0
}

impl Ring {
    /// Nominal inner radius, mm.
    pub fn inner_radius(&self) -> f64 {
        self.inner_diameter_mm / 2.0
    }

    fn corners(&self) -> [DVec2; 6] {
        let (r, w) = (self.inner_radius(), self.width_mm);
        let c = self.comfort_mm;
        [
            DVec2::new(r + c, 0.0),
            DVec2::new(r, w / 2.0),
            DVec2::new(r + c, w),
            DVec2::new(r + self.edge_mm, w),
            DVec2::new(r + self.thickness_mm, w / 2.0),
            DVec2::new(r + self.edge_mm, 0.0),
        ]
    }

    /// The bore's arc (bottom edge to top edge), or None for a straight bore.
    pub fn bore_arc(&self) -> Option<ProfileArc> {
        let [a, m, b, ..] = self.corners();
        ProfileArc::through(a, m, b)
    }

    /// The outer face's arc, from the bottom edge (z = 0) to the top (z = width).
    pub fn outer_arc(&self) -> Option<ProfileArc> {
        let [.., top, apex, bottom] = self.corners();
        ProfileArc::through(bottom, apex, top)
    }

    /// The exact volume of the plain band, mm³: π∮r² dz round the cross-section.
    pub fn exact_volume(&self) -> f64 {
        let [i0, im, i1, o1, om, o0] = self.corners();
        let bore = self
            .bore_arc()
            .map_or(line_volume(i0, i1), |a| a.volume_term());
        let outer = self
            .outer_arc()
            .map_or(line_volume(o0, o1), |a| a.volume_term());
        let _ = (im, om);
        // The cross-section runs up the bore, out along the top, down the outer face and
        // back along the bottom: clockwise in (r, z), so the integral is negative.
        let plain = -(bore + line_volume(i1, o1) - outer + line_volume(o0, i0));
        plain + self.exact_volume_of_crown()
    }

    /// ∫ R dz along the outer face from z = 0 to the width: the edge's radius times the
    /// width, plus the dome's circular segment.
    fn outer_z_integral(&self) -> f64 {
        let (r, w) = (self.inner_radius(), self.width_mm);
        let base = (r + self.edge_mm) * w;
        match self.outer_arc() {
            Some(a) => {
                let (rho, sag) = (a.radius, self.thickness_mm - self.edge_mm);
                base + rho * rho * ((rho - sag) / rho).clamp(-1.0, 1.0).acos()
                    - (rho - sag) * (2.0 * rho * sag - sag * sag).max(0.0).sqrt()
            }
            None => (r + self.thickness_mm) * w,
        }
    }

    /// The outer face, on which motifs lie.
    pub fn surface(&self) -> RingFace {
        RingFace {
            arc: self.outer_arc(),
            bottom: self.corners()[5],
            top: self.corners()[3],
            crown: self.top,
        }
    }

    /// Facets round the ring: the outer face inscribed within `tol`, a multiple of 4.
    pub fn segments(&self, tol: Tolerance) -> usize {
        // The bore's facets (as many as the face's) within the tolerance of their circle.
        let r = self.inner_radius() + BORE_MARGIN_MM.max(RING_BORE_MARGIN_MM);
        let bore = (TAU / (2.0 * (r / (r + tol.mm())).acos())).ceil() as usize;
        self.face_segments(tol).max(bore.div_ceil(4) * 4)
    }

    /// The cross-section as a polygon, each arc faceted within `tol`: (points, how many
    /// of them are the bore's). Interior points sit at an irrational phase along each arc
    /// so no motif centred on the band (at mid-width) meets a facet row exactly; the
    /// bore's narrowest chord then lies a hair outside its arc, never inside.
    fn section(&self, tol: Tolerance) -> (Vec<DVec2>, usize) {
        let [i0, im, i1, o1, _, o0] = self.corners();
        let along = |a: ProfileArc, out: &mut Vec<DVec2>, reverse: bool| {
            let mut s = arc_fractions(tol, a);
            if reverse {
                s.reverse();
            }
            out.extend(s.into_iter().map(|t| a.point(t)));
        };
        let mut pts = Vec::new();
        match self.bore_arc() {
            Some(a) => along(a, &mut pts, false),
            None => pts.extend([i0, im, i1]),
        }
        let bore = pts.len();
        let mut outer = Vec::new();
        match self.outer_arc() {
            Some(a) => along(a, &mut outer, true),
            None => outer.extend([o1, o0]),
        }
        // A round section has no flat edges: its arcs meet, so drop the repeated corners.
        for p in outer {
            if pts.last().is_none_or(|q| q.distance(p) > 1e-9) {
                pts.push(p);
            }
        }
        if pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) <= 1e-9 {
            pts.pop();
        }
        (pts, bore)
    }

    /// The plain band's triangle count at `tol`.
    pub fn base_mesh_triangles(&self, tol: Tolerance) -> usize {
        match self.faces(tol) {
            Some(faces) => faces.plain_triangles(),
            None => self.base_mesh(tol).triangles.len(),
        }
    }

    /// The plain band: the cross-section revolved, the bore's facets tangent to a circle
    /// a hair larger than nominal at every height (so the bore is never undersized).
    pub fn base_mesh(&self, tol: Tolerance) -> Mesh {
        self.faces(tol)
            .and_then(|faces| faces.plain())
            .unwrap_or_else(|| self.faceted(tol).1)
    }

    /// The faceting of the plain band at `tol`, and the band so faceted: finer than the
    /// tolerance until the volume (the weight) is within RING_VOLUME_REL_TOL of the exact
    /// band too, since a ring's doubly curved faces lose volume linearly in the chordal
    /// tolerance.
    fn faceted(&self, tol: Tolerance) -> (Tolerance, Mesh) {
        let exact = self.exact_volume();
        let mut fine = tol;
        for _ in 0..8 {
            let m = self.mesh_at(fine);
            if ((m.volume() - exact) / exact).abs() <= RING_VOLUME_REL_TOL {
                return (fine, m);
            }
            fine = Tolerance::new(fine.mm() / 2.0).unwrap_or(fine);
        }
        (fine, self.mesh_at(fine))
    }

    /// The band's two faces faceted within `tol` for the plain band and a relief built on
    /// its face (`solid::band_relief`), the volume kept true in few facets: the
    /// bore's corners lie on its arc and circumscribe it round the axis (it is never
    /// undersized), and the face's corners stand proud of it by what keeps the weight, so
    /// the plain band's volume is the exact one to rounding. A round section's faces
    /// meet with no flat edge between them: there the bore has as many facets as the
    /// face and its edge rows are the face's own corners ([`Ring::is_round`]). `None`
    /// where the weight cannot be kept within the tolerance, or for a section nearly
    /// round (its edges under a µm wide) or round with a raised top.
    pub fn faces(&self, tol: Tolerance) -> Option<RingFaces> {
        let flat_edge = self.edge_mm - self.comfort_mm;
        if (flat_edge < 1e-3 && !self.is_round()) || (self.is_round() && self.top.rise_mm > 0.0) {
            return None;
        }
        // The coarsest faceting whose proud corners stay within the tolerance: finer rows
        // and more facets round the bore leave less for the face's corners to make up.
        (0..5).find_map(|level| {
            let fine = Tolerance::new(tol.mm() / f64::from(1u32 << level))?;
            (1..=4).find_map(|m| self.faces_at(fine, m, tol))
        })
    }

    /// Whether the section is round: its face and bore meet at its edges, with no flat
    /// between.
    pub fn is_round(&self) -> bool {
        self.edge_mm == self.comfort_mm
    }

    /// The faces faceted within `fine`, the bore with at least `m` facets for each of the
    /// face's; `None` where a corner would stand prouder than `tol`.
    fn faces_at(&self, fine: Tolerance, m: usize, tol: Tolerance) -> Option<RingFaces> {
        let (within, proud_limit) = (tol.mm(), tol.mm().min(MAX_PROUD_MM));
        let tol = fine;
        let face = self.surface();
        let n = self.face_segments(tol);
        let r = self.inner_radius();
        // Round the axis: the face's n-gon of corners k·R has the area of the circle R;
        // the bore's nb-gon, its facets tangent to a circle a hair outside the bore, the
        // fewest facets within the tolerance.
        let k = 1.0 / super::ngon_area_ratio(n).sqrt();
        let mut nb = m * n;
        while (r + RING_BORE_MARGIN_MM) * (1.0 / (PI / nb as f64).cos() - 1.0) > tol.mm()
            && nb < 1 << 16
        {
            nb += n;
        }
        // A round section's bore shares the face's edge corners: one facet each.
        let round = self.is_round();
        if round && nb != n {
            return None;
        }
        let bore = self.bore_corners(tol, nb, k);
        // The volume the bore so faceted takes out: its polygon revolved, times the area of
        // its nb-gon of corners over their circle's.
        let ratio = super::ngon_area_ratio(nb);
        let bore_volume = ratio * polyline_volume(&bore);
        let exact = self.exact_volume();
        // The face's corners pushed out by s (from the arc's centre, or from the axis for a
        // straight face), its edge corners kept on a domed face's edges.
        let arc = self.outer_arc();
        let face_v = arc.map_or(vec![0.0, 1.0], |a| arc_fractions(tol, a));
        // (A bore row is found by its height on the face, which must rise across it.)
        let z = |v: f64| face.at(v).0.y;
        if face_v.windows(2).any(|w| z(w[0]) >= z(w[1])) {
            return None;
        }
        let [.., top, _, bottom] = self.corners();
        let last = face_v.len() - 1;
        let pushed = |s: f64| -> Vec<DVec2> {
            let corner = |(j, &f): (usize, &f64)| match arc {
                Some(a) if j != 0 && j != last => a.centre + s * (a.point(f) - a.centre),
                Some(a) => a.point(f),
                None => DVec2::new(s, 1.0) * bottom.lerp(top, f),
            };
            face_v.iter().enumerate().map(corner).collect()
        };
        // The push that makes the plain band's volume the exact one (the crown's share is
        // the exact band's, carried by the same corners).
        let plain = exact - self.exact_volume_of_crown();
        let (mut lo, mut hi) = (0.9, 1.1);
        for _ in 0..80 {
            let s = 0.5 * (lo + hi);
            if polyline_volume(&pushed(s)) - bore_volume < plain {
                lo = s;
            } else {
                hi = s;
            }
        }
        let s = 0.5 * (lo + hi);
        // Proud corners and sunk chords stay within the tolerance.
        let outer = r + self.thickness_mm;
        let (reach, sag) = match arc {
            Some(a) => {
                let step = (a.to - a.from).abs() / (face_v.len() - 2) as f64;
                (a.radius, a.radius * (1.0 - s * (0.5 * step).cos()))
            }
            None => (outer, 0.0),
        };
        let proud = (s - 1.0) * reach + (k - 1.0) * outer;
        if proud > proud_limit || sag > within {
            return None;
        }
        let rows = pushed(s);
        // Each bore row at the fraction of the face where the face stands at its height.
        let last = bore.len() - 1;
        let bore_v = bore
            .iter()
            .enumerate()
            .map(|(j, p)| match j {
                0 => 0.0,
                _ if j == last => 1.0,
                _ => face.fraction_at_height(p.y),
            })
            .collect();
        let faces = RingFaces {
            round,
            segments: n,
            bore_segments: nb,
            face,
            face_v,
            rows,
            scale: k,
            bore_v,
            bore,
        };
        // Plain, the band so faceted has the exact volume by construction; a raised top's
        // corners carry its swell only nearly, so there the band is built and weighed.
        if self.top.rise_mm <= 0.0 {
            return Some(faces);
        }
        let volume = faces.plain()?.volume();
        (((volume - exact) / exact).abs() <= RING_VOLUME_REL_TOL).then_some(faces)
    }

    /// The bore's corners in (r, z) faceted within `tol` along its arc, `nb` round it:
    /// circumscribing it, a hair outside it; a round section's two edge corners the
    /// face's own, as its rows make them (on its arc, scaled by `k` round the axis).
    fn bore_corners(&self, tol: Tolerance, nb: usize, k: f64) -> Vec<DVec2> {
        let circumscribed = 1.0 / (PI / nb as f64).cos();
        let bore: Vec<DVec2> = match self.bore_arc() {
            Some(a) => arc_fractions(tol, a)
                .into_iter()
                .map(|s| a.point(s))
                .collect(),
            None => self.corners()[..3].to_vec(),
        };
        let last = bore.len() - 1;
        let outer_arc = self.outer_arc();
        bore.iter()
            .enumerate()
            .map(|(j, p)| match outer_arc {
                Some(a) if self.is_round() && (j == 0 || j == last) => {
                    let q = a.point(if j == 0 { 0.0 } else { 1.0 });
                    DVec2::new(k * q.x, q.y)
                }
                _ => DVec2::new((p.x + RING_BORE_MARGIN_MM) * circumscribed, p.y),
            })
            .collect()
    }

    /// Facets round the face: the outer face within `tol`, and the raised top's swell
    /// (it bends the face round the axis by |R + b − b''| per radian²), a multiple of 4.
    fn face_segments(&self, tol: Tolerance) -> usize {
        let outer = self.inner_radius() + self.thickness_mm;
        let around = tol.arc_segments(outer, TAU);
        let crown = (0..720)
            .map(|k| {
                let (b, _, ddb) = self.top.lift(TAU * k as f64 / 720.0);
                (outer + b - ddb).abs()
            })
            .fold(0.0, f64::max);
        let swell = (TAU / (8.0 * tol.mm() / crown).sqrt()).ceil() as usize;
        around.max(swell).div_ceil(4) * 4
    }

    /// The raised top's share of the exact volume, mm³: it moves the outer face out by
    /// b(θ), so each section gains ∫(R + b)²/2 − R²/2 dz = b·∫R dz + b²·w/2, integrated
    /// round the ring.
    fn exact_volume_of_crown(&self) -> f64 {
        let (ib, ib2) = self.top.integrals();
        ib * self.outer_z_integral() + ib2 * self.width_mm / 2.0
    }

    fn mesh_at(&self, tol: Tolerance) -> Mesh {
        let n = self.segments(tol);
        let margin = RING_BORE_MARGIN_MM;
        let (section, bore) = self.section(tol);
        let m = section.len();
        let mut vertices = Vec::with_capacity(n * m);
        for i in 0..n {
            for (k, p) in section.iter().enumerate() {
                let phase = if k < bore { 0.5 } else { 0.0 };
                let theta = TAU * (i as f64 + phase + FACET_PHASE) / n as f64;
                let r = if k < bore {
                    (p.x + margin) / (PI / n as f64).cos()
                } else {
                    p.x + self.top.lift(theta).0
                };
                let (s, c) = theta.sin_cos();
                vertices.push(DVec3::new(r * c, r * s, p.y));
            }
        }
        Mesh {
            vertices,
            triangles: super::closed_grid_triangles(n, m),
        }
        .outward()
    }
}

/// The fractions along `arc` at which the section is faceted within `tol`: its two ends,
/// and between them points at an irrational phase.
fn arc_fractions(tol: Tolerance, arc: ProfileArc) -> Vec<f64> {
    let n = tol.arc_segments(arc.radius, arc.to - arc.from).max(2);
    std::iter::once(0.0)
        .chain((0..n).map(|k| (k as f64 + FACET_PHASE) / n as f64))
        .chain(std::iter::once(1.0))
        .collect()
}

/// A ring's faces faceted ([`Ring::faces`]): the face's rows at fractions of the face,
/// their corners pushed proud and scaled round the axis; the bore's rows at the fractions
/// of the face level with them, its corners circumscribing it.
#[derive(Clone, Debug)]
pub struct RingFaces {
    /// A round section: the bore's edge rows are the face's.
    round: bool,
    segments: usize,
    bore_segments: usize,
    face: RingFace,
    face_v: Vec<f64>,
    /// The face's corners in (r, z), before the crown and the scale round the axis.
    rows: Vec<DVec2>,
    scale: f64,
    bore_v: Vec<f64>,
    /// The bore's corners in (r, z), r circumscribed.
    bore: Vec<DVec2>,
}

impl RingFaces {
    /// The plain band so faceted.
    pub fn plain(&self) -> Option<Mesh> {
        let chart = crate::surface::SheetChart::of(&self.face);
        crate::solid::band_relief(self, &self.face, chart, &[])
    }

    /// The triangles [`RingFaces::plain`] makes, counted without making them (a design's
    /// work estimate): two to each facet of the face and of the bore, and each edge a zip
    /// of the face's row round the band with the bore's.
    pub fn plain_triangles(&self) -> usize {
        let n = self.segments.max(3);
        let nb = n * (self.bore_segments.max(n) / n).max(1);
        let edges = if self.round { 0 } else { 2 * (n + nb) };
        2 * n * (self.face_v.len() - 1) + 2 * nb * (self.bore_v.len() - 1) + edges
    }
}

impl crate::solid::Faces for RingFaces {
    fn segments(&self) -> (usize, usize) {
        (self.segments, self.bore_segments)
    }

    fn face_rows(&self, width: f64) -> Vec<f64> {
        rows_across(&self.face_v, width)
    }

    fn bore_rows(&self, width: f64) -> Vec<f64> {
        rows_across(&self.bore_v, width)
    }

    fn face_corner(&self, u: f64, row: usize) -> DVec3 {
        let p = self.rows[row];
        let r = self.scale * (p.x + self.face.crown.lift(TAU * u).0);
        let (s, c) = (TAU * u).sin_cos();
        DVec3::new(r * c, r * s, p.y)
    }

    fn bore_corner(&self, u: f64, row: usize) -> DVec3 {
        let p = self.bore[row];
        let (s, c) = (TAU * u).sin_cos();
        DVec3::new(p.x * c, p.x * s, p.y)
    }

    fn edges_meet(&self) -> bool {
        self.round
    }
    /// A ring is pierced from a point on its axis level with the piercing's middle (as
    /// the booleans cut it, [`Surface::through_apex`]): the cut from the face's point
    /// (r, z) runs to (0, z_mid) and meets the bore where r is the bore's radius.
    fn through_height(&self, y: f64, mid: f64, width: f64) -> f64 {
        let (p, _, _) = self.face.at(y / width);
        let z_mid = self.face.at(mid / width).0.y;
        let height = |r: f64| z_mid + (p.y - z_mid) * r / p.x;
        let mut r = self.bore_radius(p.y);
        for _ in 0..8 {
            r = self.bore_radius(height(r));
        }
        self.face.fraction_at_height(height(r)) * width
    }
}

impl RingFaces {
    /// The bore's radius at height `z`, between its corners.
    fn bore_radius(&self, z: f64) -> f64 {
        let b = &self.bore;
        let k = b.partition_point(|p| p.y <= z).clamp(1, b.len() - 1);
        let (p, q) = (b[k - 1], b[k]);
        p.x + (q.x - p.x) * ((z - p.y) / (q.y - p.y)).clamp(0.0, 1.0)
    }
}

/// Fractions across a sheet `width` mm wide as sheet heights, the last exactly `width`.
fn rows_across(fractions: &[f64], width: f64) -> Vec<f64> {
    let last = fractions.len() - 1;
    fractions
        .iter()
        .enumerate()
        .map(|(k, &v)| if k == last { width } else { v * width })
        .collect()
}

/// The ring's outer face: the outer arc revolved. u round the axis (periodic), v from
/// the bottom edge to the top along the arc; both orthogonal, |S_v| constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingFace {
    arc: Option<ProfileArc>,
    bottom: DVec2,
    top: DVec2,
    crown: RaisedTop,
}

impl RingFace {
    /// The fraction v across the face at which it stands at height `z`.
    fn fraction_at_height(&self, z: f64) -> f64 {
        match self.arc {
            Some(a) => {
                let phi = ((z - a.centre.y) / a.radius).clamp(-1.0, 1.0).asin();
                ((phi - a.from) / (a.to - a.from)).clamp(0.0, 1.0)
            }
            None => ((z - self.bottom.y) / (self.top.y - self.bottom.y)).clamp(0.0, 1.0),
        }
    }

    fn at(&self, v: f64) -> (DVec2, DVec2, f64) {
        // (point (r, z), unit outward normal in (r, z), |d/dv|)
        match self.arc {
            Some(a) => {
                let phi = a.from + (a.to - a.from) * v;
                let dir = DVec2::from_angle(phi);
                (
                    a.centre + a.radius * dir,
                    dir,
                    a.radius * (a.to - a.from).abs(),
                )
            }
            None => (
                self.bottom.lerp(self.top, v),
                DVec2::X,
                self.bottom.distance(self.top),
            ),
        }
    }
}

impl Surface for RingFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        let (p, _, _) = self.at(uv.y);
        let r = p.x + self.crown.lift(TAU * uv.x).0;
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(r * c, r * s, p.y)
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let (_, n, _) = self.at(uv.y);
        let (s, c) = (TAU * uv.x).sin_cos();
        let plain = DVec3::new(n.x * c, n.x * s, n.y);
        if self.crown.rise_mm <= 0.0 {
            return plain;
        }
        let (su, sv) = self.partials(uv);
        let m = su.cross(sv).normalize_or_zero();
        if m.dot(plain) < 0.0 {
            -m
        } else {
            m
        }
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let (p, n, speed) = self.at(uv.y);
        let (b, db, _) = self.crown.lift(TAU * uv.x);
        let (s, c) = (TAU * uv.x).sin_cos();
        // Along v the point moves along the arc's tangent, a quarter turn from the normal
        // (towards increasing z: the arc runs bottom to top).
        let t = DVec2::new(-n.y, n.x)
            * if self.arc.is_some_and(|a| a.to < a.from) {
                -1.0
            } else {
                1.0
            };
        let t = if t.y < 0.0 { -t } else { t };
        let r = p.x + b;
        (
            TAU * DVec3::new(db * c - r * s, db * s + r * c, 0.0),
            speed * DVec3::new(t.x * c, t.x * s, t.y),
        )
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
        let r = self.bottom.x.min(self.top.x);
        // Round the axis the raised top bends the face to (R² + R'²)^{3/2} / |R² + 2R'² − RR''|.
        let crown = (0..720)
            .map(|k| {
                let (b, db, ddb) = self.crown.lift(TAU * k as f64 / 720.0);
                let rr = r + b;
                (rr * rr + db * db).powf(1.5)
                    / (rr * rr + 2.0 * db * db - rr * ddb).abs().max(1e-12)
            })
            .fold(f64::INFINITY, f64::min);
        self.arc.map_or(r, |a| a.radius.min(r)).min(crown)
    }

    fn through_point(&self, uv: DVec2, h: f64) -> DVec3 {
        let (s, c) = (TAU * uv.x).sin_cos();
        self.point(uv) + h * DVec3::new(c, s, 0.0)
    }

    fn through_apex(&self, uv: DVec2) -> Option<DVec3> {
        self.axis_point(uv)
    }

    fn axis_point(&self, uv: DVec2) -> Option<DVec3> {
        Some(DVec3::new(0.0, 0.0, self.point(uv).z))
    }
}

#[cfg(test)]
mod tests;
