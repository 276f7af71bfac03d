"""Kalker's exact theory of steady rolling on the patch grid, FFT-accelerated.

Discretisation (Kalker 1990, ch. 2; CONTACT): piecewise-constant traction q on the cells,
u = A q with Cerruti's coefficients, steady slip s = w − ∂u/∂x with the upwind difference
(u[ix + 1] − u[ix])/δx (the upstream cell is at larger x, see :mod:`.problem`).

Method. Steady rolling is the steady state of Kalker's transient rolling with the step
δq = δx: one step moves the material by one cell, and the traction of the step solves the
*shift* problem — with b = u_prev(x + δq) − δq·w (the displacement the material had one step
earlier, less the rigid slip of the step), adhesion means A q = b and slip q = −μp·S/|S| with
S = A q − b. That is the optimality condition of the convex problem

    minimise ½ qᵀ A q − bᵀ q   subject to |q_I| <= μ p_I on every cell,

(Kalker's shift problem; A is symmetric positive definite), which an accelerated projected
gradient method (FISTA, Beck & Teboulle 2009, with O'Donoghue–Candès gradient restart)
solves with one FFT convolution per iteration and an exact projection on each friction disk.
At a steady state the map "shift + projected-gradient iterations" has the steady solution
as its fixed point, so a few warm-started inner iterations per step suffice: the outer loop
stops when one step changes q by less than the tolerance (relative). The transient lasts
about one passage of the material through the patch (≈ nx steps), so the work is
O(nx · inner · N log N). A projected Gauss–Seidel (Kalker's own) needs the full influence
matrix row per cell (O(N²) per sweep); a pointwise projected Jacobi with FFT diverges for
this non-symmetric, non-diagonally-dominant operator — hence this choice.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..backend import ensure_initialized
from .elastic import TangentialOperator
from .problem import Creepage, PatchGrid, TangentialResult, TangentialSettings


class AndersonMixer:
    """Anderson acceleration (type II; Walker & Ni, SIAM J. Numer. Anal. 49, 2011) of x ← T(x).

    ``mix(x, T(x))`` returns the next iterate: T(x) corrected by the least-squares
    combination of the last ``memory`` residual differences; memory 0 returns T(x).
    """

    def __init__(self, memory: int):
        self.memory = int(memory)
        self.residuals: list[np.ndarray] = []
        self.images: list[np.ndarray] = []

    def mix(self, x: np.ndarray, image: np.ndarray) -> np.ndarray:
        if self.memory == 0:
            return image
        f = image - x
        self.residuals.append(f)
        self.images.append(image)
        if len(self.residuals) > self.memory + 1:
            self.residuals.pop(0)
            self.images.pop(0)
        if len(self.residuals) < 2:
            return image
        df = np.diff(np.stack(self.residuals, axis=1), axis=1)
        dg = np.diff(np.stack(self.images, axis=1), axis=1)
        gamma = np.linalg.lstsq(df, f, rcond=None)[0]
        return image - dg @ gamma


def _inner_solve(op, state: dict, u0: tuple[np.ndarray, np.ndarray], step: float, iterations: int, kern) -> None:
    """FISTA iterations on the shift problem, warm-started at state['qx'], state['qy'].

    The restart test of an iteration takes effect in the next one (one kernel per iteration).
    """
    qx, qy, yx, yy = state["qx"], state["qy"], state["yx"], state["yy"]
    yx[...] = qx
    yy[...] = qy
    partial = state["partial"]
    t = 1.0
    ux, uy = u0
    for k in range(iterations):
        if k > 0:
            ux, uy = op.apply(yx, yy)
        t_next = 0.5 * (1.0 + math.sqrt(1.0 + 4.0 * t * t))
        kern.projected_step(yx, yy, ux, uy, state["bx"], state["by"], state["bound"], step, (t - 1.0) / t_next, qx, qy, partial)
        t = 1.0 if partial[:, 2].sum() > 0.0 else t_next


def solve_exact(
    patch: PatchGrid, creepage: Creepage, friction: float, settings: TangentialSettings, kernels=None
) -> TangentialResult:
    """Steady rolling by Kalker's exact theory on ``patch`` (see the module docstring).

    ``kernels``: a module-like object with the grid steps of :mod:`tcontact.kernels.tangential`
    (default); the benchmark passes a plain numpy implementation of the same steps.
    """
    if kernels is None:
        from ..kernels import tangential as kernels
    kern = kernels

    start = time.perf_counter()
    ensure_initialized()
    ny, nx = patch.pressure.shape
    dx, dy = patch.cell
    op = TangentialOperator((ny, nx), (dx, dy), settings.shear_modulus, settings.poisson_ratio, settings.workers)
    step = 1.0 / op.max_eigenvalue
    zeros = [np.zeros((ny, nx)) for _ in range(8)]
    state = dict(zip(("qx", "qy", "yx", "yy", "bx", "by", "wx", "wy"), zeros))
    state["bound"] = np.ascontiguousarray(friction * patch.pressure, dtype=np.float64)
    state["partial"] = np.zeros((ny, 4))
    kern.rigid_slip(patch.x, patch.y, creepage.xi, creepage.eta, creepage.phi, state["wx"], state["wy"])
    change, converged, steps = 0.0, False, 0
    mixer = AndersonMixer(settings.anderson_memory)
    for number in range(1, settings.max_steps + 1):
        steps = number
        ux, uy = op.apply(state["qx"], state["qy"])
        kern.shift_target(ux, uy, state["wx"], state["wy"], dx, state["bound"], state["bx"], state["by"])
        before = np.concatenate((state["qx"].ravel(), state["qy"].ravel()))
        _inner_solve(op, state, (ux, uy), step, settings.inner_iterations, kern)
        after = np.concatenate((state["qx"].ravel(), state["qy"].ravel()))
        norm = float(np.linalg.norm(after))
        change = float(np.linalg.norm(after - before)) / norm if norm > 0.0 else 0.0
        if change < settings.tolerance:
            converged = True
            break
        mixed = mixer.mix(before, after)
        state["qx"][...] = mixed[: ny * nx].reshape(ny, nx)
        state["qy"][...] = mixed[ny * nx :].reshape(ny, nx)
        kern.project_disks(state["qx"], state["qy"], state["bound"])
    ux, uy = op.apply(state["qx"], state["qy"])
    sx, sy = np.zeros((ny, nx)), np.zeros((ny, nx))
    kern.steady_slip(ux, uy, state["wx"], state["wy"], dx, state["bound"], sx, sy)
    return build_result(
        "exact", patch, creepage, friction, (state["qx"], state["qy"]), (sx, sy),
        steps, change, converged, time.perf_counter() - start,
    )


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
