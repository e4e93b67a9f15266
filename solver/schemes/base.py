"""The scheme seam: what every SPH scheme gives a ``Simulation``.

A scheme has two halves (after SPlisHSPlasH's ``TimeStep`` and PySPH's ``Scheme``):

* its **settings** -- a frozen, validated dataclass derived from ``SchemeSettings`` that a
  ``Scene`` holds (``scene.scheme``) and that pickles, compares and hashes like the rest of the
  scene (the settled-state cache keys on it);
* its **time step** -- a ``TimeStep`` built by ``settings.create(sim)`` for one simulation. It
  owns the scheme's extra per-particle arrays, its Numba passes, its time-step limits and the
  step report (``stats``) the simulation reads after each step.

``Simulation`` keeps what every scheme shares: positions, velocities, density and pressure,
particle ids, neighbour lists, walls and their motions, the absorbing zone, snapshots and the
diagnostics. A step is::

    sim._step(dt):  walls.update(t + dt) -> scheme.step(dt) -> sim checks scheme.stats

and inside ``scheme.step`` the scheme asks the simulation to rebuild the neighbour lists
(``sim.rebuild_neighbours()``) when its drift has moved a particle far enough
(``sim.lists_stale(displacement)``).

The step report is one float vector with the named slots below; every scheme's closing pass
fills them (the simulation uses them for the divergence check, the wall work and the
absorbed energy).
"""
import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from ..checks import check_choice, check_range
from ..kernels import KERNELS

# the step report (``TimeStep.stats``): the slots each scheme's passes fill
S_VMAX = 0          # largest particle speed after the step (m/s)
S_AMAX = 1          # largest acceleration (m/s^2)
S_NHIT = 2          # collisions of the safety net in this step
S_WALL_POWER = 3    # power the walls' pressure terms put into the fluid (W, W/m in 2-D)
S_IMPULSE_WORK = 4  # work the collision impulses did (J)
S_BAD = 5           # storage index of the first particle with a non-finite state or outside
                    # the tank, -1 if none
S_ABSORBED = 6      # kinetic energy the absorbing zone took out in this step (J)
N_STATS = 7

# the absorbing zone and the tank box, as the closing pass of a step needs them
Domain = namedtuple("Domain", "absorber tank_lo tank_hi margin")


class CompiledCall:
    """Call a Numba function through the compiled entry point of its first call's types.

    A dispatcher types its arguments on every call, and for a named tuple that typing runs in
    Python (about 5 us a call for the step's tuples, 7 % of a 400-particle step on one
    thread); the entry point of the already compiled overload skips it. The passes are always
    called with the same types (the tuples hold the same C-contiguous float64 / int arrays
    and Python scalars), so the first call's overload serves every later one. Falls back to
    the dispatcher if the entry point cannot be found."""

    def __init__(self, dispatcher):
        self.dispatcher = dispatcher
        self._entry = None

    def __call__(self, *args):
        if self._entry is not None:
            return self._entry(*args)
        out = self.dispatcher(*args)
        try:
            sig = tuple(self.dispatcher.typeof_pyval(a) for a in args)
            self._entry = self.dispatcher.overloads[sig].entry_point
        except (AttributeError, KeyError):
            self._entry = self.dispatcher
        return out

    def __reduce__(self):          # pickles as the dispatcher (entry points do not pickle)
        return (CompiledCall, (self.dispatcher,))


def smallest_limit(limits):
    """(dt, name) of the smallest of the named time-step limits ``{name: dt}``."""
    name = min(limits, key=limits.get)
    return limits[name], name


def acoustic_limit(cfl, h, c0, v_max):
    """Acoustic CFL condition: dt <= C h / (c0 + v_max) (docs/physics.md, "Time step")."""
    return cfl * h / (c0 + v_max)


BODY_FORCE_FACTOR = 0.25   # dt <= 0.25 sqrt(h / |a|max)
VISCOUS_FACTOR = 0.125     # dt <= 0.125 h^2 / nu


def body_force_limit(h, a_max):
    return BODY_FORCE_FACTOR * math.sqrt(h / a_max) if a_max > 0 else math.inf


def viscous_limit(h, nu):
    return VISCOUS_FACTOR * h * h / nu if nu > 0 else math.inf


@dataclass(frozen=True)
class SchemeSettings:
    """Numerical settings every scheme has. Subclasses add their own fields and implement
    ``create``.

    Parameters
    ----------
    kernel : str
        Smoothing kernel set: "wendland" (Wendland C2, default) or "muller" (the source paper's
        poly6 / spiky / viscosity set; ``solver.kernels``).
    support : float
        Kernel support radius over the particle spacing, H/dx (default 3).
    cfl : float
        Courant number of the scheme's velocity limit, in (0, 1]. How far it may go depends
        on the flow: in the hard cases (tests/test_stability.py) the scenes' own settings
        hold at 0.6 but for a flap at +-27 degrees (compression 5.2 % against the 5 % bound)
        and a dam break into the far wall diverges at 0.8, while every case at the fast
        preset (c0 = 5 sqrt(g d), waves and driven walls) holds at 0.8
        (docs/results.md, "The fast preset's time step").
    c_R : float
        Restitution of the collision safety net, relative to the wall (the paper's 0.5).
    """
    kernel: str = "wendland"
    support: float = 3.0
    cfl: float = 0.4
    c_R: float = 0.5

    name = "base"

    def validate(self):
        check_choice("kernel", self.kernel, KERNELS)
        check_range("support", self.support, 1.5, 5.0)
        check_range("cfl", self.cfl, 0, 1.0, lo_open=True)
        check_range("c_R", self.c_R, 0, 1)

    def lattice_density(self, scene):
        """The fluid's density at rest under pressure p (a vectorised function of p in Pa,
        kg/m^3), to which the initial lattice is compressed (``solver.lattice``); None for an
        incompressible scheme."""
        return None

    def create(self, sim):
        """The ``TimeStep`` that runs this scheme for ``sim``."""
        raise NotImplementedError


class TimeStep:
    """One scheme running one simulation. Subclasses set the class attributes and implement
    the methods below; ``sim`` gives them the shared arrays (``sim.scheme_arrays()``),
    the neighbour lists (``sim.neighbours``), the walls (``sim.walls``), the kernel
    (``sim.kernel``) and the domain (``sim.domain``).

    Class attributes
    ----------------
    carried : tuple of str
        Names of the scheme's per-particle arrays (attributes) that follow the particles when
        they are reordered by cell.
    saved : tuple of str
        Names of the arrays a snapshot holds (what the next step reads), besides ``stats``.
    """
    carried = ()
    saved = ()

    def __init__(self, settings, sim):
        self.settings = settings
        self.sim = sim
        self.stats = np.zeros(N_STATS)

    # every scheme implements these
    def initial_density(self, p_hydrostatic):
        """The density (kg/m^3) of the initial lattice, given its hydrostatic pressure (Pa)."""
        raise NotImplementedError

    def evaluate(self):
        """Forces of the initial state (the neighbour lists are built); fills ``stats``."""
        raise NotImplementedError

    def stable_dt(self):
        """(dt, name of the limiting condition) for the next step."""
        raise NotImplementedError

    def step(self, dt):
        """Advance the particles by dt (the walls are already at the new time)."""
        raise NotImplementedError

    # optional
    speed_limit = math.inf          # m/s: a particle faster than this means the model broke down
    speed_limit_reason = ""

    def snapshot(self):
        out = {f"scheme_{k}": getattr(self, k).copy() for k in self.saved}
        out["scheme_stats"] = self.stats.copy()
        return out

    def restore(self, snap):
        for k in self.saved:
            getattr(self, k)[...] = snap[f"scheme_{k}"]
        self.stats[...] = snap["scheme_stats"]

    def snapshot_keys(self):
        return tuple(f"scheme_{k}" for k in self.saved) + ("scheme_stats",)
