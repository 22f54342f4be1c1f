//! `plan --taxonomy feix`: the Feix grasps planned through their Cutkosky counterparts, and the
//! Feix grasps Cutkosky lacks planned by the families of src/planner/realise.rs.

use std::path::{Path, PathBuf};
use std::process::Output;

#[path = "support/cli.rs"]
mod cli;

fn plan(args: &[&str]) -> Output {
    cli::run(&[&["plan"], args].concat())
}

fn json(o: &Output) -> serde_json::Value {
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// A copy of the shipped knowledge base with one more rule file, in a fresh folder.
fn kb_with(name: &str, rules: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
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
    std::fs::write(dir.join("rules/test.rules"), rules).unwrap();
    dir
}

#[test]
fn a_feix_grasp_with_a_cutkosky_counterpart_is_planned_as_that_grasp() {
    // The mug with the Robotiq jaw: no rule writes Feix evidence for it, so the Feix answer is
    // the Cutkosky one's counterpart, formed the same way, with the same grip.
    let cut = json(&plan(&["examples/mug.grasp", "--format", "json"]));
    let feix = json(&plan(&[
        "examples/mug.grasp",
        "--taxonomy",
        "feix",
        "--format",
        "json",
    ]));
    assert_eq!(cut["grasp_type"]["node"], "cutkosky.thumb_4_finger");
    assert_eq!(feix["grasp_type"]["node"], "feix.prismatic_4_finger");
    assert_eq!(
        feix["explanation"]["mapped"][0]["node"],
        cut["grasp_type"]["node"]
    );
    assert_eq!(
        feix["explanation"]["belief"]["value"],
        cut["explanation"]["belief"]["value"]
    );
    assert_eq!(
        feix["grasp_type"]["realisation"],
        cut["grasp_type"]["realisation"]
    );
    assert_eq!(feix["grip"], cut["grip"]);
    let p = feix["explanation"]["probability"].as_f64().unwrap();
    assert!(p > 0.0 && p <= 1.0, "{p}");
}

#[test]
fn feix_grasps_cutkosky_lacks_are_planned_by_their_family() {
    // Quadpod (#27): three contacts round the part; tip pinch (#24): two pads.
    for (grasp, kind, hand) in [
        ("quadpod", "three_contact", "human"),
        ("tip_pinch", "two_finger", "human"),
        ("quadpod", "three_contact", "three_finger"),
        ("adduction_grip", "two_finger", "human"),
    ] {
        let dir = kb_with(
            &format!("plan-feix-{grasp}-{hand}"),
            &format!(
                r#"
rule test_{grasp} "A test rule: every part is held in Feix's {grasp}."
when
  object.mass > 0 kg
then
  suggest feix.{grasp} cf 1
end
"#
            ),
        );
        let kb = dir.to_string_lossy().to_string();
        let o = plan(&[
            "examples/pen.grasp",
            "--kb",
            &kb,
            "--hand",
            hand,
            "--taxonomy",
            "feix",
            "--format",
            "json",
        ]);
        let v = json(&o);
        assert_eq!(v["grasp_type"]["node"], format!("feix.{grasp}"), "{hand}");
        let r = &v["grasp_type"]["realisation"];
        assert_eq!(r["kind"], kind, "{grasp} on {hand}: {r}");
        assert!(
            r["note"].as_str().unwrap().contains("which Cutkosky lacks"),
            "{r}"
        );
        if grasp == "adduction_grip" {
            assert_eq!(r["virtual_fingers"][0], "side of the index", "{r}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_taxonomy_flag_is_checked_and_one_file_only() {
    let o = plan(&["examples/pen.grasp", "--taxonomy", "schlesinger"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such taxonomy"));
    let o = plan(&["--batch", "examples", "--taxonomy", "feix"]);
    assert_eq!(o.status.code(), Some(2));
}
