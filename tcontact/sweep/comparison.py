"""Methods side by side: relative errors against a reference method, one row per case.

A study stores one row per case, method and contact patch. For comparing methods the
*main patch* of a case is the one that carries the largest normal force (the paper's
Figs. 18–21 follow that patch); :func:`main_patch_rows` picks it and adds the full axis
lengths 2a, 2b that the paper and its tables print. :func:`with_errors` adds the relative
error of a row against the grid solution and against Hertz, in percent:
``err_<ref>_<quantity>_pct = 100 (value / reference − 1)``.

Railway units throughout (mm, N, MPa), the unit in every key.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from ..results import RESULT_COLUMNS

#: Quantities compared: (row key, name in the error key).
COMPARED = (("p_max_MPa", "p_max"), ("area_mm2", "area"), ("axis_x_mm", "axis_x"), ("axis_y_mm", "axis_y"))
#: Reference methods of the error columns.
REFERENCES = ("grid", "hertz")
#: Row columns that tell one case of a study from another apart from its method.
CASE_KEYS = ("kind", "load_N", "shift_mm", "rx_mm", "ry_mm", "wheel", "rail")
STATUS_OK = "ok"
#: Headers (with unit) of the result keys, as every result table prints them.
HEADERS = {key: header for key, header, _ in RESULT_COLUMNS}


#: Text-table columns (key, header with unit, format) of Tab. 1 rows (:func:`tcontact.sweep.paper.table_1`).
TABLE_1_COLUMNS = [
    ("case", "R1/R2 [mm]", ""),
    ("method", "method", ""),
    ("axis_x_mm", "2a_x [mm]", ".3f"),
    ("axis_y_mm", "2a_y [mm]", ".3f"),
    ("area_mm2", HEADERS["area_mm2"], ".2f"),
    ("p_max_MPa", HEADERS["p_max_MPa"], ".1f"),
    ("err_grid_p_max_pct", "Δp/grid [%]", "+.2f"),
    ("err_grid_area_pct", "ΔA/grid [%]", "+.2f"),
    ("err_hertz_p_max_pct", "Δp/Hertz [%]", "+.2f"),
    ("err_hertz_area_pct", "ΔA/Hertz [%]", "+.2f"),
    ("wall_s", HEADERS["wall_s"], ".3f"),
]

#: Text-table columns of :func:`compare_rows` of a wheel/rail study.
SWEEP_COLUMNS = [
    ("load_kN", "Q [kN]", ".0f"),
    ("shift_mm", "shift [mm]", "+g"),
    ("method", "method", ""),
    ("patches", "patches", "d"),
    ("axis_x_mm", "2a_x [mm]", ".2f"),
    ("axis_y_mm", "2a_y [mm]", ".2f"),
    ("p_max_MPa", HEADERS["p_max_MPa"], ".0f"),
    ("err_grid_p_max_pct", "Δp/grid [%]", "+.1f"),
    ("solver_wall_s", HEADERS["wall_s"], ".2f"),
    ("status", "status", ""),
]


def error_key(reference: str, name: str) -> str:
    """Column name of the relative error of quantity ``name`` against ``reference``."""
    return f"err_{reference}_{name}_pct"


#: Every error column, in table order.
ERROR_KEYS = tuple(error_key(ref, name) for ref in REFERENCES for _, name in COMPARED)


def percent_error(value: float | None, reference: float | None) -> float | None:
    """100 (value / reference − 1) [%], None where either is missing, non-finite or zero."""
    if value is None or reference is None or not reference:
        return None
    if not math.isfinite(value) or not math.isfinite(reference):
        return None
    return 100.0 * (value / reference - 1.0)


def with_axes(row: dict) -> dict:
    """``row`` with the full axis lengths axis_x_mm = 2 a_x, axis_y_mm = 2 a_y (None if unknown)."""
    out = dict(row)
    for axis in ("x", "y"):
        semi = row.get(f"semi_axis_{axis}_mm")
        out.setdefault(f"axis_{axis}_mm", None if semi is None else 2.0 * semi)
    return out


def with_errors(row: dict, references: dict[str, dict | None]) -> dict:
    """``row`` with every :data:`ERROR_KEYS` column against ``references`` (name -> row or None)."""
    out = dict(row)
    for ref_name in REFERENCES:
        ref = references.get(ref_name)
        for key, name in COMPARED:
            out[error_key(ref_name, name)] = None if ref is None else percent_error(row.get(key), ref.get(key))
    return out


def main_patch_rows(rows: Iterable[dict]) -> list[dict]:
    """One row per case (in first-seen order): its patch with the largest normal force.

    Adds ``p_max_all_MPa`` (highest pressure over every patch of the case), the full axis
    lengths (:func:`with_axes`) and ``load_kN``. A failed case keeps its single row.
    """
    by_case: dict[str, list[dict]] = {}
    for row in rows:
        by_case.setdefault(row["case_id"], []).append(row)
    out = []
    for patches in by_case.values():
        main = max(patches, key=lambda r: r.get("normal_force_N") or 0.0)
        peaks = [r["p_max_MPa"] for r in patches if r.get("p_max_MPa") is not None]
        out.append(with_axes({**main, "p_max_all_MPa": max(peaks) if peaks else None,
                              "load_kN": main["load_N"] / 1e3}))
    return out


def compare_rows(rows: Iterable[dict]) -> list[dict]:
    """Main-patch rows of a study with the error columns against grid and Hertz of the same case.

    A reference counts only where its status is ok. Rows are sorted by load, shift, rx, ry
    (stable: the study's method order within a case).
    """
    main = main_patch_rows(rows)
    groups: dict[tuple, dict[str, dict]] = {}
    for row in main:
        groups.setdefault(tuple(row.get(k) for k in CASE_KEYS), {})[row["method"]] = row
    out = []
    for row in main:
        found = groups[tuple(row.get(k) for k in CASE_KEYS)]
        refs = {name: r for name, r in found.items() if r.get("status") == STATUS_OK}
        out.append(with_errors(row, refs if row.get("status") == STATUS_OK else {}))
    order = ("load_N", "shift_mm", "rx_mm", "ry_mm")
    return sorted(out, key=lambda r: tuple(-math.inf if r.get(k) is None else r[k] for k in order))
