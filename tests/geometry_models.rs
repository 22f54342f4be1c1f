//! Object models: primitives against closed forms, meshes of primitives against the primitives,
//! the shape classifier, and rigid-motion invariance.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};
use prehensile::geometry::*;
use proptest::prelude::*;

#[path = "support/grid_box.rs"]
mod generated;
use generated::grid_box;

fn data(name: &str) -> String {
    format!("{}/tests/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

fn assert_close(what: &str, got: f64, want: f64, rel: f64) {
    assert!(close(got, want, rel), "{what}: got {got}, want {want}");
}

fn sorted_eigen(m: &Matrix3<f64>) -> [f64; 3] {
    let e = SymmetricEigen::new(*m);
    let mut v = [e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]];
    v.sort_by(|a, b| a.total_cmp(b));
    v
}

/// A cylinder along z with `n` segments, caps as fans.
fn cylinder_mesh(r: f64, len: f64, n: usize) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut v = vec![
        Point3::new(0.0, 0.0, -len / 2.0),
        Point3::new(0.0, 0.0, len / 2.0),
    ];
    for z in [-len / 2.0, len / 2.0] {
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            v.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    let n32 = n as u32;
    let lo = |i: u32| 2 + i % n32;
    let hi = |i: u32| 2 + n32 + i % n32;
    let mut t = Vec::new();
    for i in 0..n32 {
        t.push([0, lo(i + 1), lo(i)]);
        t.push([1, hi(i), hi(i + 1)]);
        t.push([lo(i), lo(i + 1), hi(i + 1)]);
        t.push([lo(i), hi(i + 1), hi(i)]);
    }
    (v, t)
}

#[test]
fn primitive_volumes_and_inertia_match_closed_forms() {
    let m = 2.0;
    let cases: Vec<(Primitive, f64, [f64; 3], f64)> = vec![
        // (primitive, volume, principal moments about the COM (x, y, z), COM z)
        (
            Primitive::Box {
                size: [0.1, 0.2, 0.3],
            },
            0.006,
            [
                m * (0.04 + 0.09) / 12.0,
                m * (0.01 + 0.09) / 12.0,
                m * (0.01 + 0.04) / 12.0,
            ],
            0.0,
        ),
        (
            Primitive::Cylinder {
                radius: 0.05,
                length: 0.2,
            },
            PI * 0.0025 * 0.2,
            [
                m * (3.0 * 0.0025 + 0.04) / 12.0,
                m * (3.0 * 0.0025 + 0.04) / 12.0,
                m * 0.0025 / 2.0,
            ],
            0.0,
        ),
        (
            Primitive::Sphere { radius: 0.04 },
            4.0 / 3.0 * PI * 0.04f64.powi(3),
            [0.4 * m * 0.0016; 3],
            0.0,
        ),
        (
            Primitive::Cone {
                radius: 0.05,
                length: 0.12,
            },
            PI * 0.0025 * 0.12 / 3.0,
            [
                m * (3.0 / 20.0 * 0.0025 + 3.0 / 80.0 * 0.0144),
                m * (3.0 / 20.0 * 0.0025 + 3.0 / 80.0 * 0.0144),
                0.3 * m * 0.0025,
            ],
            -0.03,
        ),
    ];
    for (p, vol, moments, com_z) in cases {
        let model = ObjectModel::from_primitive(p, MassSpec::Mass(m)).unwrap();
        let mp = model.mass_properties();
        assert_close("volume", mp.volume, vol, 1e-12);
        assert_close("mass", mp.mass, m, 1e-12);
        assert_close("density", mp.density, m / vol, 1e-12);
        assert!((mp.centre_of_mass.z - com_z).abs() < 1e-12, "{p:?} COM");
        for (k, want) in moments.iter().enumerate() {
            assert_close("moment", mp.inertia[(k, k)], *want, 1e-12);
        }
        assert_eq!(mp.source, MassSource::Primitive);
    }
}

#[test]
fn capsule_mass_properties_match_a_fine_mesh() {
    // No closed form in DOMAIN.md: compare the formula with the tessellation's integrals, which
    // converge to it (16 stacks per cap, 64 segments: volume within 0.5%).
    let p = Primitive::Capsule {
        radius: 0.02,
        length: 0.12,
    };
    let exact = ObjectModel::from_primitive(p, MassSpec::Density(1000.0)).unwrap();
    let (v, t) = p.tessellate();
    let mesh = ObjectModel::from_raw(v, t, 1.0, MassSpec::Density(1000.0)).unwrap();
    let (a, b) = (exact.mass_properties(), mesh.mass_properties());
    assert_close("capsule volume", b.volume, a.volume, 5e-3);
    assert_close(
        "cylinder part + two hemispheres",
        a.volume,
        PI * 0.0004 * 0.08 + 4.0 / 3.0 * PI * 0.02f64.powi(3),
        1e-12,
    );
    for k in 0..3 {
        assert_close(
            "capsule inertia",
            b.inertia[(k, k)],
            a.inertia[(k, k)],
            1.5e-2,
        );
    }
}

#[test]
fn meshes_of_primitives_match_the_primitives() {
    let spec = MassSpec::Density(1000.0);
    // Box: exact for any subdivision.
    let (v, t) = grid_box([0.1, 0.2, 0.3], 3);
    let mesh = ObjectModel::from_raw(v, t, 1.0, spec).unwrap();
    let prim = ObjectModel::from_primitive(
        Primitive::Box {
            size: [0.1, 0.2, 0.3],
        },
        spec,
    )
    .unwrap();
    let (a, b) = (prim.mass_properties(), mesh.mass_properties());
    assert_eq!(b.source, MassSource::ClosedMesh);
    assert_close("box volume", b.volume, a.volume, 1e-9);
    assert!(b.centre_of_mass.coords.norm() < 1e-12);
    for i in 0..3 {
        for j in 0..3 {
            assert!((b.inertia[(i, j)] - a.inertia[(i, j)]).abs() < 1e-12 * a.mass);
        }
    }
    // Cylinder of 512 segments: the polygon's area is within 1e-4 of the circle's.
    let (v, t) = cylinder_mesh(0.03, 0.1, 512);
    let mesh = ObjectModel::from_raw(v, t, 1.0, spec).unwrap();
    let prim = ObjectModel::from_primitive(
        Primitive::Cylinder {
            radius: 0.03,
            length: 0.1,
        },
        spec,
    )
    .unwrap();
    let (a, b) = (prim.mass_properties(), mesh.mass_properties());
    assert_close("cylinder volume", b.volume, a.volume, 1e-4);
    for k in 0..3 {
        assert_close(
            "cylinder inertia",
            b.inertia[(k, k)],
            a.inertia[(k, k)],
            3e-4,
        );
    }
    assert_eq!(mesh.facts().class, ShapeClass::Cylinder);
}

#[test]
fn jenga_mesh_scaled_is_a_unit_cube_then_a_box() {
    let m = ObjectModel::from_mesh_file(data("pb_jenga.obj"), 0.05, MassSpec::Mass(0.1)).unwrap();
    let f = m.facts();
    assert!(f.watertight);
    assert_eq!(f.bodies, 1);
    assert_close("volume", f.volume, 0.05f64.powi(3), 1e-9);
    for e in f.extents {
        assert_close("extent", e, 0.05, 1e-9);
    }
    assert_eq!(f.class, ShapeClass::Box);
    // I = m a^2 / 6 for a cube.
    for mo in f.principal_moments {
        assert_close("cube moment", mo, 0.1 * 0.0025 / 6.0, 1e-9);
    }
}

#[test]
fn domino_mesh_matches_its_box() {
    let m = ObjectModel::from_mesh_file(data("pb_domino.obj"), 1.0, MassSpec::Mass(0.02)).unwrap();
    let f = m.facts();
    assert!(f.watertight, "{:?}", f.warnings);
    let want = [0.0508, 0.0254, 0.00635];
    for (e, w) in f.extents.iter().zip(want) {
        assert_close("domino extent", *e, w, 1e-3);
    }
    assert_close("domino volume", f.volume, want.iter().product(), 1e-2);
    assert_eq!(f.class, ShapeClass::Box);
}

#[test]
fn classifier_on_primitive_dimensions() {
    let spec = MassSpec::Density(1000.0);
    let class = |p: Primitive| ObjectModel::from_primitive(p, spec).unwrap().facts();
    let cases = [
        (
            Primitive::Box {
                size: [0.1, 0.2, 0.3],
            },
            ShapeClass::Box,
        ),
        (
            Primitive::Box {
                size: [0.2, 0.2, 0.01],
            },
            ShapeClass::ThinPlate,
        ),
        (
            Primitive::Box {
                size: [0.3, 0.03, 0.03],
            },
            ShapeClass::Bar,
        ),
        // The brief's example: 100 mm across, 5 mm long.
        (
            Primitive::Cylinder {
                radius: 0.05,
                length: 0.005,
            },
            ShapeClass::Disk,
        ),
        (
            Primitive::Cylinder {
                radius: 0.016,
                length: 0.25,
            },
            ShapeClass::Cylinder,
        ),
        (Primitive::Sphere { radius: 0.03 }, ShapeClass::Sphere),
        (
            Primitive::Capsule {
                radius: 0.02,
                length: 0.2,
            },
            ShapeClass::Cylinder,
        ),
        (
            Primitive::Cone {
                radius: 0.03,
                length: 0.1,
            },
            ShapeClass::Irregular,
        ),
    ];
    for (p, want) in cases {
        let f = class(p);
        assert_eq!(f.class, want, "{p:?}: {:?} {:?}", f.score, f.runner_up);
        assert!(f.score > 0.5 && f.score <= 1.0, "{p:?} score {}", f.score);
        assert_eq!(f.runner_up.len(), 6);
        assert!(f.runner_up.windows(2).all(|w| w[0].score >= w[1].score));
        assert!(f.runner_up.iter().all(|r| r.score <= f.score));
    }
    let disk = class(Primitive::Cylinder {
        radius: 0.05,
        length: 0.005,
    });
    assert_close("disk diameter", disk.diameter.unwrap(), 0.1, 1e-9);
    assert_close("disk thickness", disk.thickness, 0.005, 1e-12);
    let rod = class(Primitive::Cylinder {
        radius: 0.016,
        length: 0.25,
    });
    assert_close("rod diameter", rod.diameter.unwrap(), 0.032, 1e-9);
    assert_close("rod length", rod.length, 0.25, 1e-12);
    assert!(
        class(Primitive::Box {
            size: [0.1, 0.2, 0.3]
        })
        .diameter
        .is_none()
    );
}

#[test]
fn facts_of_a_box_are_plain_and_ordered() {
    let m = ObjectModel::from_primitive(
        Primitive::Box {
            size: [0.04, 0.2, 0.1],
        },
        MassSpec::Mass(0.5),
    )
    .unwrap();
    let f = m.facts();
    assert_eq!(f.extents, [0.2, 0.1, 0.04]);
    assert_eq!((f.length, f.width, f.thickness), (0.2, 0.1, 0.04));
    assert_eq!(f.principal_axes[0], [0.0, 1.0, 0.0]);
    assert_eq!(f.principal_axes[1], [0.0, 0.0, 1.0]);
    assert_eq!(f.principal_axes[2], [1.0, 0.0, 0.0]);
    // I about the longest axis involves the other two sides.
    assert_close(
        "moment",
        f.principal_moments[0],
        0.5 * (0.01 + 0.0016) / 12.0,
        1e-12,
    );
    let json = serde_json::to_value(&f).unwrap();
    assert_eq!(json["class"], "box");
    assert_eq!(json["mass_source"], "primitive");
    assert_eq!(json["source"]["kind"], "primitive");
    assert!(f.warnings.is_empty());
    let unspecified =
        ObjectModel::from_primitive(Primitive::Sphere { radius: 0.1 }, MassSpec::Unspecified)
            .unwrap();
    assert_eq!(unspecified.facts().density, 1000.0);
    assert_eq!(unspecified.facts().warnings.len(), 1);
}

#[test]
fn invalid_primitives_and_mass_specs_are_errors() {
    let spec = MassSpec::Mass(1.0);
    for p in [
        Primitive::Box {
            size: [0.1, 0.0, 0.1],
        },
        Primitive::Sphere { radius: f64::NAN },
        Primitive::Cylinder {
            radius: -1.0,
            length: 0.1,
        },
        Primitive::Cone {
            radius: 0.1,
            length: f64::INFINITY,
        },
    ] {
        let e = ObjectModel::from_primitive(p, spec).unwrap_err();
        assert!(
            matches!(e, GeometryError::InvalidDimension { .. }),
            "{p:?}: {e}"
        );
    }
    let e = ObjectModel::from_primitive(
        Primitive::Capsule {
            radius: 0.1,
            length: 0.1,
        },
        spec,
    )
    .unwrap_err();
    assert!(matches!(e, GeometryError::CapsuleTooShort { .. }));
    let cube = Primitive::Box { size: [0.1; 3] };
    let e = ObjectModel::from_primitive(cube, MassSpec::Mass(0.0)).unwrap_err();
    assert!(matches!(e, GeometryError::InvalidMass(_)));
    let e = ObjectModel::from_primitive(
        cube,
        MassSpec::MassAndDensity {
            mass: 1.0,
            density: 7800.0,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("disagree"), "{e}");
    let ok = ObjectModel::from_primitive(
        cube,
        MassSpec::MassAndDensity {
            mass: 1.0,
            density: 1000.0,
        },
    )
    .unwrap();
    assert_eq!(ok.mass_properties().mass, 1.0);
}

fn rigid_motion() -> impl Strategy<Value = Isometry3<f64>> {
    (
        -1.0..1.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
        0.0..PI,
        -0.5..0.5f64,
        -0.5..0.5f64,
        -0.5..0.5f64,
    )
        .prop_filter("axis", |(x, y, z, ..)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z, a, tx, ty, tz)| {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(x, y, z));
            Isometry3::from_parts(
                Translation3::new(tx, ty, tz),
                UnitQuaternion::from_axis_angle(&axis, a),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn mass_properties_are_invariant_under_rigid_motion(iso in rigid_motion()) {
        let (v, t) = grid_box([0.08, 0.05, 0.02], 2);
        let base = ObjectModel::from_raw(v.clone(), t.clone(), 1.0, MassSpec::Mass(0.3)).unwrap();
        let moved_v: Vec<_> = v.iter().map(|p| iso * p).collect();
        let moved = ObjectModel::from_raw(moved_v, t, 1.0, MassSpec::Mass(0.3)).unwrap();
        let (a, b) = (base.mass_properties(), moved.mass_properties());
        prop_assert!(close(a.volume, b.volume, 1e-9));
        let (ea, eb) = (sorted_eigen(&a.inertia), sorted_eigen(&b.inertia));
        for k in 0..3 {
            prop_assert!(close(ea[k], eb[k], 1e-7), "{ea:?} {eb:?}");
        }
        prop_assert!(((iso * a.centre_of_mass) - b.centre_of_mass).norm() < 1e-9);
        let (fa, fb) = (base.facts(), moved.facts());
        for k in 0..3 {
            prop_assert!(close(fa.extents[k], fb.extents[k], 1e-7), "{:?} {:?}", fa.extents, fb.extents);
        }
        prop_assert_eq!(fa.class, fb.class);
    }
}
