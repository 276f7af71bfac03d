"""Holding a Ctrl-C back while code that would lose it runs (standard library only).

Python raises ``KeyboardInterrupt`` wherever the main thread is when SIGINT arrives. Inside
code that catches every exception — Taichi's import has bare ``except:`` clauses (its
PyTorch and Paddle probes, ``taichi/lang/util.py``; its banner, ``taichi/_lib/utils.py``) —
the exception is swallowed and the Ctrl-C lost: a study interrupted while its driver
imported Taichi ran to its end (4 of 30 interrupted ``tcontact sweep`` runs, 2026-12-25).
:func:`sigint_deferred` records a Ctrl-C during such code and hands it to the previous
handler right after.
"""

from __future__ import annotations

import contextlib
import signal
import threading


@contextlib.contextmanager
def sigint_deferred():
    """Record a Ctrl-C during the ``with`` block instead of raising it there; at its end, hand it to the previous handler.

    The previous handler then runs as the signal would have run it: Python's default raises
    ``KeyboardInterrupt`` there, SIG_IGN drops it, SIG_DFL ends the process by the signal.
    A Python-level handler runs in the main thread whichever thread the system delivered
    the signal to, so this holds with other threads running (a mask of the main thread
    would not: the signal would go to one of them). Outside the main thread (where Python
    cannot set handlers) the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if received:
            if callable(previous):
                previous(signal.SIGINT, None)
            elif previous == signal.SIG_DFL:
                signal.raise_signal(signal.SIGINT)


__all__ = ["sigint_deferred"]
