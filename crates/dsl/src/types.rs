//! The static types the checker reasons with: slot types from `slots` blocks and the signatures
//! of builtins. The engine's builtin registry describes each builtin with a [`BuiltinSig`], so the
//! checker can report unknown builtins, wrong argument names or counts, and unit mismatches
//! without knowing any solver.

use serde::Serialize;

use units::Dim;

/// A static type of the language.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Ty {
    /// A number with this dimension (dimensionless for plain numbers and percentages).
    Quantity(Dim),
    /// `true` or `false`.
    Bool,
    /// Any bare word: `low`, `cylinder`, `parallel_jaw`.
    Symbol,
    /// One of these symbols: `one_of(low, medium, high)`.
    OneOf(Vec<String>),
    /// A string.
    Str,
    /// A taxonomy node: `cutkosky.precision`.
    Node,
    /// An entity of this kind (`object`, `hand`, `obstacle`, ...).
    Entity(String),
    /// A list of elements of this type.
    List(Box<Ty>),
    /// A range `lo .. hi` of this type.
    Range(Box<Ty>),
    /// A record with named fields, e.g. one face pair: `{width: length, angle: angle, ...}`.
    Record(Vec<(String, Ty)>),
    /// The same type as argument `i` of the call (for `abs`, `min`, `max`).
    SameAsArg(usize),
    /// Not checked.
    Any,
}

impl std::fmt::Display for Ty {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Ty::Quantity(d) => write!(f, "{d}"),
            Ty::Bool => f.write_str("bool"),
            Ty::Symbol => f.write_str("symbol"),
            Ty::OneOf(xs) => write!(f, "one_of({})", xs.join(", ")),
            Ty::Str => f.write_str("string"),
            Ty::Node => f.write_str("node"),
            Ty::Entity(k) => write!(f, "{k}"),
            Ty::List(t) => write!(f, "list({t})"),
            Ty::Range(t) => write!(f, "range({t})"),
            Ty::Record(fields) => {
                f.write_str("{")?;
                for (i, (n, t)) in fields.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{n}: {t}")?;
                }
                f.write_str("}")
            }
            Ty::SameAsArg(i) => write!(f, "type of argument {}", i + 1),
            Ty::Any => f.write_str("any"),
        }
    }
}

/// One parameter of a builtin. Positional arguments fill parameters in order; named arguments
/// match by name.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamSig {
    /// The parameter's name, as a named argument writes it.
    pub name: String,
    /// Its type.
    pub ty: Ty,
    /// Whether a call must give it.
    pub required: bool,
}

/// The signature of a builtin function callable from rules.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BuiltinSig {
    /// The function's name.
    pub name: String,
    /// Its parameters, in order.
    pub params: Vec<ParamSig>,
    /// For `min(a, b, ...)`: any number of further positional arguments of this type.
    pub variadic: Option<Ty>,
    /// The type of its result.
    pub returns: Ty,
    /// One line for `help` and the checker's hints.
    pub doc: String,
}
