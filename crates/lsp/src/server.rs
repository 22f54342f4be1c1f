//! The protocol side: one [`Server`] that turns each JSON-RPC message into its answers, and the
//! loop that feeds it from a connection. Requests are answered in the order they come; after
//! every change of a file the whole workspace is checked again and the diagnostics that changed
//! are published.

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};

use dsl::ast::Span;
use dsl::diagnostic::{Diagnostic as DslDiagnostic, Severity};
use dsl::source::FileId;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidChangeWatchedFiles, DidCloseTextDocument, DidOpenTextDocument,
    DidSaveTextDocument, Notification as _, PublishDiagnostics,
};
use lsp_types::request::{
    CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
    References, Request as _, Shutdown,
};
use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams,
    CodeActionProviderCapability, CompletionItem, CompletionItemKind, CompletionOptions,
    CompletionParams, CompletionResponse, CompletionTextEdit, Diagnostic,
    DiagnosticRelatedInformation, DiagnosticSeverity, DidChangeTextDocumentParams,
    DidChangeWatchedFilesParams, DidCloseTextDocumentParams, DidOpenTextDocumentParams,
    DidSaveTextDocumentParams, DocumentFormattingParams, DocumentSymbolParams,
    DocumentSymbolResponse, Documentation, GotoDefinitionParams, GotoDefinitionResponse, Hover,
    HoverContents, HoverParams, HoverProviderCapability, InitializeParams, InsertTextFormat,
    Location, MarkupContent, MarkupKind, NumberOrString, OneOf, PublishDiagnosticsParams,
    ReferenceParams, ServerCapabilities, ServerInfo, TextDocumentSyncCapability,
    TextDocumentSyncKind, TextDocumentSyncOptions, TextDocumentSyncSaveOptions, TextEdit, Uri,
    WorkspaceEdit,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::complete::{self, ItemKind};
use crate::workspace::{Origin, Workspace};
use crate::{Config, Error, hover, navigate, outline, resolve, uri};

/// The server's state: the workspace and what was last published for each file.
#[derive(Debug)]
pub struct Server {
    ws: Workspace,
    published: HashMap<FileId, Vec<Diagnostic>>,
    shutting_down: bool,
}

/// What the server can do, sent in answer to `initialize`.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::INCREMENTAL),
                save: Some(TextDocumentSyncSaveOptions::Supported(true)),
                ..TextDocumentSyncOptions::default()
            },
        )),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![".".into(), "(".into(), " ".into()]),
            ..CompletionOptions::default()
        }),
        document_formatting_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Simple(true)),
        ..ServerCapabilities::default()
    }
}

impl Server {
    /// A server over the knowledge base and builtins of `config`, before any folder is added.
    pub fn new(config: Config) -> Server {
        let mut ws = Workspace::new(config.env);
        ws.add_context(&config.context);
        if let Some(dir) = &config.kb_dir {
            ws.add_folder(dir);
        }
        Server {
            ws,
            published: HashMap::new(),
            shutting_down: false,
        }
    }

    /// The workspace as it stands.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// Takes the `initialize` request's parameters: reads the workspace folders and checks
    /// everything. Returns the diagnostics to publish.
    pub fn initialize(&mut self, params: &InitializeParams) -> Vec<Message> {
        let mut roots = Vec::new();
        if let Some(folders) = &params.workspace_folders {
            roots.extend(folders.iter().filter_map(|f| uri::to_path(&f.uri)));
        }
        #[allow(deprecated)] // Older clients send only `rootUri`.
        if roots.is_empty()
            && let Some(root) = params.root_uri.as_ref().and_then(uri::to_path)
        {
            roots.push(root);
        }
        for r in roots {
            self.ws.add_folder(&r);
        }
        self.refresh()
    }

    /// One message in, the messages to send back out (answers and notifications).
    pub fn handle(&mut self, msg: Message) -> Vec<Message> {
        match msg {
            Message::Request(req) => {
                let id = req.id.clone();
                match catch_unwind(AssertUnwindSafe(|| self.request(req))) {
                    Ok(out) => out,
                    Err(_) => vec![Message::Response(Response::new_err(
                        id,
                        ErrorCode::InternalError as i32,
                        "internal error (a bug: please report it with the file)".into(),
                    ))],
                }
            }
            Message::Notification(n) => {
                catch_unwind(AssertUnwindSafe(|| self.notification(n))).unwrap_or_default()
            }
            Message::Response(_) => Vec::new(),
        }
    }

    fn request(&mut self, req: Request) -> Vec<Message> {
        let id = req.id.clone();
        if self.shutting_down && req.method != Shutdown::METHOD {
            return vec![error(
                id,
                ErrorCode::InvalidRequest,
                "the server is shutting down",
            )];
        }
        let answer = match req.method.as_str() {
            Shutdown::METHOD => {
                self.shutting_down = true;
                ok(id, ())
            }
            HoverRequest::METHOD => self.with(req, |s, p: HoverParams| s.hover(p)),
            GotoDefinition::METHOD => self.with(req, |s, p: GotoDefinitionParams| s.definition(p)),
            References::METHOD => self.with(req, |s, p: ReferenceParams| s.references(p)),
            Completion::METHOD => self.with(req, |s, p: CompletionParams| s.completion(p)),
            Formatting::METHOD => self.with(req, |s, p: DocumentFormattingParams| s.format(p)),
            DocumentSymbolRequest::METHOD => {
                self.with(req, |s, p: DocumentSymbolParams| s.symbols(p))
            }
            CodeActionRequest::METHOD => self.with(req, |s, p: CodeActionParams| s.code_actions(p)),
            _ => error(
                id,
                ErrorCode::MethodNotFound,
                &format!("unknown method {}", req.method),
            ),
        };
        vec![answer]
    }

    /// Decodes a request's parameters, answers with `f`'s result or a parameter error.
    fn with<P: DeserializeOwned, R: Serialize>(
        &mut self,
        req: Request,
        f: impl FnOnce(&mut Server, P) -> R,
    ) -> Message {
        match serde_json::from_value::<P>(req.params) {
            Ok(p) => {
                let r = f(self, p);
                ok(req.id, r)
            }
            Err(e) => error(
                req.id,
                ErrorCode::InvalidParams,
                &format!("bad parameters for {}: {e}", req.method),
            ),
        }
    }

    fn notification(&mut self, n: Notification) -> Vec<Message> {
        fn params<P: DeserializeOwned>(n: Notification) -> Option<P> {
            serde_json::from_value(n.params).ok()
        }
        match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                let Some(p) = params::<DidOpenTextDocumentParams>(n) else {
                    return Vec::new();
                };
                let Some(path) = uri::to_path(&p.text_document.uri) else {
                    return Vec::new();
                };
                self.ws.open(&path, p.text_document.text);
            }
            DidChangeTextDocument::METHOD => {
                let Some(p) = params::<DidChangeTextDocumentParams>(n) else {
                    return Vec::new();
                };
                let Some(id) = self.file_of(&p.text_document.uri) else {
                    return Vec::new();
                };
                let Some(f) = self.ws.file(id) else {
                    return Vec::new();
                };
                let mut text = f.text.clone();
                for change in p.content_changes {
                    match change.range {
                        Some(range) => {
                            // Each change's positions refer to the text after the ones before.
                            let lines = crate::text::LineIndex::new(&text);
                            let a = lines.offset(&text, range.start);
                            let b = lines.offset(&text, range.end).max(a);
                            text.replace_range(a..b, &change.text);
                        }
                        None => text = change.text,
                    }
                }
                self.ws.set_text(id, text);
            }
            DidCloseTextDocument::METHOD => {
                let Some(p) = params::<DidCloseTextDocumentParams>(n) else {
                    return Vec::new();
                };
                if let Some(path) = uri::to_path(&p.text_document.uri) {
                    self.ws.close(&path);
                }
            }
            DidSaveTextDocument::METHOD => {
                // The editor's text already counts; nothing changes.
                let _ = params::<DidSaveTextDocumentParams>(n);
                return Vec::new();
            }
            DidChangeWatchedFiles::METHOD => {
                let Some(p) = params::<DidChangeWatchedFilesParams>(n) else {
                    return Vec::new();
                };
                for change in p.changes {
                    if let Some(path) = uri::to_path(&change.uri)
                        && dsl::workspace::is_language_file(&path)
                    {
                        self.ws.read_disk(&path);
                    }
                }
            }
            _ => return Vec::new(),
        }
        self.refresh()
    }

    /// Checks the workspace again; the diagnostics that changed, as notifications.
    pub fn refresh(&mut self) -> Vec<Message> {
        self.ws.analyze();
        let mut out = Vec::new();
        let ids: Vec<FileId> = self
            .ws
            .files()
            .filter(|(_, f)| f.is_checked())
            .map(|(id, _)| id)
            .collect();
        for id in ids {
            let Some(u) = self.uri_of(id) else { continue };
            let diags = self.lsp_diagnostics(id);
            let before = self.published.get(&id);
            if before.is_none_or(|b| *b != diags) && !(before.is_none() && diags.is_empty()) {
                out.push(Message::Notification(Notification::new(
                    PublishDiagnostics::METHOD.into(),
                    PublishDiagnosticsParams {
                        uri: u,
                        diagnostics: diags.clone(),
                        version: None,
                    },
                )));
                self.published.insert(id, diags);
            }
        }
        out
    }

    fn file_of(&self, u: &Uri) -> Option<FileId> {
        self.ws.by_path(&uri::to_path(u)?)
    }

    fn uri_of(&self, id: FileId) -> Option<Uri> {
        match &self.ws.file(id)?.origin {
            Origin::Disk(p) => uri::from_path(p),
            Origin::Context(_) => None,
        }
    }

    fn location(&self, id: FileId, span: Span) -> Option<Location> {
        let f = self.ws.file(id)?;
        Some(Location::new(
            self.uri_of(id)?,
            f.lines.range(&f.text, span),
        ))
    }

    /// The file and byte offset of a position in a document.
    fn offset(&self, u: &Uri, pos: lsp_types::Position) -> Option<(FileId, usize)> {
        let id = self.file_of(u)?;
        let f = self.ws.file(id)?;
        Some((id, f.lines.offset(&f.text, pos)))
    }

    fn lsp_diagnostic(&self, id: FileId, d: &DslDiagnostic) -> Diagnostic {
        let f = self.ws.file(id);
        let range = match (f, d.primary()) {
            (Some(f), Some(l)) if l.file == id => f.lines.range(&f.text, l.span),
            _ => lsp_types::Range::default(),
        };
        let related: Vec<DiagnosticRelatedInformation> = d
            .labels
            .iter()
            .filter(|l| !l.primary)
            .filter_map(|l| {
                Some(DiagnosticRelatedInformation {
                    location: self.location(l.file, l.span)?,
                    message: if l.message.is_empty() {
                        "here".into()
                    } else {
                        l.message.clone()
                    },
                })
            })
            .collect();
        let mut message = d.message.clone();
        if let Some(l) = d.primary().filter(|l| !l.message.is_empty()) {
            message.push_str(&format!(": {}", l.message));
        }
        for n in &d.notes {
            message.push('\n');
            message.push_str(n);
        }
        Diagnostic {
            range,
            severity: Some(match d.severity {
                Severity::Error => DiagnosticSeverity::ERROR,
                Severity::Warning => DiagnosticSeverity::WARNING,
            }),
            code: Some(NumberOrString::String(d.code.to_string())),
            source: Some("prehensile".into()),
            message,
            related_information: (!related.is_empty()).then_some(related),
            ..Diagnostic::default()
        }
    }

    fn lsp_diagnostics(&self, id: FileId) -> Vec<Diagnostic> {
        self.ws
            .diagnostics(id)
            .into_iter()
            .map(|d| self.lsp_diagnostic(id, d))
            .collect()
    }

    fn hover(&mut self, p: HoverParams) -> Option<Hover> {
        let tp = p.text_document_position_params;
        let (id, offset) = self.offset(&tp.text_document.uri, tp.position)?;
        let r = resolve::at(&self.ws, id, offset)?;
        let text = hover::hover(&self.ws, &r.target)?;
        let f = self.ws.file(id)?;
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: text,
            }),
            range: Some(f.lines.range(&f.text, r.span)),
        })
    }

    fn definition(&mut self, p: GotoDefinitionParams) -> Option<GotoDefinitionResponse> {
        let tp = p.text_document_position_params;
        let (id, offset) = self.offset(&tp.text_document.uri, tp.position)?;
        let r = resolve::at(&self.ws, id, offset)?;
        let site = navigate::definition(&self.ws, &r.target)?;
        Some(GotoDefinitionResponse::Scalar(
            self.location(site.file, site.span)?,
        ))
    }

    fn references(&mut self, p: ReferenceParams) -> Option<Vec<Location>> {
        let tp = p.text_document_position;
        let (id, offset) = self.offset(&tp.text_document.uri, tp.position)?;
        let r = resolve::at(&self.ws, id, offset)?;
        let refs = navigate::references(&self.ws, &r.target, p.context.include_declaration);
        Some(
            refs.into_iter()
                .filter_map(|(f, s)| self.location(f, s))
                .collect(),
        )
    }

    fn completion(&mut self, p: CompletionParams) -> Option<CompletionResponse> {
        let tp = p.text_document_position;
        let (id, offset) = self.offset(&tp.text_document.uri, tp.position)?;
        let (start, items) = complete::complete(&self.ws, id, offset);
        let f = self.ws.file(id)?;
        let range = f.lines.range(&f.text, Span::new(start, offset.max(start)));
        let items = items
            .into_iter()
            .map(|it| {
                let (text, format) = match &it.snippet {
                    Some(s) => (s.clone(), InsertTextFormat::SNIPPET),
                    None => (it.label.clone(), InsertTextFormat::PLAIN_TEXT),
                };
                CompletionItem {
                    label: it.label.clone(),
                    kind: Some(match it.kind {
                        ItemKind::Keyword => CompletionItemKind::KEYWORD,
                        ItemKind::Slot => CompletionItemKind::FIELD,
                        ItemKind::Node => CompletionItemKind::ENUM_MEMBER,
                        ItemKind::Unit => CompletionItemKind::UNIT,
                        ItemKind::Function => CompletionItemKind::FUNCTION,
                        ItemKind::Argument => CompletionItemKind::PROPERTY,
                        ItemKind::Name => CompletionItemKind::REFERENCE,
                    }),
                    detail: it.detail.clone(),
                    documentation: it.doc.clone().map(Documentation::String),
                    insert_text_format: Some(format),
                    text_edit: Some(CompletionTextEdit::Edit(TextEdit::new(range, text))),
                    ..CompletionItem::default()
                }
            })
            .collect();
        Some(CompletionResponse::Array(items))
    }

    fn format(&mut self, p: DocumentFormattingParams) -> Option<Vec<TextEdit>> {
        let id = self.file_of(&p.text_document.uri)?;
        let f = self.ws.file(id)?;
        // A file with errors is not formatted (the formatter refuses it): no edits.
        let formatted = dsl::format_file(id, &f.text).ok()?;
        if formatted == f.text {
            return Some(Vec::new());
        }
        let whole = f.lines.range(&f.text, Span::new(0, f.text.len()));
        Some(vec![TextEdit::new(whole, formatted)])
    }

    fn symbols(&mut self, p: DocumentSymbolParams) -> Option<DocumentSymbolResponse> {
        let id = self.file_of(&p.text_document.uri)?;
        Some(DocumentSymbolResponse::Nested(outline::symbols(
            self.ws.file(id)?,
        )))
    }

    /// Quick fixes: each "did you mean `X`?" of a diagnostic in the range replaces the misspelt
    /// word with `X`.
    fn code_actions(&mut self, p: CodeActionParams) -> Option<Vec<CodeActionOrCommand>> {
        let id = self.file_of(&p.text_document.uri)?;
        let f = self.ws.file(id)?;
        let a = f.lines.offset(&f.text, p.range.start);
        let b = f.lines.offset(&f.text, p.range.end);
        let mut out = Vec::new();
        for d in self.ws.diagnostics(id) {
            let Some(l) = d.primary().filter(|l| l.file == id) else {
                continue;
            };
            if l.span.end < a || l.span.start > b {
                continue;
            }
            for fix in crate::fixes::suggestions(&f.text, l.span, &d.notes) {
                let range = f.lines.range(&f.text, fix.span);
                let edit = WorkspaceEdit {
                    changes: Some(HashMap::from([(
                        p.text_document.uri.clone(),
                        vec![TextEdit::new(range, fix.replacement.clone())],
                    )])),
                    ..WorkspaceEdit::default()
                };
                out.push(CodeActionOrCommand::CodeAction(CodeAction {
                    title: format!("replace with `{}`", fix.replacement),
                    kind: Some(CodeActionKind::QUICKFIX),
                    diagnostics: Some(vec![self.lsp_diagnostic(id, d)]),
                    edit: Some(edit),
                    is_preferred: Some(true),
                    ..CodeAction::default()
                }));
            }
        }
        Some(out)
    }
}

fn ok<R: Serialize>(id: RequestId, r: R) -> Message {
    Message::Response(Response::new_ok(id, r))
}

fn error(id: RequestId, code: ErrorCode, message: &str) -> Message {
    Message::Response(Response::new_err(id, code as i32, message.to_string()))
}

/// Runs the server on a connection until the client says `exit`: the `initialize` handshake,
/// then every message in turn.
pub fn serve(connection: &Connection, config: Config) -> Result<(), Error> {
    let (id, params) = connection.initialize_start()?;
    let params: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let result = serde_json::json!({
        "capabilities": capabilities(),
        "serverInfo": ServerInfo {
            name: "prehensile".into(),
            version: Some(env!("CARGO_PKG_VERSION").into()),
        },
    });
    connection.initialize_finish(id, result)?;
    let mut server = Server::new(config);
    send(connection, server.initialize(&params))?;
    for msg in &connection.receiver {
        if let Message::Notification(n) = &msg
            && n.method == "exit"
        {
            return Ok(());
        }
        let out = server.handle(msg);
        send(connection, out)?;
    }
    Ok(())
}

fn send(connection: &Connection, msgs: Vec<Message>) -> Result<(), Error> {
    for m in msgs {
        connection.sender.send(m).map_err(|_| Error::Disconnected)?;
    }
    Ok(())
}
