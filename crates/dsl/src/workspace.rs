//! The file-system side of `check` and `fmt`: finding the grasp-language files under the paths
//! given, reading them (bad bytes become diagnostics), checking them together with optional
//! context files, and writing formatted files atomically.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::ast::SourceFile;
use super::check::{self, CheckEnv, CheckInput, Symbols};
use super::diagnostic::{self, Diagnostic};
use super::format::format_file;
use super::parser::{Parsed, parse};
use super::source::{FileId, FileKind, SourceMap, decode};

/// A path that could not be read: a usage or input error (exit 2), not a finding.
#[derive(Debug, thiserror::Error)]
pub enum WorkspaceError {
    /// Nothing exists at the path.
    #[error("{}: no such file or folder", path.display())]
    NotFound {
        /// The path as given.
        path: PathBuf,
    },
    /// Reading the path failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path as given.
        path: PathBuf,
        /// What the system reported.
        source: std::io::Error,
    },
}

fn io(path: &Path, source: std::io::Error) -> WorkspaceError {
    if source.kind() == std::io::ErrorKind::NotFound {
        WorkspaceError::NotFound {
            path: path.to_path_buf(),
        }
    } else {
        WorkspaceError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Whether a file's extension is one of the language's.
pub fn is_language_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| FileKind::EXTENSIONS.contains(&e))
}

/// The files under `paths`, sorted: files given by name whatever their extension, and in
/// folders (recursively) those with a language extension. Hidden folders and `target` are
/// skipped; symbolic links to folders are not followed (no loops).
pub fn collect_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, WorkspaceError> {
    let mut out = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for p in paths {
        let meta = fs::metadata(p).map_err(|e| io(p, e))?;
        if meta.is_dir() {
            walk(p, &mut out, &mut seen)?;
        } else {
            out.push(clean(p));
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

fn clean(p: &Path) -> PathBuf {
    p.strip_prefix(".")
        .map_or_else(|_| p.to_path_buf(), Path::to_path_buf)
}

/// Walks `dir`, following symbolic links to folders (a folder of links to rules/ and taxonomy/
/// is a knowledge base too) but entering each real folder once, so a link loop ends.
fn walk(
    dir: &Path,
    out: &mut Vec<PathBuf>,
    seen: &mut std::collections::BTreeSet<PathBuf>,
) -> Result<(), WorkspaceError> {
    if let Ok(real) = fs::canonicalize(dir)
        && !seen.insert(real)
    {
        return Ok(());
    }
    let mut entries: Vec<_> = fs::read_dir(dir)
        .map_err(|e| io(dir, e))?
        .filter_map(Result::ok)
        .collect();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let path = entry.path();
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Ok(ft) = entry.file_type() else { continue };
        if ft.is_dir() || (ft.is_symlink() && path.is_dir()) {
            if name.starts_with('.') || name == "target" {
                continue;
            }
            walk(&path, out, seen)?;
        } else if is_language_file(&path) && (ft.is_file() || path.is_file()) {
            out.push(clean(&path));
        }
    }
    Ok(())
}

/// One file as read: its id in the map, and its tree unless its bytes were refused.
#[derive(Debug)]
pub struct LoadedFile {
    /// The file's id in the source map.
    pub id: FileId,
    /// The path as found.
    pub path: PathBuf,
    /// Its kind, from the extension.
    pub kind: FileKind,
    /// `None` when the bytes were refused (binary, not UTF-8, too large).
    pub parsed: Option<Parsed>,
    /// The parser's diagnostics, or the reason the bytes were refused.
    pub diagnostics: Vec<Diagnostic>,
}

/// Reads, decodes and parses one file.
pub fn load(map: &mut SourceMap, path: &Path) -> Result<LoadedFile, WorkspaceError> {
    let bytes = fs::read(path).map_err(|e| io(path, e))?;
    let name = path.display().to_string();
    Ok(load_bytes(map, &name, path, &bytes))
}

/// [`load`] for bytes already in memory (context files, tests).
pub fn load_bytes(map: &mut SourceMap, name: &str, path: &Path, bytes: &[u8]) -> LoadedFile {
    let decoded = decode(bytes);
    let kind = FileKind::from_name(name);
    match decoded.text {
        Some(text) => {
            let id = map.add(name, text);
            let parsed = parse(id, map.text(id));
            let diagnostics = parsed.diagnostics.clone();
            LoadedFile {
                id,
                path: path.to_path_buf(),
                kind,
                parsed: Some(parsed),
                diagnostics,
            }
        }
        None => {
            let id = map.add(name, decoded.display_text);
            let diagnostics = decoded
                .problem
                .map(|p| vec![p.diagnostic(id, map.text(id))])
                .unwrap_or_default();
            LoadedFile {
                id,
                path: path.to_path_buf(),
                kind,
                parsed: None,
                diagnostics,
            }
        }
    }
}

/// What `check` found.
#[derive(Debug, Default)]
pub struct CheckReport {
    /// Every file read, context files first.
    pub sources: SourceMap,
    /// The checked files (not the context), in order.
    pub files: Vec<FileId>,
    /// Parse and check diagnostics of the checked files, sorted. Context files' own problems
    /// are not reported.
    pub diagnostics: Vec<Diagnostic>,
    /// Declarations of all files, context included.
    pub symbols: Symbols,
}

impl CheckReport {
    /// (errors, warnings)
    pub fn counts(&self) -> (usize, usize) {
        diagnostic::count(&self.diagnostics)
    }
}

/// Checks the files under `paths` together with `context` files (name, text): for example the
/// shipped knowledge base, so that a case can name its rules and hands. A context file whose
/// name is the tail of a checked file's path is replaced by that file.
pub fn check_paths(
    paths: &[PathBuf],
    context: &[(String, String)],
    env: &CheckEnv,
) -> Result<CheckReport, WorkspaceError> {
    let context: Vec<ContextFile<'_>> = context
        .iter()
        .map(|(name, text)| ContextFile {
            name,
            text,
            ast: None,
        })
        .collect();
    check_paths_with(paths, &context, env)
}

/// A context file of [`check_paths_with`]: its name and text, and its tree when the caller has
/// already parsed the text (the knowledge base keeps its files' trees).
#[derive(Clone, Copy, Debug)]
pub struct ContextFile<'a> {
    /// The name diagnostics show.
    pub name: &'a str,
    /// The text.
    pub text: &'a str,
    /// The tree [`parse`] gives for `text`; `None` to have it parsed here.
    pub ast: Option<&'a SourceFile>,
}

/// One file of a check: read and parsed here, or a context file whose tree was given.
struct Entry<'a> {
    checked: bool,
    id: FileId,
    kind: FileKind,
    given: Option<&'a SourceFile>,
    loaded: Option<LoadedFile>,
}

impl Entry<'_> {
    fn ast(&self) -> Option<&SourceFile> {
        self.given.or_else(|| {
            self.loaded
                .as_ref()
                .and_then(|f| f.parsed.as_ref())
                .map(|p| &p.ast)
        })
    }

    fn diagnostics(&self) -> &[Diagnostic] {
        self.loaded.as_ref().map_or(&[], |f| &f.diagnostics)
    }
}

/// [`check_paths`] with context files that may come parsed: a context file's own diagnostics
/// are never reported, so a tree given for its text stands in for parsing it again (planning a
/// problem would otherwise re-parse the whole knowledge base each time).
pub fn check_paths_with(
    paths: &[PathBuf],
    context: &[ContextFile<'_>],
    env: &CheckEnv,
) -> Result<CheckReport, WorkspaceError> {
    let targets = collect_files(paths)?;
    let mut map = SourceMap::new();
    let mut entries: Vec<Entry<'_>> = Vec::new();
    for c in context {
        let replaced = targets
            .iter()
            .any(|t| t.ends_with(Path::new(c.name)) && !c.name.is_empty());
        if replaced {
            continue;
        }
        let kind = FileKind::from_name(c.name);
        // A given tree is used only for text `load_bytes` would accept as it is.
        let accepted = c
            .ast
            .and_then(|ast| decode(c.text.as_bytes()).text.map(|t| (ast, t)));
        let entry = match accepted {
            Some((ast, text)) => Entry {
                checked: false,
                id: map.add(c.name, text),
                kind,
                given: Some(ast),
                loaded: None,
            },
            None => {
                let f = load_bytes(&mut map, c.name, Path::new(c.name), c.text.as_bytes());
                Entry {
                    checked: false,
                    id: f.id,
                    kind: f.kind,
                    given: None,
                    loaded: Some(f),
                }
            }
        };
        entries.push(entry);
    }
    for t in &targets {
        let f = load(&mut map, t)?;
        entries.push(Entry {
            checked: true,
            id: f.id,
            kind: f.kind,
            given: None,
            loaded: Some(f),
        });
    }
    let inputs: Vec<CheckInput<'_>> = entries
        .iter()
        .filter_map(|e| {
            e.ast().map(|ast| CheckInput {
                file: e.id,
                kind: e.kind,
                ast,
            })
        })
        .collect();
    let analysis = check::analyze(&inputs, env);
    let checked: Vec<FileId> = entries.iter().filter(|e| e.checked).map(|e| e.id).collect();
    let mut diagnostics: Vec<Diagnostic> = entries
        .iter()
        .filter(|e| e.checked)
        .flat_map(|e| e.diagnostics().iter().cloned())
        .collect();
    diagnostics.extend(
        analysis
            .diagnostics
            .into_iter()
            .filter(|d| d.file.is_none_or(|f| checked.contains(&f))),
    );
    diagnostic::sort(&mut diagnostics);
    Ok(CheckReport {
        sources: map,
        files: checked,
        diagnostics,
        symbols: analysis.symbols,
    })
}

/// What formatting one file came to.
#[derive(Debug)]
pub enum FmtOutcome {
    /// Already canonical.
    Unchanged,
    /// The canonical text, different from the file's.
    Changed(String),
    /// Not formatted: the file has errors (or bad bytes).
    Refused(Vec<Diagnostic>),
}

/// Formats one file (does not write it).
pub fn format_path(
    map: &mut SourceMap,
    path: &Path,
) -> Result<(FileId, FmtOutcome), WorkspaceError> {
    let bytes = fs::read(path).map_err(|e| io(path, e))?;
    let name = path.display().to_string();
    let decoded = decode(&bytes);
    let Some(text) = decoded.text else {
        let id = map.add(name, decoded.display_text);
        let d = decoded
            .problem
            .map(|p| vec![p.diagnostic(id, map.text(id))])
            .unwrap_or_default();
        return Ok((id, FmtOutcome::Refused(d)));
    };
    let id = map.add(name, text);
    let text = map.text(id);
    Ok(match format_file(id, text) {
        Ok(out) if out == text => (id, FmtOutcome::Unchanged),
        Ok(out) => (id, FmtOutcome::Changed(out)),
        Err(d) => (id, FmtOutcome::Refused(d)),
    })
}

/// Replaces `path`'s contents with `text` atomically: the text goes to a temporary file in the
/// same folder (so the rename cannot cross file systems), is flushed to disk, takes the old
/// file's permissions, and is renamed over the old file. An interrupted run leaves either the
/// old file or the new one, never a mix, and no temporary file behind (it is deleted on error).
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    // Through a symbolic link, rewrite the file it points to (renaming over the link would
    // replace the link by a copy).
    let real = fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let path = real.as_path();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".prehensile-fmt-")
        .suffix(".tmp")
        .tempfile_in(&dir)?;
    tmp.write_all(text.as_bytes())?;
    tmp.as_file().sync_all()?;
    if let Ok(meta) = fs::metadata(path) {
        fs::set_permissions(tmp.path(), meta.permissions())?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
