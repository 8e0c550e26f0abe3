"""Did-you-mean against big pools: the deletion index finds one-edit typos among
100,000 names, ranks the same way as the small-pool comparison, and costs a bounded
number of look-ups per name (counted, not timed)."""

from __future__ import annotations

import random

import pytest

from vhdsl.diagnostics import suggest
from vhdsl.diagnostics.suggest import Suggester, did_you_mean


def _typos(name: str, rng: random.Random) -> list[str]:
    i = rng.randrange(1, len(name) - 1)
    letters = "abcdefghijklmnopqrstuvwxyz0123456789_"
    return [
        name[:i] + name[i + 1 :],  # a missing character
        name[:i] + rng.choice(letters) + name[i:],  # an extra one
        name[:i] + name[i + 1] + name[i] + name[i + 2 :],  # two neighbours swapped
    ]


def test_one_edit_typos_are_found_in_a_big_pool():
    rng = random.Random(14)
    pool = [f"{rng.choice(['limb', 'seg', 'j'])}_{rng.randrange(10**7):07d}_{rng.choice('xyz')}" for _ in range(50_000)]
    big = Suggester(pool)
    assert len(big.pool) > suggest.MAX_COMPARED
    for name in rng.sample(big.pool, 200):
        for typo in _typos(name, rng):
            if typo in big.pool:
                continue
            help = big.suggest(typo)
            assert f"`{name}`" in help, (typo, name, help)


def test_a_big_pool_ranks_like_a_small_one():
    rng = random.Random(7)
    words = sorted({"".join(rng.choice("abcdefgh") for _ in range(rng.randrange(4, 9))) for _ in range(400)})
    small = words[:250]
    for name in rng.sample(small, 60):
        for typo in _typos(name, rng):
            whole = did_you_mean(typo, small)  # the whole pool compared
            padded = Suggester(small + [f"zz{i}qq{i}" for i in range(1000)]).suggest(typo)  # via the index
            if f"`{name}`" in whole:
                assert f"`{name}`" in padded, (typo, whole, padded)


class Counting:
    """Wraps a suggester's key look-up (``_filed``) and counts the calls."""

    def __init__(self, suggester: Suggester):
        self.gets, self.inner = 0, suggester._filed
        suggester._filed = self

    def __call__(self, key):
        self.gets += 1
        return self.inner(key)


def test_no_close_name_costs_a_bounded_number_of_look_ups():
    pool = [f"limb_{i:06d}" for i in range(20_000)]
    big = Suggester(pool)
    counting = Counting(big)
    assert big.suggest("missing_parent_name") == ""
    n = len("missing_parent_name")
    assert counting.gets <= 1 + n + n * n  # whatever the size of the pool
    counting.gets = 0
    assert big.suggest("lmib_000123") == "did you mean `limb_000123`?"
    assert counting.gets <= 1 + len("lmib_000123")  # found one edit away: no second pass


def test_many_misspelt_joints_in_a_big_skeleton_each_get_their_suggestion(tmp_path):
    from vhdsl.semantic.loader import analyze_text

    joints = "".join(f"  joint limb_{i:05d} of root {{ at (0, 0.001, 0) m; dof rx }}\n" for i in range(2000))
    keys = ";\n".join(f"    lmib_{i:05d}.rx = 0 deg" for i in range(0, 2000, 10))
    text = "skeleton S {\n  joint root root { at (0, 1, 0) m; dof rx }\n" + joints + "}\nmotion m of S {\n  duration 1 s\n  key 0 s {\n" + keys + "\n  }\n}\n"
    _, diagnostics, _ = analyze_text(text, str(tmp_path / "m.vh"))
    unknown = [d for d in diagnostics if d.code == "VH101"]
    assert len(unknown) == 200
    for d in unknown:
        wrong = d.message.split("`")[-2]  # "... has no joint `lmib_00010`"
        assert wrong.startswith("lmib_")
        assert d.help == f"did you mean `limb_{wrong[5:]}`?", (d.message, d.help)


def test_a_name_no_candidate_is_near_in_length_makes_no_look_ups():
    # One edit changes a length by at most one, two deletions by two: `missing_12345`
    # (13 characters) cannot be near any of `e0`..`e19999` (2 to 6), so the index is
    # not even consulted; a name of a length in range still finds its neighbour.
    big = Suggester(f"e{i}" for i in range(20_000))
    counting = Counting(big)
    for name in ("missing_12345", "e1234567890", "parent_of_e1"):
        assert big.suggest(name) == ""
    assert counting.gets == 0
    assert "`e1234`" in big.suggest("e1234x")
    assert "`e12345`" in big.suggest("e1x2345")  # one extra character
    assert counting.gets > 0


def _deletions(word: str, k: int) -> set[str]:
    """Every string ``word`` becomes with exactly ``k`` characters deleted (brute force)."""
    words = {word}
    for _ in range(k):
        words = {w[:i] + w[i + 1 :] for w in words for i in range(len(w))}
    return words


def test_the_index_finds_what_the_deletion_neighbourhoods_define():
    # The expectation is computed pairwise from the definition in the module
    # docstring, not through the index: a candidate is near when a name with at most
    # one deletion equals the candidate with at most one; failing any, two deletions.
    rng = random.Random(3)
    letters = "abcd_"
    pool = sorted({"".join(rng.choice(letters) for _ in range(rng.randint(1, 7))) for _ in range(900)})
    big = Suggester(pool)
    assert len(big.pool) > suggest.MAX_COMPARED
    near = {c: {c} | _deletions(c, 1) for c in pool}
    for _ in range(400):
        name = "".join(rng.choice(letters) for _ in range(rng.randint(1, 12)))
        one = {name} | _deletions(name, 1)
        expected = [c for c in pool if one & near[c]]
        if not expected and len(name) <= suggest.LONG_NAME:
            two = _deletions(name, 2)
            expected = [c for c in pool if two & near[c]]
        assert big.nearby(name) == expected, name



def _filed_by_definition(one_shorter: dict[str, set[str]], key: str) -> set[str]:
    """The candidates one character longer than ``key`` that become it with one deleted
    (``one_shorter``: each candidate's names with one character deleted)."""
    return {c for c, shorter in one_shorter.items() if len(c) == len(key) + 1 and key in shorter}


@pytest.mark.parametrize("shape", ["random", "shared ends", "numbered"])
def test_bisection_and_the_index_file_the_same_candidates(shape):
    # _Length answers by bisection until its look-ups have cost about half an index,
    # then by the index: both must give the definition's set, on pools whose names
    # share little, share long beginnings and ends (big ranges), or are numbered.
    rng = random.Random(sum(map(ord, shape)))  # str hashes differ from run to run
    if shape == "random":
        pool = sorted({"".join(rng.choice("abc_") for _ in range(6)) for _ in range(600)})
    elif shape == "shared ends":
        pool = sorted({f"aa_{rng.randrange(1000):03d}_bb" for _ in range(600)} | {f"aa_{rng.randrange(100):02d}x_bb" for _ in range(60)})
    else:
        pool = [f"limb_{i:04d}" for i in range(0, 10_000, 7)]
    groups: dict[int, list[str]] = {}
    for c in pool:
        groups.setdefault(len(c), []).append(c)
    keys = set()
    for c in rng.sample(pool, 60):
        for k in _deletions(c, 1) | _deletions(c, 2):
            keys.add(k)
            keys.add(k[: len(k) // 2] + rng.choice("abx0_") + k[len(k) // 2 + 1 :])
    one_shorter = {c: _deletions(c, 1) for c in pool}
    indexed_by_length: dict[int, suggest._Length] = {}
    for key in sorted(keys):
        expected = _filed_by_definition(one_shorter, key)
        group = groups.get(len(key) + 1)
        if group is None:
            assert not expected
            continue
        bisecting = suggest._Length(group)
        indexed = indexed_by_length.get(len(group[0]))
        if indexed is None:  # one index a length: looking a key up leaves it as it was
            indexed = indexed_by_length[len(group[0])] = suggest._Length(group)
            indexed.index()
        assert set(bisecting.filed(key)) == expected == set(indexed.filed(key)), key
        assert bisecting.deletions is None  # a first look-up never builds the index


def test_a_few_suggestions_build_no_index_and_many_build_it_once():
    pool = [f"limb_{i:06d}" for i in range(50_000)]
    big = Suggester(pool)
    assert [big.suggest(f"lmib_{i:06d}") for i in range(200)] == [f"did you mean `limb_{i:06d}`?" for i in range(200)]
    length = big._by_length[len("limb_000000")]
    assert length.deletions is None  # what a file prints: bisection only
    answers = [big.suggest(f"lmib_{i:06d}") for i in range(200, 6000)]
    assert length.deletions is not None  # what JSON gives all of: the index, once
    assert answers == [f"did you mean `limb_{i:06d}`?" for i in range(200, 6000)]
    assert [Suggester(pool).suggest(f"lmib_{i:06d}") for i in range(5990, 6000)] == answers[-10:]  # bisected again
