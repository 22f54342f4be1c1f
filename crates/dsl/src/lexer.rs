//! A cheap scanner that runs before pest. It knows only comments, strings, brackets and the
//! words that start top-level items, which is enough to
//! - collect every comment (the grammar skips them silently, so that they never appear in an
//!   error message, and the formatter gets them from here);
//! - find where items start, so that the parser can take the file one item at a time and
//!   recover from a broken one;
//! - refuse input that would make the recursive parser or the tree walkers overflow the stack
//!   (brackets nested too deeply) or use unbounded memory (absurdly long expressions), and
//!   report unterminated strings and comments and unknown escapes precisely.

use super::ast::{Comment, Span};
use super::diagnostic::{Diagnostic, Severity, code};
use super::source::FileId;

/// Deepest bracket nesting (`(`, `[`, `{` together) one item may have.
pub const MAX_NESTING: usize = 64;

/// Most operators one item may hold. Far above anything a person writes; it bounds the memory
/// the parser spends on a pathological input (a 5 MB `1+1+1+...`).
pub const MAX_OPERATORS: usize = 20_000;

/// The keywords of the language (docs/LANGUAGE.md), which cannot be names.
pub const KEYWORDS: [&str; 31] = [
    "rule", "when", "then", "end", "taxonomy", "node", "grasp", "object", "task", "hand", "scene",
    "material", "slots", "friction", "case", "expect", "and", "or", "not", "in", "exists", "where",
    "true", "false", "suggest", "cf", "rule_out", "derive", "set", "note", "salience",
];

/// Whether `w` is a keyword.
pub fn is_keyword(w: &str) -> bool {
    KEYWORDS.contains(&w)
}

/// The keywords that start a top-level item.
pub const ITEM_KEYWORDS: [&str; 10] = [
    "rule", "taxonomy", "object", "task", "hand", "scene", "material", "slots", "friction", "case",
];

/// A place where a top-level item may start: an item keyword first on its line, followed by a
/// name or a string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Boundary {
    /// Byte offset of the keyword.
    pub pos: usize,
    /// Brace depth before the keyword.
    pub depth: usize,
    /// The keyword is in column 1 (no indentation).
    pub column0: bool,
}

/// What the file-wide scan found.
#[derive(Debug, Default)]
pub struct Scan {
    /// Every comment, in source order.
    pub comments: Vec<Comment>,
    /// Where items may start, in source order.
    pub boundaries: Vec<Boundary>,
    /// An unterminated block comment (which swallows the rest of the file).
    pub unterminated_comment: Option<Span>,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// End of the string literal starting at `start` (a `"`): just after the closing quote, or at
/// the end of the line when there is none. Also returns whether it was terminated.
fn string_end(bytes: &[u8], start: usize) -> (usize, bool) {
    let mut i = start + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => return (i + 1, true),
            b'\\' => i += 2,
            b'\n' | b'\r' => return (i, false),
            _ => i += 1,
        }
    }
    (bytes.len(), false)
}

/// End of the block comment starting at `start` (`/*`), and whether it was terminated.
fn block_comment_end(text: &str, start: usize) -> (usize, bool) {
    match text.get(start + 2..).and_then(|rest| rest.find("*/")) {
        Some(off) => (start + 2 + off + 2, true),
        None => (text.len(), false),
    }
}

fn line_comment_end(bytes: &[u8], start: usize) -> usize {
    bytes[start..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |p| start + p)
}

/// Whether an item's name (or a case's string) follows an item keyword ending at `i`, on the same
/// line: `object mug`, `case "x"`. Not `object.mass`, `hand in xs`, or `task` alone on its line,
/// which are conditions of a rule.
fn names_follow(bytes: &[u8], i: usize, keyword: &str) -> bool {
    // Only the entity keywords also start paths (`hand in xs` is a condition); after `slots` any
    // word is a kind.
    let path_head = matches!(keyword, "object" | "task" | "hand" | "scene");
    let mut j = i;
    while j < bytes.len() && matches!(bytes[j], b' ' | b'\t') {
        j += 1;
    }
    if j == i {
        return false;
    }
    match bytes.get(j) {
        Some(b'"') => true,
        Some(&b) if is_ident_start(b) => {
            let mut k = j;
            while k < bytes.len() && is_ident_char(bytes[k]) {
                k += 1;
            }
            !(path_head && matches!(&bytes[j..k], b"and" | b"or" | b"in"))
        }
        _ => false,
    }
}

/// Scans the whole file once: comments and item boundaries.
pub fn scan(text: &str) -> Scan {
    let bytes = text.as_bytes();
    let mut out = Scan::default();
    let mut i = 0;
    let mut depth: usize = 0;
    let mut line_start = true;
    let mut line_begin = 0;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'\n' => {
                line_start = true;
                i += 1;
                line_begin = i;
            }
            b' ' | b'\t' | b'\r' => i += 1,
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                let end = line_comment_end(bytes, i);
                out.comments.push(Comment {
                    text: text[i..end].trim_end_matches('\r').to_string(),
                    span: Span::new(i, end),
                    block: false,
                });
                i = end;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let (end, closed) = block_comment_end(text, i);
                out.comments.push(Comment {
                    text: text[i..end].to_string(),
                    span: Span::new(i, end),
                    block: true,
                });
                if !closed {
                    out.unterminated_comment = Some(Span::new(i, i + 2));
                }
                line_start = false;
                i = end;
            }
            b'"' => {
                i = string_end(bytes, i).0;
                line_start = false;
            }
            b'{' => {
                depth += 1;
                line_start = false;
                i += 1;
            }
            b'}' => {
                depth = depth.saturating_sub(1);
                line_start = false;
                i += 1;
            }
            b if is_ident_start(b) => {
                let start = i;
                while i < bytes.len() && is_ident_char(bytes[i]) {
                    i += 1;
                }
                let word = &text[start..i];
                if line_start && ITEM_KEYWORDS.contains(&word) && names_follow(bytes, i, word) {
                    out.boundaries.push(Boundary {
                        pos: start,
                        depth,
                        column0: start == line_begin,
                    });
                }
                line_start = false;
            }
            _ => {
                line_start = false;
                i += 1;
            }
        }
    }
    out
}

/// The position of the last `{` in `start..end` that is not closed there (outside strings and
/// comments).
pub fn unclosed_brace(text: &str, start: usize, end: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let end = end.min(bytes.len());
    let mut open = Vec::new();
    let mut i = start;
    while i < end {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => i = line_comment_end(bytes, i),
            b'/' if bytes.get(i + 1) == Some(&b'*') => i = block_comment_end(text, i).0,
            b'"' => i = string_end(bytes, i).0,
            b'{' => {
                open.push(i);
                i += 1;
            }
            b'}' => {
                open.pop();
                i += 1;
            }
            _ => i += 1,
        }
    }
    open.last().copied()
}

/// Checks one item's text (`start..end` of the file) for what pest should not see: unterminated
/// strings, unknown escapes, brackets nested deeper than [`MAX_NESTING`], more than
/// [`MAX_OPERATORS`] operators. Returns the diagnostics; an item with any is not parsed.
pub fn check_item(text: &str, start: usize, end: usize, file: FileId) -> Vec<Diagnostic> {
    let bytes = text.as_bytes();
    let end = end.min(bytes.len());
    let mut diags = Vec::new();
    let mut i = start;
    let mut depth = 0usize;
    let mut ops = 0usize;
    let mut deep_reported = false;
    while i < end {
        let b = bytes[i];
        match b {
            b'/' if bytes.get(i + 1) == Some(&b'/') => i = line_comment_end(bytes, i),
            b'/' if bytes.get(i + 1) == Some(&b'*') => i = block_comment_end(text, i).0,
            b'"' => {
                let (e, closed) = string_end(bytes, i);
                if !closed {
                    diags.push(Diagnostic::at(
                        Severity::Error,
                        code::UNTERMINATED,
                        file,
                        Span::new(i, i + 1),
                        "unterminated string",
                        "this string has no closing `\"` on its line",
                    ));
                }
                let mut k = i + 1;
                while k + 1 < e {
                    if bytes[k] == b'\\' {
                        let esc = bytes[k + 1];
                        if !matches!(esc, b'"' | b'\\' | b'n' | b't') {
                            let shown = text
                                .get(k..)
                                .and_then(|s| s.chars().nth(1))
                                .map_or_else(String::new, |c| c.to_string());
                            let len = 1 + shown.len().max(1);
                            diags.push(
                                Diagnostic::at(
                                    Severity::Error,
                                    code::BAD_ESCAPE,
                                    file,
                                    Span::new(k, (k + len).min(e)),
                                    format!("unknown escape `\\{shown}` in a string"),
                                    "unknown escape",
                                )
                                .with_note(
                                    "the escapes are \\\" \\\\ \\n and \\t; write \\\\ for a backslash",
                                ),
                            );
                        }
                        k += 2;
                    } else {
                        k += 1;
                    }
                }
                i = e;
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING && !deep_reported {
                    deep_reported = true;
                    diags.push(
                        Diagnostic::at(
                            Severity::Error,
                            code::TOO_DEEP,
                            file,
                            Span::new(i, i + 1),
                            format!("brackets nested more than {MAX_NESTING} levels deep"),
                            "too deep here",
                        )
                        .with_note(
                            "split the expression with a binding (`x = ...`) or flatten the block",
                        ),
                    );
                }
                i += 1;
            }
            b')' | b']' | b'}' => {
                depth = depth.saturating_sub(1);
                i += 1;
            }
            b'+' | b'-' | b'*' | b'/' | b'<' | b'>' => {
                ops += 1;
                i += 1;
            }
            b if is_ident_start(b) => {
                let s = i;
                while i < end && is_ident_char(bytes[i]) {
                    i += 1;
                }
                if matches!(&text[s..i], "and" | "or" | "not") {
                    ops += 1;
                }
            }
            _ => i += 1,
        }
    }
    if ops > MAX_OPERATORS {
        diags.push(
            Diagnostic::at(
                Severity::Error,
                code::TOO_DEEP,
                file,
                Span::new(start, start),
                format!("this item has {ops} operators; the limit is {MAX_OPERATORS}"),
                "in this item",
            )
            .with_note("split long expressions into several conditions or bindings"),
        );
    }
    diags
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_and_boundaries() {
        let text = "// head\nrule a \"x\" when /* c */ then end\n  task.x\ntaxonomy t {\n  node n {}\n}\ncase \"c\" {\n hand h\n}\n";
        let s = scan(text);
        assert_eq!(s.comments.len(), 2);
        assert_eq!(s.comments[0].text, "// head");
        assert!(s.comments[1].block);
        let kinds: Vec<(&str, usize)> = s
            .boundaries
            .iter()
            .map(|b| (&text[b.pos..b.pos + 4], b.depth))
            .collect();
        // `task.x` is not an item start; `hand h` inside the case is one at depth 1.
        assert_eq!(
            kinds,
            vec![("rule", 0), ("taxo", 0), ("case", 0), ("hand", 1)]
        );
    }

    #[test]
    fn strings_hide_keywords_and_comments() {
        let text = "rule a \"// not\nrule b\" when then end";
        let s = scan(text);
        // The string ends at the line end (unterminated), so `rule b` starts a line.
        assert!(s.comments.is_empty());
        assert_eq!(s.boundaries.len(), 2);
    }

    #[test]
    fn deep_nesting_is_refused() {
        let text = format!(
            "rule a when {}x{} then end",
            "(".repeat(100),
            ")".repeat(100)
        );
        let d = check_item(&text, 0, text.len(), FileId(0));
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, code::TOO_DEEP);
    }

    #[test]
    fn bad_escape_and_unterminated_string() {
        let text = "rule a \"bad \\q\" when x == \"open\nthen end";
        let d = check_item(text, 0, text.len(), FileId(0));
        let codes: Vec<&str> = d.iter().map(|d| d.code).collect();
        assert_eq!(codes, vec![code::BAD_ESCAPE, code::UNTERMINATED]);
    }
}
