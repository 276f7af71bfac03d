"""tcontact: normal contact between a railway wheel and a rail.

Public facade. SI units throughout (m, N, Pa); arrays indexed [iy, ix]. Every normal-contact
method is reached through ``solve(NormalProblem(...), method)`` (:mod:`tcontact.normal.methods`);
gaps follow the :class:`Gap` protocols of :mod:`tcontact.gaps`.
"""

import os as _os

# Keep stdout clean (the CLI prints JSON): Taichi prints a banner on import unless told not to.
_os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")

from .errors import (  # noqa: E402
    DomainTooSmallError,
    GridResolutionWarning,
    InvalidInputError,
    NoContactError,
    NotConvergedError,
    TContactError,
)
from .gaps import ApproachGap, CurvedGap, Gap, QuadraticGap, Window  # noqa: E402
from .materials import STEEL, Material, combined_modulus  # noqa: E402
from .normal.grid import GridSettings, solve_grid  # noqa: E402
from .normal.hertz import HertzSolution, hertz_exact, hertz_tabulated  # noqa: E402
from .normal.methods import available_methods, solve  # noqa: E402
from .normal.problem import NormalProblem  # noqa: E402
from .results import ContactResult, Convergence, PatchSummary, PressureField, result_record  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "STEEL",
    "ApproachGap",
    "CurvedGap",
    "Gap",
    "NormalProblem",
    "ContactResult",
    "Convergence",
    "DomainTooSmallError",
    "GridResolutionWarning",
    "GridSettings",
    "HertzSolution",
    "InvalidInputError",
    "Material",
    "NoContactError",
    "NotConvergedError",
    "PatchSummary",
    "PressureField",
    "QuadraticGap",
    "TContactError",
    "Window",
    "available_methods",
    "combined_modulus",
    "hertz_exact",
    "hertz_tabulated",
    "result_record",
    "solve",
    "solve_grid",
]
