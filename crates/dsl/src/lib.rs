//! The grasp language: grammar (pest), typed syntax tree with spans, parser, checker,
//! formatter and diagnostics. The bottom layer: depends only on `units`.
//!
//! - [`parser::parse`]: text to [`ast::SourceFile`] plus diagnostics, recovering item by item;
//! - [`check::check`]: several parsed files checked together against a [`check::CheckEnv`];
//! - [`format::format_source`]: canonical, lossless formatting;
//! - [`diagnostic`]: findings with stable codes, rendered like a compiler's;
//! - [`source`]: files, line/column lookup, decoding of raw bytes;
//! - [`workspace`]: the file-system side used by `prehensile check` and `prehensile fmt`.

#![warn(missing_docs)]

pub mod ast;
mod builder;
pub mod check;
pub mod diagnostic;
pub mod format;
mod grammar;
pub mod lexer;
pub mod parser;
pub mod source;
pub mod suggest;
mod syntax_errors;
pub mod types;
pub mod workspace;

pub use builder::expr::MAX_EXPR_DEPTH;
pub use format::{format_file, format_source};
pub use parser::{Parsed, parse};
