//! The engine's compiled form of rules: expressions with paths resolved to facts, locals, nodes
//! or symbols and units to SI; conditions and actions; rules with what they read; the program
//! that holds them with its slot names and its index from what is read to the rules reading it.
//! The compiler lowers the syntax tree into these types; evaluation and the agenda read them.

use std::collections::BTreeSet;
use std::fmt;
use std::sync::Arc;

use dsl::ast::BinaryOp;
use taxonomy::{NodeId, Taxonomies};

use super::builtins::Builtin;
use super::hash::FxMap;
use super::trace::{Evidence, RuleInfo};
use super::value::{Location, Name, NodeRef, Value};

/// An interned entity-kind or slot name.
pub(crate) type Sym = u32;

/// Interns names to dense ids.
#[derive(Clone, Debug, Default)]
pub(crate) struct Interner {
    map: FxMap<Name, Sym>,
    names: Vec<Name>,
}

impl Interner {
    pub(crate) fn intern(&mut self, name: &str) -> Sym {
        if let Some(s) = self.map.get(name) {
            return *s;
        }
        let id = Sym::try_from(self.names.len()).unwrap_or(Sym::MAX);
        let n = Name::from(name);
        self.map.insert(n.clone(), id);
        self.names.push(n);
        id
    }

    pub(crate) fn get(&self, name: &str) -> Option<Sym> {
        self.map.get(name).copied()
    }

    pub(crate) fn name(&self, sym: Sym) -> Option<&Name> {
        self.names.get(sym as usize)
    }

    pub(crate) fn len(&self) -> usize {
        self.names.len()
    }
}

/// A slot as compiled: its interned id when the program knows it, and its name.
#[derive(Clone, Debug)]
pub(crate) struct SlotRef {
    pub sym: Option<Sym>,
    pub name: Name,
}

/// A handle on a registered builtin.
#[derive(Clone)]
pub(crate) struct BuiltinHandle(pub Arc<dyn Builtin>);

impl fmt::Debug for BuiltinHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "builtin {}", self.0.signature().name)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CmpOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

impl CmpOp {
    /// The operator as the language writes it (the grammar's own table: `BinaryOp::symbol`).
    pub(crate) fn symbol(self) -> &'static str {
        let op = match self {
            CmpOp::Eq => BinaryOp::Eq,
            CmpOp::Ne => BinaryOp::Ne,
            CmpOp::Lt => BinaryOp::Lt,
            CmpOp::Le => BinaryOp::Le,
            CmpOp::Gt => BinaryOp::Gt,
            CmpOp::Ge => BinaryOp::Ge,
        };
        op.symbol()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ArithOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// A compiled expression.
#[derive(Clone, Debug)]
pub(crate) enum CExpr {
    Const(Value),
    /// `object.mass`: a fact of a single entity.
    Fact {
        entity: u32,
        slot: SlotRef,
        text: Name,
    },
    /// `object` used as a value (an argument to a builtin).
    Entity(u32),
    Local(u32),
    /// `o.height` (entity slot) or `best(pairs).width` (record field, or range `lo` / `hi`).
    Member {
        base: Box<CExpr>,
        field: SlotRef,
        text: Name,
    },
    List(Vec<CExpr>),
    Range(Box<CExpr>, Box<CExpr>),
    Neg(Box<CExpr>),
    Not(Box<CExpr>),
    And(Box<CExpr>, Box<CExpr>),
    Or(Box<CExpr>, Box<CExpr>),
    Cmp {
        op: CmpOp,
        lhs: Box<CExpr>,
        rhs: Box<CExpr>,
        lhs_text: Name,
        rhs_text: Name,
    },
    In {
        lhs: Box<CExpr>,
        rhs: Box<CExpr>,
        lhs_text: Name,
        rhs_text: Name,
    },
    Arith {
        op: ArithOp,
        lhs: Box<CExpr>,
        rhs: Box<CExpr>,
    },
    Call {
        builtin: BuiltinHandle,
        params: Vec<Option<CExpr>>,
        rest: Vec<CExpr>,
        /// The parameter name of each given argument, for the trace.
        text: Name,
    },
    /// `known(task.lift)`: true when the fact (a `Fact` or an entity's `Member`) is known.
    Known {
        fact: Box<CExpr>,
        text: Name,
    },
    /// `hand.palm[0]`: a list's item; unknown when the index is not one of its positions.
    Index {
        base: Box<CExpr>,
        index: Box<CExpr>,
        text: Name,
    },
}

/// What a rule's conditions read, for the index: a change to a matching fact re-evaluates it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum ReadKey {
    /// One slot of one single entity.
    Slot(u32, Sym),
    /// One slot of every entity of a kind (read through an `exists` binding).
    KindSlot(Name, Sym),
    /// Any slot of one entity (the entity was passed to a builtin).
    Entity(u32),
    /// Any slot of any entity of a kind.
    Kind(Name),
}

#[derive(Clone, Debug)]
pub(crate) enum CondKind {
    Test(CExpr),
    Bind {
        local: u32,
        value: CExpr,
    },
    Exists {
        negated: bool,
        kind: Name,
        local: u32,
        filter: Option<CExpr>,
        filter_text: Option<Name>,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct CCondition {
    pub kind: CondKind,
    pub text: Name,
    pub location: Location,
}

/// A taxonomy node named by an action.
#[derive(Clone, Debug)]
pub(crate) struct NodeTarget {
    pub id: NodeId,
    pub node: NodeRef,
}

#[derive(Clone, Debug)]
pub(crate) enum NotePart {
    Text(String),
    Expr(CExpr),
}

#[derive(Clone, Debug)]
pub(crate) enum ActionKind {
    Derive {
        entity: u32,
        slot: Sym,
        target: Name,
        value: CExpr,
    },
    Set {
        slot: Sym,
        target: Name,
        value: CExpr,
    },
    Suggest {
        target: NodeTarget,
        cf: CExpr,
    },
    RuleOut {
        target: NodeTarget,
    },
    Note {
        parts: Vec<NotePart>,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct CAction {
    pub kind: ActionKind,
    pub text: Name,
}

/// One compiled rule.
#[derive(Clone, Debug)]
pub struct Rule {
    /// Name, rationale, location and evidence, shared with every inference's report.
    pub info: Arc<RuleInfo>,
    /// The rule's name.
    pub name: Name,
    /// Why the rule holds, as written.
    pub rationale: Option<Name>,
    /// Higher fires first among rules ready at once.
    pub salience: i64,
    /// Position in declaration order (files in the order given, rules in source order).
    pub order: u32,
    /// Where the rule is declared.
    pub location: Location,
    /// `suggest` actions: nodes and constant certainty factors.
    pub supports: Arc<[Evidence]>,
    /// `rule_out` actions.
    pub excludes: Arc<[NodeRef]>,
    pub(crate) conditions: Vec<CCondition>,
    pub(crate) actions: Vec<CAction>,
    pub(crate) locals: Vec<Name>,
    pub(crate) reads: Vec<ReadKey>,
}

impl Rule {
    /// The source text of each condition, canonically printed.
    pub fn condition_texts(&self) -> Vec<&str> {
        self.conditions.iter().map(|c| &*c.text).collect()
    }
}

/// Names of one taxonomy's nodes, shared by every inference (indexed by `NodeId::index`).
#[derive(Clone, Debug)]
pub(crate) struct TaxNames {
    pub tax: Name,
    pub names: Vec<Name>,
    pub labels: Vec<Option<Name>>,
    /// The label, or the name when there is none.
    pub display: Vec<Name>,
    /// Node names from the root down to each node.
    pub paths: Vec<Arc<[Name]>>,
    pub parents: Vec<Option<Name>>,
}

impl TaxNames {
    pub(crate) fn new(t: &taxonomy::Taxonomy) -> TaxNames {
        let mut ids = t.nodes();
        ids.sort_by_key(|n| n.index());
        let names: Vec<Name> = ids.iter().map(|n| Name::from(t.name_of(*n))).collect();
        let get = |i: usize| names.get(i).cloned().unwrap_or_else(|| Name::from("?"));
        TaxNames {
            tax: Name::from(t.name()),
            labels: ids
                .iter()
                .map(|n| t.node(*n).label.as_deref().map(Name::from))
                .collect(),
            display: ids
                .iter()
                .map(|n| Name::from(t.node(*n).display_name()))
                .collect(),
            paths: ids
                .iter()
                .map(|n| {
                    t.path_from_root(*n)
                        .iter()
                        .map(|p| get(p.index()))
                        .collect()
                })
                .collect(),
            parents: ids
                .iter()
                .map(|n| t.parent(*n).map(|p| get(p.index())))
                .collect(),
            names,
        }
    }
}

/// A compiled rule base, with the taxonomies its node references point into.
#[derive(Clone, Debug)]
pub struct Program {
    pub(crate) rules: Vec<Rule>,
    pub(crate) slots: Interner,
    /// Single-entity kinds; the index is the entity id in working memory.
    pub(crate) roots: Vec<Name>,
    pub(crate) plural: BTreeSet<String>,
    pub(crate) index: FxMap<ReadKey, Vec<u32>>,
    pub(crate) taxonomies: Arc<Taxonomies>,
    pub(crate) tax_names: Vec<TaxNames>,
}

impl Program {
    /// The rules in declaration order.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// The rule with this name.
    pub fn rule(&self, name: &str) -> Option<&Rule> {
        self.rules.iter().find(|r| &*r.name == name)
    }

    /// The taxonomies the program's node references point into.
    pub fn taxonomies(&self) -> &Arc<Taxonomies> {
        &self.taxonomies
    }
}

/// A standalone compiled expression (see [`Program::compile_expr`]).
#[derive(Clone, Debug)]
pub struct CompiledExpr {
    pub(crate) expr: CExpr,
    /// The expression as written (canonical).
    pub text: Name,
}

/// The rules reading each key, by rule name (for tests and `--explain-index` style tooling).
#[cfg(test)]
pub(crate) fn index_by_name(p: &Program) -> std::collections::BTreeMap<String, Vec<String>> {
    let mut out = std::collections::BTreeMap::new();
    for (key, rules) in &p.index {
        let k = match key {
            ReadKey::Slot(e, s) => format!(
                "{}.{}",
                p.roots.get(*e as usize).map(|n| &**n).unwrap_or("?"),
                p.slots.name(*s).map(|n| &**n).unwrap_or("?")
            ),
            ReadKey::KindSlot(k, s) => {
                format!("{k}*.{}", p.slots.name(*s).map(|n| &**n).unwrap_or("?"))
            }
            ReadKey::Entity(e) => format!(
                "{}.*",
                p.roots.get(*e as usize).map(|n| &**n).unwrap_or("?")
            ),
            ReadKey::Kind(k) => format!("{k}*.*"),
        };
        let mut names: Vec<String> = rules
            .iter()
            .filter_map(|r| p.rules.get(*r as usize).map(|r| r.name.to_string()))
            .collect();
        names.sort();
        out.insert(k, names);
    }
    out
}
