//! The column mapping: how a table row becomes a problem (object, task, hand), read from an
//! editable JSON file whose values are grasp-language expressions.
//!
//! ```json
//! {
//!   "format": "prehensile.observation-map/1",
//!   "hand": "human",
//!   "object": [
//!     {"set": {"shape": "box(size: [{c}, {b}, {a}])", "mass": "{mass}", "material": "plastic"}},
//!     {"when": {"type": ["cylinder", "cubic cylinder"]}, "set": {"shape": "cylinder(diameter: {b}, length: {a})"}},
//!     {"when": {"rigidity": "fragile"}, "set": {"fragile": "true"}}
//!   ],
//!   "task": [
//!     {"set": {"action": "hold", "force": "low", "dexterity": "20%", "sensitivity": "20%"}},
//!     {"when": {"task_group": "writing"}, "set": {"action": "write", "dexterity": "80%"}}
//!   ]
//! }
//! ```
//!
//! Entries apply in order, each where its `when` holds (every column named equals the value, or
//! one of the values listed); a later entry's slot replaces an earlier one's, and `null` removes
//! it (a floppy object has no shape to state). In values,
//! `{a}` `{b}` `{c}` are the row's dimensions in cm (`15 cm`) and `{mass}` its mass in g. The
//! row's problem is written in the grasp language and loaded the way a `case` block's is
//! (`Problem::from_source`): no file per row, and the loader's rules (units, primitives, the
//! library hand, the friction table) apply unchanged.

use std::collections::BTreeMap;

use serde::Deserialize;

use dsl::format::{number, quote};
use dsl::parse;
use dsl::source::FileId;
use kb::KnowledgeBase;
use problem::{LoadOptions, Problem};

use super::EvaluationError;
use super::table::Row;

/// The mapping file's format tag.
pub const MAP_FORMAT: &str = "prehensile.observation-map/1";

/// Object keys that are keywords of an object block rather than schema slots.
const OBJECT_KEYWORDS: [&str; 7] = [
    "shape", "mass", "material", "density", "mesh", "scale", "pose",
];

/// A `when` value: one value or a list.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    fn matches(&self, v: &str) -> bool {
        match self {
            OneOrMany::One(x) => x == v,
            OneOrMany::Many(xs) => xs.iter().any(|x| x == v),
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    #[serde(default)]
    when: BTreeMap<String, OneOrMany>,
    /// Slot -> value; `null` removes a slot an earlier entry set.
    #[serde(default)]
    set: BTreeMap<String, Option<String>>,
    /// Free text for the reader of the file.
    #[serde(default, rename = "why")]
    _why: Option<String>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    format: String,
    #[serde(default, rename = "doc")]
    _doc: Option<String>,
    hand: String,
    object: Vec<Entry>,
    task: Vec<Entry>,
}

/// A loaded column mapping.
#[derive(Clone, Debug)]
pub struct Mapping {
    hand: String,
    object: Vec<Entry>,
    task: Vec<Entry>,
}

fn map_error(file: &str, message: impl Into<String>) -> EvaluationError {
    EvaluationError::Mapping {
        file: file.to_string(),
        message: message.into(),
    }
}

impl Mapping {
    /// Reads a mapping and checks its hand and slot names against the knowledge base.
    pub fn parse(file: &str, text: &str, kb: &KnowledgeBase) -> Result<Mapping, EvaluationError> {
        let doc: MapFile =
            serde_json::from_str(text).map_err(|e| map_error(file, e.to_string()))?;
        if doc.format != MAP_FORMAT {
            return Err(map_error(
                file,
                format!(
                    "\"format\" must be \"{MAP_FORMAT}\", got \"{}\"",
                    doc.format
                ),
            ));
        }
        if kb.hand(&doc.hand).is_none() {
            let known: Vec<&str> = kb.hands().keys().map(String::as_str).collect();
            return Err(map_error(
                file,
                format!(
                    "\"hand\": no library hand `{}` (the library has: {})",
                    doc.hand,
                    known.join(", ")
                ),
            ));
        }
        for (kind, entries) in [("object", &doc.object), ("task", &doc.task)] {
            let schema = kb.schema(kind);
            for (i, e) in entries.iter().enumerate() {
                for slot in e.set.keys() {
                    let keyword = kind == "object" && OBJECT_KEYWORDS.contains(&slot.as_str());
                    if !keyword && schema.is_none_or(|s| s.slot(slot).is_none()) {
                        return Err(map_error(
                            file,
                            format!(
                                "{kind} entry {}: `{slot}` is not a slot of {kind} (rules/schema.facts)",
                                i + 1
                            ),
                        ));
                    }
                }
            }
        }
        Ok(Mapping {
            hand: doc.hand,
            object: doc.object,
            task: doc.task,
        })
    }

    /// The hand every row is grasped with.
    pub fn hand(&self) -> &str {
        &self.hand
    }

    /// The row's problem in the grasp language.
    pub fn problem_text(&self, row: &Row) -> String {
        let fill = |v: &str| {
            let cm = |x: f64| format!("{} cm", number(x));
            v.replace("{a}", &cm(row.dims_cm[0]))
                .replace("{b}", &cm(row.dims_cm[1]))
                .replace("{c}", &cm(row.dims_cm[2]))
                .replace("{mass}", &format!("{} g", number(row.mass_g)))
        };
        let mut s = format!("object observed {} {{\n", quote(&row.object));
        for (k, v) in slots(&self.object, row) {
            s.push_str(&format!("  {k}: {}\n", fill(v)));
        }
        let task_name = identifier(row.column("task_group").unwrap_or("task"));
        s.push_str(&format!("}}\n\ntask {task_name} {{\n"));
        for (k, v) in slots(&self.task, row) {
            s.push_str(&format!("  {k}: {}\n", fill(v)));
        }
        s.push_str(&format!("}}\n\nhand {}\n", self.hand));
        s
    }

    /// The row's problem, loaded.
    pub fn problem(&self, row: &Row, kb: &KnowledgeBase) -> Result<Problem, EvaluationError> {
        let text = self.problem_text(row);
        let name = format!("row {}", row.line);
        let row_error = |message: String| EvaluationError::Row {
            row: row.label(),
            message,
            text: text.clone(),
        };
        let parsed = parse(FileId(0), &text);
        if parsed.has_errors() {
            let msgs: Vec<String> = parsed
                .diagnostics
                .iter()
                .filter(|d| d.is_error())
                .map(|d| d.message.clone())
                .collect();
            return Err(row_error(msgs.join("; ")));
        }
        Problem::from_source(&name, &text, &parsed.ast, None, kb, &LoadOptions::default())
            .map_err(|e| row_error(e.to_string()))
    }
}

/// The slots the entries that hold for `row` set, later entries winning.
fn slots<'e>(entries: &'e [Entry], row: &Row) -> BTreeMap<&'e str, &'e str> {
    let mut out = BTreeMap::new();
    for e in entries {
        let holds = e
            .when
            .iter()
            .all(|(col, want)| row.column(col).is_some_and(|v| want.matches(v)));
        if holds {
            for (k, v) in &e.set {
                match v {
                    Some(v) => out.insert(k.as_str(), v.as_str()),
                    None => out.remove(k.as_str()),
                };
            }
        }
    }
    out
}

/// A task group (`picking up`) as a grasp-language name (`picking_up`).
fn identifier(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert_str(0, "t_");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn task_groups_become_names() {
        assert_eq!(identifier("picking up"), "picking_up");
        assert_eq!(identifier("3d"), "t_3d");
    }
}
