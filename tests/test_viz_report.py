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
