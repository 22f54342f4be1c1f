//! The grasp language's language server (`prehensile lsp`): the Language Server Protocol on
//! stdio over the same parser, checker, formatter and knowledge base as `prehensile check`.
//!
//! - diagnostics as one types, with their codes, related locations and "did you mean" quick
//!   fixes, across every language file of the workspace folder, with the knowledge base (the
//!   embedded copy, or `--kb DIR`) as context;
//! - hover: a slot's type, unit and doc string; a node's path, attributes and mapping to the
//!   other taxonomy; a rule's rationale and salience; a unit's SI value; a hand's or material's
//!   properties; a builtin's signature;
//! - go to definition and find references for nodes, rules, slots, hands and materials;
//! - completion of keywords, slots, nodes, units, builtins with their named arguments and
//!   `known(...)`;
//! - formatting (the formatter of `prehensile fmt`) and document symbols.
//!
//! [`Server`] is the protocol without the transport (one message in, the answers out), so that
//! benchmarks and tests can drive it in memory; [`run_stdio`] is the transport.

#![warn(missing_docs)]

pub mod complete;
pub mod fixes;
pub mod hover;
pub mod navigate;
pub mod outline;
pub mod resolve;
pub mod server;
pub mod text;
pub mod uri;
pub mod workspace;

use std::path::PathBuf;

use dsl::check::CheckEnv;

pub use server::{Server, capabilities, serve};

/// The transport and protocol crates, for drivers of [`Server`] (benchmarks, tests) that build
/// messages themselves.
pub use {lsp_server, lsp_types};

/// What the server checks against.
#[derive(Clone, Debug, Default)]
pub struct Config {
    /// The builtins rules may call (their signatures; the cli passes the full registry's).
    pub env: CheckEnv,
    /// Knowledge-base files as context (relative name, text), usually
    /// [`kb::embedded_sources`]. A workspace file with the same relative path replaces one.
    pub context: Vec<(String, String)>,
    /// A knowledge-base folder (`--kb DIR`) whose files are read from disk and shown like the
    /// workspace's own.
    pub kb_dir: Option<PathBuf>,
}

impl Config {
    /// The embedded knowledge base as context, calls checked against `env`.
    pub fn embedded(env: CheckEnv) -> Config {
        Config {
            env,
            context: kb::embedded_sources(),
            kb_dir: None,
        }
    }
}

/// Why the server stopped other than by `exit`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The handshake or a message could not be read.
    #[error("language server protocol error: {0}")]
    Protocol(#[from] lsp_server::ProtocolError),
    /// The client went away while the server was writing.
    #[error("the client disconnected")]
    Disconnected,
    /// The stdio threads failed.
    #[error("stdio failed: {0}")]
    Io(#[from] std::io::Error),
}

/// Serves on stdin and stdout until the client says `exit`.
///
/// The transport is this crate's rather than `lsp_server::Connection::stdio`'s so that a message
/// whose body is not JSON-RPC is skipped (and said on stderr) instead of ending the session: the
/// framing is intact after such a body. A broken header loses the framing and ends it.
pub fn run_stdio(config: Config) -> Result<(), Error> {
    use std::io::{BufReader, Write};

    let (server, client) = lsp_server::Connection::memory();
    let to_server = client.sender;
    let reader = std::thread::spawn(move || -> std::io::Result<()> {
        let mut input = BufReader::new(std::io::stdin().lock());
        loop {
            match lsp_server::Message::read(&mut input) {
                Ok(Some(msg)) => {
                    let exit =
                        matches!(&msg, lsp_server::Message::Notification(n) if n.method == "exit");
                    if to_server.send(msg).is_err() || exit {
                        return Ok(());
                    }
                }
                Ok(None) => return Ok(()),
                Err(e)
                    if e.kind() == std::io::ErrorKind::InvalidData
                        && e.to_string().starts_with("malformed LSP payload") =>
                {
                    eprintln!("prehensile lsp: skipped a message that is not JSON-RPC");
                }
                Err(e) => return Err(e),
            }
        }
    });
    let from_server = client.receiver;
    let writer = std::thread::spawn(move || -> std::io::Result<()> {
        let mut out = std::io::stdout().lock();
        for msg in from_server {
            msg.write(&mut out)?;
            out.flush()?;
        }
        Ok(())
    });
    let result = serve(&server, config);
    // The writer ends when the server's sender is gone; the reader at `exit` or end of input.
    drop(server);
    let joined = |h: std::thread::JoinHandle<std::io::Result<()>>| {
        h.join()
            .unwrap_or_else(|_| Err(std::io::Error::other("an I/O thread panicked")))
    };
    joined(writer)?;
    if result.is_ok() {
        // After `exit` the reader has stopped; after a protocol error it may be blocked on stdin,
        // and the process ends with it.
        joined(reader)?;
    }
    result
}
