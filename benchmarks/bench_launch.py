"""Python-side cost of one Taichi kernel launch by its arguments (issue 17): separate arrays against one stack.

    .venv/bin/python benchmarks/bench_launch.py [--shape 25x43] [--calls 3000] [--threads 1]
        [--json out/bench_launch.json]

On a small grid a launch of the solver's kernels costs far more than its arithmetic, and most
of it is Taichi's per-argument work in Python (the template key of each ndarray argument and
``set_arg_external_array_with_shape``). This times, on float64 fields of ``--shape``
(ny)x(nx), alternating call by call, median of ``--calls`` [µs]:

- ``separate_k``: one launch with k separate (ny, nx) ndarrays (k − 1 read, one written);
- ``stacked_k``: the same arithmetic on one (k, ny, nx) ndarray, its slots picked by module-level
  Python ints (compile-time constants in the kernel), for k = 4 and 8;
- ``scalars_s``: one (ny, nx) ndarray plus s float64 scalar arguments, s = 0, 4, 8;
- ``template``: one ndarray with and without a trailing ``serial: ti.template()`` argument;
- ``numpy_k``: the same k-field update in numpy (what the arithmetic costs without a launch).

Every loop runs serially (``ti.loop_config(serialize=True)``), as the solver's kernels do on
grids this small. The probe kernels are defined here, not in ``kernels/``: they only measure
Taichi's launch path and are no part of the package.
"""

import argparse
import json
import os
import statistics
import sys
import time

import numpy as np
import taichi as ti

F2 = ti.types.ndarray(dtype=ti.f64, ndim=2)
F3 = ti.types.ndarray(dtype=ti.f64, ndim=3)
#: Slots of the stacked probe fields (compile-time constants inside the kernels).
S0, S1, S2, S3, S4, S5, S6, S7 = range(8)


@ti.kernel
def separate_4(a: F2, b: F2, c: F2, d: F2):
    ti.loop_config(serialize=True)
    for iy in range(d.shape[0]):
        for ix in range(d.shape[1]):
            d[iy, ix] = a[iy, ix] + 0.5 * b[iy, ix] * c[iy, ix]


@ti.kernel
def stacked_4(s: F3):
    ti.loop_config(serialize=True)
    for iy in range(s.shape[1]):
        for ix in range(s.shape[2]):
            s[S3, iy, ix] = s[S0, iy, ix] + 0.5 * s[S1, iy, ix] * s[S2, iy, ix]


@ti.kernel
def separate_8(a: F2, b: F2, c: F2, d: F2, e: F2, f: F2, g: F2, h: F2):
    ti.loop_config(serialize=True)
    for iy in range(h.shape[0]):
        for ix in range(h.shape[1]):
            h[iy, ix] = a[iy, ix] + 0.5 * b[iy, ix] * c[iy, ix] + d[iy, ix] * e[iy, ix] - f[iy, ix] * g[iy, ix]


@ti.kernel
def stacked_8(s: F3):
    ti.loop_config(serialize=True)
    for iy in range(s.shape[1]):
        for ix in range(s.shape[2]):
            s[S7, iy, ix] = (s[S0, iy, ix] + 0.5 * s[S1, iy, ix] * s[S2, iy, ix] + s[S3, iy, ix] * s[S4, iy, ix]
                             - s[S5, iy, ix] * s[S6, iy, ix])


@ti.kernel
def scalars_0(a: F2):
    ti.loop_config(serialize=True)
    for iy in range(a.shape[0]):
        for ix in range(a.shape[1]):
            a[iy, ix] = a[iy, ix] * 0.5


@ti.kernel
def scalars_4(a: F2, x0: ti.f64, x1: ti.f64, x2: ti.f64, x3: ti.f64):
    ti.loop_config(serialize=True)
    for iy in range(a.shape[0]):
        for ix in range(a.shape[1]):
            a[iy, ix] = a[iy, ix] * x0 + x1 - x2 * x3


@ti.kernel
def scalars_8(a: F2, x0: ti.f64, x1: ti.f64, x2: ti.f64, x3: ti.f64, x4: ti.f64, x5: ti.f64, x6: ti.f64,
              x7: ti.f64):
    ti.loop_config(serialize=True)
    for iy in range(a.shape[0]):
        for ix in range(a.shape[1]):
            a[iy, ix] = (a[iy, ix] * x0 + x1 - x2 * x3) * x4 + x5 - x6 * x7


@ti.kernel
def with_template(a: F2, serial: ti.template()):
    ti.loop_config(serialize=serial)
    for iy in range(a.shape[0]):
        for ix in range(a.shape[1]):
            a[iy, ix] = a[iy, ix] * 0.5


def numpy_update(fields: list[np.ndarray]) -> None:
    """The arithmetic of ``separate_4`` / ``separate_8`` in numpy, into the last field."""
    if len(fields) == 4:
        a, b, c, d = fields
        np.multiply(b, c, out=d)
        d *= 0.5
        d += a
    else:
        a, b, c, d, e, f, g, h = fields
        np.multiply(b, c, out=h)
        h *= 0.5
        h += a
        h += d * e
        h -= f * g


def probes(ny: int, nx: int) -> dict:
    """The launches to time, by name: functions of no argument on fields of shape (ny, nx)."""
    rng = np.random.default_rng(0)
    stack4, stack8 = rng.random((4, ny, nx)), rng.random((8, ny, nx))
    sep4 = [np.ascontiguousarray(a) for a in rng.random((4, ny, nx))]
    sep8 = [np.ascontiguousarray(a) for a in rng.random((8, ny, nx))]
    one = rng.random((ny, nx))
    return {
        "separate_4": lambda: separate_4(*sep4),
        "stacked_4": lambda: stacked_4(stack4),
        "separate_8": lambda: separate_8(*sep8),
        "stacked_8": lambda: stacked_8(stack8),
        "scalars_0": lambda: scalars_0(one),
        "scalars_4": lambda: scalars_4(one, 1.0, 0.5, 0.25, 2.0),
        "scalars_8": lambda: scalars_8(one, 1.0, 0.5, 0.25, 2.0, 1.0, 0.5, 0.25, 2.0),
        "template_no": lambda: scalars_0(one),
        "template_yes": lambda: with_template(one, True),
        "numpy_4": lambda: numpy_update(sep4),
        "numpy_8": lambda: numpy_update(sep8),
    }


def check_stacked(ny: int, nx: int) -> float:
    """Max |Δ| between the separate and the stacked kernels on the same data (k = 8): they must agree."""
    rng = np.random.default_rng(1)
    stack = rng.random((8, ny, nx))
    sep = [stack[k].copy() for k in range(8)]
    separate_8(*sep)
    stacked_8(stack)
    return float(np.abs(stack[7] - sep[7]).max())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="25x43", help="(ny)x(nx) of the fields")
    ap.add_argument("--calls", type=int, default=3000)
    ap.add_argument("--threads", type=int, default=1, help="Taichi CPU threads (TI_CPU_MAX_NUM_THREADS)")
    ap.add_argument("--json", help="write the medians here")
    args = ap.parse_args()
    os.environ["TI_CPU_MAX_NUM_THREADS"] = str(args.threads)
    os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
    from tcontact import backend

    backend.ensure_initialized("cpu")
    ny, nx = (int(v) for v in args.shape.split("x"))
    calls = probes(ny, nx)
    for call in calls.values():
        call()  # compile
    times: dict[str, list[float]] = {name: [] for name in calls}
    c0 = time.process_time()
    w0 = time.perf_counter()
    for _ in range(args.calls):
        for name, call in calls.items():
            t0 = time.perf_counter()
            call()
            times[name].append(time.perf_counter() - t0)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    med = {name: statistics.median(v) * 1e6 for name, v in times.items()}
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {ny}×{nx} float64, {args.calls} calls each, "
          f"load average {os.getloadavg()[0]:.2f}, CPU/wall of the loop {cpu / wall:.2f}")
    print("| launch | median [µs] |\n|---|---|")
    for name, value in med.items():
        print(f"| {name} | {value:.1f} |")
    for k in (4, 8):
        print(f"k = {k}: separate/stacked {med[f'separate_{k}'] / med[f'stacked_{k}']:.2f}×, "
              f"{(med[f'separate_{k}'] - med[f'stacked_{k}']) / (k - 1):.1f} µs per ndarray argument saved")
    print(f"per scalar argument {(med['scalars_8'] - med['scalars_0']) / 8:.2f} µs; "
          f"serial template argument {med['template_yes'] - med['template_no']:.2f} µs")
    print(f"separate_8 and stacked_8 agree to {check_stacked(ny, nx):.1e}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"shape": [ny, nx], "calls": args.calls, "median_us": med, "load_average": os.getloadavg()}, fh,
                      indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
