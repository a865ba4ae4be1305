#![warn(unreachable_pub)]
//! Alankar: computational design of traditional Indian jewellery.
//!
//! A design (a piece and the patterns of semantic units on it) becomes one closed,
//! oriented, 2-manifold solid, checked before it is written. The data flow:
//!
//! ```text
//! design ─► layout (every element placed) ─► sheet (reliefs in 2D) ─► bodies (beads…)
//!        ─► solid (on the face, or by the kernel) ─► finish ─► check ─► export + report
//! ```
//!
//! A design built, measured and drawn (a plain 2-6 bangle with 12 embossed hearts):
//!
//! ```
//! let text = r#"
//! [piece]
//! kind = "bangle"
//! size = "2-6"
//! width_mm = 8
//! thickness_mm = 1.4
//!
//! [[pattern]]
//! unit = { name = "heart", size_mm = 3 }
//! layout = "grid"
//! around = 12
//! across = 1
//! operation = "emboss"
//! height_mm = 0.3
//! "#;
//! let design = alankar::design::parse(text, "bangle.toml").expect("a valid design");
//! let built = alankar::pipeline::build(&design).expect("it builds");
//! assert!(built.report.checks.is_valid() && built.report.checks.shells == 1);
//! assert_eq!(built.report.features.emboss, 12);
//! // The bore is the 2-6 size, 60.325 mm, never undersized.
//! let bore = built.report.inner_diameter_mm;
//! assert!((60.325..60.325 + 0.02).contains(&bore), "{bore}");
//! let picture = alankar::render::render(&built.mesh, &alankar::render::Options::square(64))
//!     .expect("drawn");
//! assert_eq!((picture.width, picture.height), (64, 64));
//! ```

// The stages and what a program uses, each a public module; the rest is the crate's own.
pub mod assembly;
mod bodies;
pub mod check;
pub mod cluster;
pub mod design;
pub mod element;
pub mod export;
mod finish;
pub mod flat;
pub mod gallery;
mod geom;
mod hash;
pub mod import;
mod input;
pub mod layout;
mod manufacture;
pub mod mesh;
pub mod metal;
pub mod pack;
mod pattern;
pub mod piece;
pub mod pipeline;
mod process;
pub mod render;
pub mod report;
pub mod sheet;
pub mod sketch;
mod solid;
pub mod stone;
pub mod surface;
pub mod units;
pub mod wire;

pub use check::{check, MeshChecks};
pub use design::{load, parse, Design, DesignError};
pub use geom::{Outline, Tolerance};
pub use input::InputError;
pub use mesh::Mesh;
pub use pipeline::{build, BuildError, Built};
pub use report::Report;
