"""The IISPH scheme (solver.schemes.iisph; docs/physics.md, "The IISPH scheme"): its pressure
operator, its solvers, and the physics tests the WCSPH scheme passes, at d/10 where the
large step is meant to pay (docs/results.md, "IISPH")."""
import math
import warnings

import numpy as np
import pytest

from solver import Simulation, scenes, validation
from solver.schemes import iisph as I
from solver.schemes import scheme_from

RHO0, G = 1000.0, 9.81
IISPH = {"name": "iisph"}
# the fast preset's dissipation (alpha c0 with c0 = 5 sqrt(g d)) for the wave cases
WAVES = {"name": "iisph", "alpha": 0.005, "visc_speed_factor": 5.0}


def _tank(length=0.6, **scheme):
    return Simulation(scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=length,
                                              scheme=dict(IISPH, **scheme)))


def _operator(sim, dt, q):
    """K q = W A q (W = 1/rho^2) of the pressure solve, every particle active."""
    fl, prm = sim.scheme._fluid, sim.scheme.params
    fl.cg[I.CG_DIR][:] = q
    fl.cg[I.CG_MASK][:] = 1.0
    I.zero_accumulators(fl.a_d, fl.rho_pred, sim.dim)
    I.gradient_pass(fl.cg[I.CG_DIR], fl.ir2, fl.cw, fl.gv, fl.a_d, sim.neighbours, sim.dim)
    I.divergence_pass(fl.a_d, fl.gv, fl.rho_pred, sim.neighbours, sim.dim)
    I.cg_operator_finish(fl, dt, sim.dim)
    return fl.cg[I.CG_KD].copy()


def test_pressure_operator_is_symmetric_positive_with_the_walls():
    """The walls' continuity and pressure terms are one mirror (energy-consistent), so the
    operator p -> -dt^2 D(a^p(p)) is symmetric and positive in the weights 1/rho^2 -- what
    conjugate gradients need -- including the tank's floor corners; its diagonal is the
    Jacobi diagonal A_ii."""
    sim = _tank()
    dt = 0.015
    fl = sim.scheme._fluid
    fl_ = fl._replace(gv=np.zeros(sim.neighbours.nbr.shape + (2,)))
    sim.scheme._fluid = fl_
    I.prepare_pass(fl_, sim.neighbours, sim.kernel, sim.walls, sim.scheme.params, dt, 2)
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=sim.n), rng.normal(size=sim.n)
    ab, ba = a @ _operator(sim, dt, b), b @ _operator(sim, dt, a)
    assert ab == pytest.approx(ba, rel=1e-10)
    assert a @ _operator(sim, dt, a) > 0
    corner = int(np.argmin(fl_.x[:, 0] + fl_.x[:, 1]))          # beside two walls
    e = np.zeros(sim.n)
    e[corner] = 1.0
    assert _operator(sim, dt, e)[corner] == pytest.approx(fl_.diag[corner] / fl_.rho[corner] ** 2,
                                                          rel=1e-10)


@pytest.mark.parametrize("solver", ["cg", "jacobi"])
def test_still_tank_stays_still_and_hydrostatic(solver):
    """A 0.6 m x 0.3 m tank at d/10 for 3 s at the ~8x larger step: the fluid stays within the
    hydrostatic acceptance bound (1 % of sqrt(g d)), the floor pressure is rho g d within 2 %,
    the safety net never acts, the level does not drift (a loose solve, tolerance 1e-3, let
    it sink 1.3 mm in 3 s), and every step's solve converged."""
    sim = _tank(solver=solver)
    z0 = sim.state.x[:, 1].mean()
    sim.advance(3.0)
    st = sim.state
    assert sim.stable_dt() > 5 * 0.4 * sim.h / (5 * math.sqrt(G * 0.3))   # > 5x fast WCSPH's
    assert np.sqrt((st.v ** 2).sum(axis=1)).max() < 0.01 * math.sqrt(G * 0.3)
    floor = st.x[:, 1] < 0.03
    p_floor = np.mean(st.p[floor] + RHO0 * G * st.x[floor, 1])
    assert p_floor == pytest.approx(RHO0 * G * 0.3, rel=0.02)
    assert abs(st.x[:, 1].mean() - z0) < 0.01 * 0.03
    assert sim.collisions == 0
    assert sim.scheme.unconverged_steps == 0


def test_jacobi_default_relaxation_converges_in_3d():
    """Jacobi converges for omega < 2 / lambda_max(D^-1 K): ~0.61 in 2-D but ~0.41 in 3-D,
    where Ihmsen et al.'s 0.5 diverged (a still tank at t = 0.28 s); the default is 0.3 in
    3-D."""
    sim = Simulation(scenes.hydrostatic_tank(dim=3, dx=0.04, depth=0.2, length=0.28, width=0.2,
                                             scheme=dict(IISPH, solver="jacobi",
                                                         max_iterations=500)))
    assert sim.scheme.params.omega == 0.3
    sim.advance(0.5)
    assert np.sqrt((sim.state.v ** 2).sum(axis=1)).max() < 0.02 * math.sqrt(G * 0.2)
    assert sim.scheme.unconverged_steps == 0


def test_cg_and_jacobi_find_the_same_pressure():
    """The two solvers of one step, both run to a tight tolerance, agree."""
    out = []
    for solver in ("cg", "jacobi"):
        sim = _tank(solver=solver, tolerance=1e-6, max_iterations=1000)
        sim.step()
        out.append(sim.state.p)
    assert np.max(np.abs(out[0] - out[1])) < 0.01 * RHO0 * G * 0.3


def test_unconverged_solve_warns_once_and_is_counted():
    sim = _tank(tolerance=1e-6, max_iterations=1)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        sim.advance(0.1)
    msgs = [str(x.message) for x in w if issubclass(x.category, RuntimeWarning)]
    assert len(msgs) == 1 and "max_iterations=1" in msgs[0]
    assert sim.scheme.unconverged_steps >= 2


def test_moving_wall_carries_fluid_and_balances_energy():
    """As for WCSPH (tests/test_walls.py): the fluid in front of a wall moving at U moves at
    U, and the wall's work becomes the fluid's energy (the walls' mirror is energy-consistent
    in the solve too)."""
    r = validation.moving_wall(speed=0.1, scheme=IISPH)
    assert r["speed_ratio"] == pytest.approx(1.0, rel=0.03)
    assert 0.97 <= r["energy_ratio"] <= 1.02                      # measured 0.9988
    assert r["behind_wall"] == 0


def test_standing_wave_period_coarse():
    r = validation.standing_wave(dx=0.05, dim=2, scheme=IISPH)
    assert r["error"] < 0.03, r                                    # measured 0.27 %


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_biesel_height_at_d10(paddle):
    """Regular waves (T 1 s, kd 1.37) 3 d from the paddle at d/10: within 5 % of Biesel
    (measured -2.2 % / -3.5 %; WCSPH's fast preset -3 % / -6 %)."""
    r = validation.biesel(paddle, period=1.0, depth=0.3, dx=0.03, scheme=WAVES)
    assert r["value"] == pytest.approx(r["reference"], rel=0.05), r["error"]


def test_dam_break_front_martin_moyce():
    """The surge front within the WCSPH test's 10 % (measured 5.2 %)."""
    r = validation.dam_break(dim=2, scheme=IISPH, shift=0.175)
    assert r["error"] <= 0.10, r["error"]


@pytest.mark.parametrize("name", sorted(validation.HARD_CASES))
def test_hard_case(name):
    """Every hard case passes the WCSPH bounds (before the CG rounds fell back to Jacobi,
    three diverged where the active set cycled)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = validation.hard_case(name, scheme=IISPH)
    assert r["finite"] and r["outside"] == 0, r
    assert r["energy_gain"] <= 0.01, r
    assert r["bulk_density_error"] < r["rho_bound"], r
    assert r["spray_fraction"] < 0.05, r
    if r["speed_bound"] is not None:
        assert r["max_speed"] < r["speed_bound"], r


def test_snapshot_restore_continues_exactly():
    sim = _tank()
    sim.advance(0.1)
    snap = sim.snapshot()
    sim.advance(0.1)
    a = sim.state
    sim.restore(snap)
    sim.advance(0.1)
    b = sim.state
    assert np.array_equal(a.x, b.x) and np.array_equal(a.p, b.p)


@pytest.mark.parametrize("key,value", [("tolerance", 0.1), ("solver", "sor"), ("omega", 0.0),
                                       ("min_iterations", 0), ("body_force", 2.0),
                                       ("splash_deficit", 1.5), ("cg_rounds", 0),
                                       ("visc_speed_factor", 0.5)])
def test_bad_settings_name_the_parameter(key, value):
    with pytest.raises(ValueError, match=key):
        scheme_from({"name": "iisph", key: value})


def test_max_below_min_iterations_is_rejected():
    with pytest.raises(ValueError, match="max_iterations"):
        scheme_from({"name": "iisph", "min_iterations": 5, "max_iterations": 2})
