"""Train PPO or SAC with RLlib (its new API stack) on an sph-gym environment, on one machine
or a Ray cluster.

    python -m agents.rllib --algo {ppo,sac} --env ID --num-env-runners N --timesteps T
                           [--address auto|HOST:PORT] [--cpus-per-env-runner K] [--seed S]
                           [--out DIR] [--set SECTION.KEY=VALUE ...] [--eval-episodes E]

Settings come from ``agents/hyperparams/rllib_<algo>.yml`` keyed by env id; each section
(``env_runners``, ``training``, ``rl_module``, ``reporting``, ``learners``) goes to the
AlgorithmConfig method of that name; ``env_wrapper`` wraps every env as in agents.train, and
``zero_init_action`` (with ``log_std_init``) starts a residual policy at its base controller.
The environment is registered with ``ray.tune.register_env`` (the Gymnasium registry does not
reach Ray workers); each of the N env runners gets K CPUs and builds its env once with K Numba
threads (``agents.cluster``). The learner runs in this process (one torch thread).

Training runs whole iterations until T env steps have been sampled; DIR/progress.csv logs each
(env steps, steps per second, mean episode return), DIR/checkpoint is the latest checkpoint
(``Algorithm.save_to_path``; every ``--checkpoint-freq`` iterations and at the end),
DIR/config.json records the run. Then ``agents.evaluate`` runs the trained policy
(deterministic) and the env's baselines on the same seeded episodes as for an SB3 model
(seeds ``--eval-seed``...): ``python -m agents.evaluate --model DIR/checkpoint`` repeats it.
Needs the ``ray`` extra: pip install -e ".[ray]".
"""
import argparse
import csv
import json
import os
import sys
import time

from agents.registry import RLLIB_ALGOS

SECTIONS = ("env_runners", "training", "rl_module", "reporting", "learners")
# settings of this script, not of an AlgorithmConfig method
TOP_LEVEL = ("env_wrapper", "zero_init_action", "log_std_init")
SET_BY_CLI = {"env_runners": ("num_env_runners", "num_cpus_per_env_runner")}


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m agents.rllib", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algo", required=True, choices=sorted(RLLIB_ALGOS))
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    p.add_argument("--timesteps", type=int, default=20_000, help="env steps to sample")
    p.add_argument("--num-env-runners", type=int, default=1,
                   help="remote env runners (0: sample in this process)")
    p.add_argument("--cpus-per-env-runner", type=int, default=None,
                   help="CPUs (and Numba threads) per remote env runner (default 1)")
    p.add_argument("--address", default=None,
                   help="join a running Ray cluster ('auto' or HOST:PORT); default: local")
    p.add_argument("--num-cpus", type=int, default=None,
                   help="CPUs of the local Ray instance (default: all; not with --address)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None, help="default runs/rllib_<algo>_<env>")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a setting (YAML syntax), e.g. --set training.lr=1.0e-4")
    p.add_argument("--env-kwargs", default="{}", help="JSON dict passed to gym.make")
    p.add_argument("--checkpoint-freq", type=int, default=5, help="iterations between checkpoints")
    p.add_argument("--eval-episodes", type=int, default=5,
                   help="episodes of the final evaluation (0: none)")
    p.add_argument("--eval-seed", type=int, default=1000, help="first seed of the evaluation")
    p.add_argument("--numba-cache", default=None, help="node-local Numba cache folder of the "
                   "workers (default: $NUMBA_CACHE_DIR or <tmp>/sph_gym_numba_cache)")
    p.add_argument("--runtime-env", default=None, help="Ray runtime_env as JSON")
    a = p.parse_args(argv)
    if a.timesteps < 1:
        p.error(f"--timesteps must be >= 1, got {a.timesteps}")
    if a.num_env_runners < 0:
        p.error(f"--num-env-runners must be >= 0, got {a.num_env_runners}")
    if a.cpus_per_env_runner is not None and a.num_env_runners == 0:
        p.error("--cpus-per-env-runner applies to remote env runners: not with "
                "--num-env-runners 0 (this process samples with one Numba thread)")
    a.cpus_per_env_runner = 1 if a.cpus_per_env_runner is None else a.cpus_per_env_runner
    for name in ("cpus_per_env_runner", "checkpoint_freq"):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(a, name)}")
    if a.eval_episodes < 0:
        p.error(f"--eval-episodes must be >= 0, got {a.eval_episodes}")
    if a.num_cpus is not None and a.num_cpus < 1:
        p.error(f"--num-cpus must be >= 1, got {a.num_cpus}")
    if a.address is not None and a.num_cpus is not None:
        p.error("--num-cpus sets a local Ray instance's size: not with --address")
    return a


def load_settings(algo, env_id, overrides=()):
    """rllib_<algo>.yml's entry for ``env_id`` with ``SECTION.KEY=VALUE`` overrides applied:
    {section: {key: value}} plus "env_wrapper". Unknown sections, and keys the command line
    sets, raise ValueError."""
    import yaml
    path = os.path.join(os.path.dirname(__file__), "hyperparams", f"rllib_{algo}.yml")
    with open(path) as f:
        table = yaml.safe_load(f)
    from agents.registry import table_entry
    entry = table_entry(table, env_id)
    if entry is None:
        raise ValueError(f"{path} has no entry for {env_id!r} (it has {sorted(table)})")
    s = {k: (dict(v) if isinstance(v, dict) and k in SECTIONS else v)
         for k, v in entry.items()}
    for item in overrides:
        key = item.split("=", 1)[0]
        if "=" in item and key in TOP_LEVEL:
            s[key] = yaml.safe_load(item.split("=", 1)[1])
            continue
        if "=" not in item or "." not in key:
            raise ValueError(f"--set expects SECTION.KEY=VALUE (or one of {TOP_LEVEL}=VALUE), "
                             f"got {item!r}")
        key, value = item.split("=", 1)
        section, name = key.split(".", 1)
        s.setdefault(section, {})[name] = yaml.safe_load(value)
    for section, values in s.items():
        if section in TOP_LEVEL:
            continue
        if section not in SECTIONS:
            raise ValueError(f"settings section must be one of {SECTIONS + TOP_LEVEL}, got "
                             f"{section!r}")
        for name in SET_BY_CLI.get(section, ()):
            if name in values:
                raise ValueError(f"{section}.{name} is set by the command line "
                                 f"(--{name.replace('_', '-').replace('num-cpus', 'cpus')}), "
                                 f"not by the settings")
    return s


def build_config(args, settings, env_kwargs):
    """The RLlib AlgorithmConfig of this run."""
    import ray.rllib.algorithms as algorithms

    from agents import cluster
    cls = getattr(algorithms, RLLIB_ALGOS[args.algo])
    env_id = cluster.register_env(args.env)
    cfg = (cls()
           .environment(env_id, env_config={"env_id": args.env, "env_kwargs": env_kwargs,
                                            "env_wrapper": settings.get("env_wrapper")})
           .env_runners(num_env_runners=args.num_env_runners,
                        num_cpus_per_env_runner=args.cpus_per_env_runner)
           .learners(num_learners=0)
           .debugging(seed=args.seed))
    model_config = settings.get("rl_module", {}).get("model_config")
    if isinstance(model_config, dict):            # RLlib drops unknown keys without a word
        import dataclasses

        from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
        known = {f.name for f in dataclasses.fields(DefaultModelConfig)}
        unknown = sorted(set(model_config) - known)
        if unknown:
            raise SystemExit(f"rl_module.model_config: unknown keys {unknown} (RLlib's "
                             f"DefaultModelConfig has {sorted(known)})")
    for section in SECTIONS:
        if section in settings:
            try:
                cfg = getattr(cfg, section)(**settings[section])
            except TypeError as e:
                raise SystemExit(f"rllib_{args.algo}.yml / --set: {section}: {e}") from None
    return cfg


def main(argv=None):
    args = parse(argv)
    from agents import cluster
    cluster.require_ray()
    import torch
    from ray.rllib.utils.metrics import (ENV_RUNNER_RESULTS, EPISODE_RETURN_MEAN,
                                         NUM_ENV_STEPS_SAMPLED,
                                         NUM_ENV_STEPS_SAMPLED_LIFETIME)
    try:
        settings = load_settings(args.algo, args.env, args.set)
        env_kwargs = cluster.parse_env_kwargs(args.env_kwargs)
        runtime_env = cluster.parse_runtime_env(args.runtime_env)
    except ValueError as e:
        raise SystemExit(str(e))
    torch.set_num_threads(1)
    out = os.path.abspath(args.out or os.path.join(
        "runs", f"rllib_{args.algo}_{args.env.split('/')[-1]}"))
    os.makedirs(out, exist_ok=True)
    try:
        n_cpu = cluster.init(args.address, args.num_cpus, args.numba_cache, runtime_env)
    except ValueError as e:
        raise SystemExit(str(e))
    need = args.num_env_runners * args.cpus_per_env_runner
    if need > n_cpu:
        raise SystemExit(f"{args.num_env_runners} env runners x {args.cpus_per_env_runner} CPUs "
                         f"= {need} is more than the cluster's {n_cpu} CPUs")
    cfg = build_config(args, settings, env_kwargs)
    ckpt = os.path.join(out, "checkpoint")
    record = {"framework": "rllib", "algo": args.algo, "env": args.env,
              "env_kwargs": env_kwargs, "env_wrapper": settings.get("env_wrapper"),
              "seed": args.seed, "num_env_runners": args.num_env_runners,
              "cpus_per_env_runner": args.cpus_per_env_runner, "settings": settings,
              "ray_version": __import__("ray").__version__}
    with open(os.path.join(out, "config.json"), "w") as f:   # evaluable mid-run
        json.dump(dict(record, timesteps=0, wall_s=None), f, indent=2)
    t0 = time.perf_counter()
    algo = cfg.build_algo()
    if settings.get("zero_init_action"):
        start_at_zero_action(algo, settings.get("log_std_init"))
    elif settings.get("log_std_init") is not None:
        raise SystemExit("log_std_init applies with zero_init_action: true only")
    build_s = time.perf_counter() - t0
    # Numba's thread count is per thread: read it where each runner steps its env
    record["env_runner_numba_threads"] = algo.env_runner_group.foreach_env_runner(
        lambda runner: __import__("numba").get_num_threads(), local_env_runner=False)
    print(f"built RLlib {args.algo} with {args.num_env_runners} env runner(s) in {build_s:.1f} s "
          f"(env compile / cache load included); Numba threads per runner: "
          f"{record['env_runner_numba_threads']}")
    rows, sampled, it = [], 0, 0
    t_train = time.perf_counter()
    with open(os.path.join(out, "progress.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["iteration", "env_steps", "iteration_s", "env_steps_per_s",
                    "episode_return_mean"])
        while sampled < args.timesteps:
            r = algo.train()
            it += 1
            er = r.get(ENV_RUNNER_RESULTS, {})
            sampled = int(er.get(NUM_ENV_STEPS_SAMPLED_LIFETIME, sampled))
            n = int(er.get(NUM_ENV_STEPS_SAMPLED, 0))
            dt = float(r.get("time_this_iter_s", float("nan")))
            ret = float(er.get(EPISODE_RETURN_MEAN, float("nan")))
            rows.append((it, sampled, dt, n / dt if dt > 0 else float("nan"), ret))
            w.writerow([it, sampled, f"{dt:.3f}", f"{rows[-1][3]:.2f}", f"{ret:.4f}"])
            f.flush()
            print(f"iteration {it}: {sampled} env steps, {rows[-1][3]:.1f} steps/s, "
                  f"mean episode return {ret:.2f}", flush=True)
            if it % args.checkpoint_freq == 0:
                algo.save_to_path(ckpt)
                with open(os.path.join(out, "config.json"), "w") as fc:
                    json.dump(dict(record, timesteps=sampled, iterations=it, wall_s=None), fc,
                              indent=2)
    wall = time.perf_counter() - t_train
    algo.save_to_path(ckpt)
    record.update(timesteps=sampled, iterations=it, build_s=build_s, wall_s=wall,
                  env_steps_per_s=sampled / wall)
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(record, f, indent=2)
    print(f"trained RLlib {args.algo} on {args.env}: {sampled} steps in {wall:.0f} s "
          f"({sampled / wall:.0f} steps/s over {args.num_env_runners} env runner(s)); wrote {ckpt}")
    algo.stop()
    import ray
    ray.shutdown()
    if args.eval_episodes:
        from agents import evaluate
        return evaluate.main(["--model", ckpt, "--episodes", str(args.eval_episodes),
                              "--seed", str(args.eval_seed), "--no-video"])
    return 0


def start_at_zero_action(algo, log_std_init=None):
    """Zero the policy head's last layer (its bias set to ``log_std_init`` on the log-std
    half), in the learner and the env runners: the untrained deterministic action is 0, so
    with a residual wrapper training starts exactly at the base controller, exploring with
    std exp(log_std_init) -- the ``zero_init_action`` and ``log_std_init`` of ppo.yml."""
    from ray.rllib.core import DEFAULT_MODULE_ID

    def init(learner):
        import torch
        module = learner.module[DEFAULT_MODULE_ID]
        head = getattr(module, "pi", None)
        if head is None:
            raise ValueError(f"zero_init_action: {type(module).__name__} has no policy head 'pi'")
        last = [m for m in head.modules() if isinstance(m, torch.nn.Linear)][-1]
        free = getattr(head, "log_std", None)      # model_config free_log_std: a parameter
        with torch.no_grad():
            last.weight.zero_()
            last.bias.zero_()                      # the mean (and the log std, if an output)
            if log_std_init is not None:
                if isinstance(free, torch.nn.Parameter):
                    free.fill_(float(log_std_init))
                else:                              # outputs [mean, log_std] per dimension
                    last.bias[last.out_features // 2:] = float(log_std_init)
        return True

    algo.learner_group.foreach_learner(init)
    algo.env_runner_group.sync_weights(from_worker_or_learner_group=algo.learner_group,
                                       inference_only=True)


class RLlibPolicy:
    """A saved RLlib checkpoint's policy as a baseline-style policy: the RLModule's
    deterministic action -- the mean of its Gaussian (PPO), or the squashed mean tanh(mu)
    mapped to the distribution's bounds (SAC) -- clipped to the action space, as RLlib's
    module-to-env connectors pass a Box(-1, 1) action to the env in training (unsquashing is
    the identity there). Loaded without starting Ray."""

    def __init__(self, checkpoint):
        import numpy as np
        import torch
        from ray.rllib.core import (COMPONENT_LEARNER, COMPONENT_LEARNER_GROUP,
                                    COMPONENT_RL_MODULE, DEFAULT_MODULE_ID)
        from ray.rllib.core.rl_module.rl_module import RLModule
        path = os.path.join(checkpoint, COMPONENT_LEARNER_GROUP, COMPONENT_LEARNER,
                            COMPONENT_RL_MODULE, DEFAULT_MODULE_ID)
        if not os.path.isdir(path):
            raise ValueError(f"{checkpoint} is not an RLlib checkpoint (no {path})")
        self.module = RLModule.from_checkpoint(path)
        from ray.rllib.core.distribution.torch.torch_distribution import TorchSquashedGaussian
        self.dist = self.module.get_inference_action_dist_cls()
        self._squashed = issubclass(self.dist, TorchSquashedGaussian)
        space = self.module.action_space
        self.low, self.high = np.asarray(space.low), np.asarray(space.high)
        self._torch, self._np = torch, np

    def reset(self, obs=None, info=None):
        pass

    def __call__(self, obs, info):
        torch, np = self._torch, self._np
        with torch.no_grad():
            batch = {"obs": torch.as_tensor(np.asarray(obs, dtype=np.float32)[None])}
            logits = self.module.forward_inference(batch)["action_dist_inputs"]
            dist = self.dist.from_logits(logits)
            a = dist.to_deterministic().sample()
            if self._squashed:     # SAC: tanh of the mean, mapped to [low, high], as sampled
                a = dist.low + (torch.tanh(a) + 1.0) * 0.5 * (dist.high - dist.low)
            a = a[0].numpy()
        return np.clip(a, self.low, self.high).astype(np.float32)


if __name__ == "__main__":
    sys.exit(main())
