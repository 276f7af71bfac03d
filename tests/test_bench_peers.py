"""The benchmark adapters solve tcontact's discrete problem, or the peer timings mean nothing.

Skipped without the ``bench`` extra (Tamaas, ContactMechanics). Small grids: a few seconds.
"""

import subprocess
import sys
from argparse import Namespace
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))

import peers  # noqa: E402

from tcontact.halfspace.influence import direct_displacement  # noqa: E402


@pytest.fixture(scope="module")
def problem():
    return peers.hertz_problem(*peers.CASES["460/300"], 48)


@pytest.fixture(scope="module")
def reference(problem, taichi_cpu):
    """tcontact's solution, converged far below the benchmark tolerance."""
    return peers.solve_tcontact(problem, 1e-11)


def _random_pressure(shape, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, 1e9, shape)


def test_problem_is_tcontacts_grid(problem, reference):
    assert problem.h.shape == reference.pressure.shape
    assert abs(problem.dx - problem.dy) < 1e-15 * problem.dx  # cells=N gives square cells
    assert max(problem.shape) == 48
    # The discrete solution carries the load.
    assert reference.pressure.sum() * problem.cell_area == pytest.approx(problem.load, rel=1e-12)


def test_tamaas_operator_is_the_love_kernel_non_periodic():
    pytest.importorskip("tamaas")
    small = peers.hertz_problem(*peers.CASES["460/300"], 20)
    model = peers.tamaas_model(small)
    assert model.E_star == pytest.approx(small.e_star, rel=1e-12)
    p = _random_pressure(small.shape)
    u = np.zeros(small.shape)
    model.operators["dcfft"](p, u)
    expected = direct_displacement(p, small.dx, small.dy, small.e_star)
    assert np.abs(u - expected).max() < 1e-12 * np.abs(expected).max()


def test_contactmechanics_operator_is_the_love_kernel_non_periodic():
    pytest.importorskip("ContactMechanics")
    from ContactMechanics import FreeFFTElasticHalfSpace

    small = peers.hertz_problem(*peers.CASES["460/300"], 20)
    ny, nx = small.shape
    substrate = FreeFFTElasticHalfSpace((ny, nx), small.e_star, (ny * small.dy, nx * small.dx))
    p = _random_pressure(small.shape, seed=1)
    u = -substrate.evaluate_disp(p * small.cell_area)  # forces per cell [N], compressive negative
    expected = direct_displacement(p, small.dx, small.dy, small.e_star)
    assert np.abs(u - expected).max() < 1e-12 * np.abs(expected).max()


@pytest.mark.parametrize("method", ["numpy", "tamaas", "contactmechanics"])
def test_peer_converges_to_tcontacts_discrete_solution(problem, reference, method):
    if not peers.available(method):
        pytest.skip(f"{method} is not installed (bench extra)")
    sol = peers.SOLVERS[method](problem, 1e-8)
    assert sol.converged and sol.iterations > 0
    diff = peers.agreement(sol, reference)
    # The benchmark's bar is 1e-4; at 48² and tol 1e-8 all reach a few 1e-7.
    assert abs(diff["p_max"]) < 1e-5
    assert abs(diff["area"]) * reference.contact_cells() <= 1.0  # at most one cell of the rim differs
    assert diff["field"] < 1e-5
    assert sol.pressure.sum() * problem.cell_area == pytest.approx(problem.load, rel=1e-9)


def test_periodic_tamaas_would_solve_another_problem(problem, reference):
    """Without the non-periodic operator Tamaas converges, silently, to a different answer:
    the agreement check above is what tells the two apart."""
    pytest.importorskip("tamaas")
    periodic = peers.solve_tamaas(problem, 1e-8, periodic=True)
    assert periodic.converged
    assert abs(peers.agreement(periodic, reference)["p_max"]) > 1e-3


def test_worker_process_reports_time_memory_and_field(problem):
    """One solve through the benchmark's fresh-process path (numpy baseline: no JIT, fast)."""
    import bench_peers

    args = Namespace(tol=1e-8, repeat=1, timeout=120.0, backed_memory_mib=0)
    rec = bench_peers.run_one("numpy", "460/300", 48, args)
    assert "error" not in rec, rec.get("error")
    assert rec["converged"] and rec["iterations"] > 0 and rec["times_s"][0] > 0.0
    assert rec["rss_peak_MiB"] >= rec["rss_before_MiB"] > 10.0
    direct = peers.solve_numpy(problem, 1e-8)
    np.testing.assert_array_equal(rec["pressure"], direct.pressure)


def test_quick_run_prints_the_table():
    if not (peers.available("tamaas") and peers.available("contactmechanics")):
        pytest.skip("bench extra not installed")
    proc = subprocess.run([sys.executable, str(BENCH / "bench_peers.py"), "--sizes", "32", "--methods",
                           "numpy,tamaas,contactmechanics"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows = [line for line in proc.stdout.splitlines() if line.startswith("| 460/300 | 32 |")]
    assert [r.split("|")[4].strip() for r in rows] == ["numpy", "tamaas", "contactmechanics"]
