//! Contacts and contact models.
//!
//! A contact is a point on the object's surface with the unit normal pointing **into** the
//! object (the direction a finger pushes). Three models decide which forces it can transmit:
//!
//! - **Frictionless point**: only a push along the normal.
//! - **Point with friction** ("hard"): any force in the Coulomb cone |f_t| <= mu f_n.
//! - **Soft finger**: a hard contact that also resists torsion about the normal. The torsion
//!   model is the elliptic limit surface of Howe & Cutkosky (IJRR 15(6), 1996),
//!   `(|f_t| / mu)^2 + (tau_n / gamma)^2 <= f_n^2`, with `gamma = (3 pi / 16) mu a` for a
//!   circular patch of radius `a` under Hertzian pressure: the largest frictional torque of a
//!   patch carrying `f_n` alone is `(3 pi / 16) mu f_n a` (Johnson, *Contact Mechanics*), and a
//!   soft fingertip pressed on a face makes a Hertzian patch. Uniform pressure (rigid flat pads)
//!   would give `2/3 mu a`; that variant is used by the rotational-slip model in
//!   [`slip`](super::slip), not here. The exact ellipse is used by the force-distribution SOCP;
//!   the quality measures linearise it (see [`cone`](super::cone)).

use nalgebra::{Point2, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::error::MechanicsError;

/// `gamma / (mu a)` for a circular Hertzian patch: 3 pi / 16 ~ 0.589.
pub const TORSION_HERTZ: f64 = 3.0 * std::f64::consts::PI / 16.0;

/// `gamma / (mu a)` for a circular patch under uniform pressure: 2/3.
pub const TORSION_UNIFORM: f64 = 2.0 / 3.0;

/// A contact on a 3-D object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point, in object coordinates.
    pub point: Point3<f64>,
    /// Normal pointing into the object; need not be unit length (it is normalised).
    pub normal: Vector3<f64>,
    /// First tangent of the friction-cone edges; `None` for the default choice of
    /// [`tangent_basis`]. Its component along the normal is removed.
    pub tangent: Option<Vector3<f64>>,
}

impl Contact {
    /// A contact with the default tangent.
    pub fn new(point: Point3<f64>, normal: Vector3<f64>) -> Contact {
        Contact {
            point,
            normal,
            tangent: None,
        }
    }

    /// The same contact with a given first tangent.
    pub fn with_tangent(mut self, tangent: Vector3<f64>) -> Contact {
        self.tangent = Some(tangent);
        self
    }
}

/// A contact on a planar object (forces in the plane, torques about the plane's normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarContact {
    /// Contact point.
    pub point: Point2<f64>,
    /// Normal pointing into the object; normalised on use.
    pub normal: Vector2<f64>,
}

impl PlanarContact {
    /// A contact at `point` with inward normal `normal` (normalised when the contact is used).
    pub fn new(point: Point2<f64>, normal: Vector2<f64>) -> PlanarContact {
        PlanarContact { point, normal }
    }
}

/// Which forces a contact transmits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Push along the normal only.
    Frictionless,
    /// Point contact with Coulomb friction.
    #[default]
    Hard,
    /// Soft finger: friction plus torsion about the normal (elliptic limit surface).
    Soft,
}

impl ContactModel {
    /// The lowercase name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::Frictionless => "frictionless",
            ContactModel::Hard => "hard",
            ContactModel::Soft => "soft",
        }
    }
}

/// The soft-finger torsion coefficient `gamma` (a length): the largest torsion per unit normal
/// force of a Hertzian circular patch of radius `patch_radius`.
pub fn torsion_coefficient(mu: f64, patch_radius: f64) -> f64 {
    TORSION_HERTZ * mu * patch_radius
}

/// A validated contact frame: unit inward normal `n`, unit tangents `t1`, `t2 = n x t1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactFrame {
    /// The contact point.
    pub point: Point3<f64>,
    /// Unit inward normal `n`.
    pub normal: Vector3<f64>,
    /// First unit tangent `t1`.
    pub t1: Vector3<f64>,
    /// Second unit tangent `t2 = n x t1`.
    pub t2: Vector3<f64>,
}

/// Checks a 3-D contact and builds its frame.
///
/// Default tangent (no `tangent` given): `t1 = normalise(n x e_k)` where `e_k` is the
/// coordinate axis least aligned with `n` (smallest `|n_k|`, the lowest `k` on ties). It is
/// deterministic and never near-parallel to `n`, but it depends on the coordinate axes, so a
/// rotated grasp gets differently oriented edges: give tangents when that matters.
pub fn contact_frame(index: usize, c: &Contact) -> Result<ContactFrame, MechanicsError> {
    let p = c.point.coords;
    if !p.iter().all(|v| v.is_finite()) {
        return Err(MechanicsError::contact(
            index,
            "point",
            "coordinates must be finite numbers",
        ));
    }
    let n = unit3(index, "normal", &c.normal)?;
    let t1 = match c.tangent {
        Some(t) => {
            if !t.iter().all(|v| v.is_finite()) {
                return Err(MechanicsError::contact(
                    index,
                    "tangent",
                    "components must be finite numbers",
                ));
            }
            let tn = t.norm();
            let proj = t - n * n.dot(&t);
            let pn = proj.norm();
            if tn <= 0.0 || pn <= 1e-9 * tn {
                return Err(MechanicsError::contact(
                    index,
                    "tangent",
                    "must be non-zero and not parallel to the normal",
                ));
            }
            proj / pn
        }
        None => default_tangent(&n),
    };
    let t2 = n.cross(&t1);
    Ok(ContactFrame {
        point: c.point,
        normal: n,
        t1,
        t2,
    })
}

/// The default first tangent of a unit normal; see [`contact_frame`].
pub fn default_tangent(n: &Vector3<f64>) -> Vector3<f64> {
    let mut k = 0;
    for i in 1..3 {
        if n[i].abs() < n[k].abs() {
            k = i;
        }
    }
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    let t = n.cross(&e);
    t / t.norm()
}

/// The tangent basis `(t1, t2)` of a unit normal with an optional given first tangent.
pub fn tangent_basis(
    normal: &Vector3<f64>,
    tangent: Option<&Vector3<f64>>,
) -> Result<(Vector3<f64>, Vector3<f64>), MechanicsError> {
    let f = contact_frame(
        0,
        &Contact {
            point: Point3::origin(),
            normal: *normal,
            tangent: tangent.copied(),
        },
    )?;
    Ok((f.t1, f.t2))
}

/// A validated planar contact: unit inward normal and its tangent `t = rot90(n)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarFrame {
    /// The contact point.
    pub point: Point2<f64>,
    /// Unit inward normal.
    pub normal: Vector2<f64>,
    /// Unit tangent `rot90(n)`.
    pub tangent: Vector2<f64>,
}

/// Checks a planar contact and builds its frame.
pub fn planar_frame(index: usize, c: &PlanarContact) -> Result<PlanarFrame, MechanicsError> {
    if !c.point.coords.iter().all(|v| v.is_finite()) {
        return Err(MechanicsError::contact(
            index,
            "point",
            "coordinates must be finite numbers",
        ));
    }
    let v = c.normal;
    if !v.iter().all(|x| x.is_finite()) {
        return Err(MechanicsError::contact(
            index,
            "normal",
            "components must be finite numbers",
        ));
    }
    let len = v.norm();
    if len <= 1e-12 {
        return Err(MechanicsError::contact(
            index,
            "normal",
            "must be a non-zero vector",
        ));
    }
    let n = v / len;
    Ok(PlanarFrame {
        point: c.point,
        normal: n,
        tangent: Vector2::new(-n.y, n.x),
    })
}

fn unit3(
    index: usize,
    field: &'static str,
    v: &Vector3<f64>,
) -> Result<Vector3<f64>, MechanicsError> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(MechanicsError::contact(
            index,
            field,
            "components must be finite numbers",
        ));
    }
    let len = v.norm();
    if len <= 1e-12 {
        return Err(MechanicsError::contact(
            index,
            field,
            "must be a non-zero vector",
        ));
    }
    Ok(v / len)
}

/// The 2-D cross product (z component of the 3-D one).
pub(crate) fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_tangent_is_orthonormal_and_deterministic() {
        for n in [
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(1.0, 2.0, 3.0).normalize(),
        ] {
            let f = contact_frame(0, &Contact::new(Point3::origin(), n)).unwrap();
            assert!(f.t1.dot(&f.normal).abs() < 1e-15);
            assert!((f.t1.norm() - 1.0).abs() < 1e-15);
            assert!((f.t2 - f.normal.cross(&f.t1)).norm() < 1e-15);
        }
        // n = -x: the least aligned axes are y and z; y (the lower index) wins.
        let t = default_tangent(&Vector3::new(-1.0, 0.0, 0.0));
        assert!((t - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    }

    #[test]
    fn bad_contacts_name_the_field() {
        let zero = Contact::new(Point3::origin(), Vector3::zeros());
        assert_eq!(
            contact_frame(3, &zero),
            Err(MechanicsError::contact(
                3,
                "normal",
                "must be a non-zero vector"
            ))
        );
        let nan = Contact::new(Point3::new(f64::NAN, 0.0, 0.0), Vector3::x());
        assert!(matches!(
            contact_frame(1, &nan),
            Err(MechanicsError::Contact {
                index: 1,
                field: "point",
                ..
            })
        ));
        let parallel = Contact::new(Point3::origin(), Vector3::x()).with_tangent(Vector3::x());
        assert!(matches!(
            contact_frame(0, &parallel),
            Err(MechanicsError::Contact {
                field: "tangent",
                ..
            })
        ));
    }

    #[test]
    fn given_tangent_is_projected() {
        let c =
            Contact::new(Point3::origin(), Vector3::z()).with_tangent(Vector3::new(1.0, 0.0, 5.0));
        let f = contact_frame(0, &c).unwrap();
        assert!((f.t1 - Vector3::x()).norm() < 1e-15);
        assert!((f.t2 - Vector3::y()).norm() < 1e-15);
    }
}
