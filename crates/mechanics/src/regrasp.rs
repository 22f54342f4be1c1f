//! Third-finger regrasp of a planar part (figures 8-9 of Bhola Thapa, "Automatic Grasping
//! Techniques Used in Robot or Automatic Machine to Grasp Intricate Solid Object").
//!
//! Two fingers at `p1`, `p2` (inward normals `n1`, `n2`) squeeze along the line joining them;
//! when that line leaves either friction cone the pair alone cannot hold the part. A third
//! finger at `q` (inward normal `n3`) pushing with `f3` inside its own cone can restore
//! equilibrium with all three forces in their cones.
//!
//! Statics, with an optional external planar wrench `(F, tau)` (about the origin):
//! `f1 + f2 + f3 + F = 0` and `p1 x f1 + p2 x f2 + q x f3 + tau = 0`. Normalise by the squeeze
//! `s = (f1 . u - f2 . u) / 2 = 1`, `u = (p2 - p1) / |p2 - p1|`: how hard the pair pushes
//! towards each other. Then `f1` and `f2` are affine in `f3`:
//! `f1 . u = 1 - (f3 . u + F . u) / 2`,
//! `u x f1 = -((p2 - q) x f3 + p2 x F - tau) / |p2 - p1|`, `f2 = -f1 - f3 - F`.
//! Each planar cone is two half-planes, so the third-finger forces that work form a convex
//! polygon `R` in the `f3` plane: six half-planes (two per cone), all affine in `f3`. It is
//! computed in closed form: its vertices are the feasible pairwise intersections of the six
//! boundary lines (the third cone is pointed, so a non-empty `R` has a vertex), and it is
//! unbounded when a boundary ray of the third cone satisfies every recession condition. From
//! `R`: the directions of `f3` that work (an interval of angles, as `R` is convex and inside the
//! third cone) and the magnitudes (least `|f3|`: the nearest point of `R` to the origin, a
//! vertex or a foot on an edge line; greatest: the farthest vertex, unless unbounded), all
//! relative to the squeeze.

use nalgebra::{Point2, Vector2};
use serde::Serialize;

use super::closure::{NguyenTest, nguyen_planar};
use super::contact::{PlanarContact, PlanarFrame, cross2, planar_frame};
use super::error::MechanicsError;

/// An external planar wrench on the part: force and torque about the origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PlanarWrench {
    /// Force on the part.
    pub force: Vector2<f64>,
    /// Torque about the origin.
    pub torque: f64,
}

/// What a third finger at one candidate location can do.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThirdFinger {
    /// Index of the candidate in the input.
    pub index: usize,
    /// The candidate location.
    pub point: [f64; 2],
    /// Unit inward normal.
    pub normal: [f64; 2],
    /// Some third-finger force restores equilibrium with all three forces in their cones.
    pub feasible: bool,
    /// The working directions of `f3`, as absolute angles (rad, counter-clockwise from +x),
    /// `[low, high]`.
    pub direction_range: Option<[f64; 2]>,
    /// The same directions measured from the third finger's inward normal (rad), within
    /// `[-atan mu3, atan mu3]`.
    pub direction_from_normal: Option<[f64; 2]>,
    /// Least working `|f3|` relative to the squeeze.
    pub magnitude_min: Option<f64>,
    /// Greatest working `|f3|` relative to the squeeze; `None` when unbounded (or infeasible).
    pub magnitude_max: Option<f64>,
    /// The set of working forces is unbounded.
    pub unbounded: bool,
    /// Vertices of the working set in the `f3` plane, counter-clockwise.
    pub region: Vec<[f64; 2]>,
}

/// The regrasp analysis of a two-finger grip.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegraspAnalysis {
    /// Nguyen's test of the pair: when `antipodal`, the squeeze alone already holds.
    pub pair: NguyenTest,
    /// The pure squeeze (`f3 = 0`) is inside both cones.
    pub squeeze_holds: bool,
    /// Each candidate location, in input order.
    pub candidates: Vec<ThirdFinger>,
    /// Indices of the candidates that work: the range of third-finger locations.
    pub feasible_locations: Vec<usize>,
}

/// A half-plane `a . f3 + c >= 0` in the third-finger force plane.
#[derive(Clone, Copy, Debug)]
struct Half {
    a: Vector2<f64>,
    c: f64,
}

/// The two half-planes `g . f >= 0` of a planar cone (edges `n -+ mu t`).
fn cone_normals(frame: &PlanarFrame, mu: f64) -> [Vector2<f64>; 2] {
    let phi = mu.atan();
    let n = frame.normal;
    let t = frame.tangent;
    let lo = n * phi.cos() - t * phi.sin();
    let hi = n * phi.cos() + t * phi.sin();
    // f between lo and hi (counter-clockwise): lo x f >= 0 and f x hi >= 0.
    [Vector2::new(-lo.y, lo.x), Vector2::new(hi.y, -hi.x)]
}

/// Analyses every candidate third-finger location for the grip `finger1`, `finger2` with
/// friction `mu` at the pair and `mu3` at the third finger.
pub fn third_finger(
    finger1: &PlanarContact,
    finger2: &PlanarContact,
    mu: f64,
    candidates: &[PlanarContact],
    mu3: f64,
    external: Option<PlanarWrench>,
) -> Result<RegraspAnalysis, MechanicsError> {
    let mu = super::error::non_negative("mu", mu)?;
    let mu3 = super::error::non_negative("mu3", mu3)?;
    let pair = nguyen_planar(finger1, finger2, mu)?;
    let f1 = planar_frame(0, finger1)?;
    let f2 = planar_frame(1, finger2)?;
    let ext = external.unwrap_or_default();
    if !(ext.force.iter().all(|v| v.is_finite()) && ext.torque.is_finite()) {
        return Err(MechanicsError::parameter(
            "external",
            "components must be finite numbers",
        ));
    }
    let d = f2.point - f1.point;
    let len = d.norm();
    let u = d / len;
    let up = Vector2::new(-u.y, u.x);
    let [g1a, g1b] = cone_normals(&f1, mu);
    let [g2a, g2b] = cone_normals(&f2, mu);
    // f1 = A1(f3) + b1 with f1 . u = 1 - (f3 . u + F . u) / 2 and
    // u x f1 = -((p2 - q) x f3 + p2 x F - tau) / len.
    let p2 = f2.point.coords;
    let squeeze1 =
        u * 0.5 * (2.0 - ext.force.dot(&u)) - up * ((cross2(&p2, &ext.force) - ext.torque) / len);
    let squeeze_f2 = -squeeze1 - ext.force;
    let squeeze_holds = [g1a, g1b].iter().all(|g| g.dot(&squeeze1) >= -1e-12)
        && [g2a, g2b].iter().all(|g| g.dot(&squeeze_f2) >= -1e-12);
    let mut out = Vec::with_capacity(candidates.len());
    for (index, cand) in candidates.iter().enumerate() {
        let f3 = planar_frame(index, cand).map_err(|e| match e {
            MechanicsError::Contact { field, message, .. } => MechanicsError::Contact {
                index,
                field: if field == "point" {
                    "candidate point"
                } else {
                    "candidate normal"
                },
                message,
            },
            other => other,
        })?;
        let r = p2 - f3.point.coords;
        // Linear maps of f3 (as 2x2 matrices applied to f3): f1 = M1 f3 + squeeze1.
        // f1 . u contributes -u (f3 . u) / 2; f1 . up contributes -(r x f3) / len.
        let m1 = |g: &Vector2<f64>| -> Vector2<f64> {
            // g . (M1 f3) = (g . u)(-(u . f3) / 2) + (g . up)(-(r x f3) / len)
            let rx = Vector2::new(-r.y, r.x); // r x f3 = rx . f3
            u * (-(g.dot(&u)) / 2.0) - rx * (g.dot(&up) / len)
        };
        let mut halves = Vec::with_capacity(6);
        for g in [g1a, g1b] {
            halves.push(Half {
                a: m1(&g),
                c: g.dot(&squeeze1),
            });
        }
        // f2 = -f1 - f3 - F: g . f2 = -g . (M1 f3) - g . f3 + g . squeeze_f2.
        for g in [g2a, g2b] {
            halves.push(Half {
                a: -m1(&g) - g,
                c: g.dot(&squeeze_f2),
            });
        }
        let [g3a, g3b] = cone_normals(&f3, mu3);
        halves.push(Half { a: g3a, c: 0.0 });
        halves.push(Half { a: g3b, c: 0.0 });
        out.push(analyse_region(index, &f3, mu3, &halves));
    }
    let feasible_locations = out.iter().filter(|c| c.feasible).map(|c| c.index).collect();
    Ok(RegraspAnalysis {
        pair,
        squeeze_holds,
        candidates: out,
        feasible_locations,
    })
}

fn analyse_region(index: usize, f3: &PlanarFrame, mu3: f64, halves: &[Half]) -> ThirdFinger {
    let scale = halves.iter().fold(1.0f64, |m, h| m.max(h.c.abs()));
    let tol = 1e-9 * scale;
    let inside = |x: &Vector2<f64>| {
        halves
            .iter()
            .all(|h| h.a.dot(x) + h.c >= -tol * (1.0 + x.norm()))
    };
    // Vertices: feasible intersections of pairs of boundary lines.
    let mut verts: Vec<Vector2<f64>> = Vec::new();
    for (i, hi) in halves.iter().enumerate() {
        for hj in halves.iter().skip(i + 1) {
            let det = hi.a.x * hj.a.y - hi.a.y * hj.a.x;
            let na = hi.a.norm() * hj.a.norm();
            if det.abs() <= 1e-12 * na {
                continue;
            }
            let x = Vector2::new(
                (-hi.c * hj.a.y + hj.c * hi.a.y) / det,
                (-hi.a.x * hj.c + hj.a.x * hi.c) / det,
            );
            if x.iter().all(|v| v.is_finite())
                && inside(&x)
                && !verts
                    .iter()
                    .any(|v| (v - x).norm() <= 1e-9 * (1.0 + x.norm()))
            {
                verts.push(x);
            }
        }
    }
    let base = ThirdFinger {
        index,
        point: [f3.point.x, f3.point.y],
        normal: [f3.normal.x, f3.normal.y],
        feasible: false,
        direction_range: None,
        direction_from_normal: None,
        magnitude_min: None,
        magnitude_max: None,
        unbounded: false,
        region: Vec::new(),
    };
    if verts.is_empty() {
        return base;
    }
    // Recession directions: rays along the third cone's edges (every recession direction lies
    // in that cone, and the recession cone's extreme rays lie on boundary lines).
    let phi3 = mu3.atan();
    let n3 = f3.normal;
    let t3 = f3.tangent;
    let mut rays = Vec::new();
    for h in halves {
        for d in [Vector2::new(-h.a.y, h.a.x), Vector2::new(h.a.y, -h.a.x)] {
            let l = d.norm();
            if l > 0.0 {
                let d = d / l;
                if halves.iter().all(|g| g.a.dot(&d) >= -1e-12 * g.a.norm()) && d.dot(&n3) > 0.0 {
                    rays.push(d);
                }
            }
        }
    }
    for s in [-1.0, 1.0] {
        let d = n3 * phi3.cos() + t3 * (s * phi3.sin());
        if halves.iter().all(|g| g.a.dot(&d) >= -1e-12 * g.a.norm()) {
            rays.push(d);
        }
    }
    let unbounded = !rays.is_empty();
    // Angles from the third normal (everything lies in its cone, within +-pi/2).
    let rel = |x: &Vector2<f64>| x.dot(&t3).atan2(x.dot(&n3));
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for x in verts.iter().filter(|x| x.norm() > tol).chain(rays.iter()) {
        let a = rel(x);
        lo = lo.min(a);
        hi = hi.max(a);
    }
    let origin_inside = verts.iter().any(|v| v.norm() <= tol) || inside(&Vector2::zeros());
    if origin_inside && !lo.is_finite() {
        // Only the zero force works: the squeeze alone holds, no third push is needed.
        lo = 0.0;
        hi = 0.0;
    }
    let theta_n = n3.y.atan2(n3.x);
    // Least magnitude: a vertex, or the foot of the origin on a boundary line inside R.
    let mut rmin = verts.iter().map(|v| v.norm()).fold(f64::INFINITY, f64::min);
    if origin_inside {
        rmin = 0.0;
    }
    for h in halves {
        let a2 = h.a.norm_squared();
        if a2 > 0.0 {
            let foot = -h.a * (h.c / a2);
            if inside(&foot) {
                rmin = rmin.min(foot.norm());
            }
        }
    }
    let rmax = (!unbounded).then(|| verts.iter().map(|v| v.norm()).fold(0.0, f64::max));
    // Counter-clockwise order around the centroid.
    let c = verts.iter().fold(Vector2::zeros(), |a, v| a + v) / verts.len() as f64;
    let mut region = verts.clone();
    region.sort_by(|a, b| {
        let ta = (a.y - c.y).atan2(a.x - c.x);
        let tb = (b.y - c.y).atan2(b.x - c.x);
        ta.total_cmp(&tb)
    });
    ThirdFinger {
        feasible: true,
        direction_range: Some([theta_n + lo, theta_n + hi]),
        direction_from_normal: Some([lo, hi]),
        magnitude_min: Some(rmin),
        magnitude_max: rmax,
        unbounded,
        region: region.iter().map(|v| [v.x, v.y]).collect(),
        ..base
    }
}

/// Convenience: the candidate's contact from a point and inward normal.
pub fn candidate(point: Point2<f64>, normal: Vector2<f64>) -> PlanarContact {
    PlanarContact::new(point, normal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_pair_is_rescued_by_a_side_push() {
        // Fingers on parallel faces, offset by more than the cones allow (Nguyen fails). A
        // push on a side face below finger 2 restores equilibrium (checked against sampling of
        // f3 in tests/mechanics_regrasp.rs); a push from above cannot.
        let f1 = PlanarContact::new(Point2::new(-1.0, 0.0), Vector2::new(1.0, 0.0));
        let f2 = PlanarContact::new(Point2::new(1.0, 1.5), Vector2::new(-1.0, 0.0));
        let side = candidate(Point2::new(1.0, -0.5), Vector2::new(-1.0, 0.0));
        let top = candidate(Point2::new(0.0, 2.0), Vector2::new(0.0, -1.0));
        let r = third_finger(&f1, &f2, 0.5, &[side, top], 0.5, None).unwrap();
        assert!(!r.pair.antipodal);
        assert!(!r.squeeze_holds);
        assert_eq!(r.feasible_locations, vec![0]);
        let c = &r.candidates[0];
        let [lo, hi] = c.direction_from_normal.unwrap();
        assert!(lo >= -0.5f64.atan() - 1e-9 && hi <= 0.5f64.atan() + 1e-9 && lo < hi);
        let (rmin, rmax) = (c.magnitude_min.unwrap(), c.magnitude_max.unwrap());
        assert!(0.0 < rmin && rmin < rmax && !c.unbounded);
    }
}
