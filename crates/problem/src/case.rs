//! Regression cases: run one `case` block and check its expectations.

use std::any::Any;
use std::path::Path;

use serde::Serialize;

use dsl::ast::{BinaryOp, CaseDecl, Expect, ExpectKind, ExprKind};
use engine::render::{TextOptions, inference_text};
use engine::text::expr_text;
use engine::{Inference, LineIndex, Location, Registry, RunOptions, Value, constant};
use kb::KnowledgeBase;
use units::format_number;

use super::{LoadOptions, Problem};

/// The verdict on one expectation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// The expectation as written (canonical).
    pub expect: String,
    /// Where the expectation is written.
    pub location: Location,
    /// Whether the inference met it.
    pub passed: bool,
    /// What was expected, in words.
    pub expected: String,
    /// What the inference gave, in words.
    pub actual: String,
}

/// The result of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseOutcome {
    /// The case's name.
    pub name: String,
    /// Where the case block starts.
    pub location: Location,
    /// Each expectation with its verdict, in the order written.
    pub checks: Vec<Check>,
    /// The case could not run (bad problem, firing limit).
    pub error: Option<String>,
    /// The inference the checks were made against (absent when the case could not run).
    #[serde(skip)]
    pub inference: Option<Inference>,
}

impl CaseOutcome {
    /// Ran, and every expectation held.
    pub fn passed(&self) -> bool {
        self.error.is_none() && self.checks.iter().all(|c| c.passed)
    }

    /// The failed checks.
    pub fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.passed)
    }

    /// The explanation of the choice, for a failure report.
    pub fn explanation(&self) -> String {
        match &self.inference {
            Some(inf) => inference_text(inf, &TextOptions::default()),
            None => String::new(),
        }
    }
}

fn expect_text(e: &Expect) -> String {
    match &e.kind {
        ExpectKind::Grasp(p) => format!("expect grasp {}", p.dotted()),
        ExpectKind::TopK { k, node } => format!("expect top {} contains {}", k.0, node.dotted()),
        ExpectKind::Fired { rule, negated } => {
            format!(
                "expect {}fired {}",
                if *negated { "not " } else { "" },
                rule.name
            )
        }
        ExpectKind::Belief { node, range } => {
            format!("expect belief {} in {}", node.dotted(), expr_text(range))
        }
        ExpectKind::Excluded { node, negated } => format!(
            "expect {}excluded {}",
            if *negated { "not " } else { "" },
            node.dotted()
        ),
        ExpectKind::Mentions { text } => format!("expect explanation mentions {:?}", text.value),
        ExpectKind::WhyNotMentions { node, text } => {
            format!("expect why_not {} mentions {:?}", node.dotted(), text.value)
        }
        ExpectKind::Fact(e) => format!("expect fact {}", expr_text(e)),
        ExpectKind::Status(s) => format!("expect status {}", s.name),
    }
}

fn belief_text(v: f64) -> String {
    format_number(v, 4)
}

/// What running cases needs: the knowledge base, the builtins (for `expect fact` expressions),
/// and the load and run options.
#[derive(Clone, Copy)]
pub struct CaseEnv<'a> {
    /// The rules, taxonomies and library the cases run against.
    pub kb: &'a KnowledgeBase,
    /// The builtins `expect fact` expressions may call.
    pub registry: &'a Registry,
    /// How each case's problem is loaded (`--hand`).
    pub load: &'a LoadOptions,
    /// How inference runs (firing limit).
    pub run: &'a RunOptions,
}

/// Runs a case of a file that checked clean ([`run_case_file`] checks first): loads its
/// problem, infers, checks each expectation. Never panics on bad input: a problem that cannot
/// load is reported in [`CaseOutcome::error`].
pub fn run_case(
    file: &str,
    text: &str,
    case: &CaseDecl,
    base_dir: Option<&Path>,
    env: &CaseEnv<'_>,
) -> CaseOutcome {
    let CaseEnv {
        kb,
        registry,
        load,
        run,
    } = *env;
    let lines = LineIndex::new(file, text);
    let mut outcome = CaseOutcome {
        name: case.name.value.clone(),
        location: lines.locate(case.span.start),
        checks: Vec::new(),
        error: None,
        inference: None,
    };
    let problem = match Problem::from_case(file, text, case, base_dir, kb, load) {
        Ok(p) => p,
        Err(e) => {
            outcome.error = Some(e.to_string());
            return outcome;
        }
    };
    let mut session = problem.session(kb);
    let inf = match session.run(&problem as &dyn Any, run) {
        Ok(i) => i,
        Err(e) => {
            outcome.error = Some(e.to_string());
            return outcome;
        }
    };
    let chosen_text = || match &inf.chosen {
        Some(c) => format!("{} (belief {})", c.node, belief_text(c.belief)),
        None => format!("none ({})", inf.no_choice.as_deref().unwrap_or("")),
    };
    for e in &case.expects {
        let location = lines.locate(e.span.start);
        let mut check = |passed: bool, expected: String, actual: String| {
            outcome.checks.push(Check {
                expect: expect_text(e),
                location: location.clone(),
                passed,
                expected,
                actual,
            });
        };
        let unknown_node = |p: &dsl::ast::Path| {
            format!("taxonomy `{}` has no node `{}`", inf.taxonomy, p.dotted())
        };
        match &e.kind {
            ExpectKind::Grasp(p) => {
                let want = p.dotted();
                match inf.node(&want) {
                    None => check(false, want.clone(), unknown_node(p)),
                    Some(n) => {
                        let ok = inf.chosen.as_ref().is_some_and(|c| c.node == n.node);
                        check(ok, format!("chosen grasp {}", n.node), chosen_text());
                    }
                }
            }
            ExpectKind::TopK { k, node } => {
                let k = k.0 as usize;
                match inf.node(&node.dotted()) {
                    None => check(false, node.dotted(), unknown_node(node)),
                    Some(n) => {
                        let top: Vec<String> = inf
                            .ranked
                            .iter()
                            .take(k)
                            .map(|g| format!("{} ({})", g.node, belief_text(g.belief)))
                            .collect();
                        let ok = inf.ranked.iter().take(k).any(|g| g.node == n.node);
                        check(ok, format!("{} within the top {k}", n.node), format!("top {k}: {}", top.join(", ")));
                    }
                }
            }
            ExpectKind::Fired { rule, negated } => {
                if kb.program().rule(&rule.name).is_none() {
                    check(false, format!("rule {}", rule.name), format!("no rule named `{}`", rule.name));
                    continue;
                }
                let fired = inf.fired(&rule.name);
                let actual = match (fired, inf.trace.rule(&rule.name).and_then(|r| r.last_failure.as_ref())) {
                    (true, _) => "fired".to_string(),
                    (false, Some(f)) => format!("did not fire: {}", f.text(&inf.display)),
                    (false, None) => "did not fire".to_string(),
                };
                let expected = if *negated { "not fired" } else { "fired" };
                check(fired != *negated, format!("{} {expected}", rule.name), actual);
            }
            ExpectKind::Belief { node, range } => {
                let Some(n) = inf.node(&node.dotted()) else {
                    check(false, node.dotted(), unknown_node(node));
                    continue;
                };
                let r = constant(range, kb.taxonomies()).ok();
                let bounds = match &r {
                    Some(Value::Range(r)) => match (r.0.as_quantity(), r.1.as_quantity()) {
                        (Some(a), Some(b)) if a.dim.is_dimensionless() && b.dim.is_dimensionless() => Some((a.value, b.value)),
                        _ => None,
                    },
                    _ => None,
                };
                let Some((lo, hi)) = bounds else {
                    check(false, expr_text(range), "a belief range is written LO .. HI (plain numbers)".into());
                    continue;
                };
                let b = n.belief.value;
                let eps = 1e-9;
                check(
                    b >= lo - eps && b <= hi + eps,
                    format!("belief of {} in {} .. {}", n.node, belief_text(lo), belief_text(hi)),
                    format!("belief {}", belief_text(b)),
                );
            }
            ExpectKind::Excluded { node, negated } => {
                let Some(n) = inf.node(&node.dotted()) else {
                    check(false, node.dotted(), unknown_node(node));
                    continue;
                };
                let actual = match &n.excluded_by {
                    Some(x) => format!("excluded by rule {} (rule_out {}, firing #{})", x.rule, x.node, x.firing),
                    None => "not excluded".to_string(),
                };
                let expected = format!("{} {}excluded", n.node, if *negated { "not " } else { "" });
                check(n.excluded_by.is_some() != *negated, expected, actual);
            }
            ExpectKind::Mentions { text } => {
                let explanation = match inf.explanation() {
                    Some(w) => w.to_string(),
                    None => inference_text(&inf, &TextOptions::default()),
                };
                let ok = explanation.contains(&text.value);
                let actual = if ok {
                    "mentioned".to_string()
                } else {
                    format!("the explanation of {} does not mention it", chosen_text())
                };
                check(ok, format!("the explanation mentions {:?}", text.value), actual);
            }
            ExpectKind::WhyNotMentions { node, text } => match inf.why_not(&node.dotted()) {
                Err(err) => check(false, node.dotted(), err.to_string()),
                Ok(w) => {
                    let s = w.to_string();
                    let ok = s.contains(&text.value);
                    let actual = if ok { "mentioned".to_string() } else { format!("why-not says:\n{}", s.trim_end()) };
                    check(ok, format!("why-not {} mentions {:?}", w.node, text.value), actual);
                }
            },
            ExpectKind::Fact(expr) => {
                let compiled = match kb.program().compile_expr(expr, &lines, registry) {
                    Ok(c) => c,
                    Err(err) => {
                        check(false, expr_text(expr), format!("cannot evaluate: {}", err.message));
                        continue;
                    }
                };
                let result = session.eval(&compiled, &problem as &dyn Any);
                // For a comparison, show the left side's actual value.
                let lhs = match &expr.kind {
                    ExprKind::Binary {
                        op: BinaryOp::Eq | BinaryOp::Ne | BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge | BinaryOp::In,
                        lhs,
                        ..
                    } =>
                    {
                        kb.program()
                            .compile_expr(lhs, &lines, registry)
                            .ok()
                            .map(|c| (expr_text(lhs), session.eval(&c, &problem as &dyn Any)))
                    }
                    _ => None,
                };
                let actual = match (&result, lhs) {
                    (_, Some((t, Ok(v)))) => format!("{t} = {}", inf.display.of_fact(&t).text(&v)),
                    (_, Some((t, Err(m)))) => format!("{t}: {m}"),
                    (Ok(v), None) => inf.display.of_fact(&expr_text(expr)).text(v),
                    (Err(m), None) => m.clone(),
                };
                check(matches!(result, Ok(Value::Bool(true))), expr_text(expr), actual);
            }
            ExpectKind::Status(s) => match s.name.as_str() {
                "no_grasp" => check(inf.chosen.is_none(), "no grasp chosen".into(), chosen_text()),
                "ok" | "chosen" => check(inf.chosen.is_some(), "a grasp chosen".into(), chosen_text()),
                other => check(
                    false,
                    format!("status {other}"),
                    "`prehensile test` checks the grasp type only: statuses other than ok and no_grasp need the grip planner".into(),
                ),
            },
        }
    }
    outcome.inference = Some(inf);
    outcome
}

/// Why the `.case` files could not be collected.
#[derive(Debug, thiserror::Error)]
pub enum CaseFileError {
    /// A path given does not exist or a folder could not be listed.
    #[error(transparent)]
    Find(#[from] dsl::workspace::WorkspaceError),
    /// A case file was found but could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
}

/// One `.case` file, read.
#[derive(Clone, Debug)]
pub struct CaseFile {
    /// The file as found.
    pub path: std::path::PathBuf,
    /// Its text.
    pub text: String,
}

impl CaseFile {
    /// Every `.case` file under `paths` (files are taken as given; folders are searched),
    /// sorted.
    pub fn collect(paths: &[std::path::PathBuf]) -> Result<Vec<CaseFile>, CaseFileError> {
        let mut files = Vec::new();
        for p in paths {
            let found = dsl::workspace::collect_files(std::slice::from_ref(p))?;
            let is_dir = p.is_dir();
            for f in found {
                if is_dir && f.extension().and_then(|e| e.to_str()) != Some("case") {
                    continue;
                }
                let text = std::fs::read_to_string(&f).map_err(|source| CaseFileError::Read {
                    path: f.clone(),
                    source,
                })?;
                files.push(CaseFile { path: f, text });
            }
        }
        files.sort_by(|a, b| a.path.cmp(&b.path));
        files.dedup_by(|a, b| a.path == b.path);
        Ok(files)
    }
}

/// The cases of one file, and the items that did not parse.
#[derive(Debug)]
pub struct CaseFileReport {
    /// Each case that parsed, in the order written.
    pub cases: Vec<CaseOutcome>,
    /// Each error of parsing or checking, rendered like a compiler's diagnostic (a case with
    /// an error in it does not run).
    pub syntax_errors: Vec<String>,
}

/// Parses a case file, checks it against the knowledge base and runs each of its cases that
/// checked clean: the engine compiles only checked expressions.
pub fn run_case_file(file: &CaseFile, env: &CaseEnv<'_>) -> CaseFileReport {
    let name = file.path.display().to_string();
    let mut sources = dsl::source::SourceMap::new();
    let kb_ids: Vec<_> = env
        .kb
        .files()
        .iter()
        .map(|f| sources.add(f.path.clone(), f.text.clone()))
        .collect();
    let id = sources.add(name.clone(), file.text.clone());
    let parsed = dsl::parse(id, &file.text);
    let mut inputs: Vec<dsl::check::CheckInput<'_>> = env
        .kb
        .files()
        .iter()
        .zip(&kb_ids)
        .map(|(f, fid)| dsl::check::CheckInput {
            file: *fid,
            kind: dsl::source::FileKind::from_name(&f.path),
            ast: &f.ast,
        })
        .collect();
    inputs.push(dsl::check::CheckInput {
        file: id,
        kind: dsl::source::FileKind::from_name(&name),
        ast: &parsed.ast,
    });
    let check_env = dsl::check::CheckEnv::with_builtins(env.registry.signatures());
    let mut errors: Vec<_> = parsed
        .diagnostics
        .iter()
        .cloned()
        .chain(
            dsl::check::check(&inputs, &check_env)
                .into_iter()
                .filter(|d| d.file == Some(id)),
        )
        .filter(|d| d.is_error())
        .collect();
    dsl::diagnostic::sort(&mut errors);
    // A case with an error in it does not run; the others do.
    let broken = |c: &CaseDecl| {
        errors.iter().any(|d| {
            d.primary()
                .is_some_and(|l| l.span.start >= c.span.start && l.span.start < c.span.end)
        })
    };
    let syntax_errors = errors
        .iter()
        .map(|d| {
            dsl::diagnostic::render_plain(std::slice::from_ref(d), &sources)
                .trim_end()
                .to_string()
        })
        .collect();
    let base = super::base_dir_of(&file.path);
    let cases = parsed
        .ast
        .items
        .iter()
        .filter_map(|item| match item {
            dsl::ast::Item::Case(c) if !broken(c) => {
                Some(run_case(&name, &file.text, c, base.as_deref(), env))
            }
            _ => None,
        })
        .collect();
    CaseFileReport {
        cases,
        syntax_errors,
    }
}
