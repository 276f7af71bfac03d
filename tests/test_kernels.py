"""Every Taichi kernel against its numpy twin on small random arrays (odd and even shapes).

Each kernel runs in both loop modes (``serial``: Taichi's parallel for and the serialized
loop that :func:`tcontact.backend.serial_loops` picks for small grids on the CPU). The solver
kernels take the stacked fields (N_FIELDS, ny, nx); each test fills only the slots the kernel
reads and leaves NaN in every other, so a kernel that reads a wrong slot returns NaN and one
that writes a wrong slot is caught by :func:`check_untouched`.
"""

import numpy as np
import numpy_twins as twin
import pytest
from tcontact.kernels import projection
from tcontact.kernels.convolution import crop_from_padded, love_offsets

from tcontact.halfspace.transforms import padded_shape

SHAPES = [(5, 7), (8, 8), (1, 13)]
#: The fields of the fixture by the stacked slot they go into.
SLOT = {"p": projection.P, "h": projection.UNDEFORMED_GAP, "u": projection.DISPLACEMENT, "g": projection.GAP}


@pytest.fixture(params=SHAPES, ids=lambda s: f"{s[0]}x{s[1]}")
def fields(request, taichi_cpu):
    rng = np.random.default_rng(sum(request.param))
    shape = request.param
    return {
        "u": rng.normal(size=shape),
        "h": rng.random(shape),
        "p": np.where(rng.random(shape) < 0.5, rng.random(shape), 0.0),
        "g": rng.normal(size=shape),
        "t": rng.normal(size=shape),
        "r": rng.normal(size=shape),  # a response K t, read from a padded product (no slot)
    }


#: The SHIFT scalar the solver kernels subtract from the stored (unshifted) gap, in the tests that read it.
SHIFT = 0.05


@pytest.fixture(params=[False, True], ids=["parallel", "serial"])
def serial(request):
    return request.param


def partial_for(shape):
    return np.full((shape[0], 4), np.nan)


#: The columns of the scalars row (the last row of ``sums``), by name.
SCALAR = {name: getattr(projection, name) for name in (
    "N_CONTACT", "RAW_SUM_G", "SHIFT", "GAP_NORM", "SUM_G", "LOAD_CONTROL", "G_NORM", "G_OLD", "CONJUGATE",
    "Z_SHIFT", "BETA", "DENOMINATOR", "TAU", "SUM_P", "N_OVERLAP", "N_ACTIVE", "N_CLIPPED", "CHANGE", "TOTAL",
    "LOAD", "CELL_AREA", "SCALE")}
SCALAR.update({f"TOTALS+{j}": projection.TOTALS + j for j in range(4)})  # scratch of the reductions


def sums_for(shape, **inputs):
    """A (ny + 1, N_SCALARS) array of NaN but for the scalar ``inputs`` (by column name) in its last row."""
    sums = np.full((shape[0] + 1, projection.N_SCALARS), np.nan)
    for name, value in inputs.items():
        sums[-1, SCALAR[name]] = value
    return sums


def check_scalars(sums, expected, inputs, rtol=1e-13, atol=1e-14):
    """The scalars row holds ``expected`` (by name), the ``inputs`` it was not meant to change, NaN elsewhere."""
    row = sums[-1]
    for name, value in expected.items():
        np.testing.assert_allclose(row[SCALAR[name]], value, rtol=rtol, atol=atol, err_msg=name)
    for name, value in inputs.items():
        if name not in expected:
            assert row[SCALAR[name]] == value, f"input {name} changed"
    untouched = [col for name, col in SCALAR.items() if name not in expected and name not in inputs]
    untouched = [col for col in untouched if not projection.TOTALS <= col < projection.TOTALS + 4]  # scratch
    assert np.isnan(row[untouched]).all(), "a scalar column was written that should not be"


def stacked(f, *names):
    """A (N_FIELDS, ny, nx) stack holding the fixture's fields ``names`` in their slots, NaN in every other."""
    out = np.full((projection.N_FIELDS, *f["p"].shape), np.nan)
    assert len(set(SLOT.values())) == projection.N_FIELDS == len(SLOT)  # every slot named once
    for name in names:
        out[SLOT[name]] = f[name]
    return out


def check_untouched(stack, f, read, written):
    """Slots only read still hold the fixture's values; slots neither read nor written are still NaN."""
    for name, slot in SLOT.items():
        if name in written:
            continue
        if name in read:
            np.testing.assert_array_equal(stack[slot], f[name], err_msg=f"slot {name} changed")
        else:
            assert np.isnan(stack[slot]).all(), f"slot {name} was written"


def test_crop_from_padded(taichi_cpu, serial):
    rng = np.random.default_rng(4)
    big = rng.normal(size=(5, 12))
    dst = np.empty((5, 7))
    crop_from_padded(big, dst, 2.5, serial)
    np.testing.assert_allclose(dst, 2.5 * big[:, :7], rtol=1e-15)


@pytest.mark.parametrize("oy, ox, dx, dy", [(4, 5, 1.0, 1.0), (3, 6, 0.5, 2.0), (7, 7, 1e-4, 1e-4)])
def test_love_offsets(oy, ox, dx, dy, taichi_cpu, serial):
    out = np.empty((oy, ox))
    love_offsets(out, dx, dy, serial)
    ref = twin.love_offsets((oy, ox), dx, dy)
    np.testing.assert_allclose(out, ref, rtol=1e-13, atol=1e-15 * dx)


def test_love_offsets_on_a_larger_grid(taichi_cpu, serial):
    """Far offsets too (up to 60 cells): the corner table against Love's formula cell by cell.

    Both lose digits to the cancellation of the double difference far from the cell (the
    coefficient falls as 1/r while F grows as r·log r), so the bound is on the largest value.
    """
    out = np.empty((41, 61))
    love_offsets(out, 1e-4, 2e-4, serial)
    ref = twin.love_offsets(out.shape, 1e-4, 2e-4)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-13 * ref.max())


@pytest.mark.parametrize("ny, nx", [(4, 5), (3, 6), (7, 7), (1, 4), (20, 31)])
def test_the_kernel_spectrum_from_the_quadrant_equals_the_padded_rfft2(ny, nx, taichi_cpu):
    """The spectrum built from the Love table's quadrant (DCT-I along even axes, a reflected rfft
    along odd ones) against numpy's rfft2 of the whole wrapped kernel, Love's formula cell by cell;
    padded axes of both parities: (4, 5) → (7, 9), (3, 6) → (5, 12), (7, 7) → (14, 15), (1, 4) → (1, 8)."""
    from tcontact.halfspace.convolution import kernel_spectrum

    shape = padded_shape(ny, nx)
    full = np.fft.rfft2(twin.love_kernel_wrapped(shape, 1e-4, 2e-4))
    spectrum = kernel_spectrum(ny, nx, 1e-4, 2e-4)
    assert spectrum.shape == full.shape
    np.testing.assert_allclose(spectrum, full.real, rtol=0, atol=1e-12 * full.real.max())
    assert np.abs(full.imag).max() <= 1e-12 * full.real.max()  # the wrapped kernel is even


def padded_of(field, extra, dtype=np.float64, seed=5):
    """A (ny, nx + extra) array whose (ny, nx) corner is ``field`` and whose tail is noise the crop must skip."""
    rng = np.random.default_rng(seed)
    tail = rng.normal(size=(field.shape[0], extra))
    return np.ascontiguousarray(np.hstack([field, tail]), dtype=dtype)


def test_crop_from_padded_reads_float32(taichi_cpu, serial):
    big = np.random.default_rng(6).normal(size=(4, 9)).astype(np.float32)
    dst = np.empty((4, 6))
    crop_from_padded(big, dst, 2.5, serial)
    np.testing.assert_allclose(dst, 2.5 * big[:, :6].astype(np.float64), rtol=1e-15)


def test_scalar_columns_are_distinct(taichi_cpu):
    assert sorted(SCALAR.values()) == list(range(projection.N_SCALARS))
    assert projection.N_SCALARS >= 4  # the rows' partial sums use columns 0..3


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("load_control", [1.0, 0.0])
def test_gap_mask_from_padded(fields, dtype, load_control, serial):
    f = fields
    padded = padded_of(f["u"], 4, dtype)
    stack = stacked(f, "h", "p")
    out = np.full(f["p"].shape, np.nan, dtype=dtype)
    inputs = {"LOAD_CONTROL": load_control}
    sums = sums_for(f["p"].shape, **inputs)
    projection.gap_mask_from_padded(padded, 1.5, stack, 0.25, out, sums, serial)
    u_ref, g_ref, out_ref, scalars = twin.gap_mask_from_padded(
        padded.astype(np.float64), 1.5, f["h"], f["p"], 0.25, load_control)
    assert (scalars["SHIFT"] != 0.0) == bool(load_control)  # the shift is applied only under load control
    np.testing.assert_allclose(stack[projection.DISPLACEMENT], u_ref, rtol=1e-15, atol=1e-15)
    # GAP holds the gap unshifted; the kernels read GAP − SHIFT.
    np.testing.assert_allclose(stack[projection.GAP] - scalars["SHIFT"], g_ref, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(out, out_ref, rtol=np.finfo(dtype).eps, atol=1e-15)
    check_scalars(sums, scalars, inputs)
    check_untouched(stack, f, read={"h", "p"}, written={"u", "g"})


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("conjugate", [1.0, 0.0])
def test_update_direction(fields, dtype, conjugate, serial):
    """t = g + β t in place, in the direction's own precision (the search transforms')."""
    f = fields
    stack = stacked(f, "g", "p")
    t = f["t"].astype(dtype)
    inputs = {"GAP_NORM": 2.1, "G_OLD": 3.0, "CONJUGATE": conjugate, "SHIFT": SHIFT}
    sums = sums_for(f["p"].shape, **inputs)
    projection.update_direction(stack, t, sums, serial)
    scalars = twin.conjugate_beta(2.1, 3.0, conjugate)
    ref = twin.update_direction(f["g"] - SHIFT, f["p"], f["t"].astype(dtype).astype(np.float64), scalars["BETA"])
    np.testing.assert_allclose(t, ref, rtol=np.finfo(dtype).eps, atol=1e-15)
    check_scalars(sums, scalars, inputs)
    check_untouched(stack, f, read={"g", "p"}, written=set())


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("load_control, conjugate", [(1.0, 1.0), (0.0, 0.0)])
def test_direction_from_padded(fields, dtype, load_control, conjugate, serial):
    f = fields
    padded = padded_of(f["r"], 5, dtype)
    stack = stacked(f, "p", "g")
    t = f["t"].astype(dtype)
    n_contact = float(np.count_nonzero(f["p"] > 0))
    inputs = {"LOAD_CONTROL": load_control, "N_CONTACT": n_contact, "SUM_G": 0.3, "G_OLD": 3.0, "CONJUGATE": conjugate,
              "SHIFT": SHIFT}
    sums = sums_for(f["p"].shape, **inputs)
    projection.direction_from_padded(padded, 2.0, stack, t, sums, serial)
    ref, scalars = twin.preconditioned_direction(padded.astype(np.float64), 2.0, f["p"], f["g"] - SHIFT,
                                                 f["t"].astype(dtype).astype(np.float64), n_contact, 0.3, 3.0,
                                                 conjugate, load_control)
    np.testing.assert_allclose(t, ref, rtol=max(1e-13, np.finfo(dtype).eps), atol=1e-14)
    check_scalars(sums, scalars, inputs, rtol=1e-12)
    check_untouched(stack, f, read={"p", "g"}, written=set())


@pytest.mark.parametrize("load_control", [1.0, 0.0])
def test_step_and_project(fields, load_control, serial):
    # The solver's first direction t = g on the contact set (0 off it), so that g·t > 0 and τ > 0,
    # and r = K t of a positive operator, here r = 2 t (padded holds r / 0.5), so that t·Kt > 0.
    f = dict(fields, t=np.where(fields["p"] > 0, fields["g"] - SHIFT, 0.0))
    padded = padded_of(4.0 * f["t"], 3)
    stack = stacked(f, "p", "g")
    t = f["t"].copy()
    delta = np.full(f["p"].shape, np.nan)
    n_contact = float(np.count_nonzero(f["p"] > 0))
    inputs = {"LOAD_CONTROL": load_control, "N_CONTACT": n_contact, "LOAD": 2.5, "CELL_AREA": 0.5, "SHIFT": SHIFT}
    sums = sums_for(f["p"].shape, **inputs)
    projection.step_and_project(padded, 0.5, stack, t, delta, sums, serial)
    _, new, delta_ref, scalars = twin.step_and_project(padded, 0.5, f["p"], f["g"] - SHIFT, f["t"], n_contact,
                                                       load_control, 2.5, 0.5)
    assert new is not None and scalars["TAU"] > 0  # the step was taken
    np.testing.assert_allclose(delta, delta_ref, rtol=1e-12, atol=1e-14)
    assert np.count_nonzero(delta) == scalars["N_OVERLAP"] + scalars["N_CLIPPED"]  # only those points depart
    check_scalars(sums, scalars, inputs, rtol=1e-12)
    check_untouched(stack, f, read={"p", "g"}, written=set())  # the rescale stores the new p
    np.testing.assert_array_equal(t, f["t"])
    # The rescale that follows stores the stepped pressure the step's sums describe.
    out = np.full(f["p"].shape, np.nan)
    projection.rescale_and_mask(stack, t, 0, padded, 0.5, delta, 0.0, 0.0, out, sums, serial)
    np.testing.assert_allclose(stack[projection.P], new * sums[-1, projection.SCALE], rtol=1e-12, atol=1e-14)
    assert (stack[projection.P] >= 0).all()
    np.testing.assert_allclose(stack[projection.P].sum(), scalars["SUM_P"] * sums[-1, projection.SCALE], rtol=1e-12)


def test_step_and_project_without_descent_leaves_p(fields, serial):
    """A direction with t·Kt <= 0 (here K t = −t) gives no step: δ is not written."""
    f = fields
    padded = padded_of(-f["t"], 3)
    stack = stacked(f, "p", "g")
    delta = np.full(f["p"].shape, np.nan)
    inputs = {"LOAD_CONTROL": 0.0, "N_CONTACT": float(np.count_nonzero(f["p"] > 0)), "SHIFT": SHIFT}
    sums = sums_for(f["p"].shape, **inputs)
    projection.step_and_project(padded, 1.0, stack, f["t"].copy(), delta, sums, serial)
    assert sums[-1, projection.DENOMINATOR] <= 0.0
    check_scalars(sums, {"DENOMINATOR": sums[-1, projection.DENOMINATOR], "TAU": 0.0}, inputs)
    assert np.isnan(delta).all()
    check_untouched(stack, f, read={"p", "g"}, written=set())


@pytest.mark.parametrize("move_u", [0, 1, 2])
def test_rescale_and_mask(fields, move_u, serial):
    f = fields
    read = {"g", "u", "h"} if move_u else {"g"}  # with move_u = 0 only p, t and g are read
    stack = stacked(f, "p", *read)
    k_direction = padded_of(f["r"] / 2.0, 2, np.float32, seed=7)
    correction = padded_of(f["t"], 3, np.float32)
    out = np.full(f["p"].shape, np.nan)
    inputs = {"TAU": 0.3, "LOAD_CONTROL": 1.0, "SCALE": 1.5, "SHIFT": SHIFT}
    sums = sums_for(f["p"].shape, **inputs)
    projection.rescale_and_mask(stack, f["t"].copy(), move_u, k_direction, 2.0, correction, 0.5, 0.25, out, sums,
                                serial)
    r = 2.0 * k_direction[:, : f["p"].shape[1]].astype(np.float64)
    q, u_ref, g_ref, out_ref, scalars = twin.rescale_and_mask(
        f["p"], f["g"] - SHIFT, f["t"], 1.5, f["u"], r, 0.3, move_u, correction.astype(np.float64), 0.5, f["h"], 0.25,
        1.0)
    np.testing.assert_allclose(stack[projection.P], q, atol=1e-15)
    check_scalars(sums, scalars, inputs)
    if move_u:
        np.testing.assert_allclose(stack[projection.DISPLACEMENT], u_ref, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(stack[projection.GAP] - scalars["SHIFT"], g_ref, rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(out, out_ref, rtol=1e-14, atol=1e-14)
    else:
        assert np.isnan(out).all()
    check_untouched(stack, f, read=read - {"u", "g"} if move_u else read, written={"p", "u", "g"} if move_u else {"p"})
