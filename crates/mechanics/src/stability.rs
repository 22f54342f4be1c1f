//! Fearing's three conditions of a stable grasp (Fearing 1986, as Bhola Thapa's "Automatic
//! Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object" states
//! them), each checked with its figure, for a grip commanded to squeeze with a given force:
//!
//! 1. **equilibrium**: the net force and moment on the object of the contact forces and the load
//!    are zero. The forces are Kumar & Waldron's at the commanded squeeze
//!    ([`squeezed_distribution`]): the least-norm forces that balance the load plus the squeeze
//!    along the lines joining the contacts; the residual (N and N m) is what is left over;
//! 2. **friction cones**: every contact force lies inside its cone. The worst contact's
//!    utilisation of its exact limit (`|f_t| / (mu f_n)`, soft contacts the elliptic limit with
//!    torsion) and its margin `1 - utilisation`, and the angle from the force to the cone's edge
//!    `atan mu - atan(|f_t| / f_n)` (rad, the force alone);
//! 3. **force closure**, and the force reserve: the squeeze can grow to resist any added wrench.
//!    Force closure and eps_L1 come from the caller's quality report; the reserve is the hand's
//!    largest squeeze over the squeeze that is needed (the largest normal force of the optimal
//!    distribution, [`optimal_distribution`]): how many times the least holding squeeze the hand
//!    can still give.
//!
//! Beside them, both force distributions at their least squeeze (the optimal SOCP and Kumar &
//! Waldron's fast one) and the relative difference of their total normal force.

use nalgebra::Vector3;
use serde::Serialize;

use super::distribution::{
    DistributionComparison, DistributionProblem, DistributionStatus, distribute,
    squeezed_distribution,
};
use super::error::MechanicsError;

/// Condition 1.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Equilibrium {
    /// `|sum f_i + F_load|` (N).
    pub net_force: f64,
    /// `|sum (p_i - c) x f_i + tau_i n_i + M_load|` (N m).
    pub net_moment: f64,
    /// The load's magnitude (N), for scale.
    pub load: f64,
    /// `net_force / load` below 1e-6 (and the moment likewise, over load times the largest
    /// contact distance).
    pub holds: bool,
}

/// Condition 2.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConeCheck {
    /// The contact whose force is nearest its cone's edge.
    pub worst_contact: usize,
    /// Its utilisation of the exact limit (above 1: outside).
    pub utilisation: f64,
    /// `1 - utilisation`.
    pub margin: f64,
    /// `atan mu - atan(|f_t| / f_n)` (rad): the angle left to the cone's edge.
    pub angle_to_edge: f64,
    /// Every force inside its cone.
    pub holds: bool,
}

/// Condition 3.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClosureCheck {
    /// Whether the contacts are in force closure.
    pub force_closure: bool,
    /// Ferrari-Canny epsilon (L1) of the grasp.
    pub epsilon_l1: f64,
    /// The least squeeze per contact that holds the load (N): the largest normal force of the
    /// optimal distribution.
    pub needed: f64,
    /// The commanded squeeze per contact (N).
    pub commanded: f64,
    /// The hand's largest squeeze per contact (N).
    pub limit: f64,
    /// `limit / needed`: how many times the least holding squeeze the hand can give.
    pub reserve: Option<f64>,
    /// Force closure, and the hand can squeeze harder than needed.
    pub holds: bool,
}

/// Fearing's three conditions and the two distributions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FearingChecks {
    /// Condition 1 (none when the distribution failed).
    pub equilibrium: Option<Equilibrium>,
    /// Condition 2 (none when the distribution failed).
    pub friction_cones: Option<ConeCheck>,
    /// Condition 3.
    pub force_closure: ClosureCheck,
    /// The commanded forces (Kumar & Waldron at the commanded squeeze).
    pub commanded: super::distribution::Distribution,
    /// Both methods at their least squeeze.
    pub distributions: DistributionComparison,
}

/// What the caller knows of the grip besides its contacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripForces {
    /// Squeeze per contact the grip is commanded (N).
    pub commanded: f64,
    /// The hand's largest squeeze per contact (N).
    pub limit: f64,
    /// Whether the contacts are in force closure.
    pub force_closure: bool,
    /// Ferrari-Canny epsilon (L1) of the grasp.
    pub epsilon_l1: f64,
}

/// Relative tolerance of "zero" in the equilibrium check.
pub const EQUILIBRIUM_TOL: f64 = 1e-6;

/// Checks the three conditions for `problem` (contacts, centre and load) commanded with `grip`.
pub fn fearing_checks(
    problem: &DistributionProblem,
    grip: &GripForces,
) -> Result<FearingChecks, MechanicsError> {
    super::error::non_negative("commanded", grip.commanded)?;
    super::error::non_negative("limit", grip.limit)?;
    let n = problem.contacts.len();
    let commanded = squeezed_distribution(problem, grip.commanded * n as f64)?;
    let distributions = distribute(problem)?;
    let solved = commanded.status == DistributionStatus::Solved;
    let load = problem.external.force.norm();
    let reach = problem
        .contacts
        .iter()
        .map(|c| (c.point - problem.center).norm())
        .fold(0.0, f64::max);
    let equilibrium = solved.then(|| {
        let mut f = problem.external.force;
        let mut m = problem.external.torque;
        for (c, cf) in problem.contacts.iter().zip(&commanded.forces) {
            let force = Vector3::from(cf.force);
            let normal = c.normal.try_normalize(0.0).unwrap_or_else(Vector3::zeros);
            f += force;
            m += (c.point - problem.center).cross(&force) + normal * cf.torsion;
        }
        let scale = load.max(grip.commanded).max(f64::MIN_POSITIVE);
        Equilibrium {
            net_force: f.norm(),
            net_moment: m.norm(),
            load,
            holds: f.norm() <= EQUILIBRIUM_TOL * scale
                && m.norm() <= EQUILIBRIUM_TOL * scale * reach.max(f64::MIN_POSITIVE),
        }
    });
    // The worst contact: the first whose utilisation is within 1e-9 of the largest, so that
    // symmetric grips name the same contact whatever the last bits of the solve.
    let worst = commanded
        .forces
        .iter()
        .map(|f| f.utilisation)
        .fold(f64::NEG_INFINITY, f64::max);
    let friction_cones = if solved {
        commanded
            .forces
            .iter()
            .zip(&problem.contacts)
            .find(|(f, _)| f.utilisation >= worst - 1e-9 * worst.abs().max(1.0))
            .map(|(f, c)| {
                let angle = if f.normal > 0.0 {
                    f.tangential.atan2(f.normal)
                } else {
                    std::f64::consts::PI
                };
                ConeCheck {
                    worst_contact: f.index,
                    utilisation: f.utilisation,
                    margin: 1.0 - f.utilisation,
                    angle_to_edge: c.mu.atan() - angle,
                    holds: f.utilisation <= 1.0 + 1e-9,
                }
            })
    } else {
        None
    };
    let needed = if distributions.optimal.status == DistributionStatus::Solved {
        distributions.optimal.max_normal
    } else {
        f64::INFINITY
    };
    let reserve = (needed.is_finite() && needed > 0.0).then(|| grip.limit / needed);
    let force_closure = ClosureCheck {
        force_closure: grip.force_closure,
        epsilon_l1: grip.epsilon_l1,
        needed,
        commanded: grip.commanded,
        limit: grip.limit,
        reserve,
        holds: grip.force_closure && reserve.is_none_or(|r| r > 1.0) && needed.is_finite(),
    };
    Ok(FearingChecks {
        equilibrium,
        friction_cones,
        force_closure,
        commanded,
        distributions,
    })
}
