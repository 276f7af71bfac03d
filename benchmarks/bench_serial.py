"""Serialized against parallel Taichi kernel loops on the CPU (issue 17), full solves side by side.

    .venv/bin/python benchmarks/bench_serial.py [--threads 2] [--sizes 64,128,256,512,1024]
        [--repeat 3] [--workers-at 1024] [--tangential 8,16,32] [--baseline-src DIR [--calls 50]]
        [--passes 771x1024,1543x2048] [--json out/bench_serial.json]

Every part runs with ``--threads`` Taichi CPU threads (``TI_CPU_MAX_NUM_THREADS``; the study
pool's workers run with 1). In this order:
0. With ``--baseline-src DIR``, before/after: the small patch of 1. solved ``--calls`` times in
   a fresh process of this tree (its default loop policy) and of the tree DIR (e.g. the
   previous commit, ``git archive main | tar -x -C DIR``; its kernels/ and viz/ linked into its
   tcontact/ as bench_floor.py does), the two alternating for ``--repeat`` rounds; best,
   median and mean wall time and CPU time per solve of the best round, and max |Δp|/p_max.
In one process:
1. the small S1002/60E1 patch of ``bench_small.py`` (y = 3 mm, 10 kN, 0.2 mm cells: the first
   patch of the first wheel, its grid solve with load control), and
2. Hertz 460/300 at 100 kN with N cells along the longer side (``GridSettings(cells=N)``,
   automatic multilevel start, tolerance 1e-8, as bench_floor.py),
   each solved with every kernel loop parallel (``backend.SERIAL_BELOW_CELLS = 0``) and every
   loop serial (``SERIAL_BELOW_CELLS`` above any grid), the two modes alternating solve by
   solve; best and median wall time of ``--repeat`` (more for the small patch) and the process
   (CPU) time of the best, the ratios parallel/serial, and max |Δp| / p_max between the modes.
3. At the sizes of ``--workers-at``, serial kernels, scipy.fft with 1 and with 2 workers
   (``transforms.THREADED_FROM`` moved above and below the padded grid), alternating.
4. Kalker's exact tangential solve (Newton, nested start) on a Hertz patch (a/b ≈ 1.5,
   100 kN, creepages ξ = 1e-3, η = 5e-4, φ = 2 1/m, μ = 0.3: partial slip with spin) at
   ``--tangential`` cells per semi-axis, both loop modes alternating.
5. With ``--passes``: single launches of two solver kernels (``step_and_project``,
   ``rescale_and_mask``) on random fields of those (ny)x(nx) shapes, both modes
   alternating call by call, best of 5 (20 below 10^6 cells) [ms].

Kernels are compiled and kernel spectra cached by a first solve in each mode, outside the clock.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from tcontact import STEEL, GridSettings, QuadraticGap, backend, combined_modulus, solve_grid
from tcontact.halfspace import transforms

HERE = Path(__file__).resolve().parent
#: The command line, parsed by main() (the before/after children import this module).
ARGS = argparse.Namespace()


def parse() -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2, help="Taichi CPU threads (TI_CPU_MAX_NUM_THREADS)")
    ap.add_argument("--sizes", default="64,128,256,512,1024")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--workers-at", default="1024", help="sizes N at which to compare FFT workers 1 and 2")
    ap.add_argument("--tangential", default="8,16,32", help="cells per semi-axis of the tangential solves")
    ap.add_argument("--passes", default="", help="(ny)x(nx) shapes of the single-kernel timings")
    ap.add_argument("--baseline-src", help="source tree to compare the small patch with (before/after)")
    ap.add_argument("--calls", type=int, default=50, help="solves per process of the before/after comparison")
    ap.add_argument("--json", help="write the records here")
    return ap.parse_args()

ALWAYS, NEVER = 1 << 62, 0


def small_patch():
    """The gap, E* [Pa], load [N] and settings of bench_small.py's y = 3 mm, 10 kN case (first patch)."""
    sys.path.insert(0, str(HERE))
    from bench_small import study_mapping

    from tcontact.geometry import wheelset
    from tcontact.geometry.gap import wheel_rail_patches
    from tcontact.geometry.installation import Installation
    from tcontact.sweep import study_from_mapping

    try:
        from tcontact.casework import wheel_rail as wr
    except ImportError:  # a --baseline-src tree from before tcontact.casework (issue 17)
        from tcontact.sweep import wheel_rail as wr

    case = [c for c in study_from_mapping(study_mapping([10])).cases() if abs(c.wheelset[0] - 3e-3) < 1e-12][0]
    position = wr.wheelset_position(case)
    wheel, rail = wr.profiles_of(case)
    search = wheelset.wheel_search(wheel, rail, Installation(), wheelset.side_position(wheelset.SIDES[0], position))
    patch = wheel_rail_patches(search, 10e3, case.e_star)[0]
    return patch.gap, case.e_star, 10e3, case.grid.settings()


CHILD = r"""
import json, statistics, sys, time
import numpy as np
sys.path.insert(0, sys.argv[3])
import bench_serial
import tcontact
from tcontact.normal.grid import solve_grid, warm_up
warm_up()
gap, e_star, load, settings = bench_serial.small_patch()
res = solve_grid(gap, e_star, load=load, settings=settings)
times, c0 = [], time.process_time()
for _ in range(int(sys.argv[1])):
    t0 = time.perf_counter()
    res = solve_grid(gap, e_star, load=load, settings=settings)
    times.append(time.perf_counter() - t0)
cpu = (time.process_time() - c0) / len(times)
np.save(sys.argv[2], res.pressure.pressure)
print(json.dumps({"best_ms": min(times) * 1e3, "median_ms": statistics.median(times) * 1e3,
                  "mean_ms": sum(times) / len(times) * 1e3, "cpu_ms": cpu * 1e3, "src": tcontact.__file__}))
"""


def before_after(src: str) -> dict:
    """The small patch in fresh processes of this tree and of ``src``, alternating (see the module doc)."""
    from bench_floor import link_package_dirs

    base = Path(src).resolve()
    link_package_dirs(base)
    here = HERE.parent
    env = dict(os.environ, TI_CPU_MAX_NUM_THREADS=str(ARGS.threads))
    runs = {"this": [], "baseline": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(ARGS.repeat):
            for name, root in (("this", here), ("baseline", base)):
                child_env = dict(env, PYTHONPATH=str(root)) if name == "baseline" else env
                out = subprocess.run([sys.executable, "-c", CHILD, str(ARGS.calls), f"{tmp}/{name}.npy", str(HERE)],
                                     capture_output=True, text=True, env=child_env, cwd=root, check=True)
                record = json.loads(out.stdout.strip().splitlines()[-1])
                if not Path(record["src"]).resolve().is_relative_to(root):
                    raise SystemExit(f"the {name} run imported {record['src']}, not from {root}")
                runs[name].append(record)
        p, q = np.load(f"{tmp}/this.npy"), np.load(f"{tmp}/baseline.npy")
    best = {name: min(r, key=lambda rec: rec["best_ms"]) for name, r in runs.items()}
    return {"rounds": runs, "best": best, "max_dp": float(np.abs(p - q).max() / q.max())}


def single_passes(ny: int, nx: int) -> dict:
    """Best time [ms] of one launch of two solver kernels on (ny, nx) fields, per loop mode."""
    from tcontact.kernels import projection

    rng = np.random.default_rng(0)
    fields = rng.random((projection.N_FIELDS, ny, nx))
    delta = rng.random((ny, nx))
    padded = rng.random((ny, transforms.padded_shape(ny, nx)[1]))
    sums = np.zeros((ny + 1, projection.N_SCALARS))
    sums[-1, projection.N_CONTACT] = 1.0
    kernels = {
        "step_and_project": lambda serial: projection.step_and_project(padded, 0.5, fields, delta, delta, sums, serial),
        "rescale_and_mask": lambda serial: projection.rescale_and_mask(fields, delta, 1, delta, 1.0, delta, 0.0, 0.0, delta, sums,
                                                                         serial),
    }
    out = {}
    for name, kernel in kernels.items():
        times = {False: [], True: []}
        kernel(False), kernel(True)  # compile
        for _ in range(20 if ny * nx < 10**6 else 5):
            for serial in (False, True):
                t0 = time.perf_counter()
                kernel(serial)
                times[serial].append(time.perf_counter() - t0)
        out[name] = {"parallel_ms": min(times[False]) * 1e3, "serial_ms": min(times[True]) * 1e3}
    return out


def normal_solve(gap, e_star, load, settings):
    """A grid solve as (pressure (ny, nx) [Pa], iterations)."""
    res = solve_grid(gap, e_star, load=load, settings=settings)
    return res.pressure.pressure, res.convergence.iterations


def tangential_solve(normal, cells):
    """Kalker's exact tangential solve of part 4 as (q_x (ny, nx) [Pa], Newton steps)."""
    from tcontact.tangential import TangentialSettings, solve_tangential

    res = solve_tangential(normal, (1e-3, 5e-4, 2.0), 0.3, settings=TangentialSettings(cells_per_semi_axis=cells))
    return res.traction[0], res.iterations


def alternate(solve, modes: dict, repeat: int) -> dict:
    """Run ``solve()`` under each mode (a function that sets it up) in turn, ``repeat`` rounds.

    Best and median wall time and the process time of the best, per mode [ms]; the field
    ``solve`` returns is compared between the two modes (max |Δ| / max).
    """
    times, field, its = {}, {}, {}
    for name, setup in modes.items():
        setup()
        field[name], its[name] = solve()  # compile, cache
        times[name] = []
    for _ in range(repeat):
        for name, setup in modes.items():
            setup()
            t0, c0 = time.perf_counter(), time.process_time()
            solve()
            times[name].append((time.perf_counter() - t0, time.process_time() - c0))
    names = list(modes)
    a, b = field[names[0]], field[names[1]]
    out = {"cells": list(a.shape[::-1]), "its": its[names[0]], "max_dp": float(np.abs(a - b).max() / np.abs(a).max())}
    for name in names:
        best = min(times[name])
        out[f"{name}_ms"], out[f"{name}_cpu_ms"] = best[0] * 1e3, best[1] * 1e3
        out[f"{name}_median_ms"] = float(np.median([t[0] for t in times[name]])) * 1e3
    return out


def loop_modes() -> dict:
    return {"parallel": lambda: setattr(backend, "SERIAL_BELOW_CELLS", NEVER),
            "serial": lambda: setattr(backend, "SERIAL_BELOW_CELLS", ALWAYS)}


def worker_modes() -> dict:
    def workers(n):
        def setup():
            backend.SERIAL_BELOW_CELLS = ALWAYS
            transforms.THREADED_FROM = 1 if n > 1 else ALWAYS
        return setup
    return {"fft_1": workers(1), "fft_2": workers(2)}


def print_row(label: str, r: dict, a: str, b: str) -> None:
    print(f"| {label} | {r['cells'][0]}×{r['cells'][1]} | {r['its']} | "
          f"{r[a + '_ms']:.1f} / {r[a + '_median_ms']:.1f} / {r[a + '_cpu_ms']:.1f} | "
          f"{r[b + '_ms']:.1f} / {r[b + '_median_ms']:.1f} / {r[b + '_cpu_ms']:.1f} | {r[a + '_ms'] / r[b + '_ms']:.2f}× | "
          f"{r[a + '_median_ms'] / r[b + '_median_ms']:.2f}× | {r[a + '_cpu_ms'] / r[b + '_cpu_ms']:.2f}× | "
          f"{r['max_dp']:.1e} |", flush=True)


def header(a: str, b: str) -> None:
    print(f"| case | cells | its | {a} best / median / CPU [ms] | {b} best / median / CPU [ms] | {a}/{b} best | "
          f"median | CPU | max Δ/max |")
    print("|---|---|---|---|---|---|---|---|---|")


def main() -> int:
    ARGS.__dict__.update(vars(parse()))
    os.environ["TI_CPU_MAX_NUM_THREADS"] = str(ARGS.threads)  # read by ti.init
    os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
    backend.ensure_initialized("cpu")
    e_star = combined_modulus(STEEL, STEEL)
    threshold = backend.SERIAL_BELOW_CELLS
    records = {"threads": ARGS.threads, "load_average": os.getloadavg(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    print(f"{records['date']}, Taichi CPU threads {ARGS.threads}, load average {records['load_average'][0]:.2f}")
    if ARGS.baseline_src:
        r = before_after(ARGS.baseline_src)
        records["before_after"] = r
        print(f"before/after, small patch, {ARGS.calls} solves a process, best of {ARGS.repeat} rounds")
        print("| tree | best [ms] | median [ms] | mean [ms] | CPU [ms] |\n|---|---|---|---|---|")
        for name, rec in r["best"].items():
            print(f"| {name} | {rec['best_ms']:.1f} | {rec['median_ms']:.1f} | {rec['mean_ms']:.1f} | {rec['cpu_ms']:.1f} |")
        ratios = [b["cpu_ms"] / t["cpu_ms"] for t, b in zip(r["rounds"]["this"], r["rounds"]["baseline"])]
        print(f"CPU baseline/this per round: {', '.join(f'{x:.2f}×' for x in ratios)}; max |Δp|/p_max {r['max_dp']:.1e}\n")
    header("parallel", "serial")
    small = small_patch()
    r = alternate(lambda: normal_solve(*small), loop_modes(), max(10, 10 * ARGS.repeat))
    records["small_patch"] = r
    print_row("S1002/60E1 y = 3 mm, 10 kN, 0.2 mm", r, "parallel", "serial")
    hertz = QuadraticGap(0.46, 0.3)
    records["hertz"] = {}
    for n in (int(s) for s in ARGS.sizes.split(",") if s):
        problem = (hertz, e_star, 100e3, GridSettings(cells=n))
        r = alternate(lambda p=problem: normal_solve(*p), loop_modes(), ARGS.repeat if n >= 512 else 3 * ARGS.repeat)
        records["hertz"][n] = r
        print_row(f"Hertz 460/300 N = {n}", r, "parallel", "serial")
    records["fft_workers"] = {}
    sizes = [int(s) for s in ARGS.workers_at.split(",") if s]
    if sizes:
        print("\nserial kernels; scipy.fft workers 1 against 2")
        header("fft_1", "fft_2")
    threaded_from = transforms.THREADED_FROM
    for n in sizes:
        problem = (hertz, e_star, 100e3, GridSettings(cells=n))
        r = alternate(lambda p=problem: normal_solve(*p), worker_modes(), ARGS.repeat)
        records["fft_workers"][n] = r
        print_row(f"Hertz 460/300 N = {n}", r, "fft_1", "fft_2")
    transforms.THREADED_FROM, backend.SERIAL_BELOW_CELLS = threaded_from, threshold
    from tcontact import hertz_exact

    curvature = 1 / (2 * 0.46)
    normal = hertz_exact(curvature, curvature * 1.5**1.5, 1e5, e_star).to_result()
    records["tangential"] = {}
    sizes = [int(s) for s in ARGS.tangential.split(",") if s]
    if sizes:
        print("\nKalker's exact tangential solve (Newton), Hertz patch a/b ≈ 1.5, partial slip with spin")
        header("parallel", "serial")
    for n in sizes:
        r = alternate(lambda n=n: tangential_solve(normal, n), loop_modes(), 3 * ARGS.repeat)
        records["tangential"][n] = r
        print_row(f"{n} cells per semi-axis", r, "parallel", "serial")
    backend.SERIAL_BELOW_CELLS = threshold
    records["passes"] = {}
    for shape in (s for s in ARGS.passes.split(",") if s):
        ny, nx = (int(v) for v in shape.split("x"))
        records["passes"][shape] = r = single_passes(ny, nx)
        print(f"{ny}×{nx}: " + "; ".join(f"{k} parallel {v['parallel_ms']:.2f} ms, serial {v['serial_ms']:.2f} ms"
                                         for k, v in r.items()), flush=True)
    if ARGS.json:
        with open(ARGS.json, "w") as fh:
            json.dump(records, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
