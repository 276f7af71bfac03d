"""Total creep forces prescribed instead of the creepages: find ξ, η for given Fx, Fy.

Broyden's method (Broyden 1965, "good" update) on the residual F(ξ, η) − F_target, started
from the linear theory (Kalker's C11, C22, C23 on the patch semi-axes) and with the
Jacobian of the linear theory, −G a b [[C11, 0], [0, C22]]. Each iteration is one
tangential solve with the spin φ held fixed. The creep force saturates at μN, so a target
with |F| >= μN has no solution and is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError, NotConvergedError
from ..results import ContactResult
from .coefficients import creepage_coefficients
from .problem import Creepage, TangentialResult, TangentialSettings, patch_grid
from .solve import solve_tangential


@dataclass(frozen=True)
class ForceControlResult:
    """The tangential result at the creepages found, and the iteration record.

    Attributes: result (its ``creepage`` holds the ξ, η found); iterations (tangential
    solves); force_error: final |F − F_target| [N]; converged.
    """

    result: TangentialResult
    iterations: int
    force_error: float
    converged: bool


def solve_for_forces(
    normal: ContactResult,
    forces: tuple[float, float],
    spin: float = 0.0,
    friction: float = 0.3,
    method: str = "exact",
    settings: TangentialSettings | None = None,
    tolerance: float = 1e-4,
    max_iterations: int = 30,
) -> ForceControlResult:
    """Creepages (ξ, η) for prescribed creep forces (Fx, Fy) [N] at spin φ [1/m].

    Stops when |F − F_target| < tolerance·μN; ``iterations`` counts the tangential solves. Raises :class:`NotConvergedError` (with the
    last :class:`ForceControlResult`) when ``max_iterations`` solves do not get there.
    """
    settings = settings or TangentialSettings()
    target = np.asarray(forces, dtype=float)
    patch = patch_grid(normal, settings.cells_per_semi_axis)
    n_force = float(patch.pressure.sum() * patch.cell[0] * patch.cell[1])
    limit = friction * n_force
    if not np.all(np.isfinite(target)) or math.hypot(*target) >= limit:
        raise InvalidInputError(
            f"prescribed creep force |F| = {math.hypot(*target):.6g} N must be below μN = {limit:.6g} N"
        )
    a, b = patch.semi_axes
    c = creepage_coefficients(a, b, settings.poisson_ratio)
    scale = settings.shear_modulus * a * b
    jac = -scale * np.array([[c.c11, 0.0], [0.0, c.c22]])
    # Linear theory, with the spin's lateral force moved to the right-hand side.
    x = np.linalg.solve(jac, target + np.array([0.0, scale * math.sqrt(a * b) * c.c23 * spin]))

    solves = [0]

    def evaluate(v):
        solves[0] += 1
        r = solve_tangential(normal, Creepage(float(v[0]), float(v[1]), spin), friction, method, settings)
        return r, np.array([r.fx, r.fy]) - target

    result, res = evaluate(x)
    for _ in range(max_iterations):
        error = float(np.linalg.norm(res))
        if error < tolerance * limit:
            return ForceControlResult(result, solves[0], error, True)
        step = -np.linalg.solve(jac, res)
        # Near saturation the force hardly grows with creepage: damp steps that overshoot.
        for _ in range(8):
            trial, trial_res = evaluate(x + step)
            if np.linalg.norm(trial_res) < error or not np.all(np.isfinite(trial_res)):
                break
            step *= 0.5
        jac = jac + np.outer(trial_res - res - jac @ step, step) / float(step @ step)
        x, result, res = x + step, trial, trial_res
    final = ForceControlResult(result, solves[0], float(np.linalg.norm(res)), False)
    raise NotConvergedError(f"creep forces not reached in {max_iterations} Broyden steps ({solves[0]} solves)", final)
