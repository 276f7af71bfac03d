"""Invariants of stress tensors given as six components (xx, yy, zz, yz, xz, xy) [Pa]."""

from __future__ import annotations

import numpy as np


def tensor(components: np.ndarray) -> np.ndarray:
    """Symmetric tensors of shape (..., 3, 3) from components of shape (..., 6)."""
    c = np.asarray(components, dtype=np.float64)
    sxx, syy, szz, syz, sxz, sxy = (c[..., k] for k in range(6))
    row0 = np.stack([sxx, sxy, sxz], axis=-1)
    row1 = np.stack([sxy, syy, syz], axis=-1)
    row2 = np.stack([sxz, syz, szz], axis=-1)
    return np.stack([row0, row1, row2], axis=-2)


def von_mises(components: np.ndarray) -> np.ndarray:
    """√(½[(σx−σy)² + (σy−σz)² + (σz−σx)²] + 3(τyz² + τxz² + τxy²)), shape (...,) [Pa]."""
    c = np.asarray(components, dtype=np.float64)
    sxx, syy, szz, syz, sxz, sxy = (c[..., k] for k in range(6))
    return np.sqrt(
        0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3.0 * (syz**2 + sxz**2 + sxy**2)
    )


def principal(components: np.ndarray) -> np.ndarray:
    """Principal stresses σ1 >= σ2 >= σ3, shape (..., 3) [Pa] (LAPACK eigvalsh)."""
    return np.linalg.eigvalsh(tensor(components))[..., ::-1]
