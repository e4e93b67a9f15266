"""Hard cases (short versions; long ones in benchmarks): each must stay finite, keep every
particle in the tank, keep the density error bounded, and never gain more mechanical energy
than the walls put in."""
import math

import numpy as np
import pytest

from solver import Simulation, scenes
from solver.motion import Prescribed

G = 9.81


def run_checked(sim, duration, rho_bound, chunks=20, command=None):
    """Advance in chunks; assert the invariants after each. ``command(sim, k)`` may set the wall."""
    e0 = sim.energy()["total"]
    lo = np.array(sim.scene.tank_lo)
    hi = np.array(sim.scene.tank_hi)
    scale = sim.mass * sim.n * G * (sim.scene.tank_hi[-1] - sim.scene.tank_lo[-1])
    worst = 0.0
    for k in range(chunks):
        if command is not None:
            command(sim, k)
        sim.advance(duration / chunks)          # SimulationError here fails the test
        st = sim.state
        assert np.isfinite(st.x).all() and np.isfinite(st.v).all()
        inside = (st.x[:, :-1] >= lo[:-1] - 1e-9) & (st.x[:, :-1] <= hi[:-1] + 1e-9)
        assert inside.all() and (st.x[:, -1] >= lo[-1] - 1e-9).all()
        worst = max(worst, sim.density_error())
        gain = sim.energy()["total"] - e0 - sim.wall_work
        assert gain <= 0.01 * scale, (gain, scale)        # no spurious energy
    assert worst < rho_bound, worst
    return worst


def test_bang_bang_wall_at_limits():
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0, motion="commanded",
                             stroke=0.1, max_speed=0.3, max_accel=3.0)
    sim = Simulation(sc)
    rng = np.random.default_rng(0)
    run_checked(sim, 3.0, 0.05, chunks=60,
                command=lambda s, k: s.command_wall(float(rng.choice([-1, 1])) * 0.3, 0.05))


def test_wall_starts_instantly():
    """A velocity step: the piston jumps from rest to 0.3 m/s."""
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0)
    mot = Prescribed(lambda t: 0.3 * max(t, 0.0), velocity=lambda t: 0.3 if t > 0 else 0.0,
                     speed_bound=0.3, offset_bound=0.3)
    from dataclasses import replace
    planes = tuple(replace(p, motion=mot) if p.name == "paddle" else p for p in sc.planes)
    sc = replace(sc, planes=planes, tank_lo=(-0.05, 0.0))
    sim = Simulation(sc)
    run_checked(sim, 0.8, 0.05)


def test_flap_at_large_angle():
    sc = scenes.wave_machine(dim=2, dx=0.3 / 10, length=2.0, paddle="flap", stroke=0.3,
                             period=1.5)            # +-26.6 degrees at the still-water level
    run_checked(Simulation(sc), 3.0, 0.05)


def test_steep_waves_near_breaking():
    from solver import theory
    T, d = 1.0, 0.3
    H = 0.8 * theory.breaking_height(T, d)
    S = theory.stroke_for_height("piston", H, T, d)
    sc = scenes.wave_machine(dim=2, dx=d / 12, length=3.0, period=T, stroke=S)
    run_checked(Simulation(sc), 4.0, 0.05)


def test_dam_break_hits_far_wall():
    sc = scenes.dam_break(dim=2, dx=0.05715 / 12)
    run_checked(Simulation(sc), 1.0, 0.10)


def test_double_dam_break_collision():
    sc = scenes.double_dam_break(dim=2, dx=0.2 / 10)
    run_checked(Simulation(sc), 1.0, 0.10)


def test_very_coarse_flume():
    sc = scenes.wave_machine(dim=2, dx=0.3 / 8, length=2.0)
    run_checked(Simulation(sc), 3.0, 0.05)


def test_dam_break_3d():
    sc = scenes.dam_break(dim=3, dx=0.04, column_width=0.2, column_height=0.4,
                          tank_length=0.6, tank_height=0.5, width=0.3)
    run_checked(Simulation(sc), 0.4, 0.10, chunks=8)


def test_float32_is_rejected_not_ignored():
    """The solver runs in float64 only; asking for float32 is an error, not a silent no-op."""
    with pytest.raises(TypeError):
        scenes.hydrostatic_tank(dtype="float32")
