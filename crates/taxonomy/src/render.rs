//! Text, Graphviz DOT and JSON renderings of a taxonomy.

use serde::Serialize;
use serde::ser::SerializeMap;

use super::{AttrValue, NodeId, Taxonomy};

/// Output format of [`Taxonomy::render`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// An indented tree.
    #[default]
    Text,
    /// Graphviz DOT.
    Dot,
    /// JSON: each node with id, name, number, parent, children and attributes.
    Json,
}

/// What to render and what to mark.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Render only the subtree under this node (default: the whole taxonomy).
    pub root: Option<NodeId>,
    /// Mark this node and the path from the root to it.
    pub highlight: Option<NodeId>,
}

impl Taxonomy {
    /// Renders the taxonomy (or the subtree under `options.root`).
    pub fn render(&self, format: Format, options: &RenderOptions) -> String {
        render(self, format, options)
    }
}

fn render(tax: &Taxonomy, format: Format, opts: &RenderOptions) -> String {
    match format {
        Format::Text => text(tax, opts),
        Format::Dot => dot(tax, opts),
        Format::Json => json(tax, opts),
    }
}

fn tops(tax: &Taxonomy, opts: &RenderOptions) -> Vec<NodeId> {
    match opts.root {
        Some(r) => vec![r],
        None => tax.roots(),
    }
}

/// Nodes to draw, in pre-order.
fn preorder(tax: &Taxonomy, opts: &RenderOptions) -> Vec<NodeId> {
    let mut out = Vec::new();
    let mut stack: Vec<NodeId> = tops(tax, opts).into_iter().rev().collect();
    while let Some(n) = stack.pop() {
        out.push(n);
        for c in tax.children(n).into_iter().rev() {
            stack.push(c);
        }
    }
    out
}

fn on_path(tax: &Taxonomy, opts: &RenderOptions, n: NodeId) -> bool {
    opts.highlight
        .is_some_and(|h| tax.is_ancestor_or_self(n, h))
}

fn text(tax: &Taxonomy, opts: &RenderOptions) -> String {
    let mut out = String::new();
    out.push_str(tax.name());
    if let Some(doc) = tax.doc() {
        out.push_str(": ");
        out.push_str(doc);
    }
    out.push('\n');
    let base = opts.root.map(|r| tax.depth(r)).unwrap_or(0);
    for n in preorder(tax, opts) {
        let node = tax.node(n);
        let gutter = if opts.highlight == Some(n) {
            "> "
        } else if on_path(tax, opts, n) {
            "* "
        } else {
            "  "
        };
        out.push_str(gutter);
        let depth = tax.depth(n).saturating_sub(base) as usize;
        out.push_str(&"  ".repeat(depth));
        if let Some(num) = node.number {
            out.push_str(&format!("#{num} "));
        }
        out.push_str(&node.name);
        if let Some(label) = &node.label {
            out.push_str(&format!(" \"{label}\""));
        }
        if !node.attributes.is_empty() {
            let attrs: Vec<String> = node
                .attributes
                .iter()
                .map(|(k, v)| format!("{k}: {v}"))
                .collect();
            out.push_str(&format!("  [{}]", attrs.join(", ")));
        }
        out.push('\n');
    }
    out
}

fn dot_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out
}

fn dot(tax: &Taxonomy, opts: &RenderOptions) -> String {
    let nodes = preorder(tax, opts);
    let mut out = format!("digraph \"{}\" {{\n", dot_escape(tax.name()));
    out.push_str("  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n");
    for n in &nodes {
        let node = tax.node(*n);
        let mut label = node.display_name().to_string();
        if let Some(num) = node.number {
            label = format!("#{num} {label}");
        }
        let mut attrs = vec![format!("label=\"{}\"", dot_escape(&label))];
        if node.is_grasp {
            attrs.push("style=rounded".to_string());
        }
        if opts.highlight == Some(*n) {
            attrs.push("style=\"filled,bold\"".to_string());
            attrs.push("fillcolor=gold".to_string());
        } else if on_path(tax, opts, *n) {
            attrs.push("style=filled".to_string());
            attrs.push("fillcolor=lightyellow".to_string());
        }
        out.push_str(&format!(
            "  \"{}\" [{}];\n",
            dot_escape(&node.name),
            attrs.join(", ")
        ));
    }
    for n in &nodes {
        for c in tax.children(*n) {
            let bold = if on_path(tax, opts, c) {
                " [style=bold]"
            } else {
                ""
            };
            out.push_str(&format!(
                "  \"{}\" -> \"{}\"{bold};\n",
                dot_escape(tax.name_of(*n)),
                dot_escape(tax.name_of(c))
            ));
        }
    }
    out.push_str("}\n");
    out
}

struct Attrs<'a>(&'a [(String, AttrValue)]);

impl Serialize for Attrs<'_> {
    /// A JSON object in source order.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

#[derive(Serialize)]
struct JsonNode<'a> {
    id: &'a str,
    name: &'a str,
    number: Option<u32>,
    grasp: bool,
    depth: u32,
    parent: Option<&'a str>,
    children: Vec<&'a str>,
    attributes: Attrs<'a>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    highlighted: bool,
}

#[derive(Serialize)]
struct JsonTaxonomy<'a> {
    taxonomy: &'a str,
    doc: Option<&'a str>,
    highlight: Option<&'a str>,
    nodes: Vec<JsonNode<'a>>,
}

fn json(tax: &Taxonomy, opts: &RenderOptions) -> String {
    let nodes = preorder(tax, opts)
        .into_iter()
        .map(|n| {
            let node = tax.node(n);
            JsonNode {
                id: &node.name,
                name: node.display_name(),
                number: node.number,
                grasp: node.is_grasp,
                depth: tax.depth(n),
                parent: tax.parent(n).map(|p| tax.name_of(p)),
                children: tax
                    .children(n)
                    .into_iter()
                    .map(|c| tax.name_of(c))
                    .collect(),
                attributes: Attrs(&node.attributes),
                highlighted: on_path(tax, opts, n),
            }
        })
        .collect();
    let doc = JsonTaxonomy {
        taxonomy: tax.name(),
        doc: tax.doc(),
        highlight: opts.highlight.map(|h| tax.name_of(h)),
        nodes,
    };
    let mut s =
        serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}
