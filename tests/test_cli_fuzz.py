"""Fuzzed numeric options: every run ends in exit 0 with finite, physical numbers, or in exit
2/3/4 with a message on stderr — never a traceback (issue 11).

Hypothesis draws option values (physical ones, extreme ones and malformed text with units)
for ``hertz``, ``solve`` (quadratic gap, and S1002/60E1 wheel/rail on tiny grids) and the
unit and range parsers. Seeded (``derandomize``), so a failure repeats; a few hundred cases
in all, about ten seconds. ``tcontact.cli.main`` runs in this process.

The physical checks on exit 0 are equilibrium and sign: the normal force equals the load
given (to the grid's 1e-6 rescaling, the wheel/rail split's 1e-4 tolerance), pressure, area
and semi-axes are finite and positive.
"""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from tcontact.cli import main
from tcontact.errors import InvalidInputError
from tcontact.units import parse_quantity, parse_values


def fuzz(cases: int) -> settings:
    """Seeded settings for ``cases`` examples (capsys is read and reset by every example)."""
    return settings(
        max_examples=cases, derandomize=True, deadline=None, database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )

EXTREMES = ["0", "-0", "1e-300", "1e-250", "1e300", "7e307", "1e309", "nan", "inf", "-inf", "-5", "1e-12", "3.5e15"]
MALFORMED = ["", " ", ".", "-", "1/40", "0x10", "1e", "--", "1,2", "1:2:1", "١٢", "1_000", "1e5000"]


def quantity(low: float, high: float, units: list[str]) -> st.SearchStrategy[str]:
    """Text of a quantity: 8 in 10 physical (log-uniform in [low, high], default unit), else
    extreme numbers with right or wrong units, or malformed text."""
    physical = st.floats(min_value=math.log10(low), max_value=math.log10(high)).map(lambda e: f"{10**e:.6g}")
    numbers = st.one_of(
        physical,
        st.sampled_from(EXTREMES),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.integers(-(10**6), 10**6).map(str),
    )
    odd = st.one_of(st.sampled_from(MALFORMED), st.text(alphabet="0123456789.-+eE:,/mkNMPa µ", max_size=10))
    with_unit = st.builds(lambda n, u: n + u, numbers, st.sampled_from(units))
    return st.integers(0, 9).flatmap(lambda k: physical if k < 8 else with_unit if k == 8 else odd)


LENGTH = quantity(10, 1e4, ["", "mm", "m", "cm", "um", "Mm", "MM", "kN", " mm"])
FORCE = quantity(1, 1e6, ["", "N", "kN", "MN", "mN", "KN", "kn", "mm", "Pa"])
STRESS = quantity(1e4, 1e6, ["", "MPa", "GPa", "Pa", "N/mm2", "mpa", "kN"])
RATIO = st.integers(0, 9).flatmap(
    lambda k: st.floats(min_value=0.0, max_value=0.49).map(lambda v: f"{v:.3f}") if k < 8 else st.sampled_from(EXTREMES)
)


def run(argv: list[str], capsys) -> tuple[int, list[dict], str]:
    """(exit status, JSON rows, stderr) of ``tcontact ARGV``; any exception but SystemExit fails the test."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse: usage error, exit 2
        code = exc.code
    out = capsys.readouterr()
    event(f"exit {code}")  # pytest --hypothesis-show-statistics shows the mix
    assert code in (0, 2, 3, 4), (argv, code, out.err)
    assert "Traceback" not in out.err, (argv, out.err)
    if code != 0:
        assert out.err.strip(), (argv, "a non-zero exit needs a message")
    rows = [json.loads(line) for line in out.out.splitlines() if line.startswith("{")]
    return code, rows, out.err


def physical(row: dict, argv: list[str]) -> None:
    """Finite numbers everywhere; positive pressure, area and semi-axes."""
    for key, value in row.items():
        if isinstance(value, float):
            assert math.isfinite(value), (argv, key, value)
    for key in ("p_max_MPa", "area_mm2", "semi_axis_x_mm", "semi_axis_y_mm", "normal_force_N"):
        assert row[key] > 0.0, (argv, key, row[key])


@fuzz(150)
@given(rx=LENGTH, ry=LENGTH, load=FORCE, young=STRESS, poisson=RATIO, table=st.booleans())
def test_fuzz_hertz(capsys, rx, ry, load, young, poisson, table):
    argv = ["hertz", f"--rx={rx}", f"--ry={ry}", f"--load={load}", f"--young={young}", f"--poisson={poisson}", "--json"]
    code, rows, _ = run(argv + (["--table"] if table else []), capsys)
    if code == 0:
        assert len(rows) == (2 if table else 1)
        for row in rows:
            physical(row, argv)
            assert row["normal_force_N"] == parse_quantity(load, "force")


@fuzz(60)
@given(
    rx=LENGTH, ry=LENGTH, load=FORCE,
    methods=st.lists(st.sampled_from(["hertz", "grid", "kp", "kpec", "hertz-table"]), min_size=1, max_size=3),
    cells=st.integers(min_value=2, max_value=20), tol=st.sampled_from(["1e-6", "1e-3", "1e-9", "0", "-1", "2e-3"]),
    max_iter=st.sampled_from(["3", "50", "500", "0", "-2"]), strips=st.sampled_from(["", "2", "5", "9"]),
)
def test_fuzz_solve_quadratic(capsys, taichi_cpu, rx, ry, load, methods, cells, tol, max_iter, strips):
    argv = ["solve", f"--rx={rx}", f"--ry={ry}", f"--load={load}", "--method", ",".join(methods), "--json"]
    if "grid" in methods:
        argv += ["--cells", str(cells), f"--tol={tol}", f"--max-iter={max_iter}"]
    if strips and {"kp", "kpec"} & set(methods):
        argv += ["--strips", strips]
    code, rows, _ = run(argv, capsys)
    if code in (0, 4):
        solved = [r for r in rows if "error" not in r]
        assert solved, argv
        for row in solved:
            physical(row, argv)
            assert row["normal_force_N"] == pytest.approx(parse_quantity(load, "force"), rel=1e-6)
    if code == 0:
        assert all(r["converged"] in (True, None) for r in rows), argv


@fuzz(15)
@given(
    shift=st.one_of(st.floats(min_value=-8, max_value=8).map(lambda v: f"{v:.2f}"), st.sampled_from(EXTREMES + MALFORMED)),
    load=quantity(1e3, 2e5, ["", "kN", "N", "MN"]),
    method=st.sampled_from(["hertz", "hertz", "grid", "kp"]),
    max_iter=st.sampled_from(["2", "300"]),
)
def test_fuzz_solve_wheel_rail(capsys, taichi_cpu, shift, load, method, max_iter):
    argv = ["solve", "--wheel", "s1002", "--rail", "uic60", f"--shift={shift}", f"--load={load}", "--method", method,
            "--json"]
    if method == "grid":
        argv += ["--cells", "16", "--tol", "1e-5", "--max-iter", max_iter]
    code, rows, _ = run(argv, capsys)
    if code in (0, 4):
        patches = [r for r in rows if r["patch"] != "total"]
        total = rows[-1]
        assert patches and total["patch"] == "total", argv
        for row in patches:
            physical(row, argv)
        assert total["vertical_force_N"] == pytest.approx(parse_quantity(load, "force"), rel=1e-4)
    if code == 4:
        assert any(r.get("converged") is False for r in rows) or "did not converge" in _, argv


@fuzz(250)
@given(
    text=st.one_of(
        quantity(1e-3, 1e3, ["", "mm", "m", "um", "µm", "Mm", "kN", "/mm", "deg", "mrad", "km/h"]),
        st.builds(lambda a, b, c, u: f"{a}:{b}:{c}{u}", st.sampled_from(["-10", "0", "-1", "1e308", "inf", "-2.5"]),
                  st.sampled_from(["10", "1", "-1", "1e308", "nan", "2.5"]),
                  st.sampled_from(["1", "0.1", "0", "-1", "1e-9", "0.25", "3"]), st.sampled_from(["", "mm", "m", "kN"])),
        st.text(alphabet="0123456789.-+eE:,/mkNMPa µ", max_size=16),
    ),
    kind=st.sampled_from(["length", "force", "stress", "angle", "inverse_length", "speed", "ratio"]),
)
def test_fuzz_unit_and_range_parsers(text, kind):
    for parse in (parse_quantity, parse_values):
        try:
            value = parse(text, kind, "--x")
        except InvalidInputError as exc:
            assert "--x" in str(exc), (text, kind, str(exc))
            continue
        values = value if isinstance(value, tuple) else (value,)
        assert values and all(isinstance(v, float) and math.isfinite(v) for v in values), (text, kind, value)
        if parse is parse_values:
            assert len(set(values)) == len(values)
