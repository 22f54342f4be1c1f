//! The object of a problem: its shape (primitive, mesh or facts), mass, material, and the facts
//! its geometry model gives.

use std::path::PathBuf;

use dsl::ast::{EntityDecl, Expr, ExprKind, Span};
use engine::{InputEntity, Provenance, Value, constant};
use geometry::{MassSpec, ObjectModel, Primitive};
use units::{Dim, Quantity};

use super::context::Ctx;
use super::error::ProblemError;

/// What the block says about the shape.
enum ShapeSpec {
    Primitive(Primitive, Span),
    Mesh { path: String, span: Span },
}

/// A primitive's dimension: a positive, finite length, refused at its own span under the name
/// the file gives it (`diameter`, not the radius the model is built from).
fn length_arg(ctx: &Ctx<'_>, e: &Expr, what: &str) -> Result<f64, ProblemError> {
    match constant(e, ctx.kb.taxonomies()) {
        Ok(Value::Quantity(q))
            if q.dim == Dim::LENGTH && !(q.value.is_finite() && q.value > 0.0) =>
        {
            Err(ctx.invalid(e.span, format!("{what} must be positive, got {q}")))
        }
        Ok(Value::Quantity(q)) if q.dim == Dim::LENGTH => Ok(q.value),
        Ok(v) => Err(ctx.invalid(
            e.span,
            format!("{what} must be a length, got {} ({v})", v.type_name()),
        )),
        Err(err) => Err(ctx.invalid(err.span, err.message)),
    }
}

/// A mass or density: positive and finite, refused at the value the file gives.
fn positive(
    ctx: &Ctx<'_>,
    p: &dsl::ast::Property,
    dim: Dim,
    what: &str,
) -> Result<Quantity, ProblemError> {
    let q = ctx.quantity(p, dim, what)?;
    if q.value.is_finite() && q.value > 0.0 {
        Ok(q)
    } else {
        Err(ctx.invalid(
            p.value.span,
            format!("{} must be positive, got {q}", p.key.name),
        ))
    }
}

/// `box(size: [x, y, z])`, `cylinder(diameter: d, length: l)`, `sphere(diameter: d)`,
/// `cone(diameter: d, length: l)`, `capsule(diameter: d, length: l)`; `radius:` may replace
/// `diameter:`; arguments may be positional in that order.
fn primitive(ctx: &Ctx<'_>, e: &Expr) -> Result<Primitive, ProblemError> {
    let ExprKind::Call { func, args } = &e.kind else {
        return Err(ctx.invalid(
            e.span,
            "`shape` takes a primitive: box(size: [x, y, z]), cylinder(diameter: .., length: ..), sphere(diameter: ..), cone(..), capsule(..)",
        ));
    };
    let shape = func.name.as_str();
    let params: &[&str] = match shape {
        "box" => &["size"],
        "sphere" => &["diameter"],
        "cylinder" | "cone" | "capsule" => &["diameter", "length"],
        other => {
            return Err(ctx.invalid(
                func.span,
                format!("unknown primitive `{other}` (box, cylinder, sphere, cone, capsule)"),
            ));
        }
    };
    let mut size: Option<[f64; 3]> = None;
    let mut diameter: Option<f64> = None;
    let mut length: Option<f64> = None;
    for (i, a) in args.iter().enumerate() {
        let name = match &a.name {
            Some(n) => n.name.as_str(),
            None => match params.get(i) {
                Some(p) => p,
                None => {
                    return Err(ctx.invalid(
                        a.span,
                        format!("{shape}(...) takes {} arguments", params.len()),
                    ));
                }
            },
        };
        match (shape, name) {
            ("box", "size") => {
                let v = constant(&a.value, ctx.kb.taxonomies())
                    .map_err(|e| ctx.invalid(e.span, e.message))?;
                size = Some(super::context::sizes3(ctx, &v, a.value.span, "size")?);
            }
            (_, "diameter") if shape != "box" => {
                diameter = Some(length_arg(ctx, &a.value, "diameter")?)
            }
            (_, "radius") if shape != "box" => {
                diameter = Some(2.0 * length_arg(ctx, &a.value, "radius")?)
            }
            (_, "length") if shape != "box" && shape != "sphere" => {
                length = Some(length_arg(ctx, &a.value, "length")?)
            }
            _ => {
                return Err(ctx.invalid(
                    a.span,
                    format!("{shape}(...) takes {}, not `{name}`", params.join(" and ")),
                ));
            }
        }
    }
    let missing = |p: &str| ctx.invalid(e.span, format!("{shape}(...) needs `{p}`"));
    let p = match shape {
        "box" => Primitive::Box {
            size: size.ok_or_else(|| missing("size"))?,
        },
        "sphere" => Primitive::Sphere {
            radius: diameter.ok_or_else(|| missing("diameter"))? / 2.0,
        },
        _ => {
            let radius = diameter.ok_or_else(|| missing("diameter"))? / 2.0;
            let length = length.ok_or_else(|| missing("length"))?;
            match shape {
                "cylinder" => Primitive::Cylinder { radius, length },
                "cone" => Primitive::Cone { radius, length },
                _ => Primitive::Capsule { radius, length },
            }
        }
    };
    Ok(p)
}

fn angle_arg(ctx: &Ctx<'_>, e: &Expr, what: &str) -> Result<f64, ProblemError> {
    match constant(e, ctx.kb.taxonomies()) {
        Ok(Value::Quantity(q)) if q.dim == Dim::ANGLE => Ok(q.value),
        Ok(v) => Err(ctx.invalid(
            e.span,
            format!("{what} must be an angle, got {} ({v})", v.type_name()),
        )),
        Err(err) => Err(ctx.invalid(err.span, err.message)),
    }
}

/// The farthest a pose may move an object (m).
const MAX_POSITION: f64 = 1e3;

/// The word that keeps a mesh in its file's orientation: `pose as_given`.
pub const AS_GIVEN: &str = "as_given";

/// `rpy(roll: .., pitch: .., yaw: .., at: [x, y, z])`: the object's model turned about the
/// fixed world axes x (roll), then y (pitch), then z (yaw), as URDF's `rpy` and ROS's
/// `quaternion_from_euler` do, then moved by `at`. Every argument is optional. `as_given`: the
/// model as the file has it (no resting pose).
fn pose(ctx: &Ctx<'_>, e: &Expr) -> Result<Placed, ProblemError> {
    let usage = "`pose` takes rpy(roll: A, pitch: A, yaw: A, at: [x, y, z]), e.g. `pose rpy(roll: 90 deg)`, or `as_given` (the mesh file's orientation)";
    if let ExprKind::Path(path) = &e.kind
        && let [only] = path.segments.as_slice()
        && only.name == AS_GIVEN
    {
        return Ok(Placed::AsGiven);
    }
    let ExprKind::Call { func, args } = &e.kind else {
        return Err(ctx.invalid(e.span, usage));
    };
    if func.name != "rpy" {
        return Err(ctx.invalid(func.span, usage));
    }
    const PARAMS: [&str; 4] = ["roll", "pitch", "yaw", "at"];
    let mut angles = [0.0; 3];
    let mut at = [0.0; 3];
    for (i, a) in args.iter().enumerate() {
        let name = match &a.name {
            Some(n) => n.name.as_str(),
            None => match PARAMS.get(i) {
                Some(p) => p,
                None => return Err(ctx.invalid(a.span, "rpy(...) takes 4 arguments")),
            },
        };
        match name {
            "roll" => angles[0] = angle_arg(ctx, &a.value, "roll")?,
            "pitch" => angles[1] = angle_arg(ctx, &a.value, "pitch")?,
            "yaw" => angles[2] = angle_arg(ctx, &a.value, "yaw")?,
            "at" => {
                let v = constant(&a.value, ctx.kb.taxonomies())
                    .map_err(|e| ctx.invalid(e.span, e.message))?;
                at = super::context::lengths3(ctx, &v, a.value.span, "at")?;
                // Beyond this the mesh's coordinates lose the precision grips need.
                if at.iter().any(|x| x.abs() > MAX_POSITION) {
                    return Err(ctx.invalid(
                        a.value.span,
                        "`at` places the object more than 1 km from the origin",
                    ));
                }
            }
            other => {
                return Err(ctx.invalid(
                    a.span,
                    format!("rpy(...) takes roll, pitch, yaw and at, not `{other}`"),
                ));
            }
        }
    }
    Ok(Placed::Rpy(Pose { angles, at }))
}

/// An object's pose as written: roll, pitch, yaw (rad) and where it is moved (m).
#[derive(Clone, Copy)]
struct Pose {
    angles: [f64; 3],
    at: [f64; 3],
}

/// What the block's `pose` says.
#[derive(Clone, Copy)]
enum Placed {
    Rpy(Pose),
    AsGiven,
}

/// What the plan says of the resting pose the loader chose.
fn resting_note(rest: &geometry::RestingPose, of: usize) -> String {
    let [x, y, z] = rest.normal;
    let ([r, p, w], at) = rest.rpy_at();
    format!(
        "resting pose: the mesh set down on its face with outward normal ({x:.3}, {y:.3}, {z:.3}) in the file's frame, probability {:.3}, the most probable of {of} stable poses (turned roll {:.2} deg, pitch {:.2} deg, yaw {:.2} deg, moved [{:.2}, {:.2}, {:.2}] mm); `pose {AS_GIVEN}` keeps the file's orientation, `prehensile poses FILE` lists the others",
        rest.probability,
        // + 0.0 turns -0 into 0.
        r.to_degrees() + 0.0,
        p.to_degrees() + 0.0,
        w.to_degrees() + 0.0,
        at[0] * 1e3 + 0.0,
        at[1] * 1e3 + 0.0,
        at[2] * 1e3 + 0.0,
    )
}

/// The object's entity, its model (for a primitive or a mesh) and the loader's notes.
pub(super) fn load(
    ctx: &Ctx<'_>,
    e: &EntityDecl,
) -> Result<(InputEntity, Option<ObjectModel>, Vec<String>), ProblemError> {
    let mut notes = Vec::new();
    let mut ent = InputEntity {
        kind: "object".into(),
        name: e.name.name.clone(),
        facts: Vec::new(),
    };
    ent.set("name", Value::string(&e.name.name), ctx.given(e.name.span));
    let Some(body) = &e.body else {
        return Err(ctx.invalid(
            e.span,
            format!(
                "object `{}` needs a block: its shape or mesh, mass and material",
                e.name.name
            ),
        ));
    };
    let mut shape: Option<ShapeSpec> = None;
    let mut scale: Option<f64> = None;
    let mut mass: Option<(Quantity, Span)> = None;
    let mut density: Option<(Quantity, Span)> = None;
    let mut placed: Option<(Placed, Span)> = None;
    for p in body {
        match p.key.name.as_str() {
            "shape" => {
                if shape.is_some() {
                    return Err(ctx.invalid(p.span, "an object has one shape or mesh"));
                }
                shape = Some(ShapeSpec::Primitive(primitive(ctx, &p.value)?, p.span));
            }
            "mesh" => {
                if shape.is_some() {
                    return Err(ctx.invalid(p.span, "an object has one shape or mesh"));
                }
                let ExprKind::Str(path) = &p.value.kind else {
                    return Err(ctx.invalid(p.value.span, "`mesh` takes a file name in quotes"));
                };
                shape = Some(ShapeSpec::Mesh {
                    path: path.clone(),
                    span: p.span,
                });
            }
            "scale" => {
                // `scale 1 mm`: metres per file unit; a plain number is metres per unit too.
                let v = ctx.value(p)?;
                match v.as_quantity() {
                    Some(q) if q.dim == Dim::LENGTH || q.dim.is_dimensionless() => {
                        scale = Some(q.value)
                    }
                    _ => {
                        return Err(ctx.invalid(
                            p.value.span,
                            "`scale` is the length of one file unit, e.g. `scale 1 mm`",
                        ));
                    }
                }
            }
            "mass" => mass = Some((positive(ctx, p, Dim::MASS, "mass")?, p.span)),
            "density" => density = Some((positive(ctx, p, Dim::DENSITY, "density")?, p.span)),
            "pose" => {
                if placed.is_some() {
                    return Err(ctx.invalid(p.span, "an object has one pose"));
                }
                placed = Some((pose(ctx, &p.value)?, p.span));
            }
            "material" => {
                let v = ctx.value(p)?;
                let Some(m) = v.as_text().map(str::to_string) else {
                    return Err(ctx.invalid(
                        p.value.span,
                        "`material` is a material name, e.g. `material wood`",
                    ));
                };
                ent.set("material", Value::symbol(&m), ctx.given(p.span));
                if ctx.kb.material(&m).is_none() {
                    notes.push(format!("material `{m}` is not in the library"));
                }
            }
            _ => {
                let v = ctx.value(p)?;
                ent.set(&p.key.name, v, ctx.given(p.span));
            }
        }
    }
    if let Some((m, span)) = mass {
        ent.set("mass", Value::Quantity(m), ctx.given(span));
    }
    if let Some((d, span)) = density {
        ent.set("density", Value::Quantity(d), ctx.given(span));
    }
    let Some(shape) = shape else {
        // Facts given directly: nothing to compute.
        if placed.is_some() {
            notes.push("the object has no shape or mesh, so its pose is not used".into());
        }
        return Ok((ent, None, notes));
    };
    let material_density = ent
        .get("material")
        .and_then(|m| m.as_text())
        .and_then(|m| ctx.kb.material(m))
        .and_then(|m| {
            m.get("density")
                .and_then(Value::as_quantity)
                .map(|q| (m.name.clone(), q.value))
        });
    let spec = match (mass, density, &material_density) {
        (Some((m, _)), Some((d, _)), _) => MassSpec::MassAndDensity {
            mass: m.value,
            density: d.value,
        },
        (Some((m, _)), None, _) => MassSpec::Mass(m.value),
        (None, Some((d, _)), _) => MassSpec::Density(d.value),
        (None, None, Some((name, d))) => {
            notes.push(format!(
                "no mass given: the density of {name} from the library"
            ));
            MassSpec::Density(*d)
        }
        (None, None, None) => MassSpec::Unspecified,
    };
    let (model, span, detail) = match shape {
        ShapeSpec::Primitive(p, span) => {
            let detail = format!("{} primitive", p.name());
            (ObjectModel::from_primitive(p, spec), span, detail)
        }
        ShapeSpec::Mesh { path, span } => {
            let full: PathBuf = match ctx.base_dir {
                Some(d) => d.join(&path),
                None => PathBuf::from(&path),
            };
            let scale = scale.unwrap_or_else(|| {
                notes.push("no scale given for the mesh: 1 file unit = 1 mm".into());
                0.001
            });
            (
                ObjectModel::from_mesh_file(&full, scale, spec),
                span,
                format!("mesh {path}"),
            )
        }
    };
    let mut model = model.map_err(|source| ProblemError::Geometry {
        file: ctx.file.to_string(),
        span,
        location: ctx.lines.locate(span.start),
        source: Box::new(source),
    })?;
    match placed {
        Some((Placed::Rpy(pose), _)) => {
            // Rigid motion: the shape facts (class, extents, mass) stay; where the part stands
            // changes.
            let [roll, pitch, yaw] = pose.angles;
            model = model.posed(roll, pitch, yaw, pose.at);
        }
        Some((Placed::AsGiven, _)) => {}
        // A primitive already rests on its base (axis vertical); a mesh file may hold the part
        // any way up.
        None if model.primitive().is_some() => {}
        None => match model.resting_poses() {
            Ok(poses) => match poses.first() {
                Some(rest) => {
                    notes.push(resting_note(rest, poses.len()));
                    model = model.transformed(&rest.transform);
                }
                None => notes.push(
                    "no stable resting pose found: the mesh keeps its file's orientation".into(),
                ),
            },
            Err(err) => notes.push(format!(
                "no resting pose ({err}): the mesh keeps its file's orientation"
            )),
        },
    }
    let facts = model.facts();
    for w in &facts.warnings {
        notes.push(format!("geometry: {w}"));
    }
    let computed = Provenance::Computed {
        by: "geometry".into(),
        detail: Some(detail),
    };
    let len = |v: f64| Value::Quantity(Quantity::meters(v));
    let is_primitive = model.primitive().is_some();
    let mut put = |slot: &str, v: Value| {
        // A fact written in the block wins over the model's.
        if ent.get(slot).is_none() {
            ent.set(slot, v, computed.clone());
        }
    };
    put(
        "primitive",
        Value::symbol(model.primitive().map(|p| p.name()).unwrap_or("mesh")),
    );
    put("shape_class", Value::symbol(facts.class.name()));
    put(
        "shape_fit",
        Value::scalar(if is_primitive { 1.0 } else { facts.score }),
    );
    put("length", len(facts.length));
    put("width", len(facts.width));
    put("thickness", len(facts.thickness));
    if let Some(d) = facts.diameter {
        put("diameter", len(d));
    }
    put(
        "volume",
        Value::Quantity(Quantity::new(facts.volume, Dim::VOLUME)),
    );
    put("mass", Value::Quantity(Quantity::kilograms(facts.mass)));
    put(
        "density",
        Value::Quantity(Quantity::new(facts.density, Dim::DENSITY)),
    );
    put("watertight", Value::Bool(facts.watertight));
    put("bodies", Value::scalar(facts.bodies as f64));
    Ok((ent, Some(model), notes))
}
