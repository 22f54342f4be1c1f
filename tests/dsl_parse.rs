//! Grammar tests: every construct of the language, parsed into the tree it should give.

use prehensile::dsl::ast::*;
use prehensile::dsl::diagnostic::code;
use prehensile::dsl::parse;
use prehensile::dsl::parser::parse_expr;
use prehensile::dsl::source::FileId;

fn file(text: &str) -> SourceFile {
    let p = parse(FileId(0), text);
    let errors: Vec<String> = p
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| format!("{} {}", d.code, d.message))
        .collect();
    assert!(errors.is_empty(), "{errors:?} in\n{text}");
    p.ast
}

fn one_item(text: &str) -> Item {
    let mut f = file(text);
    assert_eq!(f.items.len(), 1, "{text}");
    f.items.remove(0)
}

fn codes(text: &str) -> Vec<&'static str> {
    parse(FileId(0), text)
        .diagnostics
        .iter()
        .map(|d| d.code)
        .collect()
}

/// An expression as a fully parenthesized S-expression, so that tests state the tree exactly.
fn sx(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number { value, unit } => match unit {
            None => format!("{value}"),
            Some(u) => {
                let terms: Vec<String> = u
                    .terms
                    .iter()
                    .map(|t| {
                        if t.exponent == 1 {
                            t.symbol.clone()
                        } else {
                            format!("{}^{}", t.symbol, t.exponent)
                        }
                    })
                    .collect();
                format!("{value}[{}]", terms.join(" "))
            }
        },
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Path(p) => p
            .segments
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join("."),
        ExprKind::List(xs) => format!("[{}]", xs.iter().map(sx).collect::<Vec<_>>().join(" ")),
        ExprKind::Range { lo, hi } => format!("(.. {} {})", sx(lo), sx(hi)),
        ExprKind::Unary { op, expr } => match op {
            UnaryOp::Neg => format!("(- {})", sx(expr)),
            UnaryOp::Not => format!("(not {})", sx(expr)),
        },
        ExprKind::Binary { op, lhs, rhs } => format!("({} {} {})", op.symbol(), sx(lhs), sx(rhs)),
        ExprKind::Call { func, args } => {
            let a: Vec<String> = args
                .iter()
                .map(|a| match &a.name {
                    Some(n) => format!("{}={}", n.name, sx(&a.value)),
                    None => sx(&a.value),
                })
                .collect();
            format!("{}({})", func.name, a.join(" "))
        }
        ExprKind::Member { base, field } => format!("(. {} {})", sx(base), field.name),
        ExprKind::Known(arg) => format!("(known {})", sx(arg)),
        ExprKind::Index { base, index } => format!("([] {} {})", sx(base), sx(index)),
    }
}

fn ex(text: &str) -> String {
    match parse_expr(FileId(0), text) {
        Ok(e) => sx(&e),
        Err(d) => panic!(
            "{text}: {:?}",
            d.iter().map(|d| &d.message).collect::<Vec<_>>()
        ),
    }
}

#[test]
fn precedence_and_associativity() {
    let cases = [
        ("a or b and c", "(or a (and b c))"),
        ("a and b or c", "(or (and a b) c)"),
        ("not a and b", "(and (not a) b)"),
        ("not a == b", "(not (== a b))"),
        ("not not a", "(not (not a))"),
        ("a == b and c != d", "(and (== a b) (!= c d))"),
        ("x in 1 .. 2 + 3", "(in x (.. 1 (+ 2 3)))"),
        ("x in [a, b]", "(in x [a b])"),
        ("a + b * c", "(+ a (* b c))"),
        ("a * b + c", "(+ (* a b) c)"),
        ("a - b - c", "(- (- a b) c)"),
        ("a / b / c", "(/ (/ a b) c)"),
        ("-a * b", "(* (- a) b)"),
        ("a * -b", "(* a (- b))"),
        ("--a", "(- (- a))"),
        ("-(a + b)", "(- (+ a b))"),
        ("(a < b) == c", "(== (< a b) c)"),
        ("a <= b", "(<= a b)"),
        ("a >= b", "(>= a b)"),
        ("a > b", "(> a b)"),
        ("lo .. hi", "(.. lo hi)"),
        ("1..2", "(.. 1 2)"),
        ("1.5..2.5", "(.. 1.5 2.5)"),
        ("2 * atan(hand.friction)", "(* 2 atan(hand.friction))"),
    ];
    for (text, want) in cases {
        assert_eq!(ex(text), want, "{text}");
    }
}

#[test]
fn comparisons_and_ranges_do_not_chain() {
    for text in [
        "rule r when a < b < c then end",
        "rule r when a == b != c then end",
        "rule r when x in a in b then end",
        "rule r when x in 1 .. 2 .. 3 then end",
    ] {
        assert_eq!(codes(text), vec![code::CHAINED_COMPARISON], "{text}");
    }
    // Parenthesized, they are fine.
    assert!(codes("rule r \"x\" when (a < b) == (c < d) then end").is_empty());
}

#[test]
fn numbers_and_units() {
    let cases = [
        ("350 g", "350[g]"),
        ("85mm", "85[mm]"),
        ("2 m/s^2", "2[m s^-2]"),
        ("0.3 N*m", "0.3[N m]"),
        ("1100 kg/m^3", "1100[kg m^-3]"),
        ("40%", "40[%]"),
        ("40 %", "40[%]"),
        ("5 s^-1", "5[s^-1]"),
        ("1 m/s*kg", "1[m s^-1 kg]"),
        ("2 inch", "2[inch]"),
        ("1e-3", "0.001"),
        ("2.5E+2", "250"),
        ("0 mm .. 85 mm", "(.. 0[mm] 85[mm])"),
        ("0mm..85mm", "(.. 0[mm] 85[mm])"),
        // No space inside a unit: `N * m` multiplies by the symbol `m`.
        ("3 N * m", "(* 3[N] m)"),
        // `in` after a number is membership, not inches.
        ("5 in xs", "(in 5 xs)"),
        ("5 mm*2", "(* 5[mm] 2)"),
        ("5 mmm", "5[mmm]"),
        ("1 gn", "1[gn]"),
        (
            "object.mass * (task.acceleration + 1 gn)",
            "(* object.mass (+ task.acceleration 1[gn]))",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(ex(text), want, "{text}");
    }
}

#[test]
fn words_after_numbers_that_are_not_units() {
    // A key followed by `:`, a keyword key, a keyword, or a word on the next line.
    let item = one_item("task t { dexterity: 40  force: high  lift: true }");
    let Item::Entity(e) = item else { panic!() };
    let props = e.body.unwrap();
    let keys: Vec<&str> = props.iter().map(|p| p.key.name.as_str()).collect();
    assert_eq!(keys, ["dexterity", "force", "lift"]);
    assert_eq!(sx(&props[0].value), "40");

    let item = one_item("object o { scale 1  mass 350 g  material steel }");
    let Item::Entity(e) = item else { panic!() };
    let props = e.body.unwrap();
    assert_eq!(sx(&props[0].value), "1");
    assert_eq!(sx(&props[1].value), "350[g]");
    assert!(props.iter().all(|p| !p.colon));

    let item = one_item("rule r \"x\" when\n  object.mass > 20\n  task.x\nthen end");
    let Item::Rule(r) = item else { panic!() };
    assert_eq!(r.conditions.len(), 2);
    let Condition::Test(e) = &r.conditions[0] else {
        panic!()
    };
    assert_eq!(sx(e), "(> object.mass 20)");
}

#[test]
fn strings_and_escapes() {
    assert_eq!(
        ex(r#""a \"b\" \\ c\n\td""#),
        format!("{:?}", "a \"b\" \\ c\n\td")
    );
    assert_eq!(ex(r#""""#), "\"\"");
    assert_eq!(ex("\"é ü {object.mass}\""), "\"é ü {object.mass}\"");
    assert_eq!(
        codes("rule r \"bad \\x\" when a then end"),
        vec![code::BAD_ESCAPE]
    );
    assert_eq!(
        codes("rule r \"open\nwhen a then end"),
        vec![code::UNTERMINATED]
    );
}

#[test]
fn names_paths_members_and_node_references() {
    assert_eq!(ex("object.mass"), "object.mass");
    assert_eq!(ex("object.material"), "object.material");
    assert_eq!(
        ex("planner.weight.com_distance"),
        "planner.weight.com_distance"
    );
    assert_eq!(ex("cutkosky#3"), "cutkosky.#3");
    assert_eq!(ex("best(pairs).width"), "(. best(pairs) width)");
    assert_eq!(ex("best(pairs).a.b"), "(. (. best(pairs) a) b)");
    // A parenthesized path is a value; its member is a member access, not a longer path.
    assert_eq!(ex("(a).b"), "(. a b)");
    assert_eq!(ex("\"s\".len"), "(. \"s\" len)");
    assert_eq!(ex("low"), "low");
    assert_eq!(ex("true"), "true");
    assert_eq!(ex("truth"), "truth");
    assert_eq!(ex("list(node)"), "list(node)");
}

#[test]
fn lists_and_calls() {
    assert_eq!(ex("[]"), "[]");
    assert_eq!(ex("[1, 2, 3,]"), "[1 2 3]");
    assert_eq!(ex("[[1], [2 mm]]"), "[[1] [2[mm]]]");
    assert_eq!(ex("f()"), "f()");
    assert_eq!(
        ex("face_pairs(object, max_width: hand.max_opening, max_angle: 2 * atan(0.5),)"),
        "face_pairs(object max_width=hand.max_opening max_angle=(* 2 atan(0.5)))"
    );
    assert_eq!(
        ex("box(size: [10 mm, 400 mm, 300 mm])"),
        "box(size=[10[mm] 400[mm] 300[mm]])"
    );
    // A call has no space before `(`.
    assert!(parse_expr(FileId(0), "count (x)").is_err());
}

#[test]
fn taxonomy_items() {
    let text = r#"
taxonomy cutkosky "Cutkosky (1989)" {
  node grasp "Grasp" {
    node power "Power" {
      description: "security"
      side: power
      grasp large_diameter #1 "Large Diameter" { thumb: abducted  object_size: large }
      grasp small #2
    }
  }
}
taxonomy cutkosky {
  node ext under cutkosky.power #40 "Extension" {}
  node ext2 under cutkosky#1
}
"#;
    let f = file(text);
    assert_eq!(f.items.len(), 2);
    let Item::Taxonomy(t) = &f.items[0] else {
        panic!()
    };
    assert_eq!(t.name.name, "cutkosky");
    assert_eq!(t.doc.as_ref().unwrap().value, "Cutkosky (1989)");
    let root = &t.nodes[0];
    assert_eq!(
        (root.name.name.as_str(), root.keyword),
        ("grasp", NodeKeyword::Node)
    );
    let power = &root.children[0];
    assert_eq!(power.props.len(), 2);
    assert_eq!(power.props[0].key.name, "description");
    let large = &power.children[0];
    assert_eq!(large.keyword, NodeKeyword::Grasp);
    assert_eq!(large.number.unwrap().0, 1);
    assert_eq!(large.label.as_ref().unwrap().value, "Large Diameter");
    assert_eq!(large.props.len(), 2);
    assert!(power.children[1].props.is_empty() && power.children[1].children.is_empty());
    let Item::Taxonomy(ext) = &f.items[1] else {
        panic!()
    };
    assert_eq!(
        ext.nodes[0].under.as_ref().unwrap().dotted(),
        "cutkosky.power"
    );
    assert_eq!(ext.nodes[0].number.unwrap().0, 40);
    assert_eq!(ext.nodes[1].under.as_ref().unwrap().dotted(), "cutkosky.#1");
    // `under` only on top-level nodes.
    assert_eq!(
        codes("taxonomy t { node a { node b under t.c } }"),
        vec![code::SYNTAX]
    );
}

#[test]
fn rule_items() {
    let text = r#"
rule parallel_faces "A jaw needs parallel faces (Nguyen 1988)." salience -5
when
  hand.kind == parallel_jaw
  pairs = face_pairs(object, max_width: hand.max_opening)
  count(pairs) > 0
  exists obstacle o where o.height > object.height
  not exists support
  exists material
then
  derive object.jaw_graspable = true
  suggest cutkosky.thumb_index cf 0.8
  suggest cutkosky#9 cf -0.2
  rule_out cutkosky.power
  set planner.safety_factor = 2
  note "pairs: {pairs}"
end
"#;
    let Item::Rule(r) = one_item(text) else {
        panic!()
    };
    assert_eq!(r.name.name, "parallel_faces");
    assert!(r.rationale.unwrap().value.contains("Nguyen"));
    assert_eq!(r.salience.unwrap().0, -5);
    assert_eq!(r.conditions.len(), 6);
    assert!(matches!(&r.conditions[1], Condition::Bind { name, .. } if name.name == "pairs"));
    let Condition::Exists(x) = &r.conditions[3] else {
        panic!()
    };
    assert!(!x.negated);
    assert_eq!(x.kind.name, "obstacle");
    assert_eq!(x.binding.as_ref().unwrap().name, "o");
    assert_eq!(sx(x.filter.as_ref().unwrap()), "(> o.height object.height)");
    let Condition::Exists(x) = &r.conditions[4] else {
        panic!()
    };
    assert!(x.negated && x.binding.is_none() && x.filter.is_none());
    let Condition::Exists(x) = &r.conditions[5] else {
        panic!()
    };
    assert_eq!(x.kind.name, "material");
    assert_eq!(r.actions.len(), 6);
    assert!(
        matches!(&r.actions[0], Action::Derive { target, .. } if target.dotted() == "object.jaw_graspable")
    );
    assert!(
        matches!(&r.actions[2], Action::Suggest { node, cf, .. } if node.dotted() == "cutkosky.#9" && sx(cf) == "(- 0.2)")
    );
    assert!(
        matches!(&r.actions[3], Action::RuleOut { node, .. } if node.dotted() == "cutkosky.power")
    );
    assert!(
        matches!(&r.actions[4], Action::Set { target, .. } if target.dotted() == "planner.safety_factor")
    );
    assert!(matches!(&r.actions[5], Action::Note { text, .. } if text.value == "pairs: {pairs}"));
}

#[test]
fn exists_binding_is_on_the_kind_line() {
    let Item::Rule(r) = one_item("rule r \"x\"\nwhen\n  exists obstacle\n  o\nthen\nend") else {
        panic!()
    };
    assert_eq!(r.conditions.len(), 2);
    let Condition::Exists(x) = &r.conditions[0] else {
        panic!()
    };
    assert!(x.binding.is_none());
}

#[test]
fn entity_and_library_items() {
    let text = r#"
object mug "a mug" {
  mesh "meshes/mug.obj"
  scale 1 mm
  mass: 350 g
  material ceramic
}
hand robotiq_2f85
hand inline {}
scene table {
  support: plane(z: 0 mm)
  obstacle wall: box(size: [10 mm, 400 mm, 300 mm], at: [60 mm, 0 mm, 150 mm])
}
slots object "Facts" {
  mass: mass "total mass"
  shape_class: one_of(box, cylinder)
  material: symbol
}
material rubber "natural rubber" { density: 1100 kg/m^3 }
friction graspit "table" {
  metal, metal: 0.2
  rubber, metal: 1.0
}
"#;
    let f = file(text);
    assert_eq!(f.items.len(), 7);
    let Item::Entity(mug) = &f.items[0] else {
        panic!()
    };
    assert_eq!(mug.kind, EntityKind::Object);
    let props = mug.body.as_ref().unwrap();
    assert_eq!(
        props
            .iter()
            .map(|p| (p.key.name.as_str(), p.colon))
            .collect::<Vec<_>>(),
        [
            ("mesh", false),
            ("scale", false),
            ("mass", true),
            ("material", false)
        ]
    );
    let Item::Entity(h) = &f.items[1] else {
        panic!()
    };
    assert!(h.kind == EntityKind::Hand && h.body.is_none());
    let Item::Entity(h) = &f.items[2] else {
        panic!()
    };
    assert_eq!(h.body.as_ref().map(Vec::len), Some(0));
    let Item::Entity(scene) = &f.items[3] else {
        panic!()
    };
    let obstacle = &scene.body.as_ref().unwrap()[1];
    assert_eq!(obstacle.label.as_ref().unwrap().name, "wall");
    let Item::Slots(s) = &f.items[4] else {
        panic!()
    };
    assert_eq!(s.kind.name, "object");
    assert_eq!(s.slots[0].doc.as_ref().unwrap().value, "total mass");
    assert_eq!(sx(&s.slots[1].ty), "one_of(box cylinder)");
    assert_eq!(s.slots[2].name.name, "material");
    let Item::Entity(m) = &f.items[5] else {
        panic!()
    };
    assert_eq!(m.kind, EntityKind::Material);
    let Item::Friction(fr) = &f.items[6] else {
        panic!()
    };
    assert_eq!(
        (fr.pairs[1].a.name.as_str(), fr.pairs[1].b.name.as_str()),
        ("rubber", "metal")
    );
    assert_eq!(sx(&fr.pairs[1].mu), "1");
}

#[test]
fn case_items_with_every_expectation() {
    let text = r#"
case "hammer for pounding" {
  object hammer { shape cylinder(diameter: 32 mm, length: 250 mm)  mass 450 g }
  task pound { force: high  dexterity: 10% }
  hand human
  expect grasp cutkosky.medium_wrap
  expect top 3 contains cutkosky.large_diameter
  expect fired long_prismatic_is_wrapped
  expect not fired heavy_part_rules_out_precision
  expect belief cutkosky.medium_wrap in 0.5 .. 1
  expect excluded cutkosky.precision
  expect not excluded cutkosky#3
  expect explanation mentions "object.length"
  expect why_not cutkosky.tripod mentions "heavy_part"
  expect fact object.shape_class == cylinder
  expect status no_grasp
}
"#;
    let Item::Case(c) = one_item(text) else {
        panic!()
    };
    assert_eq!(c.name.value, "hammer for pounding");
    assert_eq!(c.entities.len(), 3);
    assert!(c.entities[2].body.is_none());
    let kinds: Vec<String> = c
        .expects
        .iter()
        .map(|x| match &x.kind {
            ExpectKind::Grasp(p) => format!("grasp {}", p.dotted()),
            ExpectKind::TopK { k, node } => format!("top {} {}", k.0, node.dotted()),
            ExpectKind::Fired { rule, negated } => format!("fired {} {negated}", rule.name),
            ExpectKind::Belief { node, range } => format!("belief {} {}", node.dotted(), sx(range)),
            ExpectKind::Excluded { node, negated } => {
                format!("excluded {} {negated}", node.dotted())
            }
            ExpectKind::Mentions { text } => format!("mentions {}", text.value),
            ExpectKind::WhyNotMentions { node, text } => {
                format!("why_not {} {}", node.dotted(), text.value)
            }
            ExpectKind::Fact(e) => format!("fact {}", sx(e)),
            ExpectKind::Status(s) => format!("status {}", s.name),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "grasp cutkosky.medium_wrap",
            "top 3 cutkosky.large_diameter",
            "fired long_prismatic_is_wrapped false",
            "fired heavy_part_rules_out_precision true",
            "belief cutkosky.medium_wrap (.. 0.5 1)",
            "excluded cutkosky.precision false",
            "excluded cutkosky.#3 true",
            "mentions object.length",
            "why_not cutkosky.tripod heavy_part",
            "fact (== object.shape_class cylinder)",
            "status no_grasp",
        ]
    );
}

#[test]
fn spans_point_at_their_text() {
    let text =
        "// c1\nrule r \"why\"\nwhen\n  object.mass > 2 kg /* c2 */\nthen\n  rule_out t.p\nend\n";
    let f = file(text);
    let at = |s: Span| &text[s.start..s.end];
    let Item::Rule(r) = &f.items[0] else { panic!() };
    assert_eq!(at(r.span), &text[6..text.len() - 1]);
    assert_eq!(at(r.name.span), "r");
    assert_eq!(at(r.rationale.as_ref().unwrap().span), "\"why\"");
    // The condition ends at its last token, not at the comment after it.
    assert_eq!(at(r.conditions[0].span()), "object.mass > 2 kg");
    let Condition::Test(Expr {
        kind: ExprKind::Binary { rhs, .. },
        ..
    }) = &r.conditions[0]
    else {
        panic!()
    };
    let ExprKind::Number { unit: Some(u), .. } = &rhs.kind else {
        panic!()
    };
    assert_eq!(at(u.span), "kg");
    assert_eq!(at(r.actions[0].span()), "rule_out t.p");
    let texts: Vec<&str> = f.comments.iter().map(|c| c.text.as_str()).collect();
    assert_eq!(texts, ["// c1", "/* c2 */"]);
    assert_eq!(at(f.comments[1].span), "/* c2 */");
}

#[test]
fn keywords_are_not_names() {
    for text in [
        "rule when when a then end",
        "object and { }",
        "rule r \"x\" when then = 1 then end",
        "friction end { }",
    ] {
        let c = codes(text);
        assert_eq!(c, vec![code::SYNTAX], "{text}");
    }
    // But they may be node names, keys and segments after a dot.
    file("taxonomy t { node grasp { grasp: x } }");
    file("object o { material: wood }");
    file("rule r \"x\" when object.material == wood then end");
}

#[test]
fn line_endings_bom_and_tabs() {
    let f = file("\u{FEFF}rule r \"x\"\r\nwhen\r\n\tobject.mass > 2 kg\r\nthen\r\nend\r\n");
    assert_eq!(f.items.len(), 1);
    let f = file("// only\r\n// comments\r\n");
    assert_eq!(f.comments.len(), 2);
    assert_eq!(f.comments[0].text, "// only");
}

#[test]
fn recovery_reports_each_broken_item_and_keeps_the_rest() {
    let text = "\
rule a \"x\" when x > > 1 then end
rule b \"x\" when x then end
rule c \"x\" when x then suggest t.n cf 1 end
garbage here
object o { mass 1 kg
task t { force: low }
";
    let p = parse(FileId(0), text);
    let kinds: Vec<&str> = p
        .ast
        .items
        .iter()
        .map(|i| match i {
            Item::Error(_) => "error",
            Item::Rule(_) => "rule",
            Item::Entity(_) => "entity",
            _ => "other",
        })
        .collect();
    // `rule c` is complete: only the junk after it is an error. `object o` is not closed; the
    // parser resumes at `task`, in column 1.
    assert_eq!(kinds, ["error", "rule", "rule", "error", "error", "entity"]);
    assert_eq!(p.diagnostics.len(), 3);
    assert!(p.diagnostics.iter().all(|d| d.code == code::SYNTAX));
}

#[test]
fn unclosed_brace_resumes_at_the_next_item_in_column_one() {
    let text = "object o {\n  mass 1 kg\n\ntask t {\n  force: low\n}\n";
    let p = parse(FileId(0), text);
    assert_eq!(p.diagnostics.len(), 1);
    assert!(p.diagnostics[0].message.contains("unclosed"));
    assert!(
        matches!(p.ast.items.as_slice(), [Item::Error(_), Item::Entity(t)] if t.name.name == "t")
    );
}

#[test]
fn empty_and_comment_only_files_warn() {
    assert_eq!(codes(""), vec![code::EMPTY_FILE]);
    assert_eq!(codes("  \n\n"), vec![code::EMPTY_FILE]);
    assert_eq!(codes("// nothing\n"), vec![code::EMPTY_FILE]);
    assert!(parse(FileId(0), "").ast.items.is_empty());
}

#[test]
fn literal_limits() {
    assert_eq!(
        codes("rule r \"x\" when x < 1e400 then end"),
        vec![code::LITERAL_RANGE]
    );
    assert_eq!(
        codes("rule r \"x\" salience 99999999999999999999 when x then end"),
        vec![code::LITERAL_RANGE]
    );
    assert_eq!(
        codes("taxonomy t { grasp g #99999999999 }"),
        vec![code::LITERAL_RANGE]
    );
    assert_eq!(
        codes("rule r \"x\" when x > 1 m^200 then end"),
        vec![code::LITERAL_RANGE]
    );
    // Underflow is not an error: the value is 0.
    assert!(codes("rule r \"x\" when x > 1e-400 then end").is_empty());
}

#[test]
fn known_is_a_special_form() {
    let cases = [
        ("known(task.lift)", "(known task.lift)"),
        ("not known(task.lift)", "(not (known task.lift))"),
        (
            "known(task.lift) and task.lift",
            "(and (known task.lift) task.lift)",
        ),
        ("not known(o.height) or x", "(or (not (known o.height)) x)"),
        // The checker, not the parser, decides what the argument may be.
        ("known(a > 1)", "(known (> a 1))"),
        // Another call is still a call.
        ("known_x(a)", "known_x(a)"),
    ];
    for (text, want) in cases {
        assert_eq!(ex(text), want, "{text}");
    }
    // `known` remains a word: a slot or a symbol may be called so.
    assert_eq!(ex("task.known == known"), "(== task.known known)");
    // Exactly one positional argument.
    for text in [
        "rule r \"x (test)\" when known() then end",
        "rule r \"x (test)\" when known(a.b, c.d) then end",
        "rule r \"x (test)\" when known(fact: a.b) then end",
    ] {
        assert_eq!(codes(text), vec![code::ARGUMENTS], "{text}");
    }
    // In a rule's conditions and in `exists ... where`.
    let Item::Rule(r) = one_item(
        "rule r \"x (test)\"\nwhen\n  not known(task.lift)\n  exists obstacle o where known(o.height)\nthen\nend\n",
    ) else {
        panic!("not a rule");
    };
    assert!(matches!(
        &r.conditions[0],
        Condition::Test(Expr { kind: ExprKind::Unary { expr, .. }, .. })
            if matches!(expr.kind, ExprKind::Known(_))
    ));
    assert!(matches!(
        &r.conditions[1],
        Condition::Exists(ExistsCond {
            filter: Some(Expr {
                kind: ExprKind::Known(_),
                ..
            }),
            ..
        })
    ));
}

#[test]
fn list_indexing_is_postfix() {
    let cases = [
        ("hand.palm[0]", "([] hand.palm 0)"),
        ("a.b[0]", "([] a.b 0)"),
        ("f(x)[1]", "([] f(x) 1)"),
        ("[[1, 2]][0][1]", "([] ([] [[1 2]] 0) 1)"),
        ("[ [1,2] ][0][1]", "([] ([] [[1 2]] 0) 1)"),
        ("a[0].b", "(. ([] a 0) b)"),
        ("a[0].b.c[1]", "([] (. (. ([] a 0) b) c) 1)"),
        ("a[i + 1]", "([] a (+ i 1))"),
        ("a[ 0 ]", "([] a 0)"),
        ("(a + b)[0]", "([] (+ a b) 0)"),
        ("-a[0]", "(- ([] a 0))"),
        ("not a[0]", "(not ([] a 0))"),
        ("a[0] * b[1]", "(* ([] a 0) ([] b 1))"),
        ("x in a[0]", "(in x ([] a 0))"),
        ("5 mm[0]", "([] 5[mm] 0)"),
        ("known(a.b)[0]", "([] (known a.b) 0)"),
        ("a[b[0]]", "([] a ([] b 0))"),
    ];
    for (text, want) in cases {
        assert_eq!(ex(text), want, "{text}");
    }
    // No space before `[`: a line that starts with a list is the next condition, not an index
    // of the line before (as `count (x)` is not a call).
    let Item::Rule(r) =
        one_item("rule r \"x (test)\"\nwhen\n  object.mass\n  [a, b] == x\nthen\nend\n")
    else {
        panic!("not a rule");
    };
    assert_eq!(r.conditions.len(), 2);
    // An index needs an expression and its `]`.
    assert!(codes("rule r \"x (test)\" when a[] == 1 then end").contains(&code::SYNTAX));
    assert!(codes("rule r \"x (test)\" when a[0 == 1 then end").contains(&code::SYNTAX));
}

#[test]
fn long_index_chains_are_too_deep_not_a_crash() {
    let text = format!(
        "rule r \"x (test)\" when a{} == 1 then end",
        "[0]".repeat(5000)
    );
    assert!(codes(&text).contains(&code::TOO_DEEP));
}
