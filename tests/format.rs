//! The formatter's layout, pinned case by case: each `tests/format/NAME.in.EXT` formats to
//! exactly `tests/format/NAME.out.EXT` (byte for byte), and the output is a fixed point. One case
//! or more per layout rule of `crates/dsl/src/format.rs`'s header; the case's name says which.
//!
//! After a deliberate change of layout, `PREHENSILE_BLESS=1 cargo test --test format` rewrites
//! the `.out` files; review their diff before committing it.

use std::fs;
use std::path::{Path, PathBuf};

use prehensile::dsl::format_source;

fn cases() -> Vec<(String, PathBuf, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/format");
    let mut out: Vec<(String, PathBuf, PathBuf)> = fs::read_dir(&dir)
        .expect("tests/format")
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let (stem, ext) = name.split_once(".in.")?;
            let expected = dir.join(format!("{stem}.out.{ext}"));
            Some((stem.to_string(), e.path(), expected))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn every_case_formats_to_its_expected_output() {
    let bless = std::env::var_os("PREHENSILE_BLESS").is_some();
    let cases = cases();
    assert!(cases.len() >= 15, "the cases are missing: {}", cases.len());
    let mut failures = Vec::new();
    for (name, input, expected) in &cases {
        let text = fs::read_to_string(input).expect("input");
        let got = match format_source(&text) {
            Ok(s) => s,
            Err(d) => {
                failures.push(format!("{name}: the input does not format: {d:?}"));
                continue;
            }
        };
        if bless {
            fs::write(expected, &got).expect("write expected");
            continue;
        }
        let want = fs::read_to_string(expected)
            .unwrap_or_else(|_| panic!("{name}: no {}", expected.display()));
        if got != want {
            failures.push(format!(
                "{name}: formatted differently\n--- expected\n{want}\n--- got\n{got}"
            ));
        }
        // Formatting what the formatter wrote changes nothing.
        match format_source(&want) {
            Ok(again) if again == want => {}
            Ok(again) => failures.push(format!("{name}: not a fixed point:\n{again}")),
            Err(d) => failures.push(format!("{name}: the expected output does not parse: {d:?}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Every layout rule of the formatter's header has a case (by the case's name).
#[test]
fn each_layout_rule_has_a_case() {
    let names: Vec<String> = cases().into_iter().map(|(n, _, _)| n).collect();
    for rule in [
        "indent_one_per_line",
        "blank_line_between_items",
        "properties_one_per_line",
        "canonical_numbers",
        "canonical_units",
        "parentheses_only_for_precedence",
        "trailing_comment_stays",
        "comment_before_next_statement",
        "comment_before_closing",
        "comment_at_end_of_file",
        "comment_blank_line_kept",
        "long_list_broken",
    ] {
        assert!(names.iter().any(|n| n == rule), "no case for {rule}");
    }
}
