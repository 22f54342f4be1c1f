//! The third finger of Bhola Thapa's "Automatic Grasping Techniques Used in Robot or Automatic
//! Machine to Grasp Intricate Solid Object" (figures 8-9) as advice when two fingers cannot hold the part: two
//! faces meeting at psi beyond 2 atan(mu) leave the squeeze outside a friction cone, but a third
//! push elsewhere on the part can bring both finger forces back inside their cones.
//!
//! The question is planar, as in the paper: the plane spanned by the two faces' normals, through
//! the middle of the pair. In it the fingers close along the bisector of the normals and touch
//! the faces' planes; the third finger may touch the part's cross-section in that plane (the mesh
//! cut by the plane, one candidate per cut triangle, away from the two faces). The mechanics
//! ([`mechanics::regrasp::third_finger`]) gives, for each candidate, whether some push
//! inside its own cone restores equilibrium with every force inside its cone, the directions
//! that work and the least and greatest push, relative to the squeeze. No external load is
//! included: the paper's construction is about holding at all, before the part's weight.

use nalgebra::{Point2, Point3, Vector2, Vector3};

use geometry::{Facet, Mesh};
use mechanics::contact::PlanarContact;
use mechanics::regrasp::third_finger;

use super::result::{ThirdFingerAdvice, ThirdFingerPush};

/// Candidate third-finger locations kept from the cross-section (evenly spread round it).
const MAX_CANDIDATES: usize = 96;
/// A cut triangle whose normal lies this far out of the plane (its in-plane part below this
/// fraction) is nearly parallel to the plane and gives no usable in-plane normal.
const MIN_IN_PLANE: f64 = 0.3;

/// A face pair two fingers cannot hold: its facets (outward normals), their indices and the
/// angle between them.
#[derive(Clone, Copy)]
pub struct Pair<'a> {
    /// The first face of the pair.
    pub fa: &'a Facet,
    /// The second face of the pair.
    pub fb: &'a Facet,
    /// The two faces' facet numbers.
    pub facets: [usize; 2],
    /// The angle between the faces' planes (rad).
    pub psi: f64,
}

/// Face pairs tried, largest first.
const MAX_PAIRS: usize = 6;

/// The face pairs two fingers cannot hold (facing each other, psi above `max_angle` but below
/// 90 degrees) that a hand can reach (not resting on the support at `support_z`, model frame),
/// largest first; the first a third finger rescues gives the advice.
pub fn advise_any(
    mesh: &Mesh,
    facets: &[Facet],
    mu: f64,
    max_angle: f64,
    support_z: Option<f64>,
    world: &impl Fn(&Point3<f64>) -> [f64; 3],
) -> Option<ThirdFingerAdvice> {
    let scale = {
        let (lo, hi) = mesh.bounds();
        (hi - lo).norm().max(f64::MIN_POSITIVE)
    };
    let on_support = |f: &Facet| {
        support_z.is_some_and(|z| f.normal.z < -0.99 && (f.centroid.z - z).abs() < 1e-3 * scale)
    };
    let mut pairs = Vec::new();
    for (i, a) in facets.iter().enumerate() {
        if on_support(a) {
            continue;
        }
        for (j, b) in facets.iter().enumerate().skip(i + 1) {
            if on_support(b) {
                continue;
            }
            let cos_psi = -a.normal.dot(&b.normal);
            if cos_psi <= 1e-9 {
                continue;
            }
            let psi = cos_psi.min(1.0).acos();
            if psi > max_angle + 1e-12 {
                pairs.push((a.area.min(b.area), i, j, psi));
            }
        }
    }
    pairs.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    pairs
        .into_iter()
        .take(MAX_PAIRS)
        .find_map(|(_, i, j, psi)| {
            let pair = Pair {
                fa: facets.get(i)?,
                fb: facets.get(j)?,
                facets: [i, j],
                psi,
            };
            advise(mesh, &pair, mu, support_z, world)
        })
}

/// Where a third finger would rescue the pair of `fa` and `fb` (outward normals), or `None`
/// when the question does not arise (parallel faces) or no cross-section point works.
pub fn advise(
    mesh: &Mesh,
    pair: &Pair<'_>,
    mu: f64,
    support_z: Option<f64>,
    world: &impl Fn(&Point3<f64>) -> [f64; 3],
) -> Option<ThirdFingerAdvice> {
    let Pair {
        fa,
        fb,
        facets,
        psi,
    } = *pair;
    let (na, nb) = (-fa.normal, -fb.normal);
    let w = na.cross(&nb).try_normalize(1e-9)?;
    // Finger a pushes along +u, finger b along -u: the bisector of the two inward normals.
    let u = (na - nb).try_normalize(1e-9)?;
    let v = w.cross(&u);
    let m = nalgebra::center(&fa.centroid, &fb.centroid);
    let on_plane = |c: &Point3<f64>, n: &Vector3<f64>| -> Option<Point3<f64>> {
        let s = u.dot(n);
        (s.abs() > 1e-9).then(|| m + u * ((c - m).dot(n) / s))
    };
    let p1 = on_plane(&fa.centroid, &fa.normal)?;
    let p2 = on_plane(&fb.centroid, &fb.normal)?;
    let to2 = |p: &Point3<f64>| Point2::new((p - m).dot(&u), (p - m).dot(&v));
    let dir2 = |d: &Vector3<f64>| Vector2::new(d.dot(&u), d.dot(&v));
    let f1 = PlanarContact::new(to2(&p1), dir2(&na));
    let f2 = PlanarContact::new(to2(&p2), dir2(&nb));
    let reach = 0.05 * (p2 - p1).norm();

    let mut cuts = section(mesh, &m, &w, fa, fb, support_z);
    cuts.retain(|(p, _)| (p - p1).norm() > reach && (p - p2).norm() > reach);
    if cuts.is_empty() {
        return None;
    }
    // Deterministic, evenly spread subset: by angle round the pair's middle.
    cuts.sort_by(|(a, _), (b, _)| {
        let (a2, b2) = (to2(a), to2(b));
        a2.y.atan2(a2.x).total_cmp(&b2.y.atan2(b2.x))
    });
    let step = cuts.len().div_ceil(MAX_CANDIDATES).max(1);
    let cuts: Vec<(Point3<f64>, Vector3<f64>)> = cuts.into_iter().step_by(step).collect();
    let candidates: Vec<PlanarContact> = cuts
        .iter()
        .map(|(p, n)| PlanarContact::new(to2(p), dir2(n)))
        .collect();
    let analysis = third_finger(&f1, &f2, mu, &candidates, mu, None).ok()?;
    let best = analysis
        .candidates
        .iter()
        .filter(|c| c.feasible)
        .min_by(|a, b| {
            let key =
                |c: &mechanics::regrasp::ThirdFinger| c.magnitude_min.unwrap_or(f64::INFINITY);
            key(a).total_cmp(&key(b)).then(a.index.cmp(&b.index))
        })?;
    let (bp, bn) = cuts.get(best.index)?;
    let v3 = |d: &Vector3<f64>| [d.x, d.y, d.z];
    Some(ThirdFingerAdvice {
        facets,
        psi,
        needed_mu: (psi.abs() / 2.0).tan(),
        plane_normal: v3(&w),
        contacts: [world(&p1), world(&p2)],
        squeeze: v3(&u),
        candidates: candidates.len(),
        feasible: analysis.feasible_locations.len(),
        best: ThirdFingerPush {
            point: world(bp),
            normal: v3(bn),
            direction_from_normal: best.direction_from_normal.unwrap_or([0.0, 0.0]),
            magnitude_min: best.magnitude_min.unwrap_or(0.0),
            magnitude_max: best.magnitude_max,
        },
    })
}

/// The mesh cut by the plane through `o` with normal `w`: for each triangle the plane crosses
/// (not one of the pair's faces, and not resting on the support, where no finger goes), the
/// middle of the cut and the triangle's inward normal projected into the plane.
fn section(
    mesh: &Mesh,
    o: &Point3<f64>,
    w: &Vector3<f64>,
    fa: &Facet,
    fb: &Facet,
    support_z: Option<f64>,
) -> Vec<(Point3<f64>, Vector3<f64>)> {
    let (lo, hi) = mesh.bounds();
    let tol = 1e-3 * (hi - lo).norm();
    let skip: std::collections::BTreeSet<usize> =
        fa.triangles.iter().chain(&fb.triangles).copied().collect();
    let mut out = Vec::new();
    for t in 0..mesh.triangles().len() {
        if skip.contains(&t) {
            continue;
        }
        let (Some(c), Some((n, _))) = (mesh.corners(t), mesh.normal_and_area(t)) else {
            continue;
        };
        if support_z.is_some_and(|z| c.iter().all(|p| (p.z - z).abs() < tol)) {
            continue;
        }
        let d = c.map(|p| (p - o).dot(w));
        let mut hits = Vec::with_capacity(2);
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            if (d[i] < 0.0) != (d[j] < 0.0) {
                let s = d[i] / (d[i] - d[j]);
                hits.push(c[i] + (c[j] - c[i]) * s);
            }
        }
        let [a, b] = hits.as_slice() else { continue };
        let inward = -n;
        let flat = inward - w * inward.dot(w);
        if flat.norm() < MIN_IN_PLANE {
            continue;
        }
        let at = nalgebra::center(a, b);
        // A fingertip needs room above the support.
        if support_z.is_some_and(|z| at.z - z < 0.02 * (hi - lo).norm()) {
            continue;
        }
        if let Some(n2) = flat.try_normalize(1e-12) {
            out.push((at, n2));
        }
    }
    out
}
