"""The one owner of ``ti.init``.

Nothing initialises Taichi at import. :func:`ensure_initialized` is called by the solvers
before their first kernel launch. The arch comes from the argument, else the environment
variable ``TCONTACT_ARCH`` (cpu, cuda, gpu), else cpu. Vulkan and Metal are refused: they
cannot run f64 kernels. CUDA requested where there is none runs on the CPU with a warning. Precision is f64
(:data:`tcontact.kernels.REAL`). Taichi's offline cache is on, so a second process reuses the
compiled kernels instead of recompiling them. :func:`serial_loops` is the one policy for the
kernels' compile-time loop switch (serial on the CPU for small grids, never on CUDA).
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import warnings

from .errors import InvalidInputError

#: Arch names ``tcontact`` runs on: the CPU, CUDA, and "gpu" when Taichi resolves it to CUDA.
_ARCHS = ("cpu", "cuda", "gpu")
#: Arch names refused, with the reason: tcontact's kernels are f64 throughout.
_NO_F64 = {
    "vulkan": (
        "Taichi 1.7's Vulkan code generator cannot compile tcontact's 64-bit float (f64) kernels "
        "(it has no 64-bit log, for one)"
    ),
    "metal": "Taichi's Metal backend has no 64-bit floats (f64), which tcontact's kernels need",
    "opengl": "Taichi's OpenGL backend has no 64-bit floats (f64), which tcontact's kernels need",
    "gles": "Taichi's OpenGL ES backend has no 64-bit floats (f64), which tcontact's kernels need",
}
_state: dict[str, str] = {}
#: Taichi arch names (``ti.cfg.arch.name``) that run f64 kernels.
_F64_BACKENDS = ("x64", "arm64", "cuda")


def requested_arch(arch: str | None = None) -> str:
    """The arch name to use: the argument, else ``$TCONTACT_ARCH``, else ``"cpu"``.

    Raises InvalidInputError for unknown names and for archs that cannot run f64 kernels.
    """
    name = (arch or os.environ.get("TCONTACT_ARCH") or "cpu").lower()
    if name in _NO_F64:
        raise InvalidInputError(f"Taichi arch {name!r} is refused: {_NO_F64[name]}; use cpu or cuda")
    if name not in _ARCHS:
        raise InvalidInputError(f"Taichi arch {name!r} is not one of {', '.join(_ARCHS)}")
    return name


def ensure_initialized(arch: str | None = None) -> str:
    """Initialise Taichi once per process (f64, offline cache) and return the arch in use.

    A later call asking for another arch than the one in use re-initialises Taichi, which
    invalidates previously created Taichi ndarrays (tcontact keeps none between calls).
    """
    import taichi as ti

    name = requested_arch(arch)
    if _state.get("arch") == name:
        return name
    cache_dir = os.environ.get("TCONTACT_CACHE_DIR")
    kwargs = {"offline_cache": True}
    # ti.init starts a thread that posts an id to metadata.taichi.graphics once a day (its
    # version check, taichi/_version_check.py): not from a contact solver. TI_SKIP_VERSION_CHECK=OFF
    # set by the user keeps it.
    os.environ.setdefault("TI_SKIP_VERSION_CHECK", "ON")
    if cache_dir:
        kwargs["offline_cache_file_path"] = cache_dir
    # ti.init prints "[Taichi] Starting on arch=..." unconditionally: keep stdout for results
    # (to stderr only with TCONTACT_VERBOSE=1).
    sink = sys.stderr if os.environ.get("TCONTACT_VERBOSE") else io.StringIO()
    with contextlib.redirect_stdout(sink):
        ti.init(
            arch=getattr(ti, name),
            default_fp=ti.f64,
            default_ip=ti.i32,
            log_level=ti.ERROR,
            **kwargs,
        )
    check_backend(name, ti.cfg.arch.name)
    _state["arch"] = name
    _state["started"] = ti.cfg.arch.name
    return name


def check_backend(requested: str, started: str) -> None:
    """After ``ti.init``: refuse a backend without f64; say so when CUDA fell back to the CPU.

    ``requested``: the arch name asked for; ``started``: Taichi's name of the arch it started
    (``x64``, ``arm64``, ``cuda``, ``vulkan``, ...).
    """
    if started not in _F64_BACKENDS:
        raise InvalidInputError(
            f"Taichi arch {requested!r} started on {started}, which cannot run tcontact's 64-bit float "
            "(f64) kernels; use --arch cpu or cuda"
        )
    if requested in ("cuda", "gpu") and started != "cuda":
        warnings.warn(
            f"--arch {requested}: CUDA is not available here, Taichi runs on the CPU ({started}) instead",
            RuntimeWarning,
            stacklevel=3,
        )


def current_arch() -> str | None:
    """The initialised arch, or None before the first :func:`ensure_initialized`."""
    return _state.get("arch")


#: Arch names (tcontact's and Taichi's) whose kernels run on the host CPU.
CPU_ARCHS = ("cpu", "x64", "arm64")
#: On the CPU, a kernel over fewer grid cells than this (362²) runs its loop serially (see
#: :func:`serial_loops`); from this many on, in Taichi's parallel for. Measured on a 2-core
#: machine shared with other jobs (benchmarks/bench_serial.py, benchmarks/RESULTS.md, issue 17):
#: whole solves up to 256×193 cells are 1.03–2× faster serial (2× with one Taichi thread, as
#: the study pool's workers run), at 512×386 and 1024×771 the two trade places with the load,
#: and a single pass over 1543×2048 cells is 1.4–1.9× faster parallel when a core is free.
SERIAL_BELOW_CELLS = 1 << 17


def serial_loops(arch: str, cells: int, below: int | None = None) -> bool:
    """Whether a kernel over ``cells`` grid cells runs its outer loop serially on ``arch``.

    ``arch``: tcontact's arch name (cpu, cuda, gpu) or Taichi's (x64, arm64, cuda).
    ``below``: the size limit, default :data:`SERIAL_BELOW_CELLS`. A pure function: True only
    on the CPU and below the limit. On a busy CPU a parallel-for launch waits for Taichi's pool
    threads to be scheduled, which on small grids costs more than the loop itself (Taichi
    1.7.4); on CUDA a serial loop would run on one GPU thread, so never there.
    """
    limit = SERIAL_BELOW_CELLS if below is None else below
    return arch in CPU_ARCHS and cells < limit


def serial_loops_for(cells: int) -> bool:
    """:func:`serial_loops` for the backend Taichi runs on (initialising it if it is not yet)."""
    if "started" not in _state:
        ensure_initialized()
    return serial_loops(_state["started"], cells)
