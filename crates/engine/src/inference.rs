//! The result of inference: beliefs on taxonomy nodes, the ranked grasps, the choice, planner
//! parameters, notes, facts with provenance and the trace. Plain data (Serialize), independent of
//! the program and working memory that produced it.

use std::sync::Arc;

use serde::Serialize;

use super::cf::Belief;
use super::trace::{FactView, Trace};
use super::value::{Location, Name, NodeRef};

/// Whether the hand can form a grasp.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Realisation {
    /// The hand forms the grasp as the taxonomy describes it.
    Realised,
    /// The hand forms an approximation (a parallel jaw's two-face grip for a wrap).
    Approximated,
    /// The hand cannot form the grasp.
    NotRealisable,
}

impl std::fmt::Display for Realisation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Realisation::Realised => "realised",
            Realisation::Approximated => "approximated",
            Realisation::NotRealisable => "not realisable by this hand",
        })
    }
}

/// One piece of evidence on a node.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvidenceItem {
    /// The node the rule suggested (the grasp itself or an ancestor).
    pub node: NodeRef,
    /// The certainty factor given.
    pub cf: f64,
    /// The rule that gave it.
    pub rule: Name,
    /// The firing that gave it.
    pub firing: u32,
}

/// A `rule_out` that excludes a node.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Exclusion {
    /// The node named by `rule_out` (the excluded node or an ancestor).
    pub node: NodeRef,
    /// The rule that excluded it.
    pub rule: Name,
    /// The firing that excluded it.
    pub firing: u32,
    /// Where the `rule_out` is written.
    pub location: Location,
}

/// Belief and status of one node of the choice taxonomy.
#[derive(Clone, Debug, Serialize)]
pub struct NodeBelief {
    /// The node.
    pub node: NodeRef,
    /// Its label, if declared.
    pub label: Option<Name>,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Its parent's name (`None` for a root).
    pub parent: Option<Name>,
    /// Its depth below the root (the root is 0).
    pub depth: u32,
    /// Declared with `grasp`: a candidate of the choice.
    pub is_grasp: bool,
    /// Combined over the node and its ancestors.
    pub belief: Belief,
    /// Evidence given on this node itself.
    pub evidence: Vec<EvidenceItem>,
    /// Every `rule_out` naming this node itself, in firing order.
    pub exclusions: Vec<Exclusion>,
    /// The nearest exclusion on the node or an ancestor (the first by firing on that node);
    /// else the first, by firing, on a node of another taxonomy it maps to.
    pub excluded_by: Option<Exclusion>,
    /// Evidence on the nodes of other taxonomies that this node itself maps to (and their
    /// ancestors), in firing order; counted in `belief`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub mapped_evidence: Vec<EvidenceItem>,
    /// Exclusions of those nodes, in firing order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub mapped_exclusions: Vec<Exclusion>,
    /// The nodes of other taxonomies this node is the same as (`cutkosky.tripod` for
    /// `feix.tripod`).
    pub mapped: Vec<Counterpart>,
    /// The nodes of other taxonomies whose evidence this node's own mappings add (those of its
    /// parent not repeated), for why-not's rules that did not fire.
    #[serde(skip)]
    pub mapped_sources: Vec<NodeRef>,
}

/// The same node in another taxonomy.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Counterpart {
    pub node: NodeRef,
    pub label: Option<Name>,
    pub number: Option<u32>,
}

impl std::fmt::Display for Counterpart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.node)?;
        if let Some(l) = &self.label {
            write!(f, " \"{l}\"")?;
        }
        if let Some(n) = self.number {
            write!(f, " (#{n})")?;
        }
        Ok(())
    }
}

/// One grasp in the ranking.
#[derive(Clone, Debug, Serialize)]
pub struct RankedGrasp {
    /// 1-based.
    pub rank: u32,
    /// The grasp.
    pub node: NodeRef,
    /// Its label, or its name when it has none.
    pub label: Name,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Its belief, combined over the grasp and its ancestors.
    pub belief: f64,
    /// The share of the distribution over the eligible grasps (0 when not eligible).
    pub probability: f64,
    /// Node names from the root down to the grasp.
    pub path: Arc<[Name]>,
    /// Whether the hand can form it.
    pub realisation: Realisation,
    /// A `rule_out` excludes it or an ancestor.
    pub excluded: bool,
    /// Realisable and not excluded.
    pub eligible: bool,
    /// The same grasp in the other taxonomies (empty when it has none there).
    pub mapped: Vec<Counterpart>,
}

/// The chosen grasp.
#[derive(Clone, Debug, Serialize)]
pub struct Choice {
    /// The grasp.
    pub node: NodeRef,
    /// Its label, or its name when it has none.
    pub label: Name,
    /// Its number (`#7`), if declared.
    pub number: Option<u32>,
    /// Its belief.
    pub belief: f64,
    /// Its share of the distribution over the eligible grasps.
    pub probability: f64,
    /// Node names from the root down to the grasp.
    pub path: Arc<[Name]>,
    /// Whether the hand can form it.
    pub realisation: Realisation,
    /// The same grasp in the other taxonomies.
    pub mapped: Vec<Counterpart>,
}

/// Counts for benchmarks and curiosity.
#[derive(Clone, Debug, Serialize)]
pub struct Stats {
    /// Rules in the program.
    pub rules: u32,
    /// Condition evaluations.
    pub evaluations: u32,
    /// Rule firings.
    pub firings: u32,
}

/// A note recorded by a rule.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Note {
    /// The note's text, with its `{...}` parts filled in.
    pub text: String,
    /// The rule and firing, or `None` for notes of the problem loader.
    pub rule: Option<Name>,
    /// The firing that recorded it, for a rule's note.
    pub firing: Option<u32>,
}

/// Everything one inference concluded.
#[derive(Clone, Debug, Serialize)]
pub struct Inference {
    /// The taxonomy the grasp was chosen from.
    pub taxonomy: Name,
    /// The object's name, if the problem has one.
    pub object: Option<String>,
    /// The hand's name, if the problem has one.
    pub hand: Option<String>,
    /// The chosen grasp (`None` when nothing is eligible).
    pub chosen: Option<Choice>,
    /// Why nothing was chosen, when nothing was.
    pub no_choice: Option<String>,
    /// Every grasp of the taxonomy, best first.
    pub ranked: Vec<RankedGrasp>,
    /// The softmax sharpness k the probabilities were computed with.
    pub belief_sharpness: f64,
    /// Every node of the taxonomy, in declaration order.
    pub nodes: Vec<NodeBelief>,
    /// `planner.*` facts (defaults and the values rules set).
    pub planner: Vec<FactView>,
    /// The notes of rules and of the problem loader, in order.
    pub notes: Vec<Note>,
    /// Every fact at the end, single entities first in a fixed order, then by slot.
    pub facts: Vec<FactView>,
    /// Every firing and every rule's record.
    pub trace: Trace,
    /// Warnings of the inference (a certainty factor clamped to -1 .. 1).
    pub warnings: Vec<String>,
    /// Counts of rules, evaluations and firings.
    pub stats: Stats,
    /// How the schema's slots print (`percent` slots as `90%`): for renderers that show values
    /// the trace holds without their slot (why-not's actual against required). Not serialised.
    #[serde(skip)]
    pub display: std::sync::Arc<super::slot_display::SlotDisplay>,
}

/// The nodes a hand's `realises` or `approximates` list names, in any taxonomy, as (taxonomy
/// index, node) pairs; `None` when the hand has no such fact.
impl Inference {
    /// The grasp in the ranking, by `cutkosky.tripod`, `tripod`, `cutkosky#14` or `#14`.
    pub fn ranked_grasp(&self, node: &str) -> Option<&RankedGrasp> {
        let b = self.node(node)?;
        self.ranked.iter().find(|g| g.node == b.node)
    }

    /// A node of the choice taxonomy, by `cutkosky.tripod`, `tripod`, `cutkosky#14`, `#14`.
    pub fn node(&self, text: &str) -> Option<&NodeBelief> {
        let text = text.trim();
        let local = if let Some((tax, rest)) = text.split_once('.') {
            if tax != &*self.taxonomy {
                return None;
            }
            rest
        } else if let Some((tax, num)) = text.split_once('#') {
            if !tax.is_empty() && tax != &*self.taxonomy {
                return None;
            }
            let n: u32 = num.parse().ok()?;
            return self.nodes.iter().find(|b| b.number == Some(n));
        } else {
            text
        };
        self.nodes.iter().find(|b| &*b.node.node == local)
    }

    /// The belief of a node (0 if it has no evidence; `None` if the node does not exist).
    pub fn belief(&self, node: &str) -> Option<f64> {
        self.node(node).map(|b| b.belief.value)
    }

    /// True when the rule fired at least once.
    pub fn fired(&self, rule: &str) -> bool {
        self.trace.fired(rule)
    }

    /// The value of a fact at the end (`object.shape_class`).
    pub fn fact(&self, name: &str) -> Option<&FactView> {
        self.facts.iter().find(|f| f.fact() == name)
    }
}
