"""Flags for methods that need the profile curvature where it is not trustworthy.

Hertz, the tabulated Hertz and Kik–Piotrowski (KP, KPEC) take the lateral curvature radii
of wheel and rail at the contact point; the grid and strip methods use the gap itself. For
point profiles the curvature has an estimated error and a trust flag
(:meth:`tcontact.geometry.profiles.Profile.curvature_trusted`); where it is False at a
patch's contact point, those methods' results are flagged with an
:class:`UntrustedCurvatureWarning` (stderr on the CLI, the ``warnings`` column of a study)
and ``curvature_trusted`` False in the row.
"""

from __future__ import annotations

import warnings

from .profiles import ProfileCurvatureWarning

MM = 1e-3

#: Methods whose result rests on the curvature radii at the contact point.
CURVATURE_METHODS = frozenset({"hertz", "hertz-table", "kp", "kpec"})


class UntrustedCurvatureWarning(ProfileCurvatureWarning):
    """A curvature-based method used a curvature flagged as not trustworthy."""


def _radius_text(profile, u: float) -> str:
    r = float(profile.radius(u)) / MM
    err = float(profile.curvature_error(u))
    return f"R = {r:.4g} mm (curvature error ≈ {err:.2g} /m)"


def untrusted_curvature_messages(method: str, wheel, rail, points) -> list[str]:
    """One message per contact point (:class:`~tcontact.geometry.search.ContactPoint`) whose
    curvature is not trusted, for a ``method`` of :data:`CURVATURE_METHODS`; else none."""
    if method not in CURVATURE_METHODS:
        return []
    out = []
    for p in points:
        if p.curvature_trusted:
            continue
        bad = [
            f"{body} {_radius_text(prof, u)}"
            for body, prof, u in (("wheel", wheel, p.y_wheel), ("rail", rail, p.y_rail))
            if not bool(prof.curvature_trusted(u))
        ]
        out.append(
            f"{method}: contact point {p.index} (y_wheel {p.y_wheel / MM:.2f} mm, y_rail {p.y_rail / MM:.2f} mm): "
            f"curvature not trustworthy ({'; '.join(bad)}); result flagged (curvature_trusted False). "
            "The grid and strip methods use the gap itself; a longer curvature fit "
            "(--wheel-curvature-length / --rail-curvature-length MM) or cleaner points may help"
        )
    return out


def warn_untrusted_curvature(method: str, wheel, rail, points, stacklevel: int = 3) -> bool:
    """Warn (:class:`UntrustedCurvatureWarning`) for each untrusted point; True if any."""
    messages = untrusted_curvature_messages(method, wheel, rail, points)
    for m in messages:
        warnings.warn(m, UntrustedCurvatureWarning, stacklevel=stacklevel)
    return bool(messages)
