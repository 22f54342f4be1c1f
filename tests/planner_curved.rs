//! Grips on curved and faceted parts the jaw must take from above (issue 18): the antipodal
//! sampler's lines levelled to the horizontal on a coarsely faceted round part (the trimesh
//! teapot), and antipodal pairs sampled on a part classed as a box when its face pairs give no
//! grip. The random_urdfs parts are planned in the poses
//! the lift benchmark (tools/liftbench) settled them in, where they used to get no grip.

use std::path::{Path, PathBuf};

use prehensile::builtins::registry;
use prehensile::kb::KnowledgeBase;
use prehensile::planner::result::{Grip, Plan, Source};
use prehensile::planner::{Status, plan_file};
use prehensile::problem::LoadOptions;

fn kb() -> KnowledgeBase {
    KnowledgeBase::embedded(&registry()).expect("the shipped knowledge base loads")
}

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A problem written out and planned: the object block's body, the Robotiq-like jaw, a table.
fn plan_text(name: &str, object: &str) -> Plan {
    let dir = std::env::temp_dir().join(format!("prehensile-curved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join(format!("{name}.grasp"));
    std::fs::write(
        &f,
        format!(
            "object {name} {{\n{object}\n}}\n\
             task lift {{ force: low  dexterity: 20%  sensitivity: 20%  acceleration: 1 m/s^2  lift: true }}\n\
             hand robotiq_2f85\nscene table {{ support: plane(z: 0 mm) }}\n"
        ),
    )
    .expect("writes");
    let p = plan_file(&f, &kb(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_file(&f);
    p
}

fn grip(p: &Plan) -> &Grip {
    p.grip
        .as_ref()
        .unwrap_or_else(|| panic!("{}: no grip ({:?})", p.file, p.reason))
}

/// A grip from straight above whose fingertips keep the default 2 mm above the table, with
/// both contacts between the fingertips and the top of the pads.
fn assert_from_above(name: &str, g: &Grip) {
    assert!(g.approach[2] < -0.99, "{name}: approach {:?}", g.approach);
    let h = g.above_support.expect("a support");
    assert!(
        h >= 0.002 - 1e-6,
        "{name}: the hand {} mm above the table",
        h * 1e3
    );
    for c in &g.contacts {
        assert!(c.point[2] >= 0.002 - 1e-6, "{name}: contact {:?}", c.point);
        assert!(
            c.point[2] <= g.position[2] + 0.019 + 1e-6,
            "{name}: contact {:?} above the pad (centre {:?})",
            c.point,
            g.position
        );
    }
}

#[test]
fn random_urdfs_slab_and_crystal_get_grips_from_above() {
    for (name, pose, thin) in [
        // A 21 mm slab with bevelled sides: every face pair tilts the jaw into the table.
        (
            "pb_random_059",
            "rpy(roll: 179.525199269 deg, pitch: -0.452701690 deg, yaw: -90.879624544 deg, at: [0.295806 mm, -0.169606 mm, 10.353409 mm])",
            false,
        ),
        // Classed a box, but its face pairs are convex pieces' inner faces 0.3 mm apart and
        // bevelled sides: only the antipodal sampler finds the 21 mm across.
        (
            "pb_random_454",
            "rpy(roll: 0.271908921 deg, pitch: -0.316856328 deg, yaw: 141.763801860 deg, at: [-0.153273 mm, 0.013856 mm, 10.895572 mm])",
            true,
        ),
    ] {
        let mesh = path(&format!("tests/data/liftbench/{name}.obj"));
        let p = plan_text(
            name,
            &format!(
                "  mesh \"{}\"\n  scale 10 mm\n  pose {pose}\n  mass 100 g\n  material plastic",
                mesh.display()
            ),
        );
        assert_eq!(p.status, Status::Ok, "{name}: {:?}", p.reason);
        let g = grip(&p);
        assert_from_above(name, g);
        assert!(g.width <= 0.085, "{name}: width {}", g.width);
        let fell_back = p
            .notes
            .iter()
            .any(|n| n.contains("antipodal pairs were sampled"));
        assert_eq!(fell_back, thin, "{name}: notes {:?}", p.notes);
    }
}

#[test]
fn the_trimesh_teapot_is_pinched_from_above_across_its_body() {
    let mesh = path("../shared/data/meshes/reference/trimesh_teapot.stl");
    if !mesh.exists() {
        eprintln!("skipped: the trimesh teapot (../shared/data/meshes/reference) is absent");
        return;
    }
    // As the lift benchmark settled it (upright, turned about z).
    let p = plan_text(
        "teapot",
        &format!(
            "  mesh \"{}\"\n  scale 1 mm\n  pose rpy(roll: 0.004840258 deg, pitch: 0.000609776 deg, yaw: 160.886918675 deg, at: [0.937999 mm, -0.326327 mm, -0.868856 mm])\n  mass 55.1 g\n  material ceramic",
            mesh.display()
        ),
    );
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let g = grip(&p);
    assert_eq!(g.source, Source::Antipodal);
    assert_from_above("teapot", g);
    assert!(g.closing[2].abs() < 1e-9, "closing {:?}", g.closing);
    // The body is 39 mm across its narrow side; the spout and handle lie along its long one.
    assert!((0.030..=0.045).contains(&g.width), "width {}", g.width);
}
