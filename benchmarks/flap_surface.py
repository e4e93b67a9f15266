"""The surface next to a paddle on both backends: the same commanded motion played open loop
on StrokeLimitedAbsorb-v0 in SPH and on the linear modal model, and how far SPH's surface
bins are from the model's (docs/results.md, "The surface at a flap").

    python benchmarks/flap_surface.py [--paddle flap piston] [--periods 1.6 0.8] [--steps 60]
        [--vertical-fold]

The command is a sine of 0.6 x the speed limit at each period; per case it prints the wall
motion's rms on both backends and their difference, the elevation's rms difference over the
model's rms, and the rms of the four bins next to the paddle. ``--vertical-fold`` reads the
bins folded at the vertical through the wall's still-water line instead of at the face (the
measurement before session 18), for the before/after comparison.
"""
import argparse
import math

import numpy as np


def run(backend, paddle, period, steps, amplitude=0.6):
    import gymnasium as gym

    import sph_gym  # noqa: F401
    env = gym.make("sph_gym/StrokeLimitedAbsorb-v0", backend=backend, paddle=paddle)
    e = env.unwrapped
    env.reset(seed=0, options={"mode": 1, "amplitude": 0.0001})
    H, W = [], []
    for k in range(steps):
        a = amplitude * math.sin(2 * math.pi * (k + 1) * e.dt / period)
        env.step(np.array([a], np.float32))
        H.append(e.heights())
        W.append(e.wall()[0])
    return np.array(H), np.array(W)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--paddle", nargs="+", default=["flap", "piston"])
    p.add_argument("--periods", type=float, nargs="+", default=[1.6, 0.8])
    p.add_argument("--steps", type=int, default=60)
    p.add_argument("--vertical-fold", action="store_true")
    a = p.parse_args(argv)
    if a.vertical_fold:
        from solver import diagnostics
        extent = diagnostics.wall_extent

        def vertical(sim, z=None):      # the still-water line's vertical, at every height
            lo, hi = extent(sim)
            return (lo, hi) if z is None else (np.full(np.shape(z), lo), np.full(np.shape(z), hi))
        diagnostics.wall_extent = vertical
    rms = lambda q: float(np.sqrt(np.mean(q ** 2)))     # noqa: E731
    print("| paddle | T (s) | wall rms SPH / model, difference (mm) | eta: rms difference / model rms "
          "| first 4 bins rms SPH / model (mm) |")
    print("|---|---|---|---|---|")
    for paddle in a.paddle:
        for T in a.periods:
            Hs, Ws = run("sph", paddle, T, a.steps)
            Hl, Wl = run("linear", paddle, T, a.steps)
            print(f"| {paddle} | {T:g} | {1e3 * rms(Ws):.2f} / {1e3 * rms(Wl):.2f}, {1e3 * rms(Ws - Wl):.2f} "
                  f"| {rms(Hs - Hl) / rms(Hl):.2f} | {1e3 * rms(Hs[:, :4]):.2f} / {1e3 * rms(Hl[:, :4]):.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
