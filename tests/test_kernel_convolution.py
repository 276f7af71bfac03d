"""The general DC-FFT convolution equals the direct double sum of the linear convolution."""

import numpy as np

from tcontact.halfspace.influence import love_influence
from tcontact.halfspace.kernel_convolution import KernelConvolution, wrapped_offsets


def _direct(kernel_fn, load, dx, dy):
    """u[j, i] = Σ K(x_i − x_k, y_j − y_l) q[l, k], summed term by term (the definition)."""
    ny, nx = load.shape
    out = np.zeros_like(load)
    for j in range(ny):
        for i in range(nx):
            for l in range(ny):
                for k in range(nx):
                    out[j, i] += kernel_fn((i - k) * dx, (j - l) * dy) * load[l, k]
    return out


def test_odd_kernel_matches_the_direct_sum():
    # A kernel odd in x and not symmetric in y (as Cerruti's are): its spectrum is complex.
    def kernel_fn(x, y):
        return x * np.exp(-(x**2 + 0.5 * y**2 + 0.3 * y) / 4.0)

    rng = np.random.default_rng(7)
    load = rng.random((5, 7))
    x, y = wrapped_offsets(5, 7, 1.0, 1.5)
    conv = KernelConvolution(kernel_fn(x, y), (5, 7))
    np.testing.assert_allclose(conv.apply(load), _direct(kernel_fn, load, 1.0, 1.5), rtol=1e-12, atol=1e-12)


def test_love_kernel_matches_the_direct_sum():
    dx, dy = 1e-4, 2e-4
    rng = np.random.default_rng(3)
    load = rng.random((4, 6)) * 1e8

    def kernel_fn(x, y):
        return love_influence(np.asarray(x, float), np.asarray(y, float), dx, dy)

    x, y = wrapped_offsets(4, 6, dx, dy)
    conv = KernelConvolution(kernel_fn(x, y), (4, 6))
    np.testing.assert_allclose(conv.apply(load), _direct(kernel_fn, load, dx, dy), rtol=1e-11)
