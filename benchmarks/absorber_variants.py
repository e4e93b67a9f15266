"""How much room the linear absorber leaves on WaveAbsorb-v0: its return against variants of
itself (gain, deadband) on held-out seeds, and against a transit estimate (not a bound).

    python benchmarks/absorber_variants.py [--seeds 2000-2007] [--out benchmarks/results]

The transit estimate: a perfect absorber still has to wait for the energy to reach the wall at
the group velocity c_g. A slosh mode is two progressive waves, one heading for the wall
(gone after L/c_g), one heading away (gone after 2L/c_g); with surface energy half the wave
energy, the return is about -(1/2) (1/dt) * (integral of the remaining fraction over time)
= -L / (2 c_g dt) = -10 L/c_g at dt = 0.05 s. SPH's numerical damping takes energy out as well, so
measured returns can beat it. It is NOT a bound even without damping: in linear theory the
linear absorber itself beats it (mode 1: -8.98 against -9.10), because the wall acts on the
surface at once and the long components travel at up to sqrt(g d), faster than c_g. The
optimal-control bound is ``sph_gym.bound`` (a QP on the linear modal model).
Writes absorber_variants.md and .csv.
"""
import argparse
import csv
import math
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def transit_estimate(mode, length, depth, dt):
    from solver import theory
    k = mode * math.pi / length
    T = 2 * math.pi / math.sqrt(9.81 * k * math.tanh(k * depth))
    cg = theory.group_velocity(T, depth)
    return -length / cg / dt * 0.5


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", default="2000-2007", help="first-last (inclusive)")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    lo, hi = (int(v) for v in a.seeds.split("-"))
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.baselines import LinearAbsorber, Zero, rollout
    env = gym.make("sph_gym/WaveAbsorb-v0", threads=1)
    e = env.unwrapped
    seeds = list(range(lo, hi + 1))
    variants = [("zero action", Zero())] + [
        (f"linear absorber, gain {g:g}" + (f", deadband {1000 * db:g} mm" if db else ""),
         LinearAbsorber(env, gain=g, deadband=db))
        for g, db in ((1.0, 0.0), (0.7, 0.0), (0.85, 0.0), (1.15, 0.0), (1.0, 0.0005), (1.0, 0.001))]
    rows, modes = [], []
    t0 = time.perf_counter()
    for name, pol in variants:
        R = []
        for s in seeds:
            ret, _, info = rollout(env, pol, seed=s)
            R.append(ret)
            if name == "zero action":
                modes.append(info["mode"])
        rows.append((name, float(np.mean(R)), float(np.std(R))))
        print(f"{name:>40}: {rows[-1][1]:8.3f} +- {rows[-1][2]:.3f}", flush=True)
    bound = float(np.mean([transit_estimate(m, e.length, e.depth, e.dt) for m in modes]))
    base = rows[1][1]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "absorber_variants.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "mean_return", "std_return"])
        w.writerows(rows)
    md = [f"WaveAbsorb-v0 (default: slosh modes 1-3), seeds {lo}-{hi} (modes {modes}); "
          f"`python benchmarks/absorber_variants.py` ({time.perf_counter() - t0:.0f} s)\n",
          "| policy | return | better than gain 1 by |", "|---|---|---|"]
    md += [f"| {n} | {m:.2f} +- {s:.2f} | {100 * (m - base) / abs(base):+.1f} % |" for n, m, s in rows]
    md.append(f"| transit estimate (not a bound: see the docstring) | {bound:.2f} | {100 * (bound - base) / abs(base):+.1f} % |")
    with open(os.path.join(a.out, "absorber_variants.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
