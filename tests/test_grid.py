"""Grid solver against exact Hertz, its own invariants, refinement, and bad input."""

import math
import warnings

import numpy as np
import numpy_twins as twin
import pytest

from tcontact import (
    DomainTooSmallError,
    GridResolutionWarning,
    GridSettings,
    InvalidInputError,
    NotConvergedError,
    QuadraticGap,
    Window,
    hertz_exact,
    solve_grid,
)
from tcontact.normal.grid import Grid, interpolate_pressure
from tcontact.results import PressureField

Q = 100e3


def hertz_of(gap, e_star, load=Q):
    return hertz_exact(*gap.curvatures, load, e_star)


def rel(a, b):
    return a / b - 1.0


# rx/ry chosen for b/a from 1 down to ~0.2; the minor axis spans >= 40 cells; odd and even grids.
CASES = [
    ("sphere", 0.3, 0.3),
    ("460/300", 0.46, 0.3),
    ("b/a~0.5", 1.0, 0.3),
    ("b/a~0.2", 5.0, 0.25),
]


@pytest.mark.parametrize("parity", ["even", "odd"])
@pytest.mark.parametrize("name, rx, ry", CASES, ids=[c[0] for c in CASES])
def test_grid_matches_hertz(name, rx, ry, parity, e_star, taichi_cpu):
    gap = QuadraticGap(rx, ry)
    hz = hertz_of(gap, e_star)
    minor = min(hz.semi_axis_x, hz.semi_axis_y)
    window = gap.window(Q, e_star, 1.2)
    cells_minor = 44 if parity == "even" else 45
    cell = 2 * minor / cells_minor
    res = solve_grid(gap, e_star, load=Q, settings=GridSettings(cell=cell), window=window)
    s = res.summary
    f = res.pressure
    assert res.convergence.converged
    assert abs(rel(s.p_max, hz.p_max)) < 0.01
    assert abs(rel(s.area, hz.area)) < 0.02
    assert abs(rel(s.approach, hz.approach)) < 0.01
    assert abs(rel(s.semi_axis_x, hz.semi_axis_x)) < 0.03
    assert abs(rel(s.semi_axis_y, hz.semi_axis_y)) < 0.03
    assert abs(rel(s.normal_force, Q)) < 1e-10
    assert (f.pressure >= 0).all()
    gap_scale = hz.approach
    assert f.deformed_gap[~f.contact].min() > -1e-6 * gap_scale
    assert np.abs(f.deformed_gap[f.contact]).max() < 1e-5 * gap_scale
    assert abs(s.centroid[0]) < f.cell[0] and abs(s.centroid[1]) < f.cell[1]
    # The patch's shape, not only its size: the grid's b/a against Hertz's (Johnson eq. 4.27).
    grid_ratio = min(s.semi_axis_x, s.semi_axis_y) / max(s.semi_axis_x, s.semi_axis_y)
    # (extents are whole cells and the minor axis spans 44–45 of them: 1/44 = 2.3 %)
    assert abs(rel(grid_ratio, minor / max(hz.semi_axis_x, hz.semi_axis_y))) < 0.03


def test_ellipse_cases_span_b_over_a_down_to_0_2(e_star):
    ratios = []
    for _, rx, ry in CASES:
        hz = hertz_of(QuadraticGap(rx, ry), e_star)
        ratios.append(min(hz.semi_axis_x, hz.semi_axis_y) / max(hz.semi_axis_x, hz.semi_axis_y))
    assert max(ratios) == pytest.approx(1.0) and min(ratios) < 0.25


def test_errors_fall_under_refinement(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    hz = hertz_of(gap, e_star)
    window = gap.window(Q, e_star, 1.25)
    errors = []
    for n in (24, 48, 96):
        res = solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=n), window=window)
        errors.append(
            (abs(rel(res.summary.area, hz.area)), abs(rel(res.summary.approach, hz.approach)))
        )
    area, approach = zip(*errors)
    assert area[0] > area[1] > area[2]
    assert approach[0] > approach[1] > approach[2]
    # Area error ~ perimeter cells / area cells, i.e. first order in the cell size.
    assert area[0] / area[2] > 2.5


def test_approach_control_reproduces_load_control(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    window = gap.window(Q, e_star, 1.25)
    settings = GridSettings(cells=64)
    by_load = solve_grid(gap, e_star, load=Q, settings=settings, window=window)
    by_approach = solve_grid(gap, e_star, approach=by_load.summary.approach, settings=settings, window=window)
    assert by_approach.summary.normal_force == pytest.approx(Q, rel=1e-7)
    np.testing.assert_allclose(by_approach.pressure.pressure, by_load.pressure.pressure, atol=1e-6 * by_load.summary.p_max)


def test_default_grid_sizes_itself_from_hertz(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    hz = hertz_of(gap, e_star)
    res = solve_grid(gap, e_star, load=Q)
    dx, _ = res.pressure.cell
    assert 2 * min(hz.semi_axis_x, hz.semi_axis_y) / dx >= 40
    assert abs(rel(res.summary.p_max, hz.p_max)) < 0.01


def test_small_window_is_enlarged_not_truncated(e_star, taichi_cpu):
    gap = QuadraticGap(0.3, 0.3)
    hz = hertz_of(gap, e_star)
    a = hz.semi_axis_x
    small = Window(-0.7 * a, 0.7 * a, -0.7 * a, 0.7 * a)
    res = solve_grid(gap, e_star, load=Q, settings=GridSettings(cell=a / 12), window=small)
    assert res.pressure.x[-1] - res.pressure.x[0] > 2 * a
    assert abs(rel(res.summary.area, hz.area)) < 0.05
    with pytest.raises(DomainTooSmallError, match="edge"):
        solve_grid(gap, e_star, load=Q, settings=GridSettings(cell=a / 12, max_enlargements=0), window=small)


def test_not_converged_raises_with_the_partial_result(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    with pytest.raises(NotConvergedError, match="did not converge") as info:
        solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=48, max_iterations=3))
    assert info.value.result is not None and info.value.result.convergence.iterations == 3
    with pytest.warns(RuntimeWarning):
        res = solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=48, max_iterations=3, allow_unconverged=True))
    assert res.convergence.converged is False


def test_coarse_grid_warns(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=8, margin=1.0))
    assert any(issubclass(w.category, GridResolutionWarning) for w in caught)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"load": -1.0}, "load"),
        ({"load": 0.0}, "load"),
        ({"load": math.inf}, "finite"),
        ({"load": Q, "approach": 1e-4}, "exactly one"),
        ({}, "exactly one"),
        ({"approach": -1e-4}, "approach"),
    ],
)
def test_bad_load_or_approach(kwargs, match, e_star):
    with pytest.raises(InvalidInputError, match=match):
        solve_grid(QuadraticGap(0.46, 0.3), e_star, **kwargs)


@pytest.mark.parametrize(
    "settings, match",
    [
        ({"cell": -1e-4}, "cell size"),
        ({"cell": math.nan}, "finite"),
        ({"cells": 2}, "cells"),
        ({"cells": 100000}, "cells"),
        ({"cell": 1e-4, "cells": 10}, "not both"),
        ({"tolerance": 0.0}, "tolerance"),
    ],
)
def test_bad_settings(settings, match):
    with pytest.raises(InvalidInputError, match=match):
        GridSettings(**settings)


def test_absurdly_fine_cell_is_refused(e_star):
    with pytest.raises(InvalidInputError, match="limit"):
        solve_grid(QuadraticGap(0.46, 0.3), e_star, load=Q, settings=GridSettings(cell=1e-9))


def test_non_finite_gap_is_refused(e_star, taichi_cpu):
    def gap(x, y):
        h = x**2 + y**2
        return np.where(x > 0.001, np.nan, h)

    with pytest.raises(InvalidInputError, match="not finite"):
        solve_grid(gap, e_star, load=Q, window=Window(-0.005, 0.005, -0.005, 0.005), settings=GridSettings(cells=32))


def test_bad_radii():
    for rx, ry in [(0.0, 0.3), (-0.46, 0.3), (0.46, math.nan)]:
        with pytest.raises(InvalidInputError):
            QuadraticGap(rx, ry)


def test_preconditioned_and_plain_cg_reach_the_same_solution(e_star, taichi_cpu):
    gap = QuadraticGap(0.46, 0.3)
    window = gap.window(Q, e_star, 1.25)
    plain = solve_grid(gap, e_star, load=Q, window=window, settings=GridSettings(cells=96, preconditioner="none"))
    fast = solve_grid(gap, e_star, load=Q, window=window, settings=GridSettings(cells=96))
    np.testing.assert_allclose(fast.pressure.pressure, plain.pressure.pressure, atol=2e-6 * plain.summary.p_max)
    # The FFT preconditioner is the point: clearly fewer iterations at the same stopping rule.
    assert fast.convergence.iterations < 0.7 * plain.convergence.iterations


def test_iterations_stay_nearly_flat_under_refinement(e_star, taichi_cpu):
    gap = QuadraticGap(0.3, 0.3)
    window = gap.window(Q, e_star, 1.25)
    its = [
        solve_grid(gap, e_star, load=Q, window=window, settings=GridSettings(cells=n)).convergence.iterations
        for n in (32, 64, 128)
    ]
    assert max(its) <= 35
    assert its[-1] <= its[0] * 1.6


def test_warm_start_and_multilevel_start_reach_the_same_solution_faster(e_star, taichi_cpu):
    """Against a uniform start on the whole grid (what ``solve_grid`` started from before its Hertz-shaped start)."""
    gap = QuadraticGap(0.46, 0.3)
    settings = GridSettings(cells=96)
    default = solve_grid(gap, e_star, load=Q, settings=settings)
    grid = default.pressure
    uniform = PressureField(grid.x, grid.y, np.ones(grid.shape), np.ones(grid.shape, dtype=bool))
    cold = solve_grid(gap, e_star, load=Q, settings=settings, initial=uniform)
    previous = solve_grid(gap, e_star, load=0.9 * Q, settings=settings)
    warm = solve_grid(gap, e_star, load=Q, settings=settings, initial=previous.pressure)
    multilevel = solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=96, levels=2))
    for res in (warm, multilevel, default):
        assert res.pressure.shape == cold.pressure.shape
        np.testing.assert_allclose(res.pressure.pressure, cold.pressure.pressure, atol=2e-6 * cold.summary.p_max)
        assert res.convergence.iterations < cold.convergence.iterations


@pytest.mark.parametrize("cells_minor", [44, 45])
def test_preconditioner_is_robust_on_elongated_odd_and_even_grids(cells_minor, e_star, taichi_cpu):
    """b/a ≈ 0.2 on 53×366 and 54×375 cells: the padded sizes differ in parity, iterations must not."""
    gap = QuadraticGap(5.0, 0.25)
    hz = hertz_of(gap, e_star)
    minor = min(hz.semi_axis_x, hz.semi_axis_y)
    res = solve_grid(gap, e_star, load=Q, window=gap.window(Q, e_star, 1.2), settings=GridSettings(cell=2 * minor / cells_minor))
    assert res.convergence.iterations <= 35


@pytest.mark.parametrize(
    "preconditioner, levels", [("fft32", None), ("fft32", 2), ("fft", 2), ("none", 1)]
)
def test_every_path_reaches_the_numpy_twins_solution(preconditioner, levels, e_star, taichi_cpu):
    """Hertz 460/300 on 64×49 cells: single/double-precision preconditioner, multilevel start and
    plain CG all end on the discrete solution of an independent numpy Polonsky–Keer
    (tests/numpy_twins.py) to 1e-6 p_max, and on exact Hertz to the discretisation error."""
    gap = QuadraticGap(0.46, 0.3)
    hz = hertz_of(gap, e_star)
    window = gap.window(Q, e_star, 1.25)
    settings = GridSettings(cells=64, tolerance=1e-11, preconditioner=preconditioner, levels=levels)
    res = solve_grid(gap, e_star, load=Q, settings=settings, window=window)
    f = res.pressure
    h = gap(f.x[None, :], f.y[:, None])
    p_twin, _ = twin.polonsky_keer(h, *f.cell, e_star, Q, tol=1e-11)
    assert np.abs(f.pressure - p_twin).max() < 1e-6 * p_twin.max()
    assert abs(rel(res.summary.p_max, hz.p_max)) < 0.01
    assert abs(rel(res.summary.area, hz.area)) < 0.03


def test_interpolate_pressure_is_scipys_bilinear_interpolation():
    """Against scipy's RegularGridInterpolator (linear, 0 outside the source points)."""
    from scipy.interpolate import RegularGridInterpolator

    rng = np.random.default_rng(2)
    x, y = np.linspace(-1.0, 1.0, 13), np.linspace(-0.8, 0.8, 9)
    p = np.clip(rng.normal(size=(9, 13)), 0.0, None)
    source = PressureField(x=x, y=y, pressure=p, contact=p > 0, deformed_gap=np.zeros_like(p))
    xf, yf = np.linspace(-1.05, 1.05, 30), np.linspace(-0.85, 0.85, 21)
    target = Grid(x=xf, y=yf, dx=xf[1] - xf[0], dy=yf[1] - yf[0])
    yy, xx = np.meshgrid(yf, xf, indexing="ij")
    expected = RegularGridInterpolator((y, x), p, bounds_error=False, fill_value=0.0)((yy, xx))
    np.testing.assert_allclose(interpolate_pressure(source, target), expected, rtol=0, atol=1e-15)
