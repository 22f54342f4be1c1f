//! MYCIN certainty factors (Shortliffe & Buchanan 1975; the EMYCIN combination rules as given
//! in Buchanan & Shortliffe, "Rule-Based Expert Systems", 1984, ch. 10).
//!
//! Two pieces of evidence with certainty factors a and b in [-1, 1] combine as
//! - both positive (>= 0): a + b (1 - a)
//! - both negative (< 0):  a + b (1 + a)
//! - mixed signs:          (a + b) / (1 - min(|a|, |b|))
//!
//! The same-sign rules are associative and commutative; the mixed rule is not associative, so
//! the result of folding a list would depend on its order. [`combine_all`] therefore combines
//! all positive evidence into one belief, all negative evidence into one disbelief, and then
//! the two with the mixed rule: a fixed, order-independent result.
//!
//! [`softmax`] turns the beliefs of the candidate grasps into a distribution (see
//! `inference.rs`).

use serde::Serialize;

/// Clamps to [-1, 1]; NaN becomes 0 (no evidence).
pub fn clamp(cf: f64) -> f64 {
    if cf.is_nan() {
        0.0
    } else {
        cf.clamp(-1.0, 1.0)
    }
}

/// Combines two certainty factors.
///
/// Total certainty on both sides (1 and -1) is a contradiction the mixed rule cannot resolve
/// (0 / 0); it combines to 0.
pub fn combine(a: f64, b: f64) -> f64 {
    let (a, b) = (clamp(a), clamp(b));
    if a >= 0.0 && b >= 0.0 {
        a + b * (1.0 - a)
    } else if a < 0.0 && b < 0.0 {
        a + b * (1.0 + a)
    } else {
        let denom = 1.0 - a.abs().min(b.abs());
        if denom <= 0.0 {
            0.0
        } else {
            clamp((a + b) / denom)
        }
    }
}

/// The combined belief of several pieces of evidence, with its two parts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Belief {
    /// All positive evidence combined (0 if none).
    pub positive: f64,
    /// All negative evidence combined (0 if none).
    pub negative: f64,
    /// `combine(positive, negative)`.
    pub value: f64,
}

impl Belief {
    /// No evidence either way: belief 0.
    pub const NONE: Belief = Belief {
        positive: 0.0,
        negative: 0.0,
        value: 0.0,
    };
}

/// Combines any number of certainty factors independently of their order (see the module
/// documentation).
pub fn combine_all(cfs: impl IntoIterator<Item = f64>) -> Belief {
    let mut positive = 0.0;
    let mut negative = 0.0;
    for cf in cfs {
        let cf = clamp(cf);
        if cf >= 0.0 {
            positive = combine(positive, cf);
        } else {
            negative = combine(negative, cf);
        }
    }
    let value = if negative == 0.0 {
        positive
    } else if positive == 0.0 {
        negative
    } else {
        combine(positive, negative)
    };
    Belief {
        positive,
        negative,
        value,
    }
}

/// The beliefs as a distribution: `exp(k b_i) / sum_j exp(k b_j)` over the entries that are
/// `Some` (the eligible grasps); `None` entries get 0. All zeros when no entry is `Some`. The
/// largest belief is subtracted before exponentiating, so no sharpness overflows.
pub fn softmax(beliefs: &[Option<f64>], sharpness: f64) -> Vec<f64> {
    let k = if sharpness.is_finite() {
        sharpness.max(0.0)
    } else {
        0.0
    };
    let top = beliefs
        .iter()
        .flatten()
        .map(|b| clamp(*b))
        .fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY {
        return vec![0.0; beliefs.len()];
    }
    let weights: Vec<f64> = beliefs
        .iter()
        .map(|b| b.map_or(0.0, |b| (k * (clamp(b) - top)).exp()))
        .collect();
    // The top entry has weight 1, so the sum is at least 1.
    let sum: f64 = weights.iter().sum();
    weights.into_iter().map(|w| w / sum).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn worked_values() {
        // Both positive: 0.6 + 0.4 (1 - 0.6) = 0.76.
        assert!(close(combine(0.6, 0.4), 0.76));
        // Both negative: -0.6 + -0.4 (1 - 0.6) = -0.76.
        assert!(close(combine(-0.6, -0.4), -0.76));
        // Mixed: (0.6 - 0.4) / (1 - 0.4) = 1/3.
        assert!(close(combine(0.6, -0.4), 1.0 / 3.0));
        assert!(close(combine(-0.6, 0.4), -1.0 / 3.0));
        // Certainty is absorbing on its own side.
        assert!(close(combine(1.0, 0.3), 1.0));
        assert!(close(combine(1.0, -0.3), 1.0));
        assert!(close(combine(-1.0, 0.3), -1.0));
        // Equal and opposite evidence cancels.
        assert!(close(combine(0.5, -0.5), 0.0));
        // Contradiction of certainties.
        assert_eq!(combine(1.0, -1.0), 0.0);
        // Zero is the identity.
        assert!(close(combine(0.0, 0.7), 0.7));
        assert!(close(combine(-0.7, 0.0), -0.7));
        // Three positives: 0.5, 0.5, 0.5 -> 0.75 -> 0.875.
        assert!(close(combine_all([0.5, 0.5, 0.5]).value, 0.875));
    }

    #[test]
    fn combine_all_splits_signs() {
        let b = combine_all([0.6, -0.4, 0.4]);
        assert!(close(b.positive, 0.76));
        assert!(close(b.negative, -0.4));
        assert!(close(b.value, (0.76 - 0.4) / (1.0 - 0.4)));
        assert_eq!(combine_all([]), Belief::NONE);
        let b = combine_all([-0.2]);
        assert!(close(b.value, -0.2));
    }

    #[test]
    fn softmax_worked_values() {
        // Equal beliefs share equally; the ineligible entry gets nothing.
        let p = softmax(&[Some(0.5), None, Some(0.5)], 4.0);
        assert!(close(p[0], 0.5) && close(p[1], 0.0) && close(p[2], 0.5));
        // Beliefs 1 and 0 with k = ln 3: weights 3 and 1.
        let p = softmax(&[Some(1.0), Some(0.0)], 3f64.ln());
        assert!(close(p[0], 0.75) && close(p[1], 0.25));
        // k = 0 ignores the beliefs.
        let p = softmax(&[Some(0.9), Some(-0.9), Some(0.1), Some(0.0)], 0.0);
        assert!(p.iter().all(|x| close(*x, 0.25)));
        assert_eq!(softmax(&[None, None], 4.0), vec![0.0, 0.0]);
        assert!(softmax(&[], 4.0).is_empty());
    }

    proptest! {
        #[test]
        fn softmax_is_a_distribution_ordered_as_the_beliefs(
            xs in proptest::collection::vec(proptest::option::weighted(0.8, -1.0f64..=1.0), 1..40),
            k in 0.0f64..50.0,
        ) {
            let p = softmax(&xs, k);
            prop_assert_eq!(p.len(), xs.len());
            let eligible: f64 = p.iter().zip(&xs).filter(|(_, b)| b.is_some()).map(|(p, _)| *p).sum();
            if xs.iter().any(Option::is_some) {
                prop_assert!((eligible - 1.0).abs() < 1e-9, "sum {}", eligible);
            }
            for (pi, bi) in p.iter().zip(&xs) {
                prop_assert!((0.0..=1.0).contains(pi));
                if bi.is_none() {
                    prop_assert_eq!(*pi, 0.0);
                }
            }
            // A higher belief never gets a lower probability.
            for (pa, ba) in p.iter().zip(&xs) {
                for (pb, bb) in p.iter().zip(&xs) {
                    if let (Some(a), Some(b)) = (ba, bb)
                        && a > b
                    {
                        prop_assert!(pa >= pb);
                    }
                }
            }
        }

        #[test]
        fn combination_stays_in_range_and_commutes(a in -1.0f64..=1.0, b in -1.0f64..=1.0) {
            let c = combine(a, b);
            prop_assert!((-1.0..=1.0).contains(&c));
            prop_assert!((c - combine(b, a)).abs() < 1e-12);
        }

        #[test]
        fn same_sign_is_associative(a in 0.0f64..=1.0, b in 0.0f64..=1.0, c in 0.0f64..=1.0) {
            prop_assert!((combine(combine(a, b), c) - combine(a, combine(b, c))).abs() < 1e-12);
            prop_assert!((combine(combine(-a, -b), -c) - combine(-a, combine(-b, -c))).abs() < 1e-12);
        }

        #[test]
        fn combine_all_ignores_order(mut xs in proptest::collection::vec(-1.0f64..=1.0, 0..8)) {
            let forward = combine_all(xs.iter().copied()).value;
            xs.reverse();
            prop_assert!((forward - combine_all(xs.iter().copied()).value).abs() < 1e-12);
        }

        #[test]
        fn more_positive_evidence_never_lowers_belief(a in 0.0f64..=1.0, b in 0.0f64..=1.0) {
            prop_assert!(combine(a, b) >= a.max(b) - 1e-12);
        }
    }
}
