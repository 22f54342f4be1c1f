//! The command line: one file per subcommand. `main` parses the arguments with clap and maps
//! each command's outcome to the exit-code contract: 0 success, 1 a finding (check errors,
//! failed cases, no feasible grasp), 2 a usage or input error.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod calibrate;
pub mod check;
pub mod choose;
pub mod evaluate;
pub mod fmt;
pub mod lsp;
pub mod plan;
pub mod poses;
pub mod quality;
pub mod repl;
pub mod taxonomy;
pub mod test;

/// What a command ended with; `main` turns it into the exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Exit 0.
    Success,
    /// Exit 1: check errors, failed cases, no feasible grasp.
    Findings,
    /// Exit 2: bad usage or unreadable input (the message is already on stderr).
    InputError,
}

impl From<Outcome> for ExitCode {
    fn from(o: Outcome) -> ExitCode {
        match o {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::Findings => ExitCode::from(1),
            Outcome::InputError => ExitCode::from(2),
        }
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "prehensile",
    version,
    about = "A grasp-planning expert system: chooses a Cutkosky grasp type, realises it as a grip, proves it stable and explains why",
    propagate_version = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Plan a grasp for a problem file: grasp type, grip, forces, margins and reasons
    Plan(plan::PlanArgs),
    /// Choose the grasp type only (no grip geometry)
    Choose(choose::ChooseArgs),
    /// List the stable resting poses of a problem's object, each as a `pose rpy(...)` line
    Poses(poses::PosesArgs),
    /// Grasp quality of given contacts: JSON in, JSON out
    Quality(quality::QualityArgs),
    /// Check rule, taxonomy, fact, case and problem files
    Check(check::CheckArgs),
    /// Format grasp-language files canonically
    Fmt(fmt::FmtArgs),
    /// Run rule regression cases; ends with "N passed, N failed"
    Test(test::TestArgs),
    /// Measure the rules against a table of observed human grasps
    Evaluate(evaluate::EvaluateArgs),
    /// Fit the rules' certainty factors to a table of observed human grasps
    Calibrate(calibrate::CalibrateArgs),
    /// Show a taxonomy as text, Graphviz DOT or JSON
    Taxonomy(taxonomy::TaxonomyArgs),
    /// Interactive session: state facts, choose, plan, ask why
    Repl(repl::ReplArgs),
    /// Language server for editors (LSP on stdio): diagnostics, hover, completion, formatting
    Lsp(lsp::LspArgs),
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    run(cli.command).into()
}

/// Runs one parsed command.
pub fn run(command: Command) -> Outcome {
    match command {
        Command::Plan(a) => plan::run(a),
        Command::Choose(a) => choose::run(a),
        Command::Poses(a) => poses::run(a),
        Command::Quality(a) => quality::run(a),
        Command::Check(a) => check::run(a),
        Command::Fmt(a) => fmt::run(a),
        Command::Test(a) => test::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Taxonomy(a) => taxonomy::run(a),
        Command::Repl(a) => repl::run(a),
        Command::Lsp(a) => lsp::run(a),
    }
}

/// Prints a one-line error for a command that could not start, and returns `InputError`.
/// `--hand NAME` must name a library hand: a usage error, said before any file is read.
pub(crate) fn check_hand_option(
    kb: &crate::kb::KnowledgeBase,
    hand: Option<&str>,
    command: &str,
) -> Result<(), Outcome> {
    let Some(name) = hand else { return Ok(()) };
    if kb.hand(name).is_some() {
        return Ok(());
    }
    let names: Vec<&str> = kb.hands().keys().map(String::as_str).collect();
    let hint = crate::dsl::suggest::closest(name, names.iter().copied())
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default();
    Err(input_error(
        command,
        format!(
            "--hand {name}: no such hand in the library{hint}; it has: {}",
            names.join(", ")
        ),
    ))
}

pub(crate) fn input_error(command: &str, message: impl std::fmt::Display) -> Outcome {
    eprintln!("prehensile {command}: error: {message}");
    Outcome::InputError
}
