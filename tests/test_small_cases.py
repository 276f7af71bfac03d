"""The fast paths behind small wheel/rail cases give the same numbers as the slow ones.

Each fast path (issue 17's small-case work) has a slower path it must reproduce exactly:
the scalar profile evaluation against the array one, the drop-only search against the full
contact search, a load step on cached geometry (contact search, roll, patch gaps) against the
same case computed from empty caches, and the grouping of a study's cases into tasks against
the cases it was given.
"""

from __future__ import annotations

import numpy as np
import pytest

from tcontact.casework import wheel_rail as wr
from tcontact.geometry import wheelset
from tcontact.geometry.installation import Installation, installed_rail
from tcontact.geometry.profiles import rail_60e2, s1002, uic60
from tcontact.geometry.search import placed_drop, search_placed
from tcontact.sweep import chunk_cases, run_case, study_from_mapping


@pytest.mark.parametrize("profile", [s1002(), uic60(), rail_60e2()], ids=lambda p: p.name)
def test_scalar_profile_evaluation_equals_the_array_path_bit_for_bit(profile):
    rng = np.random.default_rng(17)
    # Random points plus the ends and every section joint (where the section choice matters).
    ys = np.concatenate([rng.uniform(profile.y_min, profile.y_max, 3000), [profile.y_min, profile.y_max],
                         np.array(profile.breakpoints_mm) * 1e-3])
    z, d1, d2 = profile.derivatives(ys)
    for k, y in enumerate(ys):
        for scalar_input in (float(y), np.asarray(y)):
            got = profile.derivatives(scalar_input)
            assert [float(v) for v in got] == [z[k], d1[k], d2[k]], (y, got)
    # Arrays of up to SCALAR_POINTS points go point by point: the same numbers and shapes.
    for points in (ys[:1], ys[3:6], ys[-4:].reshape(2, 2)):
        got = profile.derivatives(points)
        want = profile.derivatives(np.concatenate([points.ravel(), ys[6:3000]]))
        for g, w in zip(got, want):
            assert g.shape == points.shape and g.dtype == np.float64
            assert g.ravel().tolist() == w[: points.size].tolist(), points


def test_an_inclined_rail_placed_at_one_float_gives_the_array_path_bit_for_bit():
    """PlacedProfile.parameter's float path (the refinement's) against its array path at the
    same point (a 0-d array: a longer array iterates Newton until its last point converges),
    on the 1:40 rail over and beyond its lateral range (clipped there, Newton's 30 steps)."""
    rail = installed_rail(uic60(), Installation())
    ys = np.concatenate([np.linspace(-0.045, 0.045, 301), np.random.default_rng(3).uniform(-0.036, 0.037, 200)])
    for y in ys:
        want = [float(v) for v in rail.surface(np.asarray(y))]
        assert [float(v) for v in rail.surface(float(y))] == want, y
        assert float(rail.height(float(y))) == want[0]


@pytest.mark.filterwarnings("ignore:All-NaN slice")
def test_scalar_profile_evaluation_refuses_what_the_array_path_refuses():
    from tcontact.errors import InvalidInputError

    profile = s1002()
    with pytest.raises(InvalidInputError, match="defined for y in"):
        profile.derivatives(profile.y_max + 1e-6)
    with pytest.raises(InvalidInputError, match="NaN"):
        profile.derivatives(float("nan"))


def test_drop_only_search_lowers_the_wheel_as_the_full_search_does():
    track = Installation()
    for position in (wheelset.WheelsetPosition(0.0, 0.0, 0.0), wheelset.WheelsetPosition(8e-3, 19.2e-3, -8.6e-3)):
        for side in wheelset.SIDES:
            placed = wheelset.placed_wheel(s1002(), uic60(), track, wheelset.side_position(side, position))
            assert placed_drop(*placed) == search_placed(*placed).wheel.z_offset


def _cases(loads: str, y: str = "3,8"):
    return study_from_mapping({
        "name": "small", "sweep": {"y": y, "yaw_per_y": "2.4mrad/mm", "roll": "auto", "load": loads, "method": "grid"},
        "material": {"young": "209920MPa", "poisson": 0.28}, "grid": {"cell": "0.2mm"},
    }).cases()


def _clear_geometry_caches():
    wr.clear_caches()


def test_a_load_step_on_cached_geometry_equals_the_case_from_empty_caches():
    """y = 3 mm (one patch a wheel) and 8 mm (flange contact on the right wheel)."""
    cases = _cases("8kN,10kN")
    step = {(c.load, c.wheelset[0]): c for c in cases}
    _clear_geometry_caches()
    cold = {y: run_case(step[(8e3, y)]) for y in (3e-3, 8e-3)}
    _clear_geometry_caches()
    for y in (3e-3, 8e-3):
        run_case(step[(10e3, y)])  # fills the caches for this placement
    cached_searches = wheelset.wheel_search.cache_info().currsize
    for y in (3e-3, 8e-3):
        warm = run_case(step[(8e3, y)])
        assert [r["status"] for r in warm.rows] == ["ok"] * len(cold[y].rows)
        assert warm.fields.keys() == cold[y].fields.keys()
        for key, value in cold[y].fields.items():
            assert np.array_equal(warm.fields[key], value), key
        for a, b in zip(warm.rows, cold[y].rows):
            assert (a["roll_rad"], a["normal_force_N"], a["p_max_MPa"]) == (b["roll_rad"], b["normal_force_N"],
                                                                             b["p_max_MPa"])
    # The load steps hit the caches: no new search was made for them.
    assert wheelset.wheel_search.cache_info().currsize == cached_searches == 4


def test_cases_of_one_placement_share_a_task_up_to_a_cap():
    cases = _cases("5kN,6kN,7kN,8kN", y="0:2:1")  # 3 placements × 4 loads, load-major order
    chunks = chunk_cases(cases, workers=1)
    assert [len(c) for c in chunks] == [3, 3, 3, 1, 1, 1]  # cap ⌈12 / 4⌉ = 3 cases a task
    for chunk in chunks:
        assert len({c.placement for c in chunk}) == 1
    assert sorted(c.case_id for ch in chunks for c in ch) == sorted(c.case_id for c in cases)
    # Many workers: the cap falls to one case a task, as before grouping.
    assert all(len(c) == 1 for c in chunk_cases(cases, workers=8))


def test_the_kernel_spectra_of_many_small_grids_stay_cached_and_large_ones_as_before(monkeypatch):
    """A study's patches each have their own small grid: beyond the last four grids, spectra
    are kept while they fit KERNEL_CACHE_BYTES (the same array is handed back); with no room
    (as for large grids) only the last KERNEL_CACHE_ENTRIES stay, as before."""
    from tcontact.halfspace import convolution

    def spectra(tag: float) -> list:  # a cell size no other test uses: fresh cache entries
        return [convolution.kernel_spectrum(20 + k, 30, 2e-4 * (1 + tag), 2e-4) for k in range(10)]

    first = spectra(1e-7)
    assert all(a is b for a, b in zip(first, spectra(1e-7)))
    monkeypatch.setattr(convolution, "KERNEL_CACHE_BYTES", 0)
    first = spectra(2e-7)
    again = spectra(2e-7)  # each recomputed spectrum evicts the oldest again
    assert not any(a is b for a, b in zip(first, again))
    kept = [convolution.kernel_spectrum(20 + k, 30, 2e-4 * (1 + 2e-7), 2e-4) for k in range(6, 10)]
    assert all(a is b for a, b in zip(again[6:], kept))


def test_a_wheel_locus_sampled_from_its_table_equals_track_of_bit_for_bit():
    """The gap's frame curves read the locus table (and a lowered wheel keeps it): the same
    numbers as evaluating the locus at those profile points again."""
    position = wheelset.WheelsetPosition(8e-3, 19.2e-3, -8.6e-3)
    locus, rail, _ = wheelset.placed_wheel(s1002(), uic60(), Installation(), position)
    table = locus.table  # what the search reads before it lowers the wheel
    lowered = locus.lifted_to(1.25e-3)
    for placed in (locus, lowered, rail):
        u, y, z = placed.sampled(wheelset.LOCUS_STEP)
        want_y, want_z = placed.track_of(np.array(u))
        assert np.array_equal(y, want_y) and np.array_equal(z, want_z)
    assert lowered.table is table
