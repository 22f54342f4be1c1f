//! Principal axes and the oriented bounding box along them.
//!
//! The axes are the eigenvectors of the inertia tensor about the centre of mass. Where two
//! principal moments agree within [`DEGENERACY`] (a square bar, a cylinder), the eigenvectors in
//! that plane are arbitrary, so the pair is replaced by the sides of the minimum-area rectangle
//! of the points projected on that plane. Where all three agree (a cube, a sphere), the first axis
//! is taken from the largest faces of the convex hull, choosing the candidate whose box has the
//! least volume. Axes are then ordered by extent, longest first (ties keep the eigen order), each
//! of the first two made to have its largest component positive, and the third completes a
//! right-handed frame.

use geo::{MinimumRotatedRect, MultiPoint, Point};
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use serde::Serialize;

use super::convert::orthonormal_basis;

/// Relative difference of principal moments below which two axes count as one eigenspace.
pub const DEGENERACY: f64 = 0.02;

/// A box along the principal axes enclosing every vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox {
    /// Box centre (not the centre of mass).
    pub centre: Point3<f64>,
    /// Unit axes, right-handed, longest extent first.
    pub axes: [Vector3<f64>; 3],
    /// Full side lengths along `axes`, descending.
    pub extents: [f64; 3],
}

/// Plain numbers of an oriented box for facts and JSON.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxFacts {
    /// Centre of the box (m).
    pub centre: [f64; 3],
    /// The box's axes (unit, right-handed), longest extent first.
    pub axes: [[f64; 3]; 3],
    /// Full side lengths along the axes (m), longest first.
    pub extents: [f64; 3],
}

impl OrientedBox {
    /// The box as plain numbers for the rules.
    pub fn facts(&self) -> BoxFacts {
        BoxFacts {
            centre: [self.centre.x, self.centre.y, self.centre.z],
            axes: self.axes.map(|a| [a.x, a.y, a.z]),
            extents: self.extents,
        }
    }

    /// Coordinates of a point in the box frame (origin at the centre).
    pub fn local(&self, p: &Point3<f64>) -> Vector3<f64> {
        let d = p - self.centre;
        Vector3::new(
            d.dot(&self.axes[0]),
            d.dot(&self.axes[1]),
            d.dot(&self.axes[2]),
        )
    }
}

/// The oriented box of `points` along the principal axes of `inertia`.
pub fn principal_box(inertia: &Matrix3<f64>, points: &[Point3<f64>]) -> OrientedBox {
    let eig = SymmetricEigen::new(*inertia);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lam = order.map(|i| eig.eigenvalues[i]);
    let vec = order.map(|i| eig.eigenvectors.column(i).into_owned());
    let scale = lam[2].abs().max(f64::MIN_POSITIVE);
    let close = |a: f64, b: f64| (a - b).abs() <= DEGENERACY * scale;
    let axes: [Vector3<f64>; 3] = if close(lam[0], lam[1]) && close(lam[1], lam[2]) {
        isotropic_axes(points)
    } else if close(lam[0], lam[1]) {
        let (u, w) = min_rect_axes(&vec[2], points);
        [u, w, vec[2]]
    } else if close(lam[1], lam[2]) {
        let (u, w) = min_rect_axes(&vec[0], points);
        [vec[0], u, w]
    } else {
        vec
    };
    box_along(&axes, points)
}

/// A box along the given (orthonormal) axes, reordered and signed as the module describes.
pub fn box_along(axes: &[Vector3<f64>; 3], points: &[Point3<f64>]) -> OrientedBox {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            let s = p.coords.dot(&axes[k]);
            lo[k] = lo[k].min(s);
            hi[k] = hi[k].max(s);
        }
    }
    let ext: Vec<f64> = (0..3).map(|k| (hi[k] - lo[k]).max(0.0)).collect();
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| ext[j].total_cmp(&ext[i]));
    let centre = (0..3).fold(Vector3::zeros(), |acc, k| {
        acc + axes[k] * (0.5 * (lo[k] + hi[k]))
    });
    let a0 = positive(axes[idx[0]]);
    let a1 = positive(axes[idx[1]]);
    let a2 = a0.cross(&a1);
    OrientedBox {
        centre: Point3::from(centre),
        axes: [a0, a1, a2],
        extents: [ext[idx[0]], ext[idx[1]], ext[idx[2]]],
    }
}

/// Flips `v` so that its component of largest magnitude is positive (ties: the first).
fn positive(v: Vector3<f64>) -> Vector3<f64> {
    let mut k = 0;
    for i in 1..3 {
        if v[i].abs() > v[k].abs() + 1e-12 {
            k = i;
        }
    }
    if v[k] < 0.0 { -v } else { v }
}

/// The two in-plane axes perpendicular to `n` along the minimum-area rectangle of the projected
/// points.
fn min_rect_axes(n: &Vector3<f64>, points: &[Point3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    let (e1, e2) = orthonormal_basis(n);
    let mp: MultiPoint<f64> = points
        .iter()
        .map(|p| Point::new(p.coords.dot(&e1), p.coords.dot(&e2)))
        .collect();
    let Some(rect) = mp.minimum_rotated_rect() else {
        return (e1, e2);
    };
    let ring: Vec<_> = rect.exterior().0.clone();
    if ring.len() < 3 {
        return (e1, e2);
    }
    let d = ring[1] - ring[0];
    let len = (d.x * d.x + d.y * d.y).sqrt();
    if len <= 0.0 {
        return (e1, e2);
    }
    let (c, s) = (d.x / len, d.y / len);
    let u = (e1 * c + e2 * s).normalize();
    let w = n.cross(&u).normalize();
    (u, w)
}

/// Axes for an isotropic inertia: candidate first axes from the normals of the largest convex
/// hull faces (plus the world axes), each completed by a minimum-area rectangle; the smallest box
/// wins.
fn isotropic_axes(points: &[Point3<f64>]) -> [Vector3<f64>; 3] {
    let mut candidates: Vec<Vector3<f64>> = vec![Vector3::x(), Vector3::y(), Vector3::z()];
    let pv: Vec<_> = points.iter().map(super::convert::to_pv).collect();
    if let Ok((hv, ht)) = parry3d_f64::transformation::try_convex_hull(&pv) {
        let mut faces: Vec<(f64, Vector3<f64>)> = ht
            .iter()
            .filter_map(|t| {
                let a = super::convert::from_pv(*hv.get(t[0] as usize)?);
                let b = super::convert::from_pv(*hv.get(t[1] as usize)?);
                let c = super::convert::from_pv(*hv.get(t[2] as usize)?);
                let cr = (b - a).cross(&(c - a));
                let n = cr.norm();
                (n > 0.0).then(|| (n, cr / n))
            })
            .collect();
        faces.sort_by(|x, y| y.0.total_cmp(&x.0));
        candidates.extend(faces.iter().take(8).map(|f| f.1));
    }
    let mut best: Option<(f64, [Vector3<f64>; 3])> = None;
    for n in candidates {
        let (u, w) = min_rect_axes(&n, points);
        let axes = [n, u, w];
        let b = box_along(&axes, points);
        let vol = b.extents.iter().product::<f64>();
        if best.is_none_or(|(v, _)| vol < v * (1.0 - 1e-9)) {
            best = Some((vol, axes));
        }
    }
    best.map(|(_, a)| a)
        .unwrap_or([Vector3::x(), Vector3::y(), Vector3::z()])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};

    fn box_points(size: [f64; 3], rot: &Rotation3<f64>) -> Vec<Point3<f64>> {
        let mut v = Vec::new();
        for i in 0..8 {
            let p = Vector3::new(
                if i & 1 == 0 { -0.5 } else { 0.5 } * size[0],
                if i & 2 == 0 { -0.5 } else { 0.5 } * size[1],
                if i & 4 == 0 { -0.5 } else { 0.5 } * size[2],
            );
            v.push(Point3::from(rot * p));
        }
        v
    }

    fn box_inertia(size: [f64; 3], rot: &Rotation3<f64>) -> Matrix3<f64> {
        let [a, b, c] = size;
        let d = Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b));
        rot.matrix() * d * rot.matrix().transpose() / 12.0
    }

    #[test]
    fn rotated_cube_and_square_bar_recover_their_sides() {
        let rot =
            Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0)), 0.7);
        for size in [
            [1.0, 1.0, 1.0],
            [3.0, 1.0, 1.0],
            [2.0, 2.0, 0.5],
            [3.0, 2.0, 1.0],
        ] {
            let b = principal_box(&box_inertia(size, &rot), &box_points(size, &rot));
            let mut want = size;
            want.sort_by(|x, y| y.total_cmp(x));
            for (got, want) in b.extents.iter().zip(want) {
                assert!((got - want).abs() < 1e-9, "{size:?}: {:?}", b.extents);
            }
            assert!((b.axes[0].cross(&b.axes[1]) - b.axes[2]).norm() < 1e-9);
        }
    }
}
