//! Fitting the rules' certainty factors to observed grasps, the rules' structure fixed.
//!
//! - The parameters are the constants of `suggest NODE cf X` actions that gave evidence on a
//!   counted row. Each keeps its sign (a rule for a grasp stays for it) and moves on a grid of
//!   0.05 to 0.95 in steps of 0.05 (and its current value), so the rule files get round numbers.
//! - Objective: the log-likelihood of the counted rows' observations (Feix grasps; `platform`
//!   cannot be scored), the beliefs read as probabilities as in `metrics.rs`.
//! - Coordinate search: each parameter in turn takes the grid value that raises the objective
//!   most (ties keep the current value), until a pass changes nothing or after
//!   [`MAX_PASSES`]. Deterministic: parameters in program order, grid values in order.
//! - Rankings are recomputed from the evidence each row's run recorded (`predict.rs`), not by
//!   running the rules again: that is exact, and fast enough to fit inside cross-validation.
//! - Cross-validation by object: objects sorted by name go round-robin into k folds (all rows
//!   of an object in one fold); each fold's rows are predicted with factors fitted on the
//!   others, so the held-out figures show how much of the gain is overfitting.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use dsl::ast::{Action, Item};
use dsl::format::{format_source, number};
use dsl::parse;
use dsl::source::FileId;
use kb::KnowledgeBase;

use super::metrics::{Totals, row_log_likelihood, totals};
use super::predict::{Cf, Param, Prediction, RowRun, Structure};
use super::table::Row;
use super::{EvaluationError, Runs};

/// Most passes of the coordinate search.
pub const MAX_PASSES: usize = 20;

/// Improvements smaller than this (in log-likelihood) do not count, so rounding noise cannot
/// keep the search going.
const MIN_GAIN: f64 = 1e-9;

/// The grid of magnitudes a factor may take.
fn grid(current: f64) -> Vec<f64> {
    let sign = if current < 0.0 { -1.0 } else { 1.0 };
    let mut g: Vec<f64> = (1..=19).map(|i| sign * f64::from(i) * 0.05).collect();
    // Round so that the written numbers read 0.35, not 0.35000000000000003.
    for v in &mut g {
        *v = (*v * 100.0).round() / 100.0;
    }
    if !g.contains(&current) {
        g.push(current);
    }
    g
}

/// One factor the fit changed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Change {
    pub rule: String,
    pub node: String,
    pub location: String,
    pub from: f64,
    pub to: f64,
}

/// Figures of one set of predictions, for the side-by-side table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figures {
    pub totals: Totals,
    /// Log-likelihood of the counted rows' matched observations.
    pub log_likelihood: f64,
}

/// What `calibrate` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calibration {
    pub format: &'static str,
    pub table: String,
    pub taxonomy: String,
    pub min_observations: u32,
    /// Parameters the fit could move (constants that gave evidence on a counted row).
    pub parameters: usize,
    pub passes: usize,
    pub folds: usize,
    /// The rules as they are.
    pub current: Figures,
    /// The fitted factors, on the rows they were fitted to.
    pub fit: Figures,
    /// Each fold predicted with factors fitted on the other folds.
    pub cross_validation: Figures,
    pub changes: Vec<Change>,
    /// The fitted value of every parameter (the unchanged ones too), in program order.
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// The calibration document's format tag.
pub const CALIBRATION_FORMAT: &str = "prehensile.calibration/1";

struct Fitter<'a> {
    structure: &'a Structure,
    runs: &'a [RowRun],
    rows: &'a [Row],
    /// For each parameter, the rows (indices) whose evidence uses it.
    users: Vec<Vec<usize>>,
}

impl<'a> Fitter<'a> {
    fn new(structure: &'a Structure, runs: &'a [RowRun], rows: &'a [Row]) -> Fitter<'a> {
        let mut users: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); structure.params.len()];
        for (i, run) in runs.iter().enumerate() {
            for p in run.params() {
                if let Some(u) = users.get_mut(p) {
                    u.insert(i);
                }
            }
        }
        Fitter {
            structure,
            runs,
            rows,
            users: users.into_iter().map(|u| u.into_iter().collect()).collect(),
        }
    }

    fn row_ll(&self, i: usize, values: &[f64]) -> f64 {
        match (self.runs.get(i), self.rows.get(i)) {
            (Some(run), Some(row)) => {
                -row_log_likelihood(row, &self.structure.replay(run, values)).0
            }
            _ => 0.0,
        }
    }

    /// Coordinate search over the rows in `train` (a mask). Returns the values and the passes.
    fn fit(&self, start: &[f64], train: &[bool]) -> (Vec<f64>, usize) {
        let mut values = start.to_vec();
        let mut ll: Vec<f64> = (0..self.rows.len())
            .map(|i| {
                if train.get(i).copied().unwrap_or(false) {
                    self.row_ll(i, &values)
                } else {
                    0.0
                }
            })
            .collect();
        let mut passes = 0;
        for _ in 0..MAX_PASSES {
            passes += 1;
            let mut changed = false;
            for p in 0..values.len() {
                let rows: Vec<usize> = self
                    .users
                    .get(p)
                    .into_iter()
                    .flatten()
                    .copied()
                    .filter(|i| train.get(*i).copied().unwrap_or(false))
                    .collect();
                if rows.is_empty() {
                    continue;
                }
                let current = values.get(p).copied().unwrap_or(0.0);
                let base: f64 = rows
                    .iter()
                    .map(|i| ll.get(*i).copied().unwrap_or(0.0))
                    .sum();
                let mut best = (base, current, Vec::new());
                for v in grid(current) {
                    if v == current {
                        continue;
                    }
                    if let Some(slot) = values.get_mut(p) {
                        *slot = v;
                    }
                    let each: Vec<f64> = rows.iter().map(|i| self.row_ll(*i, &values)).collect();
                    let total: f64 = each.iter().sum();
                    if total > best.0 + MIN_GAIN {
                        best = (total, v, each);
                    }
                }
                if let Some(slot) = values.get_mut(p) {
                    *slot = best.1;
                }
                if best.1 != current {
                    changed = true;
                    for (i, l) in rows.iter().zip(best.2) {
                        if let Some(slot) = ll.get_mut(*i) {
                            *slot = l;
                        }
                    }
                }
            }
            if !changed {
                break;
            }
        }
        (values, passes)
    }
}

impl RowRun {
    /// The parameters this row's evidence uses.
    pub fn params(&self) -> impl Iterator<Item = usize> + '_ {
        self.evidence().filter_map(|(_, cf)| match cf {
            Cf::Param(i) => Some(i),
            Cf::Fixed(_) => None,
        })
    }
}

fn figures(rows: &[Row], preds: &[Prediction], min_observations: u32) -> Figures {
    let results: Vec<super::RowResult> = rows
        .iter()
        .zip(preds)
        .map(|(r, p)| super::metrics::row_result(r, p, &[], min_observations))
        .collect();
    let refs: Vec<&Prediction> = preds.iter().collect();
    let t = totals(&results, rows, &refs);
    let ll = rows
        .iter()
        .zip(preds)
        .filter(|(r, _)| r.n >= min_observations)
        .map(|(r, p)| -row_log_likelihood(r, p).0)
        .sum();
    Figures {
        totals: t,
        log_likelihood: ll,
    }
}

/// The fold of each row: objects sorted by name, dealt round-robin into `k` folds.
pub fn folds_by_object(rows: &[Row], k: usize) -> Vec<usize> {
    let objects: BTreeSet<&str> = rows.iter().map(|r| r.object.as_str()).collect();
    let fold: BTreeMap<&str, usize> = objects
        .into_iter()
        .enumerate()
        .map(|(i, o)| (o, i % k.max(1)))
        .collect();
    rows.iter()
        .map(|r| fold.get(r.object.as_str()).copied().unwrap_or(0))
        .collect()
}

/// Fits the factors on the counted rows and cross-validates the fit by object in `k` folds.
pub fn calibrate(
    runs: &Runs,
    rows: &[Row],
    table: &str,
    min_observations: u32,
    k: usize,
) -> Result<Calibration, EvaluationError> {
    if k < 2 {
        return Err(EvaluationError::Calibration(format!(
            "cross-validation needs at least 2 folds, got {k}"
        )));
    }
    let structure = &runs.structure;
    let fitter = Fitter::new(structure, &runs.runs, rows);
    let start = structure.values();
    let counted: Vec<bool> = rows.iter().map(|r| r.n >= min_observations).collect();
    let replay_all = |values: &[f64]| -> Vec<Prediction> {
        runs.runs
            .iter()
            .map(|r| structure.replay(r, values))
            .collect()
    };
    let current = figures(rows, &replay_all(&start), min_observations);
    let (fitted, passes) = fitter.fit(&start, &counted);
    let fit = figures(rows, &replay_all(&fitted), min_observations);
    let fold_of = folds_by_object(rows, k);
    let mut held_out: Vec<Option<Prediction>> = vec![None; rows.len()];
    for f in 0..k {
        let train: Vec<bool> = counted
            .iter()
            .zip(&fold_of)
            .map(|(c, g)| *c && *g != f)
            .collect();
        let (values, _) = fitter.fit(&start, &train);
        for (i, g) in fold_of.iter().enumerate() {
            if *g == f
                && let (Some(slot), Some(run)) = (held_out.get_mut(i), runs.runs.get(i))
            {
                *slot = Some(structure.replay(run, &values));
            }
        }
    }
    let held: Vec<Prediction> = held_out
        .into_iter()
        .zip(&runs.runs)
        .map(|(p, r)| p.unwrap_or_else(|| r.prediction.clone()))
        .collect();
    let cross_validation = figures(rows, &held, min_observations);
    let active: BTreeSet<usize> = runs
        .runs
        .iter()
        .zip(&counted)
        .filter(|(_, c)| **c)
        .flat_map(|(r, _)| r.params().collect::<Vec<_>>())
        .collect();
    let changes = structure
        .params
        .iter()
        .zip(&fitted)
        .filter(|(p, v)| p.value != **v)
        .map(|(p, v)| Change {
            rule: p.rule.clone(),
            node: p.node.clone(),
            location: p.location.clone(),
            from: p.value,
            to: *v,
        })
        .collect();
    Ok(Calibration {
        format: CALIBRATION_FORMAT,
        table: table.to_string(),
        taxonomy: structure.taxonomy.clone(),
        min_observations,
        parameters: active.len(),
        passes,
        folds: k,
        current,
        fit,
        cross_validation,
        changes,
        values: fitted,
    })
}

/// The knowledge base's files with the fitted numbers written in, each through the formatter
/// (comments kept): (path as loaded, new text) for every file that changed.
pub fn rewrite(
    kb: &KnowledgeBase,
    params: &[Param],
    values: &[f64],
) -> Result<Vec<(String, String)>, EvaluationError> {
    // (rule, suggest index) -> new value, for the changed factors only.
    let wanted: BTreeMap<(&str, usize), f64> = params
        .iter()
        .zip(values)
        .filter(|(p, v)| p.value != **v)
        .map(|(p, v)| ((p.rule.as_str(), p.index), *v))
        .collect();
    let mut out = Vec::new();
    let mut done = 0;
    for f in kb.files() {
        let mut edits: Vec<(usize, usize, String)> = Vec::new();
        for item in &f.ast.items {
            let Item::Rule(rule) = item else { continue };
            let suggests = rule.actions.iter().filter_map(|a| match a {
                Action::Suggest { cf, .. } => Some(cf),
                _ => None,
            });
            for (i, cf) in suggests.enumerate() {
                if let Some(v) = wanted.get(&(rule.name.name.as_str(), i)) {
                    edits.push((cf.span.start, cf.span.end, number(*v)));
                }
            }
        }
        if edits.is_empty() {
            continue;
        }
        done += edits.len();
        edits.sort_by_key(|e| std::cmp::Reverse(e.0));
        let mut text = f.text.clone();
        for (start, end, new) in edits {
            if end > text.len() || !text.is_char_boundary(start) || !text.is_char_boundary(end) {
                return Err(EvaluationError::Calibration(format!(
                    "{}: a certainty factor's place in the file is out of range",
                    f.path
                )));
            }
            text.replace_range(start..end, &new);
        }
        let formatted = format_source(&text).map_err(|d| {
            EvaluationError::Calibration(format!(
                "{}: the rewritten file does not format: {}",
                f.path,
                d.first().map(|d| d.message.clone()).unwrap_or_default()
            ))
        })?;
        // The formatter's self-check compared trees; the rules must also still parse clean.
        if parse(FileId(0), &formatted).has_errors() {
            return Err(EvaluationError::Calibration(format!(
                "{}: the rewritten file does not parse",
                f.path
            )));
        }
        out.push((f.path.clone(), formatted));
    }
    if done != wanted.len() {
        return Err(EvaluationError::Calibration(format!(
            "{} of {} changed factors were found in the rule files",
            done,
            wanted.len()
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_keeps_the_sign_and_the_current_value() {
        let g = grid(-0.33);
        assert!(g.iter().all(|v| *v < 0.0));
        assert!(g.contains(&-0.33) && g.contains(&-0.05) && g.contains(&-0.95));
        assert_eq!(grid(0.35).len(), 19);
        assert!(grid(0.35).contains(&0.35));
    }
}
