"""The linear modal model of the tank (solver.modal), the environments' linear backend and the
optimal-control bound (sph_gym.bound): against closed-form theory, against the SPH backend,
and the bound checked where it can be computed another way."""
import math

import gymnasium as gym
import numpy as np
import pytest

import sph_gym  # noqa: F401
from agents.baselines import Awas, PlayedMotion, TunedAbsorber, Zero, rollout
from solver import theory
from solver.modal import LinearTank, ModalSimulation
from solver.motion import Commanded
from sph_gym.bound import optimal_control_bound, replay


@pytest.mark.parametrize("paddle", ["piston", "flap"])
@pytest.mark.parametrize("period", [0.8, 2.0])
def test_modal_wavemaker_gives_biesel_height(paddle, period):
    """A sine wall in a tank long enough that nothing returns within the record: the wave
    height three depths out is Biesel's H/S (the model's coupling c_n is the wavemaker theory
    of a semi-infinite flume) within 1 %."""
    d, L, S = 0.3, 60.0, 0.02
    tank = LinearTank(L, d, paddle, n_modes=3000)
    w, h = 2 * math.pi / period, period / 200
    eta, t = [], 0.0
    for _ in range(int(8 * period / h)):
        t += h
        r, dr = (t / (2 * period), 1 / (2 * period)) if t < 2 * period else (1.0, 0.0)
        tank.step(h, 0.5 * S * (r * w * math.cos(w * t) + dr * math.sin(w * t)))
        if t > 5 * period:
            eta.append(float(tank.elevation(3 * d)))
    ratio = (max(eta) - min(eta)) / S
    assert ratio == pytest.approx(theory.biesel_ratio(paddle, period, d), rel=0.01)


def test_modal_free_modes_periods_energy_and_volume():
    tank = LinearTank(1.2, 0.3, "piston", n_modes=8)
    for n in (1, 2, 3):   # closed-form sloshing periods
        assert 2 * math.pi / tank.omega[n - 1] == pytest.approx(
            theory.standing_wave_period(1.2, 0.3, n), rel=1e-12)
    tank.standing_mode(2, 0.01)
    e0 = tank.wave_energy()
    assert e0 == pytest.approx(0.25 * 1000 * 9.81 * 1.2 * 0.01 ** 2, rel=1e-12)
    T2 = 2 * math.pi / tank.omega[1]
    for _ in range(400):            # one period in 400 steps, wall at rest: energy kept
        tank.step(T2 / 400, 0.0)
    assert tank.wave_energy() == pytest.approx(e0, rel=1e-10)
    assert tank.a[1] == pytest.approx(0.0, abs=1e-12)
    # the wall pushes in the volume X d: the mean level rises by X d / L
    tank.step(0.1, 0.05)
    tank.step(0.1, 0.0)
    x = np.linspace(0, 1.2, 20001)
    assert np.trapezoid(tank.elevation(x), x) == pytest.approx(tank.X * 0.3, rel=1e-6)
    # damping: a mode's energy decays as exp(-2 zeta w t)
    damped = LinearTank(1.2, 0.3, "flap", n_modes=4, zeta=0.01)
    damped.standing_mode(1, 0.01)
    e1 = damped.wave_energy()
    T1 = 2 * math.pi / damped.omega[0]
    for _ in range(100):
        damped.step(T1 / 100, 0.0)
    assert damped.wave_energy() / e1 == pytest.approx(math.exp(-2 * 0.01 * 2 * math.pi), rel=1e-3)


def test_interval_map_is_the_step():
    tank = LinearTank(2.4, 0.3, "flap", n_modes=16, zeta=0.005)
    tank.adot[0], tank.a[3], tank.U, tank.X = 0.05, 0.01, 0.02, 0.003
    s0 = tank.state_vector()
    A, Bu, Xs = tank.interval_map(0.01, 5)
    u = np.random.default_rng(0).normal(size=5) * 0.1
    X = []
    for v in u:
        tank.step(0.01, v)
        X.append(tank.X)
    assert np.abs(A @ s0 + Bu @ u - tank.state_vector()).max() < 1e-15
    assert np.abs(Xs @ np.concatenate([s0, u]) - X).max() < 1e-15


def test_modal_simulation_and_errors():
    wall = Commanded(0.05, 0.3, 3.0)
    sim = ModalSimulation(LinearTank(1.2, 0.3), wall, max_substep=0.01)
    sim.command_wall(0.2, 0.05)
    assert sim.advance(0.05) == 5
    x, v, _ = sim.wall_state()
    # 3 m/s^2 for 0.05 s caps the ramp toward 0.2 m/s at 0.15 m/s
    assert v == pytest.approx(0.15) and sim.tank.U == pytest.approx(0.15)
    snap = sim.snapshot()
    sim.advance(0.3)
    sim.restore(snap)
    assert sim.time == pytest.approx(0.05) and sim.wall_state()[1] == pytest.approx(0.15)
    with pytest.raises(ValueError, match="paddle must be one of"):
        LinearTank(1.2, 0.3, "wedge")
    with pytest.raises(ValueError, match="zeta must be in"):
        LinearTank(1.2, 0.3, zeta=-0.1)
    with pytest.raises(ValueError, match="n_modes"):
        LinearTank(1.2, 0.3, n_modes=0)


def _traces(backend, policy, n, options, paddle="piston"):
    env = gym.make("sph_gym/StrokeLimitedAbsorb-v0", backend=backend, paddle=paddle)
    pol = policy(env)
    obs, info = env.reset(seed=0, options=options)
    pol.reset(obs, info)
    e = env.unwrapped
    H, R = [], []
    for _ in range(n):
        obs, r, _, _, info = env.step(pol(obs, info))
        H.append(e.heights())
        R.append(r)
    B = np.cos(math.pi * e.x_centres / e.length)
    return 2 * np.array(H) @ B / len(B), np.array(R), info


@pytest.mark.parametrize("policy", [Zero, TunedAbsorber])
def test_linear_backend_follows_sph(policy):
    """The same episode (mode 1, a = 0.02 m, 1.5 s) on both backends at d/10: the mode's
    amplitude within 8 % rms (measured 3-5 %: SPH's period is ~2 % long at d/10) and the
    return within 8 % (measured 6 % untouched, 1 % with the absorber: SPH damps the mode with
    zeta ~0.008, the model not at all)."""
    opts = {"mode": 1, "amplitude": 0.02}
    a_sph, r_sph, i_sph = _traces("sph", policy, 30, opts)
    a_lin, r_lin, i_lin = _traces("linear", policy, 30, opts)
    assert np.sqrt(np.mean((a_sph - a_lin) ** 2)) < 0.08 * np.sqrt(np.mean(a_lin ** 2))
    assert r_sph.sum() == pytest.approx(r_lin.sum(), rel=0.08)
    assert i_sph["initial_energy"] == pytest.approx(i_lin["initial_energy"], rel=1e-12)


def test_linear_backend_follows_sph_at_a_flap():
    """The same with a flap and the tuned absorber: the return within 3 % (measured 0.3 %;
    6.6 % before the surface bins folded each particle at the flap's face at its own height:
    folded at the vertical, they read the flap's own tilt as an elevation next to it) and the
    mode within 8 % rms (5.6 %)."""
    opts = {"mode": 1, "amplitude": 0.02}
    a_sph, r_sph, _ = _traces("sph", TunedAbsorber, 30, opts, paddle="flap")
    a_lin, r_lin, _ = _traces("linear", TunedAbsorber, 30, opts, paddle="flap")
    assert np.sqrt(np.mean((a_sph - a_lin) ** 2)) < 0.08 * np.sqrt(np.mean(a_lin ** 2))
    assert r_sph.sum() == pytest.approx(r_lin.sum(), rel=0.03)


def test_stroke_limited_env_spec():
    env = gym.make("sph_gym/StrokeLimitedAbsorb-v0", backend="linear")
    e = env.unwrapped
    nb = e.n_bins
    assert env.observation_space.shape == (2 * nb + 4,)
    obs, info = env.reset(seed=3)
    assert info["mode"] == 1 and 0.05 * 0.3 <= info["amplitude"] <= 0.08 * 0.3
    # E_0 is linear theory's rho g L a^2 / 4; the untouched mode costs 1 per step
    assert info["initial_energy"] == pytest.approx(0.25 * 1000 * 9.81 * 2.4 * info["amplitude"] ** 2)
    assert np.all(obs[nb:2 * nb] == 0) and obs[2 * nb + 2] == 0
    eta0 = e.heights().copy()
    obs, r, _, _, info = env.step(np.zeros(1, np.float32))
    rate = (e.heights() - eta0) / e.dt / math.sqrt(9.81 * 0.3)
    assert np.allclose(obs[nb:2 * nb], rate, atol=1e-6)
    assert obs[2 * nb + 2] == pytest.approx(e.dt / e.episode_seconds)
    # the untouched mode: potential half the time, -1/2 per step over a period
    T1 = 2 * math.pi / e.tank.omega[0]
    n = int(round(T1 / e.dt))
    rs = [env.step(np.zeros(1, np.float32))[1] for _ in range(n)]
    assert np.mean(rs) == pytest.approx(-0.5, abs=0.02)
    # a wall standing at an offset raises the mean level by X d / L: the surface reward of
    # WaveAbsorb-v0 counts that, StrokeLimitedAbsorb's does not
    env.reset(seed=3)
    e.tank.adot[:] = 0.0
    e.tank.X = 0.01
    assert e._energy() == pytest.approx(0.0, abs=1e-15)
    assert e._surface_energy() == pytest.approx(0.5 * 1000 * 9.81 * 2.4 * (0.01 * 0.3 / 2.4) ** 2)


def test_linear_backend_refusals():
    with pytest.raises(ValueError, match="absorber must be False"):
        gym.make("sph_gym/WaveMachine-v0", backend="linear")
    with pytest.raises(ValueError, match="disturbance='paddle'"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="linear", disturbance="paddle")
    with pytest.raises(ValueError, match="2-D model"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="linear", dim=3)
    with pytest.raises(ValueError, match="apply to backend='linear' only"):
        gym.make("sph_gym/WaveAbsorb-v0", linear_zeta=0.01)
    with pytest.raises(ValueError, match="backend must be one of"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="fem")
    with pytest.raises(ValueError, match="modes must be"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="linear", modes=(0,))
    with pytest.raises(ValueError, match="threads, cache_dir and settle_seconds apply"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="linear", threads=1)
    with pytest.raises(ValueError, match="needs backend='linear'"):
        gym.make("sph_gym/StrokeLimitedAbsorb-v0", reward="modal_energy")
    # a baseline without tuned settings for the env is refused by name (WaveMachine-v0 has a
    # tuned Biesel sine, no tuned absorber); WaveAbsorb-v0 has its own since session 28
    from types import SimpleNamespace

    from agents.registry import tuned_settings
    with pytest.raises(ValueError, match="tuned settings"):
        tuned_settings(SimpleNamespace(spec=SimpleNamespace(id="sph_gym/WaveMachine-v0")),
                       "tuned_absorber")
    assert TunedAbsorber(gym.make("sph_gym/WaveAbsorb-v0", backend="linear")).gain_factor == 0.8


def _short(**kw):
    return gym.make("sph_gym/StrokeLimitedAbsorb-v0", backend="linear", episode_seconds=3.0, **kw)


def test_bound_bounds_every_policy_of_the_model():
    """The QP's optimum, replayed through the backend's own stepping, is its value; and it is
    above every policy the backend can run: the classic absorbers over a grid of gains, the
    zero action, and random commands (each a feasible point of the QP)."""
    env = _short()
    b = optimal_control_bound(env, seed=5)
    assert "Solved" in b.status and b.max_energy_ratio < 4
    assert replay(env, b, seed=5) == pytest.approx(b.value, abs=1e-6)
    others = [rollout(env, Zero(env), seed=5)[0]]
    others += [rollout(env, Awas(env, gain=g * math.sqrt(9.81 / 0.3), drift_time=t), seed=5)[0]
               for g in (0.2, 0.35, 0.6, 1.0) for t in (0.0, 2.0)]
    rng = np.random.default_rng(0)

    class Random:
        def reset(self, obs=None, info=None):
            pass

        def __call__(self, obs, info):
            return rng.uniform(-1, 1, 1).astype(np.float32)

    others += [rollout(env, Random(), seed=5)[0] for _ in range(5)]
    assert b.value > max(others)
    # the best command sequence (velocity linear within each interval): a little below the
    # bound, and what the env's actuator does when it is played open loop
    bi = optimal_control_bound(env, seed=5, knots="interval")
    assert max(others) < bi.value <= b.value + 1e-7
    assert rollout(env, PlayedMotion(env, bi.velocity, bi.substeps), seed=5)[0] == pytest.approx(
        bi.value, abs=1e-5)
    # the stroke binds: the same episode with a 10x longer stroke does better
    assert optimal_control_bound(_short(max_stroke=0.1), seed=5).value > b.value + 0.5


def test_bound_matches_a_dense_formulation():
    """The same QP on a short episode written another way -- the objective from the response
    of each input by simulation, the limits as dense inequalities -- and solved by another
    solver (scipy's SLSQP): the same optimum. The limits bind (the optimum rides the
    acceleration and speed limits)."""
    from scipy.optimize import minimize
    env = gym.make("sph_gym/WaveAbsorb-v0", backend="linear", episode_seconds=0.5, linear_modes=8)
    opts = {"mode": 2, "amplitude": 0.01}
    b = optimal_control_bound(env, seed=0, options=opts)
    e = env.unwrapped
    M, h = b.n_steps * b.substeps, b.substep
    w = math.sqrt(0.5 * 1000 * 9.81 * e.scene.width * e.length / e.n_bins)

    def outputs(u):            # every interval end's bin elevations, weighted
        e.reset(seed=0, options=opts)
        tr = e.tank.transition(h)
        rows = []
        for k in range(b.n_steps):
            for j in range(b.substeps):
                e.tank.step(h, float(u[k * b.substeps + j]), tr)
            rows.append(w * e.heights())
        return np.concatenate(rows) / math.sqrt(e.e0)

    f = outputs(np.zeros(M))
    G = np.stack([outputs(np.eye(M)[i]) - f for i in range(M)], axis=1)
    D = np.eye(M) - np.eye(M, k=-1)                       # u_j - u_{j-1}, u_0 = 0
    T = h * (np.tril(np.ones((M, M))) - 0.5 * np.eye(M))  # trapezoidal X_j
    cons = [{"type": "ineq", "fun": lambda u, A=A, c=c: c - A @ u, "jac": lambda u, A=A: -A}
            for A, c in ((D, e.max_accel * h), (-D, e.max_accel * h),
                         (T, e.max_stroke), (-T, e.max_stroke))]
    res = minimize(lambda u: float(np.sum((G @ u + f) ** 2)), np.zeros(M),
                   jac=lambda u: 2 * G.T @ (G @ u + f), method="SLSQP", constraints=cons,
                   bounds=[(-e.max_speed, e.max_speed)] * M, options={"ftol": 1e-14, "maxiter": 500})
    assert res.success
    assert b.value == pytest.approx(-res.fun, rel=1e-5)
    rate = np.abs(D @ b.velocity).max() / h
    assert rate == pytest.approx(e.max_accel, rel=1e-6)      # a limit binds


@pytest.mark.parametrize("reward", ["surface", "surface_waves", "modal_energy", "wave_energy"])
def test_bound_of_each_reward_replays_and_beats_the_absorber(reward):
    env = _short(reward=reward)
    b = optimal_control_bound(env, seed=2)
    assert replay(env, b, seed=2) == pytest.approx(b.value, abs=1e-6)
    assert b.value > rollout(env, TunedAbsorber(env), seed=2)[0]


def test_actuator_never_reaches_past_its_stroke():
    """The wall brakes on the room left after each step's own travel, so no command sequence
    (random, bang-bang) takes it past its stroke and the position the modal model integrates
    from the velocity is the wall's reported one; a plan made for a longer stroke, played
    open loop, therefore cannot beat the bound (it did when the wall could slide past its end
    and the clamp hid it)."""
    env = _short()
    u = env.unwrapped
    rng = np.random.default_rng(0)
    for ep in range(6):
        env.reset(seed=ep)
        for _ in range(60):
            a = rng.choice([-1.0, 1.0]) if ep % 2 else rng.uniform(-1, 1)
            _, _, _, _, info = env.step(np.array([a], np.float32))
            assert abs(info["wall_position"]) <= u.max_stroke + 1e-12
            assert u.tank.X == pytest.approx(info["wall_position"], abs=1e-12)
    plan = optimal_control_bound(_short(max_stroke=0.011), seed=0, knots="interval")
    cmds = plan.velocity.reshape(plan.n_steps, plan.substeps)[:, -1] / u.max_speed
    env.reset(seed=0)
    R = sum(env.step(np.array([np.clip(c, -1, 1)], np.float32))[1] for c in cmds)
    assert R < optimal_control_bound(env, seed=0).value


def test_flap_absorber_uses_the_flaps_gain():
    """A flap's face sweeps half a piston's flux per unit of its still-water speed: its
    long-wave gain is 2 sqrt(g/d), and the linear absorber's default (0.75 of it, stable with
    the 50 ms control delay) takes out more than the piston's gain did on modes 1-3 (linear
    backend; measured -7.67 / -14.00 / -20.13 against -9.60 / -14.94 / -20.18)."""
    from agents.baselines import LinearAbsorber
    from solver.wavegen import absorption_gain, shallow_absorption_gain
    g0 = math.sqrt(9.81 / 0.3)
    assert shallow_absorption_gain("piston", 0.3) == pytest.approx(g0, rel=1e-6)
    assert shallow_absorption_gain("flap", 0.3) == pytest.approx(2 * g0, rel=1e-6)
    assert absorption_gain("flap", 60.0, 0.3) == pytest.approx(2 * g0, rel=1e-3)
    env = gym.make("sph_gym/WaveAbsorb-v1", backend="linear", paddle="flap")
    for mode in (1, 2, 3):
        o = {"mode": mode, "amplitude": 0.018}
        new = rollout(env, LinearAbsorber(env), seed=0, options=o)[0]
        old = rollout(env, LinearAbsorber(env, gain=0.5), seed=0, options=o)[0]
        assert new > old, (mode, new, old)


def test_reset_rate_velocity_sees_a_rising_mode_at_reset():
    """reset_rate="velocity": the first observation's rates are the surface's instantaneous
    rate, so modes that start flat and rising differ at reset (with "zero" they read the same)
    and the rate matches the first interval's finite difference (a sin(w t) start: within
    (w dt)^2 / 6 of it, plus the untouched higher modes' share)."""
    nb = 32
    first = {}
    for reset_rate in ("zero", "velocity"):
        env = gym.make("sph_gym/WaveAbsorb-v1", backend="linear", reset_rate=reset_rate)
        e = env.unwrapped
        obs = {m: env.reset(seed=0, options={"mode": m, "relative_amplitude": 0.05})[0]
               for m in (1, 2, 3)}
        first[reset_rate] = obs
        if reset_rate == "velocity":
            for m in (1, 2, 3):
                env.reset(seed=0, options={"mode": m, "relative_amplitude": 0.05})
                eta0 = e.heights().copy()
                r0 = obs[m][nb:2 * nb].astype(float)
                env.step(np.zeros(1, np.float32))
                fd = (e.heights() - eta0) / e.dt / math.sqrt(9.81 * 0.3)
                w = e.tank.omega[m - 1]
                assert np.max(np.abs(r0 - fd)) <= 0.05 * np.max(np.abs(fd)) + 1e-6, (m, w * e.dt)
                assert np.max(np.abs(r0)) > 1e-3
    for m in (2, 3):
        assert np.array_equal(first["zero"][1], first["zero"][m])          # the defect
        assert np.max(np.abs(first["velocity"][1] - first["velocity"][m])) > 1e-3
    with pytest.raises(ValueError, match="reset_rate must be one of"):
        gym.make("sph_gym/WaveAbsorb-v1", backend="linear", reset_rate="fd")
    with pytest.raises(ValueError, match="needs observe_rate=True"):
        gym.make("sph_gym/WaveAbsorb-v0", backend="linear", reset_rate="velocity")


@pytest.mark.parametrize("new,old", sorted(sph_gym.SAME_TASK_AS.items()))
def test_new_versions_differ_in_the_first_rates_only(new, old):
    """The versions with reset_rate="velocity" are their predecessors but for the first
    observation's rates: the same rewards and, from the first step on, the same observations
    for the same actions (linear backend, a rising mode)."""
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (20, 1)).astype(np.float32)
    nb = 32
    runs = {}
    for env_id in (new, old):
        env = gym.make(env_id, backend="linear")
        obs0, _ = env.reset(seed=4, options={"mode": 1, "relative_amplitude": 0.05})
        steps = [env.step(a)[:2] for a in actions]
        runs[env_id] = obs0, steps
    (o_new, s_new), (o_old, s_old) = runs[new], runs[old]
    assert np.array_equal(np.delete(o_new, np.s_[nb:2 * nb]), np.delete(o_old, np.s_[nb:2 * nb]))
    assert np.max(np.abs(o_new[nb:2 * nb])) > 1e-3 and not np.any(o_old[nb:2 * nb])
    for (ob_n, r_n), (ob_o, r_o) in zip(s_new, s_old):
        assert r_n == r_o and np.array_equal(ob_n, ob_o)


@pytest.mark.parametrize("d_over_dx", [10, 20])
def test_sph_reset_rates_follow_the_rising_mode(d_over_dx):
    """StrokeLimitedAbsorb-v1's first observation in SPH: the bins' rates are the rising mode
    1's, omega a cos(k x) averaged over each bin, within 10 % of its peak in every bin. (At
    d/20 the bins, 5 dx wide, are centred on the lattice's columns, which sit on the hats'
    kinks: the discrete sum's instantaneous rate was off by up to 70 % of the peak there
    (-0.002 against 0.028 m/s in a bin); drifting the particles over +-dt/2 averages that
    out: measured within 4 % at d/20 and d/10.)"""
    env = gym.make("sph_gym/StrokeLimitedAbsorb-v1", dx=0.3 / d_over_dx, threads=1)
    e = env.unwrapped
    nb = e.n_bins
    a = 0.02
    obs, _ = env.reset(seed=0, options={"mode": 1, "amplitude": a})
    rate = obs[nb:2 * nb].astype(float) * math.sqrt(9.81 * 0.3)
    k = math.pi / e.length
    w = math.sqrt(9.81 * k * math.tanh(k * 0.3))
    edges = e.x_edges
    want = w * a * (np.sin(k * edges[1:]) - np.sin(k * edges[:-1])) / (k * np.diff(edges))
    assert np.max(np.abs(rate - want)) < 0.1 * w * a, np.round(rate - want, 4)


def test_sph_surface_rates_follow_the_surface():
    """In SPH the particles' velocities give the bins' rate: at the reset of a rising mode 1
    it matches the first interval's finite difference of the heights (zero wall action), and
    in the settled still tank it is the ripple's, small against the mode's."""
    env = gym.make("sph_gym/WaveAbsorb-v1", reset_rate="velocity", threads=1)
    e = env.unwrapped
    nb = e.n_bins
    obs, _ = env.reset(seed=0, options={"mode": 1, "relative_amplitude": 0.06})
    r0 = obs[nb:2 * nb].astype(float)
    eta0 = e.heights().copy()
    env.step(np.zeros(1, np.float32))
    fd = (e.heights() - eta0) / e.dt / math.sqrt(9.81 * 0.3)
    corr = np.corrcoef(r0, fd)[0, 1]
    scale = np.dot(r0, fd) / np.dot(fd, fd)
    assert corr > 0.98 and 0.9 < scale < 1.1, (corr, scale)
    e.sim.restore(e._settled)
    still = e.sim.surface_rates(e.x_edges) / math.sqrt(9.81 * 0.3)
    assert np.max(np.abs(still)) < 0.1 * np.max(np.abs(r0))


def test_wave_energy_reads_the_models_exact_energy():
    """On the linear backend the bins' estimate (reward="wave_energy") is the model's exact
    wave energy, kinetic part and wall's flow included, within 2.5 % of E_0 at every step of a
    wall driven by random commands up to half its speed (measured 1.6 %: the bins' transfer
    of the higher modes it excites), while the potential energy alone is off by more than
    half of E_0."""
    env = gym.make("sph_gym/WaveAbsorb-v2", backend="linear", reward="wave_energy")
    e = env.unwrapped
    rng = np.random.default_rng(3)
    env.reset(seed=4)
    worst = worst_pe = 0.0
    for _ in range(60):
        _, r, _, _, info = env.step(rng.uniform(-0.5, 0.5, 1).astype(np.float32))
        exact = e.tank.wave_energy() * e.scene.width
        assert exact < 4 * e.e0                   # below the clip: r is the estimate
        worst = max(worst, abs(-r * e.e0 - exact) / e.e0)
        pe = e._surface_energy(remove_mean=True)      # the potential part: the bins' about their mean
        worst_pe = max(worst_pe, abs(pe - exact) / e.e0)
        assert info["kinetic_energy"] + pe == pytest.approx(-r * e.e0)
    assert worst < 0.025 and worst_pe > 0.5, (worst, worst_pe)


@pytest.mark.parametrize("env_id", ["sph_gym/WaveAbsorb-v2", "sph_gym/StrokeLimitedAbsorb-v1"])
def test_sph_wave_energy_holds_still_with_the_wall_parked(env_id):
    """In SPH, with the wall parked, a sloshing mode's wave energy read from the bins changes
    smoothly (the numerical damping) where its potential energy swings from 0 to E_0: over
    0.5-3 s its step-to-step scatter about a quadratic trend is under 5 % of E_0 (measured
    2.4 % / 2.0 % at d/10, 0.9 % / 0.3 % at d/20: benchmarks/wave_energy.py), and it starts within 15 % below to 2 % above linear theory's E_0 (the particles'
    kinetic energy is 2-9 % below it)."""
    env = gym.make(env_id, reward="wave_energy", threads=1)
    e = env.unwrapped
    env.reset(seed=1000)
    E, P = [], []
    for _ in range(60):
        _, r, _, _, info = env.step(np.zeros(1, np.float32))
        E.append(-r)
        P.append(info["surface_energy"] / e.e0)
    E, P = np.array(E[10:]), np.array(P[10:])
    t = np.arange(len(E))
    scatter = np.std(E - np.polyval(np.polyfit(t, E, 2), t))
    assert scatter < 0.05 and np.ptp(P) > 0.6, (scatter, np.ptp(P))
    assert 0.85 < E[0] < 1.02, E[0]


def test_sph_surface_rates_follow_a_moving_wall():
    """With the piston moving at full speed the particles' rates (their drift with the walls'
    fold lines drifting too) match the heights' finite difference over two milliseconds within
    15 % of the largest rate (measured 7 %); fold lines held still read the first bin's rate
    as -2.6 m/s against +0.31 m/s."""
    env = gym.make("sph_gym/WaveAbsorb-v2", threads=1)
    e = env.unwrapped
    env.reset(seed=1003)
    for _ in range(2):
        env.step(np.ones(1, np.float32))
    U = e.wall()[1]
    assert U == pytest.approx(e.max_speed)
    sim, d = e.sim, 0.002
    snap = sim.snapshot()
    h0 = e.heights()
    rate = sim.surface_rates(e.x_edges, eps=d)
    sim.command_wall(U / e._lever, 1e-6)         # hold the speed
    sim.advance(d)
    h1 = e.heights()
    sim.advance(d)
    h2 = e.heights()
    sim.restore(snap)
    fd = (4 * h1 - h2 - 3 * h0) / (2 * d)       # second-order one-sided difference
    assert np.max(np.abs(rate - fd)) < 0.15 * np.max(np.abs(fd)), (rate[:4], fd[:4])


def test_wave_energy_refuses_a_far_paddle():
    with pytest.raises(ValueError, match="wave_energy.*disturbance='paddle'"):
        gym.make("sph_gym/WaveAbsorb-v2", reward="wave_energy", disturbance="paddle")
