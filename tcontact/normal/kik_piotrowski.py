"""Kik–Piotrowski (KP) and KPEC: fast approximate non-Hertzian normal contact.

**KP** (Kik & Piotrowski, Proc. 2nd Mini Conf. on Contact Mechanics and Wear of Rail/Wheel
Systems, Budapest 1996; Piotrowski & Kik, Vehicle System Dynamics 46(1–2), 2008, 27–48;
surveyed by Meymand, Keylin & Ahmadian, VSD 54(9), 2016). The contact area is the virtual
interpenetration region of the undeformed bodies at a reduced approach δ0 = ε·δ, ε = 0.55:

    Ω = {(x, y): g(x, y) = δ0 − h(x, y) > 0},    p(x, y) = p0·√(g/δ0),

i.e. on every line y semi-elliptic in x with half-length c(y) (the two roots of
h(x, y) = δ0) and amplitude p0·√(1 − h_min(y)/δ0). p0 follows from the contact condition at
the geometrical point of first contact (h = h0): the half-space displacement of p there
equals δ − h0 (the deformed gap h − δ + u vanishes). Then Q(δ) = ∫p dA and δ is found by a
one-dimensional root search on the load. Several patches (intervals of y) each get their
own p0 from their own first-contact point; the small linear system couples them through
their mutual displacements.

**KPEC** (in the spirit of CONTACT's KPEC option, Vollebregt, "CONTACT user guide",
Vtech CMCC; the construction below is ours, because the primary text was not available):
ε = 0.55 is replaced by penetration factors taken from the equivalent Hertz ellipse of the
curvatures (A, B) at the first-contact point, a, b and δ_H from :func:`hertz_exact`:

    ε_y = B·b²/δ_H    (lateral: the patch ends where h_min(y) = ε_y·δ),
    ε_x = A·a²/δ_H    (longitudinal),

and on line y the longitudinal penetration is ε(y)·δ with ε(y) = ε_x·(1 − h_min(y)/(ε_y δ)),
i.e. c(y) solves h(x, y) − h_min(y) = ε_x·(δ − h_min(y)/ε_y), the amplitude is
p0·√(1 − h_min(y)/(ε_y δ)). For a quadratic gap this gives c(y)² = a²(1 − y²/b²) and
p = p0·√(1 − x²/a² − y²/b²): the Hertz solution, so KPEC is exact for elliptic patches
(up to the strip quadrature); with ε_x = ε_y = ε it is KP. For the sphere ε_x = ε_y = ½.

The pressure is integrated over N strips across y (midpoint rule in y, exact semi-ellipses
in x) with the strip influence integrals and strip layout of :mod:`tcontact.normal.strips`,
the primitives shared with the strip method. SI throughout.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..errors import InvalidInputError, NoContactError, NotConvergedError, require_finite_positive
from ..gaps import Gap, Window, gap_curvatures
from ..results import MEASURE_LOAD_ERROR, ContactResult, Convergence
from .hertz import hertz_exact
from .strips import StripSet, eval_gap, gap_window, lay_strips, line_minima, strip_influence

#: The classical penetration reduction factor of Kik & Piotrowski.
KP_EPSILON = 0.55


@dataclass(frozen=True)
class KPSettings:
    """Settings of the KP / KPEC methods.

    Attributes:
        strips: integration strips across y over all patches (>= 3).
        epsilon: KP penetration factor ε [-] (KP only; KPEC takes its factors from Hertz).
        margin: search window over the gap's own estimate [-].
        line_samples: lines y sampled to find the patches.
        tolerance: relative load error at which the δ search stops [-].
        max_iterations: limit of the δ search.
        cells: cells along the longer side of the sampled pressure field.
    """

    strips: int = 61
    epsilon: float = KP_EPSILON
    margin: float = 2.0
    line_samples: int = 401
    tolerance: float = 1e-10
    max_iterations: int = 60
    cells: int = 96

    def __post_init__(self) -> None:
        if not isinstance(self.strips, (int, np.integer)) or isinstance(self.strips, bool) or self.strips < 3:
            raise InvalidInputError(f"strips = {self.strips!r} must be an integer >= 3")
        if self.strips > 4000:
            raise InvalidInputError(f"strips = {self.strips} is over the limit of 4000")
        if not (0.0 < float(self.epsilon) <= 1.0):
            raise InvalidInputError(f"epsilon = {self.epsilon} must be in (0, 1]")
        require_finite_positive("tolerance", self.tolerance, "-")
        if self.margin < 1.0:
            raise InvalidInputError(f"margin = {self.margin} must be >= 1")
        if self.line_samples < 16:
            raise InvalidInputError(f"line_samples = {self.line_samples} must be >= 16")


@dataclass(frozen=True)
class Penetration:
    """Penetration factors: lateral ε_y and longitudinal ε_x [-] (KP: both ε)."""

    eps_x: float
    eps_y: float


def equivalent_penetration(A: float, B: float, e_star: float) -> Penetration:
    """KPEC factors from the Hertz ellipse of curvatures A, B [1/m] (independent of load)."""
    sol = hertz_exact(A, B, 1.0, e_star)
    return Penetration(A * sol.semi_axis_x**2 / sol.approach, B * sol.semi_axis_y**2 / sol.approach)


def estimate_curvatures(gap: Gap, window: Window) -> tuple[float, float]:
    """Relative curvatures (A, B) [1/m] at the gap minimum by central differences.

    A = ½ ∂²h/∂x² on the line of the minimum, B = ½ d²h_min/dy² of the line minima.
    """
    ys = np.linspace(window.y_min, window.y_max, 201)
    xc, hm = line_minima(gap, ys, window.x_min, window.x_max)
    i = int(np.argmin(hm))
    res = minimize_scalar(
        lambda y: float(line_minima(gap, np.array([y]), window.x_min, window.x_max)[1][0]),
        bounds=(ys[max(i - 1, 0)], ys[min(i + 1, ys.size - 1)]),
        method="bounded",
        options={"xatol": 1e-6 * window.height},
    )
    y0 = float(res.x)
    x0, h0 = line_minima(gap, np.array([y0]), window.x_min, window.x_max)
    dx, dy = 0.01 * window.width, 0.01 * window.height
    hx = eval_gap(gap, np.array([x0[0] - dx, x0[0] + dx]), np.array([y0, y0]))
    A = 0.5 * (hx[0] - 2 * h0[0] + hx[1]) / dx**2
    hy = line_minima(gap, np.array([y0 - dy, y0 + dy]), window.x_min, window.x_max)[1]
    B = 0.5 * (hy[0] - 2 * h0[0] + hy[1]) / dy**2
    if not (A > 0 and B > 0):
        raise InvalidInputError(
            f"the gap has no positive curvature at its minimum (A = {A:.3g} 1/m, B = {B:.3g} 1/m): "
            "give the curvatures of the equivalent ellipse"
        )
    return float(A), float(B)


# --------------------------------------------------------------------------------------
# The distribution for one approach δ
# --------------------------------------------------------------------------------------


@dataclass
class _Lines:
    """Sampled line minima over the search window: y, x_c, h_min shape (n,)."""

    y: np.ndarray
    x_c: np.ndarray
    h_min: np.ndarray
    x_window: tuple[float, float]


def _sample_lines(gap: Gap, window: Window, n: int) -> _Lines:
    y = np.linspace(window.y_min, window.y_max, n)
    x_c, h = line_minima(gap, y, window.x_min, window.x_max)
    return _Lines(y, x_c, h, (window.x_min, window.x_max))


def _h_line(gap: Gap, y: float, lines: _Lines) -> float:
    return float(line_minima(gap, np.array([y]), *lines.x_window)[1][0])


def _intervals(gap: Gap, lines: _Lines, level: float) -> list[tuple[float, float]]:
    """Intervals of y where h_min(y) < level, ends refined by Brent's method."""
    inside = lines.h_min < level
    if not inside.any():
        return []
    if inside[0] or inside[-1]:
        raise _WindowTooSmall()
    f = lambda y: _h_line(gap, y, lines) - level  # noqa: E731
    edges = np.flatnonzero(np.diff(inside.astype(int)))
    out = []
    for k in range(0, edges.size, 2):
        i, j = edges[k], edges[k + 1]
        tol = 1e-9 * (lines.y[-1] - lines.y[0])
        lo = brentq(f, lines.y[i], lines.y[i + 1], xtol=tol)
        hi = brentq(f, lines.y[j], lines.y[j + 1], xtol=tol)
        out.append((lo, hi))
    return out


class _WindowTooSmall(Exception):
    pass


def _roots_x(
    gap: Gap, y: np.ndarray, x_c: np.ndarray, h_min: np.ndarray, depth: np.ndarray, x_window: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Left and right roots of h(x, y) − h_min(y) = depth on every line, by bisection."""
    out = []
    for limit in (x_window[0], x_window[1]):
        a = x_c.copy()
        b = np.full_like(x_c, limit)
        fb = eval_gap(gap, b, y) - h_min - depth
        if (fb < 0).any():
            raise _WindowTooSmall()
        for _ in range(44):  # the window over 2^44: well below 1e-9 of any patch
            m = 0.5 * (a + b)
            fm = eval_gap(gap, m, y) - h_min - depth
            neg = fm < 0
            a = np.where(neg, m, a)
            b = np.where(neg, b, m)
        out.append(0.5 * (a + b))
    return out[0], out[1]


@dataclass
class _Distribution:
    """KP/KPEC pressure for one δ: strips and the per-patch p0 and first-contact points."""

    strips: StripSet
    p0: np.ndarray
    first_contact: list
    shape: np.ndarray  # amplitude factor s_k = √(1 − h_min/(ε_y δ)), shape (N,)

    @property
    def force(self) -> float:
        return float(self.strips.line_force.sum())


def _distribution(gap: Gap, e_star: float, approach: float, pen: Penetration, lines: _Lines, total: int) -> _Distribution:
    level = pen.eps_y * approach
    groups = _intervals(gap, lines, level)
    if not groups:
        raise NoContactError(f"no interpenetration at approach δ = {approach * 1e3:.4g} mm")
    lay = lay_strips(gap, groups, total, lines.x_window)
    y, w, group, x_c, h_min = lay.y, lay.w, lay.group, lay.x_c, lay.h_min
    residual = np.clip(1.0 - h_min / level, 0.0, None)
    depth = pen.eps_x * approach * residual  # longitudinal penetration ε(y)·δ on each line
    x_l, x_r = _roots_x(gap, y, x_c, h_min, depth, lines.x_window)
    centre, c = 0.5 * (x_l + x_r), 0.5 * (x_r - x_l)
    shape = np.sqrt(residual)
    # First-contact point of every patch: the minimum of h_min over its interval.
    firsts = []
    for lo, hi in groups:
        res = minimize_scalar(
            lambda t: _h_line(gap, t, lines), bounds=(lo, hi), method="bounded", options={"xatol": 1e-9 * (hi - lo)}
        )
        y0 = float(res.x)
        x0, h0 = line_minima(gap, np.array([y0]), *lines.x_window)
        firsts.append((float(x0[0]), y0, float(h0[0])))
    xq = np.array([f[0] for f in firsts])
    yq = np.array([f[1] for f in firsts])
    infl = strip_influence(xq, yq, centre, y, w, np.maximum(c, 1e-300))
    n_groups = len(groups)
    # U[g, g']: displacement at first-contact point g of patch g' with p0 = 1.
    U = np.zeros((n_groups, n_groups))
    for g2 in range(n_groups):
        sel = group == g2
        U[:, g2] = infl.cos2[:, sel] @ (shape[sel] * c[sel]) / (math.pi * e_star)
    rhs = approach - np.array([f[2] for f in firsts])
    p0 = np.linalg.solve(U, rhs)
    strips = StripSet(y=y, half_width=w, x_centre=centre, half_length=c, amplitude=p0[group] * shape, group=group)
    return _Distribution(strips, p0, firsts, shape)


def _initial_approach(gap: Gap, e_star: float, load: float, curvatures, lines: _Lines, window) -> float:
    if curvatures is not None:
        return float(hertz_exact(*curvatures, load, e_star).approach)
    # Without curvatures: the gap at the edge of the gap's own (margin 1) patch estimate.
    est = gap_window(gap, load, e_star, 1.0)
    h_edges = line_minima(gap, np.array([est.y_min, est.y_max]), window.x_min, window.x_max)[1]
    return float(max(h_edges.mean(), 1e-12))


@dataclass
class _KPSolution:
    dist: _Distribution
    approach: float
    iterations: int
    force_error: float
    converged: bool
    history: list
    penetration: Penetration
    lines: _Lines


def _solve_kp(
    gap: Gap, e_star: float, load: float, pen: Penetration, settings: KPSettings, curvatures, window=None
) -> _KPSolution:
    e_star = require_finite_positive("contact modulus E*", e_star, "Pa")
    load = require_finite_positive("normal load Q", load, "N")
    if window is None:
        window = gap_window(gap, load, e_star, settings.margin)
    for _attempt in range(4):
        lines = _sample_lines(gap, window, settings.line_samples)
        if not np.all(lines.h_min >= -1e-12 * max(1.0, float(np.abs(lines.h_min).max()))):
            raise InvalidInputError(
                f"the gap is negative (min {lines.h_min.min() * 1e3:.4g} mm): h must be >= 0 "
                "with its minimum 0 at the first-contact point"
            )
        try:
            return _search_approach(gap, e_star, load, pen, settings, curvatures, lines, window)
        except _WindowTooSmall:
            window = window.scaled(1.5)
    raise InvalidInputError("the interpenetration region reaches the edge of the search window even after enlarging it")


def _search_approach(gap: Gap, e_star, load, pen, settings, curvatures, lines, window) -> _KPSolution:
    d = _initial_approach(gap, e_star, load, curvatures, lines, window)
    history = []
    # Q(δ) ~ δ^(3/2) (Hertz): iterate δ ← δ·(Q/Q(δ))^(2/3), then secant in log–log.
    prev = None
    err = math.inf
    dist = None
    it = 0
    for it in range(1, settings.max_iterations + 1):
        dist = _distribution(gap, e_star, d, pen, lines, settings.strips)
        force = dist.force
        if not force > 0:
            raise NoContactError(f"the KP pressure has no positive force at δ = {d * 1e3:.4g} mm")
        err = force / load - 1.0
        history.append(abs(err))
        if abs(err) < settings.tolerance:
            return _KPSolution(dist, d, it, err, True, history, pen, lines)
        slope = 1.5
        if prev is not None and prev[0] != d:
            s = (math.log(force) - math.log(prev[1])) / (math.log(d) - math.log(prev[0]))
            if 0.5 < s < 5.0:
                slope = s
        prev = (d, force)
        d = d * math.exp((math.log(load) - math.log(force)) / slope)
    return _KPSolution(dist, d, it, err, False, history, pen, lines)


def _result(method: str, sol: _KPSolution, settings: KPSettings, sample, start: float) -> ContactResult:
    strips = sol.dist.strips
    s = strips.summary(sol.approach)
    # The peak is p0 at the first-contact point (the strip centres sample just beside it).
    s = replace(s, p_max=float(sol.dist.p0.max()))
    conv = Convergence(
        iterations=sol.iterations,
        residual=abs(sol.force_error),
        residual_history=np.asarray(sol.history),
        converged=sol.converged,
        tolerance=settings.tolerance,
        wall_time=time.perf_counter() - start,
        measure=MEASURE_LOAD_ERROR,
    )
    result = ContactResult(
        method=method,
        summary=s,
        pressure=strips.field(sample, settings.cells),
        convergence=conv,
        wall_time=time.perf_counter() - start,
        strips=strips.count,
    )
    if not sol.converged:
        raise NotConvergedError(
            f"the {method} approach search did not converge: load error {sol.force_error:.3g} after "
            f"{sol.iterations} iterations",
            result,
        )
    return result


def solve_kp(
    gap: Gap,
    e_star: float,
    load: float,
    *,
    settings: KPSettings | None = None,
    sample: tuple[np.ndarray, np.ndarray] | None = None,
    curvatures=None,
) -> ContactResult:
    """Kik–Piotrowski with a constant ε (default 0.55), load controlled.

    Args:
        gap: undeformed gap h(x, y) [m] with ``window(load, e_star, margin)``.
        e_star: contact modulus E* [Pa].
        load: normal force Q [N].
        settings: :class:`KPSettings`.
        sample: cell centres (x (nx,), y (ny,)) [m] for the pressure field.
        curvatures: (A, B) [1/m], only to start the δ search from Hertz.

    Returns:
        A :class:`ContactResult` (method "kp", ``strips`` = N integration strips).
    """
    start = time.perf_counter()
    settings = settings or KPSettings()
    eps = float(settings.epsilon)
    sol = _solve_kp(gap, e_star, load, Penetration(eps, eps), settings, curvatures)
    return _result("kp", sol, settings, sample, start)


def solve_kpec(
    gap: Gap,
    e_star: float,
    load: float,
    *,
    curvatures: tuple[float, float] | None = None,
    settings: KPSettings | None = None,
    sample: tuple[np.ndarray, np.ndarray] | None = None,
) -> ContactResult:
    """KPEC: KP with ε_x, ε_y from the equivalent Hertz ellipse (exact for ellipses).

    Args:
        curvatures: (A, B) [1/m] at the first-contact point; from the gap (its
            ``curvatures`` attribute, else central differences) when None.
        Others as :func:`solve_kp`.
    """
    start = time.perf_counter()
    settings = settings or KPSettings()
    e_star = require_finite_positive("contact modulus E*", e_star, "Pa")
    load = require_finite_positive("normal load Q", load, "N")
    window = gap_window(gap, load, e_star, settings.margin)
    if curvatures is None:
        curvatures = gap_curvatures(gap) or estimate_curvatures(gap, window)
    pen = equivalent_penetration(*curvatures, e_star)
    sol = _solve_kp(gap, e_star, load, pen, settings, curvatures, window)
    return _result("kpec", sol, settings, sample, start)


@dataclass
class KPStart:
    """A KP(EC) solution as the start of the strip method."""

    groups: list
    approach: float
    solution: _KPSolution

    @property
    def x_window(self) -> tuple[float, float]:
        """The x range [m] the line minima were searched in (KP may have enlarged the window)."""
        return self.solution.lines.x_window

    def line_values(self, y, x_c, h_min, gap: Gap, x_window) -> tuple[np.ndarray, np.ndarray]:
        """KP amplitude p and half-length c on strip lines y (shape (M,)), floored > 0."""
        pen, d = self.solution.penetration, self.approach
        level = pen.eps_y * d
        residual = np.clip(1.0 - h_min / level, 0.05, None)
        depth = pen.eps_x * d * residual
        x_l, x_r = _roots_x(gap, y, x_c, h_min, depth, x_window)
        p0 = self.solution.dist.p0
        groups = np.searchsorted([hi for _, hi in self.groups], y).clip(0, len(self.groups) - 1)
        return p0[groups] * np.sqrt(residual), 0.5 * (x_r - x_l)


def kp_initial(gap: Gap, e_star: float, load: float, window: Window, *, curvatures=None, strips: int = 41) -> KPStart:
    """KPEC (with curvatures) or KP (without) as the strip method's start: patches, δ, p, c."""
    settings = KPSettings(strips=strips, tolerance=1e-6)
    if curvatures is None:
        curvatures = gap_curvatures(gap)
    if curvatures is not None:
        pen = equivalent_penetration(*curvatures, e_star)
    else:
        pen = Penetration(KP_EPSILON, KP_EPSILON)
    sol = _solve_kp(gap, e_star, load, pen, settings, curvatures, window)
    level = pen.eps_y * sol.approach
    groups = _intervals(gap, sol.lines, level)
    return KPStart(groups, sol.approach, sol)


__all__ = [
    "KPSettings",
    "KP_EPSILON",
    "Penetration",
    "equivalent_penetration",
    "estimate_curvatures",
    "kp_initial",
    "solve_kp",
    "solve_kpec",
]
