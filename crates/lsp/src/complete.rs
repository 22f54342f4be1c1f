//! Completion from the text before the cursor: slots after `ENTITY.` (or a name an `exists`
//! binds), nodes after `TAXONOMY.`, units after a number, a builtin's named arguments inside its
//! call, facts inside `known(...)`, rules after `fired`, hands after `hand`, and otherwise the
//! keywords, builtins (with their named arguments), entity kinds and taxonomies.

use dsl::source::FileId;
use dsl::types::Ty;

use crate::resolve::binding_kind;
use crate::text::{TokenKind, floor_boundary};
use crate::workspace::Workspace;

/// The keywords of the grasp language (the `kw_` rules of the parser's grammar; a test checks
/// that the two lists agree).
pub const KEYWORDS: &[&str] = &[
    "and",
    "belief",
    "case",
    "cf",
    "contains",
    "derive",
    "end",
    "excluded",
    "exists",
    "expect",
    "explanation",
    "fact",
    "fired",
    "friction",
    "grasp",
    "hand",
    "in",
    "material",
    "mentions",
    "node",
    "not",
    "note",
    "object",
    "or",
    "rule",
    "rule_out",
    "salience",
    "scene",
    "set",
    "slots",
    "status",
    "suggest",
    "task",
    "taxonomy",
    "then",
    "top",
    "under",
    "when",
    "where",
    "why_not",
];

/// What a completion item is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    /// A keyword.
    Keyword,
    /// A slot of an entity kind.
    Slot,
    /// A taxonomy node.
    Node,
    /// A unit symbol.
    Unit,
    /// A builtin function.
    Function,
    /// A named argument of a builtin.
    Argument,
    /// An entity kind, a taxonomy, a rule, a hand or a material.
    Name,
}

/// One completion.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// The text shown and, unless `insert` says otherwise, inserted.
    pub label: String,
    /// What it is.
    pub kind: ItemKind,
    /// A short description: a type, a label, a signature.
    pub detail: Option<String>,
    /// A longer description: a doc string.
    pub doc: Option<String>,
    /// A snippet to insert instead of the label (`$1` marks the places to fill).
    pub snippet: Option<String>,
}

impl Item {
    fn new(label: impl Into<String>, kind: ItemKind) -> Item {
        Item {
            label: label.into(),
            kind,
            detail: None,
            doc: None,
            snippet: None,
        }
    }
    fn detail(mut self, d: impl Into<String>) -> Item {
        self.detail = Some(d.into());
        self
    }
}

/// The completions at byte `offset` of `file`, and the byte where the word they replace starts.
pub fn complete(ws: &Workspace, file: FileId, offset: usize) -> (usize, Vec<Item>) {
    let Some(f) = ws.file(file) else {
        return (offset, Vec::new());
    };
    let text = &f.text;
    let offset = floor_boundary(text, offset);
    let before = &text[..offset];
    // The word being typed: letters, digits, `_`, with the dotted head kept apart.
    let word_start = before
        .bytes()
        .rposition(|b| !(b.is_ascii_alphanumeric() || b == b'_'))
        .map_or(0, |i| i + 1);
    let word = &before[word_start..];
    let symbols = ws.symbols();

    // `HEAD.` + word: slots or nodes.
    if word_start > 0 && before.as_bytes()[word_start - 1] == b'.' {
        let head_end = word_start - 1;
        let head_start = before[..head_end]
            .bytes()
            .rposition(|b| !(b.is_ascii_alphanumeric() || b == b'_'))
            .map_or(0, |i| i + 1);
        let head = &before[head_start..head_end];
        if let Some(info) = symbols.taxonomies.get(head) {
            let items = info
                .nodes
                .iter()
                .filter(|(n, _)| n.starts_with(word))
                .map(|(n, i)| {
                    let mut d = String::new();
                    if let Some(l) = &i.label {
                        d.push_str(l);
                    }
                    if let Some(k) = i.number {
                        d.push_str(&format!(" (#{k})"));
                    }
                    Item::new(n.clone(), ItemKind::Node).detail(d.trim().to_string())
                })
                .collect();
            return (word_start, items);
        }
        let kind = if symbols.slots.contains_key(head) {
            Some(head.to_string())
        } else {
            let toks = f.tokens();
            let i = toks.partition_point(|t| t.span.end <= head_start);
            binding_kind(f, toks, i, head)
        };
        let items = kind
            .and_then(|k| symbols.slots.get(&k))
            .map(|slots| {
                slots
                    .iter()
                    .filter(|(n, _)| n.starts_with(word))
                    .map(|(n, info)| {
                        let mut it =
                            Item::new(n.clone(), ItemKind::Slot).detail(info.ty.to_string());
                        it.doc = info.doc.clone();
                        it
                    })
                    .collect()
            })
            .unwrap_or_default();
        return (word_start, items);
    }

    // After a number (on the same line): units.
    let lead = before[..word_start].trim_end_matches([' ', '\t']);
    if lead.ends_with(|c: char| c.is_ascii_digit()) && (word_start > lead.len() || !word.is_empty())
    {
        let toks = f.tokens();
        let j = toks.partition_point(|t| t.span.end <= lead.len());
        let is_number = j
            .checked_sub(1)
            .and_then(|k| toks.get(k))
            .is_some_and(|t| t.kind == TokenKind::Number && t.span.end == lead.len());
        if is_number {
            let items = units::UNITS
                .iter()
                .filter(|u| u.symbol.starts_with(word) && u.symbol != "%")
                .map(|u| {
                    let dim = u.dim.name().unwrap_or("dimensionless").replace('_', " ");
                    Item::new(u.symbol, ItemKind::Unit).detail(dim)
                })
                .collect();
            return (word_start, items);
        }
    }

    let prev_word = lead
        .rsplit(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .next()
        .unwrap_or("");
    let prev_is_word = !prev_word.is_empty() && lead.ends_with(prev_word);
    if prev_is_word && prev_word == "fired" {
        return (word_start, names(symbols.rules.keys(), word));
    }
    if prev_is_word && prev_word == "hand" && !before.trim_end().ends_with('.') {
        let mut items = names(symbols.hands.keys(), word);
        if !items.is_empty() {
            return (word_start, std::mem::take(&mut items));
        }
    }
    if prev_is_word && prev_word == "material" {
        let items = names(symbols.materials.keys(), word);
        if !items.is_empty() {
            return (word_start, items);
        }
    }

    // Inside a call: the builtin's named arguments (and the facts, inside `known(...)`).
    if let Some(func) = open_call(&before[..word_start]) {
        if func == "known" {
            let mut items: Vec<Item> = symbols
                .slots
                .keys()
                .filter(|k| k.starts_with(word))
                .map(|k| Item::new(format!("{k}."), ItemKind::Name).detail("entity kind"))
                .collect();
            items.sort_by(|a, b| a.label.cmp(&b.label));
            return (word_start, items);
        }
        if let Some(sig) = ws.env().builtins.iter().find(|b| b.name == func) {
            let mut items: Vec<Item> = sig
                .params
                .iter()
                .filter(|p| p.name.starts_with(word))
                .map(|p| {
                    let mut it = Item::new(format!("{}:", p.name), ItemKind::Argument).detail(
                        format!("{}{}", p.ty, if p.required { "" } else { " (optional)" }),
                    );
                    it.snippet = Some(format!("{}: $1", p.name));
                    it
                })
                .collect();
            items.extend(general(ws, word));
            return (word_start, items);
        }
    }
    (word_start, general(ws, word))
}

fn names<'a>(it: impl Iterator<Item = &'a String>, word: &str) -> Vec<Item> {
    it.filter(|n| n.starts_with(word))
        .map(|n| Item::new(n.clone(), ItemKind::Name))
        .collect()
}

/// The function whose call's parentheses are still open at the end of `before` (looking back at
/// most a few thousand bytes).
fn open_call(before: &str) -> Option<&str> {
    let from = floor_boundary(before, before.len().saturating_sub(4096));
    let window = &before[from..];
    let mut depth = 0i32;
    for (i, c) in window.char_indices().rev() {
        match c {
            ')' | ']' => depth += 1,
            '[' if depth > 0 => depth -= 1,
            '(' if depth > 0 => depth -= 1,
            '(' => {
                let head = &window[..i];
                let start = head
                    .bytes()
                    .rposition(|b| !(b.is_ascii_alphanumeric() || b == b'_'))
                    .map_or(0, |k| k + 1);
                let name = &head[start..];
                return (!name.is_empty()).then_some(name);
            }
            // A block boundary: no call is open.
            '{' | '}' if depth == 0 => return None,
            _ => {}
        }
    }
    None
}

/// Keywords, builtins, `known`, entity kinds and taxonomies starting with `word`.
fn general(ws: &Workspace, word: &str) -> Vec<Item> {
    let symbols = ws.symbols();
    let mut items: Vec<Item> = KEYWORDS
        .iter()
        .filter(|k| k.starts_with(word))
        .map(|k| Item::new(*k, ItemKind::Keyword))
        .collect();
    if "known".starts_with(word) {
        let mut it = Item::new("known", ItemKind::Function).detail("known(ENTITY.SLOT): bool");
        it.doc = Some("Whether a fact is known; never itself unknown.".into());
        it.snippet = Some("known(${1:object.slot})".into());
        items.push(it);
    }
    for sig in &ws.env().builtins {
        if !sig.name.starts_with(word) {
            continue;
        }
        let mut it =
            Item::new(sig.name.clone(), ItemKind::Function).detail(dsl::check::signature_text(sig));
        it.doc = Some(sig.doc.clone());
        let args: Vec<String> = sig
            .params
            .iter()
            .filter(|p| p.required)
            .enumerate()
            .map(|(i, p)| format!("{}: ${{{}:{}}}", p.name, i + 1, placeholder(&p.ty)))
            .collect();
        it.snippet = Some(format!("{}({})", sig.name, args.join(", ")));
        items.push(it);
    }
    for kind in symbols.slots.keys() {
        if kind.starts_with(word) && !KEYWORDS.contains(&kind.as_str()) {
            items.push(Item::new(kind.clone(), ItemKind::Name).detail("entity kind"));
        }
    }
    for t in symbols.taxonomies.keys() {
        if t.starts_with(word) {
            items.push(Item::new(t.clone(), ItemKind::Name).detail("taxonomy"));
        }
    }
    items
}

fn placeholder(ty: &Ty) -> String {
    match ty {
        Ty::Entity(k) => k.clone(),
        other => other.to_string().replace(['{', '}', '$'], ""),
    }
}
