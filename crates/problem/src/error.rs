//! Why a problem could not be loaded.

use dsl::ast::Span;
use dsl::diagnostic::Diagnostic;
use dsl::source::FileId;
use engine::Location;
use geometry::GeometryError;

/// The file the labels of a [`ProblemError::Invalid`] point into until the error is placed in a
/// source map: the loader reads one text and does not know its id there.
pub const PROBLEM_FILE: FileId = FileId(0);

/// Why a problem could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ProblemError {
    /// Something wrong in the problem's text: a coded diagnostic whose labels point into the
    /// problem's file as [`PROBLEM_FILE`] ([`problem_diagnostic`] places it in a source map),
    /// and the line and column where it starts.
    #[error("{location}: error[{}]: {}", diagnostic.code, diagnostic.message)]
    Invalid {
        /// Where the primary label starts.
        location: Location,
        /// The message, its code and its labels.
        diagnostic: Box<Diagnostic>,
    },
    /// The object's geometry could not be built.
    #[error("{location}: {source}")]
    Geometry {
        /// The problem file.
        file: String,
        /// The object block whose shape or mesh failed.
        span: Span,
        /// Where that block starts.
        location: Location,
        /// What the geometry said.
        source: Box<GeometryError>,
    },
    /// `--hand` names no library hand.
    #[error("unknown hand `{name}`{hint} (the library has: {known})")]
    UnknownHand {
        /// The name given.
        name: String,
        /// " (did you mean `X`?)" when a library hand is close, else empty.
        hint: String,
        /// The library's hands, comma-separated.
        known: String,
    },
}
