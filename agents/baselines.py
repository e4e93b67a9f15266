"""Scripted policies: the Biesel sine wavemaker, the classic linear absorber and active wave
absorption (AWAS, a target motion plus the absorber's correction).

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
    S = stroke_factor H* / (H/S)_Biesel(k d) at the target period (docs/physics.md,
    "Wavemakers"), its amplitude ramped up over ``ramp_periods`` periods."""

    def __init__(self, env, ramp_periods=1.0, period_factor=1.0, stroke_factor=1.0):
        for name, v in (("ramp_periods", ramp_periods), ("period_factor", period_factor),
                        ("stroke_factor", stroke_factor)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
        if not (period_factor > 0 and stroke_factor > 0):
            raise ValueError("period_factor and stroke_factor must be > 0")
        self.period_factor, self.stroke_factor = float(period_factor), float(stroke_factor)
        super().__init__(env, 1.0, 1.0, ramp_periods)
        self.ramp_periods = ramp_periods

    def reset(self, obs=None, info=None):
        e = self.env
        T = info["target_period"] * self.period_factor
        self.period = T
        self.stroke = self.stroke_factor * theory.stroke_for_height(
            e.paddle, info["target_height"], T, e.depth)
        self.ramp = self.ramp_periods * T


class TunedBiesel(BieselSine):
    """The Biesel sine with its ramp and stroke tuned for the environment on seeds apart from
    the evaluation's (``agents.registry.TUNED_BASELINES``): a shorter ramp reaches the target
    sooner, and a slightly larger stroke makes up the solver's wave-height deficit."""

    def __init__(self, env, ramp_periods=None, stroke_factor=None):
        from agents.registry import tuned_settings
        st = tuned_settings(env, "tuned_biesel")
        super().__init__(env, st["ramp_periods"] if ramp_periods is None else ramp_periods,
                         stroke_factor=st["stroke_factor"] if stroke_factor is None else stroke_factor)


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
    a wave arriving at it, U = -gain G_0 eta_wall (wall at x = 0 facing +x), G_0 the long-wave
    gain of the paddle (``solver.wavegen.shallow_absorption_gain``): sqrt(g/d) for a piston,
    2 sqrt(g/d) for a flap (U its speed at the still-water level; a flap's face sweeps half
    the flux per unit of that speed). ``gain`` None: the paddle's default (``DEFAULT_GAIN``):
    1 for a piston; 0.75 for a flap, because with the env's 50 ms control interval (the
    command's ramp is a delay) the flap's loop is unstable above ~0.85 of the long-wave gain
    (WaveAbsorb-v1, linear backend, mode 1 at 0.018 m: -7.7 at 0.75, -11.2 at 0.85, -51 at
    0.9, -151 at 1; with 10 ms intervals 1 is best). Modes 1-3 at 0.75: -7.67 / -14.00 /
    -20.13; with the piston's gain (0.5 of the flap's) -9.60 / -14.94 / -20.18.

    ``deadband`` (m, default 0): elevations within +-deadband count as calm, and the band is
    subtracted from larger ones (a continuous soft threshold), so that the SPH surface's
    particle-scale noise (~0.1 dx) does not jitter the wall."""

    DEFAULT_GAIN = {"piston": 1.0, "flap": 0.75}

    def __init__(self, env, gain=None, deadband=0.0):
        self.env = env.unwrapped
        if gain is None:
            gain = self.DEFAULT_GAIN.get(self.env.paddle, 1.0)
        if not (math.isfinite(gain) and gain > 0):
            raise ValueError(f"gain must be a finite number > 0, got {gain!r}")
        if not (math.isfinite(deadband) and 0 <= deadband < self.env.depth):
            raise ValueError(f"deadband must be in [0, depth) m, got {deadband!r}")
        self.gain, self.deadband = float(gain), float(deadband)
        from solver.wavegen import shallow_absorption_gain
        self.g0 = shallow_absorption_gain(self.env.paddle, self.env.depth, self.env.scene.physics.g)

    def reset(self, obs=None, info=None):
        pass

    def __call__(self, obs, info):
        e = self.env
        eta = e.wall_elevation()
        eta = math.copysign(max(abs(eta) - self.deadband, 0.0), eta)
        u = -self.gain * self.g0 * eta
        return np.array([np.clip(u / e.max_speed, -1, 1)], dtype=np.float32)


class Awas:
    """Active wave absorption (AWAS) for the flume environments: the wall's SWL velocity is

        U = V_target + gain (eta_target - eta_wall) - (X - X_target) / drift_time

    eta_wall measured next to the wall (``env.wall_elevation()``, as the linear absorber).
    On WaveMachine-type envs the target is the episode's Biesel sine (``BieselSine``; its
    far-field elevation at the paddle, eta_target = m V_target / w, m = H/S of Biesel) and the
    gain is tuned to the target period, w / m(kd) (``solver.wavegen.absorption_gain``); on
    WaveAbsorb the target is still water and the gain is tuned to ``incident_period`` for
    the "paddle" disturbance, else the linear absorber's default (sqrt(g/d) for a piston,
    1.5 sqrt(g/d) for a flap; ``LinearAbsorber``). ``gain`` (1/s) overrides it; ``drift_time`` (s,
    default 10 target or incident periods, 0 = off) pulls the wall back to its target
    position so the absorber's low-frequency errors do not walk it to the end of its stroke."""

    def __init__(self, env, gain=None, drift_time=None, ramp_periods=1.0):
        self.env = env.unwrapped
        if gain is not None and not (math.isfinite(gain) and gain > 0):
            raise ValueError(f"gain must be a finite number > 0 (1/s), got {gain!r}")
        if drift_time is not None and not (math.isfinite(drift_time) and drift_time >= 0):
            raise ValueError(f"drift_time must be a finite number >= 0 s, got {drift_time!r}")
        self._gain, self._drift = gain, drift_time
        self.ramp_periods = ramp_periods
        self.target = None

    def reset(self, obs=None, info=None):
        from solver import wavegen
        e = self.env
        g = e.scene.physics.g
        info = info or {}
        period = None
        if "target_height" in info:
            self.target = BieselSine(e, self.ramp_periods)
            self.target.reset(obs, info)
            period = self.target.period
            self._m = theory.biesel_ratio(e.paddle, period, e.depth, g)
        else:
            self.target = None
            period = getattr(e, "incident_period", None) if getattr(e, "disturbance", "") == "paddle" else None
        if self._gain is not None:
            self.gain = self._gain
        elif period is not None:
            self.gain = wavegen.absorption_gain(e.paddle, period, e.depth, g)
        else:       # the linear absorber's default gain (stable with the control delay)
            self.gain = (LinearAbsorber.DEFAULT_GAIN.get(e.paddle, 1.0)
                         * wavegen.shallow_absorption_gain(e.paddle, e.depth, g))
        ref = period if period is not None else 2.0 * e.length / math.sqrt(g * e.depth)
        self.drift_time = 10.0 * ref if self._drift is None else self._drift

    def __call__(self, obs, info):
        e = self.env
        t = info["sim_time"] + e.dt
        x, _ = e.wall()
        if self.target is not None:
            v_t = self.target.velocity(t)
            x_t = self._target_position(t)
            w = 2 * math.pi / self.target.period
            eta_t = self._m * self.target.velocity(info["sim_time"]) / w
        else:
            v_t = x_t = eta_t = 0.0
        u = v_t + self.gain * (eta_t - e.wall_elevation())
        if self.drift_time > 0:
            u -= (x - x_t) / self.drift_time
        return np.array([np.clip(u / e.max_speed, -1, 1)], dtype=np.float32)

    def _target_position(self, t):
        s = self.target
        w = 2 * math.pi / s.period
        r = min(t / s.ramp, 1.0) if s.ramp > 0 else 1.0
        return 0.5 * s.stroke * r * math.sin(w * t)


class TunedAbsorber(Awas):
    """The strongest classic absorber for an environment: ``Awas`` toward still water,
    U = -gain_factor sqrt(g/d) eta_wall - X / drift_time, with the settings tuned for the
    environment on seeds apart from the evaluation's (``agents.registry.TUNED_BASELINES``;
    the grid and its results in docs/results.md, "The stroke-limited absorber")."""

    def __init__(self, env, gain_factor=None, drift_time=None):
        from agents.registry import tuned_settings
        e = env.unwrapped
        st = tuned_settings(env, "tuned_absorber")
        gf = st["gain_factor"] if gain_factor is None else gain_factor
        dt = st["drift_time"] if drift_time is None else drift_time
        if not (math.isfinite(gf) and gf > 0):
            raise ValueError(f"gain_factor must be a finite number > 0, got {gf!r}")
        self.gain_factor = float(gf)
        super().__init__(env, gain=self.gain_factor * math.sqrt(e.scene.physics.g / e.depth),
                         drift_time=dt)


class ScheduledAbsorber(Awas):
    """``TunedAbsorber`` with its gain scheduled on the episode's incident period (envs with
    regular incident waves of a drawn period, ReflectAbsorb-v0): U = -g_f(T) sqrt(g/d)
    eta_wall - X / drift_time, g_f interpolated linearly in T between the knots of
    ``gain_schedule`` ((period s, gain factor), ...; held flat beyond them), tuned per knot
    (``agents.registry.TUNED_BASELINES``; docs/results.md, "ReflectAbsorb-v0")."""

    def __init__(self, env, gain_schedule=None, drift_time=None):
        from agents.registry import tuned_settings
        st = tuned_settings(env, "scheduled_absorber") if gain_schedule is None or drift_time is None else {}
        sched = st.get("gain_schedule") if gain_schedule is None else gain_schedule
        try:
            knots = sorted((float(T), float(g)) for T, g in sched)
        except (TypeError, ValueError):
            knots = []
        if not knots or not all(math.isfinite(T) and T > 0 and math.isfinite(g) and g > 0
                                for T, g in knots):
            raise ValueError(f"gain_schedule must be ((period s > 0, gain factor > 0), ...), "
                             f"got {sched!r}")
        self.gain_schedule = tuple(knots)
        super().__init__(env, gain=1.0, drift_time=st.get("drift_time") if drift_time is None
                         else drift_time)

    def reset(self, obs=None, info=None):
        super().reset(obs, info)
        e = self.env
        T = getattr(e, "incident_period", None)
        if T is None:
            raise ValueError("ScheduledAbsorber needs an env with an incident_period "
                             "(regular incident waves)")
        Ts, gs = zip(*self.gain_schedule)
        self.gain_factor = float(np.interp(T, Ts, gs))
        self.gain = self.gain_factor * math.sqrt(e.scene.physics.g / e.depth)


class PlayedMotion:
    """Plays a wall velocity given at every sub-step end (``bound.velocity`` of
    ``sph_gym.bound.optimal_control_bound``) open loop: the command of each interval is the
    velocity at its end (the env ramps to it). How the optimum's motion fares in SPH."""

    def __init__(self, env, velocity, substeps):
        self.env = env.unwrapped
        u = np.asarray(velocity, dtype=np.float64)
        if u.ndim != 1 or u.size % substeps:
            raise ValueError(f"velocity must be a flat array of n_steps x substeps ({substeps}) "
                             f"values, got shape {u.shape}")
        self.u = u.reshape(-1, substeps)[:, -1]
        self.k = 0

    def reset(self, obs=None, info=None):
        self.k = 0

    def __call__(self, obs, info):
        u = self.u[min(self.k, len(self.u) - 1)]
        self.k += 1
        return np.array([np.clip(u / self.env.max_speed, -1, 1)], dtype=np.float32)


def steady_state_score(env, policy, seed=None, options=None):
    """(return, steady-state score) of one episode of a WaveMachine-type env: the score is the
    mean step reward over the steps whose ``info["steady_state"]`` is true (NaN if none)."""
    steady = []
    obs, info = env.reset(seed=seed, options=options)
    policy.reset(obs, info)
    total = 0.0
    while True:
        obs, r, term, trunc, info = env.step(policy(obs, info))
        total += r
        if info.get("steady_state"):
            steady.append(r)
        if term or trunc:
            return total, (float(np.mean(steady)) if steady else float("nan"))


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
BASELINES = {"biesel_sine": BieselSine, "tuned_biesel": TunedBiesel,
             "linear_absorber": LinearAbsorber, "awas": Awas, "tuned_absorber": TunedAbsorber,
             "scheduled_absorber": ScheduledAbsorber, "zero": Zero}


def _mpc(env):
    from agents.mpc import ModelPredictive    # scipy and clarabel, loaded when asked for
    return ModelPredictive(env)


# the model-based controllers (they solve a QP on the linear model at every step)
BASELINES["mpc"] = _mpc


def make_baseline(name, env):
    """The scripted policy ``name`` (a key of BASELINES) for ``env``."""
    if name not in BASELINES:
        raise ValueError(f"baseline (base) must be one of {sorted(BASELINES)}, got {name!r}")
    return BASELINES[name](env)
