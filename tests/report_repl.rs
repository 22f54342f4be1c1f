//! The REPL's `report PATH`: the session's report written by extension, Markdown with its
//! diagrams beside it, before and after `plan`; an unknown extension is refused.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_prehensile"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "prehensile-report-repl-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

#[test]
fn the_repl_writes_the_session_report() {
    let d = scratch("repl");
    let md = d.join("session.md");
    let html = d.join("session.html");
    let script = format!(
        "load examples/mug.grasp\nreport {}\nplan\nreport {}\nreport {}\n",
        md.display(),
        html.display(),
        d.join("session.txt").display()
    );
    let mut child = bin()
        .arg("repl")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the repl runs");
    if let Some(mut stdin) = child.stdin.take() {
        use std::io::Write as _;
        stdin.write_all(script.as_bytes()).expect("commands");
    }
    let o = child.wait_with_output().expect("the repl ends");
    let all = format!("{}{}", stdout(&o), stderr(&o));
    assert!(all.contains(&format!("wrote {}", md.display())), "{all}");
    assert!(all.contains(&format!("wrote {}", html.display())), "{all}");
    assert!(all.contains("cannot tell the report's format"), "{all}");
    // Before `plan`: the choice only, and its taxonomy diagram beside it.
    let before = std::fs::read_to_string(&md).expect("md");
    assert!(before.contains("No grip was planned"), "{before}");
    assert!(d.join("session.taxonomy.svg").is_file());
    assert!(!d.join("session.views.svg").exists());
    // After `plan`: the grip too.
    let after = std::fs::read_to_string(&html).expect("html");
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = roxmltree::Document::parse_with_options(&after, opts).expect("well-formed");
    assert!(
        doc.descendants()
            .any(|n| n.attribute("id") == Some("force-angle"))
    );
    assert!(
        after.contains("<p>Problem file examples/mug.grasp</p>"),
        "the problem file"
    );
}
