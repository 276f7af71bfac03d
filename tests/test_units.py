"""The one quantity parser and the one range parser (tcontact.units).

Expected values are the SI definitions of the units (BIPM SI brochure, 9th ed.: k = 1e3,
M = 1e6, m = 1e-3, µ = 1e-6; 1 km/h = 1/3.6 m/s; 1 deg = π/180 rad).
"""

import math

import pytest

from tcontact.errors import InvalidInputError
from tcontact.units import MAX_RANGE_VALUES, parse_angle, parse_force, parse_quantity, parse_ratio, parse_values


@pytest.mark.parametrize(
    "text, kind, si",
    [
        ("100kN", "force", 1e5),
        ("5mN", "force", 5e-3),
        ("2MN", "force", 2e6),
        ("80", "force", 80.0),  # a bare force is N
        ("0.1mm", "length", 1e-4),
        ("3", "length", 3e-3),  # a bare length is mm
        ("0.46m", "length", 0.46),
        ("210GPa", "stress", 2.1e11),
        ("2.1e5", "stress", 2.1e11),  # a bare stress is MPa
        ("2.4mrad", "angle", 2.4e-3),
        ("90deg", "angle", math.pi / 2),
        ("1e-5/mm", "inverse_length", 1e-2),
        ("36km/h", "speed", 10.0),
    ],
)
def test_units_give_the_si_value(text, kind, si):
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-15)


def test_unit_symbols_are_case_sensitive():
    assert parse_force("1mN") == pytest.approx(1e-3)
    assert parse_force("1MN") == pytest.approx(1e6)
    with pytest.raises(InvalidInputError, match="case-sensitive.*'mm'"):
        parse_quantity("3Mm", "length")
    with pytest.raises(InvalidInputError, match="case-sensitive.*'kN'"):
        parse_force("100kn")


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400"])
def test_non_finite_values_are_refused(text):
    with pytest.raises(InvalidInputError):
        parse_force(text)


def test_message_names_the_option():
    with pytest.raises(InvalidInputError, match="--load"):
        parse_quantity("heavy", "force", "--load")


def test_decimal_range_steps_are_exact():
    # -1:1:0.1 mm: the fifth value is -0.4 mm exactly as decimal text reads it, and the stop is reached.
    values = parse_values("-1:1:0.1", "length")
    assert len(values) == 21
    assert values[6] == float("-0.0004")
    assert values[-1] == 1e-3
    assert values[10] == 0.0
    assert parse_values("-10:10:0.5")[-1] == 0.01


def test_range_with_one_unit_and_lists():
    assert parse_values("0:1:0.25mm") == (0.0, 0.00025, 0.0005, 0.00075, 0.001)
    assert parse_values("60kN,100kN", "force") == (6e4, 1e5)
    assert parse_values(["60kN", "1e5N,120000"], "force") == (6e4, 1e5, 1.2e5)
    assert parse_values("-2:2:1") == (-0.002, -0.001, 0.0, 0.001, 0.002)
    assert parse_values("1:2:0.5,4") == (0.001, 0.0015, 0.002, 0.004)


@pytest.mark.parametrize(
    "text, message",
    [
        ("2:1:1", "STOP >= START"),
        ("0:1:0", "step > 0"),
        ("0:1", "START:STOP:STEP"),
        ("1,1", "repeated"),
        ("1,,2", "empty item"),
        ("0mm:1m:1mm", "mixes units"),
        (f"0:{MAX_RANGE_VALUES}:1", "more than"),
    ],
)
def test_bad_ranges_are_refused(text, message):
    with pytest.raises(InvalidInputError, match=message):
        parse_values(text)


def test_ratio_and_angle():
    assert parse_ratio("1/40") == 0.025
    assert parse_angle("0.0024") == 0.0024
    with pytest.raises(InvalidInputError):
        parse_ratio("1/0")
