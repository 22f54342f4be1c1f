//! The conclusion of a session: the facts and evidence of working memory turned into the
//! [`Inference`], with its beliefs, probabilities, exclusions, realisations and choice.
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
//! [`super::run::DEFAULT_BELIEF_SHARPNESS`]). Grasps that are excluded or that the hand cannot form get 0.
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

use std::any::Any;
use std::sync::Arc;

use taxonomy::{NodeId, Taxonomies, Taxonomy};

use super::cf::{Belief, combine_all};
use super::inference::{
    Choice, Counterpart, EvidenceItem, Exclusion, Inference, NodeBelief, RankedGrasp, Realisation,
    Stats,
};
use super::ir::Program;
use super::run::{EngineError, Input, RunOptions, Session};
use super::trace::{FactView, RuleReport, Trace};
use super::value::{Location, Name, NodeRef, Value};

impl Session<'_> {
    /// Fires rules until none is active. Returns the result of inference; may be called again
    /// after [`Session::assert`] to continue from the current state.
    pub fn run(&mut self, ext: &dyn Any, opts: &RunOptions) -> Result<Inference, EngineError> {
        self.fire_all(ext, opts)?;
        build(self, opts, false)
    }

    /// [`Session::run`] for a session that is not needed afterwards: the result takes the
    /// session's records instead of copying them.
    pub fn finish(mut self, ext: &dyn Any, opts: &RunOptions) -> Result<Inference, EngineError> {
        self.fire_all(ext, opts)?;
        build(&mut self, opts, true)
    }
}

/// Runs one problem to the end: a [`Session`] over `input`, fired to quiescence.
pub fn run(
    prog: &Program,
    input: &Input,
    ext: &dyn Any,
    opts: &RunOptions,
) -> Result<Inference, EngineError> {
    Session::new(prog, input).finish(ext, opts)
}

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
