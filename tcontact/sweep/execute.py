"""Running a study: a local process pool (default), a Dask cluster, or this process.

The driver (this process) expands the study into cases, drops those already stored,
groups the rest into chunks and hands the chunks to workers; each worker initialises
Taichi once (:func:`tcontact.casework.cases.prepare_worker`) and runs its chunks with
:func:`tcontact.casework.cases.run_cases`. Finished cases come back to the driver, which is the
only writer of the study folder and stores each case the moment its chunk returns.

Executors:

- ``"local"``: :class:`concurrent.futures.ProcessPoolExecutor` whose processes (one per core
  by default) are forked from multiprocessing's forkserver (:func:`tcontact.local_pool.pool_context`), which has
  imported the worker's modules (:mod:`tcontact.casework`, no plots or CLI) once; no
  services. Workers ignore SIGINT, the driver handles Ctrl-C.
- ``"dask"``: an existing cluster (``scheduler="tcp://HOST:PORT"``) or a local Dask cluster
  of ``workers`` processes. A killed worker's chunk is rescheduled by Dask on another one.
- ``"inline"``: this process, one case after another (tests, debugging).

Ctrl-C (or SIGTERM) stops cleanly: pending chunks are cancelled, the local workers are
ended, nothing half-written is left, the tables are written for the cases stored so far,
and running the study again computes only the missing cases.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import math
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ..casework.cases import STATUS_OK, Case, CaseResult, run_case, run_cases
from ..casework.worker import init_local_worker
from ..errors import InvalidInputError
from ..local_pool import WORKER_ENVIRONMENT, pool_context, processes_starting, sigint_ignored, worker_environment
from .recording import check_recordable, record_study
from .store import StudyStore
from .study import Study

#: Seconds between rewrites of results.parquet while a study runs.
TABLE_REFRESH_S = 10.0
#: Largest number of cases in one chunk with automatic grouping.
MAX_CHUNK = 8
#: Fresh local pools started after a pool process died, for the cases it took down.
LOCAL_POOL_RETRIES = 2


@dataclass
class StudyReport:
    """What a study run did.

    Attributes:
        out_dir: the study folder.
        total: cases in the study.
        skipped: cases found already stored (not recomputed).
        computed: ids of the cases computed and stored by this run, in finishing order.
        failed: ids of the cases computed by this run whose status is not "ok".
        failed_stored: ids of every stored case of the study whose status is not "ok",
            whether this run or an earlier one computed it (what a resumed study holds).
        lost: cases whose task failed on the worker side (Dask: the task killed workers
            repeatedly; local pool: still failing after :data:`LOCAL_POOL_RETRIES` fresh
            pools); they are not stored and a rerun computes them.
        retries: fresh local pools started after a pool process died.
        interrupted: the run was stopped by Ctrl-C/SIGTERM.
        wall_s: wall time of the run [s].
        executor: description of where the cases ran.
        table: pyarrow Table of all rows of the study's stored cases (None if not written).
    """

    out_dir: Path
    total: int
    skipped: int = 0
    computed: list = field(default_factory=list)
    failed: list = field(default_factory=list)
    failed_stored: list = field(default_factory=list)
    lost: int = 0
    retries: int = 0
    interrupted: bool = False
    wall_s: float = 0.0
    executor: str = ""
    table: object = None

    @property
    def complete(self) -> bool:
        """Every case of the study is stored."""
        return self.skipped + len(self.computed) == self.total


#: Closed-form methods (well under a millisecond of solving, plus the contact search for a
#: wheel/rail case): their cases are grouped. Every other method (grid, strip, kp, ...) takes
#: tens of ms to seconds a case, so each case is its own task: grouping them would only
#: unbalance the workers, and the per-task overhead (≈ 1-4 ms) is small against them.
LIGHT_METHODS = frozenset({"hertz", "hertz-table"})


def chunk_cases(cases: list[Case], workers: int, chunk: int | None = None) -> list[list[Case]]:
    """Groups of cases, the heavy ones first (sweep order keeps similar grids together).

    ``chunk`` None: cases of iterative methods submitted first (the longest tasks start
    early, so no worker is left with a long tail), one per task, except that wheel/rail and
    wheelset cases of one placement (:attr:`Case.placement`: the same profiles and position,
    any load or method) share a task, up to a quarter of the heavy cases' share per worker,
    so the worker computes their contact search, roll and patch gaps once; closed-form
    cases (:data:`LIGHT_METHODS`) in groups of about a quarter of their share per worker, at
    most :data:`MAX_CHUNK`, so their per-task overhead is shared. An explicit ``chunk``
    groups every case by that count, in sweep order.
    """
    if chunk is not None and chunk < 1:
        raise InvalidInputError(f"chunk = {chunk} must be >= 1 case")
    if not cases:
        return []
    if chunk is not None:
        return [cases[i : i + chunk] for i in range(0, len(cases), chunk)]
    heavy = [c for c in cases if c.method not in LIGHT_METHODS]
    light = [c for c in cases if c.method in LIGHT_METHODS]
    size = default_chunk(len(light), workers)
    return placement_groups(heavy, workers) + [light[i : i + size] for i in range(0, len(light), size)]


def placement_groups(cases: list[Case], workers: int) -> list[list[Case]]:
    """Cases of one placement together (first-seen order, sweep order inside), split into
    groups of at most ⌈n / (4 workers)⌉; quadratic cases one per group."""
    cap = max(1, math.ceil(len(cases) / (4 * max(1, workers))))
    by_placement: dict[tuple, list[Case]] = {}
    groups: list[list[Case]] = []
    for case in cases:
        key = case.placement
        if key is None:
            groups.append([case])
            continue
        group = by_placement.get(key)
        if group is None or len(group) >= cap:
            group = by_placement[key] = []
            groups.append(group)
        group.append(case)
    return groups


#: How often [s] a local pool's result loop looks whether Ctrl-C or SIGTERM arrived.
INTERRUPT_POLL_S = 0.1
class _LocalPool:
    def __init__(self, processes: int):
        self.processes = self.workers = processes
        environment = {k: os.environ[k] for k in WORKER_ENVIRONMENT if k in os.environ}
        self.pool = cf.ProcessPoolExecutor(
            max_workers=processes,
            mp_context=pool_context(),
            initializer=init_local_worker,
            initargs=(environment,),
        )
        self.description = f"local pool, {processes} process{'es' if processes > 1 else ''}"

    def results(self, chunks, interrupts: _InterruptFlag) -> Iterator[tuple[list[Case], list[CaseResult] | BaseException]]:
        # The pool starts its processes on the first submits (one per submit up to its size).
        with processes_starting():
            futures = {self.pool.submit(run_cases, chunk): chunk for chunk in chunks}
        pending = set(futures)
        # While the driver waits here (and stores what arrives), Ctrl-C only sets the flag,
        # which is looked at every INTERRUPT_POLL_S: a KeyboardInterrupt raised inside
        # concurrent.futures' waiting can strike between a lock's acquire and its `with`
        # block and leave it held, so that the pool's result thread deadlocks the shutdown:
        # the likely cause of a 30 s hang seen once in about 20 Ctrl-C runs of
        # tests/test_sweep.py (not reproduced in 40 runs since, with or without this).
        interrupts.polling = True
        try:
            while pending:
                done, pending = cf.wait(pending, timeout=INTERRUPT_POLL_S, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    if interrupts.received:
                        break
                    try:
                        outcome = fut.result()
                    except Exception as exc:  # noqa: BLE001 - a broken worker loses its chunk only
                        outcome = exc
                    yield futures[fut], outcome
                if interrupts.received:
                    raise KeyboardInterrupt
        finally:
            interrupts.polling = False

    def close(self, cancel: bool) -> None:
        if cancel:
            processes = list(getattr(self.pool, "_processes", {}).values())
            self.pool.shutdown(wait=False, cancel_futures=True)
            for proc in processes:  # cases in flight are dropped, never half-stored
                with contextlib.suppress(Exception):
                    proc.terminate()
            for proc in processes:
                with contextlib.suppress(Exception):
                    proc.join(timeout=5)
        else:
            self.pool.shutdown(wait=True)


class _Inline:
    description = "this process"
    workers = 1

    def results(self, chunks, interrupts: _InterruptFlag):
        # The cases run in this thread: Ctrl-C raises KeyboardInterrupt in them (``interrupts``
        # is not polled).
        for chunk in chunks:
            yield chunk, [run_case(c) for c in chunk]

    def close(self, cancel: bool) -> None:
        pass


def _local_cluster(workers: int):
    """A Dask LocalCluster of ``workers`` single-threaded processes on loopback."""
    import logging

    from distributed import LocalCluster

    # The in-process scheduler and nannies log every start and stop at INFO.
    logging.getLogger("distributed").setLevel(logging.WARNING)
    return LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        # The scheduler's HTTP endpoints (health, metrics) stay on; keep them on a free
        # loopback port instead of :8787, which another cluster may hold.
        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
        worker_dashboard_address=None,
        silence_logs=40,
    )


class _Dask:
    def __init__(self, scheduler: str | None, workers: int | None):
        from distributed import Client

        self.cluster = None
        if scheduler:
            try:
                self.client = Client(scheduler, timeout="20s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise InvalidInputError(f"cannot reach the Dask scheduler at {scheduler!r}: {exc}") from exc
            n = len(self.client.scheduler_info().get("workers", {}))
            self.workers = max(1, n)
            self.description = f"Dask cluster at {scheduler} ({n} workers at start)"
        else:
            self.workers = workers
            with sigint_ignored():
                self.cluster = _local_cluster(workers)
            self.client = Client(self.cluster)
            self.description = f"local Dask cluster, {workers} workers"
        self.futures = []

    def results(self, chunks, interrupts: _InterruptFlag):
        from distributed import as_completed

        # pure=False: a chunk is a job to run, not a value to share between clients.
        self.futures = [self.client.submit(run_cases, chunk, pure=False) for chunk in chunks]
        by_key = {f.key: chunk for f, chunk in zip(self.futures, chunks)}
        for fut in as_completed(self.futures):
            try:
                yield by_key[fut.key], fut.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker etc.: the chunk is lost, not stored
                yield by_key[fut.key], exc
            finally:
                fut.release()

    def close(self, cancel: bool) -> None:
        with contextlib.suppress(Exception):
            if cancel and self.futures:
                self.client.cancel(self.futures)
        with contextlib.suppress(Exception):
            self.client.close()
        if self.cluster is not None:
            with contextlib.suppress(Exception):
                self.cluster.close()


def _make_executor(executor: str, processes: int | None, scheduler: str | None, workers: int | None, n: int):
    if executor == "inline":
        return _Inline()
    if executor == "local":
        count = processes or os.cpu_count() or 1
        return _LocalPool(max(1, min(count, n)))
    if executor == "dask":
        if not scheduler and not workers:
            raise InvalidInputError("the Dask executor needs a scheduler address or a number of workers")
        return _Dask(scheduler, workers)
    raise InvalidInputError(f"unknown executor {executor!r}; use local, dask or inline")


class _Progress:
    """Rich progress bar on stderr with case counts, failures and ETA (or nothing)."""

    def __init__(self, enabled: bool, total: int, done: int, description: str):
        self.bar = None
        if not enabled:
            return
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.bar = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("cases"),
            TextColumn("{task.fields[failed]} failed"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=Console(stderr=True),
        )
        self.task = self.bar.add_task(description, total=total, completed=done, failed=0)
        self.bar.start()

    def advance(self, failed: int) -> None:
        if self.bar is not None:
            self.bar.update(self.task, advance=1, failed=failed)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


@dataclass
class _InterruptFlag:
    """Whether Ctrl-C or SIGTERM reached the driver.

    The signal handler raises KeyboardInterrupt, but Python swallows an exception raised
    while a finalizer runs (``__del__``, e.g. a ZipFile's of the Parquet writer), so the loops
    that store results also check this flag and stop where the exception was lost.
    """

    received: bool = False
    #: While True (a local pool's result loop, which polls ``received``), the signal handler
    #: only sets ``received`` and raises nothing.
    polling: bool = False


@contextlib.contextmanager
def _interrupts_as_keyboard():
    """Ctrl-C and SIGTERM raise KeyboardInterrupt in the driver (main thread only); yields the :class:`_InterruptFlag`."""
    flag = _InterruptFlag()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def on_signal(signum, frame):
        flag.received = True
        if not flag.polling:
            raise KeyboardInterrupt

    old_int = signal.signal(signal.SIGINT, on_signal)
    old_term = signal.signal(signal.SIGTERM, on_signal)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)


def run_study(
    study: Study,
    out_dir: str | os.PathLike,
    *,
    executor: str = "local",
    processes: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    progress: bool = True,
    on_case: Callable[[CaseResult], None] | None = None,
    write_outputs: bool = True,
    recording=None,
    overwrite: bool = False,
) -> StudyReport:
    """Run ``study`` into ``out_dir``, skipping stored cases; see the module doc.

    Args:
        study: the study definition.
        out_dir: study folder (created; reused for resuming).
        executor: "local" (process pool), "dask" or "inline".
        processes: local pool size (default: one per core, at most one per chunk).
        scheduler: Dask scheduler address, e.g. "tcp://127.0.0.1:8786" (executor "dask").
        workers: number of workers of a local Dask cluster started for this run.
        chunk: cases per task (default: automatic, see :func:`chunk_cases`).
        progress: show a progress bar on stderr.
        on_case: called in the driver after each case is stored.
        write_outputs: write results.parquet/csv, plots and the recording at the end.
        recording: a ``rerun.RecordingStream`` owned by the caller: the study is logged to
            it at the end (see :mod:`tcontact.sweep.recording`); None logs nothing.
        overwrite: reuse a folder that holds another study (its old table is kept as
            results.previous.parquet); without it such a folder is refused.

    Returns:
        A :class:`StudyReport`. Ctrl-C does not raise: the report says ``interrupted``.
    """
    start = time.perf_counter()
    if chunk is not None and chunk < 1:
        raise InvalidInputError(f"chunk = {chunk} must be >= 1 case")
    if recording is not None:
        check_recordable(study)
    store = StudyStore(out_dir)
    with store.run(study.definition(), overwrite=overwrite):
        return _run_in_store(
            store, study, executor=executor, processes=processes, scheduler=scheduler, workers=workers,
            chunk=chunk, progress=progress, on_case=on_case, write_outputs=write_outputs, recording=recording,
            start=start,
        )


def _run_in_store(store: StudyStore, study: Study, *, executor, processes, scheduler, workers, chunk, progress,
                  on_case, write_outputs, recording, start) -> StudyReport:
    out_dir = store.root
    cases = list({c.case_id: c for c in study.cases()}.values())
    ids = [c.case_id for c in cases]
    done = store.done_ids()
    pending = [c for c in cases if c.case_id not in done]
    store.require_writable(len(pending))
    report = StudyReport(out_dir=Path(out_dir), total=len(cases), skipped=len(cases) - len(pending))
    # Threads for local pool workers are set from the local worker count; an external cluster's
    # workers keep their own environment.
    n_workers = 1 if executor == "inline" else (workers or processes or (os.cpu_count() or 1))
    with _interrupts_as_keyboard() as interrupts, worker_environment(n_workers):
        _compute(pending, store, report, _Run(executor, processes, scheduler, workers, chunk, progress, on_case,
                                              ids if write_outputs else None, study.name, interrupts))
    report.interrupted = report.interrupted or interrupts.received
    report.failed_stored = [c for c in ids if store.is_done(c) and not _case_ok(store.read_case(c))]
    if write_outputs:
        # The figures in two processes where the study ran on a local pool of more than one.
        _write_outputs(store, study, ids, report, recording, executor == "local" and processes != 1)
    report.wall_s = time.perf_counter() - start
    return report


def _case_ok(rows: list[dict]) -> bool:
    return all(r.get("status") == STATUS_OK for r in rows)


@dataclass(frozen=True)
class _Run:
    """How :func:`run_study` computes its pending cases (its arguments, bundled)."""

    executor: str
    processes: int | None
    scheduler: str | None
    workers: int | None
    chunk: int | None
    progress: bool
    on_case: Callable[[CaseResult], None] | None
    table_ids: list | None  # rewrite results.parquet every TABLE_REFRESH_S for these (None: never)
    name: str
    interrupts: _InterruptFlag


def _compute(pending: list[Case], store: StudyStore, report: StudyReport, run: _Run) -> None:
    """Compute and store ``pending``; Ctrl-C marks the report interrupted instead of raising."""
    bar = None
    runner = None
    cancel = False
    try:
        bar = _Progress(run.progress, report.total, report.skipped, run.name)
        if not pending:
            return
        runner = _make_executor(run.executor, run.processes, run.scheduler, run.workers, len(pending))
        report.executor = runner.description
        todo = chunk_cases(pending, runner.workers, run.chunk)
        while todo:
            lost = _drain(runner, todo, store, report, bar, run)
            # Dask reschedules a dead worker's task itself; a local pool whose process
            # died is broken and every task still in it failed: run those cases again
            # in a fresh pool, one per task so a case that kills its worker takes no
            # other case down a second time.
            if not lost or run.executor != "local" or report.retries >= LOCAL_POOL_RETRIES:
                report.lost += sum(len(c) for c in lost)
                break
            report.retries += 1
            runner.close(cancel=False)
            todo = [[c] for ch in lost for c in ch]
            runner = _make_executor(run.executor, run.processes, run.scheduler, run.workers, len(todo))
    except KeyboardInterrupt:
        report.interrupted = True
        cancel = True
    finally:
        if bar is not None:
            bar.stop()
        if runner is not None:
            runner.close(cancel)


def _drain(runner, todo, store: StudyStore, report: StudyReport, bar: _Progress, run: _Run) -> list[list[Case]]:
    """Store every result of ``todo`` as it arrives; returns the chunks lost to worker failures."""
    lost: list[list[Case]] = []
    last_table = time.monotonic()
    for chunk_, outcome in runner.results(todo, run.interrupts):
        if run.interrupts.received:
            # A KeyboardInterrupt lost in a finalizer: stop here as the exception would have.
            raise KeyboardInterrupt
        if isinstance(outcome, BaseException):
            lost.append(chunk_)
            continue
        store.write_cases(outcome)
        for result in outcome:
            report.computed.append(result.case_id)
            if not _case_ok(result.rows):
                report.failed.append(result.case_id)
            bar.advance(len(report.failed))
            if run.on_case is not None:
                run.on_case(result)
        if run.table_ids is not None and time.monotonic() - last_table > TABLE_REFRESH_S:
            store.write_tables(run.table_ids, csv=False)
            last_table = time.monotonic()
    return lost


def _write_outputs(store: StudyStore, study: Study, ids: list[str], report: StudyReport, recording,
                   plot_helper: bool) -> None:
    """results.parquet/csv, the plots and the recording of the stored cases."""
    try:
        with _interrupts_as_keyboard() as interrupts:
            report.table = store.write_tables(ids, csv=study.csv)
            if study.plots and store.writable:
                # Imported here: matplotlib costs a driver that writes no plots 0.45 s of start.
                from .plot_files import write_plots

                # A helper process from the local pool's forkserver (running: the pool or the
                # console program started it) renders half the figures.
                write_plots(report.table, study, store, helper=plot_helper)
            record_study(report.table, study, store.root, recording)
        report.interrupted = report.interrupted or interrupts.received
    except KeyboardInterrupt:
        # Every finished case is stored; the tables (atomic) may be the previous ones,
        # and the next run writes them again.
        report.interrupted = True


def default_chunk(n_cases: int, workers: int) -> int:
    """The automatic chunk size for ``n_cases`` on ``workers`` (see :func:`chunk_cases`)."""
    return max(1, min(MAX_CHUNK, n_cases // max(1, 4 * workers))) if n_cases else 1


__all__ = ["StudyReport", "chunk_cases", "default_chunk", "placement_groups", "run_study"]
