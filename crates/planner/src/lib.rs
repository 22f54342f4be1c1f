//! Grasp realisation: from the chosen grasp type to a concrete grip, proved stable and ranked.
//!
//! [`plan`] takes a resolved [`Problem`] and the engine's [`Inference`] and returns a [`Plan`]:
//! plain serialisable data (the JSON schema is docs/PLAN_JSON.md), rendered as text by
//! [`text::render`]. [`plan_file`] loads, infers and plans in one call.
//!
//! Stages, one file each:
//! - [`settings`]: the hand's dimensions, the load, the planner.* parameters (with defaults);
//! - [`realise`]: the grasp family and how this hand forms it (two pads, three contacts, or a
//!   non-prehensile hold);
//! - [`candidates`]: face pairs and antipodal pairs (step 1.1), approach directions (1.2), grip
//!   points (1.3);
//! - [`collision`]: interference at the grip pose (1.3) and the approach sweep (3);
//! - [`filters`]: the rejection reasons and their tally;
//! - [`evaluate`]: slip, twist, force closure and epsilon with soft fingers (2);
//! - [`rank`]: the weighted score, term by term (2);
//! - [`two_finger`] and [`triples`]: the searches;
//! - [`phases`]: the four grasp phases (Fearing 1986, as Bhola Thapa's "Automatic Grasping
//!   Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object" lists them)
//!   for the chosen grip;
//! - [`result`]: the plan's types and JSON; [`text`]: the text for people.

#![warn(missing_docs)]

pub mod candidates;
pub mod collision;
pub mod drawing;
mod error;
pub mod evaluate;
pub mod filters;
pub mod phases;
pub mod rank;
pub mod realise;
pub mod result;
pub mod settings;
pub mod text;
pub mod third_finger;
pub mod triples;
pub mod two_finger;

use std::path::Path;

use nalgebra::Point3;

use engine::{Inference, RunOptions};
use kb::KnowledgeBase;
use problem::{LoadOptions, Problem, load_file};
use units::GRAVITY;

pub use error::{PlanError, PlanFileError};
pub use filters::{Reason, Tally};
pub use result::{Plan, SCHEMA, Status};

use collision::Placement;
use evaluate::Context;
use realise::Kind;
use result::{
    CandidateCounts, GraspType, GripperTranslation, HandSummary, MoveitGrasp, NonPrehensile,
    ObjectSummary, Phase, Pose, Posture, RealisationInfo, Settings, TaskSummary,
};
use settings::{HandModel, LoadModel, PlannerParams};

/// Loads `path`, runs inference and plans.
pub fn plan_file(
    path: &Path,
    kb: &KnowledgeBase,
    opts: &LoadOptions,
) -> Result<Plan, PlanFileError> {
    let loaded = load_file(path, kb, &builtins::registry(), opts)
        .map_err(|f| PlanFileError::Load(Box::new(f)))?;
    let inf = loaded.problem.infer(kb, &RunOptions::default())?;
    Ok(plan(&loaded.problem, &inf)?)
}

/// What a plan computes beyond the grip itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanOptions {
    /// The drawing reports and the JSON carry (the object's silhouettes in three views): the
    /// union of every projected triangle, the costliest step on a large mesh, and not needed
    /// for the text answer.
    pub drawing: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions { drawing: true }
    }
}

/// Plans a grip for a problem whose inference has run, with its drawing.
pub fn plan(problem: &Problem, inf: &Inference) -> Result<Plan, PlanError> {
    plan_with(problem, inf, &PlanOptions::default())
}

/// Plans a grip for a problem whose inference has run; `opts` says what else to compute.
pub fn plan_with(
    problem: &Problem,
    inf: &Inference,
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    let mut notes: Vec<String> = inf.notes.iter().map(|n| n.text.clone()).collect();
    notes.extend(inf.warnings.iter().cloned());
    let hand = settings::hand_model(inf, problem, &mut notes)?;
    let params = settings::planner_params(inf, &mut notes);
    let model = problem.model.as_ref();
    // The mass the rules saw (a REPL `set object.mass` or a block fact included) is the load;
    // the model's own mass is the fallback when the fact is missing or not a positive mass.
    let fact_mass = inf
        .fact("object.mass")
        .and_then(|f| f.value.as_ref())
        .and_then(|v| v.as_quantity())
        .filter(|q| q.dim == units::Dim::MASS && q.value.is_finite() && q.value > 0.0)
        .map(|q| q.value);
    let mass = fact_mass
        .or_else(|| model.map(|m| m.mass_properties().mass))
        .unwrap_or(0.0);
    let load = settings::load_model(inf, problem, mass);
    let placement = model.map(|m| Placement::of(problem, m));
    let object = object_summary(problem, inf, placement.as_ref(), mass);
    let mut plan = Plan {
        schema: SCHEMA,
        status: Status::NoGrasp,
        file: problem.file.clone(),
        reason: None,
        object,
        hand: hand_summary(&hand),
        task: TaskSummary {
            name: load.task_name.clone(),
            action: load.action.clone(),
            acceleration: load.acceleration,
            disturbance: load.disturbance,
            lift: load.lift,
        },
        grasp_type: None,
        grip: None,
        margins: None,
        score: None,
        phases: Vec::new(),
        alternatives: Vec::new(),
        rejected: Default::default(),
        candidates: CandidateCounts::default(),
        moveit: None,
        non_prehensile: None,
        explanation: inf.explanation(),
        settings: settings_summary(&hand, &params, 0.0, 0.0, 0.0),
        notes: Vec::new(),
        drawing: model
            .zip(placement.as_ref())
            .filter(|_| opts.drawing)
            .map(|(m, p)| drawing::scene_drawing(m, p, &problem.obstacles)),
        third_finger: None,
    };
    let Some(choice) = &inf.chosen else {
        plan.reason = Some(
            inf.no_choice
                .clone()
                .unwrap_or_else(|| "the rules chose no grasp type".into()),
        );
        plan.notes = notes;
        return Ok(plan);
    };
    let strategy = realise::strategy(choice, &hand);
    plan.grasp_type = Some(GraspType {
        node: choice.node.to_string(),
        label: choice.label.to_string(),
        number: choice.number,
        path: choice.path.iter().map(|p| p.to_string()).collect(),
        belief: choice.belief,
        realisation: RealisationInfo {
            engine: choice.realisation.to_string(),
            kind: strategy.kind.name().to_string(),
            model: strategy.model.clone(),
            virtual_fingers: strategy.virtual_fingers.clone(),
            force_factor: strategy.force_factor,
            note: strategy.note.clone(),
        },
    });
    if let Some(n) = &strategy.note {
        notes.push(n.clone());
    }
    let force_limit = strategy.force_limit * params.max_force_fraction;
    if strategy.kind == Kind::NonPrehensile {
        non_prehensile(
            &mut plan,
            problem,
            &hand,
            &load,
            &params,
            force_limit,
            placement.as_ref(),
        );
        plan.notes = notes;
        return Ok(plan);
    }
    let (Some(model), Some(placement)) = (model, placement) else {
        plan.reason = Some(
            "the object is given by facts only: there is no geometry to place a grip on".into(),
        );
        plan.notes = notes;
        return Ok(plan);
    };
    let com = model.mass_properties().centre_of_mass;
    let radius = model
        .mesh()
        .vertices()
        .iter()
        .map(|v| (v - com).norm())
        .fold(0.0, f64::max)
        .max(1e-6);
    let ctx = Context {
        com,
        mass: load.mass,
        acceleration: load.effective_acceleration(),
        safety: params.safety_factor * strategy.force_factor,
        mu: hand.friction,
        torque_scale: 1.0 / radius,
        pressure: hand.pad_pressure(),
        radius,
    };
    let scene = collision::scene(problem, &placement)?;
    let inputs = two_finger::Inputs {
        model,
        hand: &hand,
        strategy: &strategy,
        ctx: &ctx,
        weights: &params.weights,
        force_limit,
        min_epsilon: params.min_epsilon,
        standoff: params.standoff,
        support_clearance: params.support_clearance,
        placement: &placement,
        scene: &scene,
    };
    let mut tally = Tally::default();
    let outcome = match strategy.kind {
        Kind::ThreeContact => triples::search(&inputs, &mut tally)?,
        _ => two_finger::search(&inputs, &mut tally, &mut notes)?,
    };
    plan.settings = settings_summary(
        &hand,
        &params,
        ctx.torque_scale,
        outcome.min_facet_area,
        ctx.safety,
    );
    plan.candidates = outcome.counts;
    plan.rejected = tally.summary();
    plan.third_finger = outcome.third_finger;
    let mut ranked = outcome.ranked.into_iter();
    match ranked.next() {
        Some(best) => {
            plan.status = Status::Ok;
            plan.moveit = Some(moveit(&best.grip, &best.score, params.standoff, load.lift));
            if strategy.kind != Kind::ThreeContact
                && let Some(d) = plan.drawing.as_mut()
            {
                drawing::with_gripper(d, &collision::jaw(&hand, &strategy), &best.grip);
            }
            plan.phases = outcome.phases;
            plan.grip = Some(best.grip);
            plan.margins = Some(best.margins);
            plan.score = Some(best.score);
            plan.alternatives = ranked
                .enumerate()
                .map(|(i, r)| result::Alternative {
                    rank: i + 2,
                    grip: r.grip,
                    score: r.score,
                    epsilon_l1: r.epsilon_l1,
                })
                .collect();
        }
        None => {
            plan.reason = Some(format!(
                "no {} grip survived: {}",
                strategy.kind.name().replace('_', "-"),
                tally.in_words()
            ));
        }
    }
    plan.notes = notes;
    Ok(plan)
}

fn object_summary(
    problem: &Problem,
    inf: &Inference,
    placement: Option<&Placement>,
    mass: f64,
) -> ObjectSummary {
    let text = |slot: &str| {
        inf.fact(&format!("object.{slot}"))
            .and_then(|f| f.value.as_ref())
            .and_then(|v| v.as_text().map(str::to_string))
    };
    let name = text("name").unwrap_or_else(|| problem.name.clone());
    match (&problem.model, placement) {
        (Some(m), Some(p)) => {
            let f = m.facts();
            ObjectSummary {
                name,
                shape_class: text("shape_class").or_else(|| Some(f.class.name().to_string())),
                primitive: m.primitive().map_or("mesh", |p| p.name()).to_string(),
                mass,
                centre_of_mass: p.world(&m.mass_properties().centre_of_mass),
                extents: f.extents,
                triangles: f.triangles,
                pose: Pose::of_isometry(&(p.iso() * m.placement())),
            }
        }
        _ => ObjectSummary {
            name,
            shape_class: text("shape_class"),
            primitive: "none".into(),
            mass,
            centre_of_mass: [0.0; 3],
            extents: [0.0; 3],
            triangles: 0,
            pose: Pose {
                position: [0.0; 3],
                orientation: [0.0, 0.0, 0.0, 1.0],
            },
        },
    }
}

fn hand_summary(h: &HandModel) -> HandSummary {
    HandSummary {
        name: h.name.clone(),
        kind: h.kind.clone(),
        min_opening: h.min_opening,
        max_opening: h.max_opening,
        max_force: h.max_force,
        pad: h.pad,
        pad_material: h.pad_material.clone(),
        friction: h.friction,
        finger: [h.finger_length, h.finger_width, h.finger_thickness],
        palm: h.palm,
    }
}

fn settings_summary(
    hand: &HandModel,
    p: &PlannerParams,
    torque_scale: f64,
    min_facet_area: f64,
    safety: f64,
) -> Settings {
    Settings {
        mu: hand.friction,
        edges: settings::CONE_EDGES,
        torque_scale,
        contact_model: "soft",
        pad_pressure: match hand.pad_pressure() {
            mechanics::slip::PadPressure::Uniform => "uniform",
            mechanics::slip::PadPressure::Hertz => "hertz",
        },
        safety_factor: if safety > 0.0 {
            safety
        } else {
            p.safety_factor
        },
        weights: p.weights.clone(),
        min_epsilon: p.min_epsilon,
        max_force_fraction: p.max_force_fraction,
        standoff: p.standoff,
        approach_clearance: settings::APPROACH_CLEARANCE,
        approach_directions: settings::APPROACH_DIRECTIONS,
        antipodal_samples: settings::ANTIPODAL_SAMPLES,
        facet_tolerance: settings::FACET_TOLERANCE,
        min_facet_area,
        sources: p.sources.clone(),
    }
}

fn moveit(grip: &result::Grip, score: &result::Score, standoff: f64, lift: bool) -> MoveitGrasp {
    let back = grip.approach.map(|c| -c);
    MoveitGrasp {
        frame_id: "world",
        grasp_pose: Pose {
            position: grip.position,
            orientation: grip.orientation,
        },
        pre_grasp_approach: GripperTranslation {
            direction: grip.approach,
            desired_distance: standoff,
            min_distance: 0.5 * standoff,
        },
        post_grasp_retreat: GripperTranslation {
            direction: if lift { [0.0, 0.0, 1.0] } else { back },
            desired_distance: standoff,
            min_distance: 0.5 * standoff,
        },
        pre_grasp_posture: Posture {
            width: grip.pre_grasp_width,
        },
        grasp_posture: Posture { width: grip.width },
        max_contact_force: grip.force,
        grasp_quality: score.total,
    }
}

/// A hook, platform or push: no squeeze, the force the one contact carries. Only the human
/// hand's hold is an answer (`ok`): a person hooks a bag or carries a tray on the flat hand. A
/// robot hand gets status `non_prehensile`: the planner models no handle to hook and no flat
/// hand to carry on, and plans no push path, so there is no grip for it to execute.
fn non_prehensile(
    plan: &mut Plan,
    problem: &Problem,
    hand: &HandModel,
    load: &LoadModel,
    params: &PlannerParams,
    force_limit: f64,
    placement: Option<&Placement>,
) {
    let has_handle = problem
        .fact("object", "has_handle")
        .and_then(|v| v.as_bool())
        .unwrap_or(false);
    let mode = if !load.lift {
        "push"
    } else if has_handle {
        "hook"
    } else {
        "platform"
    };
    let weight = load.mass * (GRAVITY + load.effective_acceleration());
    // A push slides the part on its support; its friction there is not known, so the plan
    // assumes the table's default (0.5).
    let force = if mode == "push" {
        problem::DEFAULT_FRICTION * load.mass * GRAVITY * params.safety_factor
    } else {
        weight * params.safety_factor
    };
    let (contact, normal) = match (mode, &problem.model, placement) {
        ("platform", Some(m), Some(p)) => {
            let com = m.mass_properties().centre_of_mass;
            let (lo, _) = m.mesh().bounds();
            (
                Some(p.world(&Point3::new(com.x, com.y, lo.z))),
                Some([0.0, 0.0, 1.0]),
            )
        }
        _ => (None, None),
    };
    let summary = match mode {
        "push" => format!(
            "push the part along its support: about {force:.1} N (support friction 0.5 assumed, safety factor included)"
        ),
        "hook" => format!(
            "hook the fingers under the handle and carry {force:.1} N (the handle's place is not modelled)"
        ),
        _ => format!(
            "carry the part on the flat hand under its centre of mass: {force:.1} N upwards"
        ),
    };
    let person = hand.kind == "human";
    if force > force_limit {
        plan.status = Status::NoGrasp;
        plan.reason = Some(format!(
            "a {mode} needs {force:.1} N; the hand may apply {force_limit:.1} N"
        ));
    } else if person {
        plan.status = Status::Ok;
    } else {
        plan.status = Status::NonPrehensile;
        let why = match mode {
            "hook" => {
                "the handle's place is not modelled, so its fingers cannot be planned under it"
            }
            "platform" => "it has no flat hand to slide under the part",
            _ => "the planner plans no push path",
        };
        plan.reason = Some(format!(
            "the rules chose a {mode} (Cutkosky #15, non-prehensile); {} is a {} hand and {why}: there is no grip to execute",
            hand.name,
            hand.kind.replace('_', " ")
        ));
    }
    let vf = |s: &str| s.to_string();
    plan.phases = vec![
        Phase::Approach {
            summary: match mode {
                "push" => vf(
                    "bring the hand against the part's side, at the height of its centre of mass",
                ),
                "hook" => vf("bring the fingers, curled, under the handle"),
                _ => vf("bring the flat hand under the part"),
            },
            pre_grasp_position: contact.unwrap_or(plan.object.centre_of_mass),
            direction: match mode {
                "platform" | "hook" => [0.0, 0.0, 1.0],
                _ => [0.0, 0.0, 0.0],
            },
            standoff: params.standoff,
            opening: 0.0,
            sweep: None,
        },
        Phase::InitialTouch {
            summary: vf("the hand meets the part through one contact"),
            first: vec!["hand".into()],
            travel: Vec::new(),
            pad_tilt: Vec::new(),
        },
        Phase::InitialGrab {
            summary: match mode {
                "push" => {
                    vf("the part starts to slide once the push exceeds the support's friction")
                }
                _ => vf(
                    "the part leaves its support once the hand carries its weight; it tips if the contact is not under its centre of mass",
                ),
            },
            alpha: None,
            friction_angle: 0.0,
            curve: None,
            normal_couple: None,
            motion: result::Rotation::None,
            settles_at: None,
        },
        Phase::StableGrasp {
            summary: summary.clone(),
            force,
            total_force: force,
            force_limit,
            check: None,
        },
    ];
    plan.non_prehensile = Some(NonPrehensile {
        mode: mode.into(),
        contact,
        normal,
        force,
        force_limit,
        summary,
    });
}

#[cfg(test)]
mod tests;
