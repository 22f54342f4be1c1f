//! Prehensile: a grasp-planning expert system.
//!
//! Given an object, a task and a hand, Prehensile chooses a grasp type from the Cutkosky
//! taxonomy with a rule base written in the grasp language, realises it as a concrete grip,
//! proves the grip stable with mechanical solvers, and explains the choice.
//!
//! Each layer is a crate of the workspace (see ARCHITECTURE.md), re-exported here under its
//! name, so `prehensile::planner::plan` is `prehensile_planner::plan`. This crate adds the
//! command line (`cli`) and the interactive session (`repl`).
//!
//! The README's library example (`tests/readme.rs` checks that the two stay the same):
//!
//! ```rust
//! use std::path::Path;
//! use prehensile::{builtins::registry, kb::KnowledgeBase, planner, problem::LoadOptions};
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let kb = KnowledgeBase::embedded(&registry())?;
//!     let plan = planner::plan_file(Path::new("examples/mug.grasp"), &kb, &LoadOptions::default())?;
//!     println!("{}", plan.to_json()?);
//!     Ok(())
//! }
//! ```

pub use builtins;
pub use dsl;
pub use engine;
pub use evaluation;
pub use geometry;
pub use kb;
pub use lsp;
pub use mechanics;
pub use planner;
pub use problem;
pub use report;
pub use taxonomy;
pub use units;

pub mod cli;
pub mod repl;
