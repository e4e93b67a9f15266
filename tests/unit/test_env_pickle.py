"""Environments pickle (Gymnasium's test_pickle_env): a copy continues exactly like the
original."""
import pickle

import gymnasium as gym
import numpy as np
import pytest

import sph_gym


@pytest.mark.parametrize("env_id", sph_gym.ENV_IDS)
def test_pickle_env(env_id):
    env = gym.make(env_id, episode_seconds=0.5)
    obs, info = env.reset(seed=3)
    copy = pickle.loads(pickle.dumps(env))
    a = np.array([0.7], dtype=np.float32)
    for _ in range(3):
        o1, r1, *_ = env.step(a)
        o2, r2, *_ = copy.step(a)
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2
    o1, _ = env.reset(seed=4)
    o2, _ = copy.reset(seed=4)
    np.testing.assert_array_equal(o1, o2)
