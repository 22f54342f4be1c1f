//! Fearing's force angles and their evolution as the object turns (figures 6-7 of Bhola Thapa,
//! "Automatic Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid
//! Object").
//!
//! Model: two fingers squeeze along a fixed line (the grip axis) on two faces of a planar part
//! whose planes meet at the vertex angle `psi`. The force angle `alpha_i` is the angle from face
//! `i`'s inward normal to the finger force, counter-clockwise; the geometry gives
//! `alpha1 = alpha2 + psi`. Parameterise the grip by its offset `delta` from the symmetric
//! placement: `alpha1 = psi / 2 + delta`, `alpha2 = -psi / 2 + delta`. When the part turns
//! counter-clockwise by `beta` its normals turn with it while the squeeze line stays, so both
//! angles fall by `beta`: `alpha_i(beta) = alpha_i(0) - beta`.
//!
//! A finger sticks when `|alpha_i| <= phi = atan mu` (the boundary is impending slip and counts
//! as sticking). Both stick for `beta` in `[delta0 - w, delta0 + w]` with `w = phi - |psi| / 2`:
//! the window is empty exactly when `|psi| > 2 phi`, the graspability limit.
//!
//! Motion: quasi-statically, a finger whose force leaves its cone slips and the part turns
//! about the other contact in the sense that brings the force back, i.e. counter-clockwise
//! (`beta` grows) when the offending angle is positive. With both fingers out, the one with the
//! larger excess over `phi` decides; when `|psi| > 2 phi` turning one force in pushes the other
//! out, so the part keeps rolling (Thapa's figure 7).

use nalgebra::{Point2, Vector2};
use serde::Serialize;

use super::contact::cross2;
use super::error::MechanicsError;

/// Rounding allowance on the cone test (radians).
const ANGLE_TOL: f64 = 1e-12;

/// Whether a finger sticks or slips.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FingerState {
    /// The force lies inside the friction cone.
    Stick,
    /// The force lies outside the friction cone: the finger slides.
    Slip,
}

/// A sense of rotation in the plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Rotation {
    /// Counter-clockwise (positive `beta`).
    Ccw,
    /// Clockwise.
    Cw,
    /// No rotation.
    None,
}

/// One sample of the force-angle curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ForceAngleSample {
    /// Rotation of the part (rad, counter-clockwise).
    pub beta: f64,
    /// Force angle at finger 1 (rad).
    pub alpha1: f64,
    /// Force angle at finger 2 (rad).
    pub alpha2: f64,
    /// Whether finger 1 sticks.
    pub finger1: FingerState,
    /// Whether finger 2 sticks.
    pub finger2: FingerState,
    /// The sense in which the part turns from here (none when both stick).
    pub rotation: Rotation,
}

/// The force angles of a two-finger grip over a range of part rotations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForceAngleCurve {
    /// Vertex angle between the gripped faces (rad).
    pub psi: f64,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// `atan mu` (rad).
    pub friction_angle: f64,
    /// Offset of the grip from the symmetric placement at `beta = 0` (rad).
    pub offset: f64,
    /// The rotations for which both fingers stick, `[low, high]`; `None` when `|psi| > 2 phi`.
    pub stable_window: Option<[f64; 2]>,
    /// The force angles at each sampled rotation.
    pub samples: Vec<ForceAngleSample>,
}

/// The state of the grip at one rotation `beta`.
pub fn force_angles_at(psi: f64, mu: f64, offset: f64, beta: f64) -> ForceAngleSample {
    let phi = mu.max(0.0).atan();
    let alpha1 = psi / 2.0 + offset - beta;
    let alpha2 = -psi / 2.0 + offset - beta;
    let state = |a: f64| {
        if a.abs() <= phi + ANGLE_TOL {
            FingerState::Stick
        } else {
            FingerState::Slip
        }
    };
    let e1 = alpha1.abs() - phi;
    let e2 = alpha2.abs() - phi;
    let rotation = if e1 <= ANGLE_TOL && e2 <= ANGLE_TOL {
        Rotation::None
    } else {
        let a = if e1 >= e2 { alpha1 } else { alpha2 };
        if a > 0.0 { Rotation::Ccw } else { Rotation::Cw }
    };
    ForceAngleSample {
        beta,
        alpha1,
        alpha2,
        finger1: state(alpha1),
        finger2: state(alpha2),
        rotation,
    }
}

/// The rotations for which both fingers stick (see the module doc).
pub fn stable_window(psi: f64, mu: f64, offset: f64) -> Option<[f64; 2]> {
    let w = mu.max(0.0).atan() - psi.abs() / 2.0;
    (w >= -ANGLE_TOL).then(|| {
        let w = w.max(0.0);
        [offset - w, offset + w]
    })
}

/// Where a part released at rotation `beta0` comes to rest: the nearest end of the stable
/// window (itself if inside); `None` when there is no window and it keeps rolling.
pub fn settles_at(psi: f64, mu: f64, offset: f64, beta0: f64) -> Option<f64> {
    stable_window(psi, mu, offset).map(|[lo, hi]| beta0.clamp(lo, hi))
}

/// Samples the force angles over `beta` in `[beta_min, beta_max]` (`samples` >= 2 points,
/// evenly spaced, both ends included).
pub fn force_angle_curve(
    psi: f64,
    mu: f64,
    offset: f64,
    beta_min: f64,
    beta_max: f64,
    samples: usize,
) -> Result<ForceAngleCurve, MechanicsError> {
    let psi = super::error::finite("psi", psi)?;
    let mu = super::error::non_negative("mu", mu)?;
    let offset = super::error::finite("offset", offset)?;
    let lo = super::error::finite("beta_min", beta_min)?;
    let hi = super::error::finite("beta_max", beta_max)?;
    if hi < lo {
        return Err(MechanicsError::parameter(
            "beta_max",
            format!("must not be below beta_min ({lo}), got {hi}"),
        ));
    }
    if !(2..=100_000).contains(&samples) {
        return Err(MechanicsError::parameter(
            "samples",
            format!("must be between 2 and 100000, got {samples}"),
        ));
    }
    let step = (hi - lo) / (samples - 1) as f64;
    let samples = (0..samples)
        .map(|i| force_angles_at(psi, mu, offset, lo + step * i as f64))
        .collect();
    Ok(ForceAngleCurve {
        psi,
        mu,
        friction_angle: mu.atan(),
        offset,
        stable_window: stable_window(psi, mu, offset),
        samples,
    })
}

/// Net effect of two finger forces on a planar part.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FingerCouple {
    /// `f1 + f2`: zero for an equal and opposite squeeze.
    pub net_force: [f64; 2],
    /// Moment about `center` (counter-clockwise positive).
    pub moment: f64,
    /// The sense the moment turns the part.
    pub rotation: Rotation,
}

/// The net force and moment of two finger forces `f1` at `p1` and `f2` at `p2` about `center`:
/// when the forces are not collinear they form a couple and the part turns (the initial-grab
/// phase). The moment counts as zero below `1e-12` of `|f| |p - center|`.
pub fn finger_couple(
    p1: &Point2<f64>,
    f1: &Vector2<f64>,
    p2: &Point2<f64>,
    f2: &Vector2<f64>,
    center: &Point2<f64>,
) -> FingerCouple {
    let r1 = p1 - center;
    let r2 = p2 - center;
    let m = cross2(&r1, f1) + cross2(&r2, f2);
    let scale = r1.norm() * f1.norm() + r2.norm() * f2.norm();
    let rotation = if m.abs() <= 1e-12 * scale {
        Rotation::None
    } else if m > 0.0 {
        Rotation::Ccw
    } else {
        Rotation::Cw
    };
    let net = f1 + f2;
    FingerCouple {
        net_force: [net.x, net.y],
        moment: m,
        rotation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relation_and_window() {
        let psi = 20f64.to_radians();
        let s = force_angles_at(psi, 0.5, 0.1, 0.3);
        assert!((s.alpha1 - s.alpha2 - psi).abs() < 1e-15);
        let [lo, hi] = stable_window(psi, 0.5, 0.1).unwrap();
        let w = 0.5f64.atan() - psi / 2.0;
        assert!((lo - (0.1 - w)).abs() < 1e-15 && (hi - (0.1 + w)).abs() < 1e-15);
        assert_eq!(force_angles_at(psi, 0.5, 0.1, 0.1).rotation, Rotation::None);
        assert!(stable_window(60f64.to_radians(), 0.5, 0.0).is_none());
    }

    #[test]
    fn finger_one_outside_turns_the_part_into_the_cone() {
        // Finger 1 far outside on the positive side: the part turns counter-clockwise and
        // settles at the low end of the window.
        let psi = 10f64.to_radians();
        let s = force_angles_at(psi, 0.3, 0.6, 0.0);
        assert_eq!(
            (s.finger1, s.finger2),
            (FingerState::Slip, FingerState::Slip)
        );
        assert_eq!(s.rotation, Rotation::Ccw);
        let [lo, _] = stable_window(psi, 0.3, 0.6).unwrap();
        assert_eq!(settles_at(psi, 0.3, 0.6, 0.0), Some(lo));
        let at = force_angles_at(psi, 0.3, 0.6, lo);
        assert_eq!(at.rotation, Rotation::None);
    }

    #[test]
    fn couple_sense() {
        let c = finger_couple(
            &Point2::new(-1.0, -0.2),
            &Vector2::new(1.0, 0.0),
            &Point2::new(1.0, 0.2),
            &Vector2::new(-1.0, 0.0),
            &Point2::origin(),
        );
        assert_eq!(c.rotation, Rotation::Ccw);
        assert!((c.moment - 0.4).abs() < 1e-15);
        assert_eq!(c.net_force, [0.0, 0.0]);
    }
}
