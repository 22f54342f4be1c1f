//! Evaluation of compiled expressions over working memory, with three-valued logic: a fact that
//! is not known makes a comparison unknown, `unknown and false` is false, `unknown or true` is
//! true, and a condition holds only when it is known to be true. Every fact read and builtin
//! called is recorded, for the activation key and for the explanation.

use std::any::Any;
use std::cmp::Ordering;

use units::Quantity;

use super::builtins::{Args, CallContext};
use super::ir::{ArithOp, CExpr, CmpOp};
use super::memory::{FactId, Memory};
use super::trace::{CallRecord, FailureDetail};
use super::value::{Name, Value, approx_eq};

/// Why an expression has no value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Missing {
    /// A fact (or entity) that is not known, by name: `task.dexterity`.
    Unknown(Name),
    /// A builtin that returned no value.
    Builtin { name: String, message: String },
    /// A type or arithmetic error (the checker should have caught most of these).
    Error(String),
    /// A value that does not exist, and why: `hand.palm[3]` of a list of three.
    Undefined { what: Name, why: String },
}

impl Missing {
    pub fn detail(&self) -> FailureDetail {
        match self {
            Missing::Unknown(what) => FailureDetail::Unknown { what: what.clone() },
            Missing::Builtin { name, message } => FailureDetail::Error {
                message: format!("{name}: {message}"),
            },
            Missing::Error(m) => FailureDetail::Error { message: m.clone() },
            Missing::Undefined { .. } => FailureDetail::Error {
                message: self.message(),
            },
        }
    }

    pub fn message(&self) -> String {
        match self {
            Missing::Unknown(what) => format!("{what} is not known"),
            Missing::Builtin { name, message } => format!("{name}: {message}"),
            Missing::Error(m) => m.clone(),
            Missing::Undefined { what, why } => format!("{what} is not known: {why}"),
        }
    }
}

/// A fact read during evaluation; `fact` is `None` when it was not known.
#[derive(Clone, Debug)]
pub(crate) struct Read {
    pub entity: u32,
    pub slot: Name,
    pub fact: Option<FactId>,
    pub version: u64,
}

/// Results of cacheable builtin calls within one inference.
#[derive(Default, Debug)]
pub(crate) struct CallCache {
    entries: Vec<(Name, Vec<Value>, Result<Value, Missing>)>,
}

pub(crate) struct Evaluator<'a, 'p> {
    pub mem: &'a Memory<'p>,
    pub ext: &'a dyn Any,
    pub locals: &'a mut Vec<Option<Value>>,
    pub reads: &'a mut Vec<Read>,
    pub calls: &'a mut Vec<CallRecord>,
    pub cache: &'a mut CallCache,
    /// Off while diagnosing a failed condition: nothing is recorded twice.
    pub record: bool,
}

type Ev = Result<Value, Missing>;

fn err<T>(msg: impl Into<String>) -> Result<T, Missing> {
    Err(Missing::Error(msg.into()))
}

impl Evaluator<'_, '_> {
    fn read_fact(&mut self, entity: u32, slot: &super::ir::SlotRef, what: &Name) -> Ev {
        let id = self.mem.lookup(entity, slot);
        let fact = id.and_then(|i| self.mem.fact(i));
        if self.record {
            self.reads.push(Read {
                entity,
                slot: slot.name.clone(),
                fact: id,
                version: fact.map(|f| f.version).unwrap_or(0),
            });
        }
        match fact {
            Some(f) => Ok(f.value.clone()),
            None => Err(Missing::Unknown(what.clone())),
        }
    }

    pub fn eval(&mut self, e: &CExpr) -> Ev {
        match e {
            CExpr::Const(v) => Ok(v.clone()),
            CExpr::Fact { entity, slot, text } => self.read_fact(*entity, slot, text),
            CExpr::Entity(id) => {
                if self.mem.is_present(*id) {
                    self.mem
                        .entity_ref(*id)
                        .map(Value::Entity)
                        .ok_or_else(|| Missing::Unknown("entity".into()))
                } else {
                    let kind = self
                        .mem
                        .prog
                        .roots
                        .get(*id as usize)
                        .map(|k| k.to_string())
                        .unwrap_or_default();
                    Err(Missing::Unknown(Name::from(format!("the {kind}").as_str())))
                }
            }
            CExpr::Local(i) => match self.locals.get(*i as usize) {
                Some(Some(v)) => Ok(v.clone()),
                _ => Err(Missing::Unknown("a local name".into())),
            },
            CExpr::Member { base, field, text } => {
                let b = self.eval(base)?;
                match &b {
                    Value::Entity(r) => {
                        let Some(id) = self.mem.find(r) else {
                            return Err(Missing::Unknown(text.clone()));
                        };
                        let what = Name::from(self.mem.fact_name(id, &field.name).as_str());
                        self.read_fact(id, field, &what)
                    }
                    Value::Record(_) => b.field(&field.name).cloned().ok_or_else(|| {
                        Missing::Error(format!("{text}: no field `{}`", field.name))
                    }),
                    Value::Range(r) => match &*field.name {
                        "lo" | "min" => Ok(r.0.clone()),
                        "hi" | "max" => Ok(r.1.clone()),
                        f => err(format!("{text}: a range has `lo` and `hi`, not `{f}`")),
                    },
                    other => err(format!(
                        "{text}: a {} has no field `{}`",
                        other.type_name(),
                        field.name
                    )),
                }
            }
            // Never itself unknown: an unknown fact makes it false. Other failures (a type
            // error in the entity's place) still propagate.
            CExpr::Known { fact, .. } => match self.eval(fact) {
                Ok(_) => Ok(Value::Bool(true)),
                Err(Missing::Unknown(_)) => Ok(Value::Bool(false)),
                Err(m) => Err(m),
            },
            CExpr::Index { base, index, text } => {
                let list = self.eval(base)?;
                let i = self.eval(index)?;
                match (&list, &i) {
                    (Value::List(_), Value::Quantity(_)) => {
                        element(&list, &i).map_err(|why| Missing::Undefined {
                            what: text.clone(),
                            why,
                        })
                    }
                    _ => err(format!(
                        "{text}: cannot index a {} with a {}",
                        list.type_name(),
                        i.type_name()
                    )),
                }
            }
            CExpr::List(xs) => {
                let mut out = Vec::with_capacity(xs.len());
                for x in xs {
                    out.push(self.eval(x)?);
                }
                Ok(Value::list(out))
            }
            CExpr::Range(lo, hi) => {
                let l = self.eval(lo)?;
                let h = self.eval(hi)?;
                Ok(Value::range(l, h))
            }
            CExpr::Neg(x) => match self.eval(x)? {
                Value::Quantity(q) => Ok(Value::Quantity(Quantity::new(-q.value, q.dim))),
                other => err(format!("cannot negate a {}", other.type_name())),
            },
            CExpr::Not(x) => match self.eval(x)? {
                Value::Bool(b) => Ok(Value::Bool(!b)),
                other => err(format!("`not` needs a bool, got {}", other.type_name())),
            },
            CExpr::And(a, b) => {
                let l = self.eval_bool(a);
                if l == Ok(false) {
                    return Ok(Value::Bool(false));
                }
                let r = self.eval_bool(b);
                match (l, r) {
                    (_, Ok(false)) => Ok(Value::Bool(false)),
                    (Ok(true), Ok(true)) => Ok(Value::Bool(true)),
                    (Err(m), _) | (_, Err(m)) => Err(m),
                    (Ok(false), _) => Ok(Value::Bool(false)),
                }
            }
            CExpr::Or(a, b) => {
                let l = self.eval_bool(a);
                if l == Ok(true) {
                    return Ok(Value::Bool(true));
                }
                let r = self.eval_bool(b);
                match (l, r) {
                    (_, Ok(true)) => Ok(Value::Bool(true)),
                    (Ok(false), Ok(false)) => Ok(Value::Bool(false)),
                    (Err(m), _) | (_, Err(m)) => Err(m),
                    (Ok(true), _) => Ok(Value::Bool(true)),
                }
            }
            CExpr::Cmp { op, lhs, rhs, .. } => {
                let l = self.eval(lhs)?;
                let r = self.eval(rhs)?;
                compare(*op, &l, &r).map(Value::Bool)
            }
            CExpr::In { lhs, rhs, .. } => {
                let l = self.eval(lhs)?;
                let r = self.eval(rhs)?;
                self.member(&l, &r).map(Value::Bool)
            }
            CExpr::Arith { op, lhs, rhs } => {
                let l = self.eval(lhs)?;
                let r = self.eval(rhs)?;
                arith(*op, &l, &r)
            }
            CExpr::Call {
                builtin,
                params,
                rest,
                ..
            } => {
                let mut pv = Vec::with_capacity(params.len());
                for p in params {
                    pv.push(match p {
                        Some(e) => Some(self.eval(e)?),
                        None => None,
                    });
                }
                let mut rv = Vec::with_capacity(rest.len());
                for e in rest {
                    rv.push(self.eval(e)?);
                }
                let b = &builtin.0;
                let sig = b.signature();
                let name = Name::from(sig.name.as_str());
                let cacheable = b.cacheable();
                let mut flat: Vec<Value> = Vec::new();
                if cacheable {
                    flat = pv
                        .iter()
                        .map(|v| v.clone().unwrap_or(Value::Bool(false)))
                        .chain(rv.iter().cloned())
                        .collect();
                    if let Some((_, _, res)) = self
                        .cache
                        .entries
                        .iter()
                        .find(|(n, a, _)| *n == name && *a == flat)
                    {
                        let res = res.clone();
                        self.record_call(sig, &pv, &rv, &res);
                        return res;
                    }
                }
                let ctx = CallContext {
                    ext: self.ext,
                    facts: self.mem,
                };
                let args = Args {
                    sig,
                    params: &pv,
                    rest: &rv,
                };
                let res = match b.call(&args, &ctx) {
                    Ok(v) => Ok(v),
                    Err(e) => Err(Missing::Builtin {
                        name: sig.name.clone(),
                        message: e.to_string(),
                    }),
                };
                if cacheable {
                    self.cache.entries.push((name, flat, res.clone()));
                }
                self.record_call(sig, &pv, &rv, &res);
                res
            }
        }
    }

    fn record_call(
        &mut self,
        sig: &dsl::types::BuiltinSig,
        params: &[Option<Value>],
        rest: &[Value],
        res: &Ev,
    ) {
        if !self.record {
            return;
        }
        let mut args: Vec<(String, Value)> = sig
            .params
            .iter()
            .zip(params.iter())
            .filter_map(|(p, v)| v.as_ref().map(|v| (p.name.clone(), v.clone())))
            .collect();
        for (i, v) in rest.iter().enumerate() {
            args.push((format!("#{}", sig.params.len() + i + 1), v.clone()));
        }
        self.calls.push(CallRecord {
            builtin: sig.name.clone(),
            args,
            result: res.as_ref().ok().cloned(),
            error: res.as_ref().err().map(Missing::message),
        });
    }

    pub fn eval_bool(&mut self, e: &CExpr) -> Result<bool, Missing> {
        match self.eval(e)? {
            Value::Bool(b) => Ok(b),
            other => err(format!(
                "expected a bool, got {} ({other})",
                other.type_name()
            )),
        }
    }

    /// `x in range`, `x in list`. A node is in a list of nodes when the list holds it or one of
    /// its ancestors (`cutkosky.tripod in [cutkosky.precision]` holds).
    fn member(&self, x: &Value, coll: &Value) -> Result<bool, Missing> {
        match coll {
            Value::Range(r) => {
                let lo = x.compare(&r.0).map_err(|e| Missing::Error(e.to_string()))?;
                let hi = x.compare(&r.1).map_err(|e| Missing::Error(e.to_string()))?;
                Ok(lo != Ordering::Less && hi != Ordering::Greater)
            }
            Value::List(items) => {
                for item in items.iter() {
                    if let (Value::Node(n), Value::Node(m)) = (x, item) {
                        if self.node_within(n, m) {
                            return Ok(true);
                        }
                        continue;
                    }
                    if x.equals(item).map_err(|e| Missing::Error(e.to_string()))? {
                        return Ok(true);
                    }
                }
                Ok(false)
            }
            other => err(format!(
                "`in` needs a range or a list, got {}",
                other.type_name()
            )),
        }
    }

    /// True when `n` is `ancestor` or lies below it.
    fn node_within(&self, n: &super::value::NodeRef, ancestor: &super::value::NodeRef) -> bool {
        if n == ancestor {
            return true;
        }
        if n.taxonomy != ancestor.taxonomy {
            return false;
        }
        let Some(t) = self.mem.prog.taxonomies.get(&n.taxonomy) else {
            return false;
        };
        match (t.by_name(&n.node), t.by_name(&ancestor.node)) {
            (Some(a), Some(b)) => t.is_ancestor_or_self(b, a),
            _ => false,
        }
    }

    /// Explains why a condition that evaluated to false (or to a non-bool) failed: the first
    /// failing comparison with its actual and required values.
    pub fn diagnose(&mut self, e: &CExpr, text: &str) -> FailureDetail {
        let saved = self.record;
        self.record = false;
        let d = self.diagnose_inner(e, text);
        self.record = saved;
        d
    }

    fn diagnose_inner(&mut self, e: &CExpr, text: &str) -> FailureDetail {
        match e {
            CExpr::Cmp {
                op,
                lhs,
                rhs,
                lhs_text,
                rhs_text,
            } => match (self.eval(lhs), self.eval(rhs)) {
                (Ok(actual), Ok(required)) => FailureDetail::Comparison {
                    lhs: lhs_text.clone(),
                    op: op.symbol(),
                    rhs: rhs_text.clone(),
                    actual,
                    required,
                },
                (Err(m), _) | (_, Err(m)) => m.detail(),
            },
            CExpr::In {
                lhs,
                rhs,
                lhs_text,
                rhs_text,
            } => match (self.eval(lhs), self.eval(rhs)) {
                (Ok(actual), Ok(allowed)) => FailureDetail::Membership {
                    lhs: lhs_text.clone(),
                    rhs: rhs_text.clone(),
                    actual,
                    allowed,
                },
                (Err(m), _) | (_, Err(m)) => m.detail(),
            },
            CExpr::And(a, b) => match self.eval_bool(a) {
                Ok(false) => self.diagnose_inner(a, text),
                Err(m) if self.eval_bool(b) != Ok(false) => m.detail(),
                _ => self.diagnose_inner(b, text),
            },
            CExpr::Or(a, b) => FailureDetail::NoneHolds {
                parts: vec![self.diagnose_inner(a, text), self.diagnose_inner(b, text)],
            },
            // The fact it tests was not known: say which.
            CExpr::Known { fact, text } => match self.eval(fact) {
                Err(Missing::Unknown(what)) => FailureDetail::Unknown { what },
                Err(m) => m.detail(),
                Ok(_) => FailureDetail::IsFalse {
                    expr: text.clone(),
                    actual: Value::Bool(true),
                },
            },
            CExpr::Not(a) => FailureDetail::Negation {
                expr: describe(a).unwrap_or_else(|| Name::from(text.trim_start_matches("not "))),
            },
            other => match self.eval(other) {
                Ok(actual) => FailureDetail::IsFalse {
                    expr: describe(other).unwrap_or_else(|| Name::from(text)),
                    actual,
                },
                Err(m) => m.detail(),
            },
        }
    }
}

/// The text of an expression that carries one.
fn describe(e: &CExpr) -> Option<Name> {
    match e {
        CExpr::Fact { text, .. }
        | CExpr::Member { text, .. }
        | CExpr::Call { text, .. }
        | CExpr::Known { text, .. } => Some(text.clone()),
        CExpr::Cmp {
            op,
            lhs_text,
            rhs_text,
            ..
        } => Some(Name::from(
            format!("{lhs_text} {} {rhs_text}", op.symbol()).as_str(),
        )),
        CExpr::In {
            lhs_text, rhs_text, ..
        } => Some(Name::from(format!("{lhs_text} in {rhs_text}").as_str())),
        _ => None,
    }
}

/// The item of `list` at `index`, a dimensionless whole number from 0; otherwise why not.
pub(crate) fn element(list: &Value, index: &Value) -> Result<Value, String> {
    let Value::List(items) = list else {
        return Err(format!("a {} has no items", list.type_name()));
    };
    let Value::Quantity(q) = index else {
        return Err(format!("an index is a number, not a {}", index.type_name()));
    };
    if !q.dim.is_dimensionless() {
        return Err(format!("an index is a plain number, not a {}", q.dim));
    }
    let v = q.value;
    let shown = units::format_number(v, 6);
    if !v.is_finite() || v.fract() != 0.0 {
        return Err(format!("index {shown} is not a whole number"));
    }
    if v < 0.0 {
        return Err(format!("index {shown} is negative"));
    }
    let n = items.len();
    // `v` is whole and non-negative: the conversion saturates, and a huge index is past the end.
    usize::try_from(v as u64)
        .ok()
        .and_then(|k| items.get(k))
        .cloned()
        .ok_or_else(|| {
            format!(
                "index {shown} is past the end of a list of {n} item{}",
                if n == 1 { "" } else { "s" }
            )
        })
}

pub(crate) fn compare(op: CmpOp, l: &Value, r: &Value) -> Result<bool, Missing> {
    match op {
        CmpOp::Eq => l.equals(r).map_err(|e| Missing::Error(e.to_string())),
        CmpOp::Ne => l
            .equals(r)
            .map(|b| !b)
            .map_err(|e| Missing::Error(e.to_string())),
        _ => {
            let o = l.compare(r).map_err(|e| Missing::Error(e.to_string()))?;
            Ok(match op {
                CmpOp::Lt => o == Ordering::Less,
                CmpOp::Le => o != Ordering::Greater,
                CmpOp::Gt => o == Ordering::Greater,
                CmpOp::Ge => o != Ordering::Less,
                CmpOp::Eq | CmpOp::Ne => false,
            })
        }
    }
}

fn arith(op: ArithOp, l: &Value, r: &Value) -> Ev {
    let (Value::Quantity(a), Value::Quantity(b)) = (l, r) else {
        return err(format!(
            "arithmetic needs numbers, got {} and {}",
            l.type_name(),
            r.type_name()
        ));
    };
    let q = match op {
        ArithOp::Add | ArithOp::Sub => {
            if !super::value::same_dim(a, b) {
                return err(format!("cannot add {} and {}", a.dim, b.dim));
            }
            // A plain zero takes the other side's dimension.
            let dim = if a.dim.is_dimensionless() {
                b.dim
            } else {
                a.dim
            };
            let v = if op == ArithOp::Add {
                a.value + b.value
            } else {
                a.value - b.value
            };
            // Keep exact zeros exact: 0.1 - 0.1 is 0, not 1e-17.
            let v = if approx_eq(
                a.value,
                if op == ArithOp::Sub {
                    b.value
                } else {
                    -b.value
                },
            ) {
                0.0
            } else {
                v
            };
            Quantity::new(v, dim)
        }
        ArithOp::Mul => Quantity::new(a.value * b.value, a.dim * b.dim),
        ArithOp::Div => {
            if b.value == 0.0 {
                return err("division by zero");
            }
            Quantity::new(a.value / b.value, a.dim / b.dim)
        }
    };
    if q.value.is_finite() {
        Ok(Value::Quantity(q))
    } else {
        err("the result is not a finite number")
    }
}

/// An entity reference for a local bound by `exists`.
pub(crate) fn entity_value(mem: &Memory<'_>, id: u32) -> Option<Value> {
    mem.entity_ref(id).map(Value::Entity)
}
