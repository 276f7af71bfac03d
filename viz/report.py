"""Report figures (matplotlib, no display needed): pressure map with contact contour, and cuts.

The figure of ``tcontact solve --png``: a title with the inputs; per contact patch one row
with the pressure map [MPa] (x rolling to the right, y lateral downwards, mm axes, the
contour of the contact set and every method's outline) and the pressure along x and
along y through each method's peak. One colour range for the whole figure, 0 to the
largest peak rounded up (:func:`tcontact.viz.style.pressure_range`), colour map and
method colours as in the recordings (:mod:`tcontact.viz.style`). Uses
:class:`matplotlib.figure.Figure` directly, so no pyplot backend or window is involved.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..files import save_figure_atomic
from ..results import ContactResult
from . import style

#: Points of a closed-form (Hertz) cut over ±1.2 semi-axes.
CUT_SAMPLES = 201


def centre_cuts(result: ContactResult, x: np.ndarray | None = None, y: np.ndarray | None = None):
    """Pressure along the lines through the peak, parallel to x and to y.

    Returns (x [mm], p(x) [MPa], y [mm], p(y) [MPa]). For a field the cuts run through the
    cell of the maximum pressure; for a closed form without a field (Hertz) the
    semi-ellipsoid p_max·√(1 − (x − x0)²/a² − (y − y0)²/b²) (Hertz 1882; Johnson, Contact
    Mechanics, 1985, ch. 4) is sampled at ``x``, ``y`` [m] (default: 201 points over ±1.2 semi-axes)
    through the centroid.
    """
    field = result.pressure
    if field is not None:
        iy, ix = np.unravel_index(np.argmax(field.pressure), field.shape)
        return field.x * 1e3, field.pressure[iy, :] / 1e6, field.y * 1e3, field.pressure[:, ix] / 1e6
    s = result.summary
    x0, y0 = (0.0 if not math.isfinite(c) else c for c in s.centroid)
    a, b = s.semi_axis_x, s.semi_axis_y
    x = np.linspace(x0 - 1.2 * a, x0 + 1.2 * a, CUT_SAMPLES) if x is None else np.asarray(x, dtype=float)
    y = np.linspace(y0 - 1.2 * b, y0 + 1.2 * b, CUT_SAMPLES) if y is None else np.asarray(y, dtype=float)
    px = s.p_max * np.sqrt(np.clip(1.0 - ((x - x0) / a) ** 2, 0.0, None))
    py = s.p_max * np.sqrt(np.clip(1.0 - ((y - y0) / b) ** 2, 0.0, None))
    return x * 1e3, px / 1e6, y * 1e3, py / 1e6


def map_result(results: Sequence[ContactResult]) -> ContactResult | None:
    """The result whose field is drawn as the map: the grid solution if any, else the first
    field, else the first closed form (Hertz) evaluated on a grid
    (:func:`tcontact.fields_export.closed_form_field`)."""
    from dataclasses import replace

    from ..fields_export import closed_form_field

    with_field = [r for r in results if r.pressure is not None]
    grid = [r for r in with_field if r.method.split("_")[0] == "grid"]
    if grid or with_field:
        return (grid or with_field)[0]
    closed = [r for r in results if r.summary.semi_axis_x > 0 and r.summary.semi_axis_y > 0]
    return replace(closed[0], pressure=closed_form_field(closed[0])) if closed else None


def _outlines(result: ContactResult) -> list[np.ndarray]:
    from .fields import ellipse_strip, outline_strips

    if result.pressure is not None:
        return outline_strips(result.pressure)
    s = result.summary
    return [ellipse_strip(result)] if s.semi_axis_x > 0 and s.semi_axis_y > 0 else []


def _draw_map(fig, ax, shown: ContactResult | None, results, pressure_range, heading: str):
    """The pressure map of ``shown`` with every result's outline; returns the image (or None)."""
    image = None
    if shown is not None:
        field = shown.pressure
        dx, dy = field.cell
        # Rows are iy: with the extent's top at y[0], y grows downwards as in the viewer.
        extent = [(field.x[0] - dx / 2) * 1e3, (field.x[-1] + dx / 2) * 1e3,
                  (field.y[-1] + dy / 2) * 1e3, (field.y[0] - dy / 2) * 1e3]
        image = ax.imshow(np.ma.masked_where(~field.contact, field.pressure / 1e6), extent=extent,
                          origin="upper", cmap=style.PRESSURE_COLORMAP, vmin=pressure_range[0] / 1e6,
                          vmax=pressure_range[1] / 1e6, interpolation="nearest")
        cbar = fig.colorbar(image, ax=ax, shrink=0.9)
        cbar.set_label(f"p [MPa] ({style.range_text(pressure_range)})")
    others = [r for r in results if shown is None or r.method != shown.method]
    for res in ([shown] if shown is not None else []) + others:
        label = "contact set" if res is shown else res.method
        color = (0.0, 0.0, 0.0) if res is shown else style.paper_color(res.method)
        for k, strip in enumerate(_outlines(res)):
            ax.plot(strip[:, 0], strip[:, 1], color=color, lw=1.6 if res is shown else 1.1,
                    ls="-" if res is shown else "--", label=label if k == 0 else None)
    if shown is None:
        ax.invert_yaxis()  # outlines only: y downwards all the same
    ax.set_aspect("equal")
    ax.set(xlabel=style.X_LABEL, ylabel=style.Y_LABEL, title=heading)
    ax.legend(loc="upper right", fontsize="small")
    return image


def report_figure(
    patches: Sequence[Sequence[ContactResult]],
    *,
    title: str,
    patch_titles: Sequence[str] | None = None,
    pressure_range: tuple[float, float] | None = None,
):
    """One row per contact patch: pressure map with outlines, cut along x, cut along y.

    Args:
        patches: for each patch, the results of every method solved (the map shows the
            grid field if present, else the first result with a field; Hertz is drawn as
            its ellipse and its closed-form cuts).
        title: the case with its inputs (the figure's title).
        patch_titles: one heading per row (default "patch k").
        pressure_range: colour range [Pa]; default 0 to the largest peak rounded up.
    """
    from matplotlib.figure import Figure

    results = [r for row in patches for r in row]
    if not results:
        raise ValueError("no results to draw")
    pressure_range = pressure_range or style.pressure_range_of(results)
    fig = Figure(figsize=(13, 0.6 + 4.0 * len(patches)), layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(patches), 3, width_ratios=[1.3, 1, 1], squeeze=False))
    for k, row in enumerate(patches):
        ax_map, ax_x, ax_y = axes[k]
        shown = map_result(row)
        closed = shown is not None and all(r.pressure is None for r in row)
        heading = (patch_titles[k] if patch_titles else f"patch {k}") + (
            f": pressure of {shown.method}" + (" (closed form)" if closed else "") if shown is not None else ": outlines")
        _draw_map(fig, ax_map, shown, row, pressure_range, heading)
        for res in row:
            xs, px, ys, py = centre_cuts(res)
            p_max = res.summary.p_max / 1e6
            label = f"{res.method} (p_max {p_max:.0f} MPa)"
            ax_x.plot(xs, px, color=style.paper_color(res.method), label=label)
            ax_y.plot(ys, py, color=style.paper_color(res.method), label=label)
        ax_x.set(xlabel=style.X_LABEL, ylabel="p [MPa]", title="along x through each method's peak")
        ax_y.set(xlabel=style.Y_LABEL.replace(", ↓ down", ""), ylabel="p [MPa]",
                 title="along y through each method's peak")
        for ax in (ax_x, ax_y):
            ax.set_ylim(0.0, pressure_range[1] / 1e6)
            ax.grid(alpha=0.3)
            ax.legend(fontsize="small")
    fig.suptitle(title)
    return fig


def pressure_figure(
    result: ContactResult,
    *,
    others: Sequence[ContactResult] = (),
    pressure_range: tuple[float, float] | None = None,
    title: str | None = None,
):
    """:func:`report_figure` of one patch: ``result`` (with a field) and ``others`` (e.g. Hertz)."""
    if result.pressure is None:
        raise ValueError(f"result of method {result.method!r} has no pressure field to plot")
    return report_figure([[result, *others]], title=title or f"pressure, {result.method}",
                         patch_titles=[result.method], pressure_range=pressure_range)


def save_figure(fig, path, *, dpi: int = 120) -> Path:
    """Write a figure (PNG, or any format matplotlib infers from ``path``); returns the path."""
    return save_figure_atomic(fig, path, dpi=dpi)  # whole or not at all (tcontact.files)


def save_pressure_plot(result: ContactResult, path, *, others: Sequence[ContactResult] = (), dpi: int = 120,
                       title: str | None = None) -> Path:
    """Write :func:`pressure_figure` as a PNG (or any format matplotlib infers from ``path``)."""
    return save_figure(pressure_figure(result, others=others, title=title), path, dpi=dpi)
