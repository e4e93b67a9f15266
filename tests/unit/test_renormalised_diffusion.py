"""The delta-SPH diffusion with renormalised density gradients (Antuono et al. 2010;
``WCSPH.diffusion_correction="renormalised"``): the force pass leaves the gradient of any
linear density field exactly, also at the free surface and the walls where the support is
cut; the diffusion then vanishes for that field (the hydrostatic correction removes only the
vertical hydrostatic part); it conserves volume; spray falls back to the hydrostatic
gradient; and bad settings are refused."""
import numpy as np
import pytest

from solver import Simulation, scenes
from solver.schemes import wcsph

FAST = {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.005, "delta": 0.05}


def _tank(dim, correction):
    sc = scenes.hydrostatic_tank(dim=dim, dx=0.03 if dim == 2 else 0.04,
                                 scheme={**FAST, "diffusion_correction": correction})
    sim = Simulation(sc)
    sim.advance(0.01)       # a few steps: a lattice with a cut support at surface and walls
    return sim


def _diffusion(sim, rho):
    """drho/dt of the fluid pairs alone (v = 0, no walls) for the density field ``rho``, with
    the gradient the force pass leaves for it."""
    st = sim.scheme
    fl = st.fluid()
    fl.rho[:] = rho
    fl.v[:] = 0.0
    wcsph.pressure_prepare(fl, st.params, sim.dim)
    wcsph.force_pass(fl, sim.neighbours, sim.kernel, sim.walls, st.params, sim.dim)
    fl.inv_rho[:] = 1.0 / fl.rho
    fl.drho[:] = 0.0
    no_walls = sim.walls._replace(planes=np.ascontiguousarray(sim.walls.planes[:0]))
    wcsph.continuity_pass(fl, sim.neighbours, sim.kernel, no_walls, st.params, sim.dim)
    return fl.drho.copy()


@pytest.mark.parametrize("dim", [2, 3])
def test_linear_field_gradient_exact_and_diffusion_vanishes(dim):
    sim = _tank(dim, "renormalised")
    x = sim.scheme.fluid().x
    G = np.array([3.0, -2.0, 5.0][:dim])          # kg/m^4, not hydrostatic
    drho = _diffusion(sim, 1000.0 + x @ G)
    grad = sim.scheme.grad
    np.testing.assert_allclose(grad, np.broadcast_to(G, grad.shape), atol=1e-9)
    # the field's own pair differences are up to |G| H ~ 0.5 kg/m^3: the term is round-off
    assert np.abs(drho).max() < 1e-8, np.abs(drho).max()
    # the hydrostatic correction leaves the horizontal part (and the wrong vertical one)
    hyd = _tank(dim, "hydrostatic")
    x = hyd.scheme.fluid().x
    assert np.abs(_diffusion(hyd, 1000.0 + x @ G)).max() > 10.0


def test_diffusion_conserves_volume():
    """sum_i V_i drho_i = 0 for any density field (the pair terms are antisymmetric)."""
    sim = _tank(2, "renormalised")
    rng = np.random.default_rng(0)
    rho = 1000.0 + rng.normal(0.0, 2.0, sim.n)
    drho = _diffusion(sim, rho)
    vol_rate = (sim.mass * drho / rho).sum()
    assert np.abs(drho).max() > 1.0
    assert abs(vol_rate) < 1e-10 * (sim.mass * np.abs(drho) / rho).sum()


def test_spray_takes_the_hydrostatic_gradient():
    """A particle with a nearly flat or empty support keeps the hydrostatic gradient."""
    grad = np.zeros((3, 2))
    gm = np.zeros((3, 5))
    gm[0] = [0.3, 0.2, 0.9, 0.0, 1.0]       # full support: renormalised
    gm[1] = [0.3, 0.2, 0.9, 0.0, 0.01]      # flat (a string of particles): det/tr^2 = 0.04
    gm[2] = [0.3, 0.2, 0.05, 0.0, 0.05]     # nearly empty: tr/2 = 0.05
    for i in range(3):
        wcsph.renormalise_one(grad, gm, 130.0, 2, i)
    np.testing.assert_allclose(grad[0], [0.3 / 0.9, 0.2])
    np.testing.assert_allclose(grad[1:], [[0.0, -130.0], [0.0, -130.0]])


def test_bad_settings_refused():
    with pytest.raises(ValueError, match="diffusion_correction"):
        scenes.hydrostatic_tank(scheme={"diffusion_correction": "antuono"})
    with pytest.raises(ValueError, match="density='continuity'"):
        scenes.hydrostatic_tank(scheme={"diffusion_correction": "renormalised",
                                        "density": "summation"})
    with pytest.raises(ValueError, match="delta > 0"):
        scenes.hydrostatic_tank(scheme={"diffusion_correction": "renormalised", "delta": 0.0})
