//! The parallel-jaw gripper as boxes, placed by a grip pose (g, v_a, v_o, opening), and its
//! interference with the object (step 1.3 of Bhola Thapa, "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object").
//!
//! Gripper frame: origin at the grip point g (the middle between the pads), x along the closing
//! direction v_o, z along the approach direction v_a (from the palm towards the fingertips),
//! y = z x x. The pads' centres sit at x = -/+ opening/2, z = 0. Each finger is a box of
//! `finger_thickness` (x) by `finger_width` (y) by `finger_length` (z), its tip `pad_length`/2
//! beyond g along v_a; the palm box sits behind the fingers' roots and spans at least both fingers.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query::{contact, intersection_test};
use parry3d_f64::shape::Cuboid;

use super::convert::{frame_isometry, to_pose, to_vv};
use super::error::GeometryError;
use super::model::ObjectModel;

/// Distance (m) below which a pad counts as resting on a face rather than penetrating it.
pub const CONTACT_TOLERANCE: f64 = 1e-4;

/// A parallel-jaw gripper in plain numbers (metres).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ParallelJaw {
    /// Finger size across the pad (y).
    pub finger_width: f64,
    /// Finger size along the approach (z).
    pub finger_length: f64,
    /// Finger size along the closing direction (x).
    pub finger_thickness: f64,
    /// Pad size across (y) and along the approach (z); used for margins.
    pub pad_width: f64,
    /// The pad's length along the approach (m).
    pub pad_length: f64,
    /// Palm box: along x (at least spanning both fingers), y, z.
    pub palm: [f64; 3],
    /// The widest the jaw opens (m).
    pub max_opening: f64,
}

impl ParallelJaw {
    /// Every dimension positive and finite.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let dims = [
            ("finger_width", self.finger_width),
            ("finger_length", self.finger_length),
            ("finger_thickness", self.finger_thickness),
            ("pad_width", self.pad_width),
            ("pad_length", self.pad_length),
            ("palm x", self.palm[0]),
            ("palm y", self.palm[1]),
            ("palm z", self.palm[2]),
            ("max_opening", self.max_opening),
        ];
        for (name, value) in dims {
            if !(value.is_finite() && value > 0.0) {
                return Err(GeometryError::InvalidParameter {
                    name,
                    value,
                    expected: "a positive length",
                });
            }
        }
        Ok(())
    }

    /// Clearance for [`interference`] on faces at angle `psi` (rad) to each other: flat pads
    /// touch such faces at an edge, so the pad's far corner stands half its diagonal times
    /// tan(psi/2) off the face; [`CONTACT_TOLERANCE`] is added for round-off.
    pub fn clearance_for(&self, psi: f64) -> f64 {
        let half_diagonal = 0.5 * self.pad_width.hypot(self.pad_length);
        half_diagonal * (0.5 * psi.abs()).min(1.5).tan() + CONTACT_TOLERANCE
    }

    /// Half the pad's smaller side: a margin that keeps the pad centre inside a face's outline.
    pub fn pad_margin(&self) -> f64 {
        0.5 * self.pad_width.min(self.pad_length)
    }

    /// The three boxes of the gripper at `pose`, fingers `clearance` further apart than the
    /// pose's opening on each side.
    pub fn boxes(&self, pose: &GripPose, clearance: f64) -> Result<[PlacedBox; 3], GeometryError> {
        let frame = pose.frame()?;
        let half_open = 0.5 * pose.opening + clearance.max(0.0);
        let t = self.finger_thickness;
        let tip = 0.5 * self.pad_length;
        let finger_z = tip - 0.5 * self.finger_length;
        let finger_half = Vector3::new(0.5 * t, 0.5 * self.finger_width, 0.5 * self.finger_length);
        let palm_x = self.palm[0].max(2.0 * (half_open + t));
        let palm_half = Vector3::new(0.5 * palm_x, 0.5 * self.palm[1], 0.5 * self.palm[2]);
        let palm_z = tip - self.finger_length - 0.5 * self.palm[2];
        let at = |x: f64, z: f64| frame * Isometry3::translation(x, 0.0, z);
        Ok([
            PlacedBox {
                part: GripperPart::FingerA,
                pose: at(-(half_open + 0.5 * t), finger_z),
                half_extents: finger_half,
            },
            PlacedBox {
                part: GripperPart::FingerB,
                pose: at(half_open + 0.5 * t, finger_z),
                half_extents: finger_half,
            },
            PlacedBox {
                part: GripperPart::Palm,
                pose: at(0.0, palm_z),
                half_extents: palm_half,
            },
        ])
    }
}

/// A grip pose: grip point g, approach direction v_a, closing direction v_o, opening width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripPose {
    /// The gripper frame's origin g, the pads' centre (model frame).
    pub point: Point3<f64>,
    /// The approach direction v_a (unit): the gripper frame's z.
    pub approach: Vector3<f64>,
    /// The closing direction v_o (unit): the gripper frame's x.
    pub closing: Vector3<f64>,
    /// The opening between the pads (m).
    pub opening: f64,
}

impl GripPose {
    /// The gripper frame (x = v_o, z = v_a); v_a is made exactly perpendicular to v_o.
    pub fn frame(&self) -> Result<Isometry3<f64>, GeometryError> {
        let bad = |name, value| GeometryError::InvalidParameter {
            name,
            value,
            expected: "a non-zero direction, approach not parallel to closing",
        };
        let x = self
            .closing
            .try_normalize(1e-12)
            .ok_or(bad("closing", self.closing.norm()))?;
        let z = (self.approach - x * x.dot(&self.approach))
            .try_normalize(1e-9)
            .ok_or(bad("approach", self.approach.norm()))?;
        if !(self.point.coords.iter().all(|c| c.is_finite()) && self.opening.is_finite()) {
            return Err(bad("point", f64::NAN));
        }
        let y = z.cross(&x);
        Ok(frame_isometry(&self.point, &x, &y, &z))
    }
}

/// Which part of the gripper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GripperPart {
    /// The finger on the -v_o side (face a of a face pair).
    FingerA,
    /// The finger on the +v_o side.
    FingerB,
    /// The palm (the hand's housing) behind the fingers.
    Palm,
}

/// A box placed in the object's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedBox {
    /// Which part of the gripper the box is.
    pub part: GripperPart,
    /// The box's pose (object frame).
    pub pose: Isometry3<f64>,
    /// Its half extents along its own axes (m).
    pub half_extents: Vector3<f64>,
}

impl PlacedBox {
    pub(crate) fn cuboid(&self) -> Cuboid {
        Cuboid::new(to_vv(&self.half_extents))
    }
}

/// A gripper part that overlaps the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interference {
    /// The part that overlaps.
    pub part: GripperPart,
    /// Penetration depth (m), 0 when only touching.
    pub depth: f64,
}

/// Parts of the gripper at `pose` that overlap the object, fingers moved `clearance` outward so
/// that pads resting on the contact faces do not count. Boxes wholly inside a mesh are not
/// detected (a mesh is a surface to parry); with the pads outside the faces that cannot happen.
pub fn interference(
    model: &ObjectModel,
    jaw: &ParallelJaw,
    pose: &GripPose,
    clearance: f64,
) -> Result<Vec<Interference>, GeometryError> {
    jaw.validate()?;
    let (shape, shape_pose) = model.exact_shape();
    let mut out = Vec::new();
    for b in jaw.boxes(pose, clearance)? {
        let bp = to_pose(&b.pose);
        let cub = b.cuboid();
        let hit = intersection_test(&bp, &cub, &shape_pose, shape.as_ref()).map_err(|_| {
            GeometryError::Unsupported {
                what: "box against the object's shape (intersection test)",
            }
        })?;
        if hit.intersecting {
            let depth = contact(&bp, &cub, &shape_pose, shape.as_ref(), 0.0)
                .ok()
                .flatten()
                .map(|c| (-c.dist).max(0.0))
                .unwrap_or(0.0);
            out.push(Interference {
                part: b.part,
                depth,
            });
        }
    }
    Ok(out)
}

/// The parts of the gripper at `pose` that overlap the object, as [`interference`] finds them
/// but without their penetration depths (each depth is a contact query, costly against a large
/// mesh; an overlap test stops at the first triangle it finds).
pub fn interfering_parts(
    model: &ObjectModel,
    jaw: &ParallelJaw,
    pose: &GripPose,
    clearance: f64,
) -> Result<Vec<GripperPart>, GeometryError> {
    jaw.validate()?;
    let (shape, shape_pose) = model.exact_shape();
    let mut out = Vec::new();
    for b in jaw.boxes(pose, clearance)? {
        let hit = intersection_test(&to_pose(&b.pose), &b.cuboid(), &shape_pose, shape.as_ref())
            .map_err(|_| GeometryError::Unsupported {
                what: "box against the object's shape (intersection test)",
            })?;
        if hit.intersecting {
            out.push(b.part);
        }
    }
    Ok(out)
}
