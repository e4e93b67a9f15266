"""Ray (the ``ray`` extra): Numba inside Ray workers, a local Tune sweep of agents.train, and
RLlib training and evaluation. Skipped where Ray is not installed; CI runs this file in a
second environment with the ``ray`` extra (and the gymnasium that ray[rllib] pins)."""
import csv
import json
import os
import shlex
import tempfile

import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")
pytest.importorskip("optuna")

from agents import cluster  # noqa: E402

ENV = "sph_gym/WaveMachine-v0"
SHORT = {"episode_seconds": 1.0}          # 20-step episodes


def numba_cache():
    """The test session's Numba cache (warm after the first compile) as the workers' cache."""
    return os.environ.get("NUMBA_CACHE_DIR") or os.path.join(tempfile.gettempdir(),
                                                             "sph_gym_numba_cache")


@pytest.fixture(scope="module")
def local_ray():
    cluster.init(num_cpus=2, numba_cache=numba_cache())
    yield
    ray.shutdown()


def test_workers_get_threads_from_their_cpus_and_share_one_node_cache(local_ray):
    """The first test of CI's Ray stage, so there it meets a cold cache: without the build
    lock both workers would compile at once (tens of seconds each)."""
    @ray.remote
    class Worker:
        def build(self):
            env = cluster.make_env(ENV, SHORT)
            first = env.unwrapped.first_call_seconds
            again = cluster.make_env(ENV, SHORT).unwrapped.first_call_seconds
            return dict(cluster.worker_settings(), env_threads=env.unwrapped.numba_threads(),
                        first_call_s=first, second_build_first_call_s=again)

    # a local instance listens on the loopback address only
    assert {n["NodeManagerAddress"] for n in ray.nodes()} == {"127.0.0.1"}
    one = [Worker.options(num_cpus=1).remote() for _ in range(2)]
    got = ray.get([w.build.remote() for w in one])
    for s in got:
        assert s["assigned_cpus"] == 1.0 and s["worker_threads"] == 1
        assert s["numba_threads"] == 1 and s["env_threads"] == 1
        assert s["numba_cache_dir"] == numba_cache()
        # compiled once per worker: a second env in the same process reuses the machine code
        assert s["second_build_first_call_s"] < 2.0
    assert got[0]["pid"] != got[1]["pid"]
    # the two workers built at once, one after the other under the node's lock: at most one
    # compiled, the other loaded the cache the first wrote (compiling takes tens of seconds)
    assert min(s["first_call_s"] for s in got) < 5.0, got
    assert os.path.exists(os.path.join(numba_cache(), cluster.LOCK_NAME))
    for w in one:
        ray.kill(w)
    two = Worker.options(num_cpus=2).remote()
    s = ray.get(two.build.remote())
    assert s["assigned_cpus"] == 2.0 and s["numba_threads"] == 2 and s["env_threads"] == 2
    ray.kill(two)


def test_env_kwargs_may_not_set_threads_in_a_worker():
    with pytest.raises(ValueError, match="threads"):
        cluster.make_env(ENV, {"threads": 2})


def test_tune_sweep_of_two_trials_writes_its_summary(tmp_path):
    from agents import train, tune
    space = tmp_path / "space.yml"
    space.write_text(f"{ENV}:\n  learning_rate: {{loguniform: [1.0e-5, 1.0e-3]}}\n"
                     f"  gamma: {{choice: [0.95, 0.99]}}\n")
    out = tmp_path / "sweep"
    rc = tune.main(["--algo", "ppo", "--env", ENV, "--samples", "2", "--timesteps", "64",
                    "--eval-freq", "32", "--eval-episodes", "1", "--space", str(space),
                    "--set", "n_steps=32", "--set", "batch_size=16", "--set", "n_epochs=1",
                    "--env-kwargs", json.dumps(SHORT), "--num-cpus", "2",
                    "--cpus-per-trial", "1", "--numba-cache", numba_cache(), "--out", str(out)])
    assert rc == 0
    with open(out / "summary.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 and {r["status"] for r in rows} == {"finished"}
    # as seen on the thread that stepped the trial's envs (Tune runs a trial in a thread)
    assert {r["numba_threads"] for r in rows} == {"1"}
    assert [int(r["timesteps"]) for r in rows] == [64, 64]
    assert float(rows[0]["best_eval_return"]) >= float(rows[1]["best_eval_return"])
    for r in rows:
        assert 1e-5 <= float(r["learning_rate"]) <= 1e-3 and float(r["gamma"]) in (0.95, 0.99)
        trial = out / "trials" / r["trial"]
        cfg = json.loads((trial / "config.json").read_text())     # an ordinary agents.train run
        assert cfg["timesteps"] >= 64 and cfg["env_kwargs"]["threads"] == 1
        assert float(cfg["hyperparams"]["gamma"]) == float(r["gamma"])
        assert (trial / "model.zip").exists() and (trial / "evaluations.npz").exists()
    assert "| trial |" in (out / "summary.md").read_text()
    best = json.loads((out / "best.json").read_text())
    assert best["trial"] == rows[0]["trial"]
    # the printed command is a valid agents.train command line with the best settings
    argv = shlex.split(best["command"])
    assert argv[:3] == ["python", "-m", "agents.train"]
    a = train.parse(argv[3:])
    import yaml
    sets = dict(s.split("=", 1) for s in a.set)
    assert yaml.safe_load(sets["learning_rate"]) == pytest.approx(best["config"]["learning_rate"],
                                                                  rel=1e-6)
    assert yaml.safe_load(sets["gamma"]) == best["config"]["gamma"]
    assert yaml.safe_load(sets["n_steps"]) == 32
    assert a.n_envs == 1 and json.loads(a.env_kwargs) == SHORT        # as the trials ran


RLLIB_SMALL = {
    # learning rate 0: the zero-initialised residual policy stays exactly the Biesel sine
    "ppo": ["training.train_batch_size_per_learner=40", "training.minibatch_size=20",
            "training.num_epochs=1", "training.lr=0.0"],
    "sac": ["training.num_steps_sampled_before_learning_starts=20",
            "training.train_batch_size_per_learner=16",
            "reporting.min_sample_timesteps_per_iteration=40"],
}


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_rllib_one_iteration_checkpoint_and_evaluation(algo, tmp_path):
    from agents import rllib
    out = tmp_path / "rl"
    sets = [a for s in RLLIB_SMALL[algo] for a in ("--set", s)]
    rc = rllib.main(["--algo", algo, "--env", ENV, "--num-env-runners", "1", "--timesteps",
                     "40", "--env-kwargs", json.dumps(SHORT), "--num-cpus", "2",
                     "--eval-episodes", "2", "--numba-cache", numba_cache(), "--out", str(out)]
                    + sets)
    assert rc == 0
    with open(out / "progress.csv") as f:
        progress = list(csv.DictReader(f))
    assert len(progress) == 1 and int(progress[0]["env_steps"]) >= 40
    assert float(progress[0]["env_steps_per_s"]) > 0
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["framework"] == "rllib" and cfg["timesteps"] >= 40
    assert cfg["env_runner_numba_threads"] == [1]      # read on the runner's stepping thread
    from agents.registry import baseline_names
    with open(out / "evaluation.csv") as f:
        ev = list(csv.DictReader(f))
    # the agent beside the env's baselines, on the same seeds as agents.evaluate's default
    assert {(r["policy"], int(r["seed"])) for r in ev} == {
        (p, s) for p in (algo, *baseline_names("sph_gym/WaveMachine-v0")) for s in (1000, 1001)}
    if algo == "ppo":       # zero_init_action (rllib_ppo.yml) and lr 0: the agent is the base
        by = {(r["policy"], r["seed"]): float(r["return"]) for r in ev}
        for seed in ("1000", "1001"):
            assert by[("ppo", seed)] == pytest.approx(by[("biesel_sine", seed)], abs=1e-4)
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.wrappers import apply
    pol = rllib.RLlibPolicy(str(out / "checkpoint"))
    env = apply(gym.make(ENV, **SHORT), cfg["env_wrapper"])      # None for SAC: unwrapped
    obs, info = env.reset(seed=3)
    a = pol(obs, info)
    assert a.shape == (1,) and np.all(np.abs(a) <= 1.0)
    assert np.array_equal(a, pol(obs, info))           # deterministic


def test_tune_refuses_what_it_would_ignore(tmp_path):
    from agents import tune
    space = tmp_path / "space.yml"
    space.write_text(f"{ENV}:\n  n_envs: {{choice: [1, 2]}}\n")
    base = ["--algo", "ppo", "--env", ENV, "--out", str(tmp_path / "o")]
    with pytest.raises(SystemExit, match="n_envs cannot be searched"):
        tune.main(base + ["--space", str(space)])
    with pytest.raises(SystemExit, match="give n_envs once"):
        tune.main(base + ["--n-envs", "2", "--set", "n_envs=1"])
    with pytest.raises(SystemExit, match=r"--cpus-per-trial \(1\) must be >= the trial's n_envs"):
        tune.main(base + ["--n-envs", "2", "--cpus-per-trial", "1"])
