//! Why candidates are rejected: a stable reason code for every filter of every stage, and the
//! tally of rejections (a count and the first example of each reason).

use std::collections::BTreeMap;

use serde::Serialize;

use super::result::{ReasonCount, Rejected, RejectionExample};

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

/// Rejections counted by reason, with the first example of each.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    counts: BTreeMap<Reason, (usize, RejectionExample)>,
}

impl Tally {
    /// Counts one rejection; the first of each reason is kept as its example.
    pub fn reject(&mut self, reason: Reason, example: impl FnOnce() -> RejectionExample) {
        match self.counts.get_mut(&reason) {
            Some((n, _)) => *n += 1,
            None => {
                self.counts.insert(reason, (1, example()));
            }
        }
    }

    /// Adds `count` rejections of one reason at once.
    pub fn reject_many(&mut self, reason: Reason, count: usize, example: RejectionExample) {
        if count == 0 {
            return;
        }
        match self.counts.get_mut(&reason) {
            Some((n, _)) => *n += count,
            None => {
                self.counts.insert(reason, (count, example));
            }
        }
    }

    /// Count of one reason.
    pub fn count(&self, reason: Reason) -> usize {
        self.counts.get(&reason).map_or(0, |(n, _)| *n)
    }

    /// Total of all reasons.
    pub fn total(&self) -> usize {
        self.counts.values().map(|(n, _)| n).sum()
    }

    /// The summary for the plan: most frequent reason first, ties in reason order.
    pub fn summary(&self) -> Rejected {
        let mut by_reason: Vec<ReasonCount> = self
            .counts
            .iter()
            .map(|(r, (n, ex))| ReasonCount {
                reason: *r,
                description: r.description(),
                count: *n,
                example: ex.clone(),
            })
            .collect();
        by_reason.sort_by(|a, b| b.count.cmp(&a.count).then(a.reason.cmp(&b.reason)));
        Rejected {
            total: self.total(),
            by_reason,
        }
    }

    /// "12 friction_cone, 3 too_wide": the reasons for a no-grasp answer.
    pub fn in_words(&self) -> String {
        let s = self.summary();
        if s.by_reason.is_empty() {
            return "no candidate was found".to_string();
        }
        s.by_reason
            .iter()
            .map(|r| format!("{} {} ({})", r.count, r.reason, r.example.detail))
            .collect::<Vec<_>>()
            .join("; ")
    }
}
