"""sph-gym: Gymnasium environments where an agent drives the wall of an SPH wave tank.

Importing the package registers the environments::

    import gymnasium as gym
    import sph_gym  # noqa: F401  (or gym.register_envs(sph_gym))
    env = gym.make("sph_gym/WaveMachine-v0")

``gym.make("sph_gym:sph_gym/WaveMachine-v0")`` imports the package itself.
"""
from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

# every environment: id -> entry point (a new task is one module and one line here)
ENVS = {
    "sph_gym/WaveMachine-v0": "sph_gym.envs.wave_machine:WaveMachineEnv",
    "sph_gym/WaveAbsorb-v0": "sph_gym.envs.wave_absorb:WaveAbsorbEnv",
    "sph_gym/WaveAbsorb-v1": "sph_gym.envs.wave_absorb:WaveAbsorbEnv",
    "sph_gym/StrokeLimitedAbsorb-v0": "sph_gym.envs.wave_absorb:StrokeLimitedAbsorbEnv",
    "sph_gym/ReflectAbsorb-v0": "sph_gym.envs.wave_absorb:ReflectAbsorbEnv",
    "sph_gym/WaveAbsorb-v2": "sph_gym.envs.wave_absorb:WaveAbsorbEnv",
    "sph_gym/StrokeLimitedAbsorb-v1": "sph_gym.envs.wave_absorb:StrokeLimitedAbsorbEnv",
    "sph_gym/WaveAbsorb-v3": "sph_gym.envs.wave_absorb:WaveAbsorbEnv",
    "sph_gym/StrokeLimitedAbsorb-v2": "sph_gym.envs.wave_absorb:StrokeLimitedAbsorbEnv",
}
# versions of a task that differ in their defaults only: id -> kwargs
ENV_KWARGS = {
    # WaveAbsorb with defects of v0 fixed: the reward does not count the mean level the wall's
    # offset raises, E_0 is linear theory's for both backends, and the observation carries the
    # surface's rate and the time (v0's is the same for every disturbance at reset and not
    # Markov), and the "hump" disturbance starts as the hump (v0's modes peak at different times)
    "sph_gym/WaveAbsorb-v1": {"reward": "surface_waves", "observe_rate": True, "time_feature": True,
                              "hump_start": "raised"},
    # the rate-observing tasks whose disturbance can start moving, with the first observation's
    # rate measured (the surface's rate from the particles' velocities) instead
    # of 0: their predecessors' first observation is the same for every disturbance that
    # starts flat (a "slosh" rising from still water), so a policy's first action is blind;
    # nothing else differs. (ReflectAbsorb-v0 starts from the still tank every episode -- its
    # incident wave starts at reset -- so there the measured rate is the still tank's noise:
    # no new version.)
    "sph_gym/WaveAbsorb-v2": {"reward": "surface_waves", "observe_rate": True, "time_feature": True,
                              "hump_start": "raised", "reset_rate": "velocity"},
    "sph_gym/StrokeLimitedAbsorb-v1": {"reset_rate": "velocity"},
    # the reward counts the whole wave energy, kinetic part included, read from the bins
    # (reward "wave_energy"): an untouched mode scores about -1 at every step instead of
    # swinging between 0 and -1 as its potential energy does; the task value of the
    # observation is that ratio too. Nothing else differs from their predecessors.
    "sph_gym/WaveAbsorb-v3": {"reward": "wave_energy", "observe_rate": True, "time_feature": True,
                              "hump_start": "raised", "reset_rate": "velocity"},
    "sph_gym/StrokeLimitedAbsorb-v2": {"reset_rate": "velocity", "reward": "wave_energy"},
}
# versions that differ from an older one in the first observation only (its rates): the same
# dynamics, rewards, starting states, baselines and optimal-control bounds
SAME_TASK_AS = {"sph_gym/WaveAbsorb-v2": "sph_gym/WaveAbsorb-v1",
                "sph_gym/StrokeLimitedAbsorb-v1": "sph_gym/StrokeLimitedAbsorb-v0"}
# versions that differ from an older one in the reward (and the observation's task value, the
# reward's energy ratio) only: the same dynamics and starting states, so the training
# hyperparameters carry over (agents.registry.table_entry); baselines are re-tuned and bounds
# recomputed for the new reward
SAME_DYNAMICS_AS = {"sph_gym/WaveAbsorb-v3": "sph_gym/WaveAbsorb-v2",
                    "sph_gym/StrokeLimitedAbsorb-v2": "sph_gym/StrokeLimitedAbsorb-v1"}
# each task's newest version (what the scripts of agents/ and benchmarks/ default to)
LATEST = {"WaveMachine": "sph_gym/WaveMachine-v0", "WaveAbsorb": "sph_gym/WaveAbsorb-v3",
          "StrokeLimitedAbsorb": "sph_gym/StrokeLimitedAbsorb-v2",
          "ReflectAbsorb": "sph_gym/ReflectAbsorb-v0"}
ENV_IDS = tuple(ENVS)


def _register():
    for env_id, entry_point in ENVS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, kwargs=ENV_KWARGS.get(env_id, {}))


_register()

__all__ = ["ENVS", "ENV_IDS", "ENV_KWARGS", "LATEST", "SAME_DYNAMICS_AS", "SAME_TASK_AS",
           "__version__"]
