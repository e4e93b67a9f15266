"""Ray scaling: env steps per second aggregated over 1, 2, ... RLlib env runners (one CPU and
one Numba thread each) on a local Ray instance, sampling alone and whole PPO iterations
(sampling plus the learner's update in the driver), beside one plain process stepping the
same environment. Needs the ray extra.

    python benchmarks/ray_scaling.py [--env ID] [--runners 1 2] [--steps-per-runner 400]
                                     [--repeats 3] [--out benchmarks/results]

Each figure is the best of ``--repeats`` (a busy machine only slows a run down). The
environment is the default configuration (fast preset, dx = d/10), whose wave height at the
probe is 4.4 % under Biesel (benchmarks/env_speed.py); the speed-vs-error trade is the solver's,
not Ray's. On a 2-core machine 2 runners share the cores with the driver: the aggregate can
at best double.
"""
import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))


def plain_process(env_id, steps, repeats):
    """Env steps/s of one process stepping the env with a zero action, one Numba thread."""
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    env = gym.make(env_id, threads=1)
    best = 0.0
    for k in range(repeats):
        env.reset(seed=k)
        n, t0 = 0, time.perf_counter()
        while n < steps:
            _, _, term, trunc, _ = env.step(np.zeros(1, np.float32))
            n += 1
            if term or trunc:
                env.reset()
        best = max(best, n / (time.perf_counter() - t0))
    env.close()
    return best


def rllib_rates(env_id, n_runners, steps_per_runner, repeats):
    """(sampling env steps/s, PPO-iteration env steps/s), aggregated over ``n_runners``."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, NUM_ENV_STEPS_SAMPLED

    from agents import cluster
    cluster.register_env(env_id)
    batch = steps_per_runner * n_runners
    cfg = (PPOConfig()
           .environment(env_id, env_config={"env_id": env_id})
           .env_runners(num_env_runners=n_runners, num_cpus_per_env_runner=1,
                        rollout_fragment_length=steps_per_runner)
           .training(train_batch_size_per_learner=batch, minibatch_size=min(batch, 200),
                     num_epochs=1)
           .learners(num_learners=0))
    algo = cfg.build_algo()
    # whole iterations first: the runners' metrics would count the direct sampling below
    algo.train()                                  # warm-up: first resets, first update
    train_best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = algo.train()
        wall = time.perf_counter() - t0
        train_best = max(train_best, r[ENV_RUNNER_RESULTS][NUM_ENV_STEPS_SAMPLED] / wall)
    group = algo.env_runner_group
    sample_best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        eps = group.foreach_env_runner(lambda r: r.sample(num_timesteps=steps_per_runner),
                                       local_env_runner=False)
        wall = time.perf_counter() - t0
        n = sum(sum(len(e) for e in batch_eps) for batch_eps in eps)
        sample_best = max(sample_best, n / wall)
    algo.stop()
    return sample_best, train_best


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", default="sph_gym/WaveMachine-v0")
    p.add_argument("--runners", type=int, nargs="+", default=[1, 2])
    p.add_argument("--steps-per-runner", type=int, default=400)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    a = p.parse_args(argv)
    if min(a.runners) < 1 or a.steps_per_runner < 1 or a.repeats < 1:
        p.error("--runners, --steps-per-runner and --repeats must be >= 1")
    import ray
    import torch

    from agents import cluster
    torch.set_num_threads(1)
    plain = plain_process(a.env, a.steps_per_runner, a.repeats)
    n_cpu = cluster.init(num_cpus=max(os.cpu_count() or 1, max(a.runners)))
    rows = []
    for n in a.runners:
        s, t = rllib_rates(a.env, n, a.steps_per_runner, a.repeats)
        rows.append({"env_runners": n, "sampling_steps_per_s": s, "ppo_iteration_steps_per_s": t})
        print(f"{n} env runner(s): sampling {s:.1f} env steps/s, PPO iterations {t:.1f}",
              flush=True)
    ray.shutdown()
    base = rows[0]["sampling_steps_per_s"]
    lines = [f"# Ray scaling: {a.env}, RLlib env runners (1 CPU, 1 Numba thread each)", "",
             f"`python benchmarks/ray_scaling.py --runners {' '.join(map(str, a.runners))} "
             f"--steps-per-runner {a.steps_per_runner} --repeats {a.repeats}`, best of "
             f"{a.repeats}, {os.cpu_count()} cores, Ray {ray.__version__}. One plain process "
             f"(gym.make, zero action, 1 thread): **{plain:.1f} env steps/s**. Default env "
             f"configuration (fast preset: wave height 4.4 % under Biesel at the probe).", "",
             "| env runners | sampling, env steps/s | vs 1 runner | PPO iterations (sample + "
             "learn), env steps/s |", "|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['env_runners']} | {r['sampling_steps_per_s']:.1f} | "
                     f"{r['sampling_steps_per_s'] / base:.2f}x | "
                     f"{r['ppo_iteration_steps_per_s']:.1f} |")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "ray_scaling.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(a.out, "ray_scaling.json"), "w") as f:
        json.dump({"plain_process_steps_per_s": plain, "rows": rows, "cpus": n_cpu}, f, indent=2)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
