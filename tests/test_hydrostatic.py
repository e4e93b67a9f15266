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


@pytest.mark.parametrize("eos", ["tait", "linear"])
def test_local_hydrostatic_gradient_matches_the_equation_of_state(eos):
    """The delta-SPH term's hydrostatic correction uses the local gradient |drho/dz| =
    rho g / c(rho)^2 of fluid at rest (docs/physics.md, "The WCSPH scheme"): it must equal a
    finite difference of the equation of state's own hydrostatic profile rho(p(z)) to 1e-6,
    also at the 4 % compression of the fast preset's floor, where the linearised rho0 g / c0^2
    is ~20 % off for the Tait fluid (asserted, so the check can tell them apart)."""
    from solver.eos import EOS, density_from_pressure, hydrostatic_density_gradient
    c0 = 5.0 * math.sqrt(G * 0.3)
    code = EOS[eos]
    for depth in (0.0, 0.15, 0.3):
        p = RHO0 * G * depth
        rho = float(density_from_pressure(code, p, RHO0, c0, 7.0))
        dp = 1e-3 * RHO0 * G                    # 1 mm of water
        drho_dp = float(density_from_pressure(code, p + dp, RHO0, c0, 7.0)
                        - density_from_pressure(code, p - dp, RHO0, c0, 7.0)) / (2 * dp)
        exact = rho * G * drho_dp               # |drho/dz| = drho/dp * rho g
        got = hydrostatic_density_gradient(code, rho, RHO0, c0, 7.0, G)
        assert got == pytest.approx(exact, rel=1e-6)
    linearised = RHO0 * G / c0 ** 2
    if eos == "tait":
        assert got < 0.85 * linearised, got / linearised
    else:
        assert got == pytest.approx(linearised * rho / RHO0, rel=1e-12)


@pytest.mark.parametrize("eos", ["tait", "linear"])
def test_initial_lattice_volumes_match_its_density(eos):
    """The initial lattice is compressed to the scheme's own hydrostatic density
    (solver.lattice): each row keeps its mass, so the bottom row's pressure is the weight of
    the rows above it, rho0 g (d - dx/2), to round-off, and the spacing between rows equals
    the volume m / rho of their particles (to 2e-5 relative: the trapezoid of the two rows'
    densities against the exact integral) at the fast preset's c0 = 5 sqrt(g d)."""
    d, dx = 0.3, 0.03
    sc = scenes.hydrostatic_tank(dim=2, dx=dx, depth=d, length=0.3,
                                 scheme={"c0_factor": 5.0, "eos": eos})
    sim = Simulation(sc)
    st = sim.state
    col = np.abs(st.x[:, 0] - st.x[:, 0].min()) < 1e-9
    z, rho, p = st.x[col, -1], st.rho[col], st.p[col]
    o = np.argsort(z)
    z, rho, p = z[o], rho[o], p[o]
    assert p[0] == pytest.approx(RHO0 * G * (d - 0.5 * dx), rel=1e-12)
    spacing = np.diff(z)
    volume = 0.5 * (1.0 / rho[1:] + 1.0 / rho[:-1]) * RHO0 * dx   # per unit area of a row
    assert np.allclose(spacing, volume, rtol=2e-5, atol=0), np.max(np.abs(spacing / volume - 1))
    assert spacing[0] < 0.97 * dx                # compressed: the check sees the compression


def test_local_hydrostatic_gradient_follows_the_particles_through_a_reorder():
    """The drift writes each particle's hydrostatic gradient before a neighbour-list rebuild
    may reorder the particles by cell; the array must be reordered with them (a carried
    array), or the continuity pass reads another particle's gradient for a step. Turning the
    fluid upside down reorders every particle (so a misplaced gradient would be another
    row's: 1.6 % apart per row at c0 = 5 sqrt(g d)); afterwards each stored gradient must
    still be that of the particle's own density (to 2e-3: the density moved on by one step's
    update since the drift computed it)."""
    from solver.eos import EOS, hydrostatic_density_gradient
    sc = scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=0.6,
                                 scheme={"c0_factor": 5.0})
    sim = Simulation(sc)
    sim.step()
    sa = sim.scheme_arrays()
    pid_before = sim.particles.pid.copy()
    sa.x[:, -1] = 0.3 - sa.x[:, -1]
    sim.rebuild_neighbours()
    assert not np.array_equal(sim.particles.pid, pid_before)      # the order did change
    st = sim.scheme
    want = [hydrostatic_density_gradient(EOS["tait"], float(r), RHO0, st.c0, 7.0, G)
            for r in sim.particles.rho]
    assert np.allclose(st.hyd, want, rtol=2e-3, atol=0), np.max(np.abs(st.hyd / want - 1))
