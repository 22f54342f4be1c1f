//! Two-finger force closure (Nguyen 1988) and a linear-programme check of force closure.
//!
//! Nguyen: two frictional point contacts hold a planar part in force closure iff the segment
//! joining them lies strictly inside both friction cones, i.e. the angle between each inward
//! normal and the direction to the other contact is below `atan mu`. In 3-D the same
//! "antipodal" condition is necessary, but two hard contacts cannot resist torque about the line
//! joining them (rank 5): force closure also needs soft fingers.
//!
//! The linear programme states force closure without any geometry: the origin is strictly
//! inside `conv{w_i}` iff the `w_i` have full rank and some convex combination with every weight
//! positive is zero; maximise the least weight `t` and compare with a tolerance. It cross-checks
//! the expanding-polytope solver and backs it up if that ever fails.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::Serialize;

use super::cone::friction_angle;
use super::contact::{contact_frame, planar_frame};
use super::error::MechanicsError;
use super::linalg::rank;
use super::wrench::WrenchSet;
use super::{Contact, PlanarContact};

/// The antipodal test of two contacts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NguyenTest {
    /// The open segment between the contacts lies strictly inside both cones.
    pub antipodal: bool,
    /// Angle (rad) between contact 1's inward normal and the direction to contact 2.
    pub angle1: f64,
    /// Angle (rad) between contact 2's inward normal and the direction to contact 1.
    pub angle2: f64,
    /// The cone half-angle `atan mu` (rad).
    pub friction_angle: f64,
    /// `friction_angle - max(angle1, angle2)`: how far inside (positive) or outside the cones.
    pub margin: f64,
}

fn nguyen(angle1: f64, angle2: f64, mu: f64) -> NguyenTest {
    let phi = friction_angle(mu);
    let margin = phi - angle1.max(angle2);
    NguyenTest {
        antipodal: margin > 1e-12,
        angle1,
        angle2,
        friction_angle: phi,
        margin,
    }
}

fn check_mu(mu: f64) -> Result<f64, MechanicsError> {
    super::error::non_negative("mu", mu)
}

/// The angles between the line joining two contacts (point, unit inward normal; both of one
/// dimension) and each contact's normal: at contact 0 towards contact 1, at contact 1 back.
fn contact_angles(
    c1: (&[f64], &[f64]),
    c2: (&[f64], &[f64]),
) -> Result<(f64, f64), MechanicsError> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let d: Vec<f64> = c2.0.iter().zip(c1.0).map(|(b, a)| b - a).collect();
    let len = dot(&d, &d).sqrt();
    if len <= 1e-12 * (1.0 + dot(c1.0, c1.0).sqrt()) {
        return Err(MechanicsError::contact(
            1,
            "point",
            "coincides with contact 0: the two-finger test needs distinct contacts",
        ));
    }
    let u: Vec<f64> = d.iter().map(|x| x / len).collect();
    let a1 = dot(&u, c1.1).clamp(-1.0, 1.0).acos();
    let a2 = (-dot(&u, c2.1)).clamp(-1.0, 1.0).acos();
    Ok((a1, a2))
}

/// Nguyen's test for a planar two-finger grasp: `antipodal` is force closure.
pub fn nguyen_planar(
    c1: &PlanarContact,
    c2: &PlanarContact,
    mu: f64,
) -> Result<NguyenTest, MechanicsError> {
    let mu = check_mu(mu)?;
    let f1 = planar_frame(0, c1)?;
    let f2 = planar_frame(1, c2)?;
    let (a1, a2) = contact_angles(
        (f1.point.coords.as_slice(), f1.normal.as_slice()),
        (f2.point.coords.as_slice(), f2.normal.as_slice()),
    )?;
    Ok(nguyen(a1, a2, mu))
}

/// Nguyen's antipodal test for a 3-D two-finger grasp. `antipodal` is force closure only for
/// soft fingers (with any torsion capacity); two hard contacts never are (rank 5).
pub fn nguyen_spatial(c1: &Contact, c2: &Contact, mu: f64) -> Result<NguyenTest, MechanicsError> {
    let mu = check_mu(mu)?;
    let f1 = contact_frame(0, c1)?;
    let f2 = contact_frame(1, c2)?;
    let (a1, a2) = contact_angles(
        (f1.point.coords.as_slice(), f1.normal.as_slice()),
        (f2.point.coords.as_slice(), f2.normal.as_slice()),
    )?;
    Ok(nguyen(a1, a2, mu))
}

/// The linear-programme verdict on force closure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LpClosure {
    /// Whether the wrenches positively span the wrench space (force closure).
    pub force_closure: bool,
    /// Rank of the wrenches.
    pub rank: usize,
    /// The largest least weight `t` of a zero convex combination (0 if none has all weights
    /// positive); force closure needs `t > LP_TOL` and full rank.
    pub least_weight: f64,
}

/// Least weight below which the LP does not count a combination as strictly positive.
pub const LP_TOL: f64 = 1e-7;

/// Force closure by linear programme (clarabel): see the module doc.
pub fn force_closure_lp<const D: usize>(set: &WrenchSet<D>) -> Result<LpClosure, MechanicsError> {
    let ws = set.wrenches();
    let n = ws.len();
    let r = rank(ws);
    if n == 0 {
        return Err(MechanicsError::NoContacts);
    }
    // Variables x = (lambda_1..lambda_n, t); minimise -t.
    let nv = n + 1;
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    let mut b = Vec::new();
    // Zero cone: W lambda = 0 (D rows), sum lambda = 1.
    for d in 0..D {
        for (j, w) in ws.iter().enumerate() {
            if w[d] != 0.0 {
                rows.push(d);
                cols.push(j);
                vals.push(w[d]);
            }
        }
        b.push(0.0);
    }
    for j in 0..n {
        rows.push(D);
        cols.push(j);
        vals.push(1.0);
    }
    b.push(1.0);
    // Non-negative cone: lambda_j - t >= 0, and 1 - t >= 0.
    for j in 0..n {
        let row = D + 1 + j;
        rows.push(row);
        cols.push(j);
        vals.push(-1.0);
        rows.push(row);
        cols.push(n);
        vals.push(1.0);
        b.push(0.0);
    }
    let last = D + 1 + n;
    rows.push(last);
    cols.push(n);
    vals.push(1.0);
    b.push(1.0);
    let m = last + 1;
    let a = CscMatrix::new_from_triplets(m, nv, rows, cols, vals);
    let p = CscMatrix::zeros((nv, nv));
    let mut q = vec![0.0; nv];
    q[n] = -1.0;
    let cones = [
        SupportedConeT::ZeroConeT(D + 1),
        SupportedConeT::NonnegativeConeT(n + 1),
    ];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| {
        MechanicsError::Numerical {
            method: "force-closure LP",
            message: e.to_string(),
        }
    })?;
    solver.solve();
    let t = match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            solver.solution.x.get(n).copied().unwrap_or(0.0)
        }
        // No convex combination is zero: the origin is outside the hull.
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => 0.0,
        other => {
            return Err(MechanicsError::Numerical {
                method: "force-closure LP",
                message: format!("clarabel ended with {other:?}"),
            });
        }
    };
    let t = t.max(0.0);
    Ok(LpClosure {
        force_closure: r == D && t > LP_TOL,
        rank: r,
        least_weight: t,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point2, Vector2};

    #[test]
    fn planar_pair_in_and_out_of_the_cones() {
        let c1 = PlanarContact::new(Point2::new(-1.0, 0.0), Vector2::new(1.0, 0.0));
        for (d, expect) in [(0.5, true), (1.0, false), (1.2, false)] {
            let c2 = PlanarContact::new(Point2::new(1.0, d), Vector2::new(-1.0, 0.0));
            let t = nguyen_planar(&c1, &c2, 0.5).unwrap();
            assert_eq!(t.antipodal, expect, "d = {d}: {t:?}");
        }
        assert!(nguyen_planar(&c1, &c1, 0.5).is_err());
        assert!(nguyen_planar(&c1, &c1, -1.0).is_err());
    }

    #[test]
    fn lp_agrees_on_simple_sets() {
        let square = WrenchSet::from_groups(vec![vec![
            Vector2::new(1.0, 0.0),
            Vector2::new(-1.0, 0.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.0, -1.0),
        ]]);
        assert!(force_closure_lp(&square).unwrap().force_closure);
        let half = WrenchSet::from_groups(vec![vec![
            Vector2::new(1.0, 0.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.0, -1.0),
        ]]);
        assert!(!force_closure_lp(&half).unwrap().force_closure);
    }
}
