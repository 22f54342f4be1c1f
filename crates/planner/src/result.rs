//! The plan: plain serialisable data, everything a report needs, independent of how it is
//! rendered. The JSON schema is documented key by key in docs/PLAN_JSON.md; [`SCHEMA`] names its
//! version, and a change that removes or renames a key bumps it.
//!
//! Units are SI (metres, newtons, square metres, radians); positions and directions are in the
//! scene's frame (`moveit.frame_id`, "world": the problem file's frame, z up, gravity along -z).

use serde::Serialize;

use engine::Why;
use mechanics::distribution::{Distribution, DistributionComparison};
use mechanics::force_angle::FingerCouple;
use mechanics::graspability::Graspability;
use mechanics::robust::RobustReport;
use mechanics::slip::{Load, TranslationalGrip, Twist};
use mechanics::stability::{ClosureCheck, ConeCheck, Equilibrium};

/// The schema's name and version, the first key of every plan.
pub const SCHEMA: &str = "prehensile.plan/2";

/// Whether a grasp was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A grasp type was chosen and realised: a grip the hand can execute, or a non-prehensile
    /// hold by the human hand (a person hooks a bag, carries a tray on the flat hand).
    Ok,
    /// No grasp: no grasp type was realisable, or no candidate grip survived (see `rejected`).
    NoGrasp,
    /// The rules chose a non-prehensile grasp (a hook, platform or push, Cutkosky #15) for a
    /// robot hand: the hold is described (`non_prehensile`), but there is no grip for the hand
    /// to execute (a handle's place is not modelled, a jaw has no flat hand to carry on).
    NonPrehensile,
}

impl Status {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NoGrasp => "no_grasp",
            Status::NonPrehensile => "non_prehensile",
        }
    }
}

/// Everything the planner concluded about one problem.
#[derive(Clone, Debug, Serialize)]
pub struct Plan {
    /// The schema's name and version ([`SCHEMA`]).
    pub schema: &'static str,
    /// Whether a grasp was found.
    pub status: Status,
    /// The problem file.
    pub file: String,
    /// Why there is no grasp (status `no_grasp` only).
    pub reason: Option<String>,
    /// The object as the planner saw it.
    pub object: ObjectSummary,
    /// The hand as the planner modelled it.
    pub hand: HandSummary,
    /// The load the grip must hold.
    pub task: TaskSummary,
    /// The chosen grasp type (absent when the rules chose none).
    pub grasp_type: Option<GraspType>,
    /// The chosen grip (absent without a grip: no grasp, or a non-prehensile hold).
    pub grip: Option<Grip>,
    /// Every margin of the chosen grip.
    pub margins: Option<Margins>,
    /// The chosen grip's ranking score.
    pub score: Option<Score>,
    /// The four phases of the chosen grip (approach, initial touch, initial grab, stable grasp).
    pub phases: Vec<Phase>,
    /// The next best clear grips, best first.
    pub alternatives: Vec<Alternative>,
    /// Rejected candidates, by reason.
    pub rejected: Rejected,
    /// How many candidates each stage produced.
    pub candidates: CandidateCounts,
    /// The grip as a moveit_msgs/Grasp.
    pub moveit: Option<MoveitGrasp>,
    /// A hook, platform or push (grasp #15): the support contact and the force it carries.
    pub non_prehensile: Option<NonPrehensile>,
    /// The engine's explanation of the choice.
    pub explanation: Option<Why>,
    /// The conventions and parameters the plan used.
    pub settings: Settings,
    /// What the loader, the rules and the planner assumed or noticed.
    pub notes: Vec<String>,
    /// What a report draws: silhouettes, support, obstacles and gripper (absent for an object
    /// given by facts only).
    pub drawing: Option<Drawing>,
    /// When two fingers found no grip because the faces meet beyond the friction limit: where a
    /// third finger would restore equilibrium (figures 8-9 of Bhola Thapa's "Automatic Grasping
    /// Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object").
    pub third_finger: Option<ThirdFingerAdvice>,
}

/// Thapa's third finger for a pair of faces two fingers cannot hold: the planar question in
/// the plane of the two faces' normals (world frame, m).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThirdFingerAdvice {
    /// The facets of the pair (as in the rejected candidates).
    pub facets: [usize; 2],
    /// The angle between the faces (rad) and the friction that would hold them: tan(psi / 2).
    pub psi: f64,
    /// tan(psi / 2), the least friction two fingers would need.
    pub needed_mu: f64,
    /// The plane's normal; the fingers' contacts on the faces' planes; the squeeze direction
    /// (finger a pushes along it, finger b against it).
    pub plane_normal: [f64; 3],
    /// Where fingers a and b touch the faces' planes.
    pub contacts: [[f64; 3]; 2],
    /// The squeeze direction.
    pub squeeze: [f64; 3],
    /// Points of the part's cross-section tried, and those where a third push works.
    pub candidates: usize,
    /// Of those, the points where a third push works.
    pub feasible: usize,
    /// The working location that needs the least push.
    pub best: ThirdFingerPush,
}

/// A third finger's contact and push.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThirdFingerPush {
    /// The contact point.
    pub point: [f64; 3],
    /// Inward normal, in the plane.
    pub normal: [f64; 3],
    /// The pushes that work, as angles from the normal within the plane (rad, counter-clockwise
    /// about `plane_normal`).
    pub direction_from_normal: [f64; 2],
    /// Least and greatest push, in units of the squeeze (the greatest is null when unbounded).
    pub magnitude_min: f64,
    /// The greatest push (null when unbounded).
    pub magnitude_max: Option<f64>,
}

/// The object as the planner saw it.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectSummary {
    /// The object's name.
    pub name: String,
    /// The shape class the rules see (`cylinder`, `box`, ...).
    pub shape_class: Option<String>,
    /// `box`, `cylinder`, ..., or `mesh`; `none` for an object given by facts only.
    pub primitive: String,
    /// Mass (kg).
    pub mass: f64,
    /// World frame.
    pub centre_of_mass: [f64; 3],
    /// Oriented-box extents, longest first.
    pub extents: [f64; 3],
    /// Triangles of the model (0 for an object given by facts only).
    pub triangles: usize,
    /// The object's pose in the world: the rigid motion that takes the source's own
    /// coordinates (a mesh file's vertices after `scale`, in metres; a primitive's canonical
    /// frame, centred on its origin with its axis along z) to the world, x_world = R x + t.
    /// It includes the problem's `pose` or the resting pose the loader chose, and the lift onto
    /// the support plane.
    pub pose: Pose,
}

/// A position and an orientation (unit quaternion x, y, z, w).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pose {
    /// Position (m).
    pub position: [f64; 3],
    /// Orientation as a unit quaternion x, y, z, w.
    pub orientation: [f64; 4],
}

impl Pose {
    /// The pose of a rigid motion: its translation (m) and its rotation as x, y, z, w with
    /// w >= 0 (q and -q are the same rotation; one sign keeps the output deterministic).
    pub fn of_isometry(iso: &nalgebra::Isometry3<f64>) -> Pose {
        let q = iso.rotation.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        let t = iso.translation.vector;
        Pose {
            position: [t.x, t.y, t.z],
            orientation: [s * q.i, s * q.j, s * q.k, s * q.w],
        }
    }
}

/// The hand as the planner modelled it.
#[derive(Clone, Debug, Serialize)]
pub struct HandSummary {
    /// The hand's name.
    pub name: String,
    /// The hand's kind, as the library names it.
    pub kind: String,
    /// Smallest opening (m).
    pub min_opening: f64,
    /// Largest opening (m).
    pub max_opening: f64,
    /// Largest squeeze per finger (N).
    pub max_force: f64,
    /// Pad [width, length].
    pub pad: [f64; 2],
    /// The pads' material, when known.
    pub pad_material: Option<String>,
    /// mu between pad and object.
    pub friction: f64,
    /// Finger [length, width, thickness] and palm [x, y, z] used for interference and sweeps.
    pub finger: [f64; 3],
    /// Palm [x, y, z] (m).
    pub palm: [f64; 3],
}

/// The load the grip must hold.
#[derive(Clone, Debug, Serialize)]
pub struct TaskSummary {
    /// The task's name.
    pub name: Option<String>,
    /// What the task does with the part.
    pub action: Option<String>,
    /// m/s^2 on top of gravity.
    pub acceleration: f64,
    /// External force (N).
    pub disturbance: f64,
    /// False when the part need not leave its support.
    pub lift: bool,
}

/// The chosen grasp type and how the hand realises it.
#[derive(Clone, Debug, Serialize)]
pub struct GraspType {
    /// `cutkosky.medium_wrap`.
    pub node: String,
    /// The node's label (`Thumb-4 Finger`).
    pub label: String,
    /// Cutkosky number, when the node has one.
    pub number: Option<u32>,
    /// Node names from the root down.
    pub path: Vec<String>,
    /// The rules' combined belief in it.
    pub belief: f64,
    /// How the hand realises it.
    pub realisation: RealisationInfo,
}

/// How the grasp type becomes a grip on this hand.
#[derive(Clone, Debug, Serialize)]
pub struct RealisationInfo {
    /// The engine's verdict: `realised` or `approximated`.
    pub engine: String,
    /// `two_finger`, `three_contact` or `non_prehensile`.
    pub kind: String,
    /// One line: what models the grasp.
    pub model: String,
    /// The virtual fingers (Feix: VF1 against VF2, VF3), e.g. ["thumb", "index"].
    pub virtual_fingers: Vec<String>,
    /// Multiplies the safety factor (above 1 for a wrap approximated by two faces).
    pub force_factor: f64,
    /// Why the realisation differs from the grasp type, when it does.
    pub note: Option<String>,
}

/// One contact of the grip.
#[derive(Clone, Debug, Serialize)]
pub struct GripContact {
    /// World frame.
    pub point: [f64; 3],
    /// Unit normal into the object (the direction the finger pushes).
    pub normal: [f64; 3],
    /// `a` (the finger on the -closing side), `b`, or `1`..`3` for three contacts.
    pub finger: String,
    /// Contact patch area (m^2).
    pub area: f64,
}

/// Where the grip candidates came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Two opposite planar facets (step 1.1).
    FacePair,
    /// Two points of a curved surface found by ray casting, within the friction cones.
    Antipodal,
    /// Three contacts round a principal axis (three-contact grasps).
    Triple,
}

/// A grip: Thapa's (g, v_a, v_o) with the opening, the force and the contacts.
#[derive(Clone, Debug, Serialize)]
pub struct Grip {
    /// Candidate number (stable for one input).
    pub candidate: usize,
    /// Where the candidate came from.
    pub source: Source,
    /// The gripper frame's origin: midway between the pads' centres (world frame). The pads
    /// meet the part anywhere along their length, so this may lie behind the grip point g along
    /// the approach (three contacts: the triple's centre).
    pub position: [f64; 3],
    /// g: the grip point, the centre of the contact patches midway between the pads, where the
    /// squeeze acts and the mechanics is computed (world frame).
    pub contact_centre: [f64; 3],
    /// How far the hand's lowest point stays above the support at the grip (m; null without a
    /// support).
    pub above_support: Option<f64>,
    /// v_a: unit approach direction, from the palm towards the fingertips.
    pub approach: [f64; 3],
    /// v_o: unit closing direction, from finger a towards finger b.
    pub closing: [f64; 3],
    /// The gripper frame (x = closing, y = approach x closing, z = approach) as a unit
    /// quaternion x, y, z, w (w >= 0).
    pub orientation: [f64; 4],
    /// Opening at contact (m).
    pub width: f64,
    /// Opening during the approach (m).
    pub pre_grasp_width: f64,
    /// Squeeze per finger the grip needs, safety factor included (N).
    pub force: f64,
    /// The most the hand may squeeze here (N).
    pub force_limit: f64,
    /// The contacts, finger by finger.
    pub contacts: Vec<GripContact>,
    /// Distance from g to the centre of mass (m).
    pub com_distance: f64,
    /// Step 1.3: the pad keeps half its width from the overlap's edge.
    pub pad_inside_face: bool,
}

/// Every margin of a grip, with the inputs behind it.
#[derive(Clone, Debug, Serialize)]
pub struct Margins {
    /// Translational slip: F >= m (g + a) S / (n mu) per finger, with the load's inputs.
    pub translational: Option<SlipMargin<TranslationalGrip>>,
    /// Rotational slip: the torque of the load about the grip axis against the pads' torsion
    /// (two opposed pads only).
    pub rotational: Option<SlipMargin<RotationalGrip>>,
    /// Twisting: how far the fingers must open before the part can twist out.
    pub twist: Option<Twist>,
    /// Whether the contact wrenches are in force closure.
    pub force_closure: bool,
    /// Rank of the contact wrenches (6 for force closure in 3-D).
    pub rank: usize,
    /// Ferrari-Canny epsilon, sum of normal forces bounded (see settings for the conventions).
    pub epsilon_l1: f64,
    /// Ferrari-Canny epsilon, each normal force bounded.
    pub epsilon_linf: f64,
    /// Thapa's graspability of the two faces (two-finger grips).
    pub graspability: Option<Graspability>,
    /// friction angle less the larger angle between the squeeze line and a contact normal
    /// (rad): how far inside both friction cones the squeeze acts (Nguyen's test).
    pub cone_margin: Option<f64>,
    /// Distance from the grip point to the centre of mass (m).
    pub com_distance: f64,
    /// Distance from the load's line of action (vertical through the centre of mass) to the
    /// grip axis, the lever arm of rotational slip (m).
    pub eccentricity: f64,
    /// Smallest contact patch (m^2).
    pub contact_area: f64,
    /// force_limit - force (N): how much harder the hand could squeeze.
    pub force_reserve: f64,
    /// force / force_limit.
    pub force_utilisation: f64,
    /// Fearing's three conditions by name with their figures, the wrench hull's volume, the
    /// robust figure and both force distributions (the chosen grip only; null for the
    /// alternatives' margins).
    pub stability: Option<Stability>,
}

/// Every stability check of the chosen grip, named (docs/PLAN_JSON.md). The load is the
/// design load m (g + a) along -z at the centre of mass (no safety factor); the forces are in
/// newtons, moments in N m, positions in the world's axes about the centre of mass.
#[derive(Clone, Debug, Serialize)]
pub struct Stability {
    /// Fearing 1: the residual of the commanded forces (net force and moment).
    pub equilibrium: Option<Equilibrium>,
    /// Fearing 2: the worst contact's friction-cone margin under the commanded forces.
    pub friction_cones: Option<ConeCheck>,
    /// Fearing 3: force closure, eps_L1 and the force reserve.
    pub force_closure: ClosureCheck,
    /// Volume of the L1 wrench hull (GraspIt!'s second metric), in the conventions of epsilon;
    /// null when the hull could not be completed.
    pub volume_l1: Option<f64>,
    /// The probability of force closure under pose and friction noise (Monte Carlo).
    pub robust: Option<RobustReport>,
    /// Kumar & Waldron's forces at the commanded squeeze (the forces of conditions 1 and 2).
    pub commanded: Distribution,
    /// The optimal (SOCP) and fast (Kumar & Waldron) forces at their least squeeze, and the
    /// relative difference of their total normal force.
    pub distributions: DistributionComparison,
}

/// A slip check: the mechanics' result and the safety factor the grip's force achieves
/// against it (the commanded squeeze over the squeeze that just holds; `None` when nothing
/// loads this mode, e.g. no torque about the grip axis).
#[derive(Clone, Debug, Serialize)]
pub struct SlipMargin<T> {
    /// The mechanics' result.
    pub check: T,
    /// The safety the grip's force achieves against it.
    pub safety_achieved: Option<f64>,
}

// The plan holds its own copies of the solver results a report reads by variant (the sweep's
// outcome, the pads' pressure, the force-angle states), so that a renderer matches on plan types
// and needs neither geometry nor mechanics. Each copy serialises exactly as its source does.

/// What the approach sweep met: the plan's copy of `geometry::SweepOutcome`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum Sweep {
    /// Nothing touched on the way from the standoff to the grip pose.
    Clear,
    /// The first contact: which part of the hand hit what, after travelling `distance` (m) of
    /// the standoff.
    Hit {
        /// What was hit.
        target: Obstruction,
        /// The part of the hand that hit it.
        part: HandPart,
        /// How far the hand had travelled (m).
        distance: f64,
    },
}

impl From<&geometry::SweepOutcome> for Sweep {
    fn from(s: &geometry::SweepOutcome) -> Sweep {
        match s {
            geometry::SweepOutcome::Clear => Sweep::Clear,
            geometry::SweepOutcome::Hit {
                target,
                part,
                distance,
            } => Sweep::Hit {
                target: target.into(),
                part: (*part).into(),
                distance: *distance,
            },
        }
    }
}

/// What a sweep ran into: the plan's copy of `geometry::SweepTarget`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Obstruction {
    /// The support plane the object stands on.
    Support,
    /// An obstacle of the scene, by its index and name.
    Obstacle {
        /// Position in the problem's obstacle list.
        index: usize,
        /// The obstacle's name.
        name: String,
    },
    /// The object being grasped.
    Object,
}

impl Obstruction {
    /// The obstruction in words ("the support plane", "obstacle shelf").
    pub fn words(&self) -> String {
        match self {
            Obstruction::Support => "the support plane".to_string(),
            Obstruction::Obstacle { name, .. } => format!("obstacle {name}"),
            Obstruction::Object => "the object itself".to_string(),
        }
    }
}

impl From<&geometry::SweepTarget> for Obstruction {
    fn from(t: &geometry::SweepTarget) -> Obstruction {
        match t {
            geometry::SweepTarget::Support => Obstruction::Support,
            geometry::SweepTarget::Obstacle { index, name } => Obstruction::Obstacle {
                index: *index,
                name: name.clone(),
            },
            geometry::SweepTarget::Object => Obstruction::Object,
        }
    }
}

/// A part of a parallel-jaw hand: the plan's copy of `geometry::GripperPart`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HandPart {
    /// The finger on the -v_o side.
    FingerA,
    /// The finger on the +v_o side.
    FingerB,
    /// The palm.
    Palm,
}

impl From<geometry::GripperPart> for HandPart {
    fn from(p: geometry::GripperPart) -> HandPart {
        match p {
            geometry::GripperPart::FingerA => HandPart::FingerA,
            geometry::GripperPart::FingerB => HandPart::FingerB,
            geometry::GripperPart::Palm => HandPart::Palm,
        }
    }
}

/// The pressure over a contact pad, which sets its torsion capacity: the plan's copy of
/// `mechanics::slip::PadPressure`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PadPressure {
    /// Uniform pressure (rigid flat pads).
    Uniform,
    /// Hertzian pressure (elastic pads).
    Hertz,
}

impl From<mechanics::slip::PadPressure> for PadPressure {
    fn from(p: mechanics::slip::PadPressure) -> PadPressure {
        match p {
            mechanics::slip::PadPressure::Uniform => PadPressure::Uniform,
            mechanics::slip::PadPressure::Hertz => PadPressure::Hertz,
        }
    }
}

/// The squeeze needed against rotational slip: the plan's copy of
/// `mechanics::slip::RotationalGrip`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RotationalGrip {
    /// The load the grip holds.
    pub load: Load,
    /// Pads pressing on the part.
    pub faces: u32,
    /// Friction coefficient between pad and part.
    pub mu: f64,
    /// Distance from the load's line of action to the grip axis (m).
    pub eccentricity: f64,
    /// Pad radius (m).
    pub pad_radius: f64,
    /// The pads' pressure distribution.
    pub pressure: PadPressure,
    /// `m (g + a) d S` (N m).
    pub torque: f64,
    /// Squeeze per jaw (N): `torque / (n k mu a)`.
    pub per_jaw: f64,
}

impl From<&mechanics::slip::RotationalGrip> for RotationalGrip {
    fn from(r: &mechanics::slip::RotationalGrip) -> RotationalGrip {
        RotationalGrip {
            load: r.load,
            faces: r.faces,
            mu: r.mu,
            eccentricity: r.eccentricity,
            pad_radius: r.pad_radius,
            pressure: r.pressure.into(),
            torque: r.torque,
            per_jaw: r.per_jaw,
        }
    }
}

/// Whether a finger sticks or slips: the plan's copy of `mechanics::force_angle::FingerState`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FingerState {
    /// The force lies inside the friction cone.
    Stick,
    /// The force lies outside the friction cone.
    Slip,
}

impl From<mechanics::force_angle::FingerState> for FingerState {
    fn from(f: mechanics::force_angle::FingerState) -> FingerState {
        match f {
            mechanics::force_angle::FingerState::Stick => FingerState::Stick,
            mechanics::force_angle::FingerState::Slip => FingerState::Slip,
        }
    }
}

/// A sense of rotation in the plane: the plan's copy of `mechanics::force_angle::Rotation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Rotation {
    /// Counter-clockwise (positive `beta`).
    Ccw,
    /// Clockwise.
    Cw,
    /// No rotation.
    None,
}

impl Rotation {
    /// The JSON name (`ccw`, `cw`, `none`).
    pub fn name(self) -> &'static str {
        match self {
            Rotation::Ccw => "ccw",
            Rotation::Cw => "cw",
            Rotation::None => "none",
        }
    }
}

impl From<mechanics::force_angle::Rotation> for Rotation {
    fn from(r: mechanics::force_angle::Rotation) -> Rotation {
        match r {
            mechanics::force_angle::Rotation::Ccw => Rotation::Ccw,
            mechanics::force_angle::Rotation::Cw => Rotation::Cw,
            mechanics::force_angle::Rotation::None => Rotation::None,
        }
    }
}

/// One sample of the force-angle curve: the plan's copy of
/// `mechanics::force_angle::ForceAngleSample`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ForceAngleSample {
    /// Rotation of the part (rad, counter-clockwise).
    pub beta: f64,
    /// Force angle at finger 1 (rad).
    pub alpha1: f64,
    /// Force angle at finger 2 (rad).
    pub alpha2: f64,
    /// Whether finger 1 sticks.
    pub finger1: FingerState,
    /// Whether finger 2 sticks.
    pub finger2: FingerState,
    /// The sense in which the part turns from here (none when both stick).
    pub rotation: Rotation,
}

/// The force angles of a two-finger grip over a range of part rotations: the plan's copy of
/// `mechanics::force_angle::ForceAngleCurve`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForceAngleCurve {
    /// Vertex angle between the gripped faces (rad).
    pub psi: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// `atan mu` (rad).
    pub friction_angle: f64,
    /// Offset of the grip from the symmetric placement at `beta = 0` (rad).
    pub offset: f64,
    /// The rotations for which both fingers stick, `[low, high]`; `None` when `|psi| > 2 phi`.
    pub stable_window: Option<[f64; 2]>,
    /// The curve, in increasing `beta`.
    pub samples: Vec<ForceAngleSample>,
}

impl From<&mechanics::force_angle::ForceAngleCurve> for ForceAngleCurve {
    fn from(c: &mechanics::force_angle::ForceAngleCurve) -> ForceAngleCurve {
        ForceAngleCurve {
            psi: c.psi,
            mu: c.mu,
            friction_angle: c.friction_angle,
            offset: c.offset,
            stable_window: c.stable_window,
            samples: c
                .samples
                .iter()
                .map(|s| ForceAngleSample {
                    beta: s.beta,
                    alpha1: s.alpha1,
                    alpha2: s.alpha2,
                    finger1: s.finger1.into(),
                    finger2: s.finger2.into(),
                    rotation: s.rotation.into(),
                })
                .collect(),
        }
    }
}

/// One weighted ranking term.
#[derive(Clone, Debug, Serialize)]
pub struct ScoreTerm {
    /// `force`, `com_distance`, `contact_area`, `epsilon`, `twist`, `slip`.
    pub name: &'static str,
    /// The term's weight (planner.weight_*).
    pub weight: f64,
    /// The criterion mapped to 0..1, higher better (docs/PLAN_JSON.md gives each mapping).
    pub value: f64,
    /// weight * value / sum of weights.
    pub contribution: f64,
    /// The raw criterion and its unit, for people.
    pub raw: f64,
    /// The raw criterion's unit.
    pub unit: &'static str,
}

/// The ranking score of a grip: the sum of the contributions, in 0..1.
#[derive(Clone, Debug, Serialize)]
pub struct Score {
    /// The sum of the contributions, in 0..1.
    pub total: f64,
    /// Each term.
    pub terms: Vec<ScoreTerm>,
}

/// A clear grip ranked below the chosen one.
#[derive(Clone, Debug, Serialize)]
pub struct Alternative {
    /// 2 for the first alternative (the chosen grip is rank 1).
    pub rank: usize,
    /// The grip.
    pub grip: Grip,
    /// Its ranking score.
    pub score: Score,
    /// Its Ferrari-Canny epsilon (L1).
    pub epsilon_l1: f64,
}

// The rejection reasons are plan data (their snake-case names are part of the JSON schema); the
// planner's filters use them and keep the tally (filters.rs).

/// The reason a candidate was rejected. The snake-case names are part of the JSON schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// Step 1.1: the faces meet at psi > 2 atan mu (the graspability of Thapa's "Automatic Grasping Techniques").
    FrictionCone,
    /// Step 1.1: wider than the hand's opening.
    TooWide,
    /// Step 1.1: narrower than the hand's smallest opening.
    TooNarrow,
    /// Step 1.1: the two faces do not overlap along the closing direction.
    NoOverlap,
    /// Step 1.3: the fingers are too short to reach the faces from this side: the palm would
    /// meet the object before the pads reach any grip point on them.
    OutOfReach,
    /// Step 1.3: a finger overlaps the object at the grip pose.
    FingerCollision,
    /// Step 1.3: the palm overlaps the object at the grip pose.
    PalmCollision,
    /// Step 1.3: part of the hand is below the support plane at the grip pose.
    SupportCollision,
    /// Step 2: the grip needs more squeeze than the hand may apply.
    ForceLimit,
    /// Step 2: the contacts do not reach force closure.
    NoForceClosure,
    /// Step 2: the epsilon quality is below planner.min_epsilon.
    LowEpsilon,
    /// Step 2: the mechanics could not evaluate the contacts (degenerate geometry).
    Degenerate,
    /// Step 3: the approach from the standoff meets the support plane.
    ApproachBlockedSupport,
    /// Step 3: the approach meets an obstacle.
    ApproachBlockedObstacle,
    /// Step 3: the approach meets another part of the object before the grip.
    ApproachBlockedObject,
}

impl Reason {
    /// The stable code (the JSON name).
    pub fn code(self) -> &'static str {
        match self {
            Reason::FrictionCone => "friction_cone",
            Reason::TooWide => "too_wide",
            Reason::TooNarrow => "too_narrow",
            Reason::NoOverlap => "no_overlap",
            Reason::OutOfReach => "out_of_reach",
            Reason::FingerCollision => "finger_collision",
            Reason::PalmCollision => "palm_collision",
            Reason::SupportCollision => "support_collision",
            Reason::ForceLimit => "force_limit",
            Reason::NoForceClosure => "no_force_closure",
            Reason::LowEpsilon => "low_epsilon",
            Reason::Degenerate => "degenerate",
            Reason::ApproachBlockedSupport => "approach_blocked_support",
            Reason::ApproachBlockedObstacle => "approach_blocked_obstacle",
            Reason::ApproachBlockedObject => "approach_blocked_object",
        }
    }

    /// What the reason means, for people.
    pub fn description(self) -> &'static str {
        match self {
            Reason::FrictionCone => {
                "the faces meet at an angle psi above 2 atan(mu): the squeeze leaves a friction cone"
            }
            Reason::TooWide => "wider than the hand opens",
            Reason::TooNarrow => "narrower than the hand's smallest opening",
            Reason::NoOverlap => "the faces do not overlap along the closing direction",
            Reason::OutOfReach => "the fingers are too short to reach the faces from this side",
            Reason::FingerCollision => "a finger would cut into the object at the grip",
            Reason::PalmCollision => "the palm would cut into the object at the grip",
            Reason::SupportCollision => "the hand would reach below the support at the grip",
            Reason::ForceLimit => "needs more squeeze than the hand may apply",
            Reason::NoForceClosure => {
                "the contacts cannot resist every disturbance (no force closure)"
            }
            Reason::LowEpsilon => "the epsilon quality is below planner.min_epsilon",
            Reason::Degenerate => "the contacts are degenerate and cannot be evaluated",
            Reason::ApproachBlockedSupport => "the approach runs into the support plane",
            Reason::ApproachBlockedObstacle => "the approach runs into an obstacle",
            Reason::ApproachBlockedObject => "the approach runs into the object before the grip",
        }
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.code())
    }
}

/// One rejection reason with its count and one example.
#[derive(Clone, Debug, Serialize)]
pub struct ReasonCount {
    /// The reason code.
    pub reason: Reason,
    /// What the reason means.
    pub description: &'static str,
    /// How many candidates it rejected.
    pub count: usize,
    /// The first candidate it rejected.
    pub example: RejectionExample,
}

/// The first candidate rejected for a reason.
#[derive(Clone, Debug, Serialize)]
pub struct RejectionExample {
    /// Candidate number, when the rejection is of a candidate grip.
    pub candidate: Option<usize>,
    /// Where the candidate came from.
    pub source: Source,
    /// The numbers behind the rejection, in words.
    pub detail: String,
    /// World frame, when known.
    pub position: Option<[f64; 3]>,
    /// Approach direction (world), when known.
    pub approach: Option<[f64; 3]>,
    /// Closing direction (world), when known.
    pub closing: Option<[f64; 3]>,
    /// Opening (m), when known.
    pub width: Option<f64>,
}

/// Rejected candidates, by reason (most frequent first, then by reason code).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Rejected {
    /// How many candidates were rejected in all.
    pub total: usize,
    /// One entry per reason.
    pub by_reason: Vec<ReasonCount>,
}

/// How many candidates each stage produced.
#[derive(Clone, Debug, Default, Serialize)]
pub struct CandidateCounts {
    /// Planar facets large enough to carry a pad.
    pub facets: usize,
    /// Facet pairs facing each other across the object (step 1.1).
    pub facing_facet_pairs: usize,
    /// Face pairs a jaw could close on.
    pub face_pairs: usize,
    /// Antipodal point pairs on curved surfaces.
    pub antipodal_pairs: usize,
    /// Contact triples (three-contact grasps).
    pub triples: usize,
    /// Grips: pairs (or triples) times approach directions (step 1.2).
    pub grips: usize,
    /// Grips that passed the mechanics thresholds (step 2) and interference at the grip pose
    /// (step 1.3), examined best first.
    pub feasible: usize,
    /// Feasible grips whose approach was swept (step 3), best first until enough were clear.
    pub swept: usize,
    /// Swept grips with a clear approach.
    pub clear: usize,
    /// Evaluated grips ranked below those found, never checked for interference or swept.
    pub unexamined: usize,
}

/// One of the four grasp phases (Fearing 1986, as Thapa lists them).
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "phase", rename_all = "snake_case")]
pub enum Phase {
    /// The open hand moves from the pre-grasp pose along v_a to the grip pose.
    Approach {
        /// The phase in one sentence.
        summary: String,
        /// Pre-grasp position of g (world).
        pre_grasp_position: [f64; 3],
        /// Unit direction of the approach (world).
        direction: [f64; 3],
        /// Distance travelled (m).
        standoff: f64,
        /// Opening during the approach (m).
        opening: f64,
        /// What the sweep met (`clear` for the chosen grip; absent when not swept).
        sweep: Option<Sweep>,
    },
    /// The fingers close until they touch.
    InitialTouch {
        /// The phase in one sentence.
        summary: String,
        /// The finger(s) that touch first.
        first: Vec<String>,
        /// Travel of each finger from the pre-grasp opening to its contact (m).
        travel: Vec<f64>,
        /// Angle between each pad and the face it meets (rad): 0 for full-face contact.
        pad_tilt: Vec<f64>,
    },
    /// The fingers start to squeeze: the part may move if the forces are not collinear.
    InitialGrab {
        /// The phase in one sentence.
        summary: String,
        /// Fearing's force angles at the two contacts (rad, counter-clockwise from the face
        /// normal, in the plane of the squeeze line and the normals); two opposed pads only.
        alpha: Option<[f64; 2]>,
        /// atan mu (rad).
        friction_angle: f64,
        /// The force-angle curve as the part turns by beta (Thapa's figures 6-7).
        curve: Option<ForceAngleCurve>,
        /// Net force and moment of the normal forces alone (what friction must take up).
        normal_couple: Option<FingerCouple>,
        /// `none` (both fingers stick), or the sense the part turns.
        motion: Rotation,
        /// The rotation at which both fingers stick again (rad), when the part moves.
        settles_at: Option<f64>,
    },
    /// The fingers hold the part with the squeeze force.
    StableGrasp {
        /// The phase in one sentence.
        summary: String,
        /// Squeeze per finger (N).
        force: f64,
        /// Sum over the fingers (N).
        total_force: f64,
        /// The most the hand may squeeze (N).
        force_limit: f64,
        /// Least normal forces that hold the load with every force in its exact friction cone
        /// (second-order cone programme), as a check on the formula.
        check: Option<DistributionCheck>,
    },
}

/// The optimal force distribution for the load, from mechanics.
#[derive(Clone, Debug, Serialize)]
pub struct DistributionCheck {
    /// `solved`, `infeasible` or `failed`.
    pub status: String,
    /// Largest normal force (N).
    pub max_normal: f64,
    /// Sum of the normal forces (N).
    pub total_normal: f64,
    /// The load the check held: m (g + a) S + disturbance (N), along -z.
    pub load: f64,
}

/// The grip in moveit_msgs/Grasp terms.
#[derive(Clone, Debug, Serialize)]
pub struct MoveitGrasp {
    /// The frame every pose and direction is expressed in.
    pub frame_id: &'static str,
    /// The gripper frame at the grip (see `grip.orientation` for its axes).
    pub grasp_pose: Pose,
    /// The approach from the pre-grasp pose.
    pub pre_grasp_approach: GripperTranslation,
    /// The retreat after the grasp.
    pub post_grasp_retreat: GripperTranslation,
    /// Opening before the grasp (m).
    pub pre_grasp_posture: Posture,
    /// Opening at the grasp (m): the width at contact.
    pub grasp_posture: Posture,
    /// N per finger.
    pub max_contact_force: f64,
    /// The grip's score (0..1).
    pub grasp_quality: f64,
}

/// moveit_msgs/GripperTranslation.
#[derive(Clone, Debug, Serialize)]
pub struct GripperTranslation {
    /// Unit direction of motion (world).
    pub direction: [f64; 3],
    /// The distance the motion should cover (m).
    pub desired_distance: f64,
    /// The least distance that still counts (m).
    pub min_distance: f64,
}

/// The finger opening of a posture (the joint values depend on the gripper's driver).
#[derive(Clone, Debug, Serialize)]
pub struct Posture {
    /// Finger opening (m).
    pub width: f64,
}

/// A non-prehensile hold.
#[derive(Clone, Debug, Serialize)]
pub struct NonPrehensile {
    /// `platform` (the hand under the part), `hook` (fingers under a handle) or `push`.
    pub mode: String,
    /// Where the hand meets the part (world), when the planner can place it.
    pub contact: Option<[f64; 3]>,
    /// Unit normal into the part at that contact.
    pub normal: Option<[f64; 3]>,
    /// Force the hand must carry (lift) or apply (push), safety factor included (N).
    pub force: f64,
    /// The most the hand may carry or push (N).
    pub force_limit: f64,
    /// The hold in one sentence.
    pub summary: String,
}

/// The object and the scene as a report draws them, in the world frame.
#[derive(Clone, Debug, Serialize)]
pub struct Drawing {
    /// Looking down (along -z): x to the right, y up.
    pub top: Outline,
    /// Looking along +y: x to the right, z up.
    pub front: Outline,
    /// Looking along -x: y to the right, z up.
    pub side: Outline,
    /// The object's axis-aligned bounds, [min, max].
    pub bounds: [[f64; 3]; 2],
    /// The support plane's height, if there is a scene.
    pub support: Option<f64>,
    /// The scene's obstacles.
    pub obstacles: Vec<DrawnBox>,
    /// The fingers and the palm at the grip (two-finger grips only).
    pub gripper: Vec<DrawnBox>,
}

/// The silhouette of the object in one view: the outlines of the union of its projected
/// triangles, simplified.
#[derive(Clone, Debug, Serialize)]
pub struct Outline {
    /// The outline's rings.
    pub rings: Vec<Ring>,
}

/// One closed outline (the last point joins the first).
#[derive(Clone, Debug, Serialize)]
pub struct Ring {
    /// A hole in the outline around it (a mug's handle seen from the side).
    pub hole: bool,
    /// The ring's points (m).
    pub points: Vec<[f64; 2]>,
}

/// A box: an obstacle, a finger or the palm.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnBox {
    /// What the box is: an obstacle's name, a finger or the palm.
    pub name: String,
    /// The box's centre (world, m).
    pub centre: [f64; 3],
    /// The box's unit axes.
    pub axes: [[f64; 3]; 3],
    /// Half the side lengths along the axes.
    pub half_extents: [f64; 3],
}

/// The conventions and parameters the plan used.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// The friction coefficient the plan used.
    pub mu: f64,
    /// Edges of each linearised friction cone.
    pub edges: usize,
    /// lambda of w = [f; lambda (p - c) x f] (1/m): one over the object's largest radius about
    /// its centre of mass.
    pub torque_scale: f64,
    /// `soft` (friction and torsion, elliptic limit surface).
    pub contact_model: &'static str,
    /// `uniform` (rigid pads) or `hertz` (elastic pads): the torsion capacity of rotational slip.
    pub pad_pressure: &'static str,
    /// The safety factor S of the slip checks.
    pub safety_factor: f64,
    /// The ranking weights.
    pub weights: Weights,
    /// The least epsilon a grip must reach (planner.min_epsilon), if set.
    pub min_epsilon: Option<f64>,
    /// The largest share of the hand's force a grip may need.
    pub max_force_fraction: f64,
    /// Approach distance from the pre-grasp pose (m).
    pub standoff: f64,
    /// Extra opening per side during the approach (m).
    pub approach_clearance: f64,
    /// Approach directions tried per pair.
    pub approach_directions: usize,
    /// Ray samples for antipodal pairs.
    pub antipodal_samples: usize,
    /// Facets merge triangles within this angle (rad).
    pub facet_tolerance: f64,
    /// Smallest facet area taken for face pairs (m^2).
    pub min_facet_area: f64,
    /// Where each planner.* value came from (`default`, or the rule that set it).
    pub sources: Vec<SettingSource>,
}

/// The ranking weights (planner.weight_*).
#[derive(Clone, Debug, Serialize)]
pub struct Weights {
    /// Weight of the squeeze needed.
    pub force: f64,
    /// Weight of the distance to the centre of mass.
    pub com_distance: f64,
    /// Weight of the contact area.
    pub contact_area: f64,
    /// Weight of epsilon.
    pub epsilon: f64,
    /// Weight of the twist margin.
    pub twist: f64,
    /// Weight of the slip margin.
    pub slip: f64,
    /// The robust figure's weight (0 unless a rule sets planner.weight_robust).
    pub robust: f64,
}

/// The origin of one planner parameter.
#[derive(Clone, Debug, Serialize)]
pub struct SettingSource {
    /// The parameter (`planner.safety_factor`).
    pub name: String,
    /// Its value.
    pub value: String,
    /// `default`, or the rule that set it.
    pub source: String,
}

/// A target of the sweep in words (for rejection details).
pub fn target_text(t: &geometry::SweepTarget) -> String {
    Obstruction::from(t).words()
}

impl Plan {
    /// The plan as pretty JSON, keys in the documented order, numbers rounded to 9 significant
    /// digits (so that the text is stable across platforms and float noise).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        to_json_with(self, serde_json::ser::PrettyFormatter::with_indent(b"  "))
    }

    /// The plan as one line of JSON (JSON Lines), numbers rounded as in [`Plan::to_json`].
    pub fn to_json_line(&self) -> Result<String, serde_json::Error> {
        to_json_with(self, serde_json::ser::CompactFormatter)
    }
}

/// Serialises `value` with `formatter`, every floating-point number rounded to 9 significant
/// digits.
pub fn to_json_with<T: Serialize, F: serde_json::ser::Formatter>(
    value: &T,
    formatter: F,
) -> Result<String, serde_json::Error> {
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::with_formatter(&mut out, Rounding(formatter));
    value.serialize(&mut ser)?;
    // serde_json writes only UTF-8.
    Ok(String::from_utf8_lossy(&out).into_owned())
}

/// A JSON formatter that rounds floats (non-finite ones become null, as serde_json does).
struct Rounding<F>(F);

impl<F: serde_json::ser::Formatter> serde_json::ser::Formatter for Rounding<F> {
    fn write_f64<W: ?Sized + std::io::Write>(&mut self, w: &mut W, v: f64) -> std::io::Result<()> {
        if v.is_finite() {
            self.0.write_f64(w, round_sig(v, 9))
        } else {
            self.0.write_null(w)
        }
    }
    fn write_f32<W: ?Sized + std::io::Write>(&mut self, w: &mut W, v: f32) -> std::io::Result<()> {
        self.write_f64(w, f64::from(v))
    }
    fn begin_array<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.begin_array(w)
    }
    fn end_array<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.end_array(w)
    }
    fn begin_array_value<W: ?Sized + std::io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.0.begin_array_value(w, first)
    }
    fn end_array_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.end_array_value(w)
    }
    fn begin_object<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.begin_object(w)
    }
    fn end_object<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.end_object(w)
    }
    fn begin_object_key<W: ?Sized + std::io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.0.begin_object_key(w, first)
    }
    fn end_object_key<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.end_object_key(w)
    }
    fn begin_object_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.begin_object_value(w)
    }
    fn end_object_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.0.end_object_value(w)
    }
}

/// `x` to `sig` significant digits (0 for |x| < 1e-15, so that -0 and float dust vanish).
pub fn round_sig(x: f64, sig: usize) -> f64 {
    if !x.is_finite() {
        return x;
    }
    if x.abs() < 1e-15 {
        return 0.0;
    }
    let s = format!("{:.*e}", sig.saturating_sub(1), x);
    s.parse::<f64>().unwrap_or(x)
}
