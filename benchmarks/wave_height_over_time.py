"""Does a flume keep its wave height as a run goes on? (docs/results.md, "Wave generation")

    python benchmarks/wave_height_over_time.py [--d-over-dx 10] [--scheme '{"c0_factor": 7}']
                                               [--length 20] [--duration 28] [--offsets 0 0.001 ...]

A regular wave (T 1 s, H 0.024 m, depth 0.3 m, piston) in a flume long enough that nothing
comes back from its far wall within the run (no absorbing zone: 20 m returns the reflection
to 3 m after ~40 s), gauges at 0.3, 1.5 and 3 m; prints each gauge's first-harmonic height
over consecutive 6 s windows from 4 s. The wave-decay benchmark measures the first wave
train only; this one shows whether the loss per wavelength grows with time. One run's late
windows move by several per cent with a shift of the sub-step schedule, so compare ensembles
(``--offsets``): at d/10 the height at 3 m in 22-28 s over 4-10 s is 0.823 [0.754, 0.856]
at the fast preset's c0 = 5 sqrt(gd) and 0.922 [0.883, 0.954] at c0 = 7 (four offsets each;
docs/results.md). Default scheme: the fast preset's, with --scheme's settings
replacing its own. Numba's default thread count; ~45 s a run at d/10.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from solver import validation  # noqa: E402
from sph_gym.presets import PRESETS  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--d-over-dx", type=int, default=10)
    p.add_argument("--scheme", default="{}", help="JSON scheme settings over the fast preset's")
    p.add_argument("--length", type=float, default=20.0)
    p.add_argument("--duration", type=float, default=28.0)
    p.add_argument("--offsets", type=float, nargs="+", default=[0.0],
                   help="schedule offsets (s): one run each, then the ensemble's mean and range "
                        "of late / early per gauge")
    a = p.parse_args(argv)
    scheme = dict(PRESETS["fast"]["scheme"], **json.loads(a.scheme))
    ratios = []
    for off in a.offsets:
        t0 = time.perf_counter()
        r = validation.wave_height_over_time(dx=0.3 / a.d_over_dx, scheme=scheme,
                                             length=a.length, duration=a.duration,
                                             schedule_offset=off)
        wall = time.perf_counter() - t0
        print(f"d/{a.d_over_dx} scheme={scheme} length={a.length} m, {r['n']} particles, "
              f"schedule offset {off:g} s, {wall:.0f} wall s for {a.duration} s")
        print("window (s) | " + " | ".join(f"H at {x:g} m (mm)" for x in r["x"]))
        for w0, H in zip(r["windows"], r["H"]):
            print(f"{w0:.0f}-{w0 + 6:.0f} | " + " | ".join(f"{1e3 * h:.1f}" for h in H))
        ratios.append(r["late_over_early"])
    ratios = np.array(ratios)
    print(f"late / early over {len(ratios)} run(s): " + " | ".join(
        f"{x:g} m: {m:.3f} [{lo:.3f}, {hi:.3f}]" for x, m, lo, hi in
        zip(r["x"], ratios.mean(0), ratios.min(0), ratios.max(0))), flush=True)


if __name__ == "__main__":
    main()
