"""Where the CPU time of the 210-case small-cell study goes, this version against a reference.

    .venv/bin/python benchmarks/bench_study_phases.py [--reference-commit df8825e] [--repeat 2]
        [--json out/bench_study_phases.json]

The study of ``bench_small.py`` (Manchester A-2.2 placements with load steps, 0.2 mm cells)
run inline (``executor="inline"``, one Taichi thread and one BLAS thread, as a pool worker runs) in a fresh process
per version and round, interleaved (who goes first alternates); the reference is the commit ``--reference-commit``
extracted with ``git archive`` and run with that folder first on ``sys.path``. What a worker
does before its first case is timed first: the import of its modules
(``tcontact.casework.worker``) and ``prepare_worker`` (``ti.init``, kernels from the offline
cache; with ``tasks_in_this_thread=True`` where the version has it, as its pool's initializer
calls it). Then each phase of the study is timed in CPU time (``time.process_time``) by
wrapping the functions that do it, the outermost call only:

- roll: ``tcontact.casework.wheel_rail.rigid_roll`` (its placed drops, both wheels);
- contact searches: ``tcontact.geometry.wheelset.search_placed`` (each wheel at its roll);
- patch gaps: ``tcontact.geometry.gap.build_gap`` (incl. a yawed wheel's exact gap minimum);
- grid CG: ``tcontact.normal.grid.solve_constrained``;
- grid, the rest: ``solve_grid`` (window, gap sampling, kernel spectrum, result) less its CG;
- storing: ``StudyStore.write_case``;
- other: ``run_study``'s CPU time less the phases above (the load split's Hertz estimates,
  rows, the driver's bookkeeping).

The fastest round of each version and phase is reported, with the ratio reference / this.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_output import load_average, write_results
from bench_small import REPO, reference_tree, study_mapping

PHASE_SCRIPT = r"""
import json, os, sys, time
os.environ["TI_CPU_MAX_NUM_THREADS"] = "1"
os.environ["ENABLE_TAICHI_HEADER_PRINT"] = "False"
# One BLAS thread, as tcontact.local_pool.worker_environment gives a pool worker: with the
# default two, OpenBLAS's second thread spins after each call (numpy.linalg.eigh of the
# curvatures) and doubled every CPU time here (5.2 s of CPU in a 2.8 s inline study, measured).
for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[name] = "1"
mapping, out = json.loads(sys.argv[1])
c0, w0 = time.process_time(), time.perf_counter()
import tcontact.casework.worker
import_cpu, import_wall = time.process_time() - c0, time.perf_counter() - w0
import inspect
from tcontact.casework import cases as casework_cases
kwargs = {"tasks_in_this_thread": True} if "tasks_in_this_thread" in inspect.signature(
    casework_cases.prepare_worker).parameters else {}
c0, w0 = time.process_time(), time.perf_counter()
casework_cases.prepare_worker(**kwargs)
prepare_cpu, prepare_wall = time.process_time() - c0, time.perf_counter() - w0
from tcontact import files
from tcontact.casework import wheel_rail
from tcontact.geometry import gap, wheelset
from tcontact.normal import grid, methods
from tcontact.sweep import run_study, study_from_mapping
from tcontact.sweep.store import StudyStore
files.DURABLE = False
cpu = {}
depth = {}

def timed(owner, name, phase):
    fn = getattr(owner, name)
    def wrapper(*args, **kw):
        if depth.get(phase):
            return fn(*args, **kw)
        depth[phase] = 1
        start = time.process_time()
        try:
            return fn(*args, **kw)
        finally:
            cpu[phase] = cpu.get(phase, 0.0) + time.process_time() - start
            depth[phase] = 0
    setattr(owner, name, wrapper)

timed(wheel_rail, "rigid_roll", "roll")
timed(wheelset, "search_placed", "contact searches")
timed(gap, "build_gap", "patch gaps")
timed(grid, "solve_constrained", "grid CG")
for owner in (gap, methods, grid):
    timed(owner, "solve_grid", "grid solve")
for name in ("write_cases", "write_case"):  # write_cases (a group of cases) since 90a1bad
    if hasattr(StudyStore, name):
        timed(StudyStore, name, "storing")
study = study_from_mapping(mapping)
c0 = time.process_time()
report = run_study(study, out, executor="inline", progress=False, write_outputs=False)
total = time.process_time() - c0
assert report.complete, report
cpu["grid, the rest"] = cpu.pop("grid solve") - cpu["grid CG"]
cpu.setdefault("storing", 0.0)
cpu["other"] = total - sum(cpu.values())
import tcontact
print(json.dumps({"tcontact": tcontact.__file__, "study_cpu_s": total, "phases_cpu_s": cpu,
                  "worker_import_cpu_s": import_cpu, "worker_import_wall_s": import_wall,
                  "prepare_worker_cpu_s": prepare_cpu, "prepare_worker_wall_s": prepare_wall}))
"""

PHASES = ("roll", "contact searches", "patch gaps", "grid CG", "grid, the rest", "storing", "other")
START = ("worker_import_cpu_s", "prepare_worker_cpu_s")


def phases_process(mapping: dict, out: str, source: str | None) -> dict:
    """One inline study in a fresh process (``source`` first on sys.path), its phase CPU times."""
    env = dict(os.environ)
    if source is not None:
        env["PYTHONPATH"] = source + os.pathsep + env.get("PYTHONPATH", "")
    Path(out).mkdir(parents=True, exist_ok=True)
    proc = subprocess.run([sys.executable, "-c", PHASE_SCRIPT, json.dumps([mapping, out])], capture_output=True,
                          text=True, env=env, check=True, cwd=out)  # cwd: not this checkout on sys.path
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    expected = Path(source or REPO) / "tcontact"
    if Path(result["tcontact"]).resolve().parent != expected.resolve():
        raise RuntimeError(f"the study ran {result['tcontact']}, not {expected}")
    return result


def best_of(runs: list[dict]) -> dict:
    """The smallest value of each phase and start time over ``runs``."""
    out = {k: min(r[k] for r in runs) for k in ("study_cpu_s", *START)}
    out["phases_cpu_s"] = {p: min(r["phases_cpu_s"][p] for r in runs) for p in PHASES}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference-commit", default="df8825e", help="the version to compare with")
    ap.add_argument("--repeat", type=int, default=2, help="rounds (each version once a round)")
    ap.add_argument("--json", default="out/bench_study_phases.json")
    args = ap.parse_args()
    mapping = study_mapping([5.0 + k for k in range(10)])
    results: dict = {"cpus": os.cpu_count(), "load_average_start": load_average(),
                     "reference": args.reference_commit, "rounds": []}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        source = reference_tree(args.reference_commit, tmp / "reference")
        for r in range(args.repeat):
            round_ = {"load_average": load_average()}
            order = (("this", None), ("reference", source))
            for label, src in order if r % 2 == 0 else order[::-1]:  # who goes first alternates
                round_[label] = phases_process(mapping, str(tmp / f"{label}{r}"), src)
            results["rounds"].append(round_)
            print(f"round {r + 1} (load {round_['load_average']:.1f}): study CPU this "
                  f"{round_['this']['study_cpu_s']:.2f} s, reference {round_['reference']['study_cpu_s']:.2f} s",
                  flush=True)
    this, ref = (best_of([r[k] for r in results["rounds"]]) for k in ("this", "reference"))
    results["this"], results["reference_best"] = this, ref
    print(f"CPU [s], fastest of {args.repeat} rounds (inline, one Taichi thread), reference {args.reference_commit}:")
    print(f"  {'phase':<34} {'reference':>9} {'this':>7} {'ref/this':>8}")
    rows = [(f"worker start: {k[:-6].replace('_', ' ')}", ref[k], this[k]) for k in START]
    rows += [(p, ref["phases_cpu_s"][p], this["phases_cpu_s"][p]) for p in PHASES]
    rows.append(("the study (run_study)", ref["study_cpu_s"], this["study_cpu_s"]))
    for name, a, b in rows:
        print(f"  {name:<34} {a:9.3f} {b:7.3f} {a / b if b > 0 else float('inf'):7.2f}x")
    write_results(results, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
