//! Measuring the rule base against observed human grasps (`prehensile evaluate`) and fitting its
//! certainty factors to them (`prehensile calibrate`).
//!
//! - `table.rs` reads the observation table (CSV or JSON); `mapping.rs` turns a row into a
//!   problem through an editable column mapping; `feix.rs` names grasps in Feix terms (the one
//!   place the taxonomy's numbers meet the observed names);
//! - `predict.rs` runs the rules on a row and keeps the evidence, so that `calibrate.rs` can
//!   recompute a ranking for other certainty factors without running the rules again;
//! - `metrics.rs` the figures per row, in total, the confusion table and the per-rule table;
//!   `render.rs` prints them as text, JSON, Markdown or HTML.

#![warn(missing_docs)]

pub mod calibrate;
pub mod feix;
pub mod mapping;
pub mod metrics;
pub mod predict;
pub mod render;
pub mod table;

use serde::Serialize;

use engine::RunOptions;
use kb::KnowledgeBase;

pub use mapping::Mapping;
pub use metrics::{Confusion, RowResult, RuleStat, Totals};
pub use predict::{Prediction, RowRun, Structure};
pub use table::{Row, read_table};

/// The JSON document's format tag.
pub const EVALUATION_FORMAT: &str = "prehensile.evaluation/1";

/// Rows with fewer observations are listed but left out of the totals (the targets are
/// on the rows with at least 5).
pub const DEFAULT_MIN_OBSERVATIONS: u32 = 5;

/// Why an evaluation could not run.
#[derive(Debug, thiserror::Error)]
pub enum EvaluationError {
    #[error("{file}:{line}: {message}")]
    /// A line of the observation table cannot be read.
    Table {
        /// The table, as named.
        file: String,
        /// The 1-based line.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// The column mapping cannot be read, or names what the knowledge base lacks.
    #[error("{file}: {message}")]
    Mapping {
        /// The mapping file, as named.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    #[error("{row}: {message}\nthe row's problem as the mapping wrote it:\n{text}")]
    /// A row's problem, as the mapping wrote it, does not load.
    Row {
        /// The row (`object / task group`, line).
        row: String,
        /// Why the problem does not load.
        message: String,
        /// The problem text the mapping wrote, for finding the mapping entry at fault.
        text: String,
    },
    #[error("{0}")]
    /// The taxonomy asked for cannot be compared with the Feix names of the table.
    Taxonomy(String),
    /// The engine failed on a row's problem.
    #[error("{row}: inference failed: {message}")]
    Inference {
        /// The row (`object / task group`, line).
        row: String,
        /// The engine's error.
        message: String,
    },
    #[error("{0}")]
    /// The calibration cannot run or cannot write its numbers.
    Calibration(String),
}

/// The taxonomy evaluate compares in: `feix` when the knowledge base has it and `hand` forms
/// some of its grasps (its `realises` or `approximates` name a Feix node, or its `taxonomy` is
/// `feix`), else `cutkosky`.
pub fn default_taxonomy(kb: &KnowledgeBase, hand: &str) -> &'static str {
    let names_feix = kb.hand(hand).is_some_and(|h| {
        ["realises", "approximates"].iter().any(|slot| {
            h.get(slot).and_then(|v| v.as_list()).is_some_and(|l| {
                l.iter()
                    .any(|n| n.as_node().is_some_and(|n| &*n.taxonomy == "feix"))
            })
        })
    });
    // The hand may name the taxonomy its answers are in (`taxonomy: feix` in hands.facts).
    let says_feix = kb
        .hand(hand)
        .and_then(|h| h.get("taxonomy"))
        .is_some_and(|v| {
            v.as_node().is_some_and(|n| &*n.taxonomy == "feix") || v.as_text() == Some("feix")
        });
    if kb.taxonomies().get("feix").is_some() && (names_feix || says_feix) {
        "feix"
    } else {
        "cutkosky"
    }
}

/// How to evaluate.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The taxonomy the grasps are ranked and compared in (`feix` or `cutkosky`).
    pub taxonomy: String,
    /// Rows with fewer observations are left out of the totals.
    pub min_observations: u32,
    /// How the engine runs on each row (firing limit, threshold).
    pub run: RunOptions,
}

/// The rules run over every row, with what recomputing needs.
pub struct Runs {
    /// The choice taxonomy's leaves and the rules' constants, the same for every row.
    pub structure: Structure,
    /// One run per row of the table, in table order.
    pub runs: Vec<RowRun>,
}

impl Runs {
    /// Rows whose ranking or probabilities recomputed from the evidence at the rules' own
    /// factors differ from the engine's (0 unless a rule's conditions read beliefs).
    pub fn mismatches(&self) -> usize {
        let values = self.structure.values();
        self.runs
            .iter()
            .filter(|r| {
                let p = self.structure.replay(r, &values);
                let differ =
                    |a: &[f64], b: &[f64]| a.iter().zip(b).any(|(a, b)| (a - b).abs() > 1e-9);
                p.ranked != r.prediction.ranked
                    || p.chosen != r.prediction.chosen
                    || differ(&p.beliefs, &r.prediction.beliefs)
                    || differ(&p.probabilities, &r.prediction.probabilities)
            })
            .count()
    }
}

/// Runs the rules over every row.
pub fn run_rows(
    kb: &KnowledgeBase,
    mapping: &Mapping,
    rows: &[Row],
    settings: &Settings,
) -> Result<Runs, EvaluationError> {
    let structure = Structure::new(kb, &settings.taxonomy, settings.run.min_belief)?;
    let run = RunOptions {
        taxonomy: Some(settings.taxonomy.clone()),
        ..settings.run.clone()
    };
    let mut runs = Vec::with_capacity(rows.len());
    for row in rows {
        let problem = mapping.problem(row, kb)?;
        let inf = problem
            .infer(kb, &run)
            .map_err(|e| EvaluationError::Inference {
                row: row.label(),
                message: e.to_string(),
            })?;
        runs.push(structure.row_run(kb, &inf));
    }
    Ok(Runs { structure, runs })
}

/// Everything `evaluate` reports.
#[derive(Clone, Debug, Serialize)]
pub struct Evaluation {
    /// The format tag, [`EVALUATION_FORMAT`].
    pub format: &'static str,
    /// The table, as named on the command line.
    pub table: String,
    /// The taxonomy the grasps were ranked and compared in.
    pub taxonomy: String,
    /// The hand the mapping puts in every problem.
    pub hand: String,
    /// Rows with fewer observations are listed but left out of `totals`.
    pub min_observations: u32,
    /// The floor of a probability in the log-loss ([`predict::PROBABILITY_FLOOR`]).
    pub probability_floor: f64,
    /// The softmax sharpness k of the probabilities, when every row used the same (a rule may
    /// set `planner.belief_sharpness` for some problems only).
    pub belief_sharpness: Option<f64>,
    /// The figures over the rows with at least `min_observations` grasps.
    pub totals: Totals,
    /// The same figures over every row, whatever its number of observations.
    pub all_rows: Totals,
    /// First choice against majority, counted rows.
    pub confusion: Confusion,
    /// Every rule that fired on a counted row, in program order.
    pub rules: Vec<RuleStat>,
    /// Every row's figures, in table order.
    pub rows: Vec<RowResult>,
}

/// The figures of some predictions (one per row).
pub fn measure(
    kb: &KnowledgeBase,
    structure: &Structure,
    rows: &[Row],
    predictions: &[&Prediction],
    fired: &[&[String]],
    min_observations: u32,
) -> (Vec<RowResult>, Totals, Confusion, Vec<RuleStat>) {
    let results: Vec<RowResult> = rows
        .iter()
        .zip(predictions)
        .zip(fired)
        .map(|((r, p), f)| metrics::row_result(r, p, f, min_observations))
        .collect();
    let totals = metrics::totals(&results, rows, predictions);
    let confusion = metrics::confusion(&results, rows, predictions);
    let rules = metrics::rule_table(kb, structure, &results, rows);
    (results, totals, confusion, rules)
}

/// Evaluates the rule base on a table.
pub fn evaluate(
    kb: &KnowledgeBase,
    mapping: &Mapping,
    table_name: &str,
    rows: &[Row],
    settings: &Settings,
) -> Result<Evaluation, EvaluationError> {
    let runs = run_rows(kb, mapping, rows, settings)?;
    let predictions: Vec<&Prediction> = runs.runs.iter().map(|r| &r.prediction).collect();
    let fired: Vec<&[String]> = runs.runs.iter().map(|r| r.fired.as_slice()).collect();
    let (results, totals, confusion, rules) = measure(
        kb,
        &runs.structure,
        rows,
        &predictions,
        &fired,
        settings.min_observations,
    );
    let all: Vec<RowResult> = results
        .iter()
        .map(|r| RowResult {
            counted: true,
            ..r.clone()
        })
        .collect();
    let all_rows = metrics::totals(&all, rows, &predictions);
    let belief_sharpness = predictions
        .first()
        .map(|p| p.sharpness)
        .filter(|k| predictions.iter().all(|p| (p.sharpness - k).abs() <= 1e-12));
    Ok(Evaluation {
        format: EVALUATION_FORMAT,
        table: table_name.to_string(),
        taxonomy: settings.taxonomy.clone(),
        hand: mapping.hand().to_string(),
        min_observations: settings.min_observations,
        probability_floor: predict::PROBABILITY_FLOOR,
        belief_sharpness,
        totals,
        all_rows,
        confusion,
        rules,
        rows: results,
    })
}
