//! Hover text (Markdown) for what a word names: a slot's type, unit and doc string; a node's
//! path, attributes and mapping to the other taxonomy; a rule's rationale and salience; a unit's
//! SI value; a hand's or material's properties; a builtin's signature.

use std::fmt::Write as _;

use dsl::ast::{EntityDecl, Item, NodeDecl, Property, RuleDecl, Span};
use dsl::check::Site;
use dsl::types::Ty;

use crate::resolve::Target;
use crate::workspace::Workspace;

/// The hover text for `target`, or `None` when nothing is known about it.
pub fn hover(ws: &Workspace, target: &Target) -> Option<String> {
    match target {
        Target::Taxonomy(t) => taxonomy(ws, t),
        Target::Node { taxonomy, node } => self::node(ws, taxonomy, node),
        Target::Slot { kind, slot } => self::slot(ws, kind, slot),
        Target::Rule(r) => rule(ws, r),
        Target::Hand(h) => entity(ws, "hand", h, ws.symbols().hands.get(h).copied()),
        Target::Material(m) => entity(ws, "material", m, ws.symbols().materials.get(m).copied()),
        Target::Unit(u) => unit(u),
        Target::Builtin(b) => builtin(ws, b),
    }
}

/// The source text of a span of a file (empty when it does not fit).
fn snippet(ws: &Workspace, site: Site) -> &str {
    ws.file(site.file)
        .and_then(|f| f.text.get(site.span.start..site.span.end))
        .unwrap_or("")
}

fn span_text(ws: &Workspace, file: dsl::source::FileId, span: Span) -> String {
    snippet(ws, Site { file, span }).to_string()
}

fn location(ws: &Workspace, site: Site) -> String {
    match ws.file(site.file) {
        Some(f) => {
            let p = f.lines.position(&f.text, site.span.start);
            let name = match &f.origin {
                crate::workspace::Origin::Disk(p) => p
                    .file_name()
                    .map_or_else(|| f.name.clone(), |n| n.to_string_lossy().into_owned()),
                crate::workspace::Origin::Context(n) => format!("{n} (knowledge base)"),
            };
            format!("{name}:{}:{}", p.line + 1, p.character + 1)
        }
        None => String::new(),
    }
}

fn taxonomy(ws: &Workspace, name: &str) -> Option<String> {
    let info = ws.symbols().taxonomies.get(name)?;
    let mut s = format!("**taxonomy `{name}`**: {} nodes", info.nodes.len());
    if let Some(site) = info.site {
        let doc = ws.file(site.file).and_then(|f| {
            f.ast()?.items.iter().find_map(|i| match i {
                Item::Taxonomy(t) if t.name.span == site.span => t.doc.clone(),
                _ => None,
            })
        });
        if let Some(doc) = doc {
            let _ = write!(s, "\n\n{}", doc.value);
        }
    }
    Some(s)
}

/// The declaration of a node: the `NodeDecl` whose name is at `span`.
fn find_node(nodes: &[NodeDecl], span: Span) -> Option<&NodeDecl> {
    nodes.iter().find_map(|n| {
        if n.name.span == span {
            Some(n)
        } else if n.span.start <= span.start && span.end <= n.span.end {
            find_node(&n.children, span)
        } else {
            None
        }
    })
}

fn node_decl(ws: &Workspace, site: Site) -> Option<&NodeDecl> {
    let ast = ws.file(site.file)?.ast()?;
    ast.items.iter().find_map(|i| match i {
        Item::Taxonomy(t) => find_node(&t.nodes, site.span),
        _ => None,
    })
}

fn node(ws: &Workspace, tax: &str, name: &str) -> Option<String> {
    let symbols = ws.symbols();
    let info = symbols.taxonomies.get(tax)?;
    let n = info.nodes.get(name)?;
    let mut s = format!("**{tax}.{name}**");
    if let Some(label) = &n.label {
        let _ = write!(s, " \"{label}\"");
    }
    if let Some(num) = n.number {
        let _ = write!(s, " (#{num})");
    }
    let kind = if n.children.is_empty() {
        "grasp type (leaf)"
    } else {
        "branch"
    };
    let _ = write!(s, ", {kind}");
    // The path from the root; bounded, so a cycle (reported by the checker) cannot loop.
    let mut path = vec![name.to_string()];
    let mut cur = n;
    while let Some(p) = &cur.parent {
        if path.len() > info.nodes.len() || path.contains(p) {
            break;
        }
        path.push(p.clone());
        match info.nodes.get(p) {
            Some(next) => cur = next,
            None => break,
        }
    }
    path.reverse();
    let _ = write!(s, "\n\npath: {}", path.join(" > "));
    if !n.children.is_empty() {
        let _ = write!(s, "\n\nchildren: {}", n.children.join(", "));
    }
    if let Some(decl) = node_decl(ws, n.site) {
        let (mappings, attrs): (Vec<&Property>, Vec<&Property>) = decl
            .props
            .iter()
            .partition(|p| symbols.taxonomies.contains_key(&p.key.name));
        if !attrs.is_empty() {
            s.push_str("\n\nattributes:");
            for p in attrs {
                let _ = write!(
                    s,
                    "\n- `{}`: {}",
                    p.key.name,
                    span_text(ws, n.site.file, p.value.span)
                );
            }
        }
        for p in mappings {
            let v = span_text(ws, n.site.file, p.value.span);
            // `feix: 14` names the other taxonomy's node by its number.
            let named = v
                .parse::<u32>()
                .ok()
                .and_then(|k| symbols.taxonomies.get(&p.key.name)?.by_number.get(&k))
                .map_or_else(
                    || format!("`{v}`"),
                    |m| format!("`{}.{m}` (#{v})", p.key.name),
                );
            let _ = write!(s, "\n\nin {}: {named}", title(&p.key.name));
        }
    }
    // Nodes of the other taxonomies that map to this one.
    let qualified = format!("{tax}.{name}");
    for (other, oinfo) in &symbols.taxonomies {
        if other == tax {
            continue;
        }
        let mapped: Vec<String> = oinfo
            .nodes
            .iter()
            .filter(|(_, on)| {
                node_decl(ws, on.site).is_some_and(|d| {
                    d.props.iter().any(|p| {
                        p.key.name == tax && {
                            let v = span_text(ws, on.site.file, p.value.span);
                            v == qualified
                                || n.number.is_some_and(|k| {
                                    v == format!("{tax}#{k}") || v == k.to_string()
                                })
                        }
                    })
                })
            })
            .map(|(on, i)| match i.number {
                Some(k) => format!("`{other}.{on}` (#{k})"),
                None => format!("`{other}.{on}`"),
            })
            .collect();
        if !mapped.is_empty() {
            let _ = write!(s, "\n\nfrom {}: {}", title(other), mapped.join(", "));
        }
    }
    let _ = write!(s, "\n\ndeclared at {}", location(ws, n.site));
    Some(s)
}

fn title(name: &str) -> String {
    let mut c = name.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// The SI base units of a slot's type, when it is a quantity.
fn unit_of(ty: &Ty) -> Option<String> {
    match ty {
        Ty::Quantity(d) if !d.is_dimensionless() => Some(d.base_units()),
        Ty::List(t) | Ty::Range(t) => unit_of(t),
        _ => None,
    }
}

fn slot(ws: &Workspace, kind: &str, slot: &str) -> Option<String> {
    let info = ws.symbols().slot(kind, slot)?;
    let mut s = format!("**{kind}.{slot}**: `{}`", info.ty);
    if let Some(u) = unit_of(&info.ty) {
        let _ = write!(s, " (SI unit: {u})");
    }
    if let Some(doc) = &info.doc {
        let _ = write!(s, "\n\n{doc}");
    }
    if !info.derived_by.is_empty() {
        let _ = write!(s, "\n\nderived by: {}", info.derived_by.join(", "));
    }
    if info.declared {
        let _ = write!(s, "\n\ndeclared at {}", location(ws, info.site));
    }
    Some(s)
}

fn rule_decl(ws: &Workspace, site: Site) -> Option<&RuleDecl> {
    ws.file(site.file)?
        .ast()?
        .items
        .iter()
        .find_map(|i| match i {
            Item::Rule(r) if r.name.span == site.span => Some(r),
            _ => None,
        })
}

fn rule(ws: &Workspace, name: &str) -> Option<String> {
    let site = *ws.symbols().rules.get(name)?;
    let mut s = format!("**rule `{name}`**");
    if let Some(r) = rule_decl(ws, site) {
        let salience = r.salience.map_or(0, |(v, _)| v);
        let _ = write!(
            s,
            ", salience {salience}{}: {} condition{}, {} action{}",
            if r.salience.is_none() {
                " (default)"
            } else {
                ""
            },
            r.conditions.len(),
            if r.conditions.len() == 1 { "" } else { "s" },
            r.actions.len(),
            if r.actions.len() == 1 { "" } else { "s" },
        );
        match &r.rationale {
            Some(doc) => {
                let _ = write!(s, "\n\n{}", doc.value);
            }
            None => s.push_str("\n\n(no rationale)"),
        }
    }
    let _ = write!(s, "\n\ndeclared at {}", location(ws, site));
    Some(s)
}

fn entity_decl(ws: &Workspace, site: Site) -> Option<&EntityDecl> {
    ws.file(site.file)?
        .ast()?
        .items
        .iter()
        .find_map(|i| match i {
            Item::Entity(e) if e.name.span == site.span => Some(e),
            _ => None,
        })
}

fn entity(ws: &Workspace, keyword: &str, name: &str, site: Option<Site>) -> Option<String> {
    let site = site?;
    let mut s = format!("**{keyword} `{name}`**");
    if let Some(e) = entity_decl(ws, site) {
        if let Some(doc) = &e.doc {
            let _ = write!(s, ": {}", doc.value);
        }
        if let Some(body) = &e.body {
            s.push('\n');
            for p in body {
                let _ = write!(
                    s,
                    "\n- `{}`: {}",
                    p.key.name,
                    span_text(ws, site.file, p.value.span)
                );
            }
        }
    }
    let _ = write!(s, "\n\ndeclared at {}", location(ws, site));
    Some(s)
}

/// A number in plain notation, up to 12 significant digits.
fn number(x: f64) -> String {
    let s = format!("{x:.12e}");
    match s.parse::<f64>() {
        Ok(v) => format!("{v}"),
        Err(_) => s,
    }
}

fn unit(symbol: &str) -> Option<String> {
    let def = units::lookup_unit(symbol)?;
    let dim = match def.dim.name() {
        Some(n) => n.replace('_', " "),
        None if def.dim.is_dimensionless() => "dimensionless".into(),
        None => def.dim.base_units(),
    };
    let base = if def.dim.is_dimensionless() {
        String::new()
    } else {
        format!(" {}", def.dim.base_units())
    };
    Some(format!(
        "**unit `{symbol}`**: {dim}; 1 {symbol} = {}{base} (SI)",
        number(def.factor)
    ))
}

fn builtin(ws: &Workspace, name: &str) -> Option<String> {
    if name == "known" {
        return Some(
            "**known(ENTITY.SLOT)**: `bool`\n\nWhether a fact is known; never itself unknown."
                .into(),
        );
    }
    let sig = ws.env().builtins.iter().find(|b| b.name == name)?;
    let mut s = format!(
        "**{}**\n\n{}",
        dsl::check::signature_text(sig),
        sig.doc.trim()
    );
    if let Some(u) = unit_of(&sig.returns) {
        let _ = write!(s, "\n\nreturns {} ({u})", sig.returns);
    }
    Some(s)
}
