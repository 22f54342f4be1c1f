//! Support functions of the two grasp wrench sets of Ferrari & Canny.
//!
//! - L1 (sum of normal forces bounded by 1): `W1 = conv{w_ij}`, `h1(u) = max_ij u . w_ij`.
//! - L-infinity (each normal force bounded by 1): `Winf = sum_i conv({w_ij}_j U {0})`, a
//!   Minkowski sum whose support function separates over contacts:
//!   `hinf(u) = sum_i max(0, max_j u . w_ij)`, so no `(m + 1)^k` enumeration is needed.
//!
//! `epsilon = min over unit u of h(u)` when the origin is inside; the expanding-polytope solver
//! in [`epa`](super::epa) needs nothing but these oracles.

use nalgebra::SVector;

use super::wrench::WrenchSet;

/// A convex body known through its support function.
pub trait SupportFunction<const D: usize> {
    /// A support point `s` in direction `u` and the value `h(u) = u . s`.
    fn support(&self, u: &SVector<f64, D>) -> (SVector<f64, D>, f64);
    /// A length that bounds the body (tolerances are relative to it).
    fn scale(&self) -> f64;
}

/// `conv` of a finite point set: the L1 grasp wrench set.
#[derive(Clone, Copy, Debug)]
pub struct ConvexHullSupport<'a, const D: usize> {
    points: &'a [SVector<f64, D>],
    scale: f64,
}

impl<'a, const D: usize> ConvexHullSupport<'a, D> {
    /// The support function of the convex hull of `points`.
    pub fn new(points: &'a [SVector<f64, D>]) -> Self {
        let scale = points.iter().fold(0.0f64, |m, p| m.max(p.norm()));
        ConvexHullSupport { points, scale }
    }
}

impl<const D: usize> SupportFunction<D> for ConvexHullSupport<'_, D> {
    fn support(&self, u: &SVector<f64, D>) -> (SVector<f64, D>, f64) {
        let mut best = SVector::<f64, D>::zeros();
        let mut h = f64::NEG_INFINITY;
        for p in self.points {
            let v = u.dot(p);
            if v > h {
                h = v;
                best = *p;
            }
        }
        (best, h)
    }

    fn scale(&self) -> f64 {
        self.scale
    }
}

/// The Minkowski sum over contacts of `conv(edges U {0})`: the L-infinity grasp wrench set.
#[derive(Clone, Copy, Debug)]
pub struct MinkowskiSupport<'a, const D: usize> {
    set: &'a WrenchSet<D>,
    scale: f64,
}

impl<'a, const D: usize> MinkowskiSupport<'a, D> {
    /// The support function of the L-infinity set of `set`'s contacts.
    pub fn new(set: &'a WrenchSet<D>) -> Self {
        let scale = set
            .groups()
            .map(|g| g.iter().fold(0.0f64, |m, p| m.max(p.norm())))
            .sum();
        MinkowskiSupport { set, scale }
    }
}

impl<const D: usize> SupportFunction<D> for MinkowskiSupport<'_, D> {
    fn support(&self, u: &SVector<f64, D>) -> (SVector<f64, D>, f64) {
        let mut s = SVector::<f64, D>::zeros();
        let mut h = 0.0;
        for g in self.set.groups() {
            let mut best = 0.0;
            let mut arg = None;
            for p in g {
                let v = u.dot(p);
                if v > best {
                    best = v;
                    arg = Some(p);
                }
            }
            if let Some(p) = arg {
                s += p;
                h += best;
            }
        }
        (s, h)
    }

    fn scale(&self) -> f64 {
        self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn minkowski_support_is_separable() {
        let set = WrenchSet::from_groups(vec![
            vec![Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)],
            vec![Vector2::new(-1.0, 0.0)],
        ]);
        let m = MinkowskiSupport::new(&set);
        let (s, h) = m.support(&Vector2::new(1.0, 0.0));
        assert_eq!((s, h), (Vector2::new(1.0, 0.0), 1.0));
        let (s, h) = m.support(&Vector2::new(-1.0, 1.0));
        assert_eq!((s, h), (Vector2::new(-1.0, 1.0), 2.0));
        let c = ConvexHullSupport::new(set.wrenches());
        assert_eq!(c.support(&Vector2::new(-1.0, 0.0)).1, 1.0);
        assert_eq!(m.scale(), 2.0);
    }
}
