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
from tcontact.kernels.convolution import crop_from_padded, love_kernel_wrapped

from tcontact.halfspace.transforms import padded_shape

SHAPES = [(5, 7), (8, 8), (1, 13)]
#: The fields of the fixture by the stacked slot they go into.
SLOT = {
    "p": projection.P, "p_old": projection.P_OLD, "h": projection.UNDEFORMED_GAP, "u": projection.DISPLACEMENT,
    "g": projection.GAP, "t": projection.DIRECTION, "r": projection.K_DIRECTION,
}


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
        "r": rng.normal(size=shape),
        "p_old": rng.random(shape),
    }


@pytest.fixture(params=[False, True], ids=["parallel", "serial"])
def serial(request):
    return request.param


def partial_for(shape):
    return np.full((shape[0], 4), np.nan)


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


def test_shift_and_norm(fields, serial):
    f = fields
    stack = stacked(f, "g", "p")
    part = partial_for(f["g"].shape)
    projection.shift_and_norm(stack, 0.3, part, serial)
    g_ref, sums = twin.shift_and_norm(f["g"], f["p"], 0.3)
    np.testing.assert_allclose(stack[projection.GAP], g_ref, atol=1e-15)
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-13, atol=1e-14)
    check_untouched(stack, f, read={"p"}, written={"g"})


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_update_direction(fields, dtype, serial):
    f = fields
    stack = stacked(f, "g", "p", "t")
    copy = np.full(f["t"].shape, np.nan, dtype=dtype)
    projection.update_direction(stack, 0.7, copy, serial)
    ref = twin.update_direction(f["g"], f["p"], f["t"], 0.7)
    np.testing.assert_allclose(stack[projection.DIRECTION], ref, atol=1e-15)
    np.testing.assert_allclose(copy, ref, rtol=np.finfo(dtype).eps, atol=0)
    check_untouched(stack, f, read={"g", "p"}, written={"t"})


def test_update_pressure(fields, serial):
    f = fields
    stack = stacked(f, "p", "g", "t")
    delta = np.full(f["p"].shape, np.nan)
    part = partial_for(f["p"].shape)
    projection.update_pressure(stack, 0.4, delta, part, serial)
    new, old, delta_ref, sums = twin.update_pressure(f["p"], f["g"], f["t"], 0.4)
    p = stack[projection.P]
    np.testing.assert_allclose(p, new, atol=1e-15)
    np.testing.assert_array_equal(stack[projection.P_OLD], old)
    np.testing.assert_allclose(delta, delta_ref, atol=1e-15)
    assert np.count_nonzero(delta) == sums[1] + sums[3]  # only clipped and re-entered points depart
    np.testing.assert_allclose(part.sum(axis=0), sums, rtol=1e-13)
    assert (p >= 0).all()
    check_untouched(stack, f, read={"g", "t"}, written={"p", "p_old"})


def test_crop_from_padded(taichi_cpu, serial):
    rng = np.random.default_rng(4)
    big = rng.normal(size=(5, 12))
    dst = np.empty((5, 7))
    crop_from_padded(big, dst, 2.5, serial)
    np.testing.assert_allclose(dst, 2.5 * big[:, :7], rtol=1e-15)


@pytest.mark.parametrize("ny, nx, dx, dy", [(4, 5, 1.0, 1.0), (3, 6, 0.5, 2.0), (7, 7, 1e-4, 1e-4)])
def test_love_kernel_wrapped(ny, nx, dx, dy, taichi_cpu, serial):
    shape = padded_shape(ny, nx)
    out = np.empty(shape)
    love_kernel_wrapped(out, dx, dy, serial)
    ref = twin.love_kernel_wrapped(shape, dx, dy)
    np.testing.assert_allclose(out, ref, rtol=1e-13, atol=1e-15 * dx)


def test_love_kernel_wrapped_on_a_larger_grid(taichi_cpu, serial):
    """Far offsets too (up to 60 cells): the corner table against Love's formula cell by cell.

    Both lose digits to the cancellation of the double difference far from the cell (the
    coefficient falls as 1/r while F grows as r·log r), so the bound is on the largest value.
    """
    shape = padded_shape(40, 61)
    out = np.empty(shape)
    love_kernel_wrapped(out, 1e-4, 2e-4, serial)
    ref = twin.love_kernel_wrapped(shape, 1e-4, 2e-4)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-13 * ref.max())
    np.testing.assert_array_equal(out[1:, 1:], out[1:, 1:][::-1, ::-1])  # even in x and y: exactly


def padded_of(field, extra, dtype=np.float64, seed=5):
    """A (ny, nx + extra) array whose (ny, nx) corner is ``field`` and whose tail is noise the crop must skip."""
    rng = np.random.default_rng(seed)
    tail = rng.normal(size=(field.shape[0], extra))
    return np.ascontiguousarray(np.hstack([field, tail]), dtype=dtype)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_gap_from_padded(fields, dtype, serial):
    f = fields
    padded = padded_of(f["u"], 4, dtype)
    stack = stacked(f, "h", "p")
    part = partial_for(f["p"].shape)
    projection.gap_from_padded(padded, 1.5, stack, 0.25, part, serial)
    u_ref, g_ref, sums = twin.gap_from_padded(padded.astype(np.float64), 1.5, f["h"], f["p"], 0.25)
    np.testing.assert_allclose(stack[projection.DISPLACEMENT], u_ref, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(stack[projection.GAP], g_ref, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-13)
    check_untouched(stack, f, read={"h", "p"}, written={"u", "g"})


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_shift_norm_mask(fields, dtype, serial):
    f = fields
    stack = stacked(f, "g", "p")
    out = np.full(f["g"].shape, np.nan, dtype=dtype)
    part = partial_for(f["g"].shape)
    projection.shift_norm_mask(stack, 0.3, out, part, serial)
    g_ref, out_ref, sums = twin.shift_norm_mask(f["g"], f["p"], 0.3)
    np.testing.assert_allclose(stack[projection.GAP], g_ref, atol=1e-15)
    # float32 output: the rounding of float64 to float32, no more.
    np.testing.assert_allclose(out, out_ref, rtol=np.finfo(dtype).eps, atol=0)
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-13, atol=1e-14)
    check_untouched(stack, f, read={"p"}, written={"g"})


def test_step_dots_from_padded(fields, serial):
    f = fields
    padded = padded_of(f["r"], 3)
    stack = stacked(f, "t", "g", "p")
    part = partial_for(f["r"].shape)
    projection.step_dots_from_padded(padded, 0.5, stack, part, serial)
    r_ref, sums = twin.step_dots_from_padded(padded, 0.5, f["t"], f["g"], f["p"])
    np.testing.assert_allclose(stack[projection.K_DIRECTION], r_ref, rtol=1e-15)
    np.testing.assert_allclose(part.sum(axis=0), sums, rtol=1e-12, atol=1e-14)
    check_untouched(stack, f, read={"t", "g", "p"}, written={"r"})


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_contact_sums_from_padded(fields, dtype, serial):
    f = fields
    padded = padded_of(f["r"], 5, dtype)
    part = partial_for(f["r"].shape)
    stack = stacked(f, "p", "g")  # the solver passes these two as (ny, nx) views of its stack
    projection.contact_sums_from_padded(padded, 2.0, stack[projection.P], stack[projection.GAP], part, serial)
    sums = twin.contact_sums_from_padded(padded.astype(np.float64), 2.0, f["p"], f["g"])
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_direction_from_padded(fields, dtype, serial):
    f = fields
    padded = padded_of(f["r"], 5, dtype)
    stack = stacked(f, "p", "t")
    copy = np.full(f["t"].shape, np.nan, dtype=dtype)
    projection.direction_from_padded(padded, 2.0, 0.2, stack, 0.7, copy, serial)
    ref = twin.direction_from_padded(padded.astype(np.float64), 2.0, 0.2, f["p"], f["t"], 0.7)
    np.testing.assert_allclose(stack[projection.DIRECTION], ref, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(copy, ref, rtol=np.finfo(dtype).eps, atol=0)
    check_untouched(stack, f, read={"p"}, written={"t"})


@pytest.mark.parametrize("move_u", [0, 1, 2])
def test_rescale_and_change(fields, move_u, serial):
    f = fields
    read = {"p_old", "u", "r", "h"} if move_u else {"p_old"}  # with move_u = 0 only p and p_old are read
    stack = stacked(f, "p", *read)
    correction = padded_of(f["t"], 3, np.float32)
    part = partial_for(f["p"].shape)
    projection.rescale_and_change(stack, 1.5, 0.3, move_u, correction, 0.5, 0.25, part, serial)
    q, u_ref, g_ref, sums = twin.rescale_and_change(
        f["p"], f["p_old"], 1.5, f["u"], f["r"], 0.3, move_u, correction.astype(np.float64), 0.5, f["h"], 0.25
    )
    np.testing.assert_allclose(stack[projection.P], q, atol=1e-15)
    np.testing.assert_allclose(part.sum(axis=0), sums, rtol=1e-13, atol=1e-14)
    if move_u:
        np.testing.assert_allclose(stack[projection.DISPLACEMENT], u_ref, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(stack[projection.GAP], g_ref, rtol=1e-14, atol=1e-15)
    check_untouched(stack, f, read=read - {"u"}, written={"p", "u", "g"} if move_u else {"p"})


def test_crop_from_padded_reads_float32(taichi_cpu, serial):
    big = np.random.default_rng(6).normal(size=(4, 9)).astype(np.float32)
    dst = np.empty((4, 6))
    crop_from_padded(big, dst, 2.5, serial)
    np.testing.assert_allclose(dst, 2.5 * big[:, :6].astype(np.float64), rtol=1e-15)
