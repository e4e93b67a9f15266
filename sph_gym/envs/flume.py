"""The shared base of the flume environments: a 2-D (or 3-D) wave flume whose paddle at
x = 0 follows the agent's velocity commands, observed through a coarse height field.

Everything the tasks share lives here: configuration and its validation, the wall command
(ramped across the solver sub-steps of one control interval, within the actuator's stroke,
speed and acceleration limits), the observation of the height field, the settled-state cache,
rendering, and the solver failure path.
"""
import hashlib
import json
import math
import multiprocessing
import os

import gymnasium as gym
import numpy as np

from solver import Simulation, scenes
from solver.scene import _check_range

from ..presets import PRESETS

G = 9.81  # m/s^2
SOLVER_CACHE_VERSION = "7"   # bump when the solver's numerics change (invalidates caches)


def default_cache_dir():
    return os.environ.get("SPH_GYM_CACHE", os.path.join(os.path.expanduser("~"), ".cache", "sph_gym"))


class FlumeEnv(gym.Env):
    """Base class; see ``WaveMachineEnv`` and ``WaveAbsorbEnv`` for the tasks' spec sheets."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 20}

    # settled states shared by all envs of a process, keyed by configuration hash
    _settled_memory = {}

    def __init__(self, render_mode=None, *, dim=2, dx=None, depth=0.3, length=3.0, width=0.2,
                 paddle="piston", absorber=True, absorber_length=None, control_dt=0.05,
                 episode_seconds=10.0, n_bins=32, preset="fast", max_stroke=0.05,
                 max_speed=0.3, max_accel=3.0, settle_seconds=1.0, cache_dir=None,
                 threads=None, render_width=960, reference_period=1.0, far_paddle=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, "
                             f"got {render_mode!r}")
        if dim not in (2, 3) or isinstance(dim, bool):
            raise ValueError(f"dim must be 2 or 3, got {dim!r}")
        if paddle not in ("piston", "flap"):
            raise ValueError(f"paddle must be 'piston' or 'flap', got {paddle!r}")
        if preset not in PRESETS:
            raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}")
        _check_range("depth", depth, 0.02, 5.0)
        _check_range("length", length, 2 * depth, 200 * depth)
        _check_range("width", width, 0, lo_open=True)
        _check_range("control_dt", control_dt, 0.005, 1.0)
        _check_range("episode_seconds", episode_seconds, control_dt, 3600.0)
        if not (isinstance(n_bins, int) and 2 <= n_bins <= 1024):
            raise ValueError(f"n_bins must be an integer in [2, 1024], got {n_bins!r}")
        _check_range("max_stroke", max_stroke, 0, 0.25 * length, lo_open=True)
        if max_stroke > depth:
            raise ValueError(f"max_stroke must be at most the depth ({depth} m), got {max_stroke}")
        _check_range("max_speed", max_speed, 0, 0.5 * math.sqrt(G * depth), lo_open=True)
        _check_range("max_accel", max_accel, 0, 2 * G, lo_open=True)
        _check_range("settle_seconds", settle_seconds, 0, 60)
        _check_range("reference_period", reference_period, 0.1, 60, lo_open=True)
        if threads is not None and not (isinstance(threads, int) and threads >= 1):
            raise ValueError(f"threads must be an integer >= 1 or None, got {threads!r}")
        if not (isinstance(render_width, int) and 64 <= render_width <= 4096):
            raise ValueError(f"render_width must be an integer in [64, 4096], got {render_width!r}")
        self.render_mode = render_mode
        self._render_width = render_width
        pre = PRESETS[preset]
        if dx is None:
            dx = depth * pre["dx_over_depth"]
        _check_range("dx", dx, depth / 200, depth / 4)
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
        lever = depth if paddle == "flap" else 1.0
        self._lever = lever
        self.config = dict(dim=dim, dx=float(dx), depth=self.depth, length=self.length,
                           width=float(width), paddle=paddle, absorber=bool(absorber),
                           absorber_length=absorber_length, preset=preset,
                           max_stroke=self.max_stroke, max_speed=self.max_speed,
                           max_accel=self.max_accel, settle_seconds=float(settle_seconds),
                           reference_period=float(reference_period),
                           far_paddle=None if far_paddle is None else list(far_paddle))
        self.scene = scenes.wave_machine(
            dim=dim, dx=dx, depth=depth, length=length, width=width if dim == 3 else None,
            paddle=paddle, period=reference_period, stroke=2 * max_stroke, absorber=absorber,
            absorber_length=absorber_length, motion="commanded",
            max_speed=max_speed / lever, max_accel=max_accel / lever, physics=pre["physics"],
            probes=())
        if far_paddle is not None:
            # a sine piston in place of the far wall, at rest until the settling is over
            from dataclasses import replace

            from solver.motion import Sine
            stroke, period = (float(v) for v in far_paddle)
            _check_range("far_paddle stroke", stroke, 0, 0.5 * depth, lo_open=True)
            _check_range("far_paddle period", period, 0.1, 60)
            mot = Sine(0.5 * stroke, period, start=float(settle_seconds))
            planes = tuple(replace(p, motion=mot, name="far paddle") if p.name == "far wall" else p
                           for p in self.scene.planes)
            hi = list(self.scene.tank_hi)
            hi[0] += 0.5 * stroke + dx
            self.scene = replace(self.scene, planes=planes, tank_hi=tuple(hi))
        self.sim = Simulation(self.scene, threads=threads)
        # seconds of the first force evaluation: compile time, or ~0.1 s from Numba's cache
        self.first_call_seconds = self.sim.first_call_seconds
        self._cache_dir = default_cache_dir() if cache_dir is None else cache_dir
        self._t0 = self._settle(float(settle_seconds))
        self._settled = self.sim.snapshot()
        self.x_edges = np.linspace(0.0, self.length, n_bins + 1)
        self.x_centres = 0.5 * (self.x_edges[1:] + self.x_edges[:-1])
        # still-water level of the settled tank per bin: the weakly compressible fluid sits a
        # little lower than the nominal depth, and eta is measured from where it settled
        self._level = self.sim.surface_heights(self.x_edges)
        self._level_probe = {}
        self._renderer = None
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        n_task = len(self._task_bounds()[0])
        lo = np.concatenate([np.full(n_bins, -1.0), [-1.0, -1.0], self._task_bounds()[0]])
        hi = np.concatenate([np.full(n_bins, 3.0), [1.0, 1.0], self._task_bounds()[1]])
        assert len(lo) == n_bins + 2 + n_task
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

    # ----------------------------------------------------------------- settled state
    def _cache_key(self):
        blob = json.dumps({**self.config, "v": SOLVER_CACHE_VERSION}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    def _settle(self, seconds):
        """Bring the still tank to rest once per configuration: from memory, from the disk
        cache, or by simulating ``seconds`` and storing the result in both."""
        key = self._cache_key()
        snap = self._settled_memory.get(key)
        path = os.path.join(self._cache_dir, f"settled_{key}.npz")
        if snap is None and os.path.exists(path):
            try:
                with np.load(path, allow_pickle=False) as f:
                    snap = {k: f[k].copy() for k in f.files if k != "meta"}
                    meta = json.loads(str(f["meta"]))
                snap.update(meta["scalars"])
                snap["motions"] = meta["motions"]
            except (OSError, ValueError, KeyError):
                snap = None        # a stale or partial cache file: recompute
        if snap is None:
            self.sim.advance(seconds)
            snap = self.sim.snapshot()
            try:
                os.makedirs(self._cache_dir, exist_ok=True)
                arrays = {k: v for k, v in snap.items() if isinstance(v, np.ndarray)}
                meta = {"scalars": {k: v for k, v in snap.items()
                                    if not isinstance(v, (np.ndarray, list))},
                        "motions": snap["motions"]}
                tmp = path + f".{os.getpid()}.tmp.npz"
                np.savez(tmp, meta=json.dumps(meta), **arrays)
                os.replace(tmp, path)
            except OSError:
                pass               # a read-only cache directory only costs the settling
        self._settled_memory[key] = snap
        self.sim.restore(snap)
        return self.sim.time

    # ----------------------------------------------------------------- gym API
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.sim.restore(self._settled)
        self._last_action = 0.0
        self._substeps = 0
        self._reset_task(options or {})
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
        return [pl.name for pl in self.scene.planes].index("paddle")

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

    def _obs(self):
        eta = self.heights() / self.depth
        xw, vw = self.wall()
        obs = np.concatenate([eta, [xw / self.max_stroke, vw / self.max_speed], self._task_obs()])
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
