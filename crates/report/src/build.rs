//! Assembles the [`Report`] from the planner's [`Plan`] and the engine's [`Inference`]: the
//! explanation API (`why`, `why_not`, `compare`) for the choice, the node beliefs for the tree,
//! the plan's result data for the grip. Nothing is computed here that a solver owns; the views
//! only project what the plan's drawing holds.

use std::collections::BTreeMap;

use engine::{CallRecord, Effect, Firing, Inference, NodeBelief, Realisation, WhyNotReason};
use planner::result::{FingerState, Margins, PadPressure, Phase, Plan, Status, Sweep};

use super::format::{approach_words, cf, deg, dir, mm, mm2, newton, num, percent, point_mm};
use super::model::{
    AlternativeRow, AngleSample, CallRow, ContactRow, Evidence, EvidenceRow, ExcludedBranch,
    FactRow, FiringRow, ForceAngle, KeyValue, MarginRow, NodeState, PhaseRow, PlanPart, RankRow,
    ReasonRow, RejectionRow, Rejections, Report, RunnerUp, ScorePart, ScoreRow, Tree, TreeNode,
};
use super::views;

fn kv(key: &str, value: impl Into<String>) -> KeyValue {
    KeyValue {
        key: key.to_string(),
        value: value.into(),
    }
}

/// `Thumb-4 Finger (#6)`, or the node's name when it has no label.
fn title(label: Option<&str>, name: &str, number: Option<u32>) -> String {
    let l = label.unwrap_or(name);
    match number {
        Some(n) => format!("{l} (#{n})"),
        None => l.to_string(),
    }
}

fn location(l: &engine::Location) -> String {
    format!("{}:{}", l.file, l.line)
}

fn effect_text(e: &Effect) -> String {
    match e {
        Effect::Derived {
            fact,
            value,
            changed,
            shown,
            ..
        } => format!(
            "derive {fact} = {}{}",
            shown.text(value),
            if *changed { "" } else { " (unchanged)" }
        ),
        Effect::Set {
            param,
            value,
            changed,
            shown,
            ..
        } => format!(
            "set {param} = {}{}",
            shown.text(value),
            if *changed { "" } else { " (unchanged)" }
        ),
        Effect::Suggested { node, cf: v } => format!("suggest {node} cf {}", num(*v)),
        Effect::RuledOut { node } => format!("rule_out {node}"),
        Effect::Noted { text } => format!("note \"{text}\""),
        Effect::Skipped { action, reason } => format!("skipped {action}: {reason}"),
    }
}

fn call_row(c: &CallRecord) -> CallRow {
    let args: Vec<String> = c.args.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    CallRow {
        call: format!("{}({})", c.builtin, args.join(", ")),
        result: match (&c.result, &c.error) {
            (Some(v), _) => v.to_string(),
            (None, Some(e)) => format!("no result: {e}"),
            (None, None) => "no result".to_string(),
        },
    }
}

fn firing_row(f: &Firing) -> FiringRow {
    FiringRow {
        n: f.n,
        rule: f.rule.to_string(),
        rationale: f.rationale.as_deref().map(str::to_string),
        location: location(&f.location),
        matched: f
            .matched
            .iter()
            .map(|m| FactRow {
                fact: m.fact(),
                value: m.text(),
                source: m
                    .provenance
                    .as_ref()
                    .map_or_else(|| "not known".to_string(), |p| p.to_string()),
            })
            .collect(),
        calls: f.calls.iter().map(call_row).collect(),
        effects: f.effects.iter().map(effect_text).collect(),
    }
}

/// A firing the trace does not hold (it always should): the rule's name only.
fn missing_firing(n: u32, rule: &str, loc: &engine::Location) -> FiringRow {
    FiringRow {
        n,
        rule: rule.to_string(),
        rationale: None,
        location: location(loc),
        matched: Vec::new(),
        calls: Vec::new(),
        effects: Vec::new(),
    }
}

fn tree(inf: &Inference) -> Tree {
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

fn evidence(inf: &Inference) -> Option<Evidence> {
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

fn evidence_line(e: &engine::EvidenceItem) -> String {
    format!(
        "{} on {} from rule {} (firing #{})",
        cf(e.cf),
        e.node,
        e.rule,
        e.firing
    )
}

fn runner_up(inf: &Inference) -> Option<RunnerUp> {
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

fn exclusions(inf: &Inference, tree: &Tree) -> Vec<ExcludedBranch> {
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

fn ranking(inf: &Inference) -> Vec<RankRow> {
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

fn margin_rows(m: &Margins, min_epsilon: Option<f64>) -> Vec<MarginRow> {
    let mut rows = Vec::new();
    if let Some(t) = &m.translational {
        let c = &t.check;
        rows.push(MarginRow {
            name: "Translational slip".into(),
            value: match t.safety_achieved {
                Some(s) => format!(
                    "safety {} (needs {} per finger)",
                    num(s),
                    newton(c.per_jaw)
                ),
                None => "no load".into(),
            },
            requirement: "safety >= 1".into(),
            ok: t.safety_achieved.map(|s| s >= 1.0 - 1e-9),
            detail: format!(
                "F >= m (g + a) S / (n mu) = {} kg x ({} + {}) m/s^2 x {} / ({} x {}) = {} per finger",
                num(c.load.mass),
                num(units::GRAVITY),
                num(c.load.acceleration),
                num(c.load.safety),
                c.faces,
                num(c.mu),
                newton(c.per_jaw)
            ),
        });
    }
    if let Some(r) = &m.rotational {
        let c = &r.check;
        rows.push(MarginRow {
            name: "Rotational slip".into(),
            value: match r.safety_achieved {
                Some(s) => format!("safety {} (needs {} per finger)", num(s), newton(c.per_jaw)),
                None => "no torque about the grip axis".into(),
            },
            requirement: "safety >= 1".into(),
            ok: r.safety_achieved.map(|s| s >= 1.0 - 1e-9),
            detail: format!(
                "torque m (g + a) d S = {} N m with lever arm d = {}, against the pads' torsion (pad radius {}, {} pressure)",
                num(c.torque),
                mm(c.eccentricity),
                mm(c.pad_radius),
                match c.pressure {
                    PadPressure::Uniform => "uniform",
                    PadPressure::Hertz => "Hertz",
                }
            ),
        });
    }
    if let Some(t) = &m.twist {
        rows.push(MarginRow {
            name: "Twisting".into(),
            value: format!("opens {} before it twists out", mm(t.extra_separation)),
            requirement: "more than 0 (larger is better)".into(),
            ok: Some(t.extra_separation > 0.0),
            detail: format!(
                "sqrt(w^2 + L^2) - w with jaw separation w = {} and patch extent L = {}; widest at {}",
                mm(t.jaw_separation),
                mm(t.patch_extent),
                deg(t.critical_angle)
            ),
        });
    }
    rows.push(MarginRow {
        name: "Force closure".into(),
        value: format!(
            "{} (wrench rank {})",
            if m.force_closure { "yes" } else { "no" },
            m.rank
        ),
        requirement: "the contact wrenches surround the origin (rank 6)".into(),
        ok: Some(m.force_closure),
        detail: "soft-finger contacts, linearised friction cones".into(),
    });
    rows.push(MarginRow {
        name: "Grasp quality (Ferrari-Canny)".into(),
        value: format!(
            "epsilon {} (sum of forces bounded), {} (each force bounded)",
            num(m.epsilon_l1),
            num(m.epsilon_linf)
        ),
        requirement: match min_epsilon {
            Some(e) => format!("epsilon >= {}", num(e)),
            None => "more than 0".into(),
        },
        ok: Some(m.epsilon_l1 >= min_epsilon.unwrap_or(0.0) && m.epsilon_l1 > 0.0),
        detail: "the largest disturbance wrench the grip resists in every direction, per unit of grip force".into(),
    });
    if let Some(g) = &m.graspability {
        rows.push(MarginRow {
            name: "Graspability".into(),
            value: format!("faces at psi {} (margin {})", deg(g.psi), deg(g.margin)),
            requirement: format!("psi <= 2 atan mu = {}", deg(g.max_vertex_angle)),
            ok: Some(g.graspable),
            detail: format!(
                "mu = {}, friction angle {}",
                num(g.mu),
                deg(g.friction_angle)
            ),
        });
    }
    if let Some(c) = m.cone_margin {
        rows.push(MarginRow {
            name: "Inside the friction cones".into(),
            value: format!("by {}", deg(c)),
            requirement: "at least 0 (Nguyen: the squeeze line inside both cones)".into(),
            ok: Some(c >= -1e-9),
            detail: "the friction angle less the larger angle between the squeeze line and a contact normal".into(),
        });
    }
    rows.push(MarginRow {
        name: "Force reserve".into(),
        value: format!(
            "{} ({} of the limit used)",
            newton(m.force_reserve),
            percent(m.force_utilisation)
        ),
        requirement: "used <= 100%".into(),
        ok: Some(m.force_utilisation <= 1.0 + 1e-9),
        detail: "how much harder the hand could squeeze".into(),
    });
    rows.push(MarginRow {
        name: "Centre of mass".into(),
        value: format!(
            "{} from g; lever arm {}",
            mm(m.com_distance),
            mm(m.eccentricity)
        ),
        requirement: "smaller is better".into(),
        ok: None,
        detail: "the lever arm is the distance from the vertical through the centre of mass to the grip axis".into(),
    });
    rows.push(MarginRow {
        name: "Contact area".into(),
        value: mm2(m.contact_area),
        requirement: "larger is better".into(),
        ok: None,
        detail: "the smallest contact patch".into(),
    });
    if let Some(st) = &m.stability {
        stability_rows(st, &mut rows);
    }
    rows
}

/// Fearing's three conditions by name, the hull volume, the robust figure and the two force
/// distributions side by side.
fn stability_rows(st: &planner::result::Stability, rows: &mut Vec<MarginRow>) {
    match &st.equilibrium {
        Some(e) => rows.push(MarginRow {
            name: "Fearing 1: equilibrium".into(),
            value: format!(
                "net force {}, net moment {} N m",
                newton(e.net_force),
                num(e.net_moment)
            ),
            requirement: "zero (below a millionth of the load)".into(),
            ok: Some(e.holds),
            detail: format!(
                "the commanded forces (Kumar & Waldron at the commanded squeeze) against the load of {}",
                newton(e.load)
            ),
        }),
        None => rows.push(MarginRow {
            name: "Fearing 1: equilibrium".into(),
            value: "no commanded forces".into(),
            requirement: "zero (below a millionth of the load)".into(),
            ok: Some(false),
            detail: st
                .commanded
                .message
                .clone()
                .unwrap_or_else(|| "the squeeze cannot be commanded".into()),
        }),
    }
    if let Some(c) = &st.friction_cones {
        rows.push(MarginRow {
            name: "Fearing 2: friction cones".into(),
            value: format!(
                "worst contact {} uses {} of its limit ({} inside the cone's edge)",
                c.worst_contact + 1,
                percent(c.utilisation),
                deg(c.angle_to_edge)
            ),
            requirement: "every force inside its cone (used <= 100%)".into(),
            ok: Some(c.holds),
            detail: format!(
                "margin 1 - |f_t| / (mu f_n) = {} (soft contacts: the elliptic limit with torsion)",
                num(c.margin)
            ),
        });
    }
    let f = &st.force_closure;
    rows.push(MarginRow {
        name: "Fearing 3: force closure and reserve".into(),
        value: format!(
            "{}, epsilon {}; reserve {}",
            if f.force_closure { "yes" } else { "no" },
            num(f.epsilon_l1),
            f.reserve
                .map(|r| format!("{} times the need", num(r)))
                .unwrap_or_else(|| "none".into())
        ),
        requirement: "force closure, and the hand can squeeze harder than needed".into(),
        ok: Some(f.holds),
        detail: format!(
            "needs {} per finger (the optimal distribution), commanded {}, the hand allows {}",
            newton(f.needed),
            newton(f.commanded),
            newton(f.limit)
        ),
    });
    rows.push(MarginRow {
        name: "Wrench hull volume".into(),
        value: st
            .volume_l1
            .map(num)
            .unwrap_or_else(|| "not computed".into()),
        requirement: "larger is better".into(),
        ok: None,
        detail: "volume of the L1 grasp wrench space (GraspIt!'s second metric), in the conventions of epsilon".into(),
    });
    if let Some(r) = &st.robust {
        rows.push(MarginRow {
            name: "Robust force closure".into(),
            value: format!(
                "P = {} ({} of {} trials; 95% {} to {})",
                num(r.probability),
                r.force_closure,
                r.samples,
                num(r.interval[0]),
                num(r.interval[1])
            ),
            requirement: "larger is better".into(),
            ok: None,
            detail: format!(
                "contacts off by {} per axis, normals tilted {} per axis, mu +-{} ({}), seed {}",
                mm(r.position_sigma),
                deg(r.orientation_sigma),
                percent(r.friction_spread),
                r.friction_noise,
                r.seed
            ),
        });
    }
    let d = &st.distributions;
    // Plain copies (contact, normal force): the report names no solver type.
    let optimal: Vec<(usize, f64)> = d
        .optimal
        .forces
        .iter()
        .map(|f| (f.index, f.normal))
        .collect();
    let fast: Vec<(usize, f64)> = d.fast.forces.iter().map(|f| (f.index, f.normal)).collect();
    let forces = |each: &[(usize, f64)], total: f64, message: Option<&String>| {
        if each.is_empty() {
            return message.cloned().unwrap_or_else(|| "not solved".into());
        }
        let each: Vec<String> = each
            .iter()
            .map(|(i, f)| format!("{} {}", i + 1, newton(*f)))
            .collect();
        format!("{} in all ({})", newton(total), each.join(", "))
    };
    rows.push(MarginRow {
        name: "Force distribution".into(),
        value: format!(
            "optimal {}; Kumar & Waldron {}",
            newton(d.optimal.total_normal),
            newton(d.fast.total_normal)
        ),
        requirement: match d.relative_gap {
            Some(g) if g.abs() < 1e-6 => "the same, to the solver's tolerance".into(),
            Some(g) => format!("the fast method needs {} more", percent(g)),
            None => "both methods solved".into(),
        },
        ok: None,
        detail: format!(
            "normal forces at the least squeeze: SOCP {}; Kumar & Waldron {}",
            forces(&optimal, d.optimal.total_normal, d.optimal.message.as_ref()),
            forces(&fast, d.fast.total_normal, d.fast.message.as_ref())
        ),
    });
}

fn sweep_words(s: &Sweep) -> String {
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

fn phases(plan: &Plan) -> Vec<PhaseRow> {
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

fn force_angle(plan: &Plan) -> Option<ForceAngle> {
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

fn third_finger_words(t: &planner::result::ThirdFingerAdvice) -> String {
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

fn rejections(plan: &Plan) -> Rejections {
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

fn plan_part(plan: &Plan) -> PlanPart {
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
        views: views::of(plan),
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

/// The answer in one paragraph.
fn answer(plan: Option<&Plan>, inf: &Inference, runner: Option<&RunnerUp>) -> String {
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

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

fn join_and(parts: &[String]) -> String {
    match parts {
        [] => String::new(),
        [a] => a.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

fn summary(plan: Option<&Plan>, inf: &Inference) -> Vec<KeyValue> {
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

/// The report of an inference and, when one was made, its plan.
pub fn build(plan: Option<&Plan>, inf: &Inference) -> Report {
    let tree = tree(inf);
    let runner = runner_up(inf);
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
        answer: answer(plan, inf, runner.as_ref()),
        ok: match plan {
            Some(p) => p.status == Status::Ok,
            None => inf.chosen.is_some(),
        },
        summary: summary(plan, inf),
        exclusions: exclusions(inf, &tree),
        taxonomy: tree,
        evidence: evidence(inf),
        runner_up: runner,
        ranking: ranking(inf),
        plan: plan.map(plan_part),
        notes,
    }
}
