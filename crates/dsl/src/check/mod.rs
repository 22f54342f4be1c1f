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
mod input;
mod items;
mod mapping;
mod shapes;
mod slot_types;
mod symbols;

pub use infer::{compatible, describe, signature_text};
pub use input::{CheckEnv, CheckInput};
pub use shapes::shape_signatures;
pub use symbols::{NodeInfo, Site, SlotInfo, Symbols, TaxonomyInfo};

use super::diagnostic::{self, Diagnostic};

/// Diagnostics and the resolved declarations.
#[derive(Clone, Debug, Default)]
pub struct Analysis {
    /// Sorted by file and position.
    pub diagnostics: Vec<Diagnostic>,
    /// The declarations the files make, resolved.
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
