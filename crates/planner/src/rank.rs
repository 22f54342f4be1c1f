//! Step 2's ranking: a weighted sum of criteria, each mapped to 0..1 (higher is better), printed
//! term by term. The weights are planner.weight_* (rules set them per task; 1 by default).
//!
//! | term           | value                                   | raw criterion                |
//! |----------------|-----------------------------------------|------------------------------|
//! | `force`        | 1 - F / F_limit                         | squeeze per finger (N)       |
//! | `com_distance` | 1 - d / r (r: the object's largest      | grip point to centre of mass |
//! |                | radius about its centre of mass)        | (m)                          |
//! | `contact_area` | A / A_pad, at most 1                    | smallest contact patch (m^2) |
//! | `epsilon`      | eps_L1 / [`EPSILON_FULL`], at most 1     | Ferrari-Canny eps_L1         |
//! | `twist`        | atan(L / w) / 45 deg, at most 1          | extra opening to twist (m)   |
//! | `slip`         | cone margin / atan mu (two pads only)   | cone margin (rad)            |
//! | `robust`       | P(force closure) under noise            | the same probability         |
//!
//! The `robust` term ([`with_robust`]) is added after the first ranking, to the clear grips
//! only (a Monte Carlo estimate is too dear for every candidate); its weight,
//! planner.weight_robust, is 0 unless a rule sets it.

use super::result::{Score, ScoreTerm, Weights};

/// Epsilon (L1) that earns the whole `epsilon` term: a good two-soft-finger grip on a compact
/// part reaches about this (engineering judgement from the shipped examples).
pub const EPSILON_FULL: f64 = 0.1;

/// The raw criteria of one grip.
#[derive(Clone, Copy, Debug)]
pub struct Criteria {
    /// The squeeze per finger the grip needs (N).
    pub force: f64,
    /// The hand's limit per finger (N).
    pub force_limit: f64,
    /// The design load's moment arm about the grip point (m).
    pub com_distance: f64,
    /// The object's largest radius about its centre of mass (m), the distance scale.
    pub radius: f64,
    /// The contact patch's area (m^2).
    pub contact_area: f64,
    /// The pad's area (m^2).
    pub pad_area: f64,
    /// Ferrari-Canny eps_L1 (or its upper bound while unexamined).
    pub epsilon_l1: f64,
    /// (extra opening, critical angle) of twisting; `None` for three contacts.
    pub twist: Option<(f64, f64)>,
    /// (cone margin, friction angle); `None` for three contacts.
    pub slip: Option<(f64, f64)>,
}

fn unit(x: f64) -> f64 {
    if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) }
}

/// The weighted score of a grip.
pub fn score(c: &Criteria, w: &Weights) -> Score {
    let mut raw: Vec<(&'static str, f64, f64, f64, &'static str)> = vec![
        (
            "force",
            w.force,
            unit(1.0 - c.force / c.force_limit.max(f64::MIN_POSITIVE)),
            c.force,
            "N",
        ),
        (
            "com_distance",
            w.com_distance,
            unit(1.0 - c.com_distance / c.radius.max(f64::MIN_POSITIVE)),
            c.com_distance,
            "m",
        ),
        (
            "contact_area",
            w.contact_area,
            unit(c.contact_area / c.pad_area.max(f64::MIN_POSITIVE)),
            c.contact_area,
            "m^2",
        ),
        (
            "epsilon",
            w.epsilon,
            unit(c.epsilon_l1 / EPSILON_FULL),
            c.epsilon_l1,
            "",
        ),
    ];
    if let Some((extra, angle)) = c.twist {
        raw.push((
            "twist",
            w.twist,
            unit(angle / std::f64::consts::FRAC_PI_4),
            extra,
            "m",
        ));
    }
    if let Some((margin, phi)) = c.slip {
        let v = if phi > 0.0 { unit(margin / phi) } else { 0.0 };
        raw.push(("slip", w.slip, v, margin, "rad"));
    }
    let sum: f64 = raw.iter().map(|t| t.1).sum();
    let terms: Vec<ScoreTerm> = raw
        .into_iter()
        .map(|(name, weight, value, raw, unit)| ScoreTerm {
            name,
            weight,
            value,
            contribution: if sum > 0.0 { weight * value / sum } else { 0.0 },
            raw,
            unit,
        })
        .collect();
    Score {
        total: terms.iter().map(|t| t.contribution).sum(),
        terms,
    }
}

/// The score with the `robust` term added: `probability` of force closure under noise (already
/// 0..1), weighted by planner.weight_robust, every contribution renormalised over the new sum
/// of weights. The robust figure is a Monte Carlo estimate, so it is made only for the few
/// clear grips after the first ranking (see [`super::evaluate::robust_of`]); a grip without it
/// (`None`) gets the term at 0.
pub fn with_robust(score: &Score, probability: Option<f64>, weight: f64) -> Score {
    let mut terms: Vec<ScoreTerm> = score
        .terms
        .iter()
        .filter(|t| t.name != "robust")
        .cloned()
        .collect();
    terms.push(ScoreTerm {
        name: "robust",
        weight,
        value: unit(probability.unwrap_or(0.0)),
        contribution: 0.0,
        raw: probability.unwrap_or(0.0),
        unit: "",
    });
    let sum: f64 = terms.iter().map(|t| t.weight).sum();
    for t in &mut terms {
        t.contribution = if sum > 0.0 {
            t.weight * t.value / sum
        } else {
            0.0
        };
    }
    Score {
        total: terms.iter().map(|t| t.contribution).sum(),
        terms,
    }
}
