"""Every documented option of hertz, solve, geometry and view changes the output or is refused.

The options are those of README's "Command line" section and of ``tcontact SUB --help``.
Runs ``tcontact.cli.main`` in this process. Expected numbers come from closed forms:
Hertz (Johnson, *Contact Mechanics*, 1985, §4.2) gives p0 ∝ Q^(1/3) E*^(2/3) at fixed
curvatures, with E* = E / (2(1 − ν²)) for two bodies of one material.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from tcontact.cli import build_parser, join_negative_values, main

DATA = Path(__file__).parent / "data"
QUAD = ["--rx", "460", "--ry", "300", "--load", "100kN"]
WHEEL = ["--wheel", "s1002", "--rail", "uic60", "--load", "100kN"]


@pytest.fixture
def cli(capsys):
    """``tcontact ARGS`` in this process: returncode, stdout, stderr and the JSON rows."""

    def _run(*args):
        try:
            code = main(list(args))
        except SystemExit as exc:  # argparse's usage errors
            code = exc.code
        out = capsys.readouterr()
        rows = [json.loads(line) for line in out.out.splitlines() if line.startswith("{")]
        return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err, rows=rows)

    return _run


def ok(result):
    assert result.returncode == 0, result.stderr
    return result


# ---------------------------------------------------------------------------- hertz


def test_hertz_load_young_poisson_follow_the_closed_form(cli):
    base = ok(cli("hertz", *QUAD, "--json")).rows[0]
    load = ok(cli("hertz", "--rx", "460", "--ry", "300", "--load", "800kN", "--json")).rows[0]
    assert load["p_max_MPa"] / base["p_max_MPa"] == pytest.approx(2.0, rel=1e-12)  # 8^(1/3)
    young = ok(cli("hertz", *QUAD, "--young", "4.2e5", "--json")).rows[0]
    assert young["p_max_MPa"] / base["p_max_MPa"] == pytest.approx(2.0 ** (2 / 3), rel=1e-12)
    poisson = ok(cli("hertz", *QUAD, "--poisson", "0", "--json")).rows[0]
    assert poisson["p_max_MPa"] / base["p_max_MPa"] == pytest.approx((1 - 0.277**2) ** (2 / 3), rel=1e-12)
    swapped = ok(cli("hertz", "--rx", "300", "--ry", "460", "--load", "100kN", "--json")).rows[0]
    assert swapped["semi_axis_x_mm"] == pytest.approx(base["semi_axis_y_mm"], rel=1e-12)


def test_hertz_table_and_json(cli):
    rows = ok(cli("hertz", *QUAD, "--table", "--json")).rows
    assert [r["method"] for r in rows] == ["hertz", "hertz-table"]
    table = ok(cli("hertz", *QUAD, "--table"))
    assert table.rows == [] and "p_max [MPa]" in table.stdout and "hertz-table" in table.stdout


def test_bare_numbers_are_mm_and_n_and_the_help_says_so(cli):
    bare = ok(cli("hertz", "--rx", "460", "--ry", "300", "--load", "80", "--json")).rows[0]
    assert bare["normal_force_N"] == 80.0
    # argparse wraps help lines: compare without the line breaks.
    assert "a bare number is N (80 is 80 N)" in " ".join(cli("hertz", "--help").stdout.split())


# ---------------------------------------------------------------------------- solve, quadratic


def test_solve_grid_options_change_the_grid(cli, taichi_cpu):
    cells = ok(cli("solve", *QUAD, "--cells", "32", "--json")).rows[0]
    assert cells["cells"][0] == 32
    cell = ok(cli("solve", *QUAD, "--cell", "0.8mm", "--json")).rows[0]
    assert cell["cell_mm"] == pytest.approx([0.8, 0.8], rel=1e-12)
    loose = ok(cli("solve", *QUAD, "--cells", "32", "--tol", "1e-3", "--json")).rows[0]
    assert loose["residual"] <= 1e-3 and cells["residual"] <= 1e-8  # --tol, and its default 1e-8
    assert loose["iterations"] < cells["iterations"]
    limited = cli("solve", *QUAD, "--cells", "32", "--max-iter", "2", "--json")
    assert limited.returncode == 4 and limited.rows[0]["iterations"] == 2
    assert limited.rows[0]["converged"] is False and "did not converge" in limited.stderr
    assert "grid (not converged)" in cli("solve", *QUAD, "--cells", "32", "--max-iter", "2").stdout


def test_solve_methods_strips_and_material(cli):
    rows = ok(cli("solve", *QUAD, "--method", "hertz,strip", "--strips", "11", "--json")).rows
    assert [r["method"] for r in rows] == ["hertz", "strip"] and rows[1]["strips"] == 11
    default = ok(cli("solve", *QUAD, "--method", "strip", "--json")).rows[0]
    assert default["strips"] != 11
    base = ok(cli("solve", *QUAD, "--method", "hertz", "--json")).rows[0]
    young = ok(cli("solve", *QUAD, "--method", "hertz", "--young", "420GPa", "--json")).rows[0]
    assert young["p_max_MPa"] / base["p_max_MPa"] == pytest.approx(2.0 ** (2 / 3), rel=1e-12)


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--method", "hertz", "--cells", "32"], "--cells only apply to the grid"),
        (["--method", "hertz", "--tol", "1e-6"], "--tol only apply to the grid"),
        (["--method", "grid", "--strips", "11"], "--strips only applies"),
        (["--method", "hertz", "--shift", "2"], "--shift only apply to wheel/rail"),
        (["--method", "hertz", "--wheel-radius", "500"], "--wheel-radius only apply"),
        (["--method", "hertz", "--load-component", "normal"], "--load-component only apply"),
    ],
)
def test_solve_refuses_options_the_problem_cannot_honour(cli, extra, needle):
    out = cli("solve", *QUAD, *extra)
    assert out.returncode == 2 and needle in out.stderr and out.stdout == ""


def test_solve_rrd_paths_are_checked_before_solving(cli, tmp_path):
    folder = tmp_path / "dir.rrd"
    folder.mkdir()
    out = cli("solve", *QUAD, "--method", "hertz", "--rrd", str(folder))
    assert out.returncode == 3 and "is a directory" in out.stderr and str(folder) in out.stderr
    afile = tmp_path / "file"
    afile.write_text("x")
    out = cli("solve", *QUAD, "--method", "hertz", "--rrd", str(afile / "out.rrd"))
    assert out.returncode == 3 and "is a file, not a folder" in out.stderr


# ---------------------------------------------------------------------------- solve, wheel/rail


def test_wheel_rail_refuses_quadratic_options_and_records(cli, tmp_path):
    rx = cli("solve", *WHEEL, "--method", "hertz", "--rx", "300")
    assert rx.returncode == 2 and "--rx cannot be combined with --wheel" in rx.stderr
    # --rrd records a wheel/rail solve (its content: tests/test_viz_cli.py).
    rrd = cli("solve", *WHEEL, "--method", "hertz", "--rrd", str(tmp_path / "w.rrd"))
    assert rrd.returncode == 0 and (tmp_path / "w.rrd").stat().st_size > 0


def test_wheel_rail_geometry_options_move_the_contact(cli):
    def patch(*extra):
        rows = ok(cli("solve", *WHEEL, "--method", "hertz", "--shift", "3", *extra, "--json")).rows
        return rows[0], rows[-1]

    base, total = patch()
    # The tread-to-flange-root contact at +3 mm has γ = 5.20° (tcontact geometry's table).
    assert base["contact_angle_deg"] == pytest.approx(5.20, abs=0.01)
    assert total["vertical_force_N"] == pytest.approx(1e5, rel=1e-9)
    normal = patch("--load-component", "normal")[1]
    assert normal["normal_force_N"] == pytest.approx(1e5, rel=1e-9) and normal["vertical_force_N"] < 1e5
    # The profile contact point does not depend on the nominal radius: r grows by 40 mm.
    bigger = patch("--wheel-radius", "500")[0]
    assert bigger["rolling_radius_mm"] - base["rolling_radius_mm"] == pytest.approx(40.0, abs=0.01)
    for extra in (["--inclination", "1/20"], ["--gauge", "1437"], ["--roll", "2mrad"], ["--shift", "-4"]):
        moved = ok(cli("solve", *WHEEL, "--method", "hertz", "--shift", "3", *extra, "--json")).rows[0]
        assert abs(moved["y_rail_mm"] - base["y_rail_mm"]) > 0.1, extra


def test_wheel_rail_honours_strips_and_reports_unconverged_patches(cli, taichi_cpu):
    strip = ok(cli("solve", *WHEEL, "--shift", "-4", "--method", "strip", "--strips", "11", "--json")).rows
    assert strip[0]["strips"] == 11
    default = ok(cli("solve", *WHEEL, "--shift", "-4", "--method", "strip", "--json")).rows
    assert default[0]["strips"] != 11
    # The cause is the iteration limit, not the domain (which an unconverged pressure may touch).
    for shift in ("-4", "2"):
        out = cli("solve", *WHEEL, "--shift", shift, "--cells", "32", "--max-iter", "2", "--json")
        assert out.returncode == 4, out.stderr
        assert out.rows[0]["converged"] is False and out.rows[0]["iterations"] == 2
        assert "did not converge" in out.stderr and "edge" not in out.stderr


def test_rail_file_inclination_unrotates_an_inclined_file(cli):
    # CONTACT's Manchester-benchmark UIC60 .prr is stored inclined at 1/40 (see test_readers.py);
    # un-inclined it touches S1002 where the built-in 60E1 does: the 300 mm crown, γ = 1.39°.
    args = ["geometry", "--wheel", "s1002", "--max-clearance", "0", "--json"]
    builtin = ok(cli(*args, "--rail", "uic60")).rows[0]
    # Read without its inclination the file is refused; "0" reads it as stored (not inclined).
    refused_raw = cli(*args, "--rail", str(DATA / "MBench_UIC60_v3.prr"))
    assert refused_raw.returncode == 3 and "looks inclined" in refused_raw.stderr
    assert "--rail-file-inclination 1/40" in refused_raw.stderr
    raw = ok(cli(*args, "--rail", str(DATA / "MBench_UIC60_v3.prr"), "--rail-file-inclination", "0")).rows[0]
    fixed = ok(cli(*args, "--rail", str(DATA / "MBench_UIC60_v3.prr"), "--rail-file-inclination", "1/40")).rows[0]
    assert fixed["contact_angle_deg"] == pytest.approx(builtin["contact_angle_deg"], abs=0.05)
    assert fixed["rail_radius_mm"] == pytest.approx(300.0, rel=0.01)
    assert abs(raw["contact_angle_deg"] - builtin["contact_angle_deg"]) > 0.5
    refused = cli(*args, "--rail", "uic60", "--rail-file-inclination", "1/40")
    assert refused.returncode == 3 and "--rail-file-inclination: the built-in profile" in refused.stderr


# ---------------------------------------------------------------------------- geometry


def test_geometry_shifts_clearance_and_units(cli):
    args = ["geometry", "--wheel", "s1002", "--rail", "uic60"]
    rows = ok(cli(*args, "--shift", "0,3", "--json")).rows
    assert sorted({r["shift_mm"] for r in rows}) == [0.0, 3.0]
    assert any(r["clearance_mm"] > 0 for r in rows)  # second points at 0 mm (docs/geometry.md)
    touching = ok(cli(*args, "--shift", "0,3", "--max-clearance", "0", "--json")).rows
    assert [r["clearance_mm"] for r in touching] == [0.0, 0.0]
    mm = ok(cli(*args, "--shift", "3mm", "--max-clearance", "0", "--json")).rows
    assert mm == [touching[1]]
    negative = ok(cli(*args, "--shift", "-3:-1:1", "--max-clearance", "0", "--json")).rows
    assert [r["shift_mm"] for r in negative] == [-3.0, -2.0, -1.0]
    table = ok(cli(*args, "--shift", "3"))
    assert "γ [°]" in table.stdout and table.rows == []


@pytest.mark.parametrize(
    "shift, needle", [("1,1", "repeated"), ("2:-2:1", "STOP >= START"), ("0:1:0", "step > 0"), ("3Mm", "unknown unit")]
)
def test_geometry_refuses_shifts_as_the_sweep_does(cli, shift, needle):
    out = cli("geometry", "--wheel", "s1002", "--rail", "uic60", f"--shift={shift}")
    assert out.returncode == 3 and needle in out.stderr and "--shift" in out.stderr


# ---------------------------------------------------------------------------- view


def test_view_options(cli, tmp_path):
    rec = tmp_path / "a.rrd"
    rec.write_bytes(b"")
    native = ok(cli("view", str(rec), "--print-command"))
    web = ok(cli("view", str(rec), "--web", "--print-command"))
    assert str(rec) in native.stdout and "--web-viewer" not in native.stdout
    assert "--web-viewer" in web.stdout
    missing = cli("view", str(tmp_path / "none.rrd"))
    assert missing.returncode == 3 and "does not exist" in missing.stderr
    folder = tmp_path / "d.rrd"
    folder.mkdir()
    assert "is a directory" in cli("view", str(folder)).stderr
    other = tmp_path / "a.txt"
    other.write_text("x")
    assert cli("view", str(other)).returncode == 3


# ---------------------------------------------------------------------------- parsing


@pytest.mark.parametrize(
    "argv, key, value",
    [
        (["sweep", "--shift", "-2:2:1", "--out", "x"], "shift", "-2:2:1"),
        (["compare", "--shifts", "-1:1:1"], "shifts", "-1:1:1"),
        (["geometry", "--shift", "-2:2:1"], "shift", "-2:2:1"),
        (["solve", "--shift", "-2mm", "--load", "1kN"], "shift", "-2mm"),
        (["solve", "--load", "-5kN"], "load", "-5kN"),
        (["geometry", "--shift", "-5,0,5", "--arch", "cpu"], "arch", "cpu"),
        (["--arch", "cpu", "hertz", "--rx", "1", "--ry", "1", "--load", "1"], "arch", "cpu"),
    ],
)
def test_negative_values_and_arch_parse_alike_in_every_subcommand(argv, key, value):
    from tcontact.cli import arch_first

    args = build_parser().parse_args(arch_first(join_negative_values(argv)))
    assert getattr(args, key) == value


def test_negative_load_is_invalid_input_not_usage(cli):
    for load in ("-5kN", "-5"):
        out = cli("hertz", "--rx", "460", "--ry", "300", "--load", load)
        assert out.returncode == 3 and "--load" in out.stderr and "> 0" in out.stderr
