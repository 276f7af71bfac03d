"""``tcontact geometry``: wheel/rail contact points over a range of lateral shifts.

Prints, per shift, every local minimum of the vertical gap (the touching point and the
second points with their clearance): positions on wheel and rail, contact angle, rolling
radius and the signed lateral radii. ``--json``: one object per shift and point.

Also holds the wheel/rail options shared with ``tcontact solve --wheel ... --rail ...``.
"""

from __future__ import annotations

import argparse
import math
import re

from ..errors import InvalidInputError
from ..results import RESULT_COLUMNS
from ..units import parse_length, parse_ratio
from .common import format_table, print_json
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


def add_wheel_rail_arguments(p: argparse.ArgumentParser, *, shift_help: str) -> None:
    """--wheel/--rail/--shift/--wheel-radius/--inclination/--roll/--gauge/--max-clearance."""
    p.add_argument("--wheel", help="wheel profile: s1002 or a file (.prw, .csv, .ban)")
    p.add_argument(
        "--rail", help="rail profile: uic60 (60e1), uic60-en13674, 60e2 or a file (.prr, .csv, .ban)"
    )
    p.add_argument("--shift", help=shift_help)
    p.add_argument("--wheel-radius", default="460", help="nominal wheel radius (default 460 mm)")
    p.add_argument("--inclination", default="1/40", help="rail inclination (default 1/40)")
    p.add_argument("--roll", default="0", help="wheel roll angle in rad, + lifts the field side (default 0)")
    p.add_argument("--gauge", default="1435", help="track gauge at 14 mm below the top (default 1435 mm)")
    add_profile_arguments(p)


def allow_negative_ranges(p: argparse.ArgumentParser) -> None:
    """Let option values such as ``-10:10:1``, ``-5,0,5`` or ``-3mm`` through as values, not options.

    argparse takes a leading '-' for an option unless the token looks like a negative number
    (its private ``_negative_number_matcher``); widen that to ranges and lists of numbers.
    """
    if hasattr(p, "_negative_number_matcher"):
        p._negative_number_matcher = re.compile(r"^-\.?\d[\d.:,eE+-]*(mm|cm|um|m)?$")


def profiles_from(args: argparse.Namespace):
    """(wheel, rail) profiles from --wheel/--rail and their profile-file options."""
    return profiles_from_args(args)


def installation_from(args: argparse.Namespace, shift: float = 0.0):
    """:class:`Installation` from the wheel/rail options (shift in m)."""
    from ..geometry.installation import Installation

    try:
        roll = float(args.roll)
    except ValueError as exc:
        raise InvalidInputError(f"--roll {args.roll!r} is not a number (rad)") from exc
    return Installation(
        inclination=parse_ratio(args.inclination),
        gauge=parse_length(args.gauge),
        wheel_radius=parse_length(args.wheel_radius),
        shift=shift,
        roll=roll,
    )


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "geometry",
        help="wheel/rail contact points over lateral shifts",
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
    allow_negative_ranges(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..errors import NoContactError
    from ..geometry.search import contact_search, shift_range

    wheel, rail = profiles_from(args)
    shifts = shift_range(args.shift or "0")
    max_clearance = parse_length(args.max_clearance) if args.max_clearance else math.inf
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
    allow_negative_ranges(p)  # --shift -3mm
    group = p.add_argument_group("wheel/rail (instead of --rx/--ry)")
    add_wheel_rail_arguments(group, shift_help="lateral shift of the wheel in mm, + towards the field side")
    group.add_argument(
        "--load-component",
        choices=("vertical", "normal"),
        default="vertical",
        help="--load is the vertical wheel load Σ N cos γ (default) or the total normal force Σ N",
    )


def run_wheel_rail_solve(args: argparse.Namespace, methods: list[str], settings) -> int:
    """``tcontact solve --wheel ... --rail ... --shift MM``: one JSON object per patch, then the total."""
    import warnings

    from ..errors import NotConvergedError
    from ..geometry.gap import solve_wheel_rail
    from .common import contact_modulus, si

    wheel, rail = profiles_from(args)
    shift = parse_length(args.shift) if args.shift is not None else 0.0
    installation = installation_from(args, shift)
    e_star = contact_modulus(args)
    load = si(args.load, "force")
    rows = []
    status = 0
    for method in methods:
        try:
            result = solve_wheel_rail(
                wheel, rail, installation, load=load, e_star=e_star, method=method,
                load_component=args.load_component, settings=settings if method == "grid" else None,
            )
        except NotConvergedError as exc:
            if getattr(exc, "result", None) is None:
                raise
            warnings.warn(str(exc), RuntimeWarning, stacklevel=1)
            status = 4
            continue
        rows += result.records()
    if args.json:
        for row in rows:
            print_json(row)
    else:
        patches = [r for r in rows if r["patch"] != "total"]
        print(format_table(patches, SOLVE_COLUMNS))
        for r in rows:
            if r["patch"] == "total":
                print(
                    f"{r['method']}: {r['patches']} patch(es), Σ N = {r['normal_force_N']:.6g} N, "
                    f"vertical {r['vertical_force_N']:.6g} N, lateral {r['lateral_force_N']:.6g} N, "
                    f"vertical approach {r['vertical_approach_mm']:.5f} mm (shift {r['shift_mm']:+g} mm)"
                )
    return status
