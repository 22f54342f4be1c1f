//! The plan as text for people. Reads only the [`Plan`]; nothing is computed here.

use std::fmt::Write as _;

use units::format_number;

use super::result::{Grip, Margins, Phase, Plan, Score};
use super::two_finger::source_name;

fn mm(v: f64) -> String {
    // Below a tenth of a micrometre a length is rounding or sampling noise (and `+ 0.0` clears
    // the sign of a negative zero).
    format!("{} mm", format_number(clean(v, 1e-7) * 1e3 + 0.0, 4))
}

fn n(v: f64) -> String {
    format!("{} N", format_number(v, 4))
}

fn deg(v: f64) -> String {
    // Below a microradian an angle is sampling noise (antipodal pairs on a curved surface).
    format!(
        "{} deg",
        format_number(clean(v, 1e-6).to_degrees() + 0.0, 4)
    )
}

/// "a" or "an" before a word.
fn article(word: &str) -> &'static str {
    match word.chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u') => "an",
        _ => "a",
    }
}

/// Rounding noise (below `tiny`) shown as 0.
fn clean(x: f64, tiny: f64) -> f64 {
    if x.abs() < tiny { 0.0 } else { x }
}

fn vec3(v: &[f64; 3]) -> String {
    let c = |x: f64| format_number(clean(x, 1e-9), 4);
    format!("({}, {}, {})", c(v[0]), c(v[1]), c(v[2]))
}

fn point_mm(v: &[f64; 3]) -> String {
    // Below a micrometre is sampling or rounding noise.
    let c = |x: f64| format_number(clean(x, 1e-6) * 1e3, 4);
    format!("({}, {}, {}) mm", c(v[0]), c(v[1]), c(v[2]))
}

/// Options of the text rendering.
#[derive(Clone, Copy, Debug)]
pub struct TextOptions {
    /// Print the engine's explanation of the choice.
    pub explain: bool,
}

impl Default for TextOptions {
    fn default() -> Self {
        TextOptions { explain: true }
    }
}

fn grip_lines(s: &mut String, g: &Grip, indent: &str) {
    let _ = writeln!(
        s,
        "{indent}from {} {} (candidate {}), g = {} (world)",
        article(source_name(g.source)),
        source_name(g.source),
        g.candidate,
        point_mm(&g.contact_centre)
    );
    let moved = (0..3).any(|k| (g.position[k] - g.contact_centre[k]).abs() > 1e-6);
    let above = g
        .above_support
        .map(|h| format!(", the hand's lowest point {} above the support", mm(h)));
    if moved || above.is_some() {
        let _ = writeln!(
            s,
            "{indent}pads centred at {}{}",
            point_mm(&g.position),
            above.unwrap_or_default()
        );
    }
    let _ = writeln!(
        s,
        "{indent}approach v_a = {}, closing v_o = {}",
        vec3(&g.approach),
        vec3(&g.closing)
    );
    let q = g.orientation.map(|x| format_number(clean(x, 1e-9), 4));
    let _ = writeln!(
        s,
        "{indent}orientation (x y z w) = ({}, {}, {}, {})",
        q[0], q[1], q[2], q[3]
    );
    let _ = writeln!(
        s,
        "{indent}width {} (open to {} before), squeeze {} per finger (limit {})",
        mm(g.width),
        mm(g.pre_grasp_width),
        n(g.force),
        n(g.force_limit)
    );
    for c in &g.contacts {
        let _ = writeln!(
            s,
            "{indent}  contact {}: {}  normal {}  patch {} mm^2",
            c.finger,
            point_mm(&c.point),
            vec3(&c.normal),
            format_number(c.area * 1e6, 4)
        );
    }
}

fn margin_lines(s: &mut String, m: &Margins) {
    let _ = writeln!(s, "margins:");
    if let Some(t) = &m.translational {
        let _ = writeln!(
            s,
            "  translational slip: needs {} per finger = m (g + a) S / (n mu) with m = {} kg, a = {} m/s^2, S = {}, n = {}, mu = {}{}",
            n(t.check.per_jaw),
            format_number(t.check.load.mass, 4),
            format_number(t.check.load.acceleration, 4),
            format_number(t.check.load.safety, 4),
            t.check.faces,
            format_number(t.check.mu, 4),
            t.safety_achieved
                .map(|x| format!("; safety achieved {}", format_number(x, 4)))
                .unwrap_or_default()
        );
    }
    if let Some(r) = &m.rotational {
        let _ = writeln!(
            s,
            "  rotational slip: lever arm {}, torque {} N*m, pad radius {}: needs {} per finger{}",
            mm(r.check.eccentricity),
            format_number(r.check.torque, 4),
            mm(r.check.pad_radius),
            n(r.check.per_jaw),
            r.safety_achieved
                .map(|x| format!("; safety achieved {}", format_number(x, 4)))
                .unwrap_or_else(|| "; no torque about the grip axis".into())
        );
    }
    if let Some(t) = &m.twist {
        let _ = writeln!(
            s,
            "  twisting: the fingers must open {} more before the part can twist out (patch {} over width {})",
            mm(t.extra_separation),
            mm(t.patch_extent),
            mm(t.jaw_separation)
        );
    }
    let _ = writeln!(
        s,
        "  force closure: {} (rank {}), epsilon L1 {}, Linf {}",
        if m.force_closure { "yes" } else { "no" },
        m.rank,
        format_number(m.epsilon_l1, 4),
        format_number(m.epsilon_linf, 4)
    );
    if let Some(g) = &m.graspability {
        let _ = writeln!(
            s,
            "  graspability: faces at psi {} <= 2 atan(mu) = {}",
            deg(g.psi),
            deg(g.max_vertex_angle)
        );
    }
    if let Some(c) = m.cone_margin {
        let _ = writeln!(s, "  squeeze line inside both friction cones by {}", deg(c));
    }
    let _ = writeln!(
        s,
        "  centre of mass {} from g; contact patch {} mm^2; force reserve {} ({}% used)",
        mm(m.com_distance),
        format_number(m.contact_area * 1e6, 4),
        n(m.force_reserve),
        format_number(100.0 * m.force_utilisation, 3)
    );
    if let Some(st) = &m.stability {
        stability_lines(s, st);
    }
}

/// Fearing's three conditions by name, the hull volume, the robust figure and both force
/// distributions.
fn stability_lines(s: &mut String, st: &super::result::Stability) {
    let holds = |b: bool| if b { "holds" } else { "FAILS" };
    match &st.equilibrium {
        Some(e) => {
            let _ = writeln!(
                s,
                "  Fearing 1, equilibrium: {}; the commanded forces leave a net force of {} and a net moment of {} N*m against the load of {}",
                holds(e.holds),
                n(e.net_force),
                format_number(e.net_moment, 4),
                n(e.load)
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  Fearing 1, equilibrium: FAILS; the squeeze cannot be commanded ({})",
                st.commanded.message.as_deref().unwrap_or("no forces")
            );
        }
    }
    if let Some(c) = &st.friction_cones {
        let _ = writeln!(
            s,
            "  Fearing 2, friction cones: {}; the worst force (contact {}) uses {}% of its friction limit (margin {}), {} inside the cone's edge",
            holds(c.holds),
            c.worst_contact + 1,
            format_number(100.0 * c.utilisation, 3),
            format_number(c.margin, 3),
            deg(c.angle_to_edge)
        );
    }
    let f = &st.force_closure;
    let _ = writeln!(
        s,
        "  Fearing 3, force closure: {}; {}, epsilon L1 {}; needs {} per finger, commanded {}, the hand allows {}: reserve {}",
        holds(f.holds),
        if f.force_closure {
            "in force closure"
        } else {
            "not in force closure"
        },
        format_number(f.epsilon_l1, 4),
        n(f.needed),
        n(f.commanded),
        n(f.limit),
        f.reserve
            .map(|r| format!("{} times the need", format_number(r, 4)))
            .unwrap_or_else(|| "none".into())
    );
    let _ = writeln!(
        s,
        "  wrench hull volume (L1, beside epsilon): {}",
        st.volume_l1
            .map(|v| format_number(v, 4))
            .unwrap_or_else(|| "not computed".into())
    );
    if let Some(r) = &st.robust {
        let _ = writeln!(
            s,
            "  robust force closure: {} of {} trials (P = {}, 95% {} to {}) with contacts off by {} per axis, normals by {}, mu +-{}% ({})",
            r.force_closure,
            r.samples,
            format_number(r.probability, 3),
            format_number(r.interval[0], 3),
            format_number(r.interval[1], 3),
            mm(r.position_sigma),
            deg(r.orientation_sigma),
            format_number(100.0 * r.friction_spread, 3),
            r.friction_noise
        );
    }
    let d = &st.distributions;
    let forces = |dist: &mechanics::distribution::Distribution| {
        if dist.forces.is_empty() {
            return format!("{:?}", dist.status).to_lowercase();
        }
        let each: Vec<String> = dist
            .forces
            .iter()
            .map(|f| format_number(f.normal, 4))
            .collect();
        format!("{} ({} N)", n(dist.total_normal), each.join(", "))
    };
    let _ = writeln!(
        s,
        "  force distribution (least squeeze, normal forces): optimal SOCP {}, Kumar & Waldron {}{}",
        forces(&d.optimal),
        forces(&d.fast),
        d.relative_gap
            .map(|g| if g.abs() < 1e-6 {
                ": the same, to the solver's tolerance".to_string()
            } else {
                format!(": {}% more", format_number(100.0 * g, 3))
            })
            .unwrap_or_default()
    );
}

fn third_finger_lines(s: &mut String, t: &super::result::ThirdFingerAdvice) {
    let _ = writeln!(
        s,
        "third finger (the seed's figures 8-9): facets {} and {} meet at psi {}, which needs mu >= {}; a third push holds them",
        t.facets[0],
        t.facets[1],
        deg(t.psi),
        format_number(t.needed_mu, 3)
    );
    let _ = writeln!(
        s,
        "  fingers at {} and {}, squeezing along {}; in the plane normal to {}",
        point_mm(&t.contacts[0]),
        point_mm(&t.contacts[1]),
        vec3(&t.squeeze),
        vec3(&t.plane_normal)
    );
    let b = &t.best;
    let most = b
        .magnitude_max
        .map_or_else(|| "any more".to_string(), |m| format_number(m, 3));
    let _ = writeln!(
        s,
        "  best of {} working points (of {} on the cross-section): {} with normal {}, pushing {} to {} from the normal, {} to {} times the squeeze",
        t.feasible,
        t.candidates,
        point_mm(&b.point),
        vec3(&b.normal),
        deg(b.direction_from_normal[0]),
        deg(b.direction_from_normal[1]),
        format_number(b.magnitude_min, 3),
        most
    );
}

fn score_line(s: &mut String, sc: &Score, indent: &str) {
    let terms: Vec<String> = sc
        .terms
        .iter()
        .map(|t| {
            format!(
                "{} {} x {} = {}",
                t.name,
                format_number(t.weight, 3),
                format_number(t.value, 3),
                format_number(t.contribution, 3)
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "{indent}score {}: {}",
        format_number(sc.total, 4),
        terms.join(", ")
    );
}

/// The whole plan as text.
pub fn render(plan: &Plan, opts: &TextOptions) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "plan for {} ({}, {} kg) with hand {} ({})",
        plan.object.name,
        plan.object
            .shape_class
            .as_deref()
            .unwrap_or(&plan.object.primitive),
        format_number(plan.object.mass, 4),
        plan.hand.name,
        plan.hand.kind
    );
    let _ = writeln!(s, "status: {}", plan.status.name());
    if let Some(r) = &plan.reason {
        let _ = writeln!(s, "reason: {r}");
    }
    if let Some(g) = &plan.grasp_type {
        let _ = write!(s, "grasp type: {} \"{}\"", g.node, g.label);
        if let Some(num) = g.number {
            let _ = write!(s, " (#{num})");
        }
        let _ = writeln!(
            s,
            ", belief {}, {} by the hand",
            format_number(g.belief, 4),
            g.realisation.engine
        );
        let _ = writeln!(s, "  path: {}", g.path.join(" > "));
        let _ = writeln!(
            s,
            "  realised as: {} [{}]",
            g.realisation.model,
            g.realisation.virtual_fingers.join(" | ")
        );
        if let Some(note) = &g.realisation.note {
            let _ = writeln!(s, "  note: {note}");
        }
    }
    if let Some(g) = &plan.grip {
        let _ = writeln!(s, "grip:");
        grip_lines(&mut s, g, "  ");
    }
    if let Some(np) = &plan.non_prehensile {
        let _ = writeln!(s, "non-prehensile ({}): {}", np.mode, np.summary);
    }
    if let Some(m) = &plan.margins {
        margin_lines(&mut s, m);
    }
    if let Some(sc) = &plan.score {
        score_line(&mut s, sc, "");
    }
    if !plan.phases.is_empty() {
        let _ = writeln!(s, "phases:");
        for p in &plan.phases {
            let (name, summary) = match p {
                Phase::Approach { summary, .. } => ("approach", summary),
                Phase::InitialTouch { summary, .. } => ("initial touch", summary),
                Phase::InitialGrab { summary, .. } => ("initial grab", summary),
                Phase::StableGrasp { summary, .. } => ("stable grasp", summary),
            };
            let _ = writeln!(s, "  {name}: {summary}");
            if let Phase::StableGrasp { check: Some(c), .. } = p {
                let _ = writeln!(
                    s,
                    "    check: least forces holding {} in the exact cones: {} at most per finger ({})",
                    n(c.load),
                    n(c.max_normal),
                    c.status
                );
            }
        }
    }
    if !plan.alternatives.is_empty() {
        let _ = writeln!(s, "alternatives:");
        for a in &plan.alternatives {
            let _ = writeln!(s, "  {}.", a.rank);
            grip_lines(&mut s, &a.grip, "    ");
            score_line(&mut s, &a.score, "    ");
        }
    }
    let c = &plan.candidates;
    let _ = writeln!(
        s,
        "candidates: {} facets, {} facing facet pairs, {} face pairs, {} antipodal pairs, {} triples; {} grips, {} feasible, {} swept, {} clear",
        c.facets,
        c.facing_facet_pairs,
        c.face_pairs,
        c.antipodal_pairs,
        c.triples,
        c.grips,
        c.feasible,
        c.swept,
        c.clear
    );
    if plan.rejected.total > 0 {
        let _ = writeln!(s, "rejected: {}", plan.rejected.total);
        for r in &plan.rejected.by_reason {
            let _ = writeln!(
                s,
                "  {:>5}  {}: {}; e.g. {}",
                r.count, r.reason, r.description, r.example.detail
            );
        }
    }
    if let Some(t) = &plan.third_finger {
        third_finger_lines(&mut s, t);
    }
    let st = &plan.settings;
    let _ = writeln!(
        s,
        "settings: mu {}, {} cone edges, torque scale {} 1/m, {} contacts ({} pads), safety factor {}, standoff {}",
        format_number(st.mu, 4),
        st.edges,
        format_number(st.torque_scale, 4),
        st.contact_model,
        st.pad_pressure,
        format_number(st.safety_factor, 4),
        mm(st.standoff)
    );
    for src in &st.sources {
        if src.source != "default" {
            let _ = writeln!(s, "  {} = {} ({})", src.name, src.value, src.source);
        }
    }
    if !plan.notes.is_empty() {
        let _ = writeln!(s, "notes:");
        for note in &plan.notes {
            let _ = writeln!(s, "  - {note}");
        }
    }
    if opts.explain
        && let Some(why) = &plan.explanation
    {
        let _ = writeln!(s);
        let _ = write!(s, "{why}");
    }
    s
}
