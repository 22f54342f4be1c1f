//! The schema's `percent` slots print as percentages wherever facts are shown to people (why,
//! why-not, reports, the REPL, `prehensile test`), while their values, and so JSON, stay the
//! plain fractions. Runs on the shipped knowledge base, where task.dexterity and
//! task.sensitivity are `percent`.

use std::path::Path;
use std::process::Output;

use prehensile::builtins::registry;
use prehensile::engine::{Inference, RunOptions, Session};
use prehensile::kb::KnowledgeBase;
use prehensile::problem::{LoadOptions, Problem, load_file};

#[path = "support/cli.rs"]
mod cli;

const PEN: &str = "examples/pen.grasp";
/// Dexterity 60%, sensitivity written as the fraction 0.4.
const STEADY_PEN: &str = "tests/data/percent/steady_pen.grasp";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(problem: &str) -> (KnowledgeBase, Problem) {
    let reg = registry();
    let kb = KnowledgeBase::embedded(&reg).unwrap_or_else(|e| panic!("{}", e.render()));
    // Relative paths keep the snapshots independent of the checkout's location.
    std::env::set_current_dir(root()).unwrap();
    let loaded = load_file(Path::new(problem), &kb, &reg, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{}", e.render()));
    (kb, loaded.problem)
}

fn infer(problem: &str) -> Inference {
    let (kb, p) = load(problem);
    p.infer(&kb, &RunOptions::default()).unwrap()
}

#[test]
fn why_prints_percent_slots_as_percentages() {
    let inf = infer(PEN);
    let why = inf.why("cutkosky.tripod").unwrap().to_string();
    assert!(
        why.contains("task.dexterity = 90%  (given at examples/pen.grasp:11:3)"),
        "{why}"
    );
    assert!(why.contains("task.sensitivity = 85%"), "{why}");
    assert!(!why.contains("= 0.9 "), "{why}");
    insta::assert_snapshot!(why);
}

#[test]
fn why_not_prints_actual_and_required_as_the_slot_prints() {
    let inf = infer(STEADY_PEN);
    let wn = inf
        .why_not("cutkosky.precision_sphere")
        .unwrap()
        .to_string();
    // The rule's literal is 75%; the actual value prints the same way, so no "(= 0.75)".
    assert!(wn.contains("task.dexterity is 60%, needs > 75%\n"), "{wn}");
    // Written 0.4 in the problem: the schema decides, so it prints as a percentage too.
    assert!(
        wn.contains("task.sensitivity is 40%, needs >= 60%\n"),
        "{wn}"
    );
    // Other dimensions keep their units.
    assert!(
        wn.contains("object.length is 140 mm, needs < 2 cm (= 20 mm)"),
        "{wn}"
    );
    insta::assert_snapshot!(wn);
}

#[test]
fn how_facts_print_changes_no_value_and_no_json() {
    let (kb, p) = load(PEN);
    let shown = p.infer(&kb, &RunOptions::default()).unwrap();
    // The same problem in a session that prints every fact plainly.
    let plain = Session::new(kb.program(), &p.input)
        .finish(&p as &dyn std::any::Any, &RunOptions::default())
        .unwrap();
    assert_eq!(
        serde_json::to_string(&shown).unwrap(),
        serde_json::to_string(&plain).unwrap()
    );
    let dex = |inf: &Inference| {
        inf.facts
            .iter()
            .find(|f| f.fact() == "task.dexterity")
            .map(|f| (f.text(), serde_json::to_value(f).unwrap()))
            .unwrap()
    };
    let (text, json) = dex(&shown);
    assert_eq!(text, "90%");
    assert_eq!(json["value"], 0.9);
    assert_eq!(json["text"], "0.9");
    assert_eq!(dex(&plain).0, "0.9");
    // A slot the schema declares `dimensionless` prints plainly however it is written.
    let friction = shown
        .facts
        .iter()
        .find(|f| f.fact() == "hand.friction")
        .unwrap();
    assert!(!friction.text().ends_with('%'), "{}", friction.text());
}

fn run(args: &[&str], stdin: Option<&str>) -> Output {
    cli::run_with_input(args, stdin.unwrap_or(""))
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn choose_text_shows_percentages_and_json_keeps_fractions() {
    let o = run(&["choose", PEN], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("task.dexterity = 90%"), "{out}");
    assert!(out.contains("task.sensitivity = 85%"), "{out}");
    assert!(!out.contains("task.dexterity = 0.9"), "{out}");
    // The ranking's beliefs align: three decimals each.
    assert!(
        out.contains("   1. #14  tripod            0.994        0.165  realised  feix.tripod\n"),
        "{out}"
    );
    assert!(
        out.contains(
            "   2. #8   thumb_2_finger    0.984        0.156  realised  feix.prismatic_2_finger\n"
        ),
        "{out}"
    );

    let o = run(&["choose", PEN, "--format", "json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("valid JSON");
    let facts = v["facts"].as_array().expect("facts");
    let dex = facts
        .iter()
        .find(|f| f["fact"] == "task.dexterity")
        .expect("task.dexterity among the facts");
    assert_eq!(dex["value"], 0.9);
    assert_eq!(dex["text"], "0.9");
    let matched = &v["explanation"]["firings"][0]["matched"][0];
    assert_eq!(matched["fact"], "task.dexterity");
    assert_eq!(matched["value"], 0.9);
    assert!(!stdout(&o).contains("90%"));
}

#[test]
fn plan_json_keeps_fractions_and_reports_show_percentages() {
    let o = run(&["plan", PEN, "--format", "json"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("valid JSON");
    assert_eq!(v["explanation"]["firings"][0]["matched"][0]["value"], 0.9);
    assert!(!stdout(&o).contains("90%"));

    let o = run(&["plan", PEN, "--format", "md"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let md = stdout(&o);
    assert!(md.contains("| `task.dexterity` | 90% |"), "{md}");
    assert!(!md.contains("| `task.dexterity` | 0.9 |"), "{md}");

    let o = run(&["plan", PEN, "--format", "html"], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = stdout(&o);
    assert!(html.contains("90%"), "the HTML report shows the percentage");

    let o = run(&["plan", PEN], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("task.dexterity = 90%"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn choose_why_not_shows_actual_against_required_in_percent() {
    let o = run(
        &[
            "choose",
            STEADY_PEN,
            "--why-not",
            "cutkosky.precision_sphere",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("task.dexterity is 60%, needs > 75%\n"),
        "{out}"
    );
    assert!(
        out.contains("task.sensitivity is 40%, needs >= 60%\n"),
        "{out}"
    );
}

#[test]
fn test_failures_print_percent_slots_as_percentages() {
    let o = run(&["test", "tests/data/percent/failing.case"], None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("    actual:   task.dexterity = 90%\n"),
        "{out}"
    );
    assert!(
        out.contains(
            "    actual:   did not fire: condition 1 `task.dexterity > 75%` (rules/graspexp.rules:15:3): task.dexterity is 60%, needs > 75%\n"
        ),
        "{out}"
    );
    assert!(out.contains("0 passed, 2 failed"), "{out}");
}

#[test]
fn repl_facts_and_set_print_percentages() {
    let o = run(
        &["repl", PEN],
        Some("facts task\nset task.dexterity = 0.6\nwhy task.dexterity\n"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let line = |start: &str| {
        out.lines()
            .find(|l| l.starts_with(start))
            .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
    };
    // `facts task`: the table of the task's facts.
    assert_eq!(
        line("task.dexterity ").as_deref(),
        Some("task.dexterity = 90% (given at examples/pen.grasp:11:3)"),
        "{out}"
    );
    assert_eq!(
        line("task.sensitivity ").as_deref(),
        Some("task.sensitivity = 85% (given at examples/pen.grasp:12:3)"),
        "{out}"
    );
    // `set` echoes the value as the slot prints, and `why` shows the new fact.
    assert_eq!(
        out.lines().filter(|l| *l == "task.dexterity = 60%").count(),
        2,
        "{out}"
    );
    assert!(!out.contains("0.6"), "{out}");
}
