"""Python-side cost of one Taichi kernel launch by its arguments (issue 17): separate arrays against one stack.

    .venv/bin/python benchmarks/bench_launch.py [--shape 25x43] [--calls 3000] [--threads 1]
        [--batch 1,4,16,64] [--json out/bench_launch.json]

On a small grid a launch of the solver's kernels costs far more than its arithmetic, and most
of it is Taichi's per-argument work in Python (the template key of each ndarray argument and
``set_arg_external_array_with_shape``). This times, on float64 fields of ``--shape``
(ny)x(nx), alternating call by call, median of ``--calls`` [µs]:

- ``separate_k``: one launch with k separate (ny, nx) ndarrays (k − 1 read, one written);
- ``stacked_k``: the same arithmetic on one (k, ny, nx) ndarray, its slots picked by module-level
  Python ints (compile-time constants in the kernel), for k = 4 and 8;
- ``scalars_s``: one (ny, nx) ndarray plus s float64 scalar arguments, s = 0, 4, 8;
- ``template``: one ndarray with and without a trailing ``serial: ti.template()`` argument;
- ``numpy_k``: the same k-field update in numpy (what the arithmetic costs without a launch);
- ``solver_*``: three of the normal solver's kernels as a solve launches them (``update_direction``
  with no changing argument, ``gap_mask_from_padded`` with a fresh padded product and two
  scalars, ``rescale_and_mask`` with an int, two arrays and three scalars);
- the "fast path" column: the same launch through ``tcontact.kernels.launch.KernelLauncher``,
  bound once to the arrays that stay (for the probes every argument; for the solver kernels
  those ``projection.SolverKernels`` fixes), so that each call sets only the changing
  arguments in one reused launch context (timed alternating with the ordinary call);
- with ``--batch``: for each batch size K, ``stacked_8``'s update on K stacks (K, 8, ny, nx) in
  one launch (``batched_8``) and one pruned zero-padded float32 transform pair (the solver's
  search precision; scipy.fft on the last two axes, one thread, as ``ScipyPrunedFFT``) of K
  fields (K, ny, nx), per batch and per problem: the bound of what batching K small cases of
  one grid shape would save on the launches and transforms of an iteration.

Every loop runs serially (``ti.loop_config(serialize=True)``), as the solver's kernels do on
grids this small. The probe kernels are in ``kernels/launch_probes.py`` (Taichi kernels live in
``kernels/`` only); no solver uses them.
"""

import argparse
import inspect
import json
import os
import statistics
import sys
import time

import numpy as np
import scipy.fft
from tcontact.kernels import launch_probes as lp
from tcontact.kernels import projection as pj
from tcontact.kernels.launch import KernelLauncher

from tcontact.halfspace.transforms import padded_shape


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
    """The launches to time, by name: (ordinary call, fast-path call or None), functions of no argument on (ny, nx) fields."""
    rng = np.random.default_rng(0)
    stack4, stack8 = rng.random((4, ny, nx)), rng.random((8, ny, nx))
    sep4 = [np.ascontiguousarray(a) for a in rng.random((4, ny, nx))]
    sep8 = [np.ascontiguousarray(a) for a in rng.random((8, ny, nx))]
    one = rng.random((ny, nx))

    def bound(kernel, *args):
        return KernelLauncher(kernel, **dict(zip(lp_names(kernel), args, strict=True)))

    s4 = bound(lp.separate_4, *sep4)
    s8 = bound(lp.separate_8, *sep8)
    scalars4 = KernelLauncher(lp.scalars_4, a=one)
    scalars8 = KernelLauncher(lp.scalars_8, a=one)
    calls = {
        "separate_4": (lambda: lp.separate_4(*sep4), s4),
        "stacked_4": (lambda: lp.stacked_4(stack4), bound(lp.stacked_4, stack4)),
        "separate_8": (lambda: lp.separate_8(*sep8), s8),
        "stacked_8": (lambda: lp.stacked_8(stack8), bound(lp.stacked_8, stack8)),
        "scalars_0": (lambda: lp.scalars_0(one), bound(lp.scalars_0, one)),
        "scalars_4": (lambda: lp.scalars_4(one, 1.0, 0.5, 0.25, 2.0), lambda: scalars4(1.0, 0.5, 0.25, 2.0)),
        "scalars_8": (lambda: lp.scalars_8(one, 1.0, 0.5, 0.25, 2.0, 1.0, 0.5, 0.25, 2.0),
                      lambda: scalars8(1.0, 0.5, 0.25, 2.0, 1.0, 0.5, 0.25, 2.0)),
        "template_no": (lambda: lp.scalars_0(one), None),
        "template_yes": (lambda: lp.with_template(one, True), bound(lp.with_template, one, True)),
        "numpy_4": (lambda: numpy_update(sep4), None),
        "numpy_8": (lambda: numpy_update(sep8), None),
    }
    calls.update(solver_probes(ny, nx))
    return calls


def lp_names(kernel) -> list[str]:
    """The parameter names of a kernel, in order."""
    return list(inspect.signature(kernel).parameters)


def solver_probes(ny: int, nx: int) -> dict:
    """Three solver kernels as the solver launches them: (ordinary call, fast-path call) on (ny, nx) cells."""
    rng = np.random.default_rng(3)
    fields = rng.random((pj.N_FIELDS, ny, nx))
    work = np.zeros((ny, nx), dtype=np.float32)
    direction = np.zeros((ny, nx), dtype=np.float32)
    sums = np.zeros((ny + 1, pj.N_SCALARS))
    sums[-1, pj.G_OLD] = 1.0
    lx = padded_shape(ny, nx)[1]
    padded = rng.random((ny, lx))
    correction = rng.random((ny, lx)).astype(np.float32)
    bound = pj.SolverKernels(fields, work, direction, sums, True)
    return {
        "solver_update_direction": (lambda: pj.update_direction(fields, direction, sums, True), bound.update_direction),
        "solver_gap_mask_from_padded": (lambda: pj.gap_mask_from_padded(padded, 1.0, fields, 0.0, work, sums, True),
                                        lambda: bound.gap_mask_from_padded(padded, 1.0, 0.0)),
        "solver_rescale_and_mask": (lambda: pj.rescale_and_mask(fields, direction, 2, correction, 1.0, correction, 0.5, 0.0, work,
                                                                sums, True),
                                    lambda: bound.rescale_and_mask(2, correction, 1.0, correction, 0.5, 0.0)),
    }


def check_stacked(ny: int, nx: int) -> float:
    """Max |Δ| between the separate and the stacked kernels on the same data (k = 8): they must agree."""
    rng = np.random.default_rng(1)
    stack = rng.random((8, ny, nx))
    sep = [stack[k].copy() for k in range(8)]
    lp.separate_8(*sep)
    lp.stacked_8(stack)
    return float(np.abs(stack[7] - sep[7]).max())


def pruned_pair(fields: np.ndarray, padded: tuple[int, int]) -> np.ndarray:
    """K⁻¹-style pair of a batch (K, ny, nx): rfft of the rows padded to Lx, fft of the columns
    padded to Ly, a (unit) spectral scale, and back, keeping the first ny rows (as ScipyPrunedFFT)."""
    ly, lx = padded
    ny = fields.shape[-2]
    spec = scipy.fft.fft(scipy.fft.rfft(fields, n=lx, axis=-1, workers=1), n=ly, axis=-2, overwrite_x=True, workers=1)
    spec *= 1.0
    cols = scipy.fft.ifft(spec, axis=-2, overwrite_x=True, workers=1)
    return scipy.fft.irfft(cols[..., :ny, :], n=lx, axis=-1, workers=1)


def median_us(call, calls: int) -> float:
    """Median wall time [µs] of ``call()`` over ``calls`` calls (after one untimed call)."""
    call()
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6


def batch_costs(ny: int, nx: int, sizes: list[int], calls: int) -> list[dict]:
    """Per batch size K: one launch of ``batched_8`` and one float32 pruned pair, per batch and per problem [µs]."""
    rng = np.random.default_rng(2)
    rows = []
    for k in sizes:
        stack = rng.random((k, 8, ny, nx))
        fields = rng.random((k, ny, nx)).astype(np.float32)
        n = max(20, calls // k)
        launch = median_us(lambda: lp.batched_8(stack), n)  # noqa: B023 (called at once)
        pair = median_us(lambda: pruned_pair(fields, padded_shape(ny, nx)), n)  # noqa: B023
        rows.append({"K": k, "launch_us": launch, "launch_per_problem_us": launch / k, "pair_us": pair,
                     "pair_per_problem_us": pair / k})
    print("| K | batched_8 launch [µs] | per problem [µs] | float32 pair [µs] | per problem [µs] |\n|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['K']} | {r['launch_us']:.1f} | {r['launch_per_problem_us']:.1f} | {r['pair_us']:.1f} | "
              f"{r['pair_per_problem_us']:.1f} |")
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="25x43", help="(ny)x(nx) of the fields")
    ap.add_argument("--calls", type=int, default=3000)
    ap.add_argument("--threads", type=int, default=1, help="Taichi CPU threads (TI_CPU_MAX_NUM_THREADS)")
    ap.add_argument("--batch", default="", help="comma-separated batch sizes K for the batching bound (default none)")
    ap.add_argument("--json", help="write the medians here")
    args = ap.parse_args()
    os.environ["TI_CPU_MAX_NUM_THREADS"] = str(args.threads)
    os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
    from tcontact import backend

    backend.ensure_initialized("cpu")
    ny, nx = (int(v) for v in args.shape.split("x"))
    pairs = probes(ny, nx)
    calls = {name: ordinary for name, (ordinary, _) in pairs.items()}
    calls.update({f"{name}@fast": fast for name, (_, fast) in pairs.items() if fast is not None})
    for call in calls.values():
        call()  # compile (and bind the fast-path launchers)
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
    print("| launch | median [µs] | fast path [µs] | ordinary/fast |\n|---|---|---|---|")
    for name in pairs:
        fast = med.get(f"{name}@fast")
        extra = f"{fast:.1f} | {med[name] / fast:.1f}×" if fast is not None else "– | –"
        print(f"| {name} | {med[name]:.1f} | {extra} |")
    for k in (4, 8):
        print(f"k = {k}: separate/stacked {med[f'separate_{k}'] / med[f'stacked_{k}']:.2f}×, "
              f"{(med[f'separate_{k}'] - med[f'stacked_{k}']) / (k - 1):.1f} µs per ndarray argument saved")
    print(f"per scalar argument {(med['scalars_8'] - med['scalars_0']) / 8:.2f} µs; "
          f"serial template argument {med['template_yes'] - med['template_no']:.2f} µs")
    print(f"separate_8 and stacked_8 agree to {check_stacked(ny, nx):.1e}")
    batch = batch_costs(ny, nx, [int(v) for v in args.batch.split(",")], args.calls) if args.batch else []
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"shape": [ny, nx], "calls": args.calls, "median_us": med, "batch": batch,
                       "load_average": os.getloadavg()}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
