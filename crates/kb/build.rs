//! Embeds the shipped knowledge base (rules/ and taxonomy/) in the binary, so `prehensile` works
//! from any folder. Writes `$OUT_DIR/embedded_kb.rs`: a sorted table of (relative path, text).

use std::env;
use std::fs;
use std::path::{Path, PathBuf};

fn collect(dir: &Path, exts: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, exts, out);
        } else if path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| exts.contains(&e))
        {
            out.push(path);
        }
    }
}

fn main() {
    // The knowledge base's files live at the workspace root, two folders above this crate.
    let manifest =
        PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let root = manifest.join("../..");
    let mut files = Vec::new();
    for (dir, exts) in [
        ("rules", &["rules", "facts"][..]),
        ("taxonomy", &["tax"][..]),
    ] {
        println!("cargo:rerun-if-changed={}", root.join(dir).display());
        collect(&root.join(dir), exts, &mut files);
    }
    files.sort();
    let mut src = String::from(
        "/// The shipped files as (path relative to the repository, text), sorted by path.\npub static FILES: &[(&str, &str)] = &[\n",
    );
    for f in &files {
        let rel = f.strip_prefix(&root).expect("collected under the root");
        let rel = rel.to_string_lossy().replace('\\', "/");
        src.push_str(&format!(
            "    ({rel:?}, include_str!({:?})),\n",
            f.display().to_string()
        ));
        println!("cargo:rerun-if-changed={}", f.display());
    }
    src.push_str("];\n");
    let out =
        PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("embedded_kb.rs");
    fs::write(out, src).expect("OUT_DIR is writable");
}
