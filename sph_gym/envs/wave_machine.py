"""WaveMachine-v0: make a target regular wave with a wavemaker."""
import math

import numpy as np

from solver import theory
from solver.checks import check_range
from solver.diagnostics import harmonic_fit

from .flume import FlumeEnv

REWARD_WINDOW_PERIODS = 2.0   # fit window; one period let a 1.6x-period wave score -0.24


class WaveMachineEnv(FlumeEnv):
    """
    ## Description
    A 2-D SPH wave flume (depth ``depth``, length ``length``) with a wavemaker at x = 0 -- a
    piston, or a flap hinged on the floor (``paddle="flap"``) -- and an absorbing zone in front
    of the far wall. Each episode draws a target regular wave, height H* and period T*, below
    breaking. The agent drives the paddle and must make that wave in the probe region, a few
    depths from the paddle (centred at ``probe_depths * depth``), where the evanescent modes of
    linear wavemaker theory have decayed. The Biesel sine (``agents.baselines.BieselSine``)
    solves it to within the solver's wave-height error; zero action or a wrong period do not.

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the paddle velocity command at the still-water level, as a
    fraction of ``max_speed`` (m/s; for a flap the angular velocity is that speed over the
    depth). The command is ramped linearly across the solver sub-steps of one control interval
    (no velocity jumps) and limited by the actuator: acceleration ``max_accel`` (m/s^2), speed
    ``max_speed`` and stroke +-``max_stroke`` (m; the paddle brakes to stop at its ends).
    Out-of-range actions are clipped to [-1, 1]; NaN/inf or a wrong shape raise ValueError.

    ## Observation Space
    ``Box(float32)`` of ``n_bins + 6`` values:
    * ``n_bins`` surface elevations eta/d (column heights of the SPH water over the bins of
      [0, length]), clipped to [-1, 3];
    * paddle position / max_stroke and paddle velocity / max_speed, in [-1, 1];
    * target H*/d (in [0, 1]), target T* / period_range[1] (in (0, 1]), and the target phase
      sin(2 pi t / T*), cos(2 pi t / T*) -- a clock the policy can lock onto.

    ## Rewards
    After each control interval the probe elevation eta_p(t) over the last 2 T* seconds is fitted
    with a regular wave of the target period, ``c + a cos(w* t) + b sin(w* t)``, giving the
    measured height ``H = 2 sqrt(a^2 + b^2)`` and the residual rms ``e`` (energy at other
    frequencies). The reward is

        r = -min(1, ((H - H*)^2 + 8 e^2) / H*^2) - action_penalty * a^2

    so a step's reward lies in [-1 - action_penalty, 0]: 0 for the target wave, -1 for a still
    surface, about -1 for a wave of the target height but the wrong period. The first
    interval-windows of an episode (before the wave reaches the probe) cost every policy alike.

    ## Starting State
    The settled still tank (computed once per configuration, cached in memory and under
    ``cache_dir``), paddle at rest at x = 0. H* ~ U(height_range) and T* ~ U(period_range) are
    drawn from ``self.np_random``; ``reset(options={"height": H, "period": T})`` fixes them.

    ## Episode End
    ``truncated`` after ``episode_seconds`` of simulated time (default 10 s, 200 steps of
    0.05 s). ``terminated`` is never set: there is no terminal state. A solver failure raises
    ``solver.SimulationError`` with time, step and particle.

    ## Arguments
    ``gym.make("sph_gym/WaveMachine-v0", **kwargs)`` with, besides those of the flume base
    (``dim`` 2 or 3, ``dx`` m (default depth/10, the "fast" preset), ``depth`` m, ``length`` m,
    ``paddle``, ``control_dt`` s, ``episode_seconds`` s, ``n_bins``, ``preset``,
    ``max_stroke`` / ``max_speed`` / ``max_accel`` (default: 1.5x what the largest Biesel
    target needs), ``cache_dir``, ``threads``, ``observe_rate`` (append the bins' rates
    (d eta/dt)/sqrt(g d) after the elevations; ``reset_rate`` "zero" (default) or "velocity":
    the first observation's, from the particles' velocities) and ``time_feature`` (append time /
    episode_seconds after the paddle's state); ``backend="linear"`` is refused: the modal
    model has no absorbing zone):
    * ``height_range`` (m), default (0.04, 0.12) x depth; must stay below 0.8x the breaking
      height (Miche: H/L = 0.142 tanh kd; McCowan: H/d = 0.78) at every period of the range;
    * ``period_range`` (s), default (0.8, 1.4) s for 0.3 m of water (scaled by sqrt(d/0.3));
    * ``probe_depths``: probe position in depths from the paddle (default 3, range [2, 10]);
    * ``action_penalty``: weight of a^2 (default 0.01).

    ``info``: ``sim_time`` (s), ``wall_position`` (m), ``wall_velocity`` (m/s),
    ``wave_height`` (measured H, m), ``target_height``, ``target_period``, ``substeps`` (solver
    steps in the interval), ``max_density_error``, ``steady_start`` (s: when the target wave's
    front, at the group velocity, has reached the probe and the reward's 2 T* window has filled
    after it) and ``steady_state`` (sim_time >= steady_start). The *steady-state score* is the
    mean reward over the steps with ``steady_state`` true (``agents.baselines
    .steady_state_score``): the return is dominated by the start-up (97 % of the Biesel sine's
    comes in the first 80 steps), the steady-state score says how well the wave is made once
    it is there.
    """

    def __init__(self, render_mode=None, *, height_range=None, period_range=None, probe_depths=3.0,
                 action_penalty=0.01, depth=0.3, paddle="piston", max_stroke=None, max_speed=None,
                 max_accel=None, length=None, **kwargs):
        check_range("depth", depth, 0.02, 5.0)
        scale = math.sqrt(depth / 0.3)
        pr = (0.8 * scale, 1.4 * scale) if period_range is None else tuple(float(p) for p in period_range)
        hr = (0.04 * depth, 0.12 * depth) if height_range is None else tuple(float(h) for h in height_range)
        if len(pr) != 2 or not (0 < pr[0] <= pr[1]) or not all(map(math.isfinite, pr)):
            raise ValueError(f"period_range must be (T_min, T_max) with 0 < T_min <= T_max, got {period_range!r}")
        if len(hr) != 2 or not (0 < hr[0] <= hr[1]) or not all(map(math.isfinite, hr)):
            raise ValueError(f"height_range must be (H_min, H_max) with 0 < H_min <= H_max, got {height_range!r}")
        Ts = np.linspace(pr[0], pr[1], 9)
        h_break = min(theory.breaking_height(T, depth) for T in Ts)
        if hr[1] > 0.8 * h_break:
            raise ValueError(f"height_range max {hr[1]} m crosses 0.8x the breaking height "
                             f"({0.8 * h_break:.4g} m: Miche steepness / McCowan depth limit over "
                             f"period_range {pr}); lower it")
        check_range("probe_depths", probe_depths, 2.0, 10.0)
        check_range("action_penalty", action_penalty, 0.0, 1.0)
        # the actuator must reach the largest Biesel target with margin
        need_half = max(theory.stroke_for_height(paddle, hr[1], T, depth) for T in Ts) / 2
        need_speed = max(theory.stroke_for_height(paddle, hr[1], T, depth) / 2 * 2 * math.pi / T for T in Ts)
        need_acc = max(theory.stroke_for_height(paddle, hr[1], T, depth) / 2 * (2 * math.pi / T) ** 2 for T in Ts)
        max_stroke = 1.5 * need_half if max_stroke is None else max_stroke
        max_speed = 1.5 * need_speed if max_speed is None else max_speed
        max_accel = 2.0 * need_acc if max_accel is None else max_accel
        if length is None:
            length = probe_depths * depth + 0.5 * theory.wavelength(pr[1], depth) + theory.wavelength(pr[1], depth)
        self.period_range, self.height_range = pr, hr
        self.probe_x = probe_depths * depth
        self.action_penalty = float(action_penalty)
        super().__init__(render_mode, depth=depth, paddle=paddle, max_stroke=max_stroke,
                         max_speed=max_speed, max_accel=max_accel, length=length,
                         absorber_length=theory.wavelength(pr[1], depth),
                         reference_period=pr[1], **kwargs)
        for name, need, have in (("max_stroke", need_half, self.max_stroke),
                                 ("max_speed", need_speed, self.max_speed),
                                 ("max_accel", need_acc, self.max_accel)):
            if have < need:
                raise ValueError(f"{name}={have:.4g} cannot make the largest target wave "
                                 f"(Biesel needs {need:.4g}); raise it or lower height_range")
        self.target_height = hr[0]
        self.target_period = pr[0]
        self._probe = []
        self._measured = None

    # ----------------------------------------------------------------- task
    def _reset_task(self, options):
        H = options.get("height")
        T = options.get("period")
        self.target_height = float(self.np_random.uniform(*self.height_range)) if H is None else float(H)
        self.target_period = float(self.np_random.uniform(*self.period_range)) if T is None else float(T)
        if not (self.target_height > 0 and self.target_period > 0):
            raise ValueError("options height and period must be > 0")
        self._probe = [(self.time, self.elevation(self.probe_x))]
        self._measured = None
        # the steady state: the target wave's front (group velocity) has reached the probe and
        # the reward's fit window has filled after it; a policy-independent time
        self.steady_start = (self.probe_x / theory.group_velocity(self.target_period, self.depth,
                                                                  self.scene.physics.g)
                             + REWARD_WINDOW_PERIODS * self.target_period)

    def _after_step(self):
        self._probe.append((self.time, self.elevation(self.probe_x)))
        self._measured = None      # the reward and info read one fit

    def measured_wave(self):
        """(H, residual rms) of the probe signal over the last two target periods (m)."""
        if self._measured is None:          # cleared whenever the probe record changes
            self._measured = self._fit_wave()
        return self._measured

    def _fit_wave(self):
        T = self.target_period
        n = max(4, int(round(REWARD_WINDOW_PERIODS * T / self.dt)) + 1)
        pts = np.array(self._probe[-n:])
        if len(pts) < 4:
            return 0.0, 0.0
        H, res = harmonic_fit(pts[:, 0], pts[:, 1], T)
        return H, float(np.sqrt(np.mean(res ** 2)))

    def _reward(self, a):
        H, e = self.measured_wave()
        Hs = self.target_height
        err = ((H - Hs) ** 2 + 8.0 * e * e) / (Hs * Hs)
        return -min(1.0, err) - self.action_penalty * a * a

    def _task_bounds(self):
        return np.array([0.0, 0.0, -1.0, -1.0]), np.array([1.0, 1.0, 1.0, 1.0])

    def _task_obs(self):
        ph = 2 * math.pi * self.time / self.target_period
        return np.array([self.target_height / self.depth, self.target_period / self.period_range[1],
                         math.sin(ph), math.cos(ph)])

    def _task_info(self):
        return {"wave_height": self.measured_wave()[0], "target_height": self.target_height,
                "target_period": self.target_period, "steady_start": self.steady_start,
                "steady_state": bool(self.time >= self.steady_start - 1e-9)}

    def _render_overlay(self):
        d = self.depth
        xs = np.linspace(self.probe_x - 0.5 * d, self.probe_x + 0.5 * d, 60)
        k = theory.wavenumber(self.target_period, d)
        w = 2 * math.pi / self.target_period
        eta = 0.5 * self.target_height * np.cos(k * xs - w * self.time)
        return {"probe_x": (self.probe_x - 0.5 * d, self.probe_x + 0.5 * d), "target": (xs, eta)}
