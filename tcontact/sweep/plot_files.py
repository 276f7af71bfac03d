"""Writing a study's report figures into ``plots/``, in two processes where the machine has the cores.

Building and rendering one figure (:mod:`tcontact.sweep.plots`) takes about a quarter of a
second of one core (matplotlib's constrained layout, text and the Agg raster at
:data:`tcontact.sweep.plots.DPI`), so the ten figures of a 210-case wheelset study took
2.8 s after its 1.3 s of cases. With ``helper=True`` a second process (from the local
pool's forkserver, :func:`tcontact.local_pool.pool_context`, which has the study's modules
imported already: it adds matplotlib, 0.2 s) renders the second half of the figures while
this process renders the first; this process then writes every file (the study folder has
one writer). The PNG files are the same bytes either way (``tests/test_sweep_plots.py``). A
helper that fails or dies leaves its figures to this process, which renders them itself
(raising there what the helper met).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path

from ..files import atomic_write_bytes
from ..halfspace.transforms import available_cores
from ..local_pool import pool_context, processes_starting
from .plots import figure_builders, render_pngs
from .store import StudyStore

#: Fewest figures for which a helper process is started (its start costs about one figure).
HELPER_FROM = 4


def write_plots(table, study, store: StudyStore, helper: bool = False) -> list[Path]:
    """Write every figure of :func:`tcontact.sweep.plots.figure_builders` into ``store.plots_dir``.

    ``helper``: render half of them in a second process when there are at least
    :data:`HELPER_FROM` and this process may run on more than one core. Returns the files
    written, in the order of the figures.
    """
    builders = figure_builders(table, study, store)
    names = list(builders)
    theirs = names[len(names) // 2:] if helper and available_cores() > 1 and len(names) >= HELPER_FROM else []
    with _helper_process(table, study, store.root, theirs) as helper_pngs:
        pngs = render_pngs(builders, names[: len(names) - len(theirs)])
        received = helper_pngs()
    pngs.update(received if received is not None else render_pngs(builders, theirs))
    written = []
    for name in names:
        if name in pngs:
            written.append(atomic_write_bytes(store.plots_dir / name, pngs[name]))
    return written


@contextlib.contextmanager
def _helper_process(table, study, root: Path, names: list[str]) -> Iterator[Callable[[], dict | None]]:
    """A process rendering ``names``; yields a call that waits for its PNGs (None: it failed or died)."""
    if not names:
        yield dict
        return
    context = pool_context()
    receiver, sender = context.Pipe(duplex=False)
    process = context.Process(target=_render_and_send, args=(sender, table, study, str(root), names), daemon=True)
    try:
        with processes_starting():  # Ctrl-C reaches this process, which stops the helper
            process.start()
    except OSError:  # no process to be had (a limit of the machine): this process renders them all
        receiver.close()
        yield lambda: None
        return
    finally:
        sender.close()

    def result() -> dict | None:
        try:
            return receiver.recv()
        except EOFError:  # the helper died before it sent anything
            return None

    try:
        yield result
    finally:
        if process.is_alive():
            process.terminate()
        process.join()
        receiver.close()


def _render_and_send(sender, table, study, root: str, names: list[str]) -> None:
    """The helper's work: the PNGs of ``names``, or None if rendering raised (this process renders them again)."""
    try:
        pngs = render_pngs(figure_builders(table, study, StudyStore(root)), names)
    except Exception:  # noqa: BLE001 - the driver renders these itself and raises what it meets
        pngs = None
    sender.send(pngs)
    sender.close()


__all__ = ["HELPER_FROM", "write_plots"]
