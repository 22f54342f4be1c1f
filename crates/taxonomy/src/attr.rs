//! Attribute values of taxonomy nodes (`side: power`, `thumb: abducted`, `fingers: 3`).

use std::fmt;

use serde::{Serialize, Serializer};

use dsl::ast::{Expr, ExprKind, UnaryOp, literal_quantity};
use dsl::format::write_list;
use units::{Quantity, format_number};

/// A constant attribute value. Anything richer than a literal keeps its source shape as text.
#[derive(Clone, Debug, PartialEq)]
pub enum AttrValue {
    /// A bare word or dotted name: `power`, `cutkosky.precision`.
    Symbol(String),
    /// A string literal, unquoted.
    Str(String),
    /// `true` or `false`.
    Bool(bool),
    /// A number with its unit, in SI.
    Number(Quantity),
    /// `[a, b]`, each element read the same way.
    List(Vec<AttrValue>),
    /// An expression that is not a literal, kept as a readable summary.
    Other(String),
}

impl AttrValue {
    /// Reads a literal from the syntax tree.
    pub fn from_expr(expr: &Expr) -> AttrValue {
        match &expr.kind {
            ExprKind::Path(p) => AttrValue::Symbol(p.dotted()),
            ExprKind::Str(s) => AttrValue::Str(s.clone()),
            ExprKind::Bool(b) => AttrValue::Bool(*b),
            ExprKind::Number { value, unit } => match literal_quantity(*value, unit.as_ref()) {
                Ok(q) => AttrValue::Number(q),
                Err(_) => AttrValue::Other(format_number(*value, 6)),
            },
            ExprKind::Unary {
                op: UnaryOp::Neg,
                expr: inner,
            } => match AttrValue::from_expr(inner) {
                AttrValue::Number(q) => AttrValue::Number(Quantity::new(-q.value, q.dim)),
                other => AttrValue::Other(format!("-{other}")),
            },
            ExprKind::List(xs) => AttrValue::List(xs.iter().map(AttrValue::from_expr).collect()),
            _ => AttrValue::Other("(expression)".to_string()),
        }
    }
}

impl fmt::Display for AttrValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AttrValue::Symbol(s) | AttrValue::Other(s) => f.write_str(s),
            AttrValue::Str(s) => write!(f, "{s:?}"),
            AttrValue::Bool(b) => write!(f, "{b}"),
            AttrValue::Number(q) => write!(f, "{q}"),
            AttrValue::List(xs) => write_list(f, xs),
        }
    }
}

impl Serialize for AttrValue {
    /// Symbols and strings as JSON strings, numbers in SI, lists as arrays.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            AttrValue::Symbol(x) | AttrValue::Str(x) | AttrValue::Other(x) => s.serialize_str(x),
            AttrValue::Bool(b) => s.serialize_bool(*b),
            AttrValue::Number(q) => s.serialize_f64(q.value),
            AttrValue::List(xs) => xs.serialize(s),
        }
    }
}
