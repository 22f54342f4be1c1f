//! The explanation API: `why NODE`, `why-not NODE` and `compare A B`, read from the record kept
//! during inference ([`super::Trace`], [`super::Inference::nodes`]). Each answer is plain
//! serialisable data; the renderer prints it as text.

use std::collections::BTreeSet;

use serde::Serialize;

use units::format_number;

use super::cf::Belief;
use super::inference::{
    Counterpart, EvidenceItem, Exclusion, Inference, NodeBelief, RankedGrasp, Realisation,
};
use super::trace::{Failure, Firing};
use super::value::{Location, Name, NodeRef, Provenance};

/// A node name that the inference's taxonomy does not have.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("taxonomy `{taxonomy}` has no node `{given}`")]
pub struct ExplainError {
    /// The taxonomy asked about.
    pub taxonomy: String,
    /// The node name as given.
    pub given: String,
}

/// Why a node has the belief it has.
#[derive(Clone, Debug, Serialize)]
pub struct Why {
    /// The node explained.
    pub node: NodeRef,
    /// Its label, if declared.
    pub label: Option<Name>,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Node names from the root down.
    pub path: Vec<Name>,
    /// Its belief, combined over the node and its ancestors.
    pub belief: Belief,
    /// The grasp's share of the distribution over the eligible grasps (`None` for an internal
    /// node).
    pub probability: Option<f64>,
    /// Rank among the grasps (`None` for an internal node).
    pub rank: Option<u32>,
    /// Number of grasps ranked.
    pub of: u32,
    /// The same node in the other taxonomies.
    pub mapped: Vec<Counterpart>,
    /// True when the node is the chosen grasp.
    pub chosen: bool,
    /// Whether the hand can form it (`None` for an internal node).
    pub realisation: Option<Realisation>,
    /// The hand of the problem, if any.
    pub hand: Option<String>,
    /// The `rule_out` that excludes it, if one does.
    pub excluded_by: Option<Exclusion>,
    /// Evidence on the node and its ancestors, root first.
    pub evidence: Vec<EvidenceItem>,
    /// The firings that gave that evidence or the exclusion, in firing order.
    pub firings: Vec<Firing>,
    /// Firings that derived facts those firings matched (transitively), in firing order.
    pub supporting: Vec<Firing>,
}

/// One reason a node was not chosen.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum WhyNotReason {
    /// The node, or an ancestor, was ruled out.
    Excluded {
        /// The `rule_out` that excludes it.
        exclusion: Exclusion,
        /// That rule's rationale.
        rationale: Option<Name>,
    },
    /// An internal node: the choice is among grasp types.
    NotAGrasp,
    /// The hand cannot form this grasp.
    NotRealisable {
        /// The hand of the problem, if any.
        hand: Option<String>,
    },
    /// Another grasp had more belief.
    LowerBelief {
        /// The node's belief.
        belief: f64,
        /// The grasp chosen instead.
        chosen: NodeRef,
        /// The chosen grasp's belief.
        chosen_belief: f64,
    },
    /// Equal belief; the chosen grasp won the tie.
    LostTie {
        /// The grasp chosen instead.
        chosen: NodeRef,
        /// How the tie was broken.
        reason: String,
    },
    /// Nothing was chosen.
    NoChoice {
        /// Why nothing was chosen.
        reason: String,
    },
    /// A rule gave evidence against the node or an ancestor.
    EvidenceAgainst {
        /// The evidence against it.
        evidence: EvidenceItem,
        /// That rule's rationale.
        rationale: Option<Name>,
    },
    /// A rule that would have supported the node (or an ancestor) did not fire.
    RuleDidNotFire {
        /// The rule.
        rule: Name,
        /// Its rationale.
        rationale: Option<Name>,
        /// Where it is declared.
        location: Location,
        /// The node its `suggest` names.
        supports: NodeRef,
        /// The certainty factor it would give, when a constant.
        cf: Option<f64>,
        /// The first condition that failed at its last evaluation.
        failure: Option<Box<Failure>>,
    },
}

/// Why a node was not chosen.
#[derive(Clone, Debug, Serialize)]
pub struct WhyNot {
    /// The node asked about.
    pub node: NodeRef,
    /// Its label, if declared.
    pub label: Option<Name>,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Its belief.
    pub belief: Belief,
    /// Its rank among the grasps (`None` for an internal node).
    pub rank: Option<u32>,
    /// It was chosen after all.
    pub is_chosen: bool,
    /// The grasp chosen, if any.
    pub chosen: Option<NodeRef>,
    /// Every reason it was not chosen, most decisive first.
    pub reasons: Vec<WhyNotReason>,
    /// How the schema's slots print, for the failed conditions' actual and required values.
    #[serde(skip)]
    pub display: std::sync::Arc<super::slot_display::SlotDisplay>,
}

/// One side of a comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Side {
    /// The node.
    pub node: NodeRef,
    /// Its label, if declared.
    pub label: Option<Name>,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Its belief.
    pub belief: Belief,
    /// Its rank among the grasps (`None` for an internal node).
    pub rank: Option<u32>,
    /// Whether the hand can form it (`None` for an internal node).
    pub realisation: Option<Realisation>,
    /// The `rule_out` that excludes it, if one does.
    pub excluded_by: Option<Exclusion>,
    /// Evidence on this side's path below the common ancestor: what separates it from the other.
    pub evidence: Vec<EvidenceItem>,
}

/// The evidence that separates two nodes.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The first node compared.
    pub a: Side,
    /// The second node compared.
    pub b: Side,
    /// Their nearest common ancestor, if they are in one tree.
    pub common_ancestor: Option<NodeRef>,
    /// Evidence on the common ancestor and above, which counts for both.
    pub shared: Vec<EvidenceItem>,
    /// The node that ranks higher, if they differ.
    pub preferred: Option<NodeRef>,
    /// The comparison in one sentence.
    pub verdict: String,
}

fn fmt_cf(v: f64) -> String {
    format_number(v, 4)
}

impl Inference {
    fn require(&self, node: &str) -> Result<&NodeBelief, ExplainError> {
        self.node(node).ok_or_else(|| ExplainError {
            taxonomy: self.taxonomy.to_string(),
            given: node.to_string(),
        })
    }

    /// The node and its ancestors, root first.
    fn path_beliefs<'a>(&'a self, b: &'a NodeBelief) -> Vec<&'a NodeBelief> {
        let mut out = vec![b];
        let mut cur = b.parent.clone();
        while let Some(p) = cur {
            match self.nodes.iter().find(|n| n.node.node == p) {
                Some(n) => {
                    out.push(n);
                    cur = n.parent.clone();
                }
                None => break,
            }
        }
        out.reverse();
        out
    }

    fn evidence_on_path(&self, b: &NodeBelief) -> Vec<EvidenceItem> {
        evidence_of(&self.path_beliefs(b))
    }

    /// Every exclusion counted for the node, nearest first: on the node and its ancestors, then
    /// on the nodes of other taxonomies they map to.
    fn exclusions_on_path(&self, b: &NodeBelief) -> Vec<Exclusion> {
        let path = self.path_beliefs(b);
        let mut out: Vec<Exclusion> = path
            .iter()
            .rev()
            .flat_map(|n| n.exclusions.iter().cloned())
            .collect();
        for n in path.iter().rev() {
            for x in &n.mapped_exclusions {
                if !out.contains(x) {
                    out.push(x.clone());
                }
            }
        }
        out
    }

    fn rank_of(&self, node: &NodeRef) -> Option<&RankedGrasp> {
        self.ranked.iter().find(|g| g.node == *node)
    }

    /// The firings with these numbers and those that derived the facts they matched.
    fn firings_with_support(&self, numbers: &BTreeSet<u32>) -> (Vec<Firing>, Vec<Firing>) {
        let direct: Vec<Firing> = numbers
            .iter()
            .filter_map(|n| self.trace.firing(*n).cloned())
            .collect();
        let mut seen = numbers.clone();
        let mut support = BTreeSet::new();
        let mut stack: Vec<u32> = numbers.iter().copied().collect();
        while let Some(n) = stack.pop() {
            let Some(f) = self.trace.firing(n) else {
                continue;
            };
            for m in &f.matched {
                if let Some(Provenance::Derived { firing, .. }) = &m.provenance
                    && seen.insert(*firing)
                {
                    support.insert(*firing);
                    stack.push(*firing);
                }
            }
        }
        let supporting = support
            .iter()
            .filter_map(|n| self.trace.firing(*n).cloned())
            .collect();
        (direct, supporting)
    }

    /// Why a node has its belief: the evidence on it and its ancestors, with the firings that
    /// gave it (their matched facts and builtin calls) and the firings those relied on.
    pub fn why(&self, node: &str) -> Result<Why, ExplainError> {
        let b = self.require(node)?;
        let evidence = self.evidence_on_path(b);
        let mut numbers: BTreeSet<u32> = evidence.iter().map(|e| e.firing).collect();
        numbers.extend(self.exclusions_on_path(b).iter().map(|x| x.firing));
        let (firings, supporting) = self.firings_with_support(&numbers);
        let ranked = self.rank_of(&b.node);
        Ok(Why {
            node: b.node.clone(),
            label: b.label.clone(),
            number: b.number,
            path: self
                .path_beliefs(b)
                .iter()
                .map(|n| n.node.node.clone())
                .collect(),
            belief: b.belief,
            probability: ranked.map(|g| g.probability),
            rank: ranked.map(|g| g.rank),
            of: u32::try_from(self.ranked.len()).unwrap_or(u32::MAX),
            mapped: b.mapped.clone(),
            chosen: self.chosen.as_ref().is_some_and(|c| c.node == b.node),
            realisation: ranked.map(|g| g.realisation),
            hand: self.hand.clone(),
            excluded_by: b.excluded_by.clone(),
            evidence,
            firings,
            supporting,
        })
    }

    /// The explanation of the choice (`why` of the chosen grasp), if one was chosen.
    pub fn explanation(&self) -> Option<Why> {
        let c = self.chosen.as_ref()?;
        self.why(&c.node.to_string()).ok()
    }

    /// Why a node was not chosen: exclusion (with the rule), realisability, belief against the
    /// chosen grasp, evidence against it, and each rule that would have supported it but did not
    /// fire, with the first condition that failed and the actual value against the required one.
    pub fn why_not(&self, node: &str) -> Result<WhyNot, ExplainError> {
        let b = self.require(node)?;
        let ranked = self.rank_of(&b.node);
        let is_chosen = self.chosen.as_ref().is_some_and(|c| c.node == b.node);
        let mut reasons = Vec::new();
        if !is_chosen {
            if !b.is_grasp && ranked.is_none() {
                reasons.push(WhyNotReason::NotAGrasp);
            }
            // Every exclusion on the node and its ancestors, nearest first, then those on the
            // nodes they map to.
            for x in self.exclusions_on_path(b) {
                reasons.push(WhyNotReason::Excluded {
                    rationale: self
                        .trace
                        .rule(&x.rule)
                        .and_then(|r| r.info.rationale.clone()),
                    exclusion: x,
                });
            }
            if let Some(g) = ranked {
                if g.realisation == Realisation::NotRealisable {
                    reasons.push(WhyNotReason::NotRealisable {
                        hand: self.hand.clone(),
                    });
                }
                match &self.chosen {
                    Some(c) if g.eligible => {
                        let chosen_rank = self.rank_of(&c.node);
                        if (g.belief - c.belief).abs() > 1e-9 {
                            reasons.push(WhyNotReason::LowerBelief {
                                belief: g.belief,
                                chosen: c.node.clone(),
                                chosen_belief: c.belief,
                            });
                        } else if let Some(cr) = chosen_rank {
                            reasons.push(WhyNotReason::LostTie {
                                chosen: c.node.clone(),
                                reason: tie_reason(self, cr, g),
                            });
                        }
                    }
                    Some(_) => {}
                    None => reasons.push(WhyNotReason::NoChoice {
                        reason: self.no_choice.clone().unwrap_or_default(),
                    }),
                }
            }
            for e in self.evidence_on_path(b) {
                if e.cf < 0.0 {
                    reasons.push(WhyNotReason::EvidenceAgainst {
                        rationale: self
                            .trace
                            .rule(&e.rule)
                            .and_then(|r| r.info.rationale.clone()),
                        evidence: e,
                    });
                }
            }
        }
        if !is_chosen {
            let beliefs = self.path_beliefs(b);
            let path: Vec<&NodeRef> = beliefs
                .iter()
                .flat_map(|n| std::iter::once(&n.node).chain(n.mapped_sources.iter()))
                .collect();
            for r in &self.trace.rules {
                if !r.fired.is_empty() {
                    continue;
                }
                let Some(s) = r
                    .info
                    .supports
                    .iter()
                    .filter(|s| s.cf.is_none_or(|cf| cf > 0.0))
                    .find(|s| path.contains(&&s.node))
                else {
                    continue;
                };
                reasons.push(WhyNotReason::RuleDidNotFire {
                    rule: r.info.name.clone(),
                    rationale: r.info.rationale.clone(),
                    location: r.info.location.clone(),
                    supports: s.node.clone(),
                    cf: s.cf,
                    failure: r.last_failure.clone().map(Box::new),
                });
            }
        }
        Ok(WhyNot {
            node: b.node.clone(),
            label: b.label.clone(),
            number: b.number,
            belief: b.belief,
            rank: ranked.map(|g| g.rank),
            is_chosen,
            chosen: self.chosen.as_ref().map(|c| c.node.clone()),
            reasons,
            display: self.display.clone(),
        })
    }

    /// The evidence that separates two nodes: what each has below their lowest common
    /// ancestor, what they share, and which ranks higher and why.
    pub fn compare(&self, a: &str, b: &str) -> Result<Comparison, ExplainError> {
        let na = self.require(a)?;
        let nb = self.require(b)?;
        let pa = self.path_beliefs(na);
        let pb = self.path_beliefs(nb);
        let common: Vec<&NodeBelief> = pa
            .iter()
            .zip(pb.iter())
            .take_while(|(x, y)| x.node == y.node)
            .map(|(x, _)| *x)
            .collect();
        let shared = evidence_of(&common);
        let side = |n: &NodeBelief, path: &[&NodeBelief]| {
            let g = self.rank_of(&n.node);
            Side {
                node: n.node.clone(),
                label: n.label.clone(),
                number: n.number,
                belief: n.belief,
                rank: g.map(|g| g.rank),
                realisation: g.map(|g| g.realisation),
                excluded_by: n.excluded_by.clone(),
                evidence: evidence_of(path.get(common.len()..).unwrap_or(&[]))
                    .into_iter()
                    .filter(|e| !shared.contains(e))
                    .collect(),
            }
        };
        let sa = side(na, &pa);
        let sb = side(nb, &pb);
        let (preferred, verdict) = verdict(self, na, nb);
        Ok(Comparison {
            a: sa,
            b: sb,
            common_ancestor: common.last().map(|n| n.node.clone()),
            shared,
            preferred,
            verdict,
        })
    }
}

/// The evidence counted for a path of nodes, root first: each node's own, then what its
/// mappings to other taxonomies add; each piece once.
fn evidence_of(path: &[&NodeBelief]) -> Vec<EvidenceItem> {
    let mut out: Vec<EvidenceItem> = Vec::new();
    for n in path {
        for e in n.evidence.iter().chain(n.mapped_evidence.iter()) {
            if !out.contains(e) {
                out.push(e.clone());
            }
        }
    }
    out
}

/// Why the higher-ranked of two equally believed grasps won.
fn tie_reason(inf: &Inference, winner: &RankedGrasp, loser: &RankedGrasp) -> String {
    if winner.realisation != loser.realisation {
        return format!(
            "equal belief; {} is {} and {} only {}",
            winner.node, winner.realisation, loser.node, loser.realisation
        );
    }
    let depth = |g: &RankedGrasp| {
        inf.nodes
            .iter()
            .find(|n| n.node == g.node)
            .map(|n| n.depth)
            .unwrap_or(0)
    };
    if depth(winner) != depth(loser) {
        return format!(
            "equal belief; {} is more specific (depth {} against {})",
            winner.node,
            depth(winner),
            depth(loser)
        );
    }
    format!("equal belief and depth; {} is declared first", winner.node)
}

fn verdict(inf: &Inference, a: &NodeBelief, b: &NodeBelief) -> (Option<NodeRef>, String) {
    if a.node == b.node {
        return (None, format!("{} is the same node", a.node));
    }
    match (inf.rank_of(&a.node), inf.rank_of(&b.node)) {
        (Some(ga), Some(gb)) => {
            let (w, l) = if ga.rank < gb.rank {
                (ga, gb)
            } else {
                (gb, ga)
            };
            let why = if !l.eligible && w.eligible {
                if l.excluded {
                    let by = inf
                        .nodes
                        .iter()
                        .find(|n| n.node == l.node)
                        .and_then(|n| n.excluded_by.as_ref())
                        .map(|x| format!(" by rule {} (rule_out {})", x.rule, x.node))
                        .unwrap_or_default();
                    format!("{} is excluded{by}", l.node)
                } else {
                    format!("{} cannot be formed by the hand", l.node)
                }
            } else if (w.belief - l.belief).abs() > 1e-9 {
                format!("belief {} against {}", fmt_cf(w.belief), fmt_cf(l.belief))
            } else {
                tie_reason(inf, w, l)
            };
            (
                Some(w.node.clone()),
                format!(
                    "{} ranks above {} (#{} against #{}): {why}",
                    w.node, l.node, w.rank, l.rank
                ),
            )
        }
        _ => {
            let (x, y) = (a.belief.value, b.belief.value);
            if (x - y).abs() <= 1e-9 {
                (
                    None,
                    format!("{} and {} have equal belief {}", a.node, b.node, fmt_cf(x)),
                )
            } else {
                let (w, l, bw, bl) = if x > y { (a, b, x, y) } else { (b, a, y, x) };
                (
                    Some(w.node.clone()),
                    format!(
                        "{} has more belief than {}: {} against {}",
                        w.node,
                        l.node,
                        fmt_cf(bw),
                        fmt_cf(bl)
                    ),
                )
            }
        }
    }
}
