//! `prehensile taxonomy`: text, DOT and JSON of the shipped Cutkosky and Feix trees.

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
    assert_eq!(taxonomy(&["schlesinger"]).status.code(), Some(2));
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

/// The Feix et al. (2016) table as ../shared/DOMAIN.md section 1 gives it: number, name, type,
/// opposition, thumb, VF1, VF2, VF3, Cutkosky number.
const FEIX_TABLE: &str = "\
1,Large Diameter,Power,Palm,Abd,palm,2-5,,1
2,Small Diameter,Power,Palm,Abd,palm,2-5,,2
3,Medium Wrap,Power,Palm,Abd,palm,2-5,,3
4,Adducted Thumb,Power,Palm,Add,palm,2-5,1,4
5,Light Tool,Power,Palm,Add,palm,2-5,(1),5
6,Prismatic 4 Finger,Precision,Pad,Abd,1,2-5,,6
7,Prismatic 3 Finger,Precision,Pad,Abd,1,2-4,,7
8,Prismatic 2 Finger,Precision,Pad,Abd,1,2-3,,8
9,Palmar Pinch,Precision,Pad,Abd,1,2,,9
10,Power Disk,Power,Palm,Abd,palm,2-5,,10
11,Power Sphere,Power,Palm,Abd,palm,2-5,,11
12,Precision Disk,Precision,Pad,Abd,1,2-5,,12
13,Precision Sphere,Precision,Pad,Abd,1,2-5,,13
14,Tripod,Precision,Pad,Abd,1,2-3,,14
15,Fixed Hook,Power,Palm,Add,palm,2-5,,15
16,Lateral,Intermediate,Side,Add,1,2,,16
17,Index Finger Extension,Power,Palm,Add,palm,3-5,2,
18,Extension Type,Power,Pad,Abd,1,2-4,,
19,Distal Type,Power,Pad,Abd,1,2-5,,
20,Writing Tripod,Precision,Side,Abd,1,3,,
21,Tripod Variation,Intermediate,Side,Abd,1,3-4,,
22,Parallel Extension,Precision,Pad,Add,1,2-5,,
23,Adduction Grip,Intermediate,Side,Abd,2,3,,
24,Tip Pinch,Precision,Pad,Abd,1,2,,
25,Lateral Tripod,Intermediate,Side,Abd,1,3,,
26,Sphere 4 Finger,Power,Pad,Abd,1,2-4,,
27,Quadpod,Precision,Pad,Abd,1,2-4,,
28,Sphere 3 Finger,Power,Pad,Abd,1,2-3,,
29,Stick,Intermediate,Side,Add,1,2,,
30,Palmar,Power,Palm,Add,palm,2-5,,
31,Ring,Power,Pad,Abd,1,2,,
32,Ventral,Intermediate,Side,Add,1,2,,
33,Inferior Pincer,Precision,Pad,Abd,1,2,,
";

fn json_of(args: &[&str]) -> serde_json::Value {
    let o = taxonomy(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn feix_has_the_33_grasps_of_the_table_with_their_attributes() {
    let feix = json_of(&["feix", "--format", "json"]);
    assert_eq!(feix["taxonomy"], "feix");
    let nodes = feix["nodes"].as_array().unwrap();
    let leaves: Vec<&serde_json::Value> = nodes
        .iter()
        .filter(|n| n["children"].as_array().unwrap().is_empty())
        .collect();
    assert_eq!(leaves.len(), 33);
    assert!(leaves.iter().all(|n| n["grasp"] == true));
    let cutkosky = json_of(&["cutkosky", "--format", "json"]);
    let cut_nodes = cutkosky["nodes"].as_array().unwrap();
    let lower = |s: &str| s.to_ascii_lowercase();
    let thumb = |s: &str| if s == "Abd" { "abducted" } else { "adducted" };
    for row in FEIX_TABLE.lines() {
        let f: Vec<&str> = row.split(',').collect();
        let number: u64 = f[0].parse().unwrap();
        let g = leaves
            .iter()
            .find(|n| n["number"].as_u64() == Some(number))
            .unwrap_or_else(|| panic!("no Feix grasp #{number}"));
        let a = &g["attributes"];
        assert_eq!(g["name"], f[1], "#{number}");
        assert_eq!(a["type"], lower(f[2]), "#{number}");
        assert_eq!(a["opposition"], lower(f[3]), "#{number}");
        assert_eq!(a["thumb"], thumb(f[4]), "#{number}");
        assert_eq!(a["vf1"], f[5], "#{number}");
        assert_eq!(a["vf2"], f[6], "#{number}");
        if f[7].is_empty() {
            assert!(
                a.get("vf3").is_none(),
                "#{number} has no third virtual finger"
            );
        } else {
            assert_eq!(a["vf3"], f[7], "#{number}");
        }
        // The tree reads as the attributes: type > opposition > thumb.
        let parent = nodes.iter().find(|n| n["id"] == g["parent"]).unwrap();
        assert_eq!(parent["attributes"]["thumb"], thumb(f[4]), "#{number}");
        // The mapping names the Cutkosky grasp with the table's number, or nothing.
        if f[8].is_empty() {
            assert!(
                a.get("cutkosky").is_none(),
                "#{number} has no Cutkosky grasp"
            );
        } else {
            let want: u64 = f[8].parse().unwrap();
            let c = cut_nodes
                .iter()
                .find(|n| n["number"].as_u64() == Some(want))
                .unwrap();
            assert_eq!(
                a["cutkosky"],
                format!("cutkosky.{}", c["id"].as_str().unwrap()),
                "#{number}"
            );
            // Cutkosky's side of the same mapping agrees.
            assert_eq!(c["attributes"]["feix"].as_f64(), Some(number as f64));
        }
    }
    let count = |t: &str| {
        leaves
            .iter()
            .filter(|n| n["attributes"]["type"] == t)
            .count()
    };
    assert_eq!(
        (count("power"), count("intermediate"), count("precision")),
        (15, 6, 12)
    );
}

#[test]
fn feix_text_and_dot_snapshots() {
    let text = taxonomy(&["feix", "--highlight", "feix#20"]);
    assert_eq!(text.status.code(), Some(0));
    let text = String::from_utf8_lossy(&text.stdout).to_string();
    assert!(
        text.lines()
            .any(|l| l.starts_with("> ") && l.contains("#20 writing_tripod"))
    );
    insta::assert_snapshot!("feix_text", text);
    let dot = taxonomy(&["feix", "--format", "dot"]);
    assert_eq!(dot.status.code(), Some(0));
    insta::assert_snapshot!("feix_dot", String::from_utf8_lossy(&dot.stdout));
    // A subtree: the intermediate grasps only.
    let sub = taxonomy(&["feix.intermediate"]);
    let sub = String::from_utf8_lossy(&sub.stdout);
    let grasps = sub
        .lines()
        .filter(|l| l.trim_start().starts_with('#'))
        .count();
    assert_eq!(grasps, 6, "{sub}");
}
