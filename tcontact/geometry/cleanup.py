"""Clean-up of measured profile points before they become a :class:`PointProfile`.

A real measurement (MiniProf, laser, a digitised drawing) brings, besides noise:
- duplicated points (the same point written twice): dropped;
- a few out-of-order points (at most 1 % of the steps go back, each point at most three
  places from its sorted position): sorted;
- parts at the ends that make the profile non-monotone in y: the flange back of a wheel
  traced past the vertical, the sides or underside of a rail head: the profile is then no
  function z(y); the longest strictly increasing run is kept when it holds at least 70 % of
  the points and the rest lie at its ends, else the points are refused;
- isolated spikes (a dust grain, a bad reading): a point that sits more than
  max(10 σ, 10 µm) off the chord of its two neighbours while they deviate by about half as
  much the other way (the signature of one bad point, not of a kink) is put on the chord;
  more than 1 % spikes is refused as a damaged file.
Each repair returns a one-line report; :func:`clean_points` raises
:class:`InvalidInputError` with what to do otherwise.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError

MM = 1e-3
SPIKE_MIN = 10e-6  # m: smaller deviations are left to the smoothing
SPIKE_SIGMAS = 10.0
MAX_SPIKE_FRACTION = 0.01
MIN_RUN_FRACTION = 0.7


def _crop_hint(body: str) -> str:
    return f"--{body}-crop A:B (Python: y_range=)"


def drop_duplicates(y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Drop points equal to their predecessor; report how many."""
    same = np.concatenate([[False], (np.diff(y) == 0) & (np.diff(z) == 0)])
    if not same.any():
        return y, z, []
    k = int(np.flatnonzero(same)[0])
    report = f"dropped {int(same.sum())} duplicated point(s) (first at y = {y[k] / MM:.4g} mm)"
    return y[~same], z[~same], [report]


def sort_local_disorder(y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Sort points out of order by at most three places, if at most 1 % of the steps go back."""
    dy = np.diff(y)
    if np.all(dy > 0) or np.count_nonzero(dy < 0) > max(1.0, 0.01 * dy.size):
        return y, z, []
    order = np.argsort(y, kind="stable")
    moved = np.abs(order - np.arange(y.size))
    if moved.max() > 3 or np.any(np.diff(y[order]) == 0):
        return y, z, []
    report = f"sorted {int(np.count_nonzero(moved))} out-of-order point(s) (first at y = {y[order][moved > 0][0] / MM:.4g} mm)"
    return y[order], z[order], [report]


def crop_to_monotone(y: np.ndarray, z: np.ndarray, body: str, name: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Keep the longest strictly increasing run of y if the rest are end parts (see module doc)."""
    dy = np.diff(y)
    if np.all(dy > 0):
        return y, z, []
    breaks = np.flatnonzero(dy <= 0)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks + 1, [y.size]])
    k = int(np.argmax(ends - starts))
    lo, hi = int(starts[k]), int(ends[k])
    if hi - lo < MIN_RUN_FRACTION * y.size:
        j = int(breaks[0])
        raise InvalidInputError(
            f"{name}: y runs back at y = {y[j + 1] / MM:.4g} mm (point {j + 2}) and its longest monotone "
            f"part holds only {hi - lo} of {y.size} points: this is no profile z(y); check the file "
            f"(a shuffled or multi-trace file?) or keep one part with {_crop_hint(body)}"
        )
    parts = []
    if lo > 0:
        parts.append(f"{lo} point(s) before y = {y[lo] / MM:.4g} mm")
    if hi < y.size:
        parts.append(f"{y.size - hi} point(s) after y = {y[hi - 1] / MM:.4g} mm")
    what = "flange back" if body == "wheel" else "head side / underside"
    report = (
        f"dropped {' and '.join(parts)} where the trace turns back in y (the {what}: not a function "
        f"z(y)); {_crop_hint(body)} chooses the range yourself"
    )
    return y[lo:hi], z[lo:hi], [report]


def repair_spikes(y: np.ndarray, z: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Put isolated spikes on the chord of their neighbours (see module doc)."""
    if y.size < 7:
        return y, z, []
    w = (y[2:] - y[1:-1]) / (y[2:] - y[:-2])
    chord = w * z[:-2] + (1.0 - w) * z[2:]
    d = np.concatenate([[0.0], z[1:-1] - chord, [0.0]])
    sigma = 1.4826 * float(np.median(np.abs(d[1:-1] - np.median(d[1:-1]))))
    limit = max(SPIKE_SIGMAS * sigma, SPIKE_MIN)
    big = np.abs(d) > limit
    ratio_l = np.concatenate([[0.0], -d[:-1]]) / np.where(d == 0, 1.0, d)
    ratio_r = np.concatenate([-d[1:], [0.0]]) / np.where(d == 0, 1.0, d)
    spike = big & (ratio_l > 0.25) & (ratio_l < 0.75) & (ratio_r > 0.25) & (ratio_r < 0.75)
    count = int(spike.sum())
    if count == 0:
        return y, z, []
    if count > MAX_SPIKE_FRACTION * y.size:
        raise InvalidInputError(
            f"{name}: {count} of {y.size} points are isolated spikes (more than "
            f"{MAX_SPIKE_FRACTION:.0%}): the file looks damaged; check the measurement"
        )
    z = z.copy()
    idx = np.flatnonzero(spike)
    z[idx] = chord[idx - 1]
    k = int(idx[0])
    report = (
        f"replaced {count} isolated spike(s) by the chord of their neighbours (first at y = "
        f"{y[k] / MM:.4g} mm, {abs(d[k]) * 1e6:.3g} µm off; the limit is {limit * 1e6:.3g} µm)"
    )
    return y, z, [report]


def clean_points(y, z, body: str, name: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Apply the clean-up rules in order; return the points [m] and the one-line reports.

    The points are first oriented so that y mostly increases (file order is a convention).
    """
    y = np.asarray(y, dtype=np.float64).ravel()
    z = np.asarray(z, dtype=np.float64).ravel()
    if y.size >= 2 and np.count_nonzero(np.diff(y) < 0) > 0.5 * (y.size - 1):
        y, z = y[::-1], z[::-1]
    reports: list[str] = []
    if y.size < 5 or not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        return y, z, reports  # validate_points says what is wrong
    for step in (drop_duplicates, sort_local_disorder):
        y, z, r = step(y, z)
        reports += r
    y, z, r = crop_to_monotone(y, z, body, name)
    reports += r
    y, z, r = repair_spikes(y, z, name)
    reports += r
    return y, z, reports
