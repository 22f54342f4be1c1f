//! The taxonomy as the report draws it: each node's state and belief, the branches the rules
//! excluded, and the ranked grasps.

use std::collections::BTreeMap;

use engine::{Inference, NodeBelief, Realisation};

use crate::format::cf;
use crate::model::{ExcludedBranch, NodeState, RankRow, Tree, TreeNode};

use super::firings::{firing_row, missing_firing};
use super::words::{location, title};

pub(super) fn tree(inf: &Inference) -> Tree {
    let index: BTreeMap<&str, usize> = inf
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (&*n.node.node, i))
        .collect();
    let chosen = inf.chosen.as_ref();
    let on_path = |n: &NodeBelief| chosen.is_some_and(|c| c.path.contains(&n.node.node));
    let ranked: BTreeMap<&str, &engine::RankedGrasp> =
        inf.ranked.iter().map(|g| (&*g.node.node, g)).collect();
    let mut nodes: Vec<TreeNode> = inf
        .nodes
        .iter()
        .map(|n| {
            let g = ranked.get(&*n.node.node);
            let state = if chosen.is_some_and(|c| c.node == n.node) {
                NodeState::Chosen
            } else if on_path(n) {
                NodeState::OnPath
            } else if n.excluded_by.is_some() {
                NodeState::Excluded
            } else if g.is_some_and(|g| g.realisation == Realisation::NotRealisable) {
                NodeState::NotRealisable
            } else {
                NodeState::Open
            };
            TreeNode {
                name: n.node.node.to_string(),
                label: n.label.as_deref().unwrap_or(&n.node.node).to_string(),
                number: n.number,
                parent: n.parent.as_deref().and_then(|p| index.get(p).copied()),
                children: Vec::new(),
                depth: n.depth,
                is_grasp: n.is_grasp,
                belief: n.belief.value,
                positive: n.belief.positive,
                negative: n.belief.negative,
                evidence: n
                    .evidence
                    .iter()
                    .map(|e| format!("{} {}", cf(e.cf), e.rule))
                    .collect(),
                state,
                excluded_by: n.excluded_by.as_ref().map(|x| {
                    let rationale = inf
                        .trace
                        .rule(&x.rule)
                        .and_then(|r| r.info.rationale.as_deref())
                        .map(|r| format!(": {r}"))
                        .unwrap_or_default();
                    format!(
                        "excluded by rule {} (rule_out {}, {}){rationale}",
                        x.rule,
                        x.node,
                        location(&x.location)
                    )
                }),
                excluding_rule: n.excluded_by.as_ref().map(|x| x.rule.to_string()),
                rank: g.map(|g| g.rank),
                realisation: g.map(|g| g.realisation.to_string()),
            }
        })
        .collect();
    for i in 0..nodes.len() {
        if let Some(p) = nodes.get(i).and_then(|n| n.parent)
            && let Some(parent) = nodes.get_mut(p)
        {
            parent.children.push(i);
        }
    }
    // An internal node none of whose grasps the hand can form is greyed like them.
    for i in (0..nodes.len()).rev() {
        let Some(n) = nodes.get(i) else { continue };
        if n.is_grasp || n.children.is_empty() || n.state != NodeState::Open {
            continue;
        }
        let all_out = n.children.iter().all(|c| {
            nodes
                .get(*c)
                .is_some_and(|c| matches!(c.state, NodeState::NotRealisable | NodeState::Excluded))
        });
        if all_out && let Some(n) = nodes.get_mut(i) {
            n.state = NodeState::NotRealisable;
        }
    }
    let chosen = chosen.and_then(|c| index.get(&*c.node.node).copied());
    Tree {
        name: inf.taxonomy.to_string(),
        nodes,
        chosen,
    }
}

pub(super) fn exclusions(inf: &Inference, tree: &Tree) -> Vec<ExcludedBranch> {
    let mut out = Vec::new();
    for (i, n) in inf.nodes.iter().enumerate() {
        for x in &n.exclusions {
            let firing = inf.trace.firing(x.firing).map_or_else(
                || missing_firing(x.firing, &x.rule, &x.location),
                firing_row,
            );
            let mut grasps = Vec::new();
            let mut stack = vec![i];
            while let Some(k) = stack.pop() {
                let Some(t) = tree.nodes.get(k) else { continue };
                if t.is_grasp {
                    grasps.push(title(Some(&t.label), &t.name, t.number));
                }
                stack.extend(t.children.iter().rev());
            }
            out.push(ExcludedBranch {
                node: n.node.to_string(),
                title: title(n.label.as_deref(), &n.node.node, n.number),
                firing,
                grasps,
            });
        }
    }
    out.sort_by_key(|b| b.firing.n);
    out
}

pub(super) fn ranking(inf: &Inference) -> Vec<RankRow> {
    inf.ranked
        .iter()
        .map(|g| {
            let chosen = inf.chosen.as_ref().is_some_and(|c| c.node == g.node);
            let status = if chosen {
                "chosen".to_string()
            } else if g.excluded {
                inf.node(&g.node.to_string())
                    .and_then(|n| n.excluded_by.as_ref())
                    .map_or_else(
                        || "excluded".to_string(),
                        |x| format!("excluded by rule {}", x.rule),
                    )
            } else if g.realisation == Realisation::NotRealisable {
                "the hand cannot form it".to_string()
            } else {
                "eligible".to_string()
            };
            RankRow {
                rank: g.rank,
                node: g.node.to_string(),
                title: title(Some(&g.label), &g.node.node, g.number),
                belief: g.belief,
                realisation: g.realisation.to_string(),
                status,
            }
        })
        .collect()
}
