//! The interactive session: `prehensile repl [FILE]`.
//!
//! A [`Session`] holds the state: the knowledge base and where it came from (the shipped or
//! `--kb` files, files added with `load`, rules typed in), the problem's entities and `set`
//! facts as the user stated them, the last inference, and the trace switch.
//! [`Session::execute`] runs one entry and returns its text and status ([`CommandOutput`]); it
//! never prints. Two front ends drive it:
//! - [`terminal::run_terminal`]: rustyline, with history ([`history::history_path`]), completion
//!   ([`complete::complete`]), hints, highlighting and multi-line entry;
//! - [`piped::run_script`]: standard input that is not a terminal, no prompts or colours, lines
//!   joined into entries ([`input::needs_more`]); the command exits 1 if any entry failed.
//!
//! An entry is a command (a word at the start of a line: `load`, `set`, `facts`, `choose`,
//! `plan`, `why`, `why-not`, `compare`, `rules`, `taxonomy`, `trace`, `reload`, `report`, `help`,
//! `quit`) or grasp-language statements (`object`, `task`, `hand`, `scene`, `rule` blocks).
//! Entry N is the source `<repl:N>` of diagnostics and locations. A mistake prints a diagnostic
//! and leaves the state as it was.

mod commands;
pub mod complete;
mod explain;
mod help;
pub mod history;
pub mod input;
mod load;
pub mod piped;
mod report;
mod session;
mod session_problem;
mod statements;
pub mod terminal;

pub use complete::{Vocabulary, complete};
pub use session::{CommandOutput, Session, SessionOptions};
