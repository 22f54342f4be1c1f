//! The four phases of a grasp (Fearing 1986, as Bhola Thapa's "Automatic Grasping Techniques
//! Used in Robot or Automatic Machine to Grasp Intricate Solid Object" applies them) for the
//! chosen grip: approach (from the pre-grasp pose along v_a, opened wider), initial touch (which
//! finger meets the part first, how far each travels, how the pads sit on the faces), initial
//! grab (Fearing's force angles, their curve as the part turns, and the motion when the squeeze
//! is not collinear with the normals) and stable grasp (the squeeze, checked against the least
//! forces that hold the load with every force in its exact friction cone).

use nalgebra::{Point2, Point3, Vector2, Vector3};

use geometry::SweepOutcome;
use mechanics::distribution::{DistributionStatus, Objective, optimal_distribution};
use mechanics::force_angle::{
    Rotation, finger_couple, force_angle_curve, force_angles_at, settles_at,
};
use units::GRAVITY;

use super::evaluate::{Context, load_problem};
use super::result::{DistributionCheck, Phase};

/// Samples of the force-angle curve, over part rotations of +-[`CURVE_RANGE_DEG`].
pub const CURVE_SAMPLES: usize = 37;
/// Half the range of part rotations over which the force-angle curve is sampled (deg).
pub const CURVE_RANGE_DEG: f64 = 45.0;

/// What the phases need to know of the chosen two-finger grip (model frame).
pub struct TwoFingerGrip<'a> {
    /// The pads' centre, the gripper frame's origin (model frame).
    pub point: Point3<f64>,
    /// The approach direction v_a (unit).
    pub approach: Vector3<f64>,
    /// The closing direction v_o (unit).
    pub closing: Vector3<f64>,
    /// The two contacts (model frame).
    pub contacts: &'a [Point3<f64>; 2],
    /// Their inward unit normals.
    pub normals: &'a [Vector3<f64>; 2],
    /// The opening at the grip (m).
    pub width: f64,
    /// The opening before the pads close (m).
    pub pre_grasp_width: f64,
    /// How far back the approach starts (m).
    pub standoff: f64,
    /// The commanded squeeze per finger (N).
    pub force: f64,
    /// The hand's limit per finger (N).
    pub force_limit: f64,
    /// The contact patch's equivalent radius (m).
    pub patch_radius: f64,
    /// The approach sweep's outcome, when it was run.
    pub sweep: Option<SweepOutcome>,
}

fn wrap(a: f64) -> f64 {
    let mut x = a % std::f64::consts::TAU;
    if x > std::f64::consts::PI {
        x -= std::f64::consts::TAU;
    } else if x < -std::f64::consts::PI {
        x += std::f64::consts::TAU;
    }
    x
}

/// The least forces that hold the design load m (g + a) S along -z with soft contacts.
pub fn distribution_check(
    ctx: &Context,
    contacts: &[(Point3<f64>, Vector3<f64>)],
    patch_radius: f64,
) -> Option<DistributionCheck> {
    let load = ctx.mass * (GRAVITY + ctx.acceleration) * ctx.safety;
    let problem = load_problem(
        ctx,
        contacts,
        patch_radius.max(1e-6),
        load,
        Objective::MaxNormal,
    );
    let d = optimal_distribution(&problem).ok()?;
    Some(DistributionCheck {
        status: match d.status {
            DistributionStatus::Solved => "solved",
            DistributionStatus::Infeasible => "infeasible",
            DistributionStatus::Failed => "failed",
        }
        .to_string(),
        max_normal: d.max_normal,
        total_normal: d.total_normal,
        load,
    })
}

/// The four phases of a two-finger grip; `world` maps model points to the world frame.
pub fn two_finger(
    g: &TwoFingerGrip<'_>,
    ctx: &Context,
    world: &impl Fn(&Point3<f64>) -> [f64; 3],
) -> Vec<Phase> {
    let u = g.closing;
    let v = |x: &Vector3<f64>| [x.x, x.y, x.z];
    let pre = g.point - g.approach * g.standoff;
    let approach = Phase::Approach {
        summary: format!(
            "open to {:.1} mm, move {:.1} mm along the approach to the grip; slowly, with low stiffness, so the part is not knocked away",
            g.pre_grasp_width * 1e3,
            g.standoff * 1e3
        ),
        pre_grasp_position: world(&pre),
        direction: v(&g.approach),
        standoff: g.standoff,
        opening: g.pre_grasp_width,
        sweep: g.sweep.as_ref().map(Into::into),
    };

    let ta = (g.contacts[0] - g.point).dot(&u);
    let tb = (g.contacts[1] - g.point).dot(&u);
    let travel = [
        (0.5 * g.pre_grasp_width + ta).max(0.0),
        (0.5 * g.pre_grasp_width - tb).max(0.0),
    ];
    let tilt = [
        g.normals[0].dot(&u).clamp(-1.0, 1.0).acos(),
        g.normals[1].dot(&-u).clamp(-1.0, 1.0).acos(),
    ];
    let first: Vec<String> = if (travel[0] - travel[1]).abs() <= 1e-6 {
        vec!["a".into(), "b".into()]
    } else if travel[0] < travel[1] {
        vec!["a".into()]
    } else {
        vec!["b".into()]
    };
    let touch_summary = if first.len() == 2 {
        format!(
            "both fingers touch together after {:.1} mm each",
            travel[0] * 1e3
        )
    } else {
        format!(
            "finger {} touches first; the other follows {:.1} mm later and the part may be pushed towards it",
            first.first().map(String::as_str).unwrap_or("a"),
            (travel[0] - travel[1]).abs() * 1e3
        )
    };
    let touch_summary = if tilt.iter().any(|t| *t > 1e-3) {
        format!(
            "{touch_summary}; the pads meet the faces tilted by {:.1} and {:.1} deg, at an edge first",
            tilt[0].to_degrees(),
            tilt[1].to_degrees()
        )
    } else {
        format!("{touch_summary}; each pad lies flat on its face")
    };
    let touch = Phase::InitialTouch {
        summary: touch_summary,
        first,
        travel: travel.to_vec(),
        pad_tilt: tilt.to_vec(),
    };

    // The plane of the squeeze line and the normals.
    let perp = |n: &Vector3<f64>| n - u * n.dot(&u);
    let e = perp(&g.normals[0])
        .try_normalize(1e-9)
        .or_else(|| perp(&g.normals[1]).try_normalize(1e-9))
        .or_else(|| perp(&g.approach).try_normalize(1e-9))
        .unwrap_or_else(|| {
            u.cross(&Vector3::z())
                .try_normalize(1e-9)
                .unwrap_or(Vector3::y())
        });
    let ang = |n: &Vector3<f64>| n.dot(&e).atan2(n.dot(&u));
    let alpha1 = wrap(-ang(&g.normals[0]));
    let alpha2 = wrap(std::f64::consts::PI - ang(&g.normals[1]));
    let psi = alpha1 - alpha2;
    let offset = 0.5 * (alpha1 + alpha2);
    let range = CURVE_RANGE_DEG.to_radians();
    let curve = force_angle_curve(psi, ctx.mu, offset, -range, range, CURVE_SAMPLES).ok();
    let at0 = force_angles_at(psi, ctx.mu, offset, 0.0);
    let settle = (at0.rotation != Rotation::None)
        .then(|| settles_at(psi, ctx.mu, offset, 0.0))
        .flatten();
    let plane = |p: &Point3<f64>| {
        let d = p - g.point;
        Point2::new(d.dot(&u), d.dot(&e))
    };
    let inplane = |n: &Vector3<f64>| Vector2::new(n.dot(&u), n.dot(&e)) * g.force;
    let couple = finger_couple(
        &plane(&g.contacts[0]),
        &inplane(&g.normals[0]),
        &plane(&g.contacts[1]),
        &inplane(&g.normals[1]),
        &plane(&ctx.com),
    );
    let phi = ctx.mu.max(0.0).atan();
    let grab_summary = match (at0.rotation, settle) {
        // Below 0.1 mrad the angles are sampling noise of the contacts.
        (Rotation::None, _) if alpha1.abs() < 1e-4 && alpha2.abs() < 1e-4 => {
            "the squeeze is collinear with both normals: the part does not move".to_string()
        }
        (Rotation::None, _) => format!(
            "force angles {:.1} and {:.1} deg lie inside the friction angle {:.1} deg: friction takes up the normals' couple and the part does not move",
            alpha1.to_degrees(),
            alpha2.to_degrees(),
            phi.to_degrees()
        ),
        (sense, Some(b)) => format!(
            "a force angle leaves the friction cone: the part turns {} by {:.1} deg until both fingers stick",
            if sense == Rotation::Ccw {
                "counter-clockwise"
            } else {
                "clockwise"
            },
            b.abs().to_degrees()
        ),
        (_, None) => "the faces are beyond the graspable angle: the part keeps rolling".to_string(),
    };
    let grab = Phase::InitialGrab {
        summary: grab_summary,
        alpha: Some([alpha1, alpha2]),
        friction_angle: phi,
        curve: curve.as_ref().map(Into::into),
        normal_couple: Some(couple),
        motion: at0.rotation.into(),
        settles_at: settle,
    };

    let check = distribution_check(
        ctx,
        &[(g.contacts[0], g.normals[0]), (g.contacts[1], g.normals[1])],
        g.patch_radius,
    );
    let stable = stable_grasp(g.force, 2, g.force_limit, check);
    vec![approach, touch, grab, stable]
}

/// The stable-grasp phase of `fingers` fingers each squeezing `force` (N) of the hand's
/// `force_limit`, with the least forces that hold the load (`check`).
pub fn stable_grasp(
    force: f64,
    fingers: usize,
    force_limit: f64,
    check: Option<DistributionCheck>,
) -> Phase {
    Phase::StableGrasp {
        summary: format!(
            "squeeze with {:.1} N per finger ({:.0}% of the {:.1} N allowed)",
            force,
            100.0 * force / force_limit.max(f64::MIN_POSITIVE),
            force_limit
        ),
        force,
        total_force: fingers as f64 * force,
        force_limit,
        check,
    }
}
