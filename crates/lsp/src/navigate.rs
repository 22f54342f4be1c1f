//! Go to definition and find references: a target's declaration comes from the checker's
//! symbol table; its references are every word of every file that resolves to the same target.

use dsl::ast::Span;
use dsl::check::Site;
use dsl::source::FileId;

use crate::resolve::{self, Target};
use crate::workspace::Workspace;

/// Where `target` is declared.
pub fn definition(ws: &Workspace, target: &Target) -> Option<Site> {
    let s = ws.symbols();
    match target {
        Target::Taxonomy(t) => s.taxonomies.get(t)?.site,
        Target::Node { taxonomy, node } => Some(s.taxonomies.get(taxonomy)?.nodes.get(node)?.site),
        Target::Slot { kind, slot } => Some(s.slot(kind, slot)?.site),
        Target::Rule(r) => s.rules.get(r).copied(),
        Target::Hand(h) => s.hands.get(h).copied(),
        Target::Material(m) => s.materials.get(m).copied(),
        Target::Unit(_) | Target::Builtin(_) => None,
    }
}

/// Every place that names `target` (its declaration included when `with_declaration`), sorted by
/// file and position.
pub fn references(ws: &Workspace, target: &Target, with_declaration: bool) -> Vec<(FileId, Span)> {
    let decl = definition(ws, target);
    let mut out = Vec::new();
    for (id, f) in ws.live_files() {
        let toks = f.tokens();
        // A cheap filter first: the target's last name must appear in the text.
        let needle = match target {
            Target::Node { node, .. } => node.as_str(),
            Target::Slot { slot, .. } => slot.as_str(),
            Target::Taxonomy(n)
            | Target::Rule(n)
            | Target::Hand(n)
            | Target::Material(n)
            | Target::Unit(n)
            | Target::Builtin(n) => n.as_str(),
        };
        let numbered = matches!(target, Target::Node { .. });
        if !(f.text.contains(needle) || numbered && f.text.contains('#')) {
            continue;
        }
        for i in 0..toks.len() {
            let Some(r) = resolve::token(ws.symbols(), f, toks, i) else {
                continue;
            };
            if r.target != *target {
                continue;
            }
            let is_decl = decl.is_some_and(|d| d.file == id && d.span == r.span);
            if with_declaration || !is_decl {
                out.push((id, r.span));
            }
        }
    }
    if with_declaration
        && let Some(d) = decl
        && !out.contains(&(d.file, d.span))
    {
        out.push((d.file, d.span));
    }
    out.sort_by_key(|(f, s)| (*f, s.start, s.end));
    out
}
