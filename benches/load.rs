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

#[path = "support/meshes.rs"]
mod meshes;
#[path = "support/reference.rs"]
mod reference;
use meshes::{can_obj, problem_text};

/// The shared carry problem around a mesh file.
fn mesh_problem(mesh: &Path) -> String {
    problem_text(&format!(
        "  mesh \"{}\"\n  scale 1 m\n  pose as_given",
        mesh.display()
    ))
}

/// (name, mesh, problem naming it) for the generated can and, when present, the cracker box.
fn cases(dir: &Path) -> Vec<(&'static str, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let can = dir.join("can.obj");
    std::fs::write(&can, can_obj(0.033, 0.1, 256, 31)).expect("writes the can");
    let can_problem = dir.join("can.grasp");
    std::fs::write(&can_problem, mesh_problem(&can)).expect("writes");
    out.push(("generated can 16k", can, can_problem));
    match reference::cracker_box() {
        Some(p) => {
            let f = dir.join("cracker.grasp");
            std::fs::write(&f, mesh_problem(&p)).expect("writes");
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
