"""Study throughput: a 40-case study on 1 and 2 workers, and the per-case overhead of the
Dask path against the local process pool.

    .venv/bin/python benchmarks/bench_sweep.py [--cases 40] [--cells 128] [--json out/bench_sweep.json]

1. Speed-up: 40 grid cases (quadratic gaps rx = 300, 310, ... mm, ry = 300 mm, 100 kN, cells
   along the longer side) through a local Dask cluster of 1 and of 2 worker processes (warm:
   the cluster is started, and Taichi initialised on each worker, before the clock starts),
   and through the local pool of 1 and 2 processes (cold: the pool is part of the run, as it
   is for a user; its start-up is measured separately).
2. Overhead: the marginal wall time of one more Hertz case (≈ 0.3 ms of work) from studies
   of 20 and 420 cases (start-up cancels), on one worker: warm Dask worker, local pool and this
   process, one case per task and grouped. The difference to this process is the cost of
   moving a case to a worker and its result back. Written without fsync (which costs every
   path the same, ~3 ms a file here).

The machine may be shared (other processes, CPU steal of a VM): the speed-up runs are
interleaved in ``--repeat`` rounds and the median of the per-round ratios is reported, the
overheads are the fastest of ``--repeat`` runs.

Each worker gets one Taichi CPU thread (cores / workers), so the speed-up measures the
process parallelism, not Taichi's own threads.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bench_output import load_average, write_results

os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
# This process runs the inline reference: give it the one Taichi thread a worker gets.
os.environ.setdefault("TI_CPU_MAX_NUM_THREADS", "1")


def grid_study(cases: int, cells: int):
    from tcontact.sweep import study_from_mapping

    return study_from_mapping({
        "name": f"bench {cases} grid cases",
        "sweep": {"method": "grid", "load": "100kN", "rx": f"300:{300 + 10 * (cases - 1)}:10", "ry": "300"},
        "grid": {"cells": cells},
    })


def hertz_study(cases: int):
    from tcontact.sweep import study_from_mapping

    return study_from_mapping({
        "name": f"bench {cases} hertz cases",
        "sweep": {"method": "hertz", "load": "100kN", "rx": f"300:{300 + (cases - 1)}:1", "ry": "300"},
        "output": {"plots": False},
    })


def timed(study, **kwargs) -> tuple[float, list]:
    """Wall time of a fresh run of ``study`` (empty folder) and its stored rows."""
    from tcontact.sweep import StudyStore, run_study

    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        report = run_study(study, tmp, progress=False, **kwargs)
        wall = time.perf_counter() - start
        rows = StudyStore(tmp).read_rows().to_pylist()
    if not report.complete or report.failed:
        raise RuntimeError(f"benchmark study incomplete: {report}")
    return wall, rows


class WarmCluster:
    def __init__(self, workers: int):
        from distributed import Client, LocalCluster

        from tcontact.casework.cases import prepare_worker
        from tcontact.local_pool import worker_environment

        with worker_environment(workers):
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=None,
                                        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=40)
        self.address = self.cluster.scheduler_address
        with Client(self.address) as client:
            client.wait_for_workers(workers)
            client.run(prepare_worker)

    def close(self):
        self.cluster.close()


CEILING_SCRIPT = """
import sys, time
from tcontact.sweep import run_case
from tcontact.casework.cases import prepare_worker
sys.path.insert(0, {bench!r})
from bench_sweep import grid_study
prepare_worker()
cases = grid_study({cases}, {cells}).cases()[{part}::{parts}]
t = time.perf_counter()
for c in cases:
    run_case(c)
print(time.perf_counter() - t)
"""


def ceiling(cases: int, cells: int, parts: int) -> float:
    """Wall time of the grid cases split over ``parts`` plain processes started together,
    timed inside each process after its start-up: what the machine allows without any
    study machinery (pool, Dask, storing)."""
    import subprocess

    bench = str(Path(__file__).resolve().parent)
    env = {**os.environ, "TI_CPU_MAX_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    procs = [
        subprocess.Popen([sys.executable, "-c", CEILING_SCRIPT.format(bench=bench, cases=cases, cells=cells,
                                                                      part=k, parts=parts)],
                         stdout=subprocess.PIPE, text=True, env=env)
        for k in range(parts)
    ]
    return max(float(p.communicate()[0].split()[-1]) for p in procs)


def best(repeat: int, study, **kwargs) -> float:
    """Smallest wall time of ``repeat`` fresh runs (the machine may be shared)."""
    return min(timed(study, **kwargs)[0] for _ in range(repeat))


def worker_rounds(study, args) -> dict:
    """Rounds of (plain 1, plain 2, Dask 1, Dask 2, pool 1, pool 2) and their summary.

    Interleaved so that a slow phase of a shared machine hits both worker counts alike; the
    speed-up of each path is the median over rounds of t(1 worker) / t(2 workers) of the same round.
    """
    cl1, cl2 = WarmCluster(1), WarmCluster(2)
    rounds = []
    try:
        for _ in range(args.repeat):
            t = {}
            for n in (1, 2):
                t[f"ceiling_{n}_s"] = ceiling(args.cases, args.cells, n)
            for n, cl in ((1, cl1), (2, cl2)):
                t[f"dask_{n}_s"] = timed(study, executor="dask", scheduler=cl.address, write_outputs=False)[0]
            for n in (1, 2):
                t[f"local_{n}_s"] = timed(study, executor="local", processes=n, write_outputs=False)[0]
                t[f"local_{n}_startup_s"] = timed(hertz_study(n), executor="local", processes=n,
                                                  write_outputs=False)[0]
            rounds.append(t)
            print("round: " + ", ".join(f"{k} {v:.2f}" for k, v in t.items()), flush=True)
    finally:
        cl1.close()
        cl2.close()
    results: dict = {"rounds": rounds}
    for key in rounds[0]:
        results[key] = min(t[key] for t in rounds)
    for path in ("ceiling", "dask", "local"):
        results[f"speedup_{path}"] = statistics.median(t[f"{path}_1_s"] / t[f"{path}_2_s"] for t in rounds)
    results["speedup_local_without_startup"] = statistics.median(
        (t["local_1_s"] - t["local_1_startup_s"]) / (t["local_2_s"] - t["local_2_startup_s"]) for t in rounds
    )
    print(f"fastest: plain {results['ceiling_1_s']:.2f} / {results['ceiling_2_s']:.2f} s, Dask (warm) "
          f"{results['dask_1_s']:.2f} / {results['dask_2_s']:.2f} s, local pool {results['local_1_s']:.2f} / "
          f"{results['local_2_s']:.2f} s (start-up {results['local_1_startup_s']:.2f} / "
          f"{results['local_2_startup_s']:.2f} s) for 1 / 2 workers", flush=True)
    print(f"median speed-up 1 -> 2 workers: plain processes {results['speedup_ceiling']:.2f} (the machine), "
          f"Dask {results['speedup_dask']:.2f}, local pool {results['speedup_local']:.2f} "
          f"({results['speedup_local_without_startup']:.2f} without start-up)", flush=True)
    return results


def per_case_overhead(args) -> dict:
    """The marginal wall time [ms] of one more (trivial) case on each path, from two study sizes.

    Start-up cancels in the difference. Without fsync, which costs every path the same ~3 ms.
    """
    from tcontact import files

    files.DURABLE = False
    small, large = 20, 20 + args.overhead_cases
    over: dict = {}

    def marginal(**kwargs) -> float:
        t_small = best(args.repeat, hertz_study(small), **kwargs)
        t_large = best(args.repeat, hertz_study(large), **kwargs)
        return 1e3 * (t_large - t_small) / (large - small)

    over["inline_ms"] = marginal(executor="inline", write_outputs=False)
    cluster = WarmCluster(1)
    try:
        over["dask_chunk1_ms"] = marginal(executor="dask", scheduler=cluster.address, chunk=1, write_outputs=False)
        over["dask_auto_ms"] = marginal(executor="dask", scheduler=cluster.address, write_outputs=False)
    finally:
        cluster.close()
    over["local_chunk1_ms"] = marginal(executor="local", processes=1, chunk=1, write_outputs=False)
    over["local_auto_ms"] = marginal(executor="local", processes=1, write_outputs=False)
    print(f"marginal wall time per Hertz case (one worker, no fsync; inline = computing + storing): "
          f"inline {over['inline_ms']:.2f} ms")
    print(f"  Dask (warm worker):  {over['dask_chunk1_ms']:.2f} ms one case per task, "
          f"{over['dask_auto_ms']:.2f} ms grouped ({MAX_CHUNK_TEXT})")
    print(f"  local pool:          {over['local_chunk1_ms']:.2f} ms one case per task, "
          f"{over['local_auto_ms']:.2f} ms grouped")
    return over


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--cells", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=3, help="rounds of measurements")
    ap.add_argument("--overhead-cases", type=int, default=400)
    ap.add_argument("--json", default="out/bench_sweep.json")
    args = ap.parse_args()

    from tcontact.casework.cases import prepare_worker

    prepare_worker()
    timed(hertz_study(2), executor="inline")  # imports (pyarrow, matplotlib) outside the clock
    results: dict = {"cases": args.cases, "cells": args.cells, "cpus": os.cpu_count(), "repeat": args.repeat,
                     "python": platform.python_version(), "machine": platform.machine(),
                     "load_average_start": load_average()}
    study = grid_study(args.cases, args.cells)

    # Serial reference in this process (Taichi limited to one thread like a worker).
    inline_wall, inline_rows = timed(study, executor="inline", write_outputs=False)
    solver = sum(row["case_wall_s"] for row in inline_rows)
    results["inline_s"] = inline_wall
    results["case_compute_s"] = solver / args.cases
    print(f"{args.cases} grid cases, {args.cells} cells: inline {inline_wall:.2f} s "
          f"({1e3 * solver / args.cases:.0f} ms of solving per case)", flush=True)
    results.update(worker_rounds(study, args))
    results["overhead_ms_per_case"] = per_case_overhead(args)
    write_results(results, args.json)
    return 0


MAX_CHUNK_TEXT = "up to 8 cases a task"


if __name__ == "__main__":
    sys.exit(main())
