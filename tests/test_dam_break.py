"""Dam break against Martin & Moyce (1952), n^2 = 2 (docs/physics.md, "Dam break")."""
import math

import numpy as np

from solver import scenes, validation
from solver.diagnostics import martin_moyce

SHIFT = 0.175   # gate-opening time shift of simulated T (stated in the reference CSV)


def test_dam_break_front_martin_moyce():
    r = validation.dam_break(dim=2, shift=SHIFT)       # a = 0.05715 m, 2a high, dx = a/20
    assert r["error"] <= 0.10, r["error"]
    T_ref, Z_ref = martin_moyce()
    T, Z, a, b = r["T"], r["Z"], r["a"], r["b"]
    # unshifted, the front may run ahead, but not by much more
    Z0 = np.interp(T_ref, T, Z)
    assert math.sqrt(np.mean(((Z0 - Z_ref) / Z_ref) ** 2)) <= 0.15
    # Ritter's 2 sqrt(g b) is an upper bound on the front speed
    tscale = math.sqrt(2 * 9.81 / a)
    speed = np.gradient(Z * a, T / tscale)
    assert np.max(speed[5:]) < 2 * math.sqrt(9.81 * b)


def test_dam_break_front_3d_channel():
    """3-D: a full-width column in a channel 2a wide, a/dx = 10 (4,000 particles). The flow is
    2-D across the frictionless side walls, so the front must match the same data: this checks
    the side walls and the floor-wall edge terms under a surge."""
    r = validation.dam_break(dim=3, dx=scenes.MARTIN_MOYCE_A / 10, shift=SHIFT)
    assert r["error"] <= 0.10, r["error"]
