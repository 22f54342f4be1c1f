//! The answer in one paragraph, and the summary table at the top of the report.

use engine::{Inference, Realisation};
use planner::result::{Phase, Plan, Status, Sweep};

use crate::format::{approach_words, cf, dir, mm, newton, num, percent, point_mm};
use crate::model::{KeyValue, RunnerUp};

use super::words::{capitalise, join_and, kv, title};

/// The answer in one paragraph.
pub(super) fn answer(plan: Option<&Plan>, inf: &Inference, runner: Option<&RunnerUp>) -> String {
    let object = plan
        .map(|p| {
            let class = p
                .object
                .shape_class
                .as_deref()
                .map(|c| format!("{c}, "))
                .unwrap_or_default();
            format!("the {} ({class}{} kg)", p.object.name, num(p.object.mass))
        })
        .or_else(|| inf.object.as_ref().map(|o| format!("the {o}")))
        .unwrap_or_else(|| "the object".into());
    let hand = plan
        .map(|p| p.hand.name.clone())
        .or_else(|| inf.hand.clone())
        .unwrap_or_else(|| "the hand".into());
    let Some(c) = &inf.chosen else {
        return format!(
            "No grasp for {object} with {hand}: {}.",
            inf.no_choice
                .as_deref()
                .unwrap_or("the rules chose no grasp type")
        );
    };
    let side = if c.path.iter().any(|p| &**p == "precision") {
        " precision grasp"
    } else if c.path.iter().any(|p| &**p == "power") {
        " power grasp"
    } else {
        ""
    };
    let how = match c.realisation {
        Realisation::Realised => format!("which {hand} realises"),
        Realisation::Approximated => format!("approximated by {hand}"),
        Realisation::NotRealisable => format!("which {hand} cannot form"),
    };
    let grasp = title(Some(&c.label), &c.node.node, c.number).replace(" (#", " (Cutkosky #");
    let failed = plan.is_some_and(|p| p.status != Status::Ok);
    let mut s = if failed {
        format!("The rules chose a {grasp}{side} for {object}, {how}, but")
    } else {
        format!("Hold {object} with a {grasp}{side}, {how}.")
    };
    if let Some(p) = plan {
        match (&p.grip, p.status, &p.non_prehensile) {
            (Some(g), Status::Ok, _) => {
                let from = approach_words(&g.approach)
                    .map(|w| format!(" {w}"))
                    .unwrap_or_else(|| format!(" along v_a = {}", dir(&g.approach)));
                s.push_str(&format!(
                    " Approach{from} to the grip point g = {}, close along v_o = {} from an opening of {} to {}, and squeeze with {} per finger ({} of the {} allowed).",
                    point_mm(&g.position),
                    dir(&g.closing),
                    mm(g.pre_grasp_width),
                    mm(g.width),
                    newton(g.force),
                    percent(if g.force_limit > 0.0 { g.force / g.force_limit } else { 0.0 }),
                    newton(g.force_limit)
                ));
            }
            (_, Status::Ok, Some(n)) => {
                s.push_str(&format!(" {}.", capitalise(&n.summary)));
            }
            (_, Status::NonPrehensile, Some(n)) => {
                s.push_str(&format!(
                    " it can only be held without a grip ({}): {}.",
                    n.summary,
                    p.reason.as_deref().unwrap_or("the hand cannot execute it")
                ));
            }
            _ => {
                s.push_str(&format!(
                    " no grip was found: {}.",
                    p.reason.as_deref().unwrap_or("no candidate survived")
                ));
            }
        }
    }
    let why = inf.explanation();
    let rules: Vec<String> = why
        .iter()
        .flat_map(|w| w.evidence.iter())
        .filter(|e| e.cf > 0.0)
        .map(|e| format!("{} ({})", e.rule, cf(e.cf)))
        .collect();
    s.push_str(&format!(" The rules gave it belief {}", num(c.belief)));
    if !rules.is_empty() {
        s.push_str(&format!(" ({})", rules.join(", ")));
    }
    match runner {
        Some(r) => s.push_str(&format!(
            "; the runner-up, {}, has {}.",
            r.title,
            num(r.belief)
        )),
        None => s.push('.'),
    }
    if let Some(p) = plan
        && let Some(m) = &p.margins
    {
        let mut parts = Vec::new();
        if let Some(sf) = m.translational.as_ref().and_then(|t| t.safety_achieved) {
            parts.push(format!(
                "holds the load with safety {} against slip",
                num(sf)
            ));
        }
        parts.push(if m.force_closure {
            format!("is in force closure (epsilon {})", num(m.epsilon_l1))
        } else {
            "is not in force closure".to_string()
        });
        let clear = p.phases.iter().any(|ph| {
            matches!(
                ph,
                Phase::Approach {
                    sweep: Some(Sweep::Clear),
                    ..
                }
            )
        });
        if clear {
            parts.push("has a clear approach".into());
        }
        s.push_str(&format!(" The grip {}", join_and(&parts)));
        match p.rejected.by_reason.first() {
            Some(r) => s.push_str(&format!(
                "; {} candidate{} were rejected, most as {} ({}).",
                p.rejected.total,
                if p.rejected.total == 1 { "" } else { "s" },
                r.reason.code(),
                r.description
            )),
            None => s.push('.'),
        }
    }
    s
}

pub(super) fn summary(plan: Option<&Plan>, inf: &Inference) -> Vec<KeyValue> {
    let mut rows = Vec::new();
    if let Some(p) = plan {
        rows.push(kv(
            "object",
            format!(
                "{} ({}{}, {} kg, {} triangles)",
                p.object.name,
                p.object.primitive,
                p.object
                    .shape_class
                    .as_deref()
                    .filter(|c| *c != p.object.primitive)
                    .map(|c| format!(", {c}"))
                    .unwrap_or_default(),
                num(p.object.mass),
                p.object.triangles
            ),
        ));
        rows.push(kv(
            "hand",
            format!(
                "{} ({}, opens {} to {}, up to {}, mu {})",
                p.hand.name,
                p.hand.kind,
                mm(p.hand.min_opening),
                mm(p.hand.max_opening),
                newton(p.hand.max_force),
                num(p.hand.friction)
            ),
        ));
        rows.push(kv(
            "task",
            format!(
                "{}{}, acceleration {} m/s^2{}{}",
                p.task.name.as_deref().unwrap_or("(unnamed)"),
                p.task
                    .action
                    .as_deref()
                    .filter(|a| Some(*a) != p.task.name.as_deref())
                    .map(|a| format!(" ({a})"))
                    .unwrap_or_default(),
                num(p.task.acceleration),
                if p.task.disturbance > 0.0 {
                    format!(", disturbance {}", newton(p.task.disturbance))
                } else {
                    String::new()
                },
                if p.task.lift {
                    ", lifted"
                } else {
                    ", not lifted"
                }
            ),
        ));
    } else {
        if let Some(o) = &inf.object {
            rows.push(kv("object", o.clone()));
        }
        if let Some(h) = &inf.hand {
            rows.push(kv("hand", h.clone()));
        }
    }
    match &inf.chosen {
        Some(c) => {
            rows.push(kv(
                "grasp type",
                format!(
                    "{} {}, belief {}, probability {}, {}",
                    c.node,
                    title(Some(&c.label), &c.node.node, c.number),
                    num(c.belief),
                    engine::render::probability_text(c.probability),
                    c.realisation
                ),
            ));
            rows.push(kv(
                "path",
                c.path.iter().map(|p| &**p).collect::<Vec<_>>().join(" > "),
            ));
            // The same grasp in the other taxonomy (Cutkosky's for a Feix answer and back).
            rows.push(kv(
                "same as",
                if c.mapped.is_empty() {
                    "none in the other taxonomies".to_string()
                } else {
                    engine::render::mapped_text(&c.mapped)
                },
            ));
        }
        None => rows.push(kv(
            "grasp type",
            format!(
                "none: {}",
                inf.no_choice.as_deref().unwrap_or("the rules chose none")
            ),
        )),
    }
    if let Some(p) = plan {
        rows.push(kv(
            "status",
            match p.status {
                Status::Ok => "ok".to_string(),
                Status::NoGrasp => format!(
                    "no grasp: {}",
                    p.reason.as_deref().unwrap_or("no grip was found")
                ),
                Status::NonPrehensile => format!(
                    "non-prehensile, no grip: {}",
                    p.reason
                        .as_deref()
                        .unwrap_or("the hand cannot execute the hold")
                ),
            },
        ));
        if let Some(g) = &p.grip {
            rows.push(kv(
                "grip",
                format!(
                    "g {}, opening {}, {} per finger",
                    point_mm(&g.position),
                    mm(g.width),
                    newton(g.force)
                ),
            ));
        }
        if let Some(s) = &p.score {
            rows.push(kv("score", num(s.total)));
        }
    }
    rows
}
