"""Clean-up of measured points, unit sanity and truncated files: each rule and its message."""

import warnings

import numpy as np
import pytest
from worn_profiles import worn_points, write_csv, write_miniprof, write_simpack

from tcontact.errors import InvalidInputError
from tcontact.geometry.readers import ProfileCleanupWarning, make_profile, read_csv, read_miniprof, read_simpack

MM = 1e-3


def _wheel():
    return worn_points("wheel", step=0.2 * MM)


def _reports(y, z, body="wheel"):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        p = make_profile(y, z, body, "test")
    return p, [str(w.message) for w in caught if issubclass(w.category, ProfileCleanupWarning)]


def test_clean_points_give_no_report():
    p, reports = _reports(*_wheel())
    assert reports == [] and p.y_points.size == _wheel()[0].size


def test_duplicates_are_dropped():
    y, z = _wheel()
    y2, z2 = np.insert(y, [100, 200], y[[100, 200]]), np.insert(z, [100, 200], z[[100, 200]])
    p, reports = _reports(y2, z2)
    assert reports == [f"test: dropped 2 duplicated point(s) (first at y = {y[100] / MM:.4g} mm)"]
    np.testing.assert_array_equal(p.y_points, y)


def test_a_few_out_of_order_points_are_sorted():
    y, z = _wheel()
    order = np.arange(y.size)
    order[[300, 301]] = order[[301, 300]]  # one swapped pair
    p, reports = _reports(y[order], z[order])
    assert len(reports) == 1 and reports[0].startswith("test: sorted 2 out-of-order point(s)")
    np.testing.assert_array_equal(p.y_points, y)


def test_flange_back_that_turns_back_is_cropped_with_a_report():
    y, z = _wheel()
    # A trace that starts 1 mm inside the flange back and runs out to it (y decreasing) first.
    back_y = y[0] + np.linspace(1.0, 0.1, 10) * MM
    back_z = z[0] - np.linspace(1.0, 0.1, 10) * MM
    p, reports = _reports(np.concatenate([back_y, y]), np.concatenate([back_z, z]))
    assert len(reports) == 1
    assert "dropped 10 point(s) before y" in reports[0] and "flange back" in reports[0]
    assert "--wheel-crop" in reports[0]
    np.testing.assert_array_equal(p.y_points, y)


def test_back_and_forth_trace_is_refused_with_what_to_do():
    y, z = _wheel()
    half = y.size // 2
    yy = np.concatenate([y[:half], y[:half][::-1] + 0.05 * MM, y[half:]])
    zz = np.concatenate([z[:half], z[:half][::-1], z[half:]])
    with pytest.raises(InvalidInputError, match="runs back .* no profile z\\(y\\).*--wheel-crop A:B"):
        make_profile(yy, zz, "wheel", "test")


def test_isolated_spike_is_put_on_the_chord():
    y, z = _wheel()
    z_spiked = z.copy()
    z_spiked[250] += 0.2 * MM  # a 200 µm dust grain
    p, reports = _reports(y, z_spiked)
    assert len(reports) == 1 and "replaced 1 isolated spike(s)" in reports[0] and "200 µm off" in reports[0]
    # Back on the chord of its neighbours: within the chord error of a smooth profile (< 1 µm).
    assert abs(p.z_points[250] - z[250]) < 1e-6


def test_many_spikes_are_refused():
    y, z = _wheel()
    z = z.copy()
    z[10:-10:40] += 0.2 * MM  # 2.5 % of the points
    with pytest.raises(InvalidInputError, match="isolated spikes .* the file looks damaged"):
        make_profile(y, z, "wheel", "test")


@pytest.mark.parametrize("unit, factor", [("cm", 10.0), ("m", 1000.0), ("inch", 25.4)])
def test_a_file_in_another_unit_is_refused_with_the_unit_named(tmp_path, unit, factor):
    y, z = _wheel()
    f = tmp_path / "wheel.csv"
    np.savetxt(f, np.column_stack([y / MM / factor, z / MM / factor]), delimiter=",")
    with pytest.raises(InvalidInputError, match=f"it fits [^:]*{unit}.*--wheel-unit"):
        read_csv(f, "wheel")
    back = read_csv(f, "wheel", unit=unit)
    np.testing.assert_allclose(back.y_points, y, atol=1e-12)


def test_unit_contradicting_the_header_is_refused(tmp_path):
    f = tmp_path / "w.csv"
    write_csv(f, *_wheel())
    with pytest.raises(InvalidInputError, match="header 'y_mm' says mm, but the unit was given as cm"):
        read_csv(f, "wheel", unit="cm")


def test_truncated_simpack_file_is_refused_with_file_and_line(tmp_path):
    f = tmp_path / "w.prw"
    write_simpack(f, *_wheel(), "wheel")
    lines = f.read_text().splitlines()
    (tmp_path / "cut.prw").write_text("\n".join(lines[:300]) + "\n")
    with pytest.raises(InvalidInputError, match="cut.prw: line 300: the file ends inside the point block opened "
                                                "at line 7 .*truncated"):
        read_simpack(tmp_path / "cut.prw")


def test_truncated_miniprof_file_is_refused_with_file_and_line(tmp_path):
    f = tmp_path / "w.whl"
    write_miniprof(f, *_wheel())
    lines = f.read_text().splitlines()
    (tmp_path / "cut.whl").write_text("\n".join(lines[:400]) + "\n")
    with pytest.raises(InvalidInputError, match="cut.whl: line 400: the header declares XYPoints=648 but the "
                                                "file has 396 data rows"):
        read_miniprof(tmp_path / "cut.whl", "wheel")
