"""The model-predictive absorber (agents.mpc): its condensed QP against the bound's sparse one,
its state estimate against the linear model's exact state, and in SPH against the tuned
absorber."""
import gymnasium as gym
import numpy as np
import pytest

import sph_gym  # noqa: F401
from agents.baselines import TunedAbsorber, make_baseline, rollout
from agents.mpc import ModelPredictive
from sph_gym.bound import optimal_control_bound

ENV = "sph_gym/StrokeLimitedAbsorb-v0"


@pytest.mark.parametrize("paddle,tol", [("piston", 1e-8), ("flap", 2e-5)])
def test_mpc_with_the_exact_state_is_the_bounds_optimum(paddle, tol):
    """Bellman's principle: re-solving from the exact state over the rest of the episode at
    every step gives the best command sequence (the bound with knots="interval"), to the
    solvers' tolerance. Checks the condensed QP (free response, Markov parameters, the speed,
    acceleration and stroke rows) against the bound's sparse formulation. (Measured 1e-10 for
    the piston; 8e-6 for the flap, whose wall brakes once near its stroke end on the
    actuator's v^2 <= 2 a R, a little inside the QP's limits.)"""
    env = gym.make(ENV, backend="linear", episode_seconds=3.0, paddle=paddle)
    best = optimal_control_bound(env, seed=3, knots="interval").value
    pol = ModelPredictive(env, state="model", horizon=None, smoothing=0.0)
    R = rollout(env, pol, seed=3)[0]
    assert R == pytest.approx(best, rel=tol)
    tuned = rollout(env, TunedAbsorber(env), seed=3)[0]
    assert best > tuned + 0.5          # a bound with room above the baseline (measured +1.9)


def test_observer_tracks_the_models_state():
    """The Kalman estimate from the bins alone (the first step knows nothing of the rising
    mode) follows mode 1 of the linear model within 3 % of its amplitude after a second, with
    the wall moving."""
    env = gym.make(ENV, backend="linear")
    pol = ModelPredictive(env)
    base = TunedAbsorber(env)
    obs, info = env.reset(seed=5)
    pol.reset(obs, info)
    base.reset(obs, info)
    tank = env.unwrapped.tank
    errs = []
    for k in range(80):
        s = pol.estimate(obs)
        if k >= 20:
            w = tank.omega[0]
            amp = np.hypot(tank.a[0], tank.adot[0] / w)
            errs.append(np.hypot(s[0] - tank.a[0], (s[32] - tank.adot[0]) / w) / amp)
        obs, _, _, _, info = env.step(base(obs, info))
    assert max(errs) < 0.03, max(errs)


@pytest.mark.parametrize("backend,tol", [("linear", 1e-3), ("sph", 0.06)])
def test_observer_starts_from_the_reset_rates(backend, tol):
    """Where the first observation carries the surface's rates (StrokeLimitedAbsorb-v1,
    WaveAbsorb-v2), the first estimate holds the rising mode's rate, omega_n a_n of linear
    theory (measured: within 0.03 % on the linear backend; in SPH at d/10 -1.1 % for the
    stroke-limited mode 1, -1.4 / -2.4 / -4.0 % for WaveAbsorb's modes 1-3), the other modes'
    near 0, and the first command answers it; where the rates start at 0 (v0) the estimate is
    the still tank and the command 0."""
    cases = [("sph_gym/StrokeLimitedAbsorb-v1", 1, 0.02)]
    if backend == "sph":
        cases += [("sph_gym/WaveAbsorb-v2", m, 0.018) for m in (1, 2, 3)]
    kw = {"backend": "linear"} if backend == "linear" else {"threads": 1}
    for env_id, mode, a in cases:
        env = gym.make(env_id, **kw)
        pol = ModelPredictive(env)
        obs, info = env.reset(seed=0, options={"mode": mode, "amplitude": a})
        pol.reset(obs, info)
        s = pol.estimate(obs)
        n = pol.n
        rates = s[n:2 * n]
        want = pol._twin.tank.omega[mode - 1] * a
        assert rates[mode - 1] == pytest.approx(want, rel=tol), (env_id, mode)
        others = np.delete(rates, mode - 1)
        assert np.max(np.abs(others)) < 0.05 * want, (env_id, mode)
        if env_id.startswith("sph_gym/StrokeLimited"):
            pol.reset(obs, info)
            assert abs(float(pol(obs, info)[0])) > 0.05     # the wall answers at once
    old = gym.make("sph_gym/StrokeLimitedAbsorb-v0", **kw)
    pol = ModelPredictive(old)
    obs, info = old.reset(seed=0, options={"mode": 1, "amplitude": 0.02})
    pol.reset(obs, info)
    assert np.max(np.abs(pol.estimate(obs)[:2 * pol.n])) < 1e-6
    pol.reset(obs, info)
    assert float(pol(obs, info)[0]) == pytest.approx(0.0, abs=1e-6)


def test_mpc_errors():
    lin = gym.make(ENV, backend="linear")
    with pytest.raises(ValueError, match="state"):
        ModelPredictive(lin, state="oracle")
    with pytest.raises(ValueError, match="horizon"):
        ModelPredictive(lin, horizon=0)
    with pytest.raises(ValueError, match="smoothing"):
        ModelPredictive(lin, smoothing=-1.0)
    with pytest.raises(ValueError, match="process_noise"):
        ModelPredictive(lin, process_noise=(1e-4,))
    with pytest.raises(ValueError, match="surface_noise"):
        ModelPredictive(lin, surface_noise=0.0)
    with pytest.raises(ValueError, match="rate_noise"):
        ModelPredictive(lin, rate_noise=-1.0)
    with pytest.raises(ValueError, match="reset_prior"):
        ModelPredictive(lin, reset_prior=0.0)
    with pytest.raises(ValueError, match="WaveAbsorb"):
        ModelPredictive(gym.make("sph_gym/WaveMachine-v0"))
    sph = gym.make(ENV, threads=1)
    with pytest.raises(ValueError, match="backend='linear'"):
        ModelPredictive(sph, state="model")


def test_mpc_beats_the_tuned_absorber_in_sph():
    """In SPH (d/10, the fast preset) the controller, with the state estimated from the
    surface, closes more than half of the gap between the tuned absorber and the bound on a
    held-out seed (measured s = 0.8 at seed 1000; 0.78 on the tuning seeds 0-2)."""
    env = gym.make(ENV, threads=1)
    seed = 1000
    bound = optimal_control_bound(env, seed=seed).value
    tuned = rollout(env, make_baseline("tuned_absorber", env), seed=seed)[0]
    R = rollout(env, make_baseline("mpc", env), seed=seed)[0]
    s = (R - tuned) / (bound - tuned)
    assert s > 0.5, (R, tuned, bound)
