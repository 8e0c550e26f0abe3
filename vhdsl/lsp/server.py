"""`vhc lsp`: the language server, over stdio, built on pygls.

pygls does the protocol plumbing (JSON-RPC framing, initialize/shutdown, document
sync, capability negotiation); this module turns its requests into calls to
:mod:`.analysis`, :mod:`.features` and :mod:`.references`, and their byte spans into
LSP ranges in the negotiated position encoding (UTF-16 unless the client offers another).

**Nothing slow runs on the event loop.** Each document is analysed (`vhc check` and
`vhc lint` of the editor's text) in one worker thread: when it is opened or saved at
once, after a change once typing pauses for :data:`DEBOUNCE` seconds. While an
analysis runs, further changes only mark the document for one more analysis when it
ends, so the worker never falls behind the typing. Every request (hover, definition,
completion, symbols, folding, code actions) is answered from the document's last
finished analysis — the last one whose text parsed, when the latest does not — so it
never waits for an analysis in progress; only the very first request on a document
waits for its first analysis. Formatting, references and rename run in a second
thread, which also prepares each analysis's outline and folding ranges as soon as it
ends (until they are ready, those two requests get the previous analysis's answer, as
every request does while an analysis runs); a document's first outline, which has no
previous one, is prepared by the worker before the diagnostics go out. Those two are
kept in wire form, their JSON made once (:mod:`.wire`), so the event loop never
converts a thousand symbols per request. Diagnostics in other files (a module the
document uses) are published to those files and cleared when they go away. The
worker's first job, queued before the client's first message is read, is a warm-up
(:func:`warm_up`), so a document opened later does not pay the stages' imports.
"""

from __future__ import annotations

import asyncio
import bisect
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from json.encoder import encode_basestring_ascii as _string  # JSON of a str, as json.dumps
from urllib.parse import unquote, urlparse

from lsprotocol import types

try:  # pygls 2
    from pygls.lsp.server import LanguageServer
except ImportError:  # pygls 1.x
    from pygls.server import LanguageServer

from vhdsl.diagnostics.model import Severity
from vhdsl.lsp import features
from vhdsl.lsp.analysis import Analysis, analyze_document
from vhdsl.lsp.positions import UTF16, end_position, offset, position
from vhdsl.lsp.wire import Prepared, Protocol
from vhdsl.source import SourceFile, Span

DEBOUNCE = 0.02
"""Seconds of quiet after a change before the document is analysed again. It only
has to gather the notifications one edit sends at once (a paste, an auto-closed
bracket): a longer burst of typing cannot pile analyses up anyway, since changes
made while one runs ask for a single more when it ends. Every change's diagnostics
wait this long, so it is kept short (it was 50 ms)."""

_SEVERITY = {
    Severity.ERROR: types.DiagnosticSeverity.Error,
    Severity.WARNING: types.DiagnosticSeverity.Warning,
    Severity.NOTE: types.DiagnosticSeverity.Information,
}
_SYMBOL_KIND = {
    "skeleton": types.SymbolKind.Class,
    "joint": types.SymbolKind.Object,
    "segment": types.SymbolKind.Field,
    "site": types.SymbolKind.Constant,
    "mirror": types.SymbolKind.Interface,
    "motion": types.SymbolKind.Function,
    "key": types.SymbolKind.Key,
    "frames": types.SymbolKind.Array,
}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def uri_to_path(uri: str) -> str:
    """The file path of a ``file:`` URI; other schemes keep the URI as the name."""
    parsed = urlparse(uri)
    if parsed.scheme != "file":
        return uri
    path = unquote(parsed.path)
    if len(path) > 2 and path[0] == "/" and path[2] == ":":  # file:///C:/x on Windows
        path = path[1:]
    return str(Path(path))


def path_to_uri(path: str | Path) -> str:
    text = str(path)
    return text if "://" in text else Path(text).resolve().as_uri()


def range_of(source: SourceFile, span: Span, encoding: str) -> types.Range:
    (l1, c1), (l2, c2) = position(source, span.start, encoding), position(source, span.end, encoding)
    return types.Range(types.Position(l1, c1), types.Position(l2, c2))


def lsp_diagnostics(analysis: Analysis, uri: str, encoding: str) -> dict[str, list[types.Diagnostic]]:
    """The analysis's findings as LSP diagnostics, by the URI of the file they are in
    (the document's own URI always present). Runs in the worker, beside the analysis."""
    by_file: dict[str, list[types.Diagnostic]] = {uri: []}
    for d in analysis.diagnostics:
        if d.span is None or d.span.path not in analysis.sources:
            target, source, span = uri, analysis.source, Span(analysis.path, 0, 0)
        else:
            source, span = analysis.sources[d.span.path], d.span
            target = uri if d.span.path == analysis.path else path_to_uri(analysis.file_of(d.span.path))
        message = d.message + (f"\nhelp: {d.help}" if d.help else "")
        related = []
        for label in d.labels:
            other = analysis.sources.get(label.span.path)
            if other is not None:
                location = types.Location(path_to_uri(analysis.file_of(label.span.path)), range_of(other, label.span, encoding))
                related.append(types.DiagnosticRelatedInformation(location, label.message))
        by_file.setdefault(target, []).append(
            types.Diagnostic(
                range=range_of(source, span, encoding),
                message=message,
                severity=_SEVERITY.get(d.severity, types.DiagnosticSeverity.Error),
                code=d.code,
                source="vhc",
                related_information=related or None,
            )
        )
    return by_file


@dataclass
class Document:
    """What the server knows of one open document.

    ``latest`` the last finished analysis; ``good`` the last one whose text parsed
    (what requests read); ``with_skeletons`` the last one that had checked skeletons
    (completion works from it while the text does not parse); ``running`` the analysis
    in the worker, ``again`` whether the text changed since it started; ``timer`` the
    debounce; ``first`` done when the first analysis is; ``published`` the other files
    this document published diagnostics to."""

    uri: str
    latest: Analysis | None = None
    good: Analysis | None = None
    with_skeletons: Analysis | None = None
    running: asyncio.Future | None = None
    again: bool = False
    timer: asyncio.TimerHandle | None = None
    first: asyncio.Future | None = None
    published: set[str] = field(default_factory=set)
    preparing: object = None  # the side thread's job that prepares the latest answers
    prepared: Analysis | None = None  # the latest analysis whose answers are ready
    source: SourceFile | None = None  # the current text, with its trivia once scanned
    source_version: int | None = None

    @property
    def current(self) -> Analysis | None:
        return self.good or self.latest


class VhServer(LanguageServer):
    """The server's state: one :class:`Document` per open document, the two threads,
    and the configuration errors already shown as a window message."""

    def __init__(self):
        from vhdsl._version import __version__

        super().__init__("vhc", __version__, protocol_cls=Protocol)
        self.documents: dict[str, Document] = {}
        self.worker = ThreadPoolExecutor(1, thread_name_prefix="vhc-analysis")
        self.side = ThreadPoolExecutor(1, thread_name_prefix="vhc-requests")
        self.shown: set[str] = set()
        self.modules = None  # the workspace's parsed files, for references (made on first use)

    # ------------------------------------------------------------------ helpers
    @property
    def encoding(self) -> str:
        chosen = getattr(getattr(self, "server_capabilities", None), "position_encoding", None)
        return str(chosen.value if hasattr(chosen, "value") else chosen or UTF16)

    def text_of(self, uri: str) -> str:
        return self.workspace.get_text_document(uri).source

    def source_of(self, uri: str) -> SourceFile:
        """The document's current text as a SourceFile, made once per version (so its
        trivia is scanned once however many requests read it)."""
        text_document = self.workspace.get_text_document(uri)
        document = self.documents.get(uri)
        if document is None:
            return SourceFile(uri_to_path(uri), text_document.source)
        if document.source is None or document.source_version != text_document.version or document.source.text != text_document.source:
            analysed = document.latest
            if analysed is not None and analysed.source.text == text_document.source:
                document.source = analysed.source  # its trivia scanned in the side thread
            else:
                document.source = SourceFile(uri_to_path(uri), text_document.source)
            document.source_version = text_document.version
        return document.source

    def range_of(self, source: SourceFile, span: Span) -> types.Range:
        return range_of(source, span, self.encoding)

    def location(self, analysis: Analysis, span: Span) -> types.Location | None:
        source = analysis.sources.get(span.path)
        if source is None:
            return None
        return types.Location(path_to_uri(analysis.file_of(span.path)), self.range_of(source, span))

    def offset_of(self, analysis: Analysis, where: types.Position) -> int:
        return offset(analysis.source, where.line, where.character, self.encoding)

    # ------------------------------------------------------------------ analysis
    def schedule(self, uri: str, delay: float) -> None:
        """Analyse ``uri`` after ``delay`` seconds (a later call restarts the wait)."""
        document = self.documents.setdefault(uri, Document(uri))
        loop = asyncio.get_running_loop()
        if document.first is None:
            document.first = loop.create_future()
        if document.timer is not None:
            document.timer.cancel()
        document.timer = loop.call_later(delay, self.start, uri)

    def start(self, uri: str) -> None:
        """Hand the document's current text to the worker (or, if an analysis of it
        is running, ask for one more when that ends)."""
        document = self.documents.get(uri)
        if document is None:
            return
        document.timer = None
        if document.running is not None:
            document.again = True
            return
        text_document = self.workspace.get_text_document(uri)
        text, version, encoding = text_document.source, text_document.version, self.encoding
        first = document.good is None  # no outline yet that a request could be given

        def work():
            analysis = analyze_document(text, uri_to_path(uri))
            if first and analysis.module is not None:
                # The first outline of a document: the editor asks for it as soon as
                # it opens the file, and it has no older one to be given meanwhile.
                # Made here, before the diagnostics go out (about 20 ms), rather than
                # in the side thread while the first requests compete for the GIL.
                self.prepare(analysis, encoding)
            return analysis, lsp_diagnostics(analysis, uri, encoding)

        document.running = asyncio.get_running_loop().run_in_executor(self.worker, work)
        document.running.add_done_callback(lambda done: self.finished(uri, version, done))

    def finished(self, uri: str, version: int | None, done: asyncio.Future) -> None:
        """On the event loop: keep the analysis, publish its diagnostics, start the
        analysis asked for meanwhile."""
        document = self.documents.get(uri)
        if document is None or document.running is not done:
            return  # closed meanwhile
        document.running = None
        if done.cancelled():
            return
        error = done.exception()
        if error is not None:  # a bug in vhc: say so rather than go silent
            self.show(f"vhc could not analyse {uri_to_path(uri)}: {type(error).__name__}: {error}", types.MessageType.Error)
        else:
            analysis, by_file = done.result()
            document.latest = analysis
            if analysis.module is not None:
                document.good = analysis
            if analysis.skeletons:
                document.with_skeletons = analysis
            self.publish(document, by_file, version)
            if ("symbols", self.encoding) in analysis.answers:
                document.prepared = analysis  # prepared in the worker (a first analysis)
            elif analysis.module is not None and not document.again:
                # The outline and the folds, ready before the editor asks for them.
                document.preparing = job = self.side.submit(self.prepare, analysis, self.encoding)
                job.add_done_callback(lambda _: setattr(document, "prepared", analysis))
            for d in analysis.diagnostics:
                if d.code == "VH920":
                    self.show(f"vhc: {d.message}", types.MessageType.Warning)
        if document.first is not None and not document.first.done():
            document.first.set_result(None)
        if document.again:
            document.again = False
            self.start(uri)

    def publish(self, document: Document, by_file: dict[str, list[types.Diagnostic]], version: int | None) -> None:
        uri = document.uri
        others = set(by_file) - {uri}
        for stale in document.published - others:
            by_file[stale] = []
        document.published = others
        for target, items in by_file.items():
            self.send_diagnostics(target, items, version if target == uri else None)

    def send_diagnostics(self, uri: str, items: list[types.Diagnostic], version: int | None) -> None:
        params = types.PublishDiagnosticsParams(uri=uri, diagnostics=items, version=version)
        if hasattr(self, "text_document_publish_diagnostics"):
            self.text_document_publish_diagnostics(params)
        else:  # pygls 1.x
            self.publish_diagnostics(uri, items, version)

    def show(self, message: str, kind: types.MessageType) -> None:
        """A window message, once per distinct text (not on every keystroke)."""
        if message in self.shown:
            return
        self.shown.add(message)
        if hasattr(self, "window_show_message"):
            self.window_show_message(types.ShowMessageParams(kind, message))
        else:  # pygls 1.x
            self.show_message(message, kind)

    @staticmethod
    def prepare(analysis: Analysis, encoding: str) -> None:
        from vhdsl.syntax.lexer import trivia

        trivia(analysis.source)  # first (2 ms): completion, asked at once, reads it
        symbols_answer(analysis, encoding)
        folding_answer(analysis)

    async def analysis(self, uri: str) -> Analysis | None:
        """The analysis requests read: the last good one, without waiting for one in
        progress (only a document's first analysis is waited for)."""
        document = self.documents.get(uri)
        if document is None:  # a request before didOpen: analyse it now, off the loop
            self.schedule(uri, 0)
            document = self.documents[uri]
        if document.current is None and document.first is not None:
            await asyncio.shield(document.first)
        return document.current

    async def answered(self, uri: str, analysis: Analysis, key) -> Analysis:
        """The analysis to take answer ``key`` from: ``analysis`` itself, or — while
        the side thread still prepares that answer for it — the previous analysis whose
        answers are ready (the last good answer, as for every request); with none
        ready, the side thread's job is awaited rather than done twice at once."""
        document = self.documents.get(uri)
        if key in analysis.answers or document is None:
            return analysis
        job, ready = document.preparing, document.prepared
        if job is not None and not job.done():
            if ready is not None and key in ready.answers:
                return ready
            await asyncio.wrap_future(job)
        return analysis

    def in_side_thread(self, function, *args):
        return asyncio.get_running_loop().run_in_executor(self.side, function, *args)


server = VhServer()


WARM_UP = """use humanoid
// the server's warm-up: every stage an analysis of a keyed motion goes through
skeleton WarmUp(height = 1.8 m) {
    joint root root {
        at (0, 1, 0) m
        dof rx [-90 deg, 90 deg], ty
        segment trunk {
            length 0.1 H
            mass 1 kg
        }
    }
}
motion warm_up of Humanoid {
    duration 1 s
    interpolate linear
    // a key
    key 0 s { l_knee.rx = 0 deg; vl5.rx = 1 deg }
    key 0.5 s { l_knee.rx = 10 deg; vl5.rx = 2 deg }
    key 1 s { l_knee.rx = 20 deg; vl5.rx = 3 deg }
}
"""
"""A small document analysed (and outlined) once in the worker at start-up."""


def warm_up() -> None:
    """Analyse :data:`WARM_UP` and prepare its outline, and drop the result: the
    imports and first calls of every stage (lark's parser, the IR, numpy's and the
    lint rules' modules, the formatter) cost about 0.5 s CPU once per process, which
    the document opened first would otherwise pay before its diagnostics.
    :func:`serve` queues it as the worker's first job, before the client's first
    message is read, so it runs while the client starts and the handshake goes on; an
    open that comes later finds it done, one that comes at once waits no longer than
    it would have. Any error is ignored: a real document's analysis reports its own."""
    try:
        analysis = analyze_document(WARM_UP, "<vhc warm-up>")
        if analysis.module is not None:
            VhServer.prepare(analysis, UTF16)
        import vhdsl.format.printer  # noqa: F401 - what formatting (the side thread) imports
    except Exception:  # noqa: BLE001 - a warm-up is never worth a failure
        pass


@server.feature(types.INITIALIZED)
def initialized(ls: VhServer, params: types.InitializedParams) -> None:
    # The analysis thread holds the GIL in slices: a short slice lets the event loop
    # answer a request within a few milliseconds while an analysis runs.
    sys.setswitchinterval(0.001)


@server.feature(types.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: VhServer, params: types.DidOpenTextDocumentParams) -> None:
    ls.schedule(params.text_document.uri, 0)


@server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: VhServer, params: types.DidChangeTextDocumentParams) -> None:
    ls.schedule(params.text_document.uri, DEBOUNCE)


@server.feature(types.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: VhServer, params: types.DidSaveTextDocumentParams) -> None:
    ls.schedule(params.text_document.uri, 0)


@server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: VhServer, params: types.DidCloseTextDocumentParams) -> None:
    uri = params.text_document.uri
    document = ls.documents.pop(uri, None)
    if document is None:
        return
    if document.timer is not None:
        document.timer.cancel()
    if document.first is not None and not document.first.done():
        document.first.set_result(None)
    for target in {uri} | document.published:
        ls.send_diagnostics(target, [], None)


@server.feature(types.TEXT_DOCUMENT_HOVER)
async def hover(ls: VhServer, params: types.HoverParams) -> types.Hover | None:
    analysis = await ls.analysis(params.text_document.uri)
    if analysis is None:
        return None
    found = features.hover(analysis, ls.offset_of(analysis, params.position))
    if found is None:
        return None
    text, span = found
    return types.Hover(
        contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
        range=ls.range_of(analysis.source, span),
    )


@server.feature(types.TEXT_DOCUMENT_DEFINITION)
async def definition(ls: VhServer, params: types.DefinitionParams) -> list[types.Location] | None:
    analysis = await ls.analysis(params.text_document.uri)
    if analysis is None:
        return None
    spans = features.definition(analysis, ls.offset_of(analysis, params.position))
    locations = [loc for span in spans if (loc := ls.location(analysis, span)) is not None]
    return locations or None


@server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions(trigger_characters=["."]))
async def completion(ls: VhServer, params: types.CompletionParams) -> types.CompletionList:
    from vhdsl.syntax.lexer import trivia

    uri = params.text_document.uri
    await ls.analysis(uri)
    source = ls.source_of(uri)
    text = source.text
    at = offset(source, params.position.line, params.position.character, ls.encoding)
    document = ls.documents.get(uri)
    current = document.with_skeletons if document is not None else None
    if current is None:
        # No analysis of this document had skeletons: one of its `use` lines and
        # complete skeleton blocks alone (off the loop).
        declarations = features.declarations_only(text)
        current = await ls.in_side_thread(lambda: analyze_document(declarations, source.path, lint=False))
    items = features.completion(current, text, at, trivia(source))
    kinds = {"joint": types.CompletionItemKind.Module, "dof": types.CompletionItemKind.Field}
    return types.CompletionList(
        is_incomplete=False,
        items=[types.CompletionItem(label=c.label, kind=kinds[c.kind], detail=c.detail, sort_text=c.sort) for c in items],
    )


def _wire_positions(source: SourceFile, encoding: str):
    """A function giving the JSON of the LSP position of a byte offset of ``source``
    (what :func:`~vhdsl.lsp.positions.position` gives, without its per-call checks when
    a byte is a unit)."""
    if not source.is_ascii:
        return lambda at: '{"line":%d,"character":%d}' % position(source, at, encoding)
    starts, end, find = source.line_starts, len(source.data), bisect.bisect_right

    def at(offset: int) -> str:
        offset = 0 if offset < 0 else end if offset > end else offset
        line = find(starts, offset) - 1
        return '{"line":%d,"character":%d}' % (line, offset - starts[line])

    return at


def symbols_answer(analysis: Analysis, encoding: str) -> Prepared:
    """The outline of an analysed document: DocumentSymbol[] in wire form (the JSON
    lsprotocol's converter makes of those types, written directly: a thousand
    symbols' dicts and their encoding cost three times as much), kept on the
    analysis."""
    key = ("symbols", encoding)
    found = analysis.answers.get(key)
    if found is None:
        printer = []

        def text_of(expression) -> str:  # one printer for every key time, made if needed
            if not printer:  # (a run's keys need none: the printer's import is 30 ms)
                from vhdsl.format.printer import expression_printer

                printer.append(expression_printer(analysis.source))
            return printer[0](expression)

        point = _wire_positions(analysis.source, encoding)
        kinds = {name: kind.value for name, kind in _SYMBOL_KIND.items()}
        parts: list[str] = []
        put = parts.append

        def write(symbol: features.Symbol) -> None:
            span, name = symbol.span, symbol.name_span
            put(
                '{"name":%s,"kind":%d,"range":{"start":%s,"end":%s},"selectionRange":{"start":%s,"end":%s}'
                % (_string(symbol.name), kinds[symbol.kind], point(span.start), point(span.end), point(name.start), point(name.end))
            )
            if symbol.detail:
                put(',"detail":' + _string(symbol.detail))
            if symbol.children:
                put(',"children":[')
                for index, child in enumerate(symbol.children):
                    if index:
                        put(",")
                    write(child)
                put("]")
            put("}")

        put("[")
        for index, symbol in enumerate(features.document_symbols(analysis.module, text_of)):
            if index:
                put(",")
            write(symbol)
        put("]")
        found = analysis.answers[key] = Prepared("".join(parts))
    return found


def folding_answer(analysis: Analysis) -> Prepared:
    """The folding ranges of an analysed document: FoldingRange[] in wire form, kept
    on the analysis."""
    found = analysis.answers.get("folding")
    if found is None:
        folds = features.folding_ranges(analysis.module, analysis.source)
        text = ",".join('{"startLine":%d,"endLine":%d,"kind":"%s"}' % (f.start, f.end, f.kind) for f in folds)
        found = analysis.answers["folding"] = Prepared(f"[{text}]")
    return found


@server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
async def document_symbol(ls: VhServer, params: types.DocumentSymbolParams) -> Prepared | list:
    analysis = await ls.analysis(params.text_document.uri)
    if analysis is None:
        return []
    return symbols_answer(await ls.answered(params.text_document.uri, analysis, ("symbols", ls.encoding)), ls.encoding)


@server.feature(types.TEXT_DOCUMENT_FOLDING_RANGE)
async def folding_range(ls: VhServer, params: types.FoldingRangeParams) -> Prepared | list:
    analysis = await ls.analysis(params.text_document.uri)
    if analysis is None:
        return []
    return folding_answer(await ls.answered(params.text_document.uri, analysis, "folding"))


@server.feature(
    types.TEXT_DOCUMENT_CODE_ACTION,
    types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix]),
)
def code_action(ls: VhServer, params: types.CodeActionParams) -> list[types.CodeAction]:
    """Quick fixes from the "did you mean" help of the diagnostics the client sends:
    replace the diagnostic's range by each suggestion (the first is preferred)."""
    uri = params.text_document.uri
    source = ls.source_of(uri)
    actions: list[types.CodeAction] = []
    for d in params.context.diagnostics:
        if d.source != "vhc":
            continue
        start = offset(source, d.range.start.line, d.range.start.character, ls.encoding)
        end = offset(source, d.range.end.line, d.range.end.character, ls.encoding)
        written = source.data[start:end].decode("utf-8", errors="replace")
        if not re.fullmatch(r"[A-Za-z_][\w.]*", written):
            continue  # the range is not a name: nothing to replace it by
        for index, name in enumerate(features.suggestions(d.message)):
            if name == written or ("." in written) != ("." in name):
                continue  # the same, or a suggestion for part of the range only
            edit = types.WorkspaceEdit(changes={uri: [types.TextEdit(range=d.range, new_text=name)]})
            actions.append(
                types.CodeAction(
                    title=f"Replace `{written}` with `{name}`",
                    kind=types.CodeActionKind.QuickFix,
                    diagnostics=[d],
                    edit=edit,
                    is_preferred=index == 0,
                )
            )
    return actions


@server.feature(types.TEXT_DOCUMENT_REFERENCES)
async def references(ls: VhServer, params: types.ReferenceParams) -> list[types.Location] | None:
    from vhdsl.lsp import workspace

    uri = params.text_document.uri
    found = await ls.in_side_thread(workspace.find, ls, uri, params.position, params.context.include_declaration)
    if found is None:
        return None
    return [types.Location(u, r) for u, r in found[1]]


@server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
async def prepare_rename(ls: VhServer, params: types.PrepareRenameParams):
    from vhdsl.lsp import workspace

    found = await ls.in_side_thread(workspace.find, ls, params.text_document.uri, params.position, True)
    if found is None:
        return None
    target, _ = found
    return types.PrepareRenamePlaceholder(range=target[1], placeholder=target[0].name)


@server.feature(types.TEXT_DOCUMENT_RENAME)
async def rename(ls: VhServer, params: types.RenameParams) -> types.WorkspaceEdit | None:
    from vhdsl.lsp import workspace

    return await ls.in_side_thread(workspace.rename, ls, params.text_document.uri, params.position, params.new_name)


@server.feature(types.TEXT_DOCUMENT_FORMATTING)
async def formatting(ls: VhServer, params: types.DocumentFormattingParams) -> list[types.TextEdit] | None:
    uri = params.text_document.uri
    text = ls.text_of(uri)
    document = ls.documents.get(uri)
    good = document.good if document is not None else None
    # The last analysis parsed this very text already: format its AST.
    known = good is not None and good.source.text == text
    source = good.source if known else SourceFile(uri_to_path(uri), text)
    encoding = ls.encoding

    def work():
        from vhdsl.format import check_equivalent
        from vhdsl.format.printer import format_module
        from vhdsl.syntax.parser import parse_source

        module = good.module if known else parse_source(source)[0]
        if module is None:
            return None, None
        formatted = format_module(source, module)
        if formatted == source.text:
            return formatted, None
        return formatted, check_equivalent(source, formatted, module)

    formatted, why = await ls.in_side_thread(work)
    if formatted is None:
        return None  # a syntax error: the diagnostics already say where
    if formatted == source.text:
        return []
    if why is not None:  # a formatter bug: never hand the editor a lossy result
        ls.show(f"vhc fmt refused to format this file (a bug in vhc): {why}", types.MessageType.Error)
        return None
    line, character = end_position(source, encoding)
    whole = types.Range(types.Position(0, 0), types.Position(line, character))
    return [types.TextEdit(range=whole, new_text=formatted)]


def serve() -> int:
    """Run the server on stdin/stdout until the client says exit."""
    server.worker.submit(warm_up)  # the worker's first job: see warm_up
    server.start_io()
    return 0
