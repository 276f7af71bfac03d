"""The accuracy tables of README.md and docs/methods.md, regenerated from runs.

    .venv/bin/python scripts/readme_tables.py --run      # solve everything (about 1 min of CPU time),
                                                         # store benchmarks/results/accuracy.json
    .venv/bin/python scripts/readme_tables.py            # rewrite the tables from the stored runs
    .venv/bin/python scripts/readme_tables.py --check    # exit 1 if a table differs from them

Each table sits between ``<!-- table:NAME -->`` and ``<!-- /table:NAME -->`` in its file and
is rendered only from ``benchmarks/results/accuracy.json``, which ``--run`` writes with the
command, the machine and the date. The runs, all at Q = 100 kN (Tab. 1) or 60 and 100 kN
(sweep), E = 2.1e5 MPa and ν = 0.277 on both bodies:

* ``grid_refinement``: the grid solver against exact Hertz on the crossed cylinders 300/300
  and 460/300, window 1.25× the ellipse, N cells along its longer side, tolerance 1e-8;
* ``tab1``: every method on the paper's Tab. 1 bodies (grid cell 0.05 mm; strip 31 strips,
  KP/KPEC 61), with the paper's printed rows;
* ``strip_convergence``: the strip method on 460/300 against exact Hertz for M strips;
* ``sweep``: S1002 on 60E1 at 1:40, wheel radius 460 mm, shifts −10…+10 mm, every method on
  the patch carrying the largest normal force (grid at its default resolution, 24 cells over
  the smaller semi-axis), as ``tcontact compare --sweep`` runs it.
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import re
import statistics
import sys
import warnings
from pathlib import Path

import numpy as np

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, hertz_exact, solve_grid
from tcontact.errors import TContactError
from tcontact.geometry import Installation, s1002, solve_wheel_rail, uic60
from tcontact.normal.methods import NormalProblem, solve
from tcontact.normal.strip import StripSettings, solve_strip
from tcontact.sweep.paper import PAPER_TABLE_1

ROOT = Path(__file__).resolve().parents[1]
STORE = ROOT / "benchmarks" / "results" / "accuracy.json"
FILES = {
    "README.md": ("grid_refinement", "tab1_summary", "sweep_summary"),
    "docs/methods.md": ("tab1", "strip_convergence", "sweep"),
}

Q = 1e5
TAB1_BODIES = ((300, 300), (460, 300), (625, 300))
TAB1_METHODS = ("hertz", "hertz-table", "strip", "kp", "kpec", "grid")
SWEEP_METHODS = ("hertz", "strip", "kp", "kpec", "grid")
SWEEP_LOADS_KN = (100, 60)
SWEEP_SHIFTS_MM = tuple(range(-10, 11))
REFINEMENT = {"300/300": (0.3, 0.3), "460/300": (0.46, 0.3)}
REFINEMENT_N = (128, 256, 512, 1024)
STRIP_COUNTS = (5, 11, 21, 31, 41, 61)

#: Lack & Gerlici, Tab. 1 as printed: (R1, R2) [mm] -> method -> (2a, 2b [mm], area [mm²],
#: p_max [MPa]); one copy, in the package (tcontact.sweep.paper).
PAPER_TAB1 = {(int(r1), int(r2)): rows for (r1, r2), rows in PAPER_TABLE_1.items()}


# --------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------


def _summary(result) -> dict:
    s = result.summary
    return {
        "axis_x_mm": 2e3 * s.semi_axis_x,
        "axis_y_mm": 2e3 * s.semi_axis_y,
        "area_mm2": s.area * 1e6,
        "p_max_MPa": s.p_max / 1e6,
        "approach_mm": None if s.approach is None else s.approach * 1e3,
    }


def run_refinement(e_star: float) -> list[dict]:
    rows = []
    for case, (rx, ry) in REFINEMENT.items():
        gap = QuadraticGap(rx, ry)
        hz = hertz_exact(*gap.curvatures, Q, e_star)
        window = gap.window(Q, e_star, 1.25)
        for n in REFINEMENT_N:
            res = solve_grid(gap, e_star, load=Q, settings=GridSettings(cells=n, tolerance=1e-8), window=window)
            s = res.summary
            rows.append({
                "case": case, "N": n, "cells": [res.pressure.shape[1], res.pressure.shape[0]],
                "iterations": res.convergence.iterations, "p_max_err": s.p_max / hz.p_max - 1,
                "area_err": s.area / hz.area - 1, "approach_err": s.approach / hz.approach - 1,
            })
    return rows


def run_tab1(e_star: float) -> list[dict]:
    rows = []
    for r1, r2 in TAB1_BODIES:
        gap = QuadraticGap(r1 * 1e-3, r2 * 1e-3)
        options = {"grid": {"settings": GridSettings(cell=5e-5)}}
        problem = NormalProblem(gap=gap, e_star=e_star, load=Q, curvatures=gap.curvatures, options=options)
        for method in TAB1_METHODS:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                rows.append({"case": f"{r1}/{r2}", "method": method, **_summary(solve(problem, method))})
        for name, (ax, ay, area, pmax) in PAPER_TAB1[(r1, r2)].items():
            rows.append({"case": f"{r1}/{r2}", "method": f"paper {name}", "axis_x_mm": ax, "axis_y_mm": ay,
                         "area_mm2": area, "p_max_MPa": pmax, "approach_mm": None})
    return rows


def run_strip_convergence(e_star: float) -> list[dict]:
    gap = QuadraticGap(0.46, 0.3)
    hz = hertz_exact(*gap.curvatures, Q, e_star)
    rows = []
    for m in STRIP_COUNTS:
        s = solve_strip(gap, e_star, Q, settings=StripSettings(strips=m)).summary
        rows.append({"strips": m, "p_max_err": s.p_max / hz.p_max - 1, "area_err": s.area / hz.area - 1,
                     "semi_axis_y_err": s.semi_axis_y / hz.semi_axis_y - 1, "approach_err": s.approach / hz.approach - 1})
    return rows


def run_sweep(e_star: float) -> list[dict]:
    rows = []
    wheel, rail = s1002(), uic60()
    for load in SWEEP_LOADS_KN:
        for shift in SWEEP_SHIFTS_MM:
            for method in SWEEP_METHODS:
                row = {"load_kN": load, "shift_mm": shift, "method": method}
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        res = solve_wheel_rail(wheel, rail, Installation(shift=shift * 1e-3), load=load * 1e3,
                                               e_star=e_star, method=method)
                    main = max(res.results, key=lambda r: r.summary.normal_force)
                    row.update(_summary(main), status="ok", patches=len(res.results))
                except TContactError as exc:
                    row.update(status=type(exc).__name__, message=str(exc))
                rows.append(row)
    return rows


def run_all() -> dict:
    e_star = combined_modulus(STEEL, STEEL)
    solve_grid(QuadraticGap(0.3, 0.3), e_star, load=Q, settings=GridSettings(cells=16))  # JIT warm-up
    return {
        "command": "scripts/readme_tables.py --run",
        "machine": f"{platform.node()} {platform.machine()}, numpy {np.__version__}",
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "grid_refinement": run_refinement(e_star),
        "tab1": run_tab1(e_star),
        "strip_convergence": run_strip_convergence(e_star),
        "sweep": run_sweep(e_star),
    }


# --------------------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------------------


def _pct(value: float, ref: float) -> float:
    return 100.0 * (value / ref - 1.0)


def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def table_grid_refinement(data: dict) -> str:
    rows = [[r["case"], str(r["N"]), "×".join(map(str, r["cells"])), str(r["iterations"]),
             f"{r['p_max_err']:+.2e}", f"{r['area_err']:+.2e}", f"{r['approach_err']:+.2e}"]
            for r in data["grid_refinement"]]
    return _table(["case", "N", "cells", "iterations", "Δp_max", "Δarea", "Δδ"], rows)


def _by(rows: list[dict], *keys: str) -> dict:
    return {tuple(r[k] for k in keys): r for r in rows}


def table_tab1_summary(data: dict) -> str:
    """Per method and body: p_max and area against exact Hertz [%]."""
    by = _by(data["tab1"], "case", "method")
    cases = [f"{a}/{b}" for a, b in TAB1_BODIES]
    methods = [m for m in TAB1_METHODS if m != "hertz"] + ["paper hertz", "paper strip"]
    rows = []
    for m in methods:
        row = ["grid (0.05 mm)" if m == "grid" else m]
        for c in cases:
            r, hz = by[(c, m)], by[(c, "hertz")]
            row.append(f"{_pct(r['p_max_MPa'], hz['p_max_MPa']):+.2f} / {_pct(r['area_mm2'], hz['area_mm2']):+.2f}")
        rows.append(row)
    return _table(["method"] + [f"{c}: Δp_max / Δarea [%]" for c in cases], rows)


def table_tab1(data: dict) -> str:
    """Every row of Tab. 1 with errors against the grid and exact Hertz [%]."""
    by = _by(data["tab1"], "case", "method")
    rows = []
    for r in data["tab1"]:
        grid, hz = by[(r["case"], "grid")], by[(r["case"], "hertz")]
        rows.append([r["case"], r["method"], f"{r['axis_x_mm']:.3f}", f"{r['axis_y_mm']:.3f}", f"{r['area_mm2']:.2f}",
                     f"{r['p_max_MPa']:.1f}"] + [f"{_pct(r[k], ref[k]):+.2f}" for ref in (grid, hz)
                                                 for k in ("p_max_MPa", "area_mm2")])
    header = ["R1/R2 [mm]", "method", "2a_x [mm]", "2a_y [mm]", "area [mm²]", "p_max [MPa]", "Δp_max vs grid [%]",
              "Δarea vs grid [%]", "Δp_max vs Hertz [%]", "Δarea vs Hertz [%]"]
    return _table(header, rows)


def table_strip_convergence(data: dict) -> str:
    rows = data["strip_convergence"]
    lines = [("Δp_max 460/300", "p_max_err"), ("Δarea 460/300", "area_err"), ("Δa_y 460/300", "semi_axis_y_err"),
             ("Δδ 460/300", "approach_err")]
    return _table(["strips M"] + [str(r["strips"]) for r in rows],
                  [[label] + [f"{r[key]:+.1e}" for r in rows] for label, key in lines])


def sweep_errors(data: dict, method: str) -> tuple[list[tuple], int]:
    """(|Δp_max| [%], |Δarea| [%], shift, load) against the grid for every case both solved, and
    the number of cases ``method`` did not solve."""
    by = _by(data["sweep"], "load_kN", "shift_mm", "method")
    out, failed = [], 0
    for (load, shift, m), r in by.items():
        if m != method:
            continue
        grid = by[(load, shift, "grid")]
        if r["status"] != "ok":
            failed += 1
        elif grid["status"] == "ok":
            out.append((abs(_pct(r["p_max_MPa"], grid["p_max_MPa"])), abs(_pct(r["area_mm2"], grid["area_mm2"])),
                        shift, load))
    return out, failed


def table_sweep_summary(data: dict) -> str:
    rows = []
    for m in (m for m in SWEEP_METHODS if m != "grid"):
        errs, failed = sweep_errors(data, m)
        worst_p = max(errs, key=lambda e: e[0])
        worst_a = max(errs, key=lambda e: e[1])
        rows.append([m, str(len(errs) + failed), str(failed), f"{statistics.median(e[0] for e in errs):.2f}",
                     f"{worst_p[0]:.1f} ({worst_p[2]:+d} mm, {worst_p[3]} kN)",
                     f"{statistics.median(e[1] for e in errs):.2f}",
                     f"{worst_a[1]:.1f} ({worst_a[2]:+d} mm, {worst_a[3]} kN)"])
    header = ["method", "cases", "failed", "median |Δp_max| [%]", "max |Δp_max| [%] (where)", "median |Δarea| [%]",
              "max |Δarea| [%] (where)"]
    return _table(header, rows)


def table_sweep(data: dict) -> str:
    """p_max [MPa] per case and method, and after it the errors in p_max / area against the grid."""
    by = _by(data["sweep"], "load_kN", "shift_mm", "method")
    rows = []
    for load in SWEEP_LOADS_KN:
        for shift in SWEEP_SHIFTS_MM:
            grid = by[(load, shift, "grid")]
            row = [f"{shift:+d}" if shift else "0", str(load)]
            for m in SWEEP_METHODS:
                r = by[(load, shift, m)]
                if r["status"] != "ok":
                    row.append(r["status"])
                elif m == "grid":
                    row.append(f"{r['p_max_MPa']:.0f}")
                else:
                    row.append(f"{r['p_max_MPa']:.0f} {_pct(r['p_max_MPa'], grid['p_max_MPa']):+.1f}/"
                               f"{_pct(r['area_mm2'], grid['area_mm2']):+.1f}")
            rows.append(row)
    return _table(["shift [mm]", "Q [kN]", "Hertz", "strip", "KP", "KPEC", "grid"], rows)


TABLES = {
    "grid_refinement": table_grid_refinement,
    "tab1_summary": table_tab1_summary,
    "tab1": table_tab1,
    "strip_convergence": table_strip_convergence,
    "sweep_summary": table_sweep_summary,
    "sweep": table_sweep,
}


# --------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------


def _block(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- table:{name} -->\n)(.*?)(<!-- /table:{name} -->)", re.S)


def render(text: str, names: tuple[str, ...], data: dict) -> str:
    """``text`` with the block of every table in ``names`` replaced by its rendering."""
    for name in names:
        pattern = _block(name)
        if not pattern.search(text):
            raise SystemExit(f"no <!-- table:{name} --> … <!-- /table:{name} --> block")
        table = TABLES[name](data) + "\n"
        text = pattern.sub(lambda m, t=table: m.group(1) + t + m.group(3), text)
    return text


def check(data: dict) -> list[str]:
    """The files whose tables differ from the rendering of ``data``."""
    stale = []
    for rel, names in FILES.items():
        text = (ROOT / rel).read_text()
        if render(text, names, data) != text:
            stale.append(rel)
    return stale


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="solve everything and store the results first")
    ap.add_argument("--check", action="store_true", help="exit 1 if a table differs from the stored results")
    args = ap.parse_args(argv)
    if args.run and args.check:
        ap.error("--run and --check exclude each other")
    if args.run:
        STORE.parent.mkdir(parents=True, exist_ok=True)
        STORE.write_text(json.dumps(run_all(), indent=1) + "\n")
    data = json.loads(STORE.read_text())
    if args.check:
        stale = check(data)
        for rel in stale:
            print(f"{rel}: tables differ from {STORE.relative_to(ROOT)}; run scripts/readme_tables.py", file=sys.stderr)
        return 1 if stale else 0
    for rel, names in FILES.items():
        path = ROOT / rel
        path.write_text(render(path.read_text(), names, data))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
