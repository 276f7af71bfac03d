"""tcontact's grid solver side by side with the numpy baseline, Tamaas and ContactMechanics, in one run.

    .venv/bin/python benchmarks/bench_peers.py [--sizes 256,512,1024] [--all] [--quick]
        [--tol 1e-8] [--methods tcontact,numpy,tamaas,contactmechanics] [--repeat 1] [--timeout 3600]
        [--backed-memory-mib M]

The same discrete problem for every method (see benchmarks/peers.py): the Hertz gap of the
460/300 case (and 300/300 with --all) at Q = 100 kN, two steel bodies, sampled on the cell
centres of tcontact's grid with N cells along the longer side of a window 1.25× the Hertz
ellipse, non-periodic, load-controlled, equal stopping tolerance.

Each solve runs in a fresh Python process, so that its peak memory (ru_maxrss of that process)
is its own and no method inherits another's caches; the process imports its package and, for
tcontact, compiles the kernels before the clock starts. The clock covers everything from the
gap array to the pressure field, the influence coefficients and their transform included.

Printed (markdown): wall time (best of --repeat) and the CPU time of that solve (all threads of
the process: on a machine shared with other jobs it moves less than the wall time), iterations, p_max and area errors against
exact Hertz, peak RSS of the process and its rise during the solve, the time over tcontact's,
and the distance of each solution from tcontact's (p_max, contact-cell count, max |Δp| / p_max):
all must agree to AGREEMENT or the timings compare different problems (exit status 1).
--quick: one small size (128) of the 460/300 case. --backed-memory-mib M: before every solve's
process, whatever its method, a process writes M MiB, so that each finds the VM's memory backed
(benchmarks/backed_memory.py; default 0, the machine as it is).
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import backed_memory
import numpy as np
import peers

from tcontact import hertz_exact

METHODS = ("tcontact", "numpy", "tamaas", "contactmechanics")
AGREEMENT = 1e-4  # relative p_max and area difference from tcontact's solution still "the same solution"


def _rss_mib() -> float:
    """Peak resident set size of this process so far [MiB] (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_worker(args: argparse.Namespace) -> None:
    """One method, one problem, in this (fresh) process; writes result.json and pressure.npy to --out."""
    out = Path(args.out)
    problem = peers.hertz_problem(*peers.CASES[args.case], args.cells)
    peers.preload(args.worker)
    rss_before = _rss_mib()
    times, cpu_times = [], []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        sol = peers.SOLVERS[args.worker](problem, args.tol)
        times.append(time.perf_counter() - t0)
        cpu_times.append(time.process_time() - c0)
    rss_after = _rss_mib()
    np.save(out / "pressure.npy", sol.pressure)
    record = {
        "times_s": times, "cpu_times_s": cpu_times, "iterations": sol.iterations, "converged": sol.converged,
        "rss_before_MiB": rss_before, "rss_peak_MiB": rss_after,
    }
    (out / "result.json").write_text(json.dumps(record))


def run_one(method: str, case: str, cells: int, args: argparse.Namespace) -> dict:
    """Solve in a fresh subprocess; returns its record plus the pressure, or an 'error' entry."""
    backed_memory.back_memory(args.backed_memory_mib)
    with tempfile.TemporaryDirectory(prefix="bench_peers_") as tmp:
        cmd = [sys.executable, __file__, "--worker", method, "--case", case, "--cells", str(cells),
               "--tol", repr(args.tol), "--repeat", str(args.repeat), "--out", tmp]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
        except subprocess.TimeoutExpired:
            return {"error": f"timeout {args.timeout:g} s"}
        result = Path(tmp) / "result.json"
        if proc.returncode != 0 or not result.exists():
            lines = (proc.stderr or proc.stdout).strip().splitlines()
            return {"error": lines[-1] if lines else f"exit status {proc.returncode}"}
        record = json.loads(result.read_text())
        record["pressure"] = np.load(Path(tmp) / "pressure.npy")
    return record


def _machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}, {cpu}, {os.cpu_count()} logical CPUs"


def _header(args: argparse.Namespace, methods: list[str]) -> list[str]:
    threads = {k: os.environ[k] for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "TI_CPU_MAX_NUM_THREADS")
               if k in os.environ}
    versions = ", ".join(f"{m} {peers.version(m)}" for m in methods if m not in ("tcontact", "numpy"))
    if "tamaas" in methods:
        import tamaas

        versions += f" (backend {tamaas.TamaasInfo.backend}, MPI {tamaas.TamaasInfo.has_mpi})"
    return [
        f"- date: {dt.datetime.now(dt.timezone.utc):%Y-%m-%d %H:%M} UTC; machine: {_machine()}",
        f"- python {platform.python_version()}, numpy {np.__version__}, "
        f"taichi {peers.version('taichi')}, "
        f"tcontact {peers.version('tcontact')}" + (f", {versions}" if versions else ""),
        f"- thread settings: {threads or 'library defaults'}; tolerance {args.tol:g} (see benchmarks/peers.py)",
        "- command: `.venv/bin/python benchmarks/bench_peers.py " + " ".join(sys.argv[1:]) + "`",
    ]


def _fmt(v: float, spec: str, suffix: str = "") -> str:
    return format(v, spec) + suffix if np.isfinite(v) else "–"


def _compare_one(case: str, n: int, methods: list[str], args: argparse.Namespace, disagreements: list[str]) -> dict:
    """Solve one problem with every method, print its rows; return time ratios, append disagreements."""
    rx, ry = peers.CASES[case]
    problem = peers.hertz_problem(rx, ry, n)
    hz = hertz_exact(*problem.gap.curvatures, problem.load, problem.e_star)
    records = {m: run_one(m, case, n, args) for m in methods}
    ref_name = "tcontact" if "error" not in records.get("tcontact", {"error": 1}) else None
    ref = None
    if ref_name:
        rec = records[ref_name]
        ref = peers.Solution(ref_name, rec["pressure"], rec["iterations"], rec["converged"])
    t_ref = min(records[ref_name]["times_s"]) if ref_name else float("nan")
    row_ratios: dict[str, float] = {}
    for m in methods:
        rec = records[m]
        head = [case, n, f"{problem.shape[1]}×{problem.shape[0]}", m]
        if "error" in rec:
            print("| " + " | ".join(str(v) for v in head + [f"failed: {rec['error']}"] + ["–"] * 10) + " |",
                  flush=True)
            continue
        sol = peers.Solution(m, rec["pressure"], rec["iterations"], rec["converged"])
        t = min(rec["times_s"])
        ratio = t / t_ref
        row_ratios[m] = ratio
        agree = peers.agreement(sol, ref) if ref is not None else {"p_max": np.nan, "area": np.nan,
                                                                 "field": np.nan}
        ok_area = abs(agree["area"]) * ref.contact_cells() <= max(1.0, AGREEMENT * ref.contact_cells()) \
            if ref is not None else True
        if ref is not None and (abs(agree["p_max"]) > AGREEMENT or not ok_area):
            disagreements.append(f"{case} N={n} {m}: Δp_max {agree['p_max']:+.2e}, Δarea {agree['area']:+.2e}")
        its = f"{sol.iterations}" + ("" if sol.converged else " (not converged)")
        row = head + [
            f"{t:.3f}", f"{rec['cpu_times_s'][int(np.argmin(rec['times_s']))]:.3f}", its,
            f"{sol.p_max() / hz.p_max - 1:+.2e}",
            f"{sol.contact_cells() * problem.cell_area / hz.area - 1:+.2e}",
            f"{rec['rss_peak_MiB']:.0f}", f"{rec['rss_peak_MiB'] - rec['rss_before_MiB']:.0f}",
            _fmt(ratio, ".2f", "×"), _fmt(agree["p_max"], "+.1e"), _fmt(agree["area"], "+.1e"),
            _fmt(agree["field"], ".1e"),
        ]
        print("| " + " | ".join(str(v) for v in row) + " |", flush=True)
    return row_ratios


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="256,512,1024", help="cells N along the longer side, comma-separated")
    ap.add_argument("--all", action="store_true", help="also the 300/300 case")
    ap.add_argument("--quick", action="store_true", help="one small size (128), 460/300 only")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--repeat", type=int, default=1, help="solves per process; the best time is reported")
    ap.add_argument("--timeout", type=float, default=3600.0, help="seconds per solve process")
    backed_memory.add_option(ap)
    # Internal: one solve in a fresh process.
    ap.add_argument("--worker", choices=METHODS, help=argparse.SUPPRESS)
    ap.add_argument("--case", default="460/300", help=argparse.SUPPRESS)
    ap.add_argument("--cells", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    backed_memory.checked(ap, args.backed_memory_mib)
    if args.worker:
        run_worker(args)
        return

    sizes = [128] if args.quick else [int(s) for s in args.sizes.split(",")]
    cases = ["460/300"] + (["300/300"] if args.all and not args.quick else [])
    methods = [m.strip() for m in args.methods.split(",")]
    unknown = set(methods) - set(METHODS)
    if unknown:
        ap.error(f"unknown methods {sorted(unknown)}; choose from {', '.join(METHODS)}")
    missing = [m for m in methods if not peers.available(m)]
    methods = [m for m in methods if m not in missing]

    print("\n".join(_header(args, methods)))
    if missing:
        print(f"- not installed (pip install -e '.[bench]'): {', '.join(missing)}")
    print()
    cols = ["case", "N", "cells", "method", "time [s]", "CPU [s]", "its", "Δp_max Hertz", "Δarea Hertz", "peak RSS [MiB]",
            "solve +RSS [MiB]", "time / tcontact", "Δp_max vs tc", "Δarea vs tc", "max abs Δp / p_max vs tc"]
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols), flush=True)

    ratios: list[tuple[str, int, dict[str, float]]] = []
    disagreements: list[str] = []
    for case in cases:
        for n in sizes:
            ratios.append((case, n, _compare_one(case, n, methods, args, disagreements)))

    others = [m for m in methods if m != "tcontact"]
    if "tcontact" in methods and others:
        print("\nTime over tcontact's (same run):\n")
        print("| case | N | " + " | ".join(f"{m}/tcontact" for m in others) + " |")
        print("|" + "---|" * (2 + len(others)))
        for case, n, r in ratios:
            print(f"| {case} | {n} | " + " | ".join(_fmt(r.get(m, np.nan), ".2f", "×") for m in others) + " |")
    if disagreements:
        print(f"\nDIFFERENT SOLUTIONS (beyond {AGREEMENT:g} relative): the timings do not compare like with like:")
        print("\n".join("- " + d for d in disagreements))
        sys.exit(1)


if __name__ == "__main__":
    main()
