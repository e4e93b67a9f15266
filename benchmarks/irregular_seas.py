"""Irregular seas against their target at a gauge three depths out: which seas a resolution
carries (issue 14's Hm0 row; docs/results.md, "Which irregular seas a resolution carries").

    python benchmarks/irregular_seas.py [--d-over-dx 10 20] [--tp 1.0 1.5] [--presets waves fast]
                                        [--paddles piston] [--hs 0.04] [--periods 100] [--plots]
                                        [--seeds 0 1 2 ...] [--name NAME]

Runs ``solver.validation.irregular_generation`` (JONSWAP, gamma 3.3, components over 0.5-3 fp,
d = 0.3 m, gauge at 3 d, ``--periods`` peak periods) for every sea (peak period ``--tp``),
preset, paddle and resolution; the fast preset only at d/10 (its resolution). Prints and
writes benchmarks/results/{name}.md: Hm0 and Tp against the target, the spectrum's shape,
the energy by band against the target sea's, and for each sea the frequency up to which its
components satisfy k H <= 0.5 (H = 3 dx, the kernel's radius: the short regular waves of
``benchmarks/wave_decay.py --only "short waves"`` arrive whole up to about there, and lose
height at generation beyond it). ``--plots`` draws docs/wavegen_irregular_seas.png, each
sea's spectrum at the finest resolution run. ``--seeds``: each case for each phase seed, with
the mean Hm0 and Tp errors and their 95 % intervals. Wall seconds on NUMBA_NUM_THREADS threads.
"""
import argparse
import itertools
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from solver import theory, validation  # noqa: E402
from sph_gym.presets import PRESETS  # noqa: E402

HERE = os.path.dirname(__file__)
DOCS = os.path.join(HERE, "..", "docs")
DEPTH = 0.3
KH_CARRIED = 0.5        # k H below which a short regular wave arrived whole (wave_decay's rows)


def carried_frequency(dx, depth=DEPTH, kh=KH_CARRIED):
    """The frequency (Hz) at which k H = kh for H = 3 dx."""
    k = kh / (3.0 * dx)
    return 1.0 / theory.period_from_k(k, depth)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--d-over-dx", type=int, nargs="+", default=[10, 20])
    p.add_argument("--tp", type=float, nargs="+", default=[1.0, 1.5], help="peak periods (s)")
    p.add_argument("--hs", type=float, default=0.04, help="significant wave height (m)")
    p.add_argument("--presets", nargs="+", default=["waves", "fast"])
    p.add_argument("--paddles", nargs="+", default=["piston"])
    p.add_argument("--periods", type=int, default=100, help="peak periods of the record")
    p.add_argument("--plots", action="store_true")
    p.add_argument("--seeds", type=int, nargs="+", default=None,
                   help="phase seeds: run each case for each and add the mean with its 95 %% "
                        "interval (Student t) per case (default: seed 0 alone)")
    p.add_argument("--name", default="irregular_seas", help="output file stem")
    a = p.parse_args(argv)
    seeds = a.seeds or [0]
    rows, spectra = [], {}
    t_all = time.perf_counter()
    for tp in a.tp:
        for preset in a.presets:
            for paddle in a.paddles:
                for n, seed in itertools.product(a.d_over_dx, seeds):
                    if preset == "fast" and n != 10:
                        continue
                    dx = DEPTH / n
                    t0 = time.perf_counter()
                    r = validation.irregular_generation(
                        hs=a.hs, tp=tp, paddle=paddle, dx=dx, scheme=PRESETS[preset]["scheme"],
                        n_peak_periods=a.periods, seed=seed)
                    wall = time.perf_counter() - t0
                    fc = carried_frequency(dx)
                    row = (tp, preset, paddle, n, r, fc, wall, seed)
                    rows.append(row)
                    spectra[(tp, preset, paddle)] = (n, r)
                    print(f"Tp {tp} s {preset} {paddle} d/{n} seed {seed}: Hm0 {r['hm0_error']:+.2%}, "
                          f"Tp {r['tp_error']:+.2%}, shape {r['shape_error']:.3f}, bands "
                          + " / ".join(f"{q:.2f}" for q in r["band_ratios"])
                          + f" (k H <= {KH_CARRIED} up to {fc * tp:.2f} fp; {wall:.0f} s)",
                          flush=True)
    if not rows:
        return
    edges = rows[0][4]["band_edges"]
    bands = " / ".join(f"{lo:g}-{hi:g}" for lo, hi in zip(edges[:-1], edges[1:]))
    lines = [f"Command: `python benchmarks/irregular_seas.py --d-over-dx "
             f"{' '.join(map(str, a.d_over_dx))} --tp {' '.join(f'{t:g}' for t in a.tp)} "
             f"--presets {' '.join(a.presets)} --paddles {' '.join(a.paddles)} --hs {a.hs:g} "
             f"--periods {a.periods}{' --plots' if a.plots else ''}"
             f"{' --seeds ' + ' '.join(map(str, seeds)) if a.seeds else ''}"
             f"{'' if a.name == 'irregular_seas' else ' --name ' + a.name}` "
             f"({time.perf_counter() - t_all:.0f} s, NUMBA_NUM_THREADS="
             f"{os.environ.get('NUMBA_NUM_THREADS', 'all')}). JONSWAP gamma 3.3, Hs {a.hs:g} m, "
             f"components over 0.5-3 fp, d = {DEPTH} m, gauge at 3 d, {a.periods} Tp; the target "
             f"is Hs and Tp (within 5 % asked).", "",
             f"| Tp (s) | kp d | preset | paddle | d/dx | seed | Hm0 error | Tp error | shape (L1, 0.7-1.6 fp) "
             f"| energy / target's by band, fp {bands} | k H <= {KH_CARRIED} up to (fp) | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for tp, preset, paddle, n, r, fc, wall, seed in rows:
        kpd = theory.wavenumber(tp, DEPTH) * DEPTH
        lines.append(f"| {tp:g} | {kpd:.2f} | {preset} | {paddle} | {n} | {seed} | {r['hm0_error']:+.2%} | "
                     f"{r['tp_error']:+.2%} | {r['shape_error']:.3f} | "
                     + " / ".join(f"{q:.2f}" for q in r["band_ratios"])
                     + f" | {fc * tp:.2f} | {wall:.0f} |")
    if len(seeds) > 1:
        from scipy import stats
        lines += ["", f"Over the seeds ({len(seeds)}): mean and 95 % interval (Student t), and the "
                  "range.", "", "| Tp (s) | preset | paddle | d/dx | Hm0 error | range | Tp error |",
                  "|---|---|---|---|---|---|---|"]
        cases = sorted({r[:4] for r in rows}, key=lambda c: (c[0], c[1], c[2], c[3]))
        for case in cases:
            e = np.array([r[4]["hm0_error"] for r in rows if r[:4] == case])
            q = np.array([r[4]["tp_error"] for r in rows if r[:4] == case])

            def ci(v):
                return stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))
            line = (f"| {case[0]:g} | {case[1]} | {case[2]} | {case[3]} | {e.mean():+.2%} "
                    f"+- {ci(e):.2%} | {e.min():+.2%} ... {e.max():+.2%} | {q.mean():+.2%} "
                    f"+- {ci(q):.2%} |")
            lines.append(line)
            print(line, flush=True)
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", f"{a.name}.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    if a.plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        seas = sorted({(tp, preset, paddle) for tp, preset, paddle, *_ in rows})
        fig, axes = plt.subplots(1, len(a.tp), figsize=(5 * len(a.tp), 3.6), squeeze=False)
        for ax, tp in zip(axes[0], a.tp):
            for key in seas:
                if key[0] != tp:
                    continue
                n, r = spectra[key]
                f, m = r["f"], (r["f"] > 0.2 / tp) & (r["f"] < 3.2 / tp)
                ax.plot(f[m], r["S"][m] * 1e4, lw=1,
                        label=f"SPH, {key[1]} {key[2]} d/{n} (Hm0 {r['hm0_error']:+.1%})")
            n, r = spectra[next(k for k in seas if k[0] == tp)]
            m = (r["f"] > 0.2 / tp) & (r["f"] < 3.2 / tp)
            ax.plot(r["f"][m], r["S_target"][m] * 1e4, "k", lw=1.5,
                    label="target sea at 3 d, same Welch estimate")
            ax.axvline(carried_frequency(DEPTH / max(a.d_over_dx)), color="0.6", ls=":",
                       label=f"k H = {KH_CARRIED} at d/{max(a.d_over_dx)}")
            ax.set_xlabel("f (Hz)")
            ax.set_ylabel("S (cm^2/Hz)")
            ax.set_title(f"JONSWAP Hs {a.hs * 100:g} cm, Tp {tp:g} s (kp d "
                         f"{theory.wavenumber(tp, DEPTH) * DEPTH:.2f})", fontsize=9)
            ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(DOCS, "wavegen_irregular_seas.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
