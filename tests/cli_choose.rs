//! `prehensile choose` end to end, against the test knowledge base in tests/data/kb/mini.

use std::process::{Command, Output};

#[path = "support/cli.rs"]
mod cli;
use cli::{stderr, stdout};

fn choose(args: &[&str]) -> Output {
    cli::run(&[&["choose", "--kb", "tests/data/kb/mini"], args].concat())
}

#[test]
fn text_report_names_the_choice_and_explains_it() {
    let o = choose(&["tests/data/kb/problems/hammer.grasp"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains(
            "chosen: mini.medium_wrap \"Medium Wrap\" (#3), belief 0.8, probability 0.884, realised"
        ),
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

/// `choose` with the shipped knowledge base (or `--kb` given in `args`).
fn choose_shipped(args: &[&str]) -> Output {
    cli::run(&[&["choose"], args].concat())
}

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

#[test]
fn probabilities_are_a_distribution_over_the_eligible_grasps() {
    for tax in ["cutkosky", "feix"] {
        for file in [
            "examples/pen.grasp",
            "examples/mug.grasp",
            "examples/hammer.grasp",
        ] {
            let v = json(&choose_shipped(&[
                file,
                "--taxonomy",
                tax,
                "--format",
                "json",
            ]));
            let ranked = v["ranked"].as_array().unwrap();
            let total: f64 = ranked
                .iter()
                .map(|g| g["probability"].as_f64().unwrap())
                .sum();
            assert!((total - 1.0).abs() < 1e-9, "{tax} {file}: {total}");
            for g in ranked {
                if g["eligible"] == false {
                    assert_eq!(g["probability"].as_f64(), Some(0.0), "{}", g["node"]);
                }
            }
            // Ranked by belief, so by probability too.
            let eligible: Vec<&serde_json::Value> =
                ranked.iter().filter(|g| g["eligible"] == true).collect();
            for w in eligible.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                assert!(a["belief"].as_f64() >= b["belief"].as_f64());
                assert!(a["probability"].as_f64() >= b["probability"].as_f64());
            }
            assert_eq!(v["chosen"]["probability"], ranked[0]["probability"]);
        }
    }
}

#[test]
fn choose_in_feix_counts_the_cutkosky_evidence_and_shows_the_mapped_grasp() {
    let cut = json(&choose_shipped(&[
        "examples/hammer.grasp",
        "--format",
        "json",
    ]));
    let feix = json(&choose_shipped(&[
        "examples/hammer.grasp",
        "--taxonomy",
        "feix",
        "--format",
        "json",
    ]));
    assert_eq!(cut["taxonomy"], "cutkosky");
    assert_eq!(feix["taxonomy"], "feix");
    assert_eq!(feix["ranked"].as_array().unwrap().len(), 33);
    // Every Feix grasp with a Cutkosky counterpart has that grasp's belief and realisation,
    // unless a rule wrote evidence on the Feix grasp or its Feix ancestors too.
    let feix_nodes = feix["nodes"].as_array().unwrap();
    let own_feix_evidence = |g: &serde_json::Value| {
        g["path"].as_array().unwrap().iter().any(|name| {
            feix_nodes
                .iter()
                .find(|n| n["node"] == format!("feix.{}", name.as_str().unwrap()))
                .is_some_and(|n| !n["evidence"].as_array().unwrap().is_empty())
        })
    };
    let mut compared = 0;
    for g in feix["ranked"].as_array().unwrap() {
        let Some(m) = g["mapped"].as_array().unwrap().first() else {
            continue;
        };
        let c = cut["ranked"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["node"] == m["node"])
            .unwrap();
        assert_eq!(
            c["mapped"][0]["node"], g["node"],
            "the mapping holds both ways"
        );
        assert_eq!(c["realisation"], g["realisation"], "{}", g["node"]);
        if !own_feix_evidence(g) {
            let (a, b) = (c["belief"].as_f64().unwrap(), g["belief"].as_f64().unwrap());
            assert!((a - b).abs() < 1e-9, "{}: {a} against {b}", g["node"]);
            compared += 1;
        }
    }
    assert!(compared >= 10, "only {compared} grasps compared");
    // The text names the mapped grasp of the other taxonomy.
    let o = choose_shipped(&["examples/hammer.grasp", "--taxonomy", "feix"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("taxonomy: feix"), "{out}");
    assert!(out.contains("same as: cutkosky."), "{out}");
    assert!(
        out.contains("belief  probability  status    same as"),
        "{out}"
    );
}

#[test]
fn an_unknown_taxonomy_is_bad_input_with_a_suggestion() {
    let o = choose_shipped(&["examples/pen.grasp", "--taxonomy", "fiex"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("no such taxonomy"), "{e}");
    assert!(e.contains("did you mean `feix`?"), "{e}");
}

/// A copy of the shipped knowledge base with one more file in `rules/`, in a fresh folder.
fn kb_with(name: &str, file: &str, text: &str) -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("prehensile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for sub in ["rules", "taxonomy"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for e in std::fs::read_dir(root.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, dir.join(sub).join(p.file_name().unwrap())).unwrap();
            }
        }
    }
    std::fs::write(dir.join("rules").join(file), text).unwrap();
    dir
}

#[test]
fn a_rule_can_choose_a_feix_grasp_cutkosky_lacks() {
    let dir = kb_with(
        "feix-rule",
        "test.rules",
        r#"
rule pen_in_a_ring "A test rule: the pen is held in the Feix ring grasp (#31), which Cutkosky lacks."
when
  object.name == "pen"
then
  suggest feix.ring cf 1
end

hand feix_hand "A human hand whose answers are in Feix's taxonomy (test)" {
  kind: human
  fingers: 5
  opening: 0 mm .. 120 mm
  min_opening: 0 mm
  max_opening: 120 mm
  max_force: 350 N
  pinch_force: 70 N
  fist_width: 85 mm
  pad: [15 mm, 20 mm]
  pad_material: skin
  finger_length: 80 mm
  finger_width: 18 mm
  finger_thickness: 16 mm
  palm: [85 mm, 105 mm, 30 mm]
  realises: [feix.grasp]
  taxonomy: "feix"
}
"#,
    );
    let kb = dir.to_string_lossy().to_string();
    // The hand's slot says feix: no flag needed.
    let v = json(&choose_shipped(&[
        "examples/pen.grasp",
        "--kb",
        &kb,
        "--hand",
        "feix_hand",
        "--format",
        "json",
    ]));
    assert_eq!(v["taxonomy"], "feix");
    assert_eq!(v["chosen"]["node"], "feix.ring");
    assert_eq!(v["chosen"]["mapped"], serde_json::json!([]));
    assert!((v["chosen"]["belief"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // The rule's evidence is in the explanation, and the flag overrides the hand.
    let ex = &v["explanation"]["evidence"];
    assert!(
        ex.as_array()
            .unwrap()
            .iter()
            .any(|e| e["rule"] == "pen_in_a_ring" && e["node"] == "feix.ring"),
        "{ex}"
    );
    let cut = json(&choose_shipped(&[
        "examples/pen.grasp",
        "--kb",
        &kb,
        "--hand",
        "feix_hand",
        "--taxonomy",
        "cutkosky",
        "--format",
        "json",
    ]));
    assert_eq!(cut["taxonomy"], "cutkosky");
    assert_ne!(cut["chosen"]["node"], "feix.ring");
    let text = stdout(&choose_shipped(&[
        "examples/pen.grasp",
        "--kb",
        &kb,
        "--hand",
        "feix_hand",
    ]));
    assert!(
        text.contains("chosen: feix.ring \"Ring\" (#31), belief 1"),
        "{text}"
    );
    assert!(text.contains("same as: none"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
