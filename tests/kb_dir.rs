//! Loading a knowledge base from a folder, its errors, and `check` against it.

use std::path::{Path, PathBuf};
use std::process::Command;

use prehensile::builtins::registry;
use prehensile::kb::KnowledgeBase;

fn mini() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/kb/mini")
}

/// A scratch copy of the mini knowledge base, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("prehensile-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for sub in ["taxonomy", "rules"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
            for e in std::fs::read_dir(mini().join(sub)).unwrap() {
                let e = e.unwrap();
                std::fs::copy(e.path(), dir.join(sub).join(e.file_name())).unwrap();
            }
        }
        Scratch(dir)
    }
    fn edit(&self, rel: &str, from: &str, to: &str) {
        let p = self.0.join(rel);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains(from), "{from}");
        std::fs::write(&p, text.replace(from, to)).unwrap();
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn folder_loads_in_path_order() {
    let kb =
        KnowledgeBase::from_dir(&mini(), &registry()).unwrap_or_else(|e| panic!("{}", e.render()));
    let paths: Vec<&str> = kb.files().iter().map(|f| f.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "rules/library.facts",
            "rules/mini.rules",
            "rules/schema.facts",
            "taxonomy/mini.tax"
        ]
    );
    assert_eq!(kb.program().rules().len(), 10);
    assert_eq!(kb.program().rules()[0].name.as_ref(), "long_part");
    assert_eq!(
        kb.program().rules()[0].location.to_string(),
        "rules/mini.rules:3:1"
    );
    assert_eq!(kb.hands().len(), 2);
    assert_eq!(
        kb.friction().lookup("wood", "rubber").map(|e| e.mu),
        Some(1.0)
    );
    let jaw = kb.hand("jaw").unwrap();
    assert_eq!(
        jaw.get("realises").unwrap().to_string(),
        "[mini.thumb_index]"
    );
    assert_eq!(
        kb.schema("object")
            .and_then(|s| s.slot("mass"))
            .map(|s| s.ty.as_str()),
        Some("mass")
    );
}

#[test]
fn errors_point_into_the_files() {
    let s = Scratch::new("kb-error");
    s.edit(
        "rules/mini.rules",
        "suggest mini.medium_wrap cf 0.5",
        "suggest mini.medium_wrapp cf 0.5",
    );
    let err = KnowledgeBase::from_dir(&s.0, &registry()).unwrap_err();
    let text = err.render();
    assert!(text.contains("rules/mini.rules:26:16"), "{text}");
    assert!(text.contains("medium_wrapp"), "{text}");
    assert!(
        err.to_string()
            .starts_with("the knowledge base does not load: 1 error"),
        "{err}"
    );

    let empty = std::env::temp_dir().join(format!("prehensile-empty-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let err = KnowledgeBase::from_dir(&empty, &registry()).unwrap_err();
    let _ = std::fs::remove_dir_all(&empty);
    assert!(
        err.to_string().contains("holds no knowledge-base files"),
        "{err}"
    );
}

#[test]
fn check_shadows_the_knowledge_base_file_of_the_same_path() {
    let s = Scratch::new("kb-shadow");
    // An edited copy of rules/mini.rules: the copy is checked instead of the original, so its
    // rules are not duplicates of the originals, and its error is reported.
    s.edit(
        "rules/mini.rules",
        "object.mass > 400 g",
        "object.mass > 400 mm",
    );
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .arg("check")
        .arg("--kb")
        .arg(mini())
        .arg(s.0.join("rules/mini.rules"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("E0201"), "{err}");
    assert!(
        !err.contains("twice") && !err.contains("duplicate"),
        "{err}"
    );
    assert!(err.contains("checked 1 file: 1 error"), "{err}");
    // The originals check clean with the knowledge base as context.
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "check",
            "--kb",
            "tests/data/kb/mini",
            "tests/data/kb/cases",
            "tests/data/kb/problems/hammer.grasp",
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn shipped_files_check_clean_with_builtins() {
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["check", "rules", "taxonomy", "tests/cases"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains(" 0 errors"), "{err}");
}

/// A copy of the shipped knowledge base (rules/, taxonomy/) in a fresh folder.
fn shipped_copy(tag: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("prehensile-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for sub in ["rules", "taxonomy"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for e in std::fs::read_dir(root.join(sub)).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), dir.join(sub).join(e.file_name())).unwrap();
        }
    }
    dir
}

fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_clone_layout_reads_rules_and_taxonomy_only_and_says_when_they_differ() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cases = root.join("tests/cases").display().to_string();
    let dir = shipped_copy("layout");
    // A broken rule file elsewhere in the folder, as the fixtures under tests/data are.
    std::fs::create_dir_all(dir.join("tests/data")).unwrap();
    std::fs::write(dir.join("tests/data/broken.rules"), "rule {").unwrap();
    // Unchanged: no note, with or without --kb .
    let (code, out, err) = run_in(&dir, &["test", &cases]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(!err.contains("note:"), "{err}");
    let (code, out, err) = run_in(&dir, &["test", "--kb", ".", &cases]);
    assert_eq!(code, Some(0), "{out}{err}");
    // Edited: the embedded rules still pass, with a note naming the file; --kb . tests the edit.
    let f = dir.join("rules/function.rules");
    let text = std::fs::read_to_string(&f).unwrap();
    assert!(text.contains("suggest cutkosky.tripod cf 0.9"));
    std::fs::write(
        &f,
        text.replace(
            "suggest cutkosky.tripod cf 0.9",
            "suggest cutkosky.tripod cf 0.1",
        ),
    )
    .unwrap();
    let (code, _, err) = run_in(&dir, &["test", &cases]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("note: using the knowledge base built into this binary")
            && err.contains("rules/function.rules")
            && err.contains("--kb ."),
        "{err}"
    );
    let (code, out, _) = run_in(&dir, &["test", "--kb", ".", &cases]);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("pen for writing"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn a_folder_of_links_is_a_knowledge_base() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("prehensile-links-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for sub in ["rules", "taxonomy"] {
        std::os::unix::fs::symlink(root.join(sub), dir.join(sub)).unwrap();
    }
    // A loop must not hang the walk.
    std::os::unix::fs::symlink(&dir, dir.join("rules_loop")).unwrap();
    let kb =
        KnowledgeBase::from_dir(&dir, &registry()).unwrap_or_else(|e| panic!("{}", e.render()));
    let embedded = KnowledgeBase::embedded(&registry()).unwrap();
    assert_eq!(kb.files().len(), embedded.files().len());
    let outside = std::env::temp_dir().join(format!("prehensile-links-kb-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&outside);
    std::fs::create_dir_all(&outside).unwrap();
    std::os::unix::fs::symlink(&dir, outside.join("kb")).unwrap();
    std::os::unix::fs::symlink(outside.join("kb"), outside.join("kb").join("again")).ok();
    let nested =
        KnowledgeBase::from_dir(&outside, &registry()).unwrap_or_else(|e| panic!("{}", e.render()));
    assert_eq!(nested.files().len(), embedded.files().len());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&outside);
}

#[test]
fn build_findings_are_coded_diagnostics_in_their_files() {
    // A friction pair already in another table: the build keeps the first and warns (W0900),
    // rendered through codespan like the checker's findings, pointing into the file.
    let mut files = prehensile::kb::sources_in_dir(&mini()).expect("the mini knowledge base");
    files.push((
        "rules/again.facts".to_string(),
        "friction again \"A pair given twice\" {\n  metal, metal: 0.3\n}\n".to_string(),
    ));
    let kb = KnowledgeBase::from_sources(files, &registry())
        .unwrap_or_else(|e| panic!("{}", e.render()));
    let (diags, sources) = kb.diagnostics();
    let text = prehensile::dsl::diagnostic::render_plain(diags, sources);
    assert!(
        text.contains("warning[W0900]: friction pair metal, metal is already in table `test`"),
        "{text}"
    );
    assert!(text.contains("--> rules/again.facts:2:3"), "{text}");
    assert_eq!(
        kb.friction().lookup("metal", "metal").map(|e| e.mu),
        Some(0.2)
    );
}
