//! The result of inference: beliefs on taxonomy nodes, the ranked grasps, the choice, planner
//! parameters, notes, facts with provenance and the trace. Plain data (Serialize), independent of
//! the program and working memory that produced it.
//!
//! The choice taxonomy: `RunOptions::taxonomy` (`--taxonomy`), else the hand's `taxonomy` fact,
//! else the primary one (`cutkosky`).
//!
//! Belief: a node's belief combines (with [`super::cf::combine_all`]) the certainty factors of
//! all evidence on the node itself and on every one of its ancestors. So `suggest
//! cutkosky.precision cf 0.6` counts for every precision grasp, and evidence on one grasp adds
//! to it. Across taxonomies (`Taxonomies::evidence_sources`): evidence on a node the node or an
//! ancestor maps to (`cutkosky: cutkosky.tripod` in feix.tax), and on that node's ancestors,
//! counts too, each piece once. So a Feix grasp counts the evidence of its Cutkosky grasp.
//!
//! Probability: the belief is the strength of the evidence, and MYCIN's combination over a
//! grasp and its ancestors saturates (three pieces of 0.5 give 0.875). To read the grasps as a
//! distribution, each eligible grasp gets `probability = exp(k b) / sum over eligible grasps of
//! exp(k b)` (a softmax of the beliefs b with sharpness k: `planner.belief_sharpness` when a rule
//! or the problem sets it, else `RunOptions::belief_sharpness`, default
//! [`DEFAULT_BELIEF_SHARPNESS`]). Grasps that are excluded or that the hand cannot form get 0.
//! The probabilities of the eligible grasps sum to 1; they are strictly increasing in the
//! belief, so ranking by them is ranking by belief.
//!
//! Exclusion: `rule_out N` excludes N and every node below it, and every node whose evidence
//! sources include N (a Feix grasp mapped below a ruled-out Cutkosky node).
//!
//! Realisation: the hand's `realises` and `approximates` facts list nodes; a grasp is realised
//! (or approximated) if it, or one of its ancestors, is listed, or the grasp it maps to in
//! another taxonomy (or one of that grasp's ancestors) is (`Taxonomies::realisation_sources`).
//! A hand listing neither is taken to realise every grasp (with a warning).
//!
//! Ranking of the grasps (nodes declared `grasp`): first those the hand realises or approximates
//! and that are not excluded ("eligible"); within each group by belief (highest first), then
//! realised before approximated, then the deeper (more specific) node, then declaration order.
//! The choice is the first eligible grasp if its belief exceeds `RunOptions::min_belief`.

use std::sync::Arc;

use serde::Serialize;

use taxonomy::{NodeId, Taxonomies, Taxonomy};

use super::cf::{Belief, combine_all};
use super::run::{EngineError, Note, RunOptions, Session};
use super::trace::{FactView, RuleReport, Trace};
use super::value::{Location, Name, NodeRef, Value};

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

/// The softmax sharpness k of the grasps' probabilities when neither the rules nor the caller
/// set one: a grasp with belief 0.5 more than another is e^2 = 7.4 times as probable (the
/// calibration against human grasp choices may fit another; docs/KNOWLEDGE.md).
pub const DEFAULT_BELIEF_SHARPNESS: f64 = 4.0;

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
fn node_list(taxes: &Taxonomies, v: Option<&Value>) -> Option<Vec<(usize, NodeId)>> {
    let v = v?;
    let items: Vec<&Value> = match v {
        Value::List(xs) => xs.iter().collect(),
        other => vec![other],
    };
    Some(
        items
            .into_iter()
            .filter_map(|i| i.as_node())
            .filter_map(|n| {
                let ti = taxes.index_of(&n.taxonomy)?;
                let id = taxes.at(ti)?.by_name(&n.node)?;
                Some((ti, id))
            })
            .collect(),
    )
}

/// The nodes of other taxonomies that node `id` of `tax` is the same as.
fn counterparts(taxes: &Taxonomies, tax: &Taxonomy, id: NodeId) -> Vec<Counterpart> {
    taxes
        .counterparts(tax.name(), id)
        .into_iter()
        .map(|(u, m)| {
            let node = u.node(m);
            Counterpart {
                node: NodeRef::new(u.name(), &node.name),
                label: node.label.as_deref().map(Name::from),
                number: node.number,
            }
        })
        .collect()
}

fn fact_value<'a>(s: &'a Session<'_>, kind: &str, slot: &str) -> Option<&'a Value> {
    let id = s.mem.of_kind(kind).into_iter().next()?;
    let f = s.mem.lookup_name(id, slot)?;
    s.mem.fact(f).map(|f| &f.value)
}

/// Builds the result. With `consume`, the session's records are moved into it rather than
/// copied (the session is finished; see `Session::finish`).
pub(crate) fn build(
    s: &mut Session<'_>,
    opts: &RunOptions,
    consume: bool,
) -> Result<Inference, EngineError> {
    let taxes = s.prog.taxonomies.clone();
    // The hand may say which taxonomy its answers are in (`taxonomy: feix` in hands.facts).
    let hand_taxonomy = fact_value(s, "hand", "taxonomy").and_then(|v| match v {
        Value::Node(n) => Some(n.taxonomy.to_string()),
        other => other.as_text().map(str::to_string),
    });
    let tax = match opts.taxonomy.as_ref().or(hand_taxonomy.as_ref()) {
        Some(name) => taxes
            .get(name)
            .ok_or_else(|| EngineError::UnknownTaxonomy {
                name: name.clone(),
                known: taxes.names().iter().map(|n| n.to_string()).collect(),
            })?,
        None => taxes.primary().ok_or(EngineError::NoTaxonomy)?,
    };
    let names = s
        .prog
        .tax_names
        .iter()
        .find(|t| *t.tax == *tax.name())
        .ok_or(EngineError::NoTaxonomy)?;
    let tname = names.tax.clone();
    let at = |v: &Vec<Name>, id: NodeId| {
        v.get(id.index())
            .cloned()
            .unwrap_or_else(|| Name::from("?"))
    };
    let nref = |id: NodeId| NodeRef {
        taxonomy: tname.clone(),
        node: at(&names.names, id),
    };
    let mut warnings = s.warnings.clone();

    // Evidence and exclusions of every taxonomy, by (taxonomy index, node index): mappings let
    // one taxonomy's evidence count in another.
    let mut own: Vec<Vec<Vec<EvidenceItem>>> =
        taxes.iter().map(|t| vec![Vec::new(); t.len()]).collect();
    for e in &s.evidence {
        let Some(ti) = taxes.index_of(&e.target.node.taxonomy) else {
            continue;
        };
        if let Some(slot) = own.get_mut(ti).and_then(|t| t.get_mut(e.target.id.index())) {
            slot.push(EvidenceItem {
                node: e.target.node.clone(),
                cf: e.cf,
                rule: rule_name(s, e.rule),
                firing: e.firing,
            });
        }
    }
    for items in own.iter_mut().flatten() {
        items.sort_by_key(|i| i.firing);
    }
    let mut own_excl: Vec<Vec<Vec<Exclusion>>> =
        taxes.iter().map(|t| vec![Vec::new(); t.len()]).collect();
    for x in &s.exclusions {
        let Some(ti) = taxes.index_of(&x.target.node.taxonomy) else {
            continue;
        };
        if let Some(slot) = own_excl
            .get_mut(ti)
            .and_then(|t| t.get_mut(x.target.id.index()))
        {
            slot.push(Exclusion {
                node: x.target.node.clone(),
                rule: rule_name(s, x.rule),
                firing: x.firing,
                location: s
                    .prog
                    .rules
                    .get(x.rule as usize)
                    .map(|r| r.location.clone())
                    .unwrap_or_else(|| Location {
                        file: Name::from(""),
                        line: 0,
                        col: 0,
                    }),
            });
        }
    }
    let ti = taxes.index_of(tax.name()).unwrap_or(0);
    let evidence_at = |t: usize, id: NodeId| -> &[EvidenceItem] {
        own.get(t)
            .and_then(|v| v.get(id.index()))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    };
    let exclusions_at = |t: usize, id: NodeId| -> &[Exclusion] {
        own_excl
            .get(t)
            .and_then(|v| v.get(id.index()))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    };

    let n = tax.len();
    let mut nodes = Vec::with_capacity(n);
    let mut beliefs = vec![Belief::NONE; n];
    let mut excluded: Vec<Option<Exclusion>> = vec![None; n];
    let mut mapped_of: Vec<Vec<Counterpart>> = vec![Vec::new(); n];
    for id in tax.nodes() {
        let path = tax.path_to_root(id);
        let sources = taxes.evidence_sources(tax.name(), id);
        let belief = combine_all(
            sources
                .iter()
                .flat_map(|(t, m)| evidence_at(*t, *m).iter().map(|e| e.cf)),
        );
        // What the node's own mappings add: the sources its parent does not already have.
        let parent_sources = tax
            .parent(id)
            .map(|p| taxes.evidence_sources(tax.name(), p))
            .unwrap_or_default();
        let mut mapped_evidence: Vec<EvidenceItem> = Vec::new();
        let mut mapped_exclusions: Vec<Exclusion> = Vec::new();
        let mut mapped_sources: Vec<NodeRef> = Vec::new();
        for (t, m) in &sources {
            if *t == ti || parent_sources.contains(&(*t, *m)) {
                continue;
            }
            if let Some(u) = taxes.at(*t) {
                mapped_sources.push(NodeRef::new(u.name(), u.name_of(*m)));
            }
            mapped_evidence.extend(evidence_at(*t, *m).iter().cloned());
            mapped_exclusions.extend(exclusions_at(*t, *m).iter().cloned());
        }
        mapped_evidence.sort_by_key(|e| e.firing);
        mapped_exclusions.sort_by_key(|x| x.firing);
        let excl = path
            .iter()
            .find_map(|p| exclusions_at(ti, *p).first().cloned())
            .or_else(|| {
                sources
                    .iter()
                    .filter(|(t, _)| *t != ti)
                    .flat_map(|(t, m)| exclusions_at(*t, *m).iter())
                    .min_by_key(|x| x.firing)
                    .cloned()
            });
        if let Some(b) = beliefs.get_mut(id.index()) {
            *b = belief;
        }
        if let Some(x) = excluded.get_mut(id.index()) {
            x.clone_from(&excl);
        }
        let mapped = counterparts(&taxes, tax, id);
        if let Some(m) = mapped_of.get_mut(id.index()) {
            m.clone_from(&mapped);
        }
        let node = tax.node(id);
        nodes.push(NodeBelief {
            node: nref(id),
            label: names.labels.get(id.index()).cloned().flatten(),
            number: node.number,
            parent: names.parents.get(id.index()).cloned().flatten(),
            depth: tax.depth(id),
            is_grasp: node.is_grasp,
            belief,
            evidence: evidence_at(ti, id).to_vec(),
            exclusions: exclusions_at(ti, id).to_vec(),
            excluded_by: excl,
            mapped_evidence,
            mapped_exclusions,
            mapped,
            mapped_sources,
        });
    }

    let hand_name = fact_value(s, "hand", "name")
        .and_then(|v| v.as_text().map(str::to_string))
        .or_else(|| {
            s.mem
                .of_kind("hand")
                .first()
                .and_then(|h| s.mem.entity_ref(*h))
                .map(|e| e.name.to_string())
        });
    let realises = node_list(&taxes, fact_value(s, "hand", "realises"));
    let approximates = node_list(&taxes, fact_value(s, "hand", "approximates"));
    let assume_all = realises.is_none() && approximates.is_none();
    if assume_all {
        warnings.push(format!(
            "hand {} lists no grasps it realises or approximates: every grasp is taken as realisable",
            hand_name.as_deref().unwrap_or("(none given)")
        ));
    }
    let realises = realises.unwrap_or_default();
    let approximates = approximates.unwrap_or_default();
    let realisation = |g: NodeId| {
        let sources = taxes.realisation_sources(tax.name(), g);
        if assume_all || sources.iter().any(|src| realises.contains(src)) {
            Realisation::Realised
        } else if sources.iter().any(|src| approximates.contains(src)) {
            Realisation::Approximated
        } else {
            Realisation::NotRealisable
        }
    };

    struct Cand {
        id: NodeId,
        belief: f64,
        realisation: Realisation,
        excluded: bool,
    }
    let mut cands: Vec<Cand> = tax
        .grasps()
        .into_iter()
        .map(|id| Cand {
            id,
            belief: beliefs.get(id.index()).map(|b| b.value).unwrap_or(0.0),
            realisation: realisation(id),
            excluded: excluded.get(id.index()).is_some_and(Option::is_some),
        })
        .collect();
    // Beliefs are compared at 1e-9 so that equal evidence reached by different float paths ties.
    // The probability is strictly increasing in the belief, so this is also its order.
    let quant = |b: f64| (b * 1e9).round() as i64;
    cands.sort_by_key(|c| {
        let eligible = !c.excluded && c.realisation != Realisation::NotRealisable;
        (
            !eligible,
            std::cmp::Reverse(quant(c.belief)),
            c.realisation,
            std::cmp::Reverse(tax.depth(c.id)),
            tax.order(c.id),
        )
    });
    let sharpness = fact_value(s, "planner", "belief_sharpness")
        .and_then(Value::as_quantity)
        .map(|q| q.value)
        .filter(|k| k.is_finite() && *k >= 0.0)
        .unwrap_or(opts.belief_sharpness);
    let eligible_beliefs: Vec<Option<f64>> = cands
        .iter()
        .map(|c| (!c.excluded && c.realisation != Realisation::NotRealisable).then_some(c.belief))
        .collect();
    let probabilities = super::cf::softmax(&eligible_beliefs, sharpness);
    let path_names = |id: NodeId| -> Arc<[Name]> {
        names
            .paths
            .get(id.index())
            .cloned()
            .unwrap_or_else(|| Arc::from(Vec::new()))
    };
    let ranked: Vec<RankedGrasp> = cands
        .iter()
        .zip(&probabilities)
        .enumerate()
        .map(|(i, (c, p))| {
            let node = tax.node(c.id);
            RankedGrasp {
                rank: u32::try_from(i + 1).unwrap_or(u32::MAX),
                node: nref(c.id),
                label: at(&names.display, c.id),
                number: node.number,
                belief: c.belief,
                probability: *p,
                path: path_names(c.id),
                realisation: c.realisation,
                excluded: c.excluded,
                eligible: !c.excluded && c.realisation != Realisation::NotRealisable,
                mapped: mapped_of.get(c.id.index()).cloned().unwrap_or_default(),
            }
        })
        .collect();
    let (chosen, no_choice) = match ranked.first() {
        Some(top) if top.eligible && top.belief > opts.min_belief => (
            Some(Choice {
                node: top.node.clone(),
                label: top.label.clone(),
                number: top.number,
                belief: top.belief,
                probability: top.probability,
                path: top.path.clone(),
                realisation: top.realisation,
                mapped: top.mapped.clone(),
            }),
            None,
        ),
        Some(top) if top.eligible => (
            None,
            Some(format!(
                "no grasp the hand can form has belief above {}: the best is {} at {}",
                units::format_number(opts.min_belief, 4),
                top.node,
                units::format_number(top.belief, 4)
            )),
        ),
        _ => (
            None,
            Some(format!(
                "hand {} can form none of the grasps that are not excluded",
                hand_name.as_deref().unwrap_or("(none given)")
            )),
        ),
    };

    let object = fact_value(s, "object", "name")
        .and_then(|v| v.as_text().map(str::to_string))
        .or_else(|| {
            s.mem
                .of_kind("object")
                .first()
                .and_then(|o| s.mem.entity_ref(*o))
                .map(|e| e.name.to_string())
        });

    let take_or_clone = |v: &mut Vec<super::memory::Fact>| {
        if consume {
            std::mem::take(v)
        } else {
            v.clone()
        }
    };
    let raw = take_or_clone(&mut s.mem.facts);
    let mut facts: Vec<(u32, FactView)> = raw
        .into_iter()
        .map(|f| {
            (
                f.entity,
                FactView {
                    single: s.mem.is_single(f.entity),
                    entity: s
                        .mem
                        .entity_ref(f.entity)
                        .unwrap_or(super::value::EntityRef {
                            kind: Name::from("?"),
                            name: Name::from("?"),
                        }),
                    shown: s.shown(f.entity, &f.slot),
                    slot: f.slot,
                    value: Some(f.value),
                    provenance: Some(f.provenance),
                },
            )
        })
        .collect();
    // Single entities first (in their fixed order), then the others as created; then by slot.
    facts.sort_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.slot.cmp(&b.1.slot)));
    let facts: Vec<FactView> = facts.into_iter().map(|(_, f)| f).collect();
    let planner: Vec<FactView> = facts
        .iter()
        .filter(|f| &*f.entity.kind == "planner")
        .cloned()
        .collect();

    let prog = s.prog;
    let rules: Vec<RuleReport> = prog
        .rules
        .iter()
        .zip(s.stats.iter_mut())
        .map(|(r, st)| RuleReport {
            info: r.info.clone(),
            evaluations: st.evaluations,
            fired: if consume {
                std::mem::take(&mut st.fired)
            } else {
                st.fired.clone()
            },
            last_failure: if consume {
                st.last_failure.take()
            } else {
                st.last_failure.clone()
            },
        })
        .collect();
    let firing_count = u32::try_from(s.firings.len()).unwrap_or(u32::MAX);
    let (notes, firings) = if consume {
        (std::mem::take(&mut s.notes), std::mem::take(&mut s.firings))
    } else {
        (s.notes.clone(), s.firings.clone())
    };

    Ok(Inference {
        taxonomy: tname.clone(),
        object,
        hand: hand_name,
        chosen,
        no_choice,
        ranked,
        belief_sharpness: sharpness,
        nodes,
        planner,
        notes,
        facts,
        trace: Trace { firings, rules },
        warnings,
        stats: Stats {
            rules: u32::try_from(prog.rules.len()).unwrap_or(u32::MAX),
            evaluations: s.evaluations,
            firings: firing_count,
        },
        display: s.display.clone(),
    })
}

fn rule_name(s: &Session<'_>, r: u32) -> Name {
    s.prog
        .rules
        .get(r as usize)
        .map(|r| r.name.clone())
        .unwrap_or_else(|| Name::from("?"))
}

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
