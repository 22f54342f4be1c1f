//! The session driven directly through `Session::execute`: state kept across mistakes, `set`
//! then a new choice, typed rules, and `reload` after editing rule files in a copy of the
//! shipped knowledge base.

use std::path::{Path, PathBuf};

use prehensile::repl::{CommandOutput, Session, SessionOptions};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A session on the toy knowledge base of the REPL tests.
fn toy() -> Session {
    Session::new(SessionOptions {
        kb_dir: Some(root().join("tests/data/repl/kb")),
        ..SessionOptions::default()
    })
    .expect("the toy knowledge base loads")
}

/// Copies the shipped knowledge base (rules/ and taxonomy/) into a fresh folder.
fn copy_shipped_kb() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for sub in ["rules", "taxonomy"] {
        let from = root().join(sub);
        let to = dir.path().join(sub);
        std::fs::create_dir_all(&to).expect("the copy's folder");
        for e in std::fs::read_dir(&from).expect("the shipped folder reads") {
            let e = e.expect("an entry");
            if e.path().is_file() {
                std::fs::copy(e.path(), to.join(e.file_name())).expect("a file copies");
            }
        }
    }
    dir
}

fn ok(s: &mut Session, input: &str) -> String {
    let out = s.execute(input);
    assert!(out.ok, "`{input}` failed:\n{}", out.text);
    out.text
}

fn fails(s: &mut Session, input: &str) -> String {
    let out = s.execute(input);
    assert!(!out.ok, "`{input}` should fail:\n{}", out.text);
    out.text
}

fn chosen(text: &str) -> &str {
    text.lines()
        .find_map(|l| l.strip_prefix("chosen: "))
        .and_then(|l| l.split_whitespace().next())
        .unwrap_or("(none)")
}

const MUG: &str =
    "object mug { shape cylinder(diameter: 80 mm, length: 95 mm)  mass 350 g  material ceramic }";
const POUR: &str = "task pour { force: low  dexterity: 40%  sensitivity: 30% }";

#[test]
fn mistakes_leave_the_state_as_it_was() {
    let mut s = toy();
    ok(&mut s, "load tests/data/repl/hammer.grasp");
    let before = ok(&mut s, "choose");
    let facts_before = ok(&mut s, "facts");
    fails(&mut s, "object hammer { mass 350 mm }");
    fails(&mut s, "hand no_such_hand");
    fails(&mut s, "set object.mass = 3 m");
    fails(
        &mut s,
        "rule r \"x\" when object.nothing > 1 then rule_out toy.power end",
    );
    fails(&mut s, "load tests/data/repl/no_such_file.grasp");
    fails(&mut s, "why-not toy.nothing");
    fails(&mut s, "frobnicate");
    assert_eq!(s.failures(), 7);
    assert_eq!(ok(&mut s, "choose"), before);
    assert_eq!(ok(&mut s, "facts"), facts_before);
}

#[test]
fn set_changes_the_choice_and_its_explanation() {
    let mut s = toy();
    ok(&mut s, "load tests/data/repl/hammer.grasp");
    ok(&mut s, "set task.dexterity = 90%");
    ok(&mut s, "set task.sensitivity = 90%");
    // Light: the precision grasps are as believed as the wrap.
    ok(&mut s, "set object.mass = 200 g");
    let why_not = ok(&mut s, "why-not toy.tripod");
    assert!(!why_not.contains("excluded"), "{why_not}");
    // Heavy: rule heavy_part excludes them, and why-not says so with the rule's location.
    let set = ok(&mut s, "set object.mass = 500 g");
    assert!(set.contains("replaces the earlier `set` to 200 g"), "{set}");
    let why_not = ok(&mut s, "why-not toy.tripod");
    assert!(
        why_not.contains("excluded: rule heavy_part ruled out toy.precision"),
        "{why_not}"
    );
    let mass = ok(&mut s, "why object.mass");
    assert!(mass.contains("object.mass = 500 g"), "{mass}");
    assert!(mass.contains("given at <repl:6>:1:19"), "{mass}");
    // The new mass goes into the object's model: the density follows it.
    let density = ok(&mut s, "facts object.density");
    assert!(
        density.contains("2487 kg/m^3  (computed by geometry: cylinder primitive)"),
        "{density}"
    );
    // A mass the model refuses is not taken.
    let refused = fails(&mut s, "set object.mass = -1 kg");
    assert!(refused.contains("mass must be positive"), "{refused}");
    assert!(ok(&mut s, "facts object.mass").contains("500 g"));
    // A new object drops the sets on the old one.
    let stated = ok(
        &mut s,
        "object peg { shape cylinder(diameter: 10 mm, length: 40 mm)  mass 20 g  material wood }",
    );
    assert!(stated.contains("replaces object hammer"), "{stated}");
    assert!(
        stated.contains("1 earlier `set` on object dropped"),
        "{stated}"
    );
}

#[test]
fn why_explains_nodes_and_facts() {
    let mut s = toy();
    ok(&mut s, "load tests/data/repl/hammer.grasp");
    let why = ok(&mut s, "why");
    assert!(why.starts_with("why toy.medium_wrap"), "{why}");
    let long = ok(&mut s, "why object.long");
    assert!(long.contains("derived in firing #1"), "{long}");
    assert!(long.contains("object.length = 250 mm"), "{long}");
    let node = ok(&mut s, "why toy#14");
    assert!(node.starts_with("why toy.tripod"), "{node}");
    let unknown = ok(&mut s, "why object.fragile");
    assert!(unknown.contains("is not known"), "{unknown}");
    let cmp = ok(&mut s, "compare medium_wrap large_diameter");
    assert!(cmp.contains("common ancestor: toy.prismatic"), "{cmp}");
    let hint = fails(&mut s, "why objetc.mass");
    assert!(hint.contains("did you mean `object.mass`?"), "{hint}");
}

#[test]
fn typed_rules_join_and_replace_and_point_at_their_entry() {
    let mut s = toy();
    ok(&mut s, "load tests/data/repl/hammer.grasp");
    let added = ok(
        &mut s,
        "rule r1 \"test (REPL)\"\nwhen\n  task.action == pound\nthen\n  suggest toy.tripod cf 0.95\nend\n",
    );
    assert!(added.contains("rule r1 added (11 rules"), "{added}");
    assert_eq!(chosen(&ok(&mut s, "choose")), "toy.tripod");
    let why = ok(&mut s, "why toy.tripod");
    assert!(why.contains("rule r1 (<repl:2>:1:1)"), "{why}");
    let replaced = ok(
        &mut s,
        "rule r1 \"test (REPL)\" when task.action == pound then suggest toy.tripod cf -0.5 end",
    );
    assert!(
        replaced.contains("rule r1 replaced (11 rules"),
        "{replaced}"
    );
    assert_eq!(chosen(&ok(&mut s, "choose")), "toy.medium_wrap");
    let bad = fails(
        &mut s,
        "rule r2 \"x\"\nwhen\n  object.mas > 1 kg\nthen\n  rule_out toy.power\nend",
    );
    assert!(bad.contains("--> <repl:7>:3:10"), "{bad}");
    assert!(bad.contains("did you mean `mass`?"), "{bad}");
}

#[test]
fn reload_after_editing_rules_in_a_copied_knowledge_base_keeps_the_facts() {
    let kb = copy_shipped_kb();
    let mut s = Session::new(SessionOptions {
        kb_dir: Some(kb.path().to_path_buf()),
        ..SessionOptions::default()
    })
    .expect("the copied knowledge base loads");
    ok(&mut s, MUG);
    ok(&mut s, POUR);
    ok(&mut s, "hand human");
    ok(&mut s, "set object.mass = 300 g");
    let first = chosen(&ok(&mut s, "choose")).to_string();
    assert_ne!(first, "cutkosky.tripod");
    let rules_before = s.knowledge_base().program().rules().len();

    // A new rule file in the folder: reload finds it, the facts stay.
    let file = kb.path().join("rules/zz_repl_test.rules");
    let rule = |cf: &str, slot: &str| {
        format!(
            "rule zz_mug_tripod\n  \"Mugs are held in a tripod (REPL test).\"\nwhen\n  {slot} == \"mug\"\nthen\n  suggest cutkosky.tripod cf {cf}\nend\n"
        )
    };
    std::fs::write(&file, rule("0.99", "object.name")).expect("the rule file writes");
    let reloaded = ok(&mut s, "reload");
    assert!(
        reloaded.contains(&format!("rules (was {rules_before})")),
        "{reloaded}"
    );
    assert!(
        reloaded.contains("+ rule zz_mug_tripod (rules/zz_repl_test.rules)"),
        "{reloaded}"
    );
    assert_eq!(chosen(&ok(&mut s, "choose")), "cutkosky.tripod");
    let mass = ok(&mut s, "facts object.mass");
    assert!(mass.contains("300 g  (given at <repl:4>:1:19)"), "{mass}");

    // A mistake in the edited file: its diagnostic, and the rules it had are kept.
    std::fs::write(&file, rule("0.99", "object.nmae")).expect("the rule file writes");
    let broken = fails(&mut s, "reload");
    assert!(broken.contains("error[E0103]"), "{broken}");
    assert!(broken.contains("rules/zz_repl_test.rules:4:10"), "{broken}");
    assert!(
        broken.contains("the session keeps the rules it had"),
        "{broken}"
    );
    assert_eq!(chosen(&ok(&mut s, "choose")), "cutkosky.tripod");

    // Fixed, with evidence against: the change shows, and so does the new behaviour.
    std::fs::write(&file, rule("-0.9", "object.name")).expect("the rule file writes");
    let changed = ok(&mut s, "reload");
    assert!(changed.contains("~ rule zz_mug_tripod"), "{changed}");
    let after = ok(&mut s, "choose");
    assert_eq!(chosen(&after), first);
    let why_not = ok(&mut s, "why-not cutkosky.tripod");
    assert!(why_not.contains("zz_mug_tripod"), "{why_not}");

    // Removed.
    std::fs::remove_file(&file).expect("the rule file goes");
    let removed = ok(&mut s, "reload");
    assert!(removed.contains("- rule zz_mug_tripod"), "{removed}");
    assert_eq!(s.knowledge_base().program().rules().len(), rules_before);
}

#[test]
fn reload_reads_files_added_with_load_again() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let file: PathBuf = dir.path().join("mine.rules");
    let rule = |cf: &str| {
        format!(
            "rule mine \"test (REPL)\" when task.action == pound then suggest toy.tripod cf {cf} end\n"
        )
    };
    std::fs::write(&file, rule("0.95")).expect("the rule file writes");
    let mut s = toy();
    ok(&mut s, "load tests/data/repl/hammer.grasp");
    let loaded = ok(&mut s, &format!("load {}", file.display()));
    assert!(loaded.contains("1 rule (11 in the rule base)"), "{loaded}");
    assert_eq!(chosen(&ok(&mut s, "choose")), "toy.tripod");
    std::fs::write(&file, rule("0.1")).expect("the rule file writes");
    let reloaded = ok(&mut s, "reload");
    assert!(reloaded.contains("~ rule mine"), "{reloaded}");
    assert_eq!(chosen(&ok(&mut s, "choose")), "toy.medium_wrap");
}

#[test]
fn the_shipped_knowledge_base_answers_a_typed_problem() {
    let mut s = Session::new(SessionOptions::default()).expect("the shipped knowledge base loads");
    ok(&mut s, MUG);
    ok(&mut s, POUR);
    ok(&mut s, "hand robotiq_2f85");
    let out = ok(&mut s, "choose");
    assert!(chosen(&out).starts_with("cutkosky."), "{out}");
    ok(&mut s, "why");
    ok(&mut s, "rules");
    ok(&mut s, "taxonomy");
    let friction = ok(&mut s, "facts hand.friction");
    assert!(friction.contains("friction table"), "{friction}");
}

#[test]
fn quit_and_empty_entries() {
    let mut s = toy();
    let empty: CommandOutput = s.execute("   // nothing but a comment");
    assert!(empty.ok && empty.text.is_empty());
    assert!(!s.wants_quit());
    ok(&mut s, "quit");
    assert!(s.wants_quit());
    fails(&mut s, "exit now");
}

#[test]
fn plan_follows_a_set_mass() {
    let mut s = Session::new(SessionOptions::default()).expect("the shipped knowledge base loads");
    ok(&mut s, "load examples/hammer.grasp");
    let text = ok(&mut s, "plan");
    assert!(text.starts_with("plan for "), "{text}");
    let force = |s: &Session| s.last_plan().and_then(|p| p.grip.as_ref()).map(|g| g.force);
    let light = force(&s).expect("the hammer example has a grip");
    ok(&mut s, "set object.mass = 3 kg");
    // The old plan belongs to the old facts.
    assert!(s.last_plan().is_none());
    let text = ok(&mut s, "plan");
    assert!(text.contains("3 kg"), "{text}");
    let heavy = force(&s).expect("a grip for the heavier hammer");
    assert!(heavy > light, "{heavy} N for 3 kg, {light} N before");
}

#[test]
fn a_set_opening_and_its_ends_follow_each_other() {
    let mut s = Session::new(SessionOptions::default()).expect("the shipped knowledge base loads");
    ok(&mut s, "load examples/box_wall.grasp");
    ok(&mut s, "set hand.max_opening = 50 mm");
    let facts = ok(&mut s, "facts");
    let line = |facts: &str, slot: &str| {
        facts
            .lines()
            .find(|l| l.starts_with(slot))
            .map(str::to_string)
            .unwrap_or_default()
    };
    assert!(
        line(&facts, "hand.opening ").contains("0 mm .. 50 mm"),
        "{facts}"
    );
    ok(&mut s, "set hand.opening = 10 mm .. 70 mm");
    let facts = ok(&mut s, "facts");
    assert!(
        line(&facts, "hand.min_opening ").contains("10 mm  (computed"),
        "{facts}"
    );
    // The end set by hand stays as given.
    assert!(
        line(&facts, "hand.max_opening ").contains("50 mm  (given"),
        "{facts}"
    );
}
