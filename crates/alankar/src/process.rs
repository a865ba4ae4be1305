//! The processes a piece is made by (a resin print for casting, casting in gold or in
//! silver) and what each can make. Below the design, which validates `[build]` against
//! them; `manufacture` warns against them. Limits follow DESIGN.md; each can be
//! overridden in `[build]`.
//!
//! Uses nothing of the crate.

/// What a process can make.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Process {
    /// `resin`, `gold-cast` or `silver-cast`.
    pub name: &'static str,
    /// Thinnest wall, mm.
    pub min_wall_mm: f64,
    /// Lowest embossed detail, mm.
    pub min_relief_mm: f64,
    /// Narrowest opening (pierced hole, engraved groove), mm.
    pub min_feature_mm: f64,
    /// Shallowest engraving that survives polishing, mm.
    pub min_engrave_depth_mm: f64,
}

/// The processes and their default limits.
pub(crate) const PROCESSES: &[Process] = &[
    Process {
        name: "resin",
        min_wall_mm: 0.4,
        min_relief_mm: 0.1,
        min_feature_mm: 0.4,
        min_engrave_depth_mm: 0.1,
    },
    Process {
        name: "gold-cast",
        min_wall_mm: 1.0,
        min_relief_mm: 0.1,
        min_feature_mm: 0.5,
        min_engrave_depth_mm: 0.35,
    },
    Process {
        name: "silver-cast",
        min_wall_mm: 0.8,
        min_relief_mm: 0.1,
        min_feature_mm: 0.5,
        min_engrave_depth_mm: 0.35,
    },
];

/// The process a metal is usually made in: cast for gold, platinum and silver, a resin
/// print for wax.
pub(crate) fn default_for(metal_key: &str) -> Process {
    let name = if metal_key.starts_with("silver") {
        "silver-cast"
    } else if metal_key == "wax" {
        "resin"
    } else {
        "gold-cast"
    };
    PROCESSES
        .iter()
        .copied()
        .find(|p| p.name == name)
        .unwrap_or(PROCESSES[0])
}
