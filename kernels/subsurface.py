"""Grid work of the subsurface stress field (block version).

``love_stress_wrapped`` evaluates Love's closed form for uniform unit pressure on one
rectangular cell (Love 1929; the formulas and their corner functions are listed in
``tcontact.subsurface.rectangle``, whose numpy version is the oracle of this kernel) at the
offsets of the padded grid, giving the six stress-influence kernels at one depth.
``stress_measures`` reduces six component fields to von Mises and Tresca stresses with the
closed-form eigenvalues of a symmetric 3 × 3 matrix (Smith, Comm. ACM 4, 168, 1961).

Layouts: offsets (Ly, Lx) [m] in wrap-around order; kernels (6, Ly, Lx) in the component
order (xx, yy, zz, yz, xz, xy); component fields (6, ny, nx) [Pa]; measures (2, ny, nx):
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


@ti.kernel
def love_stress_wrapped(
    ox: ti.types.ndarray(dtype=REAL, ndim=2),
    oy: ti.types.ndarray(dtype=REAL, ndim=2),
    out: ti.types.ndarray(dtype=REAL, ndim=3),
    dx: REAL,
    dy: REAL,
    z: REAL,
    nu: REAL,
):
    """out[c, j, i]: stress component c at offset (ox, oy)[j, i] and depth z [m] from unit
    pressure on the dx × dy cell centred at the origin [Pa/Pa]; ν = ``nu``.

    ``ox``, ``oy`` are the wrap-around offsets (tcontact.halfspace.kernel_convolution.
    wrapped_offsets). The field is evaluated on the quadrant of non-negative offsets only and
    mirrored with each component's parity (σxx, σyy, σzz even in x and y; τyz odd in y, τxz
    odd in x, τxy odd in both): a quarter of the transcendental work.
    """
    a = 0.5 * dx
    b = 0.5 * dy
    ly = ox.shape[0]
    lx = ox.shape[1]
    px = ti.Vector([1.0, 1.0, 1.0, 1.0, -1.0, -1.0], dt=REAL)
    py = ti.Vector([1.0, 1.0, 1.0, -1.0, 1.0, -1.0], dt=REAL)
    for j, i in ti.ndrange(ly // 2 + 1, lx // 2 + 1):
        x = ox[j, i]
        y = oy[j, i]
        s = (
            _corner(x + a, y + b, z, nu)
            - _corner(x - a, y + b, z, nu)
            - _corner(x + a, y - b, z, nu)
            + _corner(x - a, y - b, z, nu)
        ) / (2.0 * PI)
        # the mirror index holds offset −o only where it lies in the negative half
        jm = ly - j
        im = lx - i
        has_jm = j > 0 and 2 * jm > ly
        has_im = i > 0 and 2 * im > lx
        for c in ti.static(range(6)):
            out[c, j, i] = s[c]
            if has_jm:
                out[c, jm, i] = py[c] * s[c]
            if has_im:
                out[c, j, im] = px[c] * s[c]
            if has_jm and has_im:
                out[c, jm, im] = px[c] * py[c] * s[c]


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
