//! The inference engine: working memory of facts with provenance, rule matching, agenda
//! (salience, conflict order, refraction, firing limit), certainty factors on taxonomy nodes, and
//! the explanation trace. Sees solvers only through the builtin registry; knows no geometry types.
//!
//! Use: compile rules once into a [`Program`] ([`Program::compile`]), then for each problem
//! [`run`] it over an [`Input`] (or drive a [`Session`] to add facts and continue). The
//! [`Inference`] holds the ranked grasps, the choice and the trace; [`Inference::why`],
//! [`Inference::why_not`] and [`Inference::compare`] answer questions about it, and
//! [`render`] prints answers as text.

#![warn(missing_docs)]

pub mod builtins;
pub mod cf;
mod compile;
mod conclude;
mod constant;
mod eval;
mod explain;
mod hash;
mod inference;
mod ir;
mod memory;
pub mod render;
mod run;
mod slot_display;
pub mod text;
mod trace;
mod value;

pub use builtins::{Args, Builtin, BuiltinError, CallContext, FactSource, FnBuiltin, Registry};
pub use compile::{CompileEnv, PLURAL_KINDS, RuleSource, SINGLETON_KINDS};
pub use conclude::run;
pub use constant::{ConstError, constant};
pub use explain::{Comparison, ExplainError, Side, Why, WhyNot, WhyNotReason};
pub use inference::{
    Choice, EvidenceItem, Exclusion, Inference, NodeBelief, Note, RankedGrasp, Realisation, Stats,
};
pub use ir::{CompiledExpr, Program, Rule};
pub use run::{EngineError, Input, InputEntity, InputFact, RunOptions, Session};
pub use slot_display::{Shown, SlotDisplay};
pub use trace::{
    CallRecord, Effect, Evidence, FactView, Failure, FailureDetail, Firing, RuleReport, Trace,
};
pub use value::{CompareError, EntityRef, LineIndex, Location, Name, NodeRef, Provenance, Value};

#[cfg(test)]
mod tests;
