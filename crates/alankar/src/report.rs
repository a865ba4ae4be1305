//! The build report: what was made, measured on the mesh that is written.

use std::collections::BTreeMap;

use crate::check::MeshChecks;
use crate::design::Design;
pub use crate::layout::Features;
use crate::mesh::Mesh;
use crate::metal::METALS;
use crate::piece::measured_inner_diameter;

/// Wall-clock time of each stage, ms.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Laying motifs out on the sheet.
    pub layout_ms: f64,
    /// 2D unions on the sheet.
    pub union_2d_ms: f64,
    /// Triangulating and lifting motif bodies onto the surface.
    pub relief_ms: f64,
    /// 3D booleans.
    pub boolean_ms: f64,
    /// The mesh checker.
    pub check_ms: f64,
    /// Everything in the library, from validated design to checked mesh.
    pub total_ms: f64,
    /// Writing the output files (filled in by the caller that writes them).
    pub write_ms: f64,
}

/// How the solid was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Construction {
    /// The piece's face triangulated once with every outline, walls and edges joined
    /// (`solid::band_relief`).
    Face,
    /// Motif bodies unioned with, or cut from, the plain piece by the boolean kernel.
    Booleans,
}

/// The JSON report.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// The piece kind.
    pub piece: &'static str,
    /// The design's metal key.
    pub metal: &'static str,
    /// The design metal's weight, g.
    pub weight_g: f64,
    /// Weight in every metal, g, by key.
    pub weight_g_by_metal: BTreeMap<&'static str, f64>,
    /// Enclosed volume, mm³.
    pub volume_mm3: f64,
    /// Surface area, mm².
    pub surface_mm2: f64,
    /// Bounding box as [min, max], mm.
    pub bbox_mm: [[f64; 3]; 2],
    /// Size of the bounding box, mm.
    pub size_mm: [f64; 3],
    /// Nominal inner diameter, mm (0 for a piece without a bore).
    pub inner_diameter_nominal_mm: f64,
    /// Inner diameter measured on the faceted bore (largest inscribed cylinder), mm.
    pub inner_diameter_mm: f64,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Motifs placed in all.
    pub features_placed: usize,
    /// Motifs placed, by operation.
    pub features: Features,
    /// The checker's findings on the mesh as written.
    pub checks: MeshChecks,
    /// Chordal tolerance used, mm.
    pub tolerance_mm: f64,
    /// The process the piece was checked against.
    pub process: crate::process::Process,
    /// The scale the file carries for casting shrinkage (weights are of the cast metal).
    pub shrinkage_scale: f64,
    /// Manufacturing warnings.
    pub warnings: Vec<String>,
    /// How the solid was made.
    pub construction: Construction,
    /// Stage timings.
    pub timings_ms: Timings,
    /// What validation estimated before the build, checked against the limits.
    pub estimate: crate::design::Estimate,
    /// The stones set in it, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stones: Option<crate::stone::report::StonesReport>,
    /// The wire's metal, g of the design's metal, if any (each section's area above the
    /// face times its length; part of `weight_g`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wire_weight_g: Option<f64>,
}

impl Report {
    /// Measures `written` (the built mesh as the file holds it), built from `design`.
    pub fn new(
        design: &Design,
        written: &Mesh,
        checks: MeshChecks,
        features: Features,
        warnings: Vec<String>,
        timings: Timings,
    ) -> Self {
        let volume = written.volume();
        // The file is the pattern, scaled up; the metal shrinks back to nominal.
        let cast = volume / design.shrinkage.powi(3);
        let (lo, hi) = written.bounds().unwrap_or_default();
        Self {
            piece: design.piece.kind(),
            metal: design.metal.key,
            weight_g: design.metal.weight_g(cast),
            weight_g_by_metal: METALS.iter().map(|m| (m.key, m.weight_g(cast))).collect(),
            volume_mm3: volume,
            surface_mm2: written.area(),
            bbox_mm: [lo.to_array(), hi.to_array()],
            size_mm: (hi - lo).to_array(),
            inner_diameter_nominal_mm: design.piece.inner_diameter_mm(),
            inner_diameter_mm: if design.piece.inner_diameter_mm() > 0.0 {
                measured_inner_diameter(written)
            } else {
                0.0
            },
            triangles: written.triangles.len(),
            features_placed: features.placed,
            wire_weight_g: (features.wires > 0).then(|| design.metal.weight_g(features.wire_mm3)),
            features,
            checks,
            tolerance_mm: design.tolerance.mm(),
            process: design.process,
            shrinkage_scale: design.shrinkage,
            warnings,
            construction: Construction::Booleans,
            timings_ms: timings,
            estimate: design.estimate,
            stones: None,
        }
    }
}
