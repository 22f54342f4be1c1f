//! `prehensile plan FILE [--hand NAME] [--format text|json|md|html] [--output PATH] [--kb DIR]`
//! and `prehensile plan --batch DIR_OR_LIST [--output PATH]`.
//!
//! `md` and `html` are the reports of docs/REPORTS.md: Markdown with its diagrams written beside
//! `--output` (`PATH`'s stem `.taxonomy.svg`, `.views.svg`, `.force_angle.svg`; text stand-ins
//! only on standard output), or one self-contained HTML page.
//!
//! One file: exit 0 with a grasp, 1 with none (status `no_grasp`, or `non_prehensile`: a hook,
//! platform or push a robot hand cannot execute), 2 on bad input. A batch plans
//! every `.grasp` file of a folder (sorted by name), or every file a list names (one path a line,
//! relative to the list's folder; blank lines and `#` comments skipped), on all cores, and
//! writes one JSON line per file in input order; a file that fails gives a line with status
//! `error` and its message, and the rest go on; the counts per status go to stderr. Exit 2 if any
//! file failed, else 1 if any has no grasp (or only a non-prehensile hold), else 0. A progress
//! bar goes to stderr when it is a terminal.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use rayon::prelude::*;

use super::Outcome;
use super::choose::{emit_diagnostics, load_kb};
use crate::builtins::registry;
use crate::engine::RunOptions;
use crate::kb::KnowledgeBase;
use crate::planner::text::{TextOptions, render};
use crate::planner::{PlanOptions, SCHEMA, Status, plan_file, plan_with};
use crate::problem::{LoadOptions, load_file};

/// Output formats of `plan`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlanFormat {
    /// For people.
    Text,
    /// The documented schema (docs/PLAN_JSON.md).
    Json,
    /// Markdown report (diagrams as SVG files beside --output).
    Md,
    /// Self-contained HTML report.
    Html,
}

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// The problem file (.grasp)
    #[arg(required_unless_present = "batch", conflicts_with = "batch")]
    pub file: Option<PathBuf>,
    /// Plan every .grasp file of a folder, or every file a list names (one a line), on all
    /// cores, writing JSON Lines
    #[arg(long, value_name = "DIR_OR_LIST")]
    pub batch: Option<PathBuf>,
    /// Use this library hand instead of the problem's
    #[arg(long)]
    pub hand: Option<String>,
    /// Output format (text by default; a batch writes JSON Lines)
    #[arg(long, value_enum)]
    pub format: Option<PlanFormat>,
    /// Write to this file instead of standard output
    #[arg(long, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// Load the knowledge base from this folder instead of the shipped one
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
    /// Choose the grasp type among this taxonomy's grasps (`cutkosky`, `feix`); default: the
    /// hand's `taxonomy` slot, else cutkosky. One file only
    #[arg(long, value_name = "NAME", conflicts_with = "batch")]
    pub taxonomy: Option<String>,
}

fn write_out(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(p) => {
            std::fs::write(p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))
        }
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| format!("standard output: {e}"))
        }
    }
}

pub fn run(args: PlanArgs) -> Outcome {
    let kb = match load_kb(args.kb.as_deref(), "plan") {
        Ok(kb) => kb,
        Err(o) => return o,
    };
    if let Err(o) = super::check_hand_option(&kb, args.hand.as_deref(), "plan") {
        return o;
    }
    if let Err(o) = super::choose::check_taxonomy_option(&kb, args.taxonomy.as_deref(), "plan") {
        return o;
    }
    let opts = LoadOptions {
        hand: args.hand.clone(),
    };
    if let Some(batch) = &args.batch {
        if matches!(args.format, Some(f) if f != PlanFormat::Json) {
            return super::input_error("plan", "--batch writes JSON Lines only (--format json)");
        }
        return run_batch(batch, &kb, &opts, args.output.as_deref());
    }
    let Some(file) = &args.file else {
        return super::input_error("plan", "give a problem file or --batch DIR_OR_LIST");
    };
    let format = args.format.unwrap_or(PlanFormat::Text);
    let loaded = match load_file(file, &kb, &registry(), &opts) {
        Ok(l) => l,
        Err(f) => {
            emit_diagnostics(&f.diagnostics, &f.sources);
            return super::input_error("plan", f);
        }
    };
    emit_diagnostics(&loaded.warnings, &loaded.sources);
    let run_opts = RunOptions {
        taxonomy: args.taxonomy.clone(),
        ..RunOptions::default()
    };
    let inf = match loaded.problem.infer(&kb, &run_opts) {
        Ok(i) => i,
        Err(e) => return super::input_error("plan", e),
    };
    // The text answer draws nothing: skip the silhouettes.
    let opts = PlanOptions {
        drawing: format != PlanFormat::Text,
    };
    let p = match plan_with(&loaded.problem, &inf, &opts) {
        Ok(p) => p,
        Err(e) => return super::input_error("plan", format!("{}: {e}", file.display())),
    };
    let text = match format {
        PlanFormat::Json => match p.to_json() {
            Ok(s) => s + "\n",
            Err(e) => return super::input_error("plan", e),
        },
        PlanFormat::Md | PlanFormat::Html => {
            let report = crate::report::build(Some(&p), &inf);
            let as_md = format == PlanFormat::Md;
            match (&args.output, as_md) {
                (Some(path), _) => {
                    let f = if as_md {
                        crate::report::ReportFormat::Markdown
                    } else {
                        crate::report::ReportFormat::Html
                    };
                    if let Err(e) = crate::report::write_as(&report, f, path) {
                        return super::input_error("plan", e);
                    }
                    return plan_outcome(&p);
                }
                (None, true) => crate::report::markdown::render(&report, &Default::default()).text,
                (None, false) => crate::report::html::render(&report),
            }
        }
        PlanFormat::Text => render(&p, &TextOptions::default()),
    };
    if let Err(e) = write_out(args.output.as_deref(), &text) {
        return super::input_error("plan", e);
    }
    plan_outcome(&p)
}

/// Exit 0 with a grasp, 1 (and the reason on stderr) without: no grasp, or a non-prehensile
/// hold the hand cannot execute (like no grasp, a finding about the problem, not bad input).
fn plan_outcome(p: &crate::planner::Plan) -> Outcome {
    let what = match p.status {
        Status::Ok => return Outcome::Success,
        Status::NoGrasp => "no grasp",
        Status::NonPrehensile => "non-prehensile, no grip",
    };
    eprintln!(
        "prehensile plan: {what}: {}",
        p.reason.as_deref().unwrap_or("no grip was found")
    );
    Outcome::Findings
}

/// The files of a batch: a folder's .grasp files by name, or the lines of a list file.
pub fn batch_files(path: &Path) -> Result<Vec<PathBuf>, String> {
    if path.is_dir() {
        let rd = std::fs::read_dir(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut files: Vec<PathBuf> = rd
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "grasp"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(format!(
                "{}: no .grasp files in this folder",
                path.display()
            ));
        }
        return Ok(files);
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new(""));
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let p = PathBuf::from(l);
            if p.is_absolute() { p } else { base.join(p) }
        })
        .collect())
}

/// One JSON line of a batch and its status (`None` for an error).
fn batch_line(file: &Path, kb: &KnowledgeBase, opts: &LoadOptions) -> (String, Option<Status>) {
    let error = |msg: String| {
        let v = serde_json::json!({
            "schema": SCHEMA,
            "status": "error",
            "file": file.display().to_string(),
            "error": msg,
        });
        (v.to_string(), None)
    };
    match plan_file(file, kb, opts) {
        Ok(p) => match p.to_json_line() {
            Ok(line) => (line, Some(p.status)),
            Err(e) => error(e.to_string()),
        },
        Err(e) => error(e.to_string()),
    }
}

fn run_batch(
    list: &Path,
    kb: &KnowledgeBase,
    opts: &LoadOptions,
    output: Option<&Path>,
) -> Outcome {
    let files = match batch_files(list) {
        Ok(f) => f,
        Err(e) => return super::input_error("plan", e),
    };
    let bar = std::io::stderr().is_terminal().then(|| {
        let pb = indicatif::ProgressBar::new(files.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "planning {bar:40} {pos}/{len} {elapsed_precise} {msg}",
        ) {
            pb.set_style(style);
        }
        pb
    });
    let lines: Vec<(String, Option<Status>)> = files
        .par_iter()
        .map(|f| {
            let r = batch_line(f, kb, opts);
            if let Some(b) = &bar {
                b.inc(1);
            }
            r
        })
        .collect();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut text = String::new();
    let (mut ok, mut none, mut hold, mut errors) = (0usize, 0usize, 0usize, 0usize);
    for (line, status) in &lines {
        text.push_str(line);
        text.push('\n');
        match status {
            None => errors += 1,
            Some(Status::Ok) => ok += 1,
            Some(Status::NoGrasp) => none += 1,
            Some(Status::NonPrehensile) => hold += 1,
        }
    }
    if let Err(e) = write_out(output, &text) {
        return super::input_error("plan", e);
    }
    eprintln!(
        "prehensile plan: {} files: {ok} ok, {none} no_grasp, {hold} non_prehensile, {errors} error",
        lines.len()
    );
    if errors > 0 {
        Outcome::InputError
    } else if none + hold > 0 {
        Outcome::Findings
    } else {
        Outcome::Success
    }
}
