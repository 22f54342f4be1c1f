//! Step 2: the mechanics of a candidate grip. For two opposed pads: translational, rotational
//! and twisting slip, the squeeze they need, force closure and Ferrari-Canny epsilon with soft
//! fingers, Nguyen's cone test, the graspability of Bhola Thapa's "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object", the contact
//! patch and the distance to the centre of mass. Every number comes from `mechanics`; this module only supplies inputs.
//!
//! Inputs and conventions (also in docs/PLAN_JSON.md):
//! - load: m (g + a) S with the task's acceleration a; a disturbance D is carried as an extra
//!   acceleration D / m; S is planner.safety_factor times the realisation's force factor;
//! - contact patch: the pad rectangle clipped to the faces' overlap (face pairs), or a circle of
//!   radius sqrt(2 R delta) on a curved surface of local radius R = width / 2 (antipodal pairs,
//!   [`super::candidates::PAD_INDENTATION`]); its equivalent radius sqrt(A / pi) is the soft
//!   finger's patch radius and the pad radius of rotational slip;
//! - rotational slip: the lever arm is the distance from the vertical line through the centre of
//!   mass to the grip axis, |(c - g) . (z x v_o)|;
//! - twisting: the patch's smaller extent in the pad plane;
//! - quality: soft contacts, [`CONE_EDGES`] edges, torque scale 1 / r (r the object's largest
//!   radius about its centre of mass), torques about the centre of mass.
//! - stability ([`stability`], the chosen grip): Fearing's three conditions against the design
//!   load m (g + a) along -z (no safety factor) with the commanded squeeze, the L1 hull volume
//!   and the robust figure ([`robust_of`]: [`ROBUST_SAMPLES`] trials of the default noise,
//!   2 mm, 3 deg, mu +- 20 % uniform, the fixed seed; made for the clear grips only, after the
//!   first ranking).

use std::collections::BTreeMap;

use nalgebra::{Point3, SVector, Vector3};

use mechanics::closure::{NguyenTest, nguyen_spatial};
use mechanics::epa::{EpaOutcome, EpaSettings, Goal, expand};
use mechanics::graspability::{Graspability, graspability};
use mechanics::slip::{
    Load, PadPressure, RotationalGrip, TranslationalGrip, Twist, rotational_grip,
    translational_grip, twist,
};
use mechanics::support_function::{ConvexHullSupport, SupportFunction};
use mechanics::wrench::primitive_wrenches;
use mechanics::{Contact, ContactModel, MechanicsError, QualityParams, QualityReport, quality};

use mechanics::distribution::{
    DistributionProblem, DistributionStatus, ExternalWrench, ForceContact, Objective,
    optimal_distribution,
};
use mechanics::robust::{RobustParams, RobustReport, robust_quality};
use mechanics::stability::{GripForces, fearing_checks};
use mechanics::volume::volume_l1;

use super::candidates::PairCandidate;
use super::rank;
use super::result::{Score, Stability, Weights};
use super::settings::CONE_EDGES;

/// Why a candidate grip could not be evaluated: the mechanics refused its inputs at one step
/// (a degenerate contact, no friction). The planner counts such a candidate as degenerate and
/// carries on with the others.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{step}: {source}")]
pub struct EvaluateError {
    /// The step that failed: "translational slip", "rotational slip", "Nguyen's test",
    /// "graspability", "contact wrenches" or "quality".
    pub step: &'static str,
    /// What the mechanics said.
    #[source]
    pub source: MechanicsError,
}

/// A mechanics result, its error tagged with the step that produced it.
fn at<T>(step: &'static str, r: Result<T, MechanicsError>) -> Result<T, EvaluateError> {
    r.map_err(|source| EvaluateError { step, source })
}

/// Monte Carlo trials of the planner's robust figure: a 95 % interval about +-0.1 wide at 0.5,
/// for about 1 ms per grip (release build).
pub const ROBUST_SAMPLES: usize = 100;

/// What every evaluation of one problem shares.
#[derive(Clone, Debug)]
pub struct Context {
    /// The object's centre of mass (model frame).
    pub com: Point3<f64>,
    /// The object's mass (kg).
    pub mass: f64,
    /// Acceleration including the disturbance (m/s^2).
    pub acceleration: f64,
    /// Safety factor including the realisation's force factor.
    pub safety: f64,
    /// The friction coefficient between the pads and the object.
    pub mu: f64,
    /// 1 / r, the torque scale of the grasp wrench space (1/m).
    pub torque_scale: f64,
    /// How the pads' pressure spreads over a patch (rotational slip).
    pub pressure: PadPressure,
    /// The object's largest radius about its centre of mass (m).
    pub radius: f64,
}

impl Context {
    /// The design load the slip formulas size the squeeze for.
    pub fn load(&self) -> Load {
        Load {
            mass: self.mass,
            acceleration: self.acceleration,
            safety: self.safety,
        }
    }
}

/// The mechanics of one two-finger grip.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The contact patch's area (m^2).
    pub patch_area: f64,
    /// Patch extent for twisting (m).
    pub patch_extent: f64,
    /// The patch's equivalent radius sqrt(A / pi) (m): the soft finger's.
    pub patch_radius: f64,
    /// Translational slip: the squeeze that holds the load by friction.
    pub translational: TranslationalGrip,
    /// Rotational slip: the squeeze that resists the load's moment about the grip axis.
    pub rotational: RotationalGrip,
    /// Twisting: how far the fingers must open before the part twists out; `None` when the patch is
    /// degenerate.
    pub twist: Option<Twist>,
    /// Squeeze per finger the grip needs (N): the larger of translational and rotational.
    pub force: f64,
    /// eps_L1 once the grip has been examined (0 without force closure).
    pub epsilon_l1: Option<f64>,
    /// An upper bound of eps_L1 ([`epsilon_bound`]), for the optimistic score.
    pub epsilon_bound: f64,
    /// Nguyen's test: the squeeze line against both friction cones.
    pub nguyen: NguyenTest,
    /// The faces' graspability: psi against 2 atan(mu).
    pub graspability: Graspability,
    /// The lever arm of rotational slip (m).
    pub eccentricity: f64,
    /// Distance from the grip point to the centre of mass (m).
    pub com_distance: f64,
}

/// The contact patch of a pad on a pair, for one approach: (area, extent, equivalent radius).
pub fn patch(
    pair: &PairCandidate,
    face: Option<&geometry::FacePair>,
    approach: &Vector3<f64>,
    pad: [f64; 2],
) -> Option<(f64, f64, f64)> {
    match (pair.curved_patch, face) {
        (Some(a), _) => Some((std::f64::consts::PI * a * a, 2.0 * a, a)),
        (None, Some(fp)) => {
            let c = fp.pad_contact(&pair.point, approach, pad[0], pad[1]);
            (c.area > 0.0).then(|| {
                (
                    c.area,
                    c.extent_along.min(c.extent_across),
                    (c.area / std::f64::consts::PI).sqrt(),
                )
            })
        }
        (None, None) => None,
    }
}

/// Evaluates a pair with the patch of one approach: everything but the quality (the costly
/// part), which [`quality_of`] adds when the grip is examined.
pub fn evaluate(
    ctx: &Context,
    pair: &PairCandidate,
    patch: (f64, f64, f64),
) -> Result<Evaluation, EvaluateError> {
    let (area, extent, radius) = patch;
    let load = ctx.load();
    let translational = at("translational slip", translational_grip(load, 2, ctx.mu))?;
    let axis_normal = Vector3::z().cross(&pair.closing);
    // Below a nanometre the lever arm is rounding noise.
    let eccentricity = (ctx.com - pair.point).dot(&axis_normal).abs();
    let eccentricity = if eccentricity < 1e-9 {
        0.0
    } else {
        eccentricity
    };
    let rotational = at(
        "rotational slip",
        rotational_grip(load, 2, ctx.mu, eccentricity, radius, ctx.pressure),
    )?;
    let twist = twist(pair.width, extent).ok();
    let contacts = contacts(pair);
    let nguyen = at(
        "Nguyen's test",
        nguyen_spatial(&contacts[0], &contacts[1], ctx.mu),
    )?;
    let graspability = at("graspability", graspability(pair.psi, ctx.mu))?;
    Ok(Evaluation {
        patch_area: area,
        patch_extent: extent,
        patch_radius: radius,
        force: translational.per_jaw.max(rotational.per_jaw),
        translational,
        rotational,
        twist,
        epsilon_l1: None,
        epsilon_bound: f64::INFINITY,
        nguyen,
        graspability,
        eccentricity,
        com_distance: (pair.point - ctx.com).norm(),
    })
}

fn contacts(pair: &PairCandidate) -> [Contact; 2] {
    [
        Contact::new(pair.contacts[0], pair.normals[0]),
        Contact::new(pair.contacts[1], pair.normals[1]),
    ]
}

fn params(ctx: &Context, patch_radius: f64) -> QualityParams {
    QualityParams {
        mu: ctx.mu,
        edges: CONE_EDGES,
        torque_scale: ctx.torque_scale,
        center: ctx.com,
        model: ContactModel::Soft,
        patch_radius: Some(patch_radius),
    }
}

/// What the exact epsilons of a search taught: the outward normals of the nearest facets (grips
/// alike are weakest in alike directions, so each tightens the bound of the next grips), and the
/// epsilons already computed, by their contacts.
#[derive(Default)]
pub struct EpsilonMemory {
    directions: Vec<SVector<f64, 6>>,
    known: BTreeMap<[i64; 13], f64>,
}

/// Directions kept at most (the first found).
const MAX_DIRECTIONS: usize = 64;

impl EpsilonMemory {
    /// How many directions are known: a bound made with fewer may be tightened.
    pub fn version(&self) -> usize {
        self.directions.len()
    }
}

fn key(pair: &PairCandidate, patch_radius: f64) -> [i64; 13] {
    let q = |x: f64| (x * 1e8).round() as i64;
    let (a, b) = (pair.contacts[0], pair.contacts[1]);
    let (n, m) = (pair.normals[0], pair.normals[1]);
    [
        q(a.x),
        q(a.y),
        q(a.z),
        q(b.x),
        q(b.y),
        q(b.z),
        q(n.x),
        q(n.y),
        q(n.z),
        q(m.x),
        q(m.y),
        q(m.z),
        q(patch_radius),
    ]
}

/// An upper bound of eps_L1, cheap: eps_L1 is the least support of the wrench hull over unit
/// directions, so the least support over some directions bounds it from above (the 12 axis
/// directions, pure torsion either way about the line joining the contacts, which two contacts
/// resist worst, and the directions `memory` learned). 0 or less proves there is no force
/// closure.
pub fn epsilon_bound(
    ctx: &Context,
    pair: &PairCandidate,
    patch_radius: f64,
    memory: &EpsilonMemory,
) -> Result<f64, EvaluateError> {
    if let Some(e) = memory.known.get(&key(pair, patch_radius)) {
        return Ok(*e);
    }
    let set = at(
        "contact wrenches",
        primitive_wrenches(&contacts(pair), &params(ctx, patch_radius)),
    )?;
    let ws = set.wrenches();
    let support = |d: &SVector<f64, 6>| {
        ws.iter()
            .map(|w| w.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut bound = f64::INFINITY;
    for k in 0..6 {
        let mut d = SVector::<f64, 6>::zeros();
        d[k] = 1.0;
        bound = bound.min(support(&d)).min(support(&-d));
    }
    if let Some(u) = (pair.contacts[1] - pair.contacts[0]).try_normalize(1e-12) {
        let d = SVector::<f64, 6>::new(0.0, 0.0, 0.0, u.x, u.y, u.z);
        bound = bound.min(support(&d)).min(support(&-d));
    }
    for d in &memory.directions {
        bound = bound.min(support(d));
    }
    Ok(bound)
}

/// Ferrari-Canny eps_L1 of the pair's two soft contacts: 0 unless force closure. The ranking
/// needs only this (the L-infinity expansion costs about twice as much again), so the full
/// report, [`quality_of`], is made for the chosen grip. The nearest facet's normal is kept in
/// `memory`.
pub fn epsilon_l1_of(
    ctx: &Context,
    pair: &PairCandidate,
    patch_radius: f64,
    memory: &mut EpsilonMemory,
) -> Result<f64, EvaluateError> {
    let k = key(pair, patch_radius);
    if let Some(e) = memory.known.get(&k) {
        return Ok(*e);
    }
    let set = at(
        "contact wrenches",
        primitive_wrenches(&contacts(pair), &params(ctx, patch_radius)),
    )?;
    let hull = ConvexHullSupport::new(set.wrenches());
    let settings = EpaSettings::default();
    let inside = settings.closure_tol * hull.scale();
    let eps = match expand(&hull, Goal::Epsilon, &settings) {
        EpaOutcome::Interior {
            lower, direction, ..
        } if lower > inside => {
            if memory.directions.len() < MAX_DIRECTIONS
                && let Some(d) = direction.try_normalize(1e-12)
            {
                memory.directions.push(d);
            }
            lower
        }
        EpaOutcome::Failed { lower, .. } => lower.max(0.0),
        _ => 0.0,
    };
    memory.known.insert(k, eps);
    Ok(eps)
}

/// The full quality report (rank, force closure, both epsilons) of the pair's two soft
/// contacts.
pub fn quality_of(
    ctx: &Context,
    pair: &PairCandidate,
    patch_radius: f64,
) -> Result<QualityReport, EvaluateError> {
    at(
        "quality",
        quality(&contacts(pair), &params(ctx, patch_radius)),
    )
}

/// Contacts as (point, inward normal), model frame.
pub type ContactPoints = [(Point3<f64>, Vector3<f64>)];

fn soft_contacts(contacts: &ContactPoints) -> Vec<Contact> {
    contacts.iter().map(|(p, n)| Contact::new(*p, *n)).collect()
}

/// The robust figure of soft contacts (see the module doc); `None` when the mechanics refuse
/// the contacts (they are the planner's own, so this does not happen for a valid grip).
pub fn robust_of(
    ctx: &Context,
    contacts: &ContactPoints,
    patch_radius: f64,
) -> Option<RobustReport> {
    let robust = RobustParams {
        samples: ROBUST_SAMPLES,
        ..RobustParams::default()
    };
    robust_quality(
        &soft_contacts(contacts),
        &params(ctx, patch_radius),
        &robust,
    )
    .ok()
}

/// The pair's two contacts as (point, inward normal).
pub fn pair_points(pair: &PairCandidate) -> [(Point3<f64>, Vector3<f64>); 2] {
    [
        (pair.contacts[0], pair.normals[0]),
        (pair.contacts[1], pair.normals[1]),
    ]
}

/// Adds the robust term to a clear grip's score when the rules weight it (the figure costs a
/// Monte Carlo run, so a weight of 0 skips it and leaves the score as it is).
pub fn add_robust(
    ctx: &Context,
    weights: &Weights,
    contacts: &ContactPoints,
    patch_radius: f64,
    score: &mut Score,
) {
    if weights.robust > 0.0 {
        let p = robust_of(ctx, contacts, patch_radius).map(|r| r.probability);
        *score = rank::with_robust(score, p, weights.robust);
    }
}

/// What [`stability`] needs of the grip besides its contacts.
#[derive(Clone, Copy, Debug)]
pub struct GripSummary {
    /// The contact patch's equivalent radius (m).
    pub patch_radius: f64,
    /// Commanded squeeze per finger (N) and the hand's limit (N).
    pub force: f64,
    /// The hand's limit per finger (N).
    pub force_limit: f64,
    /// Whether the contacts are in force closure.
    pub force_closure: bool,
    /// The grip's Ferrari-Canny eps_L1.
    pub epsilon_l1: f64,
}

/// The force distribution problem of soft contacts with the object's friction and a patch of
/// `patch_radius`, holding `load` (N) along -z at the centre of mass: what the stable-grasp
/// phase and the stability checks both solve.
pub fn load_problem(
    ctx: &Context,
    contacts: &ContactPoints,
    patch_radius: f64,
    load: f64,
    objective: Objective,
) -> DistributionProblem {
    DistributionProblem {
        contacts: contacts
            .iter()
            .map(|(p, n)| ForceContact {
                point: *p,
                normal: *n,
                mu: ctx.mu,
                model: ContactModel::Soft,
                patch_radius: Some(patch_radius),
            })
            .collect(),
        center: ctx.com,
        external: ExternalWrench {
            force: Vector3::new(0.0, 0.0, -load),
            torque: Vector3::zeros(),
        },
        max_normal: None,
        objective,
    }
}

/// The least squeeze per finger (N) with which the pair's soft contacts hold the design load
/// m (g + a) along -z, every force inside its exact friction cone (the SOCP of
/// [`load_problem`], least largest normal force); `None` when the solve does not succeed.
///
/// The slip formulas that size the squeeze assume the pads press parallel faces; on faces that
/// meet at an angle (a wedge) or contacts whose normals leave the squeeze line, the exact
/// distribution can need far more, and a grip commanded below it slips out whatever its
/// formulas say (the YCB power drill's wedge needed 118 N per finger against 9.7 N).
pub fn least_squeeze(ctx: &Context, pair: &PairCandidate, patch_radius: f64) -> Option<f64> {
    let problem = load_problem(
        ctx,
        &pair_points(pair),
        patch_radius.max(1e-6),
        ctx.mass * (units::GRAVITY + ctx.acceleration),
        Objective::MaxNormal,
    );
    let d = optimal_distribution(&problem).ok()?;
    (d.status == DistributionStatus::Solved && d.max_normal.is_finite()).then_some(d.max_normal)
}

/// Every stability check of a grip (see the module doc); `None` when the force distribution
/// cannot be set up for these contacts.
pub fn stability(ctx: &Context, contacts: &ContactPoints, grip: &GripSummary) -> Option<Stability> {
    let problem = load_problem(
        ctx,
        contacts,
        grip.patch_radius,
        ctx.mass * (units::GRAVITY + ctx.acceleration),
        Objective::TotalNormal,
    );
    let checks = fearing_checks(
        &problem,
        &GripForces {
            commanded: grip.force,
            limit: grip.force_limit,
            force_closure: grip.force_closure,
            epsilon_l1: grip.epsilon_l1,
        },
    )
    .ok()?;
    let volume = primitive_wrenches(&soft_contacts(contacts), &params(ctx, grip.patch_radius))
        .ok()
        .map(|set| volume_l1(&set))
        .filter(|v| v.status != "failed")
        .map(|v| v.volume);
    // A residual below 1e-9 of the load is round-off: shown as 0 so the plan's bytes do not
    // depend on the last bits of a solve.
    let equilibrium = checks.equilibrium.map(|mut e| {
        let tiny = 1e-9 * e.load.max(grip.force);
        if e.net_force < tiny {
            e.net_force = 0.0;
        }
        if e.net_moment < tiny * ctx.radius {
            e.net_moment = 0.0;
        }
        e
    });
    Some(Stability {
        equilibrium,
        friction_cones: checks.friction_cones,
        force_closure: checks.force_closure,
        volume_l1: volume,
        robust: robust_of(ctx, contacts, grip.patch_radius),
        commanded: checks.commanded,
        distributions: checks.distributions,
    })
}
