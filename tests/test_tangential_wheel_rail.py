"""The tangential problem on wheel/rail patches, wheelsets and in studies (CLI and sweep).

Expected values: Kalker's linear theory Fx = −G a b C11 ξ, Fy = −G a b C22 η with his
Table E.3 coefficients (tcontact/tangential/data, interpolated by creepage_coefficients);
saturation |F| → μN (Coulomb); the kinematic creepages of a wheelset without yaw or lateral
velocity: ξ = 1 − r/r0 at the contact's rolling radius r, η = 0, φ = −sin γ/r0 for the
default pitch rate V/r0 (derived in tcontact/tangential/kinematics.py).
"""

import json
import math

import pyarrow.parquet as pq
import pytest

from tcontact.cli import main
from tcontact.errors import InvalidInputError
from tcontact.results import TANGENTIAL_FIELDS
from tcontact.sweep import run_study, study_from_mapping
from tcontact.tangential import creepage_coefficients

#: The CLI's default steel: E = 2.1e5 MPa, ν = 0.277, G = E/(2(1 + ν)).
NU = 0.277
G = 2.1e11 / (2.0 * (1.0 + NU))
R0_MM = 460.0
WHEEL_RAIL = ["--wheel", "s1002", "--rail", "uic60", "--shift", "0", "--load", "80kN", "--method", "hertz", "--json"]


def rows_of(capsys) -> list[dict]:
    return [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.strip()]


def patches(rows):
    return [r for r in rows if r.get("patch") != "total"]


def test_wheel_rail_solve_linear_regime_is_kalkers(capsys):
    xi, eta = 1e-6, 2e-6
    assert main(["solve", *WHEEL_RAIL, "--creepage", f"{xi},{eta}", "--friction", "0.3", "--tangential", "fastsim"]) == 0
    rows = patches(rows_of(capsys))
    assert rows
    for row in rows:
        a, b = row["semi_axis_x_mm"] * 1e-3, row["semi_axis_y_mm"] * 1e-3
        c = creepage_coefficients(a, b, NU)
        # 16 cells per semi-axis: the staircase ellipse's area is within ~2 % of the ellipse's.
        assert row["fx_N"] == pytest.approx(-G * a * b * c.c11 * xi, rel=0.03)
        assert row["fy_N"] == pytest.approx(-G * a * b * c.c22 * eta, rel=0.03)
        assert row["creepage_long"] == xi and row["tangential_method"] == "fastsim"


def test_wheel_rail_solve_saturates_at_mu_n_with_both_methods(capsys):
    assert main(["solve", *WHEEL_RAIL, "--creepage", "0.05,0.02", "--friction", "0.3", "--tangential", "both"]) == 0
    rows = patches(rows_of(capsys))
    assert {r["tangential_method"] for r in rows} == {"exact", "fastsim"}
    for row in rows:
        ratio = math.hypot(row["fx_N"], row["fy_N"]) / (0.3 * row["normal_force_N"])
        assert ratio == pytest.approx(1.0, abs=0.01)
        assert row["fx_N"] < 0 and row["fy_N"] < 0  # against the creepages (body 1 = the wheel)
        assert row["adhesion_area_mm2"] < 0.02 * row["slip_area_mm2"]
        assert row["tangential_converged"] is True


def test_wheelset_kinematic_creepages_and_override(capsys):
    base = ["wheelset", "--y", "2", "--fz", "50kN", "--method", "hertz", "--json", "--speed", "72km/h",
            "--friction", "0.3", "--tangential", "fastsim"]
    assert main(base) == 0
    rows = patches(rows_of(capsys))
    assert {r["side"] for r in rows} == {"right", "left"}
    for row in rows:
        gamma = math.radians(row["contact_angle_deg"])
        assert row["creepage_long"] == pytest.approx(1.0 - row["rolling_radius_mm"] / R0_MM, abs=1e-9)
        assert row["creepage_lat"] == pytest.approx(0.0, abs=1e-12)
        assert row["spin_per_mm"] == pytest.approx(-math.sin(gamma) / R0_MM, rel=1e-9)
        assert abs(row["fx_N"]) < 0.3 * row["normal_force_N"]
    kinematic = {(r["side"], r["patch"]): r for r in rows}
    assert main([*base, "--creepage", "0,1e-3"]) == 0
    for row in patches(rows_of(capsys)):
        assert (row["creepage_long"], row["creepage_lat"]) == (0.0, 1e-3)
        assert row["spin_per_mm"] == kinematic[(row["side"], row["patch"])]["spin_per_mm"]


@pytest.mark.parametrize("extra, status, message", [
    (["--pitch-rate", "40rad/s"], 2, "need --speed"),
    (["--friction", "0.3"], 2, "need creepages"),
    (["--speed", "-5m/s", "--friction", "0.3"], 3, "must be > 0"),
    (["--speed", "20m/s"], 3, "needs --friction"),
    (["--speed", "20furlong", "--friction", "0.3"], 3, "unknown unit"),
])
def test_wheelset_tangential_options_are_refused_with_their_names(capsys, extra, status, message):
    assert main(["wheelset", "--fz", "50kN", "--method", "hertz", *extra]) == status
    assert message in capsys.readouterr().err


def test_solve_wheel_rail_friction_alone_is_refused(capsys):
    assert main(["solve", *WHEEL_RAIL, "--friction", "0.3"]) == 3
    assert "--friction needs" in capsys.readouterr().err


def test_tangential_record_keys_are_the_one_field_list():
    # The JSON row of a solve and the study schema share TANGENTIAL_FIELDS: the record must
    # give exactly those keys, and the study columns must hold them.
    from tcontact import STEEL, combined_modulus, hertz_exact
    from tcontact.casework.columns import COLUMN_NAMES
    from tcontact.tangential import TangentialSettings, solve_tangential
    from tcontact.tangential.records import tangential_record

    normal = hertz_exact(0.5 / 0.46, 0.5 / 0.3, 1e5, combined_modulus(STEEL, STEEL)).to_result()
    result = solve_tangential(normal, (1e-3, 0, 0), 0.3, "fastsim", TangentialSettings(cells_per_semi_axis=4))
    keys = tuple(k for k, _ in TANGENTIAL_FIELDS)
    assert tuple(tangential_record(result)) == keys
    assert set(keys) <= set(COLUMN_NAMES)


def test_creep_force_study_linear_slope_and_saturation(tmp_path):
    study = study_from_mapping({
        "name": "creep", "sweep": {"rx": 460, "ry": 300, "load": "100kN", "method": "hertz"},
        "tangential": {"method": "both", "friction": 0.3, "creepage_long": "0,2e-5,0.05", "cells_per_semi_axis": 10},
    })
    assert len(study.cases()) == 6 and study.swept() == {"creepage_long": (0.0, 2e-5, 0.05),
                                                        "tangential_method": ("exact", "fastsim")}
    report = run_study(study, tmp_path / "s", executor="inline", progress=False)
    assert not report.failed_stored
    table = pq.read_table(tmp_path / "s" / "results.parquet")
    assert str(table.schema.field("fx_N").type) == "double"
    assert str(table.schema.field("tangential_converged").type) == "bool"
    rows = {(r["tangential_method"], r["creepage_long"]): r for r in table.to_pylist()}
    for method, tolerance in (("fastsim", 0.02), ("exact", 0.04)):
        zero, small, large = (rows[(method, xi)] for xi in (0.0, 2e-5, 0.05))
        a, b = small["semi_axis_x_mm"] * 1e-3, small["semi_axis_y_mm"] * 1e-3
        assert zero["fx_N"] == pytest.approx(0.0, abs=1e-6 * small["normal_force_N"])
        c11 = creepage_coefficients(a, b, NU).c11
        assert small["fx_N"] == pytest.approx(-G * a * b * c11 * 2e-5, rel=tolerance)
        assert -large["fx_N"] / (0.3 * large["normal_force_N"]) == pytest.approx(1.0, abs=0.01)
    assert (tmp_path / "s" / "plots" / "creep_force.png").stat().st_size > 10_000


def test_wheelset_study_has_kinematic_creepages_and_creep_figure(tmp_path):
    study = study_from_mapping({
        "sweep": {"y": "0,3", "load": "50kN", "method": "hertz"},
        "tangential": {"method": "fastsim", "friction": 0.3, "speed": "20m/s", "cells_per_semi_axis": 8},
    })
    report = run_study(study, tmp_path / "w", executor="inline", progress=False)
    assert not report.failed_stored
    rows = pq.read_table(tmp_path / "w" / "results.parquet").to_pylist()
    assert len(rows) >= 4
    for row in rows:
        assert row["speed_m_s"] == 20.0 and row["pitch_rate_rad_s"] == pytest.approx(20.0 / 0.46, rel=1e-12)
        assert row["creepage_long"] == pytest.approx(1.0 - row["rolling_radius_mm"] / R0_MM, abs=1e-9)
        assert row["creepage_lat"] == pytest.approx(0.0, abs=1e-12)
    assert (tmp_path / "w" / "plots" / "creep_wheelset.png").is_file()


@pytest.mark.parametrize("section, message", [
    ({"creepage_long": 1e-3}, "needs friction"),
    ({"friction": 0.3}, "needs creepages"),
    ({"friction": 0.3, "speed": "20m/s"}, "apply to wheelset studies"),
    ({"friction": 0.3, "creepage_long": 0, "method": "carter"}, "must be exact, fastsim or both"),
    ({"friction": 0.3, "creepage_long": 0, "mu": 0.3}, "unknown key"),
])
def test_tangential_section_is_checked(section, message):
    with pytest.raises(InvalidInputError, match=message):
        study_from_mapping({"sweep": {"rx": 460, "ry": 300, "load": "100kN"}, "tangential": section})


def test_cases_without_tangential_keep_their_ids():
    study = study_from_mapping({"sweep": {"rx": 460, "ry": 300, "load": "100kN", "method": "hertz"}})
    (case,) = study.cases()
    assert "tangential" not in case.inputs() and case == study.normal_cases()[0]
