"""Planar walls: an analytic wall contribution to density, pressure and viscosity, plus a
collision safety net with restitution ``c_R`` applied to the velocity *relative to the wall*.

Why analytic planes rather than layers of wall particles
--------------------------------------------------------
Every wall in the paper's scenes (and in a wave flume) is a plane. For a plane, the part of a
particle's kernel support that lies beyond the wall is a half-space whose integrals depend on
one number only: the distance ``s`` from the particle to the plane. We treat that half-space as
the fluid's mirror continuation (density rho_i, pressure continued hydrostatically with the
wall's effective gravity, velocity of the wall), integrate the SPH sums over it once per
simulation into 1-D tables, and look them up in the hot loop. Compared with 3 layers of wall
particles this costs one table lookup per particle and plane instead of ~30-60 extra neighbours,
gives no gap at the wall (the missing support is filled exactly, so a particle at rest at
``s = dx/2`` feels the hydrostatic pressure), moves with the wall at no cost (a piston or a
rotating flap is just a new point and normal each step), and transfers momentum: the wall's
velocity enters the continuity equation and the artificial viscosity, so fluid in front of a
wall moving at U is compressed until it moves at U. (Mirror ideas: Takeda et al. 1994; the
hydrostatic wall pressure follows Adami, Hu & Adams 2012, eq. 27; continuum wall integrals:
Kulasegaram et al. 2004, Ferrand et al. 2013.)

For a particle at distance ``s`` from a plane with unit normal ``n`` (into the fluid), with the
wall half-space ``u > 0`` beyond the plane, ``r_n = s + u`` and ``r = |x_i - x'|``:

* ``Lam(s) = int F(r) r_n dV``              (``= -int grad_i W . n dV``)
* ``Psi(s) = int F(r) r_n^2 dV``,  ``Psit(s) = int F(r) r_t^2 dV`` (one tangential component)
* ``Theta(s) = int F(r) r_n^2 / (r^2 + 0.01 h^2) dV``
* ``Gam(s) = int W(r) dV``                  (missing kernel volume, for density summation)

and the wall terms added to particle i are

* continuity:  ``drho_i += -2 rho_i Lam(s) (v_i - v_w).n`` -- the mirror's velocity is the
  particle's reflected in the moving wall, ``v_i - v_ghost = 2 ((v_i - v_w).n) n``, the same
  mirror as the pressure's ``p_ghost = p_i`` (hence the same factor 2 as ``2 p_i`` below).
  Then the pressure terms conserve energy: ``m a_i.(v_i - v_w) + m p_i / rho_i^2 drho_i = 0``,
  and the fluid gains exactly the work the wall does (tests/unit/test_wall_energy.py). With
  the wall's own velocity as the mirror's (factor 1, before session 13) that sum was
  ``m p_i / rho_i Lam (v_i - v_w).n``: the walls made and destroyed energy, and a paddle's
  wave came out ~4 % low three depths out (docs/results.md, "Energy-consistent walls").
* pressure:    ``a_i += (2 p_i / rho_i Lam(s) + G.n Psi(s)) n + Psit(s) (G - (G.n) n)``,
  where p_i carries at most the tension of a 2 % density deficit (``eos.tension_floor``:
  unbounded tension glued a 3-D dam-break splash to a side wall, where its density fell to
  0.1 rho0 and it blew up),
  with ``G = (a_w.n) n - g``: the mirror region's pressure continues hydrostatically,
  ``p_w(x') = p_i + rho_i G.(x_i - x')`` (Adami et al. 2012, eq. 27), so a particle beside a
  vertical wall still feels the full vertical pressure gradient
* art. visc.:  ``a_i += -alpha c0 h^2 w Theta(s) n`` for ``w = 2 (v_i - v_w).n < 0`` (approaching)
* summation:   ``rho_i += rho0 Gam(s)``

Where two planes meet (a floor corner) their half-spaces overlap in a quadrant Q that is counted
twice; ``corner_terms`` subtracts it once from the pressure and the missing volume, and from
the continuity term the part that keeps the corner energy-consistent: the pressure force Q
leaves, ``-(2 p_i / rho_i) int_Q F r dV``, does work on v_i - v_w, so the continuity term
loses ``-2 rho_i int_Q F (v_i - v_w).r dV`` (for two orthogonal static walls this leaves Q
with no continuity term at all).
"""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from .kernels import kernel_f, kernel_w
from .motion import ROTATE, Motion, Static

N_TABLE = 257      # samples of each wall table over s in [0, H]
# columns of the plane table (vectors padded to 3; in 2-D only components 0..1 are used):
# point, unit normal into the fluid, velocity, acceleration, hinge, angular velocity and
# angular acceleration (rotation in the x-vertical plane)
P0, N0, V0, A0, HINGE, OMEGA, ALPHA, NCOL = 0, 3, 6, 9, 12, 15, 16, 17
LAM, PSI, THETA, GAM, PSIT = 0, 1, 2, 3, 4
VISC_EPS = 0.01    # the artificial viscosity's 0.01 h^2 in r^2 + 0.01 h^2 (pairs and walls)
TABLE_QUADRATURE = 2000   # quadrature points along the wall per table sample
# the walls' continued pressure gradient is off where two planes within H are more than
# ~11.5 degrees from square (|n_A . n_B| >= 0.2; ``hinge_weight``): without the weight a flap
# hinge at +-27 degrees reached 5.8-6.3 % compression (bound 5 %), with it 4.3 %
# (docs/results.md, "The flap hinge")
HINGE_COS = 0.2
# two planes whose normals are more than ~154 degrees apart face each other across the fluid
# (a channel's side walls, a short tank's ends): no hinge
FACING_COS = -0.9

# what the Numba passes get: the plane table (updated in place every step), the five wall
# tables, and the particle spacing (the corner terms' mirror lattice)
Walls = namedtuple("Walls", "planes tabs dx")

# a read-only view of one wall at the current time (``Simulation.planes``)
PlaneState = namedtuple("PlaneState", "name point normal velocity acceleration hinge omega alpha")


@njit(cache=True)
def _tables(kernel, dim, H, c, h_smooth, dx, nq):
    # Normal to the wall the half-space is summed over mirror rows u = (m + 1/2) dx, the
    # mirror image of the fluid lattice, so a particle of a lattice at rest sees exactly the
    # missing part of its lattice sum (a continuous integral in u misses it by the midpoint
    # error of the first row: ~1 g of spurious force at the floor of a 0.3 m tank). Along the
    # wall the integral is continuous (the lattice sum of a smooth kernel along a row equals
    # it to ~1e-3).
    tab = np.zeros((5, N_TABLE))
    dt_ = H / nq
    for k in range(N_TABLE):
        s = H * k / (N_TABLE - 1)
        lam = psi = theta = gam = psit = 0.0
        m = 0
        while True:
            rn = s + (m + 0.5) * dx
            if rn >= H:
                break
            for b in range(nq):
                if dim == 2:
                    t = -H + (b + 0.5) * 2.0 * dt_
                    dv = dx * 2.0 * dt_
                else:
                    t = (b + 0.5) * dt_
                    dv = dx * dt_ * 2.0 * math.pi * t
                r2 = rn * rn + t * t
                r = math.sqrt(r2)
                if r >= H:
                    continue
                f = kernel_f(kernel, r, H, c)
                lam += f * rn * dv
                psi += f * rn * rn * dv
                theta += f * rn * rn / (r2 + VISC_EPS * h_smooth * h_smooth) * dv
                gam += kernel_w(kernel, r, H, c) * dv
                # one tangential component squared: t^2 in 2-D, t^2 <cos^2> = t^2/2 in 3-D
                psit += f * t * t * dv * (1.0 if dim == 2 else 0.5)
            m += 1
        tab[LAM, k] = lam
        tab[PSI, k] = psi
        tab[THETA, k] = theta
        tab[GAM, k] = gam
        tab[PSIT, k] = psit
    return tab


def wall_tables(kernel, dim, H, c, h_smooth, dx, nq=TABLE_QUADRATURE):
    """The five wall integrals sampled on ``N_TABLE`` distances ``s = 0..H`` (rows LAM..GAM)."""
    return _tables(kernel, dim, H, c, h_smooth, dx, nq)


@njit(cache=True, inline="always")
def table_lookup(tab, row, s, H):
    if not (s < H):          # beyond the support, or NaN (never index with a NaN)
        return 0.0
    if s < 0.0:
        s = 0.0
    f = s / H * (N_TABLE - 1)
    k = int(f)
    if k >= N_TABLE - 1:
        return tab[row, N_TABLE - 1]
    w = f - k
    return (1.0 - w) * tab[row, k] + w * tab[row, k + 1]


@njit(cache=True, inline="always")
def wall_velocity(planes, k, x, dim):
    """Velocity (3 components, padded) of plane k's material point at x:
    V + omega e_y x (x - hinge), the rotation being in the x-vertical plane."""
    zi = dim - 1
    u0 = planes[k, V0]
    u1 = planes[k, V0 + 1]
    u2 = planes[k, V0 + 2]
    om = planes[k, OMEGA]
    if om != 0.0:
        rx = x[0] - planes[k, HINGE]
        rz = x[zi] - planes[k, HINGE + zi]
        u0 += om * rz
        if zi == 1:
            u1 -= om * rx
        else:
            u2 -= om * rx
    return u0, u1, u2


@njit(cache=True, inline="always")
def wall_accel_n(planes, k, x, dim):
    """Normal component of plane k's acceleration at x (translation + rotation)."""
    zi = dim - 1
    an = 0.0
    for d in range(dim):
        an += planes[k, A0 + d] * planes[k, N0 + d]
    al = planes[k, ALPHA]
    om = planes[k, OMEGA]
    if al != 0.0 or om != 0.0:
        rx = x[0] - planes[k, HINGE]
        rz = x[zi] - planes[k, HINGE + zi]
        ax = al * rz - om * om * rx
        az = -al * rx - om * om * rz
        an += ax * planes[k, N0] + az * planes[k, N0 + zi]
    return an


@njit(cache=True, inline="always")
def signed_distance(planes, k, x, dim):
    s = 0.0
    for d in range(dim):
        s += (x[d] - planes[k, P0 + d]) * planes[k, N0 + d]
    return s


@njit(cache=True, inline="always")
def collide_one(x, v, i, planes, dim, s_min, c_r, mass):
    """Safety net for particle i: push it back to ``s_min`` from any plane it came closer to
    and reflect its normal velocity *relative to the wall* with restitution ``c_r`` (the
    paper's section 5.3, made momentum-transferring). Returns (collisions, work the walls did
    through the impulses (J), the sum of the normal velocity changes (m/s), the sum of the
    distances pushed back (m)): the last two let the continuity term see the motion the
    particle made relative to the wall over the step (``wcsph.kick_drift``)."""
    n_hit = 0
    work = 0.0
    dv_sum = 0.0
    ds_sum = 0.0
    for k in range(planes.shape[0]):
        s = signed_distance(planes, k, x[i], dim)
        if s < s_min:
            n_hit += 1
            ds_sum += s_min - s
            for d in range(dim):
                x[i, d] += (s_min - s) * planes[k, N0 + d]
            vw = wall_velocity(planes, k, x[i], dim)
            vn = 0.0
            for d in range(dim):
                vn += (v[i, d] - vw[d]) * planes[k, N0 + d]
            if vn < 0.0:
                dvn = -(1.0 + c_r) * vn
                dv_sum += dvn
                w = 0.0
                for d in range(dim):
                    v[i, d] += dvn * planes[k, N0 + d]
                    w += dvn * planes[k, N0 + d] * vw[d]
                work += mass * w
    return n_hit, work, dv_sum, ds_sum


@njit(cache=True, inline="always")
def _ghost_sum(sign, r0, r1, r2, dv, kernel, H, kc, vi0, vi1, vi2, w0, w1, w2, rho_i, p_i,
               G0, G1, G2, acc):
    """Add ``sign`` times one ghost point's contribution (separation r = x_i - x_ghost, pressure
    p_i + rho_i G.r, the reflected mirror's velocity difference 2 (v_i - w)) to acc = [drho,
    a0, a1, a2, gamma, power per unit mass]: the ghost's force does the work a.w on the walls'
    ledger, so that the fluid's energy changes by what the ledger records."""
    g_pn = G0 * r0 + G1 * r1 + G2 * r2
    rr = r0 * r0 + r1 * r1 + r2 * r2
    if rr >= H * H:
        return
    r = math.sqrt(rr)
    f = kernel_f(kernel, r, H, kc)
    p_c = 0.0
    if p_i >= 0.0:          # as in plane_terms: no wall terms under tension
        vr = (vi0 - w0) * r0 + (vi1 - w1) * r1 + (vi2 - w2) * r2
        acc[0] -= 2.0 * sign * rho_i * dv * f * vr
        p_c = p_i
    coef = sign * dv * (2.0 * p_c + rho_i * g_pn) / rho_i * f
    acc[1] += coef * r0
    acc[2] += coef * r1
    acc[3] += coef * r2
    acc[4] += sign * dv * kernel_w(kernel, r, H, kc)
    acc[5] += coef * (r0 * w0 + r1 * w1 + r2 * w2)


@njit(cache=True, inline="always")
def _parallel(planes, ka, kb):
    c = 0.0
    for d in range(3):
        c += planes[ka, N0 + d] * planes[kb, N0 + d]
    return c


@njit(cache=True)
def corner_terms(planes, near, n_near, x, dim, H, dx, kernel, kc, g, vi0, vi1, vi2, rho_i, p_i,
                 acc):
    """Inclusion-exclusion where a particle is within H of two or three planes: each plane's
    half-space term counts the region beyond *both* planes once more than it should, so that
    region's mirror lattice (ghosts at r = sum_k (s_k + (m_k + 1/2) dx) n_k, discrete along a
    3-D edge too) is subtracted once, and where three planes meet the region beyond all three
    is added back. ``near`` holds the indices of the n_near planes within H.
    acc = [drho, a0, a1, a2, gamma, power] receives the corrections."""
    zi = dim - 1
    for q in range(6):
        acc[q] = 0.0
    M = int(H / dx) + 1
    s = np.zeros(n_near)
    an = np.zeros(n_near)
    for a in range(n_near):
        s[a] = signed_distance(planes, near[a], x, dim)
        an[a] = wall_accel_n(planes, near[a], x, dim)
    J = M if dim == 3 else 0
    for a in range(n_near):
        for b in range(a + 1, n_near):
            ka = near[a]
            kb = near[b]
            cab = _parallel(planes, ka, kb)
            if abs(cab) > 0.5:
                continue          # (anti)parallel walls do not form a corner
            dv = dx ** dim / math.sqrt(max(1.0 - cab * cab, 1e-12))
            wa0, wa1, wa2 = wall_velocity(planes, ka, x, dim)
            wb0, wb1, wb2 = wall_velocity(planes, kb, x, dim)
            # G = -g + sum (a_w.n) n: hydrostatic continuation of pressure into the ghost region
            G0 = an[a] * planes[ka, N0] + an[b] * planes[kb, N0]
            G1 = an[a] * planes[ka, N0 + 1] + an[b] * planes[kb, N0 + 1]
            G2 = an[a] * planes[ka, N0 + 2] + an[b] * planes[kb, N0 + 2]
            if zi == 1:
                G1 += g
            else:
                G2 += g
            # edge direction (3-D): e = na x nb
            e0 = planes[ka, N0 + 1] * planes[kb, N0 + 2] - planes[ka, N0 + 2] * planes[kb, N0 + 1]
            e1 = planes[ka, N0 + 2] * planes[kb, N0] - planes[ka, N0] * planes[kb, N0 + 2]
            e2 = planes[ka, N0] * planes[kb, N0 + 1] - planes[ka, N0 + 1] * planes[kb, N0]
            en = max(math.sqrt(e0 * e0 + e1 * e1 + e2 * e2), 1e-12)
            e0 /= en
            e1 /= en
            e2 /= en
            for ma in range(M):
                ra = s[a] + (ma + 0.5) * dx
                if ra >= H:
                    break
                for mb in range(M):
                    rb = s[b] + (mb + 0.5) * dx
                    if rb >= H:
                        break
                    for j in range(-J, J + 1):
                        t = j * dx
                        r0 = ra * planes[ka, N0] + rb * planes[kb, N0] + t * e0
                        r1 = ra * planes[ka, N0 + 1] + rb * planes[kb, N0 + 1] + t * e1
                        r2 = ra * planes[ka, N0 + 2] + rb * planes[kb, N0 + 2] + t * e2
                        _ghost_sum(-1.0, r0, r1, r2, dv, kernel, H, kc, vi0, vi1, vi2,
                                   wa0 + wb0, wa1 + wb1, wa2 + wb2, rho_i, p_i, G0, G1, G2, acc)
    if dim == 3 and n_near >= 3:
        for a in range(n_near):
            for b in range(a + 1, n_near):
                for c in range(b + 1, n_near):
                    ka = near[a]
                    kb = near[b]
                    kp3 = near[c]
                    if (abs(_parallel(planes, ka, kb)) > 0.5 or abs(_parallel(planes, ka, kp3)) > 0.5
                            or abs(_parallel(planes, kb, kp3)) > 0.5):
                        continue
                    wa0, wa1, wa2 = wall_velocity(planes, ka, x, dim)
                    wb0, wb1, wb2 = wall_velocity(planes, kb, x, dim)
                    wc0, wc1, wc2 = wall_velocity(planes, kp3, x, dim)
                    G0 = an[a] * planes[ka, N0] + an[b] * planes[kb, N0] + an[c] * planes[kp3, N0]
                    G1 = (an[a] * planes[ka, N0 + 1] + an[b] * planes[kb, N0 + 1]
                          + an[c] * planes[kp3, N0 + 1])
                    G2 = (an[a] * planes[ka, N0 + 2] + an[b] * planes[kb, N0 + 2]
                          + an[c] * planes[kp3, N0 + 2] + g)
                    for ma in range(M):
                        ra = s[a] + (ma + 0.5) * dx
                        for mb in range(M):
                            rb = s[b] + (mb + 0.5) * dx
                            for mc in range(M):
                                rc = s[c] + (mc + 0.5) * dx
                                r0 = ra * planes[ka, N0] + rb * planes[kb, N0] + rc * planes[kp3, N0]
                                r1 = (ra * planes[ka, N0 + 1] + rb * planes[kb, N0 + 1]
                                      + rc * planes[kp3, N0 + 1])
                                r2 = (ra * planes[ka, N0 + 2] + rb * planes[kb, N0 + 2]
                                      + rc * planes[kp3, N0 + 2])
                                _ghost_sum(1.0, r0, r1, r2, dx ** 3, kernel, H, kc,
                                           vi0, vi1, vi2, wa0 + wb0 + wc0, wa1 + wb1 + wc1,
                                           wa2 + wb2 + wc2, rho_i, p_i, G0, G1, G2, acc)


@njit(cache=True, inline="always")
def _near_planes(planes, x, dim, H):
    n_near = 0
    for k in range(planes.shape[0]):
        if signed_distance(planes, k, x, dim) < H:
            n_near += 1
    near = np.empty(n_near, dtype=np.int64)
    q = 0
    for k in range(planes.shape[0]):
        if signed_distance(planes, k, x, dim) < H:
            near[q] = k
            q += 1
    return near


@njit(cache=True, inline="always")
def hinge_weight(c):
    """The walls' continued pressure gradient's weight where two planes within H meet with
    |n_A . n_B| = c: 1 at right angles (c = 0), falling smoothly in the angle (c^2 is
    smooth in a flap's angle through the vertical) to 0 at c >= ``HINGE_COS``. Smooth in
    the angle, not in space: at s = H from the second plane the first plane's term steps
    from whole to w."""
    q = c / HINGE_COS
    if q >= 1.0:
        return 0.0
    q = 1.0 - q * q
    return q * q


@njit(cache=True, inline="always")
def tangential_gradient_terms(walls, kern, xi, d0, d1, d2, dim):
    """The ghost regions' pressure continued with a dynamic gradient as well: for each plane
    within H, ``Psit(s) (d - (d.n) n)``, where ``d = -grad p_i / rho_i - g e_z`` is the part
    of the particle's (estimated) pressure gradient that the hydrostatic continuation of
    ``plane_terms`` leaves out. Only the tangential part: the normal part is the wall's
    (Neumann) condition, which ``plane_terms`` already imposes. Returns (ax, ay, az)."""
    planes = walls.planes
    tabs = walls.tabs
    H = kern.H
    ax = 0.0
    ay = 0.0
    az = 0.0
    # where two planes within H meet at an angle (a flap's hinge), both continue the gradient
    # into the wedge they share, each with its own tangential projection, and the inclined
    # one's runs along the other's normal: the hinge particle is pressed into the corner. At
    # right angles a horizontal gradient is normal to the vertical plane (in 3-D, along the
    # edge), no push into the corner arises, and the weight is exactly 1. Planes that face
    # each other across the fluid (a narrow channel's side walls: n_A . n_B = -1) share no
    # wedge and do not count
    c = 0.0
    for ka in range(planes.shape[0]):
        if not (signed_distance(planes, ka, xi, dim) < H):
            continue
        for kb in range(ka + 1, planes.shape[0]):
            if signed_distance(planes, kb, xi, dim) < H:
                nn = (planes[ka, N0] * planes[kb, N0] + planes[ka, N0 + 1] * planes[kb, N0 + 1]
                      + planes[ka, N0 + 2] * planes[kb, N0 + 2])
                if nn > FACING_COS:
                    c = max(c, abs(nn))
    wgt = hinge_weight(c)
    if wgt == 0.0:
        return 0.0, 0.0, 0.0
    for kp in range(planes.shape[0]):
        s = signed_distance(planes, kp, xi, dim)
        if not (s < H):
            continue
        n0 = planes[kp, N0]
        n1 = planes[kp, N0 + 1]
        n2 = planes[kp, N0 + 2]
        dn = d0 * n0 + d1 * n1 + d2 * n2
        ps = table_lookup(tabs, PSIT, s, H)
        ax += ps * (d0 - dn * n0)
        ay += ps * (d1 - dn * n1)
        az += ps * (d2 - dn * n2)
    return wgt * ax, wgt * ay, wgt * az


@njit(cache=True, inline="always")
def plane_terms(walls, kern, xi, vi0, vi1, vi2, rho_i, pr2_i, p_i, g, visc, dim):
    """All wall terms of one particle at ``xi`` (velocity vi, density rho_i, p_i/rho_i^2 =
    pr2_i, pressure p_i), summed over the planes within the support H, with the corner
    inclusion-exclusion where two or three planes are near (the module docstring's formulas).
    ``visc`` = 2 alpha_w c0 h^2 scales the walls' artificial viscosity.

    Returns ``(drho, ax, ay, az, power, gam)``: the continuity term, the acceleration (padded
    to 3 components), the power per unit mass the walls' pressure terms put in (W/kg), and
    the missing kernel volume (for density summation). Each pass uses what it needs; inlined,
    the compiler drops the rest."""
    planes = walls.planes
    tabs = walls.tabs
    H = kern.H
    zi = dim - 1
    dr = 0.0
    ax = 0.0
    ay = 0.0
    az = 0.0
    pw = 0.0
    gam = 0.0
    n_near = 0
    for kp in range(planes.shape[0]):
        s = signed_distance(planes, kp, xi, dim)
        if not (s < H):      # (also skips NaN)
            continue
        n_near += 1
        w0, w1, w2 = wall_velocity(planes, kp, xi, dim)
        n0 = planes[kp, N0]
        n1 = planes[kp, N0 + 1]
        n2 = planes[kp, N0 + 2]
        # 2-D planes carry a zero third normal component, so 3-term dots are exact
        vn = (vi0 - w0) * n0 + (vi1 - w1) * n1 + (vi2 - w2) * n2
        lam = table_lookup(tabs, LAM, s, H)
        # G = (a_w.n) n - g: the ghost region's hydrostatic pressure gradient
        G_n = wall_accel_n(planes, kp, xi, dim) + g * planes[kp, N0 + zi]
        an = G_n * table_lookup(tabs, PSI, s, H)
        if p_i >= 0.0:
            # a wall holds no fluid in tension: under it neither term acts (the fluid may
            # leave the wall), so the pair stays energy-consistent
            dr -= 2.0 * rho_i * lam * vn
            an += 2.0 * pr2_i * rho_i * lam
        if vn < 0.0:
            an -= visc * vn * table_lookup(tabs, THETA, s, H)
        # tangential part of G is that of -g: g e_z - (g n_z) n
        psit = table_lookup(tabs, PSIT, s, H)
        gt = g * planes[kp, N0 + zi]
        ax += (an - psit * gt) * n0
        ay += (an - psit * gt) * n1
        az += (an - psit * gt) * n2
        if dim == 2:
            ay += psit * g
        else:
            az += psit * g
        pw += an * (n0 * w0 + n1 * w1 + n2 * w2)
        gam += table_lookup(tabs, GAM, s, H)
    if n_near >= 2:
        acc = np.zeros(6)
        near = _near_planes(planes, xi, dim, H)
        corner_terms(planes, near, near.shape[0], xi, dim, H, walls.dx, kern.kind, kern.c, g,
                     vi0, vi1, vi2, rho_i, p_i, acc)
        dr += acc[0]
        ax += acc[1]
        ay += acc[2]
        az += acc[3]
        gam += acc[4]
        pw += acc[5]
    return dr, ax, ay, az, pw, gam


class PlaneTable:
    """The plane table of a scene's walls at a time t: static rows filled once, moving rows
    refilled from their ``Motion`` at every step (with scalar math: this runs once per step,
    where numpy's per-call overhead would be a few per cent of a 5,000-particle step).

    A translating wall moves along its normal by the motion's offset; a rotating one turns
    its normal about the hinge (the plane's point) in the x-vertical plane by the motion's
    angle (positive: the top moves toward +x)."""

    def __init__(self, planes, dim):
        self.dim = dim
        self.names = tuple(pl.name for pl in planes)
        self.table = np.zeros((len(planes), NCOL))
        self._moving = []
        for k, pl in enumerate(planes):
            p0 = [float(c) for c in pl.point]
            n0 = [float(c) for c in pl.normal]
            row = self.table[k]
            row[P0:P0 + dim] = p0
            row[N0:N0 + dim] = n0
            if pl.motion.kind == ROTATE:
                row[HINGE:HINGE + dim] = p0
            if type(pl.motion) not in (Motion, Static):
                self._moving.append((k, pl.motion, pl.motion.kind == ROTATE, p0, n0))

    def update(self, t):
        """Move the walls to time t (s)."""
        dim = self.dim
        for k, motion, rotate, p0, n0 in self._moving:
            off, vel, acc = motion.at(t)
            fill_row(self.table[k], rotate, p0, n0, off, vel, acc, dim)

    def view(self, k):
        """``PlaneState`` of wall k (copies, ``dim`` components)."""
        r, d = self.table[k], self.dim
        return PlaneState(self.names[k], r[P0:P0 + d].copy(), r[N0:N0 + d].copy(),
                          r[V0:V0 + d].copy(), r[A0:A0 + d].copy(), r[HINGE:HINGE + d].copy(),
                          float(r[OMEGA]), float(r[ALPHA]))


def fill_row(row, rotate, p0, n0, off, vel, acc, dim):
    """One plane-table row from its rest point p0 and normal n0 and the motion's (offset,
    velocity, acceleration): a translation along n0, or a rotation of n0 about p0."""
    if rotate:
        c, s = math.cos(off), math.sin(off)
        row[N0] = n0[0] * c + n0[dim - 1] * s
        row[N0 + dim - 1] = -n0[0] * s + n0[dim - 1] * c
        row[OMEGA] = vel
        row[ALPHA] = acc
    else:
        for d in range(dim):
            row[P0 + d] = p0[d] + off * n0[d]
            row[V0 + d] = vel * n0[d]
            row[A0 + d] = acc * n0[d]
