"""The scripted baselines' returns on held-out seeds: per environment, preset and resolution,
mean and 95 % confidence interval over the episodes, and the paired change between two
settings on the same seeds (the same disturbances / targets).

    python benchmarks/baseline_returns.py [--episodes 30] [--seed 1000]
        [--env sph_gym/WaveAbsorb-v0 ...] [--compare fast old-fast] [--d-over-dx 10 20 30]
        [--out benchmarks/results]

``--preset P`` picks the preset of a ``--d-over-dx`` table (default fast; ``old-fast`` too),
``--scheme JSON`` overrides its scheme settings (e.g. '{"alpha": 0.05}').
``--compare A B`` runs each baseline (``agents.registry.ENV_BASELINES``) at presets A and B
(``old-fast`` is the fast preset before the low-dissipation one: alpha = 0.05, delta = 0.1) and
prints the paired difference B - A with its 95 % interval. ``--d-over-dx`` instead runs the
fast preset's scheme at several resolutions (a convergence table: how far each return is from
its value at the finest). Writes baseline_returns.md (appends a section) and a CSV per run.
Episodes are deterministic for a seed, so a rerun reproduces every figure.
"""
import argparse
import csv
import math
import os
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OLD_FAST = {"dx_over_depth": 1 / 10, "scheme": {"c0_factor": 5.0, "cfl": 0.4, "alpha": 0.05}}


def t95(n):
    """Two-sided 95 % Student t quantile for n - 1 degrees of freedom (n >= 2)."""
    table = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
             9: 2.262, 10: 2.228, 15: 2.131, 20: 2.086, 25: 2.060, 29: 2.045, 30: 2.042,
             40: 2.021, 60: 2.000}
    dof = n - 1
    if dof in table:
        return table[dof]
    keys = sorted(table)
    for a, b in zip(keys, keys[1:]):
        if a < dof < b:
            return table[a] + (table[b] - table[a]) * (dof - a) / (b - a)
    return 1.96


def ci(x):
    x = np.asarray(x, float)
    if len(x) < 2:
        return float(x.mean()), float("nan")
    return float(x.mean()), t95(len(x)) * float(x.std(ddof=1)) / math.sqrt(len(x))


def make_env(env_id, preset=None, dx_over_depth=None, scheme=None):
    """``env_id`` on one thread at ``preset`` (``old-fast`` too), its scheme settings
    overridden by ``scheme``, at dx = 0.3 m / ``dx_over_depth``."""
    import gymnasium as gym

    import sph_gym  # noqa: F401  (registers the environments)
    from sph_gym import presets
    kw = {}
    if preset == "old-fast":
        presets.PRESETS["old-fast"] = OLD_FAST      # a reference, not a user preset
        kw["preset"] = "old-fast"
    elif preset is not None:
        kw["preset"] = preset
    if scheme:
        base = presets.PRESETS[kw.get("preset", "fast")]
        presets.PRESETS["custom"] = {"dx_over_depth": base["dx_over_depth"],
                                     "scheme": dict(base["scheme"], **scheme)}
        kw["preset"] = "custom"
    if dx_over_depth is not None:
        kw["dx"] = 0.3 / dx_over_depth
    return gym.make(env_id, threads=1, **kw)


def returns(env_id, baseline, seeds, preset=None, dx_over_depth=None, scheme=None):
    from agents.baselines import make_baseline, rollout
    env = make_env(env_id, preset, dx_over_depth, scheme)
    pol = make_baseline(baseline, env.unwrapped)
    out = [rollout(env, pol, seed=s)[0] for s in seeds]
    env.close()
    return out


def main(argv=None):
    from agents.registry import ENV_BASELINES
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=30)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--env", nargs="*", default=list(ENV_BASELINES))
    p.add_argument("--compare", nargs=2, default=None, metavar=("A", "B"))
    p.add_argument("--d-over-dx", nargs="*", type=float, default=None)
    p.add_argument("--preset", default=None, help="preset of a --d-over-dx table")
    p.add_argument("--scheme", default=None, help="scheme settings over the preset's (JSON)")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    if (a.compare is None) == (a.d_over_dx is None):
        p.error("give exactly one of --compare A B or --d-over-dx ...")
    if a.preset is not None and a.compare:
        p.error("--preset goes with --d-over-dx (--compare names its two presets)")
    import json
    scheme = json.loads(a.scheme) if a.scheme else None
    seeds = list(range(a.seed, a.seed + a.episodes))
    os.makedirs(a.out, exist_ok=True)
    lines = []
    t_all = time.perf_counter()
    settings = ([("preset", s) for s in a.compare] if a.compare else
                [("d/dx", d) for d in a.d_over_dx])
    rows = []
    for env_id in a.env:
        for base in ENV_BASELINES[env_id]:
            res = {}
            for kind, val in settings:
                t0 = time.perf_counter()
                r = (returns(env_id, base, seeds, preset=val, scheme=scheme) if kind == "preset"
                     else returns(env_id, base, seeds, preset=a.preset, dx_over_depth=val,
                                  scheme=scheme))
                res[val] = np.array(r)
                m, h = ci(r)
                print(f"{env_id} {base} {kind}={val}: {m:.2f} +- {h:.2f} (95 %, {len(r)} "
                      f"episodes, {time.perf_counter() - t0:.0f} s)", flush=True)
                rows += [{"env": env_id, "baseline": base, kind: val, "seed": s, "return": x}
                         for s, x in zip(seeds, r)]
            vals = [v for _, v in settings]
            if a.compare:
                A, B = vals
                dm, dh = ci(res[B] - res[A])
                better = int(np.sum(res[B] > res[A]))
                lines.append(f"| {env_id} | {base} | {ci(res[A])[0]:.2f} ± {ci(res[A])[1]:.2f} | "
                             f"{ci(res[B])[0]:.2f} ± {ci(res[B])[1]:.2f} | {dm:+.2f} ± {dh:.2f} "
                             f"({100 * dm / abs(ci(res[A])[0]):+.1f} %; higher in {better} of "
                             f"{len(seeds)}) |")
            else:
                fine = res[vals[-1]]
                cells = []
                for v in vals:
                    m, h = ci(res[v])
                    rel = 100 * (m - fine.mean()) / abs(fine.mean())
                    cells.append(f"{m:.2f} ± {h:.2f} ({rel:+.1f} %)")
                lines.append(f"| {env_id} | {base} | " + " | ".join(cells) + " |")
    tag = ("compare_" + "_vs_".join(a.compare)) if a.compare else f"convergence_{a.preset or 'fast'}"
    if scheme:
        tag += "_" + "_".join(f"{k}{v}" for k, v in sorted(scheme.items()))
    with open(os.path.join(a.out, f"baseline_returns_{tag}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "baseline_returns.md"), "a") as f:
        cmd = "python benchmarks/baseline_returns.py " + " ".join(argv if argv is not None else
                                                                  __import__("sys").argv[1:])
        f.write(f"\nCommand: `{cmd}` ({time.perf_counter() - t_all:.0f} s); seeds {seeds[0]}-"
                f"{seeds[-1]}, mean ± 95 % interval.\n\n")
        if a.compare:
            f.write(f"| env | baseline | {a.compare[0]} | {a.compare[1]} | paired change |\n|---|---|---|---|---|\n")
        else:
            f.write("| env | baseline | " + " | ".join(f"d/{v:g} (vs finest)" for v in vals)
                    + " |\n|---|---|" + "---|" * len(vals) + "\n")
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
