"""Hertz: closed-form sphere, independent elliptic checks, the paper's Tab. 1."""

import csv
import math

import numpy as np
import pytest
from conftest import DATA

from tcontact import InvalidInputError, Material, combined_modulus, hertz_exact, hertz_tabulated
from tcontact.normal.hertz import CLASSICAL_TABLE, eccentricity_from_ratio

Q = 100e3


def test_combined_modulus_of_paper_steel(e_star):
    assert e_star == pytest.approx(2.1e11 / (2 * (1 - 0.277**2)), rel=1e-14)
    soft = Material(1e9, 0.5 - 1e-9)
    assert combined_modulus(soft, soft) > 0


def test_sphere_closed_form(e_star):
    R = 0.3  # crossed cylinders 300/300 = sphere of radius 300 mm against a plane
    sol = hertz_exact(0.5 / R, 0.5 / R, Q, e_star)
    a = (3 * Q * R / (4 * e_star)) ** (1 / 3)
    assert sol.semi_axis_x == pytest.approx(a, rel=1e-13)
    assert sol.semi_axis_y == pytest.approx(a, rel=1e-13)
    assert sol.approach == pytest.approx(a * a / R, rel=1e-13)
    assert sol.p_max == pytest.approx(2 * a * e_star / (math.pi * R), rel=1e-13)


def test_near_sphere_is_continuous(e_star):
    sphere = hertz_exact(1.0, 1.0, Q, e_star)
    near = hertz_exact(1.0, 1.0 + 1e-9, Q, e_star)
    assert near.p_max == pytest.approx(sphere.p_max, rel=1e-8)
    assert near.approach == pytest.approx(sphere.approach, rel=1e-8)


def _table():
    with open(DATA / "hertz_mn_table.csv") as fh:
        rows = [r for r in csv.reader(fh) if not r[0].startswith("#")]
    return [dict(zip(rows[0], map(float, r))) for r in rows[1:]]


@pytest.mark.parametrize("row", _table()[::3], ids=lambda r: f"theta{r['theta_deg']:g}")
def test_exact_against_independent_mn_table(row, e_star):
    """m, n from tests/data/hertz_mn_table.csv, computed independently of this code from
    complete elliptic integrals (provenance in tests/data/README.md), for a = m c, b = n c."""
    A = 1.0
    cos_t = math.cos(math.radians(row["theta_deg"]))
    B = (1 + cos_t) / (1 - cos_t)  # exact; the table's B/A column is rounded
    assert B == pytest.approx(row["B_over_A"], rel=1e-6)
    sol = hertz_exact(A, B, Q, e_star)
    c = (3 * Q / (4 * e_star * (A + B))) ** (1 / 3)
    # The table prints e to 8 decimals and m, n to 6 digits: that is its precision.
    assert sol.eccentricity == pytest.approx(row["e"], abs=2e-8)
    assert sol.semi_axis_x / c == pytest.approx(row["m"], rel=5e-6)
    assert sol.semi_axis_y / c == pytest.approx(row["n"], rel=5e-6)
    assert sol.major_axis == "x"


def test_axes_swap_with_curvatures(e_star):
    a = hertz_exact(1.0, 3.0, Q, e_star)
    b = hertz_exact(3.0, 1.0, Q, e_star)
    assert a.semi_axis_x == pytest.approx(b.semi_axis_y, rel=1e-14)
    assert a.major_axis == "x" and b.major_axis == "y"


def test_ellipsoidal_pressure_gives_the_hertz_displacement(e_star, taichi_cpu):
    """Independent check: u(Hertz pressure) + h is the constant approach inside the ellipse."""
    from tcontact.halfspace.convolution import DCFFTConvolution

    A, B = 0.5 / 0.625, 0.5 / 0.3
    sol = hertz_exact(A, B, Q, e_star)
    n = 256
    dx = 2.4 * sol.semi_axis_x / n
    x = (np.arange(n) - (n - 1) / 2) * dx
    y = x.copy()
    p = sol.pressure_at(x[None, :], y[:, None])
    u = DCFFTConvolution(n, n, dx, dx, e_star).apply(p)
    inside = (x[None, :] / sol.semi_axis_x) ** 2 + (y[:, None] / sol.semi_axis_y) ** 2 < 0.6
    total = u + A * x[None, :] ** 2 + B * y[:, None] ** 2
    assert np.ptp(total[inside]) / sol.approach < 2e-3
    assert total[inside].mean() == pytest.approx(sol.approach, rel=2e-3)


def test_paper_tab1_exact_row_300_300(e_star):
    sol = hertz_exact(0.5 / 0.3, 0.5 / 0.3, Q, e_star)
    assert 2e3 * sol.semi_axis_x == pytest.approx(11.654, abs=5e-4)
    assert sol.p_max / 1e6 == pytest.approx(1406.2, abs=0.05)
    assert sol.area * 1e6 == pytest.approx(106.67, abs=0.005)


# Lack & Gerlici, Tab. 1, Hertz rows: wheel radius R1 [mm] (rail R2 = 300 mm), full axes
# 2a, 2b [mm], area [mm²], p_max [MPa], for Q = 100 kN, E = 2.1e5 MPa, ν = 0.277.
PAPER_TAB1_HERTZ = [(300, 11.65, 11.65, 106.7, 1406.2), (460, 14.47, 10.89, 123.7, 1212.5),
                    (625, 16.91, 10.42, 138.39, 1083.9)]


@pytest.mark.parametrize("r1, ax2, ay2, area, pmax", PAPER_TAB1_HERTZ)
def test_tabulated_against_paper_tab1(r1, ax2, ay2, area, pmax, e_star):
    """The printed-table variant against the paper's Hertz rows and against the exact solution.

    The paper's rows are themselves off the exact solution (1.3–1.7 % in the axes, 3.1 % in
    p_max at 625/300, computed by :func:`hertz_exact`), so the tabulated variant, which
    follows the exact one within 0.3 %, is held to what it measures against the paper:
    axes within 1.5 % (worst 1.44 %, 2b at 625/300), area and p_max within 2.9 % (worst
    2.85 %, p_max at 625/300); 300/300 is a sphere and agrees to the paper's last digit.
    """
    A, B = 0.5 / (r1 * 1e-3), 0.5 / 0.3
    tab = hertz_tabulated(A, B, Q, e_star)
    exact = hertz_exact(A, B, Q, e_star)
    assert 2e3 * tab.semi_axis_x == pytest.approx(ax2, rel=0.015)
    assert 2e3 * tab.semi_axis_y == pytest.approx(ay2, rel=0.015)
    assert tab.area * 1e6 == pytest.approx(area, rel=0.029)
    assert tab.p_max / 1e6 == pytest.approx(pmax, rel=0.029)
    if r1 == 300:
        assert tab.p_max / 1e6 == pytest.approx(pmax, abs=0.05)
    # Against exact: the classical table's own accuracy above 30° (CLASSICAL_TABLE docstring).
    assert tab.semi_axis_x == pytest.approx(exact.semi_axis_x, rel=3e-3)
    assert tab.p_max == pytest.approx(exact.p_max, rel=3e-3)


def test_classical_table_close_to_exact_above_30_degrees():
    for delta, m, n in CLASSICAL_TABLE:
        if delta < 30:
            continue
        cos_d = math.cos(math.radians(delta))
        ratio = (1 + cos_d) / (1 - cos_d)  # B/A from δ with B >= A
        e = eccentricity_from_ratio(ratio)
        exact = hertz_exact(1.0, ratio, 1.0, 1.0)
        c = (3 / (4 * (1 + ratio))) ** (1 / 3)
        assert exact.semi_axis_x / c == pytest.approx(m, rel=3e-3), delta
        assert exact.semi_axis_y / c == pytest.approx(n, rel=3e-3), delta
        assert 0 <= e < 1


@pytest.mark.parametrize("bad", [(0.0, 1.0, Q), (1.0, -1.0, Q), (1.0, 1.0, -5.0), (1.0, 1.0, math.nan), (1, 1, 0)])
def test_bad_input(bad, e_star):
    with pytest.raises(InvalidInputError):
        hertz_exact(*bad, e_star)


@pytest.mark.parametrize("nu", [-0.1, 0.5, 0.7, math.nan])
def test_bad_poisson(nu):
    with pytest.raises(InvalidInputError, match="Poisson"):
        Material(2.1e11, nu)
