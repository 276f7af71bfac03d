"""The tangential elastic operator u = A q of a patch grid, by non-periodic FFT convolution.

The three Cerruti kernels (:func:`tcontact.halfspace.cerruti.cerruti_influence`) are sampled
in wrap-around order (:func:`tcontact.halfspace.kernel_convolution.wrapped_offsets`) and held
as spectra by :class:`tcontact.halfspace.kernel_convolution.KernelConvolution`; one call
transforms q_x and q_y once and combines the three spectra (2 forward + 2 inverse FFTs).
"""

from __future__ import annotations

import numpy as np
import scipy.fft

from ..halfspace.cerruti import cerruti_influence
from ..halfspace.kernel_convolution import KernelConvolution, wrapped_offsets


class TangentialOperator:
    """u = A q on an ny × nx grid of cell size dx × dy [m] for combined G [Pa] and ν.

    ``apply(qx, qy)`` takes tractions (ny, nx) [Pa] and returns (u_x, u_y) (ny, nx) [m].
    """

    def __init__(self, shape: tuple[int, int], cell: tuple[float, float], shear_modulus: float,
                 poisson_ratio: float, workers: int = 1):
        ny, nx = shape
        dx, dy = cell
        ox, oy = wrapped_offsets(ny, nx, dx, dy)
        axx, ayy, axy = cerruti_influence(ox, oy, dx, dy, poisson_ratio)
        self.shape = (ny, nx)
        self.workers = workers
        self._conv = [KernelConvolution(k / shear_modulus, (ny, nx), workers) for k in (axx, ayy, axy)]
        self.padded_shape = self._conv[0].padded_shape

    @property
    def max_eigenvalue(self) -> float:
        """Upper bound of the largest eigenvalue of A [m/Pa] from the circulant embedding.

        The kernels are even under (x, y) → (−x, −y), so their spectra are real; per
        frequency the 2 × 2 symbol [[Kxx, Kxy], [Kxy, Kyy]] has the larger eigenvalue below.
        """
        kxx, kyy, kxy = (c.kernel_hat.real for c in self._conv)
        lam = 0.5 * (kxx + kyy) + np.sqrt(0.25 * (kxx - kyy) ** 2 + kxy**2)
        return float(lam.max())

    def apply(self, qx: np.ndarray, qy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ny, nx = self.shape
        s = self.padded_shape
        fx = scipy.fft.rfft2(qx, s=s, workers=self.workers)
        fy = scipy.fft.rfft2(qy, s=s, workers=self.workers)
        kxx, kyy, kxy = (c.kernel_hat for c in self._conv)
        ux = scipy.fft.irfft2(kxx * fx + kxy * fy, s=s, workers=self.workers)[:ny, :nx]
        uy = scipy.fft.irfft2(kxy * fx + kyy * fy, s=s, workers=self.workers)[:ny, :nx]
        return np.ascontiguousarray(ux), np.ascontiguousarray(uy)
