//! What the rule base predicts for a row, in Feix terms, and the evidence behind it kept so that
//! the prediction can be recomputed for other certainty factors without running the rules again
//! (calibration).
//!
//! Recomputing is exact because a certainty factor changes no rule's firing: conditions read
//! facts, never beliefs, so the same rules fire with the same evidence nodes and exclusions
//! whatever the numbers; only the combination (MYCIN, `engine::cf::combine_all` over a leaf and
//! its ancestors) and the ranking change. The ranking repeats the engine's order: eligible
//! first, belief (compared at 1e-9), realised before approximated, deeper first, declaration
//! order. A test compares the two on every row of the shipped table.
//!
//! Probability: one definition serves the engine, `evaluate` and `calibrate`: the engine's
//! softmax of the beliefs over the eligible grasps (`engine::cf::softmax`, sharpness k from
//! `planner.belief_sharpness` or the engine's default). A row's run keeps the k its inference
//! used; a replay may try another (calibration fits k).

use std::collections::BTreeMap;

use engine::cf::{combine_all, softmax};
use engine::{Inference, Realisation};
use kb::KnowledgeBase;
use taxonomy::Taxonomy;

use super::EvaluationError;
use super::feix::{Grasp, feix_of};

/// Floor of a probability in the log-loss, so that an observed grasp the rules gave no chance
/// (ruled out, or one the hand cannot form: the softmax gives it 0) costs ln(1000) per
/// observation rather than infinity.
pub const PROBABILITY_FLOOR: f64 = 1e-3;

/// The ranking of one row in Feix terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Grasps the hand can form and no rule excluded, best first (Feix numbers).
    pub ranked: Vec<u8>,
    /// Their beliefs, in the same order.
    pub beliefs: Vec<f64>,
    /// Their probabilities, in the same order: the engine's softmax over every eligible grasp
    /// (`RankedGrasp::probability`), so they sum to 1 less what eligible grasps with no Feix
    /// number take.
    pub probabilities: Vec<f64>,
    /// The softmax sharpness k the probabilities were computed with.
    pub sharpness: f64,
    /// Whether `ranked[0]` is the engine's choice (its belief is above the threshold).
    pub chosen: bool,
}

impl Prediction {
    /// The first choice, if the engine made one.
    pub fn first(&self) -> Option<u8> {
        if self.chosen {
            self.ranked.first().copied()
        } else {
            None
        }
    }

    /// The first `k` of the ranking.
    pub fn top(&self, k: usize) -> &[u8] {
        &self.ranked[..k.min(self.ranked.len())]
    }

    /// 1-based rank of a grasp, if ranked.
    pub fn rank_of(&self, g: Grasp) -> Option<usize> {
        let f = g.feix()?;
        self.ranked.iter().position(|r| *r == f).map(|i| i + 1)
    }

    /// The probability of a grasp: the engine's, 0 for grasps not ranked (excluded, or not
    /// formed by the hand).
    pub fn probability(&self, g: Grasp) -> f64 {
        g.feix()
            .and_then(|f| self.ranked.iter().position(|r| *r == f))
            .and_then(|i| self.probabilities.get(i).copied())
            .unwrap_or(0.0)
    }
}

/// Where a piece of evidence gets its certainty factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cf {
    /// A rule's constant, `Structure::params[i]`.
    Param(usize),
    /// Computed by the rule (`cf 0.5 * x`): fixed.
    Fixed(f64),
}

/// One `suggest NODE cf X` with a constant X: what calibration may change.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Param {
    /// The rule's name.
    pub rule: String,
    /// Which of the rule's `suggest` actions (0-based, in source order).
    pub index: usize,
    /// The node suggested, `cutkosky.power`.
    pub node: String,
    /// The value in the rules.
    pub value: f64,
    /// Where the rule is (`rules/function.rules:44:1`).
    pub location: String,
}

/// A leaf of the choice taxonomy.
#[derive(Clone, Debug)]
struct Leaf {
    name: String,
    feix: Option<u8>,
    depth: u32,
    order: u32,
    /// Indices (into the taxonomy's node names) of the leaf and its ancestors.
    path: Vec<usize>,
}

/// What stays the same for every row: the choice taxonomy's leaves and the rules' constants.
#[derive(Clone, Debug)]
pub struct Structure {
    /// The choice taxonomy (`feix` or `cutkosky`).
    pub taxonomy: String,
    leaves: Vec<Leaf>,
    node_index: BTreeMap<String, usize>,
    /// Every constant factor of a `suggest`, in program order: what calibration may change.
    pub params: Vec<Param>,
    /// Feix grasps under each node a rule suggests (`cutkosky.power` -> 1, 2, 3, ...).
    subtree: BTreeMap<String, Vec<u8>>,
    min_belief: f64,
}

/// One row's run: the engine's prediction and what recomputing it needs.
#[derive(Clone, Debug)]
pub struct RowRun {
    /// The engine's prediction.
    pub prediction: Prediction,
    /// Rules that fired (program order, each once).
    pub fired: Vec<String>,
    /// Evidence: the node (index) and its certainty factor.
    evidence: Vec<(usize, Cf)>,
    /// Per leaf (in `Structure` order): eligible, and realisation.
    status: Vec<(bool, Realisation)>,
}

/// A leaf in the recomputed ranking: the engine's sort key (not eligible, belief quantised and
/// negated, realisation, depth from the bottom, declaration order), then its belief and Feix number.
type Candidate = (bool, i64, Realisation, u32, u32, f64, Option<u8>);

impl RowRun {
    /// The evidence: each node (index) with its certainty factor.
    pub(crate) fn evidence(&self) -> impl Iterator<Item = (usize, Cf)> + '_ {
        self.evidence.iter().copied()
    }
}

impl Structure {
    /// The structure of `kb` for choosing from `taxonomy`, which must number its leaves in Feix
    /// terms (`feix`, or `cutkosky` whose 1-16 are Feix 1-16).
    pub fn new(
        kb: &KnowledgeBase,
        taxonomy: &str,
        min_belief: f64,
    ) -> Result<Structure, EvaluationError> {
        let Some(tax) = kb.taxonomies().get(taxonomy) else {
            return Err(EvaluationError::Taxonomy(format!(
                "the knowledge base has no taxonomy `{taxonomy}` (it has: {})",
                kb.taxonomies().names().join(", ")
            )));
        };
        if !super::feix::COMPARABLE_TAXONOMIES.contains(&taxonomy) {
            return Err(EvaluationError::Taxonomy(format!(
                "taxonomy `{taxonomy}` is not numbered in Feix terms: evaluate compares with feix or cutkosky"
            )));
        }
        let mut ids = tax.nodes();
        ids.sort_by_key(|n| n.index());
        let node_index: BTreeMap<String, usize> = ids
            .iter()
            .map(|id| (tax.name_of(*id).to_string(), id.index()))
            .collect();
        let leaves = tax
            .grasps()
            .into_iter()
            .map(|id| Leaf {
                name: tax.name_of(id).to_string(),
                feix: feix_of(taxonomy, tax.node(id).number),
                depth: tax.depth(id),
                order: tax.order(id),
                path: tax.path_to_root(id).iter().map(|p| p.index()).collect(),
            })
            .collect();
        let mut params = Vec::new();
        let mut subtree = BTreeMap::new();
        // Every taxonomy's constants: evidence on a node of another taxonomy counts where a node
        // maps to it (`cutkosky: cutkosky.tripod` in feix.tax).
        for rule in kb.program().rules() {
            for (index, s) in rule.supports.iter().enumerate() {
                let key = format!("{}.{}", s.node.taxonomy, s.node.node);
                if let Some(t) = kb.taxonomies().get(&s.node.taxonomy) {
                    subtree
                        .entry(key.clone())
                        .or_insert_with(|| feix_under(t, &s.node.taxonomy, &s.node.node));
                }
                if let Some(value) = s.cf {
                    params.push(Param {
                        rule: rule.name.to_string(),
                        index,
                        node: key,
                        value,
                        location: rule.location.to_string(),
                    });
                }
            }
        }
        Ok(Structure {
            taxonomy: taxonomy.to_string(),
            leaves,
            node_index,
            params,
            subtree,
            min_belief,
        })
    }

    /// The rules' constants as a vector, in `params` order.
    pub fn values(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.value).collect()
    }

    /// Feix grasps under a suggested node (`cutkosky.power`).
    pub fn feix_under(&self, node: &str) -> &[u8] {
        self.subtree.get(node).map_or(&[], Vec::as_slice)
    }

    /// Reads one inference.
    pub fn row_run(&self, kb: &KnowledgeBase, inf: &Inference) -> RowRun {
        let mut ranked = Vec::new();
        let mut beliefs = Vec::new();
        let mut probabilities = Vec::new();
        for g in inf.ranked.iter().filter(|g| g.eligible) {
            if let Some(f) = feix_of(&self.taxonomy, g.number) {
                ranked.push(f);
                beliefs.push(g.belief);
                probabilities.push(g.probability);
            }
        }
        let prediction = Prediction {
            ranked,
            beliefs,
            probabilities,
            sharpness: inf.belief_sharpness,
            chosen: inf.chosen.is_some(),
        };
        let by_leaf: BTreeMap<&str, (bool, Realisation)> = inf
            .ranked
            .iter()
            .map(|g| (&*g.node.node, (g.eligible, g.realisation)))
            .collect();
        let status = self
            .leaves
            .iter()
            .map(|l| {
                by_leaf
                    .get(l.name.as_str())
                    .copied()
                    .unwrap_or((false, Realisation::NotRealisable))
            })
            .collect();
        let mut evidence = Vec::new();
        for nb in &inf.nodes {
            let Some(&node) = self.node_index.get(&*nb.node.node) else {
                continue;
            };
            // Several constants of one rule on one node are told apart by their order.
            let mut used: BTreeMap<(&str, usize), usize> = BTreeMap::new();
            // A node's own evidence and what its mappings add (each piece once along a path).
            for e in nb.evidence.iter().chain(&nb.mapped_evidence) {
                let key = format!("{}.{}", e.node.taxonomy, e.node.node);
                let candidates: Vec<usize> = self
                    .params
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.rule == *e.rule && p.node == key)
                    .map(|(i, _)| i)
                    .collect();
                let firing = e.firing as usize;
                let k = used.entry((&e.rule, firing)).or_insert(0);
                let cf = match candidates.get(*k) {
                    Some(&i) => Cf::Param(i),
                    None => Cf::Fixed(e.cf),
                };
                *k += 1;
                evidence.push((node, cf));
            }
        }
        let mut fired: Vec<String> = Vec::new();
        for r in kb.program().rules() {
            if inf.fired(&r.name) {
                fired.push(r.name.to_string());
            }
        }
        RowRun {
            prediction,
            fired,
            evidence,
            status,
        }
    }

    /// The prediction of a row under other certainty factors (`values`, in `params` order),
    /// with the softmax sharpness the row's inference used.
    pub fn replay(&self, run: &RowRun, values: &[f64]) -> Prediction {
        self.replay_with(run, values, run.prediction.sharpness)
    }

    /// The prediction of a row under other certainty factors and another softmax sharpness k.
    pub fn replay_with(&self, run: &RowRun, values: &[f64], sharpness: f64) -> Prediction {
        let n = self.node_index.len();
        let mut own: Vec<Vec<f64>> = vec![Vec::new(); n];
        for (node, cf) in &run.evidence {
            let v = match cf {
                Cf::Param(i) => values.get(*i).copied().unwrap_or(0.0),
                Cf::Fixed(v) => *v,
            };
            if let Some(slot) = own.get_mut(*node) {
                slot.push(v);
            }
        }
        let quant = |b: f64| (b * 1e9).round() as i64;
        let mut cands: Vec<Candidate> = self
            .leaves
            .iter()
            .zip(&run.status)
            .map(|(leaf, (eligible, realisation))| {
                let belief = combine_all(
                    leaf.path
                        .iter()
                        .flat_map(|p| own.get(*p).into_iter().flatten().copied()),
                )
                .value;
                (
                    !eligible,
                    -quant(belief),
                    *realisation,
                    u32::MAX - leaf.depth,
                    leaf.order,
                    belief,
                    leaf.feix,
                )
            })
            .collect();
        cands.sort_by_key(|c| (c.0, c.1, c.2, c.3, c.4));
        let chosen = cands.first().is_some_and(|c| !c.0 && c.5 > self.min_belief);
        // The engine's softmax, over every eligible grasp (a Cutkosky grasp with no Feix
        // number takes its share too), in the sorted order.
        let eligible: Vec<Option<f64>> = cands.iter().map(|c| (!c.0).then_some(c.5)).collect();
        let shares = softmax(&eligible, sharpness);
        let mut ranked = Vec::new();
        let mut beliefs = Vec::new();
        let mut probabilities = Vec::new();
        for (c, p) in cands.iter().zip(shares).filter(|(c, _)| !c.0) {
            if let Some(f) = c.6 {
                ranked.push(f);
                beliefs.push(c.5);
                probabilities.push(p);
            }
        }
        Prediction {
            ranked,
            beliefs,
            probabilities,
            sharpness,
            chosen,
        }
    }
}

fn feix_under(tax: &Taxonomy, taxonomy: &str, node: &str) -> Vec<u8> {
    let Some(id) = tax.by_name(node) else {
        return Vec::new();
    };
    let mut out: Vec<u8> = tax
        .leaves_under(id)
        .into_iter()
        .chain(tax.is_leaf(id).then_some(id))
        .filter_map(|l| feix_of(taxonomy, tax.node(l).number))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}
