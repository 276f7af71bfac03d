"""Closed-form stresses on the axis of an elliptical Hertz contact.

The ellipsoidal pressure p0·√(1 − x²/a² − y²/b²) has the potential ψ = ∫∫ p/ρ dξ dη of a
flattened homogeneous ellipsoid (Kellogg, *Foundations of Potential Theory*, 1929, ch. VII;
Johnson, *Contact Mechanics*, 1985, §3.6):

    ψ = (π a b p0 / 2) ∫_λ^∞ [1 − x²/(a² + w) − y²/(b² + w) − z²/w] dw / Δ(w),
    Δ(w) = √((a² + w)(b² + w) w),   λ = z² on the axis x = y = 0.

On the axis the derivatives the stresses need reduce to Carlson's symmetric elliptic
integral R_D (Carlson, Numer. Algorithms 10, 1995; ``scipy.special.elliprd``), with
A = a² + z², B = b² + z²:

    ∂²ψ/∂x² = −π a b p0 · (2/3) R_D(z², B, A)        ∂²ψ/∂y² = −π a b p0 · (2/3) R_D(z², A, B)
    ∂ψ/∂z   = −π a b p0 · z (2/3) R_D(A, B, z²)      ∂²ψ/∂z² = −π a b p0 [(2/3) R_D(A, B, z²) − 2/(z√(AB))]
    ∂²ψ1/∂x² = −∫_z^∞ ∂²ψ/∂x² dz' = π a b p0 [2/(A + √(AB)) − z (2/3) R_D(z², B, A)]  (y: A ↔ B)

and the stresses follow from Love's relations (Johnson eq. 3.12, listed in
:mod:`tcontact.subsurface.rectangle`). These are the axis stresses of Thomas & Hoersch
(1930) written with Carlson's integrals; for a = b they reduce to Johnson's eq. 3.63
(checked in the tests), for b/a → 0 to the line contact (Johnson §4.2).
"""

from __future__ import annotations

import numpy as np
from scipy.special import elliprd


def hertz_axis_stress(z, a: float, b: float, p0: float, poisson: float) -> np.ndarray:
    """Principal stresses (σx, σy, σz) on the axis of an elliptical Hertz contact.

    Args:
        z: depths (...) [m], > 0.
        a, b: semi-axes along x and y [m].
        p0: central pressure [Pa].
        poisson: Poisson's ratio ν [-].

    Returns:
        array of shape ``z.shape + (3,)`` [Pa], tension positive (the shear components
        vanish on the axis by symmetry).
    """
    z = np.asarray(z, dtype=np.float64)
    nu = float(poisson)
    A, B, z2 = a * a + z * z, b * b + z * z, z * z
    k = np.pi * a * b * p0
    ia = 2.0 / 3.0 * elliprd(z2, B, A)
    ib = 2.0 / 3.0 * elliprd(z2, A, B)
    i0 = 2.0 / 3.0 * elliprd(A, B, z2)
    psi_xx, psi_yy = -k * ia, -k * ib
    psi_z = -k * z * i0
    psi_zz = -k * (i0 - 2.0 / (z * np.sqrt(A * B)))
    psi1_xx = k * (2.0 / (A + np.sqrt(A * B)) - z * ia)
    psi1_yy = k * (2.0 / (B + np.sqrt(A * B)) - z * ib)
    c = 1.0 / (2.0 * np.pi)
    sx = c * (2 * nu * psi_z - z * psi_xx - (1 - 2 * nu) * psi1_xx)
    sy = c * (2 * nu * psi_z - z * psi_yy - (1 - 2 * nu) * psi1_yy)
    sz = c * (psi_z - z * psi_zz)
    return np.stack([sx, sy, sz], axis=-1)
