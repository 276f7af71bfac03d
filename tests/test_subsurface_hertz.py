"""Subsurface stresses from the grid solver's pressure against closed-form Hertz axis stresses.

References (computed here from their formulas, never pasted):
- sphere: Johnson, Contact Mechanics (1985), eq. 3.63,
  σz = −p0 a²/(a² + z²),  σr = σθ = −p0 (1 + ν)[1 − (z/a) atan(a/z)] + p0 a²/(2(a² + z²));
- line contact: Johnson §4.2 (eq. 4.49 with plane strain), half-width b,
  σ_across = −(p0/b)[(b² + 2z²)/√(b² + z²) − 2z],  σz = −p0 b/√(b² + z²),  σ_along = ν(σ_across + σz);
- ellipse: :func:`tcontact.subsurface.hertz_axis_stress` (Kellogg's ellipsoid potential with
  Carlson's R_D), itself held to the two above in the first tests.
"""

import warnings

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from tcontact import GridSettings, QuadraticGap, hertz_exact, solve_grid
from tcontact.subsurface import depth_profile, hertz_axis_stress, subsurface_peaks

NU = 0.3
E_STAR = 2.1e11 / (1 - NU * NU) / 2  # two steel bodies with ν = 0.3 [Pa]
LOAD = 1e4


def sphere_axis(z, a, p0, nu=NU):
    sz = -p0 * a * a / (a * a + z * z)
    sr = -p0 * (1 + nu) * (1 - z / a * np.arctan(a / z)) + 0.5 * p0 * a * a / (a * a + z * z)
    return np.stack([sr, sr, sz], axis=-1)


def line_axis(z, b, p0, nu=NU):
    s_across = -(p0 / b) * ((b * b + 2 * z * z) / np.sqrt(b * b + z * z) - 2 * z)
    sz = -p0 * b / np.sqrt(b * b + z * z)
    return np.stack([nu * (s_across + sz), s_across, sz], axis=-1)


def tresca(s):
    return s.max(axis=-1) - s.min(axis=-1)


def von_mises(s):
    return np.sqrt(0.5 * ((s[..., 0] - s[..., 1]) ** 2 + (s[..., 1] - s[..., 2]) ** 2 + (s[..., 2] - s[..., 0]) ** 2))


def axis_max(fn, scale):
    """(max, depth) of fn(z) for z in (0, 3·scale)."""
    r = minimize_scalar(lambda t: -fn(t * scale), bounds=(1e-3, 3.0), method="bounded", options={"xatol": 1e-9})
    return -r.fun, r.x * scale


def test_ellipse_reference_reduces_to_sphere_and_line():
    z = np.linspace(0.01, 3.0, 200)
    np.testing.assert_allclose(hertz_axis_stress(z, 1.0, 1.0, 1.0, NU), sphere_axis(z, 1.0, 1.0), atol=1e-13)
    # b/a = 1e-3: the line contact (across = y), to the size of the neglected curvature
    np.testing.assert_allclose(hertz_axis_stress(z, 1e3, 1.0, 1.0, NU), line_axis(z, 1.0, 1.0), atol=1e-3)


def test_sphere_closed_form_numbers():
    """Johnson §3.4: τ1 = 0.31 p0 at z = 0.48 a for ν = 0.3; von Mises max ≈ 0.62 p0."""
    tau, z_tau = axis_max(lambda z: 0.5 * tresca(sphere_axis(z, 1.0, 1.0)), 1.0)
    vm, z_vm = axis_max(lambda z: von_mises(sphere_axis(z, 1.0, 1.0)), 1.0)
    assert tau == pytest.approx(0.310, abs=5e-4) and z_tau == pytest.approx(0.48, abs=5e-3)
    assert vm == pytest.approx(0.62, abs=5e-3) and z_vm == pytest.approx(z_tau)  # σr = σθ: vm = 2τ1


def test_line_contact_closed_form_numbers():
    """Johnson §4.2: τ1 max = 0.30 p0 at z = 0.78 b; the ellipse reaches it as b/a → 0."""
    tau, z_tau = axis_max(lambda z: 0.5 * tresca(line_axis(z, 1.0, 1.0)), 1.0)
    assert tau == pytest.approx(0.300, abs=5e-4) and z_tau == pytest.approx(0.786, abs=5e-3)
    tau01, z01 = axis_max(lambda z: 0.5 * tresca(hertz_axis_stress(z, 10.0, 1.0, 1.0, NU)), 1.0)
    tau001, z001 = axis_max(lambda z: 0.5 * tresca(hertz_axis_stress(z, 100.0, 1.0, 1.0, NU)), 1.0)
    # at b/a = 0.1 still 4.8 % above the line value, at 0.01 within 1 %
    assert tau01 == pytest.approx(0.3144, abs=5e-4) and z01 == pytest.approx(0.771, abs=5e-3)
    assert tau001 == pytest.approx(tau, rel=1e-2) and z001 == pytest.approx(z_tau, rel=1e-2)


def _grid(ry_over_rx, cells_across):
    gap = QuadraticGap(rx=0.5, ry=0.5 * ry_over_rx)
    hertz = hertz_exact(*gap.curvatures, LOAD, E_STAR)
    cell = 2.0 * min(hertz.semi_axis_x, hertz.semi_axis_y) / cells_across
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # coarse grids warn about their resolution on purpose
        grid = solve_grid(gap, E_STAR, load=LOAD, settings=GridSettings(cell=cell))
    return hertz, grid


def _axis_errors(ry_over_rx, cells_across):
    """Max |grid − Hertz| of τ1 and von Mises on the axis, z = 0.05…2 b, over p0."""
    hertz, grid = _grid(ry_over_rx, cells_across)
    a, b, p0 = hertz.semi_axis_x, hertz.semi_axis_y, hertz.p_max
    z = np.linspace(0.05, 2.0, 60) * min(a, b)
    prof = depth_profile(grid.pressure, z, NU)
    ref = hertz_axis_stress(z, a, b, p0, NU)
    return (
        np.abs(0.5 * prof.tresca - 0.5 * tresca(ref)).max() / p0,
        np.abs(prof.von_mises - von_mises(ref)).max() / p0,
        b / a,
    )


@pytest.mark.parametrize("ry_over_rx", [1.0, 0.3, 0.08, 0.025])  # b/a = 1, 0.45, 0.19, 0.095
def test_grid_axis_stresses_within_one_percent_at_40_cells(ry_over_rx):
    tau_err, vm_err, _ = _axis_errors(ry_over_rx, 40)
    assert tau_err < 1e-2 and vm_err < 1e-2


@pytest.mark.parametrize("ry_over_rx", [1.0, 0.08])
def test_axis_errors_fall_with_refinement(ry_over_rx):
    errors = [_axis_errors(ry_over_rx, n)[1] for n in (10, 20, 40)]
    assert errors[0] > errors[1] > errors[2]


def test_block_peaks_of_the_sphere(taichi_cpu):
    """The block's maxima (DC-FFT, cell centres × depths) sit on the axis at Johnson's depth."""
    hertz, grid = _grid(1.0, 40)
    a, p0 = hertz.semi_axis_x, hertz.p_max
    depths = np.linspace(0.0, 1.5, 61) * a
    peaks = subsurface_peaks(grid.pressure, depths, NU)
    vm, z_vm = axis_max(lambda z: von_mises(sphere_axis(z, a, p0)), a)
    assert peaks.von_mises.value == pytest.approx(vm, rel=1e-2)
    assert peaks.tresca.value == pytest.approx(vm, rel=1e-2)  # Tresca = 2τ1 = von Mises on the axis
    cell = grid.pressure.cell[0]
    assert abs(peaks.von_mises.depth - z_vm) <= depths[1] + 1e-12
    assert np.hypot(*peaks.von_mises.location[:2]) <= cell
