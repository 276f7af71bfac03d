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
summed serially into ``sums[iy, j]`` (``sums`` of shape (ny + 1, N_SCALARS); j < 4), and a
single-iteration serial loop of the same kernel adds the rows up in row order into the
scalars row ``sums[ny]`` (columns named below) and derives from them the scalars the next
loop uses (the shift of the gap, β, τ). Top-level loops of one kernel run one after another
(Taichi offloads each as its own task, with a barrier between them), so one launch can
reduce and then use the result; the caller reads the few scalars it needs from the last row.
That avoids contended atomics (measured 10–100× slower than ``np.dot`` here) and makes
every sum independent of thread scheduling, so results are bit-for-bit reproducible. One
iteration of the solver is 3 launches (``direction_from_padded`` or ``update_direction``,
``step_and_project``, ``rescale_and_mask``), 4 where u = K p is transformed afresh
(``gap_mask_from_padded``): a launch costs more than a pass over a small grid. The price is
paid once per process: a kernel instance (one per loop mode and search precision) loaded from
Taichi's offline cache is still compiled by LLVM in each process, in a time that grows with its
loops (measured), so the fused kernels take longer to load than the single-pass ones did (one thread: the
instances of a small solve 0.21–0.26 s of CPU against 0.14–0.18 s, all four 0.81–0.87 s
against 0.46–0.52 s; benchmarks/RESULTS.md). Folding the rescale into
``step_and_project`` as well (2 launches an iteration without departures) was measured 5 %
faster per small solve and dropped: its kernel took ~40 ms more to load per instance. The scalar
formulas in the kernels are compiled with Taichi's fast math (FMA contraction), so they may
differ from the same formula in Python in the last bit.

Each pass over a large grid is memory-bound, so the work between two global reductions is
fused into one pass, and the kernels that consume a convolution read its padded product
(``padded``, shape (ny, Lx >= nx), float64 or float32) and crop and scale it in their own
pass. Arrays typed ``ANY`` may be float64 or float32 (one compiled instance per dtype): the
transforms' inputs in the search precision, which cannot share the float64 stack.

``serial`` (compile time, one instance per value): True runs the loops over rows on the calling
thread (``ti.loop_config(serialize=True)``), False hands them to Taichi's parallel for (the
single-iteration loops that add the rows up are serial in both). The results are the same bit
for bit: each row's sums are serial either way.
:func:`tcontact.backend.serial_loops_for` decides per grid (serial on the CPU below a size,
where the parallel-for machinery costs more than the loop; never on CUDA).
"""

import taichi as ti

from .launch import KernelLauncher
from .precision import REAL

#: Slots of ``fields`` (N_FIELDS, ny, nx): pressure p [Pa] (> 0 on the contact set).
P = 0
#: The undeformed gap h [m] (input; never written).
UNDEFORMED_GAP = 1
#: Surface displacement u = K p [m].
DISPLACEMENT = 2
#: The deformed gap u + h − offset [m] before its shift: every kernel reads g = this − SHIFT (the
#: scalar; zero mean on the contact set under load control, SHIFT = 0 otherwise), so the shift
#: is never written back (one pass writes a field less).
GAP = 3
#: Number of slots: the first axis of ``fields``. Neither the previous pressure nor r = K t is
#: stored: ``rescale_and_mask`` recomputes the stepped pressure from p, t and g (which the step
#: leaves as they were) and reads K t from its padded product, two fields fewer to write and
#: 16 B per cell less memory. The conjugate search direction t (in the units of p, Pa) is an
#: array of its own, ``direction`` (ny, nx), in the precision of the search transforms: it is
#: the input of the transform K t, and p and u both move along that same t (p − τ t, u − τ K t).
N_FIELDS = 4

#: Columns of the scalars row, the last row of ``sums`` (shape (ny + 1, N_SCALARS)): the
#: solver's scalars, reduced from the rows' partial sums and used inside the kernels that
#: compute them. Inputs set once by the caller: LOAD_CONTROL (1 under load control, else 0),
#: LOAD, CELL_AREA, G_OLD (1 at the start) and CONJUGATE (0 at the start); every other column
#: is an output (TOTALS: scratch).
#: |c|, the contact cells (p > 0), and Σ_c g before the shift (``gap_mask_from_padded``, ``rescale_and_mask``).
N_CONTACT = 0
RAW_SUM_G = 1
#: The shift removed from g: Σ_c g / |c| under load control, else 0 [m].
SHIFT = 2
#: Σ_c g² and Σ_c g after the shift (the plain CG residual norm; Σ_c g: 0 up to round-off under load control).
GAP_NORM = 3
SUM_G = 4
#: 1 under load control, else 0 (input).
LOAD_CONTROL = 5
#: The residual norm of this direction (Σ_c z·g with the preconditioner, Σ_c g² without) and the previous one's.
G_NORM = 6
G_OLD = 7
#: 1 when the previous step re-entered no point, so that β = G_NORM / G_OLD is used; else β = 0.
CONJUGATE = 8
#: The mean of the preconditioned gap on the contact set (load control), and β.
Z_SHIFT = 9
BETA = 10
#: The step's denominator t·Kt (less its contact-set mean under load control) and τ = g·t / denominator
#: (0 and no step where the denominator is not > 0).
DENOMINATOR = 11
TAU = 12
#: Of the step: Σ p, overlap (re-entered) count, new contact count, clipped count.
SUM_P = 13
N_OVERLAP = 14
N_ACTIVE = 15
N_CLIPPED = 16
#: Of the rescale: Σ|p − p_old| and Σ p.
CHANGE = 17
TOTAL = 18
#: Inputs under load control: the load [N] and the cell area [m²].
LOAD = 19
CELL_AREA = 20
#: The factor of the rescale: LOAD / (SUM_P · CELL_AREA) under load control, else 1.
SCALE = 21
#: Scratch: the totals of the latest ``add_rows`` (4 columns, TOTALS … TOTALS + 3).
TOTALS = 22
#: Number of scalar columns: the second axis of ``sums`` (>= the 4 columns of the row sums).
N_SCALARS = 26

FIELDS = ti.types.ndarray(dtype=REAL, ndim=3)
SUMS = ti.types.ndarray(dtype=REAL, ndim=2)
ANY = ti.types.ndarray(ndim=2)


@ti.func
def add_rows(sums: ti.template(), count: ti.template()):
    """Scratch TOTALS + j = Σ over the rows of ``sums`` (all but its last, the scalars row) of column j, j < ``count``.

    Each total is added up in row order, in place in the scalars row: LLVM compiles that loop
    about 3× faster than one with the totals in local variables (~4 ms against ~11 ms each time
    a process loads a kernel instance from Taichi's offline cache, measured), for the same bits.
    """
    ny = sums.shape[0] - 1
    for j in ti.static(range(count)):
        sums[ny, TOTALS + j] = 0.0
    for iy in range(ny):
        for j in ti.static(range(count)):
            sums[ny, TOTALS + j] += sums[iy, j]


@ti.func
def gap_row(padded: ti.template(), scale: REAL, fields: ti.template(), offset: REAL, sums: ti.template(), iy):
    """Row iy: DISPLACEMENT u = scale · padded (cropped); GAP g = u + h − offset; sums[iy]: [0] Σ_c g, [1] |c|."""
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
    sums[iy, 0] = s0
    sums[iy, 1] = s1


@ti.func
def gap_shift(sums: ti.template(), first: ti.template()):
    """RAW_SUM_G = Σ_c g and N_CONTACT = |c| from the scratch TOTALS + first, + first + 1 (``add_rows``); SHIFT.

    SHIFT = Σ_c g / |c| under load control, else 0.
    """
    ny = sums.shape[0] - 1
    raw = sums[ny, TOTALS + first]
    n = sums[ny, TOTALS + first + 1]
    sums[ny, RAW_SUM_G] = raw
    sums[ny, N_CONTACT] = n
    shift = ti.cast(0.0, REAL)
    if sums[ny, LOAD_CONTROL] > 0.0 and n > 0.0:
        shift = raw / n
    sums[ny, SHIFT] = shift


@ti.func
def mask_row(fields: ti.template(), out: ti.template(), sums: ti.template(), iy):
    """Row iy, g = GAP − SHIFT: out = g on the contact set, 0 elsewhere; sums[iy]: [0] Σ_c g², [1] Σ_c g."""
    shift = sums[sums.shape[0] - 1, SHIFT]
    s0 = ti.cast(0.0, REAL)
    s1 = ti.cast(0.0, REAL)
    for ix in range(fields.shape[2]):
        gk = fields[GAP, iy, ix] - shift
        v = ti.cast(0.0, REAL)
        if fields[P, iy, ix] > 0.0:
            s0 += gk * gk
            s1 += gk
            v = gk
        out[iy, ix] = v
    sums[iy, 0] = s0
    sums[iy, 1] = s1


@ti.func
def mask_norms(sums: ti.template()):
    """The scalars GAP_NORM (Σ_c g²) and SUM_G (Σ_c g) from the rows of ``mask_row``."""
    ny = sums.shape[0] - 1
    add_rows(sums, 2)
    sums[ny, GAP_NORM] = sums[ny, TOTALS + 0]
    sums[ny, SUM_G] = sums[ny, TOTALS + 1]


@ti.kernel
def gap_mask_from_padded(padded: ANY, scale: REAL, fields: FIELDS, offset: REAL, out: ANY, sums: SUMS,
                         serial: ti.template()):
    """u = K p and the gap u + h − offset from the padded product, its SHIFT, and the shifted gap's masked copy ``out``.

    DISPLACEMENT u = scale · padded (cropped), GAP = u + h − offset; scalars N_CONTACT,
    RAW_SUM_G, SHIFT (the contact-set mean of the gap under load control, else 0); then, with
    g = GAP − SHIFT, ``out`` = g on the contact set and 0 elsewhere (the preconditioner's
    input), scalars GAP_NORM, SUM_G.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        gap_row(padded, scale, fields, offset, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        add_rows(sums, 2)
        gap_shift(sums, 0)
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        mask_row(fields, out, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        mask_norms(sums)


@ti.func
def conjugate_beta(sums: ti.template(), g_norm: REAL):
    """G_NORM = g_norm; BETA = g_norm / G_OLD where CONJUGATE, else 0; then G_OLD = g_norm."""
    ny = sums.shape[0] - 1
    beta = ti.cast(0.0, REAL)
    if sums[ny, CONJUGATE] > 0.0:
        beta = g_norm / sums[ny, G_OLD]
    sums[ny, BETA] = beta
    sums[ny, G_NORM] = g_norm
    sums[ny, G_OLD] = g_norm


@ti.kernel
def update_direction(fields: FIELDS, direction: ANY, sums: SUMS, serial: ti.template()):
    """Without preconditioner: G_NORM = GAP_NORM, β (``conjugate_beta``); ``direction`` t = g + β t on the contact set, 0 elsewhere."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        conjugate_beta(sums, sums[sums.shape[0] - 1, GAP_NORM])
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        beta = sums[sums.shape[0] - 1, BETA]
        shift = sums[sums.shape[0] - 1, SHIFT]
        for ix in range(fields.shape[2]):
            tk = ti.cast(0.0, REAL)
            if fields[P, iy, ix] > 0.0:
                tk = (fields[GAP, iy, ix] - shift) + beta * direction[iy, ix]
            direction[iy, ix] = tk


@ti.func
def z_sums_row(padded: ti.template(), scale: REAL, fields: ti.template(), sums: ti.template(), iy):
    """Row iy, z = scale · padded (cropped), over the contact set: sums[iy]: [0] Σ z, [1] Σ z·g."""
    shift = sums[sums.shape[0] - 1, SHIFT]
    s0 = ti.cast(0.0, REAL)
    s1 = ti.cast(0.0, REAL)
    for ix in range(fields.shape[2]):
        if fields[P, iy, ix] > 0.0:
            zk = scale * padded[iy, ix]
            s0 += zk
            s1 += zk * (fields[GAP, iy, ix] - shift)
    sums[iy, 0] = s0
    sums[iy, 1] = s1


@ti.func
def preconditioned_beta(sums: ti.template()):
    """Z_SHIFT = Σ_c z / |c| (load control, else 0), G_NORM = Σ_c z·g − Z_SHIFT · SUM_G, then β (``conjugate_beta``)."""
    ny = sums.shape[0] - 1
    add_rows(sums, 2)
    sum_z = sums[ny, TOTALS + 0]
    sum_zg = sums[ny, TOTALS + 1]
    z_shift = ti.cast(0.0, REAL)
    if sums[ny, LOAD_CONTROL] > 0.0:
        z_shift = sum_z / sums[ny, N_CONTACT]
    sums[ny, Z_SHIFT] = z_shift
    conjugate_beta(sums, sum_zg - z_shift * sums[ny, SUM_G])


@ti.kernel
def direction_from_padded(padded: ANY, scale: REAL, fields: FIELDS, direction: ANY, sums: SUMS,
                          serial: ti.template()):
    """With the preconditioner: ``direction`` t = z + β t on the contact set, 0 elsewhere, z = P(scale · padded − Z_SHIFT).

    ``padded`` holds C⁻¹ of the masked gap (the preconditioner, on its circulant grid: rows of
    length Mx >= nx); the sums of z and z·g over the contact set give Z_SHIFT, G_NORM = Σ_c z·g
    (z with its mean removed) and β (``preconditioned_beta``) before t is updated. The
    preconditioned gap z is never stored.
    Under Taichi's fast math LLVM may vectorize the masked sums of a row (and contract z·g into
    FMAs), which changes their last bits against a sequential sum: the same for every thread
    count and loop mode, since each row is still summed by one thread in one compiled order.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        z_sums_row(padded, scale, fields, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        preconditioned_beta(sums)
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        shift = sums[sums.shape[0] - 1, Z_SHIFT]
        beta = sums[sums.shape[0] - 1, BETA]
        for ix in range(fields.shape[2]):
            tk = ti.cast(0.0, REAL)
            if fields[P, iy, ix] > 0.0:
                tk = scale * padded[iy, ix] - shift + beta * direction[iy, ix]
            direction[iy, ix] = tk


@ti.func
def step_dots_row(padded: ti.template(), scale: REAL, fields: ti.template(), direction: ti.template(),
                  sums: ti.template(), iy):
    """Row iy, r = K t = scale · padded (cropped), over the contact set: [0] Σ r, [1] Σ r·t, [2] Σ t, [3] Σ g·t."""
    shift = sums[sums.shape[0] - 1, SHIFT]
    s0 = ti.cast(0.0, REAL)
    s1 = ti.cast(0.0, REAL)
    s2 = ti.cast(0.0, REAL)
    s3 = ti.cast(0.0, REAL)
    for ix in range(fields.shape[2]):
        if fields[P, iy, ix] > 0.0:
            rk = scale * padded[iy, ix]
            tk = ti.cast(direction[iy, ix], REAL)
            s0 += rk
            s1 += rk * tk
            s2 += tk
            s3 += (fields[GAP, iy, ix] - shift) * tk
    sums[iy, 0] = s0
    sums[iy, 1] = s1
    sums[iy, 2] = s2
    sums[iy, 3] = s3


@ti.func
def step_length(sums: ti.template()):
    """DENOMINATOR = Σ r·t − (Σ r / |c|) Σ t (load control; else Σ r·t) and TAU = Σ g·t / DENOMINATOR (0 if not > 0)."""
    ny = sums.shape[0] - 1
    add_rows(sums, 4)
    sum_r = sums[ny, TOTALS + 0]
    sum_rt = sums[ny, TOTALS + 1]
    sum_t = sums[ny, TOTALS + 2]
    sum_gt = sums[ny, TOTALS + 3]
    denominator = sum_rt
    if sums[ny, LOAD_CONTROL] > 0.0:
        denominator = sum_rt - (sum_r / sums[ny, N_CONTACT]) * sum_t
    tau = ti.cast(0.0, REAL)
    if denominator > 0.0:
        tau = sum_gt / denominator
    sums[ny, DENOMINATOR] = denominator
    sums[ny, TAU] = tau


@ti.func
def stepped_pressure(pk: REAL, tk: REAL, gk: REAL, tau: REAL) -> REAL:
    """One point's pressure after the step, projection and re-entry (see ``step_and_project``).

    ``step_and_project`` and ``rescale_and_mask`` both evaluate it on the same p, t, g and τ,
    so the pressure the step's sums describe is the one the rescale stores.
    """
    new = ti.cast(0.0, REAL)
    if pk > 0.0:
        new = pk - tau * tk
        if new <= 0.0:
            new = 0.0
    elif gk < 0.0:
        new = -tau * gk
    return new


@ti.func
def step_row(fields: ti.template(), direction: ti.template(), tau: REAL, delta: ti.template(), sums: ti.template(),
             iy):
    """Row iy of the step (see ``step_and_project``): δ, and sums[iy]: [0] Σ p_new, [1] overlaps, [2] |c_new|, [3] clipped."""
    shift = sums[sums.shape[0] - 1, SHIFT]
    s0 = ti.cast(0.0, REAL)
    s1 = ti.cast(0.0, REAL)
    s2 = ti.cast(0.0, REAL)
    s3 = ti.cast(0.0, REAL)
    for ix in range(fields.shape[2]):
        pk = fields[P, iy, ix]
        tk = ti.cast(direction[iy, ix], REAL)
        gk = fields[GAP, iy, ix] - shift
        new = stepped_pressure(pk, tk, gk, tau)
        d = ti.cast(0.0, REAL)
        if pk > 0.0:
            if new <= 0.0:
                d = tau * tk - pk  # clipped: new = 0 departs from p − τ t by −(p − τ t)
                s3 += 1.0
        elif gk < 0.0:
            d = new  # re-entered where p = 0 (and t = 0)
            s1 += 1.0
        delta[iy, ix] = d
        s0 += new
        if new > 0.0:
            s2 += 1.0
    sums[iy, 0] = s0
    sums[iy, 1] = s1
    sums[iy, 2] = s2
    sums[iy, 3] = s3


@ti.func
def rescale_row(fields: ti.template(), direction: ti.template(), scale: REAL, tau: REAL, move_u: ti.i32,
                k_direction: ti.template(),
                k_scale: REAL, correction: ti.template(), weight: REAL, offset: REAL, sums: ti.template(), iy):
    """Row iy of ``rescale_and_mask``'s first pass; sums[iy]: [0] Σ|p − p_old|, [1] Σ p, [2] Σ_c g, [3] |c| (0, 0 with move_u = 0).

    p_old is the pressure the row holds on entry; the stepped pressure is recomputed from it
    and the row's t and g = GAP − SHIFT (``stepped_pressure``) before GAP is overwritten (unshifted:
    the SHIFT of the new gap follows this pass).
    """
    shift = sums[sums.shape[0] - 1, SHIFT]
    s0 = ti.cast(0.0, REAL)
    s1 = ti.cast(0.0, REAL)
    s2 = ti.cast(0.0, REAL)
    s3 = ti.cast(0.0, REAL)
    for ix in range(fields.shape[2]):
        old = fields[P, iy, ix]
        pk = stepped_pressure(old, ti.cast(direction[iy, ix], REAL), fields[GAP, iy, ix] - shift, tau) * scale
        fields[P, iy, ix] = pk
        s0 += ti.abs(pk - old)
        s1 += pk
        if move_u > 0:
            rk = k_scale * k_direction[iy, ix]
            uk = fields[DISPLACEMENT, iy, ix] - tau * rk
            if move_u == 2:
                uk += weight * correction[iy, ix]
            uk *= scale
            fields[DISPLACEMENT, iy, ix] = uk
            gk = uk + fields[UNDEFORMED_GAP, iy, ix] - offset
            fields[GAP, iy, ix] = gk
            if pk > 0.0:
                s2 += gk
                s3 += 1.0
    sums[iy, 0] = s0
    sums[iy, 1] = s1
    sums[iy, 2] = s2
    sums[iy, 3] = s3


@ti.func
def change_and_shift(sums: ti.template(), move_u: ti.i32):
    """CHANGE, TOTAL from the rows' [0], [1]; with move_u > 0 also N_CONTACT, RAW_SUM_G and SHIFT from [2], [3]."""
    ny = sums.shape[0] - 1
    add_rows(sums, 4)
    sums[ny, CHANGE] = sums[ny, TOTALS + 0]
    sums[ny, TOTAL] = sums[ny, TOTALS + 1]
    if move_u > 0:
        gap_shift(sums, 2)


@ti.func
def step_counts(sums: ti.template()):
    """SUM_P, N_OVERLAP, N_ACTIVE, N_CLIPPED from the rows of ``step_row``; CONJUGATE = (no overlap); SCALE."""
    ny = sums.shape[0] - 1
    add_rows(sums, 4)
    for j in ti.static(range(4)):
        sums[ny, SUM_P + j] = sums[ny, TOTALS + j]
    sums[ny, CONJUGATE] = ti.select(sums[ny, N_OVERLAP] == 0.0, 1.0, 0.0)
    sum_p = sums[ny, SUM_P]
    scale = ti.cast(1.0, REAL)
    if sums[ny, LOAD_CONTROL] > 0.0 and sum_p > 0.0:
        scale = sums[ny, LOAD] / (sum_p * sums[ny, CELL_AREA])
    sums[ny, SCALE] = scale


@ti.kernel
def step_and_project(padded: ANY, scale: REAL, fields: FIELDS, direction: ANY, delta: ANY, sums: SUMS,
                     serial: ti.template()):
    """The step length τ from r = K t (the padded product), then the step, projection and re-entry of p, in one launch.

    r = scale · padded (cropped); DENOMINATOR and TAU (``step_length``); if the denominator is
    > 0 (else nothing more is written) the stepped pressure (``stepped_pressure``): on the
    contact set p_new = max(p − τ t, 0); where p is 0 and the gap is negative (overlap),
    p_new = −τ g re-enters the set. The fields are not written: ``rescale_and_mask`` stores
    p_new, scaled. ``delta`` = p_new − (p − τ t), the departure from the plain step (nonzero
    only where a point was clipped or re-entered; t is 0 off the set). Scalars SUM_P (Σ p_new),
    N_OVERLAP, N_ACTIVE, N_CLIPPED, CONJUGATE and SCALE, the factor of the rescale (``step_counts``).
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        step_dots_row(padded, scale, fields, direction, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        step_length(sums)
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        ny = sums.shape[0] - 1
        if sums[ny, DENOMINATOR] > 0.0:
            step_row(fields, direction, sums[ny, TAU], delta, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        if sums[sums.shape[0] - 1, DENOMINATOR] > 0.0:
            step_counts(sums)


@ti.kernel
def rescale_and_mask(
    fields: FIELDS, direction: ANY, move_u: ti.i32, k_direction: ANY, k_scale: REAL, correction: ANY, weight: REAL,
    offset: REAL, out: ANY, sums: SUMS, serial: ti.template(),
):
    """p = SCALE · p_new, the step's pressure; scalars CHANGE = Σ|p − p_old|, TOTAL = Σ p. With ``move_u`` also the new u and gap, its shift and masked copy.

    p_new is ``stepped_pressure`` of the fields' p (= p_old), t and g with τ the scalar TAU,
    as ``step_and_project`` (whose sums gave SCALE) computed it. move_u = 1: u = scale·(u − τ r),
    the displacement of p = scale·(p − τ t), with r = K t = ``k_scale`` · ``k_direction``
    (cropped: the padded product ``step_and_project`` read); move_u = 2:
    u = scale·(u − τ r + weight · correction), where ``correction`` (ny', nx' >= (ny, nx), e.g.
    a padded product) holds K δ / weight for the departure δ of the clipped and re-entered
    points (see ``step_and_project``). Either saves the transform pair of u = K p. With
    move_u > 0 then, as ``gap_mask_from_padded`` does: GAP = u + h − offset, the scalars
    N_CONTACT, RAW_SUM_G and SHIFT over the new contact set, ``out`` = GAP − SHIFT masked to
    the contact set, GAP_NORM, SUM_G. With move_u = 0 neither u, g, ``out``, ``k_direction``
    nor ``correction`` is touched and those scalars keep their values.
    """
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        ny = sums.shape[0] - 1
        rescale_row(fields, direction, sums[ny, SCALE], sums[ny, TAU], move_u, k_direction, k_scale, correction,
                    weight, offset, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        change_and_shift(sums, move_u)
    ti.loop_config(serialize=serial)
    for iy in range(fields.shape[1]):
        if move_u > 0:
            mask_row(fields, out, sums, iy)
    ti.loop_config(serialize=True)
    for _ in range(1):
        if move_u > 0:
            mask_norms(sums)


def check_solver_arrays(fields, work, direction, sums) -> tuple[int, int]:
    """(ny, nx) of the solver's arrays, or ValueError where the kernels would index past them.

    ``fields`` (N_FIELDS, ny, nx), ``work`` and ``direction`` (ny, nx) (float64 or float32),
    ``sums`` (ny + 1, N_SCALARS).
    """
    if fields.ndim != 3 or fields.shape[0] != N_FIELDS:
        raise ValueError(f"fields must have shape ({N_FIELDS}, ny, nx), got {fields.shape}")
    ny, nx = fields.shape[1:]
    if work.shape != (ny, nx):
        raise ValueError(f"the work buffer must have shape {(ny, nx)} (the fields' grid), got {work.shape}")
    if direction.shape != (ny, nx):
        raise ValueError(f"the direction must have shape {(ny, nx)} (the fields' grid), got {direction.shape}")
    if sums.shape != (ny + 1, N_SCALARS):
        raise ValueError(f"sums must have shape {(ny + 1, N_SCALARS)} (ny + 1, N_SCALARS), got {sums.shape}")
    return ny, nx


class SolverKernels:
    """The solver's kernels bound to the arrays of one solve: call them with the arguments that change.

    ``fields`` (N_FIELDS, ny, nx) float64, ``work`` (ny, nx) in the search precision (a
    transform's input: the masked gap, the departure δ), ``direction`` (ny, nx) the search
    direction t in the same precision (the input of K t), ``sums`` (ny + 1, N_SCALARS) float64,
    ``serial`` the loop mode. Each attribute is a
    :class:`tcontact.kernels.launch.KernelLauncher` taking the remaining arguments of its kernel:

    - ``gap_mask_from_padded(padded, scale, offset)``;
    - ``update_direction()``; ``direction_from_padded(padded, scale)``;
    - ``step_and_project(padded, scale)``;
    - ``rescale_and_mask(move_u, k_direction, k_scale, correction, weight, offset)``.

    ``padded`` and ``correction`` must cover the (ny, nx) grid (as for an ordinary call).
    """

    def __init__(self, fields, work, direction, sums, serial: bool):
        check_solver_arrays(fields, work, direction, sums)
        common = {"fields": fields, "sums": sums, "serial": bool(serial)}
        self.gap_mask_from_padded = KernelLauncher(gap_mask_from_padded, out=work, **common)
        self.update_direction = KernelLauncher(update_direction, direction=direction, **common)
        self.direction_from_padded = KernelLauncher(direction_from_padded, direction=direction, **common)
        self.step_and_project = KernelLauncher(step_and_project, direction=direction, delta=work, **common)
        self.rescale_and_mask = KernelLauncher(rescale_and_mask, direction=direction, out=work, **common)

    def launchers(self) -> dict:
        """The launchers by kernel name."""
        return {name: value for name, value in vars(self).items() if isinstance(value, KernelLauncher)}
