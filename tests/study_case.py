"""A small S1002/UIC60 study and its rerun recording, made once per test session.

Shifts −1, 0, +2 mm × loads 60 and 100 kN × Hertz and grid (24 cells): 12 cases,
run in this process. One case (grid, 0 mm, 100 kN) is then marked failed in the table
handed to the recorder, as the sweep stores a failed case (status "error", no values), so
the recording must leave a gap there.
"""

from __future__ import annotations

from pathlib import Path

import pyarrow as pa

SHIFTS_MM = (-1.0, 0.0, 2.0)
LOADS_N = (60e3, 100e3)
METHODS = ("hertz", "grid")
FAILED = {"method": "grid", "shift_mm": 0.0, "load_N": 100e3}
VALUE_COLUMNS = ("normal_force_N", "p_max_MPa", "area_mm2", "semi_axis_x_mm", "semi_axis_y_mm",
                 "centroid_x_mm", "centroid_y_mm")

_CACHE: dict[str, tuple] = {}


def is_failed(row: dict) -> bool:
    return all(row[k] == v for k, v in FAILED.items())


def fail_one_case(table: pa.Table) -> pa.Table:
    rows = []
    for row in table.to_pylist():
        if is_failed(row):
            row = {**row, "status": "error", "error": "marked failed by the test",
                   **dict.fromkeys(VALUE_COLUMNS)}
        rows.append(row)
    return pa.Table.from_pylist(rows, schema=table.schema)


def study_recording(root: Path):
    """(path of study.rrd, table as recorded, study); computed once per session."""
    if "study" in _CACHE:
        return _CACHE["study"]
    import rerun as rr

    from tcontact.sweep import run_study, study_from_mapping
    from tcontact.sweep.recording import record_study

    study = study_from_mapping({
        "sweep": {"shift": ",".join(f"{s:g}" for s in SHIFTS_MM), "load": "60kN,100kN", "method": ",".join(METHODS)},
        "grid": {"cells": 24},
        "output": {"plots": False},
    })
    out = root / "study"
    report = run_study(study, out, executor="inline", progress=False)
    table = fail_one_case(report.table)
    path = root / "study.rrd"
    rec = rr.RecordingStream("tcontact-sweep")
    rec.save(path)
    record_study(table, study, out, rec)
    rec.flush()
    rec.disconnect()
    _CACHE["study"] = (path, table, study)
    return _CACHE["study"]
