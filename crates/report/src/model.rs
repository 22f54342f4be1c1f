//! The explanation model: plain data, everything the renderers show, assembled by
//! [`super::build`] from the planner's [`planner::Plan`] and the engine's explanation
//! API. Texts are final (numbers formatted, units attached); geometry is projected to the
//! three views (metres, view coordinates), so renderers only lay out and draw.

use serde::Serialize;

use super::format::deg;

/// One report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// `Grasp plan: mug`.
    pub title: String,
    /// The problem file.
    pub file: String,
    /// The answer in one paragraph.
    pub answer: String,
    /// Whether a grasp was found (a plan with status ok; without a plan, whether the rules chose).
    pub ok: bool,
    /// The key figures of the answer, as label and value.
    pub summary: Vec<KeyValue>,
    pub taxonomy: Tree,
    /// Evidence for the chosen grasp (absent when nothing was chosen).
    pub evidence: Option<Evidence>,
    /// Why not the next grasp of the ranking.
    pub runner_up: Option<RunnerUp>,
    /// Every `rule_out`, with the grasps it removed.
    pub exclusions: Vec<ExcludedBranch>,
    /// Every grasp, best first.
    pub ranking: Vec<RankRow>,
    /// The grip sections; absent when no plan was made (a REPL session before `plan`).
    pub plan: Option<PlanPart>,
    pub notes: Vec<String>,
}

/// A label and its value.
#[derive(Clone, Debug, Serialize)]
pub struct KeyValue {
    pub key: String,
    pub value: String,
}

/// The taxonomy with the beliefs and the chosen path.
#[derive(Clone, Debug, Serialize)]
pub struct Tree {
    pub name: String,
    /// Every node in pre-order (declaration order): parents before children.
    pub nodes: Vec<TreeNode>,
    /// Index of the chosen grasp.
    pub chosen: Option<usize>,
}

/// How a node stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeState {
    Chosen,
    /// An ancestor of the chosen grasp.
    OnPath,
    /// Ruled out, itself or through an ancestor.
    Excluded,
    /// A grasp the hand can neither realise nor approximate.
    NotRealisable,
    /// Still in the running.
    Open,
}

/// One taxonomy node.
#[derive(Clone, Debug, Serialize)]
pub struct TreeNode {
    /// `thumb_4_finger`.
    pub name: String,
    /// `Thumb-4 Finger` (the name when the node has no label).
    pub label: String,
    pub number: Option<u32>,
    pub parent: Option<usize>,
    pub children: Vec<usize>,
    pub depth: u32,
    /// Declared with `grasp`: a candidate of the choice.
    pub is_grasp: bool,
    /// Combined over the node and its ancestors.
    pub belief: f64,
    pub positive: f64,
    pub negative: f64,
    /// Evidence on this node itself: `+0.5 large_part_thumb_4_finger`.
    pub evidence: Vec<String>,
    pub state: NodeState,
    /// Why it is excluded (the nearest `rule_out` on it or an ancestor), in words.
    pub excluded_by: Option<String>,
    /// The rule of that `rule_out`.
    pub excluding_rule: Option<String>,
    pub rank: Option<u32>,
    /// `realised`, `approximated` or `not realisable by this hand` (grasps only).
    pub realisation: Option<String>,
}

/// A fact a firing read.
#[derive(Clone, Debug, Serialize)]
pub struct FactRow {
    /// `object.mass`.
    pub fact: String,
    /// `350 g`.
    pub value: String,
    /// Where the value came from: `given at mug.grasp:4:3`, `derived by rule ...`.
    pub source: String,
}

/// A builtin a firing called.
#[derive(Clone, Debug, Serialize)]
pub struct CallRow {
    /// `face_pairs(object: mug, max_width: 85 mm)`.
    pub call: String,
    /// Its result, or why there was none.
    pub result: String,
}

/// One rule firing, with what it read, called and did.
#[derive(Clone, Debug, Serialize)]
pub struct FiringRow {
    /// 1-based firing number.
    pub n: u32,
    pub rule: String,
    pub rationale: Option<String>,
    /// `rules/size.rules:109`.
    pub location: String,
    pub matched: Vec<FactRow>,
    pub calls: Vec<CallRow>,
    /// What its actions did, in words: `suggest cutkosky.tripod cf -0.4`.
    pub effects: Vec<String>,
}

/// One piece of evidence on the chosen grasp's path.
#[derive(Clone, Debug, Serialize)]
pub struct EvidenceRow {
    /// The node the rule suggested (the grasp or an ancestor): `cutkosky.precision`.
    pub node: String,
    pub cf: f64,
    pub firing: FiringRow,
}

/// The evidence for the chosen grasp.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// `cutkosky.thumb_4_finger`.
    pub node: String,
    /// `Thumb-4 Finger (#6)`.
    pub title: String,
    pub belief: f64,
    pub positive: f64,
    pub negative: f64,
    /// Root first, as the beliefs combine.
    pub items: Vec<EvidenceRow>,
    /// Firings that derived facts the evidence matched, in firing order.
    pub supporting: Vec<FiringRow>,
}

/// One reason a grasp was not chosen.
#[derive(Clone, Debug, Serialize)]
pub struct ReasonRow {
    /// `excluded`, `lower belief`, `lost the tie`, `evidence against`, `rule did not fire`, ...
    pub kind: String,
    /// The reason in words.
    pub text: String,
    /// The rule's rationale, or the failing condition and the actual value.
    pub detail: Option<String>,
}

/// Why not the runner-up.
#[derive(Clone, Debug, Serialize)]
pub struct RunnerUp {
    pub node: String,
    /// `Lateral Pinch (#16)`.
    pub title: String,
    pub belief: f64,
    pub rank: Option<u32>,
    pub realisation: Option<String>,
    /// The comparison's verdict: `... ranks above ... (#1 against #2): belief 0.5 against 0.2`.
    pub verdict: String,
    /// Evidence below the common ancestor that counts for the chosen grasp only, and for the
    /// runner-up only: `+0.5 on cutkosky.thumb_4_finger from rule ...`.
    pub for_chosen: Vec<String>,
    pub for_runner_up: Vec<String>,
    /// Exclusion, belief and the evidence against: the decisive reasons.
    pub reasons: Vec<ReasonRow>,
    /// Rules that would have supported it and did not fire, with their first failing condition.
    pub unfired: Vec<ReasonRow>,
}

/// A `rule_out` and what it removed.
#[derive(Clone, Debug, Serialize)]
pub struct ExcludedBranch {
    /// `cutkosky.hook_platform_push`.
    pub node: String,
    pub title: String,
    pub firing: FiringRow,
    /// The grasps of the branch: `Hook, Platform, Push (#15)`.
    pub grasps: Vec<String>,
}

/// One grasp of the ranking.
#[derive(Clone, Debug, Serialize)]
pub struct RankRow {
    pub rank: u32,
    pub node: String,
    pub title: String,
    pub belief: f64,
    pub realisation: String,
    /// `chosen`, `eligible`, `excluded by rule ...`, `the hand cannot form it`.
    pub status: String,
}

/// Everything the planner added.
#[derive(Clone, Debug, Serialize)]
pub struct PlanPart {
    pub ok: bool,
    /// Why there is no grasp.
    pub reason: Option<String>,
    /// The grip in rows: g, v_a, v_o, opening, force, contacts.
    pub grip: Vec<KeyValue>,
    pub contacts: Vec<ContactRow>,
    pub views: Option<Views>,
    pub force_angle: Option<ForceAngle>,
    pub margins: Vec<MarginRow>,
    pub score: Option<ScorePart>,
    pub phases: Vec<PhaseRow>,
    pub rejections: Rejections,
    pub alternatives: Vec<AlternativeRow>,
    /// A hook, platform or push, in words.
    pub non_prehensile: Option<String>,
}

/// One contact of the grip.
#[derive(Clone, Debug, Serialize)]
pub struct ContactRow {
    pub finger: String,
    /// `(39.6, 10.6, 60) mm`.
    pub point: String,
    pub normal: String,
    /// `406.7 mm^2`.
    pub area: String,
}

/// A point or a vector in one view (metres, view coordinates: right, up).
pub type P2 = [f64; 2];

/// A direction as drawn in one view.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Arrow {
    /// An arrow from `from` to `to`.
    InPlane { from: P2, to: P2 },
    /// Seen end-on at `at`: towards the viewer (a dot) or away (a cross).
    EndOn { at: P2, towards_viewer: bool },
}

/// A friction cone and its contact in one view.
#[derive(Clone, Debug, Serialize)]
pub struct ConeMark {
    pub finger: String,
    pub contact: P2,
    /// The cone's outline (its projected silhouette, apex at the contact).
    pub outline: Vec<P2>,
}

/// A named closed outline (an obstacle, a finger, the palm).
#[derive(Clone, Debug, Serialize)]
pub struct Shape {
    pub name: String,
    pub points: Vec<P2>,
    /// Wholly between the viewer and the object: drawn as an outline so as not to hide it.
    pub in_front: bool,
}

/// One orthographic view.
#[derive(Clone, Debug, Serialize)]
pub struct View {
    /// `top`, `front`, `side`.
    pub name: String,
    /// `Top: looking down`.
    pub title: String,
    /// Names of the right and up axes: `x`, `y`.
    pub axes: [String; 2],
    /// The window drawn: [min right, min up, max right, max up] (m).
    pub window: [f64; 4],
    /// The object's outlines: each with whether it is a hole.
    pub object: Vec<(bool, Vec<P2>)>,
    /// The support plane's height in this view (front and side views).
    pub support: Option<f64>,
    pub obstacles: Vec<Shape>,
    pub gripper: Vec<Shape>,
    pub cones: Vec<ConeMark>,
    pub centre_of_mass: P2,
    pub grip_point: Option<P2>,
    /// v_a, ending at g.
    pub approach: Option<Arrow>,
    /// v_o, starting at g.
    pub closing: Option<Arrow>,
}

/// The three views, drawn at one scale.
#[derive(Clone, Debug, Serialize)]
pub struct Views {
    pub views: Vec<View>,
    /// Half-angle of the friction cones (rad): atan mu.
    pub cone_half_angle: f64,
}

/// One sample of the force-angle curve (rad).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct AngleSample {
    pub beta: f64,
    pub alpha1: f64,
    pub alpha2: f64,
    pub stick1: bool,
    pub stick2: bool,
}

/// Figures 6-7 of Bhola Thapa's "Automatic Grasping Techniques Used in Robot or Automatic
/// Machine to Grasp Intricate Solid Object": the force angles against the part's rotation.
#[derive(Clone, Debug, Serialize)]
pub struct ForceAngle {
    /// Vertex angle between the gripped faces (rad).
    pub psi: f64,
    pub mu: f64,
    /// atan mu (rad).
    pub phi: f64,
    /// The grip's offset from the symmetric placement (rad).
    pub offset: f64,
    /// Rotations for which both fingers stick.
    pub window: Option<[f64; 2]>,
    pub samples: Vec<AngleSample>,
    /// The force angles at the grip (beta = 0).
    pub alpha: [f64; 2],
    /// `none`, `ccw` or `cw`: how the part turns when the fingers first squeeze.
    pub motion: String,
    pub settles_at: Option<f64>,
    /// The phase's summary.
    pub summary: String,
}

/// One margin of the grip.
#[derive(Clone, Debug, Serialize)]
pub struct MarginRow {
    /// `Translational slip`.
    pub name: String,
    /// The margin: `safety 2 (needs 4.134 N per finger)`.
    pub value: String,
    /// What it is measured against: `>= 1`.
    pub requirement: String,
    /// Whether it is met (None when it does not apply).
    pub ok: Option<bool>,
    /// How it was worked out.
    pub detail: String,
}

/// One term of the ranking score.
#[derive(Clone, Debug, Serialize)]
pub struct ScoreRow {
    pub name: String,
    pub weight: f64,
    pub value: f64,
    pub contribution: f64,
    /// `4.134 N`.
    pub raw: String,
}

/// The grip's ranking score.
#[derive(Clone, Debug, Serialize)]
pub struct ScorePart {
    pub total: f64,
    pub terms: Vec<ScoreRow>,
}

/// One grasp phase.
#[derive(Clone, Debug, Serialize)]
pub struct PhaseRow {
    /// `Approach`, `Initial touch`, `Initial grab`, `Stable grasp`.
    pub name: String,
    pub summary: String,
    pub details: Vec<String>,
}

/// One rejection reason.
#[derive(Clone, Debug, Serialize)]
pub struct RejectionRow {
    /// `out_of_reach`.
    pub reason: String,
    pub description: String,
    pub count: usize,
    /// The first candidate rejected for it, in words.
    pub example: String,
}

/// The candidates and why they fell.
#[derive(Clone, Debug, Serialize)]
pub struct Rejections {
    pub total: usize,
    pub rows: Vec<RejectionRow>,
    /// Where a third finger would hold faces two fingers cannot (figures 8-9 of Thapa's paper), in
    /// words.
    pub third_finger: Option<String>,
    /// The candidate funnel: `facets`, `face pairs`, ..., `clear`, each with its count.
    pub funnel: Vec<KeyValue>,
}

/// A clear grip ranked below the chosen one.
#[derive(Clone, Debug, Serialize)]
pub struct AlternativeRow {
    pub rank: usize,
    pub score: f64,
    pub grip_point: String,
    pub approach: String,
    pub closing: String,
    pub width: String,
    pub force: String,
}

/// The columns of the ranking table, the same in every renderer.
pub const RANKING_COLUMNS: [&str; 5] = ["rank", "grasp", "belief", "hand", "status"];
/// The columns of the contacts table.
pub const CONTACT_COLUMNS: [&str; 4] = [
    "finger",
    "contact (world)",
    "normal, into the object",
    "patch",
];
/// The columns of the score table.
pub const SCORE_COLUMNS: [&str; 5] = ["term", "criterion", "value", "weight", "contribution"];
/// The columns of the rejections table.
pub const REJECTION_COLUMNS: [&str; 4] = ["reason", "count", "meaning", "first example"];
/// The columns of the alternatives table.
pub const ALTERNATIVE_COLUMNS: [&str; 7] =
    ["rank", "score", "g", "v_a", "v_o", "opening", "squeeze"];

impl ForceAngle {
    /// The rotations for which both fingers stick, in words.
    pub fn window_text(&self) -> String {
        match self.window {
            Some([lo, hi]) => format!(
                "both fingers stick while the part turns between {} and {}",
                deg(lo),
                deg(hi)
            ),
            None => "no rotation lets both fingers stick: the part keeps rolling".to_string(),
        }
    }
}

impl Rejections {
    /// The stages of the candidate funnel that produced something, as `count stage` joined by
    /// commas (`None` when every stage is empty).
    pub fn funnel_text(&self) -> Option<String> {
        let funnel: Vec<String> = self
            .funnel
            .iter()
            .filter(|kv| kv.value != "0")
            .map(|kv| format!("{} {}", kv.value, kv.key))
            .collect();
        (!funnel.is_empty()).then(|| funnel.join(", "))
    }
}
