//! The stability checks of a plan, end to end through the binary: Fearing's three conditions on
//! a box gripped at its centre of mass (where each has a closed form), the volume and robust
//! figures, determinism, and the robust ranking term a placing task switches on.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn plan_json(file: &str) -> (Value, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(root())
        .args(["plan", file, "--format", "json"])
        .output()
        .expect("the binary runs");
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8(o.stdout).expect("utf-8");
    (serde_json::from_str(&text).expect("JSON"), text)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

#[test]
fn a_box_gripped_at_its_centre_of_mass_meets_the_closed_forms() {
    let (plan, text) = plan_json("examples/box_wall.grasp");
    let m = &plan["margins"];
    let st = &m["stability"];
    assert!(st.is_object(), "{m}");
    // The design load m (g + a) without the safety factor; the jaw's pads hold it by friction
    // on two parallel faces, the load's line through the grip axis (no torque to carry).
    let t = &m["translational"]["check"];
    let load = &t["load"];
    let mass = num(&load["mass"]);
    let weight = mass * (prehensile::units::GRAVITY + num(&load["acceleration"]));
    let mu = num(&t["mu"]);
    let safety = num(&load["safety"]);
    assert_eq!(num(&m["eccentricity"]), 0.0);
    let eq = &st["equilibrium"];
    assert!((num(&eq["load"]) - weight).abs() < 1e-9 * weight);
    assert_eq!(eq["holds"], Value::Bool(true));
    assert!(num(&eq["net_force"]) < 1e-9 && num(&eq["net_moment"]) < 1e-9);
    // Fearing 3: the least squeeze is m (g + a) / (2 mu) per finger; the reserve is the
    // hand's limit over it.
    let fc = &st["force_closure"];
    let needed = weight / (2.0 * mu);
    assert!((num(&fc["needed"]) - needed).abs() < 1e-5 * needed, "{fc}");
    let limit = num(&plan["grip"]["force_limit"]);
    assert!((num(&fc["reserve"]) - limit / needed).abs() < 1e-4 * limit / needed);
    assert_eq!(fc["holds"], Value::Bool(true));
    // Fearing 2: squeezing S times harder than needed uses 1/S of each cone.
    let cones = &st["friction_cones"];
    assert!(
        (num(&cones["utilisation"]) - 1.0 / safety).abs() < 1e-6,
        "{cones}"
    );
    let angle = mu.atan() - (mu / safety).atan();
    assert!((num(&cones["angle_to_edge"]) - angle).abs() < 1e-6);
    // Both distributions agree on a symmetric pinch.
    let d = &st["distributions"];
    assert!(num(&d["relative_gap"]).abs() < 1e-6, "{d}");
    assert_eq!(d["optimal"]["forces"].as_array().map(Vec::len), Some(2));
    assert_eq!(d["fast"]["method"], "kumar_waldron");
    assert!(num(&st["volume_l1"]) > 0.0);
    let r = &st["robust"];
    assert_eq!(r["samples"], 100);
    let p = num(&r["probability"]);
    assert!((0.0..=1.0).contains(&p));
    assert_eq!(num(&r["force_closure"]) / 100.0, p);
    // The same problem gives the same bytes.
    let (_, again) = plan_json("examples/box_wall.grasp");
    assert_eq!(text, again);
}

#[test]
fn placing_weights_the_robust_figure_and_carrying_does_not() {
    let dir = std::env::temp_dir().join(format!("prehensile-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let problem = |action: &str| {
        format!(
            "object parcel {{\n  shape box(size: [60 mm, 80 mm, 150 mm])\n  mass 400 g\n  material paper\n}}\n\n\
             task move {{\n  force: medium\n  action: {action}\n}}\n\nhand robotiq_2f85\n\n\
             scene shelf {{\n  support: plane(z: 0 mm)\n}}\n"
        )
    };
    let terms = |action: &str| {
        let f = dir.join(format!("{action}.grasp"));
        std::fs::write(&f, problem(action)).expect("written");
        let (plan, _) = plan_json(f.to_str().expect("utf-8 path"));
        let weight = num(&plan["settings"]["weights"]["robust"]);
        let term = plan["score"]["terms"]
            .as_array()
            .and_then(|ts| ts.iter().find(|t| t["name"] == "robust").cloned());
        (weight, term, plan)
    };
    let (w, term, plan) = terms("place");
    assert_eq!(w, 2.0, "precise_placement_weights_quality sets it");
    let term = term.expect("a robust term in the score");
    let p = num(&plan["margins"]["stability"]["robust"]["probability"]);
    assert_eq!(
        num(&term["raw"]),
        p,
        "the term ranks by the reported figure"
    );
    assert_eq!(num(&term["weight"]), 2.0);
    let (w, term, _) = terms("carry");
    assert_eq!(w, 0.0);
    assert!(term.is_none(), "no robust term unless the rules weight it");
    let _ = std::fs::remove_dir_all(&dir);
}
