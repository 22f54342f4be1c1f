//! The editor grammars against the parser: the TextMate grammar's keywords are the grammar's
//! `kw_` rules, its word operators the word operators of `infix_op`, its file types the
//! language's extensions; the language server completes the same keywords; and the VS Code
//! extension names files that exist.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The words of the parser's `kw_NAME = @{ "word" ~ !ident_char }` rules.
fn parser_keywords() -> BTreeSet<String> {
    let pest = read(&root().join("crates/dsl/src/grammar.pest"));
    pest.lines()
        .filter_map(|l| {
            let rest = l.trim_start().strip_prefix("kw_")?;
            let (_, body) = rest.split_once("@{")?;
            let word = body.trim_start().strip_prefix('"')?.split('"').next()?;
            Some(word.to_string())
        })
        .collect()
}

/// The words of `infix_op` and `prefix_op` that are words, not symbols.
fn parser_word_operators() -> BTreeSet<String> {
    let pest = read(&root().join("crates/dsl/src/grammar.pest"));
    let start = pest.find("prefix_op = ").expect("prefix_op");
    let end = start
        + pest[start..]
            .find("// The bracketed")
            .unwrap_or(pest.len() - start);
    let mut out = BTreeSet::new();
    for part in pest[start..end].split('"').skip(1).step_by(2) {
        if part.chars().all(|c| c.is_ascii_alphabetic()) && !part.is_empty() {
            out.insert(part.to_string());
        }
    }
    out
}

fn grammar() -> Value {
    let path = root().join("editors/vscode/syntaxes/prehensile.tmLanguage.json");
    serde_json::from_str(&read(&path)).expect("the TextMate grammar is JSON")
}

/// The words of a `\b(?:a|b|c)\b` match.
fn alternation(g: &Value, rule: &str) -> BTreeSet<String> {
    let m = g["repository"][rule]["match"]
        .as_str()
        .unwrap_or_else(|| panic!("no repository.{rule}.match"));
    let inner = m
        .strip_prefix("\\b(?:")
        .and_then(|s| s.strip_suffix(")\\b"))
        .unwrap_or_else(|| panic!("{rule}: not \\b(?:...)\\b: {m}"));
    inner.split('|').map(str::to_string).collect()
}

#[test]
fn textmate_keywords_are_the_parsers() {
    let parser = parser_keywords();
    assert!(parser.len() > 30 && parser.contains("rule_out") && parser.contains("why_not"));
    let g = grammar();
    assert_eq!(alternation(&g, "keywords"), parser);
    // `not` and `in` are keywords too; `and` and `or` only operators.
    let words: BTreeSet<String> = parser_word_operators()
        .difference(&parser)
        .cloned()
        .collect();
    assert_eq!(words, BTreeSet::from(["and".to_string(), "or".to_string()]));
    assert_eq!(alternation(&g, "word-operators"), words);
    assert_eq!(
        alternation(&g, "constants"),
        BTreeSet::from(["true".to_string(), "false".to_string()])
    );
}

#[test]
fn the_language_server_completes_the_same_keywords() {
    let lsp: BTreeSet<String> = prehensile::lsp::complete::KEYWORDS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut want = parser_keywords();
    want.extend(parser_word_operators());
    assert_eq!(lsp, want);
}

#[test]
fn file_types_are_the_languages_extensions() {
    let extensions: Vec<String> = prehensile::dsl::source::FileKind::EXTENSIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let g = grammar();
    let types: Vec<String> = g["fileTypes"]
        .as_array()
        .expect("fileTypes")
        .iter()
        .filter_map(|v| v.as_str().map(str::to_string))
        .collect();
    assert_eq!(types, extensions);

    let dir = root().join("editors/vscode");
    let package: Value = serde_json::from_str(&read(&dir.join("package.json"))).expect("JSON");
    let language = &package["contributes"]["languages"][0];
    let dotted: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    assert_eq!(language["extensions"], serde_json::json!(dotted));
    for file in [
        package["main"].as_str(),
        language["configuration"].as_str(),
        package["contributes"]["grammars"][0]["path"].as_str(),
    ] {
        let file = file.expect("a path");
        assert!(dir.join(file).is_file(), "{file} is missing");
    }
    assert_eq!(
        package["contributes"]["grammars"][0]["scopeName"],
        g["scopeName"]
    );
    // The client starts the server as the CLI names it.
    let client = read(&dir.join("extension.js"));
    assert!(
        client.contains("[\"lsp\""),
        "extension.js does not start `prehensile lsp`"
    );
    let config: Value =
        serde_json::from_str(&read(&dir.join("language-configuration.json"))).expect("JSON");
    assert_eq!(config["comments"]["lineComment"], "//");
    assert_eq!(
        config["comments"]["blockComment"],
        serde_json::json!(["/*", "*/"])
    );
}
