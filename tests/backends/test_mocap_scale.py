"""The dense path at mocap scale stays bounded in memory: ten minutes of a 37-channel
capture at 120 fps (72,000 frames) compiles to X3D and to BVH in well under 3 GB of
peak RSS (the target is 1.5 GB; benchmarks/mocap.py measures it, and the time)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

from mocap_data import write_vh  # noqa: E402

LIMIT_MB = 3 * 1024


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    return write_vh(tmp_path_factory.mktemp("mocap") / "capture.vh", 72_000)


def _peak_rss_mb(argv) -> tuple[int, float, str]:
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    stderr = process.stderr.read().decode("utf-8", errors="replace")
    _, status, usage = os.wait4(process.pid, 0)
    return os.waitstatus_to_exitcode(status), usage.ru_maxrss / 1024.0, stderr


@pytest.mark.parametrize("ext", ["x3d", "bvh"])
def test_a_72000_frame_compile_stays_under_3_gb(capture, ext, tmp_path):
    out = tmp_path / f"capture.{ext}"
    status, peak, stderr = _peak_rss_mb([sys.executable, "-m", "vhdsl", "compile", str(capture), "-o", str(out)])
    assert status == 0, stderr
    assert peak < LIMIT_MB, f"peak RSS {peak:.0f} MB"
    text = out.read_text(encoding="utf-8")
    if ext == "bvh":
        assert "Frames: 72000\n" in text
    else:
        assert text.count("<OrientationInterpolator") >= 17
