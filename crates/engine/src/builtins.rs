//! Functions rules may call. The engine knows them only through the [`Builtin`] trait and a
//! [`Registry`]; it provides the pure mathematical ones itself ([`Registry::with_math`]). Solver
//! builtins (geometry, mechanics) are registered by `builtins` and reach the problem's
//! object model through the opaque extension in [`CallContext`].

use std::any::Any;
use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use dsl::types::{BuiltinSig, ParamSig, Ty};
use units::{Dim, Quantity};

use super::value::{EntityRef, Value};

/// Read access to working memory for builtins that take an entity (`face_pairs(object, ...)`).
pub trait FactSource {
    /// The current value of `entity.slot`, if known.
    fn fact(&self, entity: &EntityRef, slot: &str) -> Option<Value>;
}

/// What a builtin sees besides its arguments.
pub struct CallContext<'a> {
    /// Set by the layer above the engine (the problem), for solver builtins to downcast.
    pub ext: &'a dyn Any,
    /// The facts of working memory, for builtins that read facts beyond their arguments.
    pub facts: &'a dyn FactSource,
}

/// The evaluated arguments of one call, one slot per declared parameter, plus variadic extras.
#[derive(Clone, Debug)]
pub struct Args<'a> {
    /// The builtin's signature, which names the parameters.
    pub sig: &'a BuiltinSig,
    /// `params[i]` is the value of `sig.params[i]`, or `None` if it was not given.
    pub params: &'a [Option<Value>],
    /// Further positional arguments of a variadic builtin.
    pub rest: &'a [Value],
}

impl Args<'_> {
    /// The argument for parameter `name`.
    pub fn get(&self, name: &str) -> Option<&Value> {
        let i = self.sig.params.iter().position(|p| p.name == name)?;
        self.params.get(i)?.as_ref()
    }

    /// The argument for parameter `name`, which must be given.
    pub fn required(&self, name: &str) -> Result<&Value, BuiltinError> {
        self.get(name).ok_or_else(|| BuiltinError::BadArgument {
            param: name.to_string(),
            message: "missing".into(),
        })
    }

    /// A quantity argument.
    pub fn quantity(&self, name: &str) -> Result<Quantity, BuiltinError> {
        let v = self.required(name)?;
        v.as_quantity().ok_or_else(|| BuiltinError::BadArgument {
            param: name.to_string(),
            message: format!("expected a number, got {}", v.type_name()),
        })
    }

    /// An optional quantity argument.
    pub fn quantity_or(&self, name: &str, default: Quantity) -> Result<Quantity, BuiltinError> {
        match self.get(name) {
            None => Ok(default),
            Some(_) => self.quantity(name),
        }
    }

    /// All positional values in order: declared parameters that were given, then the rest.
    pub fn positional(&self) -> Vec<&Value> {
        self.params
            .iter()
            .flatten()
            .chain(self.rest.iter())
            .collect()
    }
}

/// Why a builtin returned no value. The condition that called it does not hold, and the
/// message is kept for `why-not`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuiltinError {
    /// The answer is not known (e.g. the object has no geometry to measure).
    #[error("not known: {0}")]
    Unknown(String),
    #[error("argument `{param}`: {message}")]
    /// An argument is not what the builtin accepts.
    BadArgument {
        /// The parameter's name.
        param: String,
        /// What is wrong with it.
        message: String,
    },
    #[error("{0}")]
    /// The builtin failed for another reason (the message says why).
    Failed(String),
}

/// A function callable from rules.
pub trait Builtin: Send + Sync {
    /// Name, parameters and result type (the checker reads these).
    fn signature(&self) -> &BuiltinSig;
    /// Computes the result from evaluated arguments.
    fn call(&self, args: &Args<'_>, ctx: &CallContext<'_>) -> Result<Value, BuiltinError>;
    /// True for costly pure functions: one inference calls them once per distinct argument list.
    fn cacheable(&self) -> bool {
        false
    }
}

type BuiltinFn = dyn Fn(&Args<'_>, &CallContext<'_>) -> Result<Value, BuiltinError> + Send + Sync;

/// A builtin made of a signature and a closure.
pub struct FnBuiltin {
    sig: BuiltinSig,
    cacheable: bool,
    f: Box<BuiltinFn>,
}

impl FnBuiltin {
    /// A builtin with this signature, computed by `f`.
    pub fn new(
        sig: BuiltinSig,
        f: impl Fn(&Args<'_>, &CallContext<'_>) -> Result<Value, BuiltinError> + Send + Sync + 'static,
    ) -> FnBuiltin {
        FnBuiltin {
            sig,
            cacheable: false,
            f: Box::new(f),
        }
    }

    /// Marks the builtin as costly and pure (see [`Builtin::cacheable`]).
    pub fn cached(mut self) -> FnBuiltin {
        self.cacheable = true;
        self
    }
}

impl Builtin for FnBuiltin {
    fn signature(&self) -> &BuiltinSig {
        &self.sig
    }
    fn call(&self, args: &Args<'_>, ctx: &CallContext<'_>) -> Result<Value, BuiltinError> {
        (self.f)(args, ctx)
    }
    fn cacheable(&self) -> bool {
        self.cacheable
    }
}

/// The builtins rules may call, by name.
#[derive(Clone, Default)]
pub struct Registry {
    map: BTreeMap<String, Arc<dyn Builtin>>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.map.keys()).finish()
    }
}

impl Registry {
    /// An empty registry.
    pub fn new() -> Registry {
        Registry::default()
    }

    /// The engine's pure mathematical builtins: abs, min, max, sqrt, atan, atan2, tan, sin,
    /// cos, count, sum, floor, ceil, clamp.
    pub fn with_math() -> Registry {
        let mut r = Registry::new();
        for b in math_builtins() {
            r.register(b);
        }
        r
    }

    /// Adds a builtin, replacing one of the same name.
    pub fn register(&mut self, builtin: impl Builtin + 'static) {
        let name = builtin.signature().name.clone();
        self.map.insert(name, Arc::new(builtin));
    }

    /// The builtin registered under `name`.
    pub fn get(&self, name: &str) -> Option<&Arc<dyn Builtin>> {
        self.map.get(name)
    }

    /// Every signature, sorted by name (for the checker's environment).
    pub fn signatures(&self) -> Vec<BuiltinSig> {
        self.map.values().map(|b| b.signature().clone()).collect()
    }

    /// Every name, sorted.
    pub fn names(&self) -> Vec<&str> {
        self.map.keys().map(String::as_str).collect()
    }
}

// ---------------------------------------------------------------------------------------------
// Mathematical builtins

fn param(name: &str, ty: Ty) -> ParamSig {
    ParamSig {
        name: name.to_string(),
        ty,
        required: true,
    }
}

fn sig(
    name: &str,
    params: Vec<ParamSig>,
    variadic: Option<Ty>,
    returns: Ty,
    doc: &str,
) -> BuiltinSig {
    BuiltinSig {
        name: name.to_string(),
        params,
        variadic,
        returns,
        doc: doc.to_string(),
    }
}

fn bad(param: &str, message: impl Into<String>) -> BuiltinError {
    BuiltinError::BadArgument {
        param: param.to_string(),
        message: message.into(),
    }
}

fn num(v: &Value, param: &str) -> Result<Quantity, BuiltinError> {
    v.as_quantity()
        .ok_or_else(|| bad(param, format!("expected a number, got {}", v.type_name())))
}

fn finite(q: Quantity, what: &str) -> Result<Value, BuiltinError> {
    if q.value.is_finite() {
        Ok(Value::Quantity(q))
    } else {
        Err(BuiltinError::Failed(format!(
            "{what}: result is not finite"
        )))
    }
}

/// Numbers to reduce: the variadic arguments, or the elements of a single list argument.
fn numbers(args: &Args<'_>) -> Result<Vec<Quantity>, BuiltinError> {
    let pos = args.positional();
    let items: Vec<&Value> = match pos.as_slice() {
        [Value::List(xs)] => xs.iter().collect(),
        _ => pos,
    };
    let mut out = Vec::with_capacity(items.len());
    for v in items {
        out.push(num(v, "x")?);
    }
    if let Some(first) = out.first()
        && let Some(other) = out.iter().find(|q| q.dim != first.dim)
    {
        return Err(bad(
            "x",
            format!("mixed dimensions: {} and {}", first.dim, other.dim),
        ));
    }
    Ok(out)
}

fn extreme(args: &Args<'_>, pick_max: bool) -> Result<Value, BuiltinError> {
    let xs = numbers(args)?;
    let mut best: Option<Quantity> = None;
    for q in xs {
        best = Some(match best {
            None => q,
            Some(b) if (pick_max && q.value > b.value) || (!pick_max && q.value < b.value) => q,
            Some(b) => b,
        });
    }
    best.map(Value::Quantity)
        .ok_or_else(|| BuiltinError::Unknown("no values".into()))
}

fn angle_in(v: &Value, param: &str) -> Result<f64, BuiltinError> {
    let q = num(v, param)?;
    if q.dim == Dim::ANGLE || q.dim.is_dimensionless() {
        Ok(q.value)
    } else {
        Err(bad(param, format!("expected an angle, got {}", q.dim)))
    }
}

fn unary(
    name: &'static str,
    ty: Ty,
    returns: Ty,
    doc: &str,
    f: fn(&Value) -> Result<Value, BuiltinError>,
) -> FnBuiltin {
    FnBuiltin::new(
        sig(name, vec![param("x", ty)], None, returns, doc),
        move |a, _| f(a.required("x")?),
    )
}

fn math_builtins() -> Vec<FnBuiltin> {
    let scalar = Ty::Quantity(Dim::DIMENSIONLESS);
    let angle = Ty::Quantity(Dim::ANGLE);
    vec![
        unary("abs", Ty::Any, Ty::SameAsArg(0), "absolute value", |v| {
            let q = num(v, "x")?;
            Ok(Value::Quantity(Quantity::new(q.value.abs(), q.dim)))
        }),
        FnBuiltin::new(
            sig(
                "min",
                vec![param("x", Ty::Any)],
                Some(Ty::SameAsArg(0)),
                Ty::SameAsArg(0),
                "the smallest of the arguments (or of one list)",
            ),
            |a, _| extreme(a, false),
        ),
        FnBuiltin::new(
            sig(
                "max",
                vec![param("x", Ty::Any)],
                Some(Ty::SameAsArg(0)),
                Ty::SameAsArg(0),
                "the largest of the arguments (or of one list)",
            ),
            |a, _| extreme(a, true),
        ),
        FnBuiltin::new(
            sig(
                "sum",
                vec![param("xs", Ty::List(Box::new(Ty::Any)))],
                None,
                Ty::Any,
                "the sum of a list of numbers of one dimension",
            ),
            |a, _| {
                let xs = numbers(a)?;
                let dim = xs.first().map(|q| q.dim).unwrap_or(Dim::DIMENSIONLESS);
                finite(Quantity::new(xs.iter().map(|q| q.value).sum(), dim), "sum")
            },
        ),
        unary(
            "sqrt",
            Ty::Any,
            Ty::Any,
            "square root (halves the dimension)",
            |v| {
                let q = num(v, "x")?;
                let d = q.dim;
                if d.length % 2 != 0 || d.mass % 2 != 0 || d.time % 2 != 0 || d.angle % 2 != 0 {
                    return Err(bad("x", format!("the square root of {d} has no dimension")));
                }
                if q.value < 0.0 {
                    return Err(bad("x", "negative"));
                }
                let half = Dim::new(d.length / 2, d.mass / 2, d.time / 2, d.angle / 2);
                finite(Quantity::new(q.value.sqrt(), half), "sqrt")
            },
        ),
        unary(
            "atan",
            scalar.clone(),
            angle.clone(),
            "arc tangent, as an angle",
            |v| {
                let q = num(v, "x")?;
                if !q.dim.is_dimensionless() {
                    return Err(bad("x", format!("expected a plain number, got {}", q.dim)));
                }
                finite(Quantity::radians(q.value.atan()), "atan")
            },
        ),
        FnBuiltin::new(
            sig(
                "atan2",
                vec![param("y", Ty::Any), param("x", Ty::SameAsArg(0))],
                None,
                angle.clone(),
                "the angle of the vector (x, y)",
            ),
            |a, _| {
                let y = a.quantity("y")?;
                let x = a.quantity("x")?;
                if x.dim != y.dim {
                    return Err(bad("x", format!("{} against {}", x.dim, y.dim)));
                }
                finite(Quantity::radians(y.value.atan2(x.value)), "atan2")
            },
        ),
        unary(
            "tan",
            angle.clone(),
            scalar.clone(),
            "tangent of an angle",
            |v| finite(Quantity::scalar(angle_in(v, "x")?.tan()), "tan"),
        ),
        unary(
            "sin",
            angle.clone(),
            scalar.clone(),
            "sine of an angle",
            |v| finite(Quantity::scalar(angle_in(v, "x")?.sin()), "sin"),
        ),
        unary("cos", angle, scalar.clone(), "cosine of an angle", |v| {
            finite(Quantity::scalar(angle_in(v, "x")?.cos()), "cos")
        }),
        unary(
            "count",
            Ty::List(Box::new(Ty::Any)),
            scalar,
            "number of elements of a list",
            |v| match v {
                Value::List(xs) => Ok(Value::scalar(xs.len() as f64)),
                other => Err(bad(
                    "x",
                    format!("expected a list, got {}", other.type_name()),
                )),
            },
        ),
        unary(
            "floor",
            Ty::Any,
            Ty::SameAsArg(0),
            "round down (in SI units)",
            |v| {
                let q = num(v, "x")?;
                Ok(Value::Quantity(Quantity::new(q.value.floor(), q.dim)))
            },
        ),
        unary(
            "ceil",
            Ty::Any,
            Ty::SameAsArg(0),
            "round up (in SI units)",
            |v| {
                let q = num(v, "x")?;
                Ok(Value::Quantity(Quantity::new(q.value.ceil(), q.dim)))
            },
        ),
        FnBuiltin::new(
            sig(
                "clamp",
                vec![
                    param("x", Ty::Any),
                    param("lo", Ty::SameAsArg(0)),
                    param("hi", Ty::SameAsArg(0)),
                ],
                None,
                Ty::SameAsArg(0),
                "x limited to lo .. hi",
            ),
            |a, _| {
                let x = a.quantity("x")?;
                let lo = a.quantity("lo")?;
                let hi = a.quantity("hi")?;
                if x.dim != lo.dim || x.dim != hi.dim {
                    return Err(bad("lo", "dimensions differ"));
                }
                Ok(Value::Quantity(Quantity::new(
                    x.value.max(lo.value).min(hi.value),
                    x.dim,
                )))
            },
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    struct NoFacts;
    impl FactSource for NoFacts {
        fn fact(&self, _: &EntityRef, _: &str) -> Option<Value> {
            None
        }
    }

    fn call(r: &Registry, name: &str, args: Vec<Value>) -> Result<Value, BuiltinError> {
        let b = r.get(name).unwrap();
        let sig = b.signature();
        let n = sig.params.len().min(args.len());
        let params: Vec<Option<Value>> = (0..sig.params.len())
            .map(|i| args.get(i).filter(|_| i < n).cloned())
            .collect();
        let rest = &args[n..];
        let a = Args {
            sig,
            params: &params,
            rest,
        };
        b.call(
            &a,
            &CallContext {
                ext: &(),
                facts: &NoFacts,
            },
        )
    }

    #[test]
    fn math() {
        let r = Registry::with_math();
        let mm = |v: f64| Value::Quantity(Quantity::meters(v / 1000.0));
        assert_eq!(
            call(&r, "max", vec![mm(3.0), mm(5.0), mm(4.0)]),
            Ok(mm(5.0))
        );
        assert_eq!(
            call(&r, "min", vec![Value::list(vec![mm(3.0), mm(1.0)])]),
            Ok(mm(1.0))
        );
        assert!(call(&r, "min", vec![mm(3.0), Value::scalar(1.0)]).is_err());
        let a = call(&r, "atan", vec![Value::scalar(1.0)]).unwrap();
        assert_eq!(
            a,
            Value::Quantity(Quantity::radians(std::f64::consts::FRAC_PI_4))
        );
        let t = call(&r, "tan", vec![a]).unwrap().as_quantity().unwrap();
        assert!((t.value - 1.0).abs() < 1e-12);
        let area = Value::Quantity(Quantity::new(4.0, Dim::AREA));
        assert_eq!(
            call(&r, "sqrt", vec![area]),
            Ok(Value::Quantity(Quantity::meters(2.0)))
        );
        assert!(call(&r, "sqrt", vec![mm(4.0)]).is_err());
        assert_eq!(
            call(&r, "count", vec![Value::list(vec![mm(1.0), mm(2.0)])]),
            Ok(Value::scalar(2.0))
        );
        assert_eq!(r.signatures().len(), r.names().len());
        assert!(r.names().windows(2).all(|w| w[0] < w[1]));
    }
}
