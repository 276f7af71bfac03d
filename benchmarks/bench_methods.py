"""Every normal-contact method side by side: wall time per case and error against the grid.

    .venv/bin/python benchmarks/bench_methods.py [--loads 60kN,100kN] [--shifts=-10:10:1]
                                                 [--repeat 3] [--strips N] [--cell 0.05mm]

Cases: the paper's Tab. 1 crossed cylinders at 100 kN and the S1002/UIC60 lateral-shift
sweep. For the sweep the contact geometry (search, gaps, Hertz load split) is built once
per case outside the timing; only ``tcontact.normal.methods.solve`` on each loaded patch is
timed (best of ``--repeat``, after a warm-up call so no JIT or import is timed). Prints
Markdown tables: per method the median and maximum wall time per case, failures, and the
median and largest |error| in p_max and area against the grid solution of the same case.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
import warnings

import numpy as np

from tcontact import STEEL, combined_modulus
from tcontact.errors import TContactError
from tcontact.gaps import QuadraticGap
from tcontact.normal.grid import GridSettings
from tcontact.normal.methods import NormalProblem, solve
from tcontact.sweep.paper import TABLE_1_CASES
from tcontact.units import parse_force, parse_length, parse_values

METHODS = ("hertz", "hertz-table", "kp", "kpec", "strip", "grid")


def _time(problem: NormalProblem, method: str, repeat: int, options: dict):
    best, result = np.inf, None
    for _ in range(repeat if method != "grid" else 1):
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = solve(problem, method, **options.get(method, {}))
        best = min(best, time.perf_counter() - start)
    return best, result


def _cases(args, e_star):
    """(label, [NormalProblem per patch]) for Tab. 1 and the sweep."""
    for r1, r2 in TABLE_1_CASES:
        gap = QuadraticGap(r1 * 1e-3, r2 * 1e-3)
        yield "tab1", f"{r1:g}/{r2:g}", [NormalProblem(gap=gap, e_star=e_star, load=1e5, curvatures=gap.curvatures)]
    if args.no_sweep:
        return
    from tcontact.geometry import Installation, s1002, uic60, wheel_rail_problems

    wheel, rail = s1002(), uic60()
    for load in [parse_force(v) for v in args.loads.split(",")]:
        for shift in (s * 1e3 for s in parse_values(args.shifts, "length", "--shifts")):
            try:
                problems = [
                    p for _, p in wheel_rail_problems(wheel, rail, Installation(shift=shift * 1e-3), load, e_star)
                ]
            except TContactError as exc:
                print(f"# skipped {load / 1e3:g} kN {shift:+g} mm: {exc}")
                continue
            yield "sweep", f"{load / 1e3:g}kN {shift:+g}mm", problems


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--loads", default="60kN,100kN")
    ap.add_argument("--shifts", default="-10:10:1")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--strips", type=int, default=None)
    ap.add_argument("--cell", default="0.05mm", help="grid cell for Tab. 1 (the sweep uses the grid default)")
    ap.add_argument("--no-sweep", action="store_true")
    args = ap.parse_args()
    e_star = combined_modulus(STEEL, STEEL)
    strip_opts = {} if args.strips is None else {"strips": args.strips}
    tab1_opts = {"grid": {"settings": GridSettings(cell=parse_length(args.cell))}}
    tab1_opts.update({m: strip_opts for m in ("strip", "kp", "kpec")})
    sweep_opts = {m: strip_opts for m in ("strip", "kp", "kpec")}

    warm = QuadraticGap(0.46, 0.3)
    for m in METHODS:  # imports, JIT, caches
        _time(NormalProblem(gap=warm, e_star=e_star, load=1e5, curvatures=warm.curvatures), m, 1, {})

    stats: dict = {}
    tab1_rows = []
    for kind, label, problems in _cases(args, e_star):
        opts = tab1_opts if kind == "tab1" else sweep_opts
        per_method = {}
        for m in METHODS:
            wall, results, failed = 0.0, [], False
            for problem in problems:
                try:
                    t, res = _time(problem, m, args.repeat, opts)
                except TContactError:
                    failed = True
                    break
                wall += t
                results.append(res)
            per_method[m] = None if failed else (wall, results)
        grid = per_method.get("grid")
        for m in METHODS:
            st = stats.setdefault((kind, m), {"wall": [], "dp": [], "da": [], "failed": 0})
            got = per_method[m]
            if got is None:
                st["failed"] += 1
                continue
            wall, results = got
            st["wall"].append(wall)
            main_res = max(results, key=lambda r: r.summary.normal_force)
            if grid is not None and m != "grid":
                g = max(grid[1], key=lambda r: r.summary.normal_force).summary
                st["dp"].append(abs(main_res.summary.p_max / g.p_max - 1) * 100)
                st["da"].append(abs(main_res.summary.area / g.area - 1) * 100)
            if kind == "tab1":
                tab1_rows.append((label, m, wall, main_res.summary.p_max / 1e6, main_res.summary.area * 1e6))

    print(f"# {platform.node()} {platform.machine()}, numpy {np.__version__}, best of {args.repeat}")
    print("\n## Tab. 1 (100 kN), per case\n")
    print("| case | method | wall [ms] | p_max [MPa] | area [mm²] |")
    print("|---|---|---|---|---|")
    for label, m, wall, pm, area in tab1_rows:
        print(f"| {label} | {m} | {wall * 1e3:.2f} | {pm:.1f} | {area:.2f} |")
    for kind, title in (("tab1", "Tab. 1 cylinders"), ("sweep", "S1002/UIC60 sweep")):
        if not any(k == kind for k, _ in stats):
            continue
        print(f"\n## {title}: per method\n")
        print(
            "| method | cases | failed | median wall [ms] | max wall [ms] | median |Δp_max| vs grid [%] "
            "| max |Δp_max| [%] | median |Δarea| [%] | max |Δarea| [%] |"
        )
        print("|---|---|---|---|---|---|---|---|---|")
        for m in METHODS:
            st = stats[(kind, m)]
            w = st["wall"]
            n = len(w) + st["failed"]

            def fmt(v, f="{:.2f}"):
                return f.format(v) if v is not None else "–"

            med = lambda xs: statistics.median(xs) if xs else None  # noqa: E731
            mx = lambda xs: max(xs) if xs else None  # noqa: E731
            print(
                f"| {m} | {n} | {st['failed']} | {fmt(med(w) and med(w) * 1e3)} | {fmt(mx(w) and mx(w) * 1e3)} | "
                f"{fmt(med(st['dp']))} | {fmt(mx(st['dp']))} | {fmt(med(st['da']))} | {fmt(mx(st['da']))} |"
            )


if __name__ == "__main__":
    main()
