//! Document symbols: a file's taxonomies (with their nodes as a tree), rules, schemas, entities,
//! friction tables and cases, for an editor's outline and "go to symbol".

use dsl::ast::{Item, NodeDecl, NodeKeyword, Span};
use lsp_types::{DocumentSymbol, SymbolKind};

use crate::workspace::File;

#[allow(deprecated)] // `deprecated` is a required field of the struct, deprecated in favour of tags.
fn symbol(
    f: &File,
    name: String,
    detail: Option<String>,
    kind: SymbolKind,
    span: Span,
    name_span: Span,
    children: Vec<DocumentSymbol>,
) -> DocumentSymbol {
    let range = f.lines.range(&f.text, span);
    let mut selection = f.lines.range(&f.text, name_span);
    // The selection must lie inside the range.
    if selection.start < range.start || selection.end > range.end {
        selection = range;
    }
    DocumentSymbol {
        name: if name.is_empty() { "_".into() } else { name },
        detail,
        kind,
        tags: None,
        deprecated: None,
        range,
        selection_range: selection,
        children: (!children.is_empty()).then_some(children),
    }
}

fn nodes(f: &File, list: &[NodeDecl]) -> Vec<DocumentSymbol> {
    list.iter()
        .map(|n| {
            let mut detail = n.label.as_ref().map(|l| l.value.clone());
            if let Some((k, _)) = n.number {
                detail = Some(
                    format!("#{k} {}", detail.unwrap_or_default())
                        .trim()
                        .to_string(),
                );
            }
            let kind = match n.keyword {
                NodeKeyword::Grasp => SymbolKind::ENUM_MEMBER,
                NodeKeyword::Node => SymbolKind::ENUM,
            };
            symbol(
                f,
                n.name.name.clone(),
                detail,
                kind,
                n.span,
                n.name.span,
                nodes(f, &n.children),
            )
        })
        .collect()
}

/// The symbols of a file, in source order.
pub fn symbols(f: &File) -> Vec<DocumentSymbol> {
    let Some(ast) = f.ast() else {
        return Vec::new();
    };
    ast.items
        .iter()
        .filter_map(|item| {
            Some(match item {
                Item::Taxonomy(t) => symbol(
                    f,
                    t.name.name.clone(),
                    t.doc.as_ref().map(|d| d.value.clone()),
                    SymbolKind::NAMESPACE,
                    t.span,
                    t.name.span,
                    nodes(f, &t.nodes),
                ),
                Item::Rule(r) => symbol(
                    f,
                    r.name.name.clone(),
                    r.salience.map(|(s, _)| format!("salience {s}")),
                    SymbolKind::FUNCTION,
                    r.span,
                    r.name.span,
                    Vec::new(),
                ),
                Item::Entity(e) => symbol(
                    f,
                    e.name.name.clone(),
                    Some(e.kind.keyword().to_string()),
                    SymbolKind::OBJECT,
                    e.span,
                    e.name.span,
                    Vec::new(),
                ),
                Item::Slots(s) => symbol(
                    f,
                    format!("slots {}", s.kind.name),
                    s.doc.as_ref().map(|d| d.value.clone()),
                    SymbolKind::STRUCT,
                    s.span,
                    s.kind.span,
                    s.slots
                        .iter()
                        .map(|slot| {
                            symbol(
                                f,
                                slot.name.name.clone(),
                                Some(
                                    f.text
                                        .get(slot.ty.span.start..slot.ty.span.end)
                                        .unwrap_or("")
                                        .to_string(),
                                ),
                                SymbolKind::FIELD,
                                slot.span,
                                slot.name.span,
                                Vec::new(),
                            )
                        })
                        .collect(),
                ),
                Item::Friction(fr) => symbol(
                    f,
                    format!("friction {}", fr.name.name),
                    fr.doc.as_ref().map(|d| d.value.clone()),
                    SymbolKind::CONSTANT,
                    fr.span,
                    fr.name.span,
                    Vec::new(),
                ),
                Item::Case(c) => symbol(
                    f,
                    c.name.value.clone(),
                    Some("case".into()),
                    SymbolKind::EVENT,
                    c.span,
                    c.name.span,
                    Vec::new(),
                ),
                Item::Error(_) => return None,
            })
        })
        .collect()
}
