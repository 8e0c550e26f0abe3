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


def test_outside_a_command_a_stage_puts_its_survivors_in_the_oldest_generation():
    gc.unfreeze()
    with paused_gc():
        survivors = [[i] for i in range(5_000)]
        marker = survivors[-1]
    assert gc.get_freeze_count() == 0  # nothing stays frozen
    assert gc.isenabled()
    assert any(o is marker for o in gc.get_objects(generation=2))  # not walked young


def test_objects_frozen_by_someone_else_stay_frozen():
    keep = [[i] for i in range(1_000)]
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with one_command():
            with paused_gc():
                more = [[i] for i in range(1_000)]
        assert keep and more and gc.get_freeze_count() == frozen
    finally:
        gc.unfreeze()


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
