"""Wheel/rail gaps and the solve through the whole geometry path."""

import math
import warnings

import numpy as np
import pytest

from tcontact.errors import GridResolutionWarning, InvalidInputError, NoContactError
from tcontact.geometry.gap import build_gap, solve_wheel_rail, wheel_rail_patches, wheel_rail_problems
from tcontact.geometry.installation import Installation
from tcontact.geometry.profiles import Polynomial, Section, SectionProfile, circle_profile, s1002, uic60
from tcontact.geometry.search import contact_search
from tcontact.normal.grid import GridSettings
from tcontact.normal.hertz import hertz_exact
from tcontact.normal.methods import solve

MM = 1e-3
COARSE = GridSettings(default_cells_per_semi_axis=14, tolerance=1e-7)


def _flat_wheel(half_width=0.06):
    """A cylindrical wheel (flat lateral profile)."""
    return SectionProfile("flat", "wheel", (Section("flat", -half_width / MM, half_width / MM,
                                                     Polynomial((0.0, 0.0))),))


AXIS = Installation(inclination=0.0, datum="axis")


@pytest.mark.parametrize("wheel, b_wheel", [(_flat_wheel(), 0.0), (circle_profile(0.5, "wheel", 0.06), 1.0)],
                         ids=["cylinder", "circle"])
def test_circle_profiles_give_hertz_through_the_whole_path(taichi_cpu, e_star, wheel, b_wheel):
    rail = circle_profile(0.3, "rail", 0.035)
    load = 1e5
    res = solve_wheel_rail(wheel, rail, AXIS, load=load, e_star=e_star, settings=COARSE)
    assert len(res.results) == 1
    a = 0.5 / 0.46
    b = 0.5 / 0.3 + b_wheel * 0.5 / 0.5
    exact = hertz_exact(a, b, load, e_star)
    s = res.results[0].summary
    assert s.normal_force == pytest.approx(load, rel=1e-9)
    assert s.p_max == pytest.approx(exact.p_max, rel=0.02)
    assert s.area == pytest.approx(exact.area, rel=0.04)
    assert s.approach == pytest.approx(exact.approach, rel=0.01)
    dx, dy = res.results[0].pressure.cell
    assert abs(s.semi_axis_x - exact.semi_axis_x) <= dx
    assert abs(s.semi_axis_y - exact.semi_axis_y) <= dy
    assert res.results[0].summary.centroid[1] == pytest.approx(0.0, abs=dy)
    # Hertz on the same contact point uses exactly these curvatures.
    hz = solve_wheel_rail(wheel, rail, AXIS, load=load, e_star=e_star, method="hertz")
    assert hz.results[0].summary.p_max == pytest.approx(exact.p_max, rel=1e-9)


def test_gap_protocol_and_quadratic_limit(e_star):
    search = contact_search(s1002(), uic60(), Installation(shift=3 * MM))
    gap = build_gap(search, search.contact)
    a, b = gap.curvatures
    assert gap(0.0, 0.0) == pytest.approx(0.0, abs=1e-12)
    x = np.linspace(-8, 8, 41)[None, :] * MM
    y = np.linspace(-6, 6, 31)[:, None] * MM
    h = gap(x, y)
    assert h.shape == (31, 41) and h.min() >= -1e-12
    # Near the point the gap is the Hertz quadratic A x² + B y².
    for xx, yy in [(1e-3, 0.0), (0.0, 0.3e-3), (0.0, -0.3e-3)]:
        assert gap(xx, yy) == pytest.approx(a * xx**2 + b * yy**2, rel=0.02)
    # Sizing: window holds the Hertz ellipse; load_for_approach inverts the Hertz law.
    hz = hertz_exact(a, b, 1e5, e_star)
    w = gap.window(1e5, e_star, 1.25)
    assert w.x_max >= hz.semi_axis_x and -w.x_min >= hz.semi_axis_x
    assert gap.load_for_approach(hz.approach, e_star) == pytest.approx(1e5, rel=1e-6)


def test_rolling_radius_varies_across_the_patch():
    search = contact_search(s1002(), uic60(), Installation(shift=3 * MM))
    gap = build_gap(search, search.contact)
    gamma = search.contact.contact_angle
    for s in (-4e-3, 0.0, 4e-3):
        rho = float(np.interp(s, gap.s, gap.rolling_radius))
        x = 5e-3
        rise = gap(x, s) - gap(0.0, s)
        assert rise == pytest.approx(x**2 / (2 * rho) * float(np.interp(s, gap.s, gap.projection)), rel=1e-3)
        assert float(np.interp(s, gap.s, gap.projection)) == pytest.approx(math.cos(gamma), abs=0.03)
    # S1002 near the flange root: the radius grows towards the flange (−y on the wheel).
    assert np.interp(-4e-3, gap.s, gap.rolling_radius) > np.interp(4e-3, gap.s, gap.rolling_radius) + 0.2 * MM


def test_flange_patch_is_solved_in_its_inclined_plane(e_star):
    problems = wheel_rail_problems(s1002(), uic60(), Installation(shift=9 * MM), 1e5, e_star)
    assert len(problems) == 1
    point, problem = problems[0]
    assert math.degrees(point.contact_angle) > 60
    # A vertical load of 100 kN needs N = Q / cos γ on the inclined flange.
    assert problem.load == pytest.approx(1e5 / math.cos(point.contact_angle), rel=1e-9)
    res = solve(problem, "hertz")
    assert res.summary.normal_force == pytest.approx(problem.load)
    a, b = problem.curvatures
    assert b > 10 * a  # narrow flange patch: sharp lateral curvature (R_rail = 13 mm)


def test_two_patch_force_balance_and_common_approach(taichi_cpu, e_star):
    inst = Installation(shift=5 * MM)
    load = 2e4
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GridResolutionWarning)
        res = solve_wheel_rail(s1002(), uic60(), inst, load=load, e_star=e_star,
                               settings=GridSettings(default_cells_per_semi_axis=8, tolerance=1e-6))
    assert len(res.results) == 2
    angles = [p.contact_angle for p in res.patches]
    assert math.degrees(max(angles)) > 15 > math.degrees(min(angles))
    forces = [r.summary.normal_force for r in res.results]
    assert all(f > 0.1 * load for f in forces)
    assert res.vertical_force == pytest.approx(load, rel=2e-4)
    for p, r in zip(res.patches, res.results):
        assert r.summary.approach == pytest.approx(p.normal_approach(res.approach), rel=1e-9)
    # The Hertz split on the same patches is close (both patches are near-elliptic here).
    hz = solve_wheel_rail(s1002(), uic60(), inst, load=load, e_star=e_star, method="hertz")
    assert len(hz.results) == 2 and hz.vertical_force == pytest.approx(load, rel=1e-9)
    for r_grid, r_h in zip(res.results, hz.results):
        assert r_grid.summary.normal_force == pytest.approx(r_h.summary.normal_force, rel=0.1)
    rows = res.records()
    assert [r["patch"] for r in rows] == [0, 1, "total"]
    assert rows[-1]["vertical_force_N"] == pytest.approx(load, rel=2e-4)
    assert all("contact_angle_deg" in r for r in rows[:-1])


def test_close_points_merge_into_one_patch(e_star):
    search = contact_search(s1002(), uic60(), Installation(shift=0.0))
    assert len(search.points) == 2
    merged = wheel_rail_patches(search, 1e5, e_star)
    assert len(merged) == 1 and len(merged[0].points) == 2
    light = wheel_rail_patches(search, 1e3, e_star)  # tiny load: the second point is not reached
    assert len(light) == 1 and len(light[0].points) == 1


def test_bad_input(e_star):
    with pytest.raises(NoContactError, match="no contact within the profiles"):
        solve_wheel_rail(s1002(), uic60(), Installation(shift=-90 * MM), load=1e5, e_star=e_star)
    narrow = circle_profile(0.3, "rail", 0.004)
    with pytest.raises(InvalidInputError, match="end of the wheel or rail profile"):
        wheel_rail_problems(_flat_wheel(), narrow, AXIS, 1e6, e_star)[0][1].gap.window(1e6, e_star)
    with pytest.raises(InvalidInputError, match="end of the wheel or rail profile"):
        solve_wheel_rail(_flat_wheel(), narrow, AXIS, load=1e6, e_star=e_star, method="hertz")
    search = contact_search(s1002(), uic60(), Installation(shift=3 * MM))
    sunk = Installation(shift=3 * MM, wheel_height=search.wheel.z_offset + 0.02 * MM)
    with pytest.raises(InvalidInputError, match="interpenetrate by 0.02 mm at zero load"):
        solve_wheel_rail(s1002(), uic60(), sunk, load=1e5, e_star=e_star)
    with pytest.raises(InvalidInputError, match="load component"):
        solve_wheel_rail(s1002(), uic60(), Installation(), load=1e5, e_star=e_star, load_component="axial")
    with pytest.raises(InvalidInputError, match="wheel load"):
        solve_wheel_rail(s1002(), uic60(), Installation(), load=-1.0, e_star=e_star)


def test_lifted_wheel_keeps_its_clearance(e_star):
    search = contact_search(s1002(), uic60(), Installation(shift=3 * MM))
    lifted = Installation(shift=3 * MM, wheel_height=search.wheel.z_offset - 0.01 * MM)
    res = solve_wheel_rail(s1002(), uic60(), lifted, load=1e5, e_star=e_star, method="hertz")
    ref = solve_wheel_rail(s1002(), uic60(), Installation(shift=3 * MM), load=1e5, e_star=e_star, method="hertz")
    assert res.results[0].summary.p_max == pytest.approx(ref.results[0].summary.p_max, rel=1e-9)
    assert res.approach == pytest.approx(ref.approach + 0.01 * MM, rel=1e-6)
