"""The walls' pressure continuation with the renormalised horizontal gradient
(``WCSPH.wall_pressure_gradient="renormalised"``, ``walls.tangential_gradient_terms``)."""
import numpy as np
import pytest

from solver import Simulation, scenes, validation
from sph_gym.presets import PRESETS

OPTION = {"wall_pressure_gradient": "renormalised"}


def _floor_layer_accel(setting, a_x=0.5, dx=0.02):
    """A 2-D tank at rest on its start lattice with the pressure hydrostatic plus a linear
    horizontal part, p = p_hyd(z) - rho0 a_x (x - L/2): every particle should accelerate at
    a_x along x. Returns the measured a_x of the particles within H of the floor (away from
    the end walls and the surface), by their height, after one force evaluation (its walls
    continue the gradient its own pair sums give). The lattice is uniform while the
    density follows the pressure, so the symmetric pressure sum misses 2 p / (rho c0^2) of
    the gradient (8 % at the floor at c0 = 5 sqrt(g d)): c0 = 20 sqrt(g d) makes that 0.5 %."""
    L, d = 1.0, 0.3
    sc = scenes.hydrostatic_tank(dim=2, dx=dx, length=L, depth=d,
                                 scheme={"c0_factor": 20.0, "wall_pressure_gradient": setting})
    sim = Simulation(sc)
    x = sim._x
    rho0, g = sc.physics.rho0, sc.physics.g
    p = rho0 * g * (d - x[:, 1]) - rho0 * a_x * (x[:, 0] - L / 2)
    sim._rho[:] = sc.scheme.lattice_density(sc)(p)
    sim._v[:] = 0.0
    sim.scheme.evaluate()
    a = sim.scheme.a
    sel = (x[:, 1] < sim.H) & (x[:, 0] > 0.3 * L) & (x[:, 0] < 0.7 * L)
    z = np.round(x[sel, 1] / dx - 0.5).astype(int)
    return np.array([a[sel, 0][z == k].mean() for k in np.unique(z)])


def test_floor_layer_feels_the_whole_horizontal_gradient():
    """With the renormalised continuation every row within H of the floor accelerates at the
    imposed 0.5 m/s^2 within 2 % (each row's mean; 0.4954-0.4956 measured, as the bulk); with
    the hydrostatic one the rows near the floor miss the part of the gradient beyond it (the
    first row feels 74 % of it, the second 97 %), which shows the check can fail."""
    ren = _floor_layer_accel("renormalised")
    hyd = _floor_layer_accel("hydrostatic")
    np.testing.assert_allclose(ren, 0.5, rtol=0.02)
    assert np.min(hyd) < 0.5 * 0.9, hyd


def test_narrow_channel_period_follows_the_dispersion_relation():
    """Mode-1 standing wave in a 3-D channel 4 dx wide (d/10, settled start): every particle is
    within H of a side wall, and with the hydrostatic continuation the period is 7 % long; the
    renormalised one brings it within 4.5 % (+3.1 % measured; docs/results.md, "The walls'
    horizontal pressure gradient")."""
    hyd = validation.standing_wave(dim=3, dx=0.05, width=0.2)
    ren = validation.standing_wave(dim=3, dx=0.05, width=0.2, scheme=OPTION)
    assert hyd["value"] / hyd["reference"] - 1 > 0.05, hyd
    assert abs(ren["value"] / ren["reference"] - 1) < 0.045, ren


def test_sloshing_mode_1_at_the_fast_preset():
    """The WaveAbsorb-v0 tank's mode 1 at the fast preset of session 19 (cfl 0.8, c0 = 5
    sqrt(g d), where the option was measured) with the renormalised continuation: the period
    within 1 % (+0.68 %; +1.40 % hydrostatic) and the damping ratio over 12 periods below 0.003
    (0.0013; 0.0015 hydrostatic). A first version read the gradient one force pass late: at
    this time step the mode grew, then broke up (0.0061). (At the present preset's c0 = 7 the
    option's mode 1 grows over its first 12 periods, zeta -0.0005, +0.0004 over 24: the option
    is not for that preset; docs/results.md, "The absorber's d/10 gap split, and the sound
    speed".)"""
    r = validation.sloshing_damping(mode=1, dx=0.03,
                                    scheme=dict(PRESETS["fast"]["scheme"], c0_factor=5.0,
                                                **OPTION),
                                    n_periods=12)
    assert r["period"] == pytest.approx(r["period_reference"], rel=0.01)
    assert 0.0 < r["zeta"] < 0.003, r["zeta"]


def test_bad_setting_is_refused_by_name():
    with pytest.raises(ValueError, match="wall_pressure_gradient"):
        scenes.hydrostatic_tank(scheme={"wall_pressure_gradient": "linear"})


def test_save_load_and_threads_are_exact(tmp_path):
    """A run with the option saved and loaded continues bit for bit, and the result is the
    same on 1 and 2 threads (the accumulation is scattered slab by slab, like the other pair
    sums)."""
    import numba
    sc = scenes.wave_machine(dim=2, dx=0.03, length=1.5, paddle="flap",
                             scheme=dict(PRESETS["fast"]["scheme"], **OPTION))
    a = Simulation(sc)
    a.advance(0.1)
    p = tmp_path / "state.npz"
    a.save(p)
    a.advance(0.1)
    b = Simulation.load(p)
    b.advance(0.1)
    np.testing.assert_array_equal(a.state.x, b.state.x)
    np.testing.assert_array_equal(a.state.v, b.state.v)
    n0 = numba.get_num_threads()
    out = []
    try:
        for nt in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
            numba.set_num_threads(nt)
            sim = Simulation(sc)
            sim.advance(0.1)
            out.append(sim.state.x)
    finally:
        numba.set_num_threads(n0)
    np.testing.assert_array_equal(out[0], out[1])


def test_no_continuation_in_tension_or_spray():
    """The continued gradient leaves a particle in tension or detached (p <= 0) alone: there
    its renormalised gradient is noise from a nearly empty support. The floor layer of the
    test above, every second particle of its first row put in slight tension (0.995 rho0,
    p < 0) or made spray (0.5 rho0, p = 0): on those the option changes nothing, on the rest
    of the row it adds the gradient beyond the floor."""
    L, d, dx = 1.0, 0.3, 0.02
    acc = {}
    for setting in ("renormalised", "hydrostatic"):
        sc = scenes.hydrostatic_tank(dim=2, dx=dx, length=L, depth=d,
                                     scheme={"c0_factor": 20.0, "wall_pressure_gradient": setting})
        sim = Simulation(sc)
        x = sim._x
        rho0, g = sc.physics.rho0, sc.physics.g
        p = rho0 * g * (d - x[:, 1]) - rho0 * 0.5 * (x[:, 0] - L / 2)
        sim._rho[:] = sc.scheme.lattice_density(sc)(p)
        first = (x[:, 1] < dx) & (x[:, 0] > 0.3 * L) & (x[:, 0] < 0.7 * L)
        k = np.round(x[:, 0] / dx - 0.5).astype(int)
        tense = first & (k % 4 == 0)
        spray = first & (k % 4 == 2)
        sim._rho[tense] = 0.995 * rho0
        sim._rho[spray] = 0.5 * rho0
        sim._v[:] = 0.0
        sim.scheme.evaluate()
        pr = sim.scheme.fluid().p
        assert (pr[tense] < 0).all() and (pr[spray] == 0).all()
        acc[setting] = sim.scheme.a.copy()
    quiet = tense | spray
    diff = np.abs(acc["renormalised"][:, 0] - acc["hydrostatic"][:, 0])
    assert tense.sum() >= 4 and spray.sum() >= 4 and (first & ~quiet).sum() >= 5
    assert diff[quiet].max() < 1e-9, diff[quiet]             # (round-off)
    assert diff[first & ~quiet].min() > 0.05, diff[first & ~quiet]     # ~0.13 m/s^2 added


def _hinge_terms(angle_deg, xi, d0=1.0):
    """``walls.tangential_gradient_terms`` at ``xi`` in a 2-D flap wave machine with the flap
    turned to ``angle_deg`` (the hinge at the origin) and a horizontal gradient part d0."""
    import math

    from solver.walls import N0, tangential_gradient_terms
    sim = Simulation(scenes.wave_machine(dim=2, dx=0.03, length=1.5, paddle="flap",
                                         scheme=OPTION))
    planes = sim.walls.planes
    k = sim.scene.planes.index(next(p for p in sim.scene.planes if p.name == "paddle"))
    a = math.radians(angle_deg)
    planes[k, N0], planes[k, N0 + 1] = math.cos(a), -math.sin(a)   # top toward +x
    return np.array(tangential_gradient_terms(sim.walls, sim.kernel, np.asarray(xi, float),
                                              d0, 0.0, 0.0, 2))[:2], sim


def test_no_continuation_at_a_hinge_off_square():
    """Where a flap meets the floor more than ~11.5 degrees from square both planes would
    continue the gradient into the wedge they share, the flap's along the floor's normal,
    and the hinge particle is pressed into the corner (``walls.hinge_weight``): there the
    continuation is off, at right angles it is whole (weight exactly 1), and in between it
    fades with the angle."""
    from solver.walls import HINGE_COS, PSIT, table_lookup
    near_both = [0.04, 0.015]            # within H (0.09 m) of the floor and of the flap
    square, sim = _hinge_terms(0.0, near_both)
    psit = table_lookup(sim.walls.tabs, PSIT, near_both[1], sim.H)
    # at a vertical flap a horizontal gradient is normal to it: the floor's term alone
    np.testing.assert_array_equal(square, [psit * 1.0, 0.0])
    tilted, _ = _hinge_terms(20.0, near_both)
    np.testing.assert_array_equal(tilted, [0.0, 0.0])
    a = np.radians(8.0)
    between, _ = _hinge_terms(8.0, near_both)
    # whole: the floor's term and the flap's, Psit(s) sin a (sin a, cos a) (the tangential
    # part of (1, 0) for the normal (cos a, -sin a)), then weighted
    s_flap = near_both[0] * np.cos(a) - near_both[1] * np.sin(a)
    whole = np.array([psit, 0.0]) + table_lookup(sim.walls.tabs, PSIT, s_flap, sim.H) \
        * np.sin(a) * np.array([np.sin(a), np.cos(a)])
    w = (1 - (np.sin(a) / HINGE_COS) ** 2) ** 2
    assert 0.2 < w < 0.3
    np.testing.assert_allclose(between, w * whole, rtol=1e-12)
    far_from_flap = [0.5, 0.015]          # the floor alone: whole at any flap angle
    np.testing.assert_array_equal(_hinge_terms(20.0, far_from_flap)[0], [psit, 0.0])


def test_facing_walls_are_no_hinge():
    """A 3-D channel 4 dx wide (narrower than 2 H): a particle within H of both side walls and
    the floor gets each plane's whole term (the side walls face each other, n_A . n_B = -1,
    and share no wedge; an independent review found a first version turning the continuation
    off there, which changed the narrow channel's period)."""
    from solver.walls import PSIT, table_lookup, tangential_gradient_terms
    dx = 0.05
    sim = Simulation(scenes.hydrostatic_tank(dim=3, dx=dx, length=1.0, depth=0.5, width=4 * dx,
                                             scheme=OPTION))
    xi = np.array([0.5, 1.5 * dx, 0.5 * dx])        # within H of both side walls and the floor
    d = (0.3, 0.7, 0.0)                              # a horizontal gradient part
    got = np.array(tangential_gradient_terms(sim.walls, sim.kernel, xi, *d, 3))
    tab = sim.walls.tabs
    ps = lambda s: table_lookup(tab, PSIT, s, sim.H)   # noqa: E731
    # floor (normal z): both horizontal components; side walls (normal +-y): the x component
    want = np.array([(ps(0.5 * dx) + ps(1.5 * dx) + ps(2.5 * dx)) * d[0], ps(0.5 * dx) * d[1],
                     0.0])
    np.testing.assert_allclose(got, want, rtol=1e-12)


def test_flap_hinge_holds_its_density():
    """The long hard case's flap at +-27 degrees (d/10, the accurate preset's c0, cfl and
    alpha) with the option, five periods sampled every 0.025 s: the bulk density within 5 %
    (per-period maxima 3.6-4.4 % after the first period over 20 periods on both passes,
    benchmarks/results/flap_hinge.md; before the hinge weight
    the peaks reached 5.1-5.6 % in the fourth period and up to 6.3 % later, docs/results.md).
    A mutation making the weight 1 failed it at 5.10 %: a thin margin, the hinge's tail is a
    rare event."""
    scheme = {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02, **OPTION}
    sim, _ = validation._flap_large_angle(scheme)
    rho0 = sim.scene.physics.rho0
    worst = 0.0
    while sim.time < 7.5 - 1e-9:
        sim.advance(0.025)
        dev = sim.state.rho / rho0 - 1.0
        worst = max(worst, float(np.max(np.abs(dev[dev >= -0.05]))))
    assert worst < 0.05, worst
