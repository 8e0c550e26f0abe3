"""The `vhc view` server: standard-library HTTP on 127.0.0.1.

Routes (all GET):

* ``/`` and ``/page/...`` — the page (``page/index.html``, ``viewer.js``, ``viewer.css``);
* ``/x_ite/...`` — the X_ITE browser files, from the installed npm package only;
* ``/api/state`` — JSON: ``version`` (increases on every reload), ``ok``,
  ``diagnostics`` (the rendered text, warnings included), and when ok the motion:
  ``motion``, ``skeleton``, ``duration``, ``loop``, ``key_times``, ``dofs`` (name,
  unit, limits) and ``scene`` (the URL of the compiled X3D of this version);
* ``/scene.x3d?v=N`` — the compiled X3D (the back end's output, byte for byte);
* ``/api/curve?dof=J.D`` — one DOF's curve: ``times``, ``values``, ``key_times``,
  ``key_values``, ``limits``, ``unit`` (:mod:`vhdsl.pictures.curves`).

**Reloading.** Every ``/api/state`` request compares the size and modification time
of each file the last check read (the file and the modules it uses) with what they
were; when one changed, the file is checked again. A broken file gives ``ok: false``
and its diagnostics, never the last good scene: the page shows the errors instead of
a stale figure. The page polls twice a second, so no thread watches the files.
"""

from __future__ import annotations

import json
import mimetypes
import threading
from dataclasses import dataclass, field
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, unquote, urlparse

from vhdsl.viewer.assets import PAGE

mimetypes.add_type("text/javascript", ".js")
mimetypes.add_type("text/javascript", ".mjs")
mimetypes.add_type("model/x3d+xml", ".x3d")


@dataclass
class Snapshot:
    """One check of the file: ``version``; ``state`` the JSON of /api/state; ``x3d``
    the compiled scene (None when the check failed); ``motion`` the MotionIR;
    ``sources`` the sources for units; ``stamps`` path -> (size, mtime_ns)."""

    version: int
    state: dict
    x3d: bytes | None = None
    motion: object = None
    sources: dict = field(default_factory=dict)
    stamps: dict = field(default_factory=dict)


def _stamp(path: str):
    try:
        st = Path(path).stat()
    except OSError:
        return None
    return (st.st_size, st.st_mtime_ns)


class Viewer:
    """Checks ``path`` with ``check(path) -> (Model | None, diagnostics, sources)``
    and keeps the latest :class:`Snapshot`; ``motion_name`` picks the motion (default:
    the file's first)."""

    def __init__(self, path: str, check, motion_name: str | None = None):
        self.path = path
        self.check = check
        self.motion_name = motion_name
        self._lock = threading.Lock()
        self.snapshot = self._build(1)

    def current(self) -> Snapshot:
        """The snapshot, rebuilt first when a file it read has changed."""
        with self._lock:
            if any(_stamp(p) != s for p, s in self.snapshot.stamps.items()):
                self.snapshot = self._build(self.snapshot.version + 1)
            return self.snapshot

    def _build(self, version: int) -> Snapshot:
        from vhdsl.diagnostics.render import render_text

        stamps = {self.path: _stamp(self.path)}
        try:
            model, diagnostics, sources = self.check(self.path)
        except Exception as error:  # noqa: BLE001 - the page must say it, not die
            return Snapshot(version, {"version": version, "ok": False, "diagnostics": f"internal error[VH902]: {type(error).__name__}: {error}\n"}, stamps=stamps)
        for name in sources or {}:
            if Path(name).is_file():
                stamps.setdefault(name, _stamp(name))
        text = render_text(list(diagnostics), sources) if diagnostics else ""
        if model is None:
            return Snapshot(version, {"version": version, "ok": False, "diagnostics": text or "the file could not be checked\n"}, stamps=stamps)
        try:
            motion, x3d = self._compile(model)
        except ValueError as error:
            return Snapshot(version, {"version": version, "ok": False, "diagnostics": text + f"vhc view: {error}\n"}, stamps=stamps)
        from vhdsl.pictures import curves

        skeleton = motion.skeleton if motion is not None else model.skeleton()
        dofs = curves.animated_dofs(motion) if motion is not None else []
        state = {
            "version": version,
            "ok": True,
            "diagnostics": text,
            "file": self.path,
            "skeleton": skeleton.name,
            "motion": motion.name if motion is not None else None,
            "duration": motion.duration if motion is not None else 0.0,
            "loop": bool(motion.loop) if motion is not None else False,
            "key_times": motion.key_times().tolist() if (motion is not None and motion.keys is not None) else [],
            "dofs": [
                {"name": skeleton.dofs[d].name, "unit": curves.declared_unit(skeleton.dofs[d], sources), "kind": skeleton.dofs[d].kind}
                for d in dofs
            ],
            "scene": f"/scene.x3d?v={version}",
        }
        return Snapshot(version, state, x3d, motion, dict(sources or {}), stamps)

    def _compile(self, model):
        from vhdsl.backends.targets import SelectionError, emit_model

        names = model.motion_names
        if self.motion_name is not None and self.motion_name not in names:
            raise ValueError(f"no motion `{self.motion_name}`; motions: {', '.join(names) or 'none'}")
        name = self.motion_name or (names[0] if names else None)
        try:
            text = emit_model(model, "x3d", motion=name)
        except SelectionError as error:
            raise ValueError(str(error)) from None
        except Exception as error:  # a CompileError carries diagnostics
            diagnostics = getattr(error, "diagnostics", None)
            if diagnostics is None:
                raise
            from vhdsl.diagnostics.render import render_text

            raise ValueError("\n" + render_text(list(diagnostics), model.sources)) from None
        return (model.motion(name) if name else None), text.encode("utf-8")

    def curve(self, dof: str) -> dict | None:
        from vhdsl.pictures import curves

        snap = self.current()
        motion = snap.motion
        if motion is None or dof not in motion.skeleton.dof_names:
            return None
        (panel,) = curves.dof_panels(motion, [motion.skeleton.dof_index(dof)], snap.sources)
        finite = panel.limits is not None
        return {
            "dof": dof,
            "unit": panel.unit,
            "times": panel.times.tolist(),
            "values": panel.values[:, 0].tolist(),
            "key_times": panel.key_times.tolist(),
            "key_values": panel.key_values[:, 0].tolist() if len(panel.key_times) else [],
            # JSON has no infinity: an open end is null
            "limits": [v if abs(v) != float("inf") else None for v in panel.limits] if finite else None,
            "outside": panel.outside.tolist(),
        }


def make_handler(viewer: Viewer, xite: Path):
    class Handler(BaseHTTPRequestHandler):
        server_version = "vhc-view"

        def log_message(self, format, *args):  # noqa: A002 - quiet: the terminal is the user's
            pass

        def _send(self, status, body: bytes, kind: str, cache: bool = False):
            self.send_response(status)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "max-age=3600" if cache else "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _json(self, data, status=HTTPStatus.OK):
            self._send(status, json.dumps(data).encode("utf-8"), "application/json")

        def _file(self, root: Path, relative: str, cache: bool):
            target = (root / unquote(relative)).resolve()
            if root not in target.parents or not target.is_file():  # nothing outside root
                self._send(HTTPStatus.NOT_FOUND, b"not found", "text/plain")
                return
            kind = mimetypes.guess_type(target.name)[0] or "application/octet-stream"
            self._send(HTTPStatus.OK, target.read_bytes(), kind, cache)

        def do_GET(self):  # noqa: N802 - the http.server name
            url = urlparse(self.path)
            route = url.path
            try:
                if route in ("/", "/index.html"):
                    self._file(PAGE, "index.html", False)
                elif route.startswith("/page/"):
                    self._file(PAGE, route[len("/page/") :], False)
                elif route.startswith("/x_ite/"):
                    self._file(xite, route[len("/x_ite/") :], True)
                elif route == "/api/state":
                    self._json(viewer.current().state)
                elif route == "/scene.x3d":
                    snap = viewer.current()
                    if snap.x3d is None:
                        self._send(HTTPStatus.CONFLICT, b"the file has errors", "text/plain")
                    else:
                        self._send(HTTPStatus.OK, snap.x3d, "model/x3d+xml")
                elif route == "/api/curve":
                    dof = parse_qs(url.query).get("dof", [""])[0]
                    data = viewer.curve(dof)
                    self._json(data if data is not None else {"error": f"no DOF `{dof}` in the motion"}, HTTPStatus.OK if data else HTTPStatus.NOT_FOUND)
                else:
                    self._send(HTTPStatus.NOT_FOUND, b"not found", "text/plain")
            except (BrokenPipeError, ConnectionResetError):
                pass

    return Handler


def serve(viewer: Viewer, xite: Path, port: int = 0) -> ThreadingHTTPServer:
    """A server bound to 127.0.0.1:``port`` (0: any free port); call
    ``serve_forever()`` on it (``server_address[1]`` is the port)."""
    server = ThreadingHTTPServer(("127.0.0.1", port), make_handler(viewer, xite))
    server.daemon_threads = True
    return server
