"""The surface measurement's noise floor: the settled, still WaveAbsorb-v0 tank (1.2 m, d = 0.3 m,
32 bins, the environments' presets), its bins sampled every control interval for a few
seconds with the wall at rest. Prints, per resolution, the RMS and the largest deviation of
the bins from their time mean (mm and in dx), and of the bins' spatial ripple around their
mean level; writes benchmarks/results/surface_noise.md.

    python benchmarks/surface_noise.py [--seconds 5] [--out benchmarks/results]
"""
import argparse
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def measure(dx_over_depth, seconds, scheme, depth=0.3, length=1.2, n_bins=32, dt=0.05):
    from solver import Simulation, scenes
    sc = scenes.wave_machine(dim=2, dx=depth * dx_over_depth, depth=depth, length=length,
                             absorber=False, motion="commanded", stroke=0.1, max_speed=0.3,
                             max_accel=3.0, probes=(), scheme=scheme)
    sim = Simulation(sc)
    sim.advance(1.0)                       # the environments' settling time
    edges = np.linspace(0.0, length, n_bins + 1)
    t0 = time.perf_counter()
    hs = []
    for _ in range(int(round(seconds / dt))):
        sim.advance(dt)
        hs.append(sim.surface_heights(edges))
    hs = np.array(hs)
    dev = hs - hs.mean(axis=0)             # each bin's fluctuation about its own mean
    ripple = hs.mean(axis=0) - hs.mean()   # the mean level's variation along the tank
    dx = sc.dx
    return {"dx_over_depth": dx_over_depth, "n": sim.n, "rms_mm": 1e3 * dev.std(),
            "max_mm": 1e3 * np.abs(dev).max(), "rms_dx": dev.std() / dx,
            "max_dx": np.abs(dev).max() / dx, "ripple_mm": 1e3 * np.ptp(ripple),
            "wall_s": time.perf_counter() - t0}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    from sph_gym.presets import PRESETS
    rows = []
    for name, frac in (("fast", 1 / 10), ("fast", 1 / 20), ("accurate", 1 / 30)):
        r = measure(frac, a.seconds, PRESETS[name]["scheme"])
        r["preset"] = name
        rows.append(r)
        print(f"d/{round(1 / frac)} ({name} scheme settings, {r['n']} particles): bin noise RMS "
              f"{r['rms_mm']:.3f} mm = {r['rms_dx']:.4f} dx, max {r['max_mm']:.3f} mm = "
              f"{r['max_dx']:.4f} dx; spatial ripple of the mean {r['ripple_mm']:.3f} mm",
              flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "surface_noise.md"), "w") as f:
        f.write(f"Command: `python benchmarks/surface_noise.py --seconds {a.seconds:g}`. Still "
                f"1.2 m tank, d = 0.3 m, 32 bins, settled 1 s, sampled every 0.05 s.\n\n")
        f.write("| resolution | scheme settings | particles | RMS (mm) | RMS (dx) | max (mm) | max (dx) | ripple of the mean (mm) |\n")
        f.write("|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| d/{round(1 / r['dx_over_depth'])} | {r['preset']} | {r['n']} | "
                    f"{r['rms_mm']:.3f} | {r['rms_dx']:.4f} | {r['max_mm']:.3f} | "
                    f"{r['max_dx']:.4f} | {r['ripple_mm']:.3f} |\n")


if __name__ == "__main__":
    main()
