//! Unit tests of taxonomy trees: building from blocks, queries, mappings and renderings.

use super::*;
use dsl::ast::{Ident, NodeDecl, NodeKeyword, Path, Span, StrLit, TaxonomyDecl};

fn ident(s: &str) -> Ident {
    Ident {
        name: s.to_string(),
        span: Span::DUMMY,
    }
}

fn n(name: &str, children: Vec<NodeDecl>) -> NodeDecl {
    NodeDecl {
        keyword: NodeKeyword::Node,
        name: ident(name),
        under: None,
        number: None,
        label: None,
        props: vec![],
        children,
        span: Span::new(0, name.len()),
    }
}

fn g(name: &str, number: u32, label: &str) -> NodeDecl {
    NodeDecl {
        keyword: NodeKeyword::Grasp,
        name: ident(name),
        under: None,
        number: Some((number, Span::new(1, 2))),
        label: Some(StrLit {
            value: label.to_string(),
            span: Span::DUMMY,
        }),
        props: vec![],
        children: vec![],
        span: Span::new(3, 4),
    }
}

fn tax(name: &str, nodes: Vec<NodeDecl>) -> TaxonomyDecl {
    TaxonomyDecl {
        name: ident(name),
        doc: Some(StrLit {
            value: "test".into(),
            span: Span::DUMMY,
        }),
        nodes,
        span: Span::DUMMY,
    }
}

fn under(mut node: NodeDecl, tax: &str, parent: &str) -> NodeDecl {
    node.under = Some(Path {
        segments: vec![ident(tax), ident(parent)],
        span: Span::new(10, 20),
    });
    node
}

fn small() -> TaxonomyDecl {
    tax(
        "cut",
        vec![n(
            "grasp",
            vec![
                n(
                    "power",
                    vec![
                        n(
                            "prismatic",
                            vec![
                                n(
                                    "heavy_wrap",
                                    vec![
                                        g("large_diameter", 1, "Large Diameter"),
                                        g("small_diameter", 2, "Small Diameter"),
                                    ],
                                ),
                                g("medium_wrap", 3, "Medium Wrap"),
                            ],
                        ),
                        g("hook", 15, "Hook"),
                    ],
                ),
                n(
                    "precision",
                    vec![
                        g("tripod", 14, "Tripod"),
                        g("thumb_index", 9, "Thumb-Index Finger"),
                    ],
                ),
            ],
        )],
    )
}

fn build(decls: &[TaxonomyDecl]) -> Result<Taxonomy, Vec<TaxonomyError>> {
    let blocks: Vec<TaxonomyBlock<'_>> = decls
        .iter()
        .map(|d| TaxonomyBlock {
            file: "taxonomy/t.tax",
            decl: d,
        })
        .collect();
    Taxonomy::build(&blocks)
}

fn names(t: &Taxonomy, ids: &[NodeId]) -> Vec<String> {
    ids.iter().map(|i| t.name_of(*i).to_string()).collect()
}

#[test]
fn lookup_by_name_number_and_qualified() {
    let t = build(&[small()]).unwrap();
    let tripod = t.by_name("tripod").unwrap();
    assert_eq!(t.lookup("tripod"), Some(tripod));
    assert_eq!(t.lookup("cut.tripod"), Some(tripod));
    assert_eq!(t.lookup("cut#14"), Some(tripod));
    assert_eq!(t.lookup("#14"), Some(tripod));
    assert_eq!(t.lookup("14"), Some(tripod));
    assert_eq!(t.lookup("other.tripod"), None);
    assert_eq!(t.lookup("other#14"), None);
    assert_eq!(t.lookup("cut#99"), None);
    assert_eq!(t.lookup("cut.tripod.x"), None);
    assert_eq!(t.qualified(tripod), "cut.tripod");
}

#[test]
fn paths_ancestors_depth() {
    let t = build(&[small()]).unwrap();
    let ld = t.by_name("large_diameter").unwrap();
    assert_eq!(
        names(&t, &t.path_from_root(ld)),
        [
            "grasp",
            "power",
            "prismatic",
            "heavy_wrap",
            "large_diameter"
        ]
    );
    assert_eq!(
        names(&t, &t.ancestors(ld)),
        ["heavy_wrap", "prismatic", "power", "grasp"]
    );
    assert_eq!(t.depth(ld), 4);
    assert_eq!(t.depth(t.by_name("grasp").unwrap()), 0);
    assert_eq!(t.parent(t.by_name("grasp").unwrap()), None);
}

#[test]
fn descendants_and_leaves_in_declaration_order() {
    let t = build(&[small()]).unwrap();
    let power = t.by_name("power").unwrap();
    assert_eq!(
        names(&t, &t.descendants(power)),
        [
            "prismatic",
            "heavy_wrap",
            "large_diameter",
            "small_diameter",
            "medium_wrap",
            "hook"
        ]
    );
    assert_eq!(
        names(&t, &t.leaves_under(power)),
        ["large_diameter", "small_diameter", "medium_wrap", "hook"]
    );
    let tripod = t.by_name("tripod").unwrap();
    assert_eq!(t.leaves_under(tripod), vec![tripod]);
    assert_eq!(t.leaves().len(), 6);
    assert_eq!(t.grasps().len(), 6);
}

#[test]
fn lowest_common_ancestor() {
    let t = build(&[small()]).unwrap();
    let id = |s| t.by_name(s).unwrap();
    assert_eq!(
        t.lowest_common_ancestor(id("large_diameter"), id("medium_wrap")),
        Some(id("prismatic"))
    );
    assert_eq!(
        t.lowest_common_ancestor(id("tripod"), id("hook")),
        Some(id("grasp"))
    );
    assert_eq!(
        t.lowest_common_ancestor(id("power"), id("hook")),
        Some(id("power"))
    );
    assert_eq!(
        t.lowest_common_ancestor(id("tripod"), id("tripod")),
        Some(id("tripod"))
    );
}

#[test]
fn extension_block_attaches_under_parent() {
    let ext = tax(
        "cut",
        vec![under(
            n("extra", vec![g("index_ext", 17, "Index")]),
            "cut",
            "prismatic",
        )],
    );
    let t = build(&[small(), ext]).unwrap();
    let e = t.by_name("index_ext").unwrap();
    assert_eq!(
        names(&t, &t.path_from_root(e)),
        ["grasp", "power", "prismatic", "extra", "index_ext"]
    );
    // Declared after the base, so it comes last among prismatic's children.
    let prismatic = t.by_name("prismatic").unwrap();
    assert_eq!(
        names(&t, &t.children(prismatic)),
        ["heavy_wrap", "medium_wrap", "extra"]
    );
}

#[test]
fn structural_errors_are_all_reported() {
    let bad = tax(
        "cut",
        vec![
            under(n("orphan", vec![]), "cut", "nowhere"),
            n("dup", vec![g("tripod", 14, "again")]),
        ],
    );
    let errs = build(&[small(), bad]).unwrap_err();
    assert!(errs.iter().any(
        |e| matches!(e, TaxonomyError::UnknownParent { parent, .. } if parent == "cut.nowhere")
    ));
    assert!(
        errs.iter()
            .any(|e| matches!(e, TaxonomyError::DuplicateName { name, .. } if name == "tripod"))
    );
    let dup_num = tax("cut", vec![n("x", vec![g("a", 1, "A"), g("b", 1, "B")])]);
    let errs = build(&[dup_num]).unwrap_err();
    assert!(
        matches!(&errs[0], TaxonomyError::DuplicateNumber { number: 1, first, second, .. } if first == "a" && second == "b")
    );
}

#[test]
fn attachment_cycle_is_an_error() {
    // a under b (declared later) and b under a: both top-level, each attached under the other.
    let blk = tax(
        "cut",
        vec![
            under(n("a", vec![]), "cut", "b"),
            under(n("b", vec![]), "cut", "a"),
        ],
    );
    let errs = build(&[blk]).unwrap_err();
    assert!(
        errs.iter()
            .any(|e| matches!(e, TaxonomyError::Cycle { .. })),
        "{errs:?}"
    );
    let selfloop = tax(
        "cut",
        vec![under(n("s", vec![n("s2", vec![])]), "cut", "s2")],
    );
    let errs = build(&[selfloop]).unwrap_err();
    assert!(
        errs.iter()
            .any(|e| matches!(e, TaxonomyError::Cycle { .. })),
        "{errs:?}"
    );
}

#[test]
fn renderings() {
    let t = build(&[small()]).unwrap();
    let opts = RenderOptions {
        root: None,
        highlight: t.by_name("medium_wrap"),
    };
    let text = t.render(Format::Text, &opts);
    insta::assert_snapshot!(text);
    let dot = t.render(Format::Dot, &opts);
    assert!(dot.starts_with("digraph \"cut\" {"));
    assert!(dot.contains("\"prismatic\" -> \"medium_wrap\" [style=bold];"));
    assert!(dot.contains("\"power\" -> \"hook\";"));
    let json: serde_json::Value =
        serde_json::from_str(&t.render(Format::Json, &RenderOptions::default())).unwrap();
    let nodes = json["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), t.len());
    let hook = nodes.iter().find(|n| n["id"] == "hook").unwrap();
    assert_eq!(hook["number"], 15);
    assert_eq!(hook["name"], "Hook");
    assert_eq!(hook["parent"], "power");
    assert_eq!(nodes[0]["number"], serde_json::Value::Null);
    assert_eq!(
        nodes[0]["children"],
        serde_json::json!(["power", "precision"])
    );
}

#[test]
fn subtree_render() {
    let t = build(&[small()]).unwrap();
    let opts = RenderOptions {
        root: t.by_name("precision"),
        highlight: None,
    };
    let text = t.render(Format::Text, &opts);
    assert_eq!(
        text,
        "cut: test\n  precision\n    #14 tripod \"Tripod\"\n    #9 thumb_index \"Thumb-Index Finger\"\n"
    );
}

#[test]
fn deep_trees_build_without_recursion() {
    let mut node = g("leaf", 1, "Leaf");
    for i in 0..3000 {
        node = n(&format!("n{i}"), vec![node]);
    }
    let t = build(&[tax("deep", vec![node])]).unwrap();
    let leaf = t.by_name("leaf").unwrap();
    assert_eq!(t.depth(leaf), 3000);
    assert_eq!(t.path_from_root(leaf).len(), 3001);
    assert_eq!(t.leaves(), vec![leaf]);
    assert!(
        t.render(Format::Text, &RenderOptions::default())
            .lines()
            .count()
            > 3000
    );
}

/// Two taxonomies from text, mapped onto each other by attributes named after the other.
fn mapped(text: &str) -> Result<Taxonomies, Vec<TaxonomyError>> {
    let parsed = dsl::parse(dsl::source::FileId(0), text);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    let blocks: Vec<TaxonomyBlock<'_>> = parsed
        .ast
        .items
        .iter()
        .filter_map(|i| match i {
            dsl::ast::Item::Taxonomy(t) => Some(TaxonomyBlock {
                file: "m.tax",
                decl: t,
            }),
            _ => None,
        })
        .collect();
    Taxonomies::build(&blocks)
}

const MAPPED: &str = r#"
taxonomy a "A" {
  node root "Root" {
    node side "Side" {
      b: b.top
      grasp wrap #1 "Wrap" { b: b.wrap }
      grasp only_a #7 "Only in a"
    }
  }
}
taxonomy b "B" {
  node top "Top" {
    grasp wrap #3 "Wrap"
    grasp pinch #4 "Pinch" { a: 7 }
  }
}
"#;

#[test]
fn mappings_hold_both_ways_and_feed_evidence_sources() {
    let ts = mapped(MAPPED).unwrap();
    let a = ts.get("a").unwrap();
    let b = ts.get("b").unwrap();
    let id = |t: &Taxonomy, n: &str| t.by_name(n).unwrap();
    // Written on a's side (a name) and on b's side (a number): both directions hold.
    let wrap: Vec<String> = ts
        .counterparts("a", id(a, "wrap"))
        .iter()
        .map(|(t, n)| t.qualified(*n))
        .collect();
    assert_eq!(wrap, ["b.wrap"]);
    let back: Vec<String> = ts
        .counterparts("a", id(a, "only_a"))
        .iter()
        .map(|(t, n)| t.qualified(*n))
        .collect();
    assert_eq!(back, ["b.pinch"]);
    // a.wrap counts its own path, b.wrap's path, and b.top again through a.side: once each.
    let names = |v: Vec<(usize, NodeId)>| -> Vec<String> {
        v.into_iter()
            .map(|(t, n)| ts.at(t).unwrap().qualified(n))
            .collect()
    };
    assert_eq!(
        names(ts.evidence_sources("a", id(a, "wrap"))),
        ["a.root", "a.side", "a.wrap", "b.top", "b.wrap"]
    );
    // Realisation follows only the node's own counterpart, not its ancestors'.
    assert_eq!(
        names(ts.realisation_sources("a", id(a, "only_a"))),
        ["a.root", "a.side", "a.only_a", "b.top", "b.pinch"]
    );
    assert_eq!(
        names(ts.realisation_sources("b", id(b, "wrap"))),
        ["a.root", "a.side", "a.wrap", "b.top", "b.wrap"]
    );
}

#[test]
fn a_mapping_that_names_nothing_is_a_located_error() {
    let errs = mapped(&MAPPED.replace("a: 7", "a: 9")).unwrap_err();
    assert_eq!(errs.len(), 1);
    assert!(
        matches!(&errs[0], TaxonomyError::BadMapping { name, other, .. } if name == "pinch" && other == "a"),
        "{errs:?}"
    );
    assert!(errs[0].location().is_some());
}
