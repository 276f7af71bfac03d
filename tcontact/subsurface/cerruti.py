"""Cerruti's closed form for uniform tangential traction on a rectangle: stresses and displacements.

Uniform traction qx (in +x, applied *to* the half-space) on the rectangle x1 <= ξ <= x2,
y1 <= η <= y2 of the surface z = 0 of an elastic half-space, z into the body. Cerruti's
solution in Love's potentials (Love 1929; Johnson, *Contact Mechanics*, 1985, §3.3,
eqs. 3.84–3.86): with Ω = z ln(ρ + z) − ρ (harmonic), ρ² = X² + Y² + z², X = x − ξ,
Y = y − η,

    F1 = ∫∫ qx Ω dξ dη,    F1_z = ψ1 = ∫∫ qx ln(ρ + z),    F1_zz = ψ = ∫∫ qx / ρ

(ψ1, ψ are Love's potentials of :mod:`tcontact.subsurface.rectangle` with qx in place of p),
the displacements are (G = E / (2(1 + ν)))

    4πG ux = 2 F1_zz + 2ν F1_xx − z F1_xxz
    4πG uy = 2ν F1_xy − z F1_xyz
    4πG uz = (1 − 2ν) F1_xz − z F1_xzz

(their point-force values are Johnson's eq. 3.86a). Hooke's law, with ∇²F1 = 0 to remove
the derivatives that cannot be reduced to corner terms, gives (tension positive)

    2π σx  = 2 ψ_x − 2ν F1_xyy + z (ψ1_xyy + ψ_xz)
    2π σy  = 2ν ψ_x + 2ν F1_xyy − z ψ1_xyy
    2π σz  = −z ψ_xz
    2π τxy = 2ν F1_xxy + ψ_y − z ψ1_xxy
    2π τxz = ψ_z − z ψ_xx
    2π τyz = −z ψ_xy

so that on the surface inside the loaded rectangle τxz → ψ_z/2π = −qx (the traction on
the body is t = −σ·e_z), σz = τyz = 0.

For uniform qx every term is a double difference D[f] over the four corners (as in
:mod:`tcontact.subsurface.rectangle`) of a corner function f(X, Y, z) with ∂²f/∂X∂Y equal
to the point-force kernel (terms in X or Y alone dropped). Besides Love's (ψ_x → asinh(Y/sx),
ψ_y → asinh(X/sy), ψ_z → −atan(XY/(zρ)), ψ_xx → X/(ρ(ρ + Y)), ψ_xy → 1/ρ,
ψ_xz → z/(ρ(ρ + Y)), with sx² = X² + z², sy² = Y² + z²) the Cerruti terms need, derived here
by integrating Ω's derivatives (Ω_x = −X/(ρ + z)):

    F1_xyy   → −Y / (ρ + z)              F1_xxy   → −X / (ρ + z)
    ψ1_xyy   → Y / (ρ (ρ + z))           ψ1_xxy   → X / (ρ (ρ + z))
    F1_xy    → Ω = z ln(ρ + z) − ρ       F1_xx    → −X asinh(Y/sx) + z Tx
    ψ1_xx    → Tx = atan(XY (ρ − z) / (X² ρ + z Y²))   (the integral ∫ X/(ρ + z) dY)

and the displacements use Love's ψ, ψ1_x, ψ1_xy corners. Traction qy is the same solution
with x and y exchanged (σx ↔ σy, τxz ↔ τyz, ux ↔ uy). The test suite checks every component
against a numerical quadrature of the point-force solution (Johnson eq. 3.87a) over the
rectangle, the equilibrium of the field and its surface values.
"""

from __future__ import annotations

import numpy as np

from .rectangle import corner_terms, double_difference, inv_rho_plus

#: How the components (xx, yy, zz, yz, xz, xy) map when x and y are exchanged.
SWAP_XY = (1, 0, 2, 4, 3, 5)


def _corner_stress(X: np.ndarray, Y: np.ndarray, z: np.ndarray) -> dict[str, np.ndarray]:
    """Corner functions of the potential derivatives of the qx stresses (unit traction)."""
    sx2 = X * X + z * z
    sy2 = Y * Y + z * z
    rho = np.sqrt(X * X + Y * Y + z * z)
    ly = inv_rho_plus(rho, Y, sx2)
    rz = rho + z
    with np.errstate(divide="ignore", invalid="ignore"):
        return {
            "psi_x": np.arcsinh(Y / np.sqrt(sx2)),
            "psi_y": np.arcsinh(X / np.sqrt(sy2)),
            "psi_z": -np.arctan2(X * Y, z * rho),
            "psi_xx": X / rho * ly,
            "psi_xy": 1.0 / rho,
            "psi_xz": z / rho * ly,
            "f1_xyy": -Y / rz,
            "f1_xxy": -X / rz,
            "psi1_xyy": Y / (rho * rz),
            "psi1_xxy": X / (rho * rz),
        }


def _qx_stress(x, y, z, a: float, b: float, nu: float) -> np.ndarray:
    d = double_difference(_corner_stress, x, y, z, a, b)
    c = 1.0 / (2.0 * np.pi)
    out = np.empty(x.shape + (6,))
    out[..., 0] = c * (2 * d["psi_x"] - 2 * nu * d["f1_xyy"] + z * (d["psi1_xyy"] + d["psi_xz"]))
    out[..., 1] = c * (2 * nu * d["psi_x"] + 2 * nu * d["f1_xyy"] - z * d["psi1_xyy"])
    out[..., 2] = -c * z * d["psi_xz"]
    out[..., 3] = -c * z * d["psi_xy"]
    out[..., 4] = c * (d["psi_z"] - z * d["psi_xx"])
    out[..., 5] = c * (2 * nu * d["f1_xxy"] + d["psi_y"] - z * d["psi1_xxy"])
    return out


def traction_stress(x, y, z, a: float, b: float, poisson: float, direction: str = "x") -> np.ndarray:
    """Stress at (x, y, z) [m] from unit uniform tangential traction on |ξ| <= a, |η| <= b.

    Args:
        x, y, z: broadcastable field-point coordinates relative to the rectangle's centre [m],
            z >= 0 into the body (z = 0 exactly above a cell edge is singular).
        a, b: half-widths of the rectangle along x and y [m].
        poisson: Poisson's ratio ν [-].
        direction: "x" for traction qx = 1 in +x, "y" for qy = 1 in +y, applied to the body.

    Returns:
        array ``broadcast.shape + (6,)``, components (xx, yy, zz, yz, xz, xy), stress per unit
        traction [Pa/Pa], tension positive; τxz → −qx on the surface inside the rectangle.
    """
    x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (x, y, z)))
    if direction == "x":
        return _qx_stress(x, y, z, a, b, float(poisson))
    if direction == "y":
        return _qx_stress(y, x, z, b, a, float(poisson))[..., list(SWAP_XY)]
    raise ValueError(f"direction must be 'x' or 'y', got {direction!r}")


def _corner_displacement(X: np.ndarray, Y: np.ndarray, z: np.ndarray) -> dict[str, np.ndarray]:
    """Corner functions of the qx displacements (unit traction)."""
    rho, xy, r2, ay, ax = corner_terms(X, Y, z)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = np.arctan2(xy * r2, (rho + z) * (X * X * rho + z * Y * Y))
        lg = np.log(rho + z)
        return {
            "psi": X * ay + Y * ax - z * np.arctan2(xy, z * rho),
            "f1_xx": -X * ay + z * tx,
            "psi1_xx": tx,
            "f1_xy": z * lg - rho,
            "psi1_xy": lg,
            "psi1_x": Y * lg + z * ay + X * tx,
            "psi_x": ay,
        }


def _qx_displacement(x, y, z, a: float, b: float, nu: float, young: float) -> np.ndarray:
    d = double_difference(_corner_displacement, x, y, z, a, b)
    c = (1.0 + nu) / (2.0 * np.pi * young)  # 1/(4πG)
    out = np.empty(x.shape + (3,))
    out[..., 0] = c * (2 * d["psi"] + 2 * nu * d["f1_xx"] - z * d["psi1_xx"])
    out[..., 1] = c * (2 * nu * d["f1_xy"] - z * d["psi1_xy"])
    out[..., 2] = c * ((1 - 2 * nu) * d["psi1_x"] - z * d["psi_x"])
    return out


def traction_displacement(x, y, z, a: float, b: float, poisson: float, young: float, direction: str = "x") -> np.ndarray:
    """Displacement (ux, uy, uz) [m per Pa] at (x, y, z) from unit uniform tangential traction
    on |ξ| <= a, |η| <= b (``direction`` as in :func:`traction_stress`); uz positive into the
    body; ``young`` is E [Pa]. Shape ``broadcast.shape + (3,)``."""
    x, y, z = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (x, y, z)))
    if direction == "x":
        return _qx_displacement(x, y, z, a, b, float(poisson), float(young))
    if direction == "y":
        return _qx_displacement(y, x, z, b, a, float(poisson), float(young))[..., [1, 0, 2]]
    raise ValueError(f"direction must be 'x' or 'y', got {direction!r}")
