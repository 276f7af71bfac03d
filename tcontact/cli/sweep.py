"""``tcontact sweep``: a parameter study from the command line or a TOML study file.

    tcontact sweep --shift=-10:10:0.5 --load 60kN,100kN --method hertz,strip,grid --out out/s1002
    tcontact sweep study.toml --out out/study --scheduler tcp://10.0.0.5:8786
    tcontact sweep --rx 300:600:50 --ry 300 --load 100kN --method hertz,grid --workers 2
    tcontact sweep --shift=-4:4:2 --load 100kN --method hertz,grid --subsurface --depth 0:8:0.25mm --out out/sub
    tcontact sweep --rx 460 --ry 300 --load 100kN --method hertz --friction 0.3 --tangential both \
        --creepage-long 0:0.01:0.001 --out out/creep

Command-line values override the study file's. Every value is checked before anything runs
(exit status 3 on a bad value or an unknown key). Each finished case is stored at once in
``--out``; running the same command again computes only the missing cases. Exit status: 0
when every case is stored with status ok, 5 when some cases failed (their rows say why),
130 after Ctrl-C (rerun to resume).
"""

from __future__ import annotations

import argparse
import sys

from ..errors import InvalidInputError, UsageError
from ..sweep.execute import run_study
from ..sweep.recording import check_recordable
from ..sweep.study import load_study, study_from_mapping
from ..viz.recording import add_recording_arguments, recording_from_args
from .commands import SUBCOMMANDS
from .exits import EXIT_CASES_FAILED, EXIT_INTERRUPTED
from .profile_options import add_profile_arguments, profile_overrides


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep",
        help=SUBCOMMANDS["sweep"],
        description=(
            "A parameter study: the Cartesian product of the swept values. Ranges are start:stop:step "
            "(stop included), lists are comma separated; bare numbers are mm, N, MPa."
        ),
    )
    p.add_argument("study", nargs="?", help="TOML study file (see docs/sweeps.md); options override it")
    p.add_argument("--out", required=True, help="study folder (created; reused to resume)")
    g = p.add_argument_group("swept parameters")
    g.add_argument("--shift", help="lateral wheel shifts in mm, e.g. --shift=-10:10:0.5 (write = before a negative start)")
    g.add_argument("--load", help="normal loads, e.g. 60kN,100kN")
    g.add_argument("--method", help="methods, e.g. hertz,strip,grid (default grid)")
    g.add_argument("--wheel", help="wheel profiles (names or files), e.g. S1002")
    g.add_argument("--rail", help="rail profiles (names or files), e.g. UIC60")
    g.add_argument("--rx", help="quadratic gap: relative radii along x, e.g. 300:600:100 (mm)")
    g.add_argument("--ry", help="quadratic gap: relative radii along y (mm)")
    g.add_argument("--y", help="wheelset study: lateral displacements of the wheelset in mm, e.g. --y 0:10:0.5 (+ to the right)")
    g.add_argument("--yaw", help="wheelset study: yaw angles, e.g. 0,2.4mrad (bare: rad; every y with every yaw)")
    g.add_argument("--yaw-per-y", help="wheelset study: yaw proportional to y, e.g. 2.4mrad/mm (instead of --yaw)")
    g.add_argument("--roll", help="wheelset study: roll angle (bare: rad) or 'auto' (both wheels touch; default 0)")
    g.add_argument("--positions", help="wheelset study: CSV file of y_mm,yaw_rad,roll_rad rows (instead of --y/--yaw/--roll)")
    g.add_argument("--name", help="study name (plot titles)")
    add_profile_arguments(p)
    s = p.add_argument_group("settings")
    s.add_argument("--inclination", help="rail inclination, e.g. 1/40")
    s.add_argument("--young", help="Young's modulus of both bodies (default 2.1e5 MPa)")
    s.add_argument("--poisson", help="Poisson's ratio of both bodies (default 0.277)")
    for body in ("wheel", "rail"):
        s.add_argument(f"--{body}-young", help=f"Young's modulus of the {body} (default --young)")
        s.add_argument(f"--{body}-poisson", help=f"Poisson's ratio of the {body} (default --poisson)")
    s.add_argument("--cells", help="grid cells along the longer side of the window")
    s.add_argument("--cell", help="grid cell size, e.g. 0.1mm")
    s.add_argument("--tol", help="grid stopping tolerance (default 1e-8)")
    s.add_argument("--max-iter", help="grid iteration limit (default 2000)")
    s.add_argument("--strips", help="strips of the strip, kp and kpec methods (default 31, 61, 61)")
    s.add_argument("--subsurface", action="store_true",
                   help="add the subsurface maxima (von Mises, Tresca with depths, orthogonal shear) to every row")
    s.add_argument("--depth", help="depths below the surface for --subsurface (default 0:10:0.25mm)")
    add_tangential_arguments(p)
    o = p.add_argument_group("output")
    o.add_argument("--csv", action="store_true", default=None, help="also write results.csv")
    plots = o.add_mutually_exclusive_group()
    plots.add_argument("--plots", action="store_true",
                       help="write the report plots into OUT/plots (the default; overrides plots = false of a study file)")
    plots.add_argument("--no-plots", action="store_true", help="do not write PNG plots")
    o.add_argument("--quiet", action="store_true", help="no progress bar")
    o.add_argument(
        "--overwrite",
        action="store_true",
        help="reuse an --out folder that holds another study (its old table is kept as results.previous.parquet)",
    )
    e = p.add_argument_group("execution (default: a local pool of one process per core)")
    ex = e.add_mutually_exclusive_group()
    ex.add_argument("--processes", type=int, help="size of the local process pool")
    ex.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on an existing Dask cluster")
    ex.add_argument("--workers", type=int, help="start a local Dask cluster of N worker processes")
    ex.add_argument("--inline", action="store_true", help="run every case in this process")
    e.add_argument("--chunk", type=int, help="cases per task (default: automatic)")
    add_recording_arguments(p)
    p.set_defaults(run=run)


def add_tangential_arguments(p: argparse.ArgumentParser) -> None:
    """The ``[tangential]`` options: creep forces of every patch (tcontact.casework.tangential)."""
    t = p.add_argument_group("tangential problem of every patch ([tangential] of a study file)")
    t.add_argument("--friction", help="Coulomb friction coefficient μ, e.g. 0.3 (turns the tangential problem on)")
    t.add_argument("--tangential", help="tangential method(s): exact (default), fastsim, both (swept)")
    t.add_argument("--creepage-long", help="longitudinal creepages ξ, e.g. 0:0.01:0.001 (swept)")
    t.add_argument("--creepage-lat", help="lateral creepages η, e.g. 0 or 0,1e-3 (swept)")
    t.add_argument("--spin", help="spin creepages φ in 1/mm (suffix /mm or /m), e.g. 0,1e-5 (swept)")
    t.add_argument("--tangential-cells", help="cells per semi-axis of a Hertz patch's tangential grid (default 16)")
    t.add_argument("--speed", help="wheelset study: forward speed, e.g. 20m/s or 72km/h: kinematic creepages per patch")
    t.add_argument("--pitch-rate", help="wheelset study: rotation about the axle in rad/s (default V/r0)")
    t.add_argument("--yaw-rate", help="wheelset study: yaw rate in rad/s (default 0)")
    t.add_argument("--lateral-velocity", help="wheelset study: lateral velocity, e.g. 0.1m/s (default 0)")


def overrides_from(args: argparse.Namespace) -> dict:
    """The study mapping (TOML layout) given by the command-line options."""
    sweep = {k: getattr(args, k) for k in ("shift", "load", "method", "wheel", "rail", "rx", "ry",
                                           "y", "yaw", "yaw_per_y", "roll", "positions")}
    out: dict = {"sweep": {k: v for k, v in sweep.items() if v is not None}}
    if args.name is not None:
        out["name"] = args.name
    if args.inclination is not None:
        out["installation"] = {"inclination": args.inclination}
    out.update(profile_overrides(args))  # [wheel_profile] / [rail_profile]
    material = {"young": args.young, "poisson": args.poisson, "wheel_young": args.wheel_young,
                "wheel_poisson": args.wheel_poisson, "rail_young": args.rail_young, "rail_poisson": args.rail_poisson}
    out["material"] = {k: v for k, v in material.items() if v is not None}
    grid = {"cells": args.cells, "cell": args.cell, "tolerance": args.tol, "max_iterations": args.max_iter}
    out["grid"] = {k: v for k, v in grid.items() if v is not None}
    if args.strips is not None:
        out["strip"] = {"strips": args.strips}
    if args.depth is not None and not args.subsurface:
        raise UsageError("--depth needs --subsurface")
    output = {}
    if args.csv:
        output["csv"] = True
    if args.no_plots:
        output["plots"] = False
    if args.plots:
        output["plots"] = True
    out["output"] = output
    out = {k: v for k, v in out.items() if v != {}}
    if args.subsurface:  # an empty [subsurface] turns it on with the file's or the default depths
        out["subsurface"] = {"depth": args.depth} if args.depth is not None else {}
    tangential = {"friction": args.friction, "method": args.tangential, "creepage_long": args.creepage_long,
                  "creepage_lat": args.creepage_lat, "spin": args.spin, "speed": args.speed,
                  "pitch_rate": args.pitch_rate, "yaw_rate": args.yaw_rate, "lateral_velocity": args.lateral_velocity,
                  "cells_per_semi_axis": args.tangential_cells}
    tangential = {k: v for k, v in tangential.items() if v is not None}
    if tangential:  # merged into a study file's [tangential]; checked there (friction needed)
        out["tangential"] = tangential
    return out


def _check_counts(args: argparse.Namespace) -> None:
    for name in ("processes", "workers", "chunk"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise InvalidInputError(f"--{name} = {value} must be >= 1")
    if args.scheduler is not None and not args.scheduler.strip():
        raise InvalidInputError("--scheduler needs an address such as tcp://127.0.0.1:8786")


def _study(args: argparse.Namespace):
    overrides = overrides_from(args)
    if args.study:
        return load_study(args.study, overrides)
    # Command-line values are strings; numbers such as --cells 64 are parsed downstream.
    return study_from_mapping(overrides)


def run(args: argparse.Namespace) -> int:
    _check_counts(args)
    study = _study(args)
    executor = "inline" if args.inline else "dask" if (args.scheduler or args.workers) else "local"
    check_recordable(study, wanted=bool(args.rrd or args.connect or args.serve))
    n = len(study.cases())
    print(f"study {study.name!r}: {n} cases into {args.out}", file=sys.stderr)
    rec_ctx = _recording(args)
    with rec_ctx as recording:
        report = run_study(
            study,
            args.out,
            executor=executor,
            processes=args.processes,
            scheduler=args.scheduler,
            workers=args.workers,
            chunk=args.chunk,
            progress=not args.quiet,
            recording=recording,
            overwrite=args.overwrite,
        )
    done = report.skipped + len(report.computed)
    print(
        f"{done}/{report.total} cases stored ({report.skipped} already there, {len(report.computed)} "
        f"computed, {report.lost} lost) in {report.wall_s:.1f} s"
        + (f" on {report.executor}" if report.executor else ""),
        file=sys.stderr,
    )
    if report.failed_stored:
        print(
            f"{len(report.failed_stored)} stored cases failed ({len(report.failed)} of them computed by this run): "
            "their rows say why (status, error)",
            file=sys.stderr,
        )
    print(f"results: {report.out_dir / 'results.parquet'}", file=sys.stderr)
    print_curvature_flags(report.table)
    if report.interrupted:
        print("interrupted: run the same command again to compute the missing cases", file=sys.stderr)
        return EXIT_INTERRUPTED
    if report.lost:
        print("some cases were lost to worker failures: run the same command again", file=sys.stderr)
        return EXIT_CASES_FAILED
    return EXIT_CASES_FAILED if report.failed_stored else 0


def print_curvature_flags(table) -> None:
    """Say on stderr how many rows of the results ``table`` (pyarrow; None: none written) rest on a curvature flagged as not trustworthy."""
    if table is None:
        return
    from ..geometry.trust import CURVATURE_METHODS

    # Python lists, not pyarrow.compute: its scalars make pyarrow import pandas (0.16 s).
    rows = zip(table.column("method").to_pylist(), table.column("curvature_trusted").to_pylist())
    flagged = [method for method, trusted in rows if trusted is False and method in CURVATURE_METHODS]
    if flagged:
        print(
            f"FLAGGED: {len(flagged)} row(s) ({', '.join(sorted(set(flagged)))}) rest on a profile curvature that is not "
            "trustworthy (curvature_trusted = false; the warnings column says where); the grid and "
            "strip rows use the gap itself",
            file=sys.stderr,
        )


def _recording(args: argparse.Namespace):
    return recording_from_args(args, application_id="tcontact-sweep")
