//! End-to-end runs of `prehensile quality`: file, `-` and standard input, single grasps and
//! lists, the exit-code contract, error messages that name the contact and field, `--help`, and
//! byte-for-byte determinism.

use std::path::PathBuf;
use std::process::Output;

use serde_json::Value;

#[path = "support/cli.rs"]
mod cli;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/quality")
        .join(name)
}

fn run(args: &[&str], stdin: Option<&str>) -> Output {
    let args = [&["quality"], args].concat();
    // The input is written even when the binary refuses its options before reading it: a
    // broken pipe then is the test's business, not a failure (cli::run_with_input ignores it).
    match stdin {
        Some(text) => cli::run_with_input(&args, text),
        None => cli::run(&args),
    }
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 output")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("utf-8 errors")
}

fn json(o: &Output) -> Value {
    serde_json::from_str(&stdout(o)).expect("the output is JSON")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

#[test]
fn cube_from_a_file() {
    let path = data("cube_faces.json");
    let o = run(&[path.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["force_closure"], Value::Bool(true));
    assert_eq!(v["rank"], 6);
    assert!((num(&v, "epsilon_l1") - 0.4082483).abs() < 5e-8);
    assert!(num(&v, "epsilon_linf") >= num(&v, "epsilon_l1"));
    assert_eq!(num(&v, "distance_to_hull"), 0.0);
    assert_eq!(v["conventions"]["edges"], 8);
    assert_eq!(v["conventions"]["contact"], "hard");
    assert_eq!(v["contacts"].as_array().unwrap().len(), 6);
    assert_eq!(v["wrench_count"], 48);
    // The keys the brief fixes come first, in order.
    let text = stdout(&o);
    let pos = |k: &str| text.find(&format!("\"{k}\"")).unwrap();
    assert!(pos("force_closure") < pos("rank"));
    assert!(pos("rank") < pos("epsilon_l1"));
    assert!(pos("epsilon_l1") < pos("epsilon_linf"));
    assert!(pos("epsilon_linf") < pos("distance_to_hull"));
    insta::with_settings!({snapshot_path => "data/quality/snapshots", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!("cube_faces", text);
    });
}

#[test]
fn stdin_dash_and_file_agree_and_repeat_byte_for_byte() {
    let path = data("tetrahedron_tangents.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let a = run(&[path.to_str().unwrap()], None);
    let b = run(&["-"], Some(&text));
    let c = run(&[], Some(&text));
    let d = run(&[path.to_str().unwrap()], None);
    for o in [&a, &b, &c, &d] {
        assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    }
    assert_eq!(a.stdout, b.stdout);
    assert_eq!(a.stdout, c.stdout);
    assert_eq!(a.stdout, d.stdout);
    let v = json(&a);
    assert!(
        (num(&v, "epsilon_l1") - 0.3430275).abs() > 1e-4,
        "tangents change the edges"
    );
    assert_eq!(v["contacts"][0]["tangent_source"], "given");
}

#[test]
fn a_list_gives_a_list() {
    let path = data("batch.json");
    let o = run(&[path.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let items = v.as_array().expect("a list out");
    assert_eq!(items.len(), 3);
    let fc: Vec<bool> = items
        .iter()
        .map(|g| g["force_closure"].as_bool().unwrap())
        .collect();
    assert_eq!(fc, vec![true, false, true]);
    let ranks: Vec<u64> = items.iter().map(|g| g["rank"].as_u64().unwrap()).collect();
    assert_eq!(ranks, vec![3, 5, 6]);
    assert!((num(&items[0], "epsilon_l1") - 1.0 / 3.0).abs() < 1e-9);
    assert_eq!(items[0]["conventions"]["space"], "planar");
    assert_eq!(items[1]["nguyen"]["antipodal"], Value::Bool(true));
    assert!(items[1]["unresisted_wrench"].is_array());
    assert!(items[2]["conventions"]["torsion_gamma"].as_f64().unwrap() > 0.0);
    // Volumes: the planar pair at (+-2, 0) with torque scale 1/2 is DOMAIN.md's 8 mu^2 / 3;
    // two hard contacts in 3-D span a flat hull; soft ones a full one.
    assert!((num(&items[0], "volume_l1") - 8.0 * 0.25 / 3.0).abs() < 1e-11);
    assert_eq!(items[0]["volume_status"], "converged");
    assert_eq!(
        (num(&items[1], "volume_l1"), &items[1]["volume_status"]),
        (0.0, &Value::from("flat"))
    );
    assert!(num(&items[2], "volume_l1") > 0.0);
    assert!(
        items[0].get("robust").is_none(),
        "robust only when asked for"
    );
    let empty = run(&[], Some("[]"));
    assert_eq!(empty.status.code(), Some(0));
    assert_eq!(json(&empty), Value::Array(Vec::new()));
}

fn rejected(input: &str, needle: &str) {
    let o = run(&[], Some(input));
    assert_eq!(o.status.code(), Some(2), "{input}: {}", stdout(&o));
    assert!(o.stdout.is_empty(), "{input}: nothing on stdout");
    let e = stderr(&o);
    assert!(
        e.contains(needle),
        "{input}: `{e}` should mention `{needle}`"
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_input_is_rejected_with_the_contact_and_field() {
    let path = data("bad_zero_normal.json");
    let o = run(&[path.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("contacts[1].normal") && e.contains("non-zero"),
        "{e}"
    );
    assert!(e.contains("bad_zero_normal.json"), "{e}");
    let two = r#"{"point": [1, 0, 0], "normal": [-1, 0, 0]}"#;
    rejected(
        &format!(r#"{{"contacts": [{two}, {{"point": [0, 0], "normal": [1, 0, 0]}}]}}"#),
        "contacts[1].point",
    );
    rejected(
        &format!(r#"{{"contacts": [{two}, {{"point": [0, 0, 0], "normal": [1, 0]}}]}}"#),
        "contacts[1].normal",
    );
    rejected(
        r#"{"contacts": [{"point": [0, 0, 0], "normal": [NaN, 0, 1]}]}"#,
        "invalid JSON",
    );
    rejected(
        &format!(r#"{{"contacts": [{two}], "mu": -0.1}}"#),
        "mu: must be >= 0",
    );
    rejected(&format!(r#"{{"contacts": [{two}], "edges": 1}}"#), "edges");
    rejected(
        &format!(r#"{{"contacts": [{two}], "torque_scale": 0}}"#),
        "torque_scale",
    );
    rejected(
        &format!(r#"{{"contacts": [{two}], "contact": "sticky"}}"#),
        "contact",
    );
    rejected(
        &format!(r#"{{"contacts": [{two}], "contact": "soft"}}"#),
        "patch_radius",
    );
    rejected(
        &format!(r#"{{"contacts": [{two}], "mu_": 1}}"#),
        "mu_: unknown field",
    );
    rejected(
        r#"{"contacts": [{"point": [0, 0, 0], "normal": [0, 0, 1], "tangent": [0, 0, 2]}]}"#,
        "contacts[0].tangent",
    );
    rejected(
        r#"{"contacts": [{"point": [1e999, 0, 0], "normal": [0, 0, 1]}]}"#,
        "invalid JSON",
    );
    rejected(
        r#"{"contacts": [{"point": [0, 0, 0]}]}"#,
        "contacts[0].normal: missing",
    );
    rejected(r#"{"mu": 0.5}"#, "contacts: missing");
    rejected(
        &format!(r#"[{{"contacts": [{two}]}}, {{"contacts": [{two}], "mu": "high"}}]"#),
        "grasp 1: mu",
    );
    rejected("", "invalid JSON");
    rejected("42", "expected an object");
    rejected(&"[".repeat(10_000), "invalid JSON");
    let missing = run(&["/nonexistent/grasp.json"], None);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("/nonexistent/grasp.json"));
}

#[test]
fn help_documents_the_format() {
    let o = cli::run(&["quality", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let h = stdout(&o);
    for needle in [
        "contacts",
        "normal",
        "tangent",
        "edges",
        "torque_scale",
        "center",
        "patch_radius",
        "INTO the object",
        "epsilon_l1",
        "distance_to_hull",
        "cone edge j = n + mu",
        "EXIT STATUS",
        "third_finger",
        "feasible_locations",
        "volume_l1",
        "--robust",
        "--samples",
        "Wilson",
        "uniformly",
    ] {
        assert!(h.contains(needle), "--help lacks `{needle}`:\n{h}");
    }
}

/// The seed's figure 8: fingers on parallel faces, offset beyond their cones, and two places for
/// a third finger: on the side face below finger 2 (works) and on the top (cannot).
const THIRD: &str = r#"{"contacts": [{"point": [-1, 0], "normal": [1, 0]},
                                     {"point": [1, 1.5], "normal": [-1, 0]}],
  "mu": 0.5,
  "third_finger": {"candidates": [{"point": [1, -0.5], "normal": [-1, 0]},
                                  {"point": [0, 2], "normal": [0, -1]}]}}"#;

/// Solves the pair's statics for a given third-finger force by hand: f1 + f2 + f3 = 0, moments
/// about the origin, and the squeeze (f1 . u - f2 . u) / 2 = 1. Returns (f1, f2).
fn pair_forces(p1: [f64; 2], p2: [f64; 2], q: [f64; 2], f3: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let d = [p2[0] - p1[0], p2[1] - p1[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let u = [d[0] / l, d[1] / l];
    // Unknowns x = (f1x, f1y, f2x, f2y).
    let a = nalgebra::Matrix4::new(
        1.0,
        0.0,
        1.0,
        0.0, //
        0.0,
        1.0,
        0.0,
        1.0, //
        -p1[1],
        p1[0],
        -p2[1],
        p2[0], //
        u[0] / 2.0,
        u[1] / 2.0,
        -u[0] / 2.0,
        -u[1] / 2.0,
    );
    let b = nalgebra::Vector4::new(-f3[0], -f3[1], -cross(q, f3), 1.0);
    let x = a.lu().solve(&b).expect("the statics are solvable");
    ([x[0], x[1]], [x[2], x[3]])
}

/// The angle of `f` from the inward normal `n`, in radians (pi when it pulls); 0 for a force
/// that vanishes (a vertex of the region where one finger's force is zero).
fn off_normal(f: [f64; 2], n: [f64; 2]) -> f64 {
    if f[0].hypot(f[1]) < 1e-9 {
        return 0.0;
    }
    let dot = f[0] * n[0] + f[1] * n[1];
    let cross = n[0] * f[1] - n[1] * f[0];
    cross.atan2(dot).abs()
}

#[test]
fn a_third_finger_restores_the_offset_pair_inside_every_cone() {
    let o = run(&[], Some(THIRD));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["nguyen"]["antipodal"], false);
    let t = &v["third_finger"];
    assert_eq!(t["squeeze_holds"], false);
    assert_eq!(t["feasible_locations"], serde_json::json!([0]));
    assert_eq!(t["candidates"][1]["feasible"], false);
    let phi = 0.5f64.atan();
    let side = &t["candidates"][0];
    let [lo, hi] = [0, 1].map(|i| side["direction_from_normal"][i].as_f64().expect("angle"));
    assert!(
        -phi - 1e-9 <= lo && lo < hi && hi <= phi + 1e-9,
        "{lo} {hi}"
    );
    // Every vertex of the working region holds the part with all three forces in their cones,
    // checked by solving the statics here, independently of the solver.
    let region = side["region"].as_array().expect("a region");
    assert!(region.len() >= 3, "{region:?}");
    let mut least = f64::INFINITY;
    for r in region {
        let f3 = [0, 1].map(|i| r[i].as_f64().expect("a number"));
        let (f1, f2) = pair_forces([-1.0, 0.0], [1.0, 1.5], [1.0, -0.5], f3);
        for (f, n) in [(f1, [1.0, 0.0]), (f2, [-1.0, 0.0]), (f3, [-1.0, 0.0])] {
            assert!(
                off_normal(f, n) <= phi + 1e-7,
                "{f:?} leaves its cone at {r}"
            );
        }
        least = least.min((f3[0] * f3[0] + f3[1] * f3[1]).sqrt());
    }
    let min = num(side, "magnitude_min");
    let max = num(side, "magnitude_max");
    assert!(
        0.0 < min && min <= least + 1e-9 && least < max,
        "{min} {least} {max}"
    );
    // A push from above never works: sample its whole cone and magnitudes.
    for k in 0..=40 {
        let a = -phi + 2.0 * phi * f64::from(k) / 40.0;
        for m in [0.1, 0.5, 1.0, 2.0, 5.0] {
            let f3 = [m * a.sin(), -m * a.cos()];
            let (f1, f2) = pair_forces([-1.0, 0.0], [1.0, 1.5], [0.0, 2.0], f3);
            let held = off_normal(f1, [1.0, 0.0]) <= phi && off_normal(f2, [-1.0, 0.0]) <= phi;
            assert!(!held, "a push from above at {a} rad x {m} holds");
        }
    }
    // Without the request the output has no third_finger key (the format is unchanged).
    let plain = THIRD.replace(
        r#",
  "third_finger": {"candidates": [{"point": [1, -0.5], "normal": [-1, 0]},
                                  {"point": [0, 2], "normal": [0, -1]}]}"#,
        "",
    );
    let p = json(&run(&[], Some(&plain)));
    assert!(
        p.get("third_finger").is_none() && p.get("nguyen").is_some(),
        "{p}"
    );
}

#[test]
fn bad_third_finger_requests_name_their_field() {
    let pair = r#""contacts": [{"point": [-1, 0], "normal": [1, 0]}, {"point": [1, 1.5], "normal": [-1, 0]}]"#;
    rejected(
        &format!(
            r#"{{{pair}, "third_finger": {{"candidates": [{{"point": [1], "normal": [-1, 0]}}]}}}}"#
        ),
        "third_finger.candidates[0].point",
    );
    rejected(
        &format!(
            r#"{{{pair}, "third_finger": {{"candidates": [{{"point": [1, 0], "normal": [0, 0]}}]}}}}"#
        ),
        "third_finger.candidates[0].normal",
    );
    rejected(
        &format!(r#"{{{pair}, "third_finger": {{"candidates": []}}}}"#),
        "third_finger.candidates",
    );
    rejected(
        &format!(
            r#"{{{pair}, "third_finger": {{"candidates": [{{"point": [1, 0], "normal": [-1, 0]}}], "mu": -1}}}}"#
        ),
        "third_finger.mu",
    );
    rejected(
        &format!(
            r#"{{{pair}, "third_finger": {{"candidates": [{{"point": [1, 0], "normal": [-1, 0]}}], "spin": 1}}}}"#
        ),
        "third_finger.spin: unknown field",
    );
    rejected(
        r#"{"contacts": [{"point": [1, 0, 0], "normal": [-1, 0, 0]}, {"point": [-1, 0, 0], "normal": [1, 0, 0]}], "third_finger": {"candidates": []}}"#,
        "third_finger: the third-finger analysis is planar",
    );
    rejected(
        r#"{"contacts": [{"point": [1, 0], "normal": [-1, 0]}], "third_finger": {"candidates": [{"point": [1, 0], "normal": [-1, 0]}]}}"#,
        "this grasp has 1 contacts",
    );
}

#[test]
fn robust_figure_on_request_repeats_byte_for_byte() {
    // A soft pair whose faces meet 20 deg off parallel with mu 0.2 (friction angle 11.3 deg):
    // inside the cones, but tilts of 3 deg and mu -20 % push some trials out.
    let grasp = r#"{"contacts": [{"point": [0.03, 0, 0], "normal": [-0.9848, 0.1736, 0]},
                                 {"point": [-0.03, 0, 0], "normal": [1, 0, 0]}],
                    "mu": 0.2, "contact": "soft", "patch_radius": 0.004, "torque_scale": 30}"#;
    let args = ["--robust", "--samples", "400"];
    let a = run(&args, Some(grasp));
    let b = run(&args, Some(grasp));
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let v = json(&a);
    let r = &v["robust"];
    assert_eq!(r["samples"], 400);
    let p = num(r, "probability");
    assert!(p > 0.0 && p < 1.0, "{r}");
    assert_eq!(
        p,
        r["force_closure"].as_f64().unwrap() / 400.0,
        "the share of trials"
    );
    let lo = r["interval"][0].as_f64().unwrap();
    let hi = r["interval"][1].as_f64().unwrap();
    assert!(lo < p && p < hi);
    assert_eq!(r["friction_noise"], "uniform");
    assert!(r["epsilon_mean"].is_null());
    // Nominally in force closure (Nguyen's margin is 11.3 - 10 deg).
    assert_eq!(v["force_closure"], Value::Bool(true));
    let quiet = run(
        &[
            "--robust",
            "--samples",
            "50",
            "--position-sigma",
            "0",
            "--orientation-sigma",
            "0",
            "--friction-spread",
            "0",
            "--robust-epsilon",
        ],
        Some(grasp),
    );
    let q = json(&quiet);
    assert_eq!(num(&q["robust"], "probability"), 1.0);
    assert!((num(&q["robust"], "epsilon_mean") - num(&q, "epsilon_l1")).abs() < 1e-9);
    let seeded = json(&run(
        &["--robust", "--samples", "400", "--seed", "1"],
        Some(grasp),
    ));
    assert_ne!(seeded["robust"]["force_closure"], r["force_closure"]);
}

#[test]
fn robust_options_are_checked() {
    let grasp = r#"{"contacts": [{"point": [1, 0], "normal": [-1, 0]}, {"point": [-1, 0], "normal": [1, 0]}]}"#;
    for (args, needle) in [
        (vec!["--robust", "--samples", "0"], "--samples"),
        (
            vec!["--robust", "--friction-spread", "1"],
            "--friction-spread",
        ),
        (vec!["--robust", "--position-sigma=-1"], "--position-sigma"),
        (vec!["--samples", "10"], "--robust"),
    ] {
        let o = run(&args, Some(grasp));
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}
