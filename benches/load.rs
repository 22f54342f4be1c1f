//! Speed of what comes before the planner: reading and validating a 16k-triangle mesh (the YCB
//! cracker box when ../shared is present, a generated 16,384-triangle can always) with its
//! facets, loading a problem file naming it (check against the knowledge base, object model),
//! the rule inference alone, and the whole path to a plan without its drawing.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use prehensile::builtins::{FACET_ANGLE_TOLERANCE, registry};
use prehensile::engine::RunOptions;
use prehensile::geometry::{MassSpec, ObjectModel};
use prehensile::kb::KnowledgeBase;
use prehensile::planner::{PlanOptions, plan_with};
use prehensile::problem::{LoadOptions, load_file};

/// A closed can: `segments` around, `rings` bands up the side, fan caps (2 s (rings + 1)
/// triangles: 256 x 31 gives 16,384).
fn can_obj(radius: f64, height: f64, segments: usize, rings: usize) -> String {
    let mut s = String::from("# generated can\n");
    for r in 0..=rings {
        let z = height * r as f64 / rings as f64;
        for k in 0..segments {
            let a = std::f64::consts::TAU * k as f64 / segments as f64;
            s.push_str(&format!(
                "v {} {} {}\n",
                radius * a.cos(),
                radius * a.sin(),
                z
            ));
        }
    }
    let bottom = (rings + 1) * segments + 1;
    s.push_str(&format!("v 0 0 0\nv 0 0 {height}\n"));
    let top = bottom + 1;
    let idx = |r: usize, k: usize| r * segments + (k % segments) + 1;
    for r in 0..rings {
        for k in 0..segments {
            let (a, b, c, d) = (idx(r, k), idx(r, k + 1), idx(r + 1, k + 1), idx(r + 1, k));
            s.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
    }
    for k in 0..segments {
        s.push_str(&format!("f {bottom} {} {}\n", idx(0, k + 1), idx(0, k)));
        s.push_str(&format!(
            "f {top} {} {}\n",
            idx(rings, k),
            idx(rings, k + 1)
        ));
    }
    s
}

fn problem_text(mesh: &Path) -> String {
    format!(
        "object part {{\n  mesh \"{}\"\n  scale 1 m\n  mass 400 g\n  material plastic\n}}\n\
         task carry {{ force: medium  dexterity: 20%  sensitivity: 20%  acceleration: 1 m/s^2 }}\n\
         hand robotiq_2f85\n\
         scene table {{ support: plane(z: 0 mm) }}\n",
        mesh.display()
    )
}

/// (name, mesh, problem naming it) for the generated can and, when present, the cracker box.
fn cases(dir: &Path) -> Vec<(&'static str, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let can = dir.join("can.obj");
    std::fs::write(&can, can_obj(0.033, 0.1, 256, 31)).expect("writes the can");
    let can_problem = dir.join("can.grasp");
    std::fs::write(&can_problem, problem_text(&can)).expect("writes");
    out.push(("generated can 16k", can, can_problem));
    let ycb = [
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../shared/data/meshes/reference/ycb_CrackerBox.obj"),
        PathBuf::from("/work/shared/data/meshes/reference/ycb_CrackerBox.obj"),
    ]
    .into_iter()
    .find(|p| p.exists());
    match ycb {
        Some(p) => {
            let f = dir.join("cracker.grasp");
            std::fs::write(&f, problem_text(&p)).expect("writes");
            out.push(("ycb cracker box 16k", p, f));
        }
        None => {
            eprintln!("skipped: the YCB cracker box (../shared/data/meshes/reference) is absent")
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).expect("the shipped knowledge base loads");
    let dir = std::env::temp_dir().join(format!("prehensile-load-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let opts = LoadOptions::default();
    let mut g = c.benchmark_group("load");
    g.sample_size(20);
    for (name, mesh, problem) in cases(&dir) {
        g.bench_function(format!("{name}: mesh + validate + facets"), |b| {
            b.iter(|| {
                let m = ObjectModel::from_mesh_file(black_box(&mesh), 1.0, MassSpec::Mass(0.4))
                    .expect("loads");
                m.facets(FACET_ANGLE_TOLERANCE)
            })
        });
        g.bench_function(format!("{name}: load_file"), |b| {
            b.iter(|| load_file(black_box(&problem), &kb, &reg, &opts).expect("loads"))
        });
        // A fresh problem each time: nothing computed by an earlier run may be reused.
        g.bench_function(format!("{name}: infer"), |b| {
            b.iter_batched(
                || load_file(&problem, &kb, &reg, &opts).expect("loads"),
                |loaded| {
                    loaded
                        .problem
                        .infer(&kb, &RunOptions::default())
                        .expect("infers")
                },
                BatchSize::PerIteration,
            )
        });
        let text_only = PlanOptions { drawing: false };
        g.bench_function(
            format!("{name}: load + infer + plan without drawing"),
            |b| {
                b.iter(|| {
                    let loaded = load_file(black_box(&problem), &kb, &reg, &opts).expect("loads");
                    let inf = loaded
                        .problem
                        .infer(&kb, &RunOptions::default())
                        .expect("infers");
                    plan_with(&loaded.problem, &inf, &text_only).expect("plans")
                })
            },
        );
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
