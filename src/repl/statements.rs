//! Grasp-language statements typed in the session: `object`, `task`, `hand`, `scene` blocks (and
//! `hand NAME` references) become the session's entities; `rule` blocks join its rule base.
//! Each entry is the source `<repl:N>`: its diagnostics point there, and so do the locations
//! of its facts and rules.

use std::fmt::Write as _;
use std::sync::Arc;

use crate::dsl::ast::{EntityKind, Item, Span};
use crate::dsl::diagnostic::{Diagnostic, Severity, code};
use crate::dsl::parse;
use crate::dsl::source::{FileId, FileKind, SourceMap};
use crate::kb::KbError;

use super::session::{Reply, Session, TypedSource};
use super::session_problem::{Origin, Stated, replace};

/// `text` with every byte outside `keep` blanked (newlines stay), so offsets, lines and the
/// kept items are unchanged.
pub(crate) fn keep_only(text: &str, keep: &[Span]) -> String {
    let mut out = String::with_capacity(text.len());
    for (i, c) in text.char_indices() {
        let kept = keep.iter().any(|s| i >= s.start && i < s.end);
        if kept || c == '\n' {
            out.push(c);
        } else {
            for _ in 0..c.len_utf8() {
                out.push(' ');
            }
        }
    }
    out
}

fn refusal(item: &Item) -> Option<(Span, String)> {
    let (span, what, hint) = match item {
        Item::Taxonomy(t) => (
            t.name.span,
            "a taxonomy",
            "put it in a .tax file and `load` it",
        ),
        Item::Slots(s) => (
            s.kind.span,
            "a slots block",
            "put it in a .facts file and `load` it",
        ),
        Item::Friction(f) => (
            f.name.span,
            "a friction table",
            "put it in a .facts file and `load` it",
        ),
        Item::Case(c) => (
            c.name.span,
            "a case",
            "cases run with `prehensile test`; state its object, task and hand here instead",
        ),
        Item::Entity(e) if e.kind == EntityKind::Material => (
            e.name.span,
            "a material",
            "materials belong in the library: put it in a .facts file and `load` it",
        ),
        _ => return None,
    };
    Some((
        span,
        format!("{what} cannot be typed in the session: {hint}"),
    ))
}

impl Session {
    /// Runs the statements of one entry. Nothing changes unless all of them are accepted.
    pub(crate) fn statements(&mut self, input: &str) -> Reply {
        let name = self.entry_name();
        let mut display = SourceMap::new();
        let id = display.add(name.clone(), input.to_string());
        let probe = parse(id, input);
        if probe.has_errors() {
            return Err(self.render(&probe.diagnostics, &display));
        }
        let mut entities = Vec::new();
        let mut rules = Vec::new();
        let mut refused = Vec::new();
        for item in &probe.ast.items {
            if let Some((span, message)) = refusal(item) {
                refused.push(Diagnostic::at(
                    Severity::Error,
                    code::WRONG_PLACE,
                    id,
                    span,
                    message,
                    "not a statement",
                ));
                continue;
            }
            match item {
                Item::Entity(e) => entities.push(e),
                Item::Rule(r) => rules.push(r),
                _ => {}
            }
        }
        if !refused.is_empty() {
            return Err(self.render(&refused, &display));
        }
        let mut out = String::new();

        // Entities: checked against the knowledge base as a problem file would be.
        let entity_spans: Vec<Span> = entities.iter().map(|e| e.span).collect();
        if !entities.is_empty() {
            let text = keep_only(input, &entity_spans);
            let checked = self.check_with_kb(&name, &text, input, FileKind::Problem);
            let shown = self.render(&checked.diagnostics, &checked.sources);
            if checked.has_errors() {
                return Err(shown);
            }
            out.push_str(&shown);
        }

        // Rules: the rule base rebuilt with them; an earlier typed rule of the same name is
        // replaced.
        let mut new_kb = None;
        if !rules.is_empty() {
            let names: Vec<&str> = rules.iter().map(|r| r.name.name.as_str()).collect();
            let spans: Vec<Span> = rules.iter().map(|r| r.span).collect();
            let mut typed = self.without_typed_rules(&names);
            typed.push(TypedSource {
                name: name.clone(),
                text: keep_only(input, &spans),
            });
            match self.rebuild(&self.base, &self.extras, &typed) {
                Ok(k) => {
                    let (diags, sources) = k.kb.diagnostics();
                    let mine: Vec<Diagnostic> = diags
                        .iter()
                        .filter(|d| d.file.is_some_and(|f| sources.name(f) == name))
                        .cloned()
                        .collect();
                    out.push_str(&self.render(&mine, sources));
                    new_kb = Some((k, typed));
                }
                Err(e) => return Err(self.kb_failure(&e, Some(&name))),
            }
        }

        // Everything was accepted: apply.
        let origin = Arc::new(Origin {
            name: name.clone(),
            text: input.to_string(),
            base_dir: None,
        });
        for e in &entities {
            let stated = Stated {
                kind: e.kind,
                name: e.name.name.clone(),
                origin: origin.clone(),
                span: e.span,
                reference: e.body.is_none(),
            };
            let _ = writeln!(out, "{}", self.state(stated));
        }
        if let Some((k, typed)) = new_kb {
            let previous: Vec<String> = self
                .typed
                .iter()
                .flat_map(|t| typed_rule_names(&t.text))
                .collect();
            self.kb = k;
            self.typed = typed;
            let total = self.kb.kb.program().rules().len();
            for r in &rules {
                let verb = if previous.contains(&r.name.name) {
                    "replaced"
                } else {
                    "added"
                };
                let _ = writeln!(
                    out,
                    "rule {} {verb} ({total} rules in the rule base)",
                    r.name.name
                );
            }
            self.changed();
        }
        Ok(out)
    }

    /// Makes `new` the session's entity of its kind, dropping the `set`s of the one it
    /// replaces; returns what to print.
    pub(crate) fn state(&mut self, new: Stated) -> String {
        let kind = new.kind.keyword();
        let mut line = format!("{kind} {}", new.name);
        if new.reference {
            line.push_str(" (library hand)");
        }
        line.push_str(" stated");
        let replaced = replace(&mut self.stated, new);
        let before = self.overrides.len();
        self.overrides.retain(|o| o.kind != kind);
        let dropped = before - self.overrides.len();
        if let Some(old) = replaced {
            let _ = write!(line, " (replaces {kind} {})", old.name);
        }
        if dropped > 0 {
            let _ = write!(line, "; {dropped} earlier `set` on {kind} dropped",);
        }
        self.changed();
        line
    }

    /// The typed sources with the rules of these names blanked out (sources left empty are
    /// dropped).
    fn without_typed_rules(&self, names: &[&str]) -> Vec<TypedSource> {
        self.typed
            .iter()
            .filter_map(|t| {
                let parsed = parse(FileId(0), &t.text);
                let keep: Vec<Span> = parsed
                    .ast
                    .items
                    .iter()
                    .filter_map(|i| match i {
                        Item::Rule(r) if !names.contains(&r.name.name.as_str()) => Some(r.span),
                        _ => None,
                    })
                    .collect();
                if keep.is_empty() {
                    return None;
                }
                Some(TypedSource {
                    name: t.name.clone(),
                    text: keep_only(&t.text, &keep),
                })
            })
            .collect()
    }

    /// The diagnostics of a knowledge base that did not build: those in `file` when given and
    /// there are some, else all of them.
    pub(crate) fn kb_failure(&self, e: &KbError, file: Option<&str>) -> String {
        if let Some(m) = &e.io {
            return self.error(m);
        }
        let mine: Vec<Diagnostic> = match file {
            Some(name) => e
                .diagnostics
                .iter()
                .filter(|d| d.file.is_some_and(|f| e.sources.name(f) == name))
                .cloned()
                .collect(),
            None => Vec::new(),
        };
        let shown: Vec<Diagnostic> = if mine.iter().any(Diagnostic::is_error) {
            mine
        } else {
            e.diagnostics.clone()
        };
        self.render(&shown, &e.sources)
    }
}

/// The names of the rules in a typed source.
fn typed_rule_names(text: &str) -> Vec<String> {
    parse(FileId(0), text)
        .ast
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Rule(r) => Some(r.name.name.clone()),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keep_only_preserves_offsets_and_lines() {
        let text = "object a { }\nrule r \"é\" when x then note \"y\" end\n";
        let rule_start = text.find("rule").unwrap_or(0);
        let kept = keep_only(text, &[Span::new(rule_start, text.len())]);
        assert_eq!(kept.len(), text.len());
        assert_eq!(kept.lines().count(), text.lines().count());
        assert!(kept.starts_with("            \nrule r \"é\""));
    }
}
