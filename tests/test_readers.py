"""Profile readers: CSV, SIMPACK .prw/.prr, MiniProf .ban against the built-in profiles."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from tcontact.errors import InvalidInputError
from tcontact.geometry.profiles import ProfileCurvatureWarning, s1002, uic60
from tcontact.geometry.readers import (
    ProfileConventionWarning,
    load_profile,
    read_csv,
    read_miniprof,
    read_simpack,
)

DATA = Path(__file__).parent / "data"
MM = 1e-3
# Point profiles of S1002/60E1 flag the curvature jumps at their section joints; expected here.
pytestmark = pytest.mark.filterwarnings("ignore::tcontact.geometry.profiles.ProfileCurvatureWarning")


def _max_dev(profile, reference, limit):
    y = profile.y_points
    keep = (y > reference.y_min + 0.2 * MM) & (y < reference.y_max - 0.2 * MM) & (np.abs(y) < limit)
    assert keep.sum() > 100
    return np.max(np.abs(profile.z_points[keep] - reference.z(y[keep]))) / MM


def test_simpack_wheel_matches_s1002():
    w = read_simpack(DATA / "MBench_S1002_v3.prw")  # stored mirrored: mirror.y = 1 in its header
    assert w.body == "wheel" and w.y_min < -69 * MM and w.y_max == pytest.approx(60 * MM)
    assert _max_dev(w, s1002(), 1.0) < 0.01
    # Interpolated surface and curvature on the tread, away from section joints.
    y = np.linspace(-20, 25, 91) * MM
    np.testing.assert_allclose(w.z(y), s1002().z(y), atol=1e-5 * MM)
    # Curvature from the local fit on 0.35 mm points: within 1 % of the analytic S1002.
    np.testing.assert_allclose(w.curvature(y), s1002().curvature(y), rtol=0.01, atol=0.01)
    # Curvature jumps at section joints (E/F at −39.76, A/B at 32.16 mm) are flagged, the
    # smooth tread is not.
    flagged = w.curvature_trusted(np.array([-39.76, 32.16, 0.0, -20.0]) * MM)
    assert list(flagged) == [False, False, True, True]


def test_file_profiles_in_the_contact_search():
    from tcontact.geometry import Installation, contact_search

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ProfileCurvatureWarning)
        w = read_simpack(DATA / "MBench_S1002_v3.prw")
        r = read_simpack(DATA / "MBench_UIC60_v3.prr", inclination=1 / 40)
    for shift, trusted in ((-2, True), (3, True), (8, False)):
        p = contact_search(w, r, Installation(shift=shift * MM)).contact
        ref = contact_search(s1002(), uic60(), Installation(shift=shift * MM)).contact
        assert p.y_wheel == pytest.approx(ref.y_wheel, abs=0.01 * MM)
        assert p.curvature_trusted is trusted
        if trusted:
            assert p.wheel_radius == pytest.approx(ref.wheel_radius, rel=2e-3)
            assert p.rail_radius == pytest.approx(ref.rail_radius, rel=2e-3)


def test_smoothing_a_rail_file_with_its_vertical_side():
    # The Manchester rail file starts on the head's vertical side (points nanometres apart in
    # y); with a smoothing length given, the curvature-jump test used to fail there with a
    # singular fit. Now those windows are not tested, and the jumps found are the 60E1's
    # R300/R80 joints, at y = ±10.5 mm by its definition (tcontact.geometry.profiles.uic60).
    r = read_simpack(DATA / "MBench_UIC60_v3.prr", inclination=1 / 40, smoothing=1 * MM)
    assert np.array(r.joints) / MM == pytest.approx([-10.5, 10.5], abs=0.1)


@pytest.mark.parametrize(
    "reader", [lambda **k: read_simpack(DATA / "MBench_UIC60_v3.prr", **k),
               lambda **k: read_miniprof(DATA / "MBench_UIC60_v3.ban", "rail", **k)],
    ids=["prr", "ban"],
)
def test_inclined_rail_files_match_uic60(reader):
    with warnings.catch_warnings():
        warnings.simplefilter("error", ProfileConventionWarning)
        r = reader(inclination=1 / 40)
    assert _max_dev(r, uic60(), 36.5 * MM) < 0.01
    assert r.z(0.0) == pytest.approx(0.0, abs=1e-3 * MM)
    # Without un-inclining, the reader notices the cant and refuses, naming the CLI option;
    # declared not inclined (0), the points indeed do not match.
    with pytest.raises(InvalidInputError, match="looks inclined.*--rail-file-inclination 1/40"):
        reader()
    raw = reader(inclination=0)
    y = np.linspace(-20, 20, 41) * MM
    assert np.max(np.abs(raw.z(y) - uic60().z(y))) > 0.1 * MM


def test_csv_reader_units_and_convention(tmp_path):
    w = read_csv(DATA / "s1002.csv", "wheel", y_range=(-69.9 * MM, 60 * MM))  # header y_mm, z_mm
    assert _max_dev(w, s1002(), 1.0) < 0.01
    y, z = w.y_points, w.z_points
    # The same points in m without header, z up, y mirrored: read back with the options.
    f = tmp_path / "wheel_m.csv"
    np.savetxt(f, np.column_stack([-y, -z])[::5], delimiter=",")
    back = read_csv(f, "wheel", unit="m", z_up=True, mirror_y=True)
    assert _max_dev(back, s1002(), 1.0) < 0.01
    # Wrong unit: metres read as millimetres.
    with pytest.raises(InvalidInputError, match="spans .* mm laterally.*it fits m .*--wheel-unit"):
        read_csv(f, "wheel", z_up=True, mirror_y=True)
    # Wrong convention: flange on the +y side, or z upwards.
    with pytest.raises(InvalidInputError, match="--wheel-mirror"):
        read_csv(f, "wheel", unit="m", z_up=True)
    with pytest.raises(InvalidInputError, match="--wheel-z-up"):
        read_csv(f, "wheel", unit="m", mirror_y=True)
    r = tmp_path / "rail_up.csv"
    yr = np.linspace(-30, 30, 301)
    np.savetxt(r, np.column_stack([yr, -uic60().z(yr * MM) / MM]), delimiter=",", header="y_mm,z_mm", comments="")
    with pytest.raises(InvalidInputError, match="crown is a maximum"):
        read_csv(r, "rail")
    assert read_csv(r, "rail", z_up=True).z(0.0) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    "text, match",
    [
        ("y_mm,z_mm\n0,0\n1,1\nx,2\n", "not numeric"),
        ("0,0\n1,1\n2,nan\n3,1\n4,0\n5,1\n", "not finite"),
        ("0,0\n10,1\n20,2\n", "too few"),
        ("0,0\n30,1\n10,2\n40,3\n20,4\n50,5\n", "runs back .* --rail-crop"),
        ("", "no data"),
    ],
)
def test_bad_csv(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InvalidInputError, match=match):
        read_csv(f, "rail")


def test_load_profile_dispatch(tmp_path):
    assert load_profile("s1002", "wheel").name == "S1002"
    assert load_profile(str(DATA / "MBench_S1002_v3.prw"), "wheel").body == "wheel"
    with pytest.raises(InvalidInputError, match="is a rail"):
        load_profile("uic60", "wheel")
    with pytest.raises(InvalidInputError, match="neither a built-in"):
        load_profile(str(tmp_path / "x.xyz"), "rail")
    with pytest.raises(InvalidInputError, match="does not exist"):
        load_profile(str(tmp_path / "x.prr"), "rail")
    with pytest.raises(InvalidInputError, match="wheel profile, asked"):
        read_simpack(DATA / "MBench_S1002_v3.prw", body="rail")
