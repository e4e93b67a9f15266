"""Leapfrog (kick-drift-kick) time integration with an adaptive time step.

The paper's section 5.1 calls leapfrog implicit Euler; it is an explicit, second-order,
symplectic scheme (physics.md section 8). The density is advanced like a position, from the
half-step velocity, so the acoustic subsystem (rho, v) is leapfrogged too:

    v_1/2   = v_n + dt/2 a_n
    x_n+1   = x_n + dt v_1/2                       (then collisions with the planes at t_n+1)
    rho_n+1 = rho_n + dt drho(x_n+1, v_1/2)        (or density summation at x_n+1)
    a_n+1   = forces(x_n+1, v_1/2, rho_n+1)
    v_n+1   = v_1/2 + dt/2 a_n+1

Neighbour lists are rebuilt between the drift and the density update when a particle has
moved more than half the list skin (``Simulation._step``). The time step is the minimum of the
named limits of physics.md section 7 (``time_step``).
"""
import math

import numpy as np
from numba import njit, prange

from .eos import pressure_all
from .neighbors import permute, permute_rows, sort_by_cell
from .physics import P_C0, P_GAMMA, P_MASS, P_RHO0, density_rate, density_summation, forces
from .walls import collide

# the stats vector the step kernels fill
S_VMAX, S_AMAX, S_NHIT, S_WALL_POWER, S_IMPULSE_WORK, S_BAD, S_ABSORBED, N_STATS = range(8)

CFL = 0.25        # acoustic Courant number (physics.md section 7: 0.2-0.4)
FORCE_CFL = 0.25  # body-force limit factor
VISC_CFL = 0.125  # viscous limit factor


def time_step(h, c0, v_max, a_max, nu, cfl=CFL):
    """Named limits of physics.md section 7; returns (dt, name of the limiting one)."""
    limits = {"acoustic": cfl * h / (c0 + v_max)}
    if a_max > 0:
        limits["body_force"] = FORCE_CFL * math.sqrt(h / a_max)
    if nu > 0:
        limits["viscous"] = VISC_CFL * h * h / nu
    name = min(limits, key=limits.get)
    return limits[name], name


# the O(N) loops stay serial: a parallel launch costs more than they do at flume sizes
@njit(cache=True)
def _kick(v, a, half_dt, dim):
    for i in range(v.shape[0]):
        for d in range(dim):
            v[i, d] += half_dt * a[i, d]


@njit(cache=True)
def _drift(x, v, dt, dim):
    for i in range(x.shape[0]):
        for d in range(dim):
            x[i, d] += dt * v[i, d]


@njit(cache=True)
def _absorb(x, v, absorber, dt, dim, mass):
    """Relaxation zone: v *= exp(-sigma(x) dt), sigma = sigma_max ((x - x0)/(x1 - x0))^2.
    Returns the kinetic energy removed."""
    x0 = absorber[0]
    x1 = absorber[1]
    smax = absorber[2]
    removed = 0.0
    if smax <= 0.0:
        return 0.0
    for i in range(x.shape[0]):
        if x[i, 0] > x0:
            q = min((x[i, 0] - x0) / (x1 - x0), 1.0)
            f = math.exp(-smax * q * q * dt)
            v2 = 0.0
            for d in range(dim):
                v2 += v[i, d] * v[i, d]
                v[i, d] *= f
            removed += 0.5 * mass * v2 * (1.0 - f * f)
    return removed


@njit(cache=True)
def _check(x, v, rho, tank_lo, tank_hi, dim, margin):
    """Index of the first particle with a non-finite state or outside the tank, else -1.
    The vertical top is open (a splash may rise above the walls)."""
    for i in range(x.shape[0]):
        if not math.isfinite(rho[i]):
            return i
        for d in range(dim):
            if not (math.isfinite(x[i, d]) and math.isfinite(v[i, d])):
                return i
            if x[i, d] < tank_lo[d] - margin:
                return i
            if d < dim - 1 and x[i, d] > tank_hi[d] + margin:
                return i
    return -1


@njit(cache=True)
def sort_state(x, v, rho, drho, a, pid, lo, inv_cell, ncell, dim, cell_of, cell_start, order,
               buf2, buf1, ibuf):
    """Counting-sort the particles by cell and reorder the state arrays to match."""
    sort_by_cell(x, lo, inv_cell, ncell, dim, cell_of, cell_start, order)
    permute_rows(x, order, buf2)
    permute_rows(v, order, buf2)
    permute_rows(a, order, buf2)
    permute(rho, order, buf1)
    permute(drho, order, buf1)
    permute(pid, order, ibuf)


@njit(cache=True)
def evaluate(x, v, rho, p, nbr, nnbr, dim, kernel, kc, prm, planes, tabs, eos, clamp, a,
             wall_power):
    """Pressure from density, then the accelerations."""
    pressure_all(eos, rho, prm[P_RHO0], prm[P_C0], prm[P_GAMMA], clamp, p)
    forces(x, v, rho, p, nbr, nnbr, dim, kernel, kc, prm, planes, tabs, a, wall_power)


@njit(cache=True)
def kick_drift(x, v, a, x_ref, dt, dim, planes, s_min, c_r, mass, stats):
    """Half kick, drift, collisions with the planes (already at t + dt). Returns the largest
    displacement since the last neighbour-list build."""
    _kick(v, a, 0.5 * dt, dim)
    _drift(x, v, dt, dim)
    iw = np.zeros(1)
    stats[S_NHIT] = collide(x, v, planes, dim, s_min, c_r, mass, dt, iw)
    stats[S_IMPULSE_WORK] = iw[0]
    d2max = 0.0
    for i in range(x.shape[0]):
        d2 = 0.0
        for d in range(dim):
            t = x[i, d] - x_ref[i, d]
            d2 += t * t
        d2max = max(d2max, d2)
    return math.sqrt(d2max)


@njit(cache=True)
def density_force_kick(x, v, rho, drho, a, p, wall_power, nbr, nnbr, dt, dim, kernel, kc, prm,
                       planes, tabs, eos, clamp, summation, absorber, tank_lo, tank_hi, margin,
                       stats):
    """Density at the new positions, forces, half kick, absorber, divergence checks."""
    if summation:
        density_summation(x, nbr, nnbr, dim, kernel, kc, prm, planes, tabs, rho)
    else:
        density_rate(x, v, rho, nbr, nnbr, dim, kernel, kc, prm, planes, tabs, drho)
        for i in range(x.shape[0]):
            rho[i] += dt * drho[i]
    evaluate(x, v, rho, p, nbr, nnbr, dim, kernel, kc, prm, planes, tabs, eos, clamp, a,
             wall_power)
    _kick(v, a, 0.5 * dt, dim)
    stats[S_ABSORBED] = _absorb(x, v, absorber, dt, dim, prm[P_MASS])
    summarize(v, a, wall_power, dim, stats)
    stats[S_BAD] = _check(x, v, rho, tank_lo, tank_hi, dim, margin)


@njit(cache=True)
def summarize(v, a, wall_power, dim, stats):
    vmax2 = 0.0
    amax2 = 0.0
    power = 0.0
    for i in range(v.shape[0]):
        s_v = 0.0
        s_a = 0.0
        for d in range(dim):
            s_v += v[i, d] * v[i, d]
            s_a += a[i, d] * a[i, d]
        vmax2 = max(vmax2, s_v)
        amax2 = max(amax2, s_a)
        power += wall_power[i]
    stats[S_VMAX] = math.sqrt(vmax2)
    stats[S_AMAX] = math.sqrt(amax2)
    stats[S_WALL_POWER] = power
