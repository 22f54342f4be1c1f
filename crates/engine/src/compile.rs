//! Compiles rules from the syntax tree into the engine's own form, once per knowledge base:
//! paths resolved to facts, locals, taxonomy nodes or symbols; units resolved to SI; builtin calls
//! bound to the registry with arguments in parameter order; and, for each rule, the
//! (entity, slot) pairs its conditions read, which index the rule for incremental matching.
//!
//! The input is checked first (`dsl::check`: names, units, arities, certainty-factor ranges,
//! duplicates), so the compiler trusts it: it reports only what it cannot lower at all, as an
//! internal error ([`code::BUILD`]) that means the checker let something through.

use std::collections::BTreeSet;
use std::sync::Arc;

use dsl::ast::{
    Action, BinaryOp, Condition, Expr, ExprKind, Path, RuleDecl, Span, UnaryOp, literal_quantity,
};
use dsl::diagnostic::{Diagnostic, Label, code};
use dsl::source::FileId;
use taxonomy::Taxonomies;
use units::Quantity;

use super::builtins::Registry;
use super::hash::FxMap;
use super::ir::{
    ActionKind, ArithOp, BuiltinHandle, CAction, CCondition, CExpr, CmpOp, CompiledExpr, CondKind,
    Interner, NodeTarget, NotePart, Program, ReadKey, Rule, SlotRef, Sym, TaxNames,
};
use super::text::expr_text;
use super::trace::{Evidence, RuleInfo};
use super::value::{LineIndex, Name, NodeRef, Value};

/// The entity kinds that always exist as single entities.
pub const SINGLETON_KINDS: &[&str] = &["object", "task", "hand", "scene", "planner"];

/// The entity kinds that may have many entities (reached with `exists`).
pub const PLURAL_KINDS: &[&str] = &["obstacle", "material"];

/// One rule to compile and the file it is in.
#[derive(Clone, Copy)]
pub struct RuleSource<'a> {
    /// The file in the caller's source map, for the labels of errors.
    pub file: FileId,
    /// The file's name and line starts, for the rule's locations.
    pub lines: &'a LineIndex,
    /// The rule as parsed and checked.
    pub decl: &'a RuleDecl,
}

/// What compilation needs to resolve names.
#[derive(Clone)]
pub struct CompileEnv<'a> {
    /// The knowledge base's taxonomies, which node references resolve against.
    pub taxonomies: Arc<Taxonomies>,
    /// The builtins rules may call.
    pub registry: &'a Registry,
    /// Entity kinds with many entities (default [`PLURAL_KINDS`]).
    pub plural_kinds: Vec<String>,
}

impl<'a> CompileEnv<'a> {
    /// An environment with the default plural kinds ([`PLURAL_KINDS`]).
    pub fn new(taxonomies: Arc<Taxonomies>, registry: &'a Registry) -> CompileEnv<'a> {
        CompileEnv {
            taxonomies,
            registry,
            plural_kinds: PLURAL_KINDS.iter().map(|s| s.to_string()).collect(),
        }
    }
}

impl Program {
    /// Compiles checked rules in declaration order. An error is internal (code
    /// [`code::BUILD`]): the checker passed something the compiler cannot lower.
    pub fn compile(
        rules: &[RuleSource<'_>],
        env: &CompileEnv<'_>,
    ) -> Result<Program, Vec<Diagnostic>> {
        let mut prog = Program {
            rules: Vec::with_capacity(rules.len()),
            slots: Interner::default(),
            roots: SINGLETON_KINDS.iter().map(|k| Name::from(*k)).collect(),
            plural: env.plural_kinds.iter().cloned().collect(),
            index: FxMap::default(),
            taxonomies: env.taxonomies.clone(),
            tax_names: env.taxonomies.iter().map(TaxNames::new).collect(),
        };
        let mut errors = Vec::new();
        for (i, src) in rules.iter().enumerate() {
            let order = u32::try_from(i).unwrap_or(u32::MAX);
            let mut c = RuleCompiler {
                prog: &mut prog,
                env,
                file: Some(src.file),
                lines: src.lines,
                locals: Vec::new(),
                scope: Vec::new(),
                reads: BTreeSet::new(),
                errors: Vec::new(),
                reading: true,
            };
            if let Some(rule) = c.rule(src.decl, order)
                && c.errors.is_empty()
            {
                prog.rules.push(rule);
                continue;
            }
            errors.append(&mut c.errors);
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        for (i, rule) in prog.rules.iter().enumerate() {
            let i = u32::try_from(i).unwrap_or(u32::MAX);
            for key in &rule.reads {
                prog.index.entry(key.clone()).or_default().push(i);
            }
        }
        Ok(prog)
    }

    /// Compiles a standalone checked expression against this program (for case expectations):
    /// paths to facts, taxonomy nodes and symbols; no locals. An error is internal, as for
    /// [`Program::compile`], and carries its location as a note.
    pub fn compile_expr(
        &self,
        expr: &Expr,
        lines: &LineIndex,
        registry: &Registry,
    ) -> Result<CompiledExpr, Diagnostic> {
        let mut scratch = self.clone();
        let env = CompileEnv {
            taxonomies: self.taxonomies.clone(),
            registry,
            plural_kinds: self.plural.iter().cloned().collect(),
        };
        let mut c = RuleCompiler {
            prog: &mut scratch,
            env: &env,
            file: None,
            lines,
            locals: Vec::new(),
            scope: Vec::new(),
            reads: BTreeSet::new(),
            errors: Vec::new(),
            reading: false,
        };
        let e = c.expr(expr);
        if let Some(err) = c.errors.into_iter().next() {
            return Err(err);
        }
        // Slots the program does not know are looked up by name at evaluation.
        let mut e = e;
        forget_unknown_slots(&mut e, &self.slots);
        Ok(CompiledExpr {
            expr: e,
            text: Name::from(expr_text(expr).as_str()),
        })
    }
}

fn forget_unknown_slots(e: &mut CExpr, known: &Interner) {
    let fix = |s: &mut SlotRef| {
        if s.sym.is_some() && known.get(&s.name).is_none() {
            s.sym = None;
        }
    };
    match e {
        CExpr::Fact { slot, .. } => fix(slot),
        CExpr::Member { base, field, .. } => {
            fix(field);
            forget_unknown_slots(base, known);
        }
        CExpr::List(xs) => xs.iter_mut().for_each(|x| forget_unknown_slots(x, known)),
        CExpr::Range(a, b)
        | CExpr::Index {
            base: a, index: b, ..
        }
        | CExpr::And(a, b)
        | CExpr::Or(a, b)
        | CExpr::Cmp { lhs: a, rhs: b, .. }
        | CExpr::In { lhs: a, rhs: b, .. }
        | CExpr::Arith { lhs: a, rhs: b, .. } => {
            forget_unknown_slots(a, known);
            forget_unknown_slots(b, known);
        }
        CExpr::Neg(a) | CExpr::Not(a) | CExpr::Known { fact: a, .. } => {
            forget_unknown_slots(a, known)
        }
        CExpr::Call { params, rest, .. } => {
            params
                .iter_mut()
                .flatten()
                .for_each(|x| forget_unknown_slots(x, known));
            rest.iter_mut().for_each(|x| forget_unknown_slots(x, known));
        }
        CExpr::Const(_) | CExpr::Entity(_) | CExpr::Local(_) => {}
    }
}

/// A local name in scope, and what it holds when known statically.
#[derive(Clone, Debug)]
struct Scoped {
    name: String,
    local: u32,
    /// The entity kind, for an `exists` binding.
    kind: Option<Name>,
}

struct RuleCompiler<'p, 'e, 'r> {
    prog: &'p mut Program,
    env: &'e CompileEnv<'r>,
    /// Where errors are labelled; `None` for a standalone expression (located by a note).
    file: Option<FileId>,
    lines: &'e LineIndex,
    locals: Vec<Name>,
    scope: Vec<Scoped>,
    reads: BTreeSet<ReadKey>,
    errors: Vec<Diagnostic>,
    /// Record reads (conditions) or not (actions).
    reading: bool,
}

impl RuleCompiler<'_, '_, '_> {
    /// Records what the compiler cannot lower: checked input never gets here.
    fn err(&mut self, span: Span, message: impl Into<String>) {
        let d = Diagnostic::error(code::BUILD, format!("internal error: {}", message.into()))
            .with_note("the checker passed this; it is a bug in prehensile, please report it");
        let d = match self.file {
            Some(file) => d.with_label(Label::primary(file, span, "cannot compile this")),
            None => d.with_note(format!("at {}", self.lines.locate(span.start))),
        };
        self.errors.push(d);
    }

    fn read(&mut self, key: ReadKey) {
        if self.reading {
            self.reads.insert(key);
        }
    }

    fn root_id(&self, kind: &str) -> Option<u32> {
        self.prog
            .roots
            .iter()
            .position(|r| &**r == kind)
            .and_then(|i| u32::try_from(i).ok())
    }

    fn add_root(&mut self, kind: &str) -> u32 {
        if let Some(i) = self.root_id(kind) {
            return i;
        }
        self.prog.roots.push(Name::from(kind));
        u32::try_from(self.prog.roots.len() - 1).unwrap_or(u32::MAX)
    }

    fn slot(&mut self, name: &str) -> SlotRef {
        SlotRef {
            sym: Some(self.prog.slots.intern(name)),
            name: Name::from(name),
        }
    }

    fn new_local(&mut self, name: &str) -> u32 {
        self.locals.push(Name::from(name));
        u32::try_from(self.locals.len() - 1).unwrap_or(u32::MAX)
    }

    fn lookup_local(&self, name: &str) -> Option<&Scoped> {
        self.scope.iter().rev().find(|s| s.name == name)
    }

    fn rule(&mut self, decl: &RuleDecl, order: u32) -> Option<Rule> {
        let mut conditions = Vec::with_capacity(decl.conditions.len());
        for cond in &decl.conditions {
            let location = self.lines.locate(cond.span().start);
            let (kind, text) = match cond {
                Condition::Test(e) => (CondKind::Test(self.expr(e)), expr_text(e)),
                Condition::Bind { name, value, .. } => {
                    let v = self.expr(value);
                    let local = self.new_local(&name.name);
                    self.scope.push(Scoped {
                        name: name.name.clone(),
                        local,
                        kind: None,
                    });
                    (
                        CondKind::Bind { local, value: v },
                        format!("{} = {}", name.name, expr_text(value)),
                    )
                }
                Condition::Exists(x) => {
                    let kind_name = x.kind.name.as_str();
                    let bind = x
                        .binding
                        .as_ref()
                        .map(|b| b.name.clone())
                        .unwrap_or_else(|| kind_name.to_string());
                    let local = self.new_local(&bind);
                    let kind = Name::from(kind_name);
                    self.scope.push(Scoped {
                        name: bind.clone(),
                        local,
                        kind: Some(kind.clone()),
                    });
                    let filter = x.filter.as_ref().map(|f| self.expr(f));
                    self.scope.pop();
                    if x.filter.is_none() {
                        self.read(ReadKey::Kind(kind.clone()));
                    }
                    let mut text = String::new();
                    if x.negated {
                        text.push_str("not ");
                    }
                    text.push_str("exists ");
                    text.push_str(kind_name);
                    if let Some(b) = &x.binding {
                        text.push(' ');
                        text.push_str(&b.name);
                    }
                    let filter_text = x.filter.as_ref().map(|f| Name::from(expr_text(f).as_str()));
                    if let Some(f) = &filter_text {
                        text.push_str(" where ");
                        text.push_str(f);
                    }
                    if self.root_id(kind_name).is_some() && !self.prog.plural.contains(kind_name) {
                        // `exists object`: a single entity; reads any of its facts.
                        if let Some(id) = self.root_id(kind_name) {
                            self.read(ReadKey::Entity(id));
                        }
                    }
                    (
                        CondKind::Exists {
                            negated: x.negated,
                            kind,
                            local,
                            filter,
                            filter_text,
                        },
                        text,
                    )
                }
            };
            conditions.push(CCondition {
                kind,
                text: Name::from(text.as_str()),
                location,
            });
        }
        self.reading = false;
        let mut actions = Vec::with_capacity(decl.actions.len());
        let mut supports = Vec::new();
        let mut excludes = Vec::new();
        for action in &decl.actions {
            let (kind, text) = match action {
                Action::Derive { target, value, .. } => {
                    let v = self.expr(value);
                    let text = format!("derive {} = {}", target.dotted(), expr_text(value));
                    let Some((entity, slot)) = self.derive_target(target) else {
                        continue;
                    };
                    (
                        ActionKind::Derive {
                            entity,
                            slot,
                            target: Name::from(target.dotted().as_str()),
                            value: v,
                        },
                        text,
                    )
                }
                Action::Set { target, value, .. } => {
                    let v = self.expr(value);
                    let text = format!("set {} = {}", target.dotted(), expr_text(value));
                    let Some((_, slot)) = self.derive_target(target) else {
                        continue;
                    };
                    (
                        ActionKind::Set {
                            slot,
                            target: Name::from(target.dotted().as_str()),
                            value: v,
                        },
                        text,
                    )
                }
                Action::Suggest { node, cf, .. } => {
                    let cfe = self.expr(cf);
                    let Some(target) = self.node_target(node) else {
                        continue;
                    };
                    let constant = match &cfe {
                        CExpr::Const(Value::Quantity(q)) if q.dim.is_dimensionless() => {
                            Some(q.value)
                        }
                        _ => None,
                    };
                    supports.push(Evidence {
                        node: target.node.clone(),
                        cf: constant,
                    });
                    (
                        ActionKind::Suggest { target, cf: cfe },
                        format!("suggest {} cf {}", node.dotted(), expr_text(cf)),
                    )
                }
                Action::RuleOut { node, .. } => {
                    let Some(target) = self.node_target(node) else {
                        continue;
                    };
                    excludes.push(target.node.clone());
                    (
                        ActionKind::RuleOut { target },
                        format!("rule_out {}", node.dotted()),
                    )
                }
                Action::Note { text, .. } => {
                    let parts = self.note_parts(&text.value, text.span);
                    (ActionKind::Note { parts }, format!("note {:?}", text.value))
                }
            };
            actions.push(CAction {
                kind,
                text: Name::from(text.as_str()),
            });
        }
        let name = Name::from(decl.name.name.as_str());
        let rationale = decl
            .rationale
            .as_ref()
            .map(|r| Name::from(r.value.as_str()));
        let location = self.lines.locate(decl.span.start);
        let salience = decl.salience.map(|(s, _)| s).unwrap_or(0);
        let info = Arc::new(RuleInfo {
            name: name.clone(),
            rationale: rationale.clone(),
            location: location.clone(),
            salience,
            supports: supports.clone(),
            excludes: excludes.clone(),
        });
        Some(Rule {
            info,
            name,
            rationale: decl
                .rationale
                .as_ref()
                .map(|r| Name::from(r.value.as_str())),
            salience: decl.salience.map(|(s, _)| s).unwrap_or(0),
            order,
            location: self.lines.locate(decl.span.start),
            supports: supports.into(),
            excludes: excludes.into(),
            conditions,
            actions,
            locals: std::mem::take(&mut self.locals),
            reads: std::mem::take(&mut self.reads).into_iter().collect(),
        })
    }

    /// `object.slot` for derive, `planner.slot` for set (the checker allows no other entity).
    fn derive_target(&mut self, target: &Path) -> Option<(u32, Sym)> {
        let segs: Vec<&str> = target.segments.iter().map(|s| s.name.as_str()).collect();
        let [root, slot] = segs.as_slice() else {
            self.err(
                target.span,
                format!("`{}`: expected ENTITY.SLOT", target.dotted()),
            );
            return None;
        };
        let entity = self.add_root(root);
        let sym = self.prog.slots.intern(slot);
        Some((entity, sym))
    }

    fn node_target(&mut self, path: &Path) -> Option<NodeTarget> {
        let segs: Vec<&str> = path.segments.iter().map(|s| s.name.as_str()).collect();
        let [tax, node] = segs.as_slice() else {
            self.err(
                path.span,
                format!("`{}`: expected TAXONOMY.NODE", path.dotted()),
            );
            return None;
        };
        let Some(ti) = self.env.taxonomies.index_of(tax) else {
            let known = self.env.taxonomies.names().join(", ");
            self.err(
                path.span,
                format!("unknown taxonomy `{tax}` (known: {known})"),
            );
            return None;
        };
        let t = self.env.taxonomies.at(ti)?;
        let Some(id) = t.by_name(node) else {
            self.err(path.span, format!("taxonomy `{tax}` has no node `{node}`"));
            return None;
        };
        Some(NodeTarget {
            id,
            node: NodeRef::new(tax, node),
        })
    }

    fn note_parts(&mut self, text: &str, span: Span) -> Vec<NotePart> {
        let mut parts = Vec::new();
        let mut rest = text;
        while let Some(open) = rest.find('{') {
            let Some(close) = rest[open..].find('}').map(|c| c + open) else {
                break;
            };
            let inner = rest[open + 1..close].trim();
            let is_path = !inner.is_empty()
                && inner.split('.').all(|seg| {
                    let mut cs = seg.chars();
                    cs.next()
                        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
                });
            if !is_path {
                parts.push(NotePart::Text(rest[..=close].to_string()));
                rest = &rest[close + 1..];
                continue;
            }
            if open > 0 {
                parts.push(NotePart::Text(rest[..open].to_string()));
            }
            let path = Path {
                segments: inner
                    .split('.')
                    .map(|s| dsl::ast::Ident {
                        name: s.to_string(),
                        span,
                    })
                    .collect(),
                span,
            };
            let e = self.path(&path);
            parts.push(NotePart::Expr(e));
            rest = &rest[close + 1..];
        }
        if !rest.is_empty() {
            parts.push(NotePart::Text(rest.to_string()));
        }
        parts
    }

    fn path(&mut self, path: &Path) -> CExpr {
        let segs: Vec<&str> = path.segments.iter().map(|s| s.name.as_str()).collect();
        let Some((first, rest)) = segs.split_first() else {
            self.err(path.span, "empty name");
            return CExpr::Const(Value::Bool(false));
        };
        if let Some(scoped) = self.lookup_local(first).cloned() {
            let mut e = CExpr::Local(scoped.local);
            let mut text = first.to_string();
            for (i, field) in rest.iter().enumerate() {
                text.push('.');
                text.push_str(field);
                let f = self.slot(field);
                if i == 0
                    && let (Some(kind), Some(sym)) = (&scoped.kind, f.sym)
                {
                    self.read(ReadKey::KindSlot(kind.clone(), sym));
                }
                e = CExpr::Member {
                    base: Box::new(e),
                    field: f,
                    text: Name::from(text.as_str()),
                };
            }
            return e;
        }
        if let Some(ti) = self.env.taxonomies.index_of(first) {
            let Some(t) = self.env.taxonomies.at(ti) else {
                return CExpr::Const(Value::Bool(false));
            };
            return match rest {
                [node] if t.by_name(node).is_some() => {
                    CExpr::Const(Value::Node(NodeRef::new(first, node)))
                }
                [node] => {
                    self.err(
                        path.span,
                        format!("taxonomy `{first}` has no node `{node}`"),
                    );
                    CExpr::Const(Value::Bool(false))
                }
                _ => {
                    self.err(
                        path.span,
                        format!("`{}`: a node is written TAXONOMY.NODE", path.dotted()),
                    );
                    CExpr::Const(Value::Bool(false))
                }
            };
        }
        if self.prog.plural.contains(*first) {
            // A bare plural kind is a word, as the language reads it (entities of many are
            // reached with `exists`).
            if rest.is_empty() {
                return CExpr::Const(Value::Symbol(Name::from(*first)));
            }
            self.err(
                path.span,
                format!(
                    "`{first}` has many entities: use `exists {first} x where x.{} ...`",
                    rest.join(".")
                ),
            );
            return CExpr::Const(Value::Bool(false));
        }
        if rest.is_empty() {
            if let Some(id) = self.root_id(first) {
                self.read(ReadKey::Entity(id));
                return CExpr::Entity(id);
            }
            return CExpr::Const(Value::Symbol(Name::from(*first)));
        }
        let entity = self.add_root(first);
        let Some((slot_name, fields)) = rest.split_first() else {
            return CExpr::Entity(entity);
        };
        let slot = self.slot(slot_name);
        if let Some(sym) = slot.sym {
            self.read(ReadKey::Slot(entity, sym));
        }
        let mut text = format!("{first}.{slot_name}");
        let mut e = CExpr::Fact {
            entity,
            slot,
            text: Name::from(text.as_str()),
        };
        for field in fields {
            text.push('.');
            text.push_str(field);
            let f = self.slot(field);
            e = CExpr::Member {
                base: Box::new(e),
                field: f,
                text: Name::from(text.as_str()),
            };
        }
        e
    }

    fn number(&mut self, value: f64, unit: Option<&dsl::ast::UnitExpr>, span: Span) -> CExpr {
        match literal_quantity(value, unit) {
            Ok(q) => CExpr::Const(Value::Quantity(q)),
            Err(e) => {
                self.err(unit.map(|u| u.span).unwrap_or(span), e.to_string());
                CExpr::Const(Value::scalar(value))
            }
        }
    }

    fn expr(&mut self, expr: &Expr) -> CExpr {
        match &expr.kind {
            ExprKind::Number { value, unit } => self.number(*value, unit.as_ref(), expr.span),
            ExprKind::Str(s) => CExpr::Const(Value::Str(Name::from(s.as_str()))),
            ExprKind::Bool(b) => CExpr::Const(Value::Bool(*b)),
            ExprKind::Path(p) => self.path(p),
            ExprKind::List(xs) => {
                let items: Vec<CExpr> = xs.iter().map(|x| self.expr(x)).collect();
                if items.iter().all(|i| matches!(i, CExpr::Const(_))) {
                    let vals: Vec<Value> = items
                        .into_iter()
                        .filter_map(|i| match i {
                            CExpr::Const(v) => Some(v),
                            _ => None,
                        })
                        .collect();
                    CExpr::Const(Value::list(vals))
                } else {
                    CExpr::List(items)
                }
            }
            ExprKind::Range { lo, hi } => {
                let (l, h) = (self.expr(lo), self.expr(hi));
                match (l, h) {
                    (CExpr::Const(a), CExpr::Const(b)) => CExpr::Const(Value::range(a, b)),
                    (l, h) => CExpr::Range(Box::new(l), Box::new(h)),
                }
            }
            ExprKind::Unary { op, expr: inner } => {
                let e = self.expr(inner);
                match (op, e) {
                    (UnaryOp::Neg, CExpr::Const(Value::Quantity(q))) => {
                        CExpr::Const(Value::Quantity(Quantity::new(-q.value, q.dim)))
                    }
                    (UnaryOp::Neg, e) => CExpr::Neg(Box::new(e)),
                    (UnaryOp::Not, e) => CExpr::Not(Box::new(e)),
                }
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (l, r) = (self.expr(lhs), self.expr(rhs));
                let (l, r) = (Box::new(l), Box::new(r));
                let texts = || {
                    (
                        Name::from(expr_text(lhs).as_str()),
                        Name::from(expr_text(rhs).as_str()),
                    )
                };
                let cmp = |op: CmpOp| {
                    let (lhs_text, rhs_text) = texts();
                    CExpr::Cmp {
                        op,
                        lhs: l.clone(),
                        rhs: r.clone(),
                        lhs_text,
                        rhs_text,
                    }
                };
                match op {
                    BinaryOp::Or => CExpr::Or(l, r),
                    BinaryOp::And => CExpr::And(l, r),
                    BinaryOp::Eq => cmp(CmpOp::Eq),
                    BinaryOp::Ne => cmp(CmpOp::Ne),
                    BinaryOp::Lt => cmp(CmpOp::Lt),
                    BinaryOp::Le => cmp(CmpOp::Le),
                    BinaryOp::Gt => cmp(CmpOp::Gt),
                    BinaryOp::Ge => cmp(CmpOp::Ge),
                    BinaryOp::In => {
                        let (lhs_text, rhs_text) = texts();
                        CExpr::In {
                            lhs: l,
                            rhs: r,
                            lhs_text,
                            rhs_text,
                        }
                    }
                    BinaryOp::Add => CExpr::Arith {
                        op: ArithOp::Add,
                        lhs: l,
                        rhs: r,
                    },
                    BinaryOp::Sub => CExpr::Arith {
                        op: ArithOp::Sub,
                        lhs: l,
                        rhs: r,
                    },
                    BinaryOp::Mul => CExpr::Arith {
                        op: ArithOp::Mul,
                        lhs: l,
                        rhs: r,
                    },
                    BinaryOp::Div => CExpr::Arith {
                        op: ArithOp::Div,
                        lhs: l,
                        rhs: r,
                    },
                }
            }
            ExprKind::Call { func, args } => self.call(func, args, expr),
            ExprKind::Member { base, field } => {
                let b = self.expr(base);
                let f = self.slot(&field.name);
                CExpr::Member {
                    base: Box::new(b),
                    field: f,
                    text: Name::from(expr_text(expr).as_str()),
                }
            }
            ExprKind::Known(arg) => {
                // Compiled as a read, so the rule is indexed by the slot: deriving it later
                // re-evaluates the rule.
                let fact = self.expr(arg);
                CExpr::Known {
                    fact: Box::new(fact),
                    text: Name::from(expr_text(expr).as_str()),
                }
            }
            ExprKind::Index { base, index } => CExpr::Index {
                base: Box::new(self.expr(base)),
                index: Box::new(self.expr(index)),
                text: Name::from(expr_text(expr).as_str()),
            },
        }
    }

    fn call(&mut self, func: &dsl::ast::Ident, args: &[dsl::ast::Arg], whole: &Expr) -> CExpr {
        let Some(b) = self.env.registry.get(&func.name).cloned() else {
            self.err(func.span, format!("unknown builtin `{}`", func.name));
            return CExpr::Const(Value::Bool(false));
        };
        let sig = b.signature().clone();
        let mut params: Vec<Option<CExpr>> = vec![None; sig.params.len()];
        let mut rest = Vec::new();
        let mut next_positional = 0usize;
        for arg in args {
            let value = self.expr(&arg.value);
            if let (CExpr::Entity(id), true) = (&value, self.reading) {
                self.reads.insert(ReadKey::Entity(*id));
            }
            if let CExpr::Local(l) = &value
                && let Some(kind) = self
                    .scope
                    .iter()
                    .find(|s| s.local == *l)
                    .and_then(|s| s.kind.clone())
            {
                self.read(ReadKey::Kind(kind));
            }
            match &arg.name {
                // The checker reports an argument given twice or a required one missing;
                // only an argument with no place in the call is beyond lowering.
                Some(n) => match params.get_mut(
                    sig.params
                        .iter()
                        .position(|p| p.name == n.name)
                        .unwrap_or(usize::MAX),
                ) {
                    Some(slot) => *slot = Some(value),
                    None => self.err(
                        n.span,
                        format!("`{}` has no parameter `{}`", sig.name, n.name),
                    ),
                },
                None => {
                    while next_positional < params.len()
                        && params.get(next_positional).is_some_and(Option::is_some)
                    {
                        next_positional += 1;
                    }
                    if let Some(slot) = params.get_mut(next_positional) {
                        *slot = Some(value);
                        next_positional += 1;
                    } else if sig.variadic.is_some() {
                        rest.push(value);
                    } else {
                        self.err(
                            arg.span,
                            format!(
                                "`{}` takes at most {} arguments",
                                sig.name,
                                sig.params.len()
                            ),
                        );
                    }
                }
            }
        }
        CExpr::Call {
            builtin: BuiltinHandle(b),
            params,
            rest,
            text: Name::from(expr_text(whole).as_str()),
        }
    }
}
