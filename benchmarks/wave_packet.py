"""How fast a free wave loses energy at a preset, without a paddle and without a gauge's
height: ``solver.validation.wave_packet`` (a Gaussian packet of linear progressive waves
imposed in a still flume, a control run without it subtracted; the energy from the cells'
mean velocities and the surface heights) -- the height lost per wavelength travelled, beside
``validation.wave_decay``'s gauge-based figure (docs/results.md).

    python benchmarks/wave_packet.py [--cases fast d20 ...] [--out benchmarks/results]

Cases (T = 1 s, d = 0.3 m, a = 0.015 m, sigma = 2 m, 20 m flume, 8 s; the fast preset unless
said): ``fast``, ``settle5`` (5 s of settling before the packet instead of 2), ``alpha002``
(alpha 0.002), ``d20`` (dx = d/20), ``c10`` (c0 = 10 sqrt(g d)). Prints and appends to wave_packet.md: the decay per
wavelength, E over the first period and at the end (over linear theory's), and E / E_lin and
the median PE / KE per second.
"""
import argparse
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = {"sigma": 2.0, "x0": 7.0, "length": 20.0, "duration": 8.0}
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
        per_s = "; ".join(f"{k}: {e[(t >= k) & (t < k + 1)].mean():.3f} / "
                          f"{np.median(q[(t >= k) & (t < k + 1)]):.2f}" for k in range(int(t[-1])))
        line = (f"| {name} | {100 * r['decay_per_wavelength']:.2f} % | {r['initial_energy']:.3f} | "
                f"{r['value']:.3f} | {r['travelled_wavelengths']:.1f} | {per_s} | "
                f"{r['wall_s']:.0f} |")
        print(line, flush=True)
        lines.append(line)
    os.makedirs(a.out, exist_ok=True)
    cmd = "python benchmarks/wave_packet.py " + " ".join(argv if argv is not None else
                                                         __import__("sys").argv[1:])
    with open(os.path.join(a.out, "wave_packet.md"), "a") as f:
        f.write(f"\nCommand: `{cmd}` ({time.perf_counter() - t_all:.0f} s, 1 thread unless "
                "NUMBA_NUM_THREADS says otherwise).\n\n| case | height lost per wavelength | "
                "E / E_lin, first period | at the end | wavelengths travelled | E / E_lin and "
                "PE / KE, second by second | wall s (one of the two runs) |\n|---|---|---|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
