//! The problem as the user stated it: at most one object, task, hand and scene, each kept as the
//! text of its block and the source it came from (`<repl:3>`, `examples/mug.grasp`), and the
//! `set` overrides, in order.
//!
//! Inference needs a `Problem`, which the problem loader builds from one file. [`build_problem`]
//! writes the stated blocks into one composed text, each block on lines of its own and at the
//! column it had in its source, loads that, and maps every location the loader recorded (the
//! provenance of given facts, the span of an error) back to the block's own source. So
//! `facts` says `given at <repl:3>:1:24` and an error in a loaded file points into that file.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::Arc;

use crate::dsl::ast::{EntityKind, Item, Span};
use crate::dsl::diagnostic::{Diagnostic, Label};
use crate::dsl::parse;
use crate::dsl::source::{FileId, SourceMap};
use crate::engine::{InputEntity, LineIndex, Location, Provenance, Value};
use crate::kb::KnowledgeBase;
use crate::problem::{LoadOptions, Problem, ProblemError, friction_for, problem_diagnostic};
use crate::units::{Dim, Quantity};

/// The name of the composed text inside the loader (never shown: locations are mapped back).
const COMPOSED: &str = "<session>";

/// Where a stated block came from.
#[derive(Debug)]
pub(crate) struct Origin {
    /// `<repl:N>` or the path of a loaded problem file, as given.
    pub name: String,
    pub text: String,
    /// The folder mesh paths are relative to (a loaded file's folder; the working folder for
    /// typed blocks).
    pub base_dir: Option<PathBuf>,
}

/// One stated entity.
#[derive(Clone, Debug)]
pub(crate) struct Stated {
    pub kind: EntityKind,
    pub name: String,
    pub origin: Arc<Origin>,
    /// The block in its origin's text.
    pub span: Span,
    /// `hand NAME` without a body: a library reference.
    pub reference: bool,
}

/// One `set ENTITY.SLOT = VALUE`.
#[derive(Clone, Debug)]
pub(crate) struct Override {
    pub kind: String,
    pub slot: String,
    pub value: Value,
    /// Where the value is written: the `set` entry, the value's span in it, and its location.
    pub origin: Arc<Origin>,
    pub value_span: Span,
    pub location: Location,
}

/// Object slots the loader turns into geometry (the model's mass) or into other facts (the
/// density, the friction): a `set` of one of them is written into the object's block, so that
/// the loader and the grip planner see it, not only the rules.
const INTO_THE_BLOCK: [&str; 3] = ["mass", "density", "material"];

/// The order kinds are composed and listed in.
pub(crate) fn kind_rank(k: EntityKind) -> u8 {
    match k {
        EntityKind::Object => 0,
        EntityKind::Task => 1,
        EntityKind::Hand => 2,
        EntityKind::Scene => 3,
        EntityKind::Material => 4,
    }
}

/// Puts `new` in place of the stated entity of its kind; returns the one it replaces.
pub(crate) fn replace(stated: &mut Vec<Stated>, new: Stated) -> Option<Stated> {
    let old = stated
        .iter()
        .position(|s| s.kind == new.kind)
        .map(|i| stated.remove(i));
    stated.push(new);
    stated.sort_by_key(|s| kind_rank(s.kind));
    old
}

/// One block of the composed text.
struct Segment {
    origin: Arc<Origin>,
    /// Byte offset of the block in the composed text, and in its origin.
    composed_start: usize,
    origin_start: usize,
    len: usize,
    /// 1-based lines of the block's first line in the composed text and in its origin.
    composed_line: u32,
    origin_line: u32,
    lines: u32,
}

struct Composed {
    text: String,
    segments: Vec<Segment>,
}

/// The 1-based line of the end of `text`.
fn line_at_end(text: &str) -> u32 {
    u32::try_from(text.matches('\n').count() + 1).unwrap_or(u32::MAX)
}

/// The block with the properties named in `keys` blanked out (offsets and lines unchanged).
fn without_properties(block: &str, keys: &BTreeSet<&str>) -> String {
    let parsed = parse(FileId(0), block);
    let spans: Vec<Span> = parsed
        .ast
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Entity(e) => e.body.as_ref(),
            _ => None,
        })
        .flatten()
        .filter(|p| keys.contains(p.key.name.as_str()))
        .map(|p| p.span)
        .collect();
    let mut out = String::with_capacity(block.len());
    for (i, c) in block.char_indices() {
        if c != '\n' && spans.iter().any(|s| i >= s.start && i < s.end) {
            for _ in 0..c.len_utf8() {
                out.push(' ');
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn compose(stated: &[Stated], overrides: &[Override]) -> Composed {
    let mut text = String::new();
    let mut segments = Vec::new();
    for s in stated {
        let o = &s.origin;
        let Some(block) = o.text.get(s.span.start..s.span.end) else {
            continue;
        };
        let at = LineIndex::new(&o.name, &o.text).locate(s.span.start);
        // Columns count characters: pad with as many spaces as the block had characters before
        // it on its line.
        for _ in 1..at.col {
            text.push(' ');
        }
        let inserts: Vec<&Override> = overrides
            .iter()
            .filter(|v| v.kind == "object" && INTO_THE_BLOCK.contains(&v.slot.as_str()))
            .collect();
        let rewrite = s.kind == EntityKind::Object && !inserts.is_empty() && block.ends_with('}');
        if !rewrite {
            segments.push(Segment {
                origin: o.clone(),
                composed_start: text.len(),
                origin_start: s.span.start,
                len: block.len(),
                composed_line: line_at_end(&text),
                origin_line: at.line,
                lines: line_at_end(block),
            });
            text.push_str(block);
            text.push('\n');
            continue;
        }
        // The block without what the `set`s replace (and without the mass or density a new
        // density or mass would contradict), then one line for each `set` before its `}`.
        let mut keys: BTreeSet<&str> = inserts.iter().map(|v| v.slot.as_str()).collect();
        if keys.contains("mass") != keys.contains("density") {
            keys.insert("mass");
            keys.insert("density");
        }
        let blanked = without_properties(block, &keys);
        let head = &blanked[..blanked.len() - 1];
        segments.push(Segment {
            origin: o.clone(),
            composed_start: text.len(),
            origin_start: s.span.start,
            len: head.len(),
            composed_line: line_at_end(&text),
            origin_line: at.line,
            lines: line_at_end(head),
        });
        text.push_str(head);
        for v in inserts {
            let Some(value) = v.origin.text.get(v.value_span.start..v.value_span.end) else {
                continue;
            };
            text.push('\n');
            // The value at the column it has in the `set` entry.
            let key = format!("{}: ", v.slot);
            let col = usize::try_from(v.location.col).unwrap_or(1);
            for _ in 0..col.saturating_sub(1 + key.len()) {
                text.push(' ');
            }
            text.push_str(&key);
            segments.push(Segment {
                origin: v.origin.clone(),
                composed_start: text.len(),
                origin_start: v.value_span.start,
                len: value.len(),
                composed_line: line_at_end(&text),
                origin_line: v.location.line,
                lines: 1,
            });
            text.push_str(value);
        }
        text.push_str("\n}\n");
    }
    Composed { text, segments }
}

impl Composed {
    fn map_span(&self, span: Span) -> Option<(&Segment, Span)> {
        self.segments
            .iter()
            .find(|s| span.start >= s.composed_start && span.start <= s.composed_start + s.len)
            .map(|s| {
                let shift =
                    |o: usize| o.saturating_sub(s.composed_start).min(s.len) + s.origin_start;
                (
                    s,
                    Span::new(shift(span.start), shift(span.end.max(span.start))),
                )
            })
    }

    fn map_location(&self, loc: &Location) -> Option<Location> {
        if &*loc.file != COMPOSED {
            return None;
        }
        self.segments
            .iter()
            .find(|s| loc.line >= s.composed_line && loc.line < s.composed_line + s.lines)
            .map(|s| Location {
                file: s.origin.name.as_str().into(),
                line: s.origin_line.saturating_add(loc.line - s.composed_line),
                col: loc.col,
            })
    }
}

/// Why the stated problem did not load.
pub(crate) enum BuildFailure {
    /// A diagnostic in a stated block's source.
    Diagnostics(Vec<Diagnostic>, SourceMap),
    Message(String),
}

/// Loads the stated entities and applies the overrides: the problem inference runs on.
pub(crate) fn build_problem(
    stated: &[Stated],
    overrides: &[Override],
    kb: &KnowledgeBase,
) -> Result<Problem, BuildFailure> {
    let composed = compose(stated, overrides);
    let parsed = parse(FileId(0), &composed.text);
    let base_dir = stated
        .iter()
        .find(|s| s.kind == EntityKind::Object)
        .and_then(|s| s.origin.base_dir.clone());
    let loaded = Problem::from_source(
        COMPOSED,
        &composed.text,
        &parsed.ast,
        base_dir.as_deref(),
        kb,
        &LoadOptions::default(),
    );
    let mut problem = match loaded {
        Ok(p) => p,
        Err(e) => return Err(failure(&composed, &e)),
    };
    for ent in &mut problem.input.entities {
        for f in &mut ent.facts {
            if let Provenance::Given { location: Some(l) } = &mut f.provenance
                && let Some(mapped) = composed.map_location(l)
            {
                *l = mapped;
            }
        }
    }
    apply_overrides(&mut problem, overrides, kb);
    let object = stated.iter().find(|s| s.kind == EntityKind::Object);
    problem.file = object.map_or_else(|| "<repl>".to_string(), |o| o.origin.name.clone());
    problem.name = object.map_or_else(|| "session".to_string(), |o| o.name.clone());
    Ok(problem)
}

fn failure(composed: &Composed, e: &ProblemError) -> BuildFailure {
    let span = match e {
        ProblemError::Invalid { diagnostic, .. } => match diagnostic.primary() {
            Some(l) => l.span,
            None => return BuildFailure::Message(e.to_string()),
        },
        ProblemError::Geometry { span, .. } => *span,
        ProblemError::UnknownHand { .. } => return BuildFailure::Message(e.to_string()),
    };
    let Some((seg, _)) = composed.map_span(span) else {
        return BuildFailure::Message(e.to_string());
    };
    let mut sources = SourceMap::new();
    let id = sources.add(seg.origin.name.clone(), seg.origin.text.clone());
    let mut d = problem_diagnostic(e, id);
    let labels: Vec<Label> = d
        .labels
        .iter()
        .map(|l| {
            let mapped = composed.map_span(l.span).map_or(l.span, |(_, s)| s);
            Label {
                span: mapped,
                ..l.clone()
            }
        })
        .collect();
    d.labels = labels;
    BuildFailure::Diagnostics(vec![d], sources)
}

fn entity_of<'a>(problem: &'a mut Problem, kind: &str) -> &'a mut InputEntity {
    let entities = &mut problem.input.entities;
    let i = match entities.iter().position(|e| e.kind == kind) {
        Some(i) => i,
        None => {
            entities.push(InputEntity {
                kind: kind.to_string(),
                name: kind.to_string(),
                facts: Vec::new(),
            });
            entities.len() - 1
        }
    };
    &mut entities[i]
}

fn computed(detail: &str) -> Provenance {
    Provenance::Computed {
        by: "problem loader".into(),
        detail: Some(detail.into()),
    }
}

/// Sets the overridden facts as given, then brings the facts the loader derives from them up to
/// date: the hand's opening and its ends, and the friction from the table.
fn apply_overrides(problem: &mut Problem, overrides: &[Override], kb: &KnowledgeBase) {
    if overrides.is_empty() {
        return;
    }
    let set = |kind: &str, slot: &str| overrides.iter().any(|o| o.kind == kind && o.slot == slot);
    for o in overrides {
        entity_of(problem, &o.kind).set(
            &o.slot,
            o.value.clone(),
            Provenance::Given {
                location: Some(o.location.clone()),
            },
        );
    }
    if set("hand", "opening") || set("hand", "min_opening") || set("hand", "max_opening") {
        let keep = [set("hand", "min_opening"), set("hand", "max_opening")];
        crate::problem::complete_opening(entity_of(problem, "hand"), set("hand", "opening"), keep);
    }
    // With a model, the loader saw the new mass or density in the block; without one, the other
    // follows here.
    if problem.model.is_none() && set("object", "mass") != set("object", "density") {
        refresh_mass_density(problem, set("object", "mass"));
    }
    let friction_inputs = set("object", "material") || set("hand", "pad_material");
    if friction_inputs && !set("hand", "friction") {
        refresh_friction(problem, kb);
    }
}

/// After `set object.mass` (or `density`), the other one follows from the volume, unless the
/// object's block gave it.
fn refresh_mass_density(problem: &mut Problem, mass_was_set: bool) {
    let object = entity_of(problem, "object");
    let quantity = |slot: &str| object.get(slot).and_then(Value::as_quantity);
    let given = |slot: &str| {
        object
            .facts
            .iter()
            .any(|f| f.slot == slot && matches!(f.provenance, Provenance::Given { .. }))
    };
    let Some(volume) = quantity("volume").filter(|v| v.dim == Dim::VOLUME && v.value > 0.0) else {
        return;
    };
    if mass_was_set {
        if let Some(m) = quantity("mass").filter(|m| m.dim == Dim::MASS)
            && !given("density")
        {
            object.set(
                "density",
                Value::Quantity(Quantity::new(m.value / volume.value, Dim::DENSITY)),
                computed("object.mass / object.volume"),
            );
        }
    } else if let Some(d) = quantity("density").filter(|d| d.dim == Dim::DENSITY)
        && !given("mass")
    {
        object.set(
            "mass",
            Value::Quantity(Quantity::new(d.value * volume.value, Dim::MASS)),
            computed("object.density * object.volume"),
        );
    }
}

/// Looks hand.friction up again for the current materials, unless the hand's block gave it.
fn refresh_friction(problem: &mut Problem, kb: &KnowledgeBase) {
    let text = |p: &Problem, kind: &str, slot: &str| {
        p.fact(kind, slot)
            .and_then(|v| v.as_text().map(str::to_string))
    };
    let material = text(problem, "object", "material");
    let pad = text(problem, "hand", "pad_material");
    let hand = entity_of(problem, "hand");
    let given = hand
        .facts
        .iter()
        .any(|f| f.slot == "friction" && matches!(f.provenance, Provenance::Given { .. }));
    if given {
        return;
    }
    let choice = friction_for(kb, pad.as_deref(), material.as_deref());
    hand.set("friction", Value::scalar(choice.mu), choice.provenance);
    // The loader noted a missing material already when the file was loaded.
    if let Some(n) = choice.note
        && !problem.notes.contains(&n)
    {
        problem.notes.push(n);
    }
}
