"""Subsurface stresses on the whole grid at a list of depths (block version, DC-FFT).

At each depth z the six stress components are linear in the cell pressures with kernels
that depend only on the cell offset, so each is a non-periodic convolution: the kernel of
one uniformly loaded cell (Love 1929, :mod:`tcontact.subsurface.rectangle`) is evaluated on
the zero-padded grid in wrap-around order by a Taichi kernel and applied by
:class:`tcontact.halfspace.kernel_convolution.KernelConvolution` (Liu, Wang & Liu, Wear 243,
2000). The result equals the point-by-point sum of :func:`tcontact.subsurface.point.stresses`
at the cell centres to round-off, at O(L log L) per component and depth instead of O(N²).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..backend import ensure_initialized
from ..errors import InvalidInputError
from ..halfspace.kernel_convolution import KernelConvolution, wrapped_offsets
from ..results import PressureField
from .point import check_poisson


@dataclass(frozen=True)
class SubsurfaceBlock:
    """Stresses below every cell centre of a pressure grid at a list of depths.

    Attributes:
        x: (nx,) cell-centre x [m].
        y: (ny,) cell-centre y [m].
        z: (nz,) depths [m], >= 0 into the body.
        von_mises: (nz, ny, nx) von Mises stress [Pa].
        tresca: (nz, ny, nx) σ1 − σ3 [Pa].
        tau_xz: (nz, ny, nx) shear stress τxz [Pa] (the orthogonal shear in rolling along x).
        components: (nz, ny, nx, 6) stress components (xx, yy, zz, yz, xz, xy) [Pa], tension
            positive; None when the block was computed with ``keep_components=False``.
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    von_mises: np.ndarray
    tresca: np.ndarray
    tau_xz: np.ndarray
    components: np.ndarray | None = None


def check_depths(depths) -> np.ndarray:
    """(nz,) float array of finite depths >= 0 [m], or :class:`InvalidInputError`."""
    z = np.atleast_1d(np.asarray(depths, dtype=np.float64))
    if z.ndim != 1 or z.size == 0:
        raise InvalidInputError(f"depths must be a non-empty list [m], got shape {z.shape}")
    if not np.isfinite(z).all() or (z < 0.0).any():
        raise InvalidInputError(f"depths must be finite and >= 0 [m] (into the body); got min {z.min():.3e} m")
    return z


def block_stresses(
    field: PressureField,
    depths,
    poisson: float,
    keep_components: bool = True,
    workers: int = 1,
) -> SubsurfaceBlock:
    """Stresses below all cell centres of ``field`` at each depth of ``depths``.

    Args:
        field: cell-wise uniform pressure [Pa] on an ny × nx grid (at least 2 × 2).
        depths: (nz,) depths [m], >= 0. At z = 0 the value at a cell centre is the surface
            stress of the uniform-cell load (σzz = −p of that cell).
        poisson: Poisson's ratio ν [-].
        keep_components: store all six components (nz·ny·nx·6 floats; 500 MB for 512² × 40
            depths); without, only von Mises, Tresca and τxz are kept.
        workers: threads of scipy.fft.

    Returns:
        :class:`SubsurfaceBlock`.
    """
    from ..kernels.subsurface import love_stress_wrapped, stress_measures

    nu = check_poisson(poisson)
    z = check_depths(depths)
    ny, nx = field.shape
    if nx < 2 or ny < 2:
        raise InvalidInputError("the pressure field needs at least 2 × 2 cells to define its cell size")
    ensure_initialized()
    dx, dy = field.cell
    ox, oy = wrapped_offsets(ny, nx, dx, dy)
    ox, oy = np.ascontiguousarray(ox), np.ascontiguousarray(oy)
    kernel = np.empty((6,) + ox.shape)
    load = np.ascontiguousarray(field.pressure, dtype=np.float64)
    vm = np.empty((z.size, ny, nx))
    tr = np.empty_like(vm)
    txz = np.empty_like(vm)
    comps_all = np.empty((z.size, ny, nx, 6)) if keep_components else None
    comps = np.empty((6, ny, nx))
    measures = np.empty((2, ny, nx))
    for k, depth in enumerate(z):
        love_stress_wrapped(ox, oy, kernel, dx, dy, float(depth), nu)
        for c in range(6):
            comps[c] = KernelConvolution(kernel[c], (ny, nx), workers=workers).apply(load)
        stress_measures(comps, measures)
        vm[k], tr[k], txz[k] = measures[0], measures[1], comps[4]
        if comps_all is not None:
            comps_all[k] = np.moveaxis(comps, 0, -1)
    return SubsurfaceBlock(field.x.copy(), field.y.copy(), z, vm, tr, txz, comps_all)
