"""The strip method of the paper (Lack & Gerlici, after Johnson and Le The Hung).

The potential contact is cut into M strips across y (lateral), strip k centred at y_k with
half-width w_k. In strip k the pressure is semi-elliptic in x about the strip's gap minimum
x_k and constant in y over the strip::

    p(x, y) = p_k · √(1 − ((x − x_k)/c_k)²)      |x − x_k| <= c_k, |y − y_k| <= w_k.

Unknowns: the amplitudes p_k, the half-lengths c_k and the approach δ. Equations: the
deformed gap h(x, y) − δ + u(x, y) vanishes at each strip's centre (x_k, y_k) and (mean of
both sides) at its edges (x_k ± c_k, y_k), where u is the full 3D Boussinesq displacement
of all strips (the paper's eq. 9); and the load Σ_k (π/2)·p_k·c_k·2w_k = Q. The paper states
the strip pressure and the contact condition but not which points collocate it; the centre
and edge points above are our reading. Johnson, *Contact Mechanics* (1985), §5.9 gives the
idea of slender strips, Knothe & Le The Hung (Comp. & Struct. 10(6), 1984, as cited by
Piotrowski & Kik 2008) the semi-elliptic strip pressure for non-elliptic wheel/rail
patches. The strip influence integrals, the strip layout and the gap along strip lines are
shared with Kik–Piotrowski (:mod:`tcontact.normal.strips`).

The 2M + 1 equations of one layout are solved by damped Newton (:class:`_Newton`, one
:meth:`~_Newton.step` per iteration). The ends of every patch in y are found, not imposed by
the strip grid: after each Newton solve the line load q_k = p_k·c_k of the three outermost
strips is extrapolated quadratically to zero (exact for an ellipse, where q ∝ 1 − y²/b²) and
the strips are laid anew over the new extent, until the ends stop moving. The start comes
from the Kik–Piotrowski estimate (:mod:`tcontact.normal.kik_piotrowski`), which also finds
the patches.

Limits: one pressure interval in x per strip (a patch must be convex in x, line by line);
patches separated only in x are not resolved. All SI: m, N, Pa.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError, NoContactError, NotConvergedError, require_finite_positive
from ..gaps import Gap
from ..results import MEASURE_COLLOCATION, ContactResult, Convergence
from .kik_piotrowski import KPStart, kp_initial
from .strips import (
    StripInfluence,
    StripLayout,
    StripSet,
    eval_gap,
    gap_slope_x,
    gap_window,
    lay_strips,
    strip_influence,
)


@dataclass(frozen=True)
class StripSettings:
    """How the strip method discretises and iterates.

    Attributes:
        strips: number of strips M over all patches (>= 3).
        tolerance: Newton stops when the largest scaled update or the scaled residual norm
            falls below it (residuals over the displacement scale Q/(L·E*), L the widest
            patch) [-].
        max_iterations: Newton iteration limit per layout.
        end_tolerance: the layout loop stops when no patch end moves by more than this
            fraction of the patch width [-].
        max_layouts: limit of the end-adjusting layout loop.
        margin: the gap window (search region) over the gap's own estimate [-].
        cells: cells along the longer side of the sampled pressure field.
    """

    strips: int = 31
    tolerance: float = 1e-8
    max_iterations: int = 60
    end_tolerance: float = 2e-4
    max_layouts: int = 40
    margin: float = 2.0
    cells: int = 96

    def __post_init__(self) -> None:
        if not isinstance(self.strips, (int, np.integer)) or isinstance(self.strips, bool) or self.strips < 3:
            raise InvalidInputError(f"strips = {self.strips!r} must be an integer >= 3")
        if self.strips > 2000:
            raise InvalidInputError(f"strips = {self.strips} is over the limit of 2000")
        require_finite_positive("tolerance", self.tolerance, "-")
        require_finite_positive("end tolerance", self.end_tolerance, "-")
        if self.max_iterations < 1 or self.max_layouts < 1:
            raise InvalidInputError("max_iterations and max_layouts must be >= 1")
        if self.margin < 1.0:
            raise InvalidInputError(f"margin = {self.margin} must be >= 1")


# --------------------------------------------------------------------------------------
# Newton on the collocation equations of one layout
# --------------------------------------------------------------------------------------


class _Collocation:
    """The 2M + 1 scaled collocation equations of one layout and their Jacobian.

    Rows: centre (M), edge (M), load (1); columns: p (scaled P), c (scaled L), δ (scaled D),
    with L the widest patch [m], P = Q/L² [Pa] and D = P·L/E* the displacement scale [m].
    Strips that opened (``active`` False) are held at p_k = 0 with c_k frozen at ``c_fixed``.
    """

    def __init__(self, gap: Gap, lay: StripLayout, e_star: float, load: float, scales: tuple[float, float], c):
        self.gap, self.lay, self.load = gap, lay, load
        self.M = M = lay.y.size
        self.L, self.P = scales
        self.D = self.P * self.L / e_star  # displacement scale [m]
        self.pie = math.pi * e_star
        # A gap symmetric in x about one x_c for all strips has u(x_c − c) = u(x_c + c): the
        # minus edges are then left out of the influence evaluation (a third of the work).
        probe = 0.5 * max(float(np.max(c)), 1e-300)
        L = self.L
        # (1e-9 relative: the numerically found minima x_c scatter at that level.)
        self.symmetric = bool(
            np.ptp(lay.x_c) <= 1e-9 * L
            and np.allclose(
                eval_gap(gap, lay.x_c + probe, lay.y), eval_gap(gap, lay.x_c - probe, lay.y), rtol=1e-9, atol=1e-12 * L
            )
        )
        self.n_sets = 2 if self.symmetric else 3
        self.yq = np.tile(lay.y, self.n_sets)
        # Strips whose half-length collapses while Newton runs have opened (a neck between
        # patches): they leave the system as p_k = 0 with c_k frozen (strips whose gap stays
        # open carry no pressure); the next layout splits the patch there.
        self.active = np.ones(M, dtype=bool)
        self.c_fixed = np.zeros(M)
        # Only interior strips may open this way; patch ends are the layout loop's business.
        self.interior = np.zeros(M, dtype=bool)
        for g in np.unique(lay.group):
            idx = np.flatnonzero(lay.group == g)
            self.interior[idx[2:-2]] = True

    def evaluate(self, p, c, d):
        """Scaled residuals (2M + 1,), the influence integrals and u at the query points."""
        lay, M = self.lay, self.M
        xq = np.concatenate((lay.x_c, lay.x_c + c, lay.x_c - c)[: self.n_sets])
        infl = strip_influence(xq, self.yq, lay.x_c, lay.y, lay.w, c)
        if self.symmetric:
            infl = StripInfluence(
                cos2=np.concatenate((infl.cos2, infl.cos2[M:])),
                sin2=np.concatenate((infl.sin2, infl.sin2[M:])),
                sin1=np.concatenate((infl.sin1, -infl.sin1[M:])),
            )
        u = infl.cos2 @ (p * c) / self.pie
        h_plus = eval_gap(self.gap, lay.x_c + c, lay.y)
        h_minus = h_plus if self.symmetric else eval_gap(self.gap, lay.x_c - c, lay.y)
        r_centre = lay.h_min - d + u[:M]
        r_edge = 0.5 * (h_plus + h_minus) - d + 0.5 * (u[M : 2 * M] + u[2 * M :])
        r_load = math.pi * float((p * c * lay.w).sum()) - self.load
        res = np.concatenate((r_centre / self.D, r_edge / self.D, [r_load / self.load]))
        off = np.flatnonzero(~self.active)
        res[off] = p[off] / self.P  # an opened strip: p_k = 0, c_k frozen
        res[M + off] = (c[off] - self.c_fixed[off]) / self.L
        return res, infl, u

    def jacobian(self, p, c, infl: StripInfluence) -> np.ndarray:
        """∂(scaled residuals)/∂(scaled unknowns), shape (2M + 1, 2M + 1)."""
        lay, M, pie, P, L, D = self.lay, self.M, self.pie, self.P, self.L, self.D
        J = np.zeros((2 * M + 1, 2 * M + 1))
        ux = -(infl.sin1 @ p) / pie  # ∂u/∂x at every query point
        slope_p = gap_slope_x(self.gap, lay.x_c + c, lay.y, c)
        slope_m = gap_slope_x(self.gap, lay.x_c - c, lay.y, c)
        J[:M, :M] = infl.cos2[:M] * c[None, :] / pie * P / D
        J[:M, M : 2 * M] = infl.sin2[:M] * p[None, :] / pie * L / D
        cos2_e = 0.5 * (infl.cos2[M : 2 * M] + infl.cos2[2 * M :])
        sin2_e = 0.5 * (infl.sin2[M : 2 * M] + infl.sin2[2 * M :])
        J[M : 2 * M, :M] = cos2_e * c[None, :] / pie * P / D
        J[M : 2 * M, M : 2 * M] = sin2_e * p[None, :] / pie * L / D
        own = 0.5 * (slope_p - slope_m) + 0.5 * (ux[M : 2 * M] - ux[2 * M :])
        J[M + np.arange(M), M + np.arange(M)] += own * L / D
        J[: 2 * M, 2 * M] = -1.0
        J[2 * M, :M] = math.pi * c * lay.w / self.load * P
        J[2 * M, M : 2 * M] = math.pi * p * lay.w / self.load * L
        off = np.flatnonzero(~self.active)
        J[off, :] = 0.0
        J[M + off, :] = 0.0
        J[off, off] = 1.0
        J[M + off, M + off] = 1.0
        return J


@dataclass
class _NewtonState:
    """The outcome of Newton on one layout: p, c shape (M,) [Pa, m], δ [m]."""

    p: np.ndarray
    c: np.ndarray
    approach: float
    iterations: int
    residual: float
    converged: bool
    history: list


class _Newton:
    """Damped Newton on one layout's collocation equations; :meth:`step` is one iteration."""

    def __init__(self, system: _Collocation, p, c, approach: float, tolerance: float):
        self.system, self.tolerance = system, tolerance
        self.p, self.c, self.approach = p, c, approach
        self.res, self.infl, _ = system.evaluate(p, c, approach)
        self.norm = float(np.linalg.norm(self.res))
        self.history: list = []
        self.iterations = 0
        self.stalled_from = 0

    def _line_search(self, step: np.ndarray) -> float:
        """Backtracking on the residual norm along ``step``; the state moves; returns λ."""
        M, sysm = self.system.M, self.system
        dp, dc, dd = step[:M] * sysm.P, step[M : 2 * M] * sysm.L, step[2 * M] * sysm.D
        # Keep every half-length positive: never shrink one by more than 80 % in a step.
        shrink = np.where(dc < 0, -0.8 * self.c / np.where(dc < 0, dc, -1.0), np.inf)
        lam = min(1.0, float(shrink.min()))
        while True:
            p_n, c_n, d_n = self.p + lam * dp, self.c + lam * dc, self.approach + lam * dd
            res_n, infl_n, _ = sysm.evaluate(p_n, c_n, d_n)
            norm_n = float(np.linalg.norm(res_n))
            if norm_n <= (1.0 - 1e-4 * lam) * self.norm or lam < 1e-3 or norm_n < self.tolerance:
                break
            lam *= 0.5
        self.p, self.c, self.approach, self.res, self.infl, self.norm = p_n, c_n, d_n, res_n, infl_n, norm_n
        return lam

    def _open_collapsed(self) -> bool:
        """Take interior strips whose half-length collapsed out of the system; True if any."""
        sysm = self.system
        collapsed = sysm.active & sysm.interior & (self.c < 1e-3 * self.c.max())
        if not (collapsed.any() and sysm.active.sum() - collapsed.sum() >= 3):
            return False
        sysm.active &= ~collapsed
        sysm.c_fixed[collapsed] = self.c[collapsed]
        self.p = np.where(collapsed, 0.0, self.p)
        self.res, self.infl, _ = sysm.evaluate(self.p, self.c, self.approach)
        self.norm = float(np.linalg.norm(self.res))
        self.stalled_from = len(self.history)
        return True

    def step(self) -> bool | None:
        """One Newton iteration: True converged, False failed (singular or stagnating), None go on."""
        self.iterations += 1
        J = self.system.jacobian(self.p, self.c, self.infl)
        try:
            step = np.linalg.solve(J, -self.res)
        except np.linalg.LinAlgError:
            return False
        lam = self._line_search(step)
        update = float(np.max(np.abs(lam * step)))
        self.history.append(self.norm)
        if self._open_collapsed():
            return None
        if len(self.history) - self.stalled_from > 8 and self.norm > 0.5 * self.history[-9]:
            return False  # stagnating: this layout has no solution nearby
        # The quadrature rule moves with c (it is graded at θ*), so the residual has a floor
        # near 1e-10 that the analytic Jacobian does not see: stop on either measure.
        if update < self.tolerance or self.norm < self.tolerance:
            return True
        return None

    def run(self, max_iterations: int) -> _NewtonState:
        """Iterate up to ``max_iterations`` steps."""
        converged = False
        for _ in range(max_iterations):
            outcome = self.step()
            if outcome is not None:
                converged = outcome
                break
        return _NewtonState(self.p, self.c, self.approach, self.iterations, self.norm, converged, self.history)


def _newton(gap: Gap, lay: StripLayout, e_star, load, p, c, approach, settings: StripSettings, scales) -> _NewtonState:
    """Damped Newton on the 2M + 1 collocation equations of one layout."""
    system = _Collocation(gap, lay, e_star, load, scales, c)
    return _Newton(system, p, c, approach, settings.tolerance).run(settings.max_iterations)


# --------------------------------------------------------------------------------------
# Patch ends: where the line load vanishes
# --------------------------------------------------------------------------------------


def _extrapolate_end(y: np.ndarray, q: np.ndarray, side: int, current: float) -> float:
    """Where the line load q(y) of a patch end reaches zero, from its outermost strips.

    ``y``, ``q`` ordered from the end inwards; quadratic through three strips (exact for
    an ellipse), linear through two if the parabola has no suitable root.
    """
    outer = y[0]
    if y.size >= 2 and q[0] > 0 and q[0] >= q[1]:
        # The line load does not fall towards the end: the patch is cut short and its end
        # strip carries a punch-like edge load. Grow by four strip widths.
        return float(outer + side * 2.0 * abs(y[1] - y[0]))
    if y.size >= 3:
        coef = np.polyfit(y[:3] - outer, q[:3], 2)
        roots = np.roots(coef)
        roots = roots[np.isreal(roots)].real + outer
        # Beyond the outer strip while it is loaded; between it and its neighbour if not.
        ok = roots[(roots - outer) * side > 0] if q[0] > 0 else roots[(roots - outer) * side <= 0]
        if ok.size:
            return float(ok[np.argmin(np.abs(ok - outer))])
    if y.size >= 2 and q[0] != q[1]:
        return float(y[0] - q[0] * (y[1] - y[0]) / (q[1] - q[0]))
    return current


#: Damping of the first end update: near an elliptic end f(e) = t(e) − e falls with slope
#: about −2.2 (measured), so e + 0.45·f lands close to the fixed point.
_END_DAMPING = 0.45


def _new_groups(lay: StripLayout, p: np.ndarray, c: np.ndarray, memory: dict) -> tuple[list, float]:
    """Patch ends moved to where each patch's line load vanishes; largest relative move.

    The extrapolated end t(e) of a layout with end e defines f(e) = t(e) − e, zero at the
    true end. Its plain iteration e ← t(e) diverges (t' ≈ −1.2 for an ellipse), so the ends
    follow the secant method on f across layouts, a damped step e + 0.45·f before a second
    point exists, and never step beyond half-way to an end where Newton failed
    (``memory`` keeps, per patch end while the number of patches is unchanged, the last
    (e, f) and the nearest failed e, in outward coordinates s = side·e).
    """
    q = p * c
    split = _split_necks(lay, q)
    if split is not None:
        memory.clear()
        return split, math.inf
    groups, move = [], 0.0
    if memory.get("count") != len(lay.groups):
        memory.clear()
        memory["count"] = len(lay.groups)
    for g, (lo, hi) in enumerate(lay.groups):
        idx = np.flatnonzero(lay.group == g)
        width = hi - lo
        if (q[idx] <= 0).all():
            continue  # the whole patch opened: drop it
        ends, residuals = [], []
        for side, end, order in ((-1, lo, idx), (+1, hi, idx[::-1])):
            s = side * end
            F = side * (_extrapolate_end(lay.y[order], q[order], side, end) - end)
            F = float(np.clip(F, -0.25 * width, 0.25 * width))
            residuals.append(abs(F) / width)
            mem = memory.setdefault((g, side), {"last": None, "fail": math.inf})
            qo = q[order]
            punch = qo.size >= 2 and qo[0] > 0 and qo[0] >= qo[1]
            s_new = s + _END_DAMPING * F
            if punch:
                # Cut short (see _extrapolate_end): grow by a tenth of the width at least,
                # undamped, and keep this point out of the secant.
                s_new = s + max(F, 0.1 * width)
                F = math.nan
            elif mem["last"] is not None and mem["last"][0] != s and math.isfinite(mem["last"][1]):
                slope = (F - mem["last"][1]) / (s - mem["last"][0])
                if slope < 0.0:
                    s_new = s - F / slope
            s_new = float(np.clip(s_new, s - 0.25 * width, s + 0.25 * width))
            if s_new >= mem["fail"]:
                s_new = 0.5 * (s + mem["fail"])
            # A failure may have come from the other end: the bound expires after two
            # successful layouts so that an end cannot stall at it.
            mem["age"] = mem.get("age", 0) + 1
            if mem["age"] > 2:
                mem["fail"] = math.inf
            mem["last"] = (s, F)
            ends.append(side * s_new)
            if not math.isfinite(F):
                residuals[-1] = 0.1  # a punch-loaded end is never converged
        new_lo, new_hi = ends
        if new_hi <= new_lo:
            continue
        # Converged means the ends are where the line load vanishes (|f| small), not merely
        # that they stopped moving (they can stall at a bound set by a failed layout).
        move = max(move, abs(new_hi - hi) / width, abs(new_lo - lo) / width, *residuals)
        groups.append((new_lo, new_hi))
    return _merge(groups), move


#: Interior strips whose line load is below this fraction of their patch's largest are a
#: neck that opens: the patch is split there (the strips cannot carry tension).
NECK_FRACTION = 0.01


def _split_necks(lay: StripLayout, q: np.ndarray) -> list | None:
    """Patches split at interior runs of (nearly) unloaded strips; None if there are none.

    The new inner ends are the outer edges of the last loaded strips; the end update of
    the following layouts then moves them to where the line load vanishes.
    """
    out, changed = [], False
    for g, (lo, hi) in enumerate(lay.groups):
        idx = np.flatnonzero(lay.group == g)
        loaded = q[idx] > NECK_FRACTION * q[idx].max()
        runs, start = [], None
        for i, on in enumerate(loaded):
            if on and start is None:
                start = i
            if (not on or i == loaded.size - 1) and start is not None:
                runs.append((start, i if on else i - 1))
                start = None
        runs = [r for r in runs if r[1] - r[0] >= 1]
        if len(runs) <= 1:
            out.append((lo, hi))
            continue
        changed = True
        for a, b in runs:
            ka, kb = idx[a], idx[b]
            out.append((lo if a == 0 else lay.y[ka] - lay.w[ka], hi if b == idx.size - 1 else lay.y[kb] + lay.w[kb]))
    return out if changed else None


def _after_failure(failed: StripLayout, good: StripLayout | None, memory: dict) -> list:
    """Patches for a retry after Newton failed on ``failed``: half-way back to ``good``."""
    if good is None or len(good.groups) != len(failed.groups):
        return _shrink(failed.groups, 0.85)
    out = []
    for g, ((lo_f, hi_f), (lo_g, hi_g)) in enumerate(zip(failed.groups, good.groups)):
        for side, e in ((-1, lo_f), (+1, hi_f)):
            mem = memory.setdefault((g, side), {"last": None, "fail": math.inf})
            mem["fail"] = min(mem["fail"], side * e)
            mem["age"] = 0
        out.append((0.5 * (lo_f + lo_g), 0.5 * (hi_f + hi_g)))
    return out


def _shrink(groups: list, factor: float) -> list:
    """Every interval scaled by ``factor`` about its centre."""
    return [
        (0.5 * (lo + hi) - 0.5 * factor * (hi - lo), 0.5 * (lo + hi) + 0.5 * factor * (hi - lo)) for lo, hi in groups
    ]


def _healthy(state: _NewtonState) -> bool:
    """A usable collocation solution: finite, positive half-lengths, no collapsed strip."""
    return bool(np.all(np.isfinite(state.p)) and np.all(state.c > 1e-6 * state.c.max()))


def _merge(groups: list) -> list:
    """Intervals sorted; where two overlap, both ends are set to the middle of the overlap
    (patches found apart stay apart: a neck that closes again leaves them adjacent)."""
    groups = sorted(groups)
    out: list = []
    for lo, hi in groups:
        if out and lo < out[-1][1]:
            mid = 0.5 * (lo + out[-1][1])
            if mid <= out[-1][0] or mid >= hi:
                out[-1] = (out[-1][0], max(out[-1][1], hi))
                continue
            out[-1] = (out[-1][0], mid)
            lo = mid
        out.append((lo, hi))
    return out


def _interpolate(lay_old: StripLayout, p: np.ndarray, c: np.ndarray, lay_new: StripLayout) -> tuple[np.ndarray, np.ndarray]:
    """Warm start on a new layout: p and c interpolated in y, falling to zero at new ends.

    Where a patch grew, the old end strip (often loaded like a punch edge) must not be
    copied outwards: p and c are interpolated towards zero at the new patch ends instead.
    """
    y_nodes, p_nodes, c_nodes = [lay_old.y], [np.maximum(p, 0.0)], [np.maximum(c, 0.0)]
    for lo, hi in lay_new.groups:
        for end in (lo, hi):
            if end < lay_old.y.min() or end > lay_old.y.max():
                y_nodes.append([end])
                p_nodes.append([0.0])
                c_nodes.append([0.0])
    y_all = np.concatenate(y_nodes)
    order = np.argsort(y_all)
    y_all = y_all[order]
    p_new = np.interp(lay_new.y, y_all, np.concatenate(p_nodes)[order])
    c_new = np.interp(lay_new.y, y_all, np.concatenate(c_nodes)[order])
    p_new = np.maximum(p_new, 0.05 * max(float(p.max()), 1e-300))
    c_new = np.maximum(c_new, 0.05 * max(float(c.max()), 1e-300))
    return p_new, c_new


# --------------------------------------------------------------------------------------
# The layout loop and the solver
# --------------------------------------------------------------------------------------


@dataclass
class _Outcome:
    """The last good layout, its Newton solution and the loop's record."""

    lay: StripLayout
    state: _NewtonState
    move: float
    iterations: int
    history: list
    layouts: int


class _StripStart:
    """The KP(EC) start: its patches, the window, the scales and start values on a layout."""

    def __init__(self, gap: Gap, e_star: float, load: float, settings: StripSettings, curvatures):
        window = gap_window(gap, load, e_star, settings.margin)
        self.gap, self.settings = gap, settings
        self.init: KPStart = kp_initial(gap, e_star, load, window, curvatures=curvatures)
        self.x_window = self.init.x_window  # KP may have enlarged the window
        L = max(hi - lo for lo, hi in self.init.groups)
        self.scales = (L, load / (L * L))

    def layout(self, groups: list) -> StripLayout:
        return lay_strips(self.gap, groups, self.settings.strips, self.x_window)

    def first_layout(self) -> StripLayout:
        # KP's patches are usually wider in y than the elastic ones; strips outside the true
        # patch would need tension and make the collocation equations singular. Start inside
        # (shrunk about each patch centre) and let the end extrapolation grow the patches.
        return self.layout(_shrink(self.init.groups, 0.95))

    def values(self, lay: StripLayout) -> tuple[np.ndarray, np.ndarray, float]:
        """KP's p, c on the strips of ``lay`` and its approach δ."""
        p, c = self.init.line_values(lay.y, lay.x_c, lay.h_min, self.gap, self.x_window)
        return p, c, self.init.approach


def _iterate_layouts(gap: Gap, e_star: float, load: float, settings: StripSettings, start: _StripStart) -> _Outcome:
    """Newton on a layout, the patch ends moved, strips laid anew, until the ends settle."""
    lay = start.first_layout()
    p, c, approach = start.values(lay)
    its, history, layouts, retries = 0, [], 0, 0
    state = prev = None
    move = math.inf
    memory: dict = {}
    for _ in range(settings.max_layouts):
        layouts += 1
        state = _newton(gap, lay, e_star, load, p, c, approach, settings, start.scales)
        its += state.iterations
        history += state.history
        if not state.converged or not _healthy(state):
            if retries >= 12:
                break
            # Newton failed on this layout (a patch end too far out): pull the ends in.
            retries += 1
            lay = start.layout(_after_failure(lay, None if prev is None else prev[0], memory))
            if prev is None:
                p, c, approach = start.values(lay)
            else:
                p, c = _interpolate(prev[0], prev[1].p, prev[1].c, lay)
                approach = prev[1].approach
            continue
        prev = (lay, state)
        groups_new, move = _new_groups(lay, state.p, state.c, memory)
        if not groups_new:
            raise NoContactError("every strip patch opened: the strip method found no contact")
        if move < settings.end_tolerance and len(groups_new) == len(lay.groups):
            break
        lay_new = start.layout(groups_new)
        p, c = _interpolate(lay, state.p, state.c, lay_new)
        approach = state.approach
        lay = lay_new
    if prev is not None:
        lay, state = prev  # the last good layout and its solution (a relayout may follow it)
    return _Outcome(lay, state, move, its, history, layouts)


def _strip_result(out: _Outcome, settings: StripSettings, sample, start: float) -> tuple[ContactResult, StripSet]:
    """The result of the loop's outcome; raises NotConvergedError (result attached) if it failed."""
    lay, state = out.lay, out.state
    converged = bool(state.converged and out.move < settings.end_tolerance)
    strips = StripSet(
        y=lay.y, half_width=lay.w, x_centre=lay.x_c, half_length=state.c, amplitude=state.p, group=lay.group
    )
    conv = Convergence(
        iterations=out.iterations,
        residual=state.residual,
        residual_history=np.asarray(out.history),
        converged=converged,
        tolerance=settings.tolerance,
        wall_time=time.perf_counter() - start,
        measure=MEASURE_COLLOCATION,
    )
    result = ContactResult(
        method="strip",
        summary=strips.summary(state.approach),
        pressure=strips.field(sample, settings.cells),
        convergence=conv,
        wall_time=time.perf_counter() - start,
        strips=strips.count,
    )
    if not converged:
        why = (
            f"Newton stopped at residual {state.residual:.3g} after {state.iterations} iterations"
            if not state.converged
            else f"patch ends still moved by {out.move:.2g} of the width after {out.layouts} layouts"
        )
        raise NotConvergedError(f"the strip method did not converge: {why}", result)
    return result, strips


def strip_solution(
    gap: Gap,
    e_star: float,
    load: float,
    *,
    settings: StripSettings | None = None,
    curvatures: tuple[float, float] | None = None,
    sample: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[ContactResult, StripSet]:
    """Solve the normal contact with the paper's strip method (load controlled).

    Args:
        gap: undeformed gap h(x, y) [m] with ``window(load, e_star, margin)``
            (a :class:`tcontact.gaps.Gap`).
        e_star: contact modulus E* [Pa].
        load: normal force Q [N].
        settings: discretisation and iteration settings (:class:`StripSettings`).
        curvatures: relative curvatures (A, B) [1/m] at the initial contact point, used
            only to start from KPEC instead of KP when given (else the gap's, if it states them).
        sample: cell centres (x (nx,), y (ny,)) [m] to sample the pressure field on
            (e.g. the grid solver's, for point-by-point comparison).

    Returns:
        (result, strips): a :class:`ContactResult` with method "strip", ``strips`` = M, the
        patch summary from the strip data, the pressure field and a Newton
        :class:`Convergence` record (iterations summed over all layouts; ``residual`` the
        final scaled collocation residual norm of the last Newton solve, ``measure`` says so),
        and the :class:`StripSet` of the solution.

    Raises:
        InvalidInputError: bad load, modulus, settings or gap.
        NoContactError: no patch is found.
        NotConvergedError: Newton or the layout loop did not converge (result attached).
    """
    start = time.perf_counter()
    settings = settings or StripSettings()
    e_star = require_finite_positive("contact modulus E*", e_star, "Pa")
    load = require_finite_positive("normal load Q", load, "N")
    begin = _StripStart(gap, e_star, load, settings, curvatures)
    outcome = _iterate_layouts(gap, e_star, load, settings, begin)
    return _strip_result(outcome, settings, sample, start)


def solve_strip(gap: Gap, e_star: float, load: float, **kwargs) -> ContactResult:
    """The strip method's :class:`ContactResult`; see :func:`strip_solution` for arguments."""
    return strip_solution(gap, e_star, load, **kwargs)[0]


__all__ = ["StripSettings", "solve_strip", "strip_solution"]
