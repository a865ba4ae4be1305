//! The CLI's commands, one file each; [`crate::main`] parses the flags and calls them.

pub(crate) mod assemble;
pub(crate) mod build;
pub(crate) mod check;
pub(crate) mod draw;
pub(crate) mod flat;
pub(crate) mod gallery;
pub(crate) mod pack;
pub(crate) mod sketches;
pub(crate) mod stones;
pub(crate) mod units;
