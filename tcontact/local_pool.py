"""How a local study pool's processes start: the forkserver, what it preloads, the workers' environment.

Standard library only (and ``import tcontact`` loads nothing, see :data:`tcontact.EXPORTS`),
so that the console program can start the forkserver before its own imports
(:func:`start_forkserver`): the forkserver then imports the workers' modules (numpy, scipy,
Taichi, tcontact: about 0.9 s of CPU) on one core while the driver imports the same on the
other, instead of after it. :mod:`tcontact.sweep.execute` makes its pools with
:func:`pool_context` under :func:`worker_environment`.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import multiprocessing.context
import multiprocessing.forkserver
import os
import signal
import threading

from .interrupts import sigint_deferred

#: How a local pool starts its workers: "forkserver" or "spawn" (see :func:`pool_context`).
START_METHOD = "forkserver"
#: What the forkserver imports once, before it forks the workers: the driver's main module
#: (as spawn would in every worker), the worker's own import closure, and last
#: ``freeze_imports``, which freezes the objects of those imports for the garbage collector
#: (the workers' collections skip them and the forkserver's exit does not collect them).
FORKSERVER_PRELOAD = ("__main__", "tcontact.casework.worker", "tcontact.casework.freeze_imports")
#: Environment variables a pool worker takes from the driver at its start
#: (:func:`tcontact.casework.worker.init_local_worker` applies them before ``ti.init``): the
#: threads of :func:`worker_environment`, Taichi's banner, and the arch the CLI's ``--arch``
#: sets, which a forkserver started before the CLI read its arguments does not hold.
WORKER_ENVIRONMENT = ("TI_CPU_MAX_NUM_THREADS", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                      "ENABLE_TAICHI_HEADER_PRINT", "TCONTACT_ARCH")


def pool_context() -> multiprocessing.context.BaseContext:
    """The multiprocessing context of a local pool (:data:`START_METHOD`).

    Not "fork": a fork of the driver copies its threads' locks mid-use (Taichi's thread
    pool if this process ran a case, the progress bar's thread, BLAS threads). A spawned
    worker starts a fresh interpreter and imports what it needs; the forkserver is one such
    fresh, single-threaded process that imports :data:`FORKSERVER_PRELOAD` once and forks a
    worker per request, so the workers share its imports instead of repeating them. Either
    way each worker initialises Taichi itself, after its start.
    """
    context = multiprocessing.get_context(START_METHOD)
    if START_METHOD == "forkserver":
        # Read when the forkserver starts (the first pool of this process), ignored after.
        context.set_forkserver_preload(list(FORKSERVER_PRELOAD))
    return context


def threads_per_worker(workers: int) -> int:
    """Taichi CPU threads for each of ``workers`` processes: the cores divided among them (at least 1)."""
    return max(1, (os.cpu_count() or 1) // max(1, workers))


@contextlib.contextmanager
def worker_environment(workers: int):
    """Environment of the pool's workers: no thread oversubscription.

    Each of ``workers`` processes gets cores/workers Taichi CPU threads
    (``TI_CPU_MAX_NUM_THREADS``, read by ``ti.init``) and one BLAS thread (many BLAS threads
    cost a flat wake-up per call on small vectors). Existing settings win. A spawned worker
    inherits them; the forkserver inherits them when it starts (its numpy reads the BLAS
    setting then: the BLAS settings do not depend on ``workers``), and each worker applies its
    own pool's (:data:`WORKER_ENVIRONMENT`, read by ``ti.init`` after) in its initializer.
    """
    wanted = {
        "TI_CPU_MAX_NUM_THREADS": str(threads_per_worker(workers)),
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        "ENABLE_TAICHI_HEADER_PRINT": "False",
    }
    saved = {k: os.environ.get(k) for k in wanted}
    for k, v in wanted.items():
        os.environ.setdefault(k, v)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def start_forkserver() -> bool:
    """Start this process's forkserver now, in the workers' environment; False where the pool does not use one.

    Returns at once: the forkserver imports :data:`FORKSERVER_PRELOAD` in the background, and
    the first pool of this process then forks its workers from it (a pool of any size: each
    worker applies its own thread count). Measured (2026-12-25, benchmarks/RESULTS.md): a
    2-case study 2.5–3.4 s → 2.1–2.2 s from the program's start to the study's end.
    """
    if START_METHOD != "forkserver":
        return False
    pool_context()
    with worker_environment(os.cpu_count() or 1), sigint_ignored():
        multiprocessing.forkserver.ensure_running()
    return True


@contextlib.contextmanager
def sigint_ignored():
    """Ignore SIGINT while processes are started (in the main thread), so that they inherit SIG_IGN.

    A terminal's Ctrl-C reaches the whole process group; a pool's processes must leave it to
    the driver, which stops them (a worker or a forkserver still importing that caught it
    would print a traceback). Python keeps an inherited SIG_IGN for SIGINT, and so does
    asyncio (Dask's nannies). A Ctrl-C meanwhile is lost to this process too: keep the
    window short (:func:`processes_starting`).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


@contextlib.contextmanager
def processes_starting():
    """Around the start of a local pool's (or a helper's) processes: they take no Ctrl-C, and this process loses none.

    With the forkserver (:data:`START_METHOD`): :func:`start_forkserver`, which ignores
    SIGINT only while it spawns the forkserver, and nothing more, since every process forked
    from it inherits its SIG_IGN; starting one waits for the forkserver's imports (up to
    about half a second), and under :func:`sigint_ignored` a Ctrl-C then was lost, the study
    running to its end (2026-12-25); a Ctrl-C meanwhile is delivered once the processes have
    started (:func:`tcontact.interrupts.sigint_deferred`). Spawned processes:
    :func:`sigint_ignored` for the while.
    """
    if start_forkserver():
        # A Ctrl-C while a process is being started is held back until it is: one that struck
        # while its pickled state was written to the forkserver left the new process a
        # truncated pickle and a traceback on stderr (seen once in 24 Ctrl-Cs during a study's plots).
        with sigint_deferred():
            yield
        return
    with sigint_ignored():
        yield


__all__ = [
    "FORKSERVER_PRELOAD", "START_METHOD", "WORKER_ENVIRONMENT", "pool_context", "processes_starting", "sigint_ignored",
    "start_forkserver", "threads_per_worker", "worker_environment",
]
