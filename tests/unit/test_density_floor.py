"""The floor under the continuity density (``wcsph.RHO_FLOOR``)."""
import numpy as np

from solver import Simulation, scenes
from solver.schemes import wcsph


def test_density_stops_at_its_floor_and_nan_passes():
    """A detached particle whose neighbours spread apart loses continuity density at a rate
    that does not scale with its density, so without a floor it passes zero (the 3-D dam
    break into a corner at 3.07 s, docs/results.md "A film particle's density"). The update
    stops it at RHO_FLOOR rho0, leaves every other particle at rho + dt drho exactly, and
    lets a NaN through to the divergence checks."""
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=0.05))
    st = sim.scheme
    fl = st.fluid()
    rho0 = sim.scene.physics.rho0
    rng = np.random.default_rng(0)
    fl.drho[:] = rng.normal(0.0, 50.0, sim.n)
    fl.drho[0] = -1e9                     # would take it far below zero
    fl.drho[1] = np.nan
    dt = 1e-3
    expect = fl.rho + dt * fl.drho
    wcsph.update_density_pressure(fl, st.params, dt, sim.dim)
    assert fl.rho[0] == wcsph.RHO_FLOOR * rho0
    assert np.isnan(fl.rho[1])
    np.testing.assert_array_equal(fl.rho[2:], expect[2:])
    assert np.isfinite(fl.inv_rho[0]) and fl.inv_rho[0] == 1.0 / (wcsph.RHO_FLOOR * rho0)
