# rl-zoo3 layout: one entry per environment id. n_envs: SubprocVecEnv workers.
# WaveMachine-v0: a residual policy -- the agent schedules the Biesel sine's gain in [0.5, 1.5]
# (agents/wrappers.py), starting at gain 1 (zero_init_action), with gSDE resampled once per
# 200-step episode. It corrects the solver's wave-height deficit per target and beat the
# Biesel sine on 7 of 10 held-out episodes (README). From scratch, the best settings found were
# n_steps 2048, batch_size 64, learning_rate lin_1.0e-3, log_std_init -1.5 (no wrapper, no gSDE):
# as good as the sine on large targets, as bad as no wave on small ones.
sph_gym/WaveMachine-v0:
  n_envs: 1
  policy: MlpPolicy
  normalize: true
  env_wrapper:
    agents.wrappers.ResidualAction: {base: biesel_sine, scale: 0.5, kind: gain}
  zero_init_action: true
  n_steps: 2048
  batch_size: 256
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 5
  use_sde: true
  sde_sample_freq: 200
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-3)"
# WaveAbsorb-v0: the linear absorber is within a few per cent of what any wall can do
# (benchmarks/absorber_variants.py), and a policy learned from scratch loses more to its own
# exploration noise than that. So the agent schedules the absorber's gain (a residual policy,
# agents/wrappers.py), starting at gain 1 (zero_init_action), with state-dependent exploration
# (gSDE, resampled once per 200-step episode) instead of per-step noise that jitters the wall.
sph_gym/WaveAbsorb-v0:
  n_envs: 1
  policy: MlpPolicy
  normalize: true
  env_wrapper:
    agents.wrappers.ResidualAction: {base: linear_absorber, scale: 0.5, kind: gain}
  zero_init_action: true
  n_steps: 2048
  batch_size: 256
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 1.0e-4
  ent_coef: 0.0
  n_epochs: 5
  use_sde: true
  sde_sample_freq: 200
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-3)"
# StrokeLimitedAbsorb-v0: a residual on the tuned absorber (agents.registry.TUNED_BASELINES),
# additive (the optimum departs from the absorber most where the absorber saturates: it first
# moves the wall away from the wave to have its whole stroke when the crest arrives), starting
# at the absorber (zero_init_action). Trained on the linear backend (--env-kwargs
# '{"backend": "linear"}', eight envs in one process: ~2,000 steps/s with PPO's updates) and
# evaluated in SPH. gSDE (log_std_init -2, as for WaveAbsorb-v0) explored too widely here and
# the policy fell below the absorber (-112 to -138 against -67.5, with a reward that also
# counted kinetic energy); a per-step Gaussian of std e^-2.5 = 0.08 learns.
sph_gym/StrokeLimitedAbsorb-v0:
  n_envs: 8
  vec_env: dummy
  policy: MlpPolicy
  normalize: true
  env_wrapper:
    agents.wrappers.ResidualAction: {base: tuned_absorber, scale: 1.0, kind: add}
  zero_init_action: true
  n_steps: 512
  batch_size: 256
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  ent_coef: 0.0
  n_epochs: 10
  use_sde: false
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-2.5)"
# ReflectAbsorb-v0: a residual on the tuned absorber (agents.registry.TUNED_BASELINES),
# additive, starting at the absorber (zero_init_action), trained in SPH at d/10 (no linear
# backend: the modal model has no far paddle); one env (the other core evaluates); the
# per-step Gaussian of StrokeLimitedAbsorb-v0 (std e^-2.5); the residual's scale 0.2 of
# max_speed (0.06 m/s: the 5 mm stroke's waves need ~0.03 m/s).
sph_gym/ReflectAbsorb-v0:
  n_envs: 1
  policy: MlpPolicy
  normalize: true
  env_wrapper:
    agents.wrappers.ResidualAction: {base: tuned_absorber, scale: 0.2, kind: add}
  zero_init_action: true
  n_steps: 1024
  batch_size: 256
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  ent_coef: 0.0
  n_epochs: 10
  use_sde: false
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-2.5)"
