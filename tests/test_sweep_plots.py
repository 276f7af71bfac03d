"""The study's report plots (issue 13), drawn from a study folder with known rows and fields.

The rows and pressure fields are made here (not solved), so every expected value is the
input itself: the figures must show exactly these numbers, full lengths 2a = 2 a_x, a gap
where a case failed, one colour per method everywhere, and a colour range that covers the
highest pressure of the page.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.image import imread
from tcontact.viz.report import pressure_figure
from tcontact.viz.style import Y_LABEL

from tcontact.casework.cases import CaseResult, input_columns
from tcontact.results import ContactResult, PatchSummary, PressureField
from tcontact.sweep.plot_files import HELPER_FROM, write_plots
from tcontact.sweep.plots import DPI, METHOD_STYLE, figure_builders, render_pngs, study_figures
from tcontact.sweep.store import StudyStore
from tcontact.sweep.study import study_from_mapping

FAILED = ("grid", 60e3, 0.0)  # (method, load [N], shift [mm]) that did not converge


def semi_axis_x(method, load, shift):
    return 5.0 - shift + (0.5 if method == "grid" else 0.0) + load / 1e5  # largest at the first shift


def p_max(method, load, shift):
    return 800.0 + 100.0 * shift + load / 1e3 + (20.0 if method == "grid" else 0.0)


@pytest.fixture
def study_folder(tmp_path):
    study = study_from_mapping({"name": "plots", "sweep": {"method": "hertz,grid", "load": "60kN,100kN",
                                                           "shift": "-1:1:1"}})
    store = StudyStore(tmp_path)

    for case in study.cases():
        key = (case.method, case.load, round(case.shift * 1e3, 9))
        ok = key != FAILED
        a = semi_axis_x(*key)
        row = {**input_columns(case), "patch": 0, "patches": 1, "status": "ok" if ok else "not_converged",
               "p_max_MPa": p_max(*key), "semi_axis_x_mm": a, "semi_axis_y_mm": 2 * a, "area_mm2": math.pi * 2 * a * a,
               "normal_force_N": case.load, "iterations": 20 if case.method == "grid" else None,
               "solver_wall_s": 0.1}
        fields = {}
        if case.method == "grid":
            x = np.linspace(-a, a, 21)
            y = np.linspace(-2 * a, 2 * a, 41)
            r2 = (x[None, :] / a) ** 2 + (y[:, None] / (2 * a)) ** 2
            fields = {"p0_x_mm": x, "p0_y_mm": y,
                      "p0_pressure_MPa": p_max(*key) * np.sqrt(np.clip(1 - r2, 0, None))}
        store.write_case(CaseResult(case.case_id, [row], fields))
    table = store.read_rows([c.case_id for c in study.cases()])
    return study, store, table


def test_figs_18_21_one_figure_per_load_full_lengths_and_gaps(study_folder):
    study, store, table = study_folder
    figures = study_figures(table, study, store)
    assert {"axes_pmax_60kN.png", "axes_pmax_100kN.png", "patches_grid_60kN.png", "patches_grid_100kN.png",
            "area_force.png", "diagnostics.png"} == set(figures)
    for load in (60e3, 100e3):
        fig = figures[f"axes_pmax_{load / 1e3:g}kN.png"]
        axes = fig.axes
        assert [ax.get_ylabel() for ax in axes] == ["2a, along x (rolling) [mm]", "2b, along y (lateral) [mm]",
                                                    "p_max [MPa]"]
        for ax in axes:
            assert ax.get_legend() is not None  # a legend on every panel
            assert [t.get_text() for t in ax.get_legend().get_texts()] == ["hertz", "grid"]
            for line in ax.get_lines():
                assert (line.get_color(), line.get_marker()) == METHOD_STYLE[line.get_label()]
                assert list(line.get_xdata()) == [-1.0, 0.0, 1.0]
        for method in ("hertz", "grid"):
            line = next(ln for ln in axes[0].get_lines() if ln.get_label() == method)
            expected = [2 * semi_axis_x(method, load, s) for s in (-1.0, 0.0, 1.0)]
            if (method, load, 0.0) == FAILED:
                expected[1] = math.nan  # the failed case is a gap, not bridged
            np.testing.assert_array_equal(line.get_ydata(), expected)
            pmax = next(ln for ln in axes[2].get_lines() if ln.get_label() == method)
            assert pmax.get_ydata()[0] == p_max(method, load, -1.0)
    # Diagnostics are not among the engineering plots, and vice versa.
    assert [ax.get_ylabel() for ax in figures["diagnostics.png"].axes] == ["solver iterations", "solver wall time [s]"]
    assert [ax.get_ylabel() for ax in figures["area_force.png"].axes] == ["contact area [mm²]", "normal force [N]"]
    # With two loads on one panel, the loads differ by line style, the methods by colour.
    styles = {ln.get_label(): (ln.get_color(), ln.get_linestyle()) for ln in figures["area_force.png"].axes[0].get_lines()}
    assert styles["grid, 60 kN"][0] == styles["grid, 100 kN"][0] == "black"
    assert styles["grid, 60 kN"][1] != styles["grid, 100 kN"][1]


def report_colormap() -> str:
    """The pressure colour map that tcontact.viz.report draws a patch with."""
    x = np.linspace(-1e-3, 1e-3, 5)
    p = np.outer(1 - x**2 / 1e-6, 1 - x**2 / 1e-6) * 1e9
    summary = PatchSummary(1e3, None, 1e9, 4e-6, 1e-3, 1e-3, (0.0, 0.0))
    result = ContactResult("grid", summary, PressureField(x, x, p, p > 0))
    (image,) = [im for ax in pressure_figure(result).axes for im in ax.get_images()]
    return image.get_cmap().name


def test_patch_gallery_one_scale_covering_p_max_x_right_y_down(study_folder):
    study, store, table = study_folder
    figures = study_figures(table, study, store)
    fig = figures["patches_grid_100kN.png"]
    maps = [ax for ax in fig.axes if ax.get_images()]
    assert len(maps) == 3  # every shift of the load on one page
    highest = max(p_max("grid", 100e3, s) for s in (-1.0, 0.0, 1.0))
    reference_cmap = report_colormap()
    for ax in maps:
        (image,) = ax.get_images()
        assert image.get_clim() == (0.0, pytest.approx(highest))  # one scale, covering the page's p_max
        assert image.get_cmap().name == reference_cmap
        x0, x1, y0, y1 = image.get_extent()
        assert x1 > x0 and y1 > y0  # rows in increasing y
        # One length scale: every map is shown whole, inside the largest window (the first
        # drawn, at -1 mm; imshow alone would leave the shared axes at the last, smallest one).
        a = semi_axis_x("grid", 100e3, -1.0)
        assert ax.get_xlim() == pytest.approx((-a - a / 20, a + a / 20))
        # y downwards on the page, as in every patch figure and rerun view (tcontact.viz.style).
        assert ax.get_ylim() == pytest.approx((2 * a + a / 20, -2 * a - a / 20))
    assert maps[0].get_ylabel() == Y_LABEL and "down" in Y_LABEL
    # The failed 60 kN, 0 mm case leaves its map out.
    assert len([ax for ax in figures["patches_grid_60kN.png"].axes if ax.get_images()]) == 2


def test_written_pngs_have_the_figure_size(study_folder):
    study, store, table = study_folder
    figures = study_figures(table, study, store)
    written = write_plots(table, study, store)
    assert {p.name for p in written} == set(figures)
    for path in written:
        width, height = figures[path.name].get_size_inches() * DPI
        image = imread(path)
        assert image.shape[:2] == (round(height), round(width)), path.name
        assert image[..., :3].std() > 0.05  # not a blank page


def test_a_helper_process_renders_the_same_files(study_folder, monkeypatch):
    """write_plots with a helper process (half the figures rendered there) writes the same PNG bytes."""
    study, store, table = study_folder
    alone = {p.name: p.read_bytes() for p in write_plots(table, study, store)}
    assert len(alone) >= HELPER_FROM  # so that the helper is used below
    for path in store.plots_dir.iterdir():
        path.unlink()
    from tcontact.sweep import plot_files

    rendered_here = []

    def recording(builders, names):
        rendered_here.extend(names)
        return render_pngs(builders, names)

    monkeypatch.setattr(plot_files, "render_pngs", recording)  # in this process only: the helper imports its own
    shared = {p.name: p.read_bytes() for p in write_plots(table, study, store, helper=True)}
    assert list(shared) == list(alone) and shared == alone
    # The helper rendered the second half of the figures: this process only the first.
    names = list(figure_builders(table, study, store))  # with the hertz galleries, which have no fields to draw
    assert len(names) > len(alone) and rendered_here == names[: len(names) - len(names) // 2]


def test_figures_are_written_when_no_helper_process_can_start(study_folder, monkeypatch):
    """A helper that cannot be started (OSError, e.g. a process limit) leaves every figure to this process."""
    study, store, table = study_folder
    from tcontact.sweep import plot_files

    class NoProcesses:
        def __init__(self, context):
            self.context = context

        def Pipe(self, duplex):  # noqa: N802 - multiprocessing's name
            return self.context.Pipe(duplex=duplex)

        def Process(self, **kwargs):  # noqa: N802 - multiprocessing's name
            process = self.context.Process(**kwargs)
            process.start = lambda: (_ for _ in ()).throw(OSError(11, "Resource temporarily unavailable"))
            return process

    real_context = plot_files.pool_context()
    monkeypatch.setattr(plot_files, "pool_context", lambda: NoProcesses(real_context))
    written = write_plots(table, study, store, helper=True)
    assert {p.name for p in written} == set(study_figures(table, study, store))
