//! A row of parts joined by jump rings: a design with a loop at each end (a plate, a
//! necklace segment) built once and placed end to end along x, a round jump ring through
//! the right loop of each and the left loop of the next.
//!
//! A ring of wire radius `r` passes through a loop's hole (radius `h`) with the clearance
//! `c` where `r + c ≤ h`; it reaches from the middle of one hole to the middle of the next,
//! so the two loops face each other its centre line's diameter apart, and clear each other
//! by `c` where that diameter is at least `2h + 2w + c` (`w` the loops' wire): what
//! [`ring_fits`] asks.

use glam::{DAffine3, DQuat, DVec2, DVec3};

use super::chain::{Link, LinkKind};
use crate::piece::Loop;

/// Parts of one design in a row, each joined to the next by a jump ring.
#[derive(Clone, Debug)]
pub struct Row {
    /// The part's name (its design file's).
    pub name: String,
    /// Its design.
    pub design: Box<crate::design::Design>,
    /// Its loops: the right end's, then the left's.
    pub loops: [Loop; 2],
    /// How many parts.
    pub count: usize,
    /// The jump ring (a round link).
    pub ring: Link,
}

/// Why a jump ring of `ring` cannot join loops like `l` with clearance `c`: what its
/// wire or inside must be (None where it can).
pub fn ring_fits(ring: &Link, l: &Loop, c: f64) -> Option<String> {
    let r = 0.5 * ring.wire_mm;
    if r + c > l.hole_mm + 1e-9 {
        return Some(format!(
            "a wire of at most {} mm, to pass through the parts' {} mm loops with the {} mm clearance",
            super::shown(2.0 * (l.hole_mm - c)),
            super::shown(2.0 * l.hole_mm),
            super::shown(c)
        ));
    }
    let least = 2.0 * l.hole_mm + 2.0 * l.wire_mm + c - 2.0 * r;
    (ring.inner_length_mm < least - 1e-9).then(|| {
        format!(
            "an inside of at least {} mm, so the two loops it joins stand the {} mm clearance apart",
            super::shown(least),
            super::shown(c)
        )
    })
}

impl Row {
    /// The jump ring's centre line's radius, mm.
    fn ring_radius(&self) -> f64 {
        0.5 * self.ring.inner_length_mm + 0.5 * self.ring.wire_mm
    }

    /// From one part's place to the next's, mm.
    pub fn pitch_mm(&self) -> f64 {
        let [right, left] = self.loops;
        right.centre.x - left.centre.x + 2.0 * self.ring_radius()
    }

    /// Its length from the first part's left loop to the last's right, outside, mm.
    pub fn length_mm(&self) -> f64 {
        let [right, left] = self.loops;
        let outside = right.hole_mm + right.wire_mm;
        (self.count - 1) as f64 * self.pitch_mm() + right.centre.x - left.centre.x + 2.0 * outside
    }

    /// Each part's pose, along x from the origin.
    pub fn part_poses(&self) -> Vec<DAffine3> {
        (0..self.count)
            .map(|k| DAffine3::from_translation(DVec3::new(k as f64 * self.pitch_mm(), 0.0, 0.0)))
            .collect()
    }

    /// Each jump ring's pose: flat (in the plane square to the loops' holes' axis and
    /// the row), its middle between the right loop of one part and the left of the next.
    pub fn ring_poses(&self) -> Vec<DAffine3> {
        let right = self.loops[0].centre;
        let turn =
            DQuat::from_rotation_arc(DVec3::Z, DVec3::X.cross(self.loops[0].axis).normalize());
        (0..self.count - 1)
            .map(|k| {
                let at =
                    right + DVec3::new(k as f64 * self.pitch_mm() + self.ring_radius(), 0.0, 0.0);
                DAffine3::from_rotation_translation(turn, at)
            })
            .collect()
    }

    /// A loop's centre line in its own plane, and the pose that puts it on the part at
    /// `pose`.
    pub fn loop_line(
        l: &Loop,
        pose: &DAffine3,
        tol: crate::geom::Tolerance,
    ) -> (Vec<DVec2>, DAffine3) {
        let round = Link {
            kind: LinkKind::Round,
            wire_mm: l.wire_mm,
            inner_length_mm: 2.0 * l.hole_mm,
            inner_width_mm: 2.0 * l.hole_mm,
        };
        let turn = DQuat::from_rotation_arc(DVec3::Z, l.axis);
        (
            round.centre_line(tol),
            *pose * DAffine3::from_rotation_translation(turn, l.centre),
        )
    }
}
