//! Type inference for expressions: names resolved, units resolved, dimensions combined and
//! compared, calls checked against signatures.

use super::super::ast::*;
use super::super::diagnostic::{Diagnostic, Label, Severity, code};
use super::super::format::path as path_text;
use super::super::source::FileId;
use super::super::suggest::did_you_mean;
use super::super::types::{BuiltinSig, Ty};
use super::input::CheckEnv;
use super::shapes::shape_signatures;
use super::symbols::{Symbols, is_entity_word};
use units::{Dim, UnitError, unit_symbols};

/// A name bound by a rule (`pairs = ...`) or by `exists obstacle o`.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub ty: Ty,
    pub span: Span,
    pub used: bool,
    /// Bound by `exists` (not reported when unused: the binding documents the filter).
    pub from_exists: bool,
}

/// The names in scope, innermost last.
#[derive(Clone, Debug, Default)]
pub struct Scope {
    pub vars: Vec<Var>,
}

impl Scope {
    fn find(&mut self, name: &str) -> Option<&mut Var> {
        self.vars.iter_mut().rev().find(|v| v.name == name)
    }
}

/// What inference learns about an expression.
#[derive(Clone, Debug)]
pub struct Inferred {
    pub ty: Ty,
    /// A bare word used as a symbol (`cylinder`).
    pub symbol: Option<String>,
    /// A unitless literal 0, which matches any dimension (`object.mass > 0`).
    pub zero: bool,
    /// The value in SI, when it is a constant (for range checks of certainty factors).
    pub constant: Option<f64>,
    /// The slot it reads (`object.shape_class`), for messages about `one_of` values.
    pub slot: Option<String>,
    /// For a list written out (`[1, 2]`), what is known of each item: the range of a constant
    /// index is checked against it, and `[a, b][1]` is `b`.
    pub items: Option<Vec<Inferred>>,
}

impl Inferred {
    pub fn of(ty: Ty) -> Inferred {
        Inferred {
            ty,
            symbol: None,
            zero: false,
            constant: None,
            slot: None,
            items: None,
        }
    }
    fn any() -> Inferred {
        Inferred::of(Ty::Any)
    }
}

/// "a length", "an angle", "a plain number", "a quantity in kg/s".
pub fn describe(ty: &Ty) -> String {
    match ty {
        Ty::Quantity(d) if d.is_dimensionless() => "a plain number".into(),
        Ty::Quantity(d) => match d.name() {
            Some(n) => {
                let article = if n.starts_with(['a', 'e', 'i', 'o', 'u']) {
                    "an"
                } else {
                    "a"
                };
                format!("{article} {}", n.replace('_', " "))
            }
            None => format!("a quantity in {}", d.base_units()),
        },
        Ty::Bool => "a truth value".into(),
        Ty::Symbol => "a symbol".into(),
        Ty::OneOf(v) => format!("one of ({})", v.join(", ")),
        Ty::Str => "a string".into(),
        Ty::Node => "a taxonomy node".into(),
        Ty::Entity(k) => format!("an entity ({k})"),
        Ty::List(t) => format!("a list of {}", plural(t)),
        Ty::Range(t) => format!("a range of {}", plural(t)),
        Ty::Record(_) => "a record".into(),
        Ty::SameAsArg(_) | Ty::Any => "anything".into(),
    }
}

fn plural(t: &Ty) -> String {
    let d = describe(t);
    let d = d
        .strip_prefix("a ")
        .or_else(|| d.strip_prefix("an "))
        .unwrap_or(&d)
        .to_string();
    match t {
        Ty::Quantity(dim) if dim.name().is_some() || dim.is_dimensionless() => format!("{d}s"),
        Ty::Node => "taxonomy nodes".into(),
        Ty::Symbol => "symbols".into(),
        Ty::Str => "strings".into(),
        _ => d,
    }
}

/// Whether values of these types can meet (in `==`, as an argument, as a slot's value).
pub fn compatible(a: &Ty, b: &Ty) -> bool {
    match (a, b) {
        (Ty::Any, _) | (_, Ty::Any) | (Ty::SameAsArg(_), _) | (_, Ty::SameAsArg(_)) => true,
        (Ty::Quantity(x), Ty::Quantity(y)) => x == y,
        (Ty::Symbol | Ty::OneOf(_), Ty::Symbol | Ty::OneOf(_)) => true,
        (Ty::List(x), Ty::List(y)) | (Ty::Range(x), Ty::Range(y)) => compatible(x, y),
        (Ty::Record(_), Ty::Record(_)) => true,
        (Ty::Entity(x), Ty::Entity(y)) => x == y,
        _ => a == b,
    }
}

fn is_quantity(t: &Ty) -> bool {
    matches!(t, Ty::Quantity(_) | Ty::Any | Ty::SameAsArg(_))
}

fn dim_of(t: &Ty) -> Option<Dim> {
    match t {
        Ty::Quantity(d) => Some(*d),
        _ => None,
    }
}

/// The checker's view of one file while it infers.
pub struct Infer<'a> {
    pub sy: &'a Symbols,
    pub env: &'a CheckEnv,
    pub diags: &'a mut Vec<Diagnostic>,
    pub file: FileId,
    shapes: Vec<BuiltinSig>,
    symbols_reported: std::collections::BTreeSet<String>,
}

impl<'a> Infer<'a> {
    pub fn new(
        sy: &'a Symbols,
        env: &'a CheckEnv,
        diags: &'a mut Vec<Diagnostic>,
        file: FileId,
    ) -> Infer<'a> {
        Infer {
            sy,
            env,
            diags,
            file,
            shapes: shape_signatures(),
            symbols_reported: std::collections::BTreeSet::new(),
        }
    }

    /// A symbol used as a number is reported once per item, not at every operator it meets.
    fn already_reported(&mut self, i: &Inferred) -> bool {
        match &i.symbol {
            Some(sym) => !self.symbols_reported.insert(sym.clone()),
            None => false,
        }
    }

    fn err(
        &mut self,
        c: &'static str,
        span: Span,
        msg: impl Into<String>,
        label: impl Into<String>,
    ) {
        self.diags.push(Diagnostic::at(
            Severity::Error,
            c,
            self.file,
            span,
            msg,
            label,
        ));
    }

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Resolves a node reference (`cutkosky.precision`, `cutkosky#3`) for `suggest`, `rule_out`
    /// and expectations. Reports what is wrong; returns (taxonomy, node) when it resolves.
    pub fn node_ref(&mut self, p: &Path) -> Option<(String, String)> {
        let segs = &p.segments;
        let head = segs.first()?;
        let Some(tax) = self.sy.taxonomies.get(&head.name) else {
            let known: Vec<&str> = self.sy.taxonomies.keys().map(String::as_str).collect();
            let mut d = Diagnostic::at(
                Severity::Error,
                code::UNKNOWN_TAXONOMY,
                self.file,
                head.span,
                format!("unknown taxonomy `{}`", head.name),
                "not a taxonomy",
            )
            .with_opt_note(did_you_mean(&head.name, known.iter().copied()));
            if known.is_empty() {
                d = d.with_note("no taxonomy is declared in the files being checked");
            } else if d.notes.is_empty() {
                d = d.with_note(format!(
                    "the taxonomies are {}; a node is named `TAXONOMY.NODE`",
                    known
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            self.push(d);
            return None;
        };
        let [_, node] = segs.as_slice() else {
            self.err(
                code::WRONG_PLACE,
                p.span,
                format!(
                    "a node is named by its taxonomy and one name: `{}.NAME`",
                    head.name
                ),
                "not a node name",
            );
            return None;
        };
        if let Some(num) = node.name.strip_prefix('#') {
            let n = num.parse::<u32>().ok();
            return match n.and_then(|n| tax.by_number.get(&n)) {
                Some(name) => Some((head.name.clone(), name.clone())),
                None => {
                    self.err(
                        code::UNKNOWN_NODE,
                        node.span,
                        format!(
                            "taxonomy `{}` has no node numbered {}",
                            head.name, node.name
                        ),
                        "no such number",
                    );
                    None
                }
            };
        }
        if tax.nodes.contains_key(&node.name) {
            return Some((head.name.clone(), node.name.clone()));
        }
        let hint = did_you_mean(&node.name, tax.nodes.keys().map(String::as_str));
        let d = Diagnostic::at(
            Severity::Error,
            code::UNKNOWN_NODE,
            self.file,
            node.span,
            format!("unknown node `{}` in taxonomy `{}`", node.name, head.name),
            "no such node",
        )
        .with_opt_note(hint);
        self.push(d);
        None
    }

    /// The type of slot `slot` of entity kind `kind`; reports unknown slots of kinds that have
    /// a schema.
    pub fn slot(&mut self, kind: &str, slot: &Ident) -> Inferred {
        let mut inf = match self.sy.slot(kind, &slot.name) {
            Some(info) => Inferred::of(info.ty.clone()),
            None if self.sy.schema_kinds.contains(kind) => {
                let d = self
                    .sy
                    .unknown_slot(kind, &slot.name, self.file, slot.span)
                    .with_note(format!(
                    "declare it in a `slots {kind}` block, or derive it with `derive {kind}.{} = ...`",
                    slot.name
                ));
                self.push(d);
                Inferred::any()
            }
            None => Inferred::any(),
        };
        inf.slot = Some(format!("{kind}.{}", slot.name));
        inf
    }

    fn field(&mut self, base: &Inferred, field: &Ident, whole: Span) -> Inferred {
        match &base.ty {
            Ty::Entity(kind) => {
                let kind = kind.clone();
                self.slot(&kind, field)
            }
            Ty::Record(fields) => match fields.iter().find(|(n, _)| *n == field.name) {
                Some((_, t)) => Inferred::of(t.clone()),
                None => {
                    let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
                    let d = Diagnostic::at(
                        Severity::Error,
                        code::UNKNOWN_SLOT,
                        self.file,
                        field.span,
                        format!("no field `{}` in {}", field.name, describe(&base.ty)),
                        "no such field",
                    )
                    .with_opt_note(did_you_mean(&field.name, names.iter().copied()))
                    .with_note(format!("its fields are {}", names.join(", ")));
                    self.push(d);
                    Inferred::any()
                }
            },
            Ty::Any | Ty::SameAsArg(_) | Ty::List(_) => Inferred::any(),
            other => {
                let msg = format!("{} has no fields", describe(other));
                self.err(
                    code::TYPE,
                    whole,
                    msg,
                    format!("`.{}` needs a record or an entity", field.name),
                );
                Inferred::any()
            }
        }
    }

    fn path(&mut self, p: &Path, span: Span, scope: &mut Scope) -> Inferred {
        let segs = &p.segments;
        let Some(head) = segs.first() else {
            return Inferred::any();
        };
        // Rule-bound names and `exists` bindings.
        if let Some(v) = scope.find(&head.name) {
            v.used = true;
            let mut inf = Inferred::of(v.ty.clone());
            for s in segs.iter().skip(1) {
                inf = self.field(&inf, s, span);
            }
            return inf;
        }
        if is_entity_word(&head.name) {
            let mut inf = Inferred::of(Ty::Entity(head.name.clone()));
            for s in segs.iter().skip(1) {
                inf = self.field(&inf, s, span);
            }
            return inf;
        }
        if head.name == "planner" {
            if segs.len() == 1 {
                self.err(
                    code::WRONG_PLACE,
                    span,
                    "`planner` alone is not a value",
                    "name a parameter: `planner.NAME`",
                );
            }
            return Inferred::any();
        }
        if self.sy.taxonomies.contains_key(&head.name) {
            if segs.len() == 1 {
                self.err(
                    code::WRONG_PLACE,
                    span,
                    format!("`{}` is a taxonomy, not a value", head.name),
                    format!("name a node: `{}.NAME`", head.name),
                );
                return Inferred::any();
            }
            self.node_ref(p);
            return Inferred::of(Ty::Node);
        }
        if segs.len() == 1 {
            return Inferred {
                symbol: Some(head.name.clone()),
                ..Inferred::of(Ty::Symbol)
            };
        }
        let mut known: Vec<String> = ["object", "task", "hand", "scene", "planner"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        known.extend(self.sy.taxonomies.keys().cloned());
        known.extend(scope.vars.iter().map(|v| v.name.clone()));
        let d = Diagnostic::at(
            Severity::Error,
            code::UNKNOWN_NAME,
            self.file,
            head.span,
            format!("unknown name `{}`", head.name),
            "not an entity, a taxonomy or a bound name",
        )
        .with_opt_note(did_you_mean(&head.name, known.iter().map(String::as_str)));
        self.push(d);
        Inferred::any()
    }

    /// Infers an expression's type, reporting what is wrong inside it.
    pub fn expr(&mut self, e: &Expr, scope: &mut Scope) -> Inferred {
        match &e.kind {
            ExprKind::Number { value, unit } => self.number(*value, unit.as_ref()),
            ExprKind::Str(_) => Inferred::of(Ty::Str),
            ExprKind::Bool(_) => Inferred::of(Ty::Bool),
            ExprKind::Path(p) => self.path(p, e.span, scope),
            ExprKind::List(items) => {
                let mut elem: Option<(Ty, Span)> = None;
                let mut infs = Vec::with_capacity(items.len());
                for x in items {
                    let inf = self.expr(x, scope);
                    infs.push(inf.clone());
                    match &elem {
                        None if inf.ty != Ty::Any => elem = Some((inf.ty.clone(), x.span)),
                        Some((t, first)) if !compatible(t, &inf.ty) && !inf.zero => {
                            let d = Diagnostic::at(
                                Severity::Error,
                                mismatch_code(t, &inf.ty),
                                self.file,
                                x.span,
                                format!("a list mixes {} and {}", describe(t), describe(&inf.ty)),
                                format!("this is {}", describe(&inf.ty)),
                            )
                            .with_label(Label::secondary(
                                self.file,
                                *first,
                                format!("this is {}", describe(t)),
                            ));
                            self.push(d);
                        }
                        _ => {}
                    }
                }
                Inferred {
                    items: Some(infs),
                    ..Inferred::of(Ty::List(Box::new(elem.map_or(Ty::Any, |(t, _)| t))))
                }
            }
            ExprKind::Range { lo, hi } => {
                let l = self.expr(lo, scope);
                let h = self.expr(hi, scope);
                self.same_quantity(&l, lo.span, &h, hi.span, "a range from", "to");
                if let (Some(a), Some(b)) = (l.constant, h.constant)
                    && a > b
                {
                    self.err(
                        code::VALUE_RANGE,
                        e.span,
                        "this range is empty: its low end is above its high end",
                        "empty range",
                    );
                }
                let ty = if l.ty == Ty::Any || l.zero {
                    h.ty
                } else {
                    l.ty
                };
                Inferred::of(Ty::Range(Box::new(ty)))
            }
            ExprKind::Unary { op, expr: inner } => {
                let i = self.expr(inner, scope);
                match op {
                    UnaryOp::Neg => {
                        if !is_quantity(&i.ty) {
                            self.err(
                                code::TYPE,
                                inner.span,
                                format!("cannot negate {}", describe(&i.ty)),
                                "`-` needs a number",
                            );
                            return Inferred::any();
                        }
                        Inferred {
                            constant: i.constant.map(|c| -c),
                            ..Inferred::of(i.ty)
                        }
                    }
                    UnaryOp::Not => {
                        self.want_bool(&i, inner.span, "`not` needs a truth value");
                        Inferred::of(Ty::Bool)
                    }
                }
            }
            ExprKind::Binary { op, lhs, rhs } => self.binary(*op, lhs, rhs, e.span, scope),
            ExprKind::Call { func, args } => self.call(func, args, e.span, scope),
            ExprKind::Member { base, field } => {
                let b = self.expr(base, scope);
                self.field(&b, field, e.span)
            }
            ExprKind::Known(arg) => self.known(arg, scope),
            ExprKind::Index { base, index } => self.index(base, index, scope),
        }
    }

    /// `base[index]`: a list and a dimensionless whole number, checked against the list's
    /// length when both are written out.
    fn index(&mut self, base: &Expr, index: &Expr, scope: &mut Scope) -> Inferred {
        let b = self.expr(base, scope);
        let i = self.expr(index, scope);
        let mut at: Option<f64> = None;
        match &i.ty {
            Ty::Quantity(d) if d.is_dimensionless() => match i.constant {
                Some(c) if !c.is_finite() || c.fract() != 0.0 => {
                    let d = Diagnostic::at(
                        Severity::Error,
                        code::INDEX_NOT_WHOLE,
                        self.file,
                        index.span,
                        format!(
                            "a list index is a whole number, but this is {}",
                            units::format_number(c, 6)
                        ),
                        "not a whole number",
                    )
                    .with_note("items are numbered 0, 1, 2, ...");
                    self.push(d);
                }
                Some(c) if c < 0.0 => {
                    let d = Diagnostic::at(
                        Severity::Error,
                        code::INDEX_RANGE,
                        self.file,
                        index.span,
                        format!(
                            "list index {} is out of range: items are numbered from 0",
                            units::format_number(c, 6)
                        ),
                        "negative",
                    );
                    self.push(d);
                }
                c => at = c,
            },
            Ty::Quantity(_) => {
                let msg = format!("a list index is a plain number, not {}", describe(&i.ty));
                let label = format!("this is {}", describe(&i.ty));
                self.err(code::DIMENSION, index.span, msg, label);
            }
            Ty::Any | Ty::SameAsArg(_) => {}
            other => {
                if !self.already_reported(&i) {
                    let found = match &i.symbol {
                        Some(sym) => format!("the symbol `{sym}`"),
                        None => describe(other),
                    };
                    let msg = format!("a list index is a whole number, not {found}");
                    self.err(code::TYPE, index.span, msg, "not a number");
                }
            }
        }
        match &b.ty {
            Ty::List(elem) => {
                if let (Some(items), Some(k)) = (&b.items, at) {
                    // `at` is a whole, non-negative, finite number here.
                    let item = usize::try_from(k as u64).ok().and_then(|k| items.get(k));
                    if let Some(item) = item {
                        return item.clone();
                    }
                    let n = items.len();
                    let note = match n {
                        0 => "the list is empty".to_string(),
                        1 => "its only item is [0]".to_string(),
                        n => format!("its items are [0] .. [{}]", n - 1),
                    };
                    let d = Diagnostic::at(
                        Severity::Error,
                        code::INDEX_RANGE,
                        self.file,
                        index.span,
                        format!(
                            "list index {} is out of range for a list of {n} item{}",
                            units::format_number(k, 6),
                            if n == 1 { "" } else { "s" }
                        ),
                        "past the end",
                    )
                    .with_label(Label::secondary(self.file, base.span, "this list"))
                    .with_note(note);
                    self.push(d);
                }
                Inferred::of((**elem).clone())
            }
            Ty::Any | Ty::SameAsArg(_) => Inferred::any(),
            other => {
                let msg = format!("only a list can be indexed, not {}", describe(other));
                self.err(code::TYPE, base.span, msg, "not a list");
                Inferred::any()
            }
        }
    }

    /// `known(ENTITY.SLOT)`: the argument must name one fact of an entity (a problem entity,
    /// `planner`, or an entity bound by `exists`); its slot is checked as any read is.
    fn known(&mut self, arg: &Expr, scope: &mut Scope) -> Inferred {
        // A head that names nothing is reported as an unknown name, not here too.
        let head_is_entity = |scope: &mut Scope, p: &Path| {
            let Some(head) = p.segments.first() else {
                return false;
            };
            match scope.find(&head.name) {
                Some(v) => matches!(v.ty, Ty::Entity(_) | Ty::Any),
                None => !self.sy.taxonomies.contains_key(&head.name),
            }
        };
        let fact = match &arg.kind {
            ExprKind::Path(p) => p.segments.len() == 2 && head_is_entity(scope, p),
            _ => false,
        };
        // What is inside is checked either way: an unknown slot gets its "did you mean".
        self.expr(arg, scope);
        if !fact {
            let d = Diagnostic::at(
                Severity::Error,
                code::KNOWN_ARGUMENT,
                self.file,
                arg.span,
                "`known` tests whether a fact is known: its argument must name one",
                "not a fact (`ENTITY.SLOT`)",
            )
            .with_note(
                "write `known(task.lift)`, or `known(o.height)` for an entity bound by `exists`",
            );
            self.push(d);
        }
        Inferred::of(Ty::Bool)
    }

    fn number(&mut self, value: f64, unit: Option<&UnitExpr>) -> Inferred {
        let Some(u) = unit else {
            return Inferred {
                zero: value == 0.0,
                constant: Some(value),
                ..Inferred::of(Ty::Quantity(Dim::DIMENSIONLESS))
            };
        };
        match literal_quantity(value, Some(u)) {
            Ok(q) => Inferred {
                constant: Some(q.value),
                ..Inferred::of(Ty::Quantity(q.dim))
            },
            Err(UnitError::Unknown { index, symbol }) => {
                let span = u.terms.get(index).map_or(u.span, |t| t.span);
                let mut d = Diagnostic::at(
                    Severity::Error,
                    code::UNKNOWN_UNIT,
                    self.file,
                    span,
                    format!("unknown unit `{symbol}`"),
                    "not a unit",
                )
                .with_opt_note(did_you_mean(&symbol, unit_symbols()));
                if symbol == "inches" {
                    d = d.with_note("the unit is `inch` (`in` is a keyword after a number)");
                }
                self.push(d);
                Inferred::any()
            }
            Err(UnitError::PercentCompound { index }) => {
                let span = u.terms.get(index).map_or(u.span, |t| t.span);
                self.err(
                    code::PERCENT_COMPOUND,
                    span,
                    "`%` cannot be combined with other units",
                    "write the percentage alone: `40%`",
                );
                Inferred::any()
            }
        }
    }

    /// Reports when `i` is not a truth value.
    pub fn want_bool(&mut self, i: &Inferred, span: Span, label: &str) {
        if !matches!(i.ty, Ty::Bool | Ty::Any | Ty::SameAsArg(_)) {
            let msg = format!("expected a truth value, found {}", describe(&i.ty));
            self.err(code::TYPE, span, msg, label);
        }
    }

    /// Two quantities that must have one dimension (`+`, `-`, `<`, `..`).
    fn same_quantity(
        &mut self,
        l: &Inferred,
        ls: Span,
        r: &Inferred,
        rs: Span,
        verb: &str,
        and: &str,
    ) -> bool {
        for (i, s) in [(l, ls), (r, rs)] {
            if !is_quantity(&i.ty) {
                if self.already_reported(i) {
                    return false;
                }
                let found = match &i.symbol {
                    Some(sym) => format!("the symbol `{sym}`"),
                    None => describe(&i.ty),
                };
                let mut d = Diagnostic::at(
                    Severity::Error,
                    code::TYPE,
                    self.file,
                    s,
                    format!("expected a number, found {found}"),
                    "not a number",
                );
                if let Some(sym) = &i.symbol
                    && matches!(
                        sym.to_ascii_lowercase().as_str(),
                        "nan" | "inf" | "infinity"
                    )
                {
                    d = d.with_note(format!(
                        "`{sym}` is read as a symbol; the language has no NaN or infinity literals"
                    ));
                }
                self.push(d);
                return false;
            }
        }
        match (dim_of(&l.ty), dim_of(&r.ty)) {
            (Some(a), Some(b)) if a != b && !l.zero && !r.zero => {
                let message = format!("{verb} {} {and} {}", describe(&l.ty), describe(&r.ty));
                self.operands_mismatch(code::DIMENSION, message, (l, ls), (r, rs));
                false
            }
            _ => true,
        }
    }

    fn binary(
        &mut self,
        op: BinaryOp,
        lhs: &Expr,
        rhs: &Expr,
        span: Span,
        scope: &mut Scope,
    ) -> Inferred {
        let l = self.expr(lhs, scope);
        let r = self.expr(rhs, scope);
        match op {
            BinaryOp::And | BinaryOp::Or => {
                let label = format!("`{}` joins truth values", op.symbol());
                self.want_bool(&l, lhs.span, &label);
                self.want_bool(&r, rhs.span, &label);
                Inferred::of(Ty::Bool)
            }
            BinaryOp::Add | BinaryOp::Sub => {
                let ok = if op == BinaryOp::Sub {
                    self.same_quantity_sub(&l, lhs.span, &r, rhs.span)
                } else {
                    self.same_quantity(&l, lhs.span, &r, rhs.span, "cannot add", "and")
                };
                if !ok {
                    return Inferred::any();
                }
                let ty = if l.zero || l.ty == Ty::Any {
                    r.ty
                } else {
                    l.ty
                };
                let constant = match (l.constant, r.constant) {
                    (Some(a), Some(b)) if op == BinaryOp::Add => Some(a + b),
                    (Some(a), Some(b)) => Some(a - b),
                    _ => None,
                };
                Inferred {
                    constant,
                    ..Inferred::of(ty)
                }
            }
            BinaryOp::Mul | BinaryOp::Div => {
                for (i, s) in [(&l, lhs.span), (&r, rhs.span)] {
                    if !is_quantity(&i.ty) {
                        if self.already_reported(i) {
                            return Inferred::any();
                        }
                        let msg = format!(
                            "cannot {} {}",
                            if op == BinaryOp::Mul {
                                "multiply"
                            } else {
                                "divide"
                            },
                            describe(&i.ty)
                        );
                        self.err(code::TYPE, s, msg, "not a number");
                        return Inferred::any();
                    }
                }
                match (dim_of(&l.ty), dim_of(&r.ty)) {
                    (Some(a), Some(b)) => {
                        let d = if op == BinaryOp::Mul { a * b } else { a / b };
                        let constant = match (l.constant, r.constant) {
                            (Some(x), Some(y)) if op == BinaryOp::Mul => Some(x * y),
                            (Some(x), Some(y)) if y != 0.0 => Some(x / y),
                            _ => None,
                        };
                        Inferred {
                            constant,
                            ..Inferred::of(Ty::Quantity(d))
                        }
                    }
                    _ => Inferred::any(),
                }
            }
            BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge => {
                self.same_quantity(&l, lhs.span, &r, rhs.span, "cannot compare", "with");
                Inferred::of(Ty::Bool)
            }
            BinaryOp::Eq | BinaryOp::Ne => {
                self.equality(&l, lhs.span, &r, rhs.span);
                Inferred::of(Ty::Bool)
            }
            BinaryOp::In => {
                self.membership(&l, lhs, &r, rhs, span);
                Inferred::of(Ty::Bool)
            }
        }
    }

    fn same_quantity_sub(&mut self, l: &Inferred, ls: Span, r: &Inferred, rs: Span) -> bool {
        if let (Some(a), Some(b)) = (dim_of(&l.ty), dim_of(&r.ty))
            && a != b
            && !l.zero
            && !r.zero
        {
            let message = format!(
                "cannot subtract {} from {}",
                describe(&r.ty),
                describe(&l.ty)
            );
            self.operands_mismatch(code::DIMENSION, message, (l, ls), (r, rs));
            return false;
        }
        self.same_quantity(l, ls, r, rs, "cannot subtract", "from")
    }

    /// A symbol checked against the `one_of` values of the other side's type.
    fn one_of_value(&mut self, values: &[String], slot: Option<&str>, sym: &str, span: Span) {
        if values.iter().any(|v| v == sym) {
            return;
        }
        let what = slot.map_or_else(|| "the value".to_string(), |s| format!("`{s}`"));
        self.not_one_of(values, sym, span, &what);
    }

    /// Reports `sym` as none of `values`, the possible values of `what`.
    fn not_one_of(&mut self, values: &[String], sym: &str, span: Span, what: &str) {
        let d = Diagnostic::at(
            Severity::Error,
            code::NOT_ONE_OF,
            self.file,
            span,
            format!("`{sym}` is not a possible value of {what}"),
            "not one of its values",
        )
        .with_opt_note(did_you_mean(sym, values.iter().map(String::as_str)))
        .with_note(format!("its values are {}", values.join(", ")));
        self.push(d);
    }

    fn equality(&mut self, l: &Inferred, ls: Span, r: &Inferred, rs: Span) {
        if let (Ty::OneOf(values), Some(sym)) = (&l.ty, &r.symbol) {
            self.one_of_value(values, l.slot.as_deref(), sym, rs);
            return;
        }
        if let (Some(sym), Ty::OneOf(values)) = (&l.symbol, &r.ty) {
            self.one_of_value(values, r.slot.as_deref(), sym, ls);
            return;
        }
        if compatible(&l.ty, &r.ty) || l.zero && is_quantity(&r.ty) || r.zero && is_quantity(&l.ty)
        {
            return;
        }
        let message = format!(
            "cannot compare {} with {}",
            describe(&l.ty),
            describe(&r.ty)
        );
        self.operands_mismatch(mismatch_code(&l.ty, &r.ty), message, (l, ls), (r, rs));
    }

    /// Reports two operands that do not go together: the error at the right operand, the left
    /// one as context, each labelled with what it is.
    fn operands_mismatch(
        &mut self,
        c: &'static str,
        message: String,
        (l, ls): (&Inferred, Span),
        (r, rs): (&Inferred, Span),
    ) {
        let d = Diagnostic::at(
            Severity::Error,
            c,
            self.file,
            rs,
            message,
            format!("this is {}", describe(&r.ty)),
        )
        .with_label(Label::secondary(
            self.file,
            ls,
            format!("this is {}", describe(&l.ty)),
        ));
        self.push(d);
    }

    fn membership(&mut self, l: &Inferred, lhs: &Expr, r: &Inferred, rhs: &Expr, _span: Span) {
        let elem = match &r.ty {
            Ty::List(t) => (**t).clone(),
            Ty::Range(t) => {
                let t = (**t).clone();
                let range = Inferred::of(t.clone());
                self.same_quantity(
                    l,
                    lhs.span,
                    &range,
                    rhs.span,
                    "cannot test whether",
                    "lies in a range of",
                );
                return;
            }
            Ty::Any | Ty::SameAsArg(_) => return,
            other => {
                let msg = format!(
                    "`in` needs a list or a range on its right, found {}",
                    describe(other)
                );
                self.err(code::TYPE, rhs.span, msg, "not a list or a range");
                return;
            }
        };
        // Symbols listed literally, against a `one_of` slot.
        if let (Ty::OneOf(values), ExprKind::List(items)) = (&l.ty, &rhs.kind) {
            for x in items {
                if let ExprKind::Path(p) = &x.kind
                    && let [only] = p.segments.as_slice()
                {
                    self.one_of_value(values, l.slot.as_deref(), &only.name, x.span);
                }
            }
            return;
        }
        if !(compatible(&l.ty, &elem) || l.zero && is_quantity(&elem)) {
            let c = mismatch_code(&l.ty, &elem);
            let d = Diagnostic::at(
                Severity::Error,
                c,
                self.file,
                lhs.span,
                format!("cannot look for {} in {}", describe(&l.ty), describe(&r.ty)),
                format!("this is {}", describe(&l.ty)),
            );
            self.push(d);
        }
    }

    fn signature(&self, name: &str) -> Option<BuiltinSig> {
        self.env
            .builtins
            .iter()
            .find(|s| s.name == name)
            .or_else(|| self.shapes.iter().find(|s| s.name == name))
            .cloned()
    }

    fn call(&mut self, func: &Ident, args: &[Arg], span: Span, scope: &mut Scope) -> Inferred {
        let inferred: Vec<Inferred> = args.iter().map(|a| self.expr(&a.value, scope)).collect();
        let Some(sig) = self.signature(&func.name) else {
            if self.env.strict_builtins {
                let names: Vec<String> = self
                    .env
                    .builtins
                    .iter()
                    .chain(self.shapes.iter())
                    .map(|s| s.name.clone())
                    .collect();
                let d = Diagnostic::at(
                    Severity::Error,
                    code::UNKNOWN_BUILTIN,
                    self.file,
                    func.span,
                    format!("unknown function `{}`", func.name),
                    "not a builtin",
                )
                .with_opt_note(did_you_mean(&func.name, names.iter().map(String::as_str)));
                self.push(d);
            }
            return Inferred::any();
        };
        let mut filled: Vec<Option<usize>> = vec![None; sig.params.len()];
        let mut seen_named = false;
        let mut positional = 0usize;
        for (i, a) in args.iter().enumerate() {
            let param_index = match &a.name {
                None => {
                    if seen_named {
                        self.err(
                            code::ARGUMENTS,
                            a.span,
                            format!("a positional argument of `{}` after a named one", func.name),
                            "name this argument, or move it before the named ones",
                        );
                        continue;
                    }
                    positional += 1;
                    if positional <= sig.params.len() {
                        Some(positional - 1)
                    } else if let Some(vt) = &sig.variadic {
                        if let Some(got) = inferred.get(i) {
                            self.arg_type(&sig, &format!("argument {positional}"), vt, got, a);
                        }
                        None
                    } else {
                        let d = Diagnostic::at(
                            Severity::Error,
                            code::ARGUMENTS,
                            self.file,
                            a.span,
                            format!(
                                "`{}` takes {} argument{}, but more are given",
                                func.name,
                                sig.params.len(),
                                if sig.params.len() == 1 { "" } else { "s" }
                            ),
                            "one too many",
                        )
                        .with_note(format!("signature: {}", signature_text(&sig)));
                        self.push(d);
                        None
                    }
                }
                Some(n) => {
                    seen_named = true;
                    match sig.params.iter().position(|p| p.name == n.name) {
                        Some(pi) => Some(pi),
                        None => {
                            let d = Diagnostic::at(
                                Severity::Error,
                                code::ARGUMENTS,
                                self.file,
                                n.span,
                                format!("`{}` has no parameter `{}`", func.name, n.name),
                                "unknown parameter",
                            )
                            .with_opt_note(did_you_mean(
                                &n.name,
                                sig.params.iter().map(|p| p.name.as_str()),
                            ))
                            .with_note(format!("signature: {}", signature_text(&sig)));
                            self.push(d);
                            None
                        }
                    }
                }
            };
            let Some(pi) = param_index else { continue };
            if let Some(slot) = filled.get_mut(pi) {
                if slot.is_some() {
                    let pname = sig.params.get(pi).map_or("", |p| p.name.as_str());
                    self.err(
                        code::ARGUMENTS,
                        a.span,
                        format!("argument `{pname}` of `{}` is given twice", func.name),
                        "given again here",
                    );
                    continue;
                }
                *slot = Some(i);
            }
            if let (Some(p), Some(got)) = (sig.params.get(pi), inferred.get(i)) {
                let (pname, pty) = (p.name.clone(), p.ty.clone());
                self.arg_type(&sig, &format!("`{pname}`"), &pty, got, a);
            }
        }
        let missing: Vec<&str> = sig
            .params
            .iter()
            .zip(&filled)
            .filter(|(p, f)| p.required && f.is_none())
            .map(|(p, _)| p.name.as_str())
            .collect();
        if !missing.is_empty() {
            let list = missing
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let d = Diagnostic::at(
                Severity::Error,
                code::ARGUMENTS,
                self.file,
                span,
                format!(
                    "`{}` is missing argument{} {list}",
                    func.name,
                    if missing.len() == 1 { "" } else { "s" }
                ),
                "in this call",
            )
            .with_note(format!("signature: {}", signature_text(&sig)));
            self.push(d);
        }
        match &sig.returns {
            Ty::SameAsArg(k) => filled
                .get(*k)
                .copied()
                .flatten()
                .and_then(|i| inferred.get(i))
                .map_or_else(Inferred::any, |inf| Inferred::of(inf.ty.clone())),
            t => Inferred::of(t.clone()),
        }
    }

    fn arg_type(&mut self, sig: &BuiltinSig, what: &str, want: &Ty, got: &Inferred, a: &Arg) {
        if compatible(want, &got.ty) || got.zero && is_quantity(want) {
            return;
        }
        if let (Ty::OneOf(values), Some(sym)) = (want, &got.symbol) {
            self.one_of_value(values, None, sym, a.value.span);
            return;
        }
        let d = Diagnostic::at(
            Severity::Error,
            mismatch_code(want, &got.ty),
            self.file,
            a.value.span,
            format!(
                "argument {what} of `{}` must be {}, found {}",
                sig.name,
                describe(want),
                describe(&got.ty)
            ),
            format!("this is {}", describe(&got.ty)),
        )
        .with_note(format!("signature: {}", signature_text(sig)));
        self.push(d);
    }

    /// Checks that a value fits a declared type (a slot's value, a derived value).
    pub fn fits(&mut self, want: &Ty, got: &Inferred, span: Span, what: &str) {
        if let (Ty::OneOf(values), Some(sym)) = (want, &got.symbol) {
            if !values.iter().any(|v| v == sym) {
                self.not_one_of(values, sym, span, what);
            }
            return;
        }
        if let (Ty::List(elem), Ty::List(_)) = (want, &got.ty)
            && let Ty::OneOf(_) = **elem
        {
            return;
        }
        if compatible(want, &got.ty) || got.zero && is_quantity(want) {
            return;
        }
        let d = Diagnostic::at(
            Severity::Error,
            mismatch_code(want, &got.ty),
            self.file,
            span,
            format!(
                "{what} is {}, but this is {}",
                describe(want),
                describe(&got.ty)
            ),
            format!("this is {}", describe(&got.ty)),
        );
        self.push(d);
    }
}

/// A dimension mismatch between two quantities, otherwise a type mismatch.
fn mismatch_code(a: &Ty, b: &Ty) -> &'static str {
    fn inner(t: &Ty) -> &Ty {
        match t {
            Ty::List(x) | Ty::Range(x) => inner(x),
            t => t,
        }
    }
    match (inner(a), inner(b)) {
        (Ty::Quantity(_), Ty::Quantity(_)) => code::DIMENSION,
        _ => code::TYPE,
    }
}

/// `face_pairs(object: object, max_width: length, [max_angle: angle]) -> list(...)`
pub fn signature_text(sig: &BuiltinSig) -> String {
    let mut s = format!("{}(", sig.name);
    for (i, p) in sig.params.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        if p.required {
            s.push_str(&format!("{}: {}", p.name, p.ty));
        } else {
            s.push_str(&format!("[{}: {}]", p.name, p.ty));
        }
    }
    if let Some(v) = &sig.variadic {
        if !sig.params.is_empty() {
            s.push_str(", ");
        }
        s.push_str(&format!("{v}..."));
    }
    s.push(')');
    s
}

/// A path as text, for messages.
pub fn ptext(p: &Path) -> String {
    path_text(p)
}
