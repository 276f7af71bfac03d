"""tcontact: normal contact between a railway wheel and a rail.

Public facade. SI units throughout (m, N, Pa); arrays indexed [iy, ix]. Every normal-contact
method is reached through ``solve(NormalProblem(...), method)`` (:mod:`tcontact.normal.methods`);
gaps follow the :class:`Gap` protocols of :mod:`tcontact.gaps`.
"""

import importlib
import os as _os

# Keep stdout clean (the CLI prints JSON): Taichi prints a banner on import unless told not to.
_os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")

#: Where each public name lives (module relative to this package). The names are loaded on
#: first use (PEP 562 ``__getattr__``), not by ``import tcontact``: importing a part of the
#: package (``tcontact.cli``, ``tcontact.local_pool``) then costs only that part, so the console
#: program can start a study's pool before it imports the solvers (numpy, scipy and Taichi
#: take about 0.9 s; the pool's forkserver imports the same in parallel, see
#: ``tcontact.local_pool``).
EXPORTS = {
    "DomainTooSmallError": ".errors", "GridResolutionWarning": ".errors", "InvalidInputError": ".errors",
    "NoContactError": ".errors", "NotConvergedError": ".errors", "TContactError": ".errors",
    "ApproachGap": ".gaps", "CurvedGap": ".gaps", "Gap": ".gaps", "QuadraticGap": ".gaps", "Window": ".gaps",
    "STEEL": ".materials", "Material": ".materials", "combined_modulus": ".materials",
    "GridSettings": ".normal.grid", "solve_grid": ".normal.grid",
    "HertzSolution": ".normal.hertz", "hertz_exact": ".normal.hertz", "hertz_tabulated": ".normal.hertz",
    "available_methods": ".normal.methods", "solve": ".normal.methods",
    "NormalProblem": ".normal.problem",
    "ContactResult": ".results", "Convergence": ".results", "PatchSummary": ".results",
    "PressureField": ".results", "result_record": ".results",
}


def __getattr__(name: str):
    """A public name of :data:`EXPORTS`, imported from its module on first use (then kept here)."""
    module = EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(EXPORTS))


__version__ = "0.1.0"

__all__ = list(EXPORTS)
