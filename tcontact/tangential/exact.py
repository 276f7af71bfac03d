"""Kalker's exact theory of steady rolling on the patch grid, FFT-accelerated.

Discretisation (Kalker 1990, ch. 2; CONTACT): piecewise-constant traction q on the cells,
u = A q with Cerruti's coefficients, steady slip s = w − ∂u/∂x with the upwind difference
(u[ix + 1] − u[ix])/δx (the upstream cell is at larger x, see :mod:`.problem`).

That difference is centred at x + δx/2, half a cell downstream of the cell centre, so the
rigid slip w = (ξ − φy, η + φx) is evaluated there too (``slip_point="midpoint"``, default):
then the discrete slip is a consistent second-order approximation of the slip at one point.
With w at the cell centre (``"centre"``, the first-order collocation) the spin term φx is
off by φδx/2, a lateral creepage that shifts C23 by about C22/(2n·C23) at n cells per
semi-axis (≈ 10 % at n = 12 on a circle) — measured in docs/tangential.md.

Two solvers of the same discrete problem (``settings.solver``): "newton" (default; direct
semi-smooth Newton with FFT-preconditioned GMRES, :mod:`.newton`) and "transient" (the
steady state of Kalker's transient rolling, :mod:`.transient`), kept as the independent
check of the first.
"""

from __future__ import annotations

import time

import numpy as np

from ..backend import ensure_initialized, serial_loops_for
from .elastic import TangentialOperator
from .nested import automatic_levels, solve_nested
from .newton import rigid_slip_fields
from .problem import Creepage, PatchGrid, TangentialResult, TangentialSettings
from .transient import solve_transient


def solve_exact(
    patch: PatchGrid, creepage: Creepage, friction: float, settings: TangentialSettings, kernels=None
) -> TangentialResult:
    """Steady rolling by Kalker's exact theory on ``patch`` (see the module docstring).

    ``kernels``: a module-like object with the grid steps of :mod:`tcontact.kernels.tangential`
    (default); the benchmark passes a plain numpy implementation of the same steps.
    Iterations are Newton steps or rolling steps; the residual is ‖F‖/‖q‖ (Newton, see
    :func:`tcontact.tangential.newton.solve_newton`) or the last relative change (transient).
    """
    if kernels is None:
        from ..kernels import tangential as kernels
    start = time.perf_counter()
    ensure_initialized()
    wx, wy = rigid_slip_fields(patch, creepage, settings.slip_point, kernels)
    if settings.solver == "newton":
        levels = automatic_levels(patch) if settings.newton_levels is None else settings.newton_levels
        qx, qy, steps, residual, converged, _ = solve_nested(patch, creepage, friction, settings, kernels, levels)
    else:
        qx, qy, steps, residual, converged = solve_transient(patch, wx, wy, friction, settings, kernels)
    ny, nx = patch.pressure.shape
    dx = patch.cell[0]
    bound = np.ascontiguousarray(friction * patch.pressure, dtype=np.float64)
    ux, uy = _displacement(patch, settings, qx, qy)
    sx, sy = np.zeros((ny, nx)), np.zeros((ny, nx))
    kernels.steady_slip(ux, uy, wx, wy, dx, bound, sx, sy, serial_loops_for(ny * nx))
    return build_result(
        "exact", patch, creepage, friction, (qx, qy), (sx, sy),
        steps, residual, converged, time.perf_counter() - start,
    )


def _displacement(patch: PatchGrid, settings: TangentialSettings, qx: np.ndarray, qy: np.ndarray):
    """u = A q [m] of the final traction (for the slip field of the result)."""
    op = TangentialOperator(patch.pressure.shape, patch.cell, settings.shear_modulus, settings.poisson_ratio,
                            settings.workers)
    return op.apply(qx, qy)


def build_result(method, patch, creepage, friction, traction, slip, iterations, residual, converged, wall):
    """TangentialResult with forces, moment and adhesion/slip masks from the traction field.

    A contact cell is in slip when its traction lies on the bound |q| = μp (to 1e-9,
    relative); the projections put it there exactly.
    """
    qx, qy = traction
    dx, dy = patch.cell
    area = dx * dy
    contact = patch.pressure > 0.0
    on_bound = np.hypot(qx, qy) >= (1.0 - 1e-9) * friction * patch.pressure
    slip_mask = contact & on_bound
    xs, ys = patch.x[None, :], patch.y[:, None]
    return TangentialResult(
        method=method, creepage=creepage, friction=friction,
        fx=float(qx.sum() * area), fy=float(qy.sum() * area),
        mz=float((xs * qy - ys * qx).sum() * area),
        x=patch.x, y=patch.y, pressure=patch.pressure, traction=(qx, qy), slip=slip,
        adhesion=contact & ~on_bound, slip_mask=slip_mask,
        iterations=int(iterations), residual=float(residual), converged=bool(converged), wall_time=wall,
    )
