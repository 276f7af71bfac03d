"""Argument types and printing shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

from ..errors import InvalidInputError
from ..materials import Material, combined_modulus
from ..units import parse_force, parse_length, parse_stress


def si(text: str, kind: str) -> float:
    """Read ``text`` as a length, force or stress in SI, raising InvalidInputError."""
    parser = {"length": parse_length, "force": parse_force, "stress": parse_stress}[kind]
    return parser(text)


def add_material_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--young", default="2.1e5MPa", help="Young's modulus of both bodies (default 2.1e5 MPa)")
    p.add_argument("--poisson", default="0.277", help="Poisson's ratio of both bodies (default 0.277)")
    for body in ("wheel", "rail"):
        p.add_argument(f"--{body}-young", default=None, help=f"Young's modulus of the {body} (body 1 / 2; default --young)")
        p.add_argument(f"--{body}-poisson", default=None, help=f"Poisson's ratio of the {body} (default --poisson)")


def _poisson(text: str, option: str) -> float:
    try:
        return float(text)
    except ValueError as exc:
        raise InvalidInputError(f"{option} {text!r} is not a number") from exc


def materials_from(args: argparse.Namespace) -> tuple[Material, Material]:
    """(wheel, rail) materials from --young/--poisson and the per-body --wheel-*/--rail-* options.

    For a quadratic gap the wheel is body 1 and the rail body 2.
    """
    out = []
    for body in ("wheel", "rail"):
        young = getattr(args, f"{body}_young", None)
        poisson = getattr(args, f"{body}_poisson", None)
        option_e = f"--{body}-young" if young is not None else "--young"
        option_nu = f"--{body}-poisson" if poisson is not None else "--poisson"
        out.append(Material(young_modulus=parse_stress(young if young is not None else args.young, option_e),
                            poisson_ratio=_poisson(poisson if poisson is not None else args.poisson, option_nu)))
    return out[0], out[1]


def contact_modulus(args: argparse.Namespace) -> float:
    """E* [Pa] from the wheel and rail materials (:func:`materials_from`)."""
    return combined_modulus(*materials_from(args))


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
