//! Estimates of the work a design asks for, made before any is done: the triangles each
//! motif and element adds, and the memory a build of so many triangles needs.

use super::{BASE_MEMORY_MB, BYTES_PER_TRIANGLE};
use crate::cluster::Item;
use crate::geom::Tolerance;
use crate::units::Profile;

/// The peak memory, MB, of a build estimated to need `triangles`.
pub(super) fn memory_mb(triangles: usize) -> usize {
    BASE_MEMORY_MB
        + triangles
            .saturating_mul(BYTES_PER_TRIANGLE)
            .div_ceil(1 << 20)
}

/// About how many triangles one copy of `item` adds.
pub(super) fn item_triangles_estimate(item: &Item, tol: Tolerance, radius: f64) -> usize {
    let mut seen: Vec<(*const Profile, usize)> = Vec::new();
    item.elements()
        .iter()
        .map(|(e, _)| {
            let Some(p) = e.relief() else {
                return element_triangles_estimate(e, tol);
            };
            let key = std::sync::Arc::as_ptr(p);
            if let Some(&(_, n)) = seen.iter().find(|(k, _)| *k == key) {
                return n;
            }
            let n = motif_triangles_estimate(p, tol, radius);
            seen.push((key, n));
            n
        })
        .fold(0usize, usize::saturating_add)
}

/// About how many triangles an element that is not an outline adds (a bead: its sphere
/// faceted to the tolerance, and as much again where the kernel joins it).
pub(super) fn element_triangles_estimate(e: &crate::element::Element, tol: Tolerance) -> usize {
    match e {
        crate::element::Element::Relief(p) => motif_triangles_estimate(p, tol, f64::INFINITY),
        crate::element::Element::Bead(b) => {
            let n = tol.arc_segments(0.5 * b.diameter_mm, std::f64::consts::TAU);
            2 * n * n
        }
        // Its sweep, and as much again where the kernel joins it.
        crate::element::Element::Wire(w) => 2 * w.triangles_estimate(tol),
        // The stone, its collar and its seat, and as much again where the kernel cuts.
        crate::element::Element::Stone(s) => {
            let n = tol.arc_segments(s.reach_mm(), std::f64::consts::TAU);
            40 * n
        }
    }
}

/// About how many triangles one motif adds: walls along its outline, and top and bottom
/// faces refined to the edge length the surface's curvature allows.
pub(super) fn motif_triangles_estimate(profile: &Profile, tol: Tolerance, radius: f64) -> usize {
    let outline = profile.outline(tol);
    let edge = tol.max_edge_on_curvature(radius);
    let interior = outline.area() / (0.43 * edge * edge);
    // Walls 2 per outline edge, faces ≈ 2 per vertex; the boolean adds about as much.
    4 * (2 * outline.points.len() + 2 * interior.ceil() as usize)
}
