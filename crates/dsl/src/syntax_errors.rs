//! Turns pest's "expected one of these rules" into words a person reads: "expected a condition,
//! `then` or `end`, found `whne`", with a "did you mean `when`?" when a keyword was misspelt.

use pest::error::{ErrorVariant, InputLocation};

use super::ast::Span;
use super::diagnostic::{Diagnostic, Label, Severity, code};
use super::grammar::Rule;
use super::source::FileId;
use super::suggest::did_you_mean;

/// The words for one grammar rule, or `None` for rules never worth naming.
fn describe(r: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match r {
        EOI => "a new item (`rule`, `taxonomy`, `object`, `case`, ...)",
        taxonomy | rule | slots | friction | case | entity => {
            "an item (`rule`, `taxonomy`, `object`, `task`, `hand`, `scene`, `material`, `slots`, `friction` or `case`)"
        }
        name | word | exists_head | exists_binding | prop_label | func_name | path_head => "a name",
        key_word | prop_key | property => "a property (`key: value`)",
        string | string_inner => "a string",
        integer | signed_int => "a whole number",
        node_number => "a taxonomy number (`#3`)",
        number | quantity => "a number",
        unit | unit_term | unit_word | percent | unit_exp | unit_op => "a unit",
        boolean => "`true` or `false`",
        expr | postfix | paren | list | call | path | node_num_ref => "an expression",
        infix_op => "an operator",
        prefix_op => "`not` or `-`",
        arg | arg_name => "an argument",
        node_ref => "a taxonomy node (`cutkosky.name` or `cutkosky#3`)",
        top_node | node | node_kw => "a node (`node` or `grasp`)",
        node_body | entity_body | lbrace => "`{`",
        rbrace => "`}`",
        lparen => "`(`",
        rparen => "`)`",
        lbrack => "`[`",
        rbrack => "`]`",
        comma => "`,`",
        colon => "`:`",
        assign => "`=`",
        under | kw_under => "`under`",
        salience | kw_salience => "`salience`",
        condition | exists_cond | bind => "a condition",
        action | derive | suggest | rule_out | set | note => "an action",
        slot => "a slot (`name: type`)",
        friction_pair => "a material pair (`a, b: mu`)",
        entity_kw => "an entity (`object`, `task`, `hand`, `scene` or `material`)",
        expect | kw_expect => "`expect`",
        expect_grasp | expect_top | expect_fired | expect_excluded | expect_belief
        | expect_mentions | expect_why_not | expect_fact | expect_status => {
            "what to expect (`grasp`, `top`, `fired`, `not fired`, `excluded`, `belief`, `explanation`, `why_not`, `fact` or `status`)"
        }
        kw_taxonomy => "`taxonomy`",
        kw_node => "`node`",
        kw_grasp => "`grasp`",
        kw_rule => "`rule`",
        kw_when => "`when`",
        kw_then => "`then`",
        kw_end => "`end`",
        kw_exists => "`exists`",
        kw_where => "`where`",
        kw_not => "`not`",
        kw_derive => "`derive`",
        kw_suggest => "`suggest`",
        kw_cf => "`cf`",
        kw_rule_out => "`rule_out`",
        kw_set => "`set`",
        kw_note => "`note`",
        kw_object => "`object`",
        kw_task => "`task`",
        kw_hand => "`hand`",
        kw_scene => "`scene`",
        kw_material => "`material`",
        kw_slots => "`slots`",
        kw_friction => "`friction`",
        kw_case => "`case`",
        kw_in => "`in`",
        kw_top => "`top`",
        kw_contains => "`contains`",
        kw_fired => "`fired`",
        kw_belief => "`belief`",
        kw_excluded => "`excluded`",
        kw_explanation => "`explanation`",
        kw_mentions => "`mentions`",
        kw_why_not => "`why_not`",
        kw_fact => "`fact`",
        kw_status => "`status`",
        _ => return None,
    })
}

/// "a, b or c"
fn join_or(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// What the text holds at `pos`, for "found ...".
pub fn found_at(text: &str, pos: usize) -> (String, Span) {
    let rest = text.get(pos..).unwrap_or("");
    let Some(c) = rest.chars().next() else {
        return ("the end of the file".to_string(), Span::new(pos, pos));
    };
    if c.is_ascii_alphabetic() || c == '_' {
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let w = &rest[..len];
        return (format!("`{w}`"), Span::new(pos, pos + len));
    }
    if c.is_ascii_digit() {
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
            .unwrap_or(rest.len());
        return ("a number".to_string(), Span::new(pos, pos + len));
    }
    if c == '"' {
        return ("a string".to_string(), Span::new(pos, pos + 1));
    }
    let shown = match c {
        '\n' | '\r' => "the end of the line".to_string(),
        c if c.is_control() => format!("the character U+{:04X}", c as u32),
        c => format!("`{c}`"),
    };
    (shown, Span::new(pos, pos + c.len_utf8()))
}

/// The keywords among the expected rules, for "did you mean".
fn expected_keywords(rules: &[Rule]) -> Vec<&'static str> {
    rules
        .iter()
        .filter_map(|r| describe(*r))
        .filter(|d| d.starts_with('`') && d.ends_with('`') && !d.contains(' '))
        .map(|d| d.trim_matches('`'))
        .collect()
}

/// Builds the diagnostic for a pest error in the chunk that starts at `offset` of `text` and
/// ends at `chunk_end`.
pub fn syntax_error(
    err: &pest::error::Error<Rule>,
    text: &str,
    offset: usize,
    chunk_end: usize,
    file: FileId,
) -> (Diagnostic, usize) {
    let rel = match err.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let pos = (offset + rel).min(text.len());
    let (positives, negatives): (Vec<Rule>, Vec<Rule>) = match &err.variant {
        ErrorVariant::ParsingError {
            positives,
            negatives,
        } => (positives.clone(), negatives.clone()),
        ErrorVariant::CustomError { .. } => (Vec::new(), Vec::new()),
    };
    let mut words: Vec<&str> = Vec::new();
    for r in &positives {
        if let Some(d) = describe(*r)
            && !words.contains(&d)
        {
            words.push(d);
        }
    }
    // An expression may start with `not` or `-`: no need to say so.
    if words.contains(&"an expression") {
        words.retain(|w| {
            !matches!(
                *w,
                "`not`" | "`-`" | "`not` or `-`" | "`true` or `false`" | "a number"
            )
        });
    }
    // Keywords first, operators last: "expected `end`, an action or an operator".
    words.sort_by_key(|w| (w.starts_with("an operator"), !w.starts_with('`')));
    let at_chunk_end = pos >= chunk_end && chunk_end < text.len();
    let (found, found_span) = found_at(text, pos);
    let found = if at_chunk_end {
        format!("the next item ({found})")
    } else {
        found
    };
    let message = if let ErrorVariant::CustomError { message } = &err.variant {
        format!("the parser gave up: {message}")
    } else if words.is_empty() {
        let neg: Vec<&str> = negatives.iter().filter_map(|r| describe(*r)).collect();
        if neg.is_empty() {
            format!("unexpected {found}")
        } else {
            format!("unexpected {}", join_or(&neg))
        }
    } else {
        format!("expected {}, found {found}", join_or(&words))
    };
    // At the end of an item, point just after its last token rather than at the next item.
    let span = if at_chunk_end {
        let before = text.get(offset..pos).unwrap_or("");
        let end = offset + before.trim_end().len();
        Span::new(end, end)
    } else {
        found_span
    };
    let label = if at_chunk_end {
        "the item ends here"
    } else {
        "unexpected here"
    };
    let mut d = Diagnostic::new(Severity::Error, code::SYNTAX, message)
        .with_label(Label::primary(file, span, label));
    if let Some(word) = found
        .strip_prefix('`')
        .and_then(|w| w.strip_suffix('`'))
        .filter(|w| w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
    {
        let kws = expected_keywords(&positives);
        d = d.with_opt_note(did_you_mean(word, kws.iter().copied()));
        if words.contains(&"a name") && super::lexer::is_keyword(word) {
            d = d.with_note(format!(
                "`{word}` is a keyword and cannot be used as a name"
            ));
        }
    }
    (d, pos)
}
