"""``tcontact compare``: Hertz, strip, Kik–Piotrowski, KPEC and the grid solver side by side.

Two studies of the paper (Lack & Gerlici):

* Tab. 1 (default): crossed cylinders 300/300, 460/300 and 625/300 mm at 100 kN. Columns
  for exact Hertz, the tabulated Hertz of the paper, the strip method, KP, KPEC and the
  grid solver, with each method's relative error against the grid solution and against
  exact Hertz (exact for these bodies), and the paper's own printed values.
* ``--sweep``: S1002 wheel on UIC60 rail (1:40, wheel radius 460 mm), lateral shift
  −10…+10 mm at 60 kN and 100 kN (the paper's Figs. 18–21: principal axis lengths and
  p_max against the shift, Hertz vs strip), with the grid solution added. Writes a CSV and
  PNG plots into ``--out``.

Railway units at this edge: mm, N/kN, MPa; the unit is in every key and header.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
import warnings
from pathlib import Path

from ..errors import InvalidInputError, NoContactError, NotConvergedError, TContactError
from ..gaps import QuadraticGap
from ..normal.grid import GridSettings
from ..normal.methods import NormalProblem, solve
from ..results import result_record
from .common import add_material_arguments, contact_modulus, format_table, print_json, si

#: The paper's Tab. 1 (E = 2.1e5 MPa, ν = 0.277, 100 kN): full axis lengths X = 2a, Y = 2b [mm],
#: area [mm²], p_max [MPa], for its Hertz and strip columns.
PAPER_TABLE_1 = {
    (300.0, 300.0): {"hertz": (11.65, 11.65, 106.7, 1406.2), "strip": (11.33, 11.25, 101.2, 1582.0)},
    (460.0, 300.0): {"hertz": (14.47, 10.89, 123.7, 1212.5), "strip": (13.66, 10.61, 115.1, 1402.0)},
    (625.0, 300.0): {"hertz": (16.91, 10.42, 138.39, 1083.9), "strip": (15.54, 10.14, 125.8, 1289.0)},
}
TABLE_1_CASES = tuple(PAPER_TABLE_1)
TABLE_1_METHODS = ("hertz", "hertz-table", "strip", "kp", "kpec", "grid")
SWEEP_METHODS = ("hertz", "strip", "kp", "kpec", "grid")

TABLE_COLUMNS = [
    ("case", "R1/R2 [mm]", ""),
    ("method", "method", ""),
    ("axis_x_mm", "2a_x [mm]", ".3f"),
    ("axis_y_mm", "2a_y [mm]", ".3f"),
    ("area_mm2", "area [mm²]", ".2f"),
    ("p_max_MPa", "p_max [MPa]", ".1f"),
    ("err_grid_p_max_pct", "Δp/grid [%]", "+.2f"),
    ("err_grid_area_pct", "ΔA/grid [%]", "+.2f"),
    ("err_hertz_p_max_pct", "Δp/Hertz [%]", "+.2f"),
    ("err_hertz_area_pct", "ΔA/Hertz [%]", "+.2f"),
    ("wall_s", "wall [s]", ".3f"),
]

SWEEP_COLUMNS = [
    ("load_kN", "Q [kN]", ".0f"),
    ("shift_mm", "shift [mm]", "+.0f"),
    ("method", "method", ""),
    ("patches", "patches", "d"),
    ("axis_x_mm", "2a_x [mm]", ".2f"),
    ("axis_y_mm", "2a_y [mm]", ".2f"),
    ("p_max_MPa", "p_max [MPa]", ".0f"),
    ("err_grid_p_max_pct", "Δp/grid [%]", "+.1f"),
    ("wall_s", "wall [s]", ".2f"),
    ("status", "status", ""),
]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "compare",
        help="the paper's Tab. 1 (and with --sweep its S1002/UIC60 shift sweep): all methods vs grid",
        description=(
            "Hertz (exact, tabulated), strip, Kik–Piotrowski, KPEC and the grid solver side by side, "
            "with relative errors against the grid solution and exact Hertz. Bare numbers: mm, N, MPa."
        ),
    )
    add_material_arguments(p)
    p.add_argument("--load", default="100kN", help="Tab. 1 load (default 100 kN, the paper's)")
    p.add_argument("--cell", default="0.05mm", help="grid cell size of the reference solution (default 0.05 mm)")
    p.add_argument("--strips", type=int, help="strips of the strip, kp and kpec methods (default 31, 61, 61)")
    p.add_argument("--methods", help="comma-separated subset of the methods")
    p.add_argument("--sweep", action="store_true", help="the S1002/UIC60 lateral-shift sweep instead of Tab. 1")
    p.add_argument("--loads", default="60kN,100kN", help="sweep loads (default 60kN,100kN)")
    p.add_argument(
        "--shifts",
        default="-10:10:1",
        help="sweep shifts in mm as start:stop:step or a list; write --shifts=-10:10:1 (default -10:10:1)",
    )
    p.add_argument("--sweep-cell", help="grid cell of the sweep (default: the grid's own choice, 24 cells/semi-axis)")
    p.add_argument("--out", default="out/compare", help="folder for the sweep CSV and PNG plots")
    p.add_argument("--csv", help="also write the rows to this CSV file")
    p.add_argument("--json", action="store_true", help="print one JSON object per row")
    from ..viz.recording import add_recording_arguments

    add_recording_arguments(p)
    p.set_defaults(run=run)


def _methods(args, default: tuple[str, ...]) -> list[str]:
    if not args.methods:
        return list(default)
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    for m in methods:
        if m not in default:
            raise InvalidInputError(f"method {m!r} is not one of {', '.join(default)}")
    return methods


def _strip_options(strips: int | None) -> dict:
    if strips is None:
        return {}
    if strips < 3:
        raise InvalidInputError(f"--strips {strips} must be an integer >= 3")
    return {"strips": strips}


def _pct(value: float | None, ref: float | None) -> float | None:
    if value is None or ref is None or not ref or not math.isfinite(value) or not math.isfinite(ref):
        return None
    return 100.0 * (value / ref - 1.0)


def _add_errors(row: dict, grid: dict | None, hertz: dict | None) -> dict:
    for ref_name, ref in (("grid", grid), ("hertz", hertz)):
        for key, name in (
            ("p_max_MPa", "p_max"),
            ("area_mm2", "area"),
            ("axis_x_mm", "axis_x"),
            ("axis_y_mm", "axis_y"),
        ):
            row[f"err_{ref_name}_{name}_pct"] = None if ref is None else _pct(row.get(key), ref.get(key))
    return row


def _row(result, **extra) -> dict:
    rec = result_record(result)
    rec["axis_x_mm"] = 2.0 * rec["semi_axis_x_mm"]
    rec["axis_y_mm"] = 2.0 * rec["semi_axis_y_mm"]
    return {**extra, **rec}


def table_1(
    e_star: float,
    load: float = 1e5,
    *,
    cell: float = 5e-5,
    strips: int | None = None,
    methods: list[str] | None = None,
    cases=TABLE_1_CASES,
    on_case=None,
) -> list[dict]:
    """Rows of the paper's Tab. 1 for every case and method, plus the paper's printed values.

    Args:
        e_star: contact modulus E* [Pa]; load: Q [N]; cell: grid cell [m];
        strips: strips of the strip methods (None: their defaults);
        cases: (R1, R2) pairs in mm, R1 the wheel (x), R2 the rail (y).
        on_case: called as on_case(index, label, results) with each case's ContactResults.
    """
    methods = list(methods or TABLE_1_METHODS)
    rows: list[dict] = []
    for index, (r1, r2) in enumerate(cases):
        gap = QuadraticGap(r1 * 1e-3, r2 * 1e-3)
        options = {"grid": {"settings": GridSettings(cell=cell)}}
        options.update({m: _strip_options(strips) for m in ("strip", "kp", "kpec")})
        problem = NormalProblem(gap=gap, e_star=e_star, load=load, curvatures=gap.curvatures, options=options)
        case = f"{r1:g}/{r2:g}"
        found = {}
        results = []
        for method in methods:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                results.append(solve(problem, method))
            found[method] = _row(results[-1], case=case)
        if on_case is not None:
            on_case(index, case, results)
        grid = found.get("grid")
        hertz = found.get("hertz")
        for method in methods:
            rows.append(_add_errors(found[method], grid, hertz))
        paper = PAPER_TABLE_1.get((float(r1), float(r2)))
        if paper and load == 1e5:
            for name, (ax, ay, area, pmax) in paper.items():
                row = {
                    "case": case,
                    "method": f"paper {name}",
                    "axis_x_mm": ax,
                    "axis_y_mm": ay,
                    "area_mm2": area,
                    "p_max_MPa": pmax,
                    "normal_force_N": load,
                }
                rows.append(_add_errors(row, grid, hertz))
    return rows


def parse_shifts(text: str) -> list[float]:
    """Shifts in mm from ``start:stop:step`` (inclusive) or a comma list."""
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if step <= 0 or stop < start:
                raise ValueError
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            return [start + i * step for i in range(n)]
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError as exc:
        raise InvalidInputError(f"cannot read shifts {text!r}: use start:stop:step in mm, e.g. -10:10:1") from exc


def sweep(
    e_star: float,
    loads: list[float],
    shifts_mm: list[float],
    *,
    methods: list[str] | None = None,
    strips: int | None = None,
    cell: float | None = None,
    progress=None,
    on_case=None,
) -> list[dict]:
    """The S1002/UIC60 lateral-shift sweep: one row per (load, shift, method).

    Each row describes the patch carrying the largest normal force (its full axis lengths
    and p_max), with ``patches`` the number of loaded patches and ``p_max_all_MPa`` the
    highest pressure over all of them. A case that fails keeps a row with its ``status``.
    ``on_case(load, shift_mm, results)`` receives each case's main-patch ContactResults.
    """
    from ..geometry import Installation, s1002, solve_wheel_rail, uic60

    methods = list(methods or SWEEP_METHODS)
    wheel, rail = s1002(), uic60()
    rows = []
    for load in loads:
        for shift in shifts_mm:
            found = {}
            case_results = []
            for method in methods:
                start = time.perf_counter()
                row = {"load_kN": load / 1e3, "shift_mm": shift, "method": method}
                opts = {}
                if method == "grid" and cell is not None:
                    opts["settings"] = GridSettings(cell=cell)
                elif method in ("strip", "kp", "kpec"):
                    opts = _strip_options(strips)
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        res = solve_wheel_rail(
                            wheel,
                            rail,
                            Installation(shift=shift * 1e-3),
                            load=load,
                            e_star=e_star,
                            method=method,
                            **opts,
                        )
                    main = max(res.results, key=lambda r: r.summary.normal_force)
                    case_results.append(main)
                    row.update(_row(main, load_kN=load / 1e3, shift_mm=shift))
                    row["patches"] = len(res.results)
                    row["p_max_all_MPa"] = max(r.summary.p_max for r in res.results) / 1e6
                    row["status"] = "ok"
                except NotConvergedError as exc:
                    row["status"] = "not converged"
                    row["message"] = str(exc)
                except (InvalidInputError, NoContactError, TContactError) as exc:
                    row["status"] = "error"
                    row["message"] = str(exc)
                row["wall_s"] = time.perf_counter() - start
                row["method"] = method
                found[method] = row
                if progress is not None:
                    progress(row)
            if on_case is not None:
                on_case(load, shift, case_results)
            grid = found.get("grid")
            grid = grid if grid and grid.get("status") == "ok" else None
            hertz = found.get("hertz")
            hertz = hertz if hertz and hertz.get("status") == "ok" else None
            for method in methods:
                rows.append(_add_errors(found[method], grid, hertz))
    return rows


def write_csv(rows: list[dict], path: Path) -> Path:
    """All keys of all rows as columns (units in the keys); lists joined by ';'."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ";".join(map(str, v)) if isinstance(v, (list, tuple)) else v for k, v in row.items()})
    return path


_STYLE = {
    "hertz": dict(color="tab:blue", marker="o", ls="-"),
    "strip": dict(color="tab:red", marker="s", ls="-"),
    "grid": dict(color="black", marker="x", ls="--"),
    "kp": dict(color="tab:green", marker="^", ls=":"),
    "kpec": dict(color="tab:purple", marker="v", ls=":"),
}


def _shift_axes(ax, title: str, ylabel: str) -> None:
    """Title, labels (shift in mm on x), grid and legend of one sweep plot."""
    ax.set_title(title)
    ax.set_xlabel("lateral shift of the wheel [mm]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend()


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_sweep(rows: list[dict], out: Path) -> list[Path]:
    """PNG plots of the sweep: axis lengths and p_max against the shift, one pair per load."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    nan = float("nan")
    for load in sorted({r["load_kN"] for r in rows}):
        # Failed cases stay in as NaN so that the lines break there instead of bridging them.
        sel = [
            r if r.get("status") == "ok" else {**r, "axis_x_mm": nan, "axis_y_mm": nan, "p_max_MPa": nan}
            for r in rows
            if r["load_kN"] == load
        ]
        methods = [m for m in _STYLE if any(r["method"] == m for r in sel)]
        fig, (ax_x, ax_y) = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
        for m in methods:
            pts = sorted((r["shift_mm"], r["axis_x_mm"], r["axis_y_mm"]) for r in sel if r["method"] == m)
            if not pts:
                continue
            s, ax, ay = zip(*pts)
            ax_x.plot(s, ax, label=m, ms=4, **_STYLE[m])
            ax_y.plot(s, ay, label=m, ms=4, **_STYLE[m])
        _shift_axes(ax_x, f"longitudinal axis 2a_x, S1002/UIC60, Q = {load:g} kN", "2a_x [mm]")
        _shift_axes(ax_y, f"lateral axis 2a_y, S1002/UIC60, Q = {load:g} kN", "2a_y [mm]")
        files.append(_save(fig, out / f"axes_{load:g}kN.png"))

        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for m in methods:
            pts = sorted((r["shift_mm"], r["p_max_MPa"]) for r in sel if r["method"] == m)
            if pts:
                s, pm = zip(*pts)
                ax.plot(s, pm, label=m, ms=4, **_STYLE[m])
        _shift_axes(ax, f"maximum pressure, S1002/UIC60, Q = {load:g} kN", "p_max [MPa]")
        files.append(_save(fig, out / f"pmax_{load:g}kN.png"))
    return files


class _CompareRecorder:
    """Logs compare's cases into a caller-owned rerun stream (None: does nothing).

    Tab. 1: one step per body pair on the ``tab1_case`` timeline. Sweep: the lateral shift in
    µm on ``shift_um``, each method labelled with its load so 60 and 100 kN share the plots.
    """

    def __init__(self, recording, timeline: str):
        self.recording = recording
        self.timeline = timeline
        self.labels: list[str] = []

    def tab1(self, index: int, label: str, results) -> None:
        self._log(index, results)

    def sweep(self, load: float, shift_mm: float, results) -> None:
        from dataclasses import replace

        labelled = [replace(r, method=f"{r.method}@{load / 1e3:g}kN") for r in results]
        self._log(round(shift_mm * 1e3), labelled)

    def _log(self, step: int, results) -> None:
        if self.recording is None:
            return
        from ..viz.series import log_sweep_case

        for r in results:
            if r.method not in self.labels:
                self.labels.append(r.method)
        log_sweep_case(results, step, self.recording, timeline=self.timeline)

    def finish(self) -> None:
        if self.recording is None:
            return
        from ..viz.blueprint import default_blueprint
        from ..viz.recording import send_blueprint

        blueprint = default_blueprint(
            (), convergence=False, mask=None, surface=False, summary=False,
            sweep_timeline=self.timeline, sweep_field_methods=self.labels,
        )
        send_blueprint(self.recording, blueprint)


def run(args: argparse.Namespace) -> int:
    from ..viz.recording import recording_from_args

    with recording_from_args(args) as rec:
        recorder = _CompareRecorder(rec, "shift_um" if args.sweep else "tab1_case")
        status = _run(args, recorder)
        recorder.finish()
    return status


def _run(args: argparse.Namespace, recorder: _CompareRecorder) -> int:
    e_star = contact_modulus(args)
    if args.sweep:
        loads = [si(v.strip(), "force") for v in args.loads.split(",") if v.strip()]
        for q in loads:
            if not q > 0:
                raise InvalidInputError(f"sweep load {q:g} N must be > 0")
        shifts = parse_shifts(args.shifts)
        cell = si(args.sweep_cell, "length") if args.sweep_cell else None
        rows = sweep(
            e_star, loads, shifts, methods=_methods(args, SWEEP_METHODS), strips=args.strips, cell=cell,
            on_case=recorder.sweep,
        )
        out = Path(args.out)
        csv_path = write_csv(rows, out / "sweep.csv")
        files = [csv_path] + plot_sweep(rows, out)
        columns = SWEEP_COLUMNS
    else:
        load = si(args.load, "force")
        if not load > 0:
            raise InvalidInputError(f"--load {args.load} must be > 0")
        cell = si(args.cell, "length")
        rows = table_1(
            e_star, load, cell=cell, strips=args.strips, methods=_methods(args, TABLE_1_METHODS),
            on_case=recorder.tab1,
        )
        files = []
        columns = TABLE_COLUMNS
    if args.csv:
        files.append(write_csv(rows, Path(args.csv)))
    if args.json:
        for row in rows:
            print_json(row)
    else:
        print(format_table(rows, columns))
        for f in files:
            print(f"wrote {f}")
    failed = [r for r in rows if str(r.get("status", "ok")).startswith("not converged")]
    return 4 if failed and len(failed) == len(rows) else 0
