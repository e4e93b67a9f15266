"""Particle shifting (``WCSPH(shifting=...)``: Fickian shifting with delta-plus-SPH's scale,
solver/schemes/wcsph.py; docs/physics.md, "Particle shifting"), checked on the physics tests
the default scheme passes -- hydrostatics, a standing wave's period, Biesel's height, Martin &
Moyce's surge front, a moving wall's energy balance -- and on what it is for: regular waves
that lose less height per wavelength, because the particles stay evenly spread.

"FAST_SHIFT" is the environments' fast preset (d/10, c0 = 7 sqrt(g d), cfl 0.8, alpha 0.005,
delta 0.05) with shifting 0.1, the value the scan in docs/results.md ("Particle shifting")
chose; "SHIFT" the scenes' own settings with it. The measured figures in the docstrings are
from the commit that added the option."""

import numpy as np
import pytest

from solver import Simulation, scenes, validation
from solver.schemes import scheme_from
from sph_gym.presets import PRESETS

RHO0, G = 1000.0, 9.81
FAST_SHIFT = dict(PRESETS["fast"]["scheme"], shifting=0.1)
SHIFT = {"shifting": 0.1}
WAVES = PRESETS["waves"]["scheme"]      # shifting 1, tapered in the walls' bands


def test_still_tank_stays_still_and_hydrostatic():
    """A 0.6 m x 0.3 m tank at d/10 from 1 s to 4 s: the largest speed below 1 % of
    sqrt(g d) (0.31 % measured; 0.19 % without shifting, 1.2 % with Sun et al.'s
    anti-clustering term at shifting 0.05), the floor pressure of a fit p(z) within 2 % of
    rho0 g d and its slope within 3 % of rho0 g, the mean level within 0.01 dx of its start
    (0.0035 dx: shifting holds the particles near the surface still, so the fluid does not
    swell), and no particle caught by the walls' safety net."""
    d = 0.3
    r = validation.still_tank(depth=d, length=0.6, dx=d / 10, scheme=FAST_SHIFT)
    assert r["speed_ratio"] < 0.01, r["speed_ratio"]
    assert r["p_floor"] == pytest.approx(RHO0 * G * d, rel=0.02)
    assert -r["slope"] == pytest.approx(RHO0 * G, rel=0.03)
    assert abs(r["level_drift_dx"]) < 0.01
    assert r["collisions"] == 0


def test_shift_moves_a_displaced_particle_back_and_leaves_a_lattice_alone():
    """The shift's direction: in a settled lattice the interior's shift sum is ~0 (below
    0.001 / dx; the settled lattice is hydrostatically compressed), particles within H of the
    free surface and the walls' normal components have none, and a particle displaced by
    0.2 dx inside the lattice is shifted back toward its site."""
    d, dx = 0.3, 0.03
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=dx, depth=d, length=0.6,
                                             scheme=FAST_SHIFT))
    st = sim.scheme
    x = st.fluid().x
    S = st.shift[:, :2]
    interior = (x[:, 1] > 3.1 * dx) & (x[:, 1] < 0.55 * d) & (x[:, 0] > 3.1 * dx) \
        & (x[:, 0] < 0.6 - 3.1 * dx)
    assert interior.sum() > 20
    assert np.abs(S[interior]).max() * dx < 1e-3
    top = x[:, 1] > x[:, 1].max() - 3 * dx
    assert np.abs(S[top]).max() == 0.0
    floor = x[:, 1] < dx
    assert np.abs(S[floor, 1]).max() == 0.0
    # displace one interior particle (storage index i) to the right and evaluate again
    i = int(np.flatnonzero(interior)[len(np.flatnonzero(interior)) // 2])
    pid = int(sim._pid[i])
    state = sim.state
    xs = state.x.copy()
    xs[pid, 0] += 0.2 * dx
    sim.set_fluid(xs, state.p)
    j = int(np.flatnonzero(sim._pid == pid)[0])
    # the drift moves x by -k dt S: S points toward the crowded side (+x), the shift back
    assert st.shift[j, 0] > 0.0 and abs(st.shift[j, 1]) < 0.3 * st.shift[j, 0], st.shift[j]


def test_no_shift_across_a_wall_and_some_along_an_angled_corner():
    """Within H of one plane the shift keeps no component along its normal (at most 1e-12 of
    the largest sum). At a flap's hinge (the flap tilted ~23 degrees here) the two normals are
    removed one after the other, so some of the first comes back: that is what relieves the
    hinge (flap_large_angle at the fast preset: 5.5 % compression with shifting, 10.1 %
    without, 10.3 % with both normals removed exactly; tests/test_stability.py holds it to
    its bound)."""
    sc = scenes.wave_machine(dim=2, dx=0.03, length=2.0, paddle="flap", stroke=0.3, period=1.5,
                             scheme=FAST_SHIFT)
    sim = Simulation(sc)
    sim.advance(1.2)                       # the ramped flap well away from vertical
    planes = sim.planes
    flap = next(pl for pl in planes if pl.name == "paddle")
    assert abs(flap.normal[1]) > 0.25      # (sin of the tilt)
    x = sim.particles.x
    S = sim.scheme.shift[:, :2]
    H = sim.H
    near = np.array([[np.dot(x[i] - pl.point[:2], pl.normal[:2]) < H for pl in planes]
                     for i in range(sim.n)])
    mag = np.abs(S).max()
    assert mag > 0.0
    one = near.sum(axis=1) == 1
    for k, pl in enumerate(planes):
        sel = one & near[:, k]
        if sel.any():
            comp = S[sel] @ np.asarray(pl.normal[:2])
            assert np.abs(comp).max() <= 1e-12 * mag, (pl.name, np.abs(comp).max())
    # the last plane's normal is gone exactly at every particle near it
    last = [k for k in range(len(planes)) if near[:, k].any()][-1]
    assert np.abs(S[near[:, last]] @ np.asarray(planes[last].normal[:2])).max() <= 1e-12 * mag


def test_walls_unshifted_leave_the_walls_band_alone():
    """``shifting_walls="none"``: no particle within H of a plane shifts at all (the flap tilted
    as above), while particles away from the walls and the surface do."""
    sch = dict(FAST_SHIFT, shifting=1.0, shifting_walls="none")
    sim = Simulation(scenes.wave_machine(dim=2, dx=0.03, length=2.0, paddle="flap", stroke=0.3,
                                         period=1.5, scheme=sch))
    sim.advance(1.2)
    planes = sim.planes
    x = sim.particles.x
    S = sim.scheme.shift[:, :2]
    near = np.array([any(np.dot(x[i] - pl.point[:2], pl.normal[:2]) < sim.H for pl in planes)
                     for i in range(sim.n)])
    assert near.sum() > 50 and (~near).sum() > 50
    assert np.abs(S[near]).max() == 0.0
    assert np.count_nonzero(np.abs(S[~near]).max(axis=1)) > 0.3 * (~near).sum()


def test_taper_scales_the_sliding_shift_by_the_squared_distance():
    """``shifting_walls="taper"``: within H of one plane the shift is the sliding one times
    (s / H)^2 (s the distance), to 1e-9 of the largest; beyond H of every plane the two are the
    same. Both evaluated on one disordered lattice (each particle moved by up to 0.1 dx)."""
    d, dx = 0.3, 0.03
    rng = np.random.default_rng(3)
    S = {}
    for mode in ("slide", "taper"):
        sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=dx, depth=d, length=0.6,
                                                 scheme=dict(FAST_SHIFT, shifting_walls=mode)))
        state = sim.state
        if mode == "slide":
            xs = state.x + rng.uniform(-0.1 * dx, 0.1 * dx, state.x.shape)
        sim.set_fluid(xs, state.p)
        order = np.argsort(sim._pid)            # storage order -> particle order
        S[mode] = sim.scheme.shift[order, :2].copy()
        x = sim.particles.x[order]
        planes, H = sim.planes, sim.H
    dist = np.array([[np.dot(xi - pl.point[:2], pl.normal[:2]) for pl in planes] for xi in x])
    near = dist < H
    mag = np.abs(S["slide"]).max()
    assert mag > 0.0
    one = near.sum(axis=1) == 1
    fac = (np.where(near, np.maximum(dist, 0.0), H).min(axis=1) / H) ** 2
    assert one.sum() > 20
    # the comparison bites: shifts near a plane, well inside its band, that the taper scales
    assert np.abs(S["slide"][one & (fac < 0.5)]).max() > 0.01 * mag
    assert np.abs(S["taper"][one] - fac[one, None] * S["slide"][one]).max() <= 1e-9 * mag
    far = ~near.any(axis=1)
    assert np.array_equal(S["taper"][far], S["slide"][far])


@pytest.mark.parametrize("scheme", [FAST_SHIFT, SHIFT, WAVES], ids=["fast", "scene", "waves"])
def test_standing_wave_period_coarse(scheme):
    """Mode 1 of a settled tank at d/10 within 3 % of the dispersion relation (+2.1 / +1.2 /
    2.2 % measured (fast, scene, "waves"); the default scheme's test asks the same)."""
    r = validation.standing_wave(dx=0.05, dim=2, scheme=scheme)
    assert r["error"] < 0.03, r


@pytest.mark.parametrize("paddle,period", [("piston", 1.0), ("flap", 1.0), ("piston", 1.5),
                                           ("flap", 1.5)])
def test_biesel_height_at_d10(paddle, period):
    """Regular waves (kd 1.37 and 0.80, H 0.08 d) three depths out at the fast preset's d/10
    with shifting: within 6 % of Biesel (-2.0 / -3.4 % at kd 1.37, piston / flap, +1.2 / +0.1 %
    at kd 0.8; the Riemann option's test asks the same)."""
    r = validation.biesel(paddle, period=period, depth=0.3, dx=0.03, scheme=FAST_SHIFT)
    assert r["value"] == pytest.approx(r["reference"], rel=0.06), r["value"] / r["reference"] - 1


def test_waves_preset_keeps_the_height_down_a_long_flume():
    """What the option is for, at the "waves" preset (the fast preset with shifting 1, tapered
    in the walls' bands): regular waves (piston, kd 1.37, H 0.1 d) down the long flume
    (``validation.wave_decay``, probes every half wavelength over 8 wavelengths) lose 0.60 %
    of their height per wavelength (0.49 % at d/20), 1.74 % at the fast preset: below 1 %,
    within 6 % of Biesel three depths out (-3.9 %). (The bands unshifted: 0.65 %; shifting 0.1
    along the walls: 1.24 %; the flap and kd 0.8 in benchmarks/wave_decay.py, "waves
    preset".)"""
    r = validation.wave_decay(paddle="piston", period=1.0, depth=0.3, dx=0.03, scheme=WAVES)
    assert 0.0 < r["decay_per_wavelength"] < 0.010, r["decay_per_wavelength"]
    assert abs(r["first_vs_biesel"]) < 0.06, r["first_vs_biesel"]


def test_waves_preset_still_tank():
    """The "waves" preset's still d/10 tank: the largest speed from 1 to 4 s below 1 % of
    sqrt(g d) (0.36 % measured; the fast preset 0.19 %; over 30 s the WaveAbsorb tank's rms
    speed falls from 4.0 to 1.3 mm/s, the fast preset's from 5.8 to 1.2,
    benchmarks/still_tank_long.py), hydrostatic
    within 2 % at the floor, no particle caught by the walls' safety net."""
    d = 0.3
    r = validation.still_tank(depth=d, length=0.6, dx=d / 10, scheme=WAVES)
    assert r["speed_ratio"] < 0.01, r["speed_ratio"]
    assert r["p_floor"] == pytest.approx(RHO0 * G * d, rel=0.02)
    assert r["collisions"] == 0


def test_dam_break_front_martin_moyce():
    """The surge front at the dam-break scene's settings with shifting within the default
    scheme's 10 % (4.5 % measured)."""
    r = validation.dam_break(dim=2, scheme=SHIFT, shift=0.175)
    assert r["error"] <= 0.10, r["error"]


@pytest.mark.parametrize("scheme", [FAST_SHIFT, SHIFT, WAVES], ids=["fast", "scene", "waves"])
def test_moving_wall_carries_fluid_and_balances_energy(scheme):
    """The fluid in front of a wall moving at U moves at U (within 3 %: +0.8 / -0.1 %
    measured), and the wall's work becomes the fluid's energy (0.97-1.02 of it: 1.004 /
    0.992; the "waves" preset +0.6 %, 1.005): the shift moves particles, not momentum across
    the wall."""
    r = validation.moving_wall(speed=0.1, scheme=scheme)
    assert r["speed_ratio"] == pytest.approx(1.0, rel=0.03)
    assert 0.97 <= r["energy_ratio"] <= 1.02
    assert r["behind_wall"] == 0


@pytest.mark.parametrize("scheme", [FAST_SHIFT,
                                    dict(FAST_SHIFT, diffusion_correction="renormalised")],
                         ids=["shifting", "with-renormalised-diffusion"])
def test_snapshot_restore_continues_exactly(scheme):
    """The shift the last force pass prepared is part of the state, beside the other
    options' saved arrays: a restored simulation repeats its steps bit for bit."""
    sim = Simulation(scenes.hydrostatic_tank(dim=2, dx=0.03, depth=0.3, length=0.6,
                                             scheme=scheme))
    sim.advance(0.2)
    snap = sim.snapshot()
    sim.advance(0.1)
    a = sim.state
    sim.restore(snap)
    sim.advance(0.1)
    b = sim.state
    assert np.array_equal(a.x, b.x) and np.array_equal(a.rho, b.rho)


@pytest.mark.parametrize("settings,match", [({"shifting": -0.1}, "shifting"),
                                            ({"shifting": 11.0}, "shifting"),
                                            ({"shifting": 0.1, "density": "summation"},
                                             "shifting"),
                                            ({"shifting": 0.1, "shifting_walls": "free"},
                                             "shifting_walls"),
                                            ({"shifting_walls": "none"}, "shifting_walls")])
def test_bad_shifting_names_the_parameter(settings, match):
    with pytest.raises(ValueError, match=match):
        scheme_from(settings)
