"""Bad input raises ValueError naming the parameter (before allocation); divergence raises
SimulationError with time, step and particle."""
import numpy as np
import pytest

from solver import Simulation, SimulationError, scenes, validation
from solver.motion import Commanded


@pytest.mark.parametrize("builder,kw,name", [
    (scenes.hydrostatic_tank, {"dx": -0.01}, "dx"),
    (scenes.hydrostatic_tank, {"dim": 4}, "dim"),
    (scenes.hydrostatic_tank, {"depth": float("nan")}, "depth"),
    (scenes.dam_break, {"column_width": 2.0, "tank_length": 1.0}, "column_width"),
    (scenes.dam_break, {"column_height": 1.0, "tank_height": 0.5}, "column_height"),
    (scenes.double_dam_break, {"column_width": 0.6, "tank_length": 1.0}, "column_width"),
    (scenes.wave_machine, {"stroke": 2.0, "length": 4.0}, "stroke"),
    (scenes.wave_machine, {"paddle": "wedge"}, "paddle"),
    (scenes.wave_machine, {"period": 0.0}, "period"),
    (scenes.wave_machine, {"dx": 0.2, "depth": 0.3}, "dx"),
    (scenes.wave_machine, {"motion": "random"}, "motion"),
    (scenes.standing_wave, {"amplitude": 1.0}, "amplitude"),
    (scenes.standing_wave, {"mode": 0}, "mode"),
    (scenes.hydrostatic_tank, {"scheme": {"kernel": "gauss"}}, "kernel"),
    (scenes.hydrostatic_tank, {"scheme": {"eos": "ideal"}}, "eos"),
    (scenes.hydrostatic_tank, {"scheme": {"cfl": 1.5}}, "cfl"),
    (scenes.hydrostatic_tank, {"scheme": {"c_R": 1.5}}, "c_R"),
    (scenes.hydrostatic_tank, {"scheme": {"density": "guess"}}, "density"),
    (scenes.hydrostatic_tank, {"scheme": {"name": "isph"}}, "scheme name"),
    (scenes.hydrostatic_tank, {"scheme": {"riemann_floor": 1.5, "dissipation": "riemann"}},
     "riemann_floor"),
    # a floor for the Riemann dissipation with the artificial viscosity would be ignored
    (scenes.hydrostatic_tank, {"scheme": {"riemann_floor": 0.02}}, "riemann_floor"),
    # a setting of the wrong part, or no setting at all, is refused by name, never ignored
    (scenes.hydrostatic_tank, {"physics": {"alpha": 0.1}}, "alpha"),
    (scenes.hydrostatic_tank, {"scheme": {"rho0": 1.0}}, "rho0"),
    (scenes.hydrostatic_tank, {"physics": {"rho0": -1.0}}, "rho0"),
    # validation cases check their settings before building a scene
    (validation.wave_packet, {"amplitude": 0.0}, "amplitude"),
    (validation.wave_packet, {"sigma": 0.1}, "sigma"),
    (validation.wave_packet, {"x0": 1.0}, "x0"),
    (validation.wave_packet, {"duration": 0.5}, "duration"),
    (validation.wave_decay, {"motion": "jonswap"}, "motion"),
])
def test_bad_parameters(builder, kw, name):
    with pytest.raises(ValueError, match=name):
        builder(**kw)


def test_fluid_outside_tank():
    from solver.scene import FluidBlock
    from dataclasses import replace
    sc = scenes.hydrostatic_tank()
    with pytest.raises(ValueError, match="outside the tank"):
        replace(sc, fluid=(FluidBlock((0.0, 0.0), (1.0, 0.2)),))


def test_bad_advance_and_threads():
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    with pytest.raises(ValueError, match="duration"):
        sim.advance(-1.0)
    with pytest.raises(ValueError, match="threads"):
        Simulation(scenes.hydrostatic_tank(dx=0.03), threads=0)


def _one_step_after_setting_v(sim, pid, value):
    v = sim.state.v
    v[pid, 0] = value
    sim._v[:] = v[sim._pid]       # (set_velocity refuses non-finite values; this test needs one)
    with pytest.raises(SimulationError) as e:
        sim.step()
    return e.value


def test_non_finite_raises_simulation_error():
    """A particle whose velocity went NaN is reported as a non-finite state (not as
    "outside the tank"), with its id, the step and the time."""
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    sim.advance(0.01)
    n_steps, t = sim.n_steps, sim.time
    # within the step the NaN spreads to 7's neighbours through the pair sums; the error
    # names the particle where it started
    err = _one_step_after_setting_v(sim, 7, np.nan)
    assert err.step == n_steps + 1 and err.time > t
    assert err.particle == 7
    assert "non-finite state" in str(err) and "outside" not in str(err)


def test_particle_outside_raises():
    """A particle beyond the tank box is reported as outside the tank, with its id (the walls'
    collisions keep particles in; here the far wall is missing and particle 3 is past it)."""
    from dataclasses import replace
    sc = scenes.hydrostatic_tank(dx=0.03)
    sim = Simulation(replace(sc, planes=tuple(p for p in sc.planes if p.name != "far wall")))
    x = sim.state.x
    x[3] = (sc.tank_hi[0] + 0.1, 0.1)
    sim._x[:] = x[sim._pid]
    err = _one_step_after_setting_v(sim, 3, 0.5)
    assert err.particle == 3
    assert f"particle outside the tank at [{sc.tank_hi[0] + 0.1:.2f}" in str(err)


def test_set_velocity_checks_and_sets():
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    v = np.zeros((sim.n, 2))
    v[5] = (0.1, -0.2)
    sim.set_velocity(v)
    np.testing.assert_array_equal(sim.state.v, v)
    with pytest.raises(ValueError, match="shape"):
        sim.set_velocity(np.zeros((sim.n, 3)))
    with pytest.raises(ValueError, match="finite"):
        sim.set_velocity(np.full((sim.n, 2), np.inf))
    with pytest.raises(ValueError, match="read-only"):
        sim.particles.x[0, 0] = 1.0


def test_set_fluid_checks_and_sets():
    """set_fluid moves the particles (id order) with the density of the given pressure, and
    refuses a wrong shape, a non-finite value or a particle outside the tank, naming it."""
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    st = sim.state
    x = st.x.copy()
    x[4, 0] += 0.004
    sim.set_fluid(x, st.p)
    np.testing.assert_allclose(sim.state.x, x, rtol=0, atol=0)
    np.testing.assert_allclose(sim.state.rho, st.rho, rtol=1e-12)
    with pytest.raises(ValueError, match="shape"):
        sim.set_fluid(x[:-1], st.p)
    with pytest.raises(ValueError, match="p must have shape"):
        sim.set_fluid(x, st.p[:-1])
    with pytest.raises(ValueError, match="finite"):
        sim.set_fluid(np.full_like(x, np.nan), st.p)
    bad = x.copy()
    bad[7, -1] = -1.0
    with pytest.raises(ValueError, match="particle 7"):
        sim.set_fluid(bad, st.p)


def test_commanded_limits():
    m = Commanded(0.05, 0.2, 1.0)
    m.reset()
    t, dt = 0.0, 0.001
    m.command(10.0, 0.05)           # far above the speed limit
    xs, vs, acc = [], [], []
    for _ in range(2000):
        t += dt
        x, v, a = m.advance_to(t)
        xs.append(x), vs.append(v), acc.append(a)
    assert max(np.abs(vs)) <= 0.2 + 1e-12
    assert max(np.abs(acc)) <= 1.0 + 1e-9
    assert max(np.abs(xs)) <= 0.05 + 1e-12     # it braked to stop inside the stroke
    with pytest.raises(ValueError, match="finite"):
        m.command(float("nan"), 0.05)


def test_with_physics_and_with_scheme_refuse_unknown_settings():
    sc = scenes.hydrostatic_tank(dx=0.05)
    with pytest.raises(ValueError, match="physics has no setting 'alpha'"):
        sc.with_physics(alpha=0.1)
    with pytest.raises(ValueError, match="no setting 'rho0'"):
        sc.with_scheme(rho0=1.0)
    assert sc.with_scheme(alpha=0.1).scheme.alpha == 0.1
    assert sc.with_physics(rho0=1025.0).physics.rho0 == 1025.0


def test_loading_a_file_from_before_the_scheme_seam_says_so(tmp_path):
    """A file saved before scenes had a scheme cannot be continued: a clear error, not an
    AttributeError from deep inside."""
    import pickle
    sim = Simulation(scenes.hydrostatic_tank(dx=0.05))
    path = tmp_path / "old.npz"
    sim.save(path)
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    meta = pickle.loads(data["blob"].tobytes())
    object.__delattr__(meta["scene"], "scheme")       # what an 89119c9 scene unpickles as
    data["blob"] = np.frombuffer(pickle.dumps(meta), dtype=np.uint8)
    np.savez(path, **data)
    with pytest.raises(ValueError, match="before the scheme seam"):
        Simulation.load(path)


@pytest.mark.parametrize("kw,name", [({"mode": 0}, "mode"), ({"n_periods": 1.0}, "n_periods"),
                                     ({"n_bins": 2}, "n_bins"), ({"settle": -1.0}, "settle")])
def test_sloshing_damping_arguments(kw, name):
    """validation.sloshing_damping refuses bad arguments by name before building anything."""
    from solver import validation
    with pytest.raises(ValueError, match=name):
        validation.sloshing_damping(**kw)


def test_wave_height_over_time_needs_one_window():
    from solver import validation
    with pytest.raises(ValueError, match=r"duration must be a finite number >= 10.0"):
        validation.wave_height_over_time(duration=5.0)           # start 4 s + window 6 s
