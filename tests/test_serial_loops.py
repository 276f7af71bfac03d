"""The serial/parallel kernel-loop policy: where it serializes, and that both modes solve alike."""

import numpy as np
import pytest

from tcontact import GridSettings, QuadraticGap, backend, hertz_exact, solve_grid
from tcontact.halfspace.convolution import DCFFTConvolution

ALWAYS, NEVER = 1 << 62, 0


@pytest.mark.parametrize("arch", ["cuda", "gpu"])
@pytest.mark.parametrize("cells", [1, 25 * 43, backend.SERIAL_BELOW_CELLS - 1, 4096 * 4096])
def test_never_serial_on_a_gpu(arch, cells):
    # A serialized loop on CUDA runs on one GPU thread: never, at any size or limit.
    assert not backend.serial_loops(arch, cells)
    assert not backend.serial_loops(arch, cells, below=ALWAYS)


@pytest.mark.parametrize("arch", ["cpu", "x64", "arm64"])
def test_serial_on_the_cpu_below_the_limit_only(arch):
    limit = backend.SERIAL_BELOW_CELLS
    assert backend.serial_loops(arch, 25 * 43)
    assert backend.serial_loops(arch, limit - 1)
    assert not backend.serial_loops(arch, limit)
    assert not backend.serial_loops(arch, 4096 * 4096)
    assert not backend.serial_loops(arch, 10, below=10)


def test_both_loop_modes_give_the_same_hertz_pressure(e_star, taichi_cpu, monkeypatch):
    """The same small Hertz solve with every kernel loop parallel and every loop serial.

    Each row's sums run serially in either mode and the rows are added in a fixed order, so
    the pressures agree to round-off (bit for bit in practice); both are within the grid's
    discretisation error of Hertz's closed form (Johnson, Contact Mechanics, §4.2).
    """
    gap, load = QuadraticGap(0.46, 0.3), 100e3
    hz = hertz_exact(*gap.curvatures, load, e_star)
    pressures = {}
    for mode, limit in (("parallel", NEVER), ("serial", ALWAYS)):
        monkeypatch.setattr(backend, "SERIAL_BELOW_CELLS", limit)
        assert DCFFTConvolution(8, 8, 1e-4, 1e-4, e_star).serial == (mode == "serial")
        res = solve_grid(gap, e_star, load=load, settings=GridSettings(cells=48))
        assert res.convergence.converged
        assert abs(res.summary.p_max / hz.p_max - 1.0) < 0.02
        pressures[mode] = res.pressure.pressure
    p = pressures["parallel"]
    assert np.abs(pressures["serial"] - p).max() <= 1e-12 * p.max()


@pytest.mark.parametrize("method, solver", [("exact", "newton"), ("exact", "transient"), ("fastsim", "newton")])
def test_both_loop_modes_give_the_same_traction(method, solver, taichi_cpu, monkeypatch):
    """Kalker's exact theory (Newton and the transient march) and FASTSIM, partial slip with
    spin on a Hertz patch, with every tangential kernel loop parallel and every loop serial:
    the same traction to round-off (each row's sums are serial in both modes)."""
    from tcontact.tangential import TangentialSettings, solve_tangential

    a_curv = 1 / (2 * 0.46)
    normal = hertz_exact(a_curv, a_curv * 1.5**1.5, 1e5, 1.136e11).to_result()
    settings = TangentialSettings(cells_per_semi_axis=8, tolerance=1e-9, solver=solver)
    tractions = {}
    for mode, limit in (("parallel", NEVER), ("serial", ALWAYS)):
        monkeypatch.setattr(backend, "SERIAL_BELOW_CELLS", limit)
        res = solve_tangential(normal, (1e-3, 5e-4, 2.0), 0.3, method=method, settings=settings)
        assert res.converged
        assert 0 < res.slip_mask.sum() < (res.pressure > 0).sum()
        tractions[mode] = res.traction
    scale = res.pressure.max()
    for q_parallel, q_serial in zip(tractions["parallel"], tractions["serial"]):
        assert np.abs(q_serial - q_parallel).max() <= 1e-12 * scale

