"""The tangential problem in a study: creep-force curves and creep forces of wheelset positions.

A study's ``[tangential]`` section (or ``tcontact sweep --friction ...``) solves the
tangential problem (:func:`tcontact.tangential.solve_tangential`) on every patch of every
case. Its creepage axes ``creepage_long`` (ξ [-]), ``creepage_lat`` (η [-]) and ``spin``
(φ, bare numbers in 1/mm) and its ``method`` (exact, fastsim, both or a list) are swept like
the ``[sweep]`` axes: one case per value. ``friction`` (μ) is one value. A wheelset study may
give ``speed`` (m/s, km/h, mm/s), ``pitch_rate`` (rad/s, default V/r0), ``yaw_rate`` and
``lateral_velocity`` instead: each patch then gets its kinematic creepages
(:mod:`tcontact.tangential.kinematics`), which a given creepage axis replaces::

    [tangential]
    method = ["exact", "fastsim"]
    friction = 0.3
    creepage_long = "0:0.01:0.001"
    creepage_lat = 0
    spin = 0                      # 1/mm
    cells_per_semi_axis = 16      # Hertz patches sampled on a grid (the exact solver's cost)
    # speed = "20m/s"             # wheelset studies: kinematic creepages per patch

The rows get the keys of :data:`tcontact.results.TANGENTIAL_FIELDS` (``fx_N``, ``fy_N``,
``mz_Nmm``, ..., in each patch's contact plane) and the motion's input columns.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from ..errors import InvalidInputError
from ..materials import Material
from ..results import ContactResult
from ..tangential import TANGENTIAL_METHODS, Creepage, TangentialResult, solve_tangential
from ..tangential.kinematics import WheelsetMotion
from ..tangential.records import pair_settings, tangential_record
from ..units import parse_quantity, parse_values

TANGENTIAL_KEYS = ("method", "friction", "creepage_long", "creepage_lat", "spin", "cells_per_semi_axis",
                   "speed", "pitch_rate", "yaw_rate", "lateral_velocity")
MOTION_KEYS = ("speed", "pitch_rate", "yaw_rate", "lateral_velocity")
#: Row columns of the wheelset motion of a case (None for other cases).
MOTION_COLUMNS: tuple[tuple[str, str], ...] = (
    ("speed_m_s", "float64"),
    ("pitch_rate_rad_s", "float64"),
    ("yaw_rate_rad_s", "float64"),
    ("lateral_velocity_m_s", "float64"),
)


@dataclass(frozen=True)
class TangentialSpec:
    """The tangential problem of one case (SI).

    Attributes:
        method: "exact" or "fastsim".
        friction: μ [-].
        xi, eta: creepages [-]; phi: spin [1/m]; None: the kinematic value (wheelset with a
            speed) or 0.
        cells_per_semi_axis: grid of a Hertz patch (:class:`tcontact.tangential.TangentialSettings`).
        motion: (V [m/s], ω [rad/s] or None = V/r0, ψ̇ [rad/s], ẏ [m/s]) of a wheelset case, or None.
    """

    method: str
    friction: float
    xi: float | None = None
    eta: float | None = None
    phi: float | None = None
    cells_per_semi_axis: int = 16
    motion: tuple[float, float | None, float, float] | None = None

    def wheelset_motion(self, nominal_radius: float) -> WheelsetMotion | None:
        """The :class:`WheelsetMotion` (pitch rate V/r0 where not given), or None."""
        if self.motion is None:
            return None
        v, omega, yaw_rate, lateral = self.motion
        return WheelsetMotion(v, v / nominal_radius if omega is None else omega, yaw_rate, lateral)

    def creepage(self, kinematic: Creepage | None) -> Creepage:
        """The creepages solved: the given ones, else the kinematic ones, else 0."""
        base = kinematic or Creepage()
        return Creepage(base.xi if self.xi is None else self.xi, base.eta if self.eta is None else self.eta,
                        base.phi if self.phi is None else self.phi)


@dataclass(frozen=True)
class TangentialStudy:
    """A study's ``[tangential]`` section: the swept values (SI) and the fixed ones."""

    methods: tuple[str, ...]
    friction: float
    xi: tuple[float | None, ...] = (None,)
    eta: tuple[float | None, ...] = (None,)
    phi: tuple[float | None, ...] = (None,)
    cells_per_semi_axis: int = 16
    motion: tuple[float, float | None, float, float] | None = None

    def specs(self) -> list[TangentialSpec]:
        """One :class:`TangentialSpec` per combination of method, ξ, η and φ."""
        return [TangentialSpec(m, self.friction, xi, eta, phi, self.cells_per_semi_axis, self.motion)
                for m, xi, eta, phi in itertools.product(self.methods, self.xi, self.eta, self.phi)]

    def swept(self) -> dict[str, tuple]:
        """Row column -> values of the axes with more than one value (railway units)."""
        axes = {"creepage_long": self.xi, "creepage_lat": self.eta,
                "spin_per_mm": tuple(None if p is None else p * 1e-3 for p in self.phi),
                "tangential_method": self.methods}
        return {k: v for k, v in axes.items() if len(v) > 1}

    def definition(self) -> dict:
        return {"methods": list(self.methods), "friction": self.friction, "creepage_long": list(self.xi),
                "creepage_lat": list(self.eta), "spin_per_m": list(self.phi),
                "cells_per_semi_axis": self.cells_per_semi_axis, "motion_SI": self.motion}


def _methods(value) -> tuple[str, ...]:
    items = value if isinstance(value, (list, tuple)) else str(value).split(",")
    names = []
    for item in items:
        name = str(item).strip()
        names += list(TANGENTIAL_METHODS) if name == "both" else [name]
    for name in names:
        if name not in TANGENTIAL_METHODS:
            raise InvalidInputError(f"[tangential] method {name!r} must be exact, fastsim or both (--tangential)")
    if len(set(names)) != len(names) or not names:
        raise InvalidInputError(f"[tangential] method = {value!r} names no method or one twice")
    return tuple(names)


def _axis(section: dict, key: str, kind: str, what: str) -> tuple[float | None, ...]:
    return parse_values(section[key], kind, what) if key in section else (None,)


def _motion(section: dict, kind: str) -> tuple[float, float | None, float, float] | None:
    given = [k for k in MOTION_KEYS if k in section]
    if not given:
        return None
    if kind != "wheelset":
        raise InvalidInputError(f"[tangential] {', '.join(given)} apply to wheelset studies (y, yaw), "
                                "not to this study: give creepage_long / creepage_lat / spin")
    if "speed" not in section:
        raise InvalidInputError(f"[tangential] {', '.join(given)} need speed (e.g. speed = \"20m/s\", --speed)")
    v = parse_quantity(section["speed"], "speed", "[tangential] speed / --speed")
    omega = (parse_quantity(section["pitch_rate"], "angular_rate", "[tangential] pitch_rate / --pitch-rate")
             if "pitch_rate" in section else None)
    yaw_rate = parse_quantity(section.get("yaw_rate", 0), "angular_rate", "[tangential] yaw_rate / --yaw-rate")
    lateral = parse_quantity(section.get("lateral_velocity", 0), "speed", "[tangential] lateral_velocity")
    WheelsetMotion(v, 1.0 if omega is None else omega, yaw_rate, lateral)  # refuses V <= 0, non-finite
    return v, omega, yaw_rate, lateral


def tangential_study(section: dict, kind: str) -> TangentialStudy:
    """Validate a ``[tangential]`` mapping (module doc) of a study of ``kind``."""
    unknown = sorted(set(section) - set(TANGENTIAL_KEYS))
    if unknown:
        raise InvalidInputError(f"unknown key(s) {', '.join(map(repr, unknown))} in [tangential]; "
                                f"allowed: {', '.join(TANGENTIAL_KEYS)}")
    if "friction" not in section:
        raise InvalidInputError("[tangential] needs friction (Coulomb's μ, e.g. friction = 0.3; --friction)")
    mu = parse_quantity(section["friction"], "ratio", "[tangential] friction / --friction")
    if not (math.isfinite(mu) and mu > 0.0):
        raise InvalidInputError(f"[tangential] friction = {section['friction']!r} must be > 0")
    motion = _motion(section, kind)
    xi = _axis(section, "creepage_long", "ratio", "[tangential] creepage_long / --creepage-long")
    eta = _axis(section, "creepage_lat", "ratio", "[tangential] creepage_lat / --creepage-lat")
    phi = _axis(section, "spin", "inverse_length", "[tangential] spin [1/mm] / --spin")
    if motion is None and (xi, eta, phi) == ((None,), (None,), (None,)):
        raise InvalidInputError("[tangential] needs creepages: creepage_long, creepage_lat and/or spin "
                                "(--creepage-long ...), or speed in a wheelset study")
    cells = section.get("cells_per_semi_axis", 16)
    if isinstance(cells, bool) or not isinstance(cells, (int, str)) or not str(cells).isdigit() or int(cells) < 1:
        raise InvalidInputError(f"[tangential] cells_per_semi_axis = {cells!r} must be an integer >= 1")
    return TangentialStudy(_methods(section.get("method", "exact")), mu, xi, eta, phi, int(cells), motion)


def motion_columns(spec: TangentialSpec | None, nominal_radius: float) -> dict:
    """The :data:`MOTION_COLUMNS` of a case (the pitch rate used, also when it is V/r0)."""
    motion = spec.wheelset_motion(nominal_radius) if spec is not None else None
    if motion is None:
        return {name: None for name, _ in MOTION_COLUMNS}
    return {"speed_m_s": motion.speed, "pitch_rate_rad_s": motion.pitch_rate, "yaw_rate_rad_s": motion.yaw_rate,
            "lateral_velocity_m_s": motion.lateral_velocity}


def kinematic_columns(creepage: Creepage) -> dict:
    """A patch's kinematic creepages as the row's creepage columns (the tangential record's names)."""
    return {"creepage_long": creepage.xi, "creepage_lat": creepage.eta, "spin_per_mm": creepage.phi * 1e-3}


def solve_patch_result(
    spec: TangentialSpec, normal: ContactResult, extra: dict, body1: Material, body2: Material
) -> TangentialResult:
    """The tangential solution of one patch for the study's ``spec``.

    The kinematic creepages, where the patch has them, are in ``extra`` (:func:`kinematic_columns`).
    """
    kinematic = None
    if extra.get("creepage_long") is not None:
        kinematic = Creepage(extra["creepage_long"], extra["creepage_lat"], extra["spin_per_mm"] * 1e3)
    settings = pair_settings(body1, body2, cells_per_semi_axis=spec.cells_per_semi_axis)
    return solve_tangential(normal, spec.creepage(kinematic), spec.friction, spec.method, settings)


def solve_patch(spec: TangentialSpec, normal: ContactResult, extra: dict, body1: Material, body2: Material) -> dict:
    """The tangential record (:func:`tcontact.tangential.records.tangential_record`) of one patch."""
    return tangential_record(solve_patch_result(spec, normal, extra, body1, body2))
