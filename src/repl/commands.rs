//! The session's commands: each a word at the start of an entry, with its arguments on the same
//! line.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use crate::dsl::ast::Span;
use crate::dsl::check::describe;
use crate::dsl::diagnostic::{Diagnostic, Severity, code};
use crate::dsl::parser::parse_expr;
use crate::dsl::source::SourceMap;
use crate::dsl::suggest::closest;
use crate::dsl::suggest::did_you_mean;
use crate::dsl::types::Ty;
use crate::engine::render::{TextOptions, firing_text, inference_text};
use crate::engine::{Location, RunOptions, Value, constant};
use crate::taxonomy::{Format, RenderOptions};
use crate::units::Quantity;

use super::explain::why_fact;
use super::help;
use super::input::{first_word, skip_trivia};
use super::session::{Reply, Run, Session};
use super::session_problem::{BuildFailure, Origin, Override, build_problem};

/// Kinds whose facts `set` may change.
const SETTABLE: [&str; 5] = ["object", "task", "hand", "scene", "planner"];

/// A path argument, with surrounding quotes removed.
fn unquote(s: &str) -> &str {
    let s = s.trim();
    s.strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(s)
}

/// The type a value has, for messages.
fn value_ty(v: &Value) -> Ty {
    match v {
        Value::Quantity(q) => Ty::Quantity(q.dim),
        Value::Bool(_) => Ty::Bool,
        Value::Symbol(_) => Ty::Symbol,
        Value::Str(_) => Ty::Str,
        Value::Node(_) => Ty::Node,
        Value::List(xs) => Ty::List(Box::new(xs.first().map_or(Ty::Any, value_ty))),
        Value::Range(r) => Ty::Range(Box::new(value_ty(&r.0))),
        Value::Record(_) => Ty::Record(Vec::new()),
        Value::Entity(e) => Ty::Entity(e.kind.to_string()),
    }
}

/// Why a value does not fit a slot's type.
#[derive(Debug, PartialEq)]
struct Misfit {
    code: &'static str,
    /// What the value is (`a length`); for a value outside a `one_of`, the word.
    got: String,
    notes: Vec<String>,
}

fn misfit(code: &'static str, v: &Value) -> Misfit {
    Misfit {
        code,
        got: describe(&value_ty(v)),
        notes: Vec::new(),
    }
}

/// Checks a value against a slot type; a bare `0` takes the slot's dimension.
fn fits(v: Value, ty: &Ty) -> Result<Value, Misfit> {
    match (ty, &v) {
        (Ty::Any | Ty::Entity(_) | Ty::Record(_) | Ty::SameAsArg(_), _) => Ok(v),
        (Ty::Quantity(d), Value::Quantity(q)) if q.dim == *d => Ok(v),
        (Ty::Quantity(d), Value::Quantity(q)) if q.value == 0.0 && q.dim.is_dimensionless() => {
            Ok(Value::Quantity(Quantity::new(0.0, *d)))
        }
        (Ty::Quantity(_), Value::Quantity(_)) => Err(misfit(code::DIMENSION, &v)),
        (Ty::Bool, Value::Bool(_))
        | (Ty::Symbol, Value::Symbol(_))
        | (Ty::Str, Value::Str(_))
        | (Ty::Node, Value::Node(_)) => Ok(v),
        (Ty::Str, Value::Symbol(s)) => Err(Misfit {
            notes: vec![format!("write a string in quotes: \"{s}\"")],
            ..misfit(code::TYPE, &v)
        }),
        (Ty::OneOf(xs), Value::Symbol(s)) => {
            if xs.iter().any(|x| **x == **s) {
                return Ok(v);
            }
            let mut notes: Vec<String> = did_you_mean(s, xs.iter().map(String::as_str))
                .into_iter()
                .collect();
            notes.push(format!("its values are {}", xs.join(", ")));
            Err(Misfit {
                code: code::NOT_ONE_OF,
                got: s.to_string(),
                notes,
            })
        }
        (Ty::List(t), Value::List(items)) => {
            let mut out = Vec::with_capacity(items.len());
            for i in items.iter() {
                out.push(fits(i.clone(), t)?);
            }
            Ok(Value::list(out))
        }
        (Ty::Range(t), Value::Range(r)) => {
            Ok(Value::range(fits(r.0.clone(), t)?, fits(r.1.clone(), t)?))
        }
        _ => Err(misfit(code::TYPE, &v)),
    }
}

impl Session {
    /// Runs the command `cmd`; `input` is the whole entry.
    pub(crate) fn command(&mut self, cmd: &str, input: &str) -> Reply {
        let body = skip_trivia(input);
        let word = first_word(body);
        let args = body.get(word.len()..).unwrap_or("").trim();
        let no_args = |s: &Session| -> Result<(), String> {
            if args.is_empty() {
                Ok(())
            } else {
                Err(s.error(format!("`{cmd}` takes no arguments (see `help {cmd}`)")))
            }
        };
        match cmd {
            "load" => {
                if args.is_empty() {
                    return Err(self.error(
                        "usage: load PATH (a .grasp problem, or a .rules, .facts or .tax file)",
                    ));
                }
                self.load(Path::new(unquote(args)))
            }
            "set" => self.set(input),
            "facts" => self.facts(args),
            "choose" => {
                no_args(self)?;
                self.choose()
            }
            "plan" => {
                no_args(self)?;
                self.plan()
            }
            "why" => self.why(args),
            "why-not" => self.why_not(args),
            "compare" => self.compare(args),
            "rules" => Ok(self.rules(args)),
            "taxonomy" => self.taxonomy(args),
            "trace" => self.trace_switch(args),
            "reload" => {
                no_args(self)?;
                self.reload()
            }
            "report" => self.report(args),
            "help" => help::help(args).map_err(|m| self.error(m)),
            "quit" | "exit" => {
                no_args(self)?;
                self.quit = true;
                Ok(String::new())
            }
            other => Err(self.error(format!("unknown command `{other}`"))),
        }
    }

    /// Runs inference unless the last run still reflects the facts and rules.
    pub(crate) fn ensure_inference(&mut self) -> Result<&Run, String> {
        if !(self.fresh && self.last.is_some()) {
            if self.stated.is_empty() && self.overrides.is_empty() {
                return Err(self.error(
                    "nothing is stated yet: type an object, a task and a hand (`object NAME { ... }`), or `load FILE.grasp`",
                ));
            }
            let problem = match build_problem(&self.stated, &self.overrides, &self.kb.kb) {
                Ok(p) => p,
                Err(BuildFailure::Diagnostics(d, s)) => return Err(self.render(&d, &s)),
                Err(BuildFailure::Message(m)) => return Err(self.error(m)),
            };
            let opts = RunOptions {
                firing_limit: self.opts.firing_limit,
                ..RunOptions::default()
            };
            let inference = problem
                .infer(&self.kb.kb, &opts)
                .map_err(|e| self.error(e))?;
            self.last = Some(Run {
                problem,
                inference,
                plan: None,
            });
            self.fresh = true;
        }
        match &self.last {
            Some(r) => Ok(r),
            None => Err(self.error("no inference")),
        }
    }

    /// `set ENTITY.SLOT = VALUE`
    fn set(&mut self, input: &str) -> Reply {
        let input = input.trim_end();
        let usage = "usage: set ENTITY.SLOT = VALUE (e.g. `set object.mass = 2 kg`)";
        // Comments and blanks may come before the word.
        let start = input.len() - skip_trivia(input).len();
        let after_word = start + first_word(input).len();
        let rest = &input[after_word..];
        let Some(eq) = rest.find('=') else {
            return Err(self.error(usage));
        };
        let target = rest[..eq].trim();
        let value_at = after_word + eq + 1;
        let value_text = &input[value_at..];
        if value_text.trim().is_empty() {
            return Err(self.error(usage));
        }
        let Some((kind, slot)) = target.split_once('.') else {
            return Err(self.error(usage));
        };
        let ident = |s: &str| {
            !s.is_empty()
                && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && !s.starts_with(|c: char| c.is_ascii_digit())
        };
        if !ident(kind) || !ident(slot) {
            return Err(self.error(usage));
        }
        if !SETTABLE.contains(&kind) {
            let hint = did_you_mean(kind, SETTABLE)
                .map(|h| format!(" ({h})"))
                .unwrap_or_default();
            return Err(self.error(format!(
                "`set` changes facts of {}; not `{kind}`{hint}",
                SETTABLE.join(", ")
            )));
        }
        let name = self.entry_name();
        let mut sources = SourceMap::new();
        let id = sources.add(name.clone(), input.to_string());
        let slot_span = {
            let s = input[after_word..]
                .find(target)
                .map_or(after_word, |p| after_word + p);
            Span::new(s, s + target.len())
        };
        let sy = &self.kb.symbols;
        let ty = match sy.slot(kind, slot) {
            Some(info) => info.ty.clone(),
            None if sy.schema_kinds.contains(kind) => {
                let d = sy.unknown_slot(kind, slot, id, slot_span);
                return Err(self.render(&[d], &sources));
            }
            None => Ty::Any,
        };
        // Blank what precedes the value, so its spans are offsets into the entry.
        let padded = format!("{}{value_text}", " ".repeat(value_at));
        let expr = parse_expr(id, &padded).map_err(|d| self.render(&d, &sources))?;
        let value = constant(&expr, self.kb.kb.taxonomies()).map_err(|e| {
            let d = Diagnostic::at(Severity::Error, code::TYPE, id, e.span, e.message, "here");
            self.render(&[d], &sources)
        })?;
        let value = fits(value, &ty).map_err(|m| {
            let (message, label) = if m.code == code::NOT_ONE_OF {
                (
                    format!("`{}` is not a possible value of `{kind}.{slot}`", m.got),
                    "not one of its values".to_string(),
                )
            } else {
                (
                    format!(
                        "`{kind}.{slot}` is {}, but this is {}",
                        describe(&ty),
                        m.got
                    ),
                    format!("this is {}", m.got),
                )
            };
            let mut d = Diagnostic::at(Severity::Error, m.code, id, expr.span, message, label);
            for n in m.notes {
                d = d.with_note(n);
            }
            self.render(&[d], &sources)
        })?;
        let col = u32::try_from(input[..value_at].chars().count() + 1 + leading(value_text))
            .unwrap_or(u32::MAX);
        let slot_shown = self.kb.kb.slot_display().of(kind, slot);
        let shown = slot_shown.text(&value);
        // The new `set` replaces an earlier one of the slot; a mass replaces a density set
        // before it, and the other way round (the two would contradict each other).
        let before = self.overrides.clone();
        let partner = match (kind, slot) {
            ("object", "mass") => Some("density"),
            ("object", "density") => Some("mass"),
            _ => None,
        };
        let replaced = self
            .overrides
            .iter()
            .position(|o| o.kind == kind && o.slot == slot)
            .map(|i| self.overrides.remove(i));
        let dropped = partner.and_then(|p| {
            self.overrides
                .iter()
                .position(|o| o.kind == "object" && o.slot == p)
                .map(|i| self.overrides.remove(i))
        });
        let value_start = value_at + leading(value_text);
        self.overrides.push(Override {
            kind: kind.to_string(),
            slot: slot.to_string(),
            value,
            origin: Arc::new(Origin {
                name: name.clone(),
                text: input.to_string(),
                base_dir: None,
            }),
            value_span: Span::new(value_start, input.len()),
            location: Location {
                file: name.as_str().into(),
                line: 1,
                col,
            },
        });
        // A mass, density or material goes into the object's model: check that it still loads.
        if kind == "object"
            && matches!(slot, "mass" | "density" | "material")
            && !self.stated.is_empty()
            && let Err(f) = build_problem(&self.stated, &self.overrides, &self.kb.kb)
        {
            self.overrides = before;
            let mut out = match f {
                BuildFailure::Diagnostics(d, s) => self.render(&d, &s),
                BuildFailure::Message(m) => format!("{}\n", self.error(m)),
            };
            out.push_str(&self.error(format!(
                "`{kind}.{slot} = {shown}` is not taken: the object does not load with it"
            )));
            return Err(out);
        }
        self.changed();
        let mut out = format!("{kind}.{slot} = {shown}");
        if let Some(old) = replaced {
            let _ = write!(
                out,
                " (replaces the earlier `set` to {})",
                slot_shown.text(&old.value)
            );
        }
        if let Some(old) = dropped {
            let _ = write!(
                out,
                " (drops the earlier `set` of object.{} = {})",
                old.slot, old.value
            );
        }
        Ok(out)
    }

    /// `facts [FILTER]`
    fn facts(&mut self, filter: &str) -> Reply {
        let run = self.ensure_inference()?;
        let facts: Vec<_> = run
            .inference
            .facts
            .iter()
            .filter(|f| {
                if filter.is_empty() {
                    &*f.entity.kind != "material"
                } else {
                    *f.entity.kind == *filter || f.fact().starts_with(filter)
                }
            })
            .collect();
        if facts.is_empty() {
            let kinds: Vec<&str> = run
                .inference
                .facts
                .iter()
                .map(|f| &*f.entity.kind)
                .collect();
            let hint = did_you_mean(filter, kinds)
                .map(|h| format!(" ({h})"))
                .unwrap_or_default();
            return Ok(format!("no fact matches `{filter}`{hint}"));
        }
        let width = facts.iter().map(|f| f.fact().len()).max().unwrap_or(0);
        let mut out = String::new();
        for f in facts {
            let prov = f
                .provenance
                .as_ref()
                .map(|p| format!("  ({p})"))
                .unwrap_or_default();
            let _ = writeln!(out, "{:<width$} = {}{prov}", f.fact(), f.text());
        }
        Ok(out)
    }

    /// `choose`
    fn choose(&mut self) -> Reply {
        let trace = self.trace;
        let run = self.ensure_inference()?;
        let inf = &run.inference;
        let mut out = String::new();
        if trace {
            let _ = writeln!(out, "trace: {} firings", inf.trace.firings.len());
            for f in &inf.trace.firings {
                out.push_str(&firing_text(f, "  "));
            }
            out.push('\n');
        }
        out.push_str(&inference_text(
            inf,
            &TextOptions {
                top: 5,
                explain: false,
            },
        ));
        Ok(out)
    }

    /// `plan`: the grip planner on the last inference (run again if the facts or rules
    /// changed). A plan that finds no grip is an answer, not a failure.
    fn plan(&mut self) -> Reply {
        let trace = self.trace;
        self.ensure_inference()?;
        let Some(run) = &mut self.last else {
            return Err(self.error("no inference"));
        };
        let result = crate::planner::plan(&run.problem, &run.inference);
        let mut out = String::new();
        if trace {
            let firings = &run.inference.trace.firings;
            let _ = writeln!(out, "trace: {} firings", firings.len());
            for f in firings {
                out.push_str(&firing_text(f, "  "));
            }
            out.push('\n');
        }
        match result {
            Ok(p) => {
                out.push_str(&crate::planner::text::render(
                    &p,
                    &crate::planner::text::TextOptions { explain: false },
                ));
                run.plan = Some(p);
                Ok(out)
            }
            Err(e) => Err(self.error(format!("the grip planner failed: {e}"))),
        }
    }

    fn node_hint(&self, word: &str) -> String {
        let Some(run) = &self.last else {
            return String::new();
        };
        let mut names: Vec<String> = run
            .inference
            .nodes
            .iter()
            .flat_map(|n| [n.node.node.to_string(), n.node.to_string()])
            .collect();
        if word.contains('.') {
            names.extend(run.inference.facts.iter().map(|f| f.fact()));
        }
        closest(word, names.iter().map(String::as_str))
            .map(|c| format!(" (did you mean `{c}`?)"))
            .unwrap_or_default()
    }

    /// `why [NODE|FACT]`
    fn why(&mut self, arg: &str) -> Reply {
        self.ensure_inference()?;
        let Some(run) = &self.last else {
            return Err(self.error("no inference"));
        };
        let inf = &run.inference;
        if arg.is_empty() {
            return Ok(match inf.explanation() {
                Some(w) => w.to_string(),
                None => format!(
                    "nothing was chosen: {}",
                    inf.no_choice.as_deref().unwrap_or("no reason recorded")
                ),
            });
        }
        if inf.node(arg).is_some() {
            return inf
                .why(arg)
                .map(|w| w.to_string())
                .map_err(|e| self.error(e));
        }
        if let Some(text) = why_fact(inf, &self.kb.symbols, arg) {
            return Ok(text);
        }
        Err(self.error(format!(
            "`{arg}` is neither a node of {} nor a fact{}",
            inf.taxonomy,
            self.node_hint(arg)
        )))
    }

    /// `why-not NODE`
    fn why_not(&mut self, arg: &str) -> Reply {
        if arg.is_empty() || arg.split_whitespace().count() != 1 {
            return Err(self.error("usage: why-not NODE (e.g. `why-not cutkosky.tripod`)"));
        }
        self.ensure_inference()?;
        let Some(run) = &self.last else {
            return Err(self.error("no inference"));
        };
        run.inference
            .why_not(arg)
            .map(|w| w.to_string())
            .map_err(|e| self.error(format!("{e}{}", self.node_hint(arg))))
    }

    /// `compare A B`
    fn compare(&mut self, args: &str) -> Reply {
        let parts: Vec<&str> = args.split_whitespace().collect();
        let [a, b] = parts.as_slice() else {
            return Err(self.error("usage: compare NODE NODE (e.g. `compare medium_wrap tripod`)"));
        };
        self.ensure_inference()?;
        let Some(run) = &self.last else {
            return Err(self.error("no inference"));
        };
        for n in [a, b] {
            if run.inference.node(n).is_none() {
                return Err(self.error(format!(
                    "taxonomy `{}` has no node `{n}`{}",
                    run.inference.taxonomy,
                    self.node_hint(n)
                )));
            }
        }
        run.inference
            .compare(a, b)
            .map(|c| c.to_string())
            .map_err(|e| self.error(e))
    }

    /// `rules [FILTER]`: name, location, salience and rationale; whether each fired, when the
    /// last inference is up to date.
    fn rules(&self, filter: &str) -> String {
        let needle = filter.to_lowercase();
        let all = self.kb.kb.program().rules();
        let fresh = self.last.as_ref().filter(|_| self.fresh);
        let mut out = String::new();
        let mut shown = 0;
        for r in all {
            let hay = format!(
                "{} {} {}",
                r.name,
                r.location.file,
                r.rationale.as_deref().unwrap_or("")
            )
            .to_lowercase();
            if !needle.is_empty() && !hay.contains(&needle) {
                continue;
            }
            shown += 1;
            let _ = write!(
                out,
                "{} ({}:{}, salience {}",
                r.name, r.location.file, r.location.line, r.salience
            );
            if let Some(run) = fresh
                && let Some(rep) = run.inference.trace.rule(&r.name)
            {
                if rep.fired.is_empty() {
                    out.push_str(", did not fire");
                } else {
                    let n: Vec<String> = rep.fired.iter().map(|n| format!("#{n}")).collect();
                    let _ = write!(out, ", fired {}", n.join(" "));
                }
            }
            out.push_str(")\n");
            if let Some(why) = &r.rationale {
                let _ = writeln!(out, "  \"{why}\"");
            }
        }
        if needle.is_empty() {
            let _ = writeln!(out, "{shown} rules");
        } else if shown == 0 {
            let _ = writeln!(out, "no rule matches `{filter}` ({} rules)", all.len());
        } else {
            let _ = writeln!(out, "{shown} of {} rules match `{filter}`", all.len());
        }
        out
    }

    /// `taxonomy [NODE]`: the tree, or the subtree under NODE, with the path to the grasp the
    /// last inference chose marked.
    fn taxonomy(&self, arg: &str) -> Reply {
        let taxes = self.kb.kb.taxonomies();
        let (tax, root) = if arg.is_empty() {
            match taxes.primary() {
                Some(t) => (t, None),
                None => return Err(self.error("the knowledge base has no taxonomy")),
            }
        } else if let Some(t) = taxes.get(arg) {
            (t, None)
        } else if let Some((t, n)) = taxes.resolve(arg) {
            (t, Some(n))
        } else if let Some(t) = taxes.primary()
            && let Some(n) = t.lookup(arg)
        {
            (t, Some(n))
        } else {
            let names: Vec<String> = taxes
                .iter()
                .flat_map(|t| {
                    t.nodes()
                        .into_iter()
                        .map(|n| t.name_of(n).to_string())
                        .collect::<Vec<_>>()
                })
                .collect();
            let hint = closest(arg, names.iter().map(String::as_str))
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(self.error(format!("no taxonomy or node `{arg}`{hint}")));
        };
        let chosen = self
            .last
            .as_ref()
            .filter(|_| self.fresh)
            .and_then(|r| r.inference.chosen.as_ref())
            .filter(|c| *c.node.taxonomy == *tax.name());
        let highlight = chosen.and_then(|c| tax.by_name(&c.node.node));
        let text = tax.render(Format::Text, &RenderOptions { root, highlight });
        let mut out = String::new();
        for line in text.lines() {
            let marked = line.starts_with("> ") || line.starts_with("* ");
            if marked && self.opts.color {
                let _ = writeln!(out, "\x1b[1;32m{line}\x1b[0m");
            } else {
                let _ = writeln!(out, "{line}");
            }
        }
        let shown = highlight.is_some_and(|h| root.is_none_or(|r| tax.is_ancestor_or_self(r, h)));
        if let (Some(c), true) = (chosen, shown) {
            let _ = writeln!(out, "(> the chosen grasp, {}; * its path)", c.node);
        }
        Ok(out)
    }

    /// `trace on|off`
    fn trace_switch(&mut self, arg: &str) -> Reply {
        match arg {
            "on" => {
                self.trace = true;
                Ok("trace on: `choose` and `plan` print every rule firing".into())
            }
            "off" => {
                self.trace = false;
                Ok("trace off".into())
            }
            "" => Ok(format!(
                "trace is {}",
                if self.trace { "on" } else { "off" }
            )),
            other => Err(self.error(format!("usage: trace on|off (not `{other}`)"))),
        }
    }

    /// `report PATH`
    fn report(&mut self, arg: &str) -> Reply {
        if arg.is_empty() {
            return Err(self.error("usage: report PATH (.md or .html)"));
        }
        let path = Path::new(unquote(arg)).to_path_buf();
        self.ensure_inference()?;
        let Some(run) = &self.last else {
            return Err(self.error("no inference"));
        };
        super::report::write_session_report(&run.problem, &run.inference, run.plan.as_ref(), &path)
            .map_err(|m| self.error(m))
    }
}

/// Spaces and tabs at the start of `s`, in characters.
fn leading(s: &str) -> usize {
    s.chars().take_while(|c| *c == ' ' || *c == '\t').count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Dim;

    #[test]
    fn values_fit_slot_types() {
        let kg = Value::Quantity(Quantity::kilograms(2.0));
        assert!(fits(kg.clone(), &Ty::Quantity(Dim::MASS)).is_ok());
        let err = fits(kg, &Ty::Quantity(Dim::LENGTH)).err();
        assert_eq!(
            err.map(|e| (e.code, e.got)),
            Some((code::DIMENSION, "a mass".into()))
        );
        let zero = fits(Value::scalar(0.0), &Ty::Quantity(Dim::LENGTH));
        assert_eq!(zero, Ok(Value::Quantity(Quantity::meters(0.0))));
        let one_of = Ty::OneOf(vec!["low".into(), "high".into()]);
        assert!(fits(Value::symbol("high"), &one_of).is_ok());
        let e = fits(Value::symbol("hihg"), &one_of).err();
        assert_eq!(e.as_ref().map(|e| e.code), Some(code::NOT_ONE_OF));
        assert!(e.is_some_and(|e| e.notes.iter().any(|n| n.contains("did you mean `high`"))));
        assert!(fits(Value::symbol("mug"), &Ty::Str).is_err());
        let lengths = Ty::List(Box::new(Ty::Quantity(Dim::LENGTH)));
        let ok = Value::list(vec![Value::Quantity(Quantity::meters(0.02))]);
        assert!(fits(ok, &lengths).is_ok());
        assert!(fits(Value::list(vec![Value::Bool(true)]), &lengths).is_err());
    }
}
