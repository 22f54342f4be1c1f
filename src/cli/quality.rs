//! `prehensile quality`: grasp quality of given contacts, JSON in and JSON out (the format is
//! documented in `prehensile::mechanics::quality_json` and in `--help`).

use std::io::Read;
use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::mechanics::quality_json::evaluate_json_with;
use crate::mechanics::robust::{MAX_SAMPLES, RobustParams, SEED};

const FORMAT: &str = "\
INPUT (a grasp object, or a list of them; a list gives a list out):
  {\"contacts\": [{\"point\": [x,y,z], \"normal\": [x,y,z], \"tangent\": [x,y,z]}, ...],
   \"mu\": 0.5, \"edges\": 8, \"torque_scale\": 1.0, \"center\": [0,0,0],
   \"contact\": \"hard\" | \"soft\" | \"frictionless\", \"patch_radius\": 0.005}
  Only \"contacts\" is required; the values shown are the defaults (soft contacts need
  patch_radius, in the units of the points). Normals point INTO the object (they are
  normalised). \"tangent\" is optional. Two-component points and normals make a planar grasp
  (wrenches (fx, fy, tz), exact two-edge cones).

THIRD FINGER (Thapa's figures 8-9; planar two-contact grasps only):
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
  force_closure, rank, epsilon_l1, epsilon_linf, volume_l1 (volume of the L1 wrench hull
  conv(primitive wrenches), GraspIt!'s second metric; 0 when flat), volume_status
  (converged, flat or failed), distance_to_hull, weakest_wrench, unresisted_wrench, nguyen
  (two contacts), conventions, contacts (frames as used), wrench_count, solver, and with
  --robust: robust.

ROBUST (--robust; Dex-Net's robust force closure):
  the share of Monte Carlo trials still in force closure when every contact independently
  moves by N(0, position_sigma^2) per axis and its normal tilts by N(0, orientation_sigma^2)
  about each tangent axis (in the plane: one angle), and mu is drawn once per trial uniformly
  in mu (1 +- friction_spread). Prints samples, force_closure (trials in closure),
  probability, interval (95 % Wilson), epsilon_mean (with --robust-epsilon: mean eps_L1, 0
  for a trial without closure), the noise and the seed. The seed is fixed: the same input
  prints the same figure. position_sigma is in the units of the points (the default 0.002 is
  2 mm for points in metres).

EXIT STATUS: 0 answered (force closure or not); 2 unreadable or invalid input, with an error
naming the grasp, contact and field.

EXAMPLE:
  echo '{\"contacts\": [{\"point\": [1,0], \"normal\": [-1,0]}, {\"point\": [-1,0], \"normal\": [1,0]}]}' \\
    | prehensile quality";

/// The flag every Monte Carlo option needs.
const ROBUST: &str = "robust";

#[derive(Args, Debug)]
#[command(after_long_help = FORMAT)]
pub struct QualityArgs {
    /// JSON file with the grasp(s); `-` or nothing reads standard input
    pub file: Option<PathBuf>,
    /// Also the robust figure: the probability of force closure under pose and friction noise
    #[arg(long)]
    pub robust: bool,
    /// Monte Carlo trials of --robust
    #[arg(long, default_value_t = 200, value_name = "N", requires = ROBUST)]
    pub samples: usize,
    /// Standard deviation of each coordinate of a contact's position error, in the units of
    /// the points
    #[arg(long, default_value_t = 0.002, value_name = "LENGTH", requires = ROBUST)]
    pub position_sigma: f64,
    /// Standard deviation of a normal's tilt about each tangent axis, in degrees
    #[arg(long, default_value_t = 3.0, value_name = "DEG", requires = ROBUST)]
    pub orientation_sigma: f64,
    /// Half-width of the uniform friction noise, relative to mu (0.2: mu +- 20 %)
    #[arg(long, default_value_t = 0.2, value_name = "FRACTION", requires = ROBUST)]
    pub friction_spread: f64,
    /// Also the mean eps_L1 over the trials (Dex-Net's robust epsilon; slower)
    #[arg(long, requires = ROBUST)]
    pub robust_epsilon: bool,
    /// Seed of the noise
    #[arg(long, default_value_t = SEED, requires = ROBUST)]
    pub seed: u64,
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
    let robust = if args.robust {
        if !(1..=MAX_SAMPLES).contains(&args.samples) {
            return super::input_error(
                "quality",
                format!(
                    "--samples: must be between 1 and {MAX_SAMPLES}, got {}",
                    args.samples
                ),
            );
        }
        for (flag, v) in [
            ("--position-sigma", args.position_sigma),
            ("--orientation-sigma", args.orientation_sigma),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return super::input_error("quality", format!("{flag}: must be >= 0, got {v}"));
            }
        }
        if !(args.friction_spread.is_finite() && (0.0..1.0).contains(&args.friction_spread)) {
            return super::input_error(
                "quality",
                format!(
                    "--friction-spread: must be at least 0 and below 1, got {}",
                    args.friction_spread
                ),
            );
        }
        Some(RobustParams {
            samples: args.samples,
            position_sigma: args.position_sigma,
            orientation_sigma: args.orientation_sigma.to_radians(),
            friction_spread: args.friction_spread,
            with_epsilon: args.robust_epsilon,
            seed: args.seed,
        })
    } else {
        None
    };
    match evaluate_json_with(&text, robust.as_ref()) {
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
