//! `prehensile lsp [--kb DIR]`: the language server on stdin and stdout (the Language Server
//! Protocol, JSON-RPC), for an editor to start. Exit 0 after the client's `exit`, 2 when `--kb`
//! names no folder or the protocol breaks.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::dsl::check::CheckEnv;
use crate::lsp::Config;

#[derive(Args, Debug)]
pub struct LspArgs {
    /// Use the knowledge base in this folder as context instead of the shipped one (its files
    /// are then diagnosed like the workspace's own)
    #[arg(long, value_name = "DIR")]
    pub kb: Option<PathBuf>,
    /// Accepted for editors that pass it (VS Code's language client does): stdio is the only
    /// transport
    #[arg(long)]
    pub stdio: bool,
}

/// Serves until the client says `exit`. Diagnostics match `prehensile check`'s: the same
/// checker, the full builtin registry's signatures, the knowledge base as context.
pub fn run(args: LspArgs) -> Outcome {
    let env = CheckEnv::with_builtins(crate::builtins::signatures());
    let config = match &args.kb {
        Some(dir) if !dir.is_dir() => {
            return super::input_error("lsp", format!("--kb {}: not a folder", dir.display()));
        }
        Some(dir) => Config {
            env,
            context: Vec::new(),
            kb_dir: Some(dir.clone()),
        },
        None => Config::embedded(env),
    };
    if std::io::stdin().is_terminal() {
        eprintln!(
            "prehensile lsp: a language server speaks JSON-RPC on stdin and stdout; start it \
             from an editor (see editors/vscode)"
        );
    }
    match crate::lsp::run_stdio(config) {
        Ok(()) => Outcome::Success,
        Err(e) => super::input_error("lsp", e),
    }
}
