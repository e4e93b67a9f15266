"""The walls' pressure continuation, hydrostatic against renormalised
(``WCSPH.wall_pressure_gradient``), paired case by case:

* the mode-1 standing-wave period (``validation.standing_wave``, the settled start, the scene's
  own scheme settings): 2-D at d/10, and 3-D in a channel 4 dx and 10 dx wide at d/10 (with
  ``--d20``, 4 dx at d/20 as well) -- the narrow channel's period error is the side walls';
* regular waves down the long flume at the fast preset (``validation.wave_decay``, piston and
  flap, T = 1 s, d/10): height lost per wavelength and the first probe's height against
  Biesel;
* the damping ratio and period of sloshing modes 1-3 in the WaveAbsorb-v0 tank at the fast
  preset (12 periods);
* the cost of a step (a 4 m d/10 flume at the fast preset, 1,330 particles, one thread, best
  of 5 half-second runs in each of two alternating processes per setting).

    python benchmarks/wall_pressure_gradient.py [--d20] [--out benchmarks/results]
    python benchmarks/wall_pressure_gradient.py --accurate

Writes wall_pressure_gradient.md. About 8 minutes on one core (add 5 for --d20).
``--accurate`` runs only the standing-wave period at the accurate preset's resolution and
scheme without the option (d/30, c0 = 10 sqrt(g d), cfl 0.4, alpha 0.02; issue 11's 1 % / 3 %
targets), 2-D and the 3-D channel 4 dx wide, and writes wall_pressure_gradient_accurate.md
(~10 minutes on one core).
"""
import argparse
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SETTINGS = ("hydrostatic", "renormalised")

COST = r"""
import sys, time, numba
numba.set_num_threads(1)
from solver import Simulation, scenes
from sph_gym.presets import PRESETS
sc = scenes.wave_machine(dim=2, dx=0.03, length=4.0,
                         scheme=dict(PRESETS["fast"]["scheme"], wall_pressure_gradient=sys.argv[1]))
sim = Simulation(sc)
sim.advance(0.2)
best = 1e9
for _ in range(5):
    n0 = sim.n_steps
    t0 = time.perf_counter()
    sim.advance(0.5)
    best = min(best, (time.perf_counter() - t0) / (sim.n_steps - n0))
print(best * 1e6, sim.n)
"""


def _fast(setting):
    from sph_gym.presets import PRESETS
    return dict(PRESETS["fast"]["scheme"], wall_pressure_gradient=setting)


# the accurate preset's scheme without the option, pinned (sph_gym.presets: the preset takes it)
ACCURATE = {"c0_factor": 10.0, "cfl": 0.4, "alpha": 0.02}


def standing(setting, dim, dx, width_dx=None, base=None):
    from solver import validation
    kw = {} if width_dx is None else {"width": width_dx * dx}
    r = validation.standing_wave(dim=dim, dx=dx, scheme=dict(base or {},
                                                             wall_pressure_gradient=setting),
                                 **kw)
    return r["value"] / r["reference"] - 1


def flume(setting, paddle):
    from solver import validation
    r = validation.wave_decay(paddle=paddle, dx=0.03, scheme=_fast(setting))
    return r["decay_per_wavelength"], r["first_vs_biesel"]


def sloshing(setting):
    from solver import validation
    out = []
    for m in (1, 2, 3):
        r = validation.sloshing_damping(mode=m, dx=0.03, scheme=_fast(setting), n_periods=12)
        out.append((r["zeta"], r["period"] / r["period_reference"] - 1))
    return out


def cost():
    best = {s: 1e9 for s in SETTINGS}
    for _ in range(2):
        for s in SETTINGS:
            out = subprocess.run([sys.executable, "-c", COST, s], capture_output=True,
                                 text=True, check=True, cwd=ROOT,
                                 env=dict(os.environ, NUMBA_NUM_THREADS="1")).stdout.split()
            best[s] = min(best[s], float(out[0]))
    return best


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--d20", action="store_true", help="the 4 dx channel at d/20 too")
    p.add_argument("--accurate", action="store_true",
                   help="only the standing wave at the accurate preset's d/30 and scheme")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    t_all = time.perf_counter()
    lines = ["| case | hydrostatic | renormalised |", "|---|---|---|"]

    def row(name, vals, fmt):
        lines.append(f"| {name} | " + " | ".join(fmt(v) for v in vals) + " |")
        print(lines[-1], flush=True)

    pct = lambda v: f"{100 * v:+.2f} %"   # noqa: E731
    if a.accurate:
        dx = 0.5 / 30
        row("standing-wave period, 2-D d/30, accurate scheme",
            [standing(s, 2, dx, base=ACCURATE) for s in SETTINGS], pct)
        row("standing-wave period, 3-D 4 dx wide, d/30, accurate scheme",
            [standing(s, 3, dx, 4, base=ACCURATE) for s in SETTINGS], pct)
        lines += ["", f"({time.perf_counter() - t_all:.0f} s in all, one thread; "
                  "`python benchmarks/wall_pressure_gradient.py --accurate`; "
                  "the scheme: c0 = 10 sqrt(g d), cfl 0.4, alpha 0.02, depth 0.5 m, "
                  "the settled start)"]
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "wall_pressure_gradient_accurate.md"), "w") as f:
            f.write("# The standing-wave period at the accurate preset, hydrostatic against "
                    "renormalised wall continuation\n\n" + "\n".join(lines) + "\n")
        return
    row("standing-wave period, 2-D d/10", [standing(s, 2, 0.05) for s in SETTINGS], pct)
    cases = [(0.05, 4), (0.05, 10)] + ([(0.025, 4)] if a.d20 else [])
    for dx, w in cases:
        row(f"standing-wave period, 3-D {w} dx wide, d/{round(0.5 / dx)}",
            [standing(s, 3, dx, w) for s in SETTINGS], pct)
    for paddle in ("piston", "flap"):
        r = [flume(s, paddle) for s in SETTINGS]
        row(f"{paddle} flume d/10: lost per wavelength", [v[0] for v in r],
            lambda v: f"{100 * v:.2f} %")
        row(f"{paddle} flume d/10: first probe vs Biesel", [v[1] for v in r], pct)
    z = [sloshing(s) for s in SETTINGS]
    for m in range(3):
        row(f"sloshing mode {m + 1}: zeta (12 periods); period error",
            [v[m] for v in z], lambda v: f"{v[0]:.4f}; {100 * v[1]:+.2f} %")
    c = cost()
    row("cost of a step, 4 m d/10 flume, 1 thread (us)", [c[s] for s in SETTINGS],
        lambda v: f"{v:.0f}")
    lines += ["", f"({time.perf_counter() - t_all:.0f} s in all; "
              "`python benchmarks/wall_pressure_gradient.py" + (" --d20" if a.d20 else "") + "`)"]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "wall_pressure_gradient.md"), "w") as f:
        f.write("# The walls' pressure continuation, hydrostatic against renormalised\n\n"
                + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
