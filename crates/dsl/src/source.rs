//! Source files: names, texts, line and column lookup, and the decoding of raw bytes into text
//! (where non-UTF-8, binary and oversized inputs become diagnostics instead of panics).

use std::ops::Range;
use std::path::Path;

use serde::Serialize;

/// Names one file in a [`SourceMap`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct FileId(pub u32);

/// The largest file the reader accepts. A knowledge base is made of many small files; anything
/// near this size is almost certainly not a grasp-language file, and refusing it keeps memory
/// bounded.
pub const MAX_FILE_BYTES: usize = 8 * 1024 * 1024;

/// What a file is meant to hold, from its extension (docs/LANGUAGE.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum FileKind {
    /// `.tax`
    Taxonomy,
    /// `.rules`
    Rules,
    /// `.facts`
    Facts,
    /// `.grasp`
    Problem,
    /// `.case`
    Case,
    /// Any other extension: no placement warnings.
    Other,
}

impl FileKind {
    /// The extensions the language uses, in the order `check` lists them.
    pub const EXTENSIONS: [&'static str; 5] = ["tax", "rules", "facts", "grasp", "case"];

    /// The kind of a file, from its name.
    pub fn from_name(name: &str) -> FileKind {
        match Path::new(name).extension().and_then(|e| e.to_str()) {
            Some("tax") => FileKind::Taxonomy,
            Some("rules") => FileKind::Rules,
            Some("facts") => FileKind::Facts,
            Some("grasp") => FileKind::Problem,
            Some("case") => FileKind::Case,
            _ => FileKind::Other,
        }
    }

    /// The extension with its dot, for messages.
    pub fn extension(self) -> &'static str {
        match self {
            FileKind::Taxonomy => ".tax",
            FileKind::Rules => ".rules",
            FileKind::Facts => ".facts",
            FileKind::Problem => ".grasp",
            FileKind::Case => ".case",
            FileKind::Other => "",
        }
    }
}

/// One file's name and text, with its line starts computed once.
#[derive(Clone, Debug)]
pub struct SourceEntry {
    /// The name diagnostics show: the path as given.
    pub name: String,
    /// The text.
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceEntry {
    fn new(name: String, text: String) -> SourceEntry {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        SourceEntry {
            name,
            text,
            line_starts,
        }
    }

    /// Zero-based line index of a byte offset (past the end: the last line).
    pub fn line_index(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }

    /// Byte range of a line, without its newline.
    pub fn line_range(&self, line: usize) -> Range<usize> {
        let start = self
            .line_starts
            .get(line)
            .copied()
            .unwrap_or(self.text.len());
        let end = self
            .line_starts
            .get(line + 1)
            .map(|s| s.saturating_sub(1))
            .unwrap_or(self.text.len());
        start..end.max(start)
    }

    /// One-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let line = self.line_index(offset);
        let range = self.line_range(line);
        let offset = offset.min(self.text.len());
        let col = self
            .text
            .get(range.start..offset.max(range.start))
            .map_or(0, |s| s.chars().count());
        (line + 1, col + 1)
    }
}

/// The files of one run: diagnostics name files by [`FileId`], and the renderer reads their
/// text from here.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceEntry>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let id = FileId(u32::try_from(self.files.len()).unwrap_or(u32::MAX));
        self.files.push(SourceEntry::new(name.into(), text.into()));
        id
    }

    /// A file by its id.
    pub fn get(&self, id: FileId) -> Option<&SourceEntry> {
        self.files.get(id.0 as usize)
    }

    /// The file's name, or `<unknown>` for an id from another map.
    pub fn name(&self, id: FileId) -> &str {
        self.get(id).map_or("<unknown>", |f| f.name.as_str())
    }

    /// The file's text (empty for an id from another map).
    pub fn text(&self, id: FileId) -> &str {
        self.get(id).map_or("", |f| f.text.as_str())
    }

    /// One-based line and column of a byte offset.
    pub fn line_col(&self, id: FileId, offset: usize) -> (usize, usize) {
        self.get(id).map_or((1, 1), |f| f.line_col(offset))
    }

    /// Every file id, in the order they were added.
    pub fn ids(&self) -> impl Iterator<Item = FileId> + '_ {
        (0..self.files.len()).map(|i| FileId(i as u32))
    }

    /// How many files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// True when no file is added.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
}

impl<'a> codespan_reporting::files::Files<'a> for SourceMap {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        self.get(id)
            .map(|f| f.name.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        self.get(id)
            .map(|f| f.text.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn line_index(
        &'a self,
        id: FileId,
        byte_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        self.get(id)
            .map(|f| f.line_index(byte_index))
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn line_range(
        &'a self,
        id: FileId,
        line_index: usize,
    ) -> Result<Range<usize>, codespan_reporting::files::Error> {
        let f = self
            .get(id)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        if line_index >= f.line_starts.len() {
            return Err(codespan_reporting::files::Error::LineTooLarge {
                given: line_index,
                max: f.line_starts.len().saturating_sub(1),
            });
        }
        // codespan expects the range to include the line ending.
        let start = f.line_starts[line_index];
        let end = f
            .line_starts
            .get(line_index + 1)
            .copied()
            .unwrap_or(f.text.len());
        Ok(start..end)
    }
}

/// The outcome of decoding a file's bytes.
#[derive(Debug)]
pub struct Decoded {
    /// The text to parse, or `None` when the bytes cannot be a grasp-language file.
    pub text: Option<String>,
    /// What to show in diagnostics for this file (the text, a lossy version of it, or nothing).
    pub display_text: String,
    /// Problems with the input itself (diagnostics E0010 binary, E0011 not UTF-8, E0012 too large).
    pub problem: Option<InputProblem>,
}

/// Why a file's bytes were refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputProblem {
    /// A NUL byte at this offset: a binary file.
    Binary {
        /// Byte offset of the first NUL.
        offset: usize,
    },
    /// Invalid UTF-8 starting at this byte offset.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// Larger than [`MAX_FILE_BYTES`].
    TooLarge {
        /// The file's size in bytes.
        bytes: usize,
    },
}

/// Turns a file's bytes into text, refusing binary, non-UTF-8 and oversized input.
pub fn decode(bytes: &[u8]) -> Decoded {
    if bytes.len() > MAX_FILE_BYTES {
        return Decoded {
            text: None,
            display_text: String::new(),
            problem: Some(InputProblem::TooLarge { bytes: bytes.len() }),
        };
    }
    if let Some(offset) = memchr_nul(bytes) {
        return Decoded {
            text: None,
            display_text: String::new(),
            problem: Some(InputProblem::Binary { offset }),
        };
    }
    match std::str::from_utf8(bytes) {
        Ok(s) => Decoded {
            text: Some(s.to_string()),
            display_text: s.to_string(),
            problem: None,
        },
        Err(e) => Decoded {
            text: None,
            display_text: String::from_utf8_lossy(bytes).into_owned(),
            problem: Some(InputProblem::NotUtf8 {
                offset: e.valid_up_to(),
            }),
        },
    }
}

fn memchr_nul(bytes: &[u8]) -> Option<usize> {
    bytes.iter().position(|&b| b == 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters() {
        let mut map = SourceMap::new();
        let id = map.add("a.rules", "ab\ncdé f\n");
        assert_eq!(map.line_col(id, 0), (1, 1));
        assert_eq!(map.line_col(id, 3), (2, 1));
        // `é` is two bytes but one column.
        assert_eq!(map.line_col(id, 8), (2, 5));
        assert_eq!(map.line_col(id, 100), (3, 1));
    }

    #[test]
    fn decode_refuses_bad_input() {
        assert_eq!(
            decode(b"ab\0c").problem,
            Some(InputProblem::Binary { offset: 2 })
        );
        assert_eq!(
            decode(b"ok \xff\xfe").problem,
            Some(InputProblem::NotUtf8 { offset: 3 })
        );
        assert!(decode("rule".as_bytes()).problem.is_none());
        let big = vec![b' '; MAX_FILE_BYTES + 1];
        assert!(matches!(
            decode(&big).problem,
            Some(InputProblem::TooLarge { .. })
        ));
    }

    #[test]
    fn kinds_from_extensions() {
        assert_eq!(FileKind::from_name("rules/task.rules"), FileKind::Rules);
        assert_eq!(FileKind::from_name("x.tax"), FileKind::Taxonomy);
        assert_eq!(FileKind::from_name("x.txt"), FileKind::Other);
    }
}
