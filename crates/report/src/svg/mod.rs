//! The report's diagrams as SVG text, written by hand: the taxonomy tree, the object views and
//! the force-angle diagram. Each is a complete `<svg>` element (a file of its own beside a
//! Markdown report, or inline in the HTML one), styled with presentation attributes only, its
//! ids prefixed so that several can share one page, coordinates rounded to 0.1 px.

pub mod force_angle;
pub mod taxonomy;
pub mod views;

use std::fmt::Write as _;

use super::format::{px, xml};

/// The SVG namespace.
pub const NS: &str = "http://www.w3.org/2000/svg";

/// Font stack of every diagram.
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// An SVG document being written.
pub(crate) struct Svg {
    out: String,
}

impl Svg {
    /// A diagram `width` x `height` px with an accessible title and description.
    pub fn new(width: f64, height: f64, id: &str, title: &str, desc: &str) -> Svg {
        let mut out = String::new();
        let _ = write!(
            out,
            "<svg xmlns=\"{NS}\" id=\"{id}\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" role=\"img\" aria-labelledby=\"{id}-title {id}-desc\" font-family=\"{FONT}\" font-size=\"11\">\n<title id=\"{id}-title\">{t}</title>\n<desc id=\"{id}-desc\">{d}</desc>\n",
            w = px(width),
            h = px(height),
            t = xml(title),
            d = xml(desc)
        );
        Svg { out }
    }

    /// Raw markup (already escaped).
    pub fn raw(&mut self, s: &str) {
        self.out.push_str(s);
    }

    /// A text element; `attrs` are written as given.
    pub fn text(&mut self, x: f64, y: f64, attrs: &str, s: &str) {
        let _ = writeln!(
            self.out,
            "<text x=\"{}\" y=\"{}\"{}{attrs}>{}</text>",
            px(x),
            px(y),
            if attrs.is_empty() { "" } else { " " },
            xml(s)
        );
    }

    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, attrs: &str) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {attrs}/>",
            px(x1),
            px(y1),
            px(x2),
            px(y2)
        );
    }

    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, attrs: &str) {
        let _ = writeln!(
            self.out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {attrs}/>",
            px(x),
            px(y),
            px(w.max(0.0)),
            px(h.max(0.0))
        );
    }

    pub fn circle(&mut self, x: f64, y: f64, r: f64, attrs: &str) {
        let _ = writeln!(
            self.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {attrs}/>",
            px(x),
            px(y),
            px(r)
        );
    }

    /// A closed polygon.
    pub fn polygon(&mut self, points: &[(f64, f64)], attrs: &str) {
        if points.len() < 2 {
            return;
        }
        let _ = writeln!(
            self.out,
            "<polygon points=\"{}\" {attrs}/>",
            points_attr(points)
        );
    }

    /// An open polyline.
    pub fn polyline(&mut self, points: &[(f64, f64)], attrs: &str) {
        if points.len() < 2 {
            return;
        }
        let _ = writeln!(
            self.out,
            "<polyline points=\"{}\" fill=\"none\" {attrs}/>",
            points_attr(points)
        );
    }

    /// An arrow from `a` to `b` with a filled head of `head` px.
    pub fn arrow(&mut self, a: (f64, f64), b: (f64, f64), head: f64, colour: &str, width: f64) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        if !(len.is_finite() && len > 1e-6) {
            return;
        }
        let (ux, uy) = (dx / len, dy / len);
        let head = head.min(0.6 * len);
        let base = (b.0 - ux * head, b.1 - uy * head);
        let half = 0.45 * head;
        self.line(
            a.0,
            a.1,
            base.0,
            base.1,
            &format!("stroke=\"{colour}\" stroke-width=\"{}\"", px(width)),
        );
        self.polygon(
            &[
                b,
                (base.0 - uy * half, base.1 + ux * half),
                (base.0 + uy * half, base.1 - ux * half),
            ],
            &format!("fill=\"{colour}\""),
        );
    }

    /// Opens a group with a tooltip.
    pub fn group(&mut self, attrs: &str, tooltip: &str) {
        let _ = write!(
            self.out,
            "<g{}{attrs}>",
            if attrs.is_empty() { "" } else { " " }
        );
        if !tooltip.is_empty() {
            let _ = write!(self.out, "<title>{}</title>", xml(tooltip));
        }
        self.out.push('\n');
    }

    pub fn end_group(&mut self) {
        self.out.push_str("</g>\n");
    }

    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

fn points_attr(points: &[(f64, f64)]) -> String {
    points
        .iter()
        .map(|(x, y)| format!("{},{}", px(*x), px(*y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Approximate width of `s` in px at font size `size` (sans-serif): enough to size boxes and
/// keep labels apart, not exact.
pub(crate) fn text_width(s: &str, size: f64) -> f64 {
    s.chars()
        .map(|c| match c {
            'i' | 'l' | 'j' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' => 0.3,
            'f' | 't' | 'r' | ' ' | '-' | '(' | ')' => 0.4,
            'm' | 'w' | 'M' | 'W' => 0.85,
            c if c.is_uppercase() => 0.68,
            c if c.is_ascii_digit() => 0.58,
            _ => 0.56,
        })
        .sum::<f64>()
        * size
}

/// Words of `s` broken into lines of at most `width` px at font size `size`.
pub(crate) fn wrap(s: &str, width: f64, size: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for w in s.split_whitespace() {
        let cand = if cur.is_empty() {
            w.to_string()
        } else {
            format!("{cur} {w}")
        };
        if text_width(&cand, size) <= width || cur.is_empty() {
            cur = cand;
        } else {
            lines.push(std::mem::take(&mut cur));
            cur = w.to_string();
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// A round number near `target` (1, 2 or 5 times a power of ten).
pub(crate) fn nice(target: f64) -> f64 {
    if !(target.is_finite() && target > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(target.log10().floor());
    let m = target / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_and_round_numbers() {
        assert_eq!(
            wrap("Thumb-Index Finger", 60.0, 11.0),
            ["Thumb-Index", "Finger"]
        );
        assert_eq!(wrap("Tripod", 60.0, 11.0), ["Tripod"]);
        assert_eq!(nice(0.018), 0.02);
        assert_eq!(nice(7.0), 5.0);
        assert_eq!(nice(8.0), 10.0);
    }

    #[test]
    fn a_document_is_escaped_and_closed() {
        let mut s = Svg::new(10.0, 10.0, "t", "a < b", "c & d");
        s.text(1.0, 2.0, "", "x \"y\"");
        let out = s.finish();
        assert!(out.contains("<title id=\"t-title\">a &lt; b</title>"));
        assert!(out.contains("x &quot;y&quot;"));
        assert!(out.ends_with("</svg>\n"));
    }
}
