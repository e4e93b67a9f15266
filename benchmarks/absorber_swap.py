"""The linear absorber's WaveAbsorb-v0 return at a coarse and a fine resolution, split by
swapping motions: each resolution's own closed loop, and each resolution playing the other's
recorded actions open loop (the actuator is deterministic in the actions). If the coarse
loop's deficit were its gauge steering it to a poor motion, the fine loop's motion would do
better in the coarse fluid; docs/results.md, "The absorber's unconverged return, split by
swapping motions".

    python benchmarks/absorber_swap.py [--seeds 1000-1004] [--coarse 10] [--fine 30]
"""
import argparse
import json

import numpy as np


class Replay:
    """Plays recorded actions, one per step."""

    def __init__(self, actions):
        self.actions = list(actions)
        self.k = 0

    def reset(self, obs=None, info=None):
        self.k = 0

    def __call__(self, obs, info):
        a = self.actions[self.k]
        self.k += 1
        return np.array([a], np.float32)


def episode(d_over_dx, make_policy, seed):
    """(return, actions, wall positions) of one WaveAbsorb-v0 episode at d/``d_over_dx``."""
    import gymnasium as gym

    import sph_gym  # noqa: F401
    env = gym.make("sph_gym/WaveAbsorb-v0", threads=1, dx=0.3 / d_over_dx)
    pol = make_policy(env.unwrapped)
    obs, info = env.reset(seed=seed)
    pol.reset(obs, info)
    total, actions, wall = 0.0, [], []
    while True:
        a = pol(obs, info)
        actions.append(float(np.asarray(a).reshape(-1)[0]))
        obs, r, term, trunc, info = env.step(a)
        total += r
        wall.append(env.unwrapped.wall()[0])
        if term or trunc:
            return total, actions, np.array(wall)


def main(argv=None):
    from agents.baselines import LinearAbsorber
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="1000-1004")
    p.add_argument("--coarse", type=int, default=10)
    p.add_argument("--fine", type=int, default=30)
    a = p.parse_args(argv)
    lo, hi = (int(v) for v in a.seeds.split("-")) if "-" in a.seeds else (int(a.seeds),) * 2
    c, f = a.coarse, a.fine
    print(f"| seed | d/{c} loop | d/{f} loop | d/{c} fluid, d/{f}'s motion | d/{f} fluid, d/{c}'s motion "
          f"| wall motion rms (mm), difference |")
    print("|---|---|---|---|---|---|")
    rows = []
    for seed in range(lo, hi + 1):
        rc, ac, xc = episode(c, LinearAbsorber, seed)
        rf, af, xf = episode(f, LinearAbsorber, seed)
        rcf = episode(c, lambda e: Replay(af), seed)[0]
        rfc = episode(f, lambda e: Replay(ac), seed)[0]
        rows.append((rc, rf, rcf, rfc))
        print(f"| {seed} | {rc:.2f} | {rf:.2f} | {rcf:.2f} | {rfc:.2f} | "
              f"{1e3 * np.sqrt(np.mean(xc ** 2)):.1f}, {1e3 * np.sqrt(np.mean((xc - xf) ** 2)):.1f} |",
              flush=True)
    m = np.mean(rows, axis=0)
    print(f"| mean | {m[0]:.2f} | {m[1]:.2f} | {m[2]:.2f} | {m[3]:.2f} | |")
    print(json.dumps({"mean": m.tolist()}))


if __name__ == "__main__":
    main()
