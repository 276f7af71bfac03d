"""Love's influence coefficients for uniform pressure on rectangular surface cells.

Uniform pressure p on the cell |x'| <= a, |y'| <= b of an elastic half-space pair with contact
modulus E* displaces the surface at (x, y) normally by (Love 1929; Johnson, *Contact
Mechanics*, §3.9)

    u = p / (π E*) · [F(x + a, y + b) − F(x − a, y + b) − F(x + a, y − b) + F(x − a, y − b)],
    F(X, Y) = X·asinh(Y/|X|) + Y·asinh(X/|Y|)       (each term 0 where its X or Y is 0).

The asinh form differs from Love's logarithms by terms in X or Y alone that cancel in the
double difference, and it avoids the cancellation of the logarithms far from the cell. This
numpy implementation is the test oracle of the Taichi kernel in ``tcontact.kernels``.
"""

from __future__ import annotations

import numpy as np


def _love_f(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    absx, absy = np.abs(X), np.abs(Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = np.where(absx > 0, X * np.arcsinh(Y / np.where(absx > 0, absx, 1.0)), 0.0)
        t2 = np.where(absy > 0, Y * np.arcsinh(X / np.where(absy > 0, absy, 1.0)), 0.0)
    return t1 + t2


def love_influence(x: np.ndarray, y: np.ndarray, dx: float, dy: float) -> np.ndarray:
    """Normal displacement at (x, y) [m] due to unit pressure on a dx × dy cell centred at 0.

    Returns u·E* [m·Pa/Pa = m], i.e. divide by E* [Pa] and multiply by the pressure [Pa].
    Broadcasts over x and y.
    """
    a, b = 0.5 * dx, 0.5 * dy
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    return (
        _love_f(x + a, y + b) - _love_f(x - a, y + b) - _love_f(x + a, y - b) + _love_f(x - a, y - b)
    ) / np.pi


def influence_matrix_block(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    """Coefficients for all offsets of an ny × nx grid, shape (2ny − 1, 2nx − 1).

    Entry [j + ny − 1, i + nx − 1] is the displacement·E* at offset (i·dx, j·dy).
    """
    jy = np.arange(-(ny - 1), ny) * dy
    ix = np.arange(-(nx - 1), nx) * dx
    return love_influence(ix[None, :], jy[:, None], dx, dy)


def direct_displacement(pressure: np.ndarray, dx: float, dy: float, e_star: float) -> np.ndarray:
    """O(N²) reference: u = Σ K(x_i − x_j) p_j / E* for pressure of shape (ny, nx) [Pa] → [m]."""
    ny, nx = pressure.shape
    block = influence_matrix_block(ny, nx, dx, dy)
    u = np.zeros_like(pressure, dtype=np.float64)
    for jy in range(ny):
        for ix in range(nx):
            pj = pressure[jy, ix]
            if pj != 0.0:
                u += pj * block[ny - 1 - jy : 2 * ny - 1 - jy, nx - 1 - ix : 2 * nx - 1 - ix]
    return u / e_star
