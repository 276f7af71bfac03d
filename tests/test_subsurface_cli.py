"""``tcontact solve --subsurface``: the subsurface columns, their physics, and refusals."""

import json

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from tcontact import STEEL, combined_modulus, hertz_exact
from tcontact.cli import main
from tcontact.normal.hertz import curvatures_from_radii
from tcontact.subsurface import depth_profile, hertz_axis_stress
from tcontact.subsurface.summary import HERTZ_CELLS, hertz_field

KEYS = ("von_mises_max_MPa", "von_mises_depth_mm", "tresca_max_MPa", "tresca_depth_mm", "tau_orth_max_MPa")


def _vm(s):
    return np.sqrt(0.5 * ((s[..., 0] - s[..., 1]) ** 2 + (s[..., 1] - s[..., 2]) ** 2 + (s[..., 2] - s[..., 0]) ** 2))


def test_rebuilt_hertz_field_is_fine_enough():
    """The Hertz methods' field (HERTZ_CELLS across b): axis stresses within 0.1 % of p0."""
    h = hertz_exact(*curvatures_from_radii(0.46, 0.3), 1e5, combined_modulus(STEEL, STEEL))
    from tcontact.results import ContactResult, PatchSummary

    summary = PatchSummary(h.normal_force, h.approach, h.p_max, h.area, h.semi_axis_x, h.semi_axis_y, (0.0, 0.0))
    field = hertz_field(ContactResult("hertz", summary), HERTZ_CELLS)
    z = np.linspace(0.05, 2.0, 40) * h.semi_axis_y
    prof = depth_profile(field, z, STEEL.poisson_ratio)
    ref = hertz_axis_stress(z, h.semi_axis_x, h.semi_axis_y, h.p_max, STEEL.poisson_ratio)
    assert np.abs(prof.von_mises - _vm(ref)).max() < 1e-3 * h.p_max


def test_solve_subsurface_json_matches_hertz_axis_maximum(capsys, taichi_cpu):
    """Grid and Hertz rows carry the columns; the von Mises maximum and its depth agree with
    the closed-form Hertz axis maximum (ν = 0.277) to 1 % and one depth step."""
    rc = main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz,grid",
               "--subsurface", "--depth", "1:5:0.1mm", "--json"])  # fmt: skip
    assert rc == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    h = hertz_exact(*curvatures_from_radii(0.46, 0.3), 1e5, combined_modulus(STEEL, STEEL))
    a, b, p0, nu = h.semi_axis_x, h.semi_axis_y, h.p_max, STEEL.poisson_ratio
    r = minimize_scalar(lambda t: -_vm(hertz_axis_stress(t * b, a, b, p0, nu)), bounds=(0.1, 2.0), method="bounded")
    vm_max, z_max = -r.fun / 1e6, r.x * b * 1e3
    for row in rows:
        assert all(row[k] is not None for k in KEYS)
        assert row["von_mises_max_MPa"] == pytest.approx(vm_max, rel=1e-2)
        assert abs(row["von_mises_depth_mm"] - z_max) <= 0.1 + 1e-9
        assert row["tresca_max_MPa"] >= row["von_mises_max_MPa"]  # Tresca ≥ von Mises always
        assert 0.0 < row["tau_orth_max_MPa"] < row["tresca_max_MPa"] / 2


def test_depth_without_subsurface_is_refused(capsys):
    assert main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--depth", "1mm"]) == 2
    assert "--depth needs --subsurface" in capsys.readouterr().err


def test_too_shallow_depths_warn(capsys, taichi_cpu):
    with pytest.warns(RuntimeWarning, match="extend --depth"):
        rc = main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz",
                   "--subsurface", "--depth", "0:1:0.5mm"])  # fmt: skip
    assert rc == 0
    assert "σ_vM max [MPa]" in capsys.readouterr().out


def test_bad_depth_is_invalid_input(capsys):
    rc = main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz",
               "--subsurface", "--depth", "-1mm"])  # fmt: skip
    assert rc == 3
