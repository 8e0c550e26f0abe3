"""`vhc render`: the projection is the FK's, triangles are sorted far to near, a DOF
outside its limits turns its bones red, SVG is byte-identical to the goldens, and
filmstrips and GIFs hold the frames asked for."""

from __future__ import annotations

import numpy as np
import pytest

import vhdsl
from tests.conftest import ROOT, example_files
from tests.pictures.pngs import png_stats
from vhdsl.cli import main
from vhdsl.pictures import figure, render

WALK = ROOT / "examples" / "walk.vh"
GOLDEN = ROOT / "tests" / "pictures" / "golden"
# The knee's keys are inside [0, 135] deg, but the B-spline through 0, 135, 135, 0
# overshoots 135 deg between the two 135 deg keys (t in (1, 2) s).
KNEE_OVERSHOOT = """
use humanoid
motion kick of Humanoid {
  duration 3 s; interpolate bspline
  key 0 s { r_knee.rx = 0 deg }
  key 1 s { r_knee.rx = 135 deg }
  key 2 s { r_knee.rx = 135 deg }
  key 3 s { r_knee.rx = 0 deg }
}
"""


@pytest.fixture(scope="module")
def walk():
    model = vhdsl.load(WALK)
    return model.motion("walk")


@pytest.mark.parametrize("view", sorted(figure.VIEWS))
def test_views_are_orthonormal_and_project_the_fk(walk, view):
    basis = figure.VIEWS[view]
    np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(basis) > 0  # right-handed: right x up = toward
    q = walk.sample(times=[0.3]).values
    frames = figure.frames(walk.skeleton, q, view)
    world = walk.skeleton.forward(q).positions[0]
    screen = figure.project(world, view)
    # every joint that carries a bone is a bone apex: the template's point 8 (the origin)
    apex = {tuple(np.round(p, 9)) for tri in frames.polygons[0] for p in tri}
    with_bone = set(figure.bones_of(walk.skeleton).joint.tolist())
    for j in with_bone:
        assert tuple(np.round(screen[j, :2], 9)) in apex


def test_front_view_is_world_x_y_and_top_view_is_x_minus_z():
    points = np.array([[0.1, 0.2, 0.3]])
    np.testing.assert_allclose(figure.project(points, "front"), [[0.1, 0.2, 0.3]])
    np.testing.assert_allclose(figure.project(points, "top")[:, :2], [[0.1, -0.3]])
    np.testing.assert_allclose(figure.project(points, "side")[:, :2], [[-0.3, 0.2]], atol=1e-12)


def test_triangles_are_drawn_far_to_near(walk):
    """Seen from the figure's left (side view), every left-limb triangle is drawn after
    (over) every triangle of the same right limb behind it."""
    frames = figure.frames(walk.skeleton, walk.sample(times=[0.0, 0.55]).values, "side")
    assert (np.diff(frames.depth, axis=1) >= 0).all()
    names = frames.bone_names
    for n in range(2):
        order = {}
        for position, b in enumerate(frames.bone[n]):
            order.setdefault(names[b], []).append(position)
        for part in ("upperarm", "thigh", "forearm"):
            assert min(order[f"l_{part}"]) > max(order[f"r_{part}"]), part
    # and from the front the torso is behind nothing of the arms' front faces: the
    # depth of the chest's triangles lies between the back and the front of the figure
    front = figure.frames(walk.skeleton, walk.sample(times=[0.0]).values, "front")
    assert front.depth[0, 0] < front.depth[0, -1]


def test_a_dof_outside_its_limits_draws_its_bones_red(tmp_path):
    path = tmp_path / "kick.vh"
    path.write_text(KNEE_OVERSHOOT)
    motion = vhdsl.load(path).motion("kick")
    q = motion.sample(times=[0.0, 1.5]).values
    knee = motion.skeleton.dof_index("r_knee.rx")
    assert q[1, knee] > np.radians(135) and q[0, knee] == 0
    frames = figure.frames(motion.skeleton, q, "side")
    bad = {frames.bone_names[b] for b in np.flatnonzero(frames.bad[1])}
    assert bad == {"r_calf"} and not frames.bad[0].any()
    colours = render.colours(frames, 1)
    red = colours[:, 0] > colours[:, 1] * 2.5
    assert set(np.array(frames.bone_names)[frames.bone[1][red]]) == {"r_calf"}
    for t, expect_red in ((0.0, False), (1.5, True)):
        out = tmp_path / f"kick-{t}.png"
        assert main(["render", str(path), "--time", str(t), "--view", "side", "-o", str(out)]) == 0
        pixels = png_stats(out)["pixels"].astype(int)
        reddish = (pixels[..., 0] > 150) & (pixels[..., 0] > 2.5 * pixels[..., 1])
        assert (reddish.sum() > 50) == expect_red


GOLDENS = [
    ("walk-three-quarter.svg", [str(WALK), "--time", "0.3"]),
    ("walk-filmstrip-side.svg", [str(WALK), "--frames", "3", "--view", "side"]),
    ("seed_right_leg-top.svg", [str(ROOT / "examples" / "seed_right_leg.vh"), "--time", "1.6", "--view", "top"]),
    ("humanoid-rest-front.svg", [str(ROOT / "stdlib" / "humanoid.vh"), "--view", "front"]),
]


@pytest.mark.parametrize("name,args", GOLDENS, ids=[g[0] for g in GOLDENS])
def test_svg_goldens(name, args, tmp_path, update_golden, capsys):
    out = tmp_path / name
    assert main(["render", *args, "-o", str(out)]) == 0
    golden = GOLDEN / name
    if update_golden:
        golden.write_bytes(out.read_bytes())
    assert out.read_bytes() == golden.read_bytes(), f"{name} changed: look at it, then run pytest --update-golden"


@pytest.mark.parametrize("path", example_files(), ids=lambda p: p.name)
def test_every_example_renders_a_filmstrip(path, tmp_path, capsys):
    out = tmp_path / "strip.png"
    args = ["render", str(path), "-o", str(out)] + (["--frames", "3"] if "motion " in path.read_text() else [])
    assert main(args) == 0
    stats = png_stats(out)
    assert stats["distinct"] > 20 and 0.03 < stats["ink"] < 0.7, {k: v for k, v in stats.items() if k != "pixels"}


def test_filmstrip_frames_change_with_time(walk, tmp_path, capsys):
    out = tmp_path / "strip.png"
    assert main(["render", str(WALK), "--frames", "2", "--view", "front", "-o", str(out)]) == 0
    pixels = png_stats(out)["pixels"]
    half = pixels.shape[1] // 2
    left, right = pixels[:, :half], pixels[:, half : 2 * half]
    assert (left != right).any(axis=-1).mean() > 0.005  # the two poses differ


def test_gif_has_a_frame_per_step_at_the_fps(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "walk.gif"
    assert main(["render", str(WALK), "--fps", "10", "-o", str(out)]) == 0
    image = Image.open(out)
    assert image.n_frames == 11  # 1.1 s loop at 10 fps: 0.0 ... 1.0 s (1.1 s is 0 s again)
    assert image.info["duration"] == 100
    image.seek(0)
    first = np.asarray(image.convert("RGB"))
    image.seek(5)
    middle = np.asarray(image.convert("RGB"))
    assert (first != middle).any(axis=-1).mean() > 0.01


def test_usage_errors(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["render", str(WALK), "-o", str(tmp_path / "x.bmp")]) == 2
    assert main(["render", str(WALK), "--frames", "0", "-o", str(out)]) == 2
    assert main(["render", str(WALK), "--time", "0", "-o", str(tmp_path / "x.gif")]) == 2
    assert main(["render", str(WALK), "--fps", "1000", "-o", str(tmp_path / "x.gif")]) == 2
    assert main(["render", str(WALK), "--motion", "wlak", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "no motion `wlak`" in err
    assert not out.exists()


def test_mp4_without_ffmpeg_is_vh942(tmp_path, capsys, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    out = tmp_path / "x.mp4"
    assert main(["render", str(WALK), "-o", str(out)]) == 2
    assert "error[VH942]" in capsys.readouterr().err and not out.exists()


def test_readme_pictures_are_what_the_commands_draw(tmp_path, capsys):
    """docs/images/{plot,render}.png are the commands' own output (docs/images/make.py)."""
    for name, args in (
        ("plot.png", ["plot", str(WALK), "--dof", "r_hip.rx", "--dof", "r_knee.rx"]),
        ("render.png", ["render", str(WALK), "--frames", "4"]),
    ):
        out = tmp_path / name
        assert main([*args, "-o", str(out)]) == 0
        assert out.read_bytes() == (ROOT / "docs" / "images" / name).read_bytes(), f"run python docs/images/make.py ({name} is stale)"
