//! Tab completion, as a pure function of the session's [`Vocabulary`] and the text before the
//! cursor: command names first on a line; taxonomy nodes after `why`, `why-not`, `compare` and
//! `taxonomy` (`cutkosky.` then the node names); slots after `object.`, `task.`, ... (from the
//! schema), and a slot's allowed values after `set ENTITY.SLOT =`; hand names after `hand `; rule
//! names after `rules `; file paths after `load ` and `report `; `known(` in a rule, and facts
//! inside it.

use std::collections::BTreeMap;
use std::path::Path;

use crate::dsl::types::Ty;

use super::input::{COMMANDS, STATEMENT_WORDS, skip_trivia};
use super::session::Session;

/// The names completion offers, taken from the session after each entry.
#[derive(Clone, Debug, Default)]
pub struct Vocabulary {
    /// Taxonomy names: `cutkosky`.
    pub taxonomies: Vec<String>,
    /// Qualified node names: `cutkosky.tripod`.
    pub nodes: Vec<String>,
    /// Slot names and types by entity kind, from the schema.
    pub slots: BTreeMap<String, Vec<(String, Ty)>>,
    /// Library hands.
    pub hands: Vec<String>,
    /// Rule names, for `rules NAME`.
    pub rules: Vec<String>,
}

impl Session {
    /// What completion offers now.
    pub fn vocabulary(&self) -> Vocabulary {
        let kb = &self.kb.kb;
        let mut v = Vocabulary::default();
        for t in kb.taxonomies().iter() {
            v.taxonomies.push(t.name().to_string());
            for n in t.nodes() {
                v.nodes.push(t.qualified(n));
            }
        }
        for (kind, slots) in &self.kb.symbols.slots {
            v.slots.insert(
                kind.clone(),
                slots
                    .iter()
                    .map(|(name, info)| (name.clone(), info.ty.clone()))
                    .collect(),
            );
        }
        v.hands = kb.hands().keys().cloned().collect();
        v.rules = kb
            .program()
            .rules()
            .iter()
            .map(|r| r.name.to_string())
            .collect();
        v
    }
}

fn is_word_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '#' | '-')
}

fn starting_with<'a>(prefix: &str, items: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let mut out: Vec<String> = items
        .into_iter()
        .filter(|i| i.starts_with(prefix))
        .map(str::to_string)
        .collect();
    out.sort();
    out.dedup();
    out
}

impl Vocabulary {
    /// Node names: qualified ones once a `.` or `#` is typed; before that, the taxonomies
    /// (with their dot) and the bare node names.
    fn nodes_for(&self, word: &str) -> Vec<String> {
        if word.contains(['.', '#']) {
            return starting_with(word, self.nodes.iter().map(String::as_str));
        }
        let mut out: Vec<String> = self
            .taxonomies
            .iter()
            .map(|t| format!("{t}."))
            .filter(|t| t.starts_with(word))
            .collect();
        if !word.is_empty() {
            out.extend(starting_with(
                word,
                self.nodes
                    .iter()
                    .filter_map(|n| n.split_once('.').map(|(_, local)| local)),
            ));
        }
        out.sort();
        out.dedup();
        out
    }

    /// `kind.slot` names: kinds (with their dot) until a `.` is typed.
    fn facts_for(&self, word: &str, kinds: Option<&[&str]>) -> Vec<String> {
        let allowed = |k: &str| kinds.is_none_or(|ks| ks.contains(&k));
        match word.split_once('.') {
            Some((kind, _)) if allowed(kind) => match self.slots.get(kind) {
                Some(slots) => {
                    let names: Vec<String> =
                        slots.iter().map(|(s, _)| format!("{kind}.{s}")).collect();
                    starting_with(word, names.iter().map(String::as_str))
                }
                None => Vec::new(),
            },
            Some(_) => Vec::new(),
            None => {
                let names: Vec<String> = self
                    .slots
                    .keys()
                    .filter(|k| allowed(k))
                    .map(|k| format!("{k}."))
                    .collect();
                starting_with(word, names.iter().map(String::as_str))
            }
        }
    }

    /// Values a slot's type allows: its `one_of` words, `true`/`false`, nodes.
    fn values_for(&self, target: &str, word: &str) -> Vec<String> {
        let Some((kind, slot)) = target.split_once('.') else {
            return Vec::new();
        };
        let ty = self
            .slots
            .get(kind)
            .and_then(|s| s.iter().find(|(n, _)| n == slot))
            .map(|(_, t)| t);
        match ty {
            Some(Ty::OneOf(xs)) => starting_with(word, xs.iter().map(String::as_str)),
            Some(Ty::Bool) => starting_with(word, ["true", "false"]),
            Some(Ty::Node) => self.nodes_for(word),
            Some(Ty::List(t)) if **t == Ty::Node => self.nodes_for(word),
            _ => Vec::new(),
        }
    }
}

/// Files and folders whose path starts with `word` (folders end with `/`), relative to the
/// working folder unless `word` is absolute. Hidden entries only when asked for with a `.`.
pub fn complete_path(word: &str) -> Vec<String> {
    let (dir, prefix) = match word.rfind('/') {
        Some(i) => (&word[..=i], &word[i + 1..]),
        None => ("", word),
    };
    let read = if dir.is_empty() { "." } else { dir };
    let Ok(entries) = std::fs::read_dir(Path::new(read)) else {
        return Vec::new();
    };
    let mut out: Vec<String> = entries
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            if !name.starts_with(prefix) || (name.starts_with('.') && !prefix.starts_with('.')) {
                return None;
            }
            let is_dir = e.file_type().is_ok_and(|t| t.is_dir())
                || (e.file_type().is_ok_and(|t| t.is_symlink()) && e.path().is_dir());
            Some(format!("{dir}{name}{}", if is_dir { "/" } else { "" }))
        })
        .collect();
    out.sort();
    out
}

/// Completions of the word that ends at `pos` in `line` (the whole entry so far): the byte
/// where the word starts and the candidates that replace it, sorted.
pub fn complete(v: &Vocabulary, line: &str, pos: usize) -> (usize, Vec<String>) {
    let Some(before) = line.get(..pos) else {
        return (pos, Vec::new());
    };
    let lead = before.len() - skip_trivia(before).len();
    let body = &before[lead..];
    let tokens: Vec<&str> = body.split_whitespace().collect();
    let new_word = body.is_empty() || body.ends_with(char::is_whitespace);
    let index = if new_word {
        tokens.len()
    } else {
        tokens.len().saturating_sub(1)
    };
    let first = tokens.first().copied().unwrap_or("");
    // Paths run to the cursor from the first non-blank after the command.
    if index >= 1 && matches!(first, "load" | "report") {
        let rest = &body[first.len()..];
        let word = rest.trim_start();
        let start = pos - word.len();
        return (start, complete_path(word));
    }
    let start = before
        .char_indices()
        .rev()
        .find(|(_, c)| !is_word_char(*c))
        .map_or(0, |(i, c)| i + c.len_utf8())
        .max(lead);
    let word = &before[start..];
    let candidates = if index == 0 {
        starting_with(word, COMMANDS.iter().chain(STATEMENT_WORDS.iter()).copied())
    } else {
        match first {
            "help" if index == 1 => {
                starting_with(word, COMMANDS.iter().chain(STATEMENT_WORDS.iter()).copied())
            }
            "trace" if index == 1 => starting_with(word, ["on", "off"]),
            "why" if index == 1 => {
                let mut c = v.nodes_for(word);
                c.extend(v.facts_for(word, None));
                c.sort();
                c.dedup();
                c
            }
            "why-not" | "why_not" | "compare" | "taxonomy" => v.nodes_for(word),
            "rules" if index == 1 => starting_with(word, v.rules.iter().map(String::as_str)),
            "set" if index == 1 => {
                v.facts_for(word, Some(&["object", "task", "hand", "scene", "planner"]))
            }
            "set" => match tokens.get(1) {
                Some(target) if body.contains('=') => {
                    let target = target.split('=').next().unwrap_or("");
                    v.values_for(target, word)
                }
                _ => Vec::new(),
            },
            "hand" if index == 1 && !body.contains('{') => {
                starting_with(word, v.hands.iter().map(String::as_str))
            }
            _ if word.contains('.') => {
                let head = word.split('.').next().unwrap_or("");
                if v.taxonomies.iter().any(|t| t == head) {
                    v.nodes_for(word)
                } else {
                    v.facts_for(word, None)
                }
            }
            // `known(` takes a fact: the kinds, then their slots.
            _ if before[..start].ends_with("known(") => v.facts_for(word, None),
            // A rule's condition may ask whether a fact is known at all.
            "rule" if !word.is_empty() && "known".starts_with(word) => vec!["known(".to_string()],
            _ => Vec::new(),
        }
    };
    (start, candidates)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vocabulary() -> Vocabulary {
        let mut v = Vocabulary::default();
        v.slots.insert(
            "task".into(),
            vec![("lift".into(), Ty::Bool), ("load".into(), Ty::Bool)],
        );
        v.slots
            .insert("object".into(), vec![("mass".into(), Ty::Bool)]);
        v
    }

    #[test]
    fn known_in_a_rule_and_facts_inside_it() {
        let v = vocabulary();
        let line = "rule r \"x\"\nwhen\n  kn";
        assert_eq!(
            complete(&v, line, line.len()),
            (line.len() - 2, vec!["known(".into()])
        );
        let line = "rule r \"x\" when not known(ta";
        assert_eq!(complete(&v, line, line.len()).1, ["task."]);
        let line = "rule r \"x\" when known(task.l";
        assert_eq!(complete(&v, line, line.len()).1, ["task.lift", "task.load"]);
        // Not a command, and not outside rules.
        assert!(!complete(&v, "kn", 2).1.contains(&"known(".to_string()));
        assert!(complete(&v, "why kn", 6).1.is_empty());
    }
}
