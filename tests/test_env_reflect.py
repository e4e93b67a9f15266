"""ReflectAbsorb-v0 (issue 12's reflected-wave task): the far paddle generates with active
absorption, so the tank does not resonate behind a still wall; the reward counts what the
wall sends back; the classic absorber, saturating in the 5 mm stroke, halves it at least."""
import gymnasium as gym
import numpy as np
import pytest

import sph_gym  # noqa: F401
from agents.baselines import LinearAbsorber, Zero, rollout


def _episode(env, pol, seed):
    infos = []
    R, n, _ = rollout(env, pol, seed=seed, record=lambda e, o, i: infos.append(i))
    return R, infos


def test_still_wall_reflects_whole_and_the_tank_does_not_resonate():
    """A still wall: over the counted steps (the reflection has come back past the gauges),
    Kr at the incident period in [0.8, 1.15] (measured 0.90-1.03 at d/10 on seeds 0, 1, 3),
    the incident amplitude within 20 % of the nominal H/2 (0.90-1.12), not growing over the
    last 5 s by more than 15 % (0.98-1.03): the absorbing far paddle takes out what the wall
    sends back. Without its absorption the waves the far paddle re-reflects interfere with
    its own: behind a still wall at T 1.2 s the incident amplitude read 0.0083 / 0.0100 /
    0.0064 / 0.0038 m at 9 / 12 / 15 / 18 s, with absorption 0.0096 / 0.0096 / 0.0095 /
    0.0095 m (``python benchmarks/reflect_absorb.py resonance``)."""
    env = gym.make("sph_gym/ReflectAbsorb-v0")
    u = env.unwrapped
    R, infos = _episode(env, Zero(), seed=3)
    counted = [i for i in infos if i["sim_time"] >= u._count_from - 1e-9]
    assert len(counted) > 200
    kr = np.array([i["reflection_coefficient"] for i in counted])
    ai = np.array([i["incident_amplitude"] for i in infos[-100:]])
    a_nom = 0.5 * u.incident_height
    assert np.all((kr > 0.8) & (kr < 1.15)), (kr.min(), kr.max())
    assert np.all(np.abs(ai / a_nom - 1) < 0.2), (ai.min() / a_nom, ai.max() / a_nom)
    assert ai[-1] / ai[0] < 1.15
    # about -1 a counted step: the reflected energy is the incident's (-205 to -252 over 234)
    assert -1.25 * len(counted) < R < -0.7 * len(counted), R


def test_absorber_halves_the_reflection_and_episodes_differ_by_seed():
    """The classic absorber in the 5 mm stroke sends back at most half the still wall's
    energy; seeds draw different incident waves within the ranges, and the far paddle is
    retuned to each (its target's period, its gain); the reward is counted from
    ``_count_from`` on, on exactly the steps ``reflection_reference`` counts; the same seed
    after another episode in the same env replays the same episode, rewards included."""
    from solver.wavegen import absorption_gain
    from sph_gym.bound import reflection_reference
    env = gym.make("sph_gym/ReflectAbsorb-v0")
    u = env.unwrapped
    far = u.scene.planes[u.sim.plane_index("far paddle")].motion
    draws, first = set(), None
    for seed in (0, 1):
        rewards = []
        R_lin, infos = _episode(env, LinearAbsorber(env), seed)
        T, H = infos[-1]["incident_period"], infos[-1]["incident_height"]
        assert 1.0 <= T <= 1.4 and 0.015 <= H <= 0.021
        assert far.target.meta["period"] == T and far.gain == pytest.approx(absorption_gain("piston", T, 0.3))
        draws.add((round(T, 6), round(H, 6)))
        ref = reflection_reference(env)
        R_0, infos0 = _episode(env, Zero(), seed)
        assert R_lin > 0.5 * R_0, (seed, R_lin, R_0)
        assert max(abs(i["wall_position"]) for i in infos) <= u.max_stroke + 1e-9
        scored = [i["reflected_energy_ratio"] > 0 for i in infos0[1:]]
        assert sum(scored) == ref.counted_steps and not any(scored[:-ref.counted_steps])
        if first is None:
            first = [i["reflected_energy_ratio"] for i in infos]
    assert len(draws) == 2
    _, again = _episode(env, LinearAbsorber(env), 0)
    assert [i["reflected_energy_ratio"] for i in again] == first


def test_irregular_sea_from_an_absorbing_far_paddle_redraws_its_phases():
    env = gym.make("sph_gym/WaveAbsorb-v1", disturbance="paddle", incident_motion="jonswap",
                   incident_height=0.02, incident_period=1.2, incident_absorption=True,
                   episode_seconds=0.5)
    u = env.unwrapped
    far = u.scene.planes[u.sim.plane_index("far paddle")].motion
    env.reset(seed=0)
    p0 = far.target.phases.copy()
    env.step(np.zeros(1, np.float32))
    env.reset(seed=1)
    assert not np.allclose(far.target.phases, p0)


def test_bad_settings_name_the_parameter():
    with pytest.raises(ValueError, match="incident_period"):
        gym.make("sph_gym/ReflectAbsorb-v0", incident_period=(1.4, 1.0))
    with pytest.raises(ValueError, match="ReflectAbsorb fixes reward"):
        gym.make("sph_gym/ReflectAbsorb-v0", reward="surface")
    with pytest.raises(ValueError, match="incident_absorption"):
        gym.make("sph_gym/WaveAbsorb-v1", incident_absorption=True)
    with pytest.raises(ValueError, match="ranges need"):
        gym.make("sph_gym/WaveAbsorb-v1", disturbance="paddle", incident_period=(1.0, 1.2))
    with pytest.raises(ValueError, match="ReflectAbsorb fixes reflection_window"):
        gym.make("sph_gym/ReflectAbsorb-v0", reflection_window="period")
    with pytest.raises(ValueError, match="whole number of dx"):
        gym.make("sph_gym/ReflectAbsorb-v0", length=3.245)
    from sph_gym.bound import reflection_reference
    with pytest.raises(ValueError, match="reset the env first"):
        reflection_reference(gym.make("sph_gym/ReflectAbsorb-v0"))
    with pytest.raises(ValueError, match="two periods"):
        reflection_reference(gym.make("sph_gym/WaveAbsorb-v1", disturbance="paddle",
                                      reward="reflected"))


def test_scheduled_absorber_interpolates_its_gain_on_the_period():
    from agents.baselines import ScheduledAbsorber
    env = gym.make("sph_gym/ReflectAbsorb-v0")
    pol = ScheduledAbsorber(env)                  # the tuned knots of agents.registry
    obs, info = env.reset(seed=0)
    pol.reset(obs, info)
    T = env.unwrapped.incident_period
    Ts, gs = zip(*pol.gain_schedule)
    assert pol.gain_factor == pytest.approx(np.interp(T, Ts, gs))
    assert min(gs) <= pol.gain_factor <= max(gs)
    assert pol.gain == pytest.approx(pol.gain_factor * np.sqrt(9.81 / 0.3), rel=1e-3)
    with pytest.raises(ValueError, match="gain_schedule"):
        ScheduledAbsorber(env, gain_schedule=((1.0, -0.5),), drift_time=0.0)
