"""Fine-level iterations, time and peak memory of the grid solver from 128² to 2048².

    .venv/bin/python benchmarks/bench_iterations.py [--sizes 128,256,512,1024,2048] [--levels 1]

Cases: the Hertz 460/300 ellipse at 100 kN, and the S1002/UIC60 patches at lateral shifts 0
and +3 mm at 100 kN (the first patch, load-controlled with its share of the wheel load).
N is the number of cells along the longer side of the window (1.25× the estimated patch).
Each solve runs in a fresh subprocess so its peak memory (max RSS) is its own. Same
stopping rule everywhere: relative pressure change < 1e-8.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time, warnings
warnings.simplefilter("ignore")
from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid
case, n, levels, pre = sys.argv[1], int(sys.argv[2]), (int(sys.argv[3]) or None), sys.argv[4]
e_star = combined_modulus(STEEL, STEEL)
if case == "hertz-460/300":
    gap, load = QuadraticGap(0.46, 0.3), 100e3
else:
    from tcontact.geometry import Installation, s1002, uic60, wheel_rail_problems
    shift = float(case.split("shift")[1]) * 1e-3
    _, problem = wheel_rail_problems(s1002(), uic60(), Installation(shift=shift), 100e3, e_star)[0]
    gap, load = problem.gap, problem.load
solve_grid(QuadraticGap(0.3, 0.3), e_star, load=1e5, settings=GridSettings(cells=16))  # JIT warm-up
t0 = time.perf_counter()
res = solve_grid(gap, e_star, load=load, settings=GridSettings(cells=n, levels=levels, preconditioner=pre))
wall = time.perf_counter() - t0
print(json.dumps({"cells": list(res.pressure.shape[::-1]), "iterations": res.convergence.iterations,
                  "wall_s": wall, "p_max_MPa": res.summary.p_max / 1e6, "area_mm2": res.summary.area * 1e6,
                  "peak_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="128,256,512,1024,2048")
    ap.add_argument("--cases", default="hertz-460/300,s1002-uic60-shift0,s1002-uic60-shift3")
    ap.add_argument("--levels", type=int, default=0, help="multilevel start levels (0: automatic, the default)")
    ap.add_argument("--preconditioner", default="fft32", choices=["fft32", "fft", "none"])
    args = ap.parse_args()
    print(f"levels {args.levels or 'automatic'}, preconditioner {args.preconditioner}, tol 1e-8")
    print("| case | N | cells | iterations | wall [s] | p_max [MPa] | area [mm²] | peak RSS [MiB] |")
    print("|---|---|---|---|---|---|---|---|")
    for case in args.cases.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            out = subprocess.run(
                [sys.executable, "-c", CHILD, case, str(n), str(args.levels), args.preconditioner],
                capture_output=True, text=True,
            )
            if out.returncode != 0:
                print(f"| {case} | {n} | failed: {out.stderr.strip().splitlines()[-1]} |||||")
                continue
            r = json.loads(out.stdout.strip().splitlines()[-1])
            print(
                f"| {case} | {n} | {r['cells'][0]}×{r['cells'][1]} | {r['iterations']} | {r['wall_s']:.2f} | "
                f"{r['p_max_MPa']:.2f} | {r['area_mm2']:.3f} | {r['peak_MiB']:.0f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
