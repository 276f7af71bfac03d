"""The Polonsky–Keer constrained conjugate gradient on one grid, as a solver state with a ``step()``.

Polonsky & Keer, "A numerical method for solving rough contact problems based on the
multi-level multi-summation and conjugate gradient techniques", Wear 231 (1999) 206–219:
conjugate directions on the contact set {p > 0}, projection p >= 0, re-entry of overlapping
points, and (under load control) a load constraint kept exact by removing the mean of the
gap on the contact set and rescaling the pressure. With the FFT preconditioner the search
direction is built from z = P C⁻¹ P g (P: restriction to the contact set and, under load
control, removal of the mean; C⁻¹ ≈ K⁻¹ the inverse of T. Chan's optimal circulant of the
influence matrix, ``DCFFTConvolution.apply_inverse``) instead of g; β = (z·g)/(z_old·g_old),
τ = (g·t)/(t·Kt).

All element-wise and reduction work runs in Taichi kernels (``tcontact.kernels.projection``);
the transforms in :class:`tcontact.halfspace.convolution.DCFFTConvolution`. One iteration is
3 kernel launches, 4 where u = K p is transformed afresh (each kernel also adds up its own
sums and computes the scalars from them, stored in the last row of ``sums``: the shift, β,
τ, the rescale factor), and 2 transform pairs in the search precision (C⁻¹ g of the
preconditioner, on the unpadded circulant grid of about ny × nx points, and K t for the step
on the zero-padded grid of about 2ny × 2nx; float32 under the default "fft32"), plus a third,
K δ in the same precision, after an iteration in which a point left or entered the contact set (δ: the
departure of those points from the plain step p − τ t). The displacement u = K p itself is
updated in place, u = s·(u − τ K t + K δ), and transformed afresh in float64 only at the
start, every ``REFRESH_EVERY`` iterations and at the end, so the gap, the residual and every
sum are float64 and the fixed point is that of the float64 operator; only the search
direction t is stored in the search precision (the input of K t: p and u then move along the
same t). Two pairs per iteration is the floor of preconditioned CG with this projection: the
contact-set mask between C⁻¹ and K keeps the two products from sharing a transform. Fields
are arrays of shape (ny, nx) indexed [iy, ix]; h and u in m, p and t in Pa. The state keeps
the float64 ones as views of one stacked array (``projection.N_FIELDS``, ny, nx), so that
each kernel launch takes one array for all of
them (fewer launch arguments: less of Taichi's per-argument cost, which dominates small grids),
and binds the kernels to those arrays once per solve (``projection.SolverKernels``: on the
CPU each launch then sets only the arguments that change in one reused launch context,
skipping Taichi's generic argument handling; see ``tcontact.kernels.launch``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .. import backend
from ..halfspace.convolution import DCFFTConvolution
from ..kernels import projection

#: Progress callback: (iteration, relative change, contact cells, relative force error).
IterationCallback = Callable[[int, float, int, float], None]

#: A full u = K p at least every this many iterations bounds the round-off of the in-place update.
REFRESH_EVERY = 8


@dataclass
class Outcome:
    """What one constrained-CG solve ends with: pressure [Pa] and deformed gap [m], (ny, nx)."""

    pressure: np.ndarray
    gap: np.ndarray
    approach: float
    iterations: int
    residual: float
    converged: bool
    residual_history: list = field(default_factory=list)
    active_history: list = field(default_factory=list)
    force_error_history: list = field(default_factory=list)


def hertz_shaped_start(h: np.ndarray, cell_area: float, e_star: float, *, load: float | None = None,
                       approach: float | None = None) -> np.ndarray | None:
    """A start (ny, nx) [Pa] of the shape of Hertz's pressure on the gap h [m], for ``load`` [N] or ``approach`` [m].

    For a Hertz contact (Johnson, Contact Mechanics, 1985, §4.2) the contact area is where the
    separation h, measured from its minimum, is below half the approach, h < δ/2 (a² = R δ and
    h(a) = a²/(2R)); the pressure there is p₀ √(1 − r²/a²) = c √(δ/2 − h) with
    c = 2√2 E* / (π √R) (p₀ = 2 a E* / (π R)); the load is P = (4/3) E* √R δ^{3/2}; and the
    area below a level d is A(d) = 2π R d. This start takes R from the area below the level of
    this gap, R = A(d) / (2π d):

    - under approach control d = (δ − min h)/2, and the start is c √(d − h)₊ (None where the
      approach does not reach the gap: no overlap to shape it);
    - under load control the load relation becomes d √A(d) = 3 P √(2π) / (2^{7/2} E*), whose
      left side grows with d: d is the first level where it reaches the right side (at least
      four cells' level, so that the start is no spike), and c carries the load.

    On a Hertzian gap it is close to the solution; on any gap it is positive where the rigid
    overlap is deepest, which is where the solution carries most of its load. Measured on the
    grid solves of the 210-case Manchester A-2.2 study at 0.2 mm cells (benchmarks/RESULTS.md):
    its 452 load-controlled solves take 5629 iterations against 7458 from a uniform start over
    the whole grid (none more), the pressures within 4.1e-8 p_max of those.
    """
    rel = h - h.min()
    if approach is not None:
        d = 0.5 * (approach - float(h.min()))
        if not d > 0.0:
            return None
        area = cell_area * max(int(np.count_nonzero(rel < d)), 1)
        c = 2.0 * math.sqrt(2.0) * e_star / (math.pi * math.sqrt(area / (2.0 * math.pi * d)))
        return c * np.sqrt(np.clip(d - rel, 0.0, None))
    # d·√A at d = levels[k] where A = (k + 1) cells; the first level reaching the target.
    levels = np.sort(rel.ravel())
    target = 3.0 * load * math.sqrt(2.0 * math.pi) / (2.0**3.5 * e_star)
    reached = levels * np.sqrt(cell_area * np.arange(1, levels.size + 1))
    k = int(np.searchsorted(reached, target))
    if k < levels.size:
        # Between levels k − 1 and k the area is k cells: d √(k·cell) = target.
        d = target / math.sqrt(cell_area * max(k, 1))
        d = min(max(d, levels[k - 1] if k > 0 else 0.0), levels[k])
    else:  # the whole grid below the level: d from the whole grid's area
        d = target / math.sqrt(cell_area * levels.size)
    d = max(d, levels[min(3, levels.size - 1)])
    p = np.sqrt(np.clip(d - rel, 0.0, None))
    if not p.any():  # a grid of equal gaps
        p[...] = 1.0
    return p * (load / (p.sum() * cell_area))


def initial_pressure(
    h: np.ndarray, cell_area: float, e_star: float, load: float | None, approach: float | None,
    p_init: np.ndarray | None,
) -> np.ndarray:
    """A positive start (ny, nx) [Pa]: ``p_init`` (rescaled to the load), else Hertz-shaped (:func:`hertz_shaped_start`)."""
    if p_init is not None and p_init.sum() > 0.0:
        p = np.array(p_init, dtype=np.float64, order="C")
        if load is not None:
            p *= load / (p.sum() * cell_area)
        return p
    if load is not None:
        return hertz_shaped_start(h, cell_area, e_star, load=load)
    p = hertz_shaped_start(h, cell_area, e_star, approach=approach)
    if p is None or not p.any():
        # The approach does not reach the gap: one cell at its minimum (the solve then finds no contact).
        p = np.zeros(h.shape)
        p.flat[np.argmin(h)] = e_star * approach / math.sqrt(cell_area)
    return p


class ConstrainedCG:
    """State of the constrained CG: the fields, the scalars carried between iterations, the record.

    ``step()`` does one iteration and returns True when the solve has ended (converged or
    stalled); ``outcome()`` computes the final deformed gap and returns the result.

    ``search_dtype`` is the precision of the transforms that only steer the search (C⁻¹ g of
    the preconditioner, K t for the step length, K δ of the clipped and re-entered points);
    u = K p is computed in float64 at the start, every ``REFRESH_EVERY`` iterations and at the
    end, and every field and sum stays float64.
    """

    def __init__(
        self, h: np.ndarray, conv: DCFFTConvolution, cell_area: float, e_star: float, *,
        load: float | None = None, approach: float | None = None, tol: float = 1e-8,
        precondition: bool = True, search_dtype: type = np.float64, p_init: np.ndarray | None = None,
        serial: bool | None = None,
    ):
        shape = h.shape
        self.conv, self.cell_area = conv, cell_area
        self.load, self.approach, self.tol = load, approach, tol
        self.load_control = load is not None
        self.precondition = precondition
        #: Every float64 field, (N_FIELDS, ny, nx), slots named in ``projection``; the names
        #: below are C-contiguous (ny, nx) views of it.
        self.fields = np.zeros((projection.N_FIELDS, *shape))
        self.p = self.fields[projection.P]
        self.h = self.fields[projection.UNDEFORMED_GAP]
        self.u = self.fields[projection.DISPLACEMENT]
        self.g = self.fields[projection.GAP]
        self.h[...] = h
        self.p[...] = initial_pressure(h, cell_area, e_star, load, approach, p_init)
        # The input buffer of two search transforms, in their precision: the masked gap, then
        # the departure δ of the projection (see step).
        self.work = np.empty(shape, dtype=search_dtype)
        # The search direction t, in the same precision: the input of K t, and the direction
        # both p and u move along.
        self.t = np.zeros(shape, dtype=search_dtype)
        # Row partial sums (ny rows) and, in the last row, the scalars the kernels reduce them to
        # in a fixed order and use (columns named in kernels.projection).
        self.sums = np.zeros((shape[0] + 1, projection.N_SCALARS))
        self.scalars = self.sums[-1]
        self.scalars[projection.LOAD_CONTROL] = 1.0 if self.load_control else 0.0
        self.scalars[projection.G_OLD] = 1.0
        self.scalars[projection.LOAD] = load if self.load_control else 0.0
        self.scalars[projection.CELL_AREA] = cell_area
        # Serial kernel loops where the parallel-for machinery costs more than the loop
        # (``serial`` None: the backend's policy for this size).
        self.serial = backend.serial_loops_for(h.size) if serial is None else bool(serial)
        # The kernels bound to these arrays for the whole solve: each launch sets only what changes.
        self.kernels = projection.SolverKernels(self.fields, self.work, self.t, self.sums, self.serial)
        self.offset = 0.0 if self.load_control else float(approach)
        # True when u, the gap (stored unshifted, its SHIFT in the scalars) and its masked copy in
        # ``work`` are current (computed in place by the previous iteration), else the next
        # iteration computes u = K p.
        self.gap_current = False
        self.since_refresh = 0
        self.iteration = 0
        self.residual = math.inf
        self.converged = False
        self.residual_history: list[float] = []
        self.active_history: list[int] = []
        self.force_error_history: list[float] = []

    @property
    def gap_sums(self) -> tuple[float, float] | None:
        """(Σ_c g, |c|) of g = u + h − offset before its shift when u and g are current, else None."""
        if not self.gap_current:
            return None
        return float(self.scalars[projection.RAW_SUM_G]), float(self.scalars[projection.N_CONTACT])

    def _gap_on_contact(self) -> bool:
        """Centre g = K p + h − offset on the contact set (load control) and mask it into ``work``; False if |c| = 0."""
        if not self.gap_current:
            padded = self.conv.padded_product(self.p)
            self.kernels.gap_mask_from_padded(padded, self.conv.scale, self.offset)
            self.since_refresh = 0
        return self.scalars[projection.N_CONTACT] > 0.0

    def _direction(self) -> None:
        """Update the search direction t in place; the kernel computes β and G_NORM.

        With the preconditioner z = P(C⁻¹ P g − mean) enters t = z + β t directly; its norm
        Σ_c z·g = Σ_c (C⁻¹Pg)·g − shift·Σ_c g follows from the sums of the same pass.
        """
        if self.precondition:
            padded = self.conv.padded_product(self.work, inverse=True)
            self.kernels.direction_from_padded(padded, 1.0 / self.conv.scale)
        else:
            self.kernels.update_direction()

    def _rescale(self, k_direction: np.ndarray) -> tuple[float, float] | None:
        """Store the stepped p rescaled to the load, move u and g; return (force error, change) or None if the force vanished.

        ``k_direction``: the padded product K t of this step (``padded_product``, unscaled).
        """
        sum_p, n_overlap, n_active, n_clipped = self.scalars[projection.SUM_P:projection.N_CLIPPED + 1].tolist()
        force = sum_p * self.cell_area
        if force <= 0.0:
            # The stepped pressure stored as it is (SCALE is 1 where Σ p <= 0), u and g left alone.
            self.kernels.rescale_and_mask(0, k_direction, self.conv.scale, self.work, 0.0, self.offset)
            return None
        force_error = (force - self.load) / self.load if self.load_control else 0.0
        # p = scale·(p − τ t + δ) with δ nonzero only where a point was clipped or re-entered,
        # so u = scale·(u − τ K t + K δ) follows without the transform of u = K p (K δ in the
        # search precision: δ is a small part of p); a full u = K p every REFRESH_EVERY
        # iterations bounds the round-off of the updates. The scale is the kernel's SCALE.
        self.since_refresh += 1
        # ``correction`` is read only with move_u = 2; otherwise ``work`` (same dtype: one compiled instance) stands in.
        move_u, correction, weight = 0, self.work, 0.0
        if self.since_refresh < REFRESH_EVERY:
            move_u = 1
            if n_overlap + n_clipped > 0.0:
                move_u, correction, weight = 2, self.conv.padded_product(self.work), self.conv.scale
        self.kernels.rescale_and_mask(move_u, k_direction, self.conv.scale, correction, weight, self.offset)
        change, total = self.scalars[projection.CHANGE:projection.TOTAL + 1].tolist()
        self.gap_current = move_u > 0
        self.active_history.append(int(n_active))
        return force_error, change / total if total > 0 else math.inf

    def step(self) -> bool:
        """One iteration; True when the solve has ended (see ``converged``)."""
        self.iteration += 1
        if not self._gap_on_contact():
            return True
        self._direction()
        k_direction = self.conv.padded_product(self.t)
        self.kernels.step_and_project(k_direction, self.conv.scale)
        if not self.scalars[projection.DENOMINATOR] > 0.0:
            # t vanished on the contact set: the iterate is stationary (p is as it was).
            self.converged = bool(self.scalars[projection.G_NORM] <= 0.0)
            self.residual = 0.0 if self.converged else self.residual
            return True
        updated = self._rescale(k_direction)
        if updated is None:
            return True
        force_error, self.residual = updated
        self.residual_history.append(self.residual)
        self.force_error_history.append(force_error)
        self.converged = bool(self.residual < self.tol)
        return self.converged

    def outcome(self) -> Outcome:
        """Final deformed gap (ny, nx) [m] for the final pressure (u = K p in float64), and the record."""
        padded = self.conv.padded_product(self.p)
        # The gap u + h (the kernel of every refresh, so no other compiled instance; the field is
        # stored unshifted): its contact-set mean is the approach under load control.
        self.kernels.gap_mask_from_padded(padded, self.conv.scale, 0.0)
        sum_g, n_contact = self.scalars[[projection.RAW_SUM_G, projection.N_CONTACT]].tolist()
        if self.load_control:
            final_approach = sum_g / n_contact if n_contact else math.nan
        else:
            final_approach = float(self.approach)
        self.g -= final_approach
        # Copies, so that a kept result does not hold the whole stack of fields alive.
        return Outcome(
            self.p.copy(), self.g.copy(), final_approach, self.iteration, self.residual, self.converged,
            self.residual_history, self.active_history, self.force_error_history,
        )


def solve_constrained(
    h: np.ndarray, conv: DCFFTConvolution, cell_area: float, e_star: float, *,
    load: float | None = None, approach: float | None = None, tol: float = 1e-8, max_iter: int = 2000,
    callback: IterationCallback | None = None, precondition: bool = True, search_dtype: type = np.float64,
    p_init: np.ndarray | None = None, serial: bool | None = None,
) -> Outcome:
    """Iterate :class:`ConstrainedCG` from gap h (ny, nx) [m] until converged, stalled or ``max_iter``.

    Exactly one of ``load`` [N] and ``approach`` [m]; ``cell_area`` [m²], ``e_star`` [Pa].
    ``search_dtype``: precision of the transforms that steer the search (np.float32 about
    halves their cost; u = K p, the residual and every sum stay float64; see :class:`ConstrainedCG`).
    ``serial``: run the kernel loops serially (True) or in parallel (False); None: the
    backend's policy for the grid size (:func:`tcontact.backend.serial_loops_for`).
    """
    state = ConstrainedCG(
        h, conv, cell_area, e_star, load=load, approach=approach, tol=tol, precondition=precondition,
        search_dtype=search_dtype, p_init=p_init, serial=serial,
    )
    while state.iteration < max_iter:
        done = state.step()
        if callback is not None and len(state.residual_history) == state.iteration:
            callback(state.iteration, state.residual, state.active_history[-1], state.force_error_history[-1])
        if done:
            break
    return state.outcome()


__all__ = [
    "REFRESH_EVERY", "ConstrainedCG", "IterationCallback", "Outcome", "hertz_shaped_start", "initial_pressure",
    "solve_constrained",
]
