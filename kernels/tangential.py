"""Grid steps of the tangential (rolling) contact solvers: Kalker's exact theory and FASTSIM.

Fields are float64 arrays of shape (ny, nx), indexed [iy, ix], x the rolling direction.
The material flows through the patch towards −x: the leading edge is at the largest x of
each row, so the cell upstream of [iy, ix] is [iy, ix + 1]. ``bound`` is the traction bound
μp [Pa], 0 outside the contact. Reductions are per row into ``partial[iy, k]`` (shape
(ny, >= 4)) and summed by the caller, as in :mod:`tcontact.kernels.projection`, so sums do
not depend on thread scheduling.
"""

import taichi as ti

from .precision import REAL

FIELD = ti.types.ndarray(dtype=REAL, ndim=2)
LINE = ti.types.ndarray(dtype=REAL, ndim=1)


@ti.kernel
def rigid_slip(x: LINE, y: LINE, xi: REAL, eta: REAL, phi: REAL, wx: FIELD, wy: FIELD):
    """Rigid slip w = (ξ − φ y, η + φ x) [-] at the cell centres (x [m] shape (nx,), y (ny,))."""
    for iy, ix in wx:
        wx[iy, ix] = xi - phi * y[iy]
        wy[iy, ix] = eta + phi * x[ix]


@ti.kernel
def shift_target(ux: FIELD, uy: FIELD, wx: FIELD, wy: FIELD, dq: REAL, bound: FIELD, bx: FIELD, by: FIELD):
    """Target of one rolling step: b = u(x + δq) − δq·w on contact cells, 0 elsewhere [m].

    u(x + δq) is the displacement the material now at x had one step (δq = δx) earlier.
    """
    for iy, ix in bx:
        vx = ti.cast(0.0, REAL)
        vy = ti.cast(0.0, REAL)
        if bound[iy, ix] > 0.0 and ix + 1 < bx.shape[1]:
            vx = ux[iy, ix + 1] - dq * wx[iy, ix]
            vy = uy[iy, ix + 1] - dq * wy[iy, ix]
        bx[iy, ix] = vx
        by[iy, ix] = vy


@ti.kernel
def projected_step(
    yx: FIELD, yy: FIELD, ux: FIELD, uy: FIELD, bx: FIELD, by: FIELD, bound: FIELD,
    step: REAL, beta: REAL, qx: FIELD, qy: FIELD, partial: FIELD,
):
    """One accelerated projected-gradient step, in place on q and y.

    q_new = P(y − step·(u − b)), P the projection on the disks |q| <= bound, with ``u`` the
    displacement at the extrapolated point ``y``; then y = q_new + β·(q_new − q). Per row:
    [0] Σ|q_new − q|², [1] Σ|q_new|², [2] Σ (y − q_new)·(q_new − q) (> 0: restart the momentum).
    """
    for iy in range(qx.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        for ix in range(qx.shape[1]):
            nx_ = ti.cast(0.0, REAL)
            ny_ = ti.cast(0.0, REAL)
            g = bound[iy, ix]
            if g > 0.0:
                nx_ = yx[iy, ix] - step * (ux[iy, ix] - bx[iy, ix])
                ny_ = yy[iy, ix] - step * (uy[iy, ix] - by[iy, ix])
                mag = ti.sqrt(nx_ * nx_ + ny_ * ny_)
                if mag > g:
                    nx_ *= g / mag
                    ny_ *= g / mag
            dx_ = nx_ - qx[iy, ix]
            dy_ = ny_ - qy[iy, ix]
            s0 += dx_ * dx_ + dy_ * dy_
            s1 += nx_ * nx_ + ny_ * ny_
            s2 += (yx[iy, ix] - nx_) * dx_ + (yy[iy, ix] - ny_) * dy_
            yx[iy, ix] = nx_ + beta * dx_
            yy[iy, ix] = ny_ + beta * dy_
            qx[iy, ix] = nx_
            qy[iy, ix] = ny_
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2


@ti.kernel
def steady_slip(ux: FIELD, uy: FIELD, wx: FIELD, wy: FIELD, dx: REAL, bound: FIELD, sx: FIELD, sy: FIELD):
    """Steady-rolling slip s = w − ∂u/∂x [-], upwind: ∂u/∂x ≈ (u[ix + 1] − u[ix])/δx; 0 outside."""
    for iy, ix in sx:
        vx = ti.cast(0.0, REAL)
        vy = ti.cast(0.0, REAL)
        if bound[iy, ix] > 0.0 and ix + 1 < sx.shape[1]:
            vx = wx[iy, ix] - (ux[iy, ix + 1] - ux[iy, ix]) / dx
            vy = wy[iy, ix] - (uy[iy, ix + 1] - uy[iy, ix]) / dx
        sx[iy, ix] = vx
        sy[iy, ix] = vy


@ti.kernel
def fastsim_rows(gx: FIELD, gy: FIELD, bound: FIELD, dx: REAL, flex: REAL, qx: FIELD, qy: FIELD, sx: FIELD, sy: FIELD):
    """FASTSIM (Kalker 1982) along every row, marching from the leading edge (largest x).

    In adhesion u = L·q and s = w − ∂u/∂x = 0, so each step of length δ lowers q by δ·g with
    g = w/L [Pa/m] (``gx``, ``gy``: the caller combines the creepages with one or three
    flexibilities); a trial traction above the bound is scaled back onto it (direction kept,
    Kalker's rule). Each contact segment of a row starts at its leading cell edge, half a
    cell before its first centre. Slip s = flex·(g − (q_prev − q)/δ) [-] with one
    flexibility ``flex`` [m/Pa]: 0 in adhesion.
    """
    for iy in range(qx.shape[0]):
        px = ti.cast(0.0, REAL)
        py = ti.cast(0.0, REAL)
        inside = 0
        for k in range(qx.shape[1]):
            ix = qx.shape[1] - 1 - k
            g = bound[iy, ix]
            vx = ti.cast(0.0, REAL)
            vy = ti.cast(0.0, REAL)
            slx = ti.cast(0.0, REAL)
            sly = ti.cast(0.0, REAL)
            if g > 0.0:
                step = dx
                if inside == 0:
                    step = 0.5 * dx
                vx = px - step * gx[iy, ix]
                vy = py - step * gy[iy, ix]
                mag = ti.sqrt(vx * vx + vy * vy)
                if mag > g:
                    vx *= g / mag
                    vy *= g / mag
                slx = flex * (gx[iy, ix] - (px - vx) / step)
                sly = flex * (gy[iy, ix] - (py - vy) / step)
                inside = 1
            else:
                inside = 0
            px = vx
            py = vy
            qx[iy, ix] = vx
            qy[iy, ix] = vy
            sx[iy, ix] = slx
            sy[iy, ix] = sly


@ti.kernel
def project_disks(qx: FIELD, qy: FIELD, bound: FIELD):
    """q ← its projection on the disk |q| <= bound of every cell (0 outside the contact)."""
    for iy, ix in qx:
        g = bound[iy, ix]
        vx = ti.cast(0.0, REAL)
        vy = ti.cast(0.0, REAL)
        if g > 0.0:
            vx = qx[iy, ix]
            vy = qy[iy, ix]
            mag = ti.sqrt(vx * vx + vy * vy)
            if mag > g:
                vx *= g / mag
                vy *= g / mag
        qx[iy, ix] = vx
        qy[iy, ix] = vy
