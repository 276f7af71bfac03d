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
    return g, np.array([(g[c] ** 2).sum(), g[c].sum()])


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
    """New p, the departure δ = new − (p − τ t on the contact set, 0 off it), and the sums."""
    c = p > 0
    step = p - tau * t
    new = np.where(c, np.maximum(step, 0.0), 0.0)
    overlap = ~c & (g < 0)
    new = np.where(overlap, -tau * g, new)
    clipped = c & (step <= 0)
    delta = new - np.where(c, step, 0.0)
    return new, delta, np.array([new.sum(), overlap.sum(), (new > 0).sum(), clipped.sum()])


def rescale_and_change(p, g, t, scale, u, r, tau, move_u, correction, weight, h, offset):
    """New p = scale · (p stepped by τ t, projected, re-entered), u, g (None where not moved) and the four row sums."""
    q = update_pressure(p, g, t, tau)[0] * scale
    sums = [np.abs(q - p).sum(), q.sum(), 0.0, 0.0]
    g = None
    if move_u:
        u = u - tau * r
        if move_u == 2:
            u = u + weight * correction[:, : p.shape[1]]
        u = scale * u
        g = u + h - offset
        sums[2:] = [g[q > 0].sum(), (q > 0).sum()]
    return q, u, g, np.array(sums)


def mean_shift(raw_sum, n, load_control):
    """The shift of the gap: its contact-set mean under load control, else 0."""
    return raw_sum / n if load_control and n > 0 else 0.0


def gap_mask_from_padded(padded, scale, h, p, offset, load_control):
    """u, the shifted g, its masked copy, and the scalars (by the kernels' column names)."""
    u, g, (raw, n) = gap_from_padded(padded, scale, h, p, offset)
    shift = mean_shift(raw, n, load_control)
    g, out, (gap_norm, sum_g) = shift_norm_mask(g, p, shift)
    return u, g, out, {"N_CONTACT": n, "RAW_SUM_G": raw, "SHIFT": shift, "GAP_NORM": gap_norm, "SUM_G": sum_g}


def conjugate_beta(g_norm, g_old, conjugate):
    """β = G/G_old when the previous step re-entered no point, else 0 (Polonsky & Keer 1999)."""
    beta = g_norm / g_old if conjugate else 0.0
    return {"BETA": beta, "G_NORM": g_norm, "G_OLD": g_norm}


def preconditioned_direction(padded, scale, p, g, t, n_contact, sum_g, g_old, conjugate, load_control):
    """t = P(z − mean) + β t with z = scale · padded, and the scalars."""
    sum_z, sum_zg = contact_sums_from_padded(padded, scale, p, g)
    z_shift = sum_z / n_contact if load_control else 0.0
    scalars = {"Z_SHIFT": z_shift, **conjugate_beta(sum_zg - z_shift * sum_g, g_old, conjugate)}
    return direction_from_padded(padded, scale, z_shift, p, t, scalars["BETA"]), scalars


def step_and_project(padded, scale, p, g, t, n_contact, load_control, load=0.0, cell_area=1.0):
    """r, then (None where no step) new p, δ, and the scalars of the step."""
    r, (sum_r, sum_rt, sum_t, sum_gt) = step_dots_from_padded(padded, scale, t, g, p)
    denominator = sum_rt - (sum_r / n_contact) * sum_t if load_control else sum_rt
    tau = sum_gt / denominator if denominator > 0 else 0.0
    scalars = {"DENOMINATOR": denominator, "TAU": tau}
    if not denominator > 0:
        return r, None, None, scalars
    new, delta, sums = update_pressure(p, g, t, tau)
    scalars.update(zip(("SUM_P", "N_OVERLAP", "N_ACTIVE", "N_CLIPPED"), sums))
    scalars["CONJUGATE"] = float(sums[1] == 0)
    sum_p = sums[0]
    scalars["SCALE"] = load / (sum_p * cell_area) if load_control and sum_p > 0 else 1.0
    return r, new, delta, scalars


def rescale_and_mask(p, g, t, scale, u, r, tau, move_u, correction, weight, h, offset, load_control):
    """New p (stepped, then scaled); with move_u also u, the shifted g and its masked copy (else None); the scalars."""
    q, u, g, sums = rescale_and_change(p, g, t, scale, u, r, tau, move_u, correction, weight, h, offset)
    scalars = {"CHANGE": sums[0], "TOTAL": sums[1]}
    if not move_u:
        return q, None, None, None, scalars
    shift = mean_shift(sums[2], sums[3], load_control)
    g, out, (gap_norm, sum_g) = shift_norm_mask(g, q, shift)
    scalars.update(N_CONTACT=sums[3], RAW_SUM_G=sums[2], SHIFT=shift, GAP_NORM=gap_norm, SUM_G=sum_g)
    return q, u, g, out, scalars


def love_offsets(shape, dx, dy):
    """Love's coefficient at the offsets (qx·dx, qy·dy), 0 <= q < shape, from its closed form."""
    from tcontact.halfspace.influence import love_influence

    oy, ox = np.arange(shape[0]), np.arange(shape[1])
    return love_influence(ox[None, :] * dx, oy[:, None] * dy, dx, dy)


def love_kernel_wrapped(shape, dx, dy):
    """Love's coefficients on a padded grid in wrap-around order (offset j for j <= L/2, j − L above)."""
    from tcontact.halfspace.influence import love_influence

    ly, lx = shape
    oy = np.arange(ly)
    oy = np.where(2 * oy <= ly, oy, oy - ly)
    ox = np.arange(lx)
    ox = np.where(2 * ox <= lx, ox, ox - lx)
    return love_influence(ox[None, :] * dx, oy[:, None] * dy, dx, dy)


def contact_sums_from_padded(padded, scale, p, g):
    z = scale * padded[:, : p.shape[1]]
    c = p > 0
    return np.array([z[c].sum(), (z * g)[c].sum()])


def direction_from_padded(padded, scale, shift, p, t, beta):
    z = scale * padded[:, : p.shape[1]]
    return np.where(p > 0, z - shift + beta * t, 0.0)


def polonsky_keer(h, dx, dy, e_star, load, tol, max_iter=5000):
    """Plain Polonsky–Keer CG (Wear 231, 1999) in numpy, load control: the oracle of the grid solver.

    Independent of tcontact's transforms and kernels: the Love coefficients of every offset
    (|o| < n) go into a (2ny, 2nx) array in wrap-around order, zero at the unused offset −n,
    and the linear convolution is numpy's rfft2/irfft2 of the zero-padded field.
    Returns pressure (ny, nx) [Pa] and iterations.
    """
    from tcontact.halfspace.influence import love_influence

    ny, nx = h.shape
    oy = np.arange(2 * ny)
    oy = np.where(oy < ny, oy, oy - 2 * ny)
    ox = np.arange(2 * nx)
    ox = np.where(ox < nx, ox, ox - 2 * nx)
    k = love_influence(ox[None, :] * dx, oy[:, None] * dy, dx, dy)
    k[ny, :] = 0.0
    k[:, nx] = 0.0
    k_hat = np.fft.rfft2(k) / e_star

    def conv(f):
        return np.fft.irfft2(np.fft.rfft2(f, s=k.shape) * k_hat, s=k.shape)[:ny, :nx]

    area = dx * dy
    p = np.full(h.shape, load / (h.size * area))
    t = np.zeros_like(p)
    g_old, conjugate = 1.0, False
    for it in range(1, max_iter + 1):  # noqa: B007 (returned after the loop)
        c = p > 0
        g = conv(p) + h
        g -= g[c].mean()
        g_norm = np.dot(g[c], g[c])
        t = np.where(c, g + (g_norm / g_old if conjugate else 0.0) * t, 0.0)
        g_old = g_norm
        r = conv(t)
        r -= r[c].mean()
        tau = np.dot(g[c], t[c]) / np.dot(r[c], t[c])
        p_old = p
        p = np.where(c, np.maximum(p - tau * t, 0.0), 0.0)
        overlap = ~c & (g < 0)
        conjugate = not overlap.any()
        p[overlap] = -tau * g[overlap]
        p *= load / (p.sum() * area)
        if np.abs(p - p_old).sum() / p.sum() < tol:
            break
    return p, it
