"""Log one final contact result: its pressure patch, 3-D surface and convergence.

Sits above :mod:`.fields` (patches, surfaces) and :mod:`.series` (convergence), which
both stay free of each other.
"""

from __future__ import annotations

import rerun as rr

from ..results import ContactResult
from .fields import log_patch, log_surface
from .series import log_convergence
from .stream import resolve


def log_contact(
    result: ContactResult,
    recording: rr.RecordingStream | None = None,
    *,
    name: str | None = None,
    gap=None,
    pressure_range: tuple[float, float] | None = None,
) -> None:
    """Log a final result: :func:`log_patch`, :func:`log_surface` and, if any, its convergence."""
    rec = resolve(recording)
    if rec is None:
        return
    log_patch(result, rec, name=name, pressure_range=pressure_range)
    log_surface(result, rec, name=name, gap=gap, pressure_range=pressure_range)
    if result.convergence is not None:
        log_convergence(result.convergence, rec, name=name or result.method)
