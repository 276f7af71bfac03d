"""Rerun recordings (tcontact.viz): round trip through an .rrd file, in rerun's strict mode.

The recording is read back with ``rerun.chunk.RrdReader`` and compared with the solver's
arrays; ``rerun rrd verify`` checks the file. A small grid (128 cells) keeps this fast.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from tcontact.viz import entities as ent
from tcontact.viz.fields import outline_strips, surface_mesh

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, solve_grid, viz
from tcontact.errors import InvalidInputError
from tcontact.normal.methods import NormalProblem, solve
from tcontact.results import ContactResult, PressureField, summarize_field

E_STAR = combined_modulus(STEEL, STEEL)
GAP = QuadraticGap(0.46, 0.30)
LOAD = 100e3
RERUN_CLI = Path(sys.executable).with_name("rerun")


# Every test here runs in rerun's strict mode (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("rerun_strict")


@pytest.fixture(scope="module")
def results():
    grid = solve_grid(GAP, E_STAR, load=LOAD, settings=GridSettings(cells=128))
    problem = NormalProblem(gap=GAP, e_star=E_STAR, load=LOAD, curvatures=GAP.curvatures)
    return grid, solve(problem, "hertz")


def record(path: Path, log) -> Path:
    """Write a recording with a stream owned by the test; ``log(rec)`` does the logging."""
    rec = rr.RecordingStream("tcontact-test")
    rec.save(path)
    log(rec)
    rec.flush()
    rec.disconnect()
    return path


def chunks(path: Path, entity: str, components=None) -> list:
    stream = rr.chunk.RrdReader(str(path)).stream().filter(content=entity, components=components)
    return [c.to_record_batch() for c in stream.to_chunks()]


def column(batches, name: str) -> list:
    out = []
    for rb in batches:
        if name in rb.schema.names:
            out += rb.column(name).to_pylist()
    return out


def test_pressure_round_trip_is_bit_exact(tmp_path, results):
    grid, hertz = results
    path = record(tmp_path / "r.rrd", lambda rec: (viz.log_contact(grid, rec), viz.log_contact(hertz, rec)))
    entities = set(rr.chunk.RrdReader(str(path)).store().schema().entity_paths())
    for expected in (
        "/contact/grid/pressure",
        "/contact/grid/mask",
        "/contact/grid/outline",
        "/contact/grid/centroid",
        "/contact/hertz/outline",
        "/surface/grid",
        "/convergence/log10_change/grid",
        "/convergence/active_cells/grid",
        "/convergence/force_error/grid",
    ):
        assert expected in entities
    # Closed forms have no field: no image, no mesh.
    assert "/contact/hertz/pressure" not in entities and "/surface/hertz" not in entities

    batches = chunks(path, "/contact/grid/pressure", ["DepthImage:buffer", "DepthImage:format"])
    rb = next(b for b in batches if "DepthImage:buffer" in b.schema.names)
    buffer = rb.column("DepthImage:buffer")[0][0].values.to_numpy(zero_copy_only=False)
    fmt = rb.column("DepthImage:format")[0][0].as_py()
    p = grid.pressure.pressure
    assert (fmt["width"], fmt["height"]) == (p.shape[1], p.shape[0])
    logged = np.frombuffer(buffer.tobytes(), dtype=np.float64).reshape(p.shape)
    assert logged.tobytes() == np.ascontiguousarray(p).tobytes()

    mask_rb = next(b for b in chunks(path, "/contact/grid/mask") if "SegmentationImage:buffer" in b.schema.names)
    mask = mask_rb.column("SegmentationImage:buffer")[0][0].values.to_numpy(zero_copy_only=False)
    assert np.array_equal(mask.reshape(p.shape).astype(bool), grid.pressure.contact)


def test_image_is_placed_in_mm(tmp_path, results):
    grid, _ = results
    path = record(tmp_path / "t.rrd", lambda rec: viz.log_patch(grid, rec))
    batches = chunks(path, "/contact/grid/pressure", ["Transform3D:translation", "Transform3D:scale"])
    (translation,) = column(batches, "Transform3D:translation")[0]
    (scale,) = column(batches, "Transform3D:scale")[0]
    f = grid.pressure
    # Pixel centre ix + ½ maps onto the cell centre x[ix] (f32 in the file: 1e-5 mm).
    ix = np.array([0, f.shape[1] // 2, f.shape[1] - 1])
    iy = np.array([0, f.shape[0] - 1])
    np.testing.assert_allclose(translation[0] + (ix + 0.5) * scale[0], f.x[ix] * 1e3, atol=1e-5)
    np.testing.assert_allclose(translation[1] + (iy + 0.5) * scale[1], f.y[iy] * 1e3, atol=1e-5)
    np.testing.assert_allclose(scale[:2], np.array(f.cell) * 1e3, rtol=1e-6)
    depth = column(chunks(path, "/contact/grid/pressure", ["DepthImage:depth_range"]), "DepthImage:depth_range")
    # The default colour range runs from 0 to the peak rounded up to two significant digits.
    lo, hi = depth[0][0]
    p_max = grid.summary.p_max
    assert lo == 0.0 and p_max <= hi <= p_max * 1.1


def test_rrd_verify_passes(tmp_path, results):
    grid, hertz = results

    def log(rec):
        viz.log_contact(grid, rec)
        viz.log_contact(hertz, rec)
        y = np.linspace(-0.03, 0.03, 61)
        viz.log_profiles({"rail": (y, y**2 / 0.6), "wheel": (y, -(y**2) / 1.0)}, rec, contact_points=[[0.0, 0.0]])
        viz.log_sweep_case([grid, hertz], 0, rec, timeline="shift_um")
        viz.log_summary(viz.summary_markdown({"load Q [kN]": 100}, [grid, hertz]), rec)
        rec.send_blueprint(
            viz.default_blueprint(
                ["grid"],
                outline_methods=["hertz"],
                profiles=True,
                sweep_timeline="shift_um",
                sweep_field_methods=["grid"],
            )
        )

    path = record(tmp_path / "v.rrd", log)
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    reader = rr.chunk.RrdReader(str(path))
    assert [b.kind for b in reader.blueprints()] == ["blueprint"]


def test_outline_encloses_the_contact_area(results):
    grid, _ = results
    strips = outline_strips(grid.pressure)
    assert len(strips) == 1  # one convex patch
    x, y = strips[0][:, 0], strips[0][:, 1]
    assert np.allclose(strips[0][0], strips[0][-1])  # closed
    shoelace = 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))  # mm²
    # The 0.5-level line cuts the corners of the stair-step cell boundary: within 2 %.
    assert shoelace == pytest.approx(grid.summary.area * 1e6, rel=0.02)
    assert x.max() - x.min() == pytest.approx(2 * grid.summary.semi_axis_x * 1e3, rel=0.03)


def test_surface_mesh_is_coarse_and_flat_in_contact(results):
    grid, _ = results
    f = grid.pressure
    positions, triangles, texcoords, exaggeration = surface_mesh(f, f.deformed_gap, vertices_per_axis=33)
    assert positions.shape == (33 * 33, 3) and triangles.shape == (2 * 32 * 32, 3)
    assert triangles.max() == positions.shape[0] - 1
    assert texcoords.min() == 0.0 and texcoords.max() == 1.0
    # Contact region (centre) lies at zero gap; the corners are open and highest.
    centre = np.argmin(np.hypot(positions[:, 0], positions[:, 1]))
    assert abs(positions[centre, 2]) < 1e-6 * exaggeration * 1e3
    assert positions[:, 2].max() > 0 and positions[0, 2] == pytest.approx(positions[:, 2].max(), rel=0.2)


def test_convergence_on_iteration_timeline(tmp_path, results):
    grid, _ = results
    conv = grid.convergence
    path = record(tmp_path / "c.rrd", lambda rec: viz.log_convergence(conv, rec))
    batches = chunks(path, "/convergence/log10_change/grid")
    assert column(batches, "iteration") == list(range(1, conv.iterations + 1))
    logged = np.array(column(batches, "Scalars:scalars")).ravel()
    np.testing.assert_array_equal(logged, np.log10(conv.residual_history))
    active = np.array(column(chunks(path, "/convergence/active_cells/grid"), "Scalars:scalars")).ravel()
    np.testing.assert_array_equal(active, conv.active_history)


def test_live_callback_streams_every_iteration(tmp_path):
    calls = []

    def log(rec):
        logger = viz.ConvergenceLogger(rec, name="grid")
        res = solve_grid(
            GAP, E_STAR, load=LOAD, settings=GridSettings(cells=48), callback=lambda *a: (calls.append(a), logger(*a))
        )
        calls.append(res)

    path = record(tmp_path / "live.rrd", log)
    res = calls.pop()
    steps = column(chunks(path, "/convergence/force_error/grid"), "iteration")
    assert steps == [c[0] for c in calls] and len(steps) >= res.convergence.iterations
    values = np.array(column(chunks(path, "/convergence/force_error/grid"), "Scalars:scalars")).ravel()
    np.testing.assert_array_equal(values, [c[3] for c in calls])


def test_sweep_series_share_one_plot_per_quantity(tmp_path):
    problem = NormalProblem(gap=GAP, e_star=E_STAR, load=LOAD, curvatures=GAP.curvatures)

    def log(rec):
        for step, load in ((50, 50e3), (100, 100e3)):
            p = NormalProblem(gap=GAP, e_star=E_STAR, load=load, curvatures=GAP.curvatures)
            viz.log_sweep_case([solve(p, "hertz"), solve(p, "hertz-table")], step, rec, timeline="load_kN")
        # The caller's own logging afterwards is not on the sweep timeline.
        rec.log("caller/after", rr.Points2D([[0, 0]]))

    path = record(tmp_path / "s.rrd", log)
    entities = set(rr.chunk.RrdReader(str(path)).store().schema().entity_paths())
    assert {"/sweep/p_max_MPa/hertz", "/sweep/p_max_MPa/hertz-table", "/sweep/contact/hertz/outline"} <= entities
    batches = chunks(path, "/sweep/p_max_MPa/hertz")
    assert column(batches, "load_kN") == [50, 100]
    p_max = np.array(column(batches, "Scalars:scalars")).ravel()
    # Hertz: p_max ∝ Q^(1/3).
    assert p_max[1] / p_max[0] == pytest.approx(2 ** (1 / 3), rel=1e-9)
    assert p_max[1] == pytest.approx(solve(problem, "hertz").summary.p_max / 1e6, rel=1e-12)
    after = chunks(path, "/caller/after")
    assert all("load_kN" not in b.schema.names for b in after)


def test_sweep_step_must_be_an_integer(results):
    rec = rr.RecordingStream("tcontact-test")
    rec.memory_recording()
    with pytest.raises(InvalidInputError, match="integer"):
        viz.log_sweep_case([results[1]], 0.5, rec, timeline="shift_um")
    with pytest.raises(InvalidInputError, match="own name"):
        viz.log_sweep_case([results[1]], 1, rec, timeline="iteration")


def test_library_never_owns_the_stream(tmp_path, results):
    """No rr.init, no global recording, the caller's stream keeps working afterwards."""
    grid, hertz = results
    assert rr.get_global_data_recording() is None

    def log(rec):
        viz.log_contact(grid, rec)
        viz.log_summary(viz.summary_markdown({}, [grid]), rec)
        assert rr.get_global_data_recording() is None
        rec.log("caller/after", rr.Points2D([[1.0, 2.0]]), static=True)

    path = record(tmp_path / "own.rrd", log)
    assert "/caller/after" in rr.chunk.RrdReader(str(path)).store().schema().entity_paths()
    # No stream at all, or a disabled one: nothing happens, nothing fails.
    viz.log_contact(grid, None)
    disabled = rr.RecordingStream("tcontact-test", default_enabled=False)
    viz.log_contact(grid, disabled)
    viz.ConvergenceLogger(None)(1, 0.1, 10, 0.0)


def test_summary_markdown_has_units_outputs_and_versions(results):
    grid, hertz = results
    md = viz.summary_markdown({"load Q [kN]": 100, "r_x [mm]": 460}, [grid, hertz])
    assert "| load Q [kN] | 100 |" in md
    assert "p_max [MPa]" in md and "a_x [mm]" in md
    assert f"{grid.summary.p_max / 1e6:.1f}" in md and f"{hertz.summary.semi_axis_x * 1e3:.4f}" in md
    assert "rerun-sdk" in md and "| tcontact |" in md


def test_profiles_reject_mismatched_arrays():
    rec = rr.RecordingStream("tcontact-test")
    rec.memory_recording()
    with pytest.raises(InvalidInputError, match="same length"):
        viz.log_profiles({"rail": (np.zeros(3), np.zeros(4))}, rec)


def test_entity_names_refuse_slashes():
    with pytest.raises(InvalidInputError):
        ent.pressure_path("grid/x")


def test_1024_squared_recording_stays_small(tmp_path):
    """A 1024² field: image + mask + outline + coarse textured mesh stay within tens of MB."""
    n = 1024
    x = (np.arange(n) - (n - 1) / 2) * 2e-5  # ±10 mm
    X, Y = np.meshgrid(x, x)
    p = 1.2e9 * np.sqrt(np.clip(1 - (X / 7e-3) ** 2 - (Y / 5e-3) ** 2, 0, None))
    field = PressureField(x=x, y=x, pressure=p, contact=p > 0, deformed_gap=np.clip(GAP(X, Y) - 1e-4, 0, None))
    summary = summarize_field(field, 1e-4)
    result = ContactResult("grid", summary, field)
    path = record(tmp_path / "big.rrd", lambda rec: (viz.log_patch(result, rec), viz.log_surface(result, rec)))
    assert path.stat().st_size < 30 * 2**20
    mesh = chunks(path, "/surface/grid", ["Mesh3D:vertex_positions"])
    vertices = column(mesh, "Mesh3D:vertex_positions")[0]
    assert len(vertices) <= 129**2


def test_sweep_labels_with_punctuation_stay_one_path_part(tmp_path, results):
    """Sweep series are labelled like "hertz@ry_mm=300": one escaped path part each."""
    hertz = results[1]
    label = "hertz@ry_mm=300"
    labelled = ContactResult(label, hertz.summary)
    path = record(tmp_path / "label.rrd", lambda rec: viz.log_sweep_case([labelled], 7, rec, timeline="shift_um"))
    entities = rr.chunk.RrdReader(str(path)).store().schema().entity_paths()
    (series,) = [e for e in entities if e.startswith("/sweep/p_max_MPa/")]
    assert series == "/" + ent.sweep_path("p_max_MPa", label)
    assert series.count("/") == 3


def test_wheel_and_rail_cross_sections_up_is_up(tmp_path):
    """S1002 on UIC60: the wheel is drawn above the rail (z down = the 2D view's y down)."""
    import tcontact.geometry.search as geometry
    from tcontact.geometry import s1002, uic60

    search = geometry.contact_search(s1002(), uic60())
    path = record(tmp_path / "prof.rrd", lambda rec: viz.log_contact_search(search, rec))
    strips = {}
    for name in ("wheel", "rail"):
        (strip,) = column(chunks(path, f"/profiles/{name}", ["LineStrips2D:strips"]), "LineStrips2D:strips")[0]
        strips[name] = np.array(strip)
    (points,) = [column(chunks(path, "/profiles/contact_points", ["Points2D:positions"]), "Points2D:positions")]
    contact = np.array(points[0][0])
    c = search.contact
    np.testing.assert_allclose(contact, [c.y_track * 1e3, c.z_track * 1e3], rtol=1e-6, atol=1e-4)
    # Over the rail head the wheel lies above the rail everywhere: smaller z (z points down).
    wheel, rail = strips["wheel"], strips["rail"]
    y = np.linspace(c.basin[0], c.basin[1], 50) * 1e3
    zw = np.interp(y, wheel[:, 0], wheel[:, 1]) if wheel[0, 0] < wheel[-1, 0] else np.interp(y, *wheel[::-1].T)
    zr = np.interp(y, rail[:, 0], rail[:, 1])
    assert np.all(zr - zw >= -1e-3)  # mm; they touch at the contact point
    assert np.min(np.abs(zr - zw)) < 0.01


def test_write_rrd_for_reports(tmp_path, results):
    from tcontact.viz.recording import write_rrd

    import tcontact.geometry.search as geometry
    from tcontact.geometry import s1002, uic60

    search = geometry.contact_search(s1002(), uic60())
    path = write_rrd(tmp_path / "report" / "study.rrd", list(results), inputs={"load Q [kN]": 100}, search=search)
    assert rr.get_global_data_recording() is None
    reader = rr.chunk.RrdReader(str(path))
    entities = set(reader.store().schema().entity_paths())
    assert {
        "/contact/grid/pressure",
        "/contact/hertz/outline",
        "/profiles/wheel",
        "/profiles/rail",
        "/profiles/contact_points",
        "/summary",
    } <= entities
    assert len(reader.blueprints()) == 1
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    with pytest.raises(InvalidInputError, match=".rrd"):
        write_rrd(tmp_path / "x.png", list(results))


def test_field_without_solver_record_gets_no_mask_and_a_gap_surface(tmp_path, results):
    """A strip-like result (pressure field, no convergence, no deformed gap)."""
    grid, _ = results
    f = grid.pressure
    field = PressureField(x=f.x, y=f.y, pressure=f.pressure, contact=f.contact)
    strip = ContactResult("strip", grid.summary, field)
    path = record(tmp_path / "strip.rrd", lambda rec: viz.log_contact(strip, rec, gap=GAP))
    entities = set(rr.chunk.RrdReader(str(path)).store().schema().entity_paths())
    assert "/contact/strip/pressure" in entities and "/contact/strip/mask" not in entities
    assert not any(e.startswith("/convergence") for e in entities)
    (vertices,) = column(chunks(path, "/surface/strip", ["Mesh3D:vertex_positions"]), "Mesh3D:vertex_positions")
    z = np.array(vertices)[:, 2]
    # Height is the undeformed gap h >= 0, zero only at the initial contact point (centre).
    assert z.min() >= 0.0 and z.max() > 0.0
