//! The hand's collision model and its checks: interference with the object at the grip pose
//! (step 1.3), the support plane at the grip pose, and the approach sweep from the standoff
//! against the support, the obstacles and the object (step 3).

use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use geometry::{
    GripPose, GripperPart, ObjectModel, Obstacle, ParallelJaw, Scene, SweepOutcome, SweepParams,
    SweepTarget, interference, interfering_parts, sweep_scene,
};
use problem::Problem;

use super::PlanError;
use super::filters::Reason;
use super::realise::Strategy;
use super::result::target_text;
use super::settings::HandModel;

/// A jaw of the strategy's pads and the hand's fingers and palm.
pub fn jaw(hand: &HandModel, strategy: &Strategy) -> ParallelJaw {
    ParallelJaw {
        finger_width: strategy.finger_width,
        finger_length: hand.finger_length,
        finger_thickness: hand.finger_thickness,
        pad_width: strategy.pad[0],
        pad_length: strategy.pad[1],
        palm: strategy.palm.unwrap_or(hand.palm),
        max_opening: strategy.max_opening,
    }
}

/// Where the object stands: its model frame shifted along z so that its lowest point rests on
/// the support plane (x and y as in the model; primitives are centred on the origin). With no
/// scene, the model frame is the world frame.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    /// The model frame's offset from the world (m): the object stands on the support.
    pub offset: Vector3<f64>,
    /// The support plane's height in the world, if there is a scene.
    pub support: Option<f64>,
}

impl Placement {
    /// The placement of `model` in `problem`'s scene: its lowest point on the support plane.
    pub fn of(problem: &Problem, model: &ObjectModel) -> Placement {
        let has_scene = problem.fact("scene", "name").is_some();
        if !has_scene {
            return Placement {
                offset: Vector3::zeros(),
                support: None,
            };
        }
        let (lo, _) = model.mesh().bounds();
        Placement {
            offset: Vector3::new(0.0, 0.0, problem.support_height - lo.z),
            support: Some(problem.support_height),
        }
    }

    /// The placement as an isometry (a translation), model frame to world.
    pub fn iso(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.offset),
            nalgebra::UnitQuaternion::identity(),
        )
    }

    /// A model-frame point in the world.
    pub fn point(&self, p: &Point3<f64>) -> Point3<f64> {
        p + self.offset
    }

    /// A model-frame point in the world, as the plan's `[x, y, z]`.
    pub fn world(&self, p: &Point3<f64>) -> [f64; 3] {
        let w = self.point(p);
        [w.x, w.y, w.z]
    }

    /// The support plane's height in the model frame.
    pub fn support_in_model(&self) -> Option<f64> {
        self.support.map(|h| h - self.offset.z)
    }
}

/// The scene for sweeps: the support plane and the obstacle boxes.
pub fn scene(problem: &Problem, placement: &Placement) -> Result<Scene, PlanError> {
    let mut obstacles = Vec::new();
    for o in &problem.obstacles {
        let [x, y, z] = o.position;
        obstacles.push(Obstacle::cuboid(
            o.name.clone(),
            o.size,
            Isometry3::translation(x, y, z),
        )?);
    }
    Ok(Scene {
        support_height: placement.support,
        obstacles,
    })
}

/// How far the grip point must move back along -v_a so that the palm clears the object: the
/// fingers reach `finger_length - pad_length / 2` behind g, and the object must not extend
/// further towards the palm within the palm's footprint (step 1.3 of Thapa's "Automatic Grasping Techniques": "for each
/// feasible approach choose a grip g close to the centre of mass"). A millimetre of clearance
/// is added.
pub fn reach_shift(vertices: &[Point3<f64>], jaw: &ParallelJaw, pose: &GripPose) -> f64 {
    let x = pose.closing;
    let z = pose.approach;
    let y = z.cross(&x);
    let reach = jaw.finger_length - 0.5 * jaw.pad_length;
    let half_x = 0.5 * jaw.palm[0].max(pose.opening + 2.0 * jaw.finger_thickness);
    let half_y = 0.5 * jaw.palm[1].max(jaw.finger_width);
    let mut behind = f64::NEG_INFINITY;
    for v in vertices {
        let d = v - pose.point;
        if d.dot(&x).abs() <= half_x && d.dot(&y).abs() <= half_y {
            behind = behind.max(-d.dot(&z));
        }
    }
    if behind.is_finite() {
        (behind - reach + 1e-3).max(0.0)
    } else {
        0.0
    }
}

/// Why the hand cannot stand at a grip pose.
#[derive(Clone, Debug)]
pub struct Blocked {
    /// The rejection reason.
    pub reason: Reason,
    /// What collides, and by how much, for the plan's text.
    pub detail: String,
    /// How deep the part cuts in (m).
    pub depth: f64,
}

/// Why the hand cannot stand at a grip pose, if it cannot. `support` is the support plane's
/// height in the model frame and the clearance the hand keeps above it. The palm's depth (a
/// contact query, costly on a large mesh) is measured only when `palm_depth` asks for it.
pub fn at_grip(
    model: &ObjectModel,
    jaw: &ParallelJaw,
    pose: &GripPose,
    clearance: f64,
    support: Option<(f64, f64)>,
    palm_depth: bool,
) -> Result<Option<Blocked>, PlanError> {
    let parts = interfering_parts(model, jaw, pose, clearance)?;
    if let Some(p) = parts.iter().find(|p| **p != GripperPart::Palm) {
        return Ok(Some(Blocked {
            reason: Reason::FingerCollision,
            detail: format!("{} overlaps the object at the grip", part_name(*p)),
            depth: 0.0,
        }));
    }
    if parts.contains(&GripperPart::Palm) {
        if !palm_depth {
            return Ok(Some(Blocked {
                reason: Reason::PalmCollision,
                detail: "the palm overlaps the object at the grip".into(),
                depth: 0.0,
            }));
        }
        let depth = interference(model, jaw, pose, clearance)?
            .iter()
            .find(|h| h.part == GripperPart::Palm)
            .map_or(0.0, |h| h.depth);
        return Ok(Some(Blocked {
            reason: Reason::PalmCollision,
            detail: format!("the palm cuts {:.1} mm into the object", depth * 1e3),
            depth,
        }));
    }
    if let Some((z0, keep)) = support {
        let (lowest, part) = lowest_point(jaw, pose)?;
        // Round-off aside, the hand keeps the clearance; a pad may rest on the support only
        // when the clearance is 0.
        if lowest < z0 + keep - 1e-4 {
            let detail = if lowest < z0 {
                format!(
                    "{} reaches {:.1} mm below the support",
                    part_name(part),
                    (z0 - lowest) * 1e3
                )
            } else {
                format!(
                    "{} comes within {:.1} mm of the support; planner.support_clearance is {:.1} mm",
                    part_name(part),
                    (lowest - z0) * 1e3,
                    keep * 1e3
                )
            };
            return Ok(Some(Blocked {
                reason: Reason::SupportCollision,
                detail,
                depth: z0 + keep - lowest,
            }));
        }
    }
    Ok(None)
}

/// The lowest point (model frame z) of the hand's boxes at `pose`, and the part it belongs to.
pub fn lowest_point(jaw: &ParallelJaw, pose: &GripPose) -> Result<(f64, GripperPart), PlanError> {
    let mut lowest = f64::INFINITY;
    let mut part = GripperPart::Palm;
    for b in jaw.boxes(pose, 0.0)? {
        let h = b.half_extents;
        for i in 0..8 {
            let c = Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            );
            let z = (b.pose * c).z;
            if z < lowest {
                lowest = z;
                part = b.part;
            }
        }
    }
    Ok((lowest, part))
}

/// How far the hand must move back along -v_a from `pose` so that its lowest point stays
/// `keep` above the support at height `z0` (model frame): `Ok(0)` when it already does, `Err`
/// with the reason when moving back does not raise it enough to matter (an approach from the
/// side or from below, which only a different approach can cure).
pub fn support_shift(
    jaw: &ParallelJaw,
    pose: &GripPose,
    z0: f64,
    keep: f64,
) -> Result<Result<f64, String>, PlanError> {
    let (lowest, part) = lowest_point(jaw, pose)?;
    let needed = z0 + keep - lowest;
    if needed <= 0.0 {
        return Ok(Ok(0.0));
    }
    // Each metre back raises the hand by -v_a.z; below a twentieth (an approach within 3 deg of
    // the horizontal) the shift would leave the faces long before it cleared the support.
    let rise = -pose.approach.normalize().z;
    if rise.is_nan() || rise < 0.05 {
        return Ok(Err(format!(
            "{} reaches {:.1} mm below the fingertip clearance ({:.1} mm above the support), and this approach does not come from above",
            part_name(part),
            needed * 1e3,
            keep * 1e3
        )));
    }
    Ok(Ok(needed / rise))
}

fn part_name(p: GripperPart) -> &'static str {
    match p {
        GripperPart::FingerA => "finger a",
        GripperPart::FingerB => "finger b",
        GripperPart::Palm => "the palm",
    }
}

/// The approach sweep of a grip pose (model frame) in the world, the fingers opened by up to
/// `clearance` more on each side: `None` when clear, else why not. The gripper moves along its
/// own z axis, so the object along the path is an overlap test of the boxes stretched back by
/// the standoff (cheaper than a shape cast against a large mesh); the support and the obstacles
/// are swept by shape casts (geometry's `sweep_scene`). `grip_clearance` is the clearance the
/// pads keep at the grip.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    scene: &Scene,
    model: &ObjectModel,
    placement: &Placement,
    jaw: &ParallelJaw,
    pose: &GripPose,
    standoff: f64,
    clearance: f64,
    grip_clearance: f64,
) -> Result<Option<(Reason, String)>, PlanError> {
    let extra = (0.5 * (jaw.max_opening - pose.opening)).clamp(0.0, clearance.max(0.0));
    let open = extra.max(grip_clearance);
    let fingers = ParallelJaw {
        finger_length: jaw.finger_length + standoff,
        ..*jaw
    };
    let palm = ParallelJaw {
        palm: [jaw.palm[0], jaw.palm[1], jaw.palm[2] + standoff],
        ..*jaw
    };
    let finger_hit = interfering_parts(model, &fingers, pose, open)?
        .into_iter()
        .find(|p| *p != GripperPart::Palm);
    let hit = match finger_hit {
        Some(p) => Some(p),
        None => interfering_parts(model, &palm, pose, open)?
            .into_iter()
            .find(|p| *p == GripperPart::Palm),
    };
    if let Some(p) = hit {
        return Ok(Some((
            Reason::ApproachBlockedObject,
            format!(
                "{} meets the object on its way in from {:.1} mm",
                part_name(p),
                standoff * 1e3
            ),
        )));
    }
    let outcome = sweep_scene(
        scene,
        model,
        &placement.iso(),
        jaw,
        pose,
        &SweepParams {
            standoff,
            approach_clearance: clearance,
        },
    )?;
    Ok(blocked(&outcome))
}

/// The rejection reason and detail of a blocked sweep.
pub fn blocked(outcome: &SweepOutcome) -> Option<(Reason, String)> {
    match outcome {
        SweepOutcome::Clear => None,
        SweepOutcome::Hit {
            target,
            part,
            distance,
        } => {
            let reason = match target {
                SweepTarget::Support => Reason::ApproachBlockedSupport,
                SweepTarget::Obstacle { .. } => Reason::ApproachBlockedObstacle,
                SweepTarget::Object => Reason::ApproachBlockedObject,
            };
            Some((
                reason,
                format!(
                    "{} meets {} after {:.1} mm of the approach",
                    part_name(*part),
                    target_text(target),
                    distance * 1e3
                ),
            ))
        }
    }
}
