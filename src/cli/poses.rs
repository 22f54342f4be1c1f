//! `prehensile poses FILE [--format text|json] [--top N] [--kb DIR]`: the stable resting poses of
//! a problem's object, most probable first, each as the `pose rpy(...)` line that sets the object
//! from its file's coordinates onto that face (paste it into the object block). Exit 0 with a
//! list, 1 when the object has no shape or mesh (nothing to set down), 2 on bad input.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use super::Outcome;
use super::choose::{emit_diagnostics, load_kb};
use crate::builtins::registry;
use crate::problem::{LoadOptions, StablePose, load_file, stable_poses};

const ABOUT: &str = "\
HOW: the object can rest only on a face of its convex hull, and stably only on one onto which
its centre of mass projects inside. A face's probability is the solid angle it subtends at the
centre of mass over 4 pi (a drop from a random orientation), plus the shares of the unstable
faces that tip onto it (quasi-statically, over the edge nearest the centre of mass), as trimesh's
compute_stable_poses. Nearly coplanar hull faces (within 2 degrees) count as one.

POSES: each pose turns the object about the fixed axes x (roll), then y (pitch), then z (yaw),
the smallest turn that puts the face down, then moves it by `at` so that the face lies on z = 0
with the centre of mass above its own x and y. With a support plane the planner lowers it onto
the support. A mesh problem with no `pose` is planned in pose 1; `pose as_given` keeps the
file's orientation. Primitives are planned standing on their base as written.

JSON: {\"file\", \"object\", \"poses\": [{\"rank\", \"probability\", \"own_share\", \"normal\",
\"area\", \"centre_height\", \"margin\", \"rpy\" (rad), \"at\" (m), \"orientation\" (x y z w),
\"pose\" (the line to paste)}]}; SI units.";

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum PosesFormat {
    #[default]
    Text,
    Json,
}

#[derive(Args, Debug)]
#[command(after_long_help = ABOUT)]
pub struct PosesArgs {
    /// The problem file (.grasp) whose object to set down
    pub file: PathBuf,
    /// Output format
    #[arg(long, value_enum, default_value_t = PosesFormat::Text)]
    pub format: PosesFormat,
    /// Poses to list (0: all)
    #[arg(long, default_value_t = 0)]
    pub top: usize,
    /// Load the knowledge base from this folder instead of the shipped one
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
}

#[derive(Serialize)]
struct PoseJson<'a> {
    #[serde(flatten)]
    pose: &'a StablePose,
    #[serde(rename = "pose")]
    pose_line: String,
}

#[derive(Serialize)]
struct PosesJson<'a> {
    file: String,
    object: &'a str,
    poses: Vec<PoseJson<'a>>,
}

pub fn run(args: PosesArgs) -> Outcome {
    let kb = match load_kb(args.kb.as_deref(), "poses") {
        Ok(kb) => kb,
        Err(o) => return o,
    };
    let loaded = match load_file(&args.file, &kb, &registry(), &LoadOptions::default()) {
        Ok(l) => l,
        Err(f) => {
            emit_diagnostics(&f.diagnostics, &f.sources);
            return super::input_error("poses", f);
        }
    };
    emit_diagnostics(&loaded.warnings, &loaded.sources);
    let problem = &loaded.problem;
    if problem.model.is_none() {
        eprintln!(
            "prehensile poses: {}: the object has no shape or mesh, so it has no resting poses",
            args.file.display()
        );
        return Outcome::Findings;
    }
    let mut poses = match stable_poses(problem) {
        Ok(p) => p,
        Err(e) => return super::input_error("poses", format!("{}: {e}", args.file.display())),
    };
    let all = poses.len();
    if args.top > 0 {
        poses.truncate(args.top);
    }
    let file = args.file.display().to_string();
    let text = match args.format {
        PosesFormat::Json => {
            let doc = PosesJson {
                file,
                object: &problem.name,
                poses: poses
                    .iter()
                    .map(|p| PoseJson {
                        pose: p,
                        pose_line: pose_line(p),
                    })
                    .collect(),
            };
            match serde_json::to_string_pretty(&doc) {
                Ok(s) => s + "\n",
                Err(e) => return super::input_error("poses", e),
            }
        }
        PosesFormat::Text => text(&file, &problem.name, &poses, all),
    };
    print!("{text}");
    Outcome::Success
}

fn text(file: &str, name: &str, poses: &[StablePose], all: usize) -> String {
    let mut out = format!(
        "stable resting poses of {name} ({file}): {all}, most probable first{}\n",
        if poses.len() < all {
            format!(" (the first {} shown)", poses.len())
        } else {
            String::new()
        }
    );
    for p in poses {
        let [x, y, z] = p.normal;
        out.push_str(&format!(
            "{:>3}. {:5.1}%  on the face with outward normal ({}, {}, {}): {} cm^2, centre of mass {} mm up, {} mm inside the edge\n     {}\n",
            p.rank,
            100.0 * p.probability,
            num(x, 3),
            num(y, 3),
            num(z, 3),
            num(p.area * 1e4, 2),
            num(p.centre_height * 1e3, 1),
            num(p.margin * 1e3, 1),
            pose_line(p),
        ));
    }
    out
}

/// The line to paste into the object block.
fn pose_line(p: &StablePose) -> String {
    let [r, pi, y] = p.rpy.map(f64::to_degrees);
    let [ax, ay, az] = p.at.map(|v| v * 1e3);
    format!(
        "pose rpy(roll: {} deg, pitch: {} deg, yaw: {} deg, at: [{} mm, {} mm, {} mm])",
        num(r, 4),
        num(pi, 4),
        num(y, 4),
        num(ax, 3),
        num(ay, 3),
        num(az, 3)
    )
}

/// `x` to `digits` decimals, trailing zeros dropped, never `-0`.
fn num(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_drop_trailing_zeros_and_negative_zero() {
        assert_eq!(num(-0.00001, 3), "0");
        assert_eq!(num(90.0, 4), "90");
        assert_eq!(num(-62.96251, 4), "-62.9625");
        assert_eq!(num(41.0, 3), "41");
    }
}
