"""The ``tcontact`` command line.

Each subcommand lives in its own module of this package with ``add_parser(subparsers)``
and ``run(args) -> int``; :data:`SUBCOMMANDS` lists them. Railway units at this edge: a bare
number is mm, N or MPa; suffixes (``100kN``, ``210GPa``, ``0.1mm``) override.

Exit status: 0 ok, 2 usage, 3 invalid input, 4 not converged.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from ..errors import DomainTooSmallError, InvalidInputError, NoContactError, NotConvergedError

EXIT_OK, EXIT_USAGE, EXIT_INVALID, EXIT_NOT_CONVERGED = 0, 2, 3, 4

#: Subcommand modules, in the order they appear in ``tcontact --help``.
SUBCOMMANDS = ["hertz", "solve", "demo", "view", "sweep", "geometry", "profiles", "compare", "wheelset"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tcontact",
        description="Wheel/rail normal contact: exact half-space grid solver, Hertz, strip methods.",
    )
    parser.add_argument(
        "--arch", default=None, help="Taichi arch: cpu (default), cuda, vulkan, metal, gpu ($TCONTACT_ARCH)"
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        module = importlib.import_module(f"{__name__}.{name}")
        module.add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    # Taichi's own deprecation notices (raised when it is imported) are not the user's business.
    warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*getdefaultlocale")
    parser = build_parser()
    args = parser.parse_args(argv)  # exits 2 on usage errors
    if args.arch:
        from ..backend import requested_arch

        try:
            requested_arch(args.arch)
        except InvalidInputError as exc:
            print(f"tcontact: error: {exc}", file=sys.stderr)
            return EXIT_INVALID
        import os

        os.environ["TCONTACT_ARCH"] = args.arch
    warnings.simplefilter("default")
    warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*getdefaultlocale")
    try:
        return int(args.run(args) or 0)
    except (InvalidInputError, NoContactError, DomainTooSmallError) as exc:
        print(f"tcontact: error: {exc}", file=sys.stderr)
        return EXIT_INVALID
    except NotConvergedError as exc:
        print(f"tcontact: error: {exc}", file=sys.stderr)
        return EXIT_NOT_CONVERGED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
