"""Love's closed form for uniform pressure on a rectangle: stresses and displacements in depth.

Uniform pressure p on the rectangle x1 <= ξ <= x2, y1 <= η <= y2 of the surface z = 0 of an
elastic half-space (z into the body). Love (1929, Phil. Trans. R. Soc. A 228, 377–420)
writes the field with the two potentials (Johnson, *Contact Mechanics*, 1985, §3.2,
eqs. 3.9–3.12)

    ψ1 = ∫∫ p ln(ρ + z) dξ dη,   ψ = ∂ψ1/∂z = ∫∫ p / ρ dξ dη,   ρ² = X² + Y² + z²,

with X = x − ξ, Y = y − η, and (tension positive, G = E / (2(1 + ν)))

    σx  = [2ν ∂ψ/∂z − z ∂²ψ/∂x² − (1 − 2ν) ∂²ψ1/∂x²] / 2π
    σy  = [2ν ∂ψ/∂z − z ∂²ψ/∂y² − (1 − 2ν) ∂²ψ1/∂y²] / 2π
    σz  = [∂ψ/∂z − z ∂²ψ/∂z²] / 2π
    τxy = −[(1 − 2ν) ∂²ψ1/∂x∂y + z ∂²ψ/∂x∂y] / 2π
    τxz = −z ∂²ψ/∂x∂z / 2π,      τyz = −z ∂²ψ/∂y∂z / 2π
    ux  = −[(1 − 2ν) ∂ψ1/∂x + z ∂ψ/∂x] / 4πG   (uy likewise)
    uz  = [2(1 − ν) ψ − z ∂ψ/∂z] / 4πG.

For uniform p every derivative is a double difference over the four corners,
D[f] = f(x − x1, y − y1) − f(x − x2, y − y1) − f(x − x1, y − y2) + f(x − x2, y − y2), of a
corner function f(X, Y, z) obtained by integrating the point-load kernels in closed form
(derived here; terms depending on X or Y alone cancel in D and are dropped):

    ∂ψ/∂z      → −atan(XY / (zρ))                 ∂²ψ/∂z²   → XY/ρ · (1/(X² + z²) + 1/(Y² + z²))
    ∂²ψ/∂x²    → X / (ρ (ρ + Y))                  ∂²ψ/∂y²   → Y / (ρ (ρ + X))
    ∂²ψ/∂x∂y   → 1 / ρ                            ∂²ψ/∂x∂z  → z / (ρ (ρ + Y))   (y∂z: X ↔ Y)
    ∂²ψ1/∂x²   → atan(XY (ρ − z) / (X² ρ + z Y²))  (∂²ψ1/∂y²: X ↔ Y)
    ∂²ψ1/∂x∂y  → ln(ρ + z)
    ψ          → X asinh(Y/√(X² + z²)) + Y asinh(X/√(Y² + z²)) − z atan(XY / (zρ))
    ∂ψ/∂x      → asinh(Y/√(X² + z²))               (∂ψ/∂y: X ↔ Y)
    ∂ψ1/∂x     → Y ln(ρ + z) + z asinh(Y/√(X² + z²)) + X atan(XY (ρ − z) / (X² ρ + z Y²))

The arctangents are evaluated as atan2 with a non-negative second argument (so z = 0 gives
±π/2 inside), ρ − z as (X² + Y²)/(ρ + z) and 1/(ρ + Y) as (ρ − Y)/(X² + z²) for Y < 0, to
avoid cancellation. Points on the surface z = 0 exactly above a cell edge are singular.
The test suite checks every component against a numerical quadrature of Boussinesq's
point-load solution over the rectangle.
"""

from __future__ import annotations

import numpy as np

#: Order of the six stress components in every ``(..., 6)`` array of this package.
COMPONENTS: tuple[str, ...] = ("xx", "yy", "zz", "yz", "xz", "xy")


def inv_rho_plus(rho: np.ndarray, t: np.ndarray, s2: np.ndarray) -> np.ndarray:
    """1/(ρ + t) without cancellation for t < 0 (s2 = ρ² − t²)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(t >= 0.0, 1.0 / (rho + t), (rho - t) / s2)


def _corner_stress(X: np.ndarray, Y: np.ndarray, z: np.ndarray) -> dict[str, np.ndarray]:
    """Corner functions of the potential derivatives the stresses need (unit pressure)."""
    sx2 = X * X + z * z
    sy2 = Y * Y + z * z
    rho = np.sqrt(X * X + Y * Y + z * z)
    ly = inv_rho_plus(rho, Y, sx2)
    lx = inv_rho_plus(rho, X, sy2)
    xy = X * Y
    r2 = X * X + Y * Y
    with np.errstate(divide="ignore", invalid="ignore"):
        return {
            "psi_z": -np.arctan2(xy, z * rho),
            "psi_zz": xy / rho * (1.0 / sx2 + 1.0 / sy2),
            "psi_xx": X / rho * ly,
            "psi_yy": Y / rho * lx,
            "psi_xy": 1.0 / rho,
            "psi_xz": z / rho * ly,
            "psi_yz": z / rho * lx,
            "psi1_xx": np.arctan2(xy * r2, (rho + z) * (X * X * rho + z * Y * Y)),
            "psi1_yy": np.arctan2(xy * r2, (rho + z) * (Y * Y * rho + z * X * X)),
            "psi1_xy": np.log(rho + z),
        }


def double_difference(fn, x: np.ndarray, y: np.ndarray, z: np.ndarray, a: float, b: float) -> dict:
    """D[f] for the rectangle |ξ| <= a, |η| <= b, for every corner function ``fn`` returns."""
    out: dict[str, np.ndarray] = {}
    for sx, sy, sign in ((a, b, 1.0), (-a, b, -1.0), (a, -b, -1.0), (-a, -b, 1.0)):
        # X = x − ξ at the corner ξ = −sx, η = −sy: + at (x1, y1) and (x2, y2), − at the others
        values = fn(x + sx, y + sy, z)
        for key, v in values.items():
            out[key] = out.get(key, 0.0) + sign * v
    return out


def rectangle_stress(x, y, z, a: float, b: float, poisson: float) -> np.ndarray:
    """Stress at (x, y, z) [m] from unit uniform pressure on the rectangle |ξ| <= a, |η| <= b.

    Args:
        x, y, z: broadcastable arrays of field-point coordinates relative to the rectangle's
            centre [m], z >= 0 into the body.
        a, b: half-widths of the rectangle along x and y [m].
        poisson: Poisson's ratio ν of the half-space [-].

    Returns:
        array of shape ``broadcast.shape + (6,)``, components :data:`COMPONENTS`, stress per
        unit pressure [Pa/Pa], tension positive.
    """
    x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (x, y, z)))
    d = double_difference(_corner_stress, x, y, z, a, b)
    nu = float(poisson)
    c = 1.0 / (2.0 * np.pi)
    out = np.empty(x.shape + (6,))
    out[..., 0] = c * (2 * nu * d["psi_z"] - z * d["psi_xx"] - (1 - 2 * nu) * d["psi1_xx"])
    out[..., 1] = c * (2 * nu * d["psi_z"] - z * d["psi_yy"] - (1 - 2 * nu) * d["psi1_yy"])
    out[..., 2] = c * (d["psi_z"] - z * d["psi_zz"])
    out[..., 3] = -c * z * d["psi_yz"]
    out[..., 4] = -c * z * d["psi_xz"]
    out[..., 5] = -c * ((1 - 2 * nu) * d["psi1_xy"] + z * d["psi_xy"])
    # terms z·f with f singular only at z = 0 on an edge: z = 0 makes them vanish
    return out


def corner_terms(X: np.ndarray, Y: np.ndarray, z: np.ndarray):
    """The terms every displacement corner function is built of, at corner offsets (X, Y) and depth z [m].

    Returns (rho, xy, r2, ay, ax), each of the broadcast shape: ρ = |(X, Y, z)|, X·Y, X² + Y²,
    asinh(Y / √(X² + z²)) and asinh(X / √(Y² + z²)) (0/0 on an edge at z = 0 left as NaN for
    the caller's terms, which vanish there).
    """
    rho = np.sqrt(X * X + Y * Y + z * z)
    with np.errstate(divide="ignore", invalid="ignore"):
        ay = np.arcsinh(Y / np.sqrt(X * X + z * z))
        ax = np.arcsinh(X / np.sqrt(Y * Y + z * z))
    return rho, X * Y, X * X + Y * Y, ay, ax


def _corner_displacement(X: np.ndarray, Y: np.ndarray, z: np.ndarray) -> dict[str, np.ndarray]:
    """Corner functions of ψ, its first derivatives and those of ψ1 (unit pressure)."""
    rho, xy, r2, ay, ax = corner_terms(X, Y, z)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = np.arctan2(xy, z * rho)
        return {
            "psi": X * ay + Y * ax - z * at,
            "psi_x": ay,
            "psi_y": ax,
            "psi_z": -at,
            "psi1_x": Y * np.log(rho + z) + z * ay + X * np.arctan2(xy * r2, (rho + z) * (X * X * rho + z * Y * Y)),
            "psi1_y": X * np.log(rho + z) + z * ax + Y * np.arctan2(xy * r2, (rho + z) * (Y * Y * rho + z * X * X)),
        }


def rectangle_displacement(x, y, z, a: float, b: float, poisson: float, young: float) -> np.ndarray:
    """Displacement at (x, y, z) [m] from unit uniform pressure on the rectangle |ξ| <= a, |η| <= b.

    Returns an array of shape ``broadcast.shape + (3,)`` (ux, uy, uz) [m per Pa], uz positive
    into the body; ``young`` is E [Pa] of the half-space.
    """
    x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (x, y, z)))
    d = double_difference(_corner_displacement, x, y, z, a, b)
    nu = float(poisson)
    c = (1.0 + nu) / (2.0 * np.pi * float(young))  # 1/(4πG)
    out = np.empty(x.shape + (3,))
    out[..., 0] = -c * ((1 - 2 * nu) * d["psi1_x"] + z * d["psi_x"])
    out[..., 1] = -c * ((1 - 2 * nu) * d["psi1_y"] + z * d["psi_y"])
    out[..., 2] = c * (2 * (1 - nu) * d["psi"] - z * d["psi_z"])
    return out
