//! The grasp wrench space volume: GraspIt!'s second quality metric beside epsilon (Miller &
//! Allen 2004), the volume of the L1 wrench set `conv{w_ij}` of the primitive wrenches.
//!
//! Method (exact up to the solver's tolerance, no sampling): the expanding polytope of
//! [`epa`](super::epa) run to completion ([`hull`](super::epa::hull)) gives the whole boundary of
//! the hull as simplices; coning each boundary simplex to a point inside gives a triangulation of
//! the hull, so the volume is `sum |det(v_1 - c, ..., v_D - c)| / D!`. A set that spans less than
//! the whole wrench space (rank below `D`: two hard contacts in 3-D, frictionless contacts) has
//! volume 0.
//!
//! The volume has the units of the scaled wrenches to the power `D` (per unit of total normal
//! force: the edges have unit normal part), so it depends on the torque scale, the number of
//! edges and their orientation exactly as epsilon does; all wrenches scaled by `s` scale it by
//! `s^D`, and a rigid motion of the grasp (contacts and reference point together) leaves it
//! unchanged.

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use super::epa::{EpaSettings, HullOutcome, hull};
use super::support_function::ConvexHullSupport;
use super::wrench::WrenchSet;

/// The volume of a wrench hull and how it was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VolumeReport {
    /// Volume of `conv{w_ij}` (scaled wrench units to the power `dimension`); 0 when the hull
    /// is flat, a lower bound when `status` is `failed`.
    pub volume: f64,
    /// `converged`, `flat` (rank below the dimension: volume 0) or `failed` (see `message`).
    pub status: &'static str,
    /// Dimension of the wrench space.
    pub dimension: usize,
    /// Hull vertices and boundary simplices found.
    pub vertices: usize,
    /// Boundary simplices of the hull.
    pub facets: usize,
    /// Why the volume is only a bound, when it is.
    pub message: Option<String>,
}

/// `D!` as a float.
fn factorial(d: usize) -> f64 {
    (1..=d).map(|k| k as f64).product()
}

/// The determinant by Gaussian elimination with partial pivoting (nalgebra's needs a dimension
/// known to its type machinery, not a const generic).
fn determinant<const D: usize>(mut m: SMatrix<f64, D, D>) -> f64 {
    let mut det = 1.0;
    for c in 0..D {
        let mut pivot = c;
        for r in c + 1..D {
            if m[(r, c)].abs() > m[(pivot, c)].abs() {
                pivot = r;
            }
        }
        let p = m[(pivot, c)];
        if p == 0.0 {
            return 0.0;
        }
        if pivot != c {
            m.swap_rows(pivot, c);
            det = -det;
        }
        det *= p;
        for r in c + 1..D {
            let f = m[(r, c)] / p;
            if f != 0.0 {
                for k in c..D {
                    m[(r, k)] -= f * m[(c, k)];
                }
            }
        }
    }
    det
}

/// The volume of the convex hull of `points` (any dimension `D`).
pub fn hull_volume<const D: usize>(points: &[SVector<f64, D>]) -> VolumeReport {
    let mut report = VolumeReport {
        volume: 0.0,
        status: "flat",
        dimension: D,
        vertices: 0,
        facets: 0,
        message: None,
    };
    if points.is_empty() {
        return report;
    }
    match hull(&ConvexHullSupport::new(points), &EpaSettings::default()) {
        HullOutcome::Degenerate { .. } => report,
        HullOutcome::Failed { reason, .. } => {
            report.status = "failed";
            report.message = Some(format!("hull expansion: {reason}"));
            report
        }
        HullOutcome::Complete {
            vertices,
            facets,
            interior,
            ..
        } => {
            let mut sum = 0.0;
            for f in &facets {
                let mut m = SMatrix::<f64, D, D>::zeros();
                for (r, &vi) in f.iter().enumerate() {
                    let Some(v) = vertices.get(vi as usize) else {
                        continue;
                    };
                    let row = v - interior;
                    for c in 0..D {
                        m[(r, c)] = row[c];
                    }
                }
                sum += determinant(m).abs();
            }
            report.volume = sum / factorial(D);
            report.status = "converged";
            report.vertices = vertices.len();
            report.facets = facets.len();
            report
        }
    }
}

/// The volume of a grasp's L1 wrench set `conv{w_ij}`.
pub fn volume_l1<const D: usize>(set: &WrenchSet<D>) -> VolumeReport {
    hull_volume(set.wrenches())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    #[test]
    fn squares_and_cubes() {
        let square = [
            Vector2::new(1.0, 1.0),
            Vector2::new(-1.0, 1.0),
            Vector2::new(-1.0, -1.0),
            Vector2::new(1.0, -1.0),
            Vector2::new(0.2, 0.3),
        ];
        let r = hull_volume(&square);
        assert_eq!(r.status, "converged");
        assert!((r.volume - 4.0).abs() < 1e-12, "{r:?}");
        let mut cube = Vec::new();
        for x in [-1.0, 2.0] {
            for y in [-1.0, 1.0] {
                for z in [0.0, 3.0] {
                    cube.push(Vector3::new(x, y, z));
                }
            }
        }
        let r = hull_volume(&cube);
        assert!((r.volume - 18.0).abs() < 1e-12, "{r:?}");
        assert_eq!(r.vertices, 8);
    }

    #[test]
    fn flat_sets_have_no_volume() {
        let flat = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(-1.0, -1.0, 0.0),
        ];
        let r = hull_volume(&flat);
        assert_eq!((r.volume, r.status), (0.0, "flat"));
        assert_eq!(hull_volume::<3>(&[]).status, "flat");
    }
}
