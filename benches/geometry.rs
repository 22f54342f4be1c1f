//! Speed of the geometry layer: mass properties, facets and face pairs on 16k-triangle meshes
//! (the YCB cracker box when ../shared is present, and generated meshes always), and on
//! primitives.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point3;
use prehensile::geometry::mass::mesh_mass_properties;
use prehensile::geometry::*;

#[path = "../tests/support/grid_box.rs"]
mod generated;

/// A box whose faces are n x n grids of quads: 12 n^2 triangles (n = 37: 16,428).
fn grid_box(size: [f64; 3], n: usize) -> Mesh {
    let (v, t) = generated::grid_box(size, n);
    Mesh::new(v, t).expect("generated box is valid")
}

/// A UV sphere of `stacks` x `slices` (64 x 128: 16,128 triangles).
fn uv_sphere(r: f64, stacks: usize, slices: usize) -> Mesh {
    let mut v = vec![Point3::new(0.0, 0.0, -r)];
    for i in 1..stacks {
        let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / stacks as f64;
        for j in 0..slices {
            let b = std::f64::consts::TAU * j as f64 / slices as f64;
            v.push(Point3::new(
                r * a.cos() * b.cos(),
                r * a.cos() * b.sin(),
                r * a.sin(),
            ));
        }
    }
    v.push(Point3::new(0.0, 0.0, r));
    let top = (v.len() - 1) as u32;
    let ring = |i: usize, j: usize| (1 + (i - 1) * slices + j % slices) as u32;
    let mut t = Vec::new();
    for j in 0..slices {
        t.push([0, ring(1, j + 1), ring(1, j)]);
        t.push([ring(stacks - 1, j), ring(stacks - 1, j + 1), top]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            t.push([ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)]);
            t.push([ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)]);
        }
    }
    Mesh::new(v, t).expect("generated sphere is valid")
}

#[path = "support/reference.rs"]
mod reference;
use reference::cracker_box;

fn pair_params() -> FacePairParams {
    FacePairParams {
        min_facet_area: 1e-5,
        ..FacePairParams::for_gripper(0.085, 0.5)
    }
}

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &Mesh, with_pairs: bool) {
    let spec = MassSpec::Mass(0.4);
    println!("{name}: {} triangles", mesh.triangles().len());
    c.bench_function(&format!("mass_properties/{name}"), |b| {
        b.iter(|| mesh_mass_properties(black_box(mesh), &spec).expect("closed mesh"))
    });
    c.bench_function(&format!("model_from_mesh/{name}"), |b| {
        b.iter(|| ObjectModel::from_mesh(black_box(mesh.clone()), spec).expect("valid"))
    });
    let tol = 3f64.to_radians();
    c.bench_function(&format!("facets/{name}"), |b| {
        b.iter(|| facets(black_box(mesh), tol))
    });
    if with_pairs {
        let f = facets(mesh, tol);
        let prm = pair_params();
        println!(
            "{name}: {} facets, {} face pairs",
            f.len(),
            face_pairs(&f, &prm).map(|p| p.len()).unwrap_or(0)
        );
        c.bench_function(&format!("face_pairs/{name}"), |b| {
            b.iter(|| face_pairs(black_box(&f), &prm).expect("valid parameters"))
        });
    }
}

fn meshes(c: &mut Criterion) {
    match cracker_box() {
        Some(p) => {
            let m = ObjectModel::from_mesh_file(&p, 1.0, MassSpec::Mass(0.4)).expect("loads");
            c.bench_function("load_obj/ycb_cracker_box", |b| {
                b.iter(|| ObjectModel::from_mesh_file(black_box(&p), 1.0, MassSpec::Mass(0.4)))
            });
            bench_mesh(c, "ycb_cracker_box", m.mesh(), true);
        }
        None => println!(
            "skipped ycb_cracker_box: ../shared/data/meshes/reference/ycb_CrackerBox.obj not found"
        ),
    }
    bench_mesh(c, "grid_box_16k", &grid_box([0.07, 0.16, 0.21], 37), true);
    let sphere = uv_sphere(0.03, 64, 128);
    bench_mesh(c, "uv_sphere_16k", &sphere, false);
    let model = ObjectModel::from_mesh(sphere, MassSpec::Mass(0.1)).expect("valid");
    let prm = AntipodalParams {
        samples: 500,
        cone_half_angle: 0.5f64.atan(),
        min_width: 0.0,
        max_width: 0.085,
        min_distance: 0.0025,
    };
    c.bench_function("antipodal_500/uv_sphere_16k", |b| {
        b.iter(|| antipodal_pairs(black_box(&model), &prm).expect("valid"))
    });
}

fn primitives(c: &mut Criterion) {
    let bx = Primitive::Box {
        size: [0.07, 0.16, 0.21],
    };
    let cyl = Primitive::Cylinder {
        radius: 0.034,
        length: 0.1,
    };
    c.bench_function("model_from_primitive/box", |b| {
        b.iter(|| ObjectModel::from_primitive(black_box(bx), MassSpec::Mass(0.4)))
    });
    c.bench_function("model_from_primitive/cylinder", |b| {
        b.iter(|| ObjectModel::from_primitive(black_box(cyl), MassSpec::Mass(0.4)))
    });
    for (name, p) in [("box", bx), ("cylinder", cyl)] {
        let m = ObjectModel::from_primitive(p, MassSpec::Mass(0.4)).expect("valid");
        let f = m.facets(1f64.to_radians());
        let prm = FacePairParams::for_gripper(0.085, 0.5);
        c.bench_function(&format!("facets/{name}"), |b| {
            b.iter(|| m.facets(black_box(1f64.to_radians())))
        });
        c.bench_function(&format!("face_pairs/{name}"), |b| {
            b.iter(|| face_pairs(black_box(&f), &prm).expect("valid"))
        });
    }
    let m = ObjectModel::from_primitive(cyl, MassSpec::Mass(0.4)).expect("valid");
    let prm = AntipodalParams {
        samples: 500,
        cone_half_angle: 0.5f64.atan(),
        min_width: 0.0,
        max_width: 0.085,
        min_distance: 0.0025,
    };
    c.bench_function("antipodal_500/cylinder", |b| {
        b.iter(|| antipodal_pairs(black_box(&m), &prm).expect("valid"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3));
    targets = meshes, primitives
}
criterion_main!(benches);
