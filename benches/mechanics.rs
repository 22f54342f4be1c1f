//! Criterion benchmarks of the mechanics solvers, per grasp: epsilon (L1, L-infinity), force
//! closure and the full quality report for 4 contacts x 8 edges, epsilon for the six-contact cube, and force distribution (the
//! SOCP and Kumar & Waldron's fast method) for three fingers.
//!
//! Run with `cargo bench --bench mechanics`; the medians are the per-grasp costs.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use prehensile::mechanics::contact::ContactModel;
use prehensile::mechanics::distribution::{
    DistributionProblem, ExternalWrench, ForceContact, Objective, fast_distribution,
    optimal_distribution,
};
use prehensile::mechanics::quality::{Norm, analyse, epsilon, is_force_closure};
use prehensile::mechanics::wrench::{WrenchSet, primitive_wrenches};
use prehensile::mechanics::{Contact, QualityParams};

/// Four contacts on the unit sphere at the vertices of a regular tetrahedron (symmetric: many
/// facets tie).
fn tetrahedron() -> WrenchSet<6> {
    let s = 1.0 / 3f64.sqrt();
    let c: Vec<Contact> = [[1., 1., 1.], [1., -1., -1.], [-1., 1., -1.], [-1., -1., 1.]]
        .iter()
        .map(|v| {
            let p = Vector3::new(v[0], v[1], v[2]) * s;
            Contact::new(Point3::from(p), -p)
        })
        .collect();
    primitive_wrenches(&c, &QualityParams::default()).expect("valid grasp")
}

/// Four contacts in general position (normals off the radii), as a sampler would produce.
fn irregular() -> WrenchSet<6> {
    let c: Vec<Contact> = [
        ([0.9, 0.3, 0.2], [-1.0, -0.1, -0.3]),
        ([-0.7, 0.6, 0.1], [0.8, -0.7, 0.1]),
        ([0.1, -0.9, 0.4], [0.1, 1.0, -0.2]),
        ([-0.2, -0.1, -1.0], [0.3, 0.1, 1.0]),
    ]
    .iter()
    .map(|(p, n)| {
        Contact::new(
            Point3::new(p[0], p[1], p[2]),
            Vector3::new(n[0], n[1], n[2]),
        )
    })
    .collect();
    primitive_wrenches(&c, &QualityParams::default()).expect("valid grasp")
}

/// Six contacts at the face centres of the cube [-1, 1]^3 (the CLI's example grasp): highly
/// symmetric, so the L-infinity set has many tied facets near the nearest one.
fn cube_faces() -> WrenchSet<6> {
    let c: Vec<Contact> = (0..6)
        .map(|i| {
            let mut p = Vector3::zeros();
            p[i / 2] = if i % 2 == 0 { 1.0 } else { -1.0 };
            Contact::new(Point3::from(p), -p)
        })
        .collect();
    primitive_wrenches(&c, &QualityParams::default()).expect("valid grasp")
}

fn three_fingers() -> DistributionProblem {
    let contacts = (0..3)
        .map(|i| {
            let t = std::f64::consts::TAU * f64::from(i) / 3.0;
            let d = Vector3::new(t.cos(), t.sin(), 0.1);
            ForceContact {
                point: Point3::from(d * 0.04),
                normal: -d,
                mu: 0.5,
                model: ContactModel::Hard,
                patch_radius: None,
            }
        })
        .collect();
    DistributionProblem {
        contacts,
        center: Point3::origin(),
        external: ExternalWrench {
            force: Vector3::new(0.5, -0.2, -4.9),
            torque: Vector3::new(0.01, 0.02, -0.005),
        },
        max_normal: Some(100.0),
        objective: Objective::TotalNormal,
    }
}

fn quality(c: &mut Criterion) {
    for (name, set) in [("tetrahedron", tetrahedron()), ("irregular", irregular())] {
        c.bench_function(&format!("epsilon_l1/4x8/{name}"), |b| {
            b.iter(|| epsilon(black_box(&set), Norm::L1))
        });
        c.bench_function(&format!("epsilon_linf/4x8/{name}"), |b| {
            b.iter(|| epsilon(black_box(&set), Norm::LInf))
        });
        c.bench_function(&format!("force_closure/4x8/{name}"), |b| {
            b.iter(|| is_force_closure(black_box(&set)))
        });
        c.bench_function(&format!("quality_report/4x8/{name}"), |b| {
            b.iter(|| analyse(black_box(&set)))
        });
    }
    let cube = cube_faces();
    c.bench_function("epsilon_l1/6x8/cube_faces", |b| {
        b.iter(|| epsilon(black_box(&cube), Norm::L1))
    });
    c.bench_function("epsilon_linf/6x8/cube_faces", |b| {
        b.iter(|| epsilon(black_box(&cube), Norm::LInf))
    });
}

fn distribution(c: &mut Criterion) {
    let p = three_fingers();
    c.bench_function("distribution/socp/3", |b| {
        b.iter(|| optimal_distribution(black_box(&p)))
    });
    c.bench_function("distribution/kumar_waldron/3", |b| {
        b.iter(|| fast_distribution(black_box(&p)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = quality, distribution
}
criterion_main!(benches);
