"""The pruned transform pairs (tcontact.halfspace.transforms) against numpy's full padded rfft2/irfft2.

The reference is ``numpy.fft`` on the whole zero-padded grid in float64 (no pruning, no
buffers: an independent implementation of the same cyclic product), so every pair is checked
against the definition, not against another pair of this module.
"""

import threading

import numpy as np
import pytest

from tcontact.halfspace import transforms
from tcontact.halfspace.transforms import (
    DEFAULT_TRANSFORM,
    Ducc0PrunedFFT,
    ScipyPrunedFFT,
    padded_shape,
    row_length,
)

# Odd and even, one-row and one-column grids, the small-patch sizes of a study (25×43, 39×40).
SHAPES = [(1, 1), (1, 7), (2, 5), (5, 1), (3, 4), (25, 43), (39, 40), (16, 33)]
# Round-off of one pair relative to the largest value: float64 at ~1e-16 × log N, float32 at ~1e-7 × log N.
RTOL = {np.float64: 1e-12, np.float32: 1e-5}
TRANSFORMS = [ScipyPrunedFFT, Ducc0PrunedFFT]


def fields(shape, dtype, seed):
    """A random field (ny, nx) and a random real factor (Ly, Lx//2 + 1) in ``dtype``."""
    rng = np.random.default_rng(seed)
    ly, lx = padded_shape(*shape)
    return rng.standard_normal(shape).astype(dtype), rng.random((ly, lx // 2 + 1)).astype(dtype) + 0.5


def reference(field, factor):
    """First ny rows (ny, Lx) of irfft2(rfft2(field zero-padded) · factor), numpy.fft in float64."""
    ly, lx = padded_shape(*field.shape)
    spectrum = np.fft.rfft2(field.astype(np.float64), s=(ly, lx)) * factor.astype(np.float64)
    return np.fft.irfft2(spectrum, s=(ly, lx))[: field.shape[0]]


def assert_pair(result, expected, dtype):
    """``result`` (ny, Lx' >= Lx): its first Lx columns ``expected`` (ny, Lx), the columns beyond zero."""
    assert result.dtype == dtype and result.flags.c_contiguous
    lx = expected.shape[1]
    assert result.shape[0] == expected.shape[0] and result.shape[1] >= lx
    np.testing.assert_array_equal(result[:, lx:], 0.0)
    scale = np.abs(expected).max()
    assert np.abs(result[:, :lx] - expected).max() <= RTOL[dtype] * scale


@pytest.mark.parametrize("make", TRANSFORMS)
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("shape", SHAPES)
def test_pair_equals_full_padded_product(make, dtype, shape):
    """product() and inverse(forward() · factor) both give the full padded product's first ny rows."""
    field, factor = fields(shape, dtype, seed=shape[0] * 100 + shape[1])
    expected = reference(field, factor)
    fft, padded = make(), padded_shape(*shape)
    assert_pair(fft.product(field, factor, padded), expected, dtype)
    spectrum = fft.forward(field, padded)
    assert spectrum.shape == (padded[0], padded[1] // 2 + 1)
    assert spectrum.dtype == (np.complex64 if dtype == np.float32 else np.complex128)
    assert_pair(fft.inverse(spectrum * factor, padded, shape), expected, dtype)


# The transforms that keep per-thread buffers, with one thread and with two (two threads also
# split the spectral multiply in halves, transforms.multiply_in_halves).
BUFFERED = [ScipyPrunedFFT, Ducc0PrunedFFT, lambda: ScipyPrunedFFT(workers=2), lambda: Ducc0PrunedFFT(workers=2)]


@pytest.mark.parametrize("make", BUFFERED)
def test_buffers_reused_across_interleaved_shapes_and_held_results(make):
    """Repeated and interleaved calls (shapes, precisions, forward and product) stay exact, and no
    later call changes an array returned earlier (the buffers are consumed within each call)."""
    fft = make()
    plan = [((25, 43), np.float64), ((25, 43), np.float32), ((39, 40), np.float64), ((25, 43), np.float64),
            ((25, 42), np.float64), ((24, 43), np.float64), ((39, 40), np.float64), ((1, 7), np.float32)] * 2
    held = []
    for i, (shape, dtype) in enumerate(plan):
        field, factor = fields(shape, dtype, seed=i)
        padded = padded_shape(*shape)
        result = fft.product(field, factor, padded)
        spectrum = fft.forward(field, padded)
        held.append((result, result.copy(), spectrum, spectrum.copy()))
        assert_pair(result, reference(field, factor), dtype)
    for result, copy, spectrum, spectrum_copy in held:
        np.testing.assert_array_equal(result, copy)
        np.testing.assert_array_equal(spectrum, spectrum_copy)
    # The steady-rolling operator's pattern: two spectra held, combined, then both inverted.
    field_a, factor = fields((25, 43), np.float64, seed=1)
    field_b, _ = fields((25, 43), np.float64, seed=2)
    padded = padded_shape(25, 43)
    ha, hb = fft.forward(field_a, padded), fft.forward(field_b, padded)
    assert_pair(fft.inverse(ha * factor, padded, (25, 43)), reference(field_a, factor), np.float64)
    assert_pair(fft.inverse(hb * factor, padded, (25, 43)), reference(field_b, factor), np.float64)


def test_ducc0_buffer_bound_and_a_failed_call(monkeypatch):
    """Layouts beyond the byte bound get fresh buffers and stay exact; a call that fails midway
    (a factor of the wrong shape) leaves the kept buffers clean for the next one."""
    fft = Ducc0PrunedFFT()
    field, factor = fields((39, 40), np.float64, seed=3)
    padded = padded_shape(39, 40)
    monkeypatch.setattr(transforms, "BUFFER_BYTES", 1000)
    for _ in range(2):
        assert_pair(fft.product(field, factor, padded), reference(field, factor), np.float64)
    assert len(fft._local.buffers) == 0
    monkeypatch.undo()
    for _ in range(2):
        assert_pair(fft.product(field, factor, padded), reference(field, factor), np.float64)
    assert len(fft._local.buffers) == 1
    with pytest.raises(ValueError):
        fft.product(field, factor[:, :-1], padded)
    assert_pair(fft.product(field, factor, padded), reference(field, factor), np.float64)
    for i in range(transforms.BUFFER_ENTRIES + 2):
        fft.product(*fields((3, 4 + i), np.float32, seed=i), padded_shape(3, 4 + i))
    assert len(fft._local.buffers) == transforms.BUFFER_ENTRIES


@pytest.mark.parametrize("make", [ScipyPrunedFFT, Ducc0PrunedFFT])
def test_two_threads_at_once(make):
    """Two threads sharing one transform, each alternating two grid shapes, get exact results."""
    fft = make()
    cases = [fields(shape, dtype, seed=s) for s, (shape, dtype) in
             enumerate([((25, 43), np.float64), ((39, 40), np.float32), ((25, 43), np.float32), ((39, 40), np.float64)])]
    expected = [reference(f, k) for f, k in cases]
    errors = []
    barrier = threading.Barrier(2)

    def work(first):
        barrier.wait()
        for _ in range(200):
            for i in (first, first + 1):
                field, factor = cases[i]
                out = fft.product(field, factor, padded_shape(*field.shape))
                if np.abs(out[:, : expected[i].shape[1]] - expected[i]).max() > RTOL[field.dtype.type] * np.abs(expected[i]).max():
                    errors.append(i)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


def test_default_transform_rows_and_workers(monkeypatch):
    """The default transform is ducc0's; its float32 rows are padded off power-of-two strides
    (row_length), its float64 rows not; a pair on a power-of-two padded grid whose layout is too
    large to keep (fresh buffers, the rows buffer returned) is exact in both precisions."""
    assert isinstance(DEFAULT_TRANSFORM, Ducc0PrunedFFT)
    assert row_length(2048, np.float32) == 2048 + transforms.FLOAT32_ROW_PAD
    assert row_length(2048, np.complex64) == 2048 + transforms.FLOAT32_ROW_PAD
    assert row_length(2048, np.float64) == 2048
    assert transforms.FLOAT32_ROW_PAD * 4 % 64 == 0  # whole cache lines: rows stay aligned
    shape = (20, 32)  # padded (40, 64): Lx a power of two
    for dtype in (np.float32, np.float64):
        field, factor = fields(shape, dtype, seed=5)
        expected = reference(field, factor)
        out = Ducc0PrunedFFT().product(field, factor, padded_shape(*shape))
        assert out.shape == (20, row_length(64, dtype))
        assert_pair(out, expected, dtype)
        fresh = Ducc0PrunedFFT()
        with monkeypatch.context() as patch:
            patch.setattr(transforms, "BUFFER_BYTES", 100)
            assert_pair(fresh.product(field, factor, padded_shape(*shape)), expected, dtype)
            assert len(fresh._local.buffers) == 0
    assert Ducc0PrunedFFT(workers=2).threads((49, 90)) == 2
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="workers"):
            Ducc0PrunedFFT(workers=bad)
