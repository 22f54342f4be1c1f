//! The stable resting poses of a problem's object, as plain data for `prehensile poses`: each as
//! the `pose rpy(...)` that sets the object from its file's coordinates onto that face.

use serde::Serialize;

use geometry::GeometryError;

use super::Problem;

/// One stable resting pose, from the source's own coordinates (a mesh file's after `scale`; a
/// primitive's canonical frame) to the pose on a support at z = 0.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StablePose {
    /// 1 for the most probable.
    pub rank: usize,
    /// Chance of coming to rest on this face (its own solid angle and what tips onto it).
    pub probability: f64,
    /// The face's own solid angle at the centre of mass over 4 pi.
    pub own_share: f64,
    /// Outward normal of the face in the file's frame.
    pub normal: [f64; 3],
    /// Face area (m^2).
    pub area: f64,
    /// Height of the centre of mass above the support (m).
    pub centre_height: f64,
    /// How far the centre of mass's projection lies inside the face's edge (m).
    pub margin: f64,
    /// URDF roll, pitch, yaw (rad): fixed axes x, then y, then z.
    pub rpy: [f64; 3],
    /// The translation `at` (m), applied after the rotation.
    pub at: [f64; 3],
    /// The same rotation as a unit quaternion x, y, z, w (w >= 0).
    pub orientation: [f64; 4],
}

/// The object's stable resting poses, most probable first; empty when it has no shape or mesh.
/// The object as loaded may already be posed (by its `pose` or a resting pose): the poses here
/// start from the file's coordinates all the same, so each can replace the problem's `pose`.
pub fn stable_poses(problem: &Problem) -> Result<Vec<StablePose>, GeometryError> {
    let Some(model) = &problem.model else {
        return Ok(Vec::new());
    };
    let poses = model.resting_poses_from_source()?;
    Ok(poses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (rpy, at) = p.rpy_at();
            StablePose {
                rank: i + 1,
                probability: p.probability,
                own_share: p.own_share,
                normal: p.normal.map(clean),
                area: p.area,
                centre_height: p.centre_height,
                margin: p.margin,
                rpy: rpy.map(clean),
                at: at.map(clean),
                orientation: p.orientation().map(clean),
            }
        })
        .collect())
}

/// Rounding residue (below 1e-12) printed as 0, and -0 as 0.
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 { 0.0 } else { x }
}
