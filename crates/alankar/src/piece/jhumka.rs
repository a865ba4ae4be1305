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

/// The profile curve: Catmull–Rom through `points`, t over 0..=1. A first point on the
/// axis leads in from the mirror of the second, so the curve crosses the axis square (a
/// smooth crown, not a cone's point).
fn spline(points: &[DVec2], t: f64) -> DVec2 {
    let before = (points.len() > 1 && points[0].x.abs() < 1e-12)
        .then(|| DVec2::new(-points[1].x, points[1].y));
    crate::pattern::catmull_rom(points, before, t)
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
        spline(&self.profile, t)
    }

    /// The outward unit normal of the outer profile at `t`, in (r, z).
    fn outward(&self, t: f64) -> DVec2 {
        let h = 1e-6;
        let d = self.outer((t + h).min(1.0)) - self.outer((t - h).max(0.0));
        DVec2::new(-d.y, d.x).normalize_or_zero()
    }

    /// The bell's section: the outer profile down to the rim, the inner profile (the
    /// outer offset inward by the wall) back up to the axis. None when the wall folds
    /// over itself (a bend tighter than the wall).
    pub fn section(&self, tol: Tolerance) -> Option<Vec<DVec2>> {
        let length: f64 = self.profile.windows(2).map(|w| w[0].distance(w[1])).sum();
        let n = ((length / tol.max_edge_on_curvature(self.thickness_mm.max(0.5))).ceil() as usize)
            .clamp(64, 4000);
        let outer: Vec<DVec2> = (0..=n).map(|k| self.outer(k as f64 / n as f64)).collect();
        let mut inner: Vec<DVec2> = (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                self.outer(t) - self.thickness_mm * self.outward(t)
            })
            .collect();
        inner[0].x = 0.0;
        if inner.iter().skip(1).any(|p| p.x <= 0.0) {
            return None;
        }
        let mut section = outer;
        section.extend(inner.into_iter().rev());
        let o = crate::geom::Outline {
            points: section.clone(),
        };
        o.is_simple().then_some(section)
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
        let mut t0 = 0.0;
        while t0 < 0.5 && self.outer(t0).x < 0.25 * r_max {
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
            self.outer(b).distance(self.outer(a)) / (b - a) * span
        });
        BellFace {
            bell: self.clone(),
            t0,
            arc,
        }
    }
}

/// The bell's outer face: S(u, v) = the outer profile at t(v) turned by 2πu, v the
/// arc fraction up the profile.
#[derive(Clone, Debug, PartialEq)]
pub struct BellFace {
    bell: Jhumka,
    t0: f64,
    arc: ArcMap,
}

impl BellFace {
    fn t(&self, v: f64) -> f64 {
        // v runs from the rim (0) up to the crown (1), so "up" on a motif points up.
        1.0 - self.arc.at(v.clamp(0.0, 1.0)).0 * (1.0 - self.t0)
    }
}

impl Surface for BellFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        let p = self.bell.outer(self.t(uv.y));
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(p.x * c, p.x * s, p.y)
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let n = self.bell.outward(self.t(uv.y));
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(n.x * c, n.x * s, n.y)
    }

    fn axis_point(&self, uv: DVec2) -> Option<DVec3> {
        Some(DVec3::new(0.0, 0.0, self.point(uv).z))
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let h = 1e-6;
        let du =
            (self.point(uv + DVec2::new(h, 0.0)) - self.point(uv - DVec2::new(h, 0.0))) / (2.0 * h);
        let lo = (uv.y - h).max(0.0);
        let hi = (uv.y + h).min(1.0);
        let dv = (self.point(DVec2::new(uv.x, hi)) - self.point(DVec2::new(uv.x, lo))) / (hi - lo);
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
        // The tightest of the profile's bends and of the circles round the axis.
        let mut r = f64::INFINITY;
        let n = 200;
        for k in 1..n {
            let t = |j: usize| self.t(j as f64 / n as f64);
            let (a, b, c) = (
                self.bell.outer(t(k - 1)),
                self.bell.outer(t(k)),
                self.bell.outer(t(k + 1)),
            );
            let cross = (b - a).perp_dot(c - b).abs();
            if cross > 1e-15 {
                r = r.min(a.distance(b) * b.distance(c) * a.distance(c) / (2.0 * cross));
            }
            r = r.min(b.x);
        }
        r.max(0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check;

    pub(crate) fn bell() -> Jhumka {
        Jhumka {
            profile: Jhumka::DEFAULT_PROFILE
                .iter()
                .map(|p| DVec2::new(p[0], p[1]))
                .collect(),
            thickness_mm: 0.8,
            loop_mm: 2.0,
            wire_mm: 0.9,
        }
    }

    #[test]
    fn the_bell_and_its_loop_are_valid_solids_with_their_volumes() {
        let b = bell();
        let tol = Tolerance::default();
        let m = b.bell_mesh(tol).unwrap();
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        let exact = Jhumka::volume_of(&b.section(tol).unwrap());
        assert!(
            ((m.volume() - exact) / exact).abs() < 2e-3,
            "{} vs {exact}",
            m.volume()
        );
        let l = b.loop_mesh(tol).unwrap();
        assert!(check(&l.as_written()).is_valid());
        let torus = 2.0 * PI * PI * 1.45 * 0.45 * 0.45;
        assert!(((l.volume() - torus) / torus).abs() < 1e-2);
    }

    #[test]
    fn a_pipe_revolved_is_pappus() {
        // A square section 1 × 1 at radius 3..4: π(4² − 3²)·1.
        let sq = [
            DVec2::new(3.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 1.0),
            DVec2::new(3.0, 1.0),
        ];
        let m = revolve(&sq, 512);
        assert!(check(&m.as_written()).is_valid());
        let exact = 7.0 * PI;
        assert!(((m.volume() - exact) / exact).abs() < 1e-4);
        // A cone with its tip on the axis: πr²h/3.
        let cone = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 3.0),
        ];
        let m = revolve(&cone, 1024);
        assert!(
            check(&m.as_written()).is_valid(),
            "{}",
            check(&m.as_written()).problems()
        );
        assert!(((m.volume() - 4.0 * PI) / (4.0 * PI)).abs() < 1e-4);
    }

    #[test]
    fn the_bell_sheet_runs_by_arc_length_up_the_profile() {
        // Equal steps of v are equal lengths along the profile (the spline's own
        // parameter gave steps from a tenth to twice the mean), and the sheet's height
        // is the profile's length from the rim to the face's top.
        let face = bell().surface();
        let chart = crate::surface::SheetChart::of(&face);
        let n = 400;
        let p = |k: usize| face.point(DVec2::new(0.0, k as f64 / n as f64));
        let steps: Vec<f64> = (0..n).map(|k| p(k).distance(p(k + 1))).collect();
        let length: f64 = steps.iter().sum();
        let mean = length / n as f64;
        let worst = steps
            .iter()
            .map(|s| (s / mean - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(worst < 2e-3, "steps vary by {worst:.4}");
        assert!(
            (chart.mm_per_v - length).abs() < 1e-3 * length,
            "{} vs {length}",
            chart.mm_per_v
        );
    }
}
