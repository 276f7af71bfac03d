"""One entry point for every normal-contact method: ``solve(problem, method)``.

The registry imports the method modules and lists their adapters explicitly in
:data:`METHODS`; nothing registers itself on import. A :class:`NormalProblem`
(:mod:`.problem`, below every method) holds what any method needs: the undeformed gap, the
contact modulus, the load (or approach) and, for Hertz, the relative curvatures at the
initial contact point. The CLI and sweeps only go through :func:`solve`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

from ..errors import InvalidInputError
from ..results import ContactResult
from .grid import solve_grid
from .hertz import hertz_result
from .kik_piotrowski import KPSettings, solve_kp, solve_kpec
from .problem import NormalProblem, problem_curvatures, required_load, with_strips
from .strip import StripSettings, solve_strip

Solver = Callable[..., ContactResult]


def _hertz(problem: NormalProblem) -> ContactResult:
    return hertz_result(*problem_curvatures(problem, "hertz"), required_load(problem, "hertz"), problem.e_star)


def _hertz_table(problem: NormalProblem) -> ContactResult:
    curv = problem_curvatures(problem, "hertz-table")
    return hertz_result(*curv, required_load(problem, "hertz-table"), problem.e_star, tabulated=True)


def _grid(problem: NormalProblem, **options) -> ContactResult:
    return solve_grid(problem.gap, problem.e_star, load=problem.load, approach=problem.approach, **options)


def _strip(
    problem: NormalProblem, strips: int | None = None, settings: StripSettings | None = None, sample=None
) -> ContactResult:
    return solve_strip(
        problem.gap,
        problem.e_star,
        required_load(problem, "strip"),
        settings=with_strips(settings, StripSettings, strips),
        curvatures=problem.curvatures,
        sample=sample,
    )


def _kp(problem: NormalProblem, strips: int | None = None, settings: KPSettings | None = None, sample=None) -> ContactResult:
    return solve_kp(
        problem.gap,
        problem.e_star,
        required_load(problem, "kp"),
        settings=with_strips(settings, KPSettings, strips),
        sample=sample,
        curvatures=problem.curvatures,
    )


def _kpec(
    problem: NormalProblem, strips: int | None = None, settings: KPSettings | None = None, sample=None
) -> ContactResult:
    return solve_kpec(
        problem.gap,
        problem.e_star,
        required_load(problem, "kpec"),
        curvatures=problem.curvatures,
        settings=with_strips(settings, KPSettings, strips),
        sample=sample,
    )


#: Every method by name: ``func(problem, **options) -> ContactResult`` (read-only).
METHODS: Mapping[str, Solver] = MappingProxyType(
    {
        "hertz": _hertz,
        "hertz-table": _hertz_table,
        "grid": _grid,
        "strip": _strip,
        "kp": _kp,
        "kpec": _kpec,
    }
)


def solve(problem: NormalProblem, method: str = "grid", **options) -> ContactResult:
    """Solve ``problem`` with ``method`` (see :data:`METHODS`); options override problem.options."""
    if method not in METHODS:
        raise InvalidInputError(f"unknown method {method!r}; available: {', '.join(sorted(METHODS))}")
    merged = {**problem.options.get(method, {}), **options}
    return METHODS[method](problem, **merged)


def available_methods() -> list[str]:
    """The method names, sorted."""
    return sorted(METHODS)


__all__ = ["METHODS", "NormalProblem", "available_methods", "solve"]
