"""``tcontact compare``: Hertz, strip, Kik–Piotrowski, KPEC and the grid solver side by side.

Two studies of the paper (Lack & Gerlici), both computed by :mod:`tcontact.sweep`:

* Tab. 1 (default): crossed cylinders 300/300, 460/300 and 625/300 mm at 100 kN
  (:func:`tcontact.sweep.paper.table_1`), with each method's relative error against the
  grid solution and exact Hertz, and the paper's own printed values.
* ``--sweep``: the S1002/UIC60 lateral-shift study (:func:`tcontact.sweep.paper.paper_study`)
  run as an ordinary study into ``--out`` (stored, resumable: results.parquet/csv, fields,
  plots), printed as one row per case and method (its main patch) with the errors.

This module parses the options and prints. Exit status: 0 ok, 2 an option that does not
apply to the chosen study, 3 invalid input, 4 some row did not converge, 5 some sweep case
failed otherwise (its row says why).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InvalidInputError, UsageError
from ..materials import Material
from ..sweep.comparison import SWEEP_COLUMNS, TABLE_1_COLUMNS, compare_rows
from ..sweep.execute import run_study
from ..sweep.paper import TABLE_1_METHODS, Table1Recorder, paper_study, table_1
from ..sweep.store import write_rows_csv
from ..units import parse_force, parse_length, parse_stress, parse_values
from ..viz.recording import add_recording_arguments, recording_from_args
from .commands import SUBCOMMANDS
from .common import add_material_arguments, check_output_file, format_table, print_json
from .exits import EXIT_CASES_FAILED, EXIT_NOT_CONVERGED

SWEEP_METHODS = ("hertz", "strip", "kp", "kpec", "grid")

#: Options of one study only: option -> (argparse dest, study it belongs to).
TAB1_ONLY = {"--load": "load", "--cell": "cell"}
SWEEP_ONLY = {"--loads": "loads", "--shifts": "shifts", "--sweep-cell": "sweep_cell", "--out": "out",
              "--overwrite": "overwrite"}


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "compare",
        help=SUBCOMMANDS["compare"],
        description=(
            "Hertz (exact, tabulated), strip, Kik–Piotrowski, KPEC and the grid solver side by side, "
            "with relative errors against the grid solution and exact Hertz. Bare numbers: mm, N, MPa."
        ),
    )
    add_material_arguments(p)
    p.add_argument("--strips", type=int, help="strips of the strip, kp and kpec methods (default 31, 61, 61)")
    p.add_argument("--methods", help="comma-separated subset of the methods")
    p.add_argument("--csv", help="also write the printed rows (all columns) to this CSV file")
    p.add_argument("--json", action="store_true", help="print one JSON object per row")
    t = p.add_argument_group("Tab. 1 (the default study)")
    t.add_argument("--load", help="load, a bare number in N (default 100kN, the paper's)")
    t.add_argument("--cell", help="grid cell size of the reference solution (default 0.05mm)")
    s = p.add_argument_group("--sweep: S1002 on UIC60, a study run into --out")
    s.add_argument("--sweep", action="store_true", help="the S1002/UIC60 lateral-shift sweep instead of Tab. 1")
    s.add_argument("--loads", help="sweep loads (default 60kN,100kN)")
    s.add_argument("--shifts", help="sweep shifts in mm, START:STOP:STEP or a list, e.g. -10:10:1 (the default)")
    s.add_argument("--sweep-cell", help="grid cell of the sweep (default: the grid's own choice, 24 cells/semi-axis)")
    s.add_argument("--out", help="study folder of the sweep (default out/compare; reused to resume)")
    s.add_argument("--overwrite", action="store_true",
                   help="reuse an --out folder that holds another study (its old table is kept as results.previous.parquet)")
    add_recording_arguments(p)
    p.set_defaults(run=run)


def _misplaced(args: argparse.Namespace) -> list[str]:
    """Options given that the chosen study does not use."""
    other = TAB1_ONLY if args.sweep else SWEEP_ONLY
    return [opt for opt, dest in other.items() if getattr(args, dest) not in (None, False)]


def _methods(text: str | None, allowed: tuple[str, ...]) -> list[str]:
    if not text:
        return list(allowed)
    methods = [m.strip() for m in text.split(",") if m.strip()]
    for m in methods:
        if m not in allowed:
            raise InvalidInputError(f"--methods: {m!r} is not one of {', '.join(allowed)}")
    return methods


def _material(args: argparse.Namespace) -> Material:
    try:
        nu = float(args.poisson)
    except ValueError as exc:
        raise InvalidInputError(f"--poisson {args.poisson!r} is not a number") from exc
    return Material(young_modulus=parse_stress(args.young, "--young"), poisson_ratio=nu)


def _strips(args: argparse.Namespace) -> int | None:
    if args.strips is not None and args.strips < 3:
        raise InvalidInputError(f"--strips {args.strips} must be an integer >= 3")
    return args.strips


def _tab1_rows(args: argparse.Namespace, rec) -> list[dict]:
    load = parse_force(args.load or "100kN", "--load")
    if not load > 0:
        raise InvalidInputError(f"--load {args.load}: the load must be > 0 N")
    cell = parse_length(args.cell or "0.05mm", "--cell")
    recorder = Table1Recorder(rec)
    rows = table_1(_material(args), load, cell=cell, strips=_strips(args),
                   methods=_methods(args.methods, TABLE_1_METHODS), on_case=recorder.on_case)
    recorder.finish()
    return rows


def _sweep_rows(args: argparse.Namespace, rec) -> list[dict]:
    material = _material(args)
    loads = parse_values(args.loads or "60kN,100kN", "force", "--loads")
    study = paper_study(
        shifts=args.shifts or "-10:10:1",
        loads=[f"{q!r}N" for q in loads],
        methods=_methods(args.methods, SWEEP_METHODS),
        cell=args.sweep_cell,
        strips=_strips(args),
        young=f"{material.young_modulus!r}Pa",
        poisson=material.poisson_ratio,
    )
    out = Path(args.out or "out/compare")
    report = run_study(study, out, progress=sys.stderr.isatty(), recording=rec, overwrite=args.overwrite)
    print(f"{report.total} cases in {out} ({report.skipped} already stored, {len(report.computed)} computed): "
          "results.parquet, results.csv, plots/", file=sys.stderr)
    return compare_rows(report.table.to_pylist())


def exit_status(rows: list[dict]) -> int:
    """4 when any row did not converge, 5 when any other row failed, else 0."""
    if any(r.get("status") == "not_converged" or r.get("converged") is False for r in rows):
        return EXIT_NOT_CONVERGED
    if any(r.get("status") not in (None, "ok") for r in rows):
        return EXIT_CASES_FAILED
    return 0


def run(args: argparse.Namespace) -> int:
    misplaced = _misplaced(args)
    if misplaced:
        raise UsageError(f"{', '.join(misplaced)} apply only to {'Tab. 1' if args.sweep else '--sweep'}")
    if args.csv:
        check_output_file(args.csv, "--csv")
    with recording_from_args(args) as rec:
        rows = _sweep_rows(args, rec) if args.sweep else _tab1_rows(args, rec)
    if args.csv:
        write_rows_csv(rows, Path(args.csv))
    if args.json:
        for row in rows:
            print_json(row)
    else:
        print(format_table(rows, SWEEP_COLUMNS if args.sweep else TABLE_1_COLUMNS))
        if args.csv:
            print(f"wrote {args.csv}")
    return exit_status(rows)
