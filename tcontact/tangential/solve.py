"""One entry point for the tangential problem: ``solve_tangential(normal_result, ...)``."""

from __future__ import annotations

import math

from ..errors import InvalidInputError
from ..results import ContactResult
from .exact import solve_exact
from .fastsim import solve_fastsim
from .problem import Creepage, TangentialResult, TangentialSettings, patch_grid

TANGENTIAL_METHODS = ("exact", "fastsim")


def solve_tangential(
    normal_result: ContactResult,
    creepage: Creepage | tuple[float, float, float] = (0.0, 0.0, 0.0),
    friction: float = 0.3,
    method: str = "exact",
    settings: TangentialSettings | None = None,
) -> TangentialResult:
    """Creep forces, traction and slip of the patch of ``normal_result``.

    Args:
        normal_result: any normal result with a pressure field (grid, strip, KP) or Hertz
            (sampled on an ellipse grid with ``settings.cells_per_semi_axis`` cells).
        creepage: (ξ [-], η [-], φ [1/m]) or a :class:`Creepage`.
        friction: Coulomb coefficient μ > 0 [-].
        method: "exact" (Kalker's exact steady rolling) or "fastsim".
        settings: :class:`TangentialSettings` (material G, ν; solver controls).
    """
    if method not in TANGENTIAL_METHODS:
        raise InvalidInputError(f"unknown tangential method {method!r}; available: {', '.join(TANGENTIAL_METHODS)}")
    if not (isinstance(friction, (int, float)) and math.isfinite(friction) and friction > 0.0):
        raise InvalidInputError(f"friction coefficient μ = {friction!r} must be a finite number > 0")
    settings = settings or TangentialSettings()
    if not isinstance(creepage, Creepage):
        creepage = Creepage(*(float(c) for c in creepage))
    patch = patch_grid(normal_result, settings.cells_per_semi_axis)
    solver = solve_exact if method == "exact" else solve_fastsim
    return solver(patch, creepage, float(friction), settings)
