//! Conversions between the crate's nalgebra types and parry's glam types. Kept here so no other
//! module sees glam.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};

pub(crate) fn to_pv(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

pub(crate) fn to_vv(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(crate) fn from_pv(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

pub(crate) fn from_vv(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        to_vv(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// An isometry whose rotation maps the local axes (x, y, z) onto the given orthonormal,
/// right-handed columns.
pub(crate) fn frame_isometry(
    origin: &Point3<f64>,
    x: &Vector3<f64>,
    y: &Vector3<f64>,
    z: &Vector3<f64>,
) -> Isometry3<f64> {
    let m = nalgebra::Matrix3::from_columns(&[*x, *y, *z]);
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m);
    Isometry3::from_parts(
        Translation3::from(origin.coords),
        UnitQuaternion::from_rotation_matrix(&rot),
    )
}

/// A deterministic orthonormal pair perpendicular to the unit vector `n`, so that (e1, e2, n) is
/// right-handed. The seed axis is the world axis least aligned with `n`, ties broken x, y, z.
pub(crate) fn orthonormal_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = n.abs();
    let seed = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = (seed - n * n.dot(&seed)).normalize();
    let e2 = n.cross(&e1);
    (e1, e2)
}
