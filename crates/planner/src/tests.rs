//! Unit tests of the planner's stages that need no problem file.

use nalgebra::{Point3, Vector3};

use engine::{Choice, Name, NodeRef, Realisation};
use geometry::{GripPose, ParallelJaw};

use super::candidates::{self, PairCandidate};
use super::collision::reach_shift;
use super::evaluate::{Context, EpsilonMemory, epsilon_bound, epsilon_l1_of};
use super::filters::{Reason, Tally};
use super::phases::{TwoFingerGrip, two_finger};
use super::rank::{Criteria, EPSILON_FULL, score};
use super::realise::{Family, HUMAN_PINCH_OPENING, Kind, WRAP_FORCE_FACTOR, strategy};
use super::result::{Phase, RejectionExample, Rotation, Source, Weights, round_sig};
use super::settings::HandModel;
use mechanics::slip::PadPressure;

fn weights(v: f64) -> Weights {
    Weights {
        force: v,
        com_distance: v,
        contact_area: v,
        epsilon: v,
        twist: v,
        slip: v,
        robust: v,
    }
}

fn criteria() -> Criteria {
    Criteria {
        force: 25.0,
        force_limit: 100.0,
        com_distance: 0.01,
        radius: 0.05,
        contact_area: 4e-4,
        pad_area: 8e-4,
        epsilon_l1: 0.05,
        twist: Some((0.002, std::f64::consts::FRAC_PI_8)),
        slip: Some((0.2, 0.4)),
    }
}

#[test]
fn score_terms_follow_their_documented_mappings() {
    let s = score(&criteria(), &weights(1.0));
    let value = |n: &str| s.terms.iter().find(|t| t.name == n).map(|t| t.value);
    assert_eq!(value("force"), Some(0.75));
    assert!((value("com_distance").unwrap_or(0.0) - 0.8).abs() < 1e-12);
    assert_eq!(value("contact_area"), Some(0.5));
    assert!((value("epsilon").unwrap_or(0.0) - 0.05 / EPSILON_FULL).abs() < 1e-12);
    assert!((value("twist").unwrap_or(0.0) - 0.5).abs() < 1e-12);
    assert!((value("slip").unwrap_or(0.0) - 0.5).abs() < 1e-12);
    // Equal weights: the total is the mean value, and the contributions sum to it.
    let mean = s.terms.iter().map(|t| t.value).sum::<f64>() / 6.0;
    assert!((s.total - mean).abs() < 1e-12);
    let sum: f64 = s.terms.iter().map(|t| t.contribution).sum();
    assert!((s.total - sum).abs() < 1e-12);
    // Doubling every weight changes nothing; a single weight shifts the total towards its term.
    assert!((score(&criteria(), &weights(2.0)).total - s.total).abs() < 1e-12);
    let mut w = weights(0.0);
    w.force = 1.0;
    assert!((score(&criteria(), &w).total - 0.75).abs() < 1e-12);
    assert_eq!(score(&criteria(), &weights(0.0)).total, 0.0);
    // Values stay in 0..1 whatever the criteria.
    let wild = Criteria {
        force: 500.0,
        com_distance: 1.0,
        contact_area: 1.0,
        epsilon_l1: f64::NAN,
        ..criteria()
    };
    for t in score(&wild, &weights(1.0)).terms {
        assert!((0.0..=1.0).contains(&t.value), "{} = {}", t.name, t.value);
    }
    // Three contacts have no twist or slip term.
    let tri = Criteria {
        twist: None,
        slip: None,
        ..criteria()
    };
    assert_eq!(score(&tri, &weights(1.0)).terms.len(), 4);
}

fn example(detail: &str) -> RejectionExample {
    RejectionExample {
        candidate: None,
        source: Source::FacePair,
        detail: detail.into(),
        position: None,
        approach: None,
        closing: None,
        width: None,
    }
}

#[test]
fn the_tally_keeps_the_first_example_and_orders_by_count() {
    let mut t = Tally::default();
    t.reject(Reason::TooWide, || example("first wide"));
    t.reject(Reason::TooWide, || example("second wide"));
    t.reject(Reason::FrictionCone, || example("cone"));
    t.reject_many(Reason::PalmCollision, 0, example("none"));
    t.reject_many(Reason::ForceLimit, 2, example("force"));
    let s = t.summary();
    assert_eq!(s.total, 5);
    let order: Vec<Reason> = s.by_reason.iter().map(|r| r.reason).collect();
    // Two each for too_wide and force_limit (ties in reason order), then one friction_cone.
    assert_eq!(
        order,
        [Reason::TooWide, Reason::ForceLimit, Reason::FrictionCone]
    );
    assert_eq!(s.by_reason[0].example.detail, "first wide");
    assert_eq!(t.count(Reason::PalmCollision), 0);
    assert!(t.in_words().starts_with("2 too_wide (first wide)"));
    assert_eq!(Tally::default().in_words(), "no candidate was found");
    // Codes are the serde names.
    for r in [
        Reason::ApproachBlockedObstacle,
        Reason::OutOfReach,
        Reason::LowEpsilon,
    ] {
        let json = serde_json::to_string(&r).unwrap_or_default();
        assert_eq!(json, format!("\"{}\"", r.code()));
    }
}

#[test]
fn rounding_keeps_nine_significant_digits() {
    assert_eq!(round_sig(0.1 + 0.2, 9), 0.3);
    assert_eq!(round_sig(23.620000000000005, 9), 23.62);
    assert_eq!(round_sig(-1e-17, 9), 0.0);
    assert_eq!(round_sig(123456789.49, 9), 123456789.0);
    assert!(round_sig(f64::NAN, 9).is_nan());
}

fn choice(number: Option<u32>, path: &[&str], realisation: Realisation) -> Choice {
    Choice {
        node: NodeRef::new("cutkosky", path.last().copied().unwrap_or("grasp")),
        label: Name::from(""),
        number,
        belief: 0.5,
        probability: 1.0,
        path: path
            .iter()
            .map(|p| Name::from(*p))
            .collect::<Vec<_>>()
            .into(),
        realisation,
        mapped: Vec::new(),
    }
}

fn hand(kind: &str) -> HandModel {
    HandModel {
        name: kind.into(),
        kind: kind.into(),
        fingers: 2,
        min_opening: 0.0,
        max_opening: 0.12,
        max_force: 350.0,
        pinch_force: 70.0,
        pad: [0.015, 0.02],
        pad_material: Some("skin".into()),
        friction: 0.8,
        finger_length: 0.08,
        finger_width: 0.018,
        finger_thickness: 0.016,
        palm: [0.085, 0.105, 0.03],
    }
}

#[test]
fn grasp_families_come_from_the_number_or_the_path() {
    let f = |n, p: &[&str]| Family::of(&choice(n, p, Realisation::Realised));
    assert_eq!(f(Some(3), &[]), Family::PowerPrismatic);
    assert_eq!(f(Some(11), &[]), Family::PowerCircular);
    assert_eq!(f(Some(15), &[]), Family::NonPrehensile);
    assert_eq!(f(Some(7), &[]), Family::PrecisionPrismatic(3));
    assert_eq!(f(Some(14), &[]), Family::PrecisionCircular);
    assert_eq!(
        f(None, &["grasp", "precision", "circular", "x"]),
        Family::PrecisionCircular
    );
    assert_eq!(
        f(None, &["grasp", "power", "prismatic", "x"]),
        Family::PowerPrismatic
    );
    assert_eq!(
        f(None, &["grasp", "non_prehensile", "x"]),
        Family::NonPrehensile
    );
}

#[test]
fn hands_realise_families_as_documented() {
    let human = hand("human");
    let pinch = strategy(&choice(Some(9), &[], Realisation::Realised), &human);
    assert_eq!(pinch.kind, Kind::TwoFinger);
    assert_eq!(pinch.max_opening, HUMAN_PINCH_OPENING);
    assert_eq!(pinch.force_limit, 70.0);
    assert_eq!(pinch.virtual_fingers[0], "thumb");
    let wrap = strategy(&choice(Some(3), &[], Realisation::Realised), &human);
    assert_eq!(wrap.kind, Kind::TwoFinger);
    assert_eq!(wrap.force_limit, 350.0);
    assert_eq!(wrap.pad[0], 4.0 * human.finger_width);
    assert!(wrap.palm.is_some());
    let tripod = strategy(&choice(Some(14), &[], Realisation::Realised), &human);
    assert_eq!(tripod.kind, Kind::ThreeContact);
    let jaw = hand("parallel_jaw");
    let approx = strategy(&choice(Some(1), &[], Realisation::Approximated), &jaw);
    assert_eq!(approx.kind, Kind::TwoFinger);
    assert_eq!(approx.force_factor, WRAP_FORCE_FACTOR);
    assert!(approx.note.is_some());
    let three = hand("three_finger");
    assert_eq!(
        strategy(&choice(Some(13), &[], Realisation::Realised), &three).kind,
        Kind::ThreeContact
    );
    assert_eq!(
        strategy(&choice(Some(8), &[], Realisation::Realised), &three).kind,
        Kind::TwoFinger
    );
    assert_eq!(
        strategy(&choice(Some(15), &[], Realisation::Realised), &jaw).kind,
        Kind::NonPrehensile
    );
    let odd = strategy(
        &choice(Some(9), &[], Realisation::Realised),
        &hand("tentacle"),
    );
    assert!(odd.note.as_deref().unwrap_or("").contains("tentacle"));
}

#[test]
fn the_grip_point_moves_back_by_the_objects_extent_beyond_the_fingers_reach() {
    let jaw = ParallelJaw {
        finger_width: 0.02,
        finger_length: 0.06,
        finger_thickness: 0.01,
        pad_width: 0.02,
        pad_length: 0.04,
        palm: [0.08, 0.05, 0.1],
        max_opening: 0.085,
    };
    // A column of points 100 mm behind g (towards the palm); the fingers reach 60 - 20 = 40 mm.
    let pts: Vec<Point3<f64>> = (0..=10)
        .map(|i| Point3::new(0.0, 0.0, 0.01 * i as f64))
        .collect();
    let pose = GripPose {
        point: Point3::origin(),
        approach: -Vector3::z(),
        closing: Vector3::x(),
        opening: 0.04,
    };
    let s = reach_shift(&pts, &jaw, &pose);
    assert!((s - (0.1 - 0.04 + 1e-3)).abs() < 1e-12, "{s}");
    // Points outside the palm's footprint do not count; nothing behind needs no shift.
    let aside: Vec<Point3<f64>> = pts
        .iter()
        .map(|p| p + Vector3::new(0.0, 0.2, 0.0))
        .collect();
    assert_eq!(reach_shift(&aside, &jaw, &pose), 0.0);
    assert_eq!(reach_shift(&[], &jaw, &pose), 0.0);
}

fn context(mu: f64) -> Context {
    Context {
        com: Point3::origin(),
        mass: 1.0,
        acceleration: 0.0,
        safety: 2.0,
        mu,
        torque_scale: 10.0,
        pressure: PadPressure::Hertz,
        radius: 0.1,
    }
}

fn antipodal(w: f64, tilt: f64) -> PairCandidate {
    let (s, c) = tilt.sin_cos();
    PairCandidate {
        source: Source::Antipodal,
        face: None,
        closing: Vector3::x(),
        width: w,
        psi: 2.0 * tilt,
        point: Point3::origin(),
        pad_centre: Point3::origin(),
        margin_met: true,
        contacts: [
            Point3::new(-w / 2.0, 0.0, 0.0),
            Point3::new(w / 2.0, 0.0, 0.0),
        ],
        normals: [Vector3::new(c, s, 0.0), Vector3::new(-c, s, 0.0)],
        curved_patch: Some(0.005),
    }
}

#[test]
fn the_epsilon_bound_never_falls_below_epsilon() {
    let ctx = context(0.5);
    let mut memory = EpsilonMemory::default();
    for (w, tilt) in [(0.04, 0.0), (0.06, 0.1), (0.03, 0.3), (0.08, 0.2)] {
        let p = antipodal(w, tilt);
        let before = epsilon_bound(&ctx, &p, 0.005, &memory).unwrap_or(0.0);
        let eps = epsilon_l1_of(&ctx, &p, 0.005, &mut memory).unwrap_or(-1.0);
        let after = epsilon_bound(&ctx, &p, 0.005, &memory).unwrap_or(0.0);
        assert!(eps > 0.0, "force closure for w {w}, tilt {tilt}");
        assert!(before >= eps - 1e-9, "{before} < {eps}");
        // Once computed, the bound is the value itself.
        assert!((after - eps).abs() < 1e-15);
    }
    // The directions learned tighten the bound of a new, similar grip.
    let p = antipodal(0.05, 0.05);
    let loose = epsilon_bound(&ctx, &p, 0.005, &EpsilonMemory::default()).unwrap_or(0.0);
    let tight = epsilon_bound(&ctx, &p, 0.005, &memory).unwrap_or(0.0);
    let exact = epsilon_l1_of(&ctx, &p, 0.005, &mut EpsilonMemory::default()).unwrap_or(0.0);
    assert!(
        tight <= loose && tight >= exact - 1e-9,
        "{loose} {tight} {exact}"
    );
    assert!(memory.version() > 0);
}

#[test]
fn force_angles_follow_fearing_on_tilted_faces() {
    // Faces tilted +-10 deg about z: psi = 20 deg, the squeeze along x.
    let tilt = 10f64.to_radians();
    let p = antipodal(0.04, tilt);
    let ctx = context(0.5);
    let g = TwoFingerGrip {
        point: p.point,
        approach: -Vector3::z(),
        closing: p.closing,
        contacts: &p.contacts,
        normals: &p.normals,
        width: p.width,
        pre_grasp_width: 0.06,
        standoff: 0.05,
        force: 10.0,
        force_limit: 100.0,
        patch_radius: 0.005,
        sweep: None,
    };
    let phases = two_finger(&g, &ctx, &|q: &Point3<f64>| [q.x, q.y, q.z]);
    assert_eq!(phases.len(), 4);
    let Phase::InitialTouch {
        travel,
        pad_tilt,
        first,
        ..
    } = &phases[1]
    else {
        panic!("second phase is the initial touch");
    };
    assert_eq!(first.len(), 2);
    assert!(travel.iter().all(|t| (t - 0.01).abs() < 1e-12));
    assert!(pad_tilt.iter().all(|t| (t - tilt).abs() < 1e-12));
    let Phase::InitialGrab {
        alpha: Some([a1, a2]),
        motion,
        curve: Some(curve),
        ..
    } = &phases[2]
    else {
        panic!("third phase is the initial grab with force angles");
    };
    // alpha1 = alpha2 + psi, symmetric about the squeeze line; inside the 26.6 deg cone.
    assert!((a1 - a2 - curve.psi).abs() < 1e-12);
    assert!((curve.psi.abs() - 2.0 * tilt).abs() < 1e-12);
    assert!((a1 + a2).abs() < 1e-12);
    assert_eq!(*motion, Rotation::None);
    assert!(curve.stable_window.is_some());
    let Phase::StableGrasp { total_force, .. } = &phases[3] else {
        panic!("fourth phase is the stable grasp");
    };
    assert_eq!(*total_force, 20.0);
}

/// The face pair of a 60 x 40 x 25 mm box primitive across its 40 mm (closing along y).
fn block_pair() -> geometry::FacePair {
    use geometry::{FacePairParams, MassSpec, ObjectModel, Primitive, gripper_face_pairs};
    let model = ObjectModel::from_primitive(
        Primitive::Box {
            size: [0.06, 0.04, 0.025],
        },
        MassSpec::Mass(0.1),
    )
    .expect("box");
    let params = FacePairParams {
        max_angle: 0.1,
        min_width: 0.0,
        max_width: 0.045,
        min_overlap_area: 0.0,
        min_facet_area: 0.0,
    };
    let (_, search) = gripper_face_pairs(&model, 1e-3, [0.022, 0.038], &params).expect("pairs");
    let pair = search
        .pairs
        .into_iter()
        .find(|p| p.closing.y.abs() > 1.0 - 1e-9)
        .expect("the 40 mm pair");
    assert!((pair.width - 0.04).abs() < 1e-12);
    pair
}

#[test]
fn a_pad_patch_is_the_part_of_the_pad_on_the_faces_with_its_centroid() {
    // The overlap comes from polygon booleans: its corners carry round-off of about 1e-11 m.
    let fp = block_pair();
    let down = -Vector3::z();
    let pad = [0.022, 0.038];
    // Centred on the box's centre the 38 mm pad overhangs its 25 mm height: 22 x 25 mm, centred.
    let mid = candidates::face_patch(&fp, &Point3::origin(), &down, pad).expect("a patch");
    assert!((mid.area - 0.022 * 0.025).abs() < 1e-9, "{}", mid.area);
    assert!((mid.extent_along - 0.025).abs() < 1e-9, "{:?}", mid);
    assert!((mid.extent_across - 0.022).abs() < 1e-9);
    assert!(mid.centroid.coords.norm() < 1e-9, "{:?}", mid.centroid);
    // Raised so that its tip is 2 mm above the bottom (z = -12.5 mm): the pad spans -10.5 .. 27.5
    // mm, the faces -10.5 .. 12.5 mm; the centroid halfway, at 1 mm.
    let centre = Point3::new(0.0, 0.0, -0.0125 + 0.002 + 0.019);
    let tip = candidates::face_patch(&fp, &centre, &down, pad).expect("a patch");
    assert!((tip.area - 0.022 * 0.023).abs() < 1e-9, "{}", tip.area);
    assert!((tip.centroid.z - 0.001).abs() < 1e-9, "{:?}", tip.centroid);
    assert!(tip.centroid.y.abs() < 1e-9 && tip.centroid.x.abs() < 1e-9);
    let (area, extent, radius) = tip.measures();
    assert!((area - tip.area).abs() < 1e-15 && (extent - 0.022).abs() < 1e-9);
    assert!((radius - (tip.area / std::f64::consts::PI).sqrt()).abs() < 1e-15);
    // Moved off along x past the 60 mm face's end: 6 mm of the pad's width remain.
    let side = Point3::new(0.03 + 0.005, 0.0, 0.0);
    let edge = candidates::face_patch(&fp, &side, &down, pad).expect("a patch");
    assert!(
        (edge.extent_across - 0.006).abs() < 1e-9,
        "{}",
        edge.extent_across
    );
    assert!(
        (edge.centroid.x - 0.027).abs() < 1e-9,
        "{:?}",
        edge.centroid
    );
    // Wholly off the faces: no patch.
    let off = Point3::new(0.0, 0.0, 0.0125 + 0.02);
    assert!(candidates::face_patch(&fp, &off, &down, pad).is_none());
}

#[test]
fn the_support_shift_raises_the_fingertips_to_the_clearance_or_says_it_cannot() {
    use super::collision::{lowest_point, support_shift};
    let jaw = ParallelJaw {
        finger_width: 0.022,
        finger_length: 0.06,
        finger_thickness: 0.012,
        pad_width: 0.022,
        pad_length: 0.038,
        palm: [0.075, 0.05, 0.1],
        max_opening: 0.085,
    };
    let pose = |approach: Vector3<f64>| GripPose {
        point: Point3::new(0.0, 0.0, 0.0125),
        approach,
        closing: Vector3::y(),
        opening: 0.04,
    };
    // From above the fingertips are half a pad below g: 6.5 mm under the table at z = 0.
    let down = pose(-Vector3::z());
    let (low, _) = lowest_point(&jaw, &down).expect("boxes");
    assert!((low - (0.0125 - 0.019)).abs() < 1e-12, "{low}");
    let s = support_shift(&jaw, &down, 0.0, 0.002)
        .expect("boxes")
        .expect("from above");
    assert!((s - 0.0085).abs() < 1e-12, "{s}");
    let s0 = support_shift(&jaw, &down, 0.0, 0.0)
        .expect("boxes")
        .expect("from above");
    assert!((s0 - 0.0065).abs() < 1e-12, "{s0}");
    // Tilted 45 deg, each millimetre back raises the hand by 0.707 mm.
    let tilted = pose(Vector3::new(0.0, 0.0, -1.0) + Vector3::x());
    let (low45, _) = lowest_point(&jaw, &tilted).expect("boxes");
    let s45 = support_shift(&jaw, &tilted, 0.0, 0.002)
        .expect("boxes")
        .expect("from above");
    assert!(
        (s45 * 0.5f64.sqrt() - (0.002 - low45)).abs() < 1e-12,
        "{s45}"
    );
    // From the side nothing raises it: refused with the reason.
    let side = pose(Vector3::x());
    let e = support_shift(&jaw, &side, 0.0, 0.002)
        .expect("boxes")
        .expect_err("a side approach");
    assert!(e.contains("does not come from above"), "{e}");
    // Already clear: no shift.
    let high = GripPose {
        point: Point3::new(0.0, 0.0, 0.1),
        ..down
    };
    assert_eq!(
        support_shift(&jaw, &high, 0.0, 0.002).expect("boxes"),
        Ok(0.0)
    );
}
