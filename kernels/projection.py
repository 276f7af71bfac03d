"""Element-wise and reduction steps of the Polonsky–Keer constrained conjugate gradient.

Polonsky & Keer, "A numerical method for solving rough contact problems based on the
multi-level multi-summation and conjugate gradient techniques", Wear 231 (1999) 206–219.

The solver's float64 fields live in one stacked array ``fields`` of shape (N_FIELDS, ny, nx),
indexed [slot, iy, ix], with the slots below (module-level ints, compile-time constants in the
kernels); ``fields[slot]`` is a C-contiguous (ny, nx) view that numpy and the transforms use
directly. One stacked argument instead of one per field: on the CPU each ndarray argument
costs about 7.5 µs of Taichi's Python-side launch work, a scalar about 1.8 µs, the launch itself
about 20 µs (Taichi 1.7.4, 25×43 cells, benchmarks/bench_launch.py), which dominates small grids.
The contact set is {p > 0}.

Reductions are partitioned by rows: the outer loop over rows runs in parallel, each row is
summed serially into ``partial[iy, j]`` (shape (ny, >= 4)), and the caller adds the rows up.
That avoids contended atomics (measured 10–100× slower than ``np.dot`` here) and makes
every sum independent of thread scheduling, so results are bit-for-bit reproducible.

Each pass over a large grid is memory-bound, so the work between two global reductions is
fused into one kernel, and the kernels that consume a convolution read its padded product
(``padded``, shape (ny, Lx >= nx), float64 or float32) and crop and scale it in their own
pass. Arrays typed ``ANY`` may be float64 or float32 (one compiled instance per dtype): the
transforms' inputs in the search precision, which cannot share the float64 stack.

``serial`` (compile time, one instance per value): True runs the outer loop on the calling
thread (``ti.loop_config(serialize=True)``), False hands it to Taichi's parallel for. The
results are the same bit for bit: each row's sums are serial either way.
:func:`tcontact.backend.serial_loops_for` decides per grid (serial on the CPU below a size,
where the parallel-for machinery costs more than the loop; never on CUDA).
"""

import taichi as ti

from .precision import REAL

#: Slots of ``fields`` (N_FIELDS, ny, nx): pressure p [Pa] (> 0 on the contact set).
P = 0
#: p before the latest step [Pa] (the change Σ|p − p_old| of the stopping test).
P_OLD = 1
#: The undeformed gap h [m] (input; never written).
UNDEFORMED_GAP = 2
#: Surface displacement u = K p [m].
DISPLACEMENT = 3
#: The deformed gap g = u + h − offset [m], shifted to zero mean on the contact set under load control.
GAP = 4
#: Conjugate search direction t (in the units of p, Pa).
DIRECTION = 5
#: Response of the direction r = K t [m].
K_DIRECTION = 6
#: Number of slots: the first axis of ``fields``.
N_FIELDS = 7

FIELDS = ti.types.ndarray(dtype=REAL, ndim=3)
PARTIAL = ti.types.ndarray(dtype=REAL, ndim=2)
FIELD = ti.types.ndarray(dtype=REAL, ndim=2)
ANY = ti.types.ndarray(ndim=2)


@ti.kernel
def gap_from_padded(padded: ANY, scale: REAL, fields: FIELDS, offset: REAL, partial: PARTIAL, serial: ti.template()):
    """DISPLACEMENT u = scale · padded (cropped); GAP g = u + h − offset everywhere; per row: [0] Σ_c g, [1] |c|."""
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            uk = scale * padded[iy, ix]
            fields[DISPLACEMENT, iy, ix] = uk
            gk = uk + fields[UNDEFORMED_GAP, iy, ix] - offset
            fields[GAP, iy, ix] = gk
            if fields[P, iy, ix] > 0.0:
                s0 += gk
                s1 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def shift_and_norm(fields: FIELDS, shift: REAL, partial: PARTIAL, serial: ti.template()):
    """GAP g −= shift everywhere; per row: [0] Σ_c g² (the CG residual norm G), [1] Σ_c g."""
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            gk = fields[GAP, iy, ix] - shift
            fields[GAP, iy, ix] = gk
            if fields[P, iy, ix] > 0.0:
                s0 += gk * gk
                s1 += gk
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def shift_norm_mask(fields: FIELDS, shift: REAL, out: ANY, partial: PARTIAL, serial: ti.template()):
    """GAP g −= shift everywhere; out = g on the contact set, 0 elsewhere; per row: [0] Σ_c g², [1] Σ_c g."""
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            gk = fields[GAP, iy, ix] - shift
            fields[GAP, iy, ix] = gk
            v = ti.cast(0.0, REAL)
            if fields[P, iy, ix] > 0.0:
                s0 += gk * gk
                s1 += gk
                v = gk
            out[iy, ix] = v
        partial[iy, 0] = s0
        partial[iy, 1] = s1


@ti.kernel
def update_direction(fields: FIELDS, beta: REAL, t_copy: ANY, serial: ti.template()):
    """DIRECTION t = g + β t on the contact set, 0 elsewhere; ``t_copy`` = t in its own precision (the transform's input)."""
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        for ix in range(fields.shape[2]):
            tk = ti.cast(0.0, REAL)
            if fields[P, iy, ix] > 0.0:
                tk = fields[GAP, iy, ix] + beta * fields[DIRECTION, iy, ix]
            fields[DIRECTION, iy, ix] = tk
            t_copy[iy, ix] = tk


@ti.kernel
def contact_sums_from_padded(padded: ANY, scale: REAL, p: FIELD, g: FIELD, partial: PARTIAL, serial: ti.template()):
    """With z = scale · padded (cropped), per row over the contact set: [0] Σ z, [1] Σ z·g.

    ``p`` and ``g`` are the (ny, nx) views ``fields[P]`` and ``fields[GAP]``, not the stack: this
    loop only reads, and reading both from one stacked array lets LLVM vectorize the masked sums
    under Taichi's fast math, which reorders them (measured: the rows' sums 1 ulp apart, the
    solution of the fft32 iteration then 1e-10 p_max away from the sequential order's).
    """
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
def direction_from_padded(padded: ANY, scale: REAL, shift: REAL, fields: FIELDS, beta: REAL, t_copy: ANY,
                          serial: ti.template()):
    """DIRECTION t = (scale · padded − shift) + β t on the contact set, 0 elsewhere; ``t_copy`` = t in its own precision.

    The preconditioned gap z = P(scale · padded − shift) is never stored: it only enters t.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        for ix in range(fields.shape[2]):
            tk = ti.cast(0.0, REAL)
            if fields[P, iy, ix] > 0.0:
                tk = scale * padded[iy, ix] - shift + beta * fields[DIRECTION, iy, ix]
            fields[DIRECTION, iy, ix] = tk
            t_copy[iy, ix] = tk


@ti.kernel
def step_dots_from_padded(padded: ANY, scale: REAL, fields: FIELDS, partial: PARTIAL, serial: ti.template()):
    """K_DIRECTION r = scale · padded (cropped: r = K t); per row, over the contact set: [0] Σ r, [1] Σ r·t, [2] Σ t, [3] Σ g·t."""
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            rk = scale * padded[iy, ix]
            fields[K_DIRECTION, iy, ix] = rk
            if fields[P, iy, ix] > 0.0:
                tk = fields[DIRECTION, iy, ix]
                s0 += rk
                s1 += rk * tk
                s2 += tk
                s3 += fields[GAP, iy, ix] * tk
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3


@ti.kernel
def update_pressure(fields: FIELDS, tau: REAL, delta: ANY, partial: PARTIAL, serial: ti.template()):
    """Step, projection and re-entry in one pass.

    P_OLD = p; on the contact set p = max(p − τ t, 0); where p was 0 and the gap is negative
    (overlap), p = −τ g re-enters the set. ``delta`` = p − (p_old − τ t), the departure from
    the plain step (nonzero only where a point was clipped or re-entered; t is 0 off the set).
    Per row: [0] Σ p, [1] overlap count, [2] new contact count, [3] count of points clipped to 0.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            pk = fields[P, iy, ix]
            fields[P_OLD, iy, ix] = pk
            new = ti.cast(0.0, REAL)
            d = ti.cast(0.0, REAL)
            if pk > 0.0:
                new = pk - tau * fields[DIRECTION, iy, ix]
                if new <= 0.0:
                    d = -new
                    new = 0.0
                    s3 += 1.0
            elif fields[GAP, iy, ix] < 0.0:
                new = -tau * fields[GAP, iy, ix]
                d = new
                s1 += 1.0
            fields[P, iy, ix] = new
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
    fields: FIELDS, scale: REAL, tau: REAL, move_u: ti.i32, correction: ANY, weight: REAL, offset: REAL,
    partial: PARTIAL, serial: ti.template(),
):
    """p *= scale; per row: [0] Σ|p − p_old|, [1] Σ p. With ``move_u`` also the new DISPLACEMENT and GAP.

    move_u = 1: u = scale·(u − τ r), the displacement of p = scale·(p − τ t) (r = K t, slot
    K_DIRECTION); move_u = 2: u = scale·(u − τ r + weight · correction), where ``correction``
    (ny', nx' >= (ny, nx), e.g. a padded product) holds K δ / weight for the departure δ of the
    clipped and re-entered points (see ``update_pressure``). Either saves the transform pair of
    u = K p. With move_u > 0 also g = u + h − offset everywhere and per row [2] Σ_c g, [3] |c|
    over the new contact set (as ``gap_from_padded``); with move_u = 0 columns [2] and [3] are 0
    and neither u, g nor ``correction`` is read.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        s0 = ti.cast(0.0, REAL)
        s1 = ti.cast(0.0, REAL)
        s2 = ti.cast(0.0, REAL)
        s3 = ti.cast(0.0, REAL)
        for ix in range(fields.shape[2]):
            pk = fields[P, iy, ix] * scale
            fields[P, iy, ix] = pk
            s0 += ti.abs(pk - fields[P_OLD, iy, ix])
            s1 += pk
            if move_u > 0:
                uk = fields[DISPLACEMENT, iy, ix] - tau * fields[K_DIRECTION, iy, ix]
                if move_u == 2:
                    uk += weight * correction[iy, ix]
                uk *= scale
                fields[DISPLACEMENT, iy, ix] = uk
                gk = uk + fields[UNDEFORMED_GAP, iy, ix] - offset
                fields[GAP, iy, ix] = gk
                if pk > 0.0:
                    s2 += gk
                    s3 += 1.0
        partial[iy, 0] = s0
        partial[iy, 1] = s1
        partial[iy, 2] = s2
        partial[iy, 3] = s3
