"""``tcontact profiles``: the first look at a wheel/rail profile pair.

    tcontact profiles --wheel worn.whl --rail rail.csv --shift=-10:10:0.5 --png pair.png

Prints what the reader made of each profile (points, noise, smoothing and its effect,
curvature fit length, where curvature is not trustworthy), the contact points over the
shifts with the radii and their estimated errors, the rolling-radius difference Δr(y) and
the equivalent conicity. ``--png`` draws it; ``--rrd`` records the pair per shift.
"""

from __future__ import annotations

import argparse
import math
import sys

from ..errors import InvalidInputError
from ..geometry.pair import smoothing_label
from ..units import parse_length, parse_values
from .commands import SUBCOMMANDS
from .common import format_table, print_json
from .geometry import add_wheel_rail_arguments, installation_from
from .profile_options import profiles_from_args

COLUMNS = [
    ("shift_mm", "shift [mm]", "+.2f"),
    ("point", "pt", "d"),
    ("y_wheel_mm", "y_wheel [mm]", ".3f"),
    ("y_rail_mm", "y_rail [mm]", ".3f"),
    ("contact_angle_deg", "γ [°]", ".2f"),
    ("rolling_radius_mm", "r [mm]", ".3f"),
    ("wheel_radius_mm", "R_wheel [mm]", ".5g"),
    ("wheel_curvature_error_per_m", "±κ_w [1/m]", ".2g"),
    ("rail_radius_mm", "R_rail [mm]", ".5g"),
    ("rail_curvature_error_per_m", "±κ_r [1/m]", ".2g"),
    ("clearance_mm", "clearance [mm]", ".4f"),
    ("curvature_trusted", "radii ok", ""),
]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "profiles",
        help=SUBCOMMANDS["profiles"],
        description=(
            "Reads a wheel and a rail profile with their file options, reports the points, noise and "
            "smoothing, the contact points over the shifts with the lateral radii and their estimated "
            "errors, the rolling-radius difference and the equivalent conicity. Lengths in mm."
        ),
    )
    add_wheel_rail_arguments(p, shift_help="lateral shifts in mm (default -10:10:0.5)")
    p.add_argument("--amplitude", default="3", help="amplitude of the equivalent conicity (default 3 mm)")
    p.add_argument("--png", metavar="FILE", help="write the six-panel picture to FILE (.png)")
    p.add_argument("--rrd", metavar="FILE", help="write the pair per shift as a rerun recording (.rrd)")
    p.add_argument("--json", action="store_true", help="one JSON object per shift and contact point, then a summary")
    p.set_defaults(run=run)


def _summary_line(s) -> str:
    if s.points == 0:
        return f"{s.body} {s.name}: exact (analytic) profile"
    ranges = ", ".join(f"[{a / 1e-3:.1f}, {b / 1e-3:.1f}]" for a, b in s.untrusted[:8])
    more = f" and {len(s.untrusted) - 8} more" if len(s.untrusted) > 8 else ""
    joints = f", curvature jumps kept at y = {', '.join(f'{v / 1e-3:.1f}' for v in s.joints)} mm" if s.joints else ""
    return (
        f"{s.body} {s.name}: {s.points} points, noise {s.noise * 1e6:.2g} µm, smoothing {smoothing_label(s)} "
        f"(smoothed − raw: max {s.smoothing_max * 1e6:.3g} µm, rms {s.smoothing_rms * 1e6:.3g} µm{joints}), curvature fit "
        f"{s.curvature_length / 1e-3:.3g} mm; curvature not trusted for y in {ranges or 'none'}{more} mm"
    )


def run(args: argparse.Namespace) -> int:
    from ..geometry.pair import pair_report

    for option, suffix in (("png", ".png"), ("rrd", ".rrd")):
        value = getattr(args, option)
        if value and not value.endswith(suffix):
            raise InvalidInputError(f"--{option} {value!r} must end in {suffix}")
    wheel, rail = profiles_from_args(args)
    shifts = parse_values(args.shift or "-10:10:0.5", "length", "--shift")
    amplitude = parse_length(args.amplitude, "--amplitude")
    report = pair_report(wheel, rail, installation_from(args), shifts, amplitude)
    rows = report.point_rows()
    conicity = {
        "amplitude_mm": amplitude / 1e-3, "conicity": report.conicity, "conicity_secant": report.conicity_secant,
    }
    if args.json:
        for row in rows:
            print_json(row)
        print_json({"delta_r_mm": [None if math.isnan(d) else d / 1e-3 for d in report.delta_r], **conicity})
    else:
        print(_summary_line(report.wheel))
        print(_summary_line(report.rail))
        print(format_table(rows, COLUMNS))
        dr = [{"shift_mm": s / 1e-3, "r_mm": r / 1e-3, "dr_mm": d / 1e-3}
              for s, r, d in zip(report.shifts, report.rolling_radius(), report.delta_r) if math.isfinite(d)]
        print(format_table(dr, [("shift_mm", "y [mm]", "+.2f"), ("r_mm", "r(y) [mm]", ".4f"),
                                ("dr_mm", "Δr(y) [mm]", "+.4f")]))
        if report.conicity is None:
            print(f"equivalent conicity: needs Δr over ±{amplitude / 1e-3:g} mm (give shifts that cover it)")
        else:
            print(f"equivalent conicity at {amplitude / 1e-3:g} mm: {report.conicity:.4f} (harmonic), "
                  f"{report.conicity_secant:.4f} (secant Δr/2y)")
    for shift, error in zip(report.shifts, report.errors):
        if error:
            print(f"shift {shift / 1e-3:+.2f} mm: {error}", file=sys.stderr)
    if args.png:
        from ..geometry.pair_plot import save_pair_png

        save_pair_png(report, wheel, rail, args.png)
        print(f"picture: {args.png}", file=sys.stderr)
    if args.rrd:
        from ..viz.pair import write_pair_rrd

        write_pair_rrd(args.rrd, report.shifts, report.searches)
        print(f"recording: {args.rrd}", file=sys.stderr)
    return 3 if any(report.errors) else 0
