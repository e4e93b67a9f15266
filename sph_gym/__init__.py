"""sph-gym: Gymnasium environments where an agent drives the wall of an SPH wave tank.

Importing the package registers the environments::

    import gymnasium as gym
    import sph_gym  # noqa: F401  (or gym.register_envs(sph_gym))
    env = gym.make("sph_gym/WaveMachine-v0")

``gym.make("sph_gym:sph_gym/WaveMachine-v0")`` imports the package itself.
"""
from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

ENV_IDS = ("sph_gym/WaveMachine-v0", "sph_gym/WaveAbsorb-v0")


def _register():
    if "sph_gym/WaveMachine-v0" not in registry:
        register(id="sph_gym/WaveMachine-v0",
                 entry_point="sph_gym.envs.wave_machine:WaveMachineEnv")
    if "sph_gym/WaveAbsorb-v0" not in registry:
        register(id="sph_gym/WaveAbsorb-v0",
                 entry_point="sph_gym.envs.wave_absorb:WaveAbsorbEnv")


_register()

__all__ = ["ENV_IDS", "__version__"]
