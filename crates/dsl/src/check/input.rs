//! What the checker reads: the parsed files ([`CheckInput`]) and what it knows beyond them
//! ([`CheckEnv`]).

use super::super::ast::SourceFile;
use super::super::source::{FileId, FileKind};
use super::super::types::BuiltinSig;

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
    /// The file's id in the source map, for diagnostics.
    pub file: FileId,
    /// From the file's extension: decides which items are in place.
    pub kind: FileKind,
    /// Its parsed tree.
    pub ast: &'a SourceFile,
}
