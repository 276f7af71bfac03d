"""A real rerun viewer opens tcontact recordings and draws what their blueprints promise.

Headless viewer (``rerun.experimental.ViewerClient.spawn(headless=True)``) on any Vulkan
driver — in CI Mesa's software rasterizer (Debian package ``mesa-vulkan-drivers``, which
``.ci/run`` installs). Without a Vulkan driver the test skips and says why.

The screenshot of the pressure view is checked against the physics, not a stored image:
the coloured pixels form the patch, their bounding box has the patch's aspect ratio
a_x / a_y, and the share of them hotter than a colormap level matches the share of the
patch area where p exceeds that level (for a Hertz-like field, 1 − (p_level / p_max)²).
The study recording (tests/study_case.py) and a wheel/rail ``tcontact solve --rrd`` open
with their blueprint's views, tab by tab; every view's own screenshot (its rectangle)
must show content other than its background, the plots every method's colour, and the
patch view of the failed case nothing at all (a gap, not the previous case).
"""

from __future__ import annotations

import copy
import glob
import io
import os
import socket
import time
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from study_case import FAILED, METHODS, study_recording
from tcontact.viz import entities as ent
from tcontact.viz import style
from tcontact.viz.recording import rerun_executable

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid, viz
from tcontact.normal.methods import NormalProblem, solve

pytestmark = pytest.mark.viewer

ICD_DIRS = ("/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/local/share/vulkan/icd.d")
HOT_LEVEL = 0.45  # colormap position (of the view's colour range) that counts as hot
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
    # The default colour range of each image is fitted to its own result.
    colours = style.pressure_range_of([grid])
    rec.send_blueprint(viz.default_blueprint(["grid"], outline_methods=["hertz"], mask="grid", pressure_range=colours))
    rec.flush()
    rec.disconnect()
    rr.set_strict_mode(False)
    return path, grid, colours


#: Logical size of the headless viewer's window: software rendering costs grow with it
#: (about 1.3 s per screenshot at rerun's default 1920 × 1080, half that here).
WINDOW_SIZE = "960x600"


@pytest.fixture(scope="module")
def viewer(tmp_path_factory):
    """One headless viewer for the module (skips without a Vulkan driver); quit afterwards."""
    from rerun.experimental import ViewerClient

    if vulkan_driver() is None:
        pytest.skip(
            "no Vulkan driver found (looked in " + ", ".join(ICD_DIRS) + "): install Mesa's software "
            "driver, e.g. `apt-get install mesa-vulkan-drivers`, to run the viewer tests"
        )
    # ViewerClient.spawn passes no window size: a wrapper adds rerun's --window-size (exec:
    # the wrapper becomes the viewer process, so quitting it leaves nothing behind).
    wrapper = tmp_path_factory.mktemp("rerun") / "rerun"
    wrapper.write_text(f'#!/bin/sh\nexec "{rerun_executable()}" "$@" --window-size {WINDOW_SIZE}\n')
    wrapper.chmod(0o755)
    client = ViewerClient.spawn(headless=True, port=free_port(), hide_welcome_screen=True, executable_path=str(wrapper))
    try:
        yield client
    finally:
        client.quit()


def try_screenshot(viewer, view_id: str) -> bytes | None:
    """PNG of a view, or None while the viewer says the view is not there (yet): a view id
    can vanish for a moment while the viewer swaps in a recording's blueprint (seen once
    under load: "View not found")."""
    try:
        return viewer.take_screenshot(view_id, max_size=SCREENSHOT_SIZE)
    except Exception as exc:  # the client's error type is not public; the message is
        if "not found" not in str(exc).lower():
            raise
        time.sleep(0.2)
        return None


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
        png = try_screenshot(viewer, view_id)
        if png is not None and png == previous:
            break
        previous = png
    assert previous is not None, f"view {view_id} could not be captured within {timeout} s"
    return np.asarray(Image.open(io.BytesIO(previous)).convert("RGB"))


def components(mask: np.ndarray) -> list[np.ndarray]:
    """Connected regions of ``mask``, largest first (each a boolean mask)."""
    from scipy import ndimage

    labels, n = ndimage.label(mask)
    sizes = ndimage.sum(mask, labels, index=np.arange(1, n + 1))
    return [labels == (k + 1) for k in np.argsort(sizes)[::-1]]


def test_patch_is_drawn_in_the_pressure_view(viewer, recording):
    path, grid, (lo, hi) = recording
    start = time.monotonic()
    rgb = screenshot_view(viewer, path, viz.pressure_view_name("grid", (lo, hi)))
    elapsed = time.monotonic() - start
    positions = colormap_positions(rgb)
    coloured = positions > 0.05  # zero pressure is drawn as no data
    # The largest coloured region is the patch; right of it stands the colour bar (its
    # middle tick label may cut it in two).
    patch = components(coloured)[0]
    bar = coloured & (np.arange(rgb.shape[1])[None, :] > np.nonzero(patch)[1].max())
    bar_rows, bar_cols = np.nonzero(bar)
    assert bar.sum() > 100, "no colour bar right of the patch"
    assert np.ptp(bar_rows) > 3 * np.ptp(bar_cols), "the colour bar is tall and narrow"
    top = np.nanmean(np.where(bar, positions, np.nan)[bar_rows.min() : bar_rows.min() + 3])
    bottom = np.nanmean(np.where(bar, positions, np.nan)[bar_rows.max() - 2 : bar_rows.max() + 1])
    assert top > 0.9 and bottom < 0.15, f"colour bar runs {bottom:.2f} (bottom) to {top:.2f} (top) of the map"
    drawn = patch
    share = drawn.sum() / drawn.size  # reported only: the checks are the shape and the field below

    rows, cols = np.nonzero(drawn)
    # Bounding box of the coloured pixels (ignore a few stray anti-aliased ones).
    r0, r1 = np.percentile(rows, [0.2, 99.8])
    c0, c1 = np.percentile(cols, [0.2, 99.8])
    aspect = (c1 - c0) / (r1 - r0)
    s = grid.summary
    assert aspect == pytest.approx(s.semi_axis_x / s.semi_axis_y, rel=0.06)

    hot = (positions > HOT_LEVEL) & drawn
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


# ------------------------------------------------------------------ blueprints, tab by tab


def open_and_wait(viewer, path: Path, expected_views: int, timeout: float = 20.0) -> dict[str, str]:
    """Open ``path``; view name → id once the blueprint's views are there."""
    viewer.open(str(path.resolve()))
    deadline = time.monotonic() + timeout
    views: dict[str, str] = {}
    while time.monotonic() < deadline:
        views = {v.name: v.view_id for v in viewer.get_state().views}
        if len(views) >= expected_views:
            break
        time.sleep(0.2)
    return views


def tabs_of(blueprint: dict, names_by_id: dict[str, str]) -> tuple[str | None, dict[str, tuple[str, set[str]]]]:
    """(key of the Tabs container, tab name → (its key, ids of the views inside it)) of a viewer blueprint."""
    containers = {k: v["ContainerBlueprint"] for k, v in blueprint.items() if "ContainerBlueprint" in v}

    def views_under(key: str) -> set[str]:
        key = "/" + key.lstrip("/")
        if key.startswith("/view/"):
            return {key.removeprefix("/view/")}
        contents = containers[key].get("contents") or []
        contents = [contents] if isinstance(contents, str) else contents
        return set().union(*(views_under(c) for c in contents)) if contents else set()

    def name(key: str) -> str:
        if key in containers:
            return containers[key].get("display_name", key)
        return names_by_id.get(key.removeprefix("/view/"), key)

    tabs = [k for k, c in containers.items() if c.get("container_kind") == "Tabs"]
    if not tabs:
        return None, {"": ("", set().union(set(), *(views_under(k) for k in containers)))}
    contents = containers[tabs[0]]["contents"]
    contents = [contents] if isinstance(contents, str) else contents
    return tabs[0], {name(c): (c, views_under(c)) for c in contents}


def stable_screenshot(viewer, view_id: str, timeout: float = 15.0) -> np.ndarray:
    from PIL import Image

    deadline = time.monotonic() + timeout
    previous = None
    while time.monotonic() < deadline:
        png = try_screenshot(viewer, view_id)
        if png is not None and png == previous:
            break
        previous = png
    assert previous is not None, f"view {view_id} could not be captured within {timeout} s"
    return np.asarray(Image.open(io.BytesIO(previous)).convert("RGB"))


def content_share(rgb: np.ndarray, threshold: float = 40.0) -> float:
    """Share of pixels that differ from the view's background (its most common colour)."""
    flat = rgb.reshape(-1, 3).astype(np.int32)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    return float((np.abs(flat - background).sum(axis=1) > threshold).mean())


def colour_columns(rgb: np.ndarray, colour, min_cosine: float = 0.98) -> np.ndarray:
    """Columns of the pixels drawn in ``colour`` over the background (anti-aliased lines blend
    into it, so the direction of pixel − background must match colour − background)."""
    background = np.median(rgb.reshape(-1, 3), axis=0)
    d = rgb.astype(np.float64) - background
    target = np.asarray(colour, dtype=np.float64) - background
    norm = np.linalg.norm(d, axis=2)
    cosine = (d @ target) / (np.maximum(norm, 1e-9) * np.linalg.norm(target))
    return np.nonzero((norm > 60.0) & (cosine > min_cosine))[1]


def screenshots_by_tab(viewer, names_by_id: dict[str, str]) -> dict[str, dict[str, np.ndarray]]:
    """Make each tab active in turn; tab → view name → screenshot of that view."""
    blueprint = viewer.get_blueprint().blueprint
    tabs_key, tabs = tabs_of(blueprint, names_by_id)
    shots: dict[str, dict[str, np.ndarray]] = {}
    for tab, (key, view_ids) in tabs.items():
        if tabs_key is not None:
            changed = copy.deepcopy(blueprint)
            changed[tabs_key]["ContainerBlueprint"]["active_tab"] = key
            viewer.set_blueprint(changed, of="recording")
            time.sleep(0.2)
        shots[tab] = {names_by_id[v]: stable_screenshot(viewer, v) for v in view_ids if v in names_by_id}
    return shots


def test_study_recording_opens_with_its_tabs_and_every_view_draws(viewer, tmp_path_factory):
    path, table, _ = study_recording(tmp_path_factory.mktemp("study"))
    views = open_and_wait(viewer, path, expected_views=10)
    names_by_id = {v: k for k, v in views.items()}
    # Cursor at the failed case's shift: its patch view must be empty.
    viewer.set_time("shift_mm", duration=FAILED["shift_mm"], play_state="paused")
    shots = screenshots_by_tab(viewer, names_by_id)
    assert set(shots) == {"p_max", "2a, 2b", "area", "normal force", "patches", "about"}
    assert len(shots["2a, 2b"]) == 2 and all(len(shots[t]) == 1 for t in ("p_max", "area", "normal force"))
    failed_view = f"{FAILED['method']} {FAILED['load_N'] / 1e3:g}kN"
    shares = {(tab, name): content_share(rgb) for tab, by_name in shots.items() for name, rgb in by_name.items()}
    print(shares)
    for (_, name), share in shares.items():
        assert share > 0.01 or name.startswith(failed_view + ":"), f"{name}: nothing drawn ({share:.1%})"
    for name, rgb in shots["patches"].items():
        # Pressure colours: the patch (grid) and the colour bar (every method). An empty view
        # only prints "No data available." in grey.
        coloured = float((colormap_positions(rgb) > 0.05).mean())
        print(f"{name}: {coloured:.2%} in pressure colours")
        if name.startswith(failed_view + ":"):
            assert coloured < 0.001, f"{name}: the failed case must leave the view empty, {coloured:.2%} coloured"
        else:
            assert coloured > 0.002, f"{name}: no pressure colours ({coloured:.2%})"
    (pmax,) = shots["p_max"].values()
    for method in METHODS:
        # A line across the plot, not the (white) time cursor: drawn over a third of the width.
        cols = colour_columns(pmax, style.method_color(method))
        assert cols.size and np.ptp(cols) > pmax.shape[1] / 3, f"no {method} line across the p_max plot"
    def coloured(prefix: str) -> float:
        rgb = next(rgb for name, rgb in shots["patches"].items() if name.startswith(prefix))
        return float((colormap_positions(rgb) > 0.05).mean())

    # Hertz has no field (its view: outline and colour bar); the grid view adds its pressure map.
    assert coloured("grid 60kN:") > 3 * coloured("hertz 60kN:"), "the grid patch shows no pressure map"


def test_wheel_rail_solve_recording_opens_and_every_view_draws(viewer, tmp_path, rerun_strict):
    from tcontact.cli import main

    path = tmp_path / "wheel.rrd"
    assert main(["solve", "--wheel", "s1002", "--rail", "uic60", "--shift", "3", "--load", "100kN",
                 "--method", "grid,hertz", "--cells", "48", "--json", "--rrd", str(path)]) == 0
    views = open_and_wait(viewer, path, expected_views=6)
    names = set(views)
    assert any(n.startswith("pressure grid [MPa], colours 0–") for n in names), names
    assert any(n.startswith("deformed gap [mm], height ×") for n in names), names
    assert "profiles (y, z down) [mm]" in names
    shots = screenshots_by_tab(viewer, {v: k for k, v in views.items()})
    drawn = {name: content_share(rgb) for by_name in shots.values() for name, rgb in by_name.items()}
    print(drawn)
    assert set(drawn) == names
    for name, share in drawn.items():
        assert share > 0.01, f"{name}: nothing drawn ({share:.1%})"


def test_tangential_recording_opens_with_its_tab_and_adhesion_leads(viewer, tmp_path, capsys, rerun_strict):
    """``solve --tangential both --rrd``: the tangential tab's six views draw; in the exact
    solution's adhesion/slip view the two class colours cover the printed adhesion and slip
    areas in proportion, the adhesion zone at the leading edge (right, the largest x)."""
    import json

    from tcontact.cli import main

    path = tmp_path / "tangential.rrd"
    assert main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz", "--creepage", "1e-3,0",
                 "--spin", "1e-5/mm", "--friction", "0.3", "--tangential", "both", "--json", "--rrd", str(path)]) == 0
    exact = next(r for r in map(json.loads, capsys.readouterr().out.splitlines()) if r["tangential_method"] == "exact")
    viewer.open(str(path.resolve()))
    # The viewer keeps the active blueprint of an application id ("tcontact") across its
    # recordings: the wheel/rail recording opened before would keep its layout. Reset to
    # this recording's default blueprint until its views are there.
    deadline = time.monotonic() + 30.0
    views: dict[str, str] = {}
    while "adhesion/slip hertz exact" not in views and time.monotonic() < deadline:
        viewer.run_command("recording.reset_blueprint_to_default")
        time.sleep(0.5)
        views = {v.name: v.view_id for v in viewer.get_state().views}
    assert "adhesion/slip hertz exact" in views, sorted(views)
    shots = screenshots_by_tab(viewer, {v: k for k, v in views.items()})
    # The tab of the views named "traction …" (the helper names nested containers by their key).
    tangential = next(by_name for by_name in shots.values() if any(n.startswith("traction ") for n in by_name))
    assert len(tangential) == 6, sorted(tangential)
    for name, rgb in tangential.items():
        assert content_share(rgb) > 0.01, f"{name}: nothing drawn"
    rgb = tangential["adhesion/slip hertz exact"].astype(np.float64)
    adhesion = np.linalg.norm(rgb - style.ADHESION_COLOR, axis=2) < 30
    slip = np.linalg.norm(rgb - style.SLIP_COLOR, axis=2) < 30
    # Right of the patch stand the legend's two swatches: count only up to the adhesion zone's edge.
    right = np.nonzero(components(adhesion)[0])[1].max()
    adhesion[:, right + 2:] = slip[:, right + 2:] = False
    share = slip.sum() / (slip.sum() + adhesion.sum())
    expected = exact["slip_area_mm2"] / (exact["slip_area_mm2"] + exact["adhesion_area_mm2"])
    print(f"tangential view: slip share {share:.3f} of the patch pixels, expected {expected:.3f}")
    assert share == pytest.approx(expected, abs=0.04)
    assert np.nonzero(adhesion)[1].mean() > np.nonzero(slip)[1].mean() + 5
