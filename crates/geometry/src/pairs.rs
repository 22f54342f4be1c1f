//! Face pairs (step 1.1 of Bhola Thapa, "Automatic Grasping Techniques Used in Robot or
//! Automatic Machine to Grasp Intricate Solid Object"): nearly parallel, opposite facets whose
//! separation fits the hand's opening and whose outlines overlap, and the grip point on a pair
//! closest to the centre of mass (step 1.3).
//!
//! For facets a and b (a before b in the facet list) the angle psi between n_a and -n_b must not
//! exceed `max_angle` (for a stable two-finger grip, 2 atan mu: the caller passes it). The closing
//! direction v_o = normalize(n_b - n_a) points from face a into the object towards face b. Both
//! facets are projected along v_o onto the mid-plane and intersected (geo's boolean operations);
//! the width is the distance between the two face planes along v_o through the overlap's
//! centroid, and must lie in [min_width, max_width].

use geo::{
    Area, BooleanOps, Buffer, Centroid, ClosestPoint, Contains, Coord, Distance, Euclidean,
    LineString, Simplify,
};
use geo::{MultiPolygon, Point, Polygon};
use nalgebra::{Point3, Vector3};

use std::sync::Arc;

use super::cache::QueryKey;
use super::convert::orthonormal_basis;
use super::error::GeometryError;
use super::facets::{Facet, facets_with};
use super::gripper::GripPose;
use super::model::ObjectModel;
use super::primitive::Primitive;

/// Face pairs for a gripper are searched among at most this many facets, the largest: the
/// search compares every two, so this bounds its cost on any mesh.
pub const MAX_PAIR_FACETS: usize = 160;

/// The smallest facet that can carry a pad of `pad` = [width, length] (m): a tenth of the
/// pad's area, but no more than a hundredth of the object's surface (so small parts keep their
/// faces). Smaller facets are the tessellation of a curved surface, left to
/// [`super::antipodal_pairs`].
pub fn min_pad_facet_area(pad: [f64; 2], surface_area: f64) -> f64 {
    (0.1 * pad[0] * pad[1]).min(0.01 * surface_area).max(0.0)
}

/// True when a facet is a real plane of the primitive, not a strip of its tessellation: a
/// cylinder or cone keeps its flat caps, a sphere or capsule has none.
fn is_true_face(p: &Primitive, axis: &Vector3<f64>, f: &Facet) -> bool {
    match p {
        Primitive::Box { .. } => true,
        Primitive::Cylinder { .. } | Primitive::Cone { .. } => {
            f.normal.dot(axis).abs() > 1.0 - 1e-9
        }
        Primitive::Sphere { .. } | Primitive::Capsule { .. } => false,
    }
}

/// The facets a pad of `pad` can rest on (at least [`min_pad_facet_area`], the
/// [`MAX_PAIR_FACETS`] largest, a primitive's true planes only) and the face pairs among them:
/// the search the planner and the `face_pairs` builtin share, bounded on any mesh. The model
/// keeps the answer: asked again with the same parameters, it is returned without searching.
pub fn gripper_face_pairs(
    model: &ObjectModel,
    angle_tolerance: f64,
    pad: [f64; 2],
    params: &FacePairParams,
) -> Result<(Vec<Facet>, FacePairSearch), GeometryError> {
    // The builtin and the planner ask this of the same model: the second asks for free.
    let key = QueryKey::of(&[
        angle_tolerance,
        pad[0],
        pad[1],
        params.max_angle,
        params.min_width,
        params.max_width,
        params.min_overlap_area,
        params.min_facet_area,
    ]);
    if let Some(kept) = model.queries().get::<GripperPairs>(&key) {
        return Ok(kept.0.clone());
    }
    let answer = Arc::new(GripperPairs(search_gripper_pairs(
        model,
        angle_tolerance,
        pad,
        params,
    )?));
    model.queries().keep(key, answer.clone());
    Ok(Arc::unwrap_or_clone(answer).0)
}

/// The kept answer of [`gripper_face_pairs`]: the facets and the face-pair search among them.
#[derive(Clone)]
struct GripperPairs((Vec<Facet>, FacePairSearch));

impl ObjectModel {
    /// Facets (`facet_tolerance` rad) and the face pairs among them; the pairs index the facets.
    pub fn face_pairs(
        &self,
        facet_tolerance: f64,
        params: &FacePairParams,
    ) -> Result<(Vec<Facet>, Vec<FacePair>), GeometryError> {
        let f = self.facets(facet_tolerance);
        let p = face_pairs(&f, params)?;
        Ok((f, p))
    }
}

fn search_gripper_pairs(
    model: &ObjectModel,
    angle_tolerance: f64,
    pad: [f64; 2],
    params: &FacePairParams,
) -> Result<(Vec<Facet>, FacePairSearch), GeometryError> {
    let min_area = min_pad_facet_area(pad, model.mesh().area()).max(params.min_facet_area);
    let mut facets = facets_with(model.mesh(), &model.facet_params(angle_tolerance, min_area));
    if let Some(p) = model.primitive() {
        let axis = model.primitive_axis();
        facets.retain(|f| is_true_face(&p, &axis, f));
    }
    facets.truncate(MAX_PAIR_FACETS);
    let search = face_pair_search(&facets, params)?;
    Ok((facets, search))
}

/// What a face pair must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacePairParams {
    /// Largest angle psi between n_a and -n_b (rad).
    pub max_angle: f64,
    /// Width range along the closing direction (m).
    pub min_width: f64,
    /// Largest width (m).
    pub max_width: f64,
    /// Smallest overlap area kept (m^2).
    pub min_overlap_area: f64,
    /// Facets smaller than this are ignored (m^2).
    pub min_facet_area: f64,
}

impl FacePairParams {
    /// Pairs for a gripper opening up to `max_width` with friction `mu` (psi < 2 atan mu).
    pub fn for_gripper(max_width: f64, mu: f64) -> FacePairParams {
        FacePairParams {
            max_angle: 2.0 * mu.max(0.0).atan(),
            min_width: 0.0,
            max_width,
            min_overlap_area: 0.0,
            min_facet_area: 0.0,
        }
    }

    fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name: &'static str, value: f64, expected: &'static str| {
            Err(GeometryError::InvalidParameter {
                name,
                value,
                expected,
            })
        };
        if !(self.max_angle.is_finite() && (0.0..=std::f64::consts::PI).contains(&self.max_angle)) {
            return bad("max_angle", self.max_angle, "an angle in [0, pi] rad");
        }
        if !(self.min_width.is_finite() && self.min_width >= 0.0) {
            return bad("min_width", self.min_width, "a length >= 0");
        }
        if self.max_width.is_nan() || self.max_width < self.min_width {
            return bad("max_width", self.max_width, "a length >= min_width");
        }
        if self.min_overlap_area.is_nan() || self.min_facet_area.is_nan() {
            return bad("min_overlap_area", f64::NAN, "an area");
        }
        Ok(())
    }
}

/// A pair of opposite facets a jaw can close on.
#[derive(Debug, Clone, PartialEq)]
pub struct FacePair {
    /// Index of facet a in the facet list the pair was found in.
    pub facet_a: usize,
    /// Index of facet b.
    pub facet_b: usize,
    /// Closing direction v_o (unit), from face a towards face b.
    pub closing: Vector3<f64>,
    /// Separation of the face planes along v_o through the overlap centroid (m).
    pub width: f64,
    /// Angle between n_a and -n_b (rad).
    pub psi: f64,
    /// Overlap of the two facets on the mid-plane: outer rings, each a closed list of 3-D points.
    pub overlap: Vec<Vec<Point3<f64>>>,
    /// Area of the two outlines' overlap on the mid-plane (m^2).
    pub overlap_area: f64,
    /// Centroid of the overlap, on the mid-plane.
    pub overlap_centroid: Point3<f64>,
    /// Where the line along v_o through the overlap centroid meets face a.
    pub contact_a: Point3<f64>,
    /// Where the closing line through the overlap's centroid meets facet b.
    pub contact_b: Point3<f64>,
    frame: MidPlane,
    overlap_2d: MultiPolygon<f64>,
}

/// The mid-plane frame of a pair: origin, in-plane axes, and the normal v_o.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MidPlane {
    origin: Point3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    normal: Vector3<f64>,
}

impl MidPlane {
    fn project(&self, p: &Point3<f64>) -> Coord<f64> {
        let d = p - self.origin;
        Coord {
            x: d.dot(&self.e1),
            y: d.dot(&self.e2),
        }
    }
    fn lift(&self, c: Coord<f64>) -> Point3<f64> {
        self.origin + self.e1 * c.x + self.e2 * c.y
    }
}

/// Why two facets that face each other across the object are not a face pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairRejection {
    /// psi exceeds `max_angle` (for a gripper, 2 atan mu: Thapa's graspability).
    FrictionCone,
    /// Farther apart than `max_width`.
    TooWide,
    /// Closer than `min_width`.
    TooNarrow,
    /// Their outlines, projected along the closing direction, do not overlap (or overlap by less
    /// than `min_overlap_area`).
    NoOverlap,
}

/// One facet pair that was refused, with the numbers that refused it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RejectedPair {
    /// Index of facet a.
    pub facet_a: usize,
    /// Index of facet b.
    pub facet_b: usize,
    /// Why the pair was rejected.
    pub reason: PairRejection,
    /// Angle between n_a and -n_b (rad).
    pub psi: f64,
    /// Separation of the facets along the closing direction (m): the distance between their
    /// centroids for the loose tests, the width through the overlap for the final one.
    pub separation: f64,
}

/// What the search saw: facet pairs that face each other across the object (normals opposed by
/// less than 90 degrees, or within the angle limit when it is 90 degrees or more; face b in front
/// of face a along the closing direction; projected bounds overlapping), and why each that is
/// not a face pair was refused.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PairCensus {
    /// Facets large enough to take part.
    pub facets: usize,
    /// Facet pairs facing each other (the candidates of step 1.1).
    pub facing: usize,
    /// Those kept as face pairs.
    pub kept: usize,
    /// Refusals by reason (reasons with none are left out), in [`PairRejection`] order.
    pub rejected: Vec<(PairRejection, usize)>,
    /// The first refused pair of each reason, in the same order.
    pub examples: Vec<RejectedPair>,
}

impl PairCensus {
    fn reject(&mut self, r: RejectedPair) {
        match self.rejected.iter_mut().find(|(k, _)| *k == r.reason) {
            Some((_, n)) => *n += 1,
            None => {
                self.rejected.push((r.reason, 1));
                self.examples.push(r);
            }
        }
    }

    fn finish(&mut self) {
        self.rejected.sort_by_key(|(k, _)| *k);
        self.examples.sort_by_key(|e| e.reason);
    }
}

/// Face pairs and the census of the search that found them.
#[derive(Debug, Clone, PartialEq)]
pub struct FacePairSearch {
    /// The pairs kept, best first.
    pub pairs: Vec<FacePair>,
    /// How many pairs were tried and why the others were rejected.
    pub census: PairCensus,
}

/// Every face pair among `facets`, largest overlap first (ties by facet indices).
pub fn face_pairs(
    facets: &[Facet],
    params: &FacePairParams,
) -> Result<Vec<FacePair>, GeometryError> {
    Ok(face_pair_search(facets, params)?.pairs)
}

/// [`face_pairs`] with the census of refused facet pairs.
///
/// Cost: every two usable facets are compared (normals, then centroids, then projected bounds);
/// only pairs that pass all three cheap tests and the angle and width tests reach the polygon
/// overlap. Callers with finely tessellated curved meshes should pass only facets large enough
/// to carry a pad (see [`super::facets::facets_with`]) and leave curved surfaces to
/// [`super::antipodal_pairs`].
pub fn face_pair_search(
    facets: &[Facet],
    params: &FacePairParams,
) -> Result<FacePairSearch, GeometryError> {
    params.validate()?;
    let usable: Vec<usize> = (0..facets.len())
        .filter(|&i| facets[i].area >= params.min_facet_area && !facets[i].loops.is_empty())
        .collect();
    // Outlines are simplified once per facet, before any pair is built from them.
    let facets: Vec<Facet> = facets.iter().map(simplified).collect();
    let facets = facets.as_slice();
    // The mid-plane bounds of each facet depend on the pair's closing direction, so only the
    // direction-free tests are precomputed.
    let radius: Vec<f64> = facets.iter().map(facet_radius).collect();
    let mut census = PairCensus {
        facets: usable.len(),
        ..PairCensus::default()
    };
    // Facets count as facing each other below psi = 90 degrees (beyond the friction limit, so
    // that the census can say what the limit refused), or up to the limit when it is 90 degrees
    // or wider: at mu = 1 perpendicular faces hold at the limit's boundary.
    let wide = params.max_angle >= std::f64::consts::FRAC_PI_2 - 1e-9;
    let facing = |cos_psi: f64| {
        if wide {
            cos_psi >= params.max_angle.cos() - 1e-9
        } else {
            cos_psi > 1e-9
        }
    };
    let mut out = Vec::new();
    for (ia, &a) in usable.iter().enumerate() {
        let fa = &facets[a];
        for &b in &usable[ia + 1..] {
            let fb = &facets[b];
            if !facing(-fa.normal.dot(&fb.normal)) {
                continue;
            }
            let r = radius[a].max(radius[b]);
            match pair(a, fa, b, fb, r, params) {
                Tested::NotFacing => {}
                Tested::Rejected(rej) => {
                    census.facing += 1;
                    census.reject(rej);
                }
                Tested::Kept(p) => {
                    census.facing += 1;
                    census.kept += 1;
                    out.push(*p);
                }
            }
        }
    }
    census.finish();
    out.sort_by(|x, y| {
        y.overlap_area
            .total_cmp(&x.overlap_area)
            .then((x.facet_a, x.facet_b).cmp(&(y.facet_a, y.facet_b)))
    });
    Ok(FacePairSearch { pairs: out, census })
}

enum Tested {
    NotFacing,
    Rejected(RejectedPair),
    Kept(Box<FacePair>),
}

fn pair(
    a: usize,
    fa: &Facet,
    b: usize,
    fb: &Facet,
    radius: f64,
    params: &FacePairParams,
) -> Tested {
    let Some(closing) = (fb.normal - fa.normal).try_normalize(1e-12) else {
        return Tested::NotFacing;
    };
    let psi = (-fa.normal.dot(&fb.normal)).clamp(-1.0, 1.0).acos();
    // Face b must lie across the object from face a.
    let sep = (fb.centroid - fa.centroid).dot(&closing);
    if sep <= 0.0 {
        return Tested::NotFacing;
    }
    let (e1, e2) = orthonormal_basis(&closing);
    let frame = MidPlane {
        origin: nalgebra::center(&fa.centroid, &fb.centroid),
        e1,
        e2,
        normal: closing,
    };
    // Outlines whose projected bounds are disjoint do not face each other at all.
    let (Some(ra), Some(rb)) = (bounds_2d(fa, &frame), bounds_2d(fb, &frame)) else {
        return Tested::NotFacing;
    };
    if ra[1].x <= rb[0].x || rb[1].x <= ra[0].x || ra[1].y <= rb[0].y || rb[1].y <= ra[0].y {
        return Tested::NotFacing;
    }
    let reject = |reason, separation| {
        Tested::Rejected(RejectedPair {
            facet_a: a,
            facet_b: b,
            reason,
            psi,
            separation,
        })
    };
    if psi > params.max_angle + 1e-12 {
        return reject(PairRejection::FrictionCone, sep);
    }
    // Loose width tests: over the facets the separation varies by at most this much.
    let slack = radius * (psi / 2.0).tan() * 2.0;
    if sep - slack > params.max_width {
        return reject(PairRejection::TooWide, sep);
    }
    if sep + slack < params.min_width {
        return reject(PairRejection::TooNarrow, sep);
    }
    // Boolean operations are the expensive step, reached only by pairs that pass every test
    // above.
    let pa = polygon(fa, &frame);
    let pb = polygon(fb, &frame);
    let overlap = pa.intersection(&pb);
    let area = overlap.unsigned_area();
    if area.is_nan() || area <= 0.0 || area < params.min_overlap_area {
        return reject(PairRejection::NoOverlap, sep);
    }
    let Some(c2) = overlap.centroid() else {
        return reject(PairRejection::NoOverlap, sep);
    };
    let q = frame.lift(c2.0);
    let (Some(ta), Some(tb)) = (plane_hit(&q, &closing, fa), plane_hit(&q, &closing, fb)) else {
        return reject(PairRejection::NoOverlap, sep);
    };
    let width = tb - ta;
    if width.is_nan() || width > params.max_width {
        return reject(PairRejection::TooWide, width);
    }
    if width < params.min_width {
        return reject(PairRejection::TooNarrow, width);
    }
    let mid = 0.5 * (ta + tb);
    let frame = MidPlane {
        origin: frame.origin + closing * mid,
        ..frame
    };
    let rings = overlap
        .0
        .iter()
        .map(|poly| {
            poly.exterior()
                .0
                .iter()
                .map(|c| frame.lift(*c))
                .collect::<Vec<_>>()
        })
        .collect();
    Tested::Kept(Box::new(FacePair {
        facet_a: a,
        facet_b: b,
        closing,
        width,
        psi,
        overlap: rings,
        overlap_area: area,
        overlap_centroid: frame.lift(c2.0),
        contact_a: q + closing * ta,
        contact_b: q + closing * tb,
        frame,
        overlap_2d: overlap,
    }))
}

fn facet_radius(f: &Facet) -> f64 {
    f.loops
        .first()
        .map(|l| {
            l.iter()
                .map(|p| (p - f.centroid).norm())
                .fold(0.0, f64::max)
        })
        .unwrap_or(0.0)
}

/// Parameter t where q + t v meets the facet's plane.
fn plane_hit(q: &Point3<f64>, v: &Vector3<f64>, f: &Facet) -> Option<f64> {
    let denom = f.normal.dot(v);
    if denom.abs() < 1e-12 {
        return None;
    }
    Some((f.centroid - q).dot(&f.normal) / denom)
}

/// Bounds (min, max) of a facet's outer loop on the mid-plane.
fn bounds_2d(f: &Facet, frame: &MidPlane) -> Option<[Coord<f64>; 2]> {
    let outer = f.loops.first()?;
    let mut lo = Coord {
        x: f64::INFINITY,
        y: f64::INFINITY,
    };
    let mut hi = Coord {
        x: f64::NEG_INFINITY,
        y: f64::NEG_INFINITY,
    };
    for p in outer {
        let c = frame.project(p);
        lo.x = lo.x.min(c.x);
        lo.y = lo.y.min(c.y);
        hi.x = hi.x.max(c.x);
        hi.y = hi.y.max(c.y);
    }
    (lo.x <= hi.x).then_some([lo, hi])
}

/// Outline points closer than this to the line through their neighbours are dropped before the
/// polygon operations (m): a scanned face's ragged boundary has hundreds of such points, and the
/// boolean operations and the inset cost in proportion to them.
pub const OUTLINE_TOLERANCE: f64 = 2.5e-4;

fn polygon(f: &Facet, frame: &MidPlane) -> Polygon<f64> {
    let ring = |l: &Vec<Point3<f64>>| LineString::new(l.iter().map(|p| frame.project(p)).collect());
    let mut it = f.loops.iter();
    let outer = it
        .next()
        .map(ring)
        .unwrap_or_else(|| LineString::new(vec![]));
    Polygon::new(outer, it.map(ring).collect())
}

/// The facet with its outline simplified ([`OUTLINE_TOLERANCE`], Ramer-Douglas-Peucker in the
/// facet's plane); loops of a few points are kept as they are.
fn simplified(f: &Facet) -> Facet {
    if f.loops.iter().all(|l| l.len() <= 8) {
        return f.clone();
    }
    let (e1, e2) = orthonormal_basis(&f.normal);
    let loops = f
        .loops
        .iter()
        .map(|l| {
            if l.len() <= 8 {
                return l.clone();
            }
            let mut ring: Vec<Coord<f64>> = l
                .iter()
                .map(|p| {
                    let d = p - f.centroid;
                    Coord {
                        x: d.dot(&e1),
                        y: d.dot(&e2),
                    }
                })
                .collect();
            if let Some(first) = ring.first().copied() {
                ring.push(first);
            }
            let mut out: Vec<Point3<f64>> = LineString::new(ring)
                .simplify(OUTLINE_TOLERANCE)
                .0
                .iter()
                .map(|c| f.centroid + e1 * c.x + e2 * c.y)
                .collect();
            out.pop();
            if out.len() >= 3 { out } else { l.clone() }
        })
        .collect();
    Facet { loops, ..f.clone() }
}

/// The grip point chosen on a face pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripPoint {
    /// On the pair's mid-plane.
    pub point: Point3<f64>,
    /// Distance from the centre of mass's projection on the mid-plane (m).
    pub offset_from_com: f64,
    /// Whether the point keeps `margin` from the overlap's boundary. When no point can, this is
    /// false and the point is the closest one of the overlap itself.
    pub margin_met: bool,
}

impl FacePair {
    /// The point g of the overlap closest to the centre of mass, at least `margin` inside the
    /// overlap's boundary (pad half-size, say) when the overlap allows it.
    pub fn grip_point(&self, com: &Point3<f64>, margin: f64) -> Option<GripPoint> {
        let c = Point::from(self.frame.project(com));
        let margin = if margin.is_finite() {
            margin.max(0.0)
        } else {
            0.0
        };
        // The common case needs no inset: the centre of mass projects inside the overlap, at
        // least `margin` from its boundary, and is the grip point itself.
        if margin > 0.0 {
            for poly in &self.overlap_2d.0 {
                if !poly.contains(&c) {
                    continue;
                }
                let to_edge = std::iter::once(poly.exterior())
                    .chain(poly.interiors())
                    .map(|ring| Euclidean.distance(&c, ring))
                    .fold(f64::INFINITY, f64::min);
                if to_edge >= margin {
                    return Some(GripPoint {
                        point: self.frame.lift(c.0),
                        offset_from_com: 0.0,
                        margin_met: true,
                    });
                }
            }
        }
        let inset = if margin > 0.0 {
            self.overlap_2d.buffer(-margin)
        } else {
            self.overlap_2d.clone()
        };
        let (region, met) = if inset.unsigned_area() > 0.0 {
            (inset, true)
        } else {
            (self.overlap_2d.clone(), false)
        };
        let g = if region.contains(&c) {
            c
        } else {
            match region.closest_point(&c) {
                geo::Closest::Intersection(p) | geo::Closest::SinglePoint(p) => p,
                geo::Closest::Indeterminate => region.centroid()?,
            }
        };
        Some(GripPoint {
            point: self.frame.lift(g.0),
            offset_from_com: ((g.x() - c.x()).powi(2) + (g.y() - c.y()).powi(2)).sqrt(),
            margin_met: met,
        })
    }

    /// The grip pose at `point` (a grip point on this pair) approached along `approach`, opened
    /// to the pair's width.
    pub fn grip_pose(&self, point: Point3<f64>, approach: Vector3<f64>) -> GripPose {
        GripPose {
            point,
            approach,
            closing: self.closing,
            opening: self.width,
        }
    }

    /// Unit normal of the mid-plane (equal to `closing`).
    pub fn mid_plane_normal(&self) -> Vector3<f64> {
        self.frame.normal
    }

    /// Where the line through `point` along the closing direction meets the planes of `fa` and
    /// `fb` (this pair's facets a and b): the two contacts of a grip at `point`.
    pub fn contacts_at(
        &self,
        point: &Point3<f64>,
        fa: &Facet,
        fb: &Facet,
    ) -> Option<(Point3<f64>, Point3<f64>)> {
        let ta = plane_hit(point, &self.closing, fa)?;
        let tb = plane_hit(point, &self.closing, fb)?;
        Some((point + self.closing * ta, point + self.closing * tb))
    }

    /// The part of the overlap covered by a rectangular pad centred at `point` (projected on the
    /// mid-plane), its length along `approach` (projected on the mid-plane) and its width across:
    /// the contact patch of a pad resting on both faces. The overlap is clipped by the rectangle
    /// (Sutherland-Hodgman, exact for a convex clip window), holes subtracted.
    pub fn pad_contact(
        &self,
        point: &Point3<f64>,
        approach: &Vector3<f64>,
        pad_width: f64,
        pad_length: f64,
    ) -> PadContact {
        let empty = PadContact {
            area: 0.0,
            extent_along: 0.0,
            extent_across: 0.0,
        };
        let n = self.frame.normal;
        let Some(along) = (approach - n * n.dot(approach)).try_normalize(1e-9) else {
            return empty;
        };
        let across = n.cross(&along);
        let c = self.frame.project(point);
        let dir = |v: &Vector3<f64>| (v.dot(&self.frame.e1), v.dot(&self.frame.e2));
        let (z, y) = (dir(&along), dir(&across));
        let (hl, hw) = (0.5 * pad_length.max(0.0), 0.5 * pad_width.max(0.0));
        // Pad coordinates (u across, v along) of a mid-plane point.
        let local = |p: &Coord<f64>| {
            let (dx, dy) = (p.x - c.x, p.y - c.y);
            (dx * y.0 + dy * y.1, dx * z.0 + dy * z.1)
        };
        let mut area = 0.0;
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for poly in &self.overlap_2d.0 {
            let outer: Vec<(f64, f64)> = poly.exterior().0.iter().map(local).collect();
            let clipped = clip_to_rect(&outer, hw, hl);
            area += ring_area(&clipped).abs();
            for &(u, v) in &clipped {
                lo = (lo.0.min(u), lo.1.min(v));
                hi = (hi.0.max(u), hi.1.max(v));
            }
            for hole in poly.interiors() {
                let h: Vec<(f64, f64)> = hole.0.iter().map(local).collect();
                area -= ring_area(&clip_to_rect(&h, hw, hl)).abs();
            }
        }
        if area.is_nan() || area <= 0.0 || lo.0 > hi.0 {
            return empty;
        }
        PadContact {
            area,
            extent_along: hi.1 - lo.1,
            extent_across: hi.0 - lo.0,
        }
    }
}

/// The patch where a rectangular pad meets a face pair's overlap.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PadContact {
    /// Covered area (m^2).
    pub area: f64,
    /// Extent of the patch along the approach direction (m).
    pub extent_along: f64,
    /// Extent across it, along the pad's width (m).
    pub extent_across: f64,
}

/// Clips a ring (open or closed) to the rectangle |u| <= hw, |v| <= hl (Sutherland-Hodgman):
/// a pad's window on a face's outline, here and in the planner's patch at a depth.
pub fn clip_to_rect(ring: &[(f64, f64)], hw: f64, hl: f64) -> Vec<(f64, f64)> {
    // Each edge of the window as (axis, sign, bound): keep points with sign * coord <= bound.
    let edges = [(0, 1.0, hw), (0, -1.0, hw), (1, 1.0, hl), (1, -1.0, hl)];
    let mut pts: Vec<(f64, f64)> = ring.to_vec();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    for (axis, sign, bound) in edges {
        if pts.is_empty() {
            break;
        }
        let coord = |p: &(f64, f64)| sign * if axis == 0 { p.0 } else { p.1 };
        let mut out = Vec::with_capacity(pts.len() + 4);
        for i in 0..pts.len() {
            let cur = pts[i];
            let prev = pts[(i + pts.len() - 1) % pts.len()];
            let (cin, pin) = (coord(&cur) <= bound, coord(&prev) <= bound);
            if cin != pin {
                let (dc, dp) = (coord(&cur) - bound, coord(&prev) - bound);
                let t = dp / (dp - dc);
                out.push((prev.0 + t * (cur.0 - prev.0), prev.1 + t * (cur.1 - prev.1)));
            }
            if cin {
                out.push(cur);
            }
        }
        pts = out;
    }
    pts
}

/// Signed shoelace area of a ring (open or closed).
fn ring_area(ring: &[(f64, f64)]) -> f64 {
    let n = ring.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        s += a.0 * b.1 - b.0 * a.1;
    }
    0.5 * s
}

#[cfg(test)]
mod kept_answers {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    use crate::{FacePairParams, MassSpec, ObjectModel, Primitive, gripper_face_pairs};

    fn model() -> ObjectModel {
        let p = Primitive::Box {
            size: [0.06, 0.08, 0.15],
        };
        ObjectModel::from_primitive(p, MassSpec::Mass(0.4)).unwrap()
    }

    #[test]
    fn a_kept_answer_is_the_computed_one() {
        let m = model();
        let params = FacePairParams::for_gripper(0.085, 0.8);
        let first = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        assert_eq!(m.kept_answers(), 1);
        assert!(!first.1.pairs.is_empty());
        let again = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        assert_eq!(m.kept_answers(), 1);
        assert_eq!(again, first);
        // A clone keeps nothing and computes the same.
        let fresh = m.clone();
        assert_eq!(fresh.kept_answers(), 0);
        assert_eq!(
            gripper_face_pairs(&fresh, 0.01, [0.02, 0.02], &params).unwrap(),
            first
        );
    }

    #[test]
    fn other_parameters_are_other_answers() {
        let m = model();
        let wide = FacePairParams::for_gripper(0.085, 0.8);
        let narrow = FacePairParams::for_gripper(0.07, 0.8);
        let a = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &wide).unwrap();
        let b = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &narrow).unwrap();
        let c = gripper_face_pairs(&m, 0.01, [0.03, 0.02], &narrow).unwrap();
        assert_eq!(m.kept_answers(), 3);
        // The 80 mm pair fits 85 mm but not 70 mm.
        assert!(a.1.pairs.len() > b.1.pairs.len());
        assert_eq!(
            b,
            gripper_face_pairs(&m.clone(), 0.01, [0.02, 0.02], &narrow).unwrap()
        );
        assert_eq!(
            c,
            gripper_face_pairs(&m.clone(), 0.01, [0.03, 0.02], &narrow).unwrap()
        );
    }

    #[test]
    fn a_moved_model_does_not_reuse_the_answer() {
        let m = model();
        let params = FacePairParams::for_gripper(0.085, 0.8);
        let here = gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        let moved = m.transformed(&Isometry3::from_parts(
            Translation3::new(0.1, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
        ));
        let there = gripper_face_pairs(&moved, 0.01, [0.02, 0.02], &params).unwrap();
        assert_ne!(here.0[0].centroid, there.0[0].centroid);
    }

    #[test]
    fn only_the_most_recent_answers_are_kept() {
        let m = model();
        for k in 0..(8 + 3) {
            let params = FacePairParams::for_gripper(0.085 + 0.001 * k as f64, 0.8);
            gripper_face_pairs(&m, 0.01, [0.02, 0.02], &params).unwrap();
        }
        assert_eq!(m.kept_answers(), 8);
    }
}
