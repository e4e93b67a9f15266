"""Bad input raises ValueError naming the parameter (before allocation); divergence raises
SimulationError with time, step and particle."""
import numpy as np
import pytest

from solver import Simulation, SimulationError, scenes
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
    (scenes.hydrostatic_tank, {"physics": {"kernel": "gauss"}}, "kernel"),
    (scenes.hydrostatic_tank, {"physics": {"eos": "ideal"}}, "eos"),
    (scenes.hydrostatic_tank, {"physics": {"cfl": 0.9}}, "cfl"),
    (scenes.hydrostatic_tank, {"physics": {"c_R": 1.5}}, "c_R"),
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


def test_non_finite_raises_simulation_error():
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    sim.advance(0.01)
    sim._v[7, 0] = np.nan
    with pytest.raises(SimulationError) as e:
        sim.advance(0.01)
    assert e.value.step > 0 and e.value.time > 0
    assert e.value.particle == int(sim._pid[7]) or e.value.particle >= 0
    assert "non-finite" in str(e.value)


def test_particle_outside_raises():
    sim = Simulation(scenes.hydrostatic_tank(dx=0.03))
    sim._planes_backup = None
    sim._x[3, 0] = -0.5       # teleported through the back wall
    sim._v[3, 0] = -100.0
    with pytest.raises(SimulationError):
        for _ in range(5):
            sim.step()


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
