"""Subsurface stresses on the whole grid at a list of depths (block version, DC-FFT).

At each depth z the six stress components are linear in the cell loads (pressure, and the
tangential tractions q_x, q_y when given) with kernels that depend only on the cell offset,
so each is a sum of non-periodic convolutions (DC-FFT: Liu, Wang & Liu, Wear 243, 2000). Per
depth, a Taichi kernel evaluates the corner functions of Love's (pressure,
:mod:`tcontact.subsurface.rectangle`) and Cerruti's (traction, :mod:`tcontact.subsurface.cerruti`)
closed forms once on the cell-corner nodes, a second takes their double differences into the
kernels on the quadrant of non-negative offsets of the zero-padded grid. Each kernel is even
or odd in x and in y, so its spectrum is a real cosine (DCT-I) or sine (DST-I) transform of
the quadrant, times −i per odd axis; a third kernel multiplies the spectra with the load
spectra (transformed once for all depths) and sums over the loads, and six pruned inverse
transforms give the components. The result
equals the point-by-point sum of :func:`tcontact.subsurface.point.stresses` at the cell centres
to round-off.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import scipy.fft

from ..backend import ensure_initialized
from ..errors import InvalidInputError
from ..kernels.subsurface import corner_nodes, quadrant_from_nodes, spectral_sum, stress_measures
from ..results import PressureField
from .point import check_poisson
from .traction import traction_arrays

#: Parity (±1) in x and in y of the kernels of the components (xx, yy, zz, yz, xz, xy) of
#: pressure, q_x and q_y (Boussinesq's and Cerruti's point-force fields, Johnson 1985 §3.2–3.3).
PARITY_X = (1, 1, 1, 1, -1, -1) + (-1, -1, -1, -1, 1, 1) + (1, 1, 1, 1, -1, -1)
PARITY_Y = (1, 1, 1, -1, 1, -1) + (1, 1, 1, -1, 1, -1) + (-1, -1, -1, 1, -1, 1)
#: FFT precisions of :func:`block_stresses`.
PRECISIONS = {"float64": np.float64, "float32": np.float32}
PRECISIONS_COMPLEX = {"float64": np.complex128, "float32": np.complex64}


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


def even_padded_shape(ny: int, nx: int) -> tuple[int, int]:
    """Even FFT lengths (Ly, Lx) >= (2ny, 2nx): the offsets ±(n − 1) of a linear convolution
    never reach L/2, so each kernel can be taken exactly even or odd on the padded grid."""
    return 2 * scipy.fft.next_fast_len(ny, real=True), 2 * scipy.fft.next_fast_len(nx, real=True)


def parity_transform(values: np.ndarray, odd: bool, axis: int, workers: int) -> np.ndarray:
    """The DFT along ``axis`` of a sequence of length L even (``odd`` False) or odd about 0,
    from its samples 0 … L/2: DCT-I of all of them, or DST-I of 1 … L/2 − 1 (zero at 0 and
    L/2), real; an odd sequence's DFT is −i times this."""
    if not odd:
        return scipy.fft.dct(values, type=1, axis=axis, workers=workers)
    out = np.zeros_like(values)
    inner = [slice(None)] * values.ndim
    inner[axis] = slice(1, values.shape[axis] - 1)
    out[tuple(inner)] = scipy.fft.dst(values[tuple(inner)], type=1, axis=axis, workers=workers)
    return out


class DepthKernels:
    """The stress kernels of one grid at any depth, in Fourier space, with reused buffers.

    The kernels are even or odd in x and in y (:data:`PARITY_X`, :data:`PARITY_Y`), so their
    spectra are real cosine/sine transforms of one quadrant (half the transform work of a
    full real FFT, a quarter of the kernel evaluations).

    Args:
        shape: (ny, nx) of the grid; cell: (dx, dy) [m]; nu: Poisson's ratio; loads: 1
            (pressure) or 3 (pressure, q_x, q_y); dtype: real FFT dtype; workers: FFT threads.
    """

    def __init__(self, shape, cell, nu: float, loads: int, dtype, workers: int):
        self.shape, self.cell, self.nu, self.loads = shape, cell, nu, loads
        self.padded = even_padded_shape(*shape)
        ly, lx = self.padded
        rows = 6 * loads
        self.nodes = np.empty((rows, ly // 2 + 2, lx // 2 + 2))
        self.quadrant = np.empty((rows, ly // 2 + 1, lx // 2 + 1))
        self.quadrant_hat = np.empty(self.quadrant.shape, dtype=dtype)
        self.px = np.ascontiguousarray(PARITY_X[:rows], dtype=np.int32)
        self.py = np.ascontiguousarray(PARITY_Y[:rows], dtype=np.int32)
        self.groups = [
            (np.flatnonzero(((self.px < 0) == ox) & ((self.py < 0) == oy)), ox, oy)
            for ox in (False, True)
            for oy in (False, True)
        ]
        self.total = np.empty((6, ly, lx // 2 + 1), dtype=PRECISIONS_COMPLEX[np.dtype(dtype).name])
        self.dtype, self.workers = dtype, workers

    def quadrant_spectra(self, z: float) -> np.ndarray:
        """(6·loads, Ly//2 + 1, Lx//2 + 1) real transforms of the kernel quadrants at depth ``z`` [m]."""
        corner_nodes(self.nodes, self.cell[0], self.cell[1], z, self.nu, self.loads)
        quadrant_from_nodes(self.nodes, self.quadrant)
        for rows, ox, oy in self.groups:
            q = self.quadrant[rows].astype(self.dtype, copy=False)
            q = parity_transform(parity_transform(q, ox, 2, self.workers), oy, 1, self.workers)
            self.quadrant_hat[rows] = q
        return self.quadrant_hat

    def load_spectra(self, loads: list[np.ndarray]) -> np.ndarray:
        """(loads, Ly, Lx//2 + 1) spectra of the zero-padded (ny, nx) loads."""
        stack = np.stack(loads).astype(self.dtype)
        return np.ascontiguousarray(scipy.fft.rfft2(stack, s=self.padded, workers=self.workers))

    def components(self, quadrant_hat: np.ndarray, load_hat: np.ndarray) -> np.ndarray:
        """(6, ny, nx) components: Σ over loads of kernel * load, by pruned inverse transforms
        (the column transform on all columns, the row transform only on the ny rows kept)."""
        ny, nx = self.shape
        real = self.total.real.dtype
        spectral_sum(quadrant_hat, self.px, self.py, load_hat.view(real), self.total.view(real))
        cols = scipy.fft.ifft(self.total, axis=1, workers=self.workers)
        rows = scipy.fft.irfft(cols[:, :ny], n=self.padded[1], axis=2, workers=self.workers)
        return np.ascontiguousarray(rows[:, :, :nx], dtype=np.float64)


def block_stresses(
    field: PressureField,
    depths,
    poisson: float,
    keep_components: bool = True,
    workers: int | None = None,
    traction=None,
    body: int = 1,
    precision: str = "float64",
) -> SubsurfaceBlock:
    """Stresses below all cell centres of ``field`` at each depth of ``depths``.

    Args:
        field: cell-wise uniform pressure [Pa] on an ny × nx grid (at least 2 × 2).
        depths: (nz,) depths [m], >= 0. At z = 0 the value at a cell centre is the surface
            stress of the uniform-cell load (σzz = −p, τxz = −q_x of that cell).
        poisson: Poisson's ratio ν [-].
        keep_components: store all six components (nz·ny·nx·6 floats; 500 MB for 512² × 40
            depths); without, only von Mises, Tresca and τxz are kept.
        workers: threads of scipy.fft (default: all CPUs).
        traction: tangential traction, cell-wise uniform on the field's grid: a
            :class:`~tcontact.tangential.TangentialResult` or (q_x, q_y) arrays (ny, nx) [Pa]
            on body 1 (see :mod:`tcontact.subsurface.traction`); None: pressure only.
        body: 1 (wheel) or 2 (rail): whose field, z into that body; matters only with traction.
        precision: "float64", or "float32" for the transforms (about twice as fast; the
            components then carry ~1e-6 of the peak load of round-off).

    Returns:
        :class:`SubsurfaceBlock`.
    """
    nu = check_poisson(poisson)
    z = check_depths(depths)
    if precision not in PRECISIONS:
        raise InvalidInputError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    ny, nx = field.shape
    if nx < 2 or ny < 2:
        raise InvalidInputError("the pressure field needs at least 2 × 2 cells to define its cell size")
    q = traction_arrays(field, traction, body)
    loads = [np.asarray(field.pressure, dtype=np.float64)] + (list(q) if q is not None else [])
    ensure_initialized()
    ops = DepthKernels((ny, nx), field.cell, nu, len(loads), PRECISIONS[precision], workers or os.cpu_count() or 1)
    load_hat = ops.load_spectra(loads)
    vm = np.empty((z.size, ny, nx))
    tr = np.empty_like(vm)
    txz = np.empty_like(vm)
    comps_all = np.empty((z.size, ny, nx, 6)) if keep_components else None
    measures = np.empty((2, ny, nx))
    for k, depth in enumerate(z):
        comps = ops.components(ops.quadrant_spectra(float(depth)), load_hat)
        stress_measures(comps, measures)
        vm[k], tr[k], txz[k] = measures[0], measures[1], comps[4]
        if comps_all is not None:
            comps_all[k] = np.moveaxis(comps, 0, -1)
    return SubsurfaceBlock(field.x.copy(), field.y.copy(), z, vm, tr, txz, comps_all)
