//! Alankar: computational design of traditional Indian jewellery.
//!
//! A design (a piece and the patterns of semantic units on it) becomes one closed,
//! oriented, 2-manifold solid, checked before it is written. The data flow:
//!
//! ```text
//! design ─► units (profiles) ─► pattern (placements) ─► surface (sheet ↔ S(u,v))
//!        ─► solid (2D union, relief, booleans, check) ─► export + report
//! ```
//!
//! ```no_run
//! let design = alankar::design::load(std::path::Path::new("designs/bangle-hearts.toml")).unwrap();
//! let built = alankar::pipeline::build(&design).unwrap();
//! assert!(built.report.checks.manifold);
//! ```

pub mod bodies;
pub mod cluster;
pub mod design;
pub mod element;
pub mod export;
pub mod flat;
pub mod gallery;
pub mod geom;
pub mod import;
pub mod layout;
pub mod manufacture;
pub mod metal;
pub mod pack;
pub mod pattern;
pub mod piece;
pub mod pipeline;
pub mod process;
pub mod render;
pub mod report;
pub mod sheet;
pub mod sketch;
pub mod solid;
pub mod surface;
pub mod units;
