//! `why FACT`: where a fact came from. A given, library, computed or default fact says so; a
//! derived one shows the firing that derived it and, transitively, the firings that derived the
//! facts that firing matched. A fact nobody knows names the rules that derive its slot and the
//! condition each one failed on.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::dsl::check::Symbols;
use crate::engine::Inference;
use crate::engine::Provenance;
use crate::engine::render::firing_text;

/// The firings that derived the facts matched by `start`'s firing, transitively, in order.
fn supporting(inf: &Inference, start: u32) -> Vec<u32> {
    let mut seen = BTreeSet::from([start]);
    let mut stack = vec![start];
    let mut out = BTreeSet::new();
    while let Some(n) = stack.pop() {
        let Some(f) = inf.trace.firing(n) else {
            continue;
        };
        for m in &f.matched {
            if let Some(Provenance::Derived { firing, .. }) = &m.provenance
                && seen.insert(*firing)
            {
                out.insert(*firing);
                stack.push(*firing);
            }
        }
    }
    out.into_iter().collect()
}

/// The explanation of the fact `name` (`object.shape_class`, `obstacle(wall).height`), or
/// `None` when it is neither a fact nor a slot of the schema.
pub(crate) fn why_fact(inf: &Inference, symbols: &Symbols, name: &str) -> Option<String> {
    let mut out = String::new();
    if let Some(f) = inf.facts.iter().find(|f| f.fact() == name) {
        let _ = writeln!(out, "{} = {}", f.fact(), f.text());
        match &f.provenance {
            Some(Provenance::Derived { firing, .. }) => {
                let _ = writeln!(out, "derived in firing #{firing}:");
                if let Some(fr) = inf.trace.firing(*firing) {
                    out.push_str(&firing_text(fr, "  "));
                }
                let support = supporting(inf, *firing);
                if !support.is_empty() {
                    let _ = writeln!(out, "supporting firings (derived facts it matched):");
                    for n in support {
                        if let Some(fr) = inf.trace.firing(n) {
                            out.push_str(&firing_text(fr, "  "));
                        }
                    }
                }
            }
            Some(p) => {
                let _ = writeln!(out, "{p}");
            }
            None => {}
        }
        return Some(out);
    }
    let (kind, slot) = name.split_once('.')?;
    let kind_name = kind.split_once('(').map_or(kind, |(k, _)| k);
    let info = symbols.slot(kind_name, slot)?;
    let _ = writeln!(
        out,
        "{name} is not known: no fact gave it and no rule derived it"
    );
    if let Some(doc) = &info.doc {
        let _ = writeln!(out, "  ({kind_name}.{slot}: {doc})");
    }
    for r in &info.derived_by {
        let Some(rep) = inf.trace.rule(r) else {
            continue;
        };
        let _ = writeln!(out, "  rule {r} ({}) derives it:", rep.info.location);
        match (&rep.last_failure, rep.fired.is_empty()) {
            (Some(f), _) => {
                let _ = writeln!(out, "      did not fire: {}", f.text(&inf.display));
            }
            (None, true) => {
                let _ = writeln!(out, "      did not fire");
            }
            (None, false) => {
                let _ = writeln!(
                    out,
                    "      fired, but its `derive` was skipped (see the warnings of `choose`)"
                );
            }
        }
    }
    Some(out)
}
