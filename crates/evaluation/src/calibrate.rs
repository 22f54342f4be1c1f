//! Fitting the rules' certainty factors to observed grasps, the rules' structure fixed.
//!
//! - The parameters are the constants of `suggest NODE cf X` actions that gave evidence on a
//!   counted row. Each keeps its sign (a rule for a grasp stays for it) and moves on a grid of
//!   0.05 to 0.95 in steps of 0.05 (and its current value), so the rule files get round numbers.
//! - Objective: the log-likelihood of the counted rows' observations (Feix grasps; `platform`
//!   cannot be scored) under the engine's probability (the softmax of the beliefs, as in
//!   `predict.rs` and `metrics.rs`: one definition for all three).
//! - The softmax sharpness k is fitted too, on the grid [`SHARPNESS_GRID`]: it moves no ranking,
//!   only how sure the probabilities are. `--write` writes it where a rule sets
//!   `planner.belief_sharpness` to a number.
//! - Few free parameters: a factor is fitted only when its rule gave evidence on the fitted rows
//!   of at least `min_objects` different objects; a rule that fires on one or two objects would
//!   be fitted to them alone (a lookup), and the held-out figures show that it does not carry.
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

use dsl::ast::{Action, ExprKind, Item};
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

/// The values the softmax sharpness k may take (the engine's default, 4, among them).
pub const SHARPNESS_GRID: [f64; 14] = [
    0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0,
];

/// A factor is fitted only where its rule gave evidence on at least this many objects' rows.
pub const DEFAULT_MIN_OBJECTS: usize = 12;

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
    /// The rule whose factor changed.
    pub rule: String,
    /// The node it suggests (`cutkosky.medium_wrap`).
    pub node: String,
    /// Where the rule is (`rules/human.rules:40:1`).
    pub location: String,
    /// The factor as written.
    pub from: f64,
    /// The fitted factor.
    pub to: f64,
}

/// Figures of one set of predictions, for the side-by-side table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figures {
    /// The figures on the counted rows.
    pub totals: Totals,
    /// Log-likelihood of the counted rows' matched observations.
    pub log_likelihood: f64,
}

/// What `calibrate` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calibration {
    /// The format tag, [`CALIBRATION_FORMAT`].
    pub format: &'static str,
    /// The table, as named on the command line.
    pub table: String,
    /// The taxonomy the grasps were ranked in.
    pub taxonomy: String,
    /// Rows with fewer observations were neither fitted nor counted.
    pub min_observations: u32,
    /// A factor was fitted only when its rule gave evidence on this many objects or more.
    pub min_objects: usize,
    /// Parameters the fit could move (constants that gave evidence on counted rows of at least
    /// `min_objects` objects).
    pub parameters: usize,
    /// Constants that gave evidence on counted rows of fewer objects: left as written.
    pub too_few_objects: usize,
    /// The softmax sharpness k of the rules as they are (that of the first row's inference).
    pub sharpness: f64,
    /// The fitted k.
    pub fitted_sharpness: f64,
    /// The k each fold fitted, in fold order.
    pub fold_sharpness: Vec<f64>,
    /// The passes the coordinate search took on the whole table.
    pub passes: usize,
    /// Folds of the cross-validation by object.
    pub folds: usize,
    /// The rules as they are.
    pub current: Figures,
    /// The fitted factors, on the rows they were fitted to.
    pub fit: Figures,
    /// Each fold predicted with factors fitted on the other folds.
    pub cross_validation: Figures,
    /// The factors the fit changed, in program order.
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
    min_objects: usize,
    fit_sharpness: bool,
}

/// A fit: the factors, the sharpness and the passes it took.
struct Fit {
    values: Vec<f64>,
    sharpness: f64,
    passes: usize,
}

impl<'a> Fitter<'a> {
    fn new(
        structure: &'a Structure,
        runs: &'a [RowRun],
        rows: &'a [Row],
        min_objects: usize,
        fit_sharpness: bool,
    ) -> Fitter<'a> {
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
            min_objects,
            fit_sharpness,
        }
    }

    fn row_ll(&self, i: usize, values: &[f64], k: f64) -> f64 {
        match (self.runs.get(i), self.rows.get(i)) {
            (Some(run), Some(row)) => {
                -row_log_likelihood(row, &self.structure.replay_with(run, values, k)).0
            }
            _ => 0.0,
        }
    }

    /// The rows of `train` whose evidence uses parameter `p`, if they are of enough objects
    /// for the factor to be fitted.
    fn fitted_rows(&self, p: usize, train: &[bool]) -> Option<Vec<usize>> {
        let rows: Vec<usize> = self
            .users
            .get(p)
            .into_iter()
            .flatten()
            .copied()
            .filter(|i| train.get(*i).copied().unwrap_or(false))
            .collect();
        let objects: BTreeSet<&str> = rows
            .iter()
            .filter_map(|i| self.rows.get(*i).map(|r| r.object.as_str()))
            .collect();
        (!rows.is_empty() && objects.len() >= self.min_objects).then_some(rows)
    }

    /// Coordinate search over the rows in `train` (a mask), the factors first, then k, each
    /// pass.
    fn fit(&self, start: &[f64], start_k: f64, train: &[bool]) -> Fit {
        let mut values = start.to_vec();
        let mut k = start_k;
        let trained: Vec<usize> = (0..self.rows.len())
            .filter(|i| train.get(*i).copied().unwrap_or(false))
            .collect();
        let mut ll: Vec<f64> = (0..self.rows.len())
            .map(|i| {
                if train.get(i).copied().unwrap_or(false) {
                    self.row_ll(i, &values, k)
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
                let Some(rows) = self.fitted_rows(p, train) else {
                    continue;
                };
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
                    let each: Vec<f64> = rows.iter().map(|i| self.row_ll(*i, &values, k)).collect();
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
            // k moves every row's probabilities at once.
            let base: f64 = trained
                .iter()
                .map(|i| ll.get(*i).copied().unwrap_or(0.0))
                .sum();
            let mut best = (base, k, Vec::new());
            let grid: &[f64] = if self.fit_sharpness {
                &SHARPNESS_GRID
            } else {
                &[]
            };
            for &v in grid {
                if v == k {
                    continue;
                }
                let each: Vec<f64> = trained
                    .iter()
                    .map(|i| self.row_ll(*i, &values, v))
                    .collect();
                let total: f64 = each.iter().sum();
                if total > best.0 + MIN_GAIN {
                    best = (total, v, each);
                }
            }
            if best.1 != k {
                changed = true;
                k = best.1;
                for (i, l) in trained.iter().zip(best.2) {
                    if let Some(slot) = ll.get_mut(*i) {
                        *slot = l;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        Fit {
            values,
            sharpness: k,
            passes,
        }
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

/// The figures of a set of predictions (one per row) on the counted rows.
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

/// How to calibrate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrationSettings {
    /// Rows with fewer observations are neither fitted nor counted.
    pub min_observations: u32,
    /// Folds of the cross-validation by object (at least 2).
    pub folds: usize,
    /// A factor is fitted only where its rule gave evidence on this many objects or more.
    pub min_objects: usize,
    /// Fit the softmax sharpness k too (else it stays as the rules give it).
    pub fit_sharpness: bool,
}

/// Fits the factors and k on the counted rows and cross-validates the fit by object in
/// `settings.folds` folds.
pub fn calibrate(
    runs: &Runs,
    rows: &[Row],
    table: &str,
    settings: CalibrationSettings,
) -> Result<Calibration, EvaluationError> {
    let CalibrationSettings {
        min_observations,
        folds: k,
        min_objects,
        fit_sharpness,
    } = settings;
    if k < 2 {
        return Err(EvaluationError::Calibration(format!(
            "cross-validation needs at least 2 folds, got {k}"
        )));
    }
    let structure = &runs.structure;
    let fitter = Fitter::new(structure, &runs.runs, rows, min_objects, fit_sharpness);
    let start = structure.values();
    let start_k = runs
        .runs
        .first()
        .map_or(engine::RunOptions::default().belief_sharpness, |r| {
            r.prediction.sharpness
        });
    let counted: Vec<bool> = rows.iter().map(|r| r.n >= min_observations).collect();
    let replay_all = |values: &[f64], sharpness: f64| -> Vec<Prediction> {
        runs.runs
            .iter()
            .map(|r| structure.replay_with(r, values, sharpness))
            .collect()
    };
    let current = figures(
        rows,
        &runs
            .runs
            .iter()
            .map(|r| structure.replay(r, &start))
            .collect::<Vec<_>>(),
        min_observations,
    );
    let fitted = fitter.fit(&start, start_k, &counted);
    let fit = figures(
        rows,
        &replay_all(&fitted.values, fitted.sharpness),
        min_observations,
    );
    let fold_of = folds_by_object(rows, k);
    let mut held_out: Vec<Option<Prediction>> = vec![None; rows.len()];
    let mut fold_sharpness = Vec::with_capacity(k);
    for f in 0..k {
        let train: Vec<bool> = counted
            .iter()
            .zip(&fold_of)
            .map(|(c, g)| *c && *g != f)
            .collect();
        let fold = fitter.fit(&start, start_k, &train);
        fold_sharpness.push(fold.sharpness);
        for (i, g) in fold_of.iter().enumerate() {
            if *g == f
                && let (Some(slot), Some(run)) = (held_out.get_mut(i), runs.runs.get(i))
            {
                *slot = Some(structure.replay_with(run, &fold.values, fold.sharpness));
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
    let movable = active
        .iter()
        .filter(|p| fitter.fitted_rows(**p, &counted).is_some())
        .count();
    let changes = structure
        .params
        .iter()
        .zip(&fitted.values)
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
        min_objects,
        parameters: movable,
        too_few_objects: active.len() - movable,
        sharpness: start_k,
        fitted_sharpness: fitted.sharpness,
        fold_sharpness,
        passes: fitted.passes,
        folds: k,
        current,
        fit,
        cross_validation,
        changes,
        values: fitted.values,
    })
}

/// The knowledge base's files with the fitted numbers written in, each through the formatter
/// (comments kept): (path as loaded, new text) for every file that changed. `sharpness`, when
/// given, is written into every rule that sets `planner.belief_sharpness` to a plain number;
/// there must be one.
pub fn rewrite(
    kb: &KnowledgeBase,
    params: &[Param],
    values: &[f64],
    sharpness: Option<f64>,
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
    let mut sharpness_written = 0;
    for f in kb.files() {
        let mut edits: Vec<(usize, usize, String)> = Vec::new();
        for item in &f.ast.items {
            let Item::Rule(rule) = item else { continue };
            if let Some(k) = sharpness {
                for a in &rule.actions {
                    if let Action::Set { target, value, .. } = a
                        && target.dotted() == "planner.belief_sharpness"
                        && matches!(value.kind, ExprKind::Number { unit: None, .. })
                    {
                        edits.push((value.span.start, value.span.end, number(k)));
                        sharpness_written += 1;
                    }
                }
            }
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
    if sharpness.is_some() && sharpness_written == 0 {
        return Err(EvaluationError::Calibration(
            "the fitted softmax sharpness has nowhere to go: no rule sets planner.belief_sharpness to a number (add one, e.g. `set planner.belief_sharpness = 4` in a rule for the hand the table is about)".to_string(),
        ));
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
