//! The README's transcripts run for real, so the documentation cannot drift from the binary.
//!
//! A transcript is a fenced block whose first line starts with `$ `: each `$ ` line is a shell
//! command, the lines after it until the next command are what it prints (stdout and stderr
//! together). A line `...` alone stands for any number of lines and a `...` inside a line for any
//! text (snapbox's `[..]`), as the README says: outputs are real, trimmed where `...` shows it.
//! `$ cat FILE` of a file the repository does not have shows the file: its output is written to
//! FILE first. Commands run in a temporary folder where `examples`, `rules`, `taxonomy` and
//! `tests` point into the repository, with the built binary first on the `PATH`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Transcripts not run, by their first command, and why. Each must still be in the README.
const NOT_RUN: &[(&str, &str)] = &[(
    "prehensile plan block.grasp",
    "block.grasp is described in a comment, not shipped",
)];

#[derive(Debug)]
struct Transcript {
    /// 1-based line of the fence in README.md.
    line: usize,
    /// The commands and their expected output, in order.
    steps: Vec<(String, Vec<String>)>,
}

fn transcripts(readme: &str) -> Vec<Transcript> {
    let mut out = Vec::new();
    let mut lines = readme.lines().enumerate();
    while let Some((i, line)) = lines.next() {
        if !line.starts_with("```") {
            continue;
        }
        let mut body = Vec::new();
        for (_, l) in lines.by_ref() {
            if l.starts_with("```") {
                break;
            }
            body.push(l.to_string());
        }
        if !body.first().is_some_and(|l| l.starts_with("$ ")) {
            continue;
        }
        let mut steps: Vec<(String, Vec<String>)> = Vec::new();
        // Whether the last command goes on on the next line (a trailing `\` or an open quote).
        let mut continued = false;
        for l in body {
            if continued {
                if let Some(last) = steps.last_mut() {
                    last.0.push('\n');
                    last.0.push_str(&l);
                    continued = continues(&last.0);
                }
                continue;
            }
            match l.strip_prefix("$ ") {
                Some(cmd) => {
                    continued = continues(cmd);
                    steps.push((cmd.to_string(), Vec::new()));
                }
                None => {
                    if let Some(last) = steps.last_mut() {
                        last.1.push(l);
                    }
                }
            }
        }
        out.push(Transcript { line: i + 1, steps });
    }
    out
}

/// `a; b` as `a` and `b` (outside quotes), so that each one's standard error follows its own
/// output.
fn split_sequence(cmd: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    for c in cmd.chars() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, ';') => {
                out.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    out.push(cur);
    out.into_iter().filter(|c| !c.trim().is_empty()).collect()
}

fn continues(cmd: &str) -> bool {
    cmd.ends_with('\\') || cmd.matches('\'').count() % 2 == 1
}

/// The README's trimming as snapbox's wildcards.
fn pattern(lines: &[String]) -> String {
    let mut s = String::new();
    for l in lines {
        if l.trim() == "..." {
            s.push_str("...\n");
        } else {
            s.push_str(&l.replace("...", "[..]"));
            s.push('\n');
        }
    }
    s
}

fn workdir(root: &Path) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    for name in ["examples", "rules", "taxonomy", "tests"] {
        #[cfg(unix)]
        std::os::unix::fs::symlink(root.join(name), dir.path().join(name)).expect("symlink");
    }
    dir
}

/// Runs a transcript's commands in one shell (so `echo $?` sees the command before it); each
/// command's standard output, then its standard error. `ls` lists in columns, as on a terminal.
fn run(cmds: &[&str], cwd: &Path, bin_dir: &Path) -> String {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![bin_dir.to_path_buf()];
    paths.extend(std::env::split_paths(&path));
    let mut script = String::from("ls() { command ls -C \"$@\"; }\n");
    for cmd in cmds.iter().flat_map(|c| split_sequence(c)) {
        script.push_str(&format!(
            "{{ {cmd}\n}} 2> .stderr; rc=$?; cat .stderr; rm -f .stderr; (exit $rc)\n"
        ));
    }
    let o = Command::new("bash")
        .arg("-c")
        .arg(script)
        .current_dir(cwd)
        .env("PATH", std::env::join_paths(paths).expect("PATH"))
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100")
        .output()
        .expect("bash");
    // The README keeps no trailing blanks.
    let text = String::from_utf8_lossy(&o.stdout);
    let mut out: String = text
        .lines()
        .map(|l| format!("{}\n", l.trim_end()))
        .collect();
    if out.is_empty() {
        out.push('\n');
    }
    out
}

#[test]
fn readme_transcripts_are_real_output() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_prehensile"));
    let bin_dir = bin.parent().expect("the binary's folder");
    let all = transcripts(&readme);
    assert!(all.len() >= 15, "found only {} transcripts", all.len());
    for (first, why) in NOT_RUN {
        assert!(
            all.iter().any(|t| t.steps[0].0.starts_with(first)),
            "NOT_RUN names `{first}` ({why}), which the README no longer has"
        );
    }
    let mut failures = Vec::new();
    let mut ran = 0;
    for t in &all {
        if NOT_RUN.iter().any(|(f, _)| t.steps[0].0.starts_with(f)) {
            continue;
        }
        let dir = workdir(&root);
        let mut expected = Vec::new();
        for (cmd, output) in &t.steps {
            expected.extend(output.iter().cloned());
            if let Some(file) = cmd.strip_prefix("cat ") {
                let path = dir.path().join(file.trim());
                if !path.exists() && !root.join(file.trim()).exists() {
                    let mut text = output.join("\n");
                    text.push('\n');
                    std::fs::write(&path, text).expect("write the shown file");
                }
            }
        }
        let cmds: Vec<&str> = t.steps.iter().map(|(c, _)| c.as_str()).collect();
        let actual = run(&cmds, dir.path(), bin_dir);
        if expected.is_empty() {
            expected.push(String::new());
        }
        ran += 1;
        let result = snapbox::Assert::new().try_eq(
            Some(&format!("README.md:{}", t.line)),
            actual.into(),
            pattern(&expected).into(),
        );
        if let Err(e) = result {
            failures.push(format!("README.md:{} `{}`:\n{e}", t.line, t.steps[0].0));
        }
    }
    assert!(ran >= 15, "ran only {ran} transcripts");
    assert!(
        failures.is_empty(),
        "{} of {ran} transcripts differ from the real output:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn wildcards_follow_the_readme() {
    let p = pattern(&["a ...".to_string(), "...".to_string(), "b".to_string()]);
    assert_eq!(p, "a [..]\n...\nb\n");
    snapbox::Assert::new().eq("a 1 2\nx\ny\nb\n", p);
}
