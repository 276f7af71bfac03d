"""Element-wise and reduction steps of the Polonsky–Keer constrained conjugate gradient.

Polonsky & Keer, "A numerical method for solving rough contact problems based on the
multi-level multi-summation and conjugate gradient techniques", Wear 231 (1999) 206–219.

Fields are float64 arrays of shape (ny, nx), indexed [iy, ix]. The contact set is {p > 0}.
Reductions are partitioned by rows: the outer loop over rows runs in parallel, each row is
summed serially into ``partial[iy, j]`` (shape (ny, >= 4)), and the caller adds the rows up.
That avoids contended atomics (measured 10–100× slower than ``np.dot`` here) and makes
every sum independent of thread scheduling, so results are bit-for-bit reproducible.

Each launch costs about 20 µs plus about 10 µs per ndarray argument on the CPU (measured with
Taichi 1.7.4), which dominates small grids, and each pass over a large grid is memory-bound;
so the work between two global reductions is fused into one kernel, and the kernels that
consume a convolution read its padded product (``padded``, shape (ny, Lx >= nx), float64 or
float32) and crop and scale it in their own pass. Arrays typed ``ANY`` may be float64 or
float32 (one compiled instance per dtype): the transforms' inputs in the search precision.

``serial`` (compile time, one instance per value): True runs the outer loop on the calling
thread (``ti.loop_config(serialize=True)``), False hands it to Taichi's parallel for. The
results are the same bit for bit: each row's sums are serial either way.
:func:`tcontact.backend.serial_loops_for` decides per grid (serial on the CPU below a size,
where the parallel-for machinery costs more than the loop; never on CUDA).
"""

import taichi as ti

from .precision import REAL

FIELD = ti.types.ndarray(dtype=REAL, ndim=2)
ANY = ti.types.ndarray(ndim=2)


@ti.kernel
def gap_from_padded(padded: ANY, scale: REAL, h: FIELD, p: FIELD, u: FIELD, g: FIELD, offset: REAL, partial: FIELD, serial: ti.template()):
    """u = scale · padded (cropped); g = u + h − offset everywhere; per row: [0] Σ_c g, [1] |c|."""
    ti.loop_config(serialize=serial)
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
def shift_and_norm(g: FIELD, p: FIELD, shift: REAL, partial: FIELD, serial: ti.template()):
    """g −= shift everywhere; per row: [0] Σ_c g² (the CG residual norm G), [1] Σ_c g."""
    ti.loop_config(serialize=serial)
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            gk = g[iy, ix] - shift
            g[iy, ix] = gk
            if p[iy, ix] > 0.0:
                s0 += gk * gk
                s1 += gk
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def shift_norm_mask(g: FIELD, p: FIELD, shift: REAL, out: ANY, partial: FIELD, serial: ti.template()):
    """g −= shift everywhere; out = g on the contact set, 0 elsewhere; per row: [0] Σ_c g², [1] Σ_c g."""
    ti.loop_config(serialize=serial)
    for iy in range(g.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(g.shape[1]):
            gk = g[iy, ix] - shift
            g[iy, ix] = gk
            v = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                s0 += gk * gk
                s1 += gk
                v = gk
            out[iy, ix] = v
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def update_direction(g: FIELD, p: FIELD, t: FIELD, beta: REAL, t_copy: ANY, serial: ti.template()):
    """t = g + β t on the contact set, 0 elsewhere; ``t_copy`` = t in its own precision (the transform's input)."""
    ti.loop_config(serialize=serial)
    for iy in range(t.shape[0]):
        for ix in range(t.shape[1]):
            tk = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                tk = g[iy, ix] + beta * t[iy, ix]
            t[iy, ix] = tk
            t_copy[iy, ix] = tk


@ti.kernel
def contact_sums_from_padded(padded: ANY, scale: REAL, p: FIELD, g: FIELD, partial: FIELD, serial: ti.template()):
    """With z = scale · padded (cropped), per row over the contact set: [0] Σ z, [1] Σ z·g."""
    ti.loop_config(serialize=serial)
    for iy in range(p.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(p.shape[1]):
            if p[iy, ix] > 0.0:
                zk = scale * padded[iy, ix]
                s0 += zk
                s1 += zk * g[iy, ix]
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def direction_from_padded(padded: ANY, scale: REAL, shift: REAL, p: FIELD, t: FIELD, beta: REAL, t_copy: ANY, serial: ti.template()):
    """t = (scale · padded − shift) + β t on the contact set, 0 elsewhere; ``t_copy`` = t in its own precision.

    The preconditioned gap z = P(scale · padded − shift) is never stored: it only enters t.
    """
    ti.loop_config(serialize=serial)
    for iy in range(t.shape[0]):
        for ix in range(t.shape[1]):
            tk = ti.cast(0.0, REAL)
            if p[iy, ix] > 0.0:
                tk = scale * padded[iy, ix] - shift + beta * t[iy, ix]
            t[iy, ix] = tk
            t_copy[iy, ix] = tk


@ti.kernel
def step_dots_from_padded(padded: ANY, scale: REAL, r: FIELD, t: FIELD, g: FIELD, p: FIELD, partial: FIELD, serial: ti.template()):
    """r = scale · padded (cropped: r = K t); per row, over the contact set: [0] Σ r, [1] Σ r·t, [2] Σ t, [3] Σ g·t."""
    ti.loop_config(serialize=serial)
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
def update_pressure(p: FIELD, p_old: FIELD, g: FIELD, t: FIELD, tau: REAL, delta: ANY, partial: FIELD, serial: ti.template()):
    """Step, projection and re-entry in one pass.

    p_old = p; on the contact set p = max(p − τ t, 0); where p was 0 and the gap is negative
    (overlap), p = −τ g re-enters the set. ``delta`` = p − (p_old − τ t), the departure from
    the plain step (nonzero only where a point was clipped or re-entered; t is 0 off the set).
    Per row: [0] Σ p, [1] overlap count, [2] new contact count, [3] count of points clipped to 0.
    """
    ti.loop_config(serialize=serial)
    for iy in range(p.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(p.shape[1]):
            pk = p[iy, ix]
            p_old[iy, ix] = pk
            new = ti.cast(0.0, REAL)
            d = ti.cast(0.0, REAL)
            if pk > 0.0:
                new = pk - tau * t[iy, ix]
                if new <= 0.0:
                    d = -new
                    new = 0.0
                    s3 += 1.0
            elif g[iy, ix] < 0.0:
                new = -tau * g[iy, ix]
                d = new
                s1 += 1.0
            p[iy, ix] = new
            delta[iy, ix] = d
            s0 += new
            if new > 0.0:
                s2 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3


@ti.kernel
def rescale_and_change(
    p: FIELD, p_old: FIELD, scale: REAL, u: FIELD, r: FIELD, tau: REAL, move_u: ti.i32,
    correction: ANY, weight: REAL, h: FIELD, g: FIELD, offset: REAL, partial: FIELD,
    serial: ti.template(),
):
    """p *= scale; per row: [0] Σ|p − p_old|, [1] Σ p. With ``move_u`` also the new displacement and gap.

    move_u = 1: u = scale·(u − τ r), the displacement of p = scale·(p − τ t) (r = K t);
    move_u = 2: u = scale·(u − τ r + weight · correction), where ``correction`` (ny', nx' >= (ny, nx),
    e.g. a padded product) holds K δ / weight for the departure δ of the clipped and re-entered
    points (see ``update_pressure``). Either saves the transform pair of u = K p. With move_u > 0
    also g = u + h − offset everywhere and per row [2] Σ_c g, [3] |c| over the new contact set
    (as ``gap_from_padded``); with move_u = 0 columns [2] and [3] are 0 and ``correction`` is unread.
    """
    ti.loop_config(serialize=serial)
    for iy in range(p.shape[0]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(p.shape[1]):
            pk = p[iy, ix] * scale
            p[iy, ix] = pk
            s0 += ti.abs(pk - p_old[iy, ix])
            s1 += pk
            if move_u > 0:
                uk = u[iy, ix] - tau * r[iy, ix]
                if move_u == 2:
                    uk += weight * correction[iy, ix]
                uk *= scale
                u[iy, ix] = uk
                gk = uk + h[iy, ix] - offset
                g[iy, ix] = gk
                if pk > 0.0:
                    s2 += gk
                    s3 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3
