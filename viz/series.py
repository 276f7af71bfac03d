"""Time series: solver convergence on the ``iteration`` timeline, sweeps on their own timeline.

Convergence goes through ``send_columns`` with an explicit time column, so the caller's
time cursor is never touched. Paths: :mod:`tcontact.viz.entities`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import rerun as rr

from ..errors import InvalidInputError
from ..results import ContactResult, Convergence, result_record
from . import entities as ent
from .fields import log_patch
from .stream import resolve
from .style import method_color

#: log10 of a change of exactly 0 (a stationary iterate) is drawn at this value.
LOG10_FLOOR = -20.0


def log10_change(change: np.ndarray) -> np.ndarray:
    """log10 of the relative change, with 0 drawn at :data:`LOG10_FLOOR` (no log axis in rerun)."""
    c = np.asarray(change, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.log10(c)
    return np.where(c > 0, out, LOG10_FLOOR)


def _style(rec: rr.RecordingStream, series: str, name: str, method: str) -> None:
    rec.log(
        ent.convergence_path(series, name),
        rr.SeriesLines(colors=[method_color(method)], names=[name]),
        static=True,
    )


def _send(rec: rr.RecordingStream, path: str, timeline: str, steps, values) -> None:
    rr.send_columns(
        path,
        indexes=[rr.TimeColumn(timeline, sequence=np.asarray(steps, dtype=np.int64))],
        columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=np.float64)),
        recording=rec,
    )


def log_convergence(
    convergence: Convergence,
    recording: rr.RecordingStream | None = None,
    *,
    name: str = "grid",
    method: str | None = None,
) -> None:
    """Log a convergence record's histories on the ``iteration`` timeline (iteration 1, 2, …).

    Series (see :mod:`tcontact.viz.entities`): log10 of the relative change, contact cells,
    relative force error before rescaling.
    """
    rec = resolve(recording)
    if rec is None:
        return
    steps = np.arange(1, convergence.residual_history.size + 1)
    histories = {
        "log10_change": log10_change(convergence.residual_history),
        "active_cells": convergence.active_history,
        "force_error": convergence.force_error_history,
    }
    for series, values in histories.items():
        values = np.asarray(values)
        if values.size == 0:
            continue
        _style(rec, series, name, method or name)
        _send(rec, ent.convergence_path(series, name), ent.ITERATION_TIMELINE, steps[: values.size], values)


class ConvergenceLogger:
    """A ``solve_grid(callback=...)`` that streams each iteration as it happens.

    ``solve_grid(gap, e_star, load=Q, callback=ConvergenceLogger(rec))``: the solver calls
    it with (iteration, relative change, contact cells, relative force error) and never
    imports rerun. Each call sends one row per series on the ``iteration`` timeline.
    """

    def __init__(self, recording: rr.RecordingStream | None = None, *, name: str = "grid"):
        self.recording = resolve(recording)
        self.name = name
        self._styled = False

    def __call__(self, iteration: int, change: float, active: int, force_error: float) -> None:
        rec = self.recording
        if rec is None:
            return
        if not self._styled:
            for series in ent.CONVERGENCE_SERIES:
                _style(rec, series, self.name, self.name)
            self._styled = True
        values = {
            "log10_change": log10_change(np.array([change]))[0],
            "active_cells": active,
            "force_error": force_error,
        }
        for series, value in values.items():
            _send(rec, ent.convergence_path(series, self.name), ent.ITERATION_TIMELINE, [iteration], [value])


def _check_timeline(timeline: str, step) -> int:
    if not timeline or timeline in ("log_time", "log_tick", ent.ITERATION_TIMELINE):
        raise InvalidInputError(f"sweep timeline {timeline!r} must be its own name, e.g. 'shift_um'")
    if isinstance(step, bool) or not isinstance(step, (int, np.integer)):
        raise InvalidInputError(f"sweep step {step!r} on timeline {timeline!r} must be an integer (e.g. a shift in µm)")
    return int(step)


def log_sweep_case(
    results: Sequence[ContactResult],
    step: int,
    recording: rr.RecordingStream | None = None,
    *,
    timeline: str = "shift_um",
    fields: bool = True,
    pressure_range: tuple[float, float] | None = None,
) -> None:
    """Log one sweep case: each method's patch summary at ``step`` on ``timeline``.

    Quantities (railway units, see :data:`~tcontact.viz.entities.SWEEP_QUANTITIES`) go to
    ``sweep/{quantity}/{method}`` so that one plot per quantity holds every method. With
    ``fields``, each result's patch (pressure, mask, outline) is logged under
    ``sweep/contact/{method}`` at that step, so scrubbing the timeline steps through cases.

    The images need the stream's time cursor: this sets ``timeline`` = ``step`` on the
    calling thread and clears that timeline again afterwards (other timelines are kept).
    """
    rec = resolve(recording)
    if rec is None:
        return
    step = _check_timeline(timeline, step)
    for result in results:
        record = result_record(result)
        for quantity in ent.SWEEP_QUANTITIES:
            value = record.get(quantity)
            if value is None or not math.isfinite(value):
                continue
            path = ent.sweep_path(quantity, result.method)
            rec.log(path, rr.SeriesLines(colors=[method_color(result.method)], names=[result.method]), static=True)
            _send(rec, path, timeline, [step], [value])
    if fields:
        rec.set_time(timeline, sequence=step)
        try:
            for result in results:
                log_patch(result, rec, root=ent.sweep_contact_root(), pressure_range=pressure_range, static=False)
        finally:
            rec.disable_timeline(timeline)
