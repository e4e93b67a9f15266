"""sph-gym's SPH solver: SPH in 2-D and 3-D with moving-plane walls, one scheme per module
behind a seam (``solver.schemes``; weakly compressible SPH is the first).

Knows nothing about Gymnasium. Public API::

    from solver import scenes, Simulation, SimulationError
    sim = Simulation(scenes.wave_machine(dim=2))
    sim.advance(5.0)
    sim.probe(0.9)
"""
import os

# Numba's OpenMP layer spin-waits by default: on a shared 2-core machine a 2-thread run slowed
# down whenever another process was busy. With passive waiting OpenMP was the fastest layer
# under load (benchmarks/throughput.py: 2.68 M particle-steps/s against 2.24 M for workqueue
# and 2.31 M for spinning OpenMP); workqueue is the fallback where OpenMP is missing.
# Users can still override all three variables.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp workqueue tbb")

# before any compiled module: Numba's cache stamps a function with its own file's hash, and
# the passes inline helpers from other modules (solver/numba_cache.py)
from . import numba_cache  # noqa: E402

numba_cache.install()

from . import scenes, schemes, theory, wavegen, wavemakers  # noqa: E402
from .scene import Absorber, FluidBlock, Physics, Plane, Scene  # noqa: E402
from .schemes import WCSPH  # noqa: E402
from .simulation import Simulation, SimulationError, State  # noqa: E402

__all__ = ["scenes", "schemes", "theory", "wavegen", "wavemakers", "Scene", "Physics", "WCSPH", "Plane",
           "FluidBlock", "Absorber", "Simulation", "SimulationError", "State"]
__version__ = "0.1.0"
