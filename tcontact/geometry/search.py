"""Contact search: every local minimum of the vertical gap between wheel and rail.

With the wheel placed laterally (:mod:`tcontact.geometry.installation`) the vertical gap
in the track frame is g(y) = z_rail(y) − z_wheel(y) (z down, wheel above the rail). The
wheel is lowered until min g = 0: that minimum is the contact point; every other local
minimum is a potential second contact point with its clearance g > 0 (two-point contact
shows as a second point of small clearance). Minima are found on a fine sampling of the
common lateral range (default 0.01 mm) with a prominence threshold that ignores
numerical ripples, then refined by a bounded scalar minimisation.

At each point: contact angle γ = atan(−dz_rail/dy) in the track frame (+ where the rail
surface falls towards the gauge side, so flange contact has γ ≈ 60–70°), the rolling
radius r = R0 + F(u_wheel) and the signed lateral radii of wheel and rail (profiles.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import InvalidInputError, NoContactError
from .installation import (
    Installation,
    PlacedProfile,
    clear_samples,
    installed_rail,
    installed_wheel,
    overlap,
    remembered_sampling,
)
from .minima import prominent_minima
from .profiles import MM, Profile


@dataclass(frozen=True)
class ContactPoint:
    """One local minimum of the vertical gap (SI: m, rad).

    Attributes:
        index: 0 for the touching point, then by increasing clearance.
        y_track, z_track: position of the rail point in the track frame [m].
        y_wheel: wheel profile coordinate (from the taping line, + field side) [m].
        y_rail: rail profile coordinate (un-inclined rail, from its axis) [m].
        contact_angle: γ [rad], angle of the common tangent with the track's y axis.
        rolling_radius: wheel radius at the point, R0 + F(y_wheel) [m].
        wheel_radius: signed lateral radius of the wheel profile [m] (+ convex).
        rail_radius: signed lateral radius of the rail profile [m] (+ convex).
        clearance: vertical gap at the point [m] (0 for the touching point).
        basin: track-y range [m] around the point up to the neighbouring gap maxima.
        curvature_trusted: False where a point profile's curvature is not trustworthy.
    """

    index: int
    y_track: float
    z_track: float
    y_wheel: float
    y_rail: float
    contact_angle: float
    rolling_radius: float
    wheel_radius: float
    rail_radius: float
    clearance: float
    basin: tuple[float, float]
    curvature_trusted: bool = True

    @property
    def curvatures(self) -> tuple[float, float]:
        """Hertz relative curvatures (A, B) [1/m]: A = cos γ/(2 r), B = ½(1/R_w + 1/R_r).

        The wheel's longitudinal curvature at a point whose normal is tilted by γ is
        cos γ / r (Meusnier's theorem on the circle of radius r about the axle); the rail is
        straight along x.
        """
        a = 0.5 * math.cos(self.contact_angle) / self.rolling_radius
        b = 0.5 * (_inv(self.wheel_radius) + _inv(self.rail_radius))
        return a, b

    def record(self, shift: float | None = None) -> dict:
        """JSON-ready row in mm and degrees."""
        row = {} if shift is None else {"shift_mm": shift / MM}
        row.update(
            point=self.index,
            y_track_mm=self.y_track / MM,
            y_wheel_mm=self.y_wheel / MM,
            y_rail_mm=self.y_rail / MM,
            contact_angle_deg=math.degrees(self.contact_angle),
            rolling_radius_mm=self.rolling_radius / MM,
            wheel_radius_mm=self.wheel_radius / MM,
            rail_radius_mm=self.rail_radius / MM,
            clearance_mm=self.clearance / MM,
            curvature_trusted=self.curvature_trusted,
        )
        return row


#: The name used by the solver layer.
ContactPointInfo = ContactPoint


def _inv(r: float) -> float:
    return 0.0 if math.isinf(r) else 1.0 / r


@dataclass(frozen=True, eq=False)
class ContactSearch:
    """Result of :func:`contact_search`.

    Attributes:
        points: contact points, the touching one first, then by clearance.
        installation: the installation searched.
        wheel, rail: the placed profiles (wheel lowered onto the rail).
        y: sampled track y [m], shape (n,); gap: vertical gap there [m], shape (n,).
        gaps: the patch gaps built from this search so far, by (point index, basin)
            (:func:`tcontact.geometry.gap.search_gap`): the cases of a load sweep share them.
    """

    points: tuple[ContactPoint, ...]
    installation: Installation
    wheel: PlacedProfile
    rail: PlacedProfile
    y: np.ndarray = field(repr=False)
    gap: np.ndarray = field(repr=False)
    gaps: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def contact(self) -> ContactPoint:
        """The touching point."""
        return self.points[0]

    def gap_at(self, y) -> np.ndarray:
        """Vertical gap [m] at track y [m] (wheel lowered onto the rail)."""
        return self.rail.height(y) - self.wheel.height(y)


def contact_search(
    wheel: Profile,
    rail: Profile,
    installation: Installation | None = None,
    *,
    step: float = 0.01 * MM,
    prominence: float = 1e-4 * MM,
) -> ContactSearch:
    """Find every local minimum of the vertical wheel/rail gap.

    Args:
        wheel, rail: profiles (wheel: radius increase F(y); rail un-inclined).
        installation: where the wheel sits (default: the standard one, zero shift).
        step: lateral sampling step of the search [m].
        prominence: minima shallower than this (relative to the lower neighbouring
            maximum) are numerical ripples and are ignored [m].

    Raises:
        NoContactError: the profiles do not overlap, or the gap's minimum lies at the end of
            their common range (the wheel would touch beyond the profiles).
    """
    installation = installation or Installation()
    rail_t = installed_rail(rail, installation)
    wheel_t = installed_wheel(wheel, rail, installation)
    return search_placed(wheel_t, rail_t, installation, step=step, prominence=prominence)


def search_placed(
    wheel_t: PlacedProfile,
    rail_t: PlacedProfile,
    installation: Installation,
    *,
    step: float = 0.01 * MM,
    prominence: float = 1e-4 * MM,
) -> ContactSearch:
    """:func:`contact_search` for a wheel and a rail already placed in the track frame.

    ``wheel_t`` is any placed wheel curve with the interface of :class:`PlacedProfile`
    (``profile``, ``track_of``, ``surface``, ``height``, ``y_range``, ``lifted_to``): the installed
    wheel profile, or the contact locus of a yawed wheelset's wheel.
    """
    wheel, rail = wheel_t.profile, rail_t.profile
    y, g, peaks, refined = _minima(wheel_t, rail_t, installation, step, prominence)
    g0 = _lowering(min(v for _, v in refined), y, g, installation)
    # Basins: from each minimum to the highest gap between it and its neighbouring minima.
    bounds = [0, *(int(a + np.argmax(g[a : b + 1])) for a, b in zip(peaks, peaks[1:])), y.size - 1]
    wheel_low = wheel_t.lifted_to(g0)
    points = [
        _point(wheel, rail, rail_t, wheel_low, installation, yc, max(gc - g0, 0.0),
               (float(y[bounds[j]]), float(y[bounds[j + 1]])))
        for j, (yc, gc) in enumerate(refined)
    ]
    points.sort(key=lambda p: (p.clearance, p.y_track))
    points = [_with_index(p, i) for i, p in enumerate(points)]
    return ContactSearch(tuple(points), installation, wheel_low, rail_t, y, g - g0)


def placed_drop(
    wheel_t: PlacedProfile,
    rail_t: PlacedProfile,
    installation: Installation,
    *,
    step: float = 0.01 * MM,
    prominence: float = 1e-4 * MM,
) -> float:
    """The vertical offset [m] by which :func:`search_placed` lowers ``wheel_t`` onto the rail.

    The same minima and refinement as the full search (so the same value), without the
    contact points: what a wheelset's roll search needs from each of its many searches.
    """
    y, g, _, refined = _minima(wheel_t, rail_t, installation, step, prominence)
    return _lowering(min(v for _, v in refined), y, g, installation)


def _minima(wheel_t, rail_t, installation: Installation, step: float, prominence: float):
    """(y, raw gap g, indices of its local minima, refined (y, gap) of each) on the common range."""
    if not step > 0:
        raise InvalidInputError(f"search step {step} m must be > 0")
    lo, hi = overlap(wheel_t, rail_t)
    y = np.linspace(lo, hi, int(math.ceil((hi - lo) / step)) + 1)

    def raw_gap(t):
        return rail_t.height(t) - wheel_t.height(t)

    g = _sampled_rail(rail_t, lo, hi, y) - wheel_t.height(y)
    peaks = _gap_minima(y, g, prominence, installation)
    return y, g, peaks, [_refine_minimum(raw_gap, y[k - 1], y[k + 1]) for k in peaks]


#: _sampled_rail's cache: placement and sampling -> (profile, z); the last few only.
_RAIL_SAMPLES: dict[tuple, tuple[Profile, np.ndarray]] = {}


def _sampled_rail(rail_t: PlacedProfile, lo: float, hi: float, y: np.ndarray) -> np.ndarray:
    """rail_t.height(y) for y = linspace(lo, hi, n), remembered for the last few samplings
    (:func:`~tcontact.geometry.installation.remembered_sampling`).

    The rail is narrower than the wheel, so the common range, and with it the sampling, is
    the rail's own for every wheel position: the searches of a roll search or a sweep share it.
    """
    key = (type(rail_t), id(rail_t.profile), rail_t.angle, rail_t.y_offset, rail_t.z_offset, lo, hi, y.size)
    return remembered_sampling(_RAIL_SAMPLES, key, rail_t.profile, lambda: rail_t.height(y))


def clear_caches() -> None:
    """Forget the remembered rail samplings (benchmarks and tests of cold paths)."""
    _RAIL_SAMPLES.clear()
    clear_samples()


def _gap_minima(y: np.ndarray, g: np.ndarray, prominence: float, installation: Installation) -> np.ndarray:
    """Indices of the sampled gap's local minima, increasing; NoContactError if it has none inside."""
    peaks = prominent_minima(g, prominence)
    k_min = int(np.argmin(g))
    if k_min in (0, y.size - 1) or (peaks.size == 0):
        side = "gauge" if k_min == 0 else "field"
        raise NoContactError(
            f"no contact within the profiles at shift {installation.shift / MM:+.3g} mm: the smallest "
            f"vertical gap lies at the {side}-side end of their common range "
            f"(y = {y[k_min] / MM:.2f} mm); the wheel would touch beyond the profiles"
        )
    return np.sort(peaks)


def _refine_minimum(raw_gap, lo: float, hi: float) -> tuple[float, float]:
    """(y, gap) [m] of the gap's minimum in [lo, hi] by bounded scalar minimisation."""
    res = minimize_scalar(lambda t: float(raw_gap(t)), bounds=(lo, hi), method="bounded", options={"xatol": 1e-11})
    return float(res.x), float(res.fun)


def _lowering(g0: float, y: np.ndarray, g: np.ndarray, installation: Installation) -> float:
    """How far the wheel is lowered [m]: onto the rail (g0, the smallest raw gap) or kept at its height."""
    if installation.wheel_height is None:
        return g0
    # The wheel stays where it was put: raw gaps are measured from z_offset = wheel_height.
    g_min = g0 - installation.wheel_height
    if g_min < -1e-9:
        k = int(np.argmin(g))
        raise InvalidInputError(
            f"the wheel and rail profiles interpenetrate by {-g_min / MM:.4g} mm at zero load "
            f"(track y = {y[k] / MM:.2f} mm) with the wheel at height {installation.wheel_height / MM:g} mm: "
            "lift the wheel (wheel_height) or leave it None to lower it onto the rail"
        )
    return installation.wheel_height


def _point(wheel: Profile, rail: Profile, rail_t: PlacedProfile, wheel_low: PlacedProfile,
           installation: Installation, yc: float, clearance: float, basin: tuple[float, float]) -> ContactPoint:
    """The contact point at track y ``yc`` [m] (index set later)."""
    zr, slope, u_rail = rail_t.surface(yc)
    _, _, u_wheel = wheel_low.surface(yc)
    u_rail, u_wheel = float(u_rail), float(u_wheel)
    trusted = bool(wheel.curvature_trusted(u_wheel)) and bool(rail.curvature_trusted(u_rail))
    return ContactPoint(
        index=-1,
        y_track=yc,
        z_track=float(zr),
        y_wheel=u_wheel,
        y_rail=u_rail,
        contact_angle=math.atan(-float(slope)),
        rolling_radius=installation.wheel_radius + float(wheel.z(u_wheel)),
        wheel_radius=float(wheel.radius(u_wheel)),
        rail_radius=float(rail.radius(u_rail)),
        clearance=clearance,
        basin=basin,
        curvature_trusted=trusted,
    )


def _with_index(p: ContactPoint, i: int) -> ContactPoint:
    return replace(p, index=i)
