"""Undeformed gaps h(x, y) between two bodies, the input of every solver.

What a gap provides is stated by three protocols (:class:`typing.Protocol`, checked by
structure, not by inheritance):

* :class:`Gap`: ``__call__(x, y) -> h`` (x, y, h in m, broadcasting numpy arrays; h >= 0 with
  its minimum 0 at the initial contact point) and ``window(load, e_star, margin)``, a
  rectangle that holds the patch loaded by ``load``. Every solver needs these two.
* :class:`ApproachGap`: also ``load_for_approach(approach, e_star)``, the load [N] that gives
  an approach [m], used by the grid solver to size its domain under approach control.
* :class:`CurvedGap`: also ``curvatures``, the relative curvatures (A, B) [1/m] at the initial
  contact point, where they are known; Hertz needs them, KPEC and the strip method's start
  use them.

Geometry (profiles, wheel/rail: :class:`tcontact.geometry.gap.WheelRailGap`) builds gaps that
provide all three, as does :class:`QuadraticGap`; the solvers know nothing else about the
bodies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from .errors import InvalidInputError, require_finite_positive
from .normal.hertz import hertz_exact


@dataclass(frozen=True)
class Window:
    """Axis-aligned rectangle x_min <= x <= x_max, y_min <= y <= y_max [m]."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def __post_init__(self) -> None:
        for name in ("x_min", "x_max", "y_min", "y_max"):
            if not math.isfinite(getattr(self, name)):
                raise InvalidInputError(f"window {name} = {getattr(self, name)} m is not finite")
        if not (self.x_max > self.x_min and self.y_max > self.y_min):
            raise InvalidInputError(f"window {self} m must have x_max > x_min and y_max > y_min")

    @property
    def width(self) -> float:
        """Extent along x [m]."""
        return self.x_max - self.x_min

    @property
    def height(self) -> float:
        """Extent along y [m]."""
        return self.y_max - self.y_min

    def scaled(self, factor: float) -> Window:
        """The window enlarged by ``factor`` about its centre."""
        cx, cy = 0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max)
        hx, hy = 0.5 * factor * self.width, 0.5 * factor * self.height
        return Window(cx - hx, cx + hx, cy - hy, cy + hy)


@runtime_checkable
class Gap(Protocol):
    """An undeformed gap: what every solver needs."""

    def __call__(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """h(x, y) [m] at points x, y [m] (broadcasting), >= 0."""
        ...

    def window(self, load: float, e_star: float, margin: float = 1.25) -> Window:
        """A rectangle [m] holding the patch under ``load`` [N] for modulus ``e_star`` [Pa],
        enlarged by ``margin`` [-] over the gap's own estimate."""
        ...


@runtime_checkable
class ApproachGap(Gap, Protocol):
    """A gap that can size a domain for approach control."""

    def load_for_approach(self, approach: float, e_star: float) -> float:
        """An estimate of the load [N] that gives the rigid approach ``approach`` [m]."""
        ...


@runtime_checkable
class CurvedGap(Gap, Protocol):
    """A gap whose relative curvatures at the initial contact point are known."""

    @property
    def curvatures(self) -> tuple[float, float]:
        """Relative curvatures (A, B) [1/m]: h ≈ A x² + B y² near the initial contact point."""
        ...


def gap_curvatures(gap: Gap) -> tuple[float, float] | None:
    """The gap's relative curvatures (A, B) [1/m] where it states them (:class:`CurvedGap`), else None."""
    return gap.curvatures if isinstance(gap, CurvedGap) else None


@dataclass(frozen=True)
class QuadraticGap:
    """The Hertzian gap h = x²/(2 rx) + y²/(2 ry) [m], rx and ry the relative radii [m].

    For two crossed cylinders of radii R1 (axis along y) and R2 (axis along x) touching at
    the origin, rx = R1 and ry = R2.
    """

    rx: float
    ry: float

    def __post_init__(self) -> None:
        require_finite_positive("radius rx", self.rx, "m")
        require_finite_positive("radius ry", self.ry, "m")

    @property
    def curvatures(self) -> tuple[float, float]:
        """Relative curvatures (A, B) = (1/(2 rx), 1/(2 ry)) [1/m]."""
        return 0.5 / self.rx, 0.5 / self.ry

    def __call__(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.asarray(x) ** 2 / (2.0 * self.rx) + np.asarray(y) ** 2 / (2.0 * self.ry)

    def window(self, load: float, e_star: float, margin: float = 1.25) -> Window:
        """The Hertz ellipse for ``load`` [N] with each semi-axis times ``margin``."""
        sol = hertz_exact(*self.curvatures, load, e_star)
        hx, hy = margin * sol.semi_axis_x, margin * sol.semi_axis_y
        return Window(-hx, hx, -hy, hy)

    def load_for_approach(self, approach: float, e_star: float) -> float:
        """Hertz load [N] that gives the approach δ [m] (δ ∝ Q^(2/3)); used to size grids."""
        require_finite_positive("approach", approach, "m")
        ref = hertz_exact(*self.curvatures, 1.0, e_star)
        return (approach / ref.approach) ** 1.5
