//! Engine unit tests on syntax trees built in code (independent of the parser and of the
//! shipped rule base).

use std::sync::Arc;

use super::*;
use dsl::ast::{
    Action, Arg, BinaryOp, Condition, ExistsCond, Expr, ExprKind, Ident, NodeDecl, NodeKeyword,
    Path, RuleDecl, Span, StrLit, TaxonomyDecl, UnaryOp, UnitExpr, UnitTerm,
};
use taxonomy::{Taxonomies, TaxonomyBlock};
use units::Quantity;

// ---------------------------------------------------------------------------------------------
// Builders

fn id(s: &str) -> Ident {
    Ident {
        name: s.into(),
        span: Span::DUMMY,
    }
}

fn ex(kind: ExprKind) -> Expr {
    Expr {
        kind,
        span: Span::DUMMY,
    }
}

fn path(s: &str) -> Path {
    Path {
        segments: s.split('.').map(id).collect(),
        span: Span::DUMMY,
    }
}

fn p(s: &str) -> Expr {
    ex(ExprKind::Path(path(s)))
}

fn n(v: f64) -> Expr {
    ex(ExprKind::Number {
        value: v,
        unit: None,
    })
}

fn u(v: f64, unit: &str) -> Expr {
    let terms = units::split_unit(unit)
        .into_iter()
        .map(|(symbol, exponent)| UnitTerm {
            symbol,
            exponent,
            span: Span::DUMMY,
        })
        .collect();
    ex(ExprKind::Number {
        value: v,
        unit: Some(UnitExpr {
            terms,
            span: Span::DUMMY,
        }),
    })
}

fn b(op: BinaryOp, l: Expr, r: Expr) -> Expr {
    ex(ExprKind::Binary {
        op,
        lhs: Box::new(l),
        rhs: Box::new(r),
    })
}

fn not(e: Expr) -> Expr {
    ex(ExprKind::Unary {
        op: UnaryOp::Not,
        expr: Box::new(e),
    })
}

fn call(f: &str, args: Vec<(Option<&str>, Expr)>) -> Expr {
    ex(ExprKind::Call {
        func: id(f),
        args: args
            .into_iter()
            .map(|(name, value)| Arg {
                name: name.map(id),
                value,
                span: Span::DUMMY,
            })
            .collect(),
    })
}

fn list(xs: Vec<Expr>) -> Expr {
    ex(ExprKind::List(xs))
}

fn range(lo: Expr, hi: Expr) -> Expr {
    ex(ExprKind::Range {
        lo: Box::new(lo),
        hi: Box::new(hi),
    })
}

struct R(RuleDecl);

fn rule(name: &str) -> R {
    R(RuleDecl {
        name: id(name),
        rationale: Some(StrLit {
            value: format!("{name} (test)"),
            span: Span::DUMMY,
        }),
        salience: None,
        conditions: vec![],
        actions: vec![],
        span: Span::DUMMY,
    })
}

impl R {
    fn salience(mut self, s: i64) -> R {
        self.0.salience = Some((s, Span::DUMMY));
        self
    }
    fn when(mut self, e: Expr) -> R {
        self.0.conditions.push(Condition::Test(e));
        self
    }
    fn bind(mut self, name: &str, e: Expr) -> R {
        self.0.conditions.push(Condition::Bind {
            name: id(name),
            value: e,
            span: Span::DUMMY,
        });
        self
    }
    fn exists(
        mut self,
        negated: bool,
        kind: &str,
        binding: Option<&str>,
        filter: Option<Expr>,
    ) -> R {
        self.0.conditions.push(Condition::Exists(ExistsCond {
            negated,
            kind: id(kind),
            binding: binding.map(id),
            filter,
            span: Span::DUMMY,
        }));
        self
    }
    fn suggest(mut self, node: &str, cf: f64) -> R {
        let cf = if cf < 0.0 {
            ex(ExprKind::Unary {
                op: UnaryOp::Neg,
                expr: Box::new(n(-cf)),
            })
        } else {
            n(cf)
        };
        self.0.actions.push(Action::Suggest {
            node: path(node),
            cf,
            span: Span::DUMMY,
        });
        self
    }
    fn rule_out(mut self, node: &str) -> R {
        self.0.actions.push(Action::RuleOut {
            node: path(node),
            span: Span::DUMMY,
        });
        self
    }
    fn derive(mut self, target: &str, value: Expr) -> R {
        self.0.actions.push(Action::Derive {
            target: path(target),
            value,
            span: Span::DUMMY,
        });
        self
    }
    fn set(mut self, target: &str, value: Expr) -> R {
        self.0.actions.push(Action::Set {
            target: path(target),
            value,
            span: Span::DUMMY,
        });
        self
    }
    fn note(mut self, text: &str) -> R {
        self.0.actions.push(Action::Note {
            text: StrLit {
                value: text.into(),
                span: Span::DUMMY,
            },
            span: Span::DUMMY,
        });
        self
    }
}

fn node(kw: NodeKeyword, name: &str, number: Option<u32>, children: Vec<NodeDecl>) -> NodeDecl {
    NodeDecl {
        keyword: kw,
        name: id(name),
        under: None,
        number: number.map(|n| (n, Span::DUMMY)),
        label: None,
        props: vec![],
        children,
        span: Span::DUMMY,
    }
}

fn g(name: &str, num: u32) -> NodeDecl {
    node(NodeKeyword::Grasp, name, Some(num), vec![])
}

fn i(name: &str, children: Vec<NodeDecl>) -> NodeDecl {
    node(NodeKeyword::Node, name, None, children)
}

/// A small Cutkosky-shaped taxonomy `t`.
fn taxonomies() -> Arc<Taxonomies> {
    let decl = TaxonomyDecl {
        name: id("t"),
        doc: None,
        nodes: vec![i(
            "grasp",
            vec![
                i(
                    "power",
                    vec![
                        i(
                            "prismatic",
                            vec![g("large_diameter", 1), g("medium_wrap", 3)],
                        ),
                        g("power_sphere", 11),
                    ],
                ),
                i("precision", vec![g("tripod", 14), g("thumb_index", 9)]),
            ],
        )],
        span: Span::DUMMY,
    };
    let blocks = [TaxonomyBlock {
        file: "t.tax",
        decl: &decl,
    }];
    Arc::new(Taxonomies::build(&blocks).unwrap())
}

fn compile(rules: Vec<R>) -> Program {
    try_compile(rules).unwrap()
}

fn try_compile(rules: Vec<R>) -> Result<Program, Vec<dsl::diagnostic::Diagnostic>> {
    let decls: Vec<RuleDecl> = rules.into_iter().map(|r| r.0).collect();
    let lines = LineIndex::new("test.rules", "");
    let srcs: Vec<RuleSource<'_>> = decls
        .iter()
        .map(|d| RuleSource {
            file: dsl::source::FileId(0),
            lines: &lines,
            decl: d,
        })
        .collect();
    let reg = Registry::with_math();
    Program::compile(&srcs, &CompileEnv::new(taxonomies(), &reg))
}

fn given() -> Provenance {
    Provenance::Given { location: None }
}

fn input(facts: &[(&str, &str, Value)]) -> Input {
    let mut inp = Input::default();
    for (kind, slot, v) in facts {
        inp.entity(kind, kind).set(slot, v.clone(), given());
    }
    inp
}

fn mm(v: f64) -> Value {
    Value::Quantity(Quantity::meters(v / 1000.0))
}

fn kg(v: f64) -> Value {
    Value::Quantity(Quantity::kilograms(v))
}

fn sym(s: &str) -> Value {
    Value::symbol(s)
}

fn infer(prog: &Program, inp: &Input) -> Inference {
    run(prog, inp, &(), &RunOptions::default()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Matching

#[test]
fn comparison_with_units_matches() {
    let prog = compile(vec![
        rule("heavy")
            .when(b(BinaryOp::Gt, p("object.mass"), u(2.0, "kg")))
            .derive("object.heavy", ex(ExprKind::Bool(true))),
        rule("light")
            .when(b(BinaryOp::Le, p("object.mass"), u(500.0, "g")))
            .derive("object.light", ex(ExprKind::Bool(true))),
    ]);
    let inf = infer(&prog, &input(&[("object", "mass", kg(2.5))]));
    assert!(inf.fired("heavy"));
    assert!(!inf.fired("light"));
    assert_eq!(
        inf.fact("object.heavy").and_then(|f| f.value.clone()),
        Some(Value::Bool(true))
    );
    assert!(inf.fact("object.light").is_none());
    // The failure is recorded with actual against required.
    let fail = inf
        .trace
        .rule("light")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(fail.condition, 1);
    assert_eq!(fail.text.as_ref(), "object.mass <= 500 g");
    assert_eq!(
        fail.detail.to_string(),
        "object.mass is 2.5 kg, needs <= 500 g"
    );
}

#[test]
fn ranges_membership_and_boolean_logic() {
    let prog = compile(vec![
        rule("in_range")
            .when(b(
                BinaryOp::In,
                p("object.width"),
                range(u(10.0, "mm"), u(85.0, "mm")),
            ))
            .note("in range"),
        rule("in_list")
            .when(b(
                BinaryOp::In,
                p("object.material"),
                list(vec![p("wood"), p("metal")]),
            ))
            .note("in list"),
        rule("or_rule")
            .when(b(
                BinaryOp::Or,
                b(BinaryOp::Eq, p("object.shape_class"), p("sphere")),
                b(BinaryOp::Lt, p("object.width"), u(20.0, "mm")),
            ))
            .note("or"),
        rule("and_not")
            .when(b(
                BinaryOp::And,
                p("object.fragile"),
                not(b(BinaryOp::Eq, p("object.material"), p("glass"))),
            ))
            .note("and not"),
        rule("hand_range")
            .when(b(BinaryOp::In, p("object.width"), p("hand.opening")))
            .note("fits"),
    ]);
    let inp = input(&[
        ("object", "width", mm(40.0)),
        ("object", "material", sym("metal")),
        ("object", "shape_class", sym("box")),
        ("object", "fragile", Value::Bool(true)),
        ("hand", "opening", Value::range(mm(0.0), mm(30.0))),
    ]);
    let inf = infer(&prog, &inp);
    assert!(inf.fired("in_range"));
    assert!(inf.fired("in_list"));
    assert!(!inf.fired("or_rule"));
    assert!(inf.fired("and_not"));
    assert!(!inf.fired("hand_range"));
    let fail = inf
        .trace
        .rule("hand_range")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(
        fail.detail.to_string(),
        "object.width is 40 mm, not in hand.opening (= 0 mm .. 30 mm)"
    );
    let fail = inf
        .trace
        .rule("or_rule")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(
        fail.detail.to_string(),
        "object.shape_class is box, needs == sphere; and object.width is 40 mm, needs < 20 mm"
    );
}

#[test]
fn unknown_facts_do_not_hold_and_say_so() {
    let prog = compile(vec![
        rule("needs_dexterity")
            .when(b(BinaryOp::Gt, p("task.dexterity"), u(75.0, "%")))
            .suggest("t.precision", 0.8),
        // Kleene: unknown or true holds; unknown and false fails.
        rule("or_known")
            .when(b(
                BinaryOp::Or,
                b(BinaryOp::Gt, p("task.dexterity"), n(0.5)),
                b(BinaryOp::Eq, p("task.force"), p("high")),
            ))
            .note("or"),
        rule("and_known")
            .when(b(
                BinaryOp::And,
                b(BinaryOp::Gt, p("task.dexterity"), n(0.5)),
                b(BinaryOp::Eq, p("task.force"), p("low")),
            ))
            .note("and"),
    ]);
    let inf = infer(&prog, &input(&[("task", "force", sym("high"))]));
    assert!(!inf.fired("needs_dexterity"));
    assert!(inf.fired("or_known"));
    assert!(!inf.fired("and_known"));
    let fail = inf
        .trace
        .rule("needs_dexterity")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(
        fail.detail,
        FailureDetail::Unknown {
            what: "task.dexterity".into()
        }
    );
    let fail = inf
        .trace
        .rule("and_known")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(fail.detail.to_string(), "task.force is high, needs == low");
}

#[test]
fn exists_and_not_exists_over_obstacles() {
    let tall = b(BinaryOp::Gt, p("o.height"), p("object.height"));
    let prog = compile(vec![
        rule("blocked")
            .exists(false, "obstacle", Some("o"), Some(tall.clone()))
            .note("blocked"),
        rule("clear")
            .exists(true, "obstacle", Some("o"), Some(tall))
            .note("clear"),
        rule("any")
            .exists(false, "obstacle", None, None)
            .note("some obstacle"),
        rule("count")
            .when(b(
                BinaryOp::Eq,
                call("count", vec![(None, p("obstacle"))]),
                n(2.0),
            ))
            .note("two"),
    ]);
    let mut inp = input(&[("object", "height", mm(100.0))]);
    inp.entity("obstacle", "wall")
        .set("height", mm(300.0), given());
    inp.entity("obstacle", "cup")
        .set("height", mm(50.0), given());
    let inf = infer(&prog, &inp);
    assert!(inf.fired("blocked"));
    assert!(!inf.fired("clear"));
    assert!(inf.fired("any"));
    let fail = inf
        .trace
        .rule("clear")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(
        fail.detail.to_string(),
        "obstacle wall has o.height > object.height"
    );
    // The firing records the obstacle heights it read.
    let f = inf
        .trace
        .firings
        .iter()
        .find(|f| &*f.rule == "blocked")
        .unwrap();
    assert!(
        f.matched
            .iter()
            .any(|m| m.fact() == "obstacle(wall).height" && m.text() == "300 mm")
    );

    let none = infer(&prog, &input(&[("object", "height", mm(100.0))]));
    assert!(!none.fired("blocked"));
    assert!(none.fired("clear"));
    let fail = none
        .trace
        .rule("any")
        .unwrap()
        .last_failure
        .clone()
        .unwrap();
    assert_eq!(fail.detail.to_string(), "there is no obstacle");
}

#[test]
fn builtin_calls_are_recorded_with_inputs_and_outputs() {
    let prog = compile(vec![
        rule("angle")
            .bind(
                "limit",
                b(
                    BinaryOp::Mul,
                    n(2.0),
                    call("atan", vec![(None, p("hand.friction"))]),
                ),
            )
            .when(b(BinaryOp::Gt, p("limit"), u(50.0, "deg")))
            .derive("object.max_angle", p("limit")),
    ]);
    let inf = infer(&prog, &input(&[("hand", "friction", Value::scalar(0.5))]));
    let f = &inf.trace.firings[0];
    assert_eq!(f.calls.len(), 1);
    assert_eq!(f.calls[0].builtin, "atan");
    assert_eq!(f.calls[0].args, vec![("x".to_string(), Value::scalar(0.5))]);
    let out = f.calls[0].result.clone().unwrap().as_quantity().unwrap();
    assert!((out.value - 0.5f64.atan()).abs() < 1e-12);
    assert_eq!(f.bindings[0].0, "limit");
    // Two fingers on faces at psi hold when psi < 2 atan mu (R. S. Fearing, "Simplified grasping
    // and manipulation with dextrous robot hands", 1986): 2 atan(0.5) = 53.13 deg.
    assert_eq!(inf.fact("object.max_angle").unwrap().text(), "53.13 deg");
}

#[test]
fn unchecked_input_is_an_internal_error_not_a_panic() {
    // The checker reports these to the user (E0104, E0101); the compiler, which trusts checked
    // input, still must not panic or lower them silently when given them unchecked.
    let errs = try_compile(vec![
        rule("a")
            .when(b(BinaryOp::Gt, call("atna", vec![(None, n(1.0))]), n(0.0)))
            .note("x"),
        rule("b").suggest("t.nowhere", 0.5),
    ])
    .unwrap_err();
    assert_eq!(errs.len(), 2, "{errs:?}");
    for e in &errs {
        assert_eq!(e.code, dsl::diagnostic::code::BUILD);
        assert!(e.message.starts_with("internal error: "), "{e:?}");
        assert!(e.primary().is_some(), "labelled in its file: {e:?}");
    }
    assert!(
        errs[0].message.contains("unknown builtin `atna`"),
        "{errs:?}"
    );
    assert!(
        errs[1]
            .message
            .contains("taxonomy `t` has no node `nowhere`"),
        "{errs:?}"
    );
}

#[test]
fn what_the_checker_reports_is_not_checked_again() {
    // A certainty factor out of range, a repeated rule name, a `known` of a non-fact: the
    // checker's to report (E0301, E0120, E0125); the compiler lowers them as written, and the
    // agenda clamps the certainty factor.
    let prog = try_compile(vec![
        rule("c").suggest("t.tripod", 1.5),
        rule("c").when(known(p("t.power"))).note("x"),
    ])
    .unwrap();
    assert_eq!(prog.rules().len(), 2);
    assert_eq!(prog.rules()[0].supports[0].cf, Some(1.5));
}

// ---------------------------------------------------------------------------------------------
// Agenda

#[test]
fn conflict_order_is_salience_then_declaration() {
    let prog = compile(vec![
        rule("first_declared").note("1"),
        rule("high").salience(10).note("2"),
        rule("second_declared").note("3"),
        rule("low").salience(-5).note("4"),
    ]);
    let inf = infer(&prog, &Input::default());
    let order: Vec<&str> = inf.trace.firings.iter().map(|f| &*f.rule).collect();
    assert_eq!(order, ["high", "first_declared", "second_declared", "low"]);
}

#[test]
fn forward_chaining_reaches_derived_facts_and_wakes_only_readers() {
    let prog = compile(vec![
        rule("c_from_b")
            .when(p("object.b"))
            .derive("object.c", ex(ExprKind::Bool(true))),
        rule("b_from_a")
            .when(p("object.a"))
            .derive("object.b", ex(ExprKind::Bool(true))),
        rule("unrelated").when(p("task.z")).note("z"),
    ]);
    let index = super::ir::index_by_name(&prog);
    assert_eq!(index.get("object.a"), Some(&vec!["b_from_a".to_string()]));
    assert_eq!(index.get("object.b"), Some(&vec!["c_from_b".to_string()]));
    assert_eq!(index.get("task.z"), Some(&vec!["unrelated".to_string()]));
    assert_eq!(index.len(), 3);
    let inf = infer(&prog, &input(&[("object", "a", Value::Bool(true))]));
    let order: Vec<&str> = inf.trace.firings.iter().map(|f| &*f.rule).collect();
    assert_eq!(order, ["b_from_a", "c_from_b"]);
    // c_from_b: evaluated at the start (b unknown) and again when b was derived.
    assert_eq!(inf.trace.rule("c_from_b").unwrap().evaluations, 2);
    // Nothing it reads changed: evaluated once.
    assert_eq!(inf.trace.rule("unrelated").unwrap().evaluations, 1);
    // Provenance of the derived fact.
    let c = inf.fact("object.c").unwrap();
    assert_eq!(
        c.provenance.as_ref().unwrap().to_string(),
        "derived by rule c_from_b (firing #2)"
    );
}

#[test]
fn refraction_fires_once_per_set_of_facts() {
    // Re-deriving an equal value is no change: the rule does not wake itself.
    let prog = compile(vec![
        rule("same")
            .when(p("object.a"))
            .derive("object.a", ex(ExprKind::Bool(true))),
        rule("reader").when(p("object.a")).note("a holds"),
    ]);
    let inf = infer(&prog, &input(&[("object", "a", Value::Bool(true))]));
    assert_eq!(inf.trace.rule("same").unwrap().fired.len(), 1);
    assert_eq!(inf.trace.rule("reader").unwrap().fired.len(), 1);
    // A changed fact is a new set of facts: the rule fires again, once.
    let prog = compile(vec![
        rule("bump")
            .when(b(BinaryOp::Lt, p("object.n"), n(3.0)))
            .derive("object.n", b(BinaryOp::Add, p("object.n"), n(1.0))),
        rule("watch")
            .when(b(BinaryOp::Ge, p("object.n"), n(0.0)))
            .note("n = {object.n}"),
    ]);
    let inf = infer(&prog, &input(&[("object", "n", Value::scalar(0.0))]));
    assert_eq!(inf.trace.rule("bump").unwrap().fired.len(), 3);
    assert_eq!(inf.fact("object.n").unwrap().text(), "3");
    // bump is declared first, so it wins every conflict with watch: watch's activation is
    // re-evaluated after each bump and fires once, on the final value.
    let notes: Vec<&str> = inf.notes.iter().map(|n| n.text.as_str()).collect();
    assert_eq!(notes, ["n = 3"]);
}

#[test]
fn firing_limit_names_the_loop() {
    let prog = compile(vec![
        rule("ping")
            .when(b(BinaryOp::Ge, p("object.n"), n(0.0)))
            .derive("object.m", b(BinaryOp::Add, p("object.n"), n(1.0))),
        rule("pong")
            .when(b(BinaryOp::Ge, p("object.m"), n(0.0)))
            .derive("object.n", b(BinaryOp::Add, p("object.m"), n(1.0))),
        rule("bystander").note("once"),
    ]);
    let opts = RunOptions {
        firing_limit: 50,
        ..RunOptions::default()
    };
    let err = run(
        &prog,
        &input(&[("object", "n", Value::scalar(0.0))]),
        &(),
        &opts,
    )
    .unwrap_err();
    let EngineError::FiringLimit { limit, rules } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(*limit, 50);
    let names: Vec<&str> = rules.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["ping", "pong"]);
    assert!(
        err.to_string()
            .starts_with("firing limit of 50 reached; the rules that kept firing: ping (")
    );
}

// ---------------------------------------------------------------------------------------------
// Evidence and choice

fn human() -> Vec<(&'static str, &'static str, Value)> {
    vec![
        ("hand", "name", Value::string("human")),
        (
            "hand",
            "realises",
            Value::list(vec![Value::Node(NodeRef::new("t", "grasp"))]),
        ),
    ]
}

#[test]
fn belief_combines_node_and_ancestors() {
    let prog = compile(vec![
        rule("power").suggest("t.power", 0.6),
        rule("wrap").suggest("t.medium_wrap", 0.4),
        rule("against_wrap").suggest("t.prismatic", -0.4),
    ]);
    let inf = infer(&prog, &input(&human()));
    // medium_wrap: positives 0.6, 0.4 -> 0.76; negative -0.4; mixed (0.76 - 0.4) / 0.6 = 0.6.
    let b = inf.node("t.medium_wrap").unwrap().belief;
    assert!((b.positive - 0.76).abs() < 1e-12);
    assert!((b.negative + 0.4).abs() < 1e-12);
    assert!((b.value - 0.6).abs() < 1e-12);
    // large_diameter: 0.6 and -0.4 -> 1/3.
    assert!((inf.belief("t.large_diameter").unwrap() - 1.0 / 3.0).abs() < 1e-12);
    // power_sphere: 0.6 only.
    assert!((inf.belief("power_sphere").unwrap() - 0.6).abs() < 1e-12);
    assert_eq!(inf.belief("t#14"), Some(0.0));
    let c = inf.chosen.as_ref().unwrap();
    assert_eq!(&*c.node.node, "medium_wrap");
    assert_eq!(
        c.path.iter().map(|s| &**s).collect::<Vec<_>>(),
        ["grasp", "power", "prismatic", "medium_wrap"]
    );
}

#[test]
fn rule_out_excludes_the_subtree_and_is_reported() {
    let prog = compile(vec![
        rule("precise").suggest("t.tripod", 0.9),
        rule("powerful").suggest("t.power_sphere", 0.3),
        rule("heavy")
            .when(b(BinaryOp::Gt, p("object.mass"), u(2.0, "kg")))
            .rule_out("t.precision"),
    ]);
    let mut facts = human();
    facts.push(("object", "mass", kg(3.0)));
    let inf = infer(&prog, &input(&facts));
    assert_eq!(&*inf.chosen.as_ref().unwrap().node.node, "power_sphere");
    let tripod = inf.ranked_grasp("t.tripod").unwrap();
    assert!(tripod.excluded && !tripod.eligible);
    let x = inf
        .node("t.thumb_index")
        .unwrap()
        .excluded_by
        .clone()
        .unwrap();
    assert_eq!(&*x.rule, "heavy");
    assert_eq!(&*x.node.node, "precision");
    // Excluded grasps rank after the eligible ones even with higher belief.
    assert!(
        inf.ranked
            .iter()
            .position(|g| &*g.node.node == "tripod")
            .unwrap()
            > 0
    );
}

#[test]
fn hand_realisation_and_ties() {
    let prog = compile(vec![rule("precision").suggest("t.precision", 0.5)]);
    // A jaw that realises thumb_index and approximates the whole precision side: thumb_index
    // wins the tie although tripod is declared first.
    let jaw = input(&[
        ("hand", "name", Value::string("jaw")),
        (
            "hand",
            "realises",
            Value::list(vec![Value::Node(NodeRef::new("t", "thumb_index"))]),
        ),
        (
            "hand",
            "approximates",
            Value::list(vec![Value::Node(NodeRef::new("t", "precision"))]),
        ),
    ]);
    let inf = infer(&prog, &jaw);
    let c = inf.chosen.as_ref().unwrap();
    assert_eq!(&*c.node.node, "thumb_index");
    assert_eq!(c.realisation, Realisation::Realised);
    assert_eq!(
        inf.ranked_grasp("tripod").unwrap().realisation,
        Realisation::Approximated
    );
    assert_eq!(
        inf.ranked_grasp("medium_wrap").unwrap().realisation,
        Realisation::NotRealisable
    );
    // With the human hand both realise: declaration order decides.
    let inf = infer(&prog, &input(&human()));
    assert_eq!(&*inf.chosen.as_ref().unwrap().node.node, "tripod");
    let wn = inf.why_not("t.thumb_index").unwrap();
    assert!(
        matches!(&wn.reasons[0], WhyNotReason::LostTie { reason, .. } if reason.contains("declared first")),
        "{wn:?}"
    );
}

#[test]
fn specificity_breaks_ties_before_order() {
    // Equal belief on a depth-3 grasp (power_sphere, under power) and a depth-3 grasp under
    // prismatic (depth 4 grasps: large_diameter).
    let prog = compile(vec![
        rule("sphere").suggest("t.power_sphere", 0.5),
        rule("large").suggest("t.large_diameter", 0.5),
    ]);
    let inf = infer(&prog, &input(&human()));
    assert_eq!(&*inf.chosen.as_ref().unwrap().node.node, "large_diameter");
    let wn = inf.why_not("power_sphere").unwrap();
    assert!(
        matches!(&wn.reasons[0], WhyNotReason::LostTie { reason, .. } if reason.contains("more specific")),
        "{wn:?}"
    );
}

#[test]
fn no_positive_belief_means_no_choice() {
    let prog = compile(vec![rule("against").suggest("t.grasp", -0.2)]);
    let inf = infer(&prog, &input(&human()));
    assert!(inf.chosen.is_none());
    assert!(inf.no_choice.as_deref().unwrap().contains("belief above 0"));
    // No hand lists: every grasp is assumed realisable, with a warning.
    let prog = compile(vec![rule("p").suggest("t.tripod", 0.5)]);
    let inf = infer(&prog, &Input::default());
    assert_eq!(&*inf.chosen.as_ref().unwrap().node.node, "tripod");
    assert!(inf.warnings.iter().any(|w| w.contains("lists no grasps")));
}

#[test]
fn suggest_again_replaces_the_rules_own_evidence() {
    // A rule that fires twice (its fact changed) does not count its evidence twice.
    let prog = compile(vec![
        rule("bump")
            .when(b(BinaryOp::Lt, p("object.n"), n(2.0)))
            .derive("object.n", b(BinaryOp::Add, p("object.n"), n(1.0))),
        rule("evidence")
            .salience(1)
            .when(b(BinaryOp::Ge, p("object.n"), n(0.0)))
            .suggest("t.tripod", 0.5),
    ]);
    let mut facts = human();
    facts.push(("object", "n", Value::scalar(0.0)));
    let inf = infer(&prog, &input(&facts));
    assert_eq!(inf.trace.rule("evidence").unwrap().fired.len(), 3);
    assert!((inf.belief("tripod").unwrap() - 0.5).abs() < 1e-12);
}

#[test]
fn set_planner_parameters_and_notes() {
    let prog = compile(vec![
        rule("fragile")
            .when(p("object.fragile"))
            .set("planner.safety_factor", n(3.0))
            .note("fragile {object.name}: safety factor {planner.safety_factor}"),
    ]);
    let mut inp = input(&[
        ("object", "fragile", Value::Bool(true)),
        ("object", "name", Value::string("egg")),
    ]);
    inp.entity("planner", "planner").set(
        "safety_factor",
        Value::scalar(2.0),
        Provenance::Default {
            reason: "SLOTS.md".into(),
        },
    );
    let inf = infer(&prog, &inp);
    assert_eq!(inf.planner.len(), 1);
    assert_eq!(inf.planner[0].text(), "3");
    assert_eq!(inf.notes[0].text, "fragile egg: safety factor 3");
    let f = &inf.trace.firings[0];
    assert!(
        matches!(&f.effects[0], Effect::Set { previous: Some(v), changed: true, .. } if *v == Value::scalar(2.0))
    );
}

#[test]
fn node_membership_follows_the_tree() {
    let prog = compile(vec![
        rule("realisable")
            .when(b(BinaryOp::In, p("t.tripod"), p("hand.realises")))
            .note("yes"),
    ]);
    let inf = infer(&prog, &input(&human()));
    assert!(inf.fired("realisable"));
}

#[test]
fn deterministic_output() {
    let prog = compile(vec![
        rule("a").suggest("t.power", 0.3),
        rule("b").suggest("t.tripod", 0.3),
        rule("c")
            .when(b(BinaryOp::Gt, p("object.mass"), u(1.0, "kg")))
            .note("heavy"),
    ]);
    let inp = input(&[("object", "mass", kg(2.0))]);
    let x = serde_json::to_string(&infer(&prog, &inp)).unwrap();
    let y = serde_json::to_string(&infer(&prog, &inp)).unwrap();
    assert_eq!(x, y);
}

// ---------------------------------------------------------------------------------------------
// Explanations

fn explained() -> Inference {
    let prog = compile(vec![
        rule("long_is_wrapped")
            .when(b(BinaryOp::Eq, p("object.shape_class"), p("cylinder")))
            .when(b(
                BinaryOp::Gt,
                p("object.length"),
                b(BinaryOp::Mul, n(3.0), p("object.diameter")),
            ))
            .suggest("t.prismatic", 0.6),
        rule("medium")
            .when(b(
                BinaryOp::In,
                p("object.diameter"),
                range(u(20.0, "mm"), u(60.0, "mm")),
            ))
            .suggest("t.medium_wrap", 0.5),
        rule("dexterous")
            .when(b(BinaryOp::Gt, p("task.dexterity"), u(75.0, "%")))
            .when(b(BinaryOp::Gt, p("task.sensitivity"), u(75.0, "%")))
            .suggest("t.precision", 0.8),
        rule("heavy_rules_out_precision")
            .when(b(BinaryOp::Gt, p("object.mass"), u(400.0, "g")))
            .rule_out("t.precision"),
        rule("against_large")
            .when(b(BinaryOp::Lt, p("object.diameter"), u(50.0, "mm")))
            .suggest("t.large_diameter", -0.5),
    ]);
    let mut facts = human();
    facts.extend([
        ("object", "shape_class", sym("cylinder")),
        ("object", "length", mm(250.0)),
        ("object", "diameter", mm(32.0)),
        ("object", "mass", kg(0.45)),
        ("task", "dexterity", Value::scalar(0.1)),
    ]);
    infer(&prog, &input(&facts))
}

#[test]
fn why_snapshot() {
    let inf = explained();
    assert_eq!(&*inf.chosen.as_ref().unwrap().node.node, "medium_wrap");
    let why = inf.why("t.medium_wrap").unwrap();
    assert_eq!(why.evidence.len(), 2);
    insta::assert_snapshot!(why.to_string());
    let json = serde_json::to_value(&why).unwrap();
    assert_eq!(
        json["firings"][0]["matched"][0]["fact"],
        "object.shape_class"
    );
    assert_eq!(
        json["firings"][0]["matched"][0]["provenance"]["kind"],
        "given"
    );
}

#[test]
fn why_not_snapshot() {
    let inf = explained();
    let wn = inf.why_not("t.tripod").unwrap();
    insta::assert_snapshot!(wn.to_string());
    let wn = inf.why_not("t.large_diameter").unwrap();
    insta::assert_snapshot!("why_not_large_diameter", wn.to_string());
    assert!(inf.why_not("t.medium_wrap").unwrap().is_chosen);
    assert!(inf.why_not("t.nowhere").is_err());
}

#[test]
fn compare_snapshot() {
    let inf = explained();
    let c = inf.compare("t.medium_wrap", "t.large_diameter").unwrap();
    assert_eq!(
        c.common_ancestor.as_ref().map(|n| &*n.node),
        Some("prismatic")
    );
    assert_eq!(c.shared.len(), 1);
    assert_eq!(c.preferred.as_ref().map(|n| &*n.node), Some("medium_wrap"));
    insta::assert_snapshot!(c.to_string());
    let c = inf.compare("tripod", "medium_wrap").unwrap();
    assert!(
        c.verdict
            .contains("t.tripod is excluded by rule heavy_rules_out_precision"),
        "{}",
        c.verdict
    );
}

#[test]
fn inference_text_snapshot() {
    let inf = explained();
    insta::assert_snapshot!(render::inference_text(
        &inf,
        &render::TextOptions::default()
    ));
}

#[test]
fn a_session_continues_after_a_new_fact() {
    let prog = compile(vec![
        rule("heavy")
            .when(b(BinaryOp::Gt, p("object.mass"), u(2.0, "kg")))
            .rule_out("t.precision"),
        rule("dexterous")
            .when(b(BinaryOp::Gt, p("task.dexterity"), n(0.5)))
            .suggest("t.tripod", 0.8),
        rule("power").suggest("t.power_sphere", 0.3),
    ]);
    let mut s = Session::new(&prog, &input(&human()));
    let first = s.run(&(), &RunOptions::default()).unwrap();
    assert_eq!(&*first.chosen.as_ref().unwrap().node.node, "power_sphere");
    s.assert("task", "task", "dexterity", Value::scalar(0.9), given());
    let second = s.run(&(), &RunOptions::default()).unwrap();
    assert_eq!(&*second.chosen.as_ref().unwrap().node.node, "tripod");
    // Only the rule that reads the new fact was evaluated again.
    assert_eq!(second.trace.rule("dexterous").unwrap().evaluations, 2);
    assert_eq!(second.trace.rule("heavy").unwrap().evaluations, 1);
    assert_eq!(second.trace.rule("power").unwrap().fired, vec![1]);
    s.assert("object", "object", "mass", kg(3.0), given());
    let third = s.run(&(), &RunOptions::default()).unwrap();
    assert_eq!(&*third.chosen.as_ref().unwrap().node.node, "power_sphere");
    assert!(third.ranked_grasp("tripod").unwrap().excluded);
}

// ---------------------------------------------------------------------------------------------
// `known(ENTITY.SLOT)`

fn known(e: Expr) -> Expr {
    ex(ExprKind::Known(Box::new(e)))
}

#[test]
fn known_tests_whether_a_fact_exists() {
    let prog = compile(vec![
        // "When the task does not say whether the part must be lifted, assume it must."
        rule("assume_lift")
            .when(not(known(p("task.lift"))))
            .derive("task.lift", ex(ExprKind::Bool(true))),
        rule("lift_is_stated")
            .when(known(p("task.lift")))
            .note("stated"),
        rule("lifted").when(p("task.lift")).suggest("t.power", 0.4),
    ]);
    // Not stated: assumed, and the rule reading it fires on the assumption.
    let inf = infer(&prog, &input(&[("task", "force", sym("low"))]));
    assert!(inf.fired("assume_lift"));
    assert_eq!(inf.fact("task.lift").unwrap().text(), "true");
    // Why: the firing shows the fact it found missing.
    let f = inf
        .trace
        .firings
        .iter()
        .find(|f| &*f.rule == "assume_lift")
        .unwrap();
    assert!(
        f.matched
            .iter()
            .any(|m| m.fact() == "task.lift" && m.text() == "unknown"),
        "{:?}",
        f.matched
    );
    assert!(inf.fired("lifted"));
    // Stated false: nothing assumed, and the negation says why it did not hold.
    let inf = infer(&prog, &input(&[("task", "lift", Value::Bool(false))]));
    assert!(!inf.fired("assume_lift"));
    assert!(inf.fired("lift_is_stated"));
    assert!(!inf.fired("lifted"));
    assert_eq!(inf.fact("task.lift").unwrap().text(), "false");
    let fail = inf.trace.rule("assume_lift").unwrap().last_failure.clone();
    assert_eq!(fail.unwrap().detail.to_string(), "known(task.lift) holds");
}

#[test]
fn known_is_never_unknown_and_why_not_names_the_fact() {
    let prog = compile(vec![
        rule("needs_the_force")
            .when(known(p("task.force")))
            .suggest("t.precision", 0.5),
        // Kleene logic would leave `task.force == high or ...` unknown; `known` is false.
        rule("force_or_unstated")
            .when(b(
                BinaryOp::Or,
                not(known(p("task.force"))),
                b(BinaryOp::Eq, p("task.force"), p("high")),
            ))
            .note("either"),
    ]);
    let inf = infer(&prog, &input(&[("object", "mass", kg(1.0))]));
    assert!(!inf.fired("needs_the_force"));
    assert!(inf.fired("force_or_unstated"));
    let fail = inf
        .trace
        .rule("needs_the_force")
        .unwrap()
        .last_failure
        .clone();
    assert_eq!(
        fail.clone().unwrap().detail,
        FailureDetail::Unknown {
            what: "task.force".into()
        }
    );
    assert_eq!(fail.unwrap().text.as_ref(), "known(task.force)");
    // Why-not on the node the rule supports says the fact was not known.
    let wn = inf.why_not("t.precision").unwrap().to_string();
    assert!(wn.contains("task.force is not known"), "{wn}");
    // Known: fires; the explanation shows the fact it read.
    let inf = infer(&prog, &input(&[("task", "force", sym("low"))]));
    assert!(inf.fired("needs_the_force"));
    let f = &inf.trace.firings[0];
    assert!(
        f.matched
            .iter()
            .any(|m| m.fact() == "task.force" && m.text() == "low")
    );
}

#[test]
fn known_indexes_the_rule_by_its_slot() {
    let prog = compile(vec![
        rule("b_from_a")
            .when(p("object.a"))
            .derive("object.b", ex(ExprKind::Bool(true))),
        rule("once_b_is_known").when(known(p("object.b"))).note("b"),
    ]);
    let index = super::ir::index_by_name(&prog);
    assert_eq!(
        index.get("object.b"),
        Some(&vec!["once_b_is_known".to_string()])
    );
    let inf = infer(&prog, &input(&[("object", "a", Value::Bool(true))]));
    // Evaluated at the start (b not known, so false) and again when b was derived.
    assert!(inf.fired("once_b_is_known"));
    assert_eq!(inf.trace.rule("once_b_is_known").unwrap().evaluations, 2);
}

#[test]
fn known_inside_exists() {
    let prog = compile(vec![
        rule("measured_obstacle")
            .exists(false, "obstacle", Some("o"), Some(known(p("o.height"))))
            .note("measured"),
        rule("unmeasured_obstacle")
            .exists(
                false,
                "obstacle",
                Some("o"),
                Some(not(known(p("o.height")))),
            )
            .note("unmeasured"),
    ]);
    let mut inp = input(&[("object", "mass", kg(1.0))]);
    inp.entity("obstacle", "wall")
        .set("width", mm(10.0), given());
    let inf = infer(&prog, &inp);
    assert!(!inf.fired("measured_obstacle"));
    assert!(inf.fired("unmeasured_obstacle"));
    let fail = inf
        .trace
        .rule("measured_obstacle")
        .unwrap()
        .last_failure
        .clone();
    assert_eq!(
        fail.unwrap().detail.to_string(),
        "no obstacle has known(o.height) (1 checked)"
    );
    inp.entity("obstacle", "wall")
        .set("height", mm(300.0), given());
    let inf = infer(&prog, &inp);
    assert!(inf.fired("measured_obstacle"));
    assert!(!inf.fired("unmeasured_obstacle"));
}

#[test]
fn standard_gravity_in_a_rule() {
    // 2 kg held while accelerating at 0.5 m/s^2 weighs 2 * (0.5 + 9.80665) = 20.6133 N.
    let load = b(
        BinaryOp::Mul,
        p("object.mass"),
        b(BinaryOp::Add, p("task.acceleration"), u(1.0, "gn")),
    );
    let prog = compile(vec![
        rule("over_20_n")
            .when(b(BinaryOp::Gt, load.clone(), u(20.0, "N")))
            .note("heavy"),
        rule("over_21_n")
            .when(b(BinaryOp::Gt, load, u(21.0, "N")))
            .note("heavier"),
    ]);
    let acc = Value::Quantity(Quantity::with_unit(0.5, "m/s^2").unwrap());
    let inf = infer(
        &prog,
        &input(&[("object", "mass", kg(2.0)), ("task", "acceleration", acc)]),
    );
    assert!(inf.fired("over_20_n"));
    assert!(!inf.fired("over_21_n"));
    let fail = inf.trace.rule("over_21_n").unwrap().last_failure.clone();
    let text = fail.unwrap().detail.to_string();
    // Printed in newtons, and the rule's text keeps the unit as written.
    assert!(
        text.starts_with("object.mass * (task.acceleration + 1 gn) is 20.61 N"),
        "{text}"
    );
}

// ---------------------------------------------------------------------------------------------
// List indexing

fn index(base: Expr, i: Expr) -> Expr {
    ex(ExprKind::Index {
        base: Box::new(base),
        index: Box::new(i),
    })
}

fn palm_rule(i: Expr) -> R {
    rule("wide_palm")
        .when(b(BinaryOp::Gt, index(p("hand.palm"), i), u(80.0, "mm")))
        .suggest("t.power", 0.5)
}

fn with_palm() -> Input {
    input(&[(
        "hand",
        "palm",
        Value::list(vec![mm(85.0), mm(105.0), mm(30.0)]),
    )])
}

#[test]
fn an_index_picks_the_item_from_zero() {
    let prog = compile(vec![
        palm_rule(n(0.0)),
        rule("thin_palm")
            .when(b(
                BinaryOp::Lt,
                index(p("hand.palm"), n(2.0)),
                u(40.0, "mm"),
            ))
            .note("thin"),
        rule("nested")
            .when(b(
                BinaryOp::Eq,
                index(
                    index(list(vec![list(vec![n(1.0), n(2.0)])]), n(0.0)),
                    n(1.0),
                ),
                n(2.0),
            ))
            .note("nested"),
        rule("computed_index")
            .when(b(
                BinaryOp::Eq,
                index(p("hand.palm"), b(BinaryOp::Add, n(0.0), n(1.0))),
                u(105.0, "mm"),
            ))
            .note("computed"),
    ]);
    let inf = infer(&prog, &with_palm());
    assert!(inf.fired("wide_palm"));
    assert!(inf.fired("thin_palm"));
    assert!(inf.fired("nested"));
    assert!(inf.fired("computed_index"));
    // Indexed by the slot it reads.
    let index = super::ir::index_by_name(&prog);
    assert!(index["hand.palm"].contains(&"wide_palm".to_string()));
    // A smaller first item: does not fire, and why-not gives the item's value.
    let narrow = input(&[(
        "hand",
        "palm",
        Value::list(vec![mm(75.0), mm(50.0), mm(100.0)]),
    )]);
    let inf = infer(&prog, &narrow);
    assert!(!inf.fired("wide_palm"));
    let fail = inf.trace.rule("wide_palm").unwrap().last_failure.clone();
    assert_eq!(
        fail.unwrap().detail.to_string(),
        "hand.palm[0] is 75 mm, needs > 80 mm"
    );
}

#[test]
fn a_bad_index_is_unknown_never_a_panic() {
    for (i, why) in [
        (
            n(3.0),
            "hand.palm[3] is not known: index 3 is past the end of a list of 3 items",
        ),
        (n(1e300), "is past the end of a list of 3 items"),
        (
            minus_one(),
            "hand.palm[-1] is not known: index -1 is negative",
        ),
        (
            n(0.5),
            "hand.palm[0.5] is not known: index 0.5 is not a whole number",
        ),
        (u(1.0, "mm"), "an index is a plain number, not a length"),
    ] {
        let prog = compile(vec![palm_rule(i)]);
        let inf = infer(&prog, &with_palm());
        assert!(!inf.fired("wide_palm"), "{why}");
        let fail = inf.trace.rule("wide_palm").unwrap().last_failure.clone();
        let text = fail.unwrap().detail.to_string();
        assert!(text.contains(why), "{text}");
        // Why-not on the node the rule supports says why.
        let wn = inf.why_not("t.power").unwrap().to_string();
        assert!(wn.contains(why), "{wn}");
    }
    // Unknown behaves as unknown: `unknown or true` holds.
    let prog = compile(vec![
        rule("either")
            .when(b(
                BinaryOp::Or,
                b(BinaryOp::Gt, index(p("hand.palm"), n(7.0)), u(1.0, "mm")),
                ex(ExprKind::Bool(true)),
            ))
            .note("either"),
    ]);
    assert!(infer(&prog, &with_palm()).fired("either"));
    // A list that is not known leaves the item unknown.
    let prog = compile(vec![palm_rule(n(0.0))]);
    let inf = infer(&prog, &input(&[("hand", "kind", sym("human"))]));
    let fail = inf.trace.rule("wide_palm").unwrap().last_failure.clone();
    assert_eq!(fail.unwrap().detail.to_string(), "hand.palm is not known");
}

fn minus_one() -> Expr {
    ex(ExprKind::Unary {
        op: UnaryOp::Neg,
        expr: Box::new(n(1.0)),
    })
}

#[test]
fn constant_indexes_fold_in_fact_libraries() {
    let t = taxonomies();
    let xs = list(vec![u(22.0, "mm"), u(38.0, "mm")]);
    assert_eq!(
        super::constant::constant(&index(xs.clone(), n(1.0)), &t).unwrap(),
        mm(38.0)
    );
    let err = super::constant::constant(&index(xs, n(2.0)), &t).unwrap_err();
    assert_eq!(err.message, "index 2 is past the end of a list of 2 items");
}

// ---------------------------------------------------------------------------------------------
// How facts print

#[test]
fn percent_slots_print_as_percentages_and_infer_the_same() {
    let prog = compile(vec![
        rule("keen")
            .when(b(BinaryOp::Ge, p("task.dexterity"), u(50.0, "%")))
            .derive("task.share", p("task.dexterity"))
            .suggest("t.precision", 0.5),
        rule("fine")
            .when(b(BinaryOp::Gt, p("task.dexterity"), u(75.0, "%")))
            .suggest("t.precision", 0.8),
        rule("loose")
            .when(b(BinaryOp::Gt, p("task.looseness"), n(0.7)))
            .suggest("t.power", 0.3),
    ]);
    let inp = input(&[
        ("task", "dexterity", Value::scalar(0.6)),
        ("task", "looseness", Value::scalar(0.6)),
    ]);
    let display = SlotDisplay::from_types([
        ("task", "dexterity", "percent"),
        ("task", "share", "percent"),
        ("task", "looseness", "dimensionless"),
    ]);
    let mut s = Session::new(&prog, &inp);
    s.set_display(Arc::new(display));
    let shown = s.finish(&(), &RunOptions::default()).unwrap();
    let plain = infer(&prog, &inp);

    // Printing only: the same firings, beliefs, facts and JSON.
    assert_eq!(
        serde_json::to_string(&shown).unwrap(),
        serde_json::to_string(&plain).unwrap()
    );
    assert_eq!(
        shown.fact("task.share").unwrap().value,
        Some(Value::scalar(0.6))
    );

    assert_eq!(shown.fact("task.dexterity").unwrap().text(), "60%");
    assert_eq!(shown.fact("task.share").unwrap().text(), "60%");
    assert_eq!(shown.fact("task.looseness").unwrap().text(), "0.6");
    assert_eq!(plain.fact("task.dexterity").unwrap().text(), "0.6");

    let keen = shown.trace.firings.first().unwrap();
    let text = render::firing_text(keen, "");
    assert!(text.contains("  task.dexterity = 60%  (given)"), "{text}");
    assert!(text.contains("  derive task.share = 60%\n"), "{text}");

    let failure = |inf: &Inference, rule: &str| {
        inf.trace
            .rule(rule)
            .and_then(|r| r.last_failure.clone())
            .unwrap()
    };
    // The literal is 75%: the actual value prints the same way, and nothing is repeated.
    assert_eq!(
        failure(&shown, "fine").detail.text(&shown.display),
        "task.dexterity is 60%, needs > 75%"
    );
    // A slot that is not `percent` prints plainly, and so does the rule's fraction.
    assert_eq!(
        failure(&shown, "loose").detail.text(&shown.display),
        "task.looseness is 0.6, needs > 0.7"
    );
    // Without the schema's types (or through Display), every value prints plainly.
    assert_eq!(
        failure(&plain, "fine").to_string(),
        failure(&shown, "fine").to_string()
    );
    assert!(
        failure(&plain, "fine")
            .to_string()
            .ends_with("task.dexterity is 0.6, needs > 75% (= 0.75)")
    );
    let wn = shown.why_not("t.power").unwrap().to_string();
    assert!(wn.contains("task.looseness is 0.6, needs > 0.7\n"), "{wn}");
}

#[test]
fn a_failed_comparison_prints_both_sides_as_its_fact_prints() {
    let display = SlotDisplay::from_types([("task", "dexterity", "percent")]);
    let cmp = |lhs: &str, rhs: &str, actual: f64, required: f64| {
        FailureDetail::Comparison {
            lhs: Name::from(lhs),
            op: ">",
            rhs: Name::from(rhs),
            actual: Value::scalar(actual),
            required: Value::scalar(required),
        }
        .text(&display)
    };
    let cases = [
        (
            ("task.dexterity", "70%", 0.6, 0.7),
            "task.dexterity is 60%, needs > 70%",
        ),
        // A rule that wrote the fraction, or a constant: the required value in the slot's form.
        (
            ("task.dexterity", "0.7", 0.6, 0.7),
            "task.dexterity is 60%, needs > 0.7 (= 70%)",
        ),
        (
            ("task.dexterity", "high_dexterity", 0.6, 0.125),
            "task.dexterity is 60%, needs > high_dexterity (= 12.5%)",
        ),
        // The fact on the right.
        (
            ("75%", "task.dexterity", 0.75, 0.6),
            "75% is 75%, needs > task.dexterity (= 60%)",
        ),
        // An expression of the fact is not the fact: plain.
        (
            ("task.dexterity * 2", "1", 1.2, 1.0),
            "task.dexterity * 2 is 1.2, needs > 1",
        ),
    ];
    for ((lhs, rhs, actual, required), want) in cases {
        assert_eq!(cmp(lhs, rhs, actual, required), want);
    }
    let membership = FailureDetail::Membership {
        lhs: Name::from("task.dexterity"),
        rhs: Name::from("30% .. 50%"),
        actual: Value::scalar(0.6),
        allowed: Value::range(Value::scalar(0.3), Value::scalar(0.5)),
    };
    assert_eq!(
        membership.text(&display),
        "task.dexterity is 60%, not in 30% .. 50%"
    );
    let either = FailureDetail::NoneHolds {
        parts: vec![
            FailureDetail::Comparison {
                lhs: Name::from("task.dexterity"),
                op: ">=",
                rhs: Name::from("70%"),
                actual: Value::scalar(0.6),
                required: Value::scalar(0.7),
            },
            membership,
        ],
    };
    assert_eq!(
        either.text(&display),
        "task.dexterity is 60%, needs >= 70%; and task.dexterity is 60%, not in 30% .. 50%"
    );
}

#[test]
fn probabilities_are_the_softmax_of_the_eligible_beliefs() {
    let inf = explained();
    assert_eq!(inf.belief_sharpness, super::run::DEFAULT_BELIEF_SHARPNESS);
    let k = inf.belief_sharpness;
    let eligible: Vec<&super::RankedGrasp> = inf.ranked.iter().filter(|g| g.eligible).collect();
    let z: f64 = eligible.iter().map(|g| (k * g.belief).exp()).sum();
    for g in &inf.ranked {
        let want = if g.eligible {
            (k * g.belief).exp() / z
        } else {
            0.0
        };
        assert!((g.probability - want).abs() < 1e-12, "{}", g.node);
    }
    let total: f64 = inf.ranked.iter().map(|g| g.probability).sum();
    assert!((total - 1.0).abs() < 1e-12);
    // Medium wrap 0.8, large diameter 0.2, power sphere 0: e^3.2 / (e^3.2 + e^0.8 + 1).
    let top = inf.chosen.as_ref().unwrap();
    let closed = 3.2f64.exp() / (3.2f64.exp() + 0.8f64.exp() + 1.0);
    assert!((top.probability - closed).abs() < 1e-12);
    assert!(
        eligible
            .windows(2)
            .all(|w| w[0].probability >= w[1].probability)
    );
}
