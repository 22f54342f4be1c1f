//! Fearing's three conditions, checked with their figures on grips whose forces are known by
//! hand, and the two force distributions side by side.

use nalgebra::{Point3, Vector3};
use prehensile::mechanics::ContactModel;
use prehensile::mechanics::distribution::{
    DistributionProblem, DistributionStatus, ExternalWrench, ForceContact, Objective,
    squeezed_distribution,
};
use prehensile::mechanics::stability::{GripForces, fearing_checks};

fn pinch(mu: f64) -> DistributionProblem {
    let c = |x: f64| ForceContact {
        point: Point3::new(x, 0.0, 0.0),
        normal: Vector3::new(-x.signum(), 0.0, 0.0),
        mu,
        model: ContactModel::Hard,
        patch_radius: None,
    };
    DistributionProblem {
        contacts: vec![c(0.02), c(-0.02)],
        center: Point3::origin(),
        external: ExternalWrench::weight(1.0),
        max_normal: None,
        objective: Objective::TotalNormal,
    }
}

#[test]
fn a_pinch_squeezed_twice_as_hard_as_needed() {
    // 1 kg, mu 0.5: 9.81 N per finger just holds; at 19.62 N each finger uses half its cone.
    let g = prehensile::units::GRAVITY;
    let checks = fearing_checks(
        &pinch(0.5),
        &GripForces {
            commanded: 2.0 * g,
            limit: 100.0,
            force_closure: true,
            epsilon_l1: 0.1,
        },
    )
    .unwrap();
    let eq = checks.equilibrium.unwrap();
    assert!(
        eq.holds && eq.net_force < 1e-9 && eq.net_moment < 1e-9,
        "{eq:?}"
    );
    let cones = checks.friction_cones.unwrap();
    assert!((cones.utilisation - 0.5).abs() < 1e-9, "{cones:?}");
    assert!((cones.angle_to_edge - (0.5f64.atan() - 0.25f64.atan())).abs() < 1e-9);
    let fc = checks.force_closure;
    assert!((fc.needed - g).abs() < 1e-4, "{fc:?}");
    assert!((fc.reserve.unwrap() - 100.0 / g).abs() < 1e-3);
    assert!(fc.holds);
}

#[test]
fn too_weak_a_squeeze_leaves_the_cones() {
    let g = prehensile::units::GRAVITY;
    let checks = fearing_checks(
        &pinch(0.5),
        &GripForces {
            commanded: 0.5 * g,
            limit: 100.0,
            force_closure: true,
            epsilon_l1: 0.1,
        },
    )
    .unwrap();
    let cones = checks.friction_cones.unwrap();
    assert!((cones.utilisation - 2.0).abs() < 1e-9, "{cones:?}");
    assert!(!cones.holds && cones.angle_to_edge < 0.0);
    // Equilibrium still holds: the forces balance the load, outside their cones.
    assert!(checks.equilibrium.unwrap().holds);
}

#[test]
fn three_fingers_both_distributions_and_their_difference() {
    // Three hard fingers at 120 deg round a vertical 1 kg cylinder: each optimal force is on
    // its cone (the optimum leaves no margin); Kumar & Waldron's pattern squeezes along the
    // joining lines, so it needs at least as much.
    let contacts = (0..3)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 3.0;
            ForceContact {
                point: Point3::new(0.03 * t.cos(), 0.03 * t.sin(), 0.0),
                normal: Vector3::new(-t.cos(), -t.sin(), 0.0),
                mu: 0.5,
                model: ContactModel::Hard,
                patch_radius: None,
            }
        })
        .collect();
    let problem = DistributionProblem {
        contacts,
        center: Point3::origin(),
        external: ExternalWrench::weight(1.0),
        max_normal: None,
        objective: Objective::TotalNormal,
    };
    let g = prehensile::units::GRAVITY;
    let checks = fearing_checks(
        &problem,
        &GripForces {
            commanded: 20.0,
            limit: 50.0,
            force_closure: true,
            epsilon_l1: 0.2,
        },
    )
    .unwrap();
    let d = &checks.distributions;
    assert_eq!(d.optimal.status, DistributionStatus::Solved);
    assert_eq!(d.fast.status, DistributionStatus::Solved);
    // Symmetric: each finger carries g / 3 of friction, so needs 2 g / 3 of normal force.
    for f in &d.optimal.forces {
        assert!((f.normal - 2.0 * g / 3.0).abs() < 1e-4, "{f:?}");
    }
    let rel = d.relative_gap.unwrap();
    assert!(rel > -1e-6, "{rel}");
    assert!((d.fast.total_normal - d.optimal.total_normal * (1.0 + rel)).abs() < 1e-9);
    // Commanded at 20 N per finger: the normal forces add to 60 N.
    assert!((checks.commanded.total_normal - 60.0).abs() < 1e-9);
    assert!(checks.equilibrium.unwrap().holds);
    let cones = checks.friction_cones.unwrap();
    assert!(cones.holds && cones.margin > 0.0);
    assert!((checks.force_closure.reserve.unwrap() - 50.0 / (2.0 * g / 3.0)).abs() < 1e-3);
}

#[test]
fn a_squeeze_that_cannot_press_is_infeasible() {
    // Two contacts whose joining line is perpendicular to both normals: squeezing adds no
    // normal force, so no squeeze reaches the commanded total.
    let c = |x: f64| ForceContact {
        point: Point3::new(x, 0.0, 0.0),
        normal: Vector3::new(0.0, 1.0, 0.0),
        mu: 0.5,
        model: ContactModel::Hard,
        patch_radius: None,
    };
    let problem = DistributionProblem {
        contacts: vec![c(0.02), c(-0.02)],
        center: Point3::origin(),
        external: ExternalWrench::weight(0.1),
        max_normal: None,
        objective: Objective::TotalNormal,
    };
    let d = squeezed_distribution(&problem, 10.0).unwrap();
    assert_eq!(d.status, DistributionStatus::Infeasible);
    assert!(squeezed_distribution(&problem, -1.0).is_err());
}
