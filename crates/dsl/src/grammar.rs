//! The pest parser generated from grammar.pest. Its `Rule` names are what pest reports in errors;
//! syntax_errors.rs turns them into words.

#![allow(missing_docs)]

#[derive(pest_derive::Parser)]
#[grammar = "grammar.pest"]
pub struct GraspParser;
