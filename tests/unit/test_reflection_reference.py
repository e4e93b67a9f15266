"""sph_gym.bound.steady_reflection_reference: the least steady reflected energy of a wall with
limits, checked where it is known exactly -- zero with stroke to spare (a sine of a_i / m_1
cancels the reflection), and with a short stroke between the pure sine of full stroke (a
feasible point: an upper bound) and the first harmonic's ceiling 4 S / pi of any |X| <= S
(a lower bound) -- and recomputed from its motion by an independent FFT."""
import math

import numpy as np
import pytest

from solver import theory, wavemakers
from sph_gym.bound import steady_reflection_reference

D = 0.3


def _m(period, j=1):
    kd = min(theory.wavenumber(period / j, D) * D, 20.0)
    return wavemakers.get("piston").transfer(kd)


@pytest.mark.parametrize("period,height", [(1.0, 0.015), (1.2, 0.018), (1.4, 0.021)])
def test_stroke_to_spare_cancels_the_reflection(period, height):
    ref = steady_reflection_reference(period, height, D, 0.05, 0.3, 3.0)
    assert ref.ratio < 1e-8
    assert abs(ref.first_harmonic) == pytest.approx(0.5 * height / _m(period), rel=1e-4)


@pytest.mark.parametrize("period,height", [(1.0, 0.015), (1.2, 0.018), (1.4, 0.021)])
def test_short_stroke_between_exact_bounds(period, height):
    S, a = 0.005, 0.5 * height
    ref = steady_reflection_reference(period, height, D, S, 0.3, 3.0, n=128)
    upper = (1 - _m(period) * S / a) ** 2 if _m(period) * S < a else 0.0
    lower = max(0.0, 1 - _m(period) * 4 / math.pi * S / a) ** 2
    assert lower - 1e-9 <= ref.ratio <= upper + 1e-9
    assert ref.ratio < 0.9 * upper          # better than the clipped sine (it squares the wave)
    x = ref.motion
    assert np.max(np.abs(x)) <= S * (1 + 1e-6)
    h = period / len(x)
    assert np.max(np.abs(np.diff(np.r_[x, x[0]]))) / h <= 0.3 * (1 + 1e-6)
    # the objective from the motion's spectrum, independently
    X = np.fft.rfft(x) * 2 / len(x)
    X[-1] *= 0.5                      # the Nyquist bin's amplitude
    J = abs(a + _m(period) * X[1]) ** 2 + sum(abs(_m(period, j) * X[j]) ** 2
                                               for j in range(2, len(X)))
    assert J / a ** 2 == pytest.approx(ref.ratio, rel=1e-6, abs=1e-10)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="max_stroke"):
        steady_reflection_reference(1.2, 0.018, D, 0.0)
    with pytest.raises(ValueError, match="n must be even"):
        steady_reflection_reference(1.2, 0.018, D, 0.005, n=65)
