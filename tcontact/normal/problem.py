"""The normal contact problem of one patch, and the checks every method shares.

This module sits below every method module (:mod:`.hertz`, :mod:`.grid`, :mod:`.strip`,
:mod:`.kik_piotrowski`) and below the registry (:mod:`.methods`), so that none of them
imports another to reach the problem type.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TypeVar

from ..errors import InvalidInputError
from ..gaps import Gap, gap_curvatures


@dataclass(frozen=True)
class NormalProblem:
    """A normal contact problem of one patch.

    Attributes:
        gap: undeformed gap h(x, y) [m] (a :class:`tcontact.gaps.Gap`).
        e_star: contact modulus E* [Pa].
        load: normal force Q [N] (None for approach control).
        approach: rigid approach δ [m] (None for load control).
        curvatures: relative curvatures (A, B) [1/m] at the initial contact point, for Hertz
            (None: taken from the gap where it states them, see :class:`tcontact.gaps.CurvedGap`).
        options: per-method keyword options, e.g. {"grid": {"settings": GridSettings(...)}}.
    """

    gap: Gap
    e_star: float
    load: float | None = None
    approach: float | None = None
    curvatures: tuple[float, float] | None = None
    options: dict = field(default_factory=dict)


def problem_curvatures(problem: NormalProblem, method: str) -> tuple[float, float]:
    """The problem's curvatures (A, B) [1/m], else the gap's; refused if neither states them."""
    curv = problem.curvatures if problem.curvatures is not None else gap_curvatures(problem.gap)
    if curv is None:
        raise InvalidInputError(f"method {method!r} needs the relative curvatures A, B of the problem")
    return curv


def required_load(problem: NormalProblem, method: str) -> float:
    """The problem's load [N]; a load-controlled ``method`` refuses approach control."""
    if problem.load is None:
        raise InvalidInputError(f"method {method!r} is load controlled: give a load in N")
    return problem.load


S = TypeVar("S")


def with_strips(settings: S | None, default: type[S], strips: int | None) -> S:
    """``settings`` (or ``default()`` when None) with its ``strips`` replaced when given."""
    settings = default() if settings is None else settings
    return settings if strips is None else replace(settings, strips=strips)


__all__ = ["NormalProblem", "problem_curvatures", "required_load", "with_strips"]
