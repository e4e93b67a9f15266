"""Does still water stay still? The WaveAbsorb tank (1.2 m x 0.3 m, closed) at rest for a long
run, for the presets' schemes and controlled variants: the particles' rms and largest speed
every few seconds, and the surface's sloshing-mode-1 amplitude at the end.

    python benchmarks/still_tank_long.py [--duration 30] [--every 3] [--only NAME ...]
                                         [--out benchmarks/results]

The still-tank hard case of the stability suite (``benchmarks/stability.py``) runs a few
seconds; this one runs the length of a long flume record. A scheme whose still tank gathers
speed pumps energy into the fluid by itself: over a long run it feeds the sloshing modes and
disorders the particles a wave travels through. Prints one line per case and writes
still_tank_long.md (5-10 s per case on one core at d/10, a few minutes at d/20).

Before the delta term's hydrostatic correction came from the local equation of state and the
start lattice from the exact hydrostatic profile (session 11), the fast preset's tank went
from 5 to 99 mm/s rms in 30 s (454 collisions); docs/results.md, "Still water that stays
still".
"""
import argparse
import math
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))
FAST = {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.01, "delta": 0.07}


def cases():
    from sph_gym.presets import PRESETS
    fast = PRESETS["fast"]["scheme"]
    acc = PRESETS["accurate"]["scheme"]
    return [
        ("fast preset (d/10)", 10, fast),
        ("fast, c0 = 7 sqrt(g d)", 10, dict(fast, c0_factor=7.0)),
        ("fast, c0 = 10 sqrt(g d)", 10, dict(fast, c0_factor=10.0)),
        ("accurate preset's scheme at d/10", 10, acc),
        ("old fast preset (alpha 0.05, delta 0.1)", 10, dict(fast, alpha=0.05, delta=0.1)),
        ("fast, delta 0.1", 10, dict(fast, delta=0.1)),
        ("fast preset at d/20", 20, fast),
        # controlled runs around the fast preset, one change each (docs/results.md, "Still
        # water that stays still"; before the fix: git checkout 6a16d90 and run the same)
        ("fast, linear equation of state", 10, dict(fast, eos="linear")),
        ("fast, cfl 0.2", 10, dict(fast, cfl=0.2)),
        ("fast, restitution 0", 10, dict(fast, c_R=0.0)),
        ("fast, support 3.5 dx", 10, dict(fast, support=3.5)),
        ("fast, Riemann dissipation", 10, dict(fast, dissipation="riemann")),
        # the "waves" preset (particle shifting, tapered in the walls' bands), its first form
        # (the bands unshifted) and that without the pairs' artificial viscosity
        ("waves preset (d/10)", 10, PRESETS["waves"]["scheme"]),
        ("walls none (d/10)", 10, dict(PRESETS["waves"]["scheme"], shifting_walls="none")),
        ("walls none, alpha 0", 10, dict(PRESETS["waves"]["scheme"], shifting_walls="none",
                                         alpha=0.0)),
    ]


def run(scheme, d_over_dx, duration, every, depth=0.3, length=1.2):
    import numpy as np

    from solver import Simulation, SimulationError, scenes
    sc = scenes.hydrostatic_tank(dim=2, dx=depth / d_over_dx, depth=depth, length=length,
                                 scheme=scheme)
    sim = Simulation(sc)
    edges = np.linspace(0.0, length, 33)
    cos1 = np.cos(math.pi / length * 0.5 * (edges[1:] + edges[:-1]))
    rows, error = [], ""
    t0 = time.perf_counter()
    try:
        while sim.time < duration - 1e-9:
            sim.advance(every)
            sp = np.sqrt((sim.particles.v ** 2).sum(axis=1))
            rows.append((sim.time, float(np.sqrt((sp ** 2).mean())), float(sp.max())))
    except SimulationError as e:       # a diverging case is a result here, not a crash
        error = f"{type(e).__name__}: {e}"
    hts = sim.surface_heights(edges)
    mode1 = float(2.0 * np.mean((hts - hts.mean()) * cos1))
    return dict(rows=rows, mode1=mode1, collisions=sim.collisions, n=sim.n, error=error,
                wall_s=time.perf_counter() - t0, vref=sc.v_ref)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration", type=float, default=30.0, help="simulated s (default 30)")
    p.add_argument("--every", type=float, default=3.0, help="report interval, s (default 3)")
    p.add_argument("--only", nargs="*", default=None, help="case names to run (substrings)")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    if not (a.duration > 0 and 0 < a.every <= a.duration):
        raise ValueError(f"need duration > 0 and 0 < every <= duration, got {a.duration}, "
                         f"{a.every}")
    import numba
    numba.set_num_threads(1)
    todo = [c for c in cases() if a.only is None or any(o in c[0] for o in a.only)]
    if not todo:
        raise ValueError(f"--only matches no case; the cases are {[c[0] for c in cases()]}")
    lines = ["# Still water over a long run", "",
             f"`python benchmarks/still_tank_long.py --duration {a.duration:g} --every "
             f"{a.every:g}` (1 thread). The WaveAbsorb tank (1.2 m x 0.3 m) at rest; rms / max "
             f"particle speed (mm/s) at each time, the surface's mode-1 amplitude at the end "
             f"(mm), the collision safety net's count. sqrt(g d) = 1715 mm/s.", ""]
    out = []
    for name, ddx, sch in todo:
        r = run(sch, ddx, a.duration, a.every)
        out.append((name, r))
        series = " ".join(f"{rms * 1e3:.1f}" for _, rms, _ in r["rows"])
        print(f"{name:42s} rms speed (mm/s) every {a.every:g} s: {series}; max at the end "
              f"{r['rows'][-1][2] * 1e3 if r['rows'] else float('nan'):.0f} mm/s; mode 1 "
              f"{r['mode1'] * 1e3:+.1f} mm; collisions {r['collisions']}; {r['wall_s']:.0f} s"
              f"{'; ' + r['error'] if r['error'] else ''}", flush=True)
    times = [t for t, _, _ in max((r["rows"] for _, r in out), key=len)]
    lines.append("| case | " + " | ".join(f"{t:g} s" for t in times)
                 + " | max at end | mode 1 (mm) | collisions |")
    lines.append("|---" * (len(times) + 4) + "|")
    for name, r in out:
        cells = [f"{rms * 1e3:.1f}" for _, rms, _ in r["rows"]]
        cells += ["-"] * (len(times) - len(cells))
        end = f"{r['rows'][-1][2] * 1e3:.0f}" if r["rows"] else "-"
        lines.append(f"| {name}{' (' + r['error'][:60] + ')' if r['error'] else ''} | "
                     + " | ".join(cells) + f" | {end} | {r['mode1'] * 1e3:+.1f} | "
                     f"{r['collisions']} |")
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "still_tank_long.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
