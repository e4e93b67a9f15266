"""Training smoke tests (each algorithm), save/load, evaluation, sine rollout script."""
import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("stable_baselines3")

SMALL = {
    "ppo": ["--set", "n_steps=32", "--set", "batch_size=16", "--set", "n_epochs=1"],
    "sac": ["--set", "learning_starts=16", "--set", "batch_size=16", "--set", "buffer_size=1000",
            "--set", "gradient_steps=1", "--set", "train_freq=4"],
    "td3": ["--set", "learning_starts=16", "--set", "batch_size=16", "--set", "buffer_size=1000",
            "--set", "gradient_steps=1", "--set", "train_freq=4"],
}
ENV_KW = json.dumps({"episode_seconds": 1.0})


def run(args, timeout=900):
    r = subprocess.run([sys.executable, "-m"] + args, capture_output=True, text=True,
                       timeout=timeout)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-4000:]
    return r.stdout


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_train_smoke_save_load_evaluate(algo, tmp_path):
    out = tmp_path / algo
    stdout = run(["agents.train", "--algo", algo, "--env", "sph_gym/WaveMachine-v0",
                  "--timesteps", "64", "--n-envs", "1", "--out", str(out), "--eval-freq", "40",
                  "--eval-episodes", "1", "--checkpoint-freq", "32", "--env-kwargs", ENV_KW,
                  "--no-progress"] + SMALL[algo])
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["algo"] == algo and cfg["timesteps"] >= 64 and cfg["wall_s"] > 0
    assert f"trained {algo} on sph_gym/WaveMachine-v0: {cfg['timesteps']} steps" in stdout
    assert (out / "model.zip").exists()
    assert (out / "evaluations.npz").exists()              # EvalCallback ran
    assert any((out / "checkpoints").iterdir())            # CheckpointCallback ran
    if algo == "ppo":                                      # VecNormalize saved beside the model
        assert (out / "vecnormalize.pkl").exists()
        assert (out / "best_vecnormalize.pkl").exists()     # the stats best_model.zip used
        # resume from a checkpoint
        ck = sorted(p for p in (out / "checkpoints").iterdir() if p.suffix == ".zip")[0]
        run(["agents.train", "--algo", algo, "--env", "sph_gym/WaveMachine-v0", "--timesteps",
             "32", "--n-envs", "1", "--out", str(tmp_path / "resumed"), "--resume", str(ck),
             "--env-kwargs", ENV_KW, "--no-progress"] + SMALL[algo])
    run(["agents.evaluate", "--model", str(out / "model.zip"), "--episodes", "1", "--no-video"])
    assert (out / "evaluation.png").exists()
    # the CSV holds the agent and each registered baseline on the same seed, and a baseline's
    # return is what a direct rollout of that seed gives
    import csv

    import gymnasium as gym

    import sph_gym  # noqa: F401
    from agents.baselines import Zero, rollout
    from agents.registry import baseline_names
    with open(out / "evaluation.csv") as f:
        rows = {r["policy"]: (int(r["seed"]), float(r["return"])) for r in csv.DictReader(f)}
    assert set(rows) == {algo, *baseline_names("sph_gym/WaveMachine-v0")}
    R0, *_ = rollout(gym.make("sph_gym/WaveMachine-v0", episode_seconds=1.0), Zero(), seed=1000)
    assert rows["zero"] == (1000, pytest.approx(R0, abs=1e-4))
    if algo == "ppo":
        # the steady-state score beside the return: empty where a 1 s episode ends before the
        # wave arrives, and over a 5 s episode (the tuned sine's wave reaches the probe and the
        # window fills within it) what agents.baselines.steady_state_score gives for the seed
        from agents.baselines import make_baseline, steady_state_score
        with open(out / "evaluation.csv") as f:
            assert all(r["steady_state_score"] == "" for r in csv.DictReader(f))
        ev5 = tmp_path / "ev5"
        stdout = run(["agents.evaluate", "--model", str(out / "model.zip"), "--episodes", "1",
                      "--no-video", "--out", str(ev5), "--env-kwargs", '{"episode_seconds": 5.0}'])
        assert "steady-state score" in stdout
        with open(ev5 / "evaluation.csv") as f:
            got = {r["policy"]: (float(r["return"]), float(r["steady_state_score"])) for r in csv.DictReader(f)}
        env5 = gym.make("sph_gym/WaveMachine-v0", episode_seconds=5.0)
        R5, S5 = steady_state_score(env5, make_baseline("tuned_biesel", env5), seed=1000)
        assert got["tuned_biesel"] == (pytest.approx(R5, abs=1e-4), pytest.approx(S5, abs=1e-6))
        assert -1.01 <= S5 <= 0 and got["zero"][1] < S5 - 0.3    # no wave: the reward's floor
        sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "benchmarks"))
        from paired_returns import paired
        paired(str(ev5 / "evaluation.csv"), "tuned_biesel", "steady_state_score")
        with pytest.raises(SystemExit, match="has no steady_state_score"):
            paired(str(out / "evaluation.csv"), "tuned_biesel", "steady_state_score")


def test_sine_script(tmp_path):
    out = tmp_path / "sine"
    stdout = run(["agents.sine", "--seconds", "2.0", "--out", str(out), "--height", "0.025",
                  "--target-period", "1.0"])
    line = [l for l in stdout.splitlines() if l.startswith("episode 0")][0]
    assert "return=" in line and "Biesel H=" in line
    files = os.listdir(out)
    assert {"ep00_probe.csv", "ep00_elevation.png", "ep00.mp4"} <= set(files)


def test_sine_script_bad_args():
    r = subprocess.run([sys.executable, "-m", "agents.sine", "--period", "1.0"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and "--stroke" in r.stderr


def test_lin_schedule_and_bad_schedule():
    from agents.train import schedule
    lr = schedule("learning_rate", "lin_3e-4")
    assert lr(1.0) == pytest.approx(3e-4) and lr(0.5) == pytest.approx(1.5e-4) and lr(0.0) == 0.0
    assert schedule("learning_rate", 1e-3) == 1e-3
    assert schedule("learning_rate", "3e-4") == 3e-4        # as YAML reads --set learning_rate=3e-4
    with pytest.raises(SystemExit, match="learning_rate"):
        schedule("learning_rate", "cosine_3e-4")


def test_train_stops_at_max_minutes(tmp_path):
    """--max-minutes ends learn() early (here after the first rollout) and still saves."""
    out = tmp_path / "limited"
    stdout = run(["agents.train", "--algo", "ppo", "--env", "sph_gym/WaveMachine-v0",
                  "--timesteps", "100000", "--n-envs", "1", "--out", str(out),
                  "--max-minutes", "0.001", "--env-kwargs", ENV_KW, "--no-progress"]
                 + SMALL["ppo"])
    assert "--max-minutes reached" in stdout
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["timesteps"] < 1000 and (out / "model.zip").exists()


def test_residual_wrapper_zero_correction_is_the_base():
    """ResidualAction with a zero correction replays the linear absorber exactly (same seed,
    same return to round-off), a full correction moves the wall differently, the base's command
    is appended to the observation, and a bad scale or base is rejected by name."""
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.baselines import LinearAbsorber, Zero, rollout
    from agents.wrappers import ResidualAction, resolve
    kw = {"episode_seconds": 1.5}
    env = gym.make("sph_gym/WaveAbsorb-v0", **kw)
    R_base, *_ = rollout(env, LinearAbsorber(env), seed=3)
    wrapped = ResidualAction(gym.make("sph_gym/WaveAbsorb-v0", **kw), base="linear_absorber",
                             scale=0.3)
    assert wrapped.observation_space.shape[0] == env.observation_space.shape[0] + 1
    obs, info = wrapped.reset(seed=3)
    assert obs.shape == wrapped.observation_space.shape
    R_zero, n, info = rollout(wrapped, Zero(), seed=3)
    assert R_zero == pytest.approx(R_base, rel=1e-9, abs=1e-9)
    assert info["action"] == pytest.approx(info["base_action"])
    class FullCorrection(Zero):
        def __call__(self, obs, info):
            return np.ones(1, dtype=np.float32)

    R_push, *_ = rollout(wrapped, FullCorrection(), seed=3)
    assert abs(R_push - R_base) > 0.05 * abs(R_base)
    with pytest.raises(ValueError, match="scale"):
        ResidualAction(env, scale=0.0)
    with pytest.raises(ValueError, match="base"):
        ResidualAction(env, base="pid")
    with pytest.raises(ValueError, match="kind"):
        ResidualAction(env, kind="mul")
    # kind="gain": a full correction doubles the absorber's gain
    gained = ResidualAction(gym.make("sph_gym/WaveAbsorb-v0", **kw), scale=1.0, kind="gain")
    R_gain, *_ = rollout(gained, FullCorrection(), seed=3)
    R_double, *_ = rollout(env, LinearAbsorber(env, gain=2.0), seed=3)
    assert R_gain == pytest.approx(R_double, rel=1e-9)
    with pytest.raises(ValueError, match="env_wrapper"):
        resolve({"agents.wrappers.Nope": {}})
    # a list of wrappers applies in order: residual, then 3 stacked frames
    from agents.wrappers import apply
    stacked = apply(gym.make("sph_gym/WaveAbsorb-v0", **kw),
                    [{"agents.wrappers.ResidualAction": {"scale": 0.3}},
                     {"gymnasium.wrappers.FrameStackObservation": {"stack_size": 3}}])
    obs, _ = stacked.reset(seed=3)
    assert obs.shape == (3, wrapped.observation_space.shape[0])


def test_train_and_evaluate_with_env_wrapper(tmp_path):
    """An env_wrapper hyperparameter wraps the training envs, is recorded in config.json, and
    evaluate wraps the model's env the same way (the absorber baseline runs unwrapped)."""
    out = tmp_path / "residual"
    spec = 'env_wrapper={"agents.wrappers.ResidualAction": {"base": "linear_absorber", "scale": 0.2}}'
    kw = json.dumps({"episode_seconds": 1.0})
    run(["agents.train", "--algo", "td3", "--env", "sph_gym/WaveAbsorb-v0", "--timesteps", "48",
         "--n-envs", "1", "--out", str(out), "--eval-freq", "40", "--eval-episodes", "1",
         "--env-kwargs", kw, "--no-progress", "--set", spec] + SMALL["td3"])
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["env_wrapper"] == {"agents.wrappers.ResidualAction":
                                  {"base": "linear_absorber", "scale": 0.2}}
    ev = run(["agents.evaluate", "--model", str(out / "model.zip"), "--episodes", "1",
              "--no-video"])
    assert "td3" in ev and "linear_absorber" in ev


def test_evaluations_use_the_same_episodes(tmp_path):
    """Before learning starts the actor does not change, so two evaluations on the same
    (reseeded) episodes give the same return; unseeded they would draw new disturbances."""
    import numpy as np
    out = tmp_path / "fixed"
    run(["agents.train", "--algo", "td3", "--env", "sph_gym/WaveAbsorb-v0", "--timesteps", "80",
         "--n-envs", "1", "--out", str(out), "--eval-freq", "40", "--eval-episodes", "1",
         "--env-kwargs", ENV_KW, "--no-progress", "--set", "learning_starts=1000",
         "--set", "buffer_size=1000"])
    with np.load(out / "evaluations.npz") as f:
        res = f["results"]
    assert res.shape[0] == 2 and res[0, 0] == pytest.approx(res[1, 0], rel=1e-12)


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_zero_init_action_starts_at_the_base(algo):
    """zero_init_action: the untrained deterministic policy outputs 0 (no correction), where
    default initialisation gives a small random action."""
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.registry import algo_class
    from agents.train import zero_action_layer
    from agents.wrappers import ResidualAction
    env = ResidualAction(gym.make("sph_gym/WaveAbsorb-v0", episode_seconds=0.5))
    obs, _ = env.reset(seed=1)
    kw = {} if algo == "ppo" else {"buffer_size": 100}
    model = algo_class(algo)("MlpPolicy", env, seed=1, **kw)
    zero_action_layer(model)
    rng = np.random.default_rng(0)
    for o in [obs] + [rng.uniform(-1, 1, obs.shape).astype(np.float32) for _ in range(3)]:
        assert model.predict(o, deterministic=True)[0][0] == 0.0


@pytest.mark.parametrize("env_id,base", [("sph_gym/WaveAbsorb-v0", "linear_absorber"),
                                         ("sph_gym/WaveMachine-v0", "biesel_sine")])
def test_ppo_yml_is_the_residual_gain_agent(tmp_path, env_id, base):
    """Both PPO entries train through the residual-gain wrapper on their baseline with gSDE
    and a zero-initialised action (the configurations behind the README's figures), record
    that in config.json, and evaluate through the same wrapper."""
    out = tmp_path / "ppo"
    run(["agents.train", "--algo", "ppo", "--env", env_id, "--timesteps", "64",
         "--out", str(out), "--eval-freq", "64", "--eval-episodes", "1", "--env-kwargs", ENV_KW,
         "--no-progress"] + SMALL["ppo"])
    cfg = json.loads((out / "config.json").read_text())
    wrapper = cfg["env_wrapper"]["agents.wrappers.ResidualAction"]
    assert wrapper["kind"] == "gain" and wrapper["base"] == base
    assert cfg["hyperparams"]["use_sde"] == "True" and cfg["n_envs"] == 1
    assert cfg["zero_init_action"] is True
    ev = run(["agents.evaluate", "--model", str(out / "best_model.zip"), "--episodes", "1",
              "--no-video"])
    assert "acts through" in ev and base in ev


def test_stroke_limited_trains_on_the_linear_backend_and_transfers_to_sph(tmp_path):
    """The StrokeLimitedAbsorb-v0 PPO entry: eight linear-backend envs in one process, a
    residual on the tuned absorber; evaluate with --env-kwargs runs the same model in SPH
    (a policy-transfer run), beside the env's baselines on the same seeds."""
    import csv

    import gymnasium as gym

    import sph_gym  # noqa: F401
    from agents.baselines import TunedAbsorber, rollout
    out = tmp_path / "sl"
    env_id = "sph_gym/StrokeLimitedAbsorb-v0"
    run(["agents.train", "--algo", "ppo", "--env", env_id, "--timesteps", "256", "--out", str(out),
         "--eval-freq", "256", "--eval-episodes", "1", "--no-progress",
         "--env-kwargs", json.dumps({"backend": "linear", "episode_seconds": 1.0})] + SMALL["ppo"])
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["n_envs"] == 8 and cfg["env_kwargs"]["backend"] == "linear"
    assert cfg["env_wrapper"]["agents.wrappers.ResidualAction"]["base"] == "tuned_absorber"
    ev = run(["agents.evaluate", "--model", str(out / "best_model.zip"), "--episodes", "1",
              "--no-video", "--env-kwargs", json.dumps({"backend": "sph"})])
    assert "tuned_absorber" in ev
    with open(out / "evaluation.csv") as f:
        rows = {r["policy"]: float(r["return"]) for r in csv.DictReader(f)}
    assert set(rows) == {"ppo", "tuned_absorber", "linear_absorber", "zero"}
    env = gym.make(env_id, episode_seconds=1.0)            # SPH, as the transfer run
    R, *_ = rollout(env, TunedAbsorber(env), seed=1000)
    assert rows["tuned_absorber"] == pytest.approx(R, abs=1e-4)


def test_distill_imitates_its_teacher_and_loads_like_a_trained_model(tmp_path):
    """agents.distill (DAgger) on the linear backend with the tuned absorber as a cheap
    teacher: the saved student loads through agents.evaluate's load_agent and, on a held-out
    seed, acts like its teacher (commands within 0.05 of max_speed rms, return within 5 %)."""
    import gymnasium as gym
    import numpy as np

    import sph_gym  # noqa: F401
    from agents.baselines import TunedAbsorber, rollout
    from agents.evaluate import load_agent
    out = tmp_path / "d"
    kw = {"backend": "linear", "episode_seconds": 4.0}
    log = run(["agents.distill", "--teacher", "tuned_absorber", "--iterations", "2", "--episodes",
               "3", "--epochs", "150", "--env-kwargs", json.dumps(kw), "--out", str(out)])
    assert "saved" in log
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["method"] == "dagger" and [r["samples"] for r in cfg["log"]] == [240, 480]
    agent, cfg2, _ = load_agent(str(out / "model.zip"))
    env = gym.make("sph_gym/StrokeLimitedAbsorb-v0", **kw)
    teacher = TunedAbsorber(env)
    obs, info = env.reset(seed=1000)
    teacher.reset(obs, info)
    diffs = []
    while True:
        a_t = float(teacher(obs, info)[0])
        a_s = float(np.asarray(agent(obs, info)).reshape(-1)[0])
        diffs.append(a_s - a_t)
        obs, _, _, trunc, info = env.step(np.array([a_s], dtype=np.float32))
        if trunc:
            break
    assert np.sqrt(np.mean(np.square(diffs))) < 0.05
    R_t = rollout(env, TunedAbsorber(env), seed=1000)[0]
    R_s = rollout(env, agent, seed=1000)[0]
    assert R_s == pytest.approx(R_t, rel=0.05)
