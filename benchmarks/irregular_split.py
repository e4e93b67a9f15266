"""Where the irregular sea's height goes: the JONSWAP case of ``benchmarks/wave_generation.py``
(Hs 0.04 m, Tp 1 s, gamma 3.3, d 0.3 m, gauge 3 d out, 100 peak periods, the fast preset at
d/10) split by frequency band (``validation.IRREGULAR_BANDS``: the measured energy over the
target sea's in each band) with one controlled run per suspect, and a regular wave at the
peak band's centre over the same record (its first-harmonic height in 8 s windows).

    python benchmarks/irregular_split.py [--cases base hs01 ...] [--name irregular_split]

Cases: ``base``; ``hs01`` (Hs 0.01 m: the amplitude); ``gauge1d`` / ``gauge6d`` (the gauge at
1 / 6 depths: generation against propagation; both at Hs 0.01 m); ``narrow`` (Hs 0.01 m,
components over 0.95-1.35 fp only: interactions with the rest of the spectrum);
``band16`` (components over 0.5-1.6 fp: whether the short components' loss drags the peak
band); ``alpha0_wall0`` (Hs 0.01 m, alpha 0 and no floor under the walls' artificial
viscosity); ``delta002`` (Hs 0.01 m, delta 0.02); ``renormalised`` (the renormalised density
diffusion); ``support35`` / ``support40`` / ``support25`` (kernel support 3.5 / 4 / 2.5 dx);
``cfl03`` (cfl 0.3: the time integration); ``d20`` (dx = d/20, ~8x the cost);
``regular`` (a regular wave, T 0.87 s, H 0.01 m, in the same tank, 60 s). Writes
``benchmarks/results/<name>.md`` (one row per case, as it finishes).
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)

SMALL = {"hs": 0.01}
CASES = {
    "base": {},
    "hs01": SMALL,
    "gauge1d": dict(SMALL, gauge_depths=1.0),
    "gauge6d": dict(SMALL, gauge_depths=6.0),
    "narrow": dict(SMALL, f_range=(0.95, 1.35)),
    "band16": {"f_range": (0.5, 1.6)},
    "alpha0_wall0": dict(SMALL, scheme={"alpha": 0.0}, wall_alpha_min=0.0),
    "delta002": dict(SMALL, scheme={"delta": 0.02}),
    "renormalised": {"scheme": {"diffusion_correction": "renormalised"}},
    "support35": {"scheme": {"support": 3.5}},
    "support40": {"scheme": {"support": 4.0}},
    "support25": {"scheme": {"support": 2.5}},
    "cfl03": {"scheme": {"cfl": 0.3}},
    "d20": {"dx": 0.015},
    "regular": None,
}


def run_irregular(scheme=None, wall_alpha_min=None, dx=0.03, **kw):
    from sph_gym.presets import PRESETS
    from solver import validation
    from _controls import wall_alpha_floor
    sch = dict(PRESETS["fast"]["scheme"], **(scheme or {}))
    with wall_alpha_floor(wall_alpha_min):
        return validation.irregular_generation(dx=dx, scheme=sch, **kw)


def run_regular(period=0.87, height=0.01, duration=60.0, window=8.0):
    """A regular wave at the peak band's centre in irregular_generation's tank (gauge at 3 d,
    the absorbing zone one peak wavelength long): H / H_target at 1 d and 3 d per window."""
    from sph_gym.presets import PRESETS
    from solver import scenes, theory, validation
    from solver.diagnostics import GaugeArray, harmonic_amplitudes
    d = 0.3
    lam_p = theory.wavelength(1.0, d)
    sc = scenes.wave_machine(dim=2, dx=d / 10, depth=d, length=3 * d + 2 * lam_p,
                             absorber_length=lam_p, probes=(), scheme=PRESETS["fast"]["scheme"],
                             motion="sine", period=period, height=height)
    sim, t0, n0 = validation._start(sc)
    g = GaugeArray([d, 3 * d])
    t, eta = validation._record(sim, g, duration, period / 40)
    starts = np.arange(4.0, duration - window + 1e-9, window)
    H = np.array([2 * np.abs(harmonic_amplitudes(t[(t >= w) & (t <= w + window)],
                                                 eta[(t >= w) & (t <= w + window)], period, 1)[0])
                  for w in starts])
    return {"windows": starts, "ratio": H / height, "wall_s": time.perf_counter() - t0}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    p.add_argument("--name", default="irregular_split")
    a = p.parse_args(argv)
    from solver.validation import IRREGULAR_BANDS
    bands = " | ".join(f"{lo:g}-{hi:g}" for lo, hi in zip(IRREGULAR_BANDS[:-1], IRREGULAR_BANDS[1:]))
    out = os.path.join(HERE, "results", f"{a.name}.md")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        f.write(f"`python benchmarks/irregular_split.py --cases {' '.join(a.cases)}"
                f"{'' if a.name == 'irregular_split' else ' --name ' + a.name}`\n\n"
                f"Energy over the target's by band (units of fp); Hm0 error against Hs.\n\n"
                f"| case | settings | Hm0 error | {bands} | wall s |\n"
                f"|---|---|---|{'---|' * (len(IRREGULAR_BANDS) - 1)}---|\n")
    regular = None
    for name in a.cases:
        if CASES[name] is None:
            regular = run_regular()
            continue
        r = run_irregular(**CASES[name])
        row = (f"| {name} | {json.dumps(CASES[name])} | {r['hm0_error']:+.1%} | "
               + " | ".join(f"{q:.3f}" for q in r["band_ratios"]) + f" | {r['wall_s']:.0f} |")
        print(row, flush=True)
        with open(out, "a") as f:
            f.write(row + "\n")
    if regular is not None:
        lines = ["", "Regular wave T 0.87 s, H 0.01 m, same tank: H / H_target per 8 s window "
                 f"({regular['wall_s']:.0f} wall s)", "", "| window (s) | 1 d | 3 d |", "|---|---|---|"]
        lines += [f"| {w:.0f}-{w + 8:.0f} | {q[0]:.3f} | {q[1]:.3f} |"
                  for w, q in zip(regular["windows"], regular["ratio"])]
        lines.append(f"| mean | {regular['ratio'][:, 0].mean():.3f} | {regular['ratio'][:, 1].mean():.3f} |")
        print("\n".join(lines), flush=True)
        with open(out, "a") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
