//! REPL sessions run from scripts through the binary: each tests/data/repl/NAME.txt is piped to
//! `prehensile repl --kb tests/data/repl/kb`, and what it prints (standard output and error
//! merged, in the order a terminal shows them) must equal NAME.out beside it; the exit code must
//! be the one the script's `// expect exit N` line names. Run with `PREHENSILE_BLESS=1` to
//! rewrite the .out files after an intended change (and read the diff before committing).

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary with `stdin` piped from a file; returns the merged output and the exit code.
fn run(args: &[&str], stdin: &Path) -> (String, Option<i32>) {
    let (mut reader, writer) = std::io::pipe().expect("a pipe");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_prehensile"));
    cmd.current_dir(root())
        .args(args)
        .env_remove("NO_COLOR")
        .stdin(Stdio::from(File::open(stdin).expect("the script opens")))
        .stdout(writer.try_clone().expect("a second writer"))
        .stderr(writer);
    let mut child = cmd.spawn().expect("the binary starts");
    // The command holds the pipe's write ends: drop it so that reading ends with the child.
    drop(cmd);
    let mut out = String::new();
    reader.read_to_string(&mut out).expect("the output is text");
    let status = child.wait().expect("the binary ends");
    (out, status.code())
}

fn expected_exit(script: &str) -> Option<i32> {
    script
        .lines()
        .find_map(|l| l.trim().strip_prefix("// expect exit "))
        .and_then(|n| n.trim().parse().ok())
}

fn scripts() -> Vec<PathBuf> {
    let dir = root().join("tests/data/repl");
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/data/repl is readable")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_script_prints_what_its_out_file_says() {
    let bless = std::env::var_os("PREHENSILE_BLESS").is_some();
    let scripts = scripts();
    assert!(scripts.len() >= 4, "the scripts are missing: {scripts:?}");
    let mut failures = Vec::new();
    for script in &scripts {
        let text = std::fs::read_to_string(script).expect("the script reads");
        let want_exit = expected_exit(&text);
        assert!(
            want_exit.is_some(),
            "{} needs a `// expect exit N` line",
            script.display()
        );
        let (out, code) = run(&["repl", "--kb", "tests/data/repl/kb"], script);
        let expected_path = script.with_extension("out");
        if bless {
            std::fs::write(&expected_path, &out).expect("the .out file writes");
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if out != expected {
            failures.push(format!(
                "{}: the output differs from {}\n--- got ---\n{out}--- end ---",
                script.display(),
                expected_path.display()
            ));
        }
        if code != want_exit {
            failures.push(format!(
                "{}: exit code {code:?}, expected {want_exit:?}",
                script.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_same_script_prints_the_same_bytes() {
    let script = root().join("tests/data/repl/basics.txt");
    let a = run(&["repl", "--kb", "tests/data/repl/kb"], &script);
    let b = run(&["repl", "--kb", "tests/data/repl/kb"], &script);
    assert_eq!(a, b);
}

/// `why object.schlesinger` and `why task.napier` answer from the shipped rules
/// (rules/human.rules): the class, the rule that derived it and the facts it matched. Lines are
/// checked rather than the whole output, which changes whenever a shipped rule does.
#[test]
fn why_explains_schlesinger_and_napier_from_the_shipped_rules() {
    let script = root().join("tests/data/repl/shipped/schlesinger.txt");
    let (out, code) = run(&["repl", "--kb", "."], &script);
    assert_eq!(code, Some(0), "{out}");
    let lines: Vec<&str> = out.lines().map(str::trim).collect();
    let after = |start: &str, want: &str| {
        let i = lines
            .iter()
            .position(|l| *l == start)
            .unwrap_or_else(|| panic!("no line `{start}` in:\n{out}"));
        assert!(
            lines[i..].iter().take(12).any(|l| l.contains(want)),
            "`{want}` does not follow `{start}` in:\n{out}"
        );
    };
    // The bottle: a prismatic part, wrapped round its axis; carried without force.
    after(
        "object.schlesinger = cylindrical",
        "rule schlesinger_cylindrical",
    );
    after(
        "object.schlesinger = cylindrical",
        "object.prismatic = true",
    );
    after("task.napier = power", "rule napier_power");
    // The card replaces the bottle: a sheet, held against the side of the index finger.
    after("object.schlesinger = lateral", "rule schlesinger_lateral");
    after("object.schlesinger = lateral", "object.thin = true");
    after("task.napier = precision", "rule napier_precision");
    assert!(
        !out.contains("error"),
        "the session printed an error:\n{out}"
    );
}
