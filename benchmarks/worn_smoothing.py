"""Gap smoothing length against the grid solution of a noisy worn pair (issue 12's target).

    .venv/bin/python benchmarks/worn_smoothing.py [--noise 3] [--seeds 6] [WHEEL_MM:RAIL_MM ...]

The worn S1002 / 60E1 pair of tests/worn_profiles.py (points every 0.1 mm), with Gaussian
noise of --noise µm (seeds 1, 3, 5, … for the wheel, 2, 4, 6, … for the rail), each body's
gap smoothed over its own length (mm; "clean" = the noise-free points unsmoothed), against the
noise-free points unsmoothed. Per configuration: the range over seeds and shifts −4, −2, 0,
+2, +4 mm of the grid's p_max and area error [%] (80 kN, steel). ~5 s per configuration.
Default configurations: 1:1 (the CLI default), and each body alone at 0.5, 0.8, 1, 2 mm.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from worn_profiles import worn_points  # noqa: E402

from tcontact.geometry.gap import solve_wheel_rail  # noqa: E402
from tcontact.geometry.installation import Installation  # noqa: E402
from tcontact.geometry.profiles import PointProfile  # noqa: E402
from tcontact.materials import STEEL, combined_modulus  # noqa: E402

MM = 1e-3
SHIFTS = (-4, -2, 0, 2, 4)
DEFAULT_CONFIGS = ("1:1", "1:clean", "2:clean", "clean:0.5", "clean:0.8", "clean:1", "clean:2")


def grid_summary(wheel, rail, shift_mm: float):
    res = solve_wheel_rail(wheel, rail, Installation(shift=shift_mm * MM), load=80e3,
                           e_star=combined_modulus(STEEL, STEEL), method="grid")
    return res.results[0].summary


def profile(body: str, length: str, noise: float, seed: int) -> PointProfile:
    if length == "clean":
        return PointProfile(*worn_points(body), body=body, warn=False)
    return PointProfile(*worn_points(body, noise, seed=seed), body=body, smoothing=float(length) * MM, warn=False)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", default=list(DEFAULT_CONFIGS), help="WHEEL_MM:RAIL_MM smoothing lengths")
    ap.add_argument("--noise", type=float, default=3.0, help="point noise [µm] (default 3)")
    ap.add_argument("--seeds", type=int, default=6, help="noise seeds (default 6)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    ref = {s: grid_summary(profile("wheel", "clean", 0, 0), profile("rail", "clean", 0, 0), s) for s in SHIFTS}
    print(f"noise {args.noise:g} µm, {args.seeds} seeds, shifts {SHIFTS} mm")
    print("wheel L [mm]  rail L [mm]  p_max error [%]   area error [%]")
    for cfg in args.configs:
        wl, rl = cfg.split(":")
        dp, da = [], []
        for seed in range(args.seeds):
            wheel = profile("wheel", wl, args.noise * 1e-6, 2 * seed + 1)
            rail = profile("rail", rl, args.noise * 1e-6, 2 * seed + 2)
            for s in SHIFTS:
                got = grid_summary(wheel, rail, s)
                dp.append(100 * (got.p_max / ref[s].p_max - 1))
                da.append(100 * (got.area / ref[s].area - 1))
        print(f"{wl:>12}  {rl:>11}  {min(dp):+6.2f} … {max(dp):+5.2f}   {min(da):+6.2f} … {max(da):+5.2f}",
              flush=True)


if __name__ == "__main__":
    main()
