"""The paper's two studies (Lack & Gerlici), E = 2.1e5 MPa and ν = 0.277 on both bodies.

* Tab. 1: crossed cylinders R1/R2 = 300/300, 460/300 and 625/300 mm at 100 kN, R1 the
  wheel (rolling direction x), R2 the rail (lateral y). :func:`table_1` solves them with
  every method and adds the paper's printed values (:data:`PAPER_TABLE_1`) and each row's
  relative errors against the grid solution and exact Hertz (exact for these bodies).
* The S1002 wheel on a UIC60 rail, standard installation (1:40, gauge 1435 mm, wheel radius
  460 mm), lateral shifts −10…+10 mm in 1 mm steps, wheel loads 60 and 100 kN, methods
  Hertz, strip and grid (Figs. 18–21). :func:`run_paper_study` runs it through the ordinary
  study machinery (stored, resumable, local pool or Dask), so ``tcontact demo``,
  ``tcontact compare --sweep`` and ``tcontact sweep`` give the same rows.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable, Sequence

from ..casework.cases import Case, GridSpec, solve_case
from ..materials import STEEL, Material
from ..results import result_record
from .comparison import with_axes, with_errors
from .execute import StudyReport, run_study
from .study import Study, study_from_mapping

#: The paper's Tab. 1 (E = 2.1e5 MPa, ν = 0.277, 100 kN): full axis lengths X = 2a, Y = 2b [mm],
#: area [mm²], p_max [MPa] of its Hertz and strip columns, as printed.
PAPER_TABLE_1 = {
    (300.0, 300.0): {"hertz": (11.65, 11.65, 106.7, 1406.2), "strip": (11.33, 11.25, 101.2, 1582.0)},
    (460.0, 300.0): {"hertz": (14.47, 10.89, 123.7, 1212.5), "strip": (13.66, 10.61, 115.1, 1402.0)},
    (625.0, 300.0): {"hertz": (16.91, 10.42, 138.39, 1083.9), "strip": (15.54, 10.14, 125.8, 1289.0)},
}
#: The paper's load of Tab. 1 [N].
PAPER_TABLE_1_LOAD = 1e5
TABLE_1_CASES = tuple(PAPER_TABLE_1)
TABLE_1_METHODS = ("hertz", "hertz-table", "strip", "kp", "kpec", "grid")


def _paper_rows(case: str, radii: tuple[float, float], load: float) -> list[dict]:
    """The paper's printed Tab. 1 rows of one body pair (none for another pair or load)."""
    paper = PAPER_TABLE_1.get((float(radii[0]), float(radii[1])))
    if not paper or load != PAPER_TABLE_1_LOAD:
        return []
    return [
        {"case": case, "method": f"paper {name}", "axis_x_mm": ax, "axis_y_mm": ay, "area_mm2": area,
         "p_max_MPa": pmax, "normal_force_N": load}
        for name, (ax, ay, area, pmax) in paper.items()
    ]


def table_1(
    material: Material = STEEL,
    load: float = PAPER_TABLE_1_LOAD,
    *,
    cell: float = 5e-5,
    strips: int | None = None,
    methods: Sequence[str] | None = None,
    cases: Sequence[tuple[float, float]] = TABLE_1_CASES,
    on_case: Callable[[int, str, list], None] | None = None,
) -> list[dict]:
    """Rows of the paper's Tab. 1 for every case and method, plus the paper's printed values.

    Each body pair is a quadratic-gap study case (:class:`~tcontact.casework.cases.Case`,
    solved by :func:`~tcontact.casework.cases.solve_case`, the study engine's solve step).

    Args:
        material: material of both bodies; load: Q [N]; cell: grid cell [m];
        strips: strips of the strip, kp and kpec methods (None: their defaults);
        methods: subset of :data:`TABLE_1_METHODS`;
        cases: (R1, R2) pairs in mm, R1 the wheel (x), R2 the rail (y).
        on_case: called as on_case(index, label, results) with each pair's ContactResults.

    Returns:
        One row per pair and method (:func:`tcontact.results.result_record` keys, ``case``
        "R1/R2", full axis lengths ``axis_x_mm``/``axis_y_mm`` and the error columns of
        :mod:`tcontact.sweep.comparison`), then the paper's rows of that pair.
    """
    methods = list(methods or TABLE_1_METHODS)
    rows: list[dict] = []
    for index, (r1, r2) in enumerate(cases):
        label = f"{r1:g}/{r2:g}"
        results = []
        for method in methods:
            case = Case(method=method, load=load, rx=r1 * 1e-3, ry=r2 * 1e-3, material=material,
                        grid=GridSpec(cell=cell), strips=strips)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                results.append(solve_case(case)[0][0])
        if on_case is not None:
            on_case(index, label, results)
        found = {m: with_axes({"case": label, **result_record(r)}) for m, r in zip(methods, results)}
        rows += [with_errors(row, found) for row in found.values()]
        rows += [with_errors(row, found) for row in _paper_rows(label, (r1, r2), load)]
    return rows

PAPER_SHIFTS = "-10:10:1"
PAPER_LOADS = ("60kN", "100kN")
PAPER_METHODS = ("hertz", "strip", "grid")


def paper_study(
    *,
    shifts: str | Sequence = PAPER_SHIFTS,
    loads: Sequence = PAPER_LOADS,
    methods: Sequence[str] = PAPER_METHODS,
    cells: int | None = None,
    cell: str | None = None,
    strips: int | None = None,
    young: str = "2.1e5MPa",
    poisson: float = 0.277,
    csv: bool = True,
    plots: bool = True,
    subsurface: bool = False,
) -> Study:
    """The paper's study definition; ``shifts`` in mm (range text or list), loads with units.

    ``cells``/``cell`` set the grid (default: the solver's own sizing, about 24 cells per
    smaller semi-axis of the estimated patch); ``strips`` the strip count of the strip, kp
    and kpec methods; ``young`` (with unit) and ``poisson`` the material of both bodies;
    ``subsurface``: add the subsurface maxima (default depths) to every row.
    """
    grid = {}
    if cells is not None:
        grid["cells"] = cells
    if cell is not None:
        grid["cell"] = cell
    extra = {"subsurface": {}} if subsurface else {}
    return study_from_mapping({
        **extra,
        "name": "S1002 on UIC60, standard installation (Lack & Gerlici)",
        "sweep": {
            "method": list(methods),
            "load": list(loads),
            "shift": shifts if isinstance(shifts, str) else list(shifts),
            "wheel": "S1002",
            "rail": "UIC60",
        },
        "material": {"young": young, "poisson": poisson},
        "grid": grid,
        "strip": {} if strips is None else {"strips": strips},
        "output": {"csv": csv, "plots": plots},
    })


def run_paper_study(
    out_dir: str | os.PathLike,
    *,
    shifts: str | Sequence = PAPER_SHIFTS,
    loads: Sequence = PAPER_LOADS,
    methods: Sequence[str] = PAPER_METHODS,
    cells: int | None = None,
    cell: str | None = None,
    executor: str = "local",
    processes: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
    recording=None,
) -> StudyReport:
    """Run the paper's S1002/UIC60 study into ``out_dir`` (resumable) and return the report.

    Writes ``out_dir/results.parquet`` and ``results.csv`` (one row per case, method and
    patch), ``fields/*.npz``, ``plots/*.png`` against the shift, and logs the study to
    ``recording`` (a caller-owned ``rerun.RecordingStream``) if given. ``executor``,
    ``processes``, ``scheduler``, ``workers``: see :func:`tcontact.sweep.run_study`.
    """
    study = paper_study(shifts=shifts, loads=loads, methods=methods, cells=cells, cell=cell)
    return run_study(
        study,
        out_dir,
        executor=executor,
        processes=processes,
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        recording=recording,
    )


class Table1Recorder:
    """Logs :func:`table_1`'s body pairs into a caller-owned rerun stream (None: does nothing).

    One step per body pair on the ``tab1_case`` timeline; use :meth:`on_case` as
    ``table_1(on_case=...)`` and call :meth:`finish` once to send the blueprint.
    """

    timeline = "tab1_case"

    def __init__(self, recording):
        self.recording = recording
        self.labels: list[str] = []

    def on_case(self, index: int, label: str, results) -> None:
        if self.recording is None:
            return
        # tcontact.viz imports rerun; only a caller that records pays for it.
        from ..viz.series import log_sweep_case

        self.labels += [r.method for r in results if r.method not in self.labels]
        log_sweep_case(results, index, self.recording, timeline=self.timeline)

    def finish(self) -> None:
        if self.recording is None:
            return
        from ..viz.blueprint import default_blueprint
        from ..viz.recording import send_blueprint

        blueprint = default_blueprint(
            (), convergence=False, mask=None, surface=False, summary=False,
            sweep_timeline=self.timeline, sweep_field_methods=self.labels,
        )
        send_blueprint(self.recording, blueprint)
