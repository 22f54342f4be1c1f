//! The grip's margins as rows, each with its requirement and the inputs behind it: slip,
//! twist, force closure, epsilon, graspability, and the chosen grip's stability checks.

use planner::result::{Margins, PadPressure};

use crate::format::{deg, mm, mm2, newton, num, percent};
use crate::model::MarginRow;

pub(super) fn margin_rows(m: &Margins, min_epsilon: Option<f64>) -> Vec<MarginRow> {
    let mut rows = Vec::new();
    if let Some(t) = &m.translational {
        let c = &t.check;
        rows.push(MarginRow {
            name: "Translational slip".into(),
            value: match t.safety_achieved {
                Some(s) => format!(
                    "safety {} (needs {} per finger)",
                    num(s),
                    newton(c.per_jaw)
                ),
                None => "no load".into(),
            },
            requirement: "safety >= 1".into(),
            ok: t.safety_achieved.map(|s| s >= 1.0 - 1e-9),
            detail: format!(
                "F >= m (g + a) S / (n mu) = {} kg x ({} + {}) m/s^2 x {} / ({} x {}) = {} per finger",
                num(c.load.mass),
                num(units::GRAVITY),
                num(c.load.acceleration),
                num(c.load.safety),
                c.faces,
                num(c.mu),
                newton(c.per_jaw)
            ),
        });
    }
    if let Some(r) = &m.rotational {
        let c = &r.check;
        rows.push(MarginRow {
            name: "Rotational slip".into(),
            value: match r.safety_achieved {
                Some(s) => format!("safety {} (needs {} per finger)", num(s), newton(c.per_jaw)),
                None => "no torque about the grip axis".into(),
            },
            requirement: "safety >= 1".into(),
            ok: r.safety_achieved.map(|s| s >= 1.0 - 1e-9),
            detail: format!(
                "torque m (g + a) d S = {} N m with lever arm d = {}, against the pads' torsion (pad radius {}, {} pressure)",
                num(c.torque),
                mm(c.eccentricity),
                mm(c.pad_radius),
                match c.pressure {
                    PadPressure::Uniform => "uniform",
                    PadPressure::Hertz => "Hertz",
                }
            ),
        });
    }
    if let Some(t) = &m.twist {
        rows.push(MarginRow {
            name: "Twisting".into(),
            value: format!("opens {} before it twists out", mm(t.extra_separation)),
            requirement: "more than 0 (larger is better)".into(),
            ok: Some(t.extra_separation > 0.0),
            detail: format!(
                "sqrt(w^2 + L^2) - w with jaw separation w = {} and patch extent L = {}; widest at {}",
                mm(t.jaw_separation),
                mm(t.patch_extent),
                deg(t.critical_angle)
            ),
        });
    }
    rows.push(MarginRow {
        name: "Force closure".into(),
        value: format!(
            "{} (wrench rank {})",
            if m.force_closure { "yes" } else { "no" },
            m.rank
        ),
        requirement: "the contact wrenches surround the origin (rank 6)".into(),
        ok: Some(m.force_closure),
        detail: "soft-finger contacts, linearised friction cones".into(),
    });
    rows.push(MarginRow {
        name: "Grasp quality (Ferrari-Canny)".into(),
        value: format!(
            "epsilon {} (sum of forces bounded), {} (each force bounded)",
            num(m.epsilon_l1),
            num(m.epsilon_linf)
        ),
        requirement: match min_epsilon {
            Some(e) => format!("epsilon >= {}", num(e)),
            None => "more than 0".into(),
        },
        ok: Some(m.epsilon_l1 >= min_epsilon.unwrap_or(0.0) && m.epsilon_l1 > 0.0),
        detail: "the largest disturbance wrench the grip resists in every direction, per unit of grip force".into(),
    });
    if let Some(g) = &m.graspability {
        rows.push(MarginRow {
            name: "Graspability".into(),
            value: format!("faces at psi {} (margin {})", deg(g.psi), deg(g.margin)),
            requirement: format!("psi <= 2 atan mu = {}", deg(g.max_vertex_angle)),
            ok: Some(g.graspable),
            detail: format!(
                "mu = {}, friction angle {}",
                num(g.mu),
                deg(g.friction_angle)
            ),
        });
    }
    if let Some(c) = m.cone_margin {
        rows.push(MarginRow {
            name: "Inside the friction cones".into(),
            value: format!("by {}", deg(c)),
            requirement: "at least 0 (Nguyen: the squeeze line inside both cones)".into(),
            ok: Some(c >= -1e-9),
            detail: "the friction angle less the larger angle between the squeeze line and a contact normal".into(),
        });
    }
    rows.push(MarginRow {
        name: "Force reserve".into(),
        value: format!(
            "{} ({} of the limit used)",
            newton(m.force_reserve),
            percent(m.force_utilisation)
        ),
        requirement: "used <= 100%".into(),
        ok: Some(m.force_utilisation <= 1.0 + 1e-9),
        detail: "how much harder the hand could squeeze".into(),
    });
    rows.push(MarginRow {
        name: "Centre of mass".into(),
        value: format!(
            "{} from g; lever arm {}",
            mm(m.com_distance),
            mm(m.eccentricity)
        ),
        requirement: "smaller is better".into(),
        ok: None,
        detail: "the lever arm is the distance from the vertical through the centre of mass to the grip axis".into(),
    });
    rows.push(MarginRow {
        name: "Contact area".into(),
        value: mm2(m.contact_area),
        requirement: "larger is better".into(),
        ok: None,
        detail: "the smallest contact patch".into(),
    });
    if let Some(st) = &m.stability {
        stability_rows(st, &mut rows);
    }
    rows
}

/// Fearing's three conditions by name, the hull volume, the robust figure and the two force
/// distributions side by side.
pub(super) fn stability_rows(st: &planner::result::Stability, rows: &mut Vec<MarginRow>) {
    match &st.equilibrium {
        Some(e) => rows.push(MarginRow {
            name: "Fearing 1: equilibrium".into(),
            value: format!(
                "net force {}, net moment {} N m",
                newton(e.net_force),
                num(e.net_moment)
            ),
            requirement: "zero (below a millionth of the load)".into(),
            ok: Some(e.holds),
            detail: format!(
                "the commanded forces (Kumar & Waldron at the commanded squeeze) against the load of {}",
                newton(e.load)
            ),
        }),
        None => rows.push(MarginRow {
            name: "Fearing 1: equilibrium".into(),
            value: "no commanded forces".into(),
            requirement: "zero (below a millionth of the load)".into(),
            ok: Some(false),
            detail: st
                .commanded
                .message
                .clone()
                .unwrap_or_else(|| "the squeeze cannot be commanded".into()),
        }),
    }
    if let Some(c) = &st.friction_cones {
        rows.push(MarginRow {
            name: "Fearing 2: friction cones".into(),
            value: format!(
                "worst contact {} uses {} of its limit ({} inside the cone's edge)",
                c.worst_contact + 1,
                percent(c.utilisation),
                deg(c.angle_to_edge)
            ),
            requirement: "every force inside its cone (used <= 100%)".into(),
            ok: Some(c.holds),
            detail: format!(
                "margin 1 - |f_t| / (mu f_n) = {} (soft contacts: the elliptic limit with torsion)",
                num(c.margin)
            ),
        });
    }
    let f = &st.force_closure;
    rows.push(MarginRow {
        name: "Fearing 3: force closure and reserve".into(),
        value: format!(
            "{}, epsilon {}; reserve {}",
            if f.force_closure { "yes" } else { "no" },
            num(f.epsilon_l1),
            f.reserve
                .map(|r| format!("{} times the need", num(r)))
                .unwrap_or_else(|| "none".into())
        ),
        requirement: "force closure, and the hand can squeeze harder than needed".into(),
        ok: Some(f.holds),
        detail: format!(
            "needs {} per finger (the optimal distribution), commanded {}, the hand allows {}",
            newton(f.needed),
            newton(f.commanded),
            newton(f.limit)
        ),
    });
    rows.push(MarginRow {
        name: "Wrench hull volume".into(),
        value: st
            .volume_l1
            .map(num)
            .unwrap_or_else(|| "not computed".into()),
        requirement: "larger is better".into(),
        ok: None,
        detail: "volume of the L1 grasp wrench space (GraspIt!'s second metric), in the conventions of epsilon".into(),
    });
    if let Some(r) = &st.robust {
        rows.push(MarginRow {
            name: "Robust force closure".into(),
            value: format!(
                "P = {} ({} of {} trials; 95% {} to {})",
                num(r.probability),
                r.force_closure,
                r.samples,
                num(r.interval[0]),
                num(r.interval[1])
            ),
            requirement: "larger is better".into(),
            ok: None,
            detail: format!(
                "contacts off by {} per axis, normals tilted {} per axis, mu +-{} ({}), seed {}",
                mm(r.position_sigma),
                deg(r.orientation_sigma),
                percent(r.friction_spread),
                r.friction_noise,
                r.seed
            ),
        });
    }
    let d = &st.distributions;
    // Plain copies (contact, normal force): the report names no solver type.
    let optimal: Vec<(usize, f64)> = d
        .optimal
        .forces
        .iter()
        .map(|f| (f.index, f.normal))
        .collect();
    let fast: Vec<(usize, f64)> = d.fast.forces.iter().map(|f| (f.index, f.normal)).collect();
    let forces = |each: &[(usize, f64)], total: f64, message: Option<&String>| {
        if each.is_empty() {
            return message.cloned().unwrap_or_else(|| "not solved".into());
        }
        let each: Vec<String> = each
            .iter()
            .map(|(i, f)| format!("{} {}", i + 1, newton(*f)))
            .collect();
        format!("{} in all ({})", newton(total), each.join(", "))
    };
    rows.push(MarginRow {
        name: "Force distribution".into(),
        value: format!(
            "optimal {}; Kumar & Waldron {}",
            newton(d.optimal.total_normal),
            newton(d.fast.total_normal)
        ),
        requirement: match d.relative_gap {
            Some(g) if g.abs() < 1e-6 => "the same, to the solver's tolerance".into(),
            Some(g) => format!("the fast method needs {} more", percent(g)),
            None => "both methods solved".into(),
        },
        ok: None,
        detail: format!(
            "normal forces at the least squeeze: SOCP {}; Kumar & Waldron {}",
            forces(&optimal, d.optimal.total_normal, d.optimal.message.as_ref()),
            forces(&fast, d.fast.total_normal, d.fast.message.as_ref())
        ),
    });
}
