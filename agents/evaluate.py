"""Evaluate a trained agent against the scripted baselines on the same seeds.

    python -m agents.evaluate --model PATH [--episodes N] [--seed S] [--out DIR] [--no-video]

The model is an SB3 .zip (agents.train) or an RLlib checkpoint folder (agents.rllib: its
deterministic action). Reads config.json (and vecnormalize.pkl, if any) beside the model (and wraps the model's env
as training did, e.g. a residual on the linear absorber), runs N episodes of the
model and of the baselines (WaveMachine: Biesel sine and zero action; WaveAbsorb: linear
absorber and zero action) on seeds S..S+N-1, prints mean +- std returns (and, where the env
reports ``info["steady_state"]`` -- WaveMachine -- the steady-state score: the mean reward over
the steps once the wave has arrived and the reward's window has filled), and writes a
comparison plot (PNG), the returns and steady-state scores (CSV: policy, seed, return,
steady_state_score, the last empty where there is none), the training curve (PNG, from EvalCallback's
evaluations.npz beside the model) and a video of the model's first episode.
"""
import argparse
import csv
import json
import os
import sys

from agents import require_sb3


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m agents.evaluate", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", required=True,
                   help="an SB3 model .zip of agents.train, or agents.rllib's checkpoint folder")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--out", default=None, help="default: the model's folder")
    p.add_argument("--no-video", action="store_true")
    p.add_argument("--env-kwargs", default="{}",
                   help="JSON dict over the training env's kwargs (e.g. '{\"backend\": \"sph\"}' "
                        "for a model trained on the linear backend, '{\"dx\": 0.01}')")
    a = p.parse_args(argv)
    if a.episodes < 1:
        p.error("--episodes must be >= 1")
    try:
        a.env_kwargs = json.loads(a.env_kwargs)
    except json.JSONDecodeError as e:
        p.error(f"--env-kwargs must be a JSON dict: {e}")
    if not isinstance(a.env_kwargs, dict):
        p.error(f"--env-kwargs must be a JSON dict, got {a.env_kwargs!r}")
    a.model = a.model.rstrip(os.sep) or os.sep       # a checkpoint folder given as DIR/
    if not os.path.exists(a.model):
        p.error(f"--model {a.model} does not exist")
    return a


class ModelPolicy:
    """A saved SB3 model as a baseline-style policy (obs normalised as in training)."""

    def __init__(self, model, vecnorm=None):
        self.model, self.vecnorm = model, vecnorm

    def reset(self, obs=None, info=None):
        pass

    def __call__(self, obs, info):
        o = obs if self.vecnorm is None else self.vecnorm.normalize_obs(obs)
        action, _ = self.model.predict(o, deterministic=True)
        return action


def load_agent(model_path):
    """A saved model (an SB3 zip, or an agents.rllib checkpoint folder) as a policy, with its
    run's config.json: (policy, cfg, cfg_path). The policy normalises observations as in
    training; it acts on the env wrapped as ``cfg["env_wrapper"]`` says (``wrap_for``)."""
    import pickle
    from agents.registry import algo_class
    folder = os.path.dirname(os.path.abspath(model_path))
    # beside the model, or one up for a checkpoint in <run>/checkpoints/
    cands = [os.path.join(folder, "config.json"), os.path.join(os.path.dirname(folder), "config.json")]
    cfg_path = next((c for c in cands if os.path.exists(c)), None)
    if cfg_path is None:
        raise SystemExit(f"no config.json beside {model_path} or in its run folder: it records "
                         f"the algorithm and env")
    with open(cfg_path) as f:
        cfg = json.load(f)
    if cfg.get("framework") == "rllib":       # a checkpoint folder of agents.rllib
        from agents.cluster import require_ray
        from agents.rllib import RLlibPolicy
        require_ray()
        try:
            agent = RLlibPolicy(model_path)
        except ValueError as e:
            raise SystemExit(str(e))
    else:
        require_sb3()
        agent = ModelPolicy(algo_class(cfg["algo"]).load(model_path, device="cpu"))
    if cfg.get("normalize"):
        from agents.train import vecnormalize_candidates
        found = [p for p in vecnormalize_candidates(os.path.abspath(model_path)) if os.path.exists(p)]
        if not found:
            raise SystemExit(f"{model_path} was trained with VecNormalize but no statistics were "
                             f"found beside it (looked for "
                             f"{[os.path.basename(p) for p in vecnormalize_candidates(model_path)]})")
        with open(found[0], "rb") as f:
            vecnorm = pickle.load(f)
        vecnorm.training = False
        agent.vecnorm = vecnorm
    return agent, cfg, cfg_path


def wrap_for(cfg, env):
    """``env`` wrapped as the model of ``cfg`` (its run's config.json) acted in training."""
    from agents.wrappers import apply
    spec = cfg.get("env_wrapper")
    return apply(env, spec) if spec is not None else env


def main(argv=None):
    args = parse(argv)
    import gymnasium as gym
    import numpy as np
    import sph_gym  # noqa: F401
    from agents.baselines import rollout, steady_state_score
    from agents.registry import make_baselines
    folder = os.path.dirname(os.path.abspath(args.model))
    agent, cfg, cfg_path = load_agent(args.model)
    out = args.out or folder
    os.makedirs(out, exist_ok=True)
    env_id = cfg["env"]
    kw = dict(cfg.get("env_kwargs", {}))
    # a policy-transfer run: the model's env with some settings changed (a finer dx, SPH
    # instead of the linear backend it was trained on)
    kw.update(args.env_kwargs)
    env = gym.make(env_id, **kw)
    from agents.wrappers import apply
    spec = cfg.get("env_wrapper")
    try:
        model_env = wrap_for(cfg, gym.make(env_id, **kw)) if spec is not None else env
    except ValueError as e:
        raise SystemExit(f"{cfg_path}: {e}")
    baselines = make_baselines(env_id, env)
    policies = {f"{cfg['algo']}": agent, **baselines}
    if spec is not None:
        print(f"the model acts through {spec} (as in training); the baselines act directly")
    returns = {name: [] for name in policies}
    # the steady-state score (mean reward once the wave is there, WaveMachine's
    # info["steady_state"]; NaN for envs without it or episodes that end before it)
    steady = {name: [] for name in policies}
    for name, pol in policies.items():
        for ep in range(args.episodes):
            R, S = steady_state_score(model_env if name == cfg["algo"] else env, pol, seed=args.seed + ep)
            returns[name].append(R)
            steady[name].append(S)
    with open(os.path.join(out, "evaluation.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "seed", "return", "steady_state_score"])
        for name, rs in returns.items():
            for ep, R in enumerate(rs):
                S = steady[name][ep]
                w.writerow([name, args.seed + ep, f"{R:.4f}", "" if np.isnan(S) else f"{S:.6f}"])
    for name, rs in returns.items():
        ss = np.asarray(steady[name])
        extra = (f"; steady-state score {np.mean(ss):.4f} +- {np.std(ss):.4f}"
                 if not np.isnan(ss).any() else "")
        print(f"{name:>16}: return {np.mean(rs):8.2f} +- {np.std(rs):6.2f} over {len(rs)} episodes{extra}")
    _plot(os.path.join(out, "evaluation.png"), returns, env_id)
    curve = os.path.join(folder, "evaluations.npz")
    if os.path.exists(curve):
        # the baselines on the training-time evaluation's own episodes (agents.train reseeds
        # its eval env with seed + 10000 before every evaluation), so the curve compares like
        # with like
        with np.load(curve) as f:
            n_eval = f["results"].shape[1]
        eval_returns = {}
        for name, pol in baselines.items():
            eval_returns[name] = [rollout(env, pol, seed=cfg.get("seed", 0) + 10_000 if k == 0 else None)[0]
                                  for k in range(n_eval)]
        _plot_curve(os.path.join(out, "training_curve.png"), curve, eval_returns, env_id)
    if not args.no_video:
        from solver.io import write_video
        venv = apply(gym.make(env_id, render_mode="rgb_array", **kw), spec)
        frames = []
        rollout(venv, policies[cfg["algo"]], seed=args.seed,
                record=lambda e, o, i: frames.append(e.render()))
        write_video(os.path.join(out, "evaluation.mp4"), frames, fps=venv.metadata["render_fps"])
    print(f"wrote {out}/evaluation.csv, evaluation.png" + ("" if args.no_video else ", evaluation.mp4"))
    return 0


def _plot(path, returns, env_id):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    names = list(returns)
    m = [np.mean(returns[n]) for n in names]
    s = [np.std(returns[n]) for n in names]
    fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
    ax.bar(names, m, yerr=s, color=["C0"] + ["C7"] * (len(names) - 1), capsize=4)
    ax.set_ylabel("episode return")
    ax.set_title(f"{env_id}: trained agent vs baselines (same seeds)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_curve(path, npz, baseline_returns, env_id):
    """EvalCallback's log (mean evaluation return against env steps), with the baselines'
    means on the same episodes as lines; a baseline far below the rest is named, off scale."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    with np.load(npz) as f:
        steps, res = f["timesteps"], f["results"]
    agent = res.mean(axis=1)
    means = {name: float(np.mean(rs)) for name, rs in baseline_returns.items()}
    near = [m for m in means.values() if m > agent.min() - 3 * max(np.ptp(agent), 0.5)]
    lo = min([agent.min()] + near)
    hi = max([agent.max()] + near)
    pad = 0.15 * max(hi - lo, 0.2)
    fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
    ax.plot(steps, agent, "o-", label="agent (training-time evaluation)")
    for k, (name, m) in enumerate(means.items()):
        if lo - pad <= m <= hi + pad:
            ax.axhline(m, color=f"C{k + 1}", ls="--", label=f"{name} ({m:.2f})")
        else:
            ax.plot([], [], color=f"C{k + 1}", ls="--", label=f"{name} ({m:.1f}, off scale)")
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("environment steps")
    ax.set_ylabel(f"mean return, {res.shape[1]} episodes")
    ax.set_title(f"{env_id}: the same episodes at every evaluation", fontsize=10)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
