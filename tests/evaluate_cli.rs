//! `prehensile evaluate` and `prehensile calibrate` end to end on a four-row table whose every
//! figure is worked out by hand (tests/data/human/tiny.csv, tiny.map.json, tiny_kb/).
//!
//! The tiny knowledge base: three grasps (Medium Wrap #3 under power; Thumb-2 Finger #8 and
//! Tripod #14 under precision) and three rules: a part over 10 cm suggests the medium wrap
//! (cf 0.6), a task with dexterity >= 50 % suggests precision (0.5), a part under 5 cm the
//! tripod (0.4). Probabilities are the engine's: p = exp(4 b) / sum over the three grasps of
//! exp(4 b) (the default sharpness k = 4; the tiny rules set none).
//!
//! - stick (20 cm, hold; 6 medium wrap, 2 thumb-2 finger): wrap 0.6, the rest 0. First choice
//!   Medium Wrap, observed, share 6/8; majority Medium Wrap, rank 1; with Z = e^2.4 + 2,
//!   p(wrap) = e^2.4 / Z, p(thumb-2) = 1 / Z.
//! - pen (14 cm, use -> dexterity 80 %; 4 tripod, 3 writing tripod, 1 platform): wrap 0.6,
//!   thumb-2 0.5, tripod 0.5. First Medium Wrap, not observed; majority Tripod, rank 3;
//!   p(tripod) = e^2 / (e^2.4 + 2 e^2); writing tripod is no Cutkosky grasp (p 0, floored at
//!   1e-3); platform is unmatched and left out of the log-loss.
//! - bead (2 cm, hold; 3 thumb-2, 2 tripod): tripod 0.4. First Tripod, observed, share 2/5;
//!   majority Prismatic 2 Finger, rank 3 (ties in declaration order: wrap, then thumb-2);
//!   with Z = e^1.6 + 2, p(thumb-2) = 1 / Z, p(tripod) = e^1.6 / Z.
//! - box (8 cm, 2 observations): below the threshold of 5, so out of the totals; no rule
//!   fires, so no choice.
//!
//! Totals over the three counted rows: first observed 2/3; coverage (6 + 0 + 2) / 21;
//! mean share (0.75 + 0 + 0.4) / 3; first = majority 1/3; majority in the top 3 3/3;
//! MRR (1 + 1/3 + 1/3) / 3; log-loss the three rows' -ln p summed over their 20 matched
//! observations, over 20.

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

/// -ln p summed over the stick's observations (k = 4).
fn stick_loss() -> f64 {
    let z = 2.4f64.exp() + 2.0;
    -(6.0 * (2.4 - z.ln()) + 2.0 * -z.ln())
}

/// -ln p summed over the pen's matched observations.
fn pen_loss() -> f64 {
    let z = 2.4f64.exp() + 2.0 * 2.0f64.exp();
    -(4.0 * (2.0 - z.ln())) + 3.0 * LN1000
}

/// -ln p summed over the bead's observations.
fn bead_loss() -> f64 {
    let z = 1.6f64.exp() + 2.0;
    -(3.0 * -z.ln() + 2.0 * (1.6 - z.ln()))
}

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
    let loss = (stick_loss() + pen_loss() + bead_loss()) / 20.0;
    close(num(t, "log_loss"), loss, "log-loss");
    close(num(&e, "belief_sharpness"), 4.0, "k");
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
    close(num(stick, "log_loss"), stick_loss() / 8.0, "stick log-loss");

    assert_eq!(pen["first"], "Medium Wrap");
    assert_eq!(pen["majority"], "Tripod");
    assert_eq!(pen["observed"], false);
    assert_eq!(pen["top3_agreement"], true);
    assert_eq!(pen["unmatched"], 1);
    close(num(pen, "reciprocal_rank"), 1.0 / 3.0, "pen rr");
    close(num(pen, "log_loss"), pen_loss() / 7.0, "pen log-loss");

    assert_eq!(bead["first"], "Tripod");
    assert_eq!(bead["majority"], "Prismatic 2 Finger");
    assert_eq!(
        bead["top3"],
        serde_json::json!(["Tripod", "Medium Wrap", "Prismatic 2 Finger"])
    );
    close(num(bead, "share"), 0.4, "bead share");
    close(num(bead, "log_loss"), bead_loss() / 5.0, "bead log-loss");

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
fn calibrate_raises_the_likelihood_from_the_hand_worked_start_and_reports_held_out_figures() {
    let c = json_of(&run(&[
        "calibrate",
        TINY[0],
        TINY[1],
        TINY[2],
        "--folds",
        "2",
        "--min-objects",
        "1",
        "--format",
        "json",
    ]));
    assert_eq!(c["format"], "prehensile.calibration/1");
    assert_eq!(c["parameters"], 3);
    assert_eq!(c["too_few_objects"], 0);
    let current = -(stick_loss() + pen_loss() + bead_loss());
    close(num(&c["current"], "log_likelihood"), current, "current");
    close(num(&c, "sharpness"), 4.0, "the rules' k");
    // The search only accepts a gain, and k moves on its grid.
    let fit = num(&c["fit"], "log_likelihood");
    assert!(fit > current + 1.0, "fit {fit} against {current}");
    let k = num(&c, "fitted_sharpness");
    assert!(
        [
            0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0
        ]
        .contains(&k),
        "k {k}"
    );
    assert_eq!(c["fold_sharpness"].as_array().map(Vec::len), Some(2));
    // Every fitted factor keeps its sign and lies on the 0.05 grid.
    for ch in c["changes"].as_array().expect("changes") {
        let to = num(ch, "to");
        assert!(to > 0.0 && to < 1.0, "{ch}");
        close((to * 20.0).round() / 20.0, to, "on the grid");
    }
    // Held out, the fit cannot beat the fit itself on the rows it was fitted to.
    assert!(num(&c["cross_validation"], "log_likelihood") <= fit + 1e-9);
}

#[test]
fn calibrate_fits_no_factor_of_a_rule_seen_on_too_few_objects() {
    // Each tiny rule fires on the rows of one or two objects: none reaches 3.
    let c = json_of(&run(&[
        "calibrate",
        TINY[0],
        TINY[1],
        TINY[2],
        "--folds",
        "2",
        "--min-objects",
        "3",
        "--keep-sharpness",
        "--format",
        "json",
    ]));
    assert_eq!(c["parameters"], 0);
    assert_eq!(c["too_few_objects"], 3);
    assert_eq!(c["changes"], serde_json::json!([]));
    close(num(&c, "fitted_sharpness"), 4.0, "k kept");
    close(
        num(&c["fit"], "log_likelihood"),
        num(&c["current"], "log_likelihood"),
        "nothing fitted",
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
    let args = [
        "calibrate",
        TINY[0],
        "--map",
        "tests/data/human/tiny.map.json",
        "--kb",
        &kb_s,
        "--folds",
        "2",
        "--min-objects",
        "1",
        "--keep-sharpness",
    ];
    let mut json_args = args.to_vec();
    json_args.extend(["--format", "json"]);
    let c = json_of(&run(&json_args));
    let changes = c["changes"].as_array().expect("changes").clone();
    assert!(!changes.is_empty(), "{c}");
    let mut write_args = args.to_vec();
    write_args.push("--write");
    let o = run(&write_args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "wrote {} factor{} into 1 file under",
            changes.len(),
            if changes.len() == 1 { "" } else { "s" }
        )),
        "{}",
        stderr(&o)
    );
    let after = std::fs::read_to_string(&rules).expect("read");
    // Each rule's one suggest, as written, with its fitted number instead.
    let lines = [
        (
            "long_is_wrapped",
            "suggest cutkosky.medium_wrap cf 0.6 // the wrap's evidence",
        ),
        ("fine_is_precise", "suggest cutkosky.precision cf 0.5"),
        ("small_is_a_tripod", "suggest cutkosky.tripod cf 0.4"),
    ];
    let mut expected = before.clone();
    for ch in &changes {
        let (_, line) = lines
            .iter()
            .find(|(r, _)| ch["rule"] == *r)
            .expect("a tiny rule");
        let from = format!("cf {}", ch["from"]);
        let to = format!("cf {}", ch["to"]);
        expected = expected.replace(line, &line.replace(&from, &to));
    }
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
        num(&e["totals"], "log_loss"),
        num(&c["fit"]["totals"], "log_loss"),
        "log-loss after --write",
    );
    close(
        num(&e["totals"], "mean_reciprocal_rank"),
        num(&c["fit"]["totals"], "mean_reciprocal_rank"),
        "MRR after --write",
    );
}

#[test]
fn calibrate_write_needs_a_kb_folder() {
    let o = run(&["calibrate", "tests/data/human/tiny.csv", "--write"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--kb"), "{}", stderr(&o));
}
