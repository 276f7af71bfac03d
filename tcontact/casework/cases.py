"""One case of a study and the pure function that solves it.

A :class:`Case` is a frozen, hashable description of one normal-contact problem and one
method: either a quadratic (Hertzian) gap given by its relative radii, or a wheel/rail
pair at a lateral shift. :func:`run_case` solves it and returns rows in railway units (one
per contact patch) plus the pressure fields; it never raises for a failing case — the error
goes into the row's ``status`` and ``error`` so a study goes on.

SI inside (m, N, Pa); the rows use mm, N, MPa with the unit in every key. Pressure arrays
are indexed ``[iy, ix]`` (shape (ny, nx)).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import threading
import time
import warnings
from dataclasses import asdict, dataclass, field
from functools import cached_property

import numpy as np

from ..errors import (
    DomainTooSmallError,
    InvalidInputError,
    NoContactError,
    NotConvergedError,
    TContactError,
    require_finite_positive,
)
from ..gaps import QuadraticGap
from ..geometry.installation import Installation
from ..geometry.wheelset import WheelsetPosition
from ..materials import STEEL, Material, combined_modulus
from ..normal.grid import PRECONDITIONERS, GridSettings, warm_up
from ..normal.methods import NormalProblem, solve
from ..results import ContactResult
from ..subsurface import SUBSURFACE_LOAD_KEY, subsurface_record, tangential_subsurface_record
from ..tangential.records import tangential_record
from .columns import result_columns
from .tangential import TangentialSpec, motion_columns, solve_patch_result
from .wheel_rail import profile_digest, solve_wheel_rail_case, solve_wheelset_case, wheelset_input_columns

#: Bump when the meaning of a case's inputs or of a row changes: old stored cases are then
#: recomputed instead of being taken for results of the new code.
CASE_SCHEMA = 1

#: Methods whose result depends on the grid settings of a case.
GRID_METHODS = frozenset({"grid"})
#: Methods whose result depends on the strip count of a case.
STRIP_METHODS = frozenset({"strip", "kp", "kpec"})

STATUS_OK = "ok"
STATUS_NOT_CONVERGED = "not_converged"
STATUS_NO_CONTACT = "no_contact"
STATUS_INVALID = "invalid"
STATUS_ERROR = "error"


@dataclass(frozen=True)
class GridSpec:
    """The grid-solver settings a study may set (the rest keep their defaults).

    Attributes:
        cells: cells along the longer side of the window (None: the solver's default sizing).
        cell: square cell size [m] (instead of ``cells``).
        tolerance: stopping tolerance on the relative pressure change [-].
        max_iterations: iteration limit.
        margin: window half-width over the estimated semi-axis [-].
    """

    cells: int | None = None
    cell: float | None = None
    tolerance: float = 1e-8
    max_iterations: int = 2000
    margin: float = 1.25

    def __post_init__(self) -> None:
        # GridSettings checks the ranges; build it once so a bad spec fails at definition.
        self.settings()

    def settings(self) -> GridSettings:
        """The :class:`tcontact.normal.grid.GridSettings` of this spec."""
        return GridSettings(
            cell=self.cell,
            cells=self.cells,
            tolerance=self.tolerance,
            max_iterations=self.max_iterations,
            margin=self.margin,
        )


@dataclass(frozen=True)
class Case:
    """One normal-contact problem and one method.

    Give either the quadratic gap (``rx``, ``ry``) or the wheel/rail pair (``wheel``,
    ``rail``, ``shift``).

    Attributes:
        method: method name (see :func:`tcontact.normal.methods.available_methods`).
        load: normal (wheel) load Q [N].
        rx, ry: relative radii of the quadratic gap h = x²/(2 rx) + y²/(2 ry) [m].
        wheel, rail: profile names (e.g. "S1002", "UIC60") or file paths.
        shift: lateral shift of the wheel [m] (positive towards the field side).
        installation: installation settings as sorted (name, value) pairs, SI values
            (e.g. ("inclination", 0.025), ("wheel_radius", 0.46)); empty = the standard one.
        material: material of both bodies (of the wheel / body 1 if rail_material is set).
        grid: grid-solver settings (used by the grid method only).
        strips: strip count of the strip, kp and kpec methods (None: each method's default).
        profile_options: ((body, option pairs), ...): how profile files are read (see
            :class:`tcontact.geometry.options.ProfileOptions`); empty = the defaults.
        rail_material: material of the rail / body 2 when it differs from ``material``.
        subsurface: depths [m] of the subsurface maxima (:func:`tcontact.subsurface.subsurface_record`,
            in the rail's / body 2's Poisson ratio), or None for none.
        wheelset: (y [m], yaw [rad], roll [rad] or None for the rigid wheelset's roll) of a
            wheelset case (both wheels of a wheelset, :mod:`tcontact.geometry.wheelset`;
            ``shift`` is then None and ``load`` is the vertical force on each wheel).
        tangential: the tangential problem solved on every patch
            (:class:`tcontact.casework.tangential.TangentialSpec`), or None for none.
    """

    method: str
    load: float
    rx: float | None = None
    ry: float | None = None
    wheel: str | None = None
    rail: str | None = None
    shift: float | None = None
    installation: tuple[tuple[str, float | str], ...] = ()
    material: Material = STEEL
    grid: GridSpec = field(default_factory=GridSpec)
    strips: int | None = None
    profile_options: tuple = ()
    rail_material: Material | None = None
    subsurface: tuple[float, ...] | None = None
    wheelset: tuple[float, float, float | None] | None = None
    tangential: TangentialSpec | None = None

    @property
    def e_star(self) -> float:
        """Contact modulus E* [Pa] of the wheel (body 1) and rail (body 2) materials."""
        return combined_modulus(self.material, self.rail_material or self.material)

    def __post_init__(self) -> None:
        require_finite_positive("load", self.load, "N")
        if self.strips is not None and (isinstance(self.strips, bool) or not isinstance(self.strips, int)
                                        or self.strips < 3):
            raise InvalidInputError(f"strips = {self.strips!r} must be an integer >= 3")
        quadratic = self.rx is not None or self.ry is not None
        wheel_rail = (self.wheel is not None or self.rail is not None or self.shift is not None
                      or self.wheelset is not None)
        if quadratic == wheel_rail:
            raise InvalidInputError(
                "a case is either a quadratic gap (rx, ry) or a wheel/rail pair (wheel, rail, shift), "
                f"got rx={self.rx}, ry={self.ry}, wheel={self.wheel}, rail={self.rail}, shift={self.shift}"
            )
        if quadratic:
            require_finite_positive("radius rx", self.rx, "m")
            require_finite_positive("radius ry", self.ry, "m")
        elif self.wheelset is not None:
            self._check_wheelset()
        else:
            if not self.wheel or not self.rail or self.shift is None:
                raise InvalidInputError(
                    f"a wheel/rail case needs wheel, rail and shift, got wheel={self.wheel!r}, "
                    f"rail={self.rail!r}, shift={self.shift!r} m"
                )
            if not math.isfinite(self.shift):
                raise InvalidInputError(f"shift = {self.shift} m is not finite")
        if self.tangential is not None and not isinstance(self.tangential, TangentialSpec):
            raise InvalidInputError(f"tangential = {self.tangential!r} must be a TangentialSpec or None")
        if self.tangential is not None and self.tangential.motion is not None and self.kind != "wheelset":
            raise InvalidInputError("a wheelset motion (speed, rates) applies to wheelset cases only")
        if list(self.installation) != sorted(self.installation):
            raise InvalidInputError("case installation settings must be sorted (name, value) pairs")

    def _check_wheelset(self) -> None:
        if not self.wheel or not self.rail or self.shift is not None or len(self.wheelset) != 3:
            raise InvalidInputError(
                f"a wheelset case needs wheel, rail and (y, yaw, roll) and no shift, got wheel={self.wheel!r}, "
                f"rail={self.rail!r}, wheelset={self.wheelset!r}, shift={self.shift!r}"
            )
        y, yaw, roll = self.wheelset
        WheelsetPosition(y, yaw, 0.0 if roll is None else roll)  # raises on a value out of range

    @property
    def kind(self) -> str:
        """"quadratic", "wheel_rail" or "wheelset"."""
        if self.rx is not None:
            return "quadratic"
        return "wheel_rail" if self.wheelset is None else "wheelset"

    @property
    def placement(self) -> tuple | None:
        """What the contact geometry of a wheel/rail or wheelset case depends on (profiles,
        their options, installation, shift or wheelset position), None for a quadratic gap.

        Cases of one placement share the cached contact search, roll and patch gaps of a
        worker (:mod:`tcontact.casework.wheel_rail`), whatever their load and method.
        """
        if self.kind == "quadratic":
            return None
        return (self.wheel, self.rail, self.profile_options, self.installation, self.shift, self.wheelset)

    def inputs(self) -> dict:
        """The inputs that define the case, JSON-ready (SI values).

        Grid settings count only for the methods that use them (:data:`GRID_METHODS`), the
        strip count only for :data:`STRIP_METHODS` and only when set, so a Hertz case stored by
        a study with other grid settings is still found, and cases stored before the strip
        count existed keep their ids.
        """
        d = asdict(self)
        if self.method not in GRID_METHODS:
            d.pop("grid")
        if self.method not in STRIP_METHODS or self.strips is None:
            d.pop("strips")
        d["installation"] = [list(p) for p in self.installation]
        if self.wheelset is None:
            d.pop("wheelset")  # cases of the other kinds keep their ids
        for key in ("profile_options", "rail_material", "subsurface", "tangential"):
            if not d[key]:
                d.pop(key)  # cases stored before these options keep their ids
        for key in ("wheel", "rail"):
            d[f"{key}_digest"] = profile_digest(d[key])
        return d

    @cached_property
    def case_id(self) -> str:
        """Hash of the inputs (and :data:`CASE_SCHEMA`): the key of a stored result.

        Computed once per object (a study asks it four times a case, in the driver and the
        worker; the case travels to the worker with it)."""
        text = json.dumps({"schema": CASE_SCHEMA, **self.inputs()}, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class CaseResult:
    """What :func:`run_case` returns.

    Attributes:
        case_id: :attr:`Case.case_id`.
        rows: one dict per contact patch (one row with the error if the case failed), railway units.
        fields: pressure arrays for the NPZ store: ``p{k}_x_mm`` (nx,), ``p{k}_y_mm`` (ny,),
            ``p{k}_pressure_MPa`` (ny, nx) for each patch k that has a field.
    """

    case_id: str
    rows: list
    fields: dict


def input_columns(case: Case) -> dict:
    """The case's inputs as row columns in railway units."""
    mm = 1e3
    return {
        "case_id": case.case_id,
        "kind": case.kind,
        "method": case.method,
        "load_N": case.load,
        "rx_mm": None if case.rx is None else case.rx * mm,
        "ry_mm": None if case.ry is None else case.ry * mm,
        "wheel": case.wheel,
        "rail": case.rail,
        "shift_mm": None if case.shift is None else case.shift * mm,
        **wheelset_input_columns(case),
        "installation": json.dumps(dict(case.installation), sort_keys=True),
        "young_MPa": case.material.young_modulus / 1e6,
        "poisson": case.material.poisson_ratio,
        "rail_young_MPa": None if case.rail_material is None else case.rail_material.young_modulus / 1e6,
        "rail_poisson": None if case.rail_material is None else case.rail_material.poisson_ratio,
        "grid_cells": case.grid.cells,
        "grid_cell_mm": None if case.grid.cell is None else case.grid.cell * mm,
        "tolerance": case.grid.tolerance,
        "max_iterations": case.grid.max_iterations,
        **motion_columns(case.tangential, Installation(**dict(case.installation)).wheel_radius
                         if case.kind == "wheelset" else 1.0),
    }


def _field_arrays(result: ContactResult, patch: int) -> dict:
    f = result.pressure
    if f is None:
        return {}
    return {
        f"p{patch}_x_mm": np.asarray(f.x) * 1e3,
        f"p{patch}_y_mm": np.asarray(f.y) * 1e3,
        f"p{patch}_pressure_MPa": np.asarray(f.pressure) / 1e6,
    }


def method_options(case: Case) -> dict:
    """Keyword options of ``case.method``: grid settings, or the strip count where one is set."""
    if case.method in GRID_METHODS:
        return {"settings": case.grid.settings()}
    if case.method in STRIP_METHODS and case.strips is not None:
        return {"strips": case.strips}
    return {}


def _solve_quadratic(case: Case) -> list[tuple[ContactResult, dict]]:
    gap = QuadraticGap(case.rx, case.ry)
    problem = NormalProblem(
        gap=gap,
        e_star=case.e_star,
        load=case.load,
        curvatures=gap.curvatures,
        options={case.method: method_options(case)},
    )
    return [(solve(problem, case.method), {})]


def solve_case(case: Case) -> list[tuple[ContactResult, dict]]:
    """Solve ``case`` (raising on failure): [(ContactResult, extra row columns), ...] per patch."""
    if case.kind == "quadratic":
        return _solve_quadratic(case)
    if case.kind == "wheelset":
        return solve_wheelset_case(case, method_options(case))
    return solve_wheel_rail_case(case, method_options(case))


def worker_name() -> str:
    """host:pid of this process (which worker computed a row)."""
    return f"{socket.gethostname()}:{os.getpid()}"


def run_case(case: Case) -> CaseResult:
    """Solve one case; failures are recorded in the row, never raised.

    Returns:
        A :class:`CaseResult`: one row per contact patch with the inputs, the patch summary
        (:func:`tcontact.results.result_record` keys, centroid and cells split into
        columns), ``status`` ("ok", "not_converged", "no_contact", "invalid", "error"),
        ``error`` (message or None), ``warnings`` (the warnings raised, or None),
        ``case_wall_s`` (whole case incl. geometry [s]).
    """
    start = time.perf_counter()
    base = input_columns(case)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        status, error, solved = _solve(case)
    # Library deprecation notices (Taichi's locale call) say nothing about the case.
    messages = sorted({f"{w.category.__name__}: {w.message}" for w in caught
                       if not issubclass(w.category, (DeprecationWarning, PendingDeprecationWarning))})
    wall = time.perf_counter() - start
    common = {**base, "status": status, "error": error, "case_wall_s": wall,
              "warnings": "; ".join(messages) or None, "worker": worker_name()}
    rows: list[dict] = []
    fields: dict = {}
    for k, (result, extra) in enumerate(solved):
        rows.append({**common, "patch": k, "patches": len(solved), **result_columns(result), **extra})
        fields.update(_field_arrays(result, k))
    if not rows:
        rows.append({**common, "patch": 0, "patches": 0})
    return CaseResult(case_id=base["case_id"], rows=rows, fields=fields)


def _solve(case: Case) -> tuple[str, str | None, list]:
    """(status, error message, [(result, extra columns), ...]) of one case."""
    try:
        solved = with_loads(case, solve_case(case))
        status, error = STATUS_OK, None
        if any(extra.get("tangential_converged") is False for _, extra in solved):
            status, error = STATUS_NOT_CONVERGED, "the tangential (exact) solve did not converge"
    except NotConvergedError as exc:
        status, error = STATUS_NOT_CONVERGED, str(exc)
        solved = [(exc.result, {})] if exc.result is not None else []
    except NoContactError as exc:
        status, error, solved = STATUS_NO_CONTACT, str(exc), []
    except (InvalidInputError, DomainTooSmallError, TContactError) as exc:
        status, error, solved = STATUS_INVALID, f"{type(exc).__name__}: {exc}", []
    except Exception as exc:  # noqa: BLE001 - a study must go on; the message is kept in the row
        status, error, solved = STATUS_ERROR, f"{type(exc).__name__}: {exc}", []
    return status, error, solved


def with_loads(case: Case, solved: list[tuple[ContactResult, dict]]) -> list[tuple[ContactResult, dict]]:
    """``solved`` with each patch's tangential record (``case.tangential``) and subsurface
    maxima (``case.subsurface``) added to its extra columns, as the case asks.

    The subsurface field is the rail's (body 2's, in the rail's Poisson ratio): Love's field of
    the pressure alone, or — in a case with a tangential problem — Love's plus Cerruti's field
    of the pressure and the traction on that patch (``subsurface_load`` "p+q body 2"), so a
    study's stresses include every load it computed.
    """
    rail = case.rail_material or case.material
    option = "[subsurface] depth / --depth"
    out = []
    for result, extra in solved:
        tangential = None
        if case.tangential is not None:
            tangential = solve_patch_result(case.tangential, result, extra, case.material, rail)
            extra = {**extra, **tangential_record(tangential)}
        if case.subsurface and tangential is not None:
            extra = {**extra, **tangential_subsurface_record(
                tangential, case.subsurface, rail.poisson_ratio, body=2, option=option)}
        elif case.subsurface:
            extra = {**extra, **subsurface_record(result, case.subsurface, rail.poisson_ratio, option),
                     SUBSURFACE_LOAD_KEY: "p"}
        out.append((result, extra))
    return out


def run_cases(cases: list[Case]) -> list[CaseResult]:
    """Solve a group of cases in this process, after initialising Taichi once."""
    prepare_worker()
    return [run_case(c) for c in cases]


#: [the thread of this process that runs every one of its tasks], once
#: :func:`prepare_worker` was told so (a local pool's worker); empty until then.
_TASK_THREAD: list[int] = []


def prepare_worker(*, tasks_in_this_thread: bool = False) -> None:
    """Initialise Taichi and compile the grid kernels once per process (idempotent).

    Taichi compiles only in the thread that initialised it, and a Dask worker runs its tasks
    in pool threads that come and go: compiling every kernel instance up front, in the thread
    that initialises Taichi, keeps later tasks on other threads to calling compiled kernels.

    ``tasks_in_this_thread``: every later task of this process runs in this thread (a local
    pool's worker, whose tasks run in its main thread), so only the instances of small grids
    with the default preconditioner are loaded now (0.11 s against 0.21-0.25 s for both search
    precisions and 0.6-0.7 s for every instance, on the shared 2-core CPU); a solve that needs
    others (a large grid, another preconditioner) loads them itself, in this thread, outside
    its clock (:func:`tcontact.normal.grid.warm_up`). Later calls in this thread do nothing.
    """
    if _TASK_THREAD and _TASK_THREAD[0] == threading.get_ident():
        return
    if tasks_in_this_thread:
        warm_up(1, PRECONDITIONERS[GridSettings().preconditioner])
        _TASK_THREAD[:] = [threading.get_ident()]
    else:
        warm_up()
