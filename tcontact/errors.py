"""Exceptions raised by tcontact.

Every error names the offending value, its unit and the rule it broke, so a caller (or
the CLI, which maps these to exit codes) can report it without guessing.
"""

from __future__ import annotations


class TContactError(Exception):
    """Base class of all tcontact errors."""


class InvalidInputError(TContactError, ValueError):
    """An input value breaks a stated rule (CLI exit status 3)."""


class UsageError(TContactError):
    """Options that cannot be honoured together, e.g. ``--rx`` with ``--wheel`` (CLI exit status 2)."""


class NoContactError(TContactError):
    """The bodies do not touch for the requested position or load (CLI exit status 3)."""


class DomainTooSmallError(TContactError):
    """Pressure reached the edge of the computational domain and enlarging it failed."""


class NotConvergedError(TContactError):
    """An iterative solver stopped at its iteration limit before meeting its tolerance.

    The partial result is kept in :attr:`result` so nothing computed so far is lost
    (CLI exit status 4).
    """

    def __init__(self, message: str, result=None):
        super().__init__(message)
        self.result = result


class GridResolutionWarning(UserWarning):
    """The grid resolves the contact patch with fewer cells than the accuracy needs."""


def require_finite_positive(name: str, value: float, unit: str) -> float:
    """Return ``float(value)`` or raise :class:`InvalidInputError` naming the rule."""
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a number in {unit}, got {value!r}") from exc
    if number != number or number in (float("inf"), float("-inf")):
        raise InvalidInputError(f"{name} = {value} {unit} is not finite; it must be a finite number")
    if number <= 0.0:
        raise InvalidInputError(f"{name} = {number:g} {unit} must be > 0")
    return number
