//! The report as Markdown, readable as plain text: tables, lists and fenced text. Diagrams are
//! SVG files written beside the Markdown file and linked relatively (`mug.taxonomy.svg`, ...)
//! when the report has a file name; every diagram also has a plain-text stand-in (the tree as
//! indented text, the force angles as a table, the views' numbers in the grip tables), so
//! nothing is lost on a terminal or when the report goes to standard output.

use std::fmt::Write as _;

use super::format::{belief, cf, deg, md, md_code, md_rich, num};
use super::model::{
    ALTERNATIVE_COLUMNS, CONTACT_COLUMNS, FiringRow, NodeState, RANKING_COLUMNS, REJECTION_COLUMNS,
    Report, SCORE_COLUMNS, Tree,
};
use super::svg;

/// How to write the Markdown.
#[derive(Clone, Debug, Default)]
pub struct MarkdownOptions {
    /// Write the diagrams as `STEM.taxonomy.svg`, `STEM.views.svg` and `STEM.force_angle.svg`
    /// and link them; `None` for text stand-ins only.
    pub figure_stem: Option<String>,
}

/// A diagram to write beside the Markdown file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Figure {
    /// The file name, relative to the Markdown file.
    pub file_name: String,
    /// The SVG text.
    pub svg: String,
}

/// The Markdown text and the diagrams it links.
#[derive(Clone, Debug)]
pub struct Markdown {
    /// The Markdown text.
    pub text: String,
    /// The figures it links to, to be written beside it.
    pub figures: Vec<Figure>,
}

/// A fenced block whose fence is longer than any run of backticks inside.
fn fenced(out: &mut String, info: &str, body: &str) {
    let mut longest = 0;
    let mut run = 0;
    for c in body.chars() {
        if c == '`' {
            run += 1;
            longest = longest.max(run);
        } else {
            run = 0;
        }
    }
    let fence = "`".repeat(longest.max(2) + 1);
    let _ = writeln!(out, "{fence}{info}\n{}\n{fence}\n", body.trim_end());
}

fn row(out: &mut String, cells: &[String]) {
    let _ = writeln!(out, "| {} |", cells.join(" | "));
}

fn table(out: &mut String, head: &[&str], rows: &[Vec<String>]) {
    row(out, &head.iter().map(|h| h.to_string()).collect::<Vec<_>>());
    row(
        out,
        &head.iter().map(|_| "---".to_string()).collect::<Vec<_>>(),
    );
    for r in rows {
        row(out, r);
    }
    out.push('\n');
}

/// The taxonomy as indented text: a marker column, the node, its belief and state.
pub fn tree_text(t: &Tree) -> String {
    let mut lines = Vec::new();
    let mut width = 0;
    for n in &t.nodes {
        let mut s = format!("{}{}", "  ".repeat(n.depth as usize), n.name);
        if let Some(k) = n.number {
            s.push_str(&format!(" #{k}"));
        }
        if n.label != n.name {
            s.push_str(&format!(" \"{}\"", n.label));
        }
        width = width.max(s.chars().count());
        lines.push(s);
    }
    let mut out = String::new();
    for (n, s) in t.nodes.iter().zip(lines) {
        let marker = match n.state {
            NodeState::Chosen => '>',
            NodeState::OnPath => '*',
            NodeState::Excluded => 'x',
            NodeState::NotRealisable => '-',
            NodeState::Open => ' ',
        };
        let state = match n.state {
            NodeState::Chosen => "chosen".to_string(),
            NodeState::Excluded
                if n.parent.is_some_and(|p| {
                    t.nodes
                        .get(p)
                        .is_some_and(|p| p.state == NodeState::Excluded)
                }) =>
            {
                "excluded".to_string()
            }
            NodeState::Excluded => n.excluding_rule.as_deref().map_or_else(
                || "excluded".to_string(),
                |r| format!("excluded by rule {r}"),
            ),
            NodeState::NotRealisable if n.is_grasp => "the hand cannot form it".to_string(),
            _ => String::new(),
        };
        let belief = if n.is_grasp || n.belief.abs() > 1e-12 {
            // Right-aligned: a minus sign does not shift the digits.
            format!("{:>6}", belief(n.belief))
        } else {
            String::new()
        };
        let rank = n.rank.map(|r| format!("rank {r}")).unwrap_or_default();
        let tail = [belief, rank, state]
            .into_iter()
            .filter(|s| !s.is_empty())
            .collect::<Vec<_>>()
            .join("  ");
        let line = format!("{marker} {s:<width$}  {tail}");
        let _ = writeln!(out, "{}", line.trim_end());
    }
    out
}

fn firing(out: &mut String, f: &FiringRow) {
    if let Some(r) = &f.rationale {
        let _ = writeln!(out, "> {}\n", md(r));
    }
    if !f.matched.is_empty() {
        let rows: Vec<Vec<String>> = f
            .matched
            .iter()
            .map(|m| vec![md_code(&m.fact), md(&m.value), md(&m.source)])
            .collect();
        table(out, &["fact matched", "value", "from"], &rows);
    }
    if !f.calls.is_empty() {
        let rows: Vec<Vec<String>> = f
            .calls
            .iter()
            .map(|c| vec![md_code(&c.call), md(&c.result)])
            .collect();
        table(out, &["builtin called", "result"], &rows);
    }
    if !f.effects.is_empty() {
        let _ = writeln!(
            out,
            "It did: {}.\n",
            f.effects
                .iter()
                .map(|e| md_code(e))
                .collect::<Vec<_>>()
                .join("; ")
        );
    }
}

fn figure(
    out: &mut String,
    figures: &mut Vec<Figure>,
    stem: Option<&str>,
    kind: &str,
    alt: &str,
    svg: String,
) {
    if let Some(stem) = stem {
        let file_name = format!("{stem}.{kind}.svg");
        let _ = writeln!(out, "![{}]({})\n", md(alt), file_name);
        figures.push(Figure { file_name, svg });
    }
}

/// The report as Markdown.
pub fn render(r: &Report, opts: &MarkdownOptions) -> Markdown {
    let stem = opts.figure_stem.as_deref();
    let mut figures = Vec::new();
    let mut o = String::new();
    let _ = writeln!(o, "# {}\n", md(&r.title));
    if !r.file.is_empty() {
        let _ = writeln!(o, "Problem file: {}\n", md_code(&r.file));
    }

    let _ = writeln!(o, "## The answer\n\n{}\n", md(&r.answer));
    let rows: Vec<Vec<String>> = r
        .summary
        .iter()
        .map(|kv| vec![md(&kv.key), md(&kv.value)])
        .collect();
    table(&mut o, &["", ""], &rows);

    let _ = writeln!(o, "## The taxonomy\n");
    figure(
        &mut o,
        &mut figures,
        stem,
        "taxonomy",
        &format!("The {} taxonomy with the chosen path", r.taxonomy.name),
        svg::taxonomy::render(&r.taxonomy, "tx"),
    );
    let _ = writeln!(
        o,
        "Marks: `>` the chosen grasp, `*` its path, `x` excluded (with the rule), `-` the hand cannot form it. Numbers are beliefs (certainty factors combined over a node and its ancestors).\n"
    );
    fenced(&mut o, "text", &tree_text(&r.taxonomy));

    let _ = writeln!(o, "## The evidence for the choice\n");
    match &r.evidence {
        Some(e) => {
            let _ = writeln!(
                o,
                "{} has belief {}: for {}, against {} (MYCIN's combination of the evidence on the grasp and on its ancestors, root first).\n",
                md(&e.title),
                num(e.belief),
                num(e.positive),
                num(e.negative)
            );
            for (i, item) in e.items.iter().enumerate() {
                let _ = writeln!(
                    o,
                    "### {}. {} on {} from rule {} ({}, firing #{})\n",
                    i + 1,
                    cf(item.cf),
                    md_code(&item.node),
                    md_code(&item.firing.rule),
                    md(&item.firing.location),
                    item.firing.n
                );
                firing(&mut o, &item.firing);
            }
            if !e.supporting.is_empty() {
                let _ = writeln!(
                    o,
                    "### Supporting firings\n\nThese derived the facts the evidence above matched.\n"
                );
                for f in &e.supporting {
                    let _ = writeln!(
                        o,
                        "#### Firing #{}: rule {} ({})\n",
                        f.n,
                        md_code(&f.rule),
                        md(&f.location)
                    );
                    firing(&mut o, f);
                }
            }
        }
        None => {
            let _ = writeln!(o, "Nothing was chosen.\n");
        }
    }

    if let Some(ru) = &r.runner_up {
        let _ = writeln!(o, "## Why not the runner-up: {}\n", md(&ru.title));
        let _ = writeln!(
            o,
            "{} has belief {}{}{}. {}.\n",
            md_code(&ru.node),
            num(ru.belief),
            ru.rank.map(|k| format!(", rank {k}")).unwrap_or_default(),
            ru.realisation
                .as_deref()
                .map(|x| format!(", {}", md(x)))
                .unwrap_or_default(),
            md(&ru.verdict)
        );
        for x in &ru.reasons {
            let _ = writeln!(
                o,
                "- **{}**: {}{}",
                md(&x.kind),
                md(&x.text),
                x.detail
                    .as_deref()
                    .map(|d| format!(" ({})", md_rich(d)))
                    .unwrap_or_default()
            );
        }
        if !ru.reasons.is_empty() {
            o.push('\n');
        }
        if !ru.for_chosen.is_empty() || !ru.for_runner_up.is_empty() {
            let _ = writeln!(
                o,
                "Evidence that separates them (below their common ancestor):\n"
            );
            for e in &ru.for_chosen {
                let _ = writeln!(o, "- for the chosen grasp: {}", md(e));
            }
            for e in &ru.for_runner_up {
                let _ = writeln!(o, "- for the runner-up: {}", md(e));
            }
            o.push('\n');
        }
        if !ru.unfired.is_empty() {
            let _ = writeln!(
                o,
                "Rules that would have supported it but did not fire, with the first condition that failed:\n"
            );
            let rows: Vec<Vec<String>> = ru
                .unfired
                .iter()
                .map(|x| vec![md(&x.text), md_rich(x.detail.as_deref().unwrap_or(""))])
                .collect();
            table(&mut o, &["rule", "first failing condition"], &rows);
        }
    }

    let _ = writeln!(o, "## Excluded branches\n");
    if r.exclusions.is_empty() {
        let _ = writeln!(o, "No rule excluded a branch of the taxonomy.\n");
    }
    for x in &r.exclusions {
        let _ = writeln!(
            o,
            "### {} ({}): rule {} ({}, firing #{})\n",
            md(&x.title),
            md_code(&x.node),
            md_code(&x.firing.rule),
            md(&x.firing.location),
            x.firing.n
        );
        if !x.grasps.is_empty() {
            let _ = writeln!(
                o,
                "Grasps removed: {}.\n",
                x.grasps
                    .iter()
                    .map(|g| md(g))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        firing(&mut o, &x.firing);
    }

    let _ = writeln!(o, "## The ranking\n");
    let rows: Vec<Vec<String>> = r
        .ranking
        .iter()
        .map(|g| {
            vec![
                g.rank.to_string(),
                md(&g.title),
                belief(g.belief),
                md(&g.realisation),
                md(&g.status),
            ]
        })
        .collect();
    table(&mut o, &RANKING_COLUMNS, &rows);

    match &r.plan {
        None => {
            let _ = writeln!(
                o,
                "## The grip\n\nNo grip was planned for this inference (in the REPL, `plan` plans one).\n"
            );
        }
        Some(p) => plan_sections(&mut o, &mut figures, stem, r, p),
    }

    if !r.notes.is_empty() {
        let _ = writeln!(o, "## Notes\n");
        for n in &r.notes {
            let _ = writeln!(o, "- {}", md(n));
        }
        o.push('\n');
    }
    let text = format!("{}\n", o.trim_end());
    Markdown { text, figures }
}

fn plan_sections(
    o: &mut String,
    figures: &mut Vec<Figure>,
    stem: Option<&str>,
    r: &Report,
    p: &super::model::PlanPart,
) {
    let _ = writeln!(o, "## The grip\n");
    if let Some(reason) = &p.reason {
        let _ = writeln!(o, "No grip: {}.\n", md(reason));
    }
    if let Some(n) = &p.non_prehensile {
        let _ = writeln!(o, "A non-prehensile hold: {}.\n", md(n));
    }
    if !p.grip.is_empty() {
        let rows: Vec<Vec<String>> = p
            .grip
            .iter()
            .map(|kv| vec![md(&kv.key), md(&kv.value)])
            .collect();
        table(o, &["", ""], &rows);
    }
    if !p.contacts.is_empty() {
        let rows: Vec<Vec<String>> = p
            .contacts
            .iter()
            .map(|c| vec![md(&c.finger), md(&c.point), md(&c.normal), md(&c.area)])
            .collect();
        table(o, &CONTACT_COLUMNS, &rows);
    }
    if let Some(v) = &p.views {
        figure(
            o,
            figures,
            stem,
            "views",
            "The object in three views with the grip",
            svg::views::render(v, "pv", &format!("the {}", object_name(r))),
        );
        let _ = writeln!(
            o,
            "The views (top, front, side) are orthographic, in the world frame, at one scale. Friction cones open into the object from each contact with half-angle atan mu = {}.\n",
            deg(v.cone_half_angle)
        );
    }
    if let Some(fa) = &p.force_angle {
        let _ = writeln!(o, "## Force angles at the initial grab\n");
        figure(
            o,
            figures,
            stem,
            "force_angle",
            "Force angles alpha1 and alpha2 against the rotation beta",
            svg::force_angle::render(fa, "fa"),
        );
        let window = fa.window_text();
        let _ = writeln!(
            o,
            "The faces meet at psi = {}; mu = {}, so a finger sticks while its force angle is within phi = {} of its face normal. At the grip alpha1 = {} and alpha2 = {}; {window}. {}.\n",
            deg(fa.psi),
            num(fa.mu),
            deg(fa.phi),
            deg(fa.alpha[0]),
            deg(fa.alpha[1]),
            md(&capitalise(&fa.summary))
        );
        let n = fa.samples.len();
        let step = (n / 8).max(1);
        let rows: Vec<Vec<String>> = fa
            .samples
            .iter()
            .enumerate()
            .filter(|(i, _)| i % step == 0 || *i + 1 == n)
            .map(|(_, s)| {
                let st = |b: bool| if b { "sticks" } else { "slips" }.to_string();
                vec![
                    deg(s.beta),
                    deg(s.alpha1),
                    deg(s.alpha2),
                    st(s.stick1),
                    st(s.stick2),
                ]
            })
            .collect();
        table(
            o,
            &["beta", "alpha1", "alpha2", "finger 1", "finger 2"],
            &rows,
        );
    }
    if !p.margins.is_empty() {
        let _ = writeln!(o, "## Margins\n");
        let rows: Vec<Vec<String>> = p
            .margins
            .iter()
            .map(|m| {
                vec![
                    md(&m.name),
                    md(&m.value),
                    md(&m.requirement),
                    match m.ok {
                        Some(true) => "yes".into(),
                        Some(false) => "**no**".into(),
                        None => "".into(),
                    },
                    md(&m.detail),
                ]
            })
            .collect();
        table(o, &["margin", "value", "against", "met", "how"], &rows);
    }
    if let Some(s) = &p.score {
        let _ = writeln!(
            o,
            "## Ranking score\n\nThe grip scored {} (weighted terms, each mapped to 0..1, higher better).\n",
            num(s.total)
        );
        let rows: Vec<Vec<String>> = s
            .terms
            .iter()
            .map(|t| {
                vec![
                    md(&t.name),
                    md(&t.raw),
                    num(t.value),
                    num(t.weight),
                    num(t.contribution),
                ]
            })
            .collect();
        table(o, &SCORE_COLUMNS, &rows);
    }
    if !p.phases.is_empty() {
        let _ = writeln!(o, "## Grasp phases\n");
        for (i, ph) in p.phases.iter().enumerate() {
            let _ = writeln!(o, "{}. **{}**: {}.", i + 1, md(&ph.name), md(&ph.summary));
            for d in &ph.details {
                let _ = writeln!(o, "   - {}", md(d));
            }
        }
        o.push('\n');
    }
    let rj = &p.rejections;
    let _ = writeln!(o, "## Rejected candidates\n");
    if let Some(funnel) = rj.funnel_text() {
        let _ = writeln!(o, "Candidates: {}.\n", md(&funnel));
    }
    if rj.rows.is_empty() {
        let _ = writeln!(o, "No candidate was rejected.\n");
    } else {
        let _ = writeln!(o, "{} rejected, by reason:\n", rj.total);
        let rows: Vec<Vec<String>> = rj
            .rows
            .iter()
            .map(|x| {
                vec![
                    md_code(&x.reason),
                    x.count.to_string(),
                    md(&x.description),
                    md(&x.example),
                ]
            })
            .collect();
        table(o, &REJECTION_COLUMNS, &rows);
    }
    if let Some(t) = &rj.third_finger {
        let _ = writeln!(o, "{}\n", md(t));
    }
    if !p.alternatives.is_empty() {
        let _ = writeln!(o, "## Alternatives\n");
        let rows: Vec<Vec<String>> = p
            .alternatives
            .iter()
            .map(|a| {
                vec![
                    a.rank.to_string(),
                    num(a.score),
                    md(&a.grip_point),
                    md(&a.approach),
                    md(&a.closing),
                    md(&a.width),
                    md(&a.force),
                ]
            })
            .collect();
        table(o, &ALTERNATIVE_COLUMNS, &rows);
    }
}

pub(crate) fn object_name(r: &Report) -> String {
    r.title
        .strip_prefix("Grasp plan: ")
        .unwrap_or(&r.title)
        .to_string()
}

pub(crate) fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}
