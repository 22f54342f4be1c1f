//! The HTML reports in a real browser: headless Chromium loads each report, and the test fails
//! on any console message (a script error, a blocked load under the report's
//! Content-Security-Policy, a bad resource) or when the page does not render its three
//! diagrams. A page that logs an error is checked first, so that a browser whose console
//! does not reach stderr cannot pass silently.
//!
//! Needs `chromium` on the PATH (Debian: `apt-get install -y chromium`), or its path in
//! `PREHENSILE_CHROMIUM`; without it the test prints why it is skipped and passes, unless
//! `PREHENSILE_REQUIRE_CHROMIUM` is set (as `.ci/run` does), when a missing browser fails it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TIMEOUT: Duration = Duration::from_secs(120);

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("PREHENSILE_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser", "google-chrome"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prehensile-browser-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// What the browser printed.
struct Run {
    stdout: String,
    stderr: String,
}

/// Runs the browser on `page` with `mode` (`--dump-dom` or `--screenshot=...`), killing it
/// after the timeout. Its output goes to files: a page's DOM overflows a pipe nobody reads.
fn browse(browser: &Path, profile: &Path, page: &Path, mode: &str) -> Run {
    let url = format!("file://{}", page.display());
    let out_path = profile.with_extension("stdout");
    let err_path = profile.with_extension("stderr");
    let out = std::fs::File::create(&out_path).expect("stdout file");
    let err = std::fs::File::create(&err_path).expect("stderr file");
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--window-size=1200,3000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(["--enable-logging=stderr", "--v=0", mode, &url])
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .spawn()
        .unwrap_or_else(|e| panic!("{} does not start: {e}", browser.display()));
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                panic!(
                    "{} did not finish within {TIMEOUT:?} on {url}",
                    browser.display()
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(100)),
            Err(e) => panic!("waiting for the browser: {e}"),
        }
    }
    let read =
        |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap_or_default()).into_owned();
    Run {
        stdout: read(&out_path),
        stderr: read(&err_path),
    }
}

/// The console messages in the browser's log (`...:INFO:CONSOLE:1] "message", source: ...`).
fn console(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .map(str::to_string)
        .collect()
}

#[test]
fn reports_render_in_chromium_without_console_errors() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("PREHENSILE_REQUIRE_CHROMIUM").is_none(),
            "PREHENSILE_REQUIRE_CHROMIUM is set but no chromium is on the PATH (apt-get install -y chromium)"
        );
        eprintln!(
            "skipped: no chromium on the PATH (apt-get install -y chromium, or set PREHENSILE_CHROMIUM)"
        );
        return;
    };
    let d = scratch("pages");
    // The detector first: a page that logs must be caught.
    let bad = d.join("bad.html");
    std::fs::write(
        &bad,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"/><title>bad</title></head><body><script>console.error('detector check'); missing();</script></body></html>",
    )
    .expect("page");
    let o = browse(&browser, &d.join("profile-bad"), &bad, "--dump-dom");
    let logged = console(&o.stderr);
    assert!(
        logged.iter().any(|l| l.contains("detector check")),
        "the browser's console does not reach stderr, so this test could not see errors: {}",
        o.stderr
    );

    // Two grips and a plan without one (no force angles to draw).
    for (name, problem, diagrams) in [
        ("mug", "examples/mug.grasp", 3),
        ("box_wall", "examples/box_wall.grasp", 3),
        ("corner", "tests/data/planner/corner_mu05.grasp", 2),
    ] {
        let page = d.join(format!("{name}.html"));
        let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["plan", problem, "--format", "html", "--output"])
            .arg(&page)
            .output()
            .expect("the binary runs");
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let profile = d.join(format!("profile-{name}"));
        let o = browse(&browser, &profile, &page, "--dump-dom");
        let logged = console(&o.stderr);
        assert!(
            logged.is_empty(),
            "{name}: the console says\n{}",
            logged.join("\n")
        );
        let dom = &o.stdout;
        assert!(
            dom.contains("<title>Grasp plan: "),
            "{name}: the page did not load: {dom}"
        );
        assert_eq!(
            dom.matches("<svg ").count(),
            diagrams,
            "{name}: the diagrams"
        );
        let shot = d.join(format!("{name}.png"));
        let o = browse(
            &browser,
            &profile,
            &page,
            &format!("--screenshot={}", shot.display()),
        );
        let logged = console(&o.stderr);
        assert!(
            logged.is_empty(),
            "{name}: the console says\n{}",
            logged.join("\n")
        );
        let png = std::fs::read(&shot).expect("a screenshot");
        assert!(
            png.starts_with(b"\x89PNG") && png.len() > 50_000,
            "{name}: an empty page?"
        );
    }
}
