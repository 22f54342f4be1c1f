//! Constant expressions: the values of fact libraries and problem files (`350 g`,
//! `0 mm .. 85 mm`, `[cutkosky.tripod, cutkosky.thumb_index]`, `rubber`).

use dsl::ast::{BinaryOp, Expr, ExprKind, Span, UnaryOp, literal_quantity};
use taxonomy::Taxonomies;
use units::Quantity;

use super::value::{Name, NodeRef, Value};

/// Why an expression is not a constant, at the span of the offending part.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ConstError {
    /// The offending part of the expression.
    pub span: Span,
    /// What is wrong with it.
    pub message: String,
}

fn fail<T>(span: Span, message: impl Into<String>) -> Result<T, ConstError> {
    Err(ConstError {
        span,
        message: message.into(),
    })
}

/// Evaluates a constant: numbers with units, strings, booleans, bare words (symbols),
/// `taxonomy.node` (nodes), lists, ranges, negation and arithmetic on numbers.
pub fn constant(e: &Expr, taxonomies: &Taxonomies) -> Result<Value, ConstError> {
    match &e.kind {
        ExprKind::Number { value, unit } => match literal_quantity(*value, unit.as_ref()) {
            Ok(q) => Ok(Value::Quantity(q)),
            Err(err) => fail(
                unit.as_ref().map(|u| u.span).unwrap_or(e.span),
                err.to_string(),
            ),
        },
        ExprKind::Str(s) => Ok(Value::Str(Name::from(s.as_str()))),
        ExprKind::Bool(b) => Ok(Value::Bool(*b)),
        ExprKind::Path(p) => {
            let segs: Vec<&str> = p.segments.iter().map(|s| s.name.as_str()).collect();
            match segs.as_slice() {
                [word] => Ok(Value::Symbol(Name::from(*word))),
                [tax, node] => match taxonomies.get(tax) {
                    Some(t) if t.by_name(node).is_some() => {
                        Ok(Value::Node(NodeRef::new(tax, node)))
                    }
                    Some(_) => fail(p.span, format!("taxonomy `{tax}` has no node `{node}`")),
                    None => fail(
                        p.span,
                        format!(
                            "`{}` is not a constant (a node is written TAXONOMY.NODE)",
                            p.dotted()
                        ),
                    ),
                },
                _ => fail(p.span, format!("`{}` is not a constant", p.dotted())),
            }
        }
        ExprKind::List(xs) => {
            let mut out = Vec::with_capacity(xs.len());
            for x in xs {
                out.push(constant(x, taxonomies)?);
            }
            Ok(Value::list(out))
        }
        ExprKind::Range { lo, hi } => {
            let l = constant(lo, taxonomies)?;
            let h = constant(hi, taxonomies)?;
            if let Err(m) = l.compare(&h) {
                return fail(e.span, m.to_string());
            }
            Ok(Value::range(l, h))
        }
        ExprKind::Unary { op, expr } => match (op, constant(expr, taxonomies)?) {
            (UnaryOp::Neg, Value::Quantity(q)) => {
                Ok(Value::Quantity(Quantity::new(-q.value, q.dim)))
            }
            (UnaryOp::Not, Value::Bool(b)) => Ok(Value::Bool(!b)),
            (_, v) => fail(
                e.span,
                format!("cannot apply this operator to a {}", v.type_name()),
            ),
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let l = constant(lhs, taxonomies)?;
            let r = constant(rhs, taxonomies)?;
            let (Value::Quantity(a), Value::Quantity(b)) = (&l, &r) else {
                return fail(e.span, "only numbers combine in a constant");
            };
            let q = match op {
                BinaryOp::Add | BinaryOp::Sub if a.dim != b.dim => {
                    return fail(e.span, format!("cannot combine {} and {}", a.dim, b.dim));
                }
                BinaryOp::Add => Quantity::new(a.value + b.value, a.dim),
                BinaryOp::Sub => Quantity::new(a.value - b.value, a.dim),
                BinaryOp::Mul => Quantity::new(a.value * b.value, a.dim * b.dim),
                BinaryOp::Div if b.value == 0.0 => return fail(rhs.span, "division by zero"),
                BinaryOp::Div => Quantity::new(a.value / b.value, a.dim / b.dim),
                _ => {
                    return fail(
                        e.span,
                        format!("`{}` is not allowed in a constant", op.symbol()),
                    );
                }
            };
            if q.value.is_finite() {
                Ok(Value::Quantity(q))
            } else {
                fail(e.span, "the value is not a finite number")
            }
        }
        ExprKind::Call { func, .. } => fail(
            func.span,
            format!("`{}(...)` is not a value here", func.name),
        ),
        ExprKind::Member { field, .. } => fail(field.span, "not a constant"),
        ExprKind::Known(_) => fail(e.span, "`known(...)` tests a fact: it is not a value here"),
        ExprKind::Index { base, index } => {
            let list = constant(base, taxonomies)?;
            let i = constant(index, taxonomies)?;
            super::eval::element(&list, &i).map_err(|message| ConstError {
                span: index.span,
                message,
            })
        }
    }
}
