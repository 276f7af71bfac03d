"""Argument types and printing shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from ..errors import InvalidInputError, NotConvergedError
from ..materials import Material, combined_modulus
from ..units import KINDS, parse_quantity
from .exits import EXIT_INVALID, EXIT_NOT_CONVERGED

#: What a bare number on the command line means, for the help texts.
BARE_UNITS = "a bare number is mm, N or MPa"


def si(text: str, kind: str, what: str | None = None) -> float:
    """Read ``text`` as a quantity of ``kind`` (see :mod:`tcontact.units`) in SI.

    ``what`` names the option in messages (``"--load"``). Raises InvalidInputError.
    """
    return parse_quantity(text, kind, what)


def positive(text: str, kind: str, what: str) -> float:
    """A quantity that must be > 0 (a load, a radius, a cell size), in SI."""
    value = si(text, kind, what)
    if not value > 0.0:
        unit = KINDS[kind].default_unit
        raise InvalidInputError(f"{what} {text} must be > 0 (a {KINDS[kind].name} in {unit} or with a unit)")
    return value



def failure_status(current: int, exc: Exception) -> int:
    """Exit status after one method (of several) failed with ``exc``, given the status so far.

    Invalid input (3) outranks not converged (4): the worse of the two is reported.
    """
    if isinstance(exc, NotConvergedError):
        return current or EXIT_NOT_CONVERGED
    return EXIT_INVALID


def add_material_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--young", default="2.1e5MPa", help="Young's modulus of both bodies (default 2.1e5 MPa)")
    p.add_argument("--poisson", default="0.277", help="Poisson's ratio of both bodies (default 0.277)")
    for body in ("wheel", "rail"):
        p.add_argument(f"--{body}-young", default=None, help=f"Young's modulus of the {body} (body 1 / 2; default --young)")
        p.add_argument(f"--{body}-poisson", default=None, help=f"Poisson's ratio of the {body} (default --poisson)")


def materials_from(args: argparse.Namespace) -> tuple[Material, Material]:
    """(wheel, rail) materials from --young/--poisson and the per-body --wheel-*/--rail-* options.

    For a quadratic gap the wheel is body 1 and the rail body 2.
    """
    out = []
    for body in ("wheel", "rail"):
        young_text = getattr(args, f"{body}_young", None)
        poisson_text = getattr(args, f"{body}_poisson", None)
        option_e = f"--{body}-young" if young_text is not None else "--young"
        option_nu = f"--{body}-poisson" if poisson_text is not None else "--poisson"
        young_text = args.young if young_text is None else young_text
        poisson_text = args.poisson if poisson_text is None else poisson_text
        nu = si(poisson_text, "ratio", option_nu)
        young = positive(young_text, "stress", option_e)
        try:
            out.append(Material(young_modulus=young, poisson_ratio=nu))
        except InvalidInputError as exc:
            raise InvalidInputError(f"{exc} ({option_e} {young_text}, {option_nu} {poisson_text})") from exc
    return out[0], out[1]


def contact_modulus(args: argparse.Namespace) -> float:
    """E* [Pa] from the wheel and rail materials (:func:`materials_from`)."""
    return combined_modulus(*materials_from(args))


def check_output_file(path: str, what: str) -> Path:
    """Refuse (InvalidInputError, exit 3) an output file that names a directory or lies under a file.

    Checked before anything is computed, so a long solve does not end in a failed write.
    """
    target = Path(path)
    if target.is_dir():
        raise InvalidInputError(f"{what} {path!r} is a directory: give a file name")
    for parent in target.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InvalidInputError(f"{what} {path!r}: {str(parent)!r} is a file, not a folder")
            if not os.access(parent, os.W_OK):
                raise InvalidInputError(f"{what} {path!r}: the folder {str(parent)!r} is not writable")
            break
    return target


def print_json(obj) -> None:
    json.dump(_clean(obj), sys.stdout, indent=None)
    sys.stdout.write("\n")


def _clean(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def mark_unconverged(rows: Sequence[dict]) -> list[dict]:
    """Table rows with ``method`` shown as ``grid (not converged)`` where ``converged`` is False."""
    return [{**r, "method": f"{r['method']} (not converged)"} if r.get("converged") is False else r for r in rows]


def format_table(rows: Sequence[dict], columns: Sequence[tuple[str, str, str]]) -> str:
    """Plain-text table. ``columns``: (key, header with unit, format spec)."""
    headers = [h for _, h, _ in columns]
    cells = []
    for row in rows:
        line = []
        for key, _, fmt in columns:
            value = row.get(key)
            if value is None:
                line.append("–")
            elif isinstance(value, (list, tuple)):
                line.append(", ".join(format(v, fmt) for v in value))
            else:
                line.append(format(value, fmt) if fmt else str(value))
        cells.append(line)
    widths = [max(len(h), *(len(c[i]) for c in cells)) if cells else len(h) for i, h in enumerate(headers)]
    out = ["  ".join(h.rjust(w) for h, w in zip(headers, widths))]
    out.append("  ".join("-" * w for w in widths))
    out += ["  ".join(c.rjust(w) for c, w in zip(line, widths)) for line in cells]
    return "\n".join(out)


#: Defaults of the wheel/rail options, applied where the option was not given (so that a
#: given option can be told from a default one, e.g. to refuse it on a quadratic gap).
WHEEL_RAIL_DEFAULTS = {"wheel_radius": "460", "inclination": "1/40", "roll": "0", "gauge": "1435"}


def option(args: argparse.Namespace, name: str) -> str:
    """The text of a wheel/rail option as given, else its default (:data:`WHEEL_RAIL_DEFAULTS`)."""
    value = getattr(args, name, None)
    return WHEEL_RAIL_DEFAULTS[name] if value is None else value
