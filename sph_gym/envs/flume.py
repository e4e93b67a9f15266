"""The shared base of the flume environments: a 2-D (or 3-D) wave flume whose paddle at
x = 0 follows the agent's velocity commands, observed through a coarse height field.

Everything the tasks share lives here: configuration and its validation, the wall command
(ramped across the solver sub-steps of one control interval, within the actuator's stroke,
speed and acceleration limits), the observation of the height field, the settled-state cache,
rendering, and the solver failure path.
"""
import math
import multiprocessing

import gymnasium as gym
import numpy as np

from solver import Simulation, scenes, wavemakers
from solver.checks import check_choice, check_dim, check_int, check_range
from solver.modal import LinearTank, ModalSimulation
from solver.theory import G

from .. import cache
from ..presets import PRESETS

OBS_ETA_RANGE = (-1.0, 3.0)   # eta/d clip of the observation: a trough to the floor, a splash
# clip of the surface rate (d eta/dt) / sqrt(g d): a linear wave's is ~ its eta/d
OBS_RATE_RANGE = 3.0

WALL_GAUGE_DX = 2         # the absorbers' gauge: this many dx in front of the paddle

# what steps the water: the SPH solver, or the linear modal model of a closed tank
# (solver.modal: potential flow, thousands of env steps per second, for cheap pre-training)
BACKENDS = ("sph", "linear")
# the first observation's surface rate (there is no interval before it): "zero", or
# "velocity", d eta/dt from the particles' velocities, each drifted +-dt/2 (the modes' exact
# rate on the linear backend) -- a disturbance that starts flat and rising is then seen at reset
RESET_RATES = ("zero", "velocity")


class FlumeEnv(gym.Env):
    """Base class; see ``WaveMachineEnv`` and ``WaveAbsorbEnv`` for the tasks' spec sheets."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 20}

    def __init__(self, render_mode=None, *, dim=2, dx=None, depth=0.3, length=3.0, width=0.2,
                 paddle="piston", absorber=True, absorber_length=None, control_dt=0.05,
                 episode_seconds=10.0, n_bins=32, preset="fast", max_stroke=0.05,
                 max_speed=0.3, max_accel=3.0, settle_seconds=1.0, cache_dir=None,
                 threads=None, render_width=960, reference_period=1.0, far_paddle=None,
                 backend="sph", linear_modes=32, linear_zeta=0.0, linear_substep=0.01,
                 observe_rate=False, time_feature=False, reset_rate="zero"):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, "
                             f"got {render_mode!r}")
        check_dim(dim)
        wm = wavemakers.get(paddle)
        check_choice("preset", preset, PRESETS)
        check_range("depth", depth, 0.02, 5.0)
        check_range("length", length, 2 * depth, 200 * depth)
        check_range("width", width, 0, lo_open=True)
        check_range("control_dt", control_dt, 0.005, 1.0)
        check_range("episode_seconds", episode_seconds, control_dt, 3600.0)
        check_int("n_bins", n_bins, 2, 1024)
        check_range("max_stroke", max_stroke, 0, 0.25 * length, lo_open=True)
        if max_stroke > depth:
            raise ValueError(f"max_stroke must be at most the depth ({depth} m), got {max_stroke}")
        check_range("max_speed", max_speed, 0, 0.5 * math.sqrt(G * depth), lo_open=True)
        check_range("max_accel", max_accel, 0, 2 * G, lo_open=True)
        check_range("settle_seconds", settle_seconds, 0, 60)
        check_range("reference_period", reference_period, 0.1, 60, lo_open=True)
        if threads is not None:
            check_int("threads", threads, 1)
        check_int("render_width", render_width, 64, 4096)
        check_choice("backend", backend, BACKENDS)
        check_int("linear_modes", linear_modes, 1, 4096)
        check_range("linear_zeta", linear_zeta, 0, 1, hi_open=True)
        check_range("linear_substep", linear_substep, 1e-4, control_dt)
        if backend == "linear":
            # the modal model is a closed 2-D tank with one moving wall: refuse what it lacks
            if dim != 2:
                raise ValueError(f"backend='linear' is a 2-D model; dim must be 2, got {dim}")
            if absorber:
                raise ValueError("backend='linear' models a closed tank: absorber must be False "
                                 "(an absorbing zone is not in the modal model)")
            if far_paddle is not None:
                raise ValueError("backend='linear' has one moving wall: far_paddle is not modelled")
            if wm.name not in ("piston", "flap"):
                raise ValueError(f"backend='linear' knows the piston and the flap, got paddle={paddle!r}")
            if threads is not None or cache_dir is not None or settle_seconds != 1.0:
                raise ValueError("threads, cache_dir and settle_seconds apply to backend='sph' "
                                 "only: the linear model compiles nothing and starts still")
        elif (linear_modes, linear_zeta, linear_substep) != (32, 0.0, 0.01):
            raise ValueError("linear_modes, linear_zeta and linear_substep apply to backend='linear' only")
        if far_paddle is not None and not isinstance(far_paddle, dict):
            try:
                ok = len(far_paddle) == 2
            except TypeError:
                ok = False
            if not ok:
                raise ValueError(f"far_paddle must be (stroke m, period s) or a wave-motion dict "
                                 f"(solver.scenes.wave_machine), got {far_paddle!r}")
        if isinstance(far_paddle, dict) and "start" in far_paddle:
            raise ValueError("far_paddle's start is the end of the settling (settle_seconds); "
                             "do not give it")
        for name, flag in (("observe_rate", observe_rate), ("time_feature", time_feature)):
            if not isinstance(flag, bool):
                raise ValueError(f"{name} must be True or False, got {flag!r}")
        check_choice("reset_rate", reset_rate, RESET_RATES)
        if reset_rate != "zero" and not observe_rate:
            raise ValueError(f"reset_rate={reset_rate!r} sets the surface rate of the first "
                             "observation: it needs observe_rate=True")
        self.observe_rate, self.time_feature = observe_rate, time_feature
        self.reset_rate = reset_rate
        self.render_mode = render_mode
        self._render_width = render_width
        pre = PRESETS[preset]
        if dx is None:
            dx = depth * pre["dx_over_depth"]
        check_range("dx", dx, depth / 200, depth / 4)
        self.depth, self.length, self.paddle, self.dim = float(depth), float(length), paddle, dim
        self.n_bins, self.episode_seconds = n_bins, float(episode_seconds)
        self.max_stroke, self.max_speed, self.max_accel = float(max_stroke), float(max_speed), float(max_accel)
        self._control_dt = float(control_dt)
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / control_dt)))
        # worker processes (SubprocVecEnv, async vector envs) get one Numba thread each:
        # oversubscribed spin-waiting threads on 2 cores are several times slower
        if threads is None and multiprocessing.parent_process() is not None:
            threads = 1
        # a flap's commands are angular: the stroke and speed are given at the still-water level
        lever = wm.lever(depth)
        self._lever = lever
        self.config = dict(dim=dim, dx=float(dx), depth=self.depth, length=self.length,
                           width=float(width), paddle=paddle, absorber=bool(absorber),
                           absorber_length=absorber_length, preset=preset,
                           max_stroke=self.max_stroke, max_speed=self.max_speed,
                           max_accel=self.max_accel, settle_seconds=float(settle_seconds),
                           reference_period=float(reference_period),
                           far_paddle=None if far_paddle is None else
                           (dict(far_paddle) if isinstance(far_paddle, dict) else list(far_paddle)),
                           backend=backend)
        if backend == "linear":
            self.config.update(linear_modes=linear_modes, linear_zeta=float(linear_zeta),
                               linear_substep=float(linear_substep))
        self.backend = backend
        self.scene = scenes.wave_machine(
            dim=dim, dx=dx, depth=depth, length=length, width=width if dim == 3 else None,
            paddle=paddle, period=reference_period, stroke=2 * max_stroke, absorber=absorber,
            absorber_length=absorber_length, motion="commanded",
            max_speed=max_speed / lever, max_accel=max_accel / lever, scheme=pre["scheme"],
            probes=(), far_paddle=None if far_paddle is None else
            (dict(far_paddle, start=float(settle_seconds)) if isinstance(far_paddle, dict) else
             (float(far_paddle[0]), float(far_paddle[1]), float(settle_seconds))))
        if backend == "sph":
            self.sim = Simulation(self.scene, threads=threads)
            # seconds of the first force evaluation: compile time, or ~0.1 s from Numba's cache
            self.first_call_seconds = self.sim.first_call_seconds
            self._settled = cache.settle(self.sim, float(settle_seconds), cache_dir)
        else:
            ph = self.scene.physics
            self.tank = LinearTank(length, depth, paddle, n_modes=linear_modes, zeta=linear_zeta,
                                   g=ph.g, rho=ph.rho0)
            wall = self.scene.planes[[pl.name for pl in self.scene.planes].index("paddle")].motion
            self.sim = ModalSimulation(self.tank, wall, lever=lever, max_substep=linear_substep,
                                       scene=self.scene)
            self.first_call_seconds = 0.0
            self._settled = self.sim.snapshot()   # the model's still tank is exact: no settling
        self._t0 = self.sim.time
        self.x_edges = np.linspace(0.0, self.length, n_bins + 1)
        self.x_centres = 0.5 * (self.x_edges[1:] + self.x_edges[:-1])
        # still-water level of the settled tank per bin: the weakly compressible fluid sits a
        # little lower than the nominal depth, and eta is measured from where it settled
        self._level = self.sim.surface_heights(self.x_edges)
        self._level_probe = {}
        self._renderer = None
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        n_task = len(self._task_bounds()[0])
        nr = n_bins if observe_rate else 0
        nt = 1 if time_feature else 0
        lo = np.concatenate([np.full(n_bins, OBS_ETA_RANGE[0]), np.full(nr, -OBS_RATE_RANGE),
                             [-1.0, -1.0], np.zeros(nt), self._task_bounds()[0]])
        hi = np.concatenate([np.full(n_bins, OBS_ETA_RANGE[1]), np.full(nr, OBS_RATE_RANGE),
                             [1.0, 1.0], np.ones(nt), self._task_bounds()[1]])
        assert len(lo) == n_bins + nr + 2 + nt + n_task
        self._eta_prev = np.zeros(n_bins)
        self.observation_space = gym.spaces.Box(lo.astype(np.float32), hi.astype(np.float32),
                                                dtype=np.float32)
        self._last_action = 0.0
        self._substeps = 0

    def numba_threads(self):
        """Numba threads this process uses (1 in vector-env workers unless ``threads`` is set)."""
        import numba
        return numba.get_num_threads()

    # ----------------------------------------------------------------- timing
    @property
    def dt(self):
        """Control interval (s): simulated time per ``step``."""
        return self._control_dt

    @property
    def time(self):
        """Simulated seconds since the episode started."""
        return self.sim.time - self._t0

    # ----------------------------------------------------------------- gym API
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.sim.restore(self._settled)
        self._last_action = 0.0
        self._substeps = 0
        self._reset_task(options or {})
        self._eta_prev = None
        return self._obs(), self._info()

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.size != 1 or a.ndim > 1:
            raise ValueError(f"action must have shape (1,), got shape {a.shape}")
        a = float(a.reshape(-1)[0])
        if not math.isfinite(a):
            raise ValueError(f"action must be finite, got {a!r}")
        a = min(max(a, -1.0), 1.0)        # out-of-range actions are clipped (documented)
        self._command(a)
        self._substeps = self.sim.advance(self.dt)
        self._last_action = a
        self._after_step()
        obs = self._obs()
        reward = float(self._reward(a))
        truncated = self.time >= self.episode_seconds - 1e-9
        if self.render_mode == "human":
            self.render()
        return obs, reward, False, truncated, self._info()

    def _command(self, a):
        self.sim.command_wall(a * self.max_speed / self._lever, self.dt)

    # ----------------------------------------------------------------- observation
    def wall(self):
        """(position m, velocity m/s) of the paddle at the still-water level."""
        x, v, _ = self.sim.wall_state(self._paddle_index())
        return x * self._lever, v * self._lever

    def _paddle_index(self):
        return self.sim.plane_index("paddle")

    def heights(self):
        """Surface elevation eta (m) in the n_bins bins of x_edges, from the settled level."""
        return self.sim.surface_heights(self.x_edges) - self._level

    def elevation(self, x):
        """Surface elevation eta (m) at x, from the settled level there."""
        key = round(float(x), 9)
        if key not in self._level_probe:
            snap = self.sim.snapshot()
            self.sim.restore(self._settled)
            self._level_probe[key] = self.sim.probe(x)
            self.sim.restore(snap)
        return self.sim.probe(x) - self._level_probe[key]

    def wall_elevation(self):
        """Surface elevation (m) next to the paddle (``WALL_GAUGE_DX`` dx in front of its rest
        position), where the absorbers of ``agents.baselines`` measure it."""
        return self.elevation(WALL_GAUGE_DX * self.scene.dx)

    def _obs(self):
        eta_m = self.heights()
        eta = eta_m / self.depth
        parts = [eta]
        if self.observe_rate:
            # the surface's rate over the last interval: with the elevations it gives the
            # modes' phases, which one height field alone does not; at reset zero, or the
            # particles' velocities' (reset_rate="velocity")
            if self._eta_prev is not None:
                rate = (eta_m - self._eta_prev) / self.dt
            elif self.reset_rate == "velocity":
                # the particles drifted +-dt/2 at their velocities: the rate over an interval
                # centred on now, as the later observations' differences measure it (an
                # instantaneous rate jumps where a lattice column sits on a bin's hat kink)
                rate = self.sim.surface_rates(self.x_edges, eps=0.5 * self.dt)
            else:
                rate = np.zeros_like(eta_m)
            parts.append(rate / math.sqrt(G * self.depth))
        self._eta_prev = eta_m
        xw, vw = self.wall()
        parts.append([xw / self.max_stroke, vw / self.max_speed])
        if self.time_feature:
            parts.append([min(self.time / self.episode_seconds, 1.0)])
        parts.append(self._task_obs())
        obs = np.concatenate(parts)
        return np.clip(obs, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def _info(self):
        xw, vw = self.wall()
        return {"sim_time": self.time, "wall_position": xw, "wall_velocity": vw,
                "substeps": self._substeps, "max_density_error": self.sim.density_error(),
                **self._task_info()}

    # ----------------------------------------------------------------- rendering
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' "
                            "or 'human' to gym.make")
            return None
        if self._renderer is None:
            from ..rendering import FlumeRenderer
            self._renderer = FlumeRenderer(self.sim, self._render_width)
        frame = self._renderer.rgb(self.sim, speed_scale=1.5 * self.max_speed,
                                   **self._render_overlay())
        if self.render_mode == "human":
            self._renderer.show(frame, self.metadata["render_fps"])
            return None
        return frame

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ----------------------------------------------------------------- task hooks
    def _task_bounds(self):
        return np.zeros(0), np.zeros(0)

    def _task_obs(self):
        return np.zeros(0)

    def _task_info(self):
        return {}

    def _reset_task(self, options):
        pass

    def _after_step(self):
        pass

    def _reward(self, a):
        raise NotImplementedError

    def _render_overlay(self):
        return {}
