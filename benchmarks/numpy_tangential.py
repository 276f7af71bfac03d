"""Plain numpy versions of the grid steps of ``tcontact.kernels.tangential`` (same
signatures, in-place outputs), so ``solve_exact(..., kernels=numpy_tangential)`` runs the
same algorithm without Taichi: the reference of benchmarks/bench_tangential.py. The last
argument ``serial`` of each step is the kernels' loop mode; numpy has no such choice."""

import numpy as np


def rigid_slip(x, y, xi, eta, phi, wx, wy, serial=False):
    wx[...] = xi - phi * y[:, None]
    wy[...] = eta + phi * x[None, :]


def _upstream(u):
    out = np.zeros_like(u)
    out[:, :-1] = u[:, 1:]
    return out


def shift_target(ux, uy, wx, wy, dq, bound, bx, by, serial=False):
    inside = bound > 0
    inside[:, -1] = False
    bx[...] = np.where(inside, _upstream(ux) - dq * wx, 0.0)
    by[...] = np.where(inside, _upstream(uy) - dq * wy, 0.0)


def _project(vx, vy, bound):
    mag = np.hypot(vx, vy)
    scale = np.where(mag > bound, bound / np.where(mag > 0, mag, 1.0), 1.0)
    scale = np.where(bound > 0, scale, 0.0)
    return vx * scale, vy * scale


def projected_step(yx, yy, ux, uy, bx, by, bound, step, beta, qx, qy, partial, serial=False):
    nx_, ny_ = _project(yx - step * (ux - bx), yy - step * (uy - by), bound)
    dx_, dy_ = nx_ - qx, ny_ - qy
    partial[:, 0] = (dx_**2 + dy_**2).sum(axis=1)
    partial[:, 1] = (nx_**2 + ny_**2).sum(axis=1)
    partial[:, 2] = ((yx - nx_) * dx_ + (yy - ny_) * dy_).sum(axis=1)
    yx[...] = nx_ + beta * dx_
    yy[...] = ny_ + beta * dy_
    qx[...] = nx_
    qy[...] = ny_


def project_disks(qx, qy, bound, serial=False):
    qx[...], qy[...] = _project(qx, qy, bound)


def steady_slip(ux, uy, wx, wy, dx, bound, sx, sy, serial=False):
    inside = bound > 0
    inside[:, -1] = False
    sx[...] = np.where(inside, wx - (_upstream(ux) - ux) / dx, 0.0)
    sy[...] = np.where(inside, wy - (_upstream(uy) - uy) / dx, 0.0)


def newton_residual(qx, qy, vx, vy, wx, wy, bound, c, fx, fy, ex, ey, ratio, partial, serial=False):
    inside = bound > 0
    zx, zy = qx - c * (wx - vx), qy - c * (wy - vy)
    mag = np.hypot(zx, zy)
    slip = inside & (mag > bound)
    safe = np.where(slip, mag, 1.0)
    r = np.where(slip, bound / safe, 1.0)
    fx[...] = np.where(inside, qx - r * zx, 0.0)
    fy[...] = np.where(inside, qy - r * zy, 0.0)
    ex[...] = np.where(slip, zx / safe, 0.0)
    ey[...] = np.where(slip, zy / safe, 0.0)
    ratio[...] = r
    partial[:, 0] = (fx**2 + fy**2).sum(axis=1)
    partial[:, 1] = np.where(inside, qx**2 + qy**2, 0.0).sum(axis=1)
    partial[:, 2] = slip.sum(axis=1)


def newton_jacobian(dx_, dy_, vx, vy, ex, ey, ratio, bound, c, outx, outy, serial=False):
    tx, ty = dx_ + c * vx, dy_ + c * vy
    dot = ex * tx + ey * ty
    inside = bound > 0
    outx[...] = np.where(inside, dx_ - ratio * (tx - dot * ex), 0.0)
    outy[...] = np.where(inside, dy_ - ratio * (ty - dot * ey), 0.0)


def _adhesion(bound, ex, ey):
    return (bound > 0) & (ex == 0.0) & (ey == 0.0)


def adhesion_antiderivative(vx, vy, ex, ey, bound, dx, ox, oy, serial=False):
    adh = _adhesion(bound, ex, ey)
    ox[...] = -dx * np.cumsum(np.where(adh, vx, 0.0)[:, ::-1], axis=1)[:, ::-1]
    oy[...] = -dx * np.cumsum(np.where(adh, vy, 0.0)[:, ::-1], axis=1)[:, ::-1]


def precondition_combine(px, py, vx, vy, ex, ey, bound, scale, ox, oy, serial=False):
    adh = _adhesion(bound, ex, ey)
    inside = bound > 0
    ox[...] = np.where(adh, scale * px, np.where(inside, vx, 0.0))
    oy[...] = np.where(adh, scale * py, np.where(inside, vy, 0.0))


def newton_update(qx, qy, dx_, dy_, t, ox, oy, serial=False):
    ox[...] = qx + t * dx_
    oy[...] = qy + t * dy_
