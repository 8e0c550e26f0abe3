"""A MotionDecl that holds its keys as runs builds ``items`` on first read; the
language server reads one AST from several threads (the analysis, the outline, a
hover), so that first read must be safe when two threads make it at once."""

from __future__ import annotations

import threading

import vhdsl.syntax.parser as parser
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.keys import KeyRun

TEXT = (
    "skeleton S { joint a root { at (0, 1, 0) m; dof rx } }\n"
    "motion m of S {\n" + "".join(f"  key {k} s {{ a.rx = {k} deg }}\n" for k in range(50)) + "}\n"
)


def test_two_threads_reading_items_at_once_get_the_same_keys(monkeypatch):
    module, problems = parser.parse_source(SourceFile("t.vh", TEXT))
    assert not problems
    motion = module.items[1]
    assert any(type(item) is KeyRun for item in ast.motion_items(motion))
    # The first reader to build the keys waits inside the build until a second reader
    # has got as far as it can (or 0.5 s): without a guard the second builds them too.
    real = KeyRun.keys
    entered, second = threading.Event(), threading.Event()

    def keys(run):
        if entered.is_set():
            second.set()
        else:
            entered.set()
            second.wait(0.5)
        return real(run)

    monkeypatch.setattr(KeyRun, "keys", keys)
    results, errors = [], []

    def read():
        try:
            results.append(motion.items)
        except Exception as error:  # noqa: BLE001 - what the test looks for
            errors.append(error)

    first = threading.Thread(target=read)
    first.start()
    assert entered.wait(5)
    other = threading.Thread(target=read)
    other.start()
    # The second reader, meanwhile, may also ask for the stored form.
    stored = ast.motion_items(motion)
    first.join(5)
    other.join(5)
    assert not errors, errors
    assert len(results) == 2 and results[0] is results[1]
    assert [k.time.value for k in results[0]] == [float(k) for k in range(50)]
    assert len(stored) in (1, 50)  # the runs, or the keys once built
    assert ast.motion_items(motion) is results[0]
