"""One place for the learning algorithms and for each environment's scripted baselines.

``ALGOS``: the Stable-Baselines3 algorithms ``agents.train`` and ``agents.evaluate`` know, by
name (each a ``stable_baselines3`` class, imported when asked for).
``ENV_BASELINES``: for each environment id, the baselines (names in
``agents.baselines.BASELINES``) an agent is compared with; the first is the strongest.
``RLLIB_ALGOS``: the RLlib algorithms ``agents.rllib`` knows.
A new task adds one line here; a new algorithm one entry in ``ALGOS`` and a
``hyperparams/<algo>.yml`` (for a sweep, a ``hyperparams/<algo>_space.yml``), or one in
``RLLIB_ALGOS`` and a ``hyperparams/rllib_<algo>.yml``.
"""
ALGOS = {"ppo": "PPO", "sac": "SAC", "td3": "TD3"}
# RLlib's (new API stack), for agents.rllib: name -> config class in ray.rllib.algorithms
RLLIB_ALGOS = {"ppo": "PPOConfig", "sac": "SACConfig"}

ENV_BASELINES = {
    "sph_gym/WaveMachine-v0": ("tuned_biesel", "biesel_sine", "zero"),
    "sph_gym/WaveAbsorb-v0": ("tuned_absorber", "linear_absorber", "zero"),
    "sph_gym/WaveAbsorb-v1": ("tuned_absorber", "linear_absorber", "zero"),
    "sph_gym/StrokeLimitedAbsorb-v0": ("tuned_absorber", "linear_absorber", "zero"),
    "sph_gym/ReflectAbsorb-v0": ("tuned_absorber", "scheduled_absorber", "awas", "linear_absorber",
                                 "zero"),
    "sph_gym/WaveAbsorb-v3": ("tuned_absorber", "linear_absorber", "zero"),
    "sph_gym/StrokeLimitedAbsorb-v2": ("tuned_absorber", "linear_absorber", "zero"),
}

# baselines whose settings were tuned per environment on seeds apart from the evaluations'
# (docs/results.md, "The stroke-limited absorber", "WaveAbsorb-v1's table" and, for
# WaveMachine-v0, "The absorber's d/10 gap split, and the sound speed"):
# StrokeLimitedAbsorb-v0 on seeds 0-19 of the linear backend (python benchmarks/stroke_limited.py
# tune); WaveAbsorb-v1 the same way (--env sph_gym/WaveAbsorb-v1: gain 0.9 sqrt(g/d) without
# re-centring -13.82 against the classic absorber's -13.96, session 28), and WaveAbsorb-v0 (gain
# 0.8 sqrt(g/d), re-centring over 3 s: -15.05 against -15.44; v0's reward counts the mean
# level the wall's offset raises, which re-centring lowers); WaveMachine-v0 on
# seeds 0-9 in SPH (python benchmarks/tune_biesel.py); ReflectAbsorb-v0 on seeds 0-9 in SPH at
# d/10 (python benchmarks/reflect_absorb.py tune: gain 0.5 sqrt(g/d) without re-centring,
# -42.08, against the classic absorber's -67.37 and AWAS's at 0.6 of its period-tuned gain
# -44.49; 0.4 -50.50, 0.6 -45.47), and its gain scheduled on the incident period (python
# benchmarks/reflect_absorb.py tune-schedule, the period fixed at each knot, seeds 0-5: T 1.0 s
# g_f 0.7 -12.50, 1.2 s 0.6 -40.76, 1.4 s 0.4 -67.50)
TUNED_BASELINES = {
    "sph_gym/StrokeLimitedAbsorb-v0": {"tuned_absorber": {"gain_factor": 0.35, "drift_time": 4.0}},
    "sph_gym/WaveAbsorb-v0": {"tuned_absorber": {"gain_factor": 0.8, "drift_time": 3.0}},
    "sph_gym/WaveAbsorb-v1": {"tuned_absorber": {"gain_factor": 0.9, "drift_time": 0.0}},
    # the wave-energy versions on the same grids (session 32, python benchmarks/stroke_limited.py
    # tune --env sph_gym/StrokeLimitedAbsorb-v2, --env sph_gym/WaveAbsorb-v3 --gains 0.6 0.7 ...
    # 1.2): StrokeLimitedAbsorb-v2 gain 0.35 without re-centring -70.73 (v0's 0.35 / 4 s
    # -70.89 on it), WaveAbsorb-v3 gain 0.9 without re-centring -27.21 (0.8: -27.34)
    "sph_gym/StrokeLimitedAbsorb-v2": {"tuned_absorber": {"gain_factor": 0.35, "drift_time": 0.0}},
    "sph_gym/WaveAbsorb-v3": {"tuned_absorber": {"gain_factor": 0.9, "drift_time": 0.0}},
    "sph_gym/WaveMachine-v0": {"tuned_biesel": {"ramp_periods": 0.25, "stroke_factor": 1.04}},
    "sph_gym/ReflectAbsorb-v0": {
        "tuned_absorber": {"gain_factor": 0.5, "drift_time": 0.0},
        "scheduled_absorber": {"gain_schedule": ((1.0, 0.7), (1.2, 0.6), (1.4, 0.4)),
                               "drift_time": 0.0}},
}


# versions that differ from an older one in the first observation's rates only
# (sph_gym.SAME_TASK_AS), which none of the baselines reads (the absorbers read their wall
# gauge; measured: identical returns to the last digit on 30 seeds of the linear backend,
# docs/results.md "Issue 12's last rows"): the same baselines and tuned settings
from sph_gym import SAME_DYNAMICS_AS, SAME_TASK_AS  # noqa: E402

for _new, _old in SAME_TASK_AS.items():
    ENV_BASELINES[_new] = ENV_BASELINES[_old]
    TUNED_BASELINES[_new] = TUNED_BASELINES[_old]


def table_entry(table, env_id):
    """``env_id``'s entry of a per-env-id table (a hyperparameter file), or None: a version
    that differs from an older one in its first observation only (``sph_gym.SAME_TASK_AS``)
    or in its reward only (``sph_gym.SAME_DYNAMICS_AS``) uses the older one's entry (followed
    back through the versions) unless it has its own."""
    seen = set()
    while env_id is not None and env_id not in seen:
        if env_id in table:
            return table[env_id]
        seen.add(env_id)
        env_id = SAME_TASK_AS.get(env_id, SAME_DYNAMICS_AS.get(env_id))
    return None


def tuned_settings(env, name):
    """The tuned settings of baseline ``name`` for ``env`` (made with gym.make)."""
    spec = getattr(env, "spec", None) or getattr(env.unwrapped, "spec", None)
    env_id = getattr(spec, "id", None)
    if env_id not in TUNED_BASELINES or name not in TUNED_BASELINES[env_id]:
        have = sorted(k for k, v in TUNED_BASELINES.items() if name in v)
        raise ValueError(f"{name} has tuned settings for {have} only, not for {env_id!r}; "
                         f"give its settings explicitly")
    return TUNED_BASELINES[env_id][name]


def algo_class(name):
    """The SB3 class of algorithm ``name`` (a key of ALGOS)."""
    if name not in ALGOS:
        raise ValueError(f"algo must be one of {sorted(ALGOS)}, got {name!r}")
    import stable_baselines3
    return getattr(stable_baselines3, ALGOS[name])


def baseline_names(env_id):
    """The baselines of ``env_id`` ("module:id" accepted), strongest first."""
    key = env_id.split(":", 1)[-1]
    if key not in ENV_BASELINES:
        raise ValueError(f"no baselines registered for {env_id!r} (agents.registry.ENV_BASELINES "
                         f"has {sorted(ENV_BASELINES)})")
    return ENV_BASELINES[key]


def make_baselines(env_id, env):
    """{name: policy} of ``env_id``'s baselines, built for ``env``."""
    from agents.baselines import make_baseline
    return {name: make_baseline(name, env) for name in baseline_names(env_id)}
