//! Mappings between taxonomies: a node attribute whose key names another taxonomy of the files
//! (`cutkosky: cutkosky.medium_wrap` in a Feix grasp, `feix: 3` in a Cutkosky one) says which
//! node of that taxonomy is the same grasp. The engine counts evidence across it, so a mapping
//! must name a node that exists (a number the other taxonomy uses, or its node by name), a grasp
//! must map to a grasp and an internal node to an internal node, and when both taxonomies write
//! the mapping they must agree.
//!
//! A qualified name that names no node (`cutkosky.medium_wrp`) is already reported, with a
//! suggestion, where every expression is checked; this module reports the rest.

use std::collections::BTreeMap;

use super::super::ast::*;
use super::super::diagnostic::{Diagnostic, Label, Severity, code};
use super::super::source::FileId;
use super::super::suggest::did_you_mean;
use super::input::CheckInput;
use super::symbols::{Symbols, TaxonomyInfo};

/// One mapping attribute as written.
struct Written<'a> {
    file: FileId,
    taxonomy: &'a str,
    node: &'a str,
    is_grasp: bool,
    other: &'a str,
    prop: &'a Property,
}

/// Checks every mapping attribute of every taxonomy block of `files`.
pub fn check(files: &[CheckInput<'_>], sy: &Symbols, diags: &mut Vec<Diagnostic>) {
    let mut written = Vec::new();
    for f in files {
        for item in &f.ast.items {
            let Item::Taxonomy(t) = item else { continue };
            let mut stack: Vec<&NodeDecl> = t.nodes.iter().collect();
            while let Some(n) = stack.pop() {
                stack.extend(n.children.iter());
                for p in &n.props {
                    if p.key.name != t.name.name && sy.taxonomies.contains_key(&p.key.name) {
                        written.push(Written {
                            file: f.file,
                            taxonomy: &t.name.name,
                            node: &n.name.name,
                            is_grasp: n.keyword == NodeKeyword::Grasp,
                            other: &p.key.name,
                            prop: p,
                        });
                    }
                }
            }
        }
    }
    // (taxonomy, node, other taxonomy) -> the node it names there, for the agreement check.
    let mut resolved: BTreeMap<(&str, &str, &str), (String, FileId, Span)> = BTreeMap::new();
    for w in &written {
        let Some(target) = sy.taxonomies.get(w.other) else {
            continue;
        };
        if let Some(name) = resolve(w, target, diags) {
            let wants_grasp = target
                .nodes
                .get(&name)
                .is_some_and(|i| i.keyword == NodeKeyword::Grasp);
            if wants_grasp != w.is_grasp {
                let (this, that) = if w.is_grasp {
                    ("a grasp", "an internal node")
                } else {
                    ("an internal node", "a grasp")
                };
                diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::BAD_MAPPING,
                        w.file,
                        w.prop.value.span,
                        format!(
                            "`{}.{}` is {this} but maps to `{}.{name}`, which is {that}",
                            w.taxonomy, w.node, w.other
                        ),
                        format!("{that} of `{}`", w.other),
                    )
                    .with_note(
                        "a grasp maps to the same grasp of the other taxonomy, and a branch to a branch",
                    ),
                );
                continue;
            }
            resolved.insert(
                (w.taxonomy, w.node, w.other),
                (name, w.file, w.prop.value.span),
            );
        }
    }
    for ((tax, node, other), (name, file, span)) in &resolved {
        let Some((back, back_file, back_span)) = resolved.get(&(*other, name.as_str(), *tax))
        else {
            continue;
        };
        if back != node {
            diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::BAD_MAPPING,
                    *file,
                    *span,
                    format!(
                        "`{tax}.{node}` maps to `{other}.{name}`, but `{other}.{name}` maps back to `{tax}.{back}`"
                    ),
                    "maps one way here",
                )
                .with_label(Label::secondary(*back_file, *back_span, "and the other way here"))
                .with_note("the two taxonomies must name the same pair, or only one of them write the mapping"),
            );
        }
    }
}

/// The node of `target` a mapping attribute names, reporting values that name none.
fn resolve(w: &Written<'_>, target: &TaxonomyInfo, diags: &mut Vec<Diagnostic>) -> Option<String> {
    let value = &w.prop.value;
    let not_a_node = |diags: &mut Vec<Diagnostic>, message: String| {
        diags.push(
            Diagnostic::at(
                Severity::Error,
                code::BAD_MAPPING,
                w.file,
                value.span,
                message,
                "not a node of that taxonomy",
            )
            .with_note(format!(
                "an attribute named after taxonomy `{0}` maps this node to one of its nodes: `{0}.NODE` or `{0}`'s number",
                w.other
            )),
        );
    };
    match &value.kind {
        ExprKind::Path(p) => match p.segments.as_slice() {
            // The expression checker reports a qualified name that names no node.
            [tax, node] if tax.name == w.other => target
                .nodes
                .contains_key(&node.name)
                .then(|| node.name.clone()),
            [node] => {
                if target.nodes.contains_key(&node.name) {
                    return Some(node.name.clone());
                }
                diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::UNKNOWN_NODE,
                        w.file,
                        node.span,
                        format!("unknown node `{}` in taxonomy `{}`", node.name, w.other),
                        "no such node",
                    )
                    .with_opt_note(did_you_mean(
                        &node.name,
                        target.nodes.keys().map(String::as_str),
                    )),
                );
                None
            }
            _ => {
                not_a_node(
                    diags,
                    format!(
                        "`{}:` maps to `{}`, which is not a node of taxonomy `{}`",
                        w.other,
                        p.dotted(),
                        w.other
                    ),
                );
                None
            }
        },
        ExprKind::Number {
            value: n,
            unit: None,
        } if n.fract() == 0.0 && *n >= 1.0 => {
            let found = (*n <= f64::from(u32::MAX))
                .then(|| target.by_number.get(&(*n as u32)).cloned())
                .flatten();
            if found.is_none() {
                let range = match (
                    target.by_number.keys().next(),
                    target.by_number.keys().last(),
                ) {
                    (Some(lo), Some(hi)) => format!("its numbers run from #{lo} to #{hi}"),
                    _ => "it numbers no node".to_string(),
                };
                diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::UNKNOWN_NODE,
                        w.file,
                        value.span,
                        format!("taxonomy `{}` has no node numbered #{n}", w.other),
                        "no such number",
                    )
                    .with_note(range),
                );
            }
            found
        }
        _ => {
            not_a_node(
                diags,
                format!("`{}:` must name a node of taxonomy `{}`", w.other, w.other),
            );
            None
        }
    }
}
