//! Values of facts and expressions, and where facts came from.

use std::cmp::Ordering;
use std::fmt;
use std::sync::Arc;

use serde::ser::{SerializeMap, SerializeStruct};
use serde::{Serialize, Serializer};

use units::{Dim, Quantity, format_number};

/// Shared, immutable text: names of entities, slots, symbols, rules.
pub type Name = Arc<str>;

/// A taxonomy node as a value: `cutkosky.precision` (serialised as that string).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeRef {
    /// The taxonomy's name.
    pub taxonomy: Name,
    /// The node's name.
    pub node: Name,
}

impl NodeRef {
    /// The node `taxonomy.node`.
    pub fn new(taxonomy: &str, node: &str) -> NodeRef {
        NodeRef {
            taxonomy: Name::from(taxonomy),
            node: Name::from(node),
        }
    }
}

impl Serialize for NodeRef {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl fmt::Display for NodeRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.taxonomy, self.node)
    }
}

/// An entity as a value: the `object`, or one `obstacle` named `wall`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct EntityRef {
    /// The entity kind (`object`, `obstacle`).
    pub kind: Name,
    /// The entity's name.
    pub name: Name,
}

impl fmt::Display for EntityRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.kind, self.name)
    }
}

/// A value in working memory or computed by an expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number with a dimension (SI inside); plain numbers and percentages are dimensionless.
    Quantity(Quantity),
    /// A condition's value.
    Bool(bool),
    /// A bare word: `low`, `cylinder`, `parallel_jaw`.
    Symbol(Name),
    /// A quoted string.
    Str(Name),
    /// A taxonomy node.
    Node(NodeRef),
    /// A list of values.
    List(Arc<[Value]>),
    /// Inclusive at both ends.
    Range(Arc<(Value, Value)>),
    /// Named fields in a fixed order (builtin results such as a face pair).
    Record(Arc<[(Name, Value)]>),
    /// An entity (a builtin's argument, an `exists` binding).
    Entity(EntityRef),
}

impl Value {
    /// A plain (dimensionless) number.
    pub fn scalar(v: f64) -> Value {
        Value::Quantity(Quantity::scalar(v))
    }

    /// A quantity of `value` (SI) and dimension `dim`.
    pub fn quantity(value: f64, dim: Dim) -> Value {
        Value::Quantity(Quantity::new(value, dim))
    }

    /// The symbol (bare word) `s`.
    pub fn symbol(s: &str) -> Value {
        Value::Symbol(Name::from(s))
    }

    /// The string `s`.
    pub fn string(s: &str) -> Value {
        Value::Str(Name::from(s))
    }

    /// A list of these items.
    pub fn list(items: Vec<Value>) -> Value {
        Value::List(Arc::from(items))
    }

    /// The inclusive range `lo .. hi`.
    pub fn range(lo: Value, hi: Value) -> Value {
        Value::Range(Arc::new((lo, hi)))
    }

    /// A record of these fields, in this order.
    pub fn record(fields: Vec<(&str, Value)>) -> Value {
        Value::Record(
            fields
                .into_iter()
                .map(|(k, v)| (Name::from(k), v))
                .collect::<Vec<_>>()
                .into(),
        )
    }

    /// What kind of value this is, for messages: `length`, `bool`, `symbol`, `list`.
    pub fn type_name(&self) -> String {
        match self {
            Value::Quantity(q) => q.dim.to_string(),
            Value::Bool(_) => "bool".into(),
            Value::Symbol(_) => "symbol".into(),
            Value::Str(_) => "string".into(),
            Value::Node(_) => "node".into(),
            Value::List(_) => "list".into(),
            Value::Range(_) => "range".into(),
            Value::Record(_) => "record".into(),
            Value::Entity(e) => e.kind.to_string(),
        }
    }

    /// The quantity, if this is one.
    pub fn as_quantity(&self) -> Option<Quantity> {
        match self {
            Value::Quantity(q) => Some(*q),
            _ => None,
        }
    }

    /// The boolean, if this is one.
    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Value::Bool(b) => Some(*b),
            _ => None,
        }
    }

    /// The text of a symbol or string.
    pub fn as_text(&self) -> Option<&str> {
        match self {
            Value::Symbol(s) | Value::Str(s) => Some(s),
            _ => None,
        }
    }

    /// The items, if this is a list.
    pub fn as_list(&self) -> Option<&[Value]> {
        match self {
            Value::List(xs) => Some(xs),
            _ => None,
        }
    }

    /// The node, if this is one.
    pub fn as_node(&self) -> Option<&NodeRef> {
        match self {
            Value::Node(n) => Some(n),
            _ => None,
        }
    }

    /// A field of a record.
    pub fn field(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Record(fields) => fields.iter().find(|(k, _)| &**k == name).map(|(_, v)| v),
            _ => None,
        }
    }

    /// Equality as the language defines it: quantities of one dimension compare with a relative
    /// tolerance of 1e-9 (so `85 mm == 0.085 m`), a symbol equals a string of the same text,
    /// lists compare element-wise. Values of incomparable types are an error.
    pub fn equals(&self, other: &Value) -> Result<bool, CompareError> {
        match (self, other) {
            (Value::Quantity(a), Value::Quantity(b)) => {
                if !same_dim(a, b) {
                    return Err(CompareError::dimensions(a, b));
                }
                Ok(approx_eq(a.value, b.value))
            }
            (Value::Bool(a), Value::Bool(b)) => Ok(a == b),
            (Value::Symbol(a) | Value::Str(a), Value::Symbol(b) | Value::Str(b)) => Ok(a == b),
            (Value::Node(a), Value::Node(b)) => Ok(a == b),
            (Value::Entity(a), Value::Entity(b)) => Ok(a == b),
            (Value::List(a), Value::List(b)) => {
                if a.len() != b.len() {
                    return Ok(false);
                }
                for (x, y) in a.iter().zip(b.iter()) {
                    if !x.equals(y)? {
                        return Ok(false);
                    }
                }
                Ok(true)
            }
            (Value::Range(a), Value::Range(b)) => Ok(a.0.equals(&b.0)? && a.1.equals(&b.1)?),
            (Value::Record(a), Value::Record(b)) => Ok(a == b),
            (a, b) => Err(CompareError::Types {
                left: a.type_name(),
                right: b.type_name(),
            }),
        }
    }

    /// Order for `<`, `<=`, `>`, `>=`: quantities of one dimension (with the tolerance of
    /// [`Value::equals`]), or texts alphabetically.
    pub fn compare(&self, other: &Value) -> Result<Ordering, CompareError> {
        match (self, other) {
            (Value::Quantity(a), Value::Quantity(b)) => {
                if !same_dim(a, b) {
                    return Err(CompareError::dimensions(a, b));
                }
                if approx_eq(a.value, b.value) {
                    Ok(Ordering::Equal)
                } else {
                    a.value
                        .partial_cmp(&b.value)
                        .ok_or(CompareError::NotANumber)
                }
            }
            (Value::Symbol(a) | Value::Str(a), Value::Symbol(b) | Value::Str(b)) => Ok(a.cmp(b)),
            (a, b) => Err(CompareError::Unordered {
                left: a.type_name(),
                right: b.type_name(),
            }),
        }
    }
}

/// Why two values cannot be compared ([`Value::equals`]) or ordered ([`Value::compare`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// Quantities of different dimensions: a mass and a length.
    #[error("cannot compare {left} with {right}")]
    Dimensions {
        /// The left side's dimension, as it prints.
        left: String,
        /// The right side's dimension.
        right: String,
    },
    /// Values of types that do not compare: a number and a symbol.
    #[error("cannot compare {left} with {right}")]
    Types {
        /// The left side's type ([`Value::type_name`]).
        left: String,
        /// The right side's type.
        right: String,
    },
    /// Values of types that have no order: two lists.
    #[error("cannot order {left} and {right}")]
    Unordered {
        /// The left side's type ([`Value::type_name`]).
        left: String,
        /// The right side's type.
        right: String,
    },
    /// A quantity that is not a number (NaN).
    #[error("cannot order NaN")]
    NotANumber,
}

impl CompareError {
    fn dimensions(a: &Quantity, b: &Quantity) -> CompareError {
        CompareError::Dimensions {
            left: a.dim.to_string(),
            right: b.dim.to_string(),
        }
    }
}

/// Same dimension, or one side is a plain zero: 0 is 0 in every unit (`object.length > 0`).
pub(crate) fn same_dim(a: &Quantity, b: &Quantity) -> bool {
    a.dim == b.dim
        || (a.value == 0.0 && a.dim.is_dimensionless())
        || (b.value == 0.0 && b.dim.is_dimensionless())
}

/// Relative tolerance 1e-9, absolute 1e-15 near zero.
pub(crate) fn approx_eq(a: f64, b: f64) -> bool {
    if a == b {
        return true;
    }
    let scale = a.abs().max(b.abs());
    (a - b).abs() <= 1e-9 * scale || (a - b).abs() <= 1e-15
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Quantity(q) => write!(f, "{q}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Symbol(s) => f.write_str(s),
            Value::Str(s) => write!(f, "\"{s}\""),
            Value::Node(n) => write!(f, "{n}"),
            Value::List(xs) => dsl::format::write_list(f, xs.iter()),
            Value::Range(r) => write!(f, "{} .. {}", r.0, r.1),
            Value::Record(fields) => {
                f.write_str("{")?;
                for (i, (k, v)) in fields.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{k}: {v}")?;
                }
                f.write_str("}")
            }
            Value::Entity(e) => write!(f, "{e}"),
        }
    }
}

impl Serialize for Value {
    /// Quantities as plain numbers in SI units; symbols, strings and nodes as strings
    /// (`"cutkosky.tripod"`); ranges as `{"lo": .., "hi": ..}`; records as objects; entities as
    /// `{"kind": .., "name": ..}`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Quantity(q) => {
                if q.value.is_finite() {
                    s.serialize_f64(q.value)
                } else {
                    s.serialize_str(&format_number(q.value, 6))
                }
            }
            Value::Bool(b) => s.serialize_bool(*b),
            Value::Symbol(x) | Value::Str(x) => s.serialize_str(x),
            Value::Node(n) => s.serialize_str(&n.to_string()),
            Value::List(xs) => xs.serialize(s),
            Value::Range(r) => {
                let mut st = s.serialize_struct("Range", 2)?;
                st.serialize_field("lo", &r.0)?;
                st.serialize_field("hi", &r.1)?;
                st.end()
            }
            Value::Record(fields) => {
                let mut m = s.serialize_map(Some(fields.len()))?;
                for (k, v) in fields.iter() {
                    m.serialize_entry(&**k, v)?;
                }
                m.end()
            }
            Value::Entity(e) => e.serialize(s),
        }
    }
}

/// A place in a source file, 1-based.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Location {
    /// The file's name as loaded.
    pub file: Name,
    /// The line, 1-based.
    pub line: u32,
    /// The column in characters, 1-based.
    pub col: u32,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// Byte offsets to lines and columns for one file's text.
#[derive(Clone, Debug)]
pub struct LineIndex {
    file: Name,
    text: Name,
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `text`, the contents of the file named `file`.
    pub fn new(file: &str, text: &str) -> LineIndex {
        let mut starts = vec![0];
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                starts.push(i + 1);
            }
        }
        LineIndex {
            file: Name::from(file),
            text: Name::from(text),
            starts,
        }
    }

    /// The file's name.
    pub fn file(&self) -> &Name {
        &self.file
    }

    /// The location of a byte offset (columns count characters, 1-based).
    pub fn locate(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let start = self.starts.get(line).copied().unwrap_or(0);
        let col = self
            .text
            .get(start..offset)
            .map(|s| s.chars().count())
            .unwrap_or(0);
        Location {
            file: self.file.clone(),
            line: u32::try_from(line + 1).unwrap_or(u32::MAX),
            col: u32::try_from(col + 1).unwrap_or(u32::MAX),
        }
    }
}

/// Where a fact came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Provenance {
    /// Stated in the problem file.
    Given {
        /// Where it is stated, when it is in a file.
        location: Option<Location>,
    },
    /// From a fact library of the knowledge base (a hand, a material).
    Library {
        /// What it is (`hand robotiq_2f85`).
        what: String,
        /// Where it is written.
        location: Option<Location>,
    },
    /// Derived (`derive`) or set (`set`) by a rule in a firing.
    Derived {
        /// The rule.
        rule: Name,
        /// The firing.
        firing: u32,
    },
    /// Computed by the problem loader or a builtin: geometry, the friction table, ...
    Computed {
        /// What computed it (`geometry`, `friction table`).
        by: String,
        /// More about how, if anything.
        detail: Option<String>,
    },
    /// A default, with the reason it applies.
    Default {
        /// Why the default applies.
        reason: String,
    },
}

impl fmt::Display for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Provenance::Given { location: Some(l) } => write!(f, "given at {l}"),
            Provenance::Given { location: None } => f.write_str("given"),
            Provenance::Library {
                what,
                location: Some(l),
            } => write!(f, "from {what} ({l})"),
            Provenance::Library {
                what,
                location: None,
            } => write!(f, "from {what}"),
            Provenance::Derived { rule, firing } => {
                write!(f, "derived by rule {rule} (firing #{firing})")
            }
            Provenance::Computed { by, detail: None } => write!(f, "computed by {by}"),
            Provenance::Computed {
                by,
                detail: Some(d),
            } => write!(f, "computed by {by}: {d}"),
            Provenance::Default { reason } => write!(f, "default: {reason}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equality_tolerates_unit_conversion() {
        let a = Value::Quantity(Quantity::with_unit(85.0, "mm").unwrap());
        let b = Value::Quantity(Quantity::meters(0.085));
        assert_eq!(a.equals(&b), Ok(true));
        assert_eq!(a.compare(&b), Ok(Ordering::Equal));
        let c = Value::Quantity(Quantity::kilograms(0.085));
        assert!(a.equals(&c).is_err());
        // A plain zero compares with any dimension.
        assert_eq!(a.compare(&Value::scalar(0.0)), Ok(Ordering::Greater));
        assert!(a.compare(&Value::scalar(1.0)).is_err());
        assert_eq!(Value::symbol("low").equals(&Value::string("low")), Ok(true));
        assert!(Value::symbol("low").equals(&Value::scalar(1.0)).is_err());
    }

    #[test]
    fn line_index_locates() {
        let li = LineIndex::new("f.rules", "ab\ncdé\nx");
        assert_eq!(li.locate(0).to_string(), "f.rules:1:1");
        assert_eq!(li.locate(3).to_string(), "f.rules:2:1");
        assert_eq!(li.locate(7).to_string(), "f.rules:2:4");
        assert_eq!(li.locate(8).to_string(), "f.rules:3:1");
        assert_eq!(li.locate(1000).to_string(), "f.rules:3:2");
    }

    #[test]
    fn json_shapes() {
        let v = Value::list(vec![
            Value::Quantity(Quantity::meters(0.085)),
            Value::Node(NodeRef::new("cutkosky", "tripod")),
            Value::range(Value::scalar(0.0), Value::scalar(1.0)),
        ]);
        assert_eq!(
            serde_json::to_string(&v).unwrap(),
            r#"[0.085,"cutkosky.tripod",{"lo":0.0,"hi":1.0}]"#
        );
        assert_eq!(v.to_string(), "[85 mm, cutkosky.tripod, 0 .. 1]");
    }
}
