//! Positions and words in a file's text: byte offsets to LSP positions (lines and UTF-16 code
//! units) and back, and a tolerant scanner that finds the dotted words, numbers and strings of any
//! text, finished or not, so that hover, definitions and completion work on a file the parser
//! cannot read.

use dsl::ast::Span;
use lsp_types::{Position, Range};

/// The start of each line of a text, for converting offsets to LSP positions.
#[derive(Clone, Debug, Default)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The line starts of `text`.
    pub fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    /// The LSP position of byte `offset` (clamped to the text and to a character boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let offset = floor_boundary(text, offset.min(text.len()));
        let line = self
            .starts
            .partition_point(|s| *s <= offset)
            .saturating_sub(1);
        let start = self.starts.get(line).copied().unwrap_or(0);
        let col: usize = text
            .get(start..offset)
            .map_or(0, |s| s.chars().map(char::len_utf16).sum());
        Position::new(to_u32(line), to_u32(col))
    }

    /// The LSP range of a span.
    pub fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start),
            self.position(text, span.end.max(span.start)),
        )
    }

    /// The byte offset of an LSP position: a column past the line's end is the line's end, a
    /// line past the text's end is the text's end.
    pub fn offset(&self, text: &str, pos: Position) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else {
            return text.len();
        };
        let end = self
            .starts
            .get(pos.line as usize + 1)
            .map_or(text.len(), |e| e.saturating_sub(1));
        let line = text.get(start..end.max(start)).unwrap_or("");
        let mut units = 0usize;
        for (i, c) in line.char_indices() {
            if units >= pos.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        start + line.len()
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The largest character boundary at or before `offset`.
pub fn floor_boundary(text: &str, mut offset: usize) -> usize {
    offset = offset.min(text.len());
    while offset > 0 && !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    /// A word or dotted word: `object.mass`, `cutkosky#3`, `when`.
    Word,
    /// A number as written: `350`, `2.5e3`.
    Number,
    /// A string literal, quotes included.
    Str,
    /// Any other character: `(`, `:`, `{`, `%`.
    Punct,
}

/// One token of a text.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Where it is.
    pub span: Span,
    /// Whether only spaces or tabs stand between it and the token before it.
    pub same_line: bool,
}

impl Token {
    /// The token's text in `text` (empty when the span does not fit).
    pub fn text<'a>(&self, text: &'a str) -> &'a str {
        text.get(self.span.start..self.span.end).unwrap_or("")
    }
}

fn is_word_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_word_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The tokens of `text`, comments skipped. Never fails: an unfinished string or comment runs to
/// the end of its line or of the text.
pub fn tokens(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let mut same_line = false;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' {
            same_line = false;
            i += 1;
            continue;
        }
        if b == b' ' || b == b'\t' || b == b'\r' {
            i += 1;
            continue;
        }
        if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if b == b'/' && bytes.get(i + 1) == Some(&b'*') {
            i += 2;
            while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/')) {
                if bytes[i] == b'\n' {
                    same_line = false;
                }
                i += 1;
            }
            i = (i + 2).min(bytes.len());
            continue;
        }
        let start = i;
        let kind = if b == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(bytes.len());
            TokenKind::Str
        } else if is_word_start(b) {
            i = word_end(bytes, i);
            TokenKind::Word
        } else if b.is_ascii_digit() {
            i = number_end(bytes, i);
            TokenKind::Number
        } else {
            // One character, whole (a non-ASCII character is one token).
            i += text[i..].chars().next().map_or(1, char::len_utf8);
            TokenKind::Punct
        };
        let end = floor_boundary(text, i.min(bytes.len()));
        out.push(Token {
            kind,
            span: Span::new(start, end.max(start)),
            same_line,
        });
        same_line = true;
        i = end.max(start + 1);
    }
    out
}

/// The end of a dotted word starting at `i`: segments joined by single dots, and `#digits`.
fn word_end(bytes: &[u8], mut i: usize) -> usize {
    loop {
        while i < bytes.len() && is_word_char(bytes[i]) {
            i += 1;
        }
        match (bytes.get(i), bytes.get(i + 1)) {
            (Some(b'.'), Some(&n)) if is_word_start(n) => i += 1,
            (Some(b'#'), Some(&n)) if n.is_ascii_digit() => {
                i += 1;
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
                return i;
            }
            _ => return i,
        }
    }
}

fn number_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
    }
    if bytes.get(i) == Some(&b'.') && bytes.get(i + 1).is_some_and(u8::is_ascii_digit) {
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
    }
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(bytes.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if bytes.get(j).is_some_and(u8::is_ascii_digit) {
            i = j;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
        }
    }
    i
}

/// The index of the token whose span holds `offset` (a cursor just after a word counts as on
/// it).
pub fn token_at(tokens: &[Token], offset: usize) -> Option<usize> {
    let i = tokens.partition_point(|t| t.span.end < offset);
    let t = tokens.get(i)?;
    (t.span.start <= offset && offset <= t.span.end).then_some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units() {
        let text = "a\n\u{e9}\u{1F600}x\n";
        let li = LineIndex::new(text);
        let x = text.find('x').unwrap_or(0);
        assert_eq!(li.position(text, x), Position::new(1, 3));
        assert_eq!(li.offset(text, Position::new(1, 3)), x);
        assert_eq!(li.offset(text, Position::new(1, 99)), x + 1);
        assert_eq!(li.offset(text, Position::new(9, 0)), text.len());
        // Inside a character: the character's start.
        assert_eq!(li.position(text, x - 1), li.position(text, x - 4));
    }

    #[test]
    fn words_numbers_and_comments() {
        let text = "when // object.mass\n  object.mass > 5 mm and cutkosky#3 \"a.b\" /* x */ 1.5e3";
        let toks = tokens(text);
        let words: Vec<&str> = toks.iter().map(|t| t.text(text)).collect();
        assert_eq!(
            words,
            [
                "when",
                "object.mass",
                ">",
                "5",
                "mm",
                "and",
                "cutkosky#3",
                "\"a.b\"",
                "1.5e3"
            ]
        );
        assert!(!toks[1].same_line);
        assert!(toks[4].same_line);
    }

    #[test]
    fn ranges_stop_a_word() {
        let text = "0 mm..85 mm x.y..z";
        let words: Vec<String> = tokens(text)
            .iter()
            .map(|t| t.text(text).to_string())
            .collect();
        assert_eq!(
            words,
            ["0", "mm", ".", ".", "85", "mm", "x.y", ".", ".", "z"]
        );
    }
}
