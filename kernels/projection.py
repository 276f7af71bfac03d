"""Element-wise and reduction steps of the Polonsky–Keer constrained conjugate gradient.

Polonsky & Keer, "A numerical method for solving rough contact problems based on the
multi-level multi-summation and conjugate gradient techniques", Wear 231 (1999) 206–219.

Fields are float64 arrays of shape (ny, nx), indexed [iy, ix]. The contact set is {p > 0}.
Reductions are partitioned by rows: the outer loop over rows runs in parallel, each row is
summed serially into ``partial[iy, j]`` (shape (ny, >= 4)), and the caller adds the rows up.
That avoids contended atomics (measured 10–100× slower than ``np.dot`` here) and makes
every sum independent of thread scheduling, so results are bit-for-bit reproducible.

Each launch costs about 20 µs plus about 10 µs per ndarray argument on the CPU (measured with
Taichi 1.7.4), which dominates small grids; so the work between two transforms is fused into
as few kernels as the reductions allow, and the kernels that consume a convolution read its
padded product (``padded``, shape (ny, Lx >= nx), float64 or float32) and crop and scale it
in their own first pass. Arrays typed ``ANY`` may be float64 or float32.
"""

import taichi as ti

from .precision import REAL

FIELD = ti.types.ndarray(dtype=REAL, ndim=2)
ANY = ti.types.ndarray(ndim=2)


@ti.kernel
def gap_from_padded(padded: ANY, scale: REAL, h: FIELD, p: FIELD, u: FIELD, g: FIELD, offset: REAL, partial: FIELD):
    """u = scale · padded (cropped); g = u + h − offset everywhere; per row: [0] Σ_c g, [1] |c|."""
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            uk = scale * padded[iy, ix]
            u[iy, ix] = uk
            gk = uk + h[iy, ix] - offset
            g[iy, ix] = gk
            if p[iy, ix] > 0.0:
                s0 += gk
                s1 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def gap_and_mean(u: FIELD, h: FIELD, p: FIELD, g: FIELD, offset: REAL, partial: FIELD):
    """g = u + h − offset everywhere; per row: [0] Σ_c g, [1] |c|."""
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            gk = u[iy, ix] + h[iy, ix] - offset
            g[iy, ix] = gk
            if p[iy, ix] > 0.0:
                s0 += gk
                s1 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def shift_and_norm(g: FIELD, p: FIELD, shift: REAL, partial: FIELD):
    """g −= shift everywhere; per row: [0] Σ_c g² (the CG residual norm G)."""
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            gk = g[iy, ix] - shift
            g[iy, ix] = gk
            if p[iy, ix] > 0.0:
                s0 += gk * gk
        partial[iy, 0] = s0


@ti.kernel
def shift_norm_mask(g: FIELD, p: FIELD, shift: REAL, out: ANY, partial: FIELD):
    """g −= shift everywhere; out = g on the contact set, 0 elsewhere; per row: [0] Σ_c g²."""
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            gk = g[iy, ix] - shift
            g[iy, ix] = gk
            v = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                s0 += gk * gk
                v = gk
            out[iy, ix] = v
        partial[iy, 0] = s0


@ti.kernel
def update_direction(g: FIELD, p: FIELD, t: FIELD, beta: REAL):
    """t = g + β t on the contact set, 0 elsewhere."""
    for iy in range(t.shape[0]):
        for ix in range(t.shape[1]):
            tk = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                tk = g[iy, ix] + beta * t[iy, ix]
            t[iy, ix] = tk


@ti.kernel
def step_dots_from_padded(padded: ANY, scale: REAL, r: FIELD, t: FIELD, g: FIELD, p: FIELD, partial: FIELD):
    """r = scale · padded (cropped: r = K t); per row, over the contact set: [0] Σ r, [1] Σ r·t, [2] Σ t, [3] Σ g·t."""
    for iy in range(r.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(r.shape[1]):
            rk = scale * padded[iy, ix]
            r[iy, ix] = rk
            if p[iy, ix] > 0.0:
                tk = t[iy, ix]
                s0 += rk
                s1 += rk * tk
                s2 += tk
                s3 += g[iy, ix] * tk
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3


@ti.kernel
def update_pressure(p: FIELD, p_old: FIELD, g: FIELD, t: FIELD, tau: REAL, partial: FIELD):
    """Step, projection and re-entry in one pass.

    p_old = p; on the contact set p = max(p − τ t, 0); where p was 0 and the gap is negative
    (overlap), p = −τ g re-enters the set. Per row: [0] Σ p, [1] overlap count,
    [2] new contact count, [3] count of points clipped to 0.
    """
    for iy in range(p.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(p.shape[1]):
            pk = p[iy, ix]
            p_old[iy, ix] = pk
            new = ti.cast(0.0, REAL)
            if pk > 0.0:
                new = pk - tau * t[iy, ix]
                if new <= 0.0:
                    new = 0.0
                    s3 += 1.0
            elif g[iy, ix] < 0.0:
                new = -tau * g[iy, ix]
                s1 += 1.0
            p[iy, ix] = new
            s0 += new
            if new > 0.0:
                s2 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3


@ti.kernel
def rescale_and_change(
    p: FIELD, p_old: FIELD, scale: REAL, u: FIELD, r: FIELD, tau: REAL, move_u: ti.i32, partial: FIELD
):
    """p *= scale; per row: [0] Σ|p − p_old|, [1] Σ p. With ``move_u`` also u = scale·(u − τ r).

    u = scale·(u − τ r) is the displacement of p = scale·(p − τ t) when no point was clipped
    or re-entered (r = K t), which saves the transform pair of u = K p.
    """
    for iy in range(p.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(p.shape[1]):
            pk = p[iy, ix] * scale
            p[iy, ix] = pk
            s0 += ti.abs(pk - p_old[iy, ix])
            s1 += pk
            if move_u:
                u[iy, ix] = scale * (u[iy, ix] - tau * r[iy, ix])
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def contact_sum_from_padded(padded: ANY, scale: REAL, p: FIELD, z: FIELD, partial: FIELD):
    """z = scale · padded (cropped) everywhere; per row: [0] Σ_c z."""
    for iy in range(z.shape[0]):
        s0 = ti.cast(0.0, REAL)
        for ix in range(z.shape[1]):
            zk = scale * padded[iy, ix]
            z[iy, ix] = zk
            if p[iy, ix] > 0.0:
                s0 += zk
        partial[iy, 0] = s0


@ti.kernel
def center_on_contact(z: FIELD, p: FIELD, shift: REAL, g: FIELD, partial: FIELD):
    """z = z − shift on the contact set, 0 elsewhere; per row: [0] Σ_c z·g (preconditioned norm)."""
    for iy in range(z.shape[0]):
        s0 = ti.cast(0.0, REAL)
        for ix in range(z.shape[1]):
            v = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                v = z[iy, ix] - shift
                s0 += v * g[iy, ix]
            z[iy, ix] = v
        partial[iy, 0] = s0
