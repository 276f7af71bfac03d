"""Gap smoothing of point profiles that keeps the curvature jumps of arc joints.

Measured points carry µm noise that, left in the gap, is roughness with spurious contact
points; smoothing removes it but also smears the real curvature jumps where the circular
arcs of a profile meet (60E1: 1/300 → 1/80 per mm at y = ±10.5 mm). A contact next to such
a joint then comes out with the wrong pressure (60E1 at 0.4–1.3 mm from its R300/R80 joint:
−3.8 % in grid p_max with 1 mm of plain smoothing and no noise at all).

So the smoother is a partially linear model (Speckman 1988; Green & Silverman 1994, §4.5):
each coordinate v(s) ∈ {y(s), z(s)} along the arc length s is

    v(s) = g(s) + Σ_j c_j b(s − s_j),   b(t) = ½ t|t| exp(−(t/a)²),

g a cubic smoothing spline (penalty λ ∫ g''² ds, λ = L⁴/h̄, Reinsch 1967; scipy
``make_smoothing_spline``) and one basis function per detected curvature jump s_j, smooth
but for its jump of b'' (by 2) at t = 0, so that c_j carries the jump of v'' there
(a = :data:`JOINT_BASIS_WIDTH` keeps it local). c_j comes from the local fit that found
the jump (below: unbiased where the curvature is linear over ±W on both sides), not from
the penalised fit: ∫ g''² would rather put curvature into c_j than into g and so over-
estimates the jump. g = S(v − Σ c_j b_j), S the plain smoothing spline. Without jumps it
is the plain smoothing spline.

Curvature jumps are found by a local test: around each point, in the frame of the window's
chord (as :mod:`tcontact.geometry.curvature`), the normal offset over ±W is fitted by a cubic
plus c·t₊² (a jump of curvature at the point, Müller 1992 "Change-points in nonparametric
regression analysis", Ann. Statist. 20) and the t statistic of c against the point noise is
formed. Local maxima above :data:`JUMP_THRESHOLD` (at least W apart) are candidates; the
position is then found by least squares within ±W/2 of the candidate. A candidate is
dropped when the positions tried there show a jump of the opposite sign nearly as
significant (:data:`JUMP_AMBIGUITY`: two features in one window), and kept only if its
curvature jump is the same at W, 3W/4 and W/2 within :data:`JUMP_CONSISTENCY` standard
errors: a real jump is one size at every scale, whereas a fast but smooth change of
curvature (the edge of a wear hollow) looks like a jump that grows with the window. On
the synthetic worn 60E1 with 3 µm noise (tests/worn_profiles.py, 12 seeds) this finds the
field-side R300/R80 joint (10.5 mm, within 0.6 mm) and R80/R13 joint and not the wear
hollow's edges (nor the gauge-side joints next to them); on the worn S1002's hollow tread 3 of 12 seeds gave a weak spurious
jump of ~5 /m at t = 6–7 (docs/geometry.md), which is why the threshold is 8 (the 60E1's
R300/R80 joints reach t = 10–12).

The smoothing length may vary along the profile (``noise`` given, the default for measured
files): where the shape changes fast (the edge of a wear hollow: the worn 60E1's
curvature doubles within 2 mm) a long smoothing rounds it, where it is nearly an arc a
short one leaves noise in the gap. Each point gets the length that balances the two for
the gap itself: a cubic smoothing spline acts like a fourth-order kernel of width ~L
(Silverman 1984, "Spline smoothing: the equivalent variable kernel method", Ann. Statist.
12), so its bias is ∝ L⁴ |r⁗| and its noise variance ∝ σ² h̄ / L (σ the point scatter,
h̄ the point spacing); the sum is least for L⁹ ∝ σ² h̄ / |r⁗|², taken here as

    L(s) = clip((σ² h̄ / |r⁗(s)|²)^(1/9), ADAPTIVE_RANGE)     (lengths in mm)

with the kernel's constants set to 1 (0.8× and 1.25× this were measured and are worse on
the worn pair, docs/geometry.md). r⁗ = (y⁗, z⁗) along s comes from a pilot smoothing
over :data:`PILOT_LENGTH`, itself smoothed over the same length, and is taken as its
largest value within ±:data:`REACH` (the smoothing's reach). A varying L is one
smoothing spline with point weights wᵢ = (L₀/Lᵢ)⁴ and λ = L₀⁴/h̄: locally the penalty
then balances the data term over Lᵢ.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_smoothing_spline
from scipy.ndimage import maximum_filter1d

from .curvature import arc_length

MM = 1e-3
#: Half width W of the jump test's fit [m]: at 0.1 mm spacing and 3 µm noise the 60E1's
#: R300/R80 jump (9.2 /m) gives t ≈ 11 over ±8 mm but only ≈ 2 over ±4 mm.
JUMP_WINDOW = 8.0 * MM
#: t statistic a curvature jump must reach to be a candidate (pure Gaussian noise: ~10⁻¹⁵ per
#: test; what reaches 6–7 is the cubic's misfit of a wear hollow, not a joint).
JUMP_THRESHOLD = 8.0
#: Range [m] of the adaptive smoothing length (guards against a vanishing or huge |r⁗|).
ADAPTIVE_RANGE = (0.5 * MM, 3.0 * MM)
#: Smoothing length [m] of the pilot estimate of r⁗ for the adaptive length.
PILOT_LENGTH = 2.0 * MM
#: Half width [m] of the running maximum of |r⁗|: the smoothing's reach, about 2 L at its
#: typical L ≈ 1 mm (Silverman's 1984 equivalent kernel of the cubic smoothing spline,
#: ½ e^(−|u|/√2) sin(|u|/√2 + π/4), is still 28 % of its central value at |u| = 2 and
#: positive up to 3.3). Measured on the worn pair (docs/geometry.md): 1, 1.5, 2, 2.5, 3 mm
#: trade p_max (better short) against area (better long); 2 mm keeps both within 3 %.
REACH = 2.0 * MM
#: A candidate's jump at W/2 and 3W/4 must agree with W's within this many standard errors.
JUMP_CONSISTENCY = 3.0
#: A candidate is dropped when, over the positions :func:`_refine` tries, the largest |t| of
#: the opposite sign reaches this fraction of the largest |t|: its window then holds two
#: features of opposite sign (a joint next to a wear hollow's edge) that one jump term
#: cannot tell apart. Isolated joints give 0.34–0.74 (60E1 R300/R80 and R80/R13 on the
#: worn 60E1 of tests/worn_profiles.py, 3 µm noise, 12 seeds); a joint 3.6 mm from a hollow's
#: edge 0.93–1.0 (the worn 60E1 at −14.1 mm, the worn S1002 at −49.3 mm).
JUMP_AMBIGUITY = 0.85
#: Width [m] of each joint's basis function ½ t|t| exp(−(t/a)²): several smoothing lengths,
#: so that its smooth part is left to the spline.
JOINT_BASIS_WIDTH = 12.0 * MM
#: Smallest point noise [m] the test assumes (tabulated shapes scatter by their last digit).
NOISE_FLOOR = 0.1e-6


def jump_statistics(y, z, half: float, noise: float, offset: float = 0.0, at=None):
    """t statistic and size of a curvature jump at each point, from a fit over ±``half`` [m].

    Args:
        y, z: points [m], shape (n,), y increasing.
        half: half width of the fit window along the arc [m].
        noise: point scatter [m].
        offset: position of the tested jump past each point along the chord [m].
        at: indices of the points to test (default: all).

    Returns:
        (t, jump, chord): t and jump shape (n,) (or that of ``at``), chord (…, 2); jump
        [1/m] is the jump of n'' across the chord (the curvature jump where the window is
        flat in its chord frame), chord the unit chord (dy, dz); t = 0 where either side
        of the window has fewer than 4 points or its fit is singular.
    """
    n = y.size
    s = arc_length(y, z)
    at = np.arange(n) if at is None else np.atleast_1d(at)
    lo = np.searchsorted(s, s[at] - half, side="left")
    hi = np.searchsorted(s, s[at] + half, side="right")
    idx = lo[:, None] + np.arange(int(np.max(hi - lo)))[None, :]
    w = (idx < hi[:, None]).astype(np.float64)
    idx = np.minimum(idx, n - 1)
    cy, cz = y[hi - 1] - y[lo], z[hi - 1] - z[lo]
    norm = np.hypot(cy, cz)
    c, sn = (cy / norm)[:, None], (cz / norm)[:, None]
    dy, dz = y[idx] - y[at][:, None], z[idx] - z[at][:, None]
    t = (dy * c + dz * sn) / half  # along the chord, scaled to ±1
    nn = (-dy * sn + dz * c) / half
    tp = np.maximum(t - offset / half, 0.0)
    phi = np.stack([np.ones_like(t), t, t * t, t**3, tp * tp], axis=-1)
    ok = (np.sum(w * (t < offset / half), axis=1) >= 4) & (np.sum(w * (t > offset / half), axis=1) >= 4)
    a = np.einsum("imk,iml,im->ikl", phi, phi, w)
    # A window whose points do not pin down the five terms (e.g. a rail file's vertical side,
    # points that differ in y by nanometres while the chord frame is tilted) is not tested.
    ok &= np.linalg.cond(np.where(ok[:, None, None], a, np.eye(5))) < 1e12
    a[~ok] = np.eye(5)
    a_inv = np.linalg.inv(a)
    coef = np.einsum("ikl,il->ik", a_inv, np.einsum("imk,im,im->ik", phi, nn, w))
    tstat = np.where(ok, coef[:, 4] / (noise / half * np.sqrt(a_inv[:, 4, 4])), 0.0)
    return tstat, np.where(ok, 2.0 * coef[:, 4] / half, 0.0), np.column_stack([c[:, 0], sn[:, 0]])


def _refine(y, z, s, i: int, half: float, noise: float) -> tuple[float, np.ndarray, float]:
    """Position [m], jump (Δy'', Δz'') [1/m] and ambiguity of the jump tested at point i.

    The jump is placed anywhere within ±W/2 of the point (in steps of a quarter spacing) in
    the fixed window around it; in a fixed window the residual falls by t²σ² when the jump
    term is added, so the largest |t| is the least-squares position. (The strongest
    candidate of a joint whose window also holds a fast curvature change elsewhere can lie
    a few mm off the joint.) The ambiguity is the largest |t| of the opposite sign over the
    same positions, as a fraction of the largest |t| (see :data:`JUMP_AMBIGUITY`).
    """
    h = 0.5 * (s[min(i + 1, s.size - 1)] - s[max(i - 1, 0)])
    offsets = np.arange(-0.5 * half, 0.5 * half + 0.125 * h, 0.25 * h)
    fits = [jump_statistics(y, z, half, noise, off, at=i) for off in offsets]
    tstats = np.array([float(f[0][0]) for f in fits])
    k = int(np.argmax(np.abs(tstats)))
    opposite = np.abs(tstats[np.sign(tstats) == -np.sign(tstats[k])])
    ambiguity = float(opposite.max() / abs(tstats[k])) if opposite.size and tstats[k] != 0 else 0.0
    _, jump, chord = fits[k]
    # A curvature jump Δκ changes the second arc-length derivatives by Δκ times the normal.
    return float(s[i] + offsets[k]), float(jump[0]) * np.array([-chord[0, 1], chord[0, 0]]), ambiguity


def _consistent(y, z, s, position: float, half: float, noise: float) -> bool:
    """Is the jump at arc length ``position`` [m] one size at W, 3W/4 and W/2?

    Each smaller window's jump must agree with W's within :data:`JUMP_CONSISTENCY` of its
    own standard errors; the test sits at the refined position, so a window never holds
    the jump off-centre.
    """
    k = int(np.argmin(np.abs(s - position)))
    fits = [jump_statistics(y, z, f * half, noise, position - s[k], at=k) for f in (1.0, 0.75, 0.5)]
    d1 = float(fits[0][1][0])
    return all(float(t[0]) != 0 and abs(float(d[0]) - d1) <= JUMP_CONSISTENCY * abs(float(d[0] / t[0]))
               for t, d, _ in fits[1:])


def curvature_jumps(y, z, noise: float, half: float = JUMP_WINDOW) -> tuple[np.ndarray, np.ndarray]:
    """The curvature jumps the points show (see module docstring).

    Candidates are taken by decreasing |t| at least W apart; each is placed by
    :func:`_refine` and kept if not ambiguous (:data:`JUMP_AMBIGUITY`) and
    :func:`_consistent` there.

    Args:
        y, z: points [m], shape (n,), y increasing.
        noise: estimated point scatter [m] (floored at :data:`NOISE_FLOOR`).
        half: half width W of the test's fit [m].

    Returns:
        (positions, jumps): sorted positions along
        :func:`~tcontact.geometry.curvature.arc_length` [m], shape (k,), and the jumps of
        (y'', z'') with respect to arc length there [1/m], shape (k, 2), from the local fit.
    """
    noise = max(float(noise), NOISE_FLOOR)
    s = arc_length(y, z)
    tstat, _, _ = jump_statistics(y, z, half, noise)
    mag = np.abs(tstat)
    picks: list[int] = []
    for i in np.flatnonzero(mag > JUMP_THRESHOLD)[np.argsort(-mag[mag > JUMP_THRESHOLD])]:
        if all(abs(s[i] - s[j]) > half for j in picks):
            picks.append(int(i))
    kept = [_refine(y, z, s, i, half, noise) for i in sorted(picks)]
    kept = [k for k in kept if k[2] <= JUMP_AMBIGUITY and _consistent(y, z, s, k[0], half, noise)]
    return np.array([k[0] for k in kept]), np.array([k[1] for k in kept]).reshape(-1, 2)


def adaptive_lengths(s_mm: np.ndarray, coordinates, noise: float) -> np.ndarray:
    """Local smoothing lengths [m], shape (n,), for points at arc length ``s_mm`` [mm], shape (n,).

    ``coordinates``: (y, z) [mm], each shape (n,), with the curvature jumps taken out;
    ``noise``: point scatter σ [m]. L = clip((σ² h̄ / |r⁗|²)^(1/9), :data:`ADAPTIVE_RANGE`)
    (module docstring).
    """
    h = s_mm[-1] / (s_mm.size - 1)
    lam = (PILOT_LENGTH / MM) ** 4 / h
    # r⁗ as the second difference of the pilot's r'', then smoothed like the pilot.
    d2 = [make_smoothing_spline(s_mm, v, lam=lam)(s_mm, 2) for v in coordinates]
    d4 = np.hypot(*[np.gradient(np.gradient(v, s_mm), s_mm) for v in d2])
    d4 = np.abs(make_smoothing_spline(s_mm, d4, lam=lam)(s_mm))
    # The smoothing at a point reaches about ±2L, so its bias follows the largest |r⁗| within
    # reach, not the value at the point: at a wear hollow's edge r⁗ jumps (a cos⁴ dent is
    # C² but not C⁴ there), and the pilot's own smoothing halves that jump.
    reach = 2 * int(round(REACH / MM / h)) + 1
    d4 = np.maximum(maximum_filter1d(d4, size=reach, mode="nearest"), 1e-12)
    sigma = max(float(noise), NOISE_FLOOR) / MM
    lo, hi = ADAPTIVE_RANGE
    return np.clip((sigma**2 * h / d4**2) ** (1.0 / 9.0) * MM, lo, hi)


def parametric_smoothing(y, z, length: float, joints=(), jumps=None, noise: float | None = None):
    """Points [m] smoothed along their arc length s over about ``length`` [m], keeping jumps.

    The jumps (``joints``: arc-length positions [m], ``jumps``: the jumps of (y'', z'')
    there [1/m], shape (k, 2), as :func:`curvature_jumps` gives them) are taken out as
    c_j b(s − s_j) (module docstring), the rest of y(s) and z(s) is smoothed by the cubic
    smoothing spline (λ = L⁴/h̄, h̄ the mean point distance) and they are put back. No
    jumps: the plain smoothing spline. Smoothing along s rather than z(y) keeps steep flanks
    (a flange face at 70°) intact. With ``noise`` (the point scatter σ [m]) the length varies
    along the profile (:func:`adaptive_lengths`) and ``length`` is only the reference L₀ of
    the weights (the result does not depend on it); without, it is ``length`` everywhere.

    Returns:
        (y_smoothed, z_smoothed, lengths) [m], each shape (n,); lengths: the smoothing
        length at each point.
    """
    s = arc_length(y, z) / MM
    lam = (length / MM) ** 4 / (s[-1] / (s.size - 1))
    t = s[:, None] - np.asarray(joints, dtype=np.float64)[None, :] / MM
    # ½ t|t| has b'' jumping by 2 at the joint; the Gaussian keeps it local, so that the ends
    # of the profile stay as they are.
    b = 0.5 * t * np.abs(t) * np.exp(-((t * MM / JOINT_BASIS_WIDTH) ** 2))
    coef = 0.5 * MM * (np.zeros((0, 2)) if jumps is None else np.asarray(jumps, dtype=np.float64).reshape(-1, 2))
    parts = [b @ coef[:, k] for k in range(2)]
    rest = [np.asarray(y) / MM - parts[0], np.asarray(z) / MM - parts[1]]
    if noise is None:
        lengths, weights = np.full(s.size, float(length)), None
    else:
        lengths = adaptive_lengths(s, rest, noise)
        weights = (length / lengths) ** 4
    out = [(make_smoothing_spline(s, v, w=weights, lam=lam)(s) + part) * MM for v, part in zip(rest, parts)]
    return out[0], out[1], lengths
