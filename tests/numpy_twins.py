"""numpy twins of the Taichi kernels: the oracles of tests/test_kernels.py.

Each twin takes copies of the inputs and returns the outputs the kernel writes, with the
row partial sums of the kernel summed up.
"""

import numpy as np


def gap_and_mean(u, h, p, offset):
    g = u + h - offset
    c = p > 0
    return g, np.array([g[c].sum(), c.sum()])


def shift_and_norm(g, p, shift):
    g = g - shift
    c = p > 0
    return g, np.array([(g[c] ** 2).sum()])


def update_direction(g, p, t, beta):
    return np.where(p > 0, g + beta * t, 0.0)


def gap_from_padded(padded, scale, h, p, offset):
    u = scale * padded[:, : h.shape[1]]
    g, sums = gap_and_mean(u, h, p, offset)
    return u, g, sums


def shift_norm_mask(g, p, shift):
    g, sums = shift_and_norm(g, p, shift)
    return g, np.where(p > 0, g, 0.0), sums


def step_dots_from_padded(padded, scale, t, g, p):
    r = scale * padded[:, : t.shape[1]]
    c = p > 0
    return r, np.array([r[c].sum(), (r * t)[c].sum(), t[c].sum(), (g * t)[c].sum()])


def update_pressure(p, g, t, tau):
    c = p > 0
    step = p - tau * t
    new = np.where(c, np.maximum(step, 0.0), 0.0)
    overlap = ~c & (g < 0)
    new = np.where(overlap, -tau * g, new)
    clipped = c & (step <= 0)
    return new, p.copy(), np.array([new.sum(), overlap.sum(), (new > 0).sum(), clipped.sum()])


def rescale_and_change(p, p_old, scale, u, r, tau, move_u):
    q = p * scale
    u = scale * (u - tau * r) if move_u else u
    return q, u, np.array([np.abs(q - p_old).sum(), q.sum()])


def love_kernel_wrapped(shape, dx, dy):
    from tcontact.halfspace.influence import love_influence

    ly, lx = shape
    oy = np.arange(ly)
    oy = np.where(2 * oy <= ly, oy, oy - ly)
    ox = np.arange(lx)
    ox = np.where(2 * ox <= lx, ox, ox - lx)
    return love_influence(ox[None, :] * dx, oy[:, None] * dy, dx, dy)


def contact_sum_from_padded(padded, scale, p):
    z = scale * padded[:, : p.shape[1]]
    return z, np.array([z[p > 0].sum()])


def center_on_contact(z, p, shift, g):
    c = p > 0
    out = np.where(c, z - shift, 0.0)
    return out, np.array([(out * g)[c].sum()])
