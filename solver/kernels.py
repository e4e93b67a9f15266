"""Smoothing kernels, 2-D and 3-D, all written with the support radius ``H`` (W = 0 for r >= H).

Two kernel *sets* are provided; a set gives the three functions the solver needs:

* ``W(r)``   -- the kernel (density summation, wall volume integrals, diagnostics);
* ``F(r)``   -- the gradient factor, ``grad_i W(r_ij) = -F(r) * r_ij`` with ``F = -W'(r)/r >= 0``
  (pressure, continuity, artificial viscosity, density diffusion);
* ``L(r)``   -- the Laplacian weight, ``lap(v)_i = sum_j V_j (v_j - v_i) L(r_ij)`` (laminar viscosity).

``MULLER``: the source paper's set (Mueller et al. 2003; paper eqs. 13, 18, 20) with the
corrections of docs/physics.md ("The source paper"): poly6 ``(H^2 - r^2)^3`` for W, the spiky gradient for F and the
viscosity-kernel Laplacian for L, each with its own 2-D and 3-D constant.

``WENDLAND``: Wendland C2, ``W = C (1 - q)^4 (1 + 4q)``, ``q = r/H`` (Dehnen & Aly 2012), with
``F`` from its exact derivative and Morris' Laplacian ``L = 2F`` (Morris et al. 1997), which is
second-order consistent in 2-D and 3-D. Wendland is the default: no pairing instability and a
smooth gradient at r -> 0.

All functions are Numba ``njit`` scalars, so the hot loop and the tests call the same code.
"""
import math
from collections import namedtuple

import numpy as np
from numba import njit

WENDLAND = 0
MULLER = 1
KERNELS = {"wendland": WENDLAND, "muller": MULLER}

# what the Numba passes get: the kernel id, its support radius H (m) and kernel_constants(...)
Kernel = namedtuple("Kernel", "kind H c")


def make_kernel(name, dim, H):
    """The ``Kernel`` tuple for kernel ``name`` (a key of KERNELS) in ``dim`` dimensions."""
    if name not in KERNELS:
        raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got {name!r}")
    kind = KERNELS[name]
    return Kernel(kind, float(H), kernel_constants(kind, dim, H))


def kernel_constants(kernel, dim, H):
    """Constants ``(cW, cF, cL, 1/H)`` for kernel id ``kernel`` in ``dim`` dimensions.

    Computed once per simulation, so the hot loop does no transcendental work.
    """
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    if not H > 0:
        raise ValueError(f"support radius H must be > 0, got {H!r}")
    if kernel == WENDLAND:
        cW = 7.0 / (math.pi * H**2) if dim == 2 else 21.0 / (2.0 * math.pi * H**3)
        cF = 20.0 * cW / H**2
        cL = 2.0 * cF
    elif kernel == MULLER:
        if dim == 2:
            cW = 4.0 / (math.pi * H**8)          # poly6, 2-D
            cF = 30.0 / (math.pi * H**5)         # spiky gradient, 2-D
            cL = 40.0 / (math.pi * H**5)         # viscosity Laplacian, 2-D
        else:
            cW = 315.0 / (64.0 * math.pi * H**9)  # paper eq. 13, with ||r||^2
            cF = 45.0 / (math.pi * H**6)          # paper eq. 18
            cL = 45.0 / (math.pi * H**6)          # paper eq. 20
    else:
        raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got id {kernel!r}")
    return np.array([cW, cF, cL, 1.0 / H], dtype=np.float64)


@njit(cache=True, inline="always")
def kernel_w(kernel, r, H, c):
    """W(r) for support radius H and constants c = kernel_constants(...)."""
    if r >= H:
        return 0.0
    if kernel == WENDLAND:
        q = r * c[3]
        t = 1.0 - q
        return c[0] * t * t * t * t * (1.0 + 4.0 * q)
    d = H * H - r * r
    return c[0] * d * d * d


@njit(cache=True, inline="always")
def kernel_f(kernel, r, H, c):
    """Gradient factor F(r) = -W'(r)/r >= 0, so grad_i W_ij = -F r_ij."""
    if r >= H:
        return 0.0
    if kernel == WENDLAND:
        t = 1.0 - r * c[3]
        return c[1] * t * t * t
    t = H - r
    return c[1] * t * t / max(r, 1e-6 * H)


@njit(cache=True, inline="always")
def kernel_f_free(kernel, r, H, c):
    """``kernel_f`` without the branch at r = H (0 beyond it through max(., 0)): for pair
    loops over Verlet lists, where about 30 % of the listed pairs lie beyond H in no order a
    branch predictor could learn."""
    if kernel == WENDLAND:
        t = max(1.0 - r * c[3], 0.0)
        return c[1] * t * t * t
    t = max(H - r, 0.0)
    return c[1] * t * t / max(r, 1e-6 * H)


@njit(cache=True, inline="always")
def kernel_lap(kernel, r, H, c):
    """Laplacian weight L(r) >= 0: lap(v)_i = sum_j V_j (v_j - v_i) L(r_ij)."""
    if r >= H:
        return 0.0
    if kernel == WENDLAND:
        t = 1.0 - r * c[3]
        return c[2] * t * t * t
    return c[2] * (H - r)


@njit(cache=True)
def spiky_w(r, H, dim):
    """The spiky kernel itself (its gradient is the MULLER set's F); used by the tests."""
    if r >= H:
        return 0.0
    t = H - r
    if dim == 2:
        return 10.0 / (math.pi * H**5) * t * t * t
    return 15.0 / (math.pi * H**6) * t * t * t
