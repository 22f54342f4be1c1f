//! Canonical text of expressions (for traces and `why-not`).

use dsl::ast::{Expr, ExprKind, UnaryOp};
use units::format_number;

fn wrap(e: &Expr, min: u8) -> String {
    let s = expr_text(e);
    if e.precedence() < min {
        format!("({s})")
    } else {
        s
    }
}

/// Prints an expression canonically: `task.dexterity > 75%`, `2 * atan(hand.friction)`.
pub fn expr_text(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number { value, unit } => {
            let n = format_number(*value, 12);
            match unit {
                None => n,
                Some(u) => {
                    let c = u.canonical();
                    if c == "%" {
                        format!("{n}%")
                    } else {
                        format!("{n} {c}")
                    }
                }
            }
        }
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Path(p) => p.dotted(),
        ExprKind::List(xs) => {
            let items: Vec<String> = xs.iter().map(expr_text).collect();
            format!("[{}]", items.join(", "))
        }
        ExprKind::Range { lo, hi } => format!("{} .. {}", wrap(lo, 6), wrap(hi, 6)),
        ExprKind::Unary { op, expr } => match op {
            UnaryOp::Neg => format!("-{}", wrap(expr, 8)),
            UnaryOp::Not => format!("not {}", wrap(expr, 3)),
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let p = op.precedence();
            // Left-associative: the right operand needs parentheses at equal precedence.
            format!("{} {} {}", wrap(lhs, p), op.symbol(), wrap(rhs, p + 1))
        }
        ExprKind::Call { func, args } => {
            let a: Vec<String> = args
                .iter()
                .map(|a| match &a.name {
                    Some(n) => format!("{}: {}", n.name, expr_text(&a.value)),
                    None => expr_text(&a.value),
                })
                .collect();
            format!("{}({})", func.name, a.join(", "))
        }
        ExprKind::Member { base, field } => format!("{}.{}", wrap(base, 9), field.name),
        ExprKind::Known(arg) => format!("known({})", expr_text(arg)),
        ExprKind::Index { base, index } => format!("{}[{}]", wrap(base, 9), expr_text(index)),
    }
}
