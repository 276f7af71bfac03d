"""The constrained CG's in-place displacement: u = K p kept without its transform, checked against a fresh K p.

After an iteration with no clipped or re-entered point, u = scale·(u − τ K t); after one with
such points, u = scale·(u − τ K t + K δ) for the departure δ of those points. Either must
equal K p of the new pressure, computed afresh in float64 by the same convolution: to
round-off with float64 search transforms, to the float32 rounding of the (small) update terms
with float32 ones. A wrong δ (its sign, a missed point) would leave an error of the size of
K δ itself, orders above these bounds.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tcontact.halfspace.convolution import DCFFTConvolution
from tcontact.normal.polonsky_keer import REFRESH_EVERY, ConstrainedCG, hertz_shaped_start, initial_pressure

E_STAR = 1.15e11  # Pa, steel on steel (any positive modulus works)


def hertz_state(dtype, approach=None):
    """A 40 × 52 grid of 0.1 mm cells on the gap of radii 0.46 m × 0.3 m, from a uniform start."""
    ny, nx, d = 40, 52, 1e-4
    x = (np.arange(nx) - 0.5 * (nx - 1)) * d
    y = (np.arange(ny) - 0.5 * (ny - 1)) * d
    h = x[None, :] ** 2 / (2 * 0.46) + y[:, None] ** 2 / (2 * 0.3)
    conv = DCFFTConvolution(ny, nx, d, d, E_STAR)
    load = None if approach else 2e3  # N: a patch of about 1.2 × 1.0 mm, well inside the window
    # Uniform (p_init, rescaled to the load); the default Hertz-shaped start of load control would clip little.
    p_init = np.ones_like(h) if load else None
    return ConstrainedCG(h, conv, d * d, E_STAR, load=load, approach=approach, tol=1e-12, search_dtype=dtype,
                         p_init=p_init)


@pytest.mark.parametrize("dtype, bound", [(np.float64, 1e-12), (np.float32, 2e-6)])
@pytest.mark.parametrize("approach", [None, 2e-6])
def test_in_place_displacement_equals_a_fresh_transform(dtype, bound, approach, taichi_cpu):
    state = hertz_state(dtype, approach)
    moved_with_departures = moved_plain = 0
    for _ in range(3 * REFRESH_EVERY):
        before = state.p.copy()
        if state.step():
            break
        if state.gap_sums is None:  # this iteration left u for a fresh K p in the next one
            continue
        departed = np.count_nonzero((before > 0) != (state.p > 0))
        moved_with_departures += departed > 0
        moved_plain += departed == 0
        fresh = state.conv.apply(state.p)
        error = np.abs(state.u - fresh).max() / np.abs(fresh).max()
        assert error < bound, f"iteration {state.iteration}: |u − K p| = {error:.1e} of max |K p|"
        g = fresh + state.h - state.offset
        sum_g, n_contact = state.gap_sums
        assert n_contact == np.count_nonzero(state.p > 0)
        np.testing.assert_allclose(sum_g, g[state.p > 0].sum(), rtol=10 * bound, atol=10 * bound * np.abs(g).max())
    # Both kinds of in-place update happened (the uniform start clips most of the window).
    assert moved_with_departures >= 1 and moved_plain >= 1


def test_hertz_shaped_start_is_hertz_on_a_circular_gap():
    """On h = r²/(2R) the start is Hertz's pressure (Johnson, Contact Mechanics, 1985, §4.2).

    a = (3PR / (4E*))^(1/3), p₀ = 3P / (2πa²), p = p₀ √(1 − r²/a²): the start's level d must
    be δ/2 = a²/(2R), so its support is the disc of radius a and its values Hertz's, up to the
    cells' sampling of the area below each level (0.04 mm cells, a ≈ 2.7 mm: about 67 cells).
    """
    radius, load, d = 0.3, 10e3, 4e-5  # m, N, m (cell)
    n = 160
    x = (np.arange(n) - 0.5 * (n - 1)) * d
    r2 = x[None, :] ** 2 + x[:, None] ** 2
    h = r2 / (2 * radius)
    p = hertz_shaped_start(h, d * d, E_STAR, load=load)
    a = (3 * load * radius / (4 * E_STAR)) ** (1 / 3)
    p0 = 3 * load / (2 * math.pi * a * a)
    assert p.sum() * d * d == pytest.approx(load, rel=1e-12)
    # Measured: area 0.99995 πa², |p − Hertz| at most 0.14 % of p₀ (at the rim), p_max 0.9999 p₀.
    assert np.count_nonzero(p) * d * d == pytest.approx(math.pi * a * a, rel=0.005)
    hertz = p0 * np.sqrt(np.clip(1 - r2 / (a * a), 0.0, None))
    assert np.abs(p - hertz).max() < 0.01 * p0
    assert p.max() == pytest.approx(p0, rel=0.001)


def test_hertz_shaped_start_under_approach_control_is_hertz_on_a_circular_gap():
    """At approach δ on h = r²/(2R): a = √(Rδ), p₀ = 2aE*/(πR) (Johnson, Contact Mechanics, 1985, §4.2), 0.04 mm cells."""
    radius, approach, d = 0.3, 2.4e-5, 4e-5  # m
    n = 160
    x = (np.arange(n) - 0.5 * (n - 1)) * d
    r2 = x[None, :] ** 2 + x[:, None] ** 2
    p = hertz_shaped_start(r2 / (2 * radius) + 1e-6, d * d, E_STAR, approach=approach + 1e-6)  # any gap minimum
    a = math.sqrt(radius * approach)
    p0 = 2 * a * E_STAR / (math.pi * radius)
    assert np.count_nonzero(p) * d * d == pytest.approx(math.pi * a * a, rel=0.005)
    hertz = p0 * np.sqrt(np.clip(1 - r2 / (a * a), 0.0, None))
    assert np.abs(p - hertz).max() < 0.01 * p0
    assert p.sum() * d * d == pytest.approx(4 / 3 * E_STAR * math.sqrt(radius) * approach**1.5, rel=0.005)
    assert hertz_shaped_start(r2, d * d, E_STAR, approach=-1e-6) is None  # no overlap: no shape


def test_hertz_shaped_start_on_a_flat_gap_is_positive_and_carries_the_load():
    """A gap of equal values (no level to choose) and one with all cells below the level: still a start."""
    h = np.zeros((6, 7))
    for gap in (h, h + np.linspace(0.0, 1e-12, 7)[None, :]):
        p = hertz_shaped_start(gap, 1e-8, E_STAR, load=5e3)
        assert np.all(p >= 0.0) and p.any()
        assert p.sum() * 1e-8 == pytest.approx(5e3, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    shape=st.tuples(st.integers(1, 40), st.integers(1, 40)),
    curvature=st.tuples(st.floats(0.0, 50.0), st.floats(0.0, 50.0)),  # 1/m, 0: flat along that axis
    roughness=st.floats(0.0, 1e-5),  # m
    offset=st.floats(-1e-3, 1e-3),  # m: the gap's minimum need not be 0
    load=st.floats(1.0, 1e6),  # N
    cell=st.floats(1e-5, 1e-3),  # m
    seed=st.integers(0, 2**16),
)
def test_hertz_shaped_start_is_a_positive_start_carrying_the_load_on_any_gap(shape, curvature, roughness, offset,
                                                                            load, cell, seed):
    """Whatever the gap (flat, one row, rough, shifted), the start is finite, >= 0 and not all zero; under load control it carries the load."""
    ny, nx = shape
    x = (np.arange(nx) - 0.5 * (nx - 1)) * cell
    y = (np.arange(ny) - 0.5 * (ny - 1)) * cell
    h = 0.5 * curvature[0] * x[None, :] ** 2 + 0.5 * curvature[1] * y[:, None] ** 2 + offset
    h = h + roughness * np.random.default_rng(seed).random((ny, nx))
    p = hertz_shaped_start(h, cell * cell, E_STAR, load=load)
    assert p.shape == (ny, nx) and np.all(np.isfinite(p)) and np.all(p >= 0.0) and p.any()
    assert p.sum() * cell * cell == pytest.approx(load, rel=1e-12)
    # Under approach control (an approach reaching 1 µm into the gap): finite, >= 0, not all zero.
    p = initial_pressure(h, cell * cell, E_STAR, None, float(h.min()) + 1e-6, None)
    assert p.shape == (ny, nx) and np.all(np.isfinite(p)) and np.all(p >= 0.0) and p.any()
