"""Measured-style profiles end to end: a synthetic worn pair with noise, file formats, shipped points.

The worn shapes are made here (tests/worn_profiles.py): S1002 with a 0.8 mm hollow tread
and 0.6 mm flange wear, 60E1 with 0.5 mm gauge-corner wear, sampled every 0.1 mm.
"""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from worn_profiles import worn_points, write_csv, write_miniprof, write_simpack

from tcontact.geometry.gap import solve_wheel_rail
from tcontact.geometry.installation import Installation
from tcontact.geometry.options import ProfileOptions
from tcontact.geometry.profiles import PointProfile, s1002, uic60
from tcontact.geometry.trust import UntrustedCurvatureWarning
from tcontact.materials import STEEL, combined_modulus

MM = 1e-3
DATA = Path(__file__).parent / "data"
E_STAR = combined_modulus(STEEL, STEEL)
LOAD = 80e3


def _solve(wheel, rail, shift_mm, method):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = solve_wheel_rail(wheel, rail, Installation(shift=shift_mm * MM), load=LOAD, e_star=E_STAR,
                               method=method)
    flagged = [w for w in caught if issubclass(w.category, UntrustedCurvatureWarning)]
    return res, flagged


@pytest.fixture(scope="module")
def worn_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("worn")
    noisy = {"wheel": worn_points("wheel", 3e-6, seed=1), "rail": worn_points("rail", 3e-6, seed=2)}
    write_miniprof(d / "worn.whl", *noisy["wheel"])
    write_csv(d / "worn_rail.csv", *noisy["rail"])
    return d


def test_noisy_worn_pair_with_default_options(worn_files):
    opts = ProfileOptions()  # the CLI defaults
    wheel = opts.load(str(worn_files / "worn.whl"), "wheel")
    rail = opts.load(str(worn_files / "worn_rail.csv"), "rail")
    assert wheel.noise == pytest.approx(3e-6, rel=0.2) and wheel.smoothing == 1 * MM
    clean_w = PointProfile(*worn_points("wheel"), name="worn wheel", body="wheel", warn=False)
    clean_r = PointProfile(*worn_points("rail"), name="worn rail", body="rail", warn=False)
    # The rail's field-side R300/R80 joint, next to the contacts of −4 … 0 mm, is kept out
    # of the smoothing. (Its gauge-side twin at −10.5 mm, far from every contact here and
    # 7.5 mm from the wear hollow's edge, is not told apart from the edge; docs/geometry.md.)
    assert min(abs(np.array(rail.joints) / MM - 10.5)) < 0.7
    # The adaptive smoothing length: short at the wear hollow's edges, long on the arcs.
    assert 0.5 * MM <= rail.smoothing_lengths.min() < 0.9 * MM < 1.3 * MM < rail.smoothing_lengths.max()
    for shift in range(-4, 5):
        ref, _ = _solve(clean_w, clean_r, shift, "grid")
        got, _ = _solve(wheel, rail, shift, "grid")
        assert len(got.patches) == len(ref.patches)  # no spurious contact points from the noise
        a, b = ref.results[0].summary, got.results[0].summary
        # Issue 12 asks 3 % in both; this seed: p_max −1.2 … +0.1 %, area −1.5 … +0.2 %.
        # Over 24 noise seeds × these 9 shifts (benchmarks/worn_smoothing.py, the adaptive
        # default; docs/geometry.md) p_max came within −2.54 … +3.52 % and the area within
        # −3.28 … +2.01 %, 23 of 24 seeds within 3 % in each.
        assert b.area == pytest.approx(a.area, rel=0.03)
        assert b.p_max == pytest.approx(a.p_max, rel=0.03)
        # Hertz on the noisy pair: flagged where its curvature is not trusted, and never far off.
        hz, flagged = _solve(wheel, rail, shift, "hertz")
        trusted = hz.patches[0].point.curvature_trusted
        assert bool(flagged) == (not all(p.point.curvature_trusted for p in hz.patches))
        assert trusted or flagged
        assert hz.results[0].summary.p_max == pytest.approx(a.p_max, rel=0.15 if trusted else 0.35)


def test_smoothing_keeps_an_arc_joint_sharp():
    # Noise-free worn points smoothed over 1 mm: with the detected joint kept the grid p_max
    # at −4 … −2 mm (contact 0.4–1.3 mm from the 60E1's R300/R80 joint at 10.5 mm) stays
    # within 0.5 % of the unsmoothed points (measured +0.26 … +0.36 %); plain smoothing
    # smears the jump (measured −1.0 … −3.8 %).
    wheel = PointProfile(*worn_points("wheel"), name="worn wheel", body="wheel", warn=False)
    exact = PointProfile(*worn_points("rail"), name="worn rail", body="rail", warn=False)
    kept = PointProfile(*worn_points("rail"), body="rail", smoothing=1 * MM, warn=False)
    plain = PointProfile(*worn_points("rail"), body="rail", smoothing=1 * MM, warn=False, keep_joints=False)
    assert min(abs(np.array(kept.joints) / MM - 10.5)) < 0.05 and plain.joints == ()
    errors = {}
    for shift in (-4, -3, -2):
        ref = _solve(wheel, exact, shift, "grid")[0].results[0].summary.p_max
        for name, rail in (("kept", kept), ("plain", plain)):
            errors.setdefault(name, []).append(_solve(wheel, rail, shift, "grid")[0].results[0].summary.p_max / ref - 1)
    assert max(abs(e) for e in errors["kept"]) < 0.005
    assert min(errors["plain"]) < -0.02


def test_formats_give_identical_results(tmp_path):
    y_w, z_w = worn_points("wheel")
    y_r, z_r = worn_points("rail")
    write_csv(tmp_path / "w.csv", y_w, z_w)
    write_miniprof(tmp_path / "w.whl", y_w, z_w)
    write_simpack(tmp_path / "w.prw", y_w, z_w, "wheel")
    write_csv(tmp_path / "r.csv", y_r, z_r)
    write_miniprof(tmp_path / "r.ban", y_r, z_r)
    write_simpack(tmp_path / "r.prr", y_r, z_r, "rail")
    opts = ProfileOptions()
    pairs = [(opts.load(str(tmp_path / f"w{a}"), "wheel"), opts.load(str(tmp_path / f"r{b}"), "rail"))
             for a, b in ((".csv", ".csv"), (".whl", ".ban"), (".prw", ".prr"))]
    # Noise-free points (1 nm digits): the automatic smoothing leaves them unsmoothed.
    assert all(w.smoothing == 0 and r.smoothing == 0 for w, r in pairs)
    y = np.linspace(-60, 55, 500) * MM
    for w, r in pairs[1:]:
        # Identical up to the last bit of the unit conversion (×1e-3 vs ÷1000).
        np.testing.assert_allclose(w.y_points, pairs[0][0].y_points, rtol=1e-14, atol=1e-17)
        np.testing.assert_allclose(w.z(y), pairs[0][0].z(y), rtol=1e-12, atol=1e-15)
        yr = y[np.abs(y) < 36 * MM]
        np.testing.assert_allclose(r.curvature(yr), pairs[0][1].curvature(yr), rtol=1e-9, atol=1e-9)
    # To 1e-6: the contact point is located to 1e-11 m (bounded minimisation), the grid
    # iterates to 1e-8 on the pressure change.
    for method, rel in (("hertz", 1e-6), ("grid", 1e-6)):
        results = [_solve(w, r, -2, method)[0].results[0].summary for w, r in pairs]
        for other in results[1:]:
            assert other.p_max == pytest.approx(results[0].p_max, rel=rel)
            assert other.area == pytest.approx(results[0].area, rel=rel)


def _joint_distance(profile, y):
    return np.min(np.abs(y[:, None] / MM - profile.breakpoints_mm[None, :]), axis=1)


def test_shipped_point_profiles_reproduce_the_analytic_radii_and_hertz():
    opts = ProfileOptions()
    wheel = opts.load(str(DATA / "s1002.csv"), "wheel")
    rail = opts.load(str(DATA / "uic60.csv"), "rail")
    # Curvature against the analytic sections, > 1 mm from a section joint, where |R| < 5 m:
    # the wheel's tread section B (−26 … 32 mm, where the contacts of −10 … +6 mm lie) and the
    # whole rail head. (S1002's section C, −35 … −26 mm, a degree-7 polynomial whose curvature
    # changes by half over 5 mm, reaches 1.1 % there with the 2 mm fit.)
    for points, exact, span in ((wheel, s1002(), (-26, 32)), (rail, uic60(), (-35, 35))):
        y = np.linspace(*span, 2001) * MM
        far = _joint_distance(exact, y) > 1.0
        k_exact = exact.curvature(y)
        sel = far & (np.abs(k_exact) > 0.2)
        rel = np.abs(points.curvature(y[sel]) / k_exact[sel] - 1)
        assert rel.max() < 0.01
    # Hertz p_max and area at −10 … +6 mm within 1 % of the built-ins (no joint at these points).
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the built-ins give no warning
        for shift in range(-10, 7, 2):
            ref = _solve(s1002(), uic60(), shift, "hertz")[0]
            assert not _solve(s1002(), uic60(), shift, "hertz")[1]
            got = _solve(wheel, rail, shift, "hertz")[0]
            a, b = ref.results[0].summary, got.results[0].summary
            assert b.p_max == pytest.approx(a.p_max, rel=0.01)
            assert b.area == pytest.approx(a.area, rel=0.01)
            assert got.patches[0].point.curvature_trusted


def test_harmonic_conicity_closed_forms():
    from tcontact.geometry.pair import harmonic_conicity

    # Δr = 2 λ y gives λ; Δr = 2 λ y + c y³ gives λ + (3/8) c ŷ² (sin³ = (3 sin φ − sin 3φ)/4).
    assert harmonic_conicity(lambda y: 2 * 0.15 * y, 3 * MM) == pytest.approx(0.15, rel=1e-12)
    c = 2e4  # 1/m²
    got = harmonic_conicity(lambda y: 2 * 0.15 * y + c * y**3, 3 * MM)
    assert got == pytest.approx(0.15 + 3 / 8 * c * (3 * MM) ** 2, rel=1e-12)
    assert math.isfinite(got)
