"""What the syntax modules leave for first use: importing them (as a check whose ASTs
come from the parse cache does) compiles none of the key reader's patterns and
generates no node maker; the first parse does both, and parses as before. The joint
reader (its patterns) is imported by the first joint statement: a motion's parse
never imports it; nor does a run of keys without comments compile the run pattern
that allows comments."""

import subprocess
import sys

from tests.conftest import ROOT

CODE = """
import sys
from vhdsl.syntax import keys, nodes
print(keys._key_patterns.cache_info().currsize, keys._tokens.cache_info().currsize, len(nodes.MAKERS))
from vhdsl.syntax.parser import parse_source
from vhdsl.source import SourceFile
plain = "motion p of S {\\n    key 0 % { a.rx = 1 deg; b.ty = -2 cm }\\n    key 1 s { a.rx = 2 deg }\\n}\\n"
module, problems = parse_source(SourceFile("p.vh", plain))
print(keys._run_pattern.cache_info().currsize, len(module.items[0].items), problems)
text = "motion m of S {\\n    duration 1 s\\n    key 0 % { a.rx = 1 deg; b.ty = -2 cm }\\n    key 100 % { a.rx = 2 deg /* c */ ; b.ty = 0 cm }\\n}\\n"
module, problems = parse_source(SourceFile("m.vh", text))
print(keys._tokens.cache_info().currsize > 0, len(nodes.MAKERS) > 0, module is not None, problems)
key, end = keys.read_key("key 0 % { a.rx = 1 deg }", 0, "k.vh")
print(keys._key_patterns.cache_info().currsize, type(key).__name__, end, len(key.assignments))
from vhdsl.syntax import parser
print("vhdsl.syntax.joints" in sys.modules)
module, problems = parse_source(SourceFile("s.vh", "skeleton S {\\n    joint a root { at (0, 1, 0) m dof rx [-1 deg, 2 deg] }\\n}\\n"))
from vhdsl.syntax import joints
print(parser.read_joint is joints.read_joint, problems, type(module.items[0].items[0]).__name__, module.items[0].items[0].name.value)
"""


def test_import_compiles_no_pattern_and_makes_no_maker():
    run = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": ""})
    assert run.returncode == 0, run.stderr
    imported, plain, parsed, read, motion_only, joint = run.stdout.splitlines()
    assert imported == "0 0 0"
    assert plain == "1 2 []"  # keys without comments: the full run pattern is never compiled
    assert parsed == "True True True []"
    assert read == "1 KeyDecl 24 1"
    assert motion_only == "False"
    assert joint == "True [] JointDecl a"


def test_a_maker_of_an_unknown_class_is_a_key_error():
    import pytest

    from vhdsl.syntax import nodes

    with pytest.raises(KeyError):
        nodes.MAKERS[int]
