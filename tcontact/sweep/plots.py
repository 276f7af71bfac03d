"""Report plots of a study against its swept parameter (matplotlib, no pyplot, PNG).

Written into ``plots/`` of the study folder by :mod:`tcontact.sweep.plot_files` (atomically, like everything there):

* ``axes_pmax[_<group>].png``: the paper's Figs. 18–21 — full axis lengths 2a (rolling
  direction x), 2b (lateral y) and p_max against the swept parameter, one figure per
  combination of the other swept values (for the paper's study: one per load);
* ``area_force.png``: contact area and normal force of the main patch, every group;
* ``patches_<method>[_<group>].png``: the paper's Figs. 8–13 — the pressure map of one
  method at every swept value on one page, one colour scale [MPa] for the page (it covers
  the highest pressure shown), x to the right, y up, equal aspect;
* ``subsurface.png`` (studies with ``[subsurface]`` / ``--subsurface``): the maximum von
  Mises stress below the main patch and its depth against the swept parameter;
* ``diagnostics.png``: solver iterations and wall time (not engineering results);
* ``creep_force.png`` / ``creep_wheelset*.png`` (studies with ``[tangential]``): the creep
  forces, :mod:`tcontact.sweep.creep_plots`.

A wheelset study (kind "wheelset") has its own figure instead, ``wheelset[_<group>].png``:
p_max, contact area, normal force and the contact point's x position (along the track)
against the wheelset's lateral displacement y, every patch of both wheels (colour per
method, marker per side; the line joins each wheel's main patch).

Each method has one colour and marker in every figure (:data:`METHOD_STYLE`); groups (e.g.
loads) differ by line style. Every panel has its legend. A case that failed (status not
ok) leaves a gap in its line. The plotted patch of a case is its main patch (the one with
the largest normal force, :func:`tcontact.sweep.comparison.main_patch_rows`). Pressure
maps use the colour map of :mod:`tcontact.viz.report` (:data:`PRESSURE_COLORMAP`).
"""

from __future__ import annotations

import functools
import io
import math
from collections.abc import Callable

import numpy as np
from matplotlib.figure import Figure

from ..viz.style import PRESSURE_COLORMAP, X_LABEL, Y_LABEL
from .comparison import main_patch_rows
from .creep_plots import creep_force_figure, wheelset_creep_figure
from .store import StudyStore

#: Builds one report figure when called; None where it has nothing to draw.
FigureBuilder = Callable[[], "Figure | None"]

#: Fixed colour and marker of each method in every study figure.
METHOD_STYLE = {
    "hertz": ("tab:blue", "o"),
    "hertz-table": ("tab:cyan", "D"),
    "strip": ("tab:red", "s"),
    "kp": ("tab:green", "^"),
    "kpec": ("tab:purple", "v"),
    "grid": ("black", "x"),
}
#: Colour and marker of a method not listed above.
OTHER_STYLE = ("tab:gray", "*")
#: Line styles of the groups (other swept values) in one panel.
GROUP_LINESTYLES = ("-", "--", ":", "-.")
#: Swept numeric parameters that can be the x axis, in order of preference: (column, label).
X_AXES = (("shift_mm", "lateral shift of the wheel [mm]"), ("rx_mm", "relative radius rx [mm]"),
          ("ry_mm", "relative radius ry [mm]"), ("load_N", "load Q [N]"))
#: Panels of the Figs. 18–21 figure: (column, axis label).
AXES_PMAX = (("axis_x_mm", "2a, along x (rolling) [mm]"), ("axis_y_mm", "2b, along y (lateral) [mm]"),
             ("p_max_MPa", "p_max [MPa]"))
AREA_FORCE = (("area_mm2", "contact area [mm²]"), ("normal_force_N", "normal force [N]"))
SUBSURFACE = (("von_mises_max_MPa", "largest von Mises stress below the patch [MPa]"),
              ("von_mises_depth_mm", "depth of that maximum [mm] (↓ into the body)"))
DIAGNOSTICS = (("iterations", "solver iterations"), ("solver_wall_s", "solver wall time [s]"))
DPI = 110
#: Swept columns of the ``[tangential]`` section (:meth:`tcontact.casework.tangential.TangentialStudy.swept`).
TANGENTIAL_AXES = ("creepage_long", "creepage_lat", "spin_per_mm", "tangential_method")


def method_style(method: str) -> tuple[str, str]:
    """(colour, marker) of ``method``."""
    return METHOD_STYLE.get(method, OTHER_STYLE)


def group_label(key: str, value) -> str:
    """Readable text of one swept value: 60 kN, rx 300 mm, S1002."""
    if key == "load_N":
        return f"{value / 1e3:g} kN"
    if key.endswith("_rad"):
        return f"{key[:-4]} {value * 1e3:g} mrad"
    if key.endswith("_mm"):
        return f"{key[:-3]} {value:g} mm"
    return str(value)


def _file_label(text: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-." else "_" for ch in text.replace(" ", ""))


class StudyPlotData:
    """The main-patch rows of a study arranged for plotting.

    Attributes:
        x_col, x_label: the swept parameter on the x axis ("" if nothing numeric is swept).
        group_keys: the other swept parameters (not the method); each combination is a group.
        rows: main-patch rows (every status) that have an x value.
    """

    def __init__(self, table, study):
        swept = study.swept()
        self.x_col, self.x_label = next(((k, lab) for k, lab in X_AXES if k in swept), ("", ""))
        # The tangential axes do not change the normal results: their cases coincide here.
        self.group_keys = [k for k in swept if k not in (self.x_col, "method", *TANGENTIAL_AXES)]
        self.rows = [r for r in main_patch_rows(table.to_pylist()) if self.x_col and r.get(self.x_col) is not None]
        self.methods = [m for m in dict.fromkeys(r["method"] for r in self.rows)]
        self.groups = list(dict.fromkeys(self.group(r) for r in self.rows))
        self.title = study.name + ("" if "load_N" in swept or len(study.loads) != 1
                                   else f", Q = {group_label('load_N', study.loads[0])}")

    def group(self, row: dict) -> tuple:
        return tuple(row.get(k) for k in self.group_keys)

    def group_text(self, group: tuple) -> str:
        return ", ".join(group_label(k, v) for k, v in zip(self.group_keys, group))

    def line(self, method: str, group: tuple, col: str) -> tuple[np.ndarray, np.ndarray]:
        """x and y of one line, sorted by x; NaN where the case failed (a gap)."""
        pts = sorted(
            (r[self.x_col], r.get(col) if r.get("status") == "ok" and r.get(col) is not None else math.nan)
            for r in self.rows
            if r["method"] == method and self.group(r) == group
        )
        xs, ys = zip(*pts) if pts else ((), ())
        return np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)


def _draw(ax, data: StudyPlotData, col: str, ylabel: str, groups, methods=None) -> None:
    """One panel: every method (colour, marker) and group (line style) of ``col``; legend."""
    for g_index, group in enumerate(groups):
        for method in methods or data.methods:
            xs, ys = data.line(method, group, col)
            if not np.isfinite(ys).any():
                continue
            color, marker = method_style(method)
            label = method if len(groups) == 1 else f"{method}, {data.group_text(group)}"
            ax.plot(xs, ys, color=color, marker=marker, ms=4, lw=1.2,
                    ls=GROUP_LINESTYLES[g_index % len(GROUP_LINESTYLES)], label=label)
    ax.set_xlabel(data.x_label)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no values", transform=ax.transAxes, ha="center")


def axes_pmax_figure(data: StudyPlotData, group: tuple) -> Figure:
    """2a, 2b and p_max against the x parameter for one group (the paper's Figs. 18–21)."""
    title = data.title
    fig = Figure(figsize=(15, 4.4), layout="constrained")
    for ax, (col, label) in zip(fig.subplots(1, 3), AXES_PMAX):
        _draw(ax, data, col, label, [group])
    fig.suptitle(title + (f", {data.group_text(group)}" if data.group_keys else ""))
    return fig


def panels_figure(data: StudyPlotData, panels, title: str = "") -> Figure:
    """One panel per (column, label) of ``panels``, every method and group in each."""
    fig = Figure(figsize=(6.5 * len(panels), 4.4), layout="constrained")
    for ax, (col, label) in zip(np.atleast_1d(fig.subplots(1, len(panels))), panels):
        _draw(ax, data, col, label, data.groups)
    fig.suptitle(data.title + title)
    return fig


def subsurface_figure(data: StudyPlotData, depths) -> Figure:
    """:data:`SUBSURFACE` against the x parameter, the depth axis downwards; the title says the
    depths sampled (the depth of a maximum is resolved to one depth step)."""
    z = np.asarray(depths if depths is not None else (), dtype=float) * 1e3
    steps = np.diff(z)
    sampled = ""
    if z.size:
        even = steps.size and np.ptp(steps) <= 1e-6 * steps.max()
        sampled = f", depths {z.min():g}–{z.max():g} mm" + (f" every {steps[0]:g} mm" if even else f" ({z.size} depths)")
    fig = panels_figure(data, SUBSURFACE, f": subsurface von Mises maximum (block samples at cell centres{sampled})")
    fig.axes[1].invert_yaxis()
    return fig


def _patch_field(fields: dict, patch: int):
    """(x [mm], y [mm], pressure [MPa]) of one stored patch with y ascending, or None."""
    key = f"p{patch}_pressure_MPa"
    if key not in fields:
        return None
    x, y, p = (np.asarray(fields[f"p{patch}_{k}"]) for k in ("x_mm", "y_mm", "pressure_MPa"))
    if y.size > 1 and y[1] < y[0]:
        y, p = y[::-1], p[::-1]
    if x.size > 1 and x[1] < x[0]:
        x, p = x[::-1], p[:, ::-1]
    return x, y, p


def _extent(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float, float]:
    """(left, right, bottom, top) [mm] of cell-centred coordinates, cells included."""
    dx = x[1] - x[0] if x.size > 1 else 0.0
    dy = y[1] - y[0] if y.size > 1 else 0.0
    return x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2


def gallery_figure(data: StudyPlotData, store: StudyStore, method: str, group: tuple) -> Figure | None:
    """Pressure maps of ``method`` at every x value of ``group`` on one page, one colour scale.

    None when no case of it has a stored field. The colour range is 0 … the highest
    pressure of the maps shown [MPa]; x (rolling direction) to the right, y (lateral) up.
    """
    rows = sorted((r for r in data.rows if r["method"] == method and data.group(r) == group),
                  key=lambda r: r[data.x_col])
    maps = [(r, _patch_field(store.read_fields(r["case_id"]), r.get("patch") or 0)) for r in rows]
    maps = [(r, f) for r, f in maps if f is not None and r.get("status") == "ok"]
    if not maps:
        return None
    vmax = max(float(f[2].max()) for _, f in maps)
    extents = [_extent(x, y) for _, (x, y, _) in maps]
    # One length scale on the page: every map inside the union of the windows (imshow alone
    # would leave the shared axes at the last image's window).
    lo_x, hi_x = min(e[0] for e in extents), max(e[1] for e in extents)
    lo_y, hi_y = min(e[2] for e in extents), max(e[3] for e in extents)
    ncols = min(len(maps), 7)
    nrows = math.ceil(len(maps) / ncols)
    aspect = min(3.0, max(0.25, (hi_y - lo_y) / (hi_x - lo_x)))
    fig = Figure(figsize=(2.3 * ncols + 1.2, nrows * (2.3 * aspect + 0.75) + 0.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False)).ravel()
    image = None
    for ax, (row, (_, _, p)), extent in zip(axes, maps, extents):
        shown = np.ma.masked_where(p <= 0.0, p)
        image = ax.imshow(shown, origin="lower", cmap=PRESSURE_COLORMAP, vmin=0.0, vmax=vmax,
                          extent=extent, interpolation="nearest")
        ax.set_title(f"{group_label(data.x_col, row[data.x_col])}\np_max {row['p_max_MPa']:.0f} MPa", fontsize=8)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_xlim(lo_x, hi_x)
        ax.set_ylim(hi_y, lo_y)  # y downwards, as in every patch figure and view (viz.style)
    for ax in axes[len(maps):]:
        ax.set_visible(False)
    for ax in axes.reshape(nrows, ncols)[-1]:
        ax.set_xlabel(X_LABEL, fontsize=8)
    for ax in axes.reshape(nrows, ncols)[:, 0]:
        ax.set_ylabel(Y_LABEL, fontsize=8)
    fig.colorbar(image, ax=list(axes[: len(maps)]), shrink=0.8, label="pressure [MPa]")
    fig.suptitle(f"{data.title}: {method} pressure" + (f", {data.group_text(group)}" if data.group_keys else ""))
    return fig


#: Panels of the wheelset figure: (column, axis label).
WHEELSET_PANELS = (("p_max_MPa", "p_max [MPa]"), ("area_mm2", "contact area [mm²]"),
                   ("normal_force_N", "normal force [N]"), ("x_contact_mm", "contact point x (along the track) [mm]"))
#: Marker of each wheel in the wheelset figure.
SIDE_MARKERS = {"right": "o", "left": "s"}
WHEELSET_X_LABEL = "lateral displacement of the wheelset y [mm]"


def _main_per_side(rows: list[dict]) -> dict:
    """(method, side, y_mm) -> the row of that wheel's patch with the largest normal force."""
    main: dict = {}
    for r in rows:
        key = (r["method"], r["side"], r["y_mm"])
        if key not in main or (r.get("normal_force_N") or 0.0) > (main[key].get("normal_force_N") or 0.0):
            main[key] = r
    return main


def wheelset_figure(rows: list[dict], title: str) -> Figure:
    """:data:`WHEELSET_PANELS` against y for every method and side of the ok rows of one group."""
    fig = Figure(figsize=(13, 8.8), layout="constrained")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    main = _main_per_side(rows)
    for ax, (col, label) in zip(fig.subplots(2, 2).ravel(), WHEELSET_PANELS):
        for method in methods:
            color, _ = method_style(method)
            for side, marker in SIDE_MARKERS.items():
                pts = [(r["y_mm"], r[col]) for r in rows
                       if r["method"] == method and r["side"] == side and r.get(col) is not None]
                if not pts:
                    continue
                ax.plot(*zip(*sorted(pts)), ls="none", marker=marker, color=color, ms=4, mfc="none")
                line = sorted((y, r[col]) for (m, sd, y), r in main.items()
                              if m == method and sd == side and r.get(col) is not None)
                ax.plot(*zip(*line), color=color, marker=marker, ms=4, lw=1.2,
                        ls="-" if side == "right" else "--", label=f"{method}, {side} wheel")
        ax.set_xlabel(WHEELSET_X_LABEL)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no values", transform=ax.transAxes, ha="center")
    fig.suptitle(title + ": both wheels (open markers: every patch; lines: each wheel's main patch)")
    return fig


def position_group_keys(positions) -> list[str]:
    """Row columns that split a wheelset study's positions into lines over y: yaw where a y
    comes with several yaws, and roll where a (y, yaw) comes with several rolls."""
    keys = []
    if len({p[0] for p in positions}) < len(positions):
        keys.append("yaw_rad")
        if len({p[:2] for p in positions}) < len(positions):
            keys.append("roll_rad")
    return keys


def wheelset_figure_builders(table, study) -> dict[str, FigureBuilder]:
    """The figures of a wheelset study, each built on call: one per combination of load, wheel and rail."""
    rows = [r for r in table.to_pylist() if r.get("status") == "ok" and r.get("side") is not None]
    keys = [k for k in ("load_N", "wheel", "rail") if k in study.swept()] + position_group_keys(study.positions)
    groups = list(dict.fromkeys(tuple(r[k] for k in keys) for r in rows))
    builders: dict[str, FigureBuilder] = {}
    for group in groups:
        text = ", ".join(group_label(k, v) for k, v in zip(keys, group))
        title = study.name + (f", {text}" if keys else f", Q = {group_label('load_N', study.loads[0])} per wheel")
        name = "wheelset" + ("_" + _file_label(text) if keys else "") + ".png"
        group_rows = [r for r in rows if tuple(r[k] for k in keys) == group]
        builders[name] = functools.partial(wheelset_figure, group_rows, title)
        if study.tangential is not None:
            builders["creep_" + name] = functools.partial(wheelset_creep_figure, group_rows, title)
    return builders


def figure_builders(table, study, store: StudyStore) -> dict[str, FigureBuilder]:
    """Every report figure of a study by file name, each built when called (None: nothing to draw).

    Listing the figures is cheap and building each one costs about a quarter of a second
    with its PNG, so a caller can divide the figures between processes
    (:mod:`tcontact.sweep.plot_files`).
    """
    if study.kind == "wheelset":
        return wheelset_figure_builders(table, study)
    builders: dict[str, FigureBuilder] = {}
    if study.tangential is not None:
        builders["creep_force.png"] = functools.partial(creep_force_figure, table, study)
    data = StudyPlotData(table, study)
    if not data.rows:
        return builders
    for group in data.groups:
        suffix = "_" + _file_label(data.group_text(group)) if data.group_keys else ""
        builders[f"axes_pmax{suffix}.png"] = functools.partial(axes_pmax_figure, data, group)
        for method in data.methods:
            builders[f"patches_{_file_label(method)}{suffix}.png"] = functools.partial(
                gallery_figure, data, store, method, group
            )
    builders["area_force.png"] = functools.partial(panels_figure, data, AREA_FORCE)
    if any(r.get("von_mises_max_MPa") is not None for r in data.rows):
        builders["subsurface.png"] = functools.partial(subsurface_figure, data, study.subsurface)
    builders["diagnostics.png"] = functools.partial(panels_figure, data, DIAGNOSTICS, ": solver diagnostics")
    return builders


def study_figures(table, study, store: StudyStore) -> dict[str, Figure]:
    """Every report figure of a study: file name -> matplotlib Figure (nothing saved)."""
    figures = {name: build() for name, build in figure_builders(table, study, store).items()}
    return {name: fig for name, fig in figures.items() if fig is not None}


def png_bytes(fig: Figure) -> bytes:
    sink = io.BytesIO()
    fig.savefig(sink, format="png", dpi=DPI)
    return sink.getvalue()


def render_pngs(builders: dict[str, FigureBuilder], names) -> dict[str, bytes]:
    """PNG bytes of the figures ``names`` of ``builders`` (:func:`figure_builders`), those with something to draw."""
    pngs = {}
    for name in names:
        fig = builders[name]()
        if fig is not None:
            pngs[name] = png_bytes(fig)
    return pngs
