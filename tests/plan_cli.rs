//! `prehensile plan` end to end through the binary: the JSON keys scripts rely on, the exit codes
//! (0 a grasp, 1 none, 2 bad input), --output, --hand, determinism, the batch mode, and a
//! snapshot of the JSON schema.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

#[path = "support/cli.rs"]
mod cli;
use cli::{stderr, stdout};

fn run(args: &[&str]) -> Output {
    cli::run(&[&["plan"], args].concat())
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", stdout(o)))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prehensile-plan-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn vec3(v: &Value) -> bool {
    v.as_array()
        .is_some_and(|a| a.len() == 3 && a.iter().all(Value::is_f64))
}

#[test]
fn json_has_every_key_scripts_rely_on() {
    let o = run(&["examples/box_wall.grasp", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["schema"], "prehensile.plan/2");
    assert_eq!(v["status"], "ok");
    assert!(v["grasp_type"]["number"].is_u64());
    assert!(
        v["grasp_type"]["path"]
            .as_array()
            .is_some_and(|p| p.first() == Some(&Value::from("grasp")))
    );
    let g = &v["grip"];
    for k in ["position", "approach", "closing"] {
        assert!(vec3(&g[k]), "grip.{k}: {}", g[k]);
    }
    assert!(g["orientation"].as_array().is_some_and(|q| q.len() == 4));
    assert!(g["width"].as_f64().is_some_and(|w| w > 0.0 && w <= 0.085));
    assert!(g["force"].as_f64().is_some_and(|f| f > 0.0));
    let contacts = g["contacts"].as_array().expect("grip.contacts");
    assert_eq!(contacts.len(), 2);
    for c in contacts {
        assert!(vec3(&c["point"]) && vec3(&c["normal"]) && c["area"].is_f64());
    }
    assert!(v["alternatives"].as_array().is_some_and(|a| !a.is_empty()));
    assert!(v["rejected"]["total"].is_u64());
    assert!(v["rejected"]["by_reason"].is_array());
    // moveit_msgs/Grasp fields.
    let m = &v["moveit"];
    assert_eq!(m["frame_id"], "world");
    assert_eq!(m["grasp_pose"]["position"], g["position"]);
    assert_eq!(m["pre_grasp_approach"]["direction"], g["approach"]);
    assert_eq!(m["grasp_posture"]["width"], g["width"]);
    assert!(m["pre_grasp_posture"]["width"].as_f64() >= g["width"].as_f64());
    assert_eq!(v["phases"].as_array().map(Vec::len), Some(4), "four phases");
    assert!(v["explanation"]["node"].is_string());
    assert!(v["settings"]["weights"]["force"].is_f64());
}

#[test]
fn text_names_the_grasp_the_grip_and_the_phases() {
    let o = run(&["examples/box_wall.grasp"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = stdout(&o);
    for needle in [
        "status: ok",
        "grasp type: cutkosky.",
        "grip:",
        "margins:",
        "translational slip",
        "score ",
        "phases:",
        "  approach:",
        "  stable grasp:",
        "rejected:",
        "approach_blocked_obstacle",
    ] {
        assert!(t.contains(needle), "missing {needle:?} in\n{t}");
    }
}

#[test]
fn no_grasp_exits_1_and_says_why() {
    let o = run(&["tests/data/planner/corner_mu05.grasp", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["status"], "no_grasp");
    assert!(v["grip"].is_null());
    assert_eq!(v["rejected"]["by_reason"][0]["reason"], "friction_cone");
    assert!(stderr(&o).contains("no grasp"));
}

#[test]
fn bad_input_exits_2() {
    let missing = run(&["tests/data/planner/no_such_file.grasp"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("error"), "{}", stderr(&missing));
    let bad_unit = run(&["tests/data/kb/problems/bad_unit.grasp"]);
    assert_eq!(bad_unit.status.code(), Some(2), "{}", stderr(&bad_unit));
    let no_args = run(&[]);
    assert_eq!(no_args.status.code(), Some(2));
    let unknown_hand = run(&["examples/ball.grasp", "--hand", "octopus"]);
    assert_eq!(unknown_hand.status.code(), Some(2));
    assert!(stderr(&unknown_hand).contains("octopus"));
}

#[test]
fn md_and_html_reports_go_to_standard_output() {
    // The reports themselves are tested in tests/report_*.rs.
    for (f, start) in [("md", "# Grasp plan: "), ("html", "<!DOCTYPE html>")] {
        let o = run(&["examples/ball.grasp", "--format", f]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).starts_with(start), "{}", stdout(&o));
    }
}

#[test]
fn output_and_hand_options() {
    let d = scratch("output");
    let out = d.join("plan.json");
    let o = run(&[
        "examples/box_wall.grasp",
        "--hand",
        "franka",
        "--format",
        "json",
        "--output",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(o.stdout.is_empty());
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("JSON");
    assert_eq!(v["hand"]["name"], "franka");
    assert!(v["notes"].as_array().is_some_and(|n| {
        n.iter()
            .any(|x| x.as_str().unwrap_or("").contains("--hand franka"))
    }));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    for f in ["examples/mug.grasp", "examples/ball.grasp"] {
        let a = run(&[f, "--format", "json"]);
        let b = run(&[f, "--format", "json"]);
        assert_eq!(a.status.code(), Some(0));
        assert_eq!(a.stdout, b.stdout, "{f} differs between runs");
        let ta = run(&[f]);
        let tb = run(&[f]);
        assert_eq!(ta.stdout, tb.stdout, "{f} text differs between runs");
    }
}

#[test]
fn batch_plans_a_folder_in_order_and_reports_bad_files() {
    let d = scratch("batch");
    for f in ["box_wall.grasp", "ball.grasp"] {
        std::fs::copy(repo("examples").join(f), d.join(f)).expect("copies");
    }
    std::fs::write(
        d.join("broken.grasp"),
        "object x { shape box(size: [1 kg]) }\n",
    )
    .expect("writes");
    let o = run(&["--batch", d.to_str().expect("utf-8 path")]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let lines: Vec<Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is JSON"))
        .collect();
    assert_eq!(lines.len(), 3);
    // Sorted by name: ball, box_wall, broken.
    assert!(
        lines[0]["file"]
            .as_str()
            .unwrap_or("")
            .ends_with("ball.grasp")
    );
    assert_eq!(lines[0]["status"], "ok");
    assert!(
        lines[1]["file"]
            .as_str()
            .unwrap_or("")
            .ends_with("box_wall.grasp")
    );
    assert_eq!(lines[1]["status"], "ok");
    assert_eq!(lines[2]["status"], "error");
    assert!(lines[2]["error"].as_str().is_some_and(|e| !e.is_empty()));
    assert!(
        stderr(&o).contains("3 files: 2 ok, 0 no_grasp, 0 non_prehensile, 1 error"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_hook_a_jaw_cannot_execute_is_non_prehensile_and_exits_1() {
    // The mug is thicker than the franka opens, so the rules choose a hook by its handle.
    let o = run(&["examples/mug.grasp", "--hand", "franka", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["status"], "non_prehensile");
    assert_eq!(v["grasp_type"]["number"], 15);
    assert!(v["grip"].is_null() && v["moveit"].is_null());
    assert_eq!(v["non_prehensile"]["mode"], "hook");
    let reason = v["reason"].as_str().unwrap_or("");
    assert!(
        reason.contains("hook") && reason.contains("franka"),
        "{reason}"
    );
    assert!(
        stderr(&o).contains("non-prehensile, no grip"),
        "{}",
        stderr(&o)
    );
    let t = run(&["examples/mug.grasp", "--hand", "franka"]);
    assert_eq!(t.status.code(), Some(1));
    assert!(
        stdout(&t).contains("status: non_prehensile"),
        "{}",
        stdout(&t)
    );
}

#[test]
fn a_batch_counts_each_status() {
    let d = scratch("statuses");
    let list = d.join("problems.txt");
    std::fs::write(
        &list,
        format!(
            "{}\n{}\n{}\n",
            repo("tests/data/planner/corner_mu05.grasp").display(),
            repo("examples/ball.grasp").display(),
            repo("tests/data/planner/push_jaw.grasp").display()
        ),
    )
    .expect("writes");
    let o = run(&["--batch", list.to_str().expect("utf-8 path")]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let status: Vec<String> = stdout(&o)
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).expect("JSON")["status"]
                .as_str()
                .unwrap_or("")
                .to_string()
        })
        .collect();
    assert_eq!(status, ["no_grasp", "ok", "non_prehensile"]);
    assert!(
        stderr(&o).contains("3 files: 1 ok, 1 no_grasp, 1 non_prehensile, 0 error"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn batch_reads_a_list_and_exits_1_on_no_grasp() {
    let d = scratch("list");
    let list = d.join("problems.txt");
    std::fs::write(
        &list,
        format!(
            "# two problems\n{}\n\n{}\n",
            repo("tests/data/planner/corner_mu05.grasp").display(),
            repo("examples/ball.grasp").display()
        ),
    )
    .expect("writes");
    let out = d.join("out.jsonl");
    let o = run(&[
        "--batch",
        list.to_str().expect("utf-8 path"),
        "--output",
        out.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).expect("written");
    let status: Vec<String> = text
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).expect("JSON")["status"]
                .as_str()
                .unwrap_or("")
                .to_string()
        })
        .collect();
    assert_eq!(status, ["no_grasp", "ok"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Every key path of a JSON value with its type; arrays merge their elements' shapes.
fn shape(v: &Value, path: &str, out: &mut Vec<String>) {
    let kind = match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(n) if n.is_f64() => "number",
        Value::Number(_) => "integer",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    };
    let line = format!("{path}: {kind}");
    if !out.contains(&line) {
        out.push(line);
    }
    match v {
        Value::Array(items) => {
            for i in items {
                shape(i, &format!("{path}[]"), out);
            }
        }
        Value::Object(map) => {
            for (k, x) in map {
                shape(x, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn json_schema_snapshot() {
    // The keys and their types (the values change with the rules; the schema may not without a
    // new version). The explanation is the engine's (engine::Why) and is left out.
    let o = run(&["examples/mug.grasp", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut v = json(&o);
    if let Some(m) = v.as_object_mut() {
        m.insert("explanation".into(), Value::String("engine::Why".into()));
    }
    let mut lines = Vec::new();
    shape(&v, "", &mut lines);
    insta::assert_snapshot!("plan_json_schema", lines.join("\n"));
    // The grip and its moveit form on a primitive, values included.
    let o = run(&["examples/box_wall.grasp", "--format", "json"]);
    let v = json(&o);
    let part = serde_json::json!({
        "grip": v["grip"],
        "moveit": v["moveit"],
        "translational": v["margins"]["translational"],
        "rejected": v["rejected"],
    });
    insta::assert_snapshot!(
        "plan_json_box_wall_grip",
        serde_json::to_string_pretty(&part).expect("serialises")
    );
}

#[test]
fn a_bad_hand_option_or_output_folder_is_a_usage_error_that_says_which() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_prehensile"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .output()
            .expect("the binary runs")
    };
    let o = run(&["plan", "examples/mug.grasp", "--hand", "frank"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--hand frank: no such hand") && e.contains("did you mean `franka`?"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    for out in [
        "/nonexistent-prehensile/x.txt",
        "/nonexistent-prehensile/x.md",
    ] {
        let mut args = vec!["plan", "examples/box_wall.grasp", "--output", out];
        if out.ends_with(".md") {
            args.extend(["--format", "md"]);
        }
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{out}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(&format!("cannot write {out}")), "{e}");
    }
}

#[test]
fn a_bad_pose_is_an_input_error_at_its_span() {
    let dir = std::env::temp_dir().join(format!("prehensile-pose-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (pose, needle) in [
        (
            "rpy(at: [2 km, 0 mm, 0 mm])",
            "more than 1 km from the origin",
        ),
        ("rpy(roll: 5 mm)", "must be an angle"),
        ("3", "`pose` takes rpy("),
        ("rpy(spin: 3 deg)", "has no parameter `spin`"),
    ] {
        let file = dir.join("pose.grasp");
        std::fs::write(
            &file,
            format!(
                "object o {{ shape box(size: [40 mm, 50 mm, 60 mm])\n  pose {pose}\n  mass 1 kg }}\ntask lift {{ }}\nhand robotiq_2f85\n"
            ),
        )
        .expect("write");
        let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
            .args(["plan"])
            .arg(&file)
            .output()
            .expect("the binary runs");
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{pose}: {e}");
        assert!(
            e.contains(needle) && e.contains("pose.grasp:2:"),
            "{pose}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_size_or_mass_is_refused_at_its_own_value() {
    let dir = std::env::temp_dir().join(format!("prehensile-size-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // (object body, the message, the line:col of the offending value)
    for (body, needle, at) in [
        (
            "shape sphere(diameter: 0 mm)\n  mass 1 kg",
            "diameter must be positive, got 0 m",
            "size.grasp:2:26",
        ),
        (
            "shape cone(diameter: 30 mm, length: -5 mm)\n  mass 1 kg",
            "length must be positive, got -5 mm",
            "size.grasp:2:39",
        ),
        (
            "shape box(size: [40 mm, 0 mm, 60 mm])\n  mass 1 kg",
            "size must be three positive lengths",
            "size.grasp:2:19",
        ),
        (
            "shape box(size: [40 mm, 50 mm, 60 mm])\n  mass -1 g",
            "mass must be positive",
            "size.grasp:3:8",
        ),
        (
            "shape box(size: [40 mm, 50 mm, 60 mm])\n  density 0 kg/m^3",
            "density must be positive",
            "size.grasp:3:11",
        ),
    ] {
        let file = dir.join("size.grasp");
        std::fs::write(
            &file,
            format!("object o {{\n  {body}\n}}\ntask lift {{ }}\nhand robotiq_2f85\n"),
        )
        .expect("write");
        let o = run(&[file.to_str().expect("utf-8 temp path")]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{body}: {e}");
        assert!(e.contains(needle) && e.contains(at), "{body}: {e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_is_not_a_problem_file() {
    for cmd in ["plan", "choose"] {
        let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
            .args([cmd, "examples"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("the binary runs");
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {e}");
        assert!(e.contains("examples: is a folder"), "{cmd}: {e}");
        assert!(o.stdout.is_empty(), "{cmd} planned something");
    }
}
