//! `evaluate`'s output as text, JSON, Markdown or self-contained HTML (the confusion matrix as
//! a heat map). Same input, same bytes: no times, no paths but the table's as given.

use std::fmt::Write as _;

use super::Evaluation;
use super::metrics::{Confusion, RowResult, RuleStat};

/// Which rows to list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowsShown {
    /// The rows in the totals.
    Counted,
    /// Every row.
    All,
    /// No row list.
    None,
}

fn rows_text(n: usize) -> String {
    format!("{n} row{}", if n == 1 { "" } else { "s" })
}

fn pct(v: f64) -> String {
    format!("{:.1}%", 100.0 * v)
}

fn num(v: f64) -> String {
    format!("{v:.3}")
}

fn shown(e: &Evaluation, which: RowsShown) -> impl Iterator<Item = &RowResult> {
    e.rows.iter().filter(move |r| match which {
        RowsShown::Counted => r.counted,
        RowsShown::All => true,
        RowsShown::None => false,
    })
}

/// The figures as (label, value) lines, shared by every format.
fn figure_lines(e: &Evaluation) -> Vec<(&'static str, String)> {
    let t = &e.totals;
    let k = e.belief_sharpness.map_or_else(
        || "as each row's rules set it".to_string(),
        |k| format!("k = {k}"),
    );
    vec![
        (
            "first choice observed at all",
            format!("{} of rows", pct(t.first_observed)),
        ),
        (
            "first choice covers",
            format!(
                "{} of observations (mean per row {})",
                pct(t.coverage),
                pct(t.mean_share)
            ),
        ),
        (
            "first choice is the majority",
            format!("{} of rows", pct(t.first_is_majority)),
        ),
        (
            "majority in the top 3",
            format!("{} of rows", pct(t.top3_agreement)),
        ),
        (
            "a top-3 grasp observed",
            format!("{} of rows", pct(t.top3_observed)),
        ),
        ("mean reciprocal rank", num(t.mean_reciprocal_rank)),
        (
            "log-loss",
            format!(
                "{} nats per observation (p the engine's probability, softmax {k}, floored at {})",
                num(t.log_loss),
                e.probability_floor
            ),
        ),
        ("no choice", rows_text(t.no_choice)),
    ]
}

fn heading(e: &Evaluation) -> String {
    format!(
        "evaluation of {}: {} rows, taxonomy {}, hand {}",
        e.table,
        e.rows.len(),
        e.taxonomy,
        e.hand
    )
}

fn totals_heading(e: &Evaluation) -> String {
    format!(
        "totals over the {} rows with at least {} observations ({} observations, {} unmatched: platform, outside the Feix taxonomy)",
        e.totals.rows, e.min_observations, e.totals.observations, e.totals.unmatched
    )
}

fn flag(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn loss_text(r: &RowResult) -> String {
    r.log_loss.map_or_else(|| "-".into(), num)
}

/// Plain text.
pub fn text(e: &Evaluation, rows: RowsShown) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", heading(e));
    let _ = writeln!(s, "{}:", totals_heading(e));
    for (k, v) in figure_lines(e) {
        let _ = writeln!(s, "  {k:<30} {v}");
    }
    let a = &e.all_rows;
    let _ = writeln!(
        s,
        "all {} rows: first observed {}, covers {}, majority in top 3 {}, MRR {}, log-loss {}",
        a.rows,
        pct(a.first_observed),
        pct(a.coverage),
        pct(a.top3_agreement),
        num(a.mean_reciprocal_rank),
        num(a.log_loss)
    );
    if rows != RowsShown::None {
        let _ = writeln!(
            s,
            "\nrows (line, n, first choice, observed, share, majority, top-3 agreement, reciprocal rank, log-loss; top 3):"
        );
        for r in shown(e, rows) {
            let _ = writeln!(
                s,
                "  {:>4} {:>4}  {} / {}: first {} ({}, {}), majority {} (top 3: {}), rr {}, log-loss {}; top 3 {}",
                r.line,
                r.n,
                r.object,
                r.task,
                r.first.as_deref().unwrap_or("none"),
                if r.observed {
                    "observed"
                } else {
                    "not observed"
                },
                pct(r.share),
                r.majority.as_deref().unwrap_or("none"),
                flag(r.top3_agreement),
                num(r.reciprocal_rank),
                loss_text(r),
                r.top3.join(", ")
            );
        }
    }
    let _ = writeln!(
        s,
        "\nconfusion (rows: first choice; columns: majority; counted rows):"
    );
    let c = &e.confusion;
    let w = c.first.iter().map(String::len).max().unwrap_or(4).max(4);
    for (i, f) in c.first.iter().enumerate() {
        let cells: Vec<String> = c
            .majority
            .iter()
            .zip(c.counts.get(i).into_iter().flatten())
            .filter(|(_, n)| **n > 0)
            .map(|(m, n)| format!("{m} {n}"))
            .collect();
        let _ = writeln!(s, "  {f:<w$}  {}", cells.join(", "));
    }
    let _ = writeln!(
        s,
        "\nrules (counted rows each fired on; share of those rows' observations inside each suggested node):"
    );
    for r in &e.rules {
        let sug = suggestion_texts(r);
        let _ = writeln!(
            s,
            "  {} ({}): {}, first observed {}{}{}",
            r.rule,
            r.location,
            rows_text(r.rows),
            pct(r.first_observed),
            if sug.is_empty() { "" } else { "; " },
            sug.join("; ")
        );
    }
    s
}

/// The JSON document (`prehensile.evaluation/1`).
pub fn json(e: &Evaluation) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(e).map(|mut s| {
        s.push('\n');
        s
    })
}

fn md_escape(s: &str) -> String {
    s.replace('|', "\\|")
}

/// Each suggestion of a rule as "node cf X: share", the same in every format.
fn suggestion_texts(r: &RuleStat) -> Vec<String> {
    r.suggestions
        .iter()
        .map(|x| {
            format!(
                "{} cf {}: {}",
                x.node,
                x.cf.map_or_else(|| "(computed)".into(), |v| v.to_string()),
                pct(x.share)
            )
        })
        .collect()
}

fn rule_rows(rules: &[RuleStat]) -> Vec<[String; 5]> {
    rules
        .iter()
        .map(|r| {
            let sug = suggestion_texts(r);
            [
                r.rule.clone(),
                r.location.clone(),
                r.rows.to_string(),
                pct(r.first_observed),
                sug.join("; "),
            ]
        })
        .collect()
}

fn row_cells(r: &RowResult) -> [String; 12] {
    [
        r.line.to_string(),
        r.object.clone(),
        r.task.clone(),
        r.n.to_string(),
        r.first.clone().unwrap_or_else(|| "none".into()),
        r.top3.join(", "),
        r.majority.clone().unwrap_or_else(|| "none".into()),
        flag(r.observed).into(),
        pct(r.share),
        flag(r.top3_agreement).into(),
        num(r.reciprocal_rank),
        loss_text(r),
    ]
}

const ROW_HEAD: [&str; 12] = [
    "line",
    "object",
    "task",
    "n",
    "first",
    "top 3",
    "majority",
    "observed",
    "share",
    "top-3 agreement",
    "rr",
    "log-loss",
];

const RULE_HEAD: [&str; 5] = [
    "rule",
    "where",
    "rows",
    "first observed",
    "suggestions: share observed",
];

/// Markdown.
pub fn markdown(e: &Evaluation, rows: RowsShown) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {}\n\n{}.\n",
        md_escape(&heading(e)),
        md_escape(&totals_heading(e))
    );
    let _ = writeln!(s, "| figure | value |\n|---|---|");
    for (k, v) in figure_lines(e) {
        let _ = writeln!(s, "| {k} | {v} |");
    }
    let c = &e.confusion;
    let _ = writeln!(
        s,
        "\n## Confusion (rows: first choice; columns: majority)\n"
    );
    let _ = writeln!(
        s,
        "| first \\ majority | {} |\n|---|{}",
        c.majority
            .iter()
            .map(|m| md_escape(m))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(c.majority.len())
    );
    for (i, f) in c.first.iter().enumerate() {
        let cells: Vec<String> = c
            .counts
            .get(i)
            .into_iter()
            .flatten()
            .map(|n| {
                if *n == 0 {
                    String::new()
                } else {
                    n.to_string()
                }
            })
            .collect();
        let _ = writeln!(s, "| {} | {} |", md_escape(f), cells.join(" | "));
    }
    let _ = writeln!(
        s,
        "\n## Rules\n\n| {} |\n|{}",
        RULE_HEAD.join(" | "),
        "---|".repeat(RULE_HEAD.len())
    );
    for r in rule_rows(&e.rules) {
        let cells: Vec<String> = r.iter().map(|c| md_escape(c)).collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    if rows != RowsShown::None {
        let _ = writeln!(
            s,
            "\n## Rows\n\n| {} |\n|{}",
            ROW_HEAD.join(" | "),
            "---|".repeat(ROW_HEAD.len())
        );
        for r in shown(e, rows) {
            let cells: Vec<String> = row_cells(r).iter().map(|c| md_escape(c)).collect();
            let _ = writeln!(s, "| {} |", cells.join(" | "));
        }
    }
    s
}

fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c => o.push(c),
        }
    }
    o
}

/// The confusion matrix as a heat map: each cell's red in proportion to its count, the
/// diagonal (first choice = majority) outlined.
fn heat_map(c: &Confusion) -> String {
    let max = c.counts.iter().flatten().copied().max().unwrap_or(0).max(1);
    let mut s = String::from("<table class=\"heat\">\n<tr><th>first \\ majority</th>");
    for m in &c.majority {
        let _ = write!(s, "<th class=\"col\"><span>{}</span></th>", esc(m));
    }
    s.push_str("</tr>\n");
    for (i, f) in c.first.iter().enumerate() {
        let _ = write!(s, "<tr><th>{}</th>", esc(f));
        for (j, m) in c.majority.iter().enumerate() {
            let n = c.counts.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0);
            let alpha = f64::from(n) / f64::from(max);
            let diag = if f == m { " class=\"diag\"" } else { "" };
            let text = if n == 0 { String::new() } else { n.to_string() };
            let _ = write!(
                s,
                "<td{diag} style=\"background: rgba(200, 30, 30, {alpha:.3})\" title=\"{} / {}: {n}\">{text}</td>",
                esc(f),
                esc(m)
            );
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
    s
}

/// Self-contained HTML (no scripts, no network).
pub fn html(e: &Evaluation, rows: RowsShown) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n\
body {{ font-family: sans-serif; margin: 2em; }}\n\
table {{ border-collapse: collapse; margin: 1em 0; }}\n\
td, th {{ border: 1px solid #ccc; padding: 2px 6px; font-size: 90%; }}\n\
table.heat td {{ text-align: center; min-width: 1.6em; }}\n\
table.heat td.diag {{ outline: 2px solid #333; }}\n\
th.col {{ height: 9em; vertical-align: bottom; }}\n\
th.col span {{ writing-mode: vertical-rl; transform: rotate(180deg); white-space: nowrap; }}\n\
</style>\n</head>\n<body>\n",
        esc(&heading(e))
    );
    let _ = writeln!(
        s,
        "<h1>{}</h1>\n<p>{}.</p>\n<table>",
        esc(&heading(e)),
        esc(&totals_heading(e))
    );
    for (k, v) in figure_lines(e) {
        let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(&v));
    }
    s.push_str("</table>\n<h2>Confusion: first choice (rows) against majority (columns)</h2>\n");
    s.push_str(&heat_map(&e.confusion));
    let table = |head: &[&str], body: Vec<Vec<String>>| {
        let mut t = String::from("<table>\n<tr>");
        for h in head {
            let _ = write!(t, "<th>{}</th>", esc(h));
        }
        t.push_str("</tr>\n");
        for r in body {
            t.push_str("<tr>");
            for c in r {
                let _ = write!(t, "<td>{}</td>", esc(&c));
            }
            t.push_str("</tr>\n");
        }
        t.push_str("</table>\n");
        t
    };
    s.push_str("<h2>Rules</h2>\n");
    s.push_str(&table(
        &RULE_HEAD,
        rule_rows(&e.rules).into_iter().map(Vec::from).collect(),
    ));
    if rows != RowsShown::None {
        s.push_str("<h2>Rows</h2>\n");
        s.push_str(&table(
            &ROW_HEAD,
            shown(e, rows).map(|r| Vec::from(row_cells(r))).collect(),
        ));
    }
    s.push_str("</body>\n</html>\n");
    s
}
