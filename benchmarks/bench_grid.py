"""Grid solver against exact Hertz, side by side with the plain numpy baseline, in one run.

    .venv/bin/python benchmarks/bench_grid.py [--sizes 128,256,512,1024] [--no-baseline]

Prints, per case and N (cells along the longer side of a window 1.25× the Hertz ellipse):
wall time (excluding JIT: kernels are warmed up first), iterations, p_max and area errors
against exact Hertz, and the baseline's time and the speed ratio.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import numpy_pk

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, hertz_exact, solve_grid
from tcontact.normal.grid import cell_size, make_grid

Q = 100e3
CASES = {"300/300": (0.3, 0.3), "460/300": (0.46, 0.3)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="128,256,512,1024")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--tol", type=float, default=1e-8)
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    e_star = combined_modulus(STEEL, STEEL)
    print(f"machine {platform.node()} {platform.machine()}, numpy {np.__version__}, tol {args.tol:g}\n")
    header = "| case | N | cells | tcontact [s] | its | Δp_max | Δarea | numpy [s] | its | Δp_max | speed-up |"
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    solve_grid(QuadraticGap(0.3, 0.3), e_star, load=Q, settings=GridSettings(cells=16))  # warm-up (JIT)
    for name, (rx, ry) in CASES.items():
        gap = QuadraticGap(rx, ry)
        hz = hertz_exact(*gap.curvatures, Q, e_star)
        window = gap.window(Q, e_star, 1.25)
        for n in sizes:
            settings = GridSettings(cells=n, tolerance=args.tol)
            t0 = time.perf_counter()
            res = solve_grid(gap, e_star, load=Q, settings=settings, window=window)
            t_tc = time.perf_counter() - t0
            s = res.summary
            row = [
                name, n, f"{res.pressure.shape[1]}×{res.pressure.shape[0]}", f"{t_tc:.3f}",
                res.convergence.iterations, f"{s.p_max / hz.p_max - 1:+.2e}", f"{s.area / hz.area - 1:+.2e}",
            ]
            if args.no_baseline:
                row += ["–", "–", "–", "–"]
            else:
                grid = make_grid(window, *cell_size(window, settings))
                h = gap(grid.x[None, :], grid.y[:, None])
                t0 = time.perf_counter()
                p, _, its = numpy_pk.solve(h, grid.dx, grid.dy, e_star, Q, tol=args.tol)
                t_np = time.perf_counter() - t0
                row += [f"{t_np:.3f}", its, f"{p.max() / hz.p_max - 1:+.2e}", f"{t_np / t_tc:.2f}×"]
            print("| " + " | ".join(str(v) for v in row) + " |", flush=True)


if __name__ == "__main__":
    main()
