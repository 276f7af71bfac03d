"""Curvature-jump detection and joint-keeping smoothing (tcontact.geometry.smoothing)."""

import numpy as np
import pytest
from worn_profiles import worn_points

from tcontact.geometry.curvature import arc_length
from tcontact.geometry.profiles import circle_profile, uic60
from tcontact.geometry.smoothing import curvature_jumps, parametric_smoothing

MM = 1e-3
NOISE = 3e-6


def _noisy(profile, seed, lo=-36.5, hi=36.5):
    y = np.arange(lo, hi + 0.05, 0.1) * MM
    return y, profile.z(y) + np.random.default_rng(seed).normal(0.0, NOISE, y.size)


def _jumps_y(y, z, noise=NOISE):
    s_j, jumps = curvature_jumps(y, z, noise)
    return np.interp(s_j, arc_length(y, z), y) / MM, jumps


def test_the_60e1_joints_are_found_with_their_size():
    # 60E1 every 0.1 mm with 3 µm noise: the R300/R80 joints at ±10.5 mm, where z'' (z down)
    # jumps by ±(1/80 − 1/300) mm = ±9.17 /m (closed form; the slope there is 0.035), and the
    # R80/R13 joints at ±25.99 mm (±(1/13 − 1/80) mm = ±64.4 /m).
    for seed in (1, 2, 3):
        y, z = _noisy(uic60(), seed)
        at, jumps = _jumps_y(y, z)
        for joint, dzz in ((-25.99, -64.4), (-10.5, -9.17), (10.5, 9.17), (25.99, 64.4)):
            k = int(np.argmin(abs(at - joint)))
            assert abs(at[k] - joint) < 0.3
            assert jumps[k, 1] / dzz - 1 == pytest.approx(0, abs=0.2)


def test_no_jump_on_a_circle_or_in_a_wear_hollow():
    # A circle R300 with 3 µm noise: nothing to find.
    y, z = _noisy(circle_profile(0.3, "rail", 40 * MM), 4)
    assert _jumps_y(y, z)[0].size == 0
    # The worn 60E1's gauge-corner hollow edge (curvature 12.5 → 30 /m over 2 mm, but
    # continuous) is not taken for a joint: none within −22 … −12 mm. Seed 18 used to keep
    # one at −14.1 mm (+12.7 /m, a mixture of the hollow's edge and the −10.5 mm joint's
    # −9.2 /m; docs/geometry.md), now dropped as ambiguous (JUMP_AMBIGUITY).
    for seed in (2, 4, 6, 18):
        at, _ = _jumps_y(*worn_points("rail", NOISE, seed=seed))
        assert not np.any((at > -22) & (at < -12))


def test_smoothing_without_jumps_is_the_smoothing_spline_and_keeps_lines():
    # A straight line along its arc length is reproduced exactly (the spline's null space).
    y = np.linspace(-20, 20, 401) * MM
    z = 0.05 * y + 1e-4
    ys, zs, lengths = parametric_smoothing(y, z, 1 * MM)
    assert np.all(lengths == 1 * MM)
    np.testing.assert_allclose(zs, z, atol=1e-12)
    np.testing.assert_allclose(ys, y, atol=1e-12)


def test_adaptive_length_balances_bias_and_noise():
    # z = A cos(2π y/λ) with A = 0.1 mm, λ = 20 mm, 3 µm noise every 0.1 mm: |r⁗| = A (2π/λ)⁴
    # at the crests (slope ≤ 0.03, so s ≈ y), so the balance L = (σ² h̄ / |r⁗|²)^(1/9) is
    # 1.00 mm there (σ² h̄ = 9e-7 mm³); the 2 mm pilot smoothing damps r⁗ at this wavelength
    # by 1/(1 + (2 mm · 2π/λ)⁴) = 0.865 (the smoothing spline's transfer function), which
    # makes the expected length 1.016 mm. Where r⁗ = 0 (the zero crossings) the length is
    # longer (not unbounded: |r⁗| is itself smoothed over 2 mm, which fills its zeros). On an
    # arc of R = 300 mm (|r⁗| = 1/R³ = 4e-8 /mm³) the pilot's own noise, about
    # σ√h̄ / (2 mm)^4.5 = 4e-5 /mm³, sets the length: (9e-7 / (4e-5)²)^(1/9) = 2.0 mm, not the
    # upper bound; measured 1.2–1.7 mm, still longer than on the wave's crests.
    from tcontact.geometry.smoothing import ADAPTIVE_RANGE, adaptive_lengths

    y = np.arange(-40.0, 40.0 + 1e-9, 0.1)
    z = 0.1 * np.cos(2 * np.pi * y / 20.0) + np.random.default_rng(5).normal(0.0, 3e-3, y.size)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    lengths = adaptive_lengths(s, (y, z), 3e-6) / MM
    crests = (np.abs(y) <= 20.0) & (np.abs(np.cos(2 * np.pi * y / 20.0)) > 0.999)
    expected = (9e-7 / (0.1 * (2 * np.pi / 20.0) ** 4 * 0.865) ** 2) ** (1 / 9)
    np.testing.assert_allclose(lengths[crests], expected, rtol=0.08)
    nodes = (np.abs(y) <= 20.0) & (np.abs(np.cos(2 * np.pi * y / 20.0)) < 0.01)
    assert np.all(lengths[nodes] > 1.1 * expected)
    assert lengths.min() >= ADAPTIVE_RANGE[0] / MM and lengths.max() <= ADAPTIVE_RANGE[1] / MM
    y, z = _noisy(circle_profile(0.3, "rail", 40 * MM), 4)
    lengths = adaptive_lengths(arc_length(y, z) / MM, (y / MM, z / MM), NOISE)
    inner = np.abs(y) < 25 * MM
    assert 1.15 * MM < lengths[inner].min() and lengths[inner].max() < 2.2 * MM
