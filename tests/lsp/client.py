"""A small LSP client for the tests: JSON-RPC with Content-Length framing over the
stdio of a `python -m vhdsl lsp` child process.

A reader thread parses every message the server sends. Responses are matched to
requests by id; notifications are kept in order so a test can wait for one
(:meth:`LspClient.wait_for`); requests from the server (e.g. work-done progress,
capability registration) are answered with ``null``. Every wait has a timeout, so a
silent or dead server fails the test instead of hanging it.
"""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT = 20.0


class LspError(Exception):
    """The server answered a request with an error, or did not answer in time."""


class LspClient:
    def __init__(self, *args: str, env: dict | None = None):
        environment = dict(os.environ, PYTHONPATH=str(ROOT))
        environment.update(env or {})
        self.process = subprocess.Popen(
            [sys.executable, "-m", "vhdsl", "lsp", *args],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=environment,
            cwd=str(ROOT),
        )
        self.next_id = 0
        self.responses: dict[int, dict] = {}
        self.notifications: list[dict] = []
        self.condition = threading.Condition()
        self.closed = False
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()
        self.stderr: queue.Queue[bytes] = queue.Queue()
        threading.Thread(target=self._drain_stderr, daemon=True).start()

    # ------------------------------------------------------------------ wire
    def _send(self, message: dict) -> None:
        body = json.dumps(message).encode("utf-8")
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()

    def _read(self) -> None:
        stream = self.process.stdout
        try:
            while True:
                length = None
                while True:
                    line = stream.readline()
                    if not line:
                        return
                    line = line.strip()
                    if not line:
                        break
                    name, _, value = line.decode("ascii").partition(":")
                    if name.lower() == "content-length":
                        length = int(value)
                message = json.loads(stream.read(length).decode("utf-8"))
                self._dispatch(message)
        finally:
            with self.condition:
                self.closed = True
                self.condition.notify_all()

    def _drain_stderr(self) -> None:
        for line in self.process.stderr:
            self.stderr.put(line)

    def _dispatch(self, message: dict) -> None:
        if "id" in message and "method" in message:  # a request from the server
            self._send({"jsonrpc": "2.0", "id": message["id"], "result": None})
            return
        with self.condition:
            if "id" in message:
                self.responses[message["id"]] = message
            else:
                self.notifications.append(message)
            self.condition.notify_all()

    # ------------------------------------------------------------------ API
    def request(self, method: str, params=None, timeout: float = TIMEOUT):
        """Send a request and return its result (raises LspError on an error)."""
        self.next_id += 1
        ident = self.next_id
        self._send({"jsonrpc": "2.0", "id": ident, "method": method, "params": params})
        deadline = time.monotonic() + timeout
        with self.condition:
            while ident not in self.responses:
                remaining = deadline - time.monotonic()
                if remaining <= 0 or self.closed:
                    raise LspError(f"no answer to {method} within {timeout} s{self._stderr_tail()}")
                self.condition.wait(remaining)
            response = self.responses.pop(ident)
        if "error" in response:
            raise LspError(f"{method}: {response['error']}", response["error"])
        return response.get("result")

    def notify(self, method: str, params=None) -> None:
        self._send({"jsonrpc": "2.0", "method": method, "params": params})

    def wait_for(self, method: str, predicate=lambda params: True, timeout: float = TIMEOUT) -> dict:
        """The params of the first notification ``method`` not yet taken for which
        ``predicate`` holds (and takes it)."""
        deadline = time.monotonic() + timeout
        with self.condition:
            while True:
                for index, message in enumerate(self.notifications):
                    if message.get("method") == method and predicate(message.get("params")):
                        del self.notifications[index]
                        return message.get("params")
                remaining = deadline - time.monotonic()
                if remaining <= 0 or self.closed:
                    raise LspError(f"no {method} notification within {timeout} s{self._stderr_tail()}")
                self.condition.wait(remaining)

    def diagnostics(self, uri: str, version: int | None = None, timeout: float = TIMEOUT) -> list[dict]:
        """The next diagnostics published for ``uri`` (for ``version`` if given)."""
        params = self.wait_for(
            "textDocument/publishDiagnostics",
            lambda p: p["uri"] == uri and (version is None or p.get("version") == version),
            timeout,
        )
        return params["diagnostics"]

    def initialize(self, capabilities: dict | None = None, root: Path | None = None) -> dict:
        """initialize (with ``root`` as the one workspace folder; the repository by
        default) and initialized."""
        folder = (root or ROOT).resolve()
        result = self.request(
            "initialize",
            {
                "processId": os.getpid(),
                "rootUri": folder.as_uri(),
                "workspaceFolders": [{"uri": folder.as_uri(), "name": folder.name}],
                "capabilities": capabilities or {},
            },
        )
        self.notify("initialized", {})
        return result

    def open(self, uri: str, text: str, version: int = 1) -> None:
        self.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "vh", "version": version, "text": text}})

    def change(self, uri: str, text: str, version: int) -> None:
        self.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]})

    def close(self, uri: str) -> None:
        self.notify("textDocument/didClose", {"textDocument": {"uri": uri}})

    def error(self, method: str, params=None, timeout: float = TIMEOUT) -> dict:
        """Send a request that must fail; return its error object."""
        try:
            self.request(method, params, timeout)
        except LspError as failure:
            if failure.args and isinstance(failure.args[-1], dict):
                return failure.args[-1]
            raise
        raise AssertionError(f"{method} succeeded")

    def at(self, method: str, uri: str, line: int, character: int, **extra):
        return self.request(method, {"textDocument": {"uri": uri}, "position": {"line": line, "character": character}, **extra})

    def shutdown(self, timeout: float = TIMEOUT) -> int:
        """shutdown, exit, and the process's exit code."""
        try:
            self.request("shutdown", None, timeout)
            self.notify("exit", None)
            return self.process.wait(timeout)
        finally:
            self.kill()

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait(5)
        for stream in (self.process.stdin, self.process.stdout, self.process.stderr):
            try:
                stream.close()
            except OSError:
                pass

    def _stderr_tail(self) -> str:
        lines = []
        while not self.stderr.empty():
            lines.append(self.stderr.get_nowait().decode("utf-8", errors="replace"))
        return ("\nserver stderr:\n" + "".join(lines[-20:])) if lines else ""
