//! Three-contact grasps (a three-finger hand's tripod, precision disk and sphere, its wraps; a
//! human's circular precision grasps): contact triples synthesised round each principal axis
//! ([`geometry::contact_triples`]), each checked against the hand's aperture and the
//! support, evaluated with soft fingers (force closure, epsilon) and the least finger force that
//! holds the load with every force in its exact friction cone (a second-order cone programme),
//! ranked, and swept from the best down.
//!
//! The hand approaches along the triple's axis, from above when the axis allows (both ways when
//! the axis is horizontal). For the sweep the hand is modelled as a jaw: its palm, and two finger
//! boxes on the line from finger 1 through the axis, opened to the triple's diameter: an envelope
//! of the fingers, not their exact places.

use nalgebra::{Point3, Vector3};

use geometry::{ContactTriple, GripPose, TripleParams, contact_triples};
use mechanics::{Contact, ContactModel, QualityParams, quality};

use super::PlanError;
use super::candidates::PAD_INDENTATION;
use super::collision;
use super::filters::{Reason, Tally};
use super::phases::{distribution_check, stable_grasp};
use super::rank::{self, Criteria};
use super::result::{
    CandidateCounts, Grip, GripContact, Margins, Phase, RejectionExample, Score, SlipMargin, Source,
};
use super::settings::{APPROACH_CLEARANCE, CONE_EDGES};
use super::two_finger::{ALTERNATIVES, Inputs, Outcome, Ranked, orientation};

/// A three-contact grip that passed the mechanics, waiting for the sweep.
struct Feasible {
    id: usize,
    triple: usize,
    approach: Vector3<f64>,
    closing: Vector3<f64>,
    opening: f64,
    patch_radius: f64,
    force: f64,
    epsilon_l1: f64,
    epsilon_linf: f64,
    rank: usize,
    score: Score,
}

impl Feasible {
    /// The hand's pose for this grip of `triple`: at the contacts' centre, along its approach.
    fn pose(&self, triple: &ContactTriple) -> GripPose {
        GripPose {
            point: triple.centre,
            approach: self.approach,
            closing: self.closing,
            opening: self.opening,
        }
    }
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Approach directions of a triple: along its axis, from above where possible.
fn approaches(axis: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let down = -Vector3::z();
    let a = if axis.dot(&down) >= 0.0 { *axis } else { -axis };
    if a.dot(&down) < 0.1 {
        vec![a, -a]
    } else {
        vec![a]
    }
}

/// Runs the three-contact search.
pub fn search(inp: &Inputs<'_>, tally: &mut Tally) -> Result<Outcome, PlanError> {
    let placement = inp.placement;
    let world = |p: &Point3<f64>| placement.world(p);
    let triples: Vec<ContactTriple> = contact_triples(inp.model, &TripleParams::default())?;
    let mut counts = CandidateCounts {
        triples: triples.len(),
        ..CandidateCounts::default()
    };
    let support = placement.support_in_model();
    let margin = 0.5 * inp.strategy.pad[0].min(inp.strategy.pad[1]);
    let pad_area = inp.strategy.pad[0] * inp.strategy.pad[1];
    let mut feasible = Vec::new();
    let mut id = 0usize;
    for (ti, t) in triples.iter().enumerate() {
        let axis = inp
            .model
            .oriented_box()
            .axes
            .get(t.axis_index)
            .copied()
            .unwrap_or(Vector3::z());
        let radial: Vec<f64> = t
            .contacts
            .iter()
            .map(|c| {
                let d = c.point - t.centre;
                (d - axis * d.dot(&axis)).norm()
            })
            .collect();
        let rmax = radial.iter().copied().fold(0.0, f64::max);
        let opening = 2.0 * rmax;
        let c0 = t.contacts[0].point - t.centre;
        let Some(closing) = (c0 - axis * c0.dot(&axis)).try_normalize(1e-12).map(|v| -v) else {
            continue;
        };
        for approach in approaches(&axis) {
            id += 1;
            let example = |detail: String| {
                move || RejectionExample {
                    candidate: Some(id),
                    source: Source::Triple,
                    detail,
                    position: Some(world(&t.centre)),
                    approach: Some(v3(&approach)),
                    closing: Some(v3(&closing)),
                    width: Some(opening),
                }
            };
            if opening > inp.strategy.max_opening {
                tally.reject(
                    Reason::TooWide,
                    example(format!(
                        "the contacts span {:.1} mm; the hand opens {:.1} mm",
                        opening * 1e3,
                        inp.strategy.max_opening * 1e3
                    )),
                );
                continue;
            }
            if opening < inp.strategy.min_opening {
                tally.reject(
                    Reason::TooNarrow,
                    example(format!("the contacts span {:.1} mm", opening * 1e3)),
                );
                continue;
            }
            if let Some(z0) = support {
                // A rounded fingertip meets a contact with the lower quarter of its thickness.
                let tip = 0.25 * inp.hand.finger_thickness;
                let low = t
                    .contacts
                    .iter()
                    .map(|c| c.point.z)
                    .fold(f64::INFINITY, f64::min);
                if low < z0 + tip || approach.z > 0.1 {
                    tally.reject(
                        Reason::SupportCollision,
                        example(if approach.z > 0.1 {
                            "the hand would come from below the support".to_string()
                        } else {
                            format!(
                                "a contact {:.1} mm above the support leaves no room for a fingertip",
                                ((low - z0) * 1e3).max(0.0)
                            )
                        }),
                    );
                    continue;
                }
            }
            let mean_r = radial.iter().sum::<f64>() / 3.0;
            let patch_radius = (2.0 * mean_r * PAD_INDENTATION)
                .sqrt()
                .min(margin)
                .max(1e-4);
            let contacts: Vec<Contact> = t
                .contacts
                .iter()
                .map(|c| Contact::new(c.point, c.inward_normal))
                .collect();
            let q = match quality(
                &contacts,
                &QualityParams {
                    mu: inp.ctx.mu,
                    edges: CONE_EDGES,
                    torque_scale: inp.ctx.torque_scale,
                    center: inp.ctx.com,
                    model: ContactModel::Soft,
                    patch_radius: Some(patch_radius),
                },
            ) {
                Ok(q) => q,
                Err(e) => {
                    tally.reject(Reason::Degenerate, example(e.to_string()));
                    continue;
                }
            };
            if !q.force_closure {
                tally.reject(
                    Reason::NoForceClosure,
                    example(format!("rank {} of 6", q.rank)),
                );
                continue;
            }
            if let Some(min) = inp.min_epsilon
                && q.epsilon_l1 < min
            {
                tally.reject(
                    Reason::LowEpsilon,
                    example(format!(
                        "epsilon {:.4} below planner.min_epsilon {:.4}",
                        q.epsilon_l1, min
                    )),
                );
                continue;
            }
            let pts: Vec<(Point3<f64>, Vector3<f64>)> = t
                .contacts
                .iter()
                .map(|c| (c.point, c.inward_normal))
                .collect();
            let force = match distribution_check(inp.ctx, &pts, patch_radius) {
                Some(d) if d.status == "solved" => d.max_normal,
                Some(d) => {
                    tally.reject(
                        Reason::NoForceClosure,
                        example(format!("no finger forces hold the load ({})", d.status)),
                    );
                    continue;
                }
                None => {
                    tally.reject(
                        Reason::Degenerate,
                        example("the force distribution could not be set up".into()),
                    );
                    continue;
                }
            };
            if force.is_nan() || force > inp.force_limit {
                tally.reject(
                    Reason::ForceLimit,
                    example(format!(
                        "needs {:.1} N per finger; {:.1} N allowed",
                        force, inp.force_limit
                    )),
                );
                continue;
            }
            let com_distance = (t.centre - inp.ctx.com).norm();
            let score = rank::score(
                &Criteria {
                    force,
                    force_limit: inp.force_limit,
                    com_distance,
                    radius: inp.ctx.radius,
                    contact_area: std::f64::consts::PI * patch_radius * patch_radius,
                    pad_area,
                    epsilon_l1: q.epsilon_l1,
                    twist: None,
                    slip: None,
                },
                inp.weights,
            );
            feasible.push(Feasible {
                id,
                triple: ti,
                approach,
                closing,
                opening,
                patch_radius,
                force,
                epsilon_l1: q.epsilon_l1,
                epsilon_linf: q.epsilon_linf,
                rank: q.rank,
                score,
            });
        }
    }
    counts.grips = id;
    counts.feasible = feasible.len();
    let quant = |s: f64| (s * 1e9).round() as i64;
    feasible.sort_by(|a, b| {
        quant(b.score.total)
            .cmp(&quant(a.score.total))
            .then(a.id.cmp(&b.id))
    });
    let jaw = geometry::ParallelJaw {
        max_opening: inp.strategy.max_opening,
        ..collision::jaw(inp.hand, inp.strategy)
    };
    jaw.validate()?;
    let mut chosen: Vec<(usize, geometry::SweepOutcome)> = Vec::new();
    for (fi, f) in feasible.iter().enumerate() {
        if chosen.len() > ALTERNATIVES {
            break;
        }
        let Some(t) = triples.get(f.triple) else {
            continue;
        };
        let pose = f.pose(t);
        counts.swept += 1;
        // The fingers end on the contacts: the object check allows a touch there.
        let verdict = collision::sweep(
            inp.scene,
            inp.model,
            placement,
            &jaw,
            &pose,
            inp.standoff,
            APPROACH_CLEARANCE,
            geometry::CONTACT_TOLERANCE,
        )?;
        match verdict {
            Some((reason, detail)) => tally.reject(reason, || RejectionExample {
                candidate: Some(f.id),
                source: Source::Triple,
                detail,
                position: Some(world(&t.centre)),
                approach: Some(v3(&f.approach)),
                closing: Some(v3(&f.closing)),
                width: Some(f.opening),
            }),
            None => chosen.push((fi, geometry::SweepOutcome::Clear)),
        }
    }
    counts.clear = chosen.len();
    // The robust term (planner.weight_robust), for the clear grips only, then their order again.
    for (fi, _) in &chosen {
        if let Some(f) = feasible.get_mut(*fi)
            && let Some(t) = triples.get(f.triple)
        {
            let points: Vec<_> = t
                .contacts
                .iter()
                .map(|c| (c.point, c.inward_normal))
                .collect();
            super::evaluate::add_robust(
                inp.ctx,
                inp.weights,
                &points,
                f.patch_radius,
                &mut f.score,
            );
        }
    }
    chosen.sort_by(|a, b| {
        let key = |i: usize| {
            feasible
                .get(i)
                .map_or((i64::MIN, usize::MAX), |f| (quant(f.score.total), f.id))
        };
        let (sa, ia) = key(a.0);
        let (sb, ib) = key(b.0);
        sb.cmp(&sa).then(ia.cmp(&ib))
    });
    counts.unexamined = feasible.len().saturating_sub(counts.swept);
    let mut ranked = Vec::new();
    let mut phases = Vec::new();
    for (k, (fi, outcome)) in chosen.iter().enumerate() {
        let (Some(f), Some(t)) = (
            feasible.get(*fi),
            feasible.get(*fi).and_then(|f| triples.get(f.triple)),
        ) else {
            continue;
        };
        let pose = f.pose(t);
        let area = std::f64::consts::PI * f.patch_radius * f.patch_radius;
        let pre = (f.opening + 2.0 * APPROACH_CLEARANCE).min(inp.strategy.max_opening);
        let com_distance = (t.centre - inp.ctx.com).norm();
        let grip = Grip {
            candidate: f.id,
            source: Source::Triple,
            position: world(&t.centre),
            contact_centre: world(&t.centre),
            // Three fingertips are checked against the support by their contacts' height, not
            // by a hand model.
            above_support: None,
            approach: v3(&f.approach),
            closing: v3(&f.closing),
            orientation: orientation(&pose)?,
            width: f.opening,
            pre_grasp_width: pre,
            force: f.force,
            force_limit: inp.force_limit,
            contacts: t
                .contacts
                .iter()
                .enumerate()
                .map(|(i, c)| GripContact {
                    point: world(&c.point),
                    normal: v3(&c.inward_normal),
                    finger: (i + 1).to_string(),
                    area,
                })
                .collect(),
            com_distance,
            pad_inside_face: true,
        };
        let translational = mechanics::slip::translational_grip(inp.ctx.load(), 3, inp.ctx.mu)
            .ok()
            .map(|tg| SlipMargin {
                check: tg,
                safety_achieved: (tg.per_jaw > 0.0).then(|| inp.ctx.safety * f.force / tg.per_jaw),
            });
        let margins = Margins {
            translational,
            rotational: None,
            twist: None,
            force_closure: true,
            rank: f.rank,
            epsilon_l1: f.epsilon_l1,
            epsilon_linf: f.epsilon_linf,
            graspability: None,
            cone_margin: None,
            com_distance,
            eccentricity: 0.0,
            contact_area: area,
            force_reserve: inp.force_limit - f.force,
            force_utilisation: f.force / inp.force_limit.max(f64::MIN_POSITIVE),
            // Every check by name, for the chosen grip.
            stability: (k == 0)
                .then(|| {
                    let points: Vec<_> = t
                        .contacts
                        .iter()
                        .map(|c| (c.point, c.inward_normal))
                        .collect();
                    super::evaluate::stability(
                        inp.ctx,
                        &points,
                        &super::evaluate::GripSummary {
                            patch_radius: f.patch_radius,
                            force: f.force,
                            force_limit: inp.force_limit,
                            force_closure: true,
                            epsilon_l1: f.epsilon_l1,
                        },
                    )
                })
                .flatten(),
        };
        if k == 0 {
            phases = triple_phases(inp, t, f, pre, outcome.clone(), &world);
        }
        ranked.push(Ranked {
            grip,
            score: f.score.clone(),
            margins,
            epsilon_l1: f.epsilon_l1,
        });
    }
    Ok(Outcome {
        ranked,
        phases,
        counts,
        min_facet_area: 0.0,
        third_finger: None,
    })
}

fn triple_phases(
    inp: &Inputs<'_>,
    t: &ContactTriple,
    f: &Feasible,
    pre: f64,
    sweep: geometry::SweepOutcome,
    world: &impl Fn(&Point3<f64>) -> [f64; 3],
) -> Vec<Phase> {
    let start = t.centre - f.approach * inp.standoff;
    let radial: Vec<f64> = t
        .contacts
        .iter()
        .map(|c| {
            let d = c.point - t.centre;
            (d - f.approach * d.dot(&f.approach)).norm()
        })
        .collect();
    let travel: Vec<f64> = radial.iter().map(|r| (0.5 * pre - r).max(0.0)).collect();
    let least = travel.iter().copied().fold(f64::INFINITY, f64::min);
    let first: Vec<String> = travel
        .iter()
        .enumerate()
        .filter(|(_, d)| (**d - least).abs() <= 1e-6)
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    let tilt: Vec<f64> = t
        .contacts
        .iter()
        .map(|c| {
            let d = t.centre - c.point;
            let radial_in = (d - f.approach * d.dot(&f.approach))
                .try_normalize(1e-12)
                .unwrap_or(c.inward_normal);
            c.inward_normal.dot(&radial_in).clamp(-1.0, 1.0).acos()
        })
        .collect();
    let check = distribution_check(
        inp.ctx,
        &t.contacts
            .iter()
            .map(|c| (c.point, c.inward_normal))
            .collect::<Vec<_>>(),
        f.patch_radius,
    );
    vec![
        Phase::Approach {
            summary: format!(
                "open to {:.1} mm, move {:.1} mm along the axis to the grip; slowly, with low stiffness",
                pre * 1e3,
                inp.standoff * 1e3
            ),
            pre_grasp_position: world(&start),
            direction: v3(&f.approach),
            standoff: inp.standoff,
            opening: pre,
            sweep: Some((&sweep).into()),
        },
        Phase::InitialTouch {
            summary: if first.len() == 3 {
                "the three fingers close radially and touch together".to_string()
            } else {
                format!(
                    "finger {} touches first; the others close radially onto their contacts",
                    first.join(" and ")
                )
            },
            first,
            travel,
            pad_tilt: tilt,
        },
        Phase::InitialGrab {
            summary: "the three normal forces do not meet in one point in general: friction at each fingertip takes up the remainder, within the cones by force closure".into(),
            alpha: None,
            friction_angle: inp.ctx.mu.max(0.0).atan(),
            curve: None,
            normal_couple: None,
            motion: super::result::Rotation::None,
            settles_at: None,
        },
        stable_grasp(f.force, 3, inp.force_limit, check),
    ]
}
