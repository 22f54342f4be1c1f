//! Why the chosen grasp (the engine's `why`), and why not the runner-up (its `why_not` and
//! `compare`).

use engine::render::evidence_line;
use engine::{Inference, WhyNotReason};

use crate::format::num;
use crate::model::{Evidence, EvidenceRow, ReasonRow, RunnerUp};

use super::firings::{firing_row, missing_firing};
use super::words::{location, title};

pub(super) fn evidence(inf: &Inference) -> Option<Evidence> {
    let why = inf.explanation()?;
    let firing = |n: u32| why.firings.iter().find(|f| f.n == n);
    let items = why
        .evidence
        .iter()
        .map(|e| EvidenceRow {
            node: e.node.to_string(),
            cf: e.cf,
            firing: firing(e.firing).map_or_else(
                || {
                    missing_firing(
                        e.firing,
                        &e.rule,
                        &engine::Location {
                            file: "".into(),
                            line: 0,
                            col: 0,
                        },
                    )
                },
                firing_row,
            ),
        })
        .collect();
    Some(Evidence {
        node: why.node.to_string(),
        title: title(why.label.as_deref(), &why.node.node, why.number),
        belief: why.belief.value,
        positive: why.belief.positive,
        negative: why.belief.negative,
        items,
        supporting: why.supporting.iter().map(firing_row).collect(),
    })
}

pub(super) fn runner_up(inf: &Inference) -> Option<RunnerUp> {
    let chosen = inf.chosen.as_ref();
    let g = inf
        .ranked
        .iter()
        .find(|g| chosen.is_none_or(|c| c.node != g.node))?;
    let name = g.node.to_string();
    let wn = inf.why_not(&name).ok()?;
    let (verdict, for_chosen, for_runner_up) = match chosen {
        Some(c) => match inf.compare(&c.node.to_string(), &name) {
            Ok(cmp) => (
                cmp.verdict,
                cmp.a.evidence.iter().map(evidence_line).collect(),
                cmp.b.evidence.iter().map(evidence_line).collect(),
            ),
            Err(e) => (e.to_string(), Vec::new(), Vec::new()),
        },
        None => (
            inf.no_choice
                .clone()
                .unwrap_or_else(|| "nothing was chosen".into()),
            Vec::new(),
            Vec::new(),
        ),
    };
    let mut reasons = Vec::new();
    let mut unfired = Vec::new();
    for r in &wn.reasons {
        match r {
            WhyNotReason::Excluded {
                exclusion: x,
                rationale,
            } => reasons.push(ReasonRow {
                kind: "excluded".into(),
                text: format!(
                    "rule {} ruled out {} (firing #{}, {})",
                    x.rule,
                    x.node,
                    x.firing,
                    location(&x.location)
                ),
                detail: rationale.as_deref().map(str::to_string),
            }),
            WhyNotReason::NotAGrasp => reasons.push(ReasonRow {
                kind: "not a grasp".into(),
                text: "an internal node: the choice is among the grasps below it".into(),
                detail: None,
            }),
            WhyNotReason::NotRealisable { hand } => reasons.push(ReasonRow {
                kind: "not realisable".into(),
                text: format!(
                    "hand {} can neither realise nor approximate it",
                    hand.as_deref().unwrap_or("(none)")
                ),
                detail: None,
            }),
            WhyNotReason::LowerBelief {
                belief,
                chosen,
                chosen_belief,
            } => reasons.push(ReasonRow {
                kind: "lower belief".into(),
                text: format!(
                    "belief {} against {} for {chosen}",
                    num(*belief),
                    num(*chosen_belief)
                ),
                detail: None,
            }),
            WhyNotReason::LostTie { chosen, reason } => reasons.push(ReasonRow {
                kind: "lost the tie".into(),
                text: format!("lost the tie with {chosen}"),
                detail: Some(reason.clone()),
            }),
            WhyNotReason::NoChoice { reason } => reasons.push(ReasonRow {
                kind: "no choice".into(),
                text: "nothing was chosen".into(),
                detail: Some(reason.clone()),
            }),
            WhyNotReason::EvidenceAgainst {
                evidence,
                rationale,
            } => reasons.push(ReasonRow {
                kind: "evidence against".into(),
                text: evidence_line(evidence),
                detail: rationale.as_deref().map(str::to_string),
            }),
            WhyNotReason::RuleDidNotFire {
                rule,
                location: loc,
                supports,
                cf: c,
                failure,
                ..
            } => unfired.push(ReasonRow {
                kind: "rule did not fire".into(),
                text: format!(
                    "rule {rule} ({}) would suggest {supports}{}",
                    location(loc),
                    c.map(|v| format!(" cf {}", num(v))).unwrap_or_default()
                ),
                detail: Some(match failure {
                    Some(f) => format!(
                        "condition {} `{}`: {}",
                        f.condition,
                        f.text,
                        f.detail.text(&inf.display)
                    ),
                    None => "its conditions held, but it did not fire".into(),
                }),
            }),
        }
    }
    Some(RunnerUp {
        node: name,
        title: title(Some(&g.label), &g.node.node, g.number),
        belief: g.belief,
        rank: Some(g.rank),
        realisation: Some(g.realisation.to_string()),
        verdict,
        for_chosen,
        for_runner_up,
        reasons,
        unfired,
    })
}
