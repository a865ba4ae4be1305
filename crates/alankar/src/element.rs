//! What a layout places: an *element*. A layout (grid, circular, curve, bubbles) and a
//! cluster put copies of an element at poses on the piece's sheet without knowing what it
//! is; the element decides what it becomes:
//!
//! | element | what it makes | joins the metal? |
//! |---|---|---|
//! | [`Element::Relief`] (a unit's or sketch's outline) | a body raised, sunk or cut through the face, by its pattern's operation, built in 2D first (the sheet stage) | yes, or cuts it |
//! | [`Element::Bead`] (a sphere) | a ball sunk into the face by its seat (on the face itself, or by the bodies stage for the kernel) | yes, after every cut, as a goldsmith solders granulation onto the finished sheet |
//! | [`Element::Stone`] (a stone in its setting) | the setting's metal (joined after every cut), its seat (cut from piece and setting), the stone (a body apart) | the setting yes, the stone never |
//! | [`Element::Wire`] (a section swept along a line: a curve layout's whole curve, or a figure at each copy) | a wire (round, half-round, square, rope) sitting on the face, sunk by its overlap | yes, after every cut, so it stands over a piercing as filigree does |
//!
//! Every element has a *footprint*: the outline on the face (mm, about its own origin,
//! its up along +y) that must lie on the piece, what the off-edge policy judges.
//!
//! Uses [`crate::units`] and `geom`.

use std::f64::consts::TAU;
use std::sync::Arc;

use glam::DVec2;

use crate::geom::{Outline, Tolerance};
use crate::units::Profile;

pub use crate::geom::OVERLAP_MM;

/// What a layout or a cluster places at each of its positions.
#[derive(Clone, Debug)]
pub enum Element {
    /// An outline raised, sunk or cut through the face (the pattern's operation).
    Relief(Arc<Profile>),
    /// A sphere sunk into the face.
    Bead(Bead),
    /// A stone in its setting.
    Stone(Arc<crate::stone::Set>),
    /// A wire along its line.
    Wire(Arc<crate::wire::Wire>),
}

/// A bead: a sphere of `diameter_mm`, sunk into the face by `seat` of its diameter, so
/// it meets the face in a disc, not a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bead {
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// How deep it sits in the face, a share of its diameter.
    pub seat: f64,
    /// How far it is raised off its seat along the normal, mm: 0 on the face; a
    /// granulation pyramid's top bead rests on the three under it.
    pub raised_mm: f64,
}

impl Bead {
    /// Allowed diameters, mm: granulation's finest grain to a large ball.
    pub const DIAMETER_RANGE_MM: (f64, f64) = (0.3, 10.0);
    /// Allowed seats: a fifth (a bead barely sunk, its disc of contact 0.4 of its
    /// diameter across) to a half (a hemisphere standing on the face).
    pub const SEAT_RANGE: (f64, f64) = (0.2, 0.5);
    /// The seat when none is given.
    pub const DEFAULT_SEAT: f64 = 0.3;

    /// How far the bead stands above the face, mm.
    pub fn height_mm(&self) -> f64 {
        self.diameter_mm * (1.0 - self.seat) + self.raised_mm
    }

    /// How deep it is sunk into the face, mm.
    pub fn sunk_mm(&self) -> f64 {
        self.diameter_mm * self.seat
    }

    /// Its centre's height above the face, mm (negative: below it).
    pub fn centre_mm(&self) -> f64 {
        self.diameter_mm * (0.5 - self.seat) + self.raised_mm
    }

    /// The volume of the whole sphere, mm³.
    pub fn volume_mm3(&self) -> f64 {
        let r = 0.5 * self.diameter_mm;
        4.0 / 3.0 * std::f64::consts::PI * r * r * r
    }

    /// The volume of the part sunk under a flat face (a spherical cap), mm³.
    pub fn sunk_volume_mm3(&self) -> f64 {
        let (r, s) = (0.5 * self.diameter_mm, self.sunk_mm());
        std::f64::consts::PI * s * s * (3.0 * r - s) / 3.0
    }
}

impl Element {
    /// How it is named in messages: the unit's name, or `bead 1.2 mm`.
    pub fn name(&self) -> String {
        match self {
            Element::Relief(p) => p.name.clone(),
            Element::Bead(b) => format!("bead {} mm", b.diameter_mm),
            Element::Wire(w) => w.name(),
            Element::Stone(s) => match &s.stone.outline {
                Some((unit, _)) => format!("{unit} {}", s.stone.cut.name),
                None => format!(
                    "{} {} mm stone",
                    s.stone.cut.name,
                    crate::stone::shown(s.stone.width_mm)
                ),
            },
        }
    }

    /// The outline, mm about its own origin, that must lie on the piece: a relief's own
    /// outline; a bead's shadow (its whole diameter), at the tolerance.
    pub fn footprint(&self, tol: Tolerance) -> Outline {
        match self {
            Element::Relief(p) => p.outline(tol),
            Element::Bead(b) => {
                let r = 0.5 * b.diameter_mm;
                let n = tol.arc_segments(r, TAU).max(8);
                // Circumscribed, so the shadow is never smaller than the bead.
                let r = r / (std::f64::consts::PI / n as f64).cos();
                Outline::new(
                    (0..n)
                        .map(|k| r * DVec2::from_angle(TAU * k as f64 / n as f64))
                        .collect(),
                )
            }
            Element::Stone(s) => Outline::new(s.footprint(tol)),
            Element::Wire(w) => Outline::new(w.footprint()),
        }
    }

    /// The profile, when the element is a relief.
    pub fn relief(&self) -> Option<&Arc<Profile>> {
        match self {
            Element::Relief(p) => Some(p),
            Element::Bead(_) | Element::Stone(_) | Element::Wire(_) => None,
        }
    }

    /// An identity for caching what is made of it (a relief's footprint is tessellated
    /// once however many copies share its profile).
    pub fn key(&self) -> Option<*const Profile> {
        self.relief().map(Arc::as_ptr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bead_stands_what_is_not_sunk() {
        let b = Bead {
            diameter_mm: 2.0,
            seat: 0.25,
            raised_mm: 0.0,
        };
        assert!((b.height_mm() - 1.5).abs() < 1e-12);
        assert!((b.centre_mm() - 0.5).abs() < 1e-12);
        // A cap of height 0.5 on a sphere of radius 1: π·0.25·2.5/3.
        assert!((b.sunk_volume_mm3() - std::f64::consts::PI * 0.25 * 2.5 / 3.0).abs() < 1e-12);
        // A hemisphere sunk: half the sphere.
        let half = Bead { seat: 0.5, ..b };
        assert!((half.sunk_volume_mm3() - 0.5 * half.volume_mm3()).abs() < 1e-12);
    }

    #[test]
    fn a_bead_footprint_holds_its_shadow() {
        let b = Element::Bead(Bead {
            diameter_mm: 1.0,
            seat: 0.3,
            raised_mm: 0.0,
        });
        let o = b.footprint(Tolerance::new(0.01).unwrap());
        let (lo, hi) = o.bounds();
        assert!(hi.x - lo.x >= 1.0 && hi.x - lo.x < 1.03);
        // Every edge's middle lies on or outside the circle.
        for k in 0..o.points.len() {
            let m = 0.5 * (o.points[k] + o.points[(k + 1) % o.points.len()]);
            assert!(m.length() >= 0.5 - 1e-12);
        }
    }
}
