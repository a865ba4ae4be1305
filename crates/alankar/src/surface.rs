//! Parametric surfaces S(u,v) → R³ on which motifs are laid, with their normals, partial
//! derivatives, parametric bounding box and periodicity.
//!
//! Uses `geom`. A motif is laid at its true size by the surface's local metric:
//! a point `(x, y)` mm of a motif placed at `(u, v)` maps to
//! `(u + x/|S_u|, v + y/|S_v|)` — exact on a developable surface such as a bangle's band,
//! first order elsewhere — and is lifted `h` mm along the normal.

use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

/// The parametric bounding box of a surface, and which directions close on themselves.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Domain {
    /// u range.
    pub u: (f64, f64),
    /// v range.
    pub v: (f64, f64),
    /// Whether u wraps (S(u0, v) = S(u1, v)).
    pub periodic_u: bool,
    /// Whether v wraps.
    pub periodic_v: bool,
}

/// A smooth parametric surface with an outward normal.
pub trait Surface: Sync {
    /// The point S(u, v), mm.
    fn point(&self, uv: DVec2) -> DVec3;
    /// The unit outward normal at (u, v).
    fn normal(&self, uv: DVec2) -> DVec3;
    /// The partial derivatives (S_u, S_v), mm per unit parameter.
    fn partials(&self, uv: DVec2) -> (DVec3, DVec3);
    /// The parametric bounding box.
    fn domain(&self) -> Domain;
    /// The smallest radius of normal curvature anywhere on the surface, mm (∞ for a plane).
    fn min_curvature_radius(&self) -> f64;

    /// The point `h` mm along the normal from S(u, v).
    fn offset_point(&self, uv: DVec2, h: f64) -> DVec3 {
        self.point(uv) + h * self.normal(uv)
    }

    /// The point `h` mm from S(u, v) along the direction a piercing is cut through the
    /// wall: the normal, unless the piece's walls are better cut another way (a ring is
    /// drilled towards its axis, not towards its dome's centre of curvature).
    fn through_point(&self, uv: DVec2, h: f64) -> DVec3 {
        self.offset_point(uv, h)
    }

    /// The point a region centred at (u, v) is pierced from, where its own piercing
    /// directions turn fast (a ring's, round an axis a few mm away): every cut then runs
    /// along a ray from it, so the walls between neighbouring outline points lie flat (two
    /// rays from one point span a plane), where per-point directions would twist each wall
    /// facet and let the two sides of a sharp tip cross. `None` (the default): cut along
    /// [`Surface::through_point`] at each point, which turns slowly enough (a bangle's
    /// radius, 30 mm; a pendant's one direction) and keeps a piercing's walls on an
    /// embossed motif's where they share an outline.
    fn through_apex(&self, _uv: DVec2) -> Option<DVec3> {
        None
    }

    /// A point that every ray from it meets the face once, close to square to it (a
    /// dome's centre of curvature below its crown): relief is raised and sunk along rays
    /// from it, so every wall facet lies flat, and bodies over regions apart on the face
    /// stay apart however sharp their tips. `None` (the default): along the normals, or
    /// a sharp shape's own rays (see `solid::extrude_parts`).
    fn relief_centre(&self) -> Option<DVec3> {
        None
    }

    /// For a surface of revolution, the point on its axis level with S(u, v): rays from
    /// it lie in that point's meridian plane, whatever the region's extent round the axis.
    fn axis_point(&self, _uv: DVec2) -> Option<DVec3> {
        None
    }
}

/// The outer face of a straight band: a cylinder of `radius` about the z axis from z = 0
/// to z = `height`. u ∈ [0, 1) runs once around (periodic), v ∈ [0, 1] across.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Radius, mm.
    pub radius: f64,
    /// Height along z, mm.
    pub height: f64,
}

impl Surface for Cylinder {
    fn point(&self, uv: DVec2) -> DVec3 {
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(self.radius * c, self.radius * s, self.height * uv.y)
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let (s, c) = (TAU * uv.x).sin_cos();
        DVec3::new(c, s, 0.0)
    }

    fn axis_point(&self, uv: DVec2) -> Option<DVec3> {
        Some(DVec3::new(0.0, 0.0, self.height * uv.y))
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let (s, c) = (TAU * uv.x).sin_cos();
        let k = TAU * self.radius;
        (
            DVec3::new(-k * s, k * c, 0.0),
            DVec3::new(0.0, 0.0, self.height),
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
        self.radius
    }
}

/// A chart of a surface that is (near) developable: millimetre coordinates along the
/// surface, `x` along u and `y` along v, taken from the metric at a reference point.
/// On a cylinder it is an isometry, so shapes unioned in it keep their true size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetChart {
    /// mm per unit u.
    pub mm_per_u: f64,
    /// mm per unit v.
    pub mm_per_v: f64,
}

impl SheetChart {
    /// The chart at the middle of `surface`'s domain.
    pub fn of(surface: &dyn Surface) -> Self {
        let d = surface.domain();
        let mid = DVec2::new(0.5 * (d.u.0 + d.u.1), 0.5 * (d.v.0 + d.v.1));
        let (su, sv) = surface.partials(mid);
        Self {
            mm_per_u: su.length(),
            mm_per_v: sv.length(),
        }
    }

    /// Sheet millimetres of a parameter point.
    pub fn to_sheet(&self, uv: DVec2) -> DVec2 {
        DVec2::new(uv.x * self.mm_per_u, uv.y * self.mm_per_v)
    }

    /// Parameter point of sheet millimetres.
    pub fn to_uv(&self, p: DVec2) -> DVec2 {
        DVec2::new(p.x / self.mm_per_u, p.y / self.mm_per_v)
    }

    /// The distance on `surface` between the points of sheet points `a` and `b`, mm (the
    /// metric arc lengths along a curve are measured by).
    pub fn distance(&self, surface: &dyn Surface, a: DVec2, b: DVec2) -> f64 {
        surface
            .point(self.to_uv(a))
            .distance(surface.point(self.to_uv(b)))
    }

    /// Sheet millimetres per millimetre on `surface` at sheet point `at`, along x and y:
    /// what makes a motif true size where the surface's metric varies (a ring's dome).
    pub fn stretch(&self, surface: &dyn Surface, at: DVec2) -> DVec2 {
        let (su, sv) = surface.partials(self.to_uv(at));
        DVec2::new(self.mm_per_u / su.length(), self.mm_per_v / sv.length())
    }
}

/// A reparametrisation by arc length: a curve's own parameter t ∈ [0, 1] as a smooth
/// (cubic Hermite) function of the arc fraction, from the curve's speed |dC/dt|, so
/// whatever is laid evenly on a sheet is evenly spaced on the piece.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ArcMap {
    /// Arc fractions at parameters k/N.
    s: Vec<f64>,
    /// dt/ds at them.
    slope: Vec<f64>,
}

impl ArcMap {
    /// The map of a curve of speed `speed(t)` over t ∈ [0, 1] (integrated by
    /// Gauss–Legendre over 128 spans).
    pub(crate) fn new(speed: impl Fn(f64) -> f64) -> Self {
        const N: usize = 128;
        let rule = crate::geom::gauss_legendre(6);
        let mut s = vec![0.0];
        for k in 0..N {
            let (a, h) = (k as f64 / N as f64, 1.0 / N as f64);
            let piece: f64 = rule.iter().map(|&(x, w)| w * h * speed(a + h * x)).sum();
            s.push(s[k] + piece);
        }
        let total = s[N];
        let slope = (0..=N)
            .map(|k| total / speed(k as f64 / N as f64).max(1e-12 * total))
            .collect();
        Self {
            s: s.iter().map(|x| x / total).collect(),
            slope,
        }
    }
    /// The curve's parameter at arc fraction `u`, and its derivative: cubic Hermite between
    /// the samples.
    pub(crate) fn at(&self, u: f64) -> (f64, f64) {
        let n = self.s.len() - 1;
        let k = self.s.partition_point(|&x| x <= u).clamp(1, n) - 1;
        let (s0, s1) = (self.s[k], self.s[k + 1]);
        let h = s1 - s0;
        let x = ((u - s0) / h).clamp(0.0, 1.0);
        let (t0, t1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (m0, m1) = (self.slope[k] * h, self.slope[k + 1] * h);
        let (x2, x3) = (x * x, x * x * x);
        let t = (2.0 * x3 - 3.0 * x2 + 1.0) * t0
            + (x3 - 2.0 * x2 + x) * m0
            + (-2.0 * x3 + 3.0 * x2) * t1
            + (x3 - x2) * m1;
        let dt = ((6.0 * x2 - 6.0 * x) * t0
            + (3.0 * x2 - 4.0 * x + 1.0) * m0
            + (-6.0 * x2 + 6.0 * x) * t1
            + (3.0 * x2 - 2.0 * x) * m1)
            / h;
        (t.clamp(0.0, 1.0), dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_chart_is_an_isometry() {
        let c = Cylinder {
            radius: 31.0,
            height: 12.0,
        };
        let chart = SheetChart::of(&c);
        assert!((chart.mm_per_u - TAU * 31.0).abs() < 1e-9);
        assert!((chart.mm_per_v - 12.0).abs() < 1e-12);
        // A 1 mm step along the sheet is a 1 mm arc on the surface.
        let a = chart.to_uv(DVec2::new(10.0, 3.0));
        let b = chart.to_uv(DVec2::new(10.001, 3.0));
        let d = c.point(a).distance(c.point(b));
        assert!((d - 0.001).abs() < 1e-9, "{d}");
        let n = c.normal(a);
        let (su, sv) = c.partials(a);
        assert!(n.dot(su).abs() < 1e-9 && n.dot(sv).abs() < 1e-9);
        assert!((su.cross(sv).normalize() - n).length() < 1e-12);
    }
}
