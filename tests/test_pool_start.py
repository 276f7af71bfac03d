"""A local pool's start: what a worker imports, how it starts, and that it gives the same results.

A study's worker runs cases only, so its entry points (:mod:`tcontact.casework.worker`, the
pool initializer, and :func:`tcontact.casework.cases.run_cases`, the task) must not import
the driver's side: the plots (matplotlib), the recording (rerun), the CLI, the report or the
study package itself. Checked in a fresh interpreter, as a spawned worker or the forkserver
starts (issue 17: each of those imports cost every worker time before its first case).
"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import numpy as np
import pytest

from tcontact import local_pool
from tcontact.sweep import StudyStore, execute, run_study, study_from_mapping

DRIVER_SIDE = ("matplotlib", "rerun", "tcontact.sweep", "tcontact.cli", "tcontact.viz", "pyarrow", "rich")
#: Not the driver's, but heavy and not needed: scipy.signal (with scipy.stats) cost 0.36 s of
#: CPU for find_peaks alone (tcontact.geometry.minima replaces it).
HEAVY = ("scipy.signal", "scipy.stats")


def modules_after(statement: str) -> set[str]:
    """Names in sys.modules of a fresh interpreter after ``statement``."""
    code = f"import json, sys\n{statement}\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_the_worker_imports_no_driver_side_module():
    loaded = modules_after("import tcontact.casework.worker, tcontact.casework.cases")
    assert "tcontact.casework.cases" in loaded and "taichi" in loaded  # it did import the solver
    leaked = sorted(m for m in loaded if any(m == d or m.startswith(d + ".") for d in DRIVER_SIDE + HEAVY))
    assert not leaked, leaked


def test_the_study_package_leaves_matplotlib_to_a_study_that_plots():
    """The driver imports matplotlib (0.45 s) only to write plots, not with the study package."""
    assert "matplotlib" not in modules_after("import tcontact.sweep")


def test_the_pool_names_the_worker_module_as_its_initializer_and_preload():
    """What the pool starts is what the test above imported (not a driver-side module)."""
    assert execute.init_local_worker.__module__ == "tcontact.casework.worker"
    assert execute.run_cases.__module__ == "tcontact.casework.cases"
    assert "tcontact.casework.worker" in local_pool.FORKSERVER_PRELOAD
    assert local_pool.pool_context().get_start_method() == local_pool.START_METHOD != "fork"


def stored_pressures(folder) -> dict:
    store = StudyStore(folder)
    return {(cid, key): value for cid in sorted(store.done_ids())
            for key, value in store.read_fields(cid).items() if key.endswith("_pressure_MPa")}


def test_forked_workers_give_the_pressures_of_this_process_bit_for_bit(tmp_path):
    """The same grid cases run in this process and on a local pool of 2 forkserver workers."""
    study = study_from_mapping({"name": "pool vs inline",
                                "sweep": {"rx": "300,400,500", "ry": "300", "load": "100kN", "method": "grid"},
                                "grid": {"cells": 40}, "output": {"plots": False}})
    inline = run_study(study, tmp_path / "inline", executor="inline", progress=False, write_outputs=False)
    pool = run_study(study, tmp_path / "pool", executor="local", processes=2, progress=False, write_outputs=False)
    assert inline.complete and pool.complete and not inline.failed and not pool.failed
    assert pool.executor == "local pool, 2 processes"
    a, b = stored_pressures(tmp_path / "inline"), stored_pressures(tmp_path / "pool")
    assert a.keys() == b.keys() and len(a) == 3
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_a_local_worker_loads_the_small_grids_kernels_and_a_large_grid_its_own_later():
    """prepare_worker(tasks_in_this_thread=True), as the pool's initializer calls it, loads the
    serial-loop instances of the default (float32) search only; run_cases in that thread adds
    nothing; a grid above the serial limit (lowered here to 400 cells so a 40-cell grid
    counts) then loads the parallel ones itself and gives the serial solve's pressure to
    round-off, and a solve with the float64 search ("fft") its own."""
    code = """
import json, numpy as np
from tcontact import backend
from tcontact.casework.cases import prepare_worker, run_cases
from tcontact.normal import grid
from tcontact.gaps import QuadraticGap
prepare_worker(tasks_in_this_thread=True)
after_start = sorted(grid.warmed())
run_cases([])
after_task = sorted(grid.warmed())
settings = grid.GridSettings(cells=40)
small = grid.solve_grid(QuadraticGap(0.3, 0.3), 1.15e11, load=1e5, settings=settings)
backend.SERIAL_BELOW_CELLS = 400
large = grid.solve_grid(QuadraticGap(0.3, 0.3), 1.15e11, load=1e5, settings=settings)
dp = float(np.abs(small.pressure.pressure - large.pressure.pressure).max() / small.pressure.pressure.max())
after_large = sorted(grid.warmed())
grid.solve_grid(QuadraticGap(0.3, 0.3), 1.15e11, load=1e5, settings=grid.GridSettings(cells=40, preconditioner="fft"))
print(json.dumps([after_start, after_task, after_large, sorted(grid.warmed()), dp]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    after_start, after_task, after_large, after_f64, dp = json.loads(out.strip().splitlines()[-1])
    assert after_start == after_task == [["cpu", True, "float32"]]
    assert after_large == [["cpu", False, "float32"], ["cpu", True, "float32"]]
    # Both loop modes of the float64 search: a grid's coarser levels may fall below the limit.
    assert after_f64 == [["cpu", False, "float32"], ["cpu", False, "float64"], ["cpu", True, "float32"],
                         ["cpu", True, "float64"]]
    assert dp < 1e-12


def test_the_cli_package_imports_nothing_heavy():
    """``import tcontact.cli`` (what the console program runs first) leaves numpy, scipy and Taichi
    unimported, so that the program can start the pool's forkserver before it imports them; the
    facade's names still resolve on first use."""
    loaded = modules_after("import tcontact.cli")
    assert not loaded & {"numpy", "scipy", "taichi"}, sorted(loaded & {"numpy", "scipy", "taichi"})
    loaded = modules_after("from tcontact import solve_grid, STEEL")
    assert {"numpy", "taichi", "tcontact.normal.grid"} <= loaded


def test_the_facade_resolves_every_public_name_and_refuses_others():
    import tcontact

    assert set(tcontact.__all__) == set(tcontact.EXPORTS)
    for name in tcontact.__all__:
        assert getattr(tcontact, name) is getattr(importlib.import_module(tcontact.EXPORTS[name], "tcontact"), name)
    assert set(tcontact.__all__) <= set(dir(tcontact))
    with pytest.raises(AttributeError, match="no attribute 'solve_gird'"):
        tcontact.solve_gird  # noqa: B018


@pytest.mark.parametrize(("argv", "expected"), [
    (["sweep", "study.toml", "--out", "o"], True),
    (["--arch", "cpu", "sweep", "--out", "o"], True),
    (["sweep", "--out", "o", "--processes", "2"], True),
    (["sweep", "--out", "o", "--inline"], False),
    (["sweep", "--out", "o", "--workers=2"], False),
    (["sweep", "--out", "o", "--scheduler", "tcp://h:1"], False),
    (["sweep", "--help"], False),
    (["demo"], True),
    (["compare", "--sweep"], True),
    (["compare"], False),
    (["solve", "--rx", "300"], False),
    ([], False),
])
def test_the_console_program_starts_the_pool_early_only_for_a_study_on_the_local_pool(argv, expected):
    from tcontact.cli import starts_local_pool

    assert starts_local_pool(argv) is expected


def test_a_study_from_the_console_program_runs_on_the_early_forkserver_as_in_this_process(tmp_path):
    """``python -m tcontact.cli sweep`` starts the forkserver before its imports; its workers give
    the pressures of the same cases run in this process, bit for bit, and the arch reaches them."""
    out = subprocess.run(
        [sys.executable, "-m", "tcontact.cli", "--arch", "cpu", "sweep", "--rx", "300,400", "--ry", "300",
         "--load", "100kN", "--method", "grid", "--cells", "40", "--out", str(tmp_path / "cli"), "--quiet",
         "--no-plots"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "local pool" in out.stdout + out.stderr
    study = study_from_mapping({"name": "inline", "sweep": {"rx": "300,400", "ry": "300", "load": "100kN",
                                                            "method": "grid"},
                                "grid": {"cells": 40}, "output": {"plots": False}})
    run_study(study, tmp_path / "inline", executor="inline", progress=False, write_outputs=False)
    a, b = stored_pressures(tmp_path / "cli"), stored_pressures(tmp_path / "inline")
    assert len(a) == 2 and {k[1] for k in a} == {k[1] for k in b}
    assert sorted(v.tobytes() for v in a.values()) == sorted(v.tobytes() for v in b.values())
