//! `prehensile lsp` driven as an editor drives it: the built binary spawned, JSON-RPC messages
//! with `Content-Length` headers on its stdin, answers and notifications read from its stdout.
//! The workspace is a temporary folder with a rule file, a taxonomy extension and a case; the
//! shipped knowledge base is the context.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// How long any one answer may take (a debug build checks the whole knowledge base per edit).
const TIMEOUT: Duration = Duration::from_secs(60);

struct Client {
    child: Child,
    stdin: ChildStdin,
    incoming: Receiver<Value>,
    next_id: i64,
    /// Notifications read while waiting for an answer.
    notes: Vec<Value>,
}

fn read_message(r: &mut impl BufRead) -> Option<Value> {
    let mut len = None;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length: ") {
            len = v.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; len?];
    r.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

impl Client {
    fn start(args: &[&str]) -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_prehensile"))
            .arg("lsp")
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn prehensile lsp");
        let stdin = child.stdin.take().expect("stdin");
        let stdout = child.stdout.take().expect("stdout");
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            while let Some(m) = read_message(&mut r) {
                if tx.send(m).is_err() {
                    break;
                }
            }
        });
        Client {
            child,
            stdin,
            incoming: rx,
            next_id: 1,
            notes: Vec::new(),
        }
    }

    fn send_raw(&mut self, body: &[u8]) {
        let header = format!("Content-Length: {}\r\n\r\n", body.len());
        self.stdin.write_all(header.as_bytes()).expect("write");
        self.stdin.write_all(body).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn send(&mut self, msg: Value) {
        self.send_raw(msg.to_string().as_bytes());
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and waits for its answer (the whole response object).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.incoming.recv_timeout(left) {
                Ok(m) if m["id"] == json!(id) => return m,
                Ok(m) => self.notes.push(m),
                Err(RecvTimeoutError::Timeout) => panic!("no answer to {method} in {TIMEOUT:?}"),
                Err(RecvTimeoutError::Disconnected) => panic!("the server died during {method}"),
            }
        }
    }

    /// The result of a request, which must not be an error.
    fn call(&mut self, method: &str, params: Value) -> Value {
        let m = self.request(method, params);
        assert!(m.get("error").is_none(), "{method} failed: {m}");
        m["result"].clone()
    }

    /// The latest diagnostics published for `uri`, waiting until some arrive that satisfy `ok`.
    fn diagnostics_until(&mut self, uri: &str, ok: impl Fn(&[Value]) -> bool) -> Vec<Value> {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let latest = self
                .notes
                .iter()
                .rev()
                .find(|n| {
                    n["method"] == "textDocument/publishDiagnostics" && n["params"]["uri"] == uri
                })
                .and_then(|n| n["params"]["diagnostics"].as_array().cloned());
            if let Some(d) = latest.filter(|d| ok(d)) {
                return d;
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match self.incoming.recv_timeout(left) {
                Ok(m) => self.notes.push(m),
                Err(_) => panic!("no fitting diagnostics for {uri}; got {:?}", self.notes),
            }
        }
    }

    fn initialize(&mut self, root: &Path) -> Value {
        let r = self.call(
            "initialize",
            json!({
                "processId": null,
                "rootUri": uri(root),
                "capabilities": {},
                "workspaceFolders": [{"uri": uri(root), "name": "ws"}],
            }),
        );
        self.notify("initialized", json!({}));
        r
    }

    /// `shutdown` then `exit`; the process must end with status 0.
    fn finish(mut self) {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r["result"], Value::Null, "{r}");
        self.notify("exit", Value::Null);
        let deadline = Instant::now() + TIMEOUT;
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                assert!(status.success(), "exit status {status}");
                return;
            }
            assert!(Instant::now() < deadline, "the server did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

fn uri(path: &Path) -> String {
    let s = path.to_str().expect("utf-8 path");
    let mut out = String::from("file://");
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn pos(line: u32, character: u32) -> Value {
    json!({"line": line, "character": character})
}

/// Line and column (0-based, UTF-16 = bytes here: ASCII) of the first `needle` in `text`, plus
/// `shift` columns.
fn find(text: &str, needle: &str, shift: u32) -> Value {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in text"));
    let line = text[..at].matches('\n').count() as u32;
    let col = (at - text[..at].rfind('\n').map_or(0, |i| i + 1)) as u32;
    pos(line, col + shift)
}

const RULES: &str = "\
rule likes_tripod \"Small parts are held with three fingers.\" salience 5
when
  object.mas < 50 g
  object.length < 3 cm
then
  suggest cutkosky.tripod cf 0.4
  suggest cutkosky.precisoin cf 0.1
  suggest cutkosky.pinch_extra cf 0.2
end
";

const TAX: &str = "\
taxonomy cutkosky {
  node pinch_extra under cutkosky.precision \"An extra pinch\" {
    side: precision
  }
}
";

const CASE: &str = "\
case \"a tiny part\" {
  object bead { shape sphere(diameter: 8 mm)  mass 1 g }
  task place { force: low }
  hand human
  expect fired likes_tripod
}
";

struct Ws {
    _dir: tempfile::TempDir,
    root: PathBuf,
}

impl Ws {
    fn new() -> Ws {
        let dir = tempfile::tempdir().expect("tempdir");
        let root = dir.path().canonicalize().expect("canonical");
        std::fs::write(root.join("mine.rules"), RULES).expect("write");
        std::fs::write(root.join("extra.tax"), TAX).expect("write");
        std::fs::write(root.join("tiny.case"), CASE).expect("write");
        Ws { _dir: dir, root }
    }
    fn uri(&self, name: &str) -> String {
        uri(&self.root.join(name))
    }
}

fn open(c: &mut Client, uri: &str, text: &str) {
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "prehensile", "version": 1, "text": text}}),
    );
}

fn codes(diags: &[Value]) -> Vec<String> {
    diags
        .iter()
        .map(|d| d["code"].as_str().unwrap_or("").to_string())
        .collect()
}

#[test]
fn diagnostics_with_codes_and_quick_fixes() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    let init = c.initialize(&ws.root);
    assert_eq!(init["capabilities"]["hoverProvider"], true, "{init}");
    let rules = ws.uri("mine.rules");
    // Published for the workspace's files without opening them.
    let d = c.diagnostics_until(&rules, |d| !d.is_empty());
    let mut found = codes(&d);
    found.sort();
    // `object.mas` and `cutkosky.precisoin`; the node of extra.tax resolves across files.
    assert_eq!(found, ["E0101", "E0103"], "{d:?}");
    let slot = d
        .iter()
        .find(|x| x["code"] == "E0103")
        .expect("unknown slot");
    assert_eq!(slot["severity"], 1);
    assert!(
        slot["message"]
            .as_str()
            .is_some_and(|m| m.contains("did you mean `mass`?")),
        "{slot}"
    );
    // The label covers the misspelt slot name.
    assert_eq!(slot["range"]["start"], find(RULES, "object.mas", 7));
    assert_eq!(slot["range"]["end"], find(RULES, "object.mas", 10));

    // The quick fix replaces only the misspelt segment.
    let actions = c.call(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": rules}, "range": slot["range"], "context": {"diagnostics": []}}),
    );
    let fix = &actions[0];
    assert_eq!(fix["kind"], "quickfix", "{actions}");
    let edit = &fix["edit"]["changes"][&rules][0];
    assert_eq!(edit["newText"], "mass");
    assert_eq!(edit["range"]["start"], find(RULES, "object.mas", 7));

    // Fixing the text in the editor (an incremental edit) clears that diagnostic.
    open(&mut c, &rules, RULES);
    c.notify(
        "textDocument/didChange",
        json!({
            "textDocument": {"uri": rules, "version": 2},
            "contentChanges": [{"range": edit["range"], "text": "mass"}],
        }),
    );
    let d = c.diagnostics_until(&rules, |d| d.len() == 1);
    assert_eq!(codes(&d), ["E0101"]);
    // The node typo's fix: the node name after the taxonomy's.
    assert_eq!(d[0]["range"]["start"], find(RULES, "precisoin", 0));
    let actions = c.call(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": rules}, "range": d[0]["range"], "context": {"diagnostics": []}}),
    );
    assert_eq!(
        actions[0]["edit"]["changes"][&rules][0]["newText"],
        "precision"
    );
    assert_eq!(actions[0]["title"], "replace with `precision`");
    c.finish();
}

#[test]
fn related_locations_point_into_the_other_file() {
    let ws = Ws::new();
    std::fs::write(
        ws.root.join("again.rules"),
        "rule likes_tripod \"again\"\nwhen\n  true\nthen\n  note \"x\"\nend\n",
    )
    .expect("write");
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    // Files are read in name order: again.rules declares the rule first, mine.rules again.
    let mine = ws.uri("mine.rules");
    let d = c.diagnostics_until(&mine, |d| codes(d).contains(&"E0120".to_string()));
    let dup = d.iter().find(|x| x["code"] == "E0120").expect("duplicate");
    assert_eq!(dup["range"]["start"], find(RULES, "likes_tripod", 0));
    let related = &dup["relatedInformation"][0];
    assert_eq!(related["location"]["uri"], ws.uri("again.rules"), "{dup}");
    assert_eq!(related["location"]["range"]["start"], pos(0, 5));
    assert_eq!(related["message"], "first declared here");
    c.finish();
}

fn hover_text(c: &mut Client, uri: &str, at: Value) -> String {
    let h = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": at}),
    );
    h["contents"]["value"].as_str().unwrap_or("").to_string()
}

#[test]
fn hover_explains_slots_nodes_rules_and_units() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    let rules = ws.uri("mine.rules");
    open(&mut c, &rules, RULES);

    let slot = hover_text(&mut c, &rules, find(RULES, "object.length", 9));
    assert!(
        slot.starts_with("**object.length**: `length` (SI unit: m)"),
        "{slot}"
    );
    assert!(
        slot.contains("largest extent of the oriented bounding box"),
        "{slot}"
    );

    let node = hover_text(&mut c, &rules, find(RULES, "cutkosky.tripod", 10));
    assert!(
        node.starts_with("**cutkosky.tripod** \"Tripod\" (#14), grasp type (leaf)"),
        "{node}"
    );
    assert!(node.contains("path: grasp > precision > "), "{node}");
    assert!(node.contains("- `opposition`: pad"), "{node}");
    assert!(node.contains("in Feix: `feix.tripod` (#14)"), "{node}");
    assert!(node.contains("from Feix: `feix.tripod` (#14)"), "{node}");

    // A node of the workspace's own taxonomy file.
    let extra = hover_text(&mut c, &rules, find(RULES, "pinch_extra", 0));
    assert!(
        extra.contains("path: grasp > precision > pinch_extra"),
        "{extra}"
    );

    let rule = hover_text(&mut c, &rules, find(RULES, "likes_tripod", 2));
    assert!(
        rule.starts_with("**rule `likes_tripod`**, salience 5: 2 conditions, 3 actions"),
        "{rule}"
    );
    assert!(
        rule.contains("Small parts are held with three fingers."),
        "{rule}"
    );

    let unit = hover_text(&mut c, &rules, find(RULES, "3 cm", 2));
    assert_eq!(unit, "**unit `cm`**: length; 1 cm = 0.01 m (SI)");
    let grams = hover_text(&mut c, &rules, find(RULES, "50 g", 3));
    assert_eq!(grams, "**unit `g`**: mass; 1 g = 0.001 kg (SI)");

    // A hand of the library, named in the case.
    let case = ws.uri("tiny.case");
    open(&mut c, &case, CASE);
    let hand = hover_text(&mut c, &case, find(CASE, "human", 1));
    assert!(hand.starts_with("**hand `human`**"), "{hand}");
    assert!(hand.contains("(knowledge base)"), "{hand}");
    c.finish();
}

#[test]
fn definitions_and_references_across_files() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    let rules = ws.uri("mine.rules");
    let case = ws.uri("tiny.case");

    let def = c.call(
        "textDocument/definition",
        json!({"textDocument": {"uri": rules}, "position": find(RULES, "pinch_extra", 3)}),
    );
    assert_eq!(def["uri"], ws.uri("extra.tax"), "{def}");
    assert_eq!(def["range"]["start"], find(TAX, "pinch_extra", 0));

    // The rule: declared in mine.rules, named by the case.
    let refs = c.call(
        "textDocument/references",
        json!({
            "textDocument": {"uri": case},
            "position": find(CASE, "likes_tripod", 4),
            "context": {"includeDeclaration": true},
        }),
    );
    let got: Vec<(String, Value)> = refs
        .as_array()
        .expect("array")
        .iter()
        .map(|l| {
            (
                l["uri"].as_str().unwrap_or("").to_string(),
                l["range"]["start"].clone(),
            )
        })
        .collect();
    let mut want = vec![
        (rules.clone(), find(RULES, "likes_tripod", 0)),
        (case.clone(), find(CASE, "likes_tripod", 0)),
    ];
    want.sort_by(|a, b| a.0.cmp(&b.0));
    let mut got_sorted = got.clone();
    got_sorted.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(got_sorted, want);

    // A node's references without its declaration: the rule file's use only.
    let refs = c.call(
        "textDocument/references",
        json!({
            "textDocument": {"uri": ws.uri("extra.tax")},
            "position": find(TAX, "pinch_extra", 1),
            "context": {"includeDeclaration": false},
        }),
    );
    assert_eq!(refs.as_array().map(Vec::len), Some(1), "{refs}");
    assert_eq!(refs[0]["uri"], rules);

    // The knowledge base's embedded files have no file to jump to: no answer, no error.
    let none = c.call(
        "textDocument/definition",
        json!({"textDocument": {"uri": rules}, "position": find(RULES, "cutkosky.tripod", 10)}),
    );
    assert_eq!(none, Value::Null);
    c.finish();
}

fn labels(c: &mut Client, uri: &str, at: Value) -> Vec<String> {
    let r = c.call(
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": at}),
    );
    r.as_array()
        .expect("array")
        .iter()
        .map(|i| i["label"].as_str().unwrap_or("").to_string())
        .collect()
}

#[test]
fn completion_by_context() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    let path = ws.root.join("draft.rules");
    let u = uri(&path);
    let text = "rule draft\nwhen\n  object.ma\n  x = 5 \n  known(\n  face_pairs(object, \n  cutkosky.tri\nthen\nend\n";
    open(&mut c, &u, text);

    let slots = labels(&mut c, &u, find(text, "object.ma", 9));
    assert!(slots.contains(&"mass".to_string()), "{slots:?}");
    assert!(slots.contains(&"material".to_string()), "{slots:?}");
    assert!(slots.iter().all(|s| s.starts_with("ma")), "{slots:?}");

    let units = labels(&mut c, &u, find(text, "5 ", 2));
    for unit in ["mm", "kg", "deg", "N"] {
        assert!(units.contains(&unit.to_string()), "{units:?}");
    }
    assert!(!units.contains(&"when".to_string()));

    let facts = labels(&mut c, &u, find(text, "known(", 6));
    assert!(facts.contains(&"object.".to_string()), "{facts:?}");

    let args = labels(&mut c, &u, find(text, "face_pairs(object, ", 19));
    assert!(args.contains(&"max_width:".to_string()), "{args:?}");
    assert!(args.contains(&"max_angle:".to_string()), "{args:?}");

    let nodes = labels(&mut c, &u, find(text, "cutkosky.tri", 12));
    assert_eq!(nodes, ["tripod"]);

    // A fresh line: keywords, builtins and `known`.
    let general = labels(&mut c, &u, find(text, "then", 0));
    for w in ["then", "suggest", "known", "face_pairs", "object"] {
        assert!(general.contains(&w.to_string()), "{w}: {general:?}");
    }
    let r = c.call(
        "textDocument/completion",
        json!({"textDocument": {"uri": u}, "position": find(text, "then", 0)}),
    );
    let known = r
        .as_array()
        .and_then(|a| a.iter().find(|i| i["label"] == "known"))
        .cloned()
        .expect("known");
    assert_eq!(known["insertTextFormat"], 2);
    assert_eq!(known["textEdit"]["newText"], "known(${1:object.slot})");
    c.finish();
}

#[test]
fn formatting_and_symbols() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    let path = ws.root.join("messy.rules");
    let u = uri(&path);
    let messy = "rule   a \"r\"  when object.mass>1 kg  // heavy\nthen suggest cutkosky.power cf 0.50 end\nrule b \"s\" when true then note \"n\" end";
    open(&mut c, &u, messy);
    let edits = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": u}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let expected = prehensile::dsl::format_source(messy).expect("formats");
    assert_eq!(edits[0]["newText"], expected.as_str(), "{edits}");
    assert_eq!(edits[0]["range"]["start"], pos(0, 0));
    assert!(
        expected.contains("object.mass > 1 kg // heavy"),
        "{expected}"
    );

    let symbols = c.call(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": ws.uri("extra.tax")}}),
    );
    assert_eq!(symbols[0]["name"], "cutkosky");
    assert_eq!(symbols[0]["children"][0]["name"], "pinch_extra");
    assert_eq!(symbols[0]["children"][0]["detail"], "An extra pinch");
    let rules = c.call(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": u}}),
    );
    let names: Vec<&str> = rules
        .as_array()
        .expect("array")
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(names, ["a", "b"]);

    // A file with errors is not formatted: no edits.
    let broken = ws.uri("broken.rules");
    open(&mut c, &broken, "rule x when then");
    let none = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": broken}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(none, Value::Null);
    c.finish();
}

#[test]
fn survives_any_input() {
    let ws = Ws::new();
    let mut c = Client::start(&[]);
    c.initialize(&ws.root);
    let u = ws.uri("mine.rules");
    open(&mut c, &u, RULES);
    // Not JSON, JSON of the wrong shape, unknown methods, bad parameters.
    c.send_raw(b"{not json");
    c.send(json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": 42}));
    let unknown = c.request("no/such/method", json!({}));
    assert_eq!(unknown["error"]["code"], -32601);
    let bad = c.request("textDocument/hover", json!({"textDocument": 7}));
    assert_eq!(bad["error"]["code"], -32602);
    // Edits out of range, half a character, a file of another scheme, binary text.
    c.notify(
        "textDocument/didChange",
        json!({
            "textDocument": {"uri": u, "version": 2},
            "contentChanges": [
                {"range": {"start": pos(999, 999), "end": pos(0, 0)}, "text": "\u{e9}\u{1F600}"},
                {"range": {"start": pos(0, 1), "end": pos(0, 3)}, "text": "\"/*"},
            ],
        }),
    );
    open(&mut c, "untitled:Untitled-1", "rule");
    open(&mut c, &ws.uri("odd.grasp"), "\u{0}\u{1}object {{{{ [[[( ");
    let mut deep = "x = ".to_string();
    deep.push_str(&"(".repeat(5000));
    open(
        &mut c,
        &ws.uri("deep.rules"),
        &format!("rule d when {deep} then end"),
    );
    // Every request on every position of a broken file answers without an error.
    let text =
        "rule r \"x\" when object. cutkosky# 5 mm known( face_pairs(max_width: then \u{1F600} end";
    let odd = ws.uri("odd.rules");
    open(&mut c, &odd, text);
    for col in (0..text.chars().count() as u32 + 3).step_by(3) {
        for method in [
            "textDocument/hover",
            "textDocument/definition",
            "textDocument/completion",
        ] {
            c.call(
                method,
                json!({"textDocument": {"uri": odd}, "position": pos(0, col)}),
            );
        }
        c.call(
            "textDocument/references",
            json!({"textDocument": {"uri": odd}, "position": pos(0, col), "context": {"includeDeclaration": true}}),
        );
    }
    c.call(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": odd}, "range": {"start": pos(0, 0), "end": pos(99, 0)}, "context": {"diagnostics": []}}),
    );
    // Still serving (mine.rules is broken now: the case's hand still resolves).
    let h = hover_text(&mut c, &ws.uri("tiny.case"), find(CASE, "human", 1));
    assert!(h.starts_with("**hand `human`**"), "{h}");
    c.finish();
}

#[test]
fn refuses_a_kb_that_is_not_a_folder() {
    let o = Command::new(env!("CARGO_BIN_EXE_prehensile"))
        .args(["lsp", "--kb", "no/such/folder"])
        .stdin(Stdio::null())
        .output()
        .expect("run");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--kb no/such/folder: not a folder"), "{err}");
}
