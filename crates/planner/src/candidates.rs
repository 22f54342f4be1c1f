//! Step 1 of the gripping-position strategy (Bhola Thapa, "Automatic Grasping Techniques Used in
//! Robot or Automatic Machine to Grasp Intricate Solid Object") for two opposed contacts: pairs of
//! contacts (1.1), a finite set of approach directions for each (1.2) and the grip point closest
//! to the centre of mass (1.3).
//!
//! - Face pairs: planar facets large enough to carry a pad
//!   ([`geometry::gripper_face_pairs`]: at least a tenth of the pad, the 160 largest, a
//!   primitive's true planes only), so that the search stays quadratic in a bounded number;
//!   facing pairs outside the friction limit or the opening are counted as rejections.
//! - Antipodal pairs: area-stratified samples of the exact surface, ray cast through the object,
//!   kept inside both friction cones ([`geometry::antipodal_pairs`]); run unless the part
//!   is a box (a box primitive, or a mesh classed box or thin plate with face pairs).
//!   At most [`MAX_ANTIPODAL`] are kept, those nearest the centre of mass.
//! - Approach directions: [`APPROACH_DIRECTIONS`](super::settings::APPROACH_DIRECTIONS) about
//!   each closing direction, the first as near straight down (-z) as the pair allows.

use nalgebra::{Point3, Vector3};

use geometry::pairs::clip_to_rect;
use geometry::{
    AntipodalPair, AntipodalParams, FacePair, FacePairParams, Facet, ObjectModel, PairCensus,
    Primitive, ShapeClass, antipodal_pairs, antipodal_through, approach_directions,
    gripper_face_pairs, min_pad_facet_area,
};

use super::PlanError;
use super::filters::{Reason, Tally};
use super::realise::Strategy;
use super::result::{RejectionExample, Source};
use super::settings::{ANTIPODAL_SAMPLES, APPROACH_DIRECTIONS, FACET_TOLERANCE};

/// At most this many face pairs (the largest overlaps) become candidates.
pub const MAX_FACE_PAIRS: usize = 24;
/// At most this many antipodal pairs (nearest the centre of mass) become candidates.
pub const MAX_ANTIPODAL: usize = 32;
/// How far a soft pad sinks into a curved surface under the squeeze (m): with the local radius
/// R it makes a contact patch of radius sqrt(2 R delta) (the chord of the indented cap;
/// engineering judgement for rubber-like pads and fingertips).
pub const PAD_INDENTATION: f64 = 0.0005;

/// A pair of opposed contacts.
#[derive(Clone, Debug)]
pub struct PairCandidate {
    /// Where the pair came from: a face pair or the antipodal sampler.
    pub source: Source,
    /// Index into [`PairSet::faces`] for a face pair.
    pub face: Option<usize>,
    /// v_o, unit, from contact a to contact b.
    pub closing: Vector3<f64>,
    /// Distance between the two contacts (m): the jaw's opening at the grip.
    pub width: f64,
    /// Angle between the two contact planes (rad).
    pub psi: f64,
    /// The grip point g (model frame): the centre of the contact patch, where the squeeze acts.
    pub point: Point3<f64>,
    /// The pads' centre, midway between them: the gripper frame's origin (model frame). The pad
    /// may meet the faces anywhere along its length, so this lies on the line through g along the
    /// approach, behind g when the fingertips stop short (of the support, or of a palm that would
    /// meet the object); it equals g until a depth is chosen
    /// ([`super::two_finger`]).
    pub pad_centre: Point3<f64>,
    /// The pad keeps its margin inside the faces' overlap (face pairs; true for antipodal).
    pub margin_met: bool,
    /// Contacts a and b (model frame).
    pub contacts: [Point3<f64>; 2],
    /// The contacts' inward unit normals.
    pub normals: [Vector3<f64>; 2],
    /// For curved contacts, the patch radius a soft pad makes (m).
    pub curved_patch: Option<f64>,
}

/// Every pair candidate and what the search saw.
pub struct PairSet {
    /// The candidates: face pairs first, then antipodal pairs.
    pub pairs: Vec<PairCandidate>,
    /// The face pairs kept (at most [`MAX_FACE_PAIRS`]); [`PairCandidate::face`] indexes them.
    pub faces: Vec<FacePair>,
    /// The object's facets, which the face pairs index.
    pub facets: Vec<Facet>,
    /// What the face-pair search saw: facets, facing pairs, rejections by reason.
    pub census: PairCensus,
    /// Face pairs found, before the cut to [`MAX_FACE_PAIRS`].
    pub face_pair_count: usize,
    /// Antipodal pairs found, before the cut to [`MAX_ANTIPODAL`].
    pub antipodal_count: usize,
    /// The least facet area that can carry a pad (m^2), for the text's explanations.
    pub min_facet_area: f64,
    /// Whether the antipodal sampler ran (it is skipped on a box with face pairs unless asked).
    pub antipodal_run: bool,
}

/// Searches face pairs and antipodal pairs for a two-contact grip with the strategy's reach;
/// `always_antipodal` samples antipodal pairs even on a part classed as a box.
pub fn pairs(
    model: &ObjectModel,
    strategy: &Strategy,
    mu: f64,
    world: &impl Fn(&Point3<f64>) -> [f64; 3],
    tally: &mut Tally,
    always_antipodal: bool,
) -> Result<PairSet, PlanError> {
    let com = model.mass_properties().centre_of_mass;
    let params = FacePairParams {
        max_angle: (2.0 * mu.max(0.0).atan()).min(std::f64::consts::PI),
        min_width: strategy.min_opening,
        max_width: strategy.max_opening,
        min_overlap_area: 0.0,
        min_facet_area: 0.0,
    };
    let (facets, search) = gripper_face_pairs(model, FACET_TOLERANCE, strategy.pad, &params)?;
    let min_area = min_pad_facet_area(strategy.pad, model.mesh().area());
    for (reason, count) in &search.census.rejected {
        let Some(ex) = search.census.examples.iter().find(|e| e.reason == *reason) else {
            continue;
        };
        let r = match reason {
            geometry::PairRejection::FrictionCone => Reason::FrictionCone,
            geometry::PairRejection::TooWide => Reason::TooWide,
            geometry::PairRejection::TooNarrow => Reason::TooNarrow,
            geometry::PairRejection::NoOverlap => Reason::NoOverlap,
        };
        let detail = match reason {
            geometry::PairRejection::FrictionCone => format!(
                "facets {} and {} meet at psi {:.1} deg; 2 atan(mu) = {:.1} deg at mu {}",
                ex.facet_a,
                ex.facet_b,
                ex.psi.to_degrees(),
                params.max_angle.to_degrees(),
                units::format_number(mu, 4)
            ),
            geometry::PairRejection::TooWide => format!(
                "facets {} and {} are {:.1} mm apart; the hand opens {:.1} mm",
                ex.facet_a,
                ex.facet_b,
                ex.separation * 1e3,
                strategy.max_opening * 1e3
            ),
            geometry::PairRejection::TooNarrow => format!(
                "facets {} and {} are {:.1} mm apart; the hand closes to {:.1} mm",
                ex.facet_a,
                ex.facet_b,
                ex.separation * 1e3,
                strategy.min_opening * 1e3
            ),
            geometry::PairRejection::NoOverlap => format!(
                "facets {} and {} do not overlap along the closing direction",
                ex.facet_a, ex.facet_b
            ),
        };
        let centre = facets
            .get(ex.facet_a)
            .zip(facets.get(ex.facet_b))
            .map(|(a, b)| world(&nalgebra::center(&a.centroid, &b.centroid)));
        tally.reject_many(
            r,
            *count,
            RejectionExample {
                candidate: None,
                source: Source::FacePair,
                detail,
                position: centre,
                approach: None,
                closing: None,
                width: Some(ex.separation),
            },
        );
    }
    let face_pair_count = search.pairs.len();
    let faces: Vec<FacePair> = search.pairs.into_iter().take(MAX_FACE_PAIRS).collect();
    let margin = 0.5 * strategy.pad[0].min(strategy.pad[1]);
    let mut out = Vec::new();
    for (i, fp) in faces.iter().enumerate() {
        let (Some(fa), Some(fb)) = (facets.get(fp.facet_a), facets.get(fp.facet_b)) else {
            continue;
        };
        let Some(g) = fp.grip_point(&com, margin) else {
            continue;
        };
        let Some((ca, cb)) = fp.contacts_at(&g.point, fa, fb) else {
            continue;
        };
        out.push(PairCandidate {
            source: Source::FacePair,
            face: Some(i),
            closing: fp.closing,
            width: (cb - ca).norm(),
            psi: fp.psi,
            point: g.point,
            pad_centre: g.point,
            margin_met: g.margin_met,
            contacts: [ca, cb],
            normals: [-fa.normal, -fb.normal],
            curved_patch: None,
        });
    }

    let boxy = match model.primitive() {
        Some(Primitive::Box { .. }) => true,
        Some(_) => false,
        None => {
            matches!(
                model.classification().class,
                ShapeClass::Box | ShapeClass::ThinPlate
            ) && face_pair_count > 0
        }
    };
    let mut antipodal_count = 0;
    let antipodal_run = always_antipodal || !boxy;
    if antipodal_run {
        let ap = AntipodalParams {
            samples: ANTIPODAL_SAMPLES,
            cone_half_angle: mu.max(0.0).atan().min(1.5),
            min_width: strategy.min_opening.max(1e-3),
            max_width: strategy.max_opening,
            min_distance: 0.25 * strategy.pad[0].min(strategy.pad[1]),
        };
        let mut found = antipodal_pairs(model, &ap)?;
        antipodal_count = found.len();
        let level = levelled(model, &found, &ap);
        found.extend(level);
        // The nearest the centre of mass first; the sort is stable, so ties keep sample order.
        found.sort_by(|a, b| {
            (a.centre() - com)
                .norm()
                .total_cmp(&(b.centre() - com).norm())
        });
        let mut kept: Vec<AntipodalPair> = Vec::new();
        for a in found {
            if kept.len() >= MAX_ANTIPODAL {
                break;
            }
            // A levelled line may land on a pair already kept.
            let near = |k: &AntipodalPair| {
                let same = (k.p1 - a.p1).norm().max((k.p2 - a.p2).norm());
                let swapped = (k.p1 - a.p2).norm().max((k.p2 - a.p1).norm());
                same.min(swapped) < 1e-6
            };
            if !kept.iter().any(near) {
                kept.push(a);
            }
        }
        for a in kept {
            let radius = 0.5 * a.width;
            out.push(PairCandidate {
                source: Source::Antipodal,
                face: None,
                closing: a.closing,
                width: a.width,
                psi: (-a.n1.dot(&a.n2)).clamp(-1.0, 1.0).acos(),
                point: a.centre(),
                pad_centre: a.centre(),
                margin_met: true,
                contacts: [a.p1, a.p2],
                normals: [-a.n1, -a.n2],
                curved_patch: Some((2.0 * radius * PAD_INDENTATION).sqrt().min(margin)),
            });
        }
    }
    Ok(PairSet {
        pairs: out,
        faces,
        facets,
        census: search.census,
        face_pair_count,
        antipodal_count,
        antipodal_run,
        min_facet_area: min_area,
    })
}

/// For each sampled pair whose jaw line tilts, the horizontal line through its centre, kept
/// when both contacts it meets lie inside their friction cones and within the opening.
///
/// The sampler closes along a sample's own normal, so on a coarsely faceted round part (a low-
/// polygon teapot) every line tilts with its facet, and a tilted line tilts the jaw into the
/// support. Dex-Net's sampler (Mahler et al., "Dex-Net 2.0") draws the closing direction
/// anywhere inside the friction cone; the horizontal one is the direction a jaw coming from
/// above can use, with its fingertips low beside the part.
fn levelled(
    model: &ObjectModel,
    found: &[AntipodalPair],
    ap: &AntipodalParams,
) -> Vec<AntipodalPair> {
    let mut out = Vec::new();
    for a in found {
        if a.closing.z.abs() < 1e-3 {
            continue;
        }
        let Some(u) = Vector3::new(a.closing.x, a.closing.y, 0.0).try_normalize(1e-6) else {
            continue;
        };
        let Some(b) = antipodal_through(model, &a.centre(), &u) else {
            continue;
        };
        if b.angle1 <= ap.cone_half_angle
            && b.angle2 <= ap.cone_half_angle
            && b.width >= ap.min_width
            && b.width <= ap.max_width
        {
            out.push(b);
        }
    }
    out
}

/// The approach directions of a pair (step 1.2), the first closest to straight down.
pub fn approaches(closing: &Vector3<f64>) -> Result<Vec<Vector3<f64>>, PlanError> {
    Ok(approach_directions(
        closing,
        &-Vector3::z(),
        APPROACH_DIRECTIONS,
    )?)
}

/// The fraction of a pad's area a grip's contact patch must cover at least: a tenth, the same
/// share below which a facet is too small to carry a pad
/// ([`geometry::min_pad_facet_area`]).
pub const MIN_PATCH_FRACTION: f64 = 0.1;

/// Where a pad meets a face pair: the part of the pad rectangle that lies on the faces'
/// overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Area (m^2).
    pub area: f64,
    /// Extent along the approach, projected on the mid-plane (m).
    pub extent_along: f64,
    /// Extent across the approach, in the mid-plane (m).
    pub extent_across: f64,
    /// Centroid, on the pair's mid-plane (model frame): where the squeeze acts.
    pub centroid: Point3<f64>,
}

impl Patch {
    /// (area, the smaller extent, the equivalent radius sqrt(A / pi)): what slip, twist and the
    /// soft-finger quality read.
    pub fn measures(&self) -> (f64, f64, f64) {
        (
            self.area,
            self.extent_along.min(self.extent_across),
            (self.area / std::f64::consts::PI).sqrt(),
        )
    }
}

/// The contact patch of a pad of `pad` = [width, length] centred at `centre`, its length along
/// `approach`, on face pair `fp`: the pad rectangle, projected along the closing direction on
/// the mid-plane, clipped to the overlap (Sutherland-Hodgman, exact for a convex window). `None`
/// when the pad misses the overlap. The overlap's holes, which the pair does not keep, count as
/// covered.
pub fn face_patch(
    fp: &FacePair,
    centre: &Point3<f64>,
    approach: &Vector3<f64>,
    pad: [f64; 2],
) -> Option<Patch> {
    let n = fp.closing;
    let along = (approach - n * n.dot(approach)).try_normalize(1e-9)?;
    let across = n.cross(&along);
    let origin = centre - n * n.dot(&(centre - fp.overlap_centroid));
    let (hw, hl) = (0.5 * pad[0].max(0.0), 0.5 * pad[1].max(0.0));
    let mut area = 0.0;
    let (mut mu, mut mv) = (0.0, 0.0);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for ring in &fp.overlap {
        let local: Vec<(f64, f64)> = ring
            .iter()
            .map(|p| {
                let d = p - origin;
                (d.dot(&across), d.dot(&along))
            })
            .collect();
        let clipped = clip_to_rect(&local, hw, hl);
        let (a, cu, cv) = ring_moments(&clipped);
        // Rings of either winding add their area.
        let s = if a < 0.0 { -1.0 } else { 1.0 };
        area += s * a;
        mu += s * cu;
        mv += s * cv;
        for &(u, v) in &clipped {
            lo = [lo[0].min(u), lo[1].min(v)];
            hi = [hi[0].max(u), hi[1].max(v)];
        }
    }
    if !(area.is_finite() && area > 0.0) {
        return None;
    }
    Some(Patch {
        area,
        extent_along: hi[1] - lo[1],
        extent_across: hi[0] - lo[0],
        centroid: origin + across * (mu / area) + along * (mv / area),
    })
}

/// Signed area of a ring and its first moments (area times the centroid's u and v).
fn ring_moments(ring: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = ring.len();
    let (mut a, mut cu, mut cv) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        let cross = p.0 * q.1 - q.0 * p.1;
        a += cross;
        cu += (p.0 + q.0) * cross;
        cv += (p.1 + q.1) * cross;
    }
    (0.5 * a, cu / 6.0, cv / 6.0)
}
