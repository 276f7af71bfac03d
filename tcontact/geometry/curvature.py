"""Curvature of point profiles: a local least-squares fit over a physically chosen length.

Differentiating an interpolating spline twice amplifies the last digit of the points: on
0.1 mm points rounded to 1 nm (the shipped ``s1002.csv``/``uic60.csv``) the spline
curvature is off by ~0.4 /m, i.e. 10 % of the 60E1 crown curvature 1/300 mm. Curvature is
therefore taken from its own estimate, separate from the interpolation used for the gap.

Method (a local polynomial regression, e.g. Fan & Gijbels 1996, *Local Polynomial
Modelling*, ch. 3; Savitzky & Golay 1964 for equally spaced data): around each point the
points within ±W/2 of arc length are rotated into the frame of the window's chord (t along,
n across) and a cubic n(t) = a0 + a1 t + a2 t² + a3 t³ is fitted by least squares; the
signed curvature there is κ = 2 a2 / (1 + a1²)^(3/2). Working in the chord frame keeps the
fit well-posed on steep flanks (a 70° flange face), where a fit of z(y) would need a
polynomial for a near-vertical curve.

Error of the estimate, per point (all [1/m]):
- noise: the standard error of 2 a2 from the fit's covariance with the point scatter
  σ = max(σ̂, residual rms), σ̂ from fourth differences (:func:`point_noise`); for
  uniform points, σ_κ ≈ 2 √(180 h / W) σ / W² (h the spacing);
- jump: cubic fits on the half windows before and after the point, each evaluated at the
  point, differ from each other and from the centred fit by about the curvature jump of a
  joint of arcs or a kink within the window; on smooth parts only by O(κ'' W²); the part of
  the largest of the three differences beyond twice the one-sided fits' combined standard
  error from σ̂ counts, halved; off-centre blends of a jump (noisy data, long windows) show
  as the difference to a centred fit over W/2 (which reaches the jump less), counted beyond
  twice that fit's standard error, halved;
- bias on an arc of radius R: the t⁴ term of the circle raises a2 by (3/56)(W/R)² (a cubic
  fitted on a uniform symmetric window to n = t²/2R + t⁴/8R³).
The estimate ``error`` is 2 σ_κ + jump/2 + bias.

Window W (:func:`curvature_windows`): the length at which the point noise gives
σ_κ = 0.03 /m (1 % of 1/300 mm), at least 2 mm and 8 point spacings, at most 20 mm (the
width of a wheel/rail contact patch: Hertz needs the curvature averaged over about that
anyway), and at most 0.4 |R| so that the arc bias stays below 0.9 %.
"""

from __future__ import annotations

import math

import numpy as np

MM = 1e-3

#: Curvature noise the automatic window aims at [1/m].
TARGET_NOISE = 0.03
#: Window limits [m].
WINDOW_MIN = 2.0 * MM
WINDOW_MAX = 20.0 * MM
#: Largest window as a fraction of the local radius (arc bias (3/56)·0.4² = 0.86 %).
WINDOW_PER_RADIUS = 0.4
#: Tolerance of a trusted curvature: error <= TRUST_RELATIVE·|κ| + TRUST_ABSOLUTE.
TRUST_RELATIVE = 0.05
TRUST_ABSOLUTE = 0.1  # 1/m: a radius of 10 m


def point_noise(y: np.ndarray, z: np.ndarray) -> float:
    """Estimate of the point scatter σ [m] from fourth differences of z (robust, MAD based).

    On a (nearly) uniform grid Δ⁴z of white noise has standard deviation √70 σ; a smooth
    profile contributes h⁴ z'''' which is negligible at sub-mm spacing.
    """
    if y.size < 9:
        return 0.0
    d4 = np.diff(z, 4)
    mad = np.median(np.abs(d4 - np.median(d4)))
    return float(1.4826 * mad / math.sqrt(70.0))


def arc_length(y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Cumulative polyline length [m] of the points, shape (n,), starting at 0."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])


def _cubic_fit(y, z, lo, hi, noise):
    """Cubic least-squares fit in the chord frame of points lo..hi−1 around each point i.

    Returns (κ_z at point i [1/m], its standard error [1/m] from the scatter max(σ̂, residual
    rms), its standard error from σ̂ alone [1/m]), each shape (n,).
    """
    n = y.size
    m = int(np.max(hi - lo))
    idx = lo[:, None] + np.arange(m)[None, :]
    w = (idx < hi[:, None]).astype(np.float64)
    idx = np.minimum(idx, n - 1)
    cy, cz = y[hi - 1] - y[lo], z[hi - 1] - z[lo]
    norm = np.hypot(cy, cz)
    c, sn = (cy / norm)[:, None], (cz / norm)[:, None]
    dy, dz = y[idx] - y[:, None], z[idx] - z[:, None]
    # Scale t by the window so that the normal equations stay well conditioned.
    scale = np.maximum(np.max(np.abs(dy * c + dz * sn) * w, axis=1), 1e-12)
    t = (dy * c + dz * sn) / scale[:, None]
    nn = (-dy * sn + dz * c) / scale[:, None]
    phi = np.stack([np.ones_like(t), t, t * t, t * t * t], axis=-1)  # (n, m, 4)
    a_inv = np.linalg.inv(np.einsum("imk,iml,im->ikl", phi, phi, w))
    coef = np.einsum("ikl,il->ik", a_inv, np.einsum("imk,im,im->ik", phi, nn, w))
    resid = (nn - np.einsum("imk,ik->im", phi, coef)) * w
    rms = np.sqrt((resid**2).sum(axis=1) / np.maximum(w.sum(axis=1) - 4.0, 1.0)) * scale
    sigma = np.maximum(noise, rms)
    factor = (1.0 + coef[:, 1] ** 2) ** 1.5
    kappa = 2.0 * coef[:, 2] / scale / factor
    unit = 2.0 * np.sqrt(a_inv[:, 2, 2]) / scale**2 / factor
    return kappa, sigma * unit, noise * unit


def _window_bounds(s, lo_s, hi_s, i0, i1):
    """Index bounds [lo, hi) of the points with lo_s <= s <= hi_s, widened to >= 5 points."""
    n = s.size
    lo = np.minimum(np.searchsorted(s, lo_s, side="left"), i0)
    hi = np.maximum(np.searchsorted(s, hi_s, side="right"), i1)
    short = hi - lo < 5
    # Four coefficients need at least five points: extend on the side the window allows.
    lo = np.where(short & (lo == i0), lo, np.where(short, np.clip(hi - 5, 0, n - 5), lo))
    hi = np.where(short, np.minimum(np.maximum(hi, lo + 5), n), hi)
    lo = np.where(hi - lo < 5, hi - 5, lo)
    return lo, hi


def local_fit(y: np.ndarray, z: np.ndarray, window, noise: float) -> tuple[np.ndarray, np.ndarray]:
    """Signed curvature κ_z = z''/(1+z'²)^(3/2) [1/m] and its error estimate [1/m] at each point.

    Args:
        y, z: points [m], shape (n,), y increasing.
        window: fit length W [m] along the arc, scalar or shape (n,).
        noise: point scatter σ̂ [m] (see :func:`point_noise`).

    Returns:
        (kappa, error), each shape (n,); see the module docstring for the error.
    """
    n = y.size
    s = arc_length(y, z)
    half = np.broadcast_to(0.5 * np.asarray(window, dtype=np.float64), (n,))
    i = np.arange(n)
    kappa, sigma, _ = _cubic_fit(y, z, *_window_bounds(s, s - half, s + half, i, i + 1), noise)
    # One-sided fits ending at the point: a curvature jump (joint of arcs, kink) shows as a
    # left/right difference beyond their noise; on smooth parts they differ by O(κ'' W²).
    k_left, _, s_left = _cubic_fit(y, z, *_window_bounds(s, s - half, s, i, i + 1), noise)
    k_right, _, s_right = _cubic_fit(y, z, *_window_bounds(s, s, s + half, i, i + 1), noise)
    spread = np.max(np.abs([k_left - k_right, kappa - k_left, kappa - k_right]), axis=0)
    jump = np.maximum(spread - 2.0 * np.hypot(s_left, s_right), 0.0)
    # Off-centre, a jump blended into the window shows against a centred fit over half the
    # window (which reaches it less); both are unbiased where κ varies linearly.
    k_half, _, s_half = _cubic_fit(y, z, *_window_bounds(s, s - 0.5 * half, s + 0.5 * half, i, i + 1), noise)
    jump = np.maximum(jump, np.abs(kappa - k_half) - 2.0 * s_half)
    bias = (3.0 / 56.0) * (2.0 * half) ** 2 * np.abs(kappa) ** 3
    return kappa, 2.0 * sigma + 0.5 * jump + bias


def noise_window(y: np.ndarray, noise: float) -> float:
    """Fit length W [m] at which point scatter ``noise`` [m] gives σ_κ = :data:`TARGET_NOISE`.

    From σ_κ ≈ 2 √(180 h / W) σ / W² (the standard error of 2 a2 for uniform points).
    """
    h = float(np.median(np.diff(y)))
    if noise <= 0.0:
        return 0.0
    return (2.0 * math.sqrt(180.0 * h) * noise / TARGET_NOISE) ** 0.4


def curvature_windows(y: np.ndarray, z: np.ndarray, noise: float, length: float | None = None) -> np.ndarray:
    """Fit length W [m] per point, shape (n,): ``length`` if given, else automatic.

    Automatic: max(noise window, 2 mm, 8 spacings), at most 20 mm, and at most 0.4 |R| of a
    first fit (keeps the arc bias < 0.9 %), but never below the 2 mm / 8-spacing floor.
    """
    if length is not None:
        return np.full(y.size, float(length))
    h = float(np.median(np.diff(y)))
    floor = max(WINDOW_MIN, 8.0 * h)
    base = min(max(noise_window(y, noise), floor), WINDOW_MAX)
    kappa, _ = local_fit(y, z, base, noise)
    limit = np.maximum(floor, WINDOW_PER_RADIUS / np.maximum(np.abs(kappa), 1e-12))
    return np.minimum(base, limit)


def trusted(kappa: np.ndarray, error: np.ndarray, y: np.ndarray) -> np.ndarray:
    """True where ``error`` <= 5 % |κ| + 0.1 /m and the points resolve the radius (spacing <= |R|/4)."""
    spacing = np.empty_like(y)
    spacing[1:-1] = 0.5 * (y[2:] - y[:-2])
    spacing[0], spacing[-1] = y[1] - y[0], y[-1] - y[-2]
    return (error <= TRUST_RELATIVE * np.abs(kappa) + TRUST_ABSOLUTE) & (spacing * np.abs(kappa) <= 0.25)
