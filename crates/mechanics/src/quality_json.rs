//! JSON in and out for grasp quality (`prehensile quality`), so the solvers can be checked
//! against independent tools.
//!
//! Input: one grasp object, or a list of them (a list gives a list out):
//! ```json
//! {"contacts": [{"point": [x, y, z], "normal": [x, y, z], "tangent": [x, y, z]}],
//!  "mu": 0.5, "edges": 8, "torque_scale": 1.0, "center": [0, 0, 0],
//!  "contact": "hard", "patch_radius": 0.005}
//! ```
//! Only `contacts` is required; the defaults are those shown (no patch radius). Normals point
//! into the object and are normalised. Points and normals with two components make a planar
//! grasp (wrench space `(fx, fy, tz)`, exact two-edge cones, no tangents, no soft contacts).
//! Edge `j` of a spatial cone is `n + mu (cos(2 pi j / m) t1 + sin(2 pi j / m) t2)` with
//! `t1` the given tangent (its normal component removed) or, by default,
//! `normalise(n x e_k)` for the coordinate axis `e_k` least aligned with `n`, and `t2 = n x t1`.
//!
//! A planar two-contact grasp may add `"third_finger": {"candidates": [{"point", "normal"}],
//! "mu", "external": {"force", "torque"}}`: the answer then carries the
//! [`third_finger`](super::regrasp::third_finger) analysis of every candidate location.
//!
//! The input is parsed by hand from a `serde_json::Value` so every error names its place:
//! `grasp 2: contacts[1].normal: must be a non-zero vector`.
//!
//! The answer carries, beside epsilon, `volume_l1`: the volume of the L1 wrench hull
//! ([`volume`](super::volume)); and, when asked for ([`evaluate_json_with`]), `robust`: the
//! [`robust`](super::robust) probability of force closure under pose and friction noise.
//!
//! Output keys come in a fixed order and every number is rounded to 12 significant digits, so
//! the same input prints the same bytes on every platform.

use nalgebra::{Point2, Point3, Vector2, Vector3};
use serde::Serialize;
use serde_json::{Map, Value};

use super::closure::{NguyenTest, nguyen_planar, nguyen_spatial};
use super::contact::{
    Contact, ContactModel, PlanarContact, contact_frame, planar_frame, torsion_coefficient,
};
use super::error::MechanicsError;
use super::quality::{QualityReport, SolverInfo, analyse};
use super::regrasp::{PlanarWrench, ThirdFinger, third_finger};
use super::robust::{RobustParams, RobustReport, robust_quality, robust_quality_planar};
use super::volume::{VolumeReport, volume_l1};
use super::wrench::{
    MAX_EDGES, PlanarQualityParams, QualityParams, check_params, check_planar_params,
    planar_wrenches_from_frames, wrenches_from_frames,
};

/// An input error, with the path of the offending value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct InputError {
    /// Where: `contacts[2].normal`, `mu`, or `grasp 1: edges` in a list.
    pub path: String,
    /// What is wrong there.
    pub message: String,
}

fn err(path: impl Into<String>, message: impl Into<String>) -> InputError {
    InputError {
        path: path.into(),
        message: message.into(),
    }
}

/// A parsed grasp: spatial or planar.
#[derive(Clone, Debug, PartialEq)]
pub enum GraspRequest {
    /// A 3-D grasp (6-D wrenches).
    Spatial {
        /// The contacts.
        contacts: Vec<Contact>,
        /// The wrench conventions.
        params: QualityParams,
    },
    /// A planar grasp (3-D wrenches).
    Planar {
        /// The contacts.
        contacts: Vec<PlanarContact>,
        /// The wrench conventions.
        params: PlanarQualityParams,
        /// Where a third finger would restore the pair (two contacts only).
        third_finger: Option<ThirdFingerRequest>,
    },
}

/// Thapa's third finger (figures 8-9) for a planar two-finger grip: candidate locations,
/// their friction, and an optional external wrench on the part.
#[derive(Clone, Debug, PartialEq)]
pub struct ThirdFingerRequest {
    /// Where the third finger may go.
    pub candidates: Vec<PlanarContact>,
    /// Friction at the third finger.
    pub mu: f64,
    /// An external wrench on the part, if any.
    pub external: Option<PlanarWrench>,
}

const KEYS: &[&str] = &[
    "contacts",
    "mu",
    "edges",
    "torque_scale",
    "center",
    "contact",
    "patch_radius",
    "third_finger",
];
const CONTACT_KEYS: &[&str] = &["point", "normal", "tangent"];
const THIRD_KEYS: &[&str] = &["candidates", "mu", "external"];
const EXTERNAL_KEYS: &[&str] = &["force", "torque"];

/// A planar point or normal: exactly two numbers.
fn planar(path: &str, v: Option<&Value>) -> Result<Vector2<f64>, InputError> {
    let Some(v) = v else {
        return Err(err(path, "missing"));
    };
    match vector(path, v)?.as_slice() {
        [x, y] => Ok(Vector2::new(*x, *y)),
        other => Err(err(
            path,
            format!("expected 2 numbers (a planar grasp), got {}", other.len()),
        )),
    }
}

/// `third_finger`: `{"candidates": [{"point", "normal"}], "mu": 0.5, "external": {"force",
/// "torque"}}`; `mu` defaults to the grasp's.
fn parse_third_finger(v: &Value, grasp_mu: f64) -> Result<ThirdFingerRequest, InputError> {
    let Value::Object(obj) = v else {
        return Err(err(
            "third_finger",
            format!("expected an object, got {}", kind(v)),
        ));
    };
    check_keys("third_finger", obj, THIRD_KEYS)?;
    let cs = match obj.get("candidates") {
        Some(Value::Array(cs)) if !cs.is_empty() => cs,
        Some(Value::Array(_)) => {
            return Err(err(
                "third_finger.candidates",
                "needs at least one candidate location",
            ));
        }
        Some(other) => {
            return Err(err(
                "third_finger.candidates",
                format!("expected an array, got {}", kind(other)),
            ));
        }
        None => {
            return Err(err(
                "third_finger.candidates",
                "missing (a list of {point, normal})",
            ));
        }
    };
    let mut candidates = Vec::with_capacity(cs.len());
    for (i, c) in cs.iter().enumerate() {
        let at = format!("third_finger.candidates[{i}]");
        let Value::Object(co) = c else {
            return Err(err(at, format!("expected an object, got {}", kind(c))));
        };
        check_keys(&at, co, &["point", "normal"])?;
        let point = planar(&format!("{at}.point"), co.get("point"))?;
        let normal = planar(&format!("{at}.normal"), co.get("normal"))?;
        candidates.push(PlanarContact::new(Point2::from(point), normal));
    }
    let mu = match obj.get("mu").filter(|v| !v.is_null()) {
        Some(v) => number("third_finger.mu", v)?,
        None => grasp_mu,
    };
    let external = match obj.get("external").filter(|v| !v.is_null()) {
        None => None,
        Some(Value::Object(e)) => {
            check_keys("third_finger.external", e, EXTERNAL_KEYS)?;
            let force = match e.get("force") {
                Some(_) => planar("third_finger.external.force", e.get("force"))?,
                None => Vector2::zeros(),
            };
            let torque = match e.get("torque").filter(|v| !v.is_null()) {
                Some(t) => number("third_finger.external.torque", t)?,
                None => 0.0,
            };
            Some(PlanarWrench { force, torque })
        }
        Some(other) => {
            return Err(err(
                "third_finger.external",
                format!("expected an object {{force, torque}}, got {}", kind(other)),
            ));
        }
    };
    Ok(ThirdFingerRequest {
        candidates,
        mu,
        external,
    })
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn number(path: &str, v: &Value) -> Result<f64, InputError> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(_) => Err(err(path, "must be a finite number")),
        None => Err(err(path, format!("expected a number, got {}", kind(v)))),
    }
}

fn vector(path: &str, v: &Value) -> Result<Vec<f64>, InputError> {
    let Value::Array(items) = v else {
        return Err(err(
            path,
            format!("expected an array of numbers, got {}", kind(v)),
        ));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, x)| number(&format!("{path}[{i}]"), x))
        .collect()
}

fn check_keys(path: &str, obj: &Map<String, Value>, known: &[&str]) -> Result<(), InputError> {
    for k in obj.keys() {
        if !known.contains(&k.as_str()) {
            let at = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            return Err(err(
                at,
                format!("unknown field; expected one of {}", known.join(", ")),
            ));
        }
    }
    Ok(())
}

/// Parses one grasp object.
pub fn parse_grasp(v: &Value) -> Result<GraspRequest, InputError> {
    let Value::Object(obj) = v else {
        return Err(err("grasp", format!("expected an object, got {}", kind(v))));
    };
    check_keys("", obj, KEYS)?;
    let Some(cs) = obj.get("contacts") else {
        return Err(err("contacts", "missing (a list of {point, normal})"));
    };
    let Value::Array(cs) = cs else {
        return Err(err(
            "contacts",
            format!("expected an array, got {}", kind(cs)),
        ));
    };
    if cs.is_empty() {
        return Err(err("contacts", "a grasp needs at least one contact"));
    }
    let mut raw = Vec::with_capacity(cs.len());
    let mut dim = None;
    for (i, c) in cs.iter().enumerate() {
        let at = format!("contacts[{i}]");
        let Value::Object(co) = c else {
            return Err(err(at, format!("expected an object, got {}", kind(c))));
        };
        check_keys(&at, co, CONTACT_KEYS)?;
        let point = match co.get("point") {
            Some(p) => vector(&format!("{at}.point"), p)?,
            None => return Err(err(format!("{at}.point"), "missing")),
        };
        let d = *dim.get_or_insert(point.len());
        if !(d == 2 || d == 3) {
            return Err(err(
                format!("{at}.point"),
                format!(
                    "expected 3 numbers (or 2 for a planar grasp), got {}",
                    point.len()
                ),
            ));
        }
        if point.len() != d {
            return Err(err(
                format!("{at}.point"),
                format!(
                    "expected {d} numbers like contacts[0].point, got {}",
                    point.len()
                ),
            ));
        }
        let normal = match co.get("normal") {
            Some(p) => vector(&format!("{at}.normal"), p)?,
            None => return Err(err(format!("{at}.normal"), "missing")),
        };
        if normal.len() != d {
            return Err(err(
                format!("{at}.normal"),
                format!("expected {d} numbers, got {}", normal.len()),
            ));
        }
        let tangent = match co.get("tangent") {
            None | Some(Value::Null) => None,
            Some(t) => {
                if d == 2 {
                    return Err(err(
                        format!("{at}.tangent"),
                        "planar contacts have no tangent (their cone has two edges)",
                    ));
                }
                let t = vector(&format!("{at}.tangent"), t)?;
                if t.len() != 3 {
                    return Err(err(
                        format!("{at}.tangent"),
                        format!("expected 3 numbers, got {}", t.len()),
                    ));
                }
                Some(t)
            }
        };
        raw.push((point, normal, tangent));
    }
    let dim = dim.unwrap_or(3);
    let get = |k: &str| obj.get(k).filter(|v| !v.is_null());
    let mu = get("mu")
        .map(|v| number("mu", v))
        .transpose()?
        .unwrap_or(0.5);
    let torque_scale = get("torque_scale")
        .map(|v| number("torque_scale", v))
        .transpose()?
        .unwrap_or(1.0);
    let edges = match get("edges") {
        None => 8,
        Some(v) => match v.as_u64() {
            Some(e) if (3..=MAX_EDGES as u64).contains(&e) => e as usize,
            _ => {
                return Err(err(
                    "edges",
                    format!("expected an integer from 3 to {MAX_EDGES}, got {v}"),
                ));
            }
        },
    };
    let model = match get("contact") {
        None => ContactModel::Hard,
        Some(Value::String(s)) => match s.as_str() {
            "hard" => ContactModel::Hard,
            "soft" => ContactModel::Soft,
            "frictionless" => ContactModel::Frictionless,
            other => {
                return Err(err(
                    "contact",
                    format!("unknown model `{other}`; expected hard, soft or frictionless"),
                ));
            }
        },
        Some(v) => {
            return Err(err(
                "contact",
                format!("expected a string, got {}", kind(v)),
            ));
        }
    };
    let patch_radius = get("patch_radius")
        .map(|v| number("patch_radius", v))
        .transpose()?;
    let center = get("center").map(|v| vector("center", v)).transpose()?;
    if let Some(c) = &center
        && c.len() != dim
    {
        return Err(err(
            "center",
            format!(
                "expected {dim} numbers like the contact points, got {}",
                c.len()
            ),
        ));
    }
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let req = if dim == 3 {
        if get("third_finger").is_some() {
            return Err(err(
                "third_finger",
                "the third-finger analysis is planar: give two-component points and normals",
            ));
        }
        let contacts = raw
            .iter()
            .map(|(p, n, t)| Contact {
                point: Point3::new(at(p, 0), at(p, 1), at(p, 2)),
                normal: Vector3::new(at(n, 0), at(n, 1), at(n, 2)),
                tangent: t
                    .as_ref()
                    .map(|t| Vector3::new(at(t, 0), at(t, 1), at(t, 2))),
            })
            .collect();
        let center = center.map_or(Point3::origin(), |c| {
            Point3::new(at(&c, 0), at(&c, 1), at(&c, 2))
        });
        GraspRequest::Spatial {
            contacts,
            params: QualityParams {
                mu,
                edges,
                torque_scale,
                center,
                model,
                patch_radius,
            },
        }
    } else {
        if patch_radius.is_some() {
            return Err(err(
                "patch_radius",
                "planar grasps have no soft contacts, so no patch radius",
            ));
        }
        let contacts = raw
            .iter()
            .map(|(p, n, _)| {
                PlanarContact::new(
                    Point2::new(at(p, 0), at(p, 1)),
                    Vector2::new(at(n, 0), at(n, 1)),
                )
            })
            .collect();
        let center = center.map_or(Point2::origin(), |c| Point2::new(at(&c, 0), at(&c, 1)));
        let third_finger = match get("third_finger") {
            None => None,
            Some(_) if raw.len() != 2 => {
                return Err(err(
                    "third_finger",
                    format!(
                        "a third finger completes a two-finger grip; this grasp has {} contacts",
                        raw.len()
                    ),
                ));
            }
            Some(v) => Some(parse_third_finger(v, mu)?),
        };
        GraspRequest::Planar {
            contacts,
            third_finger,
            params: PlanarQualityParams {
                mu,
                torque_scale,
                center,
                model,
            },
        }
    };
    Ok(req)
}

fn from_mechanics(e: MechanicsError) -> InputError {
    match e {
        MechanicsError::Contact {
            index,
            field,
            message,
        } => err(format!("contacts[{index}].{field}"), message),
        MechanicsError::Parameter { field, message } => err(field, message),
        MechanicsError::NoContacts => err("contacts", "a grasp needs at least one contact"),
        MechanicsError::Numerical { method, message } => err(method, message),
    }
}

/// Rounds to 12 significant digits (and clears the sign of zero): stable output across
/// platforms whose last-bit rounding differs.
pub fn stable(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { 0.0 } else { x };
    }
    let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if r == 0.0 { 0.0 } else { r }
}

fn stable_vec(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| stable(x)).collect()
}

/// A unit direction with its round-off components (below `1e-10` of the largest) cleared.
fn stable_dir(v: &[f64]) -> Vec<f64> {
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    v.iter()
        .map(|&x| {
            if x.abs() <= 1e-10 * big {
                0.0
            } else {
                stable(x)
            }
        })
        .collect()
}

/// The conventions the numbers depend on, echoed with every result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Conventions {
    /// `spatial` (6-D wrenches) or `planar` (3-D wrenches `(fx, fy, tz)`).
    pub space: &'static str,
    /// `hard`, `soft` or `frictionless`.
    pub contact: &'static str,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// `atan mu` in degrees.
    pub friction_angle_deg: f64,
    /// Edges per friction cone (2 in the plane, exact there).
    pub edges: usize,
    /// How the cone edges are formed.
    pub edge_formula: &'static str,
    /// How the first tangent was chosen.
    pub tangent: &'static str,
    /// `lambda` in `w = [f; lambda (p - c) x f]`.
    pub torque_scale: f64,
    /// The reference point of the torques.
    pub center: Vec<f64>,
    /// The formula of a primitive wrench.
    pub wrench: &'static str,
    /// Soft contacts: the torsion model and its coefficient `gamma` (a length).
    pub torsion: Option<&'static str>,
    /// The torsion coefficient `gamma` (a length), for soft contacts.
    pub torsion_gamma: Option<f64>,
    /// What `epsilon_l1` measures.
    pub epsilon_l1: &'static str,
    /// What `epsilon_linf` measures.
    pub epsilon_linf: &'static str,
}

/// One contact as the solvers used it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactInfo {
    /// Index of the contact in the input.
    pub index: usize,
    /// The contact point.
    pub point: Vec<f64>,
    /// Unit inward normal.
    pub normal: Vec<f64>,
    /// First and second cone tangents (spatial only).
    pub t1: Option<Vec<f64>>,
    /// Second cone tangent (spatial only).
    pub t2: Option<Vec<f64>>,
    /// `given` or `default`.
    pub tangent_source: Option<&'static str>,
    /// Primitive wrenches this contact contributes.
    pub wrenches: usize,
}

/// The quality of one grasp, as printed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QualityResponse {
    /// Whether the grasp is in force closure.
    pub force_closure: bool,
    /// Rank of the primitive wrenches.
    pub rank: usize,
    /// Ferrari-Canny epsilon with the L1 (sum of normal forces) bound.
    pub epsilon_l1: f64,
    /// Ferrari-Canny epsilon with the L-infinity (each normal force) bound.
    pub epsilon_linf: f64,
    /// Volume of the L1 wrench hull conv(primitive wrenches) (GraspIt!'s second metric), in
    /// scaled wrench units to the power of the dimension; 0 when the hull is flat.
    pub volume_l1: f64,
    /// `converged`, `flat` (rank below the dimension) or `failed` (a lower bound).
    pub volume_status: &'static str,
    /// Distance from the origin to the L1 hull (0 in force closure).
    pub distance_to_hull: f64,
    /// The unit wrench the grasp resists least (force closure only).
    pub weakest_wrench: Option<Vec<f64>>,
    /// A wrench the grasp cannot resist (no force closure only).
    pub unresisted_wrench: Option<Vec<f64>>,
    /// Two contacts: Nguyen's antipodal test (force closure in the plane; in 3-D it also needs
    /// soft fingers).
    pub nguyen: Option<NguyenTest>,
    /// The conventions the numbers depend on.
    pub conventions: Conventions,
    /// The contacts as the solvers used them.
    pub contacts: Vec<ContactInfo>,
    /// Primitive wrenches in all.
    pub wrench_count: usize,
    /// How the solvers ended.
    pub solver: SolverInfo,
    /// Asked for with `--robust`: the probability of force closure under pose and friction
    /// noise (Monte Carlo, fixed seed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust: Option<RobustReport>,
    /// Asked for with `third_finger`: where, how and how hard a third finger restores the pair.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub third_finger: Option<ThirdFingerResponse>,
}

/// The third-finger analysis as printed: forces relative to the squeeze (the pair's push
/// towards each other is 1), angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThirdFingerResponse {
    /// The pure squeeze (no third finger) is inside both cones already.
    pub squeeze_holds: bool,
    /// Friction at the third finger.
    pub mu: f64,
    /// The external wrench on the part, if any.
    pub external: Option<ExternalWrench>,
    /// Indices of the candidates at which a third finger works: the range of locations.
    pub feasible_locations: Vec<usize>,
    /// Each candidate location, in input order.
    pub candidates: Vec<ThirdFinger>,
    /// The conventions of the numbers.
    pub conventions: &'static str,
}

/// An external planar wrench as printed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExternalWrench {
    /// Force on the part.
    pub force: [f64; 2],
    /// Torque about the origin.
    pub torque: f64,
}

const THIRD_CONVENTIONS: &str = "forces in units of the squeeze s = (f1 . u - f2 . u) / 2 = 1, u from contact 0 to contact 1; direction_range: absolute angles of f3 (rad, from +x, counter-clockwise); direction_from_normal: the same from the candidate's inward normal; magnitude_min/max: least and greatest |f3| (max null when unbounded); region: the vertices of the polygon of working f3, counter-clockwise";

const EDGE_FORMULA: &str = "f_j = n + mu (cos(2 pi j / m) t1 + sin(2 pi j / m) t2), j = 0..m-1";
const PLANAR_EDGES: &str = "n - mu t and n + mu t, t = n rotated by +90 degrees (exact)";
const DEFAULT_TANGENT: &str = "given tangent with its normal component removed, else normalise(n x e_k) for the coordinate axis e_k least aligned with n (lowest k on ties); t2 = n x t1";
const WRENCH: &str = "w = [f ; torque_scale (p - center) x f]";
const EPS_L1: &str = "radius of the largest origin-centred ball in conv(primitive wrenches): sum of normal forces <= 1";
const EPS_LINF: &str =
    "the same for the Minkowski sum over contacts of conv(edges U {0}): each normal force <= 1";
const TORSION: &str = "elliptic limit surface (|f_t| / mu)^2 + (tau / gamma)^2 <= f_n^2, gamma = (3 pi / 16) mu patch_radius (Hertzian patch), linearised by its equator (the cone edges) and poles (two torsion wrenches)";

fn respond(
    report: QualityReport,
    volume: VolumeReport,
    conventions: Conventions,
    contacts: Vec<ContactInfo>,
    nguyen: Option<NguyenTest>,
) -> QualityResponse {
    let nguyen = nguyen.map(|n| NguyenTest {
        antipodal: n.antipodal,
        angle1: stable(n.angle1),
        angle2: stable(n.angle2),
        friction_angle: stable(n.friction_angle),
        margin: stable(n.margin),
    });
    QualityResponse {
        force_closure: report.force_closure,
        rank: report.rank,
        epsilon_l1: stable(report.epsilon_l1),
        epsilon_linf: stable(report.epsilon_linf),
        volume_l1: stable(volume.volume),
        volume_status: volume.status,
        // Below the solver's tolerance a distance is round-off.
        distance_to_hull: if report.distance_to_hull <= report.solver.tolerance {
            0.0
        } else {
            stable(report.distance_to_hull)
        },
        weakest_wrench: report.weakest_wrench.as_deref().map(stable_dir),
        unresisted_wrench: report.unresisted_wrench.as_deref().map(stable_dir),
        nguyen,
        conventions,
        contacts,
        wrench_count: report.wrench_count,
        solver: SolverInfo {
            tolerance: stable(report.solver.tolerance),
            ..report.solver
        },
        robust: None,
        third_finger: None,
    }
}

fn stable_robust(r: RobustReport) -> RobustReport {
    RobustReport {
        probability: stable(r.probability),
        interval: [stable(r.interval[0]), stable(r.interval[1])],
        epsilon_mean: r.epsilon_mean.map(stable),
        position_sigma: stable(r.position_sigma),
        orientation_sigma: stable(r.orientation_sigma),
        friction_spread: stable(r.friction_spread),
        ..r
    }
}

fn third_finger_response(
    contacts: &[PlanarContact],
    mu: f64,
    req: &ThirdFingerRequest,
) -> Result<Option<ThirdFingerResponse>, InputError> {
    let [a, b] = contacts else {
        return Ok(None);
    };
    let r = third_finger(a, b, mu, &req.candidates, req.mu, req.external).map_err(|e| match e {
        MechanicsError::Contact {
            index,
            field,
            message,
        } if field.starts_with("candidate") => err(
            format!(
                "third_finger.candidates[{index}].{}",
                field.trim_start_matches("candidate ")
            ),
            message,
        ),
        MechanicsError::Parameter {
            field: "mu3",
            message,
        } => err("third_finger.mu", message),
        MechanicsError::Parameter {
            field: "external",
            message,
        } => err("third_finger.external", message),
        other => from_mechanics(other),
    })?;
    let two = |v: [f64; 2]| [stable(v[0]), stable(v[1])];
    let candidates = r
        .candidates
        .into_iter()
        .map(|c| ThirdFinger {
            point: two(c.point),
            normal: two(c.normal),
            direction_range: c.direction_range.map(two),
            direction_from_normal: c.direction_from_normal.map(two),
            magnitude_min: c.magnitude_min.map(stable),
            magnitude_max: c.magnitude_max.map(stable),
            region: c.region.into_iter().map(two).collect(),
            ..c
        })
        .collect();
    Ok(Some(ThirdFingerResponse {
        squeeze_holds: r.squeeze_holds,
        mu: stable(req.mu),
        external: req.external.map(|w| ExternalWrench {
            force: [stable(w.force.x), stable(w.force.y)],
            torque: stable(w.torque),
        }),
        feasible_locations: r.feasible_locations,
        candidates,
        conventions: THIRD_CONVENTIONS,
    }))
}

/// Evaluates one parsed grasp.
pub fn evaluate(req: &GraspRequest) -> Result<QualityResponse, InputError> {
    evaluate_with(req, None)
}

/// Evaluates one parsed grasp, with the robust figure when `robust` is given.
pub fn evaluate_with(
    req: &GraspRequest,
    robust: Option<&RobustParams>,
) -> Result<QualityResponse, InputError> {
    match req {
        GraspRequest::Spatial { contacts, params } => {
            check_params(params).map_err(from_mechanics)?;
            let frames = contacts
                .iter()
                .enumerate()
                .map(|(i, c)| contact_frame(i, c))
                .collect::<Result<Vec<_>, _>>()
                .map_err(from_mechanics)?;
            let set = wrenches_from_frames(&frames, params);
            let report = analyse(&set);
            let volume = volume_l1(&set);
            let v3 = |v: &Vector3<f64>| stable_vec(&[v.x, v.y, v.z]);
            let infos = frames
                .iter()
                .zip(contacts)
                .enumerate()
                .map(|(i, (f, c))| ContactInfo {
                    index: i,
                    point: v3(&f.point.coords),
                    normal: v3(&f.normal),
                    t1: Some(v3(&f.t1)),
                    t2: Some(v3(&f.t2)),
                    tangent_source: Some(if c.tangent.is_some() {
                        "given"
                    } else {
                        "default"
                    }),
                    wrenches: set.group(i).len(),
                })
                .collect();
            let nguyen = match contacts.as_slice() {
                [a, b] => nguyen_spatial(a, b, params.mu).ok(),
                _ => None,
            };
            let soft = params.model == ContactModel::Soft;
            let conventions = Conventions {
                space: "spatial",
                contact: params.model.name(),
                mu: stable(params.mu),
                friction_angle_deg: stable(params.mu.atan().to_degrees()),
                edges: params.edges,
                edge_formula: EDGE_FORMULA,
                tangent: DEFAULT_TANGENT,
                torque_scale: stable(params.torque_scale),
                center: v3(&params.center.coords),
                wrench: WRENCH,
                torsion: soft.then_some(TORSION),
                torsion_gamma: soft.then(|| {
                    stable(torsion_coefficient(
                        params.mu,
                        params.patch_radius.unwrap_or(0.0),
                    ))
                }),
                epsilon_l1: EPS_L1,
                epsilon_linf: EPS_LINF,
            };
            let mut out = respond(report, volume, conventions, infos, nguyen);
            if let Some(r) = robust {
                out.robust = Some(stable_robust(
                    robust_quality(contacts, params, r).map_err(from_mechanics)?,
                ));
            }
            Ok(out)
        }
        GraspRequest::Planar {
            contacts,
            params,
            third_finger: third,
        } => {
            check_planar_params(params).map_err(from_mechanics)?;
            let frames = contacts
                .iter()
                .enumerate()
                .map(|(i, c)| planar_frame(i, c))
                .collect::<Result<Vec<_>, _>>()
                .map_err(from_mechanics)?;
            let set = planar_wrenches_from_frames(&frames, params);
            let report = analyse(&set);
            let volume = volume_l1(&set);
            let infos = frames
                .iter()
                .enumerate()
                .map(|(i, f)| ContactInfo {
                    index: i,
                    point: stable_vec(&[f.point.x, f.point.y]),
                    normal: stable_vec(&[f.normal.x, f.normal.y]),
                    t1: None,
                    t2: None,
                    tangent_source: None,
                    wrenches: set.group(i).len(),
                })
                .collect();
            let nguyen = match contacts.as_slice() {
                [a, b] => nguyen_planar(a, b, params.mu).ok(),
                _ => None,
            };
            let conventions = Conventions {
                space: "planar",
                contact: params.model.name(),
                mu: stable(params.mu),
                friction_angle_deg: stable(params.mu.atan().to_degrees()),
                edges: 2,
                edge_formula: PLANAR_EDGES,
                tangent: "t = n rotated by +90 degrees",
                torque_scale: stable(params.torque_scale),
                center: stable_vec(&[params.center.x, params.center.y]),
                wrench: "w = [f ; torque_scale (p - center) x f], the cross product's z component",
                torsion: None,
                torsion_gamma: None,
                epsilon_l1: EPS_L1,
                epsilon_linf: EPS_LINF,
            };
            let mut out = respond(report, volume, conventions, infos, nguyen);
            if let Some(r) = robust {
                out.robust = Some(stable_robust(
                    robust_quality_planar(contacts, params, r).map_err(from_mechanics)?,
                ));
            }
            if let Some(t) = third {
                out.third_finger = third_finger_response(contacts, params.mu, t)?;
            }
            Ok(out)
        }
    }
}

/// Evaluates a JSON document (one grasp object, or a list of them) and returns the
/// pretty-printed JSON answer.
pub fn evaluate_json(text: &str) -> Result<String, InputError> {
    evaluate_json_with(text, None)
}

/// [`evaluate_json`], with the robust figure of every grasp when `robust` is given.
pub fn evaluate_json_with(text: &str, robust: Option<&RobustParams>) -> Result<String, InputError> {
    let v: Value =
        serde_json::from_str(text).map_err(|e| err("input", format!("invalid JSON: {e}")))?;
    let out = match &v {
        Value::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, g) in items.iter().enumerate() {
                let r = parse_grasp(g)
                    .and_then(|req| evaluate_with(&req, robust))
                    .map_err(|e| err(format!("grasp {i}: {}", e.path), e.message))?;
                out.push(r);
            }
            serde_json::to_string_pretty(&out)
        }
        other => {
            let r = evaluate_with(&parse_grasp(other)?, robust)?;
            serde_json::to_string_pretty(&r)
        }
    };
    out.map_err(|e| err("output", e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_contact_and_field() {
        let cases = [
            (
                r#"{"contacts": [{"point": [0,0,0], "normal": [0,0]}]}"#,
                "contacts[0].normal",
            ),
            (
                r#"{"contacts": [{"point": [0,0,1], "normal": [0,0,-1]}, {"point": [0,0,0], "normal": [0,0,0]}]}"#,
                "contacts[1].normal",
            ),
            (
                r#"{"contacts": [{"point": [0,0,0], "normal": [0,0,1]}], "mu": -1}"#,
                "mu",
            ),
            (
                r#"{"contacts": [{"point": [0,0,0], "normal": [0,0,1]}], "edges": 2}"#,
                "edges",
            ),
            (
                r#"{"contacts": [{"point": [0,0,0], "normal": [0,0,1]}], "mu_": 1}"#,
                "mu_",
            ),
            (
                r#"{"contacts": [{"point": [0,"a",0], "normal": [0,0,1]}]}"#,
                "contacts[0].point[1]",
            ),
            (
                r#"{"contacts": [{"point": [0,0,0], "normal": [0,0,1]}], "contact": "soft"}"#,
                "patch_radius",
            ),
            (r#"{"contacts": []}"#, "contacts"),
            (
                r#"[{"contacts": [{"point": [0,0,0], "normal": [0,0,1]}]}, {"contacts": 3}]"#,
                "grasp 1: contacts",
            ),
        ];
        for (text, path) in cases {
            let e = evaluate_json(text).unwrap_err();
            assert_eq!(e.path, path, "{text}: {e}");
        }
    }

    #[test]
    fn stable_rounding() {
        assert_eq!(stable(-0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(stable(0.1 + 0.2), 0.3);
        assert_eq!(stable(1.0 / 3.0), 0.333333333333);
    }
}
