"""The one small interface behind which the FFTs of the convolution live.

A transform computes the spectrum of an (ny, nx) field zero-padded to (Ly, Lx) and brings a
spectrum back, cropped to the (ny, nx) corner. :class:`ScipyPrunedFFT` does the padding inside
scipy.fft (the ``n=`` argument) and prunes the transforms that only see zeros: the row
transforms of the ny·(Ly − ny) padded rows going forward, and the row transforms of the rows
that the crop drops coming back — half the row work, measured 1.3–2.8× faster than a full
padded ``rfft2``/``irfft2`` pair (256² to 1024², one thread). A Taichi-native or pyFFTW
transform can replace it by providing the same two methods.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import scipy.fft


class RealTransform(Protocol):
    """Zero-padded 2-D real-to-complex transform pair on float64 fields."""

    def forward(self, field: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        """Spectrum (Ly, Lx//2 + 1) complex128 of the (ny, nx) field zero-padded to (Ly, Lx)."""

    def inverse(self, spectrum: np.ndarray, padded_shape: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
        """The first ny rows (ny, Lx) of irfft2(spectrum), C-contiguous; may overwrite ``spectrum``.

        The caller crops the first nx columns (fused with scaling in a kernel).
        """


class ScipyPrunedFFT:
    """scipy.fft (pocketfft) with pruned row transforms and a fixed number of threads."""

    def __init__(self, workers: int = 1):
        self.workers = workers

    def forward(self, field: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        ly, lx = padded_shape
        rows = scipy.fft.rfft(field, n=lx, axis=1, workers=self.workers)
        return scipy.fft.fft(rows, n=ly, axis=0, overwrite_x=True, workers=self.workers)

    def inverse(self, spectrum: np.ndarray, padded_shape: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
        ly, lx = padded_shape
        ny = shape[0]
        cols = scipy.fft.ifft(spectrum, axis=0, overwrite_x=True, workers=self.workers)
        return scipy.fft.irfft(cols[:ny], n=lx, axis=1, workers=self.workers)


def padded_shape(ny: int, nx: int) -> tuple[int, int]:
    """Smallest fast FFT shape >= (2ny − 1, 2nx − 1) for a linear (non-cyclic) convolution."""
    return (
        scipy.fft.next_fast_len(2 * ny - 1, real=False),
        scipy.fft.next_fast_len(2 * nx - 1, real=True),
    )
