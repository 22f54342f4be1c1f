//! `prehensile repl` end to end: the FILE argument, piped input and its exit codes, a bad
//! `--kb`, and `reload` after an edit made while the session runs.

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Output, Stdio};

#[path = "support/cli.rs"]
mod cli;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn repl(args: &[&str], stdin: &str) -> Output {
    cli::run_with_input(&[&["repl"], args].concat(), stdin)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn file_argument_is_loaded_first() {
    let o = repl(
        &["--kb", "tests/data/repl/kb", "tests/data/repl/hammer.grasp"],
        "choose\n",
    );
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        out.starts_with("loaded tests/data/repl/hammer.grasp\n"),
        "{out}"
    );
    assert!(out.contains("chosen: toy.medium_wrap"), "{out}");
    // No prompt, no banner, no colour when the input is not a terminal.
    assert!(!out.contains("prehensile>"), "{out}");
    assert!(!out.contains('\x1b'), "{out}");
}

#[test]
fn a_failed_entry_makes_the_exit_code_one_and_goes_to_stderr() {
    let o = repl(
        &["--kb", "tests/data/repl/kb"],
        "load tests/data/repl/hammer.grasp\nwhy-not toy.nothing\nchoose\n",
    );
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("error: taxonomy `toy` has no node `toy.nothing`"),
        "{err}"
    );
    // The session went on after the mistake.
    assert!(text(&o.stdout).contains("chosen: toy.medium_wrap"));
}

#[test]
fn a_bad_file_argument_counts_as_a_failed_entry() {
    let o = repl(
        &["--kb", "tests/data/repl/kb", "tests/data/repl/none.grasp"],
        "help\n",
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("tests/data/repl/none.grasp: no such file"));
}

#[test]
fn quit_stops_reading() {
    let o = repl(&["--kb", "tests/data/repl/kb"], "quit\nchose\n");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(o.stderr.is_empty());
}

#[test]
fn an_unfinished_block_at_the_end_of_input_is_a_syntax_error() {
    let o = repl(&["--kb", "tests/data/repl/kb"], "object o {\n  mass 1 kg\n");
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("error[E0001]"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn a_knowledge_base_that_does_not_load_is_an_input_error() {
    let o = repl(&["--kb", "tests/data/repl/no_such_kb"], "help\n");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("prehensile repl: error:"));
}

#[test]
fn the_shipped_knowledge_base_is_the_default() {
    let o = repl(
        &[],
        "object mug { shape cylinder(diameter: 80 mm, length: 95 mm)  mass 350 g  material ceramic }\n\
         task pour { force: low  dexterity: 40%  sensitivity: 30% }\nhand robotiq_2f85\nchoose\n",
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("chosen: cutkosky."));
}

/// A running session: entries are written one batch at a time, and each batch's output is
/// read up to the line a final `trace` prints, so the test edits files between batches without
/// waiting on time.
struct Live {
    child: Child,
    stdin: ChildStdin,
    out: BufReader<std::io::PipeReader>,
}

impl Live {
    fn start(args: &[&str]) -> Live {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_prehensile"));
        cmd.current_dir(root())
            .arg("repl")
            .args(args)
            .stdin(Stdio::piped())
            .stdout(writer.try_clone().expect("a second writer"))
            .stderr(writer);
        let mut child = cmd.spawn().expect("the binary starts");
        drop(cmd);
        let stdin = child.stdin.take().expect("stdin is piped");
        Live {
            child,
            stdin,
            out: BufReader::new(reader),
        }
    }

    fn batch(&mut self, entries: &str) -> String {
        writeln!(self.stdin, "{entries}\ntrace").expect("the session reads");
        self.stdin.flush().expect("the session reads");
        let mut got = String::new();
        loop {
            let mut line = String::new();
            let n = self.out.read_line(&mut line).expect("the session writes");
            assert!(n > 0, "the session ended early:\n{got}");
            if line.starts_with("trace is ") {
                return got;
            }
            got.push_str(&line);
        }
    }

    fn finish(mut self) -> Option<i32> {
        writeln!(self.stdin, "quit").expect("the session reads");
        drop(self.stdin);
        self.child.wait().expect("the session ends").code()
    }
}

#[test]
fn reload_through_the_binary_after_an_edit() {
    let kb = tempfile::tempdir().expect("a temporary folder");
    let src = root().join("tests/data/repl/kb");
    for sub in ["rules", "taxonomy"] {
        std::fs::create_dir_all(kb.path().join(sub)).expect("a folder");
        for e in std::fs::read_dir(src.join(sub)).expect("the toy kb reads") {
            let e = e.expect("an entry");
            std::fs::copy(e.path(), kb.path().join(sub).join(e.file_name())).expect("a copy");
        }
    }
    let kb_arg = kb.path().display().to_string();
    let mut live = Live::start(&["--kb", &kb_arg, "tests/data/repl/hammer.grasp"]);
    let first = live.batch("set object.mass = 300 g\nchoose");
    assert!(first.contains("chosen: toy.medium_wrap"), "{first}");

    let file = kb.path().join("rules/toy.rules");
    let rules = std::fs::read_to_string(&file).expect("the rules read");
    let edited = format!(
        "{rules}\nrule pounding_tripod\n  \"Pounding in a tripod (REPL test).\"\nwhen\n  task.action == pound\nthen\n  suggest toy.tripod cf 0.95\nend\n"
    );
    std::fs::write(&file, &edited).expect("the rules write");
    let second = live.batch("reload\nchoose\nfacts object.mass");
    assert!(
        second.contains("+ rule pounding_tripod (rules/toy.rules)"),
        "{second}"
    );
    assert!(second.contains("chosen: toy.tripod"), "{second}");
    assert!(
        second.contains("object.mass = 300 g  (given at <repl:2>:1:19)"),
        "{second}"
    );

    std::fs::write(&file, edited.replace("task.action", "task.acton")).expect("the rules write");
    let third = live.batch("reload\nchoose");
    assert!(
        third.contains("error[E0103]: unknown slot `acton` of `task`"),
        "{third}"
    );
    assert!(third.contains("reload failed"), "{third}");
    assert!(third.contains("chosen: toy.tripod"), "{third}");
    assert_eq!(live.finish(), Some(1));
}
