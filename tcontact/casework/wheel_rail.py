"""Wheel/rail cases: profiles + installation + contact search -> patches -> method.

Bridges a study case (:class:`~tcontact.casework.cases.Case`, duck-typed here so this module
sits below it) to :mod:`tcontact.geometry` (:func:`tcontact.geometry.gap.solve_wheel_rail`:
contact search, one gap per patch, the load shared by one common vertical approach).
Profiles are built once per worker process and reused by every case that names them.
"""

from __future__ import annotations

import functools
import hashlib
import math
import os

from ..geometry.gap import solve_search
from ..geometry.installation import Installation
from ..geometry.options import ProfileOptions
from ..geometry.search import contact_search
from ..geometry.wheelset import WheelsetPosition, rigid_roll, solve_wheelset
from ..geometry.wheelset import clear_caches as clear_wheelset_caches
from ..tangential.wheelset import wheelset_creepages
from .tangential import kinematic_columns

MM = 1e-3


def profile_digest(name: str | None) -> str | None:
    """Content hash of a profile file, so an edited file is not taken for the old one (None: built-in)."""
    if name is None or not os.path.isfile(name):
        return None
    with open(name, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()[:16]


@functools.lru_cache(maxsize=32)
def _profile(spec: str, body: str, digest: str | None, options: tuple = ()):
    """The profile named ``spec`` (built-in name or file) read with ``options`` (option pairs);
    ``digest`` keys edited files apart."""
    return ProfileOptions.from_pairs(options).load(spec, body)


def installation_of(case) -> Installation:
    """The :class:`tcontact.geometry.installation.Installation` of ``case`` (its shift included)."""
    return Installation(**dict(case.installation), shift=case.shift)


def profiles_of(case) -> tuple:
    """(wheel, rail) :class:`tcontact.geometry.profiles.Profile` of a wheel/rail or wheelset ``case``."""
    profile_options = dict(case.profile_options)
    wheel = _profile(case.wheel, "wheel", profile_digest(case.wheel), profile_options.get("wheel", ()))
    rail = _profile(case.rail, "rail", profile_digest(case.rail), profile_options.get("rail", ()))
    return wheel, rail


@functools.lru_cache(maxsize=8)
def _search(wheel, rail, installation: Installation):
    """The contact search of a placement, shared by the load steps of a study (immutable inputs)."""
    return contact_search(wheel, rail, installation)


@functools.lru_cache(maxsize=64)
def _rigid_roll(wheel, rail, track: Installation, y: float, yaw: float) -> float:
    """:func:`rigid_roll`, shared by the load steps of a study at one (y, yaw)."""
    return rigid_roll(wheel, rail, track, y, yaw)


def clear_caches() -> None:
    """Forget every cached search, roll and profile table of this worker (cold-path checks)."""
    _search.cache_clear()
    _rigid_roll.cache_clear()
    clear_wheelset_caches()


def solve_wheel_rail_case(case, options: dict) -> list:
    """[(ContactResult, extra row columns), ...], one per loaded contact patch of ``case``.

    ``options``: keyword options of the method (grid ``settings``, strip ``strips``). The
    same as :func:`tcontact.geometry.gap.solve_wheel_rail`, with the contact search cached.
    """
    wheel, rail = profiles_of(case)
    result = solve_search(
        _search(wheel, rail, installation_of(case)),
        load=case.load,
        e_star=case.e_star,
        method=case.method,
        **options,
    )
    return patch_columns(result)


def patch_columns(result) -> list:
    """[(ContactResult, extra row columns), ...] of a :class:`tcontact.geometry.gap.WheelRailResult`."""
    totals = {
        "vertical_force_N": result.vertical_force,
        "lateral_force_N": result.lateral_force,
        "approach_vertical_mm": result.approach / MM,
    }
    out = []
    for patch, res in zip(result.patches, result.results):
        point = patch.point
        a, b = patch.gap.curvatures
        out.append(
            (
                res,
                {
                    **totals,
                    "contact_y_rail_mm": point.y_rail / MM,
                    "contact_y_wheel_mm": point.y_wheel / MM,
                    "contact_angle_deg": math.degrees(point.contact_angle),
                    "rolling_radius_mm": point.rolling_radius / MM,
                    "rx_patch_mm": 0.5 / a / MM if a > 0 else None,
                    "ry_patch_mm": 0.5 / b / MM if b > 0 else None,
                    "curvature_trusted": bool(point.curvature_trusted),
                },
            )
        )
    return out


def wheelset_input_columns(case) -> dict:
    """The wheelset position of ``case`` as row columns (None for other kinds; roll None when auto)."""
    if case.wheelset is None:
        return {"y_mm": None, "yaw_rad": None, "roll_rad": None, "roll_auto": None}
    y, yaw, roll = case.wheelset
    return {"y_mm": y / MM, "yaw_rad": yaw, "roll_rad": roll, "roll_auto": roll is None}


def wheelset_position(case) -> WheelsetPosition:
    """The :class:`WheelsetPosition` of a wheelset ``case``; roll None -> the rigid wheelset's
    roll (:func:`tcontact.geometry.wheelset.rigid_roll`, both wheels touch)."""
    y, yaw, roll = case.wheelset
    if roll is None:
        wheel, rail = profiles_of(case)
        roll = _rigid_roll(wheel, rail, Installation(**dict(case.installation)), y, yaw)
    return WheelsetPosition(y, yaw, roll)


def solve_wheelset_case(case, options: dict) -> list:
    """[(ContactResult, extra row columns), ...]: both wheels of a wheelset ``case``, right then
    left, each wheel's patches in order, under the vertical wheel load ``case.load``.

    The extra columns hold what :func:`tcontact.geometry.wheelset.wheelset_records` reports:
    ``side``, the contact reference point in track coordinates (``x/y/z_contact_mm``), the
    wheel's vertical and lateral force (track y, + to the right) and the position (with the
    roll actually used, also when it came from ``roll = "auto"``).
    """
    wheel, rail = profiles_of(case)
    position = wheelset_position(case)
    track = Installation(**dict(case.installation))
    results = solve_wheelset(wheel, rail, track, position, load=case.load, e_star=case.e_star,
                             method=case.method, **options)
    where = {"y_mm": position.y / MM, "yaw_rad": position.yaw, "roll_rad": position.roll}
    spec = getattr(case, "tangential", None)
    motion = spec.wheelset_motion(track.wheel_radius) if spec is not None else None
    creepages = (wheelset_creepages(results, motion, wheel=wheel, rail=rail, track=track, position=position)
                 if motion is not None else {})
    out = []
    for result in results:
        side = {"side": result.side, "lateral_force_N": result.lateral_force, **where}
        for k, ((res, extra), (x, y, z)) in enumerate(zip(patch_columns(result.solution),
                                                           result.contact_points_track())):
            kinematic = kinematic_columns(creepages[(result.side, k)]) if motion is not None else {}
            out.append((res, {**extra, **side, "x_contact_mm": x / MM, "y_contact_mm": y / MM,
                              "z_contact_mm": z / MM, **kinematic}))
    return out
