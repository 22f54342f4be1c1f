//! The plan's part of the report: the grip and its contacts, the views, margins, score,
//! phases, rejections and alternatives.

use planner::result::{Plan, Status};

use crate::format::{approach_words, deg, dir, mm, mm2, newton, num, percent, point_mm};
use crate::model::{
    AlternativeRow, ContactRow, PlanPart, RejectionRow, Rejections, ScorePart, ScoreRow,
};

use super::grasp_phases::{force_angle, phases};
use super::margins::margin_rows;
use super::projection;
use super::words::kv;

pub(super) fn third_finger_words(t: &planner::result::ThirdFingerAdvice) -> String {
    let b = &t.best;
    let push = match b.magnitude_max {
        Some(m) => format!("{} to {} times", num(b.magnitude_min), num(m)),
        None => format!("at least {} times", num(b.magnitude_min)),
    };
    format!(
        "A third finger would hold it (the seed's figures 8-9). Facets {} and {} meet at psi = {}, which two fingers hold only with mu >= {}. With the fingers at {} and {}, a third finger at {} pushing between {} and {} from its normal {}, with {} the squeeze, keeps every force inside its friction cone ({} of {} points of the cross-section work).",
        t.facets[0],
        t.facets[1],
        deg(t.psi),
        num(t.needed_mu),
        point_mm(&t.contacts[0]),
        point_mm(&t.contacts[1]),
        point_mm(&b.point),
        deg(b.direction_from_normal[0]),
        deg(b.direction_from_normal[1]),
        dir(&b.normal),
        push,
        t.feasible,
        t.candidates
    )
}

pub(super) fn rejections(plan: &Plan) -> Rejections {
    let c = &plan.candidates;
    Rejections {
        third_finger: plan.third_finger.as_ref().map(third_finger_words),
        total: plan.rejected.total,
        rows: plan
            .rejected
            .by_reason
            .iter()
            .map(|r| RejectionRow {
                reason: r.reason.code().to_string(),
                description: r.description.to_string(),
                count: r.count,
                example: match r.example.candidate {
                    Some(n) => format!("candidate {n}: {}", r.example.detail),
                    None => r.example.detail.clone(),
                },
            })
            .collect(),
        funnel: vec![
            kv("planar facets", c.facets.to_string()),
            kv("facing facet pairs", c.facing_facet_pairs.to_string()),
            kv("face pairs", c.face_pairs.to_string()),
            kv("antipodal pairs", c.antipodal_pairs.to_string()),
            kv("contact triples", c.triples.to_string()),
            kv("grips (pairs x approaches)", c.grips.to_string()),
            kv("feasible", c.feasible.to_string()),
            kv("swept", c.swept.to_string()),
            kv("clear", c.clear.to_string()),
            kv("never examined", c.unexamined.to_string()),
        ],
    }
}

pub(super) fn plan_part(plan: &Plan) -> PlanPart {
    let mut grip = Vec::new();
    let mut contacts = Vec::new();
    if let Some(g) = &plan.grip {
        grip.push(kv(
            "grip point g",
            format!(
                "{} (world), {} from the centre of mass",
                point_mm(&g.position),
                mm(g.com_distance)
            ),
        ));
        grip.push(kv(
            "approach v_a",
            format!(
                "{}{}",
                dir(&g.approach),
                approach_words(&g.approach)
                    .map(|w| format!(": {w}"))
                    .unwrap_or_default()
            ),
        ));
        grip.push(kv("closing v_o", dir(&g.closing)));
        grip.push(kv(
            "opening",
            format!(
                "{} at contact, {} during the approach",
                mm(g.width),
                mm(g.pre_grasp_width)
            ),
        ));
        grip.push(kv(
            "squeeze",
            format!(
                "{} per finger (limit {}, {})",
                newton(g.force),
                newton(g.force_limit),
                percent(if g.force_limit > 0.0 {
                    g.force / g.force_limit
                } else {
                    0.0
                })
            ),
        ));
        grip.push(kv(
            "found as",
            format!(
                "{} (candidate {})",
                planner::two_finger::source_name(g.source),
                g.candidate
            ),
        ));
        grip.push(kv(
            "orientation (x y z w)",
            format!(
                "({}, {}, {}, {})",
                num(g.orientation[0]),
                num(g.orientation[1]),
                num(g.orientation[2]),
                num(g.orientation[3])
            ),
        ));
        contacts = g
            .contacts
            .iter()
            .map(|c| ContactRow {
                finger: c.finger.clone(),
                point: point_mm(&c.point),
                normal: dir(&c.normal),
                area: mm2(c.area),
            })
            .collect();
    }
    PlanPart {
        ok: plan.status == Status::Ok,
        reason: plan.reason.clone(),
        grip,
        contacts,
        views: projection::views(plan),
        force_angle: force_angle(plan),
        margins: plan
            .margins
            .as_ref()
            .map(|m| margin_rows(m, plan.settings.min_epsilon))
            .unwrap_or_default(),
        score: plan.score.as_ref().map(|s| ScorePart {
            total: s.total,
            terms: s
                .terms
                .iter()
                .map(|t| ScoreRow {
                    name: t.name.replace('_', " "),
                    weight: t.weight,
                    value: t.value,
                    contribution: t.contribution,
                    raw: match t.unit {
                        "" => num(t.raw),
                        "m" => mm(t.raw),
                        "m^2" => mm2(t.raw),
                        "rad" => deg(t.raw),
                        u => format!("{} {u}", num(t.raw)),
                    },
                })
                .collect(),
        }),
        phases: phases(plan),
        rejections: rejections(plan),
        alternatives: plan
            .alternatives
            .iter()
            .map(|a| AlternativeRow {
                rank: a.rank,
                score: a.score.total,
                grip_point: point_mm(&a.grip.position),
                approach: dir(&a.grip.approach),
                closing: dir(&a.grip.closing),
                width: mm(a.grip.width),
                force: newton(a.grip.force),
            })
            .collect(),
        non_prehensile: plan.non_prehensile.as_ref().map(|n| n.summary.clone()),
    }
}
