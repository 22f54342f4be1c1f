//! The parser: one file's text to a [`SourceFile`] and its diagnostics.
//!
//! pest stops at the first error of a parse, so the file is parsed one top-level item at a time.
//! lexer.rs finds where items start (an item keyword first on its line, outside braces); each
//! item is parsed alone. When one fails, its diagnostic is kept, the item becomes
//! [`Item::Error`], and parsing goes on with the next item, so that one run reports every broken
//! item of a file. An item with an unclosed brace swallows what follows it; then the parser
//! resumes at the next item keyword in column 1 after the error.

use pest::Parser as _;

use super::ast::{Item, SourceFile, Span};
use super::builder::Builder;
use super::diagnostic::{Diagnostic, Severity, code};
use super::grammar::{GraspParser, Rule};
use super::lexer::{self, Boundary};
use super::source::FileId;
use super::syntax_errors::syntax_error;

/// A parsed file: the tree (with `Item::Error` for items that failed) and every diagnostic the
/// parser found. The tree is usable for checking even when there are errors.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// The tree, with `Item::Error` for each item that failed.
    pub ast: SourceFile,
    /// Every syntax error and warning, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Parsed {
    /// True when the parser reported an error (the formatter refuses such files).
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Skips whitespace and comments from `pos`.
fn skip_trivia(text: &str, mut pos: usize) -> usize {
    let bytes = text.as_bytes();
    loop {
        while pos < bytes.len() && (bytes[pos].is_ascii_whitespace()) {
            pos += 1;
        }
        if text.get(pos..).is_some_and(|t| t.starts_with('\u{FEFF}')) {
            pos += '\u{FEFF}'.len_utf8();
            continue;
        }
        if bytes.get(pos) == Some(&b'/') && bytes.get(pos + 1) == Some(&b'/') {
            pos = bytes[pos..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |p| pos + p);
            continue;
        }
        if bytes.get(pos) == Some(&b'/') && bytes.get(pos + 1) == Some(&b'*') {
            pos = text
                .get(pos + 2..)
                .and_then(|t| t.find("*/"))
                .map_or(bytes.len(), |p| pos + 2 + p + 2);
            continue;
        }
        return pos;
    }
}

/// End of the last non-whitespace character before `end`.
fn trim_end(text: &str, start: usize, end: usize) -> usize {
    start + text.get(start..end).map_or(0, |s| s.trim_end().len())
}

/// Parses one file.
pub fn parse(file: FileId, text: &str) -> Parsed {
    let scan = lexer::scan(text);
    let mut diagnostics = Vec::new();
    let mut items = Vec::new();
    if let Some(span) = scan.unterminated_comment {
        diagnostics.push(Diagnostic::at(
            Severity::Error,
            code::UNTERMINATED,
            file,
            span,
            "unterminated block comment",
            "this `/*` has no matching `*/`",
        ));
    }
    // An unterminated block comment hides the rest of the file: the items end where it starts.
    let limit = scan.unterminated_comment.map_or(text.len(), |s| s.start);
    let text_all = text;
    let text = &text_all[..limit];
    let bounds = &scan.boundaries;
    let comment_spans: Vec<Span> = scan.comments.iter().map(|c| c.span).collect();
    let mut pos = 0;
    let mut base_depth = 0;
    let mut next_bound = 0; // index of the first boundary after `pos`
    loop {
        pos = skip_trivia(text, pos);
        if pos >= text.len() {
            break;
        }
        while next_bound < bounds.len() && bounds[next_bound].pos <= pos {
            if bounds[next_bound].pos == pos {
                base_depth = bounds[next_bound].depth;
            }
            next_bound += 1;
        }
        let end_bound = bounds[next_bound..]
            .iter()
            .position(|b| b.depth <= base_depth)
            .map(|i| next_bound + i);
        let end = end_bound
            .map_or(text.len(), |i| bounds[i].pos)
            .min(text.len());
        let outcome = parse_item(file, text, pos, end, &comment_spans);
        match outcome.item {
            Some(item) => {
                diagnostics.extend(outcome.diagnostics);
                items.push(item);
                if let Some(junk) = outcome.trailing_error {
                    items.push(Item::Error(Span::new(
                        junk.start,
                        trim_end(text, junk.start, end),
                    )));
                }
                pos = end;
            }
            None => {
                // Resume at an item keyword in column 1 at or after the error's line, if the
                // failed item holds one (its braces were not closed).
                let resume = outcome.error_pos.and_then(|ep| {
                    let line_start = text
                        .get(..ep)
                        .and_then(|t| t.rfind('\n'))
                        .map_or(0, |i| i + 1);
                    bounds[next_bound..]
                        .iter()
                        .take_while(|b| b.pos < end)
                        .find(|b| b.column0 && b.pos >= line_start && b.pos > pos)
                        .copied()
                });
                let stop = resume.map_or(end, |b: Boundary| b.pos);
                let mut diags = outcome.diagnostics;
                // pest ran into the next item because a brace was not closed: say so, rather
                // than what pest expected at the next item's keyword.
                if let (Some(b), Some(ep)) = (resume, outcome.error_pos)
                    && b.depth > base_depth
                    && b.pos <= ep
                    && let Some(open) = lexer::unclosed_brace(text, pos, b.pos)
                {
                    let at = trim_end(text, pos, b.pos);
                    diags = vec![
                        Diagnostic::at(
                            Severity::Error,
                            code::SYNTAX,
                            file,
                            Span::new(at, at),
                            "unclosed `{`: expected `}` before the next item",
                            "expected `}` here",
                        )
                        .with_label(super::diagnostic::Label::secondary(
                            file,
                            Span::new(open, open + 1),
                            "this `{` is not closed",
                        )),
                    ];
                }
                diagnostics.extend(diags);
                items.push(Item::Error(Span::new(pos, trim_end(text, pos, stop))));
                if let Some(b) = resume {
                    base_depth = b.depth;
                }
                pos = stop;
            }
        }
    }
    if items.is_empty() && scan.unterminated_comment.is_none() {
        let msg = if text_all.trim().is_empty() {
            "file is empty"
        } else {
            "file holds only comments"
        };
        diagnostics.push(
            Diagnostic::warning(code::EMPTY_FILE, msg)
                .with_file(file)
                .with_note("a grasp-language file holds items such as `rule`, `taxonomy`, `object` or `case`"),
        );
    }
    Parsed {
        ast: SourceFile {
            items,
            comments: scan.comments,
            span: Span::new(0, text_all.len()),
        },
        diagnostics,
    }
}

struct ItemOutcome {
    /// `None` when the item failed.
    item: Option<Item>,
    /// Text after a complete item that is not an item (from here to the chunk's end).
    trailing_error: Option<Span>,
    diagnostics: Vec<Diagnostic>,
    /// Where a syntax error was found, for recovery.
    error_pos: Option<usize>,
}

fn parse_item(
    file: FileId,
    text: &str,
    start: usize,
    end: usize,
    comments: &[Span],
) -> ItemOutcome {
    let lexical = lexer::check_item(text, start, end, file);
    if !lexical.is_empty() {
        let error_pos = lexical
            .iter()
            .filter_map(|d| d.primary().map(|l| l.span.start))
            .min();
        return ItemOutcome {
            item: None,
            trailing_error: None,
            diagnostics: lexical,
            error_pos,
        };
    }
    let chunk = &text[start..end];
    match GraspParser::parse(Rule::item_chunk, chunk) {
        Ok(mut pairs) => {
            let Some(pair) = pairs.next() else {
                return ItemOutcome {
                    item: None,
                    trailing_error: None,
                    diagnostics: Vec::new(),
                    error_pos: None,
                };
            };
            build(file, text, start, comments, pair)
        }
        Err(e) => {
            let (d, pos) = syntax_error(&e, text, start, end, file);
            // A complete item followed by something that is not one: keep the item, and report
            // only the rest.
            let only_eoi = matches!(
                &e.variant,
                pest::error::ErrorVariant::ParsingError { positives, .. } if positives == &[Rule::EOI]
            );
            if only_eoi
                && pos > start
                && let Some(prefix) = text.get(start..pos)
                && let Ok(mut pairs) = GraspParser::parse(Rule::item_chunk, prefix)
                && let Some(pair) = pairs.next()
            {
                let mut outcome = build(file, text, start, comments, pair);
                if outcome.item.is_some() {
                    outcome.diagnostics.push(d);
                    outcome.trailing_error = Some(Span::new(pos, end));
                    return outcome;
                }
            }
            ItemOutcome {
                item: None,
                trailing_error: None,
                diagnostics: vec![d],
                error_pos: Some(pos),
            }
        }
    }
}

fn build(
    file: FileId,
    text: &str,
    start: usize,
    comments: &[Span],
    pair: pest::iterators::Pair<'_, Rule>,
) -> ItemOutcome {
    let mut b = Builder::new(file, start, text, comments);
    let item = b.item(pair).ok();
    ItemOutcome {
        item,
        trailing_error: None,
        diagnostics: b.diags,
        error_pos: None,
    }
}

/// Parses a lone expression (for the REPL and for tests). Its spans are offsets into `text`.
pub fn parse_expr(file: FileId, text: &str) -> Result<super::ast::Expr, Vec<Diagnostic>> {
    let lexical = lexer::check_item(text, 0, text.len(), file);
    if !lexical.is_empty() {
        return Err(lexical);
    }
    let mut pairs = match GraspParser::parse(Rule::expr_chunk, text) {
        Ok(p) => p,
        Err(e) => return Err(vec![syntax_error(&e, text, 0, text.len(), file).0]),
    };
    let Some(chunk) = pairs.next() else {
        return Err(Vec::new());
    };
    let comments: Vec<Span> = lexer::scan(text).comments.iter().map(|c| c.span).collect();
    let mut b = Builder::new(file, 0, text, &comments);
    let result = chunk
        .into_inner()
        .find(|p| p.as_rule() == Rule::expr)
        .map(|p| b.expr(p));
    match result {
        Some(Ok(e)) if !b.diags.iter().any(Diagnostic::is_error) => Ok(e),
        _ => Err(b.diags),
    }
}
