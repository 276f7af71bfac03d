"""The start of a local pool's worker process (the initializer :mod:`tcontact.sweep.execute` names).

A worker is forked from the forkserver or spawned (see :mod:`tcontact.sweep.execute`), ignores
SIGINT (the driver handles Ctrl-C and ends its workers), takes the driver's thread settings,
exits when the driver is gone, and initialises Taichi with its kernels before its first case.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading

from .cases import prepare_worker


def exit_with_driver() -> None:
    """Exit this worker once the process that started it (the study's driver) is gone.

    A SIGKILLed driver cannot stop its pool. ``multiprocessing.parent_process()`` is the
    driver whether the worker was spawned or forked from the forkserver (the worker's parent
    process is then the forkserver, not the driver), and its sentinel becomes ready when the
    driver's end of the start pipe closes, so a driver killed before this runs is seen at once.
    """
    parent = multiprocessing.parent_process()
    if parent is None:  # not started by multiprocessing: nothing to watch
        return
    parent.join()
    os._exit(1)


def init_local_worker(environment: dict[str, str]) -> None:
    """Pool initializer: ignore SIGINT, apply ``environment`` (the driver's thread settings
    for this pool, e.g. ``TI_CPU_MAX_NUM_THREADS``: a forkserver started for an earlier pool
    holds that pool's), watch the driver, initialise Taichi and load the small grids' kernels
    (the pool runs every task in this, the worker's main thread: a large grid loads its own)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.update(environment)
    threading.Thread(target=exit_with_driver, daemon=True).start()
    prepare_worker(tasks_in_this_thread=True)
