"""Grid work of the subsurface stress field (block version).

``corner_nodes`` evaluates the corner functions of Love's closed form for uniform unit
pressure on a rectangular cell (Love 1929; listed in ``tcontact.subsurface.rectangle``) and of
Cerruti's for uniform unit tangential traction (``tcontact.subsurface.cerruti``; the numpy
versions are the oracles of these kernels) on the nodes of the cell corners;
``quadrant_from_nodes`` takes their double differences at the non-negative cell offsets,
giving the six stress-influence kernels per load at one depth on one quadrant;
``spectral_sum`` assembles their spectra from the quadrant's cosine/sine transforms and sums
kernel × load spectrum over the loads.
``stress_measures`` reduces six component fields to von Mises and Tresca stresses with the
closed-form eigenvalues of a symmetric 3 × 3 matrix (Smith, Comm. ACM 4, 168, 1961).

Layouts: nodes (6·loads, Ly//2 + 2, Lx//2 + 2); kernel quadrants (6·loads, Ly//2 + 1, Lx//2 + 1),
component order (xx, yy, zz, yz, xz, xy) per load (pressure, qx, qy); component fields (6, ny, nx) [Pa]; measures (2, ny, nx):
von Mises, Tresca [Pa].
"""

import taichi as ti

from .precision import REAL

PI = 3.141592653589793


@ti.func
def _inv_rho_plus(rho: REAL, t: REAL, s2: REAL) -> REAL:
    # 1/(ρ + t) without cancellation for t < 0 (s2 = ρ² − t²)
    r = ti.cast(0.0, REAL)
    if t >= 0.0:
        r = 1.0 / (rho + t)
    else:
        r = (rho - t) / s2
    return r


@ti.func
def _corner(X: REAL, Y: REAL, z: REAL, nu: REAL) -> ti.types.vector(6, REAL):
    """One corner's share of 2π·stress (before the double-difference signs)."""
    sx2 = X * X + z * z
    sy2 = Y * Y + z * z
    rho = ti.sqrt(X * X + Y * Y + z * z)
    ly = _inv_rho_plus(rho, Y, sx2)
    lx = _inv_rho_plus(rho, X, sy2)
    xy = X * Y
    r2 = X * X + Y * Y
    psi_z = -ti.atan2(xy, z * rho)
    psi_zz = xy / rho * (1.0 / sx2 + 1.0 / sy2)
    psi1_xx = ti.atan2(xy * r2, (rho + z) * (X * X * rho + z * Y * Y))
    psi1_yy = ti.atan2(xy * r2, (rho + z) * (Y * Y * rho + z * X * X))
    return ti.Vector(
        [
            2.0 * nu * psi_z - z * X / rho * ly - (1.0 - 2.0 * nu) * psi1_xx,
            2.0 * nu * psi_z - z * Y / rho * lx - (1.0 - 2.0 * nu) * psi1_yy,
            psi_z - z * psi_zz,
            -z * z / rho * lx,
            -z * z / rho * ly,
            -((1.0 - 2.0 * nu) * ti.log(rho + z) + z / rho),
        ],
        dt=REAL,
    )


@ti.func
def _asinh_ratio(t: REAL, rho: REAL, s2: REAL) -> REAL:
    # asinh(t/s) = sign(t)·ln((|t| + ρ)/s) with ρ² = t² + s², free of cancellation for t < 0
    r = ti.log(ti.abs(t) + rho) - 0.5 * ti.log(s2)
    if t < 0.0:
        r = -r
    return r


@ti.func
def _cerruti_corner(X: REAL, Y: REAL, z: REAL, nu: REAL) -> ti.types.vector(6, REAL):
    """One corner's share of 2π·stress from unit traction qx (before the double-difference
    signs); the formulas of tcontact.subsurface.cerruti."""
    sx2 = X * X + z * z
    sy2 = Y * Y + z * z
    rho = ti.sqrt(X * X + Y * Y + z * z)
    ly = _inv_rho_plus(rho, Y, sx2)
    rz = rho + z
    psi_x = _asinh_ratio(Y, rho, sx2)
    psi_y = _asinh_ratio(X, rho, sy2)
    psi_z = -ti.atan2(X * Y, z * rho)
    psi_xz = z / rho * ly
    f1_xyy = -Y / rz
    psi1_xyy = Y / (rho * rz)
    return ti.Vector(
        [
            2.0 * psi_x - 2.0 * nu * f1_xyy + z * (psi1_xyy + psi_xz),
            2.0 * nu * psi_x + 2.0 * nu * f1_xyy - z * psi1_xyy,
            -z * psi_xz,
            -z / rho,
            psi_z - z * X / rho * ly,
            -2.0 * nu * X / rz + psi_y - z * X / (rho * rz),
        ],
        dt=REAL,
    )


@ti.kernel
def corner_nodes(
    out: ti.types.ndarray(dtype=REAL, ndim=3),
    dx: REAL,
    dy: REAL,
    z: REAL,
    nu: REAL,
    loads: ti.i32,
):
    """out[c, n, m]: corner functions (2π × the stress shares, components (xx, yy, zz, yz, xz,
    xy)) at the cell-corner node X = (m − ½)·dx, Y = (n − ½)·dy, depth z [m]; rows 0–5 for
    pressure (Love), 6–11 for traction qx, 12–17 for qy (Cerruti) when ``loads`` is 3.

    The cell centred at offset (i·dx, j·dy) has its corners on the nodes (i, i + 1) × (j, j + 1),
    so one evaluation per node serves four cells: a quarter of the transcendental work of
    evaluating each cell's corners.
    """
    for n, m in ti.ndrange(out.shape[1], out.shape[2]):
        X = (m - 0.5) * dx
        Y = (n - 0.5) * dy
        p = _corner(X, Y, z, nu)
        for c in ti.static(range(6)):
            out[c, n, m] = p[c]
        if loads == 3:
            qx = _cerruti_corner(X, Y, z, nu)
            qy = _cerruti_corner(Y, X, z, nu)  # qy: x and y exchanged, components swapped
            for c in ti.static(range(6)):
                out[6 + c, n, m] = qx[c]
            out[12, n, m] = qy[1]
            out[13, n, m] = qy[0]
            out[14, n, m] = qy[2]
            out[15, n, m] = qy[4]
            out[16, n, m] = qy[3]
            out[17, n, m] = qy[5]


@ti.kernel
def quadrant_from_nodes(nodes: ti.types.ndarray(dtype=REAL, ndim=3), out: ti.types.ndarray(dtype=REAL, ndim=3)):
    """out[c, j, i]: stress kernel c [Pa/Pa] at the offset (i·dx, j·dy), i, j >= 0, the double
    difference over its cell's corners of ``nodes`` (from :func:`corner_nodes`) divided by 2π.
    The other quadrants follow from each component's parity in x and y."""
    for c, j, i in ti.ndrange(out.shape[0], out.shape[1], out.shape[2]):
        out[c, j, i] = (nodes[c, j + 1, i + 1] - nodes[c, j + 1, i] - nodes[c, j, i + 1] + nodes[c, j, i]) / (2.0 * PI)


@ti.kernel
def spectral_sum(
    quadrant_hat: ti.types.ndarray(ndim=3),
    px: ti.types.ndarray(dtype=ti.i32, ndim=1),
    py: ti.types.ndarray(dtype=ti.i32, ndim=1),
    load_hat: ti.types.ndarray(ndim=3),
    out: ti.types.ndarray(ndim=3),
):
    """out[c] = Σ_l K̂[6l + c] · L̂[l] on the half spectrum (Ly, Lx//2 + 1), complex numbers
    stored as (re, im) pairs along the last axis of ``load_hat`` and ``out``.

    ``quadrant_hat`` (6·loads, Ly//2 + 1, Lx//2 + 1) is the real cosine/sine transform of each
    kernel's quadrant (DCT-I along an axis where the kernel is even, px or py = 1; DST-I, placed
    at frequencies 1 … L/2 − 1, where it is odd, −1). The DFT of a kernel even in both axes is
    that transform, each odd axis multiplies it by −i, and the frequencies ky > Ly/2 mirror those
    below with the y parity.
    """
    ly = load_hat.shape[1]
    hy = ly // 2
    loads = load_hat.shape[0]
    for c, ky, kx in ti.ndrange(out.shape[0], out.shape[1], out.shape[2] // 2):
        mirrored = ky > hy
        kq = ky
        if mirrored:
            kq = ly - ky
        acc_re = ti.cast(0.0, REAL)
        acc_im = ti.cast(0.0, REAL)
        for k in range(loads):
            r = 6 * k + c
            v = ti.cast(quadrant_hat[r, kq, kx], REAL)
            if mirrored and py[r] < 0:
                v = -v
            odd = 0
            if px[r] < 0:
                odd += 1
            if py[r] < 0:
                odd += 1
            # K̂ = (−i)^odd · v
            k_re = v
            k_im = ti.cast(0.0, REAL)
            if odd == 1:
                k_re = 0.0
                k_im = -v
            elif odd == 2:
                k_re = -v
            l_re = ti.cast(load_hat[k, ky, 2 * kx], REAL)
            l_im = ti.cast(load_hat[k, ky, 2 * kx + 1], REAL)
            acc_re += k_re * l_re - k_im * l_im
            acc_im += k_re * l_im + k_im * l_re
        out[c, ky, 2 * kx] = acc_re
        out[c, ky, 2 * kx + 1] = acc_im


@ti.kernel
def stress_measures(comps: ti.types.ndarray(dtype=REAL, ndim=3), out: ti.types.ndarray(dtype=REAL, ndim=3)):
    """out[0] = von Mises, out[1] = σ1 − σ3 (Tresca) of the components comps[0..5] [Pa]."""
    for j, i in ti.ndrange(comps.shape[1], comps.shape[2]):
        sxx = comps[0, j, i]
        syy = comps[1, j, i]
        szz = comps[2, j, i]
        syz = comps[3, j, i]
        sxz = comps[4, j, i]
        sxy = comps[5, j, i]
        m = (sxx + syy + szz) / 3.0
        kxx = sxx - m
        kyy = syy - m
        kzz = szz - m
        p = (kxx * kxx + kyy * kyy + kzz * kzz + 2.0 * (syz * syz + sxz * sxz + sxy * sxy)) / 6.0
        # von Mises √(3 J2) with J2 = ½ K:K = 3p
        out[0, j, i] = 3.0 * ti.sqrt(p)
        tresca = ti.cast(0.0, REAL)
        if p > 0.0:
            det = (
                kxx * (kyy * kzz - syz * syz)
                - sxy * (sxy * kzz - syz * sxz)
                + sxz * (sxy * syz - kyy * sxz)
            )
            r = 0.5 * det / (p * ti.sqrt(p))
            r = ti.min(1.0, ti.max(-1.0, r))
            phi = ti.acos(r) / 3.0
            # σ1 − σ3 = 2√p [cos φ − cos(φ + 2π/3)] = 2√3 √p sin(φ + π/3)
            tresca = 2.0 * ti.sqrt(3.0 * p) * ti.sin(phi + PI / 3.0)
        out[1, j, i] = tresca
