//! Round trips: generated syntax trees printed and parsed back give the same tree; the formatter
//! is idempotent and keeps meaning and comments, on generated files and on every file shipped.

use prehensile::dsl::ast::*;
use prehensile::dsl::format::{format_source, print_file};
use prehensile::dsl::parse;
use prehensile::dsl::source::FileId;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Generators. They produce only trees the parser can produce: names are not keywords, numbers are
// finite and not negative (a minus is a unary operator), a member access never has a plain path as
// its base unless parenthesized (which the printer does), and so on.

fn id(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: Span::DUMMY,
    }
}

fn name() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "a", "b", "x1", "_y", "pairs", "low", "cylinder", "gripper", "obj_size", "thumb", "under",
    ])
    .prop_map(str::to_string)
}

/// Any word, keywords included (property keys, slot names, segments after a dot).
fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        name(),
        prop::sample::select(vec![
            "material", "node", "end", "mass", "width", "in", "rule"
        ])
        .prop_map(str::to_string),
    ]
}

/// A property key, slot name or material: any word but an operator.
fn key() -> impl Strategy<Value = String> {
    word().prop_filter("operator words", |w| {
        !matches!(w.as_str(), "in" | "and" | "or" | "not")
    })
}

fn path_head() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => name(),
        1 => prop::sample::select(vec!["object", "task", "hand", "scene", "node", "planner"])
            .prop_map(str::to_string),
    ]
}

fn path() -> impl Strategy<Value = Path> {
    (path_head(), prop::collection::vec(word(), 0..3)).prop_map(|(h, rest)| Path {
        segments: std::iter::once(id(&h))
            .chain(rest.iter().map(|s| id(s)))
            .collect(),
        span: Span::DUMMY,
    })
}

/// A node reference: `t.node` or `t#3`.
fn node_ref() -> impl Strategy<Value = Path> {
    (
        name(),
        prop_oneof![word(), (0u32..200).prop_map(|n| format!("#{n}"))],
    )
        .prop_map(|(t, n)| Path {
            segments: vec![id(&t), id(&n)],
            span: Span::DUMMY,
        })
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(vec![
            0.0,
            1.0,
            2.5,
            0.1,
            1e-7,
            1e20,
            123456.789,
            0.3 + 0.6,
            1e300
        ]),
        0.0f64..1e6,
        (0u32..100_000).prop_map(f64::from),
    ]
}

fn unit() -> impl Strategy<Value = UnitExpr> {
    prop::collection::vec(
        (
            prop::sample::select(vec![
                "mm", "m", "kg", "s", "N", "deg", "%", "mmm", "inch", "gn",
            ]),
            -3i8..=3,
        ),
        1..4,
    )
    .prop_map(|terms| UnitExpr {
        terms: terms
            .into_iter()
            .map(|(s, e)| UnitTerm {
                symbol: s.to_string(),
                exponent: e,
                span: Span::DUMMY,
            })
            .collect(),
        span: Span::DUMMY,
    })
}

fn e(kind: ExprKind) -> Expr {
    Expr {
        kind,
        span: Span::DUMMY,
    }
}

fn binop() -> impl Strategy<Value = BinaryOp> {
    prop::sample::select(vec![
        BinaryOp::Or,
        BinaryOp::And,
        BinaryOp::Eq,
        BinaryOp::Ne,
        BinaryOp::Lt,
        BinaryOp::Le,
        BinaryOp::Gt,
        BinaryOp::Ge,
        BinaryOp::In,
        BinaryOp::Add,
        BinaryOp::Sub,
        BinaryOp::Mul,
        BinaryOp::Div,
    ])
}

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        (number(), prop::option::of(unit()))
            .prop_map(|(value, unit)| e(ExprKind::Number { value, unit })),
        "[a-z {}é\"\\\\\t\n]{0,8}".prop_map(|s| e(ExprKind::Str(s))),
        any::<bool>().prop_map(|b| e(ExprKind::Bool(b))),
        path().prop_map(|p| e(ExprKind::Path(p))),
        node_ref().prop_map(|p| e(ExprKind::Path(p))),
    ]
}

fn expr() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(5, 40, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(|xs| e(ExprKind::List(xs))),
            (inner.clone(), inner.clone()).prop_map(|(lo, hi)| e(ExprKind::Range {
                lo: Box::new(lo),
                hi: Box::new(hi)
            })),
            (
                prop::sample::select(vec![UnaryOp::Neg, UnaryOp::Not]),
                inner.clone()
            )
                .prop_map(|(op, x)| e(ExprKind::Unary {
                    op,
                    expr: Box::new(x)
                })),
            (binop(), inner.clone(), inner.clone()).prop_map(|(op, l, r)| e(ExprKind::Binary {
                op,
                lhs: Box::new(l),
                rhs: Box::new(r)
            })),
            (
                name(),
                prop::collection::vec((prop::option::of(name()), inner.clone()), 0..3)
            )
                .prop_map(|(f, args)| e(ExprKind::Call {
                    func: id(&f),
                    args: args
                        .into_iter()
                        .map(|(n, v)| Arg {
                            name: n.map(|n| id(&n)),
                            value: v,
                            span: Span::DUMMY,
                        })
                        .collect(),
                })),
            (inner.clone(), word()).prop_map(|(b, f)| e(ExprKind::Member {
                base: Box::new(b),
                field: id(&f)
            })),
            // Any argument: the parser accepts what the checker then rejects.
            inner.clone().prop_map(|x| e(ExprKind::Known(Box::new(x)))),
            (inner.clone(), inner).prop_map(|(b, i)| e(ExprKind::Index {
                base: Box::new(b),
                index: Box::new(i)
            })),
        ]
    })
}

fn strlit() -> impl Strategy<Value = StrLit> {
    "[A-Za-z0-9 ,.()'{}\"\\\\]{0,12}".prop_map(|value| StrLit {
        value,
        span: Span::DUMMY,
    })
}

const KEY_WORDS: [&str; 7] = [
    "mesh", "scale", "shape", "mass", "material", "density", "pose",
];

fn property() -> impl Strategy<Value = Property> {
    prop_oneof![
        (key(), expr()).prop_map(|(k, v)| Property {
            key: id(&k),
            label: None,
            value: v,
            colon: true,
            span: Span::DUMMY,
        }),
        (key(), name(), expr()).prop_map(|(k, l, v)| Property {
            key: id(&k),
            label: Some(id(&l)),
            value: v,
            colon: true,
            span: Span::DUMMY,
        }),
        (prop::sample::select(KEY_WORDS.to_vec()), expr()).prop_map(|(k, v)| Property {
            key: id(k),
            label: None,
            value: v,
            colon: false,
            span: Span::DUMMY,
        }),
    ]
}

fn node_decl(top: bool) -> impl Strategy<Value = NodeDecl> {
    let leaf = (
        any::<bool>(),
        word(),
        prop::option::of(0u32..150),
        prop::option::of(strlit()),
        prop::collection::vec(property(), 0..3),
    )
        .prop_map(|(g, n, num, label, props)| NodeDecl {
            keyword: if g {
                NodeKeyword::Grasp
            } else {
                NodeKeyword::Node
            },
            name: id(&n),
            under: None,
            number: num.map(|x| (x, Span::DUMMY)),
            label,
            props,
            children: Vec::new(),
            span: Span::DUMMY,
        });
    let tree = leaf.prop_recursive(2, 8, 3, |inner| {
        (inner.clone(), prop::collection::vec(inner, 0..3)).prop_map(|(mut n, kids)| {
            n.children = kids;
            n
        })
    });
    (tree, prop::option::of(node_ref())).prop_map(move |(mut n, under)| {
        if top {
            n.under = under;
        }
        n
    })
}

fn condition() -> impl Strategy<Value = Condition> {
    prop_oneof![
        expr().prop_map(Condition::Test),
        (name(), expr()).prop_map(|(n, v)| Condition::Bind {
            name: id(&n),
            value: v,
            span: Span::DUMMY,
        }),
        (
            any::<bool>(),
            prop::sample::select(vec!["obstacle", "support", "material"]),
            prop::option::of(name()),
            prop::option::of(expr())
        )
            .prop_map(|(neg, k, b, f)| Condition::Exists(ExistsCond {
                negated: neg,
                kind: id(k),
                binding: b.map(|b| id(&b)),
                filter: f,
                span: Span::DUMMY,
            })),
    ]
}

fn action() -> impl Strategy<Value = Action> {
    prop_oneof![
        (path(), expr()).prop_map(|(t, v)| Action::Derive {
            target: t,
            value: v,
            span: Span::DUMMY
        }),
        (path(), expr()).prop_map(|(t, v)| Action::Set {
            target: t,
            value: v,
            span: Span::DUMMY
        }),
        (node_ref(), expr()).prop_map(|(n, cf)| Action::Suggest {
            node: n,
            cf,
            span: Span::DUMMY
        }),
        node_ref().prop_map(|n| Action::RuleOut {
            node: n,
            span: Span::DUMMY
        }),
        strlit().prop_map(|t| Action::Note {
            text: t,
            span: Span::DUMMY
        }),
    ]
}

fn entity() -> impl Strategy<Value = EntityDecl> {
    (
        prop::sample::select(vec![
            EntityKind::Object,
            EntityKind::Task,
            EntityKind::Hand,
            EntityKind::Scene,
            EntityKind::Material,
        ]),
        name(),
        prop::option::of(strlit()),
        prop::option::of(prop::collection::vec(property(), 0..4)),
    )
        .prop_map(|(kind, n, doc, body)| EntityDecl {
            kind,
            name: id(&n),
            doc,
            body,
            span: Span::DUMMY,
        })
}

fn expect() -> impl Strategy<Value = Expect> {
    let kind = prop_oneof![
        node_ref().prop_map(ExpectKind::Grasp),
        ((0u32..10), node_ref()).prop_map(|(k, n)| ExpectKind::TopK {
            k: (k, Span::DUMMY),
            node: n
        }),
        (name(), any::<bool>()).prop_map(|(r, neg)| ExpectKind::Fired {
            rule: id(&r),
            negated: neg
        }),
        (node_ref(), expr()).prop_map(|(n, r)| ExpectKind::Belief { node: n, range: r }),
        (node_ref(), any::<bool>()).prop_map(|(n, neg)| ExpectKind::Excluded {
            node: n,
            negated: neg
        }),
        strlit().prop_map(|t| ExpectKind::Mentions { text: t }),
        (node_ref(), strlit()).prop_map(|(n, t)| ExpectKind::WhyNotMentions { node: n, text: t }),
        expr().prop_map(ExpectKind::Fact),
        name().prop_map(|n| ExpectKind::Status(id(&n))),
    ];
    kind.prop_map(|kind| Expect {
        kind,
        span: Span::DUMMY,
    })
}

fn item() -> impl Strategy<Value = Item> {
    prop_oneof![
        (
            name(),
            prop::option::of(strlit()),
            prop::collection::vec(node_decl(true), 0..3)
        )
            .prop_map(|(n, doc, nodes)| Item::Taxonomy(TaxonomyDecl {
                name: id(&n),
                doc,
                nodes,
                span: Span::DUMMY
            })),
        (
            name(),
            prop::option::of(strlit()),
            prop::option::of(-100i64..100),
            prop::collection::vec(condition(), 0..4),
            prop::collection::vec(action(), 0..4)
        )
            .prop_map(|(n, r, s, conditions, actions)| Item::Rule(RuleDecl {
                name: id(&n),
                rationale: r,
                salience: s.map(|s| (s, Span::DUMMY)),
                conditions,
                actions,
                span: Span::DUMMY
            })),
        entity().prop_map(Item::Entity),
        (
            word(),
            prop::option::of(strlit()),
            prop::collection::vec((key(), expr(), prop::option::of(strlit())), 0..3)
        )
            .prop_map(|(k, doc, slots)| Item::Slots(SlotsDecl {
                kind: id(&k),
                doc,
                slots: slots
                    .into_iter()
                    .map(|(n, ty, d)| SlotDecl {
                        name: id(&n),
                        ty,
                        doc: d,
                        span: Span::DUMMY
                    })
                    .collect(),
                span: Span::DUMMY
            })),
        (
            name(),
            prop::option::of(strlit()),
            prop::collection::vec((key(), word(), expr()), 0..3)
        )
            .prop_map(|(n, doc, pairs)| Item::Friction(FrictionDecl {
                name: id(&n),
                doc,
                pairs: pairs
                    .into_iter()
                    .map(|(a, b, mu)| FrictionPair {
                        a: id(&a),
                        b: id(&b),
                        mu,
                        span: Span::DUMMY
                    })
                    .collect(),
                span: Span::DUMMY
            })),
        (
            strlit(),
            prop::collection::vec(entity(), 0..3),
            prop::collection::vec(expect(), 0..4)
        )
            .prop_map(|(n, entities, expects)| Item::Case(CaseDecl {
                name: n,
                entities,
                expects,
                span: Span::DUMMY
            })),
    ]
}

fn file() -> impl Strategy<Value = SourceFile> {
    prop::collection::vec(item(), 0..4).prop_map(|items| SourceFile {
        items,
        comments: Vec::new(),
        span: Span::DUMMY,
    })
}

fn reparse(text: &str) -> SourceFile {
    let p = parse(FileId(0), text);
    let errors: Vec<&str> = p
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.as_str())
        .collect();
    assert!(errors.is_empty(), "errors {errors:?} in\n{text}");
    let mut ast = p.ast;
    ast.strip_spans();
    ast
}

/// Puts comments between the lines of a text, at varying places, to test that the formatter
/// keeps them.
fn with_comments(text: &str, seed: u64) -> String {
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let r = (seed.wrapping_mul(2654435761).wrapping_add(i as u64 * 40503)) % 7;
        match r {
            0 => out.push_str(&format!("// lead {i}\n{line}\n")),
            1 if !line.trim().is_empty() => out.push_str(&format!("{line} // trail {i}\n")),
            2 => out.push_str(&format!("/* block {i} */ {line}\n")),
            3 => out.push_str(&format!("{line}\n\n")),
            _ => out.push_str(&format!("{line}\n")),
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn print_then_parse_gives_the_same_tree(f in file()) {
        let text = print_file(&f);
        let back = reparse(&text);
        prop_assert_eq!(&back, &f, "printed:\n{}", text);
    }

    #[test]
    fn formatting_is_idempotent_and_keeps_meaning(f in file(), seed in any::<u64>()) {
        let text = with_comments(&print_file(&f), seed);
        let before = parse(FileId(0), &text);
        // Comments placed before a statement's continuation can make text invalid (a line
        // comment swallowing the rest of a line); only valid texts say anything here.
        prop_assume!(!before.has_errors());
        let once = format_source(&text).map_err(|d| TestCaseError::fail(format!("{d:?}\n{text}")))?;
        let twice = format_source(&once).map_err(|d| TestCaseError::fail(format!("{d:?}")))?;
        prop_assert_eq!(&once, &twice);
        let mut a = before.ast.clone();
        a.strip_spans();
        prop_assert_eq!(reparse(&once), a);
        let kept: Vec<String> = parse(FileId(0), &once).ast.comments.iter().map(|c| c.text.trim_end().to_string()).collect();
        let orig: Vec<String> = before.ast.comments.iter().map(|c| c.text.trim_end().to_string()).collect();
        prop_assert_eq!(kept, orig);
    }

    #[test]
    fn numbers_print_back_exactly(v in prop::num::f64::POSITIVE | prop::num::f64::ZERO) {
        let s = prehensile::dsl::format::number(v);
        prop_assert_eq!(s.parse::<f64>().ok(), Some(v));
        let text = format!("rule r \"x\" when x > {s} then end");
        let f = reparse(&text);
        let Item::Rule(r) = &f.items[0] else { panic!("not a rule") };
        let Condition::Test(Expr { kind: ExprKind::Binary { rhs, .. }, .. }) = &r.conditions[0] else {
            panic!("not a comparison")
        };
        prop_assert_eq!(&rhs.kind, &ExprKind::Number { value: v, unit: None });
    }
}

/// Every file shipped (knowledge base, examples, the test corpus) is a fixed point of the
/// formatter, or becomes one after one pass, without losing meaning or comments.
#[test]
fn shipped_files_format_stably() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [
        "rules",
        "taxonomy",
        "tests/cases",
        "examples",
        "tests/data/good",
    ] {
        if let Ok(found) = prehensile::dsl::workspace::collect_files(&[root.join(dir)]) {
            files.extend(found);
        }
    }
    assert!(!files.is_empty());
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let once = format_source(&text).unwrap_or_else(|d| panic!("{}: {d:?}", path.display()));
        let twice = format_source(&once).unwrap();
        assert_eq!(once, twice, "{}", path.display());
        let mut a = parse(FileId(0), &text).ast;
        let mut b = parse(FileId(0), &once).ast;
        assert_eq!(a.comments.len(), b.comments.len(), "{}", path.display());
        a.strip_spans();
        b.strip_spans();
        assert_eq!(a, b, "{}", path.display());
    }
}
