"""``tcontact wheelset``: both wheels of a wheelset at a lateral displacement, yaw and roll.

Track coordinates x along the track, y to the right, z down; a positive ``--y`` moves the
wheelset to the right; yaw about z and roll about x by the right-hand rule (the Manchester
contact benchmark's conventions, see :mod:`tcontact.geometry.wheelset`). Each wheel is
pressed onto its own rail by ``--fz``. ``--json``: one object per patch and one total per side.
"""

from __future__ import annotations

import argparse
import sys

from ..errors import InvalidInputError
from ..geometry.installation import Installation
from ..geometry.trust import CURVATURE_METHODS
from ..geometry.wheelset import SIDES, WheelsetPosition, rigid_roll, solve_wheelset, wheelset_records
from ..normal.grid import GridSettings
from ..units import parse_angle, parse_force, parse_length, parse_ratio
from ..viz.profiles import log_wheelset_profiles
from ..viz.recording import SolveRecorder, add_recording_arguments, recording_from_args
from .common import add_material_arguments, contact_modulus, format_table, print_json
from .outputs import add_output_arguments, check_output_arguments, write_outputs
from .profile_options import add_profile_arguments, profiles_from_args

METHODS = ("grid", "strip", "hertz", "kp", "kpec")

COLUMNS = [
    ("side", "side", ""),
    ("patch", "patch", ""),
    ("method", "method", ""),
    ("normal_force_N", "N [N]", ".1f"),
    ("p_max_MPa", "p_max [MPa]", ".1f"),
    ("area_mm2", "area [mm²]", ".2f"),
    ("contact_angle_deg", "γ [°]", ".2f"),
    ("x_contact_mm", "x [mm]", "+.3f"),
    ("y_contact_mm", "y [mm]", "+.3f"),
    ("z_contact_mm", "z [mm]", "+.4f"),
    ("y_rail_mm", "y_rail [mm]", "+.3f"),
    ("y_wheel_mm", "y_wheel [mm]", "+.3f"),
    ("curvature_trusted", "radii ok", ""),
]
TOTAL_COLUMNS = [
    ("side", "side", ""),
    ("method", "method", ""),
    ("vertical_force_N", "F_z [N]", ".1f"),
    ("lateral_force_N", "F_y [N]", "+.1f"),
    ("y_mm", "y [mm]", "+.3f"),
    ("yaw_rad", "yaw [rad]", "+.6f"),
    ("roll_rad", "roll [rad]", "+.6f"),
]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "wheelset",
        help="both wheels of a wheelset at lateral displacement, yaw and roll (Manchester benchmark conventions)",
        description=(
            "Normal contact of both wheels of a wheelset: exact 3-D gap of the yawed, rolled wheels, "
            "each wheel pressed onto its own rail. Bare numbers: mm, N, MPa, rad."
        ),
    )
    p.add_argument("--y", default="0", help="lateral displacement of the wheelset, + to the right (default 0 mm)")
    p.add_argument("--yaw", default="0", help="yaw angle, e.g. 2.4mrad or 0.1deg (bare: rad; default 0)")
    p.add_argument("--roll", default="0", help="roll angle (bare: rad), or 'auto': both wheels touch (default 0)")
    p.add_argument("--fz", required=True, help="vertical force on each wheel, e.g. 10kN (bare number: N)")
    p.add_argument("--side", choices=("right", "left", "both"), default="both", help="which wheels (default both)")
    p.add_argument("--wheel", default="s1002", help="wheel profile: s1002 or a file (.prw, .csv, .whl)")
    p.add_argument("--rail", default="uic60", help="rail profile: uic60 (60e1), 60e2 or a file (.prr, .csv, .ban)")
    p.add_argument("--gauge", default="1435", help="track gauge 14 mm below the top of rail (default 1435 mm)")
    p.add_argument("--flange-back", default="1360", help="flange-back distance (default 1360 mm)")
    p.add_argument("--wheel-radius", default="460", help="nominal rolling radius (default 460 mm)")
    p.add_argument("--inclination", default="1/40", help="rail inclination (default 1/40)")
    add_profile_arguments(p)  # --wheel-smoothing ..., --rail-file-inclination
    add_material_arguments(p)
    p.add_argument("--cell", default="0.2mm", help="grid cell size for grid and strip (default 0.2 mm)")
    p.add_argument("--method", default="grid", help=f"one of {', '.join(METHODS)} (default grid)")
    p.add_argument("--json", action="store_true", help="one JSON object per patch and one total per side")
    add_output_arguments(p)
    add_recording_arguments(p)
    p.set_defaults(run=run)


def _track(args: argparse.Namespace) -> Installation:
    return Installation(
        gauge=parse_length(args.gauge, "--gauge"),
        flange_back=parse_length(args.flange_back, "--flange-back"),
        wheel_radius=parse_length(args.wheel_radius, "--wheel-radius"),
        inclination=parse_ratio(args.inclination, "--inclination"),
    )


def print_flagged_rows(rows: list[dict], method: str) -> None:
    """Say on stderr how many patches rest on a profile curvature flagged as not trustworthy.

    As for a single wheel (``tcontact solve``/``sweep``): each such patch was warned about by
    :func:`tcontact.geometry.trust.warn_untrusted_curvature`; its row has
    ``curvature_trusted`` false ("radii ok" in the table). Only Hertz, KP and KPEC use the radii.
    """
    if method not in CURVATURE_METHODS:
        return
    bad = [r for r in rows if r.get("curvature_trusted") is False]
    if bad:
        sides = ", ".join(sorted({f"{r['side']} patch {r['patch']}" for r in bad}))
        print(
            f"FLAGGED: {len(bad)} patch(es) ({sides}) rest on a profile curvature that is not trustworthy "
            f"(curvature_trusted = false, 'radii ok' False); {method} uses the radii, the grid and strip "
            "methods use the gap itself",
            file=sys.stderr,
        )


def run(args: argparse.Namespace) -> int:
    method = args.method.strip()
    if method not in METHODS:
        raise InvalidInputError(f"--method {args.method!r}: use one of {', '.join(METHODS)}")
    check_output_arguments(args)
    wheel, rail = profiles_from_args(args)
    track = _track(args)
    y, yaw = parse_length(args.y, "--y"), parse_angle(args.yaw, "--yaw")
    if args.roll.strip() == "auto":
        roll = rigid_roll(wheel, rail, track, y, yaw)
        print(f"roll from the rigid wheelset: {roll:+.6e} rad ({roll * 1e3:+.4f} mrad)", file=sys.stderr)
    else:
        roll = parse_angle(args.roll, "--roll")
    position = WheelsetPosition(y, yaw, roll)
    sides = SIDES if args.side == "both" else (args.side,)
    options = {"settings": GridSettings(cell=parse_length(args.cell, "--cell"))} if method == "grid" else {}
    fz = parse_force(args.fz, "--fz")
    results = solve_wheelset(wheel, rail, track, position, load=fz,
                             e_star=contact_modulus(args), sides=sides, method=method, **options)
    rows = wheelset_records(results, position)
    print_flagged_rows(rows, method)
    if args.json:
        for row in rows:
            print_json(row)
    else:
        print(format_table([r for r in rows if r["patch"] != "total"], COLUMNS))
        print()
        print(format_table([r for r in rows if r["patch"] == "total"], TOTAL_COLUMNS))
    # --png / --fields: both wheels' patches side by side (right first).
    patches = [[(f"{w.side}_{k}", r)] for w in results for k, r in enumerate(w.solution.results)]
    title = (f"wheelset y = {y * 1e3:+g} mm, yaw = {yaw * 1e3:+.4g} mrad, roll = {roll * 1e3:+.4g} mrad, "
             f"F_z = {fz / 1e3:g} kN per wheel, {method}")
    write_outputs(args, patches, title=title,
                  patch_titles=[f"{w.side} wheel, patch {k}" for w in results for k in range(len(w.solution.results))])
    record_wheelset(args, results, patches, title=title, rows=rows)
    return 0


def record_wheelset(args: argparse.Namespace, results, patches, *, title: str, rows: list[dict]) -> None:
    """--rrd/--connect/--serve: every patch of both wheels (``contact/right_0``, ``contact/left_0``,
    …) with its surface and convergence, both wheels and rails with the contact points in track
    coordinates, the summary with the totals per side, the blueprint."""
    with recording_from_args(args) as rec:
        if rec is None:
            return
        recorder = SolveRecorder(rec)
        for (label, result), in patches:
            recorder.add(result, name=label)
        log_wheelset_profiles(results, rec)
        totals = {f"{r['side']}: F_z / F_y [N]": f"{r['vertical_force_N']:.1f} / {r['lateral_force_N']:+.1f}"
                  for r in rows if r["patch"] == "total"}
        recorder.finish(totals, title=title, profiles=True)
