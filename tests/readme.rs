//! The README's code that can drift: its library example is the crate's doc test (src/lib.rs).

use std::fs;
use std::path::Path;

/// The lines of the first fenced block opened with `opening` in `text`, without the fences.
fn fenced(text: &str, opening: &str, strip: &str) -> Option<Vec<String>> {
    let mut lines = text.lines();
    lines.find(|l| l.trim_start_matches(strip).trim_end() == opening)?;
    let body: Vec<String> = lines
        .map(|l| {
            l.strip_prefix(strip)
                .unwrap_or(l.trim_start_matches(strip.trim_end()))
                .to_string()
        })
        .take_while(|l| l.trim_end() != "```")
        .collect();
    Some(body)
}

#[test]
fn the_readme_library_example_is_the_crate_doc_test() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = fs::read_to_string(root.join("README.md")).expect("README.md");
    let lib = fs::read_to_string(root.join("src/lib.rs")).expect("src/lib.rs");
    let in_readme = fenced(&readme, "```rust", "").expect("a ```rust block in README.md");
    let in_lib = fenced(&lib, "```rust", "//! ").expect("a ```rust doc test in src/lib.rs");
    assert_eq!(
        in_readme, in_lib,
        "README.md's library example and src/lib.rs's doc test differ: change both"
    );
}
