//! The reading context of one problem text: the file's name, its line index, the folder mesh
//! paths are relative to, and the knowledge base; it turns spans into errors and provenance.

use std::path::Path;

use dsl::ast::{Property, Span};
use dsl::diagnostic::{Diagnostic, Label, code};
use engine::{LineIndex, Provenance, Value, constant};
use kb::KnowledgeBase;
use units::{Dim, Quantity};

use super::error::{PROBLEM_FILE, ProblemError};

/// Reading context: the file's name, its line index and the folder mesh paths are relative to.
pub(crate) struct Ctx<'a> {
    pub file: &'a str,
    pub lines: &'a LineIndex,
    pub base_dir: Option<&'a Path>,
    pub kb: &'a KnowledgeBase,
}

impl<'a> Ctx<'a> {
    pub fn new(
        file: &'a str,
        lines: &'a LineIndex,
        base_dir: Option<&'a Path>,
        kb: &'a KnowledgeBase,
    ) -> Ctx<'a> {
        Ctx {
            file,
            lines,
            base_dir,
            kb,
        }
    }

    /// A type or value error at `span` (code E0203, as the checker reports a value of the wrong
    /// kind).
    pub fn invalid(&self, span: Span, message: impl Into<String>) -> ProblemError {
        ProblemError::Invalid {
            location: self.lines.locate(span.start),
            diagnostic: Box::new(
                Diagnostic::error(code::TYPE, message).with_label(Label::primary(
                    PROBLEM_FILE,
                    span,
                    String::new(),
                )),
            ),
        }
    }

    pub fn given(&self, span: Span) -> Provenance {
        Provenance::Given {
            location: Some(self.lines.locate(span.start)),
        }
    }

    pub fn value(&self, p: &Property) -> Result<Value, ProblemError> {
        constant(&p.value, self.kb.taxonomies())
            .map_err(|e| self.invalid(e.span, format!("`{}`: {}", p.key.name, e.message)))
    }

    pub fn quantity(&self, p: &Property, dim: Dim, what: &str) -> Result<Quantity, ProblemError> {
        match self.value(p)? {
            Value::Quantity(q) if q.dim == dim => Ok(q),
            other => Err(self.invalid(
                p.value.span,
                format!(
                    "`{}` must be a {what}, got {} ({other})",
                    p.key.name,
                    other.type_name()
                ),
            )),
        }
    }
}

pub(crate) fn lengths3(
    ctx: &Ctx<'_>,
    v: &Value,
    span: Span,
    what: &str,
) -> Result<[f64; 3], ProblemError> {
    let items = v.as_list().unwrap_or(&[]);
    let qs: Vec<f64> = items
        .iter()
        .filter_map(|x| {
            x.as_quantity()
                .filter(|q| q.dim == Dim::LENGTH)
                .map(|q| q.value)
        })
        .collect();
    match qs.as_slice() {
        [x, y, z] if items.len() == 3 => Ok([*x, *y, *z]),
        _ => Err(ctx.invalid(span, format!("{what} must be three lengths [x, y, z]"))),
    }
}

/// Three lengths that are sizes (a box's or an obstacle's): each positive and finite.
pub(crate) fn sizes3(
    ctx: &Ctx<'_>,
    v: &Value,
    span: Span,
    what: &str,
) -> Result<[f64; 3], ProblemError> {
    let size = lengths3(ctx, v, span, what)?;
    if size.iter().all(|s| s.is_finite() && *s > 0.0) {
        Ok(size)
    } else {
        Err(ctx.invalid(
            span,
            format!("{what} must be three positive lengths, got {v}"),
        ))
    }
}
