"""Non-periodic surface displacement u = K * p by DC-FFT.

The Love kernel is evaluated once per grid on the padded grid in wrap-around order and
transformed once; each application then costs one forward and one inverse real FFT. Because
the wrapped kernel is even in x and y, its spectrum is real, so the spectral product is a
real scale of the pressure spectrum.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
import scipy.fft

from .. import backend
from ..kernels.convolution import crop_from_padded, love_kernel_wrapped, multiply_spectrum
from .transforms import RealTransform, ScipyPrunedFFT, padded_shape

_KERNEL_CACHE: OrderedDict[tuple, np.ndarray] = OrderedDict()
_KERNEL_CACHE_SIZE = 4


def kernel_spectrum(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    """Real spectrum of the wrapped Love kernel for an ny × nx grid of dx × dy cells [m].

    Shape (Ly, Lx//2 + 1), for unit pressure and unit E*. Cached for the last few grids.
    """
    shape = padded_shape(ny, nx)
    key = (ny, nx, float(dx), float(dy), shape)
    cached = _KERNEL_CACHE.get(key)
    if cached is not None:
        _KERNEL_CACHE.move_to_end(key)
        return cached
    backend.ensure_initialized()
    kernel = np.empty(shape, dtype=np.float64)
    love_kernel_wrapped(kernel, float(dx), float(dy))
    # The kernel fills the whole padded grid, so its transform is a plain rfft2.
    spectrum = np.ascontiguousarray(scipy.fft.rfft2(kernel).real)
    _KERNEL_CACHE[key] = spectrum
    while len(_KERNEL_CACHE) > _KERNEL_CACHE_SIZE:
        _KERNEL_CACHE.popitem(last=False)
    return spectrum


class DCFFTConvolution:
    """u = K * p / E* on an ny × nx grid of dx × dy cells.

    Fields are float64 arrays of shape (ny, nx), p in Pa, u in m. The zero padding to
    (Ly, Lx) happens inside the transform (:mod:`tcontact.halfspace.transforms`).
    """

    def __init__(
        self, ny: int, nx: int, dx: float, dy: float, e_star: float, transform: RealTransform | None = None
    ):
        self.ny, self.nx = int(ny), int(nx)
        self.transform = transform or ScipyPrunedFFT()
        self.padded_shape = padded_shape(self.ny, self.nx)
        self.kernel_hat = kernel_spectrum(self.ny, self.nx, dx, dy)
        self.scale = 1.0 / float(e_star)
        self._inverse_hat: np.ndarray | None = None

    def apply(self, pressure: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """u [m], shape (ny, nx), for pressure [Pa] of shape (ny, nx); written into ``out``."""
        if pressure.shape != (self.ny, self.nx):
            raise ValueError(f"pressure has shape {pressure.shape}, the grid ({self.ny}, {self.nx})")
        result = np.empty((self.ny, self.nx)) if out is None else out
        spectrum = self.transform.forward(pressure, self.padded_shape)
        multiply_spectrum(spectrum.view(np.float64), self.kernel_hat)
        corner = self.transform.inverse(spectrum, self.padded_shape, (self.ny, self.nx))
        crop_from_padded(corner, result, self.scale)
        return result

    def apply_inverse(self, displacement: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Approximate inverse p ≈ K⁻¹ u [Pa] for u [m], shape (ny, nx): the FFT preconditioner.

        Divides by the kernel spectrum on the padded grid (Vollebregt, J. Comput. Phys. 257,
        2014, uses the same idea in CONTACT's NormCG). Spectral values below 1e-6 of the largest
        are clipped there, so the operator stays symmetric positive definite.
        """
        if self._inverse_hat is None:
            k = self.kernel_hat
            self._inverse_hat = 1.0 / np.maximum(k, 1e-6 * k.max())
        result = np.empty((self.ny, self.nx)) if out is None else out
        spectrum = self.transform.forward(displacement, self.padded_shape)
        multiply_spectrum(spectrum.view(np.float64), self._inverse_hat)
        corner = self.transform.inverse(spectrum, self.padded_shape, (self.ny, self.nx))
        crop_from_padded(corner, result, 1.0 / self.scale)
        return result
