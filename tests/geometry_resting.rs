//! Resting poses against closed forms (a box's faces by the solid angle they subtend at its
//! centre), their invariance under a rigid motion of the mesh, and the scan rule of facet
//! growing on a noisy generated box.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use prehensile::geometry::*;

#[path = "support/grid_box.rs"]
mod generated;

/// Solid angle of an a x b rectangle seen from a point at distance d on its axis.
fn rectangle_solid_angle(a: f64, b: f64, d: f64) -> f64 {
    4.0 * (a * b / ((a * a + 4.0 * d * d) * (b * b + 4.0 * d * d)).sqrt()).asin()
}

fn box_model(size: [f64; 3]) -> ObjectModel {
    ObjectModel::from_primitive(Primitive::Box { size }, MassSpec::Mass(0.4)).unwrap()
}

#[test]
fn a_box_rests_on_its_six_faces_by_their_solid_angles() {
    let size = [0.06, 0.08, 0.15];
    let poses = box_model(size).resting_poses().unwrap();
    assert_eq!(poses.len(), 6);
    let total: f64 = poses.iter().map(|p| p.probability).sum();
    assert!((total - 1.0).abs() < 1e-12, "{total}");
    for p in &poses {
        // The axis k the face is normal to; the face spans the other two.
        let k = (0..3).find(|&k| p.normal[k].abs() > 0.999).unwrap();
        let (a, b) = (size[(k + 1) % 3], size[(k + 2) % 3]);
        let want = rectangle_solid_angle(a, b, size[k] / 2.0) / (4.0 * std::f64::consts::PI);
        assert!((p.probability - want).abs() < 1e-9, "{p:?} want {want}");
        // Every face of a box is stable: nothing tips onto another.
        assert!((p.own_share - p.probability).abs() < 1e-12);
        assert!((p.centre_height - size[k] / 2.0).abs() < 1e-12);
        assert!((p.area - a * b).abs() < 1e-12);
    }
    // A long box lies on its large faces (80 x 150 mm) most often.
    assert!(poses[0].normal[0].abs() > 0.999 && poses[1].normal[0].abs() > 0.999);
    assert!(poses[0].probability > poses[2].probability);
    assert!(poses[2].probability > poses[4].probability);
}

#[test]
fn a_cube_lands_on_each_face_one_time_in_six() {
    let poses = box_model([0.05; 3]).resting_poses().unwrap();
    assert_eq!(poses.len(), 6);
    for p in &poses {
        assert!((p.probability - 1.0 / 6.0).abs() < 1e-12, "{p:?}");
    }
    // Ties go to the smallest turn: the cube as given, on its -z face.
    assert_eq!(poses[0].normal, [0.0, 0.0, -1.0]);
    assert!(poses[0].transform.rotation.angle() < 1e-12);
}

#[test]
fn each_pose_sets_its_face_on_the_support_with_the_centre_above_it() {
    let m = box_model([0.06, 0.08, 0.15]);
    for p in m.resting_poses().unwrap() {
        let rested = m.transformed(&p.transform);
        let (lo, _) = rested.mesh().bounds();
        assert!(lo.z.abs() < 1e-12, "{}", lo.z);
        let c = rested.mass_properties().centre_of_mass;
        assert!((c.z - p.centre_height).abs() < 1e-12);
        assert!(c.x.abs() < 1e-12 && c.y.abs() < 1e-12, "{c:?}");
        // The face's normal now points down.
        let n = p.transform.rotation * Vector3::from(p.normal);
        assert!((n + Vector3::z()).norm() < 1e-12);
        // rpy and at rebuild the same motion, as `pose rpy(...)` does.
        let ([r, pi, y], at) = p.rpy_at();
        let again = Isometry3::from_parts(
            Translation3::new(at[0], at[1], at[2]),
            UnitQuaternion::from_euler_angles(r, pi, y),
        );
        assert!((again.to_homogeneous() - p.transform.to_homogeneous()).norm() < 1e-12);
    }
}

#[test]
fn an_unstable_face_passes_its_share_to_the_face_it_tips_onto() {
    // A leaning block: a 20 mm base whose top is 60 mm further along x, 50 mm up, 30 mm deep.
    // Its centre of mass (x = 40 mm) is beyond the base's edge (x = 20 mm): it cannot stand on
    // its base (nor on its top), and tips onto a slanted side.
    let (a, l, h, w) = (0.02, 0.06, 0.05, 0.03);
    let v = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(a, 0.0, 0.0),
        Point3::new(a, w, 0.0),
        Point3::new(0.0, w, 0.0),
        Point3::new(l, 0.0, h),
        Point3::new(l + a, 0.0, h),
        Point3::new(l + a, w, h),
        Point3::new(l, w, h),
    ];
    let quads = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [3, 7, 6, 2],
        [0, 4, 7, 3],
        [1, 2, 6, 5],
    ];
    let t: Vec<[u32; 3]> = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    let m = ObjectModel::from_raw(v, t, 1.0, MassSpec::Mass(0.1)).unwrap();
    let c = m.mass_properties().centre_of_mass;
    assert!((c.x - 0.04).abs() < 1e-9, "{c:?}");
    let poses = m.resting_poses().unwrap();
    let total: f64 = poses.iter().map(|p| p.probability).sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
    assert!(
        poses.iter().all(|p| p.normal[2].abs() < 0.999),
        "neither base nor top is stable: {poses:?}"
    );
    // The base's and the top's shares went to the faces they tip onto.
    let gained: f64 = poses.iter().map(|p| p.probability - p.own_share).sum();
    assert!(gained > 0.02, "{poses:?}");
    // The two slanted sides and the two parallelogram ends.
    let normals: Vec<[f64; 3]> = poses.iter().map(|p| p.normal).collect();
    assert_eq!(poses.len(), 4, "{normals:?}");
}

#[test]
fn probabilities_do_not_depend_on_where_the_mesh_is() {
    let (v, t) = generated::grid_box([0.03, 0.07, 0.12], 4);
    let base = ObjectModel::from_raw(v, t, 1.0, MassSpec::Mass(0.3)).unwrap();
    let iso = Isometry3::from_parts(
        Translation3::new(0.3, -0.2, 0.05),
        UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3),
    );
    let moved = base.transformed(&iso);
    let a = base.resting_poses().unwrap();
    let b = moved.resting_poses().unwrap();
    assert_eq!(a.len(), b.len());
    let mut pa: Vec<f64> = a.iter().map(|p| p.probability).collect();
    let mut pb: Vec<f64> = b.iter().map(|p| p.probability).collect();
    pa.sort_by(f64::total_cmp);
    pb.sort_by(f64::total_cmp);
    for (x, y) in pa.iter().zip(&pb) {
        assert!((x - y).abs() < 1e-9, "{pa:?} vs {pb:?}");
    }
    // The most probable face is the same face, turned with the mesh.
    let n = iso.rotation * Vector3::from(a[0].normal);
    let m = Vector3::from(b[0].normal);
    assert!(
        (n - m).norm() < 1e-9 || (n + m).norm() < 1e-9,
        "{n:?} vs {m:?}"
    );
}

/// The grid box with every vertex moved by a deterministic pseudo-random amount up to `noise`
/// along each axis (a scan's jitter).
fn jittered_box(size: [f64; 3], n: usize, noise: f64, seed: u64) -> ObjectModel {
    let (mut v, t) = generated::grid_box(size, n);
    let mut state = seed;
    let mut next = || {
        // xorshift64*: reproducible on every platform.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let r = state.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (r >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for p in &mut v {
        *p += Vector3::new(next(), next(), next()) * noise;
    }
    ObjectModel::from_raw(v, t, 1.0, MassSpec::Mass(0.4)).unwrap()
}

#[test]
fn a_noisy_box_still_has_six_faces() {
    let size = [0.07, 0.16, 0.21];
    // Jitter up to 1 mm on cells of 3 to 9 mm: normals scattered by up to about 20 degrees.
    for (noise, seed) in [(0.0002, 1), (0.0005, 2), (0.001, 3)] {
        let m = jittered_box(size, 24, noise, seed);
        assert!(
            rough_share(m.mesh()) >= SCAN_ROUGH_SHARE,
            "noise {noise}: {}",
            rough_share(m.mesh())
        );
        // The exact rule alone breaks the sides into hundreds of pieces...
        let exact = facets(m.mesh(), 1f64.to_radians());
        assert!(exact.len() > 100, "noise {noise}: {}", exact.len());
        // ... the model's facets (the scan rule) are the six sides.
        let f = m.facets(1f64.to_radians());
        let big: Vec<&Facet> = f.iter().filter(|f| f.area > 0.002).collect();
        assert_eq!(
            big.len(),
            6,
            "noise {noise}: {:?}",
            f.iter().map(|f| f.area).collect::<Vec<_>>()
        );
        for k in 0..3 {
            let want = size[(k + 1) % 3] * size[(k + 2) % 3];
            let faces: Vec<&&Facet> = big.iter().filter(|f| f.normal[k].abs() > 0.99).collect();
            assert_eq!(faces.len(), 2, "noise {noise} axis {k}");
            for f in faces {
                assert!(
                    f.area > 0.85 * want && f.area < 1.02 * want,
                    "noise {noise}: {} vs {want}",
                    f.area
                );
            }
        }
    }
}

#[test]
fn smooth_tessellations_are_not_taken_for_scans() {
    for p in [
        Primitive::Cylinder {
            radius: 0.04,
            length: 0.1,
        },
        Primitive::Sphere { radius: 0.03 },
        Primitive::Box {
            size: [0.06, 0.08, 0.15],
        },
    ] {
        let m = ObjectModel::from_primitive(p, MassSpec::Mass(0.2)).unwrap();
        assert!(
            rough_share(m.mesh()) < 0.01,
            "{p:?}: {}",
            rough_share(m.mesh())
        );
        let mesh = ObjectModel::from_mesh(m.mesh().clone(), MassSpec::Mass(0.2)).unwrap();
        assert_eq!(
            mesh.facets(1f64.to_radians()).len(),
            facets(m.mesh(), 1f64.to_radians()).len(),
            "{p:?}"
        );
    }
}
