"""Wheelset studies through tcontact.sweep: the study path reproduces solve_wheelset.

The expected numbers come from the wheelset solver's own entry points
(:func:`tcontact.geometry.wheelset.solve_wheelset`, :func:`rigid_roll`), called directly for
the same positions: the study engine (case expansion, workers, store, Parquet table) must not
change a single number of them. The yaw rule ψ = 2.4 mrad per mm of y is the Manchester
benchmark's case A-2.2 (Shackleton & Iwnicki, Vehicle System Dynamics 46, 2008).
"""

from __future__ import annotations

import pyarrow.parquet as pq
import pytest

from tcontact.casework.wheel_rail import profiles_of
from tcontact.errors import InvalidInputError
from tcontact.geometry.installation import Installation
from tcontact.geometry.profiles import MM
from tcontact.geometry.wheelset import WheelsetPosition, rigid_roll, solve_wheelset, wheelset_records
from tcontact.materials import STEEL, combined_modulus
from tcontact.normal.grid import GridSettings
from tcontact.sweep import StudyStore, run_case, run_study, study_from_mapping
from tcontact.sweep.plots import WHEELSET_PANELS, WHEELSET_X_LABEL, study_figures

CELL = "0.4mm"
COMPARED = ("normal_force_N", "p_max_MPa", "area_mm2", "x_contact_mm", "y_contact_mm", "z_contact_mm",
            "contact_angle_deg", "y_rail_mm", "y_wheel_mm")


def _study(**sweep):
    return study_from_mapping({"name": "ws", "sweep": {"load": "10kN", **sweep}, "grid": {"cell": CELL}})


@pytest.fixture(scope="module")
def study_run(tmp_path_factory):
    study = _study(y="0,3,6", yaw_per_y="2.4mrad/mm", method="hertz,grid")
    report = run_study(study, tmp_path_factory.mktemp("ws"), executor="inline", progress=False)
    return study, report


def test_rows_equal_solve_wheelset(study_run):
    study, report = study_run
    rows = pq.read_table(report.out_dir / "results.parquet").to_pylist()
    assert {r["status"] for r in rows} == {"ok"}
    wheel, rail = profiles_of(study.cases()[0])
    e_star = combined_modulus(STEEL, STEEL)
    for method in ("hertz", "grid"):
        for y_mm in (0.0, 3.0, 6.0):
            position = WheelsetPosition(y_mm * MM, 2.4e-3 * y_mm, 0.0)
            options = {"settings": GridSettings(cell=0.4 * MM)} if method == "grid" else {}
            direct = solve_wheelset(wheel, rail, Installation(), position, load=1e4, e_star=e_star,
                                    method=method, **options)
            expected = [r for r in wheelset_records(direct, position) if r["patch"] != "total"]
            got = [r for r in rows if r["method"] == method and r["y_mm"] == pytest.approx(y_mm)]
            assert [r["side"] for r in got] == [r["side"] for r in expected]
            for g, e in zip(got, expected):
                assert g["yaw_rad"] == pytest.approx(2.4e-3 * y_mm, rel=1e-12, abs=1e-15)
                assert g["roll_rad"] == 0.0 and g["roll_auto"] is False
                for key in COMPARED:
                    col = {"y_rail_mm": "contact_y_rail_mm", "y_wheel_mm": "contact_y_wheel_mm"}.get(key, key)
                    assert g[col] == pytest.approx(e[key], rel=1e-9, abs=1e-9), (method, y_mm, key)


def test_plots_have_the_wheelset_axes(study_run, tmp_path):
    study, report = study_run
    assert (report.out_dir / "plots" / "wheelset.png").is_file()
    figures = study_figures(pq.read_table(report.out_dir / "results.parquet"), study, StudyStore(report.out_dir))
    (fig,) = figures.values()
    axes = fig.axes
    assert [ax.get_ylabel() for ax in axes] == [label for _, label in WHEELSET_PANELS]
    assert {ax.get_xlabel() for ax in axes} == {WHEELSET_X_LABEL}
    labels = set(axes[0].get_legend_handles_labels()[1])
    assert labels == {f"{m}, {s} wheel" for m in ("hertz", "grid") for s in ("right", "left")}
    quiet = study_from_mapping({"sweep": {"load": "10kN", "y": "0", "method": "hertz"}, "output": {"plots": False}})
    out = run_study(quiet, tmp_path / "quiet", executor="inline", progress=False)
    assert out.table.num_rows == 2 and not list(out.out_dir.glob("plots/*.png"))


def test_roll_auto_is_the_rigid_wheelsets_roll():
    study = _study(y="6", yaw_per_y="2.4mrad/mm", roll="auto", method="hertz")
    (case,) = study.cases()
    assert case.wheelset == (pytest.approx(6e-3), pytest.approx(14.4e-3), None)
    rows = run_case(case).rows
    wheel, rail = profiles_of(case)
    expected = rigid_roll(wheel, rail, Installation(), 6e-3, 14.4e-3)
    assert expected < 0  # the right wheel climbs its rail: the wheelset rolls to the left
    assert {r["status"] for r in rows} == {"ok"}
    assert {r["side"] for r in rows} == {"right", "left"}
    for r in rows:
        assert r["roll_auto"] is True
        assert r["roll_rad"] == pytest.approx(expected, rel=1e-12)


def test_positions_from_csv(tmp_path):
    (tmp_path / "pos.csv").write_text("# y, yaw, roll\ny_mm,yaw_rad,roll_rad\n0,0,0\n2.5,0.006,-0.0001\n")
    study = study_from_mapping({"sweep": {"load": "10kN", "positions": "pos.csv", "method": "hertz,kp"}},
                               base_dir=tmp_path)
    assert study.kind == "wheelset"
    assert [c.wheelset for c in study.cases()] == [(0.0, 0.0, 0.0), (2.5e-3, 0.006, -0.0001)] * 2
    rows = run_case(study.cases()[1]).rows
    assert {(r["y_mm"], r["yaw_rad"], r["roll_rad"]) for r in rows} == {(2.5, 0.006, -0.0001)}


@pytest.mark.parametrize(
    "sweep, message",
    [
        ({"y": "0", "yaw": "0.2rad"}, "yaw"),
        ({"y": "0:200:50"}, "within"),
        ({"y": "0", "yaw": "1mrad", "yaw_per_y": "2.4mrad/mm"}, "not both"),
        ({"y": "0", "yaw_per_y": "2.4mrad"}, "angle per length"),
        ({"y": "0", "roll": "sideways"}, "roll"),
        ({"y": "0", "positions": "p.csv"}, "drop y"),
        ({"y": "0", "shift": "0"}, "no shift"),
        ({"yaw": "1mrad"}, "needs y"),
        ({"positions": "missing.csv"}, "positions file"),
        ({"y": "0", "wheel": "no_such_profile.prw"}, "wheel"),
    ],
)
def test_bad_values_refused_before_any_case(sweep, message, tmp_path):
    with pytest.raises(InvalidInputError, match=message):
        study_from_mapping({"sweep": {"load": "10kN", **sweep}}, base_dir=tmp_path)


def test_installation_roll_refused_and_cli(tmp_path, capsys):
    with pytest.raises(InvalidInputError, match="roll"):
        study_from_mapping({"sweep": {"load": "10kN", "y": "0"}, "installation": {"roll": "1mrad"}})
    (tmp_path / "bad.csv").write_text("y,yaw,roll\n0,0,0\n")
    with pytest.raises(InvalidInputError, match="first line"):
        study_from_mapping({"sweep": {"load": "10kN", "positions": "bad.csv"}}, base_dir=tmp_path)
    from tcontact.cli import main

    out = tmp_path / "cli"
    assert main(["sweep", "--y", "0:10:0.5", "--yaw-per-y", "2.4mrad/mm", "--roll", "auto", "--load", "10kN",
                 "--method", "hertz", "--out", str(out), "--rrd", str(tmp_path / "x.rrd"), "--inline"]) == 2
    assert "no rerun recording" in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists() and not out.exists()
    assert main(["sweep", "--y", "0", "--yaw", "0.5", "--load", "10kN", "--out", str(out)]) == 3


def test_plots_split_yaws_at_the_same_y(tmp_path):
    study = _study(y="0,2", yaw="0,2mrad", method="hertz")
    out = run_study(study, tmp_path / "yaws", executor="inline", progress=False)
    names = sorted(p.name for p in out.out_dir.glob("plots/*.png"))
    assert names == ["wheelset_yaw0mrad.png", "wheelset_yaw2mrad.png"]
