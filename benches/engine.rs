//! Engine benchmarks.
//!
//! - `choose/hammer`: a whole `choose` with the shipped knowledge base on a primitive (problem
//!   loading with its geometry, then inference), and inference alone on the loaded problem.
//! - `workload/N objects x R rules`: the forward-chaining workload of
//!   ../shared/bench/gen_grasp_bench.py (beside the repository), generated here with the same formulas: N objects, 10
//!   tasks, R selection rules, a veto of power grasps on fragile objects and the choice of the
//!   best candidate. Each object is one problem (this engine works on one problem at a time):
//!   the rules suggest the candidate grasp with cf = score / 100, the veto is a `rule_out`, and
//!   the choice is the engine's own.
//! - If `clips` is on the PATH (and python3 can run the generator), the same workload runs in
//!   CLIPS in the same process run, and the ratio is printed. CLIPS is never needed otherwise.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use prehensile::builtins::registry;
use prehensile::engine::{Input, Provenance, RunOptions, Value, run};
use prehensile::kb::KnowledgeBase;
use prehensile::problem::{LoadOptions, load_file};

const SHAPES: [&str; 5] = ["sphere", "cylinder", "box", "disk", "irregular"];
const GRASPS: [&str; 10] = [
    "power_sphere",
    "power_cylinder",
    "precision_pinch",
    "lateral_pinch",
    "tripod",
    "hook",
    "precision_disk",
    "power_disk",
    "platform",
    "medium_wrap",
];
const TASKS: usize = 10;

struct Obj {
    shape: &'static str,
    width: f64,
    mass: f64,
    fragile: bool,
    task: usize,
}

fn object(i: usize) -> Obj {
    Obj {
        shape: SHAPES[i % 5],
        width: ((i * 37) % 200 + 1) as f64,
        mass: ((i * 53) % 5000 + 1) as f64,
        fragile: i.is_multiple_of(7),
        task: i % TASKS,
    }
}

fn task(t: usize) -> (f64, f64) {
    (((t * 13) % 100) as f64, ((t * 29) % 100) as f64)
}

/// The generator's rules in the grasp language, with a schema and a taxonomy of its 10 grasps.
fn workload_kb(rules: usize) -> Vec<(String, String)> {
    let mut tax = String::from(
        "taxonomy bench \"gen_grasp_bench.py grasps\" {\n  node grasp {\n    node power {\n",
    );
    for g in ["power_sphere", "power_cylinder", "power_disk"] {
        tax.push_str(&format!("      grasp {g}\n"));
    }
    tax.push_str("    }\n    node other {\n");
    for g in GRASPS.iter().filter(|g| !g.starts_with("power")) {
        tax.push_str(&format!("      grasp {g}\n"));
    }
    tax.push_str("    }\n  }\n}\n");
    let schema = "slots object \"bench\" { shape: symbol \"s\"  width: dimensionless \"w\"  mass: dimensionless \"m\"  fragile: bool \"f\"  name: string \"n\" }\n\
                  slots task \"bench\" { force: dimensionless \"f\"  dexterity: dimensionless \"d\"  name: string \"n\" }\n\
                  slots hand \"bench\" { realises: list(node) \"r\"  name: string \"n\" }\n"
        .to_string();
    let mut text = String::new();
    for k in 0..rules {
        let lo = (k * 7) % 120;
        let hi = lo + 40 + (k % 5) * 10;
        let mmax = 1000 + (k * 97) % 4000;
        let fmin = (k * 11) % 60;
        let grasp = GRASPS[k % GRASPS.len()];
        let score = (k * 17) % 100;
        text.push_str(&format!(
            "rule r{k} \"generated (gen_grasp_bench.py)\" salience {}\nwhen\n  object.shape == {}\n  object.width >= {lo}\n  object.width < {hi}\n  object.mass < {mmax}\n  task.force >= {fmin}\nthen\n  suggest bench.{grasp} cf {}\nend\n\n",
            k % 3,
            SHAPES[k % 5],
            score as f64 / 100.0
        ));
    }
    text.push_str("rule veto_power_on_fragile \"generated (gen_grasp_bench.py)\" salience 10\nwhen\n  object.fragile\nthen\n  rule_out bench.power\nend\n");
    vec![
        ("taxonomy/bench.tax".into(), tax),
        ("rules/schema.facts".into(), schema),
        ("rules/bench.rules".into(), text),
    ]
}

fn workload_inputs(n: usize) -> Vec<Input> {
    let given = Provenance::Given { location: None };
    (0..n)
        .map(|i| {
            let o = object(i);
            let (force, dexterity) = task(o.task);
            let mut inp = Input::default();
            inp.entity("object", &format!("o{i}"))
                .set("shape", Value::symbol(o.shape), given.clone())
                .set("width", Value::scalar(o.width), given.clone())
                .set("mass", Value::scalar(o.mass), given.clone())
                .set("fragile", Value::Bool(o.fragile), given.clone());
            inp.entity("task", &format!("t{}", o.task))
                .set("force", Value::scalar(force), given.clone())
                .set("dexterity", Value::scalar(dexterity), given.clone());
            inp.entity("hand", "any").set(
                "realises",
                Value::list(vec![Value::Node(prehensile::engine::NodeRef::new(
                    "bench", "grasp",
                ))]),
                given.clone(),
            );
            inp
        })
        .collect()
}

/// Runs every object; returns how many got a grasp.
fn run_workload(kb: &KnowledgeBase, inputs: &[Input]) -> usize {
    let opts = RunOptions::default();
    inputs
        .iter()
        .filter(|inp| {
            run(kb.program(), inp, &(), &opts)
                .map(|inf| inf.chosen.is_some())
                .unwrap_or(false)
        })
        .count()
}

fn bench_choose(c: &mut Criterion) {
    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).expect("the shipped knowledge base loads");
    let dir = std::env::temp_dir().join(format!("prehensile-bench-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let file = dir.join("hammer.grasp");
    let _ = std::fs::write(
        &file,
        "object hammer { shape cylinder(diameter: 32 mm, length: 300 mm)  mass 450 g  material wood }\n\
         task pound { action: pound  force: high  dexterity: 10%  sensitivity: 10%  lift: true }\n\
         hand human\n",
    );
    let opts = LoadOptions::default();
    let mut g = c.benchmark_group("choose");
    g.bench_function("hammer: load + infer", |b| {
        b.iter(|| {
            let l = load_file(black_box(&file), &kb, &reg, &opts).expect("loads");
            black_box(
                l.problem
                    .infer(&kb, &RunOptions::default())
                    .expect("infers"),
            )
        })
    });
    let loaded = load_file(&file, &kb, &reg, &opts).expect("loads");
    g.bench_function("hammer: infer", |b| {
        b.iter(|| {
            black_box(
                loaded
                    .problem
                    .infer(&kb, &RunOptions::default())
                    .expect("infers"),
            )
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn bench_workload(c: &mut Criterion) {
    let reg = registry();
    let mut g = c.benchmark_group("workload");
    g.sample_size(10);
    for (n, r) in [(1000, 50), (1000, 200)] {
        let kb = KnowledgeBase::from_sources(workload_kb(r), &reg).expect("the workload compiles");
        let inputs = workload_inputs(n);
        g.bench_function(format!("{n} objects x {r} rules"), |b| {
            b.iter(|| black_box(run_workload(&kb, &inputs)))
        });
    }
    g.finish();
}

/// The same workload in CLIPS, timed by CLIPS itself (assert + run), against this engine on the
/// same N and R in this process.
fn compare_with_clips() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/bench/gen_grasp_bench.py");
    // Look for the executable: running `clips` without a file starts its interactive prompt.
    let clips_ok = std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join("clips").is_file()));
    if !clips_ok || !script.exists() {
        println!(
            "clips comparison skipped: clips or {} not found",
            script.display()
        );
        return;
    }
    let reg = registry();
    for (n, r) in [(10000usize, 50usize), (10000, 200)] {
        let dir =
            std::env::temp_dir().join(format!("prehensile-clips-{}-{n}-{r}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let clp = dir.join("bench.clp");
        let gen_out = std::process::Command::new("python3")
            .arg(&script)
            .arg(n.to_string())
            .arg(r.to_string())
            .output();
        let Ok(gen_out) = gen_out else {
            println!("clips comparison skipped: python3 did not run");
            return;
        };
        let _ = std::fs::write(&clp, &gen_out.stdout);
        let driver = dir.join("run.clp");
        let _ = std::fs::write(
            &driver,
            format!("(load \"{}\")\n(bench)\n(exit)\n", clp.display()),
        );
        let out = std::process::Command::new("clips")
            .arg("-f")
            .arg(&driver)
            .output();
        let _ = std::fs::remove_dir_all(&dir);
        let Ok(out) = out else {
            println!("clips comparison skipped: clips did not run");
            return;
        };
        let text = String::from_utf8_lossy(&out.stdout);
        let field = |name: &str| -> Option<f64> {
            text.split_whitespace()
                .find_map(|w| w.strip_prefix(name))
                .and_then(|v| v.parse().ok())
        };
        let (Some(assert_s), Some(run_s)) = (field("assert_s="), field("run_s=")) else {
            println!("clips comparison skipped: no timings in its output");
            return;
        };
        let clips_s = assert_s + run_s;

        let kb = KnowledgeBase::from_sources(workload_kb(r), &reg).expect("the workload compiles");
        let inputs = workload_inputs(n);
        let mut best = Duration::MAX;
        let mut chosen = 0;
        for _ in 0..3 {
            let t0 = Instant::now();
            chosen = run_workload(&kb, &inputs);
            best = best.min(t0.elapsed());
        }
        let ours = best.as_secs_f64();
        println!(
            "workload {n} objects x {} rules: prehensile {:.3} s ({:.1} us/object, {chosen} chosen), CLIPS {:.3} s (assert {:.3} + run {:.3}); ratio prehensile/CLIPS {:.2}",
            r + 2,
            ours,
            ours * 1e6 / n as f64,
            clips_s,
            assert_s,
            run_s,
            ours / clips_s
        );
    }
}

criterion_group!(benches, bench_choose, bench_workload);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // Profiling runs (`--profile-time`) and `cargo test --benches` skip the comparison.
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--bench") && !args.iter().any(|a| a.starts_with("--profile-time"))
    {
        compare_with_clips();
    }
}
