//! `prehensile choose FILE [--format text|json] [--hand NAME] [--taxonomy NAME] [--kb DIR]`:
//! the grasp type only (no grip geometry), in the taxonomy `--taxonomy` names, else the one the
//! hand's `taxonomy` slot names, else Cutkosky's. Exit 0 with a choice, 1 when no grasp is realisable, 2 on bad input
//! (with diagnostics).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde::Serialize;

use super::Outcome;
use crate::builtins::registry;
use crate::dsl::diagnostic::{self, Diagnostic};
use crate::dsl::source::SourceMap;
use crate::engine::render::{TextOptions, inference_text};
use crate::engine::{Comparison, Inference, RunOptions, Why, WhyNot};
use crate::kb::KnowledgeBase;
use crate::problem::{LoadOptions, load_file};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ChooseFormat {
    #[default]
    Text,
    Json,
}

#[derive(Args, Debug)]
pub struct ChooseArgs {
    /// The problem file (.grasp)
    pub file: PathBuf,
    /// Output format
    #[arg(long, value_enum, default_value_t = ChooseFormat::Text)]
    pub format: ChooseFormat,
    /// Use this library hand instead of the problem's
    #[arg(long)]
    pub hand: Option<String>,
    /// Choose among the grasps of this taxonomy (`cutkosky`, `feix`); default: the hand's
    /// `taxonomy` slot, else cutkosky
    #[arg(long, value_name = "NAME")]
    pub taxonomy: Option<String>,
    #[command(flatten)]
    pub engine: KbArgs,
    /// Grasps to list in the text ranking (0: all)
    #[arg(long, default_value_t = 5)]
    pub top: usize,
    /// Also explain why NODE has its belief (repeatable)
    #[arg(long, value_name = "NODE")]
    pub why: Vec<String>,
    /// Also explain why NODE was not chosen (repeatable)
    #[arg(long = "why-not", value_name = "NODE")]
    pub why_not: Vec<String>,
    /// Also show the evidence that separates two nodes
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    pub compare: Vec<String>,
}

/// Where the knowledge base comes from and how long inference may run: what `choose`,
/// `evaluate` and `calibrate` all take.
#[derive(Args, Debug, Clone)]
pub struct KbArgs {
    /// Load the knowledge base from this folder instead of the shipped one
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
    /// Most rule firings per inference before it stops
    #[arg(long, default_value_t = 1000)]
    pub firing_limit: u32,
}

/// Prints diagnostics to stderr, in colour on a terminal.
pub(crate) fn emit_diagnostics(diags: &[Diagnostic], sources: &SourceMap) {
    if diags.is_empty() {
        return;
    }
    let stderr = std::io::stderr();
    let color = stderr.is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let mut lock = stderr.lock();
    let _ = diagnostic::emit(&mut lock, diags, sources, color);
}

/// Loads the knowledge base for `command`, printing its diagnostics on failure.
pub(crate) fn load_kb(dir: Option<&Path>, command: &str) -> Result<KnowledgeBase, Outcome> {
    if dir.is_none()
        && let Some(changed) = crate::kb::differs_from_embedded(Path::new("."))
    {
        // An installed binary in a clone whose rules were edited would test the old ones.
        let shown: Vec<&str> = changed.iter().take(3).map(String::as_str).collect();
        eprintln!(
            "prehensile {command}: note: using the knowledge base built into this binary; ./rules and ./taxonomy differ from it ({}{}): pass --kb . to use them",
            shown.join(", "),
            if changed.len() > 3 { ", ..." } else { "" }
        );
    }
    match KnowledgeBase::load(dir, &registry()) {
        Ok(kb) => Ok(kb),
        Err(e) => {
            emit_diagnostics(&e.diagnostics, &e.sources);
            Err(super::input_error(command, e))
        }
    }
}

/// Rejects a `--taxonomy` the knowledge base does not have, naming those it has.
pub(crate) fn check_taxonomy_option(
    kb: &KnowledgeBase,
    taxonomy: Option<&str>,
    command: &str,
) -> Result<(), Outcome> {
    let Some(name) = taxonomy else {
        return Ok(());
    };
    let taxes = kb.taxonomies();
    if taxes.get(name).is_some() {
        return Ok(());
    }
    let known = taxes.names();
    let hint = crate::dsl::suggest::did_you_mean(name, known.iter().copied())
        .map(|h| format!("; {h}"))
        .unwrap_or_default();
    Err(super::input_error(
        command,
        format!(
            "--taxonomy {name}: no such taxonomy (the knowledge base has {}){hint}",
            known.join(", ")
        ),
    ))
}

/// The JSON document of `choose`: the inference (ranked grasps with beliefs and taxonomy
/// paths, the choice, planner parameters, notes, facts, the trace) and the explanation.
#[derive(Serialize)]
struct ChooseJson<'a> {
    file: String,
    #[serde(flatten)]
    inference: &'a Inference,
    explanation: Option<Why>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    why: Vec<Why>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    why_not: Vec<WhyNot>,
    #[serde(skip_serializing_if = "Option::is_none")]
    compare: Option<Comparison>,
}

pub fn run(args: ChooseArgs) -> Outcome {
    let kb = match load_kb(args.engine.kb.as_deref(), "choose") {
        Ok(kb) => kb,
        Err(o) => return o,
    };
    if let Err(o) = super::check_hand_option(&kb, args.hand.as_deref(), "choose") {
        return o;
    }
    if let Err(o) = check_taxonomy_option(&kb, args.taxonomy.as_deref(), "choose") {
        return o;
    }
    let opts = LoadOptions {
        hand: args.hand.clone(),
    };
    let loaded = match load_file(&args.file, &kb, &registry(), &opts) {
        Ok(l) => l,
        Err(f) => {
            emit_diagnostics(&f.diagnostics, &f.sources);
            return super::input_error("choose", f);
        }
    };
    emit_diagnostics(&loaded.warnings, &loaded.sources);
    let run_opts = RunOptions {
        firing_limit: args.engine.firing_limit,
        taxonomy: args.taxonomy.clone(),
        ..RunOptions::default()
    };
    let inf = match loaded.problem.infer(&kb, &run_opts) {
        Ok(i) => i,
        Err(e) => return super::input_error("choose", e),
    };
    // The questions asked on the command line, answered from the recorded trace.
    let mut whys = Vec::new();
    for n in &args.why {
        match inf.why(n) {
            Ok(w) => whys.push(w),
            Err(e) => return super::input_error("choose", e),
        }
    }
    let mut why_nots = Vec::new();
    for n in &args.why_not {
        match inf.why_not(n) {
            Ok(w) => why_nots.push(w),
            Err(e) => return super::input_error("choose", e),
        }
    }
    let comparison = match args.compare.as_slice() {
        [a, b] => match inf.compare(a, b) {
            Ok(c) => Some(c),
            Err(e) => return super::input_error("choose", e),
        },
        _ => None,
    };
    match args.format {
        ChooseFormat::Text => {
            print!(
                "{}",
                inference_text(
                    &inf,
                    &TextOptions {
                        top: args.top,
                        explain: true,
                    }
                )
            );
            for w in &whys {
                print!("\n{w}");
            }
            for w in &why_nots {
                print!("\n{w}");
            }
            if let Some(c) = &comparison {
                print!("\n{c}");
            }
        }
        ChooseFormat::Json => {
            let doc = ChooseJson {
                file: args.file.display().to_string(),
                inference: &inf,
                explanation: inf.explanation(),
                why: whys,
                why_not: why_nots,
                compare: comparison,
            };
            match serde_json::to_string_pretty(&doc) {
                Ok(s) => println!("{s}"),
                Err(e) => return super::input_error("choose", e),
            }
        }
    }
    if inf.chosen.is_some() {
        Outcome::Success
    } else {
        eprintln!(
            "prehensile choose: no grasp: {}",
            inf.no_choice.as_deref().unwrap_or("no grasp is realisable")
        );
        Outcome::Findings
    }
}
