//! The report as one self-contained HTML file: inline CSS, inline SVG, no script, no external
//! asset (a Content-Security-Policy forbids loading any). The markup is well-formed XML
//! (XHTML-compatible: every element closed, every attribute quoted, no named entities), so it
//! can be checked with an XML parser.

use std::fmt::Write as _;

use super::format::{belief, cf, deg, num, xml, xml_rich};
use super::markdown::{object_name, tree_text};
use super::model::{
    ALTERNATIVE_COLUMNS, CONTACT_COLUMNS, FiringRow, PlanPart, RANKING_COLUMNS, REJECTION_COLUMNS,
    Report, SCORE_COLUMNS,
};
use super::svg;

const CSS: &str = r#"
:root { --ink: #222; --muted: #666; --line: #d8d8d8; --accent: #1f5fbf; --ok: #2e7d32; --bad: #b03030; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); background: #f6f7f9; font: 15px/1.5 "DejaVu Sans", Helvetica, Arial, sans-serif; }
header { background: #1d2b3a; color: #fff; padding: 22px 32px 18px; }
header h1 { margin: 0 0 4px; font-size: 26px; font-weight: 600; }
header p { margin: 0; color: #c9d4e0; }
.badge { display: inline-block; padding: 1px 10px; border-radius: 10px; font-size: 13px; font-weight: 600; margin-left: 10px; vertical-align: middle; }
.badge.ok { background: #d7f0d9; color: #1b5e20; }
.badge.no { background: #f7d9d9; color: #8b1a1a; }
nav { background: #fff; border-bottom: 1px solid var(--line); padding: 8px 32px; font-size: 13px; }
nav a { color: var(--accent); text-decoration: none; margin-right: 14px; white-space: nowrap; }
main { max-width: 1240px; margin: 0 auto; padding: 8px 24px 40px; }
section { background: #fff; border: 1px solid var(--line); border-radius: 6px; margin: 18px 0; padding: 6px 22px 16px; }
h2 { font-size: 19px; margin: 14px 0 10px; color: #1d2b3a; }
h3 { font-size: 15px; margin: 18px 0 6px; }
p.answer { font-size: 16px; line-height: 1.6; }
table { border-collapse: collapse; margin: 8px 0 12px; font-size: 13.5px; }
th, td { border: 1px solid var(--line); padding: 4px 9px; text-align: left; vertical-align: top; }
th { background: #f0f2f5; font-weight: 600; }
table.kv th { width: 12em; background: #f7f8fa; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.yes { color: var(--ok); font-weight: 700; }
td.no { color: var(--bad); font-weight: 700; }
code { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 12.5px; background: #f2f3f5; padding: 0 3px; border-radius: 3px; }
pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 12px; background: #f7f8fa; border: 1px solid var(--line); padding: 8px 10px; overflow-x: auto; }
blockquote { margin: 6px 0 10px; padding: 4px 12px; border-left: 4px solid #b9c9e4; color: #37475a; background: #f5f8fd; }
.cf { display: inline-block; min-width: 3.2em; text-align: center; border-radius: 4px; padding: 0 6px; font-weight: 700; font-size: 13px; }
.cf.pos { background: #d7f0d9; color: #1b5e20; }
.cf.neg { background: #f7d9d9; color: #8b1a1a; }
.firing { border-left: 3px solid var(--line); padding-left: 14px; margin: 10px 0 16px; }
.muted { color: var(--muted); font-size: 13px; }
figure { margin: 10px 0; }
figure svg { max-width: 100%; height: auto; display: block; border: 1px solid var(--line); border-radius: 4px; }
figcaption { color: var(--muted); font-size: 13px; margin-top: 6px; }
details summary { cursor: pointer; color: var(--accent); margin: 6px 0; }
ol.phases > li { margin-bottom: 8px; }
footer { text-align: center; color: var(--muted); font-size: 12px; padding: 10px 0 30px; }
@media print { body { background: #fff; } nav { display: none; } section { break-inside: avoid; border: none; } }
"#;

fn esc(s: &str) -> String {
    xml(s)
}

fn kv_table(o: &mut String, rows: &[super::model::KeyValue]) {
    o.push_str("<table class=\"kv\">\n");
    for kv in rows {
        let _ = writeln!(
            o,
            "<tr><th scope=\"row\">{}</th><td>{}</td></tr>",
            esc(&kv.key),
            esc(&kv.value)
        );
    }
    o.push_str("</table>\n");
}

/// A table: `head` cells, then rows of (class, cell) pairs (cells already escaped).
fn table(o: &mut String, head: &[&str], rows: &[Vec<(&str, String)>]) {
    o.push_str("<table>\n<thead><tr>");
    for h in head {
        let _ = write!(o, "<th scope=\"col\">{}</th>", esc(h));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        o.push_str("<tr>");
        for (class, cell) in r {
            if class.is_empty() {
                let _ = write!(o, "<td>{cell}</td>");
            } else {
                let _ = write!(o, "<td class=\"{class}\">{cell}</td>");
            }
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody>\n</table>\n");
}

fn code(s: &str) -> String {
    format!("<code>{}</code>", esc(s))
}

fn cf_badge(v: f64) -> String {
    format!(
        "<span class=\"cf {}\">{}</span>",
        if v >= 0.0 { "pos" } else { "neg" },
        esc(&cf(v))
    )
}

fn firing(o: &mut String, f: &FiringRow) {
    if let Some(r) = &f.rationale {
        let _ = writeln!(o, "<blockquote>{}</blockquote>", esc(r));
    }
    if !f.matched.is_empty() {
        let rows: Vec<Vec<(&str, String)>> = f
            .matched
            .iter()
            .map(|m| {
                vec![
                    ("", code(&m.fact)),
                    ("", esc(&m.value)),
                    ("", esc(&m.source)),
                ]
            })
            .collect();
        table(o, &["fact matched", "value", "from"], &rows);
    }
    if !f.calls.is_empty() {
        let rows: Vec<Vec<(&str, String)>> = f
            .calls
            .iter()
            .map(|c| vec![("", code(&c.call)), ("", esc(&c.result))])
            .collect();
        table(o, &["builtin called", "result"], &rows);
    }
    if !f.effects.is_empty() {
        let _ = writeln!(
            o,
            "<p class=\"muted\">It did: {}</p>",
            f.effects
                .iter()
                .map(|e| code(e))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
}

fn section_open(o: &mut String, id: &str, title: &str) {
    let _ = writeln!(o, "<section id=\"{id}\">\n<h2>{}</h2>", esc(title));
}

fn figure(o: &mut String, svg: &str, caption: &str) {
    let _ = writeln!(
        o,
        "<figure>\n{}<figcaption>{}</figcaption>\n</figure>",
        svg,
        esc(caption)
    );
}

/// The report as one HTML page.
pub fn render(r: &Report) -> String {
    let mut sections: Vec<(&str, &str)> = vec![
        ("answer", "The answer"),
        ("taxonomy", "The taxonomy"),
        ("evidence", "The evidence"),
    ];
    if r.runner_up.is_some() {
        sections.push(("runner-up", "Why not the runner-up"));
    }
    sections.push(("excluded", "Excluded branches"));
    sections.push(("ranking", "Ranking"));
    sections.push(("grip", "The grip"));
    if let Some(p) = &r.plan {
        if p.force_angle.is_some() {
            sections.push(("force-angle", "Force angles"));
        }
        if !p.margins.is_empty() {
            sections.push(("margins", "Margins"));
        }
        if !p.phases.is_empty() {
            sections.push(("phases", "Phases"));
        }
        sections.push(("rejected", "Rejected candidates"));
    }
    if !r.notes.is_empty() {
        sections.push(("notes", "Notes"));
    }

    let mut o = String::new();
    o.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\"/>\n");
    let _ = writeln!(o, "<title>{}</title>", esc(&r.title));
    let _ = writeln!(o, "<style>{CSS}</style>\n</head>\n<body>");
    let _ = writeln!(
        o,
        "<header>\n<h1>{}<span class=\"badge {}\">{}</span></h1>",
        esc(&r.title),
        if r.ok { "ok" } else { "no" },
        if r.ok { "grasp found" } else { "no grasp" }
    );
    if !r.file.is_empty() {
        let _ = writeln!(o, "<p>Problem file {}</p>", esc(&r.file));
    }
    o.push_str("</header>\n<nav>");
    for (id, t) in &sections {
        let _ = write!(o, "<a href=\"#{id}\">{}</a>", esc(t));
    }
    o.push_str("</nav>\n<main>\n");

    section_open(&mut o, "answer", "The answer");
    let _ = writeln!(o, "<p class=\"answer\">{}</p>", esc(&r.answer));
    kv_table(&mut o, &r.summary);
    o.push_str("</section>\n");

    section_open(&mut o, "taxonomy", "The taxonomy");
    figure(
        &mut o,
        &svg::taxonomy::render(&r.taxonomy, "tx"),
        "The chosen path is blue; excluded branches are grey and dashed (hover a node for its belief, its evidence and the excluding rule); grasps the hand cannot form are grey. Under each grasp: its belief as a number and a bar (right for, left against) and its rank.",
    );
    let _ = writeln!(
        o,
        "<details><summary>The tree as text</summary>\n<pre>{}</pre>\n</details>",
        esc(&tree_text(&r.taxonomy))
    );
    o.push_str("</section>\n");

    section_open(&mut o, "evidence", "The evidence for the choice");
    match &r.evidence {
        Some(e) => {
            let _ = writeln!(
                o,
                "<p>{} has belief <strong>{}</strong>: for {}, against {} (MYCIN's combination of the evidence on the grasp and on its ancestors, root first).</p>",
                esc(&e.title),
                esc(&num(e.belief)),
                esc(&num(e.positive)),
                esc(&num(e.negative))
            );
            for item in &e.items {
                let _ = writeln!(
                    o,
                    "<div class=\"firing\">\n<h3>{} on {} from rule {} <span class=\"muted\">{}, firing #{}</span></h3>",
                    cf_badge(item.cf),
                    code(&item.node),
                    code(&item.firing.rule),
                    esc(&item.firing.location),
                    item.firing.n
                );
                firing(&mut o, &item.firing);
                o.push_str("</div>\n");
            }
            if !e.supporting.is_empty() {
                let _ = writeln!(
                    o,
                    "<details open=\"open\"><summary>Supporting firings: {} derived the facts the evidence matched</summary>",
                    e.supporting.len()
                );
                for f in &e.supporting {
                    let _ = writeln!(
                        o,
                        "<div class=\"firing\">\n<h3>Firing #{}: rule {} <span class=\"muted\">{}</span></h3>",
                        f.n,
                        code(&f.rule),
                        esc(&f.location)
                    );
                    firing(&mut o, f);
                    o.push_str("</div>\n");
                }
                o.push_str("</details>\n");
            }
        }
        None => o.push_str("<p>Nothing was chosen.</p>\n"),
    }
    o.push_str("</section>\n");

    if let Some(ru) = &r.runner_up {
        section_open(
            &mut o,
            "runner-up",
            &format!("Why not the runner-up: {}", ru.title),
        );
        let _ = writeln!(
            o,
            "<p>{} has belief {}{}{}. {}.</p>",
            code(&ru.node),
            esc(&num(ru.belief)),
            ru.rank.map(|k| format!(", rank {k}")).unwrap_or_default(),
            ru.realisation
                .as_deref()
                .map(|x| format!(", {}", esc(x)))
                .unwrap_or_default(),
            esc(&ru.verdict)
        );
        if !ru.reasons.is_empty() {
            o.push_str("<ul>\n");
            for x in &ru.reasons {
                let _ = writeln!(
                    o,
                    "<li><strong>{}</strong>: {}{}</li>",
                    esc(&x.kind),
                    esc(&x.text),
                    x.detail
                        .as_deref()
                        .map(|d| format!(" <span class=\"muted\">({})</span>", xml_rich(d)))
                        .unwrap_or_default()
                );
            }
            o.push_str("</ul>\n");
        }
        if !ru.for_chosen.is_empty() || !ru.for_runner_up.is_empty() {
            o.push_str(
                "<p>Evidence that separates them (below their common ancestor):</p>\n<ul>\n",
            );
            for e in &ru.for_chosen {
                let _ = writeln!(o, "<li>for the chosen grasp: {}</li>", esc(e));
            }
            for e in &ru.for_runner_up {
                let _ = writeln!(o, "<li>for the runner-up: {}</li>", esc(e));
            }
            o.push_str("</ul>\n");
        }
        if !ru.unfired.is_empty() {
            let _ = writeln!(
                o,
                "<details><summary>{} rule{} would have supported it but did not fire</summary>",
                ru.unfired.len(),
                if ru.unfired.len() == 1 { "" } else { "s" }
            );
            let rows: Vec<Vec<(&str, String)>> = ru
                .unfired
                .iter()
                .map(|x| {
                    vec![
                        ("", esc(&x.text)),
                        ("", xml_rich(x.detail.as_deref().unwrap_or(""))),
                    ]
                })
                .collect();
            table(&mut o, &["rule", "first failing condition"], &rows);
            o.push_str("</details>\n");
        }
        o.push_str("</section>\n");
    }

    section_open(&mut o, "excluded", "Excluded branches");
    if r.exclusions.is_empty() {
        o.push_str("<p>No rule excluded a branch of the taxonomy.</p>\n");
    }
    for x in &r.exclusions {
        let _ = writeln!(
            o,
            "<div class=\"firing\">\n<h3>{} {} excluded by rule {} <span class=\"muted\">{}, firing #{}</span></h3>",
            esc(&x.title),
            code(&x.node),
            code(&x.firing.rule),
            esc(&x.firing.location),
            x.firing.n
        );
        if !x.grasps.is_empty() {
            let _ = writeln!(o, "<p>Grasps removed: {}.</p>", esc(&x.grasps.join(", ")));
        }
        firing(&mut o, &x.firing);
        o.push_str("</div>\n");
    }
    o.push_str("</section>\n");

    section_open(&mut o, "ranking", "The ranking");
    let rows: Vec<Vec<(&str, String)>> = r
        .ranking
        .iter()
        .map(|g| {
            vec![
                ("num", g.rank.to_string()),
                ("", esc(&g.title)),
                ("num", esc(&belief(g.belief))),
                ("", esc(&g.realisation)),
                ("", esc(&g.status)),
            ]
        })
        .collect();
    table(&mut o, &RANKING_COLUMNS, &rows);
    o.push_str("</section>\n");

    match &r.plan {
        None => {
            section_open(&mut o, "grip", "The grip");
            o.push_str("<p>No grip was planned for this inference (in the REPL, <code>plan</code> plans one).</p>\n</section>\n");
        }
        Some(p) => plan_sections(&mut o, r, p),
    }

    if !r.notes.is_empty() {
        section_open(&mut o, "notes", "Notes");
        o.push_str("<ul>\n");
        for n in &r.notes {
            let _ = writeln!(o, "<li>{}</li>", esc(n));
        }
        o.push_str("</ul>\n</section>\n");
    }
    let _ = writeln!(
        o,
        "</main>\n<footer>Prehensile {}: the report of one plan, self-contained (no script, no external files).</footer>\n</body>\n</html>",
        env!("CARGO_PKG_VERSION")
    );
    o
}

fn plan_sections(o: &mut String, r: &Report, p: &PlanPart) {
    section_open(o, "grip", "The grip");
    if let Some(reason) = &p.reason {
        let _ = writeln!(o, "<p><strong>No grip</strong>: {}.</p>", esc(reason));
    }
    if let Some(n) = &p.non_prehensile {
        let _ = writeln!(o, "<p>A non-prehensile hold: {}.</p>", esc(n));
    }
    if !p.grip.is_empty() {
        kv_table(o, &p.grip);
    }
    if !p.contacts.is_empty() {
        let rows: Vec<Vec<(&str, String)>> = p
            .contacts
            .iter()
            .map(|c| {
                vec![
                    ("", esc(&c.finger)),
                    ("", esc(&c.point)),
                    ("", esc(&c.normal)),
                    ("num", esc(&c.area)),
                ]
            })
            .collect();
        table(o, &CONTACT_COLUMNS, &rows);
    }
    if let Some(v) = &p.views {
        figure(
            o,
            &svg::views::render(v, "pv", &format!("the {}", object_name(r))),
            &format!(
                "Orthographic views in the world frame, at one scale. Friction cones (green) open into the object from each contact with half-angle atan mu = {}; the squeeze is stable when the line between the contacts lies inside both. v_a ends at the grip point g; v_o starts there.",
                deg(v.cone_half_angle)
            ),
        );
    }
    o.push_str("</section>\n");

    if let Some(fa) = &p.force_angle {
        section_open(o, "force-angle", "Force angles at the initial grab");
        figure(
            o,
            &svg::force_angle::render(fa, "fa"),
            "After the seed's figures 6-7 (Fearing 1986): as the part turns by beta, both force angles fall by beta. A finger sticks while its angle lies in the green band |alpha| <= phi = atan mu; in the blue window both stick. The dots are the grip as planned (beta = 0).",
        );
        let window = fa.window_text();
        let _ = writeln!(
            o,
            "<p>The faces meet at psi = {}; mu = {}, so phi = {}. At the grip alpha1 = {} and alpha2 = {}; {}. {}.</p>",
            esc(&deg(fa.psi)),
            esc(&num(fa.mu)),
            esc(&deg(fa.phi)),
            esc(&deg(fa.alpha[0])),
            esc(&deg(fa.alpha[1])),
            esc(&window),
            esc(&super::markdown::capitalise(&fa.summary))
        );
        o.push_str("</section>\n");
    }

    if !p.margins.is_empty() {
        section_open(o, "margins", "Margins");
        let rows: Vec<Vec<(&str, String)>> = p
            .margins
            .iter()
            .map(|m| {
                let (class, mark) = match m.ok {
                    Some(true) => ("yes", "\u{2713}"),
                    Some(false) => ("no", "\u{2717}"),
                    None => ("", ""),
                };
                vec![
                    ("", esc(&m.name)),
                    ("", esc(&m.value)),
                    ("", esc(&m.requirement)),
                    (class, mark.to_string()),
                    (
                        "",
                        format!("<span class=\"muted\">{}</span>", esc(&m.detail)),
                    ),
                ]
            })
            .collect();
        table(o, &["margin", "value", "against", "met", "how"], &rows);
        if let Some(s) = &p.score {
            let _ = writeln!(
                o,
                "<h3>Ranking score {}</h3>\n<p class=\"muted\">Weighted terms, each mapped to 0..1 (higher is better); the score is their weighted mean.</p>",
                esc(&num(s.total))
            );
            let rows: Vec<Vec<(&str, String)>> = s
                .terms
                .iter()
                .map(|t| {
                    vec![
                        ("", esc(&t.name)),
                        ("num", esc(&t.raw)),
                        ("num", esc(&num(t.value))),
                        ("num", esc(&num(t.weight))),
                        ("num", esc(&num(t.contribution))),
                    ]
                })
                .collect();
            table(o, &SCORE_COLUMNS, &rows);
        }
        o.push_str("</section>\n");
    }

    if !p.phases.is_empty() {
        section_open(o, "phases", "Grasp phases");
        o.push_str("<ol class=\"phases\">\n");
        for ph in &p.phases {
            let _ = write!(
                o,
                "<li><strong>{}</strong>: {}.",
                esc(&ph.name),
                esc(&ph.summary)
            );
            if !ph.details.is_empty() {
                o.push_str("<ul>");
                for d in &ph.details {
                    let _ = write!(o, "<li class=\"muted\">{}</li>", esc(d));
                }
                o.push_str("</ul>");
            }
            o.push_str("</li>\n");
        }
        o.push_str("</ol>\n</section>\n");
    }

    let rj = &p.rejections;
    section_open(o, "rejected", "Rejected candidates");
    if let Some(funnel) = rj.funnel_text() {
        let _ = writeln!(o, "<p>Candidates: {}.</p>", esc(&funnel));
    }
    if rj.rows.is_empty() {
        o.push_str("<p>No candidate was rejected.</p>\n");
    } else {
        let _ = writeln!(o, "<p>{} rejected, by reason:</p>", rj.total);
        let rows: Vec<Vec<(&str, String)>> = rj
            .rows
            .iter()
            .map(|x| {
                vec![
                    ("", code(&x.reason)),
                    ("num", x.count.to_string()),
                    ("", esc(&x.description)),
                    (
                        "",
                        format!("<span class=\"muted\">{}</span>", esc(&x.example)),
                    ),
                ]
            })
            .collect();
        table(o, &REJECTION_COLUMNS, &rows);
    }
    if let Some(t) = &rj.third_finger {
        let _ = writeln!(o, "<p>{}</p>", esc(t));
    }
    if !p.alternatives.is_empty() {
        o.push_str("<h3>Alternatives</h3>\n");
        let rows: Vec<Vec<(&str, String)>> = p
            .alternatives
            .iter()
            .map(|a| {
                vec![
                    ("num", a.rank.to_string()),
                    ("num", esc(&num(a.score))),
                    ("", esc(&a.grip_point)),
                    ("", esc(&a.approach)),
                    ("", esc(&a.closing)),
                    ("num", esc(&a.width)),
                    ("num", esc(&a.force)),
                ]
            })
            .collect();
        table(o, &ALTERNATIVE_COLUMNS, &rows);
    }
    o.push_str("</section>\n");
}
