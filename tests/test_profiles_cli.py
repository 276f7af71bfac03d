"""Profile options on the command line, the study tables, and ``tcontact profiles``."""

import shutil
import warnings
from pathlib import Path

import pytest
from worn_profiles import worn_points, write_csv, write_miniprof

from tcontact.cli import main
from tcontact.sweep.study import study_from_mapping

MM = 1e-3


@pytest.fixture(scope="module")
def worn(tmp_path_factory):
    d = tmp_path_factory.mktemp("worn_cli")
    write_miniprof(d / "worn.whl", *worn_points("wheel", 3e-6, seed=1))
    write_csv(d / "rail.csv", *worn_points("rail", 3e-6, seed=2))
    return d


def test_builtin_refuses_reader_options(capsys):
    assert main(["geometry", "--wheel", "s1002", "--rail", "uic60", "--wheel-smoothing", "1"]) == 3
    assert "--wheel-smoothing: the built-in profile 's1002' is exact" in capsys.readouterr().err


def test_unit_option_on_a_miniprof_file_is_refused(worn, capsys):
    assert main(["geometry", "--wheel", str(worn / "worn.whl"), "--rail", "uic60", "--wheel-unit", "cm"]) == 3
    assert "--wheel-unit applies to CSV files only" in capsys.readouterr().err


def test_inclined_rail_file_needs_its_inclination(capsys):
    from pathlib import Path

    prr = str(Path(__file__).parent / "data" / "MBench_UIC60_v3.prr")
    assert main(["geometry", "--wheel", "s1002", "--rail", prr]) == 3
    assert "--rail-file-inclination 1/40" in capsys.readouterr().err
    assert main(["geometry", "--wheel", "s1002", "--rail", prr, "--rail-file-inclination", "1/40"]) == 0


def test_solve_flags_hertz_on_untrusted_curvature(worn, capsys):
    args = ["solve", "--wheel", str(worn / "worn.whl"), "--rail", str(worn / "rail.csv"), "--shift", "2",
            "--load", "80kN", "--method", "hertz"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(args) == 0
    out = capsys.readouterr().out
    assert "radii ok" in out and "False" in out
    messages = [str(w.message) for w in caught]
    assert any("hertz: contact point 0" in m and "not trustworthy" in m and "--wheel-curvature-length" in m
               for m in messages)


def test_profiles_command_on_a_measured_pair(worn, tmp_path, capsys):
    png, rrd = tmp_path / "pair.png", tmp_path / "pair.rrd"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(["profiles", "--wheel", str(worn / "worn.whl"), "--rail", str(worn / "rail.csv"),
                     "--shift=-3:3:1", "--png", str(png), "--rrd", str(rrd)])
    assert code == 0
    out = capsys.readouterr().out
    # The default smoothing of a noisy file is adaptive, within its 0.5–3 mm bounds.
    head = out.split("worn.whl: 1296 points, noise 3 µm, smoothing adaptive ")[1]
    lo, hi = (float(v) for v in head.split(" mm")[0].split("–"))
    assert 0.5 <= lo < hi <= 3.0
    # The rail's R300/R80 joint at 10.5 mm is reported as kept out of the smoothing.
    assert "curvature jumps kept at y = " in out and "10." in out.split("curvature jumps kept at y = ")[-1][:40]
    assert "equivalent conicity at 3 mm:" in out and "Δr(y) [mm]" in out
    assert png.stat().st_size > 10_000 and rrd.stat().st_size > 1_000


def test_profiles_command_refuses_conicity_without_the_range(capsys):
    assert main(["profiles", "--wheel", "s1002", "--rail", "uic60", "--shift", "0,1"]) == 0
    assert "equivalent conicity: needs Δr over ±3 mm" in capsys.readouterr().out


def test_study_profile_tables(tmp_path):
    # The files must exist: a study reads every profile before its first case.
    root = Path(__file__).resolve().parents[1]
    shutil.copy(root / "docs" / "data" / "worn_s1002.whl", tmp_path / "worn.whl")
    shutil.copy(root / "tests" / "data" / "uic60.csv", tmp_path / "rail.csv")
    base = {"sweep": {"shift": "0", "load": "80kN", "wheel": "worn.whl", "rail": "rail.csv"}}
    study = study_from_mapping({**base, "wheel_profile": {"smoothing": "0.5", "crop": "-60:55"},
                                "rail_profile": {"file_inclination": "0"}}, tmp_path)
    options = dict(study.cases()[0].profile_options)
    assert dict(options["wheel"]) == {"smoothing": 0.5 * MM, "crop": (-60 * MM, 55 * MM)}
    assert dict(options["rail"]) == {"file_inclination": 0.0}
    with pytest.raises(Exception, match=r"\[wheel_profile\]: unknown key\(s\) smooth"):
        study_from_mapping({**base, "wheel_profile": {"smooth": 1}}, tmp_path)
    with pytest.raises(Exception, match=r"\[wheel_profile\] file_inclination: applies to rail profiles only"):
        study_from_mapping({**base, "wheel_profile": {"file_inclination": "1/40"}}, tmp_path)


def test_separate_wheel_and_rail_materials(capsys):
    import json

    from tcontact.materials import Material, combined_modulus

    # Halving the rail's E: 1/E* = (1 − ν²)(1/E + 2/E), so E* falls to 2/3 and the Hertz
    # p_max ∝ E*^(2/3) (Hertz, fixed load and radii) by the factor (2/3)^(2/3).
    base = ["hertz", "--rx", "300", "--ry", "300", "--load", "100kN", "--json"]
    assert main(base) == 0
    p_same = json.loads(capsys.readouterr().out.splitlines()[0])["p_max_MPa"]
    assert main(base + ["--rail-young", "1.05e5"]) == 0
    p_soft = json.loads(capsys.readouterr().out.splitlines()[0])["p_max_MPa"]
    assert p_soft / p_same == pytest.approx((2 / 3) ** (2 / 3), rel=1e-9)
    assert main(base + ["--wheel-poisson", "x"]) == 3
    assert "cannot read --wheel-poisson 'x'" in capsys.readouterr().err
    # In a study: [material] rail_young / rail_poisson.
    study = study_from_mapping({"sweep": {"rx": "300", "ry": "300", "load": "100kN"},
                                "material": {"young": "2.1e5", "rail_young": "1.05e5", "rail_poisson": 0.3}})
    case = study.cases()[0]
    expected = combined_modulus(Material(2.1e11, 0.277), Material(1.05e11, 0.3))
    assert case.e_star == pytest.approx(expected, rel=1e-12)
    same = study_from_mapping({"sweep": {"rx": "300", "ry": "300", "load": "100kN"}}).cases()[0]
    assert same.rail_material is None and "rail_material" not in same.inputs()


def test_sweep_prints_a_flag_for_untrusted_curvature_rows(capsys):
    from tcontact.cli.sweep import print_curvature_flags
    from tcontact.sweep.store import rows_table

    rows = [{"method": "hertz", "curvature_trusted": False}, {"method": "grid", "curvature_trusted": False},
            {"method": "kp", "curvature_trusted": True}, {"method": "hertz", "curvature_trusted": None}]
    print_curvature_flags(rows_table(rows))
    # Only the curvature-based row counts: grid uses the gap itself.
    assert "FLAGGED: 1 row(s) (hertz) rest on a profile curvature that is not trustworthy" in capsys.readouterr().err
