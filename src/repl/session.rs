//! The session's state and [`Session::execute`], which runs one entry (a command or grasp-language
//! statements) and returns its text and whether it succeeded. Nothing here reads a terminal or
//! prints: the front ends do.

use std::path::{Path, PathBuf};

use crate::builtins::registry;
use crate::dsl::check::{CheckEnv, CheckInput, Symbols, analyze};
use crate::dsl::diagnostic::{self, Diagnostic};
use crate::dsl::parse;
use crate::dsl::parser::Parsed;
use crate::dsl::source::{FileId, FileKind, SourceMap, decode};
use crate::engine::{Inference, Registry, RunOptions};
use crate::kb::{KbError, KnowledgeBase, embedded_sources, sources_in_dir};
use crate::planner::Plan;
use crate::problem::Problem;

use super::input::{EntryKind, classify};
use super::session_problem::{Override, Stated};

/// How a session starts.
#[derive(Clone, Debug)]
pub struct SessionOptions {
    /// The knowledge base's folder (`--kb DIR`); the shipped one when `None`.
    pub kb_dir: Option<PathBuf>,
    /// ANSI colours in diagnostics and marks (the terminal front end).
    pub color: bool,
    /// Most rule firings of one inference.
    pub firing_limit: u32,
}

impl Default for SessionOptions {
    fn default() -> SessionOptions {
        SessionOptions {
            kb_dir: None,
            color: false,
            firing_limit: RunOptions::default().firing_limit,
        }
    }
}

/// What one entry printed and whether it succeeded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CommandOutput {
    /// The text to show, ending with a newline unless empty.
    pub text: String,
    /// False when the entry was a mistake (a diagnostic, an unknown name, a failed load).
    pub ok: bool,
}

impl CommandOutput {
    pub(crate) fn from_reply(r: Reply) -> CommandOutput {
        let (mut text, ok) = match r {
            Ok(t) => (t, true),
            Err(t) => (t, false),
        };
        if !text.is_empty() && !text.ends_with('\n') {
            text.push('\n');
        }
        CommandOutput { text, ok }
    }
}

/// An entry's text: `Ok` when it succeeded, `Err` when it failed (both are shown).
pub(crate) type Reply = Result<String, String>;

/// A knowledge-base file the session added with `load` (re-read by `reload`).
#[derive(Clone, Debug)]
pub(crate) struct ExtraFile {
    pub path: PathBuf,
    /// The name it has in diagnostics and rule locations (the path as given).
    pub name: String,
    pub text: String,
}

/// Rules typed in the session: one source per entry, named `<repl:N>`, holding only its rules.
#[derive(Clone, Debug)]
pub(crate) struct TypedSource {
    pub name: String,
    pub text: String,
}

/// The knowledge base with the declarations the checker resolved from it.
pub(crate) struct KbState {
    pub kb: KnowledgeBase,
    pub symbols: Symbols,
}

/// The last inference, the problem it ran on, and the plan made from it (if `plan` ran).
pub(crate) struct Run {
    pub problem: Problem,
    pub inference: Inference,
    pub plan: Option<Plan>,
}

/// A parsed file checked with the knowledge base as context.
pub(crate) struct Checked {
    pub parsed: Parsed,
    /// Parse and check diagnostics of this file only, sorted.
    pub diagnostics: Vec<Diagnostic>,
    pub sources: SourceMap,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// One interactive session: the knowledge base and where it came from, the problem's entities
/// and facts as the user stated them, the last inference, and the trace switch.
pub struct Session {
    pub(crate) opts: SessionOptions,
    pub(crate) registry: Registry,
    pub(crate) kb: KbState,
    /// The knowledge base's own files as last read (from `--kb DIR` or embedded).
    pub(crate) base: Vec<(String, String)>,
    pub(crate) extras: Vec<ExtraFile>,
    pub(crate) typed: Vec<TypedSource>,
    /// The entities stated, at most one per kind, in the order object, task, hand, scene.
    pub(crate) stated: Vec<Stated>,
    /// `set` commands, in the order given.
    pub(crate) overrides: Vec<Override>,
    pub(crate) last: Option<Run>,
    /// The last inference reflects the current facts and rules.
    pub(crate) fresh: bool,
    pub(crate) trace: bool,
    /// Entries executed so far; entry N's text is the source `<repl:N>`.
    pub(crate) entries: u32,
    pub(crate) quit: bool,
    pub(crate) failures: u32,
}

impl Session {
    /// Loads the knowledge base and starts an empty session.
    pub fn new(opts: SessionOptions) -> Result<Session, KbError> {
        let registry = registry();
        let base = read_base(opts.kb_dir.as_deref())?;
        let kb = build_kb(&registry, &base, &[], &[])?;
        Ok(Session {
            opts,
            registry,
            kb,
            base,
            extras: Vec::new(),
            typed: Vec::new(),
            stated: Vec::new(),
            overrides: Vec::new(),
            last: None,
            fresh: false,
            trace: false,
            entries: 0,
            quit: false,
            failures: 0,
        })
    }

    /// Runs one entry: a command (`why-not cutkosky.tripod`) or grasp-language statements
    /// (`object mug { ... }`, `rule ... end`). A failed entry leaves the state as it was.
    pub fn execute(&mut self, input: &str) -> CommandOutput {
        self.entries += 1;
        let reply = match classify(input) {
            EntryKind::Empty => Ok(String::new()),
            EntryKind::Command(c) => self.command(c, input),
            EntryKind::Statement => self.statements(input),
            EntryKind::Unknown(w) => Err(self.unknown_command(w)),
        };
        let out = CommandOutput::from_reply(reply);
        if !out.ok {
            self.failures += 1;
        }
        out
    }

    /// Loads a file as `load PATH` does (the `FILE` of `prehensile repl FILE`).
    pub fn load_path(&mut self, path: &Path) -> CommandOutput {
        self.entries += 1;
        let out = CommandOutput::from_reply(self.load(path));
        if !out.ok {
            self.failures += 1;
        }
        out
    }

    /// True after `quit` or `exit`.
    pub fn wants_quit(&self) -> bool {
        self.quit
    }

    /// How many entries failed so far.
    pub fn failures(&self) -> u32 {
        self.failures
    }

    /// The knowledge base in use.
    pub fn knowledge_base(&self) -> &KnowledgeBase {
        &self.kb.kb
    }

    /// The last inference, if one ran since the session started (it may predate later edits).
    pub fn inference(&self) -> Option<&Inference> {
        self.last.as_ref().map(|r| &r.inference)
    }

    /// The plan `plan` made, while it still reflects the facts and rules.
    pub fn last_plan(&self) -> Option<&Plan> {
        self.last
            .as_ref()
            .filter(|_| self.fresh)
            .and_then(|r| r.plan.as_ref())
    }

    /// The source name of the entry being executed.
    pub(crate) fn entry_name(&self) -> String {
        format!("<repl:{}>", self.entries)
    }

    /// `error: MESSAGE`, in red on a terminal.
    pub(crate) fn error(&self, message: impl std::fmt::Display) -> String {
        if self.opts.color {
            format!("\x1b[1;31merror\x1b[0m: {message}")
        } else {
            format!("error: {message}")
        }
    }

    /// Diagnostics as text, coloured on a terminal.
    pub(crate) fn render(&self, diags: &[Diagnostic], sources: &SourceMap) -> String {
        let mut out = Vec::new();
        // Writing to a Vec cannot fail.
        let _ = diagnostic::emit(&mut out, diags, sources, self.opts.color);
        String::from_utf8_lossy(&out).into_owned()
    }

    fn unknown_command(&self, word: &str) -> String {
        let mut candidates: Vec<&str> = super::input::COMMANDS.to_vec();
        candidates.extend(super::input::STATEMENT_WORDS);
        let hint = crate::dsl::suggest::closest(word, candidates)
            .map(|c| format!(" (did you mean `{c}`?)"))
            .unwrap_or_default();
        self.error(format!(
            "unknown command `{word}`{hint}; `help` lists the commands"
        ))
    }

    /// Marks the last inference out of date.
    pub(crate) fn changed(&mut self) {
        self.fresh = false;
    }

    /// Parses `text` (the file `name`) and checks it with the knowledge base's files as context.
    /// `display` is what diagnostics show (the text before items were blanked out); it has the
    /// same length and line breaks as `text`.
    pub(crate) fn check_with_kb(
        &self,
        name: &str,
        text: &str,
        display: &str,
        kind: FileKind,
    ) -> Checked {
        let mut sources = SourceMap::new();
        let kb_ids: Vec<FileId> = self
            .kb
            .kb
            .files()
            .iter()
            .map(|f| sources.add(f.path.clone(), f.text.clone()))
            .collect();
        let file = sources.add(name.to_string(), display.to_string());
        let parsed = parse(file, text);
        let mut inputs: Vec<CheckInput<'_>> = self
            .kb
            .kb
            .files()
            .iter()
            .zip(&kb_ids)
            .map(|(f, id)| CheckInput {
                file: *id,
                kind: FileKind::from_name(&f.path),
                ast: &f.ast,
            })
            .collect();
        inputs.push(CheckInput {
            file,
            kind,
            ast: &parsed.ast,
        });
        let env = CheckEnv::with_builtins(self.registry.signatures());
        let analysis = analyze(&inputs, &env);
        let mut diagnostics = parsed.diagnostics.clone();
        diagnostics.extend(
            analysis
                .diagnostics
                .into_iter()
                .filter(|d| d.file == Some(file)),
        );
        diagnostic::sort(&mut diagnostics);
        Checked {
            parsed,
            diagnostics,
            sources,
        }
    }

    /// Builds the knowledge base from the base files, the loaded files and the typed rules.
    pub(crate) fn rebuild(
        &self,
        base: &[(String, String)],
        extras: &[ExtraFile],
        typed: &[TypedSource],
    ) -> Result<KbState, KbError> {
        build_kb(&self.registry, base, extras, typed)
    }
}

/// The knowledge base's own files: the folder's, or the embedded copy.
pub(crate) fn read_base(dir: Option<&Path>) -> Result<Vec<(String, String)>, KbError> {
    match dir {
        Some(d) => sources_in_dir(d).map_err(|m| KbError {
            diagnostics: Vec::new(),
            sources: SourceMap::new(),
            io: Some(m),
        }),
        None => Ok(embedded_sources()),
    }
}

fn build_kb(
    registry: &Registry,
    base: &[(String, String)],
    extras: &[ExtraFile],
    typed: &[TypedSource],
) -> Result<KbState, KbError> {
    let mut files = base.to_vec();
    files.extend(extras.iter().map(|e| (e.name.clone(), e.text.clone())));
    files.extend(typed.iter().map(|t| (t.name.clone(), t.text.clone())));
    let kb = KnowledgeBase::from_sources(files, registry)?;
    let symbols = symbols_of(&kb, registry);
    Ok(KbState { kb, symbols })
}

/// The checker's view of a loaded knowledge base: slot types, hands, rules, nodes.
fn symbols_of(kb: &KnowledgeBase, registry: &Registry) -> Symbols {
    let mut sources = SourceMap::new();
    let ids: Vec<FileId> = kb
        .files()
        .iter()
        .map(|f| sources.add(f.path.clone(), String::new()))
        .collect();
    let inputs: Vec<CheckInput<'_>> = kb
        .files()
        .iter()
        .zip(&ids)
        .map(|(f, id)| CheckInput {
            file: *id,
            kind: FileKind::from_name(&f.path),
            ast: &f.ast,
        })
        .collect();
    analyze(&inputs, &CheckEnv::with_builtins(registry.signatures())).symbols
}

/// Why a file's text could not be had.
pub(crate) enum ReadFailure {
    /// It could not be read at all.
    Io(String),
    /// Its bytes are not grasp-language text (binary, not UTF-8, too large).
    Bytes(Vec<Diagnostic>, SourceMap),
}

/// Reads a file as grasp-language text; bad bytes become a diagnostic.
pub(crate) fn read_text(path: &Path, name: &str) -> Result<String, ReadFailure> {
    let bytes = std::fs::read(path).map_err(|e| {
        ReadFailure::Io(if e.kind() == std::io::ErrorKind::NotFound {
            format!("{name}: no such file")
        } else {
            format!("cannot read {name}: {e}")
        })
    })?;
    let decoded = decode(&bytes);
    match decoded.text {
        Some(t) => Ok(t),
        None => {
            let mut sources = SourceMap::new();
            let id = sources.add(name.to_string(), decoded.display_text.clone());
            let diags = decoded
                .problem
                .map(|p| vec![p.diagnostic(id, &decoded.display_text)])
                .unwrap_or_default();
            Err(ReadFailure::Bytes(diags, sources))
        }
    }
}

impl Session {
    /// The text of a read failure.
    pub(crate) fn read_failure(&self, f: ReadFailure) -> String {
        match f {
            ReadFailure::Io(m) => self.error(m),
            ReadFailure::Bytes(d, s) => self.render(&d, &s),
        }
    }
}
