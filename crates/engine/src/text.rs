//! Canonical text of expressions (for traces and `why-not`) and "did you mean" hints.

use dsl::ast::{Expr, ExprKind, UnaryOp};
use units::format_number;

/// Binding power of an expression's top operator, loosest lowest (as in the grammar).
fn precedence(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Binary { op, .. } => op.precedence(),
        ExprKind::Range { .. } => 5,
        ExprKind::Unary {
            op: UnaryOp::Not, ..
        } => 3,
        ExprKind::Unary {
            op: UnaryOp::Neg, ..
        } => 8,
        _ => 9,
    }
}

fn wrap(e: &Expr, min: u8) -> String {
    let s = expr_text(e);
    if precedence(e) < min {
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

/// Edit distance counting an adjacent transposition as one edit (optimal string alignment).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for (i, row) in d.chunks_mut(w).enumerate() {
        if let Some(first) = row.first_mut() {
            *first = i;
        }
    }
    for (j, cell) in d.iter_mut().take(w).enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

/// The closest candidate within a third of the word's length, if any.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_hints() {
        assert_eq!(closest("atna", ["atan", "abs", "max"]), Some("atan"));
        assert_eq!(closest("zzz", ["atan", "abs"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("ab", "ba"), 1);
    }
}
