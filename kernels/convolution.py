"""Grid work of the non-periodic DC-FFT convolution (Liu, Wang & Liu, Wear 243, 2000).

The transforms themselves and the spectral product are done outside
(``tcontact.halfspace.transforms``, which also zero-pads, and ``tcontact.halfspace.convolution``);
these kernels build the Love kernel in wrap-around order on the padded grid and crop and
scale a result (the solver's own kernels crop inside their first pass instead).

Layouts: fields have shape (ny, nx) indexed [iy, ix]; padded buffers have shape
(Ly, Lx) with Ly >= 2ny − 1, Lx >= 2nx − 1.
"""

import taichi as ti

from .precision import REAL


@ti.func
def _asinh_safe(v: REAL) -> REAL:
    # asinh(v) = sign(v)·log(|v| + √(v² + 1)): the odd form avoids cancellation for v << 0.
    s = ti.cast(1.0, REAL)
    if v < 0.0:
        s = -1.0
    av = ti.abs(v)
    return s * ti.log(av + ti.sqrt(av * av + 1.0))


@ti.func
def _love_f_stable(X: REAL, Y: REAL) -> REAL:
    t = ti.cast(0.0, REAL)
    if X != 0.0:
        t += X * _asinh_safe(Y / ti.abs(X))
    if Y != 0.0:
        t += Y * _asinh_safe(X / ti.abs(Y))
    return t


@ti.kernel
def love_kernel_wrapped(out: ti.types.ndarray(dtype=REAL, ndim=2), dx: REAL, dy: REAL):
    """Love coefficients (unit pressure, unit E*) in wrap-around order on the padded grid.

    out[j, i] holds the coefficient for the offset (ox·dx, oy·dy) with oy = j for
    j <= Ly/2 and j − Ly above (likewise in x). Shape (Ly, Lx) [m]. For fields on an
    ny × nx corner with Ly >= 2ny − 1 (Lx >= 2nx − 1) the cyclic convolution then equals the
    linear one: index differences only reach offsets |o| < n, and the entries beyond are
    never used. Filling them with the kernel's natural continuation (instead of zeros)
    keeps the spectrum positive, which the FFT preconditioner divides by.
    """
    Ly, Lx = out.shape[0], out.shape[1]
    a = 0.5 * dx
    b = 0.5 * dy
    inv_pi = 1.0 / 3.141592653589793
    for j, i in ti.ndrange(Ly, Lx):
        oy = j
        if 2 * j > Ly:
            oy = j - Ly
        ox = i
        if 2 * i > Lx:
            ox = i - Lx
        x = ox * dx
        y = oy * dy
        out[j, i] = (
            _love_f_stable(x + a, y + b)
            - _love_f_stable(x - a, y + b)
            - _love_f_stable(x + a, y - b)
            + _love_f_stable(x - a, y - b)
        ) * inv_pi


FIELD = ti.types.ndarray(dtype=REAL, ndim=2)


@ti.kernel
def crop_from_padded(padded: ti.types.ndarray(ndim=2), dst: FIELD, scale: REAL):
    """dst[iy, ix] = scale · padded[iy, ix] over the (ny, nx) corner of ``padded`` (ny', Lx >= nx).

    ``padded`` may be float64 or float32 (one compiled instance per dtype).
    """
    for iy in range(dst.shape[0]):
        for ix in range(dst.shape[1]):
            dst[iy, ix] = scale * padded[iy, ix]
