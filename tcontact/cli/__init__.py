"""The ``tcontact`` command line.

Each subcommand lives in its own module of this package with ``add_parser(subparsers)``
and ``run(args) -> int``; :data:`SUBCOMMANDS` lists them. Railway units at this edge: a bare
number is mm, N or MPa; suffixes (``100kN``, ``210GPa``, ``0.1mm``) override.

Exit status (:mod:`tcontact.cli.exits`): 0 ok, 2 usage, 3 invalid input (also a file that
cannot be read or written), 4 not converged, 5 failed cases of a study, 130 interrupted
(Ctrl-C), 141 output pipe closed by the reader.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import re
import sys
import warnings

from ..errors import DomainTooSmallError, InvalidInputError, NoContactError, NotConvergedError, UsageError
from ..interrupts import sigint_deferred
from ..local_pool import start_forkserver
from .commands import SUBCOMMANDS
from .exits import EXIT_BROKEN_PIPE, EXIT_INTERRUPTED, EXIT_INVALID, EXIT_NOT_CONVERGED, EXIT_USAGE

# A value that starts with '-' but is a number, a range or a list of them, with or without
# a unit: -2, -2mm, -.5, -1e-3, -10:10:1, -2:2:0.5mm, -5,0,5, -5kN, -inf, -nan.
_NEGATIVE_VALUE = re.compile(r"^-(?:\d|\.\d|inf|nan)", re.IGNORECASE)


def join_negative_values(argv: list[str]) -> list[str]:
    """``--opt -2:2:1`` → ``--opt=-2:2:1`` for every long option followed by a negative value.

    argparse reads a token that starts with '-' as an option unless it looks like a plain
    negative number, so ``--shift -2:2:1`` or ``--load -5kN`` would be usage errors in some
    subcommands and values in others. Joining them first makes every subcommand read them
    alike (and then judge the value: ``--load -5kN`` is exit 3, not 2). Tokens after ``--``
    are left alone.
    """
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            out += argv[i:]
            break
        following = argv[i + 1] if i + 1 < len(argv) else None
        if (
            token.startswith("--")
            and "=" not in token
            and following is not None
            and _NEGATIVE_VALUE.match(following)
        ):
            out.append(f"{token}={following}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


def arch_first(argv: list[str]) -> list[str]:
    """Move ``--arch X`` / ``--arch=X`` before the subcommand, so it works on either side."""
    moved: list[str] = []
    rest: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            rest += argv[i:]
            break
        if token.startswith("--arch="):
            moved.append(token)
        elif token == "--arch" and i + 1 < len(argv):
            moved.append(f"--arch={argv[i + 1]}")
            i += 1
        else:
            rest.append(token)
        i += 1
    return moved + rest


def command_words(argv: list[str]) -> list[str]:
    """``argv`` without its ``--arch`` option (wherever it stood): the subcommand first, if any."""
    return [w for w in arch_first(argv) if not w.startswith("--arch=")]


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of ``tcontact``: every subcommand's (None), or only ``only``'s filled in.

    The others are listed with their help (:data:`SUBCOMMANDS`) but their modules are not
    imported: a command loads only its own (``tcontact hertz`` 1.2 → 0.5 s, 2026-12-25). A name
    that is no subcommand (``""``) fills in none, for ``tcontact --help`` or a mistyped command.
    """
    parser = argparse.ArgumentParser(
        prog="tcontact",
        description="Wheel/rail normal contact: exact half-space grid solver, Hertz, strip methods.",
    )
    parser.add_argument(
        "--arch",
        default=None,
        help="Taichi arch, before or after the subcommand: cpu (default) or cuda; also gpu, which must "
        "resolve to CUDA: vulkan and metal are refused, tcontact's kernels need 64-bit floats "
        "($TCONTACT_ARCH)",
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, summary in SUBCOMMANDS.items():
        if only is None or name == only:
            importlib.import_module(f"{__name__}.{name}").add_parser(subparsers)
        else:
            subparsers.add_parser(name, help=summary)
    return parser


def error(message: object) -> None:
    """One line on stderr: ``tcontact: error: MESSAGE``."""
    print(f"tcontact: error: {message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Run ``tcontact ARGV``; the exit status. Warning filters are restored on return (in-process callers)."""
    with warnings.catch_warnings():
        # Taichi's own deprecation notices (raised when it is imported) are not the user's business.
        warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*getdefaultlocale")
        return run_command(argv)


#: Subcommands that run a study, on the local pool unless an option names another executor.
STUDY_COMMANDS = ("sweep", "demo", "compare")
#: Options of ``sweep`` that run its study elsewhere (this process or Dask).
OTHER_EXECUTORS = ("--inline", "--scheduler", "--workers")


def starts_local_pool(argv: list[str]) -> bool:
    """Whether ``argv`` runs a study on the local process pool, as far as its words tell before parsing.

    ``sweep`` unless it names another executor, ``demo``, ``compare --sweep``; never with
    ``-h``/``--help``. Only a hint for :func:`console_main`: a wrong guess starts a forkserver
    early that no pool uses, or leaves the pool to start its own, and changes no result.
    """
    words = command_words(argv)
    if not words or words[0] not in STUDY_COMMANDS or "-h" in words or "--help" in words:
        return False
    options = {w.split("=", 1)[0] for w in words[1:]}
    if words[0] == "compare":
        return "--sweep" in options
    return words[0] != "sweep" or not options & set(OTHER_EXECUTORS)


def console_main() -> int:
    """The ``tcontact`` program (console script, ``python -m tcontact.cli``): :func:`main`, with a pool started early and a fast exit.

    A command that runs a study on the local pool (:func:`starts_local_pool`) first starts the
    pool's forkserver (:func:`tcontact.local_pool.start_forkserver`), which then imports the
    workers' modules while this process imports its own (about 0.9 s of CPU each).
    Once the command has run (its files written and closed, its recordings flushed and
    disconnected, stdout flushed), every object left is frozen for the garbage collector
    (``gc.freeze``), so the interpreter's exit only frees memory instead of collecting the
    ~80 000 objects of numpy, scipy, Taichi and the rest: measured 0.35–0.53 s → 0.05–0.07 s
    after a ``tcontact solve`` (three collections at exit, 0.09 + 0.10 + 0.20 s, ``gc.DEBUG_STATS``;
    2026-12-25, benchmarks/RESULTS.md). Not in :func:`main`, which in-process callers (tests,
    scripts) keep using with a working collector.
    """
    if starts_local_pool(sys.argv[1:]):
        # The pool's forkserver imports the workers' modules while this process imports the
        # CLI's (``import tcontact`` loads nothing by itself, see ``tcontact.EXPORTS``).
        try:
            start_forkserver()
        except KeyboardInterrupt:  # a Ctrl-C kept while the forkserver started: nothing written
            return interrupted()
    status = main()
    gc.freeze()
    return status


def run_command(argv: list[str] | None) -> int:
    """Parse ``argv`` (exit 2 on usage errors), run the subcommand, map tcontact's errors to exit statuses."""
    argv = arch_first(join_negative_values(list(sys.argv[1:] if argv is None else argv)))
    words = command_words(argv)
    try:
        # Ctrl-C while the command's modules are imported: nothing written. It is held back
        # until they are (tcontact.interrupts: bare ``except:`` clauses in Taichi's and other
        # imports would swallow it, and the command would run on).
        with sigint_deferred():
            parser = build_parser(words[0] if words and words[0] in SUBCOMMANDS else "")
    except KeyboardInterrupt:
        return interrupted()
    args = parser.parse_args(argv)  # exits 2 on usage errors
    if args.arch:
        from ..backend import requested_arch

        try:
            requested_arch(args.arch)
        except InvalidInputError as exc:
            error(exc)
            return EXIT_INVALID
        os.environ["TCONTACT_ARCH"] = args.arch
    warnings.simplefilter("default")
    warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*getdefaultlocale")
    try:
        status = int(args.run(args) or 0)
        sys.stdout.flush()
        return status
    except UsageError as exc:
        error(exc)
        return EXIT_USAGE
    except (InvalidInputError, NoContactError, DomainTooSmallError) as exc:
        error(exc)
        return EXIT_INVALID
    except NotConvergedError as exc:
        error(exc)
        return EXIT_NOT_CONVERGED
    except KeyboardInterrupt:
        return interrupted()
    except BrokenPipeError:
        quiet_stdout()
        return EXIT_BROKEN_PIPE


def interrupted() -> int:
    """Report a Ctrl-C on stderr; its exit status."""
    print("tcontact: interrupted", file=sys.stderr)
    return EXIT_INTERRUPTED


def quiet_stdout() -> None:
    """After the reader closed stdout: point it at /dev/null so the exit flush stays quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        # stdout is not a file descriptor (captured in tests): nothing will be flushed to a pipe.
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
