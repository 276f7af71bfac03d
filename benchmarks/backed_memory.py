"""``--backed-memory-mib M`` of the benchmarks that time a fresh process's first solve (bench_floor.py, bench_peers.py).

On a virtual machine whose balloon driver reports free memory to the host (virtio-balloon free
page reporting, as on the 2-vCPU KVM guest of benchmarks/RESULTS.md), free 2 MiB blocks are
handed back and the host backs them again on the next touch: the first touch of a huge page
then costs far more than on a machine whose memory is in use (64 MB written in a fresh process
262 ms, in the next process right after 5 ms; 512 MB 1.86 s; 2026-12-25). A block freed by a
process that just wrote M MiB is still backed for a moment, so a process started right after it
runs as it would where the memory was not handed back. Every method of a run gets the same.
"""

from __future__ import annotations

import subprocess
import sys

#: The process that writes the given MiB and exits.
TOUCH = "import sys, numpy as np; np.ones(int(sys.argv[1]) << 17)"


def back_memory(mib: int) -> None:
    """Run a process that writes ``mib`` MiB and exits (nothing for ``mib`` <= 0)."""
    if mib > 0:
        subprocess.run([sys.executable, "-c", TOUCH, str(mib)], check=True)


def add_option(parser) -> None:
    """The ``--backed-memory-mib M`` option (default 0: the machine as it is)."""
    parser.add_argument("--backed-memory-mib", type=int, default=0, metavar="M",
                        help="before each child process, run one that writes M MiB (default 0: none; "
                             "see benchmarks/backed_memory.py)")


def checked(parser, mib: int) -> int:
    """``mib`` if >= 0, else the parser's usage error (exit 2)."""
    if mib < 0:
        parser.error(f"--backed-memory-mib {mib}: give a size in MiB >= 0")
    return mib
