"""sph-gym's SPH solver: weakly compressible SPH in 2-D and 3-D with moving-plane walls.

Knows nothing about Gymnasium. Public API::

    from solver import scenes, Simulation, SimulationError
    sim = Simulation(scenes.wave_machine(dim=2))
    sim.advance(5.0)
    sim.probe(0.9)
"""
import os

# Numba's default OpenMP layer spin-waits: on a shared 2-core machine a 2-thread run slowed
# ~4x whenever another process was busy. The workqueue layer and passive OpenMP waiting do not
# (benchmarks/throughput.py measures it). Users can still override both.
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import scenes, theory  # noqa: E402
from .scene import Absorber, FluidBlock, Physics, Plane, Scene  # noqa: E402
from .simulation import Simulation, SimulationError, State  # noqa: E402

__all__ = ["scenes", "theory", "Scene", "Physics", "Plane", "FluidBlock", "Absorber",
           "Simulation", "SimulationError", "State"]
__version__ = "0.1.0"
