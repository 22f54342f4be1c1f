//! Running the binary from a test as a user would: from the repository root, with arguments and,
//! when given, text on standard input. Included with `#[path]` by the test files that use it.
#![allow(dead_code)] // each test file uses its own part

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// The repository root, where the examples' relative paths start.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `prehensile ARGS` from the repository root, standard input empty.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(root())
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("the binary runs")
}

/// `prehensile ARGS` from the repository root with `input` on standard input.
pub fn run_with_input(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(root())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    if let Some(mut stdin) = child.stdin.take() {
        // A run that stops early (a bad flag, `quit`) closes its input: not an error here.
        let _ = stdin.write_all(input.as_bytes());
    }
    child.wait_with_output().expect("the binary ends")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
