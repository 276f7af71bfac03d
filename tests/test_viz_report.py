"""Report plots (tcontact.viz.report): cuts through the peak and a PNG without a display."""

from __future__ import annotations

import numpy as np
import pytest
from tcontact.viz.report import centre_cuts, save_pressure_plot

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid
from tcontact.normal.methods import NormalProblem, solve

GAP = QuadraticGap(0.46, 0.30)
E_STAR = combined_modulus(STEEL, STEEL)


@pytest.fixture(scope="module")
def results():
    grid = solve_grid(GAP, E_STAR, load=100e3, settings=GridSettings(cells=96))
    hertz = solve(NormalProblem(gap=GAP, e_star=E_STAR, load=100e3, curvatures=GAP.curvatures), "hertz")
    return grid, hertz


def test_cuts_pass_through_the_peak_and_follow_hertz(results):
    grid, hertz = results
    xg, pxg, yg, pyg = centre_cuts(grid)
    assert pxg.max() == pytest.approx(grid.summary.p_max / 1e6) and pyg.max() == pxg.max()
    # The grid cut agrees with the Hertz semi-ellipse sampled at the same cell centres.
    xh, pxh, yh, pyh = centre_cuts(hertz, x=xg * 1e-3, y=yg * 1e-3)
    np.testing.assert_allclose(xh, xg, rtol=1e-12)
    inside = pxh > 0.2 * pxh.max()
    assert np.max(np.abs(pxg[inside] - pxh[inside])) < 0.03 * hertz.summary.p_max / 1e6
    assert pyh.max() == pytest.approx(hertz.summary.p_max / 1e6, rel=1e-3)


def test_png_is_written_without_a_display(tmp_path, results, monkeypatch):
    from PIL import Image

    monkeypatch.delenv("DISPLAY", raising=False)
    grid, hertz = results
    path = save_pressure_plot(grid, tmp_path / "plots" / "pressure.png", others=[hertz], dpi=60)
    rgb = np.asarray(Image.open(path).convert("RGB"))
    assert rgb.shape[1] > rgb.shape[0] > 100
    # The map holds colormap colours (saturated), not only the white page and black lines.
    spread = rgb.max(axis=2).astype(int) - rgb.min(axis=2)
    assert (spread > 100).mean() > 0.02
    with pytest.raises(ValueError, match="no pressure field"):
        save_pressure_plot(hertz, tmp_path / "h.png")


def test_report_figure_has_map_cuts_legends_and_a_range_covering_every_peak(results):
    from tcontact.viz import style
    from tcontact.viz.report import report_figure

    grid, hertz = results
    problem = NormalProblem(gap=GAP, e_star=E_STAR, load=100e3, curvatures=GAP.curvatures)
    strip = solve(problem, "strip")
    fig = report_figure([[hertz, strip, grid]], title="r_x = 460 mm, r_y = 300 mm, Q = 100 kN")
    ax_map, ax_x, ax_y, colorbar = fig.axes
    (image,) = ax_map.get_images()
    vmin, vmax = image.get_clim()
    peaks = [r.summary.p_max / 1e6 for r in (hertz, strip, grid)]
    # The colour range starts at 0 and covers every method's peak, with at most 10 % headroom.
    assert vmin == 0.0 and max(peaks) <= vmax <= 1.1 * max(peaks)
    assert image.get_cmap().name == style.PRESSURE_COLORMAP
    # The map is the grid field (preferred), in mm, y downwards (the viewer's orientation).
    assert image.get_array().max() == pytest.approx(grid.summary.p_max / 1e6)
    assert ax_map.get_xlabel() == style.X_LABEL and ax_map.get_ylabel() == style.Y_LABEL
    y0, y1 = ax_map.get_ylim()
    assert y0 > y1, "y must grow downwards"
    left, right, bottom, top = image.get_extent()
    assert right - left == pytest.approx(np.ptp(grid.pressure.x) * 1e3 + grid.pressure.cell[0] * 1e3)
    assert {t.get_text() for t in ax_map.get_legend().get_texts()} == {"contact set", "hertz", "strip"}
    for ax in (ax_x, ax_y):
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert [lab.split()[0] for lab in labels] == ["hertz", "strip", "grid"]
        assert ax.get_ylim()[1] == pytest.approx(vmax)
    assert "p [MPa]" in colorbar.get_ylabel()
    assert fig._suptitle.get_text().startswith("r_x = 460 mm")


def test_solve_png_and_fields_from_the_command_line(tmp_path, capsys):
    import json

    from PIL import Image

    from tcontact.cli import main

    png, npz, csv = tmp_path / "case.png", tmp_path / "f.npz", tmp_path / "f.csv"
    args = ["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "grid,hertz", "--cells", "48",
            "--json", "--png", str(png), "--fields", str(npz)]
    assert main(args) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert main(args[:-1] + [str(csv)]) == 0
    with Image.open(png) as im:
        assert im.size == (1560, 552)  # 13 × 4.6 in at 120 dpi: one patch row
    data = np.load(npz)
    assert list(data["labels"]) == ["grid", "hertz"]
    for label, row in zip(("grid", "hertz"), rows):
        x, y, p = data[f"{label}_x_mm"], data[f"{label}_y_mm"], data[f"{label}_pressure_MPa"]
        assert p.shape == (y.size, x.size)
        # The field carries the load: Σ p dA = Q (1 % for the closed form sampled on 48 cells).
        force = p.sum() * 1e6 * np.diff(x).mean() * np.diff(y).mean() * 1e-6
        assert force == pytest.approx(100e3, rel=1e-6 if label == "grid" else 0.01)
        assert p.max() == pytest.approx(row["p_max_MPa"], rel=1e-9 if label == "grid" else 0.01)
    assert str(data["hertz_source"]) == "closed form" and str(data["grid_source"]) == "field"
    lines = csv.read_text().splitlines()
    assert lines[0] == "label,method,x_mm,y_mm,pressure_MPa"
    assert len(lines) == 1 + 2 * data["grid_pressure_MPa"].size  # Hertz on the grid's cells
    assert main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--fields", str(tmp_path / "f.txt")]) == 3
    assert "must end in .npz or .csv" in capsys.readouterr().err


def test_a_closed_form_alone_is_drawn_as_its_pressure_map(results):
    from tcontact.viz.report import report_figure

    _, hertz = results
    fig = report_figure([[hertz]], title="Hertz only")
    (image,) = fig.axes[0].get_images()
    # The semi-ellipsoid sampled on 101 × 101 points peaks within 0.1 % of p_max (a point sits
    # on the centre), and its contact set has the ellipse's area π a b within 3 %.
    s = hertz.summary
    assert image.get_array().max() == pytest.approx(s.p_max / 1e6, rel=1e-3)
    x0, x1, y1, y0 = image.get_extent()
    cell = (x1 - x0) / image.get_array().shape[1] * (y1 - y0) / image.get_array().shape[0]
    area = (~image.get_array().mask).sum() * cell
    assert area == pytest.approx(np.pi * s.semi_axis_x * s.semi_axis_y * 1e6, rel=0.03)


@pytest.mark.parametrize("p_max_mpa", [0.9, 99.0, 1212.5, 1300.0, 5106.3, 6630.0])
def test_pressure_ceiling_covers_the_peak_with_two_significant_digits(p_max_mpa):
    from tcontact.viz.style import pressure_ceiling

    top = pressure_ceiling(p_max_mpa * 1e6) / 1e6
    assert p_max_mpa <= top <= 1.1 * p_max_mpa + 1e-9
    mantissa = top / 10 ** np.floor(np.log10(top))
    assert round(mantissa * 10) == pytest.approx(mantissa * 10, abs=1e-9)
