"""Prominent local minima of a sampled curve (the contact search's candidate contact points).

The rule is that of ``scipy.signal.find_peaks(-values, prominence=...)`` (SciPy's
``_local_maxima_1d`` and ``_peak_prominences``; Virtanen et al., *SciPy 1.0*, Nature Methods
17, 2020), written here in numpy because importing ``scipy.signal`` (for this one function;
it pulls in ``scipy.stats``) cost about 0.36 s of CPU in every process that imports the
geometry — a third of a study worker's imports (issue 17). ``tests/test_minima.py`` checks
the indices against SciPy's on real gap curves and on random signals with plateaus.

- A local minimum is a run of equal samples (a plateau, or one sample) whose neighbouring
  runs are both higher; its index is the run's middle (rounded down). Runs touching either
  end of the curve are not minima.
- Its prominence is the lower of the two heights it must climb to reach a lower point:
  walking left (right) from the minimum until a sample lower than it or the curve's end,
  the highest sample passed; the prominence is min(left, right) − value.
"""

from __future__ import annotations

import numpy as np


def local_minima(values: np.ndarray) -> np.ndarray:
    """Indices of the local minima of ``values`` (shape (n,)), increasing (module doc)."""
    x = np.asarray(values, dtype=np.float64)
    if x.size < 3:
        return np.zeros(0, dtype=np.intp)
    change = np.flatnonzero(np.diff(x) != 0.0)
    starts = np.concatenate(([0], change + 1))
    ends = np.concatenate((change, [x.size - 1]))
    v = x[starts]
    inner = np.flatnonzero((v[1:-1] < v[:-2]) & (v[1:-1] < v[2:])) + 1
    return (starts[inner] + ends[inner]) // 2


def prominences(values: np.ndarray, minima: np.ndarray) -> np.ndarray:
    """Prominence of each of ``minima`` (indices into ``values``, shape (n,)) [units of values]."""
    x = np.asarray(values, dtype=np.float64)
    out = np.empty(len(minima))
    for k, i in enumerate(minima):
        # The first sample lower than the minimum on each side bounds the walk (or the end).
        lower_left = np.flatnonzero(x[:i] < x[i])
        lower_right = np.flatnonzero(x[i + 1 :] < x[i])
        left = x[(lower_left[-1] + 1 if lower_left.size else 0) : i + 1].max()
        right = x[i : (i + 1 + lower_right[0] if lower_right.size else x.size)].max()
        # The same arithmetic as SciPy's on the negated curve: −x_i − max(−left, −right).
        out[k] = -x[i] - max(-left, -right)
    return out


def prominent_minima(values: np.ndarray, prominence: float) -> np.ndarray:
    """Indices of the local minima of ``values`` whose prominence is at least ``prominence``,
    increasing: ``scipy.signal.find_peaks(-values, prominence=prominence)[0]``."""
    minima = local_minima(values)
    return minima[prominences(values, minima) >= prominence]
