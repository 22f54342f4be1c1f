//! The force-angle diagram of figures 6-7 of Bhola Thapa's "Automatic Grasping Techniques Used
//! in Robot or Automatic Machine to Grasp Intricate Solid Object" (after Fearing 1986): the force angles
//! alpha1 and alpha2 at the two fingers against the part's rotation beta, the friction band
//! -phi..phi shaded (a finger sticks while its angle is inside it), the window of rotations for
//! which both stick, and the grip's state at beta = 0.

use super::super::format::{num, px};
use super::super::model::ForceAngle;
use super::{Svg, nice};

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 400.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 210.0;
const TOP: f64 = 20.0;
const BOTTOM: f64 = 48.0;

const ALPHA1: &str = "#c0392b";
const ALPHA2: &str = "#7b3fa0";
const BAND: &str = "#2e8b57";
const WINDOW: &str = "#1f5fbf";
const INK: &str = "#333333";

struct Axes {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Axes {
    fn x(&self, beta_deg: f64) -> f64 {
        LEFT + (beta_deg - self.x0) / (self.x1 - self.x0).max(1e-9) * (WIDTH - LEFT - RIGHT)
    }
    fn y(&self, alpha_deg: f64) -> f64 {
        HEIGHT
            - BOTTOM
            - (alpha_deg - self.y0) / (self.y1 - self.y0).max(1e-9) * (HEIGHT - TOP - BOTTOM)
    }
}

/// The diagram.
pub fn render(fa: &ForceAngle, id: &str) -> String {
    let d = f64::to_degrees;
    let betas: Vec<f64> = fa.samples.iter().map(|s| d(s.beta)).collect();
    let (bmin, bmax) = betas
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
            (lo.min(*b), hi.max(*b))
        });
    let (bmin, bmax) = if bmin.is_finite() && bmax > bmin {
        (bmin, bmax)
    } else {
        (-45.0, 45.0)
    };
    let amax = fa
        .samples
        .iter()
        .flat_map(|s| [d(s.alpha1).abs(), d(s.alpha2).abs()])
        .fold(d(fa.phi).abs(), f64::max)
        .max(5.0);
    let step = nice(amax / 3.0).max(1.0);
    let ylim = (amax / step).ceil() * step;
    let ax = Axes {
        x0: bmin,
        x1: bmax,
        y0: -ylim,
        y1: ylim,
    };
    let mut svg = Svg::new(
        WIDTH,
        HEIGHT,
        id,
        "Force angles against the part's rotation",
        &format!(
            "Force angles alpha1 and alpha2 (deg) against the rotation beta (deg) of the part, for faces at psi = {} deg and mu = {}; a finger sticks while its angle lies between -phi and +phi = {} deg.",
            num(d(fa.psi)),
            num(fa.mu),
            num(d(fa.phi))
        ),
    );
    svg.rect(0.0, 0.0, WIDTH, HEIGHT, "fill=\"#ffffff\"");
    let (pl, pr, pt, pb) = (ax.x(bmin), ax.x(bmax), ax.y(ylim), ax.y(-ylim));
    // The friction band and the stable window.
    let phi = d(fa.phi);
    svg.group(
        "",
        &format!("friction band: |alpha| <= phi = {} deg", num(phi)),
    );
    svg.rect(
        pl,
        ax.y(phi.min(ylim)),
        pr - pl,
        ax.y(-phi.min(ylim)) - ax.y(phi.min(ylim)),
        &format!("fill=\"{BAND}\" fill-opacity=\"0.13\""),
    );
    for s in [phi, -phi] {
        svg.line(
            pl,
            ax.y(s),
            pr,
            ax.y(s),
            &format!("stroke=\"{BAND}\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\""),
        );
    }
    svg.end_group();
    svg.text(
        pr - 6.0,
        ax.y(phi) - 5.0,
        &format!("text-anchor=\"end\" fill=\"{BAND}\""),
        &format!("+phi = {} deg", num(phi)),
    );
    svg.text(
        pr - 6.0,
        ax.y(-phi) + 14.0,
        &format!("text-anchor=\"end\" fill=\"{BAND}\""),
        &format!("-phi = {} deg", num(-phi)),
    );
    if let Some([lo, hi]) = fa.window {
        let (lo, hi) = (d(lo).max(bmin), d(hi).min(bmax));
        if hi >= lo {
            svg.group(
                "",
                &format!(
                    "both fingers stick for beta in [{}, {}] deg",
                    num(lo),
                    num(hi)
                ),
            );
            svg.rect(
                ax.x(lo),
                pt,
                (ax.x(hi) - ax.x(lo)).max(1.5),
                pb - pt,
                &format!("fill=\"{WINDOW}\" fill-opacity=\"0.08\" stroke=\"{WINDOW}\" stroke-opacity=\"0.5\" stroke-dasharray=\"2 3\""),
            );
            svg.end_group();
            svg.text(
                0.5 * (ax.x(lo) + ax.x(hi)),
                pt + 14.0,
                &format!("text-anchor=\"middle\" fill=\"{WINDOW}\""),
                "both fingers stick",
            );
        }
    }
    if fa.window.is_none() {
        svg.text(
            0.5 * (pl + pr),
            pt + 14.0,
            &format!("text-anchor=\"middle\" fill=\"{ALPHA1}\""),
            "no rotation lets both fingers stick (psi > 2 phi): the part keeps rolling",
        );
    }
    // Grid and axes.
    let grid = "stroke=\"#e4e4e4\" stroke-width=\"1\"";
    let mut a = -ylim;
    while a <= ylim + 1e-9 {
        svg.line(pl, ax.y(a), pr, ax.y(a), grid);
        svg.text(
            pl - 6.0,
            ax.y(a) + 4.0,
            &format!("text-anchor=\"end\" fill=\"{INK}\""),
            &num(a),
        );
        a += step;
    }
    let bstep = nice((bmax - bmin) / 6.0).max(1.0);
    let mut b = (bmin / bstep).ceil() * bstep;
    while b <= bmax + 1e-9 {
        svg.line(ax.x(b), pt, ax.x(b), pb, grid);
        svg.text(
            ax.x(b),
            pb + 15.0,
            &format!("text-anchor=\"middle\" fill=\"{INK}\""),
            &num(b),
        );
        b += bstep;
    }
    svg.rect(pl, pt, pr - pl, pb - pt, "fill=\"none\" stroke=\"#888888\"");
    svg.line(
        pl,
        ax.y(0.0),
        pr,
        ax.y(0.0),
        "stroke=\"#888888\" stroke-width=\"1\"",
    );
    svg.text(
        0.5 * (pl + pr),
        HEIGHT - 10.0,
        &format!("text-anchor=\"middle\" fill=\"{INK}\""),
        "rotation of the part beta (deg, counter-clockwise)",
    );
    svg.raw(&format!(
        "<text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\" fill=\"{INK}\">force angle alpha (deg, from the face normal)</text>\n",
        px(0.5 * (pt + pb)),
        px(0.5 * (pt + pb))
    ));
    // The curves.
    let curve = |f: &dyn Fn(&super::super::model::AngleSample) -> f64| -> Vec<(f64, f64)> {
        fa.samples
            .iter()
            .map(|s| (ax.x(d(s.beta)), ax.y(d(f(s)).clamp(-ylim, ylim))))
            .collect()
    };
    svg.group("", "alpha1: the force angle at finger 1");
    svg.polyline(
        &curve(&|s| s.alpha1),
        &format!("stroke=\"{ALPHA1}\" stroke-width=\"2.5\""),
    );
    svg.end_group();
    svg.group("", "alpha2: the force angle at finger 2");
    svg.polyline(
        &curve(&|s| s.alpha2),
        &format!("stroke=\"{ALPHA2}\" stroke-width=\"2\" stroke-dasharray=\"7 4\""),
    );
    svg.end_group();
    // The grip as planned (beta = 0) and where the part settles.
    if (bmin..=bmax).contains(&0.0) {
        svg.line(
            ax.x(0.0),
            pt,
            ax.x(0.0),
            pb,
            &format!("stroke=\"{INK}\" stroke-width=\"1\" stroke-dasharray=\"1 3\""),
        );
        for (v, c) in [(fa.alpha[0], ALPHA1), (fa.alpha[1], ALPHA2)] {
            svg.circle(
                ax.x(0.0),
                ax.y(d(v).clamp(-ylim, ylim)),
                4.5,
                &format!("fill=\"{c}\" stroke=\"#ffffff\" stroke-width=\"1\""),
            );
        }
        svg.text(
            ax.x(0.0) + 6.0,
            pb - 6.0,
            &format!("fill=\"{INK}\""),
            "as gripped",
        );
    }
    if let Some(s) = fa.settles_at
        && s.abs() > 1e-9
    {
        let y = ax.y(0.0) + 18.0;
        svg.arrow(
            (ax.x(0.0), y),
            (ax.x(d(s).clamp(bmin, bmax)), y),
            8.0,
            WINDOW,
            2.0,
        );
        svg.text(
            ax.x(d(s).clamp(bmin, bmax)),
            y + 14.0,
            &format!("text-anchor=\"middle\" fill=\"{WINDOW}\""),
            &format!("settles at {} deg", num(d(s))),
        );
    }
    // Legend.
    let lx = pr + 18.0;
    let mut ly = TOP + 20.0;
    svg.line(
        lx,
        ly,
        lx + 26.0,
        ly,
        &format!("stroke=\"{ALPHA1}\" stroke-width=\"2.5\""),
    );
    svg.text(
        lx + 32.0,
        ly + 4.0,
        &format!("fill=\"{INK}\""),
        "alpha1 (finger 1)",
    );
    ly += 20.0;
    svg.line(
        lx,
        ly,
        lx + 26.0,
        ly,
        &format!("stroke=\"{ALPHA2}\" stroke-width=\"2\" stroke-dasharray=\"7 4\""),
    );
    svg.text(
        lx + 32.0,
        ly + 4.0,
        &format!("fill=\"{INK}\""),
        "alpha2 (finger 2)",
    );
    ly += 20.0;
    svg.text(
        lx,
        ly + 4.0,
        &format!("fill=\"{INK}\""),
        &format!("psi = {} deg", num(d(fa.psi))),
    );
    ly += 16.0;
    svg.text(
        lx,
        ly + 4.0,
        &format!("fill=\"{INK}\""),
        &format!("mu = {}", num(fa.mu)),
    );
    if fa.psi.abs() < 1e-9 {
        ly += 16.0;
        svg.text(lx, ly + 4.0, "fill=\"#666666\"", "parallel faces:");
        ly += 14.0;
        svg.text(lx, ly + 4.0, "fill=\"#666666\"", "the curves coincide");
    }
    svg.finish()
}
