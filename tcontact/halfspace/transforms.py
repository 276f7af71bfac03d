"""The one small interface behind which the FFTs of the convolution live.

A transform computes the spectrum of an (ny, nx) field zero-padded to (Ly, Lx), brings a
spectrum back cropped to its first ny rows, and does both around a multiply by a real
spectrum (the DC-FFT product). Both implementations prune the transforms that only see
zeros: the row transforms of the Ly − ny padded rows going forward, and those of the rows
that the crop drops coming back — half the row work, measured 1.3–2.8× faster than a full
padded ``rfft2``/``irfft2`` pair (256² to 1024², one thread).

- :class:`ScipyPrunedFFT`: scipy.fft (pocketfft), the padding done by its ``n=`` argument.
- :class:`Ducc0PrunedFFT` (the default, :data:`DEFAULT_TRANSFORM`): ducc0.fft (the successor
  of pocketfft, by its author), writing into per-thread buffers: no padding copies, the column
  pass in place, float32 rows off power-of-two strides (:func:`row_length`). Measured faster
  than :class:`ScipyPrunedFFT` for every pair, both precisions, 49×90 to 3087×4096 padded
  points (benchmarks/RESULTS.md, "Issue 17: float32 rows off power-of-two strides").

A GPU or other transform can replace them by providing the three methods of
:class:`RealTransform`.

Threads: padded grids of :data:`THREADED_FROM` points and more are transformed with every
core this process may run on (as Taichi's kernels are), smaller ones with one thread, where
starting threads costs more than it saves (measured on the 2-core VM, see the constant).
"""

from __future__ import annotations

import os
import threading
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from typing import Protocol

import ducc0
import numpy as np
import scipy.fft


class RealTransform(Protocol):
    """Zero-padded 2-D real-to-complex transform pair on float64 or float32 fields (complex128 or complex64 spectra).

    Every array returned belongs to the caller: no later call writes into it.
    """

    def forward(self, field: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        """Spectrum (Ly, Lx//2 + 1), complex128 (complex64 for float32), of the (ny, nx) field zero-padded to (Ly, Lx)."""

    def inverse(self, spectrum: np.ndarray, padded_shape: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
        """The first ny rows of irfft2(spectrum) as the first Lx columns of a C-contiguous (ny, Lx') array.

        Lx' >= Lx: an implementation may pad its rows (columns from Lx on are then zero; see
        :func:`row_length`). May overwrite ``spectrum``. The caller crops the first nx columns
        (fused with scaling in a kernel).
        """

    def product(self, field: np.ndarray, factor: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        """``inverse(forward(field) · factor)``: the first ny rows of the padded cyclic product, as :meth:`inverse`.

        ``factor``: a real spectrum (Ly, Lx//2 + 1) in the field's precision.
        """


#: Padded grids of at least this many points (Ly·Lx) are transformed with several threads:
#: 1.5 · 2^18. ducc0 pairs with their multiply, one thread / two, best of 20 with 32 MB of
#: other memory written between (2026-12-25, benchmarks/RESULTS.md): float32 384×512 1.11 /
#: 1.67 ms, 512×512 1.64 / 1.61, 512×768 1.43 / 1.47, 600×800 2.46 / 1.66, 770×1024 4.17 /
#: 3.29, 784×1024 4.35 / 3.59; float64 512×768 2.52 / 2.22, 770×1024 7.55 / 4.66 ms (the
#: middle level of a 1024² solve and its fine preconditioner pair, one thread under 2^20 before).
THREADED_FROM = 3 << 17


def available_cores() -> int:
    """Cores this process may run on (its affinity mask where the platform has one)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def default_threads(padded_shape: tuple[int, int]) -> int:
    """Threads for transforms on a padded grid: :func:`available_cores` from :data:`THREADED_FROM` points, else 1."""
    return available_cores() if padded_shape[0] * padded_shape[1] >= THREADED_FROM else 1


def checked_workers(workers: int | None) -> int | None:
    """``workers`` if it is None (automatic) or an integer >= 1, else ValueError."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers = {workers!r} must be None (automatic) or an integer >= 1")
    return workers


def real_dtype(dtype) -> type:
    """float32 for float32 / complex64, float64 for every other dtype (the precision of a pair)."""
    return np.float32 if np.dtype(dtype) in (np.float32, np.complex64) else np.float64


def spectrum_dtype(dtype) -> type:
    """complex64 for a float32 pair, complex128 for a float64 one (see :func:`real_dtype`)."""
    return np.complex64 if real_dtype(dtype) is np.float32 else np.complex128


#: Extra elements at the end of each float32 row buffer of :class:`Ducc0PrunedFFT`; see :func:`row_length`.
FLOAT32_ROW_PAD = 16


def row_length(lx: int, dtype) -> int:
    """Elements per row of a real row buffer of padded length ``lx`` in :class:`Ducc0PrunedFFT`.

    float32 rows are ``lx`` + :data:`FLOAT32_ROW_PAD` long. ducc0 (0.42) transforms several
    rows at once (SIMD across rows); with a row stride of a multiple of 4 KiB (float32 rows of
    1024, 2048, 4096 points: every padded grid of a power-of-two window) those rows fall on
    the same cache sets, and its float32 c2r / r2c of 771 rows of 2048 took 8.4 / 3.3 ms
    against 2.5 / 2.3 ms with 16 floats more per row (1541 rows of 4096: 34 / 13 ms against
    7.9 / 7.2 ms; 385 × 1024: 2.1 / 0.7 against 0.45 / 0.50 ms; no difference at 512 or 1000
    points or in float64; one thread, best of 10, 2026-12-25, benchmarks/RESULTS.md).
    """
    return lx + FLOAT32_ROW_PAD if real_dtype(dtype) is np.float32 else lx


class PerThreadTransform:
    """What both pruned transforms share: the threads of a pair and a per-thread buffer cache.

    ``workers``: threads per transform; None (default): :func:`default_threads`.
    """

    def __init__(self, workers: int | None = None):
        self.workers = checked_workers(workers)
        #: This thread's buffer cache (:func:`kept_buffers`).
        self._local = threading.local()

    def threads(self, padded_shape: tuple[int, int]) -> int:
        """Threads used for a padded grid of ``padded_shape``."""
        return default_threads(padded_shape) if self.workers is None else self.workers


class ScipyPrunedFFT(PerThreadTransform):
    """scipy.fft (pocketfft) with pruned row transforms.

    :meth:`forward` and :meth:`inverse` pad by scipy's ``n=``; :meth:`product` keeps its
    spectrum in a per-thread buffer (:func:`kept_buffers`, :data:`SCIPY_BUFFER_BYTES`), consumed
    within the call, and returns a fresh array. ``workers``: as :class:`PerThreadTransform`.
    """

    def forward(self, field: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        ly, lx = padded_shape
        w = self.threads(padded_shape)
        rows = scipy.fft.rfft(field, n=lx, axis=1, workers=w)
        return scipy.fft.fft(rows, n=ly, axis=0, overwrite_x=True, workers=w)

    def inverse(self, spectrum: np.ndarray, padded_shape: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
        ly, lx = padded_shape
        ny = shape[0]
        w = self.threads(padded_shape)
        cols = scipy.fft.ifft(spectrum, axis=0, overwrite_x=True, workers=w)
        return scipy.fft.irfft(cols[:ny], n=lx, axis=1, workers=w)

    def product(self, field: np.ndarray, factor: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        # The spectrum in a per-thread buffer, the column passes in place on it: no zero-padded
        # array allocated and copied per pair by scipy (its ``n=`` padding, ``_fix_shape``), and
        # the multiply on both cores; bit for bit the same product, measured 1.06–1.14× faster a
        # pair at 1568×2048–6174×8192 padded float32, one pair (benchmarks/RESULTS.md).
        (ly, lx), ny = padded_shape, field.shape[0]
        w = self.threads(padded_shape)
        complex_dtype = spectrum_dtype(field.dtype)
        (spectrum,), _ = kept_buffers(self._local, (ly, lx, complex_dtype),
                                      lambda: (np.empty((ly, lx // 2 + 1), complex_dtype),), SCIPY_BUFFER_BYTES)
        spectrum[:ny] = scipy.fft.rfft(field, n=lx, axis=1, workers=w)
        spectrum[ny:] = 0.0
        columns = scipy.fft.fft(spectrum, axis=0, overwrite_x=True, workers=w)  # in place: a view of the buffer
        multiply_in_halves(columns, factor, w)
        columns = scipy.fft.ifft(columns, axis=0, overwrite_x=True, workers=w)
        return scipy.fft.irfft(columns[:ny], n=lx, axis=1, workers=w)


#: Per thread, the buffers of at most this many pair layouts (a multilevel solve's levels in
#: both precisions) ...
BUFFER_ENTRIES = 6
#: ... taking at most this many bytes together; a layout larger than this by itself gets
#: fresh buffers for each call. A grid's pairs use three layouts: K in float32 (rows
#: ny × (Lx + 16) float32, spectrum Ly × (Lx/2 + 1) complex64, ~24 B per fine cell), K in
#: float64 (~48 B per cell) and the preconditioner's C⁻¹ in float32 (~8 B per cell). Kept: a
#: 1024² Hertz solve (1024×771 cells) 64 MB for its fine level and 16 MB for the 512² one; a
#: 2048² solve 253 MB (2048×1541) + its coarse levels' (LRU); a 4096² solve its fine float32
#: layouts, 303 + 101 MB (4096×3082), while its float64 one, 607 MB, is made afresh for
#: each of its three pairs (its rows buffer then carries the result back).
BUFFER_BYTES = 448 << 20
#: The same limit for :class:`ScipyPrunedFFT`'s spectrum buffers (Ly × (Lx/2 + 1) complex per layout).
SCIPY_BUFFER_BYTES = 256 << 20
#: Two threads for :func:`multiply_in_halves`.
_MULTIPLY_POOL = ThreadPoolExecutor(max_workers=2, thread_name_prefix="tcontact-multiply")


def kept_buffers(local: threading.local, key: tuple, make, max_bytes: int) -> tuple[tuple[np.ndarray, ...], bool]:
    """The arrays ``make()`` gives for ``key``, kept in this thread's cache on ``local``; and whether kept.

    The cache holds at most :data:`BUFFER_ENTRIES` layouts taking at most ``max_bytes``
    together (the least recently used go first); a layout larger than ``max_bytes`` by itself
    is made afresh at every call (kept: False).
    """
    cache = getattr(local, "buffers", None)
    if cache is None:
        cache = local.buffers = OrderedDict()
    entry = cache.get(key)
    if entry is not None:
        cache.move_to_end(key)
        return entry, True
    entry = make()
    if sum(a.nbytes for a in entry) <= max_bytes:
        cache[key] = entry
        while len(cache) > BUFFER_ENTRIES or sum(a.nbytes for arrays in cache.values() for a in arrays) > max_bytes:
            cache.popitem(last=False)
    return entry, key in cache


def multiply_in_halves(spectrum: np.ndarray, factor: np.ndarray, threads: int) -> None:
    """``spectrum *= factor`` in place, the two halves of the rows in two threads where ``threads`` > 1.

    numpy's multiply runs on one core (it releases the GIL, so two threads share the work):
    measured 1.6 → 0.9 ms for a 1568×1025 complex64 spectrum (2 cores).
    """
    if threads < 2:
        np.multiply(spectrum, factor, out=spectrum)
        return
    half = spectrum.shape[0] // 2
    parts = [(spectrum[:half], factor[:half]), (spectrum[half:], factor[half:])]
    list(_MULTIPLY_POOL.map(lambda part: np.multiply(part[0], part[1], out=part[0]), parts))


class Ducc0PrunedFFT(PerThreadTransform):
    """ducc0.fft with pruned row transforms, in reusable per-thread buffers (the default transform).

    Two buffers per (padded shape, field shape, precision) and thread: the padded rows
    (ny, :func:`row_length`), whose columns from nx on stay zero, and the spectrum
    (Ly, Lx//2 + 1), whose rows from ny on are zero before each pair. Both are consumed within
    one call; every returned array is freshly allocated, so a caller may hold any number of
    them (a layout too large to keep, :data:`BUFFER_BYTES`, is made afresh for the call, and its
    rows buffer then carries the result back). Per thread (``threading.local``), since a Dask
    executor may run cases in threads of one process.
    """

    def _buffers(self, field: np.ndarray, padded_shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray, bool]:
        """(padded rows with ``field`` written in, zero-padded spectrum buffer, kept for reuse)."""
        (ny, nx), (ly, lx) = field.shape, padded_shape
        dtype = real_dtype(field.dtype)
        complex_dtype = spectrum_dtype(dtype)
        (rows, spectrum), kept = kept_buffers(
            self._local, (ly, lx, ny, nx, dtype),
            lambda: (np.zeros((ny, row_length(lx, dtype)), dtype), np.zeros((ly, lx // 2 + 1), complex_dtype)),
            BUFFER_BYTES)
        rows[:, :nx] = field
        return rows, spectrum, kept

    def _rows_forward(self, field: np.ndarray, padded_shape: tuple[int, int], threads: int):
        """The padded-row transforms of ``field`` into the first ny rows of the spectrum buffer; (rows, spectrum, kept)."""
        rows, spectrum, kept = self._buffers(field, padded_shape)
        ducc0.fft.r2c(rows[:, : padded_shape[1]], axes=(1,), out=spectrum[: field.shape[0]], nthreads=threads)
        return rows, spectrum, kept

    def forward(self, field: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        w = self.threads(padded_shape)
        _, spectrum, _ = self._rows_forward(field, padded_shape, w)
        # Out of place: the buffer's padded rows stay zero for the next call.
        return ducc0.fft.c2c(spectrum, axes=(0,), out=np.empty_like(spectrum), nthreads=w)

    def inverse(self, spectrum: np.ndarray, padded_shape: tuple[int, int], shape: tuple[int, int]) -> np.ndarray:
        w = self.threads(padded_shape)
        if not spectrum.flags.c_contiguous or spectrum.dtype not in (np.complex64, np.complex128):
            spectrum = np.ascontiguousarray(spectrum, dtype=np.complex128)
        return self._rows_inverse(spectrum, padded_shape, shape[0], w)

    @staticmethod
    def _rows_inverse(spectrum: np.ndarray, padded_shape: tuple[int, int], ny: int, threads: int,
                      out: np.ndarray | None = None) -> np.ndarray:
        """Column pass in place on ``spectrum``, then the row transforms of its first ny rows.

        Into ``out`` (ny, :func:`row_length`) whose columns from Lx on are zero, or a fresh such array.
        """
        ducc0.fft.c2c(spectrum, axes=(0,), forward=False, inorm=2, out=spectrum, nthreads=threads)
        lx, dtype = padded_shape[1], real_dtype(spectrum.dtype)
        if out is None:
            out = np.empty((ny, row_length(lx, dtype)), dtype)
            out[:, lx:] = 0.0
        ducc0.fft.c2r(spectrum[:ny], axes=(1,), lastsize=lx, forward=False, inorm=2, out=out[:, :lx],
                      nthreads=threads, allow_overwriting_input=True)
        return out

    def product(self, field: np.ndarray, factor: np.ndarray, padded_shape: tuple[int, int]) -> np.ndarray:
        w = self.threads(padded_shape)
        rows, spectrum, kept = self._rows_forward(field, padded_shape, w)
        # In place: measured 20-25 % faster at 1568×2048 padded than into a second buffer (less memory traffic).
        try:
            ducc0.fft.c2c(spectrum, axes=(0,), out=spectrum, nthreads=w)
            multiply_in_halves(spectrum, factor, w)
            # Buffers made for this call alone: the rows buffer (its columns from Lx on zero) takes
            # the result, which saves a third array of the pair's size (the float64 pairs of a 4096² solve).
            return self._rows_inverse(spectrum, padded_shape, field.shape[0], w, out=None if kept else rows)
        finally:
            if kept:
                spectrum[field.shape[0]:] = 0.0  # the padded rows, zero again for the next pair


#: The transform of every :class:`~tcontact.halfspace.convolution.DCFFTConvolution` not given
#: one; shared, so that its per-thread buffers serve every solve of the process.
DEFAULT_TRANSFORM = Ducc0PrunedFFT()


def padded_shape(ny: int, nx: int) -> tuple[int, int]:
    """Smallest fast FFT shape >= (2ny − 1, 2nx − 1) for a linear (non-cyclic) convolution."""
    return (
        scipy.fft.next_fast_len(2 * ny - 1, real=False),
        scipy.fft.next_fast_len(2 * nx - 1, real=True),
    )


def circulant_shape(ny: int, nx: int) -> tuple[int, int]:
    """Smallest fast FFT shape >= (ny, nx): the grid of the circulant preconditioner (no padding needed)."""
    return scipy.fft.next_fast_len(ny, real=False), scipy.fft.next_fast_len(nx, real=True)
