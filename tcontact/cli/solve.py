"""``tcontact solve``: one normal contact problem with one or several methods.

Quadratic (Hertzian) gap from ``--rx/--ry``, or a wheel/rail patch set from
``--wheel/--rail/--shift`` (:mod:`tcontact.cli.geometry`). Prints a table with units, or with
``--json`` one JSON object per method (and patch) in railway units.

Every option is honoured by the problem it is given for, or refused (exit 2): ``--rx`` with
``--wheel``, ``--shift`` without it, ``--strips`` with no strip method, grid options with no
grid method. When one method of several fails, the others are still printed and the exit
status says so (3 invalid input, else 4 not converged).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from functools import partial

from ..errors import DomainTooSmallError, InvalidInputError, NoContactError, NotConvergedError, UsageError
from ..gaps import QuadraticGap
from ..normal.grid import GridSettings
from ..normal.methods import NormalProblem, available_methods, solve
from ..results import RESULT_COLUMNS, result_record
from ..subsurface import (
    SUBSURFACE_COLUMNS,
    SUBSURFACE_LOAD_COLUMN,
    parse_depths,
    subsurface_record,
    tangential_subsurface_record,
)
from ..tangential.records import TANGENTIAL_COLUMNS, pair_settings, parse_tangential_request, tangential_solutions
from ..viz.recording import (
    SolveRecorder,
    add_recording_arguments,
    problem_inputs,
    recording_from_args,
)
from .commands import SUBCOMMANDS
from .common import (
    BARE_UNITS,
    add_material_arguments,
    check_output_file,
    contact_modulus,
    failure_status,
    format_table,
    mark_unconverged,
    materials_from,
    positive,
    print_json,
)
from .geometry import add_wheel_rail_solve_arguments, refuse_wheel_rail_options, run_wheel_rail_solve
from .outputs import (
    add_output_arguments,
    case_title,
    check_output_arguments,
    cut_y,
    subsurface_views_for,
    write_outputs,
)

COLUMNS = [("method", "method", ""), *RESULT_COLUMNS]

#: Loosest grid tolerance that is still called converged: at 1e-3 the relative pressure
#: change per iteration bounds p_max and area errors well below the percent level; looser
#: stops (e.g. 10) end after one iteration tens of percent off.
MAX_TOLERANCE = 1e-3
DEFAULT_TOLERANCE = 1e-8
DEFAULT_MAX_ITERATIONS = 2000
STRIP_METHODS = ("strip", "kp", "kpec")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "solve",
        help=SUBCOMMANDS["solve"],
        description=(
            "Normal contact of the gap h = x²/(2 rx) + y²/(2 ry), or of a wheel on a rail "
            f"(--wheel/--rail/--shift). Units: {BARE_UNITS}; a suffix overrides (100kN, 0.1mm)."
        ),
    )
    p.add_argument("--rx", help="relative radius along x (rolling) in mm, e.g. 460 or 0.46m")
    p.add_argument("--ry", help="relative radius along y (lateral) in mm, e.g. 300")
    p.add_argument(
        "--load", required=True, help="normal force; a bare number is N (80 is 80 N), e.g. 100kN or 1e5"
    )
    add_material_arguments(p)
    p.add_argument(
        "--method",
        default="grid",
        help="method(s), comma separated: " + ", ".join(available_methods()) + " (default grid)",
    )
    cells = p.add_mutually_exclusive_group()
    cells.add_argument("--cell", help="grid cell size, e.g. 0.1mm (a bare number is mm)")
    cells.add_argument("--cells", type=int, help="number of grid cells along the longer side")
    p.add_argument(
        "--tol",
        type=float,
        help=f"grid stopping tolerance, at most {MAX_TOLERANCE:g} (default {DEFAULT_TOLERANCE:g})",
    )
    p.add_argument("--max-iter", type=int, help=f"grid iteration limit (default {DEFAULT_MAX_ITERATIONS})")
    p.add_argument(
        "--strips", type=int, help="number of strips of the strip, kp and kpec methods (default 31, 61, 61)"
    )
    p.add_argument("--creepage", help="tangential problem: creepages ξ,η (dimensionless), e.g. 1e-3,0")
    p.add_argument("--spin", help="spin creepage φ in 1/mm (suffix /mm or /m), e.g. 1e-5/mm")
    p.add_argument("--friction", help="Coulomb friction coefficient μ of the tangential problem, e.g. 0.3")
    p.add_argument("--tangential", help="tangential method: exact (default), fastsim or both")
    p.add_argument(
        "--cut-y", metavar="Y",
        help="with --png and the tangential problem: y of the traction cuts in FILE_tangential.png "
        "(default the row nearest the load centre), e.g. -2 or -2mm (a bare number is mm)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object per method")
    p.add_argument(
        "--subsurface",
        action="store_true",
        help="add the subsurface maxima (von Mises, Tresca with depths, orthogonal shear) to every row",
    )
    p.add_argument("--depth", help="depths below the surface for --subsurface (default 0:10:0.25mm)")
    add_recording_arguments(p)
    add_output_arguments(p)
    add_wheel_rail_solve_arguments(p)
    p.set_defaults(run=run)


def methods_from(args: argparse.Namespace) -> list[str]:
    """The --method list; refuses unknown, repeated and empty names."""
    methods = [m.strip() for m in args.method.split(",")]
    if not any(methods):
        raise InvalidInputError(f"--method {args.method!r} names no method; available: {', '.join(available_methods())}")
    known = available_methods()
    for m in methods:
        if m not in known:
            raise InvalidInputError(f"--method: unknown method {m!r}; available: {', '.join(known)}")
    if len(set(methods)) != len(methods):
        raise InvalidInputError(f"--method {args.method!r} names a method twice")
    return methods


def refuse_unused_options(args: argparse.Namespace, methods: list[str]) -> None:
    """Options that none of the chosen methods reads are refused (UsageError, exit 2)."""
    grid_options = [name for name, value in (("--cell", args.cell), ("--cells", args.cells), ("--tol", args.tol),
                                             ("--max-iter", args.max_iter)) if value is not None]
    if grid_options and "grid" not in methods:
        raise UsageError(f"{', '.join(grid_options)} only apply to the grid method: add grid to --method")
    if args.strips is not None and not set(STRIP_METHODS) & set(methods):
        raise UsageError(f"--strips only applies to the methods {', '.join(STRIP_METHODS)}: add one to --method")


def grid_settings(args: argparse.Namespace) -> GridSettings:
    """Grid settings from --cell/--cells/--tol/--max-iter (tolerance at most MAX_TOLERANCE)."""
    tolerance = DEFAULT_TOLERANCE if args.tol is None else args.tol
    if not tolerance <= MAX_TOLERANCE:
        raise InvalidInputError(
            f"--tol {tolerance:g} is looser than {MAX_TOLERANCE:g}: a solve stopped there cannot be "
            "called converged; give a tolerance from 1e-12 to 1e-3"
        )
    cell = positive(args.cell, "length", "--cell") if args.cell else None
    max_iterations = DEFAULT_MAX_ITERATIONS if args.max_iter is None else args.max_iter
    if max_iterations < 1:
        raise InvalidInputError(f"--max-iter {max_iterations} must be >= 1")
    return GridSettings(cell=cell, cells=args.cells, tolerance=tolerance, max_iterations=max_iterations)


def strip_options(args: argparse.Namespace) -> dict:
    """Per-method options {"strip": {"strips": N}, "kp": ..., "kpec": ...} from --strips."""
    if args.strips is None:
        return {}
    if args.strips < 3:
        raise InvalidInputError(f"--strips {args.strips} must be an integer >= 3")
    return {m: {"strips": args.strips} for m in STRIP_METHODS}


def run(args: argparse.Namespace) -> int:
    if args.depth and not args.subsurface:
        raise UsageError("--depth needs --subsurface")
    methods = methods_from(args)
    refuse_unused_options(args, methods)
    settings = grid_settings(args)
    strips = strip_options(args)
    if args.rrd:
        check_output_file(args.rrd, "--rrd")
    check_output_arguments(args)
    if args.wheel or args.rail:
        refuse_wheel_rail_options(args, quadratic=False)
        tangential = parse_tangential_request(args.creepage, args.spin, args.friction, args.tangential)
        cut_y(args, tangential is not None)  # refused before anything is solved where it does not apply
        # Wheel/rail geometry (tcontact.cli.geometry): one result per contact patch, each with
        # the tangential problem in its contact plane when asked for.
        return run_wheel_rail_solve(args, methods, settings, strips,
                                    tangential=tangential, t_settings=pair_settings(*materials_from(args)))
    refuse_wheel_rail_options(args, quadratic=True)
    if args.rx is None or args.ry is None:
        raise InvalidInputError("give --rx and --ry (mm), or --wheel and --rail (and --shift), for the gap")
    gap = QuadraticGap(positive(args.rx, "length", "--rx"), positive(args.ry, "length", "--ry"))
    problem = NormalProblem(
        gap=gap,
        e_star=contact_modulus(args),
        load=positive(args.load, "force", "--load"),
        curvatures=gap.curvatures,
        options={"grid": {"settings": settings}, **strips},
    )
    return solve_quadratic(args, problem, methods)


def solve_quadratic(args: argparse.Namespace, problem: NormalProblem, methods: list[str]) -> int:
    """Solve ``problem`` with each method, record if asked, print the rows; the exit status."""
    rows = []
    status = 0
    tangential = parse_tangential_request(args.creepage, args.spin, args.friction, args.tangential)
    cut_y(args, tangential is not None)  # refused before anything is solved where it does not apply
    t_settings = pair_settings(*materials_from(args))
    solutions = []  # (normal method, TangentialResult): recording, figure, fields
    with recording_from_args(args) as rec:
        recorder = SolveRecorder.from_args(rec, args)
        for method in methods:
            with warnings.catch_warnings():
                try:
                    result = solve(problem, method, **recorder.options(method))
                except NotConvergedError as exc:
                    if exc.result is None:
                        raise
                    result, status = exc.result, failure_status(status, exc)
                    print(f"tcontact: {method}: {exc}", file=sys.stderr)
                except (InvalidInputError, DomainTooSmallError, NoContactError) as exc:
                    if len(methods) == 1:
                        raise
                    status = failure_status(status, exc)
                    print(f"tcontact: error: {method}: {exc}", file=sys.stderr)
                    rows.append({"method": method, "error": str(exc)})
                    continue
            row = result_record(result)
            depths = parse_depths(args.depth) if args.subsurface else None
            if depths is not None and tangential is None:
                row.update(subsurface_record(result, depths, float(args.poisson)))
            # with a tangential problem the stresses include each method's traction (body 1)
            with_q = None if depths is None or tangential is None else partial(
                tangential_subsurface_record, depths=depths, poisson=float(args.poisson))
            t_rows, t_status, t_results = tangential_solutions(result, row, tangential, t_settings, with_q)
            rows.extend(t_rows)
            status = status or t_status
            recorder.add(result, gap=problem.gap)
            for t_result in t_results:
                recorder.add_tangential(method, t_result)
                solutions.append((method, t_result))
        views = subsurface_views_for(args, [(r.method, r) for r in recorder.results])
        recorder.finish(problem_inputs(problem), subsurface=list((views or {}).values()))
        # Print before leaving the block: --serve keeps serving there.
        extra = (list(SUBSURFACE_COLUMNS) if args.subsurface else []) + (list(TANGENTIAL_COLUMNS) if tangential else [])
        extra += [SUBSURFACE_LOAD_COLUMN] if args.subsurface and tangential else []
        print_rows(rows, args.json, COLUMNS + extra)
    write_outputs(args, [[(r.method, r) for r in recorder.results]],
                  title=case_title(problem_inputs(problem), methods), tangential=solutions, subsurface=views)
    return status


def print_rows(rows: list[dict], as_json: bool, columns=None) -> None:
    """JSON lines (failed methods as {"method", "error"}) or the table (``columns``, default
    COLUMNS) of the methods that succeeded."""
    if as_json:
        for row in rows:
            print_json(row)
    else:
        print(format_table(mark_unconverged([r for r in rows if "error" not in r]), columns or COLUMNS), flush=True)
