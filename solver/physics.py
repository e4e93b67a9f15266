"""Particle interactions: continuity (or summation) density, symmetric pressure force,
artificial and laminar viscosity, density diffusion, gravity, and the plane-wall terms.

Two neighbour passes per step over half lists (each pair once, its terms added to both
particles: half the pair work of gather loops). The passes run the even slabs of the cell
grid in parallel, then the odd ones (``neighbors.slab_starts``): no two threads write the same
particle, and the summation order is the same for any thread count. ``density_rate`` gives drho/dt from the half-step velocities, so the density can be
advanced *before* the pressure is needed -- the density then plays the role of a position in
the leapfrog and the acoustic mode is integrated symplectically (one fused pass with a density
predictor was found to be unstable without diffusion: the explicit-midpoint amplification
sqrt(1 + (w dt)^4 / 4) > 1 grew a lattice mode e-fold every ~50 steps). ``forces`` then
gives the accelerations:

* continuity   ``drho_i = sum_j m_j (v_i - v_j) . grad_i W_ij``  (Monaghan 1992, eq. 2.17)
* pressure     ``a_i = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij``  (the paper's eq. 17,
  divided by rho_i to give an acceleration)
* art. visc.   ``Pi_ij = -alpha c0 h mu_ij / rhobar_ij``, ``mu_ij = h v_ij.r_ij / (r^2 + 0.01 h^2)``
  for approaching pairs (Monaghan 1992, eq. 4.2; no beta term)
* laminar      ``a_i += nu sum_j V_j (v_j - v_i) L(r_ij)`` (the paper's eq. 19, the force on *i*)
* diffusion    ``drho_i += delta h c0 sum_j V_j 2 (rho_j - rho_i - rho^H_ji) F_ij``
  (delta-SPH, Molteni & Colagrossi 2009, with the hydrostatic correction
  ``rho^H_ji = rho0 g (z_i - z_j) / c0^2`` of Fourtakas et al. 2019)
* gravity      ``a_i += g``
* walls        see ``walls.py``.
Here ``h = H/2`` is the smoothing length and ``H`` the kernel support.
"""
import math

import numpy as np
from numba import njit, prange

from .kernels import kernel_f, kernel_lap, kernel_w
from .walls import (GAM, LAM, N0, PSI, PSIT, THETA, corner_terms, signed_distance, table_lookup,
                    wall_accel_n, wall_velocity)

# indices into the float parameter vector ``prm``
(P_H, P_HSMOOTH, P_MASS, P_RHO0, P_C0, P_GAMMA, P_ALPHA, P_NU, P_DELTA, P_G, P_WALL_ALPHA,
 P_DX, N_PRM) = range(13)


# no 'nnan'/'ninf': divergence checks rely on NaN propagating
FASTMATH = {'nsz', 'arcp', 'contract', 'afn', 'reassoc'}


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


@njit(cache=True)
def density_rate(x, v, rho, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, drho_out):
    """drho/dt: continuity with density diffusion, plus the walls' continuity terms."""
    inv_rho = np.empty(x.shape[0])
    prepare_density(rho, inv_rho, drho_out)
    density_rate_pairs(x, v, rho, inv_rho, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs,
                       drho_out)


@njit(cache=True, parallel=True)
def prepare_density(rho, inv_rho, drho_out):
    """density_rate_pairs' inputs: inv_rho = 1/rho and drho_out = 0 (the step fuses this into
    its kick-drift pass: each parallel region costs a fork-join)."""
    for i in prange(rho.shape[0]):
        inv_rho[i] = 1.0 / rho[i]
        drho_out[i] = 0.0


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def density_rate_pairs(x, v, rho, inv_rho, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs,
                       drho_out):
    """density_rate's pair and wall terms, added to drho_out (zeroed by the caller), with
    inv_rho = 1/rho given."""
    n = x.shape[0]
    H = prm[P_H]
    H2 = H * H
    hs = prm[P_HSMOOTH]
    m = prm[P_MASS]
    rho0 = prm[P_RHO0]
    c0 = prm[P_C0]
    delta = prm[P_DELTA]
    g = prm[P_G]
    dcoef = delta * hs * c0 * 2.0 * m
    hyd = rho0 * g / (c0 * c0)      # hydrostatic density gradient (kg/m^4)
    nplanes = planes.shape[0]
    nsl = slab.shape[0] - 1
    for color in range(2):
        for k in prange((nsl - color + 1) // 2):
            sl = color + 2 * k
            for i in range(slab[sl], slab[sl + 1]):
                dr = 0.0
                rhoi = rho[i]
                xi0 = x[i, 0]
                xi1 = x[i, 1]
                xi2 = x[i, 2] if dim == 3 else 0.0
                vi0 = v[i, 0]
                vi1 = v[i, 1]
                vi2 = v[i, 2] if dim == 3 else 0.0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    r0 = xi0 - x[j, 0]
                    r1 = xi1 - x[j, 1]
                    r2 = (xi2 - x[j, 2]) if dim == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    if rr >= H2:
                        continue
                    f = kernel_f(kernel, math.sqrt(rr), H, kc)       # grad_i W = -f r_ij
                    vr = (vi0 - v[j, 0]) * r0 + (vi1 - v[j, 1]) * r1
                    if dim == 3:
                        vr += (vi2 - v[j, 2]) * r2
                    cont = m * f * vr                    # the same for i and j
                    dj = -cont
                    dr -= cont
                    if delta > 0.0:
                        rz = r1 if dim == 2 else r2                  # z_i - z_j
                        diff = rho[j] - rhoi - hyd * rz
                        dr += dcoef * diff * f * inv_rho[j]
                        dj -= dcoef * diff * f * inv_rho[i]
                    drho_out[j] += dj
                n_near = 0
                for kp in range(nplanes):
                    s = signed_distance(planes, kp, x[i], dim)
                    if not (s < H):      # (also skips NaN)
                        continue
                    n_near += 1
                    w0, w1, w2 = wall_velocity(planes, kp, x[i], dim)
                    # 2-D planes carry a zero third normal component, so 3-term dots are exact
                    vn = ((vi0 - w0) * planes[kp, N0] + (vi1 - w1) * planes[kp, N0 + 1]
                          + (vi2 - w2) * planes[kp, N0 + 2])
                    dr -= rhoi * table_lookup(tabs, LAM, s, H) * vn
                if n_near >= 2:
                    acc = np.zeros(5)
                    near = _near_planes(planes, x[i], dim, H)
                    corner_terms(planes, near, near.shape[0], x[i], dim, H,
                                 prm[P_DX], kernel, kc, g, vi0, vi1, vi2, rhoi, 0.0, acc)
                    dr += acc[0]
                drho_out[i] += dr


@njit(cache=True)
def forces(x, v, rho, p, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, a_out, wall_power):
    """Accelerations: pressure, artificial and laminar viscosity, gravity, walls.
    ``wall_power[i]`` receives the power the walls' pressure terms put into particle i (W)."""
    n = x.shape[0]
    inv_rho = np.empty(n)
    pr2 = np.empty(n)
    prepare_forces(rho, p, dim, inv_rho, pr2, a_out)
    forces_pairs(x, v, rho, p, inv_rho, pr2, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs,
                 a_out, wall_power)


@njit(cache=True, inline="always")
def prepare_forces_one(rho, p, dim, inv_rho, pr2, a_out, i):
    r = 1.0 / rho[i]
    inv_rho[i] = r
    pr2[i] = p[i] * r * r
    for d in range(dim):
        a_out[i, d] = 0.0


@njit(cache=True, parallel=True)
def prepare_forces(rho, p, dim, inv_rho, pr2, a_out):
    """forces_pairs' inputs: inv_rho = 1/rho, pr2 = p/rho^2, a_out = 0 (the step fuses this
    into its density update)."""
    for i in prange(rho.shape[0]):
        prepare_forces_one(rho, p, dim, inv_rho, pr2, a_out, i)


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def forces_pairs(x, v, rho, p, inv_rho, pr2, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs,
                 a_out, wall_power):
    """forces' pair, wall and gravity terms, added to a_out (zeroed by the caller), with
    inv_rho = 1/rho and pr2 = p/rho^2 given."""
    n = x.shape[0]
    H = prm[P_H]
    H2 = H * H
    hs = prm[P_HSMOOTH]
    eps = 0.01 * hs * hs
    m = prm[P_MASS]
    c0 = prm[P_C0]
    alpha = prm[P_ALPHA]
    nu = prm[P_NU]
    g = prm[P_G]
    alpha_w = prm[P_WALL_ALPHA]
    av = 2.0 * alpha * c0 * hs     # Pi_ij = -av vr / ((r^2 + eps) (rho_i + rho_j)) for vr < 0
    zi = dim - 1
    nplanes = planes.shape[0]
    nsl = slab.shape[0] - 1
    for color in range(2):
        for k in prange((nsl - color + 1) // 2):
            sl = color + 2 * k
            for i in range(slab[sl], slab[sl + 1]):
                ax = 0.0
                ay = 0.0
                az = 0.0
                rhoi = rho[i]
                pi_r2 = pr2[i]
                xi0 = x[i, 0]
                xi1 = x[i, 1]
                xi2 = x[i, 2] if dim == 3 else 0.0
                vi0 = v[i, 0]
                vi1 = v[i, 1]
                vi2 = v[i, 2] if dim == 3 else 0.0
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    r0 = xi0 - x[j, 0]
                    r1 = xi1 - x[j, 1]
                    r2 = (xi2 - x[j, 2]) if dim == 3 else 0.0
                    rr = r0 * r0 + r1 * r1 + r2 * r2
                    if rr >= H2:
                        continue
                    r = math.sqrt(rr)
                    f = kernel_f(kernel, r, H, kc)       # grad_i W = -f r_ij
                    v0 = vi0 - v[j, 0]
                    v1 = vi1 - v[j, 1]
                    v2 = (vi2 - v[j, 2]) if dim == 3 else 0.0
                    vr = v0 * r0 + v1 * r1 + v2 * r2
                    # artificial viscosity for approaching pairs only, branch-free: about
                    # half the pairs approach, in no order a branch predictor could learn
                    coef = pi_r2 + pr2[j] - av * min(vr, 0.0) / ((rr + eps) * (rhoi + rho[j]))
                    # a_i -= m coef grad_i W = + m coef f r_ij; a_j gets the opposite
                    sc = m * coef * f
                    ax += sc * r0
                    ay += sc * r1
                    az += sc * r2
                    bx = -sc * r0
                    by = -sc * r1
                    bz = -sc * r2
                    if nu > 0.0:
                        lw = nu * m * kernel_lap(kernel, r, H, kc)
                        li = lw * inv_rho[j]
                        lj = lw * inv_rho[i]
                        ax -= li * v0
                        ay -= li * v1
                        az -= li * v2
                        bx += lj * v0
                        by += lj * v1
                        bz += lj * v2
                    a_out[j, 0] += bx
                    a_out[j, 1] += by
                    if dim == 3:
                        a_out[j, 2] += bz
                # --- plane walls (analytic half-space continuation, walls.py) ---
                pw = 0.0
                n_near = 0
                for kp in range(nplanes):
                    s = signed_distance(planes, kp, x[i], dim)
                    if not (s < H):      # (also skips NaN)
                        continue
                    n_near += 1
                    w0, w1, w2 = wall_velocity(planes, kp, x[i], dim)
                    vn = ((vi0 - w0) * planes[kp, N0] + (vi1 - w1) * planes[kp, N0 + 1]
                          + (vi2 - w2) * planes[kp, N0 + 2])
                    # G = (a_w.n) n - g: the ghost region's hydrostatic pressure gradient
                    G_n = wall_accel_n(planes, kp, x[i], dim) + g * planes[kp, N0 + zi]
                    an = (2.0 * pi_r2 * rhoi * table_lookup(tabs, LAM, s, H)
                          + G_n * table_lookup(tabs, PSI, s, H))
                    if vn < 0.0:
                        an -= alpha_w * c0 * hs * hs * 2.0 * vn * table_lookup(tabs, THETA, s, H)
                    # tangential part of G is that of -g: g e_z - (g n_z) n
                    psit = table_lookup(tabs, PSIT, s, H)
                    gt = g * planes[kp, N0 + zi]
                    ax += (an - psit * gt) * planes[kp, N0]
                    ay += (an - psit * gt) * planes[kp, N0 + 1]
                    az += (an - psit * gt) * planes[kp, N0 + 2]
                    if dim == 2:
                        ay += psit * g
                    else:
                        az += psit * g
                    pw += m * an * (planes[kp, N0] * w0 + planes[kp, N0 + 1] * w1
                                    + planes[kp, N0 + 2] * w2)
                if n_near >= 2:
                    acc = np.zeros(5)
                    near = _near_planes(planes, x[i], dim, H)
                    corner_terms(planes, near, near.shape[0], x[i], dim, H,
                                 prm[P_DX], kernel, kc, g, vi0, vi1, vi2, rhoi, p[i], acc)
                    ax += acc[1]
                    ay += acc[2]
                    az += acc[3]
                wall_power[i] = pw
                a_out[i, 0] += ax
                a_out[i, 1] += ay
                if dim == 3:
                    a_out[i, 2] += az
                a_out[i, zi] -= g


@njit(cache=True, parallel=True)
def density_summation(x, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, rho_out):
    """rho_i = sum_j m_j W_ij + rho0 sum_planes Gam(s) (the paper's eq. 5 with the wall's
    missing kernel volume filled in)."""
    n = x.shape[0]
    H = prm[P_H]
    H2 = H * H
    m = prm[P_MASS]
    rho0 = prm[P_RHO0]
    for i in prange(n):
        rho_out[i] = 0.0
    nsl = slab.shape[0] - 1
    for color in range(2):
        for k in prange((nsl - color + 1) // 2):
            sl = color + 2 * k
            for i in range(slab[sl], slab[sl + 1]):
                acc = m * kernel_w(kernel, 0.0, H, kc)
                for jj in range(nnbr[i]):
                    j = nbr[i, jj]
                    rr = 0.0
                    for d in range(dim):
                        t = x[i, d] - x[j, d]
                        rr += t * t
                    if rr < H2:
                        w = m * kernel_w(kernel, math.sqrt(rr), H, kc)
                        acc += w
                        rho_out[j] += w
                n_near = 0
                for kp in range(planes.shape[0]):
                    s = signed_distance(planes, kp, x[i], dim)
                    if s < H:
                        acc += rho0 * table_lookup(tabs, GAM, s, H)
                        n_near += 1
                if n_near >= 2:
                    corr = np.zeros(5)
                    near = _near_planes(planes, x[i], dim, H)
                    corner_terms(planes, near, near.shape[0], x[i], dim, H,
                                 prm[P_DX], kernel, kc, 0.0, 0.0, 0.0, 0.0, rho0, 0.0, corr)
                    acc += rho0 * corr[4]
                rho_out[i] += acc
