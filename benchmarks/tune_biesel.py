"""Tune WaveMachine-v0's Biesel-sine baseline honestly before an agent is compared with it: a
grid over the amplitude ramp (periods) and a stroke factor (on Biesel's stroke), on seeds apart
from the evaluation's (0-9; evaluations use 1000 on).

    python benchmarks/tune_biesel.py [--seeds 0-9] [--ramps 0.25 0.5 1] [--strokes 1 1.04 1.08 1.12]

Prints the grid (mean return per cell) and the best cell, which agents.registry.TUNED_BASELINES
holds as "tuned_biesel".
"""
import argparse
import time

import numpy as np


def seeds_arg(s):
    a, b = s.split("-")
    return list(range(int(a), int(b) + 1))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", type=seeds_arg, default=list(range(10)))
    p.add_argument("--ramps", type=float, nargs="+", default=[0.25, 0.5, 1.0])
    p.add_argument("--strokes", type=float, nargs="+", default=[1.0, 1.04, 1.08, 1.12])
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    args = p.parse_args(argv)
    import gymnasium as gym

    import sph_gym  # noqa: F401
    from agents.baselines import BieselSine, rollout
    env = gym.make(args.env)
    grid = {}
    t0 = time.perf_counter()
    for r in args.ramps:
        for f in args.strokes:
            pol = BieselSine(env, ramp_periods=r, stroke_factor=f)
            grid[(r, f)] = float(np.mean([rollout(env, pol, seed=s)[0] for s in args.seeds]))
            print(f"ramp {r:g} periods, stroke x{f:g}: {grid[(r, f)]:.3f}", flush=True)
    print(f"{args.env}, mean return on seeds {args.seeds[0]}-{args.seeds[-1]} "
          f"({time.perf_counter() - t0:.0f} s)")
    print("ramp (periods) \\ stroke factor | " + " | ".join(f"{f:g}" for f in args.strokes))
    for r in args.ramps:
        print(f"{r:g} | " + " | ".join(f"{grid[(r, f)]:.2f}" for f in args.strokes))
    best = max(grid, key=grid.get)
    print(f"best: ramp_periods {best[0]}, stroke_factor {best[1]}: {grid[best]:.3f}")


if __name__ == "__main__":
    main()
