"""Kik–Piotrowski and KPEC: KPEC exact for ellipses, KP's known Hertz deviation, load
balance, several patches, curvature estimate, bad input."""

import math
from dataclasses import dataclass

import numpy as np
import pytest

from tcontact import InvalidInputError
from tcontact.errors import NoContactError
from tcontact.gaps import QuadraticGap, Window
from tcontact.normal.hertz import hertz_exact
from tcontact.normal.kik_piotrowski import (
    KPSettings,
    equivalent_penetration,
    estimate_curvatures,
    solve_kp,
    solve_kpec,
)
from tcontact.normal.methods import NormalProblem, solve

Q = 100e3
RADII = [(0.3, 0.3), (0.46, 0.3), (0.625, 0.3), (0.3, 1.5)]


@dataclass(frozen=True)
class BareQuadratic:
    """A quadratic gap without a ``curvatures`` attribute (KPEC must estimate them)."""

    rx: float
    ry: float

    def __call__(self, x, y):
        return np.asarray(x) ** 2 / (2 * self.rx) + np.asarray(y) ** 2 / (2 * self.ry)

    def window(self, load, e_star, margin=1.25):
        return QuadraticGap(self.rx, self.ry).window(load, e_star, margin)


@pytest.mark.parametrize("radii", RADII, ids=str)
def test_kpec_is_exact_for_ellipses(radii, e_star):
    """KPEC reproduces Hertz's ellipsoid for a quadratic gap (module docstring); against exact
    Hertz (Johnson 1985, §4.2) only the strip quadrature remains: p_max and the semi-axes
    within 0.01 % (measured ≤ 6.7e-5), the approach within 0.015 % (≤ 1.03e-4, at 300/1500),
    area within 0.1 % (measured 0.06 %, the midpoint rule over 61 strips)."""
    gap = QuadraticGap(*radii)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    res = solve_kpec(gap, e_star, Q)
    s = res.summary
    assert s.p_max == pytest.approx(exact.p_max, rel=1e-4)
    assert s.approach == pytest.approx(exact.approach, rel=1.5e-4)
    assert s.semi_axis_x == pytest.approx(exact.semi_axis_x, rel=1e-4)
    assert s.semi_axis_y == pytest.approx(exact.semi_axis_y, rel=1e-4)
    assert s.area == pytest.approx(exact.area, rel=1e-3)
    assert res.convergence.measure == "load error" and res.convergence.residual < 1e-10


def test_kpec_factors():
    """Sphere: ε_x = ε_y = ½ (Hertz a² = Rδ equals the interpenetration radius² 2R·δ/2)."""
    pen = equivalent_penetration(1.0, 1.0, 1e11)
    assert pen.eps_x == pytest.approx(0.5, rel=1e-12)
    assert pen.eps_y == pytest.approx(0.5, rel=1e-12)
    # Elongated along x (A < B): the longitudinal factor is the larger one.
    pen = equivalent_penetration(1.0, 4.0, 1e11)
    assert pen.eps_x > 0.5 > pen.eps_y


def test_kp_on_a_sphere_matches_its_closed_form(e_star):
    """KP on a sphere (radius R against a plane) in closed form: the patch is the circle of
    the reduced interpenetration, a² = 2R·εδ, the pressure Hertz-shaped, and the centre
    displacement π p0 a/(2E*) = δ (of the Hertz pressure, Johnson 1985, §3.9) with
    Q = (2/3)π a² p0 give a³ = 2ε·a_H³. So a/a_H = (2ε)^(1/3), area (2ε)^(2/3),
    p_max (2ε)^(−2/3), δ/δ_H = (2ε)^(−1/3); for ε = 0.55: +3.23 %, +6.56 %, −6.16 %, −3.13 %.
    Held to the strip quadrature's accuracy (61 strips: 0.1 % in area, as KPEC)."""
    gap = QuadraticGap(0.3, 0.3)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    s = solve_kp(gap, e_star, Q).summary
    k = 2 * 0.55
    assert s.semi_axis_x == pytest.approx(exact.semi_axis_x * k ** (1 / 3), rel=1e-4)
    assert s.p_max == pytest.approx(exact.p_max * k ** (-2 / 3), rel=1e-4)
    assert s.approach == pytest.approx(exact.approach * k ** (-1 / 3), rel=1.5e-4)
    assert s.area == pytest.approx(exact.area * k ** (2 / 3), rel=1e-3)
    assert s.normal_force == pytest.approx(Q, rel=1e-9)


@pytest.mark.parametrize("radii", RADII[1:3], ids=str)
def test_kp_deviates_more_on_elongated_ellipses(radii, e_star):
    """On ellipses KP's single ε = 0.55 fits worse than on the sphere (above): the area is
    larger and p_max lower than the sphere's closed-form ratios (2ε)^(±2/3) (measured at
    460/300 and 625/300: area +7.0/+7.6 %, p_max −6.5/−7.0 %, against +6.56/−6.16 %)."""
    gap = QuadraticGap(*radii)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    s = solve_kp(gap, e_star, Q).summary
    k = 2 * 0.55
    assert s.area / exact.area > k ** (2 / 3) * (1 + 1e-3)
    assert s.p_max / exact.p_max < k ** (-2 / 3) * (1 - 1e-3)
    assert s.normal_force == pytest.approx(Q, rel=1e-9)


def test_kp_with_half_penetration_is_hertz_for_a_sphere(e_star):
    gap = QuadraticGap(0.3, 0.3)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    s = solve_kp(gap, e_star, Q, settings=KPSettings(epsilon=0.5)).summary
    assert s.p_max == pytest.approx(exact.p_max, rel=1e-3)
    assert s.semi_axis_x == pytest.approx(exact.semi_axis_x, rel=1e-3)


def test_load_balance_and_registry(e_star):
    gap = QuadraticGap(0.46, 0.3)
    problem = NormalProblem(gap=gap, e_star=e_star, load=Q, curvatures=gap.curvatures)
    for method in ("kp", "kpec"):
        res = solve(problem, method, strips=41)
        assert res.method == method and res.strips == 41
        assert res.summary.normal_force == pytest.approx(Q, rel=1e-9)
        f = res.pressure
        dx, dy = f.cell
        assert f.pressure.sum() * dx * dy == pytest.approx(Q, rel=3e-2)


def test_curvature_estimate_and_kpec_without_curvatures(e_star):
    gap = BareQuadratic(0.46, 0.3)
    window = gap.window(Q, e_star, 2.0)
    A, B = estimate_curvatures(gap, window)
    assert A == pytest.approx(0.5 / 0.46, rel=1e-6)
    assert B == pytest.approx(0.5 / 0.3, rel=1e-6)
    exact = hertz_exact(A, B, Q, e_star)
    assert solve_kpec(gap, e_star, Q).summary.p_max == pytest.approx(exact.p_max, rel=1e-3)


def test_two_patches_each_get_their_own_p0(e_star):
    @dataclass(frozen=True)
    class TwoWells:
        def __call__(self, x, y):
            y = np.asarray(y)
            return np.asarray(x) ** 2 / 0.92 + (y * y - 64e-6) ** 2 / (0.6 * 64e-6)

        def window(self, load, e_star, margin=1.25):
            return Window(-0.01 * margin, 0.01 * margin, -0.014 * margin, 0.014 * margin)

    res = solve_kp(TwoWells(), e_star, Q)
    assert res.summary.normal_force == pytest.approx(Q, rel=1e-9)
    p = res.pressure
    # Symmetric load (centroid on the axis), pressure on both sides, none on the ridge.
    assert abs(res.summary.centroid[1]) < 1e-6  # 31 + 30 strips: not exactly mirrored
    assert p.pressure[p.y < -4e-3].max() == pytest.approx(p.pressure[p.y > 4e-3].max(), rel=5e-3)
    ridge = np.argmin(np.abs(p.y))
    assert p.pressure[ridge].max() == 0.0


@pytest.mark.parametrize("eps", [0.0, -0.1, 1.5])
def test_bad_epsilon(eps):
    with pytest.raises(InvalidInputError, match="epsilon"):
        KPSettings(epsilon=eps)


@pytest.mark.parametrize("strips", [0, 1, 2])
def test_bad_strips(strips):
    with pytest.raises(InvalidInputError, match="strips"):
        KPSettings(strips=strips)


@pytest.mark.parametrize("load", [-1.0, 0.0, math.inf])
def test_bad_loads(load, e_star):
    for f in (solve_kp, solve_kpec):
        with pytest.raises(InvalidInputError, match="load"):
            f(QuadraticGap(0.46, 0.3), e_star, load)


def test_no_contact(e_star):
    @dataclass(frozen=True)
    class Lifted(QuadraticGap):
        def __call__(self, x, y):
            return super().__call__(x, y) + 1e-3

    with pytest.raises(NoContactError):
        solve_kp(Lifted(0.46, 0.3), e_star, Q)


def test_negative_gap_is_rejected(e_star):
    @dataclass(frozen=True)
    class Sunk(QuadraticGap):
        def __call__(self, x, y):
            return super().__call__(x, y) - 1e-4

    with pytest.raises(InvalidInputError, match="negative"):
        solve_kp(Sunk(0.46, 0.3), e_star, Q)
