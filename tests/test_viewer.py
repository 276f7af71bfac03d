"""A real rerun viewer opens a tcontact recording and draws the patch in the pressure view.

Headless viewer (``rerun.experimental.ViewerClient.spawn(headless=True)``) on any Vulkan
driver — in CI Mesa's software rasterizer (Debian package ``mesa-vulkan-drivers``, which
``.ci/run`` installs). Without a Vulkan driver the test skips and says why.

The screenshot of the pressure view is checked against the physics, not a stored image:
the coloured pixels form the patch, their bounding box has the patch's aspect ratio
a_x / a_y, and the share of them hotter than a colormap level matches the share of the
patch area where p exceeds that level (for a Hertz-like field, 1 − (p_level / p_max)²).
"""

from __future__ import annotations

import glob
import io
import os
import socket
import time
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from tcontact.viz import entities as ent
from tcontact.viz.recording import rerun_executable

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid, viz
from tcontact.normal.methods import NormalProblem, solve

pytestmark = pytest.mark.viewer

ICD_DIRS = ("/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d")
HOT_LEVEL = 0.45  # colormap position (of PRESSURE_RANGE_PA) that counts as hot
SCREENSHOT_SIZE = 480  # px, longest side: enough to measure the patch, cheap to analyse


def vulkan_driver() -> str | None:
    """A Vulkan ICD manifest on this machine, or None."""
    for var in ("VK_ICD_FILENAMES", "VK_DRIVER_FILES"):
        if os.environ.get(var):
            return os.environ[var]
    for folder in ICD_DIRS:
        found = sorted(glob.glob(f"{folder}/*.json"))
        if found:
            return found[0]
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def turbo_lut() -> np.ndarray:
    from matplotlib import colormaps

    return colormaps[ent.PRESSURE_COLORMAP](np.linspace(0.0, 1.0, 256))[:, :3] * 255.0


def colormap_positions(rgb: np.ndarray, tolerance: float = 40.0) -> np.ndarray:
    """Position in [0, 1] of each pixel on the colormap, NaN where it is no colormap colour."""
    from scipy.spatial import cKDTree

    distance, nearest = cKDTree(turbo_lut()).query(rgb.reshape(-1, 3).astype(np.float64))
    return np.where(distance < tolerance, nearest / 255.0, np.nan).reshape(rgb.shape[:2])


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    rr.set_strict_mode(True)
    gap = QuadraticGap(0.46, 0.30)
    e_star = combined_modulus(STEEL, STEEL)
    grid = solve_grid(gap, e_star, load=100e3, settings=GridSettings(cells=128))
    hertz = solve(NormalProblem(gap=gap, e_star=e_star, load=100e3, curvatures=gap.curvatures), "hertz")
    path = tmp_path_factory.mktemp("viewer") / "patch.rrd"
    rec = rr.RecordingStream("tcontact-viewer-test")
    rec.save(path)
    viz.log_contact(grid, rec)
    viz.log_contact(hertz, rec)
    rec.send_blueprint(viz.default_blueprint(["grid"], outline_methods=["hertz"], mask="grid"))
    rec.flush()
    rec.disconnect()
    rr.set_strict_mode(False)
    return path, grid


@pytest.fixture(scope="module")
def viewer():
    """One headless viewer for the module (skips without a Vulkan driver); quit afterwards."""
    from rerun.experimental import ViewerClient

    if vulkan_driver() is None:
        pytest.skip(
            "no Vulkan driver found (looked in " + ", ".join(ICD_DIRS) + "): install Mesa's software "
            "driver, e.g. `apt-get install mesa-vulkan-drivers`, to run the viewer tests"
        )
    client = ViewerClient.spawn(
        headless=True, port=free_port(), hide_welcome_screen=True, executable_path=rerun_executable()
    )
    try:
        yield client
    finally:
        client.quit()


def screenshot_view(viewer, path: Path, view_name: str, timeout: float = 20.0) -> np.ndarray:
    """Open ``path`` in the viewer; RGB screenshot of the named view once it is stable."""
    from PIL import Image

    viewer.open(str(path.resolve()))
    deadline = time.monotonic() + timeout
    view_id = None
    views: dict = {}
    while view_id is None and time.monotonic() < deadline:
        views = {v.name: v.view_id for v in viewer.get_state().views}
        view_id = views.get(view_name)
        if view_id is None:
            time.sleep(0.2)
    assert view_id is not None, f"no view named {view_name!r}; views: {sorted(views)}"
    try:
        viewer.set_time(play_state="paused")
    except ConnectionError:
        pass  # a recording of static data only has no timeline to pause
    previous = None
    # Chunks load lazily: wait until two screenshots agree.
    while time.monotonic() < deadline:
        png = viewer.take_screenshot(view_id, max_size=SCREENSHOT_SIZE)
        if png == previous:
            break
        previous = png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_patch_is_drawn_in_the_pressure_view(viewer, recording):
    path, grid = recording
    start = time.monotonic()
    rgb = screenshot_view(viewer, path, viz.pressure_view_name("grid"))
    elapsed = time.monotonic() - start
    positions = colormap_positions(rgb)
    lo, hi = ent.PRESSURE_RANGE_PA
    drawn = positions > 0.05  # inside the patch (zero pressure is drawn as no data)
    share = drawn.mean()
    assert 0.05 < share < 0.9, f"patch covers {share:.1%} of the view"

    rows, cols = np.nonzero(drawn)
    # Bounding box of the coloured pixels (ignore a few stray anti-aliased ones).
    r0, r1 = np.percentile(rows, [0.2, 99.8])
    c0, c1 = np.percentile(cols, [0.2, 99.8])
    aspect = (c1 - c0) / (r1 - r0)
    s = grid.summary
    assert aspect == pytest.approx(s.semi_axis_x / s.semi_axis_y, rel=0.06)

    hot = positions > HOT_LEVEL
    p_level = lo + HOT_LEVEL * (hi - lo)
    expected = 1.0 - (p_level / s.p_max) ** 2  # area share where p > p_level, Hertz-like field
    drawn_level = lo + 0.05 * (hi - lo)
    expected /= 1.0 - (drawn_level / s.p_max) ** 2
    print(
        f"viewer: {elapsed:.1f} s, patch {share:.1%} of the view, aspect {aspect:.3f}, "
        f"hot share {hot.sum() / drawn.sum():.3f} (expected {expected:.3f})"
    )
    assert hot.sum() / drawn.sum() == pytest.approx(expected, abs=0.06)
    assert elapsed < 30.0


def test_solve_streams_to_a_running_viewer(viewer, rerun_strict):
    """``tcontact solve --connect URL`` lands in the viewer: entities, live iterations, blueprint."""
    from tcontact.cli import main

    status = main(
        ["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--cells", "64", "--method", "grid,hertz",
         "--json", "--connect", viewer.url]
    )
    assert status == 0
    deadline = time.monotonic() + 10.0
    store_id = None
    while store_id is None and time.monotonic() < deadline:
        ids = [r.store_id for r in viewer.get_state().recordings if ":tcontact:" in r.store_id]
        store_id = ids[0] if ids else None
        time.sleep(0.2)
    assert store_id is not None, "the streamed recording never reached the viewer"
    schema = viewer.get_recording_schema(store_id, paths_only=True)
    paths = {e.entity_path for e in schema.entities}
    assert {"/contact/grid/pressure", "/contact/hertz/outline", "/convergence/log10_change/grid"} <= paths
    (iteration,) = [t for t in schema.timelines if t.name == "iteration"]
    assert iteration.start == 1 and iteration.end >= 2
