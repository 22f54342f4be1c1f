//! Small dense linear algebra the solvers need in their inner loops, written for const-generic
//! sizes: nalgebra's own LU on `SMatrix<f64, D, D>` needs typenum bounds that a generic `D`
//! cannot satisfy, and these systems are at most 7 x 7. Rank and null directions use nalgebra's
//! SVD and symmetric eigensolver on dynamic matrices (called once per grasp, not per iteration).

use nalgebra::{DMatrix, SMatrix, SVector};

/// Relative pivot below which a system counts as singular.
const PIVOT_TOL: f64 = 1e-13;

/// Solves `a x = b` by Gaussian elimination with partial pivoting; `None` when a pivot falls below
/// `PIVOT_TOL` times the largest entry of `a` (singular or nearly so) or the result is not finite.
pub(crate) fn solve_fixed<const D: usize>(
    mut a: SMatrix<f64, D, D>,
    mut b: SVector<f64, D>,
) -> Option<SVector<f64, D>> {
    let scale = a.amax();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let tiny = PIVOT_TOL * scale;
    for col in 0..D {
        let mut piv = col;
        let mut best = a[(col, col)].abs();
        for r in (col + 1)..D {
            let v = a[(r, col)].abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best <= tiny {
            return None;
        }
        if piv != col {
            a.swap_rows(piv, col);
            b.swap_rows(piv, col);
        }
        let p = a[(col, col)];
        for r in (col + 1)..D {
            let f = a[(r, col)] / p;
            if f != 0.0 {
                for c in col..D {
                    a[(r, c)] -= f * a[(col, c)];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = SVector::<f64, D>::zeros();
    for r in (0..D).rev() {
        let mut s = b[r];
        for c in (r + 1)..D {
            s -= a[(r, c)] * x[c];
        }
        x[r] = s / a[(r, r)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solves the `n x n` row-major system `a x = b` in place (the solution replaces `b`); `false`
/// when it is singular to the relative tolerance `PIVOT_TOL`.
pub(crate) fn solve_dyn(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    if a.len() != n * n || b.len() != n {
        return false;
    }
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(scale.is_finite() && scale > 0.0) {
        return false;
    }
    let tiny = PIVOT_TOL * scale;
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col * n + col].abs();
        for r in (col + 1)..n {
            let v = a[r * n + col].abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best <= tiny {
            return false;
        }
        if piv != col {
            for c in 0..n {
                a.swap(piv * n + c, col * n + c);
            }
            b.swap(piv, col);
        }
        let p = a[col * n + col];
        for r in (col + 1)..n {
            let f = a[r * n + col] / p;
            if f != 0.0 {
                for c in col..n {
                    a[r * n + c] -= f * a[col * n + c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in (r + 1)..n {
            s -= a[r * n + c] * b[c];
        }
        b[r] = s / a[r * n + r];
    }
    b.iter().all(|v| v.is_finite())
}

/// Relative tolerance on singular values for the rank of a wrench set: a singular value counts
/// when it exceeds this fraction of the largest one.
pub const RANK_REL_TOL: f64 = 1e-9;

/// The rank of the `D x N` matrix whose columns are `vectors`, by SVD: the number of singular
/// values above `RANK_REL_TOL` times the largest.
pub(crate) fn rank<const D: usize>(vectors: &[SVector<f64, D>]) -> usize {
    if vectors.is_empty() {
        return 0;
    }
    let m = DMatrix::from_fn(D, vectors.len(), |r, c| {
        vectors.get(c).map_or(0.0, |v| v[r])
    });
    let sv = m.singular_values();
    let max = sv.iter().fold(0.0f64, |a, &b| a.max(b));
    if !(max.is_finite() && max > 0.0) {
        return 0;
    }
    sv.iter().filter(|&&s| s > RANK_REL_TOL * max).count()
}

/// A unit vector `u` minimising `sum_i (u . v_i)^2`: the direction in which the columns are
/// weakest (a null direction when the rank is below `D`).
pub(crate) fn weakest_direction<const D: usize>(vectors: &[SVector<f64, D>]) -> SVector<f64, D> {
    let mut gram = DMatrix::<f64>::zeros(D, D);
    for v in vectors {
        for r in 0..D {
            for c in 0..D {
                gram[(r, c)] += v[r] * v[c];
            }
        }
    }
    let eig = gram.symmetric_eigen();
    let mut best = 0;
    let mut best_val = f64::INFINITY;
    for (i, &val) in eig.eigenvalues.iter().enumerate() {
        if val < best_val {
            best_val = val;
            best = i;
        }
    }
    let mut u = SVector::<f64, D>::zeros();
    for r in 0..D {
        u[r] = eig.eigenvectors[(r, best)];
    }
    let n = u.norm();
    if n > 0.0 && n.is_finite() {
        canonical_sign(u / n)
    } else {
        let mut e = SVector::<f64, D>::zeros();
        if D > 0 {
            e[0] = 1.0;
        }
        e
    }
}

/// Flips `u` so that its largest-magnitude component is positive (earliest index on ties): a
/// direction and its opposite print the same, whatever the eigensolver's sign.
pub(crate) fn canonical_sign<const D: usize>(u: SVector<f64, D>) -> SVector<f64, D> {
    let mut idx = 0;
    let mut best = -1.0;
    for (i, v) in u.iter().enumerate() {
        if v.abs() > best + 1e-12 {
            best = v.abs();
            idx = i;
        }
    }
    if u[idx] < 0.0 { -u } else { u }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn fixed_solve_matches_known_solution() {
        let a = Matrix3::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = Vector3::new(1.0, -2.0, 0.5);
        let b = a * x;
        let got = solve_fixed(a, b).unwrap();
        assert!((got - x).norm() < 1e-12);
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(solve_fixed(singular, b).is_none());
    }

    #[test]
    fn dynamic_solve_matches_fixed() {
        let mut a = vec![4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0];
        let mut b = vec![1.0, 2.0, 3.0];
        let fixed = solve_fixed(
            Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0),
            Vector3::new(1.0, 2.0, 3.0),
        )
        .unwrap();
        assert!(solve_dyn(&mut a, &mut b, 3));
        for i in 0..3 {
            assert!((b[i] - fixed[i]).abs() < 1e-12);
        }
        assert!(!solve_dyn(&mut [1.0, 2.0, 2.0, 4.0], &mut [1.0, 1.0], 2));
        assert!(!solve_dyn(&mut [1.0], &mut [1.0, 1.0], 2));
    }

    #[test]
    fn rank_and_null_direction() {
        let vs = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
        ];
        assert_eq!(rank(&vs), 2);
        let u = weakest_direction(&vs);
        assert!((u - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-12);
        assert_eq!(rank::<3>(&[]), 0);
    }
}
