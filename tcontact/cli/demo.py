"""``tcontact demo``: the main study with its report, rerun recordings and plots.

1. The paper's Tab. 1 bodies (crossed cylinders 300/300, 460/300, 625/300 at 100 kN): exact
   and tabulated Hertz, strip, Kik–Piotrowski, KPEC and the grid solver.
2. The paper's S1002/UIC60 study (standard installation, −10…+10 mm lateral shift, 60 and
   100 kN; Hertz, strip and grid) through the study engine: Parquet/CSV table, pressure
   fields, the report plots against the shift, and a rerun recording with one step per shift.
3. One non-elliptic patch in detail (+3 mm, 100 kN): pressure map with cuts against Hertz,
   and a recording with the wheel and rail profiles.

Everything goes into ``--out`` (default ``out/demo``); ``report.md`` ties it together. The
work is done by :mod:`tcontact.sweep.report`; this module parses the options and prints.
Every option is checked before anything is computed.
"""

from __future__ import annotations

import argparse

from ..sweep.comparison import TABLE_1_COLUMNS
from ..sweep.report import demo_plan, run_demo, write_report
from .commands import SUBCOMMANDS
from .common import format_table


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("demo", help=SUBCOMMANDS["demo"])
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--shifts", default="-10:10:1", help="lateral shifts of the study, mm (default -10:10:1)")
    p.add_argument("--loads", default="60kN,100kN", help="wheel loads of the study (default 60kN,100kN)")
    p.add_argument("--cell", default="0.05mm", help="grid cell of the Tab. 1 reference solutions (default 0.05 mm)")
    p.add_argument("--wheelset-y", default="0:10:0.5",
                   help="wheelset displacements of the Manchester A-2.2 study, mm (default 0:10:0.5)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def _step(number: int, text: str) -> None:
    print(f"{number}/4 {text}", flush=True)


def run(args: argparse.Namespace) -> int:
    plan = demo_plan(args.out, args.shifts, args.loads, args.cell, args.wheelset_y)
    result = run_demo(plan, progress=not args.no_progress, on_step=_step)
    tab1_text = format_table(result.tab1_rows, TABLE_1_COLUMNS)
    print(tab1_text)
    print(result.study_table, flush=True)
    report = write_report(plan, result, tab1_text)
    print(f"wrote {report} (and tab1.csv, study/, study.rrd, {', '.join(p.name for p in result.detail_files)}, wheelset/) "
          f"in {result.total_s:.1f} s")
    return 0
