//! `prehensile quality`: grasp quality of given contacts, JSON in and JSON out (the format is
//! documented in `prehensile::mechanics::io` and in `--help`).

use std::io::Read;
use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::mechanics::io::evaluate_json;

const FORMAT: &str = "\
INPUT (a grasp object, or a list of them; a list gives a list out):
  {\"contacts\": [{\"point\": [x,y,z], \"normal\": [x,y,z], \"tangent\": [x,y,z]}, ...],
   \"mu\": 0.5, \"edges\": 8, \"torque_scale\": 1.0, \"center\": [0,0,0],
   \"contact\": \"hard\" | \"soft\" | \"frictionless\", \"patch_radius\": 0.005}
  Only \"contacts\" is required; the values shown are the defaults (soft contacts need
  patch_radius, in the units of the points). Normals point INTO the object (they are
  normalised). \"tangent\" is optional. Two-component points and normals make a planar grasp
  (wrenches (fx, fy, tz), exact two-edge cones).

THIRD FINGER (the seed's figures 8-9; planar two-contact grasps only):
  add \"third_finger\": {\"candidates\": [{\"point\": [x,y], \"normal\": [x,y]}, ...],
                       \"mu\": <the grasp's mu>, \"external\": {\"force\": [fx,fy], \"torque\": t}}
  and the answer gains \"third_finger\": squeeze_holds, feasible_locations (the candidates where
  a third push restores equilibrium with every force in its cone) and, per candidate,
  direction_range and direction_from_normal (rad), magnitude_min and magnitude_max, unbounded,
  and the polygon of working forces (region), all relative to the squeeze of the pair (1).

CONVENTIONS:
  cone edge j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2), j = 0..m-1, t2 = n x t1, with t1
  the given tangent, else normalise(n x e_k) for the coordinate axis e_k least aligned with n;
  primitive wrench w = [f ; torque_scale (p - center) x f]; soft contacts add torsion wrenches
  +-gamma n, gamma = (3 pi/16) mu patch_radius (Hertzian patch, elliptic limit surface).

OUTPUT (JSON, fixed key order, numbers to 12 significant digits):
  force_closure, rank, epsilon_l1, epsilon_linf, distance_to_hull, weakest_wrench,
  unresisted_wrench, nguyen (two contacts), conventions, contacts (frames as used),
  wrench_count, solver.

EXIT STATUS: 0 answered (force closure or not); 2 unreadable or invalid input, with an error
naming the grasp, contact and field.

EXAMPLE:
  echo '{\"contacts\": [{\"point\": [1,0], \"normal\": [-1,0]}, {\"point\": [-1,0], \"normal\": [1,0]}]}' \\
    | prehensile quality";

#[derive(Args, Debug)]
#[command(after_long_help = FORMAT)]
pub struct QualityArgs {
    /// JSON file with the grasp(s); `-` or nothing reads standard input
    pub file: Option<PathBuf>,
}

pub fn run(args: QualityArgs) -> Outcome {
    let (name, text) = match args.file.as_deref() {
        None => ("standard input".to_string(), read_stdin()),
        Some(p) if p.as_os_str() == "-" => ("standard input".to_string(), read_stdin()),
        Some(p) => (p.display().to_string(), std::fs::read_to_string(p)),
    };
    let text = match text {
        Ok(t) => t,
        Err(e) => return super::input_error("quality", format!("{name}: {e}")),
    };
    match evaluate_json(&text) {
        Ok(out) => {
            println!("{out}");
            Outcome::Success
        }
        Err(e) => super::input_error("quality", format!("{name}: {e}")),
    }
}

fn read_stdin() -> std::io::Result<String> {
    let mut s = String::new();
    std::io::stdin().read_to_string(&mut s)?;
    Ok(s)
}
