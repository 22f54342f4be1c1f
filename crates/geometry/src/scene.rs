//! The scene around the object and the approach sweep (step 3 of Bhola Thapa, "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object"): the gripper moved from
//! a standoff along -v_a to the grip pose, with parry shape casts against the support plane, the
//! obstacles and the object itself.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::query::{ShapeCastOptions, cast_shapes};
use parry3d_f64::shape::{HalfSpace, Shape, SharedShape};

use super::convert::{to_pose, to_pv, to_vv};
use super::error::GeometryError;
use super::gripper::{GripPose, GripperPart, ParallelJaw};
use super::mesh::Mesh;
use super::model::ObjectModel;

/// Fraction of the sweep at its end within which touching the object is the grip itself.
const OBJECT_END_TOLERANCE: f64 = 1e-6;

/// An obstacle's shape.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A box of these edge lengths (m).
    Box {
        /// Edge lengths along the obstacle's own axes (m).
        size: [f64; 3],
    },
    /// A triangle mesh.
    Mesh {
        /// How many triangles it has.
        triangles: usize,
    },
}

/// A named obstacle placed in the scene (world frame).
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// The obstacle's name, for the plan's text.
    pub name: String,
    /// Its pose in the world.
    pub pose: Isometry3<f64>,
    kind: ObstacleShape,
    shape: SharedShape,
}

impl Obstacle {
    /// A box with full side lengths `size`, centred at `pose`.
    pub fn cuboid(
        name: impl Into<String>,
        size: [f64; 3],
        pose: Isometry3<f64>,
    ) -> Result<Obstacle, GeometryError> {
        for (i, s) in size.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(GeometryError::InvalidParameter {
                    name: ["obstacle size x", "obstacle size y", "obstacle size z"][i],
                    value: *s,
                    expected: "a positive length",
                });
            }
        }
        Ok(Obstacle {
            name: name.into(),
            pose,
            kind: ObstacleShape::Box { size },
            shape: SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
        })
    }

    /// A mesh obstacle (vertices in its own frame) placed at `pose`.
    pub fn mesh(
        name: impl Into<String>,
        mesh: &Mesh,
        pose: Isometry3<f64>,
    ) -> Result<Obstacle, GeometryError> {
        let points = mesh.vertices().iter().map(to_pv).collect();
        let shape = SharedShape::trimesh(points, mesh.triangles().to_vec()).map_err(|_| {
            GeometryError::InvalidParameter {
                name: "obstacle mesh triangles",
                value: mesh.triangles().len() as f64,
                expected: "a non-empty triangle mesh",
            }
        })?;
        Ok(Obstacle {
            name: name.into(),
            pose,
            kind: ObstacleShape::Mesh {
                triangles: mesh.triangles().len(),
            },
            shape,
        })
    }

    /// What the obstacle is made of.
    pub fn shape(&self) -> &ObstacleShape {
        &self.kind
    }
}

/// The object's surroundings, in the world frame: an optional support plane z = height (solid
/// below) and obstacles.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    /// The support plane's height in the world (m), if there is one.
    pub support_height: Option<f64>,
    /// The obstacles around the object.
    pub obstacles: Vec<Obstacle>,
}

/// What the approach sweep ran into.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SweepTarget {
    /// The support plane.
    Support,
    /// An obstacle of the scene.
    Obstacle {
        /// Its position in the scene's list.
        index: usize,
        /// Its name.
        name: String,
    },
    /// The object itself, met before the grip pose.
    Object,
}

/// The result of an approach sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum SweepOutcome {
    /// Nothing touched on the way from the standoff to the grip pose.
    Clear,
    /// The first contact: which part hit what, after travelling `distance` (m) of the standoff.
    Hit {
        /// What was hit.
        target: SweepTarget,
        /// The gripper's part that hit it.
        part: GripperPart,
        /// How far the gripper had travelled from the standoff (m).
        distance: f64,
    },
}

/// Parameters of the approach sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepParams {
    /// Distance from the pre-grasp pose to the grip pose along v_a (m).
    pub standoff: f64,
    /// Extra opening on each side during the approach (capped by the jaw's maximum opening).
    pub approach_clearance: f64,
}

/// Sweeps the open gripper from `standoff` behind the grip pose (along -v_a) to the grip pose.
/// `grip` is in the object's frame; `object_pose` places the object in the world.
pub fn sweep_approach(
    scene: &Scene,
    object: &ObjectModel,
    object_pose: &Isometry3<f64>,
    jaw: &ParallelJaw,
    grip: &GripPose,
    params: &SweepParams,
) -> Result<SweepOutcome, GeometryError> {
    sweep(scene, object, object_pose, jaw, grip, params, true)
}

/// [`sweep_approach`] against the support plane and the obstacles only, not the object (for a
/// caller that checks the object along the path another way: the gripper moves along its own
/// z axis, so the boxes' path is the boxes stretched by the standoff, an overlap test).
pub fn sweep_scene(
    scene: &Scene,
    object: &ObjectModel,
    object_pose: &Isometry3<f64>,
    jaw: &ParallelJaw,
    grip: &GripPose,
    params: &SweepParams,
) -> Result<SweepOutcome, GeometryError> {
    sweep(scene, object, object_pose, jaw, grip, params, false)
}

fn sweep(
    scene: &Scene,
    object: &ObjectModel,
    object_pose: &Isometry3<f64>,
    jaw: &ParallelJaw,
    grip: &GripPose,
    params: &SweepParams,
    with_object: bool,
) -> Result<SweepOutcome, GeometryError> {
    jaw.validate()?;
    if !(params.standoff.is_finite() && params.standoff >= 0.0) {
        return Err(GeometryError::InvalidParameter {
            name: "standoff",
            value: params.standoff,
            expected: "a length >= 0",
        });
    }
    let clearance = if params.approach_clearance.is_finite() {
        params.approach_clearance.max(0.0)
    } else {
        0.0
    };
    // The fingers open wider for the approach, but never past the jaw's maximum.
    let extra = (0.5 * (jaw.max_opening - grip.opening)).clamp(0.0, clearance);
    let world_grip = GripPose {
        point: object_pose * grip.point,
        approach: object_pose * grip.approach,
        closing: object_pose * grip.closing,
        opening: grip.opening,
    };
    let frame = world_grip.frame()?;
    let va: Vector3<f64> = frame * Vector3::z();
    let start_shift = Isometry3::translation(
        -va.x * params.standoff,
        -va.y * params.standoff,
        -va.z * params.standoff,
    );
    let velocity = to_vv(&(va * params.standoff));
    let (obj_shape, obj_local) = object.exact_shape();
    let obj_pose = to_pose(object_pose) * obj_local;

    let mut targets: Vec<(SweepTarget, parry3d_f64::math::Pose, &dyn Shape)> = Vec::new();
    let half_space;
    if let Some(h) = scene.support_height {
        half_space = HalfSpace::new(Vector::Z);
        targets.push((
            SweepTarget::Support,
            to_pose(&Isometry3::translation(0.0, 0.0, h)),
            &half_space,
        ));
    }
    for (index, o) in scene.obstacles.iter().enumerate() {
        targets.push((
            SweepTarget::Obstacle {
                index,
                name: o.name.clone(),
            },
            to_pose(&o.pose),
            o.shape.as_ref(),
        ));
    }
    if with_object {
        targets.push((SweepTarget::Object, obj_pose, obj_shape.as_ref()));
    }

    let options = ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    let mut best: Option<(f64, SweepTarget, GripperPart)> = None;
    for b in jaw.boxes(&world_grip, extra)? {
        let start = to_pose(&(start_shift * b.pose));
        let cub = b.cuboid();
        for (target, pose, shape) in &targets {
            let hit = cast_shapes(&start, velocity, &cub, pose, Vector::ZERO, *shape, options)
                .map_err(|_| GeometryError::Unsupported {
                    what: "a box swept against this shape (shape cast)",
                })?;
            if let Some(hit) = hit {
                let toi = hit.time_of_impact.clamp(0.0, 1.0);
                // Pads arriving on the contact faces touch the object at the very end: not a hit.
                if *target == SweepTarget::Object && toi >= 1.0 - OBJECT_END_TOLERANCE {
                    continue;
                }
                if best.as_ref().is_none_or(|(t, _, _)| toi < *t) {
                    best = Some((toi, target.clone(), b.part));
                }
            }
        }
    }
    Ok(match best {
        None => SweepOutcome::Clear,
        Some((toi, target, part)) => SweepOutcome::Hit {
            target,
            part,
            distance: toi * params.standoff,
        },
    })
}

/// Convenience: the world-frame pre-grasp point `standoff` behind the grip point.
pub fn pre_grasp_point(grip: &GripPose, standoff: f64) -> Point3<f64> {
    grip.point - grip.approach.try_normalize(1e-12).unwrap_or_default() * standoff
}
