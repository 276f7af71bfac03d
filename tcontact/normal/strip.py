"""The strip method of the paper (Lack & Gerlici, after Johnson and Le The Hung).

The potential contact is cut into M strips across y (lateral), strip k centred at y_k with
half-width w_k. In strip k the pressure is semi-elliptic in x about the strip's gap minimum
x_k and constant in y over the strip::

    p(x, y) = p_k · √(1 − ((x − x_k)/c_k)²)      |x − x_k| <= c_k, |y − y_k| <= w_k.

Unknowns: the amplitudes p_k, the half-lengths c_k and the approach δ. Equations: the
deformed gap h(x, y) − δ + u(x, y) vanishes at each strip's centre (x_k, y_k) and (mean of
both sides) at its edges (x_k ± c_k, y_k), where u is the full 3D Boussinesq displacement
of all strips (the paper's eq. 9); and the load Σ_k (π/2)·p_k·c_k·2w_k = Q. This is the
reading of the method in ``DESIGN.md`` §3; Johnson, *Contact Mechanics* (1985), §5.9 gives
the idea of slender strips, Knothe & Le The Hung (Comp. & Struct. 10(6), 1984, as cited by
Piotrowski & Kik 2008) the semi-elliptic strip pressure for non-elliptic wheel/rail
patches.

Influence of a strip (derivation, not from a source): with x' = x_j + c_j·sin θ,

    u_j(x, y) = (p_j c_j / (π E*)) ∫_{−π/2}^{π/2} cos²θ · G(x − x', y − y_j) dθ,
    G(X, η)   = asinh((η + w_j)/|X|) − asinh((η − w_j)/|X|),

G being the y'-integral of 1/r over the strip in closed form. G has a logarithmic
singularity at X = 0 when the point lies within the strip's width and a near-singularity of
width w_j when it lies just beside it; θ is therefore integrated by Gauss–Legendre on
panels graded geometrically towards θ* = asin((x − x_j)/c_j) on both sides (an hp-graded
rule that integrates log singularities to near machine precision). The Newton Jacobian
needs only two more weights on the same nodes: ∂u_j/∂c_j = (p_j/(πE*))∫sin²θ·G dθ (Leibniz
rule on x' = x_j + c_j sin θ) and ∂u_j/∂x = −(p_j/(πE*))∫sin θ·G dθ (integration by parts).

The ends of every patch in y are found, not imposed by the strip grid: after each Newton
solve the line load q_k = p_k·c_k of the three outermost strips is extrapolated
quadratically to zero (exact for an ellipse, where q ∝ 1 − y²/b²) and the strips are laid
anew over the new extent, until the ends stop moving. The start comes from the
Kik–Piotrowski estimate (:mod:`tcontact.normal.kik_piotrowski`), which also finds the patches.

Limits: one pressure interval in x per strip (a patch must be convex in x, line by line);
patches separated only in x are not resolved. All SI: m, N, Pa.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError, NoContactError, NotConvergedError, require_finite_positive
from ..results import ContactResult, Convergence, PatchSummary, PressureField
from .methods import NormalProblem, register, required_load

# --------------------------------------------------------------------------------------
# Quadrature in θ and the influence integrals
# --------------------------------------------------------------------------------------


def _graded_rule(levels: int = 7, ratio: float = 0.2, order: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Nodes t and weights on [0, 1], graded geometrically towards t = 0.

    Panels [0, r^L], [r^L, r^(L−1)], ..., [r, 1] with ``order``-point Gauss–Legendre on each:
    a log singularity at t = 0 is integrated with an error of about r^L·|ln r^L|.
    """
    edges = np.concatenate(([0.0], ratio ** np.arange(levels, -1, -1, dtype=float)))
    g, gw = np.polynomial.legendre.leggauss(order)
    lo, hi = edges[:-1, None], edges[1:, None]
    nodes = (0.5 * (hi - lo) * (g[None, :] + 1.0) + lo).ravel()
    weights = (0.5 * (hi - lo) * gw[None, :]).ravel()
    return nodes, weights


_T, _TW = _graded_rule()


@dataclass(frozen=True)
class StripInfluence:
    """Influence integrals of strips j at query points q, each shape (nq, M).

    ``cos2`` = ∫cos²θ·G dθ, ``sin2`` = ∫sin²θ·G dθ, ``sin1`` = ∫sin θ·G dθ (θ over −π/2…π/2),
    in units of length⁰ (G is dimensionless). The displacement of strip j is
    p_j·c_j·cos2/(πE*); see the module docstring.
    """

    cos2: np.ndarray
    sin2: np.ndarray
    sin1: np.ndarray


def strip_influence(
    xq: np.ndarray, yq: np.ndarray, x_c: np.ndarray, y_c: np.ndarray, w: np.ndarray, c: np.ndarray
) -> StripInfluence:
    """Influence integrals of M strips at nq points.

    Pairs whose point lies farther than the strip's half-length c_j from the strip's
    rectangle have a smooth integrand and get a plain 12-point Gauss rule; the others the
    graded rule split at θ*.

    Args:
        xq, yq: query points, shape (nq,) [m].
        x_c, y_c: strip centres, shape (M,) [m].
        w: strip half-widths along y, shape (M,) [m].
        c: strip half-lengths along x, shape (M,) [m], > 0.
    """
    xq = np.asarray(xq, dtype=float)
    yq = np.asarray(yq, dtype=float)
    x_c, y_c, w = (np.asarray(a, dtype=float) for a in (x_c, y_c, w))
    c = np.maximum(np.asarray(c, dtype=float), 1e-300)
    nq, M = xq.size, x_c.size
    dx = np.maximum(np.abs(xq[:, None] - x_c[None, :]) - c[None, :], 0.0)
    dy = np.maximum(np.abs(yq[:, None] - y_c[None, :]) - w[None, :], 0.0)
    far = dx * dx + dy * dy > (c * c)[None, :]
    out = [np.empty((nq, M)) for _ in range(3)]
    qi, ji = np.nonzero(~far)
    if qi.size:
        for o, v in zip(out, _pair_integrals(xq[qi], yq[qi], x_c[ji], y_c[ji], w[ji], c[ji], graded=True)):
            o[qi, ji] = v
    qi, ji = np.nonzero(far)
    if qi.size:
        for o, v in zip(out, _pair_integrals(xq[qi], yq[qi], x_c[ji], y_c[ji], w[ji], c[ji], graded=False)):
            o[qi, ji] = v
    return StripInfluence(cos2=out[0], sin2=out[1], sin1=out[2])


_GL, _GLW = np.polynomial.legendre.leggauss(12)


def _pair_integrals(xq, yq, x_c, y_c, w, c, graded: bool):
    """(∫cos²θ G, ∫sin²θ G, ∫sin θ G) for flat arrays of point–strip pairs, shape (P,)."""
    xr = (xq - x_c) / c  # query x in strip units
    half = 0.5 * math.pi
    if graded:
        theta_s = np.arcsin(np.clip(xr, -1.0, 1.0))
        # Two panels per pair, each graded towards θ*: right [θ*, π/2], left [−π/2, θ*].
        span_r = (half - theta_s)[:, None]
        span_l = (theta_s + half)[:, None]
        theta = np.concatenate((theta_s[:, None] + span_r * _T, theta_s[:, None] - span_l * _T), axis=1)
        wts = np.concatenate((span_r * _TW, span_l * _TW), axis=1)
    else:
        theta = np.broadcast_to(half * _GL, (xq.size, _GL.size))
        wts = np.broadcast_to(half * _GLW, theta.shape)
    s = np.sin(theta)
    X = np.abs((xr[:, None] - s) * c[:, None])
    wj = w[:, None]
    # Floor |X| far below any length of the problem: G stays finite at a node on θ*.
    X = np.maximum(X, 1e-14 * (wj + c[:, None]))
    e = (yq - y_c)[:, None]
    Gw = (np.arcsinh((e + wj) / X) - np.arcsinh((e - wj) / X)) * wts
    sin1 = (Gw * s).sum(axis=1)
    sin2 = (Gw * s * s).sum(axis=1)
    return Gw.sum(axis=1) - sin2, sin2, sin1


# --------------------------------------------------------------------------------------
# Strip data and its pressure field
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StripSet:
    """Semi-elliptic strip pressures, all arrays shape (M,), SI.

    Attributes:
        y: strip centre lines [m].
        half_width: strip half-widths w_k along y [m].
        x_centre: x_k, the strip's gap minimum (centre of its semi-ellipse) [m].
        half_length: c_k, the semi-ellipse half-length along x [m].
        amplitude: p_k, the pressure on the centre line [Pa].
        group: index of the patch each strip belongs to (0, 1, ...).
    """

    y: np.ndarray
    half_width: np.ndarray
    x_centre: np.ndarray
    half_length: np.ndarray
    amplitude: np.ndarray
    group: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def count(self) -> int:
        return int(self.y.size)

    @property
    def line_force(self) -> np.ndarray:
        """Force of each strip (π/2)·p_k·c_k·2w_k [N], shape (M,)."""
        return math.pi * self.amplitude * self.half_length * self.half_width

    def pressure_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Pressure [Pa] at points (x, y) [m] (broadcasting); 0 outside every strip."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        out = np.zeros(x.shape)
        for k in range(self.count):
            inside = np.abs(y - self.y[k]) <= self.half_width[k]
            if not inside.any() or self.half_length[k] <= 0 or self.amplitude[k] <= 0:
                continue
            s = 1.0 - ((x[inside] - self.x_centre[k]) / self.half_length[k]) ** 2
            out[inside] = np.maximum(out[inside], self.amplitude[k] * np.sqrt(np.clip(s, 0.0, None)))
        return out

    def summary(self, approach: float | None) -> PatchSummary:
        """Patch summary from the strip data (closed forms, no sampling)."""
        loaded = (self.amplitude > 0) & (self.half_length > 0)
        if not loaded.any():
            return PatchSummary(0.0, approach, 0.0, 0.0, 0.0, 0.0, (math.nan, math.nan))
        f = np.where(loaded, self.line_force, 0.0)
        force = float(f.sum())
        xs = self.x_centre[loaded]
        cs = self.half_length[loaded]
        ys, ws = self.y[loaded], self.half_width[loaded]
        return PatchSummary(
            normal_force=force,
            approach=approach,
            p_max=float(self.amplitude[loaded].max()),
            area=float((4.0 * cs * ws).sum()),
            semi_axis_x=float(0.5 * ((xs + cs).max() - (xs - cs).min())),
            semi_axis_y=float(0.5 * ((ys + ws).max() - (ys - ws).min())),
            centroid=(float((f * self.x_centre).sum() / force), float((f * self.y).sum() / force)),
        )

    def field(self, sample: tuple[np.ndarray, np.ndarray] | None = None, cells: int = 96) -> PressureField:
        """The pressure on cell centres: ``sample`` = (x (nx,), y (ny,)) [m], or a grid of
        ``cells`` square cells along the longer side of the patch's bounding box (+10 %)."""
        if sample is None:
            loaded = self.amplitude > 0
            x0 = float((self.x_centre - self.half_length)[loaded].min())
            x1 = float((self.x_centre + self.half_length)[loaded].max())
            y0 = float((self.y - self.half_width)[loaded].min())
            y1 = float((self.y + self.half_width)[loaded].max())
            cx, cy, hx, hy = 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.55 * (x1 - x0), 0.55 * (y1 - y0)
            d = 2.0 * max(hx, hy) / cells
            nx, ny = max(4, math.ceil(2 * hx / d)), max(4, math.ceil(2 * hy / d))
            x = cx + (np.arange(nx) - 0.5 * (nx - 1)) * d
            y = cy + (np.arange(ny) - 0.5 * (ny - 1)) * d
        else:
            x, y = (np.asarray(a, dtype=float) for a in sample)
        p = self.pressure_at(x[None, :], y[:, None])
        return PressureField(x=x, y=y, pressure=p, contact=p > 0)


def strip_displacement(strips: StripSet, xq: np.ndarray, yq: np.ndarray, e_star: float) -> np.ndarray:
    """Normal displacement u [m] of the strip pressures at points (xq, yq), shape (nq,)."""
    infl = strip_influence(xq, yq, strips.x_centre, strips.y, strips.half_width, strips.half_length)
    return infl.cos2 @ (strips.amplitude * strips.half_length) / (math.pi * e_star)


# --------------------------------------------------------------------------------------
# Gap along strip lines
# --------------------------------------------------------------------------------------


def gap_window(gap, load: float, e_star: float, margin: float):
    """The gap's window (protocol: ``window(load, e_star, margin)``), checked."""
    window = getattr(gap, "window", None)
    if window is None:
        raise InvalidInputError("the gap must provide window(load, e_star, margin) for the strip methods")
    return window(load, e_star, margin)


def line_minima(gap, y: np.ndarray, x_min: float, x_max: float, samples: int = 257) -> tuple[np.ndarray, np.ndarray]:
    """Gap minimum along x on each line y = y_k, found numerically.

    Samples h on ``samples`` points of [x_min, x_max], then refines the best sample twice
    by a parabola through it and its neighbours (exact for a gap quadratic in x).

    Returns:
        (x_c, h_min), both shape (M,) [m].
    """
    y = np.asarray(y, dtype=float)
    xs = np.linspace(x_min, x_max, samples)
    h = _eval_gap(gap, xs[None, :], y[:, None])
    i = np.clip(np.argmin(h, axis=1), 1, samples - 2)
    x_c = xs[i]
    step = np.full(y.shape, xs[1] - xs[0])
    for _ in range(2):
        hm = _eval_gap(gap, x_c - step, y)
        h0 = _eval_gap(gap, x_c, y)
        hp = _eval_gap(gap, x_c + step, y)
        curv = hp - 2.0 * h0 + hm
        shift = np.where(curv > 0, -0.5 * step * (hp - hm) / np.where(curv > 0, curv, 1.0), 0.0)
        x_c = np.clip(x_c + np.clip(shift, -step, step), x_min, x_max)
        step = step / 16.0
    return x_c, _eval_gap(gap, x_c, y)


def _eval_gap(gap, x, y) -> np.ndarray:
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    h = np.asarray(gap(x, y), dtype=float)
    h = np.broadcast_to(h, x.shape)
    if not np.all(np.isfinite(h)):
        raise InvalidInputError("the gap is not finite on the strip lines: every gap value must be a finite length")
    return h


def gap_slope_x(gap, x: np.ndarray, y: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """∂h/∂x [-] at points (x, y) by central differences with step 1e-5·scale [m]."""
    d = 1e-5 * np.asarray(scale, dtype=float)
    return (_eval_gap(gap, x + d, y) - _eval_gap(gap, x - d, y)) / (2.0 * d)


# --------------------------------------------------------------------------------------
# Settings and the solver
# --------------------------------------------------------------------------------------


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


@dataclass
class _Layout:
    """Strip geometry of one layout: groups [(y_lo, y_hi)], per-strip arrays (M,)."""

    groups: list
    y: np.ndarray
    w: np.ndarray
    x_c: np.ndarray
    h_min: np.ndarray
    group: np.ndarray


def _allocate(groups: list, total: int) -> list[int]:
    """Strips per group, ∝ width, at least 3 each where the total allows it."""
    widths = np.array([hi - lo for lo, hi in groups])
    floor = 3 if total >= 3 * len(groups) else 1
    n = np.maximum(floor, np.floor(total * widths / widths.sum()).astype(int))
    while n.sum() > total and (n > floor).any():
        n[np.argmax(np.where(n > floor, n, -1))] -= 1
    while n.sum() < total:
        n[np.argmax(widths / n)] += 1
    return [int(v) for v in n]


def _make_layout(gap, groups: list, total: int, x_window: tuple[float, float]) -> _Layout:
    ys, ws, gs = [], [], []
    for g, ((lo, hi), n) in enumerate(zip(groups, _allocate(groups, total))):
        w = (hi - lo) / (2 * n)
        ys.append(lo + (2 * np.arange(n) + 1) * w)
        ws.append(np.full(n, w))
        gs.append(np.full(n, g))
    y, w, group = np.concatenate(ys), np.concatenate(ws), np.concatenate(gs)
    x_c, h_min = line_minima(gap, y, *x_window)
    return _Layout(list(groups), y, w, x_c, h_min, group)


@dataclass
class _NewtonState:
    p: np.ndarray
    c: np.ndarray
    approach: float
    iterations: int
    residual: float
    converged: bool
    history: list


def _newton(
    gap,
    lay: _Layout,
    e_star: float,
    load: float,
    p: np.ndarray,
    c: np.ndarray,
    approach: float,
    settings: StripSettings,
    scales: tuple[float, float],
) -> _NewtonState:
    """Damped Newton on the 2M + 1 collocation equations of one layout."""
    M = lay.y.size
    L, P = scales
    D = P * L / e_star  # displacement scale [m]
    pie = math.pi * e_star
    # A gap symmetric in x about one x_c for all strips has u(x_c − c) = u(x_c + c): the
    # minus edges are then left out of the influence evaluation (a third of the work).
    probe = 0.5 * max(float(np.max(c)), 1e-300)
    # (1e-9 relative: the numerically found minima x_c scatter at that level.)
    symmetric = bool(
        np.ptp(lay.x_c) <= 1e-9 * L
        and np.allclose(
            _eval_gap(gap, lay.x_c + probe, lay.y), _eval_gap(gap, lay.x_c - probe, lay.y), rtol=1e-9, atol=1e-12 * L
        )
    )
    n_sets = 2 if symmetric else 3
    yq = np.tile(lay.y, n_sets)

    def evaluate(p, c, d):
        xq = np.concatenate((lay.x_c, lay.x_c + c, lay.x_c - c)[:n_sets])
        infl = strip_influence(xq, yq, lay.x_c, lay.y, lay.w, c)
        if symmetric:
            infl = StripInfluence(
                cos2=np.concatenate((infl.cos2, infl.cos2[M:])),
                sin2=np.concatenate((infl.sin2, infl.sin2[M:])),
                sin1=np.concatenate((infl.sin1, -infl.sin1[M:])),
            )
        u = infl.cos2 @ (p * c) / pie
        h_plus = _eval_gap(gap, lay.x_c + c, lay.y)
        h_minus = h_plus if symmetric else _eval_gap(gap, lay.x_c - c, lay.y)
        r_centre = lay.h_min - d + u[:M]
        r_edge = 0.5 * (h_plus + h_minus) - d + 0.5 * (u[M : 2 * M] + u[2 * M :])
        r_load = math.pi * float((p * c * lay.w).sum()) - load
        res = np.concatenate((r_centre / D, r_edge / D, [r_load / load]))
        off = np.flatnonzero(~active)
        res[off] = p[off] / P  # an opened strip: p_k = 0, c_k frozen
        res[M + off] = (c[off] - c_fixed[off]) / L
        return res, infl, u

    def jacobian(p, c, infl):
        J = np.zeros((2 * M + 1, 2 * M + 1))
        ux = -(infl.sin1 @ p) / pie  # ∂u/∂x at every query point
        slope_p = gap_slope_x(gap, lay.x_c + c, lay.y, c)
        slope_m = gap_slope_x(gap, lay.x_c - c, lay.y, c)
        # Rows: centre, edge, load; columns: p (scaled P), c (scaled L), δ (scaled D).
        J[:M, :M] = infl.cos2[:M] * c[None, :] / pie * P / D
        J[:M, M : 2 * M] = infl.sin2[:M] * p[None, :] / pie * L / D
        cos2_e = 0.5 * (infl.cos2[M : 2 * M] + infl.cos2[2 * M :])
        sin2_e = 0.5 * (infl.sin2[M : 2 * M] + infl.sin2[2 * M :])
        J[M : 2 * M, :M] = cos2_e * c[None, :] / pie * P / D
        J[M : 2 * M, M : 2 * M] = sin2_e * p[None, :] / pie * L / D
        own = 0.5 * (slope_p - slope_m) + 0.5 * (ux[M : 2 * M] - ux[2 * M :])
        J[M + np.arange(M), M + np.arange(M)] += own * L / D
        J[: 2 * M, 2 * M] = -1.0
        J[2 * M, :M] = math.pi * c * lay.w / load * P
        J[2 * M, M : 2 * M] = math.pi * p * lay.w / load * L
        off = np.flatnonzero(~active)
        J[off, :] = 0.0
        J[M + off, :] = 0.0
        J[off, off] = 1.0
        J[M + off, M + off] = 1.0
        return J

    # Strips whose half-length collapses while Newton runs have opened (a neck between
    # patches): they leave the system as p_k = 0 with c_k frozen (the DESIGN's "strips whose
    # gap stays open carry p_k = 0"); the next layout splits the patch there.
    active = np.ones(M, dtype=bool)
    c_fixed = np.zeros(M)
    # Only interior strips may open this way; patch ends are the layout loop's business.
    interior = np.zeros(M, dtype=bool)
    for g in np.unique(lay.group):
        idx = np.flatnonzero(lay.group == g)
        interior[idx[2:-2]] = True
    history = []
    res, infl, _ = evaluate(p, c, approach)
    norm = float(np.linalg.norm(res))
    converged = False
    it = 0
    stalled_from = 0
    update = math.inf
    for _ in range(settings.max_iterations):
        it += 1
        J = jacobian(p, c, infl)
        try:
            step = np.linalg.solve(J, -res)
        except np.linalg.LinAlgError:
            break
        dp, dc, dd = step[:M] * P, step[M : 2 * M] * L, step[2 * M] * D
        # Keep every half-length positive: never shrink one by more than 80 % in a step.
        shrink = np.where(dc < 0, -0.8 * c / np.where(dc < 0, dc, -1.0), np.inf)
        lam = min(1.0, float(shrink.min()))
        while True:
            p_n, c_n, d_n = p + lam * dp, c + lam * dc, approach + lam * dd
            res_n, infl_n, _ = evaluate(p_n, c_n, d_n)
            norm_n = float(np.linalg.norm(res_n))
            if norm_n <= (1.0 - 1e-4 * lam) * norm or lam < 1e-3 or norm_n < settings.tolerance:
                break
            lam *= 0.5
        p, c, approach, res, infl, norm = p_n, c_n, d_n, res_n, infl_n, norm_n
        update = float(np.max(np.abs(lam * step)))
        history.append(norm)
        collapsed = active & interior & (c < 1e-3 * c.max())
        if collapsed.any() and active.sum() - collapsed.sum() >= 3:
            active &= ~collapsed
            c_fixed[collapsed] = c[collapsed]
            p = np.where(collapsed, 0.0, p)
            res, infl, _ = evaluate(p, c, approach)
            norm = float(np.linalg.norm(res))
            stalled_from = len(history)
            continue
        if len(history) - stalled_from > 8 and norm > 0.5 * history[-9]:
            break  # stagnating: this layout has no solution nearby
        # The quadrature rule moves with c (it is graded at θ*), so the residual has a floor
        # near 1e-10 that the analytic Jacobian does not see: stop on either measure.
        if update < settings.tolerance or norm < settings.tolerance:
            converged = True
            break
    return _NewtonState(p, c, approach, it, norm, converged, history)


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


def _new_groups(lay: _Layout, p: np.ndarray, c: np.ndarray, memory: dict) -> tuple[list, float]:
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


def _split_necks(lay: _Layout, q: np.ndarray) -> list | None:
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


def _after_failure(failed: _Layout, good: _Layout | None, memory: dict) -> list:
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


def _interpolate(lay_old: _Layout, p: np.ndarray, c: np.ndarray, lay_new: _Layout) -> tuple[np.ndarray, np.ndarray]:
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


def strip_solution(
    gap,
    e_star: float,
    load: float,
    *,
    settings: StripSettings | None = None,
    curvatures: tuple[float, float] | None = None,
    sample: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[ContactResult, StripSet]:
    """Solve the normal contact with the paper's strip method (load controlled).

    Args:
        gap: undeformed gap, callable h(x, y) [m] with ``window(load, e_star, margin)``
            (:mod:`tcontact.gaps`).
        e_star: contact modulus E* [Pa].
        load: normal force Q [N].
        settings: discretisation and iteration settings (:class:`StripSettings`).
        curvatures: relative curvatures (A, B) [1/m] at the initial contact point, used
            only to start from KPEC instead of KP when given.
        sample: cell centres (x (nx,), y (ny,)) [m] to sample the pressure field on
            (e.g. the grid solver's, for point-by-point comparison).

    Returns:
        (result, strips): a :class:`ContactResult` with method "strip", ``strips`` = M, the patch summary
        from the strip data, the pressure field and a Newton :class:`Convergence` record
        (iterations summed over all layouts; ``residual`` the final scaled residual norm),
        and the :class:`StripSet` of the solution.

    Raises:
        InvalidInputError: bad load, modulus, settings or gap.
        NoContactError: no patch is found.
        NotConvergedError: Newton or the layout loop did not converge (result attached).
    """
    from .kik_piotrowski import kp_initial

    start = time.perf_counter()
    settings = settings or StripSettings()
    e_star = require_finite_positive("contact modulus E*", e_star, "Pa")
    load = require_finite_positive("normal load Q", load, "N")
    window = gap_window(gap, load, e_star, settings.margin)
    x_window = (window.x_min, window.x_max)

    init = kp_initial(gap, e_star, load, window, curvatures=curvatures)
    x_window = init.solution.lines.x_window  # KP may have enlarged the window
    # KP's patches are usually wider in y than the elastic ones; strips outside the true
    # patch would need tension and make the collocation equations singular. Start inside
    # (shrunk about each patch centre) and let the end extrapolation grow the patches.
    groups = _shrink(init.groups, 0.95)
    L = max(hi - lo for lo, hi in init.groups)
    P = load / (L * L)
    lay = _make_layout(gap, groups, settings.strips, x_window)
    p, c = init.line_values(lay.y, lay.x_c, lay.h_min, gap, x_window)
    approach = init.approach
    its, history, layouts, retries = 0, [], 0, 0
    state = prev = None
    move = math.inf
    memory: dict = {}
    for _ in range(settings.max_layouts):
        layouts += 1
        state = _newton(gap, lay, e_star, load, p, c, approach, settings, (L, P))
        its += state.iterations
        history += state.history
        if not state.converged or not _healthy(state):
            if retries >= 12:
                break
            # Newton failed on this layout (a patch end too far out): pull the ends in.
            retries += 1
            lay = _make_layout(
                gap, _after_failure(lay, None if prev is None else prev[0], memory), settings.strips, x_window
            )
            if prev is None:
                p, c = init.line_values(lay.y, lay.x_c, lay.h_min, gap, x_window)
                approach = init.approach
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
        lay_new = _make_layout(gap, groups_new, settings.strips, x_window)
        p, c = _interpolate(lay, state.p, state.c, lay_new)
        approach = state.approach
        lay = lay_new
    if prev is not None:
        lay, state = prev  # the last good layout and its solution (a relayout may follow it)
    converged = bool(state.converged and move < settings.end_tolerance)
    strips = StripSet(
        y=lay.y, half_width=lay.w, x_centre=lay.x_c, half_length=state.c, amplitude=state.p, group=lay.group
    )
    summary = strips.summary(state.approach)
    conv = Convergence(
        iterations=its,
        residual=state.residual,
        residual_history=np.asarray(history),
        converged=converged,
        tolerance=settings.tolerance,
        wall_time=time.perf_counter() - start,
    )
    result = ContactResult(
        method="strip",
        summary=summary,
        pressure=strips.field(sample, settings.cells),
        convergence=conv,
        wall_time=time.perf_counter() - start,
        strips=strips.count,
    )
    if not converged:
        why = (
            f"Newton stopped at residual {state.residual:.3g} after {state.iterations} iterations"
            if not state.converged
            else f"patch ends still moved by {move:.2g} of the width after {layouts} layouts"
        )
        raise NotConvergedError(f"the strip method did not converge: {why}", result)
    return result, strips


def solve_strip(gap, e_star: float, load: float, **kwargs) -> ContactResult:
    """The strip method's :class:`ContactResult`; see :func:`strip_solution` for arguments."""
    return strip_solution(gap, e_star, load, **kwargs)[0]


def with_strips(settings, default, strips: int | None):
    """``settings`` (or ``default()`` when None) with its ``strips`` replaced when given."""
    from dataclasses import replace

    settings = default() if settings is None else settings
    return settings if strips is None else replace(settings, strips=strips)


@register("strip")
def _strip_method(
    problem: NormalProblem, strips: int | None = None, settings: StripSettings | None = None, sample=None
) -> ContactResult:
    return solve_strip(
        problem.gap,
        problem.e_star,
        required_load(problem, "strip"),
        settings=with_strips(settings, StripSettings, strips),
        curvatures=problem.curvatures,
        sample=sample,
    )


# The KP methods register themselves on import; importing them here keeps one entry point.
from . import kik_piotrowski as _kik_piotrowski  # noqa: E402,F401

__all__ = [
    "StripInfluence",
    "StripSet",
    "StripSettings",
    "line_minima",
    "solve_strip",
    "strip_displacement",
    "strip_influence",
    "strip_solution",
]
