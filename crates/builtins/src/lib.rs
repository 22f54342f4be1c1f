//! The solver functions the rules may call (face_pairs, graspability, grip_force, ...),
//! registered with the engine. The one place where the engine meets geometry and mechanics.
//!
//! [`registry`] is the full set: the engine's pure mathematics, the friction-table lookup, and
//! the solver builtins. Solver builtins reach the object model through the call context's
//! extension, which `Problem::infer` sets to the [`Problem`]; called without a problem (or for
//! an object given by facts only) they answer "not known", so the rule does not match.

#![warn(missing_docs)]

use std::sync::OnceLock;

use dsl::types::{BuiltinSig, ParamSig, Ty};
use engine::{BuiltinError, CallContext, FnBuiltin, Registry, Value};
use geometry::{FacePairParams, gripper_face_pairs};
use problem::Problem;
use units::{Dim, Quantity};

/// Facets merge neighbouring triangles whose normals differ by less than this (1 degree).
pub const FACET_ANGLE_TOLERANCE: f64 = std::f64::consts::PI / 180.0;

fn param(name: &str, ty: Ty, required: bool) -> ParamSig {
    ParamSig {
        name: name.to_string(),
        ty,
        required,
    }
}

fn problem<'a>(ctx: &'a CallContext<'_>) -> Result<&'a Problem, BuiltinError> {
    ctx.ext
        .downcast_ref::<Problem>()
        .ok_or_else(|| BuiltinError::Unknown("no problem is loaded".into()))
}

fn length(v: f64) -> Value {
    Value::Quantity(Quantity::meters(v))
}

/// The problem's hand pad [width, length] (m), 20 x 20 mm when the hand gives none.
fn hand_pad(p: &Problem) -> [f64; 2] {
    let items = p
        .fact("hand", "pad")
        .and_then(Value::as_list)
        .unwrap_or(&[]);
    match items
        .iter()
        .map(|v| v.as_quantity().map(|q| q.value))
        .collect::<Option<Vec<f64>>>()
        .as_deref()
    {
        Some([w, l]) if *w > 0.0 && *l > 0.0 => [*w, *l],
        _ => [0.02, 0.02],
    }
}

fn face_pair_record_ty() -> Ty {
    Ty::Record(vec![
        ("width".into(), Ty::Quantity(Dim::LENGTH)),
        ("angle".into(), Ty::Quantity(Dim::ANGLE)),
        ("area".into(), Ty::Quantity(Dim::AREA)),
    ])
}

/// `face_pairs(object, max_width: L, max_angle: A, min_width: L)`: pairs of nearly opposite
/// planar faces a parallel jaw can close on (the graspable face pairs of Thapa's "Automatic Grasping Techniques Used in Robot or Automatic
/// Machine to Grasp Intricate Solid Object"): faces whose
/// normals are within `max_angle` of opposite (psi < 2 atan mu for friction mu), at most
/// `max_width` apart. Only facets a pad can rest on count as faces (at least a tenth of the
/// hand's pad, see `geometry::gripper_face_pairs`), as in the grip planner. Largest overlap
/// first; each a record {width, angle, area}.
fn face_pairs_builtin() -> FnBuiltin {
    let sig = BuiltinSig {
        name: "face_pairs".into(),
        params: vec![
            param("object", Ty::Entity("object".into()), true),
            param("max_width", Ty::Quantity(Dim::LENGTH), true),
            param("max_angle", Ty::Quantity(Dim::ANGLE), false),
            param("min_width", Ty::Quantity(Dim::LENGTH), false),
        ],
        variadic: None,
        returns: Ty::List(Box::new(face_pair_record_ty())),
        doc: "opposite planar face pairs of the object a jaw can close on: {width, angle, area}, largest overlap first".into(),
    };
    FnBuiltin::new(sig, |args, ctx| {
        let p = problem(ctx)?;
        let Some(model) = &p.model else {
            return Err(BuiltinError::Unknown(
                "the object is given by facts, without geometry".into(),
            ));
        };
        let max_width = args.quantity("max_width")?.value;
        let max_angle = args
            .quantity_or("max_angle", Quantity::radians(2.0 * 0.5f64.atan()))?
            .value;
        let min_width = args.quantity_or("min_width", Quantity::meters(0.0))?.value;
        let params = FacePairParams {
            max_angle,
            min_width,
            max_width,
            min_overlap_area: 0.0,
            min_facet_area: 0.0,
        };
        // Only facets a pad can rest on count as faces (the planner's search): on a finely
        // tessellated curved mesh every triangle is a facet, and comparing them all takes
        // seconds and finds "faces" no pad can use.
        let pad = hand_pad(p);
        let (_, search) = gripper_face_pairs(model, FACET_ANGLE_TOLERANCE, pad, &params)
            .map_err(|e| BuiltinError::Failed(e.to_string()))?;
        let pairs = search.pairs;
        Ok(Value::list(
            pairs
                .iter()
                .map(|fp| {
                    Value::record(vec![
                        ("width", length(fp.width)),
                        ("angle", Value::Quantity(Quantity::radians(fp.psi))),
                        (
                            "area",
                            Value::Quantity(Quantity::new(fp.overlap_area, Dim::AREA)),
                        ),
                    ])
                })
                .collect(),
        ))
    })
    .cached()
}

/// `friction_coefficient(a, b)`: static friction between two materials from the friction table.
fn friction_builtin() -> FnBuiltin {
    let sig = BuiltinSig {
        name: "friction_coefficient".into(),
        params: vec![param("a", Ty::Symbol, true), param("b", Ty::Symbol, true)],
        variadic: None,
        returns: Ty::Quantity(Dim::DIMENSIONLESS),
        doc: "static friction between two materials, from the knowledge base's friction table"
            .into(),
    };
    FnBuiltin::new(sig, |args, ctx| {
        let p = problem(ctx)?;
        let text = |name: &str| -> Result<String, BuiltinError> {
            args.required(name)?
                .as_text()
                .map(str::to_string)
                .ok_or_else(|| BuiltinError::BadArgument {
                    param: name.into(),
                    message: "expected a material name".into(),
                })
        };
        let (a, b) = (text("a")?, text("b")?);
        p.friction
            .lookup(&a, &b)
            .map(|e| Value::scalar(e.mu))
            .ok_or_else(|| {
                BuiltinError::Unknown(format!("the friction table has no pair {a}, {b}"))
            })
    })
}

fn sig(name: &str, params: Vec<ParamSig>, returns: Ty, doc: &str) -> BuiltinSig {
    BuiltinSig {
        name: name.into(),
        params,
        variadic: None,
        returns,
        doc: doc.into(),
    }
}

fn scalar_arg(args: &engine::Args<'_>, name: &str) -> Result<f64, BuiltinError> {
    let q = args.quantity(name)?;
    if q.dim.is_dimensionless() {
        Ok(q.value)
    } else {
        Err(BuiltinError::BadArgument {
            param: name.into(),
            message: format!("expected a plain number, got {}", q.dim),
        })
    }
}

fn mechanics_error(e: mechanics::MechanicsError) -> BuiltinError {
    BuiltinError::Failed(e.to_string())
}

/// The optional `acceleration:`, `safety:` and `faces:` of the grip-force builtins.
fn load_args(args: &engine::Args<'_>) -> Result<(mechanics::slip::Load, u32), BuiltinError> {
    let mass = args.quantity("mass")?.value;
    let acceleration = args
        .quantity_or("acceleration", Quantity::new(0.0, Dim::ACCELERATION))?
        .value;
    let safety = args.quantity_or("safety", Quantity::scalar(1.0))?.value;
    let faces = args.quantity_or("faces", Quantity::scalar(2.0))?.value;
    if !(faces.is_finite() && faces >= 1.0 && faces.fract() == 0.0 && faces <= 64.0) {
        return Err(BuiltinError::BadArgument {
            param: "faces".into(),
            message: "a whole number of friction faces, 1 to 64".into(),
        });
    }
    Ok((
        mechanics::slip::Load {
            mass,
            acceleration,
            safety,
        },
        faces as u32,
    ))
}

fn load_params() -> Vec<ParamSig> {
    vec![
        param("mass", Ty::Quantity(Dim::MASS), true),
        param("mu", Ty::Quantity(Dim::DIMENSIONLESS), true),
        param("acceleration", Ty::Quantity(Dim::ACCELERATION), false),
        param("safety", Ty::Quantity(Dim::DIMENSIONLESS), false),
        param("faces", Ty::Quantity(Dim::DIMENSIONLESS), false),
    ]
}

/// The mechanics builtins: the graspability of a face pair (Fearing, "Simplified grasping and
/// manipulation with dextrous robot hands", 1986, as Thapa applies it) and the grip forces
/// against slip (the parallel-jaw force F >= m (g + a) S / (n mu) of gripper vendors' sizing
/// guides), computed by `mechanics`.
fn mechanics_builtins() -> Vec<FnBuiltin> {
    use mechanics::graspability::{graspable, max_vertex_angle, min_friction};
    use mechanics::slip::{PadPressure, rotational_grip, translational_grip};
    let angle = Ty::Quantity(Dim::ANGLE);
    let scalar = Ty::Quantity(Dim::DIMENSIONLESS);
    let force = Ty::Quantity(Dim::FORCE);
    let mut rot_params = load_params();
    rot_params.push(param("eccentricity", Ty::Quantity(Dim::LENGTH), true));
    rot_params.push(param("pad_radius", Ty::Quantity(Dim::LENGTH), true));
    rot_params.push(param(
        "pressure",
        Ty::OneOf(vec!["uniform".into(), "hertz".into()]),
        false,
    ));
    vec![
        FnBuiltin::new(
            sig(
                "graspable",
                vec![
                    param("angle", angle.clone(), true),
                    param("mu", scalar.clone(), true),
                ],
                Ty::Bool,
                "two fingers hold faces meeting at `angle` with friction `mu`: |angle| <= 2 atan mu (Fearing 1986)",
            ),
            |a, _| {
                let psi = a.quantity("angle")?.value;
                Ok(Value::Bool(graspable(psi, scalar_arg(a, "mu")?)))
            },
        ),
        FnBuiltin::new(
            sig(
                "min_friction",
                vec![param("angle", angle.clone(), true)],
                scalar.clone(),
                "the least friction that holds faces meeting at `angle`: tan(|angle| / 2)",
            ),
            |a, _| {
                let psi = a.quantity("angle")?.value;
                min_friction(psi).map(Value::scalar).ok_or_else(|| {
                    BuiltinError::Unknown("no friction holds faces at 180 degrees or more".into())
                })
            },
        ),
        FnBuiltin::new(
            sig(
                "max_vertex_angle",
                vec![param("mu", scalar.clone(), true)],
                angle,
                "the largest angle between two faces two fingers hold with friction `mu`: 2 atan mu",
            ),
            |a, _| {
                Ok(Value::Quantity(Quantity::radians(max_vertex_angle(
                    scalar_arg(a, "mu")?,
                ))))
            },
        ),
        FnBuiltin::new(
            sig(
                "grip_force",
                load_params(),
                force.clone(),
                "squeeze per jaw against translational slip: m (g + a) S / (n mu), n friction faces (default 2)",
            ),
            |a, _| {
                let (load, faces) = load_args(a)?;
                let g = translational_grip(load, faces, scalar_arg(a, "mu")?)
                    .map_err(mechanics_error)?;
                Ok(Value::Quantity(Quantity::newtons(g.per_jaw)))
            },
        ),
        FnBuiltin::new(
            sig(
                "rotational_grip_force",
                rot_params,
                force,
                "squeeze per jaw against rotational slip for a load `eccentricity` off the grip axis: m (g + a) d S / (n k mu a)",
            ),
            |a, _| {
                let (load, faces) = load_args(a)?;
                let pressure = match a.get("pressure").and_then(Value::as_text) {
                    None | Some("uniform") => PadPressure::Uniform,
                    Some("hertz") => PadPressure::Hertz,
                    Some(other) => {
                        return Err(BuiltinError::BadArgument {
                            param: "pressure".into(),
                            message: format!("uniform or hertz, not {other}"),
                        });
                    }
                };
                let g = rotational_grip(
                    load,
                    faces,
                    scalar_arg(a, "mu")?,
                    a.quantity("eccentricity")?.value,
                    a.quantity("pad_radius")?.value,
                    pressure,
                )
                .map_err(mechanics_error)?;
                Ok(Value::Quantity(Quantity::newtons(g.per_jaw)))
            },
        ),
    ]
}

/// Every builtin rules may call: the engine's mathematics, the friction table, geometry's face
/// pairs and mechanics' graspability and grip forces.
pub fn registry() -> Registry {
    let mut r = Registry::with_math();
    r.register(face_pairs_builtin());
    r.register(friction_builtin());
    for b in mechanics_builtins() {
        r.register(b);
    }
    r
}

/// The signatures of [`registry`], sorted by name, for the checker's environment.
pub fn signatures() -> Vec<BuiltinSig> {
    static SIGS: OnceLock<Vec<BuiltinSig>> = OnceLock::new();
    SIGS.get_or_init(|| registry().signatures()).clone()
}
