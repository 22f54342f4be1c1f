//! The shapes the language itself knows (docs/LANGUAGE.md, problem files): `box`, `cylinder`,
//! `sphere`, `cone`, `capsule`, `plane`, and `rpy` for an object's pose. A builtin of the same name in the engine's registry
//! takes precedence.

use super::super::types::{BuiltinSig, ParamSig, Ty};
use units::Dim;

fn p(name: &str, ty: Ty, required: bool) -> ParamSig {
    ParamSig {
        name: name.to_string(),
        ty,
        required,
    }
}

fn length() -> Ty {
    Ty::Quantity(Dim::LENGTH)
}

fn lengths() -> Ty {
    Ty::List(Box::new(length()))
}

/// `at:` places a shape (a scene's obstacle) by its centre.
fn at() -> ParamSig {
    p("at", lengths(), false)
}

fn shape(name: &str, mut params: Vec<ParamSig>, doc: &str) -> BuiltinSig {
    params.push(at());
    BuiltinSig {
        name: name.to_string(),
        params,
        variadic: None,
        returns: Ty::Any,
        doc: doc.to_string(),
    }
}

/// The shape constructors.
pub fn shape_signatures() -> Vec<BuiltinSig> {
    vec![
        shape(
            "box",
            vec![p("size", lengths(), true)],
            "a box of edge lengths [x, y, z]",
        ),
        shape(
            "cylinder",
            vec![p("diameter", length(), true), p("length", length(), true)],
            "a cylinder along its axis",
        ),
        shape("sphere", vec![p("diameter", length(), true)], "a sphere"),
        shape(
            "cone",
            vec![p("diameter", length(), true), p("length", length(), true)],
            "a cone: base diameter and height",
        ),
        shape(
            "capsule",
            vec![p("diameter", length(), true), p("length", length(), true)],
            "a capsule: diameter and overall length",
        ),
        shape(
            "rpy",
            vec![
                p("roll", Ty::Quantity(Dim::ANGLE), false),
                p("pitch", Ty::Quantity(Dim::ANGLE), false),
                p("yaw", Ty::Quantity(Dim::ANGLE), false),
            ],
            "an object's pose: turned about the world's x (roll), then y (pitch), then z (yaw), then moved by `at`",
        ),
        BuiltinSig {
            name: "plane".into(),
            params: vec![
                p("x", length(), false),
                p("y", length(), false),
                p("z", length(), false),
                p(
                    "normal",
                    Ty::List(Box::new(Ty::Quantity(Dim::DIMENSIONLESS))),
                    false,
                ),
            ],
            variadic: None,
            returns: Ty::Any,
            doc: "a support plane: `plane(z: 0 mm)`".into(),
        },
    ]
}
