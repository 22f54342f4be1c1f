//! The planner's geometric queries: facets, face pairs and grip points, approach directions,
//! antipodal pairs, contact triples, gripper interference and the approach sweep.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use prehensile::geometry::*;
use proptest::prelude::*;

#[path = "support/grid_box.rs"]
mod generated;
use generated::grid_box;

const DEG: f64 = PI / 180.0;

fn data(name: &str) -> String {
    format!("{}/tests/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn box_model(size: [f64; 3]) -> ObjectModel {
    ObjectModel::from_primitive(Primitive::Box { size }, MassSpec::Mass(0.3)).unwrap()
}

fn jaw() -> ParallelJaw {
    ParallelJaw {
        finger_width: 0.02,
        finger_length: 0.05,
        finger_thickness: 0.01,
        pad_width: 0.02,
        pad_length: 0.02,
        palm: [0.15, 0.05, 0.04],
        max_opening: 0.085,
    }
}

#[test]
fn a_box_has_six_facets_with_rectangular_outlines() {
    let m = box_model([0.1, 0.06, 0.04]);
    let f = m.facets(1.0 * DEG);
    assert_eq!(f.len(), 6);
    let total: f64 = f.iter().map(|x| x.area).sum();
    assert!((total - 2.0 * (0.006 + 0.004 + 0.0024)).abs() < 1e-12);
    for x in &f {
        assert_eq!(x.loops.len(), 1);
        assert_eq!(x.loops[0].len(), 4, "collinear points dropped");
        assert!(x.flatness < 1e-15);
        // Outline counter-clockwise about the normal.
        let l = &x.loops[0];
        let mut s = Vector3::zeros();
        for i in 0..l.len() {
            s += l[i].coords.cross(&l[(i + 1) % l.len()].coords);
        }
        assert!((0.5 * s.dot(&x.normal) - x.area).abs() < 1e-12);
    }
    // Largest first.
    assert!((f[0].area - 0.006).abs() < 1e-12 && (f[5].area - 0.0024).abs() < 1e-12);
}

#[test]
fn a_cube_split_into_many_triangles_still_has_six_facets() {
    let (v, t) = grid_box([0.05; 3], 7);
    assert_eq!(t.len(), 6 * 2 * 49);
    let m = ObjectModel::from_raw(v, t, 1.0, MassSpec::Mass(0.1)).unwrap();
    let f = m.facets(0.5 * DEG);
    assert_eq!(f.len(), 6);
    for x in &f {
        assert_eq!(x.triangles.len(), 98);
        assert!((x.area - 0.0025).abs() < 1e-12);
        assert_eq!(x.loops[0].len(), 4);
        assert!((x.centroid.coords.norm() - 0.025).abs() < 1e-12);
    }
}

#[test]
fn a_cylinder_has_two_caps_and_its_side_strips() {
    let m = ObjectModel::from_primitive(
        Primitive::Cylinder {
            radius: 0.03,
            length: 0.1,
        },
        MassSpec::Mass(0.2),
    )
    .unwrap();
    let f = m.facets(1.0 * DEG);
    assert_eq!(f.len(), 2 + prehensile::geometry::primitive::SEGMENTS);
    let caps: Vec<_> = f.iter().filter(|x| x.normal.z.abs() > 0.999).collect();
    assert_eq!(caps.len(), 2);
    for c in caps {
        assert_eq!(c.loops[0].len(), prehensile::geometry::primitive::SEGMENTS);
    }
    // A tolerance wider than the segment angle merges the side into larger facets.
    assert!(m.facets(10.0 * DEG).len() < f.len());
}

#[test]
fn face_pairs_of_a_box_respect_the_opening_and_angle() {
    let m = box_model([0.1, 0.06, 0.04]);
    let f = m.facets(1.0 * DEG);
    let pairs = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.5)).unwrap();
    // 100 mm is wider than the opening: two pairs, the larger overlap first.
    let widths: Vec<f64> = pairs.iter().map(|p| p.width).collect();
    assert_eq!(pairs.len(), 2, "{widths:?}");
    assert!((widths[0] - 0.04).abs() < 1e-12 && (widths[1] - 0.06).abs() < 1e-12);
    let p = &pairs[0];
    assert!(p.psi.abs() < 1e-12);
    // geo's boolean operations snap to a fixed-point grid: about 1e-9 relative.
    assert!(
        (p.overlap_area - 0.006).abs() < 1e-8 * 0.006,
        "{}",
        p.overlap_area
    );
    assert!(p.overlap_centroid.coords.norm() < 1e-9);
    assert!((p.closing.dot(&f[p.facet_a].normal) + 1.0).abs() < 1e-12);
    assert!(((p.contact_b - p.contact_a).norm() - p.width).abs() < 1e-12);
    // The closing direction is the jaw's pad normal: both contacts lie on their faces.
    for (c, fi) in [(p.contact_a, p.facet_a), (p.contact_b, p.facet_b)] {
        assert!((c - f[fi].centroid).dot(&f[fi].normal).abs() < 1e-12);
    }
    // A narrow opening keeps only the thinnest pair; a minimum width drops it again.
    let mut prm = FacePairParams::for_gripper(0.05, 0.5);
    assert_eq!(face_pairs(&f, &prm).unwrap().len(), 1);
    prm.min_width = 0.045;
    assert!(face_pairs(&f, &prm).unwrap().is_empty());
    let bad = FacePairParams {
        max_angle: f64::NAN,
        ..FacePairParams::for_gripper(0.05, 0.5)
    };
    assert!(face_pairs(&f, &bad).is_err());
}

#[test]
fn face_pair_angle_follows_the_friction_limit() {
    // A wedge whose two slanted faces meet at psi = 40 degrees: kept for mu = 0.5
    // (2 atan 0.5 = 53.13 deg), refused for mu = 0.3 (33.40 deg).
    let half = 20.0 * DEG;
    let (l, h, d) = (0.04, 0.03, 0.02);
    let x0 = 0.01; // half-width at the bottom
    let x1 = x0 + h * half.tan();
    let v = vec![
        Point3::new(-x0, -d, 0.0),
        Point3::new(x0, -d, 0.0),
        Point3::new(x1, -d, h),
        Point3::new(-x1, -d, h),
        Point3::new(-x0, d, 0.0),
        Point3::new(x0, d, 0.0),
        Point3::new(x1, d, h),
        Point3::new(-x1, d, h),
    ];
    let t = vec![
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [3, 7, 6],
        [3, 6, 2],
        [0, 4, 7],
        [0, 7, 3],
        [1, 2, 6],
        [1, 6, 5],
    ];
    let _ = l;
    let m = ObjectModel::from_raw(v, t, 1.0, MassSpec::Mass(0.1)).unwrap();
    let f = m.facets(1.0 * DEG);
    let slanted = |p: &FacePair| (p.psi - 40.0 * DEG).abs() < 1e-9;
    let loose = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.5)).unwrap();
    assert!(
        loose.iter().any(slanted),
        "{:?}",
        loose.iter().map(|p| p.psi).collect::<Vec<_>>()
    );
    let tight = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.3)).unwrap();
    assert!(!tight.iter().any(slanted));
    let p = loose.iter().find(|p| slanted(p)).unwrap();
    assert!(
        p.closing.x.abs() > 0.999,
        "closing across the wedge: {:?}",
        p.closing
    );
}

#[test]
fn grip_point_is_closest_to_the_centre_of_mass_with_a_margin() {
    let m = box_model([0.1, 0.06, 0.04]);
    let f = m.facets(1.0 * DEG);
    let pairs = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.5)).unwrap();
    let p = &pairs[0]; // the 100 x 60 faces, 40 mm apart
    let com = m.mass_properties().centre_of_mass;
    let g = p.grip_point(&com, 0.01).unwrap();
    assert!(g.margin_met && g.offset_from_com < 1e-12);
    // A centre of mass off to one side: the grip point stops a margin inside the edge.
    let off = Point3::new(0.2, 0.0, 0.0);
    let g = p.grip_point(&off, 0.01).unwrap();
    assert!(g.margin_met);
    assert!((g.point.x - 0.04).abs() < 1e-6, "{:?}", g.point);
    assert!((g.offset_from_com - 0.16).abs() < 1e-6);
    // A margin larger than the face cannot be met.
    let g = p.grip_point(&off, 0.05).unwrap();
    assert!(!g.margin_met);
    assert!((g.point.x - 0.05).abs() < 1e-9);
}

#[test]
fn approach_directions_are_perpendicular_and_start_from_the_preferred_one() {
    let vo = Vector3::new(0.0, 1.0, 0.0);
    let dirs = approach_directions(&vo, &Vector3::new(0.3, 0.2, -1.0), 12).unwrap();
    assert_eq!(dirs.len(), 12);
    for d in &dirs {
        assert!(d.dot(&vo).abs() < 1e-12 && (d.norm() - 1.0).abs() < 1e-12);
    }
    let first = Vector3::new(0.3, 0.0, -1.0).normalize();
    assert!((dirs[0] - first).norm() < 1e-12);
    for w in dirs.windows(2) {
        assert!((w[0].dot(&w[1]) - (30.0 * DEG).cos()).abs() < 1e-12);
    }
    assert_eq!(
        approach_directions_every(&vo, &-Vector3::z(), 30.0 * DEG)
            .unwrap()
            .len(),
        12
    );
    // Preferred along the closing direction: a fixed fallback axis, still perpendicular.
    let d = approach_directions(&vo, &vo, 4).unwrap();
    assert!(d[0].dot(&vo).abs() < 1e-12);
    assert!(approach_directions(&Vector3::zeros(), &vo, 4).is_err());
    assert!(approach_directions(&vo, &vo, 0).is_err());
}

#[test]
fn antipodal_pairs_on_a_sphere_are_diameters() {
    let r = 0.03;
    let m =
        ObjectModel::from_primitive(Primitive::Sphere { radius: r }, MassSpec::Mass(0.1)).unwrap();
    let prm = AntipodalParams {
        samples: 200,
        cone_half_angle: 0.5f64.atan(),
        min_width: 0.0,
        max_width: 0.085,
        min_distance: 0.0025,
    };
    let pairs = antipodal_pairs(&m, &prm).unwrap();
    assert!(pairs.len() > 50, "{}", pairs.len());
    for p in &pairs {
        // The exact sphere, not its tessellation.
        assert!((p.width - 2.0 * r).abs() < 1e-9, "{}", p.width);
        assert!((p.p1.coords.norm() - r).abs() < 1e-9);
        assert!(p.angle1 < 1e-6 && p.angle2 < 1e-6);
        assert!((p.closing + p.n1).norm() < 1e-9);
    }
    // No two kept pairs within the minimum distance.
    for (i, a) in pairs.iter().enumerate() {
        for b in &pairs[i + 1..] {
            let same = (a.p1 - b.p1).norm().max((a.p2 - b.p2).norm());
            let swap = (a.p1 - b.p2).norm().max((a.p2 - b.p1).norm());
            assert!(same.min(swap) >= prm.min_distance);
        }
    }
    // Deterministic.
    assert_eq!(pairs, antipodal_pairs(&m, &prm).unwrap());
    // Too narrow an opening: none.
    let narrow = AntipodalParams {
        max_width: 0.05,
        ..prm
    };
    assert!(antipodal_pairs(&m, &narrow).unwrap().is_empty());
}

#[test]
fn antipodal_pairs_respect_the_friction_cone() {
    // A cone of half-angle 45 degrees at the apex: a line along one slanted side's normal meets
    // the base or the other side obliquely.
    let m = ObjectModel::from_primitive(
        Primitive::Cone {
            radius: 0.03,
            length: 0.03,
        },
        MassSpec::Mass(0.1),
    )
    .unwrap();
    let base = AntipodalParams {
        samples: 300,
        cone_half_angle: 0.0,
        min_width: 0.0,
        max_width: 0.1,
        min_distance: 0.0,
    };
    let strict = antipodal_pairs(&m, &base).unwrap();
    let loose = antipodal_pairs(
        &m,
        &AntipodalParams {
            cone_half_angle: 50.0 * DEG,
            ..base
        },
    )
    .unwrap();
    assert!(loose.len() > strict.len());
    for p in &loose {
        assert!(p.angle1 <= 50.0 * DEG + 1e-9 && p.angle2 <= 50.0 * DEG + 1e-9);
    }
    // A slanted side against the base meets it at 45 degrees: in the loose cone only.
    assert!(loose.iter().any(|p| (p.angle2 - 45.0 * DEG).abs() < 1e-6));
    assert!(!strict.iter().any(|p| (p.angle2 - 45.0 * DEG).abs() < 1e-6));
}

#[test]
fn antipodal_pairs_on_an_open_mesh_from_file() {
    let m = ObjectModel::from_mesh_file(data("pb_mug.obj"), 1.0, MassSpec::Mass(0.35)).unwrap();
    let prm = AntipodalParams {
        samples: 300,
        cone_half_angle: 0.5f64.atan(),
        min_width: 0.005,
        max_width: 0.085,
        min_distance: 0.0025,
    };
    let pairs = antipodal_pairs(&m, &prm).unwrap();
    assert!(!pairs.is_empty());
    for p in &pairs {
        assert!(p.width >= 0.005 && p.width <= 0.085);
        assert!(p.angle1 <= prm.cone_half_angle + 1e-9 && p.angle2 <= prm.cone_half_angle + 1e-9);
    }
}

#[test]
fn contact_triples_on_a_sphere_point_to_the_centre() {
    let m = ObjectModel::from_primitive(Primitive::Sphere { radius: 0.04 }, MassSpec::Mass(0.1))
        .unwrap();
    let tr = contact_triples(&m, &TripleParams::default()).unwrap();
    assert_eq!(tr.len(), 3 * 3 * 4);
    for t in &tr {
        for c in &t.contacts {
            assert!((c.point.coords.norm() - 0.04).abs() < 1e-9);
            assert!((c.inward_normal + c.point.coords / 0.04).norm() < 1e-9);
        }
        let [a, b, c] = t.contacts;
        let (da, db, dc) = (a.point - t.centre, b.point - t.centre, c.point - t.centre);
        let cos = |u: Vector3<f64>, v: Vector3<f64>| u.dot(&v) / (u.norm() * v.norm());
        assert!((cos(da, db) + 0.5).abs() < 1e-9 && (cos(db, dc) + 0.5).abs() < 1e-9);
    }
    // A box: rays hit flat faces, and grazing contacts (60 degrees off at the corners of a
    // square cross-section) are dropped only beyond the incidence limit.
    let b = box_model([0.05, 0.05, 0.1]);
    let strict = TripleParams {
        max_incidence: 10.0 * DEG,
        ..TripleParams::default()
    };
    let all = contact_triples(&b, &TripleParams::default()).unwrap();
    let some = contact_triples(&b, &strict).unwrap();
    assert!(some.len() < all.len());
}

#[test]
fn fingers_on_the_faces_do_not_interfere_but_a_short_finger_does() {
    let b = box_model([0.05, 0.05, 0.1]);
    let f = b.facets(1.0 * DEG);
    let pairs = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.5)).unwrap();
    let p = &pairs[0];
    let com = b.mass_properties().centre_of_mass;
    let g = p.grip_point(&com, jaw().pad_margin()).unwrap();
    let pose = |va: Vector3<f64>, opening: f64| GripPose {
        point: g.point,
        approach: va,
        closing: p.closing,
        opening,
    };
    // Find a side approach (perpendicular to z) and the top approach among the directions.
    let dirs = approach_directions(&p.closing, &-Vector3::z(), 4).unwrap();
    let top = dirs[0];
    let side = dirs[1];
    assert!(top.z < -0.999 && side.z.abs() < 1e-12);
    // From the side the 50 mm fingers reach the middle of the 50 mm box: clear.
    assert!(
        interference(&b, &jaw(), &pose(side, p.width), 1e-4)
            .unwrap()
            .is_empty()
    );
    // From the top the box is 100 mm tall: the palm hits it.
    let hits = interference(&b, &jaw(), &pose(top, p.width), 1e-4).unwrap();
    assert_eq!(hits.len(), 1);
    assert_eq!(hits[0].part, GripperPart::Palm);
    assert!((hits[0].depth - 0.01).abs() < 1e-6);
    // Closed narrower than the box: both fingers are inside it.
    let hits = interference(&b, &jaw(), &pose(side, 0.5 * p.width), 0.0).unwrap();
    let parts: Vec<_> = hits.iter().map(|h| h.part).collect();
    assert_eq!(parts, vec![GripperPart::FingerA, GripperPart::FingerB]);
    let bad = GripPose {
        approach: p.closing,
        ..pose(side, p.width)
    };
    assert!(interference(&b, &jaw(), &bad, 0.0).is_err());
}

#[test]
fn approach_sweep_reports_the_first_obstacle() {
    // A 50 x 50 x 100 mm box standing on a table at z = -0.05, gripped across y at its centre.
    let b = box_model([0.05, 0.05, 0.1]);
    let f = b.facets(1.0 * DEG);
    let p = face_pairs(&f, &FacePairParams::for_gripper(0.085, 0.5)).unwrap()[0].clone();
    let g = p
        .grip_point(&b.mass_properties().centre_of_mass, 0.01)
        .unwrap();
    let grip = |va: Vector3<f64>| GripPose {
        point: g.point,
        approach: va,
        closing: p.closing,
        opening: p.width,
    };
    let sweep = SweepParams {
        standoff: 0.1,
        approach_clearance: 0.01,
    };
    let mut scene = Scene {
        support_height: Some(-0.05),
        obstacles: vec![],
    };
    let id = Isometry3::identity();
    // From the side (-x), nothing in the way.
    let from_px = -Vector3::x();
    let side_closing_ok = p.closing.dot(&from_px).abs() < 1e-12;
    assert!(side_closing_ok);
    assert_eq!(
        sweep_approach(&scene, &b, &id, &jaw(), &grip(from_px), &sweep).unwrap(),
        SweepOutcome::Clear
    );
    // A wall 30 mm beyond the box's +x face.
    scene.obstacles.push(
        Obstacle::cuboid(
            "wall",
            [0.01, 0.2, 0.2],
            Isometry3::translation(0.06, 0.0, 0.0),
        )
        .unwrap(),
    );
    match sweep_approach(&scene, &b, &id, &jaw(), &grip(from_px), &sweep).unwrap() {
        SweepOutcome::Hit {
            target: SweepTarget::Obstacle { index: 0, name },
            distance,
            ..
        } => {
            assert_eq!(name, "wall");
            // The fingertips start at x = 0.1 - 0.01 and meet the wall's face at x = 0.065.
            assert!((distance - 0.025).abs() < 1e-6, "{distance}");
        }
        other => panic!("{other:?}"),
    }
    // From below: through the table.
    match sweep_approach(&scene, &b, &id, &jaw(), &grip(Vector3::z()), &sweep).unwrap() {
        SweepOutcome::Hit {
            target: SweepTarget::Support,
            ..
        } => {}
        other => panic!("{other:?}"),
    }
    // From above: at the grip pose the palm's face would be 40 mm above the grip point, but the
    // box's top is 50 mm above it, so the palm meets it 10 mm short of the 100 mm standoff (the
    // open fingers clear the faces).
    match sweep_approach(&scene, &b, &id, &jaw(), &grip(-Vector3::z()), &sweep).unwrap() {
        SweepOutcome::Hit {
            target: SweepTarget::Object,
            part: GripperPart::Palm,
            distance,
        } => assert!((distance - 0.09).abs() < 1e-6, "{distance}"),
        other => panic!("{other:?}"),
    }
    // The same scene with the object moved: the sweep follows the object pose.
    let moved = Isometry3::translation(0.0, 0.0, 0.5);
    let up = Scene {
        support_height: Some(0.45),
        obstacles: vec![],
    };
    assert_eq!(
        sweep_approach(&up, &b, &moved, &jaw(), &grip(from_px), &sweep).unwrap(),
        SweepOutcome::Clear
    );
}

fn rigid_motion() -> impl Strategy<Value = Isometry3<f64>> {
    (
        -1.0..1.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
        0.0..PI,
        -0.5..0.5f64,
        -0.5..0.5f64,
    )
        .prop_filter("axis", |(x, y, z, ..)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z, a, tx, ty)| {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(x, y, z));
            Isometry3::from_parts(
                Translation3::new(tx, ty, 0.1),
                UnitQuaternion::from_axis_angle(&axis, a),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn face_pairs_are_invariant_under_rigid_motion(iso in rigid_motion()) {
        let (v, t) = grid_box([0.07, 0.05, 0.03], 2);
        let moved_v: Vec<_> = v.iter().map(|p| iso * p).collect();
        let base = ObjectModel::from_raw(v, t.clone(), 1.0, MassSpec::Mass(0.2)).unwrap();
        let moved = ObjectModel::from_raw(moved_v, t, 1.0, MassSpec::Mass(0.2)).unwrap();
        let prm = FacePairParams::for_gripper(0.085, 0.5);
        let a = face_pairs(&base.facets(DEG), &prm).unwrap();
        let b = face_pairs(&moved.facets(DEG), &prm).unwrap();
        prop_assert_eq!(a.len(), 3);
        prop_assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            prop_assert!((x.width - y.width).abs() < 1e-9);
            prop_assert!((x.overlap_area - y.overlap_area).abs() < 1e-9);
            prop_assert!((iso * x.overlap_centroid - y.overlap_centroid).norm() < 1e-9);
            prop_assert!((iso * x.closing - y.closing).norm() < 1e-9 || (iso * x.closing + y.closing).norm() < 1e-9);
        }
    }
}
