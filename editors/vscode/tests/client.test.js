// The extension's language client (extension.js), run by Node without VS Code:
// `node --test tests/client.test.js` from editors/vscode (tests/editors/test_vscode_client.py
// runs it under pytest).
//
// Only the `vscode` module is stubbed (a small recording fake, below). The client is the
// REAL vscode-languageclient/node from node_modules, and the end-to-end tests let it
// spawn the REAL server from the settings the extension reads: `python -m vhdsl lsp`
// with this checkout on PYTHONPATH (VH_PYTHON names the Python; default python3). So
// they check that the options extension.js builds start a working `vhc lsp`, that the
// client registers the providers VS Code would call, and that hover, symbols,
// formatting and diagnostics come back through it.
"use strict";

const assert = require("node:assert/strict");
const fs = require("node:fs");
const Module = require("node:module");
const os = require("node:os");
const path = require("node:path");
const { test, after } = require("node:test");

const REPO = path.resolve(__dirname, "..", "..", "..");
const PYTHON = process.env.VH_PYTHON || "python3";
process.env.PYTHONPATH = [REPO, process.env.PYTHONPATH].filter(Boolean).join(path.delimiter);

// ----------------------------------------------------------------- the `vscode` fake

function makeVscode() {
  const state = { settings: {}, errors: [], providers: {}, collections: [], listeners: {} };

  class Disposable {
    constructor(fn) {
      this._fn = fn;
    }
    dispose() {
      if (this._fn) this._fn();
      this._fn = undefined;
    }
    static from(...items) {
      return new Disposable(() => items.forEach((item) => item && item.dispose && item.dispose()));
    }
  }
  class EventEmitter {
    constructor() {
      this._listeners = new Set();
      this.event = (listener, thisArg) => {
        const bound = listener.bind(thisArg);
        this._listeners.add(bound);
        return new Disposable(() => this._listeners.delete(bound));
      };
    }
    fire(value) {
      for (const listener of [...this._listeners]) listener(value);
    }
    dispose() {
      this._listeners.clear();
    }
  }
  class CancellationTokenSource {
    constructor() {
      const cancelled = new EventEmitter();
      this._cancelled = cancelled;
      this.token = { isCancellationRequested: false, onCancellationRequested: cancelled.event };
    }
    cancel() {
      this.token.isCancellationRequested = true;
      this._cancelled.fire();
    }
    dispose() {
      this._cancelled.dispose();
    }
  }
  // workspace.onDidOpenTextDocument and the like: events the test can fire.
  const event = (name) => {
    const emitter = (state.listeners[name] = state.listeners[name] || new EventEmitter());
    return emitter.event;
  };
  class Uri {
    constructor(text) {
      this._text = text;
      this.scheme = text.split(":")[0];
      this.fsPath = this.scheme === "file" ? decodeURIComponent(text.replace(/^file:\/\//, "")) : text;
      this.path = this.fsPath;
    }
    toString() {
      return this._text;
    }
    static parse(text) {
      return new Uri(text);
    }
    static file(file) {
      return new Uri("file://" + encodeURI(file));
    }
  }
  class Position {
    constructor(line, character) {
      this.line = line;
      this.character = character;
    }
  }
  class Range {
    constructor(a, b, c, d) {
      [this.start, this.end] = typeof a === "number" ? [new Position(a, b), new Position(c, d)] : [a, b];
    }
  }
  class MarkdownString {
    constructor(value = "") {
      this.value = value;
    }
    appendMarkdown(text) {
      this.value += text;
      return this;
    }
    appendText(text) {
      this.value += text;
      return this;
    }
    appendCodeblock(code, language = "") {
      this.value += "\n```" + language + "\n" + code + "\n```\n";
      return this;
    }
  }
  class Hover {
    constructor(contents, range) {
      this.contents = Array.isArray(contents) ? contents : [contents];
      this.range = range;
    }
  }
  class TextEdit {
    constructor(range, newText) {
      this.range = range;
      this.newText = newText;
    }
  }
  class Diagnostic {
    constructor(range, message, severity) {
      Object.assign(this, { range, message, severity });
    }
  }
  class DocumentSymbol {
    constructor(name, detail, kind, range, selectionRange) {
      Object.assign(this, { name, detail, kind, range, selectionRange, children: [] });
    }
  }
  // As in VS Code: hierarchical kinds, built by append() from Empty.
  class CodeActionKind {
    constructor(value) { this.value = value; }
    append(part) { return new CodeActionKind(this.value ? `${this.value}.${part}` : part); }
    contains(other) { return this.value === "" || other.value === this.value || other.value.startsWith(`${this.value}.`); }
    intersects(other) { return this.contains(other) || other.contains(this); }
  }
  CodeActionKind.Empty = new CodeActionKind("");
  for (const [name, value] of Object.entries({
    QuickFix: "quickfix", Refactor: "refactor", RefactorExtract: "refactor.extract", RefactorInline: "refactor.inline",
    RefactorMove: "refactor.move", RefactorRewrite: "refactor.rewrite", Source: "source",
    SourceOrganizeImports: "source.organizeImports", SourceFixAll: "source.fixAll", Notebook: "notebook",
  })) {
    CodeActionKind[name] = new CodeActionKind(value);
  }
  const FoldingRangeKind = { Comment: 1, Imports: 2, Region: 3 };
  // Every other class the client may build: keeps its arguments.
  const generic = new Map();
  const genericClass = (name) => {
    if (!generic.has(name)) {
      generic.set(name, { [name]: class { constructor(...args) { this.args = args; } } }[name]);
    }
    return generic.get(name);
  };

  const configuration = (section) => ({
    get: (key, fallback) => {
      const full = section ? `${section}.${key}` : key;
      return Object.prototype.hasOwnProperty.call(state.settings, full) ? state.settings[full] : fallback;
    },
    has: (key) => Object.prototype.hasOwnProperty.call(state.settings, section ? `${section}.${key}` : key),
    inspect: () => undefined,
    update: async () => undefined,
  });
  const diagnosticCollection = (name) => {
    const entries = new Map();
    const collection = {
      name,
      entries,
      set: (uri, diagnostics) => {
        entries.set(String(uri), diagnostics || []);
        (state.listeners.diagnostics || new EventEmitter()).fire({ uri: String(uri), diagnostics });
      },
      delete: (uri) => entries.delete(String(uri)),
      clear: () => entries.clear(),
      forEach: (fn) => entries.forEach((value, key) => fn(Uri.parse(key), value, collection)),
      get: (uri) => entries.get(String(uri)),
      has: (uri) => entries.has(String(uri)),
      dispose: () => entries.clear(),
    };
    state.collections.push(collection);
    return collection;
  };
  // Anything not written out below is a function that does nothing and returns a Disposable.
  const namespace = (members) =>
    new Proxy(members, {
      get: (target, key) => (key in target ? target[key] : () => new Disposable(() => {})),
    });
  const outputChannel = (name) => ({
    name,
    text: "",
    append(text) { this.text += text; },
    appendLine(text) { this.text += text + "\n"; },
    replace(text) { this.text = text; },
    clear() { this.text = ""; },
    show() {},
    hide() {},
    dispose() {},
  });

  const languages = namespace({
    match: (selector, document) =>
      [].concat(selector).some((s) => (typeof s === "string" ? s : s.language) === document.languageId &&
        (!s.scheme || s.scheme === document.uri.scheme)) ? 10 : 0,
    createDiagnosticCollection: diagnosticCollection,
  });
  const registered = new Proxy(languages, {
    get: (target, key) => {
      const name = String(key);
      if (name.startsWith("register")) {
        return (selector, provider, ...rest) => {
          (state.providers[name] = state.providers[name] || []).push({ selector, provider, rest });
          return new Disposable(() => {});
        };
      }
      return target[key];
    },
  });

  const exports = {
    version: "1.82.0",
    Disposable, EventEmitter, CancellationTokenSource, Uri, Position, Range, MarkdownString, Hover, TextEdit, Diagnostic, DocumentSymbol,
    CodeActionKind, FoldingRangeKind,
    workspace: namespace({
      getConfiguration: configuration,
      workspaceFolders: undefined,
      textDocuments: [],
      onDidOpenTextDocument: event("open"),
      onDidChangeTextDocument: event("change"),
      onDidCloseTextDocument: event("close"),
      onDidSaveTextDocument: event("save"),
      onDidChangeConfiguration: event("configuration"),
      createFileSystemWatcher: () => ({ onDidCreate: event("fs"), onDidChange: event("fs"), onDidDelete: event("fs"), dispose() {} }),
    }),
    window: namespace({
      showErrorMessage: async (message) => {
        state.errors.push(message);
        return undefined;
      },
      showWarningMessage: async () => undefined,
      showInformationMessage: async () => undefined,
      createOutputChannel: outputChannel,
      activeTextEditor: undefined,
      visibleTextEditors: [],
    }),
    languages: registered,
    commands: namespace({}),
    env: namespace({ appName: "Node test", language: "en", machineId: "test", sessionId: "test" }),
  };
  const module = new Proxy(exports, {
    get: (target, key) => {
      if (key in target) return target[key];
      if (typeof key === "string" && /^[A-Z]/.test(key)) return genericClass(key);
      return undefined;
    },
  });
  return { module, state, fire: (name, value) => state.listeners[name] && state.listeners[name].fire(value) };
}

const fake = makeVscode();
const resolve = Module._resolveFilename;
Module._resolveFilename = function (request, ...rest) {
  return request === "vscode" ? "vscode" : resolve.call(this, request, ...rest);
};
require.cache.vscode = { id: "vscode", filename: "vscode", loaded: true, exports: fake.module };

const extension = require("../extension.js");
const { TransportKind } = require("vscode-languageclient/node");

function reset(settings) {
  Object.assign(fake.state, { settings, errors: [], providers: {}, collections: [] });
}

function context() {
  return { subscriptions: [], extensionPath: path.resolve(__dirname, ".."), asAbsolutePath: (p) => path.resolve(__dirname, "..", p) };
}

function document(file, text, version = 1) {
  const uri = fake.module.Uri.file(file);
  const lines = text.split("\n");
  return {
    uri,
    fileName: file,
    languageId: "vh",
    version,
    isDirty: false,
    isUntitled: false,
    lineCount: lines.length,
    getText: () => text,
    lineAt: (line) => ({ text: lines[line] }),
  };
}

const token = { isCancellationRequested: false, onCancellationRequested: () => ({ dispose() {} }) };

function provider(name) {
  const entries = fake.state.providers[name];
  assert.ok(entries && entries.length, `the client registered no ${name}; it has ${Object.keys(fake.state.providers)}`);
  return entries[0].provider;
}

function waitForDiagnostics(uri, predicate, timeout = 20000) {
  return new Promise((resolvePromise, reject) => {
    const emitter = (fake.state.listeners.diagnostics = fake.state.listeners.diagnostics || new fake.module.EventEmitter());
    const timer = setTimeout(() => {
      subscription.dispose();
      reject(new Error(`no diagnostics for ${uri} in ${timeout} ms`));
    }, timeout);
    const subscription = emitter.event(({ uri: got, diagnostics }) => {
      if (got === uri && predicate(diagnostics)) {
        clearTimeout(timer);
        subscription.dispose();
        resolvePromise(diagnostics);
      }
    });
  });
}

after(() => extension.deactivate());

// -------------------------------------------------------------------------- options

test("the server options default to `vhc lsp` on stdio", () => {
  reset({});
  assert.deepEqual(extension.serverSettings(), { command: "vhc", args: ["lsp"] });
  assert.deepEqual(extension.serverOptions(), { command: "vhc", args: ["lsp"], transport: TransportKind.stdio });
  assert.equal(TransportKind.stdio, 0);
  assert.deepEqual(extension.clientOptions(), { documentSelector: [{ scheme: "file", language: "vh" }] });
});

test("vh.server.command and vh.server.args are used as they are", () => {
  reset({ "vh.server.command": "/opt/venv/bin/vhc", "vh.server.args": ["lsp", "--verbose"] });
  assert.deepEqual(extension.serverOptions(), {
    command: "/opt/venv/bin/vhc",
    args: ["lsp", "--verbose"],
    transport: TransportKind.stdio,
  });
});

test("the manifest declares what extension.js reads", () => {
  const manifest = JSON.parse(fs.readFileSync(path.join(__dirname, "..", "package.json"), "utf8"));
  assert.equal(manifest.main, "./extension.js");
  assert.deepEqual(manifest.activationEvents, ["onLanguage:vh"]);
  const properties = manifest.contributes.configuration.properties;
  assert.deepEqual(properties["vh.server.command"], { ...properties["vh.server.command"], type: "string", default: "vhc" });
  assert.deepEqual(properties["vh.server.args"].default, ["lsp"]);
  assert.deepEqual(properties["vh.server.args"].items, { type: "string" });
});

test("findCommand looks on PATH and at paths", () => {
  assert.equal(extension.findCommand(process.execPath), process.execPath);
  assert.equal(extension.findCommand(path.basename(process.execPath), { PATH: path.dirname(process.execPath) }),
    path.join(path.dirname(process.execPath), path.basename(process.execPath)));
  assert.equal(extension.findCommand("vhc-surely-not-installed", { PATH: path.dirname(process.execPath) }), undefined);
  assert.equal(extension.findCommand("/nonexistent/vhc"), undefined);
});

// ----------------------------------------------------------------------- error paths

test("a server command that is not installed gives the install hint", async () => {
  reset({ "vh.server.command": "vhc-surely-not-installed" });
  const client = await extension.activate(context());
  assert.equal(client, undefined);
  assert.equal(fake.state.errors.length, 1, String(fake.state.errors));
  const [message] = fake.state.errors;
  assert.match(message, /vhc-surely-not-installed lsp/);
  assert.ok(message.includes('pip install "vhdsl[lsp]"'), message);
  assert.ok(message.includes("vh.server.command"), message);
  await extension.deactivate();
});

test("a server that exits at once gives the install hint", async () => {
  // Like `vhc lsp` without pygls, which prints how to install it and exits 2; this one
  // waits until it has read the whole `initialize`, then a little more: a server gone
  // while the client still writes makes vscode-jsonrpc 8.2.0 reject a write promise
  // that nothing handles (EPIPE), which VS Code only logs but node --test counts.
  const dies = [
    "let input = '';",
    "process.stdin.on('data', (d) => { input += d;",
    "  if (input.includes('\"initialize\"') && input.trim().endsWith('}')) {",
    "    process.stderr.write('vhc lsp needs pygls: pip install \"vhdsl[lsp]\"\\n');",
    "    setTimeout(() => process.exit(2), 100); } });",
  ].join("\n");
  // The client appends `--stdio` (as for `vhc lsp --stdio`): after `--`, node leaves it to the script.
  reset({ "vh.server.command": process.execPath, "vh.server.args": ["-e", dies, "--"] });
  await extension.activate(context());
  const ours = fake.state.errors.filter((m) => m.startsWith("vh: cannot start the language server"));
  assert.equal(ours.length, 1, String(fake.state.errors));
  assert.ok(ours[0].includes('pip install "vhdsl[lsp]"'), ours[0]);
  await extension.deactivate();
});

test("vhc without pygls gives the install hint", async () => {
  // The real `vhc lsp` (main(["lsp", "--stdio"])) in a Python where pygls cannot be
  // imported, as tests/lsp does: it prints how to install it and exits 2.
  const code = "import sys; sys.modules['pygls'] = None\nfrom vhdsl.cli import main\nsys.exit(main(['lsp', *sys.argv[1:]]))";
  reset({ "vh.server.command": PYTHON, "vh.server.args": ["-c", code] });
  const client = await extension.activate(context());
  const ours = fake.state.errors.filter((m) => m.startsWith("vh: cannot start the language server"));
  assert.equal(ours.length, 1, String(fake.state.errors));
  assert.ok(ours[0].includes('pip install "vhdsl[lsp]"') && ours[0].includes("vh.server.command"), ours[0]);
  assert.ok(client && !client.isRunning());
  await extension.deactivate();
});

// ---------------------------------------------------------- end to end, real server

test("the extension starts `python -m vhdsl lsp` and VS Code gets every feature through it", async () => {
  reset({ "vh.server.command": PYTHON, "vh.server.args": ["-m", "vhdsl", "lsp"] });
  const client = await extension.activate(context());
  assert.ok(client, String(fake.state.errors));
  assert.deepEqual(fake.state.errors, []);
  const capabilities = client.initializeResult.capabilities;
  for (const name of ["hoverProvider", "definitionProvider", "completionProvider", "documentSymbolProvider", "documentFormattingProvider",
    "referencesProvider", "renameProvider", "codeActionProvider", "foldingRangeProvider"]) {
    assert.ok(capabilities[name], `the server does not advertise ${name}: ${JSON.stringify(capabilities)}`);
  }
  for (const name of [
    "registerHoverProvider",
    "registerDefinitionProvider",
    "registerCompletionItemProvider",
    "registerDocumentSymbolProvider",
    "registerDocumentFormattingEditProvider",
    "registerReferenceProvider",
    "registerRenameProvider",
    "registerCodeActionsProvider",
    "registerFoldingRangeProvider",
  ]) {
    const { selector } = fake.state.providers[name][0];
    assert.deepEqual(JSON.parse(JSON.stringify(selector)), [{ scheme: "file", language: "vh" }], name);
  }

  const folder = fs.mkdtempSync(path.join(os.tmpdir(), "vh-client-"));
  try {
    // Diagnostics as the file opens: a DOF that does not exist.
    const bad = document(path.join(folder, "bad.vh"), "skeleton S { joint a root { dof rq } }\n");
    const diagnosed = waitForDiagnostics(bad.uri.toString(), (d) => d.length > 0);
    fake.fire("open", bad);
    const diagnostics = await diagnosed;
    assert.equal(diagnostics.length, 1);
    assert.match(diagnostics[0].message, /rq/);
    assert.equal(diagnostics[0].range.start.line, 0);

    // Hover, symbols and formatting, through the providers the client registered.
    const text = "skeleton S {   joint a root { dof rx } }\n";
    const good = document(path.join(folder, "good.vh"), text);
    const cleared = waitForDiagnostics(good.uri.toString(), (d) => d.length === 0);
    fake.fire("open", good);
    await cleared;

    const hover = await provider("registerHoverProvider").provideHover(good, new fake.module.Position(0, text.indexOf("joint a") + 6), token);
    assert.ok(hover, "no hover on the joint");
    const hoverText = hover.contents.map((c) => (typeof c === "string" ? c : c.value)).join("\n");
    assert.match(hoverText, /\ba\b/);

    const symbols = await provider("registerDocumentSymbolProvider").provideDocumentSymbols(good, token);
    assert.ok(symbols && symbols.some((s) => s.name === "S"), JSON.stringify(symbols));

    const edits = await provider("registerDocumentFormattingEditProvider").provideDocumentFormattingEdits(
      good, { tabSize: 4, insertSpaces: true }, token);
    assert.ok(edits && edits.length > 0, "formatting returned no edit");
    assert.ok(edits.some((e) => e.newText.includes("    joint a root {")), JSON.stringify(edits));

    const completion = provider("registerCompletionItemProvider");
    assert.equal(typeof completion.provideCompletionItems, "function");
    assert.equal(typeof provider("registerDefinitionProvider").provideDefinition, "function");
  } finally {
    const server = client._serverProcess;
    const exited = server && server.exitCode === null ? new Promise((done) => server.once("exit", done)) : Promise.resolve();
    await extension.deactivate();
    fs.rmSync(folder, { recursive: true, force: true });
    let timer;
    const late = new Promise((_, reject) => {
      timer = setTimeout(() => reject(new Error("the server did not exit after deactivate()")), 10000);
    });
    await Promise.race([exited, late]).finally(() => clearTimeout(timer));
  }
  assert.ok(!client.isRunning(), "deactivate() left the client running");
});
