"""Undeformed gaps of wheel/rail contact patches, and the wheel/rail solve with load sharing.

Contact-plane frame of a patch: origin at the rail point of its contact point, x rolling
direction, y along the common tangent of the profiles in the lateral plane (rotated by
the contact angle γ: unit tangent t = (cos γ, −sin γ) in track (y, z)), normal n =
(sin γ, cos γ) into the rail. Flange contact is thus solved on its inclined plane.

Gap (:class:`WheelRailGap`, SI): with ζ_r(s), ζ_w(s) the rail and wheel surfaces along n
at tangential coordinate s (computed from the placed profiles, exact up to a 2 µm
sampling), and the wheel a body of revolution of radius ρ(s) = R0 + F(u_w(s)) about a
horizontal axle,
    h(x, s) = ζ_r(s) − ζ_w(s) + Δ(x, s) · (cos γ + sin γ · ζ_w'(s)),
    Δ(x, s) = ρ(s) − √(ρ(s)² − x²),
where Δ is the vertical rise of the wheel surface at distance x from the contact
cross-section and the bracket its first-order projection on n (the rise also shifts the
point along t, by Δ sin γ, where the wheel surface has the slope ζ_w'). At s = 0 this
gives the Hertz curvatures A = cos γ/(2ρ) and B = ½(1/R_w + 1/R_r). The variation of the
rolling radius ρ across the patch is included. The rail is straight along x.

Load sharing (:func:`solve_wheel_rail`): the wheel moves towards the rail by one common
vertical approach δ; patch i then has the normal approach δ_i = δ cos γ_i − c_i, c_i its
normal clearance at zero load. Patches are solved separately (their mutual elastic
influence, across ≳ 10 mm and between different planes, is neglected) and
δ is found by a 1-D root search so that Σ w_i N_i = Q, with w_i = cos γ_i for a vertical
wheel load (default) or w_i = 1 for a total normal load. Contact points whose vertical
gap barrier between them is below the expected approach form one (non-elliptic) patch.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..errors import InvalidInputError, NoContactError, NotConvergedError, require_finite_positive
from ..gaps import Window
from ..normal.grid import GridSettings, solve_grid
from ..normal.hertz import hertz_exact
from ..normal.methods import NormalProblem, solve
from ..results import ContactResult, result_record
from .installation import Installation
from .profiles import MM, Profile
from .search import ContactPoint, ContactSearch, contact_search
from .trust import warn_untrusted_curvature

#: Sampling step of the profiles along their own y when building a gap table [m].
TABLE_STEP = 2e-6
#: Gap value used beyond the end of the profiles or the patch's basin [m] ("no material").
OUTSIDE_GAP = 1.0


@dataclass(frozen=True, eq=False)
class WheelRailGap:
    """The undeformed gap h(x, y) [m] of one patch in its contact-plane frame (see module).

    Satisfies the gap protocol of :mod:`tcontact.gaps`: call with broadcasting x, y [m];
    :meth:`window` and :meth:`load_for_approach` size grids; :attr:`curvatures` gives the
    Hertz (A, B) [1/m] at the contact point.

    Attributes:
        point: the contact point that defines the frame.
        s: tangential coordinates of the tables [m], shape (n,), uniform.
        lateral: ζ_r − ζ_w at s, minimum 0 [m], shape (n,).
        rolling_radius: ρ(s) [m], shape (n,).
        projection: cos γ + sin γ ζ_w'(s) [-], shape (n,).
        valid: (s_lo, s_hi) [m] where the gap is defined (profile ends, basin limits).
        ends: for each of s_lo, s_hi, "profile" or "patch" (the limit between patches).
        normal_clearance: min of ζ_r − ζ_w before shifting it to 0 [m] (0 for the touching point).
    """

    point: ContactPoint
    s: np.ndarray = field(repr=False)
    lateral: np.ndarray = field(repr=False)
    rolling_radius: np.ndarray = field(repr=False)
    projection: np.ndarray = field(repr=False)
    valid: tuple[float, float]
    ends: tuple[str, str]
    normal_clearance: float

    @property
    def contact_angle(self) -> float:
        """γ [rad]."""
        return self.point.contact_angle

    @property
    def curvatures(self) -> tuple[float, float]:
        """Hertz relative curvatures (A, B) [1/m] at the contact point."""
        return self.point.curvatures

    def __call__(self, x, y) -> np.ndarray:
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        lat = np.interp(y, self.s, self.lateral)
        rho = np.interp(y, self.s, self.rolling_radius)
        proj = np.interp(y, self.s, self.projection)
        x2 = x * x
        # ρ − √(ρ² − x²) written without cancellation.
        rise = x2 / (rho + np.sqrt(np.clip(rho * rho - x2, 0.0, None)))
        h = lat + rise * proj
        outside = (y < self.valid[0]) | (y > self.valid[1])
        return np.where(outside, OUTSIDE_GAP, h)

    # -- sizing ------------------------------------------------------------------------

    def _b_effective(self) -> float:
        a, b = self.curvatures
        # Near an inflection or for conformal contact B → 0 and Hertz explodes; use the
        # secant curvature over ±2 mm then (bounded below by a small fraction of A).
        lat2 = float(np.interp([-2 * MM, 2 * MM], self.s, self.lateral).mean()) / (2 * MM) ** 2
        return max(b, 0.5 * lat2, 1e-3 * a)

    def hertz_approach(self, load: float, e_star: float) -> float:
        """Normal approach [m] of the Hertz estimate for ``load`` [N] (B regularised near 0)."""
        a, _ = self.curvatures
        return hertz_exact(a, self._b_effective(), load, e_star).approach

    def load_for_approach(self, approach: float, e_star: float) -> float:
        """Hertz-estimate load [N] for the normal approach ``approach`` [m] (sizes grids)."""
        require_finite_positive("approach", approach, "m")
        # The approach under 1 N, once per gap and E*: the load split's root search asks for it
        # at every step (2037 Hertz solves of the 210-case study were this one value).
        memo = self.__dict__.setdefault("_unit_approach", {})
        if e_star not in memo:
            memo[e_star] = self.hertz_approach(1.0, e_star)
        return (approach / memo[e_star]) ** 1.5

    def region(self, level: float) -> tuple[float, float, float]:
        """(s_lo, s_hi, x_half) [m] bounding {h < level} around the contact point."""
        inside = self.lateral < level
        k0 = int(np.argmin(self.lateral))
        # The run of ``inside`` around k0: from the nearest point outside on either side (a
        # walk point by point took 0.4 ms over a patch's thousands of 2 µm table steps).
        left = np.flatnonzero(~inside[:k0])
        lo = int(left[-1]) + 1 if left.size else 0
        right = np.flatnonzero(~inside[k0 + 1 :])
        hi = k0 + int(right[0]) if right.size else self.s.size - 1
        seg = slice(lo, hi + 1)
        room = np.clip(level - self.lateral[seg], 0.0, None)
        x_half = float(np.max(np.sqrt(2.0 * self.rolling_radius[seg] * room / self.projection[seg])))
        return float(self.s[lo]), float(self.s[hi]), x_half

    def window_for_approach(self, approach: float, margin: float = 1.25) -> Window:
        """Window [m] around {h < approach/2} (the Hertz patch for a quadratic gap) × margin.

        Raises:
            InvalidInputError: the patch would reach the end of a profile, or the limit
                towards the neighbouring patch.
        """
        s_lo, s_hi, x_half = self.region(0.5 * approach)
        k_edge = [s_lo <= self.s[0] + 1e-12, s_hi >= self.s[-1] - 1e-12]
        for side, hit in zip((0, 1), k_edge):
            if hit:
                what = (
                    "the end of the wheel or rail profile"
                    if self.ends[side] == "profile"
                    else "the limit towards the neighbouring contact point"
                )
                raise InvalidInputError(
                    f"the patch at y_rail = {self.point.y_rail / MM:.2f} mm reaches {what} "
                    f"(s = {self.valid[side] / MM:+.2f} mm): the load or approach "
                    f"({approach / MM:.4g} mm) is too large for these profiles"
                )
        cs, hs = 0.5 * (s_lo + s_hi), 0.5 * (s_hi - s_lo)
        hs = max(hs, 0.05 * x_half)
        hx, hs = margin * x_half, margin * hs
        lo = max(cs - hs, self.valid[0])
        hi = min(cs + hs, self.valid[1])
        return Window(-hx, hx, lo, hi)

    def window(self, load: float, e_star: float, margin: float = 1.25) -> Window:
        """Window [m] for ``load`` [N]: :meth:`window_for_approach` at the Hertz-estimate approach."""
        return self.window_for_approach(self.hertz_approach(load, e_star), margin)

    def check_patch(self, result: ContactResult) -> None:
        """Raise InvalidInputError if the solved patch touches the limits of the gap's definition."""
        field_ = result.pressure
        if field_ is None:
            # Closed-form methods: the ellipse's lateral extent about its centroid.
            cy = result.summary.centroid[1]
            cy = 0.0 if not math.isfinite(cy) else cy
            edges = (cy - result.summary.semi_axis_y, cy + result.summary.semi_axis_y)
        else:
            rows = np.flatnonzero(field_.contact.any(axis=1))
            if rows.size == 0:
                return
            dy = field_.cell[1]
            edges = (field_.y[rows[0]] - dy, field_.y[rows[-1]] + dy)
        for side, s_edge in enumerate(edges):
            beyond = s_edge < self.valid[0] if side == 0 else s_edge > self.valid[1]
            if beyond:
                what = "end of the wheel or rail profile" if self.ends[side] == "profile" else "neighbouring patch"
                raise InvalidInputError(
                    f"the contact patch reaches the {what} at s = {self.valid[side] / MM:+.2f} mm of "
                    f"the patch at y_rail = {self.point.y_rail / MM:.2f} mm: the load is too large "
                    "for these profiles"
                )


def _monotone_run(s: np.ndarray, k: int) -> tuple[int, int]:
    """Largest index range around k on which s is strictly increasing."""
    # The nearest non-increasing steps on either side of k (a vectorised walk: the tables
    # hold tens of thousands of points).
    flat = np.flatnonzero(~(np.diff(s) > 0))
    before = flat[flat < k]
    after = flat[flat >= k]
    lo = int(before[-1]) + 1 if before.size else 0
    hi = int(after[0]) if after.size else s.size - 1
    return lo, hi


def _frame_curve(placed, point: ContactPoint, step: float):
    """The placed profile sampled and expressed in the contact frame: (s, ζ, u) arrays."""
    u, yt, zt = placed.sampled(step)
    c, sn = math.cos(point.contact_angle), math.sin(point.contact_angle)
    dy, dz = yt - point.y_track, zt - point.z_track
    return dy * c - dz * sn, dy * sn + dz * c, u, yt


def build_gap(
    search: ContactSearch,
    point: ContactPoint,
    basin: tuple[float, float] | None = None,
    *,
    step: float = TABLE_STEP,
) -> WheelRailGap:
    """The gap of the patch around ``point`` (its frame) over the track-y range ``basin``.

    Raises:
        InvalidInputError: the profiles interpenetrate in this frame at zero load.
    """
    basin = basin or point.basin
    wheel_radius = search.installation.wheel_radius
    s_r, z_r, _, y_r = _frame_curve(search.rail, point, step)
    s_w, z_w, u_w, y_w = _frame_curve(search.wheel, point, step)
    kr = int(np.argmin(np.abs(s_r) + np.abs(z_r)))
    kw = int(np.argmin(np.abs(s_w) + np.abs(z_w - (z_r[kr] - point.clearance * math.cos(point.contact_angle)))))
    r_lo, r_hi = _monotone_run(s_r, kr)
    w_lo, w_hi = _monotone_run(s_w, kw)
    # Basin limits (track y) mapped to s along the rail.
    in_basin = (y_r >= basin[0]) & (y_r <= basin[1])
    b_idx = np.flatnonzero(in_basin)
    s_basin = (s_r[b_idx].min(), s_r[b_idx].max()) if b_idx.size else (-np.inf, np.inf)
    lo_candidates = [(s_r[r_lo], "profile"), (s_w[w_lo], "profile"), (s_basin[0], "patch")]
    hi_candidates = [(s_r[r_hi], "profile"), (s_w[w_hi], "profile"), (s_basin[1], "patch")]
    s_lo, end_lo = max(lo_candidates, key=lambda t: t[0])
    s_hi, end_hi = min(hi_candidates, key=lambda t: t[0])
    # A basin limit at the end of the common range is a profile end.
    if end_lo == "patch" and basin[0] <= search.y[0] + 1e-12:
        end_lo = "profile"
    if end_hi == "patch" and basin[1] >= search.y[-1] - 1e-12:
        end_hi = "profile"
    if not s_hi > s_lo:
        raise InvalidInputError(f"empty gap range for the contact point at y_rail = {point.y_rail / MM:.2f} mm")
    n = int(math.ceil((s_hi - s_lo) / step)) + 1
    s = np.linspace(s_lo, s_hi, n)
    rs, re_ = slice(r_lo, r_hi + 1), slice(w_lo, w_hi + 1)
    zeta_r = np.interp(s, s_r[rs], z_r[rs])
    zeta_w = np.interp(s, s_w[re_], z_w[re_])
    u_wheel = np.interp(s, s_w[re_], u_w[re_])
    lateral = zeta_r - zeta_w
    k_min = int(np.argmin(lateral))
    clearance = float(lateral[k_min])
    if clearance < -1e-9:
        raise InvalidInputError(
            f"the wheel and rail profiles interpenetrate by {-clearance / MM:.4g} mm at zero load "
            f"(s = {s[k_min] / MM:+.2f} mm from the contact point at y_rail = {point.y_rail / MM:.2f} mm): "
            "check the profiles' conventions and the wheel position"
        )
    slope_w = np.gradient(zeta_w, s)
    gamma = point.contact_angle
    projection = math.cos(gamma) + math.sin(gamma) * slope_w
    rho = wheel_radius + search.wheel.profile.z(np.clip(u_wheel, search.wheel.profile.y_min,
                                                        search.wheel.profile.y_max))
    gap = WheelRailGap(
        point=point,
        s=s,
        lateral=lateral - clearance,
        rolling_radius=np.asarray(rho),
        projection=np.clip(projection, 1e-3, None),
        valid=(float(s_lo), float(s_hi)),
        ends=(end_lo, end_hi),
        normal_clearance=max(clearance, 0.0),
    )
    # A placed wheel that is more than a body of revolution about a horizontal axle across the
    # track (a yawed wheelset's wheel) replaces the gap by its exact one; see PlacedProfile.
    return search.wheel.patch_gap(gap, search.rail)


def search_gap(search: ContactSearch, point: ContactPoint, basin: tuple[float, float] | None = None) -> WheelRailGap:
    """:func:`build_gap` of ``search``, memoised on it (``search.gaps``).

    A gap depends only on the search, the point and the basin, never on the load, so the
    cases of a load sweep on one cached search (a study's worker) build each gap once,
    with its exact minimum and curvatures (the expensive part for a yawed wheel).
    """
    key = (point.index, basin or point.basin)
    gap = search.gaps.get(key)
    if gap is None:
        gap = search.gaps[key] = build_gap(search, point, basin)
    return gap


# ---------------------------------------------------------------------------- patches


@dataclass(frozen=True, eq=False)
class WheelRailPatch:
    """A contact patch: one or several merged contact points and its gap.

    Attributes:
        index: patch number (0 the touching one, then by clearance).
        point: the point whose frame the gap uses (the lowest clearance of the group).
        points: all contact points merged into this patch.
        gap: the patch's :class:`WheelRailGap`.
    """

    index: int
    point: ContactPoint
    points: tuple[ContactPoint, ...]
    gap: WheelRailGap

    @property
    def contact_angle(self) -> float:
        return self.point.contact_angle

    def normal_approach(self, approach: float) -> float:
        """Normal approach δ_i [m] of this patch for the common vertical approach ``approach`` [m]."""
        return approach * math.cos(self.contact_angle) - self.gap.normal_clearance

    def hertz_force(self, normal_approach: float, e_star: float) -> float:
        """Hertz-estimate normal force [N] at ``normal_approach`` [m] (0 when not touching)."""
        if normal_approach <= 0.0:
            return 0.0
        return self.gap.load_for_approach(normal_approach, e_star)


def _weights(patches, load_component: str) -> list[float]:
    if load_component == "vertical":
        return [math.cos(p.contact_angle) for p in patches]
    if load_component == "normal":
        return [1.0 for _ in patches]
    raise InvalidInputError(f"load component {load_component!r} must be 'vertical' or 'normal'")


def _hertz_common_approach(patches, load, e_star, weights) -> float:
    """Vertical approach δ [m] with Σ w_i N_i(δ) = load using the Hertz force laws."""

    def excess(d):
        return sum(w * p.hertz_force(p.normal_approach(d), e_star) for p, w in zip(patches, weights)) - load

    p0 = patches[0]
    d0 = (p0.gap.hertz_approach(load / weights[0], e_star) + p0.gap.normal_clearance) / math.cos(p0.contact_angle)
    hi = d0
    while excess(hi) < 0:
        hi *= 2.0
    return float(brentq(excess, 0.0, hi, xtol=1e-15, rtol=1e-12))


def wheel_rail_patches(
    search: ContactSearch, load: float, e_star: float, *, load_component: str = "vertical"
) -> list[WheelRailPatch]:
    """Group the contact points of ``search`` into patches and build their gaps.

    Points whose clearance exceeds 1.5× the expected vertical approach (Hertz estimate of
    the touching point for ``load``) are dropped; neighbouring points whose gap barrier
    lies below the expected approach are merged into one patch (one frame, the frame of
    the lower point, over the union of their basins): their patches would join.
    """
    load = require_finite_positive("wheel load", load, "N")
    first = search_gap(search, search.contact)
    first_patch = WheelRailPatch(0, search.contact, (search.contact,), first)
    w0 = _weights([first_patch], load_component)[0]
    expected = first.hertz_approach(load / w0, e_star) / math.cos(search.contact.contact_angle)
    reach = 1.5 * expected
    candidates = sorted((p for p in search.points if p.clearance < reach), key=lambda p: p.y_track)
    groups: list[list[ContactPoint]] = [[candidates[0]]]
    for p in candidates[1:]:
        q = groups[-1][-1]
        between = (search.y >= q.y_track) & (search.y <= p.y_track)
        barrier = float(search.gap[between].max()) if between.any() else 0.0
        if barrier < expected:
            groups[-1].append(p)
        else:
            groups.append([p])
    patches = []
    for group in groups:
        lead = min(group, key=lambda p: p.clearance)
        basin = (min(p.basin[0] for p in group), max(p.basin[1] for p in group))
        gap = first if (len(group) == 1 and lead is search.contact) else search_gap(search, lead, basin)
        patches.append(WheelRailPatch(-1, lead, tuple(group), gap))
    patches.sort(key=lambda p: (p.point.clearance, p.point.y_track))
    return [WheelRailPatch(i, p.point, p.points, p.gap) for i, p in enumerate(patches)]


def wheel_rail_problems(
    wheel: Profile,
    rail: Profile,
    installation: Installation,
    load: float,
    e_star: float,
    *,
    load_component: str = "vertical",
    options: dict | None = None,
) -> list[tuple[ContactPoint, NormalProblem]]:
    """One :class:`NormalProblem` per patch, the load split by the Hertz force laws.

    The split uses one common vertical approach and each patch's Hertz force–approach
    relation; :func:`solve_wheel_rail` refines it with the chosen method. Each problem's
    gap is a :class:`WheelRailGap` (its ``curvatures`` feed Hertz).
    """
    search = contact_search(wheel, rail, installation)
    patches = wheel_rail_patches(search, load, e_star, load_component=load_component)
    weights = _weights(patches, load_component)
    approach = _hertz_common_approach(patches, load, e_star, weights)
    out = []
    for p in patches:
        force = p.hertz_force(p.normal_approach(approach), e_star)
        if force <= 0.0:
            continue
        out.append(
            (p.point, NormalProblem(gap=p.gap, e_star=e_star, load=force, curvatures=p.gap.curvatures,
                                    options=dict(options or {})))
        )
    return out


# ---------------------------------------------------------------------------- solve


@dataclass(frozen=True, eq=False)
class WheelRailResult:
    """Result of :func:`solve_wheel_rail` (SI).

    Attributes:
        method: the method used per patch.
        search: the contact search.
        patches: the loaded patches.
        results: one :class:`ContactResult` per patch (same order); fields in the patch's
            contact-plane frame (x rolling, y = s along the tangent).
        approach: common vertical approach δ [m].
        load: the prescribed load [N]; load_component: "vertical" or "normal".
    """

    method: str
    search: ContactSearch
    patches: tuple[WheelRailPatch, ...]
    results: tuple[ContactResult, ...]
    approach: float
    load: float
    load_component: str

    @property
    def normal_force(self) -> float:
        """Σ N_i [N]."""
        return float(sum(r.summary.normal_force for r in self.results))

    @property
    def vertical_force(self) -> float:
        """Σ N_i cos γ_i [N]."""
        return float(sum(r.summary.normal_force * math.cos(p.contact_angle)
                         for p, r in zip(self.patches, self.results)))

    @property
    def lateral_force(self) -> float:
        """Σ N_i sin γ_i [N], the normal forces' lateral component on the wheel (+ towards the field)."""
        return float(sum(r.summary.normal_force * math.sin(p.contact_angle)
                         for p, r in zip(self.patches, self.results)))

    def records(self) -> list[dict]:
        """One JSON-ready row per patch (result_record plus patch geometry), then the total."""
        rows = []
        for p, r in zip(self.patches, self.results):
            row = {"patch": p.index}
            row.update(result_record(r))
            row.update(
                contact_angle_deg=math.degrees(p.contact_angle),
                y_wheel_mm=p.point.y_wheel / MM,
                y_rail_mm=p.point.y_rail / MM,
                rolling_radius_mm=p.point.rolling_radius / MM,
                clearance_mm=p.point.clearance / MM,
                points=len(p.points),
                curvature_trusted=p.point.curvature_trusted,
            )
            rows.append(row)
        rows.append(
            {
                "patch": "total",
                "method": self.method,
                "patches": len(self.results),
                "normal_force_N": self.normal_force,
                "vertical_force_N": self.vertical_force,
                "lateral_force_N": self.lateral_force,
                "vertical_approach_mm": self.approach / MM,
                "load_N": self.load,
                "load_component": self.load_component,
                "shift_mm": self.search.installation.shift / MM,
            }
        )
        return rows


_HERTZ_METHODS = ("hertz", "hertz-table")


def solve_wheel_rail(
    wheel: Profile,
    rail: Profile,
    installation: Installation | None = None,
    *,
    load: float,
    e_star: float,
    method: str = "grid",
    load_component: str = "vertical",
    settings=None,
    tolerance: float = 1e-4,
    max_iterations: int = 20,
    **options,
) -> WheelRailResult:
    """Solve the wheel/rail normal contact: all patches with one common approach.

    Args:
        wheel, rail: profiles; installation: where the wheel sits (default standard).
        load: wheel load Q [N] (its vertical component unless load_component="normal").
        e_star: contact modulus E* [Pa].
        method: "grid" (approach-controlled grid solves per patch), "hertz"/"hertz-table"
            (each patch's curvatures), or any method of :mod:`tcontact.normal.methods` (a single
            patch is solved load-controlled; several patches get the Hertz split).
        settings: :class:`tcontact.normal.grid.GridSettings` for the grid method.
        tolerance: relative force error of the load split [-].
        max_iterations: root-search iterations for the split.

    Raises:
        NoContactError: no contact within the profiles.
        InvalidInputError: a patch runs off the profiles, interpenetration, bad values.
        NotConvergedError: the load split did not converge.
    """
    search = contact_search(wheel, rail, installation or Installation())
    return solve_search(search, load=load, e_star=e_star, method=method, load_component=load_component,
                        settings=settings, tolerance=tolerance, max_iterations=max_iterations, **options)


def solve_search(
    search: ContactSearch,
    *,
    load: float,
    e_star: float,
    method: str = "grid",
    load_component: str = "vertical",
    settings=None,
    tolerance: float = 1e-4,
    max_iterations: int = 20,
    **options,
) -> WheelRailResult:
    """Solve the patches of a contact search (any placement: :func:`solve_wheel_rail` or a
    wheelset's wheel); arguments as for :func:`solve_wheel_rail`."""
    load = require_finite_positive("wheel load", load, "N")
    patches = wheel_rail_patches(search, load, e_star, load_component=load_component)
    weights = _weights(patches, load_component)
    approach_h = _hertz_common_approach(patches, load, e_star, weights)
    active = [(p, w) for p, w in zip(patches, weights) if p.normal_approach(approach_h) > 0.0]
    warn_untrusted_curvature(method, search.wheel.profile, search.rail.profile, [p.point for p, _ in active])
    grid_options = dict(options)
    if settings is not None:
        grid_options["settings"] = settings

    if method in _HERTZ_METHODS:
        results = _solve_patches(active, approach_h, e_star, method, {}, {})
        return WheelRailResult(method, search, tuple(p for p, _ in active), tuple(results),
                               _vertical_approach(active, results, approach_h), load, load_component)
    if method == "grid" and len(active) != 1:
        return _grid_split(search, patches, weights, load, e_star, approach_h, grid_options, tolerance,
                           max_iterations, load_component)
    if method != "grid" and len(active) > 1:
        warnings.warn(
            f"method {method!r} has no approach control here: the load is split between the "
            f"{len(active)} patches by their Hertz force laws",
            RuntimeWarning,
            stacklevel=2,
        )
    if method == "grid":
        results = _solve_patches(active, approach_h, e_star, method, {method: grid_options}, grid_options)
    else:
        results = _solve_patches(active, approach_h, e_star, method, {}, options)
    approach = _vertical_approach(active, results, approach_h)
    if method == "grid":
        others = [q for q in patches if q is not active[0][0] and q.normal_approach(approach) > 0.0]
        if others:
            # The grid approach reaches another patch that Hertz did not: share the load.
            return _grid_split(search, patches, weights, load, e_star, approach, grid_options,
                               tolerance, max_iterations, load_component)
    return WheelRailResult(method, search, tuple(p for p, _ in active), tuple(results), approach,
                           load, load_component)


def _solve_patches(active, approach: float, e_star: float, method: str, problem_options: dict,
                   options: dict) -> list[ContactResult]:
    """Each active patch solved load-controlled with its Hertz share of the common ``approach`` [m]."""
    results = []
    for p, _ in active:
        force = p.hertz_force(p.normal_approach(approach), e_star)
        problem = NormalProblem(gap=p.gap, e_star=e_star, load=force, curvatures=p.gap.curvatures,
                                options=problem_options)
        res = solve(problem, method, **options)
        p.gap.check_patch(res)
        results.append(res)
    return results


def _vertical_approach(active, results, fallback: float) -> float:
    """Common vertical approach [m] from a single patch's own normal approach, else ``fallback``."""
    if len(active) != 1 or results[0].summary.approach is None:
        return fallback
    p = active[0][0]
    return (results[0].summary.approach + p.gap.normal_clearance) / math.cos(p.contact_angle)


def _grid_split(search, patches, weights, load, e_star, approach0, grid_options, tol, max_iter,
                load_component) -> WheelRailResult:
    """1-D root search on the common vertical approach with approach-controlled grid solves."""
    settings = grid_options.pop("settings", None) or GridSettings()
    # A fixed window per patch (sized for 1.5× the Hertz approach) keeps N_i(δ) smooth.
    windows = {}
    for p in patches:
        d = p.normal_approach(1.5 * approach0)
        if d > 0:
            windows[p.index] = p.gap.window_for_approach(d, settings.margin)

    def forces(d):
        out = {}
        for p in patches:
            dn = p.normal_approach(d)
            if dn <= 0 or p.index not in windows:
                continue
            try:
                res = solve_grid(p.gap, e_star, approach=dn, settings=settings, window=windows[p.index],
                                 **grid_options)
            except InvalidInputError as exc:
                if "too coarse" in str(exc) or "no cell is in contact" in str(exc):
                    continue  # a patch below grid resolution carries a negligible load
                raise
            out[p.index] = res
        total = sum(w * out[p.index].summary.normal_force for p, w in zip(patches, weights) if p.index in out)
        return total, out

    # Secant on φ(δ) = F(δ)^(2/3), nearly linear in δ for Hertz-like patches.
    d_prev, f_prev = None, None
    d = approach0
    for _ in range(max_iter):
        total, out = forces(d)
        err = (total - load) / load
        if abs(err) < tol:
            break
        phi = max(total, 0.0) ** (2.0 / 3.0)
        target = load ** (2.0 / 3.0)
        if d_prev is None or f_prev is None or phi == f_prev:
            d_new = d * (target / phi) if phi > 0 else 1.5 * d
        else:
            d_new = d + (target - phi) * (d - d_prev) / (phi - f_prev)
        d_prev, f_prev = d, phi
        d = d_new if d_new > 0 else 0.5 * d
    else:
        raise NotConvergedError(
            f"the load split between {len(patches)} patches did not converge in {max_iter} iterations "
            f"(force error {err:.2e})"
        )
    loaded = [p for p in patches if p.index in out]
    if not loaded:
        raise NoContactError("no patch carries load at the converged approach")
    results = []
    for p in loaded:
        p.gap.check_patch(out[p.index])
        results.append(out[p.index])
    return WheelRailResult("grid", search, tuple(loaded), tuple(results), d, load, load_component)
