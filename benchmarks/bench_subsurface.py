"""Subsurface stresses: the DC-FFT block against the point-by-point closed-form sum, one run.

    .venv/bin/python benchmarks/bench_subsurface.py [--sizes 64,128,256,512] [--depths 40]
    .venv/bin/python benchmarks/bench_subsurface.py --validation   # grid vs Hertz axis stresses
    .venv/bin/python benchmarks/bench_subsurface.py --wheel-rail   # S1002/UIC60: Hertz vs grid

Load: Hertz's ellipsoidal pressure (p0 = 1 GPa, b/a = 0.75) sampled on an n × n grid whose
window is 1.25× the ellipse. Per size: the block's wall time (Taichi kernels warmed up first)
and CPU time (all threads) for all cells × depths; the point sum's time on a sample of cell centres at all depths, and
its time extrapolated to all cells (the sum costs the same per point); the largest
difference of von Mises, Tresca and τxz between the two on the sample, relative to p0.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from tcontact.results import PressureField
from tcontact.subsurface import block_stresses, stresses

NU = 0.3


def hertz_field(n: int, a: float = 7.2e-3, b: float = 5.4e-3, p0: float = 1e9) -> PressureField:
    h = 2.5 * a / n
    x = (np.arange(n) - (n - 1) / 2) * h
    y = (np.arange(n) - (n - 1) / 2) * h
    p = p0 * np.sqrt(np.clip(1.0 - (x[None, :] / a) ** 2 - (y[:, None] / b) ** 2, 0.0, None))
    return PressureField(x=x, y=y, pressure=p, contact=p > 0)


def validation() -> None:
    """Grid solver's pressure → axis τ1 and von Mises against the closed-form Hertz axis stresses."""
    import warnings

    from tcontact import GridSettings, QuadraticGap, hertz_exact, solve_grid
    from tcontact.subsurface import depth_profile, hertz_axis_stress

    e_star = 2.1e11 / (1 - NU * NU) / 2
    print("| b/a | cells across b | grid | max Δτ1 / p0 | max Δσ_vM / p0 | τ1 max / p0 (grid, Hertz) | z(τ1 max) / b (grid, Hertz) |")
    print("|---|---|---|---|---|---|---|")
    for ratio in (1.0, 0.3, 0.08, 0.025):
        gap = QuadraticGap(0.5, 0.5 * ratio)
        hz = hertz_exact(*gap.curvatures, 1e4, e_star)
        a, b, p0 = hz.semi_axis_x, hz.semi_axis_y, hz.p_max
        z = np.linspace(0.05, 2.0, 391) * b
        ref = hertz_axis_stress(z, a, b, p0, NU)
        tau_ref = 0.5 * (ref.max(-1) - ref.min(-1))
        vm_ref = np.sqrt(0.5 * ((ref[:, 0] - ref[:, 1]) ** 2 + (ref[:, 1] - ref[:, 2]) ** 2 + (ref[:, 2] - ref[:, 0]) ** 2))
        for n in (10, 20, 40, 80):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                grid = solve_grid(gap, e_star, load=1e4, settings=GridSettings(cell=2 * b / n))
            prof = depth_profile(grid.pressure, z, NU)
            tau = 0.5 * prof.tresca
            k, kr = int(np.argmax(tau)), int(np.argmax(tau_ref))
            print(
                f"| {b / a:.3f} | {n} | {grid.pressure.shape[1]}×{grid.pressure.shape[0]} | "
                f"{np.abs(tau - tau_ref).max() / p0:.1e} | {np.abs(prof.von_mises - vm_ref).max() / p0:.1e} | "
                f"{tau[k] / p0:.4f}, {tau_ref[kr] / p0:.4f} | {z[k] / b:.3f}, {z[kr] / b:.3f} |",
                flush=True,
            )


def wheel_rail(shifts=range(-10, 7, 2), load=100e3) -> None:
    """S1002 on UIC60 (standard installation): subsurface maxima of grid and Hertz per patch."""
    from tcontact import STEEL, combined_modulus
    from tcontact.geometry.gap import solve_wheel_rail
    from tcontact.geometry.installation import Installation
    from tcontact.geometry.readers import load_profile
    from tcontact.subsurface import result_peaks

    wheel, rail = load_profile("s1002", "wheel"), load_profile("uic60", "rail")
    e_star = combined_modulus(STEEL, STEEL)
    depths = np.arange(0.0, 10.0001e-3, 0.1e-3)
    print("| shift [mm] | patch | p_max grid / Hertz [MPa] | σ_vM max grid / Hertz [MPa] | Hertz error | depth grid / Hertz [mm] | τ_orth grid / Hertz [MPa] |")
    print("|---|---|---|---|---|---|---|")
    for shift in shifts:
        res = {
            m: solve_wheel_rail(wheel, rail, Installation(shift=shift * 1e-3), load=load, e_star=e_star, method=m)
            for m in ("grid", "hertz")
        }
        for k, (g, h) in enumerate(zip(res["grid"].results, res["hertz"].results)):
            pg, ph = result_peaks(g, depths, STEEL.poisson_ratio), result_peaks(h, depths, STEEL.poisson_ratio)
            print(
                f"| {shift:+d} | {k} | {g.summary.p_max / 1e6:.0f} / {h.summary.p_max / 1e6:.0f} | "
                f"{pg.von_mises.value / 1e6:.0f} / {ph.von_mises.value / 1e6:.0f} | "
                f"{ph.von_mises.value / pg.von_mises.value - 1:+.1%} | "
                f"{pg.von_mises.depth * 1e3:.1f} / {ph.von_mises.depth * 1e3:.1f} | "
                f"{pg.tau_orth.value / 1e6:.0f} / {ph.tau_orth.value / 1e6:.0f} |",
                flush=True,
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="64,128,256,512")
    ap.add_argument("--depths", type=int, default=40)
    ap.add_argument("--sample", type=int, default=8, help="cell centres of the point-sum sample")
    ap.add_argument("--validation", action="store_true", help="grid vs Hertz axis stresses instead")
    ap.add_argument("--wheel-rail", action="store_true", help="S1002/UIC60 Hertz vs grid maxima instead")
    args = ap.parse_args()
    if args.validation:
        return validation()
    if args.wheel_rail:
        return wheel_rail()
    depths = np.linspace(0.0, 10.8e-3, args.depths)
    print(f"machine {platform.node()} {platform.machine()}, numpy {np.__version__}, {args.depths} depths\n")
    header = (
        "| n | loaded cells | block wall [s] | block CPU [s] | point sum, sample, wall [s] | "
        "point sum, all (extrapolated) [s] | ratio | max Δ / p0 |"
    )
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    block_stresses(hertz_field(16), depths[:2], NU)  # warm-up (JIT)
    rng = np.random.default_rng(0)
    for n in (int(s) for s in args.sizes.split(",")):
        field = hertz_field(n)
        t0, c0 = time.perf_counter(), time.process_time()
        blk = block_stresses(field, depths, NU, keep_components=False)
        t_block, c_block = time.perf_counter() - t0, time.process_time() - c0
        jj, ii = rng.integers(0, n, args.sample), rng.integers(0, n, args.sample)
        pts = np.column_stack(
            [np.tile(field.x[ii], depths.size), np.tile(field.y[jj], depths.size), np.repeat(depths, args.sample)]
        )
        t0 = time.perf_counter()
        s = stresses(field, pts, NU)
        t_sample = time.perf_counter() - t0
        t_all = t_sample * n * n / args.sample
        ref = np.stack([s.von_mises, s.tresca, s.sigma[:, 0, 2]], -1)
        got = np.stack([blk.von_mises[:, jj, ii], blk.tresca[:, jj, ii], blk.tau_xz[:, jj, ii]], -1).reshape(-1, 3)
        delta = np.abs(got - ref).max() / field.pressure.max()
        print(
            f"| {n} | {int(field.contact.sum())} | {t_block:.2f} | {c_block:.2f} | {t_sample:.2f} | {t_all:.0f} | "
            f"{t_all / t_block:.0f}× | {delta:.1e} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
