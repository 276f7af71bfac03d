"""``tcontact hertz``: the Hertz ellipse of a quadratic gap h = x²/(2rx) + y²/(2ry)."""

from __future__ import annotations

import argparse

from ..normal.hertz import curvatures_from_radii, hertz_result
from ..results import RESULT_COLUMNS, result_record
from .common import add_material_arguments, contact_modulus, format_table, print_json, si

COLUMNS = [("method", "method", ""), *RESULT_COLUMNS[:6]]


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "hertz",
        help="Hertz contact ellipse (exact; --table adds the paper's tabulated variant)",
        description="Hertz solution for the gap h = x²/(2 rx) + y²/(2 ry). Bare numbers: mm, N, MPa.",
    )
    p.add_argument("--rx", required=True, help="relative radius along x (rolling), e.g. 460 or 460mm")
    p.add_argument("--ry", required=True, help="relative radius along y (lateral), e.g. 300")
    p.add_argument("--load", required=True, help="normal force, e.g. 100kN")
    add_material_arguments(p)
    p.add_argument("--table", action="store_true", help="also the paper's tabulated α/β variant")
    p.add_argument("--json", action="store_true", help="print one JSON object per method")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    A, B = curvatures_from_radii(si(args.rx, "length"), si(args.ry, "length"))
    load = si(args.load, "force")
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
