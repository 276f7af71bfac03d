"""Plain numpy versions of the grid steps of ``tcontact.kernels.tangential`` (same
signatures, in-place outputs), so ``solve_exact(..., kernels=numpy_tangential)`` runs the
same algorithm without Taichi: the reference of benchmarks/bench_tangential.py."""

import numpy as np


def rigid_slip(x, y, xi, eta, phi, wx, wy):
    wx[...] = xi - phi * y[:, None]
    wy[...] = eta + phi * x[None, :]


def _upstream(u):
    out = np.zeros_like(u)
    out[:, :-1] = u[:, 1:]
    return out


def shift_target(ux, uy, wx, wy, dq, bound, bx, by):
    inside = bound > 0
    inside[:, -1] = False
    bx[...] = np.where(inside, _upstream(ux) - dq * wx, 0.0)
    by[...] = np.where(inside, _upstream(uy) - dq * wy, 0.0)


def _project(vx, vy, bound):
    mag = np.hypot(vx, vy)
    scale = np.where(mag > bound, bound / np.where(mag > 0, mag, 1.0), 1.0)
    scale = np.where(bound > 0, scale, 0.0)
    return vx * scale, vy * scale


def projected_step(yx, yy, ux, uy, bx, by, bound, step, beta, qx, qy, partial):
    nx_, ny_ = _project(yx - step * (ux - bx), yy - step * (uy - by), bound)
    dx_, dy_ = nx_ - qx, ny_ - qy
    partial[:, 0] = (dx_**2 + dy_**2).sum(axis=1)
    partial[:, 1] = (nx_**2 + ny_**2).sum(axis=1)
    partial[:, 2] = ((yx - nx_) * dx_ + (yy - ny_) * dy_).sum(axis=1)
    yx[...] = nx_ + beta * dx_
    yy[...] = ny_ + beta * dy_
    qx[...] = nx_
    qy[...] = ny_


def project_disks(qx, qy, bound):
    qx[...], qy[...] = _project(qx, qy, bound)


def steady_slip(ux, uy, wx, wy, dx, bound, sx, sy):
    inside = bound > 0
    inside[:, -1] = False
    sx[...] = np.where(inside, wx - (_upstream(ux) - ux) / dx, 0.0)
    sy[...] = np.where(inside, wy - (_upstream(uy) - uy) / dx, 0.0)
