"""Wheel and rail profile cross-sections with the contact points, in mm, up = up.

Takes plain arrays so it does not depend on :mod:`tcontact.geometry`: lateral y and
vertical z [m] in one common (track) frame with z positive downwards — the convention of
the profile files (``reference/profiles.md``). A rerun 2D view draws its y axis downwards,
so (y, z) go in unchanged and the rail head is drawn at the bottom, the wheel above it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import rerun as rr

from ..errors import InvalidInputError
from . import entities as ent
from .stream import resolve

PROFILE_COLORS = {"wheel": (230, 160, 60), "rail": (140, 180, 255)}


def _points_mm(name: str, y, z) -> np.ndarray:
    y = np.asarray(y, dtype=np.float64).ravel()
    z = np.asarray(z, dtype=np.float64).ravel()
    if y.shape != z.shape or y.size < 2:
        raise InvalidInputError(
            f"profile {name!r}: y and z must be arrays of the same length >= 2 (m), got {y.size} and {z.size}"
        )
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise InvalidInputError(f"profile {name!r}: y and z must be finite lengths in m")
    return np.column_stack((y, z)) * 1e3


def log_profiles(
    profiles: Mapping[str, tuple[np.ndarray, np.ndarray]],
    recording: rr.RecordingStream | None = None,
    *,
    contact_points: np.ndarray | None = None,
    labels: list[str] | None = None,
    static: bool = True,
) -> None:
    """Log profile cross-sections and contact points.

    Args:
        profiles: name → (y, z), each shape (n,) [m], z positive downwards, e.g.
            ``{"wheel": (yw, zw), "rail": (yr, zr)}``; logged at ``profiles/{name}``.
        recording: the caller's stream (None: the active one).
        contact_points: (y, z) of the contact points [m], shape (k, 2).
        labels: one label per contact point (e.g. "patch 1").
        static: static (one position) or at the stream's current time (a sweep).
    """
    rec = resolve(recording)
    if rec is None:
        return
    for name, (y, z) in profiles.items():
        rec.log(
            f"{ent.PROFILES}/{ent.part(name)}",
            rr.LineStrips2D(
                [_points_mm(name, y, z)],
                colors=[PROFILE_COLORS.get(name.rsplit("_", 1)[-1], (200, 200, 200))],
                radii=rr.Radius.ui_points(1.5),
                labels=[name],
            ),
            static=static,
        )
    if contact_points is not None:
        pts = np.asarray(contact_points, dtype=np.float64).reshape(-1, 2)
        if not np.all(np.isfinite(pts)):
            raise InvalidInputError("contact points must be finite (y, z) pairs in m")
        if labels is not None and len(labels) != len(pts):
            raise InvalidInputError(f"{len(labels)} labels for {len(pts)} contact points")
        rec.log(
            f"{ent.PROFILES}/contact_points",
            rr.Points2D(pts * 1e3, colors=[(255, 60, 60)], radii=rr.Radius.ui_points(5.0), labels=labels),
            static=static,
        )


def placed_profile_points(placed, samples: int = 800) -> tuple[np.ndarray, np.ndarray]:
    """Track (y, z) [m] of a placed profile (``tcontact.geometry`` ``PlacedProfile``), shape (samples,).

    Duck-typed (``placed.profile.y_min/y_max``, ``placed.track_of(u)``) so that this module
    does not import the geometry package.
    """
    u = np.linspace(placed.profile.y_min, placed.profile.y_max, samples)
    y, z = placed.track_of(u)
    return np.asarray(y, dtype=np.float64), np.asarray(z, dtype=np.float64)


def log_contact_search(
    search,
    recording: rr.RecordingStream | None = None,
    *,
    samples: int = 800,
    static: bool = True,
) -> None:
    """Log a ``tcontact.geometry`` contact search: wheel and rail in the track frame, its points.

    ``search`` needs ``.wheel`` and ``.rail`` (placed profiles, the wheel lowered onto the
    rail) and ``.points`` (each with ``y_track``, ``z_track`` [m] and ``index``). Logged
    through :func:`log_profiles` at ``profiles/wheel``, ``profiles/rail`` and
    ``profiles/contact_points`` (labels "point 0", "point 1", …; 0 touches).
    """
    rec = resolve(recording)
    if rec is None:
        return
    profiles = {
        "rail": placed_profile_points(search.rail, samples),
        "wheel": placed_profile_points(search.wheel, samples),
    }
    points = [(p.y_track, p.z_track) for p in search.points]
    labels = [f"point {p.index}" for p in search.points]
    log_profiles(
        profiles,
        rec,
        contact_points=np.array(points) if points else None,
        labels=labels if points else None,
        static=static,
    )


def log_wheelset_profiles(wheels, recording: rr.RecordingStream | None = None, *, samples: int = 800) -> None:
    """Log both wheels and rails of a wheelset with their contact points in track coordinates.

    ``wheels``: ``tcontact.geometry.wheelset.WheelResult`` objects (duck-typed: ``side``,
    ``sign``, ``rail_crown_y`` [m] and ``solution.search`` with the placed wheel and rail of
    that side's wheel frame). Track y = sign · (rail crown y + wheel-frame y), so the left
    side, solved mirrored, is drawn where it is. Entities ``profiles/{side}_wheel``,
    ``profiles/{side}_rail`` and ``profiles/contact_points`` (labels "right point 0", …).
    """
    profiles, points, labels = {}, [], []
    for wheel in wheels:
        search = wheel.solution.search
        for body in ("wheel", "rail"):
            y, z = placed_profile_points(getattr(search, body), samples)
            profiles[f"{wheel.side}_{body}"] = (wheel.sign * (wheel.rail_crown_y + y), z)
        for p in search.points:
            points.append((wheel.sign * (wheel.rail_crown_y + p.y_track), p.z_track))
            labels.append(f"{wheel.side} point {p.index}")
    log_profiles(profiles, recording, contact_points=np.array(points) if points else None,
                 labels=labels if points else None)
