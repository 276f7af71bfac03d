"""Gap smoothing against the grid solution of a noisy worn pair (issue 12's target).

    .venv/bin/python benchmarks/worn_smoothing.py [--noise 3] [--seeds 6] [--first-seed 0]
        [--shifts -4:4:1] [WHEEL_MM:RAIL_MM[:plain] ...]

The worn S1002 / 60E1 pair of tests/worn_profiles.py (points every 0.1 mm), with Gaussian
noise of --noise µm (noise seeds 2k + 1 for the wheel and 2k + 2 for the rail, k from
--first-seed on: a later --first-seed gives fresh seeds to check a choice made on the first
ones), each body's gap smoothed over its own length (mm; "auto" = the adaptive length, the CLI's default for
measured files; "clean" = the noise-free points unsmoothed) keeping the detected curvature
jumps (":plain" = plain smoothing), against the noise-free points unsmoothed. Per
configuration: the range over seeds and shifts of the grid's p_max and area error [%]
(80 kN, steel), and the worst |p_max error| per shift. ~0.3 s per seed and shift. Default
configurations: auto:auto (the CLI default), 1:1 (the previous default), 1:1:plain, and each
body alone with the adaptive length.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import numpy as np  # noqa: E402
from worn_profiles import worn_points  # noqa: E402

from tcontact.geometry.gap import solve_wheel_rail  # noqa: E402
from tcontact.geometry.installation import Installation  # noqa: E402
from tcontact.geometry.profiles import PointProfile  # noqa: E402
from tcontact.geometry.readers import DEFAULT_SMOOTHING  # noqa: E402
from tcontact.materials import STEEL, combined_modulus  # noqa: E402

MM = 1e-3
DEFAULT_CONFIGS = ("auto:auto", "1:1", "1:1:plain", "auto:clean", "clean:auto")


def grid_summary(wheel, rail, shift_mm: float):
    res = solve_wheel_rail(wheel, rail, Installation(shift=shift_mm * MM), load=80e3,
                           e_star=combined_modulus(STEEL, STEEL), method="grid")
    return res.results[0].summary


def profile(body: str, length: str, noise: float, seed: int, keep_joints: bool = True) -> PointProfile:
    if length == "clean":
        return PointProfile(*worn_points(body), body=body, warn=False)
    adaptive = length == "auto"  # the CLI default: the adaptive length (nominal DEFAULT_SMOOTHING)
    return PointProfile(*worn_points(body, noise, seed=seed), body=body, smoothing=DEFAULT_SMOOTHING if adaptive else
                        float(length) * MM, warn=False, keep_joints=keep_joints, adaptive_smoothing=adaptive)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", default=list(DEFAULT_CONFIGS),
                    help="WHEEL_MM:RAIL_MM[:plain] smoothing lengths (mm, 'auto' or 'clean')")
    ap.add_argument("--noise", type=float, default=3.0, help="point noise [µm] (default 3)")
    ap.add_argument("--seeds", type=int, default=6, help="noise seeds (default 6)")
    ap.add_argument("--first-seed", type=int, default=0, help="first seed index k (default 0)")
    ap.add_argument("--shifts", default="-4:4:1", help="A:B:S wheelset shifts [mm] (default -4:4:1)")
    args = ap.parse_args()
    lo, hi, step = (float(v) for v in args.shifts.split(":"))
    shifts = [float(v) for v in np.arange(lo, hi + 0.5 * step, step)]
    warnings.simplefilter("ignore")
    ref = {s: grid_summary(profile("wheel", "clean", 0, 0), profile("rail", "clean", 0, 0), s) for s in shifts}
    print(f"noise {args.noise:g} µm, {args.seeds} seeds from k = {args.first_seed}, shifts {args.shifts} mm")
    print("wheel L [mm]  rail L [mm]  joints  p_max error [%]   area error [%]   worst |p_max error| per shift [%]")
    for cfg in args.configs:
        wl, rl, *rest = cfg.split(":")
        keep = rest != ["plain"]
        dp, da = np.zeros((args.seeds, len(shifts))), np.zeros((args.seeds, len(shifts)))
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            wheel = profile("wheel", wl, args.noise * 1e-6, 2 * seed + 1, keep)
            rail = profile("rail", rl, args.noise * 1e-6, 2 * seed + 2, keep)
            for k, s in enumerate(shifts):
                got = grid_summary(wheel, rail, s)
                dp[seed - args.first_seed, k] = 100 * (got.p_max / ref[s].p_max - 1)
                da[seed - args.first_seed, k] = 100 * (got.area / ref[s].area - 1)
        worst = " ".join(f"{v:.1f}" for v in np.abs(dp).max(axis=0))
        print(f"{wl:>12}  {rl:>11}  {'kept' if keep else 'plain':>6}  {dp.min():+6.2f} … {dp.max():+5.2f}   "
              f"{da.min():+6.2f} … {da.max():+5.2f}   {worst}", flush=True)


if __name__ == "__main__":
    main()
