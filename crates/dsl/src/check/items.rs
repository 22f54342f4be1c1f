//! Checks of each item: rules (conditions, bindings, actions), problems and cases (entities,
//! hands, expectations), fact libraries (slots of entity blocks, friction tables), taxonomy
//! attributes, and whether an item belongs in its file.

use std::collections::BTreeMap;

use super::super::ast::*;
use super::super::diagnostic::{Diagnostic, Label, Severity, code};
use super::super::source::FileKind;
use super::super::suggest::did_you_mean;
use super::super::types::Ty;
use super::infer::{Infer, Inferred, Scope, Var, describe, ptext};
use super::input::{CheckEnv, CheckInput};
use super::symbols::{Site, Symbols, is_entity_word};
use units::Dim;

/// Property keys that may be written without a colon; they are never "unknown slots".
const KEYWORD_KEYS: [&str; 7] = [
    "mesh", "scale", "shape", "mass", "material", "density", "pose",
];

/// Case names are unique across all files (`prehensile test` reports by name).
pub fn check_cases_unique(files: &[CheckInput<'_>], diags: &mut Vec<Diagnostic>) {
    let mut seen: BTreeMap<&str, Site> = BTreeMap::new();
    for f in files {
        for item in &f.ast.items {
            let Item::Case(c) = item else { continue };
            match seen.get(c.name.value.as_str()) {
                Some(first) => diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::DUPLICATE,
                        f.file,
                        c.name.span,
                        format!("case \"{}\" is declared twice", c.name.value),
                        "declared again here",
                    )
                    .with_label(Label::secondary(
                        first.file,
                        first.span,
                        "first declared here",
                    )),
                ),
                None => {
                    seen.insert(
                        &c.name.value,
                        Site {
                            file: f.file,
                            span: c.name.span,
                        },
                    );
                }
            }
        }
    }
}

fn item_word(item: &Item) -> &'static str {
    match item {
        Item::Taxonomy(_) => "taxonomy",
        Item::Rule(_) => "rule",
        Item::Entity(e) => e.kind.keyword(),
        Item::Slots(_) => "slots",
        Item::Friction(_) => "friction",
        Item::Case(_) => "case",
        Item::Error(_) => "",
    }
}

fn belongs(kind: FileKind, item: &Item) -> bool {
    match (kind, item) {
        (_, Item::Error(_)) | (FileKind::Other, _) => true,
        (FileKind::Taxonomy, Item::Taxonomy(_)) => true,
        (FileKind::Rules, Item::Rule(_)) => true,
        (FileKind::Facts, Item::Slots(_) | Item::Friction(_)) => true,
        (FileKind::Facts, Item::Entity(e)) => {
            matches!(e.kind, EntityKind::Hand | EntityKind::Material)
        }
        (FileKind::Problem, Item::Entity(_)) => true,
        (FileKind::Case, Item::Case(_)) => true,
        _ => false,
    }
}

fn holds(kind: FileKind) -> &'static str {
    match kind {
        FileKind::Taxonomy => "`taxonomy` blocks",
        FileKind::Rules => "`rule` blocks",
        FileKind::Facts => "`hand`, `material`, `friction` and `slots` blocks",
        FileKind::Problem => "one problem: `object`, `task`, `hand` and `scene`",
        FileKind::Case => "`case` blocks",
        FileKind::Other => "anything",
    }
}

/// Checks every item of one file.
pub fn check_file(f: &CheckInput<'_>, sy: &Symbols, env: &CheckEnv, diags: &mut Vec<Diagnostic>) {
    let mut problem: Vec<&EntityDecl> = Vec::new();
    for item in &f.ast.items {
        if !belongs(f.kind, item) {
            let span = match item {
                Item::Taxonomy(t) => t.name.span,
                Item::Rule(r) => r.name.span,
                Item::Entity(e) => e.name.span,
                Item::Slots(s) => s.kind.span,
                Item::Friction(fr) => fr.name.span,
                Item::Case(c) => c.name.span,
                Item::Error(s) => *s,
            };
            diags.push(
                Diagnostic::at(
                    Severity::Warning,
                    code::MISPLACED_ITEM,
                    f.file,
                    span,
                    format!(
                        "a `{}` does not belong in a `{}` file",
                        item_word(item),
                        f.kind.extension()
                    ),
                    "out of place",
                )
                .with_note(format!(
                    "`{}` files hold {}",
                    f.kind.extension(),
                    holds(f.kind)
                )),
            );
        }
        let mut cx = Infer::new(sy, env, diags, f.file);
        match item {
            Item::Taxonomy(t) => {
                for n in &t.nodes {
                    node_props(&mut cx, n);
                }
            }
            Item::Rule(r) => rule(&mut cx, r),
            Item::Entity(e) if f.kind == FileKind::Problem => problem.push(e),
            Item::Entity(e) => {
                let local: Vec<&EntityDecl> = Vec::new();
                entity(&mut cx, e, &local);
            }
            Item::Slots(_) | Item::Error(_) => {}
            Item::Friction(fr) => friction(&mut cx, fr),
            Item::Case(c) => {
                let entities: Vec<&EntityDecl> = c.entities.iter().collect();
                problem_entities(&mut cx, &entities);
                for x in &c.expects {
                    expect(&mut cx, x);
                }
            }
        }
    }
    if !problem.is_empty() {
        let mut cx = Infer::new(sy, env, diags, f.file);
        problem_entities(&mut cx, &problem);
    }
}

fn node_props(cx: &mut Infer<'_>, n: &NodeDecl) {
    let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
    for p in &n.props {
        if let Some(first) = seen.get(p.key.name.as_str()) {
            cx.diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::DUPLICATE,
                    cx.file,
                    p.key.span,
                    format!("attribute `{}` is given twice", p.key.name),
                    "given again here",
                )
                .with_label(Label::secondary(cx.file, *first, "first given here")),
            );
        } else {
            seen.insert(&p.key.name, p.key.span);
        }
        cx.expr(&p.value, &mut Scope::default());
    }
    for c in &n.children {
        node_props(cx, c);
    }
}

// ---------------------------------------------------------------------------------------------
// Rules

fn rule(cx: &mut Infer<'_>, r: &RuleDecl) {
    if r.rationale.is_none() {
        cx.diags.push(
            Diagnostic::at(
                Severity::Warning,
                code::NO_RATIONALE,
                cx.file,
                r.name.span,
                format!("rule `{}` has no rationale", r.name.name),
                "add a string after the name",
            )
            .with_note("say why the rule holds and name its source, e.g. \"... (Cutkosky 1989)\""),
        );
    }
    let mut scope = Scope::default();
    for c in &r.conditions {
        match c {
            Condition::Test(e) => {
                let i = cx.expr(e, &mut scope);
                if !matches!(i.ty, Ty::Bool | Ty::Any | Ty::SameAsArg(_)) {
                    let msg = format!(
                        "a condition must be true or false, but this is {}",
                        describe(&i.ty)
                    );
                    cx.diags.push(Diagnostic::at(
                        Severity::Error,
                        code::TYPE,
                        cx.file,
                        e.span,
                        msg,
                        "not a truth value",
                    ));
                }
            }
            Condition::Bind { name, value, .. } => {
                let i = cx.expr(value, &mut scope);
                bind(cx, &mut scope, name, i.ty, false);
            }
            Condition::Exists(x) => {
                let b = x.binding.as_ref().unwrap_or(&x.kind);
                let depth = scope.vars.len();
                scope.vars.push(Var {
                    name: b.name.clone(),
                    ty: Ty::Entity(x.kind.name.clone()),
                    span: b.span,
                    used: false,
                    from_exists: true,
                });
                if let Some(f) = &x.filter {
                    let i = cx.expr(f, &mut scope);
                    cx.want_bool(&i, f.span, "`where` needs a condition");
                }
                // The binding names the entity inside `where` only.
                scope.vars.truncate(depth);
            }
        }
    }
    for a in &r.actions {
        action(cx, a, &mut scope);
    }
    for v in &scope.vars {
        if !v.used && !v.from_exists {
            cx.diags.push(
                Diagnostic::at(
                    Severity::Warning,
                    code::UNUSED_BINDING,
                    cx.file,
                    v.span,
                    format!("`{}` is bound but never used", v.name),
                    "unused",
                )
                .with_note("use it in a later condition or action, or remove the binding"),
            );
        }
    }
}

fn bind(cx: &mut Infer<'_>, scope: &mut Scope, name: &Ident, ty: Ty, from_exists: bool) {
    let clash = if is_entity_word(&name.name) || name.name == "planner" {
        Some("it names one of the problem's entities".to_string())
    } else if cx.sy.taxonomies.contains_key(&name.name) {
        Some("it names a taxonomy".to_string())
    } else {
        scope
            .vars
            .iter()
            .find(|v| v.name == name.name)
            .map(|_| "it is already bound in this rule".to_string())
    };
    if let Some(why) = clash {
        let mut d = Diagnostic::at(
            Severity::Error,
            code::DUPLICATE,
            cx.file,
            name.span,
            format!("cannot bind `{}`: {why}", name.name),
            "choose another name",
        );
        if let Some(first) = scope.vars.iter().find(|v| v.name == name.name) {
            d = d.with_label(Label::secondary(cx.file, first.span, "first bound here"));
        }
        cx.diags.push(d);
    }
    scope.vars.push(Var {
        name: name.name.clone(),
        ty,
        span: name.span,
        used: false,
        from_exists,
    });
}

/// An action whose target it cannot change (`derive` of a non-entity, `set` of a fact).
fn wrong_target(cx: &mut Infer<'_>, verb: &str, target: &Path, label: &str) {
    cx.diags.push(Diagnostic::at(
        Severity::Error,
        code::WRONG_PLACE,
        cx.file,
        target.span,
        format!("cannot {verb} `{}`", ptext(target)),
        label,
    ));
}

fn action(cx: &mut Infer<'_>, a: &Action, scope: &mut Scope) {
    match a {
        Action::Derive { target, value, .. } => {
            let i = cx.expr(value, scope);
            match target.segments.as_slice() {
                [kind, slot] if is_entity_word(&kind.name) => {
                    if let Some(info) = cx.sy.slot(&kind.name, &slot.name)
                        && info.declared
                    {
                        let want = info.ty.clone();
                        cx.fits(&want, &i, value.span, &format!("`{}`", ptext(target)));
                    }
                }
                _ => wrong_target(
                    cx,
                    "derive",
                    target,
                    "derive sets a slot of an entity: `object.NAME`, `task.NAME`, `hand.NAME` or `scene.NAME`",
                ),
            }
        }
        Action::Set { target, value, .. } => {
            cx.expr(value, scope);
            let ok = target.segments.len() >= 2
                && target.segments.first().is_some_and(|s| s.name == "planner");
            if !ok {
                wrong_target(
                    cx,
                    "set",
                    target,
                    "set changes a planner parameter: `planner.NAME`; use `derive` for facts",
                );
            }
        }
        Action::Suggest { node, cf, .. } => {
            cx.node_ref(node);
            let i = cx.expr(cf, scope);
            cx.fits(
                &Ty::Quantity(Dim::DIMENSIONLESS),
                &i,
                cf.span,
                "a certainty factor",
            );
            if let Some(v) = i.constant
                && !(-1.0..=1.0).contains(&v)
            {
                cx.diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::CF_RANGE,
                        cx.file,
                        cf.span,
                        format!(
                            "certainty factor {} is outside -1 .. 1",
                            units::format_number(v, 6)
                        ),
                        "out of range",
                    )
                    .with_note("1 is certain evidence for, -1 certain evidence against"),
                );
            }
        }
        Action::RuleOut { node, .. } => {
            cx.node_ref(node);
        }
        Action::Note { text, .. } => note(cx, text, scope),
    }
}

/// Checks the `{path}` interpolations of a note.
fn note(cx: &mut Infer<'_>, text: &StrLit, scope: &mut Scope) {
    // Spans inside the string are exact only when it holds no escapes.
    let exact = text.span.len() == text.value.len() + 2;
    let mut rest = text.value.as_str();
    let mut offset = 0;
    while let Some(open) = rest.find('{') {
        let Some(close) = rest[open..].find('}') else {
            break;
        };
        let inner = &rest[open + 1..open + close];
        let start = offset + open + 1;
        let span = if exact {
            Span::new(
                text.span.start + 1 + start,
                text.span.start + 1 + start + inner.len(),
            )
        } else {
            text.span
        };
        let segs: Vec<&str> = inner.trim().split('.').collect();
        let valid = !inner.trim().is_empty()
            && segs.iter().all(|s| {
                let mut ch = s.chars();
                ch.next()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                    && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
            });
        if valid {
            let path = Path {
                segments: segs
                    .iter()
                    .map(|s| Ident {
                        name: (*s).to_string(),
                        span,
                    })
                    .collect(),
                span,
            };
            let e = Expr {
                kind: ExprKind::Path(path),
                span,
            };
            cx.expr(&e, scope);
        } else {
            cx.diags.push(Diagnostic::at(
                Severity::Error,
                code::SYNTAX,
                cx.file,
                span,
                format!("`{{{inner}}}` in a note must hold a name such as `object.mass`"),
                "not a name",
            ));
        }
        offset += open + close + 1;
        rest = &rest[open + close + 1..];
    }
}

// ---------------------------------------------------------------------------------------------
// Problems, cases, libraries

fn problem_entities(cx: &mut Infer<'_>, entities: &[&EntityDecl]) {
    let mut firsts: BTreeMap<EntityKind, Span> = BTreeMap::new();
    let mut names: BTreeMap<(EntityKind, &str), Span> = BTreeMap::new();
    for e in entities {
        if matches!(e.kind, EntityKind::Object | EntityKind::Task) {
            if let Some(first) = firsts.get(&e.kind) {
                cx.diags.push(
                    Diagnostic::at(
                        Severity::Error,
                        code::ONE_PER_PROBLEM,
                        cx.file,
                        e.name.span,
                        format!("a problem has one {}; this is a second", e.kind.keyword()),
                        "second one",
                    )
                    .with_label(Label::secondary(cx.file, *first, "first one")),
                );
            } else {
                firsts.insert(e.kind, e.name.span);
            }
        }
        if let Some(first) = names.get(&(e.kind, e.name.name.as_str())) {
            cx.diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::DUPLICATE,
                    cx.file,
                    e.name.span,
                    format!("{} `{}` is declared twice", e.kind.keyword(), e.name.name),
                    "declared again here",
                )
                .with_label(Label::secondary(
                    cx.file,
                    *first,
                    "first declared here",
                )),
            );
        } else {
            names.insert((e.kind, &e.name.name), e.name.span);
        }
    }
    for e in entities {
        entity(cx, e, entities);
    }
}

fn entity(cx: &mut Infer<'_>, e: &EntityDecl, problem: &[&EntityDecl]) {
    let Some(props) = &e.body else {
        match e.kind {
            EntityKind::Hand => {
                let local = problem.iter().any(|x| {
                    x.kind == EntityKind::Hand && x.body.is_some() && x.name.name == e.name.name
                });
                if !local && !cx.sy.hands.contains_key(&e.name.name) {
                    let mut names: Vec<&str> = cx.sy.hands.keys().map(String::as_str).collect();
                    names.extend(
                        problem
                            .iter()
                            .filter(|x| x.kind == EntityKind::Hand && x.body.is_some())
                            .map(|x| x.name.name.as_str()),
                    );
                    let mut d = Diagnostic::at(
                        Severity::Error,
                        code::UNKNOWN_HAND,
                        cx.file,
                        e.name.span,
                        format!("unknown hand `{}`", e.name.name),
                        "no hand has this name",
                    )
                    .with_opt_note(did_you_mean(&e.name.name, names.iter().copied()));
                    if cx.sy.hands.is_empty() {
                        d = d.with_note("no hand library (a `.facts` file with `hand` blocks) is among the files checked");
                    }
                    cx.diags.push(d);
                }
            }
            EntityKind::Material => material_ref(cx, &e.name),
            kind => cx.diags.push(Diagnostic::at(
                Severity::Error,
                code::WRONG_PLACE,
                cx.file,
                e.span,
                format!("{} `{}` has no body", kind.keyword(), e.name.name),
                format!(
                    "add its facts: `{} {} {{ ... }}`",
                    kind.keyword(),
                    e.name.name
                ),
            )),
        }
        return;
    };
    let kind = e.kind.keyword();
    let mut seen: BTreeMap<(&str, Option<&str>), Span> = BTreeMap::new();
    for p in props {
        let key = (
            p.key.name.as_str(),
            p.label.as_ref().map(|l| l.name.as_str()),
        );
        if let Some(first) = seen.get(&key) {
            let shown = match &p.label {
                Some(l) => format!("{} {}", p.key.name, l.name),
                None => p.key.name.clone(),
            };
            cx.diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::DUPLICATE,
                    cx.file,
                    p.key.span,
                    format!("`{shown}` is given twice"),
                    "given again here",
                )
                .with_label(Label::secondary(cx.file, *first, "first given here")),
            );
        } else {
            seen.insert(key, p.key.span);
        }
        if e.kind == EntityKind::Object && p.key.name == "pose" && pose_word(cx, p) {
            continue;
        }
        let i = cx.expr(&p.value, &mut Scope::default());
        if p.key.name == "material" {
            if let ExprKind::Path(path) = &p.value.kind
                && let [only] = path.segments.as_slice()
            {
                material_ref(cx, only);
            }
            continue;
        }
        property_slot(cx, kind, p, &i);
    }
}

/// An object's `pose` is `rpy(...)` (checked as a call) or the word `as_given`; true when it is
/// a word, which this has checked.
fn pose_word(cx: &mut Infer<'_>, p: &Property) -> bool {
    const AS_GIVEN: &str = "as_given";
    let ExprKind::Path(path) = &p.value.kind else {
        return false;
    };
    let word = path
        .segments
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(".");
    if word != AS_GIVEN {
        cx.diags.push(
            Diagnostic::at(
                Severity::Error,
                code::TYPE,
                cx.file,
                p.value.span,
                format!("`pose` takes rpy(roll:, pitch:, yaw:, at:) or `{AS_GIVEN}`, not `{word}`"),
                "not a pose",
            )
            .with_opt_note(did_you_mean(&word, [AS_GIVEN]))
            .with_note(format!(
                "`pose {AS_GIVEN}` keeps a mesh in its file's orientation; without a pose it is set on its most probable resting face"
            )),
        );
    }
    true
}

fn property_slot(cx: &mut Infer<'_>, kind: &str, p: &Property, value: &Inferred) {
    match cx.sy.slot(kind, &p.key.name) {
        Some(info) => {
            let want = info.ty.clone();
            cx.fits(
                &want,
                value,
                p.value.span,
                &format!("`{kind}.{}`", p.key.name),
            );
        }
        None if cx.sy.schema_kinds.contains(kind)
            && !KEYWORD_KEYS.contains(&p.key.name.as_str()) =>
        {
            cx.diags.push(
                cx.sy
                    .unknown_slot(kind, &p.key.name, cx.file, p.key.span)
                    .with_note(format!("declare it in a `slots {kind}` block")),
            );
        }
        None => {}
    }
}

fn material_ref(cx: &mut Infer<'_>, name: &Ident) {
    if cx.sy.materials.is_empty() || cx.sy.materials.contains_key(&name.name) {
        return;
    }
    cx.diags.push(
        Diagnostic::at(
            Severity::Error,
            code::UNKNOWN_MATERIAL,
            cx.file,
            name.span,
            format!("unknown material `{}`", name.name),
            "no material has this name",
        )
        .with_opt_note(did_you_mean(
            &name.name,
            cx.sy.materials.keys().map(String::as_str),
        )),
    );
}

fn friction(cx: &mut Infer<'_>, f: &FrictionDecl) {
    let mut seen: BTreeMap<(String, String), Span> = BTreeMap::new();
    for pair in &f.pairs {
        let key = if pair.a.name <= pair.b.name {
            (pair.a.name.clone(), pair.b.name.clone())
        } else {
            (pair.b.name.clone(), pair.a.name.clone())
        };
        if let Some(first) = seen.get(&key) {
            cx.diags.push(
                Diagnostic::at(
                    Severity::Error,
                    code::DUPLICATE,
                    cx.file,
                    pair.span,
                    format!("the pair {}, {} is given twice", key.0, key.1),
                    "given again here",
                )
                .with_label(Label::secondary(cx.file, *first, "first given here")),
            );
        } else {
            seen.insert(key, pair.span);
        }
        let i = cx.expr(&pair.mu, &mut Scope::default());
        cx.fits(
            &Ty::Quantity(Dim::DIMENSIONLESS),
            &i,
            pair.mu.span,
            "a friction coefficient",
        );
        if let Some(v) = i.constant
            && v < 0.0
        {
            cx.diags.push(Diagnostic::at(
                Severity::Error,
                code::VALUE_RANGE,
                cx.file,
                pair.mu.span,
                "a friction coefficient cannot be negative",
                "negative",
            ));
        }
    }
}

fn expect(cx: &mut Infer<'_>, x: &Expect) {
    match &x.kind {
        ExpectKind::Grasp(n) | ExpectKind::Excluded { node: n, .. } => {
            cx.node_ref(n);
        }
        ExpectKind::WhyNotMentions { node, .. } => {
            cx.node_ref(node);
        }
        ExpectKind::TopK { k, node } => {
            if k.0 == 0 {
                cx.diags.push(Diagnostic::at(
                    Severity::Error,
                    code::VALUE_RANGE,
                    cx.file,
                    k.1,
                    "`top 0` contains nothing",
                    "use 1 or more",
                ));
            }
            cx.node_ref(node);
        }
        ExpectKind::Fired { rule, .. } => {
            if !cx.sy.rules.contains_key(&rule.name) {
                let mut d = Diagnostic::at(
                    Severity::Error,
                    code::UNKNOWN_RULE,
                    cx.file,
                    rule.span,
                    format!("unknown rule `{}`", rule.name),
                    "no rule has this name",
                )
                .with_opt_note(did_you_mean(
                    &rule.name,
                    cx.sy.rules.keys().map(String::as_str),
                ));
                if cx.sy.rules.is_empty() {
                    d = d.with_note("no rule file is among the files checked");
                }
                cx.diags.push(d);
            }
        }
        ExpectKind::Belief { node, range } => {
            cx.node_ref(node);
            let i = cx.expr(range, &mut Scope::default());
            let ok = match &i.ty {
                Ty::Range(t) => {
                    matches!(**t, Ty::Quantity(d) if d.is_dimensionless()) || **t == Ty::Any
                }
                Ty::Any => true,
                _ => false,
            };
            if !ok {
                let msg = format!(
                    "a belief is tested against a range of plain numbers (`0.5 .. 1`), not {}",
                    describe(&i.ty)
                );
                cx.diags.push(Diagnostic::at(
                    Severity::Error,
                    code::TYPE,
                    cx.file,
                    range.span,
                    msg,
                    "expected `LOW .. HIGH`",
                ));
            }
        }
        ExpectKind::Fact(e) => {
            let i = cx.expr(e, &mut Scope::default());
            cx.want_bool(&i, e.span, "`expect fact` needs a condition");
        }
        ExpectKind::Mentions { .. } | ExpectKind::Status(_) => {}
    }
}
