//! The checker: files checked together, name resolution, types and dimensions, calls against
//! hand-built builtin registries, and the symbol table it exports.

use prehensile::dsl::ast::NodeKeyword;
use prehensile::dsl::check::{CheckEnv, CheckInput, Symbols, analyze};
use prehensile::dsl::diagnostic::{Diagnostic, code, render_plain};
use prehensile::dsl::parse;
use prehensile::dsl::source::{FileId, FileKind, SourceMap};
use prehensile::dsl::types::{BuiltinSig, ParamSig, Ty};
use prehensile::units::Dim;

fn check(files: &[(&str, &str)], env: &CheckEnv) -> (SourceMap, Vec<Diagnostic>, Symbols) {
    let mut map = SourceMap::new();
    let ids: Vec<FileId> = files.iter().map(|(n, t)| map.add(*n, *t)).collect();
    let parsed: Vec<_> = ids.iter().map(|&id| parse(id, map.text(id))).collect();
    let mut diags: Vec<Diagnostic> = parsed.iter().flat_map(|p| p.diagnostics.clone()).collect();
    let inputs: Vec<CheckInput<'_>> = ids
        .iter()
        .zip(&parsed)
        .map(|(&id, p)| CheckInput {
            file: id,
            kind: FileKind::from_name(map.name(id)),
            ast: &p.ast,
        })
        .collect();
    let a = analyze(&inputs, env);
    diags.extend(a.diagnostics);
    (map, diags, a.symbols)
}

fn codes(files: &[(&str, &str)], env: &CheckEnv) -> Vec<&'static str> {
    check(files, env).1.iter().map(|d| d.code).collect()
}

const TAX: &str = r#"
taxonomy t "A test taxonomy (test)" {
  node root {
    node power {
      grasp wrap #1
      grasp disk #10
    }
    node precision {
      grasp pinch #9
    }
  }
}
taxonomy t {
  node extra under t.power {
    grasp hook #15
  }
}
"#;

const SLOTS: &str = r#"
slots object {
  mass: mass
  width: length
  shape_class: one_of(box, cylinder, sphere)
  fragile: bool
}
slots task {
  force: one_of(low, high)
  dexterity: percent
}
slots hand {
  kind: symbol
  opening: range(length)
  realises: list(node)
}
hand jaw "A jaw (test)" {
  kind: parallel_jaw
  opening: 0 mm .. 85 mm
  realises: [t.pinch, t#10]
}
material wood { density: 550 kg/m^3 }
"#;

fn p(name: &str, ty: Ty, required: bool) -> ParamSig {
    ParamSig {
        name: name.into(),
        ty,
        required,
    }
}

fn registry() -> CheckEnv {
    let face = Ty::Record(vec![
        ("width".into(), Ty::Quantity(Dim::LENGTH)),
        ("angle".into(), Ty::Quantity(Dim::ANGLE)),
    ]);
    CheckEnv::with_builtins(vec![
        BuiltinSig {
            name: "face_pairs".into(),
            params: vec![
                p("object", Ty::Entity("object".into()), true),
                p("max_width", Ty::Quantity(Dim::LENGTH), false),
                p("max_angle", Ty::Quantity(Dim::ANGLE), false),
            ],
            variadic: None,
            returns: Ty::List(Box::new(face.clone())),
            doc: String::new(),
        },
        BuiltinSig {
            name: "best".into(),
            params: vec![p("pairs", Ty::List(Box::new(face.clone())), true)],
            variadic: None,
            returns: face,
            doc: String::new(),
        },
        BuiltinSig {
            name: "count".into(),
            params: vec![p("items", Ty::List(Box::new(Ty::Any)), true)],
            variadic: None,
            returns: Ty::Quantity(Dim::DIMENSIONLESS),
            doc: String::new(),
        },
        BuiltinSig {
            name: "max".into(),
            params: vec![p("a", Ty::Any, true)],
            variadic: Some(Ty::Any),
            returns: Ty::SameAsArg(0),
            doc: String::new(),
        },
    ])
}

fn rule(body: &str) -> String {
    format!("rule r \"A test rule (test).\"\nwhen\n{body}\nthen\n  suggest t.power cf 0.5\nend\n")
}

fn rule_codes(body: &str, env: &CheckEnv) -> Vec<&'static str> {
    let r = rule(body);
    codes(&[("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", &r)], env)
}

#[test]
fn files_are_checked_together() {
    let r = rule("  object.mass > 2 kg");
    assert!(
        codes(
            &[("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", &r)],
            &CheckEnv::new()
        )
        .is_empty()
    );
    // Without the taxonomy file, `t.power` is unknown, and so are the hand's `t.pinch, t#10`.
    assert_eq!(
        codes(&[("s.facts", SLOTS), ("r.rules", &r)], &CheckEnv::new()),
        vec![
            code::UNKNOWN_NAME,
            code::UNKNOWN_NAME,
            code::UNKNOWN_TAXONOMY
        ]
    );
    // Without the schema, slots are not checked.
    let r = rule("  object.anything > 2 kg");
    assert!(codes(&[("a.tax", TAX), ("r.rules", &r)], &CheckEnv::new()).is_empty());
}

#[test]
fn the_symbol_table_holds_the_merged_taxonomy() {
    let (_, diags, sy) = check(&[("a.tax", TAX), ("s.facts", SLOTS)], &CheckEnv::new());
    assert!(diags.is_empty());
    let t = &sy.taxonomies["t"];
    assert_eq!(t.roots, ["root"]);
    assert_eq!(t.nodes["power"].children, ["wrap", "disk", "extra"]);
    assert_eq!(t.nodes["extra"].parent.as_deref(), Some("power"));
    assert_eq!(t.nodes["hook"].keyword, NodeKeyword::Grasp);
    assert_eq!(t.by_number[&15], "hook");
    assert_eq!(t.depth("hook"), Some(3));
    assert!(t.is_ancestor_or_self("power", "hook"));
    assert!(!t.is_ancestor_or_self("precision", "hook"));
    // Declaration order across blocks.
    assert!(t.nodes["pinch"].order < t.nodes["extra"].order);
    assert_eq!(sy.hands.keys().collect::<Vec<_>>(), ["jaw"]);
    assert_eq!(sy.materials.keys().collect::<Vec<_>>(), ["wood"]);
    assert_eq!(sy.slots["object"]["mass"].ty, Ty::Quantity(Dim::MASS));
    assert_eq!(
        sy.slots["hand"]["opening"].ty,
        Ty::Range(Box::new(Ty::Quantity(Dim::LENGTH)))
    );
}

#[test]
fn derived_slots_are_declared_by_their_rule() {
    let derive = "rule d \"Derives (test).\"\nwhen\n  object.mass > 1 kg\nthen\n  derive object.heavy = true\nend\n";
    let use_it = rule("  object.heavy");
    let (map, diags, sy) = check(
        &[
            ("a.tax", TAX),
            ("s.facts", SLOTS),
            ("d.rules", derive),
            ("u.rules", &use_it),
        ],
        &CheckEnv::new(),
    );
    assert!(diags.is_empty(), "{}", render_plain(&diags, &map));
    let heavy = &sy.slots["object"]["heavy"];
    assert_eq!(heavy.derived_by, ["d"]);
    assert!(!heavy.declared);
    assert_eq!(heavy.ty, Ty::Bool);
    // A derived value must fit a declared slot.
    let wrong = "rule w \"Wrong (test).\"\nwhen\n  object.fragile\nthen\n  derive object.width = 3 kg\nend\n";
    assert_eq!(
        codes(
            &[("a.tax", TAX), ("s.facts", SLOTS), ("w.rules", wrong)],
            &CheckEnv::new()
        ),
        vec![code::DIMENSION]
    );
}

#[test]
fn calls_are_checked_against_the_registry() {
    let env = registry();
    // Named and positional arguments, record fields through a call result.
    assert!(rule_codes(
        "  pairs = face_pairs(object, max_width: 85 mm, max_angle: 2 deg)\n  count(pairs) > 0\n  best(pairs).width < 40 mm",
        &env
    )
    .is_empty());
    assert_eq!(
        rule_codes("  count(face_pairs(object, max_widht: 8 mm)) > 0", &env),
        vec![code::ARGUMENTS]
    );
    assert_eq!(
        rule_codes("  count(face_pairs(max_width: 8 mm)) > 0", &env),
        vec![code::ARGUMENTS]
    );
    assert_eq!(
        rule_codes(
            "  count(face_pairs(object, max_width: 8 mm, max_width: 9 mm)) > 0",
            &env
        ),
        vec![code::ARGUMENTS]
    );
    assert_eq!(
        rule_codes("  count(face_pairs(max_width: 8 mm, object)) > 0", &env),
        vec![code::ARGUMENTS, code::ARGUMENTS]
    );
    assert_eq!(
        rule_codes("  count(face_pairs(object, 8 kg)) > 0", &env),
        vec![code::DIMENSION]
    );
    assert_eq!(
        rule_codes("  best(face_pairs(object)).widht > 1 mm", &env),
        vec![code::UNKNOWN_SLOT]
    );
    assert_eq!(
        rule_codes("  best(face_pairs(object)).width > 1 kg", &env),
        vec![code::DIMENSION]
    );
    // `max` returns its first argument's type, and takes any number of arguments.
    assert!(rule_codes("  max(object.width, 3 mm, 4 mm) > 1 mm", &env).is_empty());
    assert_eq!(
        rule_codes("  max(object.width, 3 mm) > 1 kg", &env),
        vec![code::DIMENSION]
    );
    assert_eq!(
        rule_codes("  fase_pairs(object)", &env),
        vec![code::UNKNOWN_BUILTIN]
    );
    // With no registry, unknown functions are accepted and their results not typed.
    assert!(rule_codes("  fase_pairs(object) > 1 kg", &CheckEnv::new()).is_empty());
}

#[test]
fn dimensions_and_types() {
    let env = CheckEnv::new();
    assert!(
        rule_codes("  object.mass > 0", &env).is_empty(),
        "a bare 0 matches any dimension"
    );
    assert_eq!(rule_codes("  object.mass > 1", &env), vec![code::DIMENSION]);
    assert!(rule_codes("  object.width * 2 / 1 s > 3 m/s", &env).is_empty());
    assert_eq!(
        rule_codes("  object.width * object.width > 3 mm", &env),
        vec![code::DIMENSION]
    );
    assert!(rule_codes("  object.width * object.width > 3 mm^2", &env).is_empty());
    assert!(rule_codes("  task.dexterity > 75%", &env).is_empty());
    assert!(rule_codes("  task.dexterity > 0.75", &env).is_empty());
    assert!(rule_codes("  object.width in hand.opening", &env).is_empty());
    assert_eq!(
        rule_codes("  object.mass in hand.opening", &env),
        vec![code::DIMENSION]
    );
    assert!(rule_codes("  t.pinch in hand.realises", &env).is_empty());
    assert!(rule_codes("  object.shape_class in [box, sphere]", &env).is_empty());
    assert_eq!(
        rule_codes("  object.shape_class in [box, spere]", &env),
        vec![code::NOT_ONE_OF]
    );
    assert_eq!(
        rule_codes("  object.fragile and object.mass", &env),
        vec![code::TYPE]
    );
    assert_eq!(rule_codes("  not object.width", &env), vec![code::TYPE]);
    assert_eq!(rule_codes("  object.fragile > 1", &env), vec![code::TYPE]);
    assert_eq!(rule_codes("  object.mass > NaN", &env), vec![code::TYPE]);
    assert_eq!(
        rule_codes("  [1 mm, 2 kg] == [3 mm]", &env),
        vec![code::DIMENSION]
    );
    assert_eq!(
        rule_codes("  object.fragile == 3 mm", &env),
        vec![code::TYPE]
    );
}

#[test]
fn names_and_scopes() {
    let env = CheckEnv::new();
    // A binding is usable after it is bound.
    assert!(rule_codes("  w = object.width\n  w > 1 mm", &env).is_empty());
    assert_eq!(
        rule_codes("  w = object.width\n  w > 1 kg", &env),
        vec![code::DIMENSION]
    );
    // An `exists` binding names the entity inside its `where` only.
    assert!(rule_codes("  exists obstacle o where o.height > 1 mm", &env).is_empty());
    assert_eq!(
        rule_codes(
            "  exists obstacle o where o.height > 1 mm\n  o.height > 1 mm",
            &env
        ),
        vec![code::UNKNOWN_NAME]
    );
    // A binding cannot take an entity's, a taxonomy's or another binding's name.
    assert_eq!(rule_codes("  t = 1\n  t > 0", &env), vec![code::DUPLICATE]);
    assert_eq!(
        rule_codes("  w = 1\n  w = 2\n  w > 0", &env),
        vec![code::UNUSED_BINDING, code::DUPLICATE]
    );
    assert_eq!(rule_codes("  t > 1", &env), vec![code::WRONG_PLACE]);
    assert_eq!(
        rule_codes("  t.power.x == t.power", &env),
        vec![code::WRONG_PLACE]
    );
    assert!(rule_codes("  planner.anything > 1", &env).is_empty());
}

#[test]
fn note_interpolations_are_checked_at_their_span() {
    let r = "rule n \"Notes (test).\"\nwhen\n  object.fragile\nthen\n  note \"mass {object.mas} ok\"\nend\n";
    let (map, diags, _) = check(
        &[("a.tax", TAX), ("s.facts", SLOTS), ("n.rules", r)],
        &CheckEnv::new(),
    );
    assert_eq!(diags.len(), 1, "{}", render_plain(&diags, &map));
    let span = diags[0].primary().unwrap().span;
    assert_eq!(&r[span.start..span.end], "object.mas");
    assert_eq!(diags[0].notes[0], "did you mean `mass`?");
}

#[test]
fn problems_and_cases() {
    let env = CheckEnv::new();
    let files = |text: &'static str, name: &'static str| {
        codes(&[("a.tax", TAX), ("s.facts", SLOTS), (name, text)], &env)
    };
    assert!(
        files(
            "object o { mass 1 kg }\ntask x { force: low }\nhand jaw\n",
            "p.grasp"
        )
        .is_empty()
    );
    // A problem may define its hand inline; defining and naming it again is a duplicate.
    assert!(
        files(
            "object o { mass 1 kg }\nhand mine { kind: human }\n",
            "p.grasp"
        )
        .is_empty()
    );
    assert_eq!(
        files("hand mine { kind: human }\nhand mine\n", "p.grasp"),
        vec![code::DUPLICATE]
    );
    assert_eq!(files("hand jow\n", "p.grasp"), vec![code::UNKNOWN_HAND]);
    assert_eq!(files("object o\n", "p.grasp"), vec![code::WRONG_PLACE]);
    assert_eq!(
        files("object o { material wod }\n", "p.grasp"),
        vec![code::UNKNOWN_MATERIAL]
    );
    assert_eq!(
        files("task x { force: hig }\n", "p.grasp"),
        vec![code::NOT_ONE_OF]
    );
    assert_eq!(
        files("task x { forse: low }\n", "p.grasp"),
        vec![code::UNKNOWN_SLOT]
    );
    assert_eq!(
        files("task x { dexterity: 40 mm }\n", "p.grasp"),
        vec![code::DIMENSION]
    );
    // Keyword keys are never unknown slots.
    assert!(
        files(
            "object o { mesh \"m.obj\"  scale 1 mm  pose [0, 0, 0] }\n",
            "p.grasp"
        )
        .is_empty()
    );
    let case = "case \"c\" {\n  object o { mass 1 kg }\n  hand jaw\n  expect grasp t.pinch\n  expect belief t.disk in 0.5 .. 1\n  expect fact object.mass > 1 kg\n}\n";
    assert!(files(case, "c.case").is_empty());
    let case = "case \"c\" {\n  expect belief t.disk in 1 mm .. 2 mm\n  expect fact object.mass\n  expect fired nothing\n}\n";
    assert_eq!(
        files(case, "c.case"),
        vec![code::TYPE, code::TYPE, code::UNKNOWN_RULE]
    );
    // Case names are unique across files.
    assert_eq!(
        codes(
            &[
                ("a.case", "case \"same\" {}\n"),
                ("b.case", "case \"same\" {}\n")
            ],
            &env
        ),
        vec![code::DUPLICATE]
    );
}

#[test]
fn library_duplicates_and_friction() {
    let env = CheckEnv::new();
    let lib = "hand jaw { kind: x }\n";
    assert_eq!(
        codes(
            &[("a.tax", TAX), ("s.facts", SLOTS), ("more.facts", lib)],
            &env
        ),
        vec![code::DUPLICATE]
    );
    let fr = "friction f {\n  wood, rubber: 0.5\n  rubber, wood: 0.6\n  a, b: 1 mm\n}\n";
    assert_eq!(
        codes(&[("f.facts", fr)], &env),
        vec![code::DUPLICATE, code::DIMENSION]
    );
}

#[test]
fn items_out_of_place_warn() {
    let env = CheckEnv::new();
    let cases = [
        ("x.tax", "rule r \"x (test)\" when a then end\n"),
        ("x.rules", "taxonomy q {}\n"),
        ("x.facts", "object o {}\n"),
        ("x.grasp", "slots object {}\n"),
        ("x.case", "hand h {}\n"),
    ];
    for (name, text) in cases {
        let c = codes(&[(name, text)], &env);
        assert!(c.contains(&code::MISPLACED_ITEM), "{name}: {c:?}");
    }
    assert!(codes(&[("x.txt", "object o {}\n")], &env).is_empty());
}

#[test]
fn taxonomy_structure_errors() {
    let env = CheckEnv::new();
    let t = |extra: &'static str| codes(&[("a.tax", TAX), ("b.tax", extra)], &env);
    assert_eq!(
        t("taxonomy t { node x under t.nowhere }"),
        vec![code::UNKNOWN_PARENT]
    );
    assert_eq!(
        t("taxonomy t { node x under q.power }"),
        vec![code::WRONG_PLACE]
    );
    assert_eq!(t("taxonomy t { node x under t.x }"), vec![code::CYCLE]);
    assert_eq!(
        t(
            "taxonomy t { node x under t.y }\ntaxonomy t { node y under t.z }\ntaxonomy t { node z under t.x }"
        ),
        vec![code::CYCLE]
    );
    // Attaching under a descendant is a cycle too.
    assert_eq!(
        t("taxonomy t { node x under t.y { node y } }"),
        vec![code::CYCLE]
    );
    assert_eq!(
        t("taxonomy t { node x under t.power { grasp wrap } }"),
        vec![code::DUPLICATE]
    );
    assert_eq!(
        t("taxonomy t { node x under t.power { grasp y #1 } }"),
        vec![code::DUPLICATE]
    );
    assert_eq!(
        t("taxonomy t { node x under t.power { grasp y #0 } }"),
        vec![code::NODE_NUMBER_RANGE]
    );
    assert_eq!(
        t("taxonomy t { node x under t#77 }"),
        vec![code::UNKNOWN_PARENT]
    );
}

#[test]
fn check_is_deterministic_and_sorted() {
    let r = rule("  objetc.mass > 1\n  object.mas > 2 kg\n  task.force == hihg");
    let files = [("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", r.as_str())];
    let (map, first, _) = check(&files, &CheckEnv::new());
    let (_, second, _) = check(&files, &CheckEnv::new());
    assert_eq!(first, second);
    let text = render_plain(&first, &map);
    let positions: Vec<usize> = first
        .iter()
        .map(|d| d.primary().unwrap().span.start)
        .collect();
    let mut sorted = positions.clone();
    sorted.sort();
    assert_eq!(positions, sorted, "{text}");
}

#[test]
fn known_takes_one_fact() {
    let env = CheckEnv::new();
    // A fact of a problem entity, of `planner`, or of an entity bound by `exists`.
    assert!(rule_codes("  not known(object.mass)", &env).is_empty());
    assert!(rule_codes("  known(task.force) or object.fragile", &env).is_empty());
    assert!(rule_codes("  known(planner.safety_factor)", &env).is_empty());
    assert!(rule_codes("  exists obstacle o where known(o.height)", &env).is_empty());
    // A truth value: it cannot be compared with a number.
    assert_eq!(
        rule_codes("  known(object.mass) > 1", &env),
        vec![code::TYPE]
    );
    // Not a fact: an entity alone, a condition, a node, a field of a field, a bound number.
    for arg in ["object", "object.mass > 1 kg", "t.power", "[object.mass]"] {
        let (map, diags, _) = check(
            &[
                ("a.tax", TAX),
                ("s.facts", SLOTS),
                ("r.rules", &rule(&format!("  known({arg})"))),
            ],
            &env,
        );
        let got: Vec<&str> = diags.iter().map(|d| d.code).collect();
        assert_eq!(got, vec![code::KNOWN_ARGUMENT], "known({arg})");
        // At the argument's span.
        let d = &diags[0];
        let span = d.labels[0].span;
        assert_eq!(&map.text(d.labels[0].file)[span.start..span.end], arg);
        let _ = render_plain(&diags, &map);
    }
    assert_eq!(
        rule_codes("  w = object.width\n  known(w.x)", &env),
        vec![code::KNOWN_ARGUMENT, code::TYPE]
    );
    assert_eq!(
        rule_codes("  known(object.task.x)", &env),
        vec![code::KNOWN_ARGUMENT, code::UNKNOWN_SLOT]
    );
    // An unknown head is an unknown name, reported once.
    assert_eq!(
        rule_codes("  known(objetc.mass)", &env),
        vec![code::UNKNOWN_NAME]
    );
    // The slot is checked, with its hint.
    let r = rule("  not known(object.mas)");
    let (map, diags, _) = check(&[("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", &r)], &env);
    assert_eq!(diags.len(), 1);
    assert!(render_plain(&diags, &map).contains("did you mean `mass`?"));
    // Wrong arity is a parse error (the form takes one positional argument).
    for bad in [
        "known()",
        "known(object.mass, task.force)",
        "known(x: object.mass)",
    ] {
        assert_eq!(
            rule_codes(&format!("  {bad}"), &env),
            vec![code::ARGUMENTS],
            "{bad}"
        );
    }
}

#[test]
fn standard_gravity_makes_forces() {
    let env = CheckEnv::new();
    assert!(rule_codes("  object.mass * (2 m/s^2 + 1 gn) > 10 N", &env).is_empty());
    assert!(rule_codes("  object.mass * 1 gn < 235 N", &env).is_empty());
    assert_eq!(
        rule_codes("  object.mass * 1 gn > 5 mm", &env),
        vec![code::DIMENSION]
    );
    assert_eq!(
        rule_codes("  object.width + 1 gn > 5 mm", &env),
        vec![code::DIMENSION]
    );
    // `g` is the gram: a mass times a mass is no force.
    assert_eq!(
        rule_codes("  object.mass * 1 g > 5 N", &env),
        vec![code::DIMENSION]
    );
    let r = rule("  object.mass * 1 gnn > 5 N");
    let (map, diags, _) = check(&[("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", &r)], &env);
    assert_eq!(
        diags.iter().map(|d| d.code).collect::<Vec<_>>(),
        vec![code::UNKNOWN_UNIT]
    );
    assert!(render_plain(&diags, &map).contains("did you mean `gn`?"));
}

#[test]
fn list_indexes() {
    let env = CheckEnv::new();
    // The item's type is the list's element type.
    assert!(rule_codes("  hand.realises[0] == t.pinch", &env).is_empty());
    assert!(rule_codes("  [1 mm, 2 mm][1] < object.width", &env).is_empty());
    assert!(rule_codes("  w = [object.width, 1 mm]\n  w[1] > 0", &env).is_empty());
    assert!(rule_codes("  [[1, 2]][0][1] == 2", &env).is_empty());
    assert!(rule_codes("  hand.realises[1 + 1] == t.pinch", &env).is_empty());
    assert_eq!(
        rule_codes("  hand.realises[0] > 1 mm", &env),
        vec![code::TYPE]
    );
    // The item of a list written out is that item, nested lists too.
    assert_eq!(
        rule_codes("  [[1 mm], [2 mm]][1][0] > 1 kg", &env),
        vec![code::DIMENSION]
    );
    // The index: a dimensionless whole number from 0.
    assert_eq!(
        rule_codes("  hand.realises[1 mm] == t.pinch", &env),
        vec![code::DIMENSION]
    );
    assert_eq!(
        rule_codes("  hand.realises[task.force] == t.pinch", &env),
        vec![code::TYPE]
    );
    assert_eq!(
        rule_codes("  hand.realises[50%] == t.pinch", &env),
        vec![code::INDEX_NOT_WHOLE]
    );
    assert_eq!(
        rule_codes("  hand.realises[-1] == t.pinch", &env),
        vec![code::INDEX_RANGE]
    );
    // Out of range only where the list is written out; a fact's length is known at run time.
    assert!(rule_codes("  hand.realises[100] == t.pinch", &env).is_empty());
    assert_eq!(
        rule_codes("  [1, 2][2] == 1", &env),
        vec![code::INDEX_RANGE]
    );
    assert_eq!(rule_codes("  [][0] == 1", &env), vec![code::INDEX_RANGE]);
    // Only lists are indexed.
    assert_eq!(
        rule_codes("  hand.opening[0] > 1 mm", &env),
        vec![code::TYPE]
    );
    assert_eq!(
        rule_codes("  object.mass[0] > 1 kg", &env),
        vec![code::TYPE]
    );
    // The index's span.
    let r = rule("  [1, 2][1.5] == 1");
    let (map, diags, _) = check(&[("a.tax", TAX), ("s.facts", SLOTS), ("r.rules", &r)], &env);
    let l = &diags[0].labels[0];
    assert_eq!(&map.text(l.file)[l.span.start..l.span.end], "1.5");
    // Inside `exists ... where`.
    assert!(rule_codes("  exists obstacle o where o.size[2] > 1 mm", &env).is_empty());
}
