//! Antipodal contact pairs on curved surfaces, by ray casting through the object.
//!
//! Surface points come from [`super::sampling::surface_samples`] (area-stratified, no random
//! numbers). For a primitive each sample of the tessellation is moved onto the exact surface by a
//! ray cast along its normal, and takes the exact normal. For a sample p with outward normal n the
//! closing line runs along -n: a ray from far outside on the +n side must reach p first (else p is
//! hidden behind another part of the object and skipped), and a ray from far outside on the -n side
//! finds the far contact q, the first surface a finger closing from that side touches. The pair is
//! kept when the segment p-q lies inside both friction cones (half-angle given) and its length is
//! within the opening. Pairs whose contacts are both within `min_distance` of an earlier pair's
//! (in either order) are dropped as duplicates.

use nalgebra::{Point3, Vector3};
use parry3d_f64::query::Ray;

use super::convert::{from_pv, from_vv, to_pv, to_vv};
use super::error::GeometryError;
use super::gripper::GripPose;
use super::model::ObjectModel;
use super::sampling::surface_samples;

/// What an antipodal pair must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntipodalParams {
    /// Surface samples to try.
    pub samples: usize,
    /// Friction cone half-angle atan(mu) (rad).
    pub cone_half_angle: f64,
    /// The least width the jaw closes to (m).
    pub min_width: f64,
    /// The widest the jaw opens (m).
    pub max_width: f64,
    /// Pairs closer than this to a kept pair are duplicates (m).
    pub min_distance: f64,
}

/// Two contacts a parallel jaw can squeeze along the line joining them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntipodalPair {
    /// The first contact (model frame).
    pub p1: Point3<f64>,
    /// Outward unit normal at p1.
    pub n1: Vector3<f64>,
    /// The second contact, where the ray from p1 along -n1 leaves the object.
    pub p2: Point3<f64>,
    /// Outward unit normal at p2.
    pub n2: Vector3<f64>,
    /// |p2 - p1| (m).
    pub width: f64,
    /// Unit vector from p1 to p2 (the closing direction v_o).
    pub closing: Vector3<f64>,
    /// Angles between the closing line and the inward normals at p1 and p2 (rad).
    pub angle1: f64,
    /// The angle at p2 (rad), as `angle1` at p1.
    pub angle2: f64,
}

impl AntipodalPair {
    /// Midpoint of the two contacts.
    pub fn centre(&self) -> Point3<f64> {
        nalgebra::center(&self.p1, &self.p2)
    }

    /// The grip pose centred between the contacts, approached along `approach`.
    pub fn grip_pose(&self, approach: Vector3<f64>) -> GripPose {
        GripPose {
            point: self.centre(),
            approach,
            closing: self.closing,
            opening: self.width,
        }
    }
}

/// The contacts a jaw closing along the line through `point` with direction `closing` makes:
/// the first surface met from outside on either side (rays from beyond the object towards
/// `point`). `None` when a ray misses or the two contacts coincide. The pair's `angle1` and
/// `angle2` say how far the line leaves each friction cone's axis: the caller compares them with
/// atan(mu). Used to slide an antipodal grip along a curved surface.
pub fn antipodal_through(
    model: &ObjectModel,
    point: &Point3<f64>,
    closing: &Vector3<f64>,
) -> Option<AntipodalPair> {
    let u = closing.try_normalize(1e-12)?;
    if !point.coords.iter().all(|c| c.is_finite()) {
        return None;
    }
    let (shape, pose) = model.exact_shape();
    let (lo, hi) = model.mesh().bounds();
    let diag = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let far = 2.0 * diag + (point - nalgebra::center(&lo, &hi)).norm();
    let cast = |origin: Point3<f64>, dir: Vector3<f64>| -> Option<(Point3<f64>, Vector3<f64>)> {
        let ray = Ray::new(to_pv(&origin), to_vv(&dir));
        let hit = shape.cast_ray_and_get_normal(&pose, &ray, 2.0 * far, false)?;
        let p = from_pv(ray.point_at(hit.time_of_impact));
        let mut n = from_vv(hit.normal).try_normalize(0.0)?;
        if n.dot(&dir) > 0.0 {
            n = -n;
        }
        Some((p, n))
    };
    let (p1, n1) = cast(point - u * far, u)?;
    let (p2, n2) = cast(point + u * far, -u)?;
    let d = p2 - p1;
    let width = d.norm();
    if width <= 1e-9 * diag {
        return None;
    }
    let v = d / width;
    Some(AntipodalPair {
        p1,
        n1,
        p2,
        n2,
        width,
        closing: v,
        angle1: v.dot(&(-n1)).clamp(-1.0, 1.0).acos(),
        angle2: (-v).dot(&(-n2)).clamp(-1.0, 1.0).acos(),
    })
}

/// Antipodal pairs of the model's exact surface (see the module documentation).
pub fn antipodal_pairs(
    model: &ObjectModel,
    params: &AntipodalParams,
) -> Result<Vec<AntipodalPair>, GeometryError> {
    check(params)?;
    let (shape, pose) = model.exact_shape();
    let (lo, hi) = model.mesh().bounds();
    let diag = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let far = 2.0 * diag;
    let snap_tol = 1e-6 * diag;
    let is_primitive = model.primitive().is_some();
    let cast = |origin: &Point3<f64>, dir: &Vector3<f64>| -> Option<(Point3<f64>, Vector3<f64>)> {
        let ray = Ray::new(to_pv(origin), to_vv(dir));
        let hit = shape.cast_ray_and_get_normal(&pose, &ray, 2.0 * far, false)?;
        let p = from_pv(ray.point_at(hit.time_of_impact));
        let mut n = from_vv(hit.normal).try_normalize(0.0)?;
        // The surface met first from outside faces the ray.
        if n.dot(dir) > 0.0 {
            n = -n;
        }
        Some((p, n))
    };
    let cos_cone = params.cone_half_angle.cos();
    let mut out: Vec<AntipodalPair> = Vec::new();
    let mut dedup = Dedup::new(params.min_distance);
    for s in surface_samples(model.mesh(), params.samples) {
        let (p, n) = if is_primitive {
            match cast(&(s.point + s.normal * far), &(-s.normal)) {
                Some(hit) => hit,
                None => continue,
            }
        } else {
            (s.point, s.normal)
        };
        // p must be the first surface along -n from outside.
        let Some((near, _)) = cast(&(p + n * far), &(-n)) else {
            continue;
        };
        if (near - p).norm() > snap_tol.max(1e-9) + 1e-6 * far {
            continue;
        }
        let Some((q, nq)) = cast(&(p - n * far), &n) else {
            continue;
        };
        let d = q - p;
        let width = d.norm();
        if !(width >= params.min_width.max(snap_tol) && width <= params.max_width) {
            continue;
        }
        let u = d / width;
        let c1 = u.dot(&(-n));
        let c2 = (-u).dot(&(-nq));
        if c1 < cos_cone || c2 < cos_cone {
            continue;
        }
        let cand = AntipodalPair {
            p1: p,
            n1: n,
            p2: q,
            n2: nq,
            width,
            closing: u,
            angle1: c1.clamp(-1.0, 1.0).acos(),
            angle2: c2.clamp(-1.0, 1.0).acos(),
        };
        if !dedup.is_duplicate(&cand, &out) {
            dedup.insert(&cand, out.len());
            out.push(cand);
        }
    }
    Ok(out)
}

/// Duplicate detection through a grid of pair centres: two pairs whose contacts are each within
/// d of the other's have centres within d, so only neighbouring cells need checking. The map is
/// only looked up, never iterated, so the result does not depend on hashing.
struct Dedup {
    d: f64,
    cells: std::collections::HashMap<[i64; 3], Vec<usize>>,
}

impl Dedup {
    fn new(d: f64) -> Dedup {
        Dedup {
            d,
            cells: std::collections::HashMap::new(),
        }
    }

    fn cell(&self, p: &Point3<f64>) -> [i64; 3] {
        let s = if self.d > 0.0 { self.d } else { 1.0 };
        [
            (p.x / s).floor() as i64,
            (p.y / s).floor() as i64,
            (p.z / s).floor() as i64,
        ]
    }

    fn is_duplicate(&self, cand: &AntipodalPair, kept: &[AntipodalPair]) -> bool {
        if self.d <= 0.0 {
            return false;
        }
        let c = self.cell(&cand.centre());
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &i in list {
                        let Some(k) = kept.get(i) else { continue };
                        let same = (k.p1 - cand.p1).norm().max((k.p2 - cand.p2).norm());
                        let swapped = (k.p1 - cand.p2).norm().max((k.p2 - cand.p1).norm());
                        if same.min(swapped) < self.d {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    fn insert(&mut self, cand: &AntipodalPair, index: usize) {
        if self.d > 0.0 {
            let c = self.cell(&cand.centre());
            self.cells.entry(c).or_default().push(index);
        }
    }
}

fn check(p: &AntipodalParams) -> Result<(), GeometryError> {
    let bad = |name, value, expected| {
        Err(GeometryError::InvalidParameter {
            name,
            value,
            expected,
        })
    };
    if !(p.cone_half_angle.is_finite()
        && (0.0..std::f64::consts::FRAC_PI_2).contains(&p.cone_half_angle))
    {
        return bad(
            "cone_half_angle",
            p.cone_half_angle,
            "an angle in [0, pi/2) rad",
        );
    }
    if !(p.min_width.is_finite() && p.min_width >= 0.0) {
        return bad("min_width", p.min_width, "a length >= 0");
    }
    if p.max_width.is_nan() || p.max_width < p.min_width {
        return bad("max_width", p.max_width, "a length >= min_width");
    }
    if !(p.min_distance.is_finite() && p.min_distance >= 0.0) {
        return bad("min_distance", p.min_distance, "a length >= 0");
    }
    if p.samples > 1_000_000 {
        return bad("samples", p.samples as f64, "at most 1,000,000 samples");
    }
    Ok(())
}
