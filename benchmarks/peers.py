"""Adapters: one discrete Hertz problem solved by tcontact, the numpy baseline and two peer codes.

Every adapter solves the SAME discrete problem, so that timings compare like with like:

- the gap h = x²/(2 rx) + y²/(2 ry) [m] sampled on the cell centres of the grid tcontact
  builds, ``make_grid(window, *cell_size(window, GridSettings(cells=N)))`` with
  ``window = QuadraticGap(rx, ry).window(Q, e_star, margin)``; arrays are [iy, ix], shape (ny, nx);
- the Love influence coefficients of uniform pressure on each cell (all four codes use them;
  ``tests/test_bench_peers.py`` checks each peer's operator against ``tcontact.halfspace.influence``);
- non-periodic (linear) convolution, load control at Q, contact modulus E* = E/(2(1 − ν²))
  for two steel bodies (E = 2.1e11 Pa, ν = 0.277).

What each peer means by its inputs (read from the installed sources, Tamaas 2.9 and
ContactMechanics 1.8):

- Tamaas: ``Model.E``/``Model.nu`` describe ONE deformable body against a rigid one and its
  ``E_star`` is E/(1 − ν²); we set E = E*·(1 − ν²) with the steel ν so that its E_star is our
  combined E*. The surface is the rigid body's height, so it gets −h. Non-periodic needs
  ``ModelFactory.registerNonPeriodic(model, name)`` AND ``solver.setIntegralOperator(name)``;
  the operator reads E and ν when it is registered, so they are set first. ``solve`` takes the
  mean pressure over the whole grid, Q/(nx·ny·dx·dy).
- ContactMechanics: ``FreeFFTElasticHalfSpace(nb_grid_pts, young, physical_sizes)`` takes the
  contact modulus E' (its docstring: 1/E' = (1 − ν1²)/E1 + (1 − ν2²)/E2) and pads to 2N itself;
  the topography is the rigid body's height (−h); forces are per cell [N], compressive positive
  in ``result.jac``.

Equal stopping rule: a tolerance ``tol`` (default 1e-8) means, in each code's own criterion,
- tcontact and numpy: Σ|p_k − p_(k−1)| / Σ p_k < tol;
- Tamaas: its PolonskyKeerRey error (a normalised complementarity measure) < tol;
- ContactMechanics: penetration tolerance tol·δ_Hertz [m], force tolerance tol·Q/(nx·ny) [N per
  cell] and relative force/approach change tol (its defaults, pentol = rms height/(10 N) and
  forcetol = 1e-5 N, stop about 2e-5 away from the discrete solution on these grids).
The benchmark reports each peer's distance from tcontact's solution, so that a difference in
what the tolerances mean shows up instead of hiding in the timings.

The peers are benchmark comparators only (the ``bench`` extra); the package never imports them.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tcontact import STEEL, GridSettings, QuadraticGap, combined_modulus, hertz_exact
from tcontact.normal.grid import cell_size, make_grid

LOAD = 100e3  # N, the paper's wheel load
CASES = {"460/300": (0.46, 0.3), "300/300": (0.3, 0.3)}  # relative radii rx/ry [m], as in bench_grid
MAX_ITERATIONS = 20000


@dataclass(frozen=True)
class GridProblem:
    """A load-controlled Hertz problem on tcontact's grid.

    Attributes:
        rx, ry: relative radii of the quadratic gap [m].
        cells: N, cells along the longer side of the window.
        margin: window semi-axis over the Hertz semi-axis [-].
        load: normal force Q [N].
        e_star: combined contact modulus E* [Pa].
        poisson_ratio: ν of each (identical) body [-], needed by Tamaas's one-body modulus.
        x, y: cell centres, shapes (nx,), (ny,) [m].
        dx, dy: cell size [m].
        h: undeformed gap on the cell centres, shape (ny, nx) [m].
        hertz_approach: exact Hertz approach δ [m], the length scale of absolute tolerances.
    """

    rx: float
    ry: float
    cells: int
    margin: float
    load: float
    e_star: float
    poisson_ratio: float
    x: np.ndarray
    y: np.ndarray
    dx: float
    dy: float
    h: np.ndarray
    hertz_approach: float

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx)."""
        return self.h.shape

    @property
    def cell_area(self) -> float:
        """dx·dy [m²]."""
        return self.dx * self.dy

    @property
    def gap(self) -> QuadraticGap:
        return QuadraticGap(self.rx, self.ry)

    @property
    def window(self):
        return self.gap.window(self.load, self.e_star, self.margin)


def hertz_problem(rx: float, ry: float, cells: int, load: float = LOAD, margin: float = 1.25) -> GridProblem:
    """The Hertz problem for two steel bodies on tcontact's N-cell grid (see the module docstring)."""
    e_star = combined_modulus(STEEL, STEEL)
    gap = QuadraticGap(rx, ry)
    window = gap.window(load, e_star, margin)
    grid = make_grid(window, *cell_size(window, GridSettings(cells=cells, margin=margin)))
    h = np.ascontiguousarray(gap(grid.x[None, :], grid.y[:, None]), dtype=np.float64)
    return GridProblem(
        rx=rx, ry=ry, cells=cells, margin=margin, load=load, e_star=e_star,
        poisson_ratio=STEEL.poisson_ratio, x=grid.x, y=grid.y, dx=grid.dx, dy=grid.dy, h=h,
        hertz_approach=hertz_exact(*gap.curvatures, load, e_star).approach,
    )


@dataclass(frozen=True)
class Solution:
    """A solver's answer: pressure on the problem's cells, shape (ny, nx) [Pa]."""

    method: str
    pressure: np.ndarray
    iterations: int
    converged: bool

    def p_max(self) -> float:
        return float(self.pressure.max())

    def contact_cells(self) -> int:
        return int(np.count_nonzero(self.pressure > 0.0))


# --------------------------------------------------------------------------------------- tcontact


def warm_up_tcontact() -> None:
    """Compile tcontact's kernels (JIT or offline cache) so that timed solves exclude it.

    A solve loads only the kernel instances of its own grid size (serial loops below
    ``SERIAL_BELOW_CELLS`` cells, parallel above), so the warm-up solve alone would leave a
    large grid's instances to be loaded in its timed solve: ``warm_up()`` loads them all.
    """
    from tcontact import solve_grid
    from tcontact.normal.grid import warm_up

    solve_grid(QuadraticGap(0.3, 0.3), combined_modulus(STEEL, STEEL), load=LOAD, settings=GridSettings(cells=16))
    warm_up()


def solve_tcontact(problem: GridProblem, tol: float) -> Solution:
    """tcontact.solve_grid on the problem's window and cell count (same grid, checked)."""
    from tcontact import solve_grid

    settings = GridSettings(cells=problem.cells, margin=problem.margin, tolerance=tol, max_iterations=MAX_ITERATIONS,
                            max_enlargements=0)
    res = solve_grid(problem.gap, problem.e_star, load=problem.load, settings=settings, window=problem.window)
    field = res.pressure
    if field.pressure.shape != problem.shape or not (np.allclose(field.x, problem.x) and np.allclose(field.y, problem.y)):
        raise RuntimeError("tcontact solved on another grid than the benchmark problem's")
    return Solution("tcontact", field.pressure, res.convergence.iterations, res.convergence.converged)


# ------------------------------------------------------------------------------------ numpy baseline


def solve_numpy(problem: GridProblem, tol: float) -> Solution:
    """The plain numpy DC-FFT + Polonsky–Keer baseline (benchmarks/numpy_pk.py)."""
    import numpy_pk

    p, _, its = numpy_pk.solve(problem.h, problem.dx, problem.dy, problem.e_star, problem.load, tol=tol,
                               max_iter=MAX_ITERATIONS)
    return Solution("numpy", p, its, its < MAX_ITERATIONS)


# -------------------------------------------------------------------------------------------- Tamaas


@contextlib.contextmanager
def _captured_stderr():
    """Collect what Tamaas logs: its logger writes through Python's sys.stderr (pybind11), and
    C++ code may write to file descriptor 2 directly; both are caught."""
    sys.stderr.flush()
    saved_fd = os.dup(2)
    saved_stream = sys.stderr
    text: list[str] = []
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        sys.stderr = buffer = io.StringIO()
        try:
            yield text
        finally:
            sys.stderr = saved_stream
            os.dup2(saved_fd, 2)
            os.close(saved_fd)
            sink.seek(0)
            text.append(buffer.getvalue() + sink.read().decode(errors="replace"))


_TAMAAS_ROW = re.compile(r"^\s*(\d+)\s+[-+0-9.eE]+\s+([-+0-9.eE]+)\s*$", re.MULTILINE)


def tamaas_model(problem: GridProblem, periodic: bool = False):
    """A Tamaas basic_2d model of the problem's grid with E_star = E*; the non-periodic
    operator is registered as "dcfft" unless ``periodic`` (kept for the negative test)."""
    import tamaas as tm

    ny, nx = problem.shape
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [ny * problem.dy, nx * problem.dx], [ny, nx])
    # Tamaas's E_star is E/(1 − ν²) of one body on a rigid one: choose E so that it is our E*.
    # Set before registering the operator, which reads them at registration.
    model.E = problem.e_star * (1.0 - problem.poisson_ratio**2)
    model.nu = problem.poisson_ratio
    if not math.isclose(model.E_star, problem.e_star, rel_tol=1e-12):
        raise RuntimeError(f"Tamaas E_star {model.E_star} Pa is not E* = {problem.e_star} Pa")
    if not periodic:
        tm.ModelFactory.registerNonPeriodic(model, "dcfft")
    return model


def solve_tamaas(problem: GridProblem, tol: float, periodic: bool = False) -> Solution:
    """Tamaas PolonskyKeerRey, non-periodic (DC-FFT operator), at mean pressure Q/(nx·ny·dx·dy)."""
    import tamaas as tm

    ny, nx = problem.shape
    with _captured_stderr() as log:
        model = tamaas_model(problem, periodic)
        solver = tm.PolonskyKeerRey(model, -problem.h, tol)  # the rigid body's surface is −h
        if not periodic:
            solver.setIntegralOperator("dcfft")
        solver.max_iter = MAX_ITERATIONS
        error = solver.solve(problem.load / (nx * ny * problem.cell_area))
    rows = _TAMAAS_ROW.findall(log[0])
    iterations = int(rows[-1][0]) if rows else -1
    pressure = np.array(model.traction, dtype=np.float64).reshape(problem.shape)
    return Solution("tamaas", pressure, iterations, bool(error < tol))


# ---------------------------------------------------------------------------------- ContactMechanics


def solve_contactmechanics(problem: GridProblem, tol: float) -> Solution:
    """ContactMechanics constrained CG on FreeFFTElasticHalfSpace at external force Q."""
    from ContactMechanics import FreeFFTElasticHalfSpace
    from ContactMechanics.Optimization import constrained_conjugate_gradients

    ny, nx = problem.shape
    sizes = (ny * problem.dy, nx * problem.dx)
    substrate = FreeFFTElasticHalfSpace((ny, nx), problem.e_star, sizes)  # young = contact modulus E'
    result = constrained_conjugate_gradients(
        substrate, -problem.h, external_force=problem.load,
        pentol=tol * problem.hertz_approach, forcetol=tol * problem.load / (nx * ny), thermotol=tol,
        maxiter=MAX_ITERATIONS,
    )
    pressure = np.asarray(result.jac, dtype=np.float64).reshape(problem.shape) / problem.cell_area
    return Solution("contactmechanics", pressure, int(result.nit), bool(result.success))


# ----------------------------------------------------------------------------------------- registry

SOLVERS: dict[str, Callable[[GridProblem, float], Solution]] = {
    "tcontact": solve_tcontact,
    "numpy": solve_numpy,
    "tamaas": solve_tamaas,
    "contactmechanics": solve_contactmechanics,
}
_MODULES = {"tcontact": "tcontact", "numpy": "numpy", "tamaas": "tamaas", "contactmechanics": "ContactMechanics"}


def preload(method: str) -> None:
    """Import the method's package (and, for tcontact, compile its kernels) before any timing."""
    import importlib

    if method == "tcontact":
        warm_up_tcontact()
    elif method == "numpy":
        import numpy_pk  # noqa: F401
    elif method == "contactmechanics":
        importlib.import_module("ContactMechanics.Optimization")
    else:
        importlib.import_module(_MODULES[method])


def available(method: str) -> bool:
    """Whether the method's package is installed (the peers come with the ``bench`` extra)."""
    import importlib.util

    return importlib.util.find_spec(_MODULES[method]) is not None


def version(method: str) -> str:
    """Installed version of the method's package ("–" when missing)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as dist_version

    name = {"contactmechanics": "ContactMechanics"}.get(method, method)
    try:
        return dist_version(name)
    except PackageNotFoundError:
        return "–"


def agreement(solution: Solution, reference: Solution) -> dict[str, float]:
    """Relative differences of p_max, contact area (cell count) and max|Δp|/p_max against ``reference``."""
    ref_cells = reference.contact_cells()
    return {
        "p_max": solution.p_max() / reference.p_max() - 1.0,
        "area": (solution.contact_cells() - ref_cells) / ref_cells,
        "field": float(np.abs(solution.pressure - reference.pressure).max() / reference.p_max()),
    }
