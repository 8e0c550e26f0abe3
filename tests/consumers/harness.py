"""Drive real, independent VRML97 / X3D software on files that vhc writes.

Three consumers (see README.md beside this file):

* X_ITE (npm ``x_ite`` + ``x_ite-node``) in Node: loads the file, runs its animation on a
  virtual clock and reports joint world positions at chosen times, plus every warning it
  printed.                                          -> :func:`xite_sample`
* Castle Game Engine's ``tovrmlx3d`` (Debian ``view3dscene``): the strictest parser here
  (unknown XML attributes, unparsable values, bad USE, ROUTE type mismatches).
                                                    -> :func:`tovrmlx3d_check`
* ``view3dscene`` under ``xvfb-run``: renders the scene at a time to a PNG.
                                                    -> :func:`view3dscene_screenshot`

Standard library only. A missing tool raises :class:`ConsumerToolMissing` (never a skip:
``install.sh`` installs everything, and CI runs it).
"""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import tempfile
import zlib
from pathlib import Path
from typing import Iterable, Mapping, Sequence, Union

HERE = Path(__file__).resolve().parent
XITE_SCRIPT = HERE / "xite_sample.js"
XITE_PRELOAD = HERE / "xite_preload.js"
NODE_MODULES = HERE / "node_modules"

__all__ = [
    "ConsumerToolMissing",
    "ConsumerToolError",
    "xite_sample",
    "xite_sample_one",
    "xite_problems",
    "tovrmlx3d_check",
    "xsd_validate",
    "view3dscene_screenshot",
    "png_info",
    "gltf_check",
    "blender_gltf",
]


class ConsumerToolMissing(RuntimeError):
    """A consumer program is not installed. Run tests/consumers/install.sh."""


class ConsumerToolError(RuntimeError):
    """A consumer program crashed or answered with something unreadable."""


def _which(program: str) -> str:
    path = shutil.which(program)
    if not path:
        raise ConsumerToolMissing(
            f"'{program}' not found on PATH; run tests/consumers/install.sh "
            "(it installs Debian view3dscene + xvfb and the npm packages)"
        )
    return path


# --------------------------------------------------------------------------------------
# X_ITE

PathsAndTimes = Iterable[
    Union[Mapping, Sequence]  # {"file":..., "times":[...], "names":[...]?} or (path, times[, names])
]


def _normalise_entry(entry) -> dict:
    if isinstance(entry, Mapping):
        file = entry["file"]
        times = entry.get("times", [0.0])
        names = entry.get("names")
    elif isinstance(entry, (str, os.PathLike)):
        file, times, names = entry, [0.0], None
    else:
        file, times, *rest = entry
        names = rest[0] if rest else None
    out = {"file": str(Path(file).resolve()), "times": [float(t) for t in times]}
    if names:
        out["names"] = list(names)
    if isinstance(entry, Mapping) and entry.get("start"):
        out["start"] = {str(k): bool(v) for k, v in entry["start"].items()}
    return out


def _check_xite_installed() -> str:
    node = _which("node")
    for module in ("x_ite", "x_ite-node"):
        if not (NODE_MODULES / module / "package.json").is_file():
            raise ConsumerToolMissing(
                f"npm package '{module}' is not installed in {NODE_MODULES}; "
                "run tests/consumers/install.sh (npm ci in tests/consumers)"
            )
    return node


def xite_sample(paths_and_times: PathsAndTimes, *, timeout: float | None = None,
                fresh_browser: bool = False) -> list[dict]:
    """Load each file in X_ITE (one Node process for all) and sample joint positions.

    ``paths_and_times``: iterable of ``(path, times)`` / ``(path, times, names)`` tuples or
    ``{"file": path, "times": [...], "names": [...], "start": {sensor: loop}}`` dicts (a
    bare path means times [0]); ``start`` starts those named TimeSensors at load with
    that ``loop`` (X_ITE's glTF import does not start its animations' ``Timer1``, …).

    Returns one dict per entry, in order::

        {"file": "/abs/path", "loaded": bool,
         "error": None | "message with line/column",
         "warnings": ["warn: ...", "error: ...", ...],   # all X_ITE printed for this file
         "notes": [...],                                 # harness remarks (USE'd DEF, ...)
         "frames": [{"time": T, "clock": T_used,
                     "joints": {"key": [x, y, z], ...},
                     "timesensors": {"DEF": fraction_changed, ...}}, ...]}   # requested order

    Joint keys: HAnimJoint ``name``, or its DEF name when it has none (world position of
    its ``center``; also H-Anim 1.1 PROTO ``Joint`` instances), and the DEF name of every DEF'd ``Transform`` (world
    position of its local origin). ``names`` restricts the keys (a missing one is a note).
    """
    entries = [_normalise_entry(e) for e in paths_and_times]
    if not entries:
        return []
    node = _check_xite_installed()
    if timeout is None:
        timeout = 60.0 + 10.0 * len(entries)
    with tempfile.TemporaryDirectory(prefix="xite_batch_") as tmp:
        batch = Path(tmp) / "batch.json"
        batch.write_text(json.dumps(entries))
        cmd = [node, "-r", str(XITE_PRELOAD), str(XITE_SCRIPT), "--batch", str(batch)]
        if fresh_browser:
            cmd.append("--fresh-browser")
        try:
            proc = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True,
                                  timeout=timeout, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired as exc:
            raise ConsumerToolError(f"X_ITE batch of {len(entries)} files timed out "
                                    f"after {timeout:.0f} s") from exc
    if proc.returncode != 0:
        raise ConsumerToolError(f"xite_sample.js exited {proc.returncode}:\n{proc.stderr[-4000:]}")
    try:
        results = json.loads(proc.stdout)
    except json.JSONDecodeError as exc:
        raise ConsumerToolError(f"xite_sample.js printed no JSON: {exc}\nstdout: "
                                f"{proc.stdout[:2000]}\nstderr: {proc.stderr[-2000:]}") from exc
    if len(results) != len(entries):
        raise ConsumerToolError(f"xite_sample.js returned {len(results)} results "
                                f"for {len(entries)} files")
    return results


def xite_sample_one(path, times: Sequence[float] = (0.0,), names: Sequence[str] | None = None,
                    **kwargs) -> dict:
    """:func:`xite_sample` for a single file; returns its result dict."""
    return xite_sample([(path, times, names)], **kwargs)[0]


def xite_problems(result: Mapping) -> list[str]:
    """Everything in an X_ITE result that a test should treat as a failure:
    the load error (if any) followed by every warning X_ITE printed."""
    out = []
    if result.get("error"):
        out.append(f"error: {result['error']}")
    out.extend(result.get("warnings", []))
    return out


# --------------------------------------------------------------------------------------
# Castle Game Engine: tovrmlx3d

def _problem_lines(text: str) -> list[str]:
    return [line.rstrip() for line in text.splitlines()
            if "warning" in line.lower() or "error" in line.lower()]


def tovrmlx3d_check(path, *, timeout: float = 60.0) -> list[str]:
    """Parse ``path`` with ``tovrmlx3d`` (converted output discarded) and return every
    stderr line containing "Warning" or "Error" (case-insensitive). tovrmlx3d exits 0 on
    most problems, so an empty list is the only pass. If it exits non-zero (unreadable
    file, XML not well-formed) every non-empty stderr line is returned, so the list is
    never empty then."""
    exe = _which("tovrmlx3d")
    proc = subprocess.run([exe, str(path)], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, errors="replace")
    lines = _problem_lines(proc.stderr)
    if proc.returncode != 0:
        rest = [line.rstrip() for line in proc.stderr.splitlines() if line.strip()]
        lines = [f"Error: tovrmlx3d exited {proc.returncode}"] + rest
    return lines


# --------------------------------------------------------------------------------------
# libxml2's xmllint: X3D XML against the X3D XML Schema of its version

SCHEMAS = HERE.parent / "backends" / "schemas"
# x3d-4.0.xsd imports the XML-Signature schema from w3.org; offline, xmllint skips it
# (the signature is optional and unused) and says so on every run.
_SKIPPED_IMPORT = ("xmldsig-core-schema.xsd", "Skipping the import")


def xsd_validate(paths: Sequence, version: str, *, timeout: float = 300.0) -> dict[str, list[str]]:
    """Validate every X3D XML file in ``paths`` against the X3D ``version`` ("3.3" or
    "4.0") XML Schema in tests/backends/schemas, in ONE ``xmllint --noout --nonet
    --schema`` process (parsing the schema costs seconds). Returns {str(path): problems}:
    every message xmllint printed about that file, empty when it validates."""
    exe = _which("xmllint")
    schema = SCHEMAS / f"x3d-{version}.xsd"
    files = [str(Path(p)) for p in paths]
    proc = subprocess.run([exe, "--noout", "--nonet", "--schema", str(schema), *files], capture_output=True,
                          text=True, timeout=timeout, stdin=subprocess.DEVNULL, errors="replace")
    out: dict[str, list[str]] = {f: [] for f in files}
    validated = set()
    for line in proc.stderr.splitlines():
        if not line.strip() or all(s in line for s in _SKIPPED_IMPORT) or "xmldsig-core" in line:
            continue
        if line.endswith(" validates") and line[: -len(" validates")] in out:
            validated.add(line[: -len(" validates")])
            continue
        owner = next((f for f in files if line.startswith(f + ":") or line.startswith(f + " ")), None)
        if owner is None:
            raise ConsumerToolError(f"xmllint: {line}")
        out[owner].append(line)
    for f in files:
        if f not in validated and not out[f]:
            out[f].append(f"{f}: xmllint did not say that it validates (exit {proc.returncode})")
    return out


# --------------------------------------------------------------------------------------
# Castle Game Engine: view3dscene screenshot

# Printed into view3dscene's log on every start by this Debian build: not about the file.
_VIEW3DSCENE_BENIGN = (
    "Using ApplicationConfig('view3dscene.conf') before the Application.OnInitialize",
)


def view3dscene_screenshot(path, time: float, png_path, *, geometry: str = "400x300",
                           timeout: float = 120.0) -> list[str]:
    """Render ``path`` at animation time ``time`` (seconds) to ``png_path`` with
    ``xvfb-run -a view3dscene FILE --geometry WxH --screenshot T PNG``.

    Returns the warnings/errors about the file: lines containing "Warning" or "Error" from
    view3dscene's own log (``$HOME/.config/view3dscene/view3dscene.log``; each call runs
    with a private temporary HOME so parallel calls don't mix logs) and from its
    stdout/stderr (where it reports a file it could not load), minus a startup warning this
    build always logs. Raises ConsumerToolError if no non-empty PNG was written."""
    xvfb_run = _which("xvfb-run")
    exe = _which("view3dscene")
    png_path = Path(png_path).resolve()
    png_path.parent.mkdir(parents=True, exist_ok=True)
    if png_path.exists():
        png_path.unlink()
    with tempfile.TemporaryDirectory(prefix="view3dscene_home_") as home:
        env = dict(os.environ, HOME=home, XDG_CONFIG_HOME=os.path.join(home, ".config"))
        cmd = [xvfb_run, "-a", "-s", "-screen 0 1024x768x24", exe, str(Path(path).resolve()),
               "--geometry", geometry, "--screenshot", repr(float(time)), str(png_path)]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                                  env=env, stdin=subprocess.DEVNULL, errors="replace")
        except subprocess.TimeoutExpired as exc:
            raise ConsumerToolError(f"view3dscene timed out after {timeout:.0f} s on {path}") from exc
        log_file = Path(home) / ".config" / "view3dscene" / "view3dscene.log"
        log = log_file.read_text(errors="replace") if log_file.exists() else ""
    # The log's lines are not always newline-terminated before the next message.
    text = log.replace("Error while loading", "\nError while loading")
    lines = _problem_lines(text) + _problem_lines(proc.stdout) + _problem_lines(proc.stderr)
    problems = []
    for line in lines:
        if any(b in line for b in _VIEW3DSCENE_BENIGN):
            continue
        if line not in problems:
            problems.append(line)
    if proc.returncode != 0:
        raise ConsumerToolError(f"view3dscene exited {proc.returncode} on {path}:\n"
                                + "\n".join(problems + [proc.stderr[-2000:]]))
    if not png_path.is_file() or png_path.stat().st_size == 0:
        raise ConsumerToolError(f"view3dscene wrote no PNG for {path}:\n" + "\n".join(problems))
    return problems


# --------------------------------------------------------------------------------------
# A tiny PNG reader (8-bit grey/RGB/RGBA, non-interlaced: what view3dscene writes), so a
# test can tell an empty frame from one that shows something.

def png_info(png_path) -> dict:
    """Return ``{"width", "height", "distinct_colors", "background", "foreground_fraction"}``
    for an 8-bit non-interlaced PNG. ``background`` is the most common colour;
    ``foreground_fraction`` the share of pixels of any other colour."""
    data = Path(png_path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{png_path} is not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError(f"{png_path}: no IHDR")
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        raise ValueError(f"{png_path}: unsupported PNG (depth {depth}, colour type {colour}, "
                         f"interlace {interlace})")
    raw = zlib.decompress(idat)
    stride = width * channels
    prev = bytearray(stride)
    counts: dict[bytes, int] = {}
    i = 0
    for _ in range(height):
        ftype = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if ftype == 1:
                line[x] = (line[x] + a) & 0xFF
            elif ftype == 2:
                line[x] = (line[x] + b) & 0xFF
            elif ftype == 3:
                line[x] = (line[x] + ((a + b) >> 1)) & 0xFF
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 0xFF
        for x in range(0, stride, channels):
            px = bytes(line[x:x + channels])
            counts[px] = counts.get(px, 0) + 1
        prev = line
    background, bg_count = max(counts.items(), key=lambda kv: kv[1])
    total = width * height
    return {
        "width": width,
        "height": height,
        "distinct_colors": len(counts),
        "background": tuple(background),
        "foreground_fraction": (total - bg_count) / total,
    }


if __name__ == "__main__":  # pragma: no cover - manual use
    import sys

    files = sys.argv[1:]
    for res in xite_sample([(f, [0.0]) for f in files]):
        print(res["file"], "loaded" if res["loaded"] else "FAILED", xite_problems(res))
    for f in files:
        print(f, "tovrmlx3d:", tovrmlx3d_check(f))


# --------------------------------------------------------------------------------------
# glTF: Khronos glTF-Validator and three.js (one Node process for many files)

GLTF_SCRIPT = HERE / "gltf_check.mjs"


def gltf_check(entries: Iterable[Mapping], *, timeout: float | None = None) -> list[dict]:
    """Validate each glTF/GLB file and read it back in three.js, in one Node process.

    ``entries``: ``{"file": path, "samples": [{"animation": name, "times": [...]}, ...]}``
    (``samples`` optional). Returns one dict per entry, in order::

        {"file": "/abs/path",
         "validator": {"numErrors", "numWarnings", "numInfos", "numHints",
                       "messages": [{"code", "message", "severity", "pointer"}]},
         "three": {"error": None | "...", "warnings": [...], "nodes": [...],
                   "animations": [{"name", "duration"}], "rest": {joint: [x, y, z]},
                   "samples": [{"animation", "frames": [{"time", "joints": {...}}]}]}}

    Joints are the first skin's nodes (every node when there is no skin), by name, at
    the world position of their origin.
    """
    entries = [{**dict(e), "file": str(Path(e["file"]).resolve())} for e in entries]
    if not entries:
        return []
    node = _which("node")
    for module in ("gltf-validator", "three"):
        if not (NODE_MODULES / module / "package.json").is_file():
            raise ConsumerToolMissing(f"npm package '{module}' is not installed in {NODE_MODULES}; run tests/consumers/install.sh")
    if timeout is None:
        timeout = 60.0 + 5.0 * len(entries)
    with tempfile.TemporaryDirectory(prefix="gltf_batch_") as tmp:
        batch = Path(tmp) / "batch.json"
        batch.write_text(json.dumps(entries))
        try:
            proc = subprocess.run([node, str(GLTF_SCRIPT), "--batch", str(batch)], cwd=HERE, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired as exc:
            raise ConsumerToolError(f"glTF batch of {len(entries)} files timed out after {timeout:.0f} s") from exc
    if proc.returncode != 0:
        raise ConsumerToolError(f"gltf_check.mjs exited {proc.returncode}:\n{proc.stderr[-4000:]}")
    try:
        results = json.loads(proc.stdout)
    except json.JSONDecodeError as exc:
        raise ConsumerToolError(f"gltf_check.mjs printed no JSON: {exc}\nstderr: {proc.stderr[-2000:]}") from exc
    if len(results) != len(entries):
        raise ConsumerToolError(f"gltf_check.mjs returned {len(results)} results for {len(entries)} files")
    return results


# --------------------------------------------------------------------------------------
# Blender's glTF importer (Debian `blender`, headless; many files per start)

BLENDER_GLTF_SCRIPT = HERE / "blender_gltf.py"


def blender_gltf(entries: Iterable[Mapping], *, timeout: float | None = None) -> list[dict]:
    """Import each glTF/GLB file in Blender and read joint world positions back.

    ``entries``: ``{"file": path, "joints": [names], "samples": [{"animation": name,
    "times": [...]}]}``. Returns one dict per entry, in order (see blender_gltf.py):
    ``{"file", "error", "animations", "fps", "rest": {joint: xyz},
    "samples": [{"animation", "frames": [{"time", "joints"}]}]}``, positions in glTF's
    frame (+Y up).
    """
    entries = [{**dict(e), "file": str(Path(e["file"]).resolve())} for e in entries]
    if not entries:
        return []
    blender = _which("blender")
    if timeout is None:
        timeout = 120.0 + 10.0 * len(entries)
    with tempfile.TemporaryDirectory(prefix="blender_gltf_") as tmp:
        batch, out = Path(tmp) / "batch.json", Path(tmp) / "out.json"
        batch.write_text(json.dumps(entries))
        env = dict(os.environ, HOME=tmp)  # no user preferences, no stray config
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(BLENDER_GLTF_SCRIPT), "--", str(batch), str(out)]
        try:
            proc = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL, env=env)
        except subprocess.TimeoutExpired as exc:
            raise ConsumerToolError(f"Blender batch of {len(entries)} files timed out after {timeout:.0f} s") from exc
        if proc.returncode != 0 or not out.is_file():
            raise ConsumerToolError(f"blender exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
        results = json.loads(out.read_text())
    if len(results) != len(entries):
        raise ConsumerToolError(f"blender_gltf.py returned {len(results)} results for {len(entries)} files")
    return results
