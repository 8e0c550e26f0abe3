"""Linting with cached leaf modules gives what a fresh check gives."""

from __future__ import annotations

from tests.conftest import ROOT, example_files
from vhdsl.rules.module_cache import analyze
from vhdsl.semantic import analyze_file


def test_cached_analysis_matches_a_fresh_one(tmp_path):
    broken = tmp_path / "uses_broken.vh"
    (tmp_path / "leaf.vh").write_text("skeleton Leaf { joint p root { dof tx } }\nmotion m of Nope { }\n")
    broken.write_text('use "./leaf.vh"\nuse humanoid\nmotion w of Humanoid { duration 1 s  key 0 s { l_knee.rx = 200 deg } }\n')
    files = [str(p) for p in example_files()] + [str(broken)] + [str(p) for p in sorted((ROOT / "tests" / "rules" / "fixtures").rglob("*.vh"))]
    for _ in range(2):  # the second pass takes the used modules from the cache
        for path in files:
            cached, fresh = analyze(path), analyze_file(path)
            assert cached[1] == fresh[1], path
            assert sorted(cached[2]) == sorted(fresh[2]), path
            assert (cached[0] is None) == (fresh[0] is None), path
            if fresh[0] is not None:
                assert list(cached[0].skeletons) == list(fresh[0].skeletons)
                assert list(cached[0].motions) == list(fresh[0].motions)
                assert cached[0].local_motions == fresh[0].local_motions


def test_a_changed_module_is_read_again(tmp_path):
    leaf, main = tmp_path / "leaf.vh", tmp_path / "main.vh"
    leaf.write_text("skeleton Leaf { joint p root { dof tx [0 m, 1 m] } }\n")
    main.write_text('use "./leaf.vh"\nmotion m of Leaf { duration 1 s  key 0 s { p.tx = 0.5 m } }\n')
    assert analyze(str(main))[1] == []
    leaf.write_text("skeleton Leaf { joint p root { dof tx [0 m, 0.1 m] } }\n   \n")
    assert [d.code for d in analyze(str(main))[1]] == ["VH404"]


def test_a_cached_modules_skeleton_is_lowered_once_and_lints_the_same(tmp_path):
    """share_lowered: files that use the same cached module get one SkeletonIR (the
    kinematics plan with it), a file's own skeleton is its own, and every finding is
    the one a lint with nothing shared gives."""
    from vhdsl.ir.model import solved_model
    from vhdsl.rules import module_cache
    from vhdsl.rules.config import Config
    from vhdsl.rules.runner import lint_file

    walk = (ROOT / "examples" / "walk.vh").read_text(encoding="utf-8")
    a, b, own = tmp_path / "a.vh", tmp_path / "b.vh", tmp_path / "own.vh"
    a.write_text(walk)
    b.write_text(walk.replace("= -20 deg", "= -24 deg").replace("motion walk", "motion walk_b"))
    own.write_text("skeleton Own { joint p root { dof rx [0 deg, 10 deg] } }\nmotion m of Own { duration 1 s  interpolate bspline  key 0 s { p.rx = 0 deg }  key 0.3 s { p.rx = 10 deg }  key 0.6 s { p.rx = 0 deg }  key 1 s { p.rx = 0 deg } }\n")
    programs = []
    for path in (a, b, own, own):
        program = analyze(str(path))[0]
        module_cache.share_lowered(program)
        programs.append(program)
    first, second = (solved_model(p).skeleton("Humanoid") for p in programs[:2])
    assert first is second and first._plan is second._plan
    assert solved_model(programs[2]).skeleton("Own") is not solved_model(programs[3]).skeleton("Own")
    # Same findings (VH422 on own.vh's overshoot included) as with no skeleton shared.
    for path in (a, b, own):
        shared = lint_file(str(path), Config())[0]
        saved = dict(module_cache._SHARED)
        module_cache._SHARED.clear()
        try:
            alone = lint_file(str(path), Config())[0]
        finally:
            module_cache._SHARED.update(saved)
        assert shared == alone, path
    assert any(d.code == "VH422" for d in lint_file(str(own), Config())[0])
