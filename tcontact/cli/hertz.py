"""``tcontact hertz``: the Hertz ellipse of a quadratic gap h = x²/(2rx) + y²/(2ry)."""

from __future__ import annotations

import argparse

from ..normal.hertz import curvatures_from_radii, hertz_result
from ..results import RESULT_COLUMNS, result_record
from .commands import SUBCOMMANDS
from .common import BARE_UNITS, add_material_arguments, contact_modulus, format_table, positive, print_json

COLUMNS = [("method", "method", ""), *RESULT_COLUMNS[:6]]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "hertz",
        help=SUBCOMMANDS["hertz"],
        description=f"Hertz solution for the gap h = x²/(2 rx) + y²/(2 ry). Units: {BARE_UNITS}.",
    )
    p.add_argument("--rx", required=True, help="relative radius along x (rolling) in mm, e.g. 460 or 0.46m")
    p.add_argument("--ry", required=True, help="relative radius along y (lateral) in mm, e.g. 300")
    p.add_argument(
        "--load", required=True, help="normal force; a bare number is N (80 is 80 N), e.g. 100kN or 1e5"
    )
    add_material_arguments(p)
    p.add_argument("--table", action="store_true", help="also the paper's tabulated α/β variant")
    p.add_argument("--json", action="store_true", help="print one JSON object per method")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    A, B = curvatures_from_radii(positive(args.rx, "length", "--rx"), positive(args.ry, "length", "--ry"))
    load = positive(args.load, "force", "--load")
    e_star = contact_modulus(args)
    results = [hertz_result(A, B, load, e_star)]
    if args.table:
        results.append(hertz_result(A, B, load, e_star, tabulated=True))
    rows = [result_record(r) for r in results]
    if args.json:
        for row in rows:
            print_json(row)
    else:
        print(format_table(rows, COLUMNS))
    return 0
