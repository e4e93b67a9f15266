from .wave_absorb import WaveAbsorbEnv
from .wave_machine import WaveMachineEnv

__all__ = ["WaveMachineEnv", "WaveAbsorbEnv"]
