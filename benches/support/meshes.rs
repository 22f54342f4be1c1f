//! Inputs the plan and load benches share: a generated 16k-triangle can and a problem around
//! an object.

/// A closed can: `segments` around, `rings` bands up the side, fan caps (2 s (rings + 1)
/// triangles: 256 x 31 gives 16,384).
pub fn can_obj(radius: f64, height: f64, segments: usize, rings: usize) -> String {
    let mut s = String::from("# generated can\n");
    for r in 0..=rings {
        let z = height * r as f64 / rings as f64;
        for k in 0..segments {
            let a = std::f64::consts::TAU * k as f64 / segments as f64;
            s.push_str(&format!(
                "v {} {} {}\n",
                radius * a.cos(),
                radius * a.sin(),
                z
            ));
        }
    }
    let bottom = (rings + 1) * segments + 1;
    s.push_str(&format!("v 0 0 0\nv 0 0 {height}\n"));
    let top = bottom + 1;
    let idx = |r: usize, k: usize| r * segments + (k % segments) + 1;
    for r in 0..rings {
        for k in 0..segments {
            let (a, b, c, d) = (idx(r, k), idx(r, k + 1), idx(r + 1, k + 1), idx(r + 1, k));
            s.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
    }
    for k in 0..segments {
        s.push_str(&format!("f {bottom} {} {}\n", idx(0, k + 1), idx(0, k)));
        s.push_str(&format!(
            "f {top} {} {}\n",
            idx(rings, k),
            idx(rings, k + 1)
        ));
    }
    s
}

/// A carry task for a Robotiq-like jaw on a table, around the `object` block's lines.
pub fn problem_text(object: &str) -> String {
    format!(
        "object part {{\n{object}\n  mass 400 g\n  material plastic\n}}\n\
         task carry {{ force: medium  dexterity: 20%  sensitivity: 20%  acceleration: 1 m/s^2 }}\n\
         hand robotiq_2f85\n\
         scene table {{ support: plane(z: 0 mm) }}\n"
    )
}
