"""The Manchester contact benchmark, case A-2.2, with tcontact's wheelset solver.

S1002/UIC60 v3 profiles of the benchmark (tests/data), y = 0…10 mm in 0.5 mm steps with
yaw ψ = 2.4 mrad per mm, 10 kN vertical force on each wheel, G = 82 GPa, ν = 0.28, grid
cells 0.2 mm, both wheels, roll from the rigid wheelset (``rigid_roll``) compared with the
roll column of the benchmark's input table (Shackleton & Iwnicki, Vehicle System Dynamics 46,
2008). Also times each wheel's grid solve against the single-wheel solver at the same shift
without yaw (the same cell size) in the same run.

    python benchmarks/manchester_a22.py --out out/manchester      # ~2–4 min on 2 cores

Writes ``table.md`` (the docs table), ``results.csv`` and ``manchester_a22.png``.
"""

from __future__ import annotations

import argparse
import csv
import time
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from tcontact.geometry import Installation, load_profile, solve_wheel_rail  # noqa: E402
from tcontact.geometry.wheelset import WheelsetPosition, rigid_roll, solve_wheelset, wheelset_records  # noqa: E402
from tcontact.materials import Material, combined_modulus  # noqa: E402
from tcontact.normal.grid import GridSettings  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "tests" / "data"
BENCHMARK_ROLL_MRAD = [0, -0.02304, -0.05049, -0.08103, -0.1128, -0.1457, -0.1803, -0.2168, -0.2557, -0.2977,
                       -0.3554, -0.4777, -0.6272, -4.376, -6.393, -7.642, -8.606, -9.408, -10.10, -10.71, -11.26]


def run(out: Path) -> list[dict]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        wheel = load_profile(DATA / "MBench_S1002_v3.prw", "wheel")
        rail = load_profile(DATA / "MBench_UIC60_v3.prr", "rail", inclination=1 / 40)
    g, nu = 82e9, 0.28
    steel = Material(young_modulus=2 * g * (1 + nu), poisson_ratio=nu)
    e_star = combined_modulus(steel, steel)
    track = Installation()
    settings = GridSettings(cell=0.2e-3)
    rows = []
    for k, roll_ref in enumerate(BENCHMARK_ROLL_MRAD):
        y = 0.5e-3 * k
        yaw = 2.4 * y
        t0 = time.perf_counter()
        roll = rigid_roll(wheel, rail, track, y, yaw)
        t_roll = time.perf_counter() - t0
        position = WheelsetPosition(y, yaw, roll)
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            results = solve_wheelset(wheel, rail, track, position, load=1e4, e_star=e_star, settings=settings)
            t_wheelset = time.perf_counter() - t0
            t0 = time.perf_counter()
            solve_wheel_rail(wheel, rail, track.shifted(y), load=1e4, e_star=e_star, settings=settings)
            t_single = time.perf_counter() - t0
        for rec in wheelset_records(results, position):
            if rec["patch"] == "total":
                continue
            rows.append({"y_mm": y * 1e3, "yaw_mrad": yaw * 1e3, "roll_mrad": roll * 1e3, "roll_benchmark_mrad": roll_ref,
                         "side": rec["side"], "patch": rec["patch"], "normal_force_N": rec["normal_force_N"],
                         "p_max_MPa": rec["p_max_MPa"], "area_mm2": rec["area_mm2"],
                         "contact_angle_deg": rec["contact_angle_deg"], "x_contact_mm": rec["x_contact_mm"],
                         "y_contact_mm": rec["y_contact_mm"], "y_rail_mm": rec["y_rail_mm"],
                         "roll_s": t_roll, "wheelset_solve_s": t_wheelset, "single_wheel_solve_s": t_single})
        print(f"y = {y * 1e3:4.1f} mm: roll {roll * 1e3:+8.4f} mrad (benchmark {roll_ref:+8.4f}); "
              f"solve {t_wheelset:.2f} s for both wheels, single wheel {t_single:.2f} s", flush=True)
    return rows


def write(rows: list[dict], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "results.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| y [mm] | ψ [mrad] | φ tcontact [mrad] | φ benchmark [mrad] | side | patch | N [N] | p_max [MPa] "
             "| area [mm²] | γ [°] | x [mm] | y_rail [mm] |", "|" + "---|" * 12]
    for r in rows:
        lines.append(
            f"| {r['y_mm']:.1f} | {r['yaw_mrad']:.2f} | {r['roll_mrad']:+.4f} | {r['roll_benchmark_mrad']:+.4f} "
            f"| {r['side']} | {r['patch']} | {r['normal_force_N']:.0f} | {r['p_max_MPa']:.0f} | {r['area_mm2']:.1f} "
            f"| {r['contact_angle_deg']:.1f} | {r['x_contact_mm']:+.2f} | {r['y_rail_mm']:+.2f} |"
        )
    (out / "table.md").write_text("\n".join(lines) + "\n")
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    for side, marker in (("right", "o"), ("left", "s")):
        sel = [r for r in rows if r["side"] == side]
        ys = [r["y_mm"] for r in sel]
        for ax, key, label in zip(axes.flat, ("p_max_MPa", "area_mm2", "normal_force_N", "x_contact_mm"),
                                  ("p_max [MPa]", "area [mm²]", "normal force [N]", "contact x [mm]")):
            ax.plot(ys, [r[key] for r in sel], marker=marker, linestyle="none", label=f"{side} wheel")
            ax.set_xlabel("wheelset lateral displacement y [mm]")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
            ax.legend()
    fig.suptitle("Manchester benchmark A-2.2 (ψ = 2.4 mrad/mm, 10 kN per wheel, 0.2 mm cells): tcontact grid")
    fig.savefig(out / "manchester_a22.png", dpi=110)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/manchester", type=Path, help="output folder (default out/manchester)")
    args = parser.parse_args()
    write(run(args.out), args.out)
