"""Train a Stable-Baselines3 agent on an sph-gym environment.

    python -m agents.train --algo {ppo,sac,td3} --env ID [--timesteps N] [--n-envs K]
                           [--seed S] [--out DIR] [--resume MODEL.zip] [--set KEY=VALUE ...]

Hyperparameters come from ``agents/hyperparams/<algo>.yml`` keyed by env id (rl-zoo3's layout);
``--set`` overrides one (YAML value syntax). An ``env_wrapper`` entry (``module.Class`` or
``{module.Class: {kwargs}}``, e.g. ``agents.wrappers.ResidualAction``) wraps every env. Environments run in ``SubprocVecEnv`` workers
(one Numba thread each) when K > 1, with ``VecNormalize`` where the file says so (saved beside
the model as vecnormalize.pkl), an ``EvalCallback`` (its frequency divided by K so it counts
total steps; the same episodes, seeds S + 10000..., at every evaluation) keeping the best model, a ``CheckpointCallback``, TensorBoard logs under
DIR/tb and a progress bar. ``--resume`` continues from a checkpoint or model.
Needs the ``train`` extra: pip install -e ".[train]".
"""
import argparse
import json
import os
import sys
import time
import warnings

from agents import require_sb3
from agents.registry import ALGOS, algo_class
BEST_VECNORMALIZE = "best_vecnormalize.pkl"   # the statistics best_model.zip was evaluated with


def load_hyperparams(algo, env_id):
    import yaml
    path = os.path.join(os.path.dirname(__file__), "hyperparams", f"{algo}.yml")
    with open(path) as f:
        table = yaml.safe_load(f)
    from agents.registry import table_entry
    entry = table_entry(table, env_id)
    if entry is None:
        raise SystemExit(f"{path} has no entry for {env_id!r} (it has {sorted(table)})")
    return dict(entry)


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m agents.train", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algo", required=True, choices=sorted(ALGOS))
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    p.add_argument("--timesteps", type=int, default=100_000)
    p.add_argument("--n-envs", type=int, default=None, help="parallel envs (default: from the yml)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None, help="output folder (default runs/<algo>_<env>)")
    p.add_argument("--resume", default=None, help="a model .zip to continue training from")
    p.add_argument("--eval-freq", type=int, default=10_000, help="total env steps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=3)
    p.add_argument("--checkpoint-freq", type=int, default=20_000, help="total env steps between checkpoints")
    p.add_argument("--env-kwargs", default="{}", help="JSON dict passed to gym.make")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a hyperparameter (YAML syntax), e.g. --set n_steps=64")
    p.add_argument("--max-minutes", type=float, default=None,
                   help="stop training after this much wall time (the model so far is saved)")
    p.add_argument("--torch-threads", type=int, default=1,
                   help="torch CPU threads for the learner (default 1: small MLPs gain nothing "
                        "from more, and the env workers need the cores)")
    p.add_argument("--no-progress", action="store_true")
    a = p.parse_args(argv)
    if a.timesteps < 1:
        p.error("--timesteps must be >= 1")
    if a.n_envs is not None and a.n_envs < 1:
        p.error("--n-envs must be >= 1")
    if a.max_minutes is not None and not a.max_minutes > 0:
        p.error("--max-minutes must be > 0")
    if a.torch_threads < 1:
        p.error("--torch-threads must be >= 1")
    if a.eval_freq < 1 or a.checkpoint_freq < 1 or a.eval_episodes < 1:
        p.error("--eval-freq, --checkpoint-freq and --eval-episodes must be >= 1")
    return a


def schedule(name, value):
    """A constant, or rl-zoo3's ``lin_<v>``: decays linearly from v to 0 over training."""
    if isinstance(value, str):
        if not value.startswith("lin_"):
            try:
                return float(value)    # YAML 1.1 reads 3e-4 (no dot) as a string
            except ValueError:
                raise SystemExit(f"{name} must be a number or 'lin_<number>', got {value!r}")
        try:
            v0 = float(value[4:])
        except ValueError:
            raise SystemExit(f"{name} must be a number or 'lin_<number>', got {value!r}")
        return _Linear(v0)
    return float(value)


class _Linear:
    """Picklable linear schedule (SB3 passes progress_remaining, 1 -> 0)."""

    def __init__(self, v0):
        self.v0 = v0

    def __call__(self, progress_remaining):
        return progress_remaining * self.v0

    def __repr__(self):
        return f"lin_{self.v0:g}"


def make_env_id(env_id):
    """'module:id' so that fresh worker processes import sph_gym and see its registration."""
    return env_id if ":" in env_id else f"sph_gym:{env_id}"


def main(argv=None, on_evaluation=None):
    """Train as the command line says; ``on_evaluation(metrics)``, if given, is called after
    every evaluation with {"timesteps", "eval_return", "best_eval_return"} (``agents.tune``
    reports these to Ray Tune)."""
    args = parse(argv)
    require_sb3()
    import numpy as np
    import torch
    import yaml
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    torch.set_num_threads(args.torch_threads)
    hp = load_hyperparams(args.algo, args.env)
    for item in args.set:
        if "=" not in item:
            raise SystemExit(f"--set expects KEY=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        hp[k] = yaml.safe_load(v)
    n_envs = int(args.n_envs or hp.pop("n_envs", 1))
    hp.pop("n_envs", None)
    normalize = bool(hp.pop("normalize", False))
    policy = hp.pop("policy", "MlpPolicy")
    if "policy_kwargs" in hp and isinstance(hp["policy_kwargs"], str):
        hp["policy_kwargs"] = eval(hp["policy_kwargs"], {"__builtins__": {}, "dict": dict})  # noqa: S307
    for key in ("learning_rate", "clip_range"):
        if key in hp:
            hp[key] = schedule(key, hp[key])
    wrapper = hp.pop("env_wrapper", None)
    if wrapper is not None:
        from agents.wrappers import Wrap
        try:
            wrapper_class = Wrap(wrapper)
        except ValueError as e:
            raise SystemExit(str(e))
    else:
        wrapper_class = None
    zero_init = bool(hp.pop("zero_init_action", False))
    noise_type = hp.pop("noise_type", None)
    noise_std = float(hp.pop("noise_std", 0.1))
    try:
        env_kwargs = json.loads(args.env_kwargs)
    except json.JSONDecodeError as e:
        raise SystemExit(f"--env-kwargs must be a JSON dict: {e}")
    out = args.out or os.path.join("runs", f"{args.algo}_{args.env.split('/')[-1]}")
    os.makedirs(out, exist_ok=True)
    env_id = make_env_id(args.env)
    # "subproc" (default with n_envs > 1): a process per env, for SPH; "dummy": all in this
    # process, for the linear backend, whose steps are cheaper than a process hop
    vec_kind = hp.pop("vec_env", "subproc" if n_envs > 1 else "dummy")
    if vec_kind not in ("subproc", "dummy"):
        raise SystemExit(f"vec_env must be 'subproc' or 'dummy', got {vec_kind!r}")
    vec_cls = SubprocVecEnv if vec_kind == "subproc" and n_envs > 1 else DummyVecEnv
    vec_kw = {"start_method": "forkserver"} if vec_cls is SubprocVecEnv else None
    env = make_vec_env(env_id, n_envs=n_envs, seed=args.seed, vec_env_cls=vec_cls,
                       vec_env_kwargs=vec_kw, env_kwargs=env_kwargs, wrapper_class=wrapper_class)
    eval_env = make_vec_env(env_id, n_envs=1, seed=args.seed + 10_000, env_kwargs=env_kwargs,
                            wrapper_class=wrapper_class)
    if normalize:
        env = VecNormalize(env, gamma=hp.get("gamma", 0.99))
        eval_env = VecNormalize(eval_env, training=False, norm_reward=False)
    if noise_type == "normal":
        hp["action_noise"] = NormalActionNoise(np.zeros(1), noise_std * np.ones(1))
    elif noise_type is not None:
        raise SystemExit(f"noise_type must be 'normal', got {noise_type!r}")
    Algo = algo_class(args.algo)
    try:
        import tensorboard  # noqa: F401
        tb = os.path.join(out, "tb")
    except ImportError:
        warnings.warn("tensorboard is not installed: no TensorBoard logs (pip install tensorboard)")
        tb = None
    if args.resume:
        if zero_init:
            warnings.warn("zero_init_action applies to a new model only: ignored with --resume")
        model = Algo.load(args.resume, env=env, tensorboard_log=tb)
        if normalize:
            found = [p for p in vecnormalize_candidates(args.resume) if os.path.exists(p)]
            if not found:
                raise SystemExit(f"no VecNormalize statistics found beside {args.resume}")
            env = VecNormalize.load(found[0], env.venv)
            model.set_env(env)
        reset = False
    else:
        model = Algo(policy, env, seed=args.seed, verbose=0, tensorboard_log=tb, **hp)
        if zero_init:
            zero_action_layer(model)
        reset = True
    cbs = []
    if args.max_minutes is not None:
        cbs.append(_WallClockLimit(args.max_minutes * 60.0))
    callbacks = CallbackList(cbs + [
        _FixedSeedEval(args.seed + 10_000, eval_env, n_eval_episodes=args.eval_episodes,
                     eval_freq=max(args.eval_freq // n_envs, 1), best_model_save_path=out,
                     log_path=out, deterministic=True, verbose=0,
                     callback_on_new_best=_SaveVecNormalize(os.path.join(out, BEST_VECNORMALIZE))
                     if normalize else None, on_evaluation=on_evaluation),
        CheckpointCallback(save_freq=max(args.checkpoint_freq // n_envs, 1),
                           save_path=os.path.join(out, "checkpoints"), name_prefix="model",
                           save_vecnormalize=normalize),
    ])
    progress = not args.no_progress and sys.stderr.isatty()
    if progress:
        try:
            import rich  # noqa: F401
            import tqdm  # noqa: F401
        except ImportError:
            progress = False
    write_config(out, args, env_kwargs, model, n_envs, normalize, hp, None, wrapper,
                 zero_init)  # evaluable mid-run
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps, callback=callbacks, progress_bar=progress,
                reset_num_timesteps=reset, tb_log_name=args.algo)
    wall = time.perf_counter() - t0
    model.save(os.path.join(out, "model.zip"))
    if normalize:
        env.save(os.path.join(out, "vecnormalize.pkl"))
    write_config(out, args, env_kwargs, model, n_envs, normalize, hp, wall, wrapper, zero_init)
    print(f"trained {args.algo} on {args.env}: {model.num_timesteps} steps in {wall:.0f} s "
          f"({model.num_timesteps / max(wall, 1e-9):.0f} steps/s); wrote {out}/model.zip")
    env.close()
    eval_env.close()
    return 0


def zero_action_layer(model):
    """Zero the policy's last layer, so that the untrained deterministic action is 0: with a
    residual wrapper, training starts exactly at the base controller (the ``zero_init_action``
    hyperparameter)."""
    import torch
    if hasattr(model.policy, "action_net"):                  # PPO: the Gaussian's mean
        layers = [model.policy.action_net]
    else:                                                    # TD3 / SAC actors (and targets)
        pol = model.policy
        actors = [pol.actor] + ([pol.actor_target] if hasattr(pol, "actor_target") else [])
        layers = [a.mu if isinstance(a.mu, torch.nn.Linear)
                  else [m for m in a.mu if isinstance(m, torch.nn.Linear)][-1] for a in actors]
    with torch.no_grad():
        for layer in layers:
            layer.weight.zero_()
            layer.bias.zero_()


def write_config(out, args, env_kwargs, model, n_envs, normalize, hp, wall_s, wrapper=None,
                 zero_init=False):
    """config.json beside the models: what agents.evaluate needs to rebuild the env.
    Written before training (wall_s null) and again after it."""
    cfg = {"algo": args.algo, "env": args.env, "env_kwargs": env_kwargs, "env_wrapper": wrapper,
           "zero_init_action": zero_init, "seed": args.seed,
           "timesteps": int(model.num_timesteps), "n_envs": n_envs, "normalize": normalize,
           "hyperparams": {k: repr(v) for k, v in hp.items()}, "wall_s": wall_s,
           "max_minutes": args.max_minutes, "torch_threads": args.torch_threads}
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(cfg, f, indent=2)


def _WallClockLimit(seconds):
    from stable_baselines3.common.callbacks import BaseCallback

    class WallClockLimit(BaseCallback):
        """Stops ``learn`` once ``seconds`` of wall time have passed since training began."""

        def _on_training_start(self):
            self.t0 = time.perf_counter()

        def _on_step(self):
            if time.perf_counter() - self.t0 > seconds:
                print(f"--max-minutes reached after {self.num_timesteps} steps: stopping", flush=True)
                return False
            return True

    return WallClockLimit()


def _FixedSeedEval(seed, *args, on_evaluation=None, **kwargs):
    from stable_baselines3.common.callbacks import EvalCallback

    class FixedSeedEval(EvalCallback):
        """EvalCallback on the same episodes every time: the eval env is reseeded before each
        evaluation (a vector env seeds only its first reset, so each evaluation would
        otherwise draw new disturbances and the best model be picked by luck)."""

        def _on_step(self):
            evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
            if evaluating:
                self.eval_env.seed(seed)
            go_on = super()._on_step()
            if evaluating and on_evaluation is not None:
                on_evaluation({"timesteps": int(self.num_timesteps),
                               "eval_return": float(self.last_mean_reward),
                               "best_eval_return": float(self.best_mean_reward)})
            return go_on

    return FixedSeedEval(*args, **kwargs)


def _SaveVecNormalize(path):
    from stable_baselines3.common.callbacks import BaseCallback

    class SaveVecNormalize(BaseCallback):
        """Saves the training env's VecNormalize statistics beside a new best model."""

        def _on_step(self):
            vn = self.model.get_vec_normalize_env()
            if vn is not None:
                vn.save(path)
            return True

    return SaveVecNormalize()


def vecnormalize_candidates(model_path):
    """Where the VecNormalize statistics of a model file are, most specific first."""
    d = os.path.dirname(model_path)
    stem = os.path.splitext(os.path.basename(model_path))[0]       # model_2000_steps
    out = [os.path.join(d, "vecnormalize.pkl")]
    if stem == "best_model":
        out.insert(0, os.path.join(d, BEST_VECNORMALIZE))
    if stem.endswith("_steps"):
        prefix, n = stem.rsplit("_", 2)[0], stem.rsplit("_", 2)[1]
        out.insert(0, os.path.join(d, f"{prefix}_vecnormalize_{n}_steps.pkl"))
    return out


if __name__ == "__main__":
    sys.exit(main())
