"""How far each task's returns at d/10 are from d/30's: a convergence table read from the
result CSVs of earlier runs (no simulation), on the seeds every resolution shares.

    python benchmarks/returns_convergence.py [--seeds 1000 1009] [--row LABEL POLICY GLOB10 GLOB20 GLOB30 ...]

Without ``--row`` it prints the rows of docs/results.md's "Issue 12's last rows" (session 30)
of "New versions that see the first rate" (session 31: StrokeLimitedAbsorb-v1 and
WaveAbsorb-v2) and of "The wave energy reward" (session 32: StrokeLimitedAbsorb-v2 and
WaveAbsorb-v3).
Each GLOB is a file pattern (halves of a run in several files are joined by seed; "-" for a
resolution not run). Three CSV layouts are read: ``agents.evaluate``'s (policy, seed,
return), ``benchmarks/stroke_limited.py``'s (seed, one column per policy) and
``benchmarks/reflect_absorb.py``'s (d_over_dx, seed, policy, return, ...). For each row: the
mean return at each resolution with its t 95 % interval, each coarser one's paired
difference from the finest (mean ± t 95 % over the shared seeds, and as a fraction of the
finest's mean).
"""
import argparse
import csv
import glob
import math
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
R = "benchmarks/results/"
SL = R + "stroke_limited_distill_session30"
SL31, WA31 = R + "stroke_limited_distill_session31", R + "wave_absorb_v2_session31"
WE32 = R + "wave_energy_session32"
# each task's CSV pattern per resolution (d/10, d/20, d/30) and the policies read from them:
# the baselines (and agents) of issue 12's tasks, seeds 1000-1009
SOURCES = [
    ("WaveMachine-v0", ("tuned_biesel", "biesel_sine", "zero", "ppo"),
     (R + "ppo_wm_tuned_session28_d10/evaluation.csv", R + "ppo_wm_tuned_session28_d20/evaluation.csv",
      R + "ppo_wm_tuned_session30_d30/evaluation.csv")),
    ("StrokeLimitedAbsorb-v0", ("tuned_absorber", "distill_StrokeLimitedAbsorb-v0_session13"),
     (SL + "/d10_seeds_*/stroke_limited_sph_10.csv", R + "stroke_limited_c07_d20/seeds_*/stroke_limited_sph_20.csv",
      SL + "/d30_seeds_*/stroke_limited_sph_30.csv")),
    ("StrokeLimitedAbsorb-v0", ("distill_s30",),
     (SL + "_new/stroke_limited_sph_10_seeds_1000-1029.csv", SL + "_new/stroke_limited_sph_20_seeds_1000-1009.csv",
      SL + "_new/stroke_limited_sph_30_seeds_1000-1009.csv")),
    ("WaveAbsorb-v1", ("tuned_absorber",),
     tuple(R + f"wave_absorb_v1_session28{sfx}/stroke_limited_sph_{k}.csv"
           for sfx, k in (("", 10), ("_d20", 20), ("_d30", 30)))),
    ("StrokeLimitedAbsorb-v1", ("mpc", "distill_s31"),
     (SL31 + "/d10/stroke_limited_sph_10.csv", SL31 + "/stroke_limited_sph_20_seeds_1000-1029.csv",
      SL31 + "/stroke_limited_sph_30_seeds_1000-1029.csv")),
    ("WaveAbsorb-v2", ("mpc", "distill_wa_s31"),
     (WA31 + "/d10/stroke_limited_sph_10.csv", WA31 + "/d20_seeds_*/stroke_limited_sph_20.csv",
      WA31 + "/d30_seeds_*/stroke_limited_sph_30.csv")),
    ("StrokeLimitedAbsorb-v2", ("tuned_absorber", "mpc", "distill_sl_s32"),
     (WE32 + "/sl_d10/stroke_limited_sph_10.csv", WE32 + "/sl_d20_seeds_*/stroke_limited_sph_20.csv",
      WE32 + "/sl_d30_seeds_*/stroke_limited_sph_30.csv")),
    ("WaveAbsorb-v3", ("tuned_absorber", "mpc", "distill_wa_s32"),
     (WE32 + "/wa_d10/stroke_limited_sph_10.csv", WE32 + "/wa_d20_seeds_*/stroke_limited_sph_20.csv",
      WE32 + "/wa_d30_seeds_*/stroke_limited_sph_30.csv")),
    ("ReflectAbsorb-v0", ("tuned_absorber", "ppo_reflect"),
     tuple(R + f"reflect_absorb_session29/reflect_absorb_d{k}.csv" for k in (10, 20, 30))),
]
# (label, policy, d/10, d/20, d/30) rows
DEFAULT_ROWS = [(label, policy, *patterns) for label, policies, patterns in SOURCES for policy in policies]
RESOLUTIONS = (10, 20, 30)


def read_returns(pattern, policy):
    """{seed: return} of ``policy`` over the files matching ``pattern`` (relative to the
    repository root unless absolute), in any of the three layouts."""
    paths = sorted(glob.glob(pattern if os.path.isabs(pattern) else os.path.join(ROOT, pattern)))
    if not paths:
        raise SystemExit(f"no file matches {pattern!r}")
    out = {}
    for path in paths:
        with open(path) as f:
            rows = list(csv.DictReader(f))
        if not rows:
            continue
        if "policy" in rows[0] and "return" in rows[0]:
            found = {int(r["seed"]): float(r["return"]) for r in rows if r["policy"] == policy}
        elif policy in rows[0]:
            found = {int(r["seed"]): float(r[policy]) for r in rows if r[policy] != ""}
        else:
            found = {}
        if not found:
            names = sorted({r["policy"] for r in rows}) if "policy" in rows[0] else sorted(rows[0])
            raise SystemExit(f"{path} has no policy {policy!r} (it has {names})")
        out.update(found)
    return out


def t_half(x):
    from scipy import stats
    x = np.asarray(x, float)
    return float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))


def row_table(label, policy, patterns, seeds):
    by_res = {}
    for res, pat in zip(RESOLUTIONS, patterns):
        if pat in ("-", ""):
            continue
        got = read_returns(pat, policy)
        missing = [s for s in seeds if s not in got]
        if missing:
            raise SystemExit(f"{pat}: {policy} lacks seeds {missing}")
        by_res[res] = np.array([got[s] for s in seeds])
    finest = max(by_res)
    ref = by_res[finest]
    cells = []
    for res in RESOLUTIONS:
        if res not in by_res:
            cells.append("")
            continue
        x = by_res[res]
        cell = f"{x.mean():.2f} ± {t_half(x):.2f}"
        if res != finest:
            d = x - ref
            cell += f"; {d.mean():+.2f} ± {t_half(d):.2f} ({100 * d.mean() / abs(ref.mean()):+.1f} %)"
        cells.append(cell)
    return f"| {label} | {policy} | " + " | ".join(cells) + " |"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", nargs=2, type=int, default=(1000, 1009), metavar=("FIRST", "LAST"),
                   help="the seeds every resolution shares, inclusive")
    p.add_argument("--row", nargs=5, action="append", metavar=("LABEL", "POLICY", "GLOB10", "GLOB20", "GLOB30"),
                   help="a row: task label, policy name, then a CSV pattern per resolution ('-': not run)")
    a = p.parse_args(argv)
    if a.seeds[1] < a.seeds[0] + 1:
        raise SystemExit(f"--seeds: LAST must be above FIRST (got {a.seeds[0]} {a.seeds[1]}): "
                         "an interval needs two seeds or more")
    seeds = list(range(a.seeds[0], a.seeds[1] + 1))
    rows = [tuple(r) for r in a.row] if a.row else DEFAULT_ROWS
    print(f"seeds {seeds[0]}-{seeds[-1]}; return mean ± t 95 %; coarser: paired difference from "
          "the finest (± t 95 %, and as a fraction of its mean)\n")
    print("| task | policy | d/10 | d/20 | d/30 |")
    print("|---|---|---|---|---|")
    for label, policy, *patterns in rows:
        print(row_table(label, policy, patterns, seeds))


if __name__ == "__main__":
    main()
