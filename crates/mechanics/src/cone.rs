//! Friction cones, exact and linearised.
//!
//! Exact Coulomb cone at a contact with unit inward normal `n`: `|f_t| <= mu f_n`, half-angle
//! `phi = atan mu`. Linearised with `m` edges (the convention of Ferrari and Canny, "Planning
//! Optimal Grasps", and of Dex-Net):
//! `f_j = n + mu (cos(2 pi j / m) t1 + sin(2 pi j / m) t2)`, `j = 0..m`, with `t2 = n x t1`. Edges are not normalised: each has unit normal component, so a convex
//! combination of edges carries unit normal force. The polygon of edges is inscribed in the
//! exact cone (an inner approximation).
//!
//! Soft fingers add two torsion edges: unit normal force with torsion `+-gamma` about `n`. With
//! the tangential edges this is the bipyramid inscribed in the elliptic limit surface
//! `(|f_t| / mu)^2 + (tau / gamma)^2 <= f_n^2` (its equator and its poles), again an inner
//! approximation; in the planar case there are two edges `n +- mu t`, which is exact.

use std::f64::consts::TAU;

use nalgebra::{Vector2, Vector3};

use super::contact::{ContactFrame, PlanarFrame};

/// The friction angle `atan mu`, the half-angle of the cone.
pub fn friction_angle(mu: f64) -> f64 {
    mu.atan()
}

/// The `m` edges of the linearised cone of a contact frame (see the module doc).
pub fn cone_edges(frame: &ContactFrame, mu: f64, m: usize) -> Vec<Vector3<f64>> {
    (0..m)
        .map(|j| {
            let t = TAU * j as f64 / m as f64;
            frame.normal + (frame.t1 * t.cos() + frame.t2 * t.sin()) * mu
        })
        .collect()
}

/// The two edges `n - mu t` and `n + mu t` of a planar cone.
pub fn planar_cone_edges(frame: &PlanarFrame, mu: f64) -> [Vector2<f64>; 2] {
    [
        frame.normal - frame.tangent * mu,
        frame.normal + frame.tangent * mu,
    ]
}

/// How much of the exact cone a force uses: `|f_t| / (mu f_n)` (0 on the axis, 1 on the
/// boundary, above 1 outside). Infinite when the force has no positive normal part and some
/// tangential part, or when `mu = 0` and the force has a tangential part.
pub fn cone_utilisation(force: &Vector3<f64>, normal: &Vector3<f64>, mu: f64) -> f64 {
    let fn_ = force.dot(normal);
    let ft = (force - normal * fn_).norm();
    ratio(ft, mu * fn_, fn_)
}

/// Soft-finger utilisation of the elliptic limit surface:
/// `sqrt((|f_t| / mu)^2 + (tau / gamma)^2) / f_n`.
pub fn soft_utilisation(
    force: &Vector3<f64>,
    torsion: f64,
    normal: &Vector3<f64>,
    mu: f64,
    gamma: f64,
) -> f64 {
    let fn_ = force.dot(normal);
    let ft = (force - normal * fn_).norm();
    let a = if ft == 0.0 { 0.0 } else { ft / mu };
    let b = if torsion == 0.0 { 0.0 } else { torsion / gamma };
    ratio((a * a + b * b).sqrt(), fn_, fn_)
}

fn ratio(num: f64, den: f64, fn_: f64) -> f64 {
    if num == 0.0 && fn_ >= 0.0 {
        0.0
    } else if den > 0.0 && fn_ > 0.0 {
        num / den
    } else {
        f64::INFINITY
    }
}

/// True when `force` lies in the exact cone (with a relative tolerance `tol`).
pub fn in_cone(force: &Vector3<f64>, normal: &Vector3<f64>, mu: f64, tol: f64) -> bool {
    let fn_ = force.dot(normal);
    let ft = (force - normal * fn_).norm();
    fn_ >= -tol * force.norm() && ft <= mu * fn_ + tol * force.norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Contact, contact_frame};
    use nalgebra::Point3;

    #[test]
    fn edges_have_unit_normal_part_and_lie_on_the_cone() {
        let f = contact_frame(
            0,
            &Contact::new(Point3::origin(), Vector3::new(0.3, -0.2, 0.9)),
        )
        .unwrap();
        for e in cone_edges(&f, 0.5, 8) {
            assert!((e.dot(&f.normal) - 1.0).abs() < 1e-14);
            assert!((cone_utilisation(&e, &f.normal, 0.5) - 1.0).abs() < 1e-12);
        }
        let first = cone_edges(&f, 0.5, 4)[0];
        assert!((first - (f.normal + f.t1 * 0.5)).norm() < 1e-15);
    }

    #[test]
    fn utilisation_limits() {
        let n = Vector3::z();
        assert_eq!(cone_utilisation(&Vector3::z(), &n, 0.0), 0.0);
        assert_eq!(cone_utilisation(&Vector3::x(), &n, 0.5), f64::INFINITY);
        assert_eq!(
            cone_utilisation(&Vector3::new(1.0, 0.0, 1.0), &n, 0.0),
            f64::INFINITY
        );
        assert!((soft_utilisation(&Vector3::z(), 0.01, &n, 0.5, 0.01) - 1.0).abs() < 1e-12);
        assert!(in_cone(&Vector3::new(0.5, 0.0, 1.0), &n, 0.5, 1e-9));
        assert!(!in_cone(&Vector3::new(0.51, 0.0, 1.0), &n, 0.5, 1e-9));
        assert!((friction_angle(1.0) - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }
}
