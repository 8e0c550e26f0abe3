"""vhdsl.backends.numbers: bulk fixed-point text equals Python's own rounding."""

from __future__ import annotations

import numpy as np
import pytest

from vhdsl.backends.numbers import fixed, general, length_decimals


def reference(x: float, decimals: int) -> str:
    text = f"{x:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


@pytest.mark.parametrize("decimals", [0, 1, 3, 6, 8, 9, 12])
def test_matches_python_formatting(decimals):
    rng = np.random.default_rng(decimals)
    values = rng.normal(size=5000) * 10.0 ** rng.integers(-9, 4, size=5000)
    values = np.concatenate([values, [0.0, -0.0, 0.5, -0.5, 1.5, 2.5, 1e-13, -5e-7, 999.9999999999]])
    rounded = np.rint(values * 10.0**decimals) / 10.0**decimals
    assert fixed(values, decimals).split(" ") == [reference(x, decimals) for x in rounded]


def test_no_negative_zero_no_exponent_no_trailing_zeros():
    assert fixed([-0.0, -1e-9, 1e-7, 1.5670000000000002, 100.0, 0.02336], 6) == "0 0 0 1.567 100 0.02336"


def test_groups_and_lines():
    text = fixed(np.arange(12.0).reshape(4, 3), 6, group=3, group_sep=", ", line_groups=2, line_sep=",\n  ")
    assert text == "0 1 2, 3 4 5,\n  6 7 8, 9 10 11"


def test_large_values_take_the_slow_path_with_the_same_rules():
    assert fixed([1e17, -2.5e16, 3.0], 2) == "100000000000000000 -25000000000000000 3"


def test_refuses_non_finite():
    with pytest.raises(ValueError, match="finite"):
        fixed([1.0, float("nan")], 6)


def test_general_and_length_decimals():
    assert general([0.0, -0.0, 1.234567e-5, 70.0]) == "0 0 1.23457e-05 70"
    assert length_decimals(1.75) == 6
    assert length_decimals(1.0) == 6
    assert length_decimals(0.01) == 8


@pytest.mark.parametrize("places", [0, 1, 2, 4, 5, 6, 7, 8])
def test_values_with_few_places_written_with_many_are_the_same_text(places, monkeypatch):
    """A chunk whose values all have at most `places` decimals is written with fewer
    digit columns (numbers._fewer_decimals): the text must be what Python writes at
    the decimals asked. Mixed chunks (the first values short, later ones long, and the
    reverse) must fall back to the full decimals."""
    from vhdsl.backends import numbers

    rng = np.random.default_rng(places)
    short = np.round(rng.normal(size=3 * numbers.CHUNK) * 10.0 ** rng.integers(-3, 4, size=3 * numbers.CHUNK), places)
    short[::97] = 0.0
    short[1::89] *= -1.0
    # radians and back, as a table read in degrees is written again: not exact doubles
    short = np.degrees(np.radians(short))
    long = rng.normal(size=3 * numbers.CHUNK)
    mixed = np.concatenate([short[:100], long[:50], long[50:100], short[100:200]])
    tail = np.concatenate([short[: numbers.CHUNK - 10], long[:30]])  # the sample passes, the chunk does not
    chosen = []
    real = numbers._fewer_decimals

    def spy(v, decimals, scaled):
        chosen.append(real(v, decimals, scaled)[0])
        return real(v, decimals, scaled)

    monkeypatch.setattr(numbers, "_fewer_decimals", spy)
    for values in (short, mixed, tail):
        for decimals in (10, 12):
            chosen.clear()
            rounded = np.rint(values * 10.0**decimals) / 10.0**decimals
            assert fixed(values, decimals).split(" ") == [reference(x, decimals) for x in rounded]
            # the short table is written with fewer columns (the least even count >= places;
            # at 12 decimals the values in the thousands are not exact to the 12th place,
            # so those chunks keep their 12), the mixed ones are not
            if values is not short:
                assert chosen == [decimals] * len(chosen), chosen
            elif decimals == 10:
                assert chosen == [places + places % 2] * 3, chosen
