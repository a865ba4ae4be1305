//! A chain's links: a cable link (an oval of wire: two half circles joined by straight
//! sides) or a round one, and a chain of them laid straight as it hangs, each link
//! turned a quarter about the chain from the last and passing through it with the
//! clearance that lets a chain printed in place move.
//!
//! A link's wire, radius ρ, runs along its centre line: half-length `a` = the inside
//! length / 2 + ρ, half-width `b` = the inside width / 2 + ρ. Two neighbours interlock at
//! their ends, square to each other: the pitch `p` (centre to centre) = the inside length
//! − the clearance `c` leaves `c` between the two wires where they cross. That holds only
//! where the neighbour's wire clears the link's inside width by `c` on both sides too
//! (inside width ≥ wire + 2c) and the next but one, in the same plane, clears its end by
//! `c` (inside length ≥ 2 × wire + 3c): what [`Link::fits`] asks.
//!
//! Uses `wire` (the sweep), `mesh` and `geom`.

use glam::{DAffine3, DVec2, DVec3};

use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::wire::{Section, Wire};

/// A link's shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkKind {
    /// An oval link: two half circles joined by straight sides.
    Cable,
    /// A round link (a cable link as wide as long).
    Round,
}

impl LinkKind {
    /// The kinds by the names a file gives them.
    pub const NAMES: [(&'static str, LinkKind); 2] =
        [("cable", LinkKind::Cable), ("round", LinkKind::Round)];

    /// Its name in a file.
    pub fn name(self) -> &'static str {
        match self {
            LinkKind::Cable => "cable",
            LinkKind::Round => "round",
        }
    }
}

/// A link of a chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Its shape.
    pub kind: LinkKind,
    /// Its wire's diameter, mm.
    pub wire_mm: f64,
    /// Its inside length (along the chain), mm.
    pub inner_length_mm: f64,
    /// Its inside width, mm.
    pub inner_width_mm: f64,
}

impl Link {
    /// The wire's radius, mm.
    fn rho(&self) -> f64 {
        0.5 * self.wire_mm
    }

    /// The centre line's half-length and half-width, mm.
    fn half_sizes(&self) -> (f64, f64) {
        (
            0.5 * self.inner_length_mm + self.rho(),
            0.5 * self.inner_width_mm + self.rho(),
        )
    }

    /// The least inside width and length that let a neighbour pass with `clearance_mm`
    /// ([the module's account](self)).
    pub fn least_inside_mm(wire_mm: f64, clearance_mm: f64) -> (f64, f64) {
        (
            wire_mm + 2.0 * clearance_mm,
            2.0 * wire_mm + 3.0 * clearance_mm,
        )
    }

    /// Centre to centre of two neighbours in a chain pulled straight, mm.
    pub fn pitch_mm(&self, clearance_mm: f64) -> f64 {
        self.inner_length_mm - clearance_mm
    }

    /// Its outside length, mm.
    pub fn outer_length_mm(&self) -> f64 {
        self.inner_length_mm + 2.0 * self.wire_mm
    }

    /// Its centre line, counter-clockwise in its own plane (z = 0) about its middle, the
    /// long axis along x, its half circles at `tol` and drawn round the true ones (each
    /// chord's middle on them, so no point of the line lies inside them and no gap the
    /// pitch leaves between neighbours is made smaller by the facets).
    pub fn centre_line(&self, tol: Tolerance) -> Vec<DVec2> {
        let (a, b) = self.half_sizes();
        let straight = a - b;
        let n = tol
            .arc_segments(b, std::f64::consts::PI)
            .max(8)
            .next_multiple_of(2);
        let out = b / (std::f64::consts::FRAC_PI_2 / n as f64).cos();
        let mut line = Vec::with_capacity(2 * n + 2);
        for (centre, from) in [(straight, -0.5), (-straight, 0.5)] {
            for k in 0..=n {
                let t = std::f64::consts::PI * (from + k as f64 / n as f64);
                let r = if k == 0 || k == n { b } else { out };
                line.push(DVec2::new(centre, 0.0) + r * DVec2::from_angle(t));
            }
        }
        if straight <= 0.0 {
            // A round link: the two half circles' shared ends once.
            line.dedup_by(|x, y| x.distance(*y) < 1e-12);
            if line
                .first()
                .zip(line.last())
                .is_some_and(|(f, l)| f.distance(*l) < 1e-12)
            {
                line.pop();
            }
        }
        line
    }

    /// The length of its centre line, mm (the straight sides and one whole circle).
    pub fn centre_length_mm(&self) -> f64 {
        let (a, b) = self.half_sizes();
        4.0 * (a - b) + std::f64::consts::TAU * b
    }

    /// Its closed, outward mesh about its middle, in the plane z = 0, the long axis along
    /// x: the round wire swept along its centre line.
    pub fn mesh(&self, tol: Tolerance) -> Option<Mesh> {
        let wire = Wire {
            section: Section::Round,
            diameter_mm: self.wire_mm,
            strands: 2,
            pitch_mm: self.wire_mm * Wire::DEFAULT_PITCH,
            line: self.centre_line(tol),
            closes: Some(DVec2::ZERO),
            along: false,
        };
        wire.fits().ok()?;
        // The sweep stands a wire on a face; its section's middle is this far above it.
        let up = wire.radius_mm() - wire.sunk_mm();
        let on_plane = |q: DVec2| (DVec3::new(q.x, q.y, -up), DVec3::Z);
        Some(wire.sweep(&on_plane, tol))
    }
}

/// A chain: its link, how many, and the clearance between neighbours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain {
    /// Its link.
    pub link: Link,
    /// How many links.
    pub count: usize,
}

impl Chain {
    /// How many links make a chain nearest `length_mm` long end to end (at least two).
    pub fn count_for(link: &Link, length_mm: f64, clearance_mm: f64) -> usize {
        let p = link.pitch_mm(clearance_mm);
        (((length_mm - link.outer_length_mm()) / p).round().max(1.0) as usize) + 1
    }

    /// Its length end to end, pulled straight, mm.
    pub fn length_mm(&self, clearance_mm: f64) -> f64 {
        (self.count - 1) as f64 * self.link.pitch_mm(clearance_mm) + self.link.outer_length_mm()
    }

    /// Where each link lies, laid straight along x from the origin: the k-th at k
    /// pitches, every other one turned a quarter about the chain.
    pub fn poses(&self, clearance_mm: f64) -> Vec<DAffine3> {
        let p = self.link.pitch_mm(clearance_mm);
        (0..self.count)
            .map(|k| {
                let turn = if k % 2 == 1 {
                    std::f64::consts::FRAC_PI_2
                } else {
                    0.0
                };
                DAffine3::from_translation(DVec3::new(k as f64 * p, 0.0, 0.0))
                    * DAffine3::from_rotation_x(turn)
            })
            .collect()
    }
}

/// Whether a link of centre line `line` (its own plane, z = 0) at `pose` and another of
/// centre line `other` at `other_pose` are linked: the other's centre line passes through
/// the flat inside of the first's an odd number of times (their linking number is odd).
/// Two links apart, or one merely beside the other, pass it an even number of times.
pub fn linked(line: &[DVec2], pose: &DAffine3, other: &[DVec2], other_pose: &DAffine3) -> bool {
    let to_first = pose.inverse() * *other_pose;
    let pts: Vec<DVec3> = other
        .iter()
        .map(|q| to_first.transform_point3(DVec3::new(q.x, q.y, 0.0)))
        .collect();
    let inside = [line.to_vec()];
    let mut crossings = 0;
    for k in 0..pts.len() {
        let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
        // A segment from below the plane to on or above it (half-open, so a vertex on
        // the plane is counted once).
        if (p.z < 0.0) == (q.z < 0.0) {
            continue;
        }
        let t = p.z / (p.z - q.z);
        let x = p + (q - p) * t;
        if crate::geom::inside_loops(DVec2::new(x.x, x.y), &inside) {
            crossings += 1;
        }
    }
    crossings % 2 == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable() -> Link {
        Link {
            kind: LinkKind::Cable,
            wire_mm: 0.8,
            inner_length_mm: 4.0,
            inner_width_mm: 2.4,
        }
    }

    #[test]
    fn a_link_is_a_closed_tube_of_its_wire_round_its_centre_line() {
        let tol = Tolerance::new(0.01).unwrap();
        let link = cable();
        let mesh = link.mesh(tol).expect("a link");
        let c = crate::check::check(&mesh);
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        // Pappus: the section's area along the centre line (4 × 0.8 straight, a whole
        // circle of radius 1.6), the section an inscribed polygon of `around` sides.
        let rho: f64 = 0.4;
        let around = 16.0_f64;
        let polygon = 0.5 * around * rho * rho * (std::f64::consts::TAU / around).sin();
        let exact = polygon * link.centre_length_mm();
        assert!((link.centre_length_mm() - (3.2 + std::f64::consts::TAU * 1.6)).abs() < 1e-12);
        let v = mesh.volume();
        assert!((v - exact).abs() < 0.005 * exact, "{v} against {exact}");
        // Outside: the inside length and width and a wire each side (the half circles'
        // facets drawn round them, their corners up to 0.008 mm out).
        let (lo, hi) = mesh.bounds().unwrap();
        let size = hi - lo;
        assert!(
            (size.x - 5.6).abs() < 0.02 && (size.y - 4.0).abs() < 0.01,
            "{size}"
        );
        assert!((size.z - 0.8).abs() < 0.01, "{size}");
    }

    #[test]
    fn neighbours_are_linked_and_a_link_moved_off_its_neighbour_is_not() {
        let tol = Tolerance::new(0.01).unwrap();
        let chain = Chain {
            link: cable(),
            count: 3,
        };
        let poses = chain.poses(0.25);
        let line = chain.link.centre_line(tol);
        assert!(linked(&line, &poses[0], &line, &poses[1]));
        assert!(linked(&line, &poses[1], &line, &poses[2]));
        // The next but one lies in the first's plane, past its end: not through it.
        assert!(!linked(&line, &poses[0], &line, &poses[2]));
        // A link a pitch further on than its place: clear of the first.
        let off =
            DAffine3::from_translation(DVec3::new(chain.link.pitch_mm(0.25), 0.0, 0.0)) * poses[1];
        assert!(!linked(&line, &poses[0], &line, &off));
        // Linking is the same either way round.
        assert!(linked(&line, &poses[1], &line, &poses[0]));
    }

    #[test]
    fn a_chain_of_a_length_is_within_half_a_pitch_of_it() {
        let link = cable();
        for asked in [60.0, 100.0, 254.0] {
            let n = Chain::count_for(&link, asked, 0.25);
            let got = Chain { link, count: n }.length_mm(0.25);
            assert!(
                (got - asked).abs() <= 0.5 * link.pitch_mm(0.25) + 1e-9,
                "{got} for {asked}"
            );
        }
        assert_eq!(Chain::count_for(&link, 1.0, 0.25), 2);
    }
}
