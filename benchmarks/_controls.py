"""Switches for controlled runs that are not scheme settings (shared by the benchmarks)."""
from contextlib import contextmanager


@contextmanager
def wall_alpha_floor(value=None):
    """Within the block, the floor under the walls' artificial viscosity
    (``solver.schemes.wcsph.WALL_ALPHA_MIN``, a module constant read when a simulation's step
    is built) is ``value``; None leaves it. Restored afterwards, also on an error."""
    from solver.schemes import wcsph
    old = wcsph.WALL_ALPHA_MIN
    if value is not None:
        wcsph.WALL_ALPHA_MIN = value
    try:
        yield
    finally:
        wcsph.WALL_ALPHA_MIN = old
