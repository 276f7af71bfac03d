"""Built-in profiles: S1002 and 60E1/60E2 against their published dimensions and point tables."""

import math
from pathlib import Path

import numpy as np
import pytest

from tcontact.errors import InvalidInputError
from tcontact.geometry.profiles import (
    RAIL_DEFINITIONS,
    PointProfile,
    ProfileCurvatureWarning,
    builtin,
    circle_profile,
    rail_60e2,
    s1002,
    uic60,
)

DATA = Path(__file__).parent / "data"

MM = 1e-3


def _table(name):
    lines = [ln for ln in (DATA / name).read_text().splitlines() if ln and not ln.startswith("#")]
    header = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:]]
    cols = {h: [r[i] for r in rows] for i, h in enumerate(header)}
    return {h: np.array(v, dtype=float) if h != "section" else np.array(v) for h, v in cols.items()}


def test_s1002_flange_height_thickness_and_joints():
    w = s1002()
    y = np.linspace(-69.99, 60.0, 200001) * MM
    z = w.z(y)
    # Flange height: tip over the taping line.
    assert (z.max() - w.z(0.0)) / MM == pytest.approx(28.0, abs=1e-3)
    assert y[np.argmax(z)] / MM == pytest.approx(-55.0, abs=0.01)
    # Flange thickness: flange back (y = -70) to the flange face at z = 10 mm.
    face = (y > -50 * MM) & (y < -30 * MM)
    y_face = np.interp(10.0 * MM, z[face][::-1], y[face][::-1])
    assert (y_face / MM + 70.0) == pytest.approx(32.5, abs=2e-3)
    # Sections join continuously in z (1.2e-4 mm is the published coefficient rounding) and slope.
    for b in w.breakpoints_mm:
        zl, dl, _ = w.derivatives(np.array([b - 1e-9]) * MM)
        zr, dr, _ = w.derivatives(np.array([b + 1e-9]) * MM)
        assert abs(zl - zr)[0] / MM < 2e-4
        assert abs(dl - dr)[0] < 1e-5


def test_s1002_curvature_signs_and_inflection():
    w = s1002()
    # Concave from the flange root to the inflection at y = +14.08 mm, convex beyond.
    assert w.radius(5 * MM) < 0 and w.radius(20 * MM) > 0
    y = np.linspace(10, 18, 8001) * MM
    k = w.curvature(y)
    y0 = y[np.flatnonzero(np.diff(np.sign(k)))[0]]
    assert y0 / MM == pytest.approx(14.08, abs=0.01)
    # Flange tip convex (circle G, R12), flange root concave (circle D, R13).
    assert w.radius(-55 * MM) / MM == pytest.approx(12.0, rel=1e-9)
    assert w.radius(-37 * MM) / MM == pytest.approx(-13.0, rel=1e-9)


def test_s1002_agrees_with_point_table():
    t = _table("s1002.csv")
    w = s1002()
    keep = t["y_mm"] > -69.99  # the flange back is vertical at -70
    y = t["y_mm"][keep] * MM
    assert np.max(np.abs(w.z(y) / MM - t["z_mm"][keep])) < 1e-4
    r_tab = t["R_mm"][keep]
    finite = np.isfinite(r_tab) & (np.abs(r_tab) < 1e4)
    rel = np.abs(w.radius(y)[finite] / MM - r_tab[finite]) / np.abs(r_tab[finite])
    assert rel.max() < 1e-3


@pytest.mark.parametrize("dimension_set", ["uic519", "en13674"])
def test_uic60_radii_head_width_and_joints(dimension_set):
    r = uic60(dimension_set)
    assert r.radius(0.0) / MM == pytest.approx(300.0, rel=1e-12)
    assert r.radius(18 * MM) / MM == pytest.approx(80.0, rel=1e-12)
    assert r.radius(-30 * MM) / MM == pytest.approx(13.0, rel=1e-12)
    assert math.isinf(r.radius(36.5 * MM))
    # Head width 72 at the R13/flank joints.
    flank = [s for s in r.sections if s.label == "flank"]
    assert (flank[1].y_lo - flank[0].y_hi) == pytest.approx(72.0, abs=1e-3)
    key = "60E1" if dimension_set == "uic519" else "60E1-EN13674"
    y_j, z_j = RAIL_DEFINITIONS[key].flank_joint
    assert r.z(y_j * MM) / MM == pytest.approx(z_j, abs=5e-3)
    for b in r.breakpoints_mm:
        zl, dl, _ = r.derivatives(np.array([b - 1e-9]) * MM)
        zr, dr, _ = r.derivatives(np.array([b + 1e-9]) * MM)
        assert abs(zl - zr)[0] / MM < 1e-4 and abs(dl - dr)[0] < 1e-5
    # Symmetric and convex everywhere on the head.
    y = np.linspace(-35.9, 35.9, 719) * MM
    np.testing.assert_allclose(r.z(y), r.z(-y), atol=1e-12)
    assert np.all(r.curvature(y) > 0)


def test_uic60_agrees_with_point_table_and_sets_differ_slightly():
    t = _table("uic60.csv")
    a, b = uic60(), uic60("en13674")
    keep = np.abs(t["y_mm"]) < 37.0
    y = t["y_mm"][keep] * MM
    assert np.max(np.abs(a.z(y) / MM - t["z_mm"][keep])) < 1e-3
    inner = np.abs(y) < 35.9 * MM
    diff = np.max(np.abs(a.z(y[inner]) - b.z(y[inner]))) / MM
    assert 0.005 < diff < 0.05  # the two published sets differ by <= 0.044 mm


def test_60e2_definition():
    r = rail_60e2()
    assert r.radius(0.0) / MM == pytest.approx(200.0)
    assert r.radius(-30 * MM) / MM == pytest.approx(16.0)
    assert r.radius(35.7 * MM) / MM == pytest.approx(8.0)
    assert r.z(36.0 * MM) / MM == pytest.approx(14.300, abs=2e-3)


def test_builtin_names_and_circle():
    assert builtin("S1002").body == "wheel"
    assert builtin("60e1").name == uic60().name
    with pytest.raises(InvalidInputError, match="unknown built-in"):
        builtin("s1003")
    c = circle_profile(0.3, "wheel", 0.05)
    assert c.radius(0.01) == pytest.approx(0.3) and c.z(0.0) == 0.0 and c.z(0.02) < 0
    c = circle_profile(0.3, "rail", 0.05)
    assert c.radius(-0.01) == pytest.approx(0.3) and c.z(0.02) > 0
    with pytest.raises(InvalidInputError, match="defined for y"):
        c.z(0.06)


def test_point_profile_reproduces_analytic_curvature():
    w = s1002()
    y = np.linspace(-25, 30, 551) * MM  # 0.1 mm points of section B
    p = PointProfile(y, w.z(y), name="B", body="wheel")
    yy = np.linspace(-20, 25, 301) * MM
    np.testing.assert_allclose(p.z(yy), w.z(yy), atol=1e-12)
    # The local fit over 2 mm reproduces the analytic curvature to 0.1 % (vs 1/0.3 m).
    np.testing.assert_allclose(p.curvature(yy), w.curvature(yy), rtol=1e-3, atol=2e-3)
    assert p.untrusted == ()


@pytest.mark.parametrize("sigma", [2e-6, 3e-6])
def test_noisy_points_get_a_longer_fit_and_an_honest_error(sigma):
    rng = np.random.default_rng(1)
    y = np.linspace(-30, 30, 601) * MM
    rail = uic60()
    z = rail.z(y) + rng.normal(0.0, sigma, y.size)  # µm measurement noise
    p = PointProfile(y, z, name="noisy", body="rail", warn=False)
    assert p.noise == pytest.approx(sigma, rel=0.25)  # the fourth-difference estimate
    # The automatic fit length grows with the noise (about 12..16 mm here, at most 20 mm).
    assert 10 * MM < np.median(p.windows) <= 20 * MM
    exact = rail.curvature(y)
    err = np.abs(p.curvature(y) - exact)
    ok = p.curvature_trusted(y)
    # The crown (R300, |y| < 10.2 mm) is trusted at |y| <= 4 mm and right there to 2 %.
    centre = np.abs(y) <= 4 * MM
    assert ok[centre].all() and np.all(err[centre] < 0.02 * np.abs(exact[centre]))
    # Wherever trusted, the value is within the trust tolerance 5 % |κ| + 0.1 /m.
    assert np.all(err[ok] <= 0.05 * np.abs(exact[ok]) + 0.1)
    # The R300/R80 joint at ±10.2 mm, blended over the window, is not trusted.
    assert not p.curvature_trusted(np.array([-10.2, -8.0, 8.0, 10.2]) * MM).any()
    # A short fit on the same noisy points: the error estimate says so.
    short = PointProfile(y, z, name="noisy", body="rail", curvature_length=1 * MM, warn=False)
    assert not short.curvature_trusted(np.array([0.0]))[0]
    assert short.curvature_error(0.0) > 0.5 * rail.curvature(0.0)


def test_mostly_untrusted_profile_warns_with_cli_spelling():
    rng = np.random.default_rng(2)
    y = np.linspace(-30, 30, 601) * MM
    z = uic60().z(y) + rng.normal(0.0, 3e-6, y.size)
    with pytest.warns(ProfileCurvatureWarning, match="--rail-curvature-length"):
        PointProfile(y, z, name="noisy", body="rail", curvature_length=1 * MM)


def test_kink_is_flagged():
    y = np.linspace(-20, 20, 401) * MM
    z = 0.05 * np.abs(y)  # a V: kink at 0
    p = PointProfile(y, z + y**2, name="kink", body="rail")
    assert not p.curvature_trusted(np.array([0.0]))[0]
    assert p.curvature_trusted(np.array([10 * MM]))[0]
    assert p.curvature(10 * MM) == pytest.approx(2.0 / (1 + (0.05 + 0.02) ** 2) ** 1.5, rel=1e-3)


@pytest.mark.parametrize(
    "y, z, match",
    [
        ([0, 1, 2, 3, 4, 5], [0, 1, 2, np.nan, 4, 5], "not finite"),
        ([0, 1, 2], [0, 1, 2], "too few"),
        ([0, 1, 1, 2, 3, 4], [0, 1, 1, 2, 3, 4], "duplicated"),
        ([0, 2, 1, 3, 4, 5], [0, 1, 2, 3, 4, 5], "not sorted"),
    ],
)
def test_bad_points(y, z, match):
    with pytest.raises(InvalidInputError, match=match):
        PointProfile(np.array(y, float) * MM, np.array(z, float) * MM)


def test_descending_points_are_reversed():
    y = np.linspace(30, -30, 61) * MM
    p = PointProfile(y, uic60().z(y), body="rail", warn=False)
    assert p.y_min < p.y_max and p.z(0.0) == pytest.approx(0.0, abs=1e-9)
