//! Expressions, built by precedence climbing. They arrive flat from pest (operands and
//! operators in a row, see grammar.pest); climbing also enforces that comparisons do not chain
//! and bounds the depth of the tree (a deep tree would overflow the stack of every later
//! walker, and of `drop`).

use pest::iterators::Pair;

use super::super::ast::*;
use super::super::diagnostic::{Diagnostic, Label, Severity, code};
use super::super::grammar::Rule;
use super::{Abort, BResult, Builder, dummy_expr, dummy_ident};

/// Deepest expression tree the parser builds. Deeper input is reported, not built.
pub const MAX_EXPR_DEPTH: usize = 256;

/// The name of the special form `known(ENTITY.SLOT)`.
pub const KNOWN: &str = "known";

/// An expression with the depth of its tree and how it was written at the top.
struct Built {
    e: Expr,
    depth: usize,
    /// An unparenthesized comparison (for "comparisons do not chain").
    bare_cmp: bool,
    /// An unparenthesized range.
    bare_range: bool,
    /// Written in parentheses (so `(a).b` is a member access, not the path `a.b`).
    parens: bool,
}

impl Built {
    fn leaf(e: Expr) -> Built {
        Built {
            e,
            depth: 1,
            bare_cmp: false,
            bare_range: false,
            parens: false,
        }
    }
    fn node(e: Expr, depth: usize) -> Built {
        Built {
            e,
            depth,
            bare_cmp: false,
            bare_range: false,
            parens: false,
        }
    }
}

#[derive(Clone, Copy)]
enum Infix {
    Bin(BinaryOp),
    Range,
}

impl Infix {
    fn bp(self) -> u8 {
        match self {
            Infix::Bin(op) => op.precedence(),
            Infix::Range => 5,
        }
    }
}

const NOT_BP: u8 = 3;
const NEG_BP: u8 = 8;

enum Tok {
    Prefix(UnaryOp, Span),
    Infix(Infix, Span),
    Operand(Built),
}

fn is_comparison(op: BinaryOp) -> bool {
    op.precedence() == 4
}

impl Builder<'_> {
    pub(crate) fn expr(&mut self, p: Pair<'_, Rule>) -> BResult<Expr> {
        Ok(self.expr_built(p, 0)?.e)
    }

    fn expr_built(&mut self, p: Pair<'_, Rule>, rec: usize) -> BResult<Built> {
        let p_span = p.clone();
        let mut toks = Vec::new();
        for q in p.into_inner() {
            let s = self.span(&q);
            let tok = match q.as_rule() {
                Rule::prefix_op if q.as_str() == "-" => Tok::Prefix(UnaryOp::Neg, s),
                Rule::prefix_op => Tok::Prefix(UnaryOp::Not, s),
                Rule::infix_op => {
                    let op = match q.as_str() {
                        "or" => Infix::Bin(BinaryOp::Or),
                        "and" => Infix::Bin(BinaryOp::And),
                        "in" => Infix::Bin(BinaryOp::In),
                        "==" => Infix::Bin(BinaryOp::Eq),
                        "!=" => Infix::Bin(BinaryOp::Ne),
                        "<=" => Infix::Bin(BinaryOp::Le),
                        ">=" => Infix::Bin(BinaryOp::Ge),
                        "<" => Infix::Bin(BinaryOp::Lt),
                        ">" => Infix::Bin(BinaryOp::Gt),
                        ".." => Infix::Range,
                        "+" => Infix::Bin(BinaryOp::Add),
                        "-" => Infix::Bin(BinaryOp::Sub),
                        "*" => Infix::Bin(BinaryOp::Mul),
                        _ => Infix::Bin(BinaryOp::Div),
                    };
                    Tok::Infix(op, s)
                }
                Rule::postfix => Tok::Operand(self.postfix(q, rec + 1)?),
                _ => continue,
            };
            toks.push(tok);
        }
        let at = self.span(&p_span);
        let mut it = toks.into_iter().peekable();
        self.climb(&mut it, 0, rec, at)
    }

    fn too_deep(&mut self, span: Span) -> Abort {
        self.error(
            code::TOO_DEEP,
            span,
            format!("expression nested more than {MAX_EXPR_DEPTH} levels deep"),
            "too deep here",
        );
        if let Some(d) = self.diags.last_mut() {
            d.notes.push(
                "split it into several conditions, or bind parts to names (`x = ...`)".into(),
            );
        }
        Abort
    }

    fn climb(
        &mut self,
        it: &mut std::iter::Peekable<std::vec::IntoIter<Tok>>,
        min_bp: u8,
        rec: usize,
        at: Span,
    ) -> BResult<Built> {
        if rec > MAX_EXPR_DEPTH {
            return Err(self.too_deep(at));
        }
        let mut lhs = match it.next() {
            Some(Tok::Prefix(op, s)) => {
                let bp = if op == UnaryOp::Not { NOT_BP } else { NEG_BP };
                let operand = self.climb(it, bp, rec + 1, s)?;
                let span = s.to(operand.e.span);
                let depth = operand.depth + 1;
                if depth > MAX_EXPR_DEPTH {
                    return Err(self.too_deep(span));
                }
                Built::node(
                    Expr {
                        kind: ExprKind::Unary {
                            op,
                            expr: Box::new(operand.e),
                        },
                        span,
                    },
                    depth,
                )
            }
            Some(Tok::Operand(b)) => b,
            // The grammar puts an operand first and after every operator.
            Some(Tok::Infix(_, s)) => {
                self.error(
                    code::SYNTAX,
                    s,
                    "expected an operand before this operator",
                    "here",
                );
                return Err(Abort);
            }
            None => {
                self.error(code::SYNTAX, at, "expected an operand", "here");
                return Err(Abort);
            }
        };
        loop {
            let (op, op_span) = match it.peek() {
                Some(Tok::Infix(op, s)) if op.bp() > min_bp => (*op, *s),
                _ => break,
            };
            it.next();
            let rhs = self.climb(it, op.bp(), rec + 1, op_span)?;
            let span = lhs.e.span.to(rhs.e.span);
            let depth = lhs.depth.max(rhs.depth) + 1;
            if depth > MAX_EXPR_DEPTH {
                return Err(self.too_deep(span));
            }
            // A chained comparison or range is reported and the item dropped: its tree would
            // only lead the checker to a confusing type error.
            match op {
                Infix::Bin(b) if is_comparison(b) && lhs.bare_cmp => {
                    self.diags.push(
                        Diagnostic::at(
                            Severity::Error,
                            code::CHAINED_COMPARISON,
                            self.file,
                            op_span,
                            "comparisons do not chain",
                            "second comparison",
                        )
                        .with_label(Label::secondary(
                            self.file,
                            lhs.e.span,
                            "this is already a comparison",
                        ))
                        .with_note("write `b in a .. c` for a range test, or join two comparisons with `and`"),
                    );
                    return Err(Abort);
                }
                Infix::Range if lhs.bare_range => {
                    self.error(
                        code::CHAINED_COMPARISON,
                        op_span,
                        "ranges do not chain: `a .. b .. c` has no meaning",
                        "second `..`",
                    );
                    return Err(Abort);
                }
                _ => {}
            }
            let (kind, bare_cmp, bare_range) = match op {
                Infix::Bin(b) => (
                    ExprKind::Binary {
                        op: b,
                        lhs: Box::new(lhs.e),
                        rhs: Box::new(rhs.e),
                    },
                    is_comparison(b),
                    false,
                ),
                Infix::Range => (
                    ExprKind::Range {
                        lo: Box::new(lhs.e),
                        hi: Box::new(rhs.e),
                    },
                    false,
                    true,
                ),
            };
            lhs = Built {
                e: Expr { kind, span },
                depth,
                bare_cmp,
                bare_range,
                parens: false,
            };
        }
        Ok(lhs)
    }

    fn postfix(&mut self, p: Pair<'_, Rule>, rec: usize) -> BResult<Built> {
        let mut inner = p.into_inner();
        let Some(first) = inner.next() else {
            return Err(Abort);
        };
        let mut b = self.primary(first, rec)?;
        for m in inner {
            if m.as_rule() == Rule::index {
                let span = b.e.span.to(self.span(&m));
                let brackets = self.span(&m);
                let Some(q) = m.into_inner().find(|q| q.as_rule() == Rule::expr) else {
                    self.error(
                        code::SYNTAX,
                        brackets,
                        "expected an index between `[` and `]`",
                        "empty index",
                    );
                    return Err(Abort);
                };
                let i = self.expr_built(q, rec + 1)?;
                let depth = b.depth.max(i.depth) + 1;
                if depth > MAX_EXPR_DEPTH {
                    return Err(self.too_deep(span));
                }
                b = Built::node(
                    Expr {
                        kind: ExprKind::Index {
                            base: Box::new(b.e),
                            index: Box::new(i.e),
                        },
                        span,
                    },
                    depth,
                );
                continue;
            }
            let Some(w) = m.clone().into_inner().next() else {
                continue;
            };
            let field = self.ident(&w);
            let span = b.e.span.to(self.span(&m));
            // `a.b .c` is the path `a.b.c`: a path absorbs members unless it was parenthesized.
            if let ExprKind::Path(path) = &mut b.e.kind
                && !b.parens
            {
                path.segments.push(field);
                path.span = span;
                b.e.span = span;
                continue;
            }
            let depth = b.depth + 1;
            if depth > MAX_EXPR_DEPTH {
                return Err(self.too_deep(span));
            }
            b = Built::node(
                Expr {
                    kind: ExprKind::Member {
                        base: Box::new(b.e),
                        field,
                    },
                    span,
                },
                depth,
            );
        }
        Ok(b)
    }

    fn primary(&mut self, p: Pair<'_, Rule>, rec: usize) -> BResult<Built> {
        let span = self.span(&p);
        if rec > MAX_EXPR_DEPTH {
            return Err(self.too_deep(span));
        }
        let leaf = |kind| Built::leaf(Expr { kind, span });
        Ok(match p.as_rule() {
            Rule::quantity => leaf(self.quantity(p)),
            Rule::string => leaf(ExprKind::Str(self.string(&p).value)),
            Rule::boolean => leaf(ExprKind::Bool(p.as_str() == "true")),
            Rule::path => leaf(ExprKind::Path(self.path(&p))),
            Rule::node_num_ref => leaf(ExprKind::Path(self.node_num_ref(p))),
            Rule::paren => {
                let Some(inner) = p.into_inner().find(|q| q.as_rule() == Rule::expr) else {
                    return Err(Abort);
                };
                let mut b = self.expr_built(inner, rec + 1)?;
                b.e.span = span;
                b.bare_cmp = false;
                b.bare_range = false;
                b.parens = true;
                b
            }
            Rule::list => self.list(p, span, rec)?,
            Rule::call => self.call(p, span, rec)?,
            _ => {
                self.error(code::SYNTAX, span, "expected an expression", "here");
                return Err(Abort);
            }
        })
    }

    #[inline(never)]
    fn list(&mut self, p: Pair<'_, Rule>, span: Span, rec: usize) -> BResult<Built> {
        Ok({
            let mut items = Vec::new();
            let mut depth = 0;
            for q in p.into_inner() {
                if q.as_rule() == Rule::expr {
                    let b = self.expr_built(q, rec + 1)?;
                    depth = depth.max(b.depth);
                    items.push(b.e);
                }
            }
            Built::node(
                Expr {
                    kind: ExprKind::List(items),
                    span,
                },
                depth + 1,
            )
        })
    }

    #[inline(never)]
    fn call(&mut self, p: Pair<'_, Rule>, span: Span, rec: usize) -> BResult<Built> {
        Ok({
            let mut func = None;
            let mut args = Vec::new();
            let mut depth = 0;
            for q in p.into_inner() {
                match q.as_rule() {
                    Rule::func_name => func = Some(self.ident(&q)),
                    Rule::arg => {
                        let aspan = self.span(&q);
                        let mut name = None;
                        let mut value = None;
                        for r in q.into_inner() {
                            match r.as_rule() {
                                Rule::arg_name => {
                                    name = r.into_inner().next().map(|w| self.ident(&w));
                                }
                                Rule::expr => {
                                    let b = self.expr_built(r, rec + 1)?;
                                    depth = depth.max(b.depth);
                                    value = Some(b.e);
                                }
                                _ => {}
                            }
                        }
                        args.push(Arg {
                            name,
                            value: value.unwrap_or_else(|| dummy_expr(aspan)),
                            span: aspan,
                        });
                    }
                    _ => {}
                }
            }
            let func = func.unwrap_or_else(|| dummy_ident(span));
            if func.name == KNOWN {
                return self.known(args, span, depth);
            }
            Built::node(
                Expr {
                    kind: ExprKind::Call { func, args },
                    span,
                },
                depth + 1,
            )
        })
    }

    /// `known(ENTITY.SLOT)`, a special form written as a call: it takes exactly one
    /// positional argument (what the argument may be is the checker's business).
    fn known(&mut self, args: Vec<Arg>, span: Span, depth: usize) -> BResult<Built> {
        let mut args = args.into_iter();
        match (args.next(), args.next()) {
            (Some(arg), None) if arg.name.is_none() => Ok(Built::node(
                Expr {
                    kind: ExprKind::Known(Box::new(arg.value)),
                    span,
                },
                depth + 1,
            )),
            (Some(arg), None) => {
                let at = arg.name.map_or(arg.span, |n| n.span);
                self.error(
                    code::ARGUMENTS,
                    at,
                    "`known` takes no argument names: write `known(ENTITY.SLOT)`",
                    "remove the name",
                );
                Err(Abort)
            }
            (None, _) => {
                self.error(
                    code::ARGUMENTS,
                    span,
                    "`known` needs the fact to test: `known(ENTITY.SLOT)`",
                    "no argument",
                );
                Err(Abort)
            }
            (Some(_), Some(second)) => {
                self.error(
                    code::ARGUMENTS,
                    second.span,
                    "`known` tests one fact: write `known(a.b) and known(c.d)` for several",
                    "one too many",
                );
                Err(Abort)
            }
        }
    }

    fn quantity(&mut self, p: Pair<'_, Rule>) -> ExprKind {
        let mut value = 0.0;
        let mut unit = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::number => {
                    let s = self.span(&q);
                    value = match q.as_str().parse::<f64>() {
                        Ok(v) if v.is_finite() => v,
                        _ => {
                            self.error(
                                code::LITERAL_RANGE,
                                s,
                                format!(
                                    "number `{}` is too large to represent",
                                    abbreviate(q.as_str())
                                ),
                                "out of range",
                            );
                            f64::MAX
                        }
                    };
                }
                Rule::unit => unit = Some(self.unit(q)),
                _ => {}
            }
        }
        ExprKind::Number { value, unit }
    }

    fn unit(&mut self, p: Pair<'_, Rule>) -> UnitExpr {
        let span = self.span(&p);
        let mut terms = Vec::new();
        let mut sign: i8 = 1;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::unit_op => sign = if q.as_str() == "/" { -1 } else { 1 },
                Rule::unit_term => {
                    let tspan = self.span(&q);
                    let mut symbol = String::new();
                    let mut exponent: i8 = 1;
                    for r in q.into_inner() {
                        match r.as_rule() {
                            Rule::percent | Rule::unit_word => symbol = r.as_str().to_string(),
                            Rule::unit_exp => match r.as_str().parse::<i8>() {
                                Ok(e) => exponent = e,
                                Err(_) => self.error(
                                    code::LITERAL_RANGE,
                                    self.span(&r),
                                    format!(
                                        "unit exponent `{}` is out of range (-128 .. 127)",
                                        abbreviate(r.as_str())
                                    ),
                                    "out of range",
                                ),
                            },
                            _ => {}
                        }
                    }
                    let exponent = match exponent.checked_mul(sign) {
                        Some(e) => e,
                        None => {
                            self.error(
                                code::LITERAL_RANGE,
                                tspan,
                                "unit exponent is out of range (-128 .. 127)",
                                "out of range",
                            );
                            1
                        }
                    };
                    terms.push(UnitTerm {
                        symbol,
                        exponent,
                        span: tspan,
                    });
                }
                _ => {}
            }
        }
        UnitExpr { terms, span }
    }
}

/// The first characters of a long literal, for messages.
fn abbreviate(s: &str) -> String {
    if s.len() <= 24 {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(20).collect::<String>())
    }
}
