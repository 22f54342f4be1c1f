//! The files the server knows and their analysis: the editor's open documents, the language
//! files under the workspace folder, and the knowledge base as context (a workspace file with
//! the same relative path as a knowledge-base file replaces it, as `prehensile check` does), all
//! checked together so that a rule may name a node declared in another file.
//!
//! Each file keeps its parse; an edit reparses only the edited file, then the checker runs over
//! every file's tree again.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use dsl::check::{CheckEnv, CheckInput, Symbols};
use dsl::diagnostic::Diagnostic;
use dsl::source::{FileId, FileKind};
use dsl::{Parsed, parse};

use crate::text::{LineIndex, Token, tokens};

/// Where a file came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// A file on disk (open in the editor or not); its `file://` URI.
    Disk(PathBuf),
    /// A knowledge-base file of the context with no file behind it (the embedded copy): its
    /// relative name.
    Context(String),
}

/// One file of the workspace.
#[derive(Debug)]
pub struct File {
    /// Where it came from.
    pub origin: Origin,
    /// Relative name for context files, the path for the others; decides the file's kind.
    pub name: String,
    /// What it is meant to hold (from the extension).
    pub kind: FileKind,
    /// Its text (a refused file's display text).
    pub text: String,
    /// Line starts of `text`.
    pub lines: LineIndex,
    /// The parse, `None` when the bytes were refused (binary, not UTF-8).
    pub parsed: Option<Parsed>,
    /// Diagnostics about the bytes themselves (binary, not UTF-8, too large).
    pub input_problems: Vec<Diagnostic>,
    /// Whether the editor has it open (its text is the editor's, not the disk's).
    pub open: bool,
    /// Whether it takes part in the analysis (a context file replaced by a workspace file, or a
    /// closed file deleted from disk, does not).
    pub live: bool,
    /// The file's tokens, computed when first needed.
    tokens: OnceLock<Vec<Token>>,
}

impl File {
    fn new(origin: Origin, name: String, text: String) -> File {
        let kind = FileKind::from_name(&name);
        File {
            origin,
            name,
            kind,
            lines: LineIndex::new(&text),
            text,
            parsed: None,
            input_problems: Vec::new(),
            open: false,
            live: true,
            tokens: OnceLock::new(),
        }
    }

    /// Whether its diagnostics are shown: every file but the knowledge base's embedded copy.
    pub fn is_checked(&self) -> bool {
        matches!(self.origin, Origin::Disk(_))
    }

    /// The tokens of its text.
    pub fn tokens(&self) -> &[Token] {
        self.tokens.get_or_init(|| tokens(&self.text))
    }

    /// Its syntax tree, when it could be read.
    pub fn ast(&self) -> Option<&dsl::ast::SourceFile> {
        self.parsed.as_ref().map(|p| &p.ast)
    }
}

/// Every file, and the last analysis of them together.
#[derive(Debug, Default)]
pub struct Workspace {
    /// Indexed by [`FileId`]: a file keeps its id while the server runs.
    files: Vec<File>,
    env: CheckEnv,
    /// The checker's findings and declarations at the last [`Workspace::analyze`].
    analysis: dsl::check::Analysis,
}

impl Workspace {
    /// An empty workspace checking calls against `env`'s builtins.
    pub fn new(env: CheckEnv) -> Workspace {
        Workspace {
            env,
            ..Workspace::default()
        }
    }

    /// Adds the knowledge base's files (relative name, text) as context.
    pub fn add_context(&mut self, sources: &[(String, String)]) {
        for (name, text) in sources {
            let id = self.push(File::new(
                Origin::Context(name.clone()),
                name.clone(),
                text.clone(),
            ));
            self.reparse(id);
        }
        self.shadow_context();
    }

    /// Adds every language file under `root` (unreadable folders are skipped).
    pub fn add_folder(&mut self, root: &Path) {
        let Ok(paths) = dsl::workspace::collect_files(&[root.to_path_buf()]) else {
            return;
        };
        for p in paths {
            if self.by_path(&p).is_none() {
                self.read_disk(&p);
            }
        }
        self.shadow_context();
    }

    /// Reads (or rereads) a file from disk unless the editor has it open. A file that cannot be
    /// read any more leaves the analysis.
    pub fn read_disk(&mut self, path: &Path) {
        let bytes = std::fs::read(path);
        let id = match self.by_path(path) {
            Some(id) => id,
            None => {
                if bytes.is_err() {
                    return;
                }
                self.push(File::new(
                    Origin::Disk(path.to_path_buf()),
                    path.display().to_string(),
                    String::new(),
                ))
            }
        };
        let Some(file) = self.files.get_mut(id.0 as usize) else {
            return;
        };
        if file.open {
            return;
        }
        match bytes {
            Ok(bytes) => {
                let decoded = dsl::source::decode(&bytes);
                file.live = true;
                match decoded.text {
                    Some(text) => self.set_text(id, text),
                    None => {
                        self.set_text(id, decoded.display_text);
                        if let Some(f) = self.files.get_mut(id.0 as usize) {
                            f.parsed = None;
                            f.input_problems = decoded
                                .problem
                                .map(|p| vec![p.diagnostic(id, &f.text)])
                                .unwrap_or_default();
                        }
                    }
                }
            }
            Err(_) => file.live = false,
        }
        self.shadow_context();
    }

    /// The editor opened a document (or changed all of its text).
    pub fn open(&mut self, path: &Path, text: String) -> FileId {
        let id = match self.by_path(path) {
            Some(id) => id,
            None => self.push(File::new(
                Origin::Disk(path.to_path_buf()),
                path.display().to_string(),
                String::new(),
            )),
        };
        if let Some(f) = self.files.get_mut(id.0 as usize) {
            f.open = true;
            f.live = true;
        }
        self.set_text(id, text);
        self.shadow_context();
        id
    }

    /// The editor closed a document: the disk's copy counts again.
    pub fn close(&mut self, path: &Path) {
        if let Some(id) = self.by_path(path) {
            if let Some(f) = self.files.get_mut(id.0 as usize) {
                f.open = false;
            }
            self.read_disk(path);
        }
    }

    /// Replaces a file's text and reparses it.
    pub fn set_text(&mut self, id: FileId, text: String) {
        if let Some(f) = self.files.get_mut(id.0 as usize) {
            f.lines = LineIndex::new(&text);
            f.text = text;
            f.tokens = OnceLock::new();
            f.input_problems.clear();
        }
        self.reparse(id);
    }

    fn reparse(&mut self, id: FileId) {
        if let Some(f) = self.files.get_mut(id.0 as usize) {
            f.parsed = Some(parse(id, &f.text));
        }
    }

    fn push(&mut self, file: File) -> FileId {
        let id = FileId(u32::try_from(self.files.len()).unwrap_or(u32::MAX));
        self.files.push(file);
        id
    }

    /// A context file whose relative name ends a workspace file's path leaves the analysis.
    fn shadow_context(&mut self) {
        let disk: Vec<PathBuf> = self
            .files
            .iter()
            .filter(|f| f.live)
            .filter_map(|f| match &f.origin {
                Origin::Disk(p) => Some(p.clone()),
                Origin::Context(_) => None,
            })
            .collect();
        for f in &mut self.files {
            if let Origin::Context(name) = &f.origin {
                f.live = !name.is_empty() && !disk.iter().any(|p| p.ends_with(name));
            }
        }
    }

    /// The file read from `path`, if any.
    pub fn by_path(&self, path: &Path) -> Option<FileId> {
        self.files
            .iter()
            .position(|f| f.origin == Origin::Disk(path.to_path_buf()))
            .and_then(|i| u32::try_from(i).ok())
            .map(FileId)
    }

    /// A file by id.
    pub fn file(&self, id: FileId) -> Option<&File> {
        self.files.get(id.0 as usize)
    }

    /// Every file with its id, in the order they were added.
    pub fn files(&self) -> impl Iterator<Item = (FileId, &File)> {
        self.files
            .iter()
            .enumerate()
            .map(|(i, f)| (FileId(u32::try_from(i).unwrap_or(u32::MAX)), f))
    }

    /// The files that take part in the analysis.
    pub fn live_files(&self) -> impl Iterator<Item = (FileId, &File)> {
        self.files().filter(|(_, f)| f.live)
    }

    /// Checks every live file together; afterwards [`Workspace::diagnostics`] and
    /// [`Workspace::symbols`] describe the new state.
    pub fn analyze(&mut self) {
        let inputs: Vec<CheckInput<'_>> = self
            .live_files()
            .filter_map(|(id, f)| {
                f.ast().map(|ast| CheckInput {
                    file: id,
                    kind: f.kind,
                    ast,
                })
            })
            .collect();
        self.analysis = dsl::check::analyze(&inputs, &self.env);
    }

    /// The declarations found at the last analysis.
    pub fn symbols(&self) -> &Symbols {
        &self.analysis.symbols
    }

    /// The builtins calls are checked against.
    pub fn env(&self) -> &CheckEnv {
        &self.env
    }

    /// A file's diagnostics at the last analysis: the bytes', the parser's and the checker's.
    pub fn diagnostics(&self, id: FileId) -> Vec<&Diagnostic> {
        let Some(f) = self.file(id) else {
            return Vec::new();
        };
        let mut out: Vec<&Diagnostic> = f.input_problems.iter().collect();
        if let Some(p) = &f.parsed {
            out.extend(p.diagnostics.iter());
        }
        if f.live {
            out.extend(
                self.analysis
                    .diagnostics
                    .iter()
                    .filter(|d| d.file == Some(id)),
            );
        }
        out
    }
}
