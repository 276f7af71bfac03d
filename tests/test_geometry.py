"""Installation and contact search: S1002 on UIC60 1:40 against the paper's Tab. 2
(Lack & Gerlici) and the independent 60E1 point table tests/data/uic60.csv."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from tcontact.errors import InvalidInputError, NoContactError
from tcontact.geometry.installation import Installation, gauge_point, installed_rail, taping_line_position
from tcontact.geometry.profiles import circle_profile, s1002, uic60
from tcontact.geometry.search import contact_search

MM = 1e-3

# Lack & Gerlici, Tab. 2: shift [mm] -> (wheel radius, rail radius) [mm] (magnitudes).
TAB2 = {
    -10: (820.44, 299.99), -9: (1084.3, 300.01), -8: (1640.84, 300.04), -7: (3402.45, 300.06),
    -6: (30184.75, 300.06), -5: (2652.18, 300.05), -4: (1384.58, 300.02), -3: (899.57, 300.0),
    -2: (659.38, 299.96), -1: (508.64, 299.97), 0: (392.26, 300.0), 1: (199.82, 93.87),
    2: (181.21, 81.68), 3: (161.68, 80.14), 4: (139.91, 80.0), 5: (113.78, 79.99), 6: (21.01, 13.72),
}


@pytest.fixture(scope="module")
def searches():
    w, r = s1002(), uic60()
    return {s: contact_search(w, r, Installation(shift=s * MM)) for s in range(-10, 11)}


def test_standard_installation_geometry():
    inst = Installation()
    rail = installed_rail(uic60(), inst)
    y_gp = gauge_point(rail, inst)
    z_top = rail.surface(np.linspace(-30, 30, 6001) * MM)[0].min()
    assert rail.surface(y_gp)[0] == pytest.approx(z_top + 14 * MM, abs=1e-9)
    y_tl = taping_line_position(uic60(), inst)
    assert (y_tl - y_gp) / MM == pytest.approx(32.5)
    # Gauge 1435 mm (14 mm below the top of rail) and flange-back spacing 1360 mm put the taping
    # line 1360/2 + 70 = 750 mm from the track centre, 32.5 mm field-side of the gauge point
    # (asserted above); on the 1:40 inclined 60E1 that is 3.04 mm gauge-side of the rail axis
    # and 10.54 mm gauge-side of the inclined rail's top point (the project's reference
    # calculation of the standard installation, independent of this code).
    assert y_tl / MM == pytest.approx(-3.04, abs=0.02)
    y = np.linspace(-10, 20, 30001) * MM
    y_top = y[np.argmin(rail.surface(y)[0])]
    assert (y_top - y_tl) / MM == pytest.approx(10.54, abs=0.02)
    assert taping_line_position(uic60(), inst.shifted(2 * MM)) == pytest.approx(y_tl + 2 * MM)


def _csv_radius(y_mm: float) -> tuple[float, float]:
    """Signed rail radius [mm] at y [mm] from tests/data/uic60.csv (an independent point table
    of the 60E1 definition) and the distance [mm] from y to the nearest joint of its arcs."""
    rows = [ln.split(",") for ln in (Path(__file__).parent / "data" / "uic60.csv").read_text().splitlines()
            if ln and not ln.startswith("#") and not ln.startswith("y_mm")]
    y = np.array([float(r[0]) for r in rows])
    radius = np.array([float(r[2]) for r in rows])
    joints = 0.5 * (y[1:] + y[:-1])[radius[1:] != radius[:-1]]
    return float(radius[np.argmin(np.abs(y - y_mm))]), float(np.abs(joints - y_mm).min())


#: Shifts next to the S1002 tread inflection (|R| = ∞ at y_wheel = +14.08 mm): the wheel radius
#: is huge and changes sign there, so it is compared as a curvature.
NEAR_INFLECTION = (-7, -6, -5, -4)


@pytest.mark.parametrize("shift", sorted(TAB2))
def test_tab2_wheel_radius(searches, shift):
    """Wheel radius within 2.5 % of the paper's Tab. 2 (measured worst 2.2 % at −8 mm); next to
    the tread inflection the wheel curvature within 3.5e-5 1/mm of the paper's (measured worst
    3.3e-5 at −4 mm; 1 % of the rail's 1/300 mm, so B = ½(1/R_w + 1/R_r) agrees within 1 %).

    At −6 mm the radius has the opposite sign: ours is concave (−18.6 m), while the paper's
    30 185 mm continues its convex run from −10 mm (the paper prints magnitudes; its inflection
    lies between −6 and −5 mm, ours between −7 and −6 mm).
    """
    p = searches[shift].contact
    assert p.clearance == 0.0
    wheel_paper = TAB2[shift][0]
    rw = abs(p.wheel_radius) / MM
    if shift in NEAR_INFLECTION:
        assert abs(1 / rw - 1 / wheel_paper) < 3.5e-5
    else:
        assert rw == pytest.approx(wheel_paper, rel=0.025)


@pytest.mark.parametrize("shift", sorted(TAB2))
def test_tab2_rail_radius_is_the_arc_under_the_contact_point(searches, shift):
    """The rail radius is that of the 60E1 arc (R300, R80, R13) the contact point lies on, read
    from the independent point table tests/data/uic60.csv; the paper's Tab. 2 agrees within
    0.2 % (worst 0.17 %, 80.14 mm at +3 mm) on the R300 and R80 arcs away from the joints.

    The paper's 93.87 mm at +1 mm and 81.68 mm at +2 mm are no radius of the head: the contact
    point lies on the R80 arc 0.87 mm and 1.6 mm past the R300/R80 joint (y = −10.49 mm); its
    13.72 mm at +6 mm is 5 % off the R13 arc. Those three are not reproduced.
    """
    p = searches[shift].contact
    rr = abs(p.rail_radius) / MM
    r_csv, to_joint = _csv_radius(p.y_rail / MM)
    if to_joint > 0.1:  # the table's 0.1 mm spacing cannot place a point closer to a joint
        assert rr == pytest.approx(abs(r_csv), rel=1e-9)
    if shift in (1, 2):
        assert rr == pytest.approx(80.0, rel=1e-9)
        assert -12.5 * MM < p.y_rail < -10.49 * MM  # on R80, past the R300/R80 joint
    elif shift != 6:
        assert rr == pytest.approx(TAB2[shift][1], rel=2e-3)


def test_contact_moves_and_flange_jump(searches):
    tread = [searches[s].contact for s in range(-10, 7)]
    # Towards the field side the wheel point moves to the flange (decreasing y_wheel) and the
    # contact angle grows.
    assert all(a.y_wheel > b.y_wheel for a, b in zip(tread[10:], tread[11:]))
    assert all(a.contact_angle < b.contact_angle for a, b in zip(tread[10:], tread[11:]))
    assert searches[6].contact.contact_angle < math.radians(25)
    for s in (7, 8, 9, 10):
        p = searches[s].contact
        assert math.radians(60) < p.contact_angle < math.radians(71)
        assert p.y_wheel < -38 * MM  # on the flange face
    # Second points: shift 0 has a tread point ~0.008 mm from touching (the same reference
    # calculation: a minimum-vertical-gap search of the standard installation).
    second = [p for p in searches[0].points if p.index == 1][0]
    assert second.clearance / MM == pytest.approx(0.008, abs=0.002)
    assert searches[0].gap_at(second.y_track) == pytest.approx(second.clearance, abs=1e-9)


def test_rolling_radius_and_gap_minimum(searches):
    s = searches[3]
    p = s.contact
    assert p.rolling_radius == pytest.approx(0.46 + s1002().z(p.y_wheel))
    assert s.gap.min() >= -1e-12
    assert s.gap_at(p.y_track) == pytest.approx(0.0, abs=1e-12)
    # Surfaces are parallel at a local minimum: equal slopes of wheel and rail.
    zr, sr, _ = s.rail.surface(p.y_track)
    zw, sw, _ = s.wheel.surface(p.y_track)
    assert float(sr) == pytest.approx(float(sw), abs=1e-6)


def test_circles_touch_at_the_crown():
    w = circle_profile(0.3, "wheel", 0.06)
    r = circle_profile(0.3, "rail", 0.035)
    res = contact_search(w, r, Installation(inclination=0.0, datum="axis"))
    assert len(res.points) == 1
    p = res.points[0]
    assert p.y_track == pytest.approx(0.0, abs=1e-7) and p.y_wheel == pytest.approx(0.0, abs=1e-7)
    assert p.contact_angle == pytest.approx(0.0, abs=1e-6)
    assert p.wheel_radius == pytest.approx(0.3) and p.rail_radius == pytest.approx(0.3)
    a, b = p.curvatures
    assert a == pytest.approx(0.5 / 0.46, rel=1e-6) and b == pytest.approx(1 / 0.3, rel=1e-6)


def test_no_contact_and_bad_input():
    with pytest.raises(NoContactError, match="no contact within the profiles"):
        contact_search(s1002(), uic60(), Installation(shift=-90 * MM))
    with pytest.raises(InvalidInputError, match="wheel radius"):
        Installation(wheel_radius=46.0)
    with pytest.raises(InvalidInputError, match="not a rail"):
        contact_search(s1002(), s1002())


def test_cli_geometry_json(capsys):
    from tcontact.cli import main

    code = main(["geometry", "--wheel", "s1002", "--rail", "uic60", "--shift", "-2:8:5", "--json"])
    assert code == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    keys = {"shift_mm", "point", "y_wheel_mm", "y_rail_mm", "contact_angle_deg", "rolling_radius_mm",
            "wheel_radius_mm", "rail_radius_mm", "clearance_mm"}
    assert all(keys <= set(r) for r in rows)
    assert sorted({r["shift_mm"] for r in rows}) == pytest.approx([-2.0, 3.0, 8.0])
    flange = [r for r in rows if r["shift_mm"] == 8.0 and r["point"] == 0][0]
    assert flange["contact_angle_deg"] > 60
    assert main(["geometry", "--wheel", "s1002", "--rail", "uic60", "--shift", "-90"]) == 3
    assert "no contact" in capsys.readouterr().err
    assert main(["geometry", "--wheel", "s1002", "--rail", "uic60", "--shift", "-1:1:1"]) == 0
    table = capsys.readouterr().out
    assert "clearance [mm]" in table and table.count("\n") == 6  # shift 0 has a second point


def test_wheel_roll_moves_the_contact_on_circles():
    # Two R300 circles: rolling the wheel by θ about its taping point moves its centre by
    # −R sin θ laterally; the contact lies on the line of centres, at γ ≈ θ/2, y ≈ −(R/2) sin θ.
    w = circle_profile(0.3, "wheel", 0.06)
    r = circle_profile(0.3, "rail", 0.035)
    theta = 0.01
    p = contact_search(w, r, Installation(inclination=0.0, datum="axis", roll=theta)).contact
    assert p.contact_angle == pytest.approx(theta / 2, rel=1e-3)
    assert p.y_track == pytest.approx(-0.15 * math.sin(theta), rel=1e-3)
    assert p.wheel_radius == pytest.approx(0.3) and p.rail_radius == pytest.approx(0.3)


def test_gaps_provide_the_gap_protocols():
    """Solvers are typed against tcontact.gaps.Gap; the gaps geometry builds provide all three
    protocols, and the curvatures they state are those of the contact point."""
    from tcontact.gaps import ApproachGap, CurvedGap, Gap, QuadraticGap, gap_curvatures
    from tcontact.geometry.gap import build_gap

    search = contact_search(s1002(), uic60(), Installation(shift=3 * MM))
    wheel_rail = build_gap(search, search.contact)
    for gap in (wheel_rail, QuadraticGap(0.46, 0.3)):
        assert isinstance(gap, Gap) and isinstance(gap, ApproachGap) and isinstance(gap, CurvedGap)
    assert gap_curvatures(wheel_rail) == search.contact.curvatures
    assert gap_curvatures(QuadraticGap(0.46, 0.3)) == pytest.approx((0.5 / 0.46, 0.5 / 0.3))

    def bare(x, y):
        return x * x + y * y

    assert not isinstance(bare, Gap) and gap_curvatures(bare) is None
