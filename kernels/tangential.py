"""Grid steps of the tangential (rolling) contact solvers: Kalker's exact theory and FASTSIM.

Fields are float64 arrays of shape (ny, nx), indexed [iy, ix], x the rolling direction.
The material flows through the patch towards −x: the leading edge is at the largest x of
each row, so the cell upstream of [iy, ix] is [iy, ix + 1]. ``bound`` is the traction bound
μp [Pa], 0 outside the contact. Reductions are per row into ``partial[iy, k]`` (shape
(ny, >= 4)) and summed by the caller (:mod:`tcontact.kernels.projection` adds its rows up
inside its kernels instead), so sums do not depend on thread scheduling. ``serial`` (compile time): run the outer loop on the calling
thread instead of Taichi's parallel for (:func:`tcontact.backend.serial_loops_for` decides).
"""

import taichi as ti

from .precision import REAL

FIELD = ti.types.ndarray(dtype=REAL, ndim=2)
LINE = ti.types.ndarray(dtype=REAL, ndim=1)


@ti.func
def store_row_sums(partial: ti.template(), iy, s0: REAL, s1: REAL, s2: REAL):
    """partial[iy, 0..2] = the row's three sums (the caller adds the rows up)."""
    partial[iy, 0] = s0
    partial[iy, 1] = s1
    partial[iy, 2] = s2


@ti.kernel
def rigid_slip(x: LINE, y: LINE, xi: REAL, eta: REAL, phi: REAL, wx: FIELD, wy: FIELD, serial: ti.template()):
    """Rigid slip w = (ξ − φ y, η + φ x) [-] at the cell centres (x [m] shape (nx,), y (ny,))."""
    ti.loop_config(serialize=serial)
    for iy, ix in wx:
        wx[iy, ix] = xi - phi * y[iy]
        wy[iy, ix] = eta + phi * x[ix]


@ti.kernel
def shift_target(ux: FIELD, uy: FIELD, wx: FIELD, wy: FIELD, dq: REAL, bound: FIELD, bx: FIELD, by: FIELD, serial: ti.template()):
    """Target of one rolling step: b = u(x + δq) − δq·w on contact cells, 0 elsewhere [m].

    u(x + δq) is the displacement the material now at x had one step (δq = δx) earlier.
    """
    ti.loop_config(serialize=serial)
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
    serial: ti.template(),
):
    """One accelerated projected-gradient step, in place on q and y.

    q_new = P(y − step·(u − b)), P the projection on the disks |q| <= bound, with ``u`` the
    displacement at the extrapolated point ``y``; then y = q_new + β·(q_new − q). Per row:
    [0] Σ|q_new − q|², [1] Σ|q_new|², [2] Σ (y − q_new)·(q_new − q) (> 0: restart the momentum).
    """
    ti.loop_config(serialize=serial)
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
        store_row_sums(partial, iy, s0, s1, s2)


@ti.kernel
def steady_slip(ux: FIELD, uy: FIELD, wx: FIELD, wy: FIELD, dx: REAL, bound: FIELD, sx: FIELD, sy: FIELD, serial: ti.template()):
    """Steady-rolling slip s = w − ∂u/∂x [-], upwind: ∂u/∂x ≈ (u[ix + 1] − u[ix])/δx; 0 outside."""
    ti.loop_config(serialize=serial)
    for iy, ix in sx:
        vx = ti.cast(0.0, REAL)
        vy = ti.cast(0.0, REAL)
        if bound[iy, ix] > 0.0 and ix + 1 < sx.shape[1]:
            vx = wx[iy, ix] - (ux[iy, ix + 1] - ux[iy, ix]) / dx
            vy = wy[iy, ix] - (uy[iy, ix + 1] - uy[iy, ix]) / dx
        sx[iy, ix] = vx
        sy[iy, ix] = vy


@ti.kernel
def fastsim_rows(gx: FIELD, gy: FIELD, bound: FIELD, dx: REAL, flex: REAL, qx: FIELD, qy: FIELD, sx: FIELD, sy: FIELD, serial: ti.template()):
    """FASTSIM (Kalker 1982) along every row, marching from the leading edge (largest x).

    In adhesion u = L·q and s = w − ∂u/∂x = 0, so each step of length δ lowers q by δ·g with
    g = w/L [Pa/m] (``gx``, ``gy``: the caller combines the creepages with one or three
    flexibilities); a trial traction above the bound is scaled back onto it (direction kept,
    Kalker's rule). Each contact segment of a row starts at its leading cell edge, half a
    cell before its first centre. Slip s = flex·(g − (q_prev − q)/δ) [-] with one
    flexibility ``flex`` [m/Pa]: 0 in adhesion.
    """
    ti.loop_config(serialize=serial)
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
def project_disks(qx: FIELD, qy: FIELD, bound: FIELD, serial: ti.template()):
    """q ← its projection on the disk |q| <= bound of every cell (0 outside the contact)."""
    ti.loop_config(serialize=serial)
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


# --- Semi-smooth Newton for steady rolling (tcontact.tangential.newton) -------------------
# The unknown is q on the contact cells; v = D(A q) is the upwind x-derivative of the
# displacement, so the slip is s = w − v. The cell equations are F(q) = q − P(q − c·s) = 0,
# P the projection on the friction disk |q| <= μp, c > 0 a scale [Pa] (Newton's fixed point
# is the exact steady state for every c > 0).


@ti.kernel
def newton_residual(
    qx: FIELD, qy: FIELD, vx: FIELD, vy: FIELD, wx: FIELD, wy: FIELD, bound: FIELD, c: REAL,
    fx: FIELD, fy: FIELD, ex: FIELD, ey: FIELD, ratio: FIELD, partial: FIELD,
    serial: ti.template(),
):
    """F = q − P(z), z = q − c·(w − v) on contact cells (0 elsewhere), and the data of the
    generalised Jacobian: where |z| > μp (slip) ẑ = z/|z| in (ex, ey) and ratio = μp/|z|;
    in adhesion ẑ = 0 and ratio = 1. Per row: [0] Σ|F|², [1] Σ|q|², [2] slip cells."""
    ti.loop_config(serialize=serial)
    for iy in range(qx.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        for ix in range(qx.shape[1]):
            g = bound[iy, ix]
            rx = ti.cast(0.0, REAL)
            ry = ti.cast(0.0, REAL)
            hx = ti.cast(0.0, REAL)
            hy = ti.cast(0.0, REAL)
            r = ti.cast(1.0, REAL)
            if g > 0.0:
                zx = qx[iy, ix] - c * (wx[iy, ix] - vx[iy, ix])
                zy = qy[iy, ix] - c * (wy[iy, ix] - vy[iy, ix])
                mag = ti.sqrt(zx * zx + zy * zy)
                px = zx
                py = zy
                if mag > g:
                    r = g / mag
                    hx = zx / mag
                    hy = zy / mag
                    px = zx * r
                    py = zy * r
                    s2 += 1.0
                rx = qx[iy, ix] - px
                ry = qy[iy, ix] - py
                s1 += qx[iy, ix] * qx[iy, ix] + qy[iy, ix] * qy[iy, ix]
            s0 += rx * rx + ry * ry
            fx[iy, ix] = rx
            fy[iy, ix] = ry
            ex[iy, ix] = hx
            ey[iy, ix] = hy
            ratio[iy, ix] = r
        store_row_sums(partial, iy, s0, s1, s2)


@ti.kernel
def newton_jacobian(
    dx_: FIELD, dy_: FIELD, vx: FIELD, vy: FIELD, ex: FIELD, ey: FIELD, ratio: FIELD, bound: FIELD,
    c: REAL, outx: FIELD, outy: FIELD,
    serial: ti.template(),
):
    """J d = d − ratio·(I − ẑẑᵀ)(d + c·v), v = D(A d) (the generalised Jacobian of F at the
    point :func:`newton_residual` described); in adhesion that is −c·v. 0 outside contact."""
    ti.loop_config(serialize=serial)
    for iy, ix in outx:
        ox = ti.cast(0.0, REAL)
        oy = ti.cast(0.0, REAL)
        if bound[iy, ix] > 0.0:
            tx = dx_[iy, ix] + c * vx[iy, ix]
            ty = dy_[iy, ix] + c * vy[iy, ix]
            dot = ex[iy, ix] * tx + ey[iy, ix] * ty
            r = ratio[iy, ix]
            ox = dx_[iy, ix] - r * (tx - dot * ex[iy, ix])
            oy = dy_[iy, ix] - r * (ty - dot * ey[iy, ix])
        outx[iy, ix] = ox
        outy[iy, ix] = oy


@ti.kernel
def adhesion_antiderivative(vx: FIELD, vy: FIELD, ex: FIELD, ey: FIELD, bound: FIELD, dx: REAL, ox: FIELD, oy: FIELD, serial: ti.template()):
    """Inverse of the upwind difference along each row on the adhesion part of v:
    o[ix] = −δx Σ_{j >= ix} v[j] over adhesion cells j (contact, ẑ = 0), marching from the
    leading end of the row (largest x). First half of the preconditioner."""
    ti.loop_config(serialize=serial)
    for iy in range(vx.shape[0]):
        sx = ti.cast(0.0, REAL)
        sy = ti.cast(0.0, REAL)
        for k in range(vx.shape[1]):
            ix = vx.shape[1] - 1 - k
            if bound[iy, ix] > 0.0 and ex[iy, ix] == 0.0 and ey[iy, ix] == 0.0:
                sx += vx[iy, ix]
                sy += vy[iy, ix]
            ox[iy, ix] = -dx * sx
            oy[iy, ix] = -dx * sy


@ti.kernel
def precondition_combine(px: FIELD, py: FIELD, vx: FIELD, vy: FIELD, ex: FIELD, ey: FIELD, bound: FIELD,
                         scale: REAL, ox: FIELD, oy: FIELD, serial: ti.template()):
    """Preconditioned vector: scale·p on adhesion cells, v itself on slip cells, 0 outside."""
    ti.loop_config(serialize=serial)
    for iy, ix in ox:
        rx = ti.cast(0.0, REAL)
        ry = ti.cast(0.0, REAL)
        if bound[iy, ix] > 0.0:
            if ex[iy, ix] == 0.0 and ey[iy, ix] == 0.0:
                rx = scale * px[iy, ix]
                ry = scale * py[iy, ix]
            else:
                rx = vx[iy, ix]
                ry = vy[iy, ix]
        ox[iy, ix] = rx
        oy[iy, ix] = ry


@ti.kernel
def newton_update(qx: FIELD, qy: FIELD, dx_: FIELD, dy_: FIELD, t: REAL, ox: FIELD, oy: FIELD, serial: ti.template()):
    """o = q + t·d (the trial point of the line search)."""
    ti.loop_config(serialize=serial)
    for iy, ix in ox:
        ox[iy, ix] = qx[iy, ix] + t * dx_[iy, ix]
        oy[iy, ix] = qy[iy, ix] + t * dy_[iy, ix]
