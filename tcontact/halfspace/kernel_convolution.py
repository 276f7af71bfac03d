"""Non-periodic convolution with any influence kernel given on cell offsets (DC-FFT).

:class:`tcontact.halfspace.convolution.DCFFTConvolution` is specialised for the normal
problem: the Love kernel is even in x and y, so its spectrum is real and it carries the
preconditioner. Other half-space operators are not even — the Cerruti coefficients that
couple tangential tractions and displacements are odd in x or y, subsurface stress kernels
at a depth z are odd in some components — so their spectra are complex. This module applies
such a kernel with the same zero padding (Liu, Wang & Liu, Wear 243, 2000: "DC-FFT"), so
that every problem that loads the half-space shares one convolution.

Kernels are sampled at cell offsets in wrap-around order on the padded grid (see
:func:`wrapped_offsets`); index [j, i] holds the response at offset (ox·dx, oy·dy) to a unit
load on the cell at the origin.
"""

from __future__ import annotations

import numpy as np
import scipy.fft

from .transforms import padded_shape


def wrapped_offsets(ny: int, nx: int, dx: float, dy: float) -> tuple[np.ndarray, np.ndarray]:
    """Offsets (x, y) [m] of the padded grid in wrap-around order, each of shape (Ly, Lx).

    Row j has oy = j for j <= Ly/2 and j − Ly above (likewise the columns), so for fields on
    an ny × nx corner the cyclic convolution equals the linear one.
    """
    ly, lx = padded_shape(ny, nx)
    oy = np.arange(ly)
    oy = np.where(2 * oy > ly, oy - ly, oy)
    ox = np.arange(lx)
    ox = np.where(2 * ox > lx, ox - lx, ox)
    x, y = np.meshgrid(ox * float(dx), oy * float(dy))
    return x, y


class KernelConvolution:
    """u = K * q on an ny × nx grid, for a kernel K sampled in wrap-around order.

    Args:
        kernel: float64 array of shape ``padded_shape(ny, nx)`` (Ly, Lx): the response at
            each offset to a unit load on one cell (units: response per load unit).
        shape: (ny, nx) of the loaded and the evaluated grid.
        workers: threads for scipy.fft.
    """

    def __init__(self, kernel: np.ndarray, shape: tuple[int, int], workers: int = 1):
        self.ny, self.nx = (int(n) for n in shape)
        self.padded_shape = padded_shape(self.ny, self.nx)
        if kernel.shape != self.padded_shape:
            raise ValueError(f"kernel has shape {kernel.shape}, the padded grid {self.padded_shape}")
        self.workers = workers
        self.kernel_hat = scipy.fft.rfft2(np.asarray(kernel, dtype=np.float64), workers=workers)

    def apply(self, load: np.ndarray) -> np.ndarray:
        """Response of shape (ny, nx) to ``load`` of shape (ny, nx) (zero outside the grid)."""
        if load.shape != (self.ny, self.nx):
            raise ValueError(f"load has shape {load.shape}, the grid ({self.ny}, {self.nx})")
        spectrum = scipy.fft.rfft2(load, s=self.padded_shape, workers=self.workers)
        spectrum *= self.kernel_hat
        full = scipy.fft.irfft2(spectrum, s=self.padded_shape, workers=self.workers)
        return np.ascontiguousarray(full[: self.ny, : self.nx])
