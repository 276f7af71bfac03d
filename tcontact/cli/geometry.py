"""``tcontact geometry``: wheel/rail contact points over a range of lateral shifts.

Prints, per shift, every local minimum of the vertical gap (the touching point and the
second points with their clearance): positions on wheel and rail, contact angle, rolling
radius and the signed lateral radii. ``--json``: one object per shift and point.

Also holds the wheel/rail options shared with ``tcontact solve --wheel ... --rail ...``.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from dataclasses import replace
from functools import partial
from pathlib import Path

from ..errors import DomainTooSmallError, InvalidInputError, NoContactError, NotConvergedError, UsageError
from ..geometry.gap import solve_wheel_rail
from ..results import RESULT_COLUMNS
from ..subsurface import (
    SUBSURFACE_COLUMNS,
    SUBSURFACE_LOAD_COLUMN,
    parse_depths,
    subsurface_record,
    tangential_subsurface_record,
)
from ..tangential.records import TANGENTIAL_COLUMNS, tangential_solutions
from ..units import parse_quantity, parse_ratio, parse_values
from .commands import SUBCOMMANDS
from .common import failure_status, format_table, mark_unconverged, option, print_json
from .outputs import patch_label, record_and_write_wheel_rail
from .profile_options import add_profile_arguments, profiles_from_args

COLUMNS = [
    ("shift_mm", "shift [mm]", "+.2f"),
    ("point", "pt", "d"),
    ("y_wheel_mm", "y_wheel [mm]", ".3f"),
    ("y_rail_mm", "y_rail [mm]", ".3f"),
    ("contact_angle_deg", "γ [°]", ".2f"),
    ("rolling_radius_mm", "r [mm]", ".3f"),
    ("wheel_radius_mm", "R_wheel [mm]", ".2f"),
    ("rail_radius_mm", "R_rail [mm]", ".2f"),
    ("clearance_mm", "clearance [mm]", ".4f"),
    ("curvature_trusted", "radii ok", ""),
]


#: Defaults of the wheel/rail options (railway units as typed on the command line). The
#: options themselves default to None, so that a quadratic solve can refuse them when given.
#: The wheel/rail-only options of ``tcontact solve``: (attribute, option).
WHEEL_RAIL_ONLY = (
    ("shift", "--shift"),
    ("wheel_radius", "--wheel-radius"),
    ("inclination", "--inclination"),
    ("roll", "--roll"),
    ("gauge", "--gauge"),
    ("rail_file_inclination", "--rail-file-inclination"),
    ("load_component", "--load-component"),
)


def add_wheel_rail_arguments(p: argparse.ArgumentParser, *, shift_help: str) -> None:
    """--wheel/--rail/--shift/--wheel-radius/--inclination/--roll/--gauge/--rail-file-inclination."""
    p.add_argument("--wheel", help="wheel profile: s1002 or a file (.prw, .csv, .ban)")
    p.add_argument(
        "--rail", help="rail profile: uic60 (60e1), uic60-en13674, 60e2 or a file (.prr, .csv, .ban)"
    )
    p.add_argument("--shift", help=shift_help)
    p.add_argument("--wheel-radius", help="nominal wheel radius (default 460 mm)")
    p.add_argument("--inclination", help="rail inclination (default 1/40)")
    p.add_argument("--roll", help="wheel roll angle, bare number in rad (or mrad, deg), + lifts the field side (default 0)")
    p.add_argument("--gauge", help="track gauge at 14 mm below the top (default 1435 mm)")
    add_profile_arguments(p)


def profile_path_check(text: str, what: str) -> None:
    """A directory given as a profile is named as one (the reader would call it an unknown name)."""
    if Path(text).is_dir():
        raise InvalidInputError(f"{what} {text!r} is a directory: give a profile file or a built-in name")


def profiles_from(args: argparse.Namespace):
    """(wheel, rail) profiles from --wheel/--rail and their profile-file options."""
    if args.wheel:
        profile_path_check(args.wheel, "--wheel")
    if args.rail:
        profile_path_check(args.rail, "--rail")
    return profiles_from_args(args)


def installation_from(args: argparse.Namespace, shift: float = 0.0):
    """:class:`Installation` from the wheel/rail options (shift in m)."""
    from ..geometry.installation import Installation

    return Installation(
        inclination=parse_ratio(option(args, "inclination"), "--inclination"),
        gauge=parse_quantity(option(args, "gauge"), "length", "--gauge"),
        wheel_radius=parse_quantity(option(args, "wheel_radius"), "length", "--wheel-radius"),
        shift=shift,
        roll=parse_quantity(option(args, "roll"), "angle", "--roll"),
    )


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "geometry",
        help=SUBCOMMANDS["geometry"],
        description=(
            "Contact search of a wheel on an inclined rail: every local minimum of the vertical gap "
            "(second points with their clearance). Lengths in mm."
        ),
    )
    add_wheel_rail_arguments(p, shift_help="lateral shift(s) in mm: -10:10:1, 3 or 1,2,5 (default 0)")
    p.add_argument(
        "--max-clearance", default=None, help="list only points with at most this clearance (e.g. 1mm)"
    )
    p.add_argument("--json", action="store_true", help="one JSON object per shift and contact point")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..geometry.search import contact_search

    wheel, rail = profiles_from(args)
    shifts = parse_values(args.shift or "0", "length", "--shift")
    max_clearance = math.inf
    if args.max_clearance is not None:
        max_clearance = parse_quantity(args.max_clearance, "length", "--max-clearance")
        if max_clearance < 0.0:
            raise InvalidInputError(
                f"--max-clearance {args.max_clearance} must be >= 0 (the touching point has clearance 0)"
            )
    rows = []
    status = 0
    for shift in shifts:
        try:
            result = contact_search(wheel, rail, installation_from(args, shift))
        except NoContactError as exc:
            if len(shifts) == 1:
                raise
            rows.append({"shift_mm": shift * 1e3, "error": str(exc)})
            status = 3
            continue
        rows += [p.record(shift) for p in result.points if p.clearance <= max_clearance]
    if args.json:
        for row in rows:
            print_json(row)
    else:
        print(format_table([r for r in rows if "error" not in r], COLUMNS))
        for r in rows:
            if "error" in r:
                print(f"shift {r['shift_mm']:+.2f} mm: {r['error']}")
    return status


# ---------------------------------------------------------------------------- tcontact solve

# Per patch the force is the patch's normal force N (Q is the wheel load).
SOLVE_COLUMNS = [
    ("patch", "patch", ""),
    ("method", "method", ""),
    ("contact_angle_deg", "γ [°]", ".2f"),
    ("normal_force_N", "N [N]", ".6g"),
    *RESULT_COLUMNS[1:],
    ("curvature_trusted", "radii ok", ""),
]


def add_wheel_rail_solve_arguments(p: argparse.ArgumentParser) -> None:
    """The wheel/rail options of ``tcontact solve`` (used instead of --rx/--ry)."""
    group = p.add_argument_group("wheel/rail (instead of --rx/--ry)")
    add_wheel_rail_arguments(group, shift_help="lateral shift of the wheel in mm, + towards the field side")
    group.add_argument(
        "--load-component",
        choices=("vertical", "normal"),
        help="--load is the vertical wheel load Σ N cos γ (default) or the total normal force Σ N",
    )


def refuse_wheel_rail_options(args: argparse.Namespace, *, quadratic: bool) -> None:
    """UsageError (exit 2) for options the chosen problem cannot honour.

    A quadratic problem (--rx/--ry) refuses the wheel/rail options; a wheel/rail problem
    refuses --rx/--ry (its curvatures come from the profiles).
    """
    if quadratic:
        given = [opt for name, opt in WHEEL_RAIL_ONLY if getattr(args, name, None) is not None]
        if given:
            raise UsageError(f"{', '.join(given)} only apply to wheel/rail problems: give --wheel and --rail")
        return
    given = [opt for name, opt in (("rx", "--rx"), ("ry", "--ry")) if getattr(args, name, None) is not None]
    if given:
        raise UsageError(
            f"{', '.join(given)} cannot be combined with --wheel/--rail: the profiles give the curvatures"
        )


def run_wheel_rail_solve(args: argparse.Namespace, methods: list[str], settings, strips: dict, *,
                         tangential=None, t_settings=None) -> int:
    """``tcontact solve --wheel ... --rail ... --shift MM``: one row per patch and method, then the total.

    ``strips``: per-method options from --strips. A patch that did not converge is printed
    with ``converged: false`` and gives exit status 4; a method that fails (exit 3) does not
    hide the rows of the others. ``tangential``: the request of
    :func:`tcontact.tangential.records.parse_tangential_request` (or None), solved on every
    patch in its contact plane (x rolling, y lateral in the plane) with ``t_settings``: one row
    per patch and tangential method; a non-converged tangential solve gives exit status 4.
    """
    from .common import contact_modulus, positive, si

    wheel, rail = profiles_from(args)
    shift = si(args.shift, "length", "--shift") if args.shift is not None else 0.0
    installation = installation_from(args, shift)
    e_star = contact_modulus(args)
    load = positive(args.load, "force", "--load")
    # An unconverged patch is a result to report, not an exception that would drop it.
    settings = replace(settings, allow_unconverged=True)
    rows = []
    status = 0
    solved = []
    t_solutions = []  # (patch label, TangentialResult): recording, figure, fields
    for method in methods:
        try:
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", message="the grid solver did not converge", category=RuntimeWarning)
                result = solve_wheel_rail(
                    wheel, rail, installation, load=load, e_star=e_star, method=method,
                    load_component=args.load_component or "vertical",
                    settings=settings if method == "grid" else None, **strips.get(method, {}),
                )
        except (InvalidInputError, NoContactError, DomainTooSmallError, NotConvergedError) as exc:
            if len(methods) == 1:
                raise
            status = failure_status(status, exc)
            print(f"tcontact: error: {method}: {exc}", file=sys.stderr)
            rows.append({"patch": None, "method": method, "error": str(exc)})
            continue
        records = result.records()
        for r in records:
            if r.get("converged") is False:
                status = status or 4
                print(
                    f"tcontact: {method}, patch {r['patch']}: did not converge (relative change "
                    f"{r['residual']:.3g} after {r['iterations']} iterations; raise --max-iter or --tol)",
                    file=sys.stderr,
                )
        depths = parse_depths(args.depth) if getattr(args, "subsurface", False) else None
        if depths is not None and tangential is None:
            for row, patch_result in zip(records, result.results):
                row.update(subsurface_record(patch_result, depths, float(args.poisson)))
        # with a tangential problem the stresses include each method's traction (body 1, the wheel)
        with_q = None if depths is None or tangential is None else partial(
            tangential_subsurface_record, depths=depths, poisson=float(args.poisson))
        t_rows, t_status, t_solved = patch_tangential_rows(records, result.results, tangential, t_settings,
                                                            with_q)
        t_solutions += t_solved
        rows += t_rows
        status = status or t_status
        solved.append(result)
    extra = list(SUBSURFACE_COLUMNS) if getattr(args, "subsurface", False) else []
    extra += list(TANGENTIAL_COLUMNS) if tangential is not None else []
    extra += [SUBSURFACE_LOAD_COLUMN] if getattr(args, "subsurface", False) and tangential is not None else []
    print_wheel_rail_rows(rows, args.json, SOLVE_COLUMNS + extra)
    # --rrd/--connect/--serve and --png/--fields (tcontact.cli.outputs).
    record_and_write_wheel_rail(args, solved, shift=shift, load=load, methods=methods, tangential=t_solutions)
    return status


def patch_tangential_rows(records: list[dict], results, request, settings, extend=None) -> tuple[list[dict], int, list]:
    """The patch rows of ``records`` (the total row last) each extended by the tangential
    problem of its patch (one row per tangential method; ``extend`` as for
    :func:`~tcontact.tangential.records.tangential_rows`), then the total; the exit status (4
    if a tangential solve did not converge, else 0); the (patch label, TangentialResult)
    pairs (labels as the recording's: ``grid``, ``grid_patch1``, …)."""
    rows, status, solved = [], 0, []
    for k, (row, patch_result) in enumerate(zip(records, results)):
        extended, t_status, t_results = tangential_solutions(patch_result, row, request, settings, extend)
        rows += extended
        status = status or t_status
        solved += [(patch_label(patch_result.method, k), t) for t in t_results]
    return rows + records[len(results):], status, solved


def print_wheel_rail_rows(rows: list[dict], as_json: bool, columns=None) -> None:
    """JSON lines, or the table of patches (``columns``, default SOLVE_COLUMNS) and one line per method total."""
    if as_json:
        for row in rows:
            print_json(row)
        return
    patches = [r for r in rows if r["patch"] not in ("total", None)]
    print(format_table(mark_unconverged(patches), columns or SOLVE_COLUMNS))
    for r in rows:
        if r["patch"] == "total":
            print(
                f"{r['method']}: {r['patches']} patch(es), Σ N = {r['normal_force_N']:.6g} N, "
                f"vertical {r['vertical_force_N']:.6g} N, lateral {r['lateral_force_N']:.6g} N, "
                f"vertical approach {r['vertical_approach_mm']:.5f} mm (shift {r['shift_mm']:+g} mm)"
            )
