"""vhdsl.bulk: a command's stages freeze what they leave alive (no collection walks it)
and the command gives it back to the collector when it ends; outside a command
(a server, the API) nothing is ever frozen."""

from __future__ import annotations

import gc

from vhdsl.bulk import one_command, paused_gc


def test_inside_a_command_a_stage_freezes_its_survivors_until_the_command_ends():
    before = gc.get_freeze_count()
    with one_command():
        with paused_gc():
            assert not gc.isenabled()
            survivors = [[i] for i in range(5_000)]
        assert gc.isenabled()
        assert gc.get_freeze_count() >= before + len(survivors)
        with paused_gc():  # a second stage freezes its own too
            more = [[i] for i in range(5_000)]
        assert gc.get_freeze_count() >= before + len(survivors) + len(more)
    assert gc.get_freeze_count() == 0  # all given back
    assert gc.isenabled()


def test_outside_a_command_a_stage_freezes_nothing():
    gc.unfreeze()
    with paused_gc():
        survivors = [[i] for i in range(5_000)]
    assert survivors and gc.get_freeze_count() == 0
    assert gc.isenabled()


def test_a_collector_switched_off_by_the_caller_stays_off():
    gc.disable()
    try:
        with one_command(), paused_gc():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_vhc_check_gives_everything_back(tmp_path):
    from vhdsl.cli import main

    path = tmp_path / "s.vh"
    path.write_text("skeleton S {\n  joint root root { at (0, 1, 0) m; dof rx }\n}\n")
    assert main(["check", "-q", str(path)]) == 0
    assert gc.get_freeze_count() == 0
    assert gc.isenabled()
