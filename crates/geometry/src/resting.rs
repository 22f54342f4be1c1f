//! Resting poses: how a rigid object comes to rest on a horizontal support, quasi-statically.
//!
//! The object can rest only on a face of its convex hull (hull triangles whose normals agree
//! within [`HULL_FACE_TOLERANCE`] merged into one face), and stably only on a face onto which its
//! centre of mass projects inside. Each face's chance of being the one it lands on is the solid
//! angle the face subtends at the centre of mass over 4 pi (a drop from a uniformly random
//! orientation, as trimesh's `compute_stable_poses` and Wiegley, Goldberg et al. 1996 take it).
//! An unstable face passes its chance on: the object tips over the face's edge nearest the
//! projected centre of mass onto the hull face across that edge, and so on down to a stable face
//! (each tip lowers the centre of mass, so the chain ends).
//!
//! A pose is the rigid motion that sets the object on its face: the face's outward normal turned
//! to -z by the smallest rotation, the centre of mass kept above its own x and y, the face on
//! z = 0.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use super::error::GeometryError;
use super::facets::facets;
use super::mass::convex_hull;
use super::mesh::{Mesh, NO_NEIGHBOUR};

/// Hull triangles whose normals differ by less than this (rad) are one plane of the hull: the
/// two triangles of a box's side. Tipping is followed between these exact planes, so that no
/// merged, slightly bent face can send the object back and forth.
pub const HULL_PLANE_TOLERANCE: f64 = 1e-4;

/// Stable hull planes whose normals differ by less than this (rad) are one resting face, the
/// way a person sees it: a scan's flat side is a fan of nearly coplanar hull triangles, of which
/// the centre of mass may fall on two. A tessellated cylinder's strips stay apart (64 segments
/// are 5.6 degrees apart).
pub const HULL_FACE_TOLERANCE: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// Probabilities closer than this are a tie, broken by the smaller turn from the file's
/// orientation (so a part already resting on one of two equal faces stays as it is).
const TIE: f64 = 1e-9;

/// One way the object can rest on the support.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RestingPose {
    /// Outward unit normal of the hull face it rests on, in the model frame (before the pose).
    pub normal: [f64; 3],
    /// Area of that face (m^2).
    pub area: f64,
    /// Chance of coming to rest on this face, in [0, 1]: its own solid angle and the shares of
    /// the unstable faces that tip onto it.
    pub probability: f64,
    /// The face's own solid angle at the centre of mass over 4 pi.
    pub own_share: f64,
    /// Height of the centre of mass above the support (m).
    pub centre_height: f64,
    /// Distance from the centre of mass's projection to the nearest edge of the face (m): how
    /// far it can be pushed sideways before it tips.
    pub margin: f64,
    /// The rigid motion from the model frame to the resting pose (the face on z = 0).
    #[serde(skip)]
    pub transform: Isometry3<f64>,
}

impl RestingPose {
    /// The pose as URDF roll, pitch, yaw (rad, fixed axes x then y then z) and translation (m),
    /// the arguments of the grasp language's `pose rpy(...)`.
    pub fn rpy_at(&self) -> ([f64; 3], [f64; 3]) {
        let (r, p, y) = self.transform.rotation.euler_angles();
        let t = self.transform.translation.vector;
        ([r, p, y], [t.x, t.y, t.z])
    }

    /// The pose's rotation as a unit quaternion x, y, z, w with w >= 0.
    pub fn orientation(&self) -> [f64; 4] {
        let q = self.transform.rotation.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.i, s * q.j, s * q.k, s * q.w]
    }
}

/// The stable resting poses of a mesh with its centre of mass `com`, most probable first (ties:
/// the smaller turn from the mesh's orientation, then the larger face). Their probabilities sum
/// to 1 when the centre of mass lies inside the hull.
pub fn resting_poses(mesh: &Mesh, com: &Point3<f64>) -> Result<Vec<RestingPose>, GeometryError> {
    let hull = convex_hull(mesh)?;
    let faces = facets(&hull, HULL_PLANE_TOLERANCE);
    if faces.is_empty() {
        return Err(GeometryError::NoVolume {
            reason: "the convex hull has no faces".into(),
        });
    }
    let mut face_of = vec![usize::MAX; hull.triangles().len()];
    for (i, f) in faces.iter().enumerate() {
        for &t in &f.triangles {
            face_of[t] = i;
        }
    }
    let verts = hull.vertices();
    // Height of the centre of mass above the support when resting on the plane with normal n.
    let height = |n: &Vector3<f64>| {
        verts
            .iter()
            .map(|v| n.dot(&(v - com)))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let diag = {
        let (lo, hi) = hull.bounds();
        (hi - lo).norm()
    };
    let mut share = vec![0.0; faces.len()];
    let mut tips_to: Vec<Option<usize>> = vec![None; faces.len()];
    let mut margins = vec![0.0; faces.len()];
    for (i, f) in faces.iter().enumerate() {
        let (w, tip, margin) = tipping(&hull, &face_of, i, f, com, diag);
        share[i] = w;
        tips_to[i] = tip;
        margins[i] = margin;
    }
    let total: f64 = share.iter().sum();
    let norm = if total > 0.0 { total } else { 1.0 };
    // Where each face's chain ends, memoised; a cycle (rounding only: each tip lowers the centre
    // of mass) ends on its lowest face.
    let mut end: Vec<Option<usize>> = vec![None; faces.len()];
    for i in 0..faces.len() {
        let mut path = vec![i];
        let mut at = i;
        let last = loop {
            if let Some(e) = end[at] {
                break e;
            }
            match tips_to[at] {
                None => break at,
                Some(next) if path.contains(&next) => {
                    let from = path.iter().position(|&p| p == next).unwrap_or(0);
                    break path[from..]
                        .iter()
                        .copied()
                        .min_by(|&a, &b| {
                            height(&faces[a].normal)
                                .total_cmp(&height(&faces[b].normal))
                                .then(a.cmp(&b))
                        })
                        .unwrap_or(at);
                }
                Some(next) => {
                    path.push(next);
                    at = next;
                }
            }
        };
        for p in path {
            end[p] = Some(last);
        }
    }
    let mut probability = vec![0.0; faces.len()];
    for i in 0..faces.len() {
        let e = end[i].unwrap_or(i);
        probability[e] += share[i] / norm;
    }
    // The stable planes, most probable first, merged into the faces a person sees.
    let mut stable: Vec<usize> = (0..faces.len()).filter(|&i| probability[i] > 0.0).collect();
    stable.sort_by(|&a, &b| probability[b].total_cmp(&probability[a]).then(a.cmp(&b)));
    let cos_face = HULL_FACE_TOLERANCE.cos();
    let mut groups: Vec<(usize, f64, f64)> = Vec::new();
    for i in stable {
        match groups
            .iter_mut()
            .find(|g| faces[g.0].normal.dot(&faces[i].normal) >= cos_face)
        {
            Some(g) => {
                g.1 += probability[i];
                g.2 += share[i] / norm;
            }
            None => groups.push((i, probability[i], share[i] / norm)),
        }
    }
    let mut out: Vec<(f64, usize, RestingPose)> = groups
        .into_iter()
        .map(|(i, p, own)| {
            let f = &faces[i];
            let n = f.normal;
            let h = height(&n);
            let rotation = turn_down(&n);
            let lifted = Point3::new(com.x, com.y, h);
            let translation = lifted - rotation * com;
            let pose = RestingPose {
                normal: [n.x, n.y, n.z],
                area: f.area,
                probability: p,
                own_share: own,
                centre_height: h,
                margin: margins[i],
                transform: Isometry3::from_parts(Translation3::from(translation), rotation),
            };
            (rotation.angle(), i, pose)
        })
        .collect();
    out.sort_by(|(ra, i, a), (rb, j, b)| {
        let tied = (a.probability - b.probability).abs() <= TIE;
        let by_p = if tied {
            std::cmp::Ordering::Equal
        } else {
            b.probability.total_cmp(&a.probability)
        };
        by_p.then(ra.total_cmp(rb))
            .then(b.area.total_cmp(&a.area))
            .then(i.cmp(j))
    });
    Ok(out.into_iter().map(|(_, _, p)| p).collect())
}

/// Face `i`'s solid angle at `com`, the face it tips onto (none when `com` projects inside
/// it) and its margin (distance from the projection to the nearest edge, 0 when outside).
fn tipping(
    hull: &Mesh,
    face_of: &[usize],
    i: usize,
    f: &super::facets::Facet,
    com: &Point3<f64>,
    diag: f64,
) -> (f64, Option<usize>, f64) {
    let n = f.normal;
    let mut w = 0.0;
    // The centre of mass dropped onto the face's plane.
    let q = com + n * n.dot(&(f.centroid - com));
    let mut inside = f64::INFINITY;
    // (gap to the edge segment, distance outside its line, the face across it)
    let mut nearest: Option<(f64, f64, usize)> = None;
    for &t in &f.triangles {
        let Some(c) = hull.corners(t) else { continue };
        w += solid_angle(com, &c);
        for k in 0..3 {
            let nb = hull.adjacency()[t][k];
            let other = if nb == NO_NEIGHBOUR {
                usize::MAX
            } else {
                face_of.get(nb as usize).copied().unwrap_or(usize::MAX)
            };
            if other == i {
                continue;
            }
            // Boundary edges run counter-clockwise about n: e x n points out of the face.
            let (a, e) = (c[k], c[(k + 1) % 3] - c[k]);
            let Some(out) = e.cross(&n).try_normalize(0.0) else {
                continue;
            };
            let d = (q - a).dot(&out);
            inside = inside.min(-d);
            if d > 0.0 && other != usize::MAX {
                let s = ((q - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                let gap = (q - (a + e * s)).norm();
                if nearest.is_none_or(|(g, dd, _)| gap < g || (gap == g && d > dd)) {
                    nearest = Some((gap, d, other));
                }
            }
        }
    }
    // On an edge counts as unstable: the least push tips it.
    if inside > 1e-12 * diag {
        (w, None, inside)
    } else {
        (w, nearest.map(|x| x.2), 0.0)
    }
}

/// The smallest rotation taking `n` to -z (a half turn about x when `n` is +z).
fn turn_down(n: &Vector3<f64>) -> UnitQuaternion<f64> {
    let down = -Vector3::z();
    UnitQuaternion::rotation_between(n, &down).unwrap_or_else(|| {
        if n.dot(&down) > 0.0 {
            UnitQuaternion::identity()
        } else {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        }
    })
}

/// Solid angle of triangle `c` seen from `o` (Van Oosterom and Strackee 1983), positive when
/// `o` is on the side its normal points away from.
fn solid_angle(o: &Point3<f64>, c: &[Point3<f64>; 3]) -> f64 {
    let a = c[0] - o;
    let b = c[1] - o;
    let d = c[2] - o;
    let (la, lb, ld) = (a.norm(), b.norm(), d.norm());
    let num = a.dot(&b.cross(&d));
    let den = la * lb * ld + a.dot(&b) * ld + a.dot(&d) * lb + b.dot(&d) * la;
    2.0 * num.atan2(den)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_seen_from_a_cube_centre_covers_a_twelfth() {
        // Half of one face of the unit cube, seen from its centre: 4 pi / 12.
        let o = Point3::new(0.5, 0.5, 0.5);
        let c = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
        ];
        let w = solid_angle(&o, &c);
        assert!((w - 4.0 * std::f64::consts::PI / 12.0).abs() < 1e-12, "{w}");
    }

    #[test]
    fn turning_down_takes_every_normal_to_minus_z() {
        for n in [
            Vector3::z(),
            -Vector3::z(),
            Vector3::x(),
            Vector3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let r = turn_down(&n);
            assert!((r * n + Vector3::z()).norm() < 1e-12, "{n:?}");
        }
    }
}
