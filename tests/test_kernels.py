"""Every Taichi kernel against its numpy twin on small random arrays (odd and even shapes)."""

import numpy as np
import numpy_twins as twin
import pytest
from tcontact.kernels import projection
from tcontact.kernels.convolution import crop_from_padded, love_kernel_wrapped, multiply_spectrum

from tcontact.halfspace.transforms import padded_shape

SHAPES = [(5, 7), (8, 8), (1, 13)]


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
    }


def partial_for(shape):
    return np.full((shape[0], 4), np.nan)


def test_gap_and_mean(fields):
    f = fields
    g = np.empty_like(f["u"])
    part = partial_for(g.shape)
    projection.gap_and_mean(f["u"], f["h"], f["p"], g, 0.25, part)
    g_ref, sums = twin.gap_and_mean(f["u"], f["h"], f["p"], 0.25)
    np.testing.assert_allclose(g, g_ref, rtol=0, atol=1e-15)
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-13)


def test_shift_and_norm(fields):
    f = fields
    g = f["g"].copy()
    part = partial_for(g.shape)
    projection.shift_and_norm(g, f["p"], 0.3, part)
    g_ref, sums = twin.shift_and_norm(f["g"], f["p"], 0.3)
    np.testing.assert_allclose(g, g_ref, atol=1e-15)
    np.testing.assert_allclose(part[:, 0].sum(), sums[0], rtol=1e-13)


def test_update_direction(fields):
    f = fields
    t = f["t"].copy()
    projection.update_direction(f["g"], f["p"], t, 0.7)
    np.testing.assert_allclose(t, twin.update_direction(f["g"], f["p"], f["t"], 0.7), atol=1e-15)


def test_step_dots(fields):
    f = fields
    part = partial_for(f["r"].shape)
    projection.step_dots(f["r"], f["t"], f["g"], f["p"], part)
    np.testing.assert_allclose(part.sum(axis=0), twin.step_dots(f["r"], f["t"], f["g"], f["p"]), rtol=1e-12, atol=1e-14)


def test_update_pressure(fields):
    f = fields
    p = f["p"].copy()
    p_old = np.empty_like(p)
    part = partial_for(p.shape)
    projection.update_pressure(p, p_old, f["g"], f["t"], 0.4, part)
    new, old, sums = twin.update_pressure(f["p"], f["g"], f["t"], 0.4)
    np.testing.assert_allclose(p, new, atol=1e-15)
    np.testing.assert_array_equal(p_old, old)
    np.testing.assert_allclose(part.sum(axis=0), sums, rtol=1e-13)
    assert (p >= 0).all()


def test_update_displacement(fields):
    f = fields
    u = f["u"].copy()
    projection.update_displacement(u, f["r"], 0.3, 1.7)
    np.testing.assert_allclose(u, twin.update_displacement(f["u"], f["r"], 0.3, 1.7), rtol=1e-14, atol=1e-15)


def test_rescale_and_change(fields):
    f = fields
    p = f["p"].copy()
    part = partial_for(p.shape)
    projection.rescale_and_change(p, f["h"], 1.5, part)
    q, sums = twin.rescale_and_change(f["p"], f["h"], 1.5)
    np.testing.assert_allclose(p, q, atol=1e-15)
    np.testing.assert_allclose(part[:, :2].sum(axis=0), sums, rtol=1e-13)


def test_multiply_spectrum(taichi_cpu):
    rng = np.random.default_rng(3)
    spec = rng.normal(size=(6, 5)) + 1j * rng.normal(size=(6, 5))
    khat = rng.normal(size=(6, 5))
    out = spec.copy()
    multiply_spectrum(out.view(np.float64), khat)
    np.testing.assert_allclose(out, twin.multiply_spectrum(spec, khat), rtol=1e-15)


def test_crop_from_padded(taichi_cpu):
    rng = np.random.default_rng(4)
    big = rng.normal(size=(5, 12))
    dst = np.empty((5, 7))
    crop_from_padded(big, dst, 2.5)
    np.testing.assert_allclose(dst, 2.5 * big[:, :7], rtol=1e-15)


@pytest.mark.parametrize("ny, nx, dx, dy", [(4, 5, 1.0, 1.0), (3, 6, 0.5, 2.0), (7, 7, 1e-4, 1e-4)])
def test_love_kernel_wrapped(ny, nx, dx, dy, taichi_cpu):
    shape = padded_shape(ny, nx)
    out = np.empty(shape)
    love_kernel_wrapped(out, dx, dy)
    ref = twin.love_kernel_wrapped(shape, dx, dy)
    np.testing.assert_allclose(out, ref, rtol=1e-13, atol=1e-15 * dx)


def test_masked_copy(fields):
    f = fields
    out = np.full_like(f["g"], np.nan)
    projection.masked_copy(f["g"], f["p"], out)
    np.testing.assert_array_equal(out, twin.masked_copy(f["g"], f["p"]))


def test_contact_sum(fields):
    f = fields
    part = partial_for(f["g"].shape)
    projection.contact_sum(f["g"], f["p"], part)
    np.testing.assert_allclose(part[:, 0].sum(), twin.contact_sum(f["g"], f["p"])[0], rtol=1e-13, atol=1e-15)


def test_center_on_contact(fields):
    f = fields
    z = f["r"].copy()
    part = partial_for(z.shape)
    projection.center_on_contact(z, f["p"], 0.2, f["g"], part)
    ref, sums = twin.center_on_contact(f["r"], f["p"], 0.2, f["g"])
    np.testing.assert_allclose(z, ref, atol=1e-15)
    np.testing.assert_allclose(part[:, 0].sum(), sums[0], rtol=1e-12, atol=1e-14)
