//! Prehensile: a grasp-planning expert system.
//!
//! Given an object, a task and a hand, Prehensile chooses a grasp type from the Cutkosky
//! taxonomy with a rule base written in the grasp language, realises it as a concrete grip,
//! proves the grip stable with mechanical solvers, and explains the choice.
//!
//! The modules form layers; each depends only on those listed before it (see ARCHITECTURE.md):
//! `units`, `dsl` | `mechanics` | `geometry` | `taxonomy`, `engine`, `kb` | `problem`,
//! `builtins` | `planner` | `report` | `repl`, `cli`.

pub mod units;

pub mod dsl;

pub mod geometry;
pub mod mechanics;

pub mod engine;
pub mod kb;
pub mod taxonomy;

pub mod builtins;
pub mod problem;

pub mod evaluation;

pub mod planner;

pub mod report;

pub mod cli;
pub mod repl;
