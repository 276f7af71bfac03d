"""Strip primitives shared by the strip method and Kik–Piotrowski / KPEC.

Both methods describe the pressure by M strips across y (lateral), strip k centred at y_k
with half-width w_k, semi-elliptic in x about the strip's gap minimum x_k::

    p(x, y) = p_k · √(1 − ((x − x_k)/c_k)²)      |x − x_k| <= c_k, |y − y_k| <= w_k,

after Johnson, *Contact Mechanics* (1985), §5.9 (slender strips) and Knothe & Le The Hung
(Comp. & Struct. 10(6), 1984, as cited by Piotrowski & Kik 2008) for the semi-elliptic strip
pressure. This module holds what both methods need: the influence integrals of such strips
on the elastic half-space, the strip set and its pressure field, the layout of strips over
the patches (intervals of y), the gap along strip lines (minima, slopes) and the gap's
search window.

Influence of a strip (derivation, not from a source): with x' = x_j + c_j·sin θ,

    u_j(x, y) = (p_j c_j / (π E*)) ∫_{−π/2}^{π/2} cos²θ · G(x − x', y − y_j) dθ,
    G(X, η)   = asinh((η + w_j)/|X|) − asinh((η − w_j)/|X|),

G being the y'-integral of 1/r over the strip in closed form (the Boussinesq displacement
u = (1/(π E*)) ∫ p/r dA, Johnson 1985, eq. 3.20). G has a logarithmic singularity at X = 0
when the point lies within the strip's width and a near-singularity of width w_j when it lies
just beside it; θ is therefore integrated by Gauss–Legendre on panels graded geometrically
towards θ* = asin((x − x_j)/c_j) on both sides (an hp-graded rule that integrates log
singularities to near machine precision). Newton Jacobians need only two more weights on the
same nodes: ∂u_j/∂c_j = (p_j/(πE*))∫sin²θ·G dθ (Leibniz rule on x' = x_j + c_j sin θ) and
∂u_j/∂x = −(p_j/(πE*))∫sin θ·G dθ (integration by parts). All SI: m, N, Pa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..gaps import Gap, Window
from ..results import PatchSummary, PressureField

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
# Strips laid over patches
# --------------------------------------------------------------------------------------


def allocate_strips(groups: list[tuple[float, float]], total: int) -> list[int]:
    """Strips per patch (interval of y [m]), ∝ width, at least 3 each where ``total`` allows."""
    widths = np.array([hi - lo for lo, hi in groups])
    floor = 3 if total >= 3 * len(groups) else 1
    n = np.maximum(floor, np.floor(total * widths / widths.sum()).astype(int))
    while n.sum() > total and (n > floor).any():
        n[np.argmax(np.where(n > floor, n, -1))] -= 1
    while n.sum() < total:
        n[np.argmax(widths / n)] += 1
    return [int(v) for v in n]


@dataclass(frozen=True)
class StripLayout:
    """Strips of equal width within each patch, on the gap's line minima; arrays shape (M,).

    Attributes:
        groups: the patches [(y_lo, y_hi)] [m], sorted.
        y: strip centre lines [m].
        w: strip half-widths [m].
        x_c: gap minimum along x on each line [m].
        h_min: the gap there [m].
        group: patch index of each strip.
    """

    groups: list
    y: np.ndarray
    w: np.ndarray
    x_c: np.ndarray
    h_min: np.ndarray
    group: np.ndarray


def lay_strips(gap: Gap, groups: list, total: int, x_window: tuple[float, float]) -> StripLayout:
    """``total`` strips over the patches ``groups`` (:func:`allocate_strips`), each patch cut
    into strips of equal width, with the line minima searched within ``x_window`` [m]."""
    ys, ws, gs = [], [], []
    for g, ((lo, hi), n) in enumerate(zip(groups, allocate_strips(groups, total))):
        w = (hi - lo) / (2 * n)
        ys.append(lo + (2 * np.arange(n) + 1) * w)
        ws.append(np.full(n, w))
        gs.append(np.full(n, g))
    y, w, group = np.concatenate(ys), np.concatenate(ws), np.concatenate(gs)
    x_c, h_min = line_minima(gap, y, *x_window)
    return StripLayout(list(groups), y, w, x_c, h_min, group)


# --------------------------------------------------------------------------------------
# Gap along strip lines
# --------------------------------------------------------------------------------------


def gap_window(gap: Gap, load: float, e_star: float, margin: float) -> Window:
    """The gap's window (protocol: ``window(load, e_star, margin)``), checked."""
    window = getattr(gap, "window", None)
    if window is None:
        raise InvalidInputError("the gap must provide window(load, e_star, margin) for the strip methods")
    return window(load, e_star, margin)


def line_minima(gap: Gap, y: np.ndarray, x_min: float, x_max: float, samples: int = 257) -> tuple[np.ndarray, np.ndarray]:
    """Gap minimum along x on each line y = y_k, found numerically.

    Samples h on ``samples`` points of [x_min, x_max], then refines the best sample twice
    by a parabola through it and its neighbours (exact for a gap quadratic in x).

    Returns:
        (x_c, h_min), both shape (M,) [m].
    """
    y = np.asarray(y, dtype=float)
    xs = np.linspace(x_min, x_max, samples)
    h = eval_gap(gap, xs[None, :], y[:, None])
    i = np.clip(np.argmin(h, axis=1), 1, samples - 2)
    x_c = xs[i]
    step = np.full(y.shape, xs[1] - xs[0])
    for _ in range(2):
        hm = eval_gap(gap, x_c - step, y)
        h0 = eval_gap(gap, x_c, y)
        hp = eval_gap(gap, x_c + step, y)
        curv = hp - 2.0 * h0 + hm
        shift = np.where(curv > 0, -0.5 * step * (hp - hm) / np.where(curv > 0, curv, 1.0), 0.0)
        x_c = np.clip(x_c + np.clip(shift, -step, step), x_min, x_max)
        step = step / 16.0
    return x_c, eval_gap(gap, x_c, y)


def eval_gap(gap: Gap, x, y) -> np.ndarray:
    """h(x, y) [m] at broadcast points (x, y) [m], checked finite; shape of the broadcast."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    h = np.asarray(gap(x, y), dtype=float)
    h = np.broadcast_to(h, x.shape)
    if not np.all(np.isfinite(h)):
        raise InvalidInputError("the gap is not finite on the strip lines: every gap value must be a finite length")
    return h


def gap_slope_x(gap: Gap, x: np.ndarray, y: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """∂h/∂x [-] at points (x, y) by central differences with step 1e-5·scale [m]."""
    d = 1e-5 * np.asarray(scale, dtype=float)
    return (eval_gap(gap, x + d, y) - eval_gap(gap, x - d, y)) / (2.0 * d)


__all__ = [
    "StripInfluence",
    "StripLayout",
    "StripSet",
    "allocate_strips",
    "eval_gap",
    "gap_slope_x",
    "gap_window",
    "lay_strips",
    "line_minima",
    "strip_displacement",
    "strip_influence",
]
