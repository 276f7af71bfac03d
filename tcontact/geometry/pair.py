"""A wheel/rail profile pair over a range of lateral shifts: what a user checks first.

For each shift: the contact points of the pair as installed (the paper's Fig. 7 and the
distribution of contact points of its Fig. 15), with the curvature radii at each point, their
estimated errors and trust flags. Over the shifts: the rolling-radius difference
Δr(y) = r(y) − r(−y) of a symmetric wheelset (both wheels with this profile on rails with
this profile, the wheelset shifted by y; r(y) the rolling radius at the touching point) and
the equivalent conicity at amplitude ŷ:
- harmonic (describing-function) linearisation: the first Fourier sine coefficient of
  Δr(ŷ sin φ)/2 over one period, divided by ŷ (for a linear Δr = 2 λ y it gives λ; the
  approach of the equivalent-conicity definition of EN 15302 for a sinusoidal wheelset
  motion of amplitude ŷ);
- secant: Δr(ŷ) / (2 ŷ).
And per profile the effect of the gap smoothing: the largest and rms distance between the
raw and the smoothed points, with the estimated point noise and curvature fit length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError, NoContactError
from .installation import Installation
from .profiles import MM, PointProfile, Profile
from .search import ContactSearch, contact_search


@dataclass(frozen=True)
class ProfileSummary:
    """Point data and smoothing of one profile (SI; None fields for exact profiles).

    Attributes:
        name, body: the profile's.
        points: number of points (0 for an exact profile).
        noise: estimated point scatter σ̂ [m].
        smoothing: gap smoothing length [m] (nominal where adaptive).
        smoothing_range: (shortest, longest) smoothing length along the profile [m].
        adaptive: whether the smoothing length varies along the profile.
        smoothing_max, smoothing_rms: largest / rms |smoothed − raw| point distance [m].
        curvature_length: median curvature fit length [m].
        untrusted: (y_lo, y_hi) [m] ranges of untrusted curvature.
        joints: lateral positions [m] of the curvature jumps the smoothing kept.
    """

    name: str
    body: str
    points: int = 0
    noise: float | None = None
    smoothing: float | None = None
    smoothing_max: float | None = None
    smoothing_rms: float | None = None
    curvature_length: float | None = None
    untrusted: tuple = ()
    joints: tuple = ()
    smoothing_range: tuple = (0.0, 0.0)
    adaptive: bool = False


def smoothing_label(summary: ProfileSummary) -> str:
    """The smoothing in words and mm: "none", "1 mm" or "adaptive 0.74–1.73 mm"."""
    if not summary.smoothing:
        return "none"
    lo, hi = (v / 1e-3 for v in summary.smoothing_range)
    return f"adaptive {lo:.2f}–{hi:.2f} mm" if summary.adaptive else f"{summary.smoothing / 1e-3:g} mm"


def summarise_profile(profile: Profile) -> ProfileSummary:
    """:class:`ProfileSummary` of ``profile``."""
    if not isinstance(profile, PointProfile):
        return ProfileSummary(profile.name, profile.body)
    d = np.hypot(profile.y_smoothed - profile.y_points, profile.z_smoothed - profile.z_points)
    return ProfileSummary(
        profile.name, profile.body, int(profile.y_points.size), profile.noise, profile.smoothing,
        float(d.max()), float(np.sqrt(np.mean(d * d))), float(np.median(profile.windows)), profile.untrusted,
        profile.joints, (float(profile.smoothing_lengths.min()), float(profile.smoothing_lengths.max())),
        profile.adaptive_smoothing,
    )


@dataclass(frozen=True)
class PairReport:
    """Contact points over shifts, Δr(y) and the equivalent conicity (SI).

    Attributes:
        shifts: lateral shifts [m], shape (n,).
        searches: the contact search of each shift (None where there was no contact).
        errors: the no-contact message of each shift (None where there was contact).
        delta_r: Δr at each shift [m] where r(±shift) are both known, else NaN; shape (n,).
        amplitude: ŷ [m] of the equivalent conicity.
        conicity: harmonic-linearised equivalent conicity at ŷ [-] (None if Δr is unknown there).
        conicity_secant: Δr(ŷ)/(2ŷ) [-] (None if unknown).
        wheel, rail: :class:`ProfileSummary` of each profile.
    """

    shifts: np.ndarray
    searches: tuple
    errors: tuple
    delta_r: np.ndarray
    amplitude: float
    conicity: float | None
    conicity_secant: float | None
    wheel: ProfileSummary
    rail: ProfileSummary

    def rolling_radius(self) -> np.ndarray:
        """Rolling radius r at the touching point per shift [m] (NaN without contact)."""
        return np.array([s.contact.rolling_radius if s is not None else np.nan for s in self.searches])

    def point_rows(self) -> list[dict]:
        """One JSON-ready row (mm) per shift and contact point, with curvature errors [1/m]."""
        rows = []
        for shift, search in zip(self.shifts, self.searches):
            if search is None:
                continue
            w, r = search.wheel.profile, search.rail.profile
            for p in search.points:
                row = p.record(float(shift))
                row["wheel_curvature_error_per_m"] = float(w.curvature_error(p.y_wheel))
                row["rail_curvature_error_per_m"] = float(r.curvature_error(p.y_rail))
                rows.append(row)
        return rows


def harmonic_conicity(delta_r, amplitude: float, samples: int = 256) -> float:
    """First-harmonic equivalent conicity of Δr(y) (callable, [m] → [m]) at ``amplitude`` ŷ [m].

    λ = (1/(π ŷ)) ∫₀^{2π} Δr(ŷ sin φ)/2 · sin φ dφ, by the midpoint rule on ``samples`` points
    (exact to rounding for trigonometric polynomials of degree < samples).
    """
    phi = (np.arange(samples) + 0.5) * (2.0 * math.pi / samples)
    values = np.asarray(delta_r(amplitude * np.sin(phi)), dtype=np.float64)
    return float(np.sum(0.5 * values * np.sin(phi)) * (2.0 * math.pi / samples) / (math.pi * amplitude))


def _search_all(wheel, rail, installation, shifts):
    searches, errors = [], []
    for s in shifts:
        try:
            searches.append(contact_search(wheel, rail, _shifted(installation, float(s))))
            errors.append(None)
        except NoContactError as exc:
            searches.append(None)
            errors.append(str(exc))
    return searches, errors


def _shifted(installation: Installation, shift: float) -> Installation:
    from dataclasses import replace

    return replace(installation, shift=shift)


def pair_report(wheel: Profile, rail: Profile, installation: Installation | None = None, shifts=None,
                amplitude: float = 3.0 * MM) -> PairReport:
    """Contact points over ``shifts`` [m] (default −10..10 mm by 0.5 mm), Δr and λ_eq at ``amplitude``.

    Δr needs r at ±shift: shifts whose mirror is not in the list get NaN. The conicity needs
    Δr over [−ŷ, ŷ]: it is interpolated linearly between the shifts that have it, and left
    None when those do not cover ±ŷ.
    """
    installation = installation or Installation()
    shifts = np.asarray(np.arange(-20, 21) * 0.5 * MM if shifts is None else shifts, dtype=np.float64)
    if shifts.ndim != 1 or shifts.size == 0:
        raise InvalidInputError("give at least one shift")
    if not amplitude > 0:
        raise InvalidInputError(f"conicity amplitude {amplitude / MM:g} mm must be > 0")
    searches, errors = _search_all(wheel, rail, installation, shifts)
    radius = {round(float(s) / MM, 9): (x.contact.rolling_radius if x else math.nan) for s, x in zip(shifts, searches)}
    delta = np.array([radius[round(float(s) / MM, 9)] - radius.get(round(-float(s) / MM, 9), math.nan)
                      for s in shifts])
    known = np.isfinite(delta)
    conicity = secant = None
    if known.any() and shifts[known].min() <= -amplitude + 1e-12 and shifts[known].max() >= amplitude - 1e-12:
        ys, ds = shifts[known], delta[known]
        order = np.argsort(ys)

        def delta_r(y):
            return np.interp(y, ys[order], ds[order])

        conicity = harmonic_conicity(delta_r, amplitude)
        secant = float(delta_r(amplitude)) / (2.0 * amplitude)
    return PairReport(shifts, tuple(searches), tuple(errors), delta, amplitude, conicity, secant,
                      summarise_profile(wheel), summarise_profile(rail))


def contact_searches(report: PairReport) -> list[ContactSearch]:
    """The searches of the shifts that had contact."""
    return [s for s in report.searches if s is not None]
