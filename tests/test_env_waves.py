"""The environments with the new wave motions (solver.wavegen): an irregular incident sea
for WaveAbsorb-v0's "paddle" disturbance, a wave-motion far paddle, and the AWAS baseline
(agents.baselines.Awas) against the classic linear absorber and the Biesel sine."""
import math

import gymnasium as gym
import numpy as np
import pytest

import sph_gym  # noqa: F401
from agents.baselines import Awas, BieselSine, LinearAbsorber, Zero, make_baseline, rollout


def test_awas_and_the_linear_absorber_both_absorb_incident_waves():
    """Regular incident waves (T 1.2 s, deterministic: every seed is the same episode): AWAS
    (the gain tuned to the period) and the linear absorber (the shallow-water gain) each
    remove more than half of what doing nothing leaves, and they agree within 10 %: -95.1 and
    -98.7 (zero -202.3) at d/10. Which one wins is within the discretisation's reach: the
    claim that the tuned gain wins (-86.3 against -90.9 at d/10 before the delta term's
    hydrostatic fix) did not survive d/20 (-76.7 against -73.8 with that solver, -75.7
    against -72.1 with a first version of the fix), so it is not asserted.

    The same episodes scored on the reflected waves alone (``reward="reflected"``: the
    dynamics do not depend on the reward, so one rollout gives both scores; the surface
    reward is rebuilt from ``info``): both absorbers send back under 15 % of the incident
    height at the incident period over the last 3 s (measured 0.06-0.09) and score above -5
    (-2.2 / -2.4 for the same episodes on v1, whose dynamics are v0's), while the still wall reflects (Kr above 0.5; the tank between it
    and the generating paddle resonates) and scores below -40 (-89)."""
    env = gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", reward="reflected")
    out = {}
    for name, pol in (("awas", Awas(env)), ("linear", LinearAbsorber(env)), ("zero", Zero())):
        infos = []
        R_refl, *_ = rollout(env, pol, seed=0, record=lambda e, o, i: infos.append(i))
        R_surf = -sum(min(i["energy"] / i["initial_energy"], 4.0) for i in infos[1:])
        kr = [i["reflection_coefficient"] for i in infos if i["sim_time"] >= 7.0 - 1e-9]
        out[name] = (R_surf, R_refl, float(np.median(kr)))
    (R_awas, Rr_awas, kr_awas), (R_lin, Rr_lin, kr_lin), (R_0, Rr_0, kr_0) = out.values()
    assert R_awas > 0.5 * R_0 and R_lin > 0.5 * R_0, out
    assert abs(R_awas - R_lin) < 0.1 * abs(R_lin), out
    assert kr_awas < 0.15 and kr_lin < 0.15 and kr_0 > 0.5, out
    assert Rr_awas > -5 and Rr_lin > -5 and Rr_0 < -40, out


def test_reflected_reward_needs_regular_incident_waves():
    with pytest.raises(ValueError, match="reward='reflected'"):
        gym.make("sph_gym/WaveAbsorb-v0", reward="reflected")
    with pytest.raises(ValueError, match="incident_motion"):
        gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", reward="reflected",
                 incident_motion="jonswap")


def test_irregular_incident_sea_redraws_its_phases_per_episode():
    env = gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", incident_motion="jonswap",
                   incident_height=0.02, incident_period=1.2, episode_seconds=2.0)
    u = env.unwrapped
    far = u.scene.planes[u.sim.plane_index("far paddle")].motion

    def phases(seed):
        env.reset(seed=seed)
        return far.phases.copy()
    a, b, a2 = phases(0), phases(1), phases(0)
    assert np.array_equal(a, a2) and not np.allclose(a, b)
    _, info = env.reset(seed=0)
    assert info["incident_motion"] == "jonswap"
    ph = u.scene.physics
    assert info["initial_energy"] == pytest.approx(ph.rho0 * ph.g * 0.02 ** 2 / 16 * u.length * u.scene.width)
    R_awas, *_ = rollout(env, Awas(env), seed=0)
    R_0, *_ = rollout(env, Zero(), seed=0)
    assert R_awas > R_0


def test_second_order_incident_sea_follows_its_phases():
    """``incident_order=2``: the far paddle generates the irregular sea to second order, and
    its second-order motion is recomputed with every episode's phases (the pairs' terms
    move with phi_a +- phi_b); only irregular incident seas take it."""
    env = gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", incident_motion="jonswap",
                   incident_height=0.02, incident_period=1.2, episode_seconds=1.0,
                   incident_order=2)
    u = env.unwrapped
    far = u.scene.planes[u.sim.plane_index("far paddle")].motion
    assert far.order == 2 and far.second_order == "both"
    env.reset(seed=0)
    x2_a = far.x2.copy()
    env.reset(seed=1)
    assert not np.allclose(far.x2, x2_a)
    env.reset(seed=0)
    assert np.allclose(far.x2, x2_a, rtol=1e-12, atol=0)
    _, r, *_ = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    assert np.isfinite(r)
    with pytest.raises(ValueError, match="incident_order"):
        gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", incident_order=2)


def test_awas_makes_the_wavemachine_target_like_the_biesel_sine():
    """On WaveMachine-v0 the AWAS's target is the Biesel sine; with the far absorbing zone
    there is little to absorb, so the returns agree within 8 %: seed 0 -44.5 vs -47.1 (AWAS
    5.6 % higher; seeds 0-4: 1.5-5.6 % higher; -44.4 vs -45.6 before the delta term's
    hydrostatic fix, which lowered the sine's return more than the AWAS's)."""
    env = gym.make("sph_gym/WaveMachine-v0")
    R_awas, *_ = rollout(env, Awas(env), seed=0)
    R_sine, *_ = rollout(env, BieselSine(env), seed=0)
    assert R_awas == pytest.approx(R_sine, rel=0.08)
    assert isinstance(make_baseline("awas", env), Awas)


def test_wave_motion_settings_are_checked():
    with pytest.raises(ValueError, match="incident_motion"):
        gym.make("sph_gym/WaveAbsorb-v0", disturbance="paddle", incident_motion="tsunami")
    with pytest.raises(ValueError, match="incident_motion"):
        gym.make("sph_gym/WaveAbsorb-v0", incident_motion="jonswap")
    from sph_gym.envs.flume import FlumeEnv
    with pytest.raises(ValueError, match="start"):
        FlumeEnv(absorber=False, far_paddle={"motion": "jonswap", "hs": 0.02, "start": 1.0})
    env = gym.make("sph_gym/WaveAbsorb-v0")
    with pytest.raises(ValueError, match="gain"):
        Awas(env, gain=-1.0)
    with pytest.raises(ValueError, match="drift_time"):
        Awas(env, drift_time=math.inf)
