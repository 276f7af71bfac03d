"""``tcontact solve``: one normal contact problem with one or several methods.

Quadratic (Hertzian) gap from ``--rx/--ry``. Prints a table with units, or with ``--json``
one JSON object per method (and patch) in railway units.
"""

from __future__ import annotations

import argparse
import warnings

from ..errors import InvalidInputError, NotConvergedError
from ..gaps import QuadraticGap
from ..normal.grid import GridSettings
from ..normal.methods import NormalProblem, available_methods, solve
from ..results import RESULT_COLUMNS, result_record
from ..viz.recording import SolveRecorder, add_recording_arguments, problem_inputs, recording_from_args
from .common import add_material_arguments, contact_modulus, format_table, print_json, si
from .geometry import add_wheel_rail_solve_arguments, run_wheel_rail_solve
from .outputs import add_output_arguments, case_title, check_output_arguments, write_outputs

COLUMNS = [("method", "method", ""), *RESULT_COLUMNS]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "solve",
        help="solve a normal contact problem (grid solver by default)",
        description="Normal contact of the gap h = x²/(2 rx) + y²/(2 ry). Bare numbers: mm, N, MPa.",
    )
    p.add_argument("--rx", help="relative radius along x (rolling), e.g. 460")
    p.add_argument("--ry", help="relative radius along y (lateral), e.g. 300")
    p.add_argument("--load", required=True, help="normal force, e.g. 100kN")
    add_material_arguments(p)
    p.add_argument(
        "--method",
        default="grid",
        help="method(s), comma separated: " + ", ".join(available_methods()) + " (default grid)",
    )
    cells = p.add_mutually_exclusive_group()
    cells.add_argument("--cell", help="grid cell size, e.g. 0.1mm")
    cells.add_argument("--cells", type=int, help="number of grid cells along the longer side")
    p.add_argument("--tol", type=float, default=1e-8, help="grid stopping tolerance (default 1e-8)")
    p.add_argument("--max-iter", type=int, default=2000, help="grid iteration limit (default 2000)")
    p.add_argument(
        "--strips", type=int, help="number of strips of the strip, kp and kpec methods (default 31, 61, 61)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object per method")
    add_recording_arguments(p)
    add_output_arguments(p)
    add_wheel_rail_solve_arguments(p)
    p.set_defaults(run=run)


def grid_settings(args: argparse.Namespace) -> GridSettings:
    """Grid settings from --cell/--cells/--tol/--max-iter."""
    cell = si(args.cell, "length") if args.cell else None
    return GridSettings(cell=cell, cells=args.cells, tolerance=args.tol, max_iterations=args.max_iter)


def strip_options(args: argparse.Namespace) -> dict:
    """Per-method options {"strip": {"strips": N}, "kp": ..., "kpec": ...} from --strips."""
    if args.strips is None:
        return {}
    if args.strips < 3:
        raise InvalidInputError(f"--strips {args.strips} must be an integer >= 3")
    return {m: {"strips": args.strips} for m in ("strip", "kp", "kpec")}


def methods_from(args: argparse.Namespace) -> list[str]:
    methods = [m.strip() for m in args.method.split(",") if m.strip()]
    known = available_methods()
    for m in methods:
        if m not in known:
            raise InvalidInputError(f"unknown method {m!r}; available: {', '.join(known)}")
    return methods


def run(args: argparse.Namespace) -> int:
    check_output_arguments(args)
    if args.wheel or args.rail:
        # Wheel/rail geometry (tcontact.cli.geometry): one result per contact patch.
        return run_wheel_rail_solve(args, methods_from(args), grid_settings(args))
    if args.rx is None or args.ry is None:
        raise InvalidInputError("give --rx and --ry (mm), or --wheel/--rail/--shift, for the gap")
    gap = QuadraticGap(si(args.rx, "length"), si(args.ry, "length"))
    problem = NormalProblem(
        gap=gap,
        e_star=contact_modulus(args),
        load=si(args.load, "force"),
        curvatures=gap.curvatures,
        options={"grid": {"settings": grid_settings(args)}, **strip_options(args)},
    )
    rows = []
    status = 0
    methods = methods_from(args)
    with recording_from_args(args) as rec:
        recorder = SolveRecorder.from_args(rec, args)
        for method in methods:
            with warnings.catch_warnings():
                try:
                    result = solve(problem, method, **recorder.options(method))
                except NotConvergedError as exc:
                    if exc.result is None:
                        raise
                    result, status = exc.result, 4
                    warnings.warn(str(exc), RuntimeWarning, stacklevel=1)
            rows.append(result_record(result))
            recorder.add(result, gap=gap)
        recorder.finish(problem_inputs(problem))
        # Print before leaving the block: --serve keeps serving there.
        if args.json:
            for row in rows:
                print_json(row)
        else:
            print(format_table(rows, COLUMNS), flush=True)
    inputs = problem_inputs(problem)
    write_outputs(args, [[(r.method, r) for r in recorder.results]], title=case_title(inputs, methods))
    return status
