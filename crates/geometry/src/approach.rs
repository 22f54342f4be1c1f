//! Approach directions (step 1.2 of Bhola Thapa, "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object"): a finite, deterministic set of unit vectors
//! perpendicular to a closing direction.

use nalgebra::Vector3;

use super::convert::orthonormal_basis;
use super::error::GeometryError;

/// `count` approach directions v_a evenly spaced around `closing` (360/count degrees apart).
///
/// The first is the projection of `preferred` (for instance straight down, -z, for a top grasp)
/// onto the plane perpendicular to `closing`; if that projection vanishes, a fixed axis (the
/// world axis least aligned with `closing`, made perpendicular) is used. The rest
/// follow counter-clockwise about `closing`.
pub fn approach_directions(
    closing: &Vector3<f64>,
    preferred: &Vector3<f64>,
    count: usize,
) -> Result<Vec<Vector3<f64>>, GeometryError> {
    let n = closing
        .try_normalize(1e-12)
        .ok_or(GeometryError::InvalidParameter {
            name: "closing",
            value: closing.norm(),
            expected: "a non-zero, finite direction",
        })?;
    if count == 0 || count > 3600 {
        return Err(GeometryError::InvalidParameter {
            name: "count",
            value: count as f64,
            expected: "between 1 and 3600 directions",
        });
    }
    let projected = preferred - n * n.dot(preferred);
    let e1 = projected
        .try_normalize(1e-9)
        .unwrap_or_else(|| orthonormal_basis(&n).0);
    let e2 = n.cross(&e1);
    Ok((0..count)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / count as f64;
            e1 * a.cos() + e2 * a.sin()
        })
        .collect())
}

/// Approach directions every `step` radians (rounded to a whole number per turn).
pub fn approach_directions_every(
    closing: &Vector3<f64>,
    preferred: &Vector3<f64>,
    step: f64,
) -> Result<Vec<Vector3<f64>>, GeometryError> {
    if !(step.is_finite() && step > 0.0) {
        return Err(GeometryError::InvalidParameter {
            name: "step",
            value: step,
            expected: "a positive angle in radians",
        });
    }
    let count = (std::f64::consts::TAU / step).round().max(1.0);
    approach_directions(closing, preferred, count.min(3601.0) as usize)
}
