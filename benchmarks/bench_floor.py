"""The transform floor of the grid solver: each solve as a multiple of (transform pairs used × one pair's time).

    .venv/bin/python benchmarks/bench_floor.py [--sizes 64,256,512,1024] [--cases hertz-460/300,...]
        [--controls load,approach] [--repeat 3] [--one-core] [--baseline-src DIR] [--rounds R]
        [--backed-memory-mib M]

Cases as in bench_iterations.py: Hertz 460/300 at 100 kN and the S1002/UIC60 patches at lateral
shifts 0 and +3 mm (first patch); N cells along the longer side of the window (1.25× the
estimated patch), automatic multilevel start, tolerance 1e-8. ``--controls`` (default ``load``):
``load`` prescribes the force (100 kN; the S1002/UIC60 patch's own share), ``approach`` the Hertz
approach δ of that force for the gap's curvatures (closed form, ``hertz_exact``), so both
controls solve nearly the same patch on the same window (the gap's window for the load that
Hertz gives δ: that very force). A size may also be ``NXxNY``: exactly NX × NY cells (cells
then need not be square), e.g. ``--sizes 71x81,143x163,287x323,575x647``, the grids of CONTACT's
normal test problems quoted in issue 17 with CONTACT's single-thread times. ``--one-core``
runs every child on one core (its CPU affinity set to the first allowed core, so the transforms
take one thread, and ``TI_CPU_MAX_NUM_THREADS=1`` for Taichi): a single-thread comparison.

Per case and N, in a fresh subprocess (so peak RSS is that solve's process):
- pair f64 / f32 [ms]: one zero-padded forward + inverse transform of the fine grid as the
  solve runs it, ``DCFFTConvolution.padded_product`` (the real spectral multiply included; the
  transform library in use, ``DCFFTConvolution.transform``, picks the library per precision and
  size), of a float64 and of a float32 field (best of 20, or of as many as fit in 2 s, at least
  3); in trees without ``padded_product``, ``transform.forward`` + ``inverse`` without the multiply;
- time / CPU [ms]: wall and process time of the whole solve (best of --repeat), kernels compiled
  and the kernel spectra of its grids cached by the first solve;
- cold time / CPU / system [ms]: the same for that first solve of the process (every kernel
  instance loaded beforehand by ``grid.warm_up()`` where the tree has it; the Love kernels and
  their spectra built and the transforms' buffers made in the clock, as in bench_peers.py), and the part of
  its CPU time spent in the operating system (``getrusage`` ``ru_stime``: mostly page faults of
  the memory the process touches for the first time);
- its: fine-level iterations; all: iterations on every level of the multilevel start;
- pairs: transform pairs of the whole solve (every ``padded_product``, or ``apply`` and
  ``apply_inverse`` in code without it; coarse
  levels counted at their own size as a fraction of the fine pair: Σ pairs·(cells/fine cells));
  in trees with the circulant preconditioner (``DCFFTConvolution.circulant_shape``) its pairs,
  on the unpadded circulant grid, are counted apart ("C⁻¹") and timed apart ("C⁻¹" in the pair
  column, in the precision the solve used);
  fine pairs/it: pairs of either kind on the fine grid per fine-level iteration (the final u = K p included);
- floor [ms] = Σ pairs × pair time, per kind and precision; × floor = time / floor;
- pairs in a solve [ms]: the wall time of the same pairs summed over the instrumented solve,
  as they run between the solver's kernels (their caches shared with the kernels' passes, so
  above the floor's best-of pairs); × those = time / that: what the kernels and the rest add;
- launches: Taichi kernel launches of the solve (all levels).
Counting runs in a separate, instrumented solve; the timed solves are not instrumented.

--baseline-src DIR runs the same children against another source tree (e.g. the previous
commit: ``git archive main | tar -x -C DIR``; its ``kernels/`` and ``viz/`` are linked as
``DIR/tcontact/kernels`` and ``DIR/tcontact/viz`` where those are missing, since the editable
install maps ``tcontact.kernels`` to this tree's ``kernels/``, and a child whose ``tcontact`` or
``tcontact.kernels`` came from outside DIR is reported as failed) in the same run and adds its wall and CPU time, the ratios baseline/this, and max |Δp| / p_max
between the two solutions. On a machine shared with other jobs the CPU ratio is the steadier one.
--rounds R runs both trees R times per row, alternating which goes first, and reports each
tree's fastest round and the ratio of every round (the VM's speed drifts by tens of per cent
within minutes: a single pair of children can land in different phases).
--backed-memory-mib M runs, right before each child, a process that writes M MiB and exits, so
that the child's cold solve finds the VM's memory backed (benchmarks/backed_memory.py).
Default 0: the machine as it is.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import backed_memory
import numpy as np

CHILD = r"""
import inspect, json, resource, sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid
import tcontact.halfspace.convolution as hc
import tcontact.kernels.convolution as kc
import tcontact.kernels.projection as kproj
case, size, repeat, out, control = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
n = tuple(int(v) for v in size.split("x")) if "x" in size else int(size)
e_star = combined_modulus(STEEL, STEEL)
if case == "hertz-460/300":
    gap, load = QuadraticGap(0.46, 0.3), 100e3
else:
    from tcontact.geometry import Installation, s1002, uic60, wheel_rail_problems
    shift = float(case.split("shift")[1]) * 1e-3
    _, problem = wheel_rail_problems(s1002(), uic60(), Installation(shift=shift), 100e3, e_star)[0]
    gap, load = problem.gap, problem.load
settings = GridSettings(cells=n)
if control == "approach":
    from tcontact.normal.hertz import hertz_exact
    prescribed = {"approach": hertz_exact(*gap.curvatures, load, e_star).approach}
else:
    prescribed = {"load": load}
solve_grid(QuadraticGap(0.3, 0.3), e_star, load=1e5, settings=GridSettings(cells=16))  # JIT warm-up
import tcontact.normal.grid as tgrid
if hasattr(tgrid, "warm_up"):
    tgrid.warm_up()  # every kernel instance (a large grid's parallel ones too), as bench_peers.py does
t0, c0, s0 = time.perf_counter(), time.process_time(), resource.getrusage(resource.RUSAGE_SELF).ru_stime
res = solve_grid(gap, e_star, **prescribed, settings=settings)  # cold: builds and caches the kernel spectra
cold = (time.perf_counter() - t0, time.process_time() - c0, resource.getrusage(resource.RUSAGE_SELF).ru_stime - s0)
fine = res.pressure.shape
times, cpus = [], []
for _ in range(repeat):
    t0, c0 = time.perf_counter(), time.process_time()
    solve_grid(gap, e_star, **prescribed, settings=settings)
    times.append(time.perf_counter() - t0)
    cpus.append(time.process_time() - c0)
conv = hc.DCFFTConvolution(fine[0], fine[1], res.pressure.x[1] - res.pressure.x[0],
                           res.pressure.y[1] - res.pressure.y[0], e_star)
def pair_time(dtype, inverse):  # best time of one fine pair (with inverse: the preconditioner's, on its grid)
    field = np.random.default_rng(0).random(fine).astype(dtype)
    times = []
    while len(times) < 3 or (len(times) < 20 and sum(times) < 2.0):
        t0 = time.perf_counter()
        if hasattr(conv, "padded_product"):
            conv.padded_product(field, inverse=inverse)
        else:
            conv.transform.inverse(conv.transform.forward(field, conv.padded_shape), conv.padded_shape, fine)
        times.append(time.perf_counter() - t0)
    return min(times)
pair = {f"{kind}{dtype}": pair_time(dtype, kind == "pc") for kind in ("", "pc") for dtype in ("float64", "float32")}
# Instrumented solve: count transform pairs (weighted by grid size), iterations, kernel launches.
# A counted kernel keeps the kernel's signature but not Taichi's internals, so the solver's
# kernel launchers (tcontact.kernels.launch, where the tree has it) take the ordinary call
# through the counter in this solve only.
count = {"float64": 0.0, "float32": 0.0, "pcfloat64": 0.0, "pcfloat32": 0.0, "fine_pairs": 0, "its": 0, "launches": 0,
         "pairs_s": 0.0}
def counting(fn, key=None):
    def wrapped(*a, **k):
        count["launches"] += key is None
        if key == "pairs":
            inverse = bool(k.get("inverse", a[2] if len(a) > 2 else False)) and hasattr(a[0], "circulant_shape")
            count[("pc" if inverse else "") + str(a[1].dtype)] += a[0].ny * a[0].nx / (fine[0] * fine[1])
            count["fine_pairs"] += (a[0].ny, a[0].nx) == fine
            t0 = time.perf_counter()
            result = fn(*a, **k)
            count["pairs_s"] += time.perf_counter() - t0  # the pairs as they run inside a solve
            return result
        elif key:
            count[key] += 1
        return fn(*a, **k)
    if key is None:
        wrapped.__signature__ = inspect.signature(fn)
    return wrapped
# One transform pair per padded_product (per apply / apply_inverse in code without it).
pair_methods = ("padded_product",) if hasattr(hc.DCFFTConvolution, "padded_product") else ("apply", "apply_inverse")
for name in pair_methods:
    setattr(hc.DCFFTConvolution, name, counting(getattr(hc.DCFFTConvolution, name), "pairs"))
for mod in (kproj, kc, hc):
    for name, obj in list(vars(mod).items()):
        if hasattr(obj, "_primal"):  # a @ti.kernel
            setattr(mod, name, counting(obj))
# One launch of the step kernel per iteration (update_pressure in trees before it was fused into step_and_project).
step_name = "step_and_project" if hasattr(kproj, "step_and_project") else "update_pressure"
def counting_steps(f):
    def step(*a):
        count["its"] += 1
        return f(*a)
    step.__signature__ = inspect.signature(f)
    return step
setattr(kproj, step_name, counting_steps(getattr(kproj, step_name)))
solve_grid(gap, e_star, **prescribed, settings=settings)
np.save(out, res.pressure.pressure)
print(json.dumps({"cells": [fine[1], fine[0]], "its": res.convergence.iterations, "all_its": count["its"],
                  "pairs64": count["float64"], "pairs32": count["float32"], "pc64": count["pcfloat64"], "pc32": count["pcfloat32"],
                  "fine_pairs": count["fine_pairs"], "launches": count["launches"], "time_s": min(times),
                  "cpu_s": cpus[int(np.argmin(times))], "cold_s": cold[0], "cold_cpu_s": cold[1], "cold_sys_s": cold[2], "pair64_s": pair["float64"], "pair32_s": pair["float32"],
                  "pc64_s": pair["pcfloat64"], "pc32_s": pair["pcfloat32"], "pairs_in_solve_s": count["pairs_s"],
                  "peak_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "modules": [sys.modules["tcontact"].__file__, kproj.__file__]}))
"""


def link_package_dirs(src: Path) -> None:
    """Link ``src/kernels`` and ``src/viz`` as ``src/tcontact/kernels`` and ``src/tcontact/viz`` where missing.

    The setuptools ``package-dir`` mapping installs them there; without the links the baseline
    would import this tree's kernels through the editable install.
    """
    for name in ("kernels", "viz"):
        link = src / "tcontact" / name
        if (src / name).is_dir() and not link.exists():
            link.symlink_to(Path("..") / name)


def run_child(case: str, n: str, repeat: int, src: str | None, out: Path, control: str = "load",
              one_core: bool = False, backed_mib: int = 0) -> dict:
    """One case of size ``n`` ("N" or "NXxNY") under ``control`` (load or approach) in a fresh
    process (against ``src`` when given; on one core with ``one_core``; right after a process that
    wrote ``backed_mib`` MiB where > 0); its record, or an 'error' entry."""
    backed_memory.back_memory(backed_mib)
    env = dict(os.environ)
    if src:
        env["PYTHONPATH"] = src
    preexec = None
    if one_core:
        env["TI_CPU_MAX_NUM_THREADS"] = "1"
        core = min(os.sched_getaffinity(0))

        def preexec() -> None:  # runs in the child, before it starts Python
            os.sched_setaffinity(0, {core})
    proc = subprocess.run([sys.executable, "-c", CHILD, case, n, str(repeat), str(out), control],
                          capture_output=True, text=True, env=env, cwd=src or None, preexec_fn=preexec)
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["?"])[-1]}
    record = json.loads(proc.stdout.strip().splitlines()[-1])
    outside = [m for m in record["modules"] if src and not Path(m).resolve().is_relative_to(Path(src).resolve())]
    if outside:
        return {"error": f"the baseline imported {', '.join(outside)} from outside {src}"}
    return record


def row(case: str, control: str, n: str, r: dict, base: dict | None, dp: float) -> str:
    floor = (r["pairs64"] * r["pair64_s"] + r["pairs32"] * r["pair32_s"]
             + r.get("pc64", 0.0) * r.get("pc64_s", 0.0) + r.get("pc32", 0.0) * r.get("pc32_s", 0.0))
    pc = r.get("pc64", 0.0) + r.get("pc32", 0.0)
    pairs = f"{r['pairs64']:.1f} + {r['pairs32']:.1f}" + (f" + {pc:.1f} C⁻¹" if pc else "")
    pair_ms = f"{r['pair64_s'] * 1e3:.2f} / {r['pair32_s'] * 1e3:.2f}"
    if pc:
        pair_ms += f" (C⁻¹ {r['pc32_s' if r.get('pc32') else 'pc64_s'] * 1e3:.2f})"
    cells = [case, control, n, f"{r['cells'][0]}×{r['cells'][1]}", f"{r['time_s'] * 1e3:.1f}", f"{r['cpu_s'] * 1e3:.1f}",
             f"{r['cold_s'] * 1e3:.1f} / {r['cold_cpu_s'] * 1e3:.1f}"
             + (f" / {r['cold_sys_s'] * 1e3:.1f}" if "cold_sys_s" in r else ""),
             r["its"], r["all_its"], pairs,
             f"{r['fine_pairs'] / max(r['its'], 1):.2f}", pair_ms, f"{floor * 1e3:.1f}", f"{r['time_s'] / floor:.2f}"]
    in_solve = r.get("pairs_in_solve_s")
    cells += [f"{in_solve * 1e3:.1f}", f"{r['time_s'] / in_solve:.2f}"] if in_solve else ["–", "–"]
    cells += [r["launches"], f"{r['peak_MiB']:.0f}"]
    if base is not None:
        cells += [f"{base['time_s'] * 1e3:.1f}", f"{base['cpu_s'] * 1e3:.1f}", f"{base['cold_cpu_s'] * 1e3:.1f}",
                  base["all_its"],
                  f"{base['time_s'] / r['time_s']:.2f}×", f"{base['cpu_s'] / r['cpu_s']:.2f}×", f"{dp:.1e}"]
    return "| " + " | ".join(str(c) for c in cells) + " |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="64,256,512,1024")
    ap.add_argument("--cases", default="hertz-460/300,s1002-uic60-shift0,s1002-uic60-shift3")
    ap.add_argument("--controls", default="load", help="comma list of load, approach (default: load)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--one-core", action="store_true", help="run each solve on one core (single thread)")
    ap.add_argument("--baseline-src", help="source tree of the code to compare with, in the same run")
    ap.add_argument("--rounds", type=int, default=1,
                    help="run each tree this many times, alternating which goes first (default 1)")
    backed_memory.add_option(ap)
    args = ap.parse_args()
    if args.rounds < 1:
        ap.error(f"--rounds {args.rounds}: give a number of rounds >= 1")
    backed_memory.checked(ap, args.backed_memory_mib)
    controls = args.controls.split(",")
    if not controls or any(c not in ("load", "approach") for c in controls):
        ap.error(f"--controls {args.controls!r}: give a comma list of load, approach")
    sizes = args.sizes.split(",")
    if any(not all(v.isdigit() for v in size.split("x")) or size.count("x") > 1 for size in sizes):
        ap.error(f"--sizes {args.sizes!r}: give a comma list of N or NXxNY (cell counts)")
    cols = ["case", "control", "N", "cells", "time [ms]", "CPU [ms]", "cold time / CPU / system [ms]", "its", "all its", "pairs f64 + f32", "fine pairs/it", "pair f64 / f32 [ms]",
            "floor [ms]", "× floor", "pairs in a solve [ms]", "× those", "launches", "peak RSS [MiB]"]
    if args.baseline_src:
        cols += ["baseline [ms]", "baseline CPU [ms]", "baseline cold CPU [ms]", "baseline all its", "baseline/this", "CPU baseline/this",
                 "max |Δp|/p_max"] + (["baseline/this by round"] if args.rounds > 1 else [])
    print("command: `.venv/bin/python benchmarks/bench_floor.py " + " ".join(sys.argv[1:]) + "`")
    print("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols), flush=True)
    if args.baseline_src:
        link_package_dirs(Path(args.baseline_src).resolve())
    with tempfile.TemporaryDirectory(prefix="bench_floor_") as tmp:
        for case in args.cases.split(","):
            for control in controls:
                for n in sizes:
                    print(compared_row(case, control, n, args, Path(tmp)), flush=True)


def compared_row(case: str, control: str, n: str, args, tmp: Path) -> str:
    """The table row of one case, control and size: this tree and, with --baseline-src, the baseline.

    With --rounds R > 1 both trees run R times, alternating which goes first, and the row
    holds each tree's fastest round and, last, the warm-time ratio baseline/this of every round.
    """
    mine, theirs = tmp / "this.npy", tmp / "base.npy"
    src = str(Path(args.baseline_src).resolve()) if args.baseline_src else None
    records: dict[str, list[dict]] = {"this": [], "base": []}
    for round_ in range(args.rounds):
        order = ("this", "base") if round_ % 2 == 0 else ("base", "this")
        for tree in order:
            if tree == "base" and src is None:
                continue
            r = run_child(case, n, args.repeat, src if tree == "base" else None, theirs if tree == "base" else mine,
                          control, args.one_core, args.backed_memory_mib)
            if "error" in r:
                return f"| {case} | {control} | {n} | failed: {r['error']} |"
            records[tree].append(r)
    r = min(records["this"], key=lambda rec: rec["time_s"])
    base, dp = None, float("nan")
    if src is not None:
        base = min(records["base"], key=lambda rec: rec["time_s"])
        p, q = np.load(mine), np.load(theirs)
        dp = float(np.abs(p - q).max() / q.max()) if p.shape == q.shape else float("inf")
    line = row(case, control, n, r, base, dp)
    if src is not None and args.rounds > 1:
        ratios = ", ".join(f"{b['time_s'] / t['time_s']:.2f}×" for t, b in zip(records["this"], records["base"]))
        line += f" {ratios} |"
    return line


if __name__ == "__main__":
    main()
