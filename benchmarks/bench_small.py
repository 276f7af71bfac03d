"""Small wheel/rail cases at 0.2 mm cells: one case taken apart, and a 210-case study.

    .venv/bin/python benchmarks/bench_small.py [--reference-commit d0f44d0] [--repeat 2]
        [--loads 5:14:1] [--json out/bench_small.json]

The cases are those of the Manchester benchmark A-2.2 (``tcontact.sweep.manchester``): S1002
wheels on 60E1 rails, wheelset displacement y = 0…10 mm in 0.5 mm steps with yaw 2.4 mrad
per mm, the roll of the rigid wheelset, both wheels, G = 82 GPa, ν = 0.28, the grid solver
at 0.2 mm cells; here with load steps (``--loads`` kN per wheel, default 5…14 kN: 21 × 10 =
210 cases).

1. One case (y = 3 mm, 10 kN), this version, in this process with one Taichi thread: the
   roll of the rigid wheelset, the contact search of each wheel, its patches and gaps (the
   exact 3-D gap's minimum and curvatures), the grid's spectra (the kernel's and the
   preconditioner's, ``grid_spectra``), the whole grid solve per
   patch (window, gap sampling, CG) and its CG part, and the whole case (``run_case``:
   everything plus the rows); first with every cache empty (a worker's first case), then
   again at another load (a load step: the placement's search, roll and gaps are cached);
   the cost of one kernel launch on that grid; and warm starts along the load steps (each
   patch started from the previous load's pressure), a lever measured and not taken.
2. The study end to end, interleaved in ``--repeat`` rounds, each path in a fresh process
   (``python -c``: interpreter start, the pool's forkserver started before the imports, as the
   console program does for a study on the local pool, imports, ``run_study`` with the rest of
   the pool's start, no output tables or plots, then ``gc.freeze()`` and the exit, as the
   console program ends; the
   process's wall time lasts until its forkserver, which holds its stdout, has exited too): this version on the local pool of 2 (workers forked from the
   forkserver), the same with spawned workers (``START_METHOD = "spawn"``, how the pool
   started before), the same in the driver's process (``executor="inline"``: what the pool's
   start buys), and the reference version: the commit ``--reference-commit`` extracted with
   ``git archive`` into a temporary folder and run with that folder first on ``sys.path``
   (its workers inherit it). The pool's start alone (a 2-case Hertz study, microseconds of
   solving) is timed the same ways in the same rounds. Times: ``run_study``'s wall time,
   the whole process's wall time (interpreter start and imports included), and the CPU time
   of the whole process tree (driver, forkserver, workers: this benchmark makes itself the
   tree's subreaper, Linux ``PR_SET_CHILD_SUBREAPER``, so the forkserver, orphaned when the
   driver exits, is reaped here and counted).
3. Agreement: max |Δp| / p_max over every patch of every case between this version's paths
   (pool, spawned, inline: bit for bit expected) and against the reference.

The machine may be shared: the load average is printed, ratios are taken within a round,
and the fastest round of each path is reported.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_output import load_average, write_results

os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
os.environ.setdefault("TI_CPU_MAX_NUM_THREADS", "1")

REPO = Path(__file__).resolve().parent.parent

STUDY_SCRIPT = """
import json, sys, time
mapping, out, executor, start_method = json.loads(sys.argv[1])
try:  # as the console program starts a study on the local pool (tcontact.cli.console_main)
    from tcontact import local_pool
except ImportError:  # a tree before tcontact.local_pool: its pool starts in run_study
    local_pool = None
if local_pool is not None:
    local_pool.START_METHOD = start_method or local_pool.START_METHOD
    if executor == "local":
        local_pool.start_forkserver()  # before the imports below (a no-op for spawn)
from tcontact import files
from tcontact.sweep import run_study, study_from_mapping
files.DURABLE = False
study = study_from_mapping(mapping)
t = time.perf_counter()
report = run_study(study, out, executor=executor, processes=None if executor == "inline" else 2, progress=False,
                   write_outputs=False)
wall = time.perf_counter() - t
assert report.complete, report
import tcontact
print(json.dumps({"wall_s": wall, "tcontact": tcontact.__file__, "failed": len(report.failed),
                  "executor": report.executor}), flush=True)
import gc
gc.freeze()  # as the console program does after its command (tcontact.cli.console_main): a fast exit
"""

#: The ways a study is run in part 2: (label, executor, START_METHOD or None, reference tree?).
PATHS = (("forkserver", "local", None, False), ("spawn", "local", "spawn", False),
         ("inline", "inline", None, False), ("reference", "local", None, True))


def study_mapping(loads_kn: list[float]) -> dict:
    """The A-2.2 study of ``tcontact.sweep.manchester`` with load steps (kN per wheel)."""
    return {
        "name": "bench_small Manchester A-2.2 with load steps",
        "sweep": {"y": "0:10:0.5", "yaw_per_y": "2.4mrad/mm", "roll": "auto",
                  "load": [f"{q:g}kN" for q in loads_kn], "method": "grid"},
        "material": {"young": "209920MPa", "poisson": 0.28},
        "grid": {"cell": "0.2mm"},
        "output": {"plots": False},
    }


def become_subreaper() -> bool:
    """Make this process the subreaper of its descendants (Linux): orphans (the forkserver
    once the study's driver exits, and its workers) are reparented here, so their CPU time
    reaches this process's RUSAGE_CHILDREN when they are reaped."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(36, 1, 0, 0, 0) == 0  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        return False


def reap_orphans(timeout: float = 30.0) -> None:
    """Wait for every child of this process (the orphaned forkserver exits when the driver's
    pipe to it closes)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            time.sleep(0.01)


def children_cpu() -> float:
    """User + system CPU time [s] of this process's reaped descendants."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_study_process(mapping: dict, out: str, *, executor: str = "local", start_method: str | None = None,
                      source: str | None = None) -> dict:
    """One study in a fresh process (``source`` first on sys.path, if given): ``run_s``
    (run_study's wall time [s]), ``process_s`` (the process's wall time), ``cpu_s`` (CPU time
    of the process tree), ``failed`` (cases with a status other than ok), ``executor``."""
    env = dict(os.environ)
    if source is not None:
        env["PYTHONPATH"] = source + os.pathsep + env.get("PYTHONPATH", "")
    # Run from the study's folder: ``python -c`` puts the working directory first on sys.path,
    # which must not be this checkout when the reference is meant.
    Path(out).mkdir(parents=True, exist_ok=True)
    reap_orphans()
    cpu, wall = children_cpu(), time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", STUDY_SCRIPT, json.dumps([mapping, out, executor, start_method])],
                          capture_output=True, text=True, env=env, check=True, cwd=out)
    wall = time.perf_counter() - wall
    reap_orphans()
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    expected = Path(source or REPO) / "tcontact"
    if Path(result["tcontact"]).resolve().parent != expected.resolve():
        raise RuntimeError(f"the study ran {result['tcontact']}, not {expected}")
    return {"run_s": result["wall_s"], "process_s": wall, "cpu_s": children_cpu() - cpu,
            "failed": result["failed"], "executor": result["executor"]}


def reference_tree(commit: str, folder: Path) -> str:
    """The source of ``commit`` in ``folder``, importable as it is installed (kernels, viz)."""
    archive = subprocess.run(["git", "-C", str(REPO), "archive", commit], capture_output=True, check=True).stdout
    folder.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    for sub in ("kernels", "viz"):  # pyproject's package-dir: tcontact.kernels, tcontact.viz
        (folder / "tcontact" / sub).symlink_to(folder / sub)
    return str(folder)


def pressure_difference(a: str, b: str) -> tuple[float, int]:
    """(max over patches of max |p_a − p_b| / p_max_a, patches compared) of two study folders."""
    from tcontact.sweep import StudyStore

    sa, sb = StudyStore(a), StudyStore(b)
    worst, count = 0.0, 0
    for case_id in sorted(sa.done_ids()):
        fa, fb = sa.read_fields(case_id), sb.read_fields(case_id)
        for key in fa:
            if not key.endswith("_pressure_MPa"):
                continue
            pa, pb = fa[key], fb.get(key)
            if pb is None or pa.shape != pb.shape:
                return float("inf"), count
            worst = max(worst, float(abs(pa - pb).max() / pa.max()))
            count += 1
    if sa.done_ids() != sb.done_ids():
        return float("inf"), count
    return worst, count


def timed(fn, *args, **kwargs):
    """(result, wall [s], CPU [s]) of one call."""
    w, c = time.perf_counter(), time.process_time()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - w, time.process_time() - c


def one_case(load_steps: tuple[float, float]) -> dict:
    """The parts of the y = 3 mm case, cold caches, then a load step (part 1 of the doc)."""
    from tcontact.casework import wheel_rail as wr
    from tcontact.casework.cases import prepare_worker
    from tcontact.geometry import wheelset
    from tcontact.geometry.gap import wheel_rail_patches
    from tcontact.geometry.installation import Installation
    from tcontact.halfspace import convolution
    from tcontact.sweep import run_case, study_from_mapping

    prepare_worker()
    cases = {c.load: c for c in study_from_mapping(study_mapping(list(load_steps))).cases()
             if abs(c.wheelset[0] - 3e-3) < 1e-12}
    case = cases[load_steps[0] * 1e3]
    wheel, rail = wr.profiles_of(case)
    track = Installation()
    y, yaw, _ = case.wheelset
    out: dict = {}
    _, out["roll_wall_s"], out["roll_cpu_s"] = timed(wheelset.rigid_roll, wheel, rail, track, y, yaw)
    roll = wheelset.rigid_roll(wheel, rail, track, y, yaw)
    position = wheelset.WheelsetPosition(y, yaw, roll)
    search_wall = gaps_wall = 0.0
    for side in wheelset.SIDES:
        search, w, _ = timed(wheelset.wheel_search.__wrapped__, wheel, rail, track,
                             wheelset.side_position(side, position))
        search_wall += w
        _, w, _ = timed(wheel_rail_patches, search, case.load, case.e_star)
        gaps_wall += w
    out["search_wall_s"], out["gaps_wall_s"] = search_wall, gaps_wall
    for warm, label in ((False, "cold"), (True, "load_step")):
        if not warm:
            wr.clear_caches()
        c = case if not warm else cases[load_steps[1] * 1e3]
        result, wall, cpu = timed(run_case, c)
        rows = result.rows
        assert all(r["status"] == "ok" for r in rows), rows
        out[f"{label}_case_wall_s"], out[f"{label}_case_cpu_s"] = wall, cpu
        out[f"{label}_solve_grid_wall_s"] = sum(r["solver_wall_s"] for r in rows)
        out[f"{label}_patches"] = [(r["side"], r["cells_x"], r["cells_y"], r["iterations"]) for r in rows]
    # The spectra of the first patch's grid, built from nothing (a cell size 1e-9
    # larger than any cached one: the same work, no cache entry).
    nx, ny = rows[0]["cells_x"], rows[0]["cells_y"]
    _, out["spectrum_wall_s"], _ = timed(convolution.grid_spectra, ny, nx, 2e-4 * (1 + 1e-9), 2e-4)
    out.update(launch_costs(ny, nx))
    return out


def warm_starts(loads_kn: list[float]) -> dict:
    """The lever not taken: each patch of the y = 3 mm case at every load step solved cold and
    started from the previous step's pressure (``solve_grid(initial=...)``), after a first
    untimed solve that builds the grid's kernel spectrum: iterations, solve times and
    max |Δp| / p_max between the two."""
    import numpy as np

    from tcontact.casework import wheel_rail as wr
    from tcontact.geometry import wheelset
    from tcontact.geometry.gap import wheel_rail_patches
    from tcontact.geometry.installation import Installation
    from tcontact.normal.grid import solve_grid
    from tcontact.sweep import study_from_mapping

    case = next(c for c in study_from_mapping(study_mapping(loads_kn)).cases() if abs(c.wheelset[0] - 3e-3) < 1e-12)
    settings = case.grid.settings()
    position = wr.wheelset_position(case)
    wheel, rail = wr.profiles_of(case)
    its = {"cold": 0, "warm": 0}
    times = {"cold": 0.0, "warm": 0.0}
    worst = 0.0
    for side in wheelset.SIDES:
        search = wheelset.wheel_search(wheel, rail, Installation(), wheelset.side_position(side, position))
        previous = None
        for q in loads_kn:
            patch = wheel_rail_patches(search, q * 1e3, case.e_star)[0]
            first = solve_grid(patch.gap, case.e_star, load=q * 1e3, settings=settings)  # builds the spectrum
            if previous is not None:
                warm = solve_grid(patch.gap, case.e_star, load=q * 1e3, settings=settings, initial=previous.pressure)
                cold = solve_grid(patch.gap, case.e_star, load=q * 1e3, settings=settings)
                for label, res in (("cold", cold), ("warm", warm)):
                    its[label] += res.convergence.iterations
                    times[label] += res.convergence.wall_time
                a, b = cold.pressure.pressure, warm.pressure.pressure
                worst = max(worst, float(np.abs(a - b).max() / a.max()) if a.shape == b.shape else float("inf"))
            previous = first
    return {"warm_iterations": its, "warm_solve_s": times, "warm_max_dp": worst}


def launch_costs(ny: int, nx: int, calls: int = 300) -> dict:
    """Median wall time [s] of one launch of two solver kernels on an (ny, nx) grid:
    ``update_direction`` (3 ndarray arguments: the stacked fields, the search direction and the
    sums) and ``rescale_and_mask`` (6 ndarrays, 4 scalars), with the outer loop serial and
    parallel (``launch_<kernel>_serial_s``, ``launch_<kernel>_parallel_s``, alternating call by
    call), in the mode the solver picks there (``launch_<kernel>_s``:
    :func:`tcontact.backend.serial_loops_for`), and of the update of ``update_direction`` in numpy
    (``numpy_update_direction_s``: what a launch costs beyond its arithmetic on a small grid)."""
    import numpy as np
    from tcontact.kernels import projection

    from tcontact import backend

    rng = np.random.default_rng(0)
    fields = rng.random((projection.N_FIELDS, ny, nx))
    p, g, t, copy = (rng.random((ny, nx)) for _ in range(4))
    sums = np.zeros((ny + 1, projection.N_SCALARS))
    sums[-1, projection.G_OLD] = 1.0
    kernels = {
        "update_direction": lambda serial: projection.update_direction(fields, t, sums, serial),
        "rescale_and_mask": lambda serial: projection.rescale_and_mask(fields, t, 1, copy, 1.0, copy, 0.0, 0.0, copy, sums,
                                                                         serial),
    }
    times: dict[str, list[float]] = {}
    for _ in range(calls):
        for name, kernel in kernels.items():
            for mode in ("serial", "parallel"):
                start = time.perf_counter()
                kernel(mode == "serial")
                times.setdefault(f"launch_{name}_{mode}_s", []).append(time.perf_counter() - start)
    out = {key: statistics.median(values[1:]) for key, values in times.items()}  # the first compiles
    chosen = "serial" if backend.serial_loops_for(ny * nx) else "parallel"
    for name in kernels:
        out[f"launch_{name}_s"] = out[f"launch_{name}_{chosen}_s"]
    numpy_times = []
    for _ in range(calls):
        start = time.perf_counter()
        np.copyto(t, np.where(p > 0.0, g + 0.5 * t, 0.0))
        numpy_times.append(time.perf_counter() - start)
    out["numpy_update_direction_s"] = statistics.median(numpy_times)
    return out


def study_rounds(args, loads: list[float], results: dict) -> None:
    """Part 2 and 3 of the module doc: the study in ``args.repeat`` rounds, into ``results``."""
    mapping = study_mapping(loads)
    hertz = {"name": "pool start", "sweep": {"rx": "300,310", "ry": "300", "load": "100kN", "method": "hertz"},
             "output": {"plots": False}}
    results["subreaper"] = become_subreaper()
    rounds = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        source = reference_tree(args.reference_commit, tmp / "reference") if args.reference_commit else None
        paths = [p for p in PATHS if source or not p[3]]
        for r in range(args.repeat):
            t: dict = {"load_average": load_average()}
            for study, what in ((hertz, "start"), (mapping, "study")):
                for label, executor, start_method, reference in paths:
                    t[f"{what}_{label}"] = run_study_process(study, str(tmp / f"{what}_{label}{r}"), executor=executor,
                                                             start_method=start_method,
                                                             source=source if reference else None)
            rounds.append(t)
            print(f"round {r + 1} (load {t['load_average']:.1f}): " + "; ".join(
                f"{k} {v['run_s']:.2f}/{v['process_s']:.2f} s wall, {v['cpu_s']:.1f} s CPU"
                for k, v in t.items() if k != "load_average"), flush=True)
        for label, *_ in paths[1:]:
            results[f"pressures_forkserver_vs_{label}"] = pressure_difference(
                str(tmp / f"study_{label}0"), str(tmp / "study_forkserver0"))
    results["rounds"] = rounds
    summarise(rounds, paths, results, args.reference_commit)


def summarise(rounds: list[dict], paths, results: dict, reference: str | None) -> None:
    """Fastest round of each path and time, median ratios within a round, into ``results``."""
    n_cases = results["cases"] = 21 * len(results["loads_kN"])
    print(f"{n_cases} cases ({rounds[0]['study_forkserver']['failed']} with a status other than ok), "
          f"fastest of {len(rounds)} rounds; run_study / whole process wall, CPU of the process tree:")
    for what, title in (("study", f"{n_cases}-case study"), ("start", "pool start alone (2 Hertz cases)")):
        for label, *_ in paths:
            key = f"{what}_{label}"
            best = {m: min(t[key][m] for t in rounds) for m in ("run_s", "process_s", "cpu_s")}
            results[key] = best
            line = f"  {title:>34}, {label:>10}: {best['run_s']:6.2f} / {best['process_s']:6.2f} s, {best['cpu_s']:5.1f} s CPU"
            if label != "forkserver":
                ratios = {m: statistics.median(t[key][m] / t[f"{what}_forkserver"][m] for t in rounds)
                          for m in ("process_s", "cpu_s")}
                results[f"{key}_ratio"] = ratios
                line += f"  ({ratios['process_s']:.2f}x the process wall, {ratios['cpu_s']:.2f}x the CPU of forkserver)"
            print(line)
    for label, *_ in paths[1:]:
        diff, n = results[f"pressures_forkserver_vs_{label}"]
        print(f"  max |Δp|/p_max, {label} against forkserver: {diff:.2e} over {n} patches"
              + (f" (reference {reference})" if label == "reference" else ""))


def one_case_part(loads: list[float], results: dict) -> None:
    """Part 1 of the module doc, printed and into ``results``."""
    part = one_case((10.0, loads[0]))
    results["one_case"] = part
    print("one case (y = 3 mm, 10 kN, 0.2 mm cells; patches side/nx/ny/iterations "
          f"{part['cold_patches']}):")
    print(f"  roll {1e3 * part['roll_wall_s']:.0f} ms ({1e3 * part['roll_cpu_s']:.0f} ms CPU), contact search {1e3 * part['search_wall_s']:.0f} ms and "
          f"patch gaps {1e3 * part['gaps_wall_s']:.0f} ms (both wheels), the grid's spectra "
          f"{1e3 * part['spectrum_wall_s']:.1f} ms")
    print(f"  one kernel launch on the {part['cold_patches'][0][1]} × {part['cold_patches'][0][2]} grid: "
          f"update_direction {1e6 * part['launch_update_direction_s']:.0f} µs, rescale_and_mask "
          f"{1e6 * part['launch_rescale_and_mask_s']:.0f} µs; update_direction's update in numpy "
          f"{1e6 * part['numpy_update_direction_s']:.0f} µs")
    for label in ("cold", "load_step"):
        print(f"  {label:>9}: case {1e3 * part[f'{label}_case_wall_s']:.0f} ms wall "
              f"({1e3 * part[f'{label}_case_cpu_s']:.0f} ms CPU), of which grid solves "
              f"{1e3 * part[f'{label}_solve_grid_wall_s']:.1f} ms")

    warm = warm_starts(loads)
    results["warm_starts"] = warm
    print(f"  warm starts along the load steps (not taken): iterations {warm['warm_iterations']['cold']} cold → "
          f"{warm['warm_iterations']['warm']} warm, solve time {warm['warm_solve_s']['cold']:.3f} → "
          f"{warm['warm_solve_s']['warm']:.3f} s, max |Δp|/p_max {warm['warm_max_dp']:.1e}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference-commit", default="d0f44d0", help="the version to compare with ('' for none)")
    ap.add_argument("--repeat", type=int, default=2, help="rounds of study runs (0: the one case only)")
    ap.add_argument("--loads", default="5:14:1", help="load steps [kN per wheel], START:STOP:STEP or a comma list")
    ap.add_argument("--study-only", action="store_true", help="parts 2 and 3 only (not the one case taken apart)")
    ap.add_argument("--json", default="out/bench_small.json")
    args = ap.parse_args()
    if ":" in args.loads:
        a, b, s = (float(v) for v in args.loads.split(":"))
        loads = [a + k * s for k in range(int(round((b - a) / s)) + 1)]
    else:
        loads = [float(v) for v in args.loads.split(",")]
    results: dict = {"cpus": os.cpu_count(), "load_average_start": load_average(), "loads_kN": loads}

    if not args.study_only:
        one_case_part(loads, results)
    if args.repeat > 0:
        study_rounds(args, loads, results)
    write_results(results, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
