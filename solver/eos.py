"""Equations of state for weakly compressible SPH.

``LINEAR``: ``p = c0^2 (rho - rho0)`` -- the source paper's eq. 15 in its corrected form
``p = k (rho - rho0)`` (docs/physics.md, "The source paper"), with the stiffness tied to the sound speed, ``k = c0^2``.

``TAIT``: ``p = B ((rho/rho0)^gamma - 1)``, ``B = rho0 c0^2 / gamma``, ``gamma = 7``
(Becker & Teschner 2007, the paper's reference [1]; Monaghan 1994).

Both have ``dp/drho = c0^2`` at ``rho0``. The simulation floors either at
``tension_floor`` (the tension of a 2 % density deficit).
"""
import numpy as np
from numba import njit, prange

LINEAR = 0
TAIT = 1
EOS = {"linear": LINEAR, "tait": TAIT}
TENSION_DEFICIT = 0.02   # density deficit (fraction of rho0) whose tension is the most allowed
SPRAY_DEFICIT = 0.05     # beyond this deficit a particle has detached (spray): no tension


@njit(cache=True, inline="always")
def pressure(eos, rho, rho0, c0, gamma):
    if eos == TAIT:
        B = rho0 * c0 * c0 / gamma
        r = rho / rho0
        if gamma == 7.0:             # the usual exponent: 4 multiplications instead of pow
            r2 = r * r
            return B * (r2 * r2 * r2 * r - 1.0)
        return B * (r ** gamma - 1.0)
    return c0 * c0 * (rho - rho0)


@njit(cache=True, inline="always")
def hydrostatic_density_gradient(eos, rho, rho0, c0, gamma, g):
    """|d rho / d z| of fluid at rest at density rho: rho g / c(rho)^2 (kg/m^4), with the
    local sound speed c^2 = dp/drho (Tait: c0^2 (rho/rho0)^(gamma - 1); linear: c0^2). At
    the 3.6 % compression of a tank's floor with c0 = 5 sqrt(g d) the Tait value is 16 %
    below the linear rho0 g / c0^2. Detached spray (more than ``SPRAY_DEFICIT`` below rho0)
    stands at rest nowhere: it takes the value at that deficit (the Tait value grows as
    rho^(1 - gamma), ~1e5 times the bulk's at 0.1 rho0, and in the density diffusion's
    hydrostatic correction it drove a spray particle's density up without bound)."""
    rho = max(rho, (1.0 - SPRAY_DEFICIT) * rho0)
    if eos == TAIT:
        r = rho / rho0
        if gamma == 7.0:
            r2 = r * r
            rg = r2 * r2 * r2
        else:
            rg = r ** (gamma - 1.0)
        return rho * g / (c0 * c0 * rg)
    return rho * g / (c0 * c0)


@njit(cache=True, inline="always")
def floored_pressure(eos, rho, rho0, c0, gamma, p_min):
    """pressure(rho) with the tension floor ``p_min`` (``tension_floor``); with p_min < 0 a
    particle more than ``SPRAY_DEFICIT`` below rho0 has detached and carries no tension at
    all (tension between spray particles only clumps them: a 2-D double dam break at dx = 2
    cm formed a 4-particle cluster spinning at > c0). p_min = 0 clamps all tension."""
    pi = pressure(eos, rho, rho0, c0, gamma)
    if pi >= 0.0:
        return pi
    if p_min < 0.0 and rho < (1.0 - SPRAY_DEFICIT) * rho0:
        return 0.0
    return max(pi, p_min)


@njit(cache=True, parallel=True)
def pressure_all(eos, rho, rho0, c0, gamma, p_min, p):
    """p[i] = floored_pressure(rho[i]) (``Simulation`` sets p_min = ``tension_floor``; 0 with
    density summation)."""
    for i in prange(rho.shape[0]):
        p[i] = floored_pressure(eos, rho[i], rho0, c0, gamma, p_min)


def tension_floor(rho0, c0, deficit=TENSION_DEFICIT):
    """The most tension the fluid may carry (Pa, negative): that of a density ``deficit``
    below rho0, -deficit rho0 c0^2. Weakly compressible SPH has no cavitation: an isolated
    splash particle's continuity density can fall to a fraction of rho0, and the Tait
    tension, up to -rho0 c0^2 / gamma, then pulls it back at several times c0 (2-D dam break
    into the far wall at a/dx = 12; a 3-D splash glued to a side wall). The floor keeps the
    tension of the bulk (density errors of ~1 %) and caps the rest."""
    return -deficit * rho0 * c0 * c0


def density_from_pressure(eos, p, rho0, c0, gamma):
    """Inverse EOS (numpy): the density that gives pressure p (used for hydrostatic start)."""
    p = np.asarray(p, dtype=np.float64)
    if eos == TAIT:
        B = rho0 * c0 * c0 / gamma
        return rho0 * np.power(1.0 + p / B, 1.0 / gamma)
    return rho0 + p / (c0 * c0)
