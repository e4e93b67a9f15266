"""``Simulation``: runs one ``Scene``. It owns what every SPH scheme shares -- the particles
(positions, velocities, density, pressure, ids), the neighbour lists, the walls and their
motions, the absorbing zone, snapshots and the diagnostics -- and delegates the step itself to
the scene's scheme (``solver.schemes``).

State is struct-of-arrays in float64, reordered by cell whenever the neighbour lists are
rebuilt, for memory locality; ``pid`` maps the storage order back to the particle ids a user
sees, so ``state``, ``set_velocity`` and every diagnostic work in creation order.
"""
import math
import pickle
import time as _time
from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from . import diagnostics
from .eos import SPRAY_DEFICIT
from .kernels import make_kernel
from .lattice import lattice_particles
from .motion import ROTATE, Commanded
from .neighbors import Neighbours, build_verlet, grid_shape, n_slabs, permute, permute_rows, \
    slab_starts, sort_by_cell
from .schemes.base import S_ABSORBED, S_BAD, S_IMPULSE_WORK, S_NHIT, S_VMAX, S_WALL_POWER, Domain
from .walls import PlaneTable, Walls, wall_tables

SKIN = 0.15            # Verlet-list skin over H: lists are rebuilt when a particle moved skin/2
LIST_CAPACITY = {2: 24, 3: 80}   # initial half-list columns (j > i only); grown on overflow
SPLASH_HEADROOM = 0.5  # cell grid above the tank top, as a fraction of its height
COLLISION_GAP = 0.25   # the safety net keeps particles this many dx from a wall
TANK_MARGIN = 1e-9     # m: the divergence check's tolerance beyond the collision gap

# read-only views of the particle arrays in storage order (``Simulation.particles``)
Particles = namedtuple("Particles", "x v rho p pid")
# the shared arrays a scheme's passes write (``Simulation.scheme_arrays``): positions at the
# last neighbour-list build too, for the displacement the scheme's drift reports
SchemeArrays = namedtuple("SchemeArrays", "x v rho p x_ref")


class SimulationError(RuntimeError):
    """The simulation diverged: a non-finite state or a particle outside the tank."""

    def __init__(self, message, time, step, particle):
        super().__init__(f"{message} at t={time:.6g} s, step {step}, particle {particle}")
        self.time, self.step, self.particle = time, step, particle


@dataclass
class State:
    """A copy of the particle state in creation order: x, v (N x dim, m and m/s),
    rho (kg/m^3), p (Pa)."""
    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    p: np.ndarray


def _read_only(a):
    v = a.view()
    v.flags.writeable = False
    return v


class Simulation:
    """Run a ``Scene``.

    Parameters
    ----------
    scene : Scene
        What to simulate (``solver.scenes`` builds them).
    threads : int, optional
        Numba threads for this process (``numba.set_num_threads``); default: leave as is.

    Attributes
    ----------
    time : float
        Simulated time (s).
    n_steps : int
        Steps taken.
    dt : float
        The last step (s); ``dt_limit`` names the time-step limit that set it.
    wall_work : float
        Work the walls did on the fluid (J; J per metre of span in 2-D).
    absorbed : float
        Energy the absorbing zone removed (J).
    collisions : int
        Times the collision safety net acted.
    list_builds : int
        Neighbour-list builds so far.
    first_call_seconds : float
        Seconds of the first force evaluation in the constructor: the compile time, or about
        0.1 s when Numba's disk cache has the kernels.
    scheme : solver.schemes.TimeStep
        The scheme running the step (``scene.scheme.create(self)``).
    """

    def __init__(self, scene, threads=None):
        if threads is not None:
            if not (isinstance(threads, int) and not isinstance(threads, bool) and threads >= 1):
                raise ValueError(f"threads must be an integer >= 1, got {threads!r}")
            import numba
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        self.scene = scene
        ph = scene.physics
        dim = self.dim = scene.dim
        x, v, p_hyd = lattice_particles(scene, scene.scheme.lattice_density(scene))
        n = self.n = len(x)
        if n == 0:
            raise ValueError("the scene's fluid blocks produce no particles (dx too large?)")
        self.H = scene.H
        self.h = scene.h
        self.mass = ph.rho0 * scene.dx ** dim
        self.s_min = COLLISION_GAP * scene.dx
        self.kernel = make_kernel(scene.scheme.kernel, dim, self.H)
        self._plane_table = PlaneTable(scene.planes, dim)
        self.walls = Walls(self._plane_table.table,
                           wall_tables(self.kernel.kind, dim, self.H, self.kernel.c, self.h,
                                       scene.dx), float(scene.dx))
        ab = scene.absorber
        self.domain = Domain(np.array([ab.x_start, ab.x_end, ab.sigma_max], float)
                             if ab is not None else np.zeros(3),
                             np.array(scene.tank_lo, float), np.array(scene.tank_hi, float),
                             self.s_min + TANK_MARGIN)
        # cell grid over the tank, one support radius of margin, room above for splashes
        lo = np.array(scene.tank_lo, float) - self.H
        hi = np.array(scene.tank_hi, float) + self.H
        hi[-1] += SPLASH_HEADROOM * (scene.tank_hi[-1] - scene.tank_lo[-1])
        self._lo = lo
        self._ncell, self._inv_cell = grid_shape(lo, hi, self.H * (1.0 + SKIN), dim)
        ncells = int(np.prod(self._ncell))
        # particle state (struct of arrays, storage order)
        self._x = np.ascontiguousarray(x, dtype=np.float64)
        self._v = np.ascontiguousarray(v, dtype=np.float64)
        self._rho = np.zeros(n)
        self._p = np.zeros(n)
        self._pid = np.arange(n, dtype=np.int64)
        self._x_ref = np.zeros((n, dim))        # positions at the last list build
        # the scheme: its own arrays, passes, limits and step report
        self.scheme = scene.scheme.create(self)
        self._rho[:] = self.scheme.initial_density(p_hyd)
        # neighbour search: cell sort buffers and Verlet lists of radius H + skin
        self._cell_of = np.zeros(n, dtype=np.int64)
        self._cell_start = np.zeros(ncells + 1, dtype=np.int64)
        self._slab = np.zeros(n_slabs(self._ncell) + 1, dtype=np.int64)
        self._order = np.zeros(n, dtype=np.int64)
        self._buf2 = np.zeros((n, dim))
        self._buf1 = np.zeros(n)
        self._ibuf = np.zeros(n, dtype=np.int64)
        self._skin = SKIN * self.H
        self._nbr = np.zeros((n, LIST_CAPACITY[dim]), dtype=np.int32)
        self._nnbr = np.zeros(n, dtype=np.int32)
        self._set_neighbours()
        self.list_builds = 0
        self.time = 0.0
        self.n_steps = 0
        self.dt = 0.0
        self.dt_limit = ""
        self.wall_work = 0.0
        self.absorbed = 0.0
        self.collisions = 0
        # the fastest a wall point moves (a flap's top moves at omega times the tank height)
        self.wall_speed = max([pl.motion.max_speed() * (scene.tank_hi[-1] if pl.motion.kind == ROTATE
                                                        else 1.0) for pl in scene.planes] + [0.0])
        for pl in scene.planes:
            pl.motion.reset()
        # walls that read the tank (active absorption, solver.wavegen.Absorbing)
        self._observers = [(k, pl.motion) for k, pl in enumerate(scene.planes)
                           if hasattr(pl.motion, "observe")]
        self._plane_table.update(0.0)
        t0 = _time.perf_counter()
        self.rebuild_neighbours()
        self.scheme.evaluate()
        self.first_call_seconds = _time.perf_counter() - t0
        if not (np.isfinite(self.scheme.stats).all() and np.isfinite(self._rho).all()):
            raise SimulationError("non-finite initial state", self.time, self.n_steps, -1)

    def scheme_arrays(self):
        """The shared particle arrays, writable, in storage order: for the scheme's passes
        only (everything else reads ``particles`` and writes through ``set_velocity``)."""
        return SchemeArrays(self._x, self._v, self._rho, self._p, self._x_ref)

    # ---------------------------------------------------------------- neighbours
    def _set_neighbours(self):
        self.neighbours = Neighbours(self._nbr, self._nnbr, self._slab)

    def lists_stale(self, displacement):
        """True when a particle has moved more than half the list skin since the last build."""
        return 2.0 * displacement > self._skin

    def rebuild_neighbours(self):
        """Reorder the particles by cell (the shared arrays and the scheme's ``carried``
        ones) and rebuild the Verlet lists, enlarging them if they overflow."""
        sort_by_cell(self._x, self._lo, self._inv_cell, self._ncell, self.dim, self._cell_of,
                     self._cell_start, self._order)
        slab_starts(self._cell_start, self._ncell, self._slab)
        order = self._order
        for a in (self._x, self._v) + tuple(getattr(self.scheme, k) for k in self.scheme.carried
                                            if getattr(self.scheme, k).ndim == 2):
            permute_rows(a, order, self._buf2)
        for a in (self._rho, self._p) + tuple(getattr(self.scheme, k) for k in self.scheme.carried
                                              if getattr(self.scheme, k).ndim == 1):
            permute(a, order, self._buf1)
        permute(self._pid, order, self._ibuf)
        while True:
            need = build_verlet(self._x, self._cell_start, self._lo, self._inv_cell,
                                self._ncell, self.dim, self.H + self._skin, self._nbr, self._nnbr)
            if need <= self._nbr.shape[1]:
                break
            self._nbr = np.zeros((self.n, int(need * 1.25) + 1), dtype=np.int32)
            self._set_neighbours()
        self._x_ref[:] = self._x
        self.list_builds += 1

    # ---------------------------------------------------------------- stepping
    def stable_dt(self):
        """The next time step (s): the smallest of the scheme's named limits (``dt_limit``
        names it)."""
        dt, self.dt_limit = self.scheme.stable_dt()
        return dt

    def _step(self, dt):
        for k, m in self._observers:
            m.observe(self, k)
        t_new = self.time + dt
        self._plane_table.update(t_new)
        self.scheme.step(dt)
        self.n_steps += 1
        st = self.scheme.stats
        bad = int(st[S_BAD])
        if bad >= 0:
            self._raise_diverged(bad, t_new)
        if st[S_VMAX] > self.scheme.speed_limit:
            i = int(np.argmax((self._v ** 2).sum(axis=1)))
            raise SimulationError(f"particle speed {st[S_VMAX]:.3g} m/s "
                                  f"{self.scheme.speed_limit_reason}", t_new, self.n_steps,
                                  int(self._pid[i]))
        self.time = t_new
        self.dt = dt
        self.wall_work += st[S_WALL_POWER] * dt + st[S_IMPULSE_WORK]
        self.absorbed += st[S_ABSORBED]
        self.collisions += int(st[S_NHIT])

    def _raise_diverged(self, bad, t):
        """SimulationError for the step's first bad particle (storage index ``bad``). A
        non-finite value spreads to the neighbours within the step, so the particle named is
        where it started: a non-finite position first (it drifted with a bad velocity), then
        a non-finite velocity, then density."""
        for a in (self._x, self._v, self._rho):
            ok = np.isfinite(a) if a.ndim == 1 else np.isfinite(a).all(axis=1)
            if not ok.all():
                pid = int(self._pid[~ok].min())
                raise SimulationError("non-finite state", t, self.n_steps, pid)
        raise SimulationError(f"particle outside the tank at "
                              f"{np.round(self._x[bad], 6).tolist()}", t, self.n_steps,
                              int(self._pid[bad]))

    def step(self):
        """One adaptive time step; returns its dt (s)."""
        dt = self.stable_dt()
        self._step(dt)
        return dt

    def advance(self, duration):
        """Advance by ``duration`` seconds in adaptive sub-steps that land exactly on
        ``time + duration``. Returns the number of sub-steps taken."""
        if not (isinstance(duration, (int, float)) and not isinstance(duration, bool)
                and math.isfinite(duration) and duration >= 0):
            raise ValueError(f"duration must be a finite number >= 0 s, got {duration!r}")
        t_end = self.time + duration
        k = 0
        while t_end - self.time > 1e-12 * max(1.0, abs(t_end)):
            dt = self.stable_dt()
            rem = t_end - self.time
            if rem <= dt:
                dt = rem
            elif rem < 2 * dt:
                dt = 0.5 * rem          # avoid a sliver of a last step
            self._step(dt)
            k += 1
        self.time = t_end
        return k

    # ---------------------------------------------------------------- walls
    def command_wall(self, u, duration, plane=None):
        """Set the velocity command of a ``Commanded`` wall (m/s or rad/s), ramped over
        ``duration`` s. ``plane``: index or name; default the only commanded wall."""
        k = self._commanded_index(plane)
        self.scene.planes[k].motion.command(u, duration)

    def _commanded_index(self, plane):
        # a wall that commands itself (active absorption) takes no commands
        ks = [k for k, pl in enumerate(self.scene.planes) if isinstance(pl.motion, Commanded)
              and not hasattr(pl.motion, "observe")]
        if plane is None:
            if len(ks) != 1:
                raise ValueError(f"plane must be given: the scene has {len(ks)} commanded walls")
            return ks[0]
        if isinstance(plane, str):
            ks = [k for k in ks if self.scene.planes[k].name == plane]
            if not ks:
                raise ValueError(f"no commanded wall named {plane!r}")
            return ks[0]
        if plane not in ks:
            raise ValueError(f"plane {plane!r} is not a commanded wall (those are {ks})")
        return plane

    def plane_index(self, name):
        """Index of the wall called ``name``."""
        names = [pl.name for pl in self.scene.planes]
        if name not in names:
            raise ValueError(f"no wall named {name!r} (the scene has {names})")
        return names.index(name)

    def wall_state(self, plane=0):
        """(offset, velocity, acceleration) of plane ``plane`` (index or name) at the current
        time: m and m/s for a translating wall, rad and rad/s for a rotating one."""
        k = self.plane_index(plane) if isinstance(plane, str) else plane
        m = self.scene.planes[k].motion
        return m.current() if isinstance(m, Commanded) else m.at(self.time)

    @property
    def planes(self):
        """The walls at the current time: a tuple of ``PlaneState`` (name, point, normal,
        velocity, acceleration, hinge, omega, alpha; copies)."""
        return tuple(self._plane_table.view(k) for k in range(len(self.scene.planes)))

    # ---------------------------------------------------------------- particles
    @property
    def particles(self):
        """Read-only views of x, v, rho, p and pid in *storage* order (reordered by cell as
        the simulation runs; ``pid[k]`` is the id of stored particle k). Cheap: for
        diagnostics that do not care about order. ``state`` gives copies in id order."""
        return Particles(_read_only(self._x), _read_only(self._v), _read_only(self._rho),
                         _read_only(self._p), _read_only(self._pid))

    @property
    def state(self):
        """A copy of the state in particle-id order (``State``); p is the pressure the forces
        of the last step used."""
        inv = np.empty(self.n, dtype=np.int64)
        inv[self._pid] = np.arange(self.n)
        return State(x=self._x[inv].copy(), v=self._v[inv].copy(), rho=self._rho[inv].copy(),
                     p=self._p[inv].copy())

    def set_velocity(self, v):
        """Set every particle's velocity (m/s): ``v`` of shape (n, dim) in particle-id order
        (the order of ``state``), finite. The next step starts from it."""
        v = np.asarray(v, dtype=np.float64)
        if v.shape != (self.n, self.dim):
            raise ValueError(f"v must have shape ({self.n}, {self.dim}) (particles, dim), "
                             f"got {v.shape}")
        if not np.isfinite(v).all():
            raise ValueError("v must be finite")
        self._v[:] = v[self._pid]

    def set_fluid(self, x, p):
        """Move the particles to ``x`` (shape (n, dim), particle-id order) with the densities
        of pressure ``p`` (Pa, shape (n,); the scheme's equation of state), then rebuild the
        neighbour lists and evaluate the forces, as a new initial state (a disturbed surface:
        give p hydrostatic for the new surface so the fluid starts near rest). Velocities are
        kept (``set_velocity`` sets them)."""
        x = np.asarray(x, dtype=np.float64)
        p = np.asarray(p, dtype=np.float64)
        if x.shape != (self.n, self.dim):
            raise ValueError(f"x must have shape ({self.n}, {self.dim}) (particles, dim), "
                             f"got {x.shape}")
        if p.shape != (self.n,):
            raise ValueError(f"p must have shape ({self.n},), got {p.shape}")
        if not (np.isfinite(x).all() and np.isfinite(p).all()):
            raise ValueError("x and p must be finite")
        lo, hi = np.asarray(self.scene.tank_lo, float), np.asarray(self.scene.tank_hi, float)
        out = np.nonzero(((x < lo) | (x > hi)).any(axis=1))[0]
        if len(out):
            raise ValueError(f"x must lie inside the tank {lo.tolist()} ... {hi.tolist()}; "
                             f"particle {int(out[0])} is at {x[out[0]].tolist()}")
        self._x[:] = x[self._pid]
        self._rho[:] = self.scheme.initial_density(p[self._pid])
        self.rebuild_neighbours()
        self.scheme.evaluate()

    # ---------------------------------------------------------------- diagnostics
    def surface_heights(self, x_edges):
        """Free-surface height above the floor (m) in each x bin (width-averaged in 3-D)."""
        return diagnostics.surface_heights(self, x_edges)

    def surface_rates(self, x_edges, eps=1e-6):
        """The rate of ``surface_heights`` (m/s) now, from the particles' velocities, the
        positions drifted +-eps s (``diagnostics.surface_rates``)."""
        return diagnostics.surface_rates(self, x_edges, eps)

    def probe(self, x, half_width=None):
        """Free-surface height above the floor (m) at position x (hat-weighted over
        +-half_width, default 2 dx)."""
        return diagnostics.probe(self, x, half_width)

    def energy(self):
        """dict: kinetic, potential (relative to z = 0) and total mechanical energy (J; J/m in 2-D)."""
        return diagnostics.energy(self)

    def density_error(self):
        """max |rho/rho0 - 1| over the particles (spray included; see ``spray_fraction``)."""
        return float(np.max(np.abs(self._rho / self.scene.physics.rho0 - 1.0)))

    def spray_fraction(self):
        """Fraction of particles more than ``SPRAY_DEFICIT`` (5 %) below rho0: detached spray
        (the bulk of a weakly compressible fluid stays within ~1 %)."""
        return float(np.count_nonzero(self._rho < (1.0 - SPRAY_DEFICIT) * self.scene.physics.rho0)) / self.n

    @property
    def c0(self):
        """The scheme's sound speed (m/s), if it has one (WCSPH)."""
        return getattr(self.scheme, "c0", None)

    # ---------------------------------------------------------------- snapshots and I/O
    _ARRAYS = ("_x", "_v", "_rho", "_p", "_pid", "_x_ref")
    _LISTS = ("_nbr", "_nnbr", "_cell_start", "_slab")
    _SCALARS = ("time", "n_steps", "dt", "wall_work", "absorbed", "collisions")

    def _array_keys(self):
        return self._ARRAYS + ("_planes",) + self.scheme.snapshot_keys()

    def snapshot(self):
        """A copy of everything that evolves (arrays, clocks, wall motion state); ``restore``
        puts it back exactly. Cheap: what the environments' reset uses."""
        snap = {k: getattr(self, k).copy() for k in self._ARRAYS + self._LISTS}
        snap["_planes"] = self.walls.planes.copy()
        snap.update(self.scheme.snapshot())
        snap.update({k: getattr(self, k) for k in self._SCALARS})
        snap["motions"] = [pl.motion.state() for pl in self.scene.planes]
        return snap

    def restore(self, snap):
        for k in self._ARRAYS:
            getattr(self, k)[...] = snap[k]
        self.walls.planes[...] = snap["_planes"]
        self.scheme.restore(snap)
        for k in self._LISTS:          # neighbour lists (their capacity may differ)
            setattr(self, k, np.array(snap[k], copy=True))
        self._set_neighbours()
        for k in self._SCALARS:
            setattr(self, k, snap[k])
        for pl, d in zip(self.scene.planes, snap["motions"]):
            pl.motion.set_state(d)

    def save(self, path):
        """Write the full state (and the scene, pickled) to ``path`` (.npz); ``load`` restores it
        exactly, so a loaded run continues bit for bit."""
        snap = self.snapshot()
        arrays = {k: snap.pop(k) for k in self._array_keys() + self._LISTS}
        blob = pickle.dumps({"scene": self.scene, "snap": snap})
        np.savez(path, blob=np.frombuffer(blob, dtype=np.uint8), **arrays)

    @classmethod
    def load(cls, path, threads=None):
        """Restore a simulation written by ``save`` (the scene is unpickled: load trusted files
        only)."""
        with np.load(path, allow_pickle=False) as f:
            meta = pickle.loads(f["blob"].tobytes())
            snap = meta["snap"]
            if not hasattr(meta["scene"], "scheme"):
                raise ValueError(f"{path} was saved by an sph-gym before the scheme seam (its "
                                 f"scene has no scheme): it cannot be continued; run the scene "
                                 f"again to save a new file")
            sim = cls(meta["scene"], threads=threads)
            snap.update({k: f[k] for k in sim._array_keys() + cls._LISTS})
        sim.restore(snap)
        return sim
