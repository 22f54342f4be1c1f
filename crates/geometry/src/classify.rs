//! Shape classes with a fit score, so rules written about shape classes apply to meshes.
//!
//! Three base fits are scored in [0, 1], each the geometric mean of its terms:
//! - box: volume ratio V / (a b c) against 1, the RMS distance of surface samples to the
//!   oriented box's surface, and the share of area facing one of the six box directions (within
//!   [`FLAT_ANGLE_DEG`]) against 1;
//! - cylinder: volume ratio against pi/4, RMS distance to the fitted cylinder (axis along the
//!   extent that differs, radius from the mean of the other two), the roundness of the cross
//!   section (ratio of the two equal extents), and the share of the side area facing the four
//!   box sides, against the 1/3 a true cylinder has (a rounded square bar has more);
//! - sphere: volume ratio against pi/6, RMS distance to the fitted sphere, and roundness (c / a).
//!
//! Terms are Gaussian: exp(-((x - x0) / s)^2) with s = [`VOLUME_SIGMA`] for volume ratios,
//! [`RESIDUAL_SIGMA`] for the RMS residual divided by the thickness c, [`ROUND_SIGMA`] for
//! 1 - roundness and [`FLAT_SIGMA`] for the area shares. Then the families split by proportion, with logistic memberships of width
//! [`SPLIT_WIDTH`] on the log of the ratio:
//! - thin plate: thickness / width below [`THIN_PLATE_RATIO`]; bar: length / width above
//!   [`BAR_RATIO`] (and not a plate); box otherwise;
//! - disk: axial length / diameter below [`DISK_RATIO`]; cylinder otherwise.
//!
//! irregular scores 1 minus the best base fit. The class is the best score; ties go to the order
//! of [`ShapeClass`]. Example: a cylinder 100 mm across and 5 mm long has length/diameter 0.05 and
//! is a disk with score near 1.

use serde::Serialize;

use super::frame::OrientedBox;
use super::sampling::SurfaceSample;

/// Width of the volume-ratio term (the object's volume over its box's, against the shape's ideal).
pub const VOLUME_SIGMA: f64 = 0.15;
/// Width of the surface-residual term (the samples' distance to the fitted shape, relative to its size).
pub const RESIDUAL_SIGMA: f64 = 0.08;
/// Width of the flatness terms (fractions of area).
pub const FLAT_SIGMA: f64 = 0.3;
/// A normal within this angle (degrees) of a box axis counts as facing that axis.
pub const FLAT_ANGLE_DEG: f64 = 15.0;
/// Width of the roundness term (how evenly the normals turn about the axis).
pub const ROUND_SIGMA: f64 = 0.1;
/// Thickness over width below which an object is a thin plate.
pub const THIN_PLATE_RATIO: f64 = 0.2;
/// Length over width above which an object is a bar.
pub const BAR_RATIO: f64 = 3.0;
/// Length over diameter below which a cylinder is a disk.
pub const DISK_RATIO: f64 = 0.5;
/// Width (in log ratio) of the logistic step at each of those ratios.
pub const SPLIT_WIDTH: f64 = 0.15;

/// The shape classes rules are written about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeClass {
    /// A rectangular block.
    Box,
    /// A circular cylinder.
    Cylinder,
    /// A sphere.
    Sphere,
    /// A cylinder shorter than its diameter is wide.
    Disk,
    /// A plate much thinner than it is wide.
    ThinPlate,
    /// A bar much longer than it is wide.
    Bar,
    /// None of the others fits.
    Irregular,
}

impl ShapeClass {
    /// Every class, in declaration order.
    pub const ALL: [ShapeClass; 7] = [
        ShapeClass::Box,
        ShapeClass::Cylinder,
        ShapeClass::Sphere,
        ShapeClass::Disk,
        ShapeClass::ThinPlate,
        ShapeClass::Bar,
        ShapeClass::Irregular,
    ];

    /// The symbol used in rules (`thin_plate`, ...).
    pub fn name(self) -> &'static str {
        match self {
            ShapeClass::Box => "box",
            ShapeClass::Cylinder => "cylinder",
            ShapeClass::Sphere => "sphere",
            ShapeClass::Disk => "disk",
            ShapeClass::ThinPlate => "thin_plate",
            ShapeClass::Bar => "bar",
            ShapeClass::Irregular => "irregular",
        }
    }

    /// Round classes have a diameter.
    pub fn is_round(self) -> bool {
        matches!(
            self,
            ShapeClass::Cylinder | ShapeClass::Sphere | ShapeClass::Disk
        )
    }
}

impl std::fmt::Display for ShapeClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One class and its score.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClassScore {
    /// The class.
    pub class: ShapeClass,
    /// How well the object fits it, in [0, 1].
    pub score: f64,
}

/// The classifier's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    /// The best class.
    pub class: ShapeClass,
    /// Its score, in [0, 1].
    pub score: f64,
    /// Every other class, best first.
    pub runner_up: Vec<ClassScore>,
    /// For cylinder and disk: which box axis (0 longest .. 2 shortest) is the round axis.
    pub round_axis: usize,
    /// Diameter of the fitted round shape (cylinder/disk cross-section, or sphere).
    pub diameter: Option<f64>,
    /// The base fits (box, cylinder, sphere) before the proportion split.
    pub base_fits: [f64; 3],
}

fn gauss(x: f64, s: f64) -> f64 {
    (-(x / s).powi(2)).exp()
}

fn logistic(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// Classifies a solid of `volume` whose oriented box is `obb`, with `samples` on its surface.
pub fn classify(obb: &OrientedBox, volume: f64, samples: &[SurfaceSample]) -> Classification {
    let [a, b, c] = obb.extents;
    let tiny = f64::MIN_POSITIVE;
    let box_volume = (a * b * c).max(tiny);
    let ratio = volume / box_volume;
    let local: Vec<[f64; 3]> = samples
        .iter()
        .map(|p| {
            let l = obb.local(&p.point);
            [l.x, l.y, l.z]
        })
        .collect();
    let thickness = c.max(tiny);
    let rms = |f: &dyn Fn(&[f64; 3]) -> f64| -> f64 {
        if local.is_empty() {
            return 0.0;
        }
        (local.iter().map(|p| f(p).powi(2)).sum::<f64>() / local.len() as f64).sqrt() / thickness
    };

    let half = [a / 2.0, b / 2.0, c / 2.0];
    let box_res = rms(&|p| box_distance(p, &half));
    // Normals: a box's surface faces its six axis directions; a cylinder's side faces every way
    // around its axis, so only a third of it lies within FLAT_ANGLE_DEG of the four box sides.
    let cos_flat = FLAT_ANGLE_DEG.to_radians().cos();
    let local_normals: Vec<[f64; 3]> = samples
        .iter()
        .map(|s| {
            let n = &s.normal;
            [
                n.dot(&obb.axes[0]),
                n.dot(&obb.axes[1]),
                n.dot(&obb.axes[2]),
            ]
        })
        .collect();
    let frac = |f: &dyn Fn(&[f64; 3]) -> bool| -> f64 {
        if local_normals.is_empty() {
            return 1.0;
        }
        local_normals.iter().filter(|n| f(n)).count() as f64 / local_normals.len() as f64
    };
    let flat = frac(&|n| n.iter().any(|x| x.abs() >= cos_flat));
    let box_fit = (gauss(ratio - 1.0, VOLUME_SIGMA)
        * gauss(box_res, RESIDUAL_SIGMA)
        * gauss(1.0 - flat, FLAT_SIGMA))
    .cbrt();

    // Round axis: the extent that differs from the other two (the long one or the short one).
    let round_long = if a > 0.0 { c / b.max(tiny) } else { 0.0 };
    let round_short = b / a.max(tiny);
    let (axis, roundness) = if round_long >= round_short {
        (0usize, round_long)
    } else {
        (2usize, round_short)
    };
    let (radius, half_len) = if axis == 0 {
        ((b + c) / 4.0, a / 2.0)
    } else {
        ((a + b) / 4.0, c / 2.0)
    };
    let cyl_res = rms(&|p| {
        let (z, r) = if axis == 0 {
            (p[0], (p[1] * p[1] + p[2] * p[2]).sqrt())
        } else {
            (p[2], (p[0] * p[0] + p[1] * p[1]).sqrt())
        };
        cylinder_distance(r, z, radius, half_len)
    });
    // Side normals (perpendicular to the round axis) facing one of the two other box axes.
    let (p1, p2) = if axis == 0 { (1, 2) } else { (0, 1) };
    let side = frac(&|n| n[axis].abs() < 1.0 - cos_flat);
    let side_flat = if side > 0.0 {
        frac(&|n| {
            n[axis].abs() < 1.0 - cos_flat && (n[p1].abs() >= cos_flat || n[p2].abs() >= cos_flat)
        }) / side
    } else {
        1.0 / 3.0
    };
    let cyl_fit = (gauss(ratio - std::f64::consts::FRAC_PI_4, VOLUME_SIGMA)
        * gauss(cyl_res, RESIDUAL_SIGMA)
        * gauss(1.0 - roundness, ROUND_SIGMA)
        * gauss((side_flat - 1.0 / 3.0).max(0.0), FLAT_SIGMA))
    .powf(0.25);

    let sphere_r = (a + b + c) / 6.0;
    let sph_res = rms(&|p| ((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - sphere_r).abs());
    let sph_round = c / a.max(tiny);
    let sph_fit = (gauss(ratio - std::f64::consts::PI / 6.0, VOLUME_SIGMA)
        * gauss(sph_res, RESIDUAL_SIGMA)
        * gauss(1.0 - sph_round, ROUND_SIGMA))
    .cbrt();

    let ln = |x: f64| x.max(tiny).ln();
    let plate = logistic((ln(THIN_PLATE_RATIO) - ln(c / b.max(tiny))) / SPLIT_WIDTH);
    let bar = logistic((ln(a / b.max(tiny)) - ln(BAR_RATIO)) / SPLIT_WIDTH) * (1.0 - plate);
    let squat = (1.0 - plate) - bar;
    let cyl_diameter = 2.0 * radius;
    let cyl_length = 2.0 * half_len;
    let disk = logistic((ln(DISK_RATIO) - ln(cyl_length / cyl_diameter.max(tiny))) / SPLIT_WIDTH);

    let mut scores = vec![
        ClassScore {
            class: ShapeClass::Box,
            score: box_fit * squat,
        },
        ClassScore {
            class: ShapeClass::Cylinder,
            score: cyl_fit * (1.0 - disk),
        },
        ClassScore {
            class: ShapeClass::Sphere,
            score: sph_fit,
        },
        ClassScore {
            class: ShapeClass::Disk,
            score: cyl_fit * disk,
        },
        ClassScore {
            class: ShapeClass::ThinPlate,
            score: box_fit * plate,
        },
        ClassScore {
            class: ShapeClass::Bar,
            score: box_fit * bar,
        },
        ClassScore {
            class: ShapeClass::Irregular,
            score: 1.0 - box_fit.max(cyl_fit).max(sph_fit),
        },
    ];
    for s in &mut scores {
        s.score = if s.score.is_finite() {
            s.score.clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    // Stable sort keeps the ShapeClass order among equal scores.
    scores.sort_by(|x, y| y.score.total_cmp(&x.score));
    let best = scores.remove(0);
    let diameter = match best.class {
        ShapeClass::Cylinder | ShapeClass::Disk => Some(cyl_diameter),
        ShapeClass::Sphere => Some(2.0 * sphere_r),
        _ => None,
    };
    Classification {
        class: best.class,
        score: best.score,
        runner_up: scores,
        round_axis: axis,
        diameter,
        base_fits: [box_fit, cyl_fit, sph_fit],
    }
}

/// Unsigned distance from a point (box frame) to the surface of a centred box.
fn box_distance(p: &[f64; 3], half: &[f64; 3]) -> f64 {
    let q = [
        p[0].abs() - half[0],
        p[1].abs() - half[1],
        p[2].abs() - half[2],
    ];
    let outside = q.iter().map(|&x| x.max(0.0).powi(2)).sum::<f64>().sqrt();
    let inside = q[0].max(q[1]).max(q[2]).min(0.0);
    outside + inside.abs()
}

/// Unsigned distance from a point at radius r, height z to a centred cylinder's surface.
fn cylinder_distance(r: f64, z: f64, radius: f64, half_len: f64) -> f64 {
    let dr = r - radius;
    let dz = z.abs() - half_len;
    let outside = (dr.max(0.0).powi(2) + dz.max(0.0).powi(2)).sqrt();
    let inside = dr.max(dz).min(0.0);
    outside + inside.abs()
}
