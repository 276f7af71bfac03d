"""A study recording read back (rerun.chunk.RrdReader): series, gaps, colours, blueprint.

The study (tests/study_case.py) is a real S1002/UIC60 sweep; the expected values are the
study's own stored rows (results.parquet), which the recording is built from by a
different path (the stored fields and rows → tcontact.viz.study).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import rerun as rr
from study_case import LOADS_N, METHODS, SHIFTS_MM, is_failed, study_recording

QUANTITIES = {"p_max_MPa": ("p_max_MPa", 1.0), "axis_x_mm": ("semi_axis_x_mm", 2.0),
              "axis_y_mm": ("semi_axis_y_mm", 2.0), "area_mm2": ("area_mm2", 1.0),
              "normal_force_N": ("normal_force_N", 1.0)}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return study_recording(tmp_path_factory.mktemp("study"))


def batches(path, entity, store=None):
    reader = rr.chunk.RrdReader(str(path))
    stream = reader.stream(store=store).filter(content=entity)
    return [c.to_record_batch() for c in stream.to_chunks()]


def series_rows(path, entity):
    rows = []
    for rb in batches(path, entity):
        if "Scalars:scalars" in rb.schema.names:
            rows += [(r["shift_mm"], r["Scalars:scalars"][0]) for r in rb.to_pylist()]
    return sorted(rows)


def group(load):
    return f"{load / 1e3:g}kN"


def test_every_method_and_load_has_one_entry_per_case_with_a_gap_where_it_failed(study):
    path, table, _ = study
    rows = table.to_pylist()
    for method in METHODS:
        for load in LOADS_N:
            for quantity, (column, factor) in QUANTITIES.items():
                got = series_rows(path, f"/study/{quantity}/{method}/{group(load)}")
                # One entry per shift, on a duration timeline whose seconds are the shift in mm.
                assert [t.total_seconds() for t, _ in got] == list(SHIFTS_MM)
                for (_, value), shift in zip(got, SHIFTS_MM):
                    (row,) = [r for r in rows if r["method"] == method and r["load_N"] == load
                              and r["shift_mm"] == shift and r["patch"] == 0]
                    if is_failed(row):
                        assert math.isnan(value), "a failed case must be a gap (NaN), not a value"
                    else:
                        assert value == pytest.approx(row[column] * factor, rel=1e-12)


def test_colour_is_fixed_per_method_and_marker_per_load(study):
    path, _, _ = study
    colours, markers = {}, {}
    for method in METHODS:
        for load in LOADS_N:
            for rb in batches(path, f"/study/p_max_MPa/{method}/{group(load)}"):
                if "SeriesLines:colors" in rb.schema.names:
                    (row,) = rb.to_pylist()
                    colours.setdefault(method, set()).add(row["SeriesLines:colors"][0])
                    markers.setdefault(load, set()).add(row["SeriesPoints:markers"][0])
                    assert row["SeriesLines:names"] == [f"{method} {group(load)}"]
    assert all(len(c) == 1 for c in colours.values()), colours
    assert len({next(iter(c)) for c in colours.values()}) == len(METHODS)  # methods differ
    assert all(len(m) == 1 for m in markers.values()) and len({next(iter(m)) for m in markers.values()}) == 2


def test_the_blueprint_has_a_tab_per_quantity_group_and_a_patch_view_per_method_and_load(study):
    path, _, _ = study
    reader = rr.chunk.RrdReader(str(path))
    (blueprint,) = reader.blueprints()
    names = []
    for rb in batches(path, "/**", store=blueprint):
        for column in rb.schema.names:
            if column.endswith("display_name"):
                names += [v[0] for v in rb.column(column).to_pylist() if v]
    assert {"p_max", "2a, 2b", "area", "normal force", "patches"} <= set(names)
    for method in METHODS:
        for load in LOADS_N:
            assert any(n.startswith(f"{method} {group(load)}: pressure [MPa], colours 0–") for n in names), names
    assert any(n.startswith("peak pressure p_max [MPa] vs lateral shift [mm]") for n in names)


def test_patches_are_logged_per_case_and_cleared_where_the_case_failed(study):
    path, table, _ = study
    p_max = max(r["p_max_MPa"] for r in table.to_pylist() if r["p_max_MPa"] is not None)
    ranges = []
    for rb in batches(path, "/study/contact/grid/60kN/pressure"):
        if "DepthImage:depth_range" in rb.schema.names:
            ranges += rb.column("DepthImage:depth_range").to_pylist()
    assert len(ranges) == len(SHIFTS_MM)  # one image per case
    lo, hi = np.array(ranges[0][0]) / 1e6
    # One study-wide colour range, from 0 to the largest peak of the study rounded up.
    assert lo == 0.0 and p_max <= hi <= 1.1 * p_max
    cleared = [rb for rb in batches(path, "/study/contact/grid/100kN/**")
               if any("Clear" in n for n in rb.schema.names)]
    times = [r["shift_mm"].total_seconds() for rb in cleared for r in rb.to_pylist()]
    assert times == [0.0], "the failed case (grid, 0 mm, 100 kN) must clear its patch view"


def test_the_load_axis_only_on_request(study, tmp_path):
    from tcontact.sweep.recording import record_study

    _, table, spec = study
    path = tmp_path / "by_load.rrd"
    rec = rr.RecordingStream("tcontact-sweep")
    rec.save(path)
    record_study(table, spec, tmp_path / "no-fields", rec, fields=False, axis="load_N")
    rec.flush()
    rec.disconnect()
    schema = rr.chunk.RrdReader(str(path)).store().schema()
    assert any("load_N" in str(c) for c in schema.index_columns())
    assert not any("shift_mm" in str(c) for c in schema.index_columns())
    # Along the load, the shifts make the groups: one series per method and shift.
    entities = set(schema.entity_paths())
    assert {f"/study/p_max_MPa/{m}/shift{s:g}mm" for m in METHODS for s in SHIFTS_MM} <= entities
    from tcontact.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="recording axis"):
        record_study(table, spec, tmp_path, rec, axis="poisson")
