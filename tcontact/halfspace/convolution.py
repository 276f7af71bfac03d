"""Non-periodic surface displacement u = K * p by DC-FFT.

The spectrum of the Love kernel on the padded grid (in wrap-around order) is computed once per
grid (:func:`grid_spectra`); each application then costs one forward and one inverse real FFT.
Because the wrapped kernel is even in x and y, its spectrum is real, so the spectral product is
a real scale of the pressure spectrum (one in-place multiply, fused with nothing else: it sits
between two library transforms).

The preconditioner's approximate inverse C⁻¹ (:func:`circulant_spectrum`) needs no padding: a
circulant is inverted exactly by one transform pair on its own grid, the next fast size at or
above (ny, nx), about a quarter of the padded grid's points.

The solver reads the product before the crop (:meth:`DCFFTConvolution.padded_product`), so
that cropping and scaling happen inside the Taichi kernel that consumes the displacement.
"""

from __future__ import annotations

from collections import OrderedDict

import ducc0
import numpy as np
import scipy.fft

from .. import backend
from ..kernels.convolution import crop_from_padded, love_offsets
from .transforms import DEFAULT_TRANSFORM, RealTransform, circulant_shape, default_threads, padded_shape

_KERNEL_CACHE: OrderedDict[tuple, tuple[np.ndarray, np.ndarray]] = OrderedDict()
#: The spectra kept (:func:`grid_spectra`, both of a grid in one entry): always the last
#: :data:`KERNEL_CACHE_ENTRIES` grids (a multilevel solve's levels), and more while they take
#: at most :data:`KERNEL_CACHE_BYTES` together. A study's small patches each have their own
#: grid (317 shapes in the 507 solves of the 210-case A-2.2 study at 0.2 mm cells, 40-100 kB a
#: spectrum): four entries missed 446 times.
KERNEL_CACHE_ENTRIES = 4
KERNEL_CACHE_BYTES = 64 << 20
_KERNEL_CACHE_BYTES_USED = [0]


def even_spectrum(quadrant: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """The real half spectrum (Ly, Lx//2 + 1) of an array on ``shape`` that is even in both wrapped offsets.

    ``quadrant`` (Ly//2 + 1, Lx//2 + 1) holds its values at offsets 0 … L//2 (the array's
    element [j, i] is quadrant[min(j, Ly − j), min(i, Lx − i)]). The DFT of an even sequence
    is real and even; along an axis of even length L it is the type-I DCT of the L/2 + 1 values
    (the unnormalised DCT-I: y[k] = x[0] + (−1)^k x[N−1] + 2 Σ x[n] cos(πkn/(N−1)), N − 1 = L/2;
    ducc0's, with the threads of the grid's pairs: 19 → 2.5 ms for the 785 × 1025 quadrant of a
    1024² grid against scipy's, 2026-12-25), a quarter of the points of the full rfft2; along an
    odd axis (no DCT of that symmetry) the sequence is reflected to its full length and
    transformed by rfft.
    """
    ly, lx = shape
    half = quadrant
    threads = default_threads(shape)
    for axis, length in ((1, lx), (0, ly)):
        if length % 2 == 0 and length >= 2:
            half = ducc0.fft.dct(half, type=1, axes=(axis,), nthreads=threads)
        else:
            offsets = np.arange(length)
            full = np.take(half, np.minimum(offsets, length - offsets), axis=axis)
            half = scipy.fft.rfft(full, axis=axis).real
    # Rows past Ly//2 are the mirror of rows Ly − m (the spectrum is even too).
    return np.concatenate([half, half[ly - ly // 2 - 1:0:-1]])


def _chan_quadrant(t: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Offsets 0 … M//2 of T. Chan's optimal circulant on ``shape`` = (My, Mx), from the Love table t.

    ``t`` holds the coefficients by offset, at least (My + 1, Mx + 1) of them.
    """
    my, mx = shape
    # One axis at a time: offset k with weight (M − k)/M and offset M − k (the wrapped k − M)
    # with weight k/M.
    kx, ky = np.arange(mx // 2 + 1), np.arange(my // 2 + 1)
    along_x = t[: my + 1, kx] * (1.0 - kx / mx) + t[: my + 1, mx - kx] * (kx / mx)
    wy = (ky / my)[:, None]
    return along_x[ky] * (1.0 - wy) + along_x[my - ky] * wy


def grid_spectra(ny: int, nx: int, dx: float, dy: float) -> tuple[np.ndarray, np.ndarray]:
    """(Love kernel spectrum on the padded grid, Chan circulant's eigenvalues on the circulant grid), for unit E*.

    - The first, (Ly, Lx//2 + 1) on ``padded_shape(ny, nx)``: the DC-FFT product's factor. The
      Love kernel in wrap-around order (offset oy = j for j <= Ly/2, j − Ly above; likewise in
      x) is even, so its spectrum is real (:func:`even_spectrum`). For fields on an ny × nx
      corner the cyclic convolution on Ly >= 2ny − 1 (Lx >= 2nx − 1) equals the linear one:
      index differences only reach offsets |o| < n, and the entries beyond are never used.
      Filling them with the kernel's natural continuation (instead of zeros) keeps the
      spectrum positive.
    - The second, (My, Mx//2 + 1) on ``circulant_shape(ny, nx)``: the preconditioner divides
      by it. On an My × Mx grid the influence matrix T is two-level Toeplitz (T[i, j] = t(i − j),
      t the Love coefficient of an offset); the two-level circulant C closest to T in the
      Frobenius norm gives each wrapped offset (k, l) the mean of T over the entries whose
      offset wraps to it, (My − |a|)(Mx − |b|) entries of offset (a, b) for a ∈ {k, k − My},
      b ∈ {l, l − Mx}:

          c(k, l) = Σ_a Σ_b (My − |a|)(Mx − |b|) t(a, b) / (My·Mx),

      T. Chan, SIAM J. Sci. Stat. Comput. 9 (1988) 766–771, per level. C is then symmetric
      positive definite, its eigenvalues within those of T (T is: the half-space is), and it
      costs one unpadded transform pair on the My × Mx grid against the zero-padded
      (Ly ≈ 2ny) × (Lx ≈ 2nx) pair of the convolution itself.

    Both come from one table of Love coefficients by offset (:func:`love_offsets`, Love 1929,
    Johnson, *Contact Mechanics* §3.9). Cached (:data:`KERNEL_CACHE_BYTES`).
    """
    padded, circulant = padded_shape(ny, nx), circulant_shape(ny, nx)
    key = (ny, nx, float(dx), float(dy))
    cached = _KERNEL_CACHE.get(key)
    if cached is not None:
        _KERNEL_CACHE.move_to_end(key)
        return cached
    backend.ensure_initialized()
    oy, ox = max(padded[0] // 2, circulant[0]) + 1, max(padded[1] // 2, circulant[1]) + 1
    table = np.empty((oy, ox))
    love_offsets(table, float(dx), float(dy), backend.serial_loops_for(table.size))
    spectra = (even_spectrum(table[: padded[0] // 2 + 1, : padded[1] // 2 + 1], padded),
               even_spectrum(_chan_quadrant(table, circulant), circulant))
    _KERNEL_CACHE[key] = spectra
    _KERNEL_CACHE_BYTES_USED[0] += sum(a.nbytes for a in spectra)
    while len(_KERNEL_CACHE) > KERNEL_CACHE_ENTRIES and _KERNEL_CACHE_BYTES_USED[0] > KERNEL_CACHE_BYTES:
        _KERNEL_CACHE_BYTES_USED[0] -= sum(a.nbytes for a in _KERNEL_CACHE.popitem(last=False)[1])
    return spectra


def kernel_spectrum(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    """Real spectrum (Ly, Lx//2 + 1) of the wrapped Love kernel, ny × nx cells of dx × dy [m] (:func:`grid_spectra`)."""
    return grid_spectra(ny, nx, dx, dy)[0]


def circulant_spectrum(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    """Eigenvalues (My, Mx//2 + 1) of T. Chan's optimal circulant of the influence matrix (:func:`grid_spectra`)."""
    return grid_spectra(ny, nx, dx, dy)[1]


class DCFFTConvolution:
    """u = K * p / E* on an ny × nx grid of dx × dy cells.

    Fields are arrays of shape (ny, nx), p in Pa, u in m. The zero padding to (Ly, Lx)
    happens inside the transform (:mod:`tcontact.halfspace.transforms`; default
    :data:`~tcontact.halfspace.transforms.DEFAULT_TRANSFORM`, which picks ducc0 or scipy per pair).
    """

    def __init__(
        self, ny: int, nx: int, dx: float, dy: float, e_star: float, transform: RealTransform | None = None
    ):
        self.ny, self.nx = int(ny), int(nx)
        self.transform = DEFAULT_TRANSFORM if transform is None else transform
        self.padded_shape = padded_shape(self.ny, self.nx)
        self.kernel_hat, self.circulant_hat = grid_spectra(self.ny, self.nx, dx, dy)
        #: Whether the grid kernels of this grid run their loops serially (:func:`tcontact.backend.serial_loops_for`).
        self.serial = backend.serial_loops_for(self.ny * self.nx)
        #: u = scale · (first ny rows, first nx columns of the padded product of p).
        self.scale = 1.0 / float(e_star)
        #: The grid of the preconditioner's circulant (:func:`circulant_spectrum`), >= (ny, nx).
        self.circulant_shape = circulant_shape(self.ny, self.nx)
        self._inverse_hat: dict[type, np.ndarray] = {}
        self._kernel_hat: dict[type, np.ndarray] = {np.float64: self.kernel_hat}

    def _check(self, field: np.ndarray) -> None:
        if field.shape != (self.ny, self.nx):
            raise ValueError(f"field has shape {field.shape}, the grid ({self.ny}, {self.nx})")

    def kernel_hat_as(self, dtype=np.float64) -> np.ndarray:
        """The kernel spectrum (Ly, Lx//2 + 1) in ``dtype`` (float32: for the single-precision products)."""
        key = np.dtype(dtype).type
        if key not in self._kernel_hat:
            self._kernel_hat[key] = self.kernel_hat.astype(dtype)
        return self._kernel_hat[key]

    def inverse_hat(self, dtype=np.float64) -> np.ndarray:
        """1 / the circulant's eigenvalues (:func:`circulant_spectrum`), (My, Mx//2 + 1), in ``dtype``.

        Eigenvalues below 1e-6 of the largest are clipped first: a guard only (Chan's circulant
        of the positive definite influence matrix is positive definite), so the preconditioner
        stays symmetric positive definite whatever the grid.
        """
        key = np.dtype(dtype).type
        if key not in self._inverse_hat:
            c = self.circulant_hat
            self._inverse_hat[key] = (1.0 / np.maximum(c, 1e-6 * c.max())).astype(dtype)
        return self._inverse_hat[key]

    def padded_product(self, field: np.ndarray, inverse: bool = False) -> np.ndarray:
        """The first ny rows of the cyclic product K * field on the padded grid (ny, Lx); ``inverse``: of C⁻¹ * field.

        C⁻¹ * field is the cyclic product on the circulant's grid (My, Mx), ``circulant_shape``: (ny, Mx).

        Unscaled: the displacement is ``scale`` times its (ny, nx) corner, the preconditioner's
        approximate inverse ``1/scale`` times it. A float32 field is transformed in single
        precision (the search transforms of ``fft32``), a float64 field in double.
        """
        self._check(field)
        if inverse:
            return self.transform.product(field, self.inverse_hat(field.dtype), self.circulant_shape)
        return self.transform.product(field, self.kernel_hat_as(field.dtype), self.padded_shape)

    def apply(self, pressure: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """u [m], shape (ny, nx), for pressure [Pa] of shape (ny, nx); written into ``out``."""
        result = np.empty((self.ny, self.nx)) if out is None else out
        crop_from_padded(self.padded_product(pressure), result, self.scale, self.serial)
        return result

    def apply_inverse(self, displacement: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Approximate inverse p ≈ C⁻¹ u [Pa] for u [m], shape (ny, nx): the FFT preconditioner.

        C is T. Chan's optimal circulant of the influence matrix (:func:`circulant_spectrum`),
        inverted by one transform pair on the circulant's grid, about ny × nx points. The idea of
        an FFT preconditioner for the normal problem is Vollebregt's (J. Comput. Phys. 257,
        2014, CONTACT's NormCG); the circulant's choice is Chan's (1988), which measured as few
        iterations as dividing by the zero-padded kernel's spectrum (the same or one more or
        less, 256²–4096²) at a quarter of the points (benchmarks/RESULTS.md, "Issue 17: a
        circulant preconditioner").
        """
        result = np.empty((self.ny, self.nx)) if out is None else out
        crop_from_padded(self.padded_product(displacement, inverse=True), result, 1.0 / self.scale, self.serial)
        return result
