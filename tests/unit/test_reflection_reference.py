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


def test_acceleration_limit_binds_and_holds():
    """With max_accel below what the short-stroke optimum uses (its squared-off motion; 3 m/s^2
    never binds), the motion keeps it (second differences) and the ratio rises: 0.136 free,
    0.216 at 0.1 m/s^2, less than a full-stroke sine's own w^2 S = 0.137."""
    free = steady_reflection_reference(1.2, 0.018, D, 0.005, 0.3, 3.0)
    ref = steady_reflection_reference(1.2, 0.018, D, 0.005, 0.3, 0.1)
    x = ref.motion
    h = 1.2 / len(x)
    acc = (np.roll(x, -1) - 2 * x + np.roll(x, 1)) / h ** 2
    assert np.max(np.abs(acc)) <= 0.1 * (1 + 1e-6)
    assert ref.ratio > free.ratio + 0.05


def test_gauge_hat_weighs_the_harmonics_above_the_fit():
    """gauge_half_width: the harmonics above 3 w count through the hat's sinc^2 (what the
    reward's residual reads), the fitted ones in full; the weighted optimum is lower (a
    squarer motion pays less for its high harmonics) and equals its own objective recomputed
    by FFT with those weights."""
    b, S, T, H = 0.06, 0.005, 1.0, 0.015
    a = 0.5 * H
    plain = steady_reflection_reference(T, H, D, S, 0.3, 3.0)
    ref = steady_reflection_reference(T, H, D, S, 0.3, 3.0, gauge_half_width=b)
    assert ref.ratio < 0.5 * plain.ratio           # 0.0019 against 0.0090
    x = ref.motion
    X = np.fft.rfft(x) * 2 / len(x)
    X[-1] *= 0.5

    def weight(j):
        k = theory.wavenumber(T / j, D)
        return _m(T, j) * (np.sinc(k * b / (2 * math.pi)) ** 2 if j > 3 else 1.0)
    J = abs(a + weight(1) * X[1]) ** 2 + sum(abs(weight(j) * X[j]) ** 2 for j in range(2, len(X)))
    assert J / a ** 2 == pytest.approx(ref.ratio, rel=1e-6, abs=1e-10)
