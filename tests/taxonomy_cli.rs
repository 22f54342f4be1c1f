//! `prehensile taxonomy`: text, DOT and JSON of the shipped Cutkosky tree.

use std::process::{Command, Output};

fn taxonomy(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .arg("taxonomy")
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn json_lists_every_node_with_its_links() {
    let o = taxonomy(&["--format", "json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["taxonomy"], "cutkosky");
    let nodes = v["nodes"].as_array().unwrap();
    let numbered: Vec<u64> = nodes.iter().filter_map(|n| n["number"].as_u64()).collect();
    let mut sorted = numbered.clone();
    sorted.sort();
    assert_eq!(sorted, (1..=16).collect::<Vec<u64>>());
    for n in nodes {
        for key in ["id", "name", "number", "parent", "children", "attributes"] {
            assert!(n.get(key).is_some(), "node {} lacks {key}", n["id"]);
        }
        // Every child names this node as its parent.
        for c in n["children"].as_array().unwrap() {
            let child = nodes.iter().find(|m| m["id"] == *c).unwrap();
            assert_eq!(child["parent"], n["id"]);
        }
    }
    let root = &nodes[0];
    assert_eq!(root["parent"], serde_json::Value::Null);
    assert_eq!(root["number"], serde_json::Value::Null);
}

#[test]
fn text_dot_highlight_and_subtree() {
    let o = taxonomy(&["--highlight", "cutkosky#14"]);
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().find(|l| l.contains("#14 tripod")).unwrap();
    assert!(line.starts_with("> "), "{line}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("* ") && l.contains("precision"))
    );

    let o = taxonomy(&["--format", "dot", "--highlight", "tripod"]);
    let dot = String::from_utf8_lossy(&o.stdout);
    assert!(dot.starts_with("digraph \"cutkosky\" {"));
    assert!(dot.contains("fillcolor=gold"));
    assert!(dot.trim_end().ends_with('}'));

    let o = taxonomy(&["cutkosky.precision"]);
    let sub = String::from_utf8_lossy(&o.stdout);
    assert!(
        sub.contains("tripod") && !sub.contains("large_diameter"),
        "{sub}"
    );
}

#[test]
fn unknown_names_exit_2() {
    assert_eq!(taxonomy(&["feix"]).status.code(), Some(2));
    assert_eq!(taxonomy(&["--highlight", "nowhere"]).status.code(), Some(2));
    assert_eq!(taxonomy(&["--format", "svg"]).status.code(), Some(2));
    // A highlight outside the subtree shown would mark nothing: said, not silently ignored.
    let o = taxonomy(&["cutkosky.precision_prismatic", "--highlight", "tripod"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("not in the subtree shown"), "{e}");
    let inside = taxonomy(&[
        "cutkosky.precision_prismatic",
        "--highlight",
        "thumb_2_finger",
    ]);
    assert_eq!(inside.status.code(), Some(0));
}
