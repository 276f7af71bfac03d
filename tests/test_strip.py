"""The paper's strip method: influence integrals, Hertz limits, load balance, convergence
with the number of strips, non-elliptic gaps against the grid solver, bad input."""

import math
import warnings
from dataclasses import dataclass

import numpy as np
import pytest
from scipy import integrate

from tcontact import InvalidInputError
from tcontact.errors import NoContactError
from tcontact.gaps import QuadraticGap, Window
from tcontact.normal.hertz import hertz_exact
from tcontact.normal.methods import NormalProblem, available_methods, solve
from tcontact.normal.strip import StripSettings, solve_strip, strip_solution
from tcontact.normal.strips import strip_influence
from tcontact.results import result_record

Q = 100e3


@dataclass(frozen=True)
class QuarticGap:
    """h = x²/(2 rx) + y²/(2 ry) + k y⁴ [m]: a non-elliptic patch, flatter-ended in y."""

    rx: float
    ry: float
    k: float
    half_x: float
    half_y: float

    def __call__(self, x, y):
        x, y = np.asarray(x), np.asarray(y)
        return x**2 / (2 * self.rx) + y**2 / (2 * self.ry) + self.k * y**4

    def window(self, load, e_star, margin=1.25):
        return Window(-margin * self.half_x, margin * self.half_x, -margin * self.half_y, margin * self.half_y)


@dataclass(frozen=True)
class TwoWellGap:
    """h = x²/(2 rx) + B (y² − y0²)²/(4 y0²) [m]: minima at y = ±y0 (two patches or one)."""

    rx: float
    B: float
    y0: float
    half_x: float
    half_y: float

    def __call__(self, x, y):
        x, y = np.asarray(x), np.asarray(y)
        return x**2 / (2 * self.rx) + self.B * (y * y - self.y0**2) ** 2 / (4 * self.y0**2)

    def window(self, load, e_star, margin=1.25):
        return Window(-margin * self.half_x, margin * self.half_x, -margin * self.half_y, margin * self.half_y)


# ------------------------------------------------------------------ influence integrals


def _brute_cos2(x, y, xc, yc, w, c):
    """∫cos²θ G dθ by adaptive quadrature split at the singular θ*."""

    def f(t):
        X = abs(x - xc - c * math.sin(t))
        if X == 0.0:
            return 0.0
        return math.cos(t) ** 2 * (math.asinh((y - yc + w) / X) - math.asinh((y - yc - w) / X))

    ts = math.asin(max(-1.0, min(1.0, (x - xc) / c)))
    pts = sorted({-math.pi / 2, ts, math.pi / 2})
    return sum(
        integrate.quad(f, a, b, limit=500, epsabs=1e-14, epsrel=1e-12)[0] for a, b in zip(pts[:-1], pts[1:]) if b > a
    )


@pytest.mark.parametrize(
    "point",
    [(0.1, 0.0), (0.5, 0.01), (1.1, 0.0), (0.3, 0.05), (0.3, 0.1), (0.3, 0.3), (-0.9, 0.11), (3.0, 2.0)],
    ids=str,
)
def test_influence_matches_adaptive_quadrature(point):
    """Self term (log singularity), strip edge, neighbours (near-singular) and far field."""
    xc, yc, w, c = 0.1, 0.0, 0.05, 1.0
    infl = strip_influence(np.array([point[0]]), np.array([point[1]]), *(np.array([v]) for v in (xc, yc, w, c)))
    ref = _brute_cos2(*point, xc, yc, w, c)
    assert infl.cos2[0, 0] == pytest.approx(ref, rel=2e-5)


def test_influence_far_field_is_a_point_load():
    """Far away a strip acts as its force P = (π/2)p·c·2w: u = P/(πE* r)."""
    xc, yc, w, c = 0.0, 0.0, 0.01, 0.02
    r = 5.0
    infl = strip_influence(np.array([r]), np.array([0.0]), *(np.array([v]) for v in (xc, yc, w, c)))
    u = c * infl.cos2[0, 0] / math.pi  # p = 1, E* = 1
    force = math.pi / 2 * c * 2 * w
    assert u == pytest.approx(force / (math.pi * r), rel=1e-4)


def test_influence_derivatives_match_finite_differences():
    """∂u/∂c = p∫sin²θG and ∂u/∂x = −p∫sinθG, which the Newton Jacobian uses."""
    xc, yc, w, c = 0.0, 0.0, 0.1, 1.0
    x, y, d = 0.37, 0.25, 1e-6
    args = lambda cc: (np.array([xc]), np.array([yc]), np.array([w]), np.array([cc]))  # noqa: E731
    infl = strip_influence(np.array([x]), np.array([y]), *args(c))
    u = lambda xx, cc: cc * strip_influence(np.array([xx]), np.array([y]), *args(cc)).cos2[0, 0]  # noqa: E731
    assert (u(x, c + d) - u(x, c - d)) / (2 * d) == pytest.approx(infl.sin2[0, 0], rel=1e-5)
    assert (u(x + d, c) - u(x - d, c)) / (2 * d) == pytest.approx(-infl.sin1[0, 0], rel=1e-5)


# ------------------------------------------------------------------ Hertz limits


@pytest.mark.parametrize("radii", [(0.3, 0.3), (0.46, 0.3), (0.625, 0.3), (0.3, 0.9)], ids=str)
def test_hertz_limit(radii, e_star):
    """Against exact Hertz (Johnson 1985, §4.2), 31 strips: p_max within 0.01 % and the
    longitudinal semi-axis within 0.01 % (measured ≤ 7.8e-5), approach within 0.025 %
    (≤ 1.8e-4), area within 0.25 % (0.10–0.23 % high), lateral semi-axis within 0.5 %
    (0.32–0.44 % short: the end extrapolation of the outermost strips). The paper's own strip
    method is 12.5–15.4 % high in p_max for the first three bodies (its Tab. 1)."""
    gap = QuadraticGap(*radii)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    res = solve_strip(gap, e_star, Q)
    s = res.summary
    assert s.p_max == pytest.approx(exact.p_max, rel=1e-4)
    assert s.semi_axis_x == pytest.approx(exact.semi_axis_x, rel=1e-4)
    assert s.approach == pytest.approx(exact.approach, rel=2.5e-4)
    assert s.area == pytest.approx(exact.area, rel=2.5e-3)
    assert s.semi_axis_y == pytest.approx(exact.semi_axis_y, rel=5e-3)
    assert res.convergence.converged
    assert res.strips == 31


def test_load_balance_and_field(e_star):
    gap = QuadraticGap(0.46, 0.3)
    res, strips = strip_solution(gap, e_star, Q)
    assert strips.line_force.sum() == pytest.approx(Q, rel=1e-9)
    assert res.summary.normal_force == pytest.approx(Q, rel=1e-9)
    f = res.pressure
    dx, dy = f.cell
    # The sampled step-in-y field integrates to the load up to the x sampling of the ellipses.
    assert f.pressure.sum() * dx * dy == pytest.approx(Q, rel=2e-2)
    assert f.pressure.min() >= 0.0 and f.contact.any()
    # Centroid at the origin for the symmetric gap.
    assert abs(res.summary.centroid[0]) < 1e-9 and abs(res.summary.centroid[1]) < 1e-6


def test_field_on_given_cells(e_star):
    gap = QuadraticGap(0.46, 0.3)
    x = np.linspace(-8e-3, 8e-3, 33)
    y = np.linspace(-6e-3, 6e-3, 25)
    res = solve_strip(gap, e_star, Q, sample=(x, y))
    assert res.pressure.shape == (25, 33)
    assert res.pressure.pressure[12, 16] == pytest.approx(res.summary.p_max, rel=1e-12)


def test_converges_with_the_number_of_strips(e_star):
    """Area, lateral semi-axis and approach errors against exact Hertz fall as the strips
    get finer (measured: area error ≈ 0.06/M, approach error ≈ 0.1/M²)."""
    gap = QuadraticGap(0.3, 0.3)
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    errors = []
    for m in (5, 11, 21, 41):
        s = solve_strip(gap, e_star, Q, settings=StripSettings(strips=m)).summary
        errors.append(
            (
                abs(s.area / exact.area - 1),
                abs(s.semi_axis_y / exact.semi_axis_y - 1),
                abs(s.approach / exact.approach - 1),
            )
        )
        assert s.normal_force == pytest.approx(Q, rel=1e-9)
    for k in range(3):
        assert errors[0][k] > errors[1][k] > errors[2][k] > errors[3][k]
    assert errors[-1][0] < 2e-3 and errors[-1][2] < 2e-4


# ------------------------------------------------------------------ non-elliptic gaps


@pytest.mark.parametrize(
    "gap",
    [QuarticGap(0.46, 0.3, 2e5, 0.009, 0.006), TwoWellGap(0.46, 1 / 0.6, 0.006, 0.008, 0.012)],
    ids=["quartic", "two-well"],
)
def test_non_elliptic_against_grid(gap, e_star, taichi_cpu):
    """Documented tolerance against the grid solver (cell 0.1 mm): 2 % in p_max, area and
    semi-axes, 0.5 % in the approach. (Measured: 0.1–0.5 % against a 0.05 mm grid.)"""
    from tcontact.normal.grid import GridSettings, solve_grid

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        grid = solve_grid(gap, e_star, load=Q, settings=GridSettings(cell=1e-4, margin=1.0)).summary
    s = solve_strip(gap, e_star, Q).summary
    assert s.p_max == pytest.approx(grid.p_max, rel=2e-2)
    assert s.area == pytest.approx(grid.area, rel=2e-2)
    assert s.semi_axis_x == pytest.approx(grid.semi_axis_x, rel=2e-2)
    assert s.semi_axis_y == pytest.approx(grid.semi_axis_y, rel=2e-2)
    assert s.approach == pytest.approx(grid.approach, rel=5e-3)


def test_two_separate_patches(e_star):
    """Deep wells: two patches, symmetric, each carrying half the load."""
    gap = TwoWellGap(0.46, 1 / 0.15, 0.008, 0.008, 0.014)
    res, strips = strip_solution(gap, e_star, Q)
    groups = np.unique(strips.group)
    assert groups.size == 2
    forces = [strips.line_force[strips.group == g].sum() for g in groups]
    assert sum(forces) == pytest.approx(Q, rel=1e-9)
    assert forces[0] == pytest.approx(Q / 2, rel=1e-3)
    # No strip spans the ridge between the wells at y = 0.
    assert not np.any(np.abs(strips.y) <= strips.half_width)


# ------------------------------------------------------------------ registry and bad input


def test_registered_and_record(e_star):
    assert {"strip", "kp", "kpec"} <= set(available_methods())
    gap = QuadraticGap(0.46, 0.3)
    problem = NormalProblem(gap=gap, e_star=e_star, load=Q, curvatures=gap.curvatures)
    rec = result_record(solve(problem, "strip", strips=21))
    assert rec["method"] == "strip" and rec["strips"] == 21
    assert rec["residual_measure"] == "collocation residual" and rec["residual"] < 1e-8
    # Exact Hertz p_max for these bodies (1225.7 MPa; Johnson eq. 4.28): 21 strips are within 1e-4.
    exact = hertz_exact(*gap.curvatures, Q, e_star)
    assert rec["p_max_MPa"] == pytest.approx(exact.p_max / 1e6, rel=1e-4)


@pytest.mark.parametrize("strips", [0, 2, -5, 2.5, True])
def test_bad_strip_counts(strips, e_star):
    with pytest.raises(InvalidInputError, match="strips"):
        solve_strip(QuadraticGap(0.46, 0.3), e_star, Q, settings=StripSettings(strips=strips))


@pytest.mark.parametrize("load", [-1.0, 0.0, math.nan, math.inf])
def test_bad_loads(load, e_star):
    with pytest.raises(InvalidInputError, match="load"):
        solve_strip(QuadraticGap(0.46, 0.3), e_star, load)


def test_approach_control_is_refused(e_star):
    problem = NormalProblem(gap=QuadraticGap(0.46, 0.3), e_star=e_star, approach=1e-4)
    with pytest.raises(InvalidInputError, match="load controlled"):
        solve(problem, "strip")


def test_no_contact(e_star):
    """A gap that never closes within its window: no patch."""

    @dataclass(frozen=True)
    class Lifted(QuadraticGap):
        def __call__(self, x, y):
            return super().__call__(x, y) + 1e-3

    with pytest.raises(NoContactError):
        solve_strip(Lifted(0.46, 0.3), e_star, Q)


def test_gap_without_window(e_star):
    with pytest.raises(InvalidInputError, match="window"):
        solve_strip(lambda x, y: x * x + y * y, e_star, Q)


def test_not_converged_keeps_a_consistent_partial_result(e_star):
    """One layout is not enough to place the patch ends: the error carries the last good
    layout's solution (its own strips, the load balanced)."""
    from tcontact.errors import NotConvergedError

    gap = QuadraticGap(0.46, 0.3)
    with pytest.raises(NotConvergedError, match="patch ends") as info:
        solve_strip(gap, e_star, Q, settings=StripSettings(max_layouts=1))
    partial = info.value.result
    assert partial is not None and not partial.convergence.converged
    assert partial.summary.normal_force == pytest.approx(Q, rel=1e-8)
    assert partial.strips == 31
