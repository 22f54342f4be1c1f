//! Slot types as written in `slots` blocks (`mass`, `bool`, `list(length)`, `one_of(a, b)`),
//! read into [`Ty`].

use super::super::ast::{Expr, ExprKind};
use super::super::diagnostic::{Diagnostic, Severity, code};
use super::super::source::FileId;
use super::super::suggest::did_you_mean;
use super::super::types::Ty;
use units::Dim;

/// Type names other than dimensions.
const PLAIN: [&str; 6] = ["bool", "symbol", "string", "node", "any", "percent"];
/// Type constructors.
const CONSTRUCTORS: [&str; 3] = ["list", "range", "one_of"];

fn all_names() -> impl Iterator<Item = &'static str> {
    Dim::names().chain(PLAIN).chain(CONSTRUCTORS)
}

/// Reads a slot type, reporting what is not one.
pub fn slot_type(e: &Expr, file: FileId, diags: &mut Vec<Diagnostic>) -> Ty {
    match &e.kind {
        ExprKind::Path(p) if p.segments.len() == 1 => {
            let n = p.segments.first().map_or("", |s| s.name.as_str());
            if let Some(d) = Dim::from_name(n) {
                return Ty::Quantity(d);
            }
            match n {
                "bool" => Ty::Bool,
                "symbol" => Ty::Symbol,
                "string" => Ty::Str,
                "node" => Ty::Node,
                "any" => Ty::Any,
                "percent" => Ty::Quantity(Dim::DIMENSIONLESS),
                _ => {
                    diags.push(
                        Diagnostic::at(
                            Severity::Error,
                            code::UNKNOWN_TYPE,
                            file,
                            e.span,
                            format!("unknown slot type `{n}`"),
                            "not a type",
                        )
                        .with_opt_note(did_you_mean(n, all_names()))
                        .with_note(
                            "types: a dimension (length, mass, force, ...), bool, symbol, string, node, any, list(T), range(T), one_of(a, b, ...)",
                        ),
                    );
                    Ty::Any
                }
            }
        }
        ExprKind::Call { func, args } => {
            let inner = |diags: &mut Vec<Diagnostic>| -> Ty {
                match args.as_slice() {
                    [a] if a.name.is_none() => slot_type(&a.value, file, diags),
                    _ => {
                        diags.push(Diagnostic::at(
                            Severity::Error,
                            code::ARGUMENTS,
                            file,
                            e.span,
                            format!("`{}(T)` takes one type", func.name),
                            "one type expected",
                        ));
                        Ty::Any
                    }
                }
            };
            match func.name.as_str() {
                "list" => Ty::List(Box::new(inner(diags))),
                "range" => Ty::Range(Box::new(inner(diags))),
                "one_of" => {
                    let mut values = Vec::new();
                    for a in args {
                        match &a.value.kind {
                            ExprKind::Path(p) if p.segments.len() == 1 && a.name.is_none() => {
                                let v = p
                                    .segments
                                    .first()
                                    .map_or_else(String::new, |s| s.name.clone());
                                if values.contains(&v) {
                                    diags.push(Diagnostic::at(
                                        Severity::Error,
                                        code::DUPLICATE,
                                        file,
                                        a.value.span,
                                        format!("`{v}` is listed twice"),
                                        "again here",
                                    ));
                                } else {
                                    values.push(v);
                                }
                            }
                            _ => diags.push(Diagnostic::at(
                                Severity::Error,
                                code::UNKNOWN_TYPE,
                                file,
                                a.value.span,
                                "`one_of` lists plain words",
                                "not a word",
                            )),
                        }
                    }
                    Ty::OneOf(values)
                }
                other => {
                    diags.push(
                        Diagnostic::at(
                            Severity::Error,
                            code::UNKNOWN_TYPE,
                            file,
                            func.span,
                            format!("unknown type constructor `{other}`"),
                            "not a type",
                        )
                        .with_opt_note(did_you_mean(other, CONSTRUCTORS)),
                    );
                    Ty::Any
                }
            }
        }
        _ => {
            diags.push(Diagnostic::at(
                Severity::Error,
                code::UNKNOWN_TYPE,
                file,
                e.span,
                "this is not a slot type",
                "expected a type such as `length`, `bool` or `one_of(a, b)`",
            ));
            Ty::Any
        }
    }
}
