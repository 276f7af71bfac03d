"""Exact steady rolling (Kalker's theory): Taichi kernels against plain numpy, same run.

    .venv/bin/python benchmarks/bench_tangential.py [--sizes 64,128] [--rect] [--workers 1]

Case: the Hertz circle of 100 kN (R = 0.46 m, steel, G = 8.22e4 MPa, ν = 0.277) with
ξ = 1e-3, μ = 0.3 (partial slip); N cells per diameter along x and y (``--rect``: also the
287 × 323 grid of CONTACT's published steady-rolling timing). Both runs use the same
FFT convolution, Anderson mixing and stopping rule (relative change per rolling step
< 1e-6); they differ only in the element-wise steps (Taichi kernels vs numpy). The first
Taichi call of a size includes JIT compilation, so a warm-up solve runs first.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

import numpy_tangential  # noqa: E402

from tcontact.normal.hertz import hertz_exact  # noqa: E402
from tcontact.tangential import Creepage, TangentialSettings  # noqa: E402
from tcontact.tangential.exact import solve_exact  # noqa: E402
from tcontact.tangential.problem import patch_grid  # noqa: E402


def case_patch(nx: int, ny: int):
    normal = hertz_exact(1 / 0.92, 1 / 0.92, 1e5, 1.136e11).to_result()
    patch = patch_grid(normal, 4)
    a, b = patch.semi_axes
    x = (np.arange(nx) + 0.5) * (2 * a / nx) - a
    y = (np.arange(ny) + 0.5) * (2 * b / ny) - b
    p = normal.summary.p_max * np.sqrt(np.clip(1 - (x[None, :] / a) ** 2 - (y[:, None] / b) ** 2, 0, None))
    pad = np.zeros((ny + 2, nx + 2))
    pad[1:-1, 1:-1] = p
    dx, dy = x[1] - x[0], y[1] - y[0]
    xs = np.concatenate(([x[0] - dx], x, [x[-1] + dx]))
    ys = np.concatenate(([y[0] - dy], y, [y[-1] + dy]))
    return type(patch)(xs, ys, pad, (a, b))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="64,128")
    ap.add_argument("--rect", action="store_true")
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    shapes = [(int(n), int(n)) for n in args.sizes.split(",")] + ([(287, 323)] if args.rect else [])
    settings = TangentialSettings(tolerance=1e-6, max_steps=20000, workers=args.workers)
    creep = Creepage(1e-3, 0.0, 0.0)
    solve_exact(case_patch(16, 16), creep, 0.3, settings)  # JIT warm-up
    for nx, ny in shapes:
        patch = case_patch(nx, ny)
        row = {"cells": [nx, ny]}
        for name, kern in (("taichi", None), ("numpy", numpy_tangential)):
            t0 = time.perf_counter()
            r = solve_exact(patch, creep, 0.3, settings, kernels=kern)
            row[name] = {"wall_s": time.perf_counter() - t0, "steps": r.iterations, "fx_N": r.fx,
                         "converged": r.converged}
        row["numpy_over_taichi"] = row["numpy"]["wall_s"] / row["taichi"]["wall_s"]
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
