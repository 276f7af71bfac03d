"""Nested iteration for the steady-rolling Newton solver: coarse grids give the start.

The Newton solver (:mod:`.newton`) spends most of its steps finding the slip zone. Solving
the same problem first on a grid of 2 × 2 cells (recursively) and starting the fine
Newton iteration from the coarse traction, copied onto the four fine cells and projected
on the fine friction disks, leaves the fine grid only the corrections near the zone
boundaries ("nested iteration", Hackbusch, *Multi-grid methods and applications*, 1985,
§5.1). The coarse patch: the pressure averaged over each 2 × 2 block (a block is in contact
where any of its cells is), with at least one empty coarse cell on every side.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..backend import serial_loops_for
from .newton import rigid_slip_fields, solve_newton
from .problem import Creepage, PatchGrid, TangentialSettings

#: Coarse solves stop at this relative residual: the start needs no more (measured on the
#: 128² Hertz circle, ξ = 1e-3, φ = 2/m, μ = 0.3: 5 fine steps with 1e-3 and with 1e-6).
COARSE_TOLERANCE = 1e-3
#: Levels are added while the coarse contact stays at least this many cells long and wide.
MIN_COARSE_CELLS = 16


def coarsen(patch: PatchGrid) -> tuple[PatchGrid, tuple[int, int]]:
    """The 2 × 2 coarse patch and the (rows, columns) of zero cells added in front."""
    ny, nx = patch.pressure.shape
    dx, dy = patch.cell
    front = (1, 1)  # with the fine margin: two empty fine cells, one empty coarse cell
    pad_y = front[0] + ny + (1 + (front[0] + ny + 1) % 2)
    pad_x = front[1] + nx + (1 + (front[1] + nx + 1) % 2)
    p = np.zeros((pad_y, pad_x))
    p[front[0] : front[0] + ny, front[1] : front[1] + nx] = patch.pressure
    coarse = p.reshape(pad_y // 2, 2, pad_x // 2, 2).mean(axis=(1, 3))
    x = patch.x[0] + dx * (np.arange(pad_x // 2) * 2 - front[1] + 0.5)
    y = patch.y[0] + dy * (np.arange(pad_y // 2) * 2 - front[0] + 0.5)
    return PatchGrid(x, y, coarse, patch.semi_axes), front


def prolong(qc: np.ndarray, front: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
    """Fine field of shape (ny, nx): each fine cell takes the value of its coarse block."""
    ny, nx = shape
    rows = (np.arange(ny) + front[0]) // 2
    cols = (np.arange(nx) + front[1]) // 2
    return np.ascontiguousarray(qc[np.ix_(rows, cols)])


def contact_extent(patch: PatchGrid) -> int:
    """The smaller of the contact's lengths in cells along x and y."""
    inside = patch.pressure > 0
    return int(min(inside.any(axis=0).sum(), inside.any(axis=1).sum()))


def solve_nested(patch: PatchGrid, creepage: Creepage, friction: float, settings: TangentialSettings,
                 kern, levels: int) -> tuple[np.ndarray, np.ndarray, int, float, bool, int]:
    """:func:`.newton.solve_newton` on ``patch`` started from ``levels`` coarser solves.

    Returns the fine solve's (q_x, q_y, steps, residual, converged, products).
    """
    start = None
    if levels > 0:
        coarse, front = coarsen(patch)
        cx, cy, *_ = solve_nested(coarse, creepage, friction,
                                  _coarse_settings(settings), kern, levels - 1)
        bound = np.ascontiguousarray(friction * patch.pressure, dtype=np.float64)
        qx, qy = prolong(cx, front, patch.pressure.shape), prolong(cy, front, patch.pressure.shape)
        kern.project_disks(qx, qy, bound, serial_loops_for(bound.size))
        start = (qx, qy)
    wx, wy = rigid_slip_fields(patch, creepage, settings.slip_point, kern)
    return solve_newton(patch, wx, wy, friction, settings, kern, start)


def automatic_levels(patch: PatchGrid) -> int:
    """Levels while the coarsest contact keeps >= MIN_COARSE_CELLS cells along x and y."""
    levels, extent = 0, contact_extent(patch)
    while extent // 2 >= MIN_COARSE_CELLS:
        levels += 1
        extent //= 2
    return levels


def _coarse_settings(settings: TangentialSettings) -> TangentialSettings:
    return replace(settings, tolerance=max(settings.tolerance, COARSE_TOLERANCE))
