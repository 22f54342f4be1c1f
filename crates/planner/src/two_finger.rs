//! The gripping-position strategy for two opposed pads of Bhola Thapa, "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object", every step
//! counted:
//! 1.1 contact pairs, 1.2 approach directions, 1.3 interference and grip points
//! ([`super::candidates`], [`super::collision`]); 2. mechanics, thresholds and ranking
//! ([`super::evaluate`], [`super::rank`]); 3. from the best down, the approach swept against the
//! scene until the chosen grip and [`ALTERNATIVES`] alternatives are clear.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use geometry::{GripPose, ObjectModel, Scene, SweepOutcome, antipodal_through};

use super::PlanError;
use super::candidates::{self, PairCandidate, PairSet};
use super::collision::{self, Placement};
use super::evaluate::{self, Context, EpsilonMemory, Evaluation};
use super::filters::{Reason, Tally};
use super::phases::{self, TwoFingerGrip};
use super::rank::{self, Criteria};
use super::realise::Strategy;
use super::result::{
    CandidateCounts, Grip, GripContact, Margins, Phase, RejectionExample, Score, SlipMargin,
    Source, ThirdFingerAdvice, Weights,
};
use super::settings::{APPROACH_CLEARANCE, HandModel};

/// Alternatives reported besides the chosen grip.
pub const ALTERNATIVES: usize = 3;
/// Times the grip point is moved further back when the palm still cuts into the object.
pub const REACH_TRIES: usize = 3;
/// Surface samples (besides the vertices) that stand for the object when the palm's reach is
/// estimated.
pub const REACH_SAMPLES: usize = 2048;

/// Points along the pad's length tried for a curved contact when the pad must stand back
/// from the pair's own contact: from the pad's deepest usable point to its shallowest.
pub const CURVED_DEPTHS: usize = 5;

/// Depths tried for each pair and approach: the deepest the support and the palm allow, then
/// each a quarter of the pad's length shallower (a finger that meets the part lower down may
/// clear it higher up), while enough of the pad stays on the faces.
pub const DEPTHS: usize = 3;

/// The candidate with its pads moved `shift` back along -v_a from the pair's grip point, or why
/// it cannot be. On faces the pad meets the faces' overlap anywhere along its length: the patch
/// is the part of the pad on the overlap, at least [`candidates::MIN_PATCH_FRACTION`] of the
/// pad, and the grip point g its centroid. On a curved surface the contact stays where it is
/// while it stays on the pad; beyond that the jaw's line through the moved point must meet the
/// surface within both friction cones and the opening.
fn place(
    inp: &Inputs<'_>,
    set: &PairSet,
    pair: &PairCandidate,
    approach: &Vector3<f64>,
    shift: f64,
) -> Result<PairCandidate, String> {
    let pad = inp.strategy.pad;
    let centre = pair.point - approach * shift;
    match pair.face.and_then(|i| set.faces.get(i)) {
        Some(fp) => {
            let pad_area = pad[0] * pad[1];
            let short = || {
                format!(
                    "with the pads {:.1} mm back from g, less than a tenth of a pad rests on the faces",
                    shift * 1e3
                )
            };
            let patch = candidates::face_patch(fp, &centre, approach, pad)
                .filter(|p| p.area >= candidates::MIN_PATCH_FRACTION * pad_area)
                .ok_or_else(short)?;
            let (Some(fa), Some(fb)) = (set.facets.get(fp.facet_a), set.facets.get(fp.facet_b))
            else {
                return Err(short());
            };
            let (ca, cb) = fp.contacts_at(&patch.centroid, fa, fb).ok_or_else(short)?;
            Ok(PairCandidate {
                point: patch.centroid,
                pad_centre: centre,
                contacts: [ca, cb],
                width: (cb - ca).norm(),
                margin_met: patch.area >= pad_area * (1.0 - 1e-9),
                ..pair.clone()
            })
        }
        None => {
            let slack = (0.5 * pad[1] - pair.curved_patch.unwrap_or(0.0)).max(0.0);
            if shift <= slack {
                return Ok(PairCandidate {
                    pad_centre: centre,
                    ..pair.clone()
                });
            }
            let miss = || {
                format!(
                    "moved {:.1} mm back, the jaw's line leaves the part or its friction cones \
                     wherever it meets the pad",
                    (shift - slack) * 1e3
                )
            };
            let phi = inp.ctx.mu.max(0.0).atan();
            // The contact may sit anywhere along the pad, `slack` either side of its centre:
            // the deepest point first (nearest the pair the search found), then further back.
            // A curved part that narrows or turns away at one height often has an antipodal
            // line a little higher, as a person's pinch slides up a round body.
            for k in 0..CURVED_DEPTHS {
                let ahead = slack - 2.0 * slack * k as f64 / (CURVED_DEPTHS - 1) as f64;
                let g = centre + approach * ahead;
                let Some(a) = antipodal_through(inp.model, &g, &pair.closing) else {
                    continue;
                };
                if a.angle1 > phi
                    || a.angle2 > phi
                    || a.width > inp.strategy.max_opening
                    || a.width < inp.strategy.min_opening
                {
                    continue;
                }
                return Ok(PairCandidate {
                    point: a.centre(),
                    pad_centre: a.centre() - approach * ahead,
                    contacts: [a.p1, a.p2],
                    normals: [-a.n1, -a.n2],
                    width: a.width,
                    psi: (-a.n1.dot(&a.n2)).clamp(-1.0, 1.0).acos(),
                    curved_patch: Some(
                        (a.width * candidates::PAD_INDENTATION)
                            .sqrt()
                            .min(0.5 * pad[0].min(pad[1])),
                    ),
                    ..pair.clone()
                });
            }
            Err(miss())
        }
    }
}

/// The contact patch of a placed candidate: (area, smaller extent, equivalent radius).
fn patch_of(
    inp: &Inputs<'_>,
    set: &PairSet,
    cand: &PairCandidate,
    approach: &Vector3<f64>,
) -> Option<(f64, f64, f64)> {
    match (cand.curved_patch, cand.face.and_then(|i| set.faces.get(i))) {
        (Some(a), _) => Some((std::f64::consts::PI * a * a, 2.0 * a, a)),
        (None, Some(fp)) => {
            candidates::face_patch(fp, &cand.pad_centre, approach, inp.strategy.pad)
                .map(|p| p.measures())
        }
        (None, None) => None,
    }
}

/// The gripper pose of a placed candidate: the frame at the pads' centre.
fn pose_of(cand: &PairCandidate, approach: &Vector3<f64>) -> GripPose {
    GripPose {
        point: cand.pad_centre,
        approach: *approach,
        closing: cand.closing,
        opening: cand.width,
    }
}

/// A clear grip, ready for the plan.
pub struct Ranked {
    /// The grip, as the plan reports it (world frame).
    pub grip: Grip,
    /// Its score and the terms that made it.
    pub score: Score,
    /// Its margins: slip, twist, quality and the named stability checks.
    pub margins: Margins,
    /// Its Ferrari-Canny eps_L1 (0 without force closure).
    pub epsilon_l1: f64,
}

/// What the two-finger search found.
pub struct Outcome {
    /// The chosen grip first, then the alternatives.
    pub ranked: Vec<Ranked>,
    /// The four phases of the chosen grip (empty without one).
    pub phases: Vec<Phase>,
    /// What the search counted: facets, pairs, grips, feasible, swept, clear.
    pub counts: CandidateCounts,
    /// The least facet area that can carry a pad (m^2), for the text's explanations.
    pub min_facet_area: f64,
    /// No grip, and a face pair beyond the friction limit: where a third finger would help.
    pub third_finger: Option<ThirdFingerAdvice>,
}

/// Everything the search needs.
pub struct Inputs<'a> {
    /// The object's geometry in its resting or given pose (model frame).
    pub model: &'a ObjectModel,
    /// The hand's dimensions and limits.
    pub hand: &'a HandModel,
    /// The realisation's reach: pads, opening, palm.
    pub strategy: &'a Strategy,
    /// The mechanics every evaluation shares (load, friction, torque scale).
    pub ctx: &'a Context,
    /// The ranking's weights, as the rules set them.
    pub weights: &'a Weights,
    /// The squeeze the hand can give per finger (N).
    pub force_limit: f64,
    /// planner.min_epsilon: grips below it are refused.
    pub min_epsilon: Option<f64>,
    /// How far back along -v_a the approach starts (m).
    pub standoff: f64,
    /// planner.support_clearance: the hand's lowest point stays this far above the support.
    pub support_clearance: f64,
    /// Where the object stands on the support.
    pub placement: &'a Placement,
    /// The support plane and the obstacles, for the approach sweep.
    pub scene: &'a Scene,
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The gripper frame's orientation (x = closing, z = approach) as x, y, z, w with w >= 0.
pub fn orientation(pose: &GripPose) -> Result<[f64; 4], PlanError> {
    let q: UnitQuaternion<f64> = pose.frame()?.rotation;
    let c = q.quaternion().coords; // i, j, k, w
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    Ok([s * c.x, s * c.y, s * c.z, s * c.w])
}

/// The angle by which each contact normal leaves the squeeze line (rad).
fn tilts(p: &PairCandidate) -> [f64; 2] {
    [
        p.normals[0].dot(&p.closing).clamp(-1.0, 1.0).acos(),
        p.normals[1].dot(&-p.closing).clamp(-1.0, 1.0).acos(),
    ]
}

/// A grip ready to be examined: evaluated and scored, not yet checked for interference.
struct Queued {
    id: usize,
    pair: usize,
    cand: PairCandidate,
    approach: Vector3<f64>,
    eval: Evaluation,
    score: Score,
    /// How far g was moved back for the palm (m), and how often after a palm collision.
    shift: f64,
    tries: usize,
    /// The epsilon memory's version when the bound was made.
    bound_version: usize,
    /// Whether the squeeze was checked against the exact force distribution.
    squeeze_checked: bool,
}

/// Orders the queue: best score first (scores compared to 1e-9), then the lower candidate
/// number.
fn queue_key(q: &Queued) -> (std::cmp::Reverse<i64>, usize) {
    (
        std::cmp::Reverse((q.score.total * 1e9).round() as i64),
        q.id,
    )
}

/// Evaluates and scores a grip without its quality, or says why it is rejected. The score is
/// optimistic (the epsilon term from an upper bound of epsilon) until [`examine_quality`] makes
/// it exact.
fn assess(
    inp: &Inputs<'_>,
    set: &PairSet,
    memory: &EpsilonMemory,
    cand: &PairCandidate,
    approach: &Vector3<f64>,
) -> Result<(Evaluation, Score), (Reason, String)> {
    let Some(patch) = patch_of(inp, set, cand, approach) else {
        return Err((
            Reason::Degenerate,
            "the pad does not cover the faces' overlap".into(),
        ));
    };
    let mut eval = evaluate::evaluate(inp.ctx, cand, patch)
        .map_err(|e| (Reason::Degenerate, e.to_string()))?;
    eval.epsilon_bound = evaluate::epsilon_bound(inp.ctx, cand, eval.patch_radius, memory)
        .map_err(|e| (Reason::Degenerate, e.to_string()))?;
    if eval.epsilon_bound.is_nan() || eval.epsilon_bound <= 0.0 {
        return Err((
            Reason::NoForceClosure,
            "the contact wrenches all lie on one side of a direction: no force closure".into(),
        ));
    }
    if eval.force.is_nan() || eval.force > inp.force_limit {
        return Err((
            Reason::ForceLimit,
            format!(
                "needs {:.1} N per finger; {:.1} N allowed",
                eval.force, inp.force_limit
            ),
        ));
    }
    let score = score_of(inp, cand, &eval, eval.epsilon_bound);
    Ok((eval, score))
}

/// The distance from the centre of mass the ranking weighs: the design load's moment arm about
/// g, (G d_h + a d) / (G + a), with d_h the horizontal distance from g to the vertical through
/// the centre of mass, d the whole distance and a the task's acceleration in any direction.
/// Gravity has no moment about a grip straight above or below the centre of mass (a box
/// gripped from above near its top hangs from the pads; the paper's "close to the centre of
/// mass" is about the torque the pads must resist), an acceleration has a moment over the
/// whole distance.
pub fn load_arm(ctx: &Context, g: &Point3<f64>) -> f64 {
    let d = g - ctx.com;
    let a = ctx.acceleration.max(0.0);
    let gn = units::GRAVITY;
    (gn * d.xy().norm() + a * d.norm()) / (gn + a)
}

fn score_of(inp: &Inputs<'_>, cand: &PairCandidate, eval: &Evaluation, epsilon_l1: f64) -> Score {
    rank::score(
        &Criteria {
            force: eval.force,
            force_limit: inp.force_limit,
            com_distance: load_arm(inp.ctx, &cand.point),
            radius: inp.ctx.radius,
            contact_area: eval.patch_area,
            pad_area: inp.strategy.pad[0] * inp.strategy.pad[1],
            epsilon_l1,
            twist: eval.twist.map(|t| (t.extra_separation, t.critical_angle)),
            slip: Some((eval.nguyen.margin, eval.nguyen.friction_angle)),
        },
        inp.weights,
    )
}

/// Adds eps_L1 to a queued grip and makes its score exact, or says why it is rejected (no
/// force closure, or below planner.min_epsilon).
fn examine_quality(
    inp: &Inputs<'_>,
    memory: &mut EpsilonMemory,
    q: &mut Queued,
) -> Result<(), (Reason, String)> {
    let eps = evaluate::epsilon_l1_of(inp.ctx, &q.cand, q.eval.patch_radius, memory)
        .map_err(|e| (Reason::Degenerate, e.to_string()))?;
    if eps.is_nan() || eps <= 0.0 {
        let m = q.eval.nguyen.margin.to_degrees();
        let line = if m >= 0.05 {
            format!("{m:.1} deg inside the friction cones")
        } else if m > -0.05 {
            "on the edge of the friction cones".to_string()
        } else {
            format!("{:.1} deg outside the friction cones", -m)
        };
        return Err((
            Reason::NoForceClosure,
            format!(
                "eps_L1 = 0: the squeeze line is {line}, but the two contacts cannot resist every wrench"
            ),
        ));
    }
    if let Some(min) = inp.min_epsilon
        && eps < min
    {
        return Err((
            Reason::LowEpsilon,
            format!("epsilon {eps:.4} below planner.min_epsilon {min:.4}"),
        ));
    }
    q.score = score_of(inp, &q.cand, &q.eval, eps);
    q.eval.epsilon_l1 = Some(eps);
    Ok(())
}

/// Runs the search.
///
/// Steps 1.1, 1.2 and 2 run for every grip (they are cheap); interference (1.3) and the sweep
/// (3) are costly against a large mesh, so they run best first, lazily, until the chosen grip
/// and the alternatives are found: the result is the same as checking every grip first. A grip
/// on faces whose palm still cuts into the object has its grip point moved back by the depth
/// and goes back into the queue with its new score. Grips never reached are counted in
/// `candidates.unexamined`.
pub fn search(
    inp: &Inputs<'_>,
    tally: &mut Tally,
    notes: &mut Vec<String>,
) -> Result<Outcome, PlanError> {
    let before = tally.clone();
    let mut first_notes = Vec::new();
    let (first, antipodal_run) = search_with(inp, tally, &mut first_notes, false)?;
    if !first.ranked.is_empty() || antipodal_run {
        notes.extend(first_notes);
        return Ok(first);
    }
    // A part classed as a box has its face pairs searched alone (fast, and its faces are what
    // a jaw holds). When none of them gives a grip (bevelled sides, a part made of several
    // convex pieces whose inner faces pair up), the antipodal sampler may still find a line a
    // jaw can squeeze, as a person pinches a faceted stone across its narrow middle.
    let mut second_tally = before;
    let mut second_notes = Vec::new();
    let (second, _) = search_with(inp, &mut second_tally, &mut second_notes, true)?;
    if second.ranked.is_empty() {
        notes.extend(first_notes);
        return Ok(first);
    }
    *tally = second_tally;
    notes.extend(second_notes);
    notes.push(
        "no face pair gave a grip, so antipodal pairs were sampled as on a curved part".into(),
    );
    Ok(second)
}

/// [`search`] with the antipodal sampler run as the part's class says, or always; also says
/// whether it ran.
fn search_with(
    inp: &Inputs<'_>,
    tally: &mut Tally,
    notes: &mut Vec<String>,
    always_antipodal: bool,
) -> Result<(Outcome, bool), PlanError> {
    let placement = inp.placement;
    let world = |p: &Point3<f64>| placement.world(p);
    let set: PairSet = candidates::pairs(
        inp.model,
        inp.strategy,
        inp.ctx.mu,
        &world,
        tally,
        always_antipodal,
    )?;
    let jaw = collision::jaw(inp.hand, inp.strategy);
    jaw.validate()?;
    let support = placement.support_in_model();
    let mut counts = CandidateCounts {
        facets: set.census.facets,
        facing_facet_pairs: set.census.facing,
        face_pairs: set.face_pair_count,
        antipodal_pairs: set.antipodal_count,
        ..CandidateCounts::default()
    };
    // A coarse mesh's vertices matter (a box has nothing else); a fine one is covered by the
    // samples.
    let mut reach_points: Vec<Point3<f64>> = Vec::new();
    if inp.model.mesh().vertices().len() <= REACH_SAMPLES {
        reach_points.extend_from_slice(inp.model.mesh().vertices());
    }
    reach_points.extend(
        geometry::surface_samples(inp.model.mesh(), REACH_SAMPLES)
            .into_iter()
            .map(|s| s.point),
    );
    let reject = |tally: &mut Tally,
                  id: usize,
                  c: &PairCandidate,
                  a: &Vector3<f64>,
                  r: Reason,
                  detail: String| {
        tally.reject(r, || RejectionExample {
            candidate: Some(id),
            source: c.source,
            detail,
            position: Some(world(&c.point)),
            approach: Some(v3(a)),
            closing: Some(v3(&c.closing)),
            width: Some(c.width),
        });
    };
    // Step 3: the approach from the standoff to the grip, against the scene and the object.
    let sweep = |pose: &GripPose, clearance: f64| {
        collision::sweep(
            inp.scene,
            inp.model,
            placement,
            &jaw,
            pose,
            inp.standoff,
            APPROACH_CLEARANCE,
            clearance,
        )
    };
    let mut memory = EpsilonMemory::default();
    let mut queue: Vec<Queued> = Vec::new();
    let mut id = 0usize;
    let step = 0.25 * inp.strategy.pad[1];
    for (pi, pair) in set.pairs.iter().enumerate() {
        for approach in candidates::approaches(&pair.closing)? {
            // The deepest the pads may go: the fingertips stop the clearance above the support,
            // and the palm clears the object's extent within its footprint (Thapa's step
            // 1.3, "choose a grip g close to the centre of mass", with fingers of real length).
            let pose = pose_of(pair, &approach);
            let reach = collision::reach_shift(&reach_points, &jaw, &pose);
            let above = match support {
                Some(z0) => collision::support_shift(&jaw, &pose, z0, inp.support_clearance)?,
                None => Ok(0.0),
            };
            let first = match above {
                Ok(s) => s.max(reach),
                Err(detail) => {
                    id += 1;
                    reject(tally, id, pair, &approach, Reason::SupportCollision, detail);
                    continue;
                }
            };
            let support_bound = above.is_ok_and(|s| s >= reach && s > 0.0);
            for k in 0..DEPTHS {
                let shift = first + step * k as f64;
                let cand = match place(inp, &set, pair, &approach, shift) {
                    Ok(c) => c,
                    // The shallower depths end where the pad leaves the faces.
                    Err(_) if k > 0 => break,
                    Err(detail) => {
                        id += 1;
                        let (reason, detail) = if support_bound {
                            (
                                Reason::SupportCollision,
                                format!(
                                    "{detail}: the fingertips must stop {:.1} mm above the support",
                                    inp.support_clearance * 1e3
                                ),
                            )
                        } else {
                            (Reason::OutOfReach, detail)
                        };
                        reject(tally, id, pair, &approach, reason, detail);
                        break;
                    }
                };
                id += 1;
                match assess(inp, &set, &memory, &cand, &approach) {
                    Ok((eval, score)) => queue.push(Queued {
                        id,
                        pair: pi,
                        cand,
                        approach,
                        eval,
                        score,
                        shift,
                        tries: 0,
                        bound_version: 0,
                        squeeze_checked: false,
                    }),
                    Err((r, detail)) => reject(tally, id, &cand, &approach, r, detail),
                }
            }
        }
    }
    counts.grips = id;

    // Steps 1.3 and 3, best first.
    let mut feasible = 0usize;
    let mut clear: Vec<(Queued, SweepOutcome)> = Vec::new();
    let mut pairs_clear: Vec<usize> = Vec::new();
    let mut deferred: Vec<Queued> = Vec::new();
    loop {
        if pairs_clear.len() > ALTERNATIVES {
            break;
        }
        let Some(best) = queue
            .iter()
            .enumerate()
            .min_by_key(|(_, q)| queue_key(q))
            .map(|(i, _)| i)
        else {
            break;
        };
        let mut q = queue.swap_remove(best);
        // Its score was optimistic. A bound made before the memory learned more directions is
        // tightened first (cheap); otherwise the exact epsilon is computed. Either way it goes
        // back into the queue, to come out again only if it is still the best.
        if q.eval.epsilon_l1.is_none() && q.bound_version < memory.version() {
            if let Ok(b) = evaluate::epsilon_bound(inp.ctx, &q.cand, q.eval.patch_radius, &memory) {
                q.eval.epsilon_bound = q.eval.epsilon_bound.min(b);
                q.score = score_of(inp, &q.cand, &q.eval, q.eval.epsilon_bound);
            }
            q.bound_version = memory.version();
            queue.push(q);
            continue;
        }
        if q.eval.epsilon_l1.is_none() {
            match examine_quality(inp, &mut memory, &mut q) {
                Ok(()) => queue.push(q),
                Err((r, detail)) => reject(tally, q.id, &q.cand, &q.approach, r, detail),
            }
            continue;
        }
        // The squeeze must also hold the load by the exact force distribution (the slip
        // formulas assume parallel faces): raised to it, times the safety factor, when it is
        // short, or refused when the hand cannot give that much.
        if !q.squeeze_checked {
            q.squeeze_checked = true;
            if let Some(need) = evaluate::least_squeeze(inp.ctx, &q.cand, q.eval.patch_radius)
                && need > q.eval.force
            {
                let want = need * inp.ctx.safety;
                if want > inp.force_limit {
                    reject(
                        tally,
                        q.id,
                        &q.cand,
                        &q.approach,
                        Reason::ForceLimit,
                        format!(
                            "the least forces that hold the load need {need:.1} N per finger, \
                             {want:.1} N with the safety factor; {:.1} N allowed",
                            inp.force_limit
                        ),
                    );
                    continue;
                }
                q.eval.force = want;
                q.score = score_of(inp, &q.cand, &q.eval, q.eval.epsilon_l1.unwrap_or(0.0));
                queue.push(q);
                continue;
            }
        }
        // Alternatives come from other pairs first: another grip of a pair already clear is
        // examined only if the distinct pairs run out.
        if pairs_clear.contains(&q.pair) {
            deferred.push(q);
            continue;
        }
        let tilt = tilts(&q.cand);
        let clearance = jaw.clearance_for(2.0 * tilt[0].max(tilt[1]));
        let pose = pose_of(&q.cand, &q.approach);
        let refinable = q.tries < REACH_TRIES;
        match collision::at_grip(
            inp.model,
            &jaw,
            &pose,
            clearance,
            support.map(|z| (z, inp.support_clearance)),
            refinable,
        )? {
            Some(hit) if hit.reason == Reason::PalmCollision && refinable => {
                let shift = q.shift + hit.depth + 1e-3;
                let Some(pair) = set.pairs.get(q.pair) else {
                    continue;
                };
                match place(inp, &set, pair, &q.approach, shift) {
                    Err(detail) => reject(
                        tally,
                        q.id,
                        &q.cand,
                        &q.approach,
                        Reason::OutOfReach,
                        detail,
                    ),
                    Ok(cand) => match assess(inp, &set, &memory, &cand, &q.approach) {
                        Ok((eval, score)) => queue.push(Queued {
                            cand,
                            eval,
                            score,
                            shift,
                            tries: q.tries + 1,
                            bound_version: memory.version(),
                            squeeze_checked: false,
                            ..q
                        }),
                        Err((r, detail)) => reject(tally, q.id, &cand, &q.approach, r, detail),
                    },
                }
                continue;
            }
            Some(hit) => {
                reject(tally, q.id, &q.cand, &q.approach, hit.reason, hit.detail);
                continue;
            }
            None => {}
        }
        feasible += 1;
        counts.swept += 1;
        let verdict = sweep(&pose, clearance)?;
        match verdict {
            Some((reason, detail)) => reject(tally, q.id, &q.cand, &q.approach, reason, detail),
            None => {
                let outcome = SweepOutcome::Clear;
                if !pairs_clear.contains(&q.pair) {
                    pairs_clear.push(q.pair);
                }
                clear.push((q, outcome));
            }
        }
    }
    // Too few distinct pairs: fill with the other grips of clear pairs, best first. Their
    // scores are exact; a palm collision here is a rejection (no further move back).
    deferred.sort_by_key(queue_key);
    for q in deferred {
        if clear.len() > ALTERNATIVES {
            counts.unexamined += 1;
            continue;
        }
        let tilt = tilts(&q.cand);
        let clearance = jaw.clearance_for(2.0 * tilt[0].max(tilt[1]));
        let pose = pose_of(&q.cand, &q.approach);
        if let Some(hit) = collision::at_grip(
            inp.model,
            &jaw,
            &pose,
            clearance,
            support.map(|z| (z, inp.support_clearance)),
            false,
        )? {
            reject(tally, q.id, &q.cand, &q.approach, hit.reason, hit.detail);
            continue;
        }
        feasible += 1;
        counts.swept += 1;
        let verdict = sweep(&pose, clearance)?;
        match verdict {
            Some((reason, detail)) => reject(tally, q.id, &q.cand, &q.approach, reason, detail),
            None => clear.push((q, SweepOutcome::Clear)),
        }
    }
    // The robust term (planner.weight_robust), for the clear grips only: a Monte Carlo figure
    // is too dear for every candidate (evaluate::robust_of).
    for (q, _) in &mut clear {
        let points = evaluate::pair_points(&q.cand);
        evaluate::add_robust(
            inp.ctx,
            inp.weights,
            &points,
            q.eval.patch_radius,
            &mut q.score,
        );
    }
    clear.sort_by_key(|c| queue_key(&c.0));
    counts.feasible = feasible;
    counts.clear = clear.len();
    counts.unexamined += queue.len();

    // The chosen grip, then the best of each other pair, then the rest in rank order.
    let mut order: Vec<usize> = Vec::new();
    if !clear.is_empty() {
        order.push(0);
        let mut seen = vec![clear[0].0.pair];
        for (i, (q, _)) in clear.iter().enumerate().skip(1) {
            if order.len() <= ALTERNATIVES && !seen.contains(&q.pair) {
                seen.push(q.pair);
                order.push(i);
            }
        }
        for i in 1..clear.len() {
            if order.len() <= ALTERNATIVES && !order.contains(&i) {
                order.push(i);
            }
        }
    }
    // The alternatives in score order (the choice of them preferred other pairs).
    if let Some((_, rest)) = order.split_first_mut() {
        rest.sort_by_key(|i| clear.get(*i).map(|(q, _)| queue_key(q)));
    }
    let mut ranked = Vec::new();
    let mut phases_out = Vec::new();
    for (k, i) in order.iter().enumerate() {
        let Some((q, outcome)) = clear.get(*i) else {
            continue;
        };
        let pair = &q.cand;
        // The full report (both epsilons, the rank) for the chosen grip; alternatives show
        // eps_L1 only.
        let quality = if k == 0 {
            match evaluate::quality_of(inp.ctx, &q.cand, q.eval.patch_radius) {
                Ok(r) => Some(r),
                Err(m) => {
                    notes.push(format!("quality of candidate {}: {m}", q.id));
                    None
                }
            }
        } else {
            None
        };
        let r = ranked_grip(inp, q, quality.as_ref())?;
        if k == 0 {
            if !pair.margin_met {
                notes.push(
                    "the chosen pads overhang the faces' overlap: the faces are smaller than a pad"
                        .into(),
                );
            }
            phases_out = phases::two_finger(
                &TwoFingerGrip {
                    point: pair.pad_centre,
                    approach: q.approach,
                    closing: pair.closing,
                    contacts: &pair.contacts,
                    normals: &pair.normals,
                    width: pair.width,
                    pre_grasp_width: r.grip.pre_grasp_width,
                    standoff: inp.standoff,
                    force: q.eval.force,
                    force_limit: inp.force_limit,
                    patch_radius: q.eval.patch_radius,
                    sweep: Some(outcome.clone()),
                },
                inp.ctx,
                &world,
            );
        }
        ranked.push(r);
    }
    let friction_refused = set
        .census
        .rejected
        .iter()
        .any(|(r, _)| *r == geometry::PairRejection::FrictionCone);
    let third_finger = (ranked.is_empty() && friction_refused)
        .then(|| {
            super::third_finger::advise_any(
                inp.model.mesh(),
                &set.facets,
                inp.ctx.mu,
                2.0 * inp.ctx.mu.max(0.0).atan(),
                support,
                &world,
            )
        })
        .flatten();
    Ok((
        Outcome {
            ranked,
            phases: phases_out,
            counts,
            min_facet_area: set.min_facet_area,
            third_finger,
        },
        set.antipodal_run,
    ))
}

fn ranked_grip(
    inp: &Inputs<'_>,
    f: &Queued,
    quality: Option<&mechanics::QualityReport>,
) -> Result<Ranked, PlanError> {
    let pair = &f.cand;
    let world = |p: &Point3<f64>| inp.placement.world(p);
    let pose = pose_of(pair, &f.approach);
    let e = &f.eval;
    let eps_l1 = e.epsilon_l1.unwrap_or(0.0);
    let pre = (pair.width + 2.0 * APPROACH_CLEARANCE).min(inp.strategy.max_opening.max(pair.width));
    let contacts = ["a", "b"]
        .iter()
        .zip(pair.contacts.iter().zip(pair.normals.iter()))
        .map(|(name, (p, n))| GripContact {
            point: world(p),
            normal: v3(n),
            finger: (*name).to_string(),
            area: e.patch_area,
        })
        .collect();
    let above_support = match inp.placement.support_in_model() {
        Some(z0) => Some(collision::lowest_point(&jaw_of(inp), &pose)?.0 - z0),
        None => None,
    };
    let grip = Grip {
        candidate: f.id,
        source: pair.source,
        position: world(&pair.pad_centre),
        contact_centre: world(&pair.point),
        above_support,
        approach: v3(&f.approach),
        closing: v3(&pair.closing),
        orientation: orientation(&pose)?,
        width: pair.width,
        pre_grasp_width: pre,
        force: e.force,
        force_limit: inp.force_limit,
        contacts,
        com_distance: e.com_distance,
        pad_inside_face: pair.margin_met,
    };
    let safety = inp.ctx.safety;
    let achieved = |required: f64| (required > 0.0).then(|| safety * e.force / required);
    let margins = Margins {
        translational: Some(SlipMargin {
            check: e.translational,
            safety_achieved: achieved(e.translational.per_jaw),
        }),
        rotational: Some(SlipMargin {
            check: (&e.rotational).into(),
            safety_achieved: achieved(e.rotational.per_jaw),
        }),
        twist: e.twist,
        force_closure: quality.map_or(eps_l1 > 0.0, |q| q.force_closure),
        rank: quality.map_or(6, |q| q.rank),
        epsilon_l1: quality.map_or(eps_l1, |q| q.epsilon_l1),
        epsilon_linf: quality.map_or(0.0, |q| q.epsilon_linf),
        graspability: Some(e.graspability.clone()),
        cone_margin: Some(e.nguyen.margin),
        com_distance: e.com_distance,
        eccentricity: e.eccentricity,
        contact_area: e.patch_area,
        force_reserve: inp.force_limit - e.force,
        force_utilisation: e.force / inp.force_limit.max(f64::MIN_POSITIVE),
        // Every check by name, for the chosen grip (the one with the full quality report).
        stability: quality.and_then(|q| {
            evaluate::stability(
                inp.ctx,
                &evaluate::pair_points(pair),
                &evaluate::GripSummary {
                    patch_radius: e.patch_radius,
                    force: e.force,
                    force_limit: inp.force_limit,
                    force_closure: q.force_closure,
                    epsilon_l1: q.epsilon_l1,
                },
            )
        }),
    };
    Ok(Ranked {
        grip,
        score: f.score.clone(),
        margins,
        epsilon_l1: quality.map_or(eps_l1, |q| q.epsilon_l1),
    })
}

fn jaw_of(inp: &Inputs<'_>) -> geometry::ParallelJaw {
    collision::jaw(inp.hand, inp.strategy)
}

/// Candidate source names for text.
pub fn source_name(s: Source) -> &'static str {
    match s {
        Source::FacePair => "face pair",
        Source::Antipodal => "antipodal pair",
        Source::Triple => "contact triple",
    }
}
