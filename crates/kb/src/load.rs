//! Loading the knowledge base from text: the copy embedded in the binary, a folder (`--kb DIR`)
//! or files in memory. Every file is parsed and the files are checked together by the dsl
//! checker; any error stops loading, with diagnostics that point into the files.

use std::fmt;
use std::path::{Path, PathBuf};

use dsl::check::{CheckEnv, CheckInput, check};
use dsl::diagnostic::{self, Diagnostic};
use dsl::parse;
use dsl::source::{FileKind, SourceMap};
use dsl::workspace::collect_files;
use engine::Registry;

use super::{KbFile, KnowledgeBase};

/// The code of a problem found while building the knowledge base after it checked clean.
pub const KB_ERROR: &str = diagnostic::code::BUILD;
/// The code of a non-fatal finding of the build (a repeated friction pair).
pub const KB_WARNING: &str = diagnostic::code::BUILD_WARNING;

/// The extensions a knowledge base is made of.
pub const KB_EXTENSIONS: [&str; 3] = ["tax", "rules", "facts"];

/// Why the knowledge base could not be loaded: diagnostics (errors and warnings, sorted) and the
/// files they point into.
#[derive(Debug)]
pub struct KbError {
    /// The findings, sorted by file and position.
    pub diagnostics: Vec<Diagnostic>,
    /// The files they point into.
    pub sources: SourceMap,
    /// Set when files could not be read at all.
    pub io: Option<String>,
}

impl KbError {
    fn io(message: String) -> KbError {
        KbError {
            diagnostics: Vec::new(),
            sources: SourceMap::new(),
            io: Some(message),
        }
    }

    /// The diagnostics as plain text, like a compiler prints them.
    pub fn render(&self) -> String {
        let mut s = diagnostic::render_plain(&self.diagnostics, &self.sources);
        if let Some(m) = &self.io {
            s.push_str(m);
            s.push('\n');
        }
        s
    }
}

impl fmt::Display for KbError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(m) = &self.io {
            return f.write_str(m);
        }
        let (errors, warnings) = diagnostic::count(&self.diagnostics);
        write!(
            f,
            "the knowledge base does not load: {errors} error{}, {warnings} warning{}",
            if errors == 1 { "" } else { "s" },
            if warnings == 1 { "" } else { "s" }
        )
    }
}

impl std::error::Error for KbError {}

/// The knowledge-base files under `dir` (`.tax`, `.rules`, `.facts`), named by their path
/// relative to `dir` with `/` separators, sorted.
///
/// A folder laid out as the repository is (a `rules/` or `taxonomy/` folder in it) is read from
/// those two folders only, so `--kb .` in a clone does not pick up the test fixtures.
pub fn sources_in_dir(dir: &Path) -> Result<Vec<(String, String)>, String> {
    let layout: Vec<PathBuf> = KB_FOLDERS
        .iter()
        .map(|f| dir.join(f))
        .filter(|p| p.is_dir())
        .collect();
    let roots = if layout.is_empty() {
        vec![dir.to_path_buf()]
    } else {
        layout
    };
    let files = collect_files(&roots).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for f in files {
        let is_kb = f
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| KB_EXTENSIONS.contains(&e));
        if !is_kb {
            continue;
        }
        let rel: PathBuf = f
            .strip_prefix(dir)
            .map(Path::to_path_buf)
            .unwrap_or_else(|_| f.clone());
        let name = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        let text =
            std::fs::read_to_string(&f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
        out.push((name, text));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    if out.is_empty() {
        return Err(format!(
            "{} holds no knowledge-base files (.tax, .rules, .facts)",
            dir.display()
        ));
    }
    Ok(out)
}

/// The folders of a knowledge base laid out as the repository is.
pub const KB_FOLDERS: [&str; 2] = ["rules", "taxonomy"];

/// When `dir` holds a knowledge base laid out as the repository is (`rules/`, `taxonomy/`)
/// whose files differ from the embedded ones: the names of the files that differ, are missing
/// or are new. `None` when `dir` has no such folders or they match.
pub fn differs_from_embedded(dir: &Path) -> Option<Vec<String>> {
    if !KB_FOLDERS.iter().any(|f| dir.join(f).is_dir()) {
        return None;
    }
    let here = sources_in_dir(dir).ok()?;
    let built: std::collections::BTreeMap<String, String> =
        embedded_sources().into_iter().collect();
    let here: std::collections::BTreeMap<String, String> = here.into_iter().collect();
    let changed: Vec<String> = built
        .keys()
        .chain(here.keys())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .filter(|name| built.get(*name) != here.get(*name))
        .cloned()
        .collect();
    (!changed.is_empty()).then_some(changed)
}

/// The shipped files as (relative path, text), in the embedded order.
pub fn embedded_sources() -> Vec<(String, String)> {
    super::embedded::FILES
        .iter()
        .map(|(p, t)| (p.to_string(), t.to_string()))
        .collect()
}

impl KnowledgeBase {
    /// The knowledge base in `dir`, or the embedded one when `dir` is `None` (`--kb DIR`).
    pub fn load(dir: Option<&Path>, registry: &Registry) -> Result<KnowledgeBase, KbError> {
        match dir {
            Some(d) => KnowledgeBase::from_dir(d, registry),
            None => KnowledgeBase::embedded(registry),
        }
    }

    /// The shipped knowledge base, embedded in the binary.
    pub fn embedded(registry: &Registry) -> Result<KnowledgeBase, KbError> {
        KnowledgeBase::from_sources(embedded_sources(), registry)
    }

    /// The knowledge base in a folder (every `.tax`, `.rules`, `.facts` file below it).
    pub fn from_dir(dir: &Path, registry: &Registry) -> Result<KnowledgeBase, KbError> {
        let files = sources_in_dir(dir).map_err(KbError::io)?;
        KnowledgeBase::from_sources(files, registry)
    }

    /// The knowledge base made of these (name, text) files, in this order.
    pub fn from_sources(
        files: Vec<(String, String)>,
        registry: &Registry,
    ) -> Result<KnowledgeBase, KbError> {
        let mut sources = SourceMap::new();
        let mut parsed = Vec::with_capacity(files.len());
        let mut diagnostics = Vec::new();
        for (name, text) in &files {
            let id = sources.add(name.clone(), text.clone());
            let p = parse(id, text);
            diagnostics.extend(p.diagnostics.iter().cloned());
            parsed.push((id, FileKind::from_name(name), p));
        }
        let inputs: Vec<CheckInput<'_>> = parsed
            .iter()
            .map(|(id, kind, p)| CheckInput {
                file: *id,
                kind: *kind,
                ast: &p.ast,
            })
            .collect();
        let env = CheckEnv::with_builtins(registry.signatures());
        diagnostics.extend(check(&inputs, &env));
        diagnostic::sort(&mut diagnostics);
        if diagnostics.iter().any(Diagnostic::is_error) {
            return Err(KbError {
                diagnostics,
                sources,
                io: None,
            });
        }
        let kb_files: Vec<KbFile> = files
            .into_iter()
            .zip(parsed)
            .map(|((path, text), (id, _, p))| KbFile {
                id,
                path,
                text,
                ast: p.ast,
            })
            .collect();
        match KnowledgeBase::build(kb_files, registry) {
            Ok(mut kb) => {
                diagnostics.append(&mut kb.diagnostics);
                kb.diagnostics = diagnostics;
                kb.sources = sources;
                Ok(kb)
            }
            Err(errors) => {
                diagnostics.extend(errors);
                diagnostic::sort(&mut diagnostics);
                Err(KbError {
                    diagnostics,
                    sources,
                    io: None,
                })
            }
        }
    }

    /// Every file as (relative path, text): the context for checking other files against this
    /// knowledge base.
    pub fn sources(&self) -> Vec<(String, String)> {
        self.files
            .iter()
            .map(|f| (f.path.clone(), f.text.clone()))
            .collect()
    }

    /// Every file with its parsed tree: the context for checking other files against this
    /// knowledge base without parsing its files again.
    pub fn context_files(&self) -> Vec<dsl::workspace::ContextFile<'_>> {
        self.files
            .iter()
            .map(|f| dsl::workspace::ContextFile {
                name: &f.path,
                text: &f.text,
                ast: Some(&f.ast),
            })
            .collect()
    }

    /// Warnings found while loading (checker warnings and build warnings), with their files.
    pub fn diagnostics(&self) -> (&[Diagnostic], &SourceMap) {
        (&self.diagnostics, &self.sources)
    }
}
