//! `prehensile choose` end to end, against the test knowledge base in tests/data/kb/mini.

use std::process::{Command, Output};

fn choose(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("choose")
        .args(["--kb", "tests/data/kb/mini"])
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

#[test]
fn text_report_names_the_choice_and_explains_it() {
    let o = choose(&["tests/data/kb/problems/hammer.grasp"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("chosen: mini.medium_wrap \"Medium Wrap\" (#3), belief 0.8, realised"),
        "{out}"
    );
    assert!(
        out.contains("path: grasp > power > prismatic > medium_wrap"),
        "{out}"
    );
    assert!(
        out.contains("firing #1: rule long_part (rules/mini.rules:3:1)"),
        "{out}"
    );
    assert!(
        out.contains("object.diameter = 32 mm  (computed by geometry: cylinder primitive)"),
        "{out}"
    );
    assert!(
        out.contains("an obstacle is taller than hammer (rule obstacle_above)"),
        "{out}"
    );
}

#[test]
fn json_has_ranked_grasps_paths_and_explanation() {
    let o = choose(&["tests/data/kb/problems/hammer.grasp", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("valid JSON");
    assert_eq!(v["chosen"]["node"], "mini.medium_wrap");
    let ranked = v["ranked"].as_array().expect("ranked list");
    assert_eq!(ranked.len(), 5);
    assert_eq!(ranked[0]["node"], "mini.medium_wrap");
    assert!((ranked[0]["belief"].as_f64().unwrap() - 0.8).abs() < 1e-9);
    assert_eq!(
        ranked[0]["path"],
        serde_json::json!(["grasp", "power", "prismatic", "medium_wrap"])
    );
    assert_eq!(ranked[1]["node"], "mini.large_diameter");
    assert!((ranked[1]["belief"].as_f64().unwrap() - 0.2).abs() < 1e-9);
    // Precision grasps are excluded by heavy_part and rank last.
    let tripod = ranked.iter().find(|g| g["node"] == "mini.tripod").unwrap();
    assert_eq!(tripod["excluded"], true);
    assert_eq!(tripod["eligible"], false);
    let ex = &v["explanation"];
    assert_eq!(ex["node"], "mini.medium_wrap");
    assert_eq!(ex["evidence"].as_array().unwrap().len(), 2);
    assert_eq!(ex["firings"][0]["rule"], "long_part_is_wrapped");
    assert_eq!(ex["supporting"][0]["rule"], "long_part");
    assert_eq!(v["planner"][0]["fact"], "planner.safety_factor");
    // Same input, same bytes.
    let again = choose(&["tests/data/kb/problems/hammer.grasp", "--format", "json"]);
    assert_eq!(o.stdout, again.stdout);
}

#[test]
fn hand_override_changes_the_choice() {
    let o = choose(&[
        "tests/data/kb/problems/hammer.grasp",
        "--hand",
        "jaw",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["hand"], "jaw");
    assert_eq!(v["chosen"]["node"], "mini.medium_wrap");
    assert_eq!(v["chosen"]["realisation"], "approximated");
    let text = stdout(&choose(&[
        "tests/data/kb/problems/hammer.grasp",
        "--hand",
        "jaw",
    ]));
    assert!(text.contains("approximates this grasp"), "{text}");
}

#[test]
fn no_realisable_grasp_exits_1() {
    let o = choose(&["tests/data/kb/problems/nothing.grasp"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("chosen: none"));
    assert!(stderr(&o).contains("no grasp"));
}

#[test]
fn bad_input_exits_2_with_diagnostics() {
    let o = choose(&["tests/data/kb/problems/bad_unit.grasp"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("error[E0201]"), "{err}");
    assert!(
        err.contains("tests/data/kb/problems/bad_unit.grasp:4:8"),
        "{err}"
    );
    assert!(err.contains("^^^^^^"), "{err}");

    let o = choose(&["tests/data/kb/problems/bad_hand.grasp"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown hand `pawl`"));

    let o = choose(&["tests/data/kb/problems/hammer.grasp", "--hand", "pawl"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--hand pawl: no such hand in the library; it has: jaw, palm"),
        "{}",
        stderr(&o)
    );

    let o = choose(&["tests/data/kb/problems/missing.grasp"]);
    assert_eq!(o.status.code(), Some(2));

    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "choose",
            "--kb",
            "tests/data/kb/no_such_dir",
            "tests/data/kb/problems/hammer.grasp",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn shipped_knowledge_base_chooses_for_a_primitive() {
    let dir = std::env::temp_dir().join(format!("prehensile-choose-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("hammer.grasp");
    std::fs::write(
        &file,
        "object hammer { shape cylinder(diameter: 32 mm, length: 300 mm)  mass 450 g  material wood }\n\
         task pound { action: pound  force: high  dexterity: 10%  sensitivity: 10%  lift: true }\n\
         hand human\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .args(["choose", "--format", "json"])
        .arg(&file)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["chosen"]["node"], "cutkosky.medium_wrap");
    assert_eq!(v["ranked"].as_array().unwrap().len(), 16);
}

#[test]
fn explanation_questions_on_the_command_line() {
    let o = choose(&[
        "tests/data/kb/problems/hammer.grasp",
        "--why-not",
        "mini.tripod",
        "--compare",
        "mini.medium_wrap",
        "mini.large_diameter",
        "--why",
        "mini#1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("why not mini.tripod \"Tripod\" (#14)"),
        "{out}"
    );
    assert!(
        out.contains("excluded: rule heavy_part ruled out mini.precision"),
        "{out}"
    );
    assert!(
        out.contains("compare mini.medium_wrap with mini.large_diameter"),
        "{out}"
    );
    assert!(
        out.contains("why mini.large_diameter \"Large Diameter\" (#1): belief 0.2"),
        "{out}"
    );
    let o = choose(&[
        "tests/data/kb/problems/hammer.grasp",
        "--format",
        "json",
        "--why-not",
        "tripod",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["why_not"][0]["node"], "mini.tripod");
    assert_eq!(v["why_not"][0]["reasons"][0]["kind"], "excluded");
    let o = choose(&["tests/data/kb/problems/hammer.grasp", "--why", "nowhere"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("has no node `nowhere`"));
}

#[test]
fn mesh_objects_load_relative_to_the_problem_file() {
    // Run from another folder: the mesh path is relative to the problem file, not the cwd.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(std::env::temp_dir())
        .arg("choose")
        .arg("--kb")
        .arg(root.join("tests/data/kb/mini"))
        .arg(root.join("tests/data/kb/problems/domino.grasp"))
        .args(["--format", "json"])
        .output()
        .unwrap();
    // No rule gives evidence for a tile in a jaw: exit 1, but the facts are the mesh's.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fact = |name: &str| {
        v["facts"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["fact"] == name)
            .map(|f| f["text"].as_str().unwrap_or_default().to_string())
            .unwrap_or_default()
    };
    assert_eq!(fact("object.primitive"), "mesh");
    assert_eq!(fact("object.length"), "50.8 mm");
    assert_eq!(fact("object.width"), "25.4 mm");
    assert_eq!(fact("object.thickness"), "6.35 mm");
    assert_eq!(fact("object.mass"), "10 g");
    assert_eq!(fact("object.watertight"), "true");

    let o = choose(&["tests/data/kb/problems/missing_mesh.grasp"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("missing_mesh.grasp:2:3"), "{err}");
    assert!(err.contains("none_such.obj"), "{err}");
}
