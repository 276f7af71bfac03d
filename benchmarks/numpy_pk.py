"""Baseline: a plain numpy DC-FFT + Polonsky–Keer solver, kept only for side-by-side timing.

Same discretisation (Love coefficients on cell centres, linear convolution by zero-padding
to 2N), same algorithm and stopping rule as tcontact's grid solver, written the way a careful
home-made script would be: numpy.fft.rfft2/irfft2 on the padded grid, multi-pass numpy
array expressions, np.dot reductions.
"""

from __future__ import annotations

import numpy as np

from tcontact.halfspace.influence import love_influence


def kernel_spectrum(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    ly, lx = 2 * ny, 2 * nx
    oy = np.arange(ly)
    oy = np.where(oy < ny, oy, oy - ly)
    ox = np.arange(lx)
    ox = np.where(ox < nx, ox, ox - lx)
    k = love_influence(ox[None, :] * dx, oy[:, None] * dy, dx, dy)
    k[ny, :] = 0.0  # offset −ny is outside the linear-convolution range
    k[:, nx] = 0.0
    return np.fft.rfft2(k).real


def solve(h: np.ndarray, dx: float, dy: float, e_star: float, load: float, tol: float = 1e-8, max_iter: int = 2000):
    """Load-controlled PK on gap h (ny, nx) [m]; returns (pressure [Pa], approach [m], iterations)."""
    ny, nx = h.shape
    khat = kernel_spectrum(ny, nx, dx, dy) / e_star
    shape = (2 * ny, 2 * nx)

    def conv(f):
        return np.fft.irfft2(np.fft.rfft2(f, s=shape) * khat, s=shape)[:ny, :nx]

    area = dx * dy
    p = np.full(h.shape, load / (h.size * area))
    t = np.zeros_like(p)
    g_old, conjugate = 1.0, False
    for it in range(1, max_iter + 1):  # noqa: B007 (returned after the loop)
        g = conv(p) + h
        c = p > 0
        g -= g[c].mean()
        G = np.dot(g[c], g[c])
        t = np.where(c, g + (G / g_old if conjugate else 0.0) * t, 0.0)
        g_old = G
        r = conv(t)
        r -= r[c].mean()
        tau = np.dot(g[c], t[c]) / np.dot(r[c], t[c])
        p_old = p.copy()
        p = np.where(c, p - tau * t, 0.0)
        p[p < 0] = 0.0
        overlap = (~c) & (g < 0)
        conjugate = not overlap.any()
        p[overlap] -= tau * g[overlap]
        p *= load / (p.sum() * area)
        change = np.abs(p - p_old).sum() / p.sum()
        if change < tol:
            break
    g = conv(p) + h
    approach = g[p > 0].mean()
    return p, approach, it
