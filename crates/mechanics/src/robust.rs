//! Robust quality (after Dex-Net's robust force closure and robust epsilon, Mahler et al. 2016):
//! the probability that a grasp stays in force closure when the contacts land a little off and
//! the friction is not what was assumed, estimated by Monte Carlo with a fixed seed.
//!
//! Noise model, per trial:
//! - **pose**: each contact independently: its point moves by a 3-D Gaussian (each axis
//!   `N(0, position_sigma^2)`), and its normal (with its tangent) turns by a rotation about a
//!   random axis in the contact's tangent plane whose rotation vector has both components
//!   `N(0, orientation_sigma^2)`, so the tilt angle is Rayleigh-distributed with that sigma. In
//!   the plane: the point moves by `N(0, sigma^2)` per axis and the normal turns by
//!   `N(0, orientation_sigma^2)`. The contacts move independently because a rigid motion of the
//!   whole grasp relative to the object cannot change force closure: moving all contacts and
//!   the reference point together maps the wrenches by an invertible linear map (and moving
//!   the reference point alone is one too), so only the contacts' errors relative to one
//!   another matter. Independent errors are what a finger landing off its planned spot, or a
//!   surface normal estimated from a mesh, produce;
//! - **friction**: one coefficient per trial, uniform in `mu (1 +- friction_spread)` (every
//!   contact is the same pad on the same material, as in Dex-Net's friction sampling).
//!
//! Determinism: the generator is xoshiro256** seeded through SplitMix64 (Blackman & Vigna), written
//! here (a dozen lines, no dependency) so the sequence can never change under a crate update;
//! Gaussians come from Box-Muller. Every call starts from the same seed, so two grips are
//! compared on the same noise draws (common random numbers) and the same input gives the same
//! figure byte for byte.
//!
//! The probability comes with a 95 % Wilson score interval; optionally the mean eps_L1 over the
//! trials (0 for a trial without force closure), Dex-Net's robust epsilon.

use nalgebra::{Point2, Point3, Rotation2, Rotation3, Vector2, Vector3};
use serde::Serialize;

use super::contact::contact_frame;
use super::error::MechanicsError;
use super::quality::{Norm, epsilon, is_force_closure};
use super::wrench::{PlanarQualityParams, QualityParams};
use super::wrench::{WrenchSet, planar_wrenches, primitive_wrenches};
use super::{Contact, PlanarContact};

/// The seed every robust estimate starts from.
pub const SEED: u64 = 0x5eed_0f9a_5b5e_ed00;

/// Trials at most (a cap on the work a request may ask for).
pub const MAX_SAMPLES: usize = 100_000;

/// The noise of a robust estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustParams {
    /// Monte Carlo trials, 1..=[`MAX_SAMPLES`].
    pub samples: usize,
    /// Standard deviation of each coordinate of a contact point's error (length units of the
    /// contacts, metres in the planner).
    pub position_sigma: f64,
    /// Standard deviation of each component of a normal's tilt (rad).
    pub orientation_sigma: f64,
    /// Half-width of the uniform friction noise, relative to mu (0.2: mu +- 20 %), in [0, 1).
    pub friction_spread: f64,
    /// Also the mean eps_L1 over the trials (about twice the cost of the closure test alone).
    pub with_epsilon: bool,
    /// Seed of the noise (the same seed gives the same estimate).
    pub seed: u64,
}

impl Default for RobustParams {
    /// The figures of issue 18: 2 mm, 3 deg, mu +- 20 %, 200 trials, no robust epsilon.
    fn default() -> Self {
        RobustParams {
            samples: 200,
            position_sigma: 0.002,
            orientation_sigma: 3f64.to_radians(),
            friction_spread: 0.2,
            with_epsilon: false,
            seed: SEED,
        }
    }
}

/// A robust estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobustReport {
    /// Trials, and those in force closure.
    pub samples: usize,
    /// Trials in force closure.
    pub force_closure: usize,
    /// `force_closure / samples`.
    pub probability: f64,
    /// 95 % Wilson score interval of the probability.
    pub interval: [f64; 2],
    /// Mean eps_L1 over the trials (0 for a trial without force closure), when asked for.
    pub epsilon_mean: Option<f64>,
    /// The noise, echoed.
    pub position_sigma: f64,
    /// Normal tilt noise, echoed (rad).
    pub orientation_sigma: f64,
    /// Friction noise, echoed.
    pub friction_spread: f64,
    /// `uniform`: how the friction was drawn.
    pub friction_noise: &'static str,
    /// Seed of the noise, echoed.
    pub seed: u64,
}

/// xoshiro256** (Blackman & Vigna 2018), seeded by SplitMix64.
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
    /// The second Gaussian of the last Box-Muller pair.
    spare: Option<f64>,
}

impl Rng {
    /// A generator seeded through SplitMix64 (the seeding its authors recommend).
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Rng {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    /// The next 64 random bits (xoshiro256**).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let out = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// Uniform in [0, 1), 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller; both values of a pair are used).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // 1 - u lies in (0, 1]: the logarithm is finite.
        let r = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        let t = std::f64::consts::TAU * self.uniform();
        self.spare = Some(r * t.sin());
        r * t.cos()
    }
}

fn check(robust: &RobustParams) -> Result<(), MechanicsError> {
    if !(1..=MAX_SAMPLES).contains(&robust.samples) {
        return Err(MechanicsError::parameter(
            "samples",
            format!(
                "must be between 1 and {MAX_SAMPLES}, got {}",
                robust.samples
            ),
        ));
    }
    super::error::non_negative("position_sigma", robust.position_sigma)?;
    super::error::non_negative("orientation_sigma", robust.orientation_sigma)?;
    let f = super::error::non_negative("friction_spread", robust.friction_spread)?;
    if f >= 1.0 {
        return Err(MechanicsError::parameter(
            "friction_spread",
            format!("must be below 1 (mu would reach 0), got {f}"),
        ));
    }
    Ok(())
}

/// 95 % Wilson score interval of `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    const Z: f64 = 1.959_963_984_540_054;
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z * Z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    // At k = 0 or k = n the interval's end is exactly 0 or 1 in exact arithmetic; rounding
    // would print 0.9999999999999999 for a grip that held every trial.
    let lo = if k == 0.0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    [lo, hi]
}

/// Whether one trial's wrenches are in force closure, with its epsilon when asked for (0 when
/// not): a trial counts as closed when epsilon is positive, or by the faster closure test.
fn trial_closure<const D: usize>(set: &WrenchSet<D>, with_epsilon: bool) -> Option<f64> {
    if with_epsilon {
        let e = epsilon(set, Norm::L1);
        (e > 0.0).then_some(e)
    } else {
        is_force_closure(set).then_some(0.0)
    }
}

/// The Monte Carlo loop both dimensions share: each trial draws its friction (about `mu`) and
/// then, through `draw`, its perturbed contacts, and counts when their `wrenches` close. A trial
/// the solvers reject (a tilt cannot make a normal zero) counts as no closure.
fn trials<C, const D: usize>(
    robust: &RobustParams,
    mu: f64,
    contacts: usize,
    mut draw: impl FnMut(&mut Rng, &mut Vec<C>),
    wrenches: impl Fn(&[C], f64) -> Result<WrenchSet<D>, MechanicsError>,
) -> RobustReport {
    let mut rng = Rng::new(robust.seed);
    let mut closed = 0;
    let mut eps_sum = 0.0;
    let mut trial = Vec::with_capacity(contacts);
    for _ in 0..robust.samples {
        let mu = mu * (1.0 + robust.friction_spread * (2.0 * rng.uniform() - 1.0));
        trial.clear();
        draw(&mut rng, &mut trial);
        let Ok(set) = wrenches(&trial, mu) else {
            continue;
        };
        if let Some(e) = trial_closure(&set, robust.with_epsilon) {
            closed += 1;
            eps_sum += e;
        }
    }
    finish(robust, closed, eps_sum)
}

fn finish(robust: &RobustParams, closed: usize, eps_sum: f64) -> RobustReport {
    let n = robust.samples;
    RobustReport {
        samples: n,
        force_closure: closed,
        probability: closed as f64 / n as f64,
        interval: wilson(closed, n),
        epsilon_mean: robust.with_epsilon.then(|| eps_sum / n as f64),
        position_sigma: robust.position_sigma,
        orientation_sigma: robust.orientation_sigma,
        friction_spread: robust.friction_spread,
        friction_noise: "uniform",
        seed: robust.seed,
    }
}

/// The robust quality of a 3-D grasp under `params`' conventions (see the module doc).
pub fn robust_quality(
    contacts: &[Contact],
    params: &QualityParams,
    robust: &RobustParams,
) -> Result<RobustReport, MechanicsError> {
    check(robust)?;
    // Validates everything once, so a trial cannot fail on the user's input.
    primitive_wrenches(contacts, params)?;
    let frames = contacts
        .iter()
        .enumerate()
        .map(|(i, c)| contact_frame(i, c))
        .collect::<Result<Vec<_>, _>>()?;
    let draw = |rng: &mut Rng, trial: &mut Vec<Contact>| {
        for f in &frames {
            let dp = Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian())
                * robust.position_sigma;
            let axis = (f.t1 * rng.gaussian() + f.t2 * rng.gaussian()) * robust.orientation_sigma;
            let turn = Rotation3::new(axis);
            trial.push(Contact {
                point: Point3::from(f.point.coords + dp),
                normal: turn * f.normal,
                tangent: Some(turn * f.t1),
            });
        }
    };
    let wrenches = |trial: &[Contact], mu: f64| {
        let p = QualityParams {
            mu,
            ..params.clone()
        };
        primitive_wrenches(trial, &p)
    };
    Ok(trials(robust, params.mu, contacts.len(), draw, wrenches))
}

/// The robust quality of a planar grasp (see the module doc).
pub fn robust_quality_planar(
    contacts: &[PlanarContact],
    params: &PlanarQualityParams,
    robust: &RobustParams,
) -> Result<RobustReport, MechanicsError> {
    check(robust)?;
    planar_wrenches(contacts, params)?;
    let draw = |rng: &mut Rng, trial: &mut Vec<PlanarContact>| {
        for c in contacts {
            let dp = Vector2::new(rng.gaussian(), rng.gaussian()) * robust.position_sigma;
            let turn = Rotation2::new(rng.gaussian() * robust.orientation_sigma);
            trial.push(PlanarContact::new(
                Point2::from(c.point.coords + dp),
                turn * c.normal,
            ));
        }
    };
    let wrenches = |trial: &[PlanarContact], mu: f64| {
        let p = PlanarQualityParams {
            mu,
            ..params.clone()
        };
        planar_wrenches(trial, &p)
    };
    Ok(trials(robust, params.mu, contacts.len(), draw, wrenches))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_fixed() {
        // SplitMix64's first output for seed 0 is the published 0xe220a8397b1dcdaf.
        let mut x = 0u64;
        x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        assert_eq!(z ^ (z >> 31), 0xe220_a839_7b1d_cdaf);
        let a: Vec<u64> = {
            let mut r = Rng::new(7);
            (0..4).map(|_| r.next_u64()).collect()
        };
        let b: Vec<u64> = {
            let mut r = Rng::new(7);
            (0..4).map(|_| r.next_u64()).collect()
        };
        assert_eq!(a, b);
        assert_ne!(Rng::new(8).next_u64(), a[0]);
    }

    #[test]
    fn gaussians_have_unit_variance() {
        let mut r = Rng::new(SEED);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
        let u: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
        assert!(u.iter().all(|x| (0.0..1.0).contains(x)));
    }

    #[test]
    fn wilson_interval() {
        let [lo, hi] = wilson(50, 100);
        assert!(
            (lo - 0.4038).abs() < 1e-4 && (hi - 0.5962).abs() < 1e-4,
            "{lo} {hi}"
        );
        assert_eq!(wilson(0, 10)[0], 0.0);
        assert_eq!(wilson(10, 10)[1], 1.0);
    }

    #[test]
    fn bad_noise_is_refused() {
        let c = [
            PlanarContact::new(Point2::new(1.0, 0.0), Vector2::new(-1.0, 0.0)),
            PlanarContact::new(Point2::new(-1.0, 0.0), Vector2::new(1.0, 0.0)),
        ];
        let p = PlanarQualityParams::default();
        for bad in [
            RobustParams {
                samples: 0,
                ..RobustParams::default()
            },
            RobustParams {
                friction_spread: 1.0,
                ..RobustParams::default()
            },
            RobustParams {
                position_sigma: f64::NAN,
                ..RobustParams::default()
            },
        ] {
            assert!(robust_quality_planar(&c, &p, &bad).is_err(), "{bad:?}");
        }
    }
}
