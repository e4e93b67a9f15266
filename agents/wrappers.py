"""Environment wrappers for training: residual control on top of a scripted baseline.

Residual reinforcement learning (Johannink et al. 2019, "Residual Reinforcement Learning for
Robot Control", ICRA; Silver et al. 2018, "Residual Policy Learning"): the agent's action is a
correction added to a hand-designed controller, so training starts from the controller's
score instead of from a random wall that pumps the tank. ``agents.train`` applies the wrapper
named by a hyperparameter file's ``env_wrapper`` entry and records it in config.json, and
``agents.evaluate`` wraps the model's env the same way (the baselines run unwrapped).
"""
import importlib

import gymnasium as gym
import numpy as np

from agents.baselines import make_baseline as make_base


KINDS = ("add", "gain")


class ResidualAction(gym.Wrapper):
    """The wall command is ``clip(base(obs, info) + scale * a, -1, 1)`` (``kind="add"``) or
    ``clip(base(obs, info) * (1 + scale * a), -1, 1)`` (``kind="gain"``: the agent schedules
    the base controller's gain, so where the base is still -- a calm tank -- exploration
    makes no waves).

    Args:
        env: a sph_gym flume environment.
        base: the scripted controller the agent corrects (``"linear_absorber"`` for
            WaveAbsorb-v0, ``"biesel_sine"`` for WaveMachine-v0, or ``"zero"``).
        scale: the largest correction (in (0, 2]): a fraction of ``max_speed`` for "add", of
            the base's gain for "gain". Small values keep exploration from disturbing the
            tank; the agent cannot move further than ``scale`` from the base.
        kind: "add" or "gain".

    Action space: ``Box(-1, 1, (1,))``, the correction over ``scale``. Observation space: the
    env's observation with the base's command (in [-1, 1]) appended, so the agent sees what
    it is correcting. ``info["base_action"]`` and ``info["action"]`` give both commands.
    """

    def __init__(self, env, base="linear_absorber", scale=0.3, kind="add"):
        super().__init__(env)
        if not (isinstance(scale, (int, float)) and 0 < scale <= 2):
            raise ValueError(f"scale must be a number in (0, 2], got {scale!r}")
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        self.base_name, self.scale, self.kind = base, float(scale), kind
        self.base = make_base(base, env)
        lo, hi = env.observation_space.low, env.observation_space.high
        self.observation_space = gym.spaces.Box(np.append(lo, -1.0).astype(np.float32),
                                                np.append(hi, 1.0).astype(np.float32),
                                                dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self._base_action = np.zeros(1, dtype=np.float32)

    def _observe(self, obs, info):
        self._base_action = np.asarray(self.base(obs, info), dtype=np.float32).reshape(1)
        return np.append(obs, self._base_action).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.base.reset(obs, info)
        return self._observe(obs, info), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.size != 1 or not np.isfinite(a[0]):
            raise ValueError(f"action must be one finite number, got {action!r}")
        a = self.scale * np.clip(a, -1.0, 1.0)
        b = self._base_action
        total = np.clip(b * (1.0 + a) if self.kind == "gain" else b + a, -1.0, 1.0)
        obs, r, term, trunc, info = self.env.step(total.astype(np.float32))
        info = dict(info, base_action=float(self._base_action[0]), action=float(total[0]))
        return self._observe(obs, info), r, term, trunc, info


def resolve(spec):
    """A wrapper spec as hyperparameter files write it -- ``"module.Class"`` or
    ``{"module.Class": {kwargs}}`` -- as (class, kwargs)."""
    if isinstance(spec, str):
        path, kwargs = spec, {}
    elif isinstance(spec, dict) and len(spec) == 1:
        (path, kwargs), = spec.items()
        kwargs = dict(kwargs or {})
    else:
        raise ValueError(f"env_wrapper must be 'module.Class' or {{'module.Class': {{...}}}}, got {spec!r}")
    mod, _, name = path.rpartition(".")
    try:
        cls = getattr(importlib.import_module(mod), name)
    except (ImportError, AttributeError, ValueError) as e:
        raise ValueError(f"env_wrapper {path!r} cannot be imported: {e}") from None
    return cls, kwargs


def apply(env, spec):
    """``env`` wrapped as ``spec`` says: one spec, or a list applied in order (rl-zoo3's
    ``env_wrapper`` list), e.g. ``[{"agents.wrappers.ResidualAction": {}},
    {"gymnasium.wrappers.FrameStackObservation": {"stack_size": 3}}]``. None: unchanged."""
    if spec is None:
        return env
    for one in (spec if isinstance(spec, list) else [spec]):
        cls, kwargs = resolve(one)
        env = cls(env, **kwargs)
    return env


class Wrap:
    """Picklable ``wrapper_class`` for make_vec_env (SubprocVecEnv pickles it)."""

    def __init__(self, spec):
        self.spec = spec
        for one in (spec if isinstance(spec, list) else [spec]):
            resolve(one)           # fail here, not in a worker

    def __call__(self, env):
        return apply(env, self.spec)
