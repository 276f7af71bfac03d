"""Hertz's solution for two elastic bodies touching at a point.

Two variants:

* :func:`hertz_exact` solves the eccentricity equation with complete elliptic integrals
  (Johnson, *Contact Mechanics*, 1985, §4.2) and is exact for quadratic gaps.
* :func:`hertz_tabulated` follows the paper (Lack & Gerlici, eqs. 1–4): a = α·c, b = β·c with
  c = ∛(3Q(1 − ν²)/(2E(A + B))) and α, β linearly interpolated in
  δ = arccos(|B − A|/(A + B)) from the classical printed table (:data:`CLASSICAL_TABLE`).

Curvatures follow the paper's eq. 1: A = ½(1/R1x + 1/R2x), B = ½(1/R1y + 1/R2y) [1/m], so the
undeformed gap is h = A x² + B y². The semi-axis along x is larger when A < B.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from ..errors import InvalidInputError, require_finite_positive
from ..results import ContactResult, PatchSummary, PressureField

#: Classical table of the Hertz coefficients (m ≡ α, n ≡ β) against δ in degrees, as printed
#: in Timoshenko & Goodier, *Theory of Elasticity* (2nd ed., 1951, §140) after Hertz. It agrees
#: with the exact values within 0.3 % for δ >= 30° and is 1–2.6 % off at 10–20°.
CLASSICAL_TABLE: tuple[tuple[float, float, float], ...] = (
    (10.0, 6.612, 0.319),
    (20.0, 3.778, 0.408),
    (30.0, 2.731, 0.493),
    (35.0, 2.397, 0.530),
    (40.0, 2.136, 0.567),
    (45.0, 1.926, 0.604),
    (50.0, 1.754, 0.641),
    (55.0, 1.611, 0.678),
    (60.0, 1.486, 0.717),
    (65.0, 1.378, 0.759),
    (70.0, 1.284, 0.802),
    (75.0, 1.202, 0.846),
    (80.0, 1.128, 0.893),
    (85.0, 1.061, 0.944),
    (90.0, 1.000, 1.000),
)


@dataclass(frozen=True)
class HertzSolution:
    """Hertz contact ellipse.

    Attributes:
        semi_axis_x, semi_axis_y: semi-axes along x and y [m].
        p_max: central pressure p0 = 3Q/(2πab) [Pa].
        area: πab [m²].
        approach: rigid-body approach δ [m] (None for the tabulated variant, which gives none).
        eccentricity: e = √(1 − (b/a)²) of the ellipse, a the major semi-axis [-].
        major_axis: "x" or "y", the direction of the major semi-axis.
        normal_force: the load Q [N].
        method: "hertz" (exact) or "hertz-table".
    """

    semi_axis_x: float
    semi_axis_y: float
    p_max: float
    area: float
    approach: float | None
    eccentricity: float
    major_axis: str
    normal_force: float
    method: str

    def pressure_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Ellipsoidal pressure p0·√(1 − (x/a)² − (y/b)²) [Pa] at points (x, y) [m]."""
        s = 1.0 - (np.asarray(x) / self.semi_axis_x) ** 2 - (np.asarray(y) / self.semi_axis_y) ** 2
        return self.p_max * np.sqrt(np.clip(s, 0.0, None))

    def to_result(self, x: np.ndarray | None = None, y: np.ndarray | None = None) -> ContactResult:
        """The common result; the pressure field is sampled on cell centres x, y if given [m]."""
        field = None
        if x is not None and y is not None:
            p = self.pressure_at(x[None, :], y[:, None])
            field = PressureField(x=np.asarray(x), y=np.asarray(y), pressure=p, contact=p > 0)
        summary = PatchSummary(
            normal_force=self.normal_force,
            approach=self.approach,
            p_max=self.p_max,
            area=self.area,
            semi_axis_x=self.semi_axis_x,
            semi_axis_y=self.semi_axis_y,
            centroid=(0.0, 0.0),
        )
        return ContactResult(method=self.method, summary=summary, pressure=field)


def curvatures_from_radii(rx: float, ry: float) -> tuple[float, float]:
    """Relative curvatures A = 1/(2 rx), B = 1/(2 ry) [1/m] of the gap h = x²/(2rx) + y²/(2ry)."""
    rx = require_finite_positive("radius rx", rx, "m")
    ry = require_finite_positive("radius ry", ry, "m")
    return 0.5 / rx, 0.5 / ry


def _check(A: float, B: float, load: float, e_star: float) -> None:
    require_finite_positive("relative curvature A", A, "1/m")
    require_finite_positive("relative curvature B", B, "1/m")
    require_finite_positive("normal load Q", load, "N")
    require_finite_positive("contact modulus E*", e_star, "Pa")


def eccentricity_from_ratio(ratio: float) -> float:
    """Eccentricity e of the contact ellipse for a curvature ratio B/A >= 1 (minor axis along y).

    Solves B/A = [E(e)/(1 − e²) − K(e)] / [K(e) − E(e)] (Johnson eq. 4.27) with Brent's method
    in m = e² (scipy's ``ellipk``/``ellipe`` take m).
    """
    if ratio < 1.0:
        raise InvalidInputError(f"curvature ratio B/A = {ratio:g} must be >= 1 here")
    if ratio - 1.0 < 1e-7:
        # Near the sphere B/A = 1 + (3/4)e² + O(e⁴); the quotient below loses all digits there.
        return math.sqrt(4.0 * (ratio - 1.0) / 3.0)

    def residual(m: float) -> float:
        k, e = ellipk(m), ellipe(m)
        return (e / (1.0 - m) - k) / (k - e) - ratio

    # The ratio grows monotonically from 1 (m → 0) to ∞ (m → 1); at the upper end of the
    # bracket, m = 1 − 1e-16 (within a few ulps of 1), it is about 4.8e14.
    upper = 1.0 - 1e-16
    if residual(upper) < 0.0:
        raise InvalidInputError(
            f"curvature ratio B/A = {ratio:g} is beyond what double precision resolves "
            f"(at most {residual(upper) + ratio:.3g}): the ellipse is a line contact"
        )
    m = brentq(residual, 1e-8, upper, xtol=1e-300, rtol=1e-15, maxiter=500)
    return math.sqrt(m)


def hertz_exact(A: float, B: float, load: float, e_star: float) -> HertzSolution:
    """Exact Hertz solution.

    Args:
        A, B: relative curvatures along x and y [1/m] (gap h = A x² + B y²).
        load: normal force Q [N].
        e_star: contact modulus E* [Pa] (:func:`tcontact.materials.combined_modulus`).
    """
    _check(A, B, load, e_star)
    small, large = min(A, B), max(A, B)
    e = eccentricity_from_ratio(large / small)
    m = e * e
    if m == 0.0:
        # Sphere: a³ = 3QR/(4E*) with R = 1/(2A).
        a = (3.0 * load / (8.0 * e_star * small)) ** (1.0 / 3.0)
        b = a
        k = math.pi / 2
    else:
        k, ee = ellipk(m), ellipe(m)
        # (K − E)/e² cancels for small e: use its series (π/4)(1 + 3m/8) there (error O(m²)).
        k_minus_e_over_m = math.pi / 4.0 * (1.0 + 0.375 * m) if m < 1e-5 else (k - ee) / m
        # Johnson eq. 4.28 rearranged: a³ = 3Q(K − E)/(2π E* A' e²), A' the smaller curvature.
        a = (3.0 * load * k_minus_e_over_m / (2.0 * math.pi * e_star * small)) ** (1.0 / 3.0)
        b = a * math.sqrt(1.0 - m)
    _check_representable(a, b, load)
    p0 = 3.0 * load / (2.0 * math.pi * a * b)
    approach = p0 * b * k / e_star
    major = "x" if A <= B else "y"
    sx, sy = (a, b) if major == "x" else (b, a)
    return HertzSolution(sx, sy, p0, math.pi * a * b, approach, e, major, load, "hertz")


def _check_representable(a: float, b: float, load: float) -> None:
    """Refuse inputs whose ellipse over- or underflows double precision (semi-axes a, b [m])."""
    area = math.pi * a * b
    if not (math.isfinite(a) and math.isfinite(b) and 0.0 < area < math.inf) or not math.isfinite(
        3.0 * load / (2.0 * area)
    ):
        raise InvalidInputError(
            f"the Hertz ellipse of load {load:g} N has semi-axes {a:g} × {b:g} m, beyond double precision: "
            "give radii, load and modulus of physical size"
        )


def hertz_coefficients_table(delta_deg: float) -> tuple[float, float]:
    """α (m) and β (n) linearly interpolated in δ [deg] from :data:`CLASSICAL_TABLE`."""
    table = np.array(CLASSICAL_TABLE)
    lo = table[0, 0]
    if not (lo <= delta_deg <= 90.0):
        raise InvalidInputError(
            f"δ = {delta_deg:.3f}° is outside the printed Hertz table ({lo:g}°–90°); "
            "use the exact variant for such elongated ellipses"
        )
    alpha = float(np.interp(delta_deg, table[:, 0], table[:, 1]))
    beta = float(np.interp(delta_deg, table[:, 0], table[:, 2]))
    return alpha, beta


def hertz_tabulated(A: float, B: float, load: float, e_star: float) -> HertzSolution:
    """The paper's tabulated Hertz variant (eqs. 2–4); no approach is given by this variant.

    c = ∛(3Q/(4E*(A + B))), which equals the paper's ∛(3Q(1 − ν²)/(2E(A + B))) for two bodies
    of the same material.
    """
    _check(A, B, load, e_star)
    delta = math.degrees(math.acos(abs(B - A) / (A + B)))
    alpha, beta = hertz_coefficients_table(delta)
    c = (3.0 * load / (4.0 * e_star * (A + B))) ** (1.0 / 3.0)
    a, b = alpha * c, beta * c
    _check_representable(a, b, load)
    major = "x" if A <= B else "y"
    sx, sy = (a, b) if major == "x" else (b, a)
    e = math.sqrt(max(0.0, 1.0 - (b / a) ** 2))
    p0 = 3.0 * load / (2.0 * math.pi * a * b)
    return HertzSolution(sx, sy, p0, math.pi * a * b, None, e, major, load, "hertz-table")


def hertz_result(A: float, B: float, load: float, e_star: float, *, tabulated: bool = False) -> ContactResult:
    """Hertz as a :class:`ContactResult`, with its wall time."""
    start = time.perf_counter()
    sol = (hertz_tabulated if tabulated else hertz_exact)(A, B, load, e_star)
    res = sol.to_result()
    return ContactResult(res.method, res.summary, None, None, time.perf_counter() - start)
