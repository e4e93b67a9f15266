"""Irregular seas against their target at a gauge three depths out: which seas a resolution
carries (issue 14's Hm0 row; docs/results.md, "Which irregular seas a resolution carries").

    python benchmarks/irregular_seas.py [--d-over-dx 10 20] [--tp 1.0 1.5] [--presets waves fast]
                                        [--paddles piston] [--hs 0.04] [--periods 100] [--plots]
                                        [--seeds 0 1 2 ...] [--gauge-lp 1 2] [--name NAME]

Runs ``solver.validation.irregular_generation`` (JONSWAP, gamma 3.3, components over 0.5-3 fp,
d = 0.3 m, gauge at 3 d or ``--gauge-lp`` peak wavelengths out, ``--periods`` peak periods) for every sea (peak period ``--tp``),
preset, paddle and resolution; the fast preset only at d/10 (its resolution). Prints and
writes benchmarks/results/{name}.md: Hm0 and Tp against the target (Hs and Tp, and the target
sea's own record at the gauge through the same estimate), the spectrum's shape,
the energy by band against the target sea's, and for each sea the frequency up to which its
components satisfy k H <= 0.5 (H = 3 dx, the kernel's radius: the short regular waves of
``benchmarks/wave_decay.py --only "short waves"`` arrive whole up to about there, and lose
height at generation beyond it). ``--plots`` draws docs/wavegen_irregular_seas.png, each
sea's spectrum at the finest resolution run. ``--seeds``: each case for each phase seed, with
the mean Hm0 and Tp errors and their 95 % intervals. ``--record-only``: no SPH, each seed's
target record at the gauge against Hs and Tp (``record_target``). Wall seconds on
NUMBA_NUM_THREADS threads.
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


def record_target(tp, seed, hs, periods, depth=DEPTH, gauge_depths=3.0):
    """(Hm0 / Hs, Tp / tp) of the target sea's own record at the gauge -- the linear signal of
    ``validation.irregular_generation``'s scene over its window (from the components' arrival
    to ``periods`` peak periods later, sampled at 8 f_max), through the same Welch estimate --
    without running SPH: how far one realisation's 100 Tp record reads from Hs and Tp."""
    from solver import scenes
    from solver.diagnostics import spectral_stats, spectrum
    lam_p = theory.wavelength(tp, depth)
    xg = gauge_depths * depth
    sc = scenes.wave_machine(dim=2, dx=depth / 10, depth=depth, length=xg + 2 * lam_p,
                             paddle="piston", motion="jonswap", hs=hs, tp=tp, n_components=200,
                             seed=seed, absorber_length=lam_p, probes=(), gamma=3.3)
    sig = sc.meta["signal"]
    t_on, dt = validation.irregular_window(sig, xg, tp, depth)
    t = np.arange(0.0, t_on + periods * tp + dt, dt)
    t = t[(t >= t_on - 1e-9) & (t <= t_on + periods * tp + 1e-9)]
    st = spectral_stats(*spectrum(t, sig.eta(xg, t)))
    return st["hm0"] / hs, st["tp_weighted"] / tp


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
    p.add_argument("--gauge-lp", type=float, nargs="+", default=None,
                   help="gauge distances from the paddle in peak wavelengths (default: 3 depths)")
    p.add_argument("--seeds", type=int, nargs="+", default=None,
                   help="phase seeds: run each case for each and add the mean with its 95 %% "
                        "interval (Student t) per case (default: seed 0 alone)")
    p.add_argument("--record-only", action="store_true",
                   help="no SPH: each seed's target record at the gauge against Hs and Tp")
    p.add_argument("--name", default="irregular_seas", help="output file stem")
    a = p.parse_args(argv)
    if a.record_only:
        for tp in a.tp:
            for seed in (a.seeds or [0]):
                h, q = record_target(tp, seed, a.hs, a.periods)
                print(f"Tp {tp} s seed {seed}: the target's record at 3 d reads Hm0 {h - 1:+.2%} "
                      f"of Hs, Tp {q - 1:+.2%}", flush=True)
        return
    seeds = a.seeds or [0]
    gauges = a.gauge_lp or [None]
    if len(seeds) > 1 and len(gauges) > 1:
        p.error("--seeds with several --gauge-lp: the seed summary is per case, run one gauge "
                "at a time")
    rows, spectra = [], {}
    t_all = time.perf_counter()
    for tp in a.tp:
        for preset in a.presets:
            for paddle in a.paddles:
                for n, seed, glp in itertools.product(a.d_over_dx, seeds, gauges):
                    if preset == "fast" and n != 10:
                        continue
                    dx = DEPTH / n
                    gd = 3.0 if glp is None else glp * theory.wavelength(tp, DEPTH) / DEPTH
                    t0 = time.perf_counter()
                    r = validation.irregular_generation(
                        hs=a.hs, tp=tp, paddle=paddle, dx=dx, scheme=PRESETS[preset]["scheme"],
                        n_peak_periods=a.periods, seed=seed, gauge_depths=gd)
                    r["gauge_lp"] = gd * DEPTH / theory.wavelength(tp, DEPTH)
                    wall = time.perf_counter() - t0
                    fc = carried_frequency(dx)
                    row = (tp, preset, paddle, n, r, fc, wall, seed)
                    rows.append(row)
                    spectra[(tp, preset, paddle)] = (n, r)
                    print(f"Tp {tp} s {preset} {paddle} d/{n} seed {seed} gauge {r['gauge_lp']:.2f} Lp: "
                          f"Hm0 {r['hm0_error']:+.2%}, "
                          f"Tp {r['tp_error']:+.2%} (against the target's record at the gauge "
                          f"{r['hm0_gauge_error']:+.2%}, {r['tp_gauge_error']:+.2%}), "
                          f"shape {r['shape_error']:.3f}, bands "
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
             f"{' --gauge-lp ' + ' '.join(f'{g:g}' for g in gauges) if a.gauge_lp else ''}"
             f"{'' if a.name == 'irregular_seas' else ' --name ' + a.name}` "
             f"({time.perf_counter() - t_all:.0f} s, NUMBA_NUM_THREADS="
             f"{os.environ.get('NUMBA_NUM_THREADS', 'all')}). JONSWAP gamma 3.3, Hs {a.hs:g} m, "
             f"components over 0.5-3 fp, d = {DEPTH} m, gauge at 3 d unless the column says "
             f"otherwise, {a.periods} Tp; the target is Hs and Tp (within 5 % asked).", "",
             f"| Tp (s) | kp d | preset | paddle | d/dx | seed | gauge (Lp) | Hm0 error | Tp error "
             f"| Hm0 / Tp against the target's record at the gauge | shape (L1, 0.7-1.6 fp) "
             f"| energy / target's by band, fp {bands} | k H <= {KH_CARRIED} up to (fp) | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for tp, preset, paddle, n, r, fc, wall, seed in rows:
        kpd = theory.wavenumber(tp, DEPTH) * DEPTH
        lines.append(f"| {tp:g} | {kpd:.2f} | {preset} | {paddle} | {n} | {seed} | "
                     f"{r['gauge_lp']:.2f} | {r['hm0_error']:+.2%} | "
                     f"{r['tp_error']:+.2%} | {r['hm0_gauge_error']:+.2%} / "
                     f"{r['tp_gauge_error']:+.2%} | {r['shape_error']:.3f} | "
                     + " / ".join(f"{q:.2f}" for q in r["band_ratios"])
                     + f" | {fc * tp:.2f} | {wall:.0f} |")
    if len(seeds) > 1:
        from scipy import stats
        lines += ["", f"Over the seeds ({len(seeds)}): mean and 95 % interval (Student t), the "
                  "range and how many within 5 %; against Hs / Tp and against the target's record "
                  "at the gauge (the same realisation through the same estimate).", "",
                  "| Tp (s) | preset | paddle | d/dx | Hm0 vs Hs | range | within 5 % | Hm0 vs "
                  "the gauge's target | range | within 5 % | Tp vs Tp | Tp vs the gauge's target |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        cases = sorted({r[:4] for r in rows}, key=lambda c: (c[0], c[1], c[2], c[3]))

        def ci(v):
            return stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))
        for case in cases:
            col = {k: np.array([r[4][k] for r in rows if r[:4] == case])
                   for k in ("hm0_error", "hm0_gauge_error", "tp_error", "tp_gauge_error")}
            e, g = col["hm0_error"], col["hm0_gauge_error"]
            line = (f"| {case[0]:g} | {case[1]} | {case[2]} | {case[3]} | {e.mean():+.2%} "
                    f"+- {ci(e):.2%} | {e.min():+.2%} ... {e.max():+.2%} | "
                    f"{np.sum(np.abs(e) < 0.05)}/{len(e)} | {g.mean():+.2%} +- {ci(g):.2%} | "
                    f"{g.min():+.2%} ... {g.max():+.2%} | {np.sum(np.abs(g) < 0.05)}/{len(g)} | "
                    f"{col['tp_error'].mean():+.2%} +- {ci(col['tp_error']):.2%} | "
                    f"{col['tp_gauge_error'].mean():+.2%} +- {ci(col['tp_gauge_error']):.2%} |")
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
