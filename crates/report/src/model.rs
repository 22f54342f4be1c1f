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
    /// The taxonomy tree with each node's state.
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
    /// What the loader, the rules and the planner assumed or noticed.
    pub notes: Vec<String>,
}

/// A label and its value.
#[derive(Clone, Debug, Serialize)]
pub struct KeyValue {
    /// The row's name.
    pub key: String,
    /// Its value, in words.
    pub value: String,
}

/// The taxonomy with the beliefs and the chosen path.
#[derive(Clone, Debug, Serialize)]
pub struct Tree {
    /// The taxonomy's name.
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
    /// The chosen grasp.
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
    /// Cutkosky or Feix number, when the node has one.
    pub number: Option<u32>,
    /// Index of the parent node (none for the root).
    pub parent: Option<usize>,
    /// Indices of the children, in order.
    pub children: Vec<usize>,
    /// Depth below the root (0 for the root).
    pub depth: u32,
    /// Declared with `grasp`: a candidate of the choice.
    pub is_grasp: bool,
    /// Combined over the node and its ancestors.
    pub belief: f64,
    /// The positive evidence's combined certainty factor.
    pub positive: f64,
    /// The negative evidence's combined certainty factor.
    pub negative: f64,
    /// Evidence on this node itself: `+0.5 large_part_thumb_4_finger`.
    pub evidence: Vec<String>,
    /// How the diagram draws the node.
    pub state: NodeState,
    /// Why it is excluded (the nearest `rule_out` on it or an ancestor), in words.
    pub excluded_by: Option<String>,
    /// The rule of that `rule_out`.
    pub excluding_rule: Option<String>,
    /// Rank among the grasps (grasps only).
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
    /// The rule's name.
    pub rule: String,
    /// The rule's rationale, when it gives one.
    pub rationale: Option<String>,
    /// `rules/size.rules:109`.
    pub location: String,
    /// The facts its conditions matched.
    pub matched: Vec<FactRow>,
    /// The builtins it called.
    pub calls: Vec<CallRow>,
    /// What its actions did, in words: `suggest cutkosky.tripod cf -0.4`.
    pub effects: Vec<String>,
}

/// One piece of evidence on the chosen grasp's path.
#[derive(Clone, Debug, Serialize)]
pub struct EvidenceRow {
    /// The node the rule suggested (the grasp or an ancestor): `cutkosky.precision`.
    pub node: String,
    /// The certainty factor it contributed.
    pub cf: f64,
    /// The firing that contributed it.
    pub firing: FiringRow,
}

/// The evidence for the chosen grasp.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// `cutkosky.thumb_4_finger`.
    pub node: String,
    /// `Thumb-4 Finger (#6)`.
    pub title: String,
    /// The combined belief.
    pub belief: f64,
    /// The positive evidence's combined certainty factor.
    pub positive: f64,
    /// The negative evidence's combined certainty factor.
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
    /// The runner-up's node name.
    pub node: String,
    /// `Lateral Pinch (#16)`.
    pub title: String,
    /// Its belief.
    pub belief: f64,
    /// Its rank among the grasps.
    pub rank: Option<u32>,
    /// How the hand forms it (`realised`, `approximated`, `not_realisable`).
    pub realisation: Option<String>,
    /// The comparison's verdict: `... ranks above ... (#1 against #2): belief 0.5 against 0.2`.
    pub verdict: String,
    /// Evidence below the common ancestor that counts for the chosen grasp only, and for the
    /// runner-up only: `+0.5 on cutkosky.thumb_4_finger from rule ...`.
    pub for_chosen: Vec<String>,
    /// The evidence for the runner-up, one line each.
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
    /// The excluded node's title.
    pub title: String,
    /// The firing that excluded it.
    pub firing: FiringRow,
    /// The grasps of the branch: `Hook, Platform, Push (#15)`.
    pub grasps: Vec<String>,
}

/// One grasp of the ranking.
#[derive(Clone, Debug, Serialize)]
pub struct RankRow {
    /// Rank (1 for the best belief).
    pub rank: u32,
    /// The node's name.
    pub node: String,
    /// The node's title.
    pub title: String,
    /// Its belief.
    pub belief: f64,
    /// How the hand forms it.
    pub realisation: String,
    /// `chosen`, `eligible`, `excluded by rule ...`, `the hand cannot form it`.
    pub status: String,
}

/// Everything the planner added.
#[derive(Clone, Debug, Serialize)]
pub struct PlanPart {
    /// Whether a grip was found.
    pub ok: bool,
    /// Why there is no grasp.
    pub reason: Option<String>,
    /// The grip in rows: g, v_a, v_o, opening, force, contacts.
    pub grip: Vec<KeyValue>,
    /// The grip's contacts.
    pub contacts: Vec<ContactRow>,
    /// The object drawn in three views with the grip.
    pub views: Option<Views>,
    /// The force-angle diagram's data (two opposed pads only).
    pub force_angle: Option<ForceAngle>,
    /// Each margin with its requirement.
    pub margins: Vec<MarginRow>,
    /// The ranking score and its terms.
    pub score: Option<ScorePart>,
    /// The four grasp phases.
    pub phases: Vec<PhaseRow>,
    /// The rejected candidates, by reason.
    pub rejections: Rejections,
    /// The next best clear grips.
    pub alternatives: Vec<AlternativeRow>,
    /// A hook, platform or push, in words.
    pub non_prehensile: Option<String>,
}

/// One contact of the grip.
#[derive(Clone, Debug, Serialize)]
pub struct ContactRow {
    /// The finger (`a`, `b`, or `1`..`3`).
    pub finger: String,
    /// `(39.6, 10.6, 60) mm`.
    pub point: String,
    /// The unit normal into the object.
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
    InPlane {
        /// Where the arrow starts.
        from: P2,
        /// Where it ends.
        to: P2,
    },
    /// Seen end-on at `at`: towards the viewer (a dot) or away (a cross).
    EndOn {
        /// Where it points.
        at: P2,
        /// Whether it points out of the page.
        towards_viewer: bool,
    },
}

/// A friction cone and its contact in one view.
#[derive(Clone, Debug, Serialize)]
pub struct ConeMark {
    /// The finger.
    pub finger: String,
    /// The contact's projection.
    pub contact: P2,
    /// The cone's outline (its projected silhouette, apex at the contact).
    pub outline: Vec<P2>,
}

/// A named closed outline (an obstacle, a finger, the palm).
#[derive(Clone, Debug, Serialize)]
pub struct Shape {
    /// The box's name.
    pub name: String,
    /// Its projected outline.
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
    /// The obstacles' projections.
    pub obstacles: Vec<Shape>,
    /// The fingers' and the palm's projections.
    pub gripper: Vec<Shape>,
    /// The friction cones at the contacts.
    pub cones: Vec<ConeMark>,
    /// The centre of mass's projection.
    pub centre_of_mass: P2,
    /// The grip point g's projection.
    pub grip_point: Option<P2>,
    /// v_a, ending at g.
    pub approach: Option<Arrow>,
    /// v_o, starting at g.
    pub closing: Option<Arrow>,
}

/// The three views, drawn at one scale.
#[derive(Clone, Debug, Serialize)]
pub struct Views {
    /// The top, front and side views.
    pub views: Vec<View>,
    /// Half-angle of the friction cones (rad): atan mu.
    pub cone_half_angle: f64,
}

/// One sample of the force-angle curve (rad).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct AngleSample {
    /// Rotation of the part (rad).
    pub beta: f64,
    /// Force angle at finger 1 (rad).
    pub alpha1: f64,
    /// Force angle at finger 2 (rad).
    pub alpha2: f64,
    /// Whether finger 1 sticks.
    pub stick1: bool,
    /// Whether finger 2 sticks.
    pub stick2: bool,
}

/// Figures 6-7 of Bhola Thapa's "Automatic Grasping Techniques Used in Robot or Automatic
/// Machine to Grasp Intricate Solid Object": the force angles against the part's rotation.
#[derive(Clone, Debug, Serialize)]
pub struct ForceAngle {
    /// Vertex angle between the gripped faces (rad).
    pub psi: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// atan mu (rad).
    pub phi: f64,
    /// The grip's offset from the symmetric placement (rad).
    pub offset: f64,
    /// Rotations for which both fingers stick.
    pub window: Option<[f64; 2]>,
    /// The curve, in increasing beta.
    pub samples: Vec<AngleSample>,
    /// The force angles at the grip (beta = 0).
    pub alpha: [f64; 2],
    /// `none`, `ccw` or `cw`: how the part turns when the fingers first squeeze.
    pub motion: String,
    /// The rotation at which both fingers stick again (rad), when the part moves.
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
    /// The criterion's name.
    pub name: String,
    /// Its weight.
    pub weight: f64,
    /// The criterion mapped to 0..1, higher better.
    pub value: f64,
    /// weight * value / sum of weights.
    pub contribution: f64,
    /// `4.134 N`.
    pub raw: String,
}

/// The grip's ranking score.
#[derive(Clone, Debug, Serialize)]
pub struct ScorePart {
    /// The sum of the contributions, in 0..1.
    pub total: f64,
    /// Each term.
    pub terms: Vec<ScoreRow>,
}

/// One grasp phase.
#[derive(Clone, Debug, Serialize)]
pub struct PhaseRow {
    /// `Approach`, `Initial touch`, `Initial grab`, `Stable grasp`.
    pub name: String,
    /// The phase in one sentence.
    pub summary: String,
    /// Its figures, one line each.
    pub details: Vec<String>,
}

/// One rejection reason.
#[derive(Clone, Debug, Serialize)]
pub struct RejectionRow {
    /// `out_of_reach`.
    pub reason: String,
    /// What the reason means.
    pub description: String,
    /// How many candidates it rejected.
    pub count: usize,
    /// The first candidate rejected for it, in words.
    pub example: String,
}

/// The candidates and why they fell.
#[derive(Clone, Debug, Serialize)]
pub struct Rejections {
    /// How many candidates were rejected in all.
    pub total: usize,
    /// One row per reason, most frequent first.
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
    /// 2 for the first alternative (the chosen grip is rank 1).
    pub rank: usize,
    /// Its score (0..1).
    pub score: f64,
    /// The grip point g.
    pub grip_point: String,
    /// The approach direction v_a.
    pub approach: String,
    /// The closing direction v_o.
    pub closing: String,
    /// The opening at contact.
    pub width: String,
    /// The squeeze per finger.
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
