"""The steady-rolling operator v = D(A q) and its adhesion preconditioner, by FFT.

D is the upwind difference along x, (D u)[ix] = (u[ix + 1] − u[ix])/δx (the upstream cell is
at larger x, see :mod:`.problem`), and A Cerruti's operator. D∘A is itself a convolution:
its kernel at an offset o is (K(o + δx) − K(o))/δx, K the cell coefficients of
:func:`tcontact.halfspace.cerruti.cerruti_influence`. For an ny × nx grid the offsets run
from −(nx − 2)δx to nx·δx along x, which the padded length Lx >= 2nx − 1 holds when the
columns wrap at nx (not at Lx/2). One product is 2 forward and 2 inverse real FFTs, the
same as A alone.

The preconditioner approximates (D A)⁻¹ by A∞⁻¹ D⁻¹: D⁻¹ is the exact inverse of the upwind
difference along each row (a running sum from the leading end, a Taichi kernel), A∞⁻¹ the
inverse of the 2 × 2 symbol of A on a periodic grid slightly larger than the patch (the "FFT preconditioner" of
the normal problem, Vollebregt, J. Comput. Phys. 257, 2014, applied to Cerruti's
symbol). Measured on the Hertz circle in full adhesion (GMRES to 1e-6): 152 → 14 products
at 16 cells per semi-axis, 291 → 17 at 32, 548 → 20 at 64.
"""

from __future__ import annotations

import numpy as np
import scipy.fft

from ..halfspace.cerruti import cerruti_influence
from ..halfspace.transforms import Ducc0PrunedFFT, padded_shape

#: Cells the preconditioner's periodic grid adds to the patch along x and y.
PRECONDITIONER_MARGIN = 8


class SteadyRollingOperator:
    """v = D(A q) on an ny × nx grid of cells dx × dy [m], combined G [Pa] and ν [-].

    ``apply(qx, qy)`` maps tractions (ny, nx) [Pa] to (v_x, v_y) (ny, nx) [-];
    ``diagonal`` is (D A)_xx and (D A)_yy of a cell on itself [1/Pa] (both negative).
    """

    def __init__(self, shape: tuple[int, int], cell: tuple[float, float], shear_modulus: float,
                 poisson_ratio: float, workers: int = 1):
        ny, nx = shape
        dx, dy = cell
        ly, lx = padded_shape(ny, nx)
        ox = np.arange(lx)
        ox = np.where(ox <= nx, ox, ox - lx) * float(dx)
        oy = np.arange(ly)
        oy = np.where(2 * oy > ly, oy - ly, oy) * float(dy)
        x, y = np.meshgrid(ox, oy)
        ahead = cerruti_influence(x + dx, y, dx, dy, poisson_ratio)
        here = cerruti_influence(x, y, dx, dy, poisson_ratio)
        kernels = [(k1 - k0) / (shear_modulus * dx) for k1, k0 in zip(ahead, here)]
        self.diagonal = (float(kernels[0][0, 0]), float(kernels[1][0, 0]))
        self.shape, self.padded_shape = (ny, nx), (ly, lx)
        self.fft = Ducc0PrunedFFT(workers)
        self.spectra = [self.fft.forward(k, (ly, lx)) for k in kernels]

    def apply(self, qx: np.ndarray, qy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return _apply_symbol(self.fft, self.spectra, self.shape, self.padded_shape, qx, qy)


class AdhesionPreconditioner:
    """The inverse of Cerruti's symbol on a periodic grid, A∞⁻¹ [Pa/m] (see the module).

    ``apply(fx, fy)`` maps displacements (ny, nx) [m] to tractions (ny, nx) [Pa]; the caller
    applies D⁻¹ before (kernel ``adhesion_antiderivative``). A preconditioner need not be
    the linear convolution, so the periodic grid is only ``PRECONDITIONER_MARGIN`` cells
    larger than the patch instead of twice its size: measured, the GMRES product counts
    were identical (Hertz circle, ξ = 1e-3, φ = 2/m, μ = 0.3, at 128² and 287 × 323) and
    the solve took 19 % less CPU time (11.5 → 9.3 s at 287 × 323, one FFT worker).
    """

    def __init__(self, shape: tuple[int, int], cell: tuple[float, float], shear_modulus: float,
                 poisson_ratio: float, workers: int = 1):
        ny, nx = shape
        ly = scipy.fft.next_fast_len(ny + PRECONDITIONER_MARGIN, real=False)
        lx = scipy.fft.next_fast_len(nx + PRECONDITIONER_MARGIN, real=True)
        oy, ox = np.arange(ly), np.arange(lx)
        x, y = np.meshgrid(np.where(2 * ox > lx, ox - lx, ox) * float(cell[0]),
                           np.where(2 * oy > ly, oy - ly, oy) * float(cell[1]))
        self.fft = Ducc0PrunedFFT(workers)
        kxx, kyy, kxy = (self.fft.forward(k / shear_modulus, (ly, lx)).real
                         for k in cerruti_influence(x, y, *cell, poisson_ratio))
        det = kxx * kyy - kxy**2  # the symbol is real (even kernels) and positive definite
        self.spectra = [kyy / det, kxx / det, -kxy / det]  # real: half the work of complex ones
        self.shape, self.padded_shape = (ny, nx), (ly, lx)

    def apply(self, fx: np.ndarray, fy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return _apply_symbol(self.fft, self.spectra, self.shape, self.padded_shape, fx, fy)


def _apply_symbol(fft, spectra, shape, padded, fx, fy):
    """(ox, oy) = [[Sxx, Sxy], [Sxy, Syy]] * (fx, fy), spectra given as (Sxx, Syy, Sxy).

    The products accumulate in place (one temporary each): on a 578 × 650 padded grid the
    spectrum arithmetic cost as much as the transforms when written as ``a * b + c * d``.
    """
    ny, nx = shape
    sxx, syy, sxy = spectra
    hx = fft.forward(fx, padded)
    hy = fft.forward(fy, padded)
    gx = sxx * hx
    gx += sxy * hy
    hy *= syy
    hx *= sxy
    hy += hx
    ox = fft.inverse(gx, padded, shape)[:, :nx]
    oy = fft.inverse(hy, padded, shape)[:, :nx]
    return np.ascontiguousarray(ox), np.ascontiguousarray(oy)
