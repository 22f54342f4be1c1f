//! `prehensile poses` end to end: the stable poses of a mesh problem with their probabilities,
//! text and JSON, and a listed pose pasted back into the problem reproducing that pose in the
//! plan.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

#[path = "support/cli.rs"]
mod cli;
use cli::{run, stdout};

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", stdout(o)))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "prehensile-poses-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The mug problem without its `pose as_given`, in a scratch folder beside a copy of the mesh.
fn free_mug(dir: &Path) -> PathBuf {
    std::fs::copy(repo("examples/meshes/mug.obj"), dir.join("mug.obj")).expect("copies");
    let text = std::fs::read_to_string(repo("examples/mug.grasp"))
        .expect("reads")
        .replace("meshes/mug.obj", "mug.obj")
        .replace("  pose as_given\n", "");
    let p = dir.join("mug.grasp");
    std::fs::write(&p, text).expect("writes");
    p
}

#[test]
fn the_mug_lists_its_poses_most_probable_first() {
    let dir = scratch("list");
    let file = free_mug(&dir);
    let o = run(&["poses", file.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc = json(&o);
    let poses = doc["poses"].as_array().unwrap();
    assert!(poses.len() > 4);
    let total: f64 = poses
        .iter()
        .map(|p| p["probability"].as_f64().unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
    let probs: Vec<f64> = poses
        .iter()
        .map(|p| p["probability"].as_f64().unwrap())
        .collect();
    assert!(probs.windows(2).all(|w| w[0] >= w[1] - 1e-9), "{probs:?}");
    // Upright (the face with normal -z, the file's orientation) is one of them, and needs no turn.
    let upright = poses
        .iter()
        .find(|p| p["normal"][2].as_f64().unwrap() < -0.999)
        .expect("the mug can stand upright");
    assert_eq!(
        upright["pose"].as_str().unwrap(),
        "pose rpy(roll: 0 deg, pitch: 0 deg, yaw: 0 deg, at: [0 mm, 0 mm, 0 mm])"
    );
    // Text: one line per pose with its percentage and the line to paste.
    let t = run(&["poses", file.to_str().unwrap(), "--top", "2"]);
    assert!(t.status.success());
    let text = stdout(&t);
    assert!(
        text.contains("most probable first (the first 2 shown)"),
        "{text}"
    );
    assert_eq!(text.matches("pose rpy(").count(), 2, "{text}");
    assert!(text.contains("29.3%"), "{text}");
}

#[test]
fn without_a_pose_the_plan_rests_the_mesh_on_pose_1_and_says_so() {
    let dir = scratch("plan");
    let file = free_mug(&dir);
    let listed = json(&run(&["poses", file.to_str().unwrap(), "--format", "json"]));
    let first = &listed["poses"][0];
    let plan = json(&run(&["plan", file.to_str().unwrap(), "--format", "json"]));
    let notes: Vec<&str> = plan["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        notes
            .iter()
            .any(|n| n.starts_with("resting pose:") && n.contains("probability 0.293")),
        "{notes:?}"
    );
    let q = plan["object"]["pose"]["orientation"].as_array().unwrap();
    let want = first["orientation"].as_array().unwrap();
    for (a, b) in q.iter().zip(want) {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9,
            "{q:?} vs {want:?}"
        );
    }
    // Pasting the listed line pins the same pose.
    let text = std::fs::read_to_string(&file).unwrap().replace(
        "  has_handle: true\n",
        &format!(
            "  has_handle: true\n  {}\n",
            first["pose"].as_str().unwrap()
        ),
    );
    let pinned = dir.join("pinned.grasp");
    std::fs::write(&pinned, text).unwrap();
    let again = json(&run(&[
        "plan",
        pinned.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let q2 = again["object"]["pose"]["orientation"].as_array().unwrap();
    for (a, b) in q2.iter().zip(want) {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-6,
            "{q2:?} vs {want:?}"
        );
    }
    let c1 = plan["object"]["centre_of_mass"].as_array().unwrap();
    let c2 = again["object"]["centre_of_mass"].as_array().unwrap();
    for (a, b) in c1.iter().zip(c2) {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-5,
            "{c1:?} vs {c2:?}"
        );
    }
}

#[test]
fn a_problem_without_geometry_or_a_missing_file() {
    let dir = scratch("bad");
    let facts = dir.join("facts.grasp");
    std::fs::write(
        &facts,
        "object pen { shape_class: cylinder  length: 140 mm  diameter: 9 mm  mass: 10 g }\ntask write { force: low }\nhand human\n",
    )
    .unwrap();
    let o = run(&["poses", facts.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no shape or mesh"));
    let missing = run(&["poses", dir.join("nope.grasp").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(2));
}
