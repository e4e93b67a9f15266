"""Hydrostatic tank (docs/physics.md, "Hydrostatics"): floor pressure, flat surface, fluid at rest."""
import math

import numpy as np
import pytest

from solver import Simulation, scenes

RHO0, G = 1000.0, 9.81


@pytest.fixture(scope="module")
def settled():
    d = 0.3
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=d / 30, depth=d, length=0.6))
    sim.advance(2.0)                       # settling of the initial lattice
    return sim, d


def top_particle_heights(sim, n_bins=12):
    x, z = sim.particles.x[:, 0], sim.particles.x[:, -1]
    e = np.linspace(x.min(), x.max() + 1e-9, n_bins + 1)
    k = np.searchsorted(e, x, side="right") - 1
    return np.array([z[k == b].max() for b in range(n_bins)])


def test_hydrostatic_tank_10s(settled):
    sim, d = settled
    dx = sim.scene.dx
    vmax = 0.0
    t_end = sim.time + 10.0
    fits = []
    while sim.time < t_end - 1e-9:
        sim.advance(0.25)
        vmax = max(vmax, float(np.sqrt((sim.particles.v ** 2).sum(axis=1)).max()))
        st = sim.state
        m = st.x[:, -1] < 0.8 * d
        fits.append(np.polyfit(st.x[m, -1], st.p[m], 1))
    # max speed below 1 % of sqrt(g d) over the 10 s
    assert vmax < 0.01 * math.sqrt(G * d), vmax / math.sqrt(G * d)
    # surface flat within 0.25 dx: every column's top particle at the same height
    top = top_particle_heights(sim)
    assert top.max() - top.min() < 0.25 * dx
    # floor pressure within 2 % of rho0 g d: linear fit of p(z) away from the surface,
    # averaged over the 40 samples (acoustic noise of the weakly compressible model)
    slope, p_floor = np.mean(fits, axis=0)
    assert p_floor == pytest.approx(RHO0 * G * d, rel=0.02)
    assert -slope == pytest.approx(RHO0 * G, rel=0.03)
    assert sim.collisions == 0                 # the wall terms hold the fluid, not the safety net


def test_hydrostatic_3d_short():
    """3-D tank (walls on four sides, edges and corners): starts and stays at rest."""
    d = 0.1
    sim = Simulation(scenes.hydrostatic_tank(dim=3, dx=d / 10, depth=d, length=0.15, width=0.1))
    sim.advance(0.5)
    st = sim.state
    assert np.sqrt((st.v ** 2).sum(axis=1)).max() < 0.02 * math.sqrt(G * d)
    m = st.x[:, -1] < 0.7 * d
    slope, p_floor = np.polyfit(st.x[m, -1], st.p[m], 1)
    assert p_floor == pytest.approx(RHO0 * G * d, rel=0.05)
