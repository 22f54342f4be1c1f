// The client side of the prehensile language server: starts `prehensile lsp` on stdio for the
// grasp-language files and lets vscode-languageclient carry every request. No other logic lives
// here: diagnostics, hover, completion and formatting are the server's.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("prehensile");
  const command = config.get("server.path", "prehensile");
  const args = ["lsp", ...config.get("server.extraArgs", [])];
  const serverOptions = {
    run: { command, args, transport: TransportKind.stdio },
    debug: { command, args, transport: TransportKind.stdio },
  };
  const clientOptions = {
    documentSelector: [{ scheme: "file", language: "prehensile" }],
    synchronize: {
      // Files changed outside the editor are read again (rules refer to nodes in other files).
      fileEvents: vscode.workspace.createFileSystemWatcher("**/*.{rules,tax,facts,grasp,case}"),
    },
  };
  client = new LanguageClient("prehensile", "Prehensile", serverOptions, clientOptions);
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
