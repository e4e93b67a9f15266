"""Moving walls: momentum transfer, energy balance, no leaks; wall tables."""
import numpy as np
import pytest

from solver import validation
from solver.kernels import WENDLAND, kernel_constants, kernel_f
from solver.walls import LAM, N_TABLE, wall_tables


def test_wall_table_complements_lattice():
    """For a lattice particle at s = dx/2, the LAM table equals the mirror lattice's sum."""
    dx, H = 0.01, 0.03
    c = kernel_constants(WENDLAND, 2, H)
    tab = wall_tables(WENDLAND, 2, H, c, H / 2, dx)
    s = 0.5 * dx
    lam_lattice = 0.0
    for m in range(5):
        rn = s + (m + 0.5) * dx
        for j in range(-5, 6):
            r = np.hypot(rn, j * dx)
            lam_lattice += kernel_f(WENDLAND, r, H, c) * rn * dx * dx
    k = s / H * (N_TABLE - 1)
    lam_tab = np.interp(k, np.arange(N_TABLE), tab[LAM])
    assert lam_tab == pytest.approx(lam_lattice, rel=5e-3)
    assert tab[LAM, -1] == 0.0


def test_wall_carries_fluid_and_balances_energy():
    r = validation.moving_wall(speed=0.1)
    assert r["speed_ratio"] == pytest.approx(1.0, rel=0.05)
    # the wall's work becomes kinetic + potential energy, less a little dissipation
    assert 0.9 <= r["energy_ratio"] <= 1.05
    assert r["behind_wall"] == 0
