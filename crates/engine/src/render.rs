//! Text renderings of inference results and explanations. The data lives in `inference`,
//! `trace` and `explain`; this module only prints it.

use std::fmt::{self, Write as _};

use units::format_number;

use super::explain::{Comparison, Side, Why, WhyNot, WhyNotReason};
use super::inference::{EvidenceItem, Inference, Realisation};
use super::slot_display::SlotDisplay;
use super::trace::{Effect, Failure, FailureDetail, Firing};
use super::value::NodeRef;

fn cf(v: f64) -> String {
    let s = format_number(v, 4);
    if v > 0.0 { format!("+{s}") } else { s }
}

fn num(v: f64) -> String {
    format_number(v, 4)
}

/// A belief in a table column: always three decimals, so the column aligns.
pub fn belief_cell(v: f64) -> String {
    // Rounds to zero: print it without a sign.
    if v.abs() < 0.0005 {
        "0.000".to_string()
    } else {
        format!("{v:.3}")
    }
}

/// A probability as a person reads it: three decimals, or `< 0.001` for a small nonzero one.
pub fn probability_text(p: f64) -> String {
    if p > 0.0 && p < 0.0005 {
        "< 0.001".to_string()
    } else {
        format!("{p:.3}")
    }
}

/// The counterparts of a node in the other taxonomies, `, `-separated.
pub fn mapped_text(mapped: &[super::inference::Counterpart]) -> String {
    mapped
        .iter()
        .map(|m| m.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn node_title(node: &NodeRef, label: Option<&str>, number: Option<u32>) -> String {
    let mut s = node.to_string();
    if let Some(l) = label {
        let _ = write!(s, " \"{l}\"");
    }
    if let Some(n) = number {
        let _ = write!(s, " (#{n})");
    }
    s
}

impl FailureDetail {
    /// The detail as a person reads it. A comparison or membership whose one side names a fact
    /// prints both its actual and its required value the way that fact's slot prints
    /// (`task.dexterity is 60%, needs > 70%`).
    pub fn text(&self, display: &SlotDisplay) -> String {
        let mut s = String::new();
        let _ = self.write(&mut s, display);
        s
    }

    fn write(&self, f: &mut impl fmt::Write, display: &SlotDisplay) -> fmt::Result {
        match self {
            FailureDetail::Unknown { what } => write!(f, "{what} is not known"),
            FailureDetail::Comparison {
                lhs,
                op,
                rhs,
                actual,
                required,
            } => {
                let shown = match display.of_fact(lhs) {
                    super::slot_display::Shown::Plain => display.of_fact(rhs),
                    s => s,
                };
                write!(f, "{lhs} is {}, needs {op} {rhs}", shown.text(actual))?;
                let r = shown.text(required);
                if *r != **rhs {
                    write!(f, " (= {r})")?;
                }
                Ok(())
            }
            FailureDetail::Membership {
                lhs,
                rhs,
                actual,
                allowed,
            } => {
                let shown = display.of_fact(lhs);
                write!(f, "{lhs} is {}, not in {rhs}", shown.text(actual))?;
                let a = shown.text(allowed);
                if *a != **rhs {
                    write!(f, " (= {a})")?;
                }
                Ok(())
            }
            FailureDetail::IsFalse { expr, actual } => write!(f, "{expr} is {actual}"),
            FailureDetail::Negation { expr } => write!(f, "{expr} holds"),
            FailureDetail::NoneHolds { parts } => {
                for (i, p) in parts.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; and ")?;
                    }
                    p.write(f, display)?;
                }
                Ok(())
            }
            FailureDetail::NoEntity {
                kind,
                filter,
                candidates,
            } => match filter {
                Some(w) => write!(f, "no {kind} has {w} ({candidates} checked)"),
                None => write!(f, "there is no {kind}"),
            },
            FailureDetail::EntityFound {
                kind,
                entity,
                filter,
            } => match filter {
                Some(w) => write!(f, "{kind} {entity} has {w}"),
                None => write!(f, "{kind} {entity} exists"),
            },
            FailureDetail::Error { message } => f.write_str(message),
        }
    }
}

/// Every value as [`super::Value`] prints it; [`FailureDetail::text`] prints the schema's
/// percent slots as percentages.
impl fmt::Display for FailureDetail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write(f, &SlotDisplay::default())
    }
}

impl Failure {
    /// The failure as a person reads it, with values shown as their slots print (see
    /// [`FailureDetail::text`]).
    pub fn text(&self, display: &SlotDisplay) -> String {
        format!(
            "condition {} `{}` ({}): {}",
            self.condition,
            self.text,
            self.location,
            self.detail.text(display)
        )
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text(&SlotDisplay::default()))
    }
}

/// What one action of a firing did, as one line (`derive x = 1 (was 0)`, `suggest n cf 0.5`).
pub fn effect_text(e: &Effect) -> String {
    match e {
        Effect::Derived {
            fact,
            value,
            previous,
            changed,
            shown,
        }
        | Effect::Set {
            param: fact,
            value,
            previous,
            changed,
            shown,
        } => {
            let verb = if matches!(e, Effect::Derived { .. }) {
                "derive"
            } else {
                "set"
            };
            let value = shown.text(value);
            match (previous, changed) {
                (_, false) => format!("{verb} {fact} = {value} (unchanged)"),
                (Some(p), true) => format!("{verb} {fact} = {value} (was {})", shown.text(p)),
                (None, true) => format!("{verb} {fact} = {value}"),
            }
        }
        Effect::Suggested { node, cf: v } => format!("suggest {node} cf {}", num(*v)),
        Effect::RuledOut { node } => format!("rule_out {node}"),
        Effect::Noted { text } => format!("note \"{text}\""),
        Effect::Skipped { action, reason } => format!("skipped `{action}`: {reason}"),
    }
}

/// A firing as an indented block.
pub fn firing_text(fr: &Firing, indent: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{indent}firing #{}: rule {} ({})",
        fr.n, fr.rule, fr.location
    );
    if let Some(r) = &fr.rationale {
        let _ = writeln!(s, "{indent}  \"{r}\"");
    }
    if !fr.matched.is_empty() {
        let _ = writeln!(s, "{indent}  matched:");
        for m in &fr.matched {
            match &m.provenance {
                Some(p) => {
                    let _ = writeln!(s, "{indent}    {} = {}  ({p})", m.fact(), m.text());
                }
                None => {
                    let _ = writeln!(s, "{indent}    {} unknown", m.fact());
                }
            }
        }
    }
    if !fr.bindings.is_empty() {
        let _ = writeln!(s, "{indent}  bound:");
        for (n, v) in &fr.bindings {
            let _ = writeln!(s, "{indent}    {n} = {v}");
        }
    }
    if !fr.calls.is_empty() {
        let _ = writeln!(s, "{indent}  called:");
        for c in &fr.calls {
            let args: Vec<String> = c.args.iter().map(|(k, v)| format!("{k}: {v}")).collect();
            let out = match (&c.result, &c.error) {
                (Some(v), _) => v.to_string(),
                (None, Some(e)) => format!("no value ({e})"),
                (None, None) => "no value".to_string(),
            };
            let _ = writeln!(s, "{indent}    {}({}) -> {out}", c.builtin, args.join(", "));
        }
    }
    if !fr.effects.is_empty() {
        let _ = writeln!(s, "{indent}  did:");
        for e in &fr.effects {
            let _ = writeln!(s, "{indent}    {}", effect_text(e));
        }
    }
    s
}

/// One item of a choice's evidence as one line: the certainty factor, the node, the rule and
/// its firing.
pub fn evidence_line(e: &EvidenceItem) -> String {
    format!(
        "{} on {} from rule {} (firing #{})",
        cf(e.cf),
        e.node,
        e.rule,
        e.firing
    )
}

impl fmt::Display for Why {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "why {}: belief {}",
            node_title(&self.node, self.label.as_deref(), self.number),
            num(self.belief.value)
        )?;
        if let Some(p) = self.probability {
            write!(f, ", probability {}", probability_text(p))?;
        }
        if let Some(r) = self.rank {
            write!(f, ", ranked {r} of {}", self.of)?;
        }
        if self.chosen {
            f.write_str(", chosen")?;
        }
        if let Some(r) = self.realisation {
            match (&self.hand, r) {
                (Some(h), Realisation::NotRealisable) => write!(f, "; hand {h} cannot form it")?,
                (Some(h), r) => write!(f, "; {r} by hand {h}")?,
                (None, r) => write!(f, "; {r}")?,
            }
        }
        writeln!(f)?;
        writeln!(
            f,
            "path: {}",
            self.path
                .iter()
                .map(|p| &**p)
                .collect::<Vec<_>>()
                .join(" > ")
        )?;
        if !self.mapped.is_empty() {
            writeln!(f, "same as: {}", mapped_text(&self.mapped))?;
        }
        if let Some(x) = &self.excluded_by {
            writeln!(
                f,
                "excluded: rule {} ruled out {} (firing #{}, {})",
                x.rule, x.node, x.firing, x.location
            )?;
        }
        if self.evidence.is_empty() {
            writeln!(f, "evidence: none")?;
        } else {
            writeln!(
                f,
                "evidence (MYCIN combination: for {}, against {}, belief {}):",
                num(self.belief.positive),
                num(self.belief.negative),
                num(self.belief.value)
            )?;
            for e in &self.evidence {
                writeln!(f, "  {}", evidence_line(e))?;
            }
        }
        if !self.firings.is_empty() {
            writeln!(f, "firings:")?;
            for fr in &self.firings {
                f.write_str(&firing_text(fr, "  "))?;
            }
        }
        if !self.supporting.is_empty() {
            writeln!(
                f,
                "supporting firings (derived facts the firings above matched):"
            )?;
            for fr in &self.supporting {
                f.write_str(&firing_text(fr, "  "))?;
            }
        }
        Ok(())
    }
}

impl fmt::Display for WhyNot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let title = node_title(&self.node, self.label.as_deref(), self.number);
        if self.is_chosen {
            return writeln!(
                f,
                "why not {title}: it was chosen (belief {})",
                num(self.belief.value)
            );
        }
        write!(f, "why not {title}: belief {}", num(self.belief.value))?;
        if let Some(r) = self.rank {
            write!(f, ", ranked {r}")?;
        }
        writeln!(f)?;
        if self.reasons.is_empty() {
            writeln!(f, "  no reason recorded")?;
        }
        for r in &self.reasons {
            match r {
                WhyNotReason::Excluded {
                    exclusion: x,
                    rationale,
                } => {
                    writeln!(
                        f,
                        "  - excluded: rule {} ruled out {} (firing #{}, {})",
                        x.rule, x.node, x.firing, x.location
                    )?;
                    if let Some(r) = rationale {
                        writeln!(f, "      \"{r}\"")?;
                    }
                }
                WhyNotReason::NotAGrasp => writeln!(
                    f,
                    "  - not a grasp type: the choice is among the grasps below it"
                )?,
                WhyNotReason::NotRealisable { hand } => writeln!(
                    f,
                    "  - hand {} can neither realise nor approximate it",
                    hand.as_deref().unwrap_or("(none)")
                )?,
                WhyNotReason::LowerBelief {
                    belief,
                    chosen,
                    chosen_belief,
                } => writeln!(
                    f,
                    "  - lower belief: {} against {} for {chosen} (chosen)",
                    num(*belief),
                    num(*chosen_belief)
                )?,
                WhyNotReason::LostTie { chosen, reason } => {
                    writeln!(f, "  - lost the tie with {chosen}: {reason}")?
                }
                WhyNotReason::NoChoice { reason } => {
                    writeln!(f, "  - nothing was chosen: {reason}")?
                }
                WhyNotReason::EvidenceAgainst {
                    evidence,
                    rationale,
                } => {
                    writeln!(f, "  - evidence against: {}", evidence_line(evidence))?;
                    if let Some(r) = rationale {
                        writeln!(f, "      \"{r}\"")?;
                    }
                }
                WhyNotReason::RuleDidNotFire {
                    rule,
                    rationale: _,
                    location,
                    supports,
                    cf: c,
                    failure,
                } => {
                    let cf_text = c.map(|v| format!(" cf {}", num(v))).unwrap_or_default();
                    writeln!(
                        f,
                        "  - rule {rule} ({location}) would suggest {supports}{cf_text} but did not fire:"
                    )?;
                    match failure {
                        Some(fl) => writeln!(f, "      {}", fl.text(&self.display))?,
                        None => writeln!(f, "      its conditions held, but it did not fire")?,
                    }
                }
            }
        }
        Ok(())
    }
}

fn side_line(s: &Side) -> String {
    let mut out = format!(
        "{}: belief {}",
        node_title(&s.node, s.label.as_deref(), s.number),
        num(s.belief.value)
    );
    if let Some(r) = s.rank {
        let _ = write!(out, ", ranked {r}");
    }
    if let Some(r) = s.realisation {
        let _ = write!(out, ", {r}");
    }
    if let Some(x) = &s.excluded_by {
        let _ = write!(out, ", excluded by rule {} (rule_out {})", x.rule, x.node);
    }
    out
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "compare {} with {}", self.a.node, self.b.node)?;
        writeln!(f, "  {}", side_line(&self.a))?;
        writeln!(f, "  {}", side_line(&self.b))?;
        match &self.common_ancestor {
            Some(c) => writeln!(f, "  common ancestor: {c}")?,
            None => writeln!(f, "  no common ancestor")?,
        }
        let list =
            |f: &mut fmt::Formatter<'_>, title: String, items: &[EvidenceItem]| -> fmt::Result {
                if items.is_empty() {
                    writeln!(f, "  {title}: none")
                } else {
                    writeln!(f, "  {title}:")?;
                    for e in items {
                        writeln!(f, "    {}", evidence_line(e))?;
                    }
                    Ok(())
                }
            };
        list(f, "evidence for both".into(), &self.shared)?;
        list(
            f,
            format!("evidence only for {}", self.a.node),
            &self.a.evidence,
        )?;
        list(
            f,
            format!("evidence only for {}", self.b.node),
            &self.b.evidence,
        )?;
        writeln!(f, "  verdict: {}", self.verdict)
    }
}

/// How much of an inference [`inference_text`] prints.
#[derive(Clone, Debug)]
pub struct TextOptions {
    /// Grasps of the ranking to list (all eligible ones at most; 0 for all).
    pub top: usize,
    /// Append the explanation of the choice.
    pub explain: bool,
}

impl Default for TextOptions {
    fn default() -> TextOptions {
        TextOptions {
            top: 5,
            explain: true,
        }
    }
}

fn status_text(g: &super::inference::RankedGrasp) -> String {
    let mut status = g.realisation.to_string();
    if g.excluded {
        status.push_str(", excluded");
    }
    status
}

/// The `choose` report: the choice, the ranking, planner parameters, notes, the explanation.
pub fn inference_text(inf: &Inference, opts: &TextOptions) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "object: {}   hand: {}   taxonomy: {}",
        inf.object.as_deref().unwrap_or("(none)"),
        inf.hand.as_deref().unwrap_or("(none)"),
        inf.taxonomy
    );
    match &inf.chosen {
        Some(c) => {
            let _ = write!(s, "chosen: {} \"{}\"", c.node, c.label);
            if let Some(n) = c.number {
                let _ = write!(s, " (#{n})");
            }
            let _ = writeln!(
                s,
                ", belief {}, probability {}, {}",
                num(c.belief),
                probability_text(c.probability),
                c.realisation
            );
            if c.realisation == Realisation::Approximated {
                let _ = writeln!(
                    s,
                    "  note: hand {} approximates this grasp; it does not realise it",
                    inf.hand.as_deref().unwrap_or("(none)")
                );
            }
            let _ = writeln!(
                s,
                "  path: {}",
                c.path.iter().map(|p| &**p).collect::<Vec<_>>().join(" > ")
            );
            if !c.mapped.is_empty() {
                let _ = writeln!(s, "  same as: {}", mapped_text(&c.mapped));
            } else if inf.ranked.iter().any(|g| !g.mapped.is_empty()) {
                let _ = writeln!(s, "  same as: none (the other taxonomies lack this grasp)");
            }
        }
        None => {
            let _ = writeln!(
                s,
                "chosen: none ({})",
                inf.no_choice.as_deref().unwrap_or("no reason recorded")
            );
        }
    }
    let shown: Vec<_> = inf
        .ranked
        .iter()
        .filter(|g| g.eligible || opts.top == 0)
        .take(if opts.top == 0 { usize::MAX } else { opts.top })
        .collect();
    if !shown.is_empty() {
        let width = shown.iter().map(|g| g.node.node.len()).max().unwrap_or(0);
        // The same-as column only when some grasp has a counterpart in another taxonomy.
        let any_mapped = inf.ranked.iter().any(|g| !g.mapped.is_empty());
        let status_width = shown
            .iter()
            .map(|g| status_text(g).len())
            .max()
            .unwrap_or(0);
        let _ = writeln!(s, "ranking:");
        let header = format!(
            "  {:>2}  {:<4} {:<width$}  {:>7}  {:>11}  {:<status_width$}{}",
            "",
            "",
            "grasp",
            "belief",
            "probability",
            "status",
            if any_mapped { "  same as" } else { "" },
        );
        let _ = writeln!(s, "{}", header.trim_end());
        for g in shown {
            let number = g.number.map(|n| format!("#{n}")).unwrap_or_default();
            let status = status_text(g);
            let mut line = format!(
                "  {:>2}. {:<4} {:<width$}  {:>7}  {:>11}  {status:<status_width$}",
                g.rank,
                number,
                g.node.node,
                belief_cell(g.belief),
                probability_text(g.probability),
            );
            if any_mapped {
                let same = if g.mapped.is_empty() {
                    "-".to_string()
                } else {
                    g.mapped
                        .iter()
                        .map(|m| m.node.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                line.push_str("  ");
                line.push_str(&same);
            }
            let _ = writeln!(s, "{}", line.trim_end());
        }
    }
    if !inf.planner.is_empty() {
        let _ = writeln!(s, "planner:");
        for p in &inf.planner {
            let prov = p
                .provenance
                .as_ref()
                .map(|p| format!("  ({p})"))
                .unwrap_or_default();
            let _ = writeln!(s, "  {} = {}{prov}", p.fact(), p.text());
        }
    }
    if !inf.notes.is_empty() {
        let _ = writeln!(s, "notes:");
        for n in &inf.notes {
            match &n.rule {
                Some(r) => {
                    let _ = writeln!(s, "  - {} (rule {r})", n.text);
                }
                None => {
                    let _ = writeln!(s, "  - {}", n.text);
                }
            }
        }
    }
    if !inf.warnings.is_empty() {
        let _ = writeln!(s, "warnings:");
        for w in &inf.warnings {
            let _ = writeln!(s, "  - {w}");
        }
    }
    if opts.explain
        && let Some(why) = inf.explanation()
    {
        let _ = writeln!(s);
        let _ = write!(s, "{why}");
    }
    s
}
