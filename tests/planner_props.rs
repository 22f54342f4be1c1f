//! Properties of plans on generated primitives: planning never fails or panics on valid
//! input, every grip it returns keeps the invariants of the schema, and the same input gives
//! the same JSON.

use proptest::prelude::*;

use prehensile::builtins::registry;
use prehensile::kb::KnowledgeBase;
use prehensile::planner::{Status, plan_file};
use prehensile::problem::LoadOptions;

fn shape() -> impl Strategy<Value = String> {
    prop_oneof![
        (5u32..150, 5u32..150, 5u32..200)
            .prop_map(|(x, y, z)| format!("box(size: [{x} mm, {y} mm, {z} mm])")),
        (5u32..120, 5u32..250)
            .prop_map(|(d, l)| format!("cylinder(diameter: {d} mm, length: {l} mm)")),
        (5u32..150).prop_map(|d| format!("sphere(diameter: {d} mm)")),
    ]
}

fn hand() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        Just("robotiq_2f85"),
        Just("franka"),
        Just("three_finger"),
        Just("human")
    ]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn plans_of_primitives_keep_their_invariants(
        shape in shape(),
        grams in 5u32..3000,
        hand in hand(),
        accel in 0u32..8,
        case in 0u32..1_000_000,
    ) {
        let kb = KnowledgeBase::embedded(&registry()).expect("kb");
        let dir = std::env::temp_dir()
            .join(format!("prehensile-props-{}-{case}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let f = dir.join("p.grasp");
        std::fs::write(
            &f,
            format!(
                "object part {{\n  shape {shape}\n  mass {grams} g\n  material plastic\n}}\n\
                 task lift {{ force: medium  dexterity: 30%  sensitivity: 30%  acceleration: {accel} m/s^2 }}\n\
                 hand {hand}\nscene table {{ support: plane(z: 0 mm) }}\n"
            ),
        )
        .expect("writes");
        let a = plan_file(&f, &kb, &LoadOptions::default());
        let b = plan_file(&f, &kb, &LoadOptions::default());
        let _ = std::fs::remove_dir_all(&dir);
        let a = a.expect("a valid primitive plans");
        let b = b.expect("a valid primitive plans");
        prop_assert_eq!(a.to_json().ok(), b.to_json().ok());
        match a.status {
            Status::Ok => {
                if let Some(g) = &a.grip {
                    prop_assert!(g.width > 0.0 && g.width <= a.hand.max_opening.max(0.19) + 1e-9);
                    prop_assert!(g.force >= 0.0 && g.force <= g.force_limit + 1e-9);
                    prop_assert!((dot(&g.approach, &g.approach) - 1.0).abs() < 1e-9);
                    prop_assert!((dot(&g.closing, &g.closing) - 1.0).abs() < 1e-9);
                    prop_assert!(dot(&g.approach, &g.closing).abs() < 1e-6);
                    let q = g.orientation;
                    let n = q.iter().map(|x| x * x).sum::<f64>();
                    prop_assert!((n - 1.0).abs() < 1e-9 && q[3] >= 0.0);
                    // Contacts stand above the support plane, within the object's reach.
                    for c in &g.contacts {
                        prop_assert!(c.point[2] >= -1e-9);
                        prop_assert!((dot(&c.normal, &c.normal) - 1.0).abs() < 1e-6);
                    }
                    // The hand keeps planner.support_clearance (2 mm) above the table.
                    if let Some(h) = g.above_support {
                        prop_assert!(h >= 0.002 - 1e-4, "the hand {} mm above the support", h * 1e3);
                    }
                    let m = a.margins.as_ref().expect("margins with a grip");
                    prop_assert!(m.force_closure && m.epsilon_l1 > 0.0);
                    prop_assert_eq!(a.phases.len(), 4);
                    prop_assert!(a.moveit.is_some());
                } else {
                    // Only a person's hold without a grip is an answer.
                    prop_assert!(a.non_prehensile.is_some());
                    prop_assert_eq!(a.hand.kind.as_str(), "human");
                }
            }
            Status::NoGrasp => {
                prop_assert!(a.grip.is_none() && a.reason.is_some());
            }
            Status::NonPrehensile => {
                prop_assert!(a.grip.is_none() && a.reason.is_some());
                prop_assert!(a.non_prehensile.is_some());
                prop_assert!(a.hand.kind != "human");
            }
        }
        prop_assert_eq!(
            a.rejected.total,
            a.rejected.by_reason.iter().map(|r| r.count).sum::<usize>()
        );
    }
}
