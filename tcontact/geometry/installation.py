"""One wheel on one rail: rail inclination, gauge, flange-back spacing, lateral shift, roll.

Track frame (SI, m): y lateral, +y towards the field side, z positive downwards; origin at
the crown point of the un-inclined rail profile (y = 0, z = 0 of the rail profile), which
is also the centre of the inclination. The standard installation (profiles.md):
rail inclined 1:40 with the head leaning towards the track centre (−y), gauge 1435 mm
measured 14 mm below the top of the rail, flange-back spacing 1360 mm, taping line 70 mm
from the flange back, nominal wheel radius 460 mm. The taping line then lies
1360/2 + 70 − 1435/2 = 32.5 mm field-side of the rail's gauge point; a lateral shift moves
it further (+ towards the field side, which brings the flange towards the gauge face).

A rotation by angle φ in the (y, z) plane with "lift the +y side" as positive is
    y' = y cos φ + z sin φ,   z' = −y sin φ + z cos φ        (z down),
used for the rail inclination (φ = atan(inclination), about the crown) and the wheel roll
(about the taping-line point).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TypeVar

import numpy as np
from scipy.optimize import brentq

from ..errors import InvalidInputError, NoContactError
from .profiles import MM, Profile

T = TypeVar("T")


@dataclass(frozen=True)
class Installation:
    """Where the wheel sits on the rail (all lengths in m, angles in rad).

    Attributes:
        inclination: rail inclination ratio (1/40), head leaning towards the track centre.
        gauge: track gauge [m], measured ``gauge_depth`` below the top of the rail.
        gauge_depth: depth of the gauge measuring point below the top of the rail [m].
        flange_back: wheelset flange-back spacing [m].
        taping_line_offset: flange back → taping line on the wheel profile [m] (S1002: 70 mm).
        wheel_radius: nominal rolling radius at the taping line [m].
        shift: lateral shift of the wheel [m], + towards the field side.
        roll: wheel roll angle [rad] about the taping-line point, + lifts the field side.
        datum: "gauge" (default) places the taping line from the rail's gauge point as
            above; "axis" puts it on the rail axis (track y = 0) plus the shift, for
            profiles without a gauge face (circles in limit checks).
        wheel_height: track z [m] of the wheel's taping-line point (z down, origin at the
            rail crown); None (default) lowers the wheel until it touches the rail. Given,
            the contact search keeps it and reports the clearances from there; a negative
            gap anywhere (interpenetration at zero load) is an error.
    """

    inclination: float = 1.0 / 40.0
    gauge: float = 1.435
    gauge_depth: float = 14.0 * MM
    flange_back: float = 1.360
    taping_line_offset: float = 70.0 * MM
    wheel_radius: float = 0.460
    shift: float = 0.0
    roll: float = 0.0
    datum: str = "gauge"
    wheel_height: float | None = None

    def __post_init__(self) -> None:
        if self.datum not in ("gauge", "axis"):
            raise InvalidInputError(f"installation datum {self.datum!r} must be 'gauge' or 'axis'")
        for name in ("inclination", "gauge", "gauge_depth", "flange_back", "taping_line_offset",
                     "wheel_radius", "shift", "roll"):
            if not math.isfinite(getattr(self, name)):
                raise InvalidInputError(f"installation {name} = {getattr(self, name)} is not finite")
        if abs(self.inclination) > 0.2:
            raise InvalidInputError(f"rail inclination {self.inclination} must be a small ratio such as 1/40")
        if not 0.1 <= self.wheel_radius <= 1.0:
            raise InvalidInputError(
                f"wheel radius {self.wheel_radius / MM:g} mm must lie between 100 and 1000 mm"
            )
        if not (self.gauge > 0 and self.flange_back > 0 and self.gauge_depth > 0):
            raise InvalidInputError("gauge, gauge depth and flange-back spacing must be > 0")
        if abs(self.shift) > 0.1:
            raise InvalidInputError(f"lateral shift {self.shift / MM:g} mm must be within ±100 mm")
        if abs(self.roll) > 0.2:
            raise InvalidInputError(f"roll angle {self.roll} rad must be within ±0.2 rad")

    @property
    def inclination_angle(self) -> float:
        """atan(inclination) [rad]."""
        return math.atan(self.inclination)

    @property
    def taping_line_from_gauge_point(self) -> float:
        """Lateral distance gauge point → taping line at zero shift [m] (32.5 mm standard)."""
        return 0.5 * self.flange_back + self.taping_line_offset - 0.5 * self.gauge

    def shifted(self, shift: float) -> Installation:
        """The same installation with lateral shift ``shift`` [m]."""
        return replace(self, shift=shift)


def rotate(y, z, angle: float):
    """Rotate points [m] by ``angle`` [rad] ("lift the +y side" positive, z down)."""
    c, s = math.cos(angle), math.sin(angle)
    y = np.asarray(y, dtype=np.float64)
    z = np.asarray(z, dtype=np.float64)
    return y * c + z * s, -y * s + z * c


def incline(y, z, inclination: float):
    """Incline un-inclined rail points [m] by the ratio ``inclination`` about the crown."""
    return rotate(y, z, math.atan(inclination))


#: PlacedProfile.sampled's cache: placement and step -> (profile, (u, y_t, z_t)); the last few only.
_SAMPLES: dict[tuple, tuple[Profile, tuple]] = {}
#: Samplings each such cache keeps (the oldest goes first).
SAMPLINGS_KEPT = 8


def remembered_sampling(cache: dict, key: tuple, profile: Profile, compute: Callable[[], T]) -> T:
    """The value ``cache`` holds for ``key`` if it was computed for this very ``profile``
    object (its id is part of the key and may be reused), else ``compute()``, stored there
    with the last :data:`SAMPLINGS_KEPT` others."""
    hit = cache.get(key)
    if hit is not None and hit[0] is profile:
        return hit[1]
    value = compute()
    while len(cache) >= SAMPLINGS_KEPT:
        cache.pop(next(iter(cache)))
    cache[key] = (profile, value)
    return value


def clear_samples() -> None:
    """Forget the remembered profile samplings (benchmarks and tests of cold paths)."""
    _SAMPLES.clear()


@dataclass(frozen=True, eq=False)
class PlacedProfile:
    """A profile rotated by ``angle`` about its own origin, then moved by (y_offset, z_offset).

    Track coordinates of the profile point with parameter u (the profile's own y):
        y_t = y_offset + u cos φ + z(u) sin φ,   z_t = z_offset − u sin φ + z(u) cos φ.
    The map u → y_t must be monotone (true for |slope| < cot φ, i.e. everywhere but a
    vertical flange back at a large angle).
    """

    profile: Profile
    angle: float = 0.0
    y_offset: float = 0.0
    z_offset: float = 0.0

    def track_of(self, u) -> tuple[np.ndarray, np.ndarray]:
        """(y_t, z_t) [m] of profile parameters ``u`` [m]."""
        y, z = rotate(u, self.profile.z(u), self.angle)
        return y + self.y_offset, z + self.z_offset

    def sampled(self, step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(u, y_t, z_t) [m] of the whole profile every ``step`` [m] of u, each (n,), read-only.

        Remembered for the last :data:`SAMPLINGS_KEPT` placements and steps: each patch gap of
        a study samples its rail twice (the gap's frame curves and the exact gap's rail
        distances), every rail the same.
        """
        key = (type(self), id(self.profile), self.angle, self.y_offset, self.z_offset, step)
        return remembered_sampling(_SAMPLES, key, self.profile, lambda: self._sample(step))

    def _sample(self, step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p = self.profile
        u = np.linspace(p.y_min, p.y_max, int(math.ceil((p.y_max - p.y_min) / step)) + 1)
        y, z = self.track_of(u)
        for a in (u, y, z):
            a.setflags(write=False)
        return u, y, z

    @property
    def y_range(self) -> tuple[float, float]:
        """Track y of the profile's two ends [m] (sorted)."""
        a, _ = self.track_of(np.array([self.profile.y_min, self.profile.y_max]))
        return float(min(a)), float(max(a))

    def parameter(self, y_track) -> np.ndarray:
        """Profile parameter u [m] of the points at track lateral positions ``y_track`` [m]."""
        if isinstance(y_track, (float, np.floating)):
            return self._scalar_parameter(float(y_track))
        yt = np.asarray(y_track, dtype=np.float64)
        c, s = math.cos(self.angle), math.sin(self.angle)
        p = self.profile
        u = np.clip((yt - self.y_offset) / c, p.y_min, p.y_max)
        if s == 0.0:
            return u
        # Newton on y_off + u c + z(u) s = y_t, from the un-rotated guess.
        for _ in range(30):
            z, d1, _ = p.derivatives(u)
            f = self.y_offset + u * c + z * s - yt
            step = f / (c + d1 * s)
            u = np.clip(u - step, p.y_min, p.y_max)
            if np.all(np.abs(step) < 1e-13):
                break
        return u

    def _scalar_parameter(self, yt: float) -> np.float64:
        """:meth:`parameter` at one float: the same operations in floats (the contact search's
        refinement asks one point at a time, where numpy's per-call cost dominated)."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        p = self.profile
        u = min(max((yt - self.y_offset) / c, p.y_min), p.y_max)
        if s != 0.0:
            for _ in range(30):
                z, d1, _ = p.derivatives(u)
                step = float((self.y_offset + u * c + z * s - yt) / (c + d1 * s))
                u = min(max(u - step, p.y_min), p.y_max)
                if abs(step) < 1e-13:
                    break
        return np.float64(u)

    def height(self, y_track) -> np.ndarray:
        """z_t [m] at track lateral positions ``y_track`` [m]: :meth:`surface`'s first value, what
        the contact search samples and refines."""
        return self.surface(y_track)[0]

    def patch_gap(self, gap, rail: PlacedProfile):
        """The gap of a patch for this placement: ``gap`` as built from the profiles.

        That gap is exact for a wheel whose axle lies in the track's y–z plane (no yaw); a
        placement that is not (:class:`tcontact.geometry.wheelset.WheelLocus`) returns its
        own exact gap here.
        """
        return gap

    def lifted_to(self, z_offset: float) -> PlacedProfile:
        """The same placement with the vertical offset ``z_offset`` [m] (z down)."""
        return replace(self, z_offset=z_offset)

    def surface(self, y_track) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(z_t, dz_t/dy_t, u) at track lateral positions ``y_track`` [m]."""
        u = self.parameter(y_track)
        z, d1, _ = self.profile.derivatives(u)
        c, s = math.cos(self.angle), math.sin(self.angle)
        zt = self.z_offset - u * s + z * c
        if s == 0.0:
            return zt, d1, u
        with np.errstate(invalid="ignore"):
            slope = (-s + d1 * c) / (c + d1 * s)
        return zt, slope, u


def installed_rail(rail: Profile, installation: Installation) -> PlacedProfile:
    """The rail in the track frame: inclined about its crown (track origin)."""
    if rail.body != "rail":
        raise InvalidInputError(f"profile {rail.name!r} is a {rail.body}, not a rail")
    return PlacedProfile(rail, angle=installation.inclination_angle)


def gauge_point(rail: PlacedProfile, installation: Installation) -> float:
    """Track y [m] of the gauge point: gauge side (−y) of the rail, gauge_depth below its top."""
    lo, hi = rail.y_range
    y = np.linspace(lo, hi, 4001)
    z, _, _ = rail.surface(y)
    k_top = int(np.argmin(z))
    level = z[k_top] + installation.gauge_depth
    below = np.flatnonzero(z[: k_top + 1] >= level)
    if below.size == 0:
        raise InvalidInputError(
            f"rail profile {rail.profile.name!r} does not reach {installation.gauge_depth / MM:g} mm "
            "below its top on the gauge side: cannot place the gauge point"
        )
    i = int(below[-1])
    return float(brentq(lambda t: float(rail.surface(t)[0]) - level, y[i], y[i + 1], xtol=1e-13))


def taping_line_position(rail: Profile, installation: Installation) -> float:
    """Track y [m] of the wheel's taping line for ``installation`` (shift included)."""
    if installation.datum == "axis":
        return installation.shift
    placed = installed_rail(rail, installation)
    return gauge_point(placed, installation) + installation.taping_line_from_gauge_point + installation.shift


def installed_wheel(wheel: Profile, rail: Profile, installation: Installation, z_offset: float = 0.0):
    """The wheel in the track frame (taping line placed, rolled), lifted to ``z_offset`` [m]."""
    if wheel.body != "wheel":
        raise InvalidInputError(f"profile {wheel.name!r} is a {wheel.body}, not a wheel")
    y_tl = taping_line_position(rail, installation)
    return PlacedProfile(wheel, angle=installation.roll, y_offset=y_tl, z_offset=z_offset)


def overlap(a: PlacedProfile, b: PlacedProfile) -> tuple[float, float]:
    """Common track-y range [m] of two placed profiles; NoContactError if there is none."""
    lo = max(a.y_range[0], b.y_range[0])
    hi = min(a.y_range[1], b.y_range[1])
    if not hi > lo:
        raise NoContactError(
            f"the wheel ({a.y_range[0] / MM:.2f}..{a.y_range[1] / MM:.2f} mm) and the rail "
            f"({b.y_range[0] / MM:.2f}..{b.y_range[1] / MM:.2f} mm) do not overlap laterally"
        )
    return lo, hi
