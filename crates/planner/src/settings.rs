//! What the planner reads before it starts: the hand's dimensions, the load, and the planner.*
//! parameters the rules set (with the documented defaults for those they leave alone).

use engine::{Inference, Provenance, Value};
use mechanics::slip::PadPressure;
use problem::{DEFAULT_SAFETY_FACTOR, Problem};
use units::format_number;

use super::PlanError;
use super::result::{SettingSource, Weights};

/// Ranking weight of every criterion the rules leave unset.
pub const DEFAULT_WEIGHT: f64 = 1.0;
/// planner.weight_robust unless a rule sets it: the robust figure (a Monte Carlo estimate, made
/// for the few clear grips only) ranks only where the rules ask for it.
pub const DEFAULT_WEIGHT_ROBUST: f64 = 0.0;
/// planner.max_force_fraction unless a rule sets it: the whole of the hand's force.
pub const DEFAULT_MAX_FORCE_FRACTION: f64 = 1.0;
/// planner.standoff unless a rule sets it (m): the approach distance of MoveIt's examples.
pub const DEFAULT_STANDOFF: f64 = 0.05;
/// planner.support_clearance unless a rule sets it (m): how far above the support the hand's
/// lowest point (the fingertips, from above) stops, so that the fingers do not scrape the table
/// (engineering judgement: a jaw's position error is a millimetre or so).
pub const DEFAULT_SUPPORT_CLEARANCE: f64 = 0.002;
/// Extra opening per side while approaching (m), capped by the hand's opening.
pub const APPROACH_CLEARANCE: f64 = 0.01;
/// Approach directions per pair (45 degrees apart), the first as close to straight down as the
/// closing direction allows.
pub const APPROACH_DIRECTIONS: usize = 8;
/// Surface samples for antipodal pairs.
pub const ANTIPODAL_SAMPLES: usize = 384;
/// Facets merge triangles whose normals differ by less than this (rad; 1 degree).
pub const FACET_TOLERANCE: f64 = std::f64::consts::PI / 180.0;
/// Linearised friction-cone edges (Ferrari-Canny, Dex-Net: 8).
pub const CONE_EDGES: usize = 8;

/// The hand, in metres and newtons.
#[derive(Clone, Debug)]
pub struct HandModel {
    /// The hand's name.
    pub name: String,
    /// `parallel_jaw`, `three_finger`, `human`, or whatever an inline hand says.
    pub kind: String,
    /// Fingers (2 for a parallel jaw).
    pub fingers: u32,
    /// Smallest opening (m).
    pub min_opening: f64,
    /// Largest opening (m).
    pub max_opening: f64,
    /// Largest squeeze (a jaw's force; a human's power grip).
    pub max_force: f64,
    /// Largest squeeze between opposed pads only (a human's pinch); `max_force` if unknown.
    pub pinch_force: f64,
    /// [width, length].
    pub pad: [f64; 2],
    /// The pads' material, when known.
    pub pad_material: Option<String>,
    /// mu between pad and object.
    pub friction: f64,
    /// Finger length (m).
    pub finger_length: f64,
    /// Finger width (m).
    pub finger_width: f64,
    /// Finger thickness (m).
    pub finger_thickness: f64,
    /// Palm [x, y, z] (m).
    pub palm: [f64; 3],
}

impl HandModel {
    /// How the pads press: rigid plastic or metal pads press uniformly; rubber, skin and other
    /// soft pads in a Hertzian patch.
    pub fn pad_pressure(&self) -> PadPressure {
        match self.pad_material.as_deref() {
            Some("plastic" | "metal" | "steel" | "aluminium" | "aluminum" | "wood" | "glass") => {
                PadPressure::Uniform
            }
            _ => PadPressure::Hertz,
        }
    }
}

/// The load the grip must hold.
#[derive(Clone, Debug)]
pub struct LoadModel {
    /// The object's mass (kg).
    pub mass: f64,
    /// Acceleration on top of gravity (m/s^2).
    pub acceleration: f64,
    /// External force (N).
    pub disturbance: f64,
    /// False when the part need not leave its support.
    pub lift: bool,
    /// The task's name.
    pub task_name: Option<String>,
    /// What the task does with the part.
    pub action: Option<String>,
}

impl LoadModel {
    /// The acceleration that, on the part's mass, also carries the disturbance:
    /// m (g + a') = m (g + a) + D.
    pub fn effective_acceleration(&self) -> f64 {
        if self.mass > 0.0 {
            self.acceleration + self.disturbance / self.mass
        } else {
            self.acceleration
        }
    }
}

/// The planner.* parameters.
#[derive(Clone, Debug)]
pub struct PlannerParams {
    /// The safety factor S.
    pub safety_factor: f64,
    /// The ranking weights.
    pub weights: Weights,
    /// The least epsilon a grip must reach, if set.
    pub min_epsilon: Option<f64>,
    /// The largest share of the hand's force a grip may need.
    pub max_force_fraction: f64,
    /// Approach distance from the pre-grasp pose (m).
    pub standoff: f64,
    /// How far above the support the hand stays at the grip (m).
    pub support_clearance: f64,
    /// Where each value came from.
    pub sources: Vec<SettingSource>,
}

fn fact<'a>(inf: &'a Inference, problem: &'a Problem, kind: &str, slot: &str) -> Option<&'a Value> {
    inf.fact(&format!("{kind}.{slot}"))
        .and_then(|f| f.value.as_ref())
        .or_else(|| problem.fact(kind, slot))
}

fn number(v: Option<&Value>) -> Option<f64> {
    v.and_then(Value::as_quantity)
        .map(|q| q.value)
        .filter(|x| x.is_finite())
}

fn text(v: Option<&Value>) -> Option<String> {
    v.and_then(Value::as_text).map(str::to_string)
}

fn numbers(v: Option<&Value>) -> Option<Vec<f64>> {
    let items = v?.as_list()?;
    items
        .iter()
        .map(|x| x.as_quantity().map(|q| q.value).filter(|x| x.is_finite()))
        .collect()
}

/// Reads the hand from the facts at the end of inference (the problem's facts as a fallback).
/// Dimensions an inline hand leaves out get defaults, each with a note.
pub fn hand_model(
    inf: &Inference,
    problem: &Problem,
    notes: &mut Vec<String>,
) -> Result<HandModel, PlanError> {
    let name = inf
        .hand
        .clone()
        .or_else(|| text(fact(inf, problem, "hand", "name")))
        .unwrap_or_else(|| "(unnamed)".to_string());
    let get = |slot: &str| number(fact(inf, problem, "hand", slot));
    let missing = |slot: &'static str| PlanError::Hand {
        hand: name.clone(),
        slot,
        message: "is needed to plan a grip".to_string(),
    };
    let max_opening = get("max_opening").ok_or_else(|| missing("max_opening"))?;
    let max_force = get("max_force")
        .or_else(|| get("pinch_force"))
        .ok_or_else(|| missing("max_force"))?;
    let pinch_force = get("pinch_force").unwrap_or(max_force);
    let min_opening = get("min_opening").unwrap_or(0.0);
    let friction = get("friction").unwrap_or(problem::DEFAULT_FRICTION);
    for (slot, v) in [
        ("max_opening", max_opening),
        ("max_force", max_force),
        ("pinch_force", pinch_force),
    ] {
        if v.is_nan() || v <= 0.0 {
            return Err(PlanError::Hand {
                hand: name.clone(),
                slot,
                message: format!("must be positive, got {}", format_number(v, 4)),
            });
        }
    }
    if !(min_opening >= 0.0 && min_opening < max_opening) {
        return Err(PlanError::Hand {
            hand: name,
            slot: "min_opening",
            message: "must be at least 0 and below max_opening".into(),
        });
    }
    if friction.is_nan() || friction < 0.0 {
        return Err(PlanError::Hand {
            hand: name,
            slot: "friction",
            message: "must be at least 0".into(),
        });
    }
    let pad = match numbers(fact(inf, problem, "hand", "pad")).as_deref() {
        Some([w, l]) if *w > 0.0 && *l > 0.0 => [*w, *l],
        _ => {
            notes.push(format!(
                "hand {name}: no pad [width, length]; 20 x 20 mm assumed"
            ));
            [0.02, 0.02]
        }
    };
    let mut dim = |slot: &str, default: f64, why: &str| -> f64 {
        match get(slot) {
            Some(v) if v > 0.0 => v,
            _ => {
                notes.push(format!(
                    "hand {name}: no {slot}; {} mm assumed ({why})",
                    format_number(default * 1e3, 4)
                ));
                default
            }
        }
    };
    let finger_length = dim("finger_length", 0.05, "a typical jaw finger");
    let finger_width = dim("finger_width", pad[0], "as wide as the pad");
    let finger_thickness = dim("finger_thickness", 0.01, "a typical jaw finger");
    let palm = match numbers(fact(inf, problem, "hand", "palm")).as_deref() {
        Some([x, y, z]) if *x > 0.0 && *y > 0.0 && *z > 0.0 => [*x, *y, *z],
        _ => {
            let p = [max_opening + 2.0 * finger_thickness, 0.05, 0.08];
            notes.push(format!(
                "hand {name}: no palm [x, y, z]; {} x 50 x 80 mm assumed",
                format_number(p[0] * 1e3, 4)
            ));
            p
        }
    };
    Ok(HandModel {
        kind: text(fact(inf, problem, "hand", "kind")).unwrap_or_else(|| "parallel_jaw".into()),
        fingers: get("fingers").map_or(2, |f| f.round().clamp(1.0, 10.0) as u32),
        name,
        min_opening,
        max_opening,
        max_force,
        pinch_force,
        pad,
        pad_material: text(fact(inf, problem, "hand", "pad_material")),
        friction,
        finger_length,
        finger_width,
        finger_thickness,
        palm,
    })
}

/// The load: the model's mass and the task's acceleration, disturbance and lift.
pub fn load_model(inf: &Inference, problem: &Problem, mass: f64) -> LoadModel {
    let get = |slot: &str| number(fact(inf, problem, "task", slot));
    LoadModel {
        mass,
        acceleration: get("acceleration").unwrap_or(0.0).max(0.0),
        disturbance: get("disturbance").unwrap_or(0.0).max(0.0),
        lift: fact(inf, problem, "task", "lift")
            .and_then(Value::as_bool)
            .unwrap_or(true),
        task_name: text(fact(inf, problem, "task", "name")),
        action: text(fact(inf, problem, "task", "action")),
    }
}

/// The planner.* parameters from the inference's planner facts, defaults for the rest.
pub fn planner_params(inf: &Inference, notes: &mut Vec<String>) -> PlannerParams {
    let mut sources = Vec::new();
    let mut read = |slot: &str, default: Option<f64>, lo: f64, unit_mm: bool| -> Option<f64> {
        let fv = inf
            .planner
            .iter()
            .find(|f| &*f.slot == slot && &*f.entity.kind == "planner");
        let value = fv.and_then(|f| number(f.value.as_ref()));
        let (v, source) = match (value, fv) {
            (Some(v), Some(f)) if v >= lo => {
                let src = match &f.provenance {
                    Some(Provenance::Derived { rule, .. }) => format!("rule {rule}"),
                    Some(Provenance::Default { .. }) => "default".to_string(),
                    Some(p) => p.to_string(),
                    None => "given".to_string(),
                };
                (Some(v), src)
            }
            (Some(v), Some(_)) => {
                notes.push(format!(
                    "planner.{slot} = {} is out of range; the default is used",
                    format_number(v, 4)
                ));
                (default, "default".to_string())
            }
            _ => (default, "default".to_string()),
        };
        if let Some(v) = v {
            sources.push(SettingSource {
                name: format!("planner.{slot}"),
                value: if unit_mm {
                    format!("{} mm", format_number(v * 1e3, 4))
                } else {
                    format_number(v, 6)
                },
                source,
            });
        }
        v
    };
    let safety_factor = read("safety_factor", Some(DEFAULT_SAFETY_FACTOR), 1e-6, false)
        .unwrap_or(DEFAULT_SAFETY_FACTOR);
    let mut weight =
        |slot: &str| read(slot, Some(DEFAULT_WEIGHT), 0.0, false).unwrap_or(DEFAULT_WEIGHT);
    let weights = Weights {
        force: weight("weight_force"),
        com_distance: weight("weight_com_distance"),
        contact_area: weight("weight_contact_area"),
        epsilon: weight("weight_epsilon"),
        twist: weight("weight_twist"),
        slip: weight("weight_slip"),
        // The robust figure is always reported; it ranks only where a rule asks for it.
        robust: read("weight_robust", Some(DEFAULT_WEIGHT_ROBUST), 0.0, false)
            .unwrap_or(DEFAULT_WEIGHT_ROBUST),
    };
    let min_epsilon = read("min_epsilon", None, 0.0, false);
    let max_force_fraction = read(
        "max_force_fraction",
        Some(DEFAULT_MAX_FORCE_FRACTION),
        1e-6,
        false,
    )
    .unwrap_or(DEFAULT_MAX_FORCE_FRACTION);
    let standoff = read("standoff", Some(DEFAULT_STANDOFF), 0.0, true).unwrap_or(DEFAULT_STANDOFF);
    let support_clearance = read(
        "support_clearance",
        Some(DEFAULT_SUPPORT_CLEARANCE),
        0.0,
        true,
    )
    .unwrap_or(DEFAULT_SUPPORT_CLEARANCE);
    PlannerParams {
        safety_factor,
        weights,
        min_epsilon,
        max_force_fraction,
        standoff,
        support_clearance,
        sources,
    }
}
