"""`--unit` and `--lenient` on every command that reads a .bvh, `import-unit` / `import-lenient` in the lint configuration, and the unit
of a written .bvh (`vhc compile --unit`): BVH has no unit, so every way in and out
takes the same four."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tests.importers.test_bvh_malformed import GOOD
from vhdsl.cli import IMPORT_UNITS, main
from vhdsl.importers import LENGTH_UNITS

DATA = Path(__file__).parent / "data"
CMU = DATA / "131_01.bvh"
SHORT = GOOD.replace("Frames: 3", "Frames: 2")  # the header says 2, three rows follow


def run(capsys, *argv):
    """(exit status, stdout, stderr) of `vhc ARGV` in this process."""
    status = main([str(a) for a in argv])
    out = capsys.readouterr()
    return status, out.out, out.err


def fk_positions(capsys, path, *extra):
    status, out, err = run(capsys, "fk", path, "--times", "0,0.5", *extra)
    assert status == 0, err
    frames = json.loads(out)["frames"]
    return np.array([[p for p in frame["positions"].values()] for frame in frames])


def test_the_command_line_offers_the_importers_units():
    assert IMPORT_UNITS == LENGTH_UNITS


def test_fk_reads_the_file_in_the_unit_given(capsys):
    cm = fk_positions(capsys, CMU)
    metres = fk_positions(capsys, CMU, "--unit", "m")
    inches = fk_positions(capsys, CMU, "--unit", "in")
    np.testing.assert_allclose(metres, cm * 100.0, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(inches, cm * 2.54, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("command", [("check",), ("info",), ("lint",), ("fk", "--times", "0"), ("compile", "-o", "-", "--target", "x3d")])
def test_every_command_warns_of_an_implausible_stature_in_the_unit_given(command, capsys):
    name, *rest = command
    status, out, err = run(capsys, name, CMU, *rest, "--unit", "m", *(["--format", "concise"] if name in ("check", "lint") else []))
    assert "warning[VH610]" in out + err and "read in m" in out + err, err
    status, out, err = run(capsys, name, CMU, *rest, "--unit", "in", *(["--format", "concise"] if name in ("check", "lint") else []))
    assert "VH610" not in out + err  # CMU's numbers are inches (a 0.6 m ... 2 m figure either way)


@pytest.mark.parametrize("command", [("check",), ("info",), ("lint",), ("fk", "--times", "0"), ("compile", "-o", "-", "--target", "bvh")])
def test_every_command_takes_lenient(command, tmp_path, capsys):
    path = tmp_path / "short.bvh"
    path.write_text(SHORT)
    name, *rest = command
    status, out, err = run(capsys, name, path, *rest)
    assert status == 1 and "VH606" in out + err
    status, out, err = run(capsys, name, path, *rest, "--lenient")
    assert status == 0, err
    assert "VH606" in out + err and "reading all 3" in out + err  # still said, as a warning


def test_lint_takes_the_unit_from_the_configuration_and_the_command_line_wins(tmp_path, capsys):
    folder = tmp_path / "captures"
    folder.mkdir()
    (folder / "a.bvh").write_text(CMU.read_text())
    (tmp_path / "vhc.toml").write_text('import-unit = "m"\nselect = ["VH610"]\n')
    status, out, err = run(capsys, "lint", folder, "--format", "concise", "--no-progress")
    assert "read in m" in out
    status, out, err = run(capsys, "lint", folder, "--format", "concise", "--no-progress", "--unit", "in")
    assert "VH610" not in out
    (tmp_path / "vhc.toml").write_text('import-unit = "furlong"\n')
    status, out, err = run(capsys, "lint", folder, "--no-progress")
    assert status == 2 and "import-unit" in err and "furlong" in err


def _numbers(text: str) -> tuple[list[list[float]], np.ndarray]:
    """(OFFSET rows, frame table) of a BVH text."""
    offsets = [[float(v) for v in line.split()[1:]] for line in text.splitlines() if line.strip().startswith("OFFSET")]
    rows = text.split("Frame Time:", 1)[1].splitlines()[1:]
    return offsets, np.array([[float(v) for v in r.split()] for r in rows if r.strip()])


def test_a_bvh_read_and_written_in_one_unit_keeps_its_numbers(tmp_path, capsys):
    for unit in ("m", "in"):
        out = tmp_path / f"back_{unit}.bvh"
        status, _, err = run(capsys, "compile", CMU, "--unit", unit, "-o", out)
        assert status == 0, err
        offsets, table = _numbers(out.read_text())
        want_offsets, want_table = _numbers(CMU.read_text())
        np.testing.assert_allclose(np.array(offsets), np.array(want_offsets), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(table, want_table, rtol=1e-9, atol=1e-12)


def test_the_unit_of_a_written_bvh(tmp_path, capsys):
    walk = Path(__file__).parents[2] / "examples" / "walk.vh"
    tables = {}
    for unit in ("cm", "mm", "m"):
        out = tmp_path / f"walk_{unit}.bvh"
        assert run(capsys, "compile", walk, "--unit", unit, "-o", out)[0] == 0
        tables[unit] = _numbers(out.read_text())
    scale = {"cm": 1.0, "mm": 10.0, "m": 0.01}
    for unit, (offsets, table) in tables.items():
        flat = np.array([v for row in offsets for v in row])
        np.testing.assert_allclose(flat, np.array([v for row in tables["cm"][0] for v in row]) * scale[unit], rtol=1e-9, atol=1e-9)
        # the root's three position channels scale; the angles do not
        np.testing.assert_allclose(table[:, :3], tables["cm"][1][:, :3] * scale[unit], rtol=1e-9, atol=1e-9)
        np.testing.assert_array_equal(table[:, 3:], tables["cm"][1][:, 3:])
    # and each reads back, in its own unit, as the same figure
    fk = {u: fk_positions(capsys, tmp_path / f"walk_{u}.bvh", "--unit", u) for u in tables}
    np.testing.assert_allclose(fk["mm"], fk["cm"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(fk["m"], fk["cm"], rtol=0, atol=1e-9)


# ---- the public API takes the same options: vhdsl.load / vhdsl.check(unit=, lenient=)


def _same_model(a, b) -> None:
    sa, sb = a.skeleton(), b.skeleton()
    assert sa.joint_names == sb.joint_names and sa.dof_names == sb.dof_names
    np.testing.assert_array_equal(sa.offsets, sb.offsets)
    ma, mb = a.motion(a.motion_names[0]), b.motion(b.motion_names[0])
    times = np.linspace(0, ma.duration, 7)
    np.testing.assert_array_equal(ma.sample(times=times).values, mb.sample(times=times).values)


@pytest.mark.parametrize("unit", ["m", "in"])
def test_load_with_a_unit_is_the_model_of_the_vh_imported_in_it(unit, tmp_path):
    import vhdsl
    from vhdsl.importers import ImportOptions, import_text

    text, _, _ = import_text(CMU, ImportOptions(unit=unit))
    vh = tmp_path / "imported.vh"
    vh.write_text(text, encoding="utf-8")
    direct = vhdsl.load(CMU, unit=unit)
    _same_model(direct, vhdsl.load(vh))
    # and the unit really applies: the figure is (1 unit / 1 cm) times the default one
    default = vhdsl.load(CMU)
    ratio = {"m": 100.0, "in": 2.54}[unit]
    np.testing.assert_allclose(direct.skeleton().offsets, ratio * default.skeleton().offsets, rtol=1e-12)
    assert vhdsl.check(CMU, unit=unit).skeletons.keys() == vhdsl.check(vh).skeletons.keys()


def test_load_lenient_reads_a_short_frame_count_with_a_warning(tmp_path):
    import vhdsl

    path = tmp_path / "short.bvh"
    path.write_text(SHORT, encoding="utf-8")
    with pytest.raises(vhdsl.CompileError) as refused:
        vhdsl.load(path)
    assert "VH606" in {d.code for d in refused.value.diagnostics}
    model = vhdsl.load(path, lenient=True)
    warning = [d for d in model.diagnostics if d.code == "VH606"]
    assert warning and "2" in warning[0].message and "3" in warning[0].message
    assert model.motion(model.motion_names[0]).tracks[0].times.shape == (3,)
    assert vhdsl.check(path, lenient=True) is not None


@pytest.mark.parametrize("options", [{"unit": "meters"}, {"unit": "CM"}, {"unit": 1.0}, {"lenient": "yes"}, {"lenient": 1}])
def test_an_option_out_of_its_choices_is_a_compile_error_naming_it(options):
    import vhdsl

    for call in (vhdsl.load, vhdsl.check):
        with pytest.raises(vhdsl.CompileError) as refused:
            call(CMU, **options)
        (problem,) = refused.value.diagnostics
        name, value = next(iter(options.items()))
        assert problem.code == "VH614" and name in problem.message and repr(value) in problem.message
        assert problem.help and ("\"cm\"" in problem.help if name == "unit" else "lenient" in problem.help)


def test_import_dash_o_dash_is_standard_output(tmp_path):
    """`vhc import FILE -o -` prints the module, as `-o -` does for every command: no file
    named `-` is written (one was, and was once committed by mistake)."""
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "vhdsl", "import", str(CMU), "-o", "-"], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("// Imported") and "\nskeleton " in run.stdout
    assert list(tmp_path.iterdir()) == []
