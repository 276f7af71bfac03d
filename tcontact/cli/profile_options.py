"""Profile-file options of every subcommand that takes --wheel/--rail.

For each body (wheel, rail): ``--wheel-smoothing MM`` (a fixed gap smoothing length; default
for files whose points scatter by more than 0.1 µm an adaptive length, 0.5–3 mm along the
profile, else none; 0: none), ``--wheel-curvature-length MM`` (curvature fit length; default
automatic from the point noise), ``--wheel-crop A:B`` (lateral range to keep, mm),
``--wheel-z-up``, ``--wheel-mirror``, ``--wheel-unit U`` (CSV files), and for the rail
``--rail-file-inclination 1/40`` (a rail file stored inclined; 0: not inclined). Built-in
profiles are exact and take none of these (an option given for one is an error).
"""

from __future__ import annotations

import argparse

from ..errors import InvalidInputError
from ..geometry.options import OPTION_NAMES, ProfileOptions, options_from_mapping
from ..geometry.profiles import BODIES
from ..geometry.readers import LENGTH_UNITS, NOISE_FOR_SMOOTHING
from ..geometry.smoothing import ADAPTIVE_RANGE

_HELP = {
    "smoothing": ("fixed gap smoothing length of a {body} file in mm (default: where the points scatter by more "
                  f"than {NOISE_FOR_SMOOTHING * 1e6:g} µm an adaptive length, {ADAPTIVE_RANGE[0] * 1e3:g}–"
                  f"{ADAPTIVE_RANGE[1] * 1e3:g} mm along the profile, else none; 0: none)"),
    "curvature_length": "curvature fit length of a {body} file in mm (default: automatic, 2..20 mm from the noise)",
    "crop": "keep the {body} file's points with A <= y <= B (mm), e.g. -60:60",
    "unit": f"length unit of a {{body}} CSV file without a unit header ({', '.join(LENGTH_UNITS)})",
}


def add_profile_arguments(parser: argparse.ArgumentParser, bodies=BODIES) -> None:
    """Add the profile-file options for ``bodies`` (see module docstring)."""
    for body in bodies:
        # An argument group (solve's wheel/rail group) takes the options directly.
        g = parser.add_argument_group(f"{body} profile file options") if isinstance(
            parser, argparse.ArgumentParser) else parser
        for key in ("smoothing", "curvature_length", "crop"):
            g.add_argument(f"--{body}-{OPTION_NAMES[key][1]}", metavar="MM" if key != "crop" else "A:B",
                           help=_HELP[key].format(body=body))
        g.add_argument(f"--{body}-z-up", action="store_true", help=f"the {body} file's z points upwards")
        g.add_argument(f"--{body}-mirror", action="store_true",
                       help=f"the {body} file's lateral axis points the other way than its format's convention")
        g.add_argument(f"--{body}-unit", metavar="UNIT", help=_HELP["unit"].format(body=body))
        if body == "rail":
            g.add_argument("--rail-file-inclination", metavar="RATIO",
                           help="inclination stored in the rail file (e.g. 1/40 for CONTACT's MBench .prr); "
                           "0: not inclined (skips the check)")


def option_values(args: argparse.Namespace, body: str) -> dict:
    """The profile options given on the command line for ``body``, as strings/flags by key."""
    out = {}
    for key, (_, suffix, _) in OPTION_NAMES.items():
        dest = f"{body}_{suffix.replace('-', '_')}"
        value = getattr(args, dest, None)
        if value not in (None, False):
            out[key] = value
    return out


def profile_options_from_args(args: argparse.Namespace, body: str) -> ProfileOptions:
    """:class:`ProfileOptions` of ``body`` from the command line."""
    return options_from_mapping(option_values(args, body), body, f"--{body}-")


def profile_from_args(args: argparse.Namespace, body: str):
    """The ``body`` profile named by --wheel/--rail, read with its profile-file options."""
    spec = getattr(args, body, None)
    if not spec:
        raise InvalidInputError(f"give --{body} (a built-in name such as s1002 / uic60, or a file)")
    return profile_options_from_args(args, body).load(spec, body)


def profiles_from_args(args: argparse.Namespace):
    """(wheel, rail) profiles from --wheel/--rail and their profile-file options."""
    if not args.wheel or not args.rail:
        raise InvalidInputError("give both --wheel and --rail (e.g. --wheel s1002 --rail uic60)")
    return profile_from_args(args, "wheel"), profile_from_args(args, "rail")


def profile_overrides(args: argparse.Namespace) -> dict:
    """The study tables ``[wheel_profile]`` / ``[rail_profile]`` given on the command line."""
    out = {}
    for body in BODIES:
        values = option_values(args, body)
        if values:
            out[f"{body}_profile"] = values
    return out
