"""``tcontact compare``: the paper's Tab. 1 and the S1002/UIC60 sweep, both through tcontact.sweep."""

import csv
import json

import pyarrow.parquet as pq
import pytest

from tcontact.cli import main
from tcontact.cli.compare import exit_status
from tcontact.materials import Material, combined_modulus
from tcontact.normal.hertz import hertz_exact
from tcontact.sweep import compare_rows, run_study, study_from_mapping, table_1


def _json_rows(capsys):
    return [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.startswith("{")]


def test_table_1_rows_and_errors(capsys, tmp_path, taichi_cpu, e_star):
    path = tmp_path / "tab1.csv"
    assert main(["compare", "--json", "--cell", "0.2mm", "--csv", str(path)]) == 0
    rows = _json_rows(capsys)
    cases = {r["case"] for r in rows}
    assert cases == {"300/300", "460/300", "625/300"}
    methods = {r["method"] for r in rows}
    assert {"hertz", "hertz-table", "strip", "kp", "kpec", "grid", "paper hertz", "paper strip"} <= methods
    by = {(r["case"], r["method"]): r for r in rows}
    for case in cases:
        r1, r2 = (float(v) * 1e-3 for v in case.split("/"))
        exact = hertz_exact(0.5 / r1, 0.5 / r2, 1e5, e_star)
        # The Hertz row is the closed form (Johnson 1985, eqs. 4.24-4.26) ...
        assert by[(case, "hertz")]["p_max_MPa"] == pytest.approx(exact.p_max / 1e6, rel=1e-9)
        # ... and the error columns are measured against it: strip and KPEC within 0.5 %.
        for m in ("strip", "kpec"):
            assert by[(case, m)]["err_hertz_p_max_pct"] == pytest.approx(
                100 * (by[(case, m)]["p_max_MPa"] * 1e6 / exact.p_max - 1), abs=1e-9)
            assert abs(by[(case, m)]["err_hertz_p_max_pct"]) < 0.5
            assert abs(by[(case, m)]["err_hertz_area_pct"]) < 0.5
        # The grid error of a 0.2 mm grid against exact Hertz: p_max within 1 %.
        assert abs(by[(case, "grid")]["err_hertz_p_max_pct"]) < 1.0
        # The paper's strip p_max (its Tab. 1) is 12–16 % above exact Hertz; ours is not.
        assert 12.0 < by[(case, "paper strip")]["err_hertz_p_max_pct"] < 16.0
        assert by[(case, "strip")]["strips"] == 31
    # The paper's printed Hertz row of the sphere (300/300) is exact Hertz to its printed
    # digits (2a = 11.65 mm, p_max = 1406.2 MPa).
    sphere = by[("300/300", "paper hertz")]
    assert abs(sphere["err_hertz_p_max_pct"]) < 0.01 and abs(sphere["err_hertz_axis_x_pct"]) < 0.05
    with open(path) as fh:
        header = next(csv.reader(fh))
    assert {"p_max_MPa", "area_mm2", "axis_x_mm", "err_grid_p_max_pct"} <= set(header)


def test_table_1_options_change_the_rows(capsys):
    """--young, --poisson, --load and --strips each reach the solution (closed-form ratios)."""

    def hertz_p(*argv, methods="hertz"):
        assert main(["compare", "--methods", methods, "--json", *argv]) == 0
        rows = _json_rows(capsys)
        return {r["case"]: r for r in rows if r["method"] == "hertz"}, rows

    base, _ = hertz_p()
    young, _ = hertz_p("--young", "1e5MPa")
    poisson, _ = hertz_p("--poisson", "0.3")
    load, rows = hertz_p("--load", "80kN")
    e0 = combined_modulus(Material(2.1e11, 0.277), Material(2.1e11, 0.277))
    e_nu = combined_modulus(Material(2.1e11, 0.3), Material(2.1e11, 0.3))
    for case, row in base.items():
        # Hertz: p_max ∝ E*^(2/3) Q^(1/3) (Johnson 1985, eq. 4.24).
        assert young[case]["p_max_MPa"] / row["p_max_MPa"] == pytest.approx((1 / 2.1) ** (2 / 3), rel=1e-9)
        assert poisson[case]["p_max_MPa"] / row["p_max_MPa"] == pytest.approx((e_nu / e0) ** (2 / 3), rel=1e-9)
        assert load[case]["p_max_MPa"] / row["p_max_MPa"] == pytest.approx(0.8 ** (1 / 3), rel=1e-9)
    assert not any(r["method"].startswith("paper") for r in rows)  # the paper's rows are at 100 kN only
    _, rows = hertz_p("--strips", "11", methods="hertz,strip")
    assert {r["strips"] for r in rows if r["method"] == "strip"} == {11}


def test_table_1_strip_count_in_the_library(e_star):
    rows = table_1(methods=["hertz", "strip"], strips=11, cases=[(460.0, 300.0)])
    strip = next(r for r in rows if r["method"] == "strip")
    assert strip["strips"] == 11
    assert abs(strip["err_hertz_p_max_pct"]) < 0.1


def test_sweep_is_the_study_engine(capsys, tmp_path, taichi_cpu):
    """compare --sweep finds every case that `tcontact sweep` stored for the same inputs, and its
    rows are the study's rows; plots, CSV and the recording come from the study engine."""
    out = tmp_path / "sweep"
    assert main(["sweep", "--shift=-1,0", "--load", "60kN", "--method", "hertz,strip,kpec,grid", "--cell", "0.25mm",
                 "--strips", "41", "--out", str(out), "--inline", "--quiet", "--no-plots"]) == 0
    capsys.readouterr()
    # Same cases written differently (a range, --sweep-cell, --strips): found, not recomputed.
    code = main(["compare", "--sweep", "--loads", "60kN", "--shifts", "-1:0:1", "--methods", "hertz,strip,kpec,grid",
                 "--sweep-cell", "0.25mm", "--strips", "41", "--out", str(out), "--json", "--rrd", str(tmp_path / "c.rrd")])
    assert code == 0
    captured = capsys.readouterr()
    assert "8 cases" in captured.err and "8 already stored, 0 computed" in captured.err
    rows = [json.loads(line) for line in captured.out.splitlines()]
    study = {r["case_id"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}
    assert len(rows) == 8 and {r["case_id"] for r in rows} == set(study)
    for r in rows:
        assert r["p_max_MPa"] == study[r["case_id"]]["p_max_MPa"]
        assert r["axis_y_mm"] == 2 * study[r["case_id"]]["semi_axis_y_mm"]
        assert r["cell_x_mm"] == pytest.approx(0.25) if r["method"] == "grid" else True
        assert r["strips"] == 41 if r["method"] in ("strip", "kpec") else True
    for shift in (-1.0, 0.0):
        strip = next(r for r in rows if r["method"] == "strip" and r["shift_mm"] == shift)
        assert strip["status"] == "ok"
        # Non-elliptic S1002/UIC60 patches: strip within 2 % of the grid in p_max and area.
        assert abs(strip["err_grid_p_max_pct"]) < 2.0
        assert abs(strip["err_grid_area_pct"]) < 2.0
    hertz0 = next(r for r in rows if r["method"] == "hertz" and r["shift_mm"] == 0.0)
    # At zero shift the patch is far from elliptic: Hertz misses p_max by far more.
    assert abs(hertz0["err_grid_p_max_pct"]) > 10.0
    assert (out / "results.csv").is_file() and (out / "plots" / "axes_pmax.png").is_file()
    assert (tmp_path / "c.rrd").stat().st_size > 0


def test_not_converged_rows_exit_4(tmp_path):
    """compare's exit status: 4 as soon as one row did not converge (the grid at 3 iterations)."""
    study = study_from_mapping({"sweep": {"method": "hertz,grid", "load": "100kN", "rx": "300,460", "ry": 300},
                                "grid": {"cells": 32, "max_iterations": 3}, "output": {"plots": False}})
    report = run_study(study, tmp_path, executor="inline", progress=False)
    rows = compare_rows(report.table.to_pylist())
    assert {r["status"] for r in rows} == {"ok", "not_converged"}
    assert exit_status(rows) == 4
    assert exit_status([r for r in rows if r["method"] == "hertz"]) == 0


@pytest.mark.parametrize(
    "argv",
    [["compare", "--sweep", "--load", "80kN"], ["compare", "--sweep", "--cell", "0.1mm"],
     ["compare", "--shifts=0"], ["compare", "--loads", "60kN"], ["compare", "--sweep-cell", "0.1mm"],
     ["compare", "--out", "x"], ["compare", "--overwrite"]],
    ids=["load", "cell", "shifts", "loads", "sweep-cell", "out", "overwrite"],
)
def test_options_of_the_other_study_are_refused(argv, capsys):
    assert main(argv) == 2
    assert "apply only to" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [["compare", "--load=-5kN"], ["compare", "--strips", "0"], ["compare", "--methods", "magic"],
     ["compare", "--sweep", "--shifts=1:0:1", "--out", "never"], ["compare", "--sweep", "--loads", "5furlong"],
     ["compare", "--methods", "hertz", "--csv", "."]],
    ids=["negative-load", "zero-strips", "unknown-method", "reversed-range", "bad-unit", "csv-is-a-folder"],
)
def test_bad_input_exit_3(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 3
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "never").exists()


def test_sweep_into_another_study_needs_overwrite(tmp_path, capsys, taichi_cpu):
    out = tmp_path / "s"
    base = ["compare", "--sweep", "--loads", "100kN", "--methods", "hertz", "--out", str(out), "--json"]
    assert main([*base, "--shifts", "0"]) == 0
    assert main([*base, "--shifts", "1"]) == 3  # another study: refused, the folder's table kept
    assert "--overwrite" in capsys.readouterr().err
    assert main([*base, "--shifts", "1", "--overwrite"]) == 0
    assert [r["shift_mm"] for r in _json_rows(capsys)] == [1.0]
    assert (out / "results.previous.parquet").is_file()
