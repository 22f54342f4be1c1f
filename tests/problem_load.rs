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
