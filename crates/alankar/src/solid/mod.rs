//! Solids: motif bodies laid on a surface, a piece's relief built on its face, and the
//! boolean kernel.
//!
//! Uses `geom` and [`crate::surface`]; the boolean kernel is `manifold-rust`.

mod band;
mod boolean;
mod cap;
mod draft;
mod join;
mod plate;
mod relief;
mod stand;

pub(crate) use band::{band_relief, band_relief_from, Band, Faces, Region, Rise};
pub(crate) use boolean::Kernel;
pub(crate) use cap::Ball;
pub(crate) use draft::triangulate_following;
pub(crate) use join::{changed_at_end, union_at_end};
pub(crate) use plate::{plate_relief, plate_stands, Plate};
pub(crate) use relief::{
    extrude, extrude_parts, extrude_wrapped, has_sharp_tips, near_focus, triangulate, Body, Cdt,
    Shape,
};
pub(crate) use stand::{meeting, regions_of, stand, Stand, Standing};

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
pub(crate) fn ensure_valid(
    c: crate::check::MeshChecks,
) -> Result<crate::check::MeshChecks, SolidError> {
    if c.is_valid() {
        Ok(c)
    } else {
        Err(SolidError::Invalid(c.problems()))
    }
}
