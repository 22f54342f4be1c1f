//! The tally of rejections: a count and the first example of each reason. The reason codes
//! themselves ([`Reason`], one for every filter of every stage) are plan data and live with the
//! plan's types in `result`.

use std::collections::BTreeMap;

pub use super::result::Reason;
use super::result::{ReasonCount, Rejected, RejectionExample};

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
