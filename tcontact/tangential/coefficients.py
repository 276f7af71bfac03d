"""Kalker's creepage coefficients C11, C22, C23 of the linear theory of rolling contact.

Linear theory (full adhesion, vanishing creepage) on an elliptic patch with semi-axes a
(rolling direction x) and b (lateral y), combined shear modulus G (Kalker 1967; Kalker,
*Three-dimensional elastic bodies in rolling contact*, 1990, Table E.3):

    Fx = −G a b C11 ξ,     Fy = −G a b (C22 η + √(ab) C23 φ).

The table (copied into ``data/kalker_creepage_coefficients.csv`` from Kalker 1990, Table E.3)
gives the coefficients for a/b = 0.1 … 1 and b/a = 1 … 0.1 at ν = 0, 0.25, 0.5.
:func:`creepage_coefficients` interpolates it: piecewise-cubic (PCHIP) in t = ln(a/b), which
maps both halves of the table onto one monotone axis, and quadratically (Lagrange, through the
three columns) in ν. Below a/b = 0.1 it uses the leading terms of Kalker's asymptotics for
slender patches elongated laterally (a/b → 0): C11 → π²/(4(1 − ν)), C22 → π²/4 and
C23 ∝ √(a/b), joined continuously to the table at a/b = 0.1 (C11, C22 linearly in a/b towards
their limits, C23 as C23(0.1)·√(10 a/b)). Beyond b/a = 0.1 (patches elongated along the
rolling direction) it refuses: the table has no asymptotics there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import InvalidInputError

#: Poisson's ratios of the table's columns.
TABLE_NU = (0.0, 0.25, 0.5)
#: Smallest tabulated a/b and largest (b/a = 0.1).
TABLE_RATIO_MIN, TABLE_RATIO_MAX = 0.1, 10.0


@dataclass(frozen=True)
class CreepageCoefficients:
    """Kalker's coefficients for one shape and Poisson's ratio (all dimensionless)."""

    c11: float
    c22: float
    c23: float


@lru_cache(maxsize=1)
def kalker_table() -> tuple[np.ndarray, np.ndarray]:
    """(a/b, values) of Kalker's Table E.3: a/b ascending, shape (19,); values (19, 3, 3).

    values[k, c, n]: coefficient c (C11, C22, C23) at ν = TABLE_NU[n].
    """
    text = resources.files("tcontact.tangential").joinpath("data/kalker_creepage_coefficients.csv").read_text()
    rows = [line.split(",") for line in text.splitlines() if line and not line.startswith(("#", "ratio_kind"))]
    ratios, values = [], []
    for row in rows:
        r = float(row[1])
        ratios.append(r if row[0] == "a/b" else 1.0 / r)
        values.append(np.array([float(v) for v in row[2:11]]).reshape(3, 3))
    order = np.argsort(ratios)
    return np.asarray(ratios)[order], np.asarray(values)[order]


def _quadratic_in_nu(values: np.ndarray, nu: float) -> np.ndarray:
    """Lagrange interpolation through ν = 0, 0.25, 0.5 along the last axis."""
    n0, n1, n2 = TABLE_NU
    w0 = (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2))
    w1 = (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2))
    w2 = (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1))
    return w0 * values[..., 0] + w1 * values[..., 1] + w2 * values[..., 2]


def creepage_coefficients(a: float, b: float, nu: float) -> CreepageCoefficients:
    """Kalker's C11, C22, C23 for semi-axes a (along x), b (along y) [m] and Poisson's ratio ν."""
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        raise InvalidInputError(f"semi-axes a = {a!r} m, b = {b!r} m must be finite and > 0")
    if not (0.0 <= nu <= 0.5):
        raise InvalidInputError(f"Poisson's ratio ν = {nu!r} must lie in [0, 0.5] for Kalker's table")
    g = a / b
    if g > TABLE_RATIO_MAX * (1 + 1e-12):
        raise InvalidInputError(
            f"a/b = {g:.4g} (b/a = {1 / g:.4g}) is outside Kalker's table (b/a >= 0.1): "
            "the patch is too long in the rolling direction"
        )
    ratios, values = kalker_table()
    at_nu = _quadratic_in_nu(values, nu)  # (19, 3)
    if g >= TABLE_RATIO_MIN:
        c = PchipInterpolator(np.log(ratios), at_nu, axis=0)(math.log(g))
        return CreepageCoefficients(float(c[0]), float(c[1]), float(c[2]))
    edge = at_nu[0]
    frac = g / TABLE_RATIO_MIN
    c11_0 = math.pi**2 / (4.0 * (1.0 - nu))
    c22_0 = math.pi**2 / 4.0
    return CreepageCoefficients(
        c11=c11_0 + (edge[0] - c11_0) * frac,
        c22=c22_0 + (edge[1] - c22_0) * frac,
        c23=edge[2] * math.sqrt(frac),
    )
