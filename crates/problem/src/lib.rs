//! A problem resolved: the object, task, hand and scene of a `.grasp` file or a `case`, with the
//! object's model and the initial facts the rules see (the slot contract declared in rules/schema.facts).
//!
//! - Object: a primitive (`shape cylinder(diameter: 32 mm, length: 250 mm)`), a mesh
//!   (`mesh "mug.obj" scale 1 mm`, relative to the problem file) or facts given directly
//!   (`shape_class: cylinder  length: 250 mm ...`). Primitives and meshes become a
//!   `geometry::ObjectModel`, whose facts (shape class, sorted extents, diameter, volume, mass,
//!   ...) are the object's; facts written in the block override them.
//! - Mass: `mass`, or `density`, or both (they must agree), or the density of the object's
//!   `material` from the library, or water's density with a warning.
//! - Hand: a library reference (`hand human`), an inline block, or `--hand NAME`, which
//!   overrides both. `opening` and `min_opening`/`max_opening` complete each other.
//!   `hand.friction` comes from the friction table (pad material against object material),
//!   0.5 with a note when the pair is missing.
//! - Scene: `support: plane(z: ...)` sets `scene.support_height`; each
//!   `obstacle NAME: box(size: [..], at: [..])` becomes an `obstacle` entity.
//! - Planner: `planner.safety_factor` defaults to 2.
//! - The library's materials are `material` entities.

#![warn(missing_docs)]

mod case;
mod context;
mod error;
mod file;
mod object;
mod resting;

use std::any::Any;
use std::path::{Path, PathBuf};

use context::Ctx;
use dsl::ast::{CaseDecl, EntityDecl, EntityKind, ExprKind, Item, SourceFile, Span};
use dsl::suggest::closest;
use engine::{
    EngineError, Inference, Input, InputEntity, LineIndex, Location, Provenance, RunOptions,
    Session, Value, constant,
};
use geometry::ObjectModel;
use kb::{FrictionTable, KnowledgeBase, LibraryEntity};
use units::{Dim, Quantity};

pub use case::{
    CaseEnv, CaseFile, CaseFileError, CaseFileReport, CaseOutcome, Check, run_case, run_case_file,
};
pub use error::{PROBLEM_FILE, ProblemError};
pub use file::{LoadFailure, Loaded, load_file, problem_diagnostic};
pub use object::AS_GIVEN;
pub use resting::{StablePose, stable_poses};

/// Friction assumed when the table has no entry for the pair (rules/schema.facts).
pub const DEFAULT_FRICTION: f64 = 0.5;
/// The planner's safety factor unless a rule sets another (rules/schema.facts).
pub const DEFAULT_SAFETY_FACTOR: f64 = 2.0;
/// The hand used when a problem names none.
pub const DEFAULT_HAND: &str = "human";

/// How to load a problem.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// A library hand that replaces the problem's hand (`--hand NAME`).
    pub hand: Option<String>,
}

/// One obstacle of the scene (metres, in the problem's frame).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ObstacleSpec {
    /// The name the scene gives it.
    pub name: String,
    /// Side lengths along x, y, z (m).
    pub size: [f64; 3],
    /// The box's centre (m).
    pub position: [f64; 3],
}

/// A problem ready for inference (and for the grip planner).
#[derive(Debug)]
pub struct Problem {
    /// The problem file (or the case's file) as given.
    pub file: String,
    /// The case's or the object's name.
    pub name: String,
    /// Initial facts.
    pub input: Input,
    /// The object's model, when it is a primitive or a mesh.
    pub model: Option<ObjectModel>,
    /// The scene's obstacles, in the order written.
    pub obstacles: Vec<ObstacleSpec>,
    /// Height of the support plane (m).
    pub support_height: f64,
    /// What the loader assumed or computed, for the report.
    pub notes: Vec<String>,
    /// The knowledge base's friction table, for the friction builtin.
    pub friction: FrictionTable,
}

fn library_provenance(e: &LibraryEntity, loc: &Location) -> Provenance {
    Provenance::Library {
        what: format!("{} {}", e.kind, e.name),
        location: Some(loc.clone()),
    }
}

impl Problem {
    /// Loads a problem from a parsed `.grasp` file.
    pub fn from_source(
        file: &str,
        text: &str,
        ast: &SourceFile,
        base_dir: Option<&Path>,
        kb: &KnowledgeBase,
        opts: &LoadOptions,
    ) -> Result<Problem, ProblemError> {
        let lines = LineIndex::new(file, text);
        let ctx = Ctx::new(file, &lines, base_dir, kb);
        let mut entities = Vec::new();
        for item in &ast.items {
            match item {
                Item::Entity(e) => entities.push(e.clone()),
                Item::Error(_) => {}
                other => {
                    return Err(ctx.invalid(
                        other.span(),
                        "a problem file holds object, task, hand and scene blocks only",
                    ));
                }
            }
        }
        let stem = Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(file)
            .to_string();
        Problem::from_entities(&ctx, &stem, &entities, opts)
    }

    /// Loads the problem of one `case` block.
    pub fn from_case(
        file: &str,
        text: &str,
        case: &CaseDecl,
        base_dir: Option<&Path>,
        kb: &KnowledgeBase,
        opts: &LoadOptions,
    ) -> Result<Problem, ProblemError> {
        let lines = LineIndex::new(file, text);
        let ctx = Ctx::new(file, &lines, base_dir, kb);
        Problem::from_entities(&ctx, &case.name.value, &case.entities, opts)
    }

    fn from_entities(
        ctx: &Ctx<'_>,
        name: &str,
        entities: &[EntityDecl],
        opts: &LoadOptions,
    ) -> Result<Problem, ProblemError> {
        let mut input = Input::default();
        let mut notes = Vec::new();
        let mut model = None;
        let mut obstacles = Vec::new();
        let mut support_height = 0.0;
        let mut seen: Vec<(EntityKind, Span)> = Vec::new();
        for e in entities {
            if let Some((_, first)) = seen.iter().find(|(k, _)| *k == e.kind) {
                return Err(ctx.invalid(
                    e.name.span,
                    format!(
                        "a problem has one {}; the first is at {}",
                        e.kind.keyword(),
                        ctx.lines.locate(first.start)
                    ),
                ));
            }
            seen.push((e.kind, e.span));
        }
        let find = |k: EntityKind| entities.iter().find(|e| e.kind == k);

        if let Some(o) = find(EntityKind::Object) {
            let (ent, m, mut n) = object::load(ctx, o)?;
            input.entities.push(ent);
            model = m;
            notes.append(&mut n);
        }
        if let Some(t) = find(EntityKind::Task) {
            let mut ent = entity(ctx, t)?;
            if ent.get("action").is_none() {
                ent.set(
                    "action",
                    Value::symbol(&t.name.name),
                    Provenance::Default {
                        reason: "the task's name".into(),
                    },
                );
            }
            input.entities.push(ent);
        }
        let hand = hand(ctx, find(EntityKind::Hand), opts, &mut notes)?;
        input.entities.push(hand);
        if let Some(s) = find(EntityKind::Scene) {
            let (ent, obs, h) = scene(ctx, s)?;
            input.entities.push(ent);
            support_height = h;
            for (spec, ent) in obs {
                obstacles.push(spec);
                input.entities.push(ent);
            }
        }
        if let Some(m) = find(EntityKind::Material) {
            return Err(ctx.invalid(
                m.span,
                "materials belong in the library (a .facts file), not in a problem",
            ));
        }

        friction(ctx.kb, &mut input, &mut notes);

        let planner = input.entity("planner", "planner");
        planner.set(
            "safety_factor",
            Value::scalar(DEFAULT_SAFETY_FACTOR),
            Provenance::Default {
                reason: "the planner's default safety factor".into(),
            },
        );
        for m in ctx.kb.materials().values() {
            let ent = input.entity("material", &m.name);
            ent.set(
                "name",
                Value::string(&m.name),
                library_provenance(m, &m.location),
            );
            for f in &m.facts {
                ent.set(&f.slot, f.value.clone(), library_provenance(m, &f.location));
            }
        }
        Ok(Problem {
            file: ctx.file.to_string(),
            name: name.to_string(),
            input,
            model,
            obstacles,
            support_height,
            notes,
            friction: ctx.kb.friction().clone(),
        })
    }

    /// A session over the knowledge base's rules with this problem's facts; the loader's notes
    /// are its first notes.
    pub fn session<'k>(&self, kb: &'k KnowledgeBase) -> Session<'k> {
        let mut s = Session::new(kb.program(), &self.input);
        s.set_display(kb.slot_display().clone());
        for n in &self.notes {
            s.note(n.clone());
        }
        s
    }

    /// Runs inference on this problem. Solver builtins see the problem (and its object model)
    /// through the call context.
    pub fn infer(&self, kb: &KnowledgeBase, opts: &RunOptions) -> Result<Inference, EngineError> {
        self.session(kb).finish(self as &dyn Any, opts)
    }

    /// The initial value of `kind.slot` (e.g. `("hand", "friction")`).
    pub fn fact(&self, kind: &str, slot: &str) -> Option<&Value> {
        self.input
            .entities
            .iter()
            .find(|e| e.kind == kind)
            .and_then(|e| e.get(slot))
    }
}

/// The facts of a block, each property as written.
fn entity(ctx: &Ctx<'_>, e: &EntityDecl) -> Result<InputEntity, ProblemError> {
    let mut ent = InputEntity {
        kind: e.kind.keyword().to_string(),
        name: e.name.name.clone(),
        facts: Vec::new(),
    };
    ent.set("name", Value::string(&e.name.name), ctx.given(e.name.span));
    for p in e.body.iter().flatten() {
        let v = ctx.value(p)?;
        ent.set(&p.key.name, v, ctx.given(p.span));
    }
    Ok(ent)
}

fn library_hand(
    ctx: &Ctx<'_>,
    name: &str,
    span: Option<Span>,
) -> Result<InputEntity, ProblemError> {
    let Some(h) = ctx.kb.hand(name) else {
        let names: Vec<&str> = ctx.kb.hands().keys().map(String::as_str).collect();
        let hint = closest(name, names.iter().copied())
            .map(|s| format!(" (did you mean `{s}`?)"))
            .unwrap_or_default();
        return Err(match span {
            Some(span) => ctx.invalid(
                span,
                format!(
                    "unknown hand `{name}`{hint}; the library has: {}",
                    names.join(", ")
                ),
            ),
            None => ProblemError::UnknownHand {
                name: name.to_string(),
                hint,
                known: names.join(", "),
            },
        });
    };
    let mut ent = InputEntity {
        kind: "hand".into(),
        name: h.name.clone(),
        facts: Vec::new(),
    };
    ent.set(
        "name",
        Value::string(&h.name),
        library_provenance(h, &h.location),
    );
    for f in &h.facts {
        ent.set(&f.slot, f.value.clone(), library_provenance(h, &f.location));
    }
    Ok(ent)
}

fn hand(
    ctx: &Ctx<'_>,
    decl: Option<&EntityDecl>,
    opts: &LoadOptions,
    notes: &mut Vec<String>,
) -> Result<InputEntity, ProblemError> {
    let mut ent = match (&opts.hand, decl) {
        (Some(name), d) => {
            if let Some(d) = d {
                notes.push(format!(
                    "--hand {name} replaces the problem's hand {}",
                    d.name.name
                ));
            }
            library_hand(ctx, name, None)?
        }
        (None, Some(d)) if d.body.is_none() => library_hand(ctx, &d.name.name, Some(d.name.span))?,
        (None, Some(d)) => entity(ctx, d)?,
        (None, None) => {
            notes.push(format!(
                "no hand given: the {DEFAULT_HAND} hand of the library"
            ));
            library_hand(ctx, DEFAULT_HAND, None)?
        }
    };
    let keep = [
        ent.get("min_opening").is_some(),
        ent.get("max_opening").is_some(),
    ];
    complete_opening(&mut ent, true, keep);
    Ok(ent)
}

/// Sets hand.friction from the table unless the hand states it.
fn friction(kb: &KnowledgeBase, input: &mut Input, notes: &mut Vec<String>) {
    let material = input
        .entities
        .iter()
        .find(|e| e.kind == "object")
        .and_then(|e| e.get("material"))
        .and_then(|v| v.as_text().map(str::to_string));
    let Some(hand) = input.entities.iter_mut().find(|e| e.kind == "hand") else {
        return;
    };
    if hand.get("friction").is_some() {
        return;
    }
    let pad = hand
        .get("pad_material")
        .and_then(|v| v.as_text().map(str::to_string));
    let choice = friction_for(kb, pad.as_deref(), material.as_deref());
    notes.extend(choice.note);
    hand.set("friction", Value::scalar(choice.mu), choice.provenance);
}

/// The friction between a hand's pads and an object, and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionChoice {
    /// The coefficient of static friction.
    pub mu: f64,
    /// The table entry it came from, or why the default was taken.
    pub provenance: Provenance,
    /// What a report should say when the default was taken.
    pub note: Option<String>,
}

/// hand.friction for `pad` material on `material`: the friction table's entry, or
/// [`DEFAULT_FRICTION`] with the reason when the pair is not in the table or a material is not
/// known.
pub fn friction_for(
    kb: &KnowledgeBase,
    pad: Option<&str>,
    material: Option<&str>,
) -> FrictionChoice {
    let assumed = |reason: String, note: String| FrictionChoice {
        mu: DEFAULT_FRICTION,
        provenance: Provenance::Default { reason },
        note: Some(note),
    };
    match (pad, material) {
        (Some(p), Some(m)) => match kb.friction().lookup(p, m) {
            Some(e) => FrictionChoice {
                mu: e.mu,
                provenance: Provenance::Computed {
                    by: format!("friction table {}", e.table),
                    detail: Some(format!("{p} on {m} ({})", e.location)),
                },
                note: None,
            },
            None => assumed(
                format!("no friction pair {p}, {m} in the table"),
                format!(
                    "the friction table has no pair {p}, {m}: hand.friction = {DEFAULT_FRICTION} assumed"
                ),
            ),
        },
        _ => {
            let missing = if pad.is_none() {
                "the hand has no pad_material"
            } else {
                "the object has no material"
            };
            assumed(
                missing.to_string(),
                format!("{missing}: hand.friction = {DEFAULT_FRICTION} assumed"),
            )
        }
    }
}

/// `hand.opening` and `hand.min_opening` / `max_opening` complete each other: with
/// `from_opening` and an opening range, its ends become the min and max (those in `keep` stay as
/// they are); otherwise a min and a max make the opening.
pub fn complete_opening(hand: &mut InputEntity, from_opening: bool, keep: [bool; 2]) {
    let computed = |detail: &str| Provenance::Computed {
        by: "problem loader".into(),
        detail: Some(detail.into()),
    };
    match hand.get("opening").cloned() {
        Some(Value::Range(r)) if from_opening => {
            if !keep[0] {
                hand.set(
                    "min_opening",
                    r.0.clone(),
                    computed("the low end of hand.opening"),
                );
            }
            if !keep[1] {
                hand.set(
                    "max_opening",
                    r.1.clone(),
                    computed("the high end of hand.opening"),
                );
            }
        }
        _ => {
            if let (Some(lo), Some(hi)) = (
                hand.get("min_opening").cloned(),
                hand.get("max_opening").cloned(),
            ) {
                hand.set(
                    "opening",
                    Value::range(lo, hi),
                    computed("hand.min_opening .. hand.max_opening"),
                );
            }
        }
    }
}

/// The scene's entity, its obstacles (each with its entity) and the support height.
type SceneParts = (InputEntity, Vec<(ObstacleSpec, InputEntity)>, f64);

/// The scene: support height, obstacles, other facts.
fn scene(ctx: &Ctx<'_>, e: &EntityDecl) -> Result<SceneParts, ProblemError> {
    let mut ent = InputEntity {
        kind: "scene".into(),
        name: e.name.name.clone(),
        facts: Vec::new(),
    };
    ent.set("name", Value::string(&e.name.name), ctx.given(e.name.span));
    let mut support = 0.0;
    let mut obstacles = Vec::new();
    for p in e.body.iter().flatten() {
        match (p.key.name.as_str(), &p.value.kind) {
            ("support", ExprKind::Call { func, args }) if func.name == "plane" => {
                let mut z = 0.0;
                for a in args {
                    let name = a.name.as_ref().map(|n| n.name.as_str()).unwrap_or("z");
                    if name != "z" {
                        return Err(
                            ctx.invalid(a.span, "a support plane is written plane(z: HEIGHT)")
                        );
                    }
                    match constant(&a.value, ctx.kb.taxonomies()) {
                        Ok(Value::Quantity(q)) if q.dim == Dim::LENGTH => z = q.value,
                        _ => return Err(ctx.invalid(a.value.span, "plane(z: ...) needs a length")),
                    }
                }
                support = z;
                ent.set(
                    "support_height",
                    Value::Quantity(Quantity::meters(z)),
                    ctx.given(p.span),
                );
            }
            ("obstacle", ExprKind::Call { func, args }) => {
                let Some(label) = &p.label else {
                    return Err(ctx.invalid(
                        p.key.span,
                        "an obstacle needs a name: obstacle NAME: box(size: [..], at: [..])",
                    ));
                };
                if func.name != "box" {
                    return Err(ctx.invalid(
                        func.span,
                        "obstacles are boxes: box(size: [x, y, z], at: [x, y, z])",
                    ));
                }
                let mut size = None;
                let mut at = [0.0; 3];
                for a in args {
                    let v = constant(&a.value, ctx.kb.taxonomies())
                        .map_err(|e| ctx.invalid(e.span, e.message))?;
                    match a.name.as_ref().map(|n| n.name.as_str()) {
                        Some("size") | None => {
                            size = Some(context::sizes3(ctx, &v, a.value.span, "size")?)
                        }
                        Some("at") => at = context::lengths3(ctx, &v, a.value.span, "at")?,
                        Some(other) => {
                            return Err(ctx.invalid(
                                a.span,
                                format!("box(...) takes size and at, not `{other}`"),
                            ));
                        }
                    }
                }
                let Some(size) = size else {
                    return Err(ctx.invalid(p.value.span, "an obstacle box needs size: [x, y, z]"));
                };
                let spec = ObstacleSpec {
                    name: label.name.clone(),
                    size,
                    position: at,
                };
                let prov = ctx.given(p.span);
                let mut oe = InputEntity {
                    kind: "obstacle".into(),
                    name: label.name.clone(),
                    facts: Vec::new(),
                };
                let len = |v: f64| Value::Quantity(Quantity::meters(v));
                oe.set("name", Value::string(&label.name), prov.clone());
                oe.set(
                    "size",
                    Value::list(size.iter().map(|v| len(*v)).collect()),
                    prov.clone(),
                );
                oe.set(
                    "position",
                    Value::list(at.iter().map(|v| len(*v)).collect()),
                    prov.clone(),
                );
                obstacles.push((spec, oe));
            }
            _ => {
                let v = ctx.value(p)?;
                ent.set(&p.key.name, v, ctx.given(p.span));
            }
        }
    }
    for (spec, oe) in &mut obstacles {
        let top = spec.position[2] + spec.size[2] / 2.0 - support;
        oe.set(
            "height",
            Value::Quantity(Quantity::meters(top)),
            Provenance::Computed {
                by: "problem loader".into(),
                detail: Some("top of the box above the support".into()),
            },
        );
    }
    ent.set(
        "obstacles",
        Value::scalar(obstacles.len() as f64),
        Provenance::Computed {
            by: "problem loader".into(),
            detail: Some("obstacles in the scene".into()),
        },
    );
    Ok((ent, obstacles, support))
}

/// The folder a problem file's relative mesh paths start from.
pub fn base_dir_of(path: &Path) -> Option<PathBuf> {
    path.parent().map(Path::to_path_buf)
}
