//! Reading a problem file: checked against the knowledge base (so an unknown slot or hand is a
//! diagnostic with a caret), then loaded.

use std::path::Path;

use dsl::check::CheckEnv;
use dsl::diagnostic::{self, Diagnostic, Label, Severity, code};
use dsl::parse;
use dsl::source::{FileId, SourceMap};
use dsl::workspace::check_paths_with;
use engine::Registry;
use kb::KnowledgeBase;

use super::{LoadOptions, Problem, ProblemError, base_dir_of};

/// Why a problem file did not load: diagnostics into `sources`, or a message.
#[derive(Debug)]
pub struct LoadFailure {
    /// The checker's and the loader's diagnostics, sorted.
    pub diagnostics: Vec<Diagnostic>,
    /// The files the diagnostics point into.
    pub sources: SourceMap,
    /// A failure that is not about the text (a folder given, an unreadable file).
    pub message: Option<String>,
}

impl LoadFailure {
    /// Plain-text rendering, like a compiler's.
    pub fn render(&self) -> String {
        let mut s = diagnostic::render_plain(&self.diagnostics, &self.sources);
        if let Some(m) = &self.message {
            s.push_str(m);
            s.push('\n');
        }
        s
    }
}

impl std::fmt::Display for LoadFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.message {
            Some(m) => f.write_str(m),
            None => {
                let (e, _) = diagnostic::count(&self.diagnostics);
                write!(
                    f,
                    "the problem has {e} error{}",
                    if e == 1 { "" } else { "s" }
                )
            }
        }
    }
}

/// A loaded problem with the warnings its file raised.
#[derive(Debug)]
pub struct Loaded {
    /// The problem, ready for inference.
    pub problem: Problem,
    /// The checker's warnings about the file.
    pub warnings: Vec<Diagnostic>,
    /// The files the warnings point into.
    pub sources: SourceMap,
}

/// Turns a loader error into a diagnostic in `file`.
pub fn problem_diagnostic(e: &ProblemError, file: FileId) -> Diagnostic {
    match e {
        ProblemError::Invalid { diagnostic, .. } => {
            let mut d = (**diagnostic).clone();
            for l in &mut d.labels {
                l.file = file;
            }
            d.file = Some(file);
            d
        }
        ProblemError::Geometry { span, source, .. } => {
            Diagnostic::new(Severity::Error, code::VALUE_RANGE, source.to_string())
                .with_label(Label::primary(file, *span, "this object"))
        }
        ProblemError::UnknownHand { .. } => {
            Diagnostic::new(Severity::Error, code::UNKNOWN_HAND, e.to_string()).with_file(file)
        }
    }
}

/// Checks `path` against the knowledge base, then loads it. Mesh paths are relative to the
/// file's folder.
pub fn load_file(
    path: &Path,
    kb: &KnowledgeBase,
    registry: &Registry,
    opts: &LoadOptions,
) -> Result<Loaded, LoadFailure> {
    // `check_paths` walks folders; a problem is one file, and planning the first file of a
    // folder in silence would answer a question nobody asked.
    if path.is_dir() {
        return Err(LoadFailure {
            diagnostics: Vec::new(),
            sources: SourceMap::new(),
            message: Some(format!(
                "{}: is a folder; give one problem file (plan --batch plans every file of a folder)",
                path.display()
            )),
        });
    }
    let env = CheckEnv::with_builtins(registry.signatures());
    // The knowledge base keeps the trees of its files: checking the problem against them costs
    // no second parse of every rule, fact and taxonomy file.
    let context = kb.context_files();
    let report =
        check_paths_with(&[path.to_path_buf()], &context, &env).map_err(|e| LoadFailure {
            diagnostics: Vec::new(),
            sources: SourceMap::new(),
            message: Some(e.to_string()),
        })?;
    let (errors, _) = report.counts();
    if errors > 0 {
        return Err(LoadFailure {
            diagnostics: report.diagnostics,
            sources: report.sources,
            message: None,
        });
    }
    let Some(&id) = report.files.first() else {
        return Err(LoadFailure {
            diagnostics: Vec::new(),
            sources: report.sources,
            message: Some(format!("{}: not a problem file", path.display())),
        });
    };
    let name = report.sources.name(id).to_string();
    let text = report.sources.text(id).to_string();
    let parsed = parse(id, &text);
    let base = base_dir_of(path);
    match Problem::from_source(&name, &text, &parsed.ast, base.as_deref(), kb, opts) {
        Ok(problem) => Ok(Loaded {
            problem,
            warnings: report.diagnostics,
            sources: report.sources,
        }),
        Err(e) => {
            let mut diagnostics = report.diagnostics;
            diagnostics.push(problem_diagnostic(&e, id));
            diagnostic::sort(&mut diagnostics);
            Err(LoadFailure {
                diagnostics,
                sources: report.sources,
                message: None,
            })
        }
    }
}
