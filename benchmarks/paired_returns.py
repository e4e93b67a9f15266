"""Paired returns from ``agents.evaluate``'s evaluation.csv: each policy against a baseline on
the same seeds -- mean return, the paired gain with its t 95 % interval (also as a fraction
of the baseline's mean return) and the seeds above the baseline.

    python benchmarks/paired_returns.py EVALUATION.csv [...] [--baseline tuned_biesel]
"""
import argparse
import csv
import math

import numpy as np


def paired(path, baseline):
    from scipy import stats
    with open(path) as f:
        rows = list(csv.DictReader(f))
    R = {}
    for r in rows:
        R.setdefault(r["policy"], {})[int(r["seed"])] = float(r["return"])
    if baseline not in R:
        raise SystemExit(f"{path} has no policy {baseline!r} (it has {sorted(R)})")
    seeds = sorted(R[baseline])
    t = np.array([R[baseline][s] for s in seeds])
    print(f"\n{path} ({len(seeds)} seeds {seeds[0]}-{seeds[-1]}; baseline {baseline} {t.mean():.3f})")
    print(f"| policy | return | gain over {baseline} (paired, ± 95 %) | seeds above |")
    print("|---|---|---|---|")
    for name, byseed in R.items():
        if name == baseline:
            continue
        a = np.array([byseed[s] for s in seeds])
        d = a - t
        h = stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d))
        print(f"| {name} | {a.mean():.3f} | {d.mean():+.3f} ± {h:.3f} "
              f"({100 * d.mean() / abs(t.mean()):+.1f} %) | {int(np.sum(d > 0))} of {len(d)} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+")
    p.add_argument("--baseline", default="tuned_biesel")
    a = p.parse_args(argv)
    for path in a.csv:
        paired(path, a.baseline)


if __name__ == "__main__":
    main()
