"""Scripted policies: the Biesel sine wavemaker and the classic linear absorber.

Both are called as ``policy(obs, info) -> action`` after ``policy.reset(obs, info)``, with the
``info`` dict the environment returns (they read the simulated time and, for the sine, the
episode's target from it), so they run on one environment at a time."""
import math

import numpy as np

from solver import theory


class SineWall:
    """A sinusoidal paddle: position (S/2) r(t) sin(w t), S the stroke (m, peak to peak at the
    still-water level) and T the period (s); r ramps the amplitude up over ``ramp_periods``.
    The command for an interval is the velocity at its end (the env ramps to it)."""

    def __init__(self, env, stroke, period, ramp_periods=1.0):
        self.env = env.unwrapped
        if not (stroke > 0 and period > 0):
            raise ValueError(f"stroke and period must be > 0, got {stroke!r}, {period!r}")
        self.stroke, self.period, self.ramp = float(stroke), float(period), ramp_periods * period

    def reset(self, obs=None, info=None):
        pass

    def velocity(self, t):
        w = 2 * math.pi / self.period
        A = 0.5 * self.stroke
        if t < self.ramp:
            r, dr = t / self.ramp, 1.0 / self.ramp
        else:
            r, dr = 1.0, 0.0
        return A * (r * w * math.cos(w * t) + dr * math.sin(w * t))

    def __call__(self, obs, info):
        t = info["sim_time"] + self.env.dt
        u = self.velocity(t)
        return np.array([np.clip(u / self.env.max_speed, -1, 1)], dtype=np.float32)


class BieselSine(SineWall):
    """The sine that linear wavemaker theory says makes the episode's target wave:
    S = H* / (H/S)_Biesel(k d) at the target period (docs/physics.md, "Wavemakers")."""

    def __init__(self, env, ramp_periods=1.0, period_factor=1.0):
        self.period_factor = period_factor
        super().__init__(env, 1.0, 1.0, ramp_periods)
        self.ramp_periods = ramp_periods

    def reset(self, obs=None, info=None):
        e = self.env
        T = info["target_period"] * self.period_factor
        self.period = T
        self.stroke = theory.stroke_for_height(e.paddle, info["target_height"], T, e.depth)
        self.ramp = self.ramp_periods * T


class Zero:
    """Do nothing (the wall stays still)."""

    def __init__(self, env=None):
        pass

    def reset(self, obs=None, info=None):
        pass

    def __call__(self, obs, info):
        return np.zeros(1, dtype=np.float32)


class LinearAbsorber:
    """The classic linear absorber: the wall moves with the shallow-water particle velocity of
    a wave arriving at it, U = -gain sqrt(g/d) eta_wall (wall at x = 0 facing +x).

    ``deadband`` (m, default 0): elevations within +-deadband count as calm, and the band is
    subtracted from larger ones (a continuous soft threshold), so that the SPH surface's
    particle-scale noise (~0.1 dx) does not jitter the wall."""

    def __init__(self, env, gain=1.0, deadband=0.0):
        self.env = env.unwrapped
        if not (math.isfinite(gain) and gain > 0):
            raise ValueError(f"gain must be a finite number > 0, got {gain!r}")
        if not (math.isfinite(deadband) and 0 <= deadband < self.env.depth):
            raise ValueError(f"deadband must be in [0, depth) m, got {deadband!r}")
        self.gain, self.deadband = float(gain), float(deadband)

    def reset(self, obs=None, info=None):
        pass

    def __call__(self, obs, info):
        e = self.env
        eta = e.wall_elevation()
        eta = math.copysign(max(abs(eta) - self.deadband, 0.0), eta)
        u = -self.gain * math.sqrt(e.scene.physics.g / e.depth) * eta
        return np.array([np.clip(u / e.max_speed, -1, 1)], dtype=np.float32)


def rollout(env, policy, seed=None, options=None, record=None):
    """Run one episode; returns (return, n_steps, last info). ``record(env, obs, info)`` is
    called after reset and every step (for probes and frames)."""
    obs, info = env.reset(seed=seed, options=options)
    policy.reset(obs, info)
    if record is not None:
        record(env, obs, info)
    total, n = 0.0, 0
    while True:
        obs, r, term, trunc, info = env.step(policy(obs, info))
        total += r
        n += 1
        if record is not None:
            record(env, obs, info)
        if term or trunc:
            return total, n, info


# every scripted policy by name (agents.registry.ENV_BASELINES says which an env is compared with)
BASELINES = {"biesel_sine": BieselSine, "linear_absorber": LinearAbsorber, "zero": Zero}


def make_baseline(name, env):
    """The scripted policy ``name`` (a key of BASELINES) for ``env``."""
    if name not in BASELINES:
        raise ValueError(f"baseline (base) must be one of {sorted(BASELINES)}, got {name!r}")
    return BASELINES[name](env)
