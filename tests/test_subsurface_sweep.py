"""Subsurface stresses in studies (``tcontact sweep --subsurface``) and in the fields file
(``tcontact solve --fields FILE --subsurface``)."""

from __future__ import annotations

import csv

import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy.optimize import minimize_scalar

from tcontact import STEEL, combined_modulus, hertz_exact
from tcontact.casework.cases import CaseResult, input_columns, solve_case
from tcontact.cli import main
from tcontact.errors import InvalidInputError
from tcontact.normal.hertz import curvatures_from_radii
from tcontact.subsurface import SUBSURFACE_COLUMNS, hertz_axis_stress, parse_depths, subsurface_record
from tcontact.sweep import Case, GridSpec, run_study, study_from_mapping
from tcontact.sweep.plots import METHOD_STYLE, study_figures
from tcontact.sweep.store import StudyStore

KEYS = [key for key, _, _ in SUBSURFACE_COLUMNS]
DEPTHS = "0.5:4:0.25mm"


def _vm(s):
    return np.sqrt(0.5 * ((s[..., 0] - s[..., 1]) ** 2 + (s[..., 1] - s[..., 2]) ** 2 + (s[..., 2] - s[..., 0]) ** 2))


def _hertz_vm_max(rx, ry, load):
    """Closed-form maximum of von Mises on the Hertz axis [MPa] and its depth [mm] (ν of steel)."""
    h = hertz_exact(*curvatures_from_radii(rx, ry), load, combined_modulus(STEEL, STEEL))
    a, b, p0, nu = h.semi_axis_x, h.semi_axis_y, h.p_max, STEEL.poisson_ratio
    r = minimize_scalar(lambda t: -_vm(hertz_axis_stress(t * b, a, b, p0, nu)), bounds=(0.1, 2.0), method="bounded")
    return -r.fun / 1e6, r.x * b * 1e3


def test_case_ids_without_subsurface_are_unchanged():
    """Ids computed by main at d71dd76 (before the subsurface option existed): stored studies
    are still found; with depths the case is another one."""
    grid = Case(method="grid", load=1e5, rx=0.46, ry=0.3, grid=GridSpec(cells=40))
    hertz = Case(method="hertz", load=1e5, rx=0.46, ry=0.3)
    assert (grid.case_id, hertz.case_id) == ("84de6fabd0919b59a9d7", "a34467686ab2e6db7f64")
    assert Case(method="hertz", load=1e5, rx=0.46, ry=0.3, subsurface=(1e-3,)).case_id != hertz.case_id


def test_sweep_subsurface_columns(tmp_path, taichi_cpu):
    """Every row of a hertz/kp/grid study carries the columns; they equal subsurface_record on
    the same (re-solved) results, and Hertz and the grid agree with the closed-form Hertz axis
    maximum of von Mises (Johnson 1985 §3.4 / Sackfield & Hills 1983) to 1 % and one depth step."""
    out = tmp_path / "study"
    assert main(["sweep", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz,kp,grid",
                 "--cells", "40", "--subsurface", "--depth", DEPTHS, "--out", str(out), "--inline",
                 "--quiet", "--no-plots"]) == 0  # fmt: skip
    rows = {r["method"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}
    assert set(rows) == {"hertz", "kp", "grid"}
    depths = parse_depths(DEPTHS)
    assert depths == pytest.approx(np.arange(0.5, 4.0 + 1e-9, 0.25) * 1e-3, abs=1e-15)
    vm_max, z_max = _hertz_vm_max(0.46, 0.3, 1e5)
    for method, row in rows.items():
        case = Case(method=method, load=1e5, rx=0.46, ry=0.3, grid=GridSpec(cells=40), subsurface=depths)
        assert row["case_id"] == case.case_id
        [(result, _)] = solve_case(case)
        expected = subsurface_record(result, depths, STEEL.poisson_ratio)
        assert {k: row[k] for k in KEYS} == pytest.approx(expected, rel=1e-9)
        if method in ("hertz", "grid"):
            assert row["von_mises_max_MPa"] == pytest.approx(vm_max, rel=1e-2)
            assert abs(row["von_mises_depth_mm"] - z_max) <= 0.25 + 1e-9


def test_study_subsurface_section():
    base = {"sweep": {"load": "100kN", "rx": 460, "ry": 300}}
    assert study_from_mapping(base).subsurface is None
    assert "subsurface_depth_mm" not in study_from_mapping(base).definition()
    study = study_from_mapping({**base, "subsurface": {}})
    assert len(study.subsurface) == 41 and study.subsurface[-1] == pytest.approx(0.010)  # 0:10:0.25mm
    assert all(c.subsurface == study.subsurface for c in study.cases())
    assert study_from_mapping({**base, "subsurface": {"depth": "1,2mm"}}).subsurface == (0.001, 0.002)
    with pytest.raises(InvalidInputError, match="depths"):
        study_from_mapping({**base, "subsurface": {"depths": "1,2mm"}})
    with pytest.raises(InvalidInputError, match=">= 0 mm"):
        study_from_mapping({**base, "subsurface": {"depth": "-1mm"}})


def test_sweep_depth_without_subsurface_is_refused(tmp_path, capsys):
    assert main(["sweep", "--rx", "460", "--ry", "300", "--load", "100kN", "--depth", "1mm",
                 "--out", str(tmp_path / "s"), "--inline", "--quiet", "--no-plots"]) == 2  # fmt: skip
    assert "--depth needs --subsurface" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


def test_fields_file_stress_block(tmp_path, taichi_cpu):
    """The NPZ holds the stress block of every field: σzz = −p at z = 0 (Love 1929: the surface
    limit of a uniformly loaded cell, exact), von Mises of the grid below its peak pressure
    within 2 % of p0 of the closed-form Hertz axis stresses; the CSV holds the x–z plane through
    the peak, the same numbers."""
    npz, table = tmp_path / "f.npz", tmp_path / "f.csv"
    args = ["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz,grid", "--cells", "40",
            "--subsurface", "--depth", "0,1:4:1mm", "--json"]  # fmt: skip
    assert main([*args, "--fields", str(npz)]) == 0
    assert main([*args, "--fields", str(table)]) == 0
    data = np.load(npz)
    assert list(data["sigma_components"]) == ["xx", "yy", "zz", "yz", "xz", "xy"]
    h = hertz_exact(*curvatures_from_radii(0.46, 0.3), 1e5, combined_modulus(STEEL, STEEL))
    z = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    for label in data["labels"]:
        p, s = data[f"{label}_pressure_MPa"], data[f"{label}_sigma_MPa"]
        assert np.array_equal(data[f"{label}_z_mm"], z)
        assert s.shape == (5, *p.shape, 6) and data[f"{label}_von_mises_MPa"].shape == (5, *p.shape)
        assert np.abs(s[0, ..., 2] + p).max() < 1e-9 * p.max()
        full_vm = np.sqrt(_vm(s) ** 2 + 3.0 * (s[..., 3] ** 2 + s[..., 4] ** 2 + s[..., 5] ** 2))
        assert np.allclose(data[f"{label}_von_mises_MPa"], full_vm, rtol=1e-9, atol=1e-9 * p.max())
    label = "grid"
    p = data[f"{label}_pressure_MPa"]
    iy, ix = np.unravel_index(np.argmax(p), p.shape)
    x0, y0 = data[f"{label}_x_mm"][ix], data[f"{label}_y_mm"][iy]
    assert abs(x0) < 0.5 and abs(y0) < 0.5  # the peak cell is the one at the centre
    ref = _vm(hertz_axis_stress(z[1:] * 1e-3, h.semi_axis_x, h.semi_axis_y, h.p_max, STEEL.poisson_ratio)) / 1e6
    assert np.abs(data[f"{label}_von_mises_MPa"][1:, iy, ix] - ref).max() < 0.02 * h.p_max / 1e6
    with open(tmp_path / "f_stress.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["label"] == label]
    assert len(rows) == z.size * p.shape[1]
    [y_plane] = {float(r["y_mm"]) for r in rows}
    assert y_plane == pytest.approx(y0, abs=1e-5)
    r = next(r for r in rows if float(r["z_mm"]) == 2.0 and float(r["x_mm"]) == pytest.approx(x0, abs=1e-5))
    assert float(r["von_mises_MPa"]) == pytest.approx(data[f"{label}_von_mises_MPa"][2, iy, ix], rel=1e-5)
    assert float(r["sigma_zz_MPa"]) == pytest.approx(data[f"{label}_sigma_MPa"][2, iy, ix, 2], rel=1e-5)


def test_study_plot_of_von_mises_maximum_and_depth(tmp_path):
    """With subsurface columns the report has subsurface.png: the rows' own values (made here,
    not solved) against the swept shift, one line per method, a gap where a case failed."""
    study = study_from_mapping({"sweep": {"method": "hertz,grid", "load": "100kN", "shift": "-1:1:1"},
                                "subsurface": {"depth": "0:6:0.5mm"}})
    store = StudyStore(tmp_path)
    for case in study.cases():
        s = case.shift * 1e3
        ok = not (case.method == "grid" and s == 0.0)
        row = {**input_columns(case), "patch": 0, "patches": 1, "status": "ok" if ok else "not_converged",
               "p_max_MPa": 1000.0, "normal_force_N": case.load, "von_mises_max_MPa": 600.0 + 10 * s,
               "von_mises_depth_mm": 3.0 - s + (0.5 if case.method == "grid" else 0.0)}
        store.write_case(CaseResult(case.case_id, [row], {}))
    figures = study_figures(store.read_rows([c.case_id for c in study.cases()]), study, store)
    vm_ax, depth_ax = figures["subsurface.png"].axes
    assert (vm_ax.get_ylabel(), depth_ax.get_ylabel()) == ("largest von Mises stress below the patch [MPa]",
                                                           "depth of that maximum [mm] (↓ into the body)")
    assert depth_ax.yaxis_inverted() and not vm_ax.yaxis_inverted()  # depth downwards, as in the slices
    assert "depths 0–6 mm every 0.5 mm" in figures["subsurface.png"].texts[0].get_text()
    for line in depth_ax.get_lines():
        assert (line.get_color(), line.get_marker()) == METHOD_STYLE[line.get_label()]
        assert list(line.get_xdata()) == [-1.0, 0.0, 1.0]
    grid = next(ln for ln in depth_ax.get_lines() if ln.get_label() == "grid")
    np.testing.assert_array_equal(grid.get_ydata(), [4.5, np.nan, 2.5])
    hertz = next(ln for ln in vm_ax.get_lines() if ln.get_label() == "hertz")
    np.testing.assert_array_equal(hertz.get_ydata(), [590.0, 600.0, 610.0])


def test_study_with_a_tangential_problem_includes_the_traction_below_the_surface(tmp_path):
    """A study with [tangential] and [subsurface] puts Love's + Cerruti's field in its rows.

    Full sliding at μ = 0.4 (ξ = 0.05): the largest von Mises stress rises and moves to the
    surface, as it must for μ > 0.3 (Hamilton & Goodman 1966; Johnson 1985, §7.2); without
    creepage the traction is zero and the maximum stays at Hertz's depth (0.6–0.8 b).
    """
    study = study_from_mapping({
        "name": "traction below", "sweep": {"rx": 460, "ry": 300, "load": "100kN", "method": "hertz"},
        "tangential": {"method": "fastsim", "friction": 0.4, "creepage_long": "0,0.05", "cells_per_semi_axis": 12},
        "subsurface": {"depth": "0.05:6:0.1mm"},
    })
    report = run_study(study, tmp_path / "t", executor="inline", progress=False)
    assert not report.failed_stored
    rows = {r["creepage_long"]: r for r in pq.read_table(tmp_path / "t" / "results.parquet").to_pylist()}
    still, sliding = rows[0.0], rows[0.05]
    assert still["subsurface_load"] == sliding["subsurface_load"] == "p+q body 2"
    assert -sliding["fx_N"] == pytest.approx(0.4 * sliding["normal_force_N"], rel=0.01)
    b = min(still["semi_axis_x_mm"], still["semi_axis_y_mm"])
    assert 0.5 * b < still["von_mises_depth_mm"] < 0.9 * b
    assert sliding["von_mises_max_MPa"] > 1.05 * still["von_mises_max_MPa"]
    assert sliding["von_mises_depth_mm"] < 0.2 * b
