"""The contact search's prominent minima against SciPy's find_peaks, which they replace.

``tcontact.geometry.minima`` re-implements ``scipy.signal.find_peaks(-g, prominence=p)`` so
that the geometry need not import ``scipy.signal`` (issue 17: 0.36 s of CPU per process).
The reference here is SciPy itself, on the vertical gap curves the search samples (S1002 on
60E2 and UIC60 (60E1), several shifts, every 0.01 mm) and on random signals with plateaus, ties and
minima at the ends.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks

from tcontact.geometry import Installation, s1002, uic60
from tcontact.geometry.installation import installed_rail, installed_wheel, overlap
from tcontact.geometry.minima import local_minima, prominent_minima
from tcontact.geometry.profiles import MM, rail_60e2


@pytest.mark.parametrize("rail", [uic60, rail_60e2])
@pytest.mark.parametrize("shift_mm", [-3.0, 0.0, 3.0, 6.0, 8.0])
def test_gap_curves_give_scipys_minima(rail, shift_mm):
    installation = Installation(shift=shift_mm * MM)
    r = installed_rail(rail(), installation)
    w = installed_wheel(s1002(), rail(), installation)
    lo, hi = overlap(w, r)
    y = np.linspace(lo, hi, int(np.ceil((hi - lo) / (0.01 * MM))) + 1)
    g = r.surface(y)[0] - w.surface(y)[0]
    for prominence in (1e-4 * MM, 1e-3 * MM, 0.0):
        expected = find_peaks(-g, prominence=prominence)[0]
        assert np.array_equal(prominent_minima(g, prominence), expected)
    assert local_minima(g).size >= 1


def test_random_signals_with_plateaus_give_scipys_minima():
    rng = np.random.default_rng(17)
    for n in (1, 2, 3, 4, 5, 8, 50, 400):
        for _ in range(50):
            x = rng.integers(0, 4, n).astype(float)  # few levels: plateaus, ties, end runs
            for prominence in (0.0, 0.5, 1.0, 2.0, 3.5):
                assert np.array_equal(prominent_minima(x, prominence), find_peaks(-x, prominence=prominence)[0]), x
        x = rng.normal(size=n).cumsum()
        assert np.array_equal(prominent_minima(x, 0.3), find_peaks(-x, prominence=0.3)[0])
