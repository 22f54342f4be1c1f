//! Contact forces that hold an object against an external wrench (Kumar & Waldron, IEEE Trans.
//! Robotics & Automation 5(4), 1989).
//!
//! Statics: `sum_i G_i x_i + w_ext = 0`, where contact `i` at `p_i` (inward normal `n`,
//! tangents `t1`, `t2`) transmits `x_i = (f_n, f_t1, f_t2[, tau])` and
//! `G_i x_i = [f ; (p_i - c) x f + tau n]` with `f = f_n n + f_t1 t1 + f_t2 t2`. Physical units:
//! newtons, metres, torques about `c` (no torque scale here).
//!
//! - **Optimal** ([`optimal_distribution`]): least total (or largest) normal force with every
//!   force in its *exact* cone, a second-order cone programme solved with clarabel:
//!   `(mu f_n, f_t) in SOC(3)` (hard), `(f_n, f_t / mu, tau / gamma) in SOC(4)` (soft, the
//!   elliptic limit surface of [`contact`](super::contact)), `f_n >= 0` (frictionless), and
//!   `f_n <= max_normal` when given.
//! - **Fast** ([`fast_distribution`], Kumar & Waldron's sub-optimal method): the minimum-norm
//!   forces that balance the load (pseudo-inverse of the grasp matrix), plus interaction forces
//!   along the lines joining each pair of frictional contacts (equal and opposite, so they add no
//!   net wrench). Here every pair gets the same unit squeeze, scaled by one factor `s`, and `s`
//!   is the least value that puts every force in its cone: each cone condition is a quadratic in
//!   `s`, so the feasible `s` are found exactly from the roots. Frictionless contacts carry only
//!   their share of the balancing forces. It can fail where the optimum exists (the squeeze
//!   pattern is fixed), which it reports.
//!
//! Both return a typed status: an infeasible problem is a result, not an error.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector, Point3, Vector3};
use serde::Serialize;

use super::cone::{cone_utilisation, soft_utilisation};
use super::contact::{Contact, ContactFrame, ContactModel, contact_frame, torsion_coefficient};
use super::error::MechanicsError;

/// One contact of a force-distribution problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceContact {
    /// The contact point.
    pub point: Point3<f64>,
    /// Inward normal (normalised on use).
    pub normal: Vector3<f64>,
    /// Coulomb friction coefficient (>= 0).
    pub mu: f64,
    /// How the contact transmits force.
    pub model: ContactModel,
    /// Patch radius (m), needed for soft contacts.
    pub patch_radius: Option<f64>,
}

/// A wrench applied to the object (e.g. its weight), torque about the problem's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Torque about the centre (N m).
    pub torque: Vector3<f64>,
}

impl ExternalWrench {
    /// The wrench the contacts must supply to balance this one: its negation, force then
    /// torque.
    fn balancing(&self) -> [f64; 6] {
        let (f, t) = (self.force, self.torque);
        [-f.x, -f.y, -f.z, -t.x, -t.y, -t.z]
    }

    /// The weight of a mass `m` (kg) at the centre, gravity along `-z`.
    pub fn weight(mass: f64) -> ExternalWrench {
        ExternalWrench {
            force: Vector3::new(0.0, 0.0, -mass * units::GRAVITY),
            torque: Vector3::zeros(),
        }
    }
}

/// What the optimum minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The sum of the normal forces.
    #[default]
    TotalNormal,
    /// The largest normal force.
    MaxNormal,
}

/// A force-distribution problem.
#[derive(Clone, Debug, PartialEq)]
pub struct DistributionProblem {
    /// The contacts that share the load.
    pub contacts: Vec<ForceContact>,
    /// Reference point of the torques (usually the centre of mass).
    pub center: Point3<f64>,
    /// The wrench the contacts must balance.
    pub external: ExternalWrench,
    /// Upper bound on each normal force (N).
    pub max_normal: Option<f64>,
    /// What the distribution minimises.
    pub objective: Objective,
}

/// How a method ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DistributionStatus {
    /// Forces found.
    Solved,
    /// No forces satisfy the constraints (for the fast method: none of its form).
    Infeasible,
    /// The solver did not finish (see the message).
    Failed,
}

/// The force at one contact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactForce {
    /// Index of the contact in the problem.
    pub index: usize,
    /// Force on the object (N), world frame.
    pub force: [f64; 3],
    /// Torsion about the normal (N m), soft contacts.
    pub torsion: f64,
    /// Normal component (N).
    pub normal: f64,
    /// Magnitude of the tangential component (N).
    pub tangential: f64,
    /// Share of the exact friction limit used: 0 on the axis, 1 on the cone (soft: ellipse);
    /// 0 for a force below [`NEGLIGIBLE`] of the largest contact force.
    pub utilisation: f64,
}

/// The result of one method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Distribution {
    /// `socp` or `kumar_waldron`.
    pub method: &'static str,
    /// Whether the method found a distribution.
    pub status: DistributionStatus,
    /// Why not, when it did not.
    pub message: Option<String>,
    /// Per contact (empty unless solved).
    pub forces: Vec<ContactForce>,
    /// Sum of normal forces (N).
    pub total_normal: f64,
    /// Largest normal force (N).
    pub max_normal: f64,
    /// The objective's value (total or max normal force).
    pub objective: f64,
    /// `|sum_i G_i x_i + w_ext|`: how well the forces balance the load.
    pub residual: f64,
    /// The fast method's squeeze factor `s` (N per unit pair squeeze).
    pub squeeze: Option<f64>,
}

impl Distribution {
    fn unsolved(method: &'static str, status: DistributionStatus, message: String) -> Self {
        Distribution {
            method,
            status,
            message: Some(message),
            forces: Vec::new(),
            total_normal: 0.0,
            max_normal: 0.0,
            objective: 0.0,
            residual: 0.0,
            squeeze: None,
        }
    }
}

/// Both methods and how far the fast one is from the optimum.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DistributionComparison {
    /// The optimal distribution (second-order cone programme).
    pub optimal: Distribution,
    /// Kumar & Waldron's fast distribution.
    pub fast: Distribution,
    /// `fast.objective - optimal.objective` (N) when both are solved.
    pub gap: Option<f64>,
    /// `gap / optimal.objective` when both are solved and the optimum is positive.
    pub relative_gap: Option<f64>,
}

/// A validated contact: frame, friction, torsion coefficient.
struct Prepared {
    frame: ContactFrame,
    mu: f64,
    model: ContactModel,
    gamma: f64,
}

impl Prepared {
    /// Local unknowns: `f_n` (+ `f_t1, f_t2`) (+ `tau`).
    fn unknowns(&self) -> usize {
        match self.model {
            ContactModel::Frictionless => 1,
            ContactModel::Hard => 3,
            ContactModel::Soft => 4,
        }
    }
}

fn prepare(problem: &DistributionProblem) -> Result<Vec<Prepared>, MechanicsError> {
    if problem.contacts.is_empty() {
        return Err(MechanicsError::NoContacts);
    }
    if !problem.center.coords.iter().all(|v| v.is_finite()) {
        return Err(MechanicsError::parameter(
            "center",
            "coordinates must be finite numbers",
        ));
    }
    let e = &problem.external;
    if !e.force.iter().chain(e.torque.iter()).all(|v| v.is_finite()) {
        return Err(MechanicsError::parameter(
            "external",
            "components must be finite numbers",
        ));
    }
    if let Some(m) = problem.max_normal {
        super::error::positive("max_normal", m)?;
    }
    problem
        .contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let frame = contact_frame(i, &Contact::new(c.point, c.normal))?;
            if !(c.mu.is_finite() && c.mu >= 0.0) {
                return Err(MechanicsError::contact(
                    i,
                    "mu",
                    format!("must be >= 0, got {}", c.mu),
                ));
            }
            let mut model = c.model;
            let mut gamma = 0.0;
            if model == ContactModel::Soft {
                let a = c.patch_radius.ok_or_else(|| {
                    MechanicsError::contact(
                        i,
                        "patch_radius",
                        "a soft contact needs its patch radius",
                    )
                })?;
                if !(a.is_finite() && a > 0.0) {
                    return Err(MechanicsError::contact(
                        i,
                        "patch_radius",
                        format!("must be > 0, got {a}"),
                    ));
                }
                gamma = torsion_coefficient(c.mu, a);
            }
            // Without friction every model is frictionless (the cones collapse to the normal).
            if c.mu == 0.0 {
                model = ContactModel::Frictionless;
            }
            Ok(Prepared {
                frame,
                mu: c.mu,
                model,
                gamma,
            })
        })
        .collect()
}

/// The columns of contact `i`'s grasp-matrix block, one per local unknown.
fn columns(p: &Prepared, center: &Point3<f64>) -> Vec<[f64; 6]> {
    let r = p.frame.point - center;
    let col = |f: &Vector3<f64>, tau: &Vector3<f64>| {
        let m = r.cross(f) + tau;
        [f.x, f.y, f.z, m.x, m.y, m.z]
    };
    let z = Vector3::zeros();
    let f = &p.frame;
    let mut out = vec![col(&f.normal, &z)];
    if p.model != ContactModel::Frictionless {
        out.push(col(&f.t1, &z));
        out.push(col(&f.t2, &z));
    }
    if p.model == ContactModel::Soft {
        out.push([0.0, 0.0, 0.0, f.normal.x, f.normal.y, f.normal.z]);
    }
    out
}

/// Forces below this fraction of the largest contact force count as zero in utilisation.
pub const NEGLIGIBLE: f64 = 1e-6;

/// Reports the forces `x` (local unknowns, contact by contact).
fn report(
    method: &'static str,
    prepared: &[Prepared],
    problem: &DistributionProblem,
    x: &[f64],
    squeeze: Option<f64>,
) -> Distribution {
    let mut forces = Vec::with_capacity(prepared.len());
    let mut net = [0.0f64; 6];
    let mut k = 0;
    for (index, p) in prepared.iter().enumerate() {
        let n = p.unknowns();
        let local = x.get(k..k + n).unwrap_or(&[]);
        for (c, v) in columns(p, &problem.center).iter().zip(local) {
            for (a, b) in net.iter_mut().zip(c) {
                *a += b * v;
            }
        }
        let get = |j: usize| local.get(j).copied().unwrap_or(0.0);
        let f = &p.frame;
        let force = f.normal * get(0) + f.t1 * get(1) + f.t2 * get(2);
        let torsion = get(3);
        let fn_ = force.dot(&f.normal);
        let ft = (force - f.normal * fn_).norm();
        let utilisation = match p.model {
            ContactModel::Frictionless => {
                if fn_ >= 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            }
            ContactModel::Hard => cone_utilisation(&force, &f.normal, p.mu),
            ContactModel::Soft => soft_utilisation(&force, torsion, &f.normal, p.mu, p.gamma),
        };
        forces.push(ContactForce {
            index,
            force: [force.x, force.y, force.z],
            torsion,
            normal: fn_,
            tangential: ft,
            utilisation,
        });
        k += n;
    }
    // A force negligible against the largest (solver noise at the cone's apex) uses none of
    // its cone: its utilisation, a ratio of two round-off values, would mean nothing.
    let largest = forces
        .iter()
        .map(|f| f.normal.hypot(f.tangential))
        .fold(0.0f64, f64::max);
    for f in &mut forces {
        if f.normal.hypot(f.tangential) <= NEGLIGIBLE * largest {
            f.utilisation = 0.0;
        }
    }
    let e = &problem.external;
    let ext = [
        e.force.x, e.force.y, e.force.z, e.torque.x, e.torque.y, e.torque.z,
    ];
    let residual = net
        .iter()
        .zip(&ext)
        .map(|(a, b)| (a + b) * (a + b))
        .sum::<f64>()
        .sqrt();
    let total_normal: f64 = forces.iter().map(|f| f.normal).sum();
    let max_normal = forces.iter().fold(0.0f64, |m, f| m.max(f.normal));
    let objective = match problem.objective {
        Objective::TotalNormal => total_normal,
        Objective::MaxNormal => max_normal,
    };
    Distribution {
        method,
        status: DistributionStatus::Solved,
        message: None,
        forces,
        total_normal,
        max_normal,
        objective,
        residual,
        squeeze,
    }
}

/// The optimal distribution (second-order cone programme); see the module doc.
pub fn optimal_distribution(problem: &DistributionProblem) -> Result<Distribution, MechanicsError> {
    const METHOD: &str = "socp";
    let prepared = prepare(problem)?;
    let nx: usize = prepared.iter().map(Prepared::unknowns).sum();
    let max_obj = problem.objective == Objective::MaxNormal;
    let nv = nx + usize::from(max_obj);
    let t_col = nx;
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut vals = Vec::new();
    let mut b = Vec::new();
    let mut push = |rows: &mut Vec<usize>, r: usize, c: usize, v: f64| {
        if v != 0.0 {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
    };
    // Equilibrium: G x = -w_ext (zero cone, 6 rows).
    let mut offsets = Vec::with_capacity(prepared.len());
    let mut k = 0;
    for p in &prepared {
        offsets.push(k);
        for (j, c) in columns(p, &problem.center).iter().enumerate() {
            for (r, &v) in c.iter().enumerate() {
                push(&mut rows, r, k + j, v);
            }
        }
        k += p.unknowns();
    }
    b.extend(problem.external.balancing());
    let mut cones = vec![SupportedConeT::ZeroConeT(6)];
    let mut row = 6;
    // Non-negative block: frictionless f_n >= 0, f_n <= max, f_n <= t.
    let mut nonneg = 0;
    for (p, &o) in prepared.iter().zip(&offsets) {
        if p.model == ContactModel::Frictionless {
            push(&mut rows, row, o, -1.0);
            b.push(0.0);
            row += 1;
            nonneg += 1;
        }
        if let Some(m) = problem.max_normal {
            push(&mut rows, row, o, 1.0);
            b.push(m);
            row += 1;
            nonneg += 1;
        }
        if max_obj {
            push(&mut rows, row, o, 1.0);
            push(&mut rows, row, t_col, -1.0);
            b.push(0.0);
            row += 1;
            nonneg += 1;
        }
    }
    if nonneg > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(nonneg));
    }
    // Friction cones.
    for (p, &o) in prepared.iter().zip(&offsets) {
        match p.model {
            ContactModel::Frictionless => {}
            ContactModel::Hard => {
                push(&mut rows, row, o, -p.mu);
                push(&mut rows, row + 1, o + 1, -1.0);
                push(&mut rows, row + 2, o + 2, -1.0);
                b.extend([0.0; 3]);
                row += 3;
                cones.push(SupportedConeT::SecondOrderConeT(3));
            }
            ContactModel::Soft => {
                push(&mut rows, row, o, -1.0);
                push(&mut rows, row + 1, o + 1, -1.0 / p.mu);
                push(&mut rows, row + 2, o + 2, -1.0 / p.mu);
                push(&mut rows, row + 3, o + 3, -1.0 / p.gamma);
                b.extend([0.0; 4]);
                row += 4;
                cones.push(SupportedConeT::SecondOrderConeT(4));
            }
        }
    }
    let a = CscMatrix::new_from_triplets(row, nv, rows, cols, vals);
    let pm = CscMatrix::zeros((nv, nv));
    let mut q = vec![0.0; nv];
    if max_obj {
        q[t_col] = 1.0;
    } else {
        for &o in &offsets {
            q[o] = 1.0;
        }
    }
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = match DefaultSolver::new(&pm, &q, &a, &b, &cones, settings) {
        Ok(s) => s,
        Err(e) => {
            return Ok(Distribution::unsolved(
                METHOD,
                DistributionStatus::Failed,
                format!("clarabel rejected the problem: {e}"),
            ));
        }
    };
    solver.solve();
    let status = solver.solution.status;
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = solver.solution.x.get(..nx).unwrap_or(&[]).to_vec();
            let mut d = report(METHOD, &prepared, problem, &x, None);
            if status == SolverStatus::AlmostSolved {
                d.message = Some("solved to reduced accuracy".into());
            }
            Ok(d)
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Distribution::unsolved(
                METHOD,
                DistributionStatus::Infeasible,
                "no contact forces inside the friction cones balance the load".into(),
            ))
        }
        other => Ok(Distribution::unsolved(
            METHOD,
            DistributionStatus::Failed,
            format!("clarabel ended with {other:?}"),
        )),
    }
}

/// Kumar & Waldron's fast sub-optimal distribution; see the module doc.
pub fn fast_distribution(problem: &DistributionProblem) -> Result<Distribution, MechanicsError> {
    kumar_waldron(problem, None)
}

/// Kumar & Waldron's forces with the squeeze set so that the normal forces sum to
/// `total_normal` (N): the forces of a grip commanded to squeeze that hard (the squeeze adds no
/// net wrench, so equilibrium holds at any squeeze). The forces are reported even when the
/// squeeze is too weak to keep them in their cones (utilisation above 1 says so); `squeeze` is
/// the factor `s` used. Infeasible when no squeeze reaches that total (the squeeze lines do not
/// press on the normals).
pub fn squeezed_distribution(
    problem: &DistributionProblem,
    total_normal: f64,
) -> Result<Distribution, MechanicsError> {
    super::error::non_negative("total_normal", total_normal)?;
    kumar_waldron(problem, Some(total_normal))
}

fn kumar_waldron(
    problem: &DistributionProblem,
    total_normal: Option<f64>,
) -> Result<Distribution, MechanicsError> {
    const METHOD: &str = "kumar_waldron";
    let prepared = prepare(problem)?;
    // Balancing part: world-frame forces (3 unknowns) at frictional contacts, normal force at
    // frictionless ones, torsion at soft ones; minimum norm.
    let mut blocks = Vec::with_capacity(prepared.len());
    let mut ncols = 0;
    for p in &prepared {
        let n = match p.model {
            ContactModel::Frictionless => 1,
            ContactModel::Hard => 3,
            ContactModel::Soft => 4,
        };
        blocks.push(ncols);
        ncols += n;
    }
    let mut g = DMatrix::<f64>::zeros(6, ncols);
    for (p, &o) in prepared.iter().zip(&blocks) {
        let r = p.frame.point - problem.center;
        let mut set = |c: usize, f: Vector3<f64>, m: Vector3<f64>| {
            for i in 0..3 {
                g[(i, c)] = f[i];
                g[(i + 3, c)] = m[i];
            }
        };
        if p.model == ContactModel::Frictionless {
            let n = p.frame.normal;
            set(o, n, r.cross(&n));
        } else {
            for (j, e) in [Vector3::x(), Vector3::y(), Vector3::z()]
                .iter()
                .enumerate()
            {
                set(o + j, *e, r.cross(e));
            }
            if p.model == ContactModel::Soft {
                set(o + 3, Vector3::zeros(), p.frame.normal);
            }
        }
    }
    let rhs = DVector::from_column_slice(&problem.external.balancing());
    let scale = g.amax().max(rhs.amax()).max(1e-300);
    let svd = g.clone().svd(true, true);
    let Ok(x_eq) = svd.solve(&rhs, 1e-12 * scale) else {
        return Ok(Distribution::unsolved(
            METHOD,
            DistributionStatus::Failed,
            "pseudo-inverse of the grasp matrix failed".into(),
        ));
    };
    let res = (&g * &x_eq - &rhs).norm();
    if res.is_nan() || res > 1e-9 * (1.0 + rhs.norm()) {
        return Ok(Distribution::unsolved(
            METHOD,
            DistributionStatus::Infeasible,
            "no forces at these contacts balance the load (outside the grasp matrix's range)"
                .into(),
        ));
    }
    // Interaction squeeze: sum of unit vectors towards the other frictional contacts.
    let frictional: Vec<usize> = (0..prepared.len())
        .filter(|&i| prepared[i].model != ContactModel::Frictionless)
        .collect();
    let mut squeeze_dir = vec![Vector3::zeros(); prepared.len()];
    for &i in &frictional {
        for &j in &frictional {
            if i != j {
                let d = prepared[j].frame.point - prepared[i].frame.point;
                let l = d.norm();
                if l > 0.0 {
                    squeeze_dir[i] += d / l;
                }
            }
        }
    }
    // Each frictional contact: its force f(s) = f_eq + s u must satisfy a quadratic in s.
    let force_eq = |i: usize| -> (Vector3<f64>, f64) {
        let o = blocks[i];
        match prepared[i].model {
            ContactModel::Frictionless => (prepared[i].frame.normal * x_eq[o], 0.0),
            ContactModel::Hard => (Vector3::new(x_eq[o], x_eq[o + 1], x_eq[o + 2]), 0.0),
            ContactModel::Soft => (Vector3::new(x_eq[o], x_eq[o + 1], x_eq[o + 2]), x_eq[o + 3]),
        }
    };
    let fscale = 1.0 + rhs.norm();
    let tol = 1e-9 * fscale;
    // Frictionless contacts do not depend on s: their normal force must already be >= 0.
    for (i, p) in prepared.iter().enumerate() {
        if p.model == ContactModel::Frictionless && force_eq(i).0.dot(&p.frame.normal) < -tol {
            return Ok(Distribution::unsolved(
                METHOD,
                DistributionStatus::Infeasible,
                format!("contact {i} (frictionless) would have to pull"),
            ));
        }
    }
    let mut quads = Vec::new();
    let mut breaks = vec![0.0f64];
    for &i in &frictional {
        let p = &prepared[i];
        let n = p.frame.normal;
        let (f0, tau) = force_eq(i);
        let u = squeeze_dir[i];
        let (a, bb) = (n.dot(&f0), n.dot(&u));
        let c = f0 - n * a;
        let d = u - n * bb;
        let mu2 = p.mu * p.mu;
        let tors = if p.model == ContactModel::Soft && p.gamma > 0.0 {
            mu2 * (tau / p.gamma).powi(2)
        } else {
            0.0
        };
        let qa = mu2 * bb * bb - d.norm_squared();
        let qb = 2.0 * (mu2 * a * bb - c.dot(&d));
        let qc = mu2 * a * a - c.norm_squared() - tors;
        quads.push((qa, qb, qc, a, bb));
        if bb != 0.0 {
            breaks.push(-a / bb);
        }
        for r in quadratic_roots(qa, qb, qc) {
            breaks.push(r);
        }
    }
    breaks.retain(|s| s.is_finite() && *s >= 0.0);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let feasible = |s: f64| {
        quads.iter().all(|&(qa, qb, qc, a, bb)| {
            let fn_ = a + bb * s;
            let q = (qa * s + qb) * s + qc;
            // q is mu^2 f_n^2 - |f_t|^2 - ...: compare with a tolerance in force^2 units.
            fn_ >= -tol && q >= -tol * (fscale + fn_.abs())
        })
    };
    let mut candidates = Vec::with_capacity(2 * breaks.len() + 1);
    for (k, &s) in breaks.iter().enumerate() {
        candidates.push(s);
        if let Some(&next) = breaks.get(k + 1) {
            candidates.push(0.5 * (s + next));
        }
    }
    if let Some(&last) = breaks.last() {
        candidates.push(last + 1.0 + last.abs());
    }
    let chosen = match total_normal {
        // The total normal force is linear in s: sum a_i + s sum b_i.
        Some(total) => {
            let (a0, b0) = quads
                .iter()
                .fold((0.0, 0.0), |(x, y), &(_, _, _, a, bb)| (x + a, y + bb));
            let frictionless: f64 = prepared
                .iter()
                .enumerate()
                .filter(|(_, p)| p.model == ContactModel::Frictionless)
                .map(|(i, p)| force_eq(i).0.dot(&p.frame.normal))
                .sum();
            let s = (total - a0 - frictionless) / b0;
            (b0 > 0.0 && s.is_finite() && s >= 0.0).then_some(s)
        }
        None => candidates.into_iter().find(|&s| feasible(s)),
    };
    let Some(s) = chosen else {
        let message = if total_normal.is_some() {
            "no squeeze of the joining-line pattern reaches that total normal force"
        } else {
            "no squeeze of the joining-line pattern puts every force in its cone"
        };
        return Ok(Distribution::unsolved(
            METHOD,
            DistributionStatus::Infeasible,
            message.into(),
        ));
    };
    // Back to local unknowns (f_n, f_t1, f_t2, tau) for the report.
    let mut x = Vec::new();
    for (i, p) in prepared.iter().enumerate() {
        let (f0, tau) = force_eq(i);
        let f = f0 + squeeze_dir[i] * s;
        let fr = &p.frame;
        match p.model {
            ContactModel::Frictionless => x.push(f.dot(&fr.normal)),
            ContactModel::Hard => x.extend([f.dot(&fr.normal), f.dot(&fr.t1), f.dot(&fr.t2)]),
            ContactModel::Soft => {
                x.extend([f.dot(&fr.normal), f.dot(&fr.t1), f.dot(&fr.t2), tau]);
            }
        }
    }
    let d = report(METHOD, &prepared, problem, &x, Some(s));
    if let Some(m) = problem.max_normal
        && total_normal.is_none()
        && d.max_normal > m * (1.0 + 1e-9)
    {
        let mut out = Distribution::unsolved(
            METHOD,
            DistributionStatus::Infeasible,
            format!(
                "the least squeeze needs a normal force of {:.6} N, above max_normal {m} N",
                d.max_normal
            ),
        );
        out.squeeze = Some(s);
        return Ok(out);
    }
    Ok(d)
}

/// Real roots of `a s^2 + b s + c = 0` (a linear equation when `a` is negligible).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    if a.abs() <= 1e-14 * scale {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    // Numerically stable form.
    let sq = disc.sqrt();
    let qq = -0.5 * (b + b.signum() * sq);
    let mut r = Vec::with_capacity(2);
    r.push(qq / a);
    if qq != 0.0 {
        r.push(c / qq);
    }
    r
}

/// Both methods, and the gap between them.
pub fn distribute(problem: &DistributionProblem) -> Result<DistributionComparison, MechanicsError> {
    let optimal = optimal_distribution(problem)?;
    let fast = fast_distribution(problem)?;
    let both =
        optimal.status == DistributionStatus::Solved && fast.status == DistributionStatus::Solved;
    let gap = both.then_some(fast.objective - optimal.objective);
    let relative_gap = gap.and_then(|g| (optimal.objective > 0.0).then(|| g / optimal.objective));
    Ok(DistributionComparison {
        optimal,
        fast,
        gap,
        relative_gap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pinch(mu: f64) -> DistributionProblem {
        let c = |x: f64| ForceContact {
            point: Point3::new(x, 0.0, 0.0),
            normal: Vector3::new(-x.signum(), 0.0, 0.0),
            mu,
            model: ContactModel::Hard,
            patch_radius: None,
        };
        DistributionProblem {
            contacts: vec![c(0.02), c(-0.02)],
            center: Point3::origin(),
            external: ExternalWrench::weight(1.0),
            max_normal: None,
            objective: Objective::TotalNormal,
        }
    }

    #[test]
    fn two_finger_pinch_needs_the_translational_squeeze() {
        // 1 kg between two faces, mu 0.5: each finger carries 4.905 N of friction, so needs
        // 9.81 N of normal force (the slip model's per-jaw value).
        let cmp = distribute(&pinch(0.5)).unwrap();
        assert_eq!(cmp.optimal.status, DistributionStatus::Solved);
        for f in &cmp.optimal.forces {
            assert!((f.normal - 9.81).abs() < 1e-4, "{f:?}");
        }
        assert!(cmp.optimal.residual < 1e-6);
        assert_eq!(cmp.fast.status, DistributionStatus::Solved);
        for f in &cmp.fast.forces {
            assert!((f.normal - 9.81).abs() < 1e-6, "{f:?}");
        }
        assert!(cmp.gap.unwrap() > -1e-4);
    }

    #[test]
    fn frictionless_pinch_is_infeasible() {
        let cmp = distribute(&pinch(0.0)).unwrap();
        assert_eq!(cmp.optimal.status, DistributionStatus::Infeasible);
        assert_eq!(cmp.fast.status, DistributionStatus::Infeasible);
        assert_eq!(cmp.gap, None);
    }

    #[test]
    fn roots() {
        let mut r = quadratic_roots(1.0, -3.0, 2.0);
        r.sort_by(f64::total_cmp);
        assert_eq!(r, vec![1.0, 2.0]);
        assert_eq!(quadratic_roots(0.0, 2.0, -4.0), vec![2.0]);
        assert!(quadratic_roots(1.0, 0.0, 1.0).is_empty());
    }
}
