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


@pytest.mark.parametrize("period", [1.2, 1.23, 1.26, 1.549])
def test_window_fills_and_reads_kr(period):
    d, H, dt, kr = 0.3, 0.018, 0.05, 0.5
    k, w = wavenumber(period, d), 2 * math.pi / period
    lam = 2 * math.pi / k
    x1 = 1.4 - lam / 8
    gauges = (x1, x1 + 0.1 * lam, x1 + 0.25 * lam)

    def eta(x, t):      # incident toward -x, reflected toward +x, amplitude H/2 and kr H/2
        return 0.5 * H * (math.cos(w * t + k * x + 0.3) + kr * math.cos(w * t - k * x - 1.0))

    env = SimpleNamespace(incident_period=period, dt=dt, depth=d, incident_height=H,
                          reflection_gauges=gauges, scene=SimpleNamespace(
                              physics=SimpleNamespace(g=9.81)),
                          _gauge_t=[], _gauge_eta=[], _refl=0.0, _sep=None, time=0.0)
    env.elevation = lambda x: eta(x, env.time)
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
