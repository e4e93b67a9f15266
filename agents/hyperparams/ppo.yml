# rl-zoo3 layout: one entry per environment id. n_envs: SubprocVecEnv workers.
sph_gym/WaveMachine-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: true
  n_steps: 512
  batch_size: 128
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
sph_gym/WaveAbsorb-v0:
  n_envs: 2
  policy: MlpPolicy
  normalize: true
  n_steps: 512
  batch_size: 128
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  ent_coef: 0.0
  n_epochs: 10
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
