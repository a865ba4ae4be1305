//! Solids: the triangle mesh, motif bodies laid on a surface, booleans, and the checker
//! that every mesh handed out must pass.
//!
//! Uses [`crate::geom`] and [`crate::surface`]; the boolean kernel is `manifold-rust`.

mod band;
mod boolean;
pub mod check;
mod clash;
mod draft;
mod mend;
mod mesh;
mod plate;
mod relief;

pub use band::{band_relief, Band, Faces, Region, Rise};
pub use boolean::Kernel;
pub use check::{check, edges_closed_and_oriented, open_edges, shell_bounds, MeshChecks};
pub use clash::{clashes, first_clash};
pub use draft::{drafted, triangulate_following, Drafted};
pub use mend::{check_mended, collapse_short_edges, flat_when_written, flip_flat_triangles};
pub use mesh::Mesh;
pub use plate::{plate_relief, Plate};
pub use relief::{
    extrude, extrude_heights, extrude_on_surface, extrude_parts, extrude_wrapped, has_sharp_tips,
    near_focus, triangulate, Body, Shape,
};

/// Why a solid could not be made. Every variant but [`SolidError::Invalid`] is an
/// internal failure, not the user's doing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolidError {
    /// The boolean kernel refused an operand or failed.
    #[error("the boolean kernel failed on {what}: {status}")]
    Kernel {
        /// Which operation or operand.
        what: String,
        /// The kernel's status.
        status: String,
    },
    /// The finished mesh failed the checker.
    #[error("the solid failed the mesh check: {0}")]
    Invalid(String),
    /// The design asks for a shape that cannot be made (the user's to change).
    #[error("{0}")]
    Refused(String),
    /// Any other internal failure.
    #[error("internal error: {0}")]
    Internal(String),
}

/// The checks of a mesh as a file will hold it ([`Mesh::as_written`]), any problem turned
/// into an error.
pub fn ensure_valid(c: MeshChecks) -> Result<MeshChecks, SolidError> {
    if c.is_valid() {
        Ok(c)
    } else {
        Err(SolidError::Invalid(c.problems()))
    }
}
