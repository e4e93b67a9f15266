"""Paired returns from ``agents.evaluate``'s evaluation.csv: each policy against a baseline on
the same seeds -- mean return, the paired gain with its t 95 % interval (also as a fraction
of the baseline's mean return) and the seeds above the baseline.

    python benchmarks/paired_returns.py EVALUATION.csv [...] [--baseline tuned_biesel]
        [--metric return | steady_state_score]

``--metric steady_state_score`` pairs WaveMachine's steady-state score (the mean reward once
the wave has arrived, a column of ``agents.evaluate``'s CSV since session 30) instead of the
return.
"""
import argparse
import csv
import math

import numpy as np


def paired(path, baseline, metric="return"):
    from scipy import stats
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if rows and metric not in rows[0]:
        raise SystemExit(f"{path} has no column {metric!r} (it has {sorted(rows[0])})")
    R = {}
    for r in rows:
        if r[metric] == "":
            raise SystemExit(f"{path}: {r['policy']} seed {r['seed']} has no {metric} "
                             "(the episode ended before the steady state)")
        R.setdefault(r["policy"], {})[int(r["seed"])] = float(r[metric])
    if baseline not in R:
        raise SystemExit(f"{path} has no policy {baseline!r} (it has {sorted(R)})")
    nd = 3 if metric == "return" else 4          # a steady-state score is a mean step reward
    seeds = sorted(R[baseline])
    t = np.array([R[baseline][s] for s in seeds])
    print(f"\n{path} ({len(seeds)} seeds {seeds[0]}-{seeds[-1]}; baseline {baseline} {t.mean():.{nd}f})")
    print(f"| policy | {metric} | gain over {baseline} (paired, ± 95 %) | seeds above |")
    print("|---|---|---|---|")
    for name, byseed in R.items():
        if name == baseline:
            continue
        a = np.array([byseed[s] for s in seeds])
        d = a - t
        # one seed has no interval
        h = (f"{stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d)):.{nd}f}"
             if len(d) > 1 else "n/a")
        print(f"| {name} | {a.mean():.{nd}f} | {d.mean():+.{nd}f} ± {h} "
              f"({100 * d.mean() / abs(t.mean()):+.1f} %) | {int(np.sum(d > 0))} of {len(d)} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+")
    p.add_argument("--baseline", default="tuned_biesel")
    p.add_argument("--metric", default="return", choices=("return", "steady_state_score"))
    a = p.parse_args(argv)
    for path in a.csv:
        paired(path, a.baseline, a.metric)


if __name__ == "__main__":
    main()
