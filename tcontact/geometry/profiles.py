"""Wheel and rail cross-section profiles: surface z(y), slope and signed lateral radius.

Conventions (those of CONTACT and SIMPACK profile files): y lateral, +y towards the field side; z **positive
downwards**. A wheel profile gives z = F(y), the increase of the wheel radius over the
radius at the taping line (y = 0 at the taping line, flange back at y = −70 mm, flange tip
at z ≈ +28 mm); a rail profile gives the depth below the crown of the *un-inclined* rail,
y from the rail's symmetry axis. The Python API is SI: every y, z, radius here is in m
(the definitions below are written in mm and converted once).

Signed lateral curvature radius: positive where the surface is convex (bulges out of the
body), negative where concave. The body lies on the −z side of a wheel profile and on the
+z side of a rail profile, so with κ_z = z''/(1 + z'²)^(3/2):
    rail:  R = 1/κ_z        wheel:  R = −1/κ_z.

Two kinds of profile:
- :class:`SectionProfile`: piecewise analytic (polynomials, lines, circular arcs) with
  exact slope and curvature; the built-ins :func:`s1002`, :func:`uic60` (60E1) and
  :func:`rail_60e2` are of this kind.
- :class:`PointProfile`: measured or tabulated points: a cubic spline (optionally through
  smoothed points) for the gap, a local least-squares fit for the curvature with an error
  estimate and a trust flag (see :class:`PointProfile` and :mod:`tcontact.geometry.curvature`).
"""

from __future__ import annotations

import bisect
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import numpy.polynomial.polynomial as npp

from ..errors import InvalidInputError
from .smoothing import curvature_jumps, parametric_smoothing

MM = 1e-3
BODIES = ("wheel", "rail")


class ProfileCurvatureWarning(UserWarning):
    """Parts of a point profile have a curvature that the data cannot resolve."""


def _as_array(y) -> np.ndarray:
    return np.asarray(y, dtype=np.float64)


class Profile:
    """A profile z(y) on [y_min, y_max] [m] of a wheel or a rail (see module docstring).

    Subclasses implement :meth:`derivatives`. Evaluating outside [y_min, y_max] raises
    :class:`InvalidInputError`.
    """

    name: str
    body: str
    y_min: float
    y_max: float
    #: True where slope and curvature are exact (analytic built-ins).
    exact: bool = False

    def derivatives(self, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(z, dz/dy, d²z/dy²) at ``y`` [m], [-], [1/m]; same shape as ``y``."""
        raise NotImplementedError

    def _check_range(self, y: np.ndarray, tol: float = 1e-9) -> None:
        if y.size and (np.nanmin(y) < self.y_min - tol or np.nanmax(y) > self.y_max + tol):
            raise InvalidInputError(
                f"{self.body} profile {self.name!r} is defined for y in "
                f"[{self.y_min / MM:.4f}, {self.y_max / MM:.4f}] mm; asked for "
                f"[{np.nanmin(y) / MM:.4f}, {np.nanmax(y) / MM:.4f}] mm"
            )
        if np.isnan(y).any():
            raise InvalidInputError(f"profile {self.name!r} evaluated at a NaN lateral position")

    def z(self, y) -> np.ndarray:
        """Surface z(y) [m], positive downwards."""
        return self.derivatives(y)[0]

    def slope(self, y) -> np.ndarray:
        """dz/dy [-]."""
        return self.derivatives(y)[1]

    def curvature(self, y) -> np.ndarray:
        """Signed lateral curvature 1/R [1/m]: + convex, − concave (see module docstring)."""
        _, d1, d2 = self.derivatives(y)
        kappa_z = d2 / (1.0 + d1 * d1) ** 1.5
        return kappa_z if self.body == "rail" else -kappa_z

    def radius(self, y) -> np.ndarray:
        """Signed lateral curvature radius R [m] (± inf where the profile is straight)."""
        k = self.curvature(y)
        with np.errstate(divide="ignore"):
            return np.where(k == 0.0, np.inf, 1.0 / np.where(k == 0.0, 1.0, k))

    def curvature_trusted(self, y) -> np.ndarray:
        """Boolean mask: True where :meth:`curvature` can be trusted (always for exact profiles)."""
        return np.ones(np.shape(y), dtype=bool)

    def curvature_error(self, y) -> np.ndarray:
        """Estimated error of :meth:`curvature` [1/m]: 0 for exact profiles."""
        return np.zeros(np.shape(y))

    def points(self, step: float = 0.1 * MM) -> tuple[np.ndarray, np.ndarray]:
        """Sample (y, z) [m] on [y_min, y_max] with lateral spacing about ``step`` [m]."""
        n = max(2, int(math.ceil((self.y_max - self.y_min) / step)) + 1)
        y = np.linspace(self.y_min, self.y_max, n)
        return y, self.z(y)


# ---------------------------------------------------------------------------- analytic

#: Arrays of at most this many points are evaluated point by point (the scalar path: the same
#: operations, bit for bit): a locus point and its two neighbours of the contact search's
#: refinement cost 8 µs that way against 67 µs through the section-masked array path.
SCALAR_POINTS = 4


@dataclass(frozen=True)
class Polynomial:
    """z = Σ c_k y^k on the section, coefficients in increasing powers, y and z in mm."""

    coefficients: tuple[float, ...]

    def __post_init__(self) -> None:
        # The coefficients of z, z' and z'' once (numpy's polyder, as Polynomial.deriv uses),
        # as floats: profile evaluation sits inside the contact search's root finders.
        c = np.asarray(self.coefficients, dtype=np.float64)
        series = tuple(tuple(float(v) for v in npp.polyder(c, m)) for m in (0, 1, 2))
        object.__setattr__(self, "_series", series)

    def eval_mm(self, y: np.ndarray):
        return tuple(npp.polyval(y, c) for c in self._series)

    def eval_scalar_mm(self, y: float) -> tuple[float, float, float]:
        """:meth:`eval_mm` at one float ``y`` [mm]: the same Horner steps in Python floats."""
        out = []
        for c in self._series:
            v = c[-1] + y * 0.0
            for k in range(len(c) - 2, -1, -1):
                v = c[k] + v * y
            out.append(v)
        return out[0], out[1], out[2]


@dataclass(frozen=True)
class Arc:
    """z = zc + sign·√(R² − (y − yc)²) [mm]: sign −1 the upper half of the circle (z down)."""

    yc: float
    zc: float
    radius: float
    sign: float

    def eval_mm(self, y: np.ndarray):
        d = y - self.yc
        root = np.sqrt(np.clip(self.radius**2 - d * d, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            d1 = -self.sign * d / root
            d2 = -self.sign * self.radius**2 / root**3
        return self.zc + self.sign * root, d1, d2

    def eval_scalar_mm(self, y: float) -> tuple[float, float, float] | None:
        """:meth:`eval_mm` at one float ``y`` [mm]; None at the arc's ends (slope infinite)."""
        d = y - self.yc
        root = math.sqrt(max(self.radius**2 - d * d, 0.0))
        if root == 0.0:
            return None
        # root³ through numpy's power loop, as the array path takes it (libm's pow may
        # differ in the last bit).
        cube = float(np.power(np.array([root]), 3)[0])
        return self.zc + self.sign * root, -self.sign * d / root, -self.sign * self.radius**2 / cube


@dataclass(frozen=True)
class Section:
    """One analytic piece on [y_lo, y_hi] [mm]."""

    label: str
    y_lo: float
    y_hi: float
    shape: Polynomial | Arc


@dataclass(frozen=True)
class SectionProfile(Profile):
    """A profile made of analytic sections (polynomials and arcs, in mm), evaluated in m.

    Sections must be sorted and contiguous. Slope and curvature are exact.
    """

    name: str
    body: str
    sections: tuple[Section, ...]
    exact: bool = True
    y_min: float = field(init=False)
    y_max: float = field(init=False)

    def __post_init__(self) -> None:
        if self.body not in BODIES:
            raise InvalidInputError(f"body {self.body!r} must be one of {BODIES}")
        if not self.sections:
            raise InvalidInputError("a section profile needs at least one section")
        for a, b in zip(self.sections, self.sections[1:]):
            if abs(a.y_hi - b.y_lo) > 1e-9 or a.y_hi <= a.y_lo:
                raise InvalidInputError(f"sections {a.label} and {b.label} are not contiguous and sorted")
        object.__setattr__(self, "y_min", self.sections[0].y_lo * MM)
        object.__setattr__(self, "y_max", self.sections[-1].y_hi * MM)
        object.__setattr__(self, "_joints", [s.y_hi for s in self.sections[:-1]])

    @property
    def breakpoints_mm(self) -> np.ndarray:
        """Section joints [mm], shape (len(sections) − 1,)."""
        return np.array([s.y_hi for s in self.sections[:-1]])

    def section_of(self, y) -> np.ndarray:
        """Index of the section that holds each ``y`` [m]."""
        y_mm = _as_array(y) / MM
        return np.searchsorted(self.breakpoints_mm, y_mm, side="right")

    def derivatives(self, y):
        if isinstance(y, (float, np.floating)) or (isinstance(y, np.ndarray) and y.ndim == 0):
            scalar = self._scalar_derivatives(float(y))
            if scalar is not None:
                return scalar
        elif isinstance(y, np.ndarray) and 0 < y.size <= SCALAR_POINTS:
            small = self._small_array_derivatives(y)
            if small is not None:
                return small
        y = _as_array(y)
        self._check_range(y)
        y_mm = np.clip(y / MM, self.sections[0].y_lo, self.sections[-1].y_hi)
        index = np.searchsorted(self.breakpoints_mm, y_mm, side="right")
        z = np.empty_like(y_mm)
        d1 = np.empty_like(y_mm)
        d2 = np.empty_like(y_mm)
        for k, section in enumerate(self.sections):
            sel = index == k
            if np.any(sel):
                z[sel], d1[sel], d2[sel] = section.shape.eval_mm(y_mm[sel])
        # z in mm → m; slope dimensionless; z'' in 1/mm → 1/m.
        return z * MM, d1, d2 / MM

    def _small_array_derivatives(self, y: np.ndarray) -> tuple | None:
        """:meth:`derivatives` of a few points one by one (:meth:`_scalar_derivatives`), as
        arrays of ``y``'s shape, or None where one of them needs the array path."""
        points = [self._scalar_derivatives(float(v)) for v in y.flat]
        if any(p is None for p in points):
            return None
        z, d1, d2 = np.array(points, dtype=np.float64).T.reshape((3, *y.shape))
        return z, d1, d2

    def _scalar_derivatives(self, y: float) -> tuple | None:
        """:meth:`derivatives` at one float (the same operations, without array overhead),
        or None where the array path must decide (out of range, NaN, the end of an arc)."""
        if not self.y_min - 1e-9 <= y <= self.y_max + 1e-9:
            return None
        first, last = self.sections[0], self.sections[-1]
        y_mm = min(max(y / MM, first.y_lo), last.y_hi)
        k = bisect.bisect_right(self._joints, y_mm)
        values = self.sections[k].shape.eval_scalar_mm(y_mm)
        if values is None:
            return None
        z, d1, d2 = values
        return np.float64(z * MM), np.float64(d1), np.float64(d2 / MM)


# S1002: the polynomial and circle sections A..H of UIC 510-2 / EN 13715.
_S1002_SECTIONS = (
    Section("H", -70.0, -62.764705882, Arc(-49.5, 9.519259302, 20.5, +1.0)),
    Section("G", -62.764705882, -49.662510381, Arc(-55.0, 16.0, 12.0, +1.0)),
    Section("F", -49.662510381, -39.764473993, Arc(-58.558326413, 8.834924130, 20.0, +1.0)),
    Section("E", -39.764473993, -38.426669071, Polynomial((-93.576667419, -2.747477419))),
    Section("D", -38.426669071, -35.0, Arc(-26.210665, 16.446, 13.0, -1.0)),
    Section(
        "C",
        -35.0,
        -26.0,
        Polynomial(
            (
                -4.320221063e03, -1.038384026e03, -1.065501873e02, -6.051367875,
                -2.054332446e-01, -4.169739389e-03, -4.687195829e-05, -2.252755540e-07,
            )
        ),
    ),
    Section(
        "B",
        -26.0,
        32.15796,
        Polynomial(
            (
                0.0, -3.358537058e-02, 1.565681624e-03, -2.810427944e-05, 5.844240864e-08,
                -1.562379023e-08, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13,
            )
        ),
    ),
    Section("A", 32.15796, 60.0, Polynomial((1.364323640, -0.066666667))),
)


def s1002() -> SectionProfile:
    """The S1002 wheel profile (UIC 510-2 / EN 13715, sections A..H), y ∈ [−70, 60] mm.

    The arcs store their centre y_c = −C of the formula F = A + s·√(R² − (y + C)²) of
    profiles.md.
    """
    return SectionProfile("S1002", "wheel", _S1002_SECTIONS)


@dataclass(frozen=True)
class RailHeadDefinition:
    """A rail head of tangent arcs (radius, centre y, centre z for the +y half, mm) and a
    1:20 flank tangent to the last arc (tabulated joint ``flank_joint`` (y, z), a check) down
    to depth ``cut_depth``."""

    name: str
    arcs: tuple[tuple[float, float, float], ...]
    flank_joint: tuple[float, float]
    flank_slope: float = 20.0  # dz/dy of the flank: inclined 1:20 to the vertical
    cut_depth: float = 35.0


RAIL_DEFINITIONS = {
    # 60E1 (UIC60), UIC 519 / EN 15302 "rail A" dimension set (profiles.md: the default).
    "60E1": RailHeadDefinition(
        "60E1 (UIC 519)", ((300.0, 0.0, 300.0), (80.0, 7.7000, 80.1348), (13.0, 23.0162, 14.9089)), (36.0, 14.260)
    ),
    # 60E1, EN 13674-1 dimension set.
    "60E1-EN13674": RailHeadDefinition(
        "60E1 (EN 13674-1)",
        ((300.0, 0.0, 300.0), (80.0, 7.5005, 80.1279), (13.0, 23.0160, 14.9491)),
        (36.0, 14.300),
    ),
    "60E2": RailHeadDefinition(
        "60E2",
        ((200.0, 0.0, 200.0), (70.0, 7.728, 70.230), (16.0, 20.633, 17.795), (8.0, 28.010, 14.700)),
        (36.0, 14.300),
    ),
}


def _tangent_point(big: tuple[float, float, float], small: tuple[float, float, float]) -> tuple[float, float]:
    """Joint of two internally tangent arcs: on the ray from the big centre through the small one."""
    rb, yb, zb = big
    _, ys, zs = small
    dy, dz = ys - yb, zs - zb
    n = math.hypot(dy, dz)
    return yb + rb * dy / n, zb + rb * dz / n


def rail_head(definition: RailHeadDefinition) -> SectionProfile:
    """Symmetric rail head from a :class:`RailHeadDefinition` (un-inclined, z down, mm → m).

    Joints between arcs are computed as the tangent points of consecutive circles (so the
    profile is C¹ by construction); the last arc ends where its tangent has the flank slope.
    """
    arcs = definition.arcs
    joints = [_tangent_point(a, b)[0] for a, b in zip(arcs, arcs[1:])]
    # The last arc ends where its slope equals the flank slope (C¹ joint by construction);
    # the tabulated flank joint only serves as a check (tests).
    r_last, yc_last, zc_last = arcs[-1]
    k = definition.flank_slope
    y_flank = yc_last + r_last * k / math.sqrt(1.0 + k * k)
    z_flank = zc_last - r_last / math.sqrt(1.0 + k * k)
    y_cut = y_flank + (definition.cut_depth - z_flank) / definition.flank_slope
    half: list[tuple[str, float, float, object]] = []
    lo = 0.0
    for k, (r, yc, zc) in enumerate(arcs):
        hi = joints[k] if k < len(joints) else y_flank
        half.append((f"R{r:g}", lo, hi, (r, yc, zc)))
        lo = hi
    sections: list[Section] = []
    # Field side (+y) as defined; gauge side mirrored.
    flank_c0 = z_flank - definition.flank_slope * y_flank
    sections.append(Section("flank", -y_cut, -y_flank, Polynomial((flank_c0, -definition.flank_slope))))
    for label, lo, hi, (r, yc, zc) in reversed(half):
        if lo == 0.0:
            continue
        sections.append(Section(label, -hi, -lo, Arc(-yc, zc, r, -1.0)))
    crown_label, _, crown_hi, (r0, yc0, zc0) = half[0]
    sections.append(Section(crown_label, -crown_hi, crown_hi, Arc(yc0, zc0, r0, -1.0)))
    for label, lo, hi, (r, yc, zc) in half[1:]:
        sections.append(Section(label, lo, hi, Arc(yc, zc, r, -1.0)))
    sections.append(Section("flank", y_flank, y_cut, Polynomial((flank_c0, definition.flank_slope))))
    return SectionProfile(definition.name, "rail", tuple(sections))


def uic60(dimension_set: str = "uic519") -> SectionProfile:
    """The 60E1 (UIC60) rail head, not inclined: R300 → R80 → R13 → 1:20 flank, cut at 35 mm.

    Args:
        dimension_set: "uic519" (UIC 519 / EN 15302 "rail A", the default, which fits the
            paper's curvature table best) or "en13674" (EN 13674-1); they differ ≤ 0.044 mm.
    """
    key = {"uic519": "60E1", "en13674": "60E1-EN13674"}.get(dimension_set.lower())
    if key is None:
        raise InvalidInputError(f"60E1 dimension set {dimension_set!r} must be 'uic519' or 'en13674'")
    return rail_head(RAIL_DEFINITIONS[key])


def rail_60e2() -> SectionProfile:
    """The 60E2 rail head, not inclined: R200 → R70 → R16 → R8 → 1:20 flank, cut at 35 mm."""
    return rail_head(RAIL_DEFINITIONS["60E2"])


def circle_profile(radius: float, body: str, half_width: float, name: str | None = None) -> SectionProfile:
    """A circular arc profile of lateral radius ``radius`` [m] (> 0 convex) over ±half_width [m].

    Used for limit checks: a circular wheel on a circular rail is a Hertz problem.
    """
    if body not in BODIES:
        raise InvalidInputError(f"body {body!r} must be one of {BODIES}")
    if not (radius > 0 and half_width > 0 and half_width < radius):
        raise InvalidInputError(
            f"circle radius {radius} m and half width {half_width} m must be > 0 with half width < radius"
        )
    r, w = radius / MM, half_width / MM
    # Convex rail: z = R − √(R² − y²) (centre below). Convex wheel: z = −(R − √(R² − y²)).
    arc = Arc(0.0, r, r, -1.0) if body == "rail" else Arc(0.0, -r, r, +1.0)
    return SectionProfile(name or f"circle R{r:g}", body, (Section("circle", -w, w, arc),))


# ---------------------------------------------------------------------------- point data


def validate_points(y, z, name: str = "profile", min_points: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """Check a point list and return it as float arrays sorted by increasing y.

    A list that runs strictly downwards in y is reversed (file order is a convention);
    anything else that is not strictly increasing is an error.

    Raises:
        InvalidInputError: non-finite values, too few points, duplicated points, or y not
            monotone (the profile is then not a function z(y): an overhang, a vertical part
            or a shuffled list).
    """
    y = _as_array(y).ravel()
    z = _as_array(z).ravel()
    if y.shape != z.shape:
        raise InvalidInputError(f"{name}: y has {y.size} values but z has {z.size}")
    if y.size < min_points:
        raise InvalidInputError(f"{name}: {y.size} points are too few; at least {min_points} are needed")
    bad = ~(np.isfinite(y) & np.isfinite(z))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise InvalidInputError(f"{name}: point {k} (y = {y[k]}, z = {z[k]}) is not finite (NaN or inf)")
    dy = np.diff(y)
    if np.all(dy < 0):
        y, z, dy = y[::-1], z[::-1], -dy[::-1]
    if np.any(dy == 0):
        k = int(np.flatnonzero(dy == 0)[0])
        what = "duplicated point" if z[k] == z[k + 1] else "vertical step"
        raise InvalidInputError(
            f"{name}: {what} at y = {y[k] / MM:.6g} mm (points {k} and {k + 1}); y must be "
            "strictly monotone: remove duplicates or crop vertical parts (--wheel-crop / --rail-crop; "
            "Python: y_range=)"
        )
    if not np.all(dy > 0):
        k = int(np.flatnonzero(dy < 0)[0])
        raise InvalidInputError(
            f"{name}: y is not sorted/monotone at point {k + 1} (y = {y[k + 1] / MM:.6g} mm after "
            f"{y[k] / MM:.6g} mm); a profile must be a function z(y): sort the points or crop the "
            "overhanging part (--wheel-crop / --rail-crop; Python: y_range=)"
        )
    return y, z


def option_hint(body: str, key: str) -> str:
    """How to set reader option ``key`` for ``body``: the CLI spelling first, then Python's.

    ``option_hint("wheel", "smoothing")`` → "--wheel-smoothing (Python: smoothing=)".
    """
    return f"--{body}-{key.replace('_', '-')} (Python: {key}=)"


@dataclass(frozen=True, eq=False)
class PointProfile(Profile):
    """A profile given by points (y, z) [m]: a spline for the gap, a local fit for curvature.

    Gap (z and slope, :meth:`derivatives`): with ``smoothing`` L = 0 the not-a-knot cubic
    spline through the points (scipy ``make_interp_spline``); with L > 0 the spline through
    the points smoothed along their arc length over about L, keeping the curvature jumps the
    points show (arc joints; :mod:`tcontact.geometry.smoothing`; ``keep_joints=False``: plain
    smoothing), which removes measurement noise that would otherwise be roughness in the gap
    and create spurious contact points. Smoothing rounds real features shorter than L. With
    ``adaptive_smoothing`` the length varies along the profile between 0.5 and 3 mm, from
    the point noise and how fast the shape changes (:func:`~tcontact.geometry.smoothing.
    adaptive_lengths`; the default for measured files), and L is only nominal.

    Curvature (:meth:`curvature`, :meth:`radius`): not the spline's second derivative (it
    amplifies the points' last digits) but a local cubic least-squares fit to the raw points
    over a window W along the arc (:mod:`tcontact.geometry.curvature`): automatic from the
    estimated point noise (2..20 mm, at most 0.4 |R|), or ``curvature_length`` if given.
    :meth:`curvature_error` gives the estimated error of each value; :meth:`curvature_trusted`
    is True where it is at most 5 % of |κ| + 0.1 /m and the points resolve the radius.

    Attributes:
        y_points, z_points: the validated raw points [m], shape (n,), y increasing.
        smoothing: gap smoothing length L [m].
        keep_joints: with L > 0, keep the detected curvature jumps out of the smoothing.
        adaptive_smoothing: with L > 0, let the smoothing length vary along the profile.
        smoothing_lengths: the smoothing length at each point [m], shape (n,) (zeros for L = 0).
        joints: lateral positions y [m] of the curvature jumps kept (empty without smoothing).
        curvature_length: curvature fit length [m], None for automatic.
        noise: estimated point scatter σ̂ [m].
        untrusted: tuple of (y_lo, y_hi) [m] ranges where curvature is not trustworthy.
    """

    y_points: np.ndarray
    z_points: np.ndarray
    name: str = "points"
    body: str = "wheel"
    smoothing: float = 0.0
    warn: bool = True
    curvature_length: float | None = None
    keep_joints: bool = True
    adaptive_smoothing: bool = False
    exact: bool = False
    y_min: float = field(init=False)
    y_max: float = field(init=False)
    noise: float = field(init=False)
    joints: tuple = field(init=False)
    untrusted: tuple = field(init=False)
    y_smoothed: np.ndarray = field(init=False, repr=False)
    smoothing_lengths: np.ndarray = field(init=False, repr=False)
    z_smoothed: np.ndarray = field(init=False, repr=False)
    windows: np.ndarray = field(init=False, repr=False)
    _spline: object = field(init=False, repr=False)
    _kappa_points: np.ndarray = field(init=False, repr=False)
    _error_points: np.ndarray = field(init=False, repr=False)
    _trusted_points: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        from scipy.interpolate import make_interp_spline

        from . import curvature as cv

        if self.body not in BODIES:
            raise InvalidInputError(f"body {self.body!r} must be one of {BODIES}")
        y, z = validate_points(self.y_points, self.z_points, self.name)
        if not (math.isfinite(self.smoothing) and self.smoothing >= 0.0):
            raise InvalidInputError(
                f"{self.name}: smoothing length {self.smoothing / MM:g} mm must be finite and >= 0 "
                f"({option_hint(self.body, 'smoothing')})"
            )
        if self.curvature_length is not None and not (
            math.isfinite(self.curvature_length) and self.curvature_length > 0
        ):
            raise InvalidInputError(
                f"{self.name}: curvature length {self.curvature_length / MM:g} mm must be > 0 "
                f"({option_hint(self.body, 'curvature_length')})"
            )
        set_ = object.__setattr__
        set_(self, "y_points", y)
        set_(self, "z_points", z)
        set_(self, "y_min", float(y[0]))
        set_(self, "y_max", float(y[-1]))
        noise = cv.point_noise(y, z)
        keep = self.smoothing > 0.0 and self.keep_joints
        joints, jumps = curvature_jumps(y, z, noise) if keep else (np.zeros(0), np.zeros((0, 2)))
        set_(self, "joints", tuple(float(v) for v in np.interp(joints, cv.arc_length(y, z), y)))
        if self.smoothing == 0.0:
            ys, zs, lengths = y, z, np.zeros(y.size)
        else:
            ys, zs, lengths = parametric_smoothing(y, z, self.smoothing, joints, jumps,
                                                   noise if self.adaptive_smoothing else None)
        if self.smoothing > 0.0 and not np.all(np.diff(ys) > 0):
            k = int(np.flatnonzero(np.diff(ys) <= 0)[0])
            raise InvalidInputError(
                f"{self.name}: smoothing over {self.smoothing / MM:g} mm folds the profile near y = "
                f"{ys[k] / MM:.2f} mm (a near-vertical part); crop it ({option_hint(self.body, 'crop')}) "
                f"or smooth less ({option_hint(self.body, 'smoothing')})"
            )
        set_(self, "y_smoothed", ys)
        set_(self, "z_smoothed", zs)
        set_(self, "smoothing_lengths", lengths)
        set_(self, "_spline", make_interp_spline(ys / MM, zs / MM, k=3))
        set_(self, "noise", noise)
        windows = cv.curvature_windows(y, z, noise, self.curvature_length)
        kappa, error = cv.local_fit(y, z, windows, noise)
        trusted = cv.trusted(kappa, error, y)
        set_(self, "windows", windows)
        set_(self, "_kappa_points", kappa)
        set_(self, "_error_points", error)
        set_(self, "_trusted_points", trusted)
        set_(self, "untrusted", tuple(_false_ranges(y, trusted)))
        self._warn_if_mostly_untrusted()

    def _warn_if_mostly_untrusted(self) -> None:
        # Joints of arcs are always flagged (their curvature jumps); only a profile whose
        # curvature is mostly untrustworthy is worth a warning before any contact is found.
        bad = sum(b - a for a, b in self.untrusted)
        if not self.warn or bad <= 0.25 * (self.y_max - self.y_min):
            return
        warnings.warn(
            f"{self.body} profile {self.name!r}: curvature not trustworthy over {bad / MM:.1f} of "
            f"{(self.y_max - self.y_min) / MM:.1f} mm (point noise {self.noise / MM * 1e3:.2g} µm, "
            f"curvature fit over {float(np.median(self.windows)) / MM:.3g} mm); Hertz and KP results "
            f"there will be flagged; a longer fit ({option_hint(self.body, 'curvature_length')}) or "
            "finer points help",
            ProfileCurvatureWarning,
            stacklevel=5,  # past __post_init__ and the dataclass __init__: the reader's caller
        )

    def derivatives(self, y):
        y = _as_array(y)
        self._check_range(y)
        y_mm = y / MM
        s = self._spline
        return s(y_mm) * MM, s(y_mm, 1), s(y_mm, 2) / MM

    def curvature(self, y) -> np.ndarray:
        """Signed lateral curvature 1/R [1/m] from the local fit (linear between points)."""
        y = _as_array(y)
        self._check_range(y)
        kappa_z = np.interp(y, self.y_points, self._kappa_points)
        return kappa_z if self.body == "rail" else -kappa_z

    def curvature_error(self, y) -> np.ndarray:
        """Estimated error of :meth:`curvature` [1/m] (see :mod:`tcontact.geometry.curvature`)."""
        y = _as_array(y)
        self._check_range(y)
        return np.interp(y, self.y_points, self._error_points)

    def curvature_trusted(self, y) -> np.ndarray:
        y = _as_array(y)
        k = np.clip(np.searchsorted(self.y_points, y), 1, self.y_points.size - 1)
        return self._trusted_points[k - 1] & self._trusted_points[k]

def _false_ranges(y: np.ndarray, ok: np.ndarray) -> list[tuple[float, float]]:
    ranges = []
    k = 0
    n = ok.size
    while k < n:
        if ok[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and not ok[j + 1]:
            j += 1
        ranges.append((float(y[max(k - 1, 0)]), float(y[min(j + 1, n - 1)])))
        k = j + 1
    return ranges


BUILTIN_NAMES = {
    "s1002": ("wheel", s1002),
    "uic60": ("rail", uic60),
    "60e1": ("rail", uic60),
    "uic60-en13674": ("rail", lambda: uic60("en13674")),
    "60e1-en13674": ("rail", lambda: uic60("en13674")),
    "60e2": ("rail", rail_60e2),
}


def builtin(name: str) -> SectionProfile:
    """A built-in profile by name: s1002, uic60 / 60e1, uic60-en13674 / 60e1-en13674, 60e2."""
    entry = BUILTIN_NAMES.get(name.lower())
    if entry is None:
        raise InvalidInputError(f"unknown built-in profile {name!r}; available: {', '.join(BUILTIN_NAMES)}")
    return entry[1]()
