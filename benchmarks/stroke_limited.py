"""The stroke-limited absorber (sph_gym/StrokeLimitedAbsorb-v2 by default, ``sph_gym.LATEST``): tune its classic baseline,
then the table of returns and normalised scores against the optimal-control bound (``table``
also serves any WaveAbsorb-type env: ``--env sph_gym/WaveAbsorb-v3 --baseline linear_absorber``).

    python benchmarks/stroke_limited.py tune  [--seeds 0-19] [--gains 0.2 0.25 ...] [--env-kwargs '{"paddle": "flap"}']
        [--env sph_gym/WaveAbsorb-v3]
    python benchmarks/stroke_limited.py speed [--threads 1]
    python benchmarks/stroke_limited.py plot  [--seed 1000] [--model runs/.../best_model.zip]
    python benchmarks/stroke_limited.py summary CSV [CSV ...] [--baseline tuned_absorber] [--first N]
        [--join [--write JOINED.csv]]
    python benchmarks/stroke_limited.py table [--episodes 30] [--seed 1000] [--backend linear sph]
        [--d-over-dx 10] [--model runs/.../best_model.zip ...] [--out benchmarks/results]
        [--policies NAME ...] [--bounds-from benchmarks/results/stroke_limited_linear.csv]
        [--env-kwargs '{"paddle": "flap"}']

``tune``: a grid over the absorber U = -gain_factor sqrt(g/d) eta_wall - X / drift_time
(``agents.baselines.Awas`` toward still water; drift_time 0 = no re-centring) on the linear
backend, seeds apart from the evaluation's; prints the grid and the best cell (what
``agents.registry.TUNED_BASELINES`` holds).
``speed``: env steps per second of each backend (the tuned absorber, best of 3 episodes; the
first call's compile or cache load reported apart) and the bound's solve time, with the two
backends' returns on the same episode beside them (how far the model is from SPH).
``table``: on the held-out seeds, per backend (and SPH resolution): the bound (linear model),
the bound's motion played open loop, the model-predictive controller (``agents.mpc``), the tuned absorber, the linear absorber, zero, and any
``--model`` (SB3 zip; its folder's config.json says its wrapper): mean return with its 95 %
interval, and the normalised score s = (R - R_tuned) / (R_bound - R_tuned) per seed, paired,
beside s of the means with a paired bootstrap interval (``pooled_s``: per-seed s is
ill-conditioned where a seed's bound is close to its baseline) and the seeds above the baseline.
Writes stroke_limited_<backend>_<d>.csv and appends to stroke_limited.md.
``summary``: from table CSVs, each policy's paired gain over the baseline with its 95 %
interval, the seeds above it and s of the means (``--join``: the CSVs are parts of one run on
other seeds, summarised as one table and, with ``--write``, saved as one CSV).
"""
import argparse
import csv
import json
import math
import os
import time

import numpy as np

from sph_gym import LATEST

HERE = os.path.dirname(os.path.abspath(__file__))
ENV_ID = LATEST["StrokeLimitedAbsorb"]
# what a table's .json without an "env" key was made on (those written before the key existed)
ENV_ID_BEFORE_KEY = "sph_gym/StrokeLimitedAbsorb-v0"


def ci(x):
    from scipy import stats
    x = np.asarray(x, float)
    if len(x) < 2:
        return float(x.mean()), float("nan")
    return float(x.mean()), float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))


def pooled_s(r, rt, rb, n_boot=4000):
    """s of the means, (mean R - mean R_base) / (mean R_bound - mean R_base), and its paired
    bootstrap 95 % interval over the seeds (resampling episodes, fixed generator). Per-seed s
    is ill-conditioned where an episode's bound is close to its baseline's return (WaveAbsorb:
    a seed whose absorber is nearly optimal gives s of +-100); the pooled one is not."""
    r, rt, rb = (np.asarray(v, float) for v in (r, rt, rb))
    value = float((r.mean() - rt.mean()) / (rb.mean() - rt.mean()))
    rng = np.random.default_rng(0)
    idx = rng.integers(0, len(r), size=(n_boot, len(r)))
    boot = (r[idx].mean(1) - rt[idx].mean(1)) / (rb[idx].mean(1) - rt[idx].mean(1))
    lo, hi = np.quantile(boot, [0.025, 0.975])
    return value, float(lo), float(hi)


def seeds_arg(s):
    if "-" in s:
        a, b = s.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(v) for v in s.split(",")]


TABLE = {"env": ENV_ID, "baseline": "tuned_absorber"}   # the table's --env and --baseline
ENV_KWARGS = {}      # the table's --env-kwargs (e.g. '{"paddle": "flap"}'), for every env it makes


def make(backend, d_over_dx=None):
    import gymnasium as gym

    import sph_gym  # noqa: F401
    kw = dict(ENV_KWARGS, backend=backend)
    if backend == "sph" and d_over_dx:
        kw["dx"] = 0.3 / d_over_dx
    return gym.make(TABLE["env"], **kw)


def tune(args):
    from agents.baselines import Awas, rollout
    ENV_KWARGS.update(json.loads(args.env_kwargs))
    TABLE.update(env=args.env)
    env = make("linear")
    sq = math.sqrt(9.81 / 0.3)
    gains = args.gains
    taus = [0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0]
    grid = {}
    t0 = time.perf_counter()
    for g in gains:
        for tau in taus:
            pol = Awas(env, gain=g * sq, drift_time=tau)
            grid[(g, tau)] = float(np.mean([rollout(env, pol, seed=s)[0] for s in args.seeds]))
    print(f"{args.env}: mean return on seeds {args.seeds[0]}-{args.seeds[-1]} (linear backend"
          f"{', ' + args.env_kwargs if ENV_KWARGS else ''}), {time.perf_counter() - t0:.0f} s")
    print("gain_factor \\ drift_time | " + " | ".join(f"{t:g}" for t in taus))
    for g in gains:
        print(f"{g:g} | " + " | ".join(f"{grid[(g, t)]:.2f}" for t in taus))
    best = max(grid, key=grid.get)
    print(f"best: gain_factor {best[0]}, drift_time {best[1]}: {grid[best]:.3f}")


def load_model(path, env):
    """(policy, the env it acts on): a trained model wrapped as in training."""
    from agents.evaluate import load_agent, wrap_for
    agent, cfg, _ = load_agent(path)
    if cfg["env"] != TABLE["env"]:
        raise SystemExit(f"{path} was trained on {cfg['env']}, not {TABLE['env']}")
    return agent, wrap_for(cfg, env)


def table(args):
    from agents.baselines import LinearAbsorber, PlayedMotion, Zero, make_baseline, rollout
    from agents.mpc import ModelPredictive
    from sph_gym.bound import optimal_control_bound
    seeds = list(range(args.seed, args.seed + args.episodes))
    ENV_KWARGS.update(json.loads(args.env_kwargs))
    TABLE.update(env=args.env, baseline=args.baseline)
    base = args.baseline
    lin = make("linear")
    bounds, best_commands = {}, {}
    want_best = not args.policies or "best commands" in args.policies
    t0 = time.perf_counter()
    if args.bounds_from:
        # the bounds of an earlier table's CSV (the same seeds): a bound is ~8 s to solve
        meta_path = os.path.splitext(args.bounds_from)[0] + ".json"
        if not os.path.exists(meta_path):
            raise SystemExit(f"{meta_path} (the env kwargs the bounds were made with) is missing")
        with open(meta_path) as f:
            meta = json.load(f)
        from sph_gym import SAME_TASK_AS
        made_with = (meta.get("env", ENV_ID_BEFORE_KEY), meta["env_kwargs"])
        task = lambda env_id: SAME_TASK_AS.get(env_id, env_id)   # noqa: E731 (bounds ignore the observation)
        if (task(made_with[0]), made_with[1]) != (task(TABLE["env"]), ENV_KWARGS):
            raise SystemExit(f"{args.bounds_from} holds bounds for {made_with}, "
                             f"not {(TABLE['env'], ENV_KWARGS)}")
        with open(args.bounds_from) as f:
            known = {int(r["seed"]): float(r["bound"]) for r in csv.DictReader(f)}
        missing = [s for s in seeds if s not in known]
        if missing:
            raise SystemExit(f"{args.bounds_from} has no bound for seeds {missing}")
        bounds = {s: type("B", (), {"value": known[s], "max_energy_ratio": float("nan")})()
                  for s in seeds}
    for s in seeds:
        if not args.bounds_from:
            bounds[s] = optimal_control_bound(lin, seed=s)
        if want_best:
            # the best command sequence (what the env's actuator can play open loop)
            best_commands[s] = optimal_control_bound(lin, seed=s, knots="interval")
    t_bound = (time.perf_counter() - t0) / len(seeds)
    if args.bounds_from:
        print(f"bounds from {args.bounds_from}")
    else:
        print(f"bounds: {t_bound:.1f} s each; max E/E0 on the optima "
              f"{max(b.max_energy_ratio for b in bounds.values()):.2f} (the clip at 4 inactive)")
    os.makedirs(args.out, exist_ok=True)
    md = [f"\n## {time.strftime('%Y-%m-%d %H:%M')}: seeds {seeds[0]}-{seeds[-1]}\n"]
    for backend in args.backend:
        for dd in (args.d_over_dx if backend == "sph" else [None]):
            env = make(backend, dd)
            pols = {"best commands": None, "mpc": None,
                    "tuned_absorber": None,
                    "linear_absorber": LinearAbsorber(env), "zero": Zero(env)}
            envs = {}
            for mp in args.model:
                name = os.path.basename(os.path.dirname(os.path.abspath(mp)))
                pols[name], envs[name] = load_model(mp, make(backend, dd))
            if args.policies:
                pols = {k: v for k, v in pols.items() if k in args.policies or k in envs
                        or k == base}
            for k in [k for k, v in pols.items() if v is None and k not in ("best commands", "mpc")]:
                try:
                    pols[k] = make_baseline(k, env)
                except ValueError as err:        # no tuned settings for this env
                    if k == base:
                        raise SystemExit(str(err))
                    print(f"({k} left out: {err})")
                    del pols[k]
            if base not in pols:
                pols[base] = make_baseline(base, env)
            if "mpc" in pols:
                pols["mpc"] = ModelPredictive(env)
            R = {name: [] for name in pols}
            t0 = time.perf_counter()
            for s in seeds:
                for name, pol in pols.items():
                    if name == "best commands":
                        b = best_commands[s]
                        pol = PlayedMotion(env, b.velocity, b.substeps)
                    R[name].append(rollout(envs.get(name, env), pol, seed=s)[0])
            wall = time.perf_counter() - t0
            Rb = np.array([bounds[s].value for s in seeds])
            Rt = np.array(R[base])
            label = backend if dd is None else f"sph d/{dd}"
            md.append(f"\n### {label} ({wall:.0f} s)\n")
            md.append(f"| policy | return (mean ± 95 %) | s vs {base} per seed (mean ± 95 %) "
                      f"| s of the means [95 % bootstrap] | seeds above {base} |")
            md.append("|---|---|---|---|---|")
            m, h = ci(Rb)
            md.append(f"| bound (linear model) | {m:.2f} ± {h:.2f} | 1 | 1 | |")
            for name, r in R.items():
                r = np.asarray(r)
                m, h = ci(r)
                sm, sh = ci((r - Rt) / (Rb - Rt))
                pv, plo, phi = pooled_s(r, Rt, Rb)
                md.append(f"| {name} | {m:.2f} ± {h:.2f} | {sm:.3f} ± {sh:.3f} | {pv:.3f} "
                          f"[{plo:.3f}, {phi:.3f}] | {int(np.sum(r > Rt))} of {len(r)} |")
            tag = backend if dd is None else f"sph_{dd}"
            with open(os.path.join(args.out, f"stroke_limited_{tag}.json"), "w") as f:
                json.dump({"env": TABLE["env"], "env_kwargs": ENV_KWARGS, "seeds": seeds}, f)
            with open(os.path.join(args.out, f"stroke_limited_{tag}.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["seed", "bound"] + list(R))
                for i, s in enumerate(seeds):
                    w.writerow([s, f"{Rb[i]:.6f}"] + [f"{R[n][i]:.6f}" for n in R])
            print("\n".join(md[-(len(R) + 4):]))
    with open(os.path.join(args.out, "stroke_limited.md"), "a") as f:
        f.write("\n".join(md) + "\n")


def speed(args):
    import numba

    from agents.baselines import TunedAbsorber, rollout
    from sph_gym.bound import optimal_control_bound
    numba.set_num_threads(args.threads)
    out = {}
    for backend in ("linear", "sph"):
        t0 = time.perf_counter()
        env = make(backend)
        env.reset(seed=0)
        first = time.perf_counter() - t0
        best, R = float("inf"), None
        for _ in range(3):
            t1 = time.perf_counter()
            R, n, _ = rollout(env, TunedAbsorber(env), seed=0)
            best = min(best, time.perf_counter() - t1)
        out[backend] = (n / best, R, first)
        print(f"{backend:>6}: {n / best:8.1f} env steps/s ({args.threads} thread(s), best of 3; "
              f"make + reset {first:.1f} s), tuned absorber return {R:.3f} on seed 0")
    b = optimal_control_bound(make("linear"), seed=0)
    print(f"bound: {b.solve_seconds:.1f} s to solve, value {b.value:.3f}; linear vs SPH return on "
          f"seed 0: {100 * (out['linear'][1] - out['sph'][1]) / abs(out['sph'][1]):+.1f} %")


def plot(args):
    """Wall position and wave energy over one episode: the tuned absorber, the best commands
    and each --model, on the linear backend and in SPH."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from agents.baselines import PlayedMotion, TunedAbsorber, rollout
    from sph_gym.bound import optimal_control_bound
    bi = optimal_control_bound(make("linear"), seed=args.seed, knots="interval")
    fig, ax = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for col, backend in enumerate(("linear", "sph")):
        env = make(backend)
        pols = {"tuned absorber": (TunedAbsorber(env), env),
                "best commands (QP, open loop)": (PlayedMotion(env, bi.velocity, bi.substeps), env)}
        for mp in args.model:
            pol, menv = load_model(mp, make(backend))
            pols["PPO residual (trained on the linear backend)"] = (pol, menv)
        for name, (pol, e) in pols.items():
            rec = []
            R = rollout(e, pol, seed=args.seed, record=lambda e_, o, i: rec.append(
                (i["sim_time"], i["wall_position"], i["energy"] / i["initial_energy"])))[0]
            t, x, en = np.array(rec).T
            ax[0, col].plot(t, 1000 * x, label=f"{name}: return {R:.1f}")
            ax[1, col].plot(t, en)
        ax[0, col].set_title(f"{backend} backend, seed {args.seed}")
        ax[0, col].axhline(10, color="k", lw=0.5)
        ax[0, col].axhline(-10, color="k", lw=0.5)
        ax[0, col].legend(fontsize=7)
        ax[1, col].set_xlabel("t (s)")
    ax[0, 0].set_ylabel("wall position (mm)")
    ax[1, 0].set_ylabel("surface energy about its mean / E_0")
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    print(f"wrote {args.png}")


def summary(args):
    """Paired figures from table CSVs (one or more; the baseline column in each): per policy
    the gain over the baseline (paired mean ± 95 %, and as a fraction of the baseline's mean
    return), the seeds above it, and s of the means against the CSV's bound column."""
    tables = []
    for path in args.csv:
        with open(path) as f:
            tables.append((path, list(csv.DictReader(f))))
    if args.join:
        # halves of one run (the same policies, other seeds) as one table, sorted by seed
        cols0 = list(tables[0][1][0])
        joined, seen = [], set()
        for path, rows in tables:
            if list(rows[0]) != cols0:
                raise SystemExit(f"--join: {path} has columns {list(rows[0])}, not {cols0}")
            for r in rows:
                if r["seed"] in seen:
                    raise SystemExit(f"--join: seed {r['seed']} is in more than one CSV")
                seen.add(r["seed"])
                joined.append(r)
        joined.sort(key=lambda r: int(r["seed"]))
        name = args.write or f"{len(tables)} CSVs joined"
        if args.write:
            with open(args.write, "w", newline="") as f:
                wr = csv.DictWriter(f, fieldnames=cols0)
                wr.writeheader()
                wr.writerows(joined)
        tables = [(name, joined)]
    for path, rows in tables:
        rows = rows[:args.first]
        cols = [k for k in rows[0] if k not in ("seed", "bound")]
        if args.baseline not in cols:
            raise SystemExit(f"{path} has no column {args.baseline!r} (it has {cols})")
        rt = np.array([float(r[args.baseline]) for r in rows])
        rb = np.array([float(r["bound"]) for r in rows])
        print(f"\n{path} ({len(rows)} seeds {rows[0]['seed']}-{rows[-1]['seed']}; baseline "
              f"{args.baseline} {rt.mean():.3f})")
        print(f"| policy | return | gain over {args.baseline} (paired, ± 95 %) | seeds above | "
              f"s of the means [95 % bootstrap] |")
        print("|---|---|---|---|---|")
        for k in cols:
            if k == args.baseline:
                continue
            r = np.array([float(x[k]) for x in rows])
            m, h = ci(r - rt)
            pv, plo, phi = pooled_s(r, rt, rb)
            print(f"| {k} | {r.mean():.3f} | {m:+.3f} ± {h:.3f} ({100 * m / abs(rt.mean()):+.1f} %) "
                  f"| {int(np.sum(r > rt))} of {len(r)} | {pv:.3f} [{plo:.3f}, {phi:.3f}] |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("tune")
    t.add_argument("--seeds", type=seeds_arg, default=list(range(20)))
    t.add_argument("--gains", type=float, nargs="+", default=[0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6],
                   help="gain factors (of sqrt(g/d), in the wall's still-water-level speed)")
    t.add_argument("--env-kwargs", default="{}", help='JSON env kwargs, e.g. \'{"paddle": "flap"}\'')
    t.add_argument("--env", default=ENV_ID, help="a WaveAbsorb-type env id")
    sp_ = sub.add_parser("speed")
    sp_.add_argument("--threads", type=int, default=1)
    pl = sub.add_parser("plot")
    pl.add_argument("--seed", type=int, default=1000)
    pl.add_argument("--model", nargs="*", default=[])
    pl.add_argument("--png", default=os.path.join(os.path.dirname(HERE), "docs", "stroke_limited_motion.png"))
    b = sub.add_parser("table")
    b.add_argument("--episodes", type=int, default=30)
    b.add_argument("--seed", type=int, default=1000)
    b.add_argument("--backend", nargs="+", default=["linear", "sph"], choices=["linear", "sph"])
    b.add_argument("--d-over-dx", type=int, nargs="+", default=[10])
    b.add_argument("--model", nargs="*", default=[])
    b.add_argument("--out", default=os.path.join(HERE, "results"))
    b.add_argument("--env", default=ENV_ID, help="a WaveAbsorb-type env id (the bound needs one)")
    b.add_argument("--baseline", default="tuned_absorber",
                   help="the baseline s is measured from (a name in agents.baselines.BASELINES)")
    b.add_argument("--env-kwargs", default="{}",
                   help='JSON kwargs for every env of the table, e.g. \'{"paddle": "flap"}\'')
    b.add_argument("--bounds-from", default=None,
                   help="take the bounds from an earlier table's CSV (same seeds) instead of solving")
    b.add_argument("--policies", nargs="*", default=None,
                   help="run only these scripted ones (names as in the table: 'best commands', mpc, "
                        "linear_absorber, zero); the tuned absorber and --model always run")
    sm = sub.add_parser("summary", help="paired gains and pooled s from table CSVs")
    sm.add_argument("csv", nargs="+")
    sm.add_argument("--baseline", default="tuned_absorber")
    sm.add_argument("--first", type=int, default=None, help="only each CSV's first N seeds")
    sm.add_argument("--join", action="store_true",
                    help="the CSVs are parts of one run (other seeds): one table, by seed")
    sm.add_argument("--write", default=None, help="with --join: write the joined CSV here")
    args = p.parse_args(argv)
    {"tune": tune, "speed": speed, "table": table, "plot": plot, "summary": summary}[args.cmd](args)


if __name__ == "__main__":
    main()
