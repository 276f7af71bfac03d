"""Cerruti's influence coefficients of uniform tangential traction on a rectangular cell.

A tangential point force (Q_x, Q_y) on the surface of an elastic half-space displaces the
surface tangentially by (Cerruti 1882; Johnson, *Contact Mechanics*, 1985, eq. 3.86)

    u_i = 1/(2πG) · [(1 − ν)/ρ · δ_ij + ν x_i x_j / ρ³] · Q_j,      i, j ∈ {x, y}.

For two quasi-identical bodies loaded by equal and opposite tractions the relative
displacement u = u⁽¹⁾ − u⁽²⁾ is twice that, with the combined moduli 1/G = ½(1/G₁ + 1/G₂),
ν/G = ½(ν₁/G₁ + ν₂/G₂) (Kalker, *Three-dimensional elastic bodies in rolling contact*, 1990,
§1.5):

    u_i = 1/(πG) ∫∫ [(1 − ν)/ρ · δ_ij + ν x_i x_j / ρ³] q_j dA.

Integrating over the cell |x'| <= dx/2, |y'| <= dy/2 (derived here; the normal part is Love's
integral of :mod:`tcontact.halfspace.influence`) uses the antiderivatives

    ∫∫ 1/ρ      = X·asinh(Y/|X|) + Y·asinh(X/|Y|),
    ∫∫ X²/ρ³    = Y·asinh(X/|Y|),
    ∫∫ Y²/ρ³    = X·asinh(Y/|X|),
    ∫∫ X·Y/ρ³   = −ρ,

(up to terms in X or Y alone, which cancel in the double difference over the four corners).
So A_xx = [(1 − ν)·X asinh(Y/|X|) + Y asinh(X/|Y|)]/π, A_yy the same with X ↔ Y, and
A_xy = A_yx = −ν ρ/π, each taken as the corner difference F(x+a, y+b) − F(x−a, y+b) −
F(x+a, y−b) + F(x−a, y−b). The tests check every coefficient against numerical quadrature
of Cerruti's point-force solution. A_xx and A_yy are even in x and y, A_xy is odd in each
(so even under (x, y) → (−x, −y)): the 2 × 2 operator is symmetric.
"""

from __future__ import annotations

import numpy as np


def _x_asinh_y(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """X·asinh(Y/|X|), 0 where X = 0."""
    absx = np.abs(X)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(absx > 0, X * np.arcsinh(Y / np.where(absx > 0, absx, 1.0)), 0.0)


def _corner_difference(func, x: np.ndarray, y: np.ndarray, a: float, b: float) -> np.ndarray:
    return func(x + a, y + b) - func(x - a, y + b) - func(x + a, y - b) + func(x - a, y - b)


def cerruti_influence(
    x: np.ndarray, y: np.ndarray, dx: float, dy: float, nu: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Relative tangential displacement at (x, y) [m] due to unit traction on a dx × dy cell at 0.

    Returns (A_xx, A_yy, A_xy) multiplied by the combined shear modulus G: u_x = (A_xx q_x +
    A_xy q_y)/G, u_y = (A_xy q_x + A_yy q_y)/G [m] for tractions q [Pa]. Broadcasts over x, y.
    """
    a, b = 0.5 * float(dx), 0.5 * float(dy)
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)

    def fxx(X, Y):
        return (1.0 - nu) * _x_asinh_y(X, Y) + _x_asinh_y(Y, X)

    def fyy(X, Y):
        return _x_asinh_y(X, Y) + (1.0 - nu) * _x_asinh_y(Y, X)

    def fxy(X, Y):
        return -nu * np.hypot(X, Y)

    axx = _corner_difference(fxx, x, y, a, b) / np.pi
    ayy = _corner_difference(fyy, x, y, a, b) / np.pi
    axy = _corner_difference(fxy, x, y, a, b) / np.pi
    return axx, ayy, axy
