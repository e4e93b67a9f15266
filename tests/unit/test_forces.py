"""The pair terms are antisymmetric: over all particles they cancel, so the fluid's total
force is its weight plus what the walls exert, to round-off."""
import numpy as np
import pytest
from numba import njit

from solver import Simulation, scenes
from solver.scene import FluidBlock, Physics
from solver.schemes.wcsph import Pairs
from solver.walls import plane_terms
from sph_gym.presets import PRESETS


# not cached: it inlines walls.plane_terms, and outside the solver package Numba would stamp
# its cache with this file's hash alone (solver/numba_cache.py)
@njit
def _wall_force(x, v, rho, pr2, p, walls, kern, g, visc, dim):
    f = np.zeros(3)
    for i in range(x.shape[0]):
        vz = v[i, 2] if dim == 3 else 0.0
        _, ax, ay, az, _, _ = plane_terms(walls, kern, x[i], v[i, 0], v[i, 1], vz, rho[i],
                                          pr2[i], p[i], g, visc, dim)
        f[0] += ax
        f[1] += ay
        f[2] += az
    return f


def _disturbed(sim, seed):
    """Jiggle positions (by up to 0.2 dx) and velocities, then evaluate the forces."""
    rng = np.random.default_rng(seed)
    sim._x += rng.uniform(-0.2, 0.2, sim._x.shape) * sim.scene.dx
    sim.set_velocity(rng.normal(0, 0.05, (sim.n, sim.dim)))
    sim.rebuild_neighbours()
    sim.scheme.evaluate()


@pytest.mark.parametrize("dim", [2, 3])
def test_total_force_is_weight_plus_walls(dim):
    sc = scenes.dam_break(dim=dim, dx=0.006) if dim == 2 else scenes.dam_break(
        dim=3, dx=0.04, column_width=0.2, column_height=0.3, tank_length=0.5, tank_height=0.4,
        width=0.3)
    sim = Simulation(sc)
    _disturbed(sim, dim)
    st = sim.scheme
    g = sc.physics.g
    prm = st.params
    visc = prm.wall_alpha * prm.c0 * prm.h * prm.h * 2.0
    walls = _wall_force(sim._x, sim._v, sim._rho, st.pr2, sim._p, sim.walls, sim.kernel, g,
                        visc, dim)[:dim]
    total = st.a.sum(axis=0)
    weight = np.zeros(dim)
    weight[-1] = -g * sim.n
    scale = np.abs(st.a).sum()
    assert np.abs(walls).max() > 1e-3 * scale           # the walls do carry the column
    np.testing.assert_allclose(total, weight + walls, atol=1e-11 * scale)


def test_free_blob_feels_only_gravity():
    """A blob far from every wall: the pair forces sum to zero exactly (to round-off)."""
    from dataclasses import replace
    sc = scenes.hydrostatic_tank(dx=0.02, length=1.0, depth=0.3)
    sc = replace(sc, fluid=(FluidBlock((0.4, 0.2), (0.6, 0.4)),), tank_hi=(1.0, 0.8))
    sim = Simulation(sc)
    _disturbed(sim, 3)
    a = sim.scheme.a
    np.testing.assert_allclose(a.sum(axis=0), [0.0, -sc.physics.g * sim.n],
                               atol=1e-11 * np.abs(a).sum())


@pytest.mark.parametrize("scheme", [
    {"c0_factor": 7.0, "cfl": 0.8, "alpha": 0.005, "delta": 0.05},                 # fast preset
    {"c0_factor": 7.0, "cfl": 0.8, "alpha": 0.005, "delta": 0.05, "shifting": 1.0,
     "shifting_walls": "taper"},                                                   # waves preset
    {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02,
     "wall_pressure_gradient": "renormalised"}])                                   # accurate
def test_fast_passes_match_the_general_ones(scheme):
    """The fast passes (``WCSPHStep.fast_path``), in 2-D, are the general passes with the options
    that are off removed: a flap wave machine's state after 300 steps (0.7 s) agrees to round-off.
    Its lists are first rebuilt from too few columns and its pairs within H (``wcsph.Pairs``)
    made too narrow, so that the pairs must follow the lists' width."""
    runs = []
    for fast in (True, False):
        sim = Simulation(scenes.wave_machine(dx=0.03, paddle="flap", scheme=scheme))
        assert sim.scheme.fast_path
        sim.scheme.select_passes(fast)
        sim.scheme.evaluate()       # (the constructor's evaluation ran on the fast passes)
        sim._nbr = np.zeros((sim.n, 2), dtype=np.int32)
        sim._set_neighbours()
        sim.rebuild_neighbours()    # overflows, and grows the lists to fit
        assert sim.neighbours.nbr.shape[1] > 2
        n = sim.n
        sim.scheme._pairs = Pairs(np.zeros((n, 2), np.int32), np.zeros((n, 2)),
                                  np.zeros(n, np.int32))
        sim.scheme.evaluate()
        for _ in range(300):
            sim.step()
        if fast:
            assert sim.scheme._pairs.j.shape == sim.neighbours.nbr.shape
        runs.append(sim.state)
    a, b = runs
    assert np.abs(a.v).max() > 0.01                  # the flap has moved the water
    np.testing.assert_allclose(a.x, b.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.v, b.v, rtol=0, atol=1e-8)
    np.testing.assert_allclose(a.rho, b.rho, rtol=0, atol=1e-6)


@pytest.mark.parametrize("scheme", [None, {"shifting": 0.5},
                                    {"wall_pressure_gradient": "renormalised"}])
def test_fast_passes_match_the_general_ones_in_3d(scheme):
    """The 3-D fast passes, the same way: a 3-D dam break into the tank's corner (an impact,
    corners where three planes meet) after 300 steps (0.27 s: its front is at the far walls),
    both ways."""
    runs = []
    for fast in (True, False):
        sim = Simulation(scenes.dam_break(dim=3, dx=0.05, scheme=scheme))
        assert sim.scheme.fast_path
        sim.scheme.select_passes(fast)
        sim.scheme.evaluate()
        for _ in range(300):
            sim.step()
        runs.append(sim.state)
    a, b = runs
    assert np.abs(a.v).max() > 0.5                   # the column has collapsed
    np.testing.assert_allclose(a.x, b.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.v, b.v, rtol=0, atol=1e-8)
    np.testing.assert_allclose(a.rho, b.rho, rtol=0, atol=1e-6)


def test_fast_shift_sums_match_the_general_ones_in_3d():
    """The 3-D fast force pass's shifting sums (each particle's shift, its kernel completeness)
    are the general pass's: a jiggled 3-D tank deep enough for an interior that shifts."""
    out = []
    for fast in (True, False):
        sim = Simulation(scenes.hydrostatic_tank(dim=3, dx=0.05, depth=0.4,
                                                 scheme={"shifting": 0.5}))
        assert sim.scheme.fast_path
        sim.scheme.select_passes(fast)
        _disturbed(sim, 5)
        out.append((sim.scheme.shift.copy(), sim.scheme.surf.copy()))
    (sf, cf), (sg, cg) = out
    moved = np.abs(sf[:, :3]).max(axis=1) > 0
    assert 0.1 * len(moved) < moved.sum() < len(moved)     # an interior shifts, the surface not
    np.testing.assert_allclose(sf, sg, rtol=0, atol=1e-12 * np.abs(sg).max())
    np.testing.assert_allclose(cf, cg, rtol=0, atol=1e-12)


@pytest.mark.parametrize("scheme, dim, nu, fast", [
    (None, 2, 0.0, True), (PRESETS["accurate"]["scheme"], 2, 0.0, True),
    (PRESETS["waves"]["scheme"], 2, 0.0, True),
    ({"density": "summation"}, 2, 0.0, False), ({"dissipation": "riemann"}, 2, 0.0, False),
    ({"diffusion_correction": "renormalised"}, 2, 0.0, False),
    ({"wall_pressure_gradient": "renormalised"}, 2, 0.0, True), (None, 2, 1e-3, False),
    (None, 3, 0.0, True), ({"density": "summation"}, 3, 0.0, False)])
def test_fast_path_taken_only_where_it_applies(scheme, dim, nu, fast):
    sc = scenes.hydrostatic_tank(dim=dim, dx=0.05, scheme=scheme, physics=Physics(nu=nu))
    sim = Simulation(sc)
    assert sim.scheme.fast_path is fast
    if not fast:
        with pytest.raises(ValueError, match="fast passes need"):
            sim.scheme.select_passes(True)
