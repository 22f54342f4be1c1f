//! Grasp quality: rank, force closure, Ferrari-Canny epsilon in L1 and L-infinity, and the
//! distance from the origin to the wrench hull.
//!
//! Method (no hull is ever enumerated):
//! 1. The rank of the primitive wrenches by SVD (singular values above `1e-9` of the largest).
//!    Rank below the dimension: not force-closure, epsilon 0.
//! 2. The expanding polytope ([`epa`](super::epa)) on the L1 set `conv{w_ij}` gives force closure
//!    (the origin strictly inside) and `epsilon_l1`, the distance from the origin to the nearest
//!    facet.
//! 3. The same solver on the L-infinity set, whose support function is separable over contacts
//!    ([`support_function`](super::support_function)), gives `epsilon_linf`.
//! 4. Not force-closure: Wolfe's min-norm point ([`minnorm`](super::minnorm)) gives the distance
//!    from the origin to the L1 hull (0 when the origin is on its boundary).
//!
//! All tolerances are relative to the largest primitive wrench; epsilon is exact to within
//! `1e-10` of it. Force closure needs the hull to clear the origin by more than `1e-9` of it.
//! Values depend on the cone edges (their number and orientation), the torque scale and the
//! reference point: reports carry those conventions.

use nalgebra::SVector;
use serde::Serialize;

use super::epa::{EpaOutcome, EpaSettings, Goal, expand};
use super::error::MechanicsError;
use super::linalg::{canonical_sign, rank, weakest_direction};
use super::minnorm::min_norm_point;
use super::support_function::{ConvexHullSupport, MinkowskiSupport};
use super::wrench::{
    PlanarQualityParams, QualityParams, WrenchSet, planar_wrenches, primitive_wrenches,
};
use super::{Contact, PlanarContact};

/// How the solvers ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverInfo {
    /// `converged`, or `failed` (a cap or rounding stopped a solver: see `message`; epsilon is
    /// then a lower bound and force closure comes from a linear programme).
    pub status: &'static str,
    /// Support queries of the L1 expansion.
    pub l1_iterations: usize,
    /// Support queries of the L-infinity expansion (0 when not computed).
    pub linf_iterations: usize,
    /// Absolute tolerance on epsilon (wrench units).
    pub tolerance: f64,
    /// What went wrong, if anything.
    pub message: Option<String>,
}

/// The quality of one grasp.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QualityReport {
    /// The origin lies strictly inside the convex hull of the primitive wrenches.
    pub force_closure: bool,
    /// Rank of the primitive wrenches (6 needed in 3-D, 3 in the plane).
    pub rank: usize,
    /// Ferrari-Canny epsilon with the sum of normal forces bounded by 1 (0 unless force closure).
    pub epsilon_l1: f64,
    /// Ferrari-Canny epsilon with each normal force bounded by 1 (0 unless force closure).
    pub epsilon_linf: f64,
    /// Distance from the origin to the L1 wrench hull (0 when the origin is in the hull).
    pub distance_to_hull: f64,
    /// Wrench-space dimension: 6 (spatial) or 3 (planar).
    pub dimension: usize,
    /// Number of primitive wrenches.
    pub wrench_count: usize,
    /// Force closure only: the unit external wrench (scaled coordinates `[f; lambda tau]`) the
    /// grasp resists least; it resists `epsilon_l1` of it per unit of total normal force.
    pub weakest_wrench: Option<Vec<f64>>,
    /// Not force closure: a unit external wrench (scaled coordinates) the contacts cannot
    /// balance at any force; with rank below the dimension its opposite is not balanced either.
    pub unresisted_wrench: Option<Vec<f64>>,
    /// Solver details.
    pub solver: SolverInfo,
}

/// Which Ferrari-Canny norm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Norm {
    /// Sum of normal forces bounded.
    L1,
    /// Each normal force bounded.
    LInf,
}

fn to_vec<const D: usize>(v: &SVector<f64, D>) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The full quality report of a grasp given by its primitive wrenches (any dimension).
pub fn analyse<const D: usize>(set: &WrenchSet<D>) -> QualityReport {
    let ws = set.wrenches();
    let settings = EpaSettings::default();
    let l1 = ConvexHullSupport::new(ws);
    let scale = {
        use super::support_function::SupportFunction;
        l1.scale()
    };
    let tol_in = settings.closure_tol * scale;
    let mut report = QualityReport {
        force_closure: false,
        rank: rank(ws),
        epsilon_l1: 0.0,
        epsilon_linf: 0.0,
        distance_to_hull: 0.0,
        dimension: D,
        wrench_count: ws.len(),
        weakest_wrench: None,
        unresisted_wrench: None,
        solver: SolverInfo {
            status: "converged",
            l1_iterations: 0,
            linf_iterations: 0,
            tolerance: settings.convergence_tol * scale,
            message: None,
        },
    };
    let outside = |report: &mut QualityReport, unresisted: SVector<f64, D>| {
        report.distance_to_hull = min_norm_point(ws).map_or(0.0, |m| m.distance);
        report.unresisted_wrench = Some(to_vec(&unresisted));
    };
    if ws.is_empty() {
        return report;
    }
    if report.rank < D {
        outside(&mut report, weakest_direction(ws));
        return report;
    }
    match expand(&l1, Goal::Epsilon, &settings) {
        EpaOutcome::Interior {
            lower,
            direction,
            iterations,
            ..
        } => {
            report.solver.l1_iterations = iterations;
            if lower > tol_in {
                report.force_closure = true;
                report.epsilon_l1 = lower;
                report.weakest_wrench = Some(to_vec(&-direction));
                linf(set, lower, &settings, &mut report);
            } else {
                // On the boundary within the tolerance.
                report.unresisted_wrench = Some(to_vec(&-direction));
            }
        }
        EpaOutcome::NotInterior {
            direction,
            iterations,
            ..
        } => {
            report.solver.l1_iterations = iterations;
            outside(&mut report, -direction);
        }
        EpaOutcome::Degenerate { iterations } => {
            report.solver.l1_iterations = iterations;
            outside(&mut report, canonical_sign(weakest_direction(ws)));
        }
        EpaOutcome::Failed {
            reason,
            lower,
            iterations,
            ..
        } => {
            report.solver.l1_iterations = iterations;
            report.solver.status = "failed";
            report.solver.message = Some(format!("L1 expansion: {reason}"));
            let lp = super::closure::force_closure_lp(set);
            report.force_closure = lp.as_ref().is_ok_and(|r| r.force_closure);
            if report.force_closure {
                report.epsilon_l1 = lower;
                report.epsilon_linf = lower;
            } else {
                report.distance_to_hull = min_norm_point(ws).map_or(0.0, |m| m.distance);
            }
        }
    }
    report
}

fn linf<const D: usize>(
    set: &WrenchSet<D>,
    eps_l1: f64,
    settings: &EpaSettings,
    report: &mut QualityReport,
) {
    match expand(&MinkowskiSupport::new(set), Goal::Epsilon, settings) {
        EpaOutcome::Interior {
            lower, iterations, ..
        } => {
            report.solver.linf_iterations = iterations;
            // The L-infinity set contains the L1 set: never report less.
            report.epsilon_linf = lower.max(eps_l1);
        }
        EpaOutcome::Failed {
            reason,
            lower,
            iterations,
            ..
        } => {
            report.solver.linf_iterations = iterations;
            report.solver.status = "failed";
            report.solver.message = Some(format!("L-infinity expansion: {reason}"));
            report.epsilon_linf = lower.max(eps_l1);
        }
        EpaOutcome::NotInterior { iterations, .. } | EpaOutcome::Degenerate { iterations } => {
            // Impossible in exact arithmetic (the set contains the L1 set): keep the bound.
            report.solver.linf_iterations = iterations;
            report.epsilon_linf = eps_l1;
        }
    }
}

/// Epsilon of a wrench set in one norm (0 unless force closure). The fast path for callers that
/// need one number.
pub fn epsilon<const D: usize>(set: &WrenchSet<D>, norm: Norm) -> f64 {
    let settings = EpaSettings::default();
    let l1 = ConvexHullSupport::new(set.wrenches());
    let tol_in = settings.closure_tol * {
        use super::support_function::SupportFunction;
        l1.scale()
    };
    let outcome = match norm {
        Norm::L1 => expand(&l1, Goal::Epsilon, &settings),
        Norm::LInf => {
            if !is_force_closure(set) {
                return 0.0;
            }
            expand(&MinkowskiSupport::new(set), Goal::Epsilon, &settings)
        }
    };
    match outcome {
        EpaOutcome::Interior { lower, .. } if lower > tol_in || norm == Norm::LInf => lower,
        EpaOutcome::Failed { lower, .. } => lower,
        _ => 0.0,
    }
}

/// Force closure of a wrench set: the origin strictly inside the L1 hull (same rule as
/// [`analyse`], but it stops as soon as that is established).
pub fn is_force_closure<const D: usize>(set: &WrenchSet<D>) -> bool {
    let settings = EpaSettings::default();
    let l1 = ConvexHullSupport::new(set.wrenches());
    match expand(&l1, Goal::Containment, &settings) {
        EpaOutcome::Interior { lower, .. } => {
            let tol_in = settings.closure_tol * {
                use super::support_function::SupportFunction;
                l1.scale()
            };
            lower > tol_in
        }
        EpaOutcome::Failed { .. } => {
            super::closure::force_closure_lp(set).is_ok_and(|r| r.force_closure)
        }
        _ => false,
    }
}

/// The quality of a 3-D grasp.
pub fn quality(
    contacts: &[Contact],
    params: &QualityParams,
) -> Result<QualityReport, MechanicsError> {
    Ok(analyse(&primitive_wrenches(contacts, params)?))
}

/// The quality of a planar grasp.
pub fn quality_planar(
    contacts: &[PlanarContact],
    params: &PlanarQualityParams,
) -> Result<QualityReport, MechanicsError> {
    Ok(analyse(&planar_wrenches(contacts, params)?))
}

/// Force closure of a 3-D grasp.
pub fn force_closure(contacts: &[Contact], params: &QualityParams) -> Result<bool, MechanicsError> {
    Ok(is_force_closure(&primitive_wrenches(contacts, params)?))
}

/// Force closure of a planar grasp.
pub fn force_closure_planar(
    contacts: &[PlanarContact],
    params: &PlanarQualityParams,
) -> Result<bool, MechanicsError> {
    Ok(is_force_closure(&planar_wrenches(contacts, params)?))
}
