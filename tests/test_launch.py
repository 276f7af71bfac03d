"""The fast kernel launch path (``tcontact.kernels.launch``) against Taichi's ordinary call.

A :class:`KernelLauncher` re-launches one launch context with only the changing arguments
set in it. What it must reproduce is the ordinary call ``kernel(*args)``, which it falls back
to where the fast path does not apply: every field written, bit for bit, over a sequence of
launches with changing arrays and scalars, and whole grid solves (Hertz, an S1002/UIC60
patch) with the fast path on and off. A launch with a wrong argument sets a wrong pointer,
so bad arrays must be refused before they reach the context, in both modes alike.
"""

from __future__ import annotations

import functools
import inspect
import os
import subprocess

import numpy as np
import pytest
from tcontact.kernels import launch, projection

from tcontact.geometry.gap import wheel_rail_patches
from tcontact.geometry.installation import Installation
from tcontact.geometry.profiles import s1002, uic60
from tcontact.geometry.search import contact_search
from tcontact.normal.grid import GridSettings, solve_grid

NY, NX = 13, 21
LX = 48  # padded row length of the products (>= 2 nx − 1, as the transforms' layout)


@pytest.fixture
def fast_path(request):
    """The fast path switched as the test's parameter (True / False), restored afterwards."""
    previous = launch.set_enabled(request.param)
    yield request.param
    launch.set_enabled(previous)


def solver_arrays(seed: int):
    """Random fields (p of mixed sign: contact and non-contact points), work, direction, sums as a solve starts them."""
    rng = np.random.default_rng(seed)
    fields = rng.standard_normal((projection.N_FIELDS, NY, NX))
    fields[projection.UNDEFORMED_GAP] = np.abs(fields[projection.UNDEFORMED_GAP])
    sums = np.zeros((NY + 1, projection.N_SCALARS))
    sums[-1, projection.LOAD_CONTROL] = 1.0
    sums[-1, projection.G_OLD] = 1.0
    sums[-1, projection.LOAD] = 2.0
    sums[-1, projection.CELL_AREA] = 0.01
    direction = rng.standard_normal((NY, NX)).astype(np.float32)
    return fields, np.zeros((NY, NX), dtype=np.float32), direction, sums


def kernel_sequence(rng, direction):
    """Ten launches over the solver's kernels: (name, free arguments), made as the current ``direction`` stands.

    Random products, except that of the step: K t is t plus noise, so that t·Kt > 0 and the step
    moves p without clipping the whole contact set (as in a solve).
    """
    for k in range(10):
        padded64 = rng.standard_normal((NY, LX))
        padded32 = rng.standard_normal((NY, LX)).astype(np.float32)
        kind = k % 5
        if kind == 0:
            yield "gap_mask_from_padded", (padded64, 0.5 + k, 0.1 * k)
        elif kind == 1:
            yield "direction_from_padded", (padded32, 2.0)
        elif kind == 2:
            padded32[:, :NX] = 4.0 * direction + 0.1 * padded32[:, :NX]
            yield "step_and_project", (padded32, 0.25)
        elif kind == 3:
            k_direction = rng.standard_normal((NY, LX)).astype(np.float32)
            yield "rescale_and_mask", (2 if k > 5 else 1, k_direction, 0.25, padded32, 0.3, 0.05)
        else:
            yield "update_direction", ()


def ordinary(name: str, free: tuple, fields, work, direction, sums, serial: bool) -> None:
    """The same launch as an ordinary Taichi call with every argument."""
    kernel = getattr(projection, name)
    fixed = {"fields": fields, "sums": sums, "serial": serial, "out": work, "direction": direction, "delta": work}
    names = list(inspect.signature(kernel).parameters)
    it = iter(free)
    kernel(*[fixed[n] if n in fixed else next(it) for n in names])


@pytest.mark.parametrize("serial", [True, False])
@pytest.mark.parametrize("fast_path", [True, False], indirect=True)
def test_every_solver_kernel_writes_the_same_bits_as_the_ordinary_call(taichi_cpu, fast_path, serial):
    bound_arrays, plain_arrays = solver_arrays(5), solver_arrays(5)
    kernels = projection.SolverKernels(*bound_arrays, serial)
    for name, free in kernel_sequence(np.random.default_rng(6), bound_arrays[2]):
        getattr(kernels, name)(*free)
        ordinary(name, free, *plain_arrays, serial)
        for got, want in zip(bound_arrays, plain_arrays):
            assert np.all(np.isfinite(got)) and np.array_equal(got, want), name
        assert bound_arrays[0][projection.P].max() > 0.0  # a contact set left to work on
    assert {n: k.fast for n, k in kernels.launchers().items()} == {n: fast_path for n in kernels.launchers()}
    if not fast_path:
        assert "turned off" in kernels.update_direction.refusal


@pytest.mark.parametrize("fast_path", [True], indirect=True)
def test_launchers_of_one_kernel_with_other_dtypes_use_their_own_instances(taichi_cpu, fast_path):
    """Launchers bound one after another, alternating the search precision (work and padded float32 or
    float64: two compiled instances, found again by signature for the later launchers): each as the ordinary call."""
    for dtype in (np.float32, np.float64, np.float32, np.float64):
        fields, work, direction, sums = solver_arrays(7)
        work, direction = work.astype(dtype), direction.astype(dtype)
        plain = [a.copy() for a in (fields, work, direction, sums)]
        padded = np.random.default_rng(8).standard_normal((NY, LX)).astype(dtype)
        kernels = projection.SolverKernels(fields, work, direction, sums, True)
        kernels.gap_mask_from_padded(padded.astype(np.float64), 1.5, 0.25)
        kernels.direction_from_padded(padded, 2.0)
        projection.gap_mask_from_padded(padded.astype(np.float64), 1.5, plain[0], 0.25, plain[1], plain[3], True)
        projection.direction_from_padded(padded, 2.0, plain[0], plain[2], plain[3], True)
        assert kernels.direction_from_padded.fast
        assert all(np.array_equal(a, b) for a, b in zip((fields, work, direction, sums), plain)), dtype


def hertz_pressure(approach: float | None = None):
    """A Hertz solve (radii 0.46 m × 0.3 m, 40 cells, two levels) under load control (10 kN) or the
    given ``approach`` [m]: pressure (ny, nx) [Pa], iterations."""
    from tcontact import STEEL, QuadraticGap, combined_modulus

    control = {"load": 10e3} if approach is None else {"approach": approach}
    res = solve_grid(QuadraticGap(0.46, 0.3), combined_modulus(STEEL, STEEL), settings=GridSettings(cells=40, levels=2),
                     **control)
    return res.pressure.pressure, res.convergence.iterations


@functools.lru_cache(maxsize=1)
def s1002_patch():
    """The S1002/UIC60 patch at 3 mm shift, 10 kN (bench_small's first patch): gap and E* [Pa]."""
    from tcontact import STEEL, combined_modulus

    e_star = combined_modulus(STEEL, STEEL)
    search = contact_search(s1002(), uic60(), Installation(shift=3e-3))
    return wheel_rail_patches(search, 10e3, e_star)[0].gap, e_star


def patch_pressure():
    """The S1002/UIC60 patch solved on 0.2 mm cells: pressure (ny, nx) [Pa], iterations."""
    gap, e_star = s1002_patch()
    res = solve_grid(gap, e_star, load=10e3, settings=GridSettings(cell=0.2e-3))
    return res.pressure.pressure, res.convergence.iterations


@pytest.mark.parametrize("solve", [hertz_pressure, functools.partial(hertz_pressure, 20e-6), patch_pressure],
                         ids=["hertz-load", "hertz-approach", "s1002-uic60"])
def test_grid_solves_give_the_same_pressures_with_and_without_the_fast_path(taichi_cpu, solve):
    previous = launch.set_enabled(False)
    try:
        plain, plain_its = solve()
    finally:
        launch.set_enabled(previous)
    launch.set_enabled(True)
    try:
        fast, fast_its = solve()
    finally:
        launch.set_enabled(previous)
    assert fast_its == plain_its > 3
    assert plain.max() > 0 and np.array_equal(fast, plain)


def tangential_traction(solver: str, cells: int):
    """Kalker's exact steady rolling (``solver``: "newton", nested start, or "transient") on a Hertz patch
    a/b ≈ 1.5, 100 kN, partial slip with spin (ξ = 1e-3, η = 5e-4, φ = 2 1/m, μ = 0.3), ``cells`` per
    semi-axis: (q_x, q_y) [Pa], steps."""
    from tcontact.normal.hertz import hertz_exact
    from tcontact.tangential import TangentialSettings, solve_tangential

    a_curv = 1 / (2 * 0.46)
    normal = hertz_exact(a_curv, a_curv * 1.5**1.5, 1e5, 1.136e11).to_result()
    settings = TangentialSettings(cells_per_semi_axis=cells, solver=solver)
    res = solve_tangential(normal, (1e-3, 5e-4, 2.0), 0.3, settings=settings)
    assert res.converged and 0 < res.slip_mask.sum() < (res.pressure > 0).sum()
    return np.stack(res.traction), res.iterations


@pytest.mark.parametrize("solver, cells", [("newton", 12), ("transient", 6)])
def test_tangential_solves_give_the_same_tractions_with_and_without_the_fast_path(taichi_cpu, solver, cells):
    previous = launch.set_enabled(False)
    try:
        plain, plain_steps = tangential_traction(solver, cells)
        launch.set_enabled(True)
        fast, fast_steps = tangential_traction(solver, cells)
    finally:
        launch.set_enabled(previous)
    assert fast_steps == plain_steps and np.abs(plain).max() > 0 and np.array_equal(fast, plain)


def test_the_solver_takes_the_fast_path_on_the_cpu_and_falls_back_outside_the_tested_versions(taichi_cpu,
                                                                                              monkeypatch):
    previous = launch.set_enabled(True)
    try:
        arrays = solver_arrays(1)
        fast = projection.SolverKernels(*arrays, True)
        fast.update_direction()
        assert fast.update_direction.fast and fast.update_direction.refusal is None
        # A Taichi outside the range the fast path was tested with: the ordinary call, same bits.
        monkeypatch.setattr(launch, "TAICHI_VERSIONS", ((0, 1, 0), (0, 2, 0)))
        copies = [a.copy() for a in arrays]
        slow = projection.SolverKernels(*copies, True)
        slow.update_direction()
        fast.update_direction()
        slow.update_direction()
        assert slow.update_direction.fast is False and "outside the tested range" in slow.update_direction.refusal
        assert all(np.array_equal(a, b) for a, b in zip(arrays, copies))
    finally:
        launch.set_enabled(previous)


def test_missing_taichi_internals_fall_back_to_the_ordinary_call(taichi_cpu):
    """Kernel wrappers unlike Taichi 1.7's (what another Taichi might give): no ``_primal``, or one
    without the compiled-instance API. Either way the ordinary call, with the same bits."""
    previous = launch.set_enabled(True)
    try:
        kernel = projection.update_direction

        def wrapper(*args):
            return kernel(*args)

        wrapper.__signature__ = inspect.signature(kernel)
        for primal, reason in ((None, "no _primal"), (object(), "internals are not as expected")):
            if primal is not None:
                wrapper._primal = primal
            fields, _, work, sums = solver_arrays(2)
            copies = [a.copy() for a in (fields, work, sums)]
            launcher = launch.KernelLauncher(wrapper, fields=fields, direction=work, sums=sums, serial=True)
            for _ in range(2):
                launcher()
                kernel(*copies, True)
            assert launcher.fast is False and reason in launcher.refusal, launcher.refusal
            assert all(np.array_equal(a, b) for a, b in zip((fields, work, sums), copies))
    finally:
        launch.set_enabled(previous)


def test_a_kernel_with_a_return_value_is_left_to_the_ordinary_call(taichi_cpu):
    from tcontact.kernels import launch_probes

    values = np.arange(12.0).reshape(3, 4)
    previous = launch.set_enabled(True)
    try:
        launcher = launch.KernelLauncher(launch_probes.total, a=values)
        assert launcher() == 66.0 and launcher() == 66.0  # 0 + 1 + ... + 11
        assert launcher.fast is False and "returns a value" in launcher.refusal
    finally:
        launch.set_enabled(previous)


@pytest.mark.parametrize("fast_path", [True, False], indirect=True)
def test_bad_bindings_are_refused_with_the_argument_named(taichi_cpu, fast_path):
    fields, work, direction, sums = solver_arrays(3)
    with pytest.raises(ValueError, match="'fields' must have dtype float64, got float32"):
        launch.KernelLauncher(projection.update_direction, fields=fields.astype(np.float32), direction=direction,
                              sums=sums, serial=True)
    with pytest.raises(ValueError, match="'fields' must have 3 dimensions"):
        launch.KernelLauncher(projection.update_direction, fields=fields[0], direction=direction, sums=sums,
                              serial=True)
    with pytest.raises(ValueError, match="'direction' must be C-contiguous"):
        launch.KernelLauncher(projection.update_direction, fields=fields, direction=direction.T, sums=sums,
                              serial=True)
    with pytest.raises(ValueError, match="'sums' must be a numpy ndarray, got list"):
        launch.KernelLauncher(projection.update_direction, fields=fields, direction=direction, sums=sums.tolist(),
                              serial=True)
    with pytest.raises(TypeError, match="template parameter 'serial' must be fixed"):
        launch.KernelLauncher(projection.update_direction, fields=fields, direction=direction, sums=sums)
    with pytest.raises(ValueError, match=r"sums must have shape \(14, 26\)"):
        projection.SolverKernels(fields, work, direction, sums[:-1], True)
    with pytest.raises(ValueError, match=r"work buffer must have shape \(13, 21\)"):
        projection.SolverKernels(fields, work[:, :-1].copy(), direction, sums, True)
    with pytest.raises(ValueError, match=r"direction must have shape \(13, 21\)"):
        projection.SolverKernels(fields, work, direction[:, :-1].copy(), sums, True)
    kernels = projection.SolverKernels(fields, work, direction, sums, True)
    good = np.zeros((NY, LX))
    for _ in range(2):  # the first call binds, the second re-launches the bound context
        kernels.gap_mask_from_padded(good, 1.0, 0.0)
    # A free array of another dtype than the launcher's instance, strided, or no array; a scalar of the wrong kind.
    with pytest.raises(ValueError, match="'padded' must have dtype float64, got float32"):
        kernels.gap_mask_from_padded(good.astype(np.float32), 1.0, 0.0)
    with pytest.raises(ValueError, match="'padded' must be C-contiguous"):
        kernels.gap_mask_from_padded(np.zeros((NY, 2 * LX))[:, ::2], 1.0, 0.0)
    with pytest.raises(ValueError, match="'correction' must be a numpy ndarray"):
        kernels.rescale_and_mask(1, work, 1.0, None, 0.0, 0.0)
    with pytest.raises(TypeError, match="'move_u' must be an integer"):
        kernels.rescale_and_mask(1.0, work, 1.0, work, 0.0, 0.0)
    with pytest.raises(TypeError, match="takes 3 free argument"):
        kernels.gap_mask_from_padded(good, 1.0)
    assert kernels.gap_mask_from_padded.fast is fast_path


REINIT = r"""
import numpy as np
import taichi as ti
from tcontact import backend
from tcontact.kernels import launch, projection
backend.ensure_initialized("cpu")
rng = np.random.default_rng(0)
fields = rng.standard_normal((projection.N_FIELDS, 5, 7))
work, sums = np.zeros((5, 7)), np.zeros((6, projection.N_SCALARS))
sums[-1, projection.G_OLD], sums[-1, projection.GAP_NORM] = 1.0, 2.0
plain = [a.copy() for a in (fields, work, sums)]
kernel = launch.KernelLauncher(projection.update_direction, fields=fields, direction=work, sums=sums, serial=True)
for _ in range(2):
    kernel()
    projection.update_direction(*plain, True)
    ti.reset()  # the bound program is finalized: the next call must bind afresh
    ti.init(arch=ti.cpu, default_fp=ti.f64, offline_cache=True, log_level=ti.ERROR)
kernel()
projection.update_direction(*plain, True)
same = all(np.array_equal(a, b) for a, b in zip((fields, work, sums), plain))
print(kernel.fast, kernel.binds, same, float(np.abs(work).max()) > 0)
"""


def test_a_launcher_binds_afresh_after_taichi_is_reinitialised(python):
    done = subprocess.run([python, "-c", REINIT], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "ENABLE_TAICHI_HEADER_PRINT": "False"})
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[-4:] == ["True", "3", "True", "True"], done.stdout
