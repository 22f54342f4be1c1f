//! `load PATH` and `reload`: problem files give the session's entities; rule, fact and taxonomy
//! files join the knowledge base, and `reload` reads them (and the `--kb` folder) again.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use crate::dsl::ast::{EntityKind, Item};
use crate::dsl::source::FileKind;
use crate::kb::{KB_EXTENSIONS, KnowledgeBase};

use super::session::{ExtraFile, Reply, Session, read_base, read_text};
use super::session_problem::{Origin, Stated};

/// Each rule's source text and location, by name.
fn rule_texts(kb: &KnowledgeBase) -> BTreeMap<String, (String, String)> {
    let mut out = BTreeMap::new();
    for f in kb.files() {
        for item in &f.ast.items {
            if let Item::Rule(r) = item {
                let text = f
                    .text
                    .get(r.span.start..r.span.end)
                    .unwrap_or_default()
                    .to_string();
                out.insert(r.name.name.clone(), (text, f.path.clone()));
            }
        }
    }
    out
}

fn rule_count_in(kb: &KnowledgeBase, file: &str) -> usize {
    kb.program()
        .rules()
        .iter()
        .filter(|r| &*r.location.file == file)
        .count()
}

impl Session {
    /// `load PATH`: a `.grasp` problem states its entities (replacing those of the same kinds);
    /// a `.rules`, `.facts` or `.tax` file joins the knowledge base.
    pub(crate) fn load(&mut self, path: &Path) -> Reply {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "grasp" {
            self.load_problem(path)
        } else if KB_EXTENSIONS.contains(&ext) {
            self.load_kb_file(path)
        } else if ext == "case" {
            Err(self.error(format!(
                "{}: cases run with `prehensile test`; load a .grasp problem or a .rules, .facts or .tax file",
                path.display()
            )))
        } else {
            Err(self.error(format!(
                "cannot load {}: expected a .grasp problem or a .rules, .facts or .tax file",
                path.display()
            )))
        }
    }

    fn load_problem(&mut self, path: &Path) -> Reply {
        let name = path.display().to_string();
        let text = read_text(path, &name).map_err(|f| self.read_failure(f))?;
        let checked = self.check_with_kb(&name, &text, &text, FileKind::Problem);
        let shown = self.render(&checked.diagnostics, &checked.sources);
        if checked.has_errors() {
            return Err(shown);
        }
        let origin = Arc::new(Origin {
            name: name.clone(),
            text: text.clone(),
            base_dir: path.parent().map(Path::to_path_buf),
        });
        let stated: Vec<Stated> = checked
            .parsed
            .ast
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Entity(e) if e.kind != EntityKind::Material => Some(Stated {
                    kind: e.kind,
                    name: e.name.name.clone(),
                    origin: origin.clone(),
                    span: e.span,
                    reference: e.body.is_none(),
                }),
                _ => None,
            })
            .collect();
        if stated.is_empty() {
            return Err(format!(
                "{shown}{}",
                self.error(format!("{name} states no object, task, hand or scene"))
            ));
        }
        let mut out = shown;
        let _ = writeln!(out, "loaded {name}");
        for s in stated {
            let _ = writeln!(out, "  {}", self.state(s));
        }
        Ok(out)
    }

    fn load_kb_file(&mut self, path: &Path) -> Reply {
        let name = path.display().to_string();
        let text = read_text(path, &name).map_err(|f| self.read_failure(f))?;
        let mut extras = self.extras.clone();
        let again = match extras.iter_mut().find(|e| e.path == path) {
            Some(e) => {
                e.text = text;
                true
            }
            None => {
                extras.push(ExtraFile {
                    path: path.to_path_buf(),
                    name: name.clone(),
                    text,
                });
                false
            }
        };
        let k = self
            .rebuild(&self.base, &extras, &self.typed)
            .map_err(|e| self.kb_failure(&e, Some(&name)))?;
        let (diags, sources) = k.kb.diagnostics();
        let mine: Vec<_> = diags
            .iter()
            .filter(|d| d.file.is_some_and(|f| sources.name(f) == name))
            .cloned()
            .collect();
        let mut out = self.render(&mine, sources);
        let rules = rule_count_in(&k.kb, &name);
        let total = k.kb.program().rules().len();
        let _ = writeln!(
            out,
            "{} {name}: {rules} rule{} ({total} in the rule base)",
            if again { "loaded again" } else { "loaded" },
            if rules == 1 { "" } else { "s" }
        );
        self.kb = k;
        self.extras = extras;
        self.changed();
        Ok(out)
    }

    /// `reload`: reads the knowledge base's folder and the loaded files again, shows their
    /// diagnostics, and keeps the session's facts and typed rules. If the files no longer load,
    /// the session keeps the rule base it had.
    pub(crate) fn reload(&mut self) -> Reply {
        let base = read_base(self.opts.kb_dir.as_deref()).map_err(|e| self.kb_failure(&e, None))?;
        let mut extras = self.extras.clone();
        for e in &mut extras {
            e.text = read_text(&e.path, &e.name).map_err(|f| self.read_failure(f))?;
        }
        let k = match self.rebuild(&base, &extras, &self.typed) {
            Ok(k) => k,
            Err(e) => {
                let mut out = self.kb_failure(&e, None);
                let (errors, _) = crate::dsl::diagnostic::count(&e.diagnostics);
                let _ = writeln!(
                    out,
                    "{}",
                    self.error(format!(
                        "reload failed ({errors} error{}): the session keeps the rules it had",
                        if errors == 1 { "" } else { "s" }
                    ))
                );
                return Err(out);
            }
        };
        let (diags, sources) = k.kb.diagnostics();
        let mut out = self.render(diags, sources);
        let before = rule_texts(&self.kb.kb);
        let after = rule_texts(&k.kb);
        let total = k.kb.program().rules().len();
        let _ = writeln!(
            out,
            "reloaded {} file{}: {total} rules (was {}); the session's facts are kept",
            k.kb.files().len(),
            if k.kb.files().len() == 1 { "" } else { "s" },
            self.kb.kb.program().rules().len()
        );
        for (name, (text, file)) in &after {
            match before.get(name) {
                None => {
                    let _ = writeln!(out, "  + rule {name} ({file})");
                }
                Some((old, _)) if old != text => {
                    let _ = writeln!(out, "  ~ rule {name} ({file})");
                }
                Some(_) => {}
            }
        }
        for (name, (_, file)) in &before {
            if !after.contains_key(name) {
                let _ = writeln!(out, "  - rule {name} ({file})");
            }
        }
        self.kb = k;
        self.base = base;
        self.extras = extras;
        self.changed();
        Ok(out)
    }
}
