//! A rule's firing as a report row: what it matched, the builtins it called, and what it did
//! (each effect in the engine's own words, as `why` prints it).

use engine::render::effect_text;
use engine::{CallRecord, Firing};

use crate::model::{CallRow, FactRow, FiringRow};

use super::words::location;

pub(super) fn call_row(c: &CallRecord) -> CallRow {
    let args: Vec<String> = c.args.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    CallRow {
        call: format!("{}({})", c.builtin, args.join(", ")),
        result: match (&c.result, &c.error) {
            (Some(v), _) => v.to_string(),
            (None, Some(e)) => format!("no result: {e}"),
            (None, None) => "no result".to_string(),
        },
    }
}

pub(super) fn firing_row(f: &Firing) -> FiringRow {
    FiringRow {
        n: f.n,
        rule: f.rule.to_string(),
        rationale: f.rationale.as_deref().map(str::to_string),
        location: location(&f.location),
        matched: f
            .matched
            .iter()
            .map(|m| FactRow {
                fact: m.fact(),
                value: m.text(),
                source: m
                    .provenance
                    .as_ref()
                    .map_or_else(|| "not known".to_string(), |p| p.to_string()),
            })
            .collect(),
        calls: f.calls.iter().map(call_row).collect(),
        effects: f.effects.iter().map(effect_text).collect(),
    }
}

/// A firing the trace does not hold (it always should): the rule's name only.
pub(super) fn missing_firing(n: u32, rule: &str, loc: &engine::Location) -> FiringRow {
    FiringRow {
        n,
        rule: rule.to_string(),
        rationale: None,
        location: location(loc),
        matched: Vec::new(),
        calls: Vec::new(),
        effects: Vec::new(),
    }
}
