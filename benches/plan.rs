//! Speed of a whole plan: the planner's stages given a loaded problem and its inference, and the
//! end-to-end path (load, infer, plan) for reference, on a 16k-triangle mesh (the YCB cracker box
//! when ../shared is present, and a generated 16,384-triangle can always) and on a primitive.
//! Target: the plan well under 50 ms on the 16k meshes (release), the drawing (`: drawing`, the
//! three silhouettes alone) well under 10 ms.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use prehensile::builtins::registry;
use prehensile::engine::{Inference, RunOptions};
use prehensile::kb::KnowledgeBase;
use prehensile::planner::collision::Placement;
use prehensile::planner::{PlanOptions, drawing, plan, plan_file, plan_with};
use prehensile::problem::{LoadOptions, Problem, load_file};

#[path = "support/meshes.rs"]
mod meshes;
#[path = "support/reference.rs"]
mod reference;
use meshes::{can_obj, problem_text};

fn load(path: &Path, kb: &KnowledgeBase) -> (Problem, Inference) {
    let loaded = load_file(path, kb, &registry(), &LoadOptions::default()).expect("loads");
    let inf = loaded
        .problem
        .infer(kb, &RunOptions::default())
        .expect("infers");
    (loaded.problem, inf)
}

fn cases(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let mut out = Vec::new();
    let can = dir.join("can.obj");
    std::fs::write(&can, can_obj(0.033, 0.1, 256, 31)).expect("writes the can");
    // `pose as_given`: both meshes stand as written (the can upright, the box on its end), so the
    // figures measure a real grip and stay comparable with earlier runs; resting on its most
    // probable face the box lies flat and this jaw has no grip for it.
    let can_problem = dir.join("can.grasp");
    std::fs::write(
        &can_problem,
        problem_text("  mesh \"can.obj\"\n  scale 1 m\n  pose as_given"),
    )
    .expect("writes");
    out.push(("generated can 16k", can_problem));
    match reference::cracker_box() {
        Some(p) => {
            let f = dir.join("cracker.grasp");
            std::fs::write(
                &f,
                problem_text(&format!(
                    "  mesh \"{}\"\n  scale 1 m\n  pose as_given",
                    p.display()
                )),
            )
            .expect("writes");
            out.push(("ycb cracker box 16k", f));
        }
        None => {
            eprintln!("skipped: the YCB cracker box (../shared/data/meshes/reference) is absent")
        }
    }
    let prim = dir.join("box.grasp");
    std::fs::write(
        &prim,
        problem_text("  shape box(size: [60 mm, 80 mm, 150 mm])"),
    )
    .expect("writes");
    out.push(("box primitive", prim));
    out
}

fn bench(c: &mut Criterion) {
    let kb = KnowledgeBase::embedded(&registry()).expect("the shipped knowledge base loads");
    let dir = std::env::temp_dir().join(format!("prehensile-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    for (name, file) in cases(&dir) {
        let (problem, inf) = load(&file, &kb);
        g.bench_function(format!("{name}: plan"), |b| {
            b.iter(|| plan(black_box(&problem), black_box(&inf)).expect("plans"))
        });
        let text_only = PlanOptions { drawing: false };
        g.bench_function(format!("{name}: plan without drawing"), |b| {
            b.iter(|| plan_with(black_box(&problem), black_box(&inf), &text_only).expect("plans"))
        });
        // The drawing alone (three silhouettes), as the plan computes it.
        if let Some(model) = problem.model.as_ref() {
            let placement = Placement::of(&problem, model);
            g.bench_function(format!("{name}: drawing"), |b| {
                b.iter(|| {
                    drawing::scene_drawing(
                        black_box(model),
                        black_box(&placement),
                        &problem.obstacles,
                    )
                })
            });
        }
        g.bench_function(format!("{name}: infer + plan"), |b| {
            b.iter(|| {
                let inf = problem.infer(&kb, &RunOptions::default()).expect("infers");
                plan(&problem, &inf).expect("plans")
            })
        });
        g.bench_function(format!("{name}: load + infer + plan"), |b| {
            b.iter(|| plan_file(black_box(&file), &kb, &LoadOptions::default()).expect("plans"))
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
