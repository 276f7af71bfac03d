"""Love's coefficients against quadrature and the far-field point load; DC-FFT vs direct sum."""

import math

import numpy as np
import pytest
from scipy import integrate

from tcontact.halfspace.influence import direct_displacement, love_influence


def quadrature(x, y, dx, dy):
    """(1/π) ∫∫ dA / r over the cell, split at the field point so the 1/r singularity is integrable."""

    def f(yp, xp):
        return 1.0 / math.hypot(x - xp, y - yp)

    xs = sorted({-dx / 2, dx / 2, *([x] if abs(x) < dx / 2 else [])})
    ys = sorted({-dy / 2, dy / 2, *([y] if abs(y) < dy / 2 else [])})
    total = 0.0
    for x0, x1 in zip(xs[:-1], xs[1:]):
        for y0, y1 in zip(ys[:-1], ys[1:]):
            total += integrate.dblquad(f, x0, x1, y0, y1, epsabs=1e-13, epsrel=1e-11)[0]
    return total / math.pi


@pytest.mark.parametrize(
    "x, y, dx, dy",
    [(0.0, 0.0, 1.0, 1.0), (0.2, -0.3, 1.0, 1.0), (1.0, 0.0, 1.0, 1.0), (2.5, 1.5, 1.0, 2.0), (0.4, 0.1, 0.5, 2.0)],
)
def test_love_against_quadrature(x, y, dx, dy):
    assert love_influence(x, y, dx, dy) == pytest.approx(quadrature(x, y, dx, dy), rel=1e-9)


def test_far_field_is_point_load():
    dx = dy = 1.0
    for r in (50.0, 500.0, 5000.0):
        point = dx * dy / (math.pi * r)
        assert love_influence(r * 0.6, r * 0.8, dx, dy) == pytest.approx(point, rel=2.0 / r**2)


def test_symmetry_and_self_value():
    d = 1.0
    assert love_influence(0.0, 0.0, d, d) == pytest.approx(4 * d * math.asinh(1.0) * 2 / math.pi / 2, rel=1e-14)
    for x, y in [(1.0, 2.0), (3.0, 0.5)]:
        v = love_influence(x, y, d, 2 * d)
        assert love_influence(-x, y, d, 2 * d) == pytest.approx(v, rel=1e-14)
        assert love_influence(x, -y, d, 2 * d) == pytest.approx(v, rel=1e-14)


@pytest.mark.parametrize("ny, nx, dx, dy", [(9, 9, 1e-4, 1e-4), (8, 12, 1e-4, 2e-4), (13, 6, 3e-4, 1e-4), (1, 5, 1e-4, 1e-4)])
def test_dcfft_equals_direct_sum(ny, nx, dx, dy, taichi_cpu):
    from tcontact.halfspace.convolution import DCFFTConvolution

    rng = np.random.default_rng(ny * 100 + nx)
    p = rng.random((ny, nx)) * 1e9
    e_star = 1.15e11
    direct = direct_displacement(p, dx, dy, e_star)
    fft = DCFFTConvolution(ny, nx, dx, dy, e_star).apply(p)
    np.testing.assert_allclose(fft, direct, rtol=1e-12, atol=1e-14 * np.abs(direct).max())


@pytest.mark.parametrize("library", ["ScipyPrunedFFT", "Ducc0PrunedFFT"])
@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("dtype, rtol", [(np.float64, 1e-12), (np.float32, 2e-6)])
def test_dcfft_threads_and_single_precision_equal_direct_sum(library, workers, dtype, rtol, taichi_cpu):
    """The pruned transform pair of each library with one or two threads, in double and in single
    precision (the solver's search transforms), against the O(N²) direct sum of Love's coefficients."""
    from tcontact.halfspace import transforms
    from tcontact.halfspace.convolution import DCFFTConvolution

    ny, nx, dx, dy, e_star = 11, 14, 1e-4, 1.5e-4, 1.15e11
    p = np.random.default_rng(7).random((ny, nx)) * 1e9
    direct = direct_displacement(p, dx, dy, e_star)
    conv = DCFFTConvolution(ny, nx, dx, dy, e_star, transform=getattr(transforms, library)(workers=workers))
    padded = conv.padded_product(p.astype(dtype))
    assert padded.dtype == dtype
    u = conv.scale * padded[:, :nx].astype(np.float64)
    np.testing.assert_allclose(u, direct, rtol=rtol, atol=rtol * np.abs(direct).max())


def test_transform_threads_are_checked():
    from tcontact.halfspace.transforms import THREADED_FROM, ScipyPrunedFFT, available_cores

    assert ScipyPrunedFFT().threads((64, 64)) == 1
    assert ScipyPrunedFFT().threads((THREADED_FROM // 1024, 1024)) == available_cores()
    assert ScipyPrunedFFT(workers=3).threads((64, 64)) == 3
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="workers"):
            ScipyPrunedFFT(workers=bad)


def chan_circulant_by_averaging(my: int, mx: int, dx: float, dy: float) -> tuple[np.ndarray, np.ndarray]:
    """(T, C): the dense influence matrix of an my × mx grid (direct sum of Love's coefficients,
    unit E*) and the two-level circulant closest to it in the Frobenius norm, built by brute force:
    each wrapped offset class gets the mean of T's entries in it (T. Chan, SIAM J. Sci. Stat.
    Comput. 9, 1988, per level)."""
    n = my * mx
    T = np.empty((n, n))
    for j in range(n):
        unit = np.zeros(n)
        unit[j] = 1.0
        T[:, j] = direct_displacement(unit.reshape(my, mx), dx, dy, 1.0).ravel()
    iy, ix = np.divmod(np.arange(n), mx)
    classes = ((iy[:, None] - iy[None, :]) % my, (ix[:, None] - ix[None, :]) % mx)
    total, count = np.zeros((my, mx)), np.zeros((my, mx))
    np.add.at(total, classes, T)
    np.add.at(count, classes, 1.0)
    first_column = total / count
    C = first_column[classes]  # C[i, j] = c(i − j mod M)
    return T, C


@pytest.mark.parametrize("ny, nx, dx, dy", [(6, 5, 1e-4, 2e-4), (8, 9, 1e-4, 1e-4), (5, 7, 2e-4, 1e-4)])
def test_the_preconditioner_is_chans_optimal_circulant_of_the_influence_matrix(ny, nx, dx, dy, taichi_cpu):
    """The eigenvalues the preconditioner divides by are those of the Frobenius-closest two-level
    circulant (built here by averaging the direct-sum matrix); they lie within T's (Chan's
    theorem), and apply_inverse is C⁻¹ on the circulant grid, cropped (5 × 7 cells: an 8-column
    circulant, the next fast length)."""
    from tcontact.halfspace.convolution import DCFFTConvolution, circulant_spectrum
    from tcontact.halfspace.transforms import circulant_shape

    my, mx = circulant_shape(ny, nx)
    T, C = chan_circulant_by_averaging(my, mx, dx, dy)
    spectrum = circulant_spectrum(ny, nx, dx, dy)
    eigenvalues = np.sort(np.linalg.eigvalsh(C))
    # The circulant the spectrum belongs to, coefficient by coefficient (C[:, 0] holds c(k, l) at k·mx + l).
    np.testing.assert_allclose(np.fft.irfft2(spectrum, s=(my, mx)), C[:, 0].reshape(my, mx), rtol=1e-12,
                               atol=1e-13 * np.abs(C).max())
    full = np.fft.fft2(C[:, 0].reshape(my, mx)).real  # every eigenvalue of C, with the half spectrum's twins
    np.testing.assert_allclose(np.sort(full.ravel()), eigenvalues, rtol=1e-11)
    t_eigenvalues = np.linalg.eigvalsh(T)
    assert t_eigenvalues.min() <= eigenvalues.min() and eigenvalues.max() <= t_eigenvalues.max()
    e_star = 1.15e11
    u = np.random.default_rng(3).random((ny, nx)) * 1e-5
    padded_u = np.zeros((my, mx))
    padded_u[:ny, :nx] = u
    expected = e_star * np.linalg.solve(C, padded_u.ravel()).reshape(my, mx)[:ny, :nx]
    got = DCFFTConvolution(ny, nx, dx, dy, e_star).apply_inverse(u)
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
