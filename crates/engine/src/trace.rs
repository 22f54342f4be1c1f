//! The record kept while inference runs: every firing with the facts it matched, the builtins
//! it called and what its actions did; for every rule, how often it fired and the first
//! condition that failed at its last evaluation. Plain serialisable data: `why`, `why-not` and
//! `compare` read it; nothing is reconstructed afterwards.

use serde::Serialize;

use super::slot_display::Shown;
use super::value::{EntityRef, Location, Name, NodeRef, Provenance, Value};

/// A fact as it stood when read (or at the end of inference, in the inference's `facts`).
/// Its name and text are computed when asked for (and when serialised, as `fact` and `text`).
#[derive(Clone, Debug, PartialEq)]
pub struct FactView {
    /// The entity the fact belongs to.
    pub entity: EntityRef,
    /// The entity is the single one of its kind (`object`), not one of many (`obstacle`).
    pub single: bool,
    /// The slot.
    pub slot: Name,
    /// `None` when the fact was read but not known.
    pub value: Option<Value>,
    /// Where the value came from (`None` when not known).
    pub provenance: Option<Provenance>,
    /// How its slot prints (the schema's `percent` slots as percentages).
    pub shown: Shown,
}

impl FactView {
    /// `object.mass`, or `obstacle(wall).height` for an entity of a kind with many.
    pub fn fact(&self) -> String {
        if self.single {
            format!("{}.{}", self.entity.kind, self.slot)
        } else {
            format!("{}({}).{}", self.entity.kind, self.entity.name, self.slot)
        }
    }

    /// The value as a person reads it (`350 g`, `90%` for a percent slot), or `unknown`.
    pub fn text(&self) -> String {
        match &self.value {
            Some(v) => self.shown.text(v),
            None => "unknown".to_string(),
        }
    }

    /// The value as [`Value`] prints it, whatever the slot's type: JSON's `text`, which keeps
    /// its documented form (`0.9`, not `90%`).
    fn plain_text(&self) -> String {
        match &self.value {
            Some(v) => v.to_string(),
            None => "unknown".to_string(),
        }
    }
}

impl Serialize for FactView {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("FactView", 6)?;
        st.serialize_field("fact", &self.fact())?;
        st.serialize_field("entity", &self.entity)?;
        st.serialize_field("slot", &self.slot)?;
        st.serialize_field("value", &self.value)?;
        st.serialize_field("text", &self.plain_text())?;
        st.serialize_field("provenance", &self.provenance)?;
        st.end()
    }
}

/// One call of a builtin, with its inputs and output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CallRecord {
    /// The builtin's name.
    pub builtin: String,
    /// Parameter names and values, in parameter order.
    pub args: Vec<(String, Value)>,
    /// The value returned, if it returned one.
    pub result: Option<Value>,
    /// Why there was no result.
    pub error: Option<String>,
}

/// What one action did.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Effect {
    /// A `derive` gave a fact a value.
    Derived {
        /// The fact (`object.grip_width`).
        fact: String,
        /// The value derived.
        value: Value,
        /// The value before, if there was one.
        previous: Option<Value>,
        /// False when the fact already had this value.
        changed: bool,
        /// How the fact's slot prints (not serialised: JSON keeps plain numbers).
        #[serde(skip)]
        shown: Shown,
    },
    /// A `set` gave a planner parameter a value.
    Set {
        /// The parameter (`planner.approach`).
        param: String,
        /// The value set.
        value: Value,
        /// The value before, if there was one.
        previous: Option<Value>,
        /// False when the parameter already had this value.
        changed: bool,
        #[serde(skip)]
        /// How the parameter prints (not serialised: JSON keeps plain numbers).
        shown: Shown,
    },
    /// A `suggest` gave evidence on a node.
    Suggested {
        /// The node.
        node: NodeRef,
        /// The certainty factor given.
        cf: f64,
    },
    /// A `rule_out` excluded a node.
    RuledOut {
        /// The node.
        node: NodeRef,
    },
    /// A `note` recorded a text.
    Noted {
        /// The text, with its `{...}` parts filled in.
        text: String,
    },
    /// The action could not run (an unknown value in its expression).
    Skipped {
        /// The action as written.
        action: String,
        /// Why it could not run.
        reason: String,
    },
}

/// One rule firing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Firing {
    /// 1-based, in firing order.
    pub n: u32,
    /// The rule that fired.
    pub rule: Name,
    /// Its rationale.
    pub rationale: Option<Name>,
    /// Where it is declared.
    pub location: Location,
    /// Its salience.
    pub salience: i64,
    /// The facts its conditions read, in reading order, with values and provenance.
    pub matched: Vec<FactView>,
    /// Names bound by its conditions.
    pub bindings: Vec<(String, Value)>,
    /// The builtins its conditions and actions called, in calling order.
    pub calls: Vec<CallRecord>,
    /// What its actions did, in order.
    pub effects: Vec<Effect>,
}

/// Why a condition did not hold.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "failure", rename_all = "snake_case")]
pub enum FailureDetail {
    /// A fact (or a builtin's answer) was not known.
    Unknown {
        /// The fact or call that was not known.
        what: Name,
    },
    /// `lhs op rhs` was false: the actual value against the required one.
    Comparison {
        /// The left side as written.
        lhs: Name,
        /// The comparison operator.
        op: &'static str,
        /// The right side as written.
        rhs: Name,
        /// The left side's value.
        actual: Value,
        /// The right side's value.
        required: Value,
    },
    /// `lhs in rhs` was false.
    Membership {
        /// The left side as written.
        lhs: Name,
        /// The right side as written.
        rhs: Name,
        /// The left side's value.
        actual: Value,
        /// The list or range it was not in.
        allowed: Value,
    },
    /// A boolean that was false.
    IsFalse {
        /// The expression as written.
        expr: Name,
        /// Its value.
        actual: Value,
    },
    /// `not X` failed because X holds.
    Negation {
        /// The negated expression.
        expr: Name,
    },
    /// Neither side of an `or` held.
    NoneHolds {
        /// Why each side failed.
        parts: Vec<FailureDetail>,
    },
    /// `exists`: no entity satisfied the filter.
    NoEntity {
        /// The entity kind.
        kind: Name,
        /// The `where` filter as written.
        filter: Option<Name>,
        /// How many entities of the kind were tried.
        candidates: u32,
    },
    /// `not exists`: this entity satisfied the filter.
    EntityFound {
        /// The entity kind.
        kind: Name,
        /// The entity that satisfied the filter.
        entity: Name,
        /// The `where` filter as written.
        filter: Option<Name>,
    },
    /// A type error or a builtin failure.
    Error {
        /// What went wrong.
        message: String,
    },
}

/// The first condition of a rule that did not hold.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// 1-based position among the rule's conditions.
    pub condition: u32,
    /// The condition as written (canonical).
    pub text: Name,
    /// Where it is written.
    pub location: Location,
    /// Why it did not hold.
    pub detail: FailureDetail,
}

/// Evidence a rule may give, known before it runs (for `why-not`).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Evidence {
    /// The node its `suggest` names.
    pub node: NodeRef,
    /// The certainty factor when it is a constant.
    pub cf: Option<f64>,
}

/// What a rule is, independent of any inference (shared by every inference's report).
#[derive(Clone, Debug, Serialize)]
pub struct RuleInfo {
    pub name: Name,
    pub rationale: Option<Name>,
    pub location: Location,
    pub salience: i64,
    /// Nodes its `suggest` actions give evidence on.
    pub supports: Vec<Evidence>,
    /// Nodes its `rule_out` actions exclude.
    pub excludes: Vec<NodeRef>,
}

/// Every rule's record over one inference.
#[derive(Clone, Debug, Serialize)]
pub struct RuleReport {
    #[serde(flatten)]
    /// What the rule is.
    pub info: std::sync::Arc<RuleInfo>,
    /// How many times its conditions were evaluated.
    pub evaluations: u32,
    /// Firing numbers.
    pub fired: Vec<u32>,
    /// The first failing condition at its last evaluation, if that evaluation failed.
    pub last_failure: Option<Failure>,
}

/// The record of one inference.
#[derive(Clone, Debug, Serialize)]
pub struct Trace {
    /// Every firing, in firing order.
    pub firings: Vec<Firing>,
    /// Every rule's record, in declaration order.
    pub rules: Vec<RuleReport>,
}

impl Trace {
    /// The record of the rule with this name.
    pub fn rule(&self, name: &str) -> Option<&RuleReport> {
        self.rules.iter().find(|r| &*r.info.name == name)
    }

    /// The firing with this number (1-based).
    pub fn firing(&self, n: u32) -> Option<&Firing> {
        n.checked_sub(1)
            .and_then(|i| self.firings.get(i as usize))
            .filter(|f| f.n == n)
            .or_else(|| self.firings.iter().find(|f| f.n == n))
    }

    /// True when the rule fired at least once.
    pub fn fired(&self, name: &str) -> bool {
        self.rule(name).is_some_and(|r| !r.fired.is_empty())
    }
}
