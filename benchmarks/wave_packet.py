"""How fast a free wave loses energy at a preset, without a paddle and without a gauge's
height: ``solver.validation.wave_packet`` (a Gaussian packet of linear progressive waves
imposed in a still flume, a control run without it subtracted; the energy from the cells'
mean velocities and the surface heights) -- the height lost per wavelength travelled, beside
``validation.wave_decay``'s gauge-based figure (docs/results.md).

    python benchmarks/wave_packet.py [--cases fast d20 ...] [--out benchmarks/results]

Cases (T = 1 s, d = 0.3 m, a = 0.015 m, sigma = 2 m, 20 m flume, 8 s: the function's
defaults; the fast preset unless said): ``fast``, ``settle5`` (5 s of settling before the packet instead of 2), ``alpha002``
(alpha 0.002), ``d20`` (dx = d/20), ``c10`` (c0 = 10 sqrt(g d)). Prints and appends to wave_packet.md: the decay per
wavelength (a fit over the whole record), split into the energy lost from second 1 to second
2 (a step every case shows) and the height lost per wavelength over seconds 3 on; E at t = 0,
over the first and the last period (over linear theory's), the control run's E (the noise
subtracted), and E / E_lin and the median PE / KE per second.
"""
import argparse
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = {"sigma": 2.0, "x0": 7.0, "length": 20.0, "duration": 8.0}   # validation's defaults
CASES = {
    "fast": {},
    "settle5": {"settle": 5.0},
    "alpha002": {"scheme": {"alpha": 0.002}},
    "d20": {"dx": 0.015},
    "c10": {"scheme": {"c0_factor": 10.0}},
}


def main(argv=None):
    from solver import validation
    from sph_gym.presets import PRESETS
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    lines = []
    t_all = time.perf_counter()
    for name in a.cases:
        kw = dict(BASE, **CASES[name])
        scheme = dict(PRESETS["fast"]["scheme"], **kw.pop("scheme", {}))
        r = validation.wave_packet(scheme=scheme, **kw)
        t, e, q = r["t"], r["energy"], r["pe_over_ke"]
        secs = range(int(round(t[-1])))
        means = np.array([e[(t >= k - 1e-9) & (t < k + 1 - 1e-9)].mean() for k in secs])
        per_s = "; ".join(f"{k}: {m:.3f} / {np.median(q[(t >= k - 1e-9) & (t < k + 1 - 1e-9)]):.2f}"
                          for k, m in zip(secs, means))
        # the loss split: the step from second 1 to second 2, and the rate over seconds 3 on
        step = 1.0 - means[2] / means[1]
        late = np.arange(3, len(means))
        cg_over_L = r["travelled_wavelengths"] / kw["duration"]
        slope = np.polyfit(cg_over_L * (late + 0.5), np.log(means[late]), 1)[0]
        rate = 1.0 - np.exp(0.5 * slope)
        ctrl = r["control_energy"]
        line = (f"| {name} | {100 * r['decay_per_wavelength']:.2f} % | {100 * step:.1f} % | "
                f"{100 * rate:.2f} % | {r['energy_at_start']:.3f} | {r['initial_energy']:.3f} | "
                f"{r['value']:.3f} | {ctrl[0]:.3f} .. {ctrl.max():.3f} | "
                f"{r['travelled_wavelengths']:.1f} | {per_s} | {r['wall_s']:.0f} |")
        print(line, flush=True)
        lines.append(line)
    os.makedirs(a.out, exist_ok=True)
    cmd = "python benchmarks/wave_packet.py " + " ".join(argv if argv is not None else
                                                         __import__("sys").argv[1:])
    with open(os.path.join(a.out, "wave_packet.md"), "a") as f:
        f.write(f"\nCommand: `{cmd}` ({time.perf_counter() - t_all:.0f} s, 1 thread unless "
                "NUMBA_NUM_THREADS says otherwise).\n\n| case | height lost per wavelength (fit) | "
                "energy step, second 1 to 2 | height lost per wavelength, seconds 3 on | E / E_lin "
                "at t = 0 | over the first period | over the last | control's E / E_lin | "
                "wavelengths travelled | E / E_lin and PE / KE, second by second | wall s (one of "
                "the two runs) |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
