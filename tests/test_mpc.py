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
