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

from numba import njit, prange

from .eos import floored_pressure, pressure_all
from .neighbors import permute, permute_rows, slab_starts, sort_by_cell
from .physics import (P_C0, P_GAMMA, P_MASS, P_RHO0, density_rate_pairs, density_summation, forces,
                      forces_pairs, prepare_forces_one)
from .walls import collide_one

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


@njit(cache=True)
def sort_state(x, v, rho, drho, inv_rho, a, pid, lo, inv_cell, ncell, dim, cell_of, cell_start,
               order, buf2, buf1, ibuf, slab):
    """Counting-sort the particles by cell, reorder the state arrays (and the kick-drift's
    inv_rho) to match, and find the slabs' index ranges."""
    sort_by_cell(x, lo, inv_cell, ncell, dim, cell_of, cell_start, order)
    slab_starts(cell_start, ncell, slab)
    permute_rows(x, order, buf2)
    permute_rows(v, order, buf2)
    permute_rows(a, order, buf2)
    permute(rho, order, buf1)
    permute(drho, order, buf1)
    permute(inv_rho, order, buf1)
    permute(pid, order, ibuf)


@njit(cache=True)
def evaluate(x, v, rho, p, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, eos, p_min, a,
             wall_power):
    """Pressure from density, then the accelerations."""
    pressure_all(eos, rho, prm[P_RHO0], prm[P_C0], prm[P_GAMMA], p_min, p)
    forces(x, v, rho, p, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, a, wall_power)


@njit(cache=True, parallel=True)
def kick_drift(x, v, a, x_ref, dt, dim, planes, s_min, c_r, mass, stats, rho, inv_rho, drho):
    """Half kick, drift, collisions with the planes (already at t + dt), and the inputs of
    the density pass (inv_rho = 1/rho, drho = 0), in one parallel pass. Returns the largest
    displacement since the last neighbour-list build."""
    half = 0.5 * dt
    d2max = 0.0
    n_hit = 0
    work = 0.0
    for i in prange(x.shape[0]):
        for d in range(dim):
            v[i, d] += half * a[i, d]
            x[i, d] += dt * v[i, d]
        h, w = collide_one(x, v, i, planes, dim, s_min, c_r, mass)
        inv_rho[i] = 1.0 / rho[i]
        drho[i] = 0.0
        n_hit += h
        work += w
        d2 = 0.0
        for d in range(dim):
            t = x[i, d] - x_ref[i, d]
            d2 += t * t
        d2max = max(d2max, d2)
    stats[S_NHIT] = n_hit
    stats[S_IMPULSE_WORK] = work
    return math.sqrt(d2max)


@njit(cache=True, parallel=True)
def update_density_pressure(rho, drho, dt, eos, rho0, c0, gamma, p_min, p, dim, inv_rho, pr2, a):
    """rho += dt drho, p = floored_pressure(rho), and the inputs of the force pass (inv_rho,
    p/rho^2, a = 0), in one parallel pass."""
    for i in prange(rho.shape[0]):
        r = rho[i] + dt * drho[i]
        rho[i] = r
        p[i] = floored_pressure(eos, r, rho0, c0, gamma, p_min)
        prepare_forces_one(rho, p, dim, inv_rho, pr2, a, i)


@njit(cache=True, parallel=True)
def kick_absorb_check(x, v, a, rho, wall_power, absorber, dt, dim, mass, tank_lo, tank_hi,
                      margin, stats):
    """Closing half kick, the absorbing zone (v *= exp(-sigma(x) dt), sigma = sigma_max
    ((x - x0)/(x1 - x0))^2), the step's statistics and the divergence check (first particle
    with a non-finite state or outside the tank; the vertical top is open), in one parallel
    pass. The state update is per particle, so it is the same for any thread count."""
    n = x.shape[0]
    half = 0.5 * dt
    x0 = absorber[0]
    x1 = absorber[1]
    smax = absorber[2]
    removed = 0.0
    vmax2 = 0.0
    amax2 = 0.0
    power = 0.0
    bad = n
    for i in prange(n):
        s_v = 0.0
        s_a = 0.0
        for d in range(dim):
            v[i, d] += half * a[i, d]
            s_a += a[i, d] * a[i, d]
        if smax > 0.0 and x[i, 0] > x0:
            q = min((x[i, 0] - x0) / (x1 - x0), 1.0)
            f = math.exp(-smax * q * q * dt)
            v2 = 0.0
            for d in range(dim):
                v2 += v[i, d] * v[i, d]
                v[i, d] *= f
            removed += 0.5 * mass * v2 * (1.0 - f * f)
        ok = math.isfinite(rho[i])
        for d in range(dim):
            s_v += v[i, d] * v[i, d]
            ok = ok and math.isfinite(x[i, d]) and math.isfinite(v[i, d])
            ok = ok and x[i, d] >= tank_lo[d] - margin
            if d < dim - 1:
                ok = ok and x[i, d] <= tank_hi[d] + margin
        if not ok:
            bad = min(bad, i)
        vmax2 = max(vmax2, s_v)
        amax2 = max(amax2, s_a)
        power += wall_power[i]
    stats[S_ABSORBED] = removed
    stats[S_VMAX] = math.sqrt(vmax2)
    stats[S_AMAX] = math.sqrt(amax2)
    stats[S_WALL_POWER] = power
    stats[S_BAD] = bad if bad < n else -1


@njit(cache=True)
def density_force_kick(x, v, rho, drho, a, p, wall_power, nbr, nnbr, slab, dt, dim, kernel, kc, prm,
                       planes, tabs, eos, p_min, summation, absorber, tank_lo, tank_hi, margin,
                       stats, inv_rho, pr2):
    """Density at the new positions, pressure, forces, half kick, absorber, divergence checks.
    With the continuity density, kick_drift has filled inv_rho and zeroed drho: a step is
    then 7 parallel regions (kick-drift, 2 density colours, density update, 2 force colours,
    closing kick), each a fork-join that costs ~1 % of a step at 5,000 particles."""
    if summation:
        density_summation(x, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, rho)
        pressure_all(eos, rho, prm[P_RHO0], prm[P_C0], prm[P_GAMMA], p_min, p)
        forces(x, v, rho, p, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs, a, wall_power)
    else:
        density_rate_pairs(x, v, rho, inv_rho, nbr, nnbr, slab, dim, kernel, kc, prm, planes, tabs,
                           drho)
        update_density_pressure(rho, drho, dt, eos, prm[P_RHO0], prm[P_C0], prm[P_GAMMA], p_min, p,
                                dim, inv_rho, pr2, a)
        forces_pairs(x, v, rho, p, inv_rho, pr2, nbr, nnbr, slab, dim, kernel, kc, prm, planes,
                     tabs, a, wall_power)
    kick_absorb_check(x, v, a, rho, wall_power, absorber, dt, dim, prm[P_MASS], tank_lo, tank_hi,
                      margin, stats)
