"""`vhc plot`: the plotted data is the IR's sampling (keys at their times, curves,
limits, samples outside them), in the declared units; files are deterministic; a
missing matplotlib is VH940, not a traceback."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import vhdsl
from tests.conftest import ROOT, example_files
from vhdsl.cli import main
from vhdsl.pictures import curves, plot

WALK = ROOT / "examples" / "walk.vh"
LEG = ROOT / "examples" / "seed_right_leg.vh"
# Keys inside [0, 90] deg whose interpolating B-spline overshoots 90 deg between the
# two 90 deg keys; the second DOF is declared in radians.
OVERSHOOT = """
skeleton Arm {
  joint shoulder root { dof rz [0 deg, 90 deg]; segment upper { length 0.3 m; direction (1, 0, 0) } }
  joint elbow of shoulder { at end; dof rz [-1.5 rad, 1.5 rad]; segment fore { length 0.25 m; direction (1, 0, 0) } }
}
motion swing of Arm {
  duration 3 s; interpolate bspline
  key 0 s { shoulder.rz = 0 deg; elbow.rz = 0 rad }
  key 1 s { shoulder.rz = 90 deg; elbow.rz = 1 rad }
  key 2 s { shoulder.rz = 90 deg }
  key 3 s { shoulder.rz = 0 deg; elbow.rz = 0 rad }
}
"""


def _axes(figure, title):
    found = [ax for ax in figure.axes if ax.get_gid() == f"panel:{title}"]
    assert len(found) == 1, [ax.get_gid() for ax in figure.axes]
    return found[0]


def _artist(ax, gid):
    found = [a for a in ax.get_children() if a.get_gid() == gid]
    assert len(found) == 1, gid
    return found[0]


def test_walk_knee_curve_and_keys_are_the_irs_sampling():
    model = vhdsl.load(WALK)
    motion = model.motion("walk")
    panels = curves.dof_panels(motion, curves.resolve_dofs(motion.skeleton, dofs=["r_knee.rx"]), model.sources)
    figure = plot.draw(panels, "walk")
    ax = _axes(figure, "r_knee.rx")
    line = _artist(ax, "curve:value")
    t, y = (np.asarray(v, dtype=float) for v in line.get_data())
    knee = motion.skeleton.dof_index("r_knee.rx")
    np.testing.assert_allclose(y, np.degrees(motion.sample(times=t).values[:, knee]), atol=1e-9)
    assert t[0] == 0 and math.isclose(t[-1], motion.duration)
    keys = _artist(ax, "keys:value").get_offsets()
    key_times = np.array([k.time for k in motion.keys if "r_knee.rx" in k.values])
    key_degrees = np.degrees([k.values["r_knee.rx"] for k in motion.keys if "r_knee.rx" in k.values])
    np.testing.assert_allclose(keys[:, 0], key_times)
    np.testing.assert_allclose(keys[:, 1], key_degrees, atol=1e-9)
    # the keys lie on the curve: the sampled times include them
    np.testing.assert_allclose(np.interp(key_times, t, y), key_degrees, atol=1e-9)
    assert len(key_times) == 11 and math.isclose(key_degrees[7], 58.0)  # walk.vh at 70 %: 58 deg of flexion in early swing
    band = _artist(ax, "limits")
    ys = band.get_patch_transform().transform(band.get_path().vertices)[:, 1]
    assert np.allclose([ys.min(), ys.max()], [0.0, 135.0])  # the stdlib knee: [0 deg, 135 deg]
    assert not [a for a in ax.get_children() if a.get_gid() == "outside"]


def test_overshoot_is_drawn_in_the_warning_colour_and_radians_stay_radians(tmp_path):
    path = tmp_path / "arm.vh"
    path.write_text(OVERSHOOT)
    model = vhdsl.load(path)
    motion = model.motion("swing")
    panels = curves.dof_panels(motion, curves.animated_dofs(motion), model.sources)
    assert [(p.title, p.unit) for p in panels] == [("shoulder.rz", "deg"), ("elbow.rz", "rad")]
    shoulder, elbow = panels
    assert shoulder.outside.any() and not elbow.outside.any()
    over = shoulder.times[shoulder.outside]
    assert over.min() > 1.0 and over.max() < 2.0  # between the two 90 deg keys
    assert (shoulder.values[shoulder.outside, 0] > 90.0).all()
    assert (shoulder.values[~shoulder.outside, 0] <= 90.0 + 1e-9).all()
    np.testing.assert_allclose(elbow.values[:, 0], motion.sample(times=elbow.times).values[:, 1])
    assert elbow.limits == (-1.5, 1.5)
    figure = plot.draw(panels, "swing")
    bad = _artist(_axes(figure, "shoulder.rz"), "outside").get_offsets()
    np.testing.assert_allclose(bad[:, 0], over)
    assert tuple(_artist(_axes(figure, "shoulder.rz"), "outside").get_facecolor()[0][:3]) != tuple(
        _artist(_axes(figure, "shoulder.rz"), "keys:value").get_facecolor()[0][:3]
    )


def test_positions_of_the_seed_leg_are_its_fig5_keys():
    """seed_right_leg.vh is the seed's PositionInterpolator (cm): the plotted world x/y/z
    of the leg at the key times are those key values in metres."""
    model = vhdsl.load(LEG)
    motion = model.motion("seed_right_leg")
    joints = curves.resolve_joints(motion.skeleton, ["r_leg", "r_talocrural", "r_forefoot_tip"])
    figure = plot.draw(curves.position_panels(motion, joints), "leg")
    ax = _axes(figure, "r_leg")
    keys = {label: _artist(ax, f"keys:{label}").get_offsets() for label in "xyz"}
    expected = np.array([[k.values[f"r_leg.t{c}"] for c in "xyz"] for k in motion.keys])
    for c, label in enumerate("xyz"):
        np.testing.assert_allclose(keys[label][:, 0], [k.time for k in motion.keys])
        np.testing.assert_allclose(keys[label][:, 1], expected[:, c], atol=1e-12)
    assert math.isclose(keys["x"][4, 1], 1.269) and math.isclose(keys["y"][4, 1], -2.448)
    ankle = _axes(figure, "r_talocrural")
    t, z = (np.asarray(v, dtype=float) for v in _artist(ankle, "curve:z").get_data())
    fk = motion.skeleton.forward(motion.sample(times=t).values).positions[:, motion.skeleton.joint_index("r_talocrural")]
    np.testing.assert_allclose(z, fk[:, 2], atol=1e-12)
    toe = _axes(figure, "site r_forefoot_tip")
    t, y = (np.asarray(v, dtype=float) for v in _artist(toe, "curve:y").get_data())
    sites = motion.skeleton.forward(motion.sample(times=t).values).site_positions[:, 0]
    np.testing.assert_allclose(y, sites[:, 1], atol=1e-12)


def test_long_motion_is_sampled_within_a_bound():
    model = vhdsl.load(ROOT / "examples" / "mocap_sample.vh")
    motion = model.motion(model.motion_names[0])
    t = curves.sample_times(motion)
    assert np.allclose(t, np.arange(len(t)) / motion.rate)  # a frame table's own rows
    assert len(curves.sample_times(motion, fps=1e6)) <= curves.MAX_SAMPLES


@pytest.mark.parametrize("path", [p for p in example_files() if "motion " in p.read_text()], ids=lambda p: p.name)
def test_every_example_plots(path, tmp_path, capsys):
    out = tmp_path / "plot.png"
    assert main(["plot", str(path), "-o", str(out)]) == 0
    from tests.pictures.pngs import png_stats

    stats = png_stats(out)
    assert stats["distinct"] > 8 and 0.01 < stats["ink"] < 0.6, stats


def test_svg_and_pdf_are_byte_identical_from_run_to_run(tmp_path, capsys):
    for ext in ("svg", "pdf", "png"):
        a, b = tmp_path / f"a.{ext}", tmp_path / f"b.{ext}"
        for out in (a, b):
            assert main(["plot", str(WALK), "--joint", "r_knee", "-o", str(out)]) == 0
        assert a.read_bytes() == b.read_bytes(), ext
    assert b"Date" not in (tmp_path / "a.svg").read_bytes()


def test_selection_errors_are_usage_errors(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["plot", str(WALK), "--dof", "r_kne.rx", "-o", str(out)]) == 2
    assert "did you mean `r_knee.rx`" in capsys.readouterr().err
    assert main(["plot", str(WALK), "--joint", "r_knee", "-o", str(tmp_path / "x.gif")]) == 2
    assert ".pdf, .png, .svg" in capsys.readouterr().err
    assert main(["plot", str(ROOT / "stdlib" / "humanoid.vh"), "-o", str(out)]) == 2
    assert "no motion" in capsys.readouterr().err
    assert not out.exists()


def test_a_broken_file_writes_nothing_and_keeps_the_old_picture(tmp_path, capsys):
    bad = tmp_path / "bad.vh"
    bad.write_text(OVERSHOOT.replace("90 deg; elbow", "90 dg; elbow"))
    out = tmp_path / "x.png"
    out.write_bytes(b"old")
    assert main(["plot", str(bad), "-o", str(out)]) == 1
    assert "error[" in capsys.readouterr().err
    assert out.read_bytes() == b"old"


def test_without_matplotlib_it_says_how_to_install_it(tmp_path):
    blocker = tmp_path / "block"
    (blocker / "matplotlib").mkdir(parents=True)
    (blocker / "matplotlib" / "__init__.py").write_text("raise ImportError('blocked for the test')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(blocker), str(ROOT)]))
    out = tmp_path / "x.png"
    result = subprocess.run([sys.executable, "-m", "vhdsl", "plot", str(WALK), "-o", str(out)], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 2
    assert "error[VH940]" in result.stderr and 'pip install "vhdsl[plot]"' in result.stderr
    assert "Traceback" not in result.stderr and not out.exists()


@pytest.mark.parametrize(
    "name,args",
    [("walk-knee.svg", [str(WALK), "--dof", "r_knee.rx"]), ("seed_right_leg-positions.svg", [str(LEG), "--positions"])],
    ids=["walk-knee", "seed-positions"],
)
def test_svg_goldens(name, args, tmp_path, update_golden, capsys):
    out = tmp_path / name
    assert main(["plot", *args, "-o", str(out)]) == 0
    golden = ROOT / "tests" / "pictures" / "golden" / name
    if update_golden:
        golden.write_bytes(out.read_bytes())
    assert out.read_bytes() == golden.read_bytes(), f"{name} changed: look at it, then run pytest --update-golden"
