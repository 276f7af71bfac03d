"""FASTSIM, Kalker's simplified theory of rolling contact (Kalker, Vehicle System Dynamics
11, 1982), strip-wise on the patch grid.

The simplified theory replaces the half-space by u = L q. Kalker's flexibilities make it
reproduce the linear theory (full adhesion) on an ellipse with semi-axes a (x), b (y):

    L1 = 8a / (3 C11 G),   L2 = 8a / (3 C22 G),   L3 = π a √(a/b) / (4 C23 G),

with C11, C22, C23 from :func:`tcontact.tangential.coefficients.creepage_coefficients`. The
default ("three") uses L1 for ξ, L2 for η and L3 for the spin parts of the slip:
∂q/∂x = (ξ/L1 − φ y/L3, η/L2 + φ x/L3) in adhesion. The variant "one" uses Kalker's single
weighted flexibility L = (|ξ| L1 + |η| L2 + |φ| √(ab) L3) / √(ξ² + η² + ab φ²). Each grid row
(lateral strip) is integrated from its own leading edge, so non-elliptic patches work;
a, b are the patch semi-axes (the half extents of the contact for a grid result).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..backend import ensure_initialized, serial_loops_for
from .coefficients import creepage_coefficients
from .exact import build_result
from .problem import Creepage, PatchGrid, TangentialResult, TangentialSettings


def flexibilities(a: float, b: float, settings: TangentialSettings) -> tuple[float, float, float]:
    """Kalker's L1, L2, L3 [m/Pa] for semi-axes a, b [m] and the settings' G, ν."""
    c = creepage_coefficients(a, b, settings.poisson_ratio)
    g = settings.shear_modulus
    return (
        8.0 * a / (3.0 * c.c11 * g),
        8.0 * a / (3.0 * c.c22 * g),
        math.pi * a * math.sqrt(a / b) / (4.0 * c.c23 * g),
    )


def weighted_flexibility(creepage: Creepage, a: float, b: float, flex: tuple[float, float, float]) -> float:
    """Kalker's single flexibility (1982) weighted by the creepages [m/Pa] (L1 if all are 0)."""
    c = math.sqrt(a * b)
    norm = math.sqrt(creepage.xi**2 + creepage.eta**2 + (c * creepage.phi) ** 2)
    if norm == 0.0:
        return flex[0]
    return (abs(creepage.xi) * flex[0] + abs(creepage.eta) * flex[1] + abs(creepage.phi) * c * flex[2]) / norm


def solve_fastsim(patch: PatchGrid, creepage: Creepage, friction: float, settings: TangentialSettings) -> TangentialResult:
    """FASTSIM on the patch grid; the slip is reported with the weighted single flexibility."""
    from ..kernels import tangential as kern

    start = time.perf_counter()
    ensure_initialized()
    a, b = patch.semi_axes
    flex = flexibilities(a, b, settings)
    single = weighted_flexibility(creepage, a, b, flex)
    l1, l2, l3 = (single, single, single) if settings.flexibility == "one" else flex
    ny, nx = patch.pressure.shape
    xs, ys = patch.x[None, :], patch.y[:, None]
    gx = np.ascontiguousarray(np.broadcast_to(creepage.xi / l1 - creepage.phi * ys / l3, (ny, nx)))
    # The spin part of ∂q_y/∂x varies along x: take it at the middle of each step (upstream
    # half cell) so the march integrates it to second order.
    dx = patch.cell[0]
    gy = np.ascontiguousarray(np.broadcast_to(creepage.eta / l2 + creepage.phi * (xs + 0.5 * dx) / l3, (ny, nx)))
    bound = np.ascontiguousarray(friction * patch.pressure, dtype=np.float64)
    qx, qy, sx, sy = (np.zeros((ny, nx)) for _ in range(4))
    kern.fastsim_rows(gx, gy, bound, dx, single, qx, qy, sx, sy, serial_loops_for(ny * nx))
    return build_result(
        "fastsim", patch, creepage, friction, (qx, qy), (sx, sy), 1, 0.0, True, time.perf_counter() - start
    )
