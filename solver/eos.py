"""Equations of state for weakly compressible SPH.

``LINEAR``: ``p = c0^2 (rho - rho0)`` -- the source paper's eq. 15 in its corrected form
``p = k (rho - rho0)`` (physics.md section 8), with the stiffness tied to the sound speed, ``k = c0^2``.

``TAIT``: ``p = B ((rho/rho0)^gamma - 1)``, ``B = rho0 c0^2 / gamma``, ``gamma = 7``
(Becker & Teschner 2007, the paper's reference [1]; Monaghan 1994).

Both have ``dp/drho = c0^2`` at ``rho0``.
"""
import numpy as np
from numba import njit

LINEAR = 0
TAIT = 1
EOS = {"linear": LINEAR, "tait": TAIT}


@njit(cache=True, inline="always")
def pressure(eos, rho, rho0, c0, gamma):
    if eos == TAIT:
        B = rho0 * c0 * c0 / gamma
        return B * ((rho / rho0) ** gamma - 1.0)
    return c0 * c0 * (rho - rho0)


@njit(cache=True)
def pressure_all(eos, rho, rho0, c0, gamma, clamp_negative, p):
    """p[i] = pressure(rho[i]); negative pressure clamped to 0 if ``clamp_negative``."""
    for i in range(rho.shape[0]):
        pi = pressure(eos, rho[i], rho0, c0, gamma)
        if clamp_negative and pi < 0.0:
            pi = 0.0
        p[i] = pi


def density_from_pressure(eos, p, rho0, c0, gamma):
    """Inverse EOS (numpy): the density that gives pressure p (used for hydrostatic start)."""
    p = np.asarray(p, dtype=np.float64)
    if eos == TAIT:
        B = rho0 * c0 * c0 / gamma
        return rho0 * np.power(1.0 + p / B, 1.0 / gamma)
    return rho0 + p / (c0 * c0)
