//! Diagnostics: what the parser and the checker report, with a stable code per kind, and a
//! renderer (codespan-reporting) that prints them like a compiler does:
//!
//! ```text
//! error[E0201]: cannot compare a mass with a length
//!  --> rules/task.rules:4:17
//!   |
//! 4 |   object.mass > 5 mm
//!   |   -----------   ^^^^ this is a length
//!   |   |
//!   |   this is a mass
//! ```
//!
//! Plain text when the output is not a terminal, so that snapshots are stable.

use std::io::Write;

use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;
use serde::Serialize;

use super::ast::Span;
use super::source::{FileId, InputProblem, MAX_FILE_BYTES, SourceMap};

/// The stable codes, one per kind of finding. `E0xxx` errors, `W0xxx` warnings; the hundreds
/// group them: 00 input and syntax, 01 names, 02 units and types, 03 values.
pub mod code {
    /// A syntax error.
    pub const SYNTAX: &str = "E0001";
    /// A string or block comment that never ends.
    pub const UNTERMINATED: &str = "E0002";
    /// An unknown escape in a string (`\q`).
    pub const BAD_ESCAPE: &str = "E0003";
    /// Brackets nested too deeply, an expression too deep or too long.
    pub const TOO_DEEP: &str = "E0004";
    /// `a < b < c`
    pub const CHAINED_COMPARISON: &str = "E0005";
    /// A literal out of range: `1e400`, `#4294967296`, a unit exponent over 127.
    pub const LITERAL_RANGE: &str = "E0006";
    /// A binary file.
    pub const BINARY: &str = "E0010";
    /// Bytes that are not UTF-8.
    pub const NOT_UTF8: &str = "E0011";
    /// A file over the size limit.
    pub const TOO_LARGE: &str = "E0012";

    /// `cutkosky.precisoin`, `cutkosky#77`
    pub const UNKNOWN_NODE: &str = "E0101";
    /// `suggest cutkosy.precision cf 1`
    pub const UNKNOWN_TAXONOMY: &str = "E0102";
    /// `object.mas`
    pub const UNKNOWN_SLOT: &str = "E0103";
    /// A call to a function that is neither a builtin nor a shape.
    pub const UNKNOWN_BUILTIN: &str = "E0104";
    /// `hand robotiq_2f58`
    pub const UNKNOWN_HAND: &str = "E0105";
    /// `expect fired no_such_rule`
    pub const UNKNOWN_RULE: &str = "E0106";
    /// A dotted name whose head is nothing known: `objetc.mass`.
    pub const UNKNOWN_NAME: &str = "E0107";
    /// `node x under cutkosky.no_such_node`
    pub const UNKNOWN_PARENT: &str = "E0108";
    /// A slot type that is not a type: `mass: mas`.
    pub const UNKNOWN_TYPE: &str = "E0109";
    /// `material ceramik` when a library declares materials.
    pub const UNKNOWN_MATERIAL: &str = "E0110";
    /// Two rules, nodes, hands, slots, properties ... with one name.
    pub const DUPLICATE: &str = "E0120";
    /// Wrong number of arguments, unknown or repeated argument names.
    pub const ARGUMENTS: &str = "E0121";
    /// A taxonomy node attached under itself or its own descendant.
    pub const CYCLE: &str = "E0122";
    /// A name in a place that needs another kind of name (`suggest object.mass`,
    /// `derive planner.x`, `set object.x`).
    pub const WRONG_PLACE: &str = "E0123";
    /// A second object or task in one problem.
    pub const ONE_PER_PROBLEM: &str = "E0124";
    /// `known(...)` whose argument does not name a fact: `known(object)`, `known(x > 1)`.
    pub const KNOWN_ARGUMENT: &str = "E0125";
    /// A mapping between taxonomies (`cutkosky: cutkosky.medium_wrap` in a Feix grasp) that names
    /// no node of the other taxonomy, pairs a grasp with a branch, or disagrees with the other
    /// taxonomy's mapping.
    pub const BAD_MAPPING: &str = "E0126";

    /// Operands or a value of the wrong dimension: `object.mass > 5 mm`.
    pub const DIMENSION: &str = "E0201";
    /// `5 mmm`
    pub const UNKNOWN_UNIT: &str = "E0202";
    /// A value of the wrong type: a number where a condition is needed, `in` on a number.
    pub const TYPE: &str = "E0203";
    /// `%` combined with other units.
    pub const PERCENT_COMPOUND: &str = "E0204";

    /// A certainty factor outside [-1, 1].
    pub const CF_RANGE: &str = "E0301";
    /// A taxonomy number outside #1 .. #99.
    pub const NODE_NUMBER_RANGE: &str = "E0302";
    /// A symbol that is not one of a slot's `one_of(...)` values.
    pub const NOT_ONE_OF: &str = "E0303";
    /// `expect top 0 contains ...`, a negative friction coefficient, an empty range.
    pub const VALUE_RANGE: &str = "E0304";
    /// A list index that is not a whole number: `xs[1.5]`, `xs[50%]`.
    pub const INDEX_NOT_WHOLE: &str = "E0305";
    /// A list index out of range: negative, or past the end of a list written out.
    pub const INDEX_RANGE: &str = "E0306";

    /// A rule without a rationale.
    pub const NO_RATIONALE: &str = "W0001";
    /// An item that does not belong in a file of this extension.
    pub const MISPLACED_ITEM: &str = "W0002";
    /// A file with no items.
    pub const EMPTY_FILE: &str = "W0003";
    /// A rule-bound name that nothing uses.
    pub const UNUSED_BINDING: &str = "W0004";

    /// Found while building the knowledge base after it checked clean: what the rule compiler
    /// cannot lower (a bug: the checker should have reported it), a hand's or material's value
    /// that is not a constant, a friction coefficient that is not a plain number >= 0.
    pub const BUILD: &str = "E0900";
    /// A non-fatal finding of the knowledge-base build: a friction pair given again.
    pub const BUILD_WARNING: &str = "W0900";
}

/// How serious a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The input is wrong: `check` fails, a file is not loaded.
    Error,
    /// Worth fixing, but the input is usable.
    Warning,
}

/// A span in a file with a message; the primary label is where the caret goes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Label {
    /// The file.
    pub file: FileId,
    /// The bytes it points at.
    pub span: Span,
    /// The text beside the underline.
    pub message: String,
    /// Whether this is where the caret goes (else a secondary `-` underline).
    pub primary: bool,
}

impl Label {
    /// The label at the finding itself.
    pub fn primary(file: FileId, span: Span, message: impl Into<String>) -> Label {
        Label {
            file,
            span,
            message: message.into(),
            primary: true,
        }
    }
    /// A label for context ("this is a mass").
    pub fn secondary(file: FileId, span: Span, message: impl Into<String>) -> Label {
        Label {
            file,
            span,
            message: message.into(),
            primary: false,
        }
    }
}

/// One finding.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// One of the constants in [`code`].
    pub code: &'static str,
    /// The headline: `cannot compare a mass with a length`.
    pub message: String,
    /// The file the diagnostic is about when it has no label (a binary file); otherwise the file
    /// of the primary label.
    pub file: Option<FileId>,
    /// Places in the files, the primary first or among them.
    pub labels: Vec<Label>,
    /// Extra lines: hints ("did you mean `mm`?") and explanations.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// A finding with no label yet.
    pub fn new(severity: Severity, code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity,
            code,
            message: message.into(),
            file: None,
            labels: Vec::new(),
            notes: Vec::new(),
        }
    }
    /// An error with no label yet.
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Error, code, message)
    }
    /// A warning with no label yet.
    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(Severity::Warning, code, message)
    }
    /// A diagnostic whose primary label is `span` in `file`.
    pub fn at(
        severity: Severity,
        code: &'static str,
        file: FileId,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::new(severity, code, message).with_label(Label::primary(file, span, label))
    }
    /// Adds a label; the first primary one decides the diagnostic's file.
    pub fn with_label(mut self, label: Label) -> Diagnostic {
        if self.file.is_none() && label.primary {
            self.file = Some(label.file);
        }
        self.labels.push(label);
        self
    }
    /// Adds a note line.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }
    /// Adds a note when there is one (a "did you mean" that found nothing adds nothing).
    pub fn with_opt_note(self, note: Option<String>) -> Diagnostic {
        match note {
            Some(n) => self.with_note(n),
            None => self,
        }
    }
    /// Names the file when no label does (a binary file).
    pub fn with_file(mut self, file: FileId) -> Diagnostic {
        self.file = Some(file);
        self
    }
    /// True for an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
    /// The primary label, if any.
    pub fn primary(&self) -> Option<&Label> {
        self.labels.iter().find(|l| l.primary)
    }
    /// Sort key: file, position, code, message. Gives a deterministic order for output.
    pub fn sort_key(&self) -> (FileId, usize, usize, &'static str, &str) {
        let (file, start, end) = match self.primary() {
            Some(l) => (l.file, l.span.start, l.span.end),
            None => (self.file.unwrap_or_default(), 0, 0),
        };
        (file, start, end, self.code, self.message.as_str())
    }
}

/// Sorts diagnostics by file and position, and drops exact duplicates.
pub fn sort(diags: &mut Vec<Diagnostic>) {
    diags.sort_by(|a, b| a.sort_key().cmp(&b.sort_key()));
    diags.dedup();
}

/// Counts errors and warnings.
pub fn count(diags: &[Diagnostic]) -> (usize, usize) {
    let errors = diags.iter().filter(|d| d.is_error()).count();
    (errors, diags.len() - errors)
}

impl InputProblem {
    /// The diagnostic for this problem in file `file` (whose display text is in the map).
    pub fn diagnostic(&self, file: FileId, display_text: &str) -> Diagnostic {
        match *self {
            InputProblem::Binary { offset } => Diagnostic::error(
                code::BINARY,
                format!(
                    "this is a binary file, not a grasp-language file (NUL byte at byte offset {offset})"
                ),
            )
            .with_file(file),
            InputProblem::NotUtf8 { offset } => {
                // The display text is a lossy copy whose prefix up to `offset` is unchanged, so
                // the replacement character sits exactly at `offset`.
                let end = display_text[offset.min(display_text.len())..]
                    .chars()
                    .next()
                    .map_or(offset, |c| offset + c.len_utf8());
                Diagnostic::error(
                    code::NOT_UTF8,
                    format!("file is not valid UTF-8 (invalid byte at byte offset {offset})"),
                )
                .with_label(Label::primary(
                    file,
                    Span::new(offset, end),
                    "this byte does not start a UTF-8 character",
                ))
                .with_note("save the file as UTF-8")
            }
            InputProblem::TooLarge { bytes } => Diagnostic::error(
                code::TOO_LARGE,
                format!(
                    "file is too large ({} bytes; the limit is {} bytes)",
                    bytes, MAX_FILE_BYTES
                ),
            )
            .with_file(file),
        }
    }
}

fn to_codespan(d: &Diagnostic) -> cs::Diagnostic<FileId> {
    let severity = match d.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    let labels = d
        .labels
        .iter()
        .map(|l| {
            let style = if l.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            cs::Label::new(style, l.file, l.span.start..l.span.end).with_message(&l.message)
        })
        .collect();
    cs::Diagnostic::new(severity)
        .with_code(d.code)
        .with_message(&d.message)
        .with_labels(labels)
        .with_notes(d.notes.clone())
}

/// Keeps a label inside its file's text, so that the renderer never fails on a stale span.
fn clamp(d: &Diagnostic, map: &SourceMap) -> Diagnostic {
    let mut d = d.clone();
    for l in &mut d.labels {
        let text = map.text(l.file);
        let mut start = l.span.start.min(text.len());
        while start > 0 && !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = l.span.end.clamp(start, text.len());
        while end < text.len() && !text.is_char_boundary(end) {
            end += 1;
        }
        l.span = Span::new(start, end);
    }
    d
}

/// Renders diagnostics as plain text (no colour): the form used by snapshots and pipes.
pub fn render_plain(diags: &[Diagnostic], map: &SourceMap) -> String {
    let mut out = Vec::new();
    // Writing to a Vec cannot fail.
    let _ = emit(&mut out, diags, map, false);
    String::from_utf8_lossy(&out).into_owned()
}

/// Writes diagnostics to `w`, in colour if `color`.
pub fn emit(
    w: &mut dyn Write,
    diags: &[Diagnostic],
    map: &SourceMap,
    color: bool,
) -> std::io::Result<()> {
    for d in diags {
        if d.labels.is_empty() {
            // codespan shows no location without a label: say which file by hand.
            let sev = match d.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            writeln!(w, "{sev}[{}]: {}", d.code, d.message)?;
            if let Some(f) = d.file {
                writeln!(w, " --> {}", map.name(f))?;
            }
            for n in &d.notes {
                writeln!(w, "  = {n}")?;
            }
            writeln!(w)?;
            continue;
        }
        let d = clamp(d, map);
        let result = match Excerpt::new(&d, map) {
            Some((excerpt, shown)) => emit_one(w, &to_codespan(&shown), &excerpt, color),
            None => emit_one(w, &to_codespan(&d), map, color),
        };
        if let Err(e) = result {
            writeln!(
                w,
                "error[{}]: {} (could not show the source: {e})",
                d.code, d.message
            )?;
        }
    }
    Ok(())
}

fn emit_one<'f, F>(
    w: &mut dyn Write,
    cd: &cs::Diagnostic<FileId>,
    files: &'f F,
    color: bool,
) -> Result<(), codespan_reporting::files::Error>
where
    F: codespan_reporting::files::Files<'f, FileId = FileId>,
{
    let config = term::Config {
        chars: term::Chars::ascii(),
        ..term::Config::default()
    };
    if color {
        let mut buf = term::termcolor::Buffer::ansi();
        let styles = term::Styles::default();
        let mut sw = term::StylesWriter::new(&mut buf, &styles);
        let r = term::emit_to_write_style(&mut sw, &config, files, cd);
        w.write_all(buf.as_slice())?;
        r
    } else {
        term::emit_to_io_write(w, &config, files, cd)
    }
}

/// Lines longer than this are shown cut to a window around the labels.
const MAX_LINE: usize = 300;

/// A view of the lines a diagnostic points at, each cut to a window around its labels: for
/// lines too long to print whole (a generated or minified file). Line and column numbers are
/// those of the original file.
struct Excerpt<'m> {
    map: &'m SourceMap,
    files: Vec<(FileId, ExcerptFile)>,
}

struct ExcerptFile {
    text: String,
    lines: Vec<ExcerptLine>,
}

struct ExcerptLine {
    /// Where the line starts in the excerpt's text.
    start: usize,
    /// Zero-based line index in the original file.
    orig_line: usize,
    /// Byte in the original text where the shown window starts.
    orig_start: usize,
    /// Length of the `...` written before the window.
    prefix: usize,
    /// Length of the window.
    len: usize,
}

fn floor_boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

impl<'m> Excerpt<'m> {
    /// `None` when every line the diagnostic shows is short enough to print whole.
    fn new(d: &Diagnostic, map: &'m SourceMap) -> Option<(Excerpt<'m>, Diagnostic)> {
        let long = d.labels.iter().any(|l| {
            map.get(l.file).is_some_and(|f| {
                let r = f.line_range(f.line_index(l.span.start));
                r.end - r.start > MAX_LINE
            })
        });
        if !long {
            return None;
        }
        let mut files: Vec<(FileId, ExcerptFile)> = Vec::new();
        let mut shown = d.clone();
        let mut fids: Vec<FileId> = d.labels.iter().map(|l| l.file).collect();
        fids.sort();
        fids.dedup();
        for fid in fids {
            let f = map.get(fid)?;
            let text = f.text.as_str();
            let mut lines: Vec<usize> = d
                .labels
                .iter()
                .filter(|l| l.file == fid)
                .map(|l| f.line_index(l.span.start))
                .collect();
            lines.sort();
            lines.dedup();
            let mut ex = ExcerptFile {
                text: String::new(),
                lines: Vec::new(),
            };
            for line in lines {
                let r = f.line_range(line);
                let on_line: Vec<Span> = d
                    .labels
                    .iter()
                    .filter(|l| l.file == fid && f.line_index(l.span.start) == line)
                    .map(|l| l.span)
                    .collect();
                let lo = on_line.iter().map(|s| s.start).min().unwrap_or(r.start);
                let (ws, we) = if r.end - r.start <= MAX_LINE {
                    (r.start, r.end)
                } else {
                    let ws = floor_boundary(text, lo.saturating_sub(40).max(r.start));
                    let we = floor_boundary(text, (ws + MAX_LINE).min(r.end));
                    (ws, we)
                };
                let start = ex.text.len();
                let prefix = if ws > r.start { "..." } else { "" };
                ex.text.push_str(prefix);
                ex.text.push_str(text.get(ws..we).unwrap_or(""));
                if we < r.end {
                    ex.text.push_str("...");
                }
                ex.text.push('\n');
                ex.lines.push(ExcerptLine {
                    start,
                    orig_line: line,
                    orig_start: ws,
                    prefix: prefix.len(),
                    len: we - ws,
                });
            }
            for l in shown.labels.iter_mut().filter(|l| l.file == fid) {
                let line = f.line_index(l.span.start);
                let Some(el) = ex.lines.iter().find(|e| e.orig_line == line) else {
                    continue;
                };
                let map_pos =
                    |p: usize| el.start + el.prefix + p.saturating_sub(el.orig_start).min(el.len);
                let start = map_pos(l.span.start);
                let end = map_pos(l.span.end.max(l.span.start));
                l.span = Span::new(start, end.max(start));
            }
            files.push((fid, ex));
        }
        Some((Excerpt { map, files }, shown))
    }

    fn file(&self, id: FileId) -> Result<&ExcerptFile, codespan_reporting::files::Error> {
        self.files
            .iter()
            .find(|(f, _)| *f == id)
            .map(|(_, e)| e)
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }
}

impl<'a> codespan_reporting::files::Files<'a> for Excerpt<'_> {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(self.map.name(id))
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(self.file(id)?.text.as_str())
    }

    fn line_index(
        &'a self,
        id: FileId,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let f = self.file(id)?;
        Ok(f.lines
            .partition_point(|l| l.start <= byte)
            .saturating_sub(1))
    }

    fn line_number(
        &'a self,
        id: FileId,
        line: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let f = self.file(id)?;
        Ok(f.lines.get(line).map_or(line, |l| l.orig_line) + 1)
    }

    fn column_number(
        &'a self,
        id: FileId,
        line: usize,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let f = self.file(id)?;
        let Some(l) = f.lines.get(line) else {
            return Ok(1);
        };
        let orig = l.orig_start + byte.saturating_sub(l.start + l.prefix).min(l.len);
        let orig_line_start = self
            .map
            .get(id)
            .map_or(0, |e| e.line_range(l.orig_line).start);
        Ok(self.map.line_col(id, orig.max(orig_line_start)).1)
    }

    fn line_range(
        &'a self,
        id: FileId,
        line: usize,
    ) -> Result<std::ops::Range<usize>, codespan_reporting::files::Error> {
        let f = self.file(id)?;
        let start = f.lines.get(line).map(|l| l.start).ok_or(
            codespan_reporting::files::Error::LineTooLarge {
                given: line,
                max: f.lines.len().saturating_sub(1),
            },
        )?;
        let end = f.lines.get(line + 1).map_or(f.text.len(), |l| l.start);
        Ok(start..end)
    }
}
