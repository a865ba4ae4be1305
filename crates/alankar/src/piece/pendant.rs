//! The pendant (and the tikka, the same piece worn on the forehead): a plate of any
//! outline — a unit, a circle, a drop — whose face rises in a dome, with a jump-ring bail
//! at its top. Motifs lie on the domed face.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};

use crate::geom::{Outline, Tolerance};
use crate::solid::{extrude, triangulate, Mesh, SolidError};
use crate::surface::{Domain, Surface};

/// A domed pendant plate.
#[derive(Clone, Debug, PartialEq)]
pub struct Pendant {
    /// The plate's outline, mm, centred on the origin, counter-clockwise; star-shaped about
    /// the origin.
    pub outline: Outline,
    /// Plate thickness at the rim, mm.
    pub thickness_mm: f64,
    /// How far the face rises above the rim at the centre, mm.
    pub dome_mm: f64,
    /// The bail's inner diameter, mm; none when 0.
    pub bail_mm: f64,
    /// The bail's wire thickness, mm.
    pub bail_wire_mm: f64,
    /// Loops at both ends (left and right: a plate or necklace segment) instead of one at
    /// the top.
    pub loops_at_ends: bool,
    /// A stud earring's post behind the plate's centre: its length, mm (0 for none).
    pub post_mm: f64,
}

impl Pendant {
    /// Whether every edge of the outline turns counter-clockwise about the origin: the
    /// dome is defined along rays from the centre.
    pub fn is_star_shaped(outline: &Outline) -> bool {
        let p = &outline.points;
        (0..p.len()).all(|i| p[i].perp_dot(p[(i + 1) % p.len()]) > 0.0)
    }

    /// The outline's radius along direction `theta`: where the ray meets the outline.
    fn radius_at(&self, theta: f64) -> f64 {
        let d = DVec2::from_angle(theta);
        let p = &self.outline.points;
        let n = p.len();
        let mut best = f64::INFINITY;
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let e = b - a;
            let den = d.perp_dot(e);
            if den.abs() < 1e-300 {
                continue;
            }
            // a + s·e = t·d
            let t = a.perp_dot(e) / den;
            let s = a.perp_dot(d) / den;
            if t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s) {
                best = best.min(t);
            }
        }
        best
    }

    /// The face's height above the back at `p`: the rim's thickness plus a paraboloid
    /// dome in the outline's own radial measure.
    pub fn height_at(&self, p: DVec2) -> f64 {
        let r = p.length();
        if r == 0.0 {
            return self.thickness_mm + self.dome_mm;
        }
        let rho = (r / self.radius_at(p.y.atan2(p.x))).min(1.0);
        self.thickness_mm + self.dome_mm * (1.0 - rho * rho)
    }

    /// The plate's bounds, mm.
    pub fn bounds(&self) -> (DVec2, DVec2) {
        self.outline.bounds()
    }

    /// The exact volume of a circular plate: πR²t + πR²d/2 (cylinder and paraboloid), and
    /// the bail's torus 2π²·R·r² (less the part inside the plate).
    pub fn exact_disc_volume(radius: f64, thickness: f64, dome: f64) -> f64 {
        PI * radius * radius * (thickness + dome / 2.0)
    }

    /// The domed plate, its face refined so no facet strays more than `tol` from the dome.
    pub fn plate_mesh(&self, tol: Tolerance) -> Result<Mesh, SolidError> {
        let (lo, hi) = self.bounds();
        let span = (hi - lo).max_element();
        // The dome's curvature radius is about R²/2d at its crown.
        let r = 0.5 * span;
        let crown = if self.dome_mm > 0.0 {
            r * r / (2.0 * self.dome_mm)
        } else {
            1e3
        };
        let max_edge = tol.max_edge_on_curvature(crown).min(span / 8.0);
        let shape = vec![self.outline.points.clone()];
        let (points, tris) = triangulate(&shape, max_edge)?;
        Ok(extrude(
            &points,
            &tris,
            |p, h| DVec3::new(p.x, p.y, if h > 0.0 { self.height_at(p) } else { 0.0 }),
            -1.0,
            1.0,
        ))
    }

    /// The loops: one at the top (its hole along x, for a chain running across the
    /// pendant), or one at each end of a plate (holes along y, for the next link); each
    /// sunk a wire's width into the plate's edge.
    pub fn loop_meshes(&self, tol: Tolerance) -> Vec<Mesh> {
        if self.bail_mm <= 0.0 {
            return Vec::new();
        }
        let tube = self.bail_wire_mm / 2.0;
        let major = self.bail_mm / 2.0 + tube;
        let z = self.thickness_mm / 2.0;
        let out = major - tube;
        if self.loops_at_ends {
            [0.0, PI]
                .iter()
                .map(|&a| {
                    let dir = DVec2::from_angle(a);
                    let at = dir * (self.radius_at(a) + out);
                    super::torus(DVec3::new(at.x, at.y, z), DVec3::Y, major, tube, tol)
                })
                .collect()
        } else {
            let at = self.radius_at(PI / 2.0) + out;
            vec![super::torus(
                DVec3::new(0.0, at, z),
                DVec3::X,
                major,
                tube,
                tol,
            )]
        }
    }

    /// A stud's post: a 0.8 mm wire standing `post_mm` behind the plate, sunk 0.3 mm into it.
    pub fn post_mesh(&self, tol: Tolerance) -> Option<Mesh> {
        if self.post_mm <= 0.0 {
            return None;
        }
        let r = 0.4;
        let section = [
            DVec2::new(0.0, -self.post_mm),
            DVec2::new(r, -self.post_mm),
            DVec2::new(r, 0.3),
            DVec2::new(0.0, 0.3),
        ];
        Some(super::revolve(
            &section,
            tol.arc_segments(r, std::f64::consts::TAU).max(12),
        ))
    }

    /// The domed face.
    pub fn surface(&self) -> DomeFace {
        let (lo, hi) = self.bounds();
        DomeFace {
            pendant: self.clone(),
            lo,
            size: hi - lo,
        }
    }
}

/// The pendant's face as S(u, v) over its bounding box: (x, y, height(x, y)).
#[derive(Clone, Debug, PartialEq)]
pub struct DomeFace {
    pendant: Pendant,
    lo: DVec2,
    size: DVec2,
}

impl DomeFace {
    fn xy(&self, uv: DVec2) -> DVec2 {
        self.lo + uv * self.size
    }
}

impl Surface for DomeFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        let p = self.xy(uv);
        DVec3::new(p.x, p.y, self.pendant.height_at(p))
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let (su, sv) = self.partials(uv);
        su.cross(sv).normalize_or_zero()
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let h = 1e-6;
        let du =
            (self.point(uv + DVec2::new(h, 0.0)) - self.point(uv - DVec2::new(h, 0.0))) / (2.0 * h);
        let dv =
            (self.point(uv + DVec2::new(0.0, h)) - self.point(uv - DVec2::new(0.0, h))) / (2.0 * h);
        (du, dv)
    }

    fn domain(&self) -> Domain {
        Domain {
            u: (0.0, 1.0),
            v: (0.0, 1.0),
            periodic_u: false,
            periodic_v: false,
        }
    }

    fn min_curvature_radius(&self) -> f64 {
        let r = 0.5 * self.size.max_element();
        if self.pendant.dome_mm > 0.0 {
            (r * r / (2.0 * self.pendant.dome_mm)).min(1e3)
        } else {
            1e3
        }
    }

    fn through_point(&self, uv: DVec2, h: f64) -> DVec3 {
        self.point(uv) + h * DVec3::Z
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::solid::check;

    fn disc(r: f64) -> Outline {
        Outline::new(
            (0..720)
                .map(|i| r * DVec2::from_angle(TAU * i as f64 / 720.0))
                .collect(),
        )
    }

    #[test]
    fn a_domed_disc_has_its_closed_form_volume() {
        let p = Pendant {
            outline: disc(10.0),
            thickness_mm: 1.2,
            dome_mm: 2.0,
            bail_mm: 0.0,
            bail_wire_mm: 0.8,
            loops_at_ends: false,
            post_mm: 0.0,
        };
        let m = p.plate_mesh(Tolerance::default()).unwrap();
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        // The outline is a 720-gon: compare against its own area for the cylinder part.
        let exact = Pendant::exact_disc_volume(10.0, 1.2, 2.0);
        let rel = (m.volume() - exact) / exact;
        assert!(rel.abs() < 2e-3, "volume off by {rel}");
        assert!((p.height_at(DVec2::ZERO) - 3.2).abs() < 1e-12);
        assert!((p.height_at(DVec2::new(10.0, 0.0)) - 1.2).abs() < 1e-9);
        let b = Pendant { bail_mm: 2.5, ..p };
        let bail = b.loop_meshes(Tolerance::default()).remove(0);
        let (tube, major) = (0.4, 1.25 + 0.4);
        let torus = 2.0 * PI * PI * major * tube * tube;
        // The ring's path is a polygon of n ≥ 32 sides: within 1%.
        assert!(
            ((bail.volume() - torus) / torus).abs() < 1e-2,
            "{} vs {torus}",
            bail.volume()
        );
        assert!(check(&bail.as_written()).is_valid());
    }
}
