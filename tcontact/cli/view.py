"""``tcontact view PATH``: open a recording in the rerun viewer.

The native viewer is started detached (this command returns at once) and only where a
display exists; without one, ``--web`` serves the recording to a browser instead (the
rerun binary's web viewer, until Ctrl-C). Nothing here waits for a window.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from ..errors import InvalidInputError
from .commands import SUBCOMMANDS


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "view",
        help=SUBCOMMANDS["view"],
        description="Open a recording written with --rrd in the rerun viewer (rerun-sdk 0.41).",
    )
    p.add_argument("path", help="the .rrd file")
    p.add_argument(
        "--web",
        action="store_true",
        help="serve it to a browser (web viewer on localhost, until Ctrl-C) instead of a native window",
    )
    p.add_argument("--print-command", action="store_true", help="print the viewer command and do not run it")
    p.set_defaults(run=run)


def has_display() -> bool:
    """Whether a native window can open: a display on Linux/BSD, always elsewhere."""
    if sys.platform.startswith(("linux", "freebsd", "openbsd")):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def viewer_command(path: Path, web: bool) -> list[str]:
    from ..viz.recording import rerun_executable

    return [rerun_executable(), *(["--web-viewer"] if web else []), str(path)]


def run(args: argparse.Namespace) -> int:
    path = Path(args.path)
    if path.is_dir():
        raise InvalidInputError(f"recording {str(path)!r} is a directory: give the .rrd file")
    if not path.is_file():
        raise InvalidInputError(f"recording {str(path)!r} does not exist (write one with --rrd PATH)")
    if path.suffix != ".rrd":
        raise InvalidInputError(f"{str(path)!r} is not a rerun recording: the name must end in .rrd")
    command = viewer_command(path, args.web)
    if args.print_command:
        print(" ".join(command))
        return 0
    if args.web:
        # Serving is what was asked for: this runs until Ctrl-C, in the foreground.
        try:
            return subprocess.call(command)
        except KeyboardInterrupt:
            return 0
    if not has_display():
        raise InvalidInputError(
            "no display ($DISPLAY and $WAYLAND_DISPLAY are unset): use `tcontact view --web PATH` "
            "and open the printed URL in a browser, or copy the file to a machine with a display"
        )
    subprocess.Popen(
        command,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    print(f"tcontact: opened {path} in the rerun viewer", file=sys.stderr)
    return 0
