"""``tcontact wheelset``: both wheels of a wheelset at a lateral displacement, yaw and roll.

Track coordinates x along the track, y to the right, z down; a positive ``--y`` moves the
wheelset to the right; yaw about z and roll about x by the right-hand rule (the Manchester
contact benchmark's conventions, see :mod:`tcontact.geometry.wheelset`). Each wheel is
pressed onto its own rail by ``--fz``. ``--json``: one object per patch and one total per side.
"""

from __future__ import annotations

import argparse
import sys

from ..errors import InvalidInputError, UsageError
from ..geometry.installation import Installation
from ..geometry.trust import CURVATURE_METHODS
from ..geometry.wheelset import SIDES, WheelsetPosition, rigid_roll, solve_wheelset, wheelset_records
from ..normal.grid import GridSettings
from ..tangential.problem import Creepage
from ..tangential.records import (
    TANGENTIAL_COLUMNS,
    overridden,
    pair_settings,
    parse_friction_methods,
    parse_wheelset_motion,
)
from ..tangential.wheelset import wheelset_creepages, wheelset_tangential_rows
from ..units import parse_angle, parse_force, parse_length, parse_ratio
from ..viz.profiles import log_wheelset_profiles
from ..viz.recording import SolveRecorder, add_recording_arguments, recording_from_args
from .commands import SUBCOMMANDS
from .common import add_material_arguments, contact_modulus, format_table, materials_from, print_json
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
#: Extra table columns of the tangential problem (--friction with --speed or --creepage/--spin).
CREEPAGE_COLUMNS = [
    ("creepage_long", "ξ", "+.4g"),
    ("creepage_lat", "η", "+.4g"),
    ("spin_per_mm", "φ [1/mm]", "+.4g"),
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
        help=SUBCOMMANDS["wheelset"],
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
    add_tangential_arguments(p)
    add_output_arguments(p)
    add_recording_arguments(p)
    p.set_defaults(run=run)


def add_tangential_arguments(p: argparse.ArgumentParser) -> None:
    """The tangential problem of every patch: kinematic creepages (--speed ...) or prescribed ones."""
    g = p.add_argument_group("tangential problem (creep forces per patch, in its contact plane)")
    g.add_argument("--speed", help="forward speed V, e.g. 20m/s, 72km/h or 2000mm/s (bare: m/s): "
                   "creepages from the wheelset kinematics")
    g.add_argument("--pitch-rate", help="rotation about the axle, + for forward rolling, e.g. 43.4rad/s "
                   "(bare: rad/s; default V/r0, free rolling at --wheel-radius)")
    g.add_argument("--yaw-rate", help="yaw rate about z (down), e.g. 0.01rad/s (bare: rad/s; default 0)")
    g.add_argument("--lateral-velocity", help="lateral velocity of the wheelset, + to the right, e.g. 0.1m/s "
                   "(bare: m/s; default 0)")
    g.add_argument("--creepage", help="creepages ξ,η for every patch (dimensionless); with --speed they replace "
                   "the kinematic ones")
    g.add_argument("--spin", help="spin φ for every patch in 1/mm (suffix /mm or /m); with --speed it replaces "
                   "the kinematic one")
    g.add_argument("--friction", help="Coulomb friction coefficient μ, e.g. 0.3 (needed by the tangential problem)")
    g.add_argument("--tangential", help="tangential method: exact (default), fastsim or both")


def tangential_wanted(args: argparse.Namespace) -> bool:
    """Whether any tangential option is given; refuses --friction/--tangential without creepages."""
    sources = [args.speed, args.creepage, args.spin]
    if any(v is not None for v in sources):
        return True
    given = [opt for opt, v in (("--friction", args.friction), ("--tangential", args.tangential)) if v is not None]
    if given:
        raise UsageError(f"{', '.join(given)} need creepages: give --speed (wheelset kinematics) or --creepage/--spin")
    parse_wheelset_motion(None, args.pitch_rate, args.yaw_rate, args.lateral_velocity, 1.0)  # refuses rates alone
    return False


def add_tangential(args, rows, results, *, wheel, rail, track, position) -> tuple[list[dict], int, list]:
    """``rows`` extended by each patch's tangential problem (or unchanged); the exit status;
    the (patch label, TangentialResult) pairs."""
    if not tangential_wanted(args):
        return rows, 0, []
    friction, methods = parse_friction_methods(args.friction, args.tangential)
    motion = parse_wheelset_motion(args.speed, args.pitch_rate, args.yaw_rate, args.lateral_velocity,
                                   track.wheel_radius)
    kinematic = (wheelset_creepages(results, motion, wheel=wheel, rail=rail, track=track, position=position)
                 if motion is not None else {})
    creepages = {(w.side, k): overridden(kinematic.get((w.side, k), Creepage()), args.creepage, args.spin)
                 for w in results for k in range(len(w.solution.results))}
    return wheelset_tangential_rows(rows, results, creepages, friction, methods, pair_settings(*materials_from(args)))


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
    rows, status, t_solved = add_tangential(args, wheelset_records(results, position), results,
                                  wheel=wheel, rail=rail, track=track, position=position)
    print_flagged_rows(rows, method)
    if args.json:
        for row in rows:
            print_json(row)
    else:
        extra = CREEPAGE_COLUMNS + list(TANGENTIAL_COLUMNS) if "tangential_method" in rows[0] else []
        print(format_table([r for r in rows if r["patch"] != "total"], COLUMNS + extra))
        print()
        print(format_table([r for r in rows if r["patch"] == "total"], TOTAL_COLUMNS))
    # --png / --fields: both wheels' patches side by side (right first).
    patches = [[(f"{w.side}_{k}", r)] for w in results for k, r in enumerate(w.solution.results)]
    title = (f"wheelset y = {y * 1e3:+g} mm, yaw = {yaw * 1e3:+.4g} mrad, roll = {roll * 1e3:+.4g} mrad, "
             f"F_z = {fz / 1e3:g} kN per wheel, {method}")
    write_outputs(args, patches, title=title, tangential=t_solved,
                  patch_titles=[f"{w.side} wheel, patch {k}" for w in results for k in range(len(w.solution.results))])
    record_wheelset(args, results, patches, title=title, rows=rows, tangential=t_solved)
    return status


def record_wheelset(args: argparse.Namespace, results, patches, *, title: str, rows: list[dict],
                    tangential=()) -> None:
    """--rrd/--connect/--serve: every patch of both wheels (``contact/right_0``, ``contact/left_0``,
    …) with its surface and convergence, both wheels and rails with the contact points in track
    coordinates, the tangential solutions (``tangential``: (patch label, TangentialResult)
    pairs), the summary with the totals per side, the blueprint."""
    with recording_from_args(args) as rec:
        if rec is None:
            return
        recorder = SolveRecorder(rec)
        for (label, result), in patches:
            recorder.add(result, name=label)
        for label, t_result in tangential:
            recorder.add_tangential(label, t_result)
        log_wheelset_profiles(results, rec)
        totals = {f"{r['side']}: F_z / F_y [N]": f"{r['vertical_force_N']:.1f} / {r['lateral_force_N']:+.1f}"
                  for r in rows if r["patch"] == "total"}
        recorder.finish(totals, title=title, profiles=True)
