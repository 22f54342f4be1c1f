//! Agreement between the rule base's ranking and the observed grasps: per row, in total, the
//! confusion of first choice against majority, and per rule.
//!
//! Per row (definitions in docs/KNOWLEDGE.md, "Measuring the rules against people"):
//! - first choice, top 3 (of the grasps the hand can form), majority (most observed);
//! - observed: the first choice was seen at least once; share: the observations it covers;
//! - top-3 agreement: the majority is in the top 3; reciprocal rank: 1 / the majority's rank
//!   (0 when not ranked);
//! - log-loss: the mean over the row's observations of -ln p(grasp), p the engine's probability
//!   (the softmax of the beliefs, `Prediction::probability`), floored at [`PROBABILITY_FLOOR`]
//!   for a grasp that was ruled out or that the hand cannot form. Observations
//!   outside the Feix taxonomy (`platform`) cannot be given a probability: they are counted as
//!   unmatched and left out of the log-loss, and they count against every other figure.
//!
//! Totals are over the rows with at least `min_observations` grasps; `coverage` and `log_loss`
//! pool observations, every other figure is the mean over rows.

use std::collections::BTreeMap;

use serde::Serialize;

use super::feix::Grasp;
use super::predict::{PROBABILITY_FLOOR, Prediction, Structure};
use super::table::Row;

/// One row's figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowResult {
    /// The 1-based line of the row in the table.
    pub line: usize,
    /// The object's name.
    pub object: String,
    /// The task group.
    pub task: String,
    /// Grasps observed on the row.
    pub n: u32,
    /// In the totals (n at least the threshold).
    pub counted: bool,
    /// The first choice, a Feix name (`None` when the engine chose nothing).
    pub first: Option<String>,
    /// The first three of the ranking.
    pub top3: Vec<String>,
    /// The most observed grasp.
    pub majority: Option<String>,
    /// The first choice was observed at least once.
    pub observed: bool,
    /// The share of the row's observations the first choice covers.
    pub share: f64,
    /// The first choice is the most observed grasp.
    pub first_is_majority: bool,
    /// The most observed grasp is among the first three.
    pub top3_agreement: bool,
    /// Some grasp of the top 3 was observed.
    pub top3_observed: bool,
    /// 1 / the rank of the most observed grasp (0 when not ranked).
    pub reciprocal_rank: f64,
    /// None when no observation is in the taxonomy.
    pub log_loss: Option<f64>,
    /// Observations outside the taxonomy (`platform`).
    pub unmatched: u32,
    /// Rules that fired on the row, in program order.
    pub fired: Vec<String>,
}

/// Figures over the counted rows.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Totals {
    /// Rows counted.
    pub rows: usize,
    /// Observed grasps on those rows.
    pub observations: u64,
    /// Observations outside the taxonomy (`platform`).
    pub unmatched: u64,
    /// Rows where the engine chose nothing.
    pub no_choice: usize,
    /// Share of rows whose first choice was observed at all.
    pub first_observed: f64,
    /// Share of all observations the first choices cover (pooled).
    pub coverage: f64,
    /// Mean over rows of the share the first choice covers.
    pub mean_share: f64,
    /// Share of rows whose first choice is the most observed grasp.
    pub first_is_majority: f64,
    /// Share of rows with the majority in the top 3.
    pub top3_agreement: f64,
    /// Share of rows where some grasp of the top 3 was observed.
    pub top3_observed: f64,
    /// Mean over rows of 1 / the rank of the most observed grasp.
    pub mean_reciprocal_rank: f64,
    /// Mean -ln p per matched observation.
    pub log_loss: f64,
}

/// A grasp's name for tables: the Feix 2016 name.
pub fn grasp_label(g: Grasp) -> String {
    g.name().to_string()
}

/// -ln p summed over the row's matched observations, and their number.
pub fn row_log_likelihood(row: &Row, p: &Prediction) -> (f64, u32) {
    let mut loss = 0.0;
    let mut matched = 0;
    for o in &row.grasps {
        if o.grasp == Grasp::Unmatched {
            continue;
        }
        let prob = p.probability(o.grasp).max(PROBABILITY_FLOOR);
        loss -= f64::from(o.count) * prob.ln();
        matched += o.count;
    }
    (loss, matched)
}

/// One row's figures.
pub fn row_result(row: &Row, p: &Prediction, fired: &[String], min_observations: u32) -> RowResult {
    let first = p.first().map(Grasp::Feix);
    let first_count = first.map_or(0, |g| row.count_of(g));
    let majority = row.majority();
    let top3: Vec<Grasp> = p.top(3).iter().map(|f| Grasp::Feix(*f)).collect();
    let (loss, matched) = row_log_likelihood(row, p);
    let share = if row.n > 0 {
        f64::from(first_count) / f64::from(row.n)
    } else {
        0.0
    };
    RowResult {
        line: row.line,
        object: row.object.clone(),
        task: row.column("task_group").unwrap_or("").to_string(),
        n: row.n,
        counted: row.n >= min_observations,
        first: first.map(grasp_label),
        top3: top3.iter().map(|g| grasp_label(*g)).collect(),
        majority: majority.map(grasp_label),
        observed: first_count > 0,
        share,
        first_is_majority: first.is_some() && first == majority,
        top3_agreement: majority.is_some_and(|m| top3.contains(&m)),
        top3_observed: top3.iter().any(|g| row.count_of(*g) > 0),
        reciprocal_rank: majority
            .and_then(|m| p.rank_of(m))
            .map_or(0.0, |r| 1.0 / r as f64),
        log_loss: (matched > 0).then(|| loss / f64::from(matched)),
        unmatched: row.count_of(Grasp::Unmatched),
        fired: fired.to_vec(),
    }
}

/// Totals over the counted rows.
pub fn totals(rows: &[RowResult], table: &[Row], predictions: &[&Prediction]) -> Totals {
    let mut t = Totals::default();
    let mut covered = 0u64;
    let mut loss = 0.0;
    let mut matched = 0u64;
    let mut sums = [0.0; 6];
    for ((r, row), p) in rows.iter().zip(table).zip(predictions) {
        if !r.counted {
            continue;
        }
        t.rows += 1;
        t.observations += u64::from(r.n);
        t.unmatched += u64::from(r.unmatched);
        if r.first.is_none() {
            t.no_choice += 1;
        }
        covered += p
            .first()
            .map_or(0, |f| u64::from(row.count_of(Grasp::Feix(f))));
        let (l, m) = row_log_likelihood(row, p);
        loss += l;
        matched += u64::from(m);
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        for (s, v) in sums.iter_mut().zip([
            flag(r.observed),
            r.share,
            flag(r.first_is_majority),
            flag(r.top3_agreement),
            flag(r.top3_observed),
            r.reciprocal_rank,
        ]) {
            *s += v;
        }
    }
    if t.rows > 0 {
        let n = t.rows as f64;
        t.first_observed = sums[0] / n;
        t.mean_share = sums[1] / n;
        t.first_is_majority = sums[2] / n;
        t.top3_agreement = sums[3] / n;
        t.top3_observed = sums[4] / n;
        t.mean_reciprocal_rank = sums[5] / n;
    }
    if t.observations > 0 {
        t.coverage = covered as f64 / t.observations as f64;
    }
    if matched > 0 {
        t.log_loss = loss / matched as f64;
    }
    t
}

/// First choice (rows) against majority (columns), counted rows only.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Confusion {
    /// Row labels: first choices (Feix order, then `none`).
    pub first: Vec<String>,
    /// Column labels: majorities (Feix order, then `platform`).
    pub majority: Vec<String>,
    /// `counts[i][j]`: rows whose first choice is `first[i]` and majority `majority[j]`.
    pub counts: Vec<Vec<u32>>,
}

/// Sorts grasps in tables: Feix ones by number, then `platform`, then `none`.
type SortKey = (u8, u8);

/// The confusion table.
pub fn confusion(rows: &[RowResult], table: &[Row], predictions: &[&Prediction]) -> Confusion {
    // Keys sort Feix grasps by number, then the rest.
    let key = |g: Option<Grasp>| match g {
        Some(Grasp::Feix(f)) => (0u8, f),
        Some(Grasp::Unmatched) => (1, 0),
        None => (2, 0),
    };
    let label = |g: Option<Grasp>| g.map_or_else(|| "none".to_string(), grasp_label);
    let mut cells: BTreeMap<(SortKey, SortKey), u32> = BTreeMap::new();
    let mut firsts: BTreeMap<(u8, u8), String> = BTreeMap::new();
    let mut majors: BTreeMap<(u8, u8), String> = BTreeMap::new();
    for ((r, row), p) in rows.iter().zip(table).zip(predictions) {
        if !r.counted {
            continue;
        }
        let f = p.first().map(Grasp::Feix);
        let m = row.majority();
        firsts.insert(key(f), label(f));
        majors.insert(key(m), label(m));
        *cells.entry((key(f), key(m))).or_default() += 1;
    }
    let fk: Vec<(u8, u8)> = firsts.keys().copied().collect();
    let mk: Vec<(u8, u8)> = majors.keys().copied().collect();
    Confusion {
        first: firsts.into_values().collect(),
        majority: majors.into_values().collect(),
        counts: fk
            .iter()
            .map(|f| {
                mk.iter()
                    .map(|m| cells.get(&(*f, *m)).copied().unwrap_or(0))
                    .collect()
            })
            .collect(),
    }
}

/// One `suggest` of a rule, measured on the rows the rule fired on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SuggestionStat {
    /// The node suggested (`cutkosky.power`).
    pub node: String,
    /// The factor, when it is a constant.
    pub cf: Option<f64>,
    /// Observations (of those rows) that fell in the node's subtree.
    pub observed: u64,
    /// `observed` over the rows' observations.
    pub share: f64,
}

/// One rule, on the counted rows it fired on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RuleStat {
    /// The rule's name.
    pub rule: String,
    /// Where it is (`rules/human.rules:40:1`).
    pub location: String,
    /// Counted rows it fired on.
    pub rows: usize,
    /// Observations of those rows.
    pub observations: u64,
    /// Share of those rows whose first choice was observed.
    pub first_observed: f64,
    /// Each of its `suggest` actions on a comparable taxonomy, in source order.
    pub suggestions: Vec<SuggestionStat>,
}

/// The per-rule table: every rule that fired on a counted row, in program order.
pub fn rule_table(
    kb: &kb::KnowledgeBase,
    structure: &Structure,
    rows: &[RowResult],
    table: &[Row],
) -> Vec<RuleStat> {
    let mut out = Vec::new();
    for rule in kb.program().rules() {
        let on: Vec<(&RowResult, &Row)> = rows
            .iter()
            .zip(table)
            .filter(|(r, _)| r.counted && r.fired.iter().any(|f| **f == *rule.name))
            .collect();
        if on.is_empty() {
            continue;
        }
        let observations: u64 = on.iter().map(|(r, _)| u64::from(r.n)).sum();
        let observed_first = on.iter().filter(|(r, _)| r.observed).count();
        let suggestions = rule
            .supports
            .iter()
            .filter(|s| super::feix::COMPARABLE_TAXONOMIES.contains(&&*s.node.taxonomy))
            .map(|s| {
                let node = format!("{}.{}", s.node.taxonomy, s.node.node);
                let leaves = structure.feix_under(&node);
                let observed: u64 = on
                    .iter()
                    .map(|(_, row)| {
                        leaves
                            .iter()
                            .map(|f| u64::from(row.count_of(Grasp::Feix(*f))))
                            .sum::<u64>()
                    })
                    .sum();
                SuggestionStat {
                    node,
                    cf: s.cf,
                    observed,
                    share: if observations > 0 {
                        observed as f64 / observations as f64
                    } else {
                        0.0
                    },
                }
            })
            .collect();
        out.push(RuleStat {
            rule: rule.name.to_string(),
            location: rule.location.to_string(),
            rows: on.len(),
            observations,
            first_observed: observed_first as f64 / on.len() as f64,
            suggestions,
        });
    }
    out
}
