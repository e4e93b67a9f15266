"""The delta-SPH diffusion's correction, hydrostatic (Fourtakas et al. 2019) against
renormalised (Antuono et al. 2010; ``WCSPH.diffusion_correction``), paired at the fast preset
(d/10, c0 = 5 sqrt(g d), alpha 0.005, delta 0.05) unless a row says otherwise:

* the paddle's wave three depths out, from the fit over the gauges at 1.5-4.5 d
  (``benchmarks/near_field.py``'s run: piston and flap at T = 1 s (kd 1.37) and 1.5 s (kd 0.80),
  and the piston at d/20);
* the damping ratio of sloshing modes 1-3 in the WaveAbsorb-v0 tank over 12 periods, and the
  controlled runs that split what damps modes 2-3 (``--split``: alpha 0, delta 0.02, the walls'
  viscosity floor at alpha, all three, half the amplitude, c0 = 10 sqrt(g d), d/20);
* the cost of a step (a 4 m d/10 flume, 1,330 particles, one thread, best of 5 half-second
  runs in each of two alternating processes per correction);
* with ``--awas``, the active absorber in the closed 6 m flume (``validation.awas_generation``'s
  case, 60 s): its mean offset and slow strokes over the stroke S, and the low-frequency
  (< 0.3 Hz) rms of the surface it reads and of the paddle, from 20 s on (its log).

    python benchmarks/diffusion_correction.py [--skip-near-field] [--split] [--awas]
                                              [--out benchmarks/results]

Writes diffusion_correction.md. About 5 minutes on one core (most of it the d/20 near field);
``--split`` and ``--awas`` add a minute or two each.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CORRECTIONS = ("hydrostatic", "renormalised")
NEAR_FIELD_CASES = ("base", "flap", "T15", "flap_T15", "d20")
SPLIT = {   # name: (scheme changes, sloshing_damping keywords, walls' alpha floor or None)
    "alpha 0": ({"alpha": 0.0}, {}, None),
    "delta 0.02": ({"delta": 0.02}, {}, None),
    "walls' alpha floor 0.005 (= alpha)": ({}, {}, 0.005),
    "alpha 0, delta 0.02, walls' floor 0": ({"alpha": 0.0, "delta": 0.02}, {}, 0.0),
    "amplitude 0.025 d": ({}, {"amplitude": 0.0075}, None),
    "c0 = 10 sqrt(g d)": ({"c0_factor": 10.0}, {}, None),
    "d/20": ({}, {"dx": 0.015}, None),
}

COST = r"""
import sys, time, numba
numba.set_num_threads(1)
from solver import Simulation, scenes
from sph_gym.presets import PRESETS
sc = scenes.wave_machine(dim=2, dx=0.03, length=4.0,
                         scheme=dict(PRESETS["fast"]["scheme"], diffusion_correction=sys.argv[1]))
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


def _fast(correction, **changes):
    from sph_gym.presets import PRESETS
    return dict(PRESETS["fast"]["scheme"], diffusion_correction=correction, **changes)


def sloshing(correction, changes=None, wall_floor=None, **kw):
    from solver import validation
    from solver.schemes import wcsph
    old = wcsph.WALL_ALPHA_MIN
    if wall_floor is not None:
        wcsph.WALL_ALPHA_MIN = wall_floor    # read when a simulation is built
    try:
        kw = {"dx": 0.03, **kw}
        return [validation.sloshing_damping(mode=m, scheme=_fast(correction, **(changes or {})),
                                            n_periods=12, **kw)["zeta"] for m in (1, 2, 3)]
    finally:
        wcsph.WALL_ALPHA_MIN = old


def awas(correction, period=1.2, height=0.025, depth=0.3, length=6.0, duration=60.0):
    """The closed-flume absorber run of ``validation.awas_generation``, with the absorber's log."""
    import numpy as np
    from scipy.signal import welch

    from solver import Simulation, scenes, theory
    sc = scenes.wave_machine(dim=2, dx=depth / 10, depth=depth, length=length, absorber=False,
                             motion="sine", period=period, height=height, probes=(),
                             scheme=_fast(correction), absorption=True)
    sim = Simulation(sc)
    S = theory.stroke_for_height("piston", height, period, depth)
    sim.advance(duration)
    mot = next(pl.motion for pl in sc.planes if pl.name == "paddle")
    t, X, _, eta_m, _ = mot.history()
    after = t > 5 * period
    w = int(round(5 * period / mot.control_dt))
    slow = np.convolve(X, np.ones(w) / w, mode="valid")[w:]
    m = t > 20.0

    def low_rms(sig):
        f, P = welch(sig[m] - sig[m].mean(), fs=1.0 / mot.control_dt, nperseg=1024)
        b = f < 0.3
        return float(np.sqrt(np.trapezoid(P[b], f[b])))
    return {"drift": abs(float(X[after].mean())) / S, "excursion": float(np.abs(slow).max()) / S,
            "eta_low_mm": 1e3 * low_rms(eta_m), "x_low_mm": 1e3 * low_rms(X)}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--skip-near-field", action="store_true")
    p.add_argument("--split", action="store_true", help="the controlled sloshing runs")
    p.add_argument("--awas", action="store_true", help="the active absorber in a closed flume")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    import numba
    numba.set_num_threads(1)
    sys.path.insert(0, HERE)
    import near_field
    t_all = time.perf_counter()
    lines = []
    if not a.skip_near_field:
        lines += ["| case | hydrostatic: H at 3 d vs Biesel (fit) | renormalised |", "|---|---|---|"]
        for name in NEAR_FIELD_CASES:
            fit = [near_field.run(**near_field.CASES[name], diffusion_correction=c)["fit_3d"]
                   for c in CORRECTIONS]
            lines.append(f"| {name} | {100 * (fit[0] - 1):+.1f} % | {100 * (fit[1] - 1):+.1f} % |")
            print(lines[-1], flush=True)
        lines.append("")
    lines += ["| sloshing, 12 periods | correction | zeta mode 1 | mode 2 | mode 3 |",
              "|---|---|---|---|---|"]
    for c in CORRECTIONS:
        z = sloshing(c)
        lines.append(f"| fast preset | {c} | {z[0]:.4f} | {z[1]:.4f} | {z[2]:.4f} |")
        print(lines[-1], flush=True)
    if a.split:
        for name, (changes, kw, floor) in SPLIT.items():
            z = sloshing("renormalised", changes, floor, **kw)
            lines.append(f"| {name} | renormalised | {z[0]:.4f} | {z[1]:.4f} | {z[2]:.4f} |")
            print(lines[-1], flush=True)
    if a.awas:
        lines += ["", "| absorber, closed 6 m flume, 60 s | mean offset / S | slow strokes "
                  "(5-period means) / S | surface < 0.3 Hz, rms (mm) | paddle < 0.3 Hz, rms (mm) |",
                  "|---|---|---|---|---|"]
        for c in CORRECTIONS:
            r = awas(c)
            lines.append(f"| {c} | {r['drift']:.3f} | {r['excursion']:.3f} | "
                         f"{r['eta_low_mm']:.2f} | {r['x_low_mm']:.1f} |")
            print(lines[-1], flush=True)
    lines += ["", "| correction | us per step (best, 2 processes) | particles |", "|---|---|---|"]
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""),
               NUMBA_NUM_THREADS="1")
    cost = {c: [] for c in CORRECTIONS}
    for _ in range(2):
        for c in CORRECTIONS:
            out = subprocess.run([sys.executable, "-c", COST, c], capture_output=True, text=True,
                                 env=env, check=True).stdout.split()
            cost[c].append((float(out[0]), int(out[1])))
    for c in CORRECTIONS:
        us, n = min(cost[c])
        lines.append(f"| {c} | {us:.0f} | {n} |")
        print(lines[-1], flush=True)
    ratio = min(cost["renormalised"])[0] / min(cost["hydrostatic"])[0]
    lines.append(f"\nrenormalised / hydrostatic cost per step: {ratio:.2f}")
    os.makedirs(a.out, exist_ok=True)
    cmd = "python benchmarks/diffusion_correction.py" + (" --skip-near-field" if a.skip_near_field else "") + (
        " --split" if a.split else "") + (" --awas" if a.awas else "")
    with open(os.path.join(a.out, "diffusion_correction.md"), "w") as f:
        f.write(f"Command: `{cmd}` ({time.perf_counter() - t_all:.0f} s, one thread).\n\n")
        f.write("\n".join(lines) + "\n")
    print(json.dumps({"ratio": ratio}))


if __name__ == "__main__":
    main()
