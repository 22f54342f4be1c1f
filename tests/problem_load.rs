//! The shortcuts of loading a problem give what the long way gives: checking against the
//! knowledge base's parsed trees reports what re-parsing its files reports.

use std::path::{Path, PathBuf};

use prehensile::builtins::registry;
use prehensile::dsl::check::CheckEnv;
use prehensile::dsl::diagnostic::render_plain;
use prehensile::dsl::workspace::{ContextFile, check_paths, check_paths_with, collect_files};
use prehensile::kb::KnowledgeBase;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Every grasp-language file of the test corpus and the examples: good and bad files,
/// problems, cases, and knowledge-base files that replace a shipped file of the same name.
fn corpus() -> Vec<PathBuf> {
    let roots = ["tests/data", "tests/cases", "examples"].map(repo);
    let files = collect_files(&roots).expect("the test corpus is readable");
    assert!(files.len() > 50, "only {} files found", files.len());
    files
}

#[test]
fn checking_against_the_kb_trees_matches_reparsing_its_files() {
    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).expect("the shipped knowledge base loads");
    let env = CheckEnv::with_builtins(reg.signatures());
    let sources = kb.sources();
    let context = kb.context_files();
    let mut with_findings = 0;
    for file in corpus() {
        let paths = [file.clone()];
        let long = check_paths(&paths, &sources, &env).expect("checks");
        let short = check_paths_with(&paths, &context, &env).expect("checks");
        assert_eq!(short.files, long.files, "{}", file.display());
        assert_eq!(short.diagnostics, long.diagnostics, "{}", file.display());
        assert_eq!(short.symbols, long.symbols, "{}", file.display());
        assert_eq!(
            render_plain(&short.diagnostics, &short.sources),
            render_plain(&long.diagnostics, &long.sources),
            "{}",
            file.display()
        );
        if !long.diagnostics.is_empty() {
            with_findings += 1;
        }
    }
    // The comparison means something only if some files have findings.
    assert!(
        with_findings > 20,
        "only {with_findings} files with findings"
    );
}

#[test]
fn a_context_tree_is_not_used_for_text_the_reader_refuses() {
    let reg = registry();
    let env = CheckEnv::with_builtins(reg.signatures());
    let kb = KnowledgeBase::embedded(&reg).expect("loads");
    let problem = repo("examples/mug.grasp");
    // A text with a NUL byte is refused as binary: its (irrelevant) tree must not stand in.
    let text = "taxonomy t { a }\0".to_string();
    let name = "rules/extra.rules".to_string();
    let first = kb.files().first().expect("the kb has files");
    let mut sources = kb.sources();
    sources.push((name.clone(), text.clone()));
    let mut context: Vec<ContextFile<'_>> = kb.context_files();
    context.push(ContextFile {
        name: &name,
        text: &text,
        ast: Some(&first.ast),
    });
    let long = check_paths(std::slice::from_ref(&problem), &sources, &env).expect("checks");
    let short = check_paths_with(&[problem], &context, &env).expect("checks");
    assert_eq!(short.diagnostics, long.diagnostics);
    assert_eq!(short.symbols, long.symbols);
}

#[test]
fn the_planner_reuses_the_face_pairs_the_rules_asked_for() {
    use prehensile::engine::RunOptions;
    use prehensile::planner::plan;
    use prehensile::problem::{LoadOptions, load_file};

    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).expect("loads");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("box.grasp");
    std::fs::write(
        &file,
        "object part {\n  shape box(size: [60 mm, 80 mm, 150 mm])\n  mass 400 g\n  material plastic\n}\n\
         task carry { force: medium  dexterity: 20%  sensitivity: 20%  acceleration: 1 m/s^2 }\n\
         hand robotiq_2f85\n\
         scene table { support: plane(z: 0 mm) }\n",
    )
    .expect("writes");
    let loaded = load_file(&file, &kb, &reg, &LoadOptions::default()).expect("loads");
    let model = loaded
        .problem
        .model
        .as_ref()
        .expect("a primitive has a model");
    assert_eq!(model.kept_answers(), 0);
    let inf = loaded
        .problem
        .infer(&kb, &RunOptions::default())
        .expect("infers");
    // The rules of rules/hand.rules called face_pairs(object, ...).
    assert_eq!(model.kept_answers(), 1);
    let shared = plan(&loaded.problem, &inf).expect("plans");
    assert_eq!(model.kept_answers(), 1, "the planner searched again");
    // The same plan as on a problem whose model kept nothing.
    let again = load_file(&file, &kb, &reg, &LoadOptions::default()).expect("loads");
    let fresh = plan(&again.problem, &inf).expect("plans");
    assert_eq!(
        shared.to_json().expect("json"),
        fresh.to_json().expect("json")
    );
}

/// Loads and plans `text` (a problem) written to a scratch folder holding a copy of the mug.
fn plan_text(text: &str) -> (prehensile::problem::Problem, prehensile::planner::Plan) {
    use prehensile::engine::RunOptions;
    use prehensile::planner::plan;
    use prehensile::problem::{LoadOptions, load_file};

    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).expect("loads");
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::copy(repo("examples/meshes/mug.obj"), dir.path().join("mug.obj")).expect("copies");
    let file = dir.path().join("p.grasp");
    std::fs::write(&file, text).expect("writes");
    let loaded = load_file(&file, &kb, &reg, &LoadOptions::default()).expect("loads");
    let inf = loaded
        .problem
        .infer(&kb, &RunOptions::default())
        .expect("infers");
    let p = plan(&loaded.problem, &inf).expect("plans");
    (loaded.problem, p)
}

const TASK: &str =
    "task carry { force: low }\nhand robotiq_2f85\nscene table { support: plane(z: 0 mm) }\n";

/// Rotates by the quaternion [x, y, z, w] and translates.
fn apply(pose: &prehensile::planner::result::Pose, p: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = pose.orientation;
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let r = q * nalgebra::Vector3::from(p);
    let t = pose.position;
    [r.x + t[0], r.y + t[1], r.z + t[2]]
}

#[test]
fn the_plans_object_pose_is_the_whole_motion_from_the_file_to_the_world() {
    // A 100 mm rod laid along x and moved 100 mm along x: centre of mass at x = 0.1, 10 mm up.
    let (_, plan) = plan_text(&format!(
        "object rod {{\n  shape cylinder(diameter: 20 mm, length: 100 mm)\n  mass 100 g\n  material wood\n  pose rpy(pitch: 90 deg, at: [100 mm, 0 mm, 0 mm])\n}}\n{TASK}"
    ));
    let pose = plan.object.pose;
    for (a, b) in pose.position.iter().zip([0.1, 0.0, 0.01]) {
        assert!((a - b).abs() < 1e-12, "{pose:?}");
    }
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for (a, b) in pose.orientation.iter().zip([0.0, h, 0.0, h]) {
        assert!((a - b).abs() < 1e-9, "{pose:?}");
    }
    // The primitive's canonical centre (the origin) is its centre of mass in the world, and its
    // axis end (0, 0, 50 mm) lies along +x.
    let c = apply(&pose, [0.0; 3]);
    for (a, b) in c.iter().zip(plan.object.centre_of_mass) {
        assert!((a - b).abs() < 1e-12);
    }
    let tip = apply(&pose, [0.0, 0.0, 0.05]);
    assert!(
        (tip[0] - 0.15).abs() < 1e-12 && (tip[2] - 0.01).abs() < 1e-12,
        "{tip:?}"
    );
}

#[test]
fn a_mesh_placed_by_the_plans_pose_stands_on_the_support() {
    // Without a pose the mug is set on its most probable face (on its side, against the
    // handle): its file vertices moved by object.pose reach down exactly to the support, and its
    // centre of mass is where the plan says.
    let (problem, plan) = plan_text(&format!(
        "object mug {{\n  mesh \"mug.obj\"\n  scale 1 m\n  mass 350 g\n  material ceramic\n}}\n{TASK}"
    ));
    assert!(
        problem.notes.iter().any(|n| n.starts_with("resting pose:")),
        "{:?}",
        problem.notes
    );
    let text = std::fs::read_to_string(repo("examples/meshes/mug.obj")).expect("reads");
    let verts: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let placed: Vec<[f64; 3]> = verts.iter().map(|&v| apply(&plan.object.pose, v)).collect();
    let lowest = placed.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    // OBJ coordinates are read as f32 (tobj): a nanometre apart from the text read as f64.
    assert!(lowest.abs() < 1e-7, "{lowest}");
    let model = problem.model.as_ref().expect("a model");
    let (lo, hi) = model.mesh().bounds();
    let (mut plo, mut phi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &placed {
        for k in 0..3 {
            plo[k] = plo[k].min(p[k]);
            phi[k] = phi[k].max(p[k]);
        }
    }
    for k in 0..3 {
        assert!(
            (plo[k] - lo[k]).abs() < 1e-7 && (phi[k] - hi[k]).abs() < 1e-7,
            "axis {k}: {plo:?} {phi:?} vs {lo:?} {hi:?}"
        );
    }
    // The mug lies on its side: its axis (the file's z) is horizontal in the world.
    let [x, y, z, w] = plan.object.pose.orientation;
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    assert!((q * nalgebra::Vector3::z()).z.abs() < 1e-9);
}

#[test]
fn pose_as_given_keeps_the_file_and_a_misspelling_is_refused() {
    let (problem, plan) = plan_text(&format!(
        "object mug {{\n  mesh \"mug.obj\"\n  scale 1 m\n  mass 350 g\n  material ceramic\n  pose as_given\n}}\n{TASK}"
    ));
    assert!(!problem.notes.iter().any(|n| n.starts_with("resting pose:")));
    // The mug's file stands it on z = 0 already: no turn, no shift.
    assert_eq!(plan.object.pose.orientation, [0.0, 0.0, 0.0, 1.0]);
    assert!(plan.object.pose.position.iter().all(|x| x.abs() < 1e-9));

    let reg = registry();
    let env = CheckEnv::with_builtins(reg.signatures());
    let kb = KnowledgeBase::embedded(&reg).expect("loads");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("typo.grasp");
    std::fs::write(
        &file,
        format!("object mug {{\n  mesh \"mug.obj\"\n  mass 350 g\n  pose as_givn\n}}\n{TASK}"),
    )
    .expect("writes");
    let report = check_paths_with(&[file], &kb.context_files(), &env).expect("checks");
    let text = render_plain(&report.diagnostics, &report.sources);
    assert!(text.contains("not `as_givn`"), "{text}");
    assert!(text.contains("did you mean `as_given`?"), "{text}");
}
