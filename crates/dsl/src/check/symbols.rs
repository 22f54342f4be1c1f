//! The declarations of a set of files: taxonomies (nodes, numbers, parents), rules, hands,
//! materials, slot schemas. Collected before anything is checked, so that a rule may name a node
//! declared in another file, and exported for the engine as a resolved symbol table.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::super::ast::*;
use super::super::diagnostic::{Diagnostic, Label, Severity, code};
use super::super::source::{FileId, FileKind};
use super::super::suggest::did_you_mean;
use super::super::types::Ty;
use super::input::CheckInput;
use super::slot_types::slot_type;

/// Where something was declared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Site {
    /// The file.
    pub file: FileId,
    /// The declaration's name in it.
    pub span: Span,
}

/// One taxonomy node, resolved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeInfo {
    /// `node` or `grasp`.
    pub keyword: NodeKeyword,
    /// Its number (`#3`), if any.
    pub number: Option<u32>,
    /// Its display label, if any.
    pub label: Option<String>,
    /// The parent's name; `None` for a root.
    pub parent: Option<String>,
    /// Children in declaration order.
    pub children: Vec<String>,
    /// Where it is declared.
    pub site: Site,
    /// Declaration order across all the blocks of the taxonomy (for deterministic tie-breaks).
    pub order: usize,
}

/// One taxonomy: every block with this name, merged.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TaxonomyInfo {
    /// Every node, by name.
    pub nodes: BTreeMap<String, NodeInfo>,
    /// Node names by number.
    pub by_number: BTreeMap<u32, String>,
    /// Roots in declaration order.
    pub roots: Vec<String>,
    /// The first block's site.
    pub site: Option<Site>,
}

impl TaxonomyInfo {
    /// Depth of a node (roots are 0), or `None` if the node is unknown or on a cycle.
    pub fn depth(&self, name: &str) -> Option<usize> {
        let mut d = 0;
        let mut cur = self.nodes.get(name)?;
        while let Some(p) = &cur.parent {
            d += 1;
            if d > self.nodes.len() {
                return None;
            }
            cur = self.nodes.get(p)?;
        }
        Some(d)
    }

    /// Whether `anc` is `node` or one of its ancestors.
    pub fn is_ancestor_or_self(&self, anc: &str, node: &str) -> bool {
        let mut cur = Some(node.to_string());
        let mut steps = 0;
        while let Some(n) = cur {
            if n == anc {
                return true;
            }
            steps += 1;
            if steps > self.nodes.len() {
                return false;
            }
            cur = self.nodes.get(&n).and_then(|i| i.parent.clone());
        }
        false
    }
}

/// A slot of an entity kind.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlotInfo {
    /// The slot's type.
    pub ty: Ty,
    /// Where it is declared (or first derived).
    pub site: Site,
    /// What it means, from its `slots` block.
    pub doc: Option<String>,
    /// The rules whose `derive` sets this slot (sorted).
    pub derived_by: Vec<String>,
    /// Declared in a `slots` block (not only derived).
    pub declared: bool,
}

/// The resolved declarations of a checked set of files.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Symbols {
    /// Every taxonomy, by name.
    pub taxonomies: BTreeMap<String, TaxonomyInfo>,
    /// Where each rule is declared, by name.
    pub rules: BTreeMap<String, Site>,
    /// Hands defined in fact libraries (any file that is not a problem or a case).
    pub hands: BTreeMap<String, Site>,
    /// Materials defined in fact libraries.
    pub materials: BTreeMap<String, Site>,
    /// Slot schemas by entity kind (`object`, `task`, `hand`, `obstacle`, ...).
    pub slots: BTreeMap<String, BTreeMap<String, SlotInfo>>,
    /// Entity kinds that have a `slots` block: only their slots are checked.
    pub schema_kinds: BTreeSet<String>,
}

impl Symbols {
    /// A slot of a kind, if the kind's schema or a rule declares it.
    pub fn slot(&self, kind: &str, slot: &str) -> Option<&SlotInfo> {
        self.slots.get(kind).and_then(|s| s.get(slot))
    }

    /// The error for `kind.slot` when `kind` has a schema that does not declare `slot`
    /// (E0103 at `span`, with the nearest declared slot as a hint). The checker adds how to
    /// declare it; the REPL's `set` reports it as is.
    pub fn unknown_slot(&self, kind: &str, slot: &str, file: FileId, span: Span) -> Diagnostic {
        let names = self.slots.get(kind).into_iter().flat_map(|t| t.keys());
        Diagnostic::at(
            Severity::Error,
            code::UNKNOWN_SLOT,
            file,
            span,
            format!("unknown slot `{slot}` of `{kind}`"),
            "not declared",
        )
        .with_opt_note(did_you_mean(slot, names.map(String::as_str)))
    }
}

fn site(file: FileId, span: Span) -> Site {
    Site { file, span }
}

fn duplicate(what: &str, name: &str, file: FileId, span: Span, first: Site) -> Diagnostic {
    Diagnostic::at(
        Severity::Error,
        code::DUPLICATE,
        file,
        span,
        format!("{what} `{name}` is declared twice"),
        "declared again here",
    )
    .with_label(Label::secondary(
        first.file,
        first.span,
        "first declared here",
    ))
}

/// Collects every declaration, reporting duplicates, bad numbers, unknown parents and cycles.
pub fn collect(files: &[CheckInput<'_>], diags: &mut Vec<Diagnostic>) -> Symbols {
    let mut sy = Symbols::default();
    let mut order = 0usize;
    // Top-level nodes that attach under a parent declared elsewhere: resolved after all blocks.
    let mut unders: Vec<(String, String, Path, FileId)> = Vec::new();

    for f in files {
        for item in &f.ast.items {
            match item {
                Item::Taxonomy(t) => {
                    let info = sy.taxonomies.entry(t.name.name.clone()).or_default();
                    if info.site.is_none() {
                        info.site = Some(site(f.file, t.name.span));
                    }
                    for n in &t.nodes {
                        if let Some(u) = &n.under {
                            unders.push((
                                t.name.name.clone(),
                                n.name.name.clone(),
                                u.clone(),
                                f.file,
                            ));
                        }
                        add_node(info, n, None, f.file, &mut order, diags);
                    }
                }
                Item::Rule(r) => {
                    if let Some(first) = sy.rules.get(&r.name.name) {
                        diags.push(duplicate("rule", &r.name.name, f.file, r.name.span, *first));
                    } else {
                        sy.rules
                            .insert(r.name.name.clone(), site(f.file, r.name.span));
                    }
                }
                Item::Entity(e) if e.body.is_some() && is_library(f.kind) => {
                    let table = match e.kind {
                        EntityKind::Hand => &mut sy.hands,
                        EntityKind::Material => &mut sy.materials,
                        _ => continue,
                    };
                    if let Some(first) = table.get(&e.name.name) {
                        diags.push(duplicate(
                            e.kind.keyword(),
                            &e.name.name,
                            f.file,
                            e.name.span,
                            *first,
                        ));
                    } else {
                        table.insert(e.name.name.clone(), site(f.file, e.name.span));
                    }
                }
                Item::Slots(s) => {
                    sy.schema_kinds.insert(s.kind.name.clone());
                    let table = sy.slots.entry(s.kind.name.clone()).or_default();
                    for slot in &s.slots {
                        if let Some(first) = table.get(&slot.name.name) {
                            diags.push(duplicate(
                                "slot",
                                &slot.name.name,
                                f.file,
                                slot.name.span,
                                first.site,
                            ));
                            continue;
                        }
                        let ty = slot_type(&slot.ty, f.file, diags);
                        table.insert(
                            slot.name.name.clone(),
                            SlotInfo {
                                ty,
                                site: site(f.file, slot.name.span),
                                doc: slot.doc.as_ref().map(|d| d.value.clone()),
                                derived_by: Vec::new(),
                                declared: true,
                            },
                        );
                    }
                }
                _ => {}
            }
        }
    }

    // Slots declared by `derive` actions.
    for f in files {
        for item in &f.ast.items {
            let Item::Rule(r) = item else { continue };
            for a in &r.actions {
                let Action::Derive { target, value, .. } = a else {
                    continue;
                };
                let [kind, slot] = target.segments.as_slice() else {
                    continue;
                };
                if !is_entity_word(&kind.name) {
                    continue;
                }
                let table = sy.slots.entry(kind.name.clone()).or_default();
                let entry = table.entry(slot.name.clone()).or_insert_with(|| SlotInfo {
                    ty: literal_type(value),
                    site: site(f.file, slot.span),
                    doc: None,
                    derived_by: Vec::new(),
                    declared: false,
                });
                if !entry.derived_by.contains(&r.name.name) {
                    entry.derived_by.push(r.name.name.clone());
                    entry.derived_by.sort();
                }
            }
        }
    }

    resolve_unders(&mut sy, &unders, diags);
    sy
}

/// Files whose hand and material blocks form the library (problems and cases hold their own).
pub fn is_library(kind: FileKind) -> bool {
    !matches!(kind, FileKind::Problem | FileKind::Case)
}

/// `object`, `task`, `hand`, `scene`: the problem's entities.
pub fn is_entity_word(w: &str) -> bool {
    matches!(w, "object" | "task" | "hand" | "scene")
}

/// The type of a derived value when it is a literal (otherwise not known before checking).
fn literal_type(e: &Expr) -> Ty {
    match &e.kind {
        ExprKind::Bool(_) | ExprKind::Known(_) => Ty::Bool,
        ExprKind::Str(_) => Ty::Str,
        ExprKind::Number { value, unit } => {
            literal_quantity(*value, unit.as_ref()).map_or(Ty::Any, |q| Ty::Quantity(q.dim))
        }
        _ => Ty::Any,
    }
}

fn add_node(
    info: &mut TaxonomyInfo,
    n: &NodeDecl,
    parent: Option<&str>,
    file: FileId,
    order: &mut usize,
    diags: &mut Vec<Diagnostic>,
) {
    let name = &n.name.name;
    if let Some(first) = info.nodes.get(name) {
        diags.push(duplicate("node", name, file, n.name.span, first.site));
    } else {
        let mut number = None;
        if let Some((num, span)) = n.number {
            if !(1..=99).contains(&num) {
                diags.push(Diagnostic::at(
                    Severity::Error,
                    code::NODE_NUMBER_RANGE,
                    file,
                    span,
                    format!("taxonomy number #{num} is outside #1 .. #99"),
                    "out of range",
                ));
            } else if let Some(other) = info.by_number.get(&num) {
                let first = info.nodes.get(other).map(|i| i.site);
                let mut d = Diagnostic::at(
                    Severity::Error,
                    code::DUPLICATE,
                    file,
                    span,
                    format!("taxonomy number #{num} is used twice (also by `{other}`)"),
                    "used again here",
                );
                if let Some(s) = first {
                    d = d.with_label(Label::secondary(s.file, s.span, "first used here"));
                }
                diags.push(d);
            } else {
                info.by_number.insert(num, name.clone());
                number = Some(num);
            }
        }
        info.nodes.insert(
            name.clone(),
            NodeInfo {
                keyword: n.keyword,
                number,
                label: n.label.as_ref().map(|l| l.value.clone()),
                parent: parent.map(str::to_string),
                children: Vec::new(),
                site: site(file, n.name.span),
                order: *order,
            },
        );
        *order += 1;
        match parent {
            Some(p) => {
                if let Some(pi) = info.nodes.get_mut(p) {
                    pi.children.push(name.clone());
                }
            }
            None if n.under.is_none() => info.roots.push(name.clone()),
            None => {}
        }
    }
    for c in &n.children {
        add_node(info, c, Some(name), file, order, diags);
    }
}

fn resolve_unders(
    sy: &mut Symbols,
    unders: &[(String, String, Path, FileId)],
    diags: &mut Vec<Diagnostic>,
) {
    let names: Vec<String> = sy.taxonomies.keys().cloned().collect();
    for (tax, node, under, file) in unders {
        let Some(info) = sy.taxonomies.get_mut(tax) else {
            continue;
        };
        let segs: Vec<&str> = under.segments.iter().map(|s| s.name.as_str()).collect();
        let parent = match segs.as_slice() {
            [t, p] if t == tax => {
                if let Some(num) = p.strip_prefix('#') {
                    num.parse::<u32>()
                        .ok()
                        .and_then(|n| info.by_number.get(&n).cloned())
                } else if info.nodes.contains_key(*p) {
                    Some((*p).to_string())
                } else {
                    None
                }
            }
            [t, _] if names.iter().any(|n| n == t) => {
                diags.push(Diagnostic::at(
                    Severity::Error,
                    code::WRONG_PLACE,
                    *file,
                    under.span,
                    format!("a node of `{tax}` cannot attach under a node of `{t}`"),
                    "another taxonomy",
                ));
                continue;
            }
            _ => {
                diags.push(Diagnostic::at(
                    Severity::Error,
                    code::WRONG_PLACE,
                    *file,
                    under.span,
                    format!("`under` needs a node of this taxonomy: `{tax}.NAME`"),
                    "not a node of this taxonomy",
                ));
                continue;
            }
        };
        let Some(parent) = parent else {
            let last = under.segments.last().map_or(under.span, |s| s.span);
            let wanted = segs.last().copied().unwrap_or("");
            diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::UNKNOWN_PARENT,
                    *file,
                    last,
                    format!(
                        "unknown parent node `{}`",
                        super::super::format::path(under)
                    ),
                    "no such node in this taxonomy",
                )
                .with_opt_note(did_you_mean(wanted, info.nodes.keys().map(String::as_str))),
            );
            continue;
        };
        if let Some(n) = info.nodes.get_mut(node) {
            n.parent = Some(parent.clone());
        }
        if let Some(p) = info.nodes.get_mut(&parent)
            && !p.children.contains(node)
        {
            p.children.push(node.clone());
        }
    }
    // Cycles: a node attached under itself or under one of its descendants never reaches a root.
    for (tax, node, under, file) in unders {
        let Some(info) = sy.taxonomies.get(tax) else {
            continue;
        };
        let mut seen = BTreeSet::new();
        let mut cur = node.clone();
        let mut cycle = false;
        while let Some(p) = info.nodes.get(&cur).and_then(|i| i.parent.clone()) {
            if p == *node {
                cycle = true;
                break;
            }
            if !seen.insert(p.clone()) {
                break;
            }
            cur = p;
        }
        if !cycle {
            continue;
        }
        // Report each cycle once, at the first of its nodes (by declaration order) that says
        // `under`.
        let members: Vec<&String> = seen.iter().chain(std::iter::once(node)).collect();
        let first = members
            .iter()
            .filter(|m| unders.iter().any(|(t, n, _, _)| t == tax && n == **m))
            .min_by_key(|m| info.nodes.get(**m).map_or(usize::MAX, |i| i.order));
        if first != Some(&node) {
            continue;
        }
        let mut chain: Vec<&str> = seen.iter().map(String::as_str).collect();
        chain.sort();
        let msg = if under.segments.last().is_some_and(|s| s.name == *node) {
            format!("node `{node}` is attached under itself")
        } else {
            format!(
                "taxonomy cycle: `{node}` is attached under its own descendant (through {})",
                chain
                    .iter()
                    .map(|c| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        diags.push(Diagnostic::at(
            Severity::Error,
            code::CYCLE,
            *file,
            under.span,
            msg,
            "this makes a cycle",
        ));
    }
}
