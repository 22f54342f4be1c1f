//! The object in three orthographic views at one scale: its silhouette (holes kept), the
//! support plane hatched, obstacles, the gripper's fingers and palm as outlines, the contacts
//! as dots with their friction cones (wedges of half-angle atan mu opening into the object), the
//! grip point g, the centre of mass, and v_a and v_o as arrows (end-on: a dot for a direction
//! towards the viewer, a cross for one away).

use super::super::format::{deg, px};
use super::super::model::{Arrow, P2, View, Views};
use super::{Svg, nice, text_width};

const PANEL: f64 = 360.0;
const GAP: f64 = 18.0;
const MARGIN: f64 = 10.0;
const CAPTION: f64 = 22.0;
const LEGEND: f64 = 58.0;

const OBJECT_FILL: &str = "#cfd9e6";
const OBJECT_LINE: &str = "#2f4660";
const HAND: &str = "#c2571a";
const CONE: &str = "#2e8b57";
const CONTACT: &str = "#c0392b";
const APPROACH: &str = "#1f5fbf";
const CLOSING: &str = "#7b3fa0";
const INK: &str = "#333333";

/// Maps a view's window onto its panel.
struct Frame {
    x0: f64,
    y0: f64,
    window: [f64; 4],
    scale: f64,
}

impl Frame {
    fn new(x0: f64, y0: f64, window: [f64; 4]) -> Frame {
        let side = (window[2] - window[0]).max(window[3] - window[1]).max(1e-9);
        Frame {
            x0,
            y0,
            window,
            scale: PANEL / side,
        }
    }

    fn at(&self, p: &P2) -> (f64, f64) {
        (
            self.x0 + (p[0] - self.window[0]) * self.scale,
            self.y0 + PANEL - (p[1] - self.window[1]) * self.scale,
        )
    }

    fn all(&self, ps: &[P2]) -> Vec<(f64, f64)> {
        ps.iter().map(|p| self.at(p)).collect()
    }
}

fn defs(svg: &mut Svg, id: &str) {
    svg.raw(&format!(
        "<defs>\n<pattern id=\"{id}-hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\"><rect width=\"8\" height=\"8\" fill=\"#f3efe6\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#b8ab8f\" stroke-width=\"2\"/></pattern>\n<pattern id=\"{id}-wall\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(-45)\"><rect width=\"6\" height=\"6\" fill=\"#e2e2e2\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#9a9a9a\" stroke-width=\"1.5\"/></pattern>\n</defs>\n"
    ));
}

fn end_on(svg: &mut Svg, at: (f64, f64), towards: bool, colour: &str) {
    svg.circle(
        at.0,
        at.1,
        7.0,
        &format!("fill=\"#ffffff\" stroke=\"{colour}\" stroke-width=\"2\""),
    );
    if towards {
        svg.circle(at.0, at.1, 2.5, &format!("fill=\"{colour}\""));
    } else {
        let d = 4.2;
        let a = format!("stroke=\"{colour}\" stroke-width=\"2\"");
        svg.line(at.0 - d, at.1 - d, at.0 + d, at.1 + d, &a);
        svg.line(at.0 - d, at.1 + d, at.0 + d, at.1 - d, &a);
    }
}

fn arrow(svg: &mut Svg, f: &Frame, a: &Arrow, colour: &str, label: &str, at_tail: bool) {
    match a {
        Arrow::InPlane { from, to } => {
            let (p, q) = (f.at(from), f.at(to));
            svg.arrow(p, q, 10.0, colour, 2.2);
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let len = dx.hypot(dy).max(1e-9);
            // The label sits off the line: beyond the tail, or beside the middle.
            let (lx, ly) = if at_tail {
                (p.0 - dx / len * 10.0, p.1 - dy / len * 10.0)
            } else {
                (
                    0.5 * (p.0 + q.0) - dy / len * 11.0,
                    0.5 * (p.1 + q.1) + dx / len * 11.0,
                )
            };
            svg.text(
                lx,
                ly + 4.0,
                &format!("text-anchor=\"middle\" font-weight=\"bold\" fill=\"{colour}\""),
                label,
            );
        }
        Arrow::EndOn { at, towards_viewer } => {
            let p = f.at(at);
            end_on(svg, p, *towards_viewer, colour);
            svg.text(
                p.0 + 10.0,
                p.1 - 8.0,
                &format!("font-weight=\"bold\" fill=\"{colour}\""),
                label,
            );
        }
    }
}

fn panel(svg: &mut Svg, v: &View, x0: f64, y0: f64, id: &str, idx: usize) {
    let f = Frame::new(x0, y0, v.window);
    let clip = format!("{id}-clip{idx}");
    svg.text(
        x0,
        y0 - 7.0,
        &format!("font-size=\"12\" font-weight=\"bold\" fill=\"{INK}\""),
        &v.title,
    );
    svg.raw(&format!(
        "<clipPath id=\"{clip}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>\n",
        px(x0),
        px(y0),
        px(PANEL),
        px(PANEL)
    ));
    svg.rect(x0, y0, PANEL, PANEL, "fill=\"#ffffff\" stroke=\"#bbbbbb\"");
    svg.group(&format!("clip-path=\"url(#{clip})\""), "");
    if let Some(h) = v.support {
        let (_, y) = f.at(&[v.window[0], h]);
        svg.group("", "the support plane");
        svg.rect(
            x0,
            y,
            PANEL,
            (y0 + PANEL - y).max(0.0),
            &format!("fill=\"url(#{id}-hatch)\""),
        );
        svg.line(
            x0,
            y,
            x0 + PANEL,
            y,
            "stroke=\"#7a6a4a\" stroke-width=\"1.5\"",
        );
        svg.end_group();
    }
    for o in v.obstacles.iter().filter(|o| !o.in_front) {
        svg.group("", &format!("obstacle {}", o.name));
        let pts = f.all(&o.points);
        svg.polygon(
            &pts,
            &format!("fill=\"url(#{id}-wall)\" stroke=\"#777777\" stroke-width=\"1\""),
        );
        svg.end_group();
    }
    // The object: every ring in one path so that holes stay open.
    let mut d = String::new();
    for (_, ring) in &v.object {
        for (i, p) in ring.iter().enumerate() {
            let (x, y) = f.at(p);
            d.push_str(if i == 0 { "M" } else { "L" });
            d.push_str(&format!("{} {} ", px(x), px(y)));
        }
        if !ring.is_empty() {
            d.push_str("Z ");
        }
    }
    if !d.is_empty() {
        svg.raw(&format!(
            "<path d=\"{}\" fill=\"{OBJECT_FILL}\" fill-rule=\"evenodd\" stroke=\"{OBJECT_LINE}\" stroke-width=\"1.5\" stroke-linejoin=\"round\"><title>the object's silhouette</title></path>\n",
            d.trim_end()
        ));
    }
    for c in &v.cones {
        let pts = f.all(&c.outline);
        svg.group("", &format!("friction cone at contact {}", c.finger));
        svg.polygon(
            &pts,
            &format!("fill=\"{CONE}\" fill-opacity=\"0.22\" stroke=\"{CONE}\" stroke-width=\"1\""),
        );
        svg.end_group();
    }
    for g in &v.gripper {
        svg.group("", &g.name);
        let pts = f.all(&g.points);
        svg.polygon(
            &pts,
            &format!(
                "fill=\"{HAND}\" fill-opacity=\"0.12\" stroke=\"{HAND}\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\""
            ),
        );
        svg.end_group();
    }
    // Centre of mass: the quartered disc.
    let (cx, cy) = f.at(&v.centre_of_mass);
    svg.group("", "centre of mass");
    svg.circle(
        cx,
        cy,
        5.5,
        &format!("fill=\"#ffffff\" stroke=\"{INK}\" stroke-width=\"1.2\""),
    );
    svg.raw(&format!(
        "<path d=\"M{x} {y} L{x} {t} A5.5 5.5 0 0 1 {r} {y} Z M{x} {y} L{x} {b} A5.5 5.5 0 0 1 {l} {y} Z\" fill=\"{INK}\"/>\n",
        x = px(cx),
        y = px(cy),
        t = px(cy - 5.5),
        b = px(cy + 5.5),
        r = px(cx + 5.5),
        l = px(cx - 5.5)
    ));
    svg.end_group();
    if let Some(a) = &v.approach {
        arrow(svg, &f, a, APPROACH, "v_a", true);
    }
    if let Some(a) = &v.closing {
        arrow(svg, &f, a, CLOSING, "v_o", false);
    }
    if let Some(g) = &v.grip_point {
        let (x, y) = f.at(g);
        svg.group("", "grip point g");
        let a = format!("stroke=\"{INK}\" stroke-width=\"1.5\"");
        svg.line(x - 6.0, y, x + 6.0, y, &a);
        svg.line(x, y - 6.0, x, y + 6.0, &a);
        svg.text(
            x + 5.0,
            y + 13.0,
            &format!("fill=\"{INK}\" font-weight=\"bold\""),
            "g",
        );
        svg.end_group();
    }
    for c in &v.cones {
        let (x, y) = f.at(&c.contact);
        svg.group("", &format!("contact {}", c.finger));
        svg.circle(
            x,
            y,
            4.0,
            &format!("fill=\"{CONTACT}\" stroke=\"#ffffff\" stroke-width=\"1\""),
        );
        svg.text(
            x - 11.0,
            y - 6.0,
            &format!("fill=\"{CONTACT}\" font-weight=\"bold\""),
            &c.finger,
        );
        svg.end_group();
    }
    for o in v.obstacles.iter().filter(|o| o.in_front) {
        svg.group(
            "",
            &format!(
                "obstacle {}, between you and the object (outline only)",
                o.name
            ),
        );
        let pts = f.all(&o.points);
        svg.polygon(
            &pts,
            "fill=\"none\" stroke=\"#777777\" stroke-width=\"1.5\" stroke-dasharray=\"2 4\"",
        );
        svg.end_group();
    }
    svg.end_group();
    for o in &v.obstacles {
        // The obstacle's name where its outline meets the panel.
        let inside: Vec<(f64, f64)> = f
            .all(&o.points)
            .into_iter()
            .map(|(x, y)| {
                (
                    x.clamp(x0 + 4.0, x0 + PANEL - 4.0),
                    y.clamp(y0 + 4.0, y0 + PANEL - 4.0),
                )
            })
            .collect();
        if let (Some(lx), Some(ly)) = (
            inside.iter().map(|p| p.0).reduce(f64::min),
            inside.iter().map(|p| p.1).reduce(f64::min),
        ) {
            let label = if o.in_front {
                format!("{} (in front)", o.name)
            } else {
                o.name.clone()
            };
            svg.text(
                lx + 3.0,
                ly + 13.0,
                "fill=\"#555555\" font-style=\"italic\"",
                &label,
            );
        }
    }
    scale_bar(svg, &f, x0, y0);
    axes(svg, v, x0, y0);
}

fn scale_bar(svg: &mut Svg, f: &Frame, x0: f64, y0: f64) {
    let metres = nice(0.25 * PANEL / f.scale);
    let len = metres * f.scale;
    let (x, y) = (x0 + 10.0, y0 + PANEL - 12.0);
    svg.rect(
        x - 4.0,
        y - 16.0,
        len + 8.0,
        22.0,
        "fill=\"#ffffff\" fill-opacity=\"0.8\"",
    );
    let a = format!("stroke=\"{INK}\" stroke-width=\"1.5\"");
    svg.line(x, y, x + len, y, &a);
    svg.line(x, y - 4.0, x, y + 4.0, &a);
    svg.line(x + len, y - 4.0, x + len, y + 4.0, &a);
    svg.text(
        x + 0.5 * len,
        y - 5.0,
        &format!("text-anchor=\"middle\" fill=\"{INK}\""),
        &format!("{} mm", super::super::format::num(metres * 1e3)),
    );
}

fn axes(svg: &mut Svg, v: &View, x0: f64, y0: f64) {
    let (ox, oy) = (x0 + PANEL - 42.0, y0 + PANEL - 12.0);
    svg.rect(
        ox - 6.0,
        oy - 32.0,
        42.0,
        38.0,
        "fill=\"#ffffff\" fill-opacity=\"0.8\"",
    );
    svg.arrow((ox, oy), (ox + 24.0, oy), 6.0, "#666666", 1.2);
    svg.arrow((ox, oy), (ox, oy - 24.0), 6.0, "#666666", 1.2);
    svg.text(ox + 27.0, oy + 4.0, "fill=\"#666666\"", &v.axes[0]);
    svg.text(ox + 4.0, oy - 22.0, "fill=\"#666666\"", &v.axes[1]);
}

fn legend(svg: &mut Svg, y: f64, views: &Views) {
    let mut x = MARGIN;
    let mut item = |svg: &mut Svg, draw: &dyn Fn(&mut Svg, f64, f64), label: &str| {
        draw(svg, x, y);
        svg.text(x + 24.0, y + 4.0, &format!("fill=\"{INK}\""), label);
        x += 32.0 + text_width(label, 11.0) + 12.0;
    };
    // A legend swatch: an 18 x 12 box centred on the line.
    let swatch =
        |style: String| move |s: &mut Svg, x: f64, y: f64| s.rect(x, y - 6.0, 18.0, 12.0, &style);
    item(
        svg,
        &swatch(format!("fill=\"{OBJECT_FILL}\" stroke=\"{OBJECT_LINE}\"")),
        "object",
    );
    item(
        svg,
        &swatch(format!(
            "fill=\"{HAND}\" fill-opacity=\"0.12\" stroke=\"{HAND}\" stroke-dasharray=\"6 3\""
        )),
        "fingers and palm",
    );
    let cone_label = format!(
        "friction cone (half-angle atan mu = {})",
        deg(views.cone_half_angle)
    );
    item(
        svg,
        &|s, x, y| {
            s.polygon(
                &[(x, y), (x + 18.0, y - 7.0), (x + 18.0, y + 7.0)],
                &format!("fill=\"{CONE}\" fill-opacity=\"0.22\" stroke=\"{CONE}\""),
            )
        },
        &cone_label,
    );
    item(
        svg,
        &|s, x, y| s.circle(x + 9.0, y, 4.0, &format!("fill=\"{CONTACT}\"")),
        "contact",
    );
    item(
        svg,
        &|s, x, y| {
            s.circle(
                x + 9.0,
                y,
                5.0,
                &format!("fill=\"#ffffff\" stroke=\"{INK}\""),
            )
        },
        "centre of mass",
    );
    let mut x2 = MARGIN;
    let y2 = y + 22.0;
    let mut item2 = |svg: &mut Svg, draw: &dyn Fn(&mut Svg, f64, f64), label: &str| {
        draw(svg, x2, y2);
        svg.text(x2 + 24.0, y2 + 4.0, &format!("fill=\"{INK}\""), label);
        x2 += 32.0 + text_width(label, 11.0) + 12.0;
    };
    item2(
        svg,
        &|s, x, y| s.arrow((x, y), (x + 18.0, y), 7.0, APPROACH, 2.0),
        "v_a: approach, palm to fingertips",
    );
    item2(
        svg,
        &|s, x, y| s.arrow((x, y), (x + 18.0, y), 7.0, CLOSING, 2.0),
        "v_o: closing, finger a to finger b",
    );
    item2(
        svg,
        &|s, x, y| {
            end_on(s, (x + 9.0, y), true, INK);
        },
        "towards you",
    );
    item2(
        svg,
        &|s, x, y| {
            end_on(s, (x + 9.0, y), false, INK);
        },
        "away from you",
    );
    item2(
        svg,
        &swatch("fill=\"#f3efe6\" stroke=\"#7a6a4a\"".to_string()),
        "support",
    );
    item2(
        svg,
        &swatch("fill=\"#e2e2e2\" stroke=\"#777777\"".to_string()),
        "obstacle",
    );
}

/// The three views side by side.
pub fn render(views: &Views, id: &str, subject: &str) -> String {
    let n = views.views.len().max(1) as f64;
    let width = 2.0 * MARGIN + n * PANEL + (n - 1.0) * GAP;
    let height = CAPTION + PANEL + LEGEND + 10.0;
    let mut svg = Svg::new(
        width,
        height,
        id,
        &format!("{subject} in three views"),
        &format!(
            "Orthographic top, front and side views of {subject} in the world frame at one scale, with the contacts, their friction cones, the grip point, the approach and closing directions and the gripper."
        ),
    );
    svg.rect(0.0, 0.0, width, height, "fill=\"#ffffff\"");
    defs(&mut svg, id);
    for (i, v) in views.views.iter().enumerate() {
        let x0 = MARGIN + i as f64 * (PANEL + GAP);
        panel(&mut svg, v, x0, CAPTION, id, i);
    }
    legend(&mut svg, CAPTION + PANEL + 20.0, views);
    svg.finish()
}
