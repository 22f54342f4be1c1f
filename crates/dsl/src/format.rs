//! The formatter: one canonical layout, whatever the input's layout, keeping every comment.
//!
//! - 2-space indentation, one property, condition, action, slot or expectation per line, one
//!   blank line between top-level items;
//! - canonical numbers (`2.50` -> `2.5`, `1e3` -> `1000`) and units (`m/s^2`); parentheses only
//!   where precedence needs them;
//! - comments are attached by position: a comment on the same line after a statement stays at the
//!   end of that statement's line; any other comment goes on its own lines before the next
//!   statement (or before the closing `}` / `end` of its block, or at the end of the file). A
//!   comment followed by a blank line keeps the blank line.
//!
//! The result is checked before it is returned: it must parse to the same tree as the input
//! (spans aside) with the same comments, so a formatter bug can never rewrite a file into
//! something else.

use std::fmt;

use super::ast::*;
use super::diagnostic::{Diagnostic, code};
use super::parser::parse;
use super::source::FileId;

/// Indentation unit.
const INDENT: &str = "  ";

/// Longest line before a list is broken one element per line.
const MAX_WIDTH: usize = 100;

/// Formats a file's text. Refuses (returns the diagnostics) when the file has errors.
pub fn format_source(text: &str) -> Result<String, Vec<Diagnostic>> {
    format_file(FileId(0), text)
}

/// [`format_source`] with diagnostics naming `file`.
pub fn format_file(file: FileId, text: &str) -> Result<String, Vec<Diagnostic>> {
    let parsed = parse(file, text);
    if parsed.has_errors() {
        return Err(parsed
            .diagnostics
            .into_iter()
            .filter(Diagnostic::is_error)
            .collect());
    }
    let out = print_with_comments(&parsed.ast, text);
    // Self-check: same tree, same comments.
    let again = parse(file, &out);
    let mut before = parsed.ast.clone();
    let mut after = again.ast.clone();
    let same_comments = before
        .comments
        .iter()
        .map(|c| c.text.trim_end())
        .eq(after.comments.iter().map(|c| c.text.trim_end()));
    before.strip_spans();
    after.strip_spans();
    if again.has_errors() || before != after || !same_comments {
        return Err(vec![
            Diagnostic::error(
                code::SYNTAX,
                "internal error: the formatted text would not mean the same as the input; the file was left unchanged",
            )
            .with_file(file)
            .with_note("please report this with the file"),
        ]);
    }
    Ok(out)
}

/// Prints a tree without comments (spans are ignored): what the formatter prints for it.
pub fn print_file(ast: &SourceFile) -> String {
    let mut p = Printer::new("", &[]);
    p.file(ast);
    p.out
}

/// Prints an expression in canonical form: `object.mass > 2 kg`.
pub fn print_expr(e: &Expr) -> String {
    let mut s = String::new();
    expr(&mut s, e);
    s
}

fn print_with_comments(ast: &SourceFile, text: &str) -> String {
    let mut p = Printer::new(text, &ast.comments);
    p.file(ast);
    p.out
}

struct Printer<'a> {
    out: String,
    text: &'a str,
    comments: &'a [Comment],
    /// The first comment not printed yet.
    next: usize,
    depth: usize,
    /// Position in the source just after the last printed statement (for comment placement).
    anchor_end: usize,
}

impl<'a> Printer<'a> {
    fn new(text: &'a str, comments: &'a [Comment]) -> Printer<'a> {
        Printer {
            out: String::new(),
            text,
            comments,
            next: 0,
            depth: 0,
            anchor_end: 0,
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str(INDENT);
        }
    }

    /// Prints, on their own lines, the comments that start before `pos`.
    fn leading(&mut self, pos: usize) {
        while let Some(c) = self.comments.get(self.next) {
            if c.span.start >= pos {
                break;
            }
            self.next += 1;
            if self.blank_line_before(c.span.start) && !self.at_block_start() {
                self.out.push('\n');
            }
            self.indent();
            self.out.push_str(c.text.trim_end());
            self.out.push('\n');
            if self.blank_line_after(c.span.end) {
                self.out.push('\n');
            }
        }
    }

    /// Whether the source has an empty line between the previous token or comment and `pos`.
    fn blank_line_before(&self, pos: usize) -> bool {
        let before = self.text.get(..pos).unwrap_or("");
        let gap = &before[before.trim_end().len()..];
        gap.matches('\n').count() >= 2 && !before.trim_end().is_empty()
    }

    /// Whether the output is at the start of a file or block, or already after a blank line.
    fn at_block_start(&self) -> bool {
        let last = self.out.trim_end_matches('\n');
        self.out.is_empty()
            || self.out.ends_with("\n\n")
            || last.ends_with('{')
            || last.ends_with('[')
            || last.ends_with("when")
            || last.ends_with("then")
    }

    /// Whether the source has an empty line between `pos` and the next token or comment.
    fn blank_line_after(&self, pos: usize) -> bool {
        let rest = self.text.get(pos..).unwrap_or("");
        let gap = &rest[..rest
            .find(|c: char| !c.is_whitespace())
            .unwrap_or(rest.len())];
        let next = rest[gap.len()..].chars().next();
        gap.matches('\n').count() >= 2 && next.is_some_and(|c| c != '}')
    }

    /// Ends the current line, first appending the comments that follow `end` on the same source
    /// line with only spaces before them.
    fn end_line(&mut self, end: usize) {
        self.end_line_after(end, false);
    }

    /// [`Self::end_line`]; with `comma`, a `,` may stand between `end` and a trailing comment
    /// (a list element).
    fn end_line_after(&mut self, end: usize, comma: bool) {
        let mut pos = end;
        while let Some(c) = self.comments.get(self.next) {
            let mut gap = self.text.get(pos..c.span.start).unwrap_or("x");
            if comma && pos == end {
                gap = gap.trim_start().strip_prefix(',').unwrap_or(gap);
            }
            if c.span.start < pos || gap.contains('\n') || !gap.trim().is_empty() {
                break;
            }
            self.next += 1;
            self.out.push(' ');
            self.out.push_str(c.text.trim_end());
            pos = c.span.end;
            if !c.block {
                break;
            }
        }
        self.out.push('\n');
        self.anchor_end = self.anchor_end.max(end);
    }

    /// One statement on its own line: leading comments, the text, trailing comments.
    fn statement(&mut self, span: Span, text: &str) {
        self.leading(span.start);
        self.indent();
        self.out.push_str(text);
        self.end_line(span.end);
    }

    /// Position of the `{` that follows `pos` in the source (skipping blanks and comments), and
    /// the position just after it; `pos` itself when there is none (printing without source).
    fn brace_after(&self, pos: usize) -> usize {
        let bytes = self.text.as_bytes();
        let mut i = pos;
        loop {
            while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            let Some(c) = self.comment_at(i) else {
                break;
            };
            i = c.span.end;
        }
        if bytes.get(i) == Some(&b'{') {
            i + 1
        } else {
            pos
        }
    }

    /// The comment that starts at `pos`, if any (comments are sorted by position).
    fn comment_at(&self, pos: usize) -> Option<&'a Comment> {
        let i = self.comments.partition_point(|c| c.span.start < pos);
        self.comments.get(i).filter(|c| c.span.start == pos)
    }

    /// The position of the next token after `pos` (skipping blanks and comments).
    fn next_token(&self, pos: usize) -> usize {
        let bytes = self.text.as_bytes();
        let mut i = pos;
        loop {
            while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            match self.comment_at(i) {
                Some(c) => i = c.span.end,
                None => return i,
            }
        }
    }

    /// Prints the closing line of a block at `close` (the position of `}` or `end`): first the
    /// comments still inside the block, one level deeper.
    fn close(&mut self, close: usize, end: usize, word: &str) {
        self.depth += 1;
        self.leading(close);
        self.depth -= 1;
        self.indent();
        self.out.push_str(word);
        self.end_line(end);
    }

    // -----------------------------------------------------------------------------------------

    fn file(&mut self, f: &SourceFile) {
        for (i, item) in f.items.iter().enumerate() {
            if i > 0 {
                self.out.push('\n');
            }
            self.item(item);
        }
        // Comments after the last item.
        if self.next < self.comments.len() && !f.items.is_empty() {
            self.out.push('\n');
        }
        self.leading(usize::MAX);
        // A blank line after the last comment of the file is not kept.
        while self.out.ends_with("\n\n") {
            self.out.pop();
        }
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Taxonomy(t) => self.taxonomy(t),
            Item::Rule(r) => self.rule(r),
            Item::Entity(e) => self.entity(e),
            Item::Slots(s) => self.slots(s),
            Item::Friction(f) => self.friction(f),
            Item::Case(c) => self.case(c),
            // Not printed: the formatter refuses files with errors.
            Item::Error(_) => {}
        }
    }

    /// `HEADER {` ... `}` around `body`, or `HEADER {}` when the body is empty and `empty_braces`.
    fn block(
        &mut self,
        span: Span,
        header: String,
        header_end: usize,
        empty: bool,
        body: impl FnOnce(&mut Self),
    ) {
        self.leading(span.start);
        self.indent();
        self.out.push_str(&header);
        let open = self.brace_after(header_end);
        if empty && !self.has_comments_before(span.end) {
            self.out.push_str(" {}");
            self.end_line(span.end);
            return;
        }
        self.out.push_str(" {");
        self.end_line(open);
        self.depth += 1;
        body(self);
        self.depth -= 1;
        self.close(span.end.saturating_sub(1), span.end, "}");
    }

    fn has_comments_before(&self, pos: usize) -> bool {
        self.comments
            .get(self.next)
            .is_some_and(|c| c.span.start < pos)
    }

    fn taxonomy(&mut self, t: &TaxonomyDecl) {
        let mut h = format!("taxonomy {}", t.name.name);
        let mut end = t.name.span.end;
        if let Some(d) = &t.doc {
            h.push(' ');
            h.push_str(&quote(&d.value));
            end = d.span.end;
        }
        let nodes = &t.nodes;
        self.block(t.span, h, end, nodes.is_empty(), |p| {
            for n in nodes {
                p.node(n);
            }
        });
    }

    fn node(&mut self, n: &NodeDecl) {
        let mut h = String::from(match n.keyword {
            NodeKeyword::Node => "node ",
            NodeKeyword::Grasp => "grasp ",
        });
        h.push_str(&n.name.name);
        let mut end = n.name.span.end;
        if let Some(u) = &n.under {
            h.push_str(" under ");
            h.push_str(&path(u));
            end = end.max(u.span.end);
        }
        if let Some((num, s)) = &n.number {
            h.push_str(&format!(" #{num}"));
            end = end.max(s.end);
        }
        if let Some(l) = &n.label {
            h.push(' ');
            h.push_str(&quote(&l.value));
            end = end.max(l.span.end);
        }
        if n.props.is_empty() && n.children.is_empty() && !self.has_comments_inside(n.span, end) {
            self.statement(n.span, &h);
            return;
        }
        self.block(n.span, h, end, false, |p| {
            for prop in &n.props {
                p.property(prop);
            }
            for c in &n.children {
                p.node(c);
            }
        });
    }

    /// Comments between a header's end and the end of its item (which a braceless print would
    /// move after the item).
    fn has_comments_inside(&self, span: Span, header_end: usize) -> bool {
        self.comments
            .get(self.next)
            .is_some_and(|c| c.span.start >= header_end && c.span.end <= span.end)
    }

    fn property(&mut self, p: &Property) {
        let mut s = p.key.name.clone();
        if let Some(l) = &p.label {
            s.push(' ');
            s.push_str(&l.name);
        }
        if p.colon {
            s.push(':');
        }
        s.push(' ');
        let head_len = s.len();
        expr(&mut s, &p.value);
        if let ExprKind::List(items) = &p.value.kind
            && !items.is_empty()
            && (self.depth * INDENT.len() + s.len() > MAX_WIDTH
                || self.comments_within(p.value.span))
        {
            s.truncate(head_len);
            self.broken_list(p.span, &s, &p.value, items);
            return;
        }
        self.statement(p.span, &s);
    }

    /// Whether a comment starts inside `span`.
    fn comments_within(&self, span: Span) -> bool {
        self.comments
            .iter()
            .skip(self.next)
            .take_while(|c| c.span.start < span.end)
            .any(|c| c.span.start > span.start)
    }

    /// `head[` then one element per line, then `]`: for lists too long for one line.
    fn broken_list(&mut self, span: Span, head: &str, list: &Expr, items: &[Expr]) {
        self.leading(span.start);
        self.indent();
        self.out.push_str(head);
        self.out.push('[');
        self.end_line(list.span.start + 1);
        self.depth += 1;
        for (i, item) in items.iter().enumerate() {
            self.leading(item.span.start);
            self.indent();
            expr(&mut self.out, item);
            if i + 1 < items.len() {
                self.out.push(',');
            }
            self.end_line_after(item.span.end, true);
        }
        self.depth -= 1;
        self.close(list.span.end.saturating_sub(1), span.end, "]");
    }

    fn rule(&mut self, r: &RuleDecl) {
        self.statement(
            Span::new(r.span.start, r.name.span.end),
            &format!("rule {}", r.name.name),
        );
        let mut header_end = r.name.span.end;
        self.depth += 1;
        if let Some(d) = &r.rationale {
            self.statement(d.span, &quote(&d.value));
            header_end = d.span.end;
        }
        if let Some((v, s)) = &r.salience {
            self.statement(*s, &format!("salience {v}"));
            header_end = header_end.max(s.end);
        }
        self.depth -= 1;
        let when = self.next_token(header_end);
        self.depth += 1;
        self.leading(when);
        self.depth -= 1;
        self.statement(Span::new(when, when + 4), "when");
        self.depth += 1;
        let mut last = when + 4;
        for c in &r.conditions {
            let text = condition(c);
            // A condition starting with `-` would continue the previous one (`a` then `-b`
            // reads as `a - b`): parenthesize it.
            let text = if text.starts_with('-') {
                format!("({text})")
            } else {
                text
            };
            self.statement(c.span(), &text);
            last = c.span().end;
        }
        self.depth -= 1;
        let then = self.next_token(last);
        self.depth += 1;
        self.leading(then);
        self.depth -= 1;
        self.statement(Span::new(then, then + 4), "then");
        self.depth += 1;
        for a in &r.actions {
            self.statement(a.span(), &action(a));
        }
        self.depth -= 1;
        self.close(r.span.end.saturating_sub(3), r.span.end, "end");
    }

    fn entity(&mut self, e: &EntityDecl) {
        let mut h = format!("{} {}", e.kind.keyword(), e.name.name);
        let mut end = e.name.span.end;
        if let Some(d) = &e.doc {
            h.push(' ');
            h.push_str(&quote(&d.value));
            end = d.span.end;
        }
        match &e.body {
            None => self.statement(e.span, &h),
            Some(props) => self.block(e.span, h, end, props.is_empty(), |p| {
                for prop in props {
                    p.property(prop);
                }
            }),
        }
    }

    fn slots(&mut self, s: &SlotsDecl) {
        let mut h = format!("slots {}", s.kind.name);
        let mut end = s.kind.span.end;
        if let Some(d) = &s.doc {
            h.push(' ');
            h.push_str(&quote(&d.value));
            end = d.span.end;
        }
        self.block(s.span, h, end, s.slots.is_empty(), |p| {
            for slot in &s.slots {
                let mut t = format!("{}: ", slot.name.name);
                expr(&mut t, &slot.ty);
                if let Some(d) = &slot.doc {
                    t.push(' ');
                    t.push_str(&quote(&d.value));
                }
                p.statement(slot.span, &t);
            }
        });
    }

    fn friction(&mut self, f: &FrictionDecl) {
        let mut h = format!("friction {}", f.name.name);
        let mut end = f.name.span.end;
        if let Some(d) = &f.doc {
            h.push(' ');
            h.push_str(&quote(&d.value));
            end = d.span.end;
        }
        self.block(f.span, h, end, f.pairs.is_empty(), |p| {
            for pair in &f.pairs {
                let mut t = format!("{}, {}: ", pair.a.name, pair.b.name);
                expr(&mut t, &pair.mu);
                p.statement(pair.span, &t);
            }
        });
    }

    fn case(&mut self, c: &CaseDecl) {
        let h = format!("case {}", quote(&c.name.value));
        let empty = c.entities.is_empty() && c.expects.is_empty();
        self.block(c.span, h, c.name.span.end, empty, |p| {
            for e in &c.entities {
                p.entity(e);
            }
            for x in &c.expects {
                p.statement(x.span, &expect(x));
            }
        });
    }
}

// ---------------------------------------------------------------------------------------------
// Statements and expressions as text

fn condition(c: &Condition) -> String {
    let mut s = String::new();
    match c {
        Condition::Test(e) => expr(&mut s, e),
        Condition::Bind { name, value, .. } => {
            s.push_str(&name.name);
            s.push_str(" = ");
            expr(&mut s, value);
        }
        Condition::Exists(x) => {
            if x.negated {
                s.push_str("not ");
            }
            s.push_str("exists ");
            s.push_str(&x.kind.name);
            if let Some(b) = &x.binding {
                s.push(' ');
                s.push_str(&b.name);
            }
            if let Some(f) = &x.filter {
                s.push_str(" where ");
                expr(&mut s, f);
            }
        }
    }
    s
}

fn action(a: &Action) -> String {
    let mut s = String::new();
    match a {
        Action::Derive { target, value, .. } => {
            s.push_str("derive ");
            s.push_str(&path(target));
            s.push_str(" = ");
            expr(&mut s, value);
        }
        Action::Set { target, value, .. } => {
            s.push_str("set ");
            s.push_str(&path(target));
            s.push_str(" = ");
            expr(&mut s, value);
        }
        Action::Suggest { node, cf, .. } => {
            s.push_str("suggest ");
            s.push_str(&path(node));
            s.push_str(" cf ");
            expr(&mut s, cf);
        }
        Action::RuleOut { node, .. } => {
            s.push_str("rule_out ");
            s.push_str(&path(node));
        }
        Action::Note { text, .. } => {
            s.push_str("note ");
            s.push_str(&quote(&text.value));
        }
    }
    s
}

fn expect(x: &Expect) -> String {
    let mut s = String::from("expect ");
    match &x.kind {
        ExpectKind::Grasp(n) => {
            s.push_str("grasp ");
            s.push_str(&path(n));
        }
        ExpectKind::TopK { k, node } => {
            s.push_str(&format!("top {} contains {}", k.0, path(node)));
        }
        ExpectKind::Fired { rule, negated } => {
            if *negated {
                s.push_str("not ");
            }
            s.push_str("fired ");
            s.push_str(&rule.name);
        }
        ExpectKind::Belief { node, range } => {
            s.push_str("belief ");
            s.push_str(&path(node));
            s.push_str(" in ");
            expr(&mut s, range);
        }
        ExpectKind::Excluded { node, negated } => {
            if *negated {
                s.push_str("not ");
            }
            s.push_str("excluded ");
            s.push_str(&path(node));
        }
        ExpectKind::Mentions { text } => {
            s.push_str("explanation mentions ");
            s.push_str(&quote(&text.value));
        }
        ExpectKind::WhyNotMentions { node, text } => {
            s.push_str("why_not ");
            s.push_str(&path(node));
            s.push_str(" mentions ");
            s.push_str(&quote(&text.value));
        }
        ExpectKind::Fact(e) => {
            s.push_str("fact ");
            expr(&mut s, e);
        }
        ExpectKind::Status(i) => {
            s.push_str("status ");
            s.push_str(&i.name);
        }
    }
    s
}

/// `a.b.c`, and `cutkosky#3` for a numbered node.
pub fn path(p: &Path) -> String {
    let mut s = String::new();
    for (i, seg) in p.segments.iter().enumerate() {
        if i > 0 && !seg.name.starts_with('#') {
            s.push('.');
        }
        s.push_str(&seg.name);
    }
    s
}

/// A string literal with its escapes.
pub fn quote(v: &str) -> String {
    let mut s = String::with_capacity(v.len() + 2);
    s.push('"');
    for c in v.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '\n' => s.push_str("\\n"),
            '\t' => s.push_str("\\t"),
            c => s.push(c),
        }
    }
    s.push('"');
    s
}

/// Writes items the way the language writes a list, `[a, b, c]`, each by its `Display`. Values
/// shown in traces and taxonomy attributes print their lists through it, so a list reads the
/// same wherever it appears.
pub fn write_list<W, T>(w: &mut W, items: impl IntoIterator<Item = T>) -> fmt::Result
where
    W: fmt::Write + ?Sized,
    T: fmt::Display,
{
    w.write_char('[')?;
    for (i, x) in items.into_iter().enumerate() {
        if i > 0 {
            w.write_str(", ")?;
        }
        write!(w, "{x}")?;
    }
    w.write_char(']')
}

/// A number as the formatter writes it: the shortest text that reads back as the same `f64`,
/// with an exponent only for very large or very small values.
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn operand(s: &mut String, e: &Expr, parens: bool) {
    if parens {
        s.push('(');
        expr(s, e);
        s.push(')');
    } else {
        expr(s, e);
    }
}

fn expr(s: &mut String, e: &Expr) {
    match &e.kind {
        ExprKind::Number { value, unit } => {
            s.push_str(&number(*value));
            if let Some(u) = unit {
                let text = u.canonical();
                if !text.starts_with('%') {
                    s.push(' ');
                }
                s.push_str(&text);
            }
        }
        ExprKind::Str(v) => s.push_str(&quote(v)),
        ExprKind::Bool(b) => s.push_str(if *b { "true" } else { "false" }),
        ExprKind::Path(p) => s.push_str(&path(p)),
        ExprKind::List(items) => {
            s.push('[');
            for (i, x) in items.iter().enumerate() {
                if i > 0 {
                    s.push_str(", ");
                }
                expr(s, x);
            }
            s.push(']');
        }
        ExprKind::Range { lo, hi } => {
            operand(s, lo, lo.precedence() <= 5);
            s.push_str(" .. ");
            operand(s, hi, hi.precedence() <= 5);
        }
        ExprKind::Unary { op, expr: inner } => match op {
            UnaryOp::Not => {
                s.push_str("not ");
                operand(s, inner, inner.precedence() < 3);
            }
            UnaryOp::Neg => {
                s.push('-');
                operand(s, inner, inner.precedence() < 8);
            }
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let p = op.precedence();
            // Left-associative; comparisons do not chain, so a comparison operand is always
            // parenthesized. An `and` inside an `or` is parenthesized too, for the reader.
            let and_in_or = |x: &Expr| {
                *op == BinaryOp::Or
                    && matches!(
                        x.kind,
                        ExprKind::Binary {
                            op: BinaryOp::And,
                            ..
                        }
                    )
            };
            operand(
                s,
                lhs,
                lhs.precedence() < p || (p == 4 && lhs.precedence() == 4) || and_in_or(lhs),
            );
            s.push(' ');
            s.push_str(op.symbol());
            s.push(' ');
            operand(s, rhs, rhs.precedence() <= p || and_in_or(rhs));
        }
        ExprKind::Call { func, args } => {
            s.push_str(&func.name);
            s.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    s.push_str(", ");
                }
                if let Some(n) = &a.name {
                    s.push_str(&n.name);
                    s.push_str(": ");
                }
                expr(s, &a.value);
            }
            s.push(')');
        }
        ExprKind::Member { base, field } => {
            let bare = matches!(
                base.kind,
                ExprKind::Call { .. }
                    | ExprKind::Known(_)
                    | ExprKind::Index { .. }
                    | ExprKind::List(_)
                    | ExprKind::Member { .. }
                    | ExprKind::Str(_)
                    | ExprKind::Bool(_)
            );
            operand(s, base, !bare);
            s.push('.');
            s.push_str(&field.name);
        }
        ExprKind::Known(arg) => {
            s.push_str("known(");
            expr(s, arg);
            s.push(')');
        }
        // Postfix, as tight as a member: only an operator expression needs parentheses.
        ExprKind::Index { base, index } => {
            operand(s, base, base.precedence() < 9);
            s.push('[');
            expr(s, index);
            s.push(']');
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_canonical_and_exact() {
        for v in [0.5, 2.5, 1000.0, 1e-7, 1.5e300, 0.1 + 0.2, 123456789.125] {
            let s = number(v);
            assert_eq!(s.parse::<f64>().ok(), Some(v), "{s}");
        }
        assert_eq!(number(2.50), "2.5");
        assert_eq!(number(1e3), "1000");
        assert_eq!(number(1e-7), "1e-7");
    }

    #[test]
    fn lists_are_bracketed_and_comma_separated() {
        let mut s = String::new();
        write_list(&mut s, [1, 2, 3]).unwrap();
        assert_eq!(s, "[1, 2, 3]");
        s.clear();
        write_list(&mut s, Vec::<&str>::new()).unwrap();
        assert_eq!(s, "[]");
    }

    #[test]
    fn precedence_follows_the_grammar() {
        let top = |text: &str| {
            crate::parser::parse_expr(FileId(0), text)
                .map(|e| e.precedence())
                .unwrap_or(0)
        };
        assert_eq!(top("a or b"), 1);
        assert_eq!(top("a and b"), 2);
        assert_eq!(top("not a"), 3);
        assert_eq!(top("a < b"), 4);
        assert_eq!(top("x in [1, 2]"), 4);
        assert_eq!(top("1 .. 2"), 5);
        assert_eq!(top("a + b"), 6);
        assert_eq!(top("a * b"), 7);
        assert_eq!(top("-a"), 8);
        assert_eq!(top("f(a)"), 9);
        // The printer's parentheses are where precedence needs them, and only there.
        let printed = crate::parser::parse_expr(FileId(0), "(a + b) * c - (d * e)")
            .map(|e| print_expr(&e))
            .unwrap_or_default();
        assert_eq!(printed, "(a + b) * c - d * e");
    }

    #[test]
    fn quotes_escape() {
        assert_eq!(quote("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
    }
}
