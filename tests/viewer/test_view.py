"""`vhc view` in a real browser: the page loads X_ITE from the local npm copy (and
nothing from elsewhere), draws the figure, moves with the slider, shows the DOF curve
from the server's JSON, and follows edits — a new pose, or the new diagnostics
instead of a stale figure."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import threading
import time
import urllib.request

import numpy as np
import pytest

from tests.conftest import ROOT, example_files
from vhdsl.cli import main

WAVE = """use humanoid

motion wave of Humanoid {
  duration 2 s; loop; interpolate linear
  key 0 %   { l_shoulder.rz = 0 deg; r_knee.rx = 0 deg }
  key 50 %  { l_shoulder.rz = 150 deg; l_elbow.rx = -60 deg; r_knee.rx = 90 deg }
  key 100 % { l_shoulder.rz = 0 deg; r_knee.rx = 0 deg }
}
"""


def _replace(path, text):
    """Write the file as most editors save it: a new file renamed over the old, so the
    viewer never reads it half written (a plain write_text raced the watcher at high
    load: it once read the truncated file and showed that file's error)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _check(path):
    from vhdsl.cli import analyze_path, exit_for
    from vhdsl.ir.model import Model

    program, diagnostics, sources = analyze_path(path, {})
    if program is None or exit_for(diagnostics) != 0:
        return None, diagnostics, sources
    return Model(program, diagnostics, sources), diagnostics, sources


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """A viewer of a scratch copy of WAVE, served in this process."""
    from vhdsl.viewer.assets import xite_dir
    from vhdsl.viewer.server import Viewer, serve

    xite = xite_dir()
    assert xite is not None, "X_ITE for vhc view is missing: run bash vhdsl/viewer/install.sh"
    path = tmp_path_factory.mktemp("view") / "wave.vh"
    _replace(path, WAVE)
    server = serve(Viewer(str(path), _check), xite, 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/", path
    server.shutdown()
    server.server_close()


def _canvas_pixels(page) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(page.locator("#canvas").screenshot())).convert("RGB")).astype(int)


def _figure_fraction(pixels) -> float:
    """Pixels that are not the background (the most common colour)."""
    flat = pixels.reshape(-1, 3)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    return float((flat != colours[counts.argmax()]).any(axis=1).mean())


# Every HAnimJoint's world position as X_ITE has it: the scene walked from its root
# nodes through the SAI, each transform's matrix built by SFMatrix4f.setTransform
# (X3D's T·C·R·SR·S·-SR·-C), the joint's location being its center in world space.
JOINTS_IN_XITE = """() => {
  const scene = X3D.getBrowser(document.querySelector('#canvas')).currentScene;
  const out = {};
  function visit(node, parent) {
    if (!node) return;
    const type = node.getNodeTypeName();
    let world = parent;
    if (type === 'Transform' || type === 'HAnimHumanoid' || type === 'HAnimJoint') {
      const local = new X3D.SFMatrix4f();
      local.setTransform(node.translation, node.rotation, node.scale, node.scaleOrientation, node.center);
      world = local.multRight(parent);
    }
    if (type === 'HAnimJoint') {
      const c = world.multVecMatrix(node.center);
      out[node.name] = [c.x, c.y, c.z];
    }
    const next = type === 'HAnimHumanoid' ? node.skeleton : (node.children || []);
    for (let i = 0; i < next.length; i++) visit(next[i], world);
  }
  for (let i = 0; i < scene.rootNodes.length; i++) visit(scene.rootNodes[i], new X3D.SFMatrix4f());
  return out;
}"""


def _set_time(page, t: float) -> None:
    page.locator("#time").fill(str(t))
    page.wait_for_function(f"Math.abs(parseFloat(document.body.dataset.time) - {t}) < 1e-6")
    # X_ITE applies the new fraction and draws on its next animation frames: wait for
    # three of them, then a little more for a loaded machine.
    page.evaluate("new Promise(done => requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(done))))")
    page.wait_for_timeout(200)


def test_page_plays_scrubs_shows_curves_and_follows_edits(chromium, served, tmp_path):
    url, path = served
    page = chromium.new_page(viewport={"width": 1100, "height": 650})
    elsewhere, problems = [], []
    page.on("request", lambda r: None if r.url.startswith(url) or r.url.startswith("data:") else elsewhere.append(r.url))
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.goto(url)
    page.wait_for_selector("body[data-status=ready]", timeout=90_000)
    assert page.locator("#keys span").count() == 3  # the three key times, marked on the timeline
    assert page.locator("#diagnostics").inner_text() == "no problems"

    # the figure: not blank, and it moves with the slider
    _set_time(page, 0.0)
    at_rest = _canvas_pixels(page)
    page.screenshot(path=str(tmp_path / "view-0.png"))
    assert _figure_fraction(at_rest) > 0.02 and len(np.unique(at_rest.reshape(-1, 3), axis=0)) > 20
    _set_time(page, 1.0)
    raised = _canvas_pixels(page)
    page.screenshot(path=str(tmp_path / "view-1.png"))
    assert (raised != at_rest).any(axis=-1).mean() > 0.005
    # the pose X_ITE shows is vhc's own forward kinematics, at a key and between keys
    model, _, _ = _check(str(path))
    motion = model.motion("wave")
    for t in (1.0, 0.37):
        _set_time(page, t)
        shown = page.evaluate(JOINTS_IN_XITE)
        fk = motion.skeleton.forward(motion.sample(times=[t]).values).positions[0]
        assert len(shown) == len(motion.skeleton.joints)
        worst = max(np.abs(np.array(shown[n]) - fk[j]).max() for j, n in enumerate(motion.skeleton.joint_names))
        assert worst < 1e-5, (t, worst)  # measured: 1.6e-7 m
    _set_time(page, 2.0)  # a loop's end is its start
    assert (np.abs(_canvas_pixels(page) - at_rest).max(axis=-1) > 40).mean() < 0.002

    # the DOF picker: the curve drawn in the page is the server's JSON of that DOF
    page.select_option("#dof", "r_knee.rx")
    page.wait_for_function("document.querySelector('#curve').getContext('2d').getImageData(0, 0, 420, 220).data.some(v => v > 0)")
    curve = json.loads(urllib.request.urlopen(url + "api/curve?dof=r_knee.rx").read())
    assert curve["unit"] == "deg" and curve["key_values"] == pytest.approx([0.0, 90.0, 0.0])
    assert curve["key_times"] == pytest.approx([0.0, 1.0, 2.0]) and curve["limits"] == pytest.approx([0.0, 135.0])
    blue = page.evaluate(
        "(() => { const d = document.querySelector('#curve').getContext('2d').getImageData(0, 0, 420, 220).data;"
        " let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i+2] > 140 && d[i] < 80) n++; return n; })()"
    )
    assert blue > 200  # the curve and its key points are drawn

    # an edit: a new pose at the same time
    _set_time(page, 1.0)
    before = _canvas_pixels(page)
    _replace(path, WAVE.replace("l_shoulder.rz = 150 deg", "l_shoulder.rz = 20 deg "))
    page.wait_for_selector("body[data-status=ready][data-version='2']", timeout=60_000)
    _set_time(page, 1.0)
    after = _canvas_pixels(page)
    page.screenshot(path=str(tmp_path / "view-edited.png"))
    assert (after != before).any(axis=-1).mean() > 0.002

    # a broken edit: the diagnostics, and no stale figure
    _replace(path, WAVE.replace("150 deg", "150 dge"))
    page.wait_for_selector("body[data-status=error][data-version='3']", timeout=60_000)
    text = page.locator("#diagnostics").inner_text()
    assert "error[VH" in text and "wave.vh:6:" in text
    assert page.locator("#broken").is_visible() and not page.locator("#canvas").is_visible()
    page.screenshot(path=str(tmp_path / "view-broken.png"))

    # fixed again: the figure is back
    _replace(path, WAVE)
    page.wait_for_selector("body[data-status=ready][data-version='4']", timeout=60_000)
    assert page.locator("#canvas").is_visible()
    _set_time(page, 0.0)
    assert _figure_fraction(_canvas_pixels(page)) > 0.02
    assert elsewhere == [] and problems == []
    page.close()


def test_server_state_and_scene_are_the_compile(served):
    url, path = served
    state = json.loads(urllib.request.urlopen(url + "api/state").read())
    assert state["ok"] and state["motion"] == "wave" and state["duration"] == 2.0 and state["loop"]
    assert [d["name"] for d in state["dofs"]] == ["l_shoulder.rz", "l_elbow.rx", "r_knee.rx"]
    scene = urllib.request.urlopen(url + state["scene"].lstrip("/")).read().decode()
    from vhdsl.backends.targets import emit_model

    model, _, _ = _check(str(path))
    assert scene == emit_model(model, "x3d", motion="wave")
    for bad in ("x_ite/../../server.py", "page/../server.py", "nothing"):
        with pytest.raises(urllib.error.HTTPError) as error:
            urllib.request.urlopen(url + bad)
        assert error.value.code == 404


def test_vhc_view_command_serves_on_loopback(tmp_path):
    path = tmp_path / "wave.vh"
    _replace(path, WAVE)
    process = subprocess.Popen(
        [sys.executable, "-m", "vhdsl", "view", str(path), "--no-browser"],
        stderr=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    try:
        line = process.stderr.readline()
        assert line.startswith("vhc view: http://127.0.0.1:"), line
        url = line.split()[2]
        state = json.loads(urllib.request.urlopen(url + "api/state", timeout=30).read())
        assert state["ok"] and state["motion"] == "wave"
    finally:
        process.terminate()
        process.wait(timeout=30)


def test_without_xite_it_is_vh941(tmp_path, capsys, monkeypatch):
    import vhdsl.viewer.assets as assets

    monkeypatch.setattr(assets, "xite_dir", lambda: None)
    assert main(["view", str(ROOT / "examples" / "walk.vh"), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert "error[VH941]" in err and "install.sh" in err


@pytest.mark.parametrize("path", example_files(), ids=lambda p: p.name)
def test_every_example_plays_in_the_page(chromium, path):
    """Each stdlib and example file in the page: the figure is drawn, and the joints X_ITE
    shows a third of the way through the motion are vhc's forward kinematics."""
    from vhdsl.viewer.assets import xite_dir
    from vhdsl.viewer.server import Viewer, serve

    viewer = Viewer(str(path), _check)
    server = serve(viewer, xite_dir(), 0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    page = chromium.new_page(viewport={"width": 900, "height": 560})
    problems = []
    page.on("pageerror", lambda e: problems.append(str(e)))
    try:
        page.goto(f"http://127.0.0.1:{server.server_address[1]}/")
        page.wait_for_selector("body[data-status=ready]", timeout=90_000)
        state = viewer.current().state
        t = round(state["duration"] / 3, 3)
        _set_time(page, t)
        assert _figure_fraction(_canvas_pixels(page)) > 0.002  # seed_right_leg is small: the leg alone, far from the rest pose
        shown = page.evaluate(JOINTS_IN_XITE)
        model, _, _ = _check(str(path))
        if state["motion"]:
            motion = model.motion(state["motion"])
            skeleton, q = motion.skeleton, motion.sample(times=[t]).values
        else:
            skeleton = model.skeleton()
            q = np.zeros((1, len(skeleton.dofs)))
        fk = skeleton.forward(q).positions[0]
        worst = max(np.abs(np.array(shown[n]) - fk[j]).max() for j, n in enumerate(skeleton.joint_names))
        assert worst < TOLERANCE, worst
        assert problems == []
    finally:
        page.close()
        server.shutdown()
        server.server_close()


# measured: at most 7e-6 m (walk.vh, whose B-spline the X3D samples at 30 fps); 2e-16 at rest
TOLERANCE = 1e-4


def test_an_edit_to_a_used_module_reloads_too(tmp_path):
    """The server watches every file the check read: here the skeleton's own module."""
    from vhdsl.viewer.server import Viewer

    (tmp_path / "arm.vh").write_text("skeleton Arm {\n  joint shoulder root { dof rz [-90 deg, 90 deg]; segment upper { length 0.3 m; direction (1, 0, 0) } }\n}\n")
    main_file = tmp_path / "main.vh"
    main_file.write_text('use "./arm.vh"\nmotion lift of Arm { duration 1 s; key 0 s { shoulder.rz = 0 deg } key 1 s { shoulder.rz = 80 deg } }\n')
    viewer = Viewer(str(main_file), _check)
    assert viewer.current().state["ok"] and viewer.current().state["version"] == 1
    assert viewer.current().state["version"] == 1  # nothing changed: no new check
    (tmp_path / "arm.vh").write_text("skeleton Arm {\n  joint shoulder root { dof rz [-45 deg, 45 deg]; segment upper { length 0.3 m; direction (1, 0, 0) } }\n}\n")
    state = viewer.current().state
    assert state["version"] == 2 and not state["ok"]
    assert "error[VH404]" in state["diagnostics"]  # 80 deg is now outside the limits
    assert viewer.curve("shoulder.rz") is None  # no stale curve either


def test_a_misspelt_motion_is_a_usage_error(capsys):
    assert main(["view", str(ROOT / "examples" / "walk.vh"), "--motion", "wlak", "--no-browser"]) == 2
    assert "no motion `wlak`" in capsys.readouterr().err
