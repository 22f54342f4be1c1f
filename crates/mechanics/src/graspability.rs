//! The graspability of a face pair (Fearing 1986, as Bhola Thapa states it in "Automatic
//! Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object").
//!
//! Two fingers squeeze along one line on two faces whose planes meet at the vertex angle `psi`
//! (`psi = 0` for parallel faces). The force angles (each finger force against its face normal,
//! counter-clockwise) satisfy `alpha1 = alpha2 + psi`, and both must lie within the friction
//! angle `phi = atan mu`, so the pair can be held only when `|psi| <= 2 atan mu`; the least
//! friction that holds is `mu = tan(|psi| / 2)`. Parallel faces need none; perpendicular faces
//! need `mu >= 1`; faces subtending more than 90 degrees cannot be held by two fingers at
//! `mu <= 1`.
//!
//! The boundary `|psi| = 2 atan mu` counts as holding (forces on the cone edges: equilibrium,
//! with no margin). Thapa writes the condition strictly, but also says the least friction
//! `tan(|psi| / 2)` holds and that parallel faces hold without friction, which a strict test
//! would deny at `psi = 0, mu = 0`. Callers that need a margin read [`Graspability::margin`].

use nalgebra::Vector3;
use serde::Serialize;

use super::error::MechanicsError;

/// Rounding allowance of the boundary test (radians).
const ANGLE_TOL: f64 = 1e-12;

/// True when two fingers can hold faces meeting at `psi` (radians) with friction `mu`:
/// `|psi| <= 2 atan mu` (see the module doc on the boundary).
pub fn graspable(psi: f64, mu: f64) -> bool {
    psi.abs() <= 2.0 * mu.max(0.0).atan() + ANGLE_TOL
}

/// The least friction coefficient that holds faces meeting at `psi`: `tan(|psi| / 2)`;
/// `None` when `|psi| >= pi` (no friction suffices).
pub fn min_friction(psi: f64) -> Option<f64> {
    let a = psi.abs();
    (a < std::f64::consts::PI).then(|| (a / 2.0).tan())
}

/// The largest vertex angle two fingers hold with friction `mu`: `2 atan mu` (radians).
pub fn max_vertex_angle(mu: f64) -> f64 {
    2.0 * mu.max(0.0).atan()
}

/// The vertex angle between two faces from their inward normals: the angle by which `n1` and
/// `n2` deviate from being opposite, `acos(-n1 . n2)` (0 for parallel, opposed faces).
pub fn vertex_angle(n1: &Vector3<f64>, n2: &Vector3<f64>) -> Result<f64, MechanicsError> {
    let l1 = n1.norm();
    let l2 = n2.norm();
    if !(l1.is_finite() && l1 > 1e-12) {
        return Err(MechanicsError::contact(
            0,
            "normal",
            "must be a non-zero finite vector",
        ));
    }
    if !(l2.is_finite() && l2 > 1e-12) {
        return Err(MechanicsError::contact(
            1,
            "normal",
            "must be a non-zero finite vector",
        ));
    }
    Ok((-n1.dot(n2) / (l1 * l2)).clamp(-1.0, 1.0).acos())
}

/// The graspability verdict on one face pair, with the numbers behind it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Graspability {
    /// Vertex angle between the faces (rad).
    pub psi: f64,
    /// Friction coefficient assumed.
    pub mu: f64,
    /// `atan mu` (rad).
    pub friction_angle: f64,
    /// `2 atan mu` (rad): the largest graspable vertex angle.
    pub max_vertex_angle: f64,
    /// `tan(|psi| / 2)`, or `None` when no friction suffices.
    pub min_friction: Option<f64>,
    /// `|psi| <= 2 atan mu`.
    pub graspable: bool,
    /// `2 atan mu - |psi|` (rad): non-negative when graspable.
    pub margin: f64,
}

/// The full graspability verdict for `psi` (rad) and `mu`.
pub fn graspability(psi: f64, mu: f64) -> Result<Graspability, MechanicsError> {
    let psi = super::error::finite("psi", psi)?;
    let mu = super::error::non_negative("mu", mu)?;
    let max = max_vertex_angle(mu);
    Ok(Graspability {
        psi,
        mu,
        friction_angle: mu.atan(),
        max_vertex_angle: max,
        min_friction: min_friction(psi),
        graspable: graspable(psi, mu),
        margin: max - psi.abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_values() {
        for (mu, deg) in [(0.3, 33.398), (0.5, 53.130), (1.0, 90.0)] {
            assert!((max_vertex_angle(mu).to_degrees() - deg).abs() < 5e-4);
            let psi = max_vertex_angle(mu);
            assert!((min_friction(psi).unwrap() - mu).abs() < 1e-12);
        }
        // Parallel faces hold without friction; the least friction holds.
        assert!(graspable(0.0, 0.0));
        assert!(graspable(max_vertex_angle(0.5), 0.5));
        assert!(!graspable(max_vertex_angle(0.5) + 1e-9, 0.5));
        assert!(graspable(0.1f64.to_radians(), 0.01));
        assert!(!graspable(91f64.to_radians(), 1.0));
        assert_eq!(min_friction(0.0), Some(0.0));
        assert_eq!(min_friction(4.0), None);
    }

    #[test]
    fn vertex_angle_of_normals() {
        let a = vertex_angle(&Vector3::x(), &-Vector3::x()).unwrap();
        assert!(a.abs() < 1e-12);
        let b = vertex_angle(&Vector3::x(), &Vector3::y()).unwrap();
        assert!((b - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(vertex_angle(&Vector3::zeros(), &Vector3::x()).is_err());
    }
}
