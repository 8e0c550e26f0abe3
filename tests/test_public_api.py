"""The Python API as a user and a type checker meet it: typed (PEP 561), a missing
file is a FileNotFoundError, parameters given as text, errors that name what exists."""

from __future__ import annotations

import subprocess
import sys

import pytest

import vhdsl
from tests.conftest import ROOT

WALK = ROOT / "examples" / "walk.vh"


def test_a_missing_file_is_both_a_compile_error_and_file_not_found(tmp_path):
    missing = tmp_path / "nowhere.vh"
    with pytest.raises(FileNotFoundError) as caught:
        vhdsl.load(missing)
    error = caught.value
    assert isinstance(error, vhdsl.CompileError) and isinstance(error, vhdsl.SourceNotFoundError)
    assert error.filename == str(missing) and error.errno == 2
    (d,) = error.diagnostics
    assert d.code == "VH901" and "does not exist" in d.message and d.help
    with pytest.raises(FileNotFoundError):
        vhdsl.check(str(missing))


def test_a_folder_is_a_compile_error_not_file_not_found(tmp_path):
    with pytest.raises(vhdsl.CompileError) as caught:
        vhdsl.load(tmp_path)
    assert not isinstance(caught.value, FileNotFoundError)
    assert "is a folder" in str(caught.value)


@pytest.mark.parametrize("given", ["1.8 m", "180cm", "1800 mm", 1.8])
def test_height_as_text_or_si_number(given):
    model = vhdsl.load(WALK, params={"height": given})
    assert model.skeleton().height == pytest.approx(1.8)


@pytest.mark.parametrize(
    ("given", "code", "words"),
    [
        ("tall", "VH112", "not a number with a unit"),
        ("1.8 furlong", "VH112", "unknown unit `furlong`"),
        ("0.5 H", "VH112", "relative to a parameter"),
        ("80 kg", "VH111", "is a length"),
        ([1.8], "VH112", "list is neither a number"),
        (True, "VH112", "bool is neither a number"),
    ],
)
def test_a_bad_parameter_is_a_compile_error_that_names_it(given, code, words):
    with pytest.raises(vhdsl.CompileError) as caught:
        vhdsl.load(WALK, params={"height": given})
    (d,) = [d for d in caught.value.diagnostics if d.is_error]
    assert d.code == code
    assert "`height`" in d.message and words in d.message


def test_unknown_names_list_what_exists():
    model = vhdsl.load(WALK)
    with pytest.raises(KeyError, match="motions: walk"):
        model.motion("run")
    with pytest.raises(KeyError, match="skeletons: Humanoid"):
        model.skeleton("Robot")


def test_the_lazy_names_are_listed_by_dir():
    names = dir(vhdsl)
    for name in ("CompileError", "SourceNotFoundError", "load", "check", "parse", "__version__"):
        assert name in names
    assert issubclass(vhdsl.CompileError, Exception)


def test_mypy_sees_the_return_types(tmp_path):
    """mypy type-checks a user's script against the package (its annotations and
    py.typed): the revealed types are the API's classes, and misuse is an error."""
    script = tmp_path / "user.py"
    script.write_text(
        "import vhdsl\n"
        "model = vhdsl.load('walk.vh', params={'height': '1.8 m'})\n"
        "reveal_type(model)\n"
        "motion = model.motion('walk')\n"
        "reveal_type(motion.sample(fps=30))\n"
        "reveal_type(motion.skeleton.forward(motion.sample(fps=30).values))\n"
        "reveal_type(vhdsl.check('walk.vh'))\n"
        "reveal_type(vhdsl.parse('use humanoid'))\n"
        "try:\n    vhdsl.load('x.vh')\nexcept vhdsl.CompileError as error:\n    reveal_type(error.diagnostics)\n"
        "bad: int = vhdsl.load('walk.vh')\n"
        "reveal_type(vhdsl.load('capture.bvh', unit='m', lenient=True))\n"
        "vhdsl.load('capture.bvh', unit='meters')\n"
    )
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--follow-imports=silent", "--no-incremental", "--cache-dir", str(tmp_path / "cache"), str(script)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    out = result.stdout
    assert 'Revealed type is "vhdsl.ir.model.Model"' in out, out
    assert 'Revealed type is "vhdsl.ir.motion.MotionSample"' in out, out
    assert 'Revealed type is "vhdsl.ir.kinematics.ForwardResult"' in out, out
    assert 'Revealed type is "vhdsl.semantic.model.Program"' in out, out
    assert 'Revealed type is "vhdsl.syntax.ast.Module"' in out, out
    assert 'Revealed type is "list[vhdsl.diagnostics.model.Diagnostic]"' in out or 'builtins.list[vhdsl.diagnostics.model.Diagnostic]' in out, out
    assert 'Incompatible types in assignment (expression has type "Model", variable has type "int")' in out, out
    # the import options are typed: a unit out of the four is an error before it runs
    assert 'Argument "unit" to "load" has incompatible type "Literal[\'meters\']"' in out, out
    assert out.count('Revealed type is "vhdsl.ir.model.Model"') == 2, out
    assert result.returncode == 1  # the deliberate errors above
