"""The Gymnasium environments: API conformance, determinism, vector envs, baselines."""
import subprocess
import sys
import warnings

import gymnasium as gym
import numba
import numpy as np
import pytest

import sph_gym
from agents.baselines import BieselSine, LinearAbsorber, Zero, rollout

IDS = list(sph_gym.ENV_IDS)


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_check_env(env_id):
    from gymnasium.utils.env_checker import check_env
    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    msgs = [str(x.message) for x in w if "sph_gym" in str(x.filename) or "gymnasium" in str(x.filename)]
    assert not msgs, msgs


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_check_env(env_id):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env
    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        check_env(env.unwrapped, warn=True)
    msgs = [str(x.message) for x in w if issubclass(x.category, UserWarning)]
    assert not msgs, msgs


def test_make_without_import_and_register_envs():
    code = ("import gymnasium as gym; e = gym.make('sph_gym:sph_gym/WaveMachine-v0'); "
            "o, _ = e.reset(seed=0); print(o.shape)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    gym.register_envs(sph_gym)
    assert all(i in gym.registry for i in IDS)


def rollout_obs(env_id, seed, n=50, threads=None):
    env = gym.make(env_id, threads=threads)
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(123)
    out, rew = [obs], []
    for _ in range(n):
        obs, r, *_ = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        out.append(obs)
        rew.append(r)
    return np.array(out), np.array(rew), info


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_rollout_any_threads(env_id):
    n0 = numba.get_num_threads()
    a = rollout_obs(env_id, 7, threads=1)
    b = rollout_obs(env_id, 7, threads=min(2, numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(n0)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    # another seed draws another episode: a different target or disturbance at reset
    env = gym.make(env_id)
    keys = (("target_height", "target_period") if "Machine" in env_id else
            ("incident_period", "incident_height") if "Reflect" in env_id else ("mode", "amplitude"))
    i7, i8 = env.reset(seed=7)[1], env.reset(seed=8)[1]
    assert all(k in i7 for k in keys) and any(i7[k] != i8[k] for k in keys)
    assert env.reset(seed=7)[1] == i7


def test_bad_actions_and_config():
    env = gym.make("sph_gym/WaveMachine-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3, dtype=np.float32))
    obs, r, term, trunc, info = env.step(np.array([5.0], dtype=np.float32))   # clipped
    assert env.observation_space.contains(obs)
    for kw, name in (({"n_bins": 1}, "n_bins"), ({"control_dt": -1}, "control_dt"),
                     ({"height_range": (0.01, 0.5)}, "breaking"), ({"paddle": "wedge"}, "paddle"),
                     ({"dim": 5}, "dim"), ({"depth": -1.0}, "depth"),
                     ({"max_speed": 0.01}, "max_speed")):
        with pytest.raises(ValueError, match=name):
            gym.make("sph_gym/WaveMachine-v0", **kw)
    with pytest.raises(ValueError, match="disturbance"):
        gym.make("sph_gym/WaveAbsorb-v0", disturbance="tsunami")
    from sph_gym.envs.flume import FlumeEnv
    for far in ((0.02, 1.0, 5.0), (0.02,), 3):
        with pytest.raises(ValueError, match="far_paddle"):
            FlumeEnv(far_paddle=far)


def test_dt_truncation_and_info():
    env = gym.make("sph_gym/WaveMachine-v0", episode_seconds=0.5)
    assert env.unwrapped.dt == pytest.approx(0.05)
    assert env.metadata["render_fps"] == 20
    env.reset(seed=0)
    steps, trunc = 0, False
    while not trunc:
        obs, r, term, trunc, info = env.step(np.zeros(1, dtype=np.float32))
        assert not term and -1.02 <= r <= 0.0
        steps += 1
    assert steps == 10 and info["sim_time"] == pytest.approx(0.5)
    for key in ("wall_position", "wave_height", "substeps", "max_density_error"):
        assert key in info


def episode_rewards(env, policy, seed, options):
    rs = []
    rollout(env, policy, seed=seed, options=options,
            record=lambda e, o, i: rs.append(None))
    return rs


def test_biesel_sine_scores_well():
    env = gym.make("sph_gym/WaveMachine-v0")
    opts = {"height": 0.025, "period": 1.0}
    out = {}
    for name, pol in (("biesel", BieselSine(env)), ("zero", Zero()),
                      ("slow", BieselSine(env, period_factor=1.6)),
                      ("fast", BieselSine(env, period_factor=0.7))):
        obs, info = env.reset(seed=0, options=opts)
        pol.reset(obs, info)
        rs = []
        for _ in range(200):
            obs, r, term, trunc, info = env.step(pol(obs, info))
            rs.append(r)
        out[name] = np.array(rs)
    # once the wave has reached the probe (second half), the Biesel sine is near 0
    assert out["biesel"][100:].mean() > -0.1
    assert out["biesel"].sum() > -80
    for name in ("zero", "slow", "fast"):
        assert out[name].sum() < -150, (name, out[name].sum())
        assert out[name][100:].mean() < -0.8


def test_linear_absorber_beats_nothing():
    env = gym.make("sph_gym/WaveAbsorb-v0")
    opts = {"mode": 1, "amplitude": 0.015}
    R_a, *_ = rollout(env, LinearAbsorber(env), seed=0, options=opts)
    R_0, *_ = rollout(env, Zero(), seed=0, options=opts)
    assert R_a > 1.3 * R_0


def test_linear_absorber_deadband():
    """A deadband wider than any wave keeps the wall still (the zero policy's return, exactly);
    one below the wave height still absorbs; out-of-range settings are refused by name."""
    env = gym.make("sph_gym/WaveAbsorb-v0", episode_seconds=3.0)
    opts = {"mode": 1, "amplitude": 0.015}
    R_0, *_ = rollout(env, Zero(), seed=0, options=opts)
    R_wide, *_ = rollout(env, LinearAbsorber(env, deadband=0.1), seed=0, options=opts)
    R_narrow, *_ = rollout(env, LinearAbsorber(env, deadband=0.0005), seed=0, options=opts)
    assert R_wide == R_0
    assert R_narrow > 1.2 * R_0
    with pytest.raises(ValueError, match="deadband"):
        LinearAbsorber(env, deadband=-0.001)
    with pytest.raises(ValueError, match="gain"):
        LinearAbsorber(env, gain=0.0)


def test_render_rgb_array_and_record_video(tmp_path):
    env = gym.make("sph_gym/WaveMachine-v0", render_mode="rgb_array", episode_seconds=0.3)
    video_dir = tmp_path / "videos"  # RecordVideo warns when its folder already exists
    env = gym.wrappers.RecordVideo(env, str(video_dir), episode_trigger=lambda e: True,
                                   disable_logger=True)
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    # the still water is drawn solid below the still-water line and the air above it is
    # background (tests/unit/test_render.py checks the gaps at other scales)
    u = env.unwrapped
    r = u._renderer.rast
    i0, j_top = r.to_px(0.1, 0.8 * u.depth)
    i1, j_bot = r.to_px(u.scene.absorber.x_start, 0.1 * u.depth)   # (the damped zone settles
                                                                    # less regularly)
    _, j_air = r.to_px(0.0, 1.3 * u.depth)
    tint = np.array([245, 245, 245])
    assert not np.all(frame[j_top:j_bot, i0:i1] == tint, axis=2).any()
    air = frame[j_air, i0:i1]
    assert np.all((air == tint) | (np.abs(air.astype(int) - [247, 238, 207]) <= 1), axis=1).all()
    done = False
    while not done:
        *_, term, trunc, _ = env.step(np.ones(1, dtype=np.float32))
        done = term or trunc
    env.close()
    assert any(p.suffix == ".mp4" for p in video_dir.iterdir())


def test_async_vector_env():
    # "spawn": this test process has already run Numba's thread pool, which fork does not
    # carry over safely (a plain script that forks before simulating works with the default)
    envs = gym.make_vec("sph_gym/WaveMachine-v0", num_envs=2, vectorization_mode="async",
                        vector_kwargs={"context": "spawn"})
    obs, info = envs.reset(seed=[1, 2])
    assert obs.shape[0] == 2
    obs, r, term, trunc, info = envs.step(np.zeros((2, 1), dtype=np.float32))
    assert np.isfinite(r).all()
    # each worker runs one Numba thread and loaded the compiled kernels from the cache
    threads = envs.call("numba_threads")
    assert list(threads) == [1, 1]
    assert max(envs.get_attr("first_call_seconds")) < 5.0     # compiling takes > 10 s
    envs.close()


def _rewards(env, policy, seed, options=None):
    obs, info = env.reset(seed=seed, options=options)
    policy.reset(obs, info)
    rs, done = [], False
    while not done:
        obs, r, term, trunc, info = env.step(policy(obs, info))
        rs.append(r)
        done = term or trunc
    return np.array(rs)


def test_absorber_on_a_hump():
    env = gym.make("sph_gym/WaveAbsorb-v0", disturbance="hump", episode_seconds=6.0)
    opts = {"amplitude": 0.015, "centre": 0.8}
    R_a = _rewards(env, LinearAbsorber(env), 0, opts).sum()
    R_0 = _rewards(env, Zero(), 0, opts).sum()
    assert R_a > 1.3 * R_0


def test_absorber_against_incident_waves():
    """Regular waves from the far paddle: once they have reached the wall and come back
    (after ~4.8 s), a perfect absorber leaves the incident wave only -- its surface energy is
    half the reference E_0, a reward of -1/2 -- while a fixed wall makes a standing wave of
    twice the height, about -1 (and more as the closed tank keeps filling)."""
    env = gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", episode_seconds=6.0)
    r_a = _rewards(env, LinearAbsorber(env), 0)
    r_0 = _rewards(env, Zero(), 0)
    late = slice(96, 120)                     # 4.8-6 s: two incident periods
    assert -0.6 < r_a[late].mean() < -0.4, r_a[late].mean()
    assert r_0[late].mean() < -0.8, r_0[late].mean()
    assert r_a.sum() > 1.1 * r_0.sum()


def test_3d_environment_runs():
    env = gym.make("sph_gym/WaveMachine-v0", dim=3, width=0.2, dx=0.05, episode_seconds=0.2)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(np.ones(1, dtype=np.float32))
        done = term or trunc
    assert env.unwrapped.sim.dim == 3 and np.isfinite(obs).all()


def test_sb3_subproc_vec_env():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv
    # fresh worker processes must see the registration: the "module:id" form imports sph_gym
    venv = make_vec_env("sph_gym:sph_gym/WaveMachine-v0", n_envs=2, seed=0,
                        vec_env_cls=SubprocVecEnv, vec_env_kwargs={"start_method": "forkserver"})
    obs = venv.reset()
    obs, r, done, info = venv.step(np.zeros((2, 1), dtype=np.float32))
    assert obs.shape == (2, 38) and np.isfinite(r).all()
    venv.close()


def test_solver_failure_inside_step_raises():
    from solver import SimulationError
    env = gym.make("sph_gym/WaveMachine-v0")
    env.reset(seed=0)
    env.unwrapped.sim._v[5, 0] = np.inf
    with pytest.raises(SimulationError) as e:
        env.step(np.zeros(1, dtype=np.float32))
    assert e.value.time > 0 and e.value.step > 0


def test_human_render_window(monkeypatch):
    pytest.importorskip("pygame")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = gym.make("sph_gym/WaveMachine-v0", render_mode="human", episode_seconds=0.1)
    env.reset(seed=0)
    env.step(np.zeros(1, dtype=np.float32))        # human mode renders inside step
    assert env.unwrapped._renderer.window is not None
    env.close()


def test_wave_absorb_amplitude_options_and_units():
    """options 'amplitude' (m) and 'relative_amplitude' (fraction of depth, as amplitude_range)
    give the same episode; out of range, both at once, or on the 'paddle' disturbance they
    raise ValueError naming the option."""
    env = gym.make("sph_gym/WaveAbsorb-v1", backend="linear")
    _, a = env.reset(seed=0, options={"mode": 1, "amplitude": 0.015})
    _, b = env.reset(seed=0, options={"mode": 1, "relative_amplitude": 0.05})
    assert a["amplitude"] == pytest.approx(b["amplitude"], rel=1e-12)
    assert a["initial_energy"] == pytest.approx(b["initial_energy"], rel=1e-12)
    for opts, msg in (({"amplitude": 0.1}, "amplitude"), ({"relative_amplitude": 0.2}, "amplitude"),
                      ({"amplitude": 0.01, "relative_amplitude": 0.03}, "not both")):
        with pytest.raises(ValueError, match=msg):
            env.reset(seed=0, options=opts)
    paddle = gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", threads=1)
    with pytest.raises(ValueError, match="paddle"):
        paddle.reset(seed=0, options={"amplitude": 0.01})


def test_wave_machine_steady_state_score():
    """The steady-state score counts the steps after the target wave has reached the probe and
    the fit window has filled (the same time for every policy): the tuned Biesel sine's is near
    0 (measured -0.018 on seed 1000 over 10 s) while its return is dominated by the start-up;
    zero action's is near -1."""
    from agents.baselines import make_baseline, steady_state_score
    env = gym.make("sph_gym/WaveMachine-v0", episode_seconds=6.0)
    R, S = steady_state_score(env, make_baseline("tuned_biesel", env), seed=1000)
    t_s = env.unwrapped.steady_start
    assert 2.0 < t_s < 5.0
    assert -0.06 < S <= 0 and R / 120 < 5 * S        # the start-up dominates the return
    R0, S0 = steady_state_score(env, make_baseline("zero", env), seed=1000)
    assert env.unwrapped.steady_start == t_s
    assert S0 == pytest.approx(-1.0, abs=0.08)


def test_raised_hump_forms_on_both_backends():
    """WaveAbsorb-v1's hump starts as the hump, at rest: the surface at reset holds its
    potential energy (linear backend: 99.7 % of E_0, the bins' averaging; SPH: 89 %, the
    particles moved by linear theory's displacement of each mode) with its crest at the
    centre, and SPH's step rewards then follow the model's (measured mean |difference| 0.03
    over 20 steps)."""
    opts = {"amplitude": 0.02, "centre": 0.6}
    runs = {}
    for backend in ("linear", "sph"):
        kw = {"backend": "linear"} if backend == "linear" else {"threads": 1}
        env = gym.make("sph_gym/WaveAbsorb-v1", disturbance="hump", **kw)
        _, info = env.reset(seed=0, options=opts)
        e = env.unwrapped
        eta = e.heights()
        assert abs(e.x_centres[int(np.argmax(eta))] - 0.6) < 0.05
        rs = [env.step(np.zeros(1))[1] for _ in range(20)]
        runs[backend] = (info["energy"] / info["initial_energy"], np.array(rs))
    assert runs["linear"][0] > 0.97
    assert runs["sph"][0] == pytest.approx(runs["linear"][0], rel=0.15)
    assert np.mean(np.abs(runs["sph"][1] - runs["linear"][1])) < 0.08
    # v0's hump starts flat and never forms as such
    v0 = gym.make("sph_gym/WaveAbsorb-v0", disturbance="hump", backend="linear")
    _, info = v0.reset(seed=0, options=opts)
    assert info["energy"] / info["initial_energy"] < 1e-6
