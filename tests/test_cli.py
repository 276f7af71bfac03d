"""CLI round trips through a subprocess: JSON keys, units, exit codes."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tcontact import STEEL, combined_modulus, hertz_exact

KEYS = {
    "method", "normal_force_N", "approach_mm", "p_max_MPa", "area_mm2", "semi_axis_x_mm", "semi_axis_y_mm",
    "centroid_mm", "iterations", "residual", "converged", "cells", "cell_mm", "wall_s",
}


def tcontact(*args):
    return subprocess.run(
        [sys.executable, "-m", "tcontact.cli", *args], capture_output=True, text=True, timeout=300
    )


def json_lines(stdout):
    return [json.loads(line) for line in stdout.splitlines() if line.strip()]


def test_hertz_json_matches_library():
    out = tcontact("hertz", "--rx", "460", "--ry", "300", "--load", "100kN", "--json", "--table")
    assert out.returncode == 0, out.stderr
    rows = json_lines(out.stdout)
    assert [r["method"] for r in rows] == ["hertz", "hertz-table"]
    assert KEYS <= set(rows[0])
    e_star = combined_modulus(STEEL, STEEL)
    ref = hertz_exact(0.5 / 0.46, 0.5 / 0.3, 1e5, e_star)
    assert rows[0]["p_max_MPa"] == pytest.approx(ref.p_max / 1e6, rel=1e-12)
    assert rows[0]["semi_axis_x_mm"] == pytest.approx(ref.semi_axis_x * 1e3, rel=1e-12)
    assert rows[0]["iterations"] is None and rows[0]["cells"] is None


def test_units_are_read():
    a = json_lines(tcontact("hertz", "--rx", "0.3m", "--ry", "300mm", "--load", "1e5N", "--young", "210GPa", "--json").stdout)
    b = json_lines(tcontact("hertz", "--rx", "300", "--ry", "300", "--load", "100kN", "--young", "2.1e5", "--json").stdout)
    assert a[0]["p_max_MPa"] == pytest.approx(b[0]["p_max_MPa"], rel=1e-14)
    assert a[0]["p_max_MPa"] == pytest.approx(1406.2, abs=0.05)


def test_solve_json_and_table():
    out = tcontact("solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cells", "64", "--method", "grid,hertz", "--json")
    assert out.returncode == 0, out.stderr
    grid, hertz = json_lines(out.stdout)
    assert KEYS <= set(grid)
    assert grid["converged"] is True and grid["iterations"] > 0
    assert grid["cells"][0] == 64 and len(grid["cell_mm"]) == 2
    assert grid["normal_force_N"] == pytest.approx(1e5, rel=1e-10)
    assert grid["p_max_MPa"] == pytest.approx(hertz["p_max_MPa"], rel=0.01)
    table = tcontact("solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cells", "32")
    assert table.returncode == 0
    assert "p_max [MPa]" in table.stdout and "grid" in table.stdout


@pytest.mark.parametrize(
    "args, needle",
    [
        (["hertz", "--rx", "460", "--ry", "300", "--load=-5kN"], "load"),
        (["hertz", "--rx", "0", "--ry", "300", "--load", "100kN"], "rx"),
        (["hertz", "--rx", "460", "--ry", "300", "--load", "100kN", "--poisson", "0.5"], "Poisson"),
        (["hertz", "--rx", "460", "--ry", "nan", "--load", "100kN"], "finite"),
        (["hertz", "--rx", "460", "--ry", "300", "--load", "100parsecs"], "unit"),
        (["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cell=-0.1mm"], "cell"),
        (["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cell", "1e-7mm"], "limit"),
        (["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "magic"], "magic"),
    ],
)
def test_bad_input_exits_3_with_the_rule(args, needle):
    out = tcontact(*args)
    assert out.returncode == 3, (out.returncode, out.stderr)
    assert needle in out.stderr
    assert out.stdout == ""


def test_usage_error_exits_2():
    assert tcontact("hertz", "--rx", "460").returncode == 2
    assert tcontact("frobnicate").returncode == 2


def test_not_converged_exits_4():
    out = tcontact("solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cells", "48", "--max-iter", "2", "--json")
    assert out.returncode == 4
    assert "did not converge" in out.stderr
    row = json_lines(out.stdout)[0]
    assert row["converged"] is False


def test_console_program_freezes_the_collector_only_after_its_files_are_written(tmp_path):
    """``console_main`` (the installed ``tcontact``) runs the command, then ``gc.freeze()`` for a fast exit.

    The files the command wrote are complete after the process ends: the field file carries
    the load (Σ p ΔA = Q to 1e-6, as the grid solver keeps the load exactly) and the JSON's
    p_max; the grid's p_max is Hertz's within 3 % at 48 cells (Hertz 1882, closed form).
    """
    npz = tmp_path / "fields.npz"
    code = ("import gc, sys; from tcontact.cli import console_main; status = console_main(); "
            "print('frozen', gc.get_freeze_count() > 0); sys.exit(status)")
    out = subprocess.run(
        [sys.executable, "-c", code, "solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cells", "48",
         "--json", "--fields", str(npz)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    *rows, last = out.stdout.splitlines()
    assert last == "frozen True"
    row = json_lines("\n".join(rows))[0]
    data = np.load(npz)
    x, y, p = data["grid_x_mm"], data["grid_y_mm"], data["grid_pressure_MPa"]
    assert p.sum() * np.diff(x).mean() * np.diff(y).mean() == pytest.approx(100e3, rel=1e-6)
    assert p.max() == pytest.approx(row["p_max_MPa"], rel=1e-9)
    ref = hertz_exact(0.5 / 0.46, 0.5 / 0.3, 1e5, combined_modulus(STEEL, STEEL))
    assert row["p_max_MPa"] == pytest.approx(ref.p_max / 1e6, rel=0.03)


def test_a_command_loads_only_its_own_module_and_help_lists_them_all():
    """``tcontact hertz`` imports the Hertz command's module only (no solver kernels, no other
    command's); ``tcontact --help`` imports none and lists every subcommand with its help."""
    code = ("import json, sys; from tcontact.cli import build_parser; build_parser('hertz'); "
            "print(json.dumps(sorted(sys.modules)))")
    loaded = set(json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                           check=True).stdout.splitlines()[-1]))
    assert "tcontact.cli.hertz" in loaded
    assert not loaded & {"taichi", "tcontact.cli.solve", "tcontact.cli.sweep", "rerun"}
    out = tcontact("--help")
    assert out.returncode == 0
    from tcontact.cli.commands import SUBCOMMANDS

    for name, summary in SUBCOMMANDS.items():
        assert name in out.stdout and summary.split()[0] in out.stdout
    assert tcontact("hertzz").returncode == 2
