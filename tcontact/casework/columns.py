"""The columns of a study's rows: one definition for the stored JSON, Parquet and CSV.

A row holds the case's inputs (:data:`INPUT_COLUMNS`), the patch's result — the keys of
:func:`tcontact.results.result_record` (:data:`tcontact.results.RECORD_FIELDS`), with each
(x, y) pair split into two columns (``centroid_mm`` -> ``centroid_x_mm``, ``centroid_y_mm``)
and ``wall_s`` named ``solver_wall_s`` beside the case's own wall time — the wheel/rail
quantities of the patch (:data:`WHEEL_RAIL_COLUMNS`), the wheelset position, side and
contact point (:data:`WHEELSET_COLUMNS`), the subsurface maxima
(:data:`SUBSURFACE_ROW_COLUMNS`), the tangential problem (:data:`TANGENTIAL_ROW_COLUMNS`) and the run's bookkeeping
(:data:`RUN_COLUMNS`). Types are Arrow type names (``pyarrow.<name>()``).
"""

from __future__ import annotations

import math

from ..results import RECORD_FIELDS, TANGENTIAL_FIELDS, ContactResult, result_record
from ..subsurface import SUBSURFACE_COLUMNS, SUBSURFACE_LOAD_KEY
from .tangential import MOTION_COLUMNS

#: Arrow type of each :data:`tcontact.results.RECORD_FIELDS` value type.
ARROW_TYPES = {"str": "string", "float": "float64", "int": "int64", "bool": "bool_"}
#: Result keys that a study row names differently (the case has a wall time of its own).
RENAMED = {"wall_s": "solver_wall_s"}
#: Result keys that are inputs of the case, not results of it.
INPUT_KEYS = frozenset({"method"})

INPUT_COLUMNS: tuple[tuple[str, str], ...] = (
    ("case_id", "string"),
    ("kind", "string"),
    ("method", "string"),
    ("patch", "int64"),
    ("patches", "int64"),
    ("status", "string"),
    ("error", "string"),
    ("load_N", "float64"),
    ("shift_mm", "float64"),
    ("rx_mm", "float64"),
    ("ry_mm", "float64"),
    ("wheel", "string"),
    ("rail", "string"),
    ("installation", "string"),
    ("young_MPa", "float64"),
    ("poisson", "float64"),
    ("rail_young_MPa", "float64"),
    ("rail_poisson", "float64"),
    ("grid_cells", "int64"),
    ("grid_cell_mm", "float64"),
    ("tolerance", "float64"),
    ("max_iterations", "int64"),
)
WHEEL_RAIL_COLUMNS: tuple[tuple[str, str], ...] = (
    ("contact_y_rail_mm", "float64"),
    ("contact_y_wheel_mm", "float64"),
    ("contact_angle_deg", "float64"),
    ("rolling_radius_mm", "float64"),
    ("rx_patch_mm", "float64"),
    ("ry_patch_mm", "float64"),
    ("curvature_trusted", "bool_"),
    ("vertical_force_N", "float64"),
    ("lateral_force_N", "float64"),
    ("approach_vertical_mm", "float64"),
)
#: Subsurface maxima of a patch (studies with ``[subsurface]`` / ``--subsurface``; else null).
#: ``subsurface_load`` names the load of those stresses: "p" (pressure) or "p+q body 2"
#: (pressure and the tangential traction, in the rail).
SUBSURFACE_ROW_COLUMNS: tuple[tuple[str, str], ...] = (
    tuple((key, "float64") for key, _, _ in SUBSURFACE_COLUMNS) + ((SUBSURFACE_LOAD_KEY, "string"),))
#: Wheelset cases (kind "wheelset"): the position (roll_rad: the roll used, also when it came
#: from roll = "auto", which roll_auto says), the side of the patch's wheel and its contact
#: reference point in track coordinates (x along the track, y to the right, z down).
WHEELSET_COLUMNS: tuple[tuple[str, str], ...] = (
    ("side", "string"),
    ("y_mm", "float64"),
    ("yaw_rad", "float64"),
    ("roll_rad", "float64"),
    ("roll_auto", "bool_"),
    ("x_contact_mm", "float64"),
    ("y_contact_mm", "float64"),
    ("z_contact_mm", "float64"),
)
#: The tangential problem of a patch (studies with ``[tangential]``; else null): the keys of
#: :data:`tcontact.results.TANGENTIAL_FIELDS`, then the wheelset motion of the case.
TANGENTIAL_ROW_COLUMNS: tuple[tuple[str, str], ...] = (
    tuple((key, ARROW_TYPES[kind]) for key, kind in TANGENTIAL_FIELDS) + MOTION_COLUMNS)
RUN_COLUMNS: tuple[tuple[str, str], ...] = (
    ("case_wall_s", "float64"),
    ("warnings", "string"),
    ("worker", "string"),
)


def pair_names(key: str) -> tuple[str, str]:
    """Column names of the x and y parts of pair ``key``: centroid_mm -> centroid_x_mm, cells -> cells_x."""
    base, sep, unit = key.rpartition("_")
    if sep and unit in ("mm", "m", "N", "MPa"):
        return f"{base}_x_{unit}", f"{base}_y_{unit}"
    return f"{key}_x", f"{key}_y"


def _result_columns() -> tuple[tuple[str, str], ...]:
    out = []
    for key, kind in RECORD_FIELDS:
        if key in INPUT_KEYS:
            continue
        if kind.endswith(" pair"):
            out += [(name, ARROW_TYPES[kind.split()[0]]) for name in pair_names(key)]
        else:
            out.append((RENAMED.get(key, key), ARROW_TYPES[kind]))
    return tuple(out)


#: Result columns of a row, from :data:`tcontact.results.RECORD_FIELDS`.
RESULT_ROW_COLUMNS = _result_columns()
#: Every row column and its Arrow type; rows may miss any of them (stored as null).
COLUMNS: tuple[tuple[str, str], ...] = (INPUT_COLUMNS + RESULT_ROW_COLUMNS + WHEEL_RAIL_COLUMNS + WHEELSET_COLUMNS
                                        + SUBSURFACE_ROW_COLUMNS + TANGENTIAL_ROW_COLUMNS + RUN_COLUMNS)
COLUMN_NAMES = tuple(name for name, _ in COLUMNS)


def result_columns(result: ContactResult) -> dict:
    """The result columns of one patch (:data:`RESULT_ROW_COLUMNS`; non-finite floats as None)."""
    rec = result_record(result)
    out: dict = {}
    for key, kind in RECORD_FIELDS:
        if key in INPUT_KEYS:
            continue
        value = rec[key]
        if kind.endswith(" pair"):
            out.update(zip(pair_names(key), value if value is not None else (None, None)))
        else:
            out[RENAMED.get(key, key)] = value
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}
