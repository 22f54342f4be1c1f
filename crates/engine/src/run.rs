//! Forward chaining: the agenda, conflict resolution, refraction, the firing limit, and the
//! actions.
//!
//! - Matching is incremental: rules are indexed by the (entity, slot) pairs their conditions
//!   read; writing a fact re-evaluates only the rules indexed under it (all rules are evaluated
//!   once at the start).
//! - Each rule has at most one activation: its conditions evaluated against the current facts.
//!   The activation's key is the set of facts it read, with their versions.
//! - Conflict order: higher salience first, then declaration order (files in the order loaded,
//!   rules in source order). Deterministic: the same input fires the same rules in the same order.
//! - Refraction: a rule fires at most once per key. If a fact it read changes, the new key lets
//!   it fire again; re-deriving an equal value is no change and wakes nothing.
//! - Actions run in order when the rule fires: `derive`/`set` write facts (a rule firing again
//!   overwrites its earlier value); `suggest` adds evidence, replacing the evidence the same rule
//!   gave the same node in an earlier firing; `rule_out` excludes a subtree; `note` records text.
//!   Conclusions are not retracted when a rule's conditions stop holding (no truth maintenance).
//! - More firings than the limit (default 1000) is an error naming the rules that kept firing.

use std::any::Any;
use std::cmp::Reverse;
use std::collections::{BTreeSet, HashSet};
use std::sync::Arc;

use super::hash::FxSet;

use units::Dim;

use super::cf;
use super::eval::{CallCache, Evaluator, Missing, Read, compare, entity_value};
use super::inference::Note;
use super::ir::{
    ActionKind, CExpr, CompiledExpr, CondKind, NodeTarget, NotePart, Program, ReadKey, Sym,
};
use super::memory::{FactId, Memory};
use super::slot_display::{Shown, SlotDisplay};
use super::trace::{CallRecord, Effect, FactView, Failure, FailureDetail, Firing};
use super::value::{Name, Provenance, Value};

/// The softmax sharpness k of the grasps' probabilities when neither the rules nor the caller
/// set one: a grasp with belief 0.5 more than another is e^2 = 7.4 times as probable (the
/// calibration against human grasp choices may fit another; docs/KNOWLEDGE.md).
pub const DEFAULT_BELIEF_SHARPNESS: f64 = 4.0;

/// Settings of one inference.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Most rule firings before inference stops with [`EngineError::FiringLimit`].
    pub firing_limit: u32,
    /// The taxonomy to choose a grasp from (default: `cutkosky`, else the first declared).
    pub taxonomy: Option<String>,
    /// A grasp is chosen only if its belief exceeds this (default 0: some positive evidence).
    pub min_belief: f64,
    /// The softmax sharpness k of the grasps' probabilities, unless the rules or the problem
    /// set `planner.belief_sharpness` (see `inference.rs`).
    pub belief_sharpness: f64,
}

impl Default for RunOptions {
    fn default() -> RunOptions {
        RunOptions {
            firing_limit: 1000,
            taxonomy: None,
            min_belief: 0.0,
            belief_sharpness: DEFAULT_BELIEF_SHARPNESS,
        }
    }
}

/// Why inference could not finish.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EngineError {
    #[error("firing limit of {limit} reached; the rules that kept firing: {}", list_rules(.rules))]
    /// The rules kept firing past the firing limit (a loop).
    FiringLimit {
        /// The limit that was reached.
        limit: u32,
        /// The rules in the loop with their firing counts (among the last 200 firings), most
        /// first.
        rules: Vec<(String, u32)>,
    },
    #[error("unknown taxonomy `{name}` (known: {})", .known.join(", "))]
    /// The taxonomy asked for does not exist.
    UnknownTaxonomy {
        /// The name asked for.
        name: String,
        /// The taxonomies there are.
        known: Vec<String>,
    },
    #[error("the knowledge base has no taxonomy to choose a grasp from")]
    /// There is no taxonomy to choose from.
    NoTaxonomy,
}

fn list_rules(rules: &[(String, u32)]) -> String {
    rules
        .iter()
        .map(|(r, n)| format!("{r} ({n} times)"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One fact of the initial state.
#[derive(Clone, Debug)]
pub struct InputFact {
    /// The slot.
    pub slot: String,
    /// Its value.
    pub value: Value,
    /// Where the value comes from.
    pub provenance: Provenance,
}

/// One entity of the initial state with its facts.
#[derive(Clone, Debug)]
pub struct InputEntity {
    /// The entity kind (`object`, `obstacle`).
    pub kind: String,
    /// The entity's name.
    pub name: String,
    /// Its facts.
    pub facts: Vec<InputFact>,
}

/// The initial facts of one problem.
#[derive(Clone, Debug, Default)]
pub struct Input {
    /// The entities, each with its facts.
    pub entities: Vec<InputEntity>,
}

impl Input {
    /// Adds an entity (or returns the one already there with this kind and name).
    pub fn entity(&mut self, kind: &str, name: &str) -> &mut InputEntity {
        let pos = self
            .entities
            .iter()
            .position(|e| e.kind == kind && e.name == name);
        let i = match pos {
            Some(i) => i,
            None => {
                self.entities.push(InputEntity {
                    kind: kind.to_string(),
                    name: name.to_string(),
                    facts: Vec::new(),
                });
                self.entities.len() - 1
            }
        };
        &mut self.entities[i]
    }
}

impl InputEntity {
    /// Sets a fact, replacing an earlier one of the same slot.
    pub fn set(&mut self, slot: &str, value: Value, provenance: Provenance) -> &mut InputEntity {
        match self.facts.iter_mut().find(|f| f.slot == slot) {
            Some(f) => {
                f.value = value;
                f.provenance = provenance;
            }
            None => self.facts.push(InputFact {
                slot: slot.to_string(),
                value,
                provenance,
            }),
        }
        self
    }

    /// The value of a slot, if set.
    pub fn get(&self, slot: &str) -> Option<&Value> {
        self.facts.iter().find(|f| f.slot == slot).map(|f| &f.value)
    }
}

#[derive(Clone, Debug)]
struct Activation {
    key: Vec<(FactId, u64)>,
    locals: Vec<Option<Value>>,
    reads: Vec<Read>,
    calls: Vec<CallRecord>,
}

enum Outcome {
    Matched(Activation),
    Failed(Failure),
}

#[derive(Clone, Debug, Default)]
pub(crate) struct RuleStat {
    pub evaluations: u32,
    pub fired: Vec<u32>,
    pub last_failure: Option<Failure>,
}

#[derive(Clone, Debug)]
pub(crate) struct EvidenceRec {
    pub target: NodeTarget,
    pub cf: f64,
    pub rule: u32,
    pub firing: u32,
}

#[derive(Clone, Debug)]
pub(crate) struct ExclusionRec {
    pub target: NodeTarget,
    pub rule: u32,
    pub firing: u32,
}

/// Working memory plus the agenda: one problem's inference, resumable after new facts.
pub struct Session<'p> {
    pub(crate) prog: &'p Program,
    pub(crate) mem: Memory<'p>,
    activations: Vec<Option<Activation>>,
    agenda: BTreeSet<(Reverse<i64>, u32)>,
    dirty: Vec<bool>,
    dirty_list: Vec<u32>,
    fired_keys: Vec<FxSet<Vec<(FactId, u64)>>>,
    pub(crate) stats: Vec<RuleStat>,
    pub(crate) firings: Vec<Firing>,
    pub(crate) evidence: Vec<EvidenceRec>,
    pub(crate) exclusions: Vec<ExclusionRec>,
    pub(crate) notes: Vec<Note>,
    pub(crate) warnings: Vec<String>,
    cache: CallCache,
    pub(crate) evaluations: u32,
    scratch_reads: Vec<Read>,
    scratch_calls: Vec<CallRecord>,
    /// How the schema's slots print; carried into the trace and the result.
    pub(crate) display: Arc<SlotDisplay>,
}

impl<'p> Session<'p> {
    /// A session over `prog` with the initial facts of `input`. Every rule is due for evaluation.
    pub fn new(prog: &'p Program, input: &Input) -> Session<'p> {
        let n = prog.rules.len();
        let mut s = Session {
            prog,
            mem: Memory::new(prog),
            activations: vec![None; n],
            agenda: BTreeSet::new(),
            dirty: vec![true; n],
            dirty_list: (0..u32::try_from(n).unwrap_or(u32::MAX)).collect(),
            fired_keys: vec![FxSet::default(); n],
            stats: vec![RuleStat::default(); n],
            firings: Vec::new(),
            evidence: Vec::new(),
            exclusions: Vec::new(),
            notes: Vec::new(),
            warnings: Vec::new(),
            cache: CallCache::default(),
            evaluations: 0,
            scratch_reads: Vec::new(),
            scratch_calls: Vec::new(),
            display: Arc::default(),
        };
        for e in &input.entities {
            let id = s.mem.entity(&e.kind, &e.name);
            for f in &e.facts {
                s.mem
                    .write(id, &f.slot, f.value.clone(), f.provenance.clone());
            }
        }
        s
    }

    /// Prints the facts of these slots as the schema declares (`percent` slots as `90%`) in the
    /// trace and the result; without it every fact prints plainly. Printing only: inference is
    /// the same either way.
    pub fn set_display(&mut self, display: Arc<SlotDisplay>) {
        self.display = display;
    }

    /// How the facts of `entity`'s `slot` print.
    pub(crate) fn shown(&self, entity: u32, slot: &str) -> Shown {
        self.mem
            .entities
            .get(entity as usize)
            .map_or(Shown::Plain, |e| self.display.of(&e.kind, slot))
    }

    /// Adds a note that does not come from a rule (e.g. from the problem loader).
    pub fn note(&mut self, text: impl Into<String>) {
        self.notes.push(Note {
            text: text.into(),
            rule: None,
            firing: None,
        });
    }

    /// Sets a fact from outside the rules (a REPL edit); the rules that read it are re-evaluated
    /// at the next [`Session::run`].
    pub fn assert(
        &mut self,
        kind: &str,
        name: &str,
        slot: &str,
        value: Value,
        provenance: Provenance,
    ) {
        let id = self.mem.entity(kind, name);
        let w = self.mem.write(id, slot, value, provenance);
        if w.changed {
            self.touched(id, slot);
        }
    }

    pub(crate) fn fire_all(&mut self, ext: &dyn Any, opts: &RunOptions) -> Result<(), EngineError> {
        let prog = self.prog;
        loop {
            self.evaluate_dirty(ext);
            let Some(&top) = self.agenda.iter().next() else {
                break;
            };
            self.agenda.remove(&top);
            let r = top.1;
            let Some(act) = self.activations.get_mut(r as usize).and_then(Option::take) else {
                continue;
            };
            if u32::try_from(self.firings.len()).unwrap_or(u32::MAX) >= opts.firing_limit {
                return Err(self.limit_error(opts.firing_limit));
            }
            self.fire(prog, r, act, ext);
        }
        Ok(())
    }

    /// Evaluates a standalone expression (a case's `expect fact`) against the current facts.
    pub fn eval(&self, e: &CompiledExpr, ext: &dyn Any) -> Result<Value, String> {
        let mut locals = Vec::new();
        let mut reads = Vec::new();
        let mut calls = Vec::new();
        let mut cache = CallCache::default();
        let mut ev = Evaluator {
            mem: &self.mem,
            ext,
            locals: &mut locals,
            reads: &mut reads,
            calls: &mut calls,
            cache: &mut cache,
            record: false,
        };
        ev.eval(&e.expr).map_err(|m| m.message())
    }

    /// The rules in the loop: among the recent firings, those that fired more than once and
    /// changed a fact each time they fired (rules that only read the churning facts are not in
    /// the loop). Falls back to every rule that fired more than once, then to the last rules
    /// fired.
    fn limit_error(&self, limit: u32) -> EngineError {
        let window = self.firings.len().min(200);
        let recent = self
            .firings
            .get(self.firings.len() - window..)
            .unwrap_or(&[]);
        let changes = |f: &Firing| {
            f.effects.iter().any(|e| {
                matches!(
                    e,
                    super::trace::Effect::Derived { changed: true, .. }
                        | super::trace::Effect::Set { changed: true, .. }
                )
            })
        };
        let mut counts: std::collections::BTreeMap<String, (u32, bool)> =
            std::collections::BTreeMap::new();
        for f in recent {
            let e = counts.entry(f.rule.to_string()).or_insert((0, true));
            e.0 += 1;
            e.1 &= changes(f);
        }
        let mut in_loop: Vec<(String, u32)> = counts
            .into_iter()
            .filter(|(_, (n, changed))| *n > 1 && *changed)
            .map(|(r, (n, _))| (r, n))
            .collect();
        if in_loop.is_empty() {
            in_loop = self
                .prog
                .rules
                .iter()
                .zip(self.stats.iter())
                .filter(|(_, s)| s.fired.len() > 1)
                .map(|(r, s)| {
                    (
                        r.name.to_string(),
                        u32::try_from(s.fired.len()).unwrap_or(u32::MAX),
                    )
                })
                .collect();
        }
        if in_loop.is_empty() {
            for f in self.firings.iter().rev() {
                if !in_loop.iter().any(|(n, _)| **n == *f.rule) {
                    in_loop.push((f.rule.to_string(), 1));
                }
                if in_loop.len() == 10 {
                    break;
                }
            }
        }
        in_loop.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        EngineError::FiringLimit {
            limit,
            rules: in_loop,
        }
    }

    fn mark(&mut self, r: u32) {
        if let Some(d) = self.dirty.get_mut(r as usize)
            && !*d
        {
            *d = true;
            self.dirty_list.push(r);
        }
    }

    /// Marks the rules that read `entity.slot` for re-evaluation.
    /// Writes a `derive` or `set` action's value to `entity.slot`, re-queueing the rules that
    /// read it when it changed: the value before, whether it changed, and how the slot prints.
    fn write_slot(
        &mut self,
        entity: u32,
        slot: Sym,
        value: Value,
        prov: &Provenance,
    ) -> (Option<Value>, bool, Shown) {
        let slot_name = self
            .prog
            .slots
            .name(slot)
            .cloned()
            .unwrap_or_else(|| Name::from("?"));
        let w = self.mem.write(entity, &slot_name, value, prov.clone());
        if w.changed {
            self.touched(entity, &slot_name);
        }
        (w.previous, w.changed, self.shown(entity, &slot_name))
    }

    fn touched(&mut self, entity: u32, slot: &str) {
        let prog = self.prog;
        let Some(kind) = self
            .mem
            .entities
            .get(entity as usize)
            .map(|e| e.kind.clone())
        else {
            return;
        };
        let sym = prog.slots.get(slot);
        let is_root = (entity as usize) < prog.roots.len();
        let mut keys: [Option<ReadKey>; 4] = [None, None, None, None];
        if let Some(s) = sym {
            if is_root {
                keys[0] = Some(ReadKey::Slot(entity, s));
            }
            keys[1] = Some(ReadKey::KindSlot(kind.clone(), s));
        }
        if is_root {
            keys[2] = Some(ReadKey::Entity(entity));
        }
        keys[3] = Some(ReadKey::Kind(kind));
        for key in keys.iter().flatten() {
            if let Some(rules) = prog.index.get(key) {
                for r in rules {
                    self.mark(*r);
                }
            }
        }
    }

    fn evaluate_dirty(&mut self, ext: &dyn Any) {
        if self.dirty_list.is_empty() {
            return;
        }
        let mut list = std::mem::take(&mut self.dirty_list);
        list.sort_unstable();
        for r in list.drain(..) {
            if let Some(d) = self.dirty.get_mut(r as usize) {
                *d = false;
            }
            self.reevaluate(r, ext);
        }
        // Reuse the allocation.
        if self.dirty_list.is_empty() {
            self.dirty_list = list;
        }
    }

    fn reevaluate(&mut self, r: u32, ext: &dyn Any) {
        let Some(rule) = self.prog.rules.get(r as usize) else {
            return;
        };
        let slot = (Reverse(rule.salience), r);
        self.evaluations += 1;
        let outcome = self.evaluate(r, ext);
        let Some(stat) = self.stats.get_mut(r as usize) else {
            return;
        };
        stat.evaluations += 1;
        match outcome {
            Outcome::Matched(act) => {
                stat.last_failure = None;
                let refracted = self
                    .fired_keys
                    .get(r as usize)
                    .is_some_and(|k| k.contains(&act.key));
                if refracted {
                    self.agenda.remove(&slot);
                    if let Some(a) = self.activations.get_mut(r as usize) {
                        *a = None;
                    }
                } else {
                    self.agenda.insert(slot);
                    if let Some(a) = self.activations.get_mut(r as usize) {
                        *a = Some(act);
                    }
                }
            }
            Outcome::Failed(f) => {
                stat.last_failure = Some(f);
                self.agenda.remove(&slot);
                if let Some(a) = self.activations.get_mut(r as usize) {
                    *a = None;
                }
            }
        }
    }

    fn evaluate(&mut self, r: u32, ext: &dyn Any) -> Outcome {
        // Most evaluations fail: their buffers are reused.
        let mut reads = std::mem::take(&mut self.scratch_reads);
        let mut calls = std::mem::take(&mut self.scratch_calls);
        reads.clear();
        calls.clear();
        match self.evaluate_with(r, ext, &mut reads, &mut calls) {
            Ok(locals) => {
                let mut key: Vec<(FactId, u64)> = reads
                    .iter()
                    .filter_map(|r| r.fact.map(|f| (f, r.version)))
                    .collect();
                key.sort_unstable();
                key.dedup();
                Outcome::Matched(Activation {
                    key,
                    locals,
                    reads,
                    calls,
                })
            }
            Err(f) => {
                self.scratch_reads = reads;
                self.scratch_calls = calls;
                Outcome::Failed(f)
            }
        }
    }

    // A failure is recorded by most evaluations; boxing it would allocate each time.
    #[allow(clippy::result_large_err)]
    fn evaluate_with(
        &mut self,
        r: u32,
        ext: &dyn Any,
        reads: &mut Vec<Read>,
        calls: &mut Vec<CallRecord>,
    ) -> Result<Vec<Option<Value>>, Failure> {
        let prog = self.prog;
        let Some(rule) = prog.rules.get(r as usize) else {
            return Err(Failure {
                condition: 0,
                text: Name::from(""),
                location: super::value::Location {
                    file: Name::from(""),
                    line: 0,
                    col: 0,
                },
                detail: FailureDetail::Error {
                    message: "no such rule".into(),
                },
            });
        };
        let mut locals: Vec<Option<Value>> = vec![None; rule.locals.len()];
        let mut ev = Evaluator {
            mem: &self.mem,
            ext,
            locals: &mut locals,
            reads,
            calls,
            cache: &mut self.cache,
            record: true,
        };
        for (i, c) in rule.conditions.iter().enumerate() {
            let fail = |detail: FailureDetail| {
                Err(Failure {
                    condition: u32::try_from(i + 1).unwrap_or(u32::MAX),
                    text: c.text.clone(),
                    location: c.location.clone(),
                    detail,
                })
            };
            match &c.kind {
                // The common case, a comparison: its operands are the failure's detail, with no
                // second evaluation.
                CondKind::Test(CExpr::Cmp {
                    op,
                    lhs,
                    rhs,
                    lhs_text,
                    rhs_text,
                }) => {
                    let l = match ev.eval(lhs) {
                        Ok(v) => v,
                        Err(m) => return fail(m.detail()),
                    };
                    let r = match ev.eval(rhs) {
                        Ok(v) => v,
                        Err(m) => return fail(m.detail()),
                    };
                    match compare(*op, &l, &r) {
                        Ok(true) => {}
                        Ok(false) => {
                            return fail(FailureDetail::Comparison {
                                lhs: lhs_text.clone(),
                                op: op.symbol(),
                                rhs: rhs_text.clone(),
                                actual: l,
                                required: r,
                            });
                        }
                        Err(m) => return fail(m.detail()),
                    }
                }
                CondKind::Test(e) => match ev.eval_bool(e) {
                    Ok(true) => {}
                    Ok(false) => return fail(ev.diagnose(e, &c.text)),
                    Err(m) => return fail(m.detail()),
                },
                CondKind::Bind { local, value } => match ev.eval(value) {
                    Ok(v) => {
                        if let Some(l) = ev.locals.get_mut(*local as usize) {
                            *l = Some(v);
                        }
                    }
                    Err(m) => return fail(m.detail()),
                },
                CondKind::Exists {
                    negated,
                    kind,
                    local,
                    filter,
                    filter_text,
                } => {
                    let ids = ev.mem.of_kind(kind);
                    let mut witness = None;
                    let mut unknown: Option<Missing> = None;
                    for id in &ids {
                        let v = entity_value(ev.mem, *id);
                        if let Some(l) = ev.locals.get_mut(*local as usize) {
                            *l = v;
                        }
                        match filter {
                            None => {
                                witness = Some(*id);
                                break;
                            }
                            Some(f) => match ev.eval_bool(f) {
                                Ok(true) => {
                                    witness = Some(*id);
                                    break;
                                }
                                Ok(false) => {}
                                Err(m) => {
                                    if unknown.is_none() {
                                        unknown = Some(m);
                                    }
                                }
                            },
                        }
                    }
                    if let Some(l) = ev.locals.get_mut(*local as usize) {
                        *l = None;
                    }
                    let filter = filter_text.clone();
                    match (witness, negated, unknown) {
                        (Some(_), false, _) | (None, true, None) => {}
                        (Some(w), true, _) => {
                            let entity = ev
                                .mem
                                .entity_ref(w)
                                .map(|e| e.name)
                                .unwrap_or_else(|| Name::from("?"));
                            return fail(FailureDetail::EntityFound {
                                kind: kind.clone(),
                                entity,
                                filter,
                            });
                        }
                        (None, _, Some(m)) => return fail(m.detail()),
                        (None, false, None) => {
                            return fail(FailureDetail::NoEntity {
                                kind: kind.clone(),
                                filter,
                                candidates: u32::try_from(ids.len()).unwrap_or(u32::MAX),
                            });
                        }
                    }
                }
            }
        }
        Ok(locals)
    }

    fn view(&self, r: &Read) -> FactView {
        let fact = r.fact.and_then(|f| self.mem.fact(f));
        FactView {
            entity: self
                .mem
                .entity_ref(r.entity)
                .unwrap_or(super::value::EntityRef {
                    kind: Name::from("?"),
                    name: Name::from("?"),
                }),
            single: self.mem.is_single(r.entity),
            slot: r.slot.clone(),
            value: fact.map(|f| f.value.clone()),
            provenance: fact.map(|f| f.provenance.clone()),
            shown: self.shown(r.entity, &r.slot),
        }
    }

    fn fire(&mut self, prog: &'p Program, r: u32, act: Activation, ext: &dyn Any) {
        let Some(rule) = prog.rules.get(r as usize) else {
            return;
        };
        let n = u32::try_from(self.firings.len() + 1).unwrap_or(u32::MAX);
        if let Some(keys) = self.fired_keys.get_mut(r as usize) {
            keys.insert(act.key.clone());
        }
        if let Some(stat) = self.stats.get_mut(r as usize) {
            stat.fired.push(n);
        }
        let mut seen: HashSet<(u32, Name)> = HashSet::new();
        let matched: Vec<FactView> = act
            .reads
            .iter()
            .filter(|rd| seen.insert((rd.entity, rd.slot.clone())))
            .map(|rd| self.view(rd))
            .collect();
        let bindings: Vec<(String, Value)> = rule
            .locals
            .iter()
            .zip(act.locals.iter())
            .filter_map(|(n, v)| v.as_ref().map(|v| (n.to_string(), v.clone())))
            .collect();
        let mut locals = act.locals;
        let mut calls = act.calls;
        let mut effects = Vec::with_capacity(rule.actions.len());
        let prov = Provenance::Derived {
            rule: rule.name.clone(),
            firing: n,
        };
        for action in &rule.actions {
            let mut reads = Vec::new();
            let mut ev = Evaluator {
                mem: &self.mem,
                ext,
                locals: &mut locals,
                reads: &mut reads,
                calls: &mut calls,
                cache: &mut self.cache,
                record: true,
            };
            match &action.kind {
                ActionKind::Derive {
                    entity,
                    slot,
                    target,
                    value,
                } => match ev.eval(value) {
                    Ok(v) => {
                        let (previous, changed, shown) =
                            self.write_slot(*entity, *slot, v.clone(), &prov);
                        effects.push(Effect::Derived {
                            fact: target.to_string(),
                            value: v,
                            previous,
                            changed,
                            shown,
                        });
                    }
                    Err(m) => self.skip(&mut effects, &action.text, &rule.name, m),
                },
                ActionKind::Set {
                    slot,
                    target,
                    value,
                } => match ev.eval(value) {
                    Ok(v) => {
                        let planner = self.mem.entity("planner", "planner");
                        let (previous, changed, shown) =
                            self.write_slot(planner, *slot, v.clone(), &prov);
                        effects.push(Effect::Set {
                            param: target.to_string(),
                            value: v,
                            previous,
                            changed,
                            shown,
                        });
                    }
                    Err(m) => self.skip(&mut effects, &action.text, &rule.name, m),
                },
                ActionKind::Suggest { target, cf: cfe } => match ev.eval(cfe) {
                    Ok(Value::Quantity(q)) if q.dim == Dim::DIMENSIONLESS => {
                        let mut v = q.value;
                        if !(-1.0..=1.0).contains(&v) || v.is_nan() {
                            self.warnings.push(format!(
                                "rule {}: certainty factor {v} for {} is outside -1 .. 1; clamped",
                                rule.name, target.node
                            ));
                            v = cf::clamp(v);
                        }
                        let rec = EvidenceRec {
                            target: target.clone(),
                            cf: v,
                            rule: r,
                            firing: n,
                        };
                        match self
                            .evidence
                            .iter_mut()
                            .find(|e| e.rule == r && e.target.node == target.node)
                        {
                            Some(old) => *old = rec,
                            None => self.evidence.push(rec),
                        }
                        effects.push(Effect::Suggested {
                            node: target.node.clone(),
                            cf: v,
                        });
                    }
                    Ok(other) => self.skip(
                        &mut effects,
                        &action.text,
                        &rule.name,
                        Missing::Error(format!(
                            "a certainty factor is a plain number, not {}",
                            other.type_name()
                        )),
                    ),
                    Err(m) => self.skip(&mut effects, &action.text, &rule.name, m),
                },
                ActionKind::RuleOut { target } => {
                    if !self
                        .exclusions
                        .iter()
                        .any(|e| e.rule == r && e.target.node == target.node)
                    {
                        self.exclusions.push(ExclusionRec {
                            target: target.clone(),
                            rule: r,
                            firing: n,
                        });
                    }
                    effects.push(Effect::RuledOut {
                        node: target.node.clone(),
                    });
                }
                ActionKind::Note { parts } => {
                    let mut text = String::new();
                    for p in parts {
                        match p {
                            NotePart::Text(t) => text.push_str(t),
                            NotePart::Expr(e) => match ev.eval(e) {
                                // Text is interpolated as it reads, without quotes.
                                Ok(Value::Str(t)) => text.push_str(&t),
                                Ok(v) => text.push_str(&v.to_string()),
                                Err(_) => text.push_str("unknown"),
                            },
                        }
                    }
                    self.notes.push(Note {
                        text: text.clone(),
                        rule: Some(rule.name.clone()),
                        firing: Some(n),
                    });
                    effects.push(Effect::Noted { text });
                }
            }
        }
        self.firings.push(Firing {
            n,
            rule: rule.name.clone(),
            rationale: rule.rationale.clone(),
            location: rule.location.clone(),
            salience: rule.salience,
            matched,
            bindings,
            calls,
            effects,
        });
    }

    fn skip(&mut self, effects: &mut Vec<Effect>, action: &str, rule: &str, m: Missing) {
        let reason = m.message();
        self.warnings
            .push(format!("rule {rule}: `{action}` skipped: {reason}"));
        effects.push(Effect::Skipped {
            action: action.to_string(),
            reason,
        });
    }
}
