"""Dam break against Martin & Moyce (1952), n^2 = 2 (physics.md section 5)."""
import math

import numpy as np
import pytest

from solver import Simulation, scenes
from solver.diagnostics import front_position, martin_moyce

SHIFT = 0.175   # gate-opening time shift of simulated T (stated in the reference CSV)


def test_dam_break_front_martin_moyce():
    sc = scenes.dam_break(dim=2)               # a = 0.05715 m, 2a high, dx = a/20
    a = sc.meta["column_width"]
    sim = Simulation(sc)
    T_ref, Z_ref = martin_moyce()
    tscale = math.sqrt(2 * 9.81 / a)
    t_end = (T_ref.max() + 0.1) / tscale
    T, Z = [0.0], [front_position(sim) / a]
    while sim.time < t_end:
        sim.advance(t_end / 150)
        T.append(sim.time * tscale)
        Z.append(front_position(sim) / a)
    Zs = np.interp(T_ref - SHIFT, T, Z)
    rms = math.sqrt(np.mean(((Zs - Z_ref) / Z_ref) ** 2))
    assert rms <= 0.10, rms
    # unshifted, the front may run ahead, but not by much more
    Z0 = np.interp(T_ref, T, Z)
    assert math.sqrt(np.mean(((Z0 - Z_ref) / Z_ref) ** 2)) <= 0.15
    # Ritter's 2 sqrt(g b) is an upper bound on the front speed
    b = sc.meta["column_height"]
    speed = np.gradient(np.array(Z) * a, np.array(T) / tscale)
    assert np.max(speed[5:]) < 2 * math.sqrt(9.81 * b)
