//! Grip force against slip: translation, rotation and twisting (the three slip modes of Bhola
//! Thapa, "Automatic Grasping Techniques Used in Robot or Automatic Machine to Grasp Intricate
//! Solid Object").
//!
//! - **Translational slip** (parallel jaw, `n` friction faces sharing the load): each jaw must
//!   squeeze with `F >= m (g + a) S / (n mu)`. Vendor guides quote the *total* force
//!   `m (g + a) S / mu`; with two faces that is twice the per-jaw value.
//! - **Rotational slip**: a load whose line of action misses the grip axis by `d` exerts the
//!   torque `m (g + a) d S`; each of the `n` circular pads of radius `a_p` resists at most
//!   `k mu F a_p` of torsion, with `k = 2/3` under uniform pressure (rigid flat pads) or
//!   `k = 3 pi / 16` under Hertzian pressure (elastic pads). So
//!   `F >= m (g + a) d S / (n k mu a_p)`; uniform pressure is `F >= 3 m g d / (2 n mu a_p)`.
//! - **Twisting**: the part, seen in the plane of rotation (about an axis in the pad plane),
//!   is held over the pad extent `L` at jaw separation `w`. Turning it by `theta` needs the
//!   width `w cos theta + L sin theta` between the jaws, largest at `tan theta = L / w`, where it
//!   is the diagonal `sqrt(w^2 + L^2)`. The jaws must therefore open by `sqrt(w^2 + L^2) - w`
//!   before the part can twist out (Wolter, Volz & Woo 1985 take this separation as the
//!   measure): larger is more stable, and point contacts (`L = 0`) give 0: they twist freely.
//!
//! Gravity is [`GRAVITY`] = 9.81 m/s^2. Results are in newtons and metres
//! and carry the inputs they used.

use serde::Serialize;

use super::contact::{TORSION_HERTZ, TORSION_UNIFORM};
use super::error::{MechanicsError, non_negative, positive};
use units::GRAVITY;

/// Pressure distribution over a contact pad, which sets its torsion capacity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PadPressure {
    /// Uniform pressure (rigid flat pads): torsion `2/3 mu F a`.
    Uniform,
    /// Hertzian pressure (elastic pads): torsion `3 pi / 16 mu F a`.
    Hertz,
}

impl PadPressure {
    /// `k` in the pad's torsion capacity `k mu F a`.
    pub fn torsion_factor(self) -> f64 {
        match self {
            PadPressure::Uniform => TORSION_UNIFORM,
            PadPressure::Hertz => TORSION_HERTZ,
        }
    }
}

/// The load a grip must hold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Load {
    /// Mass (kg).
    pub mass: f64,
    /// Acceleration of the hand on top of gravity (m/s^2), along gravity in the worst case.
    pub acceleration: f64,
    /// Safety factor (>= 1 in practice; must be > 0).
    pub safety: f64,
}

impl Load {
    /// A static load with no safety margin.
    pub fn new(mass: f64) -> Load {
        Load {
            mass,
            acceleration: 0.0,
            safety: 1.0,
        }
    }

    fn check(&self) -> Result<(), MechanicsError> {
        non_negative("mass", self.mass)?;
        super::error::finite("acceleration", self.acceleration)?;
        positive("safety", self.safety)?;
        if GRAVITY + self.acceleration < 0.0 {
            return Err(MechanicsError::parameter(
                "acceleration",
                "must not exceed free fall upwards (g + a < 0)",
            ));
        }
        Ok(())
    }

    /// The force the grip must carry: `m (g + a) S` (N).
    pub fn design_force(&self) -> f64 {
        self.mass * (GRAVITY + self.acceleration) * self.safety
    }
}

/// Squeeze needed against translational slip.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TranslationalGrip {
    /// The load to hold.
    pub load: Load,
    /// Friction faces sharing the load.
    pub faces: u32,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// `m (g + a) S` (N).
    pub design_force: f64,
    /// Squeeze per jaw (N): `m (g + a) S / (n mu)`.
    pub per_jaw: f64,
    /// The vendor-guide total `m (g + a) S / mu` (N).
    pub total: f64,
}

fn check_friction(faces: u32, mu: f64) -> Result<(), MechanicsError> {
    if faces == 0 {
        return Err(MechanicsError::parameter(
            "faces",
            "need at least one friction face",
        ));
    }
    positive("mu", mu).map(|_| ())
}

/// Squeeze per jaw against translational slip (see the module doc).
pub fn translational_grip(
    load: Load,
    faces: u32,
    mu: f64,
) -> Result<TranslationalGrip, MechanicsError> {
    load.check()?;
    check_friction(faces, mu)?;
    let design = load.design_force();
    Ok(TranslationalGrip {
        load,
        faces,
        mu,
        design_force: design,
        per_jaw: design / (f64::from(faces) * mu),
        total: design / mu,
    })
}

/// Squeeze needed against rotational slip.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RotationalGrip {
    /// The load to hold.
    pub load: Load,
    /// Friction faces sharing the load.
    pub faces: u32,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// Distance from the load's line of action to the grip axis (m).
    pub eccentricity: f64,
    /// Pad radius (m).
    pub pad_radius: f64,
    /// How the pressure is distributed over the pad.
    pub pressure: PadPressure,
    /// `m (g + a) d S` (N m).
    pub torque: f64,
    /// Squeeze per jaw (N): `torque / (n k mu a)`.
    pub per_jaw: f64,
}

/// Squeeze per jaw against rotational slip (see the module doc).
pub fn rotational_grip(
    load: Load,
    faces: u32,
    mu: f64,
    eccentricity: f64,
    pad_radius: f64,
    pressure: PadPressure,
) -> Result<RotationalGrip, MechanicsError> {
    load.check()?;
    check_friction(faces, mu)?;
    let d = non_negative("eccentricity", eccentricity)?;
    let a = positive("pad_radius", pad_radius)?;
    let torque = load.design_force() * d;
    Ok(RotationalGrip {
        load,
        faces,
        mu,
        eccentricity: d,
        pad_radius: a,
        pressure,
        torque,
        per_jaw: torque / (f64::from(faces) * pressure.torsion_factor() * mu * a),
    })
}

/// The twisting measure of a parallel grip.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Twist {
    /// Jaw separation (m).
    pub jaw_separation: f64,
    /// Contact extent in the plane of rotation (m).
    pub patch_extent: f64,
    /// Extra opening before the part can twist out (m): `sqrt(w^2 + L^2) - w`.
    pub extra_separation: f64,
    /// The rotation at which the part is widest, `atan(L / w)` (rad).
    pub critical_angle: f64,
}

/// The extra jaw separation needed for the part to twist out (see the module doc).
pub fn twist(jaw_separation: f64, patch_extent: f64) -> Result<Twist, MechanicsError> {
    let w = positive("jaw_separation", jaw_separation)?;
    let l = non_negative("patch_extent", patch_extent)?;
    // hypot(w, l) - w, written to keep precision when l << w.
    let extra = l * l / (w.hypot(l) + w);
    Ok(Twist {
        jaw_separation: w,
        patch_extent: l,
        extra_separation: extra,
        critical_angle: l.atan2(w),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn domain_grip_forces() {
        let g = translational_grip(Load::new(1.0), 2, 0.5).unwrap();
        assert!((g.per_jaw - 9.81).abs() < 1e-12);
        assert!((g.total - 19.62).abs() < 1e-12);
        let a = Load {
            acceleration: 2.0,
            ..Load::new(1.0)
        };
        assert!((translational_grip(a, 2, 0.5).unwrap().per_jaw - 11.81).abs() < 1e-12);
        let s = Load {
            acceleration: 2.0,
            safety: 2.0,
            ..Load::new(1.0)
        };
        assert!((translational_grip(s, 2, 0.5).unwrap().per_jaw - 23.62).abs() < 1e-12);
        let r = rotational_grip(Load::new(1.0), 2, 0.5, 0.05, 0.01, PadPressure::Uniform).unwrap();
        assert!((r.per_jaw - 73.575).abs() < 1e-9);
        let h = rotational_grip(Load::new(1.0), 2, 0.5, 0.05, 0.01, PadPressure::Hertz).unwrap();
        assert!((h.per_jaw - 83.27).abs() < 5e-3);
    }

    #[test]
    fn twist_measure() {
        let t = twist(0.03, 0.04).unwrap();
        assert!((t.extra_separation - 0.02).abs() < 1e-15);
        assert_eq!(twist(0.03, 0.0).unwrap().extra_separation, 0.0);
        assert!(twist(0.0, 0.01).is_err());
    }

    #[test]
    fn bad_inputs_are_named() {
        assert!(matches!(
            translational_grip(Load::new(-1.0), 2, 0.5),
            Err(MechanicsError::Parameter { field: "mass", .. })
        ));
        assert!(matches!(
            translational_grip(Load::new(1.0), 0, 0.5),
            Err(MechanicsError::Parameter { field: "faces", .. })
        ));
        assert!(matches!(
            translational_grip(Load::new(1.0), 2, 0.0),
            Err(MechanicsError::Parameter { field: "mu", .. })
        ));
    }
}
