//! `prehensile evaluate` and `prehensile calibrate` end to end on a four-row table whose every
//! figure is worked out by hand (tests/data/human/tiny.csv, tiny.map.json, tiny_kb/).
//!
//! The tiny knowledge base: three grasps (Medium Wrap #3 under power; Thumb-2 Finger #8 and
//! Tripod #14 under precision) and three rules: a part over 10 cm suggests the medium wrap
//! (cf 0.6), a task with dexterity >= 50 % suggests precision (0.5), a part under 5 cm the
//! tripod (0.4). Beliefs read as probabilities: positive belief over the sum.
//!
//! - stick (20 cm, hold; 6 medium wrap, 2 thumb-2 finger): wrap 0.6, the rest 0. First choice
//!   Medium Wrap, observed, share 6/8; majority Medium Wrap, rank 1; p(wrap) = 1,
//!   p(thumb-2) = 0 -> 1e-3: log-loss 2 ln 1000 / 8 = 1.7269.
//! - pen (14 cm, use -> dexterity 80 %; 4 tripod, 3 writing tripod, 1 platform): wrap 0.6,
//!   thumb-2 0.5, tripod 0.5. First Medium Wrap, not observed; majority Tripod, rank 3;
//!   p(tripod) = 0.5 / 1.6; writing tripod is no Cutkosky grasp (1e-3); platform is unmatched
//!   and left out: log-loss (4 ln 3.2 + 3 ln 1000) / 7 = 3.6251.
//! - bead (2 cm, hold; 3 thumb-2, 2 tripod): tripod 0.4. First Tripod, observed, share 2/5;
//!   majority Prismatic 2 Finger, rank 3 (ties in declaration order: wrap, then thumb-2);
//!   log-loss 3 ln 1000 / 5 = 4.1447.
//! - box (8 cm, 2 observations): below the threshold of 5, so out of the totals; no rule
//!   fires, so no choice.
//!
//! Totals over the three counted rows: first observed 2/3; coverage (6 + 0 + 2) / 21;
//! mean share (0.75 + 0 + 0.4) / 3; first = majority 1/3; majority in the top 3 3/3;
//! MRR (1 + 1/3 + 1/3) / 3; log-loss (2 ln 1000 + 4 ln 3.2 + 3 ln 1000 + 3 ln 1000) / 20.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

const TINY: [&str; 3] = [
    "tests/data/human/tiny.csv",
    "--kb",
    "tests/data/human/tiny_kb",
];

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json_of(o: &Output) -> Value {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("JSON output")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number {key} in {v}"))
}

fn close(actual: f64, expected: f64, what: &str) {
    assert!(
        (actual - expected).abs() < 1e-9,
        "{what}: {actual} != {expected}"
    );
}

const LN1000: f64 = 6.907_755_278_982_137;

#[test]
fn totals_are_the_hand_worked_figures() {
    let e = json_of(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--format", "json",
    ]));
    assert_eq!(e["format"], "prehensile.evaluation/1");
    assert_eq!(e["taxonomy"], "cutkosky");
    let t = &e["totals"];
    assert_eq!(t["rows"], 3);
    assert_eq!(t["observations"], 21);
    assert_eq!(t["unmatched"], 1);
    assert_eq!(t["no_choice"], 0);
    close(num(t, "first_observed"), 2.0 / 3.0, "first observed");
    close(num(t, "coverage"), 8.0 / 21.0, "coverage");
    close(num(t, "mean_share"), (0.75 + 0.4) / 3.0, "mean share");
    close(num(t, "first_is_majority"), 1.0 / 3.0, "first is majority");
    close(num(t, "top3_agreement"), 1.0, "top-3 agreement");
    close(num(t, "top3_observed"), 1.0, "top-3 observed");
    close(
        num(t, "mean_reciprocal_rank"),
        (1.0 + 2.0 / 3.0) / 3.0,
        "MRR",
    );
    let loss = (8.0 * LN1000 + 4.0 * 3.2f64.ln()) / 20.0;
    close(num(t, "log_loss"), loss, "log-loss");
}

#[test]
fn each_row_has_its_hand_worked_figures() {
    let e = json_of(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--format", "json",
    ]));
    let rows = e["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    let (stick, pen, bead, boxy) = (&rows[0], &rows[1], &rows[2], &rows[3]);
    assert_eq!(stick["first"], "Medium Wrap");
    assert_eq!(stick["majority"], "Medium Wrap");
    assert_eq!(stick["observed"], true);
    close(num(stick, "share"), 0.75, "stick share");
    close(num(stick, "reciprocal_rank"), 1.0, "stick rr");
    close(num(stick, "log_loss"), 2.0 * LN1000 / 8.0, "stick log-loss");

    assert_eq!(pen["first"], "Medium Wrap");
    assert_eq!(pen["majority"], "Tripod");
    assert_eq!(pen["observed"], false);
    assert_eq!(pen["top3_agreement"], true);
    assert_eq!(pen["unmatched"], 1);
    close(num(pen, "reciprocal_rank"), 1.0 / 3.0, "pen rr");
    close(
        num(pen, "log_loss"),
        (4.0 * 3.2f64.ln() + 3.0 * LN1000) / 7.0,
        "pen log-loss",
    );

    assert_eq!(bead["first"], "Tripod");
    assert_eq!(bead["majority"], "Prismatic 2 Finger");
    assert_eq!(
        bead["top3"],
        serde_json::json!(["Tripod", "Medium Wrap", "Prismatic 2 Finger"])
    );
    close(num(bead, "share"), 0.4, "bead share");
    close(num(bead, "log_loss"), 3.0 * LN1000 / 5.0, "bead log-loss");

    assert_eq!(boxy["counted"], false);
    assert_eq!(boxy["first"], Value::Null);
}

#[test]
fn the_confusion_and_rule_tables_are_the_hand_worked_ones() {
    let e = json_of(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--format", "json",
    ]));
    let c = &e["confusion"];
    assert_eq!(c["first"], serde_json::json!(["Medium Wrap", "Tripod"]));
    assert_eq!(
        c["majority"],
        serde_json::json!(["Medium Wrap", "Prismatic 2 Finger", "Tripod"])
    );
    assert_eq!(c["counts"], serde_json::json!([[1, 0, 1], [0, 1, 0]]));
    let rules = e["rules"].as_array().expect("rules");
    let names: Vec<&str> = rules.iter().filter_map(|r| r["rule"].as_str()).collect();
    assert_eq!(
        names,
        ["long_is_wrapped", "fine_is_precise", "small_is_a_tripod"]
    );
    // long_is_wrapped fired on stick and pen: 16 observations, 6 of them medium wraps.
    assert_eq!(rules[0]["rows"], 2);
    close(
        num(&rules[0], "first_observed"),
        0.5,
        "wrap rule first observed",
    );
    close(
        num(&rules[0]["suggestions"][0], "share"),
        6.0 / 16.0,
        "wrap share",
    );
    // fine_is_precise on pen: 4 of 8 in precision (tripod; writing tripod is not Cutkosky's).
    close(
        num(&rules[1]["suggestions"][0], "share"),
        0.5,
        "precision share",
    );
    close(
        num(&rules[2]["suggestions"][0], "share"),
        0.4,
        "tripod share",
    );
}

#[test]
fn text_markdown_and_html_say_the_same() {
    let t = run(&["evaluate", TINY[0], TINY[1], TINY[2]]);
    assert_eq!(t.status.code(), Some(0), "{}", stderr(&t));
    let text = stdout(&t);
    assert!(
        text.contains("first choice covers            38.1% of observations (mean per row 38.3%)"),
        "{text}"
    );
    assert!(
        text.contains("majority in the top 3          100.0% of rows"),
        "{text}"
    );
    assert!(
        text.contains("Medium Wrap  Medium Wrap 1, Tripod 1"),
        "{text}"
    );
    // The uncounted row is listed only with --rows all.
    assert!(!text.contains("box / holding"), "{text}");
    let all = stdout(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--rows", "all",
    ]));
    assert!(all.contains("box / holding: first none"), "{all}");

    let md = stdout(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--format", "md",
    ]));
    assert!(md.contains("| mean reciprocal rank | 0.556 |"), "{md}");
    assert!(md.contains("| Medium Wrap | 1 |  | 1 |"), "{md}");

    let html = stdout(&run(&[
        "evaluate", TINY[0], TINY[1], TINY[2], "--format", "html",
    ]));
    assert!(html.starts_with("<!DOCTYPE html>"), "{html}");
    // A heat map: the largest cell is full red, an empty one transparent, the diagonal outlined.
    assert!(
        html.contains("<td class=\"diag\" style=\"background: rgba(200, 30, 30, 1.000)\" title=\"Medium Wrap / Medium Wrap: 1\">1</td>"),
        "{html}"
    );
    assert!(html.contains("rgba(200, 30, 30, 0.000)"), "{html}");
    // Self-contained: no scripts, nothing fetched.
    for banned in ["<script", "http://", "https://", "<link"] {
        assert!(!html.contains(banned), "{banned} in the HTML");
    }
}

#[test]
fn output_is_deterministic() {
    let a = run(&["evaluate", TINY[0], TINY[1], TINY[2], "--format", "json"]);
    let b = run(&["evaluate", TINY[0], TINY[1], TINY[2], "--format", "json"]);
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn bad_tables_and_mappings_are_input_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let table = dir.path().join("t.csv");
    std::fs::write(
        &table,
        "object,a_cm,b_cm,c_cm,mass_g,n,grasps\nmug,10,8,8,300,2,tongs:2\n",
    )
    .expect("write");
    let t = table.to_string_lossy().to_string();
    let o = run(&["evaluate", &t, "--map", "tests/data/human/tiny.map.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("t.csv:2: unknown grasp `tongs`"),
        "{}",
        stderr(&o)
    );

    // No mapping beside the table: the default is named.
    std::fs::write(
        &table,
        "object,a_cm,b_cm,c_cm,mass_g,n,grasps\nmug,10,8,8,300,2,tripod:2\n",
    )
    .expect("write");
    let o = run(&["evaluate", &t]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("t.map.json"), "{}", stderr(&o));

    // A mapping setting a slot the schema does not have.
    let map = dir.path().join("t.map.json");
    std::fs::write(
        &map,
        r#"{"format": "prehensile.observation-map/1", "hand": "human",
            "object": [{"set": {"shape": "box(size: [{c}, {b}, {a}])", "colour": "red"}}],
            "task": []}"#,
    )
    .expect("write");
    let o = run(&["evaluate", &t, "--kb", "tests/data/human/tiny_kb"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`colour` is not a slot of object"),
        "{}",
        stderr(&o)
    );

    // A value the loader refuses names the row and shows the problem written for it.
    std::fs::write(
        &map,
        r#"{"format": "prehensile.observation-map/1", "hand": "human",
            "object": [{"set": {"shape": "box(size: [{c}, {b}, 0 cm])"}}], "task": []}"#,
    )
    .expect("write");
    let o = run(&["evaluate", &t, "--kb", "tests/data/human/tiny_kb"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("line 2 (mug)"), "{err}");
    assert!(
        err.contains("shape: box(size: [8 cm, 8 cm, 0 cm])"),
        "{err}"
    );
}

#[test]
fn calibrate_finds_the_hand_worked_fit_and_cross_validation_shows_it_does_not_carry_over() {
    let c = json_of(&run(&[
        "calibrate",
        TINY[0],
        TINY[1],
        TINY[2],
        "--folds",
        "2",
        "--format",
        "json",
    ]));
    assert_eq!(c["format"], "prehensile.calibration/1");
    assert_eq!(c["parameters"], 3);
    // Only the pen's likelihood depends on the factors (the stick and the bead have one
    // positive belief each, so p = 1 whatever it is): p(tripod) = y / (x + 2 y) is largest at
    // the grid's ends, x = 0.05 (the wrap), y = 0.95 (precision); the tripod's factor stays.
    let changes = c["changes"].as_array().expect("changes");
    assert_eq!(changes.len(), 2);
    assert_eq!(changes[0]["rule"], "long_is_wrapped");
    assert_eq!(changes[0]["to"], 0.05);
    assert_eq!(changes[1]["rule"], "fine_is_precise");
    assert_eq!(changes[1]["to"], 0.95);
    let current = -(8.0 * LN1000 + 4.0 * 3.2f64.ln());
    let fit = -(8.0 * LN1000 + 4.0 * (1.95f64 / 0.95).ln());
    close(num(&c["current"], "log_likelihood"), current, "current");
    close(num(&c["fit"], "log_likelihood"), fit, "fit");
    // Objects in name order (bead, box, pen, stick) alternate between two folds: the pen is
    // held out with the bead, and the stick alone cannot move the factors, so the pen is
    // predicted with the rules' own numbers: held out, the gain is nothing.
    close(
        num(&c["cross_validation"], "log_likelihood"),
        current,
        "cross-validated",
    );
    // With the fit the pen's majority (tripod) moves to rank 2.
    close(
        num(&c["fit"]["totals"], "mean_reciprocal_rank"),
        (1.0 + 0.5 + 1.0 / 3.0) / 3.0,
        "fit MRR",
    );
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read dir") {
        let e = e.expect("entry");
        let target = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("copy");
        }
    }
}

#[test]
fn calibrate_write_changes_only_the_numbers_and_keeps_every_comment() {
    let dir = tempfile::tempdir().expect("temp dir");
    let kb = dir.path().join("kb");
    copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/human/tiny_kb"),
        &kb,
    );
    let kb_s = kb.to_string_lossy().to_string();
    let rules = kb.join("rules/tiny.rules");
    let before = std::fs::read_to_string(&rules).expect("read");
    let o = run(&[
        "calibrate",
        TINY[0],
        "--map",
        "tests/data/human/tiny.map.json",
        "--kb",
        &kb_s,
        "--folds",
        "2",
        "--write",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("wrote 2 factors into 1 file under"),
        "{}",
        stderr(&o)
    );
    let after = std::fs::read_to_string(&rules).expect("read");
    let expected = before
        .replace(
            "suggest cutkosky.medium_wrap cf 0.6 // the wrap's evidence",
            "suggest cutkosky.medium_wrap cf 0.05 // the wrap's evidence",
        )
        .replace(
            "suggest cutkosky.precision cf 0.5",
            "suggest cutkosky.precision cf 0.95",
        );
    assert_ne!(before, expected);
    assert_eq!(after, expected);
    // The other files are untouched, and the rewritten rules give the fitted figures.
    let e = json_of(&run(&[
        "evaluate",
        TINY[0],
        "--map",
        "tests/data/human/tiny.map.json",
        "--kb",
        &kb_s,
        "--format",
        "json",
    ]));
    close(
        num(&e["totals"], "mean_reciprocal_rank"),
        (1.0 + 0.5 + 1.0 / 3.0) / 3.0,
        "MRR after --write",
    );
}

#[test]
fn calibrate_write_needs_a_kb_folder() {
    let o = run(&["calibrate", "tests/data/human/tiny.csv", "--write"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--kb"), "{}", stderr(&o));
}
