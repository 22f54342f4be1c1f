//! The layering rules of ARCHITECTURE.md, enforced on the source.
//!
//! Every `.rs` file under `src/` is read (comments and string literals blanked out), and every
//! path that leaves its module is checked against [`LAYERS`]: `crate::X` (and, in the binary,
//! `prehensile::X`), `super::` chains that climb to the crate root, and external crates (`geo::`,
//! `use geo;`, `::geo::`, `extern crate geo`). A violation names the file, the line and the rule.
//! The table here and the one in ARCHITECTURE.md must agree; a test compares them, so the document
//! cannot drift from what is enforced.

use std::collections::BTreeSet;
use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

/// Each module of `src/`: the crate modules it may name, and the confined external crates it may
/// use (Cargo names). `main` is the crate root: `src/main.rs` and `src/lib.rs`.
const LAYERS: &[(&str, &[&str], &[&str])] = &[
    ("units", &[], &[]),
    (
        "dsl",
        &["units"],
        &[
            "pest",
            "pest_derive",
            "codespan-reporting",
            "strsim",
            "tempfile",
        ],
    ),
    // clap: `taxonomy::Format` derives `clap::ValueEnum` (footnote (1) of ARCHITECTURE.md).
    ("taxonomy", &["dsl", "units"], &["petgraph", "clap"]),
    ("engine", &["dsl", "taxonomy", "units"], &["foldhash"]),
    ("kb", &["dsl", "engine", "taxonomy"], &[]),
    (
        "geometry",
        &[],
        &[
            "parry3d-f64",
            "nalgebra",
            "geo",
            "tobj",
            "stl_io",
            "foldhash",
        ],
    ),
    ("mechanics", &["units"], &["clarabel", "nalgebra"]),
    (
        "problem",
        &["dsl", "engine", "geometry", "kb", "units"],
        &[],
    ),
    (
        "builtins",
        &["dsl", "engine", "geometry", "mechanics", "problem", "units"],
        &[],
    ),
    (
        "evaluation",
        &["dsl", "engine", "kb", "problem", "taxonomy"],
        &[],
    ),
    (
        "planner",
        &[
            "builtins",
            "engine",
            "geometry",
            "kb",
            "mechanics",
            "problem",
            "units",
        ],
        &["nalgebra", "geo"],
    ),
    ("report", &["engine", "planner", "units"], &["geo"]),
    ("lsp", &["dsl", "kb", "units"], &["lsp-server", "lsp-types"]),
    (
        "repl",
        &[
            "builtins", "dsl", "engine", "kb", "planner", "problem", "report", "taxonomy", "units",
        ],
        &["rustyline"],
    ),
    (
        "cli",
        &[
            "builtins",
            "dsl",
            "engine",
            "evaluation",
            "kb",
            "lsp",
            "mechanics",
            "planner",
            "problem",
            "repl",
            "report",
            "taxonomy",
        ],
        &["clap", "rayon", "indicatif"],
    ),
    ("main", &["cli"], &["libc"]),
];

/// Crates any module may use: data and errors, and the dev-dependencies (test modules in src/).
const FREE_CRATES: &[&str] = &[
    "serde",
    "serde_json",
    "thiserror",
    "proptest",
    "insta",
    "criterion",
    "roxmltree",
    "snapbox",
];

fn layer(module: &str) -> Option<(&'static [&'static str], &'static [&'static str])> {
    LAYERS
        .iter()
        .find(|(m, _, _)| *m == module)
        .map(|(_, uses, ext)| (*uses, *ext))
}

/// Every confined external crate, as code names it (`parry3d-f64` -> `parry3d_f64`).
fn confined_crates() -> BTreeSet<String> {
    LAYERS
        .iter()
        .flat_map(|(_, _, ext)| ext.iter())
        .map(|c| c.replace('-', "_"))
        .collect()
}

/// One forbidden use found in a source text.
#[derive(Debug, Clone, PartialEq)]
struct Violation {
    line: usize,
    found: String,
    rule: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: `{}`: {}", self.line, self.found, self.rule)
    }
}

// ---------------------------------------------------------------------------------------------
// Reading the source: comments and literals blanked, then tokens with their lines.

/// The text with comments, string literals and char literals replaced by spaces (newlines kept,
/// so lines still count), so that `// crate::geometry` or `"parry3d_f64::"` are not uses.
fn blank_comments_and_literals(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out: Vec<char> = Vec::with_capacity(c.len());
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied();
        if ch == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if ch == '/' && next == Some('*') {
            let mut depth = 0usize;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.extend([' ', ' ']);
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.extend([' ', ' ']);
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if ch == 'r' && raw_string_start(&c, i) {
            // r"..." or r#"..."# (also after a `b`): ends at `"` and as many `#`.
            let mut hashes = 0;
            let mut j = i + 1;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            j += 1; // the opening quote
            while j < c.len() {
                if c[j] == '"' && (1..=hashes).all(|k| c.get(j + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            let end = j.min(c.len());
            out.extend(c[i..end].iter().map(|&x| blank(x)));
            i = end;
        } else if ch == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            if i < c.len() {
                out.push(' ');
                i += 1;
            }
        } else if ch == '\'' && char_literal_may_start(&c, i) {
            // A char literal ('x', '\n', '\u{1F600}', b'"'), or else a lifetime or label, kept.
            if next == Some('\\') {
                let mut j = i + 3;
                while j < c.len() && c[j] != '\'' && c[j] != '\n' {
                    j += 1;
                }
                let end = (j + 1).min(c.len());
                out.extend(c[i..end].iter().map(|&x| blank(x)));
                i = end;
            } else if c.get(i + 2) == Some(&'\'') {
                out.extend([' ', ' ', ' ']);
                i += 3;
            } else {
                out.push(ch);
                i += 1;
            }
        } else {
            out.push(ch);
            i += 1;
        }
    }
    out.into_iter().collect()
}

/// Whether a `'` at `i` can open a char literal: not inside an identifier, except the `b` of
/// a byte literal (`b'"'`).
fn char_literal_may_start(c: &[char], i: usize) -> bool {
    let is_ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    match i.checked_sub(1).map(|p| c[p]) {
        None => true,
        Some('b') => i < 2 || !is_ident(c[i - 2]),
        Some(p) => !is_ident(p),
    }
}

/// Whether the `r` at `i` starts a raw string: `r"`, `r#..."`, alone or after `b`, not inside
/// an identifier (`for`, `bar"` cannot occur, but `bar#` should not count either).
fn raw_string_start(c: &[char], i: usize) -> bool {
    let is_ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let before_ok = match i.checked_sub(1).map(|p| c[p]) {
        None => true,
        Some('b') => i < 2 || !is_ident(c[i - 2]),
        Some(p) => !is_ident(p),
    };
    if !before_ok {
        return false;
    }
    let mut j = i + 1;
    while c.get(j) == Some(&'#') {
        j += 1;
    }
    c.get(j) == Some(&'"')
}

#[derive(Debug, Clone, PartialEq)]
struct Token {
    text: String,
    line: usize,
}

fn tokens(clean: &str) -> Vec<Token> {
    let c: Vec<char> = clean.chars().collect();
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch.is_alphanumeric() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Token {
                text: c[start..i].iter().collect(),
                line,
            });
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push(Token {
                text: "::".into(),
                line,
            });
            i += 2;
        } else {
            out.push(Token {
                text: ch.to_string(),
                line,
            });
            i += 1;
        }
    }
    out
}

fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|ch| ch.is_alphabetic() || ch == '_')
}

/// One path of a use tree, with the line of its first segment.
type LinedPath = (Vec<String>, usize);

/// The paths of a use tree (or of a plain path) starting at token `j`: `a::b::{c, d::e}` gives
/// `[a, b, c]` and `[a, b, d, e]`. Returns the paths and the index just past the tree.
fn use_tree(t: &[Token], j: usize) -> (Vec<LinedPath>, usize) {
    match t.get(j).map(|x| x.text.as_str()) {
        Some("{") => {
            let mut paths = Vec::new();
            let mut k = j + 1;
            while k < t.len() && t[k].text != "}" {
                if t[k].text == "," {
                    k += 1;
                    continue;
                }
                let (sub, next) = use_tree(t, k);
                paths.extend(sub);
                k = if next > k { next } else { k + 1 };
            }
            (paths, (k + 1).min(t.len()))
        }
        Some(seg) if is_ident(seg) || seg == "*" => {
            let seg = seg.to_string();
            let line = t[j].line;
            if t.get(j + 1).is_some_and(|x| x.text == "::")
                && t.get(j + 2)
                    .is_some_and(|x| is_ident(&x.text) || x.text == "{" || x.text == "*")
            {
                let (sub, next) = use_tree(t, j + 2);
                let paths = sub
                    .into_iter()
                    .map(|(mut p, _)| {
                        p.insert(0, seg.clone());
                        (p, line)
                    })
                    .collect();
                (paths, next)
            } else {
                (vec![(vec![seg], line)], j + 1)
            }
        }
        _ => (Vec::new(), j),
    }
}

/// Keywords that can stand before a `::name` path that starts at the crate root or an extern
/// crate (`use ::geo::x`, `return ::geo::x()`), unlike a path segment (`a::geo`).
const KEYWORDS: &[&str] = &[
    "as", "box", "break", "const", "continue", "dyn", "else", "for", "if", "impl", "in", "let",
    "match", "move", "mut", "pub", "ref", "return", "static", "unsafe", "use", "where", "while",
];

// ---------------------------------------------------------------------------------------------
// The checker.

/// Checks one source text of `module`, whose file is the module path `file_path` (`["repl",
/// "help"]` for src/repl/help.rs, `["dsl"]` for src/dsl/mod.rs; empty for the crate root).
/// `binary` is true for src/main.rs, where the library is `prehensile::`.
fn check_text(module: &str, file_path: &[&str], binary: bool, src: &str) -> Vec<Violation> {
    check_source(module, file_path, binary, false, src)
}

/// As [`check_text`]; `member` is true for a file of a layer's own crate (crates/X/src), where
/// `crate::` and `super::` stay inside the layer and other layers are named as crates (`dsl::`).
fn check_source(
    module: &str,
    file_path: &[&str],
    binary: bool,
    member: bool,
    src: &str,
) -> Vec<Violation> {
    let Some((uses, ext)) = layer(module) else {
        return vec![Violation {
            line: 1,
            found: module.into(),
            rule: format!("module `{module}` is not in the layering table"),
        }];
    };
    let confined = confined_crates();
    let allowed_ext: BTreeSet<String> = ext.iter().map(|c| c.replace('-', "_")).collect();
    let t = tokens(&blank_comments_and_literals(src));
    let mut out = Vec::new();
    // The brace depths at which inline modules (`mod tests { .. }`) opened: each one deepens
    // the module path for `super::`.
    let mut inline: Vec<usize> = Vec::new();
    let mut depth = 0usize;

    let check_crate_path = |path: &[String], line: usize, out: &mut Vec<Violation>| {
        let Some(target) = path.first() else {
            return;
        };
        if target == module || target == "self" || target == "*" || uses.contains(&&**target) {
            return;
        }
        out.push(Violation {
            line,
            found: path.join("::"),
            rule: format!(
                "`{module}` may use only {}",
                if uses.is_empty() {
                    "no other module of the crate".to_string()
                } else {
                    uses.join(", ")
                }
            ),
        });
    };
    let check_extern = |name: &str, line: usize, out: &mut Vec<Violation>| {
        if confined.contains(name) && !allowed_ext.contains(name) {
            out.push(Violation {
                line,
                found: name.to_string(),
                rule: format!("the crate `{name}` is not allowed in `{module}`"),
            });
        }
    };

    let mut i = 0;
    while i < t.len() {
        let text = t[i].text.as_str();
        let line = t[i].line;
        let prev = i.checked_sub(1).map(|p| t[p].text.as_str());
        let next_is_path = t.get(i + 1).is_some_and(|x| x.text == "::");
        match text {
            "{" => depth += 1,
            "}" => {
                depth = depth.saturating_sub(1);
                if inline.last() == Some(&depth) {
                    inline.pop();
                }
            }
            "mod"
                if t.get(i + 1).is_some_and(|x| is_ident(&x.text))
                    && t.get(i + 2).is_some_and(|x| x.text == "{") =>
            {
                inline.push(depth);
            }
            _ => {}
        }
        // A path continues after `::` (`a::geo::x`, `Vec::<u8>::new`) and after `.`; only its
        // start is a use. A `::` after anything else starts a path at the root (`::geo::x`).
        let after_segment = i >= 2
            && (t[i - 2].text == ">"
                || (is_ident(&t[i - 2].text) && !KEYWORDS.contains(&t[i - 2].text.as_str())));
        let continues = prev == Some(".") || (prev == Some("::") && after_segment);
        let leading_colons = prev == Some("::") && !after_segment;
        if continues || !is_ident(text) {
            i += 1;
            continue;
        }
        if (text == "crate" || (binary && text == "prehensile")) && next_is_path {
            let (paths, end) = use_tree(&t, i + 2);
            for (p, at) in paths.iter().filter(|_| !member) {
                check_crate_path(p, *at, &mut out);
            }
            i = end.max(i + 1);
            continue;
        }
        if text == "super" && next_is_path {
            let mut k = i;
            let mut climbs = 0;
            while t.get(k).is_some_and(|x| x.text == "super")
                && t.get(k + 1).is_some_and(|x| x.text == "::")
            {
                climbs += 1;
                k += 2;
            }
            let here = file_path.len() + inline.len();
            let (paths, end) = use_tree(&t, k);
            if climbs >= here && !member {
                for (p, at) in &paths {
                    check_crate_path(p, *at, &mut out);
                }
            }
            i = end.max(i + 1);
            continue;
        }
        if text == "self" && next_is_path {
            let (_, end) = use_tree(&t, i + 2);
            i = end.max(i + 1);
            continue;
        }
        let named_alone = matches!(prev, Some("use"))
            || (prev == Some("crate") && i >= 2 && t[i - 2].text == "extern");
        // In a layer's crate Cargo already refuses a layer it does not depend on (a name like
        // `builtins` there is a module of its own).
        let checked_layer = layer(text).is_some() && !member;
        if checked_layer && (next_is_path || named_alone) && !leading_colons {
            // Another layer named as its crate (`dsl::ast::Expr`, `use geometry;`).
            let (paths, end) = use_tree(&t, i);
            for (p, at) in &paths {
                check_crate_path(p, *at, &mut out);
            }
            i = end.max(i + 1);
            continue;
        }
        if next_is_path || named_alone || leading_colons {
            check_extern(text, line, &mut out);
            if next_is_path {
                // Skip the rest of the path so its segments are not read as crates.
                let (_, end) = use_tree(&t, i);
                i = end.max(i + 1);
                continue;
            }
        }
        i += 1;
    }
    out
}

// ---------------------------------------------------------------------------------------------
// The source tree.

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module (first component under src/, `main` for the root files) and the module path of a
/// file.
fn module_of(rel: &Path) -> (String, Vec<String>) {
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if let Some(last) = parts.last_mut() {
        *last = last.trim_end_matches(".rs").to_string();
    }
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    match parts.as_slice() {
        [one] if one == "main" || one == "lib" => ("main".into(), Vec::new()),
        _ => (parts.first().cloned().unwrap_or_default(), parts),
    }
}

/// Every Rust file of the product: (module, module path inside it, is a layer crate's file,
/// display path, file). The root crate's `src/` holds `cli`, `repl` and `main`; each layer is
/// `crates/<layer>/src`, its `lib.rs` the layer's root.
fn product_files() -> Vec<(String, Vec<String>, bool, String, PathBuf)> {
    let mut out = Vec::new();
    let src = root().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for f in files {
        let rel = f.strip_prefix(&src).unwrap_or(&f).to_path_buf();
        let (module, path) = module_of(&rel);
        out.push((module, path, false, format!("src/{}", rel.display()), f));
    }
    for (layer, _, _) in LAYERS {
        let dir = root().join("crates").join(layer).join("src");
        if !dir.is_dir() {
            continue;
        }
        let mut files = Vec::new();
        rust_files(&dir, &mut files);
        for f in files {
            let rel = f.strip_prefix(&dir).unwrap_or(&f).to_path_buf();
            let (_, mut path) = module_of(&rel);
            if path.first().is_some_and(|p| p == "lib") {
                path.clear();
            }
            path.insert(0, layer.to_string());
            let shown = format!("crates/{layer}/src/{}", rel.display());
            out.push((layer.to_string(), path, true, shown, f));
        }
    }
    out
}

#[test]
fn src_keeps_the_layering_of_architecture_md() {
    let files = product_files();
    assert!(files.len() > 20, "only {} .rs files", files.len());
    let mut problems = Vec::new();
    // src/lib.rs re-exports every layer under its name; that list is what it is for.
    for (module, path, member, shown, f) in files.iter().filter(|f| f.3 != "src/lib.rs") {
        let path: Vec<&str> = path.iter().map(String::as_str).collect();
        let text = fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let binary = shown == "src/main.rs";
        for v in check_source(module, &path, binary, *member, &text) {
            problems.push(format!("{shown}:{}: `{}`: {}", v.line, v.found, v.rule));
        }
    }
    assert!(
        problems.is_empty(),
        "layering violations (see ARCHITECTURE.md):\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_module_of_src_has_a_row_and_every_row_a_module() {
    let found: BTreeSet<String> = product_files().into_iter().map(|f| f.0).collect();
    let table: BTreeSet<String> = LAYERS.iter().map(|(m, _, _)| m.to_string()).collect();
    assert_eq!(
        found, table,
        "the product's modules against the layering table"
    );
}

/// The dependency names of a manifest's dependency sections (`[dependencies]`,
/// `[dev-dependencies]`, `[workspace.dependencies]`, target-specific ones).
fn manifest_dependencies(path: &Path, dev: bool) -> BTreeSet<String> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut in_deps = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line.ends_with("dependencies]") && (dev || !line.contains("dev-"));
            continue;
        }
        if in_deps && let Some((name, _)) = line.split_once('=') {
            let name = name.trim().trim_end_matches(".workspace").trim();
            if !name.is_empty() && !name.starts_with('#') {
                out.insert(name.to_string());
            }
        }
    }
    out
}

/// The crates of every manifest's dependency sections, layers left out.
fn cargo_dependencies() -> BTreeSet<String> {
    let mut out = manifest_dependencies(&root().join("Cargo.toml"), true);
    for (layer, _, _) in LAYERS {
        let m = root().join("crates").join(layer).join("Cargo.toml");
        if m.exists() {
            out.extend(manifest_dependencies(&m, true));
        }
    }
    out.retain(|d| layer(d).is_none());
    out
}

#[test]
fn each_layer_crate_depends_on_what_its_row_says() {
    let mut diffs = Vec::new();
    for (layer, uses, ext) in LAYERS {
        let m = root().join("crates").join(layer).join("Cargo.toml");
        if !m.exists() {
            continue;
        }
        let deps = manifest_dependencies(&m, false);
        let want: BTreeSet<String> = uses
            .iter()
            .chain(ext.iter())
            .map(|s| s.to_string())
            .collect();
        let got: BTreeSet<String> = deps
            .into_iter()
            .filter(|d| !FREE_CRATES.contains(&d.as_str()))
            .collect();
        if got != want {
            diffs.push(format!(
                "crates/{layer}/Cargo.toml: depends on {got:?}, the table says {want:?}"
            ));
        }
    }
    assert!(diffs.is_empty(), "{}", diffs.join("\n"));
}

#[test]
fn every_dependency_is_confined_or_free() {
    let deps = cargo_dependencies();
    assert!(
        deps.contains("parry3d-f64") && deps.contains("clarabel"),
        "{deps:?}"
    );
    let classified: BTreeSet<String> = LAYERS
        .iter()
        .flat_map(|(_, _, ext)| ext.iter())
        .chain(FREE_CRATES)
        .map(|c| c.to_string())
        .collect();
    let unclassified: Vec<&String> = deps.difference(&classified).collect();
    assert!(
        unclassified.is_empty(),
        "dependencies neither confined to modules nor free (add them to LAYERS and ARCHITECTURE.md): {unclassified:?}"
    );
    let unknown: Vec<&String> = classified.difference(&deps).collect();
    assert!(
        unknown.is_empty(),
        "not dependencies of Cargo.toml: {unknown:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// ARCHITECTURE.md says the same.

/// The `code` spans of a text: "`a`, `b` (1)" gives a and b.
fn backticked(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

#[test]
fn architecture_md_states_the_table_the_test_enforces() {
    let doc = fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let mut rows = Vec::new();
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // "", module, owns, uses, external, ""
        assert!(cells.len() >= 6, "table row with too few cells: {line}");
        let module = backticked(cells[1]).into_iter().next().unwrap_or_default();
        let uses: BTreeSet<String> = backticked(cells[3]).into_iter().collect();
        let ext: BTreeSet<String> = backticked(cells[4]).into_iter().collect();
        rows.push((module, uses, ext));
    }
    let want: Vec<(String, BTreeSet<String>, BTreeSet<String>)> = LAYERS
        .iter()
        .map(|(m, uses, ext)| {
            (
                m.to_string(),
                uses.iter().map(|s| s.to_string()).collect(),
                ext.iter().map(|s| s.to_string()).collect(),
            )
        })
        .collect();
    let mut diffs = Vec::new();
    for (m, uses, ext) in &want {
        match rows.iter().find(|r| &r.0 == m) {
            None => diffs.push(format!("`{m}` has no row")),
            Some((_, doc_uses, doc_ext)) if (doc_uses, doc_ext) != (uses, ext) => {
                diffs.push(format!(
                    "`{m}`: the document says uses {doc_uses:?}, crates {doc_ext:?}; the test says {uses:?}, {ext:?}"
                ))
            }
            Some(_) => {}
        }
    }
    for (m, _, _) in &rows {
        if !want.iter().any(|w| &w.0 == m) {
            diffs.push(format!("`{m}` is not a module of LAYERS"));
        }
    }
    assert!(
        diffs.is_empty(),
        "ARCHITECTURE.md's module table and LAYERS disagree:\n{}",
        diffs.join("\n")
    );

    assert!(
        !doc.contains("## Exceptions"),
        "the layering has no exceptions: a break of the arrows is fixed, not documented"
    );

    let free_line = doc
        .lines()
        .find(|l| l.contains("Free everywhere"))
        .expect("ARCHITECTURE.md names the free crates");
    for c in ["serde", "serde_json", "thiserror"] {
        assert!(free_line.contains(&format!("`{c}`")), "{c} in: {free_line}");
    }
}

// ---------------------------------------------------------------------------------------------
// The checker fails where it should (synthetic sources).

fn found(v: &[Violation]) -> Vec<(usize, &str)> {
    v.iter().map(|x| (x.line, x.found.as_str())).collect()
}

#[test]
fn a_geometry_path_in_mechanics_fails_with_its_line() {
    let src = "use crate::units::Quantity;\n\nuse crate::geometry::Mesh;\n";
    let v = check_text("mechanics", &["mechanics", "cone"], false, src);
    assert_eq!(found(&v), vec![(3, "geometry::Mesh")]);
    assert!(
        v[0].rule.contains("`mechanics` may use only units"),
        "{}",
        v[0]
    );
}

#[test]
fn parry_outside_geometry_and_clarabel_outside_mechanics_fail() {
    let src = "fn f() {\n    let b = parry3d_f64::shape::Ball::new(1.0);\n}\nuse clarabel::solver::DefaultSolver;\n";
    let v = check_text("planner", &["planner", "evaluate"], false, src);
    assert_eq!(found(&v), vec![(2, "parry3d_f64"), (4, "clarabel")]);
    let v = check_text("geometry", &["geometry", "mass"], false, src);
    assert_eq!(found(&v), vec![(4, "clarabel")]);
    assert!(check_text("mechanics", &["mechanics"], false, "use clarabel::x;").is_empty());
    // `use geo;`, `::geo::`, `extern crate geo` count too.
    let v = check_text(
        "engine",
        &["engine"],
        false,
        "use geo;\nfn f() { ::geo::x(); }\nextern crate geo;\n",
    );
    assert_eq!(found(&v), vec![(1, "geo"), (2, "geo"), (3, "geo")]);
}

#[test]
fn engine_may_not_name_geometry_or_mechanics() {
    let src = "use crate::dsl::ast::Expr;\nfn f(m: &crate::mechanics::Contact) {}\nuse crate::geometry as g;\n";
    let v = check_text("engine", &["engine", "eval"], false, src);
    assert_eq!(found(&v), vec![(2, "mechanics::Contact"), (3, "geometry")]);
}

#[test]
fn comments_strings_and_chars_are_not_uses() {
    let src = r####"
// crate::geometry::Mesh in a comment
/// A doc comment: [`crate::planner::Plan`], parry3d_f64::shape
/* block /* nested crate::planner */ still comment clarabel::x */
fn f() -> (&'static str, char, char) {
    let a = "crate::planner::Plan and \"parry3d_f64::x\"";
    let b = r#"clarabel::solver "quoted" crate::geometry"#;
    ('"', '\'', ) ; ("", ' ', ' ')
}
"####;
    assert_eq!(check_text("dsl", &["dsl", "parser"], false, src), vec![]);
    // And something real after all that is still seen.
    let more = format!("{src}\nuse crate::planner::Plan;\n");
    let v = check_text("dsl", &["dsl", "parser"], false, &more);
    assert_eq!(found(&v), vec![(11, "planner::Plan")]);
}

#[test]
fn use_groups_are_expanded() {
    let src =
        "use crate::{\n    units::Quantity,\n    planner::{Plan, Status},\n    dsl::ast,\n};\n";
    let v = check_text("dsl", &["dsl"], false, src);
    assert_eq!(
        found(&v),
        vec![(3, "planner::Plan"), (3, "planner::Status")]
    );
    // A group's inner names are not read as crates: `crate::{geo::x}` is a module path.
    assert_eq!(
        check_text("units", &["units"], false, "use crate::{units::geo::X};"),
        vec![]
    );
}

#[test]
fn super_paths_that_climb_to_the_root_are_checked() {
    // src/mechanics/mod.rs: `super::` is the crate root.
    let v = check_text(
        "mechanics",
        &["mechanics"],
        false,
        "use super::geometry::Mesh;",
    );
    assert_eq!(found(&v), vec![(1, "geometry::Mesh")]);
    // src/repl/help.rs, inside `mod tests`: super::super is `repl`.
    let src = "mod tests {\n    use super::*;\n    fn f() { super::super::input::COMMANDS; }\n}\n";
    assert_eq!(check_text("repl", &["repl", "help"], false, src), vec![]);
    // Outside the inline module the same path climbs one level higher: to the root.
    let src = "mod tests {\n}\nfn f() { super::super::planner::plan(); }\n";
    let v = check_text("dsl", &["dsl", "check"], false, src);
    assert_eq!(found(&v), vec![(3, "planner::plan")]);
}

#[test]
fn the_binary_may_call_only_the_cli() {
    let src = "fn main() { prehensile::cli::main(); prehensile::planner::plan(); }";
    let v = check_text("main", &[], true, src);
    assert_eq!(found(&v), vec![(1, "planner::plan")]);
}

#[test]
fn units_and_dsl_use_nothing_above_them() {
    let v = check_text("units", &["units"], false, "use crate::dsl::ast::Expr;");
    assert_eq!(found(&v), vec![(1, "dsl::ast::Expr")]);
    let v = check_text(
        "dsl",
        &["dsl", "check", "infer"],
        false,
        "use crate::units::Dim;\nuse crate::engine::Value;\nuse crate::kb::KnowledgeBase;\n",
    );
    assert_eq!(
        found(&v),
        vec![(2, "engine::Value"), (3, "kb::KnowledgeBase")]
    );
}

#[test]
fn architecture_md_maps_every_source_file() {
    let doc = fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let section = doc
        .split("## Map")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("ARCHITECTURE.md has a `## Map` section");
    // "- **`crates/dsl`** ..." opens a crate, "- **`src/`** ..." the root crate; "  - `ast.rs`: ..."
    // names one of its files.
    let mut listed = BTreeSet::new();
    let mut current = String::new();
    for line in section.lines() {
        if let Some(rest) = line.strip_prefix("- **`") {
            current = rest
                .split('`')
                .next()
                .unwrap_or_default()
                .trim_end_matches('/')
                .to_string();
        } else if let Some(rest) = line.strip_prefix("  - `") {
            let file = rest.split('`').next().unwrap_or_default();
            let dir = if current == "src" {
                "src".to_string()
            } else {
                format!("{current}/src")
            };
            listed.insert(format!("{dir}/{file}"));
        }
    }
    let mut actual = BTreeSet::new();
    for (_, _, _, shown, _) in product_files() {
        if shown.starts_with("crates/") && shown.ends_with("/src/lib.rs") {
            continue; // the crate's own line describes its lib.rs
        }
        actual.insert(shown);
    }
    let missing: Vec<&String> = actual.difference(&listed).collect();
    let stale: Vec<&String> = listed.difference(&actual).collect();
    assert!(
        missing.is_empty() && stale.is_empty(),
        "ARCHITECTURE.md's map against the source files:\nnot in the map: {missing:?}\nin the map but gone: {stale:?}"
    );
}
