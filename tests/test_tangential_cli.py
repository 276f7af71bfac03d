"""``tcontact solve`` with the tangential options: keys, units, exit codes."""

import json
import subprocess
import sys

import pytest

from tcontact import STEEL, combined_modulus, hertz_exact
from tcontact.errors import InvalidInputError
from tcontact.tangential import TangentialSettings, solve_tangential
from tcontact.tangential.records import parse_tangential_request

KEYS = {
    "creepage_long", "creepage_lat", "spin_per_mm", "fx_N", "fy_N", "mz_Nmm", "adhesion_area_mm2",
    "slip_area_mm2", "tangential_iterations", "tangential_converged",
}


def tcontact(*args):
    return subprocess.run([sys.executable, "-m", "tcontact.cli", *args], capture_output=True, text=True, timeout=300)


def test_fastsim_row_has_the_tangential_keys_in_railway_units():
    base = ("solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz", "--json")
    out = tcontact(*base, "--creepage", "1e-3,2e-4", "--spin", "0.01/m", "--friction", "0.3", "--tangential", "fastsim")
    assert out.returncode == 0, out.stderr
    (row,) = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    assert KEYS <= set(row)
    assert row["spin_per_mm"] == pytest.approx(1e-5, rel=1e-12)  # 0.01/m = 1e-5/mm
    # The library on the same Hertz patch and steel (G = E/(2(1 + ν))).
    normal = hertz_exact(0.5 / 0.46, 0.5 / 0.3, 1e5, combined_modulus(STEEL, STEEL)).to_result()
    lib = solve_tangential(normal, (1e-3, 2e-4, 0.01), friction=0.3, method="fastsim", settings=TangentialSettings())
    assert row["fx_N"] == pytest.approx(lib.fx, rel=1e-9)
    assert row["mz_Nmm"] == pytest.approx(lib.mz * 1e3, rel=1e-9)
    area = row["adhesion_area_mm2"] + row["slip_area_mm2"]
    assert 0 < row["adhesion_area_mm2"] < area


def test_bad_tangential_option_exits_3_with_its_name():
    out = tcontact("solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz",
                   "--creepage", "1e-3,0", "--friction", "0.3", "--tangential", "carter")
    assert out.returncode == 3
    assert "--tangential 'carter' must be exact, fastsim or both" in out.stderr


@pytest.mark.parametrize(
    "texts, message",
    [
        ((None, None, "0.3", None), "--friction needs"),
        (("1e-3", None, "0.3", None), "two numbers"),
        (("1e-3,0", "1e-5/km", "0.3", None), "--spin"),
        (("1e-3,0", None, None, None), "needs --friction"),
        (("1e-3,0", None, "abc", None), "--friction 'abc'"),
    ],
)
def test_tangential_option_texts_are_checked(texts, message):
    with pytest.raises(InvalidInputError, match=message):
        parse_tangential_request(*texts)


def test_spin_units():
    assert parse_tangential_request(None, "1e-5/mm", "0.3", "both")[0].phi == pytest.approx(1e-2, rel=1e-12)
    assert parse_tangential_request(None, "1e-5", "0.3", None)[0].phi == pytest.approx(1e-2, rel=1e-12)
    assert parse_tangential_request(None, "0.01/m", "0.3", None)[2] == ["exact"]
