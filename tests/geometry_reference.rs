//! Checks on the shared reference meshes (YCB objects, trimesh CAD parts). They live outside the
//! repository; each test skips with a printed reason when the folder is absent.

use std::path::PathBuf;

use prehensile::geometry::*;

fn reference(name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/meshes/reference")
        .join(name);
    if p.exists() {
        return Some(p);
    }
    eprintln!(
        "skipped: reference mesh {name} not found (../shared/data/meshes/reference is absent)"
    );
    None
}

fn load(name: &str, scale: f64) -> Option<ObjectModel> {
    let p = reference(name)?;
    Some(ObjectModel::from_mesh_file(&p, scale, MassSpec::Mass(0.4)).unwrap())
}

#[test]
fn ycb_cracker_box_is_a_closed_box_with_parallel_faces() {
    let Some(m) = load("ycb_CrackerBox.obj", 1.0) else {
        return;
    };
    let f = m.facts();
    assert!(f.watertight && f.bodies == 1, "{:?}", f.warnings);
    assert_eq!(f.class, ShapeClass::Box, "{f:?}");
    // MANIFEST: 0.07173 x 0.164 x 0.2135 m (axis-aligned box).
    for (e, want) in f.extents.iter().zip([0.2135, 0.164, 0.07173]) {
        assert!((e - want).abs() < 0.005, "{:?}", f.extents);
    }
    let facets = m.facets(3f64.to_radians());
    let mut prm = FacePairParams::for_gripper(0.085, 0.5);
    prm.min_facet_area = 1e-5;
    let pairs = face_pairs(&facets, &prm).unwrap();
    let best = &pairs[0];
    assert!((best.width - 0.07).abs() < 0.006, "{}", best.width);
    assert!(best.overlap_area > 0.005);
}

#[test]
fn ycb_cracker_box_scan_has_its_six_sides_and_rests_on_a_large_one() {
    let Some(m) = load("ycb_CrackerBox.obj", 1.0) else {
        return;
    };
    // The scan's sides are fans of triangles whose normals scatter by up to 15 degrees: the
    // exact rule at 1 degree finds no face bigger than 50 cm^2 on a 164 x 213 mm side.
    let exact = facets(m.mesh(), 1f64.to_radians());
    assert!(exact[0].area < 0.006, "{}", exact[0].area);
    let f = m.facets(1f64.to_radians());
    let big: Vec<&Facet> = f.iter().filter(|f| f.area > 0.003).collect();
    assert_eq!(
        big.len(),
        6,
        "{:?}",
        f.iter().take(10).map(|f| f.area).collect::<Vec<_>>()
    );
    // Largest first, two of each: 164 x 213, 71 x 213 and 71 x 164 mm, less the rounded edges
    // (70 to 95% of the box's side).
    let e = m.facts().extents;
    let sides = [e[0] * e[1], e[0] * e[2], e[1] * e[2]];
    for (i, f) in big.iter().enumerate() {
        let want = sides[i / 2];
        assert!(
            f.area > 0.7 * want && f.area < 1.02 * want,
            "facet {i}: {} of {want} m^2",
            f.area
        );
    }
    // It rests on a large side two times in three or more.
    let poses = m.resting_poses().unwrap();
    let total: f64 = poses.iter().map(|p| p.probability).sum();
    assert!((total - 1.0).abs() < 1e-9);
    let thin = m.oriented_box().axes[2];
    let on_large: f64 = poses
        .iter()
        .filter(|p| nalgebra::Vector3::from(p.normal).dot(&thin).abs() > 0.99)
        .map(|p| p.probability)
        .sum();
    assert!(on_large > 0.65, "{poses:?}");
}

#[test]
fn ycb_round_objects_classify_as_round() {
    if let Some(m) = load("ycb_TomatoSoupCan.obj", 1.0) {
        let f = m.facts();
        assert_eq!(f.class, ShapeClass::Cylinder, "{f:?}");
        assert!((f.diameter.unwrap() - 0.0675).abs() < 0.003);
    }
    if let Some(m) = load("ycb_TennisBall_vhacd.obj", 1.0) {
        assert_eq!(m.facts().class, ShapeClass::Sphere);
    }
    if let Some(m) = load("ycb_Banana.obj", 1.0) {
        assert_eq!(m.facts().class, ShapeClass::Irregular);
    }
}

#[test]
fn trimesh_parts_load_with_their_problems_reported() {
    if let Some(m) = load("trimesh_teapot.stl", 0.001) {
        assert!(!m.facts().watertight);
        assert_eq!(m.mass_properties().source, MassSource::ConvexHull);
    }
    if let Some(m) = load("trimesh_busted.STL", 0.001) {
        // Binary STL whose header starts with "solid": read as binary, 3878 triangles in.
        assert_eq!(m.mesh().report().input_triangles, 3878);
    }
    if let Some(m) = load("trimesh_plate_holes.STL", 0.001) {
        let f = m.facts();
        assert_eq!(f.class, ShapeClass::ThinPlate, "{f:?}");
        // The plate's faces have holes: the largest facet has inner loops.
        let facets = m.facets(1f64.to_radians());
        assert!(facets[0].loops.len() > 1);
    }
    if let Some(p) = reference("trimesh_plate_holes.STL") {
        // Millimetres loaded as metres: a 305 m plate, with the right hint.
        let m = ObjectModel::from_mesh_file(&p, 1.0, MassSpec::Mass(1.0)).unwrap();
        assert!(
            m.facts().warnings.iter().any(|w| w.contains("scale 1 mm")),
            "{:?}",
            m.facts().warnings
        );
    }
}
