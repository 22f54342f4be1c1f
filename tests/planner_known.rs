//! The planner on problems with known answers (issue 5): a box across its smallest extent
//! through its centre of mass, a cylinder across its diameter, a cube corner refused at mu 0.5
//! for the friction cone, a wall removing the approaches from its side, the grip force in
//! proportion to the mass (DOMAIN.md's 23.62 N), three contacts on a ball, a non-prehensile
//! push, an object without geometry, and the vendored pybullet meshes.

use std::path::{Path, PathBuf};

use prehensile::builtins::registry;
use prehensile::kb::KnowledgeBase;
use prehensile::planner::result::{Grip, Plan, Source};
use prehensile::planner::{Reason, Status, plan_file};
use prehensile::problem::LoadOptions;

fn kb() -> KnowledgeBase {
    KnowledgeBase::embedded(&registry()).expect("the shipped knowledge base loads")
}

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn plan_of(rel: &str) -> Plan {
    plan_file(&path(rel), &kb(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn grip(p: &Plan) -> &Grip {
    p.grip
        .as_ref()
        .unwrap_or_else(|| panic!("{}: no grip ({:?})", p.file, p.reason))
}

fn count(p: &Plan, r: Reason) -> usize {
    p.rejected
        .by_reason
        .iter()
        .find(|c| c.reason == r)
        .map_or(0, |c| c.count)
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn a_box_is_gripped_across_its_smallest_extent_through_its_centre_of_mass() {
    // 40 x 70 x 120 mm standing on the table: the 40 mm pair, closing along x, g at the centre
    // of mass (0, 0, 60 mm).
    let p = plan_of("tests/data/planner/block_1kg.grasp");
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let g = grip(&p);
    assert_eq!(g.source, Source::FacePair);
    assert!((g.width - 0.04).abs() < 1e-9, "width {}", g.width);
    assert!(g.closing[0].abs() > 1.0 - 1e-9, "closing {:?}", g.closing);
    for (x, want) in g.position.iter().zip([0.0, 0.0, 0.06]) {
        assert!((x - want).abs() < 1e-9, "g {:?}", g.position);
    }
    assert!(g.com_distance < 1e-9);
    // The orientation turns the gripper's x onto v_o and its z onto v_a.
    let turn = |v: [f64; 3]| {
        let [x, y, z, w] = g.orientation;
        let q = [x, y, z];
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let t = cross(q, v).map(|c| 2.0 * c);
        let u = cross(q, t);
        [
            v[0] + w * t[0] + u[0],
            v[1] + w * t[1] + u[1],
            v[2] + w * t[2] + u[2],
        ]
    };
    let (ex, ez) = (turn([1.0, 0.0, 0.0]), turn([0.0, 0.0, 1.0]));
    for k in 0..3 {
        assert!((ex[k] - g.closing[k]).abs() < 1e-9 && (ez[k] - g.approach[k]).abs() < 1e-9);
    }
    // The approach is perpendicular to the closing direction, both unit vectors.
    assert!(dot(&g.approach, &g.closing).abs() < 1e-9);
    assert!((dot(&g.approach, &g.approach) - 1.0).abs() < 1e-9);
    // The contacts lie on the two 40 mm-apart faces with inward normals along the closing line.
    let [a, b] = [&g.contacts[0], &g.contacts[1]];
    assert!((a.point[0] + 0.02).abs() < 1e-9 && (b.point[0] - 0.02).abs() < 1e-9);
    assert!((dot(&a.normal, &g.closing) - 1.0).abs() < 1e-9);
    assert!((dot(&b.normal, &g.closing) + 1.0).abs() < 1e-9);
    let m = p.margins.as_ref().expect("margins");
    assert!(m.force_closure && m.rank == 6 && m.epsilon_l1 > 0.0);
    // The 120 mm pair is wider than the 85 mm opening.
    assert_eq!(count(&p, Reason::TooWide), 1);
}

#[test]
fn grip_force_follows_domain_values_and_grows_with_the_mass() {
    // DOMAIN.md 4: m = 1 kg, mu = 0.5, two jaws, 2 m/s^2, safety factor 2: 23.62 N per jaw.
    let one = plan_of("tests/data/planner/block_1kg.grasp");
    let two = plan_of("tests/data/planner/block_2kg.grasp");
    let (f1, f2) = (grip(&one).force, grip(&two).force);
    assert!((f1 - 23.62).abs() < 1e-9, "{f1}");
    assert!((f2 / f1 - 2.0).abs() < 1e-12, "{f1} {f2}");
    let t = one
        .margins
        .as_ref()
        .and_then(|m| m.translational.as_ref())
        .expect("translational margin");
    assert_eq!(t.check.faces, 2);
    assert!((t.check.mu - 0.5).abs() < 1e-12);
    assert!((t.check.load.safety - 2.0).abs() < 1e-12);
    assert!((t.safety_achieved.unwrap_or(0.0) - 2.0).abs() < 1e-9);
    // The same grip, only squeezed harder.
    assert_eq!(grip(&one).position, grip(&two).position);
    assert_eq!(grip(&one).closing, grip(&two).closing);
    assert_eq!(one.moveit.as_ref().map(|m| m.max_contact_force), Some(f1));
}

#[test]
fn a_cylinder_is_gripped_across_its_diameter() {
    let p = plan_of("tests/data/planner/cylinder.grasp");
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let g = grip(&p);
    assert_eq!(g.source, Source::Antipodal);
    assert!((g.width - 0.05).abs() < 1e-6, "width {}", g.width);
    // Across the axis (z): horizontal closing through the axis.
    assert!(g.closing[2].abs() < 1e-6, "closing {:?}", g.closing);
    let off_axis = (g.position[0].powi(2) + g.position[1].powi(2)).sqrt();
    assert!(off_axis < 1e-4, "g {:?}", g.position);
    // Near the centre of mass (60 mm up), within the sampling of the surface.
    assert!((g.position[2] - 0.06).abs() < 0.01, "g {:?}", g.position);
    // The caps are 120 mm apart: too wide.
    assert_eq!(count(&p, Reason::TooWide), 1);
}

#[test]
fn a_cube_corner_is_not_a_two_finger_grip_at_mu_one_half() {
    // Faces of a cube corner meet at 90 deg or at 54.7 deg (the slanted face), both above
    // 2 atan(0.5) = 53.13 deg.
    let p = plan_of("tests/data/planner/corner_mu05.grasp");
    assert_eq!(p.status, Status::NoGrasp);
    assert!(p.grip.is_none() && p.moveit.is_none() && p.alternatives.is_empty());
    // The three pairs at 54.7 deg (perpendicular faces are not counted below mu = 1).
    assert_eq!(count(&p, Reason::FrictionCone), 3, "{:?}", p.rejected);
    assert_eq!(p.candidates.face_pairs, 0);
    assert_eq!(p.candidates.antipodal_pairs, 0);
    let r = p.reason.as_deref().unwrap_or("");
    assert!(r.contains("friction_cone"), "{r}");
    let ex = &p.rejected.by_reason[0];
    assert_eq!(ex.reason, Reason::FrictionCone);
    let d = &ex.example.detail;
    assert!(d.contains("53.1 deg"), "{d}");
    assert!(d.contains("54.7 deg"), "{d}");
    // At mu = 1 (2 atan 1 = 90 deg) the same faces pass the friction test, the perpendicular
    // ones at its boundary.
    let q = plan_of("tests/data/planner/corner_mu1.grasp");
    assert_eq!(count(&q, Reason::FrictionCone), 0);
    assert_eq!(q.candidates.face_pairs, 6);
}

#[test]
fn a_wall_on_one_side_removes_those_approaches() {
    let walled = plan_of("examples/box_wall.grasp");
    assert_eq!(walled.status, Status::Ok, "{:?}", walled.reason);
    // The wall stands at x = +55..65 mm: no grip comes from that side (v_a pointing to -x).
    let grips: Vec<&Grip> = std::iter::once(grip(&walled))
        .chain(walled.alternatives.iter().map(|a| &a.grip))
        .collect();
    for g in &grips {
        assert!(
            g.approach[0] > -0.5,
            "approach from the wall's side: {:?}",
            g.approach
        );
    }
    let blocked = walled
        .rejected
        .by_reason
        .iter()
        .find(|r| r.reason == Reason::ApproachBlockedObstacle)
        .expect("the wall blocks some approaches");
    assert!(blocked.example.detail.contains("obstacle wall"));
    assert!(blocked.example.approach.is_some_and(|a| a[0] < -0.5));
    // The same box with no wall: nothing is blocked by an obstacle.
    let text = std::fs::read_to_string(path("examples/box_wall.grasp")).expect("reads");
    let dir = std::env::temp_dir().join(format!("prehensile-wall-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let open = dir.join("box_no_wall.grasp");
    let no_wall: String = text
        .lines()
        .filter(|l| !l.contains("obstacle wall"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&open, no_wall).expect("writes");
    let free = plan_file(&open, &kb(), &LoadOptions::default()).expect("plans");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(free.status, Status::Ok);
    assert_eq!(count(&free, Reason::ApproachBlockedObstacle), 0);
}

#[test]
fn a_ball_in_a_three_finger_hand_gets_three_contacts_in_force_closure() {
    let p = plan_of("examples/ball.grasp");
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let gt = p.grasp_type.as_ref().expect("grasp type");
    assert_eq!(gt.realisation.kind, "three_contact");
    let g = grip(&p);
    assert_eq!(g.source, Source::Triple);
    assert_eq!(g.contacts.len(), 3);
    // On the sphere's surface (radius 32.5 mm, centre 32.5 mm up), normals towards the centre.
    let c = [0.0, 0.0, 0.0325];
    for k in &g.contacts {
        let d = [k.point[0] - c[0], k.point[1] - c[1], k.point[2] - c[2]];
        let r = dot(&d, &d).sqrt();
        assert!((r - 0.0325).abs() < 1e-6, "{:?}", k.point);
        assert!(dot(&d, &k.normal) / r < -1.0 + 1e-6);
    }
    let m = p.margins.as_ref().expect("margins");
    assert!(m.force_closure && m.epsilon_l1 > 0.0);
    // The least finger force that holds m g S (58 g, S = 2) in the exact cones.
    assert!(g.force > 0.0 && g.force < g.force_limit);
}

#[test]
fn a_push_is_planned_as_a_non_prehensile_hold() {
    let p = plan_of("tests/data/planner/push.grasp");
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let gt = p.grasp_type.as_ref().expect("grasp type");
    assert_eq!(gt.number, Some(15));
    assert_eq!(gt.realisation.kind, "non_prehensile");
    assert!(p.grip.is_none());
    let np = p.non_prehensile.as_ref().expect("non-prehensile section");
    assert_eq!(np.mode, "push");
    // 0.5 (assumed support friction) x 12 kg x 9.81 x safety factor.
    let s = p.settings.safety_factor;
    assert!(
        (np.force - 0.5 * 12.0 * 9.81 * s).abs() < 1e-9,
        "{}",
        np.force
    );
    assert_eq!(p.phases.len(), 4);
}

#[test]
fn an_object_without_geometry_is_no_grasp_with_the_reason() {
    let p = plan_of("tests/data/planner/facts_only.grasp");
    assert_eq!(p.status, Status::NoGrasp);
    assert!(p.grasp_type.is_some());
    assert!(p.reason.as_deref().unwrap_or("").contains("no geometry"));
}

#[test]
fn a_wrap_approximated_by_a_jaw_raises_the_force_and_says_so() {
    // The upright can: the rules choose a wrap, the jaw forms it with two faces.
    let p = plan_of("tests/data/planner/cylinder.grasp");
    let gt = p.grasp_type.as_ref().expect("grasp type");
    assert_eq!(gt.realisation.engine, "approximated");
    assert!((gt.realisation.force_factor - 1.5).abs() < 1e-12);
    assert!(
        gt.realisation
            .note
            .as_deref()
            .unwrap_or("")
            .contains("no palm contact")
    );
    let t = p
        .margins
        .as_ref()
        .and_then(|m| m.translational.as_ref())
        .expect("translational");
    assert!((t.check.load.safety - 1.5 * 2.0).abs() < 1e-12);
}

#[test]
fn the_four_phases_follow_the_seed() {
    let p = plan_of("examples/mug.grasp");
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let names: Vec<String> = p
        .phases
        .iter()
        .map(|ph| {
            serde_json::to_value(ph)
                .ok()
                .and_then(|v| v["phase"].as_str().map(str::to_string))
                .unwrap_or_default()
        })
        .collect();
    assert_eq!(
        names,
        ["approach", "initial_touch", "initial_grab", "stable_grasp"]
    );
    // The approach starts a standoff behind g along -v_a.
    let g = grip(&p);
    let v = serde_json::to_value(&p.phases[0]).expect("serialises");
    let pre: Vec<f64> = v["pre_grasp_position"]
        .as_array()
        .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
        .unwrap_or_default();
    let s = p.settings.standoff;
    assert_eq!(pre.len(), 3);
    for ((p, x), a) in pre.iter().zip(g.position).zip(g.approach) {
        assert!((p - (x - s * a)).abs() < 1e-9);
    }
    // The initial grab carries the force-angle curve with its stable window.
    let grab = serde_json::to_value(&p.phases[2]).expect("serialises");
    assert!(
        grab["curve"]["samples"]
            .as_array()
            .is_some_and(|a| a.len() == 37)
    );
    assert!(grab["curve"]["stable_window"].is_array());
}

#[test]
fn vendored_pybullet_meshes_plan_without_panics() {
    for (f, expect_ok) in [
        ("domino", true),
        ("jenga", true),
        ("pbmug", true),
        ("lego", true),
        ("teddy", true),
    ] {
        let p = plan_of(&format!("tests/data/planner/{f}.grasp"));
        assert_eq!(p.status == Status::Ok, expect_ok, "{f}: {:?}", p.reason);
        let g = grip(&p);
        assert!(g.width <= 0.085 + 1e-9 && g.force <= g.force_limit, "{f}");
        // Resting on the table, every grip keeps its fingertips 2 mm above it.
        let h = g.above_support.expect("a table");
        assert!(h >= 0.002 - 1e-6, "{f}: {} mm", h * 1e3);
    }
    // The lego brick (23 mm high, lower than the 38 mm pad) is pinched from above by the
    // fingertips, which stop at the clearance.
    let lego = plan_of("tests/data/planner/lego.grasp");
    let l = grip(&lego);
    assert!(l.approach[2] < -0.99, "{:?}", l.approach);
    assert_fingertips_above_the_table(l, 0.002);
    // The domino (25.4 x 6.35 x 50.8 mm) rests on its large face, 6.35 mm high: a fingertip
    // pinch from above across its 25.4 mm width, the fingertips 2 mm above the table, the patch
    // the 4.35 mm of the pad that meets its sides.
    let d = plan_of("tests/data/planner/domino.grasp");
    let g = grip(&d);
    assert!((g.width - 0.0254).abs() < 1e-6, "{}", g.width);
    assert!(g.approach[2] < -0.99, "{:?}", g.approach);
    assert_fingertips_above_the_table(g, 0.002);
    for c in &g.contacts {
        assert!(
            (c.point[2] - 0.5 * (0.002 + 0.00635)).abs() < 1e-6,
            "{:?}",
            c.point
        );
        assert!(
            (c.area - 0.022 * (0.00635 - 0.002)).abs() < 1e-9,
            "{}",
            c.area
        );
    }
}

/// The hand's lowest point stays `clearance` above the support (round-off aside), and the
/// contacts lie between the fingertips and the pads' centre.
fn assert_fingertips_above_the_table(g: &Grip, clearance: f64) {
    let h = g.above_support.expect("a support");
    assert!(
        (h - clearance).abs() < 1e-6,
        "the hand {} mm above the table",
        h * 1e3
    );
    for c in &g.contacts {
        assert!(c.point[2] >= clearance - 1e-9, "{:?}", c.point);
    }
}

/// A problem written out and planned: an object block's body, the Robotiq-like jaw, a table.
fn plan_text(name: &str, object: &str) -> Plan {
    let dir = std::env::temp_dir().join(format!("prehensile-known-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join(format!("{name}.grasp"));
    std::fs::write(
        &f,
        format!(
            "object {name} {{\n{object}\n}}\n\
             task lift {{ force: low  dexterity: 20%  sensitivity: 20% }}\n\
             hand robotiq_2f85\nscene table {{ support: plane(z: 0 mm) }}\n"
        ),
    )
    .expect("writes");
    let p = plan_file(&f, &kb(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_file(&f);
    p
}

#[test]
fn a_low_block_is_gripped_from_above_with_the_fingertips_clear_of_the_table() {
    // 60 x 40 x 25 mm on the table (issue 18: "the palm reaches 25.0 mm below the support").
    // Centred on the centre of mass, the 38 mm pad would go 6.5 mm into the table: it stops
    // 2 mm above it instead, the patch is the 23 mm of the pad on the sides, g its centre.
    let p = plan_text(
        "block",
        "  shape box(size: [60 mm, 40 mm, 25 mm])\n  mass 100 g\n  material plastic",
    );
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let g = grip(&p);
    assert!(g.approach[2] < -1.0 + 1e-9, "{:?}", g.approach);
    // Across the narrower horizontal side, through the centre of mass.
    assert!((g.width - 0.04).abs() < 1e-9, "{}", g.width);
    assert!(g.closing[1].abs() > 1.0 - 1e-9, "{:?}", g.closing);
    assert_fingertips_above_the_table(g, 0.002);
    let want = [0.0, 0.0, 0.5 * (0.002 + 0.025)];
    for (x, w) in g.contact_centre.iter().zip(want) {
        assert!((x - w).abs() < 1e-9, "g {:?}", g.contact_centre);
    }
    // The pads' centre is half a pad above the fingertips.
    assert!(
        (g.position[2] - (0.002 + 0.019)).abs() < 1e-9,
        "{:?}",
        g.position
    );
    for c in &g.contacts {
        assert!((c.area - 0.022 * 0.023).abs() < 1e-9, "{}", c.area);
    }
    assert!(!g.pad_inside_face);
}

#[test]
fn parts_lying_flat_get_fingertip_pinches_not_rejections() {
    // A 20 mm-thick part lying flat, and a box and a cylinder laid down with a pose.
    for (name, body, thickness) in [
        (
            "flat",
            "  shape box(size: [50 mm, 40 mm, 20 mm])\n  mass 80 g\n  material plastic",
            0.02,
        ),
        (
            "laid_box",
            "  shape box(size: [20 mm, 30 mm, 70 mm])\n  mass 60 g\n  material plastic\n  pose rpy(pitch: 90 deg)",
            0.02,
        ),
        (
            "laid_can",
            "  shape cylinder(diameter: 30 mm, length: 60 mm)\n  mass 60 g\n  material plastic\n  pose rpy(pitch: 90 deg)",
            0.03,
        ),
    ] {
        let p = plan_text(name, body);
        assert_eq!(p.status, Status::Ok, "{name}: {:?}", p.reason);
        let g = grip(&p);
        assert!(g.approach[2] < -0.99, "{name}: {:?}", g.approach);
        assert_fingertips_above_the_table(g, 0.002);
        // The squeeze acts within the part's height, near its centre of mass.
        assert!(
            g.contact_centre[2] < thickness,
            "{name}: {:?}",
            g.contact_centre
        );
        assert!(
            g.com_distance < 0.5 * thickness,
            "{name}: {}",
            g.com_distance
        );
    }
}

#[test]
fn the_ycb_cracker_box_standing_is_gripped_from_above_across_its_thickness() {
    let mesh = path("../shared/data/meshes/reference/ycb_CrackerBox.obj");
    if !mesh.exists() {
        eprintln!("skipped: the YCB cracker box (../shared/data/meshes/reference) is absent");
        return;
    };
    let dir = std::env::temp_dir().join(format!("prehensile-ycb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join("cracker.grasp");
    std::fs::write(
        &f,
        format!(
            "object cracker {{\n  mesh \"{}\"\n  scale 1 m\n  mass 450 g\n  material paper\n  pose as_given\n}}\n\
             task lift {{ force: low  dexterity: 20%  sensitivity: 20% }}\n\
             hand robotiq_2f85\nscene table {{ support: plane(z: 0 mm) }}\n",
            mesh.display()
        ),
    )
    .expect("writes");
    let p = plan_file(&f, &kb(), &LoadOptions::default()).expect("plans");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    // MANIFEST: 71.7 x 164 x 213.5 mm; only the thickness fits the 85 mm opening. The scanned
    // sides lean by a few degrees, so the width through the chosen faces is 60-72 mm.
    let g = grip(&p);
    assert!((0.058..0.0725).contains(&g.width), "{}", g.width);
    assert!(g.closing[0].abs() > 0.95, "{:?}", g.closing);
    // Standing as the file has it (213.5 mm tall), it is taken from above, near the top: the
    // palm clears the top and the centre of mass hangs below the pads, so gravity has little
    // lever about the grip (issue 18: the side grip 41 mm off the centre of mass needed 44 N).
    assert!(g.approach[2] < -0.99, "{:?}", g.approach);
    let com = p.object.centre_of_mass;
    let dh = (g.contact_centre[0] - com[0]).hypot(g.contact_centre[1] - com[1]);
    assert!(dh < 0.03, "{dh}");
    assert!(g.force < 30.0, "{}", g.force);
    assert!(g.above_support.is_some_and(|h| h > 0.1));
}

/// A copy of a shipped test problem with `pose ...` added to its object block, planned.
fn plan_posed(rel: &str, after: &str, pose: &str) -> Plan {
    let text = std::fs::read_to_string(path(rel)).expect("test problem");
    assert!(text.contains(after), "{rel} has no `{after}`");
    let posed = text.replacen(after, &format!("{after}\n  pose {pose}"), 1);
    let dir = std::env::temp_dir().join(format!("prehensile-pose-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let name: String = pose.chars().filter(char::is_ascii_alphanumeric).collect();
    let file = dir.join(format!("{name}.grasp"));
    std::fs::write(&file, posed).expect("write problem");
    let p = plan_file(&file, &kb(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_file(&file);
    p
}

#[test]
fn a_pose_turns_the_grip_with_the_object_and_keeps_its_mechanics() {
    let upright = plan_of("tests/data/planner/block_1kg.grasp");
    let turned = plan_posed(
        "tests/data/planner/block_1kg.grasp",
        "material metal",
        "rpy(yaw: 90 deg)",
    );
    let moved = plan_posed(
        "tests/data/planner/block_1kg.grasp",
        "material metal",
        "rpy(yaw: 90 deg, at: [100 mm, -20 mm, 0 mm])",
    );
    let (u, t, m) = (grip(&upright), grip(&turned), grip(&moved));
    // Turned a quarter about z, the 40 mm pair closes along y.
    assert!(t.closing[1].abs() > 1.0 - 1e-9, "closing {:?}", t.closing);
    assert!((t.width - u.width).abs() < 1e-9);
    assert!((t.force - u.force).abs() < 1e-9 * u.force);
    for (x, want) in m.position.iter().zip([0.1, -0.02, 0.06]) {
        assert!((x - want).abs() < 1e-9, "g {:?}", m.position);
    }
    // Laid on its side (roll 90 deg): 70 mm tall now, still the 40 mm pair, g at half height.
    let laid = plan_posed(
        "tests/data/planner/block_1kg.grasp",
        "material metal",
        "rpy(roll: 90 deg)",
    );
    let l = grip(&laid);
    assert!((l.width - 0.04).abs() < 1e-9, "width {}", l.width);
    assert!((l.position[2] - 0.035).abs() < 1e-9, "g {:?}", l.position);
}

#[test]
fn a_cylinder_laid_down_keeps_its_caps_as_faces() {
    // Standing, the caps are horizontal and 120 mm apart (too wide); laid along x they are still
    // true faces, found in the turned frame: the same one too-wide pair, not a lost one.
    let laid = plan_posed(
        "tests/data/planner/cylinder.grasp",
        "length: 120 mm)",
        "rpy(pitch: 90 deg)",
    );
    assert_eq!(laid.status, Status::Ok, "{:?}", laid.reason);
    assert_eq!(count(&laid, Reason::TooWide), 1);
    let g = grip(&laid);
    assert!((g.width - 0.05).abs() < 1e-6, "width {}", g.width);
    // Across the axis, which now lies along x.
    assert!(g.closing[0].abs() < 1e-6, "closing {:?}", g.closing);
}

#[test]
fn a_prism_two_fingers_cannot_hold_gets_a_third_finger_on_its_third_face() {
    // Equilateral prism on its end, mu 0.5: side faces meet at 60 deg > 2 atan(0.5) = 53.1 deg.
    let p = plan_of("tests/data/planner/prism_mu05.grasp");
    assert_eq!(p.status, Status::NoGrasp);
    assert!(count(&p, Reason::FrictionCone) >= 3);
    let t = p
        .third_finger
        .as_ref()
        .unwrap_or_else(|| panic!("no third-finger advice: {:?}", p.reason));
    assert!((t.psi.to_degrees() - 60.0).abs() < 1e-6, "psi {}", t.psi);
    assert!(
        (t.needed_mu - (30f64.to_radians()).tan()).abs() < 1e-7,
        "{}",
        t.needed_mu
    );
    // The plane of the question is horizontal (the faces' normals are), the fingers are on two
    // side faces at mid height, and the squeeze bisects their normals.
    assert!(t.plane_normal[2].abs() > 1.0 - 1e-7, "{:?}", t.plane_normal);
    let r3 = 3f64.sqrt();
    // The three side faces: y = 0, the face through (50, 0) and (25, 25 r3), the face through
    // (0, 0) and (25, 25 r3); inward normals and a point of each (m).
    let faces: [([f64; 2], [f64; 2]); 3] = [
        ([0.0, 1.0], [0.025, 0.0]),
        ([-r3 / 2.0, -0.5], [0.05, 0.0]),
        ([r3 / 2.0, -0.5], [0.0, 0.0]),
    ];
    let on = |p: &[f64; 3], f: &([f64; 2], [f64; 2])| {
        ((p[0] - f.1[0]) * f.0[0] + (p[1] - f.1[1]) * f.0[1]).abs() < 1e-7
    };
    let face_of = |p: &[f64; 3]| faces.iter().position(|f| on(p, f));
    let (a, b) = (face_of(&t.contacts[0]), face_of(&t.contacts[1]));
    assert!(a.is_some() && b.is_some() && a != b, "{:?}", t.contacts);
    for c in &t.contacts {
        assert!((c[2] - 0.04).abs() < 1e-7, "mid height: {c:?}");
    }
    // The best third finger is on the remaining face, pushing along its inward normal's cone.
    let third = face_of(&t.best.point);
    assert!(third.is_some() && third != a && third != b, "{:?}", t.best);
    let n = faces[third.unwrap_or(0)].0;
    // The mesh's coordinates come in single precision.
    assert!((t.best.normal[0] - n[0]).abs() < 1e-6 && (t.best.normal[1] - n[1]).abs() < 1e-6);
    let phi = 0.5f64.atan();
    let [lo, hi] = t.best.direction_from_normal;
    assert!(
        -phi - 1e-9 <= lo && lo <= hi && hi <= phi + 1e-9,
        "{lo} {hi}"
    );
    assert!(t.best.magnitude_min > 0.0);
    assert!(t.feasible >= 1 && t.feasible <= t.candidates);
    // Where two fingers hold, or where the only third-finger places are on the support, there is
    // no advice.
    assert!(
        plan_of("tests/data/planner/block_1kg.grasp")
            .third_finger
            .is_none()
    );
    assert!(
        plan_of("tests/data/planner/corner_mu05.grasp")
            .third_finger
            .is_none()
    );
}

#[test]
fn a_rule_sets_the_support_clearance_and_the_fingertips_keep_it() {
    // The shipped knowledge base and one more rule: 5 mm above the table instead of 2.
    let mut sources = prehensile::kb::embedded_sources();
    sources.push((
        "rules/clearance.rules".to_string(),
        "rule clear_table\n  \"test: keep the fingertips 5 mm above the table.\"\nwhen\n  object.mass > 0 g\nthen\n  set planner.support_clearance = 5 mm\nend\n"
            .to_string(),
    ));
    let kb = KnowledgeBase::from_sources(sources, &registry()).expect("the rule checks");
    let dir = std::env::temp_dir().join(format!("prehensile-clearance-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join("block.grasp");
    std::fs::write(
        &f,
        "object block {\n  shape box(size: [60 mm, 40 mm, 25 mm])\n  mass 100 g\n  material plastic\n}\n\
         task lift { force: low  dexterity: 20%  sensitivity: 20% }\n\
         hand robotiq_2f85\nscene table { support: plane(z: 0 mm) }\n",
    )
    .expect("writes");
    let p = plan_file(&f, &kb, &LoadOptions::default()).expect("plans");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(p.status, Status::Ok, "{:?}", p.reason);
    let g = grip(&p);
    assert_fingertips_above_the_table(g, 0.005);
    // The patch is the 20 mm of the pad on the block's 25 mm sides.
    for c in &g.contacts {
        assert!((c.area - 0.022 * 0.020).abs() < 1e-9, "{}", c.area);
    }
    let src = p
        .settings
        .sources
        .iter()
        .find(|s| s.name == "planner.support_clearance")
        .expect("listed");
    assert_eq!(src.value, "5 mm");
    assert_eq!(src.source, "rule clear_table");
}
