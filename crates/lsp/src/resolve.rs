//! What a word in a file names: a taxonomy node, a slot, a rule, a hand, a material, a unit or a
//! builtin. Read from the tokens around the word and the checker's declarations, so that it works
//! in a file with syntax errors too. Hover, definitions, references and rename-free navigation
//! all start here.

use dsl::ast::{Item, Span};
use dsl::check::Symbols;
use dsl::source::FileId;

use crate::text::{Token, TokenKind, token_at};
use crate::workspace::{File, Workspace};

/// Something a word can name.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Target {
    /// A taxonomy: `cutkosky`.
    Taxonomy(String),
    /// A node of a taxonomy: `cutkosky.precision`.
    Node {
        /// The taxonomy's name.
        taxonomy: String,
        /// The node's name.
        node: String,
    },
    /// A slot of an entity kind: `object.mass`.
    Slot {
        /// The entity kind: `object`.
        kind: String,
        /// The slot's name.
        slot: String,
    },
    /// A rule.
    Rule(String),
    /// A library hand.
    Hand(String),
    /// A library material.
    Material(String),
    /// A unit symbol written after a number.
    Unit(String),
    /// A builtin function (or `known`).
    Builtin(String),
}

/// A word and what it names.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// What it names.
    pub target: Target,
    /// The part of the word that names it (the whole word, or `mass` of `o.mass`).
    pub span: Span,
}

/// What the word at `offset` in `file` names, if anything.
pub fn at(ws: &Workspace, file: FileId, offset: usize) -> Option<Resolved> {
    let f = ws.file(file)?;
    let toks = f.tokens();
    let i = token_at(toks, offset)?;
    token(ws.symbols(), f, toks, i)
}

/// What token `i` of `f` names.
pub fn token(symbols: &Symbols, f: &File, toks: &[Token], i: usize) -> Option<Resolved> {
    let t = toks.get(i)?;
    let text = &f.text;
    let word = t.text(text);
    let prev = |k: usize| -> &str {
        i.checked_sub(k)
            .and_then(|j| toks.get(j))
            .map_or("", |p| p.text(text))
    };
    let whole = |target| {
        Some(Resolved {
            target,
            span: t.span,
        })
    };
    match t.kind {
        TokenKind::Word => {}
        TokenKind::Punct if word == "%" && t.same_line && previous_is_number(toks, i) => {
            return whole(Target::Unit("%".into()));
        }
        _ => return None,
    }
    if let Some((tax, num)) = word.split_once('#') {
        let info = symbols.taxonomies.get(tax)?;
        let node = info.by_number.get(&num.parse::<u32>().ok()?)?;
        return whole(Target::Node {
            taxonomy: tax.to_string(),
            node: node.clone(),
        });
    }
    if let Some((head, rest)) = word.split_once('.') {
        if symbols.taxonomies.contains_key(head) {
            return whole(Target::Node {
                taxonomy: head.to_string(),
                node: rest.split('.').next().unwrap_or(rest).to_string(),
            });
        }
        let kind = if symbols.slots.contains_key(head) {
            Some(head.to_string())
        } else {
            binding_kind(f, toks, i, head)
        };
        let kind = kind?;
        let slot = rest.split('.').next().unwrap_or(rest);
        let start = t.span.start + head.len() + 1;
        return Some(Resolved {
            target: Target::Slot {
                kind,
                slot: slot.to_string(),
            },
            span: Span::new(start, start + slot.len()),
        });
    }
    // A single word: its neighbours say what it is.
    let next_is_paren = toks
        .get(i + 1)
        .is_some_and(|n| n.text(text) == "(" && n.span.start == t.span.end);
    if next_is_paren {
        return whole(Target::Builtin(word.to_string()));
    }
    if t.same_line && previous_is_number(toks, i) && units::lookup_unit(word).is_some() {
        return whole(Target::Unit(word.to_string()));
    }
    // A unit term after `*` or `/` of a compound unit: `m/s^2`.
    if matches!(prev(1), "/" | "*" | "^")
        && toks
            .get(i.wrapping_sub(1))
            .is_some_and(|p| p.span.end == t.span.start)
        && units::lookup_unit(word).is_some()
    {
        return whole(Target::Unit(word.to_string()));
    }
    let p1 = prev(1);
    let p2 = prev(2);
    if (matches!(p1, "node" | "grasp" | "under") || (p1 == ":" && is_taxonomy_key(symbols, p2)))
        && let Some(tax) = enclosing_taxonomy(f, t.span.start)
        && symbols
            .taxonomies
            .get(&tax)
            .is_some_and(|x| x.nodes.contains_key(word))
    {
        return whole(Target::Node {
            taxonomy: tax,
            node: word.to_string(),
        });
    }
    if matches!(p1, "rule" | "fired") && symbols.rules.contains_key(word) {
        return whole(Target::Rule(word.to_string()));
    }
    if p1 == "hand" && symbols.hands.contains_key(word) {
        return whole(Target::Hand(word.to_string()));
    }
    if (p1 == "material" || (p1 == ":" && p2 == "material")) && symbols.materials.contains_key(word)
    {
        return whole(Target::Material(word.to_string()));
    }
    if p1 == "," && symbols.materials.contains_key(word) {
        // `friction` pairs: `metal, rubber: 1.0`.
        return whole(Target::Material(word.to_string()));
    }
    if symbols.taxonomies.contains_key(word) && p1 != "." {
        return whole(Target::Taxonomy(word.to_string()));
    }
    if symbols.rules.contains_key(word) {
        return whole(Target::Rule(word.to_string()));
    }
    if symbols.hands.contains_key(word) && matches!(p1, "hand" | ":") {
        return whole(Target::Hand(word.to_string()));
    }
    // A slot declared in a `slots KIND { ... }` block: `mass: mass "..."`.
    if toks.get(i + 1).is_some_and(|n| n.text(text) == ":")
        && let Some(kind) = enclosing_slots(f, t.span.start)
        && symbols.slot(&kind, word).is_some()
    {
        return whole(Target::Slot {
            kind,
            slot: word.to_string(),
        });
    }
    None
}

fn is_taxonomy_key(symbols: &Symbols, key: &str) -> bool {
    symbols.taxonomies.contains_key(key)
}

fn previous_is_number(toks: &[Token], i: usize) -> bool {
    i.checked_sub(1)
        .and_then(|j| toks.get(j))
        .is_some_and(|p| p.kind == TokenKind::Number)
}

/// The taxonomy block around `offset`.
pub fn enclosing_taxonomy(f: &File, offset: usize) -> Option<String> {
    f.ast()?.items.iter().find_map(|item| match item {
        Item::Taxonomy(t) if t.span.start <= offset && offset <= t.span.end => {
            Some(t.name.name.clone())
        }
        _ => None,
    })
}

/// The entity kind of the `slots` block around `offset`.
fn enclosing_slots(f: &File, offset: usize) -> Option<String> {
    f.ast()?.items.iter().find_map(|item| match item {
        Item::Slots(s) if s.span.start <= offset && offset <= s.span.end => {
            Some(s.kind.name.clone())
        }
        _ => None,
    })
}

/// The kind bound to `name` by an `exists KIND NAME` before token `i` in the same rule.
pub fn binding_kind(f: &File, toks: &[Token], i: usize, name: &str) -> Option<String> {
    let text = &f.text;
    let mut j = i;
    while j >= 2 {
        j -= 1;
        let w = toks[j].text(text);
        if w == "rule" && !toks[j].same_line {
            return None;
        }
        if w == name && toks[j - 1].kind == TokenKind::Word && j >= 2 {
            let kw = toks[j - 2].text(text);
            if kw == "exists" {
                return Some(toks[j - 1].text(text).to_string());
            }
        }
    }
    None
}
