//! `prehensile test` end to end.

use std::process::{Command, Output};

fn test(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("test")
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn passing_cases_exit_0_and_count() {
    let o = test(&[
        "--kb",
        "tests/data/kb/mini",
        "tests/data/kb/cases/pass.case",
    ]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert_eq!(out.lines().last(), Some("2 passed, 0 failed"));
}

#[test]
fn failures_show_expected_actual_and_the_explanation() {
    let o = test(&["--kb", "tests/data/kb/mini", "tests/data/kb/cases"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert_eq!(out.lines().last(), Some("2 passed, 1 failed"));
    assert!(
        out.contains("FAIL tests/data/kb/cases/fail.case:2:1 \"hammer expected in a tripod\""),
        "{out}"
    );
    assert!(
        out.contains(
            "    expected: chosen grasp mini.tripod\n    actual:   mini.medium_wrap (belief 0.8)"
        ),
        "{out}"
    );
    assert!(
        out.contains("task.dexterity is 0.1, needs > 75% (= 0.75)"),
        "the failed condition with actual against required: {out}"
    );
    assert!(
        out.contains("    expected: object.mass < 100 g\n    actual:   object.mass = 450 g"),
        "{out}"
    );
    assert!(
        out.contains("  explanation:\n    object: hammer   hand: palm   taxonomy: mini"),
        "{out}"
    );
    // Passing expectations of the failing case are not listed.
    assert!(!out.contains("expect grasp mini.medium_wrap"));
}

#[test]
fn shipped_cases_pass_by_default() {
    let o = test(&[]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    let last = out.lines().last().unwrap_or_default();
    assert!(last.ends_with(" passed, 0 failed"), "{last}");
}

#[test]
fn unreadable_path_exits_2() {
    let o = test(&["tests/data/kb/cases/none_such.case"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_case_that_does_not_check_is_reported_and_not_run() {
    // The engine compiles only checked expressions: a case with a checker error fails with the
    // checker's diagnostic, and the file's other cases still run.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("typo.case");
    let text = r#"case "a typo in a builtin" {
  object marble { shape sphere(diameter: 16 mm)  mass 5 g  material metal }
  task place { force: low  dexterity: 50%  sensitivity: 50% }
  hand jaw
  expect fact atna(1) > 0
}

case "marble in the jaw" {
  object marble { shape sphere(diameter: 16 mm)  mass 5 g  material metal }
  task place { force: low  dexterity: 50%  sensitivity: 50% }
  hand jaw
  expect grasp mini.thumb_index
}
"#;
    std::fs::write(&path, text).expect("the case file is written");
    let file = path.to_string_lossy().into_owned();
    let o = test(&["--kb", "tests/data/kb/mini", &file]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert_eq!(out.lines().last(), Some("1 passed, 1 failed"), "{out}");
    assert!(out.contains("FAIL error[E0104]"), "{out}");
    assert!(out.contains("atna"), "{out}");
    assert!(out.contains("did you mean `atan`?"), "{out}");
    assert!(!out.contains("internal error"), "{out}");
}
