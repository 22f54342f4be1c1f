//! `prehensile test [PATH...] [--kb DIR]`: runs the regression cases (`.case` files; folders
//! are searched), prints each failure with expected against actual and the explanation, and
//! ends with the line `N passed, N failed`. Exit 1 on any failure, 2 when a path cannot be read
//! or the knowledge base does not load.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::builtins::registry;
use crate::engine::RunOptions;
use crate::problem::{CaseEnv, CaseFile, LoadOptions, run_case_file};

#[derive(Args, Debug)]
pub struct TestArgs {
    /// Case files or folders (default: tests/cases)
    pub paths: Vec<PathBuf>,
    /// Load the knowledge base from this folder instead of the shipped one
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
    /// Use this library hand in every case
    #[arg(long)]
    pub hand: Option<String>,
    /// Also list the cases that pass
    #[arg(long, short)]
    pub verbose: bool,
}

fn indent(text: &str, by: &str) -> String {
    text.lines()
        .map(|l| {
            if l.is_empty() {
                String::new()
            } else {
                format!("{by}{l}")
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

pub fn run(args: TestArgs) -> Outcome {
    let kb = match super::choose::load_kb(args.kb.as_deref(), "test") {
        Ok(kb) => kb,
        Err(o) => return o,
    };
    if let Err(o) = super::check_hand_option(&kb, args.hand.as_deref(), "test") {
        return o;
    }
    let paths = if args.paths.is_empty() {
        vec![PathBuf::from("tests/cases")]
    } else {
        args.paths.clone()
    };
    let files = match CaseFile::collect(&paths) {
        Ok(f) => f,
        Err(e) => return super::input_error("test", e),
    };
    let reg = registry();
    let load = LoadOptions {
        hand: args.hand.clone(),
    };
    let run = RunOptions::default();
    let env = CaseEnv {
        kb: &kb,
        registry: &reg,
        load: &load,
        run: &run,
    };
    let (mut passed, mut failed) = (0usize, 0usize);
    for file in &files {
        let report = run_case_file(file, &env);
        for broken in &report.syntax_errors {
            failed += 1;
            println!("FAIL {broken}");
        }
        for outcome in &report.cases {
            if outcome.passed() {
                passed += 1;
                if args.verbose {
                    println!("ok   {} \"{}\"", outcome.location, outcome.name);
                }
                continue;
            }
            failed += 1;
            println!("FAIL {} \"{}\"", outcome.location, outcome.name);
            if let Some(e) = &outcome.error {
                println!("  error: {e}");
            }
            for c in outcome.failures() {
                println!("  {} {}", c.location, c.expect);
                println!("    expected: {}", c.expected);
                println!(
                    "    actual:   {}",
                    indent(&c.actual, "              ").trim_start()
                );
            }
            let explanation = outcome.explanation();
            if !explanation.is_empty() {
                println!("  explanation:");
                println!("{}", indent(&explanation, "    "));
            }
            println!();
        }
    }
    println!("{passed} passed, {failed} failed");
    if failed > 0 {
        Outcome::Findings
    } else {
        Outcome::Success
    }
}
