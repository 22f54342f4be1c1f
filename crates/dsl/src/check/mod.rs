//! The checker: several parsed files checked together (a rule names taxonomy nodes declared in
//! another file, a case names rules and hands from the library).
//!
//! What it reports: unknown taxonomy nodes, taxonomies, slots, builtins, hands, rules, names,
//! units and slot types (with "did you mean"); duplicate names; wrong argument counts and names;
//! taxonomy cycles and unknown parents; mappings between taxonomies that name no node, pair a
//! grasp with a branch or disagree (`mapping.rs`); dimension and type mismatches; out-of-range values;
//! rules without a rationale and items out of place for their file's extension (warnings).
//!
//! What it needs from outside: only the builtins' signatures ([`CheckEnv`]), filled by the
//! engine's registry. Everything else comes from the files themselves.
//!
//! Besides the diagnostics, [`analyze`] returns the resolved [`Symbols`] (taxonomy trees, rule
//! and hand sites, slot schemas) for the layers above.

mod infer;
mod items;
mod mapping;
mod shapes;
mod slot_types;
mod symbols;

pub use infer::{compatible, describe, signature_text};
pub use shapes::shape_signatures;
pub use symbols::{NodeInfo, Site, SlotInfo, Symbols, TaxonomyInfo};

use super::ast::SourceFile;
use super::diagnostic::{self, Diagnostic};
use super::source::{FileId, FileKind};
use super::types::BuiltinSig;

/// What the checker knows beyond the files: the builtins rules may call.
#[derive(Clone, Debug, Default)]
pub struct CheckEnv {
    /// Signatures of the engine's builtins. Calls are checked against these (and against the
    /// language's shapes, `box`, `cylinder`, ...).
    pub builtins: Vec<BuiltinSig>,
    /// Report calls to functions that are neither builtins nor shapes. Off when no registry is
    /// available (then unknown calls are accepted and their results are not typed).
    pub strict_builtins: bool,
}

impl CheckEnv {
    /// No registry: calls to unknown functions are not reported.
    pub fn new() -> CheckEnv {
        CheckEnv::default()
    }

    /// A registry's signatures; calls to anything else are reported.
    pub fn with_builtins(builtins: Vec<BuiltinSig>) -> CheckEnv {
        CheckEnv {
            builtins,
            strict_builtins: true,
        }
    }
}

/// One parsed file to check.
#[derive(Clone, Copy, Debug)]
pub struct CheckInput<'a> {
    pub file: FileId,
    /// From the file's extension: decides which items are in place.
    pub kind: FileKind,
    pub ast: &'a SourceFile,
}

/// Diagnostics and the resolved declarations.
#[derive(Clone, Debug, Default)]
pub struct Analysis {
    /// Sorted by file and position.
    pub diagnostics: Vec<Diagnostic>,
    pub symbols: Symbols,
}

/// Checks files together; returns the diagnostics sorted by file and position. Does not repeat
/// the parser's diagnostics.
pub fn check(files: &[CheckInput<'_>], env: &CheckEnv) -> Vec<Diagnostic> {
    analyze(files, env).diagnostics
}

/// [`check`], also returning the resolved symbol table.
pub fn analyze(files: &[CheckInput<'_>], env: &CheckEnv) -> Analysis {
    let mut diagnostics = Vec::new();
    let symbols = symbols::collect(files, &mut diagnostics);
    items::check_cases_unique(files, &mut diagnostics);
    mapping::check(files, &symbols, &mut diagnostics);
    for f in files {
        items::check_file(f, &symbols, env, &mut diagnostics);
    }
    diagnostic::sort(&mut diagnostics);
    Analysis {
        diagnostics,
        symbols,
    }
}
