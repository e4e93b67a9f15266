"""The surface measurement's noise floor in a settled, still tank at the fast preset (the
WaveAbsorb-v0 tank: 1.2 m, d = 0.3 m, d/10, 32 bins). benchmarks/surface_noise.py measured an
RMS of 0.018 dx (0.53 mm) over 5 s, largest 0.10 dx; before the bins were made exact on the
lattice (whole-dx hat, folded at the walls) the aliasing alone was a +-10 mm sawtooth with
moving particles."""
import sys
import os

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "benchmarks"))


def test_noise_floor_at_the_fast_preset():
    from surface_noise import measure

    from sph_gym.presets import PRESETS
    r = measure(1 / 10, 2.0, PRESETS["fast"]["scheme"])
    assert r["rms_dx"] < 0.04, r          # 2x the 5 s benchmark figure
    assert r["max_dx"] < 0.25, r
    assert np.isfinite(r["ripple_mm"])
