"""One entry point for every normal-contact method: ``solve(problem, method)``.

A :class:`NormalProblem` holds what any method needs: the undeformed gap, the contact
modulus, the load (or approach) and, for Hertz, the relative curvatures at the initial
contact point. Methods register themselves in :data:`METHODS` by name; the CLI and sweeps
only go through :func:`solve`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..errors import InvalidInputError
from ..results import ContactResult


@dataclass(frozen=True)
class NormalProblem:
    """A normal contact problem of one patch.

    Attributes:
        gap: undeformed gap h(x, y) [m] (see :mod:`tcontact.gaps`).
        e_star: contact modulus E* [Pa].
        load: normal force Q [N] (None for approach control).
        approach: rigid approach δ [m] (None for load control).
        curvatures: relative curvatures (A, B) [1/m] at the initial contact point, for Hertz
            (None if the gap has no meaningful quadratic approximation).
        options: per-method keyword options, e.g. {"grid": {"settings": GridSettings(...)}}.
    """

    gap: object
    e_star: float
    load: float | None = None
    approach: float | None = None
    curvatures: tuple[float, float] | None = None
    options: dict = field(default_factory=dict)


Solver = Callable[..., ContactResult]
METHODS: dict[str, Solver] = {}


def register(name: str) -> Callable[[Solver], Solver]:
    """Decorator: make ``func(problem, **options) -> ContactResult`` available as ``name``."""

    def deco(func: Solver) -> Solver:
        METHODS[name] = func
        return func

    return deco


def solve(problem: NormalProblem, method: str = "grid", **options) -> ContactResult:
    """Solve ``problem`` with ``method`` (see :data:`METHODS`); options override problem.options."""
    _load_builtin_methods()
    if method not in METHODS:
        raise InvalidInputError(f"unknown method {method!r}; available: {', '.join(sorted(METHODS))}")
    merged = {**problem.options.get(method, {}), **options}
    return METHODS[method](problem, **merged)


def available_methods() -> list[str]:
    _load_builtin_methods()
    return sorted(METHODS)


def _curvatures(problem: NormalProblem, method: str) -> tuple[float, float]:
    curv = problem.curvatures
    if curv is None:
        curv = getattr(problem.gap, "curvatures", None)
    if curv is None:
        raise InvalidInputError(f"method {method!r} needs the relative curvatures A, B of the problem")
    return curv


def required_load(problem: NormalProblem, method: str) -> float:
    """The problem's load [N]; a load-controlled ``method`` refuses approach control."""
    if problem.load is None:
        raise InvalidInputError(f"method {method!r} is load controlled: give a load in N")
    return problem.load


@register("hertz")
def _hertz(problem: NormalProblem) -> ContactResult:
    from .hertz import hertz_result

    return hertz_result(*_curvatures(problem, "hertz"), required_load(problem, "hertz"), problem.e_star)


@register("hertz-table")
def _hertz_table(problem: NormalProblem) -> ContactResult:
    from .hertz import hertz_result

    curv = _curvatures(problem, "hertz-table")
    return hertz_result(*curv, required_load(problem, "hertz-table"), problem.e_star, tabulated=True)


@register("grid")
def _grid(problem: NormalProblem, **options) -> ContactResult:
    from .grid import solve_grid

    return solve_grid(problem.gap, problem.e_star, load=problem.load, approach=problem.approach, **options)


_BUILTIN_MODULES = ("tcontact.normal.strip", "tcontact.normal.kik_piotrowski")


def _load_builtin_methods() -> None:
    """Import optional method modules that register themselves (strip methods)."""
    import importlib

    for name in _BUILTIN_MODULES:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
