//! The language server's answer time on a 1 MB rule file after an edit: the shipped rules
//! repeated (renamed) to 1 MB, opened in a [`Server`] with the embedded knowledge base as
//! context, then a one-character edit in the middle of the file and what the editor waits for:
//! the new diagnostics (reparse of the file, check of the workspace), a hover, a completion.
//! The target is 50 ms for the edit. `cargo bench --bench lsp`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use prehensile::dsl::check::CheckEnv;
use prehensile::lsp::lsp_server::{Message, Notification, Request, RequestId};
use prehensile::lsp::{Config, Server};
use serde_json::{Value, json};

const URI: &str = "file:///bench/big.rules";

/// The shipped rule files, each rule renamed per copy, repeated to at least `bytes`.
fn big_rules(bytes: usize) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    let mut shipped = String::new();
    let mut names: Vec<_> = std::fs::read_dir(&root)
        .expect("rules/")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "rules"))
        .collect();
    names.sort();
    for p in names {
        shipped.push_str(&std::fs::read_to_string(p).expect("rule file"));
        shipped.push('\n');
    }
    let mut out = String::with_capacity(bytes + shipped.len());
    let mut copy = 0;
    while out.len() < bytes {
        for line in shipped.lines() {
            match line.strip_prefix("rule ") {
                Some(rest) => {
                    let (name, tail) = rest.split_once(' ').unwrap_or((rest, ""));
                    out.push_str(&format!("rule {name}_c{copy} {tail}\n"));
                }
                None => {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
        copy += 1;
    }
    out
}

fn notification(method: &str, params: Value) -> Message {
    Message::Notification(Notification::new(method.into(), params))
}

fn request(id: i32, method: &str, params: Value) -> Message {
    Message::Request(Request::new(RequestId::from(id), method.into(), params))
}

fn position_of(text: &str, offset: usize) -> Value {
    let line = text[..offset].matches('\n').count();
    let col = offset - text[..offset].rfind('\n').map_or(0, |i| i + 1);
    json!({"line": line, "character": col})
}

fn bench(c: &mut Criterion) {
    let text = big_rules(1024 * 1024);
    let env = CheckEnv::with_builtins(prehensile::builtins::signatures());
    let mut server = Server::new(Config::embedded(env));
    let _ = server.initialize(&Default::default());
    let _ = server.handle(notification(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": URI, "languageId": "prehensile", "version": 1, "text": text}}),
    ));
    // An edit inside a rule's condition in the middle of the file: `object.mass` <-> `object.mas`.
    let mid = text.len() / 2 + text[text.len() / 2..].find("object.").expect("a slot") + 7;
    let at = position_of(&text, mid);
    let after = json!({"line": at["line"], "character": at["character"].as_u64().unwrap_or(0) + 1});
    let mut g = c.benchmark_group("lsp");
    g.sample_size(20);
    let mut version = 1;
    let mut inserted = false;
    g.bench_function("one edit in 1 MB of rules, then its diagnostics", |b| {
        b.iter(|| {
            version += 1;
            // Insert a character, or take it out again: every other edit restores the file.
            let (range, new_text) = if inserted {
                (json!({"start": at, "end": after}), "")
            } else {
                (json!({"start": at, "end": at}), "x")
            };
            inserted = !inserted;
            let edit = notification(
                "textDocument/didChange",
                json!({"textDocument": {"uri": URI, "version": version},
                       "contentChanges": [{"range": range, "text": new_text}]}),
            );
            black_box(server.handle(edit))
        })
    });
    g.bench_function("hover in 1 MB of rules", |b| {
        b.iter(|| {
            black_box(server.handle(request(
                1,
                "textDocument/hover",
                json!({"textDocument": {"uri": URI}, "position": at}),
            )))
        })
    });
    g.bench_function("completion in 1 MB of rules", |b| {
        b.iter(|| {
            black_box(server.handle(request(
                2,
                "textDocument/completion",
                json!({"textDocument": {"uri": URI}, "position": at}),
            )))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
