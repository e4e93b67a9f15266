"""Sweep a Stable-Baselines3 algorithm's hyperparameters with Ray Tune, on one machine or a cluster.

    python -m agents.tune --algo ppo --env sph_gym/WaveMachine-v0 --samples 4
                          [--timesteps N] [--address auto|HOST:PORT] [--cpus-per-trial K]
                          [--search optuna|random] [--scheduler asha|fifo] [--space FILE]
                          [--set KEY=VALUE ...] [--out DIR] [--seed S] ...

Each trial is an ordinary ``agents.train`` run (its own folder ``DIR/trials/<trial id>`` with
config.json, best_model.zip and evaluations.npz, so ``agents.evaluate`` works on it) whose
hyperparameters are ``agents/hyperparams/<algo>.yml`` with the entries of the search space
sampled: ``agents/hyperparams/<algo>_space.yml`` (or ``--space``), keyed by env id like the
hyperparameter files. Every trial trains from the same seed and is evaluated on the same
seeded episodes (seed + 10000, ...), and reports each evaluation's mean return to Tune as
``eval_return`` at ``timesteps``. The search is Optuna's TPE (``OptunaSearch``, seeded) or
random; the ASHA scheduler stops the weaker half of the trials at each rung (first rung after
``--grace-steps`` steps, by default two evaluations).

Without ``--address`` a local Ray instance is started (all the machine's cores, or
``--num-cpus``); with ``--address auto`` (or HOST:PORT) the sweep joins a cluster started with
``ray start --head`` and ``ray start --address=HEAD:6379`` on the other nodes, each with
sph-gym and its ``ray`` extra installed (or shipped with ``--runtime-env '{"working_dir":
"."}'``). A trial gets ``--cpus-per-trial`` CPUs (default: its n_envs) and its envs that many
Numba threads between them; see ``agents.cluster`` for the compile cache.

Results: DIR/summary.csv and DIR/summary.md (one row per trial, best first: its sampled
settings, best and last evaluation return, steps, status), DIR/best.json, and the best trial's
settings printed as a ready ``python -m agents.train ... --set`` line.
Needs the ``ray`` extra: pip install -e ".[ray]".
"""
import argparse
import csv
import json
import math
import os
import shlex
import sys

from agents.registry import ALGOS

DISTRIBUTIONS = ("loguniform", "uniform", "quniform", "randint", "choice")


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m agents.tune", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algo", required=True, choices=sorted(ALGOS))
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    p.add_argument("--samples", type=int, default=4, help="trials (Tune's num_samples)")
    p.add_argument("--timesteps", type=int, default=20_000, help="env steps per trial")
    p.add_argument("--address", default=None,
                   help="join a running Ray cluster ('auto' or HOST:PORT); default: start a "
                        "local Ray instance")
    p.add_argument("--num-cpus", type=int, default=None,
                   help="CPUs of the local Ray instance (default: all; not with --address)")
    p.add_argument("--cpus-per-trial", type=int, default=None,
                   help="CPUs reserved per trial (default: the trial's n_envs)")
    p.add_argument("--max-concurrent", type=int, default=None,
                   help="trials at once (default: as many as the CPUs allow)")
    p.add_argument("--search", choices=("optuna", "random"), default="optuna")
    p.add_argument("--scheduler", choices=("asha", "fifo"), default="asha")
    p.add_argument("--grace-steps", type=int, default=None,
                   help="ASHA: env steps before a trial can be stopped (default: two evaluations)")
    p.add_argument("--space", default=None,
                   help="search-space YAML (default agents/hyperparams/<algo>_space.yml)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="fix a hyperparameter for every trial (YAML syntax); may not also be "
                        "in the search space")
    p.add_argument("--n-envs", type=int, default=None, help="envs per trial (default: the yml's)")
    p.add_argument("--eval-freq", type=int, default=2_000, help="env steps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=3)
    p.add_argument("--env-kwargs", default="{}", help="JSON dict passed to gym.make")
    p.add_argument("--seed", type=int, default=0, help="training seed of every trial, and "
                   "the search's seed")
    p.add_argument("--out", default=None, help="default runs/tune_<algo>_<env>")
    p.add_argument("--numba-cache", default=None,
                   help="node-local Numba cache folder for the workers (default: "
                        "$NUMBA_CACHE_DIR or <tmp>/sph_gym_numba_cache)")
    p.add_argument("--runtime-env", default=None,
                   help="Ray runtime_env as JSON, e.g. '{\"working_dir\": \".\"}'")
    a = p.parse_args(argv)
    for name in ("samples", "timesteps", "eval_freq", "eval_episodes"):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(a, name)}")
    for name in ("num_cpus", "cpus_per_trial", "max_concurrent", "grace_steps", "n_envs"):
        v = getattr(a, name)
        if v is not None and v < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {v}")
    if a.address is not None and a.num_cpus is not None:
        p.error("--num-cpus sets a local Ray instance's size: not with --address")
    if a.grace_steps is not None and a.scheduler != "asha":
        p.error("--grace-steps applies to --scheduler asha only")
    if a.grace_steps is not None and a.grace_steps > a.timesteps:
        p.error(f"--grace-steps ({a.grace_steps}) must be <= --timesteps ({a.timesteps})")
    if a.eval_freq > a.timesteps:
        p.error(f"--eval-freq ({a.eval_freq}) must be <= --timesteps ({a.timesteps}): a trial "
                f"reports only at its evaluations")
    return a


def space_path(algo):
    return os.path.join(os.path.dirname(__file__), "hyperparams", f"{algo}_space.yml")


def load_space(path, env_id):
    """The search-space table of ``env_id`` in ``path``: {name: (distribution, args)}."""
    import yaml
    if not os.path.exists(path):
        raise ValueError(f"search space file {path} does not exist")
    with open(path) as f:
        table = yaml.safe_load(f) or {}
    from agents.registry import table_entry
    entry = table_entry(table, env_id)
    if entry is None and env_id not in table:
        raise ValueError(f"{path} has no search space for {env_id!r} (it has {sorted(table)})")
    space = {}
    for name, spec in (entry or {}).items():
        if not (isinstance(spec, dict) and len(spec) == 1):
            raise ValueError(f"{path}: {name} must be one {{distribution: [args]}}, got {spec!r}")
        (dist, args), = spec.items()
        if dist not in DISTRIBUTIONS:
            raise ValueError(f"{path}: {name}'s distribution must be one of {DISTRIBUTIONS}, "
                             f"got {dist!r}")
        if not isinstance(args, list) or not args:
            raise ValueError(f"{path}: {name}: {dist} takes a list, got {args!r}")
        n = {"loguniform": 2, "uniform": 2, "quniform": 3, "randint": 2}.get(dist)
        if n is not None:
            if len(args) != n or not all(isinstance(v, (int, float)) for v in args):
                raise ValueError(f"{path}: {name}: {dist} takes {n} numbers, got {args!r}")
            if not args[0] < args[1]:
                raise ValueError(f"{path}: {name}: {dist} needs lo < hi, got {args!r}")
            if dist == "loguniform" and args[0] <= 0:
                raise ValueError(f"{path}: {name}: loguniform needs lo > 0, got {args!r}")
            if dist == "quniform" and not 0 < args[2] <= args[1] - args[0]:
                raise ValueError(f"{path}: {name}: quniform's step q must be in (0, hi - lo], "
                                 f"got {args!r}")
            if dist == "randint" and not all(isinstance(v, int) for v in args):
                raise ValueError(f"{path}: {name}: randint takes integers [lo, hi), got {args!r}")
        space[name] = (dist, list(args))
    if not space:
        raise ValueError(f"{path}: the search space of {env_id!r} is empty")
    return space


def tune_space(space):
    """``load_space``'s table as Ray Tune sampling objects."""
    from ray import tune
    make = {"loguniform": tune.loguniform, "uniform": tune.uniform, "quniform": tune.quniform,
            "randint": tune.randint, "choice": lambda *v: tune.choice(list(v))}
    return {name: make[dist](*args) for name, (dist, args) in space.items()}


def yaml_value(v):
    """``v`` as a ``--set`` value that YAML reads back as the same value and type (PyYAML reads
    1e-05, without a dot, as a string; 'true' unquoted as a bool); lists and dicts in flow
    style, their items written the same way."""
    import yaml
    if isinstance(v, str):
        return v if yaml.safe_load(v) == v else json.dumps(v)
    return _yaml_flow(v)


def _yaml_flow(v):
    if hasattr(v, "item") and not isinstance(v, (list, dict, tuple)):
        v = v.item()                      # a numpy scalar
    if isinstance(v, bool) or v is None:
        return json.dumps(v)
    if isinstance(v, float):
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        text = repr(v)                    # shortest exact form
        mantissa, e, exponent = text.partition("e")
        if e and "." not in mantissa:
            text = f"{mantissa}.0e{exponent if exponent[0] in '+-' else '+' + exponent}"
        return text
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)              # inside a collection: always quoted
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_flow(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_yaml_flow(k)}: {_yaml_flow(x)}" for k, x in v.items()) + "}"
    raise ValueError(f"cannot write {v!r} ({type(v).__name__}) as a --set value")


def _trial(config, *, algo, env_id, timesteps, eval_freq, eval_episodes, seed, fixed,
           env_kwargs, n_envs, cpus, out_root):
    """One Tune trial: an agents.train run with the sampled settings, reporting each
    evaluation to Tune. An evaluation at or past ``timesteps`` is reported once the run has
    saved its model, marked finished: a scheduler that stops the trial there (a rung at the
    last step, or max_t) stops a finished run, not one about to save."""
    import numba
    from ray import tune

    from agents import cluster, train
    trial_id = tune.get_context().get_trial_id()
    out = os.path.join(out_root, "trials", trial_id)
    threads = cpus // n_envs
    kw = dict(env_kwargs, threads=threads)
    cluster.make_env(env_id, env_kwargs, threads=threads).close()   # compile under the lock
    argv = ["--algo", algo, "--env", env_id, "--timesteps", str(timesteps), "--seed", str(seed),
            "--out", out, "--eval-freq", str(eval_freq), "--eval-episodes", str(eval_episodes),
            "--checkpoint-freq", str(10 * timesteps), "--env-kwargs", json.dumps(kw),
            "--n-envs", str(n_envs), "--no-progress"]
    for k, v in list(fixed.items()) + list(config.items()):
        argv += ["--set", f"{k}={yaml_value(v)}"]
    last = {}

    def report(m):
        # numba_threads: as seen on the thread that steps the envs (Numba's count is per thread)
        last.update(m, trial_dir=out, numba_threads=numba.get_num_threads(), finished=False)
        if m["timesteps"] < timesteps:
            tune.report(dict(last))

    train.main(argv, on_evaluation=report)
    with open(os.path.join(out, "config.json")) as f:
        steps = int(json.load(f)["timesteps"])
    # the run is complete (model.zip saved): one last report, the latest evaluation at the
    # steps trained (the scheduler stops the trial here, with nothing left to do)
    tune.report(dict(last, timesteps=max(steps, timesteps), finished=True))


def main(argv=None):
    args = parse(argv)
    from agents import cluster
    cluster.require_ray()
    import yaml
    from ray import tune
    from ray.tune.schedulers import ASHAScheduler, FIFOScheduler

    from agents.train import load_hyperparams
    try:
        space = load_space(args.space or space_path(args.algo), args.env)
        env_kwargs = cluster.parse_env_kwargs(args.env_kwargs)
        runtime_env = cluster.parse_runtime_env(args.runtime_env)
    except ValueError as e:
        raise SystemExit(str(e))
    if "n_envs" in space:
        raise SystemExit("n_envs cannot be searched: it sets the CPUs a trial reserves "
                         "(use --n-envs)")
    hp = load_hyperparams(args.algo, args.env)
    fixed = {}
    for item in args.set:
        if "=" not in item:
            raise SystemExit(f"--set expects KEY=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        if k in space:
            raise SystemExit(f"--set {k} is also in the search space: drop one")
        fixed[k] = yaml.safe_load(v)
    unknown = sorted(k for k in space if k not in hp)
    if unknown:
        print(f"note: {unknown} are not in {args.algo}.yml's {args.env} entry: the algorithm's "
              f"own defaults are replaced by the sampled values", file=sys.stderr)
    if args.n_envs is not None and "n_envs" in fixed:
        raise SystemExit("give n_envs once: --n-envs or --set n_envs=")
    n_envs = int(args.n_envs or fixed.pop("n_envs", hp.get("n_envs", 1)))
    cpus = args.cpus_per_trial or n_envs
    if cpus < n_envs:
        raise SystemExit(f"--cpus-per-trial ({cpus}) must be >= the trial's n_envs ({n_envs}): "
                         f"each env worker runs on a CPU of its own")
    if cpus % n_envs:
        print(f"warning: --cpus-per-trial {cpus} is not a multiple of n_envs {n_envs}: each env "
              f"gets {cpus // n_envs} Numba thread(s), {cpus % n_envs} CPU(s) stay idle",
              file=sys.stderr)

    out = os.path.abspath(args.out or os.path.join(
        "runs", f"tune_{args.algo}_{args.env.split('/')[-1]}"))
    os.makedirs(out, exist_ok=True)
    try:
        n_cpu = cluster.init(args.address, args.num_cpus, args.numba_cache, runtime_env)
    except ValueError as e:
        raise SystemExit(str(e))
    if cpus > n_cpu:
        raise SystemExit(f"a trial's CPUs ({cpus}: --cpus-per-trial, default its n_envs) are more "
                         f"than the cluster's {n_cpu}")
    n_evals = args.timesteps // args.eval_freq
    if args.scheduler == "asha":
        grace = args.grace_steps or min(2 * args.eval_freq, args.timesteps)
        scheduler = ASHAScheduler(time_attr="timesteps", max_t=args.timesteps,
                                  grace_period=grace, reduction_factor=2)
    else:
        scheduler = FIFOScheduler()
    if args.search == "optuna":
        from ray.tune.search.optuna import OptunaSearch
        search = OptunaSearch(seed=args.seed)
    else:
        from ray.tune.search.basic_variant import BasicVariantGenerator
        search = BasicVariantGenerator(random_state=args.seed)
    trainable = tune.with_resources(tune.with_parameters(
        _trial, algo=args.algo, env_id=args.env, timesteps=args.timesteps,
        eval_freq=args.eval_freq, eval_episodes=args.eval_episodes, seed=args.seed, fixed=fixed,
        env_kwargs=env_kwargs, n_envs=n_envs, cpus=cpus, out_root=out), {"cpu": cpus})
    tuner = tune.Tuner(
        trainable, param_space=tune_space(space),
        tune_config=tune.TuneConfig(metric="eval_return", mode="max", num_samples=args.samples,
                                    search_alg=search, scheduler=scheduler,
                                    max_concurrent_trials=args.max_concurrent),
        run_config=tune.RunConfig(name="ray", storage_path=out, verbose=1))
    print(f"sweep: {args.samples} trials of {args.timesteps} steps ({n_evals} evaluations of "
          f"{args.eval_episodes} episodes each), {cpus} CPU(s) per trial on {n_cpu}; "
          f"search {args.search}, scheduler {args.scheduler}")
    grid = tuner.fit()
    rows = summarise(grid, space)
    write_summary(out, rows, args, fixed, n_envs)
    import ray
    ray.shutdown()
    return 0 if any(r["status"] != "error" for r in rows) else 1


def summarise(grid, space):
    """One row per trial, best first: sampled settings, best and last eval_return, steps and
    status (finished, stopped early by the scheduler, or error)."""
    rows = []
    for res in grid:
        df = res.metrics_dataframe
        has = df is not None and "eval_return" in getattr(df, "columns", ())
        best = float(df["eval_return"].max()) if has else math.nan
        last = float(df["eval_return"].iloc[-1]) if has else math.nan
        steps = int(df["timesteps"].iloc[-1]) if has else 0
        rows.append({"trial": os.path.basename(res.metrics.get("trial_dir", "")) or
                     res.metrics.get("trial_id", "?"),
                     "config": {k: res.config[k] for k in space if k in res.config},
                     "best_eval_return": best, "last_eval_return": last, "timesteps": steps,
                     "status": "error" if res.error else (
                         "finished" if res.metrics.get("finished") else "stopped early"),
                     "numba_threads": res.metrics.get("numba_threads"),
                     "trial_dir": res.metrics.get("trial_dir")})
    rows.sort(key=lambda r: -r["best_eval_return"] if math.isfinite(r["best_eval_return"])
              else math.inf)
    return rows


def write_summary(out, rows, args, fixed, n_envs):
    names = sorted({k for r in rows for k in r["config"]})
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["trial", *names, "best_eval_return", "last_eval_return", "timesteps",
                    "status", "numba_threads"])
        for r in rows:
            w.writerow([r["trial"], *[r["config"].get(k, "") for k in names],
                        f"{r['best_eval_return']:.4f}", f"{r['last_eval_return']:.4f}",
                        r["timesteps"], r["status"], r["numba_threads"]])
    fmt = (lambda v: f"{v:.3g}" if isinstance(v, float) else str(v))
    lines = [f"# Tune sweep: {args.algo} on {args.env}", "",
             f"{len(rows)} trials of up to {args.timesteps} steps, seed {args.seed}, evaluation "
             f"on {args.eval_episodes} seeded episodes every {args.eval_freq} steps; search "
             f"{args.search}, scheduler {args.scheduler}. Best first.", "",
             "| trial | " + " | ".join(names) + " | best eval return | last | steps | status |",
             "|" + "---|" * (len(names) + 5)]
    for r in rows:
        lines.append(f"| {r['trial']} | " + " | ".join(fmt(r["config"].get(k, "")) for k in names)
                     + f" | {r['best_eval_return']:.2f} | {r['last_eval_return']:.2f} | "
                       f"{r['timesteps']} | {r['status']} |")
    best = rows[0] if rows and math.isfinite(rows[0]["best_eval_return"]) else None
    command = None
    if best is not None:
        sets = " ".join(f"--set {k}={yaml_value(v)}"
                        for k, v in list(fixed.items()) + list(best["config"].items()))
        extra = f" --n-envs {n_envs}"         # as the trials ran, whatever set it
        if args.env_kwargs.strip() not in ("", "{}"):
            extra += f" --env-kwargs {shlex.quote(args.env_kwargs)}"
        command = f"python -m agents.train --algo {args.algo} --env {args.env}{extra} {sets}"
        lines += ["", "Best trial's settings, ready to train with:", "", "    " + command]
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "best.json"), "w") as f:
        json.dump({"trial": best["trial"] if best else None,
                   "config": best["config"] if best else None,
                   "fixed": fixed, "n_envs": n_envs, "best_eval_return": best["best_eval_return"] if best else None,
                   "trial_dir": best["trial_dir"] if best else None, "command": command},
                  f, indent=2)
    print("\n".join(lines[4:]))
    print(f"wrote {out}/summary.csv, summary.md, best.json")


if __name__ == "__main__":
    sys.exit(main())
