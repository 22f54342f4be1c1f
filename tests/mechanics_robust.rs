//! Robust force closure (Monte Carlo, fixed seed) against closed forms: normal tilts only, where
//! the probability is that of both tilts staying inside the friction cone.

use nalgebra::{Point2, Point3, Rotation3, Vector2, Vector3};
use prehensile::mechanics::contact::ContactModel;
use prehensile::mechanics::quality::force_closure;
use prehensile::mechanics::robust::{RobustParams, robust_quality, robust_quality_planar};
use prehensile::mechanics::{Contact, PlanarContact, PlanarQualityParams, QualityParams};

/// erf by Abramowitz & Stegun 7.1.26 (absolute error below 1.5e-7).
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t
            + 0.254_829_592)
            * t
            * (-x * x).exp();
    y.copysign(x)
}

fn tilts_only(samples: usize) -> RobustParams {
    RobustParams {
        samples,
        position_sigma: 0.0,
        orientation_sigma: 3f64.to_radians(),
        friction_spread: 0.0,
        ..RobustParams::default()
    }
}

fn planar_pair() -> [PlanarContact; 2] {
    [
        PlanarContact::new(Point2::new(0.04, 0.0), Vector2::new(-1.0, 0.0)),
        PlanarContact::new(Point2::new(-0.04, 0.0), Vector2::new(1.0, 0.0)),
    ]
}

#[test]
fn planar_pair_under_normal_tilt() {
    // The joining line stays on the x axis; the pair is in force closure iff both normals
    // stay within atan(mu) of it (Nguyen), so P = erf(phi / (sigma sqrt 2))^2.
    let n = 4000;
    for mu in [0.03, 0.05, 0.08] {
        let params = PlanarQualityParams {
            mu,
            torque_scale: 25.0,
            ..PlanarQualityParams::default()
        };
        let r = robust_quality_planar(&planar_pair(), &params, &tilts_only(n)).unwrap();
        let one = erf(mu.atan() / (3f64.to_radians() * 2f64.sqrt()));
        let want = one * one;
        let se = (want * (1.0 - want) / n as f64).sqrt();
        assert!(
            (r.probability - want).abs() < 4.0 * se,
            "mu {mu}: {} vs {want} (se {se})",
            r.probability
        );
        assert!(r.interval[0] <= r.probability && r.probability <= r.interval[1]);
    }
}

#[test]
fn soft_pair_under_normal_tilt_is_bracketed_by_the_cones() {
    // In 3-D the tilt is Rayleigh(sigma); the linearised cone (m edges) lies between the cones
    // of half-angle atan(mu cos(pi/m)) and atan(mu).
    let n = 3000;
    let mu = 0.05;
    let m = 8;
    let contacts = [
        Contact::new(Point3::new(0.04, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)),
        Contact::new(Point3::new(-0.04, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
    ];
    let params = QualityParams {
        mu,
        edges: m,
        torque_scale: 25.0,
        model: ContactModel::Soft,
        patch_radius: Some(0.005),
        ..QualityParams::default()
    };
    let r = robust_quality(&contacts, &params, &tilts_only(n)).unwrap();
    let sigma = 3f64.to_radians();
    let rayleigh = |phi: f64| 1.0 - (-phi * phi / (2.0 * sigma * sigma)).exp();
    let lo = rayleigh((mu * (std::f64::consts::PI / m as f64).cos()).atan()).powi(2);
    let hi = rayleigh(mu.atan()).powi(2);
    let se = (hi * (1.0 - lo) / n as f64).sqrt();
    assert!(
        r.probability >= lo - 4.0 * se && r.probability <= hi + 4.0 * se,
        "{} not in [{lo}, {hi}] (se {se})",
        r.probability
    );
}

#[test]
fn no_noise_gives_the_nominal_answer() {
    let quiet = RobustParams {
        samples: 50,
        position_sigma: 0.0,
        orientation_sigma: 0.0,
        friction_spread: 0.0,
        ..RobustParams::default()
    };
    let p = PlanarQualityParams {
        mu: 0.5,
        ..PlanarQualityParams::default()
    };
    let held = robust_quality_planar(&planar_pair(), &p, &quiet).unwrap();
    assert_eq!((held.force_closure, held.probability), (50, 1.0));
    let frictionless = PlanarQualityParams {
        mu: 0.0,
        ..p.clone()
    };
    let lost = robust_quality_planar(&planar_pair(), &frictionless, &quiet).unwrap();
    assert_eq!(lost.probability, 0.0);
}

#[test]
fn same_input_same_figure_and_seeds_matter() {
    let contacts = [
        Contact::new(Point3::new(0.03, 0.0, 0.0), Vector3::new(-1.0, 0.1, 0.0)),
        Contact::new(Point3::new(-0.03, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
    ];
    let params = QualityParams {
        mu: 0.2,
        model: ContactModel::Soft,
        patch_radius: Some(0.004),
        torque_scale: 30.0,
        ..QualityParams::default()
    };
    let robust = RobustParams {
        samples: 300,
        with_epsilon: true,
        ..RobustParams::default()
    };
    let a = robust_quality(&contacts, &params, &robust).unwrap();
    let b = robust_quality(&contacts, &params, &robust).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    assert!(a.probability > 0.0 && a.probability < 1.0, "{a:?}");
    let eps = a.epsilon_mean.unwrap();
    assert!(eps > 0.0 && eps.is_finite());
    let c = robust_quality(
        &contacts,
        &params,
        &RobustParams {
            seed: 1,
            ..robust.clone()
        },
    )
    .unwrap();
    assert_ne!(a.force_closure, c.force_closure);
}

#[test]
fn a_common_rigid_motion_never_changes_force_closure() {
    // Why the noise is per contact: moving every contact together (the reference point
    // staying) maps the wrenches linearly and invertibly.
    let base = [
        Contact::new(Point3::new(0.03, 0.0, 0.0), Vector3::new(-1.0, 0.2, 0.0)),
        Contact::new(Point3::new(-0.03, 0.01, 0.0), Vector3::new(1.0, 0.0, 0.1)),
    ];
    let params = QualityParams {
        mu: 0.3,
        model: ContactModel::Soft,
        patch_radius: Some(0.004),
        torque_scale: 30.0,
        ..QualityParams::default()
    };
    let nominal = force_closure(&base, &params).unwrap();
    for (axis, angle) in [(Vector3::x(), 0.4), (Vector3::new(1.0, 1.0, 0.0), 1.3)] {
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let moved: Vec<Contact> = base
            .iter()
            .map(|c| Contact::new(r * c.point + Vector3::new(0.01, 0.02, -0.03), r * c.normal))
            .collect();
        assert_eq!(force_closure(&moved, &params).unwrap(), nominal);
    }
}
