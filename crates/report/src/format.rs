//! Numbers and text as the reports print them: fixed significant digits, float dust removed,
//! units attached; XML and Markdown escaping.

use units::format_number;

/// Below this (relative to 1 in the printed unit) a coordinate is float dust and prints as 0.
const DUST: f64 = 1e-9;

fn clean(v: f64) -> f64 {
    if v.abs() < DUST { 0.0 } else { v }
}

/// A plain number to 4 significant digits.
pub fn num(v: f64) -> String {
    format_number(clean(v), 4)
}

/// A belief in a table or a column: three decimals, so the column aligns (`0.994`, `0.984`).
pub fn belief(v: f64) -> String {
    engine::render::belief_cell(clean(v))
}

/// A certainty factor with its sign: `+0.5`, `-0.4`.
pub fn cf(v: f64) -> String {
    let s = format_number(clean(v), 3);
    if v > 0.0 { format!("+{s}") } else { s }
}

/// Below this a length in metres is float dust (a nanometre).
const LENGTH_DUST: f64 = 1e-9;

fn clean_length(v: f64) -> f64 {
    if v.abs() < LENGTH_DUST { 0.0 } else { v }
}

/// A length given in metres, in millimetres.
pub fn mm(v: f64) -> String {
    format!("{} mm", num(clean_length(v) * 1e3))
}

/// An area given in square metres, in square millimetres.
pub fn mm2(v: f64) -> String {
    format!("{} mm^2", num(v * 1e6))
}

/// A force.
pub fn newton(v: f64) -> String {
    format!("{} N", num(v))
}

/// An angle given in radians, in degrees.
pub fn deg(v: f64) -> String {
    format!("{} deg", num(v.to_degrees()))
}

/// A point given in metres, in millimetres.
pub fn point_mm(p: &[f64; 3]) -> String {
    format!(
        "({}, {}, {}) mm",
        num(clean_length(p[0]) * 1e3),
        num(clean_length(p[1]) * 1e3),
        num(clean_length(p[2]) * 1e3)
    )
}

/// A unit vector.
pub fn dir(v: &[f64; 3]) -> String {
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

/// A fraction as a percentage: `2.3%`.
pub fn percent(v: f64) -> String {
    format!("{}%", format_number(clean(v * 100.0), 2))
}

/// Where a motion along `v` comes from, in words, when it is close to an axis: moving along -z
/// is `from above`.
pub fn approach_words(v: &[f64; 3]) -> Option<&'static str> {
    let words = [
        ("from the -x side", "from the +x side"),
        ("from the -y side", "from the +y side"),
        ("from below", "from above"),
    ];
    let k = (0..3).max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))?;
    let c = *v.get(k)?;
    let (pos, neg) = *words.get(k)?;
    (c.abs() >= 0.95).then_some(if c > 0.0 { pos } else { neg })
}

/// Text escaped for XML content and attribute values.
pub fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // Characters XML 1.0 forbids; a rule's text cannot hold them legitimately.
            c if (c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r') => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// Text escaped for a Markdown paragraph or table cell: characters that would start markup
/// are backslash-escaped and line breaks become spaces. An underscore inside a word
/// (`v_a`, `large_part`) cannot start emphasis in CommonMark and stays as it is, so that the
/// text reads well unrendered.
pub fn md(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (i, &c) in chars.iter().enumerate() {
        let word = |k: Option<usize>| {
            k.and_then(|k| chars.get(k))
                .is_some_and(|c| c.is_alphanumeric())
        };
        match c {
            '\\' | '`' | '*' | '|' => {
                out.push('\\');
                out.push(c);
            }
            // Raw HTML needs a letter, `/`, `!` or `?` after `<`; a link needs `](` or `][`.
            '<' if chars
                .get(i + 1)
                .is_some_and(|n| n.is_alphabetic() || matches!(n, '/' | '!' | '?')) =>
            {
                out.push_str("\\<");
            }
            ']' if matches!(chars.get(i + 1), Some('(' | '[')) => out.push_str("\\]"),
            '>' if i == 0 => out.push_str("\\>"),
            '_' if !(word(i.checked_sub(1)) && word(Some(i + 1))) => out.push_str("\\_"),
            '#' if i == 0 => out.push_str("\\#"),
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Text for inline code in Markdown: backticks cannot be escaped there, so a span containing
/// them is fenced with more backticks than it holds in a row.
pub fn md_code(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    let mut longest = 0;
    let mut run = 0;
    for c in s.chars() {
        if c == '`' {
            run += 1;
            longest = longest.max(run);
        } else {
            run = 0;
        }
    }
    let fence = "`".repeat(longest + 1);
    if longest > 0 || s.starts_with(' ') || s.ends_with(' ') {
        format!("{fence} {s} {fence}")
    } else {
        format!("{fence}{s}{fence}")
    }
}

/// Text whose `backtick spans` are code: the spans as Markdown code, the rest escaped. With an
/// odd number of backticks the whole text is escaped as it is.
pub fn md_rich(s: &str) -> String {
    rich(s, md, md_code)
}

/// Text whose `backtick spans` are code, as XHTML.
pub fn xml_rich(s: &str) -> String {
    rich(s, xml, |c| format!("<code>{}</code>", xml(c)))
}

fn rich(s: &str, text: impl Fn(&str) -> String, code: impl Fn(&str) -> String) -> String {
    let parts: Vec<&str> = s.split('`').collect();
    if parts.len().is_multiple_of(2) {
        return text(s);
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| if i % 2 == 1 { code(p) } else { text(p) })
        .collect()
}

/// A coordinate for SVG: one decimal, no negative zero.
pub fn px(v: f64) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let r = (v * 10.0).round() / 10.0;
    let s = format!("{r:.1}");
    let s = s.strip_suffix(".0").map(str::to_string).unwrap_or(s);
    if s == "-0" { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dust_is_zero_and_units_attach() {
        assert_eq!(point_mm(&[-1.301e-17, 0.0755, 0.06]), "(0, 75.5, 60) mm");
        assert_eq!(point_mm(&[-5.759e-11, 0.0, 0.0]), "(0, 0, 0) mm");
        assert_eq!(mm(0.0813), "81.3 mm");
        assert_eq!(deg(std::f64::consts::FRAC_PI_4), "45 deg");
        assert_eq!(belief(0.9839), "0.984");
        assert_eq!(belief(0.8), "0.800");
        assert_eq!(belief(-0.1429), "-0.143");
        assert_eq!(belief(-0.0001), "0.000");
        assert_eq!(cf(0.5), "+0.5");
        assert_eq!(cf(-0.4), "-0.4");
        assert_eq!(percent(0.0176), "1.8%");
    }

    #[test]
    fn approach_in_words() {
        assert_eq!(approach_words(&[0.0, 0.0, -1.0]), Some("from above"));
        assert_eq!(approach_words(&[0.0, 1.0, 0.0]), Some("from the -y side"));
        assert_eq!(approach_words(&[0.7, 0.7, 0.0]), None);
    }

    #[test]
    fn escaping() {
        assert_eq!(
            xml("a<b & \"c\"\u{1}"),
            "a&lt;b &amp; &quot;c&quot;\u{fffd}"
        );
        assert_eq!(
            md("a|b *c* [d] [e](f) <b> x <= y"),
            "a\\|b \\*c\\* [d] [e\\](f) \\<b> x <= y"
        );
        assert_eq!(md("v_a _x_ #1"), "v_a \\_x\\_ #1");
        assert_eq!(md("#1"), "\\#1");
        assert_eq!(md_code("x == y"), "`x == y`");
        assert_eq!(md_code("a `b` c"), "`` a `b` c ``");
        assert_eq!(
            md_rich("condition 1 `a == b`: a is c"),
            "condition 1 `a == b`: a is c"
        );
        assert_eq!(md_rich("odd ` tick"), "odd \\` tick");
        assert_eq!(xml_rich("x `a<b` y"), "x <code>a&lt;b</code> y");
        assert_eq!(px(-0.04), "0");
        assert_eq!(px(12.0), "12");
        assert_eq!(px(12.25), "12.3");
    }
}
