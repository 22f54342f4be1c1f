//! Planar facets: coplanar neighbouring triangles merged within an angle tolerance, and on
//! scanned meshes the noisy triangles of a flat side merged into the face a person sees.
//!
//! Seeds are taken in order of decreasing triangle area (ties by index); each facet grows
//! breadth-first over edge adjacency. A neighbour joins when its normal is within the angle
//! tolerance of the facet's running area-weighted normal, or (the scan rule, [`FacetParams`])
//! when its normal is within a wider noise angle and its three corners lie within a plane
//! tolerance of the facet's plane (the running area-weighted normal through the running
//! area-weighted centroid: the least-squares plane of the facet's area, up to the noise). The
//! plane tolerance bounds how far a facet can wrap round a curved surface, so a rounded edge
//! stays out of the face it bounds. Open and non-manifold edges stop the growth. Each facet
//! carries its boundary as ordered loops of 3-D points: the outer loop first, counter-clockwise
//! about the normal, then holes; points where the boundary runs straight are dropped.
//!
//! The scan rule is for scans only ([`FacetParams::for_mesh`]): a mesh is taken for one when
//! most of its triangles fold both ways ([`rough_share`]). A smooth tessellation folds one way
//! over a whole region, so its strips stay apart whatever their size.

use nalgebra::{Point3, Vector3};

use super::convert::orthonormal_basis;
use super::mesh::{Mesh, NO_NEIGHBOUR};

/// Sine of the turning angle below which a boundary point is dropped as collinear.
const COLLINEAR_SINE: f64 = 1e-6;

/// One planar facet.
#[derive(Debug, Clone, PartialEq)]
pub struct Facet {
    /// Unit outward normal (area-weighted mean of its triangles).
    pub normal: Vector3<f64>,
    /// The facet's area (m^2).
    pub area: f64,
    /// The facet's centroid.
    pub centroid: Point3<f64>,
    /// Boundary loops: the outer one first (counter-clockwise about `normal`), then holes.
    pub loops: Vec<Vec<Point3<f64>>>,
    /// Indices of the mesh triangles it merges.
    pub triangles: Vec<usize>,
    /// Largest distance of its vertices from its plane (m).
    pub flatness: f64,
}

/// How facets grow (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacetParams {
    /// A neighbour whose normal is within this of the facet's joins it (rad).
    pub angle_tolerance: f64,
    /// The scan rule: a neighbour whose normal is within `noise_angle` (rad) of the facet's
    /// and whose corners lie within `plane_tolerance` (m) of its plane joins it too. Off when
    /// `plane_tolerance` is 0.
    pub noise_angle: f64,
    /// The scan rule's distance from the plane (m); 0 turns the rule off.
    pub plane_tolerance: f64,
    /// Facets smaller than this (m^2) are left out; their boundaries are not traced.
    pub min_area: f64,
}

/// The widest normal deviation the scan rule accepts (rad): a scan's triangles on a flat side
/// scatter by up to about 15 degrees (the YCB cracker box: 95% of its area within 15 degrees).
pub const SCAN_NOISE_ANGLE: f64 = 25.0 * std::f64::consts::PI / 180.0;
/// A mesh is a scan when at least this share of its area is in rough triangles
/// ([`rough_share`]).
pub const SCAN_ROUGH_SHARE: f64 = 0.4;
/// On a scan, the scan rule's plane tolerance as a share of the mesh's diagonal: a printed
/// cardboard box's sides bow by a few millimetres.
pub const SCAN_PLANE_SHARE: f64 = 0.015;

/// Folds flatter than this (rad) are neither concave nor convex.
const FOLD_EPSILON: f64 = 1e-3;

impl FacetParams {
    /// Coplanar triangles only, within `angle_tolerance` (rad).
    pub fn exact(angle_tolerance: f64, min_area: f64) -> FacetParams {
        FacetParams {
            angle_tolerance,
            noise_angle: angle_tolerance,
            plane_tolerance: 0.0,
            min_area,
        }
    }

    /// The exact rule, and on a scan ([`rough_share`] at least [`SCAN_ROUGH_SHARE`]) the scan
    /// rule too, with a plane tolerance of [`SCAN_PLANE_SHARE`] of the mesh's diagonal.
    pub fn for_mesh(mesh: &Mesh, angle_tolerance: f64, min_area: f64) -> FacetParams {
        let mut p = FacetParams::exact(angle_tolerance, min_area);
        if rough_share(mesh) >= SCAN_ROUGH_SHARE {
            let (lo, hi) = mesh.bounds();
            p.noise_angle = SCAN_NOISE_ANGLE.max(angle_tolerance);
            p.plane_tolerance = SCAN_PLANE_SHARE * (hi - lo).norm();
        }
        p
    }
}

/// The share of the mesh's area in rough triangles: those with both a concave and a convex
/// fold among their edges, each gentler than [`SCAN_NOISE_ANGLE`]. A scan's flat side folds up
/// and down at random, so most of its triangles are rough; a tessellation of a smooth surface
/// folds one way over a whole region (a cylinder's strips convex, a mug's inside concave), so
/// almost none are.
pub fn rough_share(mesh: &Mesh) -> f64 {
    let tris = mesh.triangles();
    let verts = mesh.vertices();
    let cos_noise = SCAN_NOISE_ANGLE.cos();
    let sin_eps = FOLD_EPSILON.sin();
    let mut rough = 0.0;
    let mut total = 0.0;
    for (t, tri) in tris.iter().enumerate() {
        let Some((n, area)) = mesh.normal_and_area(t) else {
            continue;
        };
        total += area;
        let (mut concave, mut convex) = (false, false);
        for k in 0..3 {
            let nb = mesh.adjacency()[t][k];
            if nb == NO_NEIGHBOUR {
                continue;
            }
            let Some((m, _)) = mesh.normal_and_area(nb as usize) else {
                continue;
            };
            if n.dot(&m) < cos_noise {
                continue;
            }
            let (Some(a), Some(b)) = (
                verts.get(tri[k] as usize),
                verts.get(tri[(k + 1) % 3] as usize),
            ) else {
                continue;
            };
            // Turning from n to m about the edge a->b (counter-clockwise about n): positive
            // when the surface bends away from n (convex).
            let Some(e) = (b - a).try_normalize(0.0) else {
                continue;
            };
            let turn = n.cross(&m).dot(&e);
            if turn > sin_eps {
                convex = true;
            } else if turn < -sin_eps {
                concave = true;
            }
        }
        if concave && convex {
            rough += area;
        }
    }
    if total > 0.0 { rough / total } else { 0.0 }
}

/// The planar facets of a mesh, largest first (ties by lowest triangle index): coplanar
/// triangles only (the exact rule).
pub fn facets(mesh: &Mesh, angle_tolerance: f64) -> Vec<Facet> {
    facets_with(mesh, &FacetParams::exact(angle_tolerance, 0.0))
}

/// The planar facets of at least `min_area` (m^2), largest first: the same facets as
/// [`facets`] with the smaller ones left out. Their boundaries, the costly part, are traced
/// only for the facets kept, so on a finely curved mesh (thousands of one-triangle facets) this
/// is many times faster.
pub fn facets_min_area(mesh: &Mesh, angle_tolerance: f64, min_area: f64) -> Vec<Facet> {
    facets_with(mesh, &FacetParams::exact(angle_tolerance, min_area))
}

/// The facets grown by `params`, largest first (ties by lowest triangle index).
pub fn facets_with(mesh: &Mesh, params: &FacetParams) -> Vec<Facet> {
    let min_area = params.min_area;
    let tris = mesh.triangles();
    let n = tris.len();
    let info: Vec<(Vector3<f64>, f64)> = (0..n)
        .map(|t| mesh.normal_and_area(t).unwrap_or((Vector3::zeros(), 0.0)))
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| info[b].1.total_cmp(&info[a].1).then(a.cmp(&b)));
    let cos_tol = params.angle_tolerance.max(0.0).cos();
    let scan = params.plane_tolerance > 0.0;
    let cos_noise = params
        .noise_angle
        .max(params.angle_tolerance)
        .max(0.0)
        .cos();
    let plane_tol = params.plane_tolerance;
    let verts = mesh.vertices();
    let centre = |t: usize| {
        mesh.corners(t)
            .map(|[p, q, r]| (p.coords + q.coords + r.coords) / 3.0)
            .unwrap_or_else(Vector3::zeros)
    };
    let mut facet_of = vec![usize::MAX; n];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for &seed in &order {
        if facet_of[seed] != usize::MAX {
            continue;
        }
        let id = groups.len();
        let mut members = vec![seed];
        facet_of[seed] = id;
        let mut sum = info[seed].0 * info[seed].1;
        let mut area = info[seed].1;
        let mut moment = centre(seed) * info[seed].1;
        queue.clear();
        queue.push_back(seed);
        while let Some(t) = queue.pop_front() {
            for &nb in &mesh.adjacency()[t] {
                if nb == NO_NEIGHBOUR {
                    continue;
                }
                let nb = nb as usize;
                if facet_of[nb] != usize::MAX {
                    continue;
                }
                let mean = sum.try_normalize(0.0).unwrap_or(info[seed].0);
                let c = info[nb].0.dot(&mean);
                let joins = c >= cos_tol
                    || (scan && c >= cos_noise && area > 0.0 && {
                        let origin = moment / area;
                        tris[nb].iter().all(|&v| {
                            verts
                                .get(v as usize)
                                .is_some_and(|p| (p.coords - origin).dot(&mean).abs() <= plane_tol)
                        })
                    });
                if joins {
                    facet_of[nb] = id;
                    sum += info[nb].0 * info[nb].1;
                    area += info[nb].1;
                    moment += centre(nb) * info[nb].1;
                    members.push(nb);
                    queue.push_back(nb);
                }
            }
        }
        groups.push(members);
    }
    let mut out: Vec<Facet> = groups
        .into_iter()
        .enumerate()
        .filter(|(_, members)| {
            min_area <= 0.0
                || members
                    .iter()
                    .map(|&t| info.get(t).map_or(0.0, |i| i.1))
                    .sum::<f64>()
                    >= min_area
        })
        .map(|(id, members)| build_facet(mesh, &info, &facet_of, id, members))
        .collect();
    out.sort_by(|a, b| {
        b.area
            .total_cmp(&a.area)
            .then(a.triangles.first().cmp(&b.triangles.first()))
    });
    out
}

fn build_facet(
    mesh: &Mesh,
    info: &[(Vector3<f64>, f64)],
    facet_of: &[usize],
    id: usize,
    mut members: Vec<usize>,
) -> Facet {
    members.sort_unstable();
    let verts = mesh.vertices();
    let mut area = 0.0;
    let mut wn = Vector3::zeros();
    let mut wc = Vector3::zeros();
    for &t in &members {
        let (nrm, a) = info[t];
        area += a;
        wn += nrm * a;
        if let Some([p, q, r]) = mesh.corners(t) {
            wc += (p.coords + q.coords + r.coords) / 3.0 * a;
        }
    }
    let normal = wn
        .try_normalize(0.0)
        .unwrap_or_else(|| info.get(members[0]).map(|i| i.0).unwrap_or(Vector3::z()));
    let centroid = if area > 0.0 {
        Point3::from(wc / area)
    } else {
        mesh.corners(members[0])
            .map(|c| c[0])
            .unwrap_or_else(Point3::origin)
    };
    // Directed boundary edges: those whose neighbour is missing or in another facet.
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut flatness: f64 = 0.0;
    for &t in &members {
        let tri = mesh.triangles()[t];
        for k in 0..3 {
            let nb = mesh.adjacency()[t][k];
            if nb == NO_NEIGHBOUR || facet_of.get(nb as usize) != Some(&id) {
                edges.push((tri[k], tri[(k + 1) % 3]));
            }
            if let Some(p) = verts.get(tri[k] as usize) {
                flatness = flatness.max((p - centroid).dot(&normal).abs());
            }
        }
    }
    let loops = chain_loops(edges, verts, &normal);
    Facet {
        normal,
        area,
        centroid,
        loops,
        triangles: members,
        flatness,
    }
}

/// Chains directed edges into closed loops, outer loop first.
fn chain_loops(
    mut edges: Vec<(u32, u32)>,
    verts: &[Point3<f64>],
    normal: &Vector3<f64>,
) -> Vec<Vec<Point3<f64>>> {
    edges.sort_unstable();
    let mut used = vec![false; edges.len()];
    let mut loops: Vec<Vec<u32>> = Vec::new();
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let origin = edges[start].0;
        let mut lp = vec![origin];
        let mut cur = edges[start].1;
        let mut guard = 0;
        while cur != origin && guard <= edges.len() {
            guard += 1;
            lp.push(cur);
            // First unused edge leaving `cur` (edges are sorted by start vertex).
            let from = edges.partition_point(|e| e.0 < cur);
            let next = (from..edges.len())
                .take_while(|&i| edges[i].0 == cur)
                .find(|&i| !used[i]);
            match next {
                Some(i) => {
                    used[i] = true;
                    cur = edges[i].1;
                }
                None => break,
            }
        }
        if lp.len() >= 3 {
            loops.push(lp);
        }
    }
    let (e1, e2) = orthonormal_basis(normal);
    let mut pts: Vec<(f64, Vec<Point3<f64>>)> = loops
        .into_iter()
        .map(|lp| {
            let p: Vec<Point3<f64>> = lp
                .iter()
                .filter_map(|&i| verts.get(i as usize).copied())
                .collect();
            let p = drop_collinear(p);
            let area = signed_area(&p, &e1, &e2);
            (area, p)
        })
        .filter(|(_, p)| p.len() >= 3)
        .collect();
    pts.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    pts.into_iter().map(|(_, p)| p).collect()
}

fn drop_collinear(p: Vec<Point3<f64>>) -> Vec<Point3<f64>> {
    let n = p.len();
    if n < 4 {
        return p;
    }
    let mut keep = Vec::with_capacity(n);
    for i in 0..n {
        let prev = p[(i + n - 1) % n];
        let next = p[(i + 1) % n];
        let a = p[i] - prev;
        let b = next - p[i];
        let denom = a.norm() * b.norm();
        if denom <= 0.0 {
            continue;
        }
        let sine = a.cross(&b).norm() / denom;
        if sine > COLLINEAR_SINE || a.dot(&b) < 0.0 {
            keep.push(p[i]);
        }
    }
    keep
}

/// Signed area of a 3-D loop projected on the plane spanned by (e1, e2).
pub(crate) fn signed_area(p: &[Point3<f64>], e1: &Vector3<f64>, e2: &Vector3<f64>) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for i in 0..n {
        let a = p[i];
        let b = p[(i + 1) % n];
        s += a.coords.dot(e1) * b.coords.dot(e2) - b.coords.dot(e1) * a.coords.dot(e2);
    }
    0.5 * s
}
