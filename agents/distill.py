"""Distil a teacher controller into a neural policy with DAgger (Ross, Gordon & Bagnell 2011).

    python -m agents.distill --env sph_gym/StrokeLimitedAbsorb-v2 --teacher mpc \\
        [--iterations 4] [--episodes 12] [--seed 0] [--env-kwargs '{"dx": 0.03}'] \\
        [--epochs 300] [--out runs/distill_StrokeLimitedAbsorb-v2]

The teacher (a name in ``agents.baselines.BASELINES``; ``mpc`` is ``agents.mpc
.ModelPredictive``, which solves a QP on the linear model at every step) labels every state
the rollouts visit; in iteration i the student acts with probability 1 - 0.5^i (iteration 0
is the teacher alone), so the data come from the states the student itself reaches. After
each iteration the student is refitted on all data so far (mean squared error of its
deterministic action against the teacher's). The student is a Stable-Baselines3 PPO actor
(``MlpPolicy``, ``net_arch`` [64, 64]) with its observation statistics in a VecNormalize file,
saved as ``model.zip`` + ``vecnormalize.pkl`` + ``config.json``: ``agents.evaluate``,
``benchmarks/stroke_limited.py table --model`` and ``agents.train`` (as a starting point) read
it like any trained model. Seeds: episode j of iteration i resets with seed
``seed + 1000 i + j`` (default seed 100000); a seed that would reach the evaluations' held-out
seeds 1000-1999 is refused.
"""
import argparse
import json
import os
import time

import numpy as np

DEFAULT_SEED = 100_000          # away from the evaluations' held-out seeds
EVAL_SEEDS = (1000, 2000)       # the evaluations' seeds (agents.evaluate, the benchmarks): refused


def collect(env, teacher, student, seeds, beta, rng):
    """Roll out the beta-mixture of teacher and student on ``seeds``; returns (obs, teacher
    actions, returns)."""
    X, Y, R = [], [], []
    for s in seeds:
        obs, info = env.reset(seed=int(s))
        teacher.reset(obs, info)
        total = 0.0
        while True:
            a_t = teacher(obs, info)         # the teacher sees (and its filter tracks) every step
            X.append(np.asarray(obs, dtype=np.float32))
            Y.append(float(np.asarray(a_t).reshape(-1)[0]))
            if student is None or rng.random() < beta:
                a = a_t
            else:
                a = student(obs)
            obs, r, term, trunc, info = env.step(a)
            total += r
            if term or trunc:
                break
        R.append(total)
    return np.array(X), np.array(Y, dtype=np.float32), R


def fit(model, vecnorm, X, Y, epochs, lr=1e-3, batch=256, seed=0):
    """Refit the SB3 policy's deterministic action on (X, Y) (observations unnormalised)."""
    import torch
    vecnorm.obs_rms.mean = X.mean(axis=0).astype(np.float64)
    vecnorm.obs_rms.var = np.maximum(X.var(axis=0).astype(np.float64), 1e-8)
    Xn = torch.as_tensor(vecnorm.normalize_obs(X), dtype=torch.float32)
    Yt = torch.as_tensor(Y, dtype=torch.float32)[:, None]
    pol = model.policy
    pol.set_training_mode(True)
    opt = torch.optim.Adam(pol.parameters(), lr=lr)
    g = torch.Generator().manual_seed(seed)
    n = len(Xn)
    loss_v = float("nan")
    for _ in range(epochs):
        perm = torch.randperm(n, generator=g)
        for i in range(0, n, batch):
            idx = perm[i:i + batch]
            mean = pol.get_distribution(Xn[idx]).distribution.mean
            loss = torch.mean((mean - Yt[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
        loss_v = loss.item()
    pol.set_training_mode(False)
    return loss_v


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    from sph_gym import LATEST
    p.add_argument("--env", default=LATEST["StrokeLimitedAbsorb"],
                   help="the env id (default the stroke-limited task's newest version)")
    p.add_argument("--teacher", default="mpc")
    p.add_argument("--iterations", type=int, default=4)
    p.add_argument("--episodes", type=int, default=12, help="episodes per iteration")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED)
    p.add_argument("--env-kwargs", default="{}")
    p.add_argument("--epochs", type=int, default=300)
    p.add_argument("--out", default=None)
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    args = p.parse_args(argv)
    if args.iterations < 1 or args.episodes < 1 or args.epochs < 1:
        raise SystemExit("--iterations, --episodes and --epochs must be >= 1")
    train_seeds = {args.seed + 1000 * i + j for i in range(args.iterations) for j in range(args.episodes)}
    held_out = sorted(train_seeds & set(range(EVAL_SEEDS[0], EVAL_SEEDS[1])))
    if held_out:
        raise SystemExit(f"--seed {args.seed} would train on the evaluations' held-out seeds "
                         f"{held_out[:5]}... ({EVAL_SEEDS[0]}-{EVAL_SEEDS[1] - 1}); use a seed "
                         f"such as the default {DEFAULT_SEED}")
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import sph_gym  # noqa: F401
    from agents.baselines import make_baseline
    torch.set_num_threads(args.threads)
    env_kwargs = json.loads(args.env_kwargs)
    out = args.out or os.path.join("runs", "distill_" + args.env.split("/")[-1])
    os.makedirs(out, exist_ok=True)
    env = gym.make(args.env, **env_kwargs)
    teacher = make_baseline(args.teacher, env)
    venv = DummyVecEnv([lambda: gym.make(args.env, **env_kwargs)])
    vecnorm = VecNormalize(venv, norm_obs=True, norm_reward=False, training=False)
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu",
                policy_kwargs={"net_arch": [64, 64], "log_std_init": -2.5})

    def student(obs):
        a, _ = model.predict(vecnorm.normalize_obs(obs), deterministic=True)
        return a

    rng = np.random.default_rng(args.seed)
    X = np.zeros((0, env.observation_space.shape[0]), dtype=np.float32)
    Y = np.zeros(0, dtype=np.float32)
    log = []
    t0 = time.perf_counter()
    for it in range(args.iterations):
        beta = 0.5 ** it
        seeds = [args.seed + 1000 * it + j for j in range(args.episodes)]
        Xi, Yi, R = collect(env, teacher, None if it == 0 else student, seeds, beta, rng)
        X, Y = np.concatenate([X, Xi]), np.concatenate([Y, Yi])
        loss = fit(model, vecnorm, X, Y, args.epochs, seed=args.seed + it)
        log.append({"iteration": it, "beta": beta, "samples": len(Y), "mean_return": float(np.mean(R)),
                    "mse": loss, "wall_s": time.perf_counter() - t0})
        print(json.dumps(log[-1]), flush=True)
    model.save(os.path.join(out, "model.zip"))
    vecnorm.save(os.path.join(out, "vecnormalize.pkl"))
    cfg = {"algo": "ppo", "env": args.env, "env_kwargs": env_kwargs, "env_wrapper": None,
           "normalize": True, "method": "dagger", "teacher": args.teacher,
           "iterations": args.iterations, "episodes": args.episodes, "seed": args.seed,
           "epochs": args.epochs, "wall_s": time.perf_counter() - t0, "log": log,
           "policy_kwargs": {"net_arch": [64, 64], "log_std_init": -2.5}}
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(cfg, f, indent=2)
    print(f"saved {out}/model.zip ({cfg['wall_s']:.0f} s)")


if __name__ == "__main__":
    main()
