"""Studies: definitions and their validation, hashed cases, the crash-safe store, resuming,
failing cases, the local pool against this process, the ``tcontact sweep`` command."""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from tcontact.errors import InvalidInputError
from tcontact.files import FileWriteError
from tcontact.normal.hertz import hertz_exact
from tcontact.sweep import Case, GridSpec, StudyStore, run_case, run_study, study_from_mapping
from tcontact.sweep.store import atomic_write_bytes
from tcontact.sweep.study import load_study

#: Columns that legitimately differ between two runs of the same case.
RUN_DEPENDENT = {"worker", "case_wall_s", "solver_wall_s"}


def numbers(table) -> list[dict]:
    """Rows without the run-dependent columns, sorted by case and patch."""
    rows = [{k: v for k, v in r.items() if k not in RUN_DEPENDENT} for r in table.to_pylist()]
    return sorted(rows, key=lambda r: (r["case_id"], r["patch"]))


def quad_study(**over):
    data = {
        "name": "quadratic",
        "sweep": {"method": "hertz,grid", "load": "60kN,100kN", "rx": "300:500:100", "ry": "300"},
        "grid": {"cells": 40},
        "output": {"plots": False},  # plots are checked by the CLI test
    }
    for section, values in over.items():
        data[section] = {**data.get(section, {}), **values} if isinstance(values, dict) else values
    return study_from_mapping(data)


# --- definitions -----------------------------------------------------------------------------


def test_study_ranges_are_exact_decimal_steps():
    """The study reads its ranges with tcontact.units.parse_values: exact decimal steps."""
    study = study_from_mapping({"sweep": {"load": ["60kN", "1e5N,120000"], "shift": "-1:1:0.1"}})
    # -1:1:0.1 mm in decimal arithmetic: 21 shifts, -0.4 mm exactly (not -0.3999999999999999).
    assert len(study.shifts) == 21 and study.shifts[0] == -0.001 and study.shifts[-1] == 0.001
    assert -0.0004 in study.shifts and 0.0 in study.shifts
    assert study.loads == (60e3, 100e3, 120e3)
    study = study_from_mapping({"sweep": {"load": 1e5, "rx": [300, "400:500:100"], "ry": 300}})
    assert study.rx == (0.3, 0.4, 0.5)


@pytest.mark.parametrize(
    "text, fragment",
    [("1:0:0.5", "STOP >= START"), ("0:1:0", "step > 0"), ("0:1", "START:STOP:STEP"),
     ("1,1", "repeated"), ("5furlong", "unit"), ("0:1e9:1e-9", "more than")],
)
def test_bad_values_name_the_rule(text, fragment):
    with pytest.raises(InvalidInputError, match=fragment):
        study_from_mapping({"sweep": {"load": "1kN", "shift": text}})


def test_strip_count_is_a_case_input_of_the_strip_methods_only():
    study = study_from_mapping({"sweep": {"load": "1kN", "rx": 300, "ry": 300, "method": "hertz,strip,kp"},
                                "strip": {"strips": 11}})
    by = {c.method: c for c in study.cases()}
    assert by["strip"].strips == 11 and by["kp"].strips == 11
    plain = {m: Case(method=m, load=1e3, rx=0.3, ry=0.3) for m in ("hertz", "strip")}
    assert by["hertz"].case_id == plain["hertz"].case_id  # Hertz has no strips
    assert by["strip"].case_id != plain["strip"].case_id
    # The count reaches the method: the stored row says 11 strips, the default says 31.
    assert run_case(by["strip"]).rows[0]["strips"] == 11
    assert run_case(plain["strip"]).rows[0]["strips"] == 31
    with pytest.raises(InvalidInputError, match="strips"):
        study_from_mapping({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "strip": {"strips": 2}})


@pytest.mark.parametrize(
    "data, fragment",
    [
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300, "shfit": 1}}, "'shfit'"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "grdi": {}}, "'grdi'"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "grid": {"cels": 3}}, "'cels'"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "material": {"poisson": 0.6}}, "Poisson"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "grid": {"cells": 0}}, "cells"),
        ({"sweep": {"load": "-1kN", "rx": 300, "ry": 300}}, "> 0"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300, "method": "grid,nope"}}, "unknown method 'nope'"),
        ({"sweep": {"load": "1kN", "rx": 300}}, "both rx and ry"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300, "shift": 0}}, "either"),
        ({"sweep": {"load": "1kN", "shift": 0}, "installation": {"tilt": 1}}, "'tilt'"),
        ({"sweep": {"load": "1kN", "rx": 300, "ry": 300}, "output": {"csv": "yes"}}, "true or false"),
    ],
)
def test_study_rejects_unknown_keys_and_bad_values(data, fragment):
    with pytest.raises(InvalidInputError, match=fragment):
        study_from_mapping(data)


def test_study_file_with_overrides(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(
        'name = "file"\n[sweep]\nmethod = ["hertz"]\nload = ["60kN", "100kN"]\nrx = "300:400:100"\nry = 300\n'
        "[grid]\ncells = 32\n"
    )
    study = load_study(path, {"sweep": {"load": "80kN"}, "grid": {"tolerance": "1e-6"}})
    assert study.loads == (80e3,) and study.rx == (0.3, 0.4) and study.grid.cells == 32
    assert study.grid.tolerance == 1e-6
    assert [c.rx for c in study.cases()] == [0.3, 0.4]
    path.write_text("[sweep]\nload = 1\nrx = 1\nry = 1\nextra = 2\n")
    with pytest.raises(InvalidInputError, match="'extra'"):
        load_study(path)


def test_case_id_is_a_hash_of_every_input():
    base = Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=40))
    same = Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=40))
    assert base.case_id == same.case_id
    others = [
        Case(method="hertz", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=40)),
        Case(method="grid", load=1e5 + 1e-6, rx=0.3, ry=0.3, grid=GridSpec(cells=40)),
        Case(method="grid", load=1e5, rx=0.3, ry=0.31, grid=GridSpec(cells=40)),
        Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=41)),
        Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=40, tolerance=1e-7)),
    ]
    assert len({base.case_id, *(c.case_id for c in others)}) == 1 + len(others)


# --- one case --------------------------------------------------------------------------------


def test_run_case_grid_matches_hertz_and_stores_the_field(e_star):
    case = Case(method="grid", load=1e5, rx=0.46, ry=0.3, grid=GridSpec(cells=64))
    res = run_case(case)
    (row,) = res.rows
    exact = hertz_exact(0.5 / 0.46, 0.5 / 0.3, 1e5, e_star)
    assert row["status"] == "ok" and row["error"] is None
    assert row["p_max_MPa"] == pytest.approx(exact.p_max / 1e6, rel=0.01)
    assert row["area_mm2"] == pytest.approx(exact.area * 1e6, rel=0.03)
    assert row["normal_force_N"] == pytest.approx(1e5, rel=1e-9)
    p = res.fields["p0_pressure_MPa"]
    assert p.shape == (res.fields["p0_y_mm"].size, res.fields["p0_x_mm"].size)
    # The stored field carries the load: Σ p dA = Q.
    dx = np.diff(res.fields["p0_x_mm"])[0]
    dy = np.diff(res.fields["p0_y_mm"])[0]
    assert p.sum() * dx * dy == pytest.approx(1e5, rel=1e-9)


def test_study_columns_are_the_result_record_keys():
    """Every key of result_record is a study column (pairs split into x and y), nothing else."""
    from tcontact.casework.cases import solve_case
    from tcontact.casework.columns import RESULT_ROW_COLUMNS
    from tcontact.results import RECORD_FIELDS, result_record

    res = run_case(Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=32)))
    record = result_record(solve_case(Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=32)))[0][0])
    assert list(record) == [k for k, _ in RECORD_FIELDS]
    (row,) = res.rows
    names = [n for n, _ in RESULT_ROW_COLUMNS]
    assert {"centroid_x_mm", "centroid_y_mm", "cells_x", "cells_y", "solver_wall_s"} <= set(names)
    assert set(names) <= set(row)
    assert (row["cells_x"], row["cells_y"]) == tuple(record["cells"])
    from tcontact.sweep.store import rows_table

    assert set(rows_table([row]).column_names) >= set(names)


def test_rows_table_is_pyarrows_table_of_the_same_columns_and_imports_no_pandas(tmp_path):
    """rows_table (pyarrow's JSON reader) against pyarrow's own conversion of the same columns.

    The rows hold every kind of value a case writes: numpy scalars, None, a NaN (stored as
    null, as a case file stores it), booleans, an integral float in an integer column, missing
    keys (null) and an unknown key (dropped).
    """
    import pyarrow as pa

    from tcontact.casework.columns import COLUMN_NAMES, COLUMNS
    from tcontact.sweep.store import rows_table

    res = run_case(Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=32)))
    (row,) = res.rows
    odd = {"case_id": "x", "method": "hertz", "status": "ok", "p_max_MPa": np.float64(math.nan),
           "iterations": np.int64(7), "patch": np.float64(1.0), "converged": np.bool_(True), "no_such_column": 1.0}
    table = rows_table([row, odd])
    plain = [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()} for r in (row, odd)]
    expected = pa.Table.from_pydict(
        {name: [np.asarray(r.get(name)).item() if r.get(name) is not None else None for r in plain] for name in COLUMN_NAMES},
        schema=pa.schema([(name, getattr(pa, kind)()) for name, kind in COLUMNS]),
    )
    assert table.equals(expected)
    assert table.column("p_max_MPa")[1].as_py() is None and table.column("iterations")[1].as_py() == 7
    assert table.column("patch")[1].as_py() == 1  # an integral float in an integer column
    assert rows_table([]).num_rows == 0 and rows_table([]).schema == expected.schema
    # In a fresh interpreter (where pandas is installed: the bench extra brings it).
    code = "import sys; from tcontact.sweep.store import rows_table; rows_table([{'case_id': 'a'}]); print('pandas' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip() == "False"


def test_a_failing_case_is_recorded_not_raised():
    unconverged = run_case(Case(method="grid", load=1e5, rx=0.3, ry=0.3, grid=GridSpec(cells=40, max_iterations=2)))
    (row,) = unconverged.rows
    # The solver's message names the iteration limit it stopped at (GridSpec max_iterations=2).
    assert row["status"] == "not_converged" and "after 2 iterations" in row["error"] and "limit 2" in row["error"]
    assert row["iterations"] == 2 and row["converged"] is False
    unknown = run_case(Case(method="no-such-method", load=1e5, rx=0.3, ry=0.3))
    assert unknown.rows[0]["status"] == "invalid" and "no-such-method" in unknown.rows[0]["error"]
    assert unknown.rows[0].get("p_max_MPa") is None


# --- the store -------------------------------------------------------------------------------


def test_atomic_write_never_leaves_a_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "cases" / "abc.json"
    old = b'[{"case_id": "abc", "method": "hertz", "status": "ok"}]'
    atomic_write_bytes(target, old)

    def crash(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(FileWriteError, match="abc.json: No space left on device"):
        atomic_write_bytes(target, b"new content")
    monkeypatch.undo()
    assert target.read_bytes() == old
    assert sorted(p.name for p in target.parent.iterdir()) == ["abc.json"]
    # A leftover temporary file (a crash between write and rename) is not a result.
    (target.parent / ".tmp-xyz.json").write_bytes(b"half")
    assert StudyStore(tmp_path).done_ids() == {"abc"}


def test_a_group_of_cases_flushes_its_fields_before_any_rows_exist(tmp_path, monkeypatch):
    """The store's power-cut rule (tcontact.sweep.store): rows on the disk never without their fields.

    Every flush is recorded with what exists at that moment: the fields of a group are flushed
    before any row file of the group is written, and every row file has been passed to a flush
    once the run of the store ends.
    """
    from tcontact.casework.cases import CaseResult
    from tcontact.sweep import store as store_module

    flushes = []

    def record(paths):
        paths = [Path(x) for x in paths]
        flushes.append((paths, sorted(q.name for q in (tmp_path / "cases").glob("*.json"))))

    monkeypatch.setattr(store_module, "flush_written", record)
    field = {"p0_pressure_MPa": np.ones((2, 3))}
    group = [CaseResult(f"case{i}", [{"case_id": f"case{i}", "method": "grid", "status": "ok"}], field) for i in range(3)]
    with StudyStore(tmp_path).run({"name": "t"}) as store:
        store.write_cases(group)
        (fields_flushed, rows_then), *rest = flushes
        assert sorted(q.name for q in fields_flushed) == ["case0.npz", "case1.npz", "case2.npz"]
        assert rows_then == []  # no row file existed when the fields were flushed
        store.write_cases([CaseResult("case3", [{"case_id": "case3", "method": "hertz", "status": "ok"}], {})])
    flushed = {q.name for paths, _ in flushes for q in paths}
    assert {f"case{i}.json" for i in range(4)} <= flushed
    assert StudyStore(tmp_path).done_ids() == {f"case{i}" for i in range(4)}


def test_flush_written_names_a_path_it_cannot_reach(tmp_path, monkeypatch):
    from tcontact import files
    from tcontact.files import flush_written

    monkeypatch.setattr(files, "DURABLE", True)  # whatever TCONTACT_SWEEP_FSYNC says here

    written = atomic_write_bytes(tmp_path / "a.json", b"[]", durable=False)
    flush_written([written])  # a real file: no error
    with pytest.raises(FileWriteError, match="no-such-folder"):
        flush_written([tmp_path / "no-such-folder" / "b.json"])


def test_resume_computes_only_missing_cases_and_failures_do_not_stop(tmp_path):
    small = quad_study(sweep={"rx": "300"})
    full = quad_study(grid={"max_iterations": 3})  # grid cases stop unconverged
    first = run_study(small, tmp_path, executor="inline", progress=False)
    assert first.complete and len(first.computed) == 4 and not first.failed
    first_files = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "cases").iterdir()}

    seen = []
    # Same cases as `small` only where the grid settings match: hertz cases of rx=300 are shared.
    # Another study into the same folder must say so (overwrite); its stored cases are reused.
    with pytest.warns(UserWarning, match="results.previous.parquet"):
        second = run_study(full, tmp_path, executor="inline", progress=False, overwrite=True,
                           on_case=lambda r: seen.append(r.case_id))
    shared = {c.case_id for c in small.cases()} & {c.case_id for c in full.cases()}
    assert len(shared) == 2  # hertz at 60 and 100 kN (independent of grid settings)
    assert second.skipped == 2 and len(second.computed) == len(full.cases()) - 2
    assert set(seen).isdisjoint(shared) and len(seen) == len(set(seen))
    for name in (f"{cid}.json" for cid in shared):
        assert (tmp_path / "cases" / name).stat().st_mtime_ns == first_files[name]
    table = pq.read_table(tmp_path / "results.parquet")
    assert table.num_rows == len(full.cases())
    statuses = {(r["method"], r["status"]) for r in table.to_pylist()}
    assert statuses == {("hertz", "ok"), ("grid", "not_converged")}
    assert len(second.failed) == 6
    third = run_study(full, tmp_path, executor="inline", progress=False)
    assert third.computed == [] and third.skipped == len(full.cases())
    # A resumed study reports the failed cases it holds, not only those it computed.
    assert third.failed == [] and sorted(third.failed_stored) == sorted(second.failed)


def test_cli_resumed_study_exits_5_for_the_failed_cases_it_holds(tmp_path, capsys):
    from tcontact.cli import main

    args = ["sweep", "--rx", "300", "--ry", "300", "--load", "100kN", "--method", "hertz,grid", "--cells", "32",
            "--max-iter", "3", "--out", str(tmp_path), "--inline", "--quiet", "--no-plots"]
    assert main(args) == 5
    assert "1 stored cases failed (1 of them computed by this run)" in capsys.readouterr().err
    assert main(args) == 5
    assert "1 stored cases failed (0 of them computed by this run)" in capsys.readouterr().err


def test_python_floor_and_toml_reader_agree():
    """study files are read with tomllib (Python >= 3.11) or tomli: pyproject says which."""
    from tcontact.sweep.study import tomllib  # tomllib or tomli, as the package reads study files

    project = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())["project"]
    floor = project["requires-python"]
    if floor.startswith(">=3.1") and int(floor[len(">=3."):]) >= 11:
        return
    assert any(d.replace(" ", "").startswith("tomli") and "python_version<'3.11'" in d.replace(" ", "")
               for d in project["dependencies"]), project["dependencies"]


def test_local_pool_gives_the_numbers_of_this_process(tmp_path):
    study = quad_study()
    inline = run_study(study, tmp_path / "inline", executor="inline", progress=False)
    pool = run_study(study, tmp_path / "pool", executor="local", processes=2, chunk=2, progress=False)
    assert pool.executor.startswith("local pool, 2")
    assert numbers(pool.table) == numbers(inline.table)
    workers = {r["worker"] for r in pool.table.to_pylist()}
    assert os.getpid() not in {int(w.split(":")[1]) for w in workers}
    for cid in {r["case_id"] for r in pool.table.to_pylist() if r["method"] == "grid"}:
        a = StudyStore(tmp_path / "inline").read_fields(cid)
        b = StudyStore(tmp_path / "pool").read_fields(cid)
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


# --- the command -----------------------------------------------------------------------------


def run_cli(*args, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "tcontact.cli", "sweep", *args],
        capture_output=True, text=True, timeout=timeout,
    )


def test_cli_sweep_writes_tables_fields_and_plots(tmp_path, capsys):
    out = tmp_path / "study"
    proc = run_cli("--rx", "300:500:100", "--ry", "300", "--load", "60kN,100kN", "--method", "hertz,grid",
                   "--cells", "40", "--out", str(out), "--csv", "--inline", "--quiet",
                   "--rrd", str(tmp_path / "study.rrd"))
    assert proc.returncode == 0, proc.stderr
    import rerun as rr

    schema = rr.chunk.RrdReader(str(tmp_path / "study.rrd")).store().schema()
    timelines = {str(c) for c in schema.index_columns()}
    # The recording runs along r_x (µm); the load makes the groups (tcontact.sweep.recording).
    assert any("rx_um" in t for t in timelines) and not any("load_N" in t for t in timelines)
    entities = set(schema.entity_paths())
    assert {"/study/p_max_MPa/grid/60kN", "/study/p_max_MPa/hertz/100kN"} <= entities
    assert "12/12 cases stored" in proc.stderr
    table = pq.read_table(out / "results.parquet")
    assert table.num_rows == 12
    csv_lines = (out / "results.csv").read_text().strip().splitlines()
    assert len(csv_lines) == 13 and "p_max_MPa" in csv_lines[0]
    assert len(list((out / "fields").glob("*.npz"))) == 6  # the grid cases
    plots = {p.name for p in (out / "plots").glob("*.png")}
    # x axis rx; one Figs. 18-21 figure and one gallery of the grid per load, diagnostics apart.
    assert {"axes_pmax_60kN.png", "axes_pmax_100kN.png", "patches_grid_60kN.png", "area_force.png",
            "diagnostics.png"} <= plots
    # Hertz p_max grows with the load as Q^(1/3) for every rx.
    rows = [r for r in table.to_pylist() if r["method"] == "hertz"]
    for rx in (300.0, 400.0, 500.0):
        p60, p100 = (next(r["p_max_MPa"] for r in rows if r["rx_mm"] == rx and r["load_N"] == q)
                     for q in (60e3, 100e3))
        assert p100 / p60 == pytest.approx((100 / 60) ** (1 / 3), rel=1e-9)
    from tcontact.cli import main

    assert main(["sweep", "--rx", "300:500:100", "--ry", "300", "--load", "60kN,100kN", "--method",
                 "hertz,grid", "--cells", "40", "--out", str(out), "--inline", "--quiet"]) == 0
    assert "12 already there, 0 computed" in capsys.readouterr().err


@pytest.mark.parametrize(
    "option, value, changed",
    [("--shift", "-1:1:1", lambda s: s.shifts == (-0.001, 0.0, 0.001)),
     ("--load", "60kN", lambda s: s.loads == (60e3,)),
     ("--method", "hertz,kp", lambda s: s.methods == ("hertz", "kp")),
     ("--wheel", str(Path(__file__).parent / "data" / "MBench_S1002_v3.prw"),
      lambda s: s.wheels[0].endswith("MBench_S1002_v3.prw")),
     ("--rail", "60E2", lambda s: s.rails == ("60E2",)),
     ("--name", "mine", lambda s: s.name == "mine"),
     ("--inclination", "1/20", lambda s: dict(s.installation).get("inclination") == 0.05),
     ("--young", "2e5MPa", lambda s: s.material.young_modulus == 2e11),
     ("--poisson", "0.3", lambda s: s.material.poisson_ratio == 0.3),
     ("--cells", "64", lambda s: s.grid.cells == 64),
     ("--cell", "0.1mm", lambda s: s.grid.cell == pytest.approx(1e-4)),
     ("--tol", "1e-6", lambda s: s.grid.tolerance == 1e-6),
     ("--max-iter", "50", lambda s: s.grid.max_iterations == 50),
     ("--strips", "21", lambda s: s.strips == 21 and {c.strips for c in s.cases()} == {21}),
     ("--csv", None, lambda s: s.csv),
     ("--no-plots", None, lambda s: not s.plots)],
)
def test_every_study_option_reaches_the_study(tmp_path, option, value, changed):
    """Each documented study option of `tcontact sweep` changes the study it runs."""
    from tcontact.cli import build_parser
    from tcontact.cli.sweep import _study

    base = ["sweep", "--out", str(tmp_path), "--shift", "0", "--load", "100kN", "--method", "grid"]
    argv = base + ([option] if value is None else [f"{option}={value}"])
    if option in ("--shift", "--load", "--method"):
        argv = [a for i, a in enumerate(argv) if not (a == option or (i and argv[i - 1] == option))]
        argv += [f"{option}={value}"]
    study = _study(build_parser().parse_args(argv))
    assert changed(study)
    assert not changed(_study(build_parser().parse_args(base)))


def test_plots_option_overrides_the_study_file(tmp_path):
    from tcontact.cli import build_parser
    from tcontact.cli.sweep import _study

    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nload = "100kN"\nrx = 300\nry = 300\n[output]\nplots = false\n')
    assert not _study(build_parser().parse_args(["sweep", str(path), "--out", str(tmp_path)])).plots
    assert _study(build_parser().parse_args(["sweep", str(path), "--out", str(tmp_path), "--plots"])).plots
    with pytest.raises(SystemExit):  # --plots with --no-plots: a usage error (exit 2)
        build_parser().parse_args(["sweep", "--out", str(tmp_path), "--plots", "--no-plots"])


def test_cli_rejects_bad_input_before_anything_runs(tmp_path):
    study = tmp_path / "s.toml"
    study.write_text('[sweep]\nload = "100kN"\nrx = 300\nry = 300\n[grid]\ncells = 40\ntolerence = 1e-6\n')
    out = tmp_path / "never"
    proc = run_cli(str(study), "--out", str(out), "--inline")
    assert proc.returncode == 3 and "'tolerence'" in proc.stderr
    proc = run_cli("--rx", "300", "--ry", "300", "--load", "100kN", "--shift", "0", "--out", str(out))
    assert proc.returncode == 3
    proc = run_cli("--rx", "300", "--ry", "0:1:-1", "--load", "100kN", "--out", str(out))
    assert proc.returncode == 3 and "step > 0" in proc.stderr
    assert not out.exists()


def test_ctrl_c_stops_cleanly_and_the_rerun_completes(tmp_path, capsys):
    """Ctrl-C on a running local-pool study: exit 130, only whole cases stored, resume finishes.

    SIGINT goes to the whole process group, as a terminal's Ctrl-C does (the pool workers
    get it too and must leave the stopping to the driver)."""
    out = tmp_path / "study"
    args = ["--rx", "300:540:10", "--ry", "300", "--load", "100kN", "--method", "grid", "--cells", "80",
            "--out", str(out), "--processes", "2", "--chunk", "1", "--quiet", "--no-plots"]
    proc = subprocess.Popen([sys.executable, "-m", "tcontact.cli", "sweep", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    cases_dir = out / "cases"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if cases_dir.is_dir() and len(StudyStore(out).done_ids()) >= 3:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert "Traceback" not in err, err
    assert proc.returncode == 130, err
    stored = sorted(StudyStore(out).done_ids())
    assert 3 <= len(stored) < 25
    assert not [p for p in out.rglob(".tmp-*")]
    assert sorted(pq.read_table(out / "results.parquet").column("case_id").to_pylist()) == stored
    from tcontact.cli import main

    assert main(["sweep", *args[:-6], "--inline", "--quiet", "--no-plots"]) == 0
    assert f"{len(stored)} already there, {25 - len(stored)} computed" in capsys.readouterr().err
    assert pq.read_table(out / "results.parquet").num_rows == 25


def test_paper_study_wheel_rail_rows(tmp_path):
    """S1002/UIC60 through the study path: tread contact at 0 and −10 mm, flange at +10 mm."""
    from tcontact.sweep import run_paper_study

    report = run_paper_study(tmp_path, shifts="-10:10:10", loads=("100kN",), methods=("hertz",),
                             executor="inline", progress=False)
    assert report.complete and not report.failed
    rows = {(r["shift_mm"], r["patch"]): r for r in report.table.to_pylist()}
    assert {k[0] for k in rows} == {-10.0, 0.0, 10.0}
    tread, flange = rows[(0.0, 0)], rows[(10.0, 0)]
    assert tread["wheel"] == "S1002" and tread["rail"] == "UIC60" and tread["kind"] == "wheel_rail"
    assert abs(tread["contact_angle_deg"]) < 5 and abs(rows[(-10.0, 0)]["contact_angle_deg"]) < 5
    assert flange["contact_angle_deg"] > 45 and flange["p_max_MPa"] > 2 * tread["p_max_MPa"]
    for shift in (-10.0, 0.0, 10.0):
        # The patches' normal forces carry the wheel load vertically (1e-4 split tolerance).
        assert rows[(shift, 0)]["vertical_force_N"] == pytest.approx(1e5, rel=1e-3)
    assert (tmp_path / "results.csv").is_file() and (tmp_path / "plots" / "axes_pmax.png").is_file()


def test_grouping_puts_iterative_cases_first_one_per_task():
    from tcontact.sweep import chunk_cases

    study = quad_study(sweep={"rx": "300:700:10", "load": "100kN"})  # 41 hertz + 41 grid cases
    chunks = chunk_cases(study.cases(), workers=2)
    grid_chunks = [c for c in chunks if c[0].method == "grid"]
    assert chunks[: len(grid_chunks)] == grid_chunks and all(len(c) == 1 for c in grid_chunks)
    hertz_chunks = chunks[len(grid_chunks):]
    assert {c.method for ch in hertz_chunks for c in ch} == {"hertz"} and 1 < len(hertz_chunks[0]) <= 8
    assert sorted(c.case_id for ch in chunks for c in ch) == sorted(c.case_id for c in study.cases())
    assert [len(c) for c in chunk_cases(study.cases(), 2, chunk=5)] == [5] * 16 + [2]


def _pool_children() -> list[int]:
    """Pids of this process's local pool workers (forked by the forkserver or spawned: either
    way multiprocessing's children of this process)."""
    return [p.pid for p in multiprocessing.active_children()]


def test_a_killed_pool_process_loses_no_case(tmp_path):
    """SIGKILL a local pool worker mid-study: a fresh pool reruns what it took down."""
    study = quad_study(sweep={"method": "grid", "rx": "300:540:10", "load": "100kN"}, grid={"cells": 80})
    killed: list[int] = []

    def kill_one(result):
        if not killed and len(stored) >= 2:
            victims = _pool_children()
            if victims:
                os.kill(victims[0], signal.SIGKILL)
                killed.append(victims[0])
        stored.append(result.case_id)

    stored: list[str] = []
    report = run_study(study, tmp_path, executor="local", processes=2, progress=False, on_case=kill_one)
    assert killed, "no pool worker was found to kill"
    assert report.retries >= 1 and report.lost == 0 and report.complete and not report.failed
    assert sorted(report.table.column("case_id").to_pylist()) == sorted(c.case_id for c in study.cases())


class _InterruptInFinalizer:
    """Sends SIGINT to this process from ``__del__``: the handler's KeyboardInterrupt is raised
    inside the finalizer, where Python prints and drops it (as in a ZipFile's ``__del__``)."""

    def __del__(self):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(100_000):  # the handler runs here, between bytecodes of the finalizer
            pass


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_ctrl_c_lost_in_a_finalizer_still_stops_the_study(tmp_path):
    seen = []

    def on_case(result):
        seen.append(result.case_id)
        if len(seen) == 2:
            _InterruptInFinalizer()  # dropped at once: its __del__ runs here

    study = quad_study()
    report = run_study(study, tmp_path, executor="inline", progress=False, on_case=on_case)
    # Stopped at the next result, as if the KeyboardInterrupt had not been lost.
    assert report.interrupted and len(seen) == 2 < len(study.cases())
    assert sorted(p.stem for p in (tmp_path / "cases").iterdir()) == sorted(seen)
