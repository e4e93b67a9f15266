"""``Simulation``: owns the state arrays of one scene and composes a step from the pieces
the scene asks for (neighbours -> density -> pressure -> forces (+ walls) -> leapfrog ->
collisions -> absorber).

State is struct-of-arrays in float64, reordered by cell every step for memory locality; ``pid``
maps the current order back to the particle ids a user sees, so ``state`` and every diagnostic
are in the original (creation) order.
"""
import math
import pickle
import time as _time
from dataclasses import dataclass

import numpy as np

from . import diagnostics
from .eos import EOS, SPRAY_DEFICIT, density_from_pressure, tension_floor
from .integrator import (N_STATS, S_ABSORBED, S_AMAX, S_BAD, S_IMPULSE_WORK, S_NHIT, S_VMAX,
                         S_WALL_POWER, density_force_kick, evaluate, kick_drift, sort_state,
                         time_step)
from .kernels import KERNELS, kernel_constants
from .motion import ROTATE, Commanded, Motion, Static
from .neighbors import build_verlet, grid_shape, n_slabs
from .physics import density_summation
from .physics import (N_PRM, P_ALPHA, P_C0, P_DELTA, P_G, P_GAMMA, P_H, P_HSMOOTH, P_MASS,
                      P_NU, P_RHO0, P_WALL_ALPHA, P_DX)
from .walls import A0, ALPHA, H0, N0, NCOL, OMEGA, P0, V0, wall_tables


SKIN = 0.15   # Verlet-list skin over H: lists are rebuilt when a particle moved skin/2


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


def lattice_particles(scene):
    """Positions and hydrostatic pressures of the initial fluid lattice (numpy)."""
    dx, dim = scene.dx, scene.dim
    xs, ps, vs = [], [], []
    rho0, g = scene.physics.rho0, scene.physics.g
    for b in scene.fluid:
        axes = [np.arange(lo + 0.5 * dx, hi - 0.25 * dx, dx) for lo, hi in zip(b.lo, b.hi)]
        if b.surface is not None:
            top = b.hi[-1] + max(0.0, float(np.max(b.surface(axes[0]))))
            axes[-1] = np.arange(b.lo[-1] + 0.5 * dx, top, dx)
        grid = np.meshgrid(*axes, indexing="ij")
        pts = np.stack([q.ravel() for q in grid], axis=1)
        top = np.full(len(pts), b.hi[-1])
        if b.surface is not None:
            top = b.hi[-1] + b.surface(pts[:, 0])
            keep = pts[:, -1] < top
            pts, top = pts[keep], top[keep]
        # compress the lattice vertically to the hydrostatic density, so each particle's
        # volume m/rho matches its spacing (else the SPH gradient under-reads by rho0/rho and
        # the settled floor pressure comes out ~2 % high): z' = z - int_0^z (1 - rho0/rho) dz
        # with rho0/rho ~ 1 - g (top - z)/c0^2 (first order in g d / c0^2, ~1 %)
        base = b.lo[-1]
        zr = pts[:, -1] - base
        hr = top - base
        q = g / scene.c0 ** 2
        pts[:, -1] = base + zr - q * (hr * zr - 0.5 * zr * zr)
        top = base + hr - 0.5 * q * hr * hr
        xs.append(pts)
        ps.append(rho0 * g * np.maximum(top - pts[:, -1], 0.0))
        vel = np.zeros(dim) if b.velocity is None else np.asarray(b.velocity, float)
        vs.append(np.tile(vel, (len(pts), 1)))
    x = np.concatenate(xs)
    return x, np.concatenate(vs), np.concatenate(ps)


class Simulation:
    """Run a ``Scene``.

    Parameters
    ----------
    scene : Scene
        What to simulate (``solver.scenes`` builds them).
    threads : int, optional
        Numba threads for this process (``numba.set_num_threads``); default: leave as is.

    Attributes: ``time`` (s), ``n_steps``, ``dt`` (the last step, s), ``wall_work`` (J, or J per
    metre of span in 2-D: work the walls did on the fluid), ``absorbed`` (J removed by the absorber).
    """

    def __init__(self, scene, threads=None):
        if threads is not None:
            if not (isinstance(threads, int) and threads >= 1):
                raise ValueError(f"threads must be an integer >= 1, got {threads!r}")
            import numba
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        self.scene = scene
        ph = scene.physics
        dim = self.dim = scene.dim
        x, v, p_hyd = lattice_particles(scene)
        n = self.n = len(x)
        if n == 0:
            raise ValueError("the scene's fluid blocks produce no particles (dx too large?)")
        self.c0 = scene.c0
        self._eos = EOS[ph.eos]
        self._kernel = KERNELS[ph.kernel]
        self.H = scene.H
        self.h = scene.h
        self.mass = ph.rho0 * scene.dx ** dim
        self._kc = kernel_constants(self._kernel, dim, self.H)
        self._tabs = wall_tables(self._kernel, dim, self.H, self._kc, self.h, scene.dx)
        prm = np.zeros(N_PRM)
        prm[P_H], prm[P_HSMOOTH], prm[P_MASS] = self.H, self.h, self.mass
        prm[P_RHO0], prm[P_C0], prm[P_GAMMA] = ph.rho0, self.c0, ph.gamma
        prm[P_ALPHA], prm[P_NU], prm[P_DELTA], prm[P_G] = ph.alpha, ph.nu, ph.delta, ph.g
        prm[P_WALL_ALPHA] = max(ph.alpha, 0.02)
        prm[P_DX] = scene.dx
        self._prm = prm
        self._summation = ph.density == "summation"
        # tension cut-off (eos.tension_floor); none at all with summation, which
        # underestimates the density at the surface
        self._p_min = 0.0 if self._summation else tension_floor(scene.physics.rho0, self.c0)
        # grid over the tank, one support radius of margin, room above for splashes
        lo = np.array(scene.tank_lo, float) - self.H
        hi = np.array(scene.tank_hi, float) + self.H
        hi[-1] += 0.5 * (scene.tank_hi[-1] - scene.tank_lo[-1])
        self._lo = lo
        self._ncell, self._inv_cell = grid_shape(lo, hi, self.H * (1.0 + SKIN), dim)
        ncells = int(np.prod(self._ncell))
        # state (struct of arrays)
        self._x = np.ascontiguousarray(x, dtype=np.float64)
        self._v = np.ascontiguousarray(v, dtype=np.float64)
        self._rho = density_from_pressure(self._eos, p_hyd, ph.rho0, self.c0, ph.gamma)
        self._drho = np.zeros(n)
        self._inv_rho = np.zeros(n)      # scratch the fused passes fill (1/rho, p/rho^2)
        self._pr2 = np.zeros(n)
        self._a = np.zeros((n, dim))
        self._p = np.zeros(n)
        self._pid = np.arange(n, dtype=np.int64)
        self._wall_power = np.zeros(n)
        # work buffers
        self._cell_of = np.zeros(n, dtype=np.int64)
        self._cell_start = np.zeros(ncells + 1, dtype=np.int64)
        self._slab = np.zeros(n_slabs(self._ncell) + 1, dtype=np.int64)
        self._order = np.zeros(n, dtype=np.int64)
        self._buf2 = np.zeros((n, dim))
        self._buf1 = np.zeros(n)
        self._ibuf = np.zeros(n, dtype=np.int64)
        self._stats = np.zeros(N_STATS)
        # Verlet lists of radius H + skin
        self._skin = SKIN * self.H
        self._x_ref = np.zeros((n, dim))
        cap = 24 if dim == 2 else 80          # half lists: j > i only
        self._nbr = np.zeros((n, cap), dtype=np.int32)
        self._nnbr = np.zeros(n, dtype=np.int32)
        self.list_builds = 0
        self._planes = np.zeros((len(scene.planes), NCOL))
        self._moving = None       # (row, motion, ...) of the walls that move; set on first use
        self._plane0 = [(np.array(pl.point, float), np.array(pl.normal, float)) for pl in scene.planes]
        self._s_min = 0.25 * scene.dx
        if scene.absorber is not None:
            ab = scene.absorber
            self._absorber = np.array([ab.x_start, ab.x_end, ab.sigma_max], float)
        else:
            self._absorber = np.zeros(3)
        self._tank_lo = np.array(scene.tank_lo, float)
        self._tank_hi = np.array(scene.tank_hi, float)
        self.time = 0.0
        self.n_steps = 0
        self.dt = 0.0
        self.dt_limit = ""
        self.wall_work = 0.0
        self.absorbed = 0.0
        self.collisions = 0
        self._wall_speed = max([pl.motion.max_speed() * (scene.tank_hi[-1] if pl.motion.kind == ROTATE else 1.0)
                                for pl in scene.planes] + [0.0])
        for pl in scene.planes:
            pl.motion.reset()
        self._update_planes(0.0)
        t0 = _time.perf_counter()
        self._evaluate()
        self.first_call_seconds = _time.perf_counter() - t0

    # ---------------------------------------------------------------- internals
    def _update_planes(self, t):
        """Fill the plane table at time t: static walls once, moving ones every step (with
        scalar math: this runs once per step, where numpy's per-call overhead would be a few
        per cent of a 5,000-particle step)."""
        dim = self.dim
        P = self._planes
        if self._moving is None:
            P[:] = 0.0
            self._moving = []
            for k, pl in enumerate(self.scene.planes):
                p0, n0 = self._plane0[k]
                P[k, P0:P0 + dim] = p0
                P[k, N0:N0 + dim] = n0
                if pl.motion.kind == ROTATE:
                    P[k, H0:H0 + dim] = p0
                if type(pl.motion) not in (Motion, Static):
                    self._moving.append((k, pl.motion, pl.motion.kind == ROTATE,
                                         [float(c) for c in p0], [float(c) for c in n0]))
        for k, motion, rotate, p0, n0 in self._moving:
            off, vel, acc = motion.at(t)
            row = P[k]
            if rotate:
                c, s = math.cos(off), math.sin(off)
                row[N0] = n0[0] * c + n0[dim - 1] * s
                row[N0 + dim - 1] = -n0[0] * s + n0[dim - 1] * c
                row[OMEGA] = vel
                row[ALPHA] = acc
            else:
                for d in range(dim):
                    row[P0 + d] = p0[d] + off * n0[d]
                    row[V0 + d] = vel * n0[d]
                    row[A0 + d] = acc * n0[d]

    def _rebuild(self):
        """Reorder by cell and rebuild the Verlet lists (enlarging them if they overflow)."""
        sort_state(self._x, self._v, self._rho, self._drho, self._inv_rho, self._a, self._pid, self._lo,
                   self._inv_cell, self._ncell, self.dim, self._cell_of, self._cell_start,
                   self._order, self._buf2, self._buf1, self._ibuf, self._slab)
        while True:
            need = build_verlet(self._x, self._cell_start, self._lo, self._inv_cell,
                                self._ncell, self.dim, self.H + self._skin, self._nbr, self._nnbr)
            if need <= self._nbr.shape[1]:
                break
            self._nbr = np.zeros((self.n, int(need * 1.25) + 1), dtype=np.int32)
        self._x_ref[:] = self._x
        self.list_builds += 1

    def _evaluate(self):
        self._rebuild()
        if self._summation:
            density_summation(self._x, self._nbr, self._nnbr, self._slab, self.dim, self._kernel, self._kc,
                              self._prm, self._planes, self._tabs, self._rho)
        evaluate(self._x, self._v, self._rho, self._p, self._nbr, self._nnbr, self._slab, self.dim,
                 self._kernel, self._kc, self._prm, self._planes, self._tabs, self._eos,
                 self._p_min, self._a, self._wall_power)
        sp = np.sqrt((self._v ** 2).sum(axis=1))
        ac = np.sqrt((self._a ** 2).sum(axis=1))
        self._stats[S_VMAX] = sp.max()
        self._stats[S_AMAX] = ac.max()
        if not (np.isfinite(self._a).all() and np.isfinite(self._rho).all()):
            raise SimulationError("non-finite initial state", self.time, self.n_steps, -1)

    def stable_dt(self):
        """The next time step (s): minimum of the named limits of physics.md section 7."""
        vmax = max(self._stats[S_VMAX], self._wall_speed)
        dt, self.dt_limit = time_step(self.h, self.c0, vmax, self._stats[S_AMAX],
                                      self.scene.physics.nu, self.scene.physics.cfl)
        return dt

    def _step(self, dt):
        t_new = self.time + dt
        self._update_planes(t_new)
        disp = kick_drift(self._x, self._v, self._a, self._x_ref, dt, self.dim, self._planes,
                          self._s_min, self.scene.physics.c_R, self.mass, self._stats, self._rho,
                          self._inv_rho, self._drho)
        if 2.0 * disp > self._skin:
            self._rebuild()
        density_force_kick(self._x, self._v, self._rho, self._drho, self._a, self._p,
                           self._wall_power, self._nbr, self._nnbr, self._slab, dt, self.dim, self._kernel,
                           self._kc, self._prm, self._planes, self._tabs, self._eos, self._p_min,
                           self._summation, self._absorber, self._tank_lo, self._tank_hi,
                           self._s_min + 1e-9, self._stats, self._inv_rho, self._pr2)
        self.n_steps += 1
        st = self._stats
        bad = int(st[S_BAD])
        if bad >= 0:
            pid = int(self._pid[bad])
            finite = np.isfinite(self._x[bad]).all() and np.isfinite(self._v[bad]).all()
            what = "non-finite state" if finite is False or not np.isfinite(self._rho[bad]) \
                else f"particle outside the tank at {np.round(self._x[bad], 6).tolist()}"
            raise SimulationError(what, t_new, self.n_steps, pid)
        if st[S_VMAX] > self.c0:
            i = int(np.argmax((self._v ** 2).sum(axis=1)))
            raise SimulationError(f"particle speed {st[S_VMAX]:.3g} m/s exceeds the sound speed "
                                  f"c0={self.c0:.3g} m/s (the weakly compressible model broke "
                                  f"down)", t_new, self.n_steps, int(self._pid[i]))
        self.time = t_new
        self.dt = dt
        self.wall_work += st[S_WALL_POWER] * dt + st[S_IMPULSE_WORK]
        self.absorbed += st[S_ABSORBED]
        self.collisions += int(st[S_NHIT])

    # ---------------------------------------------------------------- public API
    def step(self):
        """One adaptive time step; returns its dt (s)."""
        dt = self.stable_dt()
        self._step(dt)
        return dt

    def advance(self, duration):
        """Advance by ``duration`` seconds in adaptive sub-steps that land exactly on
        ``time + duration``. Returns the number of sub-steps taken."""
        if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration >= 0):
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

    def command_wall(self, u, duration, plane=None):
        """Set the velocity command of a ``Commanded`` wall (m/s or rad/s), ramped over
        ``duration`` s. ``plane``: index or name; default the only commanded wall."""
        k = self._commanded_index(plane)
        self.scene.planes[k].motion.command(u, duration)

    def _commanded_index(self, plane):
        ks = [k for k, pl in enumerate(self.scene.planes) if isinstance(pl.motion, Commanded)]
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

    def wall_state(self, plane=0):
        """(offset, velocity, acceleration) of plane ``plane`` at the current time."""
        pl = self.scene.planes[plane]
        if isinstance(pl.motion, Commanded):
            return pl.motion._x, pl.motion._v, pl.motion._a
        return pl.motion.at(self.time)

    @property
    def state(self):
        """A copy of the state in particle-id order (``State``)."""
        inv = np.empty(self.n, dtype=np.int64)
        inv[self._pid] = np.arange(self.n)
        x, v, rho = self._x[inv].copy(), self._v[inv].copy(), self._rho[inv].copy()
        return State(x=x, v=v, rho=rho, p=self._p[inv].copy())   # as the forces saw it

    def surface_heights(self, x_edges):
        """Free-surface height above the floor (m) in each x bin (width-averaged in 3-D)."""
        return diagnostics.surface_heights(self, x_edges)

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

    # ---------------------------------------------------------------- snapshots and I/O
    def snapshot(self):
        """A copy of everything that evolves (arrays, clocks, wall motion state); ``restore``
        puts it back exactly. Cheap: what the environments' reset uses."""
        snap = {k: getattr(self, k).copy() for k in self._ARRAYS + self._LISTS}
        snap.update({k: getattr(self, k) for k in self._SCALARS})
        snap["motions"] = [pl.motion.__dict__.copy() for pl in self.scene.planes]
        return snap

    def restore(self, snap):
        for k in self._ARRAYS:
            getattr(self, k)[...] = snap[k]
        for k in self._LISTS:          # neighbour lists (their capacity may differ)
            setattr(self, k, snap[k].copy())
        for k in self._SCALARS:
            setattr(self, k, snap[k])
        for pl, d in zip(self.scene.planes, snap["motions"]):
            pl.motion.__dict__.update(d)

    _ARRAYS = ("_x", "_v", "_rho", "_drho", "_a", "_p", "_pid", "_stats", "_planes", "_x_ref")
    _LISTS = ("_nbr", "_nnbr", "_cell_start", "_slab")
    _SCALARS = ("time", "n_steps", "dt", "wall_work", "absorbed", "collisions")

    def save(self, path):
        """Write the full state (and the scene, pickled) to ``path`` (.npz); ``load`` restores it
        exactly, so a loaded run continues bit for bit."""
        snap = self.snapshot()
        arrays = {k: snap.pop(k) for k in self._ARRAYS + self._LISTS}
        blob = pickle.dumps({"scene": self.scene, "snap": snap})
        np.savez(path, blob=np.frombuffer(blob, dtype=np.uint8), **arrays)

    @classmethod
    def load(cls, path, threads=None):
        """Restore a simulation written by ``save`` (the scene is unpickled: load trusted files
        only)."""
        with np.load(path, allow_pickle=False) as f:
            meta = pickle.loads(f["blob"].tobytes())
            snap = meta["snap"]
            snap.update({k: f[k] for k in cls._ARRAYS + cls._LISTS})
        sim = cls(meta["scene"], threads=threads)
        sim.restore(snap)
        return sim
