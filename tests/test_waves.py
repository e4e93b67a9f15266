"""Waves: standing-wave period (docs/physics.md, "Sloshing") and wavemaker heights against Biesel
(section 4)."""

import pytest

from solver import Simulation, scenes, theory, validation
from solver.diagnostics import dominant_period


def test_standing_wave_period():
    sc = scenes.standing_wave(dim=2, depth=0.5, length=1.0, amplitude=0.02)
    sim = Simulation(sc)
    T = theory.standing_wave_period(1.0, 0.5)
    t, eta = [], []
    while sim.time < 3.2 * T:
        sim.advance(T / 50)
        t.append(sim.time)
        eta.append(sim.probe(0.0) - 0.5)
    assert dominant_period(t, eta) == pytest.approx(T, rel=0.02)


def test_standing_wave_period_coarse_settled_start():
    """At d/10 the mode-1 period from a settled tank given the mode's velocity field is within
    3 % of the dispersion relation (+2.3 % measured); the cosine surface imposed on the
    unsettled lattice, a = 0.4 dx, gave -23 % (the lattice's own settling swamps the mode)."""
    r = validation.standing_wave(dx=0.05, dim=2)
    assert r["a_over_dx"] == pytest.approx(0.4)
    assert r["error"] < 0.03, r


def flume_height(paddle, period, d, dx, stroke_height_ratio=0.08, n_periods=6, probe_depths=3.0):
    """Run a sine flume (solver.validation.biesel); return (measured H at the probe, Biesel H).
    Six periods hold biesel's window (the front at the probe plus two periods, then three) for
    T = 1.0 and 1.5 s at 3 d, so the result is the seven-period run's to the last digit."""
    r = validation.biesel(paddle, period=period, depth=d, dx=dx,
                          height_over_depth=stroke_height_ratio, probe_depths=probe_depths,
                          n_periods=n_periods)
    return r["value"], r["reference"]


# kd ~ 1.4 (T = 1.0 s) and kd ~ 0.8 (T = 1.5 s) in 0.3 m of water
CASES = [("piston", 1.0), ("piston", 1.5), ("flap", 1.0), ("flap", 1.5)]


@pytest.mark.parametrize("paddle,period", CASES)
def test_biesel_coarse(paddle, period):
    """CI resolution: d/dx = 20 (H/dx ~ 1.7): within 10 % of Biesel."""
    H, Hb = flume_height(paddle, period, 0.3, 0.015)
    assert H == pytest.approx(Hb, rel=0.10)


@pytest.mark.slow
@pytest.mark.parametrize("paddle,period", CASES)
def test_biesel_fine(paddle, period):
    """The acceptance resolution: a target wave of H/dx >= 5 (H = 0.0875 d = 5.25 dx at
    d/dx = 60), measured within 10 % of Biesel. 15-30 min each on one thread."""
    d = 0.3
    dx = d / 60
    ratio = 0.0875
    assert ratio * d / dx >= 5.0
    H, Hb = flume_height(paddle, period, d, dx, stroke_height_ratio=ratio)
    print(f"{paddle} T={period}: H = {H / dx:.2f} dx, Biesel {Hb / dx:.2f} dx, "
          f"error {H / Hb - 1:+.1%}")
    assert H == pytest.approx(Hb, rel=0.10)


def test_fast_preset_keeps_wave_height():
    """Regular waves (kd 1.37, H = 0.1 d) down a long flume at the environments' fast preset
    lose less than 3 % of their height per wavelength (1.94 % measured; 2.95 % before the
    delta term's hydrostatic correction came from the local equation of state; the old
    preset, alpha = 0.05 and delta = 0.1, lost 8.9 %), and the height three depths out is
    within 8 % of Biesel: -6.5 % measured, against -5.7 % for the same scheme at d/20 (the
    -2.0 % the linearised correction gave at d/10 did not hold at d/20: -5.9 %)."""
    from sph_gym.presets import PRESETS
    fast = PRESETS["fast"]
    r = validation.wave_decay(paddle="piston", period=1.0, depth=0.3,
                              dx=0.3 * fast["dx_over_depth"], scheme=fast["scheme"])
    assert 0.0 < r["decay_per_wavelength"] < 0.03, r["decay_per_wavelength"]
    assert abs(r["first_vs_biesel"]) < 0.08, r["first_vs_biesel"]


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_fast_preset_sloshing_damping(mode):
    """Sloshing modes 1-3 of the WaveAbsorb-v0 tank at the fast preset: the period within 4 %
    of the dispersion relation, and the numerical damping ratio below 0.012 (0.0039 / 0.0055 /
    0.0097 measured; 0.008 each before the delta term's local hydrostatic correction; the old
    preset damped mode 3 at 0.021). It is still ~8-42 times the laminar boundary layers'
    (theory.sloshing_damping_ratio): the lower bound asserts the measurement sees damping."""
    from sph_gym.presets import PRESETS
    fast = PRESETS["fast"]
    r = validation.sloshing_damping(mode=mode, dx=0.3 * fast["dx_over_depth"],
                                    scheme=fast["scheme"], n_periods=12)
    assert r["period"] == pytest.approx(r["period_reference"], rel=0.04)
    assert r["reference"] < r["zeta"] < 0.012, r["zeta"]
