"""Wheel/rail geometry: profiles, readers, installation, contact search and gaps.

SI units throughout (m, rad); y lateral (+ field side), z positive downwards. See
:mod:`tcontact.geometry.profiles` for the profile conventions.

Typical use::

    from tcontact.geometry import Installation, s1002, uic60, contact_search, solve_wheel_rail
    points = contact_search(s1002(), uic60(), Installation(shift=3e-3)).points
    result = solve_wheel_rail(s1002(), uic60(), Installation(shift=3e-3), load=1e5, e_star=e_star)
"""

from .gap import (
    WheelRailGap,
    WheelRailPatch,
    WheelRailResult,
    build_gap,
    solve_wheel_rail,
    wheel_rail_patches,
    wheel_rail_problems,
)
from .installation import Installation
from .options import ProfileOptions
from .pair import PairReport, pair_report
from .profiles import (
    PointProfile,
    Profile,
    ProfileCurvatureWarning,
    SectionProfile,
    builtin,
    circle_profile,
    rail_60e2,
    s1002,
    uic60,
)
from .readers import (
    ProfileCleanupWarning,
    ProfileConventionWarning,
    load_profile,
    read_csv,
    read_miniprof,
    read_simpack,
)
from .search import ContactPoint, ContactPointInfo, ContactSearch, contact_search

__all__ = [
    "ContactPoint",
    "ContactPointInfo",
    "ContactSearch",
    "Installation",
    "PairReport",
    "PointProfile",
    "Profile",
    "ProfileCleanupWarning",
    "ProfileConventionWarning",
    "ProfileCurvatureWarning",
    "ProfileOptions",
    "SectionProfile",
    "WheelRailGap",
    "WheelRailPatch",
    "WheelRailResult",
    "build_gap",
    "builtin",
    "circle_profile",
    "contact_search",
    "load_profile",
    "pair_report",
    "rail_60e2",
    "read_csv",
    "read_miniprof",
    "read_simpack",
    "s1002",
    "solve_wheel_rail",
    "uic60",
    "wheel_rail_patches",
    "wheel_rail_problems",
]
