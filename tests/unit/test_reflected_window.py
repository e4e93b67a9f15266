"""WaveAbsorb's reward="reflected": the sliding window of gauge records always spans a whole
incident period, whatever the period is over the control interval (a window that never
filled scored every policy a perfect 0; found by review), and on synthetic regular waves
(incident toward the agent's wall at x = 0, reflected with Kr = 0.5) the reflected energy
ratio is Kr^2."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from solver.theory import wavenumber
from sph_gym.envs.wave_absorb import WaveAbsorbEnv


def _fake_env(eta, period, dt, d, H, gauges, **extra):
    """The attributes WaveAbsorbEnv._record_gauges reads, with the gauges reading eta(x, t)."""
    env = SimpleNamespace(incident_period=period, dt=dt, depth=d, incident_height=H,
                          reflection_gauges=gauges,
                          scene=SimpleNamespace(physics=SimpleNamespace(g=9.81)),
                          _gauge_t=[], _gauge_eta=[], _refl=0.0, _sep=None, time=0.0, **extra)
    env.elevation = lambda x: eta(x, env.time)
    return env


@pytest.mark.parametrize("period", [1.2, 1.23, 1.26, 1.549])
def test_window_fills_and_reads_kr(period):
    d, H, dt, kr = 0.3, 0.018, 0.05, 0.5
    k, w = wavenumber(period, d), 2 * math.pi / period
    lam = 2 * math.pi / k
    x1 = 1.4 - lam / 8
    gauges = (x1, x1 + 0.1 * lam, x1 + 0.25 * lam)

    def eta(x, t):      # incident toward -x, reflected toward +x, amplitude H/2 and kr H/2
        return 0.5 * H * (math.cos(w * t + k * x + 0.3) + kr * math.cos(w * t - k * x - 1.0))

    env = _fake_env(eta, period, dt, d, H, gauges)
    ratios = []
    for n in range(200):
        env.time = n * dt
        WaveAbsorbEnv._record_gauges(env)
        span = env._gauge_t[-1] - env._gauge_t[0]
        assert span < period + dt + 1e-9                 # never more than a period and a step
        ratios.append(env._refl)
    first = int(np.ceil(period / dt - 1e-9))             # the first step whose window spans T
    assert all(r == 0.0 for r in ratios[:first])
    assert np.allclose(ratios[first:], kr ** 2, rtol=1e-9)
    assert env._sep["kr"] == pytest.approx(kr, rel=1e-9)


def test_two_period_window_counts_half_harmonics_and_the_residual():
    """reflection_window="two_periods": a reflected wave at w/2 (a column of the half-harmonic
    fit) and one at 4 w (no column: the fit's residual, orthogonal to every column over two
    periods) count with their whole energy beside the first harmonic's; before _count_from
    nothing is counted."""
    from solver.theory import wavenumber as k_of
    period, d, H, dt = 1.2, 0.3, 0.018, 0.05
    a = 0.5 * H
    w = 2 * math.pi / period
    k1, kh, k4 = k_of(period, d), k_of(2 * period, d), k_of(period / 4, d)
    lam = 2 * math.pi / k1
    x1 = 1.4 - lam / 8
    gauges = (x1, x1 + 0.1 * lam, x1 + 0.25 * lam)
    kr1, krh, kr4 = 0.4, 0.3, 0.2

    def eta(x, t):
        return (a * math.cos(w * t + k1 * x + 0.3) + kr1 * a * math.cos(w * t - k1 * x - 1.0)
                + krh * a * math.cos(0.5 * w * t - kh * x + 0.7)
                + kr4 * a * math.cos(4 * w * t - k4 * x + 2.0))

    env = _fake_env(eta, period, dt, d, H, gauges, reflection_window="two_periods",
                    _count_from=5.0)
    ratios = []
    for n in range(200):
        env.time = n * dt
        WaveAbsorbEnv._record_gauges(env)
        assert env._gauge_t[-1] - env._gauge_t[0] < 2 * period + dt + 1e-9
        ratios.append(env._refl)
    first = int(math.ceil(5.0 / dt - 1e-9))
    assert all(r == 0.0 for r in ratios[:first])
    # (within 3 %: the window holds both ends of its two periods, so the columns are
    # orthogonal to the 4 w wave only nearly -- measured 0.2855-0.2941 of 0.29; without the
    # residual the ratio is 0.25, without the half harmonics 0.20)
    assert np.allclose(ratios[first:], kr1 ** 2 + krh ** 2 + kr4 ** 2, rtol=0.03)
    assert env._sep["kr"] == pytest.approx(kr1, rel=0.03)


def test_two_period_window_reads_its_columns_back_through_the_gauge_hat():
    """With the gauges' hat (half-width b) the columns are read back at their own wavenumber
    (a wave at w/2 and one at w seen at sinc^2(k b / 2) of their amplitude count in full);
    the residual's 4 w wave counts as the hat shows it."""
    from solver.theory import wavenumber as k_of
    period, d, H, dt, b = 1.2, 0.3, 0.018, 0.05, 0.06
    a = 0.5 * H
    w = 2 * math.pi / period
    k1, kh, k4 = k_of(period, d), k_of(2 * period, d), k_of(period / 4, d)

    def hat(k):
        return np.sinc(k * b / (2 * math.pi)) ** 2
    lam = 2 * math.pi / k1
    x1 = 1.4 - lam / 8
    gauges = (x1, x1 + 0.06, x1 + 0.42, x1 + 0.66)
    kr1, krh, kr4 = 0.4, 0.3, 0.2

    def eta(x, t):      # what a gauge of half-width b reads
        return (hat(k1) * a * (math.cos(w * t + k1 * x + 0.3) + kr1 * math.cos(w * t - k1 * x - 1.0))
                + hat(kh) * krh * a * math.cos(0.5 * w * t - kh * x + 0.7)
                + hat(k4) * kr4 * a * math.cos(4 * w * t - k4 * x + 2.0))

    env = _fake_env(eta, period, dt, d, H, gauges, reflection_window="two_periods",
                    _count_from=5.0, _gauge_half_width=b)
    for n in range(200):
        env.time = n * dt
        WaveAbsorbEnv._record_gauges(env)
    want = kr1 ** 2 + krh ** 2 + (hat(k4) * kr4) ** 2
    assert hat(k4) < 0.6                              # the 4 w wave half hidden at d/10
    assert env._refl == pytest.approx(want, rel=0.03)
