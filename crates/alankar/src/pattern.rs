//! Patterns: where the copies of a motif go in a surface's parametric domain.
//!
//! Uses [`crate::surface`] only for the domain. The paper's parametric feature-based
//! technique: `around` × `across` instances over the face's parametric bounding box.

use glam::DVec2;

use crate::surface::Domain;

/// One motif's place: its parameter point and its rotation (radians, counter-clockwise
/// from the surface's v direction as the motif's "up").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Parameter point (u, v).
    pub uv: DVec2,
    /// Rotation in the tangent plane, radians.
    pub angle: f64,
}

/// A grid of `around` × `across` placements over `domain`, each in the middle of its
/// cell; on a periodic direction the cells tile the whole period, so the spacing across
/// the seam equals every other spacing.
pub fn grid(domain: &Domain, around: usize, across: usize, angle: f64) -> Vec<Placement> {
    let (u0, u1) = domain.u;
    let (v0, v1) = domain.v;
    let mut out = Vec::with_capacity(around * across);
    for j in 0..across {
        let v = v0 + (v1 - v0) * (j as f64 + 0.5) / across as f64;
        for i in 0..around {
            let u = u0 + (u1 - u0) * (i as f64 + 0.5) / around as f64;
            out.push(Placement {
                uv: DVec2::new(u, v),
                angle,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_even_including_across_the_seam() {
        let d = Domain {
            u: (0.0, 1.0),
            v: (0.0, 1.0),
            periodic_u: true,
            periodic_v: false,
        };
        let g = grid(&d, 24, 2, 0.0);
        assert_eq!(g.len(), 48);
        let row: Vec<f64> = g
            .iter()
            .filter(|p| p.uv.y == 0.25)
            .map(|p| p.uv.x)
            .collect();
        assert_eq!(row.len(), 24);
        for k in 0..24 {
            let next = if k + 1 < 24 { row[k + 1] } else { row[0] + 1.0 };
            assert!((next - row[k] - 1.0 / 24.0).abs() < 1e-12);
        }
        assert!(g.iter().all(|p| p.uv.y == 0.25 || p.uv.y == 0.75));
    }
}
