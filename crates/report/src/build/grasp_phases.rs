//! The four grasp phases as rows, and the force-angle diagram's data from the initial grab.

use planner::result::{FingerState, Phase, Plan, Sweep};

use crate::format::{approach_words, deg, dir, mm, newton, num, point_mm};
use crate::model::{AngleSample, ForceAngle, PhaseRow};

pub(super) fn sweep_words(s: &Sweep) -> String {
    match s {
        Sweep::Clear => "the approach is clear".into(),
        Sweep::Hit {
            target,
            part,
            distance,
        } => format!(
            "the {:?} meets {} after {}",
            part,
            target.words(),
            mm(*distance)
        )
        .to_lowercase(),
    }
}

pub(super) fn phases(plan: &Plan) -> Vec<PhaseRow> {
    plan.phases
        .iter()
        .map(|p| match p {
            Phase::Approach {
                summary,
                pre_grasp_position,
                direction,
                standoff,
                opening,
                sweep,
            } => {
                let mut details = vec![
                    format!("pre-grasp position of g {}", point_mm(pre_grasp_position)),
                    format!(
                        "direction {}{}",
                        dir(direction),
                        approach_words(direction)
                            .map(|w| format!(" ({w})"))
                            .unwrap_or_default()
                    ),
                    format!("travel {}, open to {}", mm(*standoff), mm(*opening)),
                ];
                if let Some(s) = sweep {
                    details.push(sweep_words(s));
                }
                PhaseRow {
                    name: "Approach".into(),
                    summary: summary.clone(),
                    details,
                }
            }
            Phase::InitialTouch {
                summary,
                first,
                travel,
                pad_tilt,
            } => {
                let mut details = Vec::new();
                if !first.is_empty() {
                    details.push(format!("first to touch: finger {}", first.join(", ")));
                }
                if !travel.is_empty() {
                    details.push(format!(
                        "finger travel {}",
                        travel.iter().map(|t| mm(*t)).collect::<Vec<_>>().join(", ")
                    ));
                }
                if !pad_tilt.is_empty() {
                    details.push(format!(
                        "pad tilt against the face {}",
                        pad_tilt.iter().map(|t| deg(*t)).collect::<Vec<_>>().join(", ")
                    ));
                }
                PhaseRow {
                    name: "Initial touch".into(),
                    summary: summary.clone(),
                    details,
                }
            }
            Phase::InitialGrab {
                summary,
                alpha,
                friction_angle,
                normal_couple,
                settles_at,
                ..
            } => {
                let mut details = Vec::new();
                if let Some([a1, a2]) = alpha {
                    details.push(format!(
                        "force angles alpha1 {}, alpha2 {} against the friction angle {}",
                        deg(*a1),
                        deg(*a2),
                        deg(*friction_angle)
                    ));
                }
                if let Some(c) = normal_couple {
                    details.push(format!(
                        "normal forces alone: net ({}, {}) N, moment {} N m",
                        num(c.net_force[0]),
                        num(c.net_force[1]),
                        num(c.moment)
                    ));
                }
                if let Some(b) = settles_at {
                    details.push(format!("the part settles after turning {}", deg(*b)));
                }
                PhaseRow {
                    name: "Initial grab".into(),
                    summary: summary.clone(),
                    details,
                }
            }
            Phase::StableGrasp {
                summary,
                force,
                total_force,
                force_limit,
                check,
            } => {
                let mut details = vec![format!(
                    "{} per finger, {} in all, limit {}",
                    newton(*force),
                    newton(*total_force),
                    newton(*force_limit)
                )];
                if let Some(c) = check {
                    details.push(format!(
                        "exact friction cones ({}): holding {} needs at most {} per finger, {} in all",
                        c.status,
                        newton(c.load),
                        newton(c.max_normal),
                        newton(c.total_normal)
                    ));
                }
                PhaseRow {
                    name: "Stable grasp".into(),
                    summary: summary.clone(),
                    details,
                }
            }
        })
        .collect()
}

pub(super) fn force_angle(plan: &Plan) -> Option<ForceAngle> {
    plan.phases.iter().find_map(|p| match p {
        Phase::InitialGrab {
            summary,
            alpha,
            curve: Some(c),
            motion,
            settles_at,
            ..
        } => {
            let at0 = alpha.unwrap_or([c.psi / 2.0 + c.offset, -c.psi / 2.0 + c.offset]);
            Some(ForceAngle {
                psi: c.psi,
                mu: c.mu,
                phi: c.friction_angle,
                offset: c.offset,
                window: c.stable_window,
                samples: c
                    .samples
                    .iter()
                    .map(|s| AngleSample {
                        beta: s.beta,
                        alpha1: s.alpha1,
                        alpha2: s.alpha2,
                        stick1: s.finger1 == FingerState::Stick,
                        stick2: s.finger2 == FingerState::Stick,
                    })
                    .collect(),
                alpha: at0,
                motion: motion.name().into(),
                settles_at: *settles_at,
                summary: summary.clone(),
            })
        }
        _ => None,
    })
}
