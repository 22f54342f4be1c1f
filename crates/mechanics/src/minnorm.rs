//! The point of a convex hull nearest the origin: Wolfe's algorithm (Wolfe 1976, "Finding the
//! nearest point in a polytope", Math. Programming 11).
//!
//! It keeps a corral (an affinely independent subset `S` of the points, at most `D + 1` of them)
//! and weights on it. Major step: the point most opposed to the current iterate `x` enters `S`.
//! Minor steps: move `x` towards the min-norm point of the affine hull of `S`, dropping points
//! whose weight would turn negative. Each affine minimiser is a small least-squares solve; the
//! loop has iteration caps, so degenerate input ends with `converged = false`, never a hang.
//! Used for the distance from the origin to the L1 wrench hull when a grasp is not
//! force-closure.

use nalgebra::SVector;
use serde::ser::{Serialize, SerializeStruct, Serializer};

use super::error::MechanicsError;
use super::linalg::solve_dyn;

/// The nearest point of `conv(points)` to the origin.
#[derive(Clone, Debug, PartialEq)]
pub struct MinNormPoint<const D: usize> {
    /// The nearest point.
    pub point: SVector<f64, D>,
    /// Its distance from the origin.
    pub distance: f64,
    /// Convex weights, one per input point, summing to 1; `point = sum_i weights_i points_i`.
    pub weights: Vec<f64>,
    /// Major iterations used.
    pub iterations: usize,
    /// False when an iteration cap or a singular corral stopped the method early (the point is
    /// still in the hull, and its distance an upper bound).
    pub converged: bool,
}

/// Relative optimality tolerance: stop when no point improves `x . p` by more than this times
/// the largest squared norm.
const OPT_TOL: f64 = 1e-12;
/// Weights below this count as zero.
const WEIGHT_TOL: f64 = 1e-12;

/// Wolfe's min-norm point of the convex hull of `points`.
pub fn min_norm_point<const D: usize>(
    points: &[SVector<f64, D>],
) -> Result<MinNormPoint<D>, MechanicsError> {
    if points.is_empty() {
        return Err(MechanicsError::parameter(
            "points",
            "need at least one point",
        ));
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(MechanicsError::parameter(
            "points",
            format!("point {i} has a non-finite coordinate"),
        ));
    }
    let scale2 = points.iter().fold(0.0f64, |m, p| m.max(p.norm_squared()));
    let mut j0 = 0;
    for (i, p) in points.iter().enumerate() {
        if p.norm_squared() < points[j0].norm_squared() {
            j0 = i;
        }
    }
    let mut corral: Vec<usize> = vec![j0];
    let mut lam: Vec<f64> = vec![1.0];
    let mut x = points[j0];
    let mut converged = false;
    let max_major = 100 + 10 * points.len();
    let mut iterations = 0;
    'major: while iterations < max_major {
        iterations += 1;
        let xx = x.norm_squared();
        let mut j = 0;
        let mut best = f64::INFINITY;
        for (i, p) in points.iter().enumerate() {
            let v = x.dot(p);
            if v < best {
                best = v;
                j = i;
            }
        }
        if best >= xx - OPT_TOL * scale2 {
            converged = true;
            break;
        }
        if corral.contains(&j) || corral.len() > D {
            // Rounding: the best point is already in the corral, or the corral is full.
            converged = true;
            break;
        }
        corral.push(j);
        lam.push(0.0);
        for _ in 0..(D + 2) {
            let Some(mu) = affine_minimiser(points, &corral) else {
                // The new point made the corral affinely dependent: undo and stop.
                corral.pop();
                lam.pop();
                normalise(&mut lam);
                x = combine(points, &corral, &lam);
                break 'major;
            };
            if mu.iter().all(|&m| m > WEIGHT_TOL) {
                lam = mu;
                x = combine(points, &corral, &lam);
                continue 'major;
            }
            let mut theta = 1.0f64;
            for (l, m) in lam.iter().zip(&mu) {
                if *m <= WEIGHT_TOL && l - m > 0.0 {
                    theta = theta.min(l / (l - m));
                }
            }
            let theta = theta.clamp(0.0, 1.0);
            for (l, m) in lam.iter_mut().zip(&mu) {
                *l = theta * m + (1.0 - theta) * *l;
            }
            // Drop the vanishing weights (at least the smallest, so each minor step shrinks S).
            let mut smallest = 0;
            for (i, l) in lam.iter().enumerate() {
                if *l < lam[smallest] {
                    smallest = i;
                }
            }
            let mut keep_c = Vec::with_capacity(corral.len());
            let mut keep_l = Vec::with_capacity(corral.len());
            for (i, (&c, &l)) in corral.iter().zip(&lam).enumerate() {
                if i != smallest && l > WEIGHT_TOL {
                    keep_c.push(c);
                    keep_l.push(l);
                }
            }
            if keep_c.is_empty() {
                keep_c.push(corral[smallest]);
                keep_l.push(1.0);
            }
            corral = keep_c;
            lam = keep_l;
            normalise(&mut lam);
            x = combine(points, &corral, &lam);
        }
    }
    let mut weights = vec![0.0; points.len()];
    for (&c, &l) in corral.iter().zip(&lam) {
        if let Some(w) = weights.get_mut(c) {
            *w += l;
        }
    }
    Ok(MinNormPoint {
        point: x,
        distance: x.norm(),
        weights,
        iterations,
        converged,
    })
}

impl<const D: usize> Serialize for MinNormPoint<D> {
    /// The point as a plain array of numbers.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut st = s.serialize_struct("MinNormPoint", 5)?;
        st.serialize_field("point", &self.point.iter().copied().collect::<Vec<f64>>())?;
        st.serialize_field("distance", &self.distance)?;
        st.serialize_field("weights", &self.weights)?;
        st.serialize_field("iterations", &self.iterations)?;
        st.serialize_field("converged", &self.converged)?;
        st.end()
    }
}

fn normalise(lam: &mut [f64]) {
    let s: f64 = lam.iter().sum();
    if s > 0.0 {
        for l in lam.iter_mut() {
            *l /= s;
        }
    }
}

fn combine<const D: usize>(
    points: &[SVector<f64, D>],
    idx: &[usize],
    lam: &[f64],
) -> SVector<f64, D> {
    idx.iter()
        .zip(lam)
        .fold(SVector::<f64, D>::zeros(), |acc, (&i, &l)| {
            acc + points[i] * l
        })
}

/// Affine weights (summing to 1) of the min-norm point of the affine hull of `points[idx]`;
/// `None` when those points are affinely dependent.
fn affine_minimiser<const D: usize>(points: &[SVector<f64, D>], idx: &[usize]) -> Option<Vec<f64>> {
    let (&first, rest) = idx.split_first()?;
    if rest.is_empty() {
        return Some(vec![1.0]);
    }
    let p0 = points[first];
    let q: Vec<SVector<f64, D>> = rest.iter().map(|&i| points[i] - p0).collect();
    let k = q.len();
    let mut a = vec![0.0; k * k];
    let mut b = vec![0.0; k];
    for r in 0..k {
        for c in 0..k {
            a[r * k + c] = q[r].dot(&q[c]);
        }
        b[r] = -q[r].dot(&p0);
    }
    if !solve_dyn(&mut a, &mut b, k) {
        return None;
    }
    let mut mu = Vec::with_capacity(k + 1);
    mu.push(1.0 - b.iter().sum::<f64>());
    mu.extend_from_slice(&b);
    Some(mu)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector6};

    #[test]
    fn segment_and_triangle() {
        let pts = [Vector2::new(1.0, -1.0), Vector2::new(1.0, 1.0)];
        let r = min_norm_point(&pts).unwrap();
        assert!((r.point - Vector2::new(1.0, 0.0)).norm() < 1e-12);
        assert!((r.weights[0] - 0.5).abs() < 1e-12);
        let tri = [
            Vector2::new(-1.0, -1.0),
            Vector2::new(1.0, -1.0),
            Vector2::new(0.0, 1.0),
        ];
        let r = min_norm_point(&tri).unwrap();
        assert!(r.distance < 1e-12 && r.converged);
    }

    #[test]
    fn unit_simplex_in_six_dimensions() {
        let pts: Vec<Vector6<f64>> = (0..6)
            .map(|i| {
                let mut v = Vector6::zeros();
                v[i] = 1.0;
                v
            })
            .collect();
        let r = min_norm_point(&pts).unwrap();
        assert!((r.distance - 1.0 / 6f64.sqrt()).abs() < 1e-12);
        for w in &r.weights {
            assert!((w - 1.0 / 6.0).abs() < 1e-12);
        }
    }

    #[test]
    fn serialises_as_plain_numbers() {
        let r = min_norm_point(&[Vector2::new(3.0, 4.0)]).unwrap();
        let j = serde_json::to_string(&r).unwrap();
        assert_eq!(
            j,
            r#"{"point":[3.0,4.0],"distance":5.0,"weights":[1.0],"iterations":1,"converged":true}"#
        );
    }

    #[test]
    fn rejects_bad_input() {
        assert!(min_norm_point::<2>(&[]).is_err());
        assert!(min_norm_point(&[Vector2::new(f64::NAN, 0.0)]).is_err());
        let dup = [Vector2::new(1.0, 0.0); 3];
        let r = min_norm_point(&dup).unwrap();
        assert!((r.distance - 1.0).abs() < 1e-15);
    }
}
