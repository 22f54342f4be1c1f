//! Assembles the [`Report`] from the planner's [`Plan`] and the engine's [`Inference`]: the
//! explanation API (`why`, `why_not`, `compare`) for the choice, the node beliefs for the tree,
//! the plan's result data for the grip. Nothing is computed here that a solver owns; the views
//! only project what the plan's drawing holds. One module per group of sections.

mod answer;
mod evidence;
mod firings;
mod grasp_phases;
mod grasp_tree;
mod margins;
mod plan_part;
mod projection;
mod words;

use engine::Inference;
use planner::result::{Plan, Status};

use crate::model::Report;

/// The report of an inference and, when one was made, its plan.
pub fn build(plan: Option<&Plan>, inf: &Inference) -> Report {
    let tree = grasp_tree::tree(inf);
    let runner = evidence::runner_up(inf);
    let object = plan
        .map(|p| p.object.name.clone())
        .or_else(|| inf.object.clone())
        .unwrap_or_else(|| "object".into());
    let mut notes: Vec<String> = match plan {
        Some(p) => p.notes.clone(),
        None => inf
            .notes
            .iter()
            .map(|n| n.text.clone())
            .chain(inf.warnings.iter().cloned())
            .collect(),
    };
    notes.dedup();
    Report {
        title: format!("Grasp plan: {object}"),
        file: plan.map(|p| p.file.clone()).unwrap_or_default(),
        answer: answer::answer(plan, inf, runner.as_ref()),
        ok: match plan {
            Some(p) => p.status == Status::Ok,
            None => inf.chosen.is_some(),
        },
        summary: answer::summary(plan, inf),
        exclusions: grasp_tree::exclusions(inf, &tree),
        taxonomy: tree,
        evidence: evidence::evidence(inf),
        runner_up: runner,
        ranking: grasp_tree::ranking(inf),
        plan: plan.map(plan_part::plan_part),
        notes,
    }
}
