"""The grid solver: exact half-space normal contact on a regular surface grid.

Boussinesq/Love influence coefficients (``tcontact.halfspace.influence``), non-periodic DC-FFT
convolution (``tcontact.halfspace.convolution``) and the Polonsky–Keer constrained conjugate gradient
(Wear 231, 1999) with pressure projection, re-entry of overlapping points and load rescaling
(``tcontact.normal.polonsky_keer``). This module chooses the grid, runs the multilevel start,
enlarges the window while pressure reaches its edge, and checks the resolution.

Arrays are indexed ``[iy, ix]`` (shape ``(ny, nx)``); cell centres x_i = x_min + (i + ½)dx.
SI throughout: m, N, Pa.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, replace

import numpy as np

from .. import backend
from ..errors import (
    DomainTooSmallError,
    GridResolutionWarning,
    InvalidInputError,
    NotConvergedError,
    require_finite_positive,
)
from ..gaps import Gap, Window
from ..halfspace.convolution import DCFFTConvolution
from ..kernels.convolution import love_offsets
from ..results import ContactResult, Convergence, PressureField, summarize_field
from .polonsky_keer import IterationCallback, Outcome, solve_constrained

#: Limits of one grid. Memory per fine cell (n = nx·ny cells, padded to Ly·Lx ≈ 4n points, the
#: half spectrum Ly·(Lx/2 + 1) ≈ 2n; the preconditioner's circulant grid My·Mx ≈ n points):
#: the solver's float64 fields h, p, g, u (32 B), its search direction t and search buffer in
#: the search precision (float32: 8 B); the kernel spectrum (float64, 16 B, cached per grid)
#: with its float32 copy (8 B), the circulant's eigenvalues (float64, 4 B, cached) and their
#: float32 inverse (2 B); kept per thread between the pairs (``Ducc0PrunedFFT``, up to
#: ``transforms.BUFFER_BYTES``) the float32 layouts of K (rows and padded spectrum, 24 B) and
#: of C⁻¹ (8 B), and below 4096² the float64 one of K (48 B); while a pair runs, its result
#: (float32 8 B; float64 16 B, and at 4096² the float64 layout made for the call, 48 B) and the
#: K t product held until the rescale (8 B). Building the spectra briefly holds the table of
#: Love coefficients by offset (float64, ~8 B) and its transforms (~24 B); the coarse levels
#: add a quarter and a sixteenth of the fine grid's. Measured peak RSS (Hertz 460/300,
#: benchmarks/RESULTS.md, 2026-12-25 09:47–09:57 UTC): 436 MiB at 1024×771, 1125 MiB at
#: 2048×1541, 2730 MiB at 4096×3082, against about 170 MiB for the process itself (Python,
#: numpy, scipy, ducc0, Taichi): about 213 B per cell at 4096×3082. MAX_CELLS (2^24 = 4096²,
#: 16.8 M cells) therefore needs about 3.5 GiB (estimated from 213 B per cell, not run at
#: exactly 2^24).
MAX_CELLS_PER_AXIS = 8192
MAX_CELLS = 1 << 24
MIN_CELLS_PER_AXIS = 4
#: Stopping tolerance of the coarse levels of a multilevel start (or the fine one, if looser).
#: Measured at 256²–1024² (Hertz 460/300, S1002/UIC60 +3 mm): 1e-6 saves 3–6 coarse iterations
#: and leaves the fine result within 3e-10 p_max of a 1e-8 coarse start; 1e-4 saves 6–14 but
#: moves it by up to 1.6e-6 p_max (benchmarks/RESULTS.md).
COARSE_TOLERANCE = 1e-6
#: Preconditioner names and the precision of the search transforms (None: no preconditioner; double precision).
PRECONDITIONERS = {"fft": np.float64, "fft32": np.float32, "none": None}


@dataclass(frozen=True)
class GridSettings:
    """How the grid solver discretises and iterates.

    Attributes:
        cell: square cell size [m]; or
        cells: number of cells: an int N puts N square cells along the longer side of the
            window, a pair (nx, ny) fixes both counts (cells may then be rectangular).
            With neither, the cell is chosen so that the smaller semi-axis of the estimated
            patch spans ``default_cells_per_semi_axis`` cells.
        margin: window half-width over the estimated semi-axis [-].
        tolerance: stop when Σ|p_k − p_(k−1)| / Σ p_k falls below it [-].
        max_iterations: iteration limit.
        max_enlargements: how often the domain may grow when pressure reaches its edge.
        enlarge_factor: growth of the window per enlargement [-].
        min_cells_across: warn (:class:`GridResolutionWarning`) when the patch spans fewer
            cells than this along its shorter extent.
        allow_unconverged: return a result with ``converged=False`` instead of raising.
        levels: with 2 or more, a solve on a grid of twice the cell size (recursively) gives
            the start of this one (multilevel start); 1 starts from a Hertz-shaped pressure
            (:func:`tcontact.normal.polonsky_keer.hertz_shaped_start`). None
            (default): as many levels (at most 3) as keep the coarsest grid at >= 96 cells
            along its shorter side — measured 29 → 12 fine-level iterations and 1.6× less
            time at 1024² on Hertz and S1002/UIC60 patches (benchmarks/bench_iterations.py).
        preconditioner: "fft32" (default): conjugate directions from the FFT-preconditioned
            gap (one more transform pair per iteration, about half the iterations at 256² and
            fewer still on finer grids), with the search direction t and the transforms that
            only steer the search (the preconditioner's C⁻¹ g, C T. Chan's optimal circulant of
            the influence matrix on the unpadded grid; K t for the step length; K δ of the
            clipped and re-entered points) in single precision; u = K p, p, the gap, the
            residual and every sum stay float64 (measured: the same iteration counts as "fft"
            and pressures within 2.2e-9 p_max of it, 64²–512², Hertz and S1002/UIC60 0 and
            +3 mm, 2026-12-25); "fft": the same in double precision; "none": plain
            Polonsky–Keer (double precision).
    """

    cell: float | None = None
    cells: int | tuple[int, int] | None = None
    margin: float = 1.25
    tolerance: float = 1e-8
    max_iterations: int = 2000
    max_enlargements: int = 3
    enlarge_factor: float = 1.5
    default_cells_per_semi_axis: int = 24
    min_cells_across: int = 10
    allow_unconverged: bool = False
    preconditioner: str = "fft32"
    levels: int | None = None

    def __post_init__(self) -> None:
        if self.levels is not None and not (isinstance(self.levels, int) and 1 <= self.levels <= 6):
            raise InvalidInputError(f"levels = {self.levels!r} must be None (automatic) or an integer from 1 to 6")
        if self.preconditioner not in PRECONDITIONERS:
            raise InvalidInputError(
                f"preconditioner = {self.preconditioner!r} must be one of {', '.join(map(repr, PRECONDITIONERS))}"
            )
        if self.cell is not None and self.cells is not None:
            raise InvalidInputError("give either a cell size or a number of cells, not both")
        if self.cell is not None:
            require_finite_positive("cell size", self.cell, "m")
        if self.cells is not None:
            counts = (self.cells,) if isinstance(self.cells, (int, np.integer)) else tuple(self.cells)
            if len(counts) not in (1, 2) or any(
                not isinstance(c, (int, np.integer)) or not MIN_CELLS_PER_AXIS <= c <= MAX_CELLS_PER_AXIS
                for c in counts
            ):
                raise InvalidInputError(
                    f"cells = {self.cells!r} must be an integer (or a pair) from "
                    f"{MIN_CELLS_PER_AXIS} to {MAX_CELLS_PER_AXIS} per axis"
                )
        require_finite_positive("tolerance", self.tolerance, "-")
        if not (math.isfinite(self.margin) and self.margin >= 1.0):
            raise InvalidInputError(f"margin = {self.margin} must be a finite number >= 1 (window over patch)")
        if not (math.isfinite(self.enlarge_factor) and self.enlarge_factor > 1.0):
            raise InvalidInputError(f"enlarge_factor = {self.enlarge_factor} must be a finite number > 1")
        # Counts must be integers: 1.5 iterations or -1 enlargements have no meaning.
        for name, low in (("max_iterations", 1), ("max_enlargements", 0), ("default_cells_per_semi_axis", 2),
                          ("min_cells_across", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise InvalidInputError(f"{name} = {value!r} must be an integer >= {low}")


@dataclass(frozen=True)
class Grid:
    """Cell centres of a regular grid: x shape (nx,), y shape (ny,) [m]; cell dx × dy [m]."""

    x: np.ndarray
    y: np.ndarray
    dx: float
    dy: float

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx)."""
        return self.y.size, self.x.size


def make_grid(window: Window, dx: float, dy: float) -> Grid:
    """Cells of dx × dy [m] covering ``window`` (rounded up to whole cells, same centre)."""
    nx = max(MIN_CELLS_PER_AXIS, math.ceil(window.width / dx - 1e-9))
    ny = max(MIN_CELLS_PER_AXIS, math.ceil(window.height / dy - 1e-9))
    if nx > MAX_CELLS_PER_AXIS or ny > MAX_CELLS_PER_AXIS or nx * ny > MAX_CELLS:
        raise InvalidInputError(
            f"cell {dx * 1e3:.4g} × {dy * 1e3:.4g} mm on a {window.width * 1e3:.4g} × "
            f"{window.height * 1e3:.4g} mm window needs {nx} × {ny} cells; the limit is "
            f"{MAX_CELLS_PER_AXIS} per axis and {MAX_CELLS} in all: use a larger cell"
        )
    cx, cy = 0.5 * (window.x_min + window.x_max), 0.5 * (window.y_min + window.y_max)
    x = cx + (np.arange(nx) - 0.5 * (nx - 1)) * dx
    y = cy + (np.arange(ny) - 0.5 * (ny - 1)) * dy
    return Grid(x=x, y=y, dx=dx, dy=dy)


def cell_size(window: Window, settings: GridSettings) -> tuple[float, float]:
    """Cell size (dx, dy) [m] the settings ask for on ``window``."""
    if settings.cell is not None:
        return settings.cell, settings.cell
    if settings.cells is None:
        semi_minor = 0.5 * min(window.width, window.height) / settings.margin
        d = semi_minor / settings.default_cells_per_semi_axis
        return d, d
    if isinstance(settings.cells, (int, np.integer)):
        d = max(window.width, window.height) / int(settings.cells)
        return d, d
    nx, ny = settings.cells
    return window.width / nx, window.height / ny


#: (arch, serial loops?, search precision) of the kernel instances this process has compiled or loaded.
_WARMED: set[tuple[str, bool, str]] = set()
#: The precisions of the transforms that steer the search (:data:`PRECONDITIONERS`): each
#: compiles its own instances of the solver's kernels.
SEARCH_DTYPES = (np.float64, np.float32)


def warm_up(cells: int | None = None, search_dtype: type | None = None) -> float:
    """Compile (or load from the offline cache) the grid kernels once, so wall times exclude JIT.

    ``cells``: the instances a solve of that many cells and its coarser levels launches (on
    the CPU the serial loops below :data:`tcontact.backend.SERIAL_BELOW_CELLS` cells, the
    parallel ones above); ``search_dtype``: those of that search precision (np.float32 for the
    default preconditioner "fft32"). None: every loop mode the policy uses / both precisions,
    for a process whose solves may run in threads other than the one that initialised Taichi
    (a Dask worker: Taichi compiles only in that thread) and may be of any size and settings.
    Each loop mode and precision is its own compiled instance; one already warm costs nothing.

    Returns:
        The seconds spent here [s] (0 when everything asked for was warm).
    """
    start = time.perf_counter()
    arch = backend.ensure_initialized()
    sizes = (1, MAX_CELLS) if cells is None else (1, cells)
    dtypes = SEARCH_DTYPES if search_dtype is None else (search_dtype,)
    todo = sorted({(backend.serial_loops_for(n), np.dtype(d).name) for n in sizes for d in dtypes}
                  - {(serial, d) for a, serial, d in _WARMED if a == arch})
    if not todo:
        return 0.0
    conv = DCFFTConvolution(4, 4, 1.0, 1.0, 1.0)
    h = np.linspace(0.0, 1.0, 16).reshape(4, 4)
    for serial, dtype in todo:
        conv.serial = serial
        solve_constrained(h, conv, 1.0, 1.0, load=1.0, tol=1e-3, max_iter=2, search_dtype=np.dtype(dtype).type,
                          serial=serial)
        # The kernels of the Love table that a new grid's spectra need, in this loop mode too
        # (the 4 × 4 grid above built its table with the serial loops): measured ~0.1 s to load
        # the parallel instance in the first large solve of a process.
        love_offsets(np.empty((2, 2)), 1.0, 1.0, serial)
        _WARMED.add((arch, serial, dtype))
    return time.perf_counter() - start


def warmed() -> frozenset[tuple[str, bool, str]]:
    """The (arch, serial loops?, search precision name) of the kernel instances :func:`warm_up`
    has loaded in this process."""
    return frozenset(_WARMED)


def automatic_levels(window: Window, dx: float, dy: float, coarsest: int = 96, most: int = 3) -> int:
    """Levels of a multilevel start that keep the coarsest grid at >= ``coarsest`` cells a side."""
    shorter = min(window.width / dx, window.height / dy)
    levels = 1
    while levels < most and shorter / 2**levels >= coarsest:
        levels += 1
    return levels


def _linear_weights(source: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For increasing ``source`` points: per target, the lower index and the weights of it and the next.

    Both weights are 0 for a target outside [source[0], source[-1]] (the field is 0 there).
    """
    i = np.clip(np.searchsorted(source, target, side="right") - 1, 0, source.size - 2)
    upper = (target - source[i]) / (source[i + 1] - source[i])
    inside = (target >= source[0]) & (target <= source[-1])
    return i, np.where(inside, 1.0 - upper, 0.0), np.where(inside, upper, 0.0)


def interpolate_pressure(field: PressureField, grid: Grid) -> np.ndarray:
    """Bilinear interpolation of ``field`` [Pa] onto the cell centres of ``grid``, 0 outside; (ny, nx).

    Separable on the regular grids: along y over the source columns, then along x; the same
    values as ``scipy.interpolate.RegularGridInterpolator`` (linear, fill 0) to round-off, at
    a fraction of its time (it built the full (ny·nx, 2) point list). Gathers by ``np.take``
    and products in place: 10.7 → 3.5 ms for 386×512 → 771×1024 (the fine level of a 1024²
    solve; the same bits, 2026-12-25).
    """
    if field.x.size < 2 or field.y.size < 2:
        return np.zeros(grid.shape)
    iy, below, above = _linear_weights(field.y, grid.y)
    ix, left, right = _linear_weights(field.x, grid.x)
    source = field.pressure
    rows = np.take(source, iy, axis=0)
    rows *= below[:, None]
    rows += above[:, None] * np.take(source, iy + 1, axis=0)
    out = np.take(rows, ix, axis=1)
    out *= left[None, :]
    upper = np.take(rows, ix + 1, axis=1)
    upper *= right[None, :]
    out += upper
    return np.clip(out, 0.0, None, out=out)


def _touches_edge(mask: np.ndarray) -> bool:
    return bool(mask[0, :].any() or mask[-1, :].any() or mask[:, 0].any() or mask[:, -1].any())


def _checked_control(e_star: float, load: float | None, approach: float | None) -> tuple:
    """(E* [Pa], load [N] or None, approach [m] or None), checked; exactly one control."""
    e_star = require_finite_positive("contact modulus E*", e_star, "Pa")
    if (load is None) == (approach is None):
        raise InvalidInputError("give exactly one of load [N] or approach [m]")
    if load is not None:
        return e_star, require_finite_positive("normal load Q", load, "N"), None
    return e_star, None, require_finite_positive("approach δ", approach, "m")


def _multilevel_start(gap, e_star, load, approach, window, dx, dy, settings, levels, arch) -> PressureField | None:
    """The pressure of a solve on cells of 2dx × 2dy (itself started recursively), or None.

    The coarse solve stops at :data:`COARSE_TOLERANCE`: it only has to be a good start.

    None where that grid would have fewer than 16 cells a side or its solve fails: the fine
    level then starts from its default.
    """
    nx, ny = round(window.width / (2 * dx)), round(window.height / (2 * dy))
    if min(nx, ny) < 16:
        return None
    coarse_settings = replace(settings, cell=None, cells=(nx, ny), levels=levels - 1, allow_unconverged=True,
                              tolerance=max(settings.tolerance, COARSE_TOLERANCE))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            coarse = solve_grid(
                gap, e_star, load=load, approach=approach, settings=coarse_settings, window=window, arch=arch
            )
        except (InvalidInputError, DomainTooSmallError):
            return None
    return coarse.pressure


def sample_gap(gap, grid: Grid) -> np.ndarray:
    """The gap h [m] at the cell centres of ``grid``, C-contiguous (ny, nx); refuses non-finite values."""
    h = np.broadcast_to(np.asarray(gap(grid.x[None, :], grid.y[:, None]), dtype=np.float64), grid.shape)
    if not np.all(np.isfinite(h)):
        bad = np.argwhere(~np.isfinite(h))[0]
        raise InvalidInputError(
            f"the gap is not finite at x = {grid.x[bad[1]] * 1e3:.4g} mm, "
            f"y = {grid.y[bad[0]] * 1e3:.4g} mm: every gap value must be a finite length"
        )
    return np.array(h, dtype=np.float64, order="C")


def _solve_enlarging(gap, e_star, load, approach, window, dx, dy, settings, callback, initial):
    """Solve on ``window``, enlarging it while pressure reaches its edge; (grid, outcome, solve time [s])."""
    for attempt in range(settings.max_enlargements + 1):
        grid = make_grid(window, dx, dy)
        h = sample_gap(gap, grid)
        solve_start = time.perf_counter()
        conv = DCFFTConvolution(grid.shape[0], grid.shape[1], grid.dx, grid.dy, e_star)
        p_init = None if initial is None else interpolate_pressure(initial, grid)
        state = solve_constrained(
            h, conv, grid.dx * grid.dy, e_star, load=load, approach=approach, tol=settings.tolerance,
            max_iter=settings.max_iterations, callback=callback,
            precondition=settings.preconditioner != "none",
            search_dtype=PRECONDITIONERS[settings.preconditioner] or np.float64, p_init=p_init,
        )
        solve_time = time.perf_counter() - solve_start
        mask = state.pressure > 0.0
        if not mask.any():
            raise InvalidInputError(
                f"no cell is in contact on the {grid.shape[1]} × {grid.shape[0]} grid: "
                "the approach or load is too small for the cell size"
            )
        # An unconverged pressure says nothing about the domain: report the iteration limit
        # (NotConvergedError in _result) rather than enlarging for a transient edge contact.
        if not _touches_edge(mask) or not state.converged:
            return grid, state, solve_time
        if attempt == settings.max_enlargements:
            raise DomainTooSmallError(
                f"pressure reaches the edge of the {window.width * 1e3:.4g} × "
                f"{window.height * 1e3:.4g} mm domain after {attempt} enlargements: "
                "give a larger window or check the gap"
            )
        window = window.scaled(settings.enlarge_factor)
    raise AssertionError("unreachable: the loop returns or raises")


def _check_resolution(summary, grid: Grid, settings: GridSettings) -> None:
    """Refuse a patch under 3 cells across; warn under ``settings.min_cells_across``."""
    across = min(2 * summary.semi_axis_x / grid.dx, 2 * summary.semi_axis_y / grid.dy)
    if across < 3:
        raise InvalidInputError(
            f"the grid is too coarse for the patch: it spans {across:.1f} cells across "
            f"(cell {grid.dx * 1e3:.4g} × {grid.dy * 1e3:.4g} mm); the rule is at least 3, "
            f"and {settings.min_cells_across} for percent accuracy"
        )
    if across < settings.min_cells_across:
        warnings.warn(
            f"the patch spans only {across:.1f} cells across (cell {grid.dx * 1e3:.4g} mm); "
            f"p_max and area errors of several percent are likely below "
            f"{settings.min_cells_across} cells",
            GridResolutionWarning,
            stacklevel=4,
        )


def _result(grid: Grid, state: Outcome, settings: GridSettings, solve_time: float, start: float) -> ContactResult:
    """The ContactResult of the final grid; raises NotConvergedError (or warns) when not converged."""
    field = PressureField(x=grid.x, y=grid.y, pressure=state.pressure, contact=state.pressure > 0.0,
                          deformed_gap=state.gap)
    summary = summarize_field(field, state.approach)
    _check_resolution(summary, grid, settings)
    convergence = Convergence(
        iterations=state.iterations,
        residual=state.residual,
        residual_history=np.asarray(state.residual_history),
        converged=state.converged,
        tolerance=settings.tolerance,
        wall_time=solve_time,
        active_history=np.asarray(state.active_history, dtype=np.int64),
        force_error_history=np.asarray(state.force_error_history),
    )
    result = ContactResult(
        method="grid", summary=summary, pressure=field, convergence=convergence,
        wall_time=time.perf_counter() - start,
    )
    if not state.converged:
        message = (
            f"the grid solver did not converge: relative change {state.residual:.3g} after "
            f"{state.iterations} iterations (tolerance {settings.tolerance:g}, limit "
            f"{settings.max_iterations})"
        )
        if not settings.allow_unconverged:
            raise NotConvergedError(message, result)
        warnings.warn(message, RuntimeWarning, stacklevel=3)
    return result


def solve_grid(
    gap: Gap,
    e_star: float,
    *,
    load: float | None = None,
    approach: float | None = None,
    settings: GridSettings | None = None,
    window: Window | None = None,
    callback: IterationCallback | None = None,
    arch: str | None = None,
    initial: PressureField | None = None,
) -> ContactResult:
    """Solve the frictionless normal contact of two elastic half-spaces on a grid.

    Args:
        gap: undeformed gap, callable h(x, y) [m] on broadcast arrays [m]; unless ``window``
            is given it must also provide ``window(load, e_star, margin)`` (and, for approach
            control, ``load_for_approach(approach, e_star)``), e.g. :class:`QuadraticGap`.
        e_star: contact modulus E* [Pa].
        load: prescribed normal force Q [N] (load control); or
        approach: prescribed rigid approach δ [m] (approach control).
        settings: grid and iteration settings (defaults: :class:`GridSettings`).
        window: the rectangle to discretise [m]; default: the gap's estimate with margin.
        callback: called after every iteration with (iteration, change, contact cells,
            force error); use it for progress or recordings (solvers never import rerun).
        arch: Taichi arch, see :func:`tcontact.backend.ensure_initialized`.
        initial: a pressure field to start from (warm start), e.g. the previous case of a
            sweep; it is interpolated onto this grid (bilinear, 0 outside) and, under load
            control, rescaled to the load.

    Returns:
        A :class:`ContactResult` with method "grid", the pressure field and the record.

    Raises:
        InvalidInputError: bad load, approach, modulus, cell size or gap values.
        DomainTooSmallError: pressure still reaches the domain edge after enlarging it.
        NotConvergedError: the tolerance was not met (unless ``settings.allow_unconverged``);
            the partial result is attached.
    """
    settings = settings or GridSettings()
    e_star, load, approach = _checked_control(e_star, load, approach)
    backend.ensure_initialized(arch)
    start = time.perf_counter()
    if window is None:
        if not callable(getattr(gap, "window", None)) or (
            load is None and not callable(getattr(gap, "load_for_approach", None))
        ):
            raise InvalidInputError(
                "the gap gives no window(load, e_star, margin) (and, under approach control, no "
                "load_for_approach): pass window=Window(x_min, x_max, y_min, y_max) [m]"
            )
        sizing_load = load if load is not None else gap.load_for_approach(approach, e_star)
        window = gap.window(sizing_load, e_star, settings.margin)
    dx, dy = cell_size(window, settings)
    shape = make_grid(window, dx, dy).shape  # refuses absurd cell counts before any level is solved
    # The kernel instances of this grid and its coarser levels, outside the clock (wall times
    # exclude JIT); a window enlarged past SERIAL_BELOW_CELLS loads the other mode in it.
    start += warm_up(shape[0] * shape[1], PRECONDITIONERS[settings.preconditioner] or np.float64)
    levels = settings.levels if settings.levels is not None else automatic_levels(window, dx, dy)
    if initial is None and levels > 1:
        initial = _multilevel_start(gap, e_star, load, approach, window, dx, dy, settings, levels, arch)
    grid, state, solve_time = _solve_enlarging(
        gap, e_star, load, approach, window, dx, dy, settings, callback, initial
    )
    return _result(grid, state, settings, solve_time, start)


__all__ = [
    "Grid", "GridSettings", "IterationCallback", "automatic_levels", "interpolate_pressure", "make_grid",
    "sample_gap", "solve_grid", "warm_up", "warmed",
]
